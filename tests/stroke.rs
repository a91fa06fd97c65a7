//! The pencil pipeline (`geom::stroke`) on synthetic strokes: points sampled from known curves at
//! pointer-like spacing (2–4 units) with Gaussian noise σ = 0.5 (a seeded xorshift generator and
//! Box–Muller, written here). Every bound is checked by computations in this file (dense
//! brute-force two-sided distances against the true curve, sign changes of det(f', f'') of the
//! true curve on a fine grid, tangent angles at joints), never by values the pipeline reports.

use conica::geom::bezier::Bezier;
use conica::geom::curve::{GeomError, ParamCurve, det};
use conica::geom::stroke::{StrokeFit, StrokeOptions, StrokeSample, fit_stroke, stroke_bspline};
use glam::DVec2;
use std::f64::consts::PI;

const SIGMA: f64 = 0.5;
const TOL: f64 = 1.0;

/// xorshift64* generator with Box–Muller normal deviates.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        ((x >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }
}

/// A true curve as a function of t ∈ [0, 1] with first and second derivatives (for the
/// inflection count), possibly with corners at given t.
struct Truth {
    f: Box<dyn Fn(f64) -> (DVec2, DVec2, DVec2)>,
    corners: Vec<f64>,
}

impl Truth {
    fn dense(&self, n: usize) -> Vec<DVec2> {
        (0..=n).map(|i| (self.f)(i as f64 / n as f64).0).collect()
    }

    /// Sign changes of det(f', f'') on a fine grid, separately on each corner-free piece.
    fn inflection_count(&self) -> usize {
        let mut cuts = vec![0.0];
        cuts.extend(&self.corners);
        cuts.push(1.0);
        let mut count = 0;
        for w in cuts.windows(2) {
            let mut prev = 0.0f64;
            for i in 1..20000 {
                let t = w[0] + (w[1] - w[0]) * i as f64 / 20000.0;
                let (_, d1, d2) = (self.f)(t);
                let d = det(d1, d2);
                if d.abs() > 1e-12 * d1.length_squared() * d1.length() {
                    if prev * d < 0.0 {
                        count += 1;
                    }
                    prev = d;
                }
            }
        }
        count
    }

    /// Samples at arc-length spacing drawn uniformly from [2, 4], with noise σ.
    fn stroke(&self, seed: u64) -> Vec<StrokeSample> {
        let poly = self.dense(40000);
        let mut rng = Rng(seed);
        let mut out = Vec::new();
        let mut next = 0.0;
        let mut s = 0.0;
        let mut time = 0.0;
        for (i, w) in poly.windows(2).enumerate() {
            let l = (w[1] - w[0]).length();
            while next <= s + l {
                let p = w[0].lerp(w[1], (next - s) / l);
                let noise = DVec2::new(rng.normal(), rng.normal()) * SIGMA;
                out.push(StrokeSample {
                    pos: p + noise,
                    time,
                });
                time += 1.0 / 120.0;
                next += 2.0 + 2.0 * rng.uniform();
            }
            s += l;
            if i + 2 == poly.len() && next > s + 1e-9 {
                let noise = DVec2::new(rng.normal(), rng.normal()) * SIGMA;
                out.push(StrokeSample {
                    pos: w[1] + noise,
                    time,
                });
            }
        }
        out
    }
}

fn seg_dist(q: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let l2 = d.length_squared();
    let u = if l2 > 0.0 {
        ((q - a).dot(d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (q - (a + u * d)).length()
}

/// max over points of `from` of the distance to the polyline `to` (brute force).
fn one_sided(from: &[DVec2], to: &[DVec2]) -> f64 {
    from.iter()
        .map(|q| {
            to.windows(2)
                .map(|w| seg_dist(*q, w[0], w[1]))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

/// Points of a curve, `per` per unit of its parameter (paths: per segment).
fn curve_points(c: &impl ParamCurve, per: usize) -> Vec<DVec2> {
    let (a, b) = c.domain();
    let n = ((b - a) * per as f64).ceil() as usize;
    (0..=n)
        .map(|i| c.eval(a + (b - a) * i as f64 / n as f64))
        .collect()
}

/// Two-sided distance between the fit and the true curve.
fn two_sided(fit: &StrokeFit, truth: &Truth) -> f64 {
    let tp = truth.dense(3000);
    let fp = curve_points(&fit.path, 12);
    one_sided(&tp, &fp).max(one_sided(&fp, &tp))
}

fn check(name: &str, truth: &Truth, corners: usize, seed: u64) -> StrokeFit {
    let samples = truth.stroke(seed);
    let opts = StrokeOptions {
        smoothing_tolerance: TOL,
        ..StrokeOptions::default()
    };
    let fit = fit_stroke(&samples, &opts).expect("fit");
    let d = two_sided(&fit, truth);
    println!(
        "{name}: {} samples, {} segments, distance {d:.3}, corners {:?}, inflections {}, rms {:?}",
        samples.len(),
        fit.path.len(),
        fit.corners,
        fit.inflections.len(),
        fit.runs.iter().map(|r| r.residual_rms).collect::<Vec<_>>()
    );
    assert!(
        d <= TOL + 3.0 * SIGMA,
        "{name}: distance {d} > tolerance + 3σ"
    );
    assert_eq!(fit.corners.len(), corners, "{name}: corners");
    assert_eq!(
        fit.inflections.len(),
        truth.inflection_count(),
        "{name}: inflections {:?}",
        fit.inflections
    );
    fit
}

fn circle() -> Truth {
    // 300° of a circle of radius 80.
    let r = 80.0;
    let span = 300.0f64.to_radians();
    Truth {
        f: Box::new(move |t| {
            let a = span * t;
            let (s, c) = a.sin_cos();
            (
                DVec2::new(r * c, r * s),
                span * DVec2::new(-r * s, r * c),
                span * span * DVec2::new(-r * c, -r * s),
            )
        }),
        corners: vec![],
    }
}

fn degree8() -> Truth {
    let b = Bezier::new(
        [
            (0.0, 0.0),
            (60.0, 160.0),
            (160.0, 200.0),
            (260.0, 120.0),
            (300.0, 0.0),
            (360.0, -100.0),
            (460.0, -60.0),
            (520.0, 60.0),
            (600.0, 80.0),
        ]
        .iter()
        .map(|&(x, y)| DVec2::new(x, y))
        .collect(),
    )
    .expect("bezier");
    Truth {
        f: Box::new(move |t| {
            let d = b.derivs_at(t, 2);
            (d[0], d[1], d[2])
        }),
        corners: vec![],
    }
}

fn two_inflections() -> Truth {
    // (60 u, 40 sin u), u ∈ [0.6, 8.8]: inflections at u = π and 2π.
    let (u0, u1) = (0.6, 8.8);
    let k = u1 - u0;
    Truth {
        f: Box::new(move |t| {
            let u = u0 + k * t;
            (
                DVec2::new(60.0 * u, 40.0 * u.sin()),
                k * DVec2::new(60.0, 40.0 * u.cos()),
                k * k * DVec2::new(0.0, -40.0 * u.sin()),
            )
        }),
        corners: vec![],
    }
}

/// An S (cubic with one inflection) to t = 0.5, then a corner turning by about 110°, then an arc.
fn s_with_corner() -> Truth {
    let s = Bezier::new(vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(150.0, 150.0),
        DVec2::new(150.0, -150.0),
        DVec2::new(300.0, 0.0),
    ])
    .expect("bezier");
    let end = DVec2::new(300.0, 0.0);
    let tangent_end = s.derivative(1.0, 1).normalize();
    // Arc of radius 100 starting at `end`, initial direction the end tangent turned by −110°,
    // turning left by 90°.
    let rot =
        |v: DVec2, a: f64| DVec2::new(v.x * a.cos() - v.y * a.sin(), v.x * a.sin() + v.y * a.cos());
    let dir0 = rot(tangent_end, -110f64.to_radians());
    let r = 100.0;
    let centre = end + r * dir0.perp();
    let a0 = (end - centre).y.atan2((end - centre).x);
    let sweep = 90f64.to_radians();
    Truth {
        f: Box::new(move |t| {
            if t <= 0.5 {
                let d = s.derivs_at(2.0 * t, 2);
                (d[0], 2.0 * d[1], 4.0 * d[2])
            } else {
                let k = 2.0 * sweep;
                let a = a0 + sweep * (2.0 * t - 1.0);
                let (sn, cs) = a.sin_cos();
                (
                    centre + r * DVec2::new(cs, sn),
                    k * r * DVec2::new(-sn, cs),
                    k * k * r * DVec2::new(-cs, -sn),
                )
            }
        }),
        corners: vec![0.5],
    }
}

#[test]
fn circle_stroke() {
    for seed in [1, 2, 3] {
        check("circle", &circle(), 0, seed);
    }
}

#[test]
fn degree8_stroke() {
    for seed in [4, 5, 6] {
        check("degree 8", &degree8(), 0, seed);
    }
}

#[test]
fn two_inflection_stroke() {
    for seed in [7, 8, 9] {
        check("two inflections", &two_inflections(), 0, seed);
    }
}

#[test]
fn s_stroke_with_corner() {
    let truth = s_with_corner();
    let corner = (truth.f)(0.5).0;
    for seed in [10, 11, 12] {
        let fit = check("S with corner", &truth, 1, seed);
        let t = fit.corners[0];
        // The corner joint is where the true corner is (within the noise) ...
        let p = fit.path.eval(t);
        assert!((p - corner).length() < 3.0 * SIGMA * 2.0, "corner at {p}");
        // ... and is a corner: the tangents on both sides differ by about 110°.
        let i = t.round() as usize;
        let left = fit.path.segments()[i - 1].derivative(1.0, 1);
        let right = fit.path.segments()[i].derivative(0.0, 1);
        let angle = det(left, right).atan2(left.dot(right)).abs();
        assert!(
            (angle - 110f64.to_radians()).abs() < 20f64.to_radians(),
            "corner angle {}°",
            angle.to_degrees()
        );
    }
}

#[test]
fn straight_stroke_has_no_inflection_or_corner() {
    let truth = Truth {
        f: Box::new(|t| {
            (
                DVec2::new(400.0 * t, 100.0 * t),
                DVec2::new(400.0, 100.0),
                DVec2::ZERO,
            )
        }),
        corners: vec![],
    };
    for seed in [13, 14] {
        check("straight", &truth, 0, seed);
    }
}

#[test]
fn the_smooth_curve_is_c2_inside_runs() {
    // The smoothing spline is a cubic B-spline: C2 at every joint of a run, so G2 (also after
    // the end segments are trimmed). Checked on the segments' own end derivatives.
    let fit = fit_stroke(&degree8().stroke(21), &StrokeOptions::default()).expect("fit");
    let segs = fit.path.segments();
    let kappa = |d1: DVec2, d2: DVec2| det(d1, d2) / d1.length().powi(3);
    for w in segs.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let (a1, a2) = (a.derivative(1.0, 1), a.derivative(1.0, 2));
        let (b1, b2) = (b.derivative(0.0, 1), b.derivative(0.0, 2));
        assert!((a1.normalize() - b1.normalize()).length() < 1e-9);
        let (ka, kb) = (kappa(a1, a2), kappa(b1, b2));
        assert!(
            (ka - kb).abs() <= 1e-7 * ka.abs().max(kb.abs()).max(1e-3),
            "{ka} {kb}"
        );
    }
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let opts = StrokeOptions::default();
    let mk = |v: &[(f64, f64)]| -> Vec<StrokeSample> {
        v.iter()
            .enumerate()
            .map(|(i, &(x, y))| StrokeSample {
                pos: DVec2::new(x, y),
                time: i as f64,
            })
            .collect()
    };
    assert!(matches!(
        fit_stroke(
            &mk(&[(0.0, 0.0), (1.0, f64::NAN), (2.0, 0.0), (3.0, 1.0)]),
            &opts
        ),
        Err(GeomError::NonFinite(_))
    ));
    assert!(matches!(
        fit_stroke(&mk(&[(0.0, 0.0), (1.0, 1.0)]), &opts),
        Err(GeomError::Invalid(_))
    ));
    assert!(matches!(
        fit_stroke(&mk(&[(5.0, 5.0); 50]), &opts),
        Err(GeomError::Invalid(_))
    ));
    assert!(matches!(fit_stroke(&[], &opts), Err(GeomError::Invalid(_))));
    let bad = StrokeOptions {
        smoothing_tolerance: 0.0,
        ..opts.clone()
    };
    assert!(matches!(
        fit_stroke(&circle().stroke(1), &bad),
        Err(GeomError::Invalid(_))
    ));
    let bad = StrokeOptions {
        corner_angle: f64::NAN,
        ..opts
    };
    assert!(matches!(
        fit_stroke(&circle().stroke(1), &bad),
        Err(GeomError::NonFinite(_))
    ));
}

#[test]
fn residual_matches_the_smoothing_tolerance() {
    // λ is chosen so the residual RMS is the tolerance (within the bisection's 1 %), when the
    // noise alone (RMS σ√2 ≈ 0.71) is below it. Recomputed here from the samples and the path
    // by brute-force nearest distances.
    let samples = two_inflections().stroke(31);
    let fit = fit_stroke(&samples, &StrokeOptions::default()).expect("fit");
    let fp = curve_points(&fit.path, 40);
    let pts: Vec<DVec2> = samples.iter().map(|s| s.pos).collect();
    let ms: f64 = pts
        .iter()
        .map(|q| {
            let d = fp
                .windows(2)
                .map(|w| seg_dist(*q, w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            d * d
        })
        .sum::<f64>()
        / pts.len() as f64;
    let rms = ms.sqrt();
    assert!(rms <= TOL * 1.02 && rms > 0.85 * TOL, "rms {rms}");
}

/// The quadratic Bézier arcs of the uniform quadratic B-spline of `x` (midpoint construction,
/// Käferböck section 2.5), written out here.
fn arcs(x: &[DVec2]) -> Vec<[DVec2; 3]> {
    x.windows(3)
        .map(|w| [0.5 * (w[0] + w[1]), w[1], 0.5 * (w[1] + w[2])])
        .collect()
}

fn quad_eval(b: &[DVec2; 3], u: f64) -> DVec2 {
    (1.0 - u) * (1.0 - u) * b[0] + 2.0 * u * (1.0 - u) * b[1] + u * u * b[2]
}

/// κ of a quadratic Bézier at u: B' = 2((1 − u)(b1 − b0) + u(b2 − b1)), B'' = 2(b2 − 2b1 + b0).
fn quad_kappa(b: &[DVec2; 3], u: f64) -> f64 {
    let d1 = 2.0 * ((1.0 - u) * (b[1] - b[0]) + u * (b[2] - b[1]));
    let d2 = 2.0 * (b[2] - 2.0 * b[1] + b[0]);
    det(d1, d2) / d1.length().powi(3)
}

fn check_bspline(name: &str, truth: &Truth, seed: u64, accuracy: f64) -> (usize, usize) {
    let fit = fit_stroke(&truth.stroke(seed), &StrokeOptions::default()).expect("fit");
    let out = stroke_bspline(&fit, accuracy).expect("bspline");
    assert_eq!(out.runs.len(), fit.runs.len());
    let mut count = 0;
    for (run, rb) in fit.runs.iter().zip(&out.runs) {
        let x = rb.spline.control();
        count += x.len();
        // A_i equal within each inflection-free piece.
        let area = |i: usize| det(x[i] - x[i - 1], x[i + 1] - x[i]);
        let mut joints = 0;
        for &(first, last) in &rb.pieces {
            let a: Vec<f64> = (first + 1..last).map(area).collect();
            let big = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for v in &a {
                assert!(
                    (v - a[0]).abs() <= 1e-9 * big,
                    "{name}: A_i {v} vs {}",
                    a[0]
                );
            }
            // Curvature continuity at every joint inside the piece: joint j joins arcs j − 1
            // and j; both sides use areas of the piece when first + 1 ≤ j and j + 1 ≤ last − 1.
            let q = arcs(x);
            for j in (first + 1)..last.saturating_sub(1) {
                let (l, r) = (quad_kappa(&q[j - 1], 1.0), quad_kappa(&q[j], 0.0));
                let jump = (l - r).abs() / l.abs().max(r.abs());
                assert!(jump < 1e-9, "{name}: curvature jump {jump} at joint {j}");
                joints += 1;
            }
        }
        assert!(joints > 0);
        // Within the accuracy of the run's smooth curve (two-sided, brute force). 128 points
        // per parabolic span: the spans are long (tens of px), and the chords of a coarser
        // polyline would be off the B-spline by a few percent of the accuracy (κh²/8).
        let bp: Vec<DVec2> = arcs(x)
            .iter()
            .flat_map(|b| (0..=128).map(move |i| quad_eval(b, i as f64 / 128.0)))
            .collect();
        let rp = curve_points(&run.path, 16);
        let d = one_sided(&bp, &rp).max(one_sided(&rp, &bp));
        // 0.5 %: the polylines' own error (their chords, and the sampled maxima).
        assert!(
            d <= accuracy * 1.005,
            "{name}: B-spline distance {d} > {accuracy}"
        );
    }
    println!(
        "{name}: B-spline control points {count}, cubic path segments {} (control points {})",
        fit.path.len(),
        3 * fit.path.len() + 1
    );
    (count, 3 * fit.path.len() + 1)
}

#[test]
fn bspline_output_is_g2_aal_and_accurate() {
    check_bspline("circle", &circle(), 41, 0.5);
    check_bspline("degree 8", &degree8(), 42, 0.5);
    check_bspline("two inflections", &two_inflections(), 43, 0.5);
    check_bspline("S with corner", &s_with_corner(), 44, 0.5);
}

/// The parabolic and conic outputs: the optimal splines of the smooth curve within ε, certified
/// by an independent dense two-sided distance (the arcs sampled against the smooth curve's
/// polyline), conic no more arcs than parabolic.
#[test]
fn conic_spline_outputs_are_certified() {
    use conica::geom::stroke::{StrokeOutput, StrokeOutputKind, stroke_output};
    let fit = fit_stroke(&circle().stroke(45), &StrokeOptions::default()).expect("fit");
    let eps = 0.5;
    let mut counts = Vec::new();
    for kind in [
        StrokeOutputKind::ParabolicSpline,
        StrokeOutputKind::ConicSpline,
    ] {
        let Ok(StrokeOutput::ConicSpline(sp)) = stroke_output(&fit, kind, eps) else {
            panic!("{kind:?}: not a conic spline");
        };
        assert!(
            sp.max_hausdorff <= eps * (1.0 + 1e-6),
            "{kind:?}: {}",
            sp.max_hausdorff
        );
        let rp = curve_points(&fit.path, 32);
        let ap: Vec<DVec2> = sp
            .arcs
            .iter()
            .flat_map(|a| match &a.arc {
                Some(c) => c.sample(64),
                None => (0..=64).map(|i| a.p0.lerp(a.p2, i as f64 / 64.0)).collect(),
            })
            .collect();
        let d = one_sided(&ap, &rp).max(one_sided(&rp, &ap));
        assert!(d <= eps * 1.02, "{kind:?}: dense distance {d}");
        counts.push(sp.arcs.len());
    }
    assert!(
        counts[1] <= counts[0],
        "conic {} > parabolic {}",
        counts[1],
        counts[0]
    );
}

/// The fit's inflections (collected run by run) are those of its whole path but for the
/// curvature sign changes at corners: the core's `inflections` on the joined path.
#[test]
fn fit_inflections_are_the_whole_paths() {
    for (truth, seed) in [(two_inflections(), 46), (s_with_corner(), 47)] {
        let fit = fit_stroke(&truth.stroke(seed), &StrokeOptions::default()).expect("fit");
        let span = fit.path.domain().1;
        let whole: Vec<f64> = conica::geom::critical::inflections(&fit.path)
            .into_iter()
            .filter(|t| fit.corners.iter().all(|c| (c - t).abs() > 1e-9 * span))
            .collect();
        assert_eq!(
            fit.inflections.len(),
            whole.len(),
            "{:?} vs {whole:?}",
            fit.inflections
        );
        for (a, b) in fit.inflections.iter().zip(&whole) {
            assert!((a - b).abs() < 1e-9 * span, "{a} vs {b}");
        }
    }
}

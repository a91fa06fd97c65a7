//! Affine arc length polylines (Käferböck section 4): issue 2, section 6, tests 5, 7, 8, 9.

use conica::geom::aal::{AalParams, AalPolyline, SamplingMode, affine_arc_length_polyline};
use conica::geom::{Bezier, ParamCurve, det};
use conica::geom::{Degenerate, GeomError};
use glam::DAffine2;
use glam::DVec2;
use proptest::prelude::*;

#[derive(serde::Deserialize)]
struct Asset {
    control_points: Vec<[f64; 2]>,
}

fn asset(text: &str) -> Bezier {
    let a: Asset = serde_json::from_str(text).expect("asset parses");
    Bezier::new(
        a.control_points
            .iter()
            .map(|p| DVec2::new(p[0], p[1]))
            .collect(),
    )
    .expect("valid")
}

fn default_curve() -> Bezier {
    asset(include_str!("../assets/default-degree8.json"))
}

fn two_inflections() -> Bezier {
    asset(include_str!("../assets/two-inflections.json"))
}

/// Smooth affine curvature, Prop. 2.3 form: k = [f'', f'''] D^(−5/3) − ½ (D^(−2/3))'',
/// D = [f', f''] the test's own implementation from the derivatives.
fn k_smooth(c: &impl ParamCurve, t: f64) -> f64 {
    let f = c.derivs(t, 4);
    let d = det(f[1], f[2]);
    let d1 = det(f[1], f[3]);
    let d2 = det(f[2], f[3]) + det(f[1], f[4]);
    let dc = d.cbrt();
    det(f[2], f[3]) / dc.powi(5) + (d2 / dc.powi(5) - 5.0 / 3.0 * d1 * d1 / dc.powi(8)) / 3.0
}

/// det(f'(t), f''(t)).
fn d12(c: &impl ParamCurve, t: f64) -> f64 {
    let f = c.derivs(t, 2);
    det(f[1], f[2])
}

/// Affine arc length ∫ |det(f', f'')|^(1/3) dt by composite Simpson with m panels.
fn affine_len(c: &impl ParamCurve, t0: f64, t1: f64, m: usize) -> f64 {
    let h = (t1 - t0) / m as f64;
    let g = |t: f64| d12(c, t).abs().cbrt();
    let mut s = g(t0) + g(t1);
    for i in 1..m {
        s += g(t0 + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// Sign changes of det(f', f'') on a grid, refined by bisection.
fn sign_changes(c: &impl ParamCurve) -> Vec<f64> {
    let (a, b) = c.domain();
    let m = 1000;
    let mut out = Vec::new();
    for i in 0..m {
        let (mut lo, mut hi) = (
            a + (b - a) * i as f64 / m as f64,
            a + (b - a) * (i + 1) as f64 / m as f64,
        );
        if d12(c, lo) * d12(c, hi) < 0.0 {
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if d12(c, lo) * d12(c, mid) <= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            out.push(0.5 * (lo + hi));
        }
    }
    out
}

/// (max, mean) relative deviation of κ^m_i from k((t_{i−1} + t_i + t_{i+1} + t_{i+2})/4) over the
/// indices i in `range` where κ^m_i exists.
fn kappa_deviation(
    c: &impl ParamCurve,
    res: &AalPolyline,
    range: std::ops::Range<usize>,
) -> (f64, f64) {
    let mut worst = 0.0f64;
    let mut sum = 0.0;
    let mut cnt = 0;
    for i in range {
        if let Some(km) = res.kappa_m[i] {
            let t = &res.params;
            let tm = (t[i - 1] + t[i] + t[i + 1] + t[i + 2]) / 4.0;
            let k = k_smooth(c, tm);
            let r = ((km - k) / k).abs();
            worst = worst.max(r);
            sum += r;
            cnt += 1;
        }
    }
    assert!(cnt > 0, "no curvature values in range");
    (worst, sum / cnt as f64)
}

fn psi_of(res: &AalPolyline, lo: usize, hi: usize) -> f64 {
    (lo..hi)
        .map(|j| {
            let d = res.k[j + 1].expect("k") - res.k[j].expect("k");
            d * d
        })
        .sum()
}

fn params_with(n: usize, samples: Option<usize>, mode: SamplingMode) -> AalParams {
    let mut p = AalParams::new(n);
    p.samples = samples;
    p.sampling = mode;
    p
}

// ---- Test 7: quality on the degree-8 asset (Käferböck Fig. 10, 11, Table 1). ----

#[test]
fn the_asset_is_inflection_free_with_positive_affine_curvature() {
    let c = default_curve();
    for i in 0..=1000 {
        let t = i as f64 / 1000.0;
        assert!(d12(&c, t) > 0.0, "det(f', f'') at {t}");
        assert!(k_smooth(&c, t) > 0.01, "k at {t}");
        // The reference k agrees with the library's invariants::affine_curvature.
        let k_lib = conica::geom::invariants::affine_curvature(&c, t);
        assert!(
            (k_lib - k_smooth(&c, t)).abs() <= 1e-9 * k_lib.abs(),
            "{t}: {k_lib}"
        );
    }
}

#[test]
fn kappa_m_matches_smooth_affine_curvature_with_1000_and_200_samples() {
    let c = default_curve();
    for samples in [1000, 200] {
        let res = affine_arc_length_polyline(
            &c,
            &params_with(60, Some(samples), SamplingMode::AffineArcLength),
        )
        .expect("approximation");
        assert_eq!(res.vertices.len(), 61);
        assert_eq!(res.pieces.len(), 1);
        let (worst, mean) = kappa_deviation(&c, &res, 1..59);
        println!("|p| = {samples}: max {worst:.2e}, mean {mean:.2e}");
        assert!(
            worst <= 3e-3,
            "|p| = {samples}: max relative deviation {worst}"
        );
    }
}

#[test]
fn parameter_uniform_sampling_needs_many_more_samples() {
    // The paper's sampling: with 200 samples the deviation is large (paper: 90 %), with 1000 it
    // is small (paper: 0.9 %). The default (affine arc length) sampling is at its floor with 200.
    // Measured here: 21.3 % with 200 samples, 0.19 % with 1000 (our replacement curve is closer
    // than the paper's: its 90 % is not reached). Bounds: 0.7 × and 1.6 × the measurements.
    let c = default_curve();
    let coarse =
        affine_arc_length_polyline(&c, &params_with(60, Some(200), SamplingMode::Parameter))
            .expect("ok");
    let fine =
        affine_arc_length_polyline(&c, &params_with(60, Some(1000), SamplingMode::Parameter))
            .expect("ok");
    let (wc, _) = kappa_deviation(&c, &coarse, 1..59);
    let (wf, _) = kappa_deviation(&c, &fine, 1..59);
    println!("parameter sampling: 200 → {wc:.2e}, 1000 → {wf:.2e}");
    assert!(wc > 0.15, "{wc}");
    assert!(wf < 0.003, "{wf}");
}

#[test]
fn raising_t1_by_0_2_percent_multiplies_psi_by_more_than_100() {
    let c = default_curve();
    for samples in [None, Some(1000)] {
        let p = params_with(60, samples, SamplingMode::AffineArcLength);
        let best = affine_arc_length_polyline(&c, &p).expect("ok");
        let t1 = best.pieces[0].golden.t1;
        let mut q = p.clone();
        q.fixed_t1 = Some(vec![t1 * 1.002]);
        let off = affine_arc_length_polyline(&c, &q).expect("ok");
        // ψ recomputed here from the k values.
        let (pb, po) = (psi_of(&best, 1, 58), psi_of(&off, 1, 58));
        println!("{samples:?}: psi {pb:e} → {po:e} (×{:.0})", po / pb);
        assert!(po > 100.0 * pb, "ψ {pb} → {po}");
        assert!(best.pieces[0].golden.converged);
    }
}

// ---- Test 8: two inflections (Käferböck 4.4, Fig. 12, 13). ----

#[test]
fn two_inflections_give_three_pieces_with_shared_vertices_near_the_inflections() {
    let c = two_inflections();
    let s = sign_changes(&c);
    assert_eq!(s.len(), 2, "the asset has two inflections: {s:?}");
    let p = AalParams::new(50);
    let res = affine_arc_length_polyline(&c, &p).expect("approximation");
    assert_eq!(res.vertices.len(), 51);
    assert_eq!(res.pieces.len(), 3);
    for (a, b) in res.splits.iter().zip(&s) {
        assert!((a - b).abs() < 1e-9, "inflection {a} vs {b}");
    }
    let pc = &res.pieces;
    assert_eq!((pc[0].first, pc[2].last), (0, 50));
    for i in 0..2 {
        assert_eq!(pc[i].last, pc[i + 1].first, "shared vertex");
        // Within one edge |A|^(1/3) (of either neighbouring piece) in affine arc length.
        let j = pc[i].last;
        let dist = affine_len(&c, res.params[j].min(s[i]), res.params[j].max(s[i]), 2000);
        let edge = pc[i].a.abs().cbrt().min(pc[i + 1].a.abs().cbrt());
        println!("inflection {i}: vertex {j}, {:.3} edges away", dist / edge);
        assert!(
            dist <= edge,
            "vertex {j} is {dist} from the inflection, edge {edge}"
        );
    }
    // A has the sign of det(f', f'') on the piece; the curvature values that straddle an
    // inflection are left out.
    let mids = [0.5 * s[0], 0.5 * (s[0] + s[1]), 0.5 * (s[1] + 1.0)];
    for (piece, t) in pc.iter().zip(mids) {
        assert_eq!(piece.a.signum(), d12(&c, t).signum());
    }
    for i in 0..2 {
        let j = pc[i].last;
        assert!(
            res.k[j - 1].is_none() && res.k[j].is_none(),
            "k around shared vertex {j}"
        );
        assert!(res.kappa_m[j - 1].is_none() && res.kappa_m[j].is_none());
        assert!(res.k[j - 2].is_some() && res.k[j + 1].is_some());
    }
}

#[test]
fn two_inflections_each_piece_is_as_smooth_as_its_inflection_free_approximation() {
    // Criterion: each piece's ψ (over the k indices with l = 2 left out next to an inflection)
    // is (a) a sharp minimum in its own t1 — a 0.2 % change multiplies it by more than 5
    // (measured: ×7.4 for the middle piece, ×13–19 for the outer ones) — and
    // (b) no more than 2 × the ψ, over the same indices, of approximating that piece alone as an
    // inflection-free Bézier segment with the same number of edges (its start exactly at the
    // inflection instead of at the shared vertex).
    let c = two_inflections();
    let p = AalParams::new(50);
    let res = affine_arc_length_polyline(&c, &p).expect("approximation");
    let s = sign_changes(&c);
    let ends = [0.0, s[0], s[1], 1.0];
    let t1s: Vec<f64> = res.pieces.iter().map(|pc| pc.golden.t1).collect();
    for (i, pc) in res.pieces.iter().enumerate() {
        let (lo, hi) = pc.psi_range;
        let lo_want = pc.first + 1 + if i > 0 { 2 } else { 0 };
        let hi_want = pc.last - 2 - if i < 2 { 2 } else { 0 };
        assert_eq!((lo, hi), (lo_want, hi_want), "piece {i} ψ range");
        let psi = psi_of(&res, lo, hi);
        assert!((psi - pc.psi).abs() <= 1e-12 * psi);
        // (a) sharp minimum.
        for f in [1.002, 0.998] {
            let mut q = p.clone();
            let mut t = t1s.clone();
            // The first edge's length in the replacement parameter, from the piece's start.
            let start = pc.golden.initial_bracket.0;
            t[i] = start + (t1s[i] - start) * f;
            q.fixed_t1 = Some(t);
            let off = affine_arc_length_polyline(&c, &q).expect("ok");
            let po = psi_of(&off, lo, hi);
            println!("piece {i}: ψ {psi:e}, t1 ×{f}: {po:e}");
            assert!(po > 5.0 * psi, "piece {i}: {psi} → {po}");
        }
        // (b) the piece alone.
        let seg = c.segment(ends[i], ends[i + 1]);
        let m = pc.last - pc.first;
        let alone = affine_arc_length_polyline(&seg, &AalParams::new(m)).expect("piece alone");
        assert_eq!(alone.pieces.len(), 1);
        let psi_alone = psi_of(&alone, lo - pc.first, hi - pc.first);
        println!("piece {i}: ψ {psi:e}, alone {psi_alone:e}");
        assert!(
            psi <= 2.0 * psi_alone,
            "piece {i}: ψ {psi} vs alone {psi_alone}"
        );
    }
}

// ---- Test 9: named degenerate cases. ----

fn bez(pts: &[(f64, f64)]) -> Bezier {
    Bezier::new(pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect()).expect("valid")
}

#[test]
fn all_control_points_coincident_is_an_error() {
    let c = bez(&[(1.0, 2.0); 5]);
    let e = affine_arc_length_polyline(&c, &AalParams::new(10));
    assert!(matches!(e, Err(GeomError::Degenerate(_))), "{e:?}");
}

#[test]
fn coincident_control_points() {
    // Coincident interior control points (P3 = P4) give an ordinary regular curve: full quality.
    let a = default_curve();
    let mut pts = a.points().to_vec();
    pts[4] = pts[3];
    let c = Bezier::new(pts).expect("valid");
    for i in 0..=200 {
        assert!(d12(&c, i as f64 / 200.0) > 0.0);
    }
    let res = affine_arc_length_polyline(&c, &AalParams::new(60)).expect("approximation");
    // k changes sign on this curve (it has sextactic hyperbolic stretches), so the deviation is
    // measured relative to max |k|.
    let kmax = (0..=1000)
        .map(|i| k_smooth(&c, i as f64 / 1000.0).abs())
        .fold(0.0, f64::max);
    let mut worst = 0.0f64;
    for i in 1..59 {
        let t = &res.params;
        let tm = (t[i - 1] + t[i] + t[i + 1] + t[i + 2]) / 4.0;
        worst = worst.max((res.kappa_m[i].expect("κ^m") - k_smooth(&c, tm)).abs() / kmax);
    }
    println!("P3 = P4: max deviation {worst:.2e} of max |k|");
    assert!(worst <= 3e-3, "{worst}");
    // P0 = P1 and P7 = P8: f'(0) = f'(1) = 0 and det(f', f'') ~ u² at the ends, so k ~ u^(−8/3)
    // is singular there (f ≈ P0 + a s + b s^(3/2) with s = u²). The approximation must still
    // succeed: the end tangents come from f'', x_0 = f(0), x_n ends within one edge of f(1), all
    // values finite.
    let mut pts = a.points().to_vec();
    pts[1] = pts[0];
    pts[7] = pts[8];
    let c = Bezier::new(pts).expect("valid");
    let res = affine_arc_length_polyline(&c, &AalParams::new(40)).expect("approximation");
    assert_eq!(res.vertices[0], c.eval(0.0));
    assert!(res.vertices.iter().all(|v| v.is_finite()));
    assert!(res.k[1..39].iter().all(|k| k.is_some_and(f64::is_finite)));
    let edge = res.pieces[0].a.cbrt();
    let t_last = res.params[40];
    let gap = affine_len(&c, t_last.min(1.0), 1.0, 2000);
    assert!(gap <= edge, "x_n is {gap} short of the end (edge {edge})");
}

#[test]
fn straight_lines_are_errors() {
    for pts in [
        vec![(0.0, 0.0), (3.0, 1.0)],
        vec![(0.0, 0.0), (1.0, 1.0), (5.0, 5.0), (2.0, 2.0)],
        vec![(0.0, 1.0), (1.0, 1.0), (1.0, 1.0), (4.0, 1.0)],
    ] {
        let e = affine_arc_length_polyline(&bez(&pts), &AalParams::new(8));
        assert!(matches!(e, Err(GeomError::Degenerate(_))), "{pts:?}: {e:?}");
    }
}

#[test]
fn too_few_edges_or_samples_are_errors_not_panics() {
    let c = default_curve();
    for (n, samples) in [(0, None), (1, None), (60, Some(30)), (10, Some(2))] {
        let e =
            affine_arc_length_polyline(&c, &params_with(n, samples, SamplingMode::AffineArcLength));
        assert!(
            matches!(e, Err(GeomError::Invalid(_))),
            "n {n}, samples {samples:?}: {e:?}"
        );
    }
    // More inflections than edges.
    let e = affine_arc_length_polyline(&two_inflections(), &AalParams::new(2));
    assert!(matches!(e, Err(GeomError::Degenerate(_))), "{e:?}");
    // Tolerances outside (0, 1).
    for tol in [0.0, -1.0, f64::NAN, 2.0] {
        let mut p = AalParams::new(10);
        p.tolerance = tol;
        assert!(matches!(
            affine_arc_length_polyline(&c, &p),
            Err(GeomError::Invalid(_))
        ));
    }
}

#[test]
fn a_cusp_splits_the_curve_like_an_inflection() {
    // (t², t³), t ∈ [−1, 1], as a cubic Bézier in u = (t + 1)/2: a cusp at u = 1/2.
    let c = bez(&[
        (1.0, -1.0),
        (-1.0 / 3.0, 1.0),
        (-1.0 / 3.0, -1.0),
        (1.0, 1.0),
    ]);
    assert!((c.eval(0.5) - DVec2::ZERO).length() < 1e-15);
    assert!(c.derivative(0.5, 1).length() < 1e-14);
    // Split at the cusp like at an inflection: two pieces sharing a vertex at (or near) the cusp,
    // both with A > 0 (det(f', f'') = 6 t² ≥ 0 for (t², t³)).
    let res = affine_arc_length_polyline(&c, &AalParams::new(20)).expect("split at the cusp");
    assert_eq!(res.splits.len(), 1);
    assert!((res.splits[0] - 0.5).abs() < 1e-9, "{:?}", res.splits);
    assert_eq!(res.pieces.len(), 2, "{:?}", res.pieces);
    assert!(res.pieces.iter().all(|p| p.a > 0.0));
    let j = res.pieces[0].last;
    assert_eq!(j, res.pieces[1].first);
    let dist = affine_len(&c, res.params[j].min(0.5), res.params[j].max(0.5), 2000);
    let edge = res.pieces[0].a.cbrt();
    println!(
        "cusp: shared vertex {j} at {:?}, {:.3} edges from the cusp",
        res.vertices[j],
        dist / edge
    );
    assert!(dist <= edge);
    // Away from the cusp (l + 1 values) κ^m follows the smooth k = (8/3)(6t²)^(−5/3) > 0 of each
    // branch, coarsely: k varies like t^(−10/3), so with 10 edges per branch the four-vertex
    // means are far from the discretisation floor; this is a sanity bound only (measured 17 %).
    let mut worst = 0.0f64;
    for i in 1..19 {
        if (i as isize - j as isize).abs() <= 3 {
            continue;
        }
        let t = &res.params;
        let tm = (t[i - 1] + t[i] + t[i + 1] + t[i + 2]) / 4.0;
        let k = k_smooth(&c, tm);
        let km = res.kappa_m[i].expect("κ^m");
        assert!(km > 0.0);
        worst = worst.max(((km - k) / k).abs());
    }
    println!("cusp: max deviation {worst:.2e}");
    assert!(worst < 0.5, "{worst}");
}

#[test]
fn reversed_curve_gives_the_reversed_polyline_properties() {
    // Reversing f reverses the orientation: A changes sign, k_i (= 2 − B/A) does not, κ^m keeps
    // its sign; the polyline starts at f(1). The affine length of the curve is the same, so is
    // A's magnitude (S/n)³; the optimum is a different polyline (x_0 is now the other end), but
    // its κ^m approximates the same smooth k, read at the reversed parameters.
    let c = default_curve();
    let r = c.reversed();
    let p = AalParams::new(60);
    let fwd = affine_arc_length_polyline(&c, &p).expect("forward");
    let rev = affine_arc_length_polyline(&r, &p).expect("reversed");
    assert!((rev.pieces[0].a + fwd.pieces[0].a).abs() <= 1e-9 * fwd.pieces[0].a.abs());
    assert!(rev.pieces[0].a < 0.0);
    assert_eq!(rev.vertices[0], c.eval(1.0));
    assert!((rev.affine_length - fwd.affine_length).abs() <= 1e-9 * fwd.affine_length);
    let (w, _) = kappa_deviation(&r, &rev, 1..59);
    assert!(w <= 3e-3, "{w}");
    // The smooth k of the reversed curve at 1 − t equals that of f at t (checked independently).
    for i in 1..10 {
        let t = i as f64 / 10.0;
        assert!((k_smooth(&r, 1.0 - t) - k_smooth(&c, t)).abs() < 1e-9 * k_smooth(&c, t));
    }
    // κ^m of the reversed polyline, compared with f's own smooth k at the mirrored parameters.
    for i in 1..59 {
        let km = rev.kappa_m[i].expect("κ^m");
        assert!(km > 0.0);
        let t = &rev.params;
        let tm = 1.0 - (t[i - 1] + t[i] + t[i + 1] + t[i + 2]) / 4.0;
        assert!(((km - k_smooth(&c, tm)) / k_smooth(&c, tm)).abs() <= 3e-3);
    }
}

#[test]
fn non_finite_input_is_rejected() {
    use conica::geom::curve::FnCurve;
    assert!(Bezier::new(vec![DVec2::new(0.0, 0.0), DVec2::new(f64::NAN, 1.0)]).is_err());
    // A formula-like curve that produces NaN / inf part of the way.
    for bad in [f64::NAN, f64::INFINITY] {
        let c = FnCurve {
            domain: (0.0, 1.0),
            f: move |t: f64, _o: usize| {
                let mut d = [DVec2::ZERO; 7];
                let v = if t > 0.6 { bad } else { 1.0 };
                d[0] = DVec2::new(t, t * t * v);
                d[1] = DVec2::new(1.0, 2.0 * t * v);
                d[2] = DVec2::new(0.0, 2.0 * v);
                d
            },
        };
        let e = affine_arc_length_polyline(&c, &AalParams::new(10));
        assert!(matches!(e, Err(GeomError::NonFinite(_))), "{e:?}");
    }
    // A non-finite domain.
    let c = FnCurve {
        domain: (0.0, f64::INFINITY),
        f: |t: f64, _o: usize| {
            let mut d = [DVec2::ZERO; 7];
            d[0] = DVec2::new(t, t * t);
            d
        },
    };
    assert!(matches!(
        affine_arc_length_polyline(&c, &AalParams::new(10)),
        Err(GeomError::NonFinite(_))
    ));
}

// ---- Test 5: affine invariance (proptest). ----

fn check_invariance(c: &Bezier, n: usize, m: DAffine2) -> Result<(), TestCaseError> {
    let p = AalParams::new(n);
    let base = affine_arc_length_polyline(c, &p).expect("base");
    let mc = c.transformed(&m);
    let res = affine_arc_length_polyline(&mc, &p).expect("mapped");
    let d = m.matrix2.determinant();
    let (lo, hi) = mc.bounding_box();
    let size = (hi - lo).length();
    prop_assert_eq!(res.vertices.len(), base.vertices.len());
    prop_assert_eq!(res.pieces.len(), base.pieces.len());
    for (x, y) in base.vertices.iter().zip(&res.vertices) {
        let want = m.transform_point2(*x);
        prop_assert!(
            (want - *y).length() <= 1e-8 * size,
            "{} vs {} (size {})",
            want,
            y,
            size
        );
    }
    let kmax = base.k.iter().flatten().fold(0.0f64, |a, k| a.max(k.abs()));
    for (k0, k1) in base.k.iter().zip(&res.k) {
        prop_assert_eq!(k0.is_some(), k1.is_some());
        if let (Some(a), Some(b)) = (k0, k1) {
            // k is known to the golden-section tolerance: t1 is determined to 1e-9 of its
            // bracket and dk/d(t1) ≈ 10 (relative t1), so the two runs may differ by ~1e-8.
            prop_assert!((a - b).abs() <= 1e-5 * kmax, "k {} vs {}", a, b);
        }
    }
    for (p0, p1) in base.pieces.iter().zip(&res.pieces) {
        prop_assert!(
            (p1.a - d * p0.a).abs() <= 1e-9 * (d * p0.a).abs(),
            "A {} vs {}",
            p1.a,
            d * p0.a
        );
    }
    let scale = d.abs().powf(-2.0 / 3.0);
    let kmax = base
        .kappa_m
        .iter()
        .flatten()
        .fold(0.0f64, |a, k| a.max(k.abs()));
    for (k0, k1) in base.kappa_m.iter().zip(&res.kappa_m) {
        if let (Some(a), Some(b)) = (k0, k1) {
            prop_assert!(
                (b - scale * a).abs() <= 1e-5 * scale * kmax,
                "κ^m {} vs {}",
                b,
                scale * a
            );
        }
    }
    Ok(())
}

fn affine_map() -> impl Strategy<Value = DAffine2> {
    (
        -2.0..2.0f64,
        -2.0..2.0f64,
        -2.0..2.0f64,
        -2.0..2.0f64,
        -50.0..50.0f64,
        -50.0..50.0f64,
    )
        .prop_filter("det bounded away from 0", |(a, b, c, d, _, _)| {
            (a * d - b * c).abs() > 0.2
        })
        .prop_map(|(a, b, c, d, e, f)| DAffine2::from_cols_array(&[a, b, c, d, e, f]))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn affine_invariance_inflection_free(m in affine_map()) {
        check_invariance(&default_curve(), 30, m)?;
    }

    #[test]
    fn affine_invariance_with_inflections(m in affine_map()) {
        check_invariance(&two_inflections(), 30, m)?;
    }
}

#[test]
fn affine_invariance_under_a_reflection() {
    // det M = −1 exactly: orientation flips, A changes sign, κ^m is unchanged.
    let m = DAffine2::from_cols_array(&[-1.0, 0.0, 0.0, 1.0, 3.0, 0.0]);
    check_invariance(&default_curve(), 30, m).expect("invariant");
    check_invariance(&two_inflections(), 30, m).expect("invariant");
}

#[test]
fn golden_section_keeps_its_bracket_ordered_down_to_rounding() {
    // The paper's update (a, b, c, d) ↦ (a, a + c − b, b, c) loses the ordering after ~35 steps;
    // with the interior points recomputed from the ends the search runs to the rounding limit
    // (tolerance 1e-15 of the bracket, far below what f64 resolves) without failing, and agrees
    // with the default-tolerance optimum to that tolerance's bracket.
    let c = default_curve();
    let base = affine_arc_length_polyline(&c, &AalParams::new(60)).expect("ok");
    let mut p = AalParams::new(60);
    p.tolerance = 1e-15;
    let fine = affine_arc_length_polyline(&c, &p).expect("ok");
    let g = &fine.pieces[0].golden;
    assert!(g.bracket.0 <= g.t1 && g.t1 <= g.bracket.1, "{g:?}");
    assert!(g.iterations > 60, "{g:?}");
    let g0 = &base.pieces[0].golden;
    let width0 = g0.initial_bracket.1 - g0.initial_bracket.0;
    assert!(
        (g.t1 - g0.t1).abs() <= 2e-9 * width0,
        "{} vs {}",
        g.t1,
        g0.t1
    );
    assert!(
        g0.converged && g0.iterations >= 40 && g0.iterations <= 50,
        "{g0:?}"
    );
    // No grid pre-search: the bracket starts at [t_start, 2 t1_initial − t_start].
    assert_eq!(g0.initial_bracket.0, 0.0);
    assert!((g0.initial_bracket.1 - 2.0 * g0.t1_initial).abs() < 1e-12);
}

#[test]
fn spiral_through_the_generic_evaluation_path() {
    // The Archimedean spiral (t cos t, t sin t), t ∈ [π/6, 2π] (the formula example),
    // as a closure curve with exact derivatives: det(f', f'') = t² + 2 > 0, no inflections.
    use conica::geom::curve::FnCurve;
    let c = FnCurve {
        domain: (std::f64::consts::FRAC_PI_6, 2.0 * std::f64::consts::PI),
        f: |t: f64, _o: usize| {
            let (s, co) = t.sin_cos();
            let mut d = [DVec2::ZERO; 7];
            // d^k/dt^k (t e^{it}) = (t + k·(−i)… ) written out: t·R^k(e) + k·R^(k−1)(e),
            // with R the rotation by 90°: e_k = (cos(t + kπ/2), sin(t + kπ/2)).
            let e = |k: usize| {
                let (sk, ck) = match k % 4 {
                    0 => (s, co),
                    1 => (co, -s),
                    2 => (-s, -co),
                    _ => (-co, s),
                };
                DVec2::new(ck, sk)
            };
            for (k, dk) in d.iter_mut().enumerate() {
                *dk = t * e(k)
                    + if k > 0 {
                        k as f64 * e(k - 1)
                    } else {
                        DVec2::ZERO
                    };
            }
            d
        },
    };
    for i in 0..=100 {
        let t = c.domain.0 + (c.domain.1 - c.domain.0) * i as f64 / 100.0;
        assert!((d12(&c, t) - (t * t + 2.0)).abs() < 1e-9 * (t * t + 2.0));
    }
    // κ^m − k is a discretisation error of second order in the edge length: doubling n divides
    // the largest deviation by about 4 (and the sample count does not matter at this level).
    let mut devs = Vec::new();
    for n in [40, 80, 160] {
        let res = affine_arc_length_polyline(&c, &AalParams::new(n)).expect("approximation");
        assert!(res.splits.is_empty());
        let (worst, mean) = kappa_deviation(&c, &res, 1..n - 1);
        println!("spiral n = {n}: max {worst:.2e}, mean {mean:.2e}");
        devs.push(worst);
    }
    for w in devs.windows(2) {
        let ratio = w[0] / w[1];
        assert!((3.0..5.0).contains(&ratio), "{devs:?}");
    }
    assert!(devs[2] <= 3e-3, "{devs:?}");
    let mut p = AalParams::new(40);
    p.samples = Some(1000);
    let fine = affine_arc_length_polyline(&c, &p).expect("approximation");
    let (w, _) = kappa_deviation(&c, &fine, 1..39);
    assert!((w - devs[0]).abs() <= 0.05 * devs[0], "{w} vs {}", devs[0]);
}

#[test]
fn output_serialises_as_the_cli_expects() {
    // Issue 2 section 7: vertices [[x, y], …], params, pieces [{first, last, A}], k and kappa_m
    // of length n + 1 with null where undefined, psi.
    let res = affine_arc_length_polyline(&two_inflections(), &AalParams::new(50)).expect("ok");
    let v = serde_json::to_value(&res).expect("serialises");
    assert_eq!(v["vertices"].as_array().map(Vec::len), Some(51));
    assert_eq!(v["vertices"][3].as_array().map(Vec::len), Some(2));
    assert_eq!(v["params"].as_array().map(Vec::len), Some(51));
    assert_eq!(v["k"].as_array().map(Vec::len), Some(51));
    assert_eq!(v["kappa_m"].as_array().map(Vec::len), Some(51));
    assert!(v["k"][0].is_null() && v["k"][49].is_null() && v["k"][1].is_number());
    let j = res.pieces[0].last;
    assert!(v["kappa_m"][j].is_null());
    assert_eq!(v["pieces"][1]["first"], j);
    assert!(v["pieces"][0]["A"].as_f64().is_some_and(|a| a < 0.0));
    assert!(
        v["psi"]
            .as_f64()
            .is_some_and(|p| (p - res.psi).abs() == 0.0)
    );
}

/// A path whose first segment is a straight line written as a cubic with its handles on its end
/// points (tango-edit-find.svg curve 1): its speed vanishes at both ends, so it is a piece of its
/// own, and that piece is straight. The construction says so; it used to invert the piece's
/// zero affine arc length table, evaluate f(NaN) and report "non-finite input", as if the file
/// held a NaN. A second path, the same with a curved first segment, is constructed.
#[test]
fn straight_cubic_piece_is_a_clear_error_not_a_nan() {
    let v = |x: f64, y: f64| DVec2::new(x, y);
    let (a, b) = (v(38.252_52, -40.446_67), v(38.252_52, -47.553_43));
    let rest = [
        Bezier::new(vec![
            b,
            v(41.345_96, -47.566_81),
            v(45.730_96, -45.961_17),
            v(45.730_96, -43.999_59),
        ]),
        Bezier::new(vec![
            v(45.730_96, -43.999_59),
            v(45.730_96, -42.038_02),
            v(42.278_91, -40.446_67),
            a,
        ]),
    ];
    let mut segs = vec![Bezier::new(vec![a, a, b, b]).expect("cubic")];
    segs.extend(rest.iter().cloned().map(|s| s.expect("cubic")));
    let path = conica::geom::path::Path::from_beziers(segs, false).expect("path");
    match affine_arc_length_polyline(&path, &AalParams::new(40)) {
        Err(GeomError::Degenerate(d)) => assert!(
            matches!(
                d,
                Degenerate::StraightPiece { .. } | Degenerate::NearlyStraight { .. }
            ),
            "{d}"
        ),
        other => panic!("expected a straight-piece error, got {other:?}"),
    }
    // With the first segment bent outwards (same ends, handles off the line) it constructs.
    let mut segs = vec![Bezier::new(vec![a, v(35.0, -42.0), v(35.0, -46.0), b]).expect("cubic")];
    segs.extend(rest.iter().cloned().map(|s| s.expect("cubic")));
    let path = conica::geom::path::Path::from_beziers(segs, false).expect("path");
    let p = affine_arc_length_polyline(&path, &AalParams::new(40)).expect("constructs");
    assert!(p.vertices.iter().all(|q| q.is_finite()));
}

/// Where the construction fails on a curve with a corner, the error says where the corner is
/// (the construction follows a curve without corners); a failure on a curve without one, or on
/// a straight piece, says nothing of corners.
#[test]
fn failure_at_a_corner_names_the_corner() {
    let v = |x: f64, y: f64| DVec2::new(x, y);
    // Two parabolic arcs meeting at (0, 6) at an angle: the construction runs past the first
    // arc's end.
    let s0 = Bezier::new(vec![v(0.0, 0.0), v(5.0, 2.0), v(0.0, 6.0)]).expect("quad");
    let s1 = Bezier::new(vec![v(0.0, 6.0), v(2.0, 11.0), v(-3.0, 15.0)]).expect("quad");
    let path = conica::geom::path::Path::from_beziers(vec![s0, s1], false).expect("path");
    match affine_arc_length_polyline(&path, &AalParams::new(20)) {
        Err(GeomError::Degenerate(Degenerate::AtCorners { corners, .. })) => {
            assert_eq!(corners.len(), 1, "{corners:?}");
            assert!((corners[0] - 1.0).abs() < 1e-12, "{corners:?}");
        }
        other => panic!("expected an error naming the corner, got {other:?}"),
    }
    // The same first arc alone constructs: the corner was the trouble.
    let alone = Bezier::new(vec![v(0.0, 0.0), v(5.0, 2.0), v(0.0, 6.0)]).expect("quad");
    assert!(affine_arc_length_polyline(&alone, &AalParams::new(10)).is_ok());
}

/// Käferböck 4.4 allocates each piece's edges in proportion to its affine length; an inflection
/// near an end then leaves the end piece a single edge, with no vertex triple (no area A) of its
/// own. `min_piece_edges = 2` gives it two, whose area has the sign of the curve's own bend
/// there, so the polyline as a B-spline's control polygon changes sign at the inflection and its
/// only curvature jumps are the two joints around the shared vertex (issue 13, item 7).
#[test]
fn an_inflection_near_an_end_gets_an_end_piece_of_two_edges_on_request() {
    // x = t, y = (t − a)³ on [0, 1]: det(f', f'') = 6 (t − a), one inflection at t = a.
    let a = 0.03;
    let (c0, c1, c2, c3) = (-a * a * a, 3.0 * a * a, -3.0 * a, 1.0);
    let y = [
        c0,
        c0 + c1 / 3.0,
        c0 + 2.0 * c1 / 3.0 + c2 / 3.0,
        c0 + c1 + c2 + c3,
    ];
    let curve = bez(&[
        (0.0, y[0]),
        (1.0 / 3.0, y[1]),
        (2.0 / 3.0, y[2]),
        (1.0, y[3]),
    ]);
    let n = 20;
    // The pieces' affine lengths ∫ |6 (t − a)|^(1/3) dt ∝ a^(4/3) and (1 − a)^(4/3): n_1 rounds
    // to 0, so the paper's allocation (at least one edge) gives one.
    let share = a.powf(4.0 / 3.0) / (a.powf(4.0 / 3.0) + (1.0 - a).powf(4.0 / 3.0));
    assert!((n as f64 * share).round() == 0.0);
    let plain = affine_arc_length_polyline(&curve, &AalParams::new(n)).expect("polyline");
    assert_eq!(plain.pieces.len(), 2);
    assert_eq!(plain.pieces[0].last - plain.pieces[0].first, 1);

    let mut params = AalParams::new(n);
    params.min_piece_edges = 2;
    let res = affine_arc_length_polyline(&curve, &params).expect("polyline");
    assert_eq!(res.pieces.len(), 2);
    assert_eq!(res.pieces[0].last - res.pieces[0].first, 2);
    let x = &res.vertices;
    assert_eq!(x.len(), n + 1);
    let area = |j: usize| det(x[j] - x[j - 1], x[j + 1] - x[j]);
    // The end piece's own area bends as the curve does before the inflection (6 (0 − a) < 0),
    // the second piece's the other way.
    assert!(area(1) < 0.0, "A_1 = {}", area(1));
    for j in 3..n {
        assert!(area(j) > 0.0, "A_{j} = {}", area(j));
    }
    // As a B-spline: the two joints around the shared vertex x_2 are inflection joints, the
    // others continuous.
    let b = conica::geom::bspline::QuadraticBSpline::new(x.clone()).expect("bspline");
    let kinds = b.joint_kinds().expect("joints");
    use conica::geom::bspline::JointKind;
    for (i, j) in kinds.iter().enumerate() {
        let want = if i < 2 {
            JointKind::Inflection
        } else {
            JointKind::Continuous
        };
        assert_eq!(j.kind, want, "joint {} ({:?})", j.joint.t, j.joint);
    }
}

/// Affine arc length of the spiral f(t) = (t cos t / 3 + 5, t sin t / 3 − 6) from t0 to t1:
/// det(f', f'') = (2 + t²)/9 in closed form, so ∫ ((2 + t²)/9)^(1/3) dt (composite Simpson,
/// 2000 panels: exact to ~1e-12 on these intervals).
fn spiral_affine_len(t0: f64, t1: f64) -> f64 {
    let d = |t: f64| ((2.0 + t * t) / 9.0).cbrt();
    let m = 2000;
    let h = (t1 - t0) / m as f64;
    let mut s = d(t0) + d(t1);
    for i in 1..m {
        s += d(t0 + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

#[test]
fn spiral_from_its_centre_over_three_turns_gets_a_polyline() {
    // Regression: the spiral from its centre over [0, 6π] gave no polyline for n = 8..60
    // ("vertices run past the curve's end"). With A = (S/n)³ the equal-area edges near the centre,
    // where the affine curvature is large against the edges, are longer than |A|^(1/3), and every
    // t1 of the search ended the polygon more than an edge past the end. Each polyline here is
    // checked against the curve itself: its vertices lie on f, consecutive areas are equal, its
    // inner edges have equal affine arc length (closed-form density, quadrature) to the
    // construction's ~10 %, and it ends within half an edge of f(6π).
    let f = conica::geom::formula::FormulaCurve::new(
        "t*cos(t)/3+5",
        "t*sin(t)/3-6",
        (0.0, 6.0 * std::f64::consts::PI),
    )
    .expect("formula");
    let end = 6.0 * std::f64::consts::PI;
    let on_f = |t: f64| DVec2::new(t * t.cos() / 3.0 + 5.0, t * t.sin() / 3.0 - 6.0);
    for n in 42..=60 {
        let res = affine_arc_length_polyline(&f, &AalParams::new(n))
            .unwrap_or_else(|e| panic!("n = {n}: {e}"));
        assert_eq!(res.vertices.len(), n + 1, "n = {n}");
        assert_eq!(res.pieces.len(), 1, "n = {n}");
        let a = res.pieces[0].a;
        let edge = a.abs().cbrt();
        for (i, (x, &t)) in res.vertices.iter().zip(&res.params).enumerate() {
            // f̃ interpolates f at 3n + 1 samples: within 1e-4 of the curve's size (≈ 12.6).
            let miss = (*x - on_f(t)).length();
            assert!(miss < 1.3e-3, "n = {n}, x_{i}: {miss} from f({t})");
        }
        for i in 1..n {
            let (p, q, r) = (res.vertices[i - 1], res.vertices[i], res.vertices[i + 1]);
            let ai = det(q - p, r - q);
            assert!(
                (ai - a).abs() <= 1e-9 * a.abs(),
                "n = {n}, A_{i} = {ai} vs {a}"
            );
        }
        for i in 1..n - 1 {
            let s = spiral_affine_len(res.params[i], res.params[i + 1]) / edge;
            assert!((s - 1.0).abs() < 0.12, "n = {n}, edge {i}: {s} edges long");
        }
        let tail = spiral_affine_len(res.params[n].min(end), end) / edge;
        assert!(tail.abs() < 0.5, "n = {n}: ends {tail} edges before f(6π)");
    }
    // Coarser, the inner turn is too much for an equal-area polygon: at n = 8 one edge would
    // turn the tangent by S/(8 (2/9)^(1/3)) ≈ 8 rad there. That stays a clear error.
    let e = affine_arc_length_polyline(&f, &AalParams::new(8)).expect_err("n = 8");
    assert!(
        matches!(&e, GeomError::Degenerate(d) if d.is_construction_failure()),
        "{e}"
    );
}

//! Smooth Euclidean and affine invariants against closed forms and against each other.

use conica::geom::bernstein;
use conica::geom::critical::{cusps, inflections, sextactic_points};
use conica::geom::curve::{Derivs, FnCurve, MAX_DERIV};
use conica::geom::invariants::*;
use conica::geom::{Bezier, ConicKind, ParamCurve};
use glam::{DAffine2, DVec2};

fn ellipse(a: f64, b: f64, sign: f64) -> FnCurve<impl Fn(f64, usize) -> Derivs> {
    FnCurve {
        domain: (0.0, std::f64::consts::TAU),
        f: move |t: f64, _order: usize| {
            let mut d = [DVec2::ZERO; MAX_DERIV + 1];
            // d^k/dt^k (cos t, sin t) = (cos(t + kπ/2), sin(t + kπ/2)).
            for (k, slot) in d.iter_mut().enumerate() {
                let s = t + k as f64 * std::f64::consts::FRAC_PI_2;
                *slot = DVec2::new(a * s.cos(), sign * b * s.sin());
            }
            d
        },
    }
}

/// Bézier from power-basis polynomials x(u), y(u) (ascending coefficients, same length).
fn bezier_from_power(x: &[f64], y: &[f64]) -> Bezier {
    let bx = bernstein::from_power(x);
    let by = bernstein::from_power(y);
    Bezier::new(
        bx.iter()
            .zip(&by)
            .map(|(&x, &y)| DVec2::new(x, y))
            .collect(),
    )
    .expect("finite")
}

fn random_bezier(seed: u64, degree: usize) -> Bezier {
    let mut s = seed;
    let mut rnd = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    Bezier::new(
        (0..=degree)
            .map(|i| DVec2::new(i as f64 + 0.3 * rnd(), 2.0 * rnd()))
            .collect(),
    )
    .expect("finite")
}

#[test]
fn ellipse_affine_curvature_both_orientations() {
    for &(a, b) in &[(1.0f64, 1.0f64), (3.0, 0.5), (0.2, 7.0)] {
        let expect = (a * b).powf(-2.0 / 3.0);
        for sign in [1.0, -1.0] {
            let e = ellipse(a, b, sign);
            for i in 0..20 {
                let t = 0.3 * i as f64;
                let k = affine_curvature(&e, t);
                assert!(
                    ((k - expect) / expect).abs() < 1e-12,
                    "a={a} b={b} sign={sign}: {k} vs {expect}"
                );
                let kp = affine_curvature_prop_2_3(&e.derivs(t, 4));
                assert!(((kp - expect) / expect).abs() < 1e-12);
                assert!(affine_curvature_dr(&e, t).abs() < 1e-10 * expect);
                // The affine evolute of an ellipse is its centre.
                let c = smooth_affine_evolute(&e, t).expect("k > 0");
                assert!(c.length() < 1e-11 * a.max(b), "{c}");
                // Euclidean curvature closed form: ab / (a² sin² + b² cos²)^(3/2), signed.
                let kap =
                    sign * a * b / (a * a * t.sin().powi(2) + b * b * t.cos().powi(2)).powf(1.5);
                assert!((euclidean_curvature(&e, t) - kap).abs() < 1e-12 * kap.abs());
            }
            // Affine arc length of the whole ellipse: 2π (ab)^(1/3), signed by orientation.
            let r = affine_arc_length(&e, 0.0, std::f64::consts::TAU, 1e-13);
            let exact = sign * std::f64::consts::TAU * (a * b).cbrt();
            assert!(((r - exact) / exact).abs() < 1e-12, "{r} vs {exact}");
            // Euclidean length of the circle case.
            if a == b {
                let s = arc_length(&e, 0.0, std::f64::consts::TAU, 1e-13);
                assert!((s - std::f64::consts::TAU * a).abs() < 1e-12 * a);
            }
        }
    }
}

#[test]
fn prop_2_3_agrees_with_euclidean_form_and_q_form() {
    // Three independent formulas: Prop. 2.3 in φ, the D/Q rewriting, and the remark's
    // (9κ⁴ − 5κ_s² + 3κκ_ss)/(9κ^(8/3)) from Euclidean curvature derivatives.
    for seed in 0..40 {
        let b = random_bezier(seed, 3 + (seed as usize % 6));
        let infl = inflections(&b);
        for i in 1..40 {
            let t = i as f64 / 40.0;
            if infl.iter().any(|&s| (s - t).abs() < 0.02) || b.deriv(t).length() < 1e-3 {
                continue;
            }
            let d = b.derivs(t, 5);
            let k1 = affine_curvature_prop_2_3(&d);
            let k2 = affine_local(&d).k;
            let (kap, ks, kss) = euclidean_curvature_derivs(&d);
            let k3 =
                (9.0 * kap.powi(4) - 5.0 * ks * ks + 3.0 * kap * kss) / (9.0 * kap.cbrt().powi(8));
            let scale = k1.abs().max(k2.abs()).max(1e-3);
            assert!(
                (k1 - k2).abs() < 1e-9 * scale,
                "seed {seed} t {t}: {k1} {k2}"
            );
            assert!(
                (k1 - k3).abs() < 1e-8 * scale,
                "seed {seed} t {t}: {k1} {k3}"
            );
            assert!((euclidean_curvature_ds(&b, t) - ks).abs() <= 1e-12 * ks.abs().max(1.0));
        }
    }
}

#[test]
fn dk_dr_matches_the_derivative_along_affine_arc_length() {
    // Independent: central difference of k divided by the affine arc length integral.
    for seed in 0..10 {
        let b = random_bezier(100 + seed, 6);
        let infl = inflections(&b);
        for i in 2..19 {
            let t = i as f64 / 20.0;
            if infl.iter().any(|&s| (s - t).abs() < 0.05) {
                continue;
            }
            let fd_h = |h: f64| {
                let dk = affine_curvature(&b, t + h) - affine_curvature(&b, t - h);
                dk / affine_arc_length(&b, t - h, t + h, 1e-14)
            };
            // Richardson extrapolation of the central difference (error O(h⁴)).
            let fd = (4.0 * fd_h(5e-5) - fd_h(1e-4)) / 3.0;
            let an = affine_curvature_dr(&b, t);
            assert!(
                (fd - an).abs() < 1e-7 * an.abs().max(1.0),
                "seed {seed} t {t}: {fd} vs {an}"
            );
        }
    }
}

#[test]
fn degree_elevated_parabola_has_zero_affine_curvature() {
    let mut b = Bezier::new(vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(1.0, 3.0),
        DVec2::new(4.0, -1.0),
    ])
    .expect("finite");
    for _ in 0..6 {
        b = b.elevate();
    }
    assert_eq!(b.degree(), 8);
    for i in 0..=20 {
        let t = i as f64 / 20.0;
        let k = affine_curvature(&b, t);
        assert!(k.abs() < 1e-9, "{k}");
        let (conic, kind) = osculating_conic(&b, t).expect("regular");
        assert_eq!(kind, ConicKind::Parabola);
        // The osculating conic of a parabola is the parabola itself.
        for j in 0..=10 {
            let p = b.eval(j as f64 / 10.0);
            assert!(conic.value(p).abs() < 1e-9 * conic.gradient(p).length().max(1.0));
        }
    }
    // Every point of a conic is sextactic: none is reported as an isolated one.
    assert!(
        sextactic_points(&b).is_empty(),
        "{:?}",
        sextactic_points(&b)
    );
    assert!(inflections(&b).is_empty());
}

#[test]
fn affine_arc_length_of_a_parabola_is_exact() {
    // (u, c u²): det(f', f'') = 2c, so r = (2c)^(1/3) (u1 − u0).
    let c = 1.7;
    let b = bezier_from_power(&[0.0, 1.0, 0.0], &[0.0, 0.0, c]);
    let r = affine_arc_length(&b, 0.1, 0.9, 1e-13);
    let exact = (2.0 * c).cbrt() * 0.8;
    assert!(((r - exact) / exact).abs() < 1e-13);
}

#[test]
fn osculating_conic_has_five_point_contact() {
    let b = random_bezier(7, 5);
    let infl = inflections(&b);
    for i in 1..10 {
        let t = i as f64 / 10.0;
        if infl.iter().any(|&s| (s - t).abs() < 0.05) {
            continue;
        }
        let (conic, kind) = osculating_conic(&b, t).expect("regular");
        let k = affine_curvature(&b, t);
        // Its affine curvature (Prop. 2.4) is the curve's.
        let kc = conic.affine_curvature().expect("non-degenerate");
        assert!((kc - k).abs() < 1e-8 * k.abs().max(1.0), "{kc} vs {k}");
        assert_eq!(
            kind,
            if k > 0.0 {
                ConicKind::Ellipse
            } else {
                ConicKind::Hyperbola
            }
        );
        assert_eq!(conic.kind(), kind);
        // Centre on the smooth affine evolute.
        let c = conic.centre().expect("central");
        let ev = smooth_affine_evolute(&b, t).expect("k ≠ 0");
        assert!((c - ev).length() < 1e-7 * ev.length().max(1.0));
        // Contact order: distance of f(t + h) to the conic ~ h⁵ (ratio 2⁵ = 32 when h halves).
        let dist = |h: f64| {
            let p = b.eval(t + h);
            conic.value(p).abs() / conic.gradient(p).length()
        };
        let ratio = dist(0.02) / dist(0.01);
        assert!(ratio > 24.0 && ratio < 40.0, "t {t}: ratio {ratio}");
    }
}

#[test]
fn inflections_of_a_polynomial_graph_are_the_roots_of_p2() {
    // x = u, y = p(u): det(f', f'') = p''(u). Plant p'' = 20 (u − 0.2)(u − 0.5)(u − 0.85).
    let (r1, r2, r3) = (0.2, 0.5, 0.85);
    // p'' = 20(u³ − s1 u² + s2 u − s3): integrate twice.
    let s1 = r1 + r2 + r3;
    let s2 = r1 * r2 + r1 * r3 + r2 * r3;
    let s3 = r1 * r2 * r3;
    let y = [
        0.0,
        0.0,
        -20.0 * s3 / 2.0,
        20.0 * s2 / 6.0,
        -20.0 * s1 / 12.0,
        20.0 / 20.0,
    ];
    let x = [0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
    let b = bezier_from_power(&x, &y);
    let infl = inflections(&b);
    assert_eq!(infl.len(), 3, "{infl:?}");
    for (got, want) in infl.iter().zip([r1, r2, r3]) {
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    }
    // The affine map invariance: the same parameters after any non-singular map.
    let m = DAffine2::from_cols_array(&[0.3, -2.0, 1.0, 0.5, 7.0, -3.0]);
    let mi = inflections(&b.transformed(&m));
    assert_eq!(
        mi.len(),
        3,
        "the mapped curve has the same inflections: {mi:?}"
    );
    for (a, b) in mi.iter().zip(&infl) {
        assert!((a - b).abs() < 1e-11);
    }
}

#[test]
fn sextactic_points_polynomial_method_matches_grid_method() {
    // The same curve once with its Bernstein structure and once as a plain closure curve
    // (grid bracketing of dk/dr): two independent algorithms.
    for seed in 0..12 {
        let b = random_bezier(200 + seed, 5 + (seed as usize % 4));
        let bb = b.clone();
        let plain = FnCurve {
            domain: (0.0, 1.0),
            f: move |t: f64, o: usize| bb.derivs(t, o),
        };
        let exact = sextactic_points(&b);
        let grid = sextactic_points(&plain);
        assert_eq!(
            exact.len(),
            grid.len(),
            "seed {seed}: {exact:?} vs {grid:?}"
        );
        for (a, g) in exact.iter().zip(&grid) {
            assert!((a - g).abs() < 1e-8, "seed {seed}: {a} vs {g}");
            // And dk/dr really vanishes there.
            let dk = affine_curvature_dr(&b, *a);
            let k = affine_curvature(&b, *a);
            assert!(dk.abs() < 1e-6 * k.abs().max(1.0), "{dk}");
        }
        let ei = inflections(&b);
        let gi = inflections(&plain);
        assert_eq!(ei.len(), gi.len(), "seed {seed}");
        for (a, g) in ei.iter().zip(&gi) {
            assert!((a - g).abs() < 1e-10);
        }
    }
}

#[test]
fn cusp_is_not_an_inflection() {
    // ((u − ½)², (u − ½)³): a cusp at u = ½, det(f', f'') = 6 (u − ½)² ≥ 0.
    let b = bezier_from_power(&[0.25, -1.0, 1.0, 0.0], &[-0.125, 0.75, -1.5, 1.0]);
    assert!(inflections(&b).is_empty(), "{:?}", inflections(&b));
    let c = cusps(&b);
    assert_eq!(c.len(), 1);
    assert!((c[0] - 0.5).abs() < 1e-9);
    // Curvature is NaN/inf exactly at the cusp, finite elsewhere; nothing panics.
    assert!(!euclidean_curvature(&b, 0.5).is_finite());
    assert!(euclidean_curvature(&b, 0.3).is_finite());
    assert!(osculating_conic(&b, 0.5).is_none());
}

#[test]
fn straight_line_and_coincident_points() {
    let line = Bezier::new(vec![
        DVec2::ZERO,
        DVec2::new(1.0, 1.0),
        DVec2::new(2.0, 2.0),
        DVec2::new(3.0, 3.0),
    ])
    .expect("finite");
    assert!(inflections(&line).is_empty());
    assert!(sextactic_points(&line).is_empty());
    assert_eq!(euclidean_curvature(&line, 0.5), 0.0);
    assert!(osculating_conic(&line, 0.5).is_none());
    assert!(smooth_affine_evolute(&line, 0.5).is_none());
    assert!((arc_length(&line, 0.0, 1.0, 1e-12) - 3.0 * 2f64.sqrt()).abs() < 1e-12);
    let point = Bezier::new(vec![DVec2::ONE; 4]).expect("finite");
    assert!(inflections(&point).is_empty());
    assert!(sextactic_points(&point).is_empty());
    assert_eq!(arc_length(&point, 0.0, 1.0, 1e-12), 0.0);
    assert!(!affine_curvature(&point, 0.5).is_finite());
}

#[test]
fn noise_integrands_stop_within_the_split_budget() {
    use conica::geom::numeric::{MAX_SPLITS, integrate};
    // Rounding-level noise never meets a relative tolerance: the budget ends the subdivision.
    let mut evals = 0usize;
    let v = integrate(
        |t| {
            evals += 1;
            let h = (t * 1e9).sin() * 43_758.545_312_3;
            (h - h.floor() - 0.5) * 1e-15
        },
        0.0,
        1.0,
        1e-12,
        0.0,
    );
    assert!(v.is_finite() && v.abs() < 1e-15);
    // 10 points per rule; the whole interval, then two halves per popped interval.
    assert!(
        evals <= 10 + 20 * (2 * MAX_SPLITS + 1),
        "{evals} evaluations"
    );
}

#[test]
fn straight_cubic_with_coincident_controls_has_near_zero_affine_length() {
    // A line drawn as C p0 p0 p3 p3 (found in a real SVG): det(f', f'') is rounding noise.
    let b = Bezier::new(vec![
        DVec2::new(44.658248233489, 42.387114046755),
        DVec2::new(44.658248233489, 42.387114046755),
        DVec2::new(37.498547520129996, 36.226979923908),
        DVec2::new(37.498547520129996, 36.226979923908),
    ])
    .expect("bezier");
    let len = (b.eval(1.0) - b.eval(0.0)).length();
    let r = total_affine_arc_length(&b, 0.0, 1.0, DEFAULT_ACCURACY);
    assert!(r.is_finite() && r < 1e-3 * len.powf(2.0 / 3.0), "{r}");
    assert!((arc_length(&b, 0.0, 1.0, DEFAULT_ACCURACY) - len).abs() < 1e-9 * len);
}

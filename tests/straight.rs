//! Straight stretches (issue 13, item 3): every curve kind with a straight stretch reports no
//! inflection, sextactic point or cusp on it (the tolerance follows the curve, not an absolute
//! 0), `info` calls a straight curve straight, the polyline and the fit give their straight-piece
//! results, and a tiny true bend keeps its real inflection.

use conica::geom::bspline::QuadraticBSpline;
use conica::geom::conic_path::{ConicPath, ConicPiece};
use conica::geom::critical::{
    cusps, inflections, is_straight, sextactic_points, straight_stretches,
};
use conica::geom::formula::FormulaCurve;
use conica::geom::path::Path;
use conica::geom::{AnyCurve, Bezier, ParamCurve};
use glam::DVec2;

fn formula(f: &str, range: &str) -> AnyCurve {
    FormulaCurve::parse(f, range).expect("formula").into()
}

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

/// Whether `t` lies in one of the stretches (grid stretches end within two grid steps of the
/// true end).
fn within(stretches: &[(f64, f64)], a: f64, b: f64, slack: f64) -> bool {
    stretches
        .iter()
        .any(|&(s0, s1)| s0 <= a + slack && s1 >= b - slack)
}

#[test]
fn straight_formulas_have_no_noise_inflections() {
    // The curve: 4 094 "inflections" before, from the rounding noise of det(f', f'').
    for (f, range) in [
        ("t; 2*t", "0, 3"),
        ("3*t - 1; 1 - t/7", "-2, 5"),
        // Straight in a parametrisation with f'' ≠ 0 (f'' ∥ f'): D is rounding noise.
        ("t^3 + t; 2*t^3 + 2*t", "-1, 1"),
        ("exp(t); 2*exp(t) + 1", "0, 2"),
        ("0.1*t + 1e6; 0.3*t - 2e6", "0, 10"),
        ("1e-9*t; 3e-9*t", "0, 1"),
    ] {
        let c = formula(f, range);
        assert!(inflections(&c).is_empty(), "{f}: {:?}", inflections(&c));
        assert!(
            sextactic_points(&c).is_empty(),
            "{f}: sextactic {:?}",
            sextactic_points(&c)
        );
        assert!(cusps(&c).is_empty(), "{f}: cusps {:?}", cusps(&c));
        assert!(is_straight(&c), "{f}: {:?}", straight_stretches(&c));
    }
}

#[test]
fn a_tiny_true_bend_keeps_its_inflection() {
    // t; 2t + 1e-6 t³: D = det((1, 2 + 3e-6 t²), (0, 6e-6 t)) = 6e-6 t, one zero at t = 0 with a
    // sign change (the bend is 1e-6 of the size: far above rounding).
    for range in ["-3, 3", "-1.3, 3", "-0.77, 0.5"] {
        let c = formula("t; 2*t + 1e-6*t^3", range);
        let infl = inflections(&c);
        assert_eq!(infl.len(), 1, "{range}: {infl:?}");
        assert!(infl[0].abs() < 1e-12, "{range}: at {}", infl[0]);
        assert!(!is_straight(&c));
        assert!(
            straight_stretches(&c).is_empty(),
            "{range}: {:?}",
            straight_stretches(&c)
        );
    }
    // On [0, 3] the zero is the end of the domain: no inflection inside.
    assert!(inflections(&formula("t; 2*t + 1e-6*t^3", "0, 3")).is_empty());
}

#[test]
fn a_formula_with_a_straight_middle_has_no_inflection_on_it() {
    // max(u, 0) = (u + |u|)/2: y = max(t − 1, 0)³ ± max(−1 − t, 0)³ is straight on [−1, 1]; the
    // bends on either side curve the same way (+) or opposite ways (−).
    let m = |u: &str| format!("((({u}) + abs({u}))/2)");
    for (sign, bends_agree) in [("+", true), ("-", false)] {
        let f = format!("t; {}^3 {sign} {}^3", m("t - 1"), m("-1 - t"));
        let c = formula(&f, "-2, 2");
        let st = straight_stretches(&c);
        assert!(within(&st, -1.0, 1.0, 2.0 * 4.0 / 4096.0), "{f}: {st:?}");
        let infl = inflections(&c);
        assert!(
            infl.iter().all(|t| !(-1.0..=1.0).contains(t)),
            "{f}: inflections on the straight stretch: {infl:?}"
        );
        assert!(
            infl.is_empty(),
            "{f} (bends agree: {bends_agree}): {infl:?}"
        );
        let sext = sextactic_points(&c);
        assert!(
            sext.iter().all(|t| !(-1.0..=1.0).contains(t)),
            "{f}: {sext:?}"
        );
        assert!(!is_straight(&c), "{f}: {st:?} {:?}", c.eval(-1.5));
    }
}

#[test]
fn straight_beziers_paths_bsplines_and_conic_lines() {
    // A cubic whose collinear control points are not exactly representable (D is rounding).
    let b: AnyCurve = Bezier::new(vec![v(0.0, 0.0), v(0.1, 0.3), v(0.2, 0.6), v(0.7, 2.1)])
        .expect("bezier")
        .into();
    assert!(inflections(&b).is_empty() && sextactic_points(&b).is_empty());
    assert!(is_straight(&b));
    assert_eq!(straight_stretches(&b), vec![(0.0, 1.0)]);

    // A path: a bend, a line, a bend the other way.
    let segs = vec![
        Bezier::new(vec![v(0.0, 1.0), v(0.3, 0.2), v(1.0, 0.0)]).expect("quad"),
        Bezier::new(vec![v(1.0, 0.0), v(4.0, 0.0)]).expect("line"),
        Bezier::new(vec![v(4.0, 0.0), v(4.7, 0.0), v(5.0, -1.0)]).expect("quad"),
    ];
    let p: AnyCurve = Path::from_beziers(segs, false).expect("path").into();
    let st = straight_stretches(&p);
    assert_eq!(st.len(), 1, "{st:?}");
    let (s0, s1) = st[0];
    assert!(
        (p.eval(s0) - v(1.0, 0.0)).length() < 1e-12 && (p.eval(s1) - v(4.0, 0.0)).length() < 1e-12
    );
    assert!(inflections(&p).iter().all(|t| *t <= s0 || *t >= s1));
    assert!(
        inflections(&p).is_empty(),
        "a line between the bends: {:?}",
        inflections(&p)
    );
    assert!(!is_straight(&p));

    // A quadratic B-spline whose polygon has four collinear vertices in the middle: spans 1 and
    // 2 (each on three collinear vertices) are straight.
    let bs: AnyCurve = QuadraticBSpline::new(vec![
        v(0.0, 1.0),
        v(1.0, 0.0),
        v(2.0, 0.0),
        v(3.0, 0.0),
        v(4.0, 0.0),
        v(5.0, -1.0),
    ])
    .expect("bspline")
    .into();
    assert_eq!(straight_stretches(&bs), vec![(1.0, 2.0), (2.0, 3.0)]);
    assert!(inflections(&bs).is_empty(), "{:?}", inflections(&bs));
    assert!(sextactic_points(&bs).iter().all(|t| *t <= 1.0 || *t >= 3.0));

    // A conic chain with a line between two arcs: the line is a straight stretch.
    let sp = {
        let ell = formula("cos(t); sin(t)", "0.3, 1.2");
        conica::geom::conic_spline::optimal_conic_spline(
            &ell,
            conica::geom::conic_spline::Tolerance::Absolute(1e-4),
        )
        .expect("spline")
    };
    let arcs = ConicPath::from_spline(&sp).expect("conic path");
    let mut pieces: Vec<ConicPiece> = arcs.pieces().to_vec();
    let end = arcs.eval(arcs.domain().1);
    let far = end + DVec2::new(-3.0, 3.0);
    pieces.push(ConicPiece::Line { p0: end, p2: far });
    let conic: AnyCurve = ConicPath::new(pieces)
        .expect("conic path with a line")
        .into();
    let st = straight_stretches(&conic);
    assert_eq!(st.len(), 1, "{st:?}");
    assert!((conic.eval(st[0].1) - far).length() < 1e-12);
    assert!(inflections(&conic).is_empty());
}

/// `conica info` says a straight formula is straight (like a collinear Bézier), `polyline`
/// fails with the straight-curve reason, `fit` gives one line.
#[test]
fn the_cli_calls_straight_curves_straight() {
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_conica"))
            .args(args)
            .output()
            .expect("run conica");
        (
            out.status.success(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    for input in [
        vec!["--expr", "t; 2*t", "--range", "0,3"],
        vec!["--bezier", "0,0 1,1 2,2 3,3"],
    ] {
        let mut args = vec!["info"];
        args.extend(&input);
        let (ok, out, err) = run(&args);
        assert!(ok, "{err}");
        assert!(out.contains("inflections: 0"), "{out}");
        assert!(out.contains("straight: the whole curve"), "{out}");
        let mut args = vec!["polyline"];
        args.extend(&input);
        let (ok, _, err) = run(&args);
        assert!(!ok && err.contains("straight"), "{err}");
        let mut args = vec!["fit", "--kind", "conic", "--tolerance", "1e-3"];
        args.extend(&input);
        let (ok, out, err) = run(&args);
        assert!(ok, "{err}");
        assert!(out.starts_with("1 arcs") && out.contains(": line"), "{out}");
    }
}

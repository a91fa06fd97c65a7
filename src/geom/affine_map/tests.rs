//! Tests of the affine maps: equi-affine invariance of the affine arc length and of the affine
//! arc length polyline (issue 17, test 5), the scaling laws under det ≠ 1 against closed forms,
//! exact quarter turns, and the refused maps.

use glam::{DAffine2, DMat2, DVec2};

use super::*;
use crate::geom::ParamCurve;
use crate::geom::aal::{AalParams, affine_arc_length_polyline};
use crate::geom::conic_arc::{ConicArc, EndFrame};
use crate::geom::conic_path::{ConicPath, ConicPiece};
use crate::geom::invariants::{affine_arc_length, affine_curvature};

/// xorshift64* in [0, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// A random map with det A = 1 (and det > 0 kept by swapping columns), entries of size ~1..3,
/// and a random translation.
fn random_equi_affine(rng: &mut Rng) -> DAffine2 {
    loop {
        let mut a = DMat2::from_cols(
            DVec2::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0)),
            DVec2::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0)),
        );
        if a.determinant() < 0.0 {
            a = DMat2::from_cols(a.y_axis, a.x_axis);
        }
        let d = a.determinant();
        if d > 0.3 {
            let a = a * (1.0 / d.sqrt());
            let b = DVec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0));
            return DAffine2::from_mat2_translation(a, b);
        }
    }
}

fn pt(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

/// The quarter of the ellipse x²/a² + y²/b² = 1 from (a, 0) to (0, b) as one conic arc.
fn ellipse_quarter(a: f64, b: f64) -> ConicPath {
    let f = EndFrame::new(pt(a, 0.0), pt(0.0, 1.0), pt(0.0, b), pt(-1.0, 0.0)).expect("frame");
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let mu = f.mu_through(pt(a * s, b * s)).expect("mu");
    let arc = ConicArc::from_frame(&f, mu).expect("arc");
    ConicPath::new(vec![ConicPiece::Arc { arc }]).expect("conic path")
}

/// One curve of every kind (all convex or with known inflections, none straight).
fn curves() -> Vec<(&'static str, AnyCurve)> {
    let cubic =
        Bezier::new(vec![pt(0.0, 0.0), pt(1.0, 2.0), pt(3.0, 2.5), pt(4.0, 0.5)]).expect("cubic");
    let quintic = Bezier::new(vec![
        pt(0.0, 0.0),
        pt(1.0, 3.0),
        pt(3.0, 4.0),
        pt(6.0, 3.0),
        pt(7.0, 1.0),
        pt(6.5, -1.0),
    ])
    .expect("quintic");
    let path = Path::from_beziers(
        vec![
            Bezier::new(vec![pt(0.0, 0.0), pt(2.0, 0.5), pt(3.0, 2.0)]).expect("q"),
            Bezier::new(vec![pt(3.0, 2.0), pt(4.0, 3.5), pt(5.0, 3.0), pt(6.0, 1.0)]).expect("c"),
        ],
        false,
    )
    .expect("path");
    let bspline = QuadraticBSpline::new(vec![
        pt(0.0, 0.0),
        pt(1.0, 2.0),
        pt(3.0, 3.0),
        pt(5.0, 2.5),
        pt(6.0, 0.5),
    ])
    .expect("bspline");
    let formula = FormulaCurve::parse("2*cos(t); sin(t)", "0.3, 2.5").expect("formula");
    vec![
        ("cubic", cubic.into()),
        ("quintic", quintic.into()),
        ("path", path.into()),
        ("bspline", bspline.into()),
        ("formula", formula.into()),
        ("conic", ellipse_quarter(2.0, 1.0).into()),
    ]
}

fn aal(c: &AnyCurve) -> f64 {
    let (a, b) = c.domain();
    affine_arc_length(c, a, b, 1e-13)
}

fn extent(c: &AnyCurve) -> f64 {
    let (a, b) = c.domain();
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for i in 0..=64 {
        let p = c.eval(a + (b - a) * i as f64 / 64.0);
        lo = lo.min(p);
        hi = hi.max(p);
    }
    (hi - lo).length()
}

#[test]
fn equi_affine_maps_keep_the_affine_arc_length_of_every_kind() {
    let mut rng = Rng(0x5eed_1717);
    for trial in 0..8 {
        let m = random_equi_affine(&mut rng);
        assert!((m.matrix2.determinant() - 1.0).abs() < 1e-14);
        for (name, c) in curves() {
            let img = apply_map(&c, &m).expect("map");
            let (s0, s1) = (aal(&c), aal(&img));
            assert!(
                (s1 - s0).abs() <= 1e-9 * s0.abs(),
                "trial {trial}, {name}: affine length {s0} -> {s1}"
            );
        }
    }
}

#[test]
fn images_evaluate_as_the_map_of_the_points() {
    // Every kind but the conic path keeps its parametrisation: image(t) = A c(t) + b.
    let mut rng = Rng(42);
    let m = random_equi_affine(&mut rng);
    for (name, c) in curves() {
        let img = apply_map(&c, &m).expect("map");
        assert_eq!(img.kind_name(), c.kind_name());
        if name == "conic" {
            continue;
        }
        let (a, b) = c.domain();
        assert_eq!(img.domain(), (a, b), "{name}");
        for i in 0..=20 {
            let t = a + (b - a) * i as f64 / 20.0;
            let want = m.transform_point2(c.eval(t));
            let got = img.eval(t);
            assert!(
                (got - want).length() <= 1e-12 * (1.0 + want.length()),
                "{name} at t = {t}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn conic_images_lie_on_the_mapped_conic_with_the_mapped_ends() {
    let mut rng = Rng(7);
    let c = ellipse_quarter(2.0, 1.0);
    let arc = match c.pieces()[0] {
        ConicPiece::Arc { arc } => arc,
        ConicPiece::Line { .. } => unreachable!("an arc"),
    };
    for _ in 0..4 {
        let m = random_equi_affine(&mut rng);
        let img = match apply_map(&c.clone().into(), &m).expect("map") {
            AnyCurve::Conic { conic } => conic,
            other => panic!("kind {}", other.kind_name()),
        };
        let inv = m.inverse();
        let (a, b) = img.domain();
        assert!((img.eval(a) - m.transform_point2(pt(2.0, 0.0))).length() < 1e-12);
        assert!((img.eval(b) - m.transform_point2(pt(0.0, 1.0))).length() < 1e-12);
        for i in 0..=16 {
            // Back in the original frame the point is on x²/4 + y² = 1 (and on the arc's
            // pencil member).
            let q = inv.transform_point2(img.eval(a + (b - a) * i as f64 / 16.0));
            assert!((q.x * q.x / 4.0 + q.y * q.y - 1.0).abs() < 1e-12, "{q}");
            assert!(arc.q(q).abs() < 1e-12);
        }
    }
}

#[test]
fn equi_affine_maps_carry_the_aal_polyline_onto_the_images_polyline() {
    // Käferböck's construction is affinely invariant: sampling in affine arc length, the
    // replacement parabolas, the equal-area line construction and ψ (k_i are affine invariants)
    // all commute with the map. The golden-section search resolves t1 to 1e-9 of its bracket,
    // so the vertices agree to about that, relative to the curve's size.
    let mut rng = Rng(0xaa1);
    for trial in 0..3 {
        let m = random_equi_affine(&mut rng);
        for (name, c) in curves() {
            let img = apply_map(&c, &m).expect("map");
            let p = AalParams::new(12);
            let (Ok(a), Ok(b)) = (
                affine_arc_length_polyline(&c, &p),
                affine_arc_length_polyline(&img, &p),
            ) else {
                panic!("trial {trial}, {name}: no polyline");
            };
            assert_eq!(a.vertices.len(), b.vertices.len(), "{name}");
            let size = extent(&img);
            let worst = a
                .vertices
                .iter()
                .zip(&b.vertices)
                .map(|(x, y)| (m.transform_point2(*x) - *y).length())
                .fold(0.0, f64::max);
            assert!(
                worst <= 1e-7 * size,
                "trial {trial}, {name}: vertices differ by {worst:e} (size {size})"
            );
            // The discrete affine curvatures are invariants too.
            for (ka, kb) in a.k.iter().zip(&b.k) {
                if let (Some(ka), Some(kb)) = (ka, kb) {
                    assert!(
                        (ka - kb).abs() < 1e-6 * (1.0 + ka.abs()),
                        "{name}: k {ka} {kb}"
                    );
                }
            }
        }
    }
}

/// A map with det δ: a shear times diag(s, δ/s).
fn map_with_det(delta: f64) -> DAffine2 {
    let shear = DMat2::from_cols(pt(1.0, 0.0), pt(0.7, 1.0));
    let diag = DMat2::from_diagonal(pt(1.5, delta / 1.5));
    DAffine2::from_mat2_translation(shear * diag, pt(3.0, -2.0))
}

#[test]
fn affine_length_and_curvature_scale_by_the_papers_laws() {
    // Ghosh–Petitjean–Vegter (2.3) and (2.5): φ̃ = δ^(1/3) φ, k̃ = |δ|^(−2/3) k. Checked on every
    // kind at once (numerically integrated both ways), and on closed forms below.
    for delta in [8.0, 0.125, -27.0, 2.5] {
        let m = map_with_det(delta);
        assert!((m.matrix2.determinant() - delta).abs() < 1e-14 * delta.abs().max(1.0));
        let lf = affine_length_factor(&m);
        let kf = affine_curvature_factor(&m);
        assert!((lf - delta.cbrt()).abs() < 1e-15 * lf.abs());
        assert!((kf * lf * lf - 1.0).abs() < 1e-14);
        for (name, c) in curves() {
            let img = apply_map(&c, &m).expect("map");
            let (s0, s1) = (aal(&c), aal(&img));
            assert!(
                (s1 - lf * s0).abs() <= 1e-9 * s1.abs(),
                "δ = {delta}, {name}: {s1} vs {}",
                lf * s0
            );
            if name == "conic" {
                continue; // its parameter is not kept; its k is checked in closed form below.
            }
            let (a, b) = c.domain();
            for i in 1..8 {
                let t = a + (b - a) * i as f64 / 8.0;
                let (k0, k1) = (affine_curvature(&c, t), affine_curvature(&img, t));
                if !k0.is_finite() {
                    continue;
                }
                let tol = 1e-8 * (k1.abs() + kf * k0.abs()).max(1e-6);
                assert!(
                    (k1 - kf * k0).abs() <= tol,
                    "δ = {delta}, {name}, t = {t}: k {k1} vs {}",
                    kf * k0
                );
            }
        }
    }
}

#[test]
fn scaling_laws_hold_against_closed_forms() {
    // The ellipse (a cos t, b sin t): φ = (ab)^(1/3), so the affine length of [t0, t1] is
    // (ab)^(1/3) (t1 − t0) and k = (ab)^(−2/3) (Käferböck 2.2; an ellipse has constant affine
    // curvature). Its image under a map with det δ is an ellipse with a'b' = |δ| ab traversed
    // with the orientation sign(δ): length sign(δ) (|δ| ab)^(1/3) (t1 − t0), k = (|δ| ab)^(−2/3).
    let (ea, eb, t0, t1) = (2.0f64, 1.0f64, 0.3f64, 2.5f64);
    let f: AnyCurve = FormulaCurve::parse("2*cos(t); sin(t)", "0.3, 2.5")
        .expect("formula")
        .into();
    let quarter: AnyCurve = ellipse_quarter(ea, eb).into();
    // The quadratic Bézier p0, p1, p2: f' = 2((1 − u)(p1 − p0) + u(p2 − p1)), f'' = 2(p2 − 2p1 +
    // p0), so det(f', f'') = 4 det(p1 − p0, p2 − p1) is constant and the affine length is
    // (4 det(p1 − p0, p2 − p1))^(1/3); a parabola has k = 0.
    let (q0, q1, q2) = (pt(0.0, 0.0), pt(1.0, 2.0), pt(3.0, 0.5));
    let quad: AnyCurve = Bezier::new(vec![q0, q1, q2]).expect("quad").into();
    for delta in [1.0, 8.0, 0.125, -27.0, 2.5] {
        let m = map_with_det(delta);
        let ab = delta.abs() * ea * eb;
        let img = apply_map(&f, &m).expect("map");
        let want = delta.signum() * ab.cbrt() * (t1 - t0);
        assert!((aal(&img) - want).abs() < 1e-10 * want.abs(), "δ = {delta}");
        for t in [0.5, 1.0, 2.0] {
            let k = affine_curvature(&img, t);
            assert!(
                (k - ab.powf(-2.0 / 3.0)).abs() < 1e-9 * k.abs(),
                "δ = {delta}: k {k}"
            );
        }
        let img = apply_map(&quarter, &m).expect("map");
        let want = delta.signum() * ab.cbrt() * std::f64::consts::FRAC_PI_2;
        assert!(
            (aal(&img) - want).abs() < 1e-10 * want.abs(),
            "δ = {delta} conic"
        );
        let (a, b) = img.domain();
        for i in 1..6 {
            let k = affine_curvature(&img, a + (b - a) * i as f64 / 6.0);
            assert!(
                (k - ab.powf(-2.0 / 3.0)).abs() < 1e-8 * k.abs(),
                "conic k {k}"
            );
        }
        let img = apply_map(&quad, &m).expect("map");
        let l = m.matrix2;
        let want = (4.0 * crate::geom::det(l * (q1 - q0), l * (q2 - q1))).cbrt();
        let closed = (4.0 * delta * crate::geom::det(q1 - q0, q2 - q1)).cbrt();
        assert!((want - closed).abs() < 1e-14 * closed.abs());
        assert!(
            (aal(&img) - closed).abs() < 1e-12 * closed.abs(),
            "δ = {delta} quad"
        );
        assert!(affine_curvature(&img, 0.4).abs() < 1e-9);
    }
}

#[test]
fn four_quarter_turns_are_the_identity() {
    let center = pt(1.25, -0.75);
    let r = rotation_degrees(center, 90.0);
    // A quarter turn permutes the coordinates (relative to the centre) exactly.
    assert_eq!(r.matrix2, DMat2::from_cols(pt(0.0, 1.0), pt(-1.0, 0.0)));
    for (name, c) in curves() {
        let mut img = c.clone();
        for _ in 0..4 {
            img = apply_map(&img, &r).expect("rotate");
        }
        let (a, b) = c.domain();
        let (ia, ib) = img.domain();
        for i in 0..=16 {
            let s = i as f64 / 16.0;
            let p = c.eval(a + (b - a) * s);
            let q = img.eval(ia + (ib - ia) * s);
            assert!((p - q).length() <= 1e-12, "{name}: {p} vs {q}");
        }
        if name != "formula" {
            for (p, q) in c.control_points().iter().zip(img.control_points()) {
                assert!((*p - q).length() <= 1e-12, "{name}: control {p} vs {q}");
            }
        }
    }
    // 90° about the centre really turns counter-clockwise.
    let q = r.transform_point2(center + pt(1.0, 0.0));
    assert!((q - (center + pt(0.0, 1.0))).length() < 1e-15);
}

#[test]
fn rotations_scalings_and_flips_are_the_maps_they_say() {
    let c = pt(2.0, 3.0);
    let p = pt(5.0, -1.0);
    let r = rotation_degrees(c, 30.0);
    let (s, co) = 30f64.to_radians().sin_cos();
    let d = p - c;
    let want = c + pt(co * d.x - s * d.y, s * d.x + co * d.y);
    assert!((r.transform_point2(p) - want).length() < 1e-14);
    assert!((r.matrix2.determinant() - 1.0).abs() < 1e-15);
    for k in [-3i32, -1, 0, 2, 5] {
        let rk = rotation_degrees(c, 90.0 * k as f64);
        assert_eq!(rk.transform_point2(c), c);
        let (s, co) = (f64::from(k) * std::f64::consts::FRAC_PI_2).sin_cos();
        assert_eq!(rk.matrix2.x_axis, pt(co.round(), s.round()));
    }
    let sc = scaling(c, 2.0, -0.5);
    assert_eq!(sc.transform_point2(c), c);
    assert_eq!(sc.transform_point2(p), c + pt(2.0 * d.x, -0.5 * d.y));
    assert_eq!(
        flip(c, Flip::Horizontal).transform_point2(p),
        pt(-1.0, -1.0)
    );
    assert_eq!(flip(c, Flip::Vertical).transform_point2(p), pt(5.0, 7.0));
    assert_eq!(translation(pt(1.0, 2.0)).transform_point2(p), pt(6.0, 1.0));
    // A flip reverses the sign of the signed affine length: δ = −1.
    let f: AnyCurve = FormulaCurve::parse("2*cos(t); sin(t)", "0, 1")
        .expect("f")
        .into();
    let img = apply_map(&f, &flip(c, Flip::Horizontal)).expect("flip");
    assert!((aal(&img) + aal(&f)).abs() < 1e-12);
}

#[test]
fn singular_and_non_finite_maps_are_refused() {
    let (_, c) = curves().remove(0);
    let singular = [
        DMat2::ZERO,
        DMat2::from_cols(pt(1.0, 2.0), pt(2.0, 4.0)),
        DMat2::from_cols(pt(1.0, 0.0), pt(0.0, 1e-13)),
    ];
    for a in singular {
        match apply(&c, a, DVec2::ZERO) {
            Err(GeomError::Invalid(Invalid::SingularMap { relative, min, .. })) => {
                assert!(relative < min, "{a}: {relative}");
            }
            other => panic!("{a}: {other:?}"),
        }
    }
    // 1e-11 anisotropy is still a map (the image is thin, but not a line to rounding).
    assert!(apply(&c, DMat2::from_diagonal(pt(1.0, 1e-11)), DVec2::ZERO).is_ok());
    for (a, b) in [
        (
            DMat2::from_cols(pt(f64::NAN, 0.0), pt(0.0, 1.0)),
            DVec2::ZERO,
        ),
        (DMat2::IDENTITY, pt(0.0, f64::INFINITY)),
        (
            DMat2::from_cols(pt(1.0, 0.0), pt(f64::NEG_INFINITY, 1.0)),
            DVec2::ZERO,
        ),
        (DMat2::from_diagonal(pt(1e200, 1e200)), DVec2::ZERO), // det overflows
    ] {
        assert!(
            matches!(
                apply(&c, a, b),
                Err(GeomError::NonFinite(NonFinite::Value { .. }))
            ),
            "{a} {b}"
        );
    }
    // A valid map whose image overflows f64: a typed non-finite error, not an inf curve.
    let big = DMat2::from_diagonal(pt(1e308, 1e308));
    for (name, c) in curves() {
        let r = apply(&c, big, DVec2::ZERO);
        assert!(matches!(r, Err(GeomError::NonFinite(_))), "{name}: {r:?}");
    }
}

#[test]
fn formula_images_stay_readable_and_exact() {
    let f = FormulaCurve::parse("t; t^2", "-1, 1").expect("f");
    let moved = apply(&f.clone().into(), DMat2::IDENTITY, pt(5.0, -0.5)).expect("move");
    let AnyCurve::Formula { formula: g } = moved else {
        panic!("kind")
    };
    assert_eq!(g.x_src(), "(t) + 5.0");
    assert_eq!(g.y_src(), "(t^2) + (-0.5)");
    assert_eq!(g.range_src(), Some("-1, 1"));
    let turned = apply(
        &f.into(),
        rotation_degrees(DVec2::ZERO, 90.0).matrix2,
        DVec2::ZERO,
    )
    .expect("turn");
    let AnyCurve::Formula { formula: g } = turned else {
        panic!("kind")
    };
    assert_eq!(g.formula(), "(-(t^2)); (t)");
    // Coefficients round-trip through their text bit for bit.
    let a = DMat2::from_cols(pt(0.1, 1.0 / 3.0), pt(-2.5e-7, 1e6));
    let h = apply(&g.clone().into(), a, pt(std::f64::consts::PI, 0.0)).expect("map");
    for t in [-1.0, -0.25, 0.5, 1.0] {
        let want = DAffine2::from_mat2_translation(a, pt(std::f64::consts::PI, 0.0))
            .transform_point2(g.eval(t));
        assert!((h.eval(t) - want).length() <= 1e-15 * want.length());
    }
}

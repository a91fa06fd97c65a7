//! Evolutes against closed forms: the Euclidean evolute (`geom::invariants::euclidean_evolute`:
//! a circle's is its centre, an ellipse's the astroid-like Lamé curve), the smooth affine evolute
//! (`smooth_affine_evolute`: a conic's is its centre, also for the document's conic curve kind),
//! the discrete affine evolute ξ_i (`geom::discrete::affine_evolute`: exactly the centre for an
//! affine-regular polygon, converging to it for the AAL polylines of an ellipse) and the exported
//! evolute layer (`conica export --layers evolute`).

use conica::geom::aal::{AalParams, affine_arc_length_polyline};
use conica::geom::conic_arc::ConicArc;
use conica::geom::conic_path::{ConicPath, ConicPiece};
use conica::geom::curve::{Derivs, FnCurve};
use conica::geom::discrete::affine_evolute;
use conica::geom::invariants::{euclidean_evolute, smooth_affine_evolute};
use conica::geom::{AnyCurve, ParamCurve};
use glam::DVec2;
use std::f64::consts::{PI, TAU};

/// c + R(rot) (a cos t, b sin t) · (orientation sign on t), derivatives in closed form.
fn ellipse(
    c: DVec2,
    a: f64,
    b: f64,
    rot: f64,
    sign: f64,
) -> FnCurve<impl Fn(f64, usize) -> Derivs> {
    let r = DVec2::from_angle(rot);
    FnCurve {
        domain: (0.0, TAU),
        f: move |t: f64, _o: usize| {
            let mut d = [DVec2::ZERO; 7];
            for (k, dk) in d.iter_mut().enumerate() {
                let ph = sign * t + k as f64 * 0.5 * PI;
                let s = sign.powi(k as i32);
                *dk = r.rotate(DVec2::new(a * ph.cos(), b * ph.sin())) * s;
            }
            d[0] += c;
            d
        },
    }
}

/// The centre of curvature of (a cos t, b sin t) in closed form: ((a² − b²)/a cos³t,
/// (b² − a²)/b sin³t), on the Lamé curve (a x)^(2/3) + (b y)^(2/3) = (a² − b²)^(2/3).
fn ellipse_evolute(a: f64, b: f64, t: f64) -> DVec2 {
    DVec2::new(
        (a * a - b * b) / a * t.cos().powi(3),
        (b * b - a * a) / b * t.sin().powi(3),
    )
}

#[test]
fn euclidean_evolute_of_a_circle_is_its_centre_and_of_an_ellipse_the_lame_curve() {
    let c = DVec2::new(3.0, -2.0);
    for sign in [1.0, -1.0] {
        let circle = ellipse(c, 2.5, 2.5, 0.7, sign);
        for i in 0..50 {
            let t = TAU * f64::from(i) / 50.0;
            let e = euclidean_evolute(&circle, t).expect("κ ≠ 0");
            assert!((e - c).length() < 1e-13 * 2.5, "circle {sign}: {e}");
        }
        for (a, b, rot) in [(3.0, 1.0, 0.0), (1.0, 4.0, 0.0), (2.0, 1.5, 0.9)] {
            let el = ellipse(c, a, b, rot, sign);
            let r = DVec2::from_angle(rot);
            for i in 0..97 {
                let t = TAU * f64::from(i) / 97.0;
                let e = euclidean_evolute(&el, t).expect("κ ≠ 0");
                let want = c + r.rotate(ellipse_evolute(a, b, sign * t));
                assert!(
                    (e - want).length() < 1e-12 * a.max(b),
                    "a={a} b={b} t={t}: {e} vs {want}"
                );
                // …on the Lamé curve in the ellipse's own frame.
                let q = r.rotate(DVec2::new(1.0, 0.0)).dot(e - c);
                let p = r.rotate(DVec2::new(0.0, 1.0)).dot(e - c);
                let lhs = (a * q).abs().powf(2.0 / 3.0) + (b * p).abs().powf(2.0 / 3.0);
                let rhs = (a * a - b * b).abs().powf(2.0 / 3.0);
                assert!((lhs - rhs).abs() < 1e-10 * rhs, "{lhs} vs {rhs}");
            }
        }
    }
    // A straight line has no evolute point (κ = 0).
    let line = conica::geom::Bezier::new(vec![DVec2::ZERO, DVec2::new(2.0, 1.0)]).expect("line");
    assert!(euclidean_evolute(&line, 0.5).is_none());
}

/// c + R(rot) (a cosh t, b sinh t), t ∈ [−1.2, 0.9].
fn hyperbola(c: DVec2, a: f64, b: f64, rot: f64) -> FnCurve<impl Fn(f64, usize) -> Derivs> {
    let r = DVec2::from_angle(rot);
    FnCurve {
        domain: (-1.2, 0.9),
        f: move |t: f64, _o: usize| {
            let mut d = [DVec2::ZERO; 7];
            for (k, dk) in d.iter_mut().enumerate() {
                let (ch, sh) = (t.cosh(), t.sinh());
                let p = if k % 2 == 0 {
                    DVec2::new(a * ch, b * sh)
                } else {
                    DVec2::new(a * sh, b * ch)
                };
                *dk = r.rotate(p);
            }
            d[0] += c;
            d
        },
    }
}

#[test]
fn affine_evolute_of_a_conic_is_its_centre() {
    let c = DVec2::new(-4.0, 7.5);
    for sign in [1.0, -1.0] {
        let el = ellipse(c, 3.0, 0.4, 1.1, sign);
        for i in 0..40 {
            let t = TAU * f64::from(i) / 40.0;
            let e = smooth_affine_evolute(&el, t).expect("k > 0");
            assert!((e - c).length() < 1e-11 * 3.0, "ellipse: {e}");
        }
    }
    let hy = hyperbola(c, 1.5, 0.6, -0.3);
    for i in 0..=40 {
        let t = -1.2 + 2.1 * f64::from(i) / 40.0;
        let e = smooth_affine_evolute(&hy, t).expect("k < 0");
        assert!(
            (e - c).length() < 1e-10 * (1.0 + c.length()),
            "hyperbola: {e}"
        );
    }
    // A parabola's affine evolute is at infinity: no point.
    let par = conica::geom::Bezier::new(vec![
        DVec2::ZERO,
        DVec2::new(1.0, 2.0),
        DVec2::new(3.0, 0.0),
    ])
    .expect("parabola");
    for i in 0..=10 {
        let t = f64::from(i) / 10.0;
        let far = smooth_affine_evolute(&par, t).is_none_or(|e| e.length() > 1e6);
        assert!(far, "parabola at {t}");
    }
}

/// The document's conic curve kind: an arc of a known ellipse (end points, end tangents and the
/// pencil member through a third point of it, all from the ellipse's parametrisation) has the
/// ellipse's centre as its affine evolute everywhere, through the path's jet derivatives.
#[test]
fn affine_evolute_of_a_conic_path_arc_is_the_ellipse_centre() {
    let c = DVec2::new(2.0, -1.0);
    let (a, b, rot) = (3.0, 1.5, 0.4);
    let el = ellipse(c, a, b, rot, 1.0);
    let (th0, th2, thm) = (0.3, 2.2, 1.1);
    let (p0, p2, pm) = (el.eval(th0), el.eval(th2), el.eval(thm));
    let (t0, t2) = (el.deriv(th0).normalize(), el.deriv(th2).normalize());
    // μ = L0 L2 / M² at the third point (the pencil member through it).
    let ch = (p2 - p0).normalize();
    let det = |u: DVec2, w: DVec2| u.x * w.y - u.y * w.x;
    let mu = det(t0, pm - p0) * det(t2, pm - p2) / det(ch, pm - p0).powi(2);
    let arc = ConicArc::new(p0, t0, p2, t2, mu).expect("arc");
    let path = AnyCurve::Conic {
        conic: ConicPath::new(vec![ConicPiece::Arc { arc }]).expect("path"),
    };
    for i in 0..=20 {
        let t = f64::from(i) / 20.0;
        let x = path.eval(t);
        // On the ellipse (its implicit equation in its own frame)…
        let r = DVec2::from_angle(-rot).rotate(x - c);
        let on = (r.x / a).powi(2) + (r.y / b).powi(2) - 1.0;
        assert!(on.abs() < 1e-12, "{t}: {on:e}");
        // …and the affine evolute is its centre.
        let e = smooth_affine_evolute(&path, t).expect("k > 0");
        assert!((e - c).length() < 1e-9 * a, "{t}: {e}");
    }
}

#[test]
fn discrete_affine_evolute_of_an_affine_regular_polygon_is_the_centre() {
    // x_i = c + M (cos ih, sin ih): equal areas A_i, and every ξ_i is c (Käferböck 2.3: the affine
    // normals of a polygon inscribed in a conic with constant A meet at its centre).
    let c = DVec2::new(1.5, -0.5);
    let m = glam::DMat2::from_cols(DVec2::new(2.0, 0.3), DVec2::new(-0.7, 0.9));
    for n in [7usize, 12, 40] {
        let h = TAU / n as f64;
        let x: Vec<DVec2> = (0..=n + 3)
            .map(|i| c + m * DVec2::new((i as f64 * h).cos(), (i as f64 * h).sin()))
            .collect();
        let xi = affine_evolute(&x);
        let defined: Vec<DVec2> = xi.iter().flatten().copied().collect();
        assert_eq!(defined.len(), x.len() - 3, "ξ_i for i = 1..N−2");
        for p in defined {
            assert!((p - c).length() < 1e-12, "n = {n}: {p}");
        }
    }
}

#[test]
fn discrete_affine_evolute_of_aal_polylines_of_an_ellipse_converges_to_the_centre() {
    let c = DVec2::new(-2.0, 3.0);
    let el = ellipse(c, 4.0, 1.0, 0.5, 1.0);
    // Three quarters of the ellipse (the polyline is open).
    let arc = FnCurve {
        domain: (0.2, 0.2 + 1.5 * PI),
        f: |t: f64, o: usize| el.derivs(t, o),
    };
    let mut errs = vec![];
    for n in [8usize, 16, 32, 64] {
        let res = affine_arc_length_polyline(&arc, &AalParams::new(n)).expect("polyline");
        let xi = affine_evolute(&res.vertices);
        let worst = xi
            .iter()
            .flatten()
            .map(|p| (*p - c).length())
            .fold(0.0, f64::max);
        assert!(xi.iter().flatten().count() >= n - 2);
        println!("n = {n}: max |ξ_i − c| = {worst:e}");
        errs.push(worst);
    }
    // Converging: each doubling of n divides the largest distance by more than 5 (measured:
    // 2.3e-3, 2.3e-4, 2.3e-5, 2.7e-6 for n = 8..64), and the finest is within 1e-5 of the
    // ellipse's size.
    for w in errs.windows(2) {
        assert!(w[1] <= 0.2 * w[0], "{errs:?}");
    }
    assert!(errs[3] < 1e-5 * 4.0, "{errs:?}");
}

/// The exported evolute layer of an ellipse: every vertex of its polylines is a centre of
/// curvature (on the Lamé curve), the layer spans the whole evolute, and a circle's evolute
/// layer is its centre.
#[test]
fn exported_evolute_layer_lies_on_the_lame_curve() {
    let dir = std::env::temp_dir().join(format!("conica-evolute-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let run = |expr: &str, name: &str| -> Vec<DVec2> {
        let out = dir.join(name);
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_conica"))
            .args([
                "export",
                "--expr",
                expr,
                "--range",
                "0,2*pi",
                "--layers",
                "evolute",
                "-o",
                out.to_str().expect("utf-8"),
            ])
            .output()
            .expect("run conica");
        assert!(o.status.success(), "{o:?}");
        let text = std::fs::read_to_string(&out).expect("svg");
        let group = text
            .split("<g")
            .find(|g| g.contains("id=\"evolute\""))
            .expect("evolute group")
            .to_string();
        let mut pts = vec![];
        for d in group.split(" d=\"").skip(1) {
            let d = d.split('"').next().expect("path data");
            for seg in svgtypes::PathParser::from(d) {
                match seg.expect("path data parses") {
                    svgtypes::PathSegment::MoveTo { abs: true, x, y }
                    | svgtypes::PathSegment::LineTo { abs: true, x, y } => {
                        pts.push(DVec2::new(x, y));
                    }
                    other => panic!("a polyline, not {other:?}"),
                }
            }
        }
        pts
    };
    // The ellipse (3 cos t + 1, 2 sin t − 1).
    let pts = run("3*cos(t)+1; 2*sin(t)-1", "ellipse.svg");
    assert!(pts.len() >= 1000, "{} points", pts.len());
    let (a, b) = (3.0f64, 2.0f64);
    let rhs = (a * a - b * b).powf(2.0 / 3.0);
    let (mut xmax, mut ymax) = (0.0f64, 0.0f64);
    for p in &pts {
        // SVG's y axis points down: the export flips y (document y = −svg y).
        let (x, y) = (p.x - 1.0, -p.y + 1.0);
        let lhs = (a * x).abs().powf(2.0 / 3.0) + (b * y).abs().powf(2.0 / 3.0);
        assert!((lhs - rhs).abs() < 1e-9 * rhs, "{p}: {lhs} vs {rhs}");
        xmax = xmax.max(x.abs());
        ymax = ymax.max(y.abs());
    }
    // The cusps of the Lamé curve: (±(a² − b²)/a, 0) and (0, ±(a² − b²)/b).
    assert!((xmax - (a * a - b * b) / a).abs() < 1e-9, "{xmax}");
    assert!((ymax - (a * a - b * b) / b).abs() < 1e-9, "{ymax}");
    // The circle of radius 2 about (1, −1): every evolute vertex is the centre.
    let pts = run("2*cos(t)+1; 2*sin(t)-1", "circle.svg");
    assert!(!pts.is_empty());
    for p in &pts {
        assert!(
            (p.x - 1.0).abs() < 1e-12 && (-p.y + 1.0).abs() < 1e-12,
            "{p}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

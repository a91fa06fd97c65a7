//! The conic curve kind (`geom::conic_path`): a reference to a curve is that curve (every
//! `ParamCurve` method forwards, so a conic chain's exact inflections survive `&C`), and moving a
//! joint keeps the neighbouring arcs' end tangents and their shape μ/μ_p, or is refused with the
//! document unchanged (`docs/editor.md`).

use conica::geom::aal::{AalParams, affine_arc_length_polyline};
use conica::geom::conic_arc::ConicArc;
use conica::geom::conic_path::{ConicPath, ConicPiece};
use conica::geom::critical::{critical_points, cusps, inflections, sextactic_points};
use conica::geom::{AnyCurve, ParamCurve};
use glam::DVec2;

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

fn arc(p0: DVec2, t0: DVec2, p2: DVec2, t2: DVec2, mu: f64) -> ConicPiece {
    ConicPiece::Arc {
        arc: ConicArc::new(p0, t0, p2, t2, mu).expect("valid arc"),
    }
}

/// [u, v].
fn det(u: DVec2, w: DVec2) -> f64 {
    u.x * w.y - u.y * w.x
}

/// μ_p = −[T0, T2]² / (4 [T0, ĉ] [T2, ĉ]) (Ghosh–Petitjean–Vegter 3.1), computed here.
fn mu_parabola(p0: DVec2, t0: DVec2, p2: DVec2, t2: DVec2) -> f64 {
    let c = (p2 - p0).normalize();
    let a = det(t0, t2);
    -a * a / (4.0 * det(t0, c) * det(t2, c))
}

/// The pencil member's value L0 L2 − μ M² at x (the arc is its zero set), normalised by |x|².
fn pencil_residual(a: &ConicArc, x: DVec2) -> f64 {
    let c = (a.p2 - a.p0).normalize();
    let l0 = det(a.tangent0, x - a.p0);
    let l2 = det(a.tangent2, x - a.p2);
    let m = det(c, x - a.p0);
    (l0 * l2 - a.mu * m * m) / (1.0 + x.length_squared())
}

/// Left-turning hyperbolic arc, right-turning elliptic arc: one inflection, at joint 1.
fn s_path() -> ConicPath {
    ConicPath::new(vec![
        arc(v(0., 0.), v(1., 0.), v(4., 3.), v(0., 1.), 0.3),
        arc(v(4., 3.), v(0., 1.), v(7., 6.), v(1., 0.), 1.0),
    ])
    .expect("path")
}

/// Two left-turning arcs (hyperbola, ellipse) and a line, G1 at the joints.
fn turning_path() -> ConicPath {
    ConicPath::new(vec![
        arc(v(0., 0.), v(1., 0.), v(4., 3.), v(0., 1.), 0.3),
        arc(v(4., 3.), v(0., 1.), v(1., 6.), v(-1., 0.), 1.0),
        ConicPiece::Line {
            p0: v(1., 6.),
            p2: v(-2., 6.),
        },
    ])
    .expect("path")
}

fn arc_of(p: &ConicPath, i: usize) -> ConicArc {
    match p.pieces()[i] {
        ConicPiece::Arc { arc } => arc,
        ConicPiece::Line { .. } => panic!("piece {i} is a line"),
    }
}

/// Issue 15 item 14: `impl ParamCurve for &C` forwards `conic_chain_signs` (and every other
/// method), so the critical points of a conic chain are the same through a reference, a `dyn`
/// reference and inside the AAL polyline (which searches `&curve`). Before the fix the
/// reference lost the signs and the search on dk/dr ≡ 0 (rounding noise) found sextactic points.
#[test]
fn a_reference_to_a_conic_chain_keeps_its_exact_critical_points() {
    let cp = s_path();
    // The turning senses, computed here from the end tangents and chords: left, then right.
    assert_eq!(cp.conic_chain_signs(), Some(vec![1.0, -1.0]));
    assert_eq!(inflections(&cp), vec![1.0]);
    let r = &cp;
    let rr = &r;
    let d: &dyn ParamCurve = &cp;
    assert_eq!(r.conic_chain_signs(), Some(vec![1.0, -1.0]));
    assert_eq!(d.conic_chain_signs(), Some(vec![1.0, -1.0]));
    for (what, infl, sext, cusp) in [
        ("&C", inflections(&r), sextactic_points(&r), cusps(&r)),
        ("&&C", inflections(&rr), sextactic_points(&rr), cusps(&rr)),
        ("&dyn", inflections(&d), sextactic_points(&d), cusps(&d)),
    ] {
        assert_eq!(
            infl,
            vec![1.0],
            "{what}: the inflection is the joint, exactly"
        );
        assert!(
            sext.is_empty(),
            "{what}: a conic has no sextactic points: {sext:?}"
        );
        assert!(cusp.is_empty(), "{what}: no cusps: {cusp:?}");
    }
    let (c, i, x) = critical_points(&r, true);
    assert!(c.is_empty() && x.is_empty(), "{c:?} {x:?}");
    assert_eq!(i, vec![1.0]);
    // Every other method agrees with the curve's own.
    assert_eq!(r.domain(), cp.domain());
    assert_eq!(r.breaks(), cp.breaks());
    assert_eq!(
        r.bernstein_pieces().is_none(),
        cp.bernstein_pieces().is_none()
    );
    for k in 0..=20 {
        let t = 2.0 * f64::from(k) / 20.0;
        assert_eq!(r.eval(t), cp.eval(t));
        assert_eq!(r.deriv(t), cp.deriv(t));
        assert_eq!(r.jet2(t), cp.jet2(t));
        assert_eq!(r.derivs(t, 6), cp.derivs(t, 6));
    }
    // The AAL polyline splits at the exact inflection (it searches `&curve` internally).
    let any = AnyCurve::Conic { conic: cp.clone() };
    let res = affine_arc_length_polyline(&any, &AalParams::new(24)).expect("polyline");
    assert_eq!(res.splits, vec![1.0], "splits {:?}", res.splits);
    assert_eq!(res.pieces.len(), 2);
}

/// Issue 15 item 7: moving joint 1 keeps both neighbouring arcs' end tangents and μ/μ_p (so their
/// type), moves only that joint, and the arcs are the pencil members through the new ends.
#[test]
fn moving_a_joint_keeps_tangents_and_shape() {
    let p = turning_path();
    let old: Vec<ConicArc> = (0..2).map(|i| arc_of(&p, i)).collect();
    let target = v(4.4, 2.7);
    let q = p.with_joint_moved(1, target).expect("a valid move");
    assert_eq!(q.pieces().len(), 3);
    let j_old = p.joints();
    let j_new = q.joints();
    for (i, (a, b)) in j_old.iter().zip(&j_new).enumerate() {
        if i == 1 {
            assert_eq!(*b, target);
        } else {
            assert_eq!(a, b, "joint {i} must not move");
        }
    }
    for (i, o) in old.iter().enumerate() {
        let n = arc_of(&q, i);
        assert_eq!(n.tangent0, o.tangent0, "arc {i}: start tangent kept");
        assert_eq!(n.tangent2, o.tangent2, "arc {i}: end tangent kept");
        let ratio_old = o.mu / mu_parabola(o.p0, o.tangent0, o.p2, o.tangent2);
        let ratio_new = n.mu / mu_parabola(n.p0, n.tangent0, n.p2, n.tangent2);
        assert!(
            (ratio_new - ratio_old).abs() <= 1e-12 * ratio_old,
            "arc {i}: μ/μ_p {ratio_old} → {ratio_new}"
        );
        assert_ne!(n.mu, o.mu, "arc {i}: μ itself follows the new pencil");
        assert_eq!(n.kind(), o.kind(), "arc {i}: the type stays");
        // The moved path's points on piece i are on the pencil member through the new ends,
        // and its end tangents (from the path's derivatives) are the kept ones.
        for k in 0..=32 {
            let x = q.eval(i as f64 + f64::from(k) / 32.0);
            let r = pencil_residual(&n, x);
            assert!(r.abs() < 1e-12, "arc {i} sample {k}: residual {r:e}");
        }
        let d0 = q.derivs(i as f64 + 1e-12, 1)[1].normalize();
        let d1 = q.derivs(i as f64 + 1.0 - 1e-12, 1)[1].normalize();
        assert!((d0 - o.tangent0).length() < 1e-9, "arc {i}: {d0}");
        assert!((d1 - o.tangent2).length() < 1e-9, "arc {i}: {d1}");
    }
    // The ends: the first joint and the line's far end move alone.
    let s = p.with_joint_moved(3, v(-2.5, 6.0)).expect("line end");
    assert_eq!(
        s.pieces()[2],
        ConicPiece::Line {
            p0: v(1., 6.),
            p2: v(-2.5, 6.0)
        }
    );
    assert_eq!(s.pieces()[..2], p.pieces()[..2]);
    let s = p.with_joint_moved(0, v(0.0, -0.5)).expect("start");
    assert_eq!(arc_of(&s, 0).p0, v(0.0, -0.5));
    assert_eq!(arc_of(&s, 0).tangent0, old[0].tangent0);
    assert_eq!(s.pieces()[1..], p.pieces()[1..]);
}

/// Issue 15 item 7: a move that makes an arc invalid (the new chord on the wrong side of a kept
/// tangent) is refused by geom, by the command and by the history, and the document stays as it
/// was (equal, and no undo step).
#[cfg(feature = "gui")]
#[test]
fn an_invalid_joint_move_is_refused_and_the_document_stays() {
    use conica::app::document::{CurveItem, Document};
    use conica::app::editor::commands::{Command, EditKind, History};
    let p = turning_path();
    // (−1, 3): the chord from (0, 0) has [T0, ĉ] > 0 and [T2, ĉ] = [(0,1), (−1,3)]/|·| > 0.
    let bad = v(-1.0, 3.0);
    let c = (bad - v(0., 0.)).normalize();
    assert!(det(v(1., 0.), c) > 0.0 && det(v(0., 1.), c) > 0.0);
    assert!(p.with_joint_moved(1, bad).is_err());
    assert!(p.with_joint_moved(4, v(0., 0.)).is_err(), "no joint 4");
    let mut doc = Document {
        curves: vec![CurveItem {
            name: "conic".into(),
            visible: true,
            nodes: Vec::new(),
            curve: AnyCurve::Conic { conic: p.clone() },
        }],
        ..Document::default()
    };
    let before = doc.clone();
    let cmd = Command::MovePoints {
        curve: 0,
        moves: vec![(1, v(4., 3.), bad)],
    };
    assert!(cmd.apply(&mut doc).is_err());
    assert_eq!(doc, before, "the command changed nothing");
    let mut h = History::new();
    assert!(
        h.apply(&mut doc, cmd, EditKind::Gesture(1), "Move")
            .is_err()
    );
    assert_eq!(doc, before, "the history changed nothing");
    assert_eq!(h.undo_len(), 0, "and recorded no step");
    assert!(!h.is_dirty());
    // A valid move through the same path changes exactly that joint, and undo restores it.
    let good = Command::MovePoints {
        curve: 0,
        moves: vec![(1, v(4., 3.), v(4.4, 2.7))],
    };
    h.apply(&mut doc, good, EditKind::Gesture(2), "Move")
        .expect("valid");
    let AnyCurve::Conic { conic } = &doc.curves[0].curve else {
        panic!("still a conic path")
    };
    assert_eq!(*conic, p.with_joint_moved(1, v(4.4, 2.7)).expect("valid"));
    assert!(h.undo(&mut doc));
    assert_eq!(doc, before);
}

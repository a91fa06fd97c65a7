//! Tests of the path operations (issue 17, tests 1 and 3 at the model level): node kinds and
//! constrained handle moves, split at corners with an affine arc length polyline per piece and
//! join back, insert/delete with a two-sided distance measured independently (the pencil's
//! polyline Hausdorff distance), reverse, line ↔ curve.

use glam::DVec2;

use super::*;
use crate::geom::aal::{AalParams, affine_arc_length_polyline};
use crate::geom::critical::corners;
use crate::geom::curve::ParamCurve;
use crate::geom::formula::FormulaCurve;
use crate::geom::path::JointTolerances;
use crate::geom::stroke::hausdorff_distance;
use crate::geom::{Bezier, det};

fn pt(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

fn cubic(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> Bezier {
    Bezier::new(vec![a, b, c, d]).expect("cubic")
}

fn line(a: DVec2, b: DVec2) -> Bezier {
    Bezier::new(vec![a, b]).expect("line")
}

/// A convex arc from a to b bulging to the left of a → b by `h` times the chord, as a cubic.
fn bulge(a: DVec2, b: DVec2, h: f64) -> Bezier {
    let n = (b - a).perp() * h;
    cubic(a, a + (b - a) / 3.0 + n, a + (b - a) * (2.0 / 3.0) + n, b)
}

/// An open path of `k + 1` convex arcs meeting at k corners, each arc split once at u = 0.4
/// (a smooth, curvature-continuous joint inside each arc).
fn scallops(k: usize) -> Path {
    let mut segs = Vec::new();
    for i in 0..=k {
        let a = pt(i as f64 * 2.0, 0.0);
        let b = pt(i as f64 * 2.0 + 2.0, 0.0);
        let (l, r) = bulge(a, b, -0.4).subdivide(0.4);
        segs.push(l);
        segs.push(r);
    }
    Path::from_beziers(segs, false).expect("path")
}

/// A closed curved triangle: three convex arcs meeting at three corners, each split at 0.6.
fn curved_triangle() -> Path {
    let v = [pt(0.0, 0.0), pt(4.0, 0.0), pt(1.5, 3.5)];
    let mut segs = Vec::new();
    for i in 0..3 {
        let (l, r) = bulge(v[i], v[(i + 1) % 3], -0.25).subdivide(0.6);
        segs.push(l);
        segs.push(r);
    }
    Path::from_beziers(segs, true).expect("path")
}

/// A path with a smooth cubic–cubic node (1), a node between a line and a cubic (2), and
/// open ends.
fn handles_path() -> Path {
    Path::from_beziers(
        vec![
            cubic(pt(0.0, 0.0), pt(1.0, 2.0), pt(2.0, 2.0), pt(3.0, 1.0)),
            cubic(pt(3.0, 1.0), pt(4.0, -0.5), pt(5.0, 1.5), pt(6.0, 1.0)),
            line(pt(6.0, 1.0), pt(8.0, 2.0)),
        ],
        false,
    )
    .expect("path")
}

fn rel_det(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    det(a - p, b - p) / ((a - p).length() * (b - p).length())
}

#[test]
fn smooth_symmetric_and_corner_handle_moves_keep_their_constraint() {
    let path = handles_path();
    let p = node_position(&path, 1).expect("node");
    let old_in = handle(&path, 1, HandleSide::In).expect("ok").expect("in");
    let old_out = handle(&path, 1, HandleSide::Out).expect("ok").expect("out");
    let targets = [
        pt(4.5, 3.0),
        pt(2.0, -1.5),
        pt(3.0 + 1e-3, 1.0 + 2e-3),
        pt(-40.0, 17.0),
    ];
    for to in targets {
        // Smooth: the in handle turns onto the line through the node and `to`, opposite side,
        // with its length kept.
        let s = move_handle(&path, 1, HandleSide::Out, to, NodeKind::Smooth).expect("smooth");
        let h_out = handle(&s, 1, HandleSide::Out).expect("ok").expect("out");
        let h_in = handle(&s, 1, HandleSide::In).expect("ok").expect("in");
        assert_eq!(h_out, to);
        assert!(rel_det(p, h_in, h_out).abs() < 1e-12, "{to}");
        assert!((h_in - p).dot(h_out - p) < 0.0, "opposite sides");
        let (l0, l1) = ((old_in - p).length(), (h_in - p).length());
        assert!((l1 - l0).abs() <= 1e-12 * l0, "length {l0} -> {l1}");
        // Symmetric: the mirror image.
        let m = move_handle(&path, 1, HandleSide::Out, to, NodeKind::Symmetric).expect("sym");
        let h_in = handle(&m, 1, HandleSide::In).expect("ok").expect("in");
        assert!(((h_in - p) + (to - p)).length() <= 1e-12 * (to - p).length());
        assert!(rel_det(p, h_in, to).abs() < 1e-12);
        // Corner: only the dragged handle moves.
        let c = move_handle(&path, 1, HandleSide::Out, to, NodeKind::Corner).expect("corner");
        assert_eq!(handle(&c, 1, HandleSide::In).expect("ok"), Some(old_in));
        let moved: Vec<_> = path
            .segments()
            .iter()
            .zip(c.segments())
            .flat_map(|(a, b)| a.points().iter().zip(b.points()))
            .filter(|(a, b)| a != b)
            .collect();
        assert_eq!(moved.len(), 1);
        // Nothing but the handles changed, and the other nodes stayed.
        for q in [&s, &m, &c] {
            for k in 0..node_count(&path) {
                assert_eq!(node_position(q, k), node_position(&path, k));
            }
        }
    }
    // Dragging the in handle turns the out handle likewise.
    let s = move_handle(&path, 1, HandleSide::In, pt(1.0, 3.0), NodeKind::Smooth).expect("in");
    let h_out = handle(&s, 1, HandleSide::Out).expect("ok").expect("out");
    assert!(rel_det(p, pt(1.0, 3.0), h_out).abs() < 1e-12);
    assert!(((h_out - p).length() - (old_out - p).length()).abs() < 1e-12);
}

#[test]
fn a_smooth_node_next_to_a_line_keeps_its_handle_on_the_line() {
    let path = handles_path();
    let p = node_position(&path, 2).expect("node");
    let d = pt(2.0, 1.0).normalize();
    let s = move_handle(&path, 2, HandleSide::In, pt(3.0, 4.0), NodeKind::Smooth).expect("move");
    let h = handle(&s, 2, HandleSide::In).expect("ok").expect("in");
    // Projected onto the line's backward extension: (3, 4) − p = (−3, 3) projects to
    // −3·(2/√5)·... = ((−3, 3)·(−d)) (−d).
    let want = p - d * pt(-3.0, 3.0).dot(-d);
    assert!((h - want).length() < 1e-14, "{h} vs {want}");
    assert!(rel_det(p, h, pt(8.0, 2.0)).abs() < 1e-12);
    // Lines have no handles.
    assert!(matches!(
        move_handle(&path, 2, HandleSide::Out, pt(0.0, 0.0), NodeKind::Smooth),
        Err(EditError::NoHandle { node: 2, .. })
    ));
    assert!(matches!(
        move_handle(&path, 9, HandleSide::Out, pt(0.0, 0.0), NodeKind::Smooth),
        Err(EditError::NoNode { node: 9, nodes: 4 })
    ));
    assert!(matches!(
        move_handle(
            &path,
            1,
            HandleSide::Out,
            pt(f64::NAN, 0.0),
            NodeKind::Corner
        ),
        Err(EditError::NonFinitePoint(_))
    ));
}

#[test]
fn node_kinds_are_read_from_the_geometry_and_can_be_imposed() {
    let path = handles_path();
    let kind = |p: &Path, n| infer_node_kind(p, n, 1e-9, 1e-9).expect("kind");
    assert_eq!(kind(&path, 0), NodeKind::Corner); // open end
    assert_eq!(kind(&path, 1), NodeKind::Corner); // (−1, 1) against (1, −1.5)
    assert_eq!(kind(&path, 2), NodeKind::Corner);
    let s = set_node_kind(&path, 1, NodeKind::Smooth).expect("smooth");
    assert_eq!(kind(&s, 1), NodeKind::Smooth);
    let p = node_position(&s, 1).expect("node");
    let (a, b) = (
        handle(&s, 1, HandleSide::In).expect("ok").expect("in"),
        handle(&s, 1, HandleSide::Out).expect("ok").expect("out"),
    );
    assert!(rel_det(p, a, b).abs() < 1e-12);
    // Lengths kept (both √2 here).
    assert!(((a - p).length() - 2f64.sqrt()).abs() < 1e-12);
    let y = set_node_kind(&path, 1, NodeKind::Symmetric).expect("sym");
    assert_eq!(kind(&y, 1), NodeKind::Symmetric);
    let l = set_node_kind(&path, 2, NodeKind::Smooth).expect("line");
    assert_eq!(kind(&l, 2), NodeKind::Smooth);
    // The G2 joint inside a subdivided arc is smooth.
    assert_eq!(kind(&scallops(0), 1), NodeKind::Smooth);
}

#[test]
fn splitting_at_corners_gives_corner_free_pieces_each_with_its_polyline_and_join_restores() {
    let tol = JointTolerances::DEFAULT;
    for k in 1..=4 {
        let path = scallops(k);
        // The corner count by another detector (tangent probes either side of each break).
        assert_eq!(corners(&path).len(), k);
        let pieces = split_at_corners(&path, &tol).expect("split");
        assert_eq!(pieces.len(), k + 1);
        for (i, piece) in pieces.iter().enumerate() {
            assert!(!piece.is_closed());
            assert!(corners(piece).is_empty(), "piece {i} has a corner");
            let poly = affine_arc_length_polyline(piece, &AalParams::new(8));
            assert!(poly.is_ok(), "piece {i}: {poly:?}");
        }
        // Without splitting the polyline stops at the corners.
        assert!(affine_arc_length_polyline(&path, &AalParams::new(8 * (k + 1))).is_err());
        // Joining the pieces back, end to start, gives the path exactly.
        let mut joined = pieces[0].clone();
        for p in &pieces[1..] {
            joined = join(
                &joined,
                PathEnd::End,
                p,
                PathEnd::Start,
                JoinMode::Merge,
                0.0,
            )
            .expect("join");
        }
        assert_eq!(joined, path);
    }
    // Closed: k corners give k pieces, and joining them and closing restores the shape (the
    // start moves to the first corner, node 0 here).
    let tri = curved_triangle();
    assert_eq!(corner_nodes(&tri, &tol), vec![0, 2, 4]);
    let pieces = split_at_corners(&tri, &tol).expect("split");
    assert_eq!(pieces.len(), 3);
    for p in &pieces {
        assert_eq!(p.len(), 2);
        assert!(affine_arc_length_polyline(p, &AalParams::new(8)).is_ok());
    }
    let mut joined = pieces[0].clone();
    for p in &pieces[1..] {
        joined = join(
            &joined,
            PathEnd::End,
            p,
            PathEnd::Start,
            JoinMode::Merge,
            0.0,
        )
        .expect("j");
    }
    let closed = close(&joined, JoinMode::Merge, 0.0).expect("close");
    assert_eq!(closed, tri);
    // No corners: the path itself.
    let smooth = scallops(0);
    assert_eq!(
        split_at_corners(&smooth, &tol).expect("split"),
        vec![smooth]
    );
}

#[test]
fn split_at_a_node_and_join_in_every_orientation() {
    let path = scallops(2); // 6 segments, nodes 0..=6
    let parts = split_at_node(&path, 2).expect("split");
    assert_eq!(parts.len(), 2);
    assert_eq!(parts[0].len(), 2);
    assert_eq!(parts[1].len(), 4);
    assert!(matches!(
        split_at_node(&path, 0),
        Err(EditError::SplitAtEnd { node: 0 })
    ));
    assert!(matches!(
        split_at_node(&path, 6),
        Err(EditError::SplitAtEnd { node: 6 })
    ));
    let (a, b) = (&parts[0], &parts[1]);
    // Any orientation of the same two ends gives the same path, up to direction.
    let same = |p: &Path| *p == path || p.reversed() == path;
    for (ae, be, x, y) in [
        (PathEnd::End, PathEnd::Start, a, b),
        (PathEnd::Start, PathEnd::End, b, a),
    ] {
        assert!(same(
            &join(x, ae, y, be, JoinMode::Merge, 0.0).expect("join")
        ));
    }
    let ra = a.reversed();
    assert!(same(
        &join(&ra, PathEnd::Start, b, PathEnd::Start, JoinMode::Merge, 0.0).expect("join")
    ));
    // A gap: refused beyond the tolerance, merged at the midpoint within it, or bridged.
    let shifted = crate::geom::affine_map::apply_map(
        &b.clone().into(),
        &crate::geom::affine_map::translation(pt(0.0, 0.1)),
    )
    .expect("shift");
    let shifted = as_path(&shifted).expect("path");
    assert!(matches!(
        join(
            a,
            PathEnd::End,
            &shifted,
            PathEnd::Start,
            JoinMode::Merge,
            0.01
        ),
        Err(EditError::EndsApart { .. })
    ));
    let m = join(
        a,
        PathEnd::End,
        &shifted,
        PathEnd::Start,
        JoinMode::Merge,
        1.0,
    )
    .expect("m");
    assert_eq!(m.len(), 6);
    let mid = (a.end() + shifted.start()) * 0.5;
    assert_eq!(node_position(&m, 2).expect("node"), mid);
    // The handles next to the merged node moved with it (its kind is kept: still smooth?
    // here a corner; the shape beside it is translated, not bent).
    let before = a.segments()[1].points()[2] - a.end();
    let after = m.segments()[1].points()[2] - mid;
    assert!((before - after).length() < 1e-14);
    let l = join(
        a,
        PathEnd::End,
        &shifted,
        PathEnd::Start,
        JoinMode::Line,
        0.0,
    )
    .expect("l");
    assert_eq!(l.len(), 7);
    assert_eq!(l.segments()[2].points(), &[a.end(), shifted.start()]);
    // Closed paths have no ends.
    let tri = curved_triangle();
    assert!(matches!(
        join(&tri, PathEnd::End, a, PathEnd::Start, JoinMode::Line, 0.0),
        Err(EditError::AlreadyClosed)
    ));
    // Splitting a closed path at a node opens it there.
    let open = split_at_node(&tri, 3).expect("open");
    assert_eq!(open.len(), 1);
    assert_eq!(open[0].start(), node_position(&tri, 3).expect("node"));
    assert_eq!(open[0].end(), open[0].start());
    assert!(!open[0].is_closed());
}

#[test]
fn reversing_keeps_every_kind_point_for_point() {
    let formula: AnyCurve = FormulaCurve::parse("t*cos(t); t*sin(t) - 0.5*t", "pi/6, 2*pi")
        .expect("formula")
        .into();
    let bspline: AnyCurve = crate::geom::bspline::QuadraticBSpline::new(vec![
        pt(0.0, 0.0),
        pt(1.0, 2.0),
        pt(3.0, 1.0),
        pt(4.0, 3.0),
    ])
    .expect("bspline")
    .into();
    let curves: Vec<AnyCurve> = vec![
        scallops(2).into(),
        curved_triangle().into(),
        bulge(pt(0.0, 0.0), pt(3.0, 1.0), 0.3).into(),
        bspline,
        formula,
    ];
    for c in curves {
        let r = reversed(&c).expect("reverse");
        let (a, b) = c.domain();
        assert_eq!(r.domain(), (a, b));
        for i in 0..=32 {
            let t = a + (b - a) * i as f64 / 32.0;
            let (p, q) = (c.eval(t), r.eval(a + b - t));
            assert!(
                (p - q).length() <= 1e-12 * (1.0 + p.length()),
                "{}",
                c.kind_name()
            );
        }
        let back = reversed(&r).expect("twice");
        if !matches!(c, AnyCurve::Formula { .. }) {
            assert_eq!(back, c);
        }
    }
}

#[test]
fn reversing_a_conic_path_keeps_its_arc() {
    use crate::geom::conic_arc::{ConicArc, EndFrame};
    use crate::geom::conic_path::{ConicPath, ConicPiece};
    let f = EndFrame::new(pt(2.0, 0.0), pt(0.0, 1.0), pt(0.0, 1.0), pt(-1.0, 0.0)).expect("f");
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let mu = f.mu_through(pt(2.0 * s, s)).expect("mu");
    let arc = ConicArc::from_frame(&f, mu).expect("arc");
    let c = ConicPath::new(vec![
        ConicPiece::Arc { arc },
        ConicPiece::Line {
            p0: pt(0.0, 1.0),
            p2: pt(-1.0, 1.0),
        },
    ])
    .expect("conic");
    let r = reversed(&c.clone().into()).expect("reverse");
    let (a, b) = r.domain();
    assert!((r.eval(a) - pt(-1.0, 1.0)).length() < 1e-15);
    assert!((r.eval(b) - pt(2.0, 0.0)).length() < 1e-12);
    for i in 0..=16 {
        // The second piece of the reversed path is the arc: on x²/4 + y² = 1.
        let q = r.eval(1.0 + i as f64 / 16.0);
        assert!((q.x * q.x / 4.0 + q.y * q.y - 1.0).abs() < 1e-12, "{q}");
        assert!(arc.q(q).abs() < 1e-12);
    }
}

#[test]
fn inserting_a_node_subdivides_exactly() {
    let path = handles_path();
    for t in [0.25, 1.5, 1.999, 2.75] {
        let (p, node) = insert_node(&path, t).expect("insert");
        assert_eq!(p.len(), path.len() + 1);
        assert_eq!(node, t.floor() as usize + 1);
        assert!((node_position(&p, node).expect("node") - path.eval(t)).length() < 1e-15);
        // The same points with the subdivided parametrisation.
        let (i, u) = (t.floor() as usize, t - t.floor());
        for k in 0..=16 {
            let s = k as f64 / 16.0;
            let left = p.eval(i as f64 + s);
            let right = p.eval(i as f64 + 1.0 + s);
            assert!((left - path.eval(i as f64 + u * s)).length() < 1e-14);
            assert!((right - path.eval(i as f64 + u + (1.0 - u) * s)).length() < 1e-14);
        }
    }
    for t in [0.0, 1.0, 3.0, -0.5, 3.5, f64::NAN] {
        assert!(matches!(
            insert_node(&path, t),
            Err(EditError::NotInsideSegment { .. })
        ));
    }
}

#[test]
fn deleting_an_inserted_node_gives_the_segment_back() {
    // The fit can reproduce the old shape exactly (the two halves are one cubic), so the
    // reparametrisation converges to the subdivision's parameters and the handles come back.
    let path = handles_path();
    for t in [0.3, 0.5, 0.8, 1.2, 1.7] {
        let (p, node) = insert_node(&path, t).expect("insert");
        let d = delete_node(&p, node, 1e-9).expect("delete");
        assert!(d.within_tolerance, "t = {t}: deviation {:e}", d.deviation);
        assert!(d.deviation < 1e-9);
        let i = t.floor() as usize;
        for (q, r) in d.path.segments()[i]
            .points()
            .iter()
            .zip(path.segments()[i].points())
        {
            assert!((*q - *r).length() < 1e-8, "t = {t}: {q} vs {r}");
        }
    }
}

#[test]
fn deleting_a_node_refits_within_the_tolerance_by_an_independent_measure() {
    // A quarter circle of radius 10 as four cubics (each the standard arc cubic of 22.5°):
    // deleting node 2 fits the middle two by one cubic, which the circle allows to ~3e-5 r.
    let r = 10.0;
    let k = 4.0 / 3.0 * (std::f64::consts::PI / 32.0).tan(); // 4/3 tan(β/4), β = 22.5°
    let mut segs = Vec::new();
    for i in 0..4 {
        let (a0, a1) = (
            i as f64 * std::f64::consts::PI / 8.0,
            (i + 1) as f64 * std::f64::consts::PI / 8.0,
        );
        let (p0, p3) = (pt(a0.cos(), a0.sin()) * r, pt(a1.cos(), a1.sin()) * r);
        let (t0, t1) = (pt(-a0.sin(), a0.cos()), pt(-a1.sin(), a1.cos()));
        segs.push(cubic(p0, p0 + t0 * k * r, p3 - t1 * k * r, p3));
    }
    let path = Path::from_beziers(segs, false).expect("arc");
    let d = delete_node(&path, 2, 1e-3).expect("delete");
    assert_eq!(d.path.len(), 3);
    assert!(d.within_tolerance, "deviation {}", d.deviation);
    // The independent measure: dense polylines, both directions, of the whole paths.
    let h = hausdorff_distance(&d.path, &path, 512);
    assert!(h <= 1e-3, "Hausdorff {h}");
    assert!(
        (h - d.deviation).abs() <= 0.1 * h + 1e-9,
        "{h} vs {}",
        d.deviation
    );
    // The merged segment is within the circle's own closed-form error of one 45° cubic
    // (radial error of the standard arc cubic with angle β: (2/27) sin⁶(β/4)/cos²(β/4) · r,
    // which a least-squares fit with the same tangents does not exceed by much).
    let beta = std::f64::consts::FRAC_PI_4;
    let standard = 2.0 / 27.0 * (beta / 4.0).sin().powi(6) / (beta / 4.0).cos().powi(2) * r;
    assert!(
        d.deviation <= 2.0 * standard,
        "{} vs {standard}",
        d.deviation
    );
    // Its end tangents are those of the old segments: the joints with the rest stay smooth.
    let m = &d.path.segments()[1];
    let (old_in, old_out) = (&path.segments()[1], &path.segments()[2]);
    let dir = |a: DVec2, b: DVec2| (b - a).normalize();
    assert!(
        (dir(m.points()[0], m.points()[1]) - dir(old_in.points()[0], old_in.points()[1])).length()
            < 1e-12
    );
    assert!(
        (dir(m.points()[2], m.points()[3]) - dir(old_out.points()[2], old_out.points()[3]))
            .length()
            < 1e-12
    );
    // A tolerance the one cubic cannot meet is reported, not hidden.
    let strict = delete_node(&path, 2, 1e-9).expect("delete");
    assert!(!strict.within_tolerance);
    assert_eq!(strict.path, d.path);
}

#[test]
fn deleting_corners_ends_and_closing_nodes() {
    // A square: deleting a corner between two lines gives one line; the shape moves by the
    // distance of the corner from the new diagonal, s/√2.
    let s = 2.0;
    let sq = Path::polyline(&[pt(0.0, 0.0), pt(s, 0.0), pt(s, s), pt(0.0, s)], true).expect("sq");
    let d = delete_node(&sq, 1, 0.1).expect("delete");
    assert_eq!(d.path.len(), 3);
    assert!(d.path.is_closed());
    assert!(
        (d.deviation - s / 2f64.sqrt()).abs() < 1e-9,
        "{}",
        d.deviation
    );
    assert!(!d.within_tolerance);
    assert_eq!(d.path.segments()[0].points(), &[pt(0.0, 0.0), pt(s, s)]);
    // The closing node 0 of a closed path.
    let d = delete_node(&sq, 0, 10.0).expect("delete");
    assert!(d.within_tolerance);
    assert_eq!(d.path.start(), pt(s, 0.0));
    assert_eq!(d.path.len(), 3);
    // Open ends drop their segment.
    let path = handles_path();
    let d = delete_node(&path, 0, 0.0).expect("start");
    assert_eq!(d.path.segments(), &path.segments()[1..]);
    let d = delete_node(&path, 3, 0.0).expect("end");
    assert_eq!(d.path.segments(), &path.segments()[..2]);
    // Errors.
    let one = Path::from_beziers(vec![line(pt(0.0, 0.0), pt(1.0, 0.0))], false).expect("one");
    assert!(matches!(
        delete_node(&one, 0, 0.1),
        Err(EditError::OnlySegment)
    ));
    assert!(matches!(
        delete_node(&path, 4, 0.1),
        Err(EditError::NoNode { node: 4, nodes: 4 })
    ));
    assert!(matches!(
        delete_node(&path, 1, f64::NAN),
        Err(EditError::Tolerance(_))
    ));
}

#[test]
fn lines_become_curves_and_back() {
    let path = handles_path();
    let c = line_to_curve(&path, 2).expect("to curve");
    assert_eq!(c.segments()[2].degree(), 3);
    for k in 0..=8 {
        let t = 2.0 + k as f64 / 8.0;
        assert!((c.eval(t) - path.eval(t)).length() < 1e-15);
    }
    let quad = Path::from_beziers(
        vec![Bezier::new(vec![pt(0.0, 0.0), pt(1.0, 2.0), pt(2.0, 0.0)]).expect("q")],
        false,
    )
    .expect("quad");
    let e = line_to_curve(&quad, 0).expect("elevate");
    assert_eq!(e.segments()[0].degree(), 3);
    for k in 0..=8 {
        let t = k as f64 / 8.0;
        assert!((e.eval(t) - quad.eval(t)).length() < 1e-15);
    }
    let l = curve_to_line(&path, 0).expect("to line");
    assert_eq!(l.segments()[0].points(), &[pt(0.0, 0.0), pt(3.0, 1.0)]);
    assert_eq!(&l.segments()[1..], &path.segments()[1..]);
    assert!(matches!(
        curve_to_line(&path, 3),
        Err(EditError::NoSegment {
            segment: 3,
            segments: 3
        })
    ));
}

#[test]
fn the_nearest_parameter_is_the_foot_point() {
    // On the circle of radius 2 about (1, 1) the nearest point to q is the radial one, at the
    // distance | |q − c| − 2 |.
    let circle = FormulaCurve::parse("1 + 2*cos(t); 1 + 2*sin(t)", "0, 2*pi").expect("circle");
    for q in [pt(5.0, 2.0), pt(1.2, 0.9), pt(-3.0, -4.0)] {
        let (t, d) = nearest_parameter(&circle, q).expect("nearest");
        let c = pt(1.0, 1.0);
        assert!(
            (d - ((q - c).length() - 2.0).abs()).abs() < 1e-12,
            "{q}: {d}"
        );
        let want = (q - c).y.atan2((q - c).x).rem_euclid(std::f64::consts::TAU);
        assert!((t - want).abs() < 1e-9, "{t} vs {want}");
    }
    assert!(nearest_parameter(&circle, pt(f64::NAN, 0.0)).is_none());
}

#[test]
fn only_exact_conversions_count_as_paths() {
    let quintic: AnyCurve = Bezier::new(vec![pt(0.0, 0.0); 6]).expect("b").into();
    assert!(as_path(&quintic).is_none());
    let f: AnyCurve = FormulaCurve::parse("t; t^2", "0, 1").expect("f").into();
    assert!(matches!(
        require_path(&f, "split"),
        Err(EditError::NotAPath {
            edit: "split",
            kind: "formula"
        })
    ));
    let b: AnyCurve = crate::geom::bspline::QuadraticBSpline::new(vec![
        pt(0.0, 0.0),
        pt(1.0, 2.0),
        pt(3.0, 1.0),
        pt(4.0, 3.0),
    ])
    .expect("bspline")
    .into();
    let p = as_path(&b).expect("path");
    assert_eq!(p.len(), 2);
    for k in 0..=16 {
        let t = 2.0 * k as f64 / 16.0;
        assert!((p.eval(t) - b.eval(t)).length() < 1e-14);
    }
}

#[test]
fn any_kind_splits_at_its_corners() {
    use crate::geom::conic_arc::{ConicArc, EndFrame};
    use crate::geom::conic_path::{ConicPath, ConicPiece};
    // A quarter ellipse into a line along its end tangent (smooth), then a line turning by 90°
    // (a corner): two pieces, the corner at joint 2.
    let f = EndFrame::new(pt(2.0, 0.0), pt(0.0, 1.0), pt(0.0, 1.0), pt(-1.0, 0.0)).expect("f");
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let arc = ConicArc::from_frame(&f, f.mu_through(pt(2.0 * s, s)).expect("mu")).expect("arc");
    let conic: AnyCurve = ConicPath::new(vec![
        ConicPiece::Arc { arc },
        ConicPiece::Line {
            p0: pt(0.0, 1.0),
            p2: pt(-1.0, 1.0),
        },
        ConicPiece::Line {
            p0: pt(-1.0, 1.0),
            p2: pt(-1.0, 3.0),
        },
    ])
    .expect("conic")
    .into();
    let tol = JointTolerances::DEFAULT;
    let parts = split_curve_at_corners(&conic, &tol).expect("split");
    assert_eq!(parts.len(), 2);
    let lens: Vec<f64> = parts.iter().map(|p| p.domain().1).collect();
    assert_eq!(lens, vec![2.0, 1.0]);
    assert!((parts[1].eval(0.0) - pt(-1.0, 1.0)).length() < 1e-15);
    let path: AnyCurve = scallops(3).into();
    assert_eq!(split_curve_at_corners(&path, &tol).expect("split").len(), 4);
    let f: AnyCurve = FormulaCurve::parse("t; abs(t)", "-1, 1").expect("f").into();
    assert_eq!(split_curve_at_corners(&f, &tol).expect("split"), vec![f]);
}

/// A random open path of 1..=5 segments of degree 1..=3 from a seed (xorshift).
fn random_path(seed: u64, closed: bool) -> Path {
    let mut s = seed | 1;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let n = 1 + (next() * 5.0) as usize;
    let mut segs = Vec::new();
    let mut cur = pt(next() * 10.0, next() * 10.0);
    let start = cur;
    for i in 0..n {
        let deg = 1 + (next() * 3.0) as usize;
        let mut pts = vec![cur];
        for _ in 0..deg {
            pts.push(pt(next() * 10.0, next() * 10.0));
        }
        if closed && i + 1 == n {
            *pts.last_mut().expect("end") = start;
        }
        cur = *pts.last().expect("end");
        segs.push(Bezier::new(pts).expect("segment"));
    }
    Path::from_beziers(segs, closed).expect("path")
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

    /// Every operation on random paths gives a valid path or a typed error, never a panic;
    /// split + join restores the path exactly; insert + delete gives the shape back.
    #[test]
    fn random_paths_survive_every_edit(seed in 1u64.., closed in proptest::bool::ANY, t in 0.0f64..1.0) {
        let path = random_path(seed, closed);
        let nodes = node_count(&path);
        let tol = JointTolerances::DEFAULT;
        for node in 0..nodes {
            if let Ok(parts) = split_at_node(&path, node)
                && parts.len() == 2
            {
                let j = join(&parts[0], PathEnd::End, &parts[1], PathEnd::Start, JoinMode::Merge, 0.0);
                proptest::prop_assert_eq!(j.ok(), Some(path.clone()));
            }
            let _ = delete_node(&path, node, 1e-3);
            for side in [HandleSide::In, HandleSide::Out] {
                for kind in [NodeKind::Corner, NodeKind::Smooth, NodeKind::Symmetric] {
                    if let Ok(m) = move_handle(&path, node, side, pt(3.0, 4.0), kind) {
                        proptest::prop_assert_eq!(m.len(), path.len());
                    }
                }
            }
            let _ = set_node_kind(&path, node, NodeKind::Smooth);
            let _ = infer_node_kind(&path, node, 1e-6, 1e-6);
        }
        let pieces = split_at_corners(&path, &tol).expect("split");
        let total: usize = pieces.iter().map(Path::len).sum();
        proptest::prop_assert_eq!(total, path.len());
        // Insert at a random parameter, delete the new node: the subdivided segment is one
        // curve again (a line stays a line; a quadratic or cubic is fitted with zero residual
        // where its tangents at the ends are defined).
        let tt = t * path.len() as f64;
        if let Ok((p, node)) = insert_node(&path, tt) {
            let d = delete_node(&p, node, 1e-6).expect("delete");
            let size = (path.bounding_box().1 - path.bounding_box().0).length();
            let i = tt.floor() as usize;
            let seg = &path.segments()[i];
            // Regular: defined end tangents, no cusp (f' = 0, where the curve turns back on
            // itself and a fit through it has no unique foot points).
            let regular = seg.degree() == 1 || {
                let q = seg.points();
                (q[1] - q[0]).length() > 1e-3 * size
                    && (q[q.len() - 1] - q[q.len() - 2]).length() > 1e-3 * size
                    && crate::geom::critical::cusps(seg).is_empty()
            };
            if regular {
                let h = hausdorff_distance(&d.path, &path, 512);
                proptest::prop_assert!(d.deviation <= 1e-6 * size.max(1.0), "deviation {}", d.deviation);
                proptest::prop_assert!(h <= 1e-3 * size, "hausdorff {}", h);
            }
        }
        let r = reversed(&path.clone().into()).expect("reverse");
        proptest::prop_assert_eq!(reversed(&r).expect("back"), path.into());
    }
}

//! Splitting a path at a node or at every corner, joining two paths at end points (or closing
//! one), and reversing any curve's direction.

use glam::DVec2;

use super::{EditError, check_node, rebuild};
use crate::geom::any::AnyCurve;
use crate::geom::bezier::Bezier;
use crate::geom::bspline::QuadraticBSpline;
use crate::geom::conic_arc::ConicArc;
use crate::geom::conic_path::{ConicPath, ConicPiece};
use crate::geom::formula::{BinOp, Expr, FormulaCurve};
use crate::geom::path::{JointKind, JointTolerances, Path};

/// Splits at node `node`. An open path becomes the two paths before and after the node (an
/// end node is [`EditError::SplitAtEnd`]); a closed path becomes one open path that starts and
/// ends at the node.
pub fn split_at_node(path: &Path, node: usize) -> Result<Vec<Path>, EditError> {
    check_node(path, node)?;
    let segs = path.segments();
    if path.is_closed() {
        let rotated: Vec<Bezier> = segs[node..].iter().chain(&segs[..node]).cloned().collect();
        return Ok(vec![rebuild(rotated, false)?]);
    }
    if node == 0 || node == segs.len() {
        return Err(EditError::SplitAtEnd { node });
    }
    Ok(vec![
        rebuild(segs[..node].to_vec(), false)?,
        rebuild(segs[node..].to_vec(), false)?,
    ])
}

/// The nodes whose joint is a corner by [`Path::classify_joints`] with `tol` (interior joints
/// and, for a closed path, the closing one at node 0), sorted.
pub fn corner_nodes(path: &Path, tol: &JointTolerances) -> Vec<usize> {
    let n = path.len();
    let mut out: Vec<usize> = path
        .classify_joints(tol)
        .iter()
        .filter(|j| j.kind == JointKind::Corner)
        .map(|j| (j.index + 1) % n)
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// Splits at every corner (by `tol`): an open path with k corners gives k + 1 open paths, a
/// closed one with k ≥ 1 corners gives k (the first starting at its first corner); without
/// corners the path is returned as it is. Each piece is corner-free, so each gets its own affine
/// arc length polyline (which a corner stops).
pub fn split_at_corners(path: &Path, tol: &JointTolerances) -> Result<Vec<Path>, EditError> {
    let corners = corner_nodes(path, tol);
    let segs = path.segments();
    let Some(&first) = corners.first() else {
        return Ok(vec![path.clone()]);
    };
    // Cut points as segment ranges [c_j, c_{j+1}); closed paths wrap around from the last.
    let mut cuts = corners.clone();
    if path.is_closed() {
        cuts.push(first + segs.len());
    } else {
        cuts.insert(0, 0);
        cuts.push(segs.len());
    }
    let n = segs.len();
    cuts.windows(2)
        .map(|w| rebuild((w[0]..w[1]).map(|i| segs[i % n].clone()).collect(), false))
        .collect()
}

/// [`split_at_corners`] for any curve kind, for the "split it there" of the affine arc length
/// polyline's corner message: a path (or a curve that is exactly one, see
/// [`super::as_path`]) splits at its corner nodes by `tol`; a conic path at the joints between
/// pieces where [`crate::geom::critical::corners`] finds a corner; a formula curve or a Bézier
/// has no joints and is returned as it is. Pieces come back as the curve's own kind (paths for
/// the exact conversions).
pub fn split_curve_at_corners(
    curve: &AnyCurve,
    tol: &JointTolerances,
) -> Result<Vec<AnyCurve>, EditError> {
    match curve {
        AnyCurve::Conic { conic } => {
            let cuts: Vec<usize> = crate::geom::critical::corners(conic)
                .into_iter()
                .map(|t| t.round() as usize)
                .collect();
            let pieces = conic.pieces();
            let mut bounds = vec![0];
            bounds.extend(cuts.into_iter().filter(|&c| c > 0 && c < pieces.len()));
            bounds.push(pieces.len());
            bounds.dedup();
            bounds
                .windows(2)
                .map(|w| Ok(ConicPath::new(pieces[w[0]..w[1]].to_vec())?.into()))
                .collect()
        }
        AnyCurve::Path { path } => Ok(split_at_corners(path, tol)?
            .into_iter()
            .map(Into::into)
            .collect()),
        // A B-spline's joints are tangent continuous; a Bézier and a formula have none.
        _ => Ok(vec![curve.clone()]),
    }
}

/// Which end of an open path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum PathEnd {
    /// Node 0.
    Start,
    /// The last node.
    End,
}

/// How [`join`] and [`close`] connect two end points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum JoinMode {
    /// The two end nodes become one, at their midpoint (the adjacent handles move with their
    /// node, so the shapes next to it are translated, not bent).
    Merge,
    /// A straight segment connects them (ends that coincide are merged instead).
    Line,
}

/// Translates the first control point (and the handle after it) of a segment to `p`.
fn move_start(seg: &Bezier, p: DVec2) -> Bezier {
    let mut s = seg.clone();
    let d = p - s.points()[0];
    let pts = s.points_mut();
    let last = pts.len() - 1;
    pts[0] = p;
    if last >= 2 {
        pts[1] += d;
    }
    s
}

/// Translates the last control point (and the handle before it) of a segment to `p`.
fn move_end(seg: &Bezier, p: DVec2) -> Bezier {
    move_start(&seg.reversed(), p).reversed()
}

/// Joins the `a_end` of `a` to the `b_end` of `b` into one open path (`a` is reversed where
/// `a_end` is its start, `b` where `b_end` is its end, so that the result runs through `a`
/// into `b`). With [`JoinMode::Merge`] ends farther apart than `max_gap` are refused
/// ([`EditError::EndsApart`]; pass `f64::INFINITY` to merge any two ends). Ends that coincide
/// exactly join without moving anything. Errors also for closed paths.
pub fn join(
    a: &Path,
    a_end: PathEnd,
    b: &Path,
    b_end: PathEnd,
    mode: JoinMode,
    max_gap: f64,
) -> Result<Path, EditError> {
    if a.is_closed() || b.is_closed() {
        return Err(EditError::AlreadyClosed);
    }
    let a = if a_end == PathEnd::Start {
        a.reversed()
    } else {
        a.clone()
    };
    let b = if b_end == PathEnd::End {
        b.reversed()
    } else {
        b.clone()
    };
    let mut segs: Vec<Bezier> = a.segments().to_vec();
    let tail: Vec<Bezier> = b.segments().to_vec();
    let rest = connect(&mut segs, tail, mode, max_gap)?;
    segs.extend(rest);
    rebuild(segs, false)
}

/// Connects the end of `head`'s last segment to the start of `tail` (see [`join`]); returns the
/// segments to append.
fn connect(
    head: &mut [Bezier],
    mut tail: Vec<Bezier>,
    mode: JoinMode,
    max_gap: f64,
) -> Result<Vec<Bezier>, EditError> {
    let (Some(last), Some(first)) = (head.last_mut(), tail.first_mut()) else {
        return Ok(tail);
    };
    let (p, q) = (last.points()[last.degree()], first.points()[0]);
    if p == q {
        return Ok(tail);
    }
    match mode {
        JoinMode::Line => {
            let mut out = vec![Bezier::new(vec![p, q])?];
            out.append(&mut tail);
            Ok(out)
        }
        JoinMode::Merge => {
            check_gap(p, q, max_gap)?;
            let m = (p + q) * 0.5;
            *last = move_end(last, m);
            *first = move_start(first, m);
            Ok(tail)
        }
    }
}

/// Closes an open path by joining its end to its start (see [`join`] for the modes).
pub fn close(path: &Path, mode: JoinMode, max_gap: f64) -> Result<Path, EditError> {
    if path.is_closed() {
        return Err(EditError::AlreadyClosed);
    }
    let mut segs: Vec<Bezier> = path.segments().to_vec();
    let (p, q) = (path.end(), path.start());
    if p != q {
        match mode {
            JoinMode::Line => segs.push(Bezier::new(vec![p, q])?),
            JoinMode::Merge => {
                check_gap(p, q, max_gap)?;
                let m = (p + q) * 0.5;
                let last = segs.len() - 1;
                segs[last] = move_end(&segs[last], m);
                segs[0] = move_start(&segs[0], m);
            }
        }
    }
    rebuild(segs, true)
}

/// Errors unless |p − q| ≤ max_gap (a valid tolerance).
fn check_gap(p: DVec2, q: DVec2, max_gap: f64) -> Result<(), EditError> {
    if max_gap.is_nan() || max_gap < 0.0 {
        return Err(EditError::Tolerance(max_gap));
    }
    let gap = (p - q).length();
    if gap > max_gap {
        return Err(EditError::EndsApart {
            gap,
            tolerance: max_gap,
        });
    }
    Ok(())
}

/// The curve traversed the other way, with the same point set: a path or Bézier with its
/// control points reversed, a B-spline with its control polygon reversed, a conic path with its
/// pieces reversed (each arc with its ends swapped and its tangents negated: the pencil
/// L0 L2 = μ M² is symmetric in the two ends, so μ is kept), a formula curve reparametrised by
/// t ↦ a + b − t on the same range.
pub fn reversed(curve: &AnyCurve) -> Result<AnyCurve, EditError> {
    Ok(match curve {
        AnyCurve::Path { path } => path.reversed().into(),
        AnyCurve::Bezier { bezier } => bezier.reversed().into(),
        AnyCurve::BSpline { bspline } => {
            let mut c = bspline.control().to_vec();
            c.reverse();
            QuadraticBSpline::new(c).map_err(EditError::from)?.into()
        }
        AnyCurve::Conic { conic } => {
            let pieces = conic
                .pieces()
                .iter()
                .rev()
                .map(|p| -> Result<ConicPiece, crate::geom::GeomError> {
                    match p {
                        ConicPiece::Line { p0, p2 } => Ok(ConicPiece::Line { p0: *p2, p2: *p0 }),
                        ConicPiece::Arc { arc } => Ok(ConicPiece::Arc {
                            arc: ConicArc::new(
                                arc.p2,
                                -arc.tangent2,
                                arc.p0,
                                -arc.tangent0,
                                arc.mu,
                            )?,
                        }),
                    }
                })
                .collect::<Result<Vec<_>, crate::geom::GeomError>>()?;
            ConicPath::new(pieces)?.into()
        }
        AnyCurve::Formula { formula } => reversed_formula(formula)?.into(),
    })
}

/// The expression with t replaced by `s`.
fn substitute(e: &Expr, s: &Expr) -> Expr {
    match e {
        Expr::T => s.clone(),
        Expr::Num(_) | Expr::Const(_) => e.clone(),
        Expr::Neg(a) => Expr::Neg(Box::new(substitute(a, s))),
        Expr::Call(f, a) => Expr::Call(*f, Box::new(substitute(a, s))),
        Expr::Bin(op, a, b) => {
            Expr::Bin(*op, Box::new(substitute(a, s)), Box::new(substitute(b, s)))
        }
    }
}

/// x(a + b − t), y(a + b − t) on [a, b] (written fully parenthesised; a + b as its f64).
fn reversed_formula(f: &FormulaCurve) -> Result<FormulaCurve, EditError> {
    let (a, b) = f.range();
    let s = Expr::Bin(BinOp::Sub, Box::new(Expr::Num(a + b)), Box::new(Expr::T));
    let x = substitute(f.x_expr(), &s).to_string();
    let y = substitute(f.y_expr(), &s).to_string();
    FormulaCurve::new(&x, &y, (a, b)).map_err(|e| {
        crate::geom::GeomError::from(crate::geom::Invalid::Formula(Box::new(e))).into()
    })
}

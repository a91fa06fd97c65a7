//! Node kinds as type designers use them: a *corner* node's handles are free, a *smooth* node's
//! handles stay collinear with it (on opposite sides; their lengths are free), a *symmetric*
//! node's handles are mirror images through it. [`move_handle`] moves one handle and keeps the
//! node's constraint; [`set_node_kind`] makes a node's handles satisfy a kind.
//!
//! Next to a line the line's direction is the tangent: a smooth or symmetric node between a
//! line and a curve keeps its one handle on the line's extension (the handle is projected onto
//! it), as Glyphs does.

use glam::DVec2;

use super::{EditError, check_node, incoming, outgoing, rebuild};
use crate::geom::bezier::Bezier;
use crate::geom::path::Path;

/// How a node constrains its two handles.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum NodeKind {
    /// Handles move independently.
    #[default]
    Corner,
    /// Handles collinear with the node, on opposite sides; lengths free.
    Smooth,
    /// Handles mirrored through the node (collinear and of equal length).
    Symmetric,
}

/// Which handle of a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum HandleSide {
    /// The last-but-one control point of the segment ending at the node.
    In,
    /// The second control point of the segment starting at the node.
    Out,
}

impl HandleSide {
    /// The other side.
    pub fn opposite(self) -> HandleSide {
        match self {
            HandleSide::In => HandleSide::Out,
            HandleSide::Out => HandleSide::In,
        }
    }

    fn name(self) -> &'static str {
        match self {
            HandleSide::In => "in",
            HandleSide::Out => "out",
        }
    }
}

/// Where a handle lives: (segment, control point index).
fn handle_slot(path: &Path, node: usize, side: HandleSide) -> Option<(usize, usize)> {
    match side {
        HandleSide::Out => {
            let s = outgoing(path, node)?;
            let d = path.segments()[s].degree();
            (d >= 2).then_some((s, 1))
        }
        HandleSide::In => {
            let s = incoming(path, node)?;
            let d = path.segments()[s].degree();
            (d >= 2).then_some((s, d - 1))
        }
    }
}

/// The direction of travel along the line next to the node on `side` (`In`: from the line's
/// start to the node; `Out`: from the node to the line's end), where that segment is a line of
/// non-zero length.
fn line_direction(path: &Path, node: usize, side: HandleSide) -> Option<DVec2> {
    let s = match side {
        HandleSide::In => incoming(path, node)?,
        HandleSide::Out => outgoing(path, node)?,
    };
    let p = path.segments()[s].points();
    (p.len() == 2)
        .then(|| (p[1] - p[0]).try_normalize())
        .flatten()
}

/// The handle's position, if the node has that handle.
pub fn handle(path: &Path, node: usize, side: HandleSide) -> Result<Option<DVec2>, EditError> {
    check_node(path, node)?;
    Ok(handle_slot(path, node, side).map(|(s, i)| path.segments()[s].points()[i]))
}

/// The node's kind as its geometry shows it: symmetric if both handles exist and are mirror
/// images to `rel_tol` of their length, smooth if they (or a handle and a neighbouring line)
/// are collinear and opposite within the angle `angle_tol` (radians), otherwise a corner (also
/// at an open end, or with a zero-length handle).
pub fn infer_node_kind(
    path: &Path,
    node: usize,
    angle_tol: f64,
    rel_tol: f64,
) -> Result<NodeKind, EditError> {
    let p = super::node_position(path, node)?;
    let arm = |side: HandleSide| -> Option<DVec2> {
        match handle_slot(path, node, side) {
            Some((s, i)) => Some(path.segments()[s].points()[i] - p),
            None => line_direction(path, node, side).map(|d| match side {
                HandleSide::In => -d,
                HandleSide::Out => d,
            }),
        }
    };
    let (Some(a), Some(b)) = (arm(HandleSide::In), arm(HandleSide::Out)) else {
        return Ok(NodeKind::Corner);
    };
    if a.length() == 0.0 || b.length() == 0.0 {
        return Ok(NodeKind::Corner);
    }
    let both_handles = handle_slot(path, node, HandleSide::In).is_some()
        && handle_slot(path, node, HandleSide::Out).is_some();
    if both_handles && (a + b).length() <= rel_tol * a.length().max(b.length()) {
        return Ok(NodeKind::Symmetric);
    }
    let angle = crate::geom::det(a, -b).atan2(a.dot(-b)).abs();
    Ok(if angle <= angle_tol {
        NodeKind::Smooth
    } else {
        NodeKind::Corner
    })
}

/// The path with one control point replaced.
fn with_point(path: &Path, slot: (usize, usize), p: DVec2) -> Result<Path, EditError> {
    let mut segs: Vec<Bezier> = path.segments().to_vec();
    segs[slot.0].points_mut()[slot.1] = p;
    rebuild(segs, path.is_closed())
}

/// Moves the `side` handle of `node` to `to` and keeps the node's `kind`:
/// - corner: only that handle moves;
/// - smooth: the opposite handle turns to the opposite direction, h' = p − |h − p| (to − p)/|to − p|,
///   keeping its length;
/// - symmetric: the opposite handle becomes the mirror image 2p − to.
///
/// If the opposite side is a line, the line's direction is the tangent: for a smooth or
/// symmetric node `to` is projected onto the line's extension beyond the node (at least zero
/// length). A move onto the node itself (zero-length handle) leaves the opposite handle alone.
/// Errors: no such node or handle, a non-finite `to`.
pub fn move_handle(
    path: &Path,
    node: usize,
    side: HandleSide,
    to: DVec2,
    kind: NodeKind,
) -> Result<Path, EditError> {
    check_node(path, node)?;
    if !to.is_finite() {
        return Err(EditError::NonFinitePoint(to));
    }
    let slot = handle_slot(path, node, side).ok_or(EditError::NoHandle {
        node,
        side: side.name(),
    })?;
    let p = super::node_position(path, node)?;
    if kind == NodeKind::Corner {
        return with_point(path, slot, to);
    }
    let other = side.opposite();
    if let Some(d) = line_direction(path, node, other) {
        // The handle continues the line: out handles along d, in handles against it.
        let dir = match side {
            HandleSide::Out => d,
            HandleSide::In => -d,
        };
        let len = (to - p).dot(dir).max(0.0);
        return with_point(path, slot, p + dir * len);
    }
    let moved = with_point(path, slot, to)?;
    let Some(oslot) = handle_slot(path, node, other) else {
        return Ok(moved);
    };
    let v = to - p;
    if v.length() == 0.0 {
        return Ok(moved);
    }
    let o = moved.segments()[oslot.0].points()[oslot.1];
    let target = match kind {
        NodeKind::Symmetric => p - v,
        _ => p - v * ((o - p).length() / v.length()),
    };
    with_point(&moved, oslot, target)
}

/// Makes the node's handles satisfy `kind` with as little change as possible: smooth turns both
/// handles (keeping their lengths) onto the bisector of their directions (onto a neighbouring
/// line's direction if there is one); symmetric also gives both the mean of their lengths. A
/// corner changes nothing. Handles of zero length, and open ends, are left as they are.
pub fn set_node_kind(path: &Path, node: usize, kind: NodeKind) -> Result<Path, EditError> {
    check_node(path, node)?;
    if kind == NodeKind::Corner {
        return Ok(path.clone());
    }
    let p = super::node_position(path, node)?;
    let slots = [
        handle_slot(path, node, HandleSide::In),
        handle_slot(path, node, HandleSide::Out),
    ];
    let pos = |s: Option<(usize, usize)>| s.map(|(a, i)| path.segments()[a].points()[i] - p);
    let (a, b) = (pos(slots[0]), pos(slots[1]));
    // The out direction u: a line's own direction, else the bisector of −a and b.
    let line = line_direction(path, node, HandleSide::Out)
        .or_else(|| line_direction(path, node, HandleSide::In));
    let u = match (line, a, b) {
        (Some(d), _, _) => d,
        (None, Some(a), Some(b)) => match (b.try_normalize(), (-a).try_normalize()) {
            (Some(x), Some(y)) => (x + y).try_normalize().unwrap_or(x),
            _ => return Ok(path.clone()),
        },
        _ => return Ok(path.clone()),
    };
    let (mut la, mut lb) = (a.map_or(0.0, |v| v.length()), b.map_or(0.0, |v| v.length()));
    if kind == NodeKind::Symmetric && a.is_some() && b.is_some() {
        let m = 0.5 * (la + lb);
        (la, lb) = (m, m);
    }
    let mut out = path.clone();
    if let (Some(s), true) = (slots[0], la > 0.0) {
        out = with_point(&out, s, p - u * la)?;
    }
    if let (Some(s), true) = (slots[1], lb > 0.0) {
        out = with_point(&out, s, p + u * lb)?;
    }
    Ok(out)
}

//! Path operations of a vector editor, as pure functions from paths to new paths: split at a
//! node or at every corner, join at end points, reverse, insert a node (exact subdivision),
//! delete a node with its neighbours re-fitted within a tolerance, convert a segment between a
//! line and a curve, and node kinds (corner, smooth, symmetric) with the handle moves that keep
//! them.
//!
//! # Nodes and handles
//!
//! A [`Path`] with n segments has nodes 0..=n when open and 0..n when closed: node i is the start
//! of segment i, and the last node of an open path is the end of segment n − 1 (a closed path's
//! node 0 is also the end of its last segment). The *out* handle of node i is the second control
//! point of segment i, its *in* handle the last-but-one of the segment ending there, where that
//! segment is a quadratic or a cubic (a line has no handles; a quadratic's one control point is
//! the out handle of its start and the in handle of its end).
//!
//! The parts: [`nodes`] (node kinds and constrained handle moves), [`split`] (splitting, joining,
//! reversing), [`segment`] (inserting a node, line ↔ curve), [`refit`] (deleting a node with the
//! two-sided deviation of the re-fitted segment).

pub mod nodes;
pub mod refit;
pub mod segment;
pub mod split;

#[cfg(test)]
mod tests;

use glam::DVec2;

use super::any::AnyCurve;
use super::bezier::Bezier;
use super::error::GeomError;
use super::path::Path;

pub use nodes::{HandleSide, NodeKind, handle, infer_node_kind, move_handle, set_node_kind};
pub use refit::{NodeDeletion, delete_node, two_sided_deviation};
pub use segment::{curve_to_line, insert_node, line_to_curve, nearest_parameter};
pub use split::{
    JoinMode, PathEnd, close, corner_nodes, join, reversed, split_at_corners, split_at_node,
    split_curve_at_corners,
};

/// Why a path edit cannot be done. The document stays as it was.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EditError {
    /// A node number outside the path.
    #[error("no node {node}: the path has {nodes} nodes")]
    NoNode {
        /// The number asked for.
        node: usize,
        /// How many nodes there are.
        nodes: usize,
    },
    /// A segment number outside the path.
    #[error("no segment {segment}: the path has {segments} segments")]
    NoSegment {
        /// The number asked for.
        segment: usize,
        /// How many segments there are.
        segments: usize,
    },
    /// An edit that needs a path (or a curve that converts to one exactly) got another kind.
    #[error("{edit} needs a path; a {kind} curve has no nodes to edit (convert it first)")]
    NotAPath {
        /// The edit.
        edit: &'static str,
        /// The curve's kind.
        kind: &'static str,
    },
    /// Splitting an open path at one of its ends splits nothing off.
    #[error("node {node} is an end of the open path: nothing to split there")]
    SplitAtEnd {
        /// The node.
        node: usize,
    },
    /// Deleting the last segment's node would leave no path.
    #[error(
        "the path has only one segment: deleting a node would leave nothing (delete the curve)"
    )]
    OnlySegment,
    /// A parameter outside the open interior of the domain, or at a node.
    #[error("parameter {t} is not strictly inside a segment of a path with {segments} segments")]
    NotInsideSegment {
        /// The parameter.
        t: f64,
        /// Segments of the path.
        segments: usize,
    },
    /// A node without the handle asked for (next to a line, or at an open end).
    #[error("node {node} has no {side} handle")]
    NoHandle {
        /// The node.
        node: usize,
        /// "in" or "out".
        side: &'static str,
    },
    /// Ends to join that are too far apart.
    #[error("the ends are {gap:e} apart, more than the join tolerance {tolerance:e}")]
    EndsApart {
        /// Their distance.
        gap: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// Joining or closing a path that is already closed.
    #[error("a closed path has no end points to join")]
    AlreadyClosed,
    /// A tolerance that is not a finite number ≥ 0.
    #[error("tolerance must be a finite number ≥ 0, got {0}")]
    Tolerance(f64),
    /// A point that is not finite.
    #[error("the point ({}, {}) is not finite", .0.x, .0.y)]
    NonFinitePoint(DVec2),
    /// The geometry core refused the result.
    #[error("{0}")]
    Geom(#[from] GeomError),
}

/// The curve as a path where that is exact: a path itself, a Bézier of degree 1..=3 (one
/// segment), a uniform quadratic B-spline (its chain of quadratic Béziers). `None` for formula
/// curves, conic paths and Béziers of degree > 3.
pub fn as_path(curve: &AnyCurve) -> Option<Path> {
    match curve {
        AnyCurve::Path { path } => Some(path.clone()),
        AnyCurve::Bezier { bezier } if (1..=3).contains(&bezier.degree()) => {
            Path::from_beziers(vec![bezier.clone()], false).ok()
        }
        AnyCurve::BSpline { bspline } => {
            let segs = bspline.to_quadratic_beziers().ok()?;
            Path::from_beziers(segs, false).ok()
        }
        _ => None,
    }
}

/// [`as_path`], or [`EditError::NotAPath`] naming the edit.
pub fn require_path(curve: &AnyCurve, edit: &'static str) -> Result<Path, EditError> {
    as_path(curve).ok_or(EditError::NotAPath {
        edit,
        kind: curve.kind_name(),
    })
}

/// Number of nodes: n + 1 for an open path of n segments, n for a closed one.
pub fn node_count(path: &Path) -> usize {
    path.len() + usize::from(!path.is_closed())
}

/// The position of node `node`.
pub fn node_position(path: &Path, node: usize) -> Result<DVec2, EditError> {
    check_node(path, node)?;
    Ok(match path.segment(node) {
        Some(s) => s.points()[0],
        None => path.end(),
    })
}

/// Errors unless `node` is a node of the path.
fn check_node(path: &Path, node: usize) -> Result<(), EditError> {
    let nodes = node_count(path);
    if node < nodes {
        Ok(())
    } else {
        Err(EditError::NoNode { node, nodes })
    }
}

/// The segment ending at node `node` (`None` at the start of an open path).
fn incoming(path: &Path, node: usize) -> Option<usize> {
    match node {
        0 if path.is_closed() => Some(path.len() - 1),
        0 => None,
        i => Some(i - 1),
    }
}

/// The segment starting at node `node` (`None` at the end of an open path).
fn outgoing(path: &Path, node: usize) -> Option<usize> {
    (node < path.len()).then_some(node)
}

/// A path from segments, with the geometry core's validation.
fn rebuild(segments: Vec<Bezier>, closed: bool) -> Result<Path, EditError> {
    Ok(Path::from_beziers(segments, closed)?)
}

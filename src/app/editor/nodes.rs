//! Node types on paths, as type designers expect them: a corner's two handles are free, a smooth
//! node's handles stay collinear through the anchor (their lengths free), a symmetric node's
//! handles are mirror images. Stored per anchor in `CurveItem::nodes`; a path without stored
//! types (an imported one) gets them from its geometry ([`infer_nodes`]).
//!
//! Control points are numbered as `AnyCurve::control_points` numbers them: segment s's points
//! follow segment s − 1's, sharing the joint. Anchor k is the start of segment k (and the end of
//! the last one); only cubic segments have handles that pair up (a quadratic's one control point
//! belongs to both its ends).

use glam::DVec2;

use crate::geom::path::Path;

pub use crate::app::document::NodeKind;

/// What a control point of a path is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Anchor `k`.
    Anchor(usize),
    /// A cubic handle of anchor `anchor`; `opposite` is the handle on the anchor's other side,
    /// when that side is a cubic too.
    Handle {
        /// The anchor.
        anchor: usize,
        /// The anchor's control point index.
        anchor_point: usize,
        /// The other handle of the same anchor.
        opposite: Option<usize>,
    },
    /// A control point that pairs with nothing (a quadratic's).
    Free,
}

/// The anchors and handles of a path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Topology {
    /// Control point index of each anchor (open: segments + 1 anchors; closed: one per segment,
    /// the last point being anchor 0's twin).
    pub anchors: Vec<usize>,
    /// Per anchor: (in-handle, out-handle) control point indices where those sides are cubic.
    pub handles: Vec<(Option<usize>, Option<usize>)>,
    /// Whether the path is closed.
    pub closed: bool,
    /// The number of control points.
    pub points: usize,
}

impl Topology {
    /// The topology of `path`.
    pub fn of(path: &Path) -> Self {
        let segs = path.segments();
        let closed = path.is_closed();
        let mut base = Vec::with_capacity(segs.len() + 1);
        let mut b = 0usize;
        for s in segs {
            base.push(b);
            b += s.points().len().saturating_sub(1);
        }
        base.push(b);
        let points = b + 1;
        let n_anchors = if closed { segs.len() } else { segs.len() + 1 };
        let anchors: Vec<usize> = base[..n_anchors].to_vec();
        let mut handles = vec![(None, None); n_anchors];
        for (s, seg) in segs.iter().enumerate() {
            if seg.points().len() == 4 {
                handles[s].1 = Some(base[s] + 1);
                let end = if closed { (s + 1) % n_anchors } else { s + 1 };
                handles[end].0 = Some(base[s] + 2);
            }
        }
        Topology {
            anchors,
            handles,
            closed,
            points,
        }
    }

    /// The anchor a control point index belongs to as an anchor (the closed path's last point
    /// is anchor 0).
    pub fn anchor_of(&self, i: usize) -> Option<usize> {
        if self.closed && i + 1 == self.points {
            return Some(0);
        }
        self.anchors.iter().position(|&a| a == i)
    }

    /// The role of control point `i`.
    pub fn role(&self, i: usize) -> Role {
        if let Some(k) = self.anchor_of(i) {
            return Role::Anchor(k);
        }
        for (k, &(hin, hout)) in self.handles.iter().enumerate() {
            if hin == Some(i) {
                return Role::Handle {
                    anchor: k,
                    anchor_point: self.anchors[k],
                    opposite: hout,
                };
            }
            if hout == Some(i) {
                return Role::Handle {
                    anchor: k,
                    anchor_point: self.anchors[k],
                    opposite: hin,
                };
            }
        }
        Role::Free
    }

    /// The other index of the same point (a closed path's first and last), if any.
    pub fn twin(&self, i: usize) -> Option<usize> {
        if !self.closed || self.points < 2 {
            return None;
        }
        if i == 0 {
            Some(self.points - 1)
        } else if i + 1 == self.points {
            Some(0)
        } else {
            None
        }
    }
}

/// Relative tolerance for reading node types off the geometry.
pub const INFER_TOL: f64 = 1e-9;

/// The node types a path's geometry shows: symmetric where the two handles are mirror images,
/// smooth where they are collinear through the anchor on opposite sides, corner otherwise (and
/// at the ends of an open path, and where a side has no handle).
pub fn infer_nodes(path: &Path, topo: &Topology) -> Vec<NodeKind> {
    let pts = crate::geom::AnyCurve::Path { path: path.clone() }.control_points();
    topo.anchors
        .iter()
        .zip(&topo.handles)
        .map(|(&a, &(hin, hout))| {
            let (Some(i), Some(o)) = (hin, hout) else {
                return NodeKind::Corner;
            };
            let (u, v) = (pts[i] - pts[a], pts[o] - pts[a]);
            let (lu, lv) = (u.length(), v.length());
            if lu == 0.0 || lv == 0.0 {
                return NodeKind::Corner;
            }
            let collinear = u.perp_dot(v).abs() <= INFER_TOL * lu * lv && u.dot(v) < 0.0;
            if !collinear {
                NodeKind::Corner
            } else if (lu - lv).abs() <= INFER_TOL * lu.max(lv) {
                NodeKind::Symmetric
            } else {
                NodeKind::Smooth
            }
        })
        .collect()
}

/// The node types of a path: the stored ones when they fit its anchors, else the inferred.
pub fn nodes_of(stored: &[NodeKind], path: &Path, topo: &Topology) -> Vec<NodeKind> {
    if stored.len() == topo.anchors.len() {
        stored.to_vec()
    } else {
        infer_nodes(path, topo)
    }
}

/// `path` with its control points (in `control_points` numbering) replaced by `pts` (the same
/// count); `None` when the count differs or the result is no valid path.
pub fn path_with_points(path: &Path, pts: &[DVec2]) -> Option<Path> {
    let mut segs = Vec::with_capacity(path.len());
    let mut base = 0usize;
    for s in path.segments() {
        let d = s.points().len().checked_sub(1)?;
        let slice = pts.get(base..=base + d)?;
        segs.push(crate::geom::Bezier::new(slice.to_vec()).ok()?);
        base += d;
    }
    if base + 1 != pts.len() {
        return None;
    }
    Path::from_beziers(segs, path.is_closed()).ok()
}

/// The commands that make the anchors `anchors` of curve `ci` (a path) nodes of `kind`: the
/// node types, and for smooth / symmetric the handles aligned by
/// `geom::path_edit::set_node_kind` (the one model of node kinds and their handle moves). Empty
/// when nothing changes or the curve is no path.
pub fn set_kind_commands(
    item: &crate::app::document::CurveItem,
    ci: usize,
    anchors: &[usize],
    kind: NodeKind,
) -> Vec<super::commands::Command> {
    use super::commands::Command;
    let crate::geom::AnyCurve::Path { path } = &item.curve else {
        return Vec::new();
    };
    let topo = Topology::of(path);
    let before = nodes_of(&item.nodes, path, &topo);
    let mut after = before.clone();
    let mut np = path.clone();
    for &k in anchors {
        let Some(slot) = after.get_mut(k) else {
            continue;
        };
        *slot = kind;
        if let Ok(p) = crate::geom::path_edit::set_node_kind(&np, k, kind) {
            np = p;
        }
    }
    let mut out = Vec::new();
    if &np != path {
        out.push(Command::SetCurve {
            curve: ci,
            before: item.curve.clone(),
            after: np.into(),
        });
    }
    if after != item.nodes {
        out.push(Command::SetNodes {
            curve: ci,
            before: item.nodes.clone(),
            after,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Bezier;

    fn path(closed: bool) -> Path {
        let p = |x: f64, y: f64| DVec2::new(x, y);
        let mut segs = vec![
            Bezier::new(vec![p(0.0, 0.0), p(1.0, 1.0), p(2.0, 1.0), p(3.0, 0.0)]).expect("c"),
            Bezier::new(vec![p(3.0, 0.0), p(4.0, -1.0), p(5.0, 0.0)]).expect("q"),
            Bezier::new(vec![p(5.0, 0.0), p(6.0, 0.0), p(7.0, 1.0), p(8.0, 0.0)]).expect("c"),
        ];
        if closed {
            segs.push(
                Bezier::new(vec![p(8.0, 0.0), p(8.0, -3.0), p(-1.0, -1.0), p(0.0, 0.0)])
                    .expect("c"),
            );
        }
        Path::from_beziers(segs, closed).expect("path")
    }

    #[test]
    fn roles_follow_the_control_point_numbering() {
        let t = Topology::of(&path(false));
        // Points: 0 1 2 3 | 4 5 | 6 7 8 (shared joints).
        assert_eq!(t.points, 9);
        assert_eq!(t.anchors, vec![0, 3, 5, 8]);
        assert_eq!(t.role(3), Role::Anchor(1));
        assert_eq!(
            t.role(4),
            Role::Free,
            "a quadratic's control point pairs with nothing"
        );
        assert_eq!(
            t.role(2),
            Role::Handle {
                anchor: 1,
                anchor_point: 3,
                opposite: None
            }
        );
        let c = Topology::of(&path(true));
        assert_eq!(c.anchors, vec![0, 3, 5, 8]);
        assert_eq!(c.points, 12);
        assert_eq!(c.twin(0), Some(11));
        assert_eq!(c.role(11), Role::Anchor(0));
        assert_eq!(
            c.role(1),
            Role::Handle {
                anchor: 0,
                anchor_point: 0,
                opposite: Some(10)
            }
        );
    }

    #[test]
    fn aligning_makes_what_inference_reads_back() {
        let a = DVec2::new(1.0, 2.0);
        let (hin, hout) = (DVec2::new(0.0, 2.5), DVec2::new(2.0, 3.0));
        let seg1 =
            Bezier::new(vec![DVec2::new(-3.0, 0.0), DVec2::new(-2.0, 1.0), hin, a]).expect("c");
        let seg2 =
            Bezier::new(vec![a, hout, DVec2::new(4.0, 1.0), DVec2::new(5.0, 0.0)]).expect("c");
        let p = Path::from_beziers(vec![seg1, seg2], false).expect("path");
        let item = crate::app::document::CurveItem::new("p", p.clone().into());
        for kind in [NodeKind::Smooth, NodeKind::Symmetric] {
            let cmds = set_kind_commands(&item, 0, &[1], kind);
            let Some(super::super::commands::Command::SetCurve {
                after: crate::geom::AnyCurve::Path { path: q },
                ..
            }) = cmds.first()
            else {
                panic!("the handles move: {cmds:?}")
            };
            let t = Topology::of(q);
            assert_eq!(infer_nodes(q, &t)[1], kind);
            let pts = crate::geom::AnyCurve::Path { path: q.clone() }.control_points();
            if kind == NodeKind::Smooth {
                // Lengths kept.
                assert!(((a - pts[2]).length() - (a - hin).length()).abs() < 1e-12);
                assert!(((pts[4] - a).length() - (hout - a).length()).abs() < 1e-12);
            }
        }
        let p = path(false);
        let t = Topology::of(&p);
        assert_eq!(infer_nodes(&p, &t), vec![NodeKind::Corner; 4]);
    }
}

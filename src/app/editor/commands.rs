//! Commands and the undo history. Nothing edits the [`Document`] except [`Command::apply`]; every
//! command stores the absolute state before and after, so undo restores the document bit for bit
//! (no accumulated floating-point deltas) and redo re-applies it.
//!
//! A gesture (a drag of points, a slider drag) is one undo step: commands sent with the same
//! [`EditKind::Gesture`] key while that gesture is open merge into the step on top of the stack
//! (keeping the first command's "before").

use glam::DVec2;

use crate::app::document::{
    CurveItem, Document, FitSettings, NodeKind, Overlays, PolylineSettings,
};
use crate::geom::bspline::QuadraticBSpline;
use crate::geom::{AnyCurve, Bezier};

/// One reversible change of the document.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Move control points of one curve: `(index, from, to)` with absolute positions.
    MovePoints {
        /// Curve index.
        curve: usize,
        /// Point index, old position, new position.
        moves: Vec<(usize, DVec2, DVec2)>,
    },
    /// Replace one curve's geometry (insert/delete a point, elevate the degree, edit a formula).
    SetCurve {
        /// Curve index.
        curve: usize,
        /// Before.
        before: AnyCurve,
        /// After.
        after: AnyCurve,
    },
    /// Insert a curve at an index.
    AddCurve {
        /// Where.
        index: usize,
        /// The curve.
        item: CurveItem,
    },
    /// Remove the curve at an index (it must equal `item`).
    RemoveCurve {
        /// Where.
        index: usize,
        /// The curve removed (for undo).
        item: CurveItem,
    },
    /// Insert several curves at `index` (an SVG import: one undo step).
    AddCurves {
        /// Where the first goes.
        index: usize,
        /// The curves, in order.
        items: Vec<CurveItem>,
    },
    /// Rename a curve.
    Rename {
        /// Curve index.
        curve: usize,
        /// Before.
        before: String,
        /// After.
        after: String,
    },
    /// Show or hide a curve.
    SetVisible {
        /// Curve index.
        curve: usize,
        /// The new visibility.
        visible: bool,
    },
    /// Change overlay toggles or parameters.
    SetOverlays {
        /// Before.
        before: Box<Overlays>,
        /// After.
        after: Box<Overlays>,
    },
    /// Change the polyline parameters.
    SetPolyline {
        /// Before.
        before: PolylineSettings,
        /// After.
        after: PolylineSettings,
    },
    /// Change the fit parameters.
    SetFit {
        /// Before.
        before: FitSettings,
        /// After.
        after: FitSettings,
    },
    /// Change a path's node types (`CurveItem::nodes`).
    SetNodes {
        /// Curve index.
        curve: usize,
        /// Before.
        before: Vec<NodeKind>,
        /// After.
        after: Vec<NodeKind>,
    },
}

/// Why a command could not be applied (stale indices: the command does not match the document).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("command does not apply to this document: {0}")]
pub struct CommandError(pub String);

/// The points of `curve` moved to `to` (in order); see [`Command::moving`].
pub fn moved_curve(curve: &AnyCurve, to: &[(usize, DVec2)]) -> Result<AnyCurve, CommandError> {
    let mut c = curve.clone();
    for &(i, p) in to {
        set_point(&mut c, i, p)?;
    }
    Ok(c)
}

fn set_point(curve: &mut AnyCurve, i: usize, p: DVec2) -> Result<(), CommandError> {
    match curve {
        AnyCurve::Bezier { bezier } => {
            let pts = bezier.points_mut();
            let slot = pts
                .get_mut(i)
                .ok_or_else(|| CommandError(format!("no control point {i}")))?;
            *slot = p;
            Ok(())
        }
        AnyCurve::Path { path } => {
            // Rebuild the path with point i (in `control_points` numbering) moved.
            let mut segs: Vec<Bezier> = path.segments().to_vec();
            let closed = path.is_closed();
            let last: usize = segs
                .iter()
                .map(|s| s.points().len().saturating_sub(1))
                .sum();
            // A closed path's first and last points are one point: moving one moves both.
            let twin = match i {
                0 if closed => Some(last),
                _ if closed && i == last => Some(0),
                _ => None,
            };
            // Segment si's point j has number base + j; base advances by len − 1 (shared joints).
            let mut base = 0usize;
            let mut hit = false;
            for seg in segs.iter_mut() {
                let pts = seg.points_mut();
                for (j, q) in pts.iter_mut().enumerate() {
                    if base + j == i || Some(base + j) == twin {
                        *q = p;
                        hit = true;
                    }
                }
                base += pts.len().saturating_sub(1);
            }
            if !hit {
                return Err(CommandError(format!("no control point {i}")));
            }
            let rebuilt = crate::geom::path::Path::from_beziers(segs, closed)
                .map_err(|e| CommandError(e.to_string()))?;
            *path = rebuilt;
            Ok(())
        }
        AnyCurve::BSpline { bspline } => {
            let mut c = bspline.control().to_vec();
            let slot = c
                .get_mut(i)
                .ok_or_else(|| CommandError(format!("no control point {i}")))?;
            *slot = p;
            *bspline = QuadraticBSpline::new(c).map_err(|e| CommandError(e.to_string()))?;
            Ok(())
        }
        AnyCurve::Formula { .. } => Err(CommandError("formula curves have no points".into())),
        AnyCurve::Conic { conic } => {
            *conic = conic
                .with_joint_moved(i, p)
                .map_err(|e| CommandError(e.to_string()))?;
            Ok(())
        }
    }
}

impl Command {
    /// The command that moves points `(index, from, to)` of curve `ci`: [`Command::MovePoints`],
    /// or for a conic path (whose joint moves recompute the arcs' shapes, so that moving back
    /// need not give the same bits) a [`Command::SetCurve`] with the whole curve before and
    /// after, so that undo is exact. `None` when the move is refused.
    pub fn moving(curve: &AnyCurve, ci: usize, moves: Vec<(usize, DVec2, DVec2)>) -> Option<Self> {
        match curve {
            AnyCurve::Conic { .. } => {
                let to: Vec<(usize, DVec2)> = moves.iter().map(|m| (m.0, m.2)).collect();
                let after = moved_curve(curve, &to).ok()?;
                Some(Command::SetCurve {
                    curve: ci,
                    before: curve.clone(),
                    after,
                })
            }
            _ => Some(Command::MovePoints { curve: ci, moves }),
        }
    }

    /// The curve whose geometry a point move or curve replacement changes (those commute
    /// with each other when their curves differ).
    fn moved_curve(&self) -> Option<usize> {
        match self {
            Command::MovePoints { curve, .. } | Command::SetCurve { curve, .. } => Some(*curve),
            _ => None,
        }
    }

    /// Applies the command (forward).
    pub fn apply(&self, doc: &mut Document) -> Result<(), CommandError> {
        self.run(doc, false)
    }

    /// Reverts the command (backward).
    pub fn revert(&self, doc: &mut Document) -> Result<(), CommandError> {
        self.run(doc, true)
    }

    fn item(doc: &mut Document, i: usize) -> Result<&mut CurveItem, CommandError> {
        doc.curves
            .get_mut(i)
            .ok_or_else(|| CommandError(format!("no curve {i}")))
    }

    fn run(&self, doc: &mut Document, back: bool) -> Result<(), CommandError> {
        match self {
            Command::MovePoints { curve, moves } => {
                let it = Self::item(doc, *curve)?;
                let mut c = it.curve.clone();
                let ordered: Box<dyn Iterator<Item = &(usize, DVec2, DVec2)>> = if back {
                    Box::new(moves.iter().rev())
                } else {
                    Box::new(moves.iter())
                };
                for &(i, from, to) in ordered {
                    set_point(&mut c, i, if back { from } else { to })?;
                }
                it.curve = c;
            }
            Command::SetCurve {
                curve,
                before,
                after,
            } => {
                Self::item(doc, *curve)?.curve = if back { before } else { after }.clone();
            }
            Command::AddCurve { index, item } | Command::RemoveCurve { index, item } => {
                let add = matches!(self, Command::AddCurve { .. }) != back;
                if add {
                    if *index > doc.curves.len() {
                        return Err(CommandError(format!("no slot {index}")));
                    }
                    doc.curves.insert(*index, item.clone());
                } else {
                    if *index >= doc.curves.len() {
                        return Err(CommandError(format!("no curve {index}")));
                    }
                    doc.curves.remove(*index);
                }
            }
            Command::AddCurves { index, items } => {
                if back {
                    if *index + items.len() > doc.curves.len() {
                        return Err(CommandError(format!(
                            "no curves {index}..{}",
                            index + items.len()
                        )));
                    }
                    doc.curves.drain(*index..*index + items.len());
                } else {
                    if *index > doc.curves.len() {
                        return Err(CommandError(format!("no slot {index}")));
                    }
                    doc.curves.splice(*index..*index, items.iter().cloned());
                }
            }
            Command::Rename {
                curve,
                before,
                after,
            } => {
                Self::item(doc, *curve)?.name = if back { before } else { after }.clone();
            }
            Command::SetVisible { curve, visible } => {
                Self::item(doc, *curve)?.visible = *visible != back;
            }
            Command::SetOverlays { before, after } => {
                doc.overlays = if back { before } else { after }.as_ref().clone();
            }
            Command::SetPolyline { before, after } => {
                doc.polyline = if back { before } else { after }.clone();
            }
            Command::SetFit { before, after } => {
                doc.fit = if back { before } else { after }.clone();
            }
            Command::SetNodes {
                curve,
                before,
                after,
            } => {
                Self::item(doc, *curve)?.nodes = if back { before } else { after }.clone();
            }
        }
        Ok(())
    }

    /// Merges `next` (sent later in the same gesture) into `self` when both change the same
    /// thing; returns false when they cannot merge.
    fn merge(&mut self, next: &Command) -> bool {
        match (self, next) {
            (
                Command::MovePoints { curve, moves },
                Command::MovePoints {
                    curve: c2,
                    moves: m2,
                },
            ) if curve == c2 => {
                for &(i, from, to) in m2 {
                    match moves.iter_mut().find(|m| m.0 == i) {
                        Some(m) => m.2 = to,
                        None => moves.push((i, from, to)),
                    }
                }
                true
            }
            (Command::SetOverlays { after, .. }, Command::SetOverlays { after: a2, .. }) => {
                *after = a2.clone();
                true
            }
            (Command::SetPolyline { after, .. }, Command::SetPolyline { after: a2, .. }) => {
                *after = a2.clone();
                true
            }
            (Command::SetFit { after, .. }, Command::SetFit { after: a2, .. }) => {
                *after = a2.clone();
                true
            }
            (
                Command::SetNodes { curve, after, .. },
                Command::SetNodes {
                    curve: c2,
                    after: a2,
                    ..
                },
            ) if curve == c2 => {
                *after = a2.clone();
                true
            }
            (
                Command::SetCurve { curve, after, .. },
                Command::SetCurve {
                    curve: c2,
                    after: a2,
                    ..
                },
            ) if curve == c2 => {
                *after = a2.clone();
                true
            }
            _ => false,
        }
    }
}

/// How a command relates to the commands before it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EditKind {
    /// Its own undo step.
    Discrete,
    /// Part of a gesture identified by the key: merges into the open step of the same key.
    Gesture(u64),
}

/// One undo step: the commands in the order applied, and a label for the menu.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// What the step did ("Move points", …).
    pub label: String,
    /// Commands in application order.
    pub commands: Vec<Command>,
}

/// Undo and redo stacks, and the document revision (bumped by every change).
#[derive(Debug, Default, Clone)]
pub struct History {
    undo: Vec<Step>,
    redo: Vec<Step>,
    open_gesture: Option<u64>,
    revision: u64,
    saved_revision: u64,
    /// Revisions are unique even after undo: every apply, undo and redo takes a new one.
    next_revision: u64,
}

impl History {
    /// An empty history at revision 0 (saved).
    pub fn new() -> Self {
        History::default()
    }

    /// The document revision (changes with every apply, undo and redo).
    pub fn revision(&self) -> u64 {
        self.revision
    }

    fn bump(&mut self) {
        self.next_revision += 1;
        self.revision = self.next_revision;
    }

    /// Whether the document differs from the last [`History::mark_saved`].
    pub fn is_dirty(&self) -> bool {
        self.revision != self.saved_revision
    }

    /// Marks the document as differing from any saved file (a recovered copy).
    pub fn force_dirty(&mut self) {
        self.saved_revision = u64::MAX;
    }

    /// Records the current revision as saved.
    pub fn mark_saved(&mut self) {
        self.saved_revision = self.revision;
    }

    /// Number of undo steps.
    pub fn undo_len(&self) -> usize {
        self.undo.len()
    }

    /// Number of redo steps.
    pub fn redo_len(&self) -> usize {
        self.redo.len()
    }

    /// Label of the step undo would revert.
    pub fn undo_label(&self) -> Option<&str> {
        self.undo.last().map(|s| s.label.as_str())
    }

    /// Applies `cmd` to `doc` and records it (clears redo). A gesture command merges into the
    /// open step of the same gesture.
    pub fn apply(
        &mut self,
        doc: &mut Document,
        cmd: Command,
        kind: EditKind,
        label: &str,
    ) -> Result<(), CommandError> {
        cmd.apply(doc)?;
        self.redo.clear();
        self.bump();
        if let EditKind::Gesture(g) = kind
            && self.open_gesture == Some(g)
            && let Some(step) = self.undo.last_mut()
        {
            // Merge into the latest command of the step that changes the same thing; moves of
            // other curves' points commute with it (a drag of points on several curves).
            for c in step.commands.iter_mut().rev() {
                if c.merge(&cmd) {
                    return Ok(());
                }
                let commutes = matches!(
                    (c.moved_curve(), cmd.moved_curve()),
                    (Some(a), Some(b)) if a != b
                );
                if !commutes {
                    break;
                }
            }
            step.commands.push(cmd);
            return Ok(());
        }
        self.open_gesture = match kind {
            EditKind::Gesture(g) => Some(g),
            EditKind::Discrete => None,
        };
        self.undo.push(Step {
            label: label.to_string(),
            commands: vec![cmd],
        });
        Ok(())
    }

    /// Applies `commands` in order as one undo step labelled `label`. All or nothing: when
    /// one is refused, those applied before it are reverted and the document is as it was.
    pub fn apply_all(
        &mut self,
        doc: &mut Document,
        commands: Vec<Command>,
        label: &str,
    ) -> Result<(), CommandError> {
        if commands.is_empty() {
            return Ok(());
        }
        for (k, c) in commands.iter().enumerate() {
            if let Err(e) = c.apply(doc) {
                for done in commands[..k].iter().rev() {
                    let _ = done.revert(doc);
                }
                return Err(e);
            }
        }
        self.redo.clear();
        self.bump();
        self.open_gesture = None;
        self.undo.push(Step {
            label: label.to_string(),
            commands,
        });
        Ok(())
    }

    /// The gesture whose step is open (its edits merge into the top step).
    pub fn open_gesture(&self) -> Option<u64> {
        self.open_gesture
    }

    /// Closes the open gesture: the next command starts a new step.
    pub fn end_gesture(&mut self) {
        self.open_gesture = None;
    }

    /// Reverts the last step; false if there is none.
    pub fn undo(&mut self, doc: &mut Document) -> bool {
        self.open_gesture = None;
        let Some(step) = self.undo.pop() else {
            return false;
        };
        for c in step.commands.iter().rev() {
            // Commands were valid when applied and the stack is consistent with the document.
            let _ = c.revert(doc);
        }
        self.redo.push(step);
        self.bump();
        true
    }

    /// Re-applies the last undone step; false if there is none.
    pub fn redo(&mut self, doc: &mut Document) -> bool {
        self.open_gesture = None;
        let Some(step) = self.redo.pop() else {
            return false;
        };
        for c in &step.commands {
            let _ = c.apply(doc);
        }
        self.undo.push(step);
        self.bump();
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc() -> Document {
        let b = Bezier::new(vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(3.0, 0.0),
        ])
        .expect("bezier");
        Document {
            curves: vec![CurveItem {
                name: "a".into(),
                visible: true,
                nodes: Vec::new(),
                curve: b.into(),
            }],
            ..Document::default()
        }
    }

    #[test]
    fn gesture_is_one_step_and_undo_is_exact() {
        let mut d = doc();
        let orig = d.clone();
        let mut h = History::new();
        let mut p = DVec2::new(1.0, 2.0);
        for _ in 0..10 {
            let q = p + DVec2::new(0.1, 0.3);
            h.apply(
                &mut d,
                Command::MovePoints {
                    curve: 0,
                    moves: vec![(1, p, q)],
                },
                EditKind::Gesture(7),
                "Move",
            )
            .expect("apply");
            p = q;
        }
        h.end_gesture();
        assert_eq!(h.undo_len(), 1);
        let moved = d.clone();
        assert!(h.undo(&mut d));
        assert_eq!(d, orig);
        assert!(h.redo(&mut d));
        assert_eq!(d, moved);
    }

    #[test]
    fn apply_all_is_one_step_or_nothing() {
        let mut d = doc();
        let orig = d.clone();
        let mut h = History::new();
        let item = d.curves[0].clone();
        let add = Command::AddCurve { index: 1, item };
        let bad = Command::SetVisible {
            curve: 9,
            visible: false,
        };
        assert!(h.apply_all(&mut d, vec![add.clone(), bad], "Both").is_err());
        assert_eq!(d, orig, "the first command was reverted");
        assert_eq!(h.undo_len(), 0);
        let hide = Command::SetVisible {
            curve: 1,
            visible: false,
        };
        h.apply_all(&mut d, vec![add, hide], "Both").expect("valid");
        assert_eq!((d.curves.len(), d.curves[1].visible), (2, false));
        assert_eq!(h.undo_len(), 1);
        assert!(h.undo(&mut d));
        assert_eq!(d, orig);
    }

    #[test]
    fn add_remove_rename_round_trip() {
        let mut d = doc();
        let orig = d.clone();
        let mut h = History::new();
        let item = d.curves[0].clone();
        h.apply(
            &mut d,
            Command::AddCurve { index: 1, item },
            EditKind::Discrete,
            "Add",
        )
        .expect("add");
        h.apply(
            &mut d,
            Command::Rename {
                curve: 1,
                before: "a".into(),
                after: "b".into(),
            },
            EditKind::Discrete,
            "Rename",
        )
        .expect("rename");
        assert_eq!(d.curves.len(), 2);
        assert_eq!(d.curves[1].name, "b");
        assert!(h.is_dirty());
        assert!(h.undo(&mut d) && h.undo(&mut d));
        assert_eq!(d, orig);
        assert!(!h.undo(&mut d));
        // A stale command is refused, not a panic.
        assert!(
            Command::SetVisible {
                curve: 5,
                visible: false
            }
            .apply(&mut d)
            .is_err()
        );
    }
}

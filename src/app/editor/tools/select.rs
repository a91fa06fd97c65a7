//! The select tool: click / shift-click / box select control points of any visible curves, click a
//! curve to select it whole, drag what is selected (one undo step per drag, across curves), drag
//! the osculating-conic marker along its curve, nudge with the arrow keys. Deleting, selecting all
//! and the other commands on the selection are the app's (`EditorApp::delete_selection` …): the
//! menus, the keys and the context menu share them.

use glam::DVec2;

use super::{Edit, Tool, ToolCx, ToolKind, screen_dist_to_polyline};
use crate::app::editor::commands::{Command, EditKind};
use crate::geom::{Bezier, ParamCurve};

/// Hit radius for control points, in screen points.
pub const HIT_POINT: f32 = 8.0;
/// Hit distance for curves, in screen points.
pub const HIT_CURVE: f32 = 6.0;

#[derive(Debug, Clone, PartialEq)]
enum Drag {
    /// Moving points: their positions when the drag started, by curve.
    Points {
        start: DVec2,
        origin: Vec<(usize, Vec<(usize, DVec2)>)>,
        gesture: u64,
    },
    /// Moving the osculating marker.
    Marker { gesture: u64 },
    /// Rubber band from a document point.
    Box { start: DVec2 },
}

/// The select tool's state.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SelectTool {
    drag: Option<Drag>,
    /// The current rubber band (for the scene).
    pub band: Option<(DVec2, DVec2)>,
}

/// The control point of any visible curve under `pos`, the selected curve first.
pub fn hit_point(cx: &ToolCx<'_>, pos: egui::Pos2) -> Option<(usize, usize)> {
    let order: Vec<usize> = cx
        .selection
        .focus
        .into_iter()
        .chain(0..cx.doc.curves.len())
        .collect();
    for ci in order {
        let Some(it) = cx.doc.curves.get(ci) else {
            continue;
        };
        if !it.visible {
            continue;
        }
        let mut best: Option<(f32, usize)> = None;
        for (i, p) in it.curve.control_points().iter().enumerate() {
            let d = cx.xf.pos_on_screen(*p).distance(pos);
            if d <= HIT_POINT && best.is_none_or(|b| d < b.0) {
                best = Some((d, i));
            }
        }
        if let Some((_, i)) = best {
            return Some((ci, i));
        }
    }
    None
}

/// The visible curve whose drawing passes within [`HIT_CURVE`] of `pos`.
pub fn hit_curve(cx: &ToolCx<'_>, pos: egui::Pos2) -> Option<usize> {
    let mut best: Option<(f32, usize)> = None;
    for (ci, (it, e)) in cx.doc.curves.iter().zip(&cx.cache.entries).enumerate() {
        let Some(e) = e else { continue };
        if !it.visible {
            continue;
        }
        let d = screen_dist_to_polyline(&cx.xf, pos, e.drawn());
        if d <= HIT_CURVE && best.is_none_or(|b| d < b.0) {
            best = Some((d, ci));
        }
    }
    best.map(|b| b.1)
}

/// The fraction of the domain of the sample of curve `ci` nearest to `pos`.
fn nearest_fraction(cx: &ToolCx<'_>, ci: usize, pos: egui::Pos2) -> Option<f64> {
    let e = cx.cache.entries.get(ci)?.as_ref()?;
    let it = cx.doc.curves.get(ci)?;
    let (a, b) = it.curve.domain();
    let s = e.smooth.samples.iter().min_by(|p, q| {
        let dp = cx.xf.pos_on_screen(p.point).distance(pos);
        let dq = cx.xf.pos_on_screen(q.point).distance(pos);
        dp.total_cmp(&dq)
    })?;
    Some(((s.t - a) / (b - a)).clamp(0.0, 1.0))
}

/// The Bézier with the points at `remove` deleted (`None` if fewer than two would remain).
pub fn without_points(b: &Bezier, remove: &[usize]) -> Option<Bezier> {
    let pts: Vec<DVec2> = b
        .points()
        .iter()
        .enumerate()
        .filter(|(i, _)| !remove.contains(i))
        .map(|(_, p)| *p)
        .collect();
    if pts.len() < 2 {
        return None;
    }
    Bezier::new(pts).ok()
}

/// The Bézier with a point inserted after index `i`, at the midpoint of p_i and p_{i+1}
/// (`None` at the last point or past the maximum degree).
pub fn with_point_after(b: &Bezier, i: usize) -> Option<Bezier> {
    let pts = b.points();
    if i + 1 >= pts.len() {
        return None;
    }
    let mut v = pts.to_vec();
    v.insert(i + 1, 0.5 * (pts[i] + pts[i + 1]));
    Bezier::new(v).ok()
}

impl SelectTool {
    /// Whether a drag of points or of the marker is under way.
    pub fn dragging(&self) -> bool {
        matches!(self.drag, Some(Drag::Points { .. } | Drag::Marker { .. }))
    }

    /// Handles one frame of input.
    fn handle(&mut self, cx: &mut ToolCx<'_>, ui: &egui::Ui) {
        let r = cx.response;
        let (shift, press_origin, pointer) = ui.input(|i| {
            (
                i.modifiers.shift,
                i.pointer.press_origin(),
                i.pointer.interact_pos(),
            )
        });
        if r.drag_started_by(egui::PointerButton::Primary)
            && let Some(p0) = press_origin
        {
            self.start_drag(cx, p0, shift);
        }
        if let (Some(drag), Some(p)) = (&self.drag, pointer)
            && r.dragged_by(egui::PointerButton::Primary)
        {
            let here = cx.xf.pos_in_doc(p);
            match drag {
                Drag::Points {
                    start,
                    origin,
                    gesture,
                } => drag_points(cx, here - *start, origin, *gesture),
                Drag::Marker { gesture } => {
                    if let Some(ci) = cx.selection.focus
                        && let Some(f) = nearest_fraction(cx, ci, p)
                        && f != cx.doc.overlays.osculating_at
                    {
                        let before = Box::new(cx.doc.overlays.clone());
                        let mut after = before.clone();
                        after.osculating_at = f;
                        cx.edits.push(Edit {
                            command: Command::SetOverlays { before, after },
                            kind: EditKind::Gesture(*gesture),
                            label: "Move osculating marker",
                        });
                    }
                }
                Drag::Box { start } => self.band = Some((*start, here)),
            }
        }
        if r.drag_stopped_by(egui::PointerButton::Primary) {
            if let Some(Drag::Box { .. }) = self.drag
                && let Some((a, b)) = self.band.take()
            {
                cx.selection.select_box(cx.doc, a, b, shift);
            }
            self.drag = None;
            self.band = None;
            cx.gesture_ended = true;
        }
        if r.clicked()
            && let Some(p) = pointer
        {
            self.click(cx, p, shift);
        }
        self.nudge(cx, ui);
    }

    /// A press that became a drag: on the marker, on a point (selecting it unless it is
    /// selected), or a rubber band.
    fn start_drag(&mut self, cx: &mut ToolCx<'_>, p0: egui::Pos2, shift: bool) {
        let start = cx.xf.pos_in_doc(p0);
        let marker_hit = cx
            .osculating_marker
            .filter(|(_, m)| cx.xf.pos_on_screen(*m).distance(p0) <= 10.0);
        if let Some((ci, _)) = marker_hit {
            cx.selection.focus = Some(ci);
            let g = cx.new_gesture();
            self.drag = Some(Drag::Marker { gesture: g });
            return;
        }
        let hit = hit_point(cx, p0)
            .map(|(c, i)| (c, Some(i)))
            .or_else(|| hit_curve(cx, p0).map(|c| (c, None)));
        let Some((ci, pi)) = hit else {
            self.drag = Some(Drag::Box { start });
            return;
        };
        match pi {
            Some(pi) if !cx.selection.has_point(ci, pi) && !cx.selection.has_curve(ci) => {
                cx.selection.select_point(ci, pi, shift)
            }
            None if !cx.selection.has_curve(ci) => cx.selection.select_curve(ci, shift),
            _ => cx.selection.focus = Some(ci),
        }
        let origin = cx
            .selection
            .moved_points(cx.doc)
            .into_iter()
            .map(|(c, idx)| {
                let cps = cx.doc.curves[c].curve.control_points();
                let o = idx
                    .into_iter()
                    .filter_map(|i| cps.get(i).map(|p| (i, *p)))
                    .collect();
                (c, o)
            })
            .collect();
        let g = cx.new_gesture();
        self.drag = Some(Drag::Points {
            start,
            origin,
            gesture: g,
        });
    }

    /// A click: a point (shift toggles it), a curve (selected whole; shift toggles it), or the
    /// empty canvas (deselects, unless shift).
    fn click(&mut self, cx: &mut ToolCx<'_>, p: egui::Pos2, shift: bool) {
        if let Some((ci, pi)) = hit_point(cx, p) {
            if shift {
                cx.selection.toggle_point(ci, pi);
            } else {
                cx.selection.select_point(ci, pi, false);
            }
        } else if let Some(ci) = hit_curve(cx, p) {
            if shift {
                cx.selection.toggle_curve(ci);
            } else {
                cx.selection.select_curve(ci, false);
            }
        } else if !shift {
            cx.selection.clear();
        }
    }

    /// The arrow keys move the selection by one screen point (shift: ten).
    fn nudge(&self, cx: &mut ToolCx<'_>, ui: &egui::Ui) {
        if ui.ctx().egui_wants_keyboard_input() || cx.selection.is_empty() {
            return;
        }
        let nudge = ui.input(|i| {
            let step = if i.modifiers.shift { 10.0 } else { 1.0 };
            let mut d = DVec2::ZERO;
            if i.key_pressed(egui::Key::ArrowLeft) {
                d.x -= step;
            }
            if i.key_pressed(egui::Key::ArrowRight) {
                d.x += step;
            }
            if i.key_pressed(egui::Key::ArrowUp) {
                d.y += step;
            }
            if i.key_pressed(egui::Key::ArrowDown) {
                d.y -= step;
            }
            d
        });
        if nudge == DVec2::ZERO {
            return;
        }
        let d = nudge / cx.xf.zoom();
        for (ci, idx) in cx.selection.moved_points(cx.doc) {
            let cps = cx.doc.curves[ci].curve.control_points();
            let moves = idx
                .into_iter()
                .filter_map(|i| cps.get(i).map(|&p| (i, p, p + d)))
                .collect();
            cx.edits.push(Edit {
                command: Command::MovePoints { curve: ci, moves },
                kind: EditKind::Discrete,
                label: "Nudge",
            });
        }
    }
}

/// The edits of a drag by `d` (document units) from the positions in `origin`.
fn drag_points(
    cx: &mut ToolCx<'_>,
    d: DVec2,
    origin: &[(usize, Vec<(usize, DVec2)>)],
    gesture: u64,
) {
    for (curve, pts) in origin {
        let cps = cx
            .doc
            .curves
            .get(*curve)
            .map(|it| it.curve.control_points())
            .unwrap_or_default();
        let moves: Vec<(usize, DVec2, DVec2)> = pts
            .iter()
            .filter_map(|&(i, o)| cps.get(i).map(|&now| (i, now, o + d)))
            .filter(|(_, now, to)| now != to)
            .collect();
        if !moves.is_empty() {
            cx.edits.push(Edit {
                command: Command::MovePoints {
                    curve: *curve,
                    moves,
                },
                kind: EditKind::Gesture(gesture),
                label: "Move points",
            });
        }
    }
}

impl Tool for SelectTool {
    fn kind(&self) -> ToolKind {
        ToolKind::Select
    }

    fn input(&mut self, cx: &mut ToolCx<'_>, ui: &egui::Ui) {
        self.handle(cx, ui);
    }

    fn overlay(&self, ex: &mut crate::app::editor::scene::SceneExtras) {
        ex.selection_box = self.band;
    }

    fn cursor(&self, cx: &ToolCx<'_>, pointer: egui::Pos2) -> egui::CursorIcon {
        if self.dragging() {
            egui::CursorIcon::Grabbing
        } else if hit_point(cx, pointer).is_some() {
            egui::CursorIcon::Grab
        } else if hit_curve(cx, pointer).is_some() {
            egui::CursorIcon::PointingHand
        } else {
            egui::CursorIcon::Default
        }
    }

    fn reset(&mut self) {
        self.drag = None;
        self.band = None;
    }
}

//! The select tool: click / shift-click / box select control points, drag them (one undo step per
//! drag), drag the osculating-conic marker along its curve, nudge with the arrow keys, delete
//! points, insert a point, elevate the degree.

use glam::DVec2;

use super::{Edit, Selection, ToolCx, screen_dist_to_polyline};
use crate::app::editor::commands::{Command, EditKind};
use crate::geom::{AnyCurve, Bezier, ParamCurve};

/// Hit radius for control points, in screen points.
pub const HIT_POINT: f32 = 8.0;
/// Hit distance for curves, in screen points.
pub const HIT_CURVE: f32 = 6.0;

#[derive(Debug, Clone, PartialEq)]
enum Drag {
    /// Moving points of a curve: their positions when the drag started.
    Points {
        curve: usize,
        start: DVec2,
        origin: Vec<(usize, DVec2)>,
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
        .curve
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
    /// Handles one frame of input.
    pub fn canvas(
        &mut self,
        cx: &mut ToolCx<'_>,
        ui: &egui::Ui,
        osculating_marker: Option<(usize, DVec2)>,
    ) {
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
            let start = cx.xf.pos_in_doc(p0);
            let marker_hit =
                osculating_marker.filter(|(_, m)| cx.xf.pos_on_screen(*m).distance(p0) <= 10.0);
            if let Some((ci, _)) = marker_hit {
                cx.selection.curve = Some(ci);
                let g = cx.new_gesture();
                self.drag = Some(Drag::Marker { gesture: g });
            } else if let Some((ci, pi)) = hit_point(cx, p0) {
                if cx.selection.curve != Some(ci) {
                    cx.selection.curve = Some(ci);
                    cx.selection.points.clear();
                }
                if !cx.selection.points.contains(&pi) {
                    if !shift {
                        cx.selection.points.clear();
                    }
                    cx.selection.points.push(pi);
                }
                let cps = cx
                    .doc
                    .curves
                    .get(ci)
                    .map(|it| it.curve.control_points())
                    .unwrap_or_default();
                let origin = cx
                    .selection
                    .points
                    .iter()
                    .filter_map(|&i| cps.get(i).map(|p| (i, *p)))
                    .collect();
                let g = cx.new_gesture();
                self.drag = Some(Drag::Points {
                    curve: ci,
                    start,
                    origin,
                    gesture: g,
                });
            } else {
                self.drag = Some(Drag::Box { start });
            }
        }
        if let (Some(drag), Some(p)) = (&self.drag, pointer)
            && r.dragged_by(egui::PointerButton::Primary)
        {
            let here = cx.xf.pos_in_doc(p);
            match drag {
                Drag::Points {
                    curve,
                    start,
                    origin,
                    gesture,
                } => {
                    let cps = cx
                        .doc
                        .curves
                        .get(*curve)
                        .map(|it| it.curve.control_points())
                        .unwrap_or_default();
                    let d = here - *start;
                    let moves: Vec<(usize, DVec2, DVec2)> = origin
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
                            kind: EditKind::Gesture(*gesture),
                            label: "Move points",
                        });
                    }
                }
                Drag::Marker { gesture } => {
                    if let Some(ci) = cx.selection.curve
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
                self.box_select(cx, a, b, shift);
            }
            self.drag = None;
            self.band = None;
            cx.gesture_ended = true;
        }
        if r.clicked()
            && let Some(p) = pointer
        {
            if let Some((ci, pi)) = hit_point(cx, p) {
                if cx.selection.curve != Some(ci) {
                    *cx.selection = Selection {
                        curve: Some(ci),
                        points: Vec::new(),
                    };
                }
                if shift {
                    if let Some(k) = cx.selection.points.iter().position(|&q| q == pi) {
                        cx.selection.points.remove(k);
                    } else {
                        cx.selection.points.push(pi);
                    }
                } else {
                    cx.selection.points = vec![pi];
                }
            } else if let Some(ci) = hit_curve(cx, p) {
                *cx.selection = Selection {
                    curve: Some(ci),
                    points: Vec::new(),
                };
            } else if !shift {
                cx.selection.points.clear();
            }
        }
        self.keys(cx, ui);
    }

    fn box_select(&self, cx: &mut ToolCx<'_>, a: DVec2, b: DVec2, add: bool) {
        let (lo, hi) = (a.min(b), a.max(b));
        let inside = |p: &DVec2| p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y;
        // The curve with the most points inside (the selected one on ties).
        let mut best: Option<(usize, Vec<usize>)> = None;
        for (ci, it) in cx.doc.curves.iter().enumerate() {
            if !it.visible {
                continue;
            }
            let idx: Vec<usize> = it
                .curve
                .control_points()
                .iter()
                .enumerate()
                .filter(|(_, p)| inside(p))
                .map(|(i, _)| i)
                .collect();
            let better = match &best {
                None => !idx.is_empty(),
                Some((bc, bi)) => {
                    idx.len() > bi.len()
                        || (idx.len() == bi.len() && cx.selection.curve == Some(ci) && *bc != ci)
                }
            };
            if better {
                best = Some((ci, idx));
            }
        }
        match best {
            Some((ci, idx)) => {
                if add && cx.selection.curve == Some(ci) {
                    for i in idx {
                        if !cx.selection.points.contains(&i) {
                            cx.selection.points.push(i);
                        }
                    }
                } else {
                    *cx.selection = Selection {
                        curve: Some(ci),
                        points: idx,
                    };
                }
            }
            None if !add => cx.selection.points.clear(),
            None => {}
        }
    }

    fn keys(&self, cx: &mut ToolCx<'_>, ui: &egui::Ui) {
        if ui.ctx().egui_wants_keyboard_input() {
            return;
        }
        let Some(ci) = cx.selection.curve else { return };
        let Some(item) = cx.doc.curves.get(ci) else {
            return;
        };
        let (nudge, delete) = ui.input(|i| {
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
            (
                d,
                i.key_pressed(egui::Key::Delete) || i.key_pressed(egui::Key::Backspace),
            )
        });
        if nudge != DVec2::ZERO && !cx.selection.points.is_empty() {
            let cps = item.curve.control_points();
            let d = nudge / cx.xf.zoom;
            let moves = cx
                .selection
                .points
                .iter()
                .filter_map(|&i| cps.get(i).map(|&p| (i, p, p + d)))
                .collect();
            cx.edits.push(Edit {
                command: Command::MovePoints { curve: ci, moves },
                kind: EditKind::Discrete,
                label: "Nudge",
            });
        }
        if delete {
            if !cx.selection.points.is_empty() {
                if let AnyCurve::Bezier { bezier } = &item.curve
                    && let Some(nb) = without_points(bezier, &cx.selection.points)
                {
                    cx.edits.push(Edit {
                        command: Command::SetCurve {
                            curve: ci,
                            before: item.curve.clone(),
                            after: nb.into(),
                        },
                        kind: EditKind::Discrete,
                        label: "Delete points",
                    });
                    cx.selection.points.clear();
                }
            } else {
                cx.edits.push(Edit {
                    command: Command::RemoveCurve {
                        index: ci,
                        item: item.clone(),
                    },
                    kind: EditKind::Discrete,
                    label: "Delete curve",
                });
                *cx.selection = Selection::default();
            }
        }
    }
}

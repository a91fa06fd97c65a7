//! The select tool: click / shift-click / box select control points of any visible curves, click a
//! curve to select it whole, drag what is selected (one undo step per drag, across curves), drag
//! the osculating-conic marker along its curve, nudge with the arrow keys. Deleting, selecting all
//! and the other commands on the selection are the app's (`EditorApp::delete_selection` …): the
//! menus, the keys and the context menu share them.

use glam::DVec2;

use super::transform_box::{Grip, SelBox};
use super::{Edit, Tool, ToolCx, ToolKind, screen_dist_to_polyline};
use crate::app::document::Document;
use crate::app::editor::commands::{Command, EditKind};
use crate::app::editor::nodes::{NodeKind, Role, Topology, nodes_of};
use crate::app::editor::selection::Selection;
use crate::geom::AnyCurve;
use crate::geom::path::Path;
use crate::geom::path_edit::{HandleSide, move_handle};
use crate::geom::{Bezier, ParamCurve};

/// Hit radius for control points, in screen points.
pub const HIT_POINT: f32 = 8.0;
/// Hit distance for curves, in screen points.
pub const HIT_CURVE: f32 = 6.0;

#[derive(Debug, Clone, PartialEq)]
enum Drag {
    /// Moving points: their positions when the drag started, by curve, and a handle of a
    /// smooth or symmetric node whose opposite handle turns with it.
    Points {
        start: DVec2,
        origin: Vec<(usize, Vec<(usize, DVec2)>)>,
        pair: Option<Pair>,
        /// The point grabbed (curve, index, position at the start): it is the one that snaps.
        lead: Option<(usize, usize, DVec2)>,
        gesture: u64,
    },
    /// Moving the osculating marker.
    Marker { gesture: u64 },
    /// Rubber band from a document point.
    Box { start: DVec2 },
    /// Scaling, rotating or moving the curves selected whole by the selection box: the box and
    /// the curves when the drag started.
    Transform {
        grip: Grip,
        bx: SelBox,
        start: DVec2,
        originals: Vec<(usize, AnyCurve)>,
        gesture: u64,
    },
}

/// A dragged handle of a smooth or symmetric path node: `geom::path_edit::move_handle` moves
/// it on the path as it was when the drag started and keeps the node's constraint (the
/// opposite handle turns with it, or mirrors it; next to a line the handle stays on the line's
/// extension).
#[derive(Debug, Clone, PartialEq)]
struct Pair {
    curve: usize,
    handle: usize,
    node: usize,
    side: HandleSide,
    kind: NodeKind,
    /// The path when the drag started.
    path: Path,
}

/// The select tool's state.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SelectTool {
    drag: Option<Drag>,
    /// The current rubber band (for the scene).
    pub band: Option<(DVec2, DVec2)>,
    /// Where the dragged point snapped this frame (shown on the canvas).
    pub snapped: Option<DVec2>,
    /// A double click on a curve asks for a node there: (curve, document point). The app takes
    /// it ([`SelectTool::take_insert`]) and inserts the node.
    insert: Option<(usize, DVec2)>,
    /// The curve and the document point of the last right click on a curve (the context
    /// menu's "Insert node here" acts there).
    pub context_at: Option<(usize, DVec2)>,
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
    /// The node insertion a double click asked for this frame, if any.
    pub fn take_insert(&mut self) -> Option<(usize, DVec2)> {
        self.insert.take()
    }

    /// Whether a drag of points, of the marker or of the selection box is under way.
    pub fn dragging(&self) -> bool {
        matches!(
            self.drag,
            Some(Drag::Points { .. } | Drag::Marker { .. } | Drag::Transform { .. })
        )
    }

    /// Whether the selection box is being dragged.
    pub fn transforming(&self) -> bool {
        matches!(self.drag, Some(Drag::Transform { .. }))
    }

    /// Handles one frame of input.
    fn handle(&mut self, cx: &mut ToolCx<'_>, ui: &egui::Ui) {
        let r = cx.response;
        let (shift, alt, ctrl, press_origin, pointer) = ui.input(|i| {
            (
                i.modifiers.shift,
                i.modifiers.alt,
                i.modifiers.command,
                i.pointer.press_origin(),
                i.pointer.interact_pos(),
            )
        });
        if r.drag_started_by(egui::PointerButton::Primary)
            && let Some(p0) = press_origin
        {
            self.start_drag(cx, p0, shift, alt, ctrl);
        }
        if let (Some(drag), Some(p)) = (&self.drag, pointer)
            && r.dragged_by(egui::PointerButton::Primary)
        {
            let here = cx.xf.pos_in_doc(p);
            let mut snapped = None;
            match drag {
                Drag::Points {
                    start,
                    origin,
                    pair,
                    lead,
                    gesture,
                } => {
                    let mut d = here - *start;
                    let mut exact = None;
                    if cx.snap
                        && let Some((lc, li, lo)) = *lead
                        && let Some(s) = snap_target(cx, lo + d, origin)
                    {
                        d = s - lo;
                        exact = Some((lc, li, s));
                        snapped = Some(s);
                    }
                    drag_points(cx, d, origin, pair, exact, *gesture)
                }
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
                Drag::Transform {
                    grip,
                    bx,
                    start,
                    originals,
                    gesture,
                } => transform_curves(cx, bx, *grip, *start, here, shift, originals, *gesture),
            }
            self.snapped = snapped;
        }
        if r.drag_stopped_by(egui::PointerButton::Primary) {
            if let Some(Drag::Box { .. }) = self.drag
                && let Some((a, b)) = self.band.take()
            {
                cx.selection.select_box(cx.doc, a, b, shift);
            }
            self.drag = None;
            self.band = None;
            self.snapped = None;
            cx.gesture_ended = true;
        }
        if r.clicked()
            && let Some(p) = pointer
        {
            self.click(cx, p, shift);
        }
        if r.double_clicked()
            && let Some(p) = pointer
            && hit_point(cx, p).is_none()
            && let Some(ci) = hit_curve(cx, p)
        {
            self.insert = Some((ci, cx.xf.pos_in_doc(p)));
        }
        // A right click selects what is under the pointer unless it is selected (the context
        // menu then acts on it).
        if r.secondary_clicked()
            && let Some(p) = pointer
        {
            self.context_at = hit_curve(cx, p).map(|ci| (ci, cx.xf.pos_in_doc(p)));
            if let Some((ci, pi)) = hit_point(cx, p) {
                if !cx.selection.has_point(ci, pi) && !cx.selection.has_curve(ci) {
                    cx.selection.select_point(ci, pi, false);
                }
            } else if let Some(ci) = hit_curve(cx, p) {
                if !cx.selection.touched().contains(&ci) {
                    cx.selection.select_curve(ci, false);
                }
            } else {
                cx.selection.clear();
            }
        }
        self.nudge(cx, ui);
    }

    /// A press that became a drag: on the marker, on a point (selecting it unless it is
    /// selected), or a rubber band.
    fn start_drag(
        &mut self,
        cx: &mut ToolCx<'_>,
        p0: egui::Pos2,
        shift: bool,
        alt: bool,
        ctrl: bool,
    ) {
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
        // The selection box's handles come before the points under them.
        let bx = SelBox::of(cx.doc, cx.selection);
        let grip = bx.and_then(|b| b.grip_at(&cx.xf, p0, ctrl));
        if let (Some(b), Some(g @ (Grip::Scale { .. } | Grip::Rotate))) = (bx, grip) {
            self.start_transform(cx, g, b, start);
            return;
        }
        let hit = hit_point(cx, p0)
            .map(|(c, i)| (c, Some(i)))
            .or_else(|| hit_curve(cx, p0).map(|c| (c, None)));
        let Some((ci, pi)) = hit else {
            // Inside the box: move the selection; elsewhere a rubber band.
            if let (Some(b), Some(Grip::Move)) = (bx, grip) {
                self.start_transform(cx, Grip::Move, b, start);
            } else {
                self.drag = Some(Drag::Box { start });
            }
            return;
        };
        match pi {
            Some(pi) if !cx.selection.has_point(ci, pi) && !cx.selection.has_curve(ci) => {
                cx.selection.select_point(ci, pi, shift)
            }
            None if !cx.selection.has_curve(ci) => cx.selection.select_curve(ci, shift),
            _ => cx.selection.focus = Some(ci),
        }
        let origin = drag_origin(cx.doc, cx.selection);
        let lead = pi.and_then(|i| {
            let p = *cx.doc.curves.get(ci)?.curve.control_points().get(i)?;
            Some((ci, i, p))
        });
        let g = cx.new_gesture();
        let mut pair = paired_handle(cx.doc, &origin);
        // Alt breaks the pair: the node becomes a corner (in the drag's undo step).
        if alt && let Some(p) = pair.take() {
            let item = &cx.doc.curves[p.curve];
            if let AnyCurve::Path { path } = &item.curve {
                let topo = Topology::of(path);
                let before = item.nodes.clone();
                let mut after = nodes_of(&item.nodes, path, &topo);
                if let Role::Handle { anchor, .. } = topo.role(p.handle) {
                    after[anchor] = NodeKind::Corner;
                }
                cx.edits.push(Edit {
                    command: Command::SetNodes {
                        curve: p.curve,
                        before,
                        after,
                    },
                    kind: EditKind::Gesture(g),
                    label: "Move points",
                });
            }
        }
        self.drag = Some(Drag::Points {
            start,
            origin,
            pair,
            lead,
            gesture: g,
        });
    }

    /// Starts a drag of the selection box.
    fn start_transform(&mut self, cx: &mut ToolCx<'_>, grip: Grip, bx: SelBox, start: DVec2) {
        // The curves selected whole and those with selected points (each once).
        let mut ids: Vec<usize> = cx
            .selection
            .curves()
            .chain(cx.selection.points().map(|(c, _)| c))
            .collect();
        ids.sort_unstable();
        ids.dedup();
        let originals = ids
            .into_iter()
            .filter_map(|c| Some((c, cx.doc.curves.get(c)?.curve.clone())))
            .collect();
        let gesture = cx.new_gesture();
        self.drag = Some(Drag::Transform {
            grip,
            bx,
            start,
            originals,
            gesture,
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
            if let Some(command) = Command::moving(&cx.doc.curves[ci].curve, ci, moves) {
                cx.edits.push(Edit {
                    command,
                    kind: EditKind::Discrete,
                    label: "Nudge",
                });
            }
        }
    }
}

/// Distance in screen points within which a dragged point snaps to another curve's point.
pub const SNAP_POINT: f32 = 8.0;

/// Where a dragged point at `p` snaps: the nearest control point of a visible curve (not one
/// being moved) within [`SNAP_POINT`], else the nearest node of the canvas's grid (the minor
/// spacing `render::grid_spacing(zoom, 12)` the canvas draws).
pub fn snap_target(
    cx: &ToolCx<'_>,
    p: DVec2,
    moving: &[(usize, Vec<(usize, DVec2)>)],
) -> Option<DVec2> {
    if !p.is_finite() {
        return None;
    }
    let sp = cx.xf.pos_on_screen(p);
    let mut best: Option<(f32, DVec2)> = None;
    for (ci, it) in cx.doc.curves.iter().enumerate() {
        if !it.visible {
            continue;
        }
        let moved = moving.iter().find(|(c, _)| *c == ci);
        for (i, q) in it.curve.control_points().iter().enumerate() {
            if moved.is_some_and(|(_, m)| m.iter().any(|(j, _)| *j == i)) {
                continue;
            }
            let dist = cx.xf.pos_on_screen(*q).distance(sp);
            if dist <= SNAP_POINT && best.is_none_or(|b| dist < b.0) {
                best = Some((dist, *q));
            }
        }
    }
    if let Some((_, q)) = best {
        return Some(q);
    }
    let s = crate::render::grid_spacing(cx.xf.zoom(), GRID_MIN_PX);
    let g = DVec2::new((p.x / s).round() * s, (p.y / s).round() * s);
    g.is_finite().then_some(g)
}

/// The canvas grid's smallest minor spacing on screen (`render::Grid::default`), logical px.
pub const GRID_MIN_PX: f64 = 12.0;

/// The points a drag moves, with their positions now, by curve: the selection's, and on paths
/// the handles of every moved anchor (they travel with it) and a closed path's twin of its first
/// point.
fn drag_origin(doc: &Document, sel: &Selection) -> Vec<(usize, Vec<(usize, DVec2)>)> {
    sel.moved_points(doc)
        .into_iter()
        .map(|(c, mut idx)| {
            let item = &doc.curves[c];
            let cps = item.curve.control_points();
            if let AnyCurve::Path { path } = &item.curve {
                let topo = Topology::of(path);
                let mut extra = Vec::new();
                for &i in &idx {
                    if let Role::Anchor(k) = topo.role(i) {
                        let (hin, hout) = topo.handles[k];
                        extra.extend(hin);
                        extra.extend(hout);
                    }
                    extra.extend(topo.twin(i));
                }
                idx.extend(extra);
                idx.sort_unstable();
                idx.dedup();
            }
            let o = idx
                .into_iter()
                .filter_map(|i| cps.get(i).map(|p| (i, *p)))
                .collect();
            (c, o)
        })
        .collect()
}

/// When the drag moves exactly one point and it is a cubic handle of a smooth or symmetric path
/// node: the pair.
fn paired_handle(doc: &Document, origin: &[(usize, Vec<(usize, DVec2)>)]) -> Option<Pair> {
    let [(curve, pts)] = origin else { return None };
    let [(handle, _)] = pts.as_slice() else {
        return None;
    };
    let item = doc.curves.get(*curve)?;
    let AnyCurve::Path { path } = &item.curve else {
        return None;
    };
    let topo = Topology::of(path);
    let Role::Handle { anchor, .. } = topo.role(*handle) else {
        return None;
    };
    let kind = *nodes_of(&item.nodes, path, &topo).get(anchor)?;
    if kind == NodeKind::Corner {
        return None;
    }
    let side = if topo.handles.get(anchor)?.1 == Some(*handle) {
        HandleSide::Out
    } else {
        HandleSide::In
    };
    Some(Pair {
        curve: *curve,
        handle: *handle,
        node: anchor,
        side,
        kind,
        path: path.clone(),
    })
}

/// The edits of a drag by `d` (document units) from the positions in `origin`; a paired handle
/// moves by `geom::path_edit::move_handle` (its opposite handle turns with it or mirrors it).
fn drag_points(
    cx: &mut ToolCx<'_>,
    d: DVec2,
    origin: &[(usize, Vec<(usize, DVec2)>)],
    pair: &Option<Pair>,
    exact: Option<(usize, usize, DVec2)>,
    gesture: u64,
) {
    for (curve, pts) in origin {
        let cps = cx
            .doc
            .curves
            .get(*curve)
            .map(|it| it.curve.control_points())
            .unwrap_or_default();
        // The snapped point lands exactly on its target (o + (s − o) may miss it by a bit).
        let mut targets: Vec<(usize, DVec2)> = pts
            .iter()
            .map(|&(i, o)| match exact {
                Some((c, li, s)) if c == *curve && li == i => (i, s),
                _ => (i, o + d),
            })
            .collect();
        if let Some(p) = pair.as_ref().filter(|p| p.curve == *curve)
            && let Some(&(_, h)) = targets.iter().find(|t| t.0 == p.handle)
        {
            // The path as the constrained move leaves it (the handle, its opposite; the points
            // that differ from now become the moves).
            targets = match move_handle(&p.path, p.node, p.side, h, p.kind) {
                Ok(moved) => AnyCurve::Path { path: moved }
                    .control_points()
                    .into_iter()
                    .enumerate()
                    .collect(),
                Err(_) => Vec::new(),
            };
        }
        let moves: Vec<(usize, DVec2, DVec2)> = targets
            .into_iter()
            .filter_map(|(i, to)| cps.get(i).map(|&now| (i, now, to)))
            .filter(|(_, now, to)| now != to)
            .collect();
        if !moves.is_empty()
            && let Some(item) = cx.doc.curves.get(*curve)
            && let Some(command) = Command::moving(&item.curve, *curve, moves)
        {
            cx.edits.push(Edit {
                command,
                kind: EditKind::Gesture(gesture),
                label: "Move points",
            });
        }
    }
}

/// The edits of a drag of the selection box from `start` to `here`: every curve of
/// `originals` mapped from where it was when the drag started (one undo step: the gesture's
/// edits of a curve merge). A map that would be singular changes nothing this frame.
fn transform_curves(
    cx: &mut ToolCx<'_>,
    bx: &SelBox,
    grip: Grip,
    start: DVec2,
    here: DVec2,
    uniform: bool,
    originals: &[(usize, AnyCurve)],
    gesture: u64,
) {
    let Some(map) = bx.map(grip, start, here, uniform) else {
        return;
    };
    let label = match grip {
        Grip::Move => "Move",
        Grip::Scale { .. } => "Scale",
        Grip::Rotate => "Rotate",
    };
    for (ci, orig) in originals {
        let Some(item) = cx.doc.curves.get(*ci) else {
            continue;
        };
        let mapped = if cx.selection.has_curve(*ci) {
            crate::geom::affine_map::apply_map(orig, &map).ok()
        } else {
            // Only the selected points of this curve move with the box.
            let cps = orig.control_points();
            let to: Vec<(usize, DVec2)> = cx
                .selection
                .points_of(*ci)
                .into_iter()
                .filter_map(|i| Some((i, map.transform_point2(*cps.get(i)?))))
                .collect();
            super::super::commands::moved_curve(orig, &to).ok()
        };
        let Some(after) = mapped else {
            continue;
        };
        if after != item.curve {
            cx.edits.push(Edit {
                command: Command::SetCurve {
                    curve: *ci,
                    before: item.curve.clone(),
                    after,
                },
                kind: EditKind::Gesture(gesture),
                label,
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
        ex.snap_target = self.snapped;
    }

    fn cursor(&self, cx: &ToolCx<'_>, pointer: egui::Pos2) -> egui::CursorIcon {
        if let Some(Drag::Transform { grip, .. }) = &self.drag {
            super::transform_box::cursor(*grip)
        } else if self.dragging() {
            egui::CursorIcon::Grabbing
        } else if let Some(g @ (Grip::Scale { .. } | Grip::Rotate)) =
            SelBox::of(cx.doc, cx.selection).and_then(|b| b.grip_at(&cx.xf, pointer, false))
        {
            super::transform_box::cursor(g)
        } else if hit_point(cx, pointer).is_some() {
            egui::CursorIcon::Grab
        } else if hit_curve(cx, pointer).is_some() {
            egui::CursorIcon::PointingHand
        } else {
            egui::CursorIcon::Default
        }
    }

    fn reset(&mut self) {
        self.insert = None;
        self.context_at = None;
        self.drag = None;
        self.band = None;
        self.snapped = None;
    }
}

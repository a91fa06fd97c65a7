//! The canvas of one frame, in named steps: [`EditorApp::canvas`] lays it out, then
//! [`pan_and_zoom`](EditorApp::pan_and_zoom) → [`run_tool`](EditorApp::run_tool) →
//! [`update_hover`](EditorApp::update_hover) → [`rebuild_scene`](EditorApp::rebuild_scene) →
//! [`paint`](EditorApp::paint) (the GPU callback, the notes next to curves, the empty-document
//! hint).

use std::sync::Arc;

use super::plots::{HoverLink, PlotTab};
use super::scene::{self, SceneExtras};
use super::theme::{self, Palette, ThemeKind};
use super::tools::ToolCx;
use super::tools::transform_box::SelBox;
use super::{EditorApp, ViewXf, derived, messages, next_scene_revision};
use crate::app::canvas::CanvasCallback;
use crate::render::{Region, Scene};

/// The inputs of [`scene::build_scene`] besides the document's curves (which the cache's
/// generation follows).
#[derive(Debug, Clone, PartialEq)]
struct SceneKey {
    revision: u64,
    generation: u64,
    overlays: crate::app::document::Overlays,
    visible: Vec<bool>,
    extras: SceneExtras,
    theme: ThemeKind,
    region: Option<Region>,
}

/// The last scene, its revision (from [`next_scene_revision`]: never repeats, even across
/// documents, so the canvas always uploads a new scene) and what it was built from (it is
/// rebuilt only when that changes).
#[derive(Debug)]
pub struct SceneState {
    pub(super) scene: Arc<Scene>,
    pub(super) revision: u64,
    key: Option<SceneKey>,
}

impl Default for SceneState {
    fn default() -> Self {
        SceneState {
            scene: Arc::new(Scene::new()),
            revision: next_scene_revision(),
            key: None,
        }
    }
}

impl EditorApp {
    /// Brings the cache up to date (pixel ratio `ppp`).
    pub fn update_cache(&mut self, ppp: f32) -> bool {
        let focus = self.selection.focus;
        self.cache.hovered_vertex = self.hover.vertex;
        let plots = self.settings.show_plots;
        self.cache.want_psi =
            (plots && self.settings.plot_tab == PlotTab::Psi).then_some(focus.unwrap_or(0));
        self.cache.want_fit = plots && self.settings.plot_tab == PlotTab::Hausdorff;
        let scale = self.scale(ppp);
        self.cache.view_region = self.view.region.map(|r| r.0);
        self.cache.update(self.document.doc(), scale, focus)
    }

    /// The scene extras of the current state: the selection, the hover, the active tool's
    /// overlay.
    pub fn scene_extras(&self) -> SceneExtras {
        let mut ex = SceneExtras {
            focus: self.selection.focus,
            selected_curves: self.selection.touched(),
            whole_curves: self.selection.curves().collect(),
            selected_points: self.selection.points().collect(),
            hovered_vertex: self.hover.vertex,
            hovered_arc: self.hover.arc,
            ..SceneExtras::default()
        };
        if let Some(h) = self.hover.link
            && let Some(Some(e)) = self.cache.entries.get(h.curve)
            && let Some(s) = e
                .smooth
                .samples
                .iter()
                .min_by(|a, b| (a.t - h.t).abs().total_cmp(&(b.t - h.t).abs()))
        {
            ex.highlight = Some(s.point);
        }
        self.tools.current().overlay(&mut ex);
        ex
    }

    /// Rebuilds the scene when what it is made of changed (the document, the cache, the
    /// selection and hover, the theme, the view region), cut to the view region; bumps its
    /// revision only when it changed (so the GPU upload is skipped on frames where nothing
    /// moved).
    pub fn rebuild_scene(&mut self) {
        let extras = self.scene_extras();
        let region = self.view.region.map(|r| r.0);
        let doc = self.document.doc();
        let key = SceneKey {
            revision: self.document.revision(),
            generation: self.cache.generation,
            overlays: doc.overlays.clone(),
            visible: doc.curves.iter().map(|c| c.visible).collect(),
            extras,
            theme: self.settings.theme,
            region,
        };
        if self.drawn.key.as_ref() == Some(&key) {
            return;
        }
        let pal = Palette::of(self.settings.theme);
        let mut s = scene::build_scene(doc, &self.cache, &key.extras, &pal);
        if let Some(r) = region {
            s.clip_to(&r, self.view.zoom());
        }
        self.drawn.key = Some(key);
        if *self.drawn.scene != s {
            self.drawn.scene = Arc::new(s);
            self.drawn.revision = next_scene_revision();
        }
    }

    /// The region near the view that the curves are flattened finely in
    /// ([`super::View::update_region`] at this frame's flattening tolerance).
    pub fn update_view_region(&mut self, rect: egui::Rect, ppp: f32) -> Option<Region> {
        let tol = derived::flatten_tolerance(self.scale(ppp));
        self.view.update_region(rect, tol)
    }

    /// The canvas of one frame.
    pub(super) fn canvas(&mut self, ui: &mut egui::Ui) {
        let rect = ui.available_rect_before_wrap();
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let ppp = ui.ctx().pixels_per_point();
        if self.fit_pending && rect.width() > 50.0 {
            self.update_cache(ppp);
            self.fit_to_content(rect);
            self.fit_pending = false;
        }
        let panning = self.pan_and_zoom(ui, &response, rect);
        let xf = self.view.xf(rect);
        self.view.last = Some(xf);
        self.update_view_region(rect, ppp);
        if !panning {
            self.run_tool(ui, &response, xf);
        }
        response.context_menu(|ui| self.context_menu(ui));
        self.update_cache(ppp);
        self.update_hover(&response, &xf);
        self.rebuild_scene();
        self.paint(ui, &response, &xf);
        if self.cache.pending() {
            ui.ctx().request_repaint();
        }
    }

    /// Pan: middle drag, or space + primary drag; trackpad scroll pans; wheel and pinch zoom at
    /// the pointer. Returns whether a pan owns the pointer (no tool input then).
    fn pan_and_zoom(&mut self, ui: &egui::Ui, response: &egui::Response, rect: egui::Rect) -> bool {
        let space = ui.input(|i| i.key_down(egui::Key::Space));
        let pan_drag = response.dragged_by(egui::PointerButton::Middle)
            || (space && response.dragged_by(egui::PointerButton::Primary));
        if pan_drag {
            self.view.pan_screen(response.drag_delta());
        }
        if response.hovered() {
            let (events, zoom_delta, hover, command) = ui.input(|i| {
                (
                    i.events.clone(),
                    i.zoom_delta(),
                    i.pointer.hover_pos(),
                    i.modifiers.command,
                )
            });
            let anchor = hover.unwrap_or(rect.center());
            if command || (zoom_delta - 1.0).abs() > 1e-6 {
                if (zoom_delta - 1.0).abs() > 1e-6 {
                    self.view.zoom_at(rect, anchor, f64::from(zoom_delta));
                }
            } else {
                for ev in events {
                    if let egui::Event::MouseWheel { unit, delta, .. } = ev {
                        match unit {
                            egui::MouseWheelUnit::Point => {
                                self.view.pan_screen(delta);
                            }
                            _ => {
                                let f = 1.2f64.powf(f64::from(delta.y));
                                self.view.zoom_at(rect, anchor, f);
                            }
                        }
                    }
                }
            }
        }
        pan_drag || space
    }

    /// The active tool turns this frame's input into edits; they are applied (a drag's merge
    /// into one undo step), and the tool's cursor is set.
    fn run_tool(&mut self, ui: &egui::Ui, response: &egui::Response, xf: ViewXf) {
        let osculating_marker = self
            .cache
            .osculating
            .as_ref()
            .filter(|_| self.document.doc().overlays.osculating_conic)
            .map(|o| (o.curve, o.point));
        let (doc, next_gesture) = self.document.parts();
        let mut cx = ToolCx {
            doc,
            cache: &self.cache,
            xf,
            response,
            osculating_marker,
            snap: self.settings.snap,
            selection: &mut self.selection,
            edits: Vec::new(),
            next_gesture,
            gesture_ended: false,
        };
        // Finished pencil strokes land whatever tool is active by then.
        self.tools.pencil.poll_jobs(&mut cx, ui);
        self.tools.current_mut().input(&mut cx, ui);
        if let Some(p) = response.hover_pos() {
            let icon = self.tools.current().cursor(&cx, p);
            ui.ctx().set_cursor_icon(icon);
        }
        let (edits, ended) = (std::mem::take(&mut cx.edits), cx.gesture_ended);
        for e in edits {
            self.apply(e);
        }
        if ended {
            self.document.history_mut().end_gesture();
        }
        if let Some((ci, at)) = self.tools.select.take_insert() {
            self.insert_node_at(ci, at);
        }
    }

    /// Hover: cursor coordinates, the polyline vertex, the curve point and the fitted arc
    /// under the cursor.
    fn update_hover(&mut self, response: &egui::Response, xf: &ViewXf) {
        let doc = self.document.doc();
        self.hover.cursor_doc = response.hover_pos().map(|p| xf.pos_in_doc(p));
        self.hover.vertex = None;
        if let Some(p) = response.hover_pos() {
            let mut best: Option<(f32, HoverLink)> = None;
            for (ci, (e, it)) in self.cache.entries.iter().zip(&doc.curves).enumerate() {
                let Some(e) = e else { continue };
                if !it.visible {
                    continue;
                }
                if (doc.overlays.aal_polyline || doc.overlays.discrete_conics)
                    && let Some(pl) = &e.polyline
                {
                    for (i, v) in pl.vertices.iter().enumerate() {
                        if xf.pos_on_screen(*v).distance(p) < 6.0 {
                            self.hover.vertex = Some((ci, i));
                        }
                    }
                }
                for s in &e.smooth.samples {
                    let d = xf.pos_on_screen(s.point).distance(p);
                    if d < 12.0 && best.is_none_or(|b| d < b.0) {
                        best = Some((d, HoverLink { curve: ci, t: s.t }));
                    }
                }
            }
            self.hover.link = best.map(|b| b.1);
        }
        self.hover.arc = self.hover.link.and_then(|h| {
            if !doc.overlays.fit {
                return None;
            }
            let f = self.cache.entries.get(h.curve)?.as_ref()?.fit()?;
            f.spline
                .arcs
                .iter()
                .position(|a| h.t >= a.t0.min(a.t1) && h.t <= a.t0.max(a.t1))
                .map(|i| (h.curve, i))
        });
    }

    /// Paints the background, the GPU scene, the notes next to curves and, on an empty
    /// document, the first-run hint.
    fn paint(&mut self, ui: &mut egui::Ui, response: &egui::Response, xf: &ViewXf) {
        let rect = xf.rect;
        let bg = Palette::of(self.settings.theme).background;
        ui.painter().rect_filled(rect, 0.0, theme::to_color32(bg));
        if self.has_renderer {
            let cb = CanvasCallback {
                scene: self.drawn.scene.clone(),
                revision: self.drawn.revision,
                camera: self.view.camera,
                rect,
            };
            ui.painter().add(cb.into_shape());
        }
        self.paint_selection_box(ui, xf);
        self.canvas_notes = self.collect_notes();
        // "Split at corners" on a note: one undo step, the pieces selected.
        if let Some(ci) = self.paint_notes(ui, xf, response.hover_pos()) {
            self.split_at_corners_of(vec![ci]);
        }
        if self.document.doc().curves.is_empty() {
            paint_empty_hint(ui, rect);
        }
    }

    /// The select tool's selection box with its handles, around the curves selected whole
    /// (hidden while points are dragged).
    fn paint_selection_box(&self, ui: &egui::Ui, xf: &ViewXf) {
        let sel = &self.tools.select;
        if self.tools.active != super::tools::ToolKind::Select
            || (sel.dragging() && !sel.transforming())
        {
            return;
        }
        if let Some(b) = SelBox::of(self.document.doc(), &self.selection) {
            let col = theme::to_color32(Palette::of(self.settings.theme).curve_selected);
            b.paint(&ui.painter().with_clip_rect(xf.rect), xf, col);
        }
    }

    /// The canvas's context menu: the commands that apply to what is selected (a right click
    /// selects what is under the pointer first), each with its shortcut.
    fn context_menu(&mut self, ui: &mut egui::Ui) {
        use super::actions::Action;
        let mut items: Vec<Action> = Vec::new();
        if !self.selection.is_empty() {
            items.extend([Action::Copy, Action::Cut, Action::Duplicate]);
            items.push(Action::Delete);
            if !self.selected_anchors().is_empty() {
                items.extend(Action::NODES);
            }
            items.push(Action::Deselect);
        }
        items.push(Action::Paste);
        items.push(Action::SelectAll);
        items.push(Action::ToggleSnap);
        // On a segment of a path (or of a curve that is one exactly): a node where the right
        // click was.
        let on_path = self.tools.select.context_at.filter(|(ci, _)| {
            self.document
                .doc()
                .curves
                .get(*ci)
                .is_some_and(|it| crate::geom::path_edit::as_path(&it.curve).is_some())
        });
        if self.tools.active == super::tools::ToolKind::Select
            && let Some((ci, at)) = on_path
            && ui
                .add(egui::Button::new("Insert node here").shortcut_text("Double-click"))
                .clicked()
        {
            self.insert_node_at(ci, at);
            ui.close();
        }
        for a in items {
            if let Some(a) = super::panels::action_button(&self.document, &self.selection, ui, a) {
                self.run(a);
                ui.close();
            }
        }
    }

    /// The notes for curves that cannot show an overlay that is on (their polyline or fit
    /// failed), whose drawing the vertex budget simplified, and for a scene the GPU cut.
    pub fn collect_notes(&self) -> Vec<messages::CanvasNote> {
        use messages::{CanvasNote, NoteTopic, short_reason};
        let ov = &self.doc().overlays;
        let wants_polyline = ov.aal_polyline
            || ov.discrete_normals
            || ov.discrete_evolute
            || ov.discrete_conics
            || ov.bspline
            || ov.chaikin_levels > 0;
        let mut notes = Vec::new();
        for (ci, (it, e)) in self
            .doc()
            .curves
            .iter()
            .zip(&self.cache.entries)
            .enumerate()
        {
            let Some(e) = e.as_ref().filter(|_| it.visible) else {
                continue;
            };
            let mut note = |topic, err: Option<&derived::DerivedError>, full: String| {
                // The polyline needs a curve without corners: the note offers the split.
                let split_at_corners = topic == NoteTopic::Polyline
                    && matches!(
                        err,
                        Some(derived::DerivedError::Geom(
                            crate::geom::GeomError::Degenerate(
                                crate::geom::Degenerate::AtCorners { .. }
                            )
                        ))
                    );
                notes.push(CanvasNote {
                    curve: ci,
                    topic,
                    short: short_reason(topic, err),
                    full,
                    split_at_corners,
                });
            };
            if wants_polyline && let Some(err) = &e.poly.error {
                note(NoteTopic::Polyline, Some(err), err.to_string());
            }
            if ov.fit
                && let Some(err) = &e.fit.error
            {
                note(NoteTopic::Fit, Some(err), err.to_string());
            }
            if e.simplified() {
                note(
                    NoteTopic::Drawing,
                    None,
                    "this curve needs more vertices at this zoom than the canvas draws per \
                     frame: it is drawn with a coarser tolerance (zoom in or out to refine)"
                        .into(),
                );
            }
        }
        if let Some(g) = &self.gpu_status {
            let st = g.get();
            if st.upload.truncated {
                notes.push(CanvasNote {
                    curve: usize::MAX,
                    topic: NoteTopic::Drawing,
                    short: "drawing cut to the GPU's buffer limit".into(),
                    full: "the scene is larger than the GPU's largest buffer: what is past the \
                           limit is not drawn (hide overlays or curves to see it all)"
                        .into(),
                    split_at_corners: false,
                });
            }
            if let Some(e) = st.upload.error {
                notes.push(CanvasNote {
                    curve: usize::MAX,
                    topic: NoteTopic::Drawing,
                    short: "the GPU refused the scene: nothing drawn".into(),
                    full: e,
                    split_at_corners: false,
                });
            }
        }
        notes
    }

    /// Paints the canvas notes next to their curves (at the curve's visible sample nearest the
    /// canvas centre; a curve out of view gets its note at the canvas's edge towards it, with an
    /// arrow; notes of the whole canvas at its top left); the full message replaces the short one
    /// under the pointer. A note on a polyline that needs a curve without corners has a "Split at
    /// corners" button after it; returns the curve whose button was clicked.
    fn paint_notes(
        &self,
        ui: &mut egui::Ui,
        xf: &ViewXf,
        pointer: Option<egui::Pos2>,
    ) -> Option<usize> {
        if self.canvas_notes.is_empty() {
            return None;
        }
        let mut clicked = None;
        let rect = xf.rect;
        let inner = rect.shrink(24.0);
        let painter = ui.painter().with_clip_rect(rect);
        let ctx = &ui.ctx().clone();
        let warn = ui.visuals().warn_fg_color;
        let bg = ui.visuals().extreme_bg_color.gamma_multiply(0.9);
        let font = egui::FontId::proportional(12.5);
        let mut corner = rect.left_top() + egui::vec2(8.0, 8.0);
        let mut placed: Vec<egui::Rect> = Vec::new();
        for n in &messages::notes_to_show(&self.canvas_notes) {
            let samples = self
                .cache
                .entries
                .get(n.curve)
                .and_then(|e| e.as_ref())
                .map_or(&[][..], |e| e.smooth.samples.as_slice());
            let place = note_anchor(samples.iter().map(|s| xf.pos_on_screen(s.point)), inner);
            let mut label = messages::note_label(n);
            if let Some(NoteAnchor::Off(arrow, _)) = place {
                label = format!("{arrow} {label}");
            }
            let short = messages::displayable(ctx, &label).into_owned();
            let galley = painter.layout_no_wrap(short, font.clone(), warn);
            let mut pos = match place {
                Some(NoteAnchor::On(p)) => p + egui::vec2(10.0, 10.0),
                // Towards the curve, at the canvas's edge (its label inside).
                Some(NoteAnchor::Off(_, p)) => {
                    p - egui::vec2(
                        if p.x >= inner.max.x {
                            galley.size().x
                        } else {
                            0.0
                        },
                        if p.y >= inner.max.y {
                            galley.size().y
                        } else {
                            0.0
                        },
                    )
                }
                None => {
                    let p = corner;
                    corner.y += galley.size().y + 10.0;
                    p
                }
            };
            // Inside the canvas: a label that would run past its right edge moves left.
            pos.x = pos
                .x
                .min(rect.max.x - 8.0 - galley.size().x)
                .max(rect.min.x + 8.0);
            let mut frame = egui::Rect::from_min_size(pos, galley.size()).expand(4.0);
            while placed.iter().any(|r| r.intersects(frame)) {
                pos.y += galley.size().y + 10.0;
                frame = egui::Rect::from_min_size(pos, galley.size()).expand(4.0);
            }
            placed.push(frame);
            if n.split_at_corners {
                let size = egui::vec2(120.0, frame.height());
                let mut at = egui::pos2(frame.max.x + 6.0, frame.min.y);
                if at.x + size.x > rect.max.x - 8.0 {
                    at = egui::pos2(frame.min.x, frame.max.y + 4.0);
                }
                let r = egui::Rect::from_min_size(at, size);
                placed.push(r);
                if ui
                    .put(r, egui::Button::new("Split at corners").small())
                    .on_hover_text(
                        "Each piece between corners becomes a curve with its own polyline",
                    )
                    .clicked()
                {
                    clicked = Some(n.curve);
                }
            }
            let hovered = pointer.is_some_and(|p| frame.contains(p));
            if hovered {
                let full = messages::displayable(ctx, &n.full).into_owned();
                let g = painter.layout(full, font.clone(), warn, 420.0);
                let mut at = pos;
                at.x =
                    at.x.min(rect.max.x - 8.0 - g.size().x)
                        .max(rect.min.x + 8.0);
                at.y =
                    at.y.min(rect.max.y - 8.0 - g.size().y)
                        .max(rect.min.y + 8.0);
                let pos = at;
                let r = egui::Rect::from_min_size(pos, g.size()).expand(4.0);
                painter.rect_filled(r, 4.0, bg);
                painter.galley(pos, g, warn);
            } else {
                painter.rect_filled(frame, 4.0, bg);
                painter.galley(pos, galley, warn);
            }
        }
        clicked
    }
}

/// The text the canvas shows on an empty document.
pub const EMPTY_HINT: &str = "This document is empty.\n\n\
    Draw: Bézier (B): click control points, Enter to finish · Pen (P): click corners, drag \
    smooth points · Pencil (D): draw freehand · Formula… in the side panel\n\
    Open a project, an SVG or a font: File > Open (Ctrl+O), or drop a file on the window\n\
    File > Default document shows an example · F1: every shortcut";

/// Paints [`EMPTY_HINT`] in the middle of the canvas.
fn paint_empty_hint(ui: &egui::Ui, rect: egui::Rect) {
    let painter = ui.painter().with_clip_rect(rect);
    let col = ui.visuals().weak_text_color();
    let width = (rect.width() - 80.0).clamp(120.0, 560.0);
    let text = messages::displayable(ui.ctx(), EMPTY_HINT).into_owned();
    let g = painter.layout(text, egui::FontId::proportional(15.0), col, width);
    let pos = rect.center() - 0.5 * g.size();
    painter.galley(pos, g, col);
}

/// Where a curve's canvas note goes: next to a visible point of the curve, or (the curve out of
/// view) at the edge of the canvas towards the curve's point nearest the canvas centre, with
/// the arrow that points there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NoteAnchor {
    /// The curve's visible point nearest the canvas centre.
    On(egui::Pos2),
    /// An arrow towards the curve and the point on the edge of `inner` where the note goes.
    Off(char, egui::Pos2),
}

/// The anchor of a note for a curve with these screen points (`None`: no finite point) within
/// the canvas's inner rectangle `inner`.
pub fn note_anchor(
    points: impl Iterator<Item = egui::Pos2>,
    inner: egui::Rect,
) -> Option<NoteAnchor> {
    let c = inner.center();
    let mut visible: Option<egui::Pos2> = None;
    let mut nearest: Option<egui::Pos2> = None;
    let closer = |best: Option<egui::Pos2>, p: egui::Pos2| {
        best.is_none_or(|b| p.distance_sq(c) < b.distance_sq(c))
    };
    for p in points.filter(|p| p.x.is_finite() && p.y.is_finite()) {
        if inner.contains(p) {
            if closer(visible, p) {
                visible = Some(p);
            }
        } else if closer(nearest, p) {
            nearest = Some(p);
        }
    }
    if let Some(p) = visible {
        return Some(NoteAnchor::On(p));
    }
    let p = nearest?;
    // A canvas too small for the margin (`inner` empty or inverted): no edge to put it on.
    if !(inner.width() > 0.0 && inner.height() > 0.0) {
        return None;
    }
    // The edge point on the ray from the centre to p.
    let d = p - c;
    let sx = if d.x != 0.0 {
        inner.width() * 0.5 / d.x.abs()
    } else {
        f32::INFINITY
    };
    let sy = if d.y != 0.0 {
        inner.height() * 0.5 / d.y.abs()
    } else {
        f32::INFINITY
    };
    let s = sx.min(sy).min(1.0);
    let e = c + d * s;
    let arrow = if sx <= sy {
        if d.x > 0.0 { '\u{2192}' } else { '\u{2190}' }
    } else if d.y > 0.0 {
        '\u{2193}'
    } else {
        '\u{2191}'
    };
    Some(NoteAnchor::Off(arrow, inner.clamp(e)))
}

#[cfg(test)]
mod tests {
    use super::{NoteAnchor, note_anchor};
    use egui::{Rect, pos2};

    #[test]
    fn notes_of_curves_out_of_view_point_towards_them_from_the_edge() {
        let inner = Rect::from_min_max(pos2(0.0, 0.0), pos2(200.0, 100.0));
        // A visible point: the note goes there (the visible point nearest the centre wins).
        let a = note_anchor(
            [pos2(10.0, 10.0), pos2(90.0, 40.0), pos2(500.0, 50.0)].into_iter(),
            inner,
        );
        assert_eq!(a, Some(NoteAnchor::On(pos2(90.0, 40.0))));
        // Far to the right on the centre's height: the right edge's midpoint, arrow right.
        let a = note_anchor([pos2(1e9, 50.0), pos2(2e9, 50.0)].into_iter(), inner);
        assert_eq!(a, Some(NoteAnchor::Off('\u{2192}', pos2(200.0, 50.0))));
        // Up and a little left: the ray from the centre (100, 50) to (60, -150) leaves through
        // the top edge at y = 0, where x = 100 − 40 · 50/200 = 90.
        let a = note_anchor([pos2(60.0, -150.0)].into_iter(), inner);
        let Some(NoteAnchor::Off(arrow, p)) = a else {
            panic!("{a:?}");
        };
        assert_eq!(arrow, '\u{2191}');
        assert!((p.x - 90.0).abs() < 1e-4 && p.y.abs() < 1e-4, "{p:?}");
        // Left and below: (−300, 70) leaves through the left edge at y = 50 + 20 · 100/400 = 55.
        let Some(NoteAnchor::Off(arrow, p)) = note_anchor([pos2(-300.0, 70.0)].into_iter(), inner)
        else {
            panic!("no anchor");
        };
        assert_eq!(arrow, '\u{2190}');
        assert!(p.x.abs() < 1e-4 && (p.y - 55.0).abs() < 1e-4, "{p:?}");
        // No finite point: no anchor (the note goes to the top left with the canvas's notes).
        assert_eq!(note_anchor([pos2(f32::NAN, 0.0)].into_iter(), inner), None);
        // A canvas narrower than its two margins (the fuzzer dragged a panel over it): the
        // shrunk rect is inverted (min.x 1016 > max.x 968), Rect::clamp panicked; now the note
        // goes to the corner list (None), visible points still anchor it.
        let squeezed = Rect::from_min_max(pos2(992.0, 24.0), pos2(992.0, 600.0)).shrink(24.0);
        assert!(squeezed.min.x > squeezed.max.x);
        assert_eq!(
            note_anchor([pos2(-300.0, 70.0)].into_iter(), squeezed),
            None
        );
        let flat = Rect::from_min_max(pos2(0.0, 0.0), pos2(200.0, 0.0));
        assert_eq!(note_anchor([pos2(50.0, 900.0)].into_iter(), flat), None);
        assert_eq!(note_anchor(std::iter::empty(), inner), None);
    }
}

//! The editor window: an eframe app with a GPU canvas (`crate::app::canvas`), tools, undo
//! history, live analysis overlays and linked plots.
//!
//! One direction of flow per frame (see `ARCHITECTURE.md`): input goes to the active tool, the
//! tool returns [`tools::Edit`]s, [`commands::History`] applies them to the [`Document`], the
//! [`derived::DerivedCache`] recomputes what changed, and [`scene::build_scene`] turns the
//! results into a `render::Scene`; panels only read (their changes are commands too).

pub mod commands;
pub mod derived;
pub mod files;
pub mod glyph_picker;
pub mod messages;
pub mod panels;
pub mod plots;
pub mod scene;
pub mod theme;
pub mod tools;
pub mod worker;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::app::canvas::{CanvasCallback, GpuStatus, install};
use crate::app::document::Document;
use crate::render::{Camera, Region, Scene};
use commands::{Command, EditKind, History};
use derived::DerivedCache;
use plots::{HoverLink, PlotTab};
use scene::SceneExtras;
use theme::{Palette, ThemeKind};
use tools::bezier::BezierTool;
use tools::formula::FormulaDialog;
use tools::pen::PenTool;
use tools::pencil::PencilTool;
use tools::select::SelectTool;
use tools::{Edit, Selection, ToolCx, ToolKind, ViewXf};

/// The embedded default document (`assets/default.conica.json`).
pub const DEFAULT_DOCUMENT: &str = include_str!("../../../assets/default.conica.json");

/// The default document; an empty one if the embedded file does not parse (a test checks it
/// does).
pub fn default_document() -> Document {
    serde_json::from_str(DEFAULT_DOCUMENT).unwrap_or_default()
}

/// Settings remembered between runs (eframe storage; the window size eframe keeps itself).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// Light or dark.
    pub theme: ThemeKind,
    /// The open plot tab.
    pub plot_tab: PlotTab,
    /// Whether the plot panel is shown.
    pub show_plots: bool,
    /// Whether the side panel is shown.
    pub show_side_panel: bool,
    /// Whether the status bar shows the CPU time per frame.
    pub show_frame_time: bool,
    /// Recently opened or saved files, most recent first.
    pub recent: Vec<PathBuf>,
    /// SVG import keeps elliptical arcs exact (formula curves) instead of cubics.
    #[serde(default)]
    pub exact_arcs: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            theme: ThemeKind::Dark,
            plot_tab: PlotTab::AffineCurvature,
            show_plots: true,
            show_side_panel: true,
            show_frame_time: false,
            recent: Vec::new(),
            exact_arcs: false,
        }
    }
}

/// The smallest zoom (logical px per document unit).
pub const MIN_ZOOM: f64 = 1e-6;
/// The largest zoom (logical px per document unit), where f64 coordinates allow it
/// ([`EditorApp::max_zoom_at`]).
pub const MAX_ZOOM: f64 = 1e12;

/// A scene revision never handed out before (process-wide, so that a new document's scenes
/// never reuse the revision of the scene the canvas holds).
pub fn next_scene_revision() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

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

/// The key under which [`Settings`] are stored.
pub const SETTINGS_KEY: &str = "conica-settings";

/// Frame timing (CPU time spent in [`EditorApp::show`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrameStats {
    /// Last frame's CPU time in ms.
    pub last_ms: f64,
    /// Exponential mean in ms.
    pub mean_ms: f64,
    /// Frames seen.
    pub frames: u64,
}

/// The editor's state.
#[derive(Debug)]
pub struct EditorApp {
    /// The document.
    pub doc: Document,
    /// Use the desktop's native file dialogs (rfd, through the XDG desktop portal) rather than
    /// the in-app dialog: set for the real window when a session bus is there; tests keep the
    /// in-app dialog.
    pub native_dialogs: bool,
    /// The last SVG import's report (what was skipped), shown until dismissed.
    pub import_report: Option<String>,
    /// File → Open on a font: the glyph picker, while it is open.
    pub glyph_picker: Option<glyph_picker::GlyphPicker>,
    /// Undo history and revision.
    pub history: History,
    /// Derived geometry.
    pub cache: DerivedCache,
    /// Selection.
    pub selection: Selection,
    /// Active tool.
    pub tool: ToolKind,
    /// Select tool state.
    pub select: SelectTool,
    /// Bézier tool state.
    pub bezier: BezierTool,
    /// Pen tool state.
    pub pen: PenTool,
    /// Pencil tool state.
    pub pencil: PencilTool,
    /// Formula dialog.
    pub formula: FormulaDialog,
    /// Camera centre (document units).
    pub centre: DVec2,
    /// Points per document unit.
    pub zoom: f64,
    /// Settings.
    pub settings: Settings,
    /// The file the document came from.
    pub path: Option<PathBuf>,
    /// Shortcut help window.
    pub show_help: bool,
    /// Hover link shared by canvas and plots (this frame's: `None` when the pointer is over
    /// neither).
    pub hover: Option<HoverLink>,
    /// Last frame's hover link (the plot, drawn before the canvas, shows it).
    pub plot_link: Option<HoverLink>,
    /// Polyline vertex under the cursor.
    pub hovered_vertex: Option<(usize, usize)>,
    /// Fitted arc under the cursor (curve, arc).
    pub hovered_arc: Option<(usize, usize)>,
    /// Cursor position in the document.
    pub cursor_doc: Option<DVec2>,
    /// The canvas transform of the last frame.
    pub last_xf: Option<ViewXf>,
    /// The last scene and its revision (from [`next_scene_revision`]: never repeats, even
    /// across documents, so the canvas always uploads a new scene).
    scene: Arc<Scene>,
    scene_revision: u64,
    /// What the last scene was built from (it is rebuilt only when this changes).
    scene_key: Option<SceneKey>,
    /// The region near the view that is flattened finely and drawn, with the flattening
    /// tolerance it was made for (kept while the viewport stays inside it at that tolerance).
    view_region: Option<(Region, f64)>,
    /// What the GPU canvas reports (device errors, scenes cut to the device's limits).
    pub gpu_status: Option<GpuStatus>,
    next_gesture: u64,
    title: String,
    fit_pending: bool,
    quit_now: bool,
    applied_theme: Option<ThemeKind>,
    /// Frame timing.
    pub frame_stats: FrameStats,
    /// The status bar's message (it expires: [`messages::StatusMessage`]).
    pub status: Option<String>,
    /// When the status message appeared.
    status_msg: Option<messages::StatusMessage>,
    /// The notes the canvas shows next to curves that cannot show an overlay.
    pub canvas_notes: Vec<messages::CanvasNote>,
    /// Whether a GPU canvas renderer is installed (no renderer: the canvas area stays empty).
    pub has_renderer: bool,
    /// Dialogs, prompts and recovery.
    pub files: files::FileState,
}

impl EditorApp {
    /// A new editor on `doc` (no renderer installed yet: see [`EditorApp::install_renderer`]).
    pub fn new(doc: Document, path: Option<PathBuf>) -> Self {
        let centre = DVec2::new(doc.view.center[0], doc.view.center[1]);
        let zoom = if doc.view.zoom.is_finite() && doc.view.zoom > 0.0 {
            doc.view.zoom
        } else {
            50.0
        };
        EditorApp {
            doc,
            history: History::new(),
            cache: DerivedCache::new(),
            selection: Selection {
                curve: Some(0),
                points: Vec::new(),
            },
            tool: ToolKind::Select,
            select: SelectTool::default(),
            bezier: BezierTool::default(),
            pen: PenTool::default(),
            pencil: PencilTool::default(),
            formula: FormulaDialog::default(),
            centre,
            zoom,
            settings: Settings::default(),
            path,
            show_help: false,
            hover: None,
            plot_link: None,
            hovered_vertex: None,
            hovered_arc: None,
            cursor_doc: None,
            last_xf: None,
            scene: Arc::new(Scene::new()),
            scene_revision: next_scene_revision(),
            scene_key: None,
            view_region: None,
            gpu_status: None,
            next_gesture: 0,
            title: String::new(),
            fit_pending: true,
            quit_now: false,
            applied_theme: None,
            frame_stats: FrameStats::default(),
            status: None,
            status_msg: None,
            canvas_notes: Vec::new(),
            native_dialogs: false,
            import_report: None,
            glyph_picker: None,
            has_renderer: false,
            files: files::FileState::default(),
        }
    }

    /// Puts the canvas renderer into egui-wgpu's callback resources.
    pub fn install_renderer(&mut self, rs: &egui_wgpu::RenderState) {
        self.gpu_status = Some(install(rs));
        self.has_renderer = true;
    }

    /// From eframe's creation context: settings from storage, renderer installed.
    pub fn from_creation(
        cc: &eframe::CreationContext<'_>,
        doc: Document,
        path: Option<PathBuf>,
    ) -> Self {
        let mut app = EditorApp::new(doc, path);
        if let Some(st) = cc.storage
            && let Some(s) = eframe::get_value::<Settings>(st, SETTINGS_KEY)
        {
            app.settings = s;
        }
        if let Some(rs) = &cc.wgpu_render_state {
            app.install_renderer(rs);
        }
        app.files = files::FileState::with_recovery();
        app.native_dialogs = std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_some()
            && std::env::var_os("CONICA_INAPP_DIALOGS").is_none();
        if let Some(p) = &app.path {
            files::push_recent(&mut app.settings.recent, p);
        }
        app
    }

    /// The scene of the last frame.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The revision of [`Self::scene`] (the canvas uploads a scene whose revision it has not
    /// seen).
    pub fn scene_revision(&self) -> u64 {
        self.scene_revision
    }

    /// The window title: "Conica — name" with " •" when there are unsaved changes.
    pub fn title(&self) -> String {
        let name = self
            .path
            .as_ref()
            .and_then(|p| p.file_name())
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "Untitled".into());
        let dot = if self.history.is_dirty() { " •" } else { "" };
        format!("Conica — {name}{dot}")
    }

    /// Applies one edit through the history; a refused command shows in the status bar.
    pub fn apply(&mut self, e: Edit) {
        if let Err(err) = self
            .history
            .apply(&mut self.doc, e.command, e.kind, e.label)
        {
            self.status = Some(err.to_string());
        }
        self.clamp_selection();
    }

    /// Applies a command as its own undo step.
    pub fn apply_command(&mut self, command: Command, label: &'static str) {
        self.apply(Edit {
            command,
            kind: EditKind::Discrete,
            label,
        });
    }

    fn clamp_selection(&mut self) {
        if let Some(c) = self.selection.curve
            && c >= self.doc.curves.len()
        {
            self.selection = Selection {
                curve: self.doc.curves.len().checked_sub(1),
                points: Vec::new(),
            };
        }
        if let Some(c) = self.selection.curve {
            let n = self.doc.curves[c].curve.control_points().len();
            self.selection.points.retain(|&i| i < n);
        }
    }

    /// Undo.
    pub fn undo(&mut self) {
        self.history.undo(&mut self.doc);
        self.clamp_selection();
    }

    /// Redo.
    pub fn redo(&mut self) {
        self.history.redo(&mut self.doc);
        self.clamp_selection();
    }

    /// Physical px per unit used for flattening (pixel ratio 1 until the first frame).
    fn scale(&self, ppp: f32) -> f64 {
        self.zoom * f64::from(ppp)
    }

    /// Zooms by `factor` keeping the document point under `anchor` (screen) fixed.
    pub fn zoom_at(&mut self, xf: &ViewXf, anchor: egui::Pos2, factor: f64) {
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        let before = xf.pos_in_doc(anchor);
        let new_zoom = (self.zoom * factor).clamp(MIN_ZOOM, Self::max_zoom_at(before));
        if !(new_zoom.is_finite() && new_zoom > 0.0) {
            return;
        }
        let xf2 = ViewXf {
            zoom: new_zoom,
            ..*xf
        };
        let after = xf2.pos_in_doc(anchor);
        self.zoom = new_zoom;
        self.centre += before - after;
    }

    /// Frames every visible curve in the canvas rectangle (with a 40-point margin).
    pub fn fit_to_content(&mut self, rect: egui::Rect) {
        let Some((lo, hi)) = self.cache.bbox(&self.doc) else {
            return;
        };
        let cam = Camera::fit(
            lo,
            hi,
            DVec2::new(f64::from(rect.width()), f64::from(rect.height())),
            40.0,
        );
        if cam.is_valid() {
            self.centre = cam.centre;
            self.zoom = cam.zoom;
            self.clamp_view();
        }
    }

    /// Brings the cache up to date (pixel ratio `ppp`).
    pub fn update_cache(&mut self, ppp: f32) -> bool {
        let sel = self.selection.curve;
        self.cache.hovered_vertex = self.hovered_vertex;
        let plots = self.settings.show_plots;
        self.cache.want_psi =
            (plots && self.settings.plot_tab == PlotTab::Psi).then_some(sel.unwrap_or(0));
        self.cache.want_fit = plots && self.settings.plot_tab == PlotTab::Hausdorff;
        let scale = self.scale(ppp);
        self.cache.view_region = self.view_region.map(|r| r.0);
        self.cache.update(&self.doc, scale, sel)
    }

    /// The scene extras of the current state.
    pub fn scene_extras(&self) -> SceneExtras {
        let mut ex = SceneExtras {
            selected_curve: self.selection.curve,
            selected_points: self.selection.points.clone(),
            hovered_vertex: self.hovered_vertex,
            selection_box: self.select.band,
            hovered_arc: self.hovered_arc,
            ..SceneExtras::default()
        };
        if let Some(h) = self.hover
            && let Some(Some(e)) = self.cache.entries.get(h.curve)
            && let Some(s) = e
                .smooth
                .samples
                .iter()
                .min_by(|a, b| (a.t - h.t).abs().total_cmp(&(b.t - h.t).abs()))
        {
            ex.highlight = Some(s.point);
        }
        match self.tool {
            ToolKind::Bezier => {
                ex.preview_line = self.bezier.points.clone();
                ex.preview_points = self.bezier.points.clone();
            }
            ToolKind::Pen => {
                let (l, p) = self.pen.preview();
                ex.preview_line = l;
                ex.preview_points = p;
            }
            ToolKind::Pencil => {
                let (raw, smooth) = self.pencil.preview();
                ex.preview_line = raw;
                ex.preview_curve = smooth;
            }
            ToolKind::Select => {}
        }
        ex
    }

    /// Rebuilds the scene when what it is made of changed (the document, the cache, the
    /// selection and hover, the theme, the view region), cut to the view region; bumps its
    /// revision only when it changed (so the GPU upload is skipped on frames where nothing
    /// moved).
    pub fn rebuild_scene(&mut self) {
        let extras = self.scene_extras();
        let region = self.view_region.map(|r| r.0);
        let key = SceneKey {
            revision: self.history.revision(),
            generation: self.cache.generation,
            overlays: self.doc.overlays.clone(),
            visible: self.doc.curves.iter().map(|c| c.visible).collect(),
            extras,
            theme: self.settings.theme,
            region,
        };
        if self.scene_key.as_ref() == Some(&key) {
            return;
        }
        let pal = Palette::of(self.settings.theme);
        let mut s = scene::build_scene(&self.doc, &self.cache, &key.extras, &pal);
        if let Some(r) = region {
            s.clip_to(&r, self.zoom);
        }
        self.scene_key = Some(key);
        if *self.scene != s {
            self.scene = Arc::new(s);
            self.scene_revision = next_scene_revision();
        }
    }

    /// The largest zoom at `centre`: [`MAX_ZOOM`], or less where a logical pixel would be
    /// narrower than four spacings of f64 values there (deeper zoom would show nothing but
    /// rounding).
    pub fn max_zoom_at(centre: DVec2) -> f64 {
        let m = centre.x.abs().max(centre.y.abs()).max(1.0);
        // The spacing of f64 values near m: 2^(exponent − 52).
        let ulp = if m.is_finite() {
            f64::from_bits(m.to_bits() + 1) - m
        } else {
            return MIN_ZOOM;
        };
        (0.25 / ulp).clamp(MIN_ZOOM, MAX_ZOOM)
    }

    /// The region near the view (the viewport with one viewport's margin on every side) that
    /// the curves are flattened finely in and the scene is cut to; kept while the viewport
    /// stays inside it and the flattening tolerance is the same.
    pub fn update_view_region(&mut self, rect: egui::Rect, ppp: f32) -> Option<Region> {
        let size = DVec2::new(f64::from(rect.width()), f64::from(rect.height())) / self.zoom;
        let vp = Region::around(self.centre, size);
        if !vp.is_valid() || rect.width() < 1.0 || rect.height() < 1.0 {
            self.view_region = None;
            return None;
        }
        let tol = derived::flatten_tolerance(self.scale(ppp));
        match self.view_region {
            Some((r, t)) if t == tol && r.contains_box(vp.min, vp.max) => Some(r),
            _ => {
                let r = Region::around(self.centre, 3.0 * size);
                self.view_region = Some((r, tol));
                Some(r)
            }
        }
    }

    fn shortcuts(&mut self, ctx: &egui::Context, rect: egui::Rect) {
        let typing = ctx.egui_wants_keyboard_input();
        let (save_as, save, open, new) = ctx.input_mut(|i| {
            (
                i.consume_key(
                    egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
                    egui::Key::S,
                ),
                i.consume_key(egui::Modifiers::COMMAND, egui::Key::S),
                i.consume_key(egui::Modifiers::COMMAND, egui::Key::O),
                i.consume_key(egui::Modifiers::COMMAND, egui::Key::N),
            )
        });
        if save_as {
            self.open_dialog(files::Purpose::SaveAs);
        } else if save {
            self.save();
        }
        if open {
            self.open_dialog(files::Purpose::Open);
        }
        if new {
            self.request(files::Discarding::New);
        }
        let (undo, redo, help, fit, zin, zout, tool) = ctx.input_mut(|i| {
            // Redo first: `consume_key` matches logically (Ctrl+Z would also take Ctrl+Shift+Z).
            let redo = i.consume_key(
                egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
                egui::Key::Z,
            ) || i.consume_key(egui::Modifiers::COMMAND, egui::Key::Y);
            let undo = i.consume_key(egui::Modifiers::COMMAND, egui::Key::Z);
            if typing {
                return (undo, redo, false, false, false, false, None);
            }
            let help = i.key_pressed(egui::Key::F1) || i.key_pressed(egui::Key::Questionmark);
            let fit = i.key_pressed(egui::Key::F);
            let zin = i.key_pressed(egui::Key::Plus) || i.key_pressed(egui::Key::Equals);
            let zout = i.key_pressed(egui::Key::Minus);
            let tool = if i.key_pressed(egui::Key::V) {
                Some(ToolKind::Select)
            } else if i.key_pressed(egui::Key::B) {
                Some(ToolKind::Bezier)
            } else if i.key_pressed(egui::Key::P) {
                Some(ToolKind::Pen)
            } else if i.key_pressed(egui::Key::D) {
                Some(ToolKind::Pencil)
            } else {
                None
            };
            (undo, redo, help, fit, zin, zout, tool)
        });
        // Ctrl+Shift+Z is also Ctrl+Z with shift: consume the longer one first.
        if redo {
            self.redo();
        } else if undo {
            self.undo();
        }
        if help {
            self.show_help = !self.show_help;
        }
        if fit {
            self.fit_to_content(rect);
        }
        if let Some(xf) = self.last_xf {
            let anchor = ctx
                .input(|i| i.pointer.hover_pos())
                .filter(|p| rect.contains(*p))
                .unwrap_or(rect.center());
            if zin {
                self.zoom_at(&xf, anchor, 1.25);
            }
            if zout {
                self.zoom_at(&xf, anchor, 0.8);
            }
        }
        if let Some(t) = tool {
            self.set_tool(t);
        }
    }

    /// Switches the tool (an unfinished Bézier or pen curve is dropped).
    pub fn set_tool(&mut self, t: ToolKind) {
        if t != self.tool {
            self.bezier.points.clear();
            self.pen.nodes.clear();
            self.pencil.stroke.clear();
            self.tool = t;
        }
    }

    fn canvas(&mut self, ui: &mut egui::Ui) {
        let rect = ui.available_rect_before_wrap();
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let ppp = ui.ctx().pixels_per_point();
        if self.fit_pending && rect.width() > 50.0 {
            self.update_cache(ppp);
            self.fit_to_content(rect);
            self.fit_pending = false;
        }
        let mut xf = ViewXf {
            rect,
            centre: self.centre,
            zoom: self.zoom,
        };
        // Pan: middle drag, or space + primary drag; trackpad scroll pans; wheel and pinch zoom.
        let space = ui.input(|i| i.key_down(egui::Key::Space));
        let pan_drag = response.dragged_by(egui::PointerButton::Middle)
            || (space && response.dragged_by(egui::PointerButton::Primary));
        if pan_drag {
            let d = response.drag_delta();
            self.centre -= DVec2::new(f64::from(d.x), -f64::from(d.y)) / self.zoom;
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
                    self.zoom_at(&xf, anchor, f64::from(zoom_delta));
                }
            } else {
                for ev in events {
                    if let egui::Event::MouseWheel { unit, delta, .. } = ev {
                        match unit {
                            egui::MouseWheelUnit::Point => {
                                self.centre +=
                                    DVec2::new(-f64::from(delta.x), f64::from(delta.y)) / self.zoom;
                            }
                            _ => {
                                let f = 1.2f64.powf(f64::from(delta.y));
                                self.zoom_at(&xf, anchor, f);
                            }
                        }
                        xf.centre = self.centre;
                        xf.zoom = self.zoom;
                    }
                }
            }
        }
        xf.centre = self.centre;
        xf.zoom = self.zoom;
        self.last_xf = Some(xf);
        self.update_view_region(rect, ppp);

        // The active tool.
        if !pan_drag && !space {
            let osc_marker = self
                .cache
                .osculating
                .as_ref()
                .filter(|_| self.doc.overlays.osculating_conic)
                .map(|o| (o.curve, o.point));
            let mut cx = ToolCx {
                doc: &self.doc,
                cache: &self.cache,
                xf,
                response: &response,
                selection: &mut self.selection,
                edits: Vec::new(),
                next_gesture: &mut self.next_gesture,
                gesture_ended: false,
            };
            // Finished pencil strokes land whatever tool is active by then.
            self.pencil.poll_jobs(&mut cx, ui);
            match self.tool {
                ToolKind::Select => self.select.canvas(&mut cx, ui, osc_marker),
                ToolKind::Bezier => self.bezier.canvas(&mut cx, ui),
                ToolKind::Pen => self.pen.canvas(&mut cx, ui),
                ToolKind::Pencil => self.pencil.canvas(&mut cx, ui),
            }
            let (edits, ended) = (std::mem::take(&mut cx.edits), cx.gesture_ended);
            for e in edits {
                self.apply(e);
            }
            if ended {
                self.history.end_gesture();
            }
        }

        // Hover: cursor coordinates, the polyline vertex and the curve point under the cursor.
        self.cursor_doc = response.hover_pos().map(|p| xf.pos_in_doc(p));
        self.update_cache(ppp);
        self.hovered_vertex = None;
        if let Some(p) = response.hover_pos() {
            let mut best: Option<(f32, HoverLink)> = None;
            for (ci, (e, it)) in self.cache.entries.iter().zip(&self.doc.curves).enumerate() {
                let Some(e) = e else { continue };
                if !it.visible {
                    continue;
                }
                if (self.doc.overlays.aal_polyline || self.doc.overlays.discrete_conics)
                    && let Some(pl) = &e.polyline
                {
                    for (i, v) in pl.vertices.iter().enumerate() {
                        if xf.pos_on_screen(*v).distance(p) < 6.0 {
                            self.hovered_vertex = Some((ci, i));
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
            self.hover = best.map(|b| b.1);
        }
        self.hovered_arc = self.hover.and_then(|h| {
            if !self.doc.overlays.fit {
                return None;
            }
            let f = self.cache.entries.get(h.curve)?.as_ref()?.fit()?;
            f.spline
                .arcs
                .iter()
                .position(|a| h.t >= a.t0.min(a.t1) && h.t <= a.t0.max(a.t1))
                .map(|i| (h.curve, i))
        });
        self.rebuild_scene();
        let bg = Palette::of(self.settings.theme).background;
        ui.painter().rect_filled(rect, 0.0, theme::to_color32(bg));
        if self.has_renderer {
            let cb = CanvasCallback {
                scene: self.scene.clone(),
                revision: self.scene_revision,
                camera: Camera::new(self.centre, self.zoom),
                rect,
            };
            ui.painter().add(cb.into_shape());
        }
        self.canvas_notes = self.collect_notes();
        self.paint_notes(ui, &xf, response.hover_pos());
        if self.cache.pending() {
            ui.ctx().request_repaint();
        }
    }

    /// The notes for curves that cannot show an overlay that is on (their polyline or fit
    /// failed), whose drawing the vertex budget simplified, and for a scene the GPU cut.
    pub fn collect_notes(&self) -> Vec<messages::CanvasNote> {
        use messages::{CanvasNote, NoteTopic, short_reason};
        let ov = &self.doc.overlays;
        let wants_polyline = ov.aal_polyline
            || ov.discrete_normals
            || ov.discrete_evolute
            || ov.discrete_conics
            || ov.bspline
            || ov.chaikin_levels > 0;
        let mut notes = Vec::new();
        for (ci, (it, e)) in self.doc.curves.iter().zip(&self.cache.entries).enumerate() {
            let Some(e) = e.as_ref().filter(|_| it.visible) else {
                continue;
            };
            let mut note = |topic, err: Option<&derived::DerivedError>, full: String| {
                notes.push(CanvasNote {
                    curve: ci,
                    topic,
                    short: short_reason(topic, err),
                    full,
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
                });
            }
            if let Some(e) = st.upload.error {
                notes.push(CanvasNote {
                    curve: usize::MAX,
                    topic: NoteTopic::Drawing,
                    short: "the GPU refused the scene: nothing drawn".into(),
                    full: e,
                });
            }
        }
        notes
    }

    /// Paints the canvas notes next to their curves (at the curve's visible sample nearest the
    /// canvas centre; notes of curves out of view, and of the whole canvas, at its top left);
    /// the full message replaces the short one under the pointer.
    fn paint_notes(&self, ui: &egui::Ui, xf: &ViewXf, pointer: Option<egui::Pos2>) {
        if self.canvas_notes.is_empty() {
            return;
        }
        let rect = xf.rect;
        let inner = rect.shrink(24.0);
        let painter = ui.painter().with_clip_rect(rect);
        let ctx = ui.ctx();
        let warn = ui.visuals().warn_fg_color;
        let bg = ui.visuals().extreme_bg_color.gamma_multiply(0.9);
        let font = egui::FontId::proportional(12.5);
        let mut corner = rect.left_top() + egui::vec2(8.0, 8.0);
        let mut placed: Vec<egui::Rect> = Vec::new();
        for n in &self.canvas_notes {
            let anchor = self
                .cache
                .entries
                .get(n.curve)
                .and_then(|e| e.as_ref())
                .and_then(|e| {
                    e.smooth
                        .samples
                        .iter()
                        .map(|s| xf.pos_on_screen(s.point))
                        .filter(|p| inner.contains(*p))
                        .min_by(|a, b| {
                            a.distance_sq(rect.center())
                                .total_cmp(&b.distance_sq(rect.center()))
                        })
                });
            let label = format!("curve {}: {}", n.curve.wrapping_add(1), n.short);
            let label = if n.curve == usize::MAX {
                n.short.clone()
            } else {
                label
            };
            let short = messages::displayable(ctx, &label).into_owned();
            let galley = painter.layout_no_wrap(short, font.clone(), warn);
            let mut pos = match anchor {
                Some(p) => p + egui::vec2(10.0, 10.0),
                None => {
                    let p = corner;
                    corner.y += galley.size().y + 10.0;
                    p
                }
            };
            let mut frame = egui::Rect::from_min_size(pos, galley.size()).expand(4.0);
            while placed.iter().any(|r| r.intersects(frame)) {
                pos.y += galley.size().y + 10.0;
                frame = egui::Rect::from_min_size(pos, galley.size()).expand(4.0);
            }
            placed.push(frame);
            let hovered = pointer.is_some_and(|p| frame.contains(p));
            if hovered {
                let full = messages::displayable(ctx, &n.full).into_owned();
                let g = painter.layout(full, font.clone(), warn, 420.0);
                let r = egui::Rect::from_min_size(pos, g.size()).expand(4.0);
                painter.rect_filled(r, 4.0, bg);
                painter.galley(pos, g, warn);
            } else {
                painter.rect_filled(frame, 4.0, bg);
                painter.galley(pos, galley, warn);
            }
        }
    }

    /// Draws the whole window into `ui` (eframe's root, or a kittest harness).
    pub fn show(&mut self, ui: &mut egui::Ui) {
        let started = Instant::now();
        let ctx = ui.ctx().clone();
        if self.applied_theme != Some(self.settings.theme) {
            ctx.set_visuals(theme::visuals(self.settings.theme));
            self.applied_theme = Some(self.settings.theme);
        }
        self.clamp_view();
        self.take_gpu_errors();
        let rect_guess = self.last_xf.map(|x| x.rect).unwrap_or(ctx.content_rect());
        self.shortcuts(&ctx, rect_guess);
        // The history may have changed the document: refresh before panels read the cache.
        self.update_cache(ctx.pixels_per_point());

        self.plot_link = self.hover.take();
        egui::Panel::top("conica-menu").show(ui, |ui| panels::menu_bar(self, ui));
        egui::Panel::bottom("conica-status").show(ui, |ui| panels::status_bar(self, ui));
        if self.settings.show_plots {
            egui::Panel::bottom("conica-plots")
                .resizable(true)
                .default_size(220.0)
                .show(ui, |ui| panels::plot_panel(self, ui));
        }
        if self.settings.show_side_panel {
            egui::Panel::left("conica-side")
                .resizable(true)
                .default_size(290.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| panels::side_panel(self, ui));
                });
        }
        egui::CentralPanel::no_frame().show(ui, |ui| self.canvas(ui));
        // What the canvas shows this frame: a change after this point (a file opened from a
        // dialog, a restored recovery copy, a dropped file, a formula) needs another frame.
        let shown = (
            self.history.revision(),
            self.scene_revision,
            self.doc.curves.len(),
        );

        if let Some(e) = self.formula.show(&ctx, self.doc.curves.len()) {
            let idx = self.doc.curves.len();
            self.apply(e);
            self.selection = Selection {
                curve: Some(idx),
                points: Vec::new(),
            };
        }
        panels::help_window(self, &ctx);
        self.file_ui(&ctx);

        if (
            self.history.revision(),
            self.scene_revision,
            self.doc.curves.len(),
        ) != shown
            || self.fit_pending
        {
            ctx.request_repaint();
        }
        self.age_status(&ctx);
        let title = self.title();
        if title != self.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
        let ms = started.elapsed().as_secs_f64() * 1e3;
        let fs = &mut self.frame_stats;
        fs.last_ms = ms;
        fs.mean_ms = if fs.frames == 0 {
            ms
        } else {
            0.9 * fs.mean_ms + 0.1 * ms
        };
        fs.frames += 1;
        if std::env::var_os("CONICA_FRAME_LOG").is_some() {
            // For scripted runs (xdotool): where curve 0's middle control point is on screen.
            let handle = self
                .last_xf
                .zip(self.doc.curves.first())
                .and_then(|(xf, it)| {
                    let cp = it.curve.control_points();
                    cp.get(cp.len() / 2).map(|p| xf.pos_on_screen(*p))
                });
            eprintln!(
                "frame {} t {:.3} s cpu {:.3} ms dt {:.3} ms revision {} handle {:?}",
                fs.frames,
                ctx.input(|i| i.time),
                ms,
                ctx.input(|i| i.unstable_dt) * 1e3,
                self.history.revision(),
                handle.map(|p| (p.x, p.y))
            );
        }
    }

    /// Keeps the view usable whatever set it (a file, a fit, a test): a finite centre and a
    /// zoom between [`MIN_ZOOM`] and [`EditorApp::max_zoom_at`] the centre.
    pub fn clamp_view(&mut self) {
        if !self.centre.is_finite() {
            self.centre = DVec2::ZERO;
        }
        let cap = Self::max_zoom_at(self.centre);
        self.zoom = if self.zoom.is_finite() && self.zoom > 0.0 {
            self.zoom.clamp(MIN_ZOOM, cap)
        } else {
            50.0f64.min(cap)
        };
    }

    /// Device errors the GPU canvas caught become the status message (the canvas goes on).
    fn take_gpu_errors(&mut self) {
        let Some(g) = &self.gpu_status else { return };
        if let Some(e) = g.take_errors().into_iter().last() {
            self.status = Some(format!("GPU error (the canvas goes on): {e}"));
        }
    }

    /// Expires the status message ([`messages::StatusMessage::expired`]).
    fn age_status(&mut self, ctx: &egui::Context) {
        let now = ctx.input(|i| i.time);
        let revision = self.history.revision();
        match (&self.status, &self.status_msg) {
            (None, _) => self.status_msg = None,
            (Some(t), Some(m)) if *t == m.text => {
                if m.expired(now, revision) {
                    self.status = None;
                    self.status_msg = None;
                } else {
                    let left = (m.since + messages::STATUS_SECONDS - now).max(0.05);
                    ctx.request_repaint_after(std::time::Duration::from_secs_f64(left));
                }
            }
            (Some(t), _) => {
                self.status_msg = Some(messages::StatusMessage {
                    text: t.clone(),
                    since: now,
                    revision,
                });
                ctx.request_repaint_after(std::time::Duration::from_secs_f64(
                    messages::STATUS_SECONDS,
                ));
            }
        }
    }

    /// Replaces the document (New/Open): a fresh history, the view fitted.
    pub fn load_document(&mut self, doc: Document, path: Option<PathBuf>) {
        let settings = self.settings.clone();
        let has = self.has_renderer;
        let mut files = std::mem::take(&mut self.files);
        files.saved(self.path.as_deref());
        let gpu = self.gpu_status.take();
        *self = EditorApp::new(doc, path);
        self.settings = settings;
        self.has_renderer = has;
        self.gpu_status = gpu;
        self.files = files;
        if let Some(p) = &self.path {
            files::push_recent(&mut self.settings.recent, p);
        }
    }

    /// Runs an action that replaces the document, asking first when there are unsaved changes.
    pub fn request(&mut self, action: files::Discarding) {
        if self.history.is_dirty() && !self.doc.curves.is_empty() {
            self.files.confirm = Some(action);
        } else {
            self.perform(action);
        }
    }

    fn perform(&mut self, action: files::Discarding) {
        match action {
            files::Discarding::New => self.load_document(Document::default(), None),
            files::Discarding::Default => self.load_document(default_document(), None),
            files::Discarding::Open(p) => self.open_path(&p),
            files::Discarding::Recover(p) => match crate::app::fileio::read_recovery_file(&p) {
                Ok((info, doc)) => {
                    let path = (!files::FileState::is_untitled_key(&info.key))
                        .then(|| PathBuf::from(&info.key));
                    self.load_document(doc, path);
                    // A recovered document is unsaved until the user saves it.
                    self.history.force_dirty();
                    // Loading discarded the previous document's copy (which may have been this
                    // one): write the recovered document's copy again at once.
                    if let Some(store) = &self.files.recovery {
                        match store.write(&self.files.key(self.path.as_deref()), &self.doc) {
                            // An untitled copy of another session now lives under this
                            // session's key: the old file goes (one copy per document).
                            Ok(written) if written != p => {
                                let _ = std::fs::remove_file(&p);
                            }
                            Ok(_) => {}
                            Err(e) => {
                                self.status = Some(format!("cannot write the recovery copy: {e}"));
                            }
                        }
                    }
                }
                Err(e) => self.status = Some(format!("cannot recover {}: {e}", p.display())),
            },
            files::Discarding::Quit => {
                self.files.allow_close = true;
                self.quit_now = true;
            }
        }
    }

    /// Opens a project or SVG file (no prompt); a font opens the glyph picker.
    pub fn open_path(&mut self, p: &std::path::Path) {
        if crate::app::font::is_font_path(p) {
            match crate::app::font::FontFile::open(p) {
                Ok(f) => self.glyph_picker = Some(glyph_picker::GlyphPicker::new(f)),
                Err(e) => self.status = Some(format!("cannot open: {e}")),
            }
            return;
        }
        match files::open_file_with_report(p, self.settings.exact_arcs) {
            Ok((doc, project, report)) => {
                self.load_document(doc, project.then(|| p.to_path_buf()));
                if !project {
                    files::push_recent(&mut self.settings.recent, p);
                    self.status = Some(format!("imported {}", p.display()));
                }
                self.show_import_report(p, report);
            }
            Err(e) => self.status = Some(e.to_string()),
        }
    }

    /// File > Import SVG: adds the file's curves after the document's (one undo step) and shows
    /// what was skipped.
    pub fn import_svg(&mut self, p: &std::path::Path) {
        let opts = crate::app::svg_import::ImportOptions {
            exact_arcs: self.settings.exact_arcs,
            ..crate::app::svg_import::ImportOptions::default()
        };
        match crate::app::svg_import::import_svg_file(p, &opts) {
            Ok(imp) => {
                let n = imp.document.curves.len();
                if n > 0 {
                    self.apply_command(
                        Command::AddCurves {
                            index: self.doc.curves.len(),
                            items: imp.document.curves,
                        },
                        "Import SVG",
                    );
                }
                self.status = Some(format!("imported {n} curve(s) from {}", p.display()));
                self.show_import_report(p, imp.report.to_string());
            }
            Err(e) => self.status = Some(format!("cannot import: {e}")),
        }
    }

    fn show_import_report(&mut self, p: &std::path::Path, report: String) {
        self.import_report =
            (!report.trim().is_empty()).then(|| format!("{}\n\n{report}", p.display()));
    }

    /// Saves to the document's path, or asks for one. Returns true when written.
    pub fn save(&mut self) -> bool {
        match self.path.clone() {
            Some(p) => self.save_to(&p),
            None => {
                self.open_dialog(files::Purpose::SaveAs);
                false
            }
        }
    }

    /// Writes the project to `p` and makes it the document's path.
    pub fn save_to(&mut self, p: &std::path::Path) -> bool {
        let mut doc = self.doc.clone();
        doc.view.center = [self.centre.x, self.centre.y];
        doc.view.zoom = self.zoom;
        match crate::app::project::write_project(p, &doc) {
            Ok(()) => {
                self.files.saved(self.path.as_deref());
                self.path = Some(p.to_path_buf());
                self.history.mark_saved();
                files::push_recent(&mut self.settings.recent, p);
                self.status = Some(format!("saved {}", p.display()));
                true
            }
            Err(e) => {
                self.status = Some(format!("cannot save: {e}"));
                false
            }
        }
    }

    /// Opens the in-app file dialog.
    pub fn open_dialog(&mut self, purpose: files::Purpose) {
        let dir = self
            .path
            .as_ref()
            .and_then(|p| p.parent().map(PathBuf::from))
            .or_else(|| std::env::current_dir().ok())
            .unwrap_or_else(|| PathBuf::from("."));
        let stem = self
            .path
            .as_ref()
            .and_then(|p| p.file_name())
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "untitled.conica.json".into());
        let name = match purpose {
            files::Purpose::Open | files::Purpose::ImportSvg => String::new(),
            files::Purpose::SaveAs => stem,
            files::Purpose::ExportSvg
            | files::Purpose::ExportSvgLayers
            | files::Purpose::ExportCsv
            | files::Purpose::ExportPng => {
                let ext = match purpose {
                    files::Purpose::ExportCsv => "csv",
                    files::Purpose::ExportPng => "png",
                    _ => "svg",
                };
                format!(
                    "{}.{ext}",
                    stem.trim_end_matches(".json").trim_end_matches(".conica")
                )
            }
        };
        if self.native_dialogs {
            let mut d = rfd::FileDialog::new()
                .set_title(purpose.title())
                .set_directory(&dir);
            if !name.is_empty() {
                d = d.set_file_name(&name);
            }
            let picked = match purpose {
                files::Purpose::Open => d
                    .add_filter(
                        "Conica project, SVG or font",
                        &["json", "svg", "otf", "ttf"],
                    )
                    .pick_file(),
                files::Purpose::SaveAs => d.add_filter("Conica project", &["json"]).save_file(),
                files::Purpose::ExportSvg => d.add_filter("SVG", &["svg"]).save_file(),
                files::Purpose::ImportSvg => d.add_filter("SVG", &["svg"]).pick_file(),
                files::Purpose::ExportSvgLayers => d.add_filter("SVG", &["svg"]).save_file(),
                files::Purpose::ExportCsv => d.add_filter("CSV", &["csv"]).save_file(),
                files::Purpose::ExportPng => d.add_filter("PNG", &["png"]).save_file(),
            };
            // None: cancelled (or no portal answered; the in-app dialog stays available through
            // CONICA_INAPP_DIALOGS=1).
            if let Some(p) = picked {
                self.dialog_chosen(purpose, p);
            }
            return;
        }
        self.files.dialog = Some(files::FileDialog::new(purpose, dir, name));
    }

    /// Writes the curvature data of the selected (else the first visible) curve as CSV
    /// ([`crate::app::curvature_csv`]), with the document's polyline settings.
    pub fn export_csv(&self, path: &std::path::Path) -> Result<(), files::FilesError> {
        let item = self
            .selection
            .curve
            .and_then(|i| self.doc.curves.get(i))
            .or_else(|| self.doc.curves.iter().find(|c| c.visible))
            .ok_or(files::FilesError::NoCurve)?;
        let p = crate::geom::aal::affine_arc_length_polyline(
            &item.curve,
            &crate::app::layers::aal_params(&self.doc.polyline),
        );
        let text = crate::app::curvature_csv::curvature_csv(&item.curve, 1000, p.as_ref().ok());
        Ok(crate::app::fileio::atomic_write(path, text.as_bytes())?)
    }

    /// Renders the canvas's current scene and view offscreen (the same pipelines) into a PNG
    /// of the canvas's size, written atomically.
    pub fn export_png(&self, path: &std::path::Path) -> Result<(), files::FilesError> {
        let size = self
            .last_xf
            .map(|x| x.rect.size())
            .unwrap_or(egui::vec2(1280.0, 800.0));
        let (w, h) = (
            size.x.round().max(1.0) as u32,
            size.y.round().max(1.0) as u32,
        );
        let mut r = crate::render::OffscreenRenderer::new()?;
        let bg = Palette::of(self.settings.theme).background;
        let img = r.render(&self.scene, &Camera::new(self.centre, self.zoom), w, h, bg)?;
        let bytes = crate::render::encode_png(&img)?;
        Ok(crate::app::fileio::atomic_write(path, &bytes)?)
    }

    /// Acts on a file chosen in a dialog.
    fn dialog_chosen(&mut self, purpose: files::Purpose, p: PathBuf) {
        match purpose {
            files::Purpose::Open => self.request(files::Discarding::Open(p)),
            files::Purpose::SaveAs => {
                self.save_to(&p);
            }
            files::Purpose::ExportSvg => match files::export_svg_file(&p, &self.doc) {
                Ok(()) => self.status = Some(format!("exported {}", p.display())),
                Err(e) => self.status = Some(format!("cannot export: {e}")),
            },
            files::Purpose::ImportSvg => self.import_svg(&p),
            files::Purpose::ExportSvgLayers => {
                let pal = Palette::of(self.settings.theme);
                match files::export_svg_layers_file(&p, &self.doc, &pal) {
                    Ok(()) => self.status = Some(format!("exported {}", p.display())),
                    Err(e) => self.status = Some(format!("cannot export: {e}")),
                }
            }
            files::Purpose::ExportCsv => match self.export_csv(&p) {
                Ok(()) => self.status = Some(format!("exported {}", p.display())),
                Err(e) => self.status = Some(format!("cannot export: {e}")),
            },
            files::Purpose::ExportPng => match self.export_png(&p) {
                Ok(()) => self.status = Some(format!("exported {}", p.display())),
                Err(e) => self.status = Some(format!("cannot export: {e}")),
            },
        }
    }

    /// The glyph picker's choice: open the glyphs as a new document or add their contours.
    pub fn picked_glyphs(&mut self, action: glyph_picker::PickerAction) {
        use glyph_picker::PickerAction;
        let Some(picker) = self.glyph_picker.take() else {
            return;
        };
        let (names, add) = match action {
            PickerAction::Open(n) => (n, false),
            PickerAction::Add(n) => (n, true),
            PickerAction::Cancel => return,
        };
        let font = &picker.font;
        let glyphs: Result<Vec<_>, _> = names.iter().map(|n| font.glyph(n)).collect();
        let doc = glyphs.map_err(|e| e.to_string()).and_then(|g| {
            crate::app::font::glyphs_document(&g, font.units_per_em()).map_err(|e| e.to_string())
        });
        match doc {
            Ok(d) if d.curves.is_empty() => {
                self.status = Some(format!(
                    "{}: no contours in {}",
                    font.path().display(),
                    names.join(", ")
                ));
            }
            Ok(d) if add => {
                let n = d.curves.len();
                self.apply_command(
                    Command::AddCurves {
                        index: self.doc.curves.len(),
                        items: d.curves,
                    },
                    "Add glyphs",
                );
                self.status = Some(format!("added {n} contour(s) of {}", names.join(", ")));
            }
            Ok(d) => {
                let path = font.path().to_path_buf();
                self.load_document(d, None);
                files::push_recent(&mut self.settings.recent, &path);
                self.status = Some(format!(
                    "opened {} from {}",
                    names.join(", "),
                    path.display()
                ));
            }
            Err(e) => self.status = Some(format!("cannot open glyphs: {e}")),
        }
    }

    /// Dialogs, prompts, drag-and-drop, the close request and recovery copies.
    fn file_ui(&mut self, ctx: &egui::Context) {
        if let Some(p) = &mut self.glyph_picker
            && let Some(action) = p.show(ctx)
        {
            self.picked_glyphs(action);
        }
        if let Some(text) = self.import_report.clone() {
            let mut close = false;
            egui::Window::new("Import report")
                .collapsible(false)
                .show(ctx, |ui| {
                    ui.label("Not imported (or converted), and why:");
                    egui::ScrollArea::vertical()
                        .max_height(300.0)
                        .show(ui, |ui| {
                            ui.monospace(text);
                        });
                    if ui.button("OK").clicked() {
                        close = true;
                    }
                });
            if close {
                self.import_report = None;
            }
        }
        if let Some(d) = &mut self.files.dialog
            && let Some(r) = d.show(ctx)
        {
            let purpose = d.purpose;
            self.files.dialog = None;
            if let Ok(p) = r {
                self.dialog_chosen(purpose, p);
            }
        }
        // Files dropped on the window.
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .filter(|p| !p.as_os_str().is_empty())
                .collect()
        });
        if let Some(p) = dropped.into_iter().next() {
            self.request(files::Discarding::Open(p));
        }
        // Closing the window with unsaved changes asks first.
        if ctx.input(|i| i.viewport().close_requested())
            && !self.files.allow_close
            && self.history.is_dirty()
            && !self.doc.curves.is_empty()
        {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.files.confirm = Some(files::Discarding::Quit);
        }
        if let Some(action) = self.files.confirm.clone() {
            let mut answer = None;
            egui::Modal::new(egui::Id::unique("conica-unsaved")).show(ctx, |ui| {
                ui.heading("Unsaved changes");
                ui.label(format!(
                    "{} has unsaved changes.",
                    self.title().trim_start_matches("Conica — ")
                ));
                ui.horizontal(|ui| {
                    if ui.button("Save").clicked() {
                        answer = Some(1);
                    }
                    if ui.button("Discard changes").clicked() {
                        answer = Some(2);
                    }
                    if ui.button("Cancel").clicked() {
                        answer = Some(0);
                    }
                });
            });
            match answer {
                Some(1) => {
                    if self.save() {
                        self.files.confirm = None;
                        self.perform(action);
                    }
                    // Without a path the Save As dialog opens; the action is dropped.
                    if self.files.dialog.is_some() {
                        self.files.confirm = None;
                    }
                }
                Some(2) => {
                    self.files.confirm = None;
                    self.files.saved(self.path.as_deref());
                    self.perform(action);
                }
                Some(_) => self.files.confirm = None,
                None => {}
            }
        }
        if self.quit_now {
            self.quit_now = false;
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        // Recovery copies found at start.
        if !self.files.offered.is_empty() {
            let mut pick = None;
            let mut dismiss = false;
            let mut later = false;
            egui::Window::new("Recover unsaved work")
                .collapsible(false)
                .show(ctx, |ui| {
                    ui.label("Conica found recovery copies of documents that were not saved:");
                    for (i, e) in self.files.offered.iter().enumerate() {
                        ui.horizontal(|ui| {
                            ui.label(&e.info.key);
                            if ui.button("Restore").clicked() {
                                pick = Some(i);
                            }
                        });
                    }
                    if ui.button("Discard all").clicked() {
                        dismiss = true;
                    }
                    if ui.button("Later").clicked() {
                        pick = None;
                        self.status = Some("recovery copies kept".into());
                        later = true;
                    }
                });
            if let Some(i) = pick {
                let e = self.files.offered.remove(i);
                self.files.offered.clear();
                self.request(files::Discarding::Recover(e.path));
            } else if later {
                // Kept on disk: offered again at the next start.
                self.files.offered.clear();
            } else if dismiss {
                for e in std::mem::take(&mut self.files.offered) {
                    let _ = std::fs::remove_file(&e.path);
                }
            }
        }
        self.files.autosave(
            &self.doc,
            self.path.as_deref(),
            self.history.revision(),
            self.history.is_dirty(),
        );
    }
}

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.show(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, SETTINGS_KEY, &self.settings);
    }
}

/// A 64×64 application icon: an ellipse and its affine arc length polyline.
pub fn app_icon() -> egui::IconData {
    let (w, h) = (64u32, 64u32);
    let mut rgba = vec![0u8; (w * h * 4) as usize];
    let verts: Vec<DVec2> = (0..=12)
        .map(|i| {
            let t = i as f64 / 12.0 * std::f64::consts::TAU;
            DVec2::new(32.0 + 26.0 * t.cos(), 32.0 + 18.0 * t.sin())
        })
        .collect();
    for y in 0..h {
        for x in 0..w {
            let p = DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
            let q = (p - DVec2::new(32.0, 32.0)) / DVec2::new(26.0, 18.0);
            let ell = ((q.length() - 1.0) * 20.0).abs();
            let poly = verts
                .windows(2)
                .map(|s| crate::render::flatten::dist_to_segment(p, s[0], s[1]))
                .fold(f64::INFINITY, f64::min);
            let k = ((y * w + x) * 4) as usize;
            let bg = [24u8, 26, 30, 255];
            let mut c = bg;
            if poly < 1.5 {
                c = [40, 190, 90, 255];
            }
            if ell < 1.6 {
                c = [235, 235, 240, 255];
            }
            rgba[k..k + 4].copy_from_slice(&c);
        }
    }
    egui::IconData {
        rgba,
        width: w,
        height: h,
    }
}

/// Opens the editor window on `file` (or the default document); returns the exit code.
pub fn run_editor(file: Option<PathBuf>) -> i32 {
    let (doc, file) = match file {
        Some(p) => match files::open_file(&p) {
            Ok((d, project)) => (d, project.then_some(p)),
            Err(e) => {
                eprintln!("error: {}: {e}", p.display());
                return 1;
            }
        },
        None => (default_document(), None),
    };
    let title = EditorApp::new(Document::default(), file.clone()).title();
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title(title)
            .with_app_id("conica")
            .with_inner_size([1280.0, 820.0])
            .with_icon(app_icon()),
        ..Default::default()
    };
    let result = eframe::run_native(
        "Conica",
        options,
        Box::new(move |cc| {
            let app: Box<dyn eframe::App> = Box::new(EditorApp::from_creation(cc, doc, file));
            Ok(app)
        }),
    );
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: cannot open the editor window: {e}");
            1
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_document_parses_with_two_curves() {
        let d: Document = serde_json::from_str(DEFAULT_DOCUMENT).expect("default document");
        assert_eq!(d.curves.len(), 2);
        assert_eq!(d.curves[0].curve.degree(), Some(8));
        assert!(d.overlays.aal_polyline);
    }

    #[test]
    fn zoom_at_keeps_the_anchor() {
        let mut app = EditorApp::new(default_document(), None);
        let xf = ViewXf {
            rect: egui::Rect::from_min_size(egui::pos2(10.0, 20.0), egui::vec2(800.0, 600.0)),
            centre: app.centre,
            zoom: app.zoom,
        };
        let anchor = egui::pos2(123.0, 456.0);
        let before = xf.pos_in_doc(anchor);
        app.zoom_at(&xf, anchor, 3.7);
        let xf2 = ViewXf {
            centre: app.centre,
            zoom: app.zoom,
            ..xf
        };
        let after = xf2.pos_in_doc(anchor);
        assert!((before - after).length() < 1e-9, "{before} vs {after}");
    }
}

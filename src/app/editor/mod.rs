//! The editor window: an eframe app with a GPU canvas (`crate::app::canvas`), tools, undo
//! history, live analysis overlays and linked plots.
//!
//! One direction of flow per frame (see `ARCHITECTURE.md`): input goes to the active tool
//! ([`tools::Tool`]), the tool returns [`tools::Edit`]s, [`editing::DocState`] applies them to
//! the [`Document`] through its history, the [`derived::DerivedCache`] recomputes what changed,
//! and [`scene::build_scene`] turns the results into a `render::Scene`; panels only read (their
//! changes are commands too).
//!
//! The state is in parts: the document with its history ([`editing::DocState`]), the view
//! ([`view::View`]: the camera and the one screen ↔ document transform), the selection
//! ([`selection::Selection`]), the tools ([`tools::Tools`]), the derived cache, the hover state
//! ([`Hover`]) and the window's chrome (settings, status, dialogs).

pub mod actions;
pub mod canvas;
pub mod commands;
pub mod derived;
pub mod editing;
pub mod file_actions;
pub mod files;
pub mod glyph_picker;
pub mod messages;
pub mod nodes;
pub mod panels;
pub mod path_actions;
pub mod plots;
pub mod scene;
pub mod selection;
pub mod theme;
pub mod tools;
pub mod view;
pub mod worker;

use std::path::PathBuf;
use std::time::Instant;

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::app::canvas::{GpuStatus, install};
use crate::app::document::Document;
use crate::render::Scene;
use canvas::SceneState;
use commands::{Command, EditKind, History};
use derived::DerivedCache;
use editing::DocState;
use plots::{HoverLink, PlotTab};
use selection::Selection;
use theme::ThemeKind;
use tools::{Edit, ToolKind, Tools};
pub use view::{MAX_ZOOM, MIN_ZOOM, View, ViewXf};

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
    /// Dragged points snap to the grid and to other curves' points.
    #[serde(default)]
    pub snap: bool,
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
            snap: false,
        }
    }
}

/// A scene revision never handed out before (process-wide, so that a new document's scenes
/// never reuse the revision of the scene the canvas holds).
pub fn next_scene_revision() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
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

/// The number of nodes of a path (`geom::path_edit::node_count`).
pub(crate) fn path_edit_nodes(path: &crate::geom::path::Path) -> usize {
    crate::geom::path_edit::node_count(path)
}

/// What the pointer is over (this frame's canvas and plot hover).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Hover {
    /// Hover link shared by canvas and plots (this frame's: `None` when the pointer is over
    /// neither).
    pub link: Option<HoverLink>,
    /// Last frame's hover link (the plot, drawn before the canvas, shows it).
    pub plot_link: Option<HoverLink>,
    /// Polyline vertex under the cursor (curve, index).
    pub vertex: Option<(usize, usize)>,
    /// Fitted arc under the cursor (curve, arc).
    pub arc: Option<(usize, usize)>,
    /// Cursor position in the document.
    pub cursor_doc: Option<DVec2>,
}

/// The editor's state, in parts (see the module doc).
#[derive(Debug)]
pub struct EditorApp {
    /// The document, its undo history and its file.
    pub document: DocState,
    /// The camera and the canvas transform.
    pub view: View,
    /// What is selected.
    pub selection: Selection,
    /// The tools and the active one.
    pub tools: Tools,
    /// Derived geometry.
    pub cache: DerivedCache,
    /// What the pointer is over.
    pub hover: Hover,
    /// The scene the canvas shows and what it was built from.
    drawn: SceneState,
    /// Settings.
    pub settings: Settings,
    /// Use the desktop's native file dialogs (rfd, through the XDG desktop portal) rather than
    /// the in-app dialog: set for the real window when a session bus is there; tests keep the
    /// in-app dialog.
    pub native_dialogs: bool,
    /// The last SVG import's report (what was skipped), shown until dismissed.
    pub import_report: Option<String>,
    /// File → Open on a font: the glyph picker, while it is open.
    pub glyph_picker: Option<glyph_picker::GlyphPicker>,
    /// Shortcut help window.
    pub show_help: bool,
    /// What the GPU canvas reports (device errors, scenes cut to the device's limits).
    pub gpu_status: Option<GpuStatus>,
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
    /// What Conica last copied (exact pastes of its own copies).
    pub clipboard: crate::app::clipboard::Clipboard,
    /// The text of the last copy (what went to the system clipboard; the Edit menu's Paste
    /// uses it).
    pub clipboard_text: Option<String>,
    /// Where the Edit menu's and the context menu's Paste read text (the system clipboard).
    pub paste_source: path_actions::PasteSource,
    /// The transform window.
    pub transform: path_actions::TransformPanel,
    /// Text to put on the system clipboard at the end of the frame (a copy or cut).
    pending_copy: Option<String>,
}

impl EditorApp {
    /// A new editor on `doc` (no renderer installed yet: see [`EditorApp::install_renderer`]).
    pub fn new(doc: Document, path: Option<PathBuf>) -> Self {
        let view = View::new(
            DVec2::new(doc.view.center[0], doc.view.center[1]),
            doc.view.zoom,
        );
        let focus = (!doc.curves.is_empty()).then_some(0);
        EditorApp {
            document: DocState::new(doc, path),
            view,
            selection: Selection::focused(focus),
            tools: Tools::default(),
            cache: DerivedCache::new(),
            hover: Hover::default(),
            drawn: SceneState::default(),
            settings: Settings::default(),
            native_dialogs: false,
            import_report: None,
            glyph_picker: None,
            show_help: false,
            gpu_status: None,
            title: String::new(),
            fit_pending: true,
            quit_now: false,
            applied_theme: None,
            frame_stats: FrameStats::default(),
            status: None,
            status_msg: None,
            canvas_notes: Vec::new(),
            has_renderer: false,
            files: files::FileState::default(),
            clipboard: crate::app::clipboard::Clipboard::default(),
            clipboard_text: None,
            paste_source: path_actions::PasteSource::default(),
            transform: path_actions::TransformPanel::default(),
            pending_copy: None,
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
        if let Some(p) = &app.document.path {
            files::push_recent(&mut app.settings.recent, p);
        }
        app
    }

    /// The document (read only: it changes through commands).
    pub fn doc(&self) -> &Document {
        self.document.doc()
    }

    /// The undo history.
    pub fn history(&self) -> &History {
        self.document.history()
    }

    /// The scene of the last frame.
    pub fn scene(&self) -> &Scene {
        &self.drawn.scene
    }

    /// The revision of [`Self::scene`] (the canvas uploads a scene whose revision it has not
    /// seen).
    pub fn scene_revision(&self) -> u64 {
        self.drawn.revision
    }

    /// The window title: "Conica — name" (the project file, else the opened SVG or font, else
    /// "Untitled") with " •" when there are unsaved changes.
    pub fn title(&self) -> String {
        let name = self
            .document
            .path
            .as_ref()
            .and_then(|p| p.file_name())
            .map(|n| n.to_string_lossy().into_owned())
            .or_else(|| self.document.source_name.clone())
            .unwrap_or_else(|| "Untitled".into());
        let dot = if self.history().is_dirty() {
            " •"
        } else {
            ""
        };
        format!("Conica — {name}{dot}")
    }

    /// Applies one edit through the history; a refused command shows in the status bar.
    pub fn apply(&mut self, e: Edit) {
        if let Err(err) = self.document.apply(e) {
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

    /// Applies several commands as one undo step (all or nothing; a refusal shows in the
    /// status bar and leaves the document as it was). True when applied.
    pub fn apply_all(&mut self, commands: Vec<Command>, label: &str) -> bool {
        let r = self.document.apply_all(commands, label);
        self.clamp_selection();
        match r {
            Ok(()) => true,
            Err(e) => {
                self.status = Some(e.to_string());
                false
            }
        }
    }

    fn clamp_selection(&mut self) {
        self.selection.clamp(self.document.doc());
    }

    /// Undo.
    pub fn undo(&mut self) {
        self.document.undo();
        self.clamp_selection();
    }

    /// Redo.
    pub fn redo(&mut self) {
        self.document.redo();
        self.clamp_selection();
    }

    /// Physical px per unit used for flattening (pixel ratio 1 until the first frame).
    fn scale(&self, ppp: f32) -> f64 {
        self.view.zoom() * f64::from(ppp)
    }

    /// Frames every visible curve in the canvas rectangle (with a 40-point margin).
    pub fn fit_to_content(&mut self, rect: egui::Rect) {
        if let Some((lo, hi)) = self.cache.bbox(self.document.doc()) {
            self.view.frame_box(lo, hi, rect);
        }
    }

    /// Keeps the view usable ([`View::clamp`]).
    pub fn clamp_view(&mut self) {
        self.view.clamp();
    }

    /// Switches the tool (an unfinished Bézier, pen curve or stroke is dropped).
    pub fn set_tool(&mut self, t: ToolKind) {
        self.tools.set(t);
    }

    fn shortcuts(&mut self, ctx: &egui::Context, rect: egui::Rect) {
        // Single keys (tools, zoom, fit) wait while a text field has the focus and while a file
        // dialog or a confirmation is open: a path typed into the Open dialog while its list had
        // the focus switched tools behind it (found under Xvfb).
        let typing = ctx.egui_wants_keyboard_input()
            || self.files.dialog.is_some()
            || self.files.confirm.is_some();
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
        self.action_shortcuts(ctx);
        let (help, fit, zin, zout, tool) = ctx.input_mut(|i| {
            if typing || i.modifiers.command {
                return (false, false, false, false, None);
            }
            let help = i.key_pressed(egui::Key::F1) || i.key_pressed(egui::Key::Questionmark);
            // Letters with Shift or Alt are Edit commands (Shift+C, Shift+B, …), not tools.
            if i.modifiers.shift || i.modifiers.alt {
                let zin = i.key_pressed(egui::Key::Plus) || i.key_pressed(egui::Key::Equals);
                return (help, false, zin, i.key_pressed(egui::Key::Minus), None);
            }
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
            (help, fit, zin, zout, tool)
        });
        if help {
            self.show_help = !self.show_help;
        }
        if fit {
            self.fit_to_content(rect);
        }
        let anchor = ctx
            .input(|i| i.pointer.hover_pos())
            .filter(|p| rect.contains(*p))
            .unwrap_or(rect.center());
        if zin {
            self.view.zoom_at(rect, anchor, 1.25);
        }
        if zout {
            self.view.zoom_at(rect, anchor, 0.8);
        }
        if let Some(t) = tool {
            self.set_tool(t);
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
        let rect_guess = self.view.last.map(|x| x.rect).unwrap_or(ctx.content_rect());
        self.shortcuts(&ctx, rect_guess);
        // The history may have changed the document: refresh before panels read the cache.
        self.update_cache(ctx.pixels_per_point());

        self.hover.plot_link = self.hover.link.take();
        egui::Panel::top("conica-menu").show(ui, |ui| panels::menu_bar(self, ui));
        let status_view = panels::StatusView::of(self);
        egui::Panel::bottom("conica-status").show(ui, |ui| {
            panels::status_bar(ui, &status_view, &mut self.status)
        });
        if self.settings.show_plots {
            let ci = self.selection.focus.unwrap_or(0);
            let entry = self.cache.entries.get(ci).and_then(|e| e.as_ref());
            let (tab, theme, link) = (
                &mut self.settings.plot_tab,
                self.settings.theme,
                self.hover.plot_link,
            );
            let hover = egui::Panel::bottom("conica-plots")
                .resizable(true)
                .default_size(220.0)
                .show(ui, |ui| panels::plot_panel(ui, tab, theme, entry, ci, link))
                .inner;
            if hover.is_some() {
                self.hover.link = hover;
            }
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
            self.document.history().revision(),
            self.drawn.revision,
            self.document.doc().curves.len(),
        );

        if let Some(e) = self
            .tools
            .formula
            .show(&ctx, self.document.doc().curves.len())
        {
            let idx = self.document.doc().curves.len();
            self.apply(e);
            self.selection.select_curve(idx, false);
        }
        panels::help_window(self, &ctx);
        self.transform_window(&ctx);
        if let Some(t) = self.pending_copy.take() {
            ctx.copy_text(t);
        }
        self.file_ui(&ctx);

        if (
            self.document.history().revision(),
            self.drawn.revision,
            self.document.doc().curves.len(),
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
                .view
                .last
                .zip(self.document.doc().curves.first())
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
                self.document.history().revision(),
                handle.map(|p| (p.x, p.y))
            );
        }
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
        let revision = self.document.history().revision();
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
    let (doc, file, source) = match file {
        Some(p) => match files::open_file(&p) {
            Ok((d, project)) => {
                // An SVG opened at start: the title names it (saving asks for a project file).
                let source = (!project)
                    .then(|| p.file_name().map(|n| n.to_string_lossy().into_owned()))
                    .flatten();
                (d, project.then_some(p), source)
            }
            Err(e) => {
                eprintln!("error: {}: {e}", p.display());
                return 1;
            }
        },
        None => (default_document(), None, None),
    };
    let mut probe = EditorApp::new(Document::default(), file.clone());
    probe.document.source_name = source.clone();
    let title = probe.title();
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
            let mut app = EditorApp::from_creation(cc, doc, file);
            app.document.source_name = source;
            let app: Box<dyn eframe::App> = Box::new(app);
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
}

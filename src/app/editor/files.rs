//! Files in the editor: New / Open / Save / Save As / Import SVG / Export SVG, recent files,
//! drag-and-drop, the unsaved-changes prompt (before New, Open and closing the window), and
//! recovery copies (`crate::app::fileio::RecoveryStore`, written by an `AutosaveLimiter`).
//!
//! File names are chosen in the desktop's native dialog (rfd, through the XDG desktop portal)
//! when the window runs in a desktop session, otherwise in a small in-app dialog (a folder listing
//! and a name field) that works the same everywhere, under Xvfb and in the tests; the reading and writing is
//! `crate::app::project`, `crate::app::svg_import` and `crate::app::svg_export`.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::app::document::Document;
use crate::app::fileio::{AutosaveLimiter, FileError, RecoveryEntry, RecoveryStore, atomic_write};
use crate::app::project::{ProjectError, read_project};
use crate::app::svg_export::{ExportError, ExportOptions, Style, document_layer, export_svg};
use crate::app::svg_import::{ImportOptions, SvgImportError, import_svg_file};

/// Why a file could not be opened or written from the editor (each kind's own message).
#[derive(Debug, thiserror::Error)]
pub enum FilesError {
    /// The SVG importer refused the file.
    #[error(transparent)]
    Import(#[from] SvgImportError),
    /// The file is not a project file (nor a bare document).
    #[error(transparent)]
    Project(#[from] ProjectError),
    /// The SVG exporter refused the document.
    #[error(transparent)]
    Export(#[from] ExportError),
    /// Reading or writing the file failed.
    #[error(transparent)]
    File(#[from] FileError),
    /// An export of curve data with no curve to take it from.
    #[error("no curve to export")]
    NoCurve,
    /// The offscreen renderer failed (no adapter, device lost, bad size).
    #[error(transparent)]
    Render(#[from] crate::render::RenderError),
}

/// Most recent files remembered.
pub const MAX_RECENT: usize = 8;

/// Reads a file into a document: `.svg` through the SVG importer, anything else as a project
/// file (a bare document JSON, like the embedded default, is accepted too). Returns the document
/// and whether it came from a project file (an imported SVG has no project path to save to).
pub fn open_file(path: &Path) -> Result<(Document, bool), FilesError> {
    open_file_with_report(path, false).map(|(d, project, _)| (d, project))
}

/// [`open_file`] with the SVG import report (what was skipped or converted, and why; empty for
/// project files and for SVG files imported whole).
pub fn open_file_with_report(
    path: &Path,
    exact_arcs: bool,
) -> Result<(Document, bool, String), FilesError> {
    let is_svg = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    if is_svg {
        let opts = ImportOptions {
            exact_arcs,
            ..ImportOptions::default()
        };
        let imp = import_svg_file(path, &opts)?;
        return Ok((imp.document, false, imp.report.to_string()));
    }
    open_project_or_bare(path).map(|(d, p)| (d, p, String::new()))
}

fn open_project_or_bare(path: &Path) -> Result<(Document, bool), FilesError> {
    match read_project(path) {
        Ok(d) => Ok((d, true)),
        Err(e @ ProjectError::BadVersion { .. }) => {
            // A bare document (no version wrapper)?
            let text = std::fs::read_to_string(path).map_err(|io| FileError::Io {
                path: path.to_path_buf(),
                action: "read",
                message: io.to_string(),
            })?;
            serde_json::from_str::<Document>(&text)
                .map(|d| (d, true))
                .map_err(|_| e.into())
        }
        Err(e) => Err(e.into()),
    }
}

/// Writes the document's curves as SVG.
pub fn export_svg_file(path: &Path, doc: &Document) -> Result<(), FilesError> {
    let layer = document_layer(doc, Style::default());
    let (text, _) = export_svg(&[layer], &ExportOptions::default())?;
    Ok(atomic_write(path, text.as_bytes())?)
}

/// Writes the visible curves and the overlays shown on the canvas that SVG can hold (control
/// polygons, curvature comb, Euclidean evolute, AAL polyline, its B-spline, the discrete
/// osculating conics, the fit) as layers in the canvas's colours (`app::layers`).
pub fn export_svg_layers_file(
    path: &Path,
    doc: &Document,
    pal: &super::theme::Palette,
) -> Result<(), FilesError> {
    use super::theme::OverlayId;
    use crate::app::layers::{LayerKind, build_layers};
    let o = &doc.overlays;
    let mut kinds = vec![LayerKind::Curve];
    for (on, k) in [
        (o.control_polygon, LayerKind::Polygon),
        (o.curvature_comb, LayerKind::Comb),
        (o.euclidean_evolute, LayerKind::Evolute),
        (o.aal_polyline, LayerKind::Polyline),
        (o.bspline, LayerKind::BSpline),
        (o.discrete_conics, LayerKind::Conics),
        (o.fit, LayerKind::Fit),
    ] {
        if on {
            kinds.push(k);
        }
    }
    let (mut layers, report) = build_layers(doc, &kinds);
    let colour = |c: crate::render::Rgba| crate::app::svg_export::Colour {
        rgb: [c.r, c.g, c.b].map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8),
        alpha: f64::from(c.a.clamp(0.0, 1.0)),
    };
    for l in &mut layers {
        let id = match l.name.as_str() {
            "polygon" => Some(OverlayId::ControlPolygon),
            "comb" => Some(OverlayId::CurvatureComb),
            "evolute" => Some(OverlayId::EuclideanEvolute),
            "polyline" => Some(OverlayId::AalPolyline),
            "bspline" => Some(OverlayId::BSpline),
            "conics" => Some(OverlayId::DiscreteConics),
            "fit" => Some(OverlayId::Fit),
            _ => None,
        };
        l.style.stroke = colour(id.map_or(pal.curve, |id| pal.overlay(id)));
    }
    let (mut text, _) = export_svg(&layers, &ExportOptions::default())?;
    crate::app::svg_export::insert_comments(&mut text, report.notes.iter().chain(&report.warnings));
    Ok(atomic_write(path, text.as_bytes())?)
}

/// What a file dialog is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// Open a project or SVG file.
    Open,
    /// Save the project under a new name.
    SaveAs,
    /// Export the curves as SVG.
    ExportSvg,
    /// Export the curves and the shown overlays as SVG layers.
    ExportSvgLayers,
    /// Add the curves of an SVG file to the document.
    ImportSvg,
    /// Export the selected curve's curvature data as CSV.
    ExportCsv,
    /// Export the canvas as a PNG image (offscreen renderer).
    ExportPng,
}

impl Purpose {
    /// The dialog's title.
    pub fn title(self) -> &'static str {
        match self {
            Purpose::Open => "Open (project, SVG or font)",
            Purpose::SaveAs => "Save project as",
            Purpose::ExportSvg => "Export SVG",
            Purpose::ExportSvgLayers => "Export SVG with overlays",
            Purpose::ImportSvg => "Import SVG (add its curves)",
            Purpose::ExportCsv => "Export curvature data (CSV)",
            Purpose::ExportPng => "Export canvas as PNG",
        }
    }
}

/// The in-app file dialog.
#[derive(Debug, Clone, PartialEq)]
pub struct FileDialog {
    /// What it is for.
    pub purpose: Purpose,
    /// The folder shown.
    pub dir: PathBuf,
    /// The file name typed or clicked.
    pub name: String,
    entries: Vec<(String, bool)>,
    listed: Option<PathBuf>,
}

impl FileDialog {
    /// A dialog in `dir` with a suggested name.
    pub fn new(purpose: Purpose, dir: PathBuf, name: String) -> Self {
        FileDialog {
            purpose,
            dir,
            name,
            entries: Vec::new(),
            listed: None,
        }
    }

    fn relist(&mut self) {
        if self.listed.as_ref() == Some(&self.dir) {
            return;
        }
        self.entries.clear();
        if let Ok(rd) = std::fs::read_dir(&self.dir) {
            for e in rd.flatten() {
                let name = e.file_name().to_string_lossy().into_owned();
                if name.starts_with('.') {
                    continue;
                }
                let lower = name.to_ascii_lowercase();
                let font = self.purpose == Purpose::Open
                    && (lower.ends_with(".otf")
                        || lower.ends_with(".ttf")
                        || lower.ends_with(".ufo"));
                // A UFO is a directory but opens like a file.
                let is_dir = e.file_type().is_ok_and(|t| t.is_dir()) && !font;
                let wanted = is_dir
                    || font
                    || name.ends_with(".json")
                    || (self.purpose != Purpose::SaveAs && name.ends_with(".svg"));
                if wanted {
                    self.entries.push((name, is_dir));
                }
            }
        }
        self.entries.sort_by(|a, b| {
            b.1.cmp(&a.1)
                .then_with(|| a.0.to_lowercase().cmp(&b.0.to_lowercase()))
        });
        self.listed = Some(self.dir.clone());
    }

    /// Shows the dialog; returns the chosen path once, `Err(())` when cancelled.
    pub fn show(&mut self, ctx: &egui::Context) -> Option<Result<PathBuf, ()>> {
        self.relist();
        let mut out = None;
        let mut open = true;
        egui::Window::new(self.purpose.title())
            .open(&mut open)
            .collapsible(false)
            .default_width(460.0)
            .show(ctx, |ui| {
                let l = ui.label("Folder");
                let mut dir = self.dir.display().to_string();
                if ui
                    .add(egui::TextEdit::singleline(&mut dir).desired_width(440.0))
                    .labelled_by(l.id)
                    .changed()
                {
                    self.dir = PathBuf::from(dir);
                }
                ui.horizontal(|ui| {
                    if ui.button("Up").clicked()
                        && let Some(p) = self.dir.parent()
                    {
                        self.dir = p.to_path_buf();
                    }
                    if let Some(home) = std::env::var_os("HOME")
                        && ui.button("Home").clicked()
                    {
                        self.dir = PathBuf::from(home);
                    }
                });
                egui::ScrollArea::vertical()
                    .max_height(260.0)
                    .show(ui, |ui| {
                        let mut go = None;
                        for (name, is_dir) in &self.entries {
                            let label = if *is_dir {
                                format!("{name}/")
                            } else {
                                name.clone()
                            };
                            let r = ui.selectable_label(*name == self.name, label);
                            if r.clicked() {
                                if *is_dir {
                                    go = Some(self.dir.join(name));
                                } else {
                                    self.name = name.clone();
                                }
                            }
                            if r.double_clicked() && !*is_dir {
                                out = Some(Ok(self.dir.join(name)));
                            }
                        }
                        if let Some(d) = go {
                            self.dir = d;
                        }
                    });
                ui.horizontal(|ui| {
                    let l = ui.label("Name");
                    let r = ui
                        .add(egui::TextEdit::singleline(&mut self.name).desired_width(300.0))
                        .labelled_by(l.id);
                    let enter = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
                    let ok = match self.purpose {
                        Purpose::Open | Purpose::ImportSvg => "Open",
                        _ => "Save",
                    };
                    if (ui
                        .add_enabled(!self.name.trim().is_empty(), egui::Button::new(ok))
                        .clicked()
                        || enter)
                        && !self.name.trim().is_empty()
                    {
                        out = Some(Ok(self.dir.join(self.name.trim())));
                    }
                    if ui.button("Cancel").clicked() {
                        out = Some(Err(()));
                    }
                });
            });
        if !open {
            out = Some(Err(()));
        }
        out
    }
}

/// An action that discards the current document and so asks first when it is unsaved.
#[derive(Debug, Clone, PartialEq)]
pub enum Discarding {
    /// A new empty document.
    New,
    /// The embedded default document.
    Default,
    /// Open a file.
    Open(PathBuf),
    /// Restore a recovery copy.
    Recover(PathBuf),
    /// Close the window.
    Quit,
}

/// "untitled-<seconds since the epoch>-<process id>": unique per session.
fn untitled_session_key() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    format!("untitled-{secs}-{}", std::process::id())
}

/// The editor's file state.
#[derive(Debug)]
pub struct FileState {
    /// The open dialog.
    pub dialog: Option<FileDialog>,
    /// An action waiting for the unsaved-changes answer.
    pub confirm: Option<Discarding>,
    /// Where recovery copies go (`None` in tests and when no data folder exists).
    pub recovery: Option<RecoveryStore>,
    /// When to write them.
    pub limiter: AutosaveLimiter,
    /// Recovery copies found at start (offered once).
    pub offered: Vec<RecoveryEntry>,
    /// This session's recovery key for an untitled document: distinct from the keys of copies
    /// that other (crashed) sessions left, so that writing or discarding this session's copy
    /// never touches theirs (kept with "Later").
    pub untitled_key: String,
    /// The window may close now (the user answered the prompt).
    pub allow_close: bool,
    last_revision: u64,
}

impl Default for FileState {
    fn default() -> Self {
        FileState {
            dialog: None,
            confirm: None,
            recovery: None,
            limiter: AutosaveLimiter::new(Duration::from_secs(30), Duration::from_secs(2)),
            offered: Vec::new(),
            untitled_key: untitled_session_key(),
            allow_close: false,
            last_revision: 0,
        }
    }
}

impl FileState {
    /// Recovery in the user's data folder, with the copies found there offered.
    pub fn with_recovery() -> Self {
        let mut s = FileState::default();
        if let Ok(store) = RecoveryStore::in_data_dir() {
            if let Ok((found, _bad)) = store.list() {
                s.offered = found;
            }
            s.recovery = Some(store);
        }
        s
    }

    /// The recovery key of a document path (an untitled document: this session's key).
    pub fn key(&self, path: Option<&Path>) -> String {
        path.map_or_else(|| self.untitled_key.clone(), |p| p.display().to_string())
    }

    /// Whether a recovery key is an untitled document's (any session's) rather than a path.
    pub fn is_untitled_key(key: &str) -> bool {
        key == "untitled" || key.starts_with("untitled-")
    }

    /// Writes a recovery copy when the limiter says so.
    pub fn autosave(&mut self, doc: &Document, path: Option<&Path>, revision: u64, dirty: bool) {
        let Some(store) = &self.recovery else { return };
        let now = Instant::now();
        if revision != self.last_revision {
            self.limiter.undo_boundary(now);
            self.last_revision = revision;
        }
        if self.limiter.should_write(now, dirty) {
            // A failed recovery write must not disturb editing; it is retried at the next
            // boundary.
            if store.write(&self.key(path), doc).is_ok() {
                self.limiter.written(now);
            }
        }
    }

    /// The document was saved or discarded: its recovery copy goes.
    pub fn saved(&mut self, path: Option<&Path>) {
        self.limiter.saved();
        if let Some(store) = &self.recovery {
            let _ = store.discard(&self.key(path));
        }
    }
}

/// Adds `path` to the front of the recent list.
pub fn push_recent(recent: &mut Vec<PathBuf>, path: &Path) {
    recent.retain(|p| p != path);
    recent.insert(0, path.to_path_buf());
    recent.truncate(MAX_RECENT);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::project::write_project;

    #[test]
    fn recent_list_is_most_recent_first_without_duplicates() {
        let mut r = Vec::new();
        for p in ["a", "b", "a", "c"] {
            push_recent(&mut r, Path::new(p));
        }
        assert_eq!(
            r,
            vec![PathBuf::from("c"), PathBuf::from("a"), PathBuf::from("b")]
        );
        for i in 0..20 {
            push_recent(&mut r, Path::new(&format!("f{i}")));
        }
        assert_eq!(r.len(), MAX_RECENT);
    }

    #[test]
    fn project_and_bare_document_and_svg_open() {
        let dir = std::env::temp_dir().join(format!("conica-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let doc = super::super::default_document();
        let p = dir.join("a.conica.json");
        write_project(&p, &doc).expect("write");
        assert_eq!(open_file(&p).expect("open"), (doc.clone(), true));
        let bare = dir.join("bare.json");
        std::fs::write(&bare, super::super::DEFAULT_DOCUMENT).expect("write");
        assert_eq!(open_file(&bare).expect("open bare"), (doc.clone(), true));
        let svg = dir.join("a.svg");
        export_svg_file(&svg, &doc).expect("export");
        let (imported, project) = open_file(&svg).expect("import");
        assert!(!project);
        assert_eq!(imported.curves.len(), doc.curves.len());
        let bad = dir.join("bad.json");
        std::fs::write(&bad, "{ nope").expect("write");
        assert!(open_file(&bad).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}

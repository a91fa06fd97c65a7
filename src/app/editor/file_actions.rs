//! The editor's file actions: New / Open / Save / Save As / Import / Export, the glyph picker's
//! choice, the dialogs and prompts, dropped files, the close request and recovery copies.

use std::path::PathBuf;

use super::commands::Command;
use super::theme::Palette;
use super::{EditorApp, default_document, files, glyph_picker};
use crate::app::document::Document;
use crate::render::Camera;

impl EditorApp {
    /// Replaces the document (New/Open): a fresh history, the view fitted.
    pub fn load_document(&mut self, doc: Document, path: Option<PathBuf>) {
        let settings = self.settings.clone();
        let has = self.has_renderer;
        let mut files = std::mem::take(&mut self.files);
        files.saved(self.document.path.as_deref());
        let gpu = self.gpu_status.take();
        let clipboard = std::mem::take(&mut self.clipboard);
        let clipboard_text = self.clipboard_text.take();
        *self = EditorApp::new(doc, path);
        self.clipboard = clipboard;
        self.clipboard_text = clipboard_text;
        self.settings = settings;
        self.has_renderer = has;
        self.gpu_status = gpu;
        self.files = files;
        if let Some(p) = &self.document.path {
            files::push_recent(&mut self.settings.recent, p);
        }
    }

    /// Runs an action that replaces the document, asking first when there are unsaved changes.
    pub fn request(&mut self, action: files::Discarding) {
        if self.document.history().is_dirty() && !self.document.doc().curves.is_empty() {
            self.files.confirm = Some(action);
        } else {
            self.perform(action);
        }
    }

    pub(super) fn perform(&mut self, action: files::Discarding) {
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
                    self.document.history_mut().force_dirty();
                    // Loading discarded the previous document's copy (which may have been this
                    // one): write the recovered document's copy again at once.
                    if let Some(store) = &self.files.recovery {
                        let key = self.files.key(self.document.path.as_deref());
                        match store.write(&key, self.document.doc()) {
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
                    // The title names the file (saving still asks for a project file).
                    self.document.source_name =
                        p.file_name().map(|n| n.to_string_lossy().into_owned());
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
                            index: self.document.doc().curves.len(),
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
        match self.document.path.clone() {
            Some(p) => self.save_to(&p),
            None => {
                self.open_dialog(files::Purpose::SaveAs);
                false
            }
        }
    }

    /// Writes the project to `p` and makes it the document's path.
    pub fn save_to(&mut self, p: &std::path::Path) -> bool {
        let mut doc = self.document.doc().clone();
        doc.view.center = [self.view.camera.centre.x, self.view.camera.centre.y];
        doc.view.zoom = self.view.camera.zoom;
        match crate::app::project::write_project(p, &doc) {
            Ok(()) => {
                self.files.saved(self.document.path.as_deref());
                self.document.path = Some(p.to_path_buf());
                self.document.history_mut().mark_saved();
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
        // The document's folder; for an untitled one the folder of the last file chosen, else
        // of the most recent file, and only then the current directory.
        let folder_of = |p: &std::path::Path| {
            p.parent()
                .filter(|d| !d.as_os_str().is_empty())
                .map(PathBuf::from)
        };
        let dir = self
            .document
            .path
            .as_deref()
            .and_then(folder_of)
            .or_else(|| self.files.start_dir.clone())
            .or_else(|| self.settings.recent.first().and_then(|p| folder_of(p)))
            .or_else(|| std::env::current_dir().ok())
            .unwrap_or_else(|| PathBuf::from("."));
        let stem = self
            .document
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
        let doc = self.document.doc();
        let item = self
            .selection
            .focus
            .and_then(|i| doc.curves.get(i))
            .or_else(|| doc.curves.iter().find(|c| c.visible))
            .ok_or(files::FilesError::NoCurve)?;
        let p = crate::geom::aal::affine_arc_length_polyline(
            &item.curve,
            &crate::app::layers::aal_params(&doc.polyline),
        );
        let text = crate::app::curvature_csv::curvature_csv(&item.curve, 1000, p.as_ref().ok());
        Ok(crate::app::fileio::atomic_write(path, text.as_bytes())?)
    }

    /// Renders the canvas's current scene and view offscreen (the same pipelines) into a PNG
    /// of the canvas's size, written atomically.
    pub fn export_png(&self, path: &std::path::Path) -> Result<(), files::FilesError> {
        let size = self
            .view
            .last
            .map(|x| x.rect.size())
            .unwrap_or(egui::vec2(1280.0, 800.0));
        let (w, h) = (
            size.x.round().max(1.0) as u32,
            size.y.round().max(1.0) as u32,
        );
        let mut r = crate::render::OffscreenRenderer::new()?;
        let bg = Palette::of(self.settings.theme).background;
        let cam = Camera::new(self.view.centre(), self.view.zoom());
        let img = r.render(&self.drawn.scene, &cam, w, h, bg)?;
        let bytes = crate::render::encode_png(&img)?;
        Ok(crate::app::fileio::atomic_write(path, &bytes)?)
    }

    /// Acts on a file chosen in a dialog.
    fn dialog_chosen(&mut self, purpose: files::Purpose, p: PathBuf) {
        if let Some(d) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
            self.files.start_dir = Some(d.to_path_buf());
        }
        match purpose {
            files::Purpose::Open => self.request(files::Discarding::Open(p)),
            files::Purpose::SaveAs => {
                self.save_to(&p);
            }
            files::Purpose::ExportSvg => match files::export_svg_file(&p, self.document.doc()) {
                Ok(()) => self.status = Some(format!("exported {}", p.display())),
                Err(e) => self.status = Some(format!("cannot export: {e}")),
            },
            files::Purpose::ImportSvg => self.import_svg(&p),
            files::Purpose::ExportSvgLayers => {
                let pal = Palette::of(self.settings.theme);
                match files::export_svg_layers_file(&p, self.document.doc(), &pal) {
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
                        index: self.document.doc().curves.len(),
                        items: d.curves,
                    },
                    "Add glyphs",
                );
                self.status = Some(format!("added {n} contour(s) of {}", names.join(", ")));
            }
            Ok(d) => {
                let path = font.path().to_path_buf();
                self.load_document(d, None);
                self.document.source_name = path
                    .file_name()
                    .map(|n| format!("{} ({})", n.to_string_lossy(), names.join(", ")));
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
    pub(super) fn file_ui(&mut self, ctx: &egui::Context) {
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
            && self.document.history().is_dirty()
            && !self.document.doc().curves.is_empty()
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
                    self.files.saved(self.document.path.as_deref());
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
            self.document.doc(),
            self.document.path.as_deref(),
            self.document.history().revision(),
            self.document.history().is_dirty(),
        );
    }
}

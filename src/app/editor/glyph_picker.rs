//! File → Open on a font (.otf, .ttf, .ufo): a window that lists the font's glyphs, filtered by a
//! search (name, a typed character or U+XXXX), with several glyphs selectable; opening lays them
//! out side by side (font units, y up), each contour one path curve.

use crate::app::font::{FontFile, search_glyphs};

/// The picker's state while its window is open.
#[derive(Debug)]
pub struct GlyphPicker {
    /// The open font.
    pub font: FontFile,
    /// The search text.
    pub query: String,
    /// Selected glyphs (indices into the font's list), in the order they were picked.
    pub selected: Vec<usize>,
}

/// What the user chose.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PickerAction {
    /// Open the selected glyphs as a new document.
    Open(Vec<String>),
    /// Add the selected glyphs' contours to the document.
    Add(Vec<String>),
    /// Close without opening.
    Cancel,
}

/// Most rows listed at once (the search narrows the rest).
const MAX_ROWS: usize = 400;

impl GlyphPicker {
    /// A picker on an open font.
    pub fn new(font: FontFile) -> Self {
        Self {
            font,
            query: String::new(),
            selected: Vec::new(),
        }
    }

    fn names(&self) -> Vec<String> {
        self.selected
            .iter()
            .map(|&i| self.font.glyphs()[i].name.clone())
            .collect()
    }

    /// Shows the window; returns the user's choice when there is one. Enter opens the first
    /// match when nothing is selected, Escape cancels.
    pub fn show(&mut self, ctx: &egui::Context) -> Option<PickerAction> {
        let mut action = None;
        let title = format!(
            "Open glyphs — {}",
            self.font
                .path()
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default()
        );
        egui::Window::new(title)
            .id(egui::Id::unique("conica-glyph-picker"))
            .collapsible(false)
            .default_width(360.0)
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    ui.label("Search:");
                    let r = ui.add(
                        egui::TextEdit::singleline(&mut self.query)
                            .hint_text("name, character or U+0041")
                            .id(egui::Id::unique("conica-glyph-search")),
                    );
                    if !r.has_focus() && self.query.is_empty() && self.selected.is_empty() {
                        r.request_focus();
                    }
                });
                let matches = search_glyphs(&self.font, &self.query);
                ui.label(format!(
                    "{} of {} glyphs; {} selected",
                    matches.len(),
                    self.font.glyphs().len(),
                    self.selected.len()
                ));
                egui::ScrollArea::vertical()
                    .max_height(320.0)
                    .show(ui, |ui| {
                        for &i in matches.iter().take(MAX_ROWS) {
                            let g = &self.font.glyphs()[i];
                            // Printable ASCII as itself, the rest as code points (the UI font need
                            // not have the glyph).
                            let chars: Vec<String> = g
                                .chars
                                .iter()
                                .take(3)
                                .map(|c| {
                                    if c.is_ascii_graphic() {
                                        c.to_string()
                                    } else {
                                        format!("U+{:04X}", u32::from(*c))
                                    }
                                })
                                .collect();
                            let chars = chars.join(" ");
                            let mut on = self.selected.contains(&i);
                            if ui
                                .checkbox(&mut on, format!("{}  {chars}", g.name))
                                .changed()
                            {
                                if on {
                                    self.selected.push(i);
                                } else {
                                    self.selected.retain(|&k| k != i);
                                }
                            }
                        }
                        if matches.len() > MAX_ROWS {
                            ui.weak(format!(
                                "… {} more: narrow the search",
                                matches.len() - MAX_ROWS
                            ));
                        }
                    });
                ui.separator();
                let enter = ui.input(|i| i.key_pressed(egui::Key::Enter));
                if enter
                    && self.selected.is_empty()
                    && let Some(&first) = matches.first()
                {
                    self.selected.push(first);
                }
                ui.horizontal(|ui| {
                    let any = !self.selected.is_empty();
                    if ui.add_enabled(any, egui::Button::new("Open")).clicked() || (enter && any) {
                        action = Some(PickerAction::Open(self.names()));
                    }
                    if ui
                        .add_enabled(any, egui::Button::new("Add to document"))
                        .clicked()
                    {
                        action = Some(PickerAction::Add(self.names()));
                    }
                    if ui.button("Cancel").clicked()
                        || ui.input(|i| i.key_pressed(egui::Key::Escape))
                    {
                        action = Some(PickerAction::Cancel);
                    }
                });
            });
        action
    }
}

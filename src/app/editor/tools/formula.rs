//! The formula-curve dialog: `x(t); y(t)` and a range, parsed as the user types; a syntax error is
//! shown inline with a caret under its column.

use crate::app::document::CurveItem;
use crate::app::editor::commands::{Command, EditKind};
use crate::geom::formula::{FormulaCurve, FormulaError, FormulaPart};

use super::Edit;

/// The dialog's state.
#[derive(Debug, Clone, PartialEq)]
pub struct FormulaDialog {
    /// Whether the window is open.
    pub open: bool,
    /// The `X(t); Y(t)` text.
    pub formula: String,
    /// The range text `A, B`.
    pub range: String,
}

impl Default for FormulaDialog {
    fn default() -> Self {
        FormulaDialog {
            open: false,
            formula: "t*cos(t); t*sin(t)".into(),
            range: "pi/6, 4*pi".into(),
        }
    }
}

/// A parse result with the caret line for a syntax error.
#[derive(Debug, Clone, PartialEq)]
pub struct FormulaCheck {
    /// The curve, if the texts are valid.
    pub curve: Option<FormulaCurve>,
    /// The error message (names the column).
    pub message: Option<String>,
    /// Which text and the 0-based column of a syntax error.
    pub at: Option<(FormulaPart, usize)>,
}

impl FormulaDialog {
    /// Parses and validates the texts.
    pub fn check(&self) -> FormulaCheck {
        match FormulaCurve::parse(&self.formula, &self.range).and_then(|c| c.validate().map(|()| c))
        {
            Ok(c) => FormulaCheck {
                curve: Some(c),
                message: None,
                at: None,
            },
            Err(e) => {
                let at = match &e {
                    FormulaError::Syntax { part, error } => Some((*part, error.column)),
                    _ => None,
                };
                FormulaCheck {
                    curve: None,
                    message: Some(e.to_string()),
                    at,
                }
            }
        }
    }

    /// Shows the window; returns the edit when the user adds the curve.
    pub fn show(&mut self, ctx: &egui::Context, next_index: usize) -> Option<Edit> {
        if !self.open {
            return None;
        }
        let mut open = self.open;
        let mut out = None;
        let mut close = false;
        egui::Window::new("Formula curve")
            .open(&mut open)
            .resizable(false)
            .show(ctx, |ui| {
                let l1 = ui.label("x(t); y(t)");
                ui.add(
                    egui::TextEdit::singleline(&mut self.formula)
                        .font(egui::TextStyle::Monospace)
                        .desired_width(320.0),
                )
                .labelled_by(l1.id);
                let l2 = ui.label("Range a, b");
                ui.add(
                    egui::TextEdit::singleline(&mut self.range)
                        .font(egui::TextStyle::Monospace)
                        .desired_width(320.0),
                )
                .labelled_by(l2.id);
                let check = self.check();
                if let Some(msg) = &check.message {
                    if let Some((part, col)) = check.at {
                        let text = match part {
                            FormulaPart::Range => &self.range,
                            _ => &self.formula,
                        };
                        let caret = format!("{}\n{}^", text.trim_end(), " ".repeat(col));
                        ui.label(
                            egui::RichText::new(caret)
                                .monospace()
                                .color(ui.visuals().error_fg_color),
                        );
                    }
                    ui.label(egui::RichText::new(msg).color(ui.visuals().error_fg_color));
                }
                ui.horizontal(|ui| {
                    let ok = check.curve.is_some();
                    if ui.add_enabled(ok, egui::Button::new("Add curve")).clicked()
                        && let Some(c) = check.curve
                    {
                        out = Some(Edit {
                            command: Command::AddCurve {
                                index: next_index,
                                item: CurveItem {
                                    name: c.formula(),
                                    visible: true,
                                    nodes: Vec::new(),
                                    curve: c.into(),
                                },
                            },
                            kind: EditKind::Discrete,
                            label: "Add formula curve",
                        });
                        close = true;
                    }
                    if ui.button("Cancel").clicked() {
                        close = true;
                    }
                });
            });
        self.open = open && !close;
        out
    }
}

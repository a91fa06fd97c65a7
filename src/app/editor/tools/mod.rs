//! Canvas tools. Each tool turns pointer and key input into [`Edit`]s (commands with their edit
//! kind); it never touches the document itself.

pub mod bezier;
pub mod formula;
pub mod pen;
pub mod pencil;
pub mod select;

use glam::DVec2;

use super::commands::{Command, EditKind};
use super::derived::DerivedCache;
use crate::app::document::Document;

/// Which tool is active.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum ToolKind {
    /// Select, drag, nudge, delete.
    #[default]
    Select,
    /// Bézier by control points.
    Bezier,
    /// Cubic paths.
    Pen,
    /// Freehand strokes fitted to curves.
    Pencil,
}

impl ToolKind {
    /// Label with shortcut.
    pub fn label(self) -> &'static str {
        match self {
            ToolKind::Select => "Select (V)",
            ToolKind::Bezier => "Bézier (B)",
            ToolKind::Pen => "Pen (P)",
            ToolKind::Pencil => "Pencil (D)",
        }
    }
}

/// A document change a tool asks for.
#[derive(Debug, Clone, PartialEq)]
pub struct Edit {
    /// The command.
    pub command: Command,
    /// Discrete or part of a gesture.
    pub kind: EditKind,
    /// Undo label.
    pub label: &'static str,
}

/// The selection: a curve and some of its control points.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Selection {
    /// The selected curve.
    pub curve: Option<usize>,
    /// Selected control point indices of that curve.
    pub points: Vec<usize>,
}

/// Screen ↔ document transform of the canvas (egui points; y up in the document).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewXf {
    /// The canvas rectangle.
    pub rect: egui::Rect,
    /// Document point at the rectangle's centre.
    pub centre: DVec2,
    /// Points per document unit.
    pub zoom: f64,
}

impl ViewXf {
    /// The document point under a screen position.
    pub fn pos_in_doc(&self, p: egui::Pos2) -> DVec2 {
        let c = self.rect.center();
        DVec2::new(
            self.centre.x + f64::from(p.x - c.x) / self.zoom,
            self.centre.y - f64::from(p.y - c.y) / self.zoom,
        )
    }

    /// The screen position of a document point in f64 (exact far outside the canvas, where the
    /// f32 of [`Self::pos_on_screen`] is not).
    pub fn pos_on_screen_f64(&self, d: DVec2) -> DVec2 {
        let c = self.rect.center();
        DVec2::new(
            f64::from(c.x) + (d.x - self.centre.x) * self.zoom,
            f64::from(c.y) - (d.y - self.centre.y) * self.zoom,
        )
    }

    /// The screen position of a document point.
    pub fn pos_on_screen(&self, d: DVec2) -> egui::Pos2 {
        let c = self.rect.center();
        egui::pos2(
            c.x + ((d.x - self.centre.x) * self.zoom) as f32,
            c.y - ((d.y - self.centre.y) * self.zoom) as f32,
        )
    }
}

/// What a tool sees in one frame.
#[derive(Debug)]
pub struct ToolCx<'a> {
    /// The document (read only).
    pub doc: &'a Document,
    /// Derived geometry (hit tests on flattened curves).
    pub cache: &'a DerivedCache,
    /// The transform.
    pub xf: ViewXf,
    /// The canvas response.
    pub response: &'a egui::Response,
    /// The selection (tools may change it).
    pub selection: &'a mut Selection,
    /// Edits produced.
    pub edits: Vec<Edit>,
    /// A fresh gesture key source.
    pub next_gesture: &'a mut u64,
    /// Set when the current gesture ended (the history closes it).
    pub gesture_ended: bool,
}

impl ToolCx<'_> {
    /// A new gesture key.
    pub fn new_gesture(&mut self) -> u64 {
        *self.next_gesture += 1;
        *self.next_gesture
    }

    /// Adds `curve` as a new, visible, selected curve named "`name` N" (one undo step labelled
    /// `label`); returns its index.
    pub fn add_curve(
        &mut self,
        name: &str,
        curve: crate::geom::AnyCurve,
        label: &'static str,
    ) -> usize {
        let index = self.doc.curves.len();
        self.edits.push(Edit {
            command: Command::AddCurve {
                index,
                item: crate::app::document::CurveItem {
                    name: format!("{name} {}", index + 1),
                    visible: true,
                    curve,
                },
            },
            kind: EditKind::Discrete,
            label,
        });
        self.selection.curve = Some(index);
        self.selection.points.clear();
        index
    }
}

/// Distance in screen points from `p` to the polyline `pts` (document units; non-finite points
/// split it), in f64 (exact at any zoom).
pub fn screen_dist_to_polyline(xf: &ViewXf, p: egui::Pos2, pts: &[DVec2]) -> f32 {
    let q = DVec2::new(f64::from(p.x), f64::from(p.y));
    let mut best = f64::INFINITY;
    let on = |d: DVec2| xf.pos_on_screen_f64(d);
    for w in pts
        .windows(2)
        .filter(|w| w[0].is_finite() && w[1].is_finite())
    {
        best = best.min(crate::render::flatten::dist_to_segment(
            q,
            on(w[0]),
            on(w[1]),
        ));
    }
    if pts.len() == 1 {
        best = (on(pts[0]) - q).length();
    }
    best as f32
}

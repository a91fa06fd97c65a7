//! Canvas tools. Each tool ([`Tool`]) turns pointer and key input into [`Edit`]s (commands with
//! their edit kind), draws its overlay (a preview, a rubber band) and picks the pointer's cursor;
//! it never touches the document itself. One file per tool; [`Tools`] holds them all and knows
//! which is active.

pub mod bezier;
pub mod formula;
pub mod pen;
pub mod pencil;
pub mod select;
pub mod transform_box;

use glam::DVec2;

use super::commands::{Command, EditKind};
use super::derived::DerivedCache;
use super::scene::SceneExtras;
pub use super::selection::Selection;
pub use super::view::ViewXf;
use crate::app::document::Document;

/// One canvas tool.
pub trait Tool {
    /// Which tool this is.
    fn kind(&self) -> ToolKind;

    /// Turns this frame's canvas input into edits (in `cx.edits`) and selection changes.
    fn input(&mut self, cx: &mut ToolCx<'_>, ui: &egui::Ui);

    /// What the tool draws over the document this frame (a preview, a rubber band).
    fn overlay(&self, _extras: &mut SceneExtras) {}

    /// The pointer's cursor over the canvas at `pointer` (screen).
    fn cursor(&self, _cx: &ToolCx<'_>, _pointer: egui::Pos2) -> egui::CursorIcon {
        egui::CursorIcon::Crosshair
    }

    /// Drops unfinished work (another tool was chosen).
    fn reset(&mut self) {}
}

/// Every tool's state and the active one.
#[derive(Debug, Default)]
pub struct Tools {
    /// The active tool.
    pub active: ToolKind,
    /// Select tool state.
    pub select: select::SelectTool,
    /// Bézier tool state.
    pub bezier: bezier::BezierTool,
    /// Pen tool state.
    pub pen: pen::PenTool,
    /// Pencil tool state.
    pub pencil: pencil::PencilTool,
    /// The formula dialog (not a canvas tool: it adds a curve from its text).
    pub formula: formula::FormulaDialog,
}

impl Tools {
    /// The active tool.
    pub fn current(&self) -> &dyn Tool {
        match self.active {
            ToolKind::Select => &self.select,
            ToolKind::Bezier => &self.bezier,
            ToolKind::Pen => &self.pen,
            ToolKind::Pencil => &self.pencil,
        }
    }

    /// The active tool, to give it input.
    pub fn current_mut(&mut self) -> &mut dyn Tool {
        match self.active {
            ToolKind::Select => &mut self.select,
            ToolKind::Bezier => &mut self.bezier,
            ToolKind::Pen => &mut self.pen,
            ToolKind::Pencil => &mut self.pencil,
        }
    }

    /// Switches the tool; the one left drops its unfinished work.
    pub fn set(&mut self, t: ToolKind) {
        if t != self.active {
            self.current_mut().reset();
            self.active = t;
        }
    }
}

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
    /// The osculating-conic marker (curve, position) when it is shown.
    pub osculating_marker: Option<(usize, DVec2)>,
    /// Whether dragged points snap to the grid and to points.
    pub snap: bool,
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
                    nodes: Vec::new(),
                    curve,
                },
            },
            kind: EditKind::Discrete,
            label,
        });
        self.selection.select_curve(index, false);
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

//! The Bézier tool: each click adds a control point; Enter or a double-click finishes the curve
//! (at least two points), Escape cancels.

use glam::DVec2;

use super::{Tool, ToolCx, ToolKind};
use crate::app::editor::scene::SceneExtras;
use crate::geom::Bezier;
use crate::geom::bezier::MAX_DEGREE;

/// Points placed so far.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BezierTool {
    /// The control points clicked so far.
    pub points: Vec<DVec2>,
}

impl BezierTool {
    /// The curve the clicks so far describe (`None` below two points).
    pub fn curve(&self) -> Option<Bezier> {
        (self.points.len() >= 2)
            .then(|| Bezier::new(self.points.clone()).ok())
            .flatten()
    }

    /// Handles one frame of input.
    fn handle(&mut self, cx: &mut ToolCx<'_>, ui: &egui::Ui) {
        let r = cx.response;
        let typing = ui.ctx().egui_wants_keyboard_input();
        let (enter, escape) = ui.input(|i| {
            (
                i.key_pressed(egui::Key::Enter) && !typing,
                i.key_pressed(egui::Key::Escape) && !typing,
            )
        });
        if r.double_clicked() || enter {
            self.finish(cx);
            return;
        }
        if escape {
            self.points.clear();
            return;
        }
        if r.clicked()
            && let Some(p) = r.interact_pointer_pos()
            && self.points.len() <= MAX_DEGREE
        {
            self.points.push(cx.xf.pos_in_doc(p));
        }
    }

    /// Adds the curve to the document (if it has two points) and starts afresh.
    pub fn finish(&mut self, cx: &mut ToolCx<'_>) {
        if let Some(b) = self.curve() {
            cx.add_curve("Bézier", b.into(), "Add Bézier curve");
        }
        self.points.clear();
    }
}

impl Tool for BezierTool {
    fn kind(&self) -> ToolKind {
        ToolKind::Bezier
    }

    fn input(&mut self, cx: &mut ToolCx<'_>, ui: &egui::Ui) {
        self.handle(cx, ui);
    }

    fn overlay(&self, ex: &mut SceneExtras) {
        ex.preview_line = self.points.clone();
        ex.preview_points = self.points.clone();
    }

    fn reset(&mut self) {
        self.points.clear();
    }
}

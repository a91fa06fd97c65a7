//! The pen tool for cubic paths, as in Inkscape or Glyphs: a click places a corner point, a
//! click-drag places a smooth point whose outgoing handle follows the pointer and whose incoming
//! handle is its mirror image. Enter or a double-click finishes (at least two points), Escape
//! cancels.
//!
//! Segment i between nodes p and q is the cubic (p, h⁺_p, h⁻_q, q); a corner's handle on that
//! side is one third of the way along the chord (so a path of corners is a polyline with
//! uniform speed on each segment).

use glam::DVec2;

use super::{Tool, ToolCx, ToolKind};
use crate::app::editor::scene::SceneExtras;
use crate::geom::Bezier;
use crate::geom::path::Path;

/// One node: the anchor and, for a smooth node, its outgoing handle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PenNode {
    /// The anchor.
    pub pos: DVec2,
    /// Outgoing handle of a smooth node (the incoming one is 2·pos − out).
    pub out: Option<DVec2>,
}

/// The nodes placed so far.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PenTool {
    /// Nodes.
    pub nodes: Vec<PenNode>,
    dragging: bool,
}

/// The cubic segments through `nodes` (see the module doc).
pub fn pen_segments(nodes: &[PenNode]) -> Vec<Bezier> {
    nodes
        .windows(2)
        .filter_map(|w| {
            let (p, q) = (w[0], w[1]);
            let chord = q.pos - p.pos;
            let c1 = p.out.unwrap_or(p.pos + chord / 3.0);
            let c2 = q
                .out
                .map(|o| 2.0 * q.pos - o)
                .unwrap_or(q.pos - chord / 3.0);
            Bezier::new(vec![p.pos, c1, c2, q.pos]).ok()
        })
        .collect()
}

impl PenTool {
    /// The path the nodes so far describe (`None` below two nodes).
    pub fn path(&self) -> Option<Path> {
        if self.nodes.len() < 2 {
            return None;
        }
        Path::from_beziers(pen_segments(&self.nodes), false).ok()
    }

    /// Preview polyline: control polygon of the segments so far.
    pub fn preview(&self) -> (Vec<DVec2>, Vec<DVec2>) {
        let mut line = Vec::new();
        for s in pen_segments(&self.nodes) {
            let n = 24;
            for k in 0..=n {
                line.push(s.eval(k as f64 / n as f64));
            }
        }
        let mut pts: Vec<DVec2> = self.nodes.iter().map(|n| n.pos).collect();
        for n in &self.nodes {
            if let Some(o) = n.out {
                pts.push(o);
                pts.push(2.0 * n.pos - o);
            }
        }
        (line, pts)
    }

    /// Handles one frame of input.
    fn handle(&mut self, cx: &mut ToolCx<'_>, ui: &egui::Ui) {
        let r = cx.response;
        let typing = ui.ctx().egui_wants_keyboard_input();
        let (enter, escape, origin, pointer) = ui.input(|i| {
            (
                i.key_pressed(egui::Key::Enter) && !typing,
                i.key_pressed(egui::Key::Escape) && !typing,
                i.pointer.press_origin(),
                i.pointer.interact_pos(),
            )
        });
        if r.double_clicked() || enter {
            self.finish(cx);
            return;
        }
        if escape {
            self.nodes.clear();
            self.dragging = false;
            return;
        }
        if r.drag_started_by(egui::PointerButton::Primary)
            && let Some(p0) = origin
        {
            let pos = cx.xf.pos_in_doc(p0);
            self.nodes.push(PenNode {
                pos,
                out: Some(pos),
            });
            self.dragging = true;
        }
        if self.dragging
            && r.dragged_by(egui::PointerButton::Primary)
            && let (Some(p), Some(last)) = (pointer, self.nodes.last_mut())
        {
            last.out = Some(cx.xf.pos_in_doc(p));
        }
        if self.dragging && r.drag_stopped_by(egui::PointerButton::Primary) {
            self.dragging = false;
            if let (Some(p), Some(last)) = (pointer, self.nodes.last_mut()) {
                last.out = Some(cx.xf.pos_in_doc(p));
                // A drag that ends on its anchor is a corner.
                if last.out == Some(last.pos) {
                    last.out = None;
                }
            }
        }
        if r.clicked()
            && let Some(p) = r.interact_pointer_pos()
        {
            self.nodes.push(PenNode {
                pos: cx.xf.pos_in_doc(p),
                out: None,
            });
        }
    }

    /// Adds the path to the document (if it has two nodes) and starts afresh.
    pub fn finish(&mut self, cx: &mut ToolCx<'_>) {
        if let Some(path) = self.path() {
            cx.add_curve("Path", path.into(), "Add path");
        }
        self.nodes.clear();
        self.dragging = false;
    }
}

impl Tool for PenTool {
    fn kind(&self) -> ToolKind {
        ToolKind::Pen
    }

    fn input(&mut self, cx: &mut ToolCx<'_>, ui: &egui::Ui) {
        self.handle(cx, ui);
    }

    fn overlay(&self, ex: &mut SceneExtras) {
        let (l, p) = self.preview();
        ex.preview_line = l;
        ex.preview_points = p;
    }

    fn reset(&mut self) {
        self.nodes.clear();
        self.dragging = false;
    }
}

//! The editor's commands on the selection and the document, in one table ([`Action`]): the Edit
//! menu lists them with their shortcuts, the keyboard runs them through the same table, and the
//! canvas's context menu offers those that apply. Each one that changes the document is one
//! undo step.

use egui::{Key, KeyboardShortcut, Modifiers};

use super::EditorApp;
use super::commands::Command;
use super::nodes::{NodeKind, Role, Topology, set_kind_commands};
use crate::geom::AnyCurve;
use crate::geom::affine_map::Flip;

/// One command of the Edit menu.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Undo the last step.
    Undo,
    /// Redo the last undone step.
    Redo,
    /// Select every visible curve.
    SelectAll,
    /// Select nothing.
    Deselect,
    /// Delete the selected points (Bézier curves) or the selected curves.
    Delete,
    /// Make the selected path nodes corners.
    NodeCorner,
    /// Make the selected path nodes smooth.
    NodeSmooth,
    /// Make the selected path nodes symmetric.
    NodeSymmetric,
    /// Snapping to the grid and to points on or off.
    ToggleSnap,
    /// Copy the selected curves to the clipboard as SVG path data.
    Copy,
    /// Copy, then delete the selected curves.
    Cut,
    /// Paste curves from the system clipboard (Ctrl+V through egui's Paste event; the menus
    /// read it themselves).
    Paste,
    /// Copies of the selected curves one paste step away.
    Duplicate,
    /// Split the selected curves at every corner.
    SplitAtCorners,
    /// Split a path at the selected node.
    SplitAtNode,
    /// Join two selected paths at their nearest ends, or close one.
    Join,
    /// Reverse the direction of the selected curves.
    Reverse,
    /// Insert a node in the segment after each selected node.
    InsertNode,
    /// The segment after each selected node becomes a cubic.
    SegmentToCurve,
    /// The segment after each selected node becomes a line.
    SegmentToLine,
    /// Rotate the selection by 90° counter-clockwise.
    Rotate90,
    /// Rotate the selection by 90° clockwise.
    RotateMinus90,
    /// Flip the selection left-right.
    FlipHorizontal,
    /// Flip the selection up-down.
    FlipVertical,
    /// The transform window (translation, angle, scale, 2×2 matrix).
    Transform,
}

impl Action {
    /// Every action, in Edit-menu order.
    pub const ALL: [Action; 25] = [
        Action::Undo,
        Action::Redo,
        Action::Copy,
        Action::Cut,
        Action::Paste,
        Action::Duplicate,
        Action::SelectAll,
        Action::Deselect,
        Action::Delete,
        Action::NodeCorner,
        Action::NodeSmooth,
        Action::NodeSymmetric,
        Action::InsertNode,
        Action::SegmentToCurve,
        Action::SegmentToLine,
        Action::SplitAtCorners,
        Action::SplitAtNode,
        Action::Join,
        Action::Reverse,
        Action::Rotate90,
        Action::RotateMinus90,
        Action::FlipHorizontal,
        Action::FlipVertical,
        Action::Transform,
        Action::ToggleSnap,
    ];

    /// The node-type actions.
    pub const NODES: [Action; 3] = [
        Action::NodeCorner,
        Action::NodeSmooth,
        Action::NodeSymmetric,
    ];

    /// The menu label.
    pub fn label(self) -> &'static str {
        match self {
            Action::Undo => "Undo",
            Action::Redo => "Redo",
            Action::SelectAll => "Select all",
            Action::Deselect => "Deselect",
            Action::Delete => "Delete",
            Action::NodeCorner => "Node: corner",
            Action::NodeSmooth => "Node: smooth",
            Action::NodeSymmetric => "Node: symmetric",
            Action::ToggleSnap => "Snap to grid and points",
            Action::Copy => "Copy",
            Action::Cut => "Cut",
            Action::Paste => "Paste",
            Action::Duplicate => "Duplicate",
            Action::SplitAtCorners => "Split at corners",
            Action::SplitAtNode => "Split at node",
            Action::Join => "Join / close paths",
            Action::Reverse => "Reverse direction",
            Action::InsertNode => "Insert node",
            Action::SegmentToCurve => "Segment to curve",
            Action::SegmentToLine => "Segment to line",
            Action::Rotate90 => "Rotate 90° left",
            Action::RotateMinus90 => "Rotate 90° right",
            Action::FlipHorizontal => "Flip horizontally",
            Action::FlipVertical => "Flip vertically",
            Action::Transform => "Transform…",
        }
    }

    /// The keyboard shortcut (also shown in the menu).
    pub fn shortcut(self) -> KeyboardShortcut {
        match self {
            Action::Undo => KeyboardShortcut::new(Modifiers::COMMAND, Key::Z),
            Action::Redo => KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z),
            Action::SelectAll => KeyboardShortcut::new(Modifiers::COMMAND, Key::A),
            Action::Deselect => KeyboardShortcut::new(Modifiers::NONE, Key::Escape),
            Action::Delete => KeyboardShortcut::new(Modifiers::NONE, Key::Delete),
            // Inkscape's keys.
            Action::NodeCorner => KeyboardShortcut::new(Modifiers::SHIFT, Key::C),
            Action::NodeSmooth => KeyboardShortcut::new(Modifiers::SHIFT, Key::S),
            Action::NodeSymmetric => KeyboardShortcut::new(Modifiers::SHIFT, Key::Y),
            Action::ToggleSnap => KeyboardShortcut::new(Modifiers::SHIFT, Key::G),
            Action::Copy => KeyboardShortcut::new(Modifiers::COMMAND, Key::C),
            Action::Cut => KeyboardShortcut::new(Modifiers::COMMAND, Key::X),
            Action::Paste => KeyboardShortcut::new(Modifiers::COMMAND, Key::V),
            Action::Duplicate => KeyboardShortcut::new(Modifiers::COMMAND, Key::D),
            Action::SplitAtCorners => {
                KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::K)
            }
            Action::SplitAtNode => KeyboardShortcut::new(Modifiers::SHIFT, Key::B),
            Action::Join => KeyboardShortcut::new(Modifiers::COMMAND, Key::J),
            Action::Reverse => KeyboardShortcut::new(Modifiers::SHIFT, Key::R),
            Action::InsertNode => KeyboardShortcut::new(Modifiers::NONE, Key::Insert),
            Action::SegmentToCurve => KeyboardShortcut::new(Modifiers::SHIFT, Key::U),
            Action::SegmentToLine => KeyboardShortcut::new(Modifiers::SHIFT, Key::L),
            Action::Rotate90 => KeyboardShortcut::new(Modifiers::COMMAND, Key::OpenBracket),
            Action::RotateMinus90 => KeyboardShortcut::new(Modifiers::COMMAND, Key::CloseBracket),
            Action::FlipHorizontal => KeyboardShortcut::new(Modifiers::NONE, Key::H),
            Action::FlipVertical => KeyboardShortcut::new(Modifiers::SHIFT, Key::H),
            Action::Transform => {
                KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::M)
            }
        }
    }

    /// Whether the action can run now (greyed out in the menus otherwise).
    pub fn enabled(self, app: &EditorApp) -> bool {
        match self {
            Action::Undo => app.document.history().undo_len() > 0,
            Action::Redo => app.document.history().redo_len() > 0,
            Action::SelectAll => !app.document.doc().curves.is_empty(),
            Action::Deselect | Action::Delete => !app.selection.is_empty(),
            Action::NodeCorner | Action::NodeSmooth | Action::NodeSymmetric => {
                !app.selected_anchors().is_empty()
            }
            Action::ToggleSnap | Action::Transform => true,
            Action::Copy | Action::Cut | Action::Duplicate => !app.selection.is_empty(),
            // The system clipboard may hold text from another program.
            Action::Paste => true,
            Action::SplitAtCorners
            | Action::Join
            | Action::Reverse
            | Action::Rotate90
            | Action::RotateMinus90
            | Action::FlipHorizontal
            | Action::FlipVertical => !app.target_curves().is_empty(),
            Action::SplitAtNode
            | Action::InsertNode
            | Action::SegmentToCurve
            | Action::SegmentToLine => !app.selected_anchors().is_empty(),
        }
    }
}

impl EditorApp {
    /// Runs an action.
    pub fn run(&mut self, a: Action) {
        match a {
            Action::Undo => self.undo(),
            Action::Redo => self.redo(),
            Action::SelectAll => self.selection.select_all(self.document.doc()),
            Action::Deselect => self.selection.clear(),
            Action::Delete => self.delete_selection(),
            Action::NodeCorner => self.set_node_kind(NodeKind::Corner),
            Action::NodeSmooth => self.set_node_kind(NodeKind::Smooth),
            Action::NodeSymmetric => self.set_node_kind(NodeKind::Symmetric),
            Action::ToggleSnap => self.settings.snap = !self.settings.snap,
            Action::Copy => {
                if let Some(t) = self.copy_selection() {
                    self.pending_copy = Some(t);
                }
            }
            Action::Cut => {
                if let Some(t) = self.cut_selection() {
                    self.pending_copy = Some(t);
                }
            }
            Action::Paste => self.paste_from_clipboard(),
            Action::Duplicate => self.duplicate_selection(),
            Action::SplitAtCorners => self.split_at_corners(),
            Action::SplitAtNode => self.split_at_nodes(),
            Action::Join => self.join_selection(),
            Action::Reverse => self.reverse_selection(),
            Action::InsertNode => self.insert_nodes(),
            Action::SegmentToCurve => self.toggle_segment_kind(true),
            Action::SegmentToLine => self.toggle_segment_kind(false),
            Action::Rotate90 => self.rotate_selection(90.0),
            Action::RotateMinus90 => self.rotate_selection(-90.0),
            Action::FlipHorizontal => self.flip_selection(Flip::Horizontal),
            Action::FlipVertical => self.flip_selection(Flip::Vertical),
            Action::Transform => self.transform.open = true,
        }
    }

    /// The path anchors the selection names, by curve: its anchor points, the anchors of its
    /// handles, every anchor of a path selected whole.
    pub fn selected_anchors(&self) -> Vec<(usize, Vec<usize>)> {
        let doc = self.document.doc();
        let mut out = Vec::new();
        for ci in self.selection.touched() {
            let Some(AnyCurve::Path { path }) = doc.curves.get(ci).map(|it| &it.curve) else {
                continue;
            };
            let topo = Topology::of(path);
            let mut ks: Vec<usize> = if self.selection.has_curve(ci) {
                (0..topo.anchors.len()).collect()
            } else {
                self.selection
                    .points_of(ci)
                    .into_iter()
                    .filter_map(|i| match topo.role(i) {
                        Role::Anchor(k) | Role::Handle { anchor: k, .. } => Some(k),
                        Role::Free => None,
                    })
                    .collect()
            };
            ks.sort_unstable();
            ks.dedup();
            if !ks.is_empty() {
                out.push((ci, ks));
            }
        }
        out
    }

    /// Makes the selected path nodes `kind` (smooth and symmetric align their handles), one
    /// undo step; says so when no path node is selected.
    pub fn set_node_kind(&mut self, kind: NodeKind) {
        let doc = self.document.doc();
        let mut commands = Vec::new();
        for (ci, ks) in self.selected_anchors() {
            commands.extend(set_kind_commands(&doc.curves[ci], ci, &ks, kind));
        }
        if self.selected_anchors().is_empty() {
            self.status = Some("select nodes of a path (or a path) to set their type".into());
            return;
        }
        let label = match kind {
            NodeKind::Corner => "Node: corner",
            NodeKind::Smooth => "Node: smooth",
            NodeKind::Symmetric => "Node: symmetric",
        };
        self.apply_all(commands, label);
    }

    /// Deletes what is selected, as one undo step: the curves selected as a whole, and the
    /// selected points of Bézier curves (a Bézier left with fewer than two points goes); a
    /// curve kind whose points cannot be deleted says so in the status bar and stays.
    pub fn delete_selection(&mut self) {
        let doc = self.document.doc();
        let whole: Vec<usize> = self.selection.curves().collect();
        let mut remove: Vec<usize> = whole.clone();
        let mut commands = Vec::new();
        let mut refused: Vec<String> = Vec::new();
        for ci in self.selection.touched() {
            if whole.contains(&ci) {
                continue;
            }
            let Some(item) = doc.curves.get(ci) else {
                continue;
            };
            let pts = self.selection.points_of(ci);
            match &item.curve {
                AnyCurve::Bezier { bezier } => {
                    match super::tools::select::without_points(bezier, &pts) {
                        Some(nb) => commands.push(Command::SetCurve {
                            curve: ci,
                            before: item.curve.clone(),
                            after: nb.into(),
                        }),
                        None => remove.push(ci),
                    }
                }
                AnyCurve::Path { path } => {
                    // Nodes go with a refit of their neighbours; handles alone are not deleted.
                    let topo = super::nodes::Topology::of(path);
                    let mut ks: Vec<usize> =
                        pts.iter().filter_map(|&i| topo.anchor_of(i)).collect();
                    ks.sort_unstable();
                    ks.dedup();
                    if ks.is_empty() {
                        refused.push(format!(
                            "{}: select nodes (not handles) to delete them",
                            item.name
                        ));
                    } else if ks.len() >= super::path_edit_nodes(path) {
                        remove.push(ci);
                    } else {
                        match self.delete_path_nodes(ci, &ks) {
                            Ok((c, note)) => {
                                commands.push(c);
                                refused.push(note);
                            }
                            Err(e) => refused.push(format!("{}: {e}", item.name)),
                        }
                    }
                }
                _ => refused.push(format!(
                    "{}: deleting points of this curve kind is not supported (select the curve \
                     to delete it)",
                    item.name
                )),
            }
        }
        // Removals last, highest index first (the indices of the others stay valid).
        remove.sort_unstable();
        remove.dedup();
        for &ci in remove.iter().rev() {
            if let Some(item) = doc.curves.get(ci) {
                commands.push(Command::RemoveCurve {
                    index: ci,
                    item: item.clone(),
                });
            }
        }
        if commands.is_empty() {
            if let Some(r) = refused.into_iter().next() {
                self.status = Some(r);
            }
            return;
        }
        let label = if remove.is_empty() {
            "Delete points"
        } else {
            "Delete"
        };
        match self.document.apply_all(commands, label) {
            Ok(()) => {
                self.selection.clear();
                for &ci in remove.iter().rev() {
                    self.selection.curve_removed(ci);
                }
                self.clamp_selection();
                if let Some(r) = refused.into_iter().next() {
                    self.status = Some(r);
                }
            }
            Err(e) => self.status = Some(e.to_string()),
        }
    }

    /// The keyboard shortcuts of [`Action::ALL`] (not while a text field has the keyboard; Esc
    /// only with the select tool, whose drawing tools use it to cancel).
    pub(super) fn action_shortcuts(&mut self, ctx: &egui::Context) {
        // Single keys (tools, zoom, fit) wait while a text field has the focus and while a file
        // dialog or a confirmation is open: a path typed into the Open dialog while its list had
        // the focus switched tools behind it (found under Xvfb).
        let typing = ctx.egui_wants_keyboard_input()
            || self.files.dialog.is_some()
            || self.files.confirm.is_some();
        let select = self.tools.active == super::tools::ToolKind::Select;
        let popup_open = egui::Popup::is_any_open(ctx);
        let mut fired = Vec::new();
        // Longer chords first: `consume_shortcut` matches logically (Ctrl+Z would also take
        // Ctrl+Shift+Z).
        let mut order = Action::ALL.to_vec();
        order.sort_by_key(|a| std::cmp::Reverse(a.shortcut().modifiers.shift));
        ctx.input_mut(|i| {
            for a in order {
                let text_key = !matches!(a, Action::Undo | Action::Redo);
                if typing && text_key {
                    continue;
                }
                // Esc closes an open menu or popup first; with the drawing tools it cancels.
                if a == Action::Deselect && (!select || popup_open) {
                    continue;
                }
                let mut hit = i.consume_shortcut(&a.shortcut());
                if a == Action::Redo {
                    hit |= i.consume_key(Modifiers::COMMAND, Key::Y);
                }
                if a == Action::Delete {
                    hit |= i.consume_key(Modifiers::NONE, Key::Backspace);
                }
                if hit {
                    fired.push(a);
                }
            }
        });
        // The platform turns Ctrl+C / X / V into Copy, Cut and Paste(text) events (the key
        // events may come too): each runs once, and a paste takes the system clipboard's text.
        let (copy, cut, pasted) = if typing {
            (false, false, None)
        } else {
            ctx.input(|i| {
                let mut r = (false, false, None);
                for e in &i.events {
                    match e {
                        egui::Event::Copy => r.0 = true,
                        egui::Event::Cut => r.1 = true,
                        egui::Event::Paste(t) => r.2 = Some(t.clone()),
                        _ => {}
                    }
                }
                r
            })
        };
        if copy && !fired.contains(&Action::Copy) {
            fired.push(Action::Copy);
        }
        if cut && !fired.contains(&Action::Cut) {
            fired.push(Action::Cut);
        }
        if let Some(t) = pasted {
            fired.retain(|a| *a != Action::Paste);
            self.paste_text(&t);
        }
        for a in fired {
            self.run(a);
        }
    }
}

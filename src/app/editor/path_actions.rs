//! The editor's side of the clipboard (`app::clipboard`), the path operations
//! (`geom::path_edit`) and the affine transforms (`geom::affine_map`): each turns the selection
//! into commands applied as one undo step, or says in the status bar why it did nothing (the
//! document stays as it was).

use glam::{DAffine2, DMat2, DVec2};

use super::EditorApp;
use super::commands::Command;
use super::selection::Selection;
use crate::app::document::{CurveItem, Document};
use crate::geom::AnyCurve;
use crate::geom::affine_map::{self, Flip};
use crate::geom::path::{JointTolerances, Path};
use crate::geom::path_edit::{self, JoinMode, PathEnd};

/// The transform panel's entries (Object > Transform…).
#[derive(Debug, Clone, PartialEq)]
pub struct TransformPanel {
    /// Whether the window is open.
    pub open: bool,
    /// Translation (document units).
    pub dx: f64,
    /// Translation (document units).
    pub dy: f64,
    /// Rotation in degrees, counter-clockwise.
    pub angle: f64,
    /// Scale along x.
    pub sx: f64,
    /// Scale along y.
    pub sy: f64,
    /// A full 2×2 matrix [[a, b], [c, d]] (x ↦ (a x + b y, c x + d y) about the centre).
    pub m: [f64; 4],
}

impl Default for TransformPanel {
    fn default() -> Self {
        TransformPanel {
            open: false,
            dx: 0.0,
            dy: 0.0,
            angle: 90.0,
            sx: 1.0,
            sy: 1.0,
            m: [1.0, 0.0, 0.0, 1.0],
        }
    }
}

/// Where a Paste from a menu reads its text. egui hands over the system clipboard only with
/// Ctrl+V (an `Event::Paste`); the menus read it themselves.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum PasteSource {
    /// The system clipboard (through `arboard`).
    #[default]
    System,
    /// Fixed text, or the reason there is none (scripts and tests that must not depend on the
    /// machine's clipboard).
    Fixed(Result<String, String>),
}

impl PasteSource {
    /// The text to paste, or why there is none.
    pub fn read(&self) -> Result<String, String> {
        match self {
            PasteSource::System => read_system_clipboard(),
            PasteSource::Fixed(r) => r.clone(),
        }
    }
}

/// The system clipboard's text, or why it cannot be read (no clipboard: no display, as under a
/// test; no text on it).
pub fn read_system_clipboard() -> Result<String, String> {
    let mut cb =
        arboard::Clipboard::new().map_err(|e| format!("no system clipboard is available ({e})"))?;
    cb.get_text().map_err(|e| match e {
        arboard::Error::ContentNotAvailable => "the system clipboard holds no text".to_string(),
        e => format!("cannot read the system clipboard ({e})"),
    })
}

/// The 2×2 matrix `[[a, b], [c, d]]` (rows).
pub fn matrix(m: [f64; 4]) -> DMat2 {
    DMat2::from_cols(DVec2::new(m[0], m[2]), DVec2::new(m[1], m[3]))
}

/// The curves of `doc` the path operations and transforms act on ([`EditorApp::target_curves`]).
pub fn target_curves(doc: &Document, sel: &Selection) -> Vec<usize> {
    let t = sel.touched();
    if !t.is_empty() {
        return t;
    }
    sel.focus
        .filter(|&f| f < doc.curves.len())
        .into_iter()
        .collect()
}

impl EditorApp {
    /// The curves the path operations and transforms act on: those with anything selected, else
    /// the curve in focus.
    pub fn target_curves(&self) -> Vec<usize> {
        target_curves(self.document.doc(), &self.selection)
    }

    fn items_of(&self, curves: &[usize]) -> Vec<CurveItem> {
        let doc = self.document.doc();
        curves
            .iter()
            .filter_map(|&c| doc.curves.get(c).cloned())
            .collect()
    }

    /// Copy: the selected curves as SVG path data text (returned for the system clipboard and
    /// kept in [`EditorApp::clipboard_text`]); `None` with a status message when nothing is
    /// selected or a curve does not export.
    pub fn copy_selection(&mut self) -> Option<String> {
        let items = self.items_of(&self.selection.touched());
        match self.clipboard.copy(&items) {
            Ok(text) => {
                self.status = Some(format!("copied {} curve(s) as SVG path data", items.len()));
                self.clipboard_text = Some(text.clone());
                Some(text)
            }
            Err(e) => {
                self.status = Some(format!("cannot copy: {e}"));
                None
            }
        }
    }

    /// Cut: copy, then delete the selected curves (one undo step).
    pub fn cut_selection(&mut self) -> Option<String> {
        let text = self.copy_selection()?;
        let doc = self.document.doc();
        let mut whole = self.selection.touched();
        whole.sort_unstable();
        let commands: Vec<Command> = whole
            .iter()
            .rev()
            .filter_map(|&i| {
                Some(Command::RemoveCurve {
                    index: i,
                    item: doc.curves.get(i)?.clone(),
                })
            })
            .collect();
        if self.apply_all(commands, "Cut") {
            self.selection.clear();
            for &i in whole.iter().rev() {
                self.selection.curve_removed(i);
            }
        }
        Some(text)
    }

    /// Paste `text` (the system clipboard's, or the last copy's): its curves are added after the
    /// document's, selected, one undo step (`app::clipboard::Clipboard::paste` chooses the exact
    /// copy or parses the text, and the offset).
    pub fn paste_text(&mut self, text: &str) {
        match self.clipboard.paste(text, self.view.zoom()) {
            Ok(p) => {
                let n = p.items.len();
                let index = self.document.doc().curves.len();
                if self.apply_all(
                    vec![Command::AddCurves {
                        index,
                        items: p.items,
                    }],
                    "Paste",
                ) {
                    self.selection.clear();
                    for c in index..index + n {
                        self.selection.select_curve(c, true);
                    }
                    let notes = if p.notes.is_empty() {
                        String::new()
                    } else {
                        format!(" ({})", p.notes.join("; "))
                    };
                    self.status = Some(format!("pasted {n} curve(s){notes}"));
                }
            }
            Err(e) => self.status = Some(format!("cannot paste: {e}")),
        }
    }

    /// Paste from a menu: the system clipboard's text ([`EditorApp::paste_source`]); when it
    /// cannot be read, Conica's own last copy with a status message that says so, or only the
    /// message (the document stays as it was).
    pub fn paste_from_clipboard(&mut self) {
        match self.paste_source.read() {
            Ok(t) => self.paste_text(&t),
            Err(why) => match self.clipboard_text.clone() {
                Some(t) => {
                    self.paste_text(&t);
                    let done = self.status.take().unwrap_or_default();
                    self.status = Some(format!("{why}: {done} from Conica's last copy"));
                }
                None => self.status = Some(format!("cannot paste: {why}")),
            },
        }
    }

    /// Duplicate: copies of the selected curves one paste step away, selected (one step).
    pub fn duplicate_selection(&mut self) {
        let items = self.items_of(&self.selection.touched());
        if items.is_empty() {
            self.status = Some("select curves to duplicate".into());
            return;
        }
        match crate::app::clipboard::duplicate(&items, self.view.zoom()) {
            Ok(copies) => {
                let n = copies.len();
                let index = self.document.doc().curves.len();
                if self.apply_all(
                    vec![Command::AddCurves {
                        index,
                        items: copies,
                    }],
                    "Duplicate",
                ) {
                    self.selection.clear();
                    for c in index..index + n {
                        self.selection.select_curve(c, true);
                    }
                }
            }
            Err(e) => self.status = Some(format!("cannot duplicate: {e}")),
        }
    }

    /// Replaces curve `ci` by `pieces` (named "name (k)") in one undo step; the pieces are
    /// selected.
    fn replace_by_pieces(&mut self, ci: usize, pieces: Vec<AnyCurve>, label: &str) -> bool {
        let doc = self.document.doc();
        let Some(item) = doc.curves.get(ci).cloned() else {
            return false;
        };
        let n = pieces.len();
        let items: Vec<CurveItem> = pieces
            .into_iter()
            .enumerate()
            .map(|(k, c)| CurveItem {
                name: format!("{} ({})", item.name, k + 1),
                visible: item.visible,
                curve: c,
                nodes: Vec::new(),
            })
            .collect();
        let ok = self.apply_all(
            vec![
                Command::RemoveCurve { index: ci, item },
                Command::AddCurves { index: ci, items },
            ],
            label,
        );
        if ok {
            self.selection.clear();
            for c in ci..ci + n {
                self.selection.select_curve(c, true);
            }
        }
        ok
    }

    /// Split at corners: every target curve with corners (paths, conic paths) becomes its pieces
    /// (`geom::path_edit::split_curve_at_corners`), one undo step per curve.
    pub fn split_at_corners(&mut self) {
        self.split_at_corners_of(self.target_curves());
    }

    /// Split at corners for the curves `targets` (the side panel's button: the curve in focus).
    pub fn split_at_corners_of(&mut self, mut targets: Vec<usize>) {
        targets.sort_unstable();
        let mut split = 0;
        // Highest first: the earlier indices stay valid.
        for &ci in targets.iter().rev() {
            let Some(curve) = self.document.doc().curves.get(ci).map(|i| i.curve.clone()) else {
                continue;
            };
            match path_edit::split_curve_at_corners(&curve, &JointTolerances::default()) {
                Ok(pieces) if pieces.len() > 1 => {
                    let k = pieces.len();
                    if self.replace_by_pieces(ci, pieces, "Split at corners") {
                        split += k;
                    }
                }
                Ok(_) => {}
                Err(e) => self.status = Some(format!("cannot split: {e}")),
            }
        }
        if split == 0 && self.status.is_none() {
            self.status = Some("no corners to split at in the selected curves".into());
        }
    }

    /// Split the path at each selected anchor (`geom::path_edit::split_at_node`).
    pub fn split_at_nodes(&mut self) {
        let Some((ci, ks)) = self.selected_anchors().into_iter().next() else {
            self.status = Some("select a node of a path to split there".into());
            return;
        };
        let Some(AnyCurve::Path { path }) = self.document.doc().curves.get(ci).map(|i| &i.curve)
        else {
            return;
        };
        let path = path.clone();
        let Some(&k) = ks.first() else { return };
        match path_edit::split_at_node(&path, k) {
            Ok(pieces) => {
                let pieces = pieces.into_iter().map(AnyCurve::from).collect();
                self.replace_by_pieces(ci, pieces, "Split at node");
            }
            Err(e) => self.status = Some(format!("cannot split: {e}")),
        }
    }

    /// Join: two selected open paths (the nearest pair of their ends, merged at the midpoint),
    /// or one open path closed. One undo step.
    pub fn join_selection(&mut self) {
        let targets = self.target_curves();
        let doc = self.document.doc();
        let paths: Vec<(usize, crate::geom::path::Path)> = targets
            .iter()
            .filter_map(|&c| Some((c, path_edit::as_path(&doc.curves.get(c)?.curve)?)))
            .collect();
        match paths.as_slice() {
            [(ci, p)] => match path_edit::close(p, JoinMode::Merge, f64::INFINITY) {
                Ok(closed) => {
                    let before = doc.curves[*ci].curve.clone();
                    let ci = *ci;
                    self.apply_all(
                        vec![Command::SetCurve {
                            curve: ci,
                            before,
                            after: closed.into(),
                        }],
                        "Close path",
                    );
                }
                Err(e) => self.status = Some(format!("cannot close: {e}")),
            },
            [(a, pa), (b, pb)] => {
                let ends = [PathEnd::Start, PathEnd::End];
                let at = |p: &crate::geom::path::Path, e: PathEnd| match e {
                    PathEnd::Start => p.start(),
                    PathEnd::End => p.end(),
                };
                let mut best = (f64::INFINITY, PathEnd::End, PathEnd::Start);
                for ea in ends {
                    for eb in ends {
                        let d = (at(pa, ea) - at(pb, eb)).length();
                        if d < best.0 {
                            best = (d, ea, eb);
                        }
                    }
                }
                match path_edit::join(pa, best.1, pb, best.2, JoinMode::Merge, f64::INFINITY) {
                    Ok(joined) => {
                        let (a, b) = (*a, *b);
                        let item_a = doc.curves[a].clone();
                        let item_b = doc.curves[b].clone();
                        let (lo, hi) = (a.min(b), a.max(b));
                        let hi_item = if hi == a {
                            item_a.clone()
                        } else {
                            item_b.clone()
                        };
                        let mut joined_item = item_a.clone();
                        joined_item.curve = joined.into();
                        joined_item.nodes = Vec::new();
                        let lo_item = if lo == a { item_a } else { item_b };
                        let commands = vec![
                            Command::RemoveCurve {
                                index: hi,
                                item: hi_item,
                            },
                            Command::RemoveCurve {
                                index: lo,
                                item: lo_item,
                            },
                            Command::AddCurve {
                                index: lo,
                                item: joined_item,
                            },
                        ];
                        if self.apply_all(commands, "Join") {
                            self.selection.clear();
                            self.selection.select_curve(lo, false);
                        }
                    }
                    Err(e) => self.status = Some(format!("cannot join: {e}")),
                }
            }
            _ => {
                self.status =
                    Some("select one open path (to close) or two (to join their ends)".into())
            }
        }
    }

    /// Reverse the direction of every target curve (one undo step).
    pub fn reverse_selection(&mut self) {
        let doc = self.document.doc();
        let mut commands = Vec::new();
        for ci in self.target_curves() {
            let Some(item) = doc.curves.get(ci) else {
                continue;
            };
            match path_edit::reversed(&item.curve) {
                Ok(r) => commands.push(Command::SetCurve {
                    curve: ci,
                    before: item.curve.clone(),
                    after: r,
                }),
                Err(e) => {
                    self.status = Some(format!("cannot reverse {}: {e}", item.name));
                    return;
                }
            }
        }
        self.apply_all(commands, "Reverse direction");
    }

    /// Deletes the selected nodes of path `ci` (highest first), each with its neighbours
    /// re-fitted (`geom::path_edit::delete_node`) within the fit tolerance ε; the command and a
    /// note on the largest deviation.
    pub(super) fn delete_path_nodes(
        &self,
        ci: usize,
        anchors: &[usize],
    ) -> Result<(Command, String), String> {
        let doc = self.document.doc();
        let item = doc.curves.get(ci).ok_or("no such curve")?;
        let AnyCurve::Path { path } = &item.curve else {
            return Err(format!("{}: not a path", item.name));
        };
        let eps = match crate::app::editor::derived::fit_tolerance(&doc.fit) {
            crate::geom::conic_spline::Tolerance::Absolute(e) => e,
            crate::geom::conic_spline::Tolerance::Relative(r) => {
                r * crate::app::editor::derived::curve_size(&item.curve)
            }
        };
        let mut p = path.clone();
        let mut worst: f64 = 0.0;
        let mut within = true;
        let mut ks = anchors.to_vec();
        ks.sort_unstable();
        for &k in ks.iter().rev() {
            let d = path_edit::delete_node(&p, k, eps).map_err(|e| e.to_string())?;
            worst = worst.max(d.deviation);
            within &= d.within_tolerance;
            p = d.path;
        }
        let note = if within {
            format!(
                "deleted {} node(s): the shape moved at most {worst:.3e} (ε {eps:.3e})",
                ks.len()
            )
        } else {
            format!(
                "deleted {} node(s): the refit deviates {worst:.3e}, more than ε {eps:.3e}",
                ks.len()
            )
        };
        Ok((
            Command::SetCurve {
                curve: ci,
                before: item.curve.clone(),
                after: p.into(),
            },
            note,
        ))
    }

    /// Insert a node in the middle of the segment after each selected node (exact subdivision,
    /// `geom::path_edit::insert_node`). One undo step.
    pub fn insert_nodes(&mut self) {
        // From the last selected node back: an insertion leaves the earlier indices as they are.
        self.edit_selected_nodes(
            "Insert node",
            "select a node of a path: a node goes in after it",
            "cannot insert a node",
            true,
            |p, k| path_edit::insert_node(p, k as f64 + 0.5).map(|(np, _)| np),
        );
    }

    /// Insert a node on curve `ci` at the curve point nearest to `at` (document units; a double
    /// click on a segment, or the context menu's "Insert node here"): the nearest parameter t
    /// (`geom::path_edit::nearest_parameter`), the segment split there exactly by de Casteljau
    /// (`insert_node`: the shape does not change). A Bézier of degree ≤ 3 or a B-spline becomes
    /// a path. The stored node types get a smooth node at the new one (the halves' handles are
    /// collinear through it). One undo step; the new node is selected.
    pub fn insert_node_at(&mut self, ci: usize, at: DVec2) {
        let doc = self.document.doc();
        let Some(item) = doc.curves.get(ci) else {
            return;
        };
        let Some(path) = path_edit::as_path(&item.curve) else {
            self.status = Some(format!(
                "cannot insert a node: {} is a {}, not a path",
                item.name,
                item.curve.kind_name()
            ));
            return;
        };
        let Some((t, _)) = path_edit::nearest_parameter(&path, at) else {
            self.status = Some("cannot insert a node: no nearest point on the curve".into());
            return;
        };
        let (np, k) = match path_edit::insert_node(&path, t) {
            Ok(r) => r,
            Err(e) => {
                self.status = Some(format!("cannot insert a node: {e}"));
                return;
            }
        };
        let mut commands = Vec::new();
        let old_topo = super::nodes::Topology::of(&path);
        let new_topo = super::nodes::Topology::of(&np);
        if matches!(item.curve, AnyCurve::Path { .. }) && item.nodes.len() == old_topo.anchors.len()
        {
            let mut nodes = item.nodes.clone();
            nodes.insert(k.min(nodes.len()), super::nodes::NodeKind::Smooth);
            commands.push(Command::SetNodes {
                curve: ci,
                before: item.nodes.clone(),
                after: nodes,
            });
        }
        commands.insert(
            0,
            Command::SetCurve {
                curve: ci,
                before: item.curve.clone(),
                after: np.into(),
            },
        );
        if self.apply_all(commands, "Insert node")
            && let Some(&p) = new_topo.anchors.get(k)
        {
            self.selection.select_point(ci, p, false);
        }
    }

    /// Line ↔ curve for the segment after each selected node: a line becomes a cubic of the same
    /// shape, a curve its chord. One undo step.
    pub fn toggle_segment_kind(&mut self, to_curve: bool) {
        let label = if to_curve {
            "Segment to curve"
        } else {
            "Segment to line"
        };
        self.edit_selected_nodes(
            label,
            "select a node of a path: its next segment converts",
            "cannot convert the segment",
            false,
            |p, k| {
                if to_curve {
                    path_edit::line_to_curve(p, k)
                } else {
                    path_edit::curve_to_line(p, k)
                }
            },
        );
    }

    /// Applies `edit` at each selected node of every path with selected nodes (from the last
    /// node back when `backwards`), all paths as one undo step `label`. The first refusal says
    /// `refused: …` in the status bar and changes nothing; no selected path node says `none`.
    fn edit_selected_nodes(
        &mut self,
        label: &str,
        none: &str,
        refused: &str,
        backwards: bool,
        edit: impl Fn(&Path, usize) -> Result<Path, path_edit::EditError>,
    ) {
        let doc = self.document.doc();
        let mut commands = Vec::new();
        for (ci, mut ks) in self.selected_anchors() {
            let Some(AnyCurve::Path { path }) = doc.curves.get(ci).map(|i| &i.curve) else {
                continue;
            };
            if backwards {
                ks.reverse();
            }
            let mut p = path.clone();
            for k in ks.into_iter().filter(|&k| k < path.len()) {
                match edit(&p, k) {
                    Ok(np) => p = np,
                    Err(e) => {
                        self.status = Some(format!("{refused}: {e}"));
                        return;
                    }
                }
            }
            commands.push(Command::SetCurve {
                curve: ci,
                before: doc.curves[ci].curve.clone(),
                after: p.into(),
            });
        }
        if commands.is_empty() {
            self.status = Some(none.into());
            return;
        }
        self.apply_all(commands, label);
    }

    /// and flips).
    pub fn selection_centre(&self) -> Option<DVec2> {
        let doc = self.document.doc();
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for ci in self.target_curves() {
            let it = doc.curves.get(ci)?;
            for p in super::tools::transform_box::box_points(&it.curve) {
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        (lo.x <= hi.x).then(|| 0.5 * (lo + hi))
    }

    /// Applies the affine map to every target curve (`geom::affine_map::apply_map`: every kind,
    /// exactly), one undo step labelled `label`.
    pub fn transform_selection(&mut self, map: &DAffine2, label: &str) {
        let doc = self.document.doc();
        let mut commands = Vec::new();
        for ci in self.target_curves() {
            let Some(item) = doc.curves.get(ci) else {
                continue;
            };
            match affine_map::apply_map(&item.curve, map) {
                Ok(c) => commands.push(Command::SetCurve {
                    curve: ci,
                    before: item.curve.clone(),
                    after: c,
                }),
                Err(e) => {
                    self.status = Some(format!("cannot transform {}: {e}", item.name));
                    return;
                }
            }
        }
        if commands.is_empty() {
            self.status = Some("select curves to transform".into());
            return;
        }
        self.apply_all(commands, label);
    }

    /// Rotation by `deg` degrees about the selection's centre.
    pub fn rotate_selection(&mut self, deg: f64) {
        if let Some(c) = self.selection_centre() {
            self.transform_selection(&affine_map::rotation_degrees(c, deg), "Rotate");
        }
    }

    /// A flip about the selection's centre.
    pub fn flip_selection(&mut self, which: Flip) {
        if let Some(c) = self.selection_centre() {
            self.transform_selection(&affine_map::flip(c, which), "Flip");
        }
    }

    /// The transform window: translation, rotation, scale or a full 2×2 matrix about the
    /// selection's centre, with the factors the map multiplies the affine arc length
    /// (δ^(1/3)) and the affine curvature (|δ|^(−2/3)) by, δ = det A (Ghosh–Petitjean–Vegter
    /// (2.3), (2.5)); equi-affine maps (δ = 1) leave both unchanged.
    pub(super) fn transform_window(&mut self, ctx: &egui::Context) {
        if !self.transform.open {
            return;
        }
        let mut open = true;
        let mut run: Option<(DAffine2, &'static str)> = None;
        let centre = self.selection_centre();
        let t = &mut self.transform;
        egui::Window::new("Transform")
            .open(&mut open)
            .collapsible(false)
            .show(ctx, |ui| {
                let Some(c) = centre else {
                    ui.label("Select curves to transform.");
                    return;
                };
                ui.label(format!(
                    "about the selection's centre ({:.4}, {:.4})",
                    c.x, c.y
                ));
                let num = |ui: &mut egui::Ui, v: &mut f64, name: &str| {
                    let l = ui.label(name);
                    ui.add(egui::DragValue::new(v).speed(0.01).max_decimals(12))
                        .labelled_by(l.id);
                };
                ui.horizontal(|ui| {
                    num(ui, &mut t.dx, "dx:");
                    num(ui, &mut t.dy, "dy:");
                    if ui.button("Move").clicked() {
                        run = Some((affine_map::translation(DVec2::new(t.dx, t.dy)), "Move"));
                    }
                });
                ui.horizontal(|ui| {
                    num(ui, &mut t.angle, "angle (°):");
                    if ui.button("Rotate").clicked() {
                        run = Some((affine_map::rotation_degrees(c, t.angle), "Rotate"));
                    }
                });
                ui.horizontal(|ui| {
                    num(ui, &mut t.sx, "sx:");
                    num(ui, &mut t.sy, "sy:");
                    if ui.button("Scale").clicked() {
                        run = Some((affine_map::scaling(c, t.sx, t.sy), "Scale"));
                    }
                });
                ui.horizontal(|ui| {
                    num(ui, &mut t.m[0], "a:");
                    num(ui, &mut t.m[1], "b:");
                    num(ui, &mut t.m[2], "c:");
                    num(ui, &mut t.m[3], "d:");
                    if ui.button("Apply matrix").clicked() {
                        run = Some((affine_map::about(c, matrix(t.m)), "Affine map"));
                    }
                });
                let map = affine_map::about(c, matrix(t.m));
                let det = map.matrix2.determinant();
                ui.label(format!(
                    "matrix: det {det:.6}; affine arc length × {:.6}, affine curvature × {:.6}{}",
                    affine_map::affine_length_factor(&map),
                    affine_map::affine_curvature_factor(&map),
                    if (det - 1.0).abs() <= 1e-12 {
                        " (equi-affine: both unchanged)"
                    } else {
                        ""
                    }
                ));
                let s = affine_map::scaling(c, t.sx, t.sy);
                ui.label(format!(
                    "scale: affine arc length × {:.6}, affine curvature × {:.6}",
                    affine_map::affine_length_factor(&s),
                    affine_map::affine_curvature_factor(&s)
                ));
            });
        self.transform.open = open;
        if let Some((map, label)) = run {
            self.transform_selection(&map, label);
        }
    }
}

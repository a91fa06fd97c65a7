//! Menu bar, side panel (tools, curve list, overlays with their legend colours, polyline and fit
//! controls, read-outs), status bar, plot panel and the shortcut help. Panels only read the
//! document; every change they make is a command. Each panel borrows only the parts of the
//! editor it uses; what needs the whole app (a file dialog, a split at corners) it returns as a
//! value the caller applies ([`MenuIntent`], `PanelOut`).

use super::actions::Action;
use super::commands::{Command, EditKind};
use super::derived::DerivedCache;
use super::editing::{DocState, Editing};
use super::files::{Discarding, Purpose};
use super::plots::{self, PlotTab};
use super::selection::Selection;
use super::theme::{OverlayId, Palette, ThemeKind, to_color32};
use super::tools::pencil::PencilTool;
use super::tools::select::with_point_after;
use super::tools::{Edit, ToolKind, Tools};
use super::{EditorApp, Settings};
use crate::app::document::{Document, FitKind};
use crate::geom::AnyCurve;
use crate::geom::conic_spline::ArcType;

/// The shortcut list shown by F1 / ?.
pub const SHORTCUTS: &[(&str, &str)] = &[
    ("V / B / P / D", "Select / Bézier / Pen / Pencil tool"),
    (
        "Click, Shift+click, drag on empty",
        "Select points, add to selection, box select",
    ),
    ("Drag a point", "Move it (one undo step)"),
    (
        "Arrow keys (Shift: ×10)",
        "Nudge selected points by one pixel",
    ),
    (
        "Delete / Backspace",
        "Delete selected points (or the curve)",
    ),
    (
        "I / E",
        "Insert a point after the selection / elevate the degree",
    ),
    ("Enter or double-click", "Finish the Bézier or pen curve"),
    ("Escape", "Cancel the curve being drawn"),
    ("Middle drag, Space+drag, touchpad scroll", "Pan"),
    ("Wheel, pinch, + / −", "Zoom at the cursor"),
    ("F", "Fit to content"),
    ("Ctrl+Z / Ctrl+Shift+Z, Ctrl+Y", "Undo / redo"),
    (
        "Ctrl+N / Ctrl+O / Ctrl+S / Ctrl+Shift+S",
        "New / open / save / save as",
    ),
    (
        "Drop a file on the window",
        "Open a project or import an SVG",
    ),
    ("F1 or ?", "This help"),
];

/// What the menu bar asks of the editor: the commands that need more than the settings it
/// edits in place ([`EditorApp::apply_menu`] carries them out).
#[derive(Debug, Clone, PartialEq)]
pub enum MenuIntent {
    /// New, open (a recent file), the default document, quit: after asking about unsaved changes.
    Request(Discarding),
    /// A file dialog.
    Dialog(Purpose),
    /// Save to the project file (or ask where).
    Save,
    /// Frame the content in the canvas rectangle.
    FitToContent(egui::Rect),
    /// The shortcut help.
    ShowHelp,
    /// An Edit menu command.
    Run(Action),
}

impl EditorApp {
    /// Carries out what the menu bar asked.
    pub fn apply_menu(&mut self, intent: MenuIntent) {
        match intent {
            MenuIntent::Request(d) => self.request(d),
            MenuIntent::Dialog(p) => self.open_dialog(p),
            MenuIntent::Save => {
                self.save();
            }
            MenuIntent::FitToContent(rect) => self.fit_to_content(rect),
            MenuIntent::ShowHelp => self.show_help = true,
            MenuIntent::Run(a) => self.run(a),
        }
    }
}

/// The menu bar. It edits the settings in place and reads the document and selection (for the
/// Edit menu); `canvas` is the canvas rectangle of the last frame (for Fit to content). What it
/// asks beyond that it returns.
pub fn menu_bar(
    settings: &mut Settings,
    doc: &DocState,
    sel: &Selection,
    canvas: Option<egui::Rect>,
    ui: &mut egui::Ui,
) -> Option<MenuIntent> {
    let mut out = None;
    egui::MenuBar::new().ui(ui, |ui| {
        ui.menu_button("File", |ui| {
            if ui.button("New (Ctrl+N)").clicked() {
                out = Some(MenuIntent::Request(Discarding::New));
                ui.close();
            }
            if ui.button("Open… (Ctrl+O)").clicked() {
                out = Some(MenuIntent::Dialog(Purpose::Open));
                ui.close();
            }
            ui.menu_button("Open recent", |ui| {
                if settings.recent.is_empty() {
                    ui.label("(none)");
                }
                let mut pick = None;
                for p in &settings.recent {
                    if ui.button(p.display().to_string()).clicked() {
                        pick = Some(p.clone());
                    }
                }
                if let Some(p) = pick {
                    out = Some(MenuIntent::Request(Discarding::Open(p)));
                    ui.close();
                }
            });
            if ui.button("Default document").clicked() {
                out = Some(MenuIntent::Request(Discarding::Default));
                ui.close();
            }
            ui.separator();
            if ui.button("Save (Ctrl+S)").clicked() {
                out = Some(MenuIntent::Save);
                ui.close();
            }
            if ui.button("Save as… (Ctrl+Shift+S)").clicked() {
                out = Some(MenuIntent::Dialog(Purpose::SaveAs));
                ui.close();
            }
            ui.checkbox(
                &mut settings.exact_arcs,
                "SVG arcs stay exact (formula curves), not cubics",
            );
            for (label, purpose) in [
                ("Import SVG… (add its curves)", Purpose::ImportSvg),
                ("Export SVG…", Purpose::ExportSvg),
                ("Export SVG with overlays…", Purpose::ExportSvgLayers),
                ("Export curvature data (CSV)…", Purpose::ExportCsv),
                ("Export canvas as PNG…", Purpose::ExportPng),
            ] {
                if ui.button(label).clicked() {
                    out = Some(MenuIntent::Dialog(purpose));
                    ui.close();
                }
            }
            ui.separator();
            if ui.button("Quit").clicked() {
                out = Some(MenuIntent::Request(Discarding::Quit));
                ui.close();
            }
        });
        ui.menu_button("Edit", |ui| {
            if let Some(a) = edit_menu(doc, sel, ui) {
                out = Some(MenuIntent::Run(a));
            }
        });
        ui.menu_button("View", |ui| {
            ui.checkbox(&mut settings.show_side_panel, "Side panel");
            ui.checkbox(&mut settings.show_plots, "Plots");
            ui.checkbox(
                &mut settings.show_frame_time,
                "Frame time in the status bar",
            );
            ui.separator();
            ui.radio_value(&mut settings.theme, ThemeKind::Dark, "Dark theme");
            ui.radio_value(&mut settings.theme, ThemeKind::Light, "Light theme");
            ui.separator();
            if ui.button("Fit to content (F)").clicked()
                && let Some(rect) = canvas
            {
                out = Some(MenuIntent::FitToContent(rect));
                ui.close();
            }
        });
        ui.menu_button("Help", |ui| {
            if ui.button("Keyboard shortcuts (F1)").clicked() {
                out = Some(MenuIntent::ShowHelp);
                ui.close();
            }
        });
    });
    out
}

/// The Edit menu: every [`Action`] with its shortcut (greyed out where it does not apply);
/// the one clicked, for the caller to run.
pub fn edit_menu(doc: &DocState, sel: &Selection, ui: &mut egui::Ui) -> Option<Action> {
    let mut clicked = None;
    for a in Action::ALL {
        if let Some(a) = action_button(doc, sel, ui, a) {
            clicked = Some(a);
            ui.close();
        }
    }
    clicked
}

/// A menu button for `a` with its shortcut; `Some(a)` when clicked.
pub fn action_button(
    doc: &DocState,
    sel: &Selection,
    ui: &mut egui::Ui,
    a: Action,
) -> Option<Action> {
    let label = match (a, doc.history().undo_label()) {
        (Action::Undo, Some(l)) => format!("Undo {l}"),
        _ => a.label().to_string(),
    };
    let sc = ui.ctx().format_shortcut(&a.shortcut());
    let b = egui::Button::new(label).shortcut_text(sc);
    ui.add_enabled(a.enabled_in(doc, sel), b)
        .clicked()
        .then_some(a)
}

/// What the status bar shows (it borrows nothing else of the editor).
#[derive(Debug, Clone, Copy)]
pub struct StatusView {
    /// The pointer in the document.
    pub cursor: Option<glam::DVec2>,
    /// Logical px per unit.
    pub zoom: f64,
    /// The active tool.
    pub tool: ToolKind,
    /// Background work: `Some(fraction)` while running (0: unknown).
    pub progress: Option<f32>,
    /// The mean frame time, when shown.
    pub frame_ms: Option<f64>,
}

impl StatusView {
    /// The status of `app`.
    pub fn of(app: &EditorApp) -> Self {
        StatusView {
            cursor: app.hover.cursor_doc,
            zoom: app.view.zoom(),
            tool: app.tools.active,
            progress: app.cache.progress(),
            frame_ms: app
                .settings
                .show_frame_time
                .then_some(app.frame_stats.mean_ms),
        }
    }
}

/// The status bar: cursor coordinates, zoom, background progress, frame time, the message (a
/// click dismisses it).
pub fn status_bar(ui: &mut egui::Ui, v: &StatusView, status: &mut Option<String>) {
    ui.horizontal(|ui| {
        match v.cursor {
            Some(p) => ui.monospace(format!("x {:>10.4}  y {:>10.4}", p.x, p.y)),
            None => ui.monospace("x —  y —"),
        };
        ui.separator();
        ui.monospace(zoom_text(v.zoom));
        ui.separator();
        ui.label(v.tool.label());
        if let Some(p) = v.progress {
            ui.separator();
            if p > 0.0 {
                ui.add(
                    egui::ProgressBar::new(p)
                        .desired_width(120.0)
                        .text("computing…"),
                );
            } else {
                // The fit reports the covered fraction of the domain; the polyline and ψ(t1) report
                // none: a spinner says work is going on.
                ui.add(egui::Spinner::new());
                ui.label("computing…");
            }
        }
        if let Some(ms) = v.frame_ms {
            ui.separator();
            ui.monospace(format!("frame {ms:.2} ms"));
        }
        if let Some(s) = status.clone() {
            ui.separator();
            // One line, cut with "…" at the bar's edge; the whole message on hover; a click
            // dismisses it.
            let text = super::messages::displayable(ui.ctx(), &s).into_owned();
            let r = ui
                .add(
                    egui::Label::new(
                        egui::RichText::new(text.clone()).color(ui.visuals().warn_fg_color),
                    )
                    .truncate()
                    .sense(egui::Sense::click()),
                )
                .on_hover_text(format!("{text}\n(click to dismiss)"));
            if r.clicked() {
                *status = None;
            }
        }
    });
}

/// The plot panel with its tabs, for the curve in focus (`ci`); returns the plot's hover link.
pub fn plot_panel(
    ui: &mut egui::Ui,
    tab: &mut PlotTab,
    theme: ThemeKind,
    entry: Option<&super::derived::CurveEntry>,
    ci: usize,
    link: Option<super::plots::HoverLink>,
) -> Option<super::plots::HoverLink> {
    ui.horizontal(|ui| {
        for t in PlotTab::ALL {
            ui.selectable_value(tab, t, t.label());
        }
    });
    let pal = Palette::of(theme);
    let line = to_color32(pal.curve);
    let pts = to_color32(pal.overlay(OverlayId::AalPolyline));
    plots::show_plot(ui, entry, ci, *tab, link, line, pts)
}

fn legend_swatch(ui: &mut egui::Ui, c: egui::Color32) {
    let (r, p) = ui.allocate_painter(egui::vec2(14.0, 14.0), egui::Sense::hover());
    p.rect_filled(r.rect.shrink(2.0), 2.0, c);
}

/// The side panel: it hands each part only the borrows that part needs (the parts that edit
/// the curves get an [`Editing`]; the settings panels the document; the read-outs shared
/// borrows) and carries out what they return (`PanelOut`).
pub fn side_panel(app: &mut EditorApp, ui: &mut egui::Ui) {
    tool_picker(&mut app.tools, ui);
    if app.tools.active == ToolKind::Pencil {
        pencil_options(&mut app.tools.pencil, app.document.doc(), ui);
    }
    curve_list(&mut app.editing(), ui);
    selection_tools(&mut app.editing(), ui);
    let zoom = app.view.zoom();
    point_editor(&mut app.editing(), zoom, ui);
    ui.checkbox(&mut app.settings.snap, "Snap to grid and points (Shift+G)");
    ui.separator();
    let out = overlays(&mut app.document, app.settings.theme, ui);
    app.take_panel_out(out);
    ui.separator();
    let out = polyline_controls(&mut app.document, app.selection.focus, &app.cache, ui);
    app.take_panel_out(out);
    ui.separator();
    let out = fit_controls(&mut app.document, app.selection.focus, &app.cache, ui);
    app.take_panel_out(out);
    let out = readouts(
        Readouts {
            doc: app.document.doc(),
            selection: &app.selection,
            cache: &app.cache,
            hover: &app.hover,
        },
        ui,
    );
    app.take_panel_out(out);
}

/// What a side-panel part asks of the editor after it ran, beyond what it did through its
/// borrows ([`EditorApp::take_panel_out`] carries it out, in field order).
#[derive(Debug, Default)]
#[must_use]
struct PanelOut {
    /// A message for the status bar (a refused command, a re-fit that failed).
    status: Option<String>,
    /// An edit to apply through [`EditorApp::apply`].
    edit: Option<Edit>,
    /// Split this curve at its corners (one undo step; needs the whole app:
    /// [`EditorApp::split_at_corners_of`]).
    split_at_corners: Option<usize>,
}

impl PanelOut {
    /// Notes a refused command (as [`EditorApp::apply`] shows it).
    fn refused(&mut self, r: Result<(), super::commands::CommandError>) {
        if let Err(e) = r {
            self.status = Some(e.to_string());
        }
    }
}

impl EditorApp {
    fn take_panel_out(&mut self, out: PanelOut) {
        if let Some(s) = out.status {
            self.status = Some(s);
        }
        if let Some(e) = out.edit {
            self.apply(e);
        }
        if let Some(c) = out.split_at_corners {
            self.split_at_corners_of(vec![c]);
        }
    }
}

/// What the read-outs read (they change nothing themselves).
#[derive(Debug, Clone, Copy)]
struct Readouts<'a> {
    doc: &'a Document,
    selection: &'a Selection,
    cache: &'a DerivedCache,
    hover: &'a super::Hover,
}

/// The tool buttons (and the formula window's).
fn tool_picker(tools: &mut Tools, ui: &mut egui::Ui) {
    ui.heading("Tools");
    ui.horizontal_wrapped(|ui| {
        for t in [
            ToolKind::Select,
            ToolKind::Bezier,
            ToolKind::Pen,
            ToolKind::Pencil,
        ] {
            if ui.selectable_label(tools.active == t, t.label()).clicked() {
                // As EditorApp::set_tool: an unfinished curve or stroke is dropped.
                tools.set(t);
            }
        }
        if ui.button("Formula…").clicked() {
            tools.formula.open = true;
        }
    });
}

/// A point move: index, from, to.
type PointMove = (usize, glam::DVec2, glam::DVec2);

/// x, y of the selected point, or of the centre of several (editing moves them all by the
/// difference): one undo step per edit, a drag of the number one step per drag.
fn point_editor(ed: &mut Editing, zoom: f64, ui: &mut egui::Ui) {
    let doc = ed.doc.doc();
    let mut pts: Vec<(usize, usize, glam::DVec2)> = Vec::new();
    for (ci, idx) in ed.selection.moved_points(doc) {
        let cps = doc.curves[ci].curve.control_points();
        pts.extend(
            idx.into_iter()
                .filter_map(|i| cps.get(i).map(|p| (ci, i, *p))),
        );
    }
    if pts.is_empty() {
        return;
    }
    let centre = pts.iter().map(|p| p.2).sum::<glam::DVec2>() / pts.len() as f64;
    let (mut x, mut y) = (centre.x, centre.y);
    let mut dragging = false;
    let mut changed = false;
    ui.horizontal(|ui| {
        if pts.len() == 1 {
            ui.label(format!("point {} of curve {}", pts[0].1, pts[0].0 + 1));
        } else {
            ui.label(format!("{} points, centre", pts.len()));
        }
    });
    ui.horizontal(|ui| {
        for (v, name) in [(&mut x, "x:"), (&mut y, "y:")] {
            let l = ui.label(name);
            let r = ui
                .add(egui::DragValue::new(v).speed(1.0 / zoom).max_decimals(12))
                .labelled_by(l.id);
            changed |= r.changed();
            dragging |= r.dragged();
            if r.drag_stopped() {
                ed.doc.history_mut().end_gesture();
            }
        }
    });
    if !(changed && x.is_finite() && y.is_finite()) {
        return;
    }
    let target = glam::DVec2::new(x, y);
    let d = target - centre;
    let kind = if dragging {
        EditKind::Gesture(ui.scope_id().with("point-editor").value())
    } else {
        EditKind::Discrete
    };
    let single = pts.len() == 1;
    let mut by_curve: Vec<(usize, Vec<PointMove>)> = Vec::new();
    for (ci, i, p) in pts {
        // One point lands exactly on the typed numbers.
        let to = if single { target } else { p + d };
        match by_curve.iter_mut().find(|(c, _)| *c == ci) {
            Some((_, m)) => m.push((i, p, to)),
            None => by_curve.push((ci, vec![(i, p, to)])),
        }
    }
    let doc = ed.doc.doc();
    let cmds: Vec<Command> = by_curve
        .into_iter()
        .filter_map(|(ci, moves)| Command::moving(&doc.curves.get(ci)?.curve, ci, moves))
        .collect();
    if kind == EditKind::Discrete {
        ed.apply_all(cmds, "Move points (numeric)");
    } else {
        for command in cmds {
            ed.apply(Edit {
                command,
                kind,
                label: "Move points (numeric)",
            });
        }
    }
}

fn pencil_options(pencil: &mut PencilTool, doc: &Document, ui: &mut egui::Ui) {
    use super::tools::pencil::PencilOutput;
    let o = &mut pencil.options;
    ui.horizontal_wrapped(|ui| {
        ui.radio_value(&mut o.output, PencilOutput::QuadraticBSpline, "G2 B-spline");
        ui.radio_value(
            &mut o.output,
            PencilOutput::ParabolicSpline,
            "parabolic spline",
        );
        ui.radio_value(&mut o.output, PencilOutput::ConicSpline, "conic spline");
        ui.radio_value(&mut o.output, PencilOutput::CubicPath, "cubic path");
    });
    ui.add(
        egui::Slider::new(&mut o.smoothing_px, 0.2..=10.0)
            .logarithmic(true)
            .text("smoothing (px)"),
    );
    ui.add_enabled(
        o.output != PencilOutput::CubicPath,
        egui::Slider::new(&mut o.accuracy_px, 0.1..=10.0)
            .logarithmic(true)
            .text("accuracy (px)"),
    );
    ui.horizontal(|ui| {
        if pencil.fitting() {
            ui.spinner();
            ui.label("fitting the stroke…");
        } else if let Some(k) = &pencil.kept {
            ui.label(format!("last: {} control points", k.control_points));
        }
        let can = pencil.kept.is_some() && !pencil.fitting();
        if ui.add_enabled(can, egui::Button::new("Re-fit")).clicked() {
            // On a background thread; the canvas pass adds the edit when it is done.
            pencil.refit(doc);
        }
    });
    if let Some(e) = &pencil.error {
        let t = super::messages::displayable(ui.ctx(), e).into_owned();
        ui.colored_label(ui.visuals().warn_fg_color, t);
    }
}

fn curve_list(ed: &mut Editing, ui: &mut egui::Ui) {
    ui.separator();
    ui.heading("Curves");
    let mut edits = Vec::new();
    let mut select = None;
    for (i, it) in ed.doc.doc().curves.iter().enumerate() {
        ui.horizontal(|ui| {
            let mut vis = it.visible;
            if ui
                .checkbox(&mut vis, "")
                .on_hover_text("Show / hide")
                .changed()
            {
                edits.push(Edit {
                    command: Command::SetVisible {
                        curve: i,
                        visible: vis,
                    },
                    kind: EditKind::Discrete,
                    label: "Show/hide curve",
                });
            }
            let sel = ed.selection.focus == Some(i);
            let id = ui.scope_id().with(("curve-name", i));
            let mut name = ui
                .data(|d| d.get_temp::<String>(id))
                .unwrap_or_else(|| it.name.clone());
            let r = ui.add(
                egui::TextEdit::singleline(&mut name)
                    .hint_text("curve name")
                    .desired_width(140.0),
            );
            if r.changed() {
                ui.data_mut(|d| d.insert_temp(id, name.clone()));
            }
            if r.gained_focus() || (sel && r.clicked()) || r.clicked() {
                select = Some(i);
            }
            if r.lost_focus() {
                ui.data_mut(|d| d.remove::<String>(id));
                if name != it.name && !name.trim().is_empty() {
                    edits.push(Edit {
                        command: Command::Rename {
                            curve: i,
                            before: it.name.clone(),
                            after: name.trim().to_string(),
                        },
                        kind: EditKind::Discrete,
                        label: "Rename curve",
                    });
                }
            }
            if ui.selectable_label(sel, it.curve.kind_name()).clicked() {
                select = Some(i);
            }
            if ui
                .small_button("Delete")
                .on_hover_text("Delete curve")
                .clicked()
            {
                edits.push(Edit {
                    command: Command::RemoveCurve {
                        index: i,
                        item: it.clone(),
                    },
                    kind: EditKind::Discrete,
                    label: "Delete curve",
                });
            }
        });
    }
    if let Some(i) = select {
        ed.selection.select_curve(i, false);
    }
    // Every edit was made against the list as drawn: a rename (a name field losing focus) and
    // a Delete click can come in one frame, and a delete applied first would shift the rows
    // under the rename (it renamed the next curve, and its undo wrote the deleted curve's name
    // there: the fuzzer's episode 0x4d921167afbb284c). Renames and show/hide first, the delete
    // last.
    edits.sort_by_key(|e| matches!(e.command, Command::RemoveCurve { .. }));
    for e in edits {
        ed.apply(e);
    }
}

fn selection_tools(ed: &mut Editing, ui: &mut egui::Ui) {
    let Some(ci) = ed.selection.focus else {
        return;
    };
    let Some(item) = ed.doc.doc().curves.get(ci) else {
        return;
    };
    let AnyCurve::Bezier { bezier } = &item.curve else {
        return;
    };
    let (insert_key, elevate_key) = if ui.ctx().egui_wants_keyboard_input() {
        (false, false)
    } else {
        ui.input(|i| (i.key_pressed(egui::Key::I), i.key_pressed(egui::Key::E)))
    };
    let mut edit = None;
    ui.horizontal(|ui| {
        ui.label(format!("degree {}", bezier.degree()));
        let after = ed.selection.points_of(ci).into_iter().max();
        let can_insert = after.and_then(|i| with_point_after(bezier, i));
        if (ui
            .add_enabled(can_insert.is_some(), egui::Button::new("Insert point"))
            .clicked()
            || insert_key)
            && let Some(nb) = can_insert
        {
            edit = Some((nb, "Insert point"));
        }
        let elevated = bezier.elevate();
        let can_elevate = elevated.degree() <= crate::geom::bezier::MAX_DEGREE;
        if (ui
            .add_enabled(can_elevate, egui::Button::new("Elevate degree"))
            .clicked()
            || elevate_key)
            && can_elevate
        {
            edit = Some((elevated, "Elevate degree"));
        }
    });
    if let Some((nb, label)) = edit {
        let before = item.curve.clone();
        ed.apply(Edit {
            command: Command::SetCurve {
                curve: ci,
                before,
                after: nb.into(),
            },
            kind: EditKind::Discrete,
            label,
        });
    }
}

fn overlays(doc: &mut DocState, theme: ThemeKind, ui: &mut egui::Ui) -> PanelOut {
    let mut out = PanelOut::default();
    ui.heading("Overlays");
    let pal = Palette::of(theme);
    let before = doc.doc().overlays.clone();
    let mut o = before.clone();
    let mut gesture = None;
    let mut stopped = false;
    for id in OverlayId::ALL {
        ui.horizontal(|ui| {
            legend_swatch(ui, to_color32(pal.overlay(id)));
            let mut on = id.get(&o);
            if ui.checkbox(&mut on, id.label()).changed() {
                id.set(&mut o, on);
            }
        });
        if id == OverlayId::CurvatureComb && o.curvature_comb {
            ui.indent("comb", |ui| {
                let r1 = ui.add(
                    egui::Slider::new(&mut o.comb_scale, 0.01..=1.0)
                        .logarithmic(true)
                        .text("scale"),
                );
                let r2 = ui.add(
                    egui::Slider::new(&mut o.comb_density, 10..=2000)
                        .logarithmic(true)
                        .text("density"),
                );
                if r1.dragged() || r2.dragged() {
                    gesture = Some(ui.scope_id().with("comb").value());
                }
                stopped |= r1.drag_stopped() || r2.drag_stopped();
            });
        }
        if id == OverlayId::OsculatingConic && o.osculating_conic {
            ui.indent("osc", |ui| {
                let r = ui
                    .add(egui::Slider::new(&mut o.osculating_at, 0.0..=1.0).text("at (fraction)"));
                if r.dragged() {
                    gesture = Some(ui.scope_id().with("osc").value());
                }
                stopped |= r.drag_stopped();
            });
        }
        if id == OverlayId::DiscreteConics && o.discrete_conics {
            ui.indent("dconics", |ui| {
                ui.add(
                    egui::Slider::new(&mut o.discrete_conic_index, 1..=400)
                        .text("vertex i (when not hovering)"),
                );
            });
        }
        if id == OverlayId::Chaikin && o.chaikin_levels > 0 {
            ui.indent("chaikin", |ui| {
                ui.add(egui::Slider::new(&mut o.chaikin_levels, 1..=6).text("levels"));
            });
        }
    }
    ui.horizontal(|ui| {
        legend_swatch(ui, to_color32(pal.sextactic));
        ui.label("sextactic point (diamond)");
    });
    if o.fit {
        ui.horizontal_wrapped(|ui| {
            for t in [
                ArcType::Parabola,
                ArcType::Ellipse,
                ArcType::Hyperbola,
                ArcType::Line,
            ] {
                legend_swatch(ui, to_color32(pal.arc(t)));
                ui.label(format!("{t:?}").to_lowercase());
            }
        });
    }
    if o != before {
        let kind = gesture.map_or(EditKind::Discrete, EditKind::Gesture);
        out.refused(doc.apply(Edit {
            command: Command::SetOverlays {
                before: Box::new(before),
                after: Box::new(o),
            },
            kind,
            label: "Change overlays",
        }));
    }
    if stopped {
        doc.history_mut().end_gesture();
    }
    out
}

fn polyline_controls(
    doc: &mut DocState,
    focus: Option<usize>,
    cache: &DerivedCache,
    ui: &mut egui::Ui,
) -> PanelOut {
    let mut out = PanelOut::default();
    ui.heading("Polyline parameters");
    let before = doc.doc().polyline.clone();
    let mut p = before.clone();
    let mut dragging = false;
    let r1 = ui.add(
        egui::Slider::new(&mut p.edges, 2..=400)
            .logarithmic(true)
            .text("n (edges)"),
    );
    let mut auto = p.samples.is_none();
    let mut samples = p
        .samples
        .unwrap_or_else(|| crate::geom::aal::default_samples(p.edges));
    let r2 = ui
        .horizontal(|ui| {
            let r = ui.add_enabled(
                !auto,
                egui::Slider::new(&mut samples, 10..=200_000)
                    .logarithmic(true)
                    .text("samples"),
            );
            ui.checkbox(&mut auto, "auto");
            r
        })
        .inner;
    p.samples = if auto {
        None
    } else {
        Some(samples.max(p.edges + 1))
    };
    let r3 = ui.add(
        egui::Slider::new(&mut p.tolerance, 1e-15..=1e-2)
            .logarithmic(true)
            .text("golden-section tol."),
    );
    let r4 = ui.add(egui::Slider::new(&mut p.skip, 0..=10).text("l (skipped)"));
    for r in [&r1, &r2, &r3, &r4] {
        dragging |= r.dragged();
    }
    let mut split = false;
    if let Some(Some(e)) = focus.and_then(|c| cache.entries.get(c)) {
        if let Some(err) = &e.poly.error {
            let t = super::messages::displayable(ui.ctx(), &err.to_string()).into_owned();
            ui.colored_label(ui.visuals().warn_fg_color, format!("polyline: {t}"));
            // "Split it there": the corners message offers the split (one undo step).
            if matches!(
                err,
                super::derived::DerivedError::Geom(crate::geom::GeomError::Degenerate(
                    crate::geom::Degenerate::AtCorners { .. }
                ))
            ) && ui
                .button("Split at corners")
                .on_hover_text("Each piece between corners becomes a curve with its own polyline")
                .clicked()
            {
                split = true;
            }
        } else if let Some(pl) = &e.polyline {
            ui.small(format!(
                "{} piece(s), ψ = {:.3e}, {} samples, {:.2} ms",
                pl.aal.pieces.len(),
                pl.aal.psi,
                pl.aal.samples,
                e.poly.last_ms()
            ));
        }
    }
    if p != before {
        let kind = if dragging {
            EditKind::Gesture(ui.scope_id().with("polyline").value())
        } else {
            EditKind::Discrete
        };
        out.refused(doc.apply(Edit {
            command: Command::SetPolyline { before, after: p },
            kind,
            label: "Polyline settings",
        }));
    }
    if r1.drag_stopped() || r2.drag_stopped() || r3.drag_stopped() || r4.drag_stopped() {
        doc.history_mut().end_gesture();
    }
    if split {
        out.split_at_corners = focus;
    }
    out
}

fn fit_controls(
    doc: &mut DocState,
    focus: Option<usize>,
    cache: &DerivedCache,
    ui: &mut egui::Ui,
) -> PanelOut {
    let mut out = PanelOut::default();
    ui.heading("Spline fit");
    let before = doc.doc().fit.clone();
    let mut f = before.clone();
    ui.horizontal(|ui| {
        ui.radio_value(&mut f.kind, FitKind::Parabolic, "parabolic");
        ui.radio_value(&mut f.kind, FitKind::Conic, "conic");
    });
    // Relative: a fraction of the bounding-box diagonal; absolute: document units.
    let range = if f.relative { 1e-8..=1e-1 } else { 1e-8..=1e4 };
    let r = ui.add(
        egui::Slider::new(&mut f.epsilon, range)
            .logarithmic(true)
            .text("ε"),
    );
    ui.checkbox(&mut f.relative, "ε relative to the curve's size");
    if let Some(Some(e)) = focus.and_then(|c| cache.entries.get(c)) {
        if let Some(err) = &e.fit.error {
            let t = super::messages::displayable(ui.ctx(), &err.to_string()).into_owned();
            ui.colored_label(ui.visuals().warn_fg_color, format!("fit: {t}"));
        }
        if let Some(fd) = e.fit() {
            let sp = &fd.spline;
            ui.monospace(format!(
                "arcs: {}   predicted: {} ({:.2})\nmax error: {:.3e}  (ε = {:.3e})",
                sp.count, sp.predicted.rounded, sp.predicted.real, sp.max_hausdorff, sp.tolerance
            ));
            if e.fit.pending() {
                ui.small("recomputing…");
            }
        } else if doc.doc().overlays.fit && e.fit.pending() {
            ui.small("computing the fit…");
        } else if !doc.doc().overlays.fit {
            ui.small("Switch the fit overlay on to compute it.");
        }
    }
    if f != before {
        let kind = if r.dragged() {
            EditKind::Gesture(ui.scope_id().with("fit").value())
        } else {
            EditKind::Discrete
        };
        out.refused(doc.apply(Edit {
            command: Command::SetFit { before, after: f },
            kind,
            label: "Fit settings",
        }));
    }
    if r.drag_stopped() {
        doc.history_mut().end_gesture();
    }
    out
}

fn readouts(r: Readouts, ui: &mut egui::Ui) -> PanelOut {
    let mut out = PanelOut::default();
    let Readouts {
        doc,
        selection,
        cache,
        hover,
    } = r;
    let Some(ci) = selection.focus else {
        return out;
    };
    ui.separator();
    // The read-outs name the curve they show (the focus: the last curve clicked).
    let name = doc
        .curves
        .get(ci)
        .map(|it| it.name.clone())
        .unwrap_or_default();
    ui.heading(format!("Read-outs: {name}"));
    let n_sel = selection.touched().len();
    if n_sel > 1 {
        ui.label(format!("({n_sel} curves selected; this one shown)"));
    }
    let mut restore = None;
    if let Some(item) = doc.curves.get(ci)
        && let AnyCurve::BSpline { bspline } = &item.curve
    {
        let broken = super::scene::broken_joints(bspline);
        let infl = super::scene::inflection_joints(bspline).len();
        let jump = bspline.max_jump_off_inflections().unwrap_or(f64::NAN);
        let at_inflections = match infl {
            0 => String::new(),
            1 => " but its inflection joint".into(),
            n => format!(" but its {n} inflection joints"),
        };
        if infl > 0 {
            ui.small(
                "At an inflection joint the curvature changes sign: the spans are parabolas, \
                 and the affine arc length polylines of the pieces on either side meet there \
                 (Käferböck 4.4).",
            );
        }
        if broken.is_empty() {
            ui.label(format!(
                "B-spline: curvature continuous at every joint{at_inflections} (max jump {jump:.1e})"
            ));
        } else {
            ui.colored_label(
                ui.visuals().warn_fg_color,
                format!(
                    "B-spline: not curvature continuous at {} joint(s) (ringed; max jump \
                     {jump:.1e}){}",
                    broken.len(),
                    if infl > 0 {
                        format!("; {infl} inflection joint(s)")
                    } else {
                        String::new()
                    }
                ),
            );
            if ui.button("Restore AAL (re-fit)").clicked() {
                match super::tools::pencil::restore_aal(bspline) {
                    Ok(nb) => restore = Some((item.curve.clone(), nb)),
                    Err(e) => out.status = Some(format!("cannot re-fit: {e}")),
                }
            }
        }
    }
    if let Some((before, nb)) = restore {
        out.edit = Some(Edit {
            command: Command::SetCurve {
                curve: ci,
                before,
                after: nb.into(),
            },
            kind: EditKind::Discrete,
            label: "Restore AAL",
        });
    }
    let Some(Some(e)) = cache.entries.get(ci) else {
        return out;
    };
    ui.label(format!(
        "inflections {}, sextactic points {}",
        e.smooth.inflections.len(),
        e.smooth.sextactic.len()
    ));
    if let Some(p) = &e.polyline {
        ui.label(format!(
            "polyline: {} vertices, affine length {:.6}",
            p.vertices.len(),
            p.r.last().copied().unwrap_or(0.0)
        ));
    }
    if let Some(o) = &cache.osculating {
        ui.label(format!("osculating conic at t = {:.4}", o.t));
        ui.monospace(format!(
            "κ = {:.6}\nradius = {:.6}\nk = {:.6}\ntype: {}",
            o.kappa,
            o.radius,
            o.k,
            o.kind
                .map_or("— (inflection)".to_string(), |k| k.to_string())
        ));
    }
    if let Some(dc) = &cache.discrete_conics
        && let Ok(k) = dc.conics.curvatures()
    {
        ui.label(format!(
            "discrete conics at vertex {} (inner dotted, outer solid, middle dashed)",
            dc.index
        ));
        ui.monospace(format!(
            "k_i = {:.6}  A = {:.4e}\nκ^i = {:.6}\nκ^o = {:.6}\nκ^m = {:.6}",
            dc.conics.quad.k, dc.conics.quad.a, k.inner, k.outer, k.middle
        ));
    }
    if let Some((ci, ai)) = hover.arc
        && let Some(Some(e)) = cache.entries.get(ci)
        && let Some(a) = e.fit().and_then(|f| f.spline.arcs.get(ai))
    {
        ui.monospace(format!(
            "hovered arc {ai}: {:?}, Hausdorff {:.3e}",
            a.arc_type, a.hausdorff
        ));
    }
    if let Some(h) = hover.link
        && let Some(Some(e)) = cache.entries.get(h.curve)
        && let Some(s) = e
            .smooth
            .samples
            .iter()
            .min_by(|a, b| (a.t - h.t).abs().total_cmp(&(b.t - h.t).abs()))
    {
        ui.monospace(format!(
            "hover: t = {:.4}  κ = {:.4}  k = {:.4}",
            s.t, s.kappa, s.k
        ));
    }
    out
}

/// The keyboard shortcut help window.
pub fn help_window(show: &mut bool, ctx: &egui::Context) {
    let mut open = *show;
    egui::Window::new("Keyboard shortcuts")
        .open(&mut open)
        .show(ctx, |ui| {
            egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                for (k, what) in SHORTCUTS {
                    ui.monospace(*k);
                    ui.label(*what);
                    ui.end_row();
                }
            });
        });
    *show = open;
}

/// The status bar's zoom: three decimals where they say something, else scientific notation (the
/// zoom runs from 1e-6 to 1e12 px/unit; "0.000" at the far end said nothing).
fn zoom_text(zoom: f64) -> String {
    if (0.01..1e6).contains(&zoom) {
        format!("zoom {zoom:.3} px/unit")
    } else {
        format!("zoom {zoom:.3e} px/unit")
    }
}

#[cfg(test)]
mod zoom_text_tests {
    use super::zoom_text;

    #[test]
    fn both_ends_of_the_zoom_range_read_as_numbers() {
        assert_eq!(zoom_text(16.2071), "zoom 16.207 px/unit");
        assert_eq!(zoom_text(1e-6), "zoom 1.000e-6 px/unit");
        assert_eq!(zoom_text(1e12), "zoom 1.000e12 px/unit");
        assert_eq!(zoom_text(0.004), "zoom 4.000e-3 px/unit");
    }
}

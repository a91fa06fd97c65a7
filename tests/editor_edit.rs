//! Issue 17 (editing like a vector editor), driven through egui_kittest with the wgpu renderer on
//! the software adapter: node types on paths, the selection across curves, numeric editing,
//! snapping, and every Edit-menu command with its shortcut, each one undo step.
#![cfg(feature = "gui")]

use conica::app::document::{CurveItem, Document, NodeKind};
use conica::app::editor::EditorApp;
use conica::app::editor::actions::Action;
use conica::geom::path::Path;
use conica::geom::{AnyCurve, Bezier};
use egui::accesskit::Role;
use egui::{Event, Modifiers, PointerButton, Pos2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use glam::DVec2;

fn harness(app: EditorApp) -> Harness<'static, EditorApp> {
    harness_sized(app, 800.0)
}

fn harness_sized(app: EditorApp, height: f32) -> Harness<'static, EditorApp> {
    harness_stepped(app, height, 0.25)
}

/// A harness whose frames are `step_dt` seconds apart (kittest runs one frame per event: a
/// double click needs frames closer than egui's 0.3 s double-click delay).
fn harness_stepped(app: EditorApp, height: f32, step_dt: f32) -> Harness<'static, EditorApp> {
    let render_state = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    let mut app = app;
    app.install_renderer(&render_state);
    app.settings.show_plots = false;
    let renderer = egui_kittest::wgpu::WgpuTestRenderer::from_render_state(render_state);
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, height))
        .with_pixels_per_point(1.0)
        .with_max_steps(40)
        .with_step_dt(step_dt)
        .renderer(renderer)
        .build_ui_state(|ui, app: &mut EditorApp| app.show(ui), app);
    h.run_steps(3);
    h
}

fn screen(h: &Harness<'static, EditorApp>, p: DVec2) -> Pos2 {
    h.state().view.last.expect("canvas shown").pos_on_screen(p)
}

fn doc_at(h: &Harness<'static, EditorApp>, p: Pos2) -> DVec2 {
    h.state().view.last.expect("canvas shown").pos_in_doc(p)
}

fn button(h: &mut Harness<'static, EditorApp>, p: Pos2, pressed: bool, modifiers: Modifiers) {
    h.event(Event::PointerButton {
        pos: p,
        button: PointerButton::Primary,
        pressed,
        modifiers,
    });
}

fn click(h: &mut Harness<'static, EditorApp>, p: Pos2) {
    h.hover_at(p);
    h.run_steps(1);
    button(h, p, true, Modifiers::NONE);
    h.run_steps(1);
    button(h, p, false, Modifiers::NONE);
    h.run_steps(2);
}

/// A drag from a to b in `n` moves, with `modifiers` held.
fn drag_with(
    h: &mut Harness<'static, EditorApp>,
    a: Pos2,
    b: Pos2,
    n: usize,
    modifiers: Modifiers,
) {
    h.event(Event::ModifiersChanged(modifiers));
    h.hover_at(a);
    h.run_steps(1);
    button(h, a, true, modifiers);
    h.run_steps(1);
    for k in 1..=n {
        let f = k as f32 / n as f32;
        h.hover_at(a + (b - a) * f);
        h.run_steps(1);
    }
    button(h, b, false, modifiers);
    h.run_steps(1);
    h.event(Event::ModifiersChanged(Modifiers::NONE));
    h.run_steps(2);
}

fn drag(h: &mut Harness<'static, EditorApp>, a: Pos2, b: Pos2, n: usize) {
    drag_with(h, a, b, n, Modifiers::NONE);
}

fn points(h: &Harness<'static, EditorApp>, ci: usize) -> Vec<DVec2> {
    h.state().doc().curves[ci].curve.control_points()
}

/// A path of two cubics meeting at anchor (0, 0) (control point 3) whose handles 2 and 4 are
/// collinear with lengths 3 and 5: a smooth node by its geometry.
fn smooth_path_doc() -> Document {
    let v = DVec2::new;
    let dir = v(0.8, 0.6);
    let a = v(0.0, 0.0);
    let s1 = Bezier::new(vec![v(-10.0, -4.0), v(-8.0, 3.0), a - 3.0 * dir, a]).expect("c1");
    let s2 = Bezier::new(vec![a, a + 5.0 * dir, v(8.0, -3.0), v(10.0, 2.0)]).expect("c2");
    let path = Path::from_beziers(vec![s1, s2], false).expect("path");
    let mut doc = Document::default();
    doc.overlays.aal_polyline = false;
    doc.overlays.fit = false;
    doc.overlays.control_polygon = true;
    doc.curves.push(CurveItem::new("smooth path", path.into()));
    doc
}

fn collinearity(a: DVec2, h1: DVec2, h2: DVec2) -> f64 {
    let (u, v) = (h1 - a, h2 - a);
    u.perp_dot(v).abs() / (u.length() * v.length())
}

/// Issue 17 test 1: dragging one handle of a smooth node turns the other (the three points
/// collinear to 1e-12, the other handle's length kept); symmetric keeps both lengths equal;
/// corner moves one handle only; Alt breaks a smooth pair (the node becomes a corner). Each drag
/// and each type change is one undo step.
#[test]
fn node_types_drive_the_opposite_handle() {
    let mut h = harness(EditorApp::new(smooth_path_doc(), None));
    let p0 = points(&h, 0);
    let (a, opp_len) = (p0[3], (p0[4] - p0[3]).length());
    // The inferred node type is smooth: the anchor is drawn as a circle.
    assert_eq!(
        conica::app::editor::scene::marker_shapes(&h.state().doc().curves[0])[3].0,
        conica::render::MarkerShape::Circle
    );

    // Smooth: drag handle 2.
    let undo0 = h.state().history().undo_len();
    let from = screen(&h, p0[2]);
    let to = from + egui::vec2(-25.0, 40.0);
    drag(&mut h, from, to, 5);
    let p1 = points(&h, 0);
    let want = p0[2] + (doc_at(&h, to) - doc_at(&h, from));
    assert!(
        (p1[2] - want).length() < 1e-9,
        "the handle follows the pointer"
    );
    assert_eq!(p1[3], a, "the anchor stays");
    assert!(collinearity(a, p1[2], p1[4]) <= 1e-12, "collinear");
    assert!((p1[2] - a).dot(p1[4] - a) < 0.0, "on opposite sides");
    assert!(
        ((p1[4] - a).length() - opp_len).abs() <= 1e-12 * opp_len,
        "the other handle keeps its length"
    );
    assert_ne!(p1[4], p0[4], "the other handle turned");
    assert_eq!(
        h.state().history().undo_len(),
        undo0 + 1,
        "one drag, one step"
    );

    // Symmetric: select the anchor, Shift+Y (the handles become mirror images), then drag.
    let at = screen(&h, a);
    click(&mut h, at);
    assert!(h.state().selection.has_point(0, 3));
    h.key_press_modifiers(Modifiers::SHIFT, egui::Key::Y);
    h.run_steps(2);
    assert_eq!(h.state().doc().curves[0].nodes[1], NodeKind::Symmetric);
    assert_eq!(h.state().history().undo_len(), undo0 + 2);
    let p2 = points(&h, 0);
    assert!(((p2[2] - a).length() - (p2[4] - a).length()).abs() < 1e-12);
    let from = screen(&h, p2[4]);
    drag(&mut h, from, from + egui::vec2(30.0, 10.0), 4);
    let p3 = points(&h, 0);
    assert_eq!(p3[2], 2.0 * a - p3[4], "mirrored");
    assert_eq!(h.state().history().undo_len(), undo0 + 3);

    // Corner: Shift+C, then a drag moves one handle only.
    let at = screen(&h, a);
    click(&mut h, at);
    h.key_press_modifiers(Modifiers::SHIFT, egui::Key::C);
    h.run_steps(2);
    assert_eq!(h.state().doc().curves[0].nodes[1], NodeKind::Corner);
    let from = screen(&h, p3[4]);
    drag(&mut h, from, from + egui::vec2(0.0, 30.0), 3);
    let p4 = points(&h, 0);
    assert_eq!(p4[2], p3[2], "a corner's other handle stays");
    assert_ne!(p4[4], p3[4]);

    // Alt breaks a smooth pair: smooth again (Shift+S aligns), then an Alt drag.
    let at = screen(&h, a);
    click(&mut h, at);
    h.key_press_modifiers(Modifiers::SHIFT, egui::Key::S);
    h.run_steps(2);
    assert_eq!(h.state().doc().curves[0].nodes[1], NodeKind::Smooth);
    let p5 = points(&h, 0);
    assert!(
        collinearity(a, p5[2], p5[4]) <= 1e-12,
        "Shift+S aligns the handles"
    );
    let steps = h.state().history().undo_len();
    let from = screen(&h, p5[2]);
    drag_with(
        &mut h,
        from,
        from + egui::vec2(0.0, -35.0),
        3,
        Modifiers::ALT,
    );
    let p6 = points(&h, 0);
    assert_eq!(p6[4], p5[4], "Alt: the other handle stays");
    assert_eq!(h.state().doc().curves[0].nodes[1], NodeKind::Corner);
    assert_eq!(h.state().history().undo_len(), steps + 1);
    // One undo brings back the smooth node and its handle together.
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(points(&h, 0), p5);
    assert_eq!(h.state().doc().curves[0].nodes[1], NodeKind::Smooth);
}

fn three_curves_doc() -> Document {
    let mut doc = Document::default();
    doc.overlays.aal_polyline = false;
    doc.overlays.fit = false;
    doc.overlays.control_polygon = true;
    for k in 0..3 {
        let dx = 12.0 * f64::from(k);
        let b = Bezier::new(vec![
            DVec2::new(dx, 0.0),
            DVec2::new(dx + 3.0, 6.0),
            DVec2::new(dx + 6.0, -2.0),
            DVec2::new(dx + 9.0, 1.0),
        ])
        .expect("bezier");
        doc.curves.push(CurveItem::new(format!("c{k}"), b.into()));
    }
    doc
}

/// Issue 17 test 2: a box over three curves selects the points of all three (those inside the
/// box on screen); Ctrl+A then Delete empties the document in one undo step, and undo brings it
/// back exactly.
#[test]
fn box_select_across_curves_select_all_delete_and_undo() {
    let mut h = harness(EditorApp::new(three_curves_doc(), None));
    let before = h.state().doc().clone();
    // A band through the lower half of every curve, starting and ending on empty canvas.
    let xf = h.state().view.last.expect("canvas");
    let lo = screen(&h, DVec2::new(-0.5, 1.5));
    let hi = screen(&h, DVec2::new(33.5, -3.0));
    assert!(
        xf.rect.contains(lo) && xf.rect.contains(hi),
        "the band is on the canvas"
    );
    let band = egui::Rect::from_two_pos(lo, hi);
    drag(&mut h, lo, hi, 5);
    let mut want = Vec::new();
    for (ci, it) in before.curves.iter().enumerate() {
        for (i, p) in it.curve.control_points().iter().enumerate() {
            if band.contains(xf.pos_on_screen(*p)) {
                want.push((ci, i));
            }
        }
    }
    let got: Vec<(usize, usize)> = h.state().selection.points().collect();
    assert_eq!(got, want);
    for ci in 0..3 {
        assert!(
            got.iter().any(|&(c, _)| c == ci),
            "curve {ci} has points in the box"
        );
    }
    assert_eq!(h.state().doc(), &before, "a box drag moves nothing");

    // Ctrl+A selects every curve; Delete removes them all in one step; undo restores exactly.
    let steps = h.state().history().undo_len();
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::A);
    h.run_steps(1);
    assert_eq!(
        h.state().selection.curves().collect::<Vec<_>>(),
        vec![0, 1, 2]
    );
    h.key_press(egui::Key::Delete);
    h.run_steps(2);
    assert!(h.state().doc().curves.is_empty());
    assert_eq!(h.state().history().undo_len(), steps + 1);
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(
        h.state().doc(),
        &before,
        "undo restores the document exactly"
    );
    // Esc deselects.
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::A);
    h.run_steps(1);
    assert!(!h.state().selection.is_empty());
    h.key_press(egui::Key::Escape);
    h.run_steps(1);
    assert!(h.state().selection.is_empty());
}

/// Issue 17 test 6: typing x and y of the selected point moves it exactly there (one undo step
/// each); with snapping on, a dragged point lands exactly on a node of the canvas's grid.
#[test]
fn numeric_edit_is_exact_and_snapping_lands_on_the_grid() {
    let mut h = harness(EditorApp::new(three_curves_doc(), None));
    let p = points(&h, 1)[2];
    let at = screen(&h, p);
    click(&mut h, at);
    assert!(h.state().selection.has_point(1, 2));
    let steps = h.state().history().undo_len();
    h.get_by_label("x:").set_value_accesskit(17.125_432_1);
    h.run_steps(2);
    h.get_by_label("y:").set_value_accesskit(-3.000_000_7);
    h.run_steps(2);
    let q = points(&h, 1)[2];
    assert_eq!(q, DVec2::new(17.125_432_1, -3.000_000_7));
    assert_eq!(h.state().history().undo_len(), steps + 2);
    for (i, (a, b)) in points(&h, 1)
        .iter()
        .zip(h.state().doc().curves[1].curve.control_points())
        .enumerate()
    {
        assert_eq!(*a, b, "point {i}");
    }

    // Snapping: Shift+G turns it on; a drag ends exactly on a grid node of the spacing the
    // canvas draws (render::grid_spacing at this zoom, 12 px minimum).
    h.key_press_modifiers(Modifiers::SHIFT, egui::Key::G);
    h.run_steps(1);
    assert!(h.state().settings.snap);
    let from = screen(&h, q);
    drag(&mut h, from, from + egui::vec2(23.3, -17.7), 4);
    let r = points(&h, 1)[2];
    let s = conica::render::grid_spacing(h.state().view.zoom(), 12.0);
    assert_eq!(r.x, (r.x / s).round() * s, "x on the grid (spacing {s})");
    assert_eq!(r.y, (r.y / s).round() * s, "y on the grid (spacing {s})");
    assert!((r - q).length() > 0.0, "it moved");
}

/// Issue 17 test 7: every Edit-menu command is in the menu with its shortcut shown, and each
/// that changes the document is one undo step.
#[test]
fn every_edit_command_is_in_the_menu_with_its_shortcut() {
    let mut h = harness(EditorApp::new(smooth_path_doc(), None));
    h.get_by_label("Edit").click();
    h.run_steps(2);
    let ctx = h.ctx.clone();
    for a in Action::ALL {
        // A menu button's accessible label is its text and its shortcut text.
        let sc = ctx.format_shortcut(&a.shortcut());
        assert!(!sc.is_empty(), "{a:?} has a shortcut");
        let label = format!("{} {sc}", a.label());
        assert!(
            h.query_by_role_and_label(Role::Button, &label).is_some(),
            "the Edit menu has \"{label}\""
        );
    }
    h.key_press(egui::Key::Escape);
    h.run_steps(1);
    // One undo step each: select the anchor, run each node type from the menu.
    let a = points(&h, 0)[3];
    let at = screen(&h, a);
    click(&mut h, at);
    for a in Action::NODES {
        let steps = h.state().history().undo_len();
        h.get_by_label("Edit").click();
        h.run_steps(2);
        let sc = h.ctx.format_shortcut(&a.shortcut());
        h.get_by_role_and_label(Role::Button, &format!("{} {sc}", a.label()))
            .click();
        h.run_steps(2);
        assert_eq!(h.state().history().undo_len(), steps + 1, "{a:?}: one step");
    }
    assert_eq!(h.state().doc().curves[0].nodes[1], NodeKind::Symmetric);
    assert!(matches!(
        h.state().doc().curves[0].curve,
        AnyCurve::Path { .. }
    ));
}

/// The cubic control points of SVG path data, read by `svgtypes` (an independent parser), y
/// negated back into document coordinates.
fn svgtypes_cubics(text: &str) -> Vec<[DVec2; 4]> {
    use svgtypes::SimplePathSegment as S;
    let mut out = Vec::new();
    let mut at = DVec2::ZERO;
    for seg in svgtypes::SimplifyingPathParser::from(text) {
        match seg.expect("valid path data") {
            S::MoveTo { x, y } | S::LineTo { x, y } => at = DVec2::new(x, -y),
            S::CurveTo {
                x1,
                y1,
                x2,
                y2,
                x,
                y,
            } => {
                let q = [
                    at,
                    DVec2::new(x1, -y1),
                    DVec2::new(x2, -y2),
                    DVec2::new(x, -y),
                ];
                at = q[3];
                out.push(q);
            }
            other => panic!("unexpected segment {other:?}"),
        }
    }
    out
}

/// Issue 17 test 4 through the window: Ctrl+C (the platform's Copy event) puts the selected
/// curve on the clipboard as SVG path data that `svgtypes` reads back to the same points within
/// 1e-9; Ctrl+V (a Paste event with that text) adds an identical curve offset by the paste step
/// (10 px right and down); pasting an SVG `<path>` element's text adds its curve. Each paste is
/// one undo step.
#[test]
fn copy_paste_through_the_system_clipboard() {
    let mut h = harness(EditorApp::new(three_curves_doc(), None));
    let original = points(&h, 1);
    // Select curve 1 by clicking its drawing (between its control points).
    let on_curve = {
        let AnyCurve::Bezier { bezier } = &h.state().doc().curves[1].curve else {
            panic!("bezier")
        };
        conica::geom::ParamCurve::eval(bezier, 0.5)
    };
    let at = screen(&h, on_curve);
    click(&mut h, at);
    assert!(
        h.state().selection.has_curve(1),
        "the click selects curve 1 whole"
    );
    h.event(Event::Copy);
    h.run_steps(2);
    let text = h.state().clipboard_text.clone().expect("copied");
    let cubics = svgtypes_cubics(&text);
    assert_eq!(cubics.len(), 1);
    for (p, q) in cubics[0].iter().zip(&original) {
        assert!((*p - *q).length() <= 1e-9, "{p} vs {q}");
    }

    let steps = h.state().history().undo_len();
    let zoom = h.state().view.zoom();
    h.event(Event::Paste(text.clone()));
    h.run_steps(2);
    assert_eq!(h.state().doc().curves.len(), 4);
    assert_eq!(h.state().history().undo_len(), steps + 1);
    let off = DVec2::new(10.0, -10.0) / zoom;
    for (p, q) in points(&h, 3).iter().zip(&original) {
        assert!((*p - (*q + off)).length() <= 1e-12, "{p} vs {q} + {off}");
    }
    assert!(
        h.state().selection.has_curve(3),
        "the pasted curve is selected"
    );

    // An SVG element from another program: placed where its coordinates say (y flipped).
    h.event(Event::Paste(
        "<path d=\"M 0 0 C 10 20 30 20 40 0\" style=\"fill:none\"/>".into(),
    ));
    h.run_steps(2);
    assert_eq!(h.state().doc().curves.len(), 5);
    let want = [
        DVec2::new(0.0, 0.0),
        DVec2::new(10.0, -20.0),
        DVec2::new(30.0, -20.0),
        DVec2::new(40.0, 0.0),
    ];
    assert_eq!(points(&h, 4), want.to_vec());
    // Undo takes the two pastes back, one step each.
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(1);
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(1);
    assert_eq!(*h.state().doc(), three_curves_doc());
}

/// A path of three cubics meeting at two corners.
fn cornered_path_doc() -> Document {
    let v = DVec2::new;
    let s1 = Bezier::new(vec![v(0.0, 0.0), v(1.0, 2.0), v(3.0, 3.0), v(4.0, 1.0)]).expect("c");
    let s2 = Bezier::new(vec![v(4.0, 1.0), v(6.0, 2.0), v(7.0, -1.0), v(8.0, 0.0)]).expect("c");
    let s3 = Bezier::new(vec![v(8.0, 0.0), v(8.5, 3.0), v(10.0, 2.0), v(12.0, 3.0)]).expect("c");
    let path = Path::from_beziers(vec![s1, s2, s3], false).expect("path");
    let mut doc = Document::default();
    doc.overlays.aal_polyline = true;
    doc.overlays.fit = false;
    doc.curves.push(CurveItem::new("cornered", path.into()));
    doc
}

fn settle(h: &mut Harness<'static, EditorApp>) {
    // Until the background jobs are done, however long a loaded machine takes (a count of 200
    // steps gave up under a load of 12 and left a polyline missing); a job that never finishes
    // fails the test.
    let t0 = std::time::Instant::now();
    loop {
        h.run_steps(1);
        if !h.state().cache.pending() {
            break;
        }
        assert!(
            t0.elapsed().as_secs() < 120,
            "background jobs never finished"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

/// Issue 17 test 3 through the window: the polyline's corners message has "Split at corners";
/// a path with k = 2 corners becomes k + 1 = 3 curves, each with its affine arc length
/// polyline, in one undo step; joining the pieces (Ctrl+J, two at a time) gives the path back.
#[test]
fn split_at_corners_from_the_message_and_join_back() {
    // Tall enough for the side panel's polyline message to be in view.
    let mut h = harness_sized(EditorApp::new(cornered_path_doc(), None), 1300.0);
    settle(&mut h);
    let original = h.state().doc().curves[0].curve.clone();
    assert!(
        h.state().cache.entries[0]
            .as_ref()
            .expect("entry")
            .poly
            .error
            .is_some()
    );
    let steps = h.state().history().undo_len();
    // The side panel's message and the canvas note both offer it; either acts on this curve.
    h.get_all_by_label("Split at corners")
        .next()
        .expect("a Split at corners button")
        .click();
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(
        h.state().doc().curves.len(),
        3,
        "two corners: three pieces ({:?})",
        h.state().status
    );
    assert_eq!(h.state().history().undo_len(), steps + 1, "one undo step");
    for (i, e) in h.state().cache.entries.iter().enumerate() {
        let e = e.as_ref().expect("entry");
        assert!(
            e.polyline.is_some(),
            "piece {i} has its polyline: {:?}",
            e.poly.error
        );
    }
    // Join pieces 0 and 1, then the result and the last piece: the path comes back exactly.
    for _ in 0..2 {
        h.key_press(egui::Key::Escape);
        h.run_steps(1);
        let doc = h.state().doc().clone();
        for (k, ci) in [0usize, 1].into_iter().enumerate() {
            let AnyCurve::Path { path } = &doc.curves[ci].curve else {
                panic!("path")
            };
            let mid = conica::geom::ParamCurve::eval(path, 0.5);
            let at = screen(&h, mid);
            if k == 0 {
                click(&mut h, at);
            } else {
                h.hover_at(at);
                h.run_steps(1);
                h.event(Event::ModifiersChanged(Modifiers::SHIFT));
                button(&mut h, at, true, Modifiers::SHIFT);
                h.run_steps(1);
                button(&mut h, at, false, Modifiers::SHIFT);
                h.run_steps(1);
                h.event(Event::ModifiersChanged(Modifiers::NONE));
                h.run_steps(2);
            }
        }
        assert_eq!(h.state().selection.curves().collect::<Vec<_>>(), vec![0, 1]);
        let before = h.state().history().undo_len();
        h.key_press_modifiers(Modifiers::COMMAND, egui::Key::J);
        h.run_steps(2);
        assert_eq!(
            h.state().history().undo_len(),
            before + 1,
            "a join is one step"
        );
    }
    assert_eq!(h.state().doc().curves.len(), 1);
    assert_eq!(
        h.state().doc().curves[0].curve,
        original,
        "joined back exactly"
    );
}

/// Issue 17 test 5 through the window: Ctrl+[ four times (rotate by 90°) is the identity to
/// 1e-12; a map with det = 1 typed into the Transform window leaves every curve's affine arc
/// length unchanged to 1e-9 relative and maps the polyline's vertices onto the transformed
/// curve's polyline; each transform is one undo step.
#[test]
fn transforms_rotate_and_equi_affine_map() {
    let mut h = harness(EditorApp::new(
        conica::app::editor::default_document(),
        None,
    ));
    settle(&mut h);
    let before = h.state().doc().clone();
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::A);
    h.run_steps(1);
    let steps = h.state().history().undo_len();
    for _ in 0..4 {
        h.key_press_modifiers(Modifiers::COMMAND, egui::Key::OpenBracket);
        h.run_steps(1);
    }
    assert_eq!(
        h.state().history().undo_len(),
        steps + 4,
        "one step per rotation"
    );
    for (a, b) in h.state().doc().curves.iter().zip(&before.curves) {
        for (p, q) in a
            .curve
            .control_points()
            .iter()
            .zip(b.curve.control_points())
        {
            assert!(
                (*p - q).length() <= 1e-12 * q.length().max(1.0),
                "{p} vs {q}"
            );
        }
    }
    let doc0 = h.state().doc().clone();
    let poly0: Vec<Vec<DVec2>> = h
        .state()
        .cache
        .entries
        .iter()
        .map(|e| {
            e.as_ref()
                .and_then(|e| e.polyline.clone())
                .expect("polyline")
                .vertices
                .clone()
        })
        .collect();
    // det [[2, 1], [3, 2]] = 1.
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, egui::Key::M);
    h.run_steps(2);
    let centre = h.state().selection_centre().expect("centre");
    for (name, v) in [("a:", 2.0), ("b:", 1.0), ("c:", 3.0), ("d:", 2.0)] {
        h.get_by_label(name).set_value_accesskit(v);
        h.run_steps(1);
    }
    assert!(
        h.query_by_label_contains("equi-affine: both unchanged")
            .is_some(),
        "the read-out says the affine length and curvature stay"
    );
    h.get_by_label("Apply matrix").click();
    h.run_steps(2);
    settle(&mut h);
    let a = glam::DMat2::from_cols(DVec2::new(2.0, 3.0), DVec2::new(1.0, 2.0));
    let map = |p: DVec2| centre + a * (p - centre);
    for (ci, (it, old)) in h.state().doc().curves.iter().zip(&doc0.curves).enumerate() {
        let l1 = conica::geom::invariants::total_affine_arc_length(&it.curve, 0.0, 1.0, 1e-12);
        let l0 = conica::geom::invariants::total_affine_arc_length(&old.curve, 0.0, 1.0, 1e-12);
        assert!(
            (l1 - l0).abs() <= 1e-9 * l0,
            "curve {ci}: affine length {l0} → {l1}"
        );
        let v1 = &h.state().cache.entries[ci]
            .as_ref()
            .and_then(|e| e.polyline.clone())
            .expect("polyline")
            .vertices;
        let size = conica::app::editor::derived::curve_size(&it.curve);
        assert_eq!(v1.len(), poly0[ci].len());
        for (p, q) in v1.iter().zip(&poly0[ci]) {
            assert!(
                (*p - map(*q)).length() <= 1e-7 * size,
                "curve {ci}: {p} vs A{q}"
            );
        }
    }
}

/// Insert node and line ↔ curve act on the segment after each selected node of a path, each one
/// undo step; a selection with no path node says so and changes nothing. The expected geometry is
/// computed here from the segment's control points (de Casteljau at the midpoint, the chord).
#[test]
fn insert_node_and_segment_kind_act_after_the_selected_node() {
    let doc = smooth_path_doc();
    let AnyCurve::Path { path } = doc.curves[0].curve.clone() else {
        panic!("a path")
    };
    let seg0: Vec<DVec2> = path.segments()[0].points().to_vec();
    let mut h = harness(EditorApp::new(doc.clone(), None));
    h.run();
    // Nothing selected: a message, no change.
    h.state_mut().insert_nodes();
    assert_eq!(h.state().doc(), &doc);
    assert!(
        h.state()
            .status
            .as_deref()
            .is_some_and(|s| s.contains("select a node"))
    );
    // Node 0 selected (its anchor is control point 0): the first segment is split at t = 1/2.
    h.state_mut().selection.select_point(0, 0, false);
    h.state_mut().insert_nodes();
    let AnyCurve::Path { path: p1 } = h.state().doc().curves[0].curve.clone() else {
        panic!("still a path")
    };
    assert_eq!(p1.len(), path.len() + 1);
    let lerp = |a: DVec2, b: DVec2| (a + b) * 0.5;
    let (a, b, c) = (
        lerp(seg0[0], seg0[1]),
        lerp(seg0[1], seg0[2]),
        lerp(seg0[2], seg0[3]),
    );
    let (d, e) = (lerp(a, b), lerp(b, c));
    let mid = lerp(d, e);
    let want_first = [seg0[0], a, d, mid];
    for (got, want) in p1.segments()[0].points().iter().zip(want_first) {
        assert!(got.distance(want) < 1e-12, "{got} vs {want}");
    }
    h.state_mut().undo();
    assert_eq!(h.state().doc(), &doc, "one undo step restores the path");
    // Curve -> line on the segment after node 0: its inner points lie on the chord.
    h.state_mut().selection.select_point(0, 0, false);
    h.state_mut().toggle_segment_kind(false);
    let AnyCurve::Path { path: p2 } = h.state().doc().curves[0].curve.clone() else {
        panic!("still a path")
    };
    let s = p2.segments()[0].points();
    let (s0, s3) = (seg0[0], seg0[3]);
    for q in s {
        let off = (*q - s0).perp_dot(s3 - s0).abs() / (s3 - s0).length();
        assert!(off < 1e-12, "{q} is {off} off the chord");
    }
    assert_eq!(p2.segments()[1].points(), path.segments()[1].points());
    h.state_mut().undo();
    assert_eq!(h.state().doc(), &doc);
}

/// The bounding box of the control points of `doc`'s curves, computed here.
fn control_box(doc: &Document) -> (DVec2, DVec2) {
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for it in &doc.curves {
        for p in it.curve.control_points() {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    (lo, hi)
}

fn all_points(doc: &Document) -> Vec<DVec2> {
    doc.curves
        .iter()
        .flat_map(|it| it.curve.control_points())
        .collect()
}

/// The selection box: dragging its top right corner handle scales the selected curves with the
/// bottom left corner fixed (every point maps by the factors the test computes from the
/// pointer's travel in document units); the rotate handle turns them about the box centre by
/// the angle between the pointer's start and end as seen from the centre (found here with
/// acos and the sign of the cross product); a drag inside the box moves them by the pointer's
/// travel. Each drag is one undo step, and undo restores the curves exactly.
#[test]
fn selection_box_handles_scale_rotate_and_move() {
    use conica::app::editor::tools::transform_box::ROTATE_OFFSET;
    let doc = three_curves_doc();
    let mut h = harness(EditorApp::new(doc.clone(), None));
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::A);
    h.run_steps(2);
    let (lo, hi) = control_box(&doc);
    let before = all_points(&doc);

    // Scale: the top right corner handle, 8 px out along the diagonal (screen y runs down).
    let (sx, sy) = drag_top_right_grip(&mut h, lo, hi, egui::vec2(60.0, -35.0));
    let size = (hi - lo).length();
    for (p, q) in all_points(h.state().doc()).iter().zip(&before) {
        let want = lo + DVec2::new(sx * (q.x - lo.x), sy * (q.y - lo.y));
        assert!((*p - want).length() <= 1e-9 * size, "{p} vs {want}");
    }
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(*h.state().doc(), doc, "undo restores the curves exactly");

    // Rotate: the handle above the middle of the top edge, dragged a quarter of the way round.
    let c = 0.5 * (lo + hi);
    let a = screen(&h, DVec2::new(c.x, hi.y)) - egui::vec2(0.0, ROTATE_OFFSET);
    let cs = screen(&h, c);
    let b = cs + egui::vec2(-(a.y - cs.y) * 0.8, (a.y - cs.y) * 0.6);
    let steps = h.state().history().undo_len();
    drag(&mut h, a, b, 8);
    assert_eq!(h.state().history().undo_len(), steps + 1, "one undo step");
    let (u, v) = (doc_at(&h, a) - c, doc_at(&h, b) - c);
    let cos = (u.dot(v) / (u.length() * v.length())).clamp(-1.0, 1.0);
    let angle = cos.acos() * u.perp_dot(v).signum();
    assert!(angle.abs() > 0.5, "a real turn ({angle} rad)");
    let (s, co) = angle.sin_cos();
    for (p, q) in all_points(h.state().doc()).iter().zip(&before) {
        let r = *q - c;
        let want = c + DVec2::new(co * r.x - s * r.y, s * r.x + co * r.y);
        assert!((*p - want).length() <= 1e-9 * size, "{p} vs {want}");
    }
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(*h.state().doc(), doc);

    // Move: from inside the box where no curve or point is (below the first curve's hump).
    let a = screen(&h, DVec2::new(3.0, -1.5));
    let b = a + egui::vec2(40.0, 25.0);
    let steps = h.state().history().undo_len();
    drag(&mut h, a, b, 5);
    assert_eq!(h.state().history().undo_len(), steps + 1, "one undo step");
    let d = doc_at(&h, b) - doc_at(&h, a);
    for (p, q) in all_points(h.state().doc()).iter().zip(&before) {
        assert!((*p - (*q + d)).length() <= 1e-9 * size, "{p} vs {q} + {d}");
    }
}

fn double_click(h: &mut Harness<'static, EditorApp>, p: Pos2) {
    h.hover_at(p);
    h.run_steps(1);
    for _ in 0..2 {
        button(h, p, true, Modifiers::NONE);
        h.run_steps(1);
        button(h, p, false, Modifiers::NONE);
        h.run_steps(1);
    }
    h.run_steps(2);
}

/// The parameter u at which `left` (the first half of a de Casteljau split of `old`) ends,
/// read off its first handle: left.p1 = p0 + u (p1 − p0).
fn split_parameter(old: &Bezier, left: &Bezier) -> f64 {
    let (p, q) = (old.points(), left.points());
    (q[1] - p[0]).length() / (p[1] - p[0]).length()
}

/// Checks that segment `si` of `old` became segments si, si + 1 of `new` with the shape kept
/// (200 samples of the old segment lie on the new pair within 1e-9, each at the parameter the
/// split maps it to), and that the new node is the old curve's point nearest to `click`
/// (no point of 20 001 samples of the old path is nearer by more than 1e-9).
fn check_insertion(old: &Path, new: &Path, si: usize, click: DVec2) {
    use conica::geom::ParamCurve;
    assert_eq!(new.len(), old.len() + 1, "one more segment");
    let seg = &old.segments()[si];
    let (left, right) = (&new.segments()[si], &new.segments()[si + 1]);
    let u = split_parameter(seg, left);
    assert!(u > 0.0 && u < 1.0, "inside the segment: u = {u}");
    for j in 0..=200 {
        let s = f64::from(j) / 200.0;
        let want = seg.eval(s);
        let got = if s <= u {
            left.eval(s / u)
        } else {
            right.eval((s - u) / (1.0 - u))
        };
        assert!((got - want).length() <= 1e-9, "s = {s}: {got} vs {want}");
    }
    let node = left.points()[left.points().len() - 1];
    assert!((node - seg.eval(u)).length() <= 1e-9);
    let n = old.len() as f64;
    let nearest = (0..=20_000)
        .map(|j| (old.eval(n * f64::from(j) / 20_000.0) - click).length())
        .fold(f64::INFINITY, f64::min);
    assert!(
        (node - click).length() <= nearest + 1e-9,
        "the node is the nearest point: {} vs {nearest}",
        (node - click).length()
    );
    for (i, s) in old.segments().iter().enumerate().filter(|(i, _)| *i != si) {
        let j = if i < si { i } else { i + 1 };
        assert_eq!(
            s.points(),
            new.segments()[j].points(),
            "segment {i} unchanged"
        );
    }
}

/// Insert a node at the clicked position: a double click on the first segment of a path, and
/// the canvas context menu's "Insert node here" on the second, each split the segment at the
/// parameter of the curve point nearest to the click (exact de Casteljau: the old segment's
/// points lie on the new pair within 1e-9), one undo step each, the new node selected.
#[test]
fn insert_node_at_the_clicked_position() {
    use conica::geom::ParamCurve;
    let doc = smooth_path_doc();
    let AnyCurve::Path { path: p0 } = doc.curves[0].curve.clone() else {
        panic!("a path")
    };
    let mut h = harness_stepped(EditorApp::new(doc.clone(), None), 800.0, 1.0 / 60.0);
    // A point 2 px off the curve at t = 0.3 (segment 0), along the normal.
    let off_curve = |h: &Harness<'static, EditorApp>, p: &Path, t: f64| {
        let q = screen(h, p.eval(t));
        let d = screen(h, p.eval(t + 1e-4)) - q;
        q + egui::vec2(-d.y, d.x).normalized() * 2.0
    };
    let at = off_curve(&h, &p0, 0.3);
    let click = doc_at(&h, at);
    let steps = h.state().history().undo_len();
    double_click(&mut h, at);
    assert_eq!(
        h.state().history().undo_len(),
        steps + 1,
        "one undo step ({:?})",
        h.state().status
    );
    let AnyCurve::Path { path: p1 } = h.state().doc().curves[0].curve.clone() else {
        panic!("still a path")
    };
    check_insertion(&p0, &p1, 0, click);
    // The new node (anchor 1, control point 3) is selected.
    assert_eq!(
        h.state().selection.points().collect::<Vec<_>>(),
        vec![(0, 3)]
    );

    // The context menu on the last segment (now segment 2, t = 2.6 of the new path).
    let at = off_curve(&h, &p1, 2.6);
    let click = doc_at(&h, at);
    h.hover_at(at);
    h.run_steps(1);
    h.event(Event::PointerButton {
        pos: at,
        button: PointerButton::Secondary,
        pressed: true,
        modifiers: Modifiers::NONE,
    });
    h.run_steps(1);
    h.event(Event::PointerButton {
        pos: at,
        button: PointerButton::Secondary,
        pressed: false,
        modifiers: Modifiers::NONE,
    });
    h.run_steps(2);
    let steps = h.state().history().undo_len();
    h.get_by_role_and_label(Role::Button, "Insert node here Double-click")
        .click();
    h.run_steps(2);
    assert_eq!(h.state().history().undo_len(), steps + 1, "one undo step");
    let AnyCurve::Path { path: p2 } = h.state().doc().curves[0].curve.clone() else {
        panic!("still a path")
    };
    check_insertion(&p1, &p2, 2, click);
    // Undo twice: the path as it was.
    for _ in 0..2 {
        h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
        h.run_steps(1);
    }
    assert_eq!(*h.state().doc(), doc);
}

/// The corners of a path counted here: joints where the incoming and outgoing tangent
/// directions (the last and first non-coincident control point differences) are not parallel
/// and pointing the same way.
fn corners_of(path: &Path) -> usize {
    let segs = path.segments();
    segs.windows(2)
        .filter(|w| {
            let (a, b) = (w[0].points(), w[1].points());
            let tin = a[a.len() - 1] - a[a.len() - 2];
            let tout = b[1] - b[0];
            let cos = tin.dot(tout) / (tin.length() * tout.length());
            cos < 1.0 - 1e-9
        })
        .count()
}

/// The canvas note of a curve whose polyline needs a curve without corners has a "Split at
/// corners" button: with the focus on another curve (so the side panel offers no split), the
/// note's button splits the cornered path (k corners, counted here) into k + 1 curves, each with
/// its affine arc length polyline, in one undo step; undo brings the document back exactly.
#[test]
fn the_corners_note_on_the_canvas_offers_the_split() {
    let mut doc = cornered_path_doc();
    let v = DVec2::new;
    let arc = Bezier::new(vec![v(0.0, -6.0), v(2.0, -2.0), v(6.0, -2.0), v(8.0, -6.0)]).expect("c");
    doc.curves.insert(0, CurveItem::new("arc", arc.into()));
    let AnyCurve::Path { path } = doc.curves[1].curve.clone() else {
        panic!("a path")
    };
    let k = corners_of(&path);
    assert_eq!(k, 2);
    let mut h = harness(EditorApp::new(doc.clone(), None));
    settle(&mut h);
    assert_eq!(
        h.state().selection.focus,
        Some(0),
        "the focus is on the arc"
    );
    let note = h
        .state()
        .canvas_notes
        .iter()
        .find(|n| n.curve == 1)
        .cloned()
        .expect("a note on the cornered path");
    assert!(note.split_at_corners, "{note:?}");
    let steps = h.state().history().undo_len();
    // Only the canvas note offers it (the side panel shows the arc).
    h.get_by_label("Split at corners").click();
    h.run_steps(2);
    settle(&mut h);
    assert_eq!(h.state().history().undo_len(), steps + 1, "one undo step");
    assert_eq!(
        h.state().doc().curves.len(),
        1 + k + 1,
        "{:?}",
        h.state().status
    );
    assert_eq!(
        h.state().doc().curves[0],
        doc.curves[0],
        "the arc is untouched"
    );
    for (i, e) in h.state().cache.entries.iter().enumerate() {
        let e = e.as_ref().expect("entry");
        assert!(
            e.polyline.is_some(),
            "curve {i} has its polyline: {:?}",
            e.poly.error
        );
    }
    assert!(
        h.state().canvas_notes.iter().all(|n| !n.split_at_corners),
        "no corners note any more"
    );
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(*h.state().doc(), doc);
}

/// Paste from the Edit menu and from the canvas context menu reads the clipboard source (the
/// system clipboard in the app; fixed text here, so the test does not depend on the machine's
/// clipboard): an SVG `<path>` copied from another program adds its curve, placed where its
/// coordinates say (y flipped, computed here; the second paste of the same text one paste step
/// further), one undo step each. With no clipboard and no copy
/// of Conica's own, the status bar says why and the document stays as it was; with a copy of
/// Conica's own, that copy is pasted and the status bar says the clipboard could not be read.
/// The app's real source, with no display to hold a clipboard (as under CI), fails with a
/// message naming the clipboard.
#[test]
fn menu_paste_reads_the_system_clipboard() {
    use conica::app::editor::path_actions::{PasteSource, read_system_clipboard};
    let doc = three_curves_doc();
    let mut app = EditorApp::new(doc.clone(), None);
    app.paste_source = PasteSource::Fixed(Ok(
        "<path d=\"M 1 2 C 10 20 30 20 40 2\" style=\"fill:none\"/>".into(),
    ));
    let mut h = harness(app);
    let want = vec![
        DVec2::new(1.0, -2.0),
        DVec2::new(10.0, -20.0),
        DVec2::new(30.0, -20.0),
        DVec2::new(40.0, -2.0),
    ];
    let steps = h.state().history().undo_len();
    h.get_by_label("Edit").click();
    h.run_steps(2);
    let sc = h.ctx.format_shortcut(&Action::Paste.shortcut());
    h.get_by_role_and_label(Role::Button, &format!("Paste {sc}"))
        .click();
    h.run_steps(2);
    assert_eq!(h.state().doc().curves.len(), 4, "{:?}", h.state().status);
    assert_eq!(points(&h, 3), want);
    assert_eq!(h.state().history().undo_len(), steps + 1);

    // The context menu on empty canvas.
    let at = screen(&h, DVec2::new(3.0, -8.0));
    h.hover_at(at);
    h.run_steps(1);
    for pressed in [true, false] {
        h.event(Event::PointerButton {
            pos: at,
            button: PointerButton::Secondary,
            pressed,
            modifiers: Modifiers::NONE,
        });
        h.run_steps(1);
    }
    h.run_steps(1);
    h.get_by_role_and_label(Role::Button, &format!("Paste {sc}"))
        .click();
    h.run_steps(2);
    assert_eq!(h.state().doc().curves.len(), 5);
    // The same text again: one paste step (10 px right and down) further.
    let off = DVec2::new(10.0, -10.0) / h.state().view.zoom();
    for (p, q) in points(&h, 4).iter().zip(&want) {
        assert!((*p - (*q + off)).length() <= 1e-12, "{p} vs {q} + {off}");
    }
    assert_eq!(h.state().history().undo_len(), steps + 2);

    // No clipboard, nothing copied: a message, no change.
    let now = h.state().doc().clone();
    h.state_mut().paste_source = PasteSource::Fixed(Err("no system clipboard is available".into()));
    h.state_mut().run(Action::Paste);
    h.run_steps(1);
    assert_eq!(*h.state().doc(), now);
    let st = h.state().status.clone().unwrap_or_default();
    assert!(
        st.contains("cannot paste") && st.contains("no system clipboard"),
        "{st}"
    );
    // No clipboard, a copy of Conica's own: that copy, said so.
    h.state_mut().selection.select_curve(0, false);
    h.state_mut().run(Action::Copy);
    h.state_mut().run(Action::Paste);
    h.run_steps(1);
    assert_eq!(h.state().doc().curves.len(), 6);
    let st = h.state().status.clone().unwrap_or_default();
    assert!(
        st.contains("no system clipboard") && st.contains("last copy"),
        "{st}"
    );

    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
        let e = read_system_clipboard().expect_err("no display: no clipboard");
        assert!(e.contains("clipboard"), "{e}");
    }
}

/// The drag of a smooth node's handle uses the geometry core's node model
/// (`geom::path_edit::move_handle`), which knows what the editor's old copy did not: next to a
/// line the line's direction is the tangent, so the handle slides along the line's extension
/// (its projection, computed here) and the line stays straight. One undo step.
#[test]
fn a_smooth_node_next_to_a_line_keeps_its_handle_on_the_line() {
    let v = DVec2::new;
    let line = Bezier::new(vec![v(-10.0, 0.0), v(0.0, 0.0)]).expect("line");
    let cubic = Bezier::new(vec![v(0.0, 0.0), v(3.0, 0.0), v(6.0, 4.0), v(8.0, 2.0)]).expect("c");
    let path = Path::from_beziers(vec![line, cubic], false).expect("path");
    let mut doc = Document::default();
    doc.overlays.aal_polyline = false;
    doc.overlays.fit = false;
    doc.overlays.control_polygon = true;
    let mut item = CurveItem::new("line and curve", path.into());
    item.nodes = vec![NodeKind::Corner, NodeKind::Smooth, NodeKind::Corner];
    doc.curves.push(item);
    let mut h = harness(EditorApp::new(doc.clone(), None));
    // Control points: 0 (line start), 1 (the node), 2 (its out handle), 3, 4.
    let p = points(&h, 0);
    let a = screen(&h, p[2]);
    let b = a + egui::vec2(40.0, -50.0);
    let steps = h.state().history().undo_len();
    drag(&mut h, a, b, 5);
    assert_eq!(h.state().history().undo_len(), steps + 1);
    let to = p[2] + (doc_at(&h, b) - doc_at(&h, a));
    let dir = (p[1] - p[0]).normalize();
    let want = p[1] + dir * (to - p[1]).dot(dir).max(0.0);
    let q = points(&h, 0);
    assert!((q[2] - want).length() <= 1e-9, "{} vs {want}", q[2]);
    assert_eq!(q[0], p[0]);
    assert_eq!(q[1], p[1]);
    assert_eq!(&q[3..], &p[3..]);
}

/// The selection box of selected points (of several curves, none selected whole): its corner
/// handle scales just those points about the opposite corner; every other point stays exactly
/// where it was; one undo step, and undo gives the document back.
#[test]
fn selection_box_of_points_scales_only_the_selected_points() {
    let doc = three_curves_doc();
    let mut h = harness(EditorApp::new(doc.clone(), None));
    h.run_steps(2);
    // Curve 1's two handles (15, 6) and (18, −2) and curve 2's first point (24, 0).
    let chosen = [(1usize, 1usize), (1, 2), (2, 0)];
    for (k, &(c, p)) in chosen.iter().enumerate() {
        h.state_mut().selection.select_point(c, p, k > 0);
    }
    h.run_steps(2);
    let pts = |d: &Document, c: usize, p: usize| d.curves[c].curve.control_points()[p];
    let (lo, hi) = (DVec2::new(15.0, -2.0), DVec2::new(24.0, 6.0));
    let (sx, sy) = drag_top_right_grip(&mut h, lo, hi, egui::vec2(45.0, -30.0));
    let now = h.state().doc().clone();
    for (c, it) in doc.curves.iter().enumerate() {
        for (p, q) in it.curve.control_points().iter().enumerate() {
            let got = pts(&now, c, p);
            if chosen.contains(&(c, p)) {
                let want = lo + DVec2::new(sx * (q.x - lo.x), sy * (q.y - lo.y));
                assert!((got - want).length() <= 1e-9 * 12.0, "{got} vs {want}");
            } else {
                assert_eq!(got, *q, "curve {c} point {p} is not selected: it stays");
            }
        }
    }
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(*h.state().doc(), doc, "undo restores the curves exactly");
}

/// Drags the top right grip of the selection box [lo, hi] (8 px out along the diagonal; screen
/// y runs down) by `by` screen points, checks that it made one undo step, and gives the scale
/// factors the box's map must have: the grabbed corner follows the pointer's travel in the
/// document, the opposite corner stays.
fn drag_top_right_grip(
    h: &mut Harness<'static, EditorApp>,
    lo: DVec2,
    hi: DVec2,
    by: egui::Vec2,
) -> (f64, f64) {
    use conica::app::editor::tools::transform_box::HANDLE_OFFSET;
    let diag = egui::vec2(1.0, -1.0).normalized() * HANDLE_OFFSET;
    let a = screen(h, hi) + diag;
    let b = a + by;
    let steps = h.state().history().undo_len();
    drag(h, a, b, 6);
    assert_eq!(h.state().history().undo_len(), steps + 1, "one undo step");
    let d = doc_at(h, b) - doc_at(h, a);
    let (sx, sy) = (
        (hi.x + d.x - lo.x) / (hi.x - lo.x),
        (hi.y + d.y - lo.y) / (hi.y - lo.y),
    );
    assert!(sx > 1.02 && sy > 1.02, "the drag enlarges ({sx}, {sy})");
    (sx, sy)
}

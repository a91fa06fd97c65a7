//! The editor driven through egui_kittest with the wgpu renderer on the software adapter: clicks,
//! drags, keys and wheel events go in; the document, the derived cache, the scene and the
//! rendered image are checked against direct computations.
#![cfg(feature = "gui")]

use conica::app::document::{Document, FitKind, PolylineSettings};
use conica::app::editor::derived::{BackgroundPolicy, DerivedCache};
use conica::app::editor::plots::{PlotTab, plot_data};
use conica::app::editor::theme::{OverlayId, Palette};
use conica::app::editor::tools::ToolKind;
use conica::app::editor::worker::Worker;
use conica::app::editor::{EditorApp, default_document};
use conica::geom::aal::{AalParams, AalPolyline, affine_arc_length_polyline};
use conica::geom::conic_spline::{Tolerance, optimal_conic_spline, optimal_parabolic_spline};
use conica::geom::formula::FormulaPart;
use conica::geom::invariants::{affine_curvature, total_affine_arc_length};
use conica::geom::{AnyCurve, Bezier};
use conica::render::Scene;
use egui::{Event, Modifiers, PointerButton, Pos2, pos2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use glam::DVec2;

const W: f32 = 1280.0;
const H: f32 = 800.0;

/// The polyline of `curve` computed directly by `geom::aal` with the document's settings (built
/// here, not through the editor's conversion).
fn direct_polyline(curve: &impl conica::geom::ParamCurve, st: &PolylineSettings) -> AalPolyline {
    let mut p = AalParams::new(st.edges);
    p.samples = st.samples;
    p.tolerance = st.tolerance;
    p.skip = st.skip;
    affine_arc_length_polyline(curve, &p).expect("direct polyline")
}

fn harness(app: EditorApp) -> Harness<'static, EditorApp> {
    harness_sized(app, W, H)
}

fn harness_sized(app: EditorApp, w: f32, h: f32) -> Harness<'static, EditorApp> {
    let render_state = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    let mut app = app;
    app.install_renderer(&render_state);
    let renderer = egui_kittest::wgpu::WgpuTestRenderer::from_render_state(render_state);
    let mut h = Harness::builder()
        .with_size(egui::vec2(w, h))
        .with_pixels_per_point(1.0)
        .with_max_steps(40)
        .renderer(renderer)
        .build_ui_state(|ui, app: &mut EditorApp| app.show(ui), app);
    h.run_steps(3);
    h
}

fn settle(h: &mut Harness<'static, EditorApp>) {
    // Background jobs request repaints until they finish; 40 steps is plenty for these inputs.
    h.run_steps(2);
    let _ = h.try_run();
}

fn screen(h: &Harness<'static, EditorApp>, p: DVec2) -> Pos2 {
    h.state().view.last.expect("canvas shown").pos_on_screen(p)
}

fn doc_at(h: &Harness<'static, EditorApp>, p: Pos2) -> DVec2 {
    h.state().view.last.expect("canvas shown").pos_in_doc(p)
}

fn press(h: &mut Harness<'static, EditorApp>, p: Pos2, pressed: bool) {
    h.event(Event::PointerButton {
        pos: p,
        button: PointerButton::Primary,
        pressed,
        modifiers: Modifiers::NONE,
    });
}

fn click(h: &mut Harness<'static, EditorApp>, p: Pos2) {
    h.hover_at(p);
    h.run_steps(1);
    press(h, p, true);
    h.run_steps(1);
    press(h, p, false);
    // Two steps of 0.25 s: the next click is no double-click.
    h.run_steps(2);
}

/// A drag from a to b in `n` moves.
fn drag(h: &mut Harness<'static, EditorApp>, a: Pos2, b: Pos2, n: usize) {
    h.hover_at(a);
    h.run_steps(1);
    press(h, a, true);
    h.run_steps(1);
    for k in 1..=n {
        let f = k as f32 / n as f32;
        h.hover_at(a + (b - a) * f);
        h.run_steps(1);
    }
    press(h, b, false);
    h.run_steps(2);
}

fn bezier_of(doc: &Document, i: usize) -> Bezier {
    match &doc.curves[i].curve {
        AnyCurve::Bezier { bezier } => bezier.clone(),
        other => panic!("curve {i} is a {}", other.kind_name()),
    }
}

/// Test 1 and 5: dragging a control point moves the polyline and the plot; the results are those
/// of a direct computation; undo restores the document exactly, redo re-applies, one step.
#[test]
fn drag_moves_polyline_and_plot_and_undo_is_one_step() {
    let mut h = harness(EditorApp::new(default_document(), None));
    let before_doc = h.state().doc().clone();
    let before_poly = h.state().cache.entries[0]
        .as_ref()
        .and_then(|e| e.polyline.clone())
        .expect("polyline of curve 0");
    let before_plot = plot_data(
        h.state().cache.entries[0].as_ref().expect("entry"),
        PlotTab::AffineCurvature,
    );
    let p4 = bezier_of(&before_doc, 0).points()[4];
    let a = screen(&h, p4);
    let b = a + egui::vec2(30.0, -20.0);
    let (da, db) = (doc_at(&h, a), doc_at(&h, b));
    let undo_before = h.state().history().undo_len();
    drag(&mut h, a, b, 6);
    settle(&mut h);

    let app = h.state();
    // The document: point 4 moved by the pointer's displacement in document units.
    let moved = bezier_of(app.doc(), 0);
    let expect = p4 + (db - da);
    assert!(
        (moved.points()[4] - expect).length() < 1e-9,
        "{} vs {expect}",
        moved.points()[4]
    );
    for (i, (p, q)) in moved
        .points()
        .iter()
        .zip(bezier_of(&before_doc, 0).points())
        .enumerate()
    {
        if i != 4 {
            assert_eq!(p, q, "point {i} must not move");
        }
    }
    assert_eq!(
        app.history().undo_len(),
        undo_before + 1,
        "a drag is one undo step"
    );

    // The derived polyline equals a direct computation on the curve built from the expected points.
    let mut pts = bezier_of(&before_doc, 0).points().to_vec();
    pts[4] = moved.points()[4];
    let direct_curve = Bezier::new(pts).expect("bezier");
    let direct = direct_polyline(&direct_curve, &app.doc().polyline);
    let entry = app.cache.entries[0].as_ref().expect("entry");
    let poly = entry.polyline.as_ref().expect("polyline");
    assert_eq!(poly.vertices, direct.vertices);
    // The scene draws exactly these vertices (the polyline stroke).
    assert!(
        app.scene()
            .strokes
            .iter()
            .any(|s| s.points == direct.vertices),
        "the scene shows the moved polyline"
    );
    let shift = poly
        .vertices
        .iter()
        .zip(&before_poly.vertices)
        .map(|(p, q)| (*p - *q).length())
        .fold(0.0, f64::max);
    assert!(shift > 1e-3, "vertices moved (max shift {shift})");

    // The plot: its line is k at the samples (evaluated directly) and its points are κ^m_i.
    let plot = plot_data(entry, PlotTab::AffineCurvature);
    assert_ne!(plot.points, before_plot.points, "plot data changed");
    for (s, xy) in entry.smooth.samples.iter().zip(&plot.line) {
        let k = affine_curvature(&direct_curve, s.t);
        assert!(
            (xy[1] - k).abs() <= 1e-9 * k.abs().max(1.0),
            "k({}) = {} vs {k}",
            s.t,
            xy[1]
        );
    }
    let direct_k: Vec<f64> = direct.kappa_m.iter().flatten().copied().collect();
    let plot_k: Vec<f64> = plot.points.iter().map(|p| p[1]).collect();
    assert_eq!(plot_k, direct_k, "the plot's points are κ^m_i");
    // x: affine arc length, increasing, ending near the total affine length (an independent
    // adaptive integral of |det(f', f'')|^(1/3)).
    let total = total_affine_arc_length(&direct_curve, 0.0, 1.0, 1e-10);
    let line_end = plot.line.last().expect("line")[0];
    assert!(
        (line_end - total).abs() < 1e-4 * total,
        "r(1) = {line_end} vs {total}"
    );
    assert!(plot.points.windows(2).all(|w| w[0][0] < w[1][0]));
    assert!(plot.points.iter().all(|p| p[0] > 0.0 && p[0] < total));

    // Undo restores exactly; redo re-applies.
    let after_doc = app.doc().clone();
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    settle(&mut h);
    assert_eq!(
        *h.state().doc(),
        before_doc,
        "undo restores the document exactly"
    );
    assert_eq!(
        h.state().cache.entries[0]
            .as_ref()
            .and_then(|e| e.polyline.as_deref())
            .map(|p| p.vertices.clone()),
        Some(before_poly.vertices.clone())
    );
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, egui::Key::Z);
    settle(&mut h);
    assert_eq!(*h.state().doc(), after_doc, "redo re-applies the drag");
    assert!(
        h.state().title().ends_with(" •"),
        "unsaved marker: {}",
        h.state().title()
    );
}

fn count_colour(scene: &Scene, c: conica::render::Rgba) -> usize {
    scene
        .strokes
        .iter()
        .filter(|s| s.style.colour == c || s.style.colour == c.with_alpha(0.6))
        .count()
        + scene.markers.iter().filter(|m| m.fill == c).count()
}

/// Test 2: every overlay toggles on and off and draws.
#[test]
fn each_overlay_toggles_and_draws() {
    let mut doc = default_document();
    for id in OverlayId::ALL {
        id.set(&mut doc.overlays, false);
    }
    let mut app = EditorApp::new(doc, None);
    // The side panel gets the full height (every checkbox on screen).
    app.settings.show_plots = false;
    let mut h = harness_sized(app, W, 1600.0);
    let pal = Palette::of(h.state().settings.theme);
    for id in OverlayId::ALL {
        let col = pal.overlay(id);
        assert_eq!(
            count_colour(h.state().scene(), col),
            0,
            "{id:?} off draws nothing"
        );
        // Toggle through the side panel's checkbox.
        h.get_by_label(id.label()).click();
        settle(&mut h);
        assert!(id.get(&h.state().doc().overlays), "{id:?} switched on");
        let n = count_colour(h.state().scene(), col);
        if id == OverlayId::OsculatingConic {
            assert!(h.state().cache.osculating.is_some());
        }
        assert!(n > 0, "{id:?} on draws");
        h.get_by_label(id.label()).click();
        settle(&mut h);
        assert!(!id.get(&h.state().doc().overlays));
        assert_eq!(count_colour(h.state().scene(), col), 0, "{id:?} off again");
    }
    // And the image shows it: the polyline's green appears when it is on.
    h.get_by_label(OverlayId::AalPolyline.label()).click();
    settle(&mut h);
    let img = h.render().expect("render");
    let green = pal.overlay(OverlayId::AalPolyline);
    let g = |v: f32| (v * 255.0).round() as i32;
    let hits = img
        .pixels()
        .filter(|p| {
            (i32::from(p[0]) - g(green.r)).abs() < 12
                && (i32::from(p[1]) - g(green.g)).abs() < 12
                && (i32::from(p[2]) - g(green.b)).abs() < 12
        })
        .count();
    assert!(hits > 100, "polyline pixels on screen: {hits}");
}

fn fit_count(h: &Harness<'static, EditorApp>, ci: usize) -> Option<usize> {
    h.state().cache.entries[ci]
        .as_ref()?
        .fit()
        .map(|f| f.spline.count)
}

fn settle_jobs(h: &mut Harness<'static, EditorApp>) {
    let t0 = std::time::Instant::now();
    loop {
        h.run_steps(1);
        if !h.state().cache.pending() {
            break;
        }
        assert!(t0.elapsed().as_secs() < 120, "jobs never finished");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    h.run_steps(1);
}

/// Test 3: dragging the ε slider changes the fit's arc count to that of `geom`'s optimal spline
/// for the ε the slider now holds (what `conica fit` computes).
#[test]
fn epsilon_slider_changes_the_fit_count_like_geom() {
    let mut doc = default_document();
    doc.overlays.fit = true;
    let mut app = EditorApp::new(doc, None);
    app.settings.show_plots = false;
    let mut h = harness_sized(app, W, 1400.0);
    settle_jobs(&mut h);
    let mut counts = Vec::new();
    for kind in [FitKind::Conic, FitKind::Parabolic] {
        if kind == FitKind::Parabolic {
            h.get_by_label("parabolic").click();
            settle_jobs(&mut h);
            assert_eq!(h.state().doc().fit.kind, FitKind::Parabolic);
        }
        let rect = h
            .get_by_role_and_label(egui::accesskit::Role::Slider, "ε")
            .rect();
        // Three positions along the slider (logarithmic: left is small ε).
        for f in [0.85f32, 0.55, 0.3] {
            let x0 = h.state().doc().fit.epsilon;
            let handle = rect.left() + 6.0 + (rect.width() - 12.0) * 0.5;
            let a = pos2(handle, rect.center().y);
            let b = pos2(rect.left() + rect.width() * f, rect.center().y);
            // Click at a then drag to b: the value follows the pointer.
            drag(&mut h, a, b, 4);
            settle_jobs(&mut h);
            let eps = h.state().doc().fit.epsilon;
            assert_ne!(eps, x0, "the slider moved ε");
            let curve = &h.state().doc().curves[0].curve;
            let tol = Tolerance::Relative(eps);
            let direct = match kind {
                FitKind::Conic => optimal_conic_spline(curve, tol),
                FitKind::Parabolic => optimal_parabolic_spline(curve, tol),
            }
            .expect("direct fit");
            assert_eq!(
                fit_count(&h, 0),
                Some(direct.count),
                "{kind:?} at ε = {eps}"
            );
            assert!(
                h.state().cache.entries[0]
                    .as_ref()
                    .and_then(|e| e.fit())
                    .map(|f| f.spline.max_hausdorff)
                    == Some(direct.max_hausdorff)
            );
            counts.push((kind, eps, direct.count));
        }
    }
    // Smaller ε, more arcs (strictly, over these decades).
    for w in counts.windows(2) {
        if w[0].0 == w[1].0 {
            assert!(w[1].1 < w[0].1 && w[1].2 > w[0].2, "{counts:?}");
        }
    }
    // The whole slider drag is undoable.
    let before = h.state().doc().fit.clone();
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    settle(&mut h);
    assert_ne!(h.state().doc().fit, before);
}

/// Test 4: the Bézier and pen tools create the curves their clicks describe; the formula dialog
/// rejects `t*cos(t; t` naming the column.
#[test]
fn tools_create_the_curves_their_clicks_describe() {
    let mut doc = default_document();
    doc.curves.clear();
    let mut h = harness(EditorApp::new(doc, None));
    // Bézier: B, four clicks, Enter.
    h.key_press(egui::Key::B);
    h.run_steps(1);
    assert_eq!(h.state().tools.active, ToolKind::Bezier);
    let clicks = [
        pos2(500.0, 300.0),
        pos2(560.0, 200.0),
        pos2(650.0, 220.0),
        pos2(700.0, 330.0),
    ];
    let expect: Vec<DVec2> = clicks.iter().map(|p| doc_at(&h, *p)).collect();
    for p in clicks {
        click(&mut h, p);
    }
    h.key_press(egui::Key::Enter);
    settle(&mut h);
    assert_eq!(h.state().doc().curves.len(), 1);
    let b = bezier_of(h.state().doc(), 0);
    assert_eq!(b.degree(), 3);
    for (p, q) in b.points().iter().zip(&expect) {
        assert!((*p - *q).length() < 1e-12, "{p} vs {q}");
    }

    // Pen: click (corner), click-drag (smooth), click (corner), Enter.
    h.key_press(egui::Key::P);
    h.run_steps(1);
    let (c0, c1, handle, c2) = (
        pos2(450.0, 500.0),
        pos2(600.0, 420.0),
        pos2(660.0, 400.0),
        pos2(760.0, 520.0),
    );
    let (a0, a1, hh, a2) = (
        doc_at(&h, c0),
        doc_at(&h, c1),
        doc_at(&h, handle),
        doc_at(&h, c2),
    );
    click(&mut h, c0);
    drag(&mut h, c1, handle, 5);
    click(&mut h, c2);
    h.key_press(egui::Key::Enter);
    settle(&mut h);
    assert_eq!(h.state().doc().curves.len(), 2);
    let AnyCurve::Path { path } = &h.state().doc().curves[1].curve else {
        panic!("pen makes a path")
    };
    assert_eq!(path.len(), 2);
    // Segment 0: corner a0 (handle a third along the chord), smooth a1 with incoming handle the
    // mirror image 2·a1 − hh; segment 1: outgoing handle hh, corner a2.
    let s0 = path.segments()[0].points().to_vec();
    let s1 = path.segments()[1].points().to_vec();
    let want0 = [a0, a0 + (a1 - a0) / 3.0, 2.0 * a1 - hh, a1];
    let want1 = [a1, hh, a2 - (a2 - a1) / 3.0, a2];
    for (p, q) in s0.iter().zip(&want0).chain(s1.iter().zip(&want1)) {
        assert!((*p - *q).length() < 1e-9, "{p} vs {q}");
    }

    // Formula dialog.
    h.state_mut().tools.formula.open = true;
    h.state_mut().tools.formula.formula = "t*cos(t; t".into();
    h.run_steps(2);
    let check = h.state().tools.formula.check();
    // The ';' that should have been ')' is the 8th character: column 7 (0-based).
    assert_eq!("t*cos(t; t".find(';'), Some(7));
    assert_eq!(check.at, Some((FormulaPart::Formula, 7)));
    assert!(check.curve.is_none());
    let shown = h.query_by_label_contains("column 7");
    assert!(
        shown.is_some(),
        "the dialog shows the message with the column"
    );
}

/// Test 6: zooming keeps the document point under the cursor; fit-to-content frames every curve.
#[test]
fn zoom_keeps_cursor_point_and_fit_frames_everything() {
    let mut h = harness(EditorApp::new(default_document(), None));
    let p = pos2(700.0, 250.0);
    h.hover_at(p);
    h.run_steps(1);
    let before = doc_at(&h, p);
    let z0 = h.state().view.zoom();
    h.event(Event::MouseWheel {
        unit: egui::MouseWheelUnit::Line,
        delta: egui::vec2(0.0, 2.0),
        phase: egui::TouchPhase::Move,
        modifiers: Modifiers::NONE,
        source: egui::MouseWheelSource::Wheel,
    });
    h.run_steps(2);
    let z1 = h.state().view.zoom();
    assert!(
        (z1 / z0 - 1.44).abs() < 1e-9,
        "two wheel lines zoom by 1.2²: {}",
        z1 / z0
    );
    let after = doc_at(&h, p);
    assert!((after - before).length() < 1e-6 / z1, "{before} → {after}");

    // Touchpad scroll pans by the scrolled points; middle drag pans with the pointer: the document
    // point under the pointer stays under it.
    let c0 = h.state().view.centre();
    h.event(Event::MouseWheel {
        unit: egui::MouseWheelUnit::Point,
        delta: egui::vec2(30.0, -12.0),
        phase: egui::TouchPhase::Move,
        modifiers: Modifiers::NONE,
        source: egui::MouseWheelSource::Trackpad,
    });
    h.run_steps(2);
    let z = h.state().view.zoom();
    let d = h.state().view.centre() - c0;
    assert!(
        (d - DVec2::new(-30.0 / z, -12.0 / z)).length() < 1e-9,
        "scroll pan by {d}"
    );
    let a = pos2(800.0, 300.0);
    let grabbed = doc_at(&h, a);
    h.hover_at(a);
    h.run_steps(1);
    let button = |pressed, pos| Event::PointerButton {
        pos,
        button: PointerButton::Middle,
        pressed,
        modifiers: Modifiers::NONE,
    };
    h.event(button(true, a));
    h.run_steps(1);
    let b = pos2(700.0, 380.0);
    for k in 1..=5 {
        h.hover_at(a + (b - a) * (k as f32 / 5.0));
        h.run_steps(1);
    }
    h.event(button(false, b));
    h.run_steps(1);
    let under = doc_at(&h, b);
    assert!((under - grabbed).length() < 1e-9, "{under} vs {grabbed}");

    // Pan far away, then F frames every curve inside the canvas.
    h.state_mut().view.camera.centre += DVec2::new(500.0, 500.0);
    h.run_steps(1);
    h.key_press(egui::Key::F);
    h.run_steps(2);
    let app = h.state();
    let xf = app.view.last.expect("xf");
    for e in app.cache.entries.iter().flatten() {
        for q in &e.smooth.flattened {
            let s = xf.pos_on_screen(*q);
            assert!(
                xf.rect.expand(0.5).contains(s),
                "{q} at {s:?} outside {:?}",
                xf.rect
            );
        }
    }
    for it in &app.doc().curves {
        for q in it.curve.control_points() {
            let s = xf.pos_on_screen(q);
            assert!(xf.rect.expand(0.5).contains(s), "control point {q} outside");
        }
    }
    // The box touches the margin on one axis (it is framed, not just contained).
    let (lo, hi) = app.cache.bbox(app.doc()).expect("bbox");
    let (a, b) = (xf.pos_on_screen(lo), xf.pos_on_screen(hi));
    let wx = (b.x - a.x).abs();
    let wy = (b.y - a.y).abs();
    assert!(
        (wx - (xf.rect.width() - 80.0)).abs() < 0.5 || (wy - (xf.rect.height() - 80.0)).abs() < 0.5,
        "framed: {wx} × {wy} in {:?}",
        xf.rect
    );
}

/// Test 7: a superseded worker result never overwrites the newer one.
#[test]
fn superseded_worker_result_is_dropped() {
    let mut w: Worker<u32> = Worker::new();
    let (release_tx, release_rx) = std::sync::mpsc::channel::<()>();
    let (done_tx, done_rx) = std::sync::mpsc::channel::<()>();
    // Job 1 ignores cancellation and finishes only after job 2's result was accepted.
    let g1 = w.submit(move |_| {
        let _ = release_rx.recv();
        let _ = done_tx.send(());
        Some(1)
    });
    let g2 = w.submit(|_| Some(2));
    assert!(g2 > g1);
    let t0 = std::time::Instant::now();
    while !w.poll() {
        assert!(t0.elapsed().as_secs() < 10, "job 2 never arrived");
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    assert_eq!(w.latest(), Some(&(g2, 2)));
    release_tx.send(()).expect("release");
    done_rx.recv().expect("job 1 ran");
    // Job 1's send follows its return; give it time, then poll repeatedly.
    for _ in 0..50 {
        std::thread::sleep(std::time::Duration::from_millis(2));
        assert!(!w.poll(), "the old result must not be accepted");
    }
    assert_eq!(w.latest(), Some(&(g2, 2)));

    // The same through the cache, on worker threads: three quick edits of a polyline with many
    // samples; while the jobs run, the cache shows only the first result or the last edit's (a
    // direct computation), never an intermediate one.
    let mut doc = default_document();
    doc.curves.truncate(1);
    doc.polyline = PolylineSettings {
        edges: 40,
        samples: Some(40_000),
        ..PolylineSettings::default()
    };
    let mut cache = DerivedCache::new();
    cache.policy = BackgroundPolicy::Always;
    let wait = |cache: &mut DerivedCache, doc: &Document, seen: &mut Vec<Vec<DVec2>>| {
        let t0 = std::time::Instant::now();
        loop {
            cache.update(doc, 25.0, Some(0));
            if let Some(p) = cache.entries[0].as_ref().and_then(|e| e.polyline.clone())
                && seen.last() != Some(&p.vertices)
            {
                seen.push(p.vertices.clone());
            }
            if !cache.pending() {
                break;
            }
            assert!(
                t0.elapsed().as_secs() < 120,
                "background polyline never arrived"
            );
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
    };
    let mut seen = Vec::new();
    wait(&mut cache, &doc, &mut seen);
    assert_eq!(seen.len(), 1);
    let mut b = bezier_of(&doc, 0);
    let mut intermediate = Vec::new();
    for d in [DVec2::new(0.5, 0.0), DVec2::new(0.5, 0.3)] {
        b.points_mut()[4] += d;
        doc.curves[0].curve = b.clone().into();
        cache.update(&doc, 25.0, Some(0));
        intermediate.push(direct_polyline(&b, &doc.polyline).vertices);
    }
    b.points_mut()[4] += DVec2::new(-0.2, 0.4);
    doc.curves[0].curve = b.clone().into();
    wait(&mut cache, &doc, &mut seen);
    let direct = direct_polyline(&b, &doc.polyline);
    let got = cache.entries[0]
        .as_ref()
        .and_then(|e| e.polyline.clone())
        .expect("polyline");
    assert_eq!(got.vertices, direct.vertices);
    for v in &seen {
        assert!(!intermediate.contains(v), "a superseded result was shown");
    }
    assert_eq!(seen.len(), 2, "first result, then the newest");
}

/// Test 8: the default document with its default overlays (snapshot reviewed and committed in
/// tests/snapshots/editor_default.png).
#[test]
fn snapshot_of_the_default_document() {
    let mut h = harness(EditorApp::new(default_document(), None));
    settle(&mut h);
    h.snapshot("editor_default");
}

/// Issue 7, test 4: a drag with the pencil creates one curve of the chosen kind (a G2 quadratic
/// B-spline: quadratic segments, C1 at every joint); undo removes it; re-fit with another
/// accuracy changes its control-point count.
/// Runs the window until the pencil's background fits are done (60 s at most).
fn wait_for_pencil(h: &mut Harness<'static, EditorApp>) {
    let t0 = std::time::Instant::now();
    while h.state().tools.pencil.fitting() {
        assert!(t0.elapsed().as_secs() < 60, "the pencil fit never finished");
        std::thread::sleep(std::time::Duration::from_millis(5));
        h.run_steps(1);
    }
    h.run_steps(1);
}

/// Presses "Re-fit" in the pencil's options and waits for the background fit.
fn refit_and_wait(h: &mut Harness<'static, EditorApp>) {
    h.get_by_label("Re-fit").click();
    h.run_steps(1);
    // (A short fit can land within that frame already: what it did is checked by the caller.)
    wait_for_pencil(h);
    assert!(
        h.state().tools.pencil.error.is_none(),
        "re-fit: {:?}",
        h.state().tools.pencil.error
    );
}

#[test]
fn pencil_stroke_makes_one_curve_undo_and_refit() {
    let mut doc = default_document();
    doc.curves.clear();
    let mut h = harness(EditorApp::new(doc, None));
    h.key_press(egui::Key::D);
    h.run_steps(1);
    assert_eq!(h.state().tools.active, ToolKind::Pencil);
    h.state_mut().tools.pencil.options.accuracy_px = 4.0;
    // A half circle of radius 150 px, one pointer event per step.
    let c = pos2(760.0, 380.0);
    let at = |k: usize| {
        let a = std::f32::consts::PI * k as f32 / 80.0;
        c + egui::vec2(-150.0 * a.cos(), -150.0 * a.sin())
    };
    h.hover_at(at(0));
    h.run_steps(1);
    press(&mut h, at(0), true);
    h.run_steps(1);
    for k in 1..=80 {
        h.hover_at(at(k));
        h.run_steps(1);
        if k == 40 {
            // The live preview: the smooth curve of the stroke so far, near its samples.
            let (raw, smooth) = h.state().tools.pencil.preview();
            assert_eq!(raw.len(), 41, "every pointer event is a sample");
            assert!(smooth.len() >= 2, "a live preview curve while drawing");
            let xf = h.state().view.last.expect("xf");
            let d = conica::app::editor::tools::screen_dist_to_polyline(&xf, at(20), &smooth);
            assert!(d < 6.0, "preview within {d} px of the stroke");
        }
    }
    press(&mut h, at(80), false);
    h.run_steps(1);
    // The curve is fitted on a background thread; the window keeps running meanwhile.
    wait_for_pencil(&mut h);
    let app = h.state();
    assert_eq!(app.doc().curves.len(), 1, "{:?}", app.tools.pencil.error);
    // A stroke without corners: the document's B-spline curve kind, curvature continuous.
    let AnyCurve::BSpline { bspline } = &app.doc().curves[0].curve else {
        panic!("the pencil makes a B-spline")
    };
    assert!(conica::app::editor::scene::broken_joints(bspline).is_empty());
    let spans = bspline.to_quadratic_beziers().expect("spans");
    assert!(
        spans.iter().all(|s| s.degree() == 2),
        "quadratic B-spline spans"
    );
    for w in spans.windows(2) {
        let (a, b) = (w[0].points(), w[1].points());
        assert!((a[2] - b[0]).length() < 1e-9);
        // C1 at the joint: the control points are collinear with the joint as the midpoint.
        let m = 0.5 * (a[1] + b[1]);
        assert!(
            (m - a[2]).length() < 1e-9 * (1.0 + a[2].length()),
            "joint is the midpoint"
        );
    }
    // The curve follows the stroke: every stroke point within accuracy + 2.5 × smoothing (an
    // RMS target, so its maximum is larger) of the curve.
    let o = app.tools.pencil.options;
    let bound = (o.accuracy_px + 2.5 * o.smoothing_px) as f32;
    let xf = app.view.last.expect("xf");
    let flat = &app.cache.entries[0]
        .as_ref()
        .expect("entry")
        .smooth
        .flattened;
    for k in 0..=80 {
        let d = conica::app::editor::tools::screen_dist_to_polyline(&xf, at(k), flat);
        assert!(
            d < bound,
            "stroke point {k} is {d} px from the curve (bound {bound})"
        );
    }
    let n1 = app.tools.pencil.kept.as_ref().expect("kept").control_points;
    // Re-fit with a finer accuracy: more control points, one undo step.
    h.state_mut().tools.pencil.options.accuracy_px = 0.2;
    refit_and_wait(&mut h);
    let n2 = h
        .state()
        .tools
        .pencil
        .kept
        .as_ref()
        .expect("kept")
        .control_points;
    assert!(n2 > n1, "finer accuracy, more control points: {n1} → {n2}");
    // Re-fit as the optimal parabolic spline: its arcs, exactly those geom computes for the
    // same stroke and tolerances.
    h.state_mut().tools.pencil.options.output =
        conica::app::editor::tools::pencil::PencilOutput::ParabolicSpline;
    h.state_mut().tools.pencil.options.accuracy_px = 1.0;
    refit_and_wait(&mut h);
    let kept = h.state().tools.pencil.kept.clone().expect("kept");
    let opts = conica::geom::stroke::StrokeOptions {
        smoothing_tolerance: 1.5 / kept.zoom,
        corner_window: 10.0 / kept.zoom,
        ..Default::default()
    };
    let fit = conica::geom::stroke::fit_stroke(&kept.samples, &opts).expect("fit");
    let direct = optimal_parabolic_spline(&fit.path, Tolerance::Absolute(1.0 / kept.zoom))
        .expect("parabolic spline");
    let AnyCurve::Path { path } = &h.state().doc().curves[0].curve else {
        panic!("a path")
    };
    assert_eq!(path.segments().len(), direct.count);
    for (s, a) in path.segments().iter().zip(&direct.arcs) {
        assert_eq!(s.points()[0], a.p0);
        assert!(s.degree() <= 2);
    }
    // Re-fit as the optimal conic spline: the document's conic kind, the arcs geom computes.
    h.state_mut().tools.pencil.options.output =
        conica::app::editor::tools::pencil::PencilOutput::ConicSpline;
    refit_and_wait(&mut h);
    let direct = conica::geom::conic_spline::optimal_conic_spline(
        &fit.path,
        Tolerance::Absolute(1.0 / kept.zoom),
    )
    .expect("conic spline");
    let AnyCurve::Conic { conic } = &h.state().doc().curves[0].curve else {
        panic!("a conic path")
    };
    assert_eq!(conic.pieces().len(), direct.count);
    for (p, a) in conic.pieces().iter().zip(&direct.arcs) {
        assert_eq!(p.start(), a.p0);
        assert_eq!(p.arc_type(), a.arc_type);
    }
    // A re-fit whose curve goes away before the fit lands is dropped, with a message; the
    // document keeps the user's edit.
    let doc = h.state().doc().clone();
    assert!(h.state_mut().tools.pencil.refit(&doc));
    let item = h.state().doc().curves[0].clone();
    h.state_mut().apply_command(
        conica::app::editor::commands::Command::RemoveCurve { index: 0, item },
        "Delete",
    );
    wait_for_pencil(&mut h);
    assert!(h.state().doc().curves.is_empty());
    let err = h.state().tools.pencil.error.clone().unwrap_or_default();
    assert!(err.contains("re-fit dropped"), "{err}");
    // Undo: the deletion, the three re-fits, the stroke.
    for _ in 0..5 {
        h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
        h.run_steps(1);
    }
    assert!(
        h.state().doc().curves.is_empty(),
        "undo removes the pencil curve"
    );
}

/// The unsaved-changes prompt guards New; F1 shows the shortcut help.
#[test]
fn unsaved_changes_prompt_and_help() {
    let mut h = harness(EditorApp::new(default_document(), None));
    assert!(h.state().title().starts_with("Conica — Untitled"));
    assert!(!h.state().title().ends_with(" •"));
    // A change makes the document dirty.
    h.state_mut().apply_command(
        conica::app::editor::commands::Command::SetVisible {
            curve: 1,
            visible: false,
        },
        "Hide",
    );
    h.run_steps(1);
    assert!(h.state().title().ends_with(" •"));
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::N);
    h.run_steps(2);
    assert!(
        h.query_by_label("Unsaved changes").is_some(),
        "the prompt is shown"
    );
    h.get_by_label("Cancel").click();
    h.run_steps(2);
    assert_eq!(h.state().doc().curves.len(), 2, "cancel keeps the document");
    assert!(h.query_by_label("Unsaved changes").is_none());
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::N);
    h.run_steps(2);
    h.get_by_label("Discard changes").click();
    h.run_steps(2);
    assert!(h.state().doc().curves.is_empty(), "discard runs New");
    assert!(!h.state().history().is_dirty());

    assert!(h.query_by_label("Fit to content").is_none());
    h.key_press(egui::Key::F1);
    h.run_steps(2);
    assert!(h.state().show_help);
    assert!(
        h.query_by_label("Fit to content").is_some(),
        "the help lists the shortcuts"
    );
}

/// File > Export canvas as PNG renders the canvas's scene and view offscreen at the canvas's
/// size; File > Export curvature data writes the selected curve's CSV.
#[test]
fn png_and_csv_exports_of_the_canvas_and_the_curve() {
    let mut h = harness(EditorApp::new(default_document(), None));
    settle(&mut h);
    let dir = std::env::temp_dir().join(format!("conica-editor-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let png = dir.join("canvas.png");
    h.state().export_png(&png).expect("png export");
    let rect = h.state().view.last.expect("canvas laid out").rect;
    let img = image::open(&png).expect("a PNG").to_rgba8();
    assert_eq!(
        img.dimensions(),
        (rect.width().round() as u32, rect.height().round() as u32)
    );
    // Not just background: the curves and overlays are drawn (more than one distinct colour in
    // a good share of the pixels).
    let bg = *img.get_pixel(0, 0);
    let drawn = img.pixels().filter(|p| **p != bg).count();
    assert!(
        drawn > 1000,
        "only {drawn} pixels differ from the background"
    );
    let csv = dir.join("curve.csv");
    h.state().export_csv(&csv).expect("csv export");
    let text = std::fs::read_to_string(&csv).expect("csv");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "source,index,t,s,r,kappa,k,kappa_m");
    let curve_rows = lines.iter().filter(|l| l.starts_with("curve,")).count();
    let poly_rows = lines.iter().filter(|l| l.starts_with("polyline,")).count();
    assert_eq!(curve_rows, 1001);
    assert_eq!(poly_rows, h.state().doc().polyline.edges + 1);
}

/// Save As through the file dialog writes a project that reads back equal; Open (after the
/// unsaved-changes prompt) restores it; both land in the recent files; Export SVG writes a file
/// the importer reads with every curve.
#[test]
fn save_as_open_and_export_through_the_file_dialog() {
    use conica::app::editor::files::Purpose;
    let dir = std::env::temp_dir().join(format!("conica-editor-ui-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut h = harness(EditorApp::new(default_document(), None));
    h.state_mut().open_dialog(Purpose::SaveAs);
    if let Some(d) = h.state_mut().files.dialog.as_mut() {
        d.dir = dir.clone();
        d.name = "saved.conica.json".into();
    }
    h.run_steps(2);
    h.get_by_label("Save").click();
    h.run_steps(2);
    let path = dir.join("saved.conica.json");
    assert!(h.state().files.dialog.is_none(), "the dialog closed");
    let back = conica::app::project::read_project(&path).expect("the project was written");
    assert_eq!(back.curves, h.state().doc().curves);
    assert_eq!(h.state().document.path.as_deref(), Some(path.as_path()));
    assert!(h.state().title().contains("saved.conica.json") && !h.state().title().ends_with(" •"));
    assert_eq!(h.state().settings.recent.first(), Some(&path));

    // Change the document, then open the saved file: the prompt comes first.
    let saved = h.state().doc().curves.clone();
    let mut b = bezier_of(h.state().doc(), 0);
    let before = b.points()[2];
    b.points_mut()[2] += DVec2::new(1.0, 1.0);
    h.state_mut().apply_command(
        conica::app::editor::commands::Command::MovePoints {
            curve: 0,
            moves: vec![(2, before, b.points()[2])],
        },
        "Move",
    );
    h.run_steps(1);
    assert_ne!(h.state().doc().curves, saved);
    h.state_mut()
        .request(conica::app::editor::files::Discarding::Open(path.clone()));
    h.run_steps(2);
    h.get_by_label("Discard changes").click();
    h.run_steps(2);
    assert_eq!(h.state().doc().curves, saved, "the saved curves are back");
    assert!(!h.state().history().is_dirty());

    // Export SVG.
    h.state_mut().open_dialog(Purpose::ExportSvg);
    if let Some(d) = h.state_mut().files.dialog.as_mut() {
        d.dir = dir.clone();
        d.name = "out.svg".into();
    }
    h.run_steps(2);
    h.get_by_label("Save").click();
    h.run_steps(2);
    let (imported, project) =
        conica::app::editor::files::open_file(&dir.join("out.svg")).expect("the SVG reads back");
    assert!(!project);
    assert_eq!(imported.curves.len(), saved.len());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Hover is linked: the canvas point under the cursor is marked in the scene and drives the plot's
/// marker line; hovering the plot highlights the curve point with the plot's abscissa (further
/// right on the k(r) plot, further along the curve). The light theme switches the visuals.
#[test]
fn hover_links_canvas_and_plot_and_theme_switches() {
    let mut h = harness(EditorApp::new(default_document(), None));
    let s = h.state().cache.entries[0]
        .as_ref()
        .expect("entry")
        .smooth
        .samples[150];
    let p = screen(&h, s.point);
    h.hover_at(p);
    h.run_steps(2);
    let link = h.state().hover.link.expect("hovering the curve");
    assert_eq!(link.curve, 0);
    assert!(
        (link.t - s.t).abs() <= 1.0 / 400.0 + 1e-12,
        "t {} vs {}",
        link.t,
        s.t
    );
    let pal = Palette::of(h.state().settings.theme);
    let marked = |h: &Harness<'static, EditorApp>| {
        h.state()
            .scene()
            .markers
            .iter()
            .filter(|m| m.outline == pal.highlight)
            .map(|m| m.pos)
            .collect::<Vec<_>>()
    };
    assert_eq!(
        marked(&h),
        vec![s.point],
        "the hovered point is highlighted"
    );

    // The plot: two positions along its x axis, the right one further along the curve.
    let y = H - 110.0;
    let mut ts = Vec::new();
    for x in [400.0, 900.0] {
        h.hover_at(pos2(x, y));
        h.run_steps(2);
        let l = h.state().hover.link.expect("hovering the plot");
        assert_eq!(l.curve, 0);
        let samples = &h.state().cache.entries[0]
            .as_ref()
            .expect("entry")
            .smooth
            .samples;
        let q = samples.iter().find(|s| s.t == l.t).expect("a sample").point;
        assert_eq!(marked(&h), vec![q], "the canvas marks the plot's point");
        ts.push(l.t);
    }
    assert!(ts[1] > ts[0], "{ts:?}");
    // Over the side panel: no hover, no highlight.
    h.hover_at(pos2(150.0, 300.0));
    h.run_steps(2);
    assert!(h.state().hover.link.is_none());
    assert!(marked(&h).is_empty());

    // Light theme.
    assert!(h.ctx.global_style().visuals.dark_mode);
    h.state_mut().settings.theme = conica::app::editor::theme::ThemeKind::Light;
    h.run_steps(2);
    assert!(!h.ctx.global_style().visuals.dark_mode);
    let img = h.render().expect("render");
    let bg = Palette::of(conica::app::editor::theme::ThemeKind::Light).background;
    let px = img.get_pixel(1100, 80);
    let g = |v: f32| (v * 255.0).round() as i32;
    assert!(
        (i32::from(px[0]) - g(bg.r)).abs() <= 2 && (i32::from(px[2]) - g(bg.b)).abs() <= 2,
        "light canvas background: {px:?}"
    );
}

/// Select tool: click selects a control point, shift-click adds one, a box selects what it
/// encloses; arrow keys nudge by one pixel; Delete removes the selected points; Elevate degree
/// keeps the curve (checked by evaluation) — each one undo step.
#[test]
fn select_nudge_delete_and_elevate() {
    let mut h = harness(EditorApp::new(default_document(), None));
    let b0 = bezier_of(h.state().doc(), 0);
    let p3 = screen(&h, b0.points()[3]);
    click(&mut h, p3);
    assert_eq!(h.state().selection.focus, Some(0));
    assert_eq!(h.state().selection.points_of(0), vec![3]);
    // Shift-click adds point 5.
    let p5 = screen(&h, b0.points()[5]);
    h.hover_at(p5);
    h.run_steps(1);
    h.event(Event::ModifiersChanged(Modifiers::SHIFT));
    for pressed in [true, false] {
        h.event(Event::PointerButton {
            pos: p5,
            button: PointerButton::Primary,
            pressed,
            modifiers: Modifiers::SHIFT,
        });
        h.run_steps(1);
    }
    h.event(Event::ModifiersChanged(Modifiers::NONE));
    h.run_steps(2);
    let mut sel = h.state().selection.points_of(0);
    sel.sort_unstable();
    assert_eq!(sel, vec![3, 5]);

    // Nudge right: both move by exactly one pixel in document units.
    let zoom = h.state().view.zoom();
    h.key_press(egui::Key::ArrowRight);
    h.run_steps(1);
    let b1 = bezier_of(h.state().doc(), 0);
    for i in 0..b0.points().len() {
        let d = b1.points()[i] - b0.points()[i];
        let want = if i == 3 || i == 5 {
            DVec2::new(1.0 / zoom, 0.0)
        } else {
            DVec2::ZERO
        };
        assert!((d - want).length() < 1e-12, "point {i} moved by {d}");
    }
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(1);
    assert_eq!(bezier_of(h.state().doc(), 0), b0);

    // Box select around points 0 and 1 of curve 0 only.
    let (q0, q1) = (screen(&h, b0.points()[0]), screen(&h, b0.points()[1]));
    let lo = pos2(q0.x.min(q1.x) - 14.0, q0.y.min(q1.y) - 14.0);
    let hi = pos2(q0.x.max(q1.x) + 14.0, q0.y.max(q1.y) + 14.0);
    let inside: Vec<usize> = b0
        .points()
        .iter()
        .enumerate()
        .filter(|(_, p)| egui::Rect::from_two_pos(lo, hi).contains(screen(&h, **p)))
        .map(|(i, _)| i)
        .collect();
    assert!(inside.contains(&0) && inside.contains(&1));
    drag(&mut h, lo, hi, 4);
    assert_eq!(
        bezier_of(h.state().doc(), 0),
        b0,
        "a box drag moves nothing"
    );
    let mut sel = h.state().selection.points_of(0);
    sel.sort_unstable();
    assert_eq!(sel, inside, "the box selects the points inside it");

    // Delete them: a Bézier with the other points.
    h.key_press(egui::Key::Delete);
    h.run_steps(1);
    let b2 = bezier_of(h.state().doc(), 0);
    let want: Vec<DVec2> = b0
        .points()
        .iter()
        .enumerate()
        .filter(|(i, _)| !inside.contains(i))
        .map(|(_, p)| *p)
        .collect();
    assert_eq!(b2.points(), want.as_slice());
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(1);
    assert_eq!(bezier_of(h.state().doc(), 0), b0);

    // Elevate the degree: one more point, the same curve.
    h.get_by_label("Elevate degree").click();
    h.run_steps(2);
    let b3 = bezier_of(h.state().doc(), 0);
    assert_eq!(b3.degree(), b0.degree() + 1);
    for k in 0..=20 {
        let t = k as f64 / 20.0;
        assert!((b3.eval(t) - b0.eval(t)).length() < 1e-12, "t = {t}");
    }
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(1);
    assert_eq!(bezier_of(h.state().doc(), 0), b0);
}

/// The ψ(t1) tab: ψ over the golden section's bracket, its smallest value at the optimum the
/// polyline uses (no grid value below the polyline's own ψ); the Hausdorff tab: one point per
/// fitted arc, each within ε, the fit's certificate their maximum.
#[test]
fn psi_and_hausdorff_tabs_show_consistent_data() {
    let mut h = harness(EditorApp::new(default_document(), None));
    let tabs_top = h.get_by_label("ψ(t1)").rect().top();
    h.get_by_label("ψ(t1)").click();
    settle_jobs(&mut h);
    assert_eq!(h.state().settings.plot_tab, PlotTab::Psi);
    let e = h.state().cache.entries[0].as_ref().expect("entry");
    let psi = e.psi.value.as_ref().expect("ψ computed");
    let own = e.polyline.as_ref().expect("polyline").aal.pieces[0].psi;
    assert!(
        psi.points.len() > 40,
        "{} of 49 values defined",
        psi.points.len()
    );
    let (lo, hi) = e.polyline.as_ref().expect("polyline").aal.pieces[0]
        .golden
        .initial_bracket;
    assert!(
        psi.points
            .iter()
            .all(|p| p[0] >= lo - 1e-12 && p[0] <= hi + 1e-12)
    );
    for p in &psi.points {
        assert!(
            p[1] >= own * (1.0 - 1e-6),
            "ψ({}) = {} below the optimum's {own}",
            p[0],
            p[1]
        );
    }
    let data = plot_data(e, PlotTab::Psi);
    assert_eq!(data.line, psi.points);

    assert_eq!(
        h.get_by_label("ψ(t1)").rect().top(),
        tabs_top,
        "the plot panel keeps its height"
    );
    h.get_by_label("Hausdorff per arc").click();
    settle_jobs(&mut h);
    assert_eq!(h.state().settings.plot_tab, PlotTab::Hausdorff);
    let e = h.state().cache.entries[0].as_ref().expect("entry");
    assert_eq!(e.fit.error, None);
    let fit = e.fit().expect("the Hausdorff tab computes the fit");
    let data = plot_data(e, PlotTab::Hausdorff);
    assert_eq!(data.points.len(), fit.spline.count);
    let max = data.points.iter().map(|p| p[1]).fold(0.0, f64::max);
    assert_eq!(max, fit.spline.max_hausdorff);
    assert!(max <= fit.spline.tolerance);
}

/// Recovery: a change writes a recovery copy; a new session offers it and Restore brings the
/// changed document back (unsaved); saving removes the copy.
#[test]
fn recovery_copy_is_written_offered_and_restored() {
    use conica::app::fileio::RecoveryStore;
    let dir = std::env::temp_dir().join(format!("conica-recovery-ui-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut app = EditorApp::new(default_document(), None);
    app.files.recovery = Some(RecoveryStore::at(&dir));
    let mut h = harness(app);
    h.state_mut().apply_command(
        conica::app::editor::commands::Command::SetVisible {
            curve: 0,
            visible: false,
        },
        "Hide",
    );
    h.run_steps(2);
    let changed = h.state().doc().clone();
    let store = RecoveryStore::at(&dir);
    let (found, bad) = store.list().expect("list");
    assert!(bad.is_empty());
    assert_eq!(found.len(), 1, "one recovery copy written");

    let mut app = EditorApp::new(default_document(), None);
    app.files.recovery = Some(RecoveryStore::at(&dir));
    app.files.offered = found;
    let mut h = harness(app);
    assert!(h.query_by_label("Recover unsaved work").is_some());
    h.get_by_label("Restore").click();
    h.run_steps(2);
    assert_eq!(*h.state().doc(), changed, "the changed document is back");
    assert!(h.state().history().is_dirty(), "and unsaved");
    assert!(h.query_by_label("Recover unsaved work").is_none());
    assert_eq!(
        store.list().expect("list").0.len(),
        1,
        "its copy stays until saved"
    );
    let p = dir.join("recovered.conica.json");
    assert!(h.state_mut().save_to(&p));
    assert!(
        store.list().expect("list").0.is_empty(),
        "saving removes the copy"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 7's B-spline curve kind: editing a control point keeps it a quadratic B-spline and rings
/// the joints that lost curvature continuity; "Restore AAL (re-fit)" makes every joint
/// continuous again with the same number of control points, close to the edited curve; the
/// SVG export is its chain of quadratic Béziers.
#[test]
fn bspline_kind_edit_shows_broken_joints_and_restore_refits() {
    use conica::geom::ParamCurve;
    use conica::geom::bspline::QuadraticBSpline;
    // An AAL polygon of a circle arc: equal areas, so curvature continuous.
    let ctrl: Vec<DVec2> = (0..=12)
        .map(|i| {
            let a = 0.3 * i as f64;
            DVec2::new(5.0 * a.cos(), 5.0 * a.sin())
        })
        .collect();
    let b = QuadraticBSpline::new(ctrl.clone()).expect("bspline");
    assert!(conica::app::editor::scene::broken_joints(&b).is_empty());
    let mut doc = default_document();
    doc.curves.truncate(1);
    doc.curves[0].curve = b.clone().into();
    let mut app = EditorApp::new(doc, None);
    // The read-outs (with the restore button) at the side panel's end are on screen.
    app.settings.show_plots = false;
    let mut h = harness_sized(app, W, 1600.0);
    h.run_steps(2);
    // Drag control point 6 outward through the UI.
    let a = screen(&h, ctrl[6]);
    drag(&mut h, a, a + egui::vec2(25.0, -15.0), 4);
    let AnyCurve::BSpline { bspline: edited } = h.state().doc().curves[0].curve.clone() else {
        panic!("still a B-spline")
    };
    assert_ne!(edited.control()[6], ctrl[6]);
    let broken = conica::app::editor::scene::broken_joints(&edited);
    // Point 6 enters the areas A_5, A_6, A_7; joint j compares A_j with A_{j+1}: joints 4..=7.
    assert_eq!(
        broken,
        vec![4, 5, 6, 7],
        "the joints next to the moved point"
    );
    let rings = h
        .state()
        .scene()
        .markers
        .iter()
        .filter(|m| m.outline == Palette::of(h.state().settings.theme).broken_joint)
        .count();
    assert_eq!(rings, 4, "each is ringed");
    assert!(
        h.query_by_label_contains("not curvature continuous at 4 joint")
            .is_some()
    );

    h.get_by_label("Restore AAL (re-fit)").click();
    h.run_steps(2);
    let AnyCurve::BSpline { bspline: fixed } = h.state().doc().curves[0].curve.clone() else {
        panic!("still a B-spline")
    };
    assert_eq!(fixed.control().len(), ctrl.len());
    assert!(conica::app::editor::scene::broken_joints(&fixed).is_empty());
    assert!(fixed.max_relative_curvature_jump().expect("jumps") < 1e-8);
    // Close to the edited curve: every point of one within 2 % of the size of the other.
    let size = 10.0;
    let (d0, d1) = fixed.domain();
    let dense: Vec<DVec2> = (0..=400)
        .map(|k| edited.eval(edited.domain().1 * k as f64 / 400.0))
        .collect();
    for k in 0..=100 {
        let p = fixed.eval(d0 + (d1 - d0) * k as f64 / 100.0);
        let d = dense
            .iter()
            .map(|q| (*q - p).length())
            .fold(f64::INFINITY, f64::min);
        assert!(
            d < 0.02 * size,
            "re-fitted point {p} is {d} from the edited curve"
        );
    }
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(1);
    assert_eq!(
        h.state().doc().curves[0].curve,
        edited.clone().into(),
        "restore is one undo step"
    );

    // SVG export: one quadratic per span.
    let dir = std::env::temp_dir().join(format!("conica-bspline-svg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let p = dir.join("b.svg");
    conica::app::editor::files::export_svg_file(&p, h.state().doc()).expect("export");
    let text = std::fs::read_to_string(&p).expect("read");
    assert!(text.contains('Q'), "quadratic segments in the path data");
    let (imported, _) = conica::app::editor::files::open_file(&p).expect("import");
    let AnyCurve::Path { path } = &imported.curves[0].curve else {
        panic!("imported as a path")
    };
    assert_eq!(path.segments().len(), edited.segment_count());
    assert!(path.segments().iter().all(|s| s.degree() == 2));
    let _ = std::fs::remove_dir_all(&dir);
}

/// File > Import SVG adds the file's curves after the document's as one undo step and shows the
/// import report (the clock drawing has elements the importer skips).
#[test]
fn import_svg_adds_curves_as_one_step_and_reports_what_was_skipped() {
    let here = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let svg = [
        here.join("../shared/data/svg/openclipart-clock01.svg"),
        std::path::PathBuf::from("/work/shared/data/svg/openclipart-clock01.svg"),
    ]
    .into_iter()
    .find(|p| p.is_file())
    .expect("shared/data beside the repository");
    let direct = conica::app::svg_import::import_svg_file(
        &svg,
        &conica::app::svg_import::ImportOptions::default(),
    )
    .expect("import");
    assert!(
        !direct.report.skipped.is_empty(),
        "the file has skipped elements"
    );
    let mut h = harness(EditorApp::new(default_document(), None));
    settle(&mut h);
    let before = h.state().doc().clone();
    h.state_mut().import_svg(&svg);
    settle(&mut h);
    let doc = h.state().doc();
    assert_eq!(
        doc.curves.len(),
        before.curves.len() + direct.document.curves.len()
    );
    assert_eq!(&doc.curves[..before.curves.len()], &before.curves[..]);
    assert_eq!(
        &doc.curves[before.curves.len()..],
        &direct.document.curves[..]
    );
    let report = h.state().import_report.clone().expect("a report is shown");
    for s in &direct.report.skipped {
        assert!(
            report.contains(&s.element),
            "{} missing in the report",
            s.element
        );
    }
    // One undo step removes them all.
    h.state_mut().undo();
    assert_eq!(*h.state().doc(), before);
}

/// File > Export SVG with overlays writes the curves and each overlay shown on the canvas as its
/// own group, in the canvas's colour; hidden overlays are left out.
#[test]
fn svg_export_with_overlays_uses_the_canvas_colours() {
    let mut doc = default_document();
    doc.overlays.aal_polyline = true;
    doc.overlays.control_polygon = true;
    doc.overlays.curvature_comb = false;
    let dir = std::env::temp_dir().join(format!("conica-editor-svg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let p = dir.join("layers.svg");
    let pal = Palette::of(conica::app::editor::theme::ThemeKind::Light);
    conica::app::editor::files::export_svg_layers_file(&p, &doc, &pal).expect("export");
    let text = std::fs::read_to_string(&p).expect("written");
    let hex = |c: conica::render::Rgba| {
        format!(
            "#{:02x}{:02x}{:02x}",
            (c.r * 255.0).round() as u8,
            (c.g * 255.0).round() as u8,
            (c.b * 255.0).round() as u8
        )
    };
    for (id, colour) in [
        ("curve", pal.curve),
        ("polyline", pal.overlay(OverlayId::AalPolyline)),
        ("polygon", pal.overlay(OverlayId::ControlPolygon)),
    ] {
        let tag = format!("<g id=\"{id}\" stroke=\"{}\"", hex(colour));
        assert!(text.contains(&tag), "{tag} missing");
    }
    assert!(
        !text.contains("<g id=\"comb\""),
        "a hidden overlay is not exported"
    );
}

/// With "SVG arcs stay exact" on, Import SVG adds a circle as one exact formula curve.
#[test]
fn import_svg_with_exact_arcs_gives_an_exact_circle() {
    let dir = std::env::temp_dir().join(format!("conica-editor-exact-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let p = dir.join("c.svg");
    std::fs::write(
        &p,
        r#"<svg xmlns="http://www.w3.org/2000/svg"><circle cx="1" cy="1" r="3"/></svg>"#,
    )
    .expect("write");
    let mut h = harness(EditorApp::new(default_document(), None));
    h.state_mut().settings.exact_arcs = true;
    let n = h.state().doc().curves.len();
    h.state_mut().import_svg(&p);
    let doc = h.state().doc();
    assert_eq!(doc.curves.len(), n + 1);
    let c = &doc.curves[n].curve;
    assert!(matches!(c, AnyCurve::Formula { .. }));
    use conica::geom::ParamCurve;
    let (a, b) = c.domain();
    for i in 0..=16 {
        let q = c.eval(a + (b - a) * f64::from(i) / 16.0);
        // y is flipped on import: the centre is (1, −1).
        assert!(((q - DVec2::new(1.0, -1.0)).length() - 3.0).abs() < 1e-12);
    }
}

/// A screen point of the canvas at least 60 px from every control point and curve point (a
/// primary drag there hits nothing).
fn empty_canvas_point(h: &Harness<'static, EditorApp>) -> Pos2 {
    let app = h.state();
    let xf = app.view.last.expect("xf");
    let mut pts: Vec<Pos2> = vec![];
    for it in &app.doc().curves {
        pts.extend(
            it.curve
                .control_points()
                .iter()
                .map(|q| xf.pos_on_screen(*q)),
        );
    }
    for e in app.cache.entries.iter().flatten() {
        pts.extend(e.smooth.flattened.iter().map(|q| xf.pos_on_screen(*q)));
    }
    let r = xf.rect.shrink(80.0);
    (0..=20)
        .flat_map(|i| (0..=20).map(move |j| (i, j)))
        .map(|(i, j)| {
            pos2(
                r.left() + r.width() * i as f32 / 20.0,
                r.top() + r.height() * j as f32 / 20.0,
            )
        })
        .find(|p| pts.iter().all(|q| q.distance(*p) > 60.0))
        .expect("an empty spot on the canvas")
}

/// Issue 15 item 11: Ctrl+Y redoes what Ctrl+Z undid (as Ctrl+Shift+Z does).
#[test]
fn ctrl_y_and_ctrl_shift_z_redo() {
    let mut h = harness(EditorApp::new(default_document(), None));
    let before = h.state().doc().clone();
    let p4 = bezier_of(&before, 0).points()[4];
    let a = screen(&h, p4);
    drag(&mut h, a, a + egui::vec2(30.0, -20.0), 4);
    let changed = h.state().doc().clone();
    assert_ne!(changed, before, "the drag changed the curve");
    for redo in [
        (Modifiers::COMMAND, egui::Key::Y),
        (Modifiers::COMMAND | Modifiers::SHIFT, egui::Key::Z),
    ] {
        h.key_press_modifiers(Modifiers::COMMAND, egui::Key::Z);
        h.run_steps(1);
        assert_eq!(*h.state().doc(), before, "Ctrl+Z undoes");
        assert_eq!(h.state().history().redo_len(), 1);
        h.key_press_modifiers(redo.0, redo.1);
        h.run_steps(1);
        assert_eq!(*h.state().doc(), changed, "{redo:?} redoes");
        assert_eq!(h.state().history().redo_len(), 0);
    }
}

/// Issue 15 item 11: space + primary drag pans (the document point under the pointer stays
/// under it, nothing is edited or selected); the same drag without space does not pan; + and −
/// (and =) zoom by 1.25 and 0.8 about the point under the cursor.
#[test]
fn space_drag_pans_and_plus_minus_zoom_at_the_cursor() {
    let mut h = harness(EditorApp::new(default_document(), None));
    let doc = h.state().doc().clone();
    let a = empty_canvas_point(&h);
    let b = a + egui::vec2(-70.0, 45.0);
    let grabbed = doc_at(&h, a);
    let (c0, z0) = (h.state().view.centre(), h.state().view.zoom());
    h.key_down(egui::Key::Space);
    h.run_steps(1);
    drag(&mut h, a, b, 5);
    h.key_up(egui::Key::Space);
    h.run_steps(1);
    let under = doc_at(&h, b);
    assert!((under - grabbed).length() < 1e-9, "{under} vs {grabbed}");
    assert_ne!(h.state().view.centre(), c0);
    assert_eq!(h.state().view.zoom(), z0);
    assert_eq!(*h.state().doc(), doc, "panning edits nothing");
    assert!(h.state().selection.is_empty(), "and selects nothing");
    // Without space the drag is the select tool's box: the view stays.
    let c1 = h.state().view.centre();
    drag(&mut h, a, b, 5);
    assert_eq!(h.state().view.centre(), c1, "no pan without space");

    let p = empty_canvas_point(&h);
    h.hover_at(p);
    h.run_steps(1);
    for (key, factor) in [
        (egui::Key::Plus, 1.25),
        (egui::Key::Minus, 0.8),
        (egui::Key::Equals, 1.25),
    ] {
        let at = doc_at(&h, p);
        let z = h.state().view.zoom();
        h.key_press(key);
        h.run_steps(2);
        let z1 = h.state().view.zoom();
        assert!((z1 / z - factor).abs() < 1e-12, "{key:?}: ×{}", z1 / z);
        let after = doc_at(&h, p);
        assert!((after - at).length() < 1e-6 / z1, "{key:?}: {at} → {after}");
    }
    assert_eq!(*h.state().doc(), doc);
}

/// Issue 15 item 11: a file dropped on the window opens (a project: the document and its path;
/// an SVG: its curves); with unsaved changes the drop asks first and the document stays until
/// the answer.
#[test]
fn dropped_files_open_and_ask_before_discarding_changes() {
    use conica::app::document::CurveItem;
    let dir = std::env::temp_dir().join(format!("conica-drop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let proj = dir.join("dropped.conica.json");
    let mut written = default_document();
    written.curves.truncate(1);
    written.curves[0].name = "dropped".into();
    written.polyline.edges = 17;
    conica::app::project::write_project(&proj, &written).expect("write");
    let svg = dir.join("dropped.svg");
    std::fs::write(
        &svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M 0 0 C 10 -20 30 -20 40 0"/></svg>"#,
    )
    .expect("write");
    /// A file as a desktop drop hands it to egui.
    #[derive(Debug)]
    struct Dropped(std::path::PathBuf);
    impl egui::DroppedFile for Dropped {
        fn path(&self) -> &std::path::Path {
            &self.0
        }
        fn bytes(&self) -> Result<Vec<u8>, String> {
            std::fs::read(&self.0).map_err(|e| e.to_string())
        }
    }
    let drop = |h: &mut Harness<'static, EditorApp>, p: &std::path::Path| {
        h.input_mut()
            .dropped_files
            .push(std::sync::Arc::new(Dropped(p.to_path_buf())));
        h.run_steps(2);
    };

    let mut h = harness(EditorApp::new(default_document(), None));
    drop(&mut h, &proj);
    assert_eq!(*h.state().doc(), written, "the dropped project is open");
    assert_eq!(h.state().document.path.as_deref(), Some(proj.as_path()));
    assert!(h.state().title().contains("dropped.conica.json"));
    assert!(!h.state().history().is_dirty());

    // Unsaved changes: the drop asks; Cancel keeps the document, Discard opens the file.
    h.state_mut().apply_command(
        conica::app::editor::commands::Command::SetVisible {
            curve: 0,
            visible: false,
        },
        "Hide",
    );
    h.run_steps(1);
    let edited = h.state().doc().clone();
    drop(&mut h, &svg);
    assert!(h.query_by_label("Unsaved changes").is_some(), "asks first");
    assert_eq!(*h.state().doc(), edited, "nothing replaced yet");
    h.get_by_label("Cancel").click();
    h.run_steps(2);
    assert_eq!(*h.state().doc(), edited, "Cancel keeps the edit");
    drop(&mut h, &svg);
    h.get_by_label("Discard changes").click();
    h.run_steps(2);
    let doc = h.state().doc();
    assert_eq!(doc.curves.len(), 1);
    let CurveItem { curve, .. } = &doc.curves[0];
    // The SVG's cubic, y flipped on import.
    let AnyCurve::Path { path } = curve else {
        panic!("a path: {}", curve.kind_name())
    };
    assert_eq!(
        path.segments()[0].points(),
        &[
            DVec2::new(0.0, 0.0),
            DVec2::new(10.0, 20.0),
            DVec2::new(30.0, 20.0),
            DVec2::new(40.0, 0.0)
        ]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 15 item 11: the κ(s) tab plots the Euclidean curvature against arc length: κ from the
/// curve's derivatives and s by Simpson's rule on |f'|, both computed here.
#[test]
fn curvature_tab_plots_kappa_against_arc_length() {
    use conica::geom::ParamCurve;
    let mut h = harness(EditorApp::new(default_document(), None));
    h.get_by_label("Curvature κ(s)").click();
    settle(&mut h);
    assert_eq!(h.state().settings.plot_tab, PlotTab::Curvature);
    let e = h.state().cache.entries[0].as_ref().expect("entry");
    let data = plot_data(e, PlotTab::Curvature);
    let b = bezier_of(h.state().doc(), 0);
    assert_eq!(data.line.len(), e.smooth.samples.len());
    assert!(data.line.len() >= 100 && data.points.is_empty());
    let speed = |t: f64| b.derivs(t, 1)[1].length();
    let mut t_prev = 0.0;
    let s_exact: Vec<f64> = e
        .smooth
        .samples
        .iter()
        .scan(0.0, |s, smp| {
            let m = 64;
            let h_ = (smp.t - t_prev) / m as f64;
            *s += (0..m)
                .map(|j| {
                    let a = t_prev + h_ * j as f64;
                    h_ / 6.0 * (speed(a) + 4.0 * speed(a + 0.5 * h_) + speed(a + h_))
                })
                .sum::<f64>();
            t_prev = smp.t;
            Some(*s)
        })
        .collect();
    let total = *s_exact.last().expect("samples");
    let mut worst: f64 = 0.0;
    for ((smp, xy), s) in e.smooth.samples.iter().zip(&data.line).zip(&s_exact) {
        // s to plotting accuracy (the cache integrates |f'| by the trapezoidal rule on its 400
        // samples: measured within 1.4e-6 of the length here), κ to rounding.
        worst = worst.max((xy[0] - s).abs() / total);
        assert!(
            (xy[0] - s).abs() < 1e-5 * total,
            "s({}) = {} vs {s}",
            smp.t,
            xy[0]
        );
        let d = b.derivs(smp.t, 2);
        let kappa = (d[1].x * d[2].y - d[1].y * d[2].x) / d[1].length().powi(3);
        assert!(
            (xy[1] - kappa).abs() < 1e-9 * kappa.abs().max(1e-3),
            "κ({}) = {} vs {kappa}",
            smp.t,
            xy[1]
        );
    }
    println!("κ(s) tab: s within {worst:e} of the length");
}

/// Issue 15 item 11: the pencil's "cubic path" output (chosen in its options panel) is the
/// smoothing spline of the stroke: cubic segments, C1 at the joints, equal to `fit_stroke` of
/// the recorded samples computed here, and close to the stroke.
#[test]
fn pencil_cubic_path_output_is_the_smoothing_spline() {
    let mut doc = default_document();
    doc.curves.clear();
    let mut h = harness(EditorApp::new(doc, None));
    h.key_press(egui::Key::D);
    h.run_steps(2);
    h.get_by_label("cubic path").click();
    h.run_steps(1);
    assert_eq!(
        h.state().tools.pencil.options.output,
        conica::app::editor::tools::pencil::PencilOutput::CubicPath
    );
    // An S: two half circles of radius 90 px.
    let c = pos2(700.0, 380.0);
    let at = |k: usize| {
        let a = std::f32::consts::PI * (k % 60) as f32 / 60.0;
        if k < 60 {
            c + egui::vec2(-90.0 * a.cos(), -90.0 * a.sin())
        } else {
            c + egui::vec2(180.0, 0.0) + egui::vec2(-90.0 * a.cos(), 90.0 * a.sin())
        }
    };
    h.hover_at(at(0));
    h.run_steps(1);
    press(&mut h, at(0), true);
    h.run_steps(1);
    for k in 1..120 {
        h.hover_at(at(k));
        h.run_steps(1);
    }
    press(&mut h, at(119), false);
    h.run_steps(1);
    wait_for_pencil(&mut h);
    let app = h.state();
    assert_eq!(app.doc().curves.len(), 1, "{:?}", app.tools.pencil.error);
    let AnyCurve::Path { path } = &app.doc().curves[0].curve else {
        panic!(
            "a cubic path, not {}",
            app.doc().curves[0].curve.kind_name()
        )
    };
    assert!(path.segments().iter().all(|s| s.degree() == 3));
    for w in path.segments().windows(2) {
        let (p, q) = (w[0].points(), w[1].points());
        assert_eq!(p[3], q[0]);
        let (u, v) = (p[3] - p[2], q[1] - q[0]);
        assert!(
            u.perp_dot(v).abs() <= 1e-9 * u.length() * v.length(),
            "G1 joint"
        );
    }
    let kept = app.tools.pencil.kept.as_ref().expect("kept");
    assert_eq!(kept.samples.len(), 120, "every pointer event is a sample");
    assert_eq!(kept.control_points, 1 + 3 * path.segments().len());
    let o = app.tools.pencil.options;
    let opts = conica::geom::stroke::StrokeOptions {
        smoothing_tolerance: o.smoothing_px / kept.zoom,
        corner_window: 10.0 / kept.zoom,
        ..Default::default()
    };
    let fit = conica::geom::stroke::fit_stroke(&kept.samples, &opts).expect("fit");
    assert_eq!(*path, fit.path, "the smoothing spline itself");
    let xf = app.view.last.expect("xf");
    let flat = &app.cache.entries[0]
        .as_ref()
        .expect("entry")
        .smooth
        .flattened;
    let bound = (2.5 * o.smoothing_px + 1.0) as f32;
    for k in 0..120 {
        let d = conica::app::editor::tools::screen_dist_to_polyline(&xf, at(k), flat);
        assert!(d < bound, "stroke point {k}: {d} px from the curve");
    }
}

/// Issue 15 item 8: recovery at start-up as it happens. A child process edits a document with
/// the recovery store of its data folder (`FileState::with_recovery`, as the window's start does,
/// with `XDG_DATA_HOME` pointing at a fresh folder) and aborts without saving; a second child
/// starts the same way, is offered the copy and restores it; a third answers Later (the copy
/// stays), a fourth Discard all (it goes).
#[test]
fn recovery_after_a_crash_is_offered_at_start_and_restored() {
    use conica::app::editor::files::FileState;
    match std::env::var("CONICA_RECOVERY_PHASE").as_deref() {
        Ok("crash") => {
            let mut app = EditorApp::new(default_document(), None);
            app.files = FileState::with_recovery();
            assert!(app.files.offered.is_empty(), "a fresh data folder");
            let mut h = harness(app);
            h.state_mut().apply_command(
                conica::app::editor::commands::Command::SetVisible {
                    curve: 1,
                    visible: false,
                },
                "Hide",
            );
            h.run_steps(3);
            // The crash: no save, no destructors.
            std::process::abort();
        }
        Ok("restart") => {
            let mut app = EditorApp::new(default_document(), None);
            app.files = FileState::with_recovery();
            assert_eq!(app.files.offered.len(), 1, "the crashed session's copy");
            let mut h = harness(app);
            assert!(h.query_by_label("Recover unsaved work").is_some());
            h.get_by_label("Restore").click();
            h.run_steps(2);
            let mut want = default_document();
            want.curves[1].visible = false;
            assert_eq!(*h.state().doc(), want, "the edit is back");
            assert!(h.state().history().is_dirty(), "and unsaved");
            println!("\nRESTORED");
            return;
        }
        Ok("later") => {
            // "Later" keeps the copies for the next start (the status says so).
            let mut app = EditorApp::new(default_document(), None);
            app.files = FileState::with_recovery();
            assert_eq!(app.files.offered.len(), 1);
            let mut h = harness(app);
            h.get_by_label("Later").click();
            h.run_steps(2);
            assert!(h.query_by_label("Recover unsaved work").is_none());
            assert_eq!(*h.state().doc(), default_document());
            let store = h.state().files.recovery.clone().expect("store");
            assert_eq!(store.list().expect("list").0.len(), 1, "kept for later");
            // Editing this session's untitled document writes its own copy beside the kept one,
            // and New (which drops this session's copy) leaves the kept one alone.
            h.state_mut().apply_command(
                conica::app::editor::commands::Command::SetVisible {
                    curve: 0,
                    visible: false,
                },
                "Hide",
            );
            h.run_steps(3);
            assert_eq!(
                store.list().expect("list").0.len(),
                2,
                "its own copy beside it"
            );
            h.key_press_modifiers(Modifiers::COMMAND, egui::Key::N);
            h.run_steps(2);
            h.get_by_label("Discard changes").click();
            h.run_steps(2);
            let left = store.list().expect("list").0;
            assert_eq!(left.len(), 1, "the kept copy survives");
            let (_, kept) = conica::app::fileio::read_recovery_file(&left[0].path).expect("read");
            let mut want = default_document();
            want.curves[1].visible = false;
            assert_eq!(kept, want, "and it is the crashed session's document");
            println!("\nLATER");
            return;
        }
        Ok("discard") => {
            // The restored copy stays until saved: a third start offers it again; Discard all
            // removes it and keeps the start's document.
            let mut app = EditorApp::new(default_document(), None);
            app.files = FileState::with_recovery();
            assert_eq!(app.files.offered.len(), 1, "still there (never saved)");
            let mut h = harness(app);
            h.get_by_label("Discard all").click();
            h.run_steps(2);
            assert!(h.query_by_label("Recover unsaved work").is_none());
            assert_eq!(*h.state().doc(), default_document());
            let store = h.state().files.recovery.clone().expect("store");
            assert!(store.list().expect("list").0.is_empty(), "discarded");
            println!("\nDISCARDED");
            return;
        }
        _ => {}
    }
    let data = std::env::temp_dir().join(format!("conica-crash-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&data);
    let child = |phase: &str| {
        std::process::Command::new(std::env::current_exe().expect("test binary"))
            .args([
                "--exact",
                "recovery_after_a_crash_is_offered_at_start_and_restored",
                "--nocapture",
                "--test-threads=1",
            ])
            .env("CONICA_RECOVERY_PHASE", phase)
            .env("XDG_DATA_HOME", &data)
            .output()
            .expect("run the child")
    };
    let crashed = child("crash");
    assert!(!crashed.status.success(), "the first session aborts");
    let copies: Vec<_> = std::fs::read_dir(data.join("conica/recovery"))
        .expect("the recovery folder")
        .flatten()
        .collect();
    assert_eq!(copies.len(), 1, "one copy left by the crash");
    let restarted = child("restart");
    let out = String::from_utf8_lossy(&restarted.stdout);
    assert!(
        restarted.status.success() && out.contains("RESTORED"),
        "{}\n{}",
        out,
        String::from_utf8_lossy(&restarted.stderr)
    );
    let later = child("later");
    let out = String::from_utf8_lossy(&later.stdout);
    assert!(
        later.status.success() && out.contains("LATER"),
        "{}\n{}",
        out,
        String::from_utf8_lossy(&later.stderr)
    );
    let third = child("discard");
    let out = String::from_utf8_lossy(&third.stdout);
    assert!(
        third.status.success() && out.contains("DISCARDED"),
        "{}\n{}",
        out,
        String::from_utf8_lossy(&third.stderr)
    );
    let _ = std::fs::remove_dir_all(&data);
}

/// README: the Bézier tool finishes on a double-click (the double-click's point is the last
/// control point); `?` shows the shortcuts like F1; a pinch zooms about the pointer.
#[test]
fn double_click_finishes_a_bezier_question_mark_helps_and_pinch_zooms() {
    let mut doc = default_document();
    doc.curves.clear();
    let mut h = harness(EditorApp::new(doc, None));
    h.key_press(egui::Key::B);
    h.run_steps(1);
    let clicks = [pos2(500.0, 300.0), pos2(560.0, 200.0), pos2(650.0, 220.0)];
    let last = pos2(700.0, 330.0);
    let mut expect: Vec<DVec2> = clicks.iter().map(|p| doc_at(&h, *p)).collect();
    expect.push(doc_at(&h, last));
    for p in clicks {
        click(&mut h, p);
    }
    h.hover_at(last);
    h.run_steps(1);
    // The harness gives every pointer event its own 0.25 s frame, so the two releases of a
    // double-click are 0.5 s apart: allow that as a double-click (egui's default is 0.3 s).
    h.ctx
        .options_mut(|o| o.input_options.max_double_click_delay = 0.6);
    press(&mut h, last, true);
    press(&mut h, last, false);
    h.run_steps(1);
    assert_eq!(
        h.state().tools.bezier.points.len(),
        4,
        "the first click adds the point"
    );
    press(&mut h, last, true);
    press(&mut h, last, false);
    h.run_steps(1);
    settle(&mut h);
    assert_eq!(
        h.state().doc().curves.len(),
        1,
        "the double-click finished the curve"
    );
    let b = bezier_of(h.state().doc(), 0);
    assert_eq!(b.points().len(), 4);
    for (p, q) in b.points().iter().zip(&expect) {
        assert!((*p - *q).length() < 1e-12, "{p} vs {q}");
    }
    assert!(
        h.state().tools.bezier.points.is_empty(),
        "the tool starts afresh"
    );

    assert!(!h.state().show_help);
    h.key_press(egui::Key::Questionmark);
    h.run_steps(2);
    assert!(h.state().show_help, "? shows the shortcuts");
    assert!(h.query_by_label("Keyboard shortcuts").is_some());
    h.key_press(egui::Key::F1);
    h.run_steps(2);
    assert!(!h.state().show_help, "F1 hides them again");

    let p = empty_canvas_point(&h);
    h.hover_at(p);
    h.run_steps(1);
    let (at, z) = (doc_at(&h, p), h.state().view.zoom());
    h.event(Event::Zoom(1.5));
    h.run_steps(2);
    let z1 = h.state().view.zoom();
    assert!((z1 / z - 1.5).abs() < 1e-6, "pinch ×{}", z1 / z);
    assert!((doc_at(&h, p) - at).length() < 1e-6 / z1);
}

/// README: Ctrl+S saves a document that has a path (without asking), Ctrl+S on an untitled one
/// and Ctrl+Shift+S open Save As, Ctrl+O opens the Open dialog; File > Open recent reopens a file.
#[test]
fn file_shortcuts_and_open_recent() {
    use conica::app::editor::files::Purpose;
    let dir = std::env::temp_dir().join(format!("conica-keys-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let mut h = harness(EditorApp::new(default_document(), None));
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::S);
    h.run_steps(2);
    assert_eq!(
        h.state().files.dialog.as_ref().map(|d| d.purpose),
        Some(Purpose::SaveAs),
        "an untitled document asks where"
    );
    h.state_mut().files.dialog = None;
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::O);
    h.run_steps(2);
    assert_eq!(
        h.state().files.dialog.as_ref().map(|d| d.purpose),
        Some(Purpose::Open)
    );
    h.state_mut().files.dialog = None;
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, egui::Key::S);
    h.run_steps(2);
    assert_eq!(
        h.state().files.dialog.as_ref().map(|d| d.purpose),
        Some(Purpose::SaveAs)
    );
    h.state_mut().files.dialog = None;
    // With a path, Ctrl+S writes the project there.
    let p = dir.join("keys.conica.json");
    assert!(h.state_mut().save_to(&p));
    h.state_mut().apply_command(
        conica::app::editor::commands::Command::SetVisible {
            curve: 0,
            visible: false,
        },
        "Hide",
    );
    h.run_steps(1);
    assert!(h.state().history().is_dirty());
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::S);
    h.run_steps(2);
    assert!(h.state().files.dialog.is_none(), "no dialog");
    assert!(!h.state().history().is_dirty(), "saved");
    let on_disk = conica::app::project::read_project(&p).expect("read");
    // (The file also keeps the canvas's view at saving.)
    let mut shown = h.state().doc().clone();
    shown.view = on_disk.view.clone();
    assert_eq!(on_disk, shown);
    // Open recent: a new document, then File > Open recent > the file.
    h.state_mut().settings.recent = vec![p.clone()];
    h.key_press_modifiers(Modifiers::COMMAND, egui::Key::N);
    h.run_steps(2);
    assert!(h.state().doc().curves.is_empty(), "a new, empty document");
    h.get_by_label("File").click();
    h.run_steps(2);
    h.get_by_label("Open recent").click();
    h.run_steps(2);
    h.get_by_label(&p.display().to_string()).click();
    h.run_steps(2);
    assert_eq!(*h.state().doc(), on_disk, "reopened");
    assert_eq!(h.state().document.path.as_deref(), Some(p.as_path()));
    let _ = std::fs::remove_dir_all(&dir);
}

/// README: the side panel's polyline settings (n, samples, golden-section tolerance, l) are what
/// the polyline on the canvas is computed with: after a settings change the cached polyline
/// equals a direct `geom::aal` computation with those settings.
#[test]
fn polyline_settings_reach_the_polyline() {
    let mut h = harness(EditorApp::new(default_document(), None));
    let before = h.state().doc().polyline.clone();
    let after = PolylineSettings {
        edges: 23,
        samples: Some(301),
        tolerance: 1e-5,
        skip: 1,
    };
    h.state_mut().apply_command(
        conica::app::editor::commands::Command::SetPolyline {
            before,
            after: after.clone(),
        },
        "Polyline",
    );
    settle_jobs(&mut h);
    for (i, it) in h.state().doc().curves.iter().enumerate() {
        let direct = direct_polyline(&it.curve, &after);
        let e = h.state().cache.entries[i].as_ref().expect("entry");
        let poly = e.polyline.as_ref().expect("polyline");
        assert_eq!(poly.vertices.len(), 24);
        assert_eq!(poly.vertices, direct.vertices, "curve {i}");
        assert_eq!(poly.aal.samples, 301);
    }
}

/// docs/editor.md: a re-fit is refused when the pencil's curve was edited since (with a
/// message), and the edit stands.
#[test]
fn pencil_refit_is_refused_after_an_edit() {
    let mut doc = default_document();
    doc.curves.clear();
    let mut h = harness(EditorApp::new(doc, None));
    h.key_press(egui::Key::D);
    h.run_steps(1);
    let c = pos2(760.0, 380.0);
    let at = |k: usize| {
        let a = std::f32::consts::PI * k as f32 / 60.0;
        c + egui::vec2(-150.0 * a.cos(), -150.0 * a.sin())
    };
    h.hover_at(at(0));
    h.run_steps(1);
    press(&mut h, at(0), true);
    h.run_steps(1);
    for k in 1..=60 {
        h.hover_at(at(k));
        h.run_steps(1);
    }
    press(&mut h, at(60), false);
    h.run_steps(1);
    wait_for_pencil(&mut h);
    assert_eq!(h.state().doc().curves.len(), 1);
    let q = h.state().doc().curves[0].curve.control_points()[2];
    h.state_mut().apply_command(
        conica::app::editor::commands::Command::MovePoints {
            curve: 0,
            moves: vec![(2, q, q + DVec2::new(1.0, 1.0))],
        },
        "Move",
    );
    h.run_steps(1);
    let edited = h.state().doc().clone();
    let doc = edited.clone();
    assert!(!h.state_mut().tools.pencil.refit(&doc), "refused");
    let err = h.state().tools.pencil.error.clone().unwrap_or_default();
    assert!(err.contains("edited"), "{err}");
    wait_for_pencil(&mut h);
    assert_eq!(*h.state().doc(), edited, "the edit stands");
}

/// README: the fit controls — unticking "ε relative to the curve's size" makes ε absolute: the
/// fit is then `geom`'s for `Tolerance::Absolute(ε)`, and the read-outs show its achieved count,
/// predicted count and certified maximum error.
#[test]
fn fit_absolute_toggle_and_read_outs() {
    let mut doc = default_document();
    doc.overlays.fit = true;
    doc.fit.kind = FitKind::Conic;
    doc.fit.epsilon = 1e-3;
    doc.fit.relative = true;
    let mut app = EditorApp::new(doc, None);
    app.selection.focus = Some(0);
    app.settings.show_plots = false;
    let mut h = harness_sized(app, W, 1600.0);
    settle_jobs(&mut h);
    let curve = h.state().doc().curves[0].curve.clone();
    let rel = optimal_conic_spline(&curve, Tolerance::Relative(1e-3)).expect("fit");
    assert_eq!(fit_count(&h, 0), Some(rel.count));
    h.get_by_label("ε relative to the curve's size").click();
    settle_jobs(&mut h);
    assert!(
        !h.state().doc().fit.relative,
        "the checkbox made ε absolute"
    );
    let abs = optimal_conic_spline(&curve, Tolerance::Absolute(1e-3)).expect("fit");
    assert_ne!(
        abs.count, rel.count,
        "the two meanings differ on this curve"
    );
    assert_eq!(fit_count(&h, 0), Some(abs.count));
    let shown = format!(
        "arcs: {}   predicted: {} ({:.2})",
        abs.count, abs.predicted.rounded, abs.predicted.real
    );
    assert!(
        h.query_by_label_contains(&shown).is_some(),
        "read-out {shown}"
    );
    assert!(
        h.query_by_label_contains(&format!("max error: {:.3e}", abs.max_hausdorff))
            .is_some()
    );
}

/// docs/editor.md: closing the window with unsaved changes asks first (Cancel keeps the window
/// and the document; Discard changes lets it close); a clean document closes without asking.
#[test]
fn closing_the_window_with_unsaved_changes_asks() {
    use conica::app::editor::files::Discarding;
    let close = |h: &mut Harness<'static, EditorApp>| {
        h.input_mut()
            .viewports
            .entry(egui::ViewportId::ROOT)
            .or_default()
            .events
            .push(egui::ViewportEvent::Close);
        h.run_steps(2);
    };
    let mut h = harness(EditorApp::new(default_document(), None));
    close(&mut h);
    assert_eq!(
        h.state().files.confirm,
        None,
        "a clean document closes without asking"
    );
    h.state_mut().apply_command(
        conica::app::editor::commands::Command::SetVisible {
            curve: 0,
            visible: false,
        },
        "Hide",
    );
    h.run_steps(1);
    let edited = h.state().doc().clone();
    close(&mut h);
    assert_eq!(h.state().files.confirm, Some(Discarding::Quit));
    assert!(h.query_by_label("Unsaved changes").is_some());
    h.get_by_label("Cancel").click();
    h.run_steps(2);
    assert_eq!(h.state().files.confirm, None);
    assert!(!h.state().files.allow_close, "the window stays");
    assert_eq!(*h.state().doc(), edited);
    close(&mut h);
    h.get_by_label("Discard changes").click();
    h.run_steps(2);
    assert!(h.state().files.allow_close, "now it may close");
}

/// docs/editor.md: File > Default document and File > Quit ask first when the document has
/// unsaved changes; the prompt's Save writes the document to its file, then goes on (the default
/// document replaces it); a clean document quits without asking.
#[test]
fn default_document_and_quit_ask_and_save_goes_on() {
    use conica::app::editor::files::Discarding;
    let dir = std::env::temp_dir().join(format!("conica-default-quit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let p = dir.join("edited.conica.json");
    let mut doc = default_document();
    doc.curves.truncate(1);
    let mut h = harness(EditorApp::new(doc, None));
    assert!(h.state_mut().save_to(&p));
    h.state_mut().apply_command(
        conica::app::editor::commands::Command::SetVisible {
            curve: 0,
            visible: false,
        },
        "Hide",
    );
    h.run_steps(1);
    let edited = h.state().doc().clone();
    let menu = |h: &mut Harness<'static, EditorApp>, item: &str| {
        h.get_by_label("File").click();
        h.run_steps(2);
        h.get_by_label(item).click();
        h.run_steps(2);
    };
    menu(&mut h, "Default document");
    assert_eq!(h.state().files.confirm, Some(Discarding::Default));
    assert_eq!(*h.state().doc(), edited, "nothing replaced while asking");
    h.get_by_label("Save").click();
    h.run_steps(2);
    assert_eq!(h.state().files.confirm, None);
    assert_eq!(
        conica::app::project::read_project(&p)
            .expect("saved")
            .curves,
        edited.curves,
        "Save wrote the edited document"
    );
    assert_eq!(
        h.state().doc().curves,
        default_document().curves,
        "then the default document"
    );
    assert!(!h.state().history().is_dirty());
    // Quit: a clean document closes at once; a dirty one asks, Cancel keeps it.
    h.state_mut().apply_command(
        conica::app::editor::commands::Command::SetVisible {
            curve: 1,
            visible: false,
        },
        "Hide",
    );
    h.run_steps(1);
    menu(&mut h, "Quit");
    assert_eq!(h.state().files.confirm, Some(Discarding::Quit));
    assert!(!h.state().files.allow_close);
    h.get_by_label("Cancel").click();
    h.run_steps(2);
    assert!(!h.state().files.allow_close, "Cancel keeps the window");
    menu(&mut h, "Quit");
    h.get_by_label("Discard changes").click();
    h.run_steps(2);
    assert!(h.state().files.allow_close, "Discard changes quits");
    let mut clean = harness(EditorApp::new(default_document(), None));
    menu(&mut clean, "Quit");
    assert_eq!(
        clean.state().files.confirm,
        None,
        "a clean document does not ask"
    );
    assert!(clean.state().files.allow_close);
    let _ = std::fs::remove_dir_all(&dir);
}

/// README: long computations run on a worker thread with progress, and the last good result
/// stays on screen. A polyline with very many samples is sent to the worker; while it runs, the
/// status bar says "computing…" and the cache (what the canvas draws) still holds the previous
/// polyline; when it lands, it is geom's polyline for the new settings.
#[test]
fn a_background_job_shows_progress_and_keeps_the_last_result() {
    let mut app = EditorApp::new(default_document(), None);
    app.cache.policy = BackgroundPolicy::Always;
    let mut h = harness(app);
    settle_jobs(&mut h);
    let polyline = |h: &Harness<'static, EditorApp>| {
        h.state().cache.entries[0]
            .as_ref()
            .and_then(|e| e.polyline.clone())
            .map(|p| p.vertices.clone())
    };
    let old = polyline(&h).expect("first polyline");
    assert!(h.query_by_label_contains("computing…").is_none());
    let before = h.state().doc().polyline.clone();
    let mut after = before.clone();
    after.edges = old.len() + 5;
    after.samples = Some(300_000);
    h.state_mut().apply_command(
        conica::app::editor::commands::Command::SetPolyline { before, after },
        "Polyline",
    );
    let t0 = std::time::Instant::now();
    h.run_steps(1);
    assert!(
        h.state().cache.pending(),
        "the polyline runs in the background"
    );
    h.run_steps(1);
    let still_running = h.state().cache.pending();
    assert!(
        h.query_by_label_contains("computing…").is_some(),
        "the status bar says so"
    );
    assert_eq!(
        polyline(&h).as_ref(),
        Some(&old),
        "the last polyline stays meanwhile"
    );
    settle_jobs(&mut h);
    println!(
        "background polyline: {:?} (still running after two frames: {still_running})",
        t0.elapsed()
    );
    let direct = direct_polyline(&bezier_of(h.state().doc(), 0), &h.state().doc().polyline);
    assert_eq!(polyline(&h), Some(direct.vertices));
    assert!(h.query_by_label_contains("computing…").is_none());
}

//! Regression tests of issue 13 (the editor under real use), egui_kittest on the wgpu renderer
//! (software adapter; fails without one):
//!
//! - item 1: the wheel zooms to the cap over every curve kind without a panic, within the
//!   device's buffer limits, with the curve under the pointer drawn through it;
//! - item 5: the canvas shows the document opened from the file dialog, and a restored recovery
//!   copy, in the first frame after;
//! - found by the long fuzz runs: a rename and a delete in one frame, a canvas narrower than its
//!   notes' margins.
#![cfg(feature = "gui")]

mod robust_support;

use conica::app::editor::tools::screen_dist_to_polyline;
use conica::app::editor::{EditorApp, MAX_ZOOM};
use conica::geom::ParamCurve;
use egui_kittest::kittest::Queryable;
use glam::DVec2;
use robust_support::{check_state, every_kind, rig, wheel};

/// Item 1: 120 notches and more over a point of each curve kind reach the zoom cap; after
/// every notch the state is sound and the scene fits the device; every tenth frame is
/// rendered (the upload happens then) and neither fails nor is cut; at the cap the curve still
/// passes under the pointer, drawn from a few hundred vertices at most.
#[test]
fn wheel_zoom_to_the_cap_over_every_curve_kind() {
    let doc = every_kind();
    let kinds: Vec<&'static str> = doc.curves.iter().map(|c| c.curve.kind_name()).collect();
    assert_eq!(kinds, ["bezier", "path", "bspline", "formula", "conic"]);
    for ci in 0..doc.curves.len() {
        let mut r = rig(EditorApp::new(doc.clone(), None), 900.0, 600.0);
        let limits = r.device.limits();
        // A point of the curve (a third along its parameter) on screen.
        let curve = doc.curves[ci].curve.clone();
        let (a, b) = curve.domain();
        let target = curve.eval(a + (b - a) / 3.0);
        let xf = r.h.state().view.last.expect("canvas");
        let p = xf.pos_on_screen(target);
        assert!(xf.rect.contains(p), "curve {ci} starts on screen");
        r.h.hover_at(p);
        r.h.run_steps(1);
        let mut notches = 0;
        let mut p = p;
        while r.h.state().view.zoom() < MAX_ZOOM && notches < 200 {
            wheel(&mut r.h, 1.0);
            r.h.run_steps(1);
            notches += 1;
            // Follow the curve point as a user would: the pointer's position is rounded to f32,
            // so the zoom centre drifts from it by that rounding (times the zoom).
            let xf = r.h.state().view.last.expect("canvas");
            let q = xf.pos_on_screen(target);
            if xf.rect.shrink(50.0).contains(q) {
                p = q;
                r.h.hover_at(p);
                r.h.run_steps(1);
            }
            if notches % 10 == 0 {
                r.render().expect("render");
            }
            if let Err(e) = check_state(r.h.state(), &limits) {
                panic!("curve {ci} ({}), notch {notches}: {e}", kinds[ci]);
            }
        }
        assert!(
            r.h.state().view.zoom() >= MAX_ZOOM * 0.999,
            "curve {ci}: zoom {} after {notches} notches",
            r.h.state().view.zoom()
        );
        // Beyond the cap: more notches change nothing and break nothing.
        for _ in 0..5 {
            wheel(&mut r.h, 3.0);
            r.h.run_steps(1);
        }
        r.render().expect("render at the cap");
        check_state(r.h.state(), &limits).expect("at the cap");
        let app = r.h.state();
        let st = app.gpu_status.as_ref().expect("renderer").get();
        assert!(!st.upload.truncated, "curve {ci}: the scene was cut");
        let xf = app.view.last.expect("canvas");
        let e = app.cache.entries[ci].as_ref().expect("entry");
        let drawn = e.drawn();
        let d = screen_dist_to_polyline(&xf, p, drawn);
        assert!(
            d < 1.0,
            "curve {ci} ({}): the drawing passes {d} px from the pointer at zoom {}",
            kinds[ci],
            app.view.zoom()
        );
        // The point under the pointer stayed under it (to a pixel).
        let under = xf.pos_in_doc(p);
        assert!(
            (under - target).length() * app.view.zoom() < 2.0,
            "curve {ci}: {under} under the pointer, {target} wanted"
        );
        // Cost follows what is visible: few vertices for the view.
        let finite = drawn.iter().filter(|q| q.is_finite()).count();
        assert!(
            finite < 2000,
            "curve {ci}: {finite} vertices drawn at the cap"
        );
        // The scene is cut to the view region (the viewport with one viewport of margin): every
        // vertex the GPU sees lies within a few viewports of the view.
        let region = app.cache.view_region.expect("view region");
        let size =
            DVec2::new(f64::from(xf.rect.width()), f64::from(xf.rect.height())) / app.view.zoom();
        // (Made at most a factor 2 of zoom ago.)
        assert!(region.size().x <= 6.01 * size.x && region.size().y <= 6.01 * size.y);
        for s in &app.scene().strokes {
            for q in s.points.iter().filter(|q| q.is_finite()) {
                assert!(
                    region.expanded(1e-9 * size.x).contains(*q),
                    "curve {ci}: scene vertex {q} outside the view region {region:?}"
                );
            }
        }
    }
}

/// Whether the scene draws these curves and not the others: a stroke through the first control
/// point of each curve of `doc` and through none of `other`'s.
fn scene_shows(app: &EditorApp, doc: &conica::app::document::Document) -> bool {
    let near = |p: DVec2| {
        app.scene().strokes.iter().any(|s| {
            s.points
                .iter()
                .filter(|q| q.is_finite())
                .any(|q| (*q - p).length() < 1e-9 * (1.0 + p.length()))
        })
    };
    doc.curves.iter().all(|c| {
        let (a, _) = c.curve.domain();
        near(c.curve.eval(a))
    })
}

/// Whether the last frame asked for the next one without delay.
fn asks_next_frame_now(h: &egui_kittest::Harness<'static, EditorApp>) -> bool {
    h.output()
        .viewport_output
        .get(&egui::ViewportId::ROOT)
        .is_some_and(|v| v.repaint_delay == std::time::Duration::ZERO)
}

/// The app's current scene is the one the canvas uploaded last (its revision and its counts).
fn on_the_gpu(app: &EditorApp) {
    let st = app.gpu_status.as_ref().expect("renderer").get();
    assert_eq!(
        st.revision,
        Some(app.scene_revision()),
        "the scene's revision is on the GPU"
    );
    let data = conica::render::SceneData::build(app.scene());
    assert_eq!(
        st.upload.counts,
        (data.points.len(), data.markers.len()),
        "what the GPU holds is this scene"
    );
}

/// Item 5: after File → Open (through the in-app dialog) and after Restore of a recovery copy,
/// the frame that loaded the document asks for another at once, and that next frame's canvas
/// shows the new document: its scene draws the new curves and is the one uploaded to the GPU.
#[test]
fn the_canvas_shows_an_opened_or_restored_document_in_the_next_frame() {
    use conica::app::editor::default_document;
    use conica::app::editor::files::Purpose;
    use conica::app::fileio::RecoveryStore;
    let dir = std::env::temp_dir().join(format!("conica-robust-open-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let other = every_kind();
    let path = dir.join("kinds.conica.json");
    conica::app::project::write_project(&path, &other).expect("write");

    let mut r = rig(EditorApp::new(default_document(), None), 1100.0, 700.0);
    r.render().expect("render");
    assert!(scene_shows(r.h.state(), &default_document()));
    r.h.state_mut().open_dialog(Purpose::Open);
    if let Some(d) = r.h.state_mut().files.dialog.as_mut() {
        d.dir = dir.clone();
        d.name = "kinds.conica.json".into();
    }
    r.h.run_steps(2);
    r.h.get_by_label("Open").click();
    r.h.step();
    assert_eq!(r.h.state().doc().curves, other.curves, "opened");
    assert!(
        asks_next_frame_now(&r.h),
        "the frame that opened the file asks for the next one at once"
    );
    r.h.step();
    r.render().expect("render");
    let app = r.h.state();
    assert!(
        scene_shows(app, &other),
        "the next frame draws the opened curves"
    );
    assert!(!scene_shows(app, &default_document()));
    on_the_gpu(app);

    // Restore a recovery copy (of the default document with curve 1 moved).
    let mut changed = default_document();
    changed.curves.truncate(1);
    let store = RecoveryStore::at(dir.join("recovery"));
    store.write("untitled", &changed).expect("recovery copy");
    let (found, _) = store.list().expect("list");
    let mut app = EditorApp::new(other.clone(), None);
    app.files.recovery = Some(RecoveryStore::at(dir.join("recovery")));
    app.files.offered = found;
    let mut r = rig(app, 1100.0, 700.0);
    r.render().expect("render");
    r.h.get_by_label("Restore").click();
    r.h.step();
    assert_eq!(r.h.state().doc().curves, changed.curves, "restored");
    assert!(asks_next_frame_now(&r.h));
    r.h.step();
    r.render().expect("render");
    let app = r.h.state();
    assert!(scene_shows(app, &changed));
    assert!(!scene_shows(app, &other));
    on_the_gpu(app);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Found under Xvfb: a path typed while the Open dialog's list (not its Name field) had the
/// focus switched tools behind the dialog ("d" chose the pencil). Single-key shortcuts wait
/// while a file dialog is open, and work again once it is closed.
#[test]
fn tool_keys_wait_while_a_file_dialog_is_open() {
    use conica::app::editor::default_document;
    use conica::app::editor::files::Purpose;
    use conica::app::editor::tools::ToolKind;
    let mut r = rig(EditorApp::new(default_document(), None), 1100.0, 700.0);
    assert_eq!(r.h.state().tools.active, ToolKind::Select);
    r.h.state_mut().open_dialog(Purpose::Open);
    r.h.run_steps(2);
    assert!(
        !r.h.ctx.egui_wants_keyboard_input(),
        "no text field has the focus"
    );
    r.h.key_press(egui::Key::D);
    r.h.run_steps(1);
    assert!(r.h.state().files.dialog.is_some());
    assert_eq!(
        r.h.state().tools.active,
        ToolKind::Select,
        "the dialog is open"
    );
    r.h.state_mut().files.dialog = None;
    r.h.run_steps(1);
    r.h.key_press(egui::Key::D);
    r.h.run_steps(1);
    assert_eq!(
        r.h.state().tools.active,
        ToolKind::Pencil,
        "the dialog is closed"
    );
}

/// A name field losing its focus to a Delete click in the curve list: both edits come in one
/// frame, made against the list as drawn. The fuzzer's episode 0x4d921167afbb284c found the
/// delete applied first: the rename then hit the next curve, and undo wrote the wrong name.
/// Here the rename lands on the curve whose field was typed into, and two undos give the
/// document before both, exactly.
#[test]
fn a_rename_and_a_delete_in_one_frame_each_hit_their_own_curve() {
    use egui::accesskit::Role;
    use egui::{Event, PointerButton, Pos2};
    let doc = every_kind();
    let mut r = rig(EditorApp::new(doc.clone(), None), 1100.0, 1000.0);
    r.h.run_steps(3);
    let typed = doc.curves[2].name.clone();
    let field =
        r.h.query_all_by_role(Role::TextInput)
            .find(|n| n.value().as_deref() == Some(typed.as_str()))
            .expect("the third curve's name field")
            .rect();
    let press = |p: Pos2, pressed: bool| Event::PointerButton {
        pos: p,
        button: PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    let at = field.center();
    r.h.input_mut()
        .events
        .extend([Event::PointerMoved(at), press(at, true)]);
    r.h.step();
    r.h.input_mut().events.push(press(at, false));
    r.h.step();
    r.h.input_mut().events.push(Event::Text(" x".into()));
    r.h.step();
    // The first row's Delete (the topmost of the list's Delete buttons).
    let del =
        r.h.get_all_by_label("Delete")
            .map(|n| n.rect())
            .min_by(|a, b| a.min.y.total_cmp(&b.min.y))
            .expect("a Delete button")
            .center();
    r.h.input_mut()
        .events
        .extend([Event::PointerMoved(del), press(del, true)]);
    r.h.step();
    r.h.input_mut().events.push(press(del, false));
    r.h.run_steps(2);
    let mut want = doc.clone();
    want.curves[2].name = format!("{typed} x");
    let renamed = want.clone();
    want.curves.remove(0);
    let names = |d: &conica::app::document::Document| -> Vec<String> {
        d.curves.iter().map(|c| c.name.clone()).collect()
    };
    assert_eq!(
        names(r.h.state().doc()),
        names(&want),
        "rename, then delete"
    );
    assert_eq!(*r.h.state().doc(), want);
    r.h.state_mut().undo();
    assert_eq!(
        *r.h.state().doc(),
        renamed,
        "the first undo brings the curve back"
    );
    r.h.state_mut().undo();
    assert_eq!(*r.h.state().doc(), doc, "the second undo the name");
}

/// Found by the long fuzz run (episode 0x2d895cb107cc4814): a canvas narrower than the two 24 px
/// margins of its notes (here windows that leave it a few pixels beside the side panel) made the
/// notes' rect inverted, and placing the note of a curve out of that rect panicked in
/// `Rect::clamp` ("min > max"). A straight Bézier with the AAL overlay on has a note ("straight:
/// no affine arc length"); every frame is drawn and the state stays sound.
#[test]
fn a_canvas_narrower_than_its_margins_keeps_its_notes_without_a_panic() {
    let mut doc = conica::app::editor::default_document();
    doc.curves.push(robust_support::item(
        "straight",
        robust_support::bezier(&[(0.0, 0.0), (5.0, 5.0), (10.0, 10.0)]),
    ));
    doc.overlays.aal_polyline = true;
    for w in (240..=420).step_by(20) {
        let mut r = rig(EditorApp::new(doc.clone(), None), w as f32, 700.0);
        r.h.run_steps(6);
        r.render().expect("a frame");
        let limits = r.device.limits();
        check_state(r.h.state(), &limits).expect("sound");
    }
}

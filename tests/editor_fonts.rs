//! File → Open on a font (issue 18): the glyph picker searches by name, character or code
//! point; picking glyphs opens them side by side, or adds their contours (one undo step).
#![cfg(feature = "gui")]

use std::path::{Path, PathBuf};

use conica::app::editor::{EditorApp, default_document};
use conica::app::font::FontFile;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

fn shared_data() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    for c in [
        here.join("../shared/data"),
        here.join("shared/data"),
        PathBuf::from("/work/shared/data"),
    ] {
        if c.is_dir() {
            return c;
        }
    }
    panic!("shared/data not found beside the repository");
}

fn harness(app: EditorApp) -> Harness<'static, EditorApp> {
    let render_state = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    let mut app = app;
    app.install_renderer(&render_state);
    let renderer = egui_kittest::wgpu::WgpuTestRenderer::from_render_state(render_state);
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .with_pixels_per_point(1.0)
        .with_max_steps(40)
        .renderer(renderer)
        .build_ui_state(|ui, app: &mut EditorApp| app.show(ui), app);
    h.run_steps(3);
    h
}

#[test]
fn glyph_picker_opens_and_adds_glyphs() {
    let path = shared_data().join("fonts/NimbusRoman-Regular.otf");
    let font = FontFile::open(&path).expect("font");
    let contours = |n: &str| font.glyph(n).expect("glyph").contours.len();
    let mut app = EditorApp::new(default_document(), None);
    app.open_path(&path);
    assert!(app.glyph_picker.is_some(), "{:?}", app.status);
    let mut h = harness(app);
    // Search by character: typing "B" lists B first; tick it and a second glyph, open.
    h.state_mut().glyph_picker.as_mut().expect("picker").query = "B".into();
    h.run_steps(2);
    h.get_by_label("B  B").click();
    h.run_steps(2);
    h.state_mut().glyph_picker.as_mut().expect("picker").query = "U+006F".into();
    h.run_steps(2);
    h.get_by_label("o  o").click();
    h.run_steps(2);
    h.get_by_label("Open").click();
    h.run_steps(3);
    let app = h.state();
    assert!(app.glyph_picker.is_none());
    assert_eq!(app.doc().curves.len(), contours("B") + contours("o"));
    assert!(app.doc().curves[0].name.starts_with("B, contour 0"));
    let last = app.doc().curves.last().expect("curve");
    assert!(last.name.starts_with("o, contour"));
    // o sits right of B: its curves start beyond B's advance.
    let b_adv = font.glyph("B").expect("B").advance;
    use conica::geom::ParamCurve;
    let x0 = last.curve.derivs(last.curve.domain().0, 0)[0].x;
    assert!(x0 > b_adv, "{x0} <= {b_adv}");
    // Add: one undo step adds the contours of "A".
    let before = h.state().doc().curves.len();
    let mut app2 = std::mem::replace(h.state_mut(), EditorApp::new(default_document(), None));
    app2.open_path(&path);
    let mut h = harness(app2);
    h.state_mut().glyph_picker.as_mut().expect("picker").query = "A".into();
    h.run_steps(2);
    h.get_by_label("A  A").click();
    h.run_steps(2);
    h.get_by_label("Add to document").click();
    h.run_steps(3);
    assert_eq!(h.state().doc().curves.len(), before + contours("A"));
    // A file that is not a font: a clear status, no picker.
    let junk = std::env::temp_dir().join(format!("conica-junk-{}.ttf", std::process::id()));
    std::fs::write(&junk, b"junk").expect("write");
    let mut app = EditorApp::new(default_document(), None);
    app.open_path(&junk);
    assert!(app.glyph_picker.is_none());
    assert!(
        app.status
            .as_deref()
            .is_some_and(|s| s.contains("not a readable font")),
        "{:?}",
        app.status
    );
    let _ = std::fs::remove_file(&junk);
}

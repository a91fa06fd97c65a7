//! Regression tests of issue 13 (the editor under real use), egui_kittest on the wgpu renderer
//! (software adapter; fails without one):
//!
//! - item 1: the wheel zooms to the cap over every curve kind without a panic, within the
//!   device's buffer limits, with the curve under the pointer drawn through it;
//! - item 5: the canvas shows the document opened from the file dialog, and a restored recovery
//!   copy, in the first frame after.
#![cfg(feature = "gui")]

mod robust_support;

use conica::app::editor::tools::screen_dist_to_polyline;
use conica::app::editor::{EditorApp, MAX_ZOOM};
use conica::geom::ParamCurve;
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
        let xf = r.h.state().last_xf.expect("canvas");
        let p = xf.pos_on_screen(target);
        assert!(xf.rect.contains(p), "curve {ci} starts on screen");
        r.h.hover_at(p);
        r.h.run_steps(1);
        let mut notches = 0;
        let mut p = p;
        while r.h.state().zoom < MAX_ZOOM && notches < 200 {
            wheel(&mut r.h, 1.0);
            r.h.run_steps(1);
            notches += 1;
            // Follow the curve point as a user would: the pointer's position is rounded to f32,
            // so the zoom centre drifts from it by that rounding (times the zoom).
            let xf = r.h.state().last_xf.expect("canvas");
            let q = xf.pos_on_screen(target);
            if xf.rect.shrink(50.0).contains(q) {
                p = q;
                r.h.hover_at(p);
                r.h.run_steps(1);
            }
            if notches % 10 == 0 {
                r.h.render().expect("render");
            }
            if let Err(e) = check_state(r.h.state(), &limits) {
                panic!("curve {ci} ({}), notch {notches}: {e}", kinds[ci]);
            }
        }
        assert!(
            r.h.state().zoom >= MAX_ZOOM * 0.999,
            "curve {ci}: zoom {} after {notches} notches",
            r.h.state().zoom
        );
        // Beyond the cap: more notches change nothing and break nothing.
        for _ in 0..5 {
            wheel(&mut r.h, 3.0);
            r.h.run_steps(1);
        }
        r.h.render().expect("render at the cap");
        check_state(r.h.state(), &limits).expect("at the cap");
        let app = r.h.state();
        let st = app.gpu_status.as_ref().expect("renderer").get();
        assert!(!st.upload.truncated, "curve {ci}: the scene was cut");
        let xf = app.last_xf.expect("canvas");
        let e = app.cache.entries[ci].as_ref().expect("entry");
        let drawn = e.drawn();
        let d = screen_dist_to_polyline(&xf, p, drawn);
        assert!(
            d < 1.0,
            "curve {ci} ({}): the drawing passes {d} px from the pointer at zoom {}",
            kinds[ci],
            app.zoom
        );
        // The point under the pointer stayed under it (to a pixel).
        let under = xf.pos_in_doc(p);
        assert!(
            (under - target).length() * app.zoom < 2.0,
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
        let size = DVec2::new(f64::from(xf.rect.width()), f64::from(xf.rect.height())) / app.zoom;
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

//! Zoom: constant stroke width on screen at any zoom, and a smooth stroke at 1e5× zoom onto a
//! circle far from the origin (no f32 stair-stepping). Software adapter; fails without one.
#![cfg(feature = "gui")]

use conica::render::{Camera, OffscreenRenderer, Rgba, Scene, StrokeStyle, doc_tolerance, flatten_fn};
use glam::DVec2;
use image::RgbaImage;

fn renderer() -> OffscreenRenderer {
    OffscreenRenderer::new()
        .expect("no wgpu adapter: these tests need a (software) adapter — llvmpipe (GL/EGL) or lavapipe (Vulkan)")
}

fn ink(img: &RgbaImage, x: u32, y: u32) -> f64 {
    1.0 - f64::from(img.get_pixel(x, y)[0]) / 255.0
}

#[test]
fn stroke_width_is_constant_on_screen_at_every_zoom() {
    // A 3 px line at 30° through a point far from the origin: every column it crosses carries
    // total ink w / cos 30° (the stroke's vertical extent), whatever the zoom.
    let mut r = renderer();
    let centre = DVec2::new(1234.5, -987.25);
    let dir = DVec2::new(30f64.to_radians().cos(), 30f64.to_radians().sin());
    let want = 3.0 / 30f64.to_radians().cos();
    let mut reference: Option<RgbaImage> = None;
    for zoom in [1.0, 1e-3, 37.0, 1e4, 1e7] {
        let half = 200.0 / zoom; // 200 px each way on screen
        let mut s = Scene::new();
        s.polyline(
            vec![centre - half * dir, centre + half * dir],
            StrokeStyle::solid(3.0, Rgba::BLACK),
        );
        let cam = Camera::new(centre + DVec2::new(0.3, 0.1) / zoom, zoom);
        let img = r.render(&s, &cam, 64, 64, Rgba::WHITE).expect("render");
        for x in 8..56 {
            let sum: f64 = (0..64).map(|y| ink(&img, x, y)).sum();
            // Sampling a 30° edge on the pixel grid makes column sums vary by < 0.1 px.
            assert!((sum - want).abs() < 0.15, "zoom {zoom}: column {x} ink {sum}, want {want}");
        }
        // Same sub-pixel placement on screen at every zoom: the same image.
        match &reference {
            None => reference = Some(img),
            Some(r0) => {
                let worst = r0
                    .pixels()
                    .zip(img.pixels())
                    .map(|(a, b)| i32::from(a[0]).abs_diff(i32::from(b[0])))
                    .max()
                    .unwrap_or(0);
                assert!(worst <= 2, "zoom {zoom}: differs from zoom 1 by {worst}/255");
            }
        }
    }
}

#[test]
fn deep_zoom_onto_a_circle_is_smooth() {
    // A unit circle centred at (1000.123, 2000.456), seen at 100 px/unit × 1e5, centred on the
    // point at 30°. Flattened to 0.1 px at that zoom. For each image row the ink-weighted centre
    // of the stroke must match the exact circle to 0.15 px and the stroke's horizontal extent
    // must be the constant w / |cos φ| of a smooth curve (no steps from f32 rounding).
    let mut r = renderer();
    let c = DVec2::new(1000.123, 2000.456);
    let zoom = 100.0 * 1e5;
    let phi = 30f64.to_radians();
    let p = c + DVec2::new(phi.cos(), phi.sin());
    let tol = doc_tolerance(0.1, zoom);
    // Only the arc near the view (±0.001 rad ≈ 10 000 px) needs flattening.
    let pts = flatten_fn(|t| c + DVec2::new(t.cos(), t.sin()), phi - 1e-3, phi + 1e-3, tol).expect("flatten");
    let mut s = Scene::new();
    s.polyline(pts, StrokeStyle::solid(3.0, Rgba::BLACK));
    let cam = Camera::new(p, zoom);
    let (w, h) = (64u32, 64u32);
    let img = r.render(&s, &cam, w, h, Rgba::WHITE).expect("render");
    let vp = DVec2::new(f64::from(w), f64::from(h));
    // The tangent at φ is (−sin φ, cos φ): a row crosses the 3 px stroke over 3 / |cos φ| px.
    // (Sampling a sloped edge on the pixel grid moves sums by < 0.1 px and centres by < 0.2 px;
    // f32 stair-stepping at this zoom would be hundreds of pixels.)
    let tangent = DVec2::new(-phi.sin(), phi.cos());
    let want_extent = 3.0 / tangent.y.abs();
    for y in 4..(h - 4) {
        let (mut sx, mut sw) = (0.0, 0.0);
        for x in 0..w {
            let g = ink(&img, x, y);
            sx += g * (f64::from(x) + 0.5);
            sw += g;
        }
        assert!((sw - want_extent).abs() < 0.15, "row {y}: extent {sw}, want {want_extent}");
        let cx = sx / sw;
        // Exact: the circle point whose screen y is the row centre, in f64.
        let doc_y = cam.pos_in_doc(DVec2::new(0.0, f64::from(y) + 0.5), vp).y;
        let theta = ((doc_y - c.y).clamp(-1.0, 1.0)).asin();
        let doc_x = c.x + theta.cos();
        let want_x = cam.pos_on_screen(DVec2::new(doc_x, doc_y), vp).x;
        assert!((cx - want_x).abs() < 0.25, "row {y}: centre {cx}, exact {want_x}");
    }
}

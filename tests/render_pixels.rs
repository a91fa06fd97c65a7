//! Offscreen renders of small known scenes on the software adapter, checked pixel by pixel
//! against closed-form expectations (area coverage, centroids, dash runs, the "over" formula).
//! A machine without an adapter FAILS these tests (never skips): install Mesa (llvmpipe via
//! GL/EGL works out of the box; `mesa-vulkan-drivers` adds lavapipe).
#![cfg(feature = "gui")]

use std::sync::{Mutex, MutexGuard, OnceLock};

use conica::render::{
    Camera, Cap, Dash, Join, Marker, MarkerShape, OffscreenRenderer, Rgba, Scene, StrokeStyle,
};
use glam::DVec2;
use image::RgbaImage;

fn renderer() -> MutexGuard<'static, OffscreenRenderer> {
    static R: OnceLock<Mutex<OffscreenRenderer>> = OnceLock::new();
    R.get_or_init(|| {
        let r = OffscreenRenderer::new().expect(
            "no wgpu adapter: these tests need a (software) adapter — llvmpipe (GL/EGL) or lavapipe (Vulkan)",
        );
        let info = r.adapter_info();
        eprintln!("adapter: {} ({:?}, {:?})", info.name, info.backend, info.device_type);
        Mutex::new(r)
    })
    .lock()
    .unwrap_or_else(|e| e.into_inner())
}

fn render(scene: &Scene, camera: &Camera, w: u32, h: u32) -> RgbaImage {
    renderer()
        .render(scene, camera, w, h, Rgba::WHITE)
        .expect("render")
}

/// Darkness of a pixel of a black-on-white render: 0 (white) … 1 (black), from the red channel.
fn ink(img: &RgbaImage, x: u32, y: u32) -> f64 {
    1.0 - f64::from(img.get_pixel(x, y)[0]) / 255.0
}

/// The camera that maps document (x, y) to screen (w/2 + x, h/2 − y): zoom 1, centre 0.
fn unit_camera() -> Camera {
    Camera::new(DVec2::ZERO, 1.0)
}

fn black(width: f32) -> StrokeStyle {
    StrokeStyle::solid(width, Rgba::BLACK)
}

const TOL: f64 = 1.5 / 255.0;

#[test]
fn horizontal_3px_line_covers_exactly_the_expected_rows() {
    // Centre line at screen y = 20.25: the stroke covers y ∈ [18.75, 21.75], so row 18 is a
    // quarter covered, rows 19–20 fully, row 21 three quarters, all others not at all.
    let mut s = Scene::new();
    s.polyline(
        vec![DVec2::new(-15.0, -0.25), DVec2::new(15.0, -0.25)],
        black(3.0).with_join_cap(Join::Round, Cap::Butt),
    );
    let img = render(&s, &unit_camera(), 40, 40);
    let expected = |row: u32| -> f64 {
        let (lo, hi) = (18.75f64, 21.75f64);
        let (a, b) = (f64::from(row), f64::from(row) + 1.0);
        (b.min(hi) - a.max(lo)).max(0.0)
    };
    for x in 6..34 {
        for y in 0..40 {
            let got = ink(&img, x, y);
            assert!(
                (got - expected(y)).abs() <= TOL,
                "pixel ({x}, {y}): ink {got}, expected {}",
                expected(y)
            );
        }
    }
    // The edge rows are anti-aliased: strictly between 0 and 255.
    let r18 = img.get_pixel(20, 18)[0];
    let r21 = img.get_pixel(20, 21)[0];
    assert!(r18 > 0 && r18 < 255 && r21 > 0 && r21 < 255, "{r18} {r21}");
    // Butt caps end exactly at x = 5 and x = 35.
    for y in 19..21 {
        assert!(ink(&img, 4, y) <= TOL && ink(&img, 35, y) <= TOL);
        assert!((ink(&img, 5, y) - 1.0).abs() <= TOL && (ink(&img, 34, y) - 1.0).abs() <= TOL);
    }
}

#[test]
fn vertical_line_covers_the_expected_columns() {
    // x = 20 + 0.6 − 1.5 … 20 + 0.6 + 1.5 = [19.1, 22.1].
    let mut s = Scene::new();
    s.polyline(vec![DVec2::new(0.6, -12.0), DVec2::new(0.6, 12.0)], black(3.0));
    let img = render(&s, &unit_camera(), 40, 40);
    let expected = |col: u32| -> f64 {
        let (lo, hi) = (19.1f64, 22.1f64);
        let (a, b) = (f64::from(col), f64::from(col) + 1.0);
        (b.min(hi) - a.max(lo)).max(0.0)
    };
    for x in 0..40 {
        let got = ink(&img, x, 20);
        assert!((got - expected(x)).abs() <= TOL, "col {x}: {got} vs {}", expected(x));
    }
}

fn centroid(img: &RgbaImage) -> (f64, f64, f64) {
    let (mut sx, mut sy, mut sw) = (0.0, 0.0, 0.0);
    for (x, y, p) in img.enumerate_pixels() {
        let w = 1.0 - f64::from(p[0]) / 255.0;
        sx += w * (f64::from(x) + 0.5);
        sy += w * (f64::from(y) + 0.5);
        sw += w;
    }
    (sx / sw, sy / sw, sw)
}

#[test]
fn markers_are_centred_within_half_a_pixel() {
    let pos = DVec2::new(3.3, -2.7); // screen (23.3, 22.7) in a 48 × 48 image
    let want = (24.0 + 3.3, 24.0 + 2.7);
    for shape in [MarkerShape::Circle, MarkerShape::Square, MarkerShape::Diamond, MarkerShape::Cross] {
        let mut s = Scene::new();
        let mut m = Marker::new(pos, shape, 11.0, Rgba::BLACK);
        m.outline_width = 0.0;
        s.marker(m);
        let img = render(&s, &unit_camera(), 48, 48);
        let (cx, cy, mass) = centroid(&img);
        assert!(mass > 10.0, "{shape:?} drew nothing");
        assert!(
            (cx - want.0).abs() <= 0.5 && (cy - want.1).abs() <= 0.5,
            "{shape:?}: centroid ({cx}, {cy}), want {want:?}"
        );
    }
    // A disc of diameter 11 covers π·5.5² px².
    let mut s = Scene::new();
    let mut m = Marker::new(pos, MarkerShape::Circle, 11.0, Rgba::BLACK);
    m.outline_width = 0.0;
    s.marker(m);
    let (_, _, mass) = centroid(&render(&s, &unit_camera(), 48, 48));
    let area = std::f64::consts::PI * 5.5 * 5.5;
    assert!((mass - area).abs() < 0.02 * area, "disc area {mass} vs {area}");
    // Arrowhead pointing along +x with its tip at the position: the triangle (0,0),
    // (−size, ±0.4 size) has its centroid at x = −2 size / 3.
    let mut s = Scene::new();
    let mut m = Marker::new(pos, MarkerShape::Arrowhead, 12.0, Rgba::BLACK);
    m.outline_width = 0.0;
    s.marker(m);
    let (cx, cy, _) = centroid(&render(&s, &unit_camera(), 48, 48));
    assert!((cx - (want.0 - 8.0)).abs() <= 0.5 && (cy - want.1).abs() <= 0.5, "arrow ({cx}, {cy})");
    // Rotated by 90° (counter-clockwise on screen) it points up: centroid below the tip.
    let mut s = Scene::new();
    let mut m = Marker::new(pos, MarkerShape::Arrowhead, 12.0, Rgba::BLACK);
    m.outline_width = 0.0;
    m.angle = std::f32::consts::FRAC_PI_2;
    s.marker(m);
    let (cx, cy, _) = centroid(&render(&s, &unit_camera(), 48, 48));
    assert!((cx - want.0).abs() <= 0.5 && (cy - (want.1 + 8.0)).abs() <= 0.5, "arrow up ({cx}, {cy})");
}

#[test]
fn dashed_line_has_the_expected_on_off_runs() {
    // Screen x from 2 to 98 on row 20 (centre y = 20.5, width 3 → rows 19–21), dashes 6 on 4 off
    // with butt ends at integer x: pixel k is inked iff (k + 0.5 − 2) mod 10 < 6.
    let mut s = Scene::new();
    s.polyline(
        vec![DVec2::new(-48.0, -0.5), DVec2::new(48.0, -0.5)],
        black(3.0).with_join_cap(Join::Round, Cap::Butt).dashed(Dash::new(6.0, 4.0)),
    );
    let img = render(&s, &unit_camera(), 100, 40);
    let mut runs: Vec<(bool, u32)> = Vec::new();
    for x in 2..98 {
        let on = ((f64::from(x) + 0.5 - 2.0) % 10.0) < 6.0;
        let got = ink(&img, x, 20);
        let want = if on { 1.0 } else { 0.0 };
        assert!((got - want).abs() <= TOL, "x = {x}: ink {got}, want {want}");
        let is_on = got > 0.5;
        match runs.last_mut() {
            Some((v, n)) if *v == is_on => *n += 1,
            _ => runs.push((is_on, 1)),
        }
    }
    // 96 px: nine full periods (6 on, 4 off) and a final 6 on.
    let expect: Vec<(bool, u32)> = (0..19).map(|k| if k % 2 == 0 { (true, 6) } else { (false, 4) }).collect();
    assert_eq!(runs, expect);
    // Zoom does not change the pattern: the dashes are in screen pixels.
    let mut cam = unit_camera();
    cam.zoom = 4.0;
    let mut s = Scene::new();
    s.polyline(
        vec![DVec2::new(-12.0, -0.125), DVec2::new(12.0, -0.125)],
        black(3.0).with_join_cap(Join::Round, Cap::Butt).dashed(Dash::new(6.0, 4.0)),
    );
    let img = render(&s, &cam, 100, 40);
    for x in 2..98 {
        let on = ((f64::from(x) + 0.5 - 2.0) % 10.0) < 6.0;
        let got = ink(&img, x, 20);
        assert!((got - if on { 1.0 } else { 0.0 }).abs() <= TOL, "zoomed x = {x}: {got}");
    }
}

fn px(img: &RgbaImage, x: u32, y: u32) -> [f64; 3] {
    let p = img.get_pixel(x, y);
    [f64::from(p[0]) / 255.0, f64::from(p[1]) / 255.0, f64::from(p[2]) / 255.0]
}

fn over(c: Rgba, below: [f64; 3]) -> [f64; 3] {
    let a = f64::from(c.a);
    [
        f64::from(c.r) * a + below[0] * (1.0 - a),
        f64::from(c.g) * a + below[1] * (1.0 - a),
        f64::from(c.b) * a + below[2] * (1.0 - a),
    ]
}

fn assert_close(got: [f64; 3], want: [f64; 3], what: &str) {
    for k in 0..3 {
        assert!((got[k] - want[k]).abs() <= TOL, "{what}: got {got:?}, want {want:?}");
    }
}

#[test]
fn colours_and_alpha_compose_by_the_over_formula() {
    let red = Rgba::new(0.9, 0.1, 0.2, 0.5);
    let blue = Rgba::new(0.1, 0.3, 0.8, 0.4);
    let green = Rgba::new(0.2, 0.7, 0.3, 0.75);
    let mut s = Scene::new();
    // A translucent red square [−10, 10]², a blue stroke across it, a green marker on top.
    s.polygon(
        vec![DVec2::new(-10.0, -10.0), DVec2::new(10.0, -10.0), DVec2::new(10.0, 10.0), DVec2::new(-10.0, 10.0)],
        red,
    );
    s.polyline(vec![DVec2::new(-15.0, 0.5), DVec2::new(15.0, 0.5)], StrokeStyle::solid(5.0, blue));
    let mut m = Marker::new(DVec2::new(5.5, 0.5), MarkerShape::Square, 4.0, green);
    m.outline_width = 0.0;
    s.marker(m);
    let img = render(&s, &unit_camera(), 40, 40);
    let white = [1.0; 3];
    // Screen (x, y) = (20 + X, 20 − Y); pixel centres (k + 0.5).
    assert_close(px(&img, 13, 28), over(red, white), "red over white");
    assert_close(px(&img, 13, 19), over(blue, over(red, white)), "blue over red over white");
    assert_close(px(&img, 2, 19), over(blue, white), "blue over white");
    assert_close(px(&img, 25, 19), over(green, over(blue, over(red, white))), "green over blue over red");
    assert_close(px(&img, 35, 35), white, "background");
}

/// Distance from p to the polyline.
fn dist_to_polyline(p: DVec2, pts: &[DVec2]) -> f64 {
    pts.windows(2)
        .map(|w| conica::render::flatten::dist_to_segment(p, w[0], w[1]))
        .fold(f64::INFINITY, f64::min)
}

/// Renders a two-segment polyline with a turn of `turn_deg` through the image centre in black at
/// 50 % and checks: no pixel darker than one blend (no overdraw), every pixel within the stroke
/// by more than a pixel fully at 50 % (no gaps), nothing inked farther than `reach` from the
/// polyline (no spikes).
fn check_turn(turn_deg: f64, join: Join, reach_extra: f64) {
    let w = 6.0;
    let hw = w / 2.0;
    let t = turn_deg.to_radians();
    let b = DVec2::new(0.25, 0.25);
    let a = b - DVec2::new(40.0, 0.0);
    let c = b + 40.0 * DVec2::new(t.cos(), t.sin());
    let pts = [a, b, c];
    let mut s = Scene::new();
    s.polyline(
        pts.to_vec(),
        StrokeStyle::solid(w as f32, Rgba::BLACK.with_alpha(0.5)).with_join_cap(join, Cap::Round),
    );
    let img = render(&s, &unit_camera(), 100, 100);
    let mut max_ink: f64 = 0.0;
    for (x, y, _) in img.enumerate_pixels() {
        let g = ink(&img, x, y);
        max_ink = max_ink.max(g);
        let centre = DVec2::new(f64::from(x) + 0.5 - 50.0, 50.0 - (f64::from(y) + 0.5));
        let d = dist_to_polyline(centre, &pts);
        assert!(g <= 0.5 + TOL, "turn {turn_deg}° {join:?}: overdraw at ({x}, {y}): ink {g}");
        if d < hw - 1.0 {
            assert!((g - 0.5).abs() <= TOL, "turn {turn_deg}° {join:?}: gap at ({x}, {y}), d = {d}, ink {g}");
        }
        if d > hw + 1.0 + reach_extra {
            assert!(g <= TOL, "turn {turn_deg}° {join:?}: spike at ({x}, {y}), d = {d}, ink {g}");
        }
    }
    assert!((max_ink - 0.5).abs() <= TOL);
}

#[test]
fn sharp_and_shallow_turns_have_no_gaps_spikes_or_overdraw() {
    for turn in [1.0, 30.0, 90.0, 150.0, 179.0] {
        check_turn(turn, Join::Round, 0.0);
    }
    // Miter joins reach out to the miter point, hw / cos(turn / 2) from the vertex, while that is
    // within the limit (4 half widths); beyond it they are bevelled (nothing past the round join).
    for turn in [1.0, 30.0, 90.0] {
        let hw = 3.0;
        let extra = hw / (turn.to_radians() / 2.0).cos() - hw;
        check_turn(turn, Join::Miter, extra);
    }
    for turn in [160.0, 179.0] {
        check_turn(turn, Join::Miter, 0.0);
    }
}

#[test]
fn round_join_at_179_degrees_is_round_and_miter_at_90_reaches_the_corner() {
    // 90° miter: the corner of the outer edges lies at b + hw (1, −1) (turning left from +x to +y).
    let hw = 3.0;
    let b = DVec2::new(0.25, 0.25);
    let mut s = Scene::new();
    s.polyline(
        vec![b - DVec2::new(30.0, 0.0), b, b + DVec2::new(0.0, 30.0)],
        black(2.0 * hw as f32).with_join_cap(Join::Miter, Cap::Round),
    );
    let img = render(&s, &unit_camera(), 100, 100);
    // Pixel (52, 52) has its centre at b + (2.25, −2.75): inside the miter square (0.25 px from
    // its edge: coverage 0.75) but 3.55 px from b, outside the round join (coverage 0).
    let (sx, sy) = (52, 52);
    assert!((ink(&img, sx, sy) - 0.75).abs() <= 0.05, "miter corner: {}", ink(&img, sx, sy));
    // The same with a round join leaves that corner pixel (outside the arc) empty.
    let mut s = Scene::new();
    s.polyline(
        vec![b - DVec2::new(30.0, 0.0), b, b + DVec2::new(0.0, 30.0)],
        black(2.0 * hw as f32),
    );
    let img = render(&s, &unit_camera(), 100, 100);
    assert!(ink(&img, sx, sy) <= TOL, "round join filled the miter corner");
}

#[test]
fn closed_loop_has_no_seam_and_no_caps() {
    // A square loop, translucent: every edge pixel at one blend, the start corner included.
    let mut s = Scene::new();
    let sq = vec![DVec2::new(-20.25, -20.25), DVec2::new(20.25, -20.25), DVec2::new(20.25, 20.25), DVec2::new(-20.25, 20.25)];
    s.closed_loop(sq.clone(), StrokeStyle::solid(4.0, Rgba::BLACK.with_alpha(0.5)));
    let img = render(&s, &unit_camera(), 80, 80);
    let mut closed = sq.clone();
    closed.push(sq[0]);
    for (x, y, _) in img.enumerate_pixels() {
        let g = ink(&img, x, y);
        let c = DVec2::new(f64::from(x) + 0.5 - 40.0, 40.0 - (f64::from(y) + 0.5));
        let d = dist_to_polyline(c, &closed);
        assert!(g <= 0.5 + TOL, "overdraw at ({x}, {y})");
        if d < 1.0 {
            assert!((g - 0.5).abs() <= TOL, "gap at ({x}, {y}) d = {d}");
        }
    }
}

//! Robustness (empty scene, a single point, NaN/inf input, a 1 000 000-point polyline) and
//! format independence (window formats vs the offscreen format). Software adapter; fails
//! without one.
#![cfg(feature = "gui")]

use std::time::Instant;

use conica::render::{
    Camera, Cap, Grid, Join, Marker, MarkerShape, OffscreenRenderer, Rgba, Scene, StrokeStyle,
};
use glam::DVec2;
use image::RgbaImage;

fn renderer_with(format: wgpu::TextureFormat) -> OffscreenRenderer {
    OffscreenRenderer::with_format(format)
        .expect("no wgpu adapter: these tests need a (software) adapter — llvmpipe (GL/EGL) or lavapipe (Vulkan)")
}

fn ink(img: &RgbaImage, x: u32, y: u32) -> f64 {
    1.0 - f64::from(img.get_pixel(x, y)[0]) / 255.0
}

fn all_white(img: &RgbaImage) -> bool {
    img.pixels().all(|p| p.0 == [255, 255, 255, 255])
}

#[test]
fn empty_scene_and_degenerate_cameras_draw_only_the_background() {
    let mut r = renderer_with(wgpu::TextureFormat::Rgba8Unorm);
    let img = r
        .render(&Scene::new(), &Camera::default(), 32, 32, Rgba::WHITE)
        .expect("render");
    assert!(all_white(&img));
    // A scene with content but a NaN / zero-zoom camera: nothing drawn, no panic.
    let mut s = Scene::new();
    s.polyline(
        vec![DVec2::ZERO, DVec2::X],
        StrokeStyle::solid(3.0, Rgba::BLACK),
    );
    s.marker(Marker::new(
        DVec2::ZERO,
        MarkerShape::Circle,
        8.0,
        Rgba::BLACK,
    ));
    for cam in [
        Camera::new(DVec2::new(f64::NAN, 0.0), 1.0),
        Camera::new(DVec2::ZERO, 0.0),
        Camera::new(DVec2::ZERO, f64::INFINITY),
    ] {
        let img = r.render(&s, &cam, 32, 32, Rgba::WHITE).expect("render");
        assert!(all_white(&img), "{cam:?}");
    }
    // Zero and oversized images are errors, not panics.
    assert!(
        r.render(&s, &Camera::default(), 0, 10, Rgba::WHITE)
            .is_err()
    );
    assert!(
        r.render(&s, &Camera::default(), 1 << 20, 10, Rgba::WHITE)
            .is_err()
    );
}

#[test]
fn a_single_point_is_a_dot_and_nan_inf_points_are_skipped() {
    let mut r = renderer_with(wgpu::TextureFormat::Rgba8Unorm);
    // One point, round cap, width 8: a disc of radius 4 (area 16π) at the point.
    let mut s = Scene::new();
    s.polyline(
        vec![DVec2::new(0.5, 0.5)],
        StrokeStyle::solid(8.0, Rgba::BLACK),
    );
    let img = r
        .render(&s, &Camera::default(), 32, 32, Rgba::WHITE)
        .expect("render");
    let mass: f64 = (0..32)
        .flat_map(|y| (0..32).map(move |x| (x, y)))
        .map(|(x, y)| ink(&img, x, y))
        .sum();
    let area = 16.0 * std::f64::consts::PI;
    assert!(
        (mass - area).abs() < 0.03 * area,
        "dot area {mass} vs {area}"
    );
    assert!(ink(&img, 16, 15) > 0.99);
    // One point with butt caps draws nothing (SVG's rule for zero-length subpaths).
    let mut s = Scene::new();
    s.polyline(
        vec![DVec2::new(0.5, 0.5)],
        StrokeStyle::solid(8.0, Rgba::BLACK).with_join_cap(Join::Round, Cap::Butt),
    );
    assert!(all_white(
        &r.render(&s, &Camera::default(), 32, 32, Rgba::WHITE)
            .expect("render")
    ));

    // A polyline with NaN and ∞ in it: the finite runs are drawn, nothing crosses the gaps.
    let mut s = Scene::new();
    s.polyline(
        vec![
            DVec2::new(-14.0, 8.5),
            DVec2::new(-4.0, 8.5),
            DVec2::new(f64::NAN, 0.0),
            DVec2::new(4.0, 8.5),
            DVec2::new(14.0, 8.5),
            DVec2::new(f64::INFINITY, 1.0),
            DVec2::new(14.0, -8.5),
            DVec2::new(-14.0, -8.5),
        ],
        StrokeStyle::solid(3.0, Rgba::BLACK).with_join_cap(Join::Round, Cap::Butt),
    );
    s.marker(Marker::new(
        DVec2::new(f64::NAN, 1.0),
        MarkerShape::Circle,
        10.0,
        Rgba::BLACK,
    ));
    s.marker(Marker::new(
        DVec2::new(0.0, f64::NEG_INFINITY),
        MarkerShape::Square,
        10.0,
        Rgba::BLACK,
    ));
    s.polygon(
        vec![DVec2::new(f64::NAN, 0.0), DVec2::new(1.0, 1.0)],
        Rgba::BLACK,
    );
    let img = r
        .render(&s, &Camera::default(), 32, 32, Rgba::WHITE)
        .expect("render");
    // Rows: y = 8.5 → screen row 7; y = −8.5 → row 24.
    assert!(
        ink(&img, 5, 7) > 0.99 && ink(&img, 26, 7) > 0.99,
        "finite runs drawn"
    );
    for x in 13..19 {
        assert!(ink(&img, x, 7) < 0.01, "gap at x = {x} bridged");
    }
    assert!(ink(&img, 16, 24) > 0.99, "run after ∞ drawn");
    for y in 9..23 {
        assert!(
            ink(&img, 30, y) < 0.01 && ink(&img, 16, y) < 0.01,
            "segment through ∞ or NaN marker drawn at row {y}"
        );
    }
}

#[test]
fn a_million_point_polyline_renders() {
    let mut r = renderer_with(wgpu::TextureFormat::Rgba8Unorm);
    let n = 1_000_000;
    // A spiral of 50 turns from radius 5 to 120.
    let pts: Vec<DVec2> = (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64;
            let a = t * 50.0 * std::f64::consts::TAU;
            (5.0 + 115.0 * t) * DVec2::new(a.cos(), a.sin())
        })
        .collect();
    let mut s = Scene::new();
    s.polyline(pts, StrokeStyle::solid(1.0, Rgba::BLACK));
    assert_eq!(s.segment_count(), n - 1);
    let t0 = Instant::now();
    let img = r
        .render(&s, &Camera::default(), 256, 256, Rgba::WHITE)
        .expect("render");
    eprintln!(
        "1 000 000-point polyline: {:?} (build + upload + render + read back)",
        t0.elapsed()
    );
    // The spiral's turns are 2.3 px apart: the ring between radius 10 and 115 is about 40 % ink,
    // the centre disc (radius < 4) and the corners are empty.
    let (mut ring, mut ring_n) = (0.0, 0);
    for y in 0..256u32 {
        for x in 0..256u32 {
            let d = DVec2::new(f64::from(x) + 0.5 - 128.0, f64::from(y) + 0.5 - 128.0).length();
            if !(4.0..=125.0).contains(&d) {
                assert!(
                    ink(&img, x, y) < 0.01,
                    "ink outside the spiral at ({x}, {y})"
                );
            } else if d > 10.0 && d < 115.0 {
                ring += ink(&img, x, y);
                ring_n += 1;
            }
        }
    }
    let frac = ring / f64::from(ring_n);
    assert!(frac > 0.3 && frac < 0.6, "ring ink fraction {frac}");
}

/// A scene with everything: grid, translucent fill, strokes (solid, dashed, miter), markers.
fn rich_scene() -> Scene {
    let mut s = Scene::new();
    s.grid = Some(Grid::default());
    s.polygon(
        // Vertices off the pixel lattice: edges through pixel centres are rasterisation ties that
        // one-ulp differences between pipelines may break either way.
        vec![
            DVec2::new(-20.13, -10.07),
            DVec2::new(25.21, -15.11),
            DVec2::new(10.37, 20.29),
            DVec2::new(0.17, 5.23),
        ],
        Rgba::new(0.2, 0.6, 0.9, 0.35),
    );
    let curve: Vec<DVec2> = (0..200)
        .map(|i| {
            let t = i as f64 / 199.0 * 6.0 - 3.0;
            DVec2::new(10.0 * t, 8.0 * (1.3 * t).sin())
        })
        .collect();
    s.polyline(
        curve,
        StrokeStyle::solid(2.5, Rgba::new(0.8, 0.2, 0.1, 0.8)),
    );
    s.polyline(
        vec![
            DVec2::new(-25.0, -20.0),
            DVec2::new(0.0, 15.0),
            DVec2::new(25.0, -20.0),
        ],
        StrokeStyle::solid(4.0, Rgba::new(0.1, 0.1, 0.1, 0.6))
            .with_join_cap(Join::Miter, Cap::Square),
    );
    s.polyline(
        vec![DVec2::new(-28.0, 22.0), DVec2::new(28.0, 24.0)],
        StrokeStyle::solid(2.0, Rgba::BLACK).dashed(conica::render::Dash::new(5.0, 3.0)),
    );
    for (i, shape) in [
        MarkerShape::Circle,
        MarkerShape::Square,
        MarkerShape::Diamond,
        MarkerShape::Cross,
        MarkerShape::Arrowhead,
    ]
    .into_iter()
    .enumerate()
    {
        let mut m = Marker::new(
            DVec2::new(-20.0 + 10.0 * i as f64, -25.0),
            shape,
            7.0,
            Rgba::new(1.0, 0.8, 0.1, 0.9),
        );
        m.angle = 0.3 * i as f32;
        s.marker(m);
    }
    s
}

fn max_diff(a: &RgbaImage, b: &RgbaImage) -> u8 {
    a.pixels()
        .zip(b.pixels())
        .flat_map(|(p, q)| (0..4).map(move |k| p[k].abs_diff(q[k])))
        .max()
        .unwrap_or(0)
}

#[test]
fn window_format_and_offscreen_format_give_the_same_image() {
    // eframe picks Rgba8Unorm or Bgra8Unorm for the window (egui-wgpu's preferred formats; a
    // Vulkan surface on Linux and Windows offers Bgra8Unorm); offscreen renders use Rgba8Unorm.
    let scene = rich_scene();
    let cam = Camera {
        centre: DVec2::new(1.5, -0.5),
        zoom: 2.0,
        pixels_per_point: 1.5,
    };
    let mut off = renderer_with(wgpu::TextureFormat::Rgba8Unorm);
    let a = off
        .render(&scene, &cam, 160, 120, Rgba::WHITE)
        .expect("render");
    let mut win = renderer_with(wgpu::TextureFormat::Bgra8Unorm);
    let b = win
        .render(&scene, &cam, 160, 120, Rgba::WHITE)
        .expect("render");
    assert!(!all_white(&a));
    let d = max_diff(&a, &b);
    if d > 1 {
        let _ = a.save("/tmp/fmt_rgba.png");
        let _ = b.save("/tmp/fmt_bgra.png");
        let bad: Vec<_> = a
            .enumerate_pixels()
            .zip(b.pixels())
            .filter(|((_, _, p), q)| (0..4).any(|k| p[k].abs_diff(q[k]) > 1))
            .map(|((x, y, p), q)| (x, y, p.0, q.0))
            .take(8)
            .collect();
        panic!("Bgra8Unorm vs Rgba8Unorm differ by {d}/255 at {bad:?}");
    }
}

#[test]
fn srgb_targets_give_the_same_opaque_colours() {
    // On an sRGB surface the shaders output linear colour, so opaque content matches (blends and
    // anti-aliased edges happen in linear light there and may differ).
    let mut s = Scene::new();
    s.polygon(
        vec![
            DVec2::new(-10.0, -10.0),
            DVec2::new(10.0, -10.0),
            DVec2::new(10.0, 10.0),
            DVec2::new(-10.0, 10.0),
        ],
        Rgba::new(0.8, 0.3, 0.15, 1.0),
    );
    s.polygon(
        vec![
            DVec2::new(-4.0, -4.0),
            DVec2::new(4.0, -4.0),
            DVec2::new(4.0, 4.0),
            DVec2::new(-4.0, 4.0),
        ],
        Rgba::new(0.1, 0.55, 0.9, 1.0),
    );
    let cam = Camera::default();
    let mut off = renderer_with(wgpu::TextureFormat::Rgba8Unorm);
    let a = off
        .render(&s, &cam, 32, 32, Rgba::new(0.9, 0.9, 0.85, 1.0))
        .expect("render");
    for f in [
        wgpu::TextureFormat::Bgra8UnormSrgb,
        wgpu::TextureFormat::Rgba8UnormSrgb,
    ] {
        let mut r = renderer_with(f);
        let b = r
            .render(&s, &cam, 32, 32, Rgba::new(0.9, 0.9, 0.85, 1.0))
            .expect("render");
        let d = max_diff(&a, &b);
        assert!(d <= 1, "{f:?} vs Rgba8Unorm differ by {d}/255");
    }
    // And the check can fail: a different colour is seen.
    let mut s2 = s.clone();
    s2.polygons[1].fill = Rgba::new(0.1, 0.56, 0.9, 1.0);
    let c = off
        .render(&s2, &cam, 32, 32, Rgba::new(0.9, 0.9, 0.85, 1.0))
        .expect("render");
    assert!(max_diff(&a, &c) >= 2);
}

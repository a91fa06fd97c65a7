//! The egui bridge: a scene painted through `app::canvas::CanvasCallback` inside egui's own
//! render pass (egui_kittest with the wgpu renderer on the software adapter) gives the same
//! image as the offscreen renderer, and re-uploads only when the revision changes.
#![cfg(feature = "gui")]

use std::sync::{Arc, Mutex};

use conica::app::canvas::{CanvasCallback, CanvasResources, install};
use conica::render::{Camera, Grid, Marker, MarkerShape, OffscreenRenderer, Rgba, Scene, StrokeStyle};
use egui::{Id, LayerId, Order};
use glam::DVec2;

fn scene() -> Scene {
    let mut s = Scene::new();
    // An opaque backdrop so egui's transparent clear does not matter.
    s.polygon(
        vec![DVec2::new(-500.0, -500.0), DVec2::new(500.0, -500.0), DVec2::new(500.0, 500.0), DVec2::new(-500.0, 500.0)],
        Rgba::new(0.97, 0.96, 0.92, 1.0),
    );
    s.grid = Some(Grid::default());
    let pts: Vec<DVec2> = (0..100)
        .map(|i| {
            let t = i as f64 / 99.0 * std::f64::consts::TAU;
            DVec2::new(30.0 * t.cos(), 18.0 * (2.0 * t).sin())
        })
        .collect();
    s.closed_loop(pts, StrokeStyle::solid(3.0, Rgba::new(0.1, 0.3, 0.8, 0.7)));
    s.marker(Marker::new(DVec2::new(30.0, 0.0), MarkerShape::Diamond, 9.0, Rgba::new(0.9, 0.2, 0.2, 1.0)));
    s
}

#[test]
fn canvas_in_egui_matches_the_offscreen_render() {
    let render_state = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    let format = render_state.target_format;
    install(&render_state);
    let resources = render_state.renderer.clone();
    let renderer = egui_kittest::wgpu::WgpuTestRenderer::from_render_state(render_state);
    let scene = Arc::new(scene());
    let camera = Camera::new(DVec2::new(2.0, 1.0), 2.0);
    let revision = Arc::new(Mutex::new(1u64));
    let (sc, rv) = (scene.clone(), revision.clone());
    let mut harness = egui_kittest::Harness::builder()
        .with_size(egui::vec2(120.0, 90.0))
        .with_pixels_per_point(1.0)
        .renderer(renderer)
        .build_ui(move |ui| {
            let rect = ui.ctx().content_rect();
            let cb = CanvasCallback {
                scene: sc.clone(),
                revision: *rv.lock().unwrap_or_else(|e| e.into_inner()),
                camera,
                rect,
            };
            ui.ctx()
                .layer_painter(LayerId::new(Order::Foreground, Id::new("canvas")))
                .add(cb.into_shape());
        });
    harness.run();
    let egui_img = harness.render().expect("kittest render");
    let (w, h) = egui_img.dimensions();
    assert_eq!((w, h), (120, 90));

    let mut off = OffscreenRenderer::with_format(format)
        .expect("no wgpu adapter: these tests need a (software) adapter — llvmpipe (GL/EGL) or lavapipe (Vulkan)");
    let off_img = off.render(&scene, &camera, w, h, Rgba::WHITE).expect("render");
    let worst = egui_img
        .pixels()
        .zip(off_img.pixels())
        .flat_map(|(p, q)| (0..4).map(move |k| p[k].abs_diff(q[k])))
        .max()
        .unwrap_or(0);
    assert!(worst <= 1, "egui canvas vs offscreen differ by {worst}/255 (format {format:?})");
    // Something was drawn (the stroke's blue is there).
    assert!(egui_img.pixels().any(|p| p[2] > 150 && p[0] < 120));

    // Same revision: the renderer keeps its upload; a new revision is uploaded.
    let uploaded = || {
        resources
            .read()
            .callback_resources
            .get::<CanvasResources>()
            .and_then(|r| r.uploaded_revision)
    };
    assert_eq!(uploaded(), Some(1));
    *revision.lock().unwrap_or_else(|e| e.into_inner()) = 2;
    harness.run();
    let _ = harness.render().expect("kittest render");
    assert_eq!(uploaded(), Some(2));
}

//! The renderer never panics on a device limit (issue 13): on a device whose largest buffer is
//! 64 KiB, a scene of 100 000 points (2.4 MB of stroke vertices) is cut to fit, the cut is
//! reported, drawing it raises no device error, and a small scene after it is drawn whole.
//! Software adapter; fails without one.
#![cfg(feature = "gui")]

use conica::render::{
    Camera, Marker, MarkerShape, RenderTarget, Renderer, Rgba, Scene, StrokeStyle, Viewport,
};
use glam::DVec2;

fn small_device() -> (wgpu::Device, wgpu::Queue) {
    let (adapter, _, _) = conica::render::open_device(true)
        .expect("no wgpu adapter: these tests need a (software) adapter — llvmpipe (GL/EGL) or lavapipe (Vulkan)");
    let limits = wgpu::Limits {
        max_buffer_size: 1 << 16,
        ..adapter.limits()
    };
    pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("small buffers"),
        required_limits: limits,
        ..wgpu::DeviceDescriptor::default()
    }))
    .expect("device with small buffers")
}

/// Draws the uploaded scene into a 64×64 texture; returns the device errors raised.
fn draw(device: &wgpu::Device, queue: &wgpu::Queue, r: &Renderer) -> Option<wgpu::Error> {
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let tex = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("target"),
        size: wgpu::Extent3d {
            width: 64,
            height: 64,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    let view = tex.create_view(&wgpu::TextureViewDescriptor::default());
    r.set_camera(
        queue,
        &Camera::new(DVec2::ZERO, 1.0),
        Viewport::full(64, 64),
    );
    let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
    {
        let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: None,
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::WHITE),
                    store: wgpu::StoreOp::Store,
                },
            })],
            ..wgpu::RenderPassDescriptor::default()
        });
        r.draw(&mut pass);
    }
    queue.submit([enc.finish()]);
    pollster::block_on(scope.pop())
}

#[test]
fn a_scene_larger_than_the_device_buffers_is_cut_and_reported() {
    let (device, queue) = small_device();
    assert_eq!(device.limits().max_buffer_size, 1 << 16);
    let mut r = Renderer::new(&device, RenderTarget::new(wgpu::TextureFormat::Rgba8Unorm));
    let mut big = Scene::new();
    big.polyline(
        (0..100_000)
            .map(|i| {
                DVec2::new(
                    f64::from(i) * 1e-3 - 30.0,
                    (f64::from(i) * 0.01).sin() * 20.0,
                )
            })
            .collect(),
        StrokeStyle::solid(2.0, Rgba::BLACK),
    );
    for i in 0..5000 {
        big.marker(Marker::new(
            DVec2::new(f64::from(i % 64) - 32.0, f64::from(i / 64) - 32.0),
            MarkerShape::Circle,
            4.0,
            Rgba::BLACK,
        ));
    }
    r.upload(&device, &queue, &big);
    assert!(r.report().truncated, "the cut is reported");
    assert_eq!(r.report().error, None);
    assert!(
        draw(&device, &queue, &r).is_none(),
        "drawing the cut scene is valid"
    );

    let mut small = Scene::new();
    small.polyline(
        vec![DVec2::ZERO, DVec2::ONE],
        StrokeStyle::solid(2.0, Rgba::BLACK),
    );
    r.upload(&device, &queue, &small);
    assert!(!r.report().truncated && r.report().error.is_none());
    assert!(draw(&device, &queue, &r).is_none());
}

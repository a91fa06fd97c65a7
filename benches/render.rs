//! Canvas budgets (issue 4):
//! - building and uploading a scene of 100 000 stroke segments (≤ 2 ms CPU);
//! - CPU time per frame (pan/zoom changes every frame) of our renderer vs egui's painter
//!   (`egui::Shape::line` of the same polylines through epaint's tessellator) at 10 000 and
//!   100 000 segments (ours ≥ 10× cheaper at 100 000).
//!
//! "CPU time per frame" of ours = camera uniform write + recording the render pass + submit, on
//! the calling thread; the GPU's own work (on a software adapter: rasterising on other threads)
//! is waited for outside the timed part. egui's = transforming the points to screen positions
//! (egui shapes are in screen space, so a pan or zoom needs it) + `Shape::line` +
//! tessellation; uploading egui's meshes is not counted (it would add to egui's side).

use std::hint::black_box;
use std::time::{Duration, Instant};

use conica::render::{Camera, RenderTarget, Renderer, Rgba, Scene, SceneData, StrokeStyle, Viewport, open_device};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use egui::epaint::{Mesh, Shape, TessellationOptions, Tessellator};
use glam::DVec2;

const W: u32 = 1024;
const H: u32 = 768;

/// `n` segments as 100 polylines of n/100 segments each (a family of sine curves).
fn polylines(n: usize) -> Vec<Vec<DVec2>> {
    let lines = 100;
    let per = n / lines;
    (0..lines)
        .map(|k| {
            (0..=per)
                .map(|i| {
                    let t = i as f64 / per as f64;
                    DVec2::new(-400.0 + 800.0 * t, -300.0 + 6.0 * k as f64 + 20.0 * (12.0 * t + k as f64).sin())
                })
                .collect()
        })
        .collect()
}

fn scene(lines: &[Vec<DVec2>]) -> Scene {
    let mut s = Scene::new();
    for l in lines {
        s.polyline(l.clone(), StrokeStyle::solid(1.5, Rgba::new(0.1, 0.2, 0.7, 0.9)));
    }
    s
}

fn benches(c: &mut Criterion) {
    let (adapter, device, queue) = open_device(true).expect("no wgpu adapter for the benchmarks");
    eprintln!("adapter: {:?}", adapter.get_info());
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let mut renderer = Renderer::new(&device, RenderTarget::new(format));
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: None,
        size: wgpu::Extent3d {
            width: W,
            height: H,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    let viewport = Viewport::full(W, H);
    let wait = |device: &wgpu::Device| {
        let _ = device.poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: Some(Duration::from_secs(60)),
        });
    };

    let lines_100k = polylines(100_000);
    let scene_100k = scene(&lines_100k);
    assert_eq!(scene_100k.segment_count(), 100_000);
    {
        let mut g = c.benchmark_group("upload");
        g.sample_size(30).measurement_time(Duration::from_secs(4)).warm_up_time(Duration::from_secs(1));
        g.bench_function("build_and_upload_100k_segments", |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let t0 = Instant::now();
                    let data = SceneData::build(black_box(&scene_100k));
                    renderer.upload_data(&device, &queue, &data);
                    queue.submit([]);
                    total += t0.elapsed();
                    wait(&device);
                }
                total
            })
        });
        g.finish();
    }

    let mut g = c.benchmark_group("frame");
    g.sample_size(20).measurement_time(Duration::from_secs(4)).warm_up_time(Duration::from_secs(1));
    for n in [10_000usize, 100_000] {
        let lines = polylines(n);
        let s = scene(&lines);
        renderer.upload(&device, &queue, &s);
        let mut frame = 0u64;
        g.bench_with_input(BenchmarkId::new("ours", n), &n, |b, _| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    frame += 1;
                    let cam = Camera::new(DVec2::new((frame % 50) as f64, 0.0), 1.0 + (frame % 7) as f64 * 0.01);
                    let t0 = Instant::now();
                    renderer.set_camera(&queue, &cam, viewport);
                    let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
                    {
                        let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                            label: None,
                            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                                view: &view,
                                resolve_target: None,
                                depth_slice: None,
                                ops: wgpu::Operations {
                                    load: wgpu::LoadOp::Clear(wgpu::Color::WHITE),
                                    store: wgpu::StoreOp::Store,
                                },
                            })],
                            ..wgpu::RenderPassDescriptor::default()
                        });
                        renderer.draw(&mut pass);
                    }
                    queue.submit([enc.finish()]);
                    total += t0.elapsed();
                    wait(&device);
                }
                total
            })
        });
        let mut tess = Tessellator::new(1.0, TessellationOptions::default(), [1, 1], Vec::new());
        let stroke = egui::Stroke::new(1.5, egui::Color32::from_rgba_unmultiplied(25, 50, 180, 230));
        let mut frame = 0u64;
        g.bench_with_input(BenchmarkId::new("egui_shape_line", n), &n, |b, _| {
            b.iter(|| {
                frame += 1;
                let cam = Camera::new(DVec2::new((frame % 50) as f64, 0.0), 1.0 + (frame % 7) as f64 * 0.01);
                let vp = DVec2::new(f64::from(W), f64::from(H));
                let mut mesh = Mesh::default();
                for l in &lines {
                    let pts: Vec<egui::Pos2> = l
                        .iter()
                        .map(|&p| {
                            let q = cam.pos_on_screen(p, vp);
                            egui::pos2(q.x as f32, q.y as f32)
                        })
                        .collect();
                    tess.tessellate_shape(Shape::line(pts, stroke), &mut mesh);
                }
                black_box(mesh.vertices.len())
            })
        });
    }
    g.finish();
}

criterion_group!(render, benches);
criterion_main!(render);

//! Offscreen rendering of a [`Scene`] to an RGBA image or a PNG file, with the same pipelines
//! as the window (tests, `conica render`, the README's pictures).

use std::sync::mpsc;
use std::time::Duration;

use glam::DVec2;
use image::RgbaImage;

use super::RenderError;
use super::camera::{Camera, Viewport};
use super::renderer::{RenderTarget, Renderer};
use super::scene::{Rgba, Scene};

/// How long to wait for the GPU (software rasterisers are slow on big scenes).
const WAIT: Duration = Duration::from_secs(120);

/// A wgpu device of its own plus a [`Renderer`] for one texture format.
#[derive(Debug)]
pub struct OffscreenRenderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    renderer: Renderer,
    adapter_info: wgpu::AdapterInfo,
}

fn instance_backends(b: &Option<wgpu::Backends>) -> wgpu::Backends {
    b.unwrap_or(wgpu::Backends::all())
}

/// A rendered image as PNG bytes (the caller writes them, atomically).
pub fn encode_png(img: &RgbaImage) -> Result<Vec<u8>, RenderError> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    img.write_to(&mut bytes, image::ImageFormat::Png)
        .map_err(|e| RenderError::Io(format!("PNG encoding: {e}")))?;
    Ok(bytes.into_inner())
}

/// Opens a device on the first adapter wgpu offers (any backend, honouring `WGPU_BACKEND`),
/// preferring a CPU (software) adapter when `prefer_software` is set.
pub fn open_device(
    prefer_software: bool,
) -> Result<(wgpu::Adapter, wgpu::Device, wgpu::Queue), RenderError> {
    // Without WGPU_BACKEND: Vulkan/Metal/DX12 first, GL only when they offer nothing (probing
    // EGL needlessly prints warnings about a missing Wayland session on X11 and headless machines).
    let rounds: &[Option<wgpu::Backends>] = if std::env::var_os("WGPU_BACKEND").is_some() {
        &[None]
    } else {
        &[Some(wgpu::Backends::PRIMARY), Some(wgpu::Backends::GL)]
    };
    let mut adapters = Vec::new();
    for backends in rounds {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if let Some(b) = backends {
            desc.backends = *b;
        }
        let instance = wgpu::Instance::new(desc);
        adapters = pollster::block_on(instance.enumerate_adapters(instance_backends(backends)));
        if adapters.is_empty()
            && let Ok(a) = pollster::block_on(
                instance.request_adapter(&wgpu::RequestAdapterOptions::default()),
            )
        {
            adapters.push(a);
        }
        adapters.retain(|a| a.get_info().backend != wgpu::Backend::Noop);
        if !adapters.is_empty() {
            break;
        }
    }
    adapters.sort_by_key(|a| {
        let info = a.get_info();
        let kind = match info.device_type {
            wgpu::DeviceType::Cpu if prefer_software => 0,
            wgpu::DeviceType::DiscreteGpu | wgpu::DeviceType::IntegratedGpu => 1,
            _ => 2,
        };
        let backend = match info.backend {
            wgpu::Backend::Vulkan | wgpu::Backend::Metal | wgpu::Backend::Dx12 => 0,
            wgpu::Backend::Gl => 1,
            _ => 2,
        };
        (kind, backend)
    });
    let adapter = adapters
        .into_iter()
        .find(|a| a.get_info().backend != wgpu::Backend::Noop)
        .ok_or(RenderError::NoAdapter)?;
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("conica offscreen"),
        required_limits: adapter.limits(),
        ..wgpu::DeviceDescriptor::default()
    }))
    .map_err(|e| RenderError::Device(e.to_string()))?;
    Ok((adapter, device, queue))
}

impl OffscreenRenderer {
    /// A renderer into `Rgba8Unorm` textures (the format kittest and egui's offscreen use).
    pub fn new() -> Result<Self, RenderError> {
        Self::with_format(wgpu::TextureFormat::Rgba8Unorm)
    }

    /// A renderer into textures of `format` (one of `Rgba8Unorm`, `Bgra8Unorm` and their sRGB
    /// variants; images are returned as RGBA either way).
    pub fn with_format(format: wgpu::TextureFormat) -> Result<Self, RenderError> {
        use wgpu::TextureFormat as F;
        if !matches!(
            format,
            F::Rgba8Unorm | F::Bgra8Unorm | F::Rgba8UnormSrgb | F::Bgra8UnormSrgb
        ) {
            return Err(RenderError::Unsupported(format!("{format:?}")));
        }
        let (adapter, device, queue) = open_device(true)?;
        let renderer = Renderer::new(&device, RenderTarget::new(format));
        Ok(OffscreenRenderer {
            device,
            queue,
            renderer,
            adapter_info: adapter.get_info(),
        })
    }

    /// The adapter in use (backend, name, CPU or GPU).
    pub fn adapter_info(&self) -> &wgpu::AdapterInfo {
        &self.adapter_info
    }

    /// The device (for callers that want to build their own renderers on it).
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// Renders `scene` seen by `camera` into a `width × height` image (physical pixels) over
    /// `background`. Returned pixels are straight-alpha sRGB RGBA8 (un-premultiplied where the
    /// background is not opaque).
    pub fn render(
        &mut self,
        scene: &Scene,
        camera: &Camera,
        width: u32,
        height: u32,
        background: Rgba,
    ) -> Result<RgbaImage, RenderError> {
        self.renderer.upload(&self.device, &self.queue, scene);
        self.render_uploaded(camera, width, height, background)
    }

    /// Renders the scene uploaded last with another camera (no rebuild of the buffers).
    pub fn render_uploaded(
        &mut self,
        camera: &Camera,
        width: u32,
        height: u32,
        background: Rgba,
    ) -> Result<RgbaImage, RenderError> {
        let max = self.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::Size { width, height, max });
        }
        let format = self.renderer.target().format;
        let texture = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("conica offscreen"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        self.renderer
            .set_camera(&self.queue, camera, Viewport::full(width, height));
        let bg = background.sanitized();
        let enc = |v: f32| -> f64 {
            if format.is_srgb() {
                srgb_to_linear(f64::from(v))
            } else {
                f64::from(v)
            }
        };
        let a = f64::from(bg.a);
        let clear = wgpu::Color {
            r: enc(bg.r) * a,
            g: enc(bg.g) * a,
            b: enc(bg.b) * a,
            a,
        };
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("conica offscreen"),
            });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("conica offscreen"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    resolve_target: None,
                    depth_slice: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(clear),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                ..wgpu::RenderPassDescriptor::default()
            });
            self.renderer.draw(&mut pass);
        }
        let row = width as usize * 4;
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT as usize;
        let padded = row.div_ceil(align) * align;
        let readback = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("conica readback"),
            size: (padded * height as usize) as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded as u32),
                    rows_per_image: None,
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        let index = self.queue.submit(Some(encoder.finish()));
        let slice = readback.slice(..);
        let (tx, rx) = mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(index),
                timeout: Some(WAIT),
            })
            .map_err(|e| RenderError::Gpu(e.to_string()))?;
        rx.recv_timeout(WAIT)
            .map_err(|e| RenderError::Gpu(e.to_string()))?
            .map_err(|e| RenderError::Gpu(e.to_string()))?;
        let mut pixels = Vec::with_capacity(row * height as usize);
        {
            let mapped = slice
                .get_mapped_range()
                .map_err(|e| RenderError::Gpu(e.to_string()))?;
            for r in mapped.chunks_exact(padded) {
                pixels.extend_from_slice(&r[..row]);
            }
        }
        readback.unmap();
        let bgra = matches!(
            format,
            wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
        );
        for px in pixels.chunks_exact_mut(4) {
            if bgra {
                px.swap(0, 2);
            }
            // Un-premultiply (exact for opaque pixels; on sRGB targets premultiplication was
            // done in linear light, so translucent pixels are approximate).
            let a = px[3];
            if a != 255 && a != 0 {
                for c in &mut px[..3] {
                    *c = ((f32::from(*c) * 255.0 / f32::from(a)).round()).min(255.0) as u8;
                }
            }
        }
        RgbaImage::from_raw(width, height, pixels)
            .ok_or_else(|| RenderError::Gpu("readback size mismatch".into()))
    }

    /// A camera that frames the scene's content in a `width × height` image with `margin` px
    /// free around it (the default camera for an empty scene).
    pub fn fit_camera(scene: &Scene, width: u32, height: u32, margin: f64) -> Camera {
        match scene.bounds() {
            Some((lo, hi)) => Camera::fit(
                lo,
                hi,
                DVec2::new(f64::from(width), f64::from(height)),
                margin,
            ),
            None => Camera::default(),
        }
    }
}

fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

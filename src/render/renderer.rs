//! The long-lived renderer: pipelines built once for one target (format, sample count, depth
//! format), GPU buffers that an upload fills when the scene changes, a per-frame camera
//! uniform, and `draw`, which only records draw calls into a render pass.

use std::num::NonZeroU64;

use wgpu::util::DeviceExt;

use super::camera::{Camera, Viewport};
use super::gpu::{
    GpuCamera, GpuFillVertex, GpuGrid, GpuMarker, GpuPoint, GpuStrokeStyle, STYLES_PER_CHUNK,
    SceneData, StrokeBatch,
};
use super::scene::{Grid, Scene};

/// The WGSL sources (each with the shared prelude `common.wgsl` prepended), by name.
pub const SHADERS: [(&str, &str); 4] = [
    ("stroke.wgsl", include_str!("stroke.wgsl")),
    ("marker.wgsl", include_str!("marker.wgsl")),
    ("fill.wgsl", include_str!("fill.wgsl")),
    ("grid.wgsl", include_str!("grid.wgsl")),
];

/// The shared prelude of every shader.
pub const COMMON_WGSL: &str = include_str!("common.wgsl");

/// A shader's full source: the prelude followed by the file.
pub fn shader_source(body: &str) -> String {
    let mut s = String::with_capacity(COMMON_WGSL.len() + body.len() + 1);
    s.push_str(COMMON_WGSL);
    s.push('\n');
    s.push_str(body);
    s
}

/// What the pipelines render into.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderTarget {
    /// Colour format (`render_state.target_format` for the window).
    pub format: wgpu::TextureFormat,
    /// MSAA sample count of the render pass (1 = none; our strokes are analytically
    /// anti-aliased and need none).
    pub sample_count: u32,
    /// Depth/stencil format of the pass, if it has one (our pipelines neither test nor write).
    pub depth_format: Option<wgpu::TextureFormat>,
}

impl RenderTarget {
    /// A single-sampled target without depth.
    pub fn new(format: wgpu::TextureFormat) -> Self {
        RenderTarget {
            format,
            sample_count: 1,
            depth_format: None,
        }
    }
}

struct Pipelines {
    stroke: wgpu::RenderPipeline,
    marker: wgpu::RenderPipeline,
    fill: wgpu::RenderPipeline,
    grid: wgpu::RenderPipeline,
}

/// A buffer that grows (×2, up to the device's limit) and is otherwise rewritten in place.
#[derive(Debug)]
struct GrowBuffer {
    buffer: Option<wgpu::Buffer>,
    usage: wgpu::BufferUsages,
    label: &'static str,
}

impl GrowBuffer {
    fn new(label: &'static str, usage: wgpu::BufferUsages) -> Self {
        GrowBuffer {
            buffer: None,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            label,
        }
    }

    /// Writes `bytes` (at most `max_size`, a multiple of 4: [`SceneData::fit_limits`] saw to it);
    /// returns whether the buffer was recreated.
    fn write(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        bytes: &[u8],
        max_size: u64,
    ) -> bool {
        if bytes.is_empty() {
            return false;
        }
        let len = bytes.len() as u64;
        match &self.buffer {
            Some(b) if b.size() >= len => {
                queue.write_buffer(b, 0, bytes);
                false
            }
            _ => {
                let size = len
                    .checked_next_power_of_two()
                    .unwrap_or(len)
                    .min(max_size & !(wgpu::COPY_BUFFER_ALIGNMENT - 1))
                    .max(len.min(256))
                    .max(len);
                let b = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(self.label),
                    size,
                    usage: self.usage,
                    mapped_at_creation: false,
                });
                queue.write_buffer(&b, 0, bytes);
                self.buffer = Some(b);
                true
            }
        }
    }
}

/// What the last [`Renderer::upload`] did besides uploading.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct UploadReport {
    /// The scene did not fit the device's buffer limits and was cut (what is drawn is a prefix
    /// of it: the canvas says so).
    pub truncated: bool,
    /// The device refused the upload (out of memory, validation): the message; nothing of that
    /// scene is drawn.
    pub error: Option<String>,
    /// Stroke vertices and markers uploaded (what is drawn).
    pub counts: (usize, usize),
}

/// Renders [`Scene`]s into one kind of target. Create it once (at app start, or per offscreen
/// renderer); call [`Renderer::upload`] when the scene changes, [`Renderer::set_camera`] every
/// frame, and [`Renderer::draw`] inside a render pass on that target.
#[derive(Debug)]
pub struct Renderer {
    target: RenderTarget,
    pipelines: Pipelines,
    camera_buf: wgpu::Buffer,
    grid_buf: wgpu::Buffer,
    frame_bg: wgpu::BindGroup,
    style_layout: wgpu::BindGroupLayout,
    style_bg: Option<wgpu::BindGroup>,
    points: GrowBuffer,
    styles: GrowBuffer,
    markers: GrowBuffer,
    fill: GrowBuffer,
    point_count: u32,
    batches: Vec<StrokeBatch>,
    marker_count: u32,
    fill_count: u32,
    grid: Option<Grid>,
    origin: glam::DVec2,
    report: UploadReport,
}

impl std::fmt::Debug for Pipelines {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Pipelines")
    }
}

const fn point_attrs(slot: u32) -> [wgpu::VertexAttribute; 3] {
    [
        wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32x4,
            offset: 0,
            shader_location: 3 * slot,
        },
        wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32,
            offset: 16,
            shader_location: 3 * slot + 1,
        },
        wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Uint32,
            offset: 20,
            shader_location: 3 * slot + 2,
        },
    ]
}

const POINT_ATTRS: [[wgpu::VertexAttribute; 3]; 4] = [
    point_attrs(0),
    point_attrs(1),
    point_attrs(2),
    point_attrs(3),
];

const MARKER_ATTRS: [wgpu::VertexAttribute; 7] = wgpu::vertex_attr_array![
    0 => Float32x4, 1 => Float32, 2 => Float32, 3 => Float32, 4 => Uint32, 5 => Uint32, 6 => Uint32
];

const FILL_ATTRS: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x4, 1 => Uint32];

const STYLE_CHUNK_BYTES: u64 = (STYLES_PER_CHUNK * std::mem::size_of::<GpuStrokeStyle>()) as u64;

fn uniform_entry(
    binding: u32,
    visibility: wgpu::ShaderStages,
    dynamic: bool,
    size: u64,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: dynamic,
            min_binding_size: NonZeroU64::new(size),
        },
        count: None,
    }
}

impl Renderer {
    /// Builds the pipelines and uniforms for `target`.
    pub fn new(device: &wgpu::Device, target: RenderTarget) -> Self {
        let vf = wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT;
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("conica frame"),
            entries: &[
                uniform_entry(0, vf, false, std::mem::size_of::<GpuCamera>() as u64),
                uniform_entry(1, vf, false, std::mem::size_of::<GpuGrid>() as u64),
            ],
        });
        let style_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("conica stroke styles"),
            entries: &[uniform_entry(0, vf, true, STYLE_CHUNK_BYTES)],
        });
        let camera_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("conica camera"),
            contents: bytemuck::bytes_of(&GpuCamera::new(
                &Camera::default(),
                Viewport::full(1, 1),
                target.format.is_srgb(),
            )),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let grid_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("conica grid"),
            contents: bytemuck::bytes_of(&GpuGrid::new(
                None,
                &Camera::default(),
                Viewport::full(1, 1),
            )),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let frame_bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("conica frame"),
            layout: &frame_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: camera_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: grid_buf.as_entire_binding(),
                },
            ],
        });
        let frame_only = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("conica frame only"),
            bind_group_layouts: &[Some(&frame_layout)],
            immediate_size: 0,
        });
        let with_styles = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("conica strokes"),
            bind_group_layouts: &[Some(&frame_layout), Some(&style_layout)],
            immediate_size: 0,
        });
        let module = |name: &str, body: &str| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(name),
                source: wgpu::ShaderSource::Wgsl(shader_source(body).into()),
            })
        };
        let stroke_mod = module("stroke.wgsl", SHADERS[0].1);
        let marker_mod = module("marker.wgsl", SHADERS[1].1);
        let fill_mod = module("fill.wgsl", SHADERS[2].1);
        let grid_mod = module("grid.wgsl", SHADERS[3].1);

        let point_layouts: Vec<Option<wgpu::VertexBufferLayout<'_>>> = POINT_ATTRS
            .iter()
            .map(|attrs| {
                Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<GpuPoint>() as u64,
                    step_mode: wgpu::VertexStepMode::Instance,
                    attributes: attrs,
                })
            })
            .collect();
        let marker_layout = [Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<GpuMarker>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &MARKER_ATTRS,
        })];
        let fill_layout = [Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<GpuFillVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &FILL_ATTRS,
        })];

        let colour_target = [Some(wgpu::ColorTargetState {
            format: target.format,
            blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
            write_mask: wgpu::ColorWrites::ALL,
        })];
        let depth_stencil = target.depth_format.map(|format| wgpu::DepthStencilState {
            format,
            depth_write_enabled: Some(false),
            depth_compare: Some(wgpu::CompareFunction::Always),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        });
        let pipeline = |label: &str,
                        layout: &wgpu::PipelineLayout,
                        module: &wgpu::ShaderModule,
                        buffers: &[Option<wgpu::VertexBufferLayout<'_>>]| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some("vs_main"),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    cull_mode: None,
                    ..wgpu::PrimitiveState::default()
                },
                depth_stencil: depth_stencil.clone(),
                multisample: wgpu::MultisampleState {
                    count: target.sample_count.max(1),
                    mask: !0,
                    alpha_to_coverage_enabled: false,
                },
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some("fs_main"),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    targets: &colour_target,
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let pipelines = Pipelines {
            stroke: pipeline("conica stroke", &with_styles, &stroke_mod, &point_layouts),
            marker: pipeline("conica marker", &frame_only, &marker_mod, &marker_layout),
            fill: pipeline("conica fill", &frame_only, &fill_mod, &fill_layout),
            grid: pipeline("conica grid", &frame_only, &grid_mod, &[]),
        };
        Renderer {
            target,
            pipelines,
            camera_buf,
            grid_buf,
            frame_bg,
            style_layout,
            style_bg: None,
            points: GrowBuffer::new("conica points", wgpu::BufferUsages::VERTEX),
            styles: GrowBuffer::new("conica styles", wgpu::BufferUsages::UNIFORM),
            markers: GrowBuffer::new("conica markers", wgpu::BufferUsages::VERTEX),
            fill: GrowBuffer::new("conica fill", wgpu::BufferUsages::VERTEX),
            point_count: 0,
            batches: Vec::new(),
            marker_count: 0,
            fill_count: 0,
            grid: None,
            origin: glam::DVec2::ZERO,
            report: UploadReport::default(),
        }
    }

    /// The target these pipelines were built for.
    pub fn target(&self) -> RenderTarget {
        self.target
    }

    /// Builds and uploads a scene (replaces the previous one). Never panics: a scene larger
    /// than the device's buffers is cut to fit, and an error the device reports (out of memory,
    /// validation) leaves nothing of that scene drawn; [`Renderer::report`] tells which.
    pub fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene) {
        let data = SceneData::build(scene);
        self.upload_data(device, queue, &data);
    }

    /// What the last upload did (cut to the device's limits, or refused).
    pub fn report(&self) -> &UploadReport {
        &self.report
    }

    /// Uploads prebuilt scene data (cut first to `device.limits()`, see
    /// [`SceneData::fit_limits`]), reusing buffers that are large enough.
    pub fn upload_data(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, data: &SceneData) {
        let max = device.limits().max_buffer_size;
        let cut;
        let (data, truncated) = if data.fits(max) {
            (data, false)
        } else {
            let mut d = data.clone();
            d.fit_limits(max);
            cut = d;
            (&cut, true)
        };
        let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
        self.write_buffers(device, queue, data, max);
        let errors = [
            pollster::block_on(validation.pop()),
            pollster::block_on(oom.pop()),
        ];
        let error = errors.into_iter().flatten().next().map(|e| e.to_string());
        if error.is_some() {
            // Buffers of a failed upload may be invalid: drop them, draw nothing until the next
            // upload succeeds.
            for b in [
                &mut self.points,
                &mut self.styles,
                &mut self.markers,
                &mut self.fill,
            ] {
                b.buffer = None;
            }
            self.style_bg = None;
            self.point_count = 0;
            self.batches.clear();
            self.marker_count = 0;
            self.fill_count = 0;
        }
        let counts = if error.is_some() {
            (0, 0)
        } else {
            (data.points.len(), data.markers.len())
        };
        self.report = UploadReport {
            truncated,
            error,
            counts,
        };
    }

    fn write_buffers(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        data: &SceneData,
        max: u64,
    ) {
        self.points
            .write(device, queue, bytemuck::cast_slice(&data.points), max);
        if self
            .styles
            .write(device, queue, bytemuck::cast_slice(&data.styles), max)
            || self.style_bg.is_none()
        {
            self.style_bg = self.styles.buffer.as_ref().map(|buffer| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("conica stroke styles"),
                    layout: &self.style_layout,
                    entries: &[wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                            buffer,
                            offset: 0,
                            size: NonZeroU64::new(STYLE_CHUNK_BYTES),
                        }),
                    }],
                })
            });
        }
        self.markers
            .write(device, queue, bytemuck::cast_slice(&data.markers), max);
        self.fill
            .write(device, queue, bytemuck::cast_slice(&data.fill), max);
        self.point_count = data.points.len() as u32;
        self.batches = data.batches.clone();
        self.marker_count = data.markers.len() as u32;
        self.fill_count = data.fill.len() as u32;
        self.grid = data.grid.clone();
        self.origin = data.origin;
    }

    /// Writes the camera (and the grid, whose spacing follows the zoom) for the next draw.
    pub fn set_camera(&self, queue: &wgpu::Queue, camera: &Camera, viewport: Viewport) {
        // Positions were uploaded relative to the scene's origin: so is the centre (in f64).
        let relative = Camera {
            centre: camera.centre - self.origin,
            ..*camera
        };
        let cam = GpuCamera::new(&relative, viewport, self.target.format.is_srgb());
        queue.write_buffer(&self.camera_buf, 0, bytemuck::bytes_of(&cam));
        let grid = GpuGrid::new(self.grid.as_ref(), camera, viewport);
        queue.write_buffer(&self.grid_buf, 0, bytemuck::bytes_of(&grid));
    }

    /// Records the draws (grid, fills, strokes, markers) into `pass`. Draws nothing for parts
    /// never uploaded; never panics.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_bind_group(0, &self.frame_bg, &[]);
        if self.grid.is_some() {
            pass.set_pipeline(&self.pipelines.grid);
            pass.draw(0..3, 0..1);
        }
        if let (Some(buf), true) = (&self.fill.buffer, self.fill_count > 0) {
            pass.set_pipeline(&self.pipelines.fill);
            pass.set_vertex_buffer(0, buf.slice(..));
            pass.draw(0..self.fill_count, 0..1);
        }
        if let (Some(buf), Some(bg)) = (&self.points.buffer, &self.style_bg) {
            pass.set_pipeline(&self.pipelines.stroke);
            let stride = std::mem::size_of::<GpuPoint>() as u64;
            for batch in &self.batches {
                if batch.instance_count == 0
                    || u64::from(batch.first_instance) + u64::from(batch.instance_count) + 3
                        > u64::from(self.point_count)
                {
                    continue;
                }
                let offset = u64::from(batch.chunk) * STYLE_CHUNK_BYTES;
                let Ok(offset) = u32::try_from(offset) else {
                    continue;
                };
                pass.set_bind_group(1, bg, &[offset]);
                for slot in 0..4u32 {
                    let start = (u64::from(batch.first_instance) + u64::from(slot)) * stride;
                    let end = start + u64::from(batch.instance_count) * stride;
                    pass.set_vertex_buffer(slot, buf.slice(start..end));
                }
                pass.draw(0..6, 0..batch.instance_count);
            }
        }
        if let (Some(buf), true) = (&self.markers.buffer, self.marker_count > 0) {
            pass.set_pipeline(&self.pipelines.marker);
            pass.set_vertex_buffer(0, buf.slice(..));
            pass.draw(0..6, 0..self.marker_count);
        }
    }
}

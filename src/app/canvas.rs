//! The bridge from egui to the GPU canvas: an `egui_wgpu::CallbackTrait` whose `prepare` uploads
//! the scene (only when its revision changed) and the camera, and whose `paint` only draws.
//!
//! The long-lived [`Renderer`] (pipelines for the window's `render_state.target_format`) lives
//! in egui-wgpu's callback resources; [`install`] puts it there once at app start. One canvas
//! per frame (the camera uniform is shared).

use std::sync::{Arc, Mutex};

use egui_wgpu::{CallbackResources, CallbackTrait, RenderState, ScreenDescriptor};

use crate::render::{Camera, RenderTarget, Renderer, Scene, UploadReport, Viewport};

/// What the callback resources hold: the renderer and the revision of the scene it has.
#[derive(Debug)]
pub struct CanvasResources {
    /// The renderer built for the window's target.
    pub renderer: Renderer,
    /// Revision of the uploaded scene (`None` before the first upload).
    pub uploaded_revision: Option<u64>,
    /// Where uploads report.
    pub status: GpuStatus,
}

/// What the GPU side reports to the app (shared with the paint callback and wgpu's error
/// handler): the last upload's report and the device errors nobody else caught, which the app
/// shows instead of aborting (wgpu's default handler panics).
#[derive(Debug, Clone, Default)]
pub struct GpuStatus(Arc<Mutex<GpuStatusInner>>);

/// The contents of a [`GpuStatus`].
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct GpuStatusInner {
    /// The last upload's report.
    pub upload: UploadReport,
    /// The revision that report is about.
    pub revision: Option<u64>,
    /// Device errors not yet shown (oldest first, at most 16 kept).
    pub errors: Vec<String>,
    /// Device errors seen in all.
    pub error_count: u64,
}

impl GpuStatus {
    /// A copy of the current status.
    pub fn get(&self) -> GpuStatusInner {
        self.0.lock().map(|g| g.clone()).unwrap_or_default()
    }

    /// Takes the errors not yet shown.
    pub fn take_errors(&self) -> Vec<String> {
        self.0
            .lock()
            .map(|mut g| std::mem::take(&mut g.errors))
            .unwrap_or_default()
    }

    /// Records a device error.
    pub fn push_error(&self, e: String) {
        if let Ok(mut g) = self.0.lock() {
            g.error_count += 1;
            if g.errors.len() < 16 {
                g.errors.push(e);
            }
        }
    }

    fn set_upload(&self, revision: u64, r: &UploadReport) {
        if let Ok(mut g) = self.0.lock() {
            g.upload = r.clone();
            g.revision = Some(revision);
        }
    }
}

/// Builds the canvas renderer for the window's colour format (single-sampled, no depth: eframe's
/// default), stores it in the egui renderer's callback resources and routes the device's
/// uncaptured errors to the returned status (they are shown, not fatal). Call once at app start.
pub fn install(render_state: &RenderState) -> GpuStatus {
    install_with(render_state, RenderTarget::new(render_state.target_format))
}

/// As [`install`], for a pass with MSAA or a depth buffer (match eframe's `NativeOptions`).
pub fn install_with(render_state: &RenderState, target: RenderTarget) -> GpuStatus {
    let status = GpuStatus::default();
    let sink = status.clone();
    render_state
        .device
        .on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            eprintln!("GPU error (the canvas goes on): {e}");
            sink.push_error(e.to_string());
        }));
    let renderer = Renderer::new(&render_state.device, target);
    render_state
        .renderer
        .write()
        .callback_resources
        .insert(CanvasResources {
            renderer,
            uploaded_revision: None,
            status: status.clone(),
        });
    status
}

/// One frame's canvas: the scene (shared, re-uploaded only when `revision` changes), the camera
/// and the canvas rectangle (egui points).
#[derive(Clone, Debug)]
pub struct CanvasCallback {
    /// The scene to draw.
    pub scene: Arc<Scene>,
    /// Bumped by the app whenever `scene` changes.
    pub revision: u64,
    /// Pan and zoom (its `pixels_per_point` is replaced by the screen's).
    pub camera: Camera,
    /// The canvas rectangle in points (the paint callback's rect).
    pub rect: egui::Rect,
}

impl CanvasCallback {
    /// The paint callback shape for `ui.painter().add(...)`.
    pub fn into_shape(self) -> egui::Shape {
        let rect = self.rect;
        egui::Shape::Callback(egui_wgpu::Callback::new_paint_callback(rect, self))
    }

    /// The viewport egui sets for this callback (rounded and clamped to the screen exactly as
    /// egui-wgpu does), in physical pixels.
    pub fn viewport(&self, screen: &ScreenDescriptor) -> Viewport {
        let v = egui::epaint::ViewportInPixels::from_points(
            &self.rect,
            screen.pixels_per_point,
            screen.size_in_pixels,
        );
        Viewport {
            origin: [v.left_px as f32, v.top_px as f32],
            size: [v.width_px.max(1) as f32, v.height_px.max(1) as f32],
        }
    }
}

impl CallbackTrait for CanvasCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        screen_descriptor: &ScreenDescriptor,
        _egui_encoder: &mut wgpu::CommandEncoder,
        callback_resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(res) = callback_resources.get_mut::<CanvasResources>() else {
            return Vec::new();
        };
        if res.uploaded_revision != Some(self.revision) {
            let t0 = std::time::Instant::now();
            res.renderer.upload(device, queue, &self.scene);
            res.uploaded_revision = Some(self.revision);
            res.status.set_upload(self.revision, res.renderer.report());
            if std::env::var_os("CONICA_FRAME_LOG").is_some() {
                eprintln!(
                    "upload revision {} {:.3} ms",
                    self.revision,
                    t0.elapsed().as_secs_f64() * 1e3
                );
            }
        }
        let mut camera = self.camera;
        camera.pixels_per_point = screen_descriptor.pixels_per_point;
        res.renderer
            .set_camera(queue, &camera, self.viewport(screen_descriptor));
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::epaint::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        callback_resources: &CallbackResources,
    ) {
        if let Some(res) = callback_resources.get::<CanvasResources>() {
            res.renderer.draw(render_pass);
        }
    }
}

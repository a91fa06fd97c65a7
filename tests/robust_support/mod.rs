//! Shared by the robustness tests (`editor_robust`, `editor_fuzz`): the kittest harness on the
//! wgpu renderer (software adapter; fails loudly without one), documents with every curve kind,
//! and the checks made after every event.
#![allow(dead_code)]

use conica::app::document::{CurveItem, Document};
use conica::app::editor::EditorApp;
use conica::geom::bspline::QuadraticBSpline;
use conica::geom::conic_path::ConicPath;
use conica::geom::conic_spline::{Tolerance, optimal_conic_spline};
use conica::geom::formula::FormulaCurve;
use conica::geom::path::Path;
use conica::geom::{AnyCurve, Bezier};
use conica::render::SceneData;
use egui::{Event, Modifiers, PointerButton, Pos2};
use egui_kittest::Harness;
use glam::DVec2;

/// A harness with the editor on the wgpu renderer, and the device (for its limits).
pub struct Rig {
    /// The harness.
    pub h: Harness<'static, EditorApp>,
    /// The device the canvas renders with.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
}

/// The editor on `app` in a `w × h` window, the canvas renderer installed.
pub fn rig(app: EditorApp, w: f32, h: f32) -> Rig {
    let render_state = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    let device = render_state.device.clone();
    let queue = render_state.queue.clone();
    let mut app = app;
    app.install_renderer(&render_state);
    let renderer = egui_kittest::wgpu::WgpuTestRenderer::from_render_state(render_state);
    let mut h = Harness::builder()
        .with_size(egui::vec2(w, h))
        .with_pixels_per_point(1.0)
        .with_max_steps(60)
        .renderer(renderer)
        .build_ui_state(|ui, app: &mut EditorApp| app.show(ui), app);
    h.run_steps(3);
    Rig { h, device, queue }
}

impl Rig {
    /// Renders a frame through the wgpu renderer. kittest waits at most 10 s for the GPU; on the
    /// software rasteriser of a loaded 2-core machine a frame can take longer (it passed alone
    /// where it timed out under a load of 14–20), and so can the next one, so drawing it again
    /// does not help. After such a timeout this waits for the work in flight (at most
    /// [`GPU_PATIENCE`]): once the GPU has finished the frame, it was drawn (only kittest's
    /// read-back of the image was given up, and the callers do not look at it). Any other
    /// error, or a GPU that does not finish in that time (a real hang), is returned.
    ///
    /// Frames of the tests of one binary are drawn one at a time ([`RENDER_LOCK`]): with two
    /// test threads, each with its own device on the software rasteriser, both renders timed
    /// out together whenever they met.
    pub fn render(&mut self) -> Result<(), String> {
        let _one_at_a_time = RENDER_LOCK
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        match self.h.render() {
            Ok(_) => Ok(()),
            Err(e) if e.contains("PollError") => {
                let t = std::time::Instant::now();
                self.device
                    .poll(wgpu::PollType::Wait {
                        submission_index: None,
                        timeout: Some(GPU_PATIENCE),
                    })
                    .map_err(|w| {
                        format!("{e}; then the GPU did not finish in {GPU_PATIENCE:?}: {w}")
                    })?;
                eprintln!(
                    "render: kittest's GPU wait timed out; the frame finished {:.1} s later",
                    t.elapsed().as_secs_f64()
                );
                Ok(())
            }
            Err(e) => Err(e),
        }
    }
}

/// Held while [`Rig::render`] draws a frame.
static RENDER_LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// How long [`Rig::render`] waits for the GPU after kittest's own wait timed out.
pub const GPU_PATIENCE: std::time::Duration = std::time::Duration::from_secs(180);

/// A curve item.
pub fn item(name: &str, curve: AnyCurve) -> CurveItem {
    CurveItem {
        name: name.into(),
        visible: true,
        nodes: Vec::new(),
        curve,
    }
}

/// A Bézier from points.
pub fn bezier(pts: &[(f64, f64)]) -> AnyCurve {
    Bezier::new(pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect())
        .expect("bezier")
        .into()
}

/// A formula curve.
pub fn formula(f: &str, range: &str) -> AnyCurve {
    FormulaCurve::parse(f, range).expect("formula").into()
}

/// One curve of each kind, side by side within about [−10, 40] × [−10, 12]: a cubic Bézier,
/// a pen path (two cubics meeting at a corner), a quadratic B-spline (a wavy stroke's polygon),
/// the spiral formula and a conic spline (the optimal conic spline of an ellipse arc).
pub fn every_kind() -> Document {
    let mut doc = Document::default();
    doc.curves.push(item(
        "bezier",
        bezier(&[(0.0, 0.0), (2.0, 6.0), (6.0, -4.0), (8.0, 2.0)]),
    ));
    let segs = vec![
        Bezier::new(vec![
            DVec2::new(10.0, 0.0),
            DVec2::new(11.0, 4.0),
            DVec2::new(13.0, 4.0),
            DVec2::new(14.0, 0.0),
        ])
        .expect("cubic"),
        Bezier::new(vec![
            DVec2::new(14.0, 0.0),
            DVec2::new(15.0, -2.0),
            DVec2::new(17.0, -3.0),
            DVec2::new(18.0, 1.0),
        ])
        .expect("cubic"),
    ];
    doc.curves.push(item(
        "path",
        Path::from_beziers(segs, false).expect("path").into(),
    ));
    let ctrl: Vec<DVec2> = (0..=14)
        .map(|i| {
            let x = 20.0 + i as f64 * 0.8;
            DVec2::new(x, 2.0 * (0.7 * i as f64).sin())
        })
        .collect();
    doc.curves.push(item(
        "bspline",
        QuadraticBSpline::new(ctrl).expect("bspline").into(),
    ));
    doc.curves.push(item(
        "spiral",
        formula("t*cos(t)/3 + 5; t*sin(t)/3 - 6", "0, 6*pi"),
    ));
    let ell = formula("30 + 6*cos(t); 6 + 3*sin(t)", "0.2, 2.8");
    let sp = optimal_conic_spline(&ell, Tolerance::Absolute(1e-3)).expect("conic spline");
    doc.curves.push(item(
        "conic",
        ConicPath::from_spline(&sp).expect("conic path").into(),
    ));
    doc
}

/// A primary button event.
pub fn press(h: &mut Harness<'static, EditorApp>, p: Pos2, pressed: bool) {
    h.event(Event::PointerButton {
        pos: p,
        button: PointerButton::Primary,
        pressed,
        modifiers: Modifiers::NONE,
    });
}

/// One wheel notch (`lines` > 0 zooms in) at the pointer's position.
pub fn wheel(h: &mut Harness<'static, EditorApp>, lines: f32) {
    h.event(Event::MouseWheel {
        unit: egui::MouseWheelUnit::Line,
        delta: egui::vec2(0.0, lines),
        phase: egui::TouchPhase::Move,
        modifiers: Modifiers::NONE,
        source: egui::MouseWheelSource::Wheel,
    });
}

/// The checks made after every event: no NaN or infinity in the document, the scene within
/// the device's buffer limits and the vertex budget, and (when the canvas rendered) an upload
/// that neither failed nor was cut. Returns the failure, if any.
pub fn check_state(app: &EditorApp, limits: &wgpu::Limits) -> Result<(), String> {
    for (i, it) in app.doc().curves.iter().enumerate() {
        if let Some(p) = it.curve.control_points().iter().find(|p| !p.is_finite()) {
            return Err(format!("curve {i} has a non-finite control point {p}"));
        }
        if let AnyCurve::Formula { formula } = &it.curve {
            let (a, b) = conica::geom::ParamCurve::domain(formula);
            if !(a.is_finite() && b.is_finite()) {
                return Err(format!("curve {i} has a non-finite range"));
            }
        }
    }
    if !(app.view.zoom().is_finite() && app.view.zoom() > 0.0 && app.view.centre().is_finite()) {
        return Err(format!(
            "view {} at zoom {}",
            app.view.centre(),
            app.view.zoom()
        ));
    }
    let data = SceneData::build(app.scene());
    if !data.fits(limits.max_buffer_size) {
        return Err(format!(
            "scene buffers {:?} exceed the device's {} bytes",
            data.byte_sizes(),
            limits.max_buffer_size
        ));
    }
    let budget = conica::app::editor::derived::VIEW_POINT_BUDGET
        + conica::app::editor::derived::COARSE_MAX_POINTS * app.doc().curves.len().max(1);
    if data.points.len() > 4 * budget {
        return Err(format!("{} stroke points in the scene", data.points.len()));
    }
    if let Some(g) = &app.gpu_status {
        let st = g.get();
        if let Some(e) = st.upload.error {
            return Err(format!("the GPU refused the scene: {e}"));
        }
        if st.error_count > 0 {
            return Err(format!("{} uncaptured GPU error(s)", st.error_count));
        }
    }
    Ok(())
}

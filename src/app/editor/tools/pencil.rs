//! The pencil (issue 7): press, drag, release records the pointer's path at full input
//! resolution with time stamps; the stroke becomes a curve through `geom::stroke::fit_stroke`
//! (smoothing spline with corners) and the chosen output: the curvature-continuous quadratic
//! B-spline with affine arc length control polygons (`stroke_bspline`; a stroke without corners
//! becomes the document's B-spline curve kind, one with corners a path of its runs' quadratic
//! Bézier spans), the optimal parabolic spline within the
//! accuracy (`geom::conic_spline`, its arcs exact quadratic Béziers), the optimal conic spline
//! (the document's conic curve kind, `geom::conic_path`) or the cubic path. The stroke samples are
//! kept, so "Re-fit" rebuilds the last pencil curve with other tolerances (one undo step each).
//!
//! A finished stroke is fitted on a background thread (the window keeps drawing; the options
//! panel shows a spinner); its curve is added, as one undo step, when the fit is done, in
//! drawing order. Re-fit runs on a background thread too; its result replaces the curve only
//! if the curve is still the one made from the stroke when the fit ends.
//!
//! Tolerances are in screen pixels at the zoom of the stroke.

use glam::DVec2;

use super::{Edit, ToolCx};
use crate::app::editor::commands::{Command, EditKind};
use crate::geom::aal::AalParams;
use crate::geom::bspline::QuadraticBSpline;
use crate::geom::conic_path::{ConicPath, ConicPiece};
use crate::geom::conic_spline::ArcType;
use crate::geom::path::Path;
use crate::geom::stroke::{
    StrokeOptions, StrokeOutput, StrokeOutputKind, StrokeSample, fit_stroke, stroke_output,
};
use crate::geom::{AnyCurve, Bezier, GeomError, ParamCurve};

/// What the pencil produces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum PencilOutput {
    /// G2 quadratic B-spline (AAL control polygon per inflection-free piece).
    #[default]
    QuadraticBSpline,
    /// The smoothing spline's cubic path.
    CubicPath,
    /// The optimal parabolic spline within the accuracy (Ghosh–Petitjean–Vegter): parabolic
    /// arcs are quadratic Béziers, so the path is exact.
    ParabolicSpline,
    /// The optimal conic spline within the accuracy (Ghosh–Petitjean–Vegter), kept as the
    /// document's conic curve kind (arcs in pencil form, exact).
    ConicSpline,
}

/// The pencil's options (pixels).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PencilOptions {
    /// The output kind.
    pub output: PencilOutput,
    /// Smoothing tolerance (residual RMS) in screen pixels.
    pub smoothing_px: f64,
    /// Accuracy of the B-spline against the smooth curve in screen pixels.
    pub accuracy_px: f64,
}

impl Default for PencilOptions {
    fn default() -> Self {
        PencilOptions {
            output: PencilOutput::QuadraticBSpline,
            smoothing_px: 1.5,
            accuracy_px: 1.0,
        }
    }
}

/// A finished stroke and what became of it.
#[derive(Debug, Clone, PartialEq)]
pub struct KeptStroke {
    /// The samples (document units).
    pub samples: Vec<StrokeSample>,
    /// Points per document unit when it was drawn (tolerances are converted with it).
    pub zoom: f64,
    /// The curve made from it (its index when made; re-fit checks it is still that curve).
    pub curve: usize,
    /// That curve, to recognise it.
    pub made: AnyCurve,
    /// Control points of the result (on- and off-curve).
    pub control_points: usize,
}

/// The pencil's state.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PencilTool {
    /// Options.
    pub options: PencilOptions,
    /// The stroke being drawn.
    pub stroke: Vec<StrokeSample>,
    drawing: bool,
    /// The last stroke turned into a curve.
    pub kept: Option<KeptStroke>,
    /// The last fit error.
    pub error: Option<String>,
    /// The live preview: the smooth curve of the stroke so far, flattened, and the sample count
    /// it was computed for.
    live: Option<(usize, Vec<DVec2>)>,
    /// Finished strokes being turned into curves on background threads, oldest first (their
    /// curves are added in drawing order).
    jobs: std::collections::VecDeque<PencilJob>,
}

/// The result of a background pencil fit.
type FitResult = Result<(AnyCurve, usize), PencilError>;

/// Why a stroke gave no curve.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PencilError {
    /// The view's zoom (points per unit) is not a positive number.
    #[error("invalid zoom {zoom} (points per unit must be finite and > 0)")]
    Zoom {
        /// The zoom given.
        zoom: f64,
    },
    /// The stroke fit or its output refused the stroke (`geom`'s kind and data).
    #[error(transparent)]
    Geom(#[from] GeomError),
    /// The stroke's output construction refused it (its kind and data).
    #[error(transparent)]
    Stroke(#[from] crate::geom::stroke::StrokeError),
    /// A parabolic spline gave an arc that is neither a parabola nor a line.
    #[error("a parabolic spline arc of type {0:?}")]
    ArcType(ArcType),
}

/// A finished stroke whose curve a background thread computes, for a new stroke or a re-fit
/// (the B-spline search takes 30–350 ms on ordinary strokes and 1–2 s on very long ones: the
/// window keeps drawing meanwhile).
#[derive(Debug, Clone)]
struct PencilJob {
    samples: Vec<StrokeSample>,
    zoom: f64,
    target: JobTarget,
    result: std::sync::Arc<std::sync::Mutex<Option<FitResult>>>,
}

/// What a finished [`PencilJob`] does with its curve.
#[derive(Debug, Clone)]
enum JobTarget {
    /// Adds it to the document (a new stroke).
    New,
    /// Replaces curve `curve`, provided it is still `before` (re-fit).
    Refit { curve: usize, before: AnyCurve },
}

impl PartialEq for PencilJob {
    fn eq(&self, other: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.result, &other.result)
    }
}

impl PencilJob {
    fn start(
        samples: Vec<StrokeSample>,
        options: PencilOptions,
        zoom: f64,
        target: JobTarget,
    ) -> Self {
        let result = std::sync::Arc::new(std::sync::Mutex::new(None));
        let slot = std::sync::Arc::clone(&result);
        let s = samples.clone();
        let spawned = std::thread::Builder::new()
            .name("pencil fit".into())
            .spawn(move || {
                let r = stroke_curve(&s, &options, zoom);
                if let Ok(mut g) = slot.lock() {
                    *g = Some(r);
                }
            });
        if spawned.is_err() {
            // No thread to be had: compute here rather than lose the stroke.
            let r = stroke_curve(&samples, &options, zoom);
            if let Ok(mut g) = result.lock() {
                *g = Some(r);
            }
        }
        Self {
            samples,
            zoom,
            target,
            result,
        }
    }

    /// The result once the thread has finished (taken: a second call gives `None`).
    fn take(&self) -> Option<FitResult> {
        self.result.lock().ok().and_then(|mut g| g.take())
    }
}

/// Samples added to a stroke before the live preview is refitted.
pub const PREVIEW_EVERY: usize = 6;

/// The curve of a stroke with the options, at `zoom` points per unit; also returns the number of
/// control points (on- and off-curve).
pub fn stroke_curve(samples: &[StrokeSample], options: &PencilOptions, zoom: f64) -> FitResult {
    if !(zoom.is_finite() && zoom > 0.0) {
        return Err(PencilError::Zoom { zoom });
    }
    let opts = StrokeOptions {
        smoothing_tolerance: options.smoothing_px / zoom,
        corner_window: 10.0 / zoom,
        ..StrokeOptions::default()
    };
    let fit = fit_stroke(samples, &opts)?;
    let kind = match options.output {
        PencilOutput::CubicPath => StrokeOutputKind::CubicPath,
        PencilOutput::QuadraticBSpline => StrokeOutputKind::QuadraticBSpline,
        PencilOutput::ParabolicSpline => StrokeOutputKind::ParabolicSpline,
        PencilOutput::ConicSpline => StrokeOutputKind::ConicSpline,
    };
    let out = stroke_output(&fit, kind, options.accuracy_px / zoom)?;
    match out {
        StrokeOutput::CubicPath(path) => {
            let n = 1 + 3 * path.segments().len();
            Ok((AnyCurve::Path { path }, n))
        }
        StrokeOutput::ConicSpline(sp) if options.output == PencilOutput::ParabolicSpline => {
            // Parabolic arcs are exact quadratic Béziers: the spline is a path.
            let mut segs = Vec::with_capacity(sp.arcs.len());
            for a in &sp.arcs {
                let pts = match (a.arc_type, a.bezier) {
                    (ArcType::Parabola, Some(b)) if (b.w - 1.0).abs() < 1e-9 => {
                        vec![a.p0, b.p1, a.p2]
                    }
                    (ArcType::Line, _) => vec![a.p0, a.p2],
                    (t, _) => return Err(PencilError::ArcType(t)),
                };
                segs.push(Bezier::new(pts)?);
            }
            // On-curve points plus one control point per parabolic arc.
            let count = 1 + segs.iter().map(|s| s.points().len() - 1).sum::<usize>();
            let path = Path::with_tolerance(segs, false, 1e-6)?;
            Ok((AnyCurve::Path { path }, count))
        }
        StrokeOutput::ConicSpline(sp) => {
            let conic = ConicPath::from_spline(&sp)?;
            // On-curve points plus one shape point (control point or pencil parameter) per arc.
            let count = 1 + conic
                .pieces()
                .iter()
                .map(|p| match p {
                    ConicPiece::Line { .. } => 1,
                    ConicPiece::Arc { .. } => 2,
                })
                .sum::<usize>();
            Ok((conic.into(), count))
        }
        StrokeOutput::QuadraticBSpline(b) => {
            let count = b.control_point_count();
            // One corner-free run: the B-spline curve kind itself (its control polygon is the
            // AAL polyline, editable). Runs meeting at corners: their spans as one path.
            if let [run] = b.runs.as_slice() {
                return Ok((run.spline.clone().into(), count));
            }
            let mut segs: Vec<Bezier> = Vec::new();
            for run in &b.runs {
                let mut q = run.spline.to_quadratic_beziers()?;
                // Runs meet at the stroke's corners: join them exactly there.
                if let (Some(last), Some(first)) = (segs.last(), q.first_mut()) {
                    let end = last.points()[last.points().len() - 1];
                    first.points_mut()[0] = end;
                }
                segs.append(&mut q);
            }
            let path = Path::with_tolerance(segs, false, 1e-3)?;
            Ok((AnyCurve::Path { path }, count))
        }
    }
}

impl PencilTool {
    /// The stroke drawn so far (for the preview) and, once there are enough samples, the smooth
    /// curve it turns into (refitted every [`PREVIEW_EVERY`] samples while drawing).
    pub fn preview(&self) -> (Vec<DVec2>, Vec<DVec2>) {
        let raw = self.stroke.iter().map(|s| s.pos).collect();
        let smooth = self.live.as_ref().map(|l| l.1.clone()).unwrap_or_default();
        (raw, smooth)
    }

    fn update_live(&mut self, zoom: f64) {
        let n = self.stroke.len();
        if n < 8 || self.live.as_ref().is_some_and(|l| n < l.0 + PREVIEW_EVERY) {
            return;
        }
        let opts = PencilOptions {
            output: PencilOutput::CubicPath,
            ..self.options
        };
        let pts = stroke_curve(&self.stroke, &opts, zoom)
            .ok()
            .and_then(|(c, _)| crate::render::flatten_curve(&c, 0.25 / zoom).ok())
            .unwrap_or_default();
        self.live = Some((n, pts));
    }

    /// Whether finished strokes are still being fitted.
    pub fn fitting(&self) -> bool {
        !self.jobs.is_empty()
    }

    /// Adds the curves of finished background fits, in drawing order; keeps the window
    /// repainting while any is running.
    pub fn poll_jobs(&mut self, cx: &mut ToolCx<'_>, ui: &egui::Ui) {
        while let Some(job) = self.jobs.front() {
            let Some(result) = job.take() else {
                ui.ctx()
                    .request_repaint_after(std::time::Duration::from_millis(15));
                return;
            };
            let Some(job) = self.jobs.pop_front() else {
                return;
            };
            match job.target {
                JobTarget::New => self.finished(cx, job.samples, job.zoom, result),
                JobTarget::Refit { curve, before } => self.refitted(cx, curve, &before, result),
            }
        }
    }

    /// Handles one frame of input.
    fn handle(&mut self, cx: &mut ToolCx<'_>, ui: &egui::Ui) {
        let r = cx.response;
        let (time, origin, moves, pressed, released) = ui.input(|i| {
            let moves: Vec<egui::Pos2> = i
                .events
                .iter()
                .filter_map(|e| match e {
                    egui::Event::PointerMoved(p) => Some(*p),
                    _ => None,
                })
                .collect();
            (
                i.time,
                i.pointer.press_origin(),
                moves,
                i.pointer.primary_pressed(),
                i.pointer.primary_released(),
            )
        });
        // Recording starts at the press (not when egui recognises a drag, which is a few
        // pixels later: those samples would be lost).
        if pressed
            && !self.drawing
            && let Some(p0) = origin.filter(|p| cx.xf.rect.contains(*p))
            && r.hovered()
        {
            self.stroke.clear();
            self.live = None;
            self.drawing = true;
            self.stroke.push(StrokeSample {
                pos: cx.xf.pos_in_doc(p0),
                time,
            });
        }
        if self.drawing {
            // Every pointer event of the frame, not only the last position.
            for p in moves {
                let pos = cx.xf.pos_in_doc(p);
                if self.stroke.last().is_none_or(|s| s.pos != pos) {
                    self.stroke.push(StrokeSample { pos, time });
                }
            }
            self.update_live(cx.xf.zoom());
        }
        if self.drawing && released {
            self.drawing = false;
            self.live = None;
            let samples = std::mem::take(&mut self.stroke);
            // A click (or a tiny scribble) is no stroke.
            if samples.len() >= 4 {
                self.finish(cx, samples);
            }
        }
    }

    /// Starts the background fit of a finished stroke.
    fn finish(&mut self, cx: &mut ToolCx<'_>, samples: Vec<StrokeSample>) {
        self.jobs.push_back(PencilJob::start(
            samples,
            self.options,
            cx.xf.zoom(),
            JobTarget::New,
        ));
    }

    /// A finished stroke's curve: added to the document (one undo step) and kept for re-fit.
    fn finished(
        &mut self,
        cx: &mut ToolCx<'_>,
        samples: Vec<StrokeSample>,
        zoom: f64,
        result: FitResult,
    ) {
        match result {
            Ok((curve, count)) => {
                let index = cx.add_curve("Pencil", curve.clone(), "Pencil stroke");
                self.kept = Some(KeptStroke {
                    samples,
                    zoom,
                    curve: index,
                    made: curve,
                    control_points: count,
                });
                self.error = None;
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Starts rebuilding the last pencil curve from its kept samples with the current options,
    /// on a background thread ([`Self::poll_jobs`] replaces the curve, one undo step). False,
    /// with the reason in [`Self::error`], when there is nothing to re-fit, the curve was changed
    /// or removed, or a fit is still running.
    pub fn refit(&mut self, doc: &crate::app::document::Document) -> bool {
        if self.fitting() {
            self.error = Some("a pencil fit is still running".into());
            return false;
        }
        let Some(kept) = self.kept.as_ref() else {
            self.error = Some("no pencil stroke to re-fit".into());
            return false;
        };
        match doc.curves.get(kept.curve) {
            Some(item) if item.curve == kept.made => {
                let target = JobTarget::Refit {
                    curve: kept.curve,
                    before: item.curve.clone(),
                };
                let job = PencilJob::start(kept.samples.clone(), self.options, kept.zoom, target);
                self.jobs.push_back(job);
                true
            }
            _ => {
                self.error =
                    Some("the pencil curve was edited or removed: nothing to re-fit".into());
                false
            }
        }
    }

    /// A re-fit's curve: replaces curve `curve` (one undo step) if it is still `before`.
    fn refitted(
        &mut self,
        cx: &mut ToolCx<'_>,
        curve: usize,
        before: &AnyCurve,
        result: FitResult,
    ) {
        let unchanged = cx
            .doc
            .curves
            .get(curve)
            .is_some_and(|item| &item.curve == before);
        match result {
            Ok(_) if !unchanged => {
                self.error = Some(
                    "the pencil curve changed while it was being re-fitted: re-fit dropped".into(),
                );
            }
            Ok((after, count)) => {
                if let Some(kept) = self.kept.as_mut() {
                    kept.made = after.clone();
                    kept.control_points = count;
                }
                self.error = None;
                cx.edits.push(Edit {
                    command: Command::SetCurve {
                        curve,
                        before: before.clone(),
                        after,
                    },
                    kind: EditKind::Discrete,
                    label: "Re-fit pencil curve",
                });
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }
}

/// A quadratic B-spline with its end segments' parabolas continued by half a parameter unit at
/// each end (the B-spline of a polygon through the curve's ends starts half an edge later).
struct ExtendedBSpline<'a>(&'a QuadraticBSpline);

impl ParamCurve for ExtendedBSpline<'_> {
    fn domain(&self) -> (f64, f64) {
        (-0.5, self.0.segment_count() as f64 + 0.5)
    }
    fn derivs(&self, t: f64, order: usize) -> crate::geom::Derivs {
        self.0.derivs_at(t, order)
    }
    fn breaks(&self) -> Vec<f64> {
        self.0.breaks()
    }
    /// Its spans as exact quadratic Béziers (the end spans continued): the curve is piecewise
    /// polynomial, so its inflections are found exactly — they lie at joints, where the sign
    /// of det(f', f'') flips from one parabola to the next, and a grid search inside the spans
    /// would find none (the AAL construction then ran one piece across every inflection).
    fn bernstein_pieces(&self) -> Option<Vec<(Bezier, f64, f64)>> {
        let n = self.0.segment_count();
        (0..n)
            .map(|j| {
                let lo = if j == 0 { -0.5 } else { j as f64 };
                let hi = if j + 1 == n {
                    n as f64 + 0.5
                } else {
                    (j + 1) as f64
                };
                // A parabola on [lo, hi]: its ends and the intersection of their tangents.
                let d = self.0.derivs_at(lo, 1);
                let p1 = d[0] + 0.5 * (hi - lo) * d[1];
                Bezier::new(vec![d[0], p1, self.0.derivs_at(hi, 0)[0]])
                    .ok()
                    .map(|b| (b, lo, hi))
            })
            .collect()
    }
}

/// Restores the AAL property of an edited B-spline (Käferböck 2.5, 4): the new control polygon
/// is the affine arc length polyline (`geom::aal`, same number of edges, split at inflections
/// and cusps, 4.4) of the current curve continued half a span at both ends, so the new
/// B-spline is curvature continuous at every joint inside each inflection-free piece and
/// follows the edited curve.
///
/// Each piece gets at least two edges ([`AalParams::min_piece_edges`]; Käferböck 4.4 allocates
/// n_i in proportion to the pieces' affine lengths, which gives a piece next to an inflection in
/// an end span a single edge). Span j of a quadratic B-spline has the sign of
/// A_{j+1} = det(x_{j+1} − x_j, x_{j+2} − x_{j+1}), the area of a vertex triple, and a one-edge
/// piece has no triple of its own: the only area at that end is the shared vertex's, which
/// straddles the pieces and takes either sign, so the B-spline could not change sign there and
/// its first (or last) joint jumped with no inflection to show for it. With two edges the end
/// piece's A_1 has its own sign, the shared vertex's area lies between two areas of opposite
/// signs, and both joints around it are inflection joints.
///
/// Should the split polyline fail to build (the construction leaves the curve), it is built
/// once more without the inflections in the end spans (one piece's A then smooths over the
/// slight counter-bend there).
pub fn restore_aal(b: &QuadraticBSpline) -> Result<QuadraticBSpline, GeomError> {
    use crate::geom::aal::affine_arc_length_polyline_split;
    use crate::geom::critical::{cusps, inflections};
    let edges = b.control().len().saturating_sub(1);
    let ext = ExtendedBSpline(b);
    let mut params = AalParams::new(edges);
    params.min_piece_edges = 2;
    let mut splits = inflections(&ext);
    splits.extend(cusps(&ext));
    splits.sort_by(f64::total_cmp);
    let last = b.segment_count() as f64 - 1.0;
    let inner: Vec<f64> = splits
        .iter()
        .copied()
        .filter(|&t| t > 1.0 + 1e-9 && t < last - 1e-9)
        .collect();
    let build = |s: &[f64]| -> Result<QuadraticBSpline, GeomError> {
        let poly = affine_arc_length_polyline_split(&ext, &params, s)?;
        QuadraticBSpline::new(poly.vertices)
    };
    match build(&splits) {
        Ok(sp) => Ok(sp),
        Err(e) if inner.len() < splits.len() => build(&inner).map_err(|_| e),
        Err(e) => Err(e),
    }
}

impl super::Tool for PencilTool {
    fn kind(&self) -> super::ToolKind {
        super::ToolKind::Pencil
    }

    fn input(&mut self, cx: &mut ToolCx<'_>, ui: &egui::Ui) {
        self.handle(cx, ui);
    }

    fn overlay(&self, ex: &mut crate::app::editor::scene::SceneExtras) {
        let (raw, smooth) = self.preview();
        ex.preview_line = raw;
        ex.preview_curve = smooth;
    }

    fn reset(&mut self) {
        self.stroke.clear();
        self.drawing = false;
        self.live = None;
    }
}

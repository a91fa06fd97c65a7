//! The derived-geometry cache: everything the overlays and plots show, per curve, recomputed
//! only when that curve (or the settings it depends on) changed. The affine arc length polyline
//! (`geom::aal`), the spline fit (`geom::conic_spline`) and ψ(t1) are [`Slot`]s: computed on the
//! UI thread while that is quick, on a [`Worker`] thread once a run took longer than
//! [`SYNC_BUDGET_MS`]; the last good result stays until the new one is ready, and a superseded
//! result is dropped.

use std::sync::Arc;

use glam::DVec2;

use std::time::Instant;

use super::worker::{JobCtl, Worker};
use crate::app::document::{Document, FitKind, FitSettings, PolylineSettings};
use crate::geom::aal::{AalParams, AalPolyline, affine_arc_length_polyline, default_samples};
use crate::geom::bspline::QuadraticBSpline;
use crate::geom::conic_spline::{
    ArcType, ConicSpline, SplineOptions, Tolerance, optimal_spline_observed,
};
use crate::geom::critical::critical_points;
use crate::geom::discrete::{
    OsculatingConics, affine_evolute, chaikin, discrete_affine_normals, osculating_conics,
};
use crate::geom::invariants::{
    CombTooth, affine_curvature, affine_frame, curvature_comb, euclidean_curvature,
    euclidean_evolute, osculating_conic, smooth_affine_evolute,
};
use crate::geom::{AnyCurve, Conic, ConicKind, GeomError, ParamCurve, det};
use crate::render::Region;
use crate::render::flatten::{
    FlattenError, ViewFlattening, doc_tolerance, flatten_samples, flatten_visible,
};

/// Parameter samples per curve for plots and sampled overlays.
pub const PLOT_SAMPLES: usize = 400;
/// Smooth affine normals drawn per curve.
pub const NORMAL_COUNT: usize = 40;

/// One sample of the smooth curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Parameter.
    pub t: f64,
    /// f(t).
    pub point: DVec2,
    /// Euclidean arc length from the start.
    pub s: f64,
    /// Total affine arc length ∫|det(f', f'')|^(1/3) from the start.
    pub r: f64,
    /// Euclidean curvature κ.
    pub kappa: f64,
    /// Affine curvature k (NaN at inflections).
    pub k: f64,
}

/// What one curve's smooth overlays need (independent of the polyline settings and of the
/// view).
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothDerived {
    /// The whole curve flattened to [`SmoothDerived::coarse_tol`] (its size times
    /// [`COARSE_FLATTEN`]): drawn as it is while a pixel is larger than that, refined near the
    /// view ([`CurveEntry::view`]) when zoomed in further.
    pub flattened: Vec<DVec2>,
    /// The parameters of the vertices of [`SmoothDerived::flattened`].
    pub flattened_t: Vec<f64>,
    /// The tolerance of [`SmoothDerived::flattened`] (document units).
    pub coarse_tol: f64,
    /// The coarse flattening hit [`COARSE_MAX_POINTS`] (a pathological curve: its drawing is
    /// simplified).
    pub coarse_simplified: bool,
    /// A parameter where the curve (or a derivative up to the second) is not a finite number:
    /// it is not drawn there, and the polyline and the fit are not attempted.
    pub undefined_at: Option<f64>,
    /// Uniform parameter samples with s, r, κ, k.
    pub samples: Vec<Sample>,
    /// Inflections (t, point).
    pub inflections: Vec<(f64, DVec2)>,
    /// Sextactic points (t, point).
    pub sextactic: Vec<(f64, DVec2)>,
    /// Cusps and other singular points, f' = 0 (t, point).
    pub cusps: Vec<(f64, DVec2)>,
    /// Curvature comb teeth.
    pub comb: Vec<CombTooth>,
    /// Euclidean evolute pieces (split where κ = 0 or the point runs off).
    pub evolute: Vec<Vec<DVec2>>,
    /// Smooth affine normals: (point, affine normal vector n).
    pub affine_normals: Vec<(DVec2, DVec2)>,
    /// Smooth affine evolute pieces.
    pub affine_evolute: Vec<Vec<DVec2>>,
    /// Bounding box of the flattened curve.
    pub bbox: (DVec2, DVec2),
}

/// The affine arc length polyline of one curve (`geom::aal`, Käferböck section 4) and its
/// discrete invariants.
#[derive(Debug, Clone, PartialEq)]
pub struct PolylineDerived {
    /// The settings it was computed for.
    pub settings: PolylineSettings,
    /// Vertices x_0..x_n.
    pub vertices: Vec<DVec2>,
    /// Curve parameters of the vertices (as `geom::aal` reports them).
    pub params: Vec<f64>,
    /// The smooth curve's affine arc length at each vertex's parameter (the plot's x axis).
    pub r: Vec<f64>,
    /// κ^m_i = k_i |A|^(−2/3) (Käferböck eq. (7)).
    pub kappa_m: Vec<Option<f64>>,
    /// Discrete affine normals n_i.
    pub normals: Vec<Option<DVec2>>,
    /// Discrete affine evolute ξ_i.
    pub evolute: Vec<Option<DVec2>>,
    /// The full result of `geom::aal::affine_arc_length_polyline`.
    pub aal: AalPolyline,
}

/// The `geom::aal` parameters of the document's polyline settings.
pub fn aal_params(settings: &PolylineSettings) -> AalParams {
    let mut p = AalParams::new(settings.edges);
    p.samples = settings.samples;
    p.tolerance = settings.tolerance;
    p.skip = settings.skip;
    p
}

/// Linear interpolation of the samples' total affine arc length at parameter `t` (clamped to
/// the sampled range).
pub fn r_at(samples: &[Sample], t: f64) -> f64 {
    let Some(first) = samples.first() else {
        return 0.0;
    };
    let i = samples.partition_point(|s| s.t < t);
    if i == 0 {
        return first.r;
    }
    let Some(b) = samples.get(i) else {
        return samples.last().map_or(0.0, |s| s.r);
    };
    let a = samples[i - 1];
    let f = if b.t > a.t {
        (t - a.t) / (b.t - a.t)
    } else {
        0.0
    };
    a.r + f * (b.r - a.r)
}

/// The affine arc length polyline of `curve` with the document's settings
/// (`geom::aal::affine_arc_length_polyline`) and its discrete invariants; `samples` are the
/// curve's smooth samples (for the vertices' affine arc length r). Errors are `geom`'s message.
pub fn polyline_derived(
    curve: &AnyCurve,
    settings: &PolylineSettings,
    samples: &[Sample],
) -> Result<PolylineDerived, DerivedError> {
    let aal = affine_arc_length_polyline(curve, &aal_params(settings))?;
    let vertices = aal.vertices.clone();
    Ok(PolylineDerived {
        settings: settings.clone(),
        r: aal.params.iter().map(|&t| r_at(samples, t)).collect(),
        params: aal.params.clone(),
        kappa_m: aal.kappa_m.clone(),
        normals: discrete_affine_normals(&vertices),
        evolute: affine_evolute(&vertices),
        vertices,
        aal,
    })
}

/// The spline fit of one curve (`geom::conic_spline`, Ghosh–Petitjean–Vegter) with its arcs
/// sampled for drawing.
#[derive(Debug, Clone, PartialEq)]
pub struct FitDerived {
    /// The settings it was computed for.
    pub settings: FitSettings,
    /// The spline and its certificate.
    pub spline: ConicSpline,
    /// Each arc's type and points (arc ends exact).
    pub arcs: Vec<(ArcType, Vec<DVec2>)>,
}

/// Points per drawn fitted arc.
pub const ARC_SAMPLES: usize = 32;

/// The tolerance of the document's fit settings.
pub fn fit_tolerance(settings: &FitSettings) -> Tolerance {
    crate::app::layers::fit_tolerance(settings.epsilon, settings.relative)
}

/// The optimal parabolic or conic spline of `curve` within the settings' ε
/// (`optimal_parabolic_spline` / `optimal_conic_spline`, exactly as `geom` computes it).
pub fn fit_derived(curve: &AnyCurve, settings: &FitSettings) -> Result<FitDerived, DerivedError> {
    fit_derived_observed(curve, settings, &mut |_| true)
}

/// [`fit_derived`] with progress and cancellation
/// ([`crate::geom::conic_spline::optimal_spline_observed`]: `observe(fraction)` returning false
/// stops the search).
pub fn fit_derived_observed(
    curve: &AnyCurve,
    settings: &FitSettings,
    observe: &mut dyn FnMut(f64) -> bool,
) -> Result<FitDerived, DerivedError> {
    let tol = fit_tolerance(settings);
    let kind = crate::app::layers::spline_kind(settings.kind);
    let spline = optimal_spline_observed(curve, tol, kind, &SplineOptions::default(), observe)?;
    let arcs = spline
        .arcs
        .iter()
        .map(|a| {
            let pts = match &a.arc {
                Some(arc) => arc.sample(ARC_SAMPLES),
                None => vec![a.p0, a.p2],
            };
            (a.arc_type, pts)
        })
        .collect();
    Ok(FitDerived {
        settings: settings.clone(),
        spline,
        arcs,
    })
}

/// ψ(t1) of the first piece of a curve's polyline around its optimum (Käferböck section 4.2,
/// Fig. 11's companion): t1 over a fifth of the golden section's initial bracket centred on the
/// optimum, the other pieces at their optimum; values where the construction fails are left out.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PsiDerived {
    /// (t1, ψ) pairs, t1 in the replacement curve's parameter.
    pub points: Vec<[f64; 2]>,
    /// The optimal t1 found by the golden section.
    pub optimum: f64,
}

/// Points of the ψ(t1) plot.
pub const PSI_POINTS: usize = 48;

/// Evaluates ψ(t1) of piece 0 at [`PSI_POINTS`] + 1 values around its optimum.
pub fn psi_derived(curve: &AnyCurve, poly: &PolylineDerived) -> Result<PsiDerived, DerivedError> {
    let pieces = &poly.aal.pieces;
    let first = pieces.first().ok_or(DerivedError::NoPolylinePiece)?;
    // Around the optimum: a tenth of the golden section's initial bracket on each side (further
    // out the construction often leaves the curve and ψ is undefined).
    let (b0, b1) = first.golden.initial_bracket;
    let w = 0.1 * (b1 - b0);
    let opt = first.golden.t1;
    let (lo, hi) = ((opt - w).max(b0), (opt + w).min(b1));
    let mut params = aal_params(&poly.settings);
    let base: Vec<f64> = pieces.iter().map(|p| p.golden.t1).collect();
    let mut points = Vec::with_capacity(PSI_POINTS + 1);
    for i in 0..=PSI_POINTS {
        let t1 = lo + (hi - lo) * i as f64 / PSI_POINTS as f64;
        let mut fixed = base.clone();
        fixed[0] = t1;
        params.fixed_t1 = Some(fixed);
        if let Ok(p) = affine_arc_length_polyline(curve, &params)
            && let Some(q) = p.pieces.first()
            && q.psi.is_finite()
        {
            points.push([t1, q.psi]);
        }
    }
    Ok(PsiDerived {
        points,
        optimum: first.golden.t1,
    })
}

/// Splits a sampled locus into drawable pieces: undefined points, points farther than 50·size
/// from `centre`, and jumps longer than `size` break it.
fn split_pieces(
    pts: impl Iterator<Item = Option<DVec2>>,
    centre: DVec2,
    size: f64,
) -> Vec<Vec<DVec2>> {
    let mut out: Vec<Vec<DVec2>> = Vec::new();
    let mut cur: Vec<DVec2> = Vec::new();
    let limit = 50.0 * size.max(1e-12);
    for p in pts {
        match p {
            Some(q) if q.is_finite() && (q - centre).length() < limit => {
                // A jump of more than the curve's size breaks the piece (passing through ∞).
                if let Some(&last) = cur.last()
                    && (q - last).length() > size
                {
                    out.push(std::mem::take(&mut cur));
                }
                cur.push(q);
            }
            _ => {
                if !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out.retain(|v| v.len() >= 2);
    out
}

/// The coarse flattening's tolerance relative to the curve's size.
pub const COARSE_FLATTEN: f64 = 1e-4;
/// Most vertices of a coarse flattening.
pub const COARSE_MAX_POINTS: usize = 200_000;
/// Most vertices the view flattenings of all curves hold together (24 bytes each on the GPU):
/// past it a curve is drawn with a coarser tolerance, and the canvas says so.
pub const VIEW_POINT_BUDGET: usize = 1 << 20;

/// A size for a curve before it is flattened: the diagonal of the box of 65 samples and its
/// control points (0 for a point or a curve that does not evaluate).
pub fn curve_size(curve: &AnyCurve) -> f64 {
    let (a, b) = curve.domain();
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    let pts = (0..=64)
        .map(|i| curve.eval(a + (b - a) * f64::from(i) / 64.0))
        .chain(curve.control_points());
    for p in pts.filter(|p| p.is_finite()) {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    let d = (hi - lo).length();
    if d.is_finite() { d } else { 0.0 }
}

/// Why a derived result (polyline, fit, ψ plot) is missing: shown in its place.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DerivedError {
    /// The geometry refused the curve (`geom`'s kind and data).
    #[error(transparent)]
    Geom(#[from] GeomError),
    /// The curve does not evaluate at a parameter (its formula or range).
    #[error(
        "the curve is not defined at t = {t:.6} (a coordinate or a derivative is not a finite \
         number): change its formula or its range"
    )]
    Undefined {
        /// The first parameter found where it does not evaluate.
        t: f64,
    },
    /// The polyline has no piece to plot ψ(t1) of.
    #[error("no polyline piece")]
    NoPolylinePiece,
}

/// Computes a curve's smooth overlays (`comb_density`: the number of teeth).
pub fn smooth_derived(curve: &AnyCurve, comb_density: usize) -> SmoothDerived {
    let size = curve_size(curve);
    // A point (size 0) flattens to its ends whatever the tolerance.
    let coarse_tol = (COARSE_FLATTEN * size).max(f64::MIN_POSITIVE);
    let (coarse, mut undefined_at) = match flatten_samples(curve, coarse_tol, COARSE_MAX_POINTS) {
        Ok(c) => (c, None),
        Err(FlattenError::NotFinite { t }) => (Vec::new(), Some(t)),
        Err(FlattenError::Input(_)) => (Vec::new(), None),
    };
    let coarse_simplified = coarse.len() >= COARSE_MAX_POINTS;
    let flattened: Vec<DVec2> = coarse.iter().map(|s| s.1).collect();
    let flattened_t: Vec<f64> = coarse.iter().map(|s| s.0).collect();
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for p in &flattened {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    if flattened.is_empty() {
        lo = DVec2::ZERO;
        hi = DVec2::ZERO;
    }
    let size = (hi - lo).length();
    let (a, b) = curve.domain();
    let n = PLOT_SAMPLES;
    let mut samples = Vec::with_capacity(n + 1);
    let (mut s, mut r) = (0.0, 0.0);
    let mut prev: Option<(DVec2, f64)> = None;
    for i in 0..=n {
        let t = a + (b - a) * i as f64 / n as f64;
        let d = curve.derivs(t, 2);
        if undefined_at.is_none() && !(d[0].is_finite() && d[1].is_finite() && d[2].is_finite()) {
            undefined_at = Some(t);
        }
        let speed = d[1].length();
        let phi = det(d[1], d[2]).abs().cbrt();
        if let Some((v0, p0)) = prev {
            let h = (b - a) / n as f64;
            s += 0.5 * h * (v0.length() + speed);
            r += 0.5 * h * (p0 + phi);
        }
        prev = Some((d[1], phi));
        samples.push(Sample {
            t,
            point: d[0],
            s,
            r,
            kappa: euclidean_curvature(curve, t),
            k: affine_curvature(curve, t),
        });
    }
    let pts =
        |v: Vec<f64>| -> Vec<(f64, DVec2)> { v.into_iter().map(|t| (t, curve.eval(t))).collect() };
    let (cusp, infl, sext) = critical_points(curve, true);
    let mid = 0.5 * (lo + hi);
    let evolute = split_pieces(
        samples.iter().map(|sm| euclidean_evolute(curve, sm.t)),
        mid,
        size,
    );
    let affine_evolute = split_pieces(
        samples.iter().map(|sm| smooth_affine_evolute(curve, sm.t)),
        mid,
        size,
    );
    let affine_normals = (0..=NORMAL_COUNT)
        .filter_map(|i| {
            let t = a + (b - a) * i as f64 / NORMAL_COUNT as f64;
            let (_, nrm) = affine_frame(curve, t);
            nrm.is_finite().then(|| (curve.eval(t), nrm))
        })
        .collect();
    SmoothDerived {
        flattened,
        flattened_t,
        coarse_tol,
        coarse_simplified,
        undefined_at,
        samples,
        inflections: pts(infl),
        sextactic: pts(sext),
        cusps: pts(cusp),
        comb: curvature_comb(curve, comb_density.clamp(2, 5000)),
        evolute,
        affine_normals,
        affine_evolute,
        bbox: (lo, hi),
    }
}

/// The osculating conic at a marker, with its read-outs.
#[derive(Debug, Clone, PartialEq)]
pub struct OsculatingReadout {
    /// The curve index.
    pub curve: usize,
    /// The parameter.
    pub t: f64,
    /// The point.
    pub point: DVec2,
    /// Euclidean curvature κ.
    pub kappa: f64,
    /// Radius 1/|κ|.
    pub radius: f64,
    /// Affine curvature k.
    pub k: f64,
    /// Ellipse, parabola or hyperbola (None at inflections).
    pub kind: Option<ConicKind>,
    /// Sampled conic pieces near the point.
    pub pieces: Vec<Vec<DVec2>>,
}

/// The osculating conic at `t` sampled over a range around the point (ellipses whole).
pub fn osculating_readout(curve: &AnyCurve, index: usize, t: f64, size: f64) -> OsculatingReadout {
    let point = curve.eval(t);
    let kappa = euclidean_curvature(curve, t);
    let k = affine_curvature(curve, t);
    let (kind, pieces) = match osculating_conic(curve, t) {
        Some((conic, kind)) => {
            let pieces = match conic.parametrization(point) {
                Some(par) => {
                    let th0 = par.param_of(point);
                    let (span, count) = match kind {
                        ConicKind::Ellipse => (std::f64::consts::PI, 400),
                        _ => (12.0, 2400),
                    };
                    // Keep what lies within twice the curve's size of the point.
                    let reach = 2.0 * size.max(1e-9);
                    let pts = par.sample(th0 - span, th0 + span, count);
                    split_pieces(
                        pts.into_iter()
                            .map(|q| ((q - point).length() < reach).then_some(q)),
                        point,
                        reach,
                    )
                }
                None => Vec::new(),
            };
            (Some(kind), pieces)
        }
        None => (None, Vec::new()),
    };
    OsculatingReadout {
        curve: index,
        t,
        point,
        kappa,
        radius: 1.0 / kappa.abs(),
        k,
        kind,
        pieces,
    }
}

/// Relative area tolerance for the discrete osculating conics of the polyline (`geom::aal`
/// builds A_i equal to rounding; quadruples across a piece boundary fail it).
pub const DISCRETE_AAL_TOL: f64 = 1e-6;

/// Polyline-derived curves that depend on overlay parameters.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DiscreteExtras {
    /// The uniform quadratic B-spline of the vertices, sampled.
    pub bspline: Vec<DVec2>,
    /// Chaikin levels 1..=L.
    pub chaikin: Vec<Vec<DVec2>>,
}

/// The three discrete osculating conics at one vertex (Käferböck Theorem 2), sampled.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteConicsReadout {
    /// Curve index.
    pub curve: usize,
    /// Vertex index i (the quadruple x_{i−1}..x_{i+2}).
    pub index: usize,
    /// The conics and the quadruple's invariants.
    pub conics: OsculatingConics,
    /// Sampled inner, outer, middle conics.
    pub pieces: [Vec<Vec<DVec2>>; 3],
}

/// Samples a conic near `near` within `reach` of it.
pub fn sample_conic(conic: &Conic, near: DVec2, reach: f64) -> Vec<Vec<DVec2>> {
    let Some(par) = conic.parametrization(near) else {
        return Vec::new();
    };
    let th0 = par.param_of(near);
    let (span, count) = match conic.kind() {
        ConicKind::Ellipse => (std::f64::consts::PI, 400),
        _ => (12.0, 2400),
    };
    let pts = par.sample(th0 - span, th0 + span, count);
    split_pieces(
        pts.into_iter()
            .map(|q| ((q - near).length() < reach).then_some(q)),
        near,
        reach,
    )
}

fn discrete_extras(p: &PolylineDerived, levels: u32) -> DiscreteExtras {
    let bspline = QuadraticBSpline::new(p.vertices.clone())
        .and_then(|b| b.to_quadratic_beziers())
        .map(|segs| {
            let mut out = Vec::new();
            for (j, s) in segs.iter().enumerate() {
                for k in usize::from(j > 0)..=16 {
                    out.push(s.eval(k as f64 / 16.0));
                }
            }
            out
        })
        .unwrap_or_default();
    let chaikin = (1..=levels as usize)
        .filter_map(|l| chaikin(&p.vertices, l).ok())
        .collect();
    DiscreteExtras { bspline, chaikin }
}

/// Where a slot's computation runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BackgroundPolicy {
    /// On the UI thread while its last run took less than [`SYNC_BUDGET_MS`], else on a worker.
    #[default]
    Auto,
    /// Always on a worker thread.
    Always,
    /// Always on the UI thread (benchmarks).
    Never,
}

/// A computation that took longer than this (ms) runs on a worker thread next time.
pub const SYNC_BUDGET_MS: f64 = 8.0;

/// One cached computation: the key of the newest request, the last good result (kept while a
/// newer one is computed), and the worker with at most one queued request. While a superseded
/// job still occupies the worker thread, only the newest request waits (no pile-up of threads).
#[derive(Debug)]
pub struct Slot<K, R> {
    key: Option<K>,
    /// The last good result (kept while a newer request is computed; `None` after an error).
    pub value: Option<Arc<R>>,
    /// The last error (the newest request's).
    pub error: Option<DerivedError>,
    worker: Worker<(Result<R, DerivedError>, f64)>,
    queued: Option<K>,
    last_ms: f64,
    /// Completed computations (synchronous or background).
    pub runs: u64,
}

impl<K, R> Default for Slot<K, R>
where
    K: Clone + PartialEq + Send + 'static,
    R: Send + 'static,
{
    fn default() -> Self {
        Slot {
            key: None,
            value: None,
            error: None,
            worker: Worker::new(),
            queued: None,
            last_ms: 0.0,
            runs: 0,
        }
    }
}

impl<K, R> Slot<K, R>
where
    K: Clone + PartialEq + Send + 'static,
    R: Send + 'static,
{
    fn start(&mut self, key: K, compute: fn(&K, &JobCtl) -> Result<R, DerivedError>) {
        self.worker.submit(move |ctl| {
            let t0 = Instant::now();
            let r = compute(&key, ctl);
            if ctl.cancelled() {
                // Superseded: its result would be dropped anyway.
                return None;
            }
            Some((r, t0.elapsed().as_secs_f64() * 1e3))
        });
    }

    /// Brings the slot up to date with `want` (`None`: nothing to compute, the value is
    /// dropped). Returns true when the value or error changed.
    ///
    /// `cost_ratio` estimates how much longer the new request takes than the last completed one
    /// (1 when unknown): with [`BackgroundPolicy::Auto`] it goes to the worker when
    /// `last run × cost_ratio` exceeds [`SYNC_BUDGET_MS`], so a jump to a much finer setting
    /// does not freeze the UI for one frame first.
    pub fn update(
        &mut self,
        want: Option<K>,
        policy: BackgroundPolicy,
        cost_ratio: f64,
        compute: fn(&K, &JobCtl) -> Result<R, DerivedError>,
    ) -> bool {
        let mut changed = false;
        let Some(want) = want else {
            if self.key.is_some() || self.value.is_some() {
                self.worker.supersede();
                self.queued = None;
                self.key = None;
                self.value = None;
                self.error = None;
                changed = true;
            }
            self.worker.poll();
            return changed;
        };
        if self.key.as_ref() != Some(&want) {
            self.key = Some(want.clone());
            let background = match policy {
                BackgroundPolicy::Always => true,
                BackgroundPolicy::Never => false,
                BackgroundPolicy::Auto => {
                    let r = if cost_ratio.is_finite() {
                        cost_ratio.max(1.0)
                    } else {
                        1.0
                    };
                    self.last_ms * r > SYNC_BUDGET_MS
                }
            };
            if background {
                if self.worker.busy() {
                    self.worker.supersede();
                    self.queued = Some(want);
                } else {
                    self.start(want, compute);
                }
            } else {
                self.worker.supersede();
                self.queued = None;
                let t0 = Instant::now();
                // With `Auto`, a run that takes longer than the budget stops at its next check of
                // the control (the fit checks it at every trial) and moves to a worker: the UI
                // never waits long for a result, even the first time.
                let ctl = match policy {
                    BackgroundPolicy::Auto => JobCtl::with_deadline(
                        t0 + std::time::Duration::from_secs_f64(SYNC_BUDGET_MS / 1e3),
                    ),
                    _ => JobCtl::default(),
                };
                let r = compute(&want, &ctl);
                self.last_ms = t0.elapsed().as_secs_f64() * 1e3;
                if ctl.timed_out() && r.is_err() {
                    self.start(want, compute);
                } else {
                    self.set(r);
                    changed = true;
                }
            }
        }
        if self.worker.poll()
            && let Some((_, (r, ms))) = self.worker.take_latest()
        {
            self.last_ms = ms;
            self.set(r);
            changed = true;
        }
        if !self.worker.busy()
            && let Some(k) = self.queued.take()
        {
            self.start(k, compute);
        }
        changed
    }

    /// Brings the slot to `want` with the error `err` instead of computing it (its input is
    /// known to have no result). Returns true when the value or error changed.
    pub fn fail(&mut self, want: K, err: DerivedError) -> bool {
        if self.key.as_ref() == Some(&want) && self.error.as_ref() == Some(&err) {
            return false;
        }
        self.worker.supersede();
        self.queued = None;
        self.key = Some(want);
        self.set(Err(err));
        true
    }

    fn set(&mut self, r: Result<R, DerivedError>) {
        self.runs += 1;
        match r {
            Ok(v) => {
                self.value = Some(Arc::new(v));
                self.error = None;
            }
            Err(e) => {
                // The input has no result (a straight curve has no polyline): nothing is shown
                // but the message, rather than a stale result for another input.
                self.value = None;
                self.error = Some(e);
            }
        }
    }

    /// Whether the newest request is still being computed.
    pub fn pending(&self) -> bool {
        self.worker.pending() || self.queued.is_some()
    }

    /// Progress of the running job.
    pub fn progress(&self) -> Option<f32> {
        if self.pending() {
            Some(self.worker.progress().unwrap_or(0.0))
        } else {
            None
        }
    }

    /// Duration of the last completed computation in ms.
    pub fn last_ms(&self) -> f64 {
        self.last_ms
    }
}

type PolyKey = (AnyCurve, PolylineSettings, ById<SmoothDerived>);

fn compute_polyline(k: &PolyKey, _ctl: &JobCtl) -> Result<PolylineDerived, DerivedError> {
    polyline_derived(&k.0, &k.1, &k.2.0.samples)
}

fn compute_fit(k: &(AnyCurve, FitSettings), ctl: &JobCtl) -> Result<FitDerived, DerivedError> {
    // Progress is the fraction of the domain covered by accepted arcs; a newer request cancels.
    fit_derived_observed(&k.0, &k.1, &mut |f| {
        ctl.set_progress(f as f32);
        !ctl.cancelled()
    })
}

fn compute_psi(
    k: &(AnyCurve, ById<PolylineDerived>),
    _ctl: &JobCtl,
) -> Result<PsiDerived, DerivedError> {
    psi_derived(&k.0, &k.1.0)
}

/// Identity of an `Arc` for cache keys (equal only to itself).
#[derive(Debug, Clone)]
pub struct ById<T>(pub Arc<T>);

impl<T> PartialEq for ById<T> {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// What a curve's view flattening is made for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CanvasView {
    /// The region near the view that is flattened finely (the viewport with a margin).
    pub region: Region,
    /// The flattening tolerance (document units, ≤ 0.1 physical px).
    pub tolerance: f64,
}

/// The cache entry of one curve.
#[derive(Debug)]
pub struct CurveEntry {
    key_curve: AnyCurve,
    key_density: usize,
    /// Smooth overlays.
    pub smooth: Arc<SmoothDerived>,
    /// The curve flattened near the view to the view's tolerance (`None` while the coarse
    /// flattening is fine enough: then that is drawn).
    pub view: Option<Arc<ViewFlattening>>,
    view_key: Option<(CanvasView, usize)>,
    /// The affine arc length polyline.
    pub poly: Slot<PolyKey, PolylineDerived>,
    /// The polyline (the last good one while a background job runs).
    pub polyline: Option<Arc<PolylineDerived>>,
    /// The spline fit.
    pub fit: Slot<(AnyCurve, FitSettings), FitDerived>,
    /// ψ(t1) of the polyline's first piece.
    pub psi: Slot<(AnyCurve, ById<PolylineDerived>), PsiDerived>,
    /// B-spline and Chaikin levels of the polyline.
    pub discrete: Option<Arc<DiscreteExtras>>,
    /// (polyline run, levels) the extras were made for (a run count, not an address: a freed
    /// result's address can be reused by the next).
    discrete_key: Option<(u64, u32)>,
}

impl CurveEntry {
    /// The vertices the canvas draws (NaN separates runs): the view flattening, else the coarse
    /// one.
    pub fn drawn(&self) -> &[DVec2] {
        match &self.view {
            Some(v) => &v.points,
            None => &self.smooth.flattened,
        }
    }

    /// Whether the drawing of this curve is simpler than the view asks for (a vertex budget).
    pub fn simplified(&self) -> bool {
        self.smooth.coarse_simplified || self.view.as_ref().is_some_and(|v| v.simplified)
    }

    /// Whether a background job of this curve is running.
    pub fn pending(&self) -> bool {
        self.poly.pending() || self.fit.pending() || self.psi.pending()
    }
    /// Progress of the background jobs.
    pub fn progress(&self) -> Option<f32> {
        [
            self.poly.progress(),
            self.fit.progress(),
            self.psi.progress(),
        ]
        .into_iter()
        .flatten()
        .reduce(f32::min)
    }
    /// The current fit.
    pub fn fit(&self) -> Option<&FitDerived> {
        self.fit.value.as_deref()
    }
}

/// Counters of what the last updates recomputed (for tests and the status bar).
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct CacheStats {
    /// Smooth recomputations.
    pub smooth: u64,
}

/// The per-curve cache.
#[derive(Debug, Default)]
pub struct DerivedCache {
    /// Entries, parallel to `doc.curves`.
    pub entries: Vec<Option<CurveEntry>>,
    /// Osculating conic read-out for the selected curve.
    pub osculating: Option<OsculatingReadout>,
    osc_key: Option<(AnyCurve, f64)>,
    /// What was recomputed so far.
    pub stats: CacheStats,
    /// The polyline vertex under the cursor (curve, index), set by the app before `update`.
    pub hovered_vertex: Option<(usize, usize)>,
    /// Discrete osculating conics at the hovered (or chosen) vertex.
    pub discrete_conics: Option<DiscreteConicsReadout>,
    dconic_key: Option<(usize, usize, u64)>,
    /// Where slow computations run.
    pub policy: BackgroundPolicy,
    /// Compute ψ(t1) for this curve (the plot tab is open).
    pub want_psi: Option<usize>,
    /// Compute the fit even when its overlay is off (the Hausdorff plot is open).
    pub want_fit: bool,
    /// Bumped whenever anything in the cache changed.
    pub generation: u64,
    /// The region of the canvas's view with its margin (set by the app before `update`; `None`:
    /// the coarse flattenings only).
    pub view_region: Option<Region>,
}

/// The flattening tolerance for a scale (physical pixels per unit), bucketed to powers of two so
/// that small zoom changes do not re-flatten: ≤ 0.1 px at any scale up to the bucket's top.
pub fn flatten_tolerance(scale: f64) -> f64 {
    let bucket = if scale.is_finite() && scale > 0.0 {
        2f64.powf(scale.log2().ceil())
    } else {
        1.0
    };
    let t = doc_tolerance(0.1, bucket);
    if t.is_finite() { t } else { 1e-3 }
}

impl DerivedCache {
    /// An empty cache.
    pub fn new() -> Self {
        DerivedCache::default()
    }

    /// Brings the cache up to date with `doc` at `scale` physical px per unit; `osc_curve` is
    /// the curve the osculating marker is on. Returns true if anything changed.
    pub fn update(&mut self, doc: &Document, scale: f64, osc_curve: Option<usize>) -> bool {
        let mut changed = false;
        let ov = &doc.overlays;
        let policy = self.policy;
        // Near the view, curves are flattened to 0.1 px at `scale` (bucketed to powers of 2).
        let view = self.view_region.map(|region| CanvasView {
            region,
            tolerance: flatten_tolerance(scale),
        });
        let visible = doc.curves.iter().filter(|c| c.visible).count().max(1);
        let budget = (VIEW_POINT_BUDGET / visible).max(4096);
        self.entries.resize_with(doc.curves.len(), || None);
        for (i, item) in doc.curves.iter().enumerate() {
            let slot = &mut self.entries[i];
            let fresh = match slot {
                Some(e) => e.key_curve != item.curve || e.key_density != ov.comb_density,
                None => true,
            };
            if fresh {
                let smooth = Arc::new(smooth_derived(&item.curve, ov.comb_density));
                self.stats.smooth += 1;
                changed = true;
                match slot {
                    Some(e) => {
                        e.smooth = smooth;
                        e.key_curve = item.curve.clone();
                        e.key_density = ov.comb_density;
                        e.view_key = None;
                    }
                    None => {
                        *slot = Some(CurveEntry {
                            key_curve: item.curve.clone(),
                            key_density: ov.comb_density,
                            smooth,
                            view: None,
                            view_key: None,
                            poly: Slot::default(),
                            polyline: None,
                            fit: Slot::default(),
                            psi: Slot::default(),
                            discrete: None,
                            discrete_key: None,
                        });
                    }
                }
            }
            if let Some(e) = slot.as_mut() {
                // The fine flattening near the view, where a pixel is smaller than the coarse
                // tolerance.
                let want = view
                    .filter(|v| item.visible && v.tolerance < e.smooth.coarse_tol)
                    .map(|v| (v, budget));
                if e.view_key != want {
                    e.view = want.map(|(v, budget)| {
                        let coarse: Vec<(f64, DVec2)> = e
                            .smooth
                            .flattened_t
                            .iter()
                            .copied()
                            .zip(e.smooth.flattened.iter().copied())
                            .collect();
                        Arc::new(flatten_visible(
                            &item.curve,
                            &coarse,
                            e.smooth.coarse_tol,
                            v.tolerance,
                            &v.region,
                            budget,
                        ))
                    });
                    e.view_key = want;
                    changed = true;
                }
            }
            let Some(e) = slot.as_mut() else { continue };
            let active = item.visible;
            // The polyline depends on the curve and its settings; its r values on the samples,
            // which change with the curve only (the flattening tolerance does not move them).
            // (Always computed: the affine curvature plot shows κ^m_i.)
            let poly_want = active.then(|| {
                (
                    item.curve.clone(),
                    doc.polyline.clone(),
                    ById(e.smooth.clone()),
                )
            });
            // Compare without the samples' identity (they follow the curve).
            let poly_want = match (&poly_want, &e.poly.key) {
                (Some(w), Some(k)) if w.0 == k.0 && w.1 == k.1 => Some(k.clone()),
                _ => poly_want,
            };
            // Cost ∝ samples × edges (preprocessing and golden-section constructions).
            let poly_ratio = match (&poly_want, &e.poly.key) {
                (Some(w), Some(k)) => {
                    let cost = |s: &PolylineSettings| {
                        let n = s.edges.max(2) as f64;
                        s.samples.unwrap_or_else(|| default_samples(s.edges)) as f64 * n
                    };
                    cost(&w.1) / cost(&k.1)
                }
                _ => 1.0,
            };
            let undefined = e.smooth.undefined_at.map(|t| DerivedError::Undefined { t });
            changed |= match (&poly_want, &undefined) {
                (Some(w), Some(msg)) => e.poly.fail(w.clone(), msg.clone()),
                _ => e
                    .poly
                    .update(poly_want, policy, poly_ratio, compute_polyline),
            };
            let newest = e.poly.value.clone();
            if e.polyline.as_ref().map(Arc::as_ptr) != newest.as_ref().map(Arc::as_ptr) {
                e.polyline = newest;
                changed = true;
            }
            let fit_want = (active && (ov.fit || self.want_fit))
                .then(|| (item.curve.clone(), doc.fit.clone()));
            // Arc count ∝ ε^(−1/4) (parabolic) or ε^(−1/5) (conic), Cor. 5.2.
            let fit_ratio = match (&fit_want, &e.fit.key) {
                (Some(w), Some(k)) if w.1.kind == k.1.kind && w.1.relative == k.1.relative => {
                    let p = if w.1.kind == FitKind::Parabolic {
                        0.25
                    } else {
                        0.2
                    };
                    (k.1.epsilon / w.1.epsilon).powf(p)
                }
                _ => 1.0,
            };
            changed |= match (&fit_want, &undefined) {
                (Some(w), Some(msg)) => e.fit.fail(w.clone(), msg.clone()),
                _ => e.fit.update(fit_want, policy, fit_ratio, compute_fit),
            };
            let psi_want = match (&e.polyline, self.want_psi) {
                (Some(p), Some(ci)) if ci == i && active => {
                    Some((item.curve.clone(), ById(p.clone())))
                }
                _ => None,
            };
            changed |= e.psi.update(psi_want, policy, 1.0, compute_psi);
            let levels = ov.chaikin_levels.min(8);
            let want_d = e.polyline.as_ref().map(|_| (e.poly.runs, levels));
            if e.discrete_key != want_d {
                e.discrete = e
                    .polyline
                    .as_deref()
                    .map(|p| Arc::new(discrete_extras(p, levels)));
                e.discrete_key = want_d;
                changed = true;
            }
        }
        if self.entries.len() > doc.curves.len() {
            self.entries.truncate(doc.curves.len());
            changed = true;
        }
        // Osculating conic on the chosen curve.
        let osc = osc_curve.and_then(|ci| doc.curves.get(ci).map(|it| (ci, it)));
        match osc {
            Some((ci, it)) if ov.osculating_conic => {
                let key = (it.curve.clone(), ov.osculating_at);
                if self.osc_key.as_ref() != Some(&key)
                    || self.osculating.as_ref().map(|o| o.curve) != Some(ci)
                {
                    let (a, b) = it.curve.domain();
                    let t = a + (b - a) * ov.osculating_at.clamp(0.0, 1.0);
                    let size = self.entries[ci]
                        .as_ref()
                        .map(|e| (e.smooth.bbox.1 - e.smooth.bbox.0).length())
                        .unwrap_or(1.0);
                    self.osculating = Some(osculating_readout(&it.curve, ci, t, size));
                    self.osc_key = Some(key);
                    changed = true;
                }
            }
            _ => {
                if self.osculating.take().is_some() {
                    changed = true;
                }
                self.osc_key = None;
            }
        }
        // Discrete osculating conics at the hovered vertex or the chosen index.
        let want = if ov.discrete_conics {
            match self.hovered_vertex {
                Some((ci, i)) => Some((ci, i)),
                None => osc_curve.map(|ci| (ci, ov.discrete_conic_index)),
            }
        } else {
            None
        };
        let key = want.and_then(|(ci, i)| {
            let e = self.entries.get(ci)?.as_ref()?;
            e.polyline.as_ref()?;
            Some((ci, i, e.poly.runs))
        });
        if key != self.dconic_key {
            self.discrete_conics = key.and_then(|(ci, i, _)| {
                let e = self.entries.get(ci)?.as_ref()?;
                let p = e.polyline.as_ref()?;
                let x = &p.vertices;
                if i == 0 || i + 2 >= x.len() {
                    return None;
                }
                let conics =
                    osculating_conics(&[x[i - 1], x[i], x[i + 1], x[i + 2]], DISCRETE_AAL_TOL)
                        .ok()?;
                let near = 0.5 * (x[i] + x[i + 1]);
                let reach = 1.5 * (e.smooth.bbox.1 - e.smooth.bbox.0).length().max(1e-9);
                let pieces = [conics.inner, conics.outer, conics.middle]
                    .map(|c| sample_conic(&c, near, reach));
                Some(DiscreteConicsReadout {
                    curve: ci,
                    index: i,
                    conics,
                    pieces,
                })
            });
            self.dconic_key = key;
            changed = true;
        }
        if changed {
            self.generation += 1;
        }
        changed
    }

    /// Whether any background job is running.
    pub fn pending(&self) -> bool {
        self.entries.iter().flatten().any(CurveEntry::pending)
    }

    /// Mean progress of the running background jobs.
    pub fn progress(&self) -> Option<f32> {
        let p: Vec<f32> = self
            .entries
            .iter()
            .flatten()
            .filter_map(CurveEntry::progress)
            .collect();
        (!p.is_empty()).then(|| p.iter().sum::<f32>() / p.len() as f32)
    }

    /// The bounding box of all visible curves and their control points.
    pub fn bbox(&self, doc: &Document) -> Option<(DVec2, DVec2)> {
        let mut out: Option<(DVec2, DVec2)> = None;
        for (e, it) in self.entries.iter().zip(&doc.curves) {
            if let (Some(e), true) = (e, it.visible) {
                if e.smooth.flattened.is_empty() {
                    continue;
                }
                let (mut lo, mut hi) = e.smooth.bbox;
                for p in it.curve.control_points().iter().filter(|p| p.is_finite()) {
                    lo = lo.min(*p);
                    hi = hi.max(*p);
                }
                out = Some(match out {
                    Some((a, b)) => (a.min(lo), b.max(hi)),
                    None => (lo, hi),
                });
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::time::Duration;

    static CALLS: [AtomicUsize; 8] = [const { AtomicUsize::new(0) }; 8];

    /// Sleeps `k.0` ms, counts the call for `k.1`, returns `k.1`.
    fn slow(k: &(u64, usize), _: &JobCtl) -> Result<usize, DerivedError> {
        CALLS[k.1].fetch_add(1, Ordering::SeqCst);
        std::thread::sleep(Duration::from_millis(k.0));
        Ok(k.1)
    }

    fn wait(s: &mut Slot<(u64, usize), usize>, key: (u64, usize)) {
        let t0 = Instant::now();
        while s.pending() {
            assert!(t0.elapsed().as_secs() < 20, "the job never finished");
            std::thread::sleep(Duration::from_millis(1));
            s.update(Some(key), BackgroundPolicy::Always, 1.0, slow);
        }
    }

    #[test]
    fn a_busy_slot_queues_only_the_newest_request() {
        let mut s: Slot<(u64, usize), usize> = Slot::default();
        s.update(Some((150, 1)), BackgroundPolicy::Always, 1.0, slow);
        assert!(s.pending());
        s.update(Some((0, 2)), BackgroundPolicy::Always, 1.0, slow);
        s.update(Some((0, 3)), BackgroundPolicy::Always, 1.0, slow);
        wait(&mut s, (0, 3));
        assert_eq!(s.value.as_deref(), Some(&3));
        assert_eq!(CALLS[1].load(Ordering::SeqCst), 1);
        assert_eq!(
            CALLS[2].load(Ordering::SeqCst),
            0,
            "a request superseded while queued never runs"
        );
        assert_eq!(CALLS[3].load(Ordering::SeqCst), 1);
        assert_eq!(s.runs, 1, "job 1's late result was dropped");
    }

    #[test]
    fn auto_policy_moves_slow_or_costlier_work_to_the_worker() {
        let mut s: Slot<(u64, usize), usize> = Slot::default();
        s.update(Some((0, 4)), BackgroundPolicy::Auto, 1.0, slow);
        assert_eq!(s.value.as_deref(), Some(&4), "quick work is done at once");
        assert!(!s.pending());
        s.last_ms = 5.0;
        s.update(Some((0, 5)), BackgroundPolicy::Auto, 1.0, slow);
        assert_eq!(s.value.as_deref(), Some(&5));
        s.last_ms = 5.0;
        // Twice the cost of a 5 ms run exceeds the 8 ms budget: the worker takes it, the last
        // good value stays meanwhile.
        s.update(Some((30, 6)), BackgroundPolicy::Auto, 2.0, slow);
        assert!(s.pending());
        assert_eq!(s.value.as_deref(), Some(&5));
        wait(&mut s, (30, 6));
        assert_eq!(s.value.as_deref(), Some(&6));
    }

    #[test]
    fn an_error_replaces_the_value_by_its_message() {
        fn fails(_: &u8, _: &JobCtl) -> Result<u8, DerivedError> {
            Err(DerivedError::NoPolylinePiece)
        }
        fn ok(k: &u8, _: &JobCtl) -> Result<u8, DerivedError> {
            Ok(*k)
        }
        let mut s: Slot<u8, u8> = Slot::default();
        s.update(Some(1), BackgroundPolicy::Never, 1.0, ok);
        s.update(Some(2), BackgroundPolicy::Never, 1.0, fails);
        assert!(s.value.is_none());
        assert_eq!(s.error, Some(DerivedError::NoPolylinePiece));
        s.update(Some(3), BackgroundPolicy::Never, 1.0, ok);
        assert_eq!(s.value.as_deref(), Some(&3));
        assert!(s.error.is_none());
        s.update(None, BackgroundPolicy::Never, 1.0, ok);
        assert!(s.value.is_none() && s.error.is_none());
    }
}

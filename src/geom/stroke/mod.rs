//! From a freehand stroke (noisy pointer samples) to curves: the pencil pipeline of issue 7.
//!
//! [`fit_stroke`] is the one entry point; it runs these steps:
//!
//! 1. **Cleaning.** Non-finite samples are an error; consecutive samples closer than 1e-9 of the
//!    stroke's extent are merged.
//! 2. **Corners.** Cumulative chord length s_i along the samples; at each sample the turning
//!    angle θ_i = ∠(p_i − p(s_i − w), p(s_i + w) − p_i) over a window w
//!    ([`StrokeOptions::corner_window`]). Runs of samples with |θ_i| above
//!    [`StrokeOptions::corner_angle`] give one corner each, at their largest |θ| (non-maximum
//!    suppression). A smooth curve of curvature κ turns by about κ w over the window and the
//!    noise σ adds about 2σ/w, so corners are those with θ well above both.
//! 3. **Smoothing (per corner-free run).** A penalised least-squares cubic B-spline (a
//!    "P-spline", Eilers & Marx 1996) on clamped uniform knots of spacing h in the chord-length
//!    parameter t: minimise
//!
//!    Σ_i |f(t_i) − p_i|² + λ Σ_j w_j |Δ⁴c_j|² (+ λ Σ_j v_j |Δ³c_j|² over stiffened lobes),
//!
//!    with c_j the control points and Δ^q the q-th difference ([`PENALTY_ORDER`] = 4). On
//!    uniform knots Σ|Δ⁴c_j|² is a discrete ∫|f''''|²; for t close to arc length
//!    f'''' = (κ'' − κ³) N − 3κκ' T, so the penalty acts on the change of curvature, and its
//!    high-frequency cut-off is sharper than that of Δ³ (whose |f'''|² = κ'² + κ⁴ also shrinks
//!    tight bends: with Δ³ the bias at a bend of radius ≈ 30 reached 3 units for a tolerance of
//!    1, against 2 with Δ⁴). The least-squares problem is banded and solved by Givens QR of the
//!    stacked rows taken in order of their first column (condition of the design, not its
//!    square; O(n) per λ). λ is chosen by regula falsi (Illinois) on ln RMS against log λ
//!    so that the residual RMS √(mean |f(t_i) − p_i|²) equals the smoothing tolerance
//!    ([`StrokeOptions::smoothing_tolerance`]; the residual is monotone in λ; when even the
//!    largest λ, 1e12 relative to the traces, leaves a smaller residual, that one is used). Then
//!    the samples' parameters are corrected by Newton steps of the foot-point projection
//!    (Schneider-style reparametrisation, [`REPARAM_ROUNDS`] rounds) and λ is chosen again. A
//!    run end that meets a corner is constrained to the corner sample; a free stroke end is
//!    trimmed to the foot point of the first/last sample (the end spans otherwise run on past
//!    the stroke, penalty only).
//! 4. **No spurious inflections.** The run's inflections (the core's
//!    [`super::critical::inflections`]) cut it into lobes; a lobe whose height over its chord is
//!    below the smoothing tolerance is noise, not shape (also a lobe between an end and the
//!    first inflection): the weights w_j over the lobe are multiplied by [`LOBE_STIFFENING`],
//!    the parabola penalty v_j is switched on there (and multiplied likewise on later rounds),
//!    and the run is refitted with the same λ, up to [`MAX_LOBE_ROUNDS`] times. The Δ³ null
//!    space is the parabolas, which have no inflection, so the lobe flattens out.
//! 5. **Critical points.** The runs' cubic segments form one [`Path`] (corners are its corner
//!    joints); its inflections (without the corner joints, where the curvature changes sign
//!    across a corner) and sextactic points come from [`super::critical`].
//!
//! From a [`StrokeFit`] the outputs are: the cubic [`Path`] itself ([`StrokeFit::path`]); the
//! curvature-continuous quadratic B-splines ([`stroke_bspline`]: per corner-free run an affine
//! arc length polyline as control polygon, Käferböck section 4 with 4.4 at inflections); the
//! optimal parabolic/conic spline within ε ([`stroke_output`], `geom::conic_spline`). The
//! B-spline's control vertices lie on a *vertex curve* just outside the smooth curve, so that
//! the B-spline itself (not its polygon) follows the curve to O(Δ⁴) (see `output.rs`).
//!
//! Units: everything is in the stroke's units (the editor converts its pixel tolerances).

use crate::geom::numeric::tolerance::STROKE_MERGE;
use glam::DVec2;

use super::bezier::Bezier;
use super::critical::sextactic_points;
use super::curve::ParamCurve;
use super::error::{GeomError, Invalid, NonFinite};
use super::path::Path;

mod band;
mod distance;
mod output;
mod refine;
mod run;
mod spline;
pub use distance::hausdorff_distance;
pub use output::{
    RunBSpline, StrokeBSpline, StrokeError, StrokeOutput, StrokeOutputKind, stroke_bspline,
    stroke_output,
};
use run::{RunFit, fit_run};

/// Order of the difference penalty.
/// Order of the difference penalty.
pub const PENALTY_ORDER: usize = 4;
/// Rounds of foot-point reparametrisation after the chord-length fit.
pub const REPARAM_ROUNDS: usize = 2;
/// Factor applied to the penalty weights over a lobe judged to be noise.
pub const LOBE_STIFFENING: f64 = 10.0;
/// Most rounds of lobe stiffening per run.
pub const MAX_LOBE_ROUNDS: usize = 12;

/// One pointer sample: position (stroke units) and time stamp (seconds; only its order is used,
/// samples must be given in drawing order).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StrokeSample {
    /// Position.
    pub pos: DVec2,
    /// Time stamp in seconds.
    pub time: f64,
}

/// Settings of [`fit_stroke`] (all lengths in the stroke's units).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StrokeOptions {
    /// Target residual RMS of the smooth curve against the samples (> 0); also the lobe height
    /// below which a pair of inflections is noise.
    pub smoothing_tolerance: f64,
    /// Turning angle (radians, in (0, π)) over the corner window above which a corner is kept.
    pub corner_angle: f64,
    /// Half-width w (arc length) of the corner window (> 0).
    pub corner_window: f64,
    /// Knot spacing h of the smoothing spline; `None`: max(3 × mean sample spacing,
    /// 6 × smoothing tolerance) (the penalty, not the knots, sets the smoothness; finer knots
    /// only cost time).
    pub knot_spacing: Option<f64>,
}

impl Default for StrokeOptions {
    /// 1 unit smoothing, corners above 60° over a 10 unit window, automatic knots.
    fn default() -> Self {
        Self {
            smoothing_tolerance: 1.0,
            corner_angle: std::f64::consts::FRAC_PI_3,
            corner_window: 10.0,
            knot_spacing: None,
        }
    }
}

/// One corner-free run of the fit.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StrokeRun {
    /// The run's smooth curve (cubic segments, C2 inside the run).
    pub path: Path,
    /// Its parameter range in [`StrokeFit::path`] (segment indices).
    pub span: (f64, f64),
    /// Indices (into the cleaned samples) of the run's first and last sample.
    pub samples: (usize, usize),
    /// The smoothing weight λ chosen (relative to the trace of BᵀB over that of DᵀD).
    pub lambda: f64,
    /// Achieved residual RMS (distance from each sample to its foot point on the curve).
    pub residual_rms: f64,
    /// Lobes stiffened as noise.
    pub lobes_removed: usize,
}

/// The result of [`fit_stroke`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StrokeFit {
    /// The whole smooth curve: the runs' segments in order, corners as joints.
    pub path: Path,
    /// The corner-free runs.
    pub runs: Vec<StrokeRun>,
    /// Parameters of the corners in `path` (joints between runs).
    pub corners: Vec<f64>,
    /// Inflections of `path` (not counting corners), sorted.
    pub inflections: Vec<f64>,
    /// Sextactic points of `path`, sorted.
    pub sextactic_points: Vec<f64>,
    /// The cleaned samples the fit used.
    pub samples: Vec<DVec2>,
}

/// Corner sample indices (see the module docs, step 2).
fn find_corners(pts: &[DVec2], s: &[f64], opts: &StrokeOptions) -> Vec<usize> {
    let n = pts.len();
    let w = opts.corner_window;
    let mut theta = vec![0.0f64; n];
    let (mut a, mut b) = (0usize, 0usize);
    for i in 0..n {
        while a + 1 < i && s[a + 1] <= s[i] - w {
            a += 1;
        }
        if b < i {
            b = i;
        }
        while b < n && s[b] < s[i] + w {
            b += 1;
        }
        if s[i] - s[a] < w || b >= n {
            continue;
        }
        let d1 = pts[i] - pts[a];
        let d2 = pts[b] - pts[i];
        theta[i] = d1.perp_dot(d2).atan2(d1.dot(d2)).abs();
    }
    let mut corners = Vec::new();
    let mut i = 0;
    while i < n {
        if theta[i] > opts.corner_angle {
            let mut best = i;
            let mut j = i;
            while j < n && (theta[j] > opts.corner_angle || s[j] - s[best] < w) {
                if theta[j] > theta[best] {
                    best = j;
                }
                j += 1;
                if j < n && theta[j] <= opts.corner_angle && s[j] - s[best] >= w {
                    break;
                }
            }
            // Keep at least a few samples in every run.
            if best >= 4 && best + 4 < n && corners.last().is_none_or(|&c| best >= c + 4) {
                corners.push(best);
            }
            i = j.max(i + 1);
        } else {
            i += 1;
        }
    }
    corners
}

/// Fits a smooth curve with corners to a freehand stroke (the pipeline in the module docs).
///
/// Errors: a non-finite sample or option, options out of range (tolerance or window ≤ 0,
/// corner angle outside (0, π)) ([`GeomError::NonFinite`] / [`GeomError::Invalid`]); fewer than
/// 4 distinct samples or a stroke of zero length ([`GeomError::Invalid`] /
/// [`GeomError::Degenerate`]). A straight stroke gives straight cubic segments (no inflections).
pub fn fit_stroke(samples: &[StrokeSample], opts: &StrokeOptions) -> Result<StrokeFit, GeomError> {
    check_options(opts)?;
    let pts = clean_samples(samples)?;
    let mut s = Vec::with_capacity(pts.len());
    s.push(0.0);
    for w in pts.windows(2) {
        let last = *s.last().unwrap_or(&0.0);
        s.push(last + (w[1] - w[0]).length());
    }
    let total = *s.last().unwrap_or(&0.0);
    let spacing = total / (pts.len() - 1) as f64;
    let corners = find_corners(&pts, &s, opts);

    let mut cuts = vec![0usize];
    cuts.extend(&corners);
    cuts.push(pts.len() - 1);
    let mut runs = Vec::new();
    let mut segs: Vec<Bezier> = Vec::new();
    let mut corner_params = Vec::new();
    // The runs' inflections (the whole path's, but for the curvature sign changes at corners).
    let mut infl: Vec<f64> = Vec::new();
    for (k, w) in cuts.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        let fix_start = (k > 0).then_some(pts[a]);
        let fix_end = (k + 2 < cuts.len()).then_some(pts[b]);
        let RunFit {
            segments: bz,
            inflections: run_infl,
            lambda,
            rms,
            removed: lobes,
        } = fit_run(&pts[a..=b], fix_start, fix_end, opts, spacing)?;
        let t0 = segs.len() as f64;
        infl.extend(run_infl.iter().map(|&t| t + t0));
        if k > 0 {
            corner_params.push(t0);
        }
        segs.extend(bz.iter().cloned());
        runs.push(StrokeRun {
            path: Path::from_beziers(bz, false)?,
            span: (t0, segs.len() as f64),
            samples: (a, b),
            lambda,
            residual_rms: rms,
            lobes_removed: lobes,
        });
    }
    let path = Path::from_beziers(segs, false)?;
    let span = path.domain().1;
    let near_corner = |t: f64| {
        corner_params
            .iter()
            .any(|&c| (c - t).abs() < STROKE_MERGE * span)
    };
    infl.retain(|&t| !near_corner(t));
    let sext: Vec<f64> = sextactic_points(&path)
        .into_iter()
        .filter(|&t| !near_corner(t))
        .collect();
    Ok(StrokeFit {
        path,
        runs,
        corners: corner_params,
        inflections: infl,
        sextactic_points: sext,
        samples: pts,
    })
}

/// The options' values in range ([`fit_stroke`]'s errors).
fn check_options(opts: &StrokeOptions) -> Result<(), GeomError> {
    for (name, v) in [
        ("smoothing_tolerance", opts.smoothing_tolerance),
        ("corner_angle", opts.corner_angle),
        ("corner_window", opts.corner_window),
    ] {
        if !v.is_finite() {
            return Err(NonFinite::Value { name, value: v }.into());
        }
    }
    if opts.smoothing_tolerance <= 0.0 {
        return Err(Invalid::Tolerance {
            name: "smoothing tolerance",
            allowed: "> 0",
            value: opts.smoothing_tolerance,
        }
        .into());
    }
    if opts.corner_window <= 0.0 {
        return Err(Invalid::OutOfRange {
            name: "corner window",
            allowed: "> 0",
            value: opts.corner_window,
        }
        .into());
    }
    if !(opts.corner_angle > 0.0 && opts.corner_angle < std::f64::consts::PI) {
        return Err(Invalid::OutOfRange {
            name: "corner angle",
            allowed: "in (0, π)",
            value: opts.corner_angle,
        }
        .into());
    }
    if let Some(h) = opts.knot_spacing
        && !(h.is_finite() && h > 0.0)
    {
        return Err(Invalid::OutOfRange {
            name: "knot spacing",
            allowed: "finite and > 0",
            value: h,
        }
        .into());
    }
    Ok(())
}

/// The samples' positions, consecutive ones closer than 1e-9 of the stroke's extent merged
/// (step 1); at least 4 must remain.
fn clean_samples(samples: &[StrokeSample]) -> Result<Vec<DVec2>, GeomError> {
    if let Some((i, s)) = samples
        .iter()
        .enumerate()
        .find(|(_, s)| !s.pos.is_finite() || !s.time.is_finite())
    {
        return Err(NonFinite::StrokeSample {
            index: i,
            point: s.pos,
            time: s.time,
        }
        .into());
    }
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for s in samples {
        lo = lo.min(s.pos);
        hi = hi.max(s.pos);
    }
    let extent = if samples.is_empty() {
        0.0
    } else {
        (hi - lo).length()
    };
    let mut pts: Vec<DVec2> = Vec::with_capacity(samples.len());
    for s in samples {
        if pts
            .last()
            .is_none_or(|q| (s.pos - *q).length() > STROKE_MERGE * extent)
        {
            pts.push(s.pos);
        }
    }
    if pts.len() < 4 {
        return Err(Invalid::TooFew {
            what: "a stroke",
            items: "distinct samples",
            needed: 4,
            got: pts.len(),
        }
        .into());
    }
    Ok(pts)
}

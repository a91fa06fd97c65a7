//! Optimal parabolic and conic splines within a Hausdorff tolerance (Ghosh–Petitjean–Vegter).
//!
//! The curve is split at path joints (corners where the tangent jumps), cusps and inflections,
//! then into affine spirals at the sextactic points (dk/dr = 0). On each affine spiral the arcs
//! are found one after another from the start: the next breakpoint is the farthest end t whose
//! optimal bitangent arc over [t_i, t] is within ε. By Prop. 3.4 (and its parabolic remark) that
//! distance increases with t, so the end is found by a bracketed search in y = ln(h/ε) against
//! x = ln(t − t_i): the whole remaining piece (first when it is not much longer than the previous
//! arc), the previous arc's span, then inverse quadratic interpolation / secant steps aimed just
//! inside ε, with regula falsi (Illinois) or bisection as the safeguard; the breakpoint is within
//! ~1e-9 of its span of the root. Parabolic searches steer by quick trials (the displacement at
//! its extrema only, found from those of the neighbouring trial) and certify the breakpoint with
//! the full trial, which must agree (else that arc is searched again by full trials).
//!
//! * **Parabolic**: the bitangent parabola is unique (μ = μ_p of [`super::conic_arc`]); infeasible
//!   when the piece turns by π or more.
//! * **Conic**: the optimal member of the pencil L0 L2 − μ M² = 0 is the one whose displacement
//!   equioscillates, max d = −min d (Cor. 3.3), solved for μ by Brent's method to ~1e-14
//!   relative; conic types vary along the spline. Infeasible when the piece turns by 2π or more.
//!
//! Every arc carries its two-sided Hausdorff distance ([`super::hausdorff::arc_hausdorff`]); the
//! spline carries the maximum and the count, and the complexity predicted by Cor. 5.2:
//! N_par = c1 ∫ |k|^(1/4) κ^(5/12) ds ε^(−1/4), c1 = 128^(−1/4), and
//! N_con = c2 ∫ |k'|^(1/5) κ^(2/5) ds ε^(−1/5), c2 = (2000 √5)^(−1/5), k' = dk/dr, per affine
//! spiral piece and summed (real and rounded up per piece).
//!
//! The parts, one idea a file: [`split`] (the split points and straight pieces, §2.5),
//! [`trial`] (the optimal bitangent parabolic and conic arcs of a trial end, §3, Cor. 3.3),
//! [`search`] (the breakpoint search, Prop. 3.4 and §4), [`predict`] (the complexity, Cor. 5.2).

mod predict;
mod search;
mod split;
mod trial;

use glam::DVec2;

use super::conic_arc::ConicArc;
use super::curve::ParamCurve;
use super::error::{Degenerate, GeomError, Invalid, NonFinite};
use super::hausdorff::{Extrema, HausdorffMethod, arc_hausdorff};

pub use super::fast_bezier::FastBezier;
pub use super::numeric::tanh_sinh;
pub use predict::{c1, c2, predict_piece};
pub use search::{fit_piece, repeat_final_trial};
pub use split::{split_points, split_points_with};
pub use trial::optimal_arc;

use super::numeric::tolerance::{PARAM_ROUNDING, SIZE_ROUNDING};
use search::fit_piece_into;
use split::{is_straight, line_arc, rough_size, split_points_in};

/// Which arcs the spline uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SplineKind {
    /// Parabolic arcs only.
    Parabolic,
    /// Conic arcs of any type.
    Conic,
}

/// The tolerance ε.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Tolerance {
    /// ε in the curve's units.
    Absolute(f64),
    /// ε as a fraction of the diagonal of the curve's bounding box.
    Relative(f64),
}

/// Why the curve was split at a parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BreakReason {
    /// Start of the domain.
    Start,
    /// End of the domain.
    End,
    /// A path joint where the tangent direction jumps.
    Corner,
    /// A path joint with a continuous tangent.
    Joint,
    /// f' = 0.
    Cusp,
    /// The curvature changes sign.
    Inflection,
    /// dk/dr changes sign (Ghosh–Petitjean–Vegter §2.5).
    Sextactic,
}

/// A split point of the curve.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Breakpoint {
    /// Parameter.
    pub t: f64,
    /// Why.
    pub reason: BreakReason,
}

/// The affine type of an arc of the spline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ArcType {
    /// Parabolic arc.
    Parabola,
    /// Elliptic arc.
    Ellipse,
    /// Hyperbolic arc.
    Hyperbola,
    /// Straight segment (straight pieces of the curve).
    Line,
}

/// The control point and weight of an arc's rational quadratic Bézier (p0, p1, p2; 1, w, 1).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BezierInfo {
    /// Control point.
    pub p1: DVec2,
    /// Weight.
    pub w: f64,
}

/// One arc of the spline.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SplineArc {
    /// Affine type.
    #[serde(rename = "type")]
    pub arc_type: ArcType,
    /// Source parameter range start.
    pub t0: f64,
    /// Source parameter range end.
    pub t1: f64,
    /// Start point.
    pub p0: DVec2,
    /// End point.
    pub p2: DVec2,
    /// Unit tangent at p0.
    pub tangent0: DVec2,
    /// Unit tangent at p2.
    pub tangent2: DVec2,
    /// Implicit coefficients [a, b, c, d, e, f] of a x² + 2b xy + c y² + 2d x + 2e y + f = 0
    /// (for a line: the line through p0, p2 as the double line's linear factor in d, e, f).
    pub conic: [f64; 6],
    /// The rational quadratic Bézier where one exists (turning < π).
    pub bezier: Option<BezierInfo>,
    /// Two-sided Hausdorff distance to the curve over [t0, t1].
    pub hausdorff: f64,
    /// Largest positive / negative normal displacement (None for lines and dense fallbacks).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub extrema: Option<Extrema>,
    /// The arc in pencil form (None for lines).
    #[serde(skip)]
    pub arc: Option<ConicArc>,
}

/// An affine spiral piece (or straight piece) between two split points.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SplinePiece {
    /// Start parameter.
    pub t0: f64,
    /// End parameter.
    pub t1: f64,
    /// Why the piece starts here.
    pub start: BreakReason,
    /// Why it ends here.
    pub end: BreakReason,
    /// Whether the piece is straight (one line segment).
    pub straight: bool,
    /// Cor. 5.2 prediction for the piece (real).
    pub predicted: f64,
    /// Arcs used on the piece.
    pub count: usize,
}

/// Predicted arc count (Cor. 5.2): the sum of the real values and the sum of the per-piece values
/// rounded up.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Predicted {
    /// Σ of the per-piece predictions.
    pub real: f64,
    /// Σ of ⌈per-piece prediction⌉.
    pub rounded: usize,
}

/// An optimal spline and its certificate.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ConicSpline {
    /// Parabolic or conic.
    pub kind: SplineKind,
    /// The absolute tolerance ε used.
    pub tolerance: f64,
    /// Number of arcs.
    pub count: usize,
    /// Cor. 5.2 prediction.
    pub predicted: Predicted,
    /// max over arcs of the Hausdorff distance (≤ tolerance).
    pub max_hausdorff: f64,
    /// The split points (with the domain ends).
    pub breaks: Vec<Breakpoint>,
    /// The pieces between split points.
    pub pieces: Vec<SplinePiece>,
    /// The arcs in order.
    pub arcs: Vec<SplineArc>,
}

/// The optimal parabolic spline of `curve` within `tol` (see module docs). Errors: ε ≤ 0 or not
/// finite, a non-finite or degenerate curve (a point, empty domain), or a search that fails.
pub fn optimal_parabolic_spline(
    curve: &impl ParamCurve,
    tol: Tolerance,
) -> Result<ConicSpline, GeomError> {
    spline(
        curve,
        tol,
        SplineKind::Parabolic,
        &SplineOptions::default(),
        &mut |_| true,
    )
}

/// The optimal conic spline of `curve` within `tol` (see module docs). Errors as
/// [`optimal_parabolic_spline`].
pub fn optimal_conic_spline(
    curve: &impl ParamCurve,
    tol: Tolerance,
) -> Result<ConicSpline, GeomError> {
    spline(
        curve,
        tol,
        SplineKind::Conic,
        &SplineOptions::default(),
        &mut |_| true,
    )
}

/// Samples (intervals) for the bounding box that scales a relative tolerance: between samples a
/// curve of bounded curvature overshoots its sampled box by O((span/4096)²) of its size, far
/// below the tolerance's own resolution (ε is a fraction of the size).
const BBOX_SAMPLES: usize = 4096;

/// Bounding box diagonal from a dense sample (extrema refined by the sample density only; used to
/// scale relative tolerances).
fn bbox_diagonal(curve: &impl ParamCurve) -> Result<f64, GeomError> {
    let (a, b) = curve.domain();
    let n = BBOX_SAMPLES;
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for i in 0..=n {
        let t = a + (b - a) * i as f64 / n as f64;
        let p = curve.eval(t);
        if !p.is_finite() {
            return Err(NonFinite::CurvePoint { t, point: p }.into());
        }
        lo = lo.min(p);
        hi = hi.max(p);
    }
    Ok((hi - lo).length())
}

/// Options of [`optimal_spline_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplineOptions {
    /// Compute the Cor. 5.2 prediction per piece (an adaptive integral of k, k', κ: costs more
    /// than the spline itself on short curves such as glyph segments). Without it `predicted` is 0.
    pub predict: bool,
    /// Split at sextactic points (the paper's scheme: affine spirals, where Prop. 3.4 makes the
    /// search exact). Without it the search runs across them: every arc is still certified, but a
    /// breakpoint is only the first end found beyond which the distance exceeds ε.
    pub split_sextactic: bool,
}

impl Default for SplineOptions {
    fn default() -> Self {
        Self {
            predict: true,
            split_sextactic: true,
        }
    }
}

/// The optimal spline of the given kind with options (see module docs; errors as
/// [`optimal_parabolic_spline`]).
pub fn optimal_spline_with(
    curve: &impl ParamCurve,
    tol: Tolerance,
    kind: SplineKind,
    opts: &SplineOptions,
) -> Result<ConicSpline, GeomError> {
    spline(curve, tol, kind, opts, &mut |_| true)
}

/// [`optimal_spline_with`] that reports its progress: `observe(f)` is called before every trial
/// end of the search with the fraction f ∈ [0, 1] of the parameter domain already covered by
/// accepted arcs; when it returns false the computation stops with [`GeomError::Cancelled`] (an
/// editor cancels a fit whose inputs changed this way).
pub fn optimal_spline_observed(
    curve: &impl ParamCurve,
    tol: Tolerance,
    kind: SplineKind,
    opts: &SplineOptions,
    observe: &mut dyn FnMut(f64) -> bool,
) -> Result<ConicSpline, GeomError> {
    spline(curve, tol, kind, opts, observe)
}

fn spline(
    curve: &impl ParamCurve,
    tol: Tolerance,
    kind: SplineKind,
    opts: &SplineOptions,
    observe: &mut dyn FnMut(f64) -> bool,
) -> Result<ConicSpline, GeomError> {
    let (a, b) = curve.domain();
    if !(a.is_finite() && b.is_finite()) {
        return Err(NonFinite::Domain { a, b }.into());
    }
    if b <= a {
        return Err(Invalid::EmptyDomain { a, b }.into());
    }
    let raw = match tol {
        Tolerance::Absolute(e) | Tolerance::Relative(e) => e,
    };
    if !raw.is_finite() {
        return Err(NonFinite::Value {
            name: "tolerance",
            value: raw,
        }
        .into());
    }
    if raw <= 0.0 {
        return Err(Invalid::Tolerance {
            name: "tolerance",
            allowed: "> 0",
            value: raw,
        }
        .into());
    }
    let bern = curve.bernstein_pieces();
    let size = rough_size(curve, bern.as_deref())?;
    if size.is_nan() || size <= 0.0 {
        return Err(Degenerate::SinglePoint.into());
    }
    let eps = match tol {
        Tolerance::Absolute(e) => e,
        Tolerance::Relative(e) => e * bbox_diagonal(curve)?,
    };
    let inner = split_points_in(curve, opts.split_sextactic, bern.as_deref());
    let mut breaks = Vec::with_capacity(inner.len() + 2);
    breaks.push(Breakpoint {
        t: a,
        reason: BreakReason::Start,
    });
    breaks.extend(inner);
    breaks.push(Breakpoint {
        t: b,
        reason: BreakReason::End,
    });
    let mut pieces = Vec::with_capacity(breaks.len());
    let mut arcs = Vec::with_capacity(2 * breaks.len());
    // Polynomial pieces are evaluated as [`FastBezier`]s where every piece can be one.
    let fast = bern.as_deref().filter(|ps| {
        ps.iter()
            .all(|(bz, t0, t1)| FastBezier::accepts(bz.points(), *t0, *t1))
    });
    for w in breaks.windows(2) {
        let (t0, t1) = (w[0].t, w[1].t);
        if t1 - t0 <= PARAM_ROUNDING * (b - a) {
            continue;
        }
        // Polynomial pieces: evaluate the one piece that covers [t0, t1] (its one-sided
        // derivatives at joints, no allocation per evaluation).
        let mid = 0.5 * (t0 + t1);
        let piece_curve = fast
            .and_then(|ps| ps.iter().find(|p| p.1 <= mid && mid <= p.2))
            .and_then(|(bz, p0, p1)| FastBezier::new(bz.points(), *p0, *p1));
        let piece_curve = piece_curve.as_ref();
        let mut obs = |t: f64| observe(((t - a) / (b - a)).clamp(0.0, 1.0));
        let before = arcs.len();
        let fitted = match piece_curve {
            Some(pc) => fit_or_line(pc, t0, t1, kind, eps, size, opts, &mut obs, &mut arcs)?,
            None => fit_or_line(curve, t0, t1, kind, eps, size, opts, &mut obs, &mut arcs)?,
        };
        let Some((predicted, straight)) = fitted else {
            continue;
        };
        pieces.push(SplinePiece {
            t0,
            t1,
            start: w[0].reason,
            end: w[1].reason,
            straight,
            predicted,
            count: arcs.len() - before,
        });
    }
    let real: f64 = pieces.iter().map(|p| p.predicted).sum();
    let rounded: usize = pieces
        .iter()
        .map(|p| {
            if p.straight {
                0
            } else {
                p.predicted.ceil() as usize
            }
        })
        .sum();
    let max_hausdorff = arcs.iter().map(|a| a.hausdorff).fold(0.0f64, f64::max);
    if !max_hausdorff.is_finite() {
        return Err(NonFinite::Computed("Hausdorff distance").into());
    }
    Ok(ConicSpline {
        kind,
        tolerance: eps,
        count: arcs.len(),
        predicted: Predicted { real, rounded },
        max_hausdorff,
        breaks,
        pieces,
        arcs,
    })
}

/// Fit the piece [t0, t1] (a line where it is straight), appending its arcs to `out`: the
/// Cor. 5.2 prediction and whether it is straight, or `None` (nothing appended) for a piece that
/// is a single point (a zero-length segment of a path, as drawing programs write them: `L` to
/// the current point), which has no geometry to approximate.
fn fit_or_line(
    curve: &impl ParamCurve,
    t0: f64,
    t1: f64,
    kind: SplineKind,
    eps: f64,
    size: f64,
    opts: &SplineOptions,
    observe: &mut dyn FnMut(f64) -> bool,
    out: &mut Vec<SplineArc>,
) -> Result<Option<(f64, bool)>, GeomError> {
    let p0 = curve.eval(t0);
    if (1..=8).all(|i| {
        let t = t0 + (t1 - t0) * f64::from(i) / 8.0;
        (curve.eval(t) - p0).length() <= SIZE_ROUNDING * size
    }) {
        return Ok(None);
    }
    if is_straight(curve, t0, t1, size) {
        out.push(line_arc(curve, t0, t1)?);
        return Ok(Some((0.0, true)));
    }
    let p = if opts.predict {
        predict_piece(curve, t0, t1, kind, eps)
    } else {
        0.0
    };
    fit_piece_into(curve, t0, t1, kind, eps, observe, out)?;
    Ok(Some((p, false)))
}

/// The reported Hausdorff distance of an arc recomputed with [`arc_hausdorff`] (normal method with
/// dense fallback) — used to re-certify stored arcs.
pub fn recertify(
    curve: &impl ParamCurve,
    arc: &SplineArc,
) -> Result<(f64, HausdorffMethod), GeomError> {
    match &arc.arc {
        Some(a) => arc_hausdorff(curve, arc.t0, arc.t1, a).map(|r| (r.distance, r.method)),
        None => Ok((arc.hausdorff, HausdorffMethod::Dense)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_has_the_cli_fields() {
        let c = FastBezier::new(
            &[
                DVec2::new(0.0, 0.0),
                DVec2::new(1.0, 2.0),
                DVec2::new(3.0, 2.0),
                DVec2::new(4.0, 0.0),
            ],
            0.0,
            1.0,
        )
        .expect("cubic");
        let s = optimal_parabolic_spline(&c, Tolerance::Relative(1e-4)).expect("ok");
        let v = serde_json::to_value(&s).expect("serialize");
        for key in [
            "count",
            "predicted",
            "max_hausdorff",
            "pieces",
            "breaks",
            "arcs",
        ] {
            assert!(v.get(key).is_some(), "{key}");
        }
        assert!(v["predicted"]["real"].is_f64() && v["predicted"]["rounded"].is_u64());
        let a = &v["arcs"][0];
        for key in [
            "type",
            "t0",
            "t1",
            "p0",
            "p2",
            "tangent0",
            "tangent2",
            "conic",
            "bezier",
            "hausdorff",
        ] {
            assert!(a.get(key).is_some(), "{key}");
        }
        assert_eq!(a["type"], "parabola");
        assert_eq!(a["conic"].as_array().map(|x| x.len()), Some(6));
        assert!(a["bezier"]["p1"].is_array() && a["bezier"]["w"].is_f64());
        assert_eq!(v["count"].as_u64(), Some(s.arcs.len() as u64));
    }
}

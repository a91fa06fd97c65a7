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

use glam::DVec2;

use super::bezier::Bezier;
use super::conic_arc::{ConicArc, EndFrame};
use super::critical::{critical_points_in, is_corner};
use super::curve::{GeomError, ParamCurve, det};
use super::hausdorff::{
    CurveSample, Extrema, HausdorffMethod, PieceGrid, arc_hausdorff, brent_root, dense_hausdorff,
    displacement, normal_extrema, normal_extrema_hinted,
};
use super::invariants::affine_local;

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

/// c1 = 128^(−1/4) (Cor. 5.2).
pub fn c1() -> f64 {
    128f64.powf(-0.25)
}

/// c2 = (2000 √5)^(−1/5) (Cor. 5.2).
pub fn c2() -> f64 {
    (2000.0 * 5f64.sqrt()).powf(-0.2)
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

/// Bounding box diagonal from a dense sample (extrema refined by the sample density only; used to
/// scale relative tolerances).
fn bbox_diagonal(curve: &impl ParamCurve) -> Result<f64, GeomError> {
    let (a, b) = curve.domain();
    let n = 4096;
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for i in 0..=n {
        let p = curve.eval(a + (b - a) * i as f64 / n as f64);
        if !p.is_finite() {
            return Err(GeomError::NonFinite("curve point".into()));
        }
        lo = lo.min(p);
        hi = hi.max(p);
    }
    Ok((hi - lo).length())
}

/// Split points of the curve: joints, cusps, inflections, sextactic points (sorted, with reasons).
pub fn split_points(curve: &impl ParamCurve) -> Vec<Breakpoint> {
    split_points_with(curve, true)
}

/// [`split_points`], optionally without the sextactic points.
pub fn split_points_with(curve: &impl ParamCurve, sextactic: bool) -> Vec<Breakpoint> {
    split_points_in(curve, sextactic, curve.bernstein_pieces().as_deref())
}

/// [`split_points_with`] with the polynomial pieces given (`curve.bernstein_pieces()`).
fn split_points_in(
    curve: &impl ParamCurve,
    sextactic: bool,
    bern: Option<&[(Bezier, f64, f64)]>,
) -> Vec<Breakpoint> {
    let (a, b) = curve.domain();
    let span = b - a;
    let mut out: Vec<Breakpoint> = Vec::new();
    for t in curve.breaks() {
        if t > a && t < b {
            let corner = is_corner(curve, t, 1e-7 * span);
            out.push(Breakpoint {
                t,
                reason: if corner {
                    BreakReason::Corner
                } else {
                    BreakReason::Joint
                },
            });
        }
    }
    let near = |out: &[Breakpoint], t: f64| out.iter().any(|q| (q.t - t).abs() <= 1e-9 * span);
    let (cusp, infl, sext) = critical_points_in(curve, bern, sextactic);
    for t in cusp {
        if t > a && t < b && !near(&out, t) {
            out.push(Breakpoint {
                t,
                reason: BreakReason::Cusp,
            });
        }
    }
    // Straight stretches (D ≡ 0): the sampled sign changes of D and dk/dr there are rounding.
    // (Polynomial pieces are handled exactly by `critical`.)
    let poly = bern.is_some();
    let size = if poly {
        0.0
    } else {
        rough_size(curve, None).unwrap_or(0.0)
    };
    let straight_at = |t: f64| {
        let h = 1e-3 * span;
        !poly && is_straight(curve, (t - h).max(a), (t + h).min(b), size)
    };
    for t in infl {
        if straight_at(t) {
            continue;
        }
        if t > a && t < b && !near(&out, t) {
            out.push(Breakpoint {
                t,
                reason: BreakReason::Inflection,
            });
        }
    }
    for t in sext {
        if straight_at(t) {
            continue;
        }
        if t > a && t < b && !near(&out, t) {
            out.push(Breakpoint {
                t,
                reason: BreakReason::Sextactic,
            });
        }
    }
    out.sort_by(|p, q| p.t.total_cmp(&q.t));
    out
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

/// Size of the curve from 65 samples (largest distance from the start point; 0 for a point).
fn rough_size(
    curve: &impl ParamCurve,
    bern: Option<&[(Bezier, f64, f64)]>,
) -> Result<f64, GeomError> {
    if let Some(pieces) = bern {
        let p0 = pieces.first().and_then(|p| p.0.points().first().copied());
        let p0 = p0.ok_or_else(|| GeomError::Invalid("empty path".into()))?;
        let mut m = 0.0f64;
        for q in pieces.iter().flat_map(|p| p.0.points().iter()) {
            if !q.is_finite() {
                return Err(GeomError::NonFinite("control point".into()));
            }
            m = m.max((*q - p0).length());
        }
        return Ok(m);
    }
    let (a, b) = curve.domain();
    let p0 = curve.eval(a);
    let mut m = 0.0f64;
    for i in 0..=64 {
        let p = curve.eval(a + (b - a) * i as f64 / 64.0);
        if !p.is_finite() {
            return Err(GeomError::NonFinite("curve point".into()));
        }
        m = m.max((p - p0).length());
    }
    Ok(m)
}

fn spline(
    curve: &impl ParamCurve,
    tol: Tolerance,
    kind: SplineKind,
    opts: &SplineOptions,
    observe: &mut dyn FnMut(f64) -> bool,
) -> Result<ConicSpline, GeomError> {
    let (a, b) = curve.domain();
    if !(a.is_finite() && b.is_finite()) || b <= a {
        return Err(GeomError::Invalid(format!(
            "empty or invalid domain [{a}, {b}]"
        )));
    }
    let raw = match tol {
        Tolerance::Absolute(e) | Tolerance::Relative(e) => e,
    };
    if !raw.is_finite() {
        return Err(GeomError::NonFinite("tolerance".into()));
    }
    if raw <= 0.0 {
        return Err(GeomError::Invalid(format!(
            "tolerance must be > 0, got {raw}"
        )));
    }
    let bern = curve.bernstein_pieces();
    let size = rough_size(curve, bern.as_deref())?;
    if size.is_nan() || size <= 0.0 {
        return Err(GeomError::Degenerate("the curve is a single point".into()));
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
        if t1 - t0 <= 1e-12 * (b - a) {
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
        return Err(GeomError::NonFinite("Hausdorff distance".into()));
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
        (curve.eval(t) - p0).length() <= 1e-12 * size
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

/// A Bézier piece of degree ≤ 7 with its derivative control points precomputed: f^(k)(t) by de
/// Casteljau on the k-th hodograph, scaled by (t1 − t0)^(−k) for the parameter t = t0 + u (t1 − t0).
#[derive(Debug, Clone)]
pub struct FastBezier {
    /// Parameter of the piece's start.
    pub t0: f64,
    /// Parameter of the piece's end.
    pub t1: f64,
    hodo: [[DVec2; 8]; 7],
    len: [usize; 7],
}

impl FastBezier {
    /// Whether [`FastBezier::new`] accepts these arguments.
    pub fn accepts(points: &[DVec2], t0: f64, t1: f64) -> bool {
        !(points.is_empty() || points.len() > 8 || t1.is_nan() || t0.is_nan() || t1 <= t0)
    }

    /// `None` for degree > 7, no points, or an empty interval.
    pub fn new(points: &[DVec2], t0: f64, t1: f64) -> Option<Self> {
        if !Self::accepts(points, t0, t1) {
            return None;
        }
        let mut hodo = [[DVec2::ZERO; 8]; 7];
        let mut len = [0usize; 7];
        hodo[0][..points.len()].copy_from_slice(points);
        len[0] = points.len();
        // The k-th hodograph from the (k−1)-th; higher ones of a point are zero (len 0).
        for k in 1..7 {
            let m = len[k - 1];
            if m <= 1 {
                break;
            }
            let d = (m - 1) as f64;
            for i in 0..m - 1 {
                hodo[k][i] = (hodo[k - 1][i + 1] - hodo[k - 1][i]) * d;
            }
            len[k] = m - 1;
        }
        Some(Self { t0, t1, hodo, len })
    }
}

impl ParamCurve for FastBezier {
    fn domain(&self) -> (f64, f64) {
        (self.t0, self.t1)
    }
    #[inline]
    fn jet2(&self, t: f64) -> [DVec2; 3] {
        if self.len[0] == 4 {
            return self.cubic_jet2(t);
        }
        let d = self.derivs(t, 2);
        [d[0], d[1], d[2]]
    }
    fn derivs(&self, t: f64, order: usize) -> super::curve::Derivs {
        let h = self.t1 - self.t0;
        let u = (t - self.t0) / h;
        let mut out = [DVec2::ZERO; super::curve::MAX_DERIV + 1];
        if self.len[0] == 4 && order <= 2 {
            let [p, d1, d2] = self.cubic_jet2(t);
            out[0] = p;
            out[1] = d1;
            out[2] = d2;
            return out;
        }
        let mut scale = 1.0;
        for k in 0..=order.min(super::curve::MAX_DERIV) {
            let n = self.len[k];
            if n == 0 {
                break;
            }
            out[k] = de_casteljau_small(&self.hodo[k], n, u) * scale;
            scale /= h;
        }
        out
    }
}

impl FastBezier {
    /// f, f', f'' of a cubic (glyph outlines): one de Casteljau triangle gives f, and f', f''
    /// from the differences of its second and first levels.
    #[inline]
    fn cubic_jet2(&self, t: f64) -> [DVec2; 3] {
        let h = self.t1 - self.t0;
        let u = (t - self.t0) / h;
        let p = &self.hodo[0];
        let lerp = |a: DVec2, b: DVec2| a + (b - a) * u;
        let (a0, a1, a2) = (lerp(p[0], p[1]), lerp(p[1], p[2]), lerp(p[2], p[3]));
        let (b0, b1) = (lerp(a0, a1), lerp(a1, a2));
        [
            lerp(b0, b1),
            (b1 - b0) * (3.0 / h),
            (a2 - a1 * 2.0 + a0) * (6.0 / (h * h)),
        ]
    }
}

/// The point at u of the Bézier with the first n ≤ 8 of the control points `b` (de Casteljau;
/// unrolled for the degrees of glyph outlines, the same operations in the same order otherwise).
#[inline]
fn de_casteljau_small(b: &[DVec2; 8], n: usize, u: f64) -> DVec2 {
    let lerp = |p: DVec2, q: DVec2| p + (q - p) * u;
    match n {
        1 => b[0],
        2 => lerp(b[0], b[1]),
        3 => {
            let (p0, p1) = (lerp(b[0], b[1]), lerp(b[1], b[2]));
            lerp(p0, p1)
        }
        4 => {
            let (p0, p1, p2) = (lerp(b[0], b[1]), lerp(b[1], b[2]), lerp(b[2], b[3]));
            let (q0, q1) = (lerp(p0, p1), lerp(p1, p2));
            lerp(q0, q1)
        }
        _ => {
            let mut w = *b;
            for level in 1..n {
                for i in 0..n - level {
                    w[i] += (w[i + 1] - w[i]) * u;
                }
            }
            w[0]
        }
    }
}

/// Whether the curve is straight on [t0, t1]: 65 samples within 1e-12 × (curve size) of the
/// chord line.
fn is_straight(curve: &impl ParamCurve, t0: f64, t1: f64, diag: f64) -> bool {
    let p0 = curve.eval(t0);
    let p1 = curve.eval(t1);
    let c = p1 - p0;
    let len = c.length();
    if len == 0.0 {
        return false;
    }
    let u = c / len;
    (0..=64).all(|i| {
        let p = curve.eval(t0 + (t1 - t0) * i as f64 / 64.0);
        det(u, p - p0).abs() <= 1e-12 * diag
    })
}

fn line_arc(curve: &impl ParamCurve, t0: f64, t1: f64) -> Result<SplineArc, GeomError> {
    let p0 = curve.eval(t0);
    let p2 = curve.eval(t1);
    let c = p2 - p0;
    let u = c.normalize_or_zero();
    if u == DVec2::ZERO {
        return Err(GeomError::Degenerate("closed straight piece".into()));
    }
    // Largest distance of the piece from the segment (it is straight to rounding).
    let n = u.perp();
    let h = (0..=64)
        .map(|i| det(u, curve.eval(t0 + (t1 - t0) * i as f64 / 64.0) - p0).abs())
        .fold(0.0f64, f64::max);
    Ok(SplineArc {
        arc_type: ArcType::Line,
        t0,
        t1,
        p0,
        p2,
        tangent0: u,
        tangent2: u,
        conic: [0.0, 0.0, 0.0, 0.5 * n.x, 0.5 * n.y, -n.dot(p0)],
        bezier: None,
        hausdorff: h,
        extrema: None,
        arc: None,
    })
}

/// Cor. 5.2 for one affine spiral piece: c1 ∫|k|^(1/4) |κ|^(5/12) ds ε^(−1/4) (parabolic) or
/// c2 ∫|k'|^(1/5) |κ|^(2/5) ds ε^(−1/5) (conic), by adaptive Gauss–Legendre in the parameter
/// (ds = |f'| dt), by tanh-sinh quadrature ([`tanh_sinh`]: the integrands vanish like |t − t*|^(1/5)
/// at sextactic ends). Non-finite integrand values (at inflection ends) count as 0. A conic arc
/// (k' ≡ 0 up to rounding) gives a tiny, rounding-level value.
pub fn predict_piece(curve: &impl ParamCurve, t0: f64, t1: f64, kind: SplineKind, eps: f64) -> f64 {
    let f = |t: f64| {
        let d = curve.derivs(t, 5);
        let speed = d[1].length();
        let kap = det(d[1], d[2]).abs() / (speed * speed * speed);
        let a = affine_local(&d);
        let v = match kind {
            SplineKind::Parabolic => a.k.abs().powf(0.25) * kap.powf(5.0 / 12.0) * speed,
            SplineKind::Conic => a.dk_dr.abs().powf(0.2) * kap.powf(0.4) * speed,
        };
        if v.is_finite() { v } else { 0.0 }
    };
    let j = tanh_sinh(f, t0, t1, 1e-12);
    match kind {
        SplineKind::Parabolic => c1() * j * eps.powf(-0.25),
        SplineKind::Conic => c2() * j * eps.powf(-0.2),
    }
}

/// ∫_a^b f by tanh-sinh (double exponential) quadrature: t = m + r tanh(π/2 sinh τ), halving the
/// step in τ from 1/2 down to 1/128 until two levels agree to `rel_tol`; robust against algebraic
/// end point singularities, never more than 2·3.2·128 + 1 ≈ 820 evaluations.
pub fn tanh_sinh(f: impl Fn(f64) -> f64, a: f64, b: f64, rel_tol: f64) -> f64 {
    if a == b {
        return 0.0;
    }
    let m = 0.5 * (a + b);
    let r = 0.5 * (b - a);
    let hp = 0.5 * std::f64::consts::PI;
    let tmax = 3.2f64;
    // Contribution of the node pair ±τ (and the centre for τ = 0).
    let node = |tau: f64| -> f64 {
        let u = hp * tau.sinh();
        let ch = u.cosh();
        let w = hp * tau.cosh() / (ch * ch);
        // 1 − tanh(u) = 1 / (e^u cosh u), exact for large u.
        let comp = 1.0 / (u.exp() * ch);
        let (lo, hi) = (a + r * comp, b - r * comp);
        if tau == 0.0 {
            return w * f(m);
        }
        let mut s = 0.0;
        if lo > a && lo < b {
            s += w * f(lo);
        }
        if hi > a && hi < b {
            s += w * f(hi);
        }
        s
    };
    let mut h = 0.5f64;
    let n0 = (tmax / h) as i64;
    let mut sum: f64 = (0..=n0).map(|k| node(k as f64 * h)).sum();
    let mut prev = sum * h * r;
    for _ in 0..6 {
        h *= 0.5;
        let n = (tmax / h) as i64;
        sum += (0..=n)
            .filter(|k| k % 2 == 1)
            .map(|k| node(k as f64 * h))
            .sum::<f64>();
        let cur = sum * h * r;
        if (cur - prev).abs() <= rel_tol * cur.abs() {
            return cur;
        }
        prev = cur;
    }
    prev
}

/// A trial arc over [t0, t] and its distance.
#[derive(Debug, Clone)]
struct Trial {
    arc: ConicArc,
    h: f64,
    extrema: Option<Extrema>,
}

/// The optimal bitangent arc over [t0, t1] of the given kind, or `None` if no admissible arc exists
/// (the piece turns too far or the ends do not bound a convex arc).
pub fn optimal_arc(
    curve: &impl ParamCurve,
    t0: f64,
    t1: f64,
    kind: SplineKind,
) -> Option<(ConicArc, f64, Option<Extrema>)> {
    trial(curve, t0, t1, kind, f64::INFINITY).map(|t| (t.arc, t.h, t.extrema))
}

/// Fill `grid` over [t0, t1] and return its end frame (`None` where the curve is singular at a
/// grid point or the ends do not bound a convex arc).
fn grid_for(curve: &impl ParamCurve, grid: &mut PieceGrid, t0: f64, t1: f64) -> Option<EndFrame> {
    if !grid.fill(curve, t0, t1) {
        return None;
    }
    let f = grid.frame()?;
    // The frame's turning is in (0, 2π); the curve's must agree (it may exceed 2π).
    if !grid.turning_is(&f) {
        return None;
    }
    Some(f)
}

/// The outcome of [`quick_parabolic`].
enum Quick {
    /// The trial's answer: no admissible parabola (it would turn by π or more), or the
    /// displacement at its extrema near the seeds (not a certificate).
    Done(Option<Trial>),
    /// The quick evaluation does not apply here: evaluate the full trial.
    Unknown,
}

/// The parabolic trial over [t0, t1] evaluated only where it matters during the search: the
/// bitangent parabola's displacement d at its local extrema, each found by the secant method on
/// d' from a seed (the relative position u ∈ (0, 1) of an extremum of a neighbouring trial:
/// extrema move little with the end). No grid, no check of the normal method's conditions:
/// the search steers by it, and the breakpoint it finds is certified by the full [`trial`]
/// (which must agree), so a missed extremum costs a repeated search, never a wrong arc. A
/// trial beyond ε by an extremum that exists is beyond ε for the full trial too.
///
/// `start` is the end sample at t0 ([`CurveSample::new_at_end`], shared by the trials of a
/// search).
fn quick_parabolic(
    curve: &impl ParamCurve,
    start: Option<&CurveSample>,
    t1: f64,
    seeds: &[f64],
) -> Quick {
    let (Some(s0), Some(s1)) = (start, CurveSample::new_at_end(curve, t1, -1.0)) else {
        return Quick::Unknown;
    };
    let t0 = s0.t;
    let Ok(f) = EndFrame::new_without_turning(s0.p, s0.tan, s1.p, s1.tan) else {
        return Quick::Unknown;
    };
    if !f.turns_below_pi() {
        return Quick::Done(None);
    }
    // `ConicArc::from_frame(&f, μ_p)`: it admits μ_p exactly when μ_p is finite and positive
    // (the turning being below π).
    let mu_p = f.mu_parabola;
    if !(mu_p.is_finite() && mu_p > 0.0) {
        return Quick::Unknown;
    }
    let arc = ConicArc {
        p0: f.p0,
        p2: f.p2,
        tangent0: f.t0,
        tangent2: f.t2,
        mu: mu_p,
    };
    let span = t1 - t0;
    let at = |t: f64| -> Option<(f64, f64, f64)> {
        let s = CurveSample::new(curve, t)?;
        let (d, dd, _) = displacement(&f, f.mu_parabola, &s)?;
        Some((d, dd, s.kappa))
    };
    let mut ex = Extrema {
        d_max: 0.0,
        t_max: t0,
        d_min: 0.0,
        t_min: t0,
    };
    for &u in seeds {
        if !(u > 0.0 && u < 1.0) {
            return Quick::Unknown;
        }
        let mut ta = t0 + u * span;
        let mut tb = ta + 1e-3 * span * if u < 0.5 { 1.0 } else { -1.0 };
        let (Some((_, ga0, _)), Some((mut d, gb0, mut kappa))) = (at(ta), at(tb)) else {
            return Quick::Unknown;
        };
        let (mut ga, mut gb) = (ga0, gb0);
        let mut converged = false;
        for _ in 0..12 {
            if gb == 0.0 {
                converged = true;
                break;
            }
            if ga == gb {
                break;
            }
            let tc = tb - gb * (tb - ta) / (gb - ga);
            if !(tc > t0 + 1e-3 * span && tc < t1 - 1e-3 * span) {
                break;
            }
            let Some((dc, gc, kc)) = at(tc) else {
                return Quick::Unknown;
            };
            (ta, ga) = (tb, gb);
            (tb, gb, d, kappa) = (tc, gc, dc, kc);
            // d is stationary there: a step of 1e-7 of the span leaves it exact to ~1e-13.
            if (tb - ta).abs() <= 1e-7 * span {
                converged = true;
                break;
            }
        }
        // The normal method's condition at the extremum (the foot is the nearest point).
        if !converged || d * kappa >= 1.0 {
            return Quick::Unknown;
        }
        if d > ex.d_max {
            (ex.d_max, ex.t_max) = (d, tb);
        }
        if d < ex.d_min {
            (ex.d_min, ex.t_min) = (d, tb);
        }
    }
    Quick::Done(Some(Trial {
        arc,
        h: ex.abs_max(),
        extrema: Some(ex),
    }))
}

/// |d| at the middle of [t0, t1] for the bitangent parabola (`None` where there is none or
/// the normal misses it).
fn mid_displacement(curve: &impl ParamCurve, s0: &CurveSample, t1: f64) -> Option<f64> {
    let t0 = s0.t;
    let s1 = CurveSample::new_at_end(curve, t1, -1.0)?;
    let f = EndFrame::new_without_turning(s0.p, s0.tan, s1.p, s1.tan).ok()?;
    if !f.turns_below_pi() {
        return None;
    }
    let s = CurveSample::new(curve, 0.5 * (t0 + t1))?;
    displacement(&f, f.mu_parabola, &s).map(|(d, _, _)| d.abs())
}

/// Relative positions in (0, 1) of a trial's interior displacement extrema over [t0, t1] (the
/// seeds of [`quick_parabolic`]); none where the trial has no extrema.
fn seeds_of(tr: &Trial, t0: f64, t1: f64) -> ([f64; 2], usize) {
    let mut out = [0.0; 2];
    let mut n = 0;
    if let Some(ex) = tr.extrema {
        for (d, t) in [(ex.d_max, ex.t_max), (ex.d_min, ex.t_min)] {
            let u = (t - t0) / (t1 - t0);
            if d != 0.0 && u > 0.0 && u < 1.0 {
                out[n] = u;
                n += 1;
            }
        }
    }
    (out, n)
}

fn trial(curve: &impl ParamCurve, t0: f64, t1: f64, kind: SplineKind, eps: f64) -> Option<Trial> {
    trial_hinted(curve, None, t0, t1, kind, eps, &[])
}

/// [`trial`] with hints for the refinement of the displacement extrema
/// ([`super::hausdorff::normal_extrema_hinted`]; parabolic trials).
fn trial_hinted(
    curve: &impl ParamCurve,
    start: Option<&CurveSample>,
    t0: f64,
    t1: f64,
    kind: SplineKind,
    eps: f64,
    hints: &[f64],
) -> Option<Trial> {
    let mut grid = PieceGrid::blank();
    match kind {
        SplineKind::Parabolic => {
            // As `grid_for` then `turning ≥ π → None`, in the other order and without the
            // turning angle where its comparisons are plain (the parabola needs θ < π; the
            // frame's θ is not read by the measurement).
            if !grid.fill_from(curve, start, t0, t1) {
                return None;
            }
            let f = grid.frame_without_turning()?;
            if !f.turns_below_pi() || !grid.turning_below_pi_is(&f) {
                return None;
            }
            // `ConicArc::from_frame(&f, μ_p)`: it admits μ_p exactly when μ_p is finite and
            // positive (θ < π).
            let mu_p = f.mu_parabola;
            if !(mu_p.is_finite() && mu_p > 0.0) {
                return None;
            }
            let arc = ConicArc {
                p0: f.p0,
                p2: f.p2,
                tangent0: f.t0,
                tangent2: f.t2,
                mu: mu_p,
            };
            Some(measure(curve, &grid, &f, arc, eps, hints))
        }
        SplineKind::Conic => {
            let f = grid_for(curve, &mut grid, t0, t1)?;
            optimal_conic(curve, &grid, &f, eps)
        }
    }
}

fn measure(
    curve: &impl ParamCurve,
    grid: &PieceGrid,
    f: &EndFrame,
    arc: ConicArc,
    eps: f64,
    hints: &[f64],
) -> Trial {
    match normal_extrema_hinted(curve, grid, f, arc.mu, hints) {
        Some(ex) => Trial {
            arc,
            h: ex.abs_max(),
            extrema: Some(ex),
        },
        None => {
            // The direct method is O(n²): a coarse pass first; a trial clearly beyond ε is
            // rejected on it (only accepted arcs need the exact value for their certificate).
            let coarse =
                dense_hausdorff(curve, grid.t0, grid.t1, &arc, 24).unwrap_or(f64::INFINITY);
            let h = if coarse > 2.0 * eps {
                coarse
            } else {
                dense_hausdorff(curve, grid.t0, grid.t1, &arc, 400).unwrap_or(f64::INFINITY)
            };
            Trial {
                arc,
                h,
                extrema: None,
            }
        }
    }
}

/// The equioscillating member of the pencil (Cor. 3.3): sense · (max d + min d) is increasing in
/// μ (raising μ moves the conic towards the chord); its zero is bracketed between pencil members
/// through interior curve points and found by Brent's method.
fn optimal_conic(
    curve: &impl ParamCurve,
    grid: &PieceGrid,
    f: &EndFrame,
    eps: f64,
) -> Option<Trial> {
    let (t0, t1) = (grid.t0, grid.t1);
    let g = |mu: f64| -> f64 {
        if !f.admits(mu) {
            return f64::NAN;
        }
        match normal_extrema(curve, grid, f, mu) {
            Some(ex) => f.sense * (ex.d_max + ex.d_min),
            None => f64::NAN,
        }
    };
    let mu_at = |u: f64| f.mu_through(curve.eval(t0 + (t1 - t0) * u));
    let mid = mu_at(0.5)?;
    let gm = g(mid);
    if gm.is_nan() {
        return fallback_conic(curve, grid, f, eps);
    }
    if gm == 0.0 {
        let arc = ConicArc::from_frame(f, mid).ok()?;
        return Some(measure(curve, grid, f, arc, eps, &[]));
    }
    // Move the intersection point towards the end that changes the sign of g.
    let (mut lo, mut glo, mut hi, mut ghi) = (mid, gm, mid, gm);
    let mut found = false;
    for &u in &[0.25, 0.1, 0.03, 0.01, 0.001, 1e-4] {
        for uu in [u, 1.0 - u] {
            let Some(m) = mu_at(uu) else { continue };
            let gv = g(m);
            if gv.is_nan() {
                continue;
            }
            if gv.signum() != gm.signum() || gv == 0.0 {
                if m < mid {
                    (lo, glo) = (m, gv);
                } else {
                    (hi, ghi) = (m, gv);
                }
                found = true;
            }
        }
        if found {
            break;
        }
    }
    if !found {
        return fallback_conic(curve, grid, f, eps);
    }
    // g is increasing in μ: the bracket [lo, hi] has g(lo) ≤ 0 ≤ g(hi) after ordering.
    if lo == mid && hi == mid {
        return fallback_conic(curve, grid, f, eps);
    }
    if lo == mid {
        glo = gm;
    }
    if hi == mid {
        ghi = gm;
    }
    let mu = brent_root(g, lo, hi, glo, ghi, 1e-15 * lo.abs().max(hi.abs()), 200)?;
    let arc = ConicArc::from_frame(f, mu).ok()?;
    Some(measure(curve, grid, f, arc, eps, &[]))
}

/// Where the normal method does not apply: minimise the direct distance over μ (golden section on
/// log μ between the members through the points at 1% and 99% of the piece).
fn fallback_conic(
    curve: &impl ParamCurve,
    grid: &PieceGrid,
    f: &EndFrame,
    eps: f64,
) -> Option<Trial> {
    let (t0, t1) = (grid.t0, grid.t1);
    let mu_at = |u: f64| f.mu_through(curve.eval(t0 + (t1 - t0) * u));
    let (m1, m2) = (mu_at(0.01)?, mu_at(0.99)?);
    let (a0, b0) = (m1.min(m2).ln(), m1.max(m2).ln());
    // Golden section in ln μ on a distance `h`; returns (ln μ, h).
    let golden = |h: &dyn Fn(f64) -> f64, iterations: usize| -> (f64, f64) {
        let (mut a, mut b) = (a0, b0);
        let r = 0.5 * (5f64.sqrt() - 1.0);
        let mut c = b - r * (b - a);
        let mut d = a + r * (b - a);
        let (mut hc, mut hd) = (h(c), h(d));
        for _ in 0..iterations {
            if hc < hd {
                b = d;
                d = c;
                hd = hc;
                c = b - r * (b - a);
                hc = h(c);
            } else {
                a = c;
                c = d;
                hc = hd;
                d = a + r * (b - a);
                hd = h(d);
            }
        }
        if hc < hd { (c, hc) } else { (d, hd) }
    };
    // First on the coarse direct distance (24 samples a side, O(24²) per μ): it is a lower
    // bound of the true distance (a sup over fewer points), so a best coarse value beyond 2ε
    // proves the trial infeasible without the O(400²) evaluations per μ.
    let coarse = |lm: f64| -> f64 {
        match ConicArc::from_frame(f, lm.exp()) {
            Ok(arc) => dense_hausdorff(curve, t0, t1, &arc, 24).unwrap_or(f64::INFINITY),
            Err(_) => f64::INFINITY,
        }
    };
    let (lm_coarse, h_coarse) = golden(&coarse, 25);
    if h_coarse > 2.0 * eps {
        let arc = ConicArc::from_frame(f, lm_coarse.exp()).ok()?;
        return Some(Trial {
            arc,
            h: h_coarse,
            extrema: None,
        });
    }
    let h = |lm: f64| -> f64 {
        match ConicArc::from_frame(f, lm.exp()) {
            Ok(arc) => arc_hausdorff(curve, t0, t1, &arc)
                .map(|r| r.distance)
                .unwrap_or(f64::INFINITY),
            Err(_) => f64::INFINITY,
        }
    };
    let (lm, _) = golden(&h, 60);
    let mu = lm.exp();
    let arc = ConicArc::from_frame(f, mu).ok()?;
    let rep = arc_hausdorff(curve, t0, t1, &arc).ok()?;
    Some(Trial {
        arc,
        h: rep.distance,
        extrema: rep.extrema,
    })
}

fn spline_arc(t0: f64, t1: f64, tr: &Trial, kind: SplineKind) -> SplineArc {
    let arc = tr.arc;
    // (The implicit form and the Bézier do not need the turning angle.)
    let frame = arc.frame_without_turning();
    let arc_type = match kind {
        SplineKind::Parabolic => ArcType::Parabola,
        SplineKind::Conic => match arc.kind() {
            super::conic::ConicKind::Ellipse => ArcType::Ellipse,
            super::conic::ConicKind::Hyperbola => ArcType::Hyperbola,
            _ => ArcType::Parabola,
        },
    };
    SplineArc {
        arc_type,
        t0,
        t1,
        p0: arc.p0,
        p2: arc.p2,
        tangent0: arc.tangent0,
        tangent2: arc.tangent2,
        conic: arc.implicit_in(&frame).coeffs(),
        bezier: arc
            .rational_quad_in(&frame)
            .map(|q| BezierInfo { p1: q.p1, w: q.w }),
        hausdorff: tr.h,
        extrema: tr.extrema,
        arc: Some(arc),
    }
}

/// Relative parameter accuracy of each breakpoint (of the arc's span).
const BREAK_REL_TOL: f64 = 1e-9;

/// The value of ln(h/ε) the search's secant steps aim at: just inside ε, within the stopping test
/// `ln(h/ε) ≥ −4e-9`, so that a step that lands where it aims ends the search.
const SEARCH_TARGET: f64 = -2e-9;

/// The whole remaining piece is tried first only when it is at most this many times the previous
/// arc's span (a longer one is all but certain to be beyond ε; it is still tried when the search
/// reaches its end).
const WHOLE_FIRST_RATIO: f64 = 1.3;

/// x at y = `target` from the points (x_i, y_i) (at most three, latest last): inverse quadratic
/// interpolation through three, the secant through two, the power law y = p x + c through one.
/// NaN where the y values do not separate the points.
fn interpolate_x(pts: &[(f64, f64)], target: f64, p: f64) -> f64 {
    match *pts {
        [(xa, ya), (xb, yb), (xc, yc)] if ya != yb && yb != yc && ya != yc => {
            xa * (target - yb) / (ya - yb) * (target - yc) / (ya - yc)
                + xb * (target - ya) / (yb - ya) * (target - yc) / (yb - yc)
                + xc * (target - ya) / (yc - ya) * (target - yb) / (yc - yb)
        }
        [.., (xa, ya), (xb, yb)] if ya != yb => xb + (target - yb) * (xb - xa) / (yb - ya),
        [.., (xb, yb)] => xb + (target - yb) / p,
        _ => f64::NAN,
    }
}

/// Fit one affine spiral piece [a, b] from its start (see module docs).
pub fn fit_piece(
    curve: &impl ParamCurve,
    a: f64,
    b: f64,
    kind: SplineKind,
    eps: f64,
) -> Result<Vec<SplineArc>, GeomError> {
    fit_piece_observed(curve, a, b, kind, eps, &mut |_| true)
}

/// [`fit_piece`], calling `observe(t0)` (the start of the arc being searched) before every trial;
/// false stops with [`GeomError::Cancelled`].
fn fit_piece_observed(
    curve: &impl ParamCurve,
    a: f64,
    b: f64,
    kind: SplineKind,
    eps: f64,
    observe: &mut dyn FnMut(f64) -> bool,
) -> Result<Vec<SplineArc>, GeomError> {
    let mut out = Vec::with_capacity(4);
    fit_piece_into(curve, a, b, kind, eps, observe, &mut out)?;
    Ok(out)
}

/// [`fit_piece_observed`], appending the arcs to `out` (on an error some of the piece's arcs may
/// have been appended).
fn fit_piece_into(
    curve: &impl ParamCurve,
    a: f64,
    b: f64,
    kind: SplineKind,
    eps: f64,
    observe: &mut dyn FnMut(f64) -> bool,
    out: &mut Vec<SplineArc>,
) -> Result<(), GeomError> {
    let p = match kind {
        SplineKind::Parabolic => 4.0,
        SplineKind::Conic => 5.0,
    };
    let mut t0 = a;
    let mut prev_span = 0.0f64;
    let min_step = 1e-12 * (b - a);
    // Parabolic searches steer by [`quick_parabolic`] once a trial has given the positions of
    // the displacement extrema (`seeds`: at first the middle, where a parabola's one extremum
    // usually is); the arc found is then certified by the full trial, and searched again with
    // full trials only (`full_only`) where the two disagree.
    let mut seeds = ([0.5f64, 0.0], 1usize);
    let mut full_only = kind != SplineKind::Parabolic;
    while b - t0 > min_step {
        let mut best_certified = true;
        let start = if full_only {
            None
        } else {
            CurveSample::new_at_end(curve, t0, 1.0)
        };
        // lo: feasible (≤ ε), hi: not (known once tested: the whole remaining piece [t0, b] is
        // only tested first when it is not much longer than the previous arc); y = ln(h/ε).
        let mut lo = t0;
        let mut ylo = f64::NEG_INFINITY;
        let mut best: Option<Trial> = None;
        let mut hi = b;
        let mut yhi = f64::INFINITY;
        let mut hi_known = false;
        // Whether hi's verdict is the full trial's (a quick trial's "no parabola" is: the same
        // end frame decides both).
        let mut hi_certified = true;
        // The latest finite evaluations (x, y) = (ln(t − t0), ln(h/ε)), latest last.
        let mut recent = [(f64::NAN, f64::NAN); 3];
        let mut n_recent = 0usize;
        let whole_first = prev_span <= 0.0 || b - t0 <= WHOLE_FIRST_RATIO * prev_span;
        let mut side = 0i32; // +1 lo moved last, −1 hi moved last
        let mut repeat = 0;
        for it in 0..200 {
            let tol = BREAK_REL_TOL * (lo - t0).max(1e-3 * (hi - t0));
            // Done when the bracket is tight, or when the feasible end is already at ε to within
            // a relative 4e-9 (h ∝ span^p: lo is then within ~1e-9 of the span from the root).
            if lo == b || (hi_known && hi - lo <= tol) || ylo >= -4e-9 {
                break;
            }
            let margin = 0.5 * tol;
            let inside = |t: f64| t > lo + margin && (t < hi - margin || (!hi_known && t <= hi));
            // Trial ends: the whole piece, the previous arc's span, then inverse quadratic
            // interpolation of x(y) through the three latest evaluations (the secant through two,
            // the power law h ∝ span^p through one), aimed just below ε so that a step that lands
            // where it aims ends the search; the bracket's regula falsi (Illinois) or bisection
            // where that leaves the bracket, and always after a few steps.
            let mut t = f64::NAN;
            let next_prev = prev_span > 0.0 && t0 + prev_span < hi;
            if it == 0 && whole_first {
                t = b;
            } else if (it == 0 || (it == 1 && whole_first)) && next_prev {
                // Neighbouring arcs have nearly the same span.
                t = t0 + prev_span;
            } else if it < 8 && n_recent > 0 {
                t = t0 + interpolate_x(&recent[3 - n_recent..], SEARCH_TARGET, p).exp();
            }
            if !inside(t) {
                let xl = (lo - t0).ln();
                let xh = (hi - t0).ln();
                t = if !hi_known {
                    // Feasible so far: the power law from lo, or the whole piece.
                    (t0 + (xl + (SEARCH_TARGET - ylo) / p).exp()).min(b)
                } else if !yhi.is_finite() {
                    0.5 * (lo + hi)
                } else if !ylo.is_finite() {
                    t0 + (xh - yhi / p).exp()
                } else {
                    // Illinois: halve the retained end's y when one side moved twice.
                    let (yl, yh) = match (side, repeat >= 1) {
                        (1, true) => (ylo, 0.5 * yhi),
                        (-1, true) => (0.5 * ylo, yhi),
                        _ => (ylo, yhi),
                    };
                    t0 + (xl - yl * (xh - xl) / (yh - yl)).exp()
                };
            }
            if !hi_known && t >= b - margin {
                t = b;
            } else {
                if t.is_nan() || t <= lo + margin {
                    t = lo + margin;
                }
                if t >= hi - margin {
                    t = hi - margin;
                }
            }
            if !observe(t0) {
                return Err(GeomError::Cancelled);
            }
            // The whole piece is usually within ε when it is tried first: where the displacement
            // at its middle is well inside ε, the full trial (the certificate) right away.
            let likely_whole = it == 0
                && t == b
                && start
                    .as_ref()
                    .and_then(|s0| mid_displacement(curve, s0, b))
                    .is_some_and(|d| d <= 0.8 * eps);
            // Once the latest evaluation is within 1e-4 of ε (in ln h), the interpolated step
            // all but always ends the search: take it with the full trial, which certifies it.
            let likely_last = it >= 1 && n_recent > 0 && recent[2].1.abs() < 1e-4;
            let (tr, certified) = if !full_only && seeds.1 > 0 && !likely_whole && !likely_last {
                match quick_parabolic(curve, start.as_ref(), t, &seeds.0[..seeds.1]) {
                    Quick::Done(x) => (x, false),
                    Quick::Unknown => (
                        trial_hinted(curve, start.as_ref(), t0, t, kind, eps, &[]),
                        true,
                    ),
                }
            } else {
                (
                    trial_hinted(curve, start.as_ref(), t0, t, kind, eps, &[]),
                    true,
                )
            };
            if let Some(x) = &tr {
                let s = seeds_of(x, t0, t);
                if s.1 > 0 {
                    seeds = s;
                }
            }
            let ok = tr.as_ref().is_some_and(|x| x.h <= eps);
            let new_side = if ok { 1 } else { -1 };
            repeat = if new_side == side { repeat + 1 } else { 0 };
            side = new_side;
            let y = tr
                .as_ref()
                .map_or(f64::INFINITY, |x| (x.h.max(1e-300 * eps) / eps).ln());
            if y.is_finite() {
                recent.rotate_left(1);
                recent[2] = ((t - t0).ln(), y);
                n_recent = (n_recent + 1).min(3);
            }
            if ok {
                lo = t;
                ylo = y;
                best = tr;
                best_certified = certified;
            } else {
                hi = t;
                yhi = y;
                hi_known = true;
                hi_certified = certified || tr.is_none();
            }
        }
        let Some(mut tr) = best else {
            return Err(GeomError::NoConvergence(format!(
                "no arc from t = {t0} is within ε = {eps}"
            )));
        };
        // A breakpoint that the tight bracket ended (not h(lo) at ε) is maximal by hi's verdict:
        // a quick one is confirmed by the full trial.
        if lo < b && ylo < -4e-9 && !hi_certified {
            if !observe(t0) {
                return Err(GeomError::Cancelled);
            }
            if trial_hinted(curve, start.as_ref(), t0, hi, kind, eps, &[])
                .is_some_and(|x| x.h <= eps)
            {
                full_only = true;
                continue;
            }
        }
        if !best_certified {
            if !observe(t0) {
                return Err(GeomError::Cancelled);
            }
            // Agreement to 1e-9 ε: the same extremum (d itself carries rounding noise of ~1e-12
            // relative from the cancellation in Q_μ(α) on short arcs).
            let (hints, n_hints) = extremum_hints(tr.extrema);
            match trial_hinted(curve, start.as_ref(), t0, lo, kind, eps, &hints[..n_hints]) {
                Some(full) if full.h <= eps && (full.h - tr.h).abs() <= 1e-9 * eps => tr = full,
                _ => {
                    // The quick evaluation missed something: this arc again, by full trials.
                    full_only = true;
                    continue;
                }
            }
        }
        full_only = kind != SplineKind::Parabolic;
        let s = seeds_of(&tr, t0, lo);
        if s.1 > 0 {
            seeds = s;
        }
        if lo - t0 <= min_step {
            return Err(GeomError::NoConvergence(format!("stalled at t = {t0}")));
        }
        out.push(spline_arc(t0, lo, &tr, kind));
        prev_span = lo - t0;
        t0 = lo;
    }
    Ok(())
}

/// Where a trial's nonzero displacement extrema are (the hints of the trial that certifies it).
fn extremum_hints(ex: Option<Extrema>) -> ([f64; 2], usize) {
    let mut out = [0.0; 2];
    let mut n = 0;
    if let Some(e) = ex {
        for (d, t) in [(e.d_max, e.t_max), (e.d_min, e.t_min)] {
            if d != 0.0 {
                out[n] = t;
                n += 1;
            }
        }
    }
    (out, n)
}

/// The full trial that ended the search for `arc` (a fitted arc of `kind` on `curve`), repeated
/// as the search ran it: the grid, the checks of the normal method and the refinement from the
/// arc's extrema (for conic arcs also the equioscillation search). Its distance, `None` for a
/// line or where the trial finds no admissible arc. For timing the certificates apart from the
/// search (`examples/quad_compare.rs`).
pub fn repeat_final_trial(
    curve: &impl ParamCurve,
    arc: &SplineArc,
    kind: SplineKind,
) -> Option<f64> {
    arc.arc.as_ref()?;
    let (hints, n) = extremum_hints(arc.extrema);
    trial_hinted(
        curve,
        None,
        arc.t0,
        arc.t1,
        kind,
        f64::INFINITY,
        &hints[..n],
    )
    .map(|t| t.h)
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
    fn tanh_sinh_handles_end_point_singularities() {
        // ∫_0^1 x^(1/5) dx = 5/6; ∫_{-1}^{2} |x|^(1/4) dx = (4/5)(1 + 2^(5/4)) (interior kink).
        let v = tanh_sinh(|x: f64| x.powf(0.2), 0.0, 1.0, 1e-13);
        assert!((v - 5.0 / 6.0).abs() < 1e-12, "{v}");
        let w = tanh_sinh(|x: f64| x.abs().powf(0.25), -1.0, 0.0, 1e-13)
            + tanh_sinh(|x: f64| x.abs().powf(0.25), 0.0, 2.0, 1e-13);
        assert!((w - 0.8 * (1.0 + 2f64.powf(1.25))).abs() < 1e-11, "{w}");
        let s = tanh_sinh(|x: f64| x.sin(), 0.0, std::f64::consts::PI, 1e-14);
        assert!((s - 2.0).abs() < 1e-13);
    }

    #[test]
    fn fast_bezier_matches_the_core_bezier() {
        let pts = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 3.0),
            DVec2::new(4.0, -1.0),
            DVec2::new(6.0, 2.0),
            DVec2::new(7.5, 0.5),
        ];
        let b = super::super::bezier::Bezier::new(pts.clone()).expect("valid");
        let f = FastBezier::new(&pts, 2.0, 5.0).expect("degree 4");
        for i in 0..=10 {
            let u = i as f64 / 10.0;
            let want = b.derivs(u, 6);
            let got = f.derivs(2.0 + 3.0 * u, 6);
            for k in 0..=6 {
                let scaled = want[k] / 3f64.powi(k as i32);
                assert!(
                    (got[k] - scaled).length() <= 1e-12 * (1.0 + scaled.length()),
                    "{k}"
                );
            }
        }
        assert!(FastBezier::new(&pts, 1.0, 1.0).is_none());
        // Cubics up to f'' take their own path.
        let cubic = pts[..4].to_vec();
        let b = super::super::bezier::Bezier::new(cubic.clone()).expect("valid");
        let f = FastBezier::new(&cubic, -1.0, 1.0).expect("cubic");
        for i in 0..=10 {
            let u = i as f64 / 10.0;
            let want = b.derivs(u, 2);
            let got = f.derivs(-1.0 + 2.0 * u, 2);
            for k in 0..=2 {
                let scaled = want[k] / 2f64.powi(k as i32);
                assert!(
                    (got[k] - scaled).length() <= 1e-13 * (1.0 + scaled.length()),
                    "{k}"
                );
            }
        }
    }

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

    #[test]
    fn repeated_final_trials_reproduce_the_certificates() {
        // Each arc's distance recomputed from scratch (no start sample; Brent where a hint
        // does not bracket) against what the search reported, for both kinds; lines give None.
        let c = FastBezier::new(
            &[
                DVec2::new(0.0, 0.0),
                DVec2::new(30.0, 80.0),
                DVec2::new(110.0, 90.0),
                DVec2::new(140.0, 20.0),
            ],
            0.0,
            1.0,
        )
        .expect("cubic");
        for kind in [SplineKind::Parabolic, SplineKind::Conic] {
            let s = optimal_spline_with(
                &c,
                Tolerance::Absolute(1e-3),
                kind,
                &SplineOptions::default(),
            )
            .expect("spline");
            assert!(s.count >= 3, "{}", s.count);
            for a in &s.arcs {
                let h = repeat_final_trial(&c, a, kind).expect("admissible");
                assert!(
                    (h - a.hausdorff).abs() <= 1e-9 * a.hausdorff,
                    "{h} vs {}",
                    a.hausdorff
                );
            }
        }
        let line = line_arc(&c, 0.0, 1.0).expect("chord");
        assert!(repeat_final_trial(&c, &line, SplineKind::Parabolic).is_none());
    }

    #[test]
    fn quick_parabolic_trial_agrees_with_the_full_trial() {
        // An inflection-free cubic; sub-arcs of several lengths from several starts.
        let c = FastBezier::new(
            &[
                DVec2::new(0.0, 0.0),
                DVec2::new(30.0, 80.0),
                DVec2::new(110.0, 90.0),
                DVec2::new(140.0, 20.0),
            ],
            0.0,
            1.0,
        )
        .expect("cubic");
        let mut compared = 0;
        for &t0 in &[0.0, 0.2, 0.45] {
            let start = CurveSample::new_at_end(&c, t0, 1.0).expect("regular");
            for &len in &[0.02, 0.1, 0.3, 0.5] {
                let t1 = t0 + len;
                let full = trial(&c, t0, t1, SplineKind::Parabolic, 1.0);
                match quick_parabolic(&c, Some(&start), t1, &[0.5]) {
                    Quick::Done(Some(q)) => {
                        let f = full.expect("full trial");
                        // Relative 1e-9 above the rounding floor of d (cancellation in Q_μ(α):
                        // ~1e-16 of the coordinates, amplified on short arcs).
                        assert!(
                            (q.h - f.h).abs() <= 1e-9 * f.h + 1e-14 * 140.0,
                            "[{t0}, {t1}]: quick {} vs full {}",
                            q.h,
                            f.h
                        );
                        compared += 1;
                    }
                    Quick::Done(None) => assert!(full.is_none(), "[{t0}, {t1}]"),
                    Quick::Unknown => {}
                }
            }
        }
        assert!(compared >= 8, "{compared}");
    }

    #[test]
    fn constants() {
        assert!((c1() - 0.297).abs() < 1e-3);
        assert!((c2() - 0.186).abs() < 1e-3);
    }
}

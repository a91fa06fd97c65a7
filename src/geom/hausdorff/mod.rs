//! Two-sided Hausdorff distance between a piece of a curve and a bitangent conic arc.
//!
//! Main method (Ghosh–Petitjean–Vegter §3.2): the *displacement function* d(s) along the curve's
//! unit normals N(s), defined by α(s) + d(s) N(s) ∈ arc. For Q_μ in pencil form (see
//! [`super::conic_arc`]), Q_μ(α + d N) = A d² + B d + C exactly, with
//!
//! ```text
//!     C = Q_μ(α),   B = ∇Q_μ(α)·N = [T0,N] L2 + L0 [T2,N] − 2μ M [ĉ,N],   A = [T0,N][T2,N] − μ [ĉ,N]²,
//! ```
//!
//! and d is the small root d = −2C / (B + sgn(B) √(B² − 4AC)), which stays exact when A → 0 (short
//! arcs). Its derivative follows from differentiating Q_μ(α + d N) = 0:
//! d' = −∇Q_μ(x)·(α' + d N') / ∇Q_μ(x)·N with x = α + d N and N' = −κ |α'| T.
//! Extrema of d are located where d' changes sign on a grid and refined by Brent's method on d',
//! so they are exact to rounding, not to the grid.
//!
//! The Hausdorff distance equals max |d| when every normal meets the arc (once, in order along the
//! arc) and the foot α(s) is the nearest curve point to the arc point (|d| κ < 1): then the map
//! s ↦ α(s) + d(s) N(s) covers the arc, every arc point is |d| from its foot, and every curve point
//! is at most |d| from the arc. Those conditions are checked; where they fail the distance is
//! computed directly by [`dense_hausdorff`] (nearest points by bracketed foot-point
//! refinement on both curves).

use glam::DVec2;

use super::conic_arc::{ConicArc, EndFrame, RationalQuad};
use super::curve::{ParamCurve, det};
use super::error::{Degenerate, GeomError, Invalid, NonFinite};
use super::numeric::brent_root;

mod dense;

pub use dense::{dense_hausdorff, dense_hausdorff_fns};

/// Parameter accuracy of a displacement extremum, relative to the piece's span: d is stationary
/// there, so an error δ in t changes d by O(δ²), 1e-16 of the span squared: below rounding.
const EXTREMUM_T_TOL: f64 = 1e-8;

/// One evaluated curve point with its first-order frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveSample {
    /// Parameter.
    pub t: f64,
    /// α(t).
    pub p: DVec2,
    /// α'(t).
    pub d1: DVec2,
    /// Unit tangent.
    pub tan: DVec2,
    /// Unit normal (tangent rotated by +90°).
    pub nrm: DVec2,
    /// Speed |α'(t)|.
    pub speed: f64,
    /// Signed Euclidean curvature κ = [α', α''] / |α'|³.
    pub kappa: f64,
}

impl CurveSample {
    /// [`CurveSample::new`] at an end of a piece, where α' may vanish (a Bézier control point on
    /// its end point): the unit tangent is then the limit direction side·α''/|α''| (`side` = +1
    /// at the start, −1 at the end), with speed and curvature 0 (only the point and the tangent
    /// of an end sample are used: the arc passes through it).
    pub fn new_at_end(curve: &impl ParamCurve, t: f64, side: f64) -> Option<Self> {
        if let Some(s) = Self::new(curve, t) {
            return Some(s);
        }
        let d = curve.jet2(t);
        let acc = d[2].length();
        if !(d[0].is_finite() && d[1] == DVec2::ZERO && acc > 0.0 && acc.is_finite()) {
            return None;
        }
        let tan = d[2] * (side / acc);
        Some(Self {
            t,
            p: d[0],
            d1: d[1],
            tan,
            nrm: tan.perp(),
            speed: 0.0,
            kappa: 0.0,
        })
    }

    /// Evaluate α, α', α'' at t. `None` where the curve is singular (α' = 0) or not finite.
    #[inline]
    pub fn new(curve: &impl ParamCurve, t: f64) -> Option<Self> {
        let d = curve.jet2(t);
        let speed = d[1].length();
        if !(speed > 0.0 && speed.is_finite() && d[0].is_finite() && d[2].is_finite()) {
            return None;
        }
        let tan = d[1] / speed;
        Some(Self {
            t,
            p: d[0],
            d1: d[1],
            tan,
            nrm: tan.perp(),
            speed,
            kappa: det(d[1], d[2]) / (speed * speed * speed),
        })
    }
}

/// The displacement d(s) and its derivative d'(s) (w.r.t. the curve parameter) of the pencil
/// member μ at a curve sample, with the arc point x = α + d N. `None` if the normal line misses
/// the conic (B² < 4AC) or meets it on the wrong side of the chord.
#[inline]
pub fn displacement(f: &EndFrame, mu: f64, s: &CurveSample) -> Option<(f64, f64, DVec2)> {
    let (l0, l2, m) = f.lines(s.p);
    let g0 = det(f.t0, s.nrm);
    let g2 = det(f.t2, s.nrm);
    let gm = det(f.chord, s.nrm);
    let c = l0 * l2 - mu * m * m;
    let b = g0 * l2 + l0 * g2 - 2.0 * mu * m * gm;
    let a = g0 * g2 - mu * gm * gm;
    let disc = b * b - 4.0 * a * c;
    if disc.is_nan() || disc < 0.0 {
        return None;
    }
    let q = b + b.signum() * disc.sqrt();
    let d = if c == 0.0 {
        0.0
    } else if q == 0.0 {
        return None;
    } else {
        -2.0 * c / q
    };
    let x = s.p + s.nrm * d;
    // The lines are affine: L(α + d N) = L(α) + d [·, N].
    let (x0, x2, xm) = (l0 + d * g0, l2 + d * g2, m + d * gm);
    // Wrong side of the chord (beyond the arc's ends): allow rounding-level violations only.
    if f.sense * xm > 1e-12 * f.chord_len {
        return None;
    }
    // ∇Q(x)·v = L2(x)[T0,v] + L0(x)[T2,v] − 2μ M(x)[ĉ,v]; with α' = |α'| T and d N' = −κ |α'| d T
    // the numerator is ∇Q(x)·T (|α'| − κ |α'| d).
    let grad_dot = |v0: f64, v2: f64, vm: f64| x2 * v0 + x0 * v2 - 2.0 * mu * xm * vm;
    let along = s.speed - s.kappa * s.speed * d;
    let num = along * grad_dot(det(f.t0, s.tan), det(f.t2, s.tan), det(f.chord, s.tan));
    let den = grad_dot(g0, g2, gm);
    let dd = if den != 0.0 { -num / den } else { 0.0 };
    Some((d, dd, x))
}

/// Largest positive and negative displacement of an arc over a curve piece.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Extrema {
    /// max d ≥ 0 (displacement towards the curve's left normal).
    pub d_max: f64,
    /// Where it is attained.
    pub t_max: f64,
    /// min d ≤ 0.
    pub d_min: f64,
    /// Where it is attained.
    pub t_min: f64,
}

impl Extrema {
    /// max |d|.
    pub fn abs_max(&self) -> f64 {
        self.d_max.max(-self.d_min)
    }
}

/// Curve samples over [t0, t1] on a grid of [`GRID_INTERVALS`] intervals refined towards the ends
/// (t_i = t0 + (t1 − t0)(1 − cos(π i / n)) / 2), reused for every member of the pencil.
#[derive(Debug, Clone)]
pub struct PieceGrid {
    /// Start parameter.
    pub t0: f64,
    /// End parameter.
    pub t1: f64,
    /// The samples (first at t0, last at t1).
    pub samples: [CurveSample; GRID_INTERVALS + 1],
}

impl PieceGrid {
    /// Sample the grid (no allocation: every trial arc builds one). `None` if the curve is
    /// singular at a grid point.
    pub fn new(curve: &impl ParamCurve, t0: f64, t1: f64) -> Option<Self> {
        let mut g = Self::blank();
        g.fill(curve, t0, t1).then_some(g)
    }

    /// A grid to be [`PieceGrid::fill`]ed (all samples zero).
    pub fn blank() -> Self {
        let blank = CurveSample {
            t: 0.0,
            p: DVec2::ZERO,
            d1: DVec2::ZERO,
            tan: DVec2::ZERO,
            nrm: DVec2::ZERO,
            speed: 0.0,
            kappa: 0.0,
        };
        Self {
            t0: 0.0,
            t1: 0.0,
            samples: [blank; GRID_INTERVALS + 1],
        }
    }

    /// Sample the grid over [t0, t1] in place (a trial reuses one grid: no copies of the
    /// samples). False if the curve is singular at a grid point (the grid is then unusable).
    pub fn fill(&mut self, curve: &impl ParamCurve, t0: f64, t1: f64) -> bool {
        self.fill_from(curve, None, t0, t1)
    }

    /// [`PieceGrid::fill`] with the start sample given where the caller has it (`start`: the
    /// [`CurveSample::new_at_end`] at t0 with side +1, as the grid would compute it).
    pub fn fill_from(
        &mut self,
        curve: &impl ParamCurve,
        start: Option<&CurveSample>,
        t0: f64,
        t1: f64,
    ) -> bool {
        const N: usize = GRID_INTERVALS;
        // cos(π i / n), tabulated.
        let cos_table = grid_cosines();
        self.t0 = t0;
        self.t1 = t1;
        let first = match start {
            Some(s) if s.t == t0 => Some(*s),
            _ => CurveSample::new_at_end(curve, t0, 1.0),
        };
        let Some(first) = first else {
            return false;
        };
        self.samples[0] = first;
        for i in 1..N {
            let t = t0 + (t1 - t0) * 0.5 * (1.0 - cos_table[i]);
            let Some(s) = CurveSample::new(curve, t) else {
                return false;
            };
            self.samples[i] = s;
        }
        let Some(last) = CurveSample::new_at_end(curve, t1, -1.0) else {
            return false;
        };
        self.samples[N] = last;
        true
    }

    /// Whether the curve's total turning over the piece ([`PieceGrid::turning`]) is the frame's
    /// turning θ ∈ (0, 2π) (to 1e-6), i.e. whether the tangent turns by θ and not by θ + 2πk.
    /// Where every grid step turns in the frame's sense by less than π/2 the turning is
    /// monotone, and the count of quarter turns passed (tangent quadrants relative to T0)
    /// decides: it stays below 4 exactly when the turning stays below 2π. Elsewhere the steps'
    /// angles are summed.
    pub fn turning_is(&self, f: &EndFrame) -> bool {
        let near_whole = || f.turning < 1e-5 || f.turning > std::f64::consts::TAU - 1e-5;
        self.turning_is_by(f, near_whole, || f.turning)
    }

    /// [`PieceGrid::turning_is`] for a frame known to turn by less than π
    /// ([`EndFrame::turns_below_pi`]), possibly without its turning angle
    /// ([`EndFrame::new_without_turning`]): the same decision, with θ < 1e-5 decided by
    /// [`EndFrame::turns_below`] and θ computed only where the steps' sum decides.
    pub fn turning_below_pi_is(&self, f: &EndFrame) -> bool {
        self.turning_is_by(f, || f.turns_below(1e-5), || f.with_turning().turning)
    }

    /// [`PieceGrid::turning_is`] with the frame's θ given lazily: `near_whole` (θ within 1e-5
    /// of 0 or 2π) and `theta` are asked only where needed.
    fn turning_is_by(
        &self,
        f: &EndFrame,
        near_whole: impl FnOnce() -> bool,
        theta: impl FnOnce() -> f64,
    ) -> bool {
        let Some(first) = self.samples.first() else {
            return false;
        };
        let t0 = first.tan;
        // Quadrant of v's angle from T0 in the frame's sense, half-open: [0, π/2) ↦ 0, ….
        let quadrant = |v: DVec2| -> u32 {
            let x = t0.dot(v);
            let y = f.sense * det(t0, v);
            if y >= 0.0 && x > 0.0 {
                0
            } else if x <= 0.0 && y > 0.0 {
                1
            } else if y <= 0.0 && x < 0.0 {
                2
            } else {
                3
            }
        };
        let mut passed = 0u32;
        let mut q = 0u32;
        let mut monotone = true;
        for w in self.samples.windows(2) {
            let (a, b) = (w[0].tan, w[1].tan);
            if !(f.sense * det(a, b) >= 0.0 && a.dot(b) > 0.0) {
                monotone = false;
                break;
            }
            let qb = quadrant(b);
            // A step below π/2 passes at most one quadrant boundary; a step back (rounding at
            // a boundary) leaves the decision to the sum.
            let step = (qb + 4 - q) % 4;
            if step > 1 {
                monotone = false;
                break;
            }
            passed += step;
            q = qb;
        }
        if monotone {
            // The exact sum agrees with θ except near a whole turn (θ within 1e-6 of 0 or 2π),
            // where the sum decides as before.
            if !near_whole() {
                return passed < 4;
            }
        }
        (self.turning().abs() - theta()).abs() <= 1e-6
    }

    /// Total turning of the curve over the piece (sum of the tangent angle steps; exact as long as
    /// no grid step turns by π or more).
    pub fn turning(&self) -> f64 {
        self.samples
            .windows(2)
            .map(|w| det(w[0].tan, w[1].tan).atan2(w[0].tan.dot(w[1].tan)))
            .sum()
    }

    /// The end frame of the piece (`None` if the ends do not bound a convex arc).
    pub fn frame(&self) -> Option<EndFrame> {
        let a = self.samples.first()?;
        let b = self.samples.last()?;
        EndFrame::new(a.p, a.tan, b.p, b.tan).ok()
    }

    /// [`PieceGrid::frame`] without the turning angle ([`EndFrame::new_without_turning`]).
    pub fn frame_without_turning(&self) -> Option<EndFrame> {
        let a = self.samples.first()?;
        let b = self.samples.last()?;
        EndFrame::new_without_turning(a.p, a.tan, b.p, b.tan).ok()
    }
}

/// The extrema of the displacement of pencil member μ over the piece, by the normal method.
/// `None` when the method does not apply: a normal misses the arc, the arc points do not progress
/// monotonically along the arc, or an extremal arc point lies beyond the centre of curvature.
pub fn normal_extrema(
    curve: &impl ParamCurve,
    grid: &PieceGrid,
    f: &EndFrame,
    mu: f64,
) -> Option<Extrema> {
    normal_extrema_hinted(curve, grid, f, mu, &[])
}

/// [`normal_extrema`] with `hints`: parameters near which extrema are expected (from an earlier
/// evaluation of a nearby arc). A hint in a grid interval where d' changes sign replaces the
/// refinement there when d' changes sign within 1e-8 of the span around it (so the result is
/// as accurate as the refinement's); the grid decides where extrema are, as without hints.
pub fn normal_extrema_hinted(
    curve: &impl ParamCurve,
    grid: &PieceGrid,
    f: &EndFrame,
    mu: f64,
    hints: &[f64],
) -> Option<Extrema> {
    let n = grid.samples.len();
    // d' at the grid points (0 at the ends, where the arc meets the curve).
    let mut dds = [0.0f64; GRID_INTERVALS + 1];
    let span = grid.t1 - grid.t0;
    let mut ex = Extrema {
        d_max: 0.0,
        t_max: grid.t0,
        d_min: 0.0,
        t_min: grid.t0,
    };
    let (mut kappa_max, mut kappa_min) = (0.0f64, 0.0f64);
    // The arc points must progress along the arc: their angles φ seen from P0 (from T0, in the
    // arc's sense) must not decrease. Between two points in the closed upper half plane
    // (φ ∈ [0, π]) less than π/2 apart the sign of the cross product decides (it is ≥ 0 iff φ
    // does not decrease); the angles themselves are compared otherwise.
    let angle = |v: DVec2| (f.sense * det(f.t0, v)).atan2(f.t0.dot(v));
    let upper = |w: DVec2| f.sense * det(f.t0, w) >= 0.0;
    let mut prev_v = f.t0; // φ = 0
    let mut prev_upper = upper(prev_v);
    for (i, s) in grid.samples.iter().enumerate().skip(1) {
        let (x, d) = if i == n - 1 {
            (s.p, None)
        } else {
            let (d, dd, x) = displacement(f, mu, s)?;
            dds[i] = dd;
            (x, Some(d))
        };
        let v = x - f.p0;
        let up = upper(v);
        let quick = prev_upper && up && prev_v.dot(v) > 0.0 && f.sense * det(prev_v, v) >= 0.0;
        if !quick && angle(v) < angle(prev_v) - 1e-12 {
            return None;
        }
        prev_v = v;
        prev_upper = up;
        if let Some(d) = d {
            if d > ex.d_max {
                (ex.d_max, ex.t_max, kappa_max) = (d, s.t, s.kappa);
            }
            if d < ex.d_min {
                (ex.d_min, ex.t_min, kappa_min) = (d, s.t, s.kappa);
            }
        }
    }
    // Refine every interior sign change of d' (intervals touching the ends: d' = 0 there).
    for i in 1..n - 2 {
        let (da, a) = (dds[i], grid.samples[i].t);
        let (db, b) = (dds[i + 1], grid.samples[i + 1].t);
        if (da > 0.0 && db <= 0.0) || (da < 0.0 && db >= 0.0) {
            let g = |t: f64| -> f64 {
                match CurveSample::new(curve, t).and_then(|s| displacement(f, mu, &s)) {
                    Some((_, dd, _)) => dd,
                    None => f64::NAN,
                }
            };
            // A hint inside the interval that brackets the root within EXTREMUM_T_TOL of the span
            // (Brent's accuracy here) is taken as it is.
            let hinted = hints
                .iter()
                .copied()
                .find(|&h| h > a && h < b)
                .filter(|&h| {
                    let delta = 0.5 * EXTREMUM_T_TOL * span;
                    let (gl, gr) = (g(h - delta), g(h + delta));
                    gl.signum() == da.signum()
                        && gr.signum() == -da.signum()
                        && gl != 0.0
                        && gr != 0.0
                });
            let t = match hinted {
                Some(h) => h,
                None => brent_root(g, a, b, da, db, EXTREMUM_T_TOL * span, 60)?,
            };
            let s = CurveSample::new(curve, t)?;
            let (d, _, _) = displacement(f, mu, &s)?;
            if d > ex.d_max {
                (ex.d_max, ex.t_max, kappa_max) = (d, t, s.kappa);
            }
            if d < ex.d_min {
                (ex.d_min, ex.t_min, kappa_min) = (d, t, s.kappa);
            }
        }
    }
    // The foot must be the nearest point: the arc point lies before the centre of curvature
    // (κ of the sample where each extremum was found).
    for (d, kappa) in [(ex.d_max, kappa_max), (ex.d_min, kappa_min)] {
        if d != 0.0 && d * kappa >= 1.0 {
            return None;
        }
    }
    Some(ex)
}

/// How a Hausdorff distance was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum HausdorffMethod {
    /// Largest normal displacement (conditions of the module docs verified).
    Normal,
    /// Direct two-sided computation ([`dense_hausdorff`]).
    Dense,
}

/// A certified distance between a curve piece and an arc.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct HausdorffReport {
    /// The two-sided Hausdorff distance.
    pub distance: f64,
    /// The displacement extrema (normal method only).
    pub extrema: Option<Extrema>,
    /// How it was computed.
    pub method: HausdorffMethod,
}

/// Number of grid intervals for the normal method.
pub const GRID_INTERVALS: usize = 20;

/// cos(π i / [`GRID_INTERVALS`]) for i = 0..=GRID_INTERVALS (computed once).
fn grid_cosines() -> &'static [f64; GRID_INTERVALS + 1] {
    static TABLE: std::sync::OnceLock<[f64; GRID_INTERVALS + 1]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let mut c = [0.0; GRID_INTERVALS + 1];
        for (i, v) in c.iter_mut().enumerate() {
            *v = (std::f64::consts::PI * i as f64 / GRID_INTERVALS as f64).cos();
        }
        c
    })
}

/// Two-sided Hausdorff distance between the curve on [t0, t1] and the arc (normal method with the
/// dense method as fallback). Errors for an invalid interval or a singular curve.
pub fn arc_hausdorff(
    curve: &impl ParamCurve,
    t0: f64,
    t1: f64,
    arc: &ConicArc,
) -> Result<HausdorffReport, GeomError> {
    if !(t0.is_finite() && t1.is_finite() && t1 > t0) {
        if !(t0.is_finite() && t1.is_finite()) {
            return Err(NonFinite::Domain { a: t0, b: t1 }.into());
        }
        return Err(Invalid::EmptyDomain { a: t0, b: t1 }.into());
    }
    let grid = PieceGrid::new(curve, t0, t1).ok_or(Degenerate::Singular { t0, t1 })?;
    let f = arc.frame();
    if let Some(ex) = normal_extrema(curve, &grid, &f, arc.mu) {
        return Ok(HausdorffReport {
            distance: ex.abs_max(),
            extrema: Some(ex),
            method: HausdorffMethod::Normal,
        });
    }
    Ok(HausdorffReport {
        distance: dense_hausdorff(curve, t0, t1, arc, 400)?,
        extrema: None,
        method: HausdorffMethod::Dense,
    })
}

/// The arc as rational quadratic pieces: itself where it turns by less than π, else split at the
/// middle ray into two arcs that do (each less than half of the ellipse).
pub fn rational_pieces(arc: &ConicArc) -> Result<Vec<RationalQuad>, GeomError> {
    if let Some(q) = arc.rational_quad() {
        return Ok(vec![q]);
    }
    let span = arc.ray_span();
    let x = arc.point_on_ray(0.5 * span);
    // Tangent at x: ∇Q rotated by −90° · sense, i.e. the direction of traversal.
    let f = arc.frame();
    let (l0, l2, m) = f.lines(x);
    let grad = f.t0.perp() * l2 + f.t2.perp() * l0 - f.chord.perp() * (2.0 * arc.mu * m);
    let mut tx = grad.perp();
    // Orient like the arc: towards the points of later rays.
    let ahead =
        arc.point_on_ray(0.5 * span * (1.0 + 1e-6)) - arc.point_on_ray(0.5 * span * (1.0 - 1e-6));
    if ahead.dot(tx) < 0.0 {
        tx = -tx;
    }
    let mut out = Vec::new();
    for (index, (a, ta, b, tb)) in [(f.p0, f.t0, x, tx), (x, tx, f.p2, f.t2)]
        .into_iter()
        .enumerate()
    {
        let sf = EndFrame::new(a, ta, b, tb)?;
        // μ' of the sub-arc: the pencil member through a further arc point between a and b.
        let mid_phi = if a == f.p0 { 0.25 * span } else { 0.75 * span };
        let y = arc.point_on_ray(mid_phi);
        let mu = sf.mu_through(y).ok_or(Degenerate::SubArc { index })?;
        let sub = ConicArc::from_frame(&sf, mu)?;
        out.push(sub.rational_quad().ok_or(Degenerate::SubArc { index })?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::curve::{Derivs, FnCurve};

    fn circle(r: f64) -> FnCurve<impl Fn(f64, usize) -> Derivs> {
        FnCurve {
            domain: (0.0, 6.0),
            f: move |t: f64, _o: usize| {
                let mut d = [DVec2::ZERO; 7];
                let (s, c) = t.sin_cos();
                let base = [
                    DVec2::new(c, s),
                    DVec2::new(-s, c),
                    DVec2::new(-c, -s),
                    DVec2::new(s, -c),
                ];
                for k in 0..7 {
                    d[k] = base[k % 4] * r;
                }
                d
            },
        }
    }

    #[test]
    fn circle_against_inscribed_parabola_matches_closed_form() {
        // Unit circle arc [−a, a] and its bitangent parabola: by symmetry the parabola is
        // x = x(y) with vertex on the axis; the displacement at the middle is the gap between the
        // circle's point (1, 0) and the parabola's vertex (a Bézier mid point
        // (p0 + 2 p1 + p2)/4 with p1 = (1/cos a, 0)), i.e. (cos a + 1/cos a)/2 − 1 along −x.
        let c = circle(1.0);
        for a in [0.05f64, 0.3, 1.0] {
            let s0 = CurveSample::new(&c, -a).expect("regular");
            let s1 = CurveSample::new(&c, a).expect("regular");
            let arc = ConicArc::parabolic(s0.p, s0.tan, s1.p, s1.tan).expect("parabola");
            let rep = arc_hausdorff(&c, -a, a, &arc).expect("ok");
            // (cos a + 1/cos a)/2 − 1 = 2 sin⁴(a/2) / cos a (written without cancellation).
            let mid = 2.0 * (0.5 * a).sin().powi(4) / a.cos();
            assert_eq!(rep.method, HausdorffMethod::Normal);
            let ex = rep.extrema.expect("normal");
            // The parabola lies outside the circle (towards −normal): d ≤ 0 everywhere.
            assert!(ex.d_max.abs() < 1e-15, "{ex:?}");
            // For a circle the maximal normal displacement is at the middle (by symmetry and
            // convexity of the gap), and it equals the closed-form value there.
            assert!(
                (rep.distance - mid).abs() < 1e-9 * mid,
                "{a}: {} vs {mid}",
                rep.distance
            );
            let dense = dense_hausdorff(&c, -a, a, &arc, 300).expect("ok");
            assert!(
                (dense - rep.distance).abs() < 1e-9 * rep.distance,
                "{dense} {}",
                rep.distance
            );
        }
    }

    #[test]
    fn displacement_is_zero_on_the_conic_itself() {
        let c = circle(2.0);
        let s0 = CurveSample::new(&c, 0.2).expect("regular");
        let s1 = CurveSample::new(&c, 4.0).expect("regular");
        let f = EndFrame::new(s0.p, s0.tan, s1.p, s1.tan).expect("frame");
        let mu = f.mu_through(c.eval(1.0)).expect("mu");
        let arc = ConicArc::from_frame(&f, mu).expect("arc");
        let rep = arc_hausdorff(&c, 0.2, 4.0, &arc).expect("ok");
        assert!(rep.distance < 1e-14, "{rep:?}");
        let dense = dense_hausdorff(&c, 0.2, 4.0, &arc, 200).expect("ok");
        assert!(dense < 1e-13, "{dense}");
    }
}

//! The pencil's outputs beyond the cubic path: the curvature-continuous quadratic B-spline
//! (Käferböck sections 2.5, 4, 4.4) and the parabolic/conic spline selection.

use crate::geom::numeric::tolerance::{
    FOOT_STEP, MAX_STROKE_EDGES, NEWTON_DET_FLOOR, STROKE_MERGE,
};
use glam::DVec2;

use super::super::aal::{
    AalParams, AalPolyline, affine_arc_length_polyline, affine_arc_length_polyline_split,
};
use super::super::bezier::Bezier;
use super::super::bspline::QuadraticBSpline;
use super::super::conic_spline::{
    ConicSpline, Tolerance, optimal_conic_spline, optimal_parabolic_spline,
};
use super::super::critical::{cusps, inflections};
use super::super::curve::ParamCurve;
use super::super::error::{Degenerate, GeomError, Invalid, NoConvergence};
use super::super::path::Path;
use super::refine;
use super::{StrokeFit, StrokeRun, hausdorff_distance};

/// Which curve the pencil produces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum StrokeOutputKind {
    /// The smoothing spline's cubic path.
    CubicPath,
    /// Curvature-continuous uniform quadratic B-splines with AAL control polygons.
    QuadraticBSpline,
    /// Optimal parabolic spline within ε (Ghosh–Petitjean–Vegter).
    ParabolicSpline,
    /// Optimal conic spline within ε (Ghosh–Petitjean–Vegter).
    ConicSpline,
}

/// Errors of [`stroke_output`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StrokeError {
    /// The geometry failed (bad input, degenerate stroke).
    #[error(transparent)]
    Geom(#[from] GeomError),
}

/// An output curve of [`stroke_output`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum StrokeOutput {
    /// See [`StrokeOutputKind::CubicPath`].
    CubicPath(Path),
    /// See [`StrokeOutputKind::QuadraticBSpline`].
    QuadraticBSpline(StrokeBSpline),
    /// See [`StrokeOutputKind::ParabolicSpline`] and [`StrokeOutputKind::ConicSpline`]: the
    /// optimal spline of the smooth curve (split at its corners, inflections and sextactic
    /// points) within ε, every arc certified.
    ConicSpline(ConicSpline),
}

/// The B-spline output: one B-spline per corner-free run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StrokeBSpline {
    /// Per run, in order.
    pub runs: Vec<RunBSpline>,
}

impl StrokeBSpline {
    /// Total number of control points.
    pub fn control_point_count(&self) -> usize {
        self.runs.iter().map(|r| r.spline.control().len()).sum()
    }
}

/// The B-spline of one corner-free run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunBSpline {
    /// The uniform quadratic B-spline; its control polygon is the AAL polyline.
    pub spline: QuadraticBSpline,
    /// Number of polygon edges n.
    pub edges: usize,
    /// Vertex index ranges (first, last) of the inflection-free pieces (shared vertices at the
    /// inflections); A_i is constant within each.
    pub pieces: Vec<(usize, usize)>,
    /// Measured two-sided distance (Hausdorff, [`hausdorff_distance`]) to the run's smooth curve.
    pub distance: f64,
}

// ---------------------------------------------------------------------------------------------
// B-spline output.

/// The run's path extended at both ends by `e0`, `e1` (arc length, approximately): at each
/// end a parabolic arc with the end's position, tangent and second derivative (the run's
/// second-order Taylor polynomial there, so the joint is curvature continuous), as a quadratic
/// segment. A parabola, not the end segment's cubic: the extension can be many segments long
/// (a B-spline edge against the smoothing spline's knot spacing), and a cubic extrapolated that
/// far follows its third derivative, which on a fitted stroke is mostly noise.
fn extended(path: &Path, e0: f64, e1: f64) -> Result<Path, GeomError> {
    let segs = path.segments();
    let n = segs.len();
    let (first, last) = (&segs[0], &segs[n - 1]);
    let d0 = first.derivs(0.0, 2);
    let d1 = last.derivs(1.0, 2);
    let (v0, v1) = (d0[1].length(), d1[1].length());
    if !(v0 > 0.0 && v1 > 0.0) {
        return Err(Degenerate::ZeroEndVelocity.into());
    }
    // The quadratic Bézier of c(τ) = p + vτ + aτ²/2 on [τ0, τ1].
    let parabola = |p: DVec2, v: DVec2, a: DVec2, t0: f64, t1: f64| -> Result<Bezier, GeomError> {
        let c = |t: f64| p + v * t + a * (0.5 * t * t);
        let dc = |t: f64| v + a * t;
        Bezier::new(vec![c(t0), c(t0) + dc(t0) * (0.5 * (t1 - t0)), c(t1)])
    };
    let mut out = Vec::with_capacity(n + 2);
    if e0 > 0.0 {
        out.push(parabola(d0[0], d0[1], d0[2], -e0 / v0, 0.0)?);
    }
    out.extend(segs.iter().cloned());
    if e1 > 0.0 {
        out.push(parabola(d1[0], d1[1], d1[2], 0.0, e1 / v1)?);
    }
    Path::from_beziers(out, false)
}

/// A smooth signed offset o(t) along the run (run parameter): Catmull–Rom (C1 Hermite with
/// slopes from the neighbours) through samples (t_j, o_j), constant beyond the first and last.
#[derive(Clone, Debug, Default)]
struct Offsets {
    t: Vec<f64>,
    o: Vec<f64>,
}

impl Offsets {
    /// From unsorted samples; samples closer than 1e-9 in t are merged (averaged).
    fn new(mut samples: Vec<(f64, f64)>) -> Self {
        samples.retain(|(t, o)| t.is_finite() && o.is_finite());
        samples.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut out = Self::default();
        for (t, o) in samples {
            if let (Some(lt), Some(lo)) = (out.t.last(), out.o.last_mut())
                && t - *lt < STROKE_MERGE
            {
                *lo = 0.5 * (*lo + o);
                continue;
            }
            out.t.push(t);
            out.o.push(o);
        }
        out
    }

    fn slope(&self, j: usize) -> f64 {
        let n = self.t.len();
        let (a, b) = (j.saturating_sub(1), (j + 1).min(n - 1));
        if b > a {
            (self.o[b] - self.o[a]) / (self.t[b] - self.t[a])
        } else {
            0.0
        }
    }

    /// o and o' at t.
    fn eval(&self, t: f64) -> [f64; 2] {
        let n = self.t.len();
        if n == 0 {
            return [0.0; 2];
        }
        if n == 1 || t <= self.t[0] {
            return [self.o[0], 0.0];
        }
        if t >= self.t[n - 1] {
            return [self.o[n - 1], 0.0];
        }
        let j = self.t.partition_point(|&x| x <= t).clamp(1, n - 1) - 1;
        let h = self.t[j + 1] - self.t[j];
        let u = (t - self.t[j]) / h;
        let (p0, p1) = (self.o[j], self.o[j + 1]);
        let (m0, m1) = (self.slope(j) * h, self.slope(j + 1) * h);
        // Cubic Hermite basis and its derivatives in u.
        let (u2, u3) = (u * u, u * u * u);
        let v = p0 * (2.0 * u3 - 3.0 * u2 + 1.0)
            + m0 * (u3 - 2.0 * u2 + u)
            + p1 * (-2.0 * u3 + 3.0 * u2)
            + m1 * (u3 - u2);
        let d = p0 * (6.0 * u2 - 6.0 * u)
            + m0 * (3.0 * u2 - 4.0 * u + 1.0)
            + p1 * (-6.0 * u2 + 6.0 * u)
            + m1 * (3.0 * u2 - 2.0 * u);
        [v, d / h]
    }
}

/// The curve on which the control vertices go so that the B-spline follows f instead of
/// cutting inside it (the *vertex curve*): g = f + o(t) N(t), N = J f'/|f'| the left unit
/// normal (J the rotation by +90°), o a smooth signed offset ([`Offsets`]).
///
/// Why: the uniform quadratic B-spline of x_i = f(σ_i), σ_i = iΔ (σ affine arc length), passes
/// through the edge midpoints (x_i + x_{i+1})/2 and, at mid-span, through
/// (x_{i−1} + 6x_i + x_{i+1})/8; both lie Δ²/8 f_σσ + O(Δ⁴) off the curve, inside it. Moving the
/// vertices out by that much cancels the term, and since f_σσσ = −k f_σ is tangential
/// (differentiate det(f_σ, f_σσ) = 1) the parabolic spans then follow f to O(Δ⁴) instead of
/// O(Δ²): n ∝ ε^(−1/4) instead of ε^(−1/2). The offset is not taken from that formula
/// (Δ²/8 κ^(1/3)) but measured: o is minus the signed normal deviation of the inscribed
/// polygon's B-spline from f at its joints and mid-spans, then corrected by the deviation of
/// the offset polygon's own B-spline ([`OFFSET_ROUNDS`]). Measured, because the formula's
/// κ^(1/3) carries the smoothing spline's curvature noise (κ' jumps at every knot, which would
/// put a kink in g at every knot) and is singular at inflections; the measured offsets are
/// smooth (the polygon is) and vanish at inflections by themselves. The polygon stays an exact
/// affine arc length polyline: Käferböck's construction runs on g instead of f.
///
/// g is built as a path of cubic Hermite segments, one per segment of f, from g and g' at the
/// segment ends (g' = f' + o' N + o N', N' = J (f''/|f'| − f' (f'·f'')/|f'|³)), so that the
/// construction runs on polynomial pieces (exact intersections, no quadrature of a generic
/// curve); within a smoothing-spline segment the Hermite error is O(h⁴ |g⁽⁴⁾|), far below the
/// accuracies asked for.
fn vertex_path(f: &Path, shift: f64, offsets: &Offsets) -> Result<Path, GeomError> {
    let at = |seg: &Bezier, t: f64, u: f64| -> (DVec2, DVec2) {
        let d = seg.derivs(u, 2);
        let [o, o1] = offsets.eval(t - shift);
        let (f1, f2) = (d[1], d[2]);
        let sp = f1.length();
        if sp.is_nan() || sp <= 0.0 {
            return (d[0], f1);
        }
        let j = |v: DVec2| DVec2::new(-v.y, v.x);
        let n = j(f1) / sp;
        let dn = j(f2 / sp - f1 * (f1.dot(f2) / (sp * sp * sp)));
        (d[0] + n * o, f1 + n * o1 + dn * o)
    };
    let mut segs = Vec::with_capacity(f.segments().len());
    for (i, seg) in f.segments().iter().enumerate() {
        let t0 = i as f64;
        let (p0, v0) = at(seg, t0, 0.0);
        let (p1, v1) = at(seg, t0 + 1.0, 1.0);
        segs.push(Bezier::new(vec![p0, p0 + v0 / 3.0, p1 - v1 / 3.0, p1])?);
    }
    Path::from_beziers(segs, false)
}

/// The split parameters of a run for the AAL construction: inflections and cusps.
fn split_params(path: &Path) -> Vec<f64> {
    let mut v = inflections(path);
    v.extend(cusps(path));
    v.sort_by(f64::total_cmp);
    v
}

/// The parameter of the foot point of q on `f` near parameter t: Newton steps on |f − q|²,
/// clamped to the domain (at most 10, until the step is below 1e-13 of the domain's length).
pub(super) fn foot_param(f: &Path, q: DVec2, t: f64) -> f64 {
    let (a, b) = f.domain();
    let mut t = t.clamp(a, b);
    for _ in 0..10 {
        let d = f.derivs(t, 2);
        let e = d[0] - q;
        let den = d[1].length_squared() + e.dot(d[2]);
        if !(den > 0.0 && den.is_finite()) {
            break;
        }
        let next = (t - e.dot(d[1]) / den).clamp(a, b);
        let done = (next - t).abs() < FOOT_STEP * (b - a).max(1.0);
        t = next;
        if done {
            break;
        }
    }
    t
}

/// The foot point of q on `f` near parameter t ([`foot_param`]) and the signed normal
/// deviation (q − f)·N.
fn normal_deviation(f: &Path, q: DVec2, t: f64) -> (f64, f64) {
    let t = foot_param(f, q, t);
    let d = f.derivs(t, 1);
    let n = DVec2::new(-d[1].y, d[1].x).normalize_or_zero();
    (t, (q - d[0]).dot(n))
}

/// The B-spline's joints (x_i + x_{i+1})/2 and mid-spans (x_{i−1} + 6x_i + x_{i+1})/8 of a
/// polyline with its vertex parameters on `ext` (shifted by `shift`), and their signed normal
/// deviations from `ext`: (run parameter of the foot point, deviation).
fn bspline_deviations(ext: &Path, shift: f64, poly: &AalPolyline) -> Vec<(f64, f64)> {
    let (v, p) = (&poly.vertices, &poly.params);
    let k = v.len();
    let mut out = Vec::with_capacity(2 * k);
    for i in 0..k.saturating_sub(1) {
        let q = 0.5 * (v[i] + v[i + 1]);
        let (t, d) = normal_deviation(ext, q, 0.5 * (p[i] + p[i + 1]));
        out.push((t - shift, d));
        if i + 2 < k {
            let q = (v[i] + 6.0 * v[i + 1] + v[i + 2]) / 8.0;
            let (t, d) = normal_deviation(ext, q, p[i + 1]);
            out.push((t - shift, d));
        }
    }
    out
}

/// Rounds of the measured offset in [`run_bspline_for`] (each one a candidate).
const OFFSET_ROUNDS: usize = 3;

/// End matching stops when both B-spline ends are within this fraction of the accuracy of the
/// run's ends (tangentially).
const END_TOLERANCE: f64 = 0.05;

/// Where [`matched_polyline`] starts: the extensions (e0, e1) and the Jacobian estimate of the
/// end mismatches with respect to them; it leaves the best round's extensions there, so the
/// next construction for the same run starts from them.
#[derive(Clone, Copy, Debug)]
struct EndState {
    e: [f64; 2],
    jac: [[f64; 2]; 2],
}

impl Default for EndState {
    /// No extension; the Jacobian −1.5·I (extending one end by δ moves its B-spline end out by
    /// about δ and lengthens every edge; measured on circles and fitted strokes).
    fn default() -> Self {
        Self {
            e: [0.0; 2],
            jac: [[-1.5, 0.0], [0.0, -1.5]],
        }
    }
}

/// Most rounds of end matching in [`run_bspline_for`].
const END_ROUNDS: usize = 10;

/// The AAL polyline of `run` extended at both ends ([`extended`]), with the extensions (e0, e1)
/// adjusted so that the B-spline's ends — the midpoints of the first and last edges — fall on
/// the run's end points: Broyden's method on the signed tangential distances between the
/// B-spline's ends and the run's, until both are within `tol` (or [`END_ROUNDS`]; the best
/// round is kept). `construct(ext, shift)` builds the polyline on an extended run whose
/// parameter is the run's plus `shift`. Returns the polyline, the extended run and the shift.
fn matched_polyline(
    run: &Path,
    tol: f64,
    state: &mut EndState,
    mut construct: impl FnMut(&Path, f64) -> Result<AalPolyline, GeomError>,
) -> Result<(AalPolyline, Path, f64), GeomError> {
    let (ta, tb) = run.domain();
    let (pa, pb) = (run.eval(ta), run.eval(tb));
    let (ua, ub) = (run.deriv(ta).normalize(), run.deriv(tb).normalize());
    let size = run
        .segments()
        .iter()
        .map(|s| {
            let (lo, hi) = s.control_box();
            (hi - lo).length()
        })
        .sum::<f64>();
    // Broyden's method on the two mismatches (d0, d1) as functions of the extensions (e0, e1).
    let mut e = state.e;
    let mut jac = state.jac;
    let mut prev: Option<([f64; 2], [f64; 2])> = None;
    let mut best: Option<(f64, (AalPolyline, Path, f64))> = None;
    for _ in 0..END_ROUNDS {
        let ext = extended(run, e[0], e[1])?;
        let shift = if e[0] > 0.0 { 1.0 } else { 0.0 };
        let poly = match construct(&ext, shift) {
            Ok(p) => p,
            Err(err) => match best {
                Some((_, p)) => return Ok(p),
                None => return Err(err),
            },
        };
        let v = &poly.vertices;
        let k = v.len();
        if k < 3 {
            return Err(Degenerate::AalTooShort.into());
        }
        let start = 0.5 * (v[0] + v[1]);
        let end = 0.5 * (v[k - 2] + v[k - 1]);
        let d = [(start - pa).dot(ua), (pb - end).dot(ub)];
        let miss = d[0].abs().max(d[1].abs());
        let done = miss <= tol.max(STROKE_MERGE * size);
        if best.as_ref().is_none_or(|b| miss < b.0) {
            best = Some((miss, (poly, ext, shift)));
            state.e = e;
        }
        if done {
            break;
        }
        // Broyden update J += (Δd − J Δe) Δeᵀ / |Δe|².
        if let Some((pe, pd)) = prev {
            let de = [e[0] - pe[0], e[1] - pe[1]];
            let dd = [d[0] - pd[0], d[1] - pd[1]];
            let n2 = de[0] * de[0] + de[1] * de[1];
            if n2 > 0.0 {
                for r in 0..2 {
                    let u = (dd[r] - jac[r][0] * de[0] - jac[r][1] * de[1]) / n2;
                    jac[r][0] += u * de[0];
                    jac[r][1] += u * de[1];
                }
            }
        }
        prev = Some((e, d));
        // Newton step: e ← e − J⁻¹ d (extensions stay ≥ 0).
        let dt = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
        let step = if dt.abs() > NEWTON_DET_FLOOR && dt.is_finite() {
            [
                (jac[1][1] * d[0] - jac[0][1] * d[1]) / dt,
                (-jac[1][0] * d[0] + jac[0][0] * d[1]) / dt,
            ]
        } else {
            [d[0] / -1.5, d[1] / -1.5]
        };
        e = [(e[0] - step[0]).max(0.0), (e[1] - step[1]).max(0.0)];
    }
    state.jac = jac;
    best.map(|b| b.1)
        .ok_or(GeomError::Degenerate(Degenerate::NoAalPolyline))
}

/// The B-spline candidates of one run for n edges: the AAL polyline inscribed in the run (the
/// run extended at both ends so that the B-spline, which starts and ends at the midpoints of
/// the first and last edges, spans it: [`matched_polyline`]), and the AAL polyline inscribed in
/// the run's vertex curve ([`vertex_path`]) (the same end matching), where its construction succeeds.
fn run_bspline_for(run: &Path, edges: usize, tol: f64) -> Result<Vec<Candidate>, GeomError> {
    let mut params = AalParams::new(edges);
    params.samples = None;
    let mut ends = EndState::default();
    let (poly, ext, shift) = matched_polyline(run, tol, &mut ends, |ext, _| {
        affine_arc_length_polyline(ext, &params)
    })?;
    let pieces = poly.pieces.iter().map(|p| (p.first, p.last)).collect();
    // Offsets: minus the deviation of the inscribed polygon's B-spline.
    let mut offsets = Offsets::new(
        bspline_deviations(&ext, shift, &poly)
            .into_iter()
            .map(|(t, d)| (t, -d))
            .collect(),
    );
    let mut out = vec![(QuadraticBSpline::new(poly.vertices)?, pieces)];
    for round in 0..OFFSET_ROUNDS {
        let Ok((p, ext, shift)) = matched_polyline(run, tol, &mut ends, |ext, shift| {
            let splits = split_params(ext);
            let g = vertex_path(ext, shift, &offsets)?;
            affine_arc_length_polyline_split(&g, &params, &splits)
        }) else {
            break;
        };
        if !p.vertices.iter().all(|q| q.is_finite()) {
            break;
        }
        if round + 1 < OFFSET_ROUNDS {
            // o ← o − (deviation of this polygon's B-spline), at its own sample points.
            let dev = bspline_deviations(&ext, shift, &p);
            offsets = Offsets::new(
                dev.into_iter()
                    .map(|(t, d)| (t, offsets.eval(t)[0] - d))
                    .collect(),
            );
        }
        // Every round is a candidate: a later round is usually nearer, but its end matching
        // can fail to settle where the first one did.
        let pieces = p.pieces.iter().map(|q| (q.first, q.last)).collect();
        if let Ok(sp) = QuadraticBSpline::new(p.vertices) {
            out.push((sp, pieces));
        }
    }
    Ok(out)
}

/// A B-spline and its pieces (vertex index ranges).
type Candidate = (QuadraticBSpline, Vec<(usize, usize)>);

/// One trial n of the B-spline search: the spline, its pieces and its measured distance.
type Trial = (QuadraticBSpline, Vec<(usize, usize)>, f64);

/// Up to this many edges the B-spline search tries every n below its candidate.
const EXHAUSTIVE_EDGES: usize = 40;

/// Samples per smooth piece used when measuring output accuracy.
const MEASURE_SAMPLES: usize = 24;

/// Samples per smooth piece when measuring a refined B-spline ([`refine::refine`]): its error
/// equioscillates, many points lie just under the accuracy, so the margin of
/// [`measured_distance`] should be small.
const REFINED_MEASURE_SAMPLES: usize = 96;

/// The largest chord deviation of a curve's polyline with `n` samples per polynomial piece, for
/// pieces with second derivatives bounded by `second` (in the piece's unit parameter): h²/8 ·
/// max |x''|, h = 1/n.
fn chord_deviation(second: f64, n: usize) -> f64 {
    second / (8.0 * (n * n) as f64)
}

/// max |x''| over a path's segments (Bézier of degree d: d(d − 1) max |Δ²b_i|).
fn path_second_bound(path: &Path) -> f64 {
    path.segments()
        .iter()
        .map(|b| {
            let p = b.points();
            let d = b.degree() as f64;
            let m = p
                .windows(3)
                .map(|w| (w[2] - 2.0 * w[1] + w[0]).length())
                .fold(0.0, f64::max);
            d * (d - 1.0) * m
        })
        .fold(0.0, f64::max)
}

/// The B-spline's distance to the run as [`hausdorff_distance`] measures it between polylines of
/// `n` samples per piece, plus twice both polylines' chord deviations ([`chord_deviation`]; a
/// B-spline span's x'' is its constant Δ²x): the polyline measure can be low by about that
/// much (each point's distance to the other polyline, and the sampled maximum of a smooth
/// distance function, are off to second order in h), so a B-spline accepted by it is within
/// the accuracy by a finer checker too. `path_second` is [`path_second_bound`] of the run.
fn measured_distance(sp: &QuadraticBSpline, path: &Path, path_second: f64, n: usize) -> f64 {
    let x = sp.control();
    let second = x
        .windows(3)
        .map(|w| (w[2] - 2.0 * w[1] + w[0]).length())
        .fold(0.0, f64::max);
    hausdorff_distance(sp, path, n)
        + 2.0 * (chord_deviation(second, n) + chord_deviation(path_second, n))
}

/// The curvature-continuous quadratic B-splines of a fit (Käferböck sections 2.5, 4 and 4.4):
/// for each corner-free run, a uniform quadratic B-spline whose control polygon is an affine arc
/// length polyline (constant A_i on each inflection-free piece, so the spline is curvature
/// continuous at every joint inside a piece, pieces joined at the inflections with a shared
/// vertex). For each n two kinds of polygon are built and the nearer to the run kept: the AAL
/// polyline inscribed in the run ([`affine_arc_length_polyline`], the paper's construction; its
/// B-spline cuts inside the curve by about Δ²/8 f_σσ) and AAL polylines inscribed in the
/// vertex curve ([`vertex_path`]), whose B-splines follow the run to O(Δ⁴); both with their ends
/// matched to the run's ([`matched_polyline`]). n is the smallest number of edges with
/// Hausdorff distance ≤ `accuracy` to the run: growing from a lower bound by the O(n⁻⁴) error
/// law until the accuracy is met, bisection between the last failure and the first success, then a check that n − 1 and
/// n − 2 fail too (if one passes, the search continues below it); for n ≤ 40 every smaller n is
/// tried as well.
/// Errors: accuracy not finite or ≤ 0 ([`GeomError::Invalid`]); a run the AAL construction
/// cannot handle (straight, cusp) ([`GeomError::Degenerate`]); no n up to 4096 meets the accuracy
/// ([`GeomError::NoConvergence`]).
pub fn stroke_bspline(fit: &StrokeFit, accuracy: f64) -> Result<StrokeBSpline, GeomError> {
    if !(accuracy.is_finite() && accuracy > 0.0) {
        return Err(Invalid::Tolerance {
            name: "accuracy",
            allowed: "finite and > 0",
            value: accuracy,
        }
        .into());
    }
    let runs = fit
        .runs
        .iter()
        .map(|run| run_bspline(run, accuracy))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(StrokeBSpline { runs })
}

/// The B-spline of one run for [`stroke_bspline`]: the fewest edges whose B-spline meets the
/// accuracy (grown by the error law, bisected, checked below), then refined below the
/// construction's smallest n.
fn run_bspline(run: &StrokeRun, accuracy: f64) -> Result<RunBSpline, GeomError> {
    let path = &run.path;
    let path_second = path_second_bound(path);
    let nin = inflections(path).len();
    let mut cache: std::collections::BTreeMap<usize, Option<Trial>> = Default::default();
    let mut try_n = |n: usize| -> Option<Trial> {
        cache
            .entry(n)
            .or_insert_with(|| {
                // The candidate nearer to the run (the offset one, unless its
                // construction failed or it does worse).
                run_bspline_for(path, n, END_TOLERANCE * accuracy)
                    .ok()?
                    .into_iter()
                    .filter_map(|(sp, pieces)| {
                        let d = measured_distance(&sp, path, path_second, MEASURE_SAMPLES);
                        d.is_finite().then_some((sp, pieces, d))
                    })
                    .min_by(|a, b| a.2.total_cmp(&b.2))
            })
            .clone()
    };
    let ok = |r: &Option<Trial>| r.as_ref().is_some_and(|r| r.2 <= accuracy);
    let n_min = 2 * (nin + 1) + 1;
    // Growth by the error law: the distance falls like n^(−4) (O(Δ⁴)), so from a failing n
    // with distance d the next trial is n (d / accuracy)^(1/4) (5 % more), at least n + 1
    // and at most 2n.
    let mut lo = n_min - 1; // fails (or below the range)
    let mut hi = n_min;
    loop {
        let t = try_n(hi);
        if ok(&t) {
            break;
        }
        lo = hi;
        let d = t.as_ref().map_or(f64::INFINITY, |t| t.2);
        let grow = if d.is_finite() {
            (1.05 * hi as f64 * (d / accuracy).powf(0.25)).ceil() as usize
        } else {
            2 * hi
        };
        hi = grow.clamp(hi + 1, 2 * hi);
        if hi > MAX_STROKE_EDGES {
            return Err(NoConvergence::NoBSpline {
                max_edges: MAX_STROKE_EDGES,
                accuracy,
            }
            .into());
        }
    }
    loop {
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if ok(&try_n(mid)) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        // Monotone check below the candidate.
        let below = (1..=2)
            .filter_map(|k| hi.checked_sub(k))
            .filter(|&n| n >= n_min)
            .find(|&n| ok(&try_n(n)));
        match below {
            Some(n) => {
                hi = n;
                lo = n_min.saturating_sub(1).max(n.saturating_sub(n / 2 + 1));
                while lo >= n_min && ok(&try_n(lo)) {
                    hi = lo;
                    lo = n_min.saturating_sub(1).max(lo / 2);
                }
            }
            None => break,
        }
    }
    // The distance is not monotone in n (the edges are shared out among the pieces by
    // rounding, the end matching settles differently): below [`EXHAUSTIVE_EDGES`] every
    // smaller n is tried, so the count is the smallest there is.
    if hi <= EXHAUSTIVE_EDGES
        && let Some(n) = (n_min..hi).find(|&n| ok(&try_n(n)))
    {
        hi = n;
    }
    let (mut spline, mut pieces, mut distance) = try_n(hi).ok_or(NoConvergence::LostCandidate)?;
    // Below the construction's smallest n: its polygons for fewer edges, moved on the
    // manifold of AAL polylines towards the run ([`refine::refine`]), while they meet the
    // accuracy (two failures in a row end it).
    let measure =
        |sp: &QuadraticBSpline| measured_distance(sp, path, path_second, REFINED_MEASURE_SAMPLES);
    let mut fails = 0;
    let mut n = hi;
    while n > n_min && fails < 2 && n <= refine::MAX_EDGES + 1 {
        n -= 1;
        let refined = try_n(n).and_then(|(init, init_pieces, _)| {
            refine::refine(path, &init, &init_pieces, accuracy, measure)
                .map(|(sp, d)| (sp, init_pieces, d))
        });
        match refined {
            Some((sp, pc, d)) if d <= accuracy => {
                (spline, pieces, distance) = (sp, pc, d);
                hi = n;
                fails = 0;
            }
            _ => fails += 1,
        }
    }
    Ok(RunBSpline {
        spline,
        edges: hi,
        pieces,
        distance,
    })
}

/// The output the user chose, from the fit's smooth curve: the cubic path itself, the G2
/// B-splines within `accuracy` ([`stroke_bspline`]), or the optimal parabolic/conic spline
/// within ε = `accuracy` ([`optimal_parabolic_spline`], [`optimal_conic_spline`]).
pub fn stroke_output(
    fit: &StrokeFit,
    kind: StrokeOutputKind,
    accuracy: f64,
) -> Result<StrokeOutput, StrokeError> {
    Ok(match kind {
        StrokeOutputKind::CubicPath => StrokeOutput::CubicPath(fit.path.clone()),
        StrokeOutputKind::QuadraticBSpline => {
            StrokeOutput::QuadraticBSpline(stroke_bspline(fit, accuracy)?)
        }
        StrokeOutputKind::ParabolicSpline => StrokeOutput::ConicSpline(optimal_parabolic_spline(
            &fit.path,
            Tolerance::Absolute(accuracy),
        )?),
        StrokeOutputKind::ConicSpline => StrokeOutput::ConicSpline(optimal_conic_spline(
            &fit.path,
            Tolerance::Absolute(accuracy),
        )?),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_interpolate_and_reproduce_lines() {
        // Samples of a line: Catmull–Rom reproduces it exactly, with its slope.
        let line = |t: f64| 0.3 * t - 2.0;
        let o = Offsets::new(
            (0..8)
                .map(|i| (i as f64 * 0.7, line(i as f64 * 0.7)))
                .collect(),
        );
        for k in 0..=34 {
            let t = 0.1 + k as f64 * 0.12;
            let [v, d] = o.eval(t);
            assert!((v - line(t)).abs() < 1e-12, "{t}: {v}");
            assert!((d - 0.3).abs() < 1e-12);
        }
        // Nonlinear samples are interpolated; beyond the ends the value is held.
        let o = Offsets::new(vec![(2.0, 1.0), (0.0, 0.0), (1.0, 4.0), (1.0 + 1e-12, 4.0)]);
        assert_eq!(o.t.len(), 3);
        for (t, v) in [(0.0, 0.0), (1.0, 4.0), (2.0, 1.0), (-1.0, 0.0), (3.0, 1.0)] {
            assert!((o.eval(t)[0] - v).abs() < 1e-12);
        }
        // o' is the derivative of o (central difference).
        let (t, h) = (0.63, 1e-6);
        let fd = (o.eval(t + h)[0] - o.eval(t - h)[0]) / (2.0 * h);
        assert!((o.eval(t)[1] - fd).abs() < 1e-6);
    }

    #[test]
    fn vertex_path_of_a_circle_with_constant_offset_is_the_concentric_circle() {
        // Quarter circles of radius 50 (cubic approximations, radius within 0.03 % of 50),
        // counter-clockwise: the left normal points to the centre, so o = −3 gives radius 53.
        let r = 50.0;
        let k = 0.552_284_749_8 * r;
        let segs: Vec<Bezier> = (0..3)
            .map(|q| {
                let a = q as f64 * std::f64::consts::FRAC_PI_2;
                let rot = |x: f64, y: f64| {
                    DVec2::new(x * a.cos() - y * a.sin(), x * a.sin() + y * a.cos())
                };
                Bezier::new(vec![rot(r, 0.0), rot(r, k), rot(k, r), rot(0.0, r)]).expect("bezier")
            })
            .collect();
        let f = Path::from_beziers(segs, false).expect("path");
        let o = Offsets::new(vec![(0.0, -3.0), (3.0, -3.0)]);
        let g = vertex_path(&f, 0.0, &o).expect("vertex path");
        for i in 0..=300 {
            let t = 3.0 * i as f64 / 300.0;
            // On the circle of radius 53, up to f's own radius error (≤ 0.014) and the Hermite
            // segments' (smaller).
            let pg = g.eval(t);
            assert!((pg.length() - 53.0).abs() < 0.03, "{t}: {}", pg.length());
        }
    }
}

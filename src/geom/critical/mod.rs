//! Inflections (sign changes of D = det(f', f'')), cusps (f' = 0) and sextactic points
//! (zeros of dk/dr) of a [`ParamCurve`].
//!
//! **Polynomial pieces** (Bézier curves, paths): D is a polynomial, and so is the numerator of
//! dk/dr, N = 3 Q' D − 8 D' Q with Q = 9 D E + 3 D D'' − 5 D'² (E = det(f'', f''')), since
//! k = Q / (9 D^(8/3)). Their roots are isolated exactly in Bernstein form
//! ([`super::bernstein`]), so none is missed. At a path joint where the curvature changes sign
//! the joint itself is reported as an inflection.
//!
//! **Other curves** (formula curves): the function is sampled on a uniform grid of
//! [`GRID_SAMPLES`] intervals per piece and every sign change is refined by a bracketed root
//! finder. What can be missed: a pair of zeros closer together than the grid spacing (the sign
//! changes twice between samples), and zeros of even multiplicity (no sign change: the curvature
//! touches zero without changing sign — not an inflection in the sense of a curvature sign change).
//!
//! **Straight stretches** ([`straight_stretches`]), for every curve kind: a polynomial piece
//! whose D vanishes to rounding, a line of a conic chain, and on other curves a run of grid
//! samples that are *flat*: |D| ≤ [`FLAT_ANGLE`] · |f'| |f''| (f' and f'' parallel to rounding:
//! a straight line in any parametrisation, `t; 2*t` as well as `t^3; 2*t^3`) or
//! |κ| · L ≤ [`FLAT_CURVATURE`] with L the curve's size (a bend the size makes a million times
//! smaller than a millionth). The tolerance follows the curve, never an absolute 0: D of a
//! straight formula is rounding noise of either sign, and taken at face value its sign changes
//! are thousands of "inflections". On a straight stretch there are no inflections, sextactic
//! points or cusps; a run of one flat sample between opposite signs is an inflection (a simple
//! zero of D on the grid), a longer run a straight stretch (no inflection across it, as across a
//! straight piece of a path).

use glam::DVec2;

use super::bernstein;
use super::bezier::Bezier;
use super::curve::{ParamCurve, det};
use super::invariants::affine_local;
use super::numeric::tolerance::{
    CANCELLED_TERMS, COEFFICIENT_ZERO, CONIC_DK_DR, CORNER_COSINE_GAP, CORNER_PROBE, CORNER_SINE,
    CUSP_MINIMUM_PARAM, CUSP_SPEED, DET_VANISHES, NEAR_INFLECTION, PARAM_ROUNDING, SPLIT_MERGE,
    STRETCH_JOIN,
};
mod grid;

pub use grid::sampled_size;
use grid::{GridScan, grid_scan, grid_sign_changes, piece_scans, smooth_pieces};

/// Grid intervals per smooth piece for curves without polynomial structure.
pub const GRID_SAMPLES: usize = 4096;

/// A grid sample is flat when |det(f', f'')| ≤ this × |f'| |f''|: the angle between f' and
/// f'' is rounding (see the module docs).
pub const FLAT_ANGLE: f64 = 1e-10;

/// A grid sample is flat when its curvature times the curve's size is at most this.
pub const FLAT_CURVATURE: f64 = 1e-12;

/// A polynomial piece is straight when max |D coefficient| ≤ this × (its control box's diagonal)²
/// (D scales like length²: this is rounding of the coefficients).
pub const STRAIGHT_PIECE: f64 = 1e-14;

const ROOT_TOL: f64 = 1e-15;

/// Bernstein coefficients of a component of a Bézier's point list.
fn component(p: &[DVec2], axis: usize) -> Vec<f64> {
    p.iter().map(|q| q[axis]).collect()
}

/// det(P, Q) of two Bézier vector polynomials as a Bernstein polynomial.
fn det_poly(p: &[DVec2], q: &[DVec2]) -> Vec<f64> {
    if p.is_empty() || q.is_empty() {
        return vec![0.0];
    }
    let a = bernstein::mul(&component(p, 0), &component(q, 1));
    let b = bernstein::mul(&component(p, 1), &component(q, 0));
    a.iter().zip(&b).map(|(x, y)| x - y).collect()
}

/// D(u) = det(f'(u), f''(u)) of a Bézier as a Bernstein polynomial on [0, 1] (of degree
/// 2n − 3 for degree n; for a cubic in closed form: see `CubicDets`).
pub fn inflection_polynomial(b: &Bezier) -> Vec<f64> {
    match cubic_inflection_polynomial(b.points()) {
        Some(d) => d.to_vec(),
        None => general_inflection_polynomial(b),
    }
}

/// [`inflection_polynomial`] from the derivative control points (any degree).
fn general_inflection_polynomial(b: &Bezier) -> Vec<f64> {
    det_poly(&b.derivative_points(1), &b.derivative_points(2))
}

/// [`inflection_polynomial`] of a cubic (`None` for another degree), without allocating.
#[inline]
fn cubic_inflection_polynomial(p: &[DVec2]) -> Option<[f64; 4]> {
    let CubicDets { a, b, c } = cubic_dets(p)?;
    // D/18 = a (1−u)³ + (a + c)(1−u)² u + (b + c)(1−u) u² + b u³.
    Some([
        18.0 * a,
        18.0 * (a + c) / 3.0,
        18.0 * (b + c) / 3.0,
        18.0 * b,
    ])
}

/// For a cubic with control point differences A = P1 − P0, B = P2 − P1, C = P3 − P2: a = [A, B],
/// b = [B, C], c = [A, C]. Then f' = 3 (A (1−u)² + 2 B u (1−u) + C u²), f'' = 6 ((B − A)(1−u) +
/// (C − B) u), f''' = 6 (C − 2B + A), and
///
/// ```text
///     D = det(f', f'') = 18 (a (1−u)² + c u (1−u) + b u²) = 18 (α + γ u + β u²),
///     α = a,  γ = c − 2a,  β = a − c + b,     E = det(f'', f''') = D'' = 36 β (constant).
/// ```
#[derive(Debug, Clone, Copy)]
struct CubicDets {
    a: f64,
    b: f64,
    c: f64,
}

fn cubic_dets(p: &[DVec2]) -> Option<CubicDets> {
    let [p0, p1, p2, p3] = *p else {
        return None;
    };
    let (da, db, dc) = (p1 - p0, p2 - p1, p3 - p2);
    Some(CubicDets {
        a: det(da, db),
        b: det(db, dc),
        c: det(da, dc),
    })
}

/// The sextactic points of a cubic in u ∈ (0, 1) (`None` for another degree). With D as in
/// [`CubicDets`] (so D''' = 0, E' = 0, D'' = E): Q = 12 D E − 5 D'², Q' = 2 D' E and
///
/// ```text
///     N = 3 Q' D − 8 D' Q = 10 D' (4 D'² − 9 D E) = 10 · 18 · 648 · (γ + 2βu) · R(u),
///     R(u) = 2γ² − 9αβ − βγ u − β² u²,
/// ```
///
/// whose roots are the vertex m of D and, where D has real roots m ± w, the points m ± 3w. The
/// roots of the two factors are isolated in Bernstein form as those of the general N are; the
/// test for N ≡ 0 (a parabola drawn as a cubic) compares with bounds of the same terms.
fn cubic_sextactic(p: &[DVec2]) -> Option<Vec<f64>> {
    let CubicDets { a, b, c } = cubic_dets(p)?;
    let (alpha, gamma, beta) = (a, c - 2.0 * a, a - c + b);
    let d_bern = [18.0 * a, 9.0 * c, 18.0 * b];
    let d1 = [18.0 * gamma, 18.0 * (gamma + 2.0 * beta)];
    let r0 = 2.0 * gamma * gamma - 9.0 * alpha * beta;
    let r = [r0, r0 - 0.5 * beta * gamma, r0 - beta * gamma - beta * beta];
    let m = |q: &[f64]| q.iter().fold(0.0f64, |acc, x| acc.max(x.abs()));
    let (md, md1, e) = (m(&d_bern), m(&d1), (36.0 * beta).abs());
    // Bounds of the terms 3 Q' D = 6 D D' E and 8 D' Q = 8 D' (12 D E − 5 D'²), and of N.
    let size = 6.0 * md * md1 * e + 8.0 * md1 * (12.0 * md * e + 5.0 * md1 * md1) + md.powi(3);
    let nmax = 10.0 * 648.0 * md1 * m(&r);
    let mut out = Vec::new();
    if md == 0.0 || nmax <= CANCELLED_TERMS * size {
        return Some(out);
    }
    // The vertex of D: the root of the linear factor, where it changes sign.
    let vertex = (d1[0] * d1[1] < 0.0).then(|| d1[0] / (d1[0] - d1[1]));
    for u in vertex
        .into_iter()
        .chain(bernstein::sign_change_roots(&r, ROOT_TOL))
    {
        if u > 0.0 && u < 1.0 && bernstein::eval(&d_bern, u).abs() > DET_VANISHES * md {
            out.push(u);
        }
    }
    out.sort_by(f64::total_cmp);
    Some(out)
}

/// The numerator N(u) = 3 Q' D − 8 D' Q of dk/dt (see the module docs) as a Bernstein polynomial.
pub fn sextactic_polynomial(b: &Bezier) -> Vec<f64> {
    sextactic_polynomial_and_scale(b).0
}

/// N and the size of the two terms that cancel in it (max |coefficient| of 3Q'D plus that of
/// 8D'Q and max|D|³). N small against it means N ≡ 0 up to rounding: a conic arc, every point sextactic.
fn sextactic_polynomial_and_scale(b: &Bezier) -> (Vec<f64>, f64) {
    sextactic_polynomial_and_scale_of(b, &inflection_polynomial(b))
}

/// [`sextactic_polynomial_and_scale`] with D (`inflection_polynomial(b)`) given.
fn sextactic_polynomial_and_scale_of(b: &Bezier, d: &[f64]) -> (Vec<f64>, f64) {
    let d1 = bernstein::deriv(d);
    let d2 = bernstein::deriv(&d1);
    let d3 = bernstein::deriv(&d2);
    let e = det_poly(&b.derivative_points(2), &b.derivative_points(3));
    let e1 = bernstein::deriv(&e);
    use bernstein::{add, mul, scale};
    let q = add(
        &add(&scale(&mul(d, &e), 9.0), &scale(&mul(d, &d2), 3.0)),
        &scale(&mul(&d1, &d1), -5.0),
    );
    let q1 = add(
        &add(
            &scale(&add(&mul(&d1, &e), &mul(d, &e1)), 9.0),
            &scale(&add(&mul(&d1, &d2), &mul(d, &d3)), 3.0),
        ),
        &scale(&mul(&d1, &d2), -10.0),
    );
    let t1 = scale(&mul(&q1, d), 3.0);
    let t2 = scale(&mul(&d1, &q), -8.0);
    let m = |p: &[f64]| p.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    // N has the units of D³: rounding noise on a conic arc is tiny against max|D|³.
    let size = m(&t1) + m(&t2) + m(d).powi(3);
    (add(&t1, &t2), size)
}

/// [`piece_is_straight`] with D computed here (for a cubic without allocating).
fn bezier_is_straight(b: &Bezier) -> bool {
    match cubic_inflection_polynomial(b.points()) {
        Some(d) => piece_is_straight(b, max_abs(&d)),
        None => piece_is_straight(b, max_abs(&general_inflection_polynomial(b))),
    }
}

/// The largest |x| of the coefficients (0 for none).
#[inline]
fn max_abs(d: &[f64]) -> f64 {
    d.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// Whether a Bézier piece is straight: D vanishes to rounding ([`STRAIGHT_PIECE`]); `scale` is
/// the largest |coefficient| of D (D scales like length², as the control polygon's box squared).
#[inline]
fn piece_is_straight(b: &Bezier, scale: f64) -> bool {
    let (lo, hi) = b.control_box();
    scale <= STRAIGHT_PIECE * (hi - lo).length_squared()
}

/// The straight stretches of a curve, for every kind (see the module docs): sorted parameter
/// intervals where det(f', f'') vanishes to a tolerance scaled to the curve. A straight
/// polynomial piece or a line of a conic chain is one stretch; on other curves a stretch is a
/// run of flat grid samples (its ends to the grid spacing). A point (a constant curve) is one
/// stretch over the whole domain.
pub fn straight_stretches(c: &impl ParamCurve) -> Vec<(f64, f64)> {
    let (ta, tb) = c.domain();
    if let Some(signs) = c.conic_chain_signs() {
        let mut knots = vec![ta];
        knots.extend(c.breaks());
        knots.push(tb);
        return signs
            .iter()
            .zip(knots.windows(2))
            .filter(|(s, _)| **s == 0.0)
            .map(|(_, w)| (w[0], w[1]))
            .collect();
    }
    if let Some(pieces) = c.bernstein_pieces() {
        return pieces
            .iter()
            .filter(|(b, _, _)| bezier_is_straight(b))
            .map(|&(_, t0, t1)| (t0, t1))
            .collect();
    }
    let size = sampled_size(c);
    smooth_pieces(c)
        .into_iter()
        .flat_map(|(a, b)| grid_scan(c, a, b, size).stretches())
        .collect()
}

/// Whether the whole curve is straight (one straight stretch over its domain, or straight
/// pieces end to end).
pub fn is_straight(c: &impl ParamCurve) -> bool {
    let (ta, tb) = c.domain();
    let st = straight_stretches(c);
    let mut at = ta;
    let tol = STRETCH_JOIN * (tb - ta).abs();
    for (a, b) in st {
        if a > at + tol.max(2.0 * (tb - ta).abs() / GRID_SAMPLES as f64) {
            return false;
        }
        at = at.max(b);
    }
    at >= tb - tol.max(2.0 * (tb - ta).abs() / GRID_SAMPLES as f64)
}

fn sorted_unique(mut v: Vec<f64>, eps: f64) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    // In place: a value is dropped when it is within eps of the last one kept.
    v.dedup_by(|t, kept| (*t - *kept).partial_cmp(&eps) != Some(std::cmp::Ordering::Greater));
    v
}

/// The joints of a curve ([`ParamCurve::breaks`]) where its tangent direction jumps (corners of
/// a path): the unit tangents [`CORNER_PROBE`] of the domain either side differ by more than rounding
/// (cos < 1 − 1e-8, or |sin| > 1e-4). Sorted.
pub fn corners(c: &impl ParamCurve) -> Vec<f64> {
    let (a, b) = c.domain();
    let h = CORNER_PROBE * (b - a);
    c.breaks()
        .into_iter()
        .filter(|&t| t > a && t < b && is_corner(c, t, h))
        .collect()
}

/// Whether the tangent direction jumps at t (the test of [`corners`], with offset h).
pub(crate) fn is_corner(c: &impl ParamCurve, t: f64, h: f64) -> bool {
    let tl = c.deriv(t - h).normalize_or_zero();
    let tr = c.deriv(t + h).normalize_or_zero();
    tl.dot(tr) < 1.0 - CORNER_COSINE_GAP || det(tl, tr).abs() > CORNER_SINE
}

/// Parameters where f' = 0 (cusps and other singular points), sorted. For polynomial pieces the
/// common roots of x'(u) and y'(u); for other curves local minima of |f'| that vanish to 1e-9 of
/// the curve's typical speed.
pub fn cusps(c: &impl ParamCurve) -> Vec<f64> {
    if c.conic_chain_signs().is_some() {
        return Vec::new();
    }
    cusps_in(c, c.bernstein_pieces().as_deref())
}

/// The inflections of a chain of conic arcs and lines ([`ParamCurve::conic_chain_signs`]): the
/// joints between two arcs curving opposite ways (a line between them resets, as a straight
/// polynomial piece does in [`inflections`]).
fn conic_chain_inflections(c: &impl ParamCurve, signs: &[f64]) -> Vec<f64> {
    let breaks = c.breaks();
    signs
        .windows(2)
        .zip(&breaks)
        .filter(|(w, _)| w[0] * w[1] < 0.0)
        .map(|(_, &t)| t)
        .collect()
}

/// A curve's polynomial pieces ([`ParamCurve::bernstein_pieces`]), asked for once.
type Pieces<'a> = Option<&'a [(Bezier, f64, f64)]>;

/// [`cusps`] with the polynomial pieces given.
fn cusps_in(c: &impl ParamCurve, pieces: Pieces) -> Vec<f64> {
    let mut out = Vec::new();
    if let Some(pieces) = pieces {
        for &(ref b, t0, t1) in pieces {
            // The hodograph's control points (those of `derivative_points(1)`), first without
            // allocating: most pieces are settled by the tests below.
            let pts = b.points();
            let deg = pts.len().saturating_sub(1) as f64;
            let hodo = || pts.windows(2).map(|w| (w[1] - w[0]) * deg);
            let scale = hodo().fold(0.0f64, |m, p| m.max(p.length()));
            if scale == 0.0 {
                continue;
            }
            // f' = 0 needs both components to vanish: a component whose Bernstein coefficients
            // all have one strict sign never does (convex hull property).
            let one_sign =
                |axis: usize| hodo().all(|p| p[axis] > 0.0) || hodo().all(|p| p[axis] < 0.0);
            if one_sign(0) || one_sign(1) {
                continue;
            }
            let h = b.derivative_points(1);
            let hx = component(&h, 0);
            let hy = component(&h, 1);
            let cand = if bernstein::is_zero(&hx) {
                bernstein::roots_in_unit(&hy, ROOT_TOL)
            } else {
                bernstein::roots_in_unit(&hx, ROOT_TOL)
            };
            for u in cand {
                if de_len(&h, u) <= CUSP_SPEED * scale {
                    out.push(t0 + u * (t1 - t0));
                }
            }
        }
    } else {
        for (a, b) in smooth_pieces(c) {
            let n = GRID_SAMPLES;
            let h = (b - a) / n as f64;
            let speed: Vec<f64> = (0..=n)
                .map(|i| c.deriv(a + h * i as f64).length())
                .collect();
            let typical = speed
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .fold(0.0, f64::max);
            if typical == 0.0 {
                // A point: f' ≡ 0, no isolated singular point.
                continue;
            }
            for i in 1..n {
                // A local minimum of the samples (not the inside of a plateau: a line at
                // constant speed has none).
                if speed[i] <= speed[i - 1]
                    && speed[i] <= speed[i + 1]
                    && (speed[i] < speed[i - 1] || speed[i] < speed[i + 1])
                {
                    // Golden refine the minimum of |f'| on [t_{i−1}, t_{i+1}].
                    let (t, v, _) = super::numeric::golden_section(
                        |t| c.deriv(t).length(),
                        a + h * (i - 1) as f64,
                        a + h * (i + 1) as f64,
                        CUSP_MINIMUM_PARAM * (b - a),
                    );
                    if v <= CUSP_SPEED * typical {
                        out.push(t);
                    }
                }
            }
        }
    }
    sorted_unique(out, PARAM_ROUNDING)
}

fn de_len(h: &[DVec2], u: f64) -> f64 {
    super::bezier::de_casteljau(h, u).length()
}

/// All inflections: parameters where det(f', f'') changes sign (Käferböck 4.4, GPV section 6),
/// sorted. Zeros at singular points (cusps) are excluded; a straight piece (D ≡ 0) has none.
pub fn inflections(c: &impl ParamCurve) -> Vec<f64> {
    if let Some(signs) = c.conic_chain_signs() {
        return conic_chain_inflections(c, &signs);
    }
    let pieces = c.bernstein_pieces();
    inflections_excluding(c, pieces.as_deref(), &cusps_in(c, pieces.as_deref()), None)
}

/// Cusps, inflections and (when `sextactic`) sextactic points together, the cusps found once:
/// the same lists as [`cusps`], [`inflections`] and [`sextactic_points`].
pub fn critical_points(c: &impl ParamCurve, sextactic: bool) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    critical_points_in(c, c.bernstein_pieces().as_deref(), sextactic)
}

/// [`critical_points`] with the polynomial pieces given (`c.bernstein_pieces()`).
pub(crate) fn critical_points_in(
    c: &impl ParamCurve,
    pieces: Option<&[(Bezier, f64, f64)]>,
    sextactic: bool,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    if let Some(signs) = c.conic_chain_signs() {
        return (Vec::new(), conic_chain_inflections(c, &signs), Vec::new());
    }
    let cusp = cusps_in(c, pieces);
    // Without polynomial pieces both scan the same grid: once.
    let scans = if pieces.is_none() {
        Some(piece_scans(c))
    } else {
        None
    };
    let infl = inflections_excluding(c, pieces, &cusp, scans.as_deref());
    let sext = if sextactic {
        sextactic_excluding(c, pieces, &cusp, Some(&infl), scans.as_deref())
    } else {
        Vec::new()
    };
    (cusp, infl, sext)
}

/// [`inflections`] with the cusps given (and the grid scans, for a curve without `pieces`).
fn inflections_excluding(
    c: &impl ParamCurve,
    pieces: Pieces,
    cusp: &[f64],
    scans: Option<&[(f64, f64, GridScan)]>,
) -> Vec<f64> {
    let (ta, tb) = c.domain();
    let mut out = Vec::new();
    if let Some(pieces) = pieces {
        let mut prev_end_sign: Option<f64> = None;
        for (i, (b, t0, t1)) in pieces.iter().enumerate() {
            // A cubic's four coefficients without allocating.
            let (cubic, general);
            let d: &[f64] = match cubic_inflection_polynomial(b.points()) {
                Some(x) => {
                    cubic = x;
                    &cubic
                }
                None => {
                    general = general_inflection_polynomial(b);
                    &general
                }
            };
            let scale = max_abs(d);
            if piece_is_straight(b, scale) {
                prev_end_sign = None;
                continue;
            }
            for u in bernstein::sign_change_roots(d, ROOT_TOL) {
                if u > 0.0 && u < 1.0 {
                    out.push(t0 + u * (t1 - t0));
                }
            }
            // Curvature sign change across a joint (the signs at the ends: the first and last
            // coefficients that are not rounding; each only where a joint needs it).
            let sign_at = |x: &f64| x.abs() > COEFFICIENT_ZERO * scale;
            if let Some(s) = prev_end_sign
                && s * d.iter().copied().find(sign_at).unwrap_or(0.0) < 0.0
            {
                out.push(*t0);
            }
            prev_end_sign = if i + 1 < pieces.len() {
                d.iter().rev().copied().find(sign_at)
            } else {
                None
            };
        }
    } else {
        let own;
        let scans = match scans {
            Some(s) => s,
            None => {
                own = piece_scans(c);
                &own
            }
        };
        for (_, _, scan) in scans {
            out.extend(scan.inflections(c));
        }
    }
    let span = (tb - ta).abs();
    out.retain(|&t| t > ta && t < tb && cusp.iter().all(|&s| (s - t).abs() > SPLIT_MERGE * span));
    sorted_unique(out, PARAM_ROUNDING * span)
}

/// All sextactic points: parameters where dk/dr changes sign (the osculating conic has 6-point
/// contact; Ghosh–Petitjean–Vegter section 2.5), away from inflections and cusps, sorted.
pub fn sextactic_points(c: &impl ParamCurve) -> Vec<f64> {
    if c.conic_chain_signs().is_some() {
        return Vec::new();
    }
    let pieces = c.bernstein_pieces();
    sextactic_excluding(
        c,
        pieces.as_deref(),
        &cusps_in(c, pieces.as_deref()),
        None,
        None,
    )
}

/// [`sextactic_points`] with the cusps given (and the inflections and, for a curve without
/// `pieces`, the grid scans, if already known).
fn sextactic_excluding(
    c: &impl ParamCurve,
    pieces: Pieces,
    cusp: &[f64],
    infl: Option<&[f64]>,
    scans: Option<&[(f64, f64, GridScan)]>,
) -> Vec<f64> {
    let (ta, tb) = c.domain();
    let span = (tb - ta).abs();
    let mut out = Vec::new();
    if let Some(pieces) = pieces {
        for (b, t0, t1) in pieces {
            if let Some(us) = cubic_sextactic(b.points()) {
                // The straightness test only where there is something to drop.
                if !us.is_empty() && !bezier_is_straight(b) {
                    out.extend(us.into_iter().map(|u| t0 + u * (t1 - t0)));
                }
                continue;
            }
            let d = inflection_polynomial(b);
            let dscale = max_abs(&d);
            if piece_is_straight(b, dscale) {
                continue;
            }
            let (n, size) = sextactic_polynomial_and_scale_of(b, &d);
            let nmax = n.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            if dscale == 0.0 || nmax <= CANCELLED_TERMS * size {
                continue;
            }
            for u in bernstein::sign_change_roots(&n, ROOT_TOL) {
                if u > 0.0 && u < 1.0 && bernstein::eval(&d, u).abs() > DET_VANISHES * dscale {
                    out.push(t0 + u * (t1 - t0));
                }
            }
        }
    } else {
        let own;
        let scans = match scans {
            Some(s) => s,
            None => {
                own = piece_scans(c);
                &own
            }
        };
        for &(a, b, ref scan) in scans {
            // A conic arc (dk/dr ≡ 0 to rounding, measured against κ², which has the units of
            // dk/dr) has every point sextactic: report none.
            let probe = (0..=64).map(|i| a + (b - a) * i as f64 / 64.0);
            let (mut dk_max, mut kap2_max) = (0.0f64, 0.0f64);
            for t in probe {
                let d = c.derivs(t, 5);
                let v = affine_local(&d).dk_dr;
                if v.is_finite() {
                    dk_max = dk_max.max(v.abs());
                }
                let kap = super::invariants::euclidean_curvature_derivs(&d).0;
                if kap.is_finite() {
                    kap2_max = kap2_max.max(kap * kap);
                }
            }
            if dk_max <= CONIC_DK_DR * kap2_max {
                continue;
            }
            // dk/dr is undefined on straight stretches (k has D in its denominator): no
            // sextactic point there or within two grid steps of one.
            let margin = 2.0 * (b - a) / GRID_SAMPLES as f64;
            let straight = scan.stretches();
            let on_straight = |t: f64| {
                straight
                    .iter()
                    .any(|&(s0, s1)| t >= s0 - margin && t <= s1 + margin)
            };
            out.extend(grid_sign_changes(
                |t| {
                    if on_straight(t) {
                        f64::NAN
                    } else {
                        affine_local(&c.derivs(t, 5)).dk_dr
                    }
                },
                a,
                b,
                GRID_SAMPLES,
            ));
        }
        // Sign changes of dk/dr through the pole at an inflection are not sextactic points.
        let infl = match infl {
            Some(v) => v.to_vec(),
            None => inflections_excluding(c, None, cusp, Some(scans)),
        };
        out.retain(|&t| infl.iter().all(|&s| (s - t).abs() > NEAR_INFLECTION * span));
    }
    out.retain(|&t| t > ta && t < tb && cusp.iter().all(|&s| (s - t).abs() > SPLIT_MERGE * span));
    sorted_unique(out, PARAM_ROUNDING * span)
}

#[cfg(test)]
mod tests;

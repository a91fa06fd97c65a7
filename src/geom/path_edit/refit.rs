//! Deleting a node the way Glyphs and Inkscape do: the two segments that meet at it become one
//! segment fitted to their shape, with the outer end points and end tangent directions kept
//! (so the joints with the rest of the path keep their tangents), and the fit's two-sided
//! distance to the old shape reported against a tolerance.
//!
//! The fit (Schneider, "An algorithm for automatically fitting digitized curves", Graphics
//! Gems 1990): the cubic P0, P0 + α T0, P3 − β T3, P3 with unit end tangents T0, T3 and
//! handle lengths α, β minimising Σ_j |B(u_j) − d_j|² over samples d_j of the old segments,
//! a 2 × 2 linear least-squares problem at normalised chord length parameters u_j for a start;
//! then Gauss–Newton on (α, β) with every u_j at its foot point (the normal distances are the
//! residuals), which converges quadratically where the shape allows a zero residual (Schneider's
//! alternation of fit and reparametrisation only converges linearly, and slowly). Two lines
//! become one line.

use glam::DVec2;

use super::{EditError, check_node, incoming, outgoing, rebuild};
use crate::geom::bezier::Bezier;
use crate::geom::curve::ParamCurve;
use crate::geom::path::Path;

/// Samples per old segment in the fit.
const FIT_SAMPLES: usize = 32;
/// Most Gauss–Newton steps of the fit.
const FIT_ROUNDS: usize = 50;
/// Samples per curve of [`two_sided_deviation`] (each refined by Newton projection).
const DEVIATION_SAMPLES: usize = 128;

/// The result of [`delete_node`].
#[derive(Debug, Clone, PartialEq)]
pub struct NodeDeletion {
    /// The path without the node.
    pub path: Path,
    /// Two-sided distance between the old segments at the node and their replacement
    /// ([`two_sided_deviation`]); 0 where an open end's segment was dropped.
    pub deviation: f64,
    /// Whether `deviation` ≤ the tolerance asked for (the best single segment with the kept
    /// tangents may not reach it, e.g. across a sharp corner: the caller decides whether to
    /// keep the result).
    pub within_tolerance: bool,
}

/// Deletes node `node`. At an open end the end segment is dropped (nothing is fitted). Inside,
/// or anywhere on a closed path, the segments before and after the node become one: a line if
/// both are lines, otherwise the fitted cubic (module docs). `tolerance` (≥ 0, absolute) is what
/// [`NodeDeletion::within_tolerance`] compares with. Errors: no such node, a one-segment path,
/// a bad tolerance.
pub fn delete_node(path: &Path, node: usize, tolerance: f64) -> Result<NodeDeletion, EditError> {
    check_node(path, node)?;
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        return Err(EditError::Tolerance(tolerance));
    }
    let n = path.len();
    if n == 1 {
        return Err(EditError::OnlySegment);
    }
    let segs = path.segments();
    let (Some(i), Some(j)) = (incoming(path, node), outgoing(path, node)) else {
        // An open end: drop its segment.
        let rest = if node == 0 {
            &segs[1..]
        } else {
            &segs[..n - 1]
        };
        return Ok(NodeDeletion {
            path: rebuild(rest.to_vec(), false)?,
            deviation: 0.0,
            within_tolerance: true,
        });
    };
    let (a, b) = (&segs[i], &segs[j]);
    let merged = merge_segments(a, b)?;
    let old = Path::from_beziers(vec![a.clone(), b.clone()], false)?;
    let deviation = two_sided_deviation(&old, &merged);
    let mut out: Vec<Bezier> = Vec::with_capacity(n - 1);
    if path.is_closed() && node == 0 {
        // The closing joint: the merged segment replaces the last and the first.
        out.extend_from_slice(&segs[1..n - 1]);
        out.push(merged);
    } else {
        out.extend_from_slice(&segs[..i]);
        out.push(merged);
        out.extend_from_slice(&segs[j + 1..]);
    }
    Ok(NodeDeletion {
        path: rebuild(out, path.is_closed())?,
        deviation,
        within_tolerance: deviation <= tolerance,
    })
}

/// One segment for `a` followed by `b`: a line for two lines, the fitted cubic otherwise.
fn merge_segments(a: &Bezier, b: &Bezier) -> Result<Bezier, EditError> {
    let p0 = a.points()[0];
    let p3 = b.points()[b.degree()];
    let t0 = start_direction(a);
    let t3 = start_direction(&b.reversed()).map(|v| -v);
    match (a.degree(), b.degree(), t0, t3) {
        (1, 1, _, _) | (_, _, None, _) | (_, _, _, None) => Ok(Bezier::new(vec![p0, p3])?),
        (_, _, Some(t0), Some(t3)) => Ok(fit_cubic(a, b, p0, t0, p3, t3)?),
    }
}

/// The unit direction of travel at the start of a segment: towards the first control point
/// that differs from the start (`None` if all coincide).
fn start_direction(s: &Bezier) -> Option<DVec2> {
    let p = s.points();
    p[1..].iter().find_map(|q| (*q - p[0]).try_normalize())
}

/// Samples of a then b at equal parameter steps (the shared joint once).
fn samples(a: &Bezier, b: &Bezier) -> Vec<DVec2> {
    let mut d = Vec::with_capacity(2 * FIT_SAMPLES + 1);
    for (k, s) in [a, b].into_iter().enumerate() {
        let first = usize::from(k > 0);
        for m in first..=FIT_SAMPLES {
            d.push(s.eval(m as f64 / FIT_SAMPLES as f64));
        }
    }
    d
}

/// The fitted cubic of the module docs. Two starts, the better result kept: normalised chord
/// length parameters, and parameters linear in each old segment's own, u = λ s on the first
/// and λ + (1 − λ) s on the second, with λ minimising the linear least-squares residual
/// ([`best_split`]; where the two segments are the subdivision of one cubic at λ* this start
/// is exact at λ = λ*). From each, [`gauss_newton`].
fn fit_cubic(
    a: &Bezier,
    b: &Bezier,
    p0: DVec2,
    t0: DVec2,
    p3: DVec2,
    t3: DVec2,
) -> Result<Bezier, crate::geom::GeomError> {
    let d = samples(a, b);
    let ends = Ends { p0, t0, p3, t3 };
    let residual = |lambda: f64| {
        let u = split_parameters(lambda);
        let (al, be) = handle_lengths(&d, &u, &ends);
        squared_distances(&ends.cubic(al, be), &d, &u)
    };
    let lambda = best_split(&residual);
    let (c1, e1) = gauss_newton(&d, split_parameters(lambda), &ends);
    let (c2, e2) = gauss_newton(&d, chord_parameters(&d), &ends);
    let best = if e2 < e1 { c2 } else { c1 };
    Bezier::new(best.to_vec())
}

/// Steps of the scan of [`best_split`].
const SPLIT_SCAN: usize = 64;

/// The λ ∈ (0, 1) minimising `residual`: a scan at λ = k / [`SPLIT_SCAN`], each local minimum
/// of it refined by golden section on its two neighbouring steps, the best kept (the residual
/// need not be unimodal: a sharp turn makes several valleys).
fn best_split(residual: &dyn Fn(f64) -> f64) -> f64 {
    let step = 1.0 / SPLIT_SCAN as f64;
    let r: Vec<f64> = (1..SPLIT_SCAN).map(|k| residual(k as f64 * step)).collect();
    let last = r.len() - 1;
    (0..=last)
        .filter(|&k| (k == 0 || r[k] <= r[k - 1]) && (k == last || r[k] <= r[k + 1]))
        .map(|k| {
            let c = (k + 1) as f64 * step;
            let (x, v, _) = crate::geom::numeric::golden_section(
                residual,
                (c - step).max(1e-3),
                (c + step).min(1.0 - 1e-3),
                1e-13,
            );
            (x, v)
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(0.5, |(x, _)| x)
}

/// The fixed ends and unit end tangents of the fitted cubic.
#[derive(Debug, Clone, Copy)]
struct Ends {
    p0: DVec2,
    t0: DVec2,
    p3: DVec2,
    t3: DVec2,
}

impl Ends {
    /// P0, P0 + α T0, P3 − β T3, P3.
    fn cubic(&self, al: f64, be: f64) -> [DVec2; 4] {
        [
            self.p0,
            self.p0 + self.t0 * al,
            self.p3 - self.t3 * be,
            self.p3,
        ]
    }
}

/// The parameters u = λ s of the first segment's samples and λ + (1 − λ) s of the second's
/// (the sample layout of [`samples`]).
fn split_parameters(lambda: f64) -> Vec<f64> {
    let f = FIT_SAMPLES as f64;
    let first = (0..=FIT_SAMPLES).map(|m| lambda * m as f64 / f);
    let second = (1..=FIT_SAMPLES).map(|m| lambda + (1.0 - lambda) * m as f64 / f);
    first.chain(second).collect()
}

/// Gauss–Newton on (α, β) with the samples' parameters at their foot points, from the
/// least-squares lengths at the parameters `u` (variable projection: the residual of sample j
/// is its signed normal distance e_j = (B(u_j) − d_j)·n_j, whose derivatives are
/// ∂B/∂α·n_j = b₁(u_j) T0·n_j and ∂B/∂β·n_j = −b₂(u_j) T3·n_j, the tangential motion of the
/// foot point being free), each step halved until the squared distance sum decreases; at most
/// [`FIT_ROUNDS`] steps. On a zero-residual problem it converges quadratically. Returns the
/// cubic and its sum of squared distances.
fn gauss_newton(d: &[DVec2], mut u: Vec<f64>, ends: &Ends) -> ([DVec2; 4], f64) {
    let (mut al, mut be) = handle_lengths(d, &u, ends);
    project_all(&ends.cubic(al, be), d, &mut u);
    let mut energy = squared_distances(&ends.cubic(al, be), d, &u);
    let scale = (ends.p3 - ends.p0).length().max(al).max(be);
    for _ in 0..FIT_ROUNDS {
        let Some((da, db)) = gauss_newton_step(&ends.cubic(al, be), d, &u, ends.t0, ends.t3) else {
            break;
        };
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            let (na, nb) = (al + lambda * da, be + lambda * db);
            if na > 0.0 && nb > 0.0 {
                let mut nu = u.clone();
                project_all(&ends.cubic(na, nb), d, &mut nu);
                let ne = squared_distances(&ends.cubic(na, nb), d, &nu);
                if ne < energy {
                    (al, be, u, energy) = (na, nb, nu, ne);
                    accepted = true;
                    break;
                }
            }
            lambda *= 0.5;
        }
        if !accepted || (lambda * (da.abs() + db.abs())) <= 1e-15 * scale {
            break;
        }
    }
    (ends.cubic(al, be), energy)
}

/// Foot-point parameters of every sample on the cubic, from the current ones.
fn project_all(c: &[DVec2; 4], d: &[DVec2], u: &mut [f64]) {
    for (uj, dj) in u.iter_mut().zip(d) {
        *uj = newton_foot(c, *dj, *uj);
    }
}

/// Σ |B(u_j) − d_j|².
fn squared_distances(c: &[DVec2; 4], d: &[DVec2], u: &[f64]) -> f64 {
    u.iter()
        .zip(d)
        .map(|(&s, &dj)| (crate::geom::bezier::de_casteljau(c, s) - dj).length_squared())
        .sum()
}

/// The Gauss–Newton step (δα, δβ) of [`fit_cubic`] (`None` where the normal equations are
/// singular).
fn gauss_newton_step(
    c: &[DVec2; 4],
    d: &[DVec2],
    u: &[f64],
    t0: DVec2,
    t3: DVec2,
) -> Option<(f64, f64)> {
    let Ok(b) = Bezier::new(c.to_vec()) else {
        return None;
    };
    let (mut c00, mut c01, mut c11, mut g0, mut g1) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&s, &dj) in u.iter().zip(d) {
        let q = b.derivs_at(s, 1);
        let Some(n) = q[1].perp().try_normalize() else {
            continue;
        };
        let r = 1.0 - s;
        let (b1, b2) = (3.0 * s * r * r, 3.0 * s * s * r);
        let (j0, j1) = (b1 * t0.dot(n), -b2 * t3.dot(n));
        let e = (q[0] - dj).dot(n);
        c00 += j0 * j0;
        c01 += j0 * j1;
        c11 += j1 * j1;
        g0 += j0 * e;
        g1 += j1 * e;
    }
    let det = c00 * c11 - c01 * c01;
    if !(det.abs() > 1e-14 * (c00 * c11) && det.is_finite()) {
        return None;
    }
    Some(((-g0 * c11 + g1 * c01) / det, (-c00 * g1 + c01 * g0) / det))
}

/// Normalised cumulative chord length of the samples (uniform if they are all one point).
fn chord_parameters(d: &[DVec2]) -> Vec<f64> {
    let mut u = vec![0.0; d.len()];
    for k in 1..d.len() {
        u[k] = u[k - 1] + (d[k] - d[k - 1]).length();
    }
    let total = u[u.len() - 1];
    let last = (d.len() - 1) as f64;
    for (k, v) in u.iter_mut().enumerate() {
        *v = if total > 0.0 {
            *v / total
        } else {
            k as f64 / last
        };
    }
    u
}

/// The least-squares handle lengths (α, β) for fixed parameters; where the normal equations are
/// singular or give a handle pointing backwards, a third of the chord each (Schneider's
/// fallback).
fn handle_lengths(d: &[DVec2], u: &[f64], ends: &Ends) -> (f64, f64) {
    let Ends { p0, t0, p3, t3 } = *ends;
    let (mut c00, mut c01, mut c11, mut x0, mut x1) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&s, &dj) in u.iter().zip(d) {
        let r = 1.0 - s;
        let (b0, b1, b2, b3) = (r * r * r, 3.0 * s * r * r, 3.0 * s * s * r, s * s * s);
        let (a1, a2) = (t0 * b1, -t3 * b2);
        let rest = dj - p0 * (b0 + b1) - p3 * (b2 + b3);
        c00 += a1.dot(a1);
        c01 += a1.dot(a2);
        c11 += a2.dot(a2);
        x0 += a1.dot(rest);
        x1 += a2.dot(rest);
    }
    let det = c00 * c11 - c01 * c01;
    let chord = (p3 - p0).length();
    let (mut alpha, mut beta) = if det.abs() > 1e-12 * (c00 * c11).max(f64::MIN_POSITIVE) {
        ((x0 * c11 - x1 * c01) / det, (c00 * x1 - c01 * x0) / det)
    } else {
        (f64::NAN, f64::NAN)
    };
    if !(alpha > 0.0 && beta > 0.0 && alpha.is_finite() && beta.is_finite()) {
        (alpha, beta) = (chord / 3.0, chord / 3.0);
    }
    (alpha, beta)
}

/// Up to eight Newton steps of the foot-point condition (B(u) − d)·B'(u) = 0, kept in [0, 1].
fn newton_foot(c: &[DVec2; 4], d: DVec2, u: f64) -> f64 {
    let b = Bezier::new(c.to_vec());
    let Ok(b) = b else { return u };
    let mut s = u;
    for _ in 0..8 {
        let q = b.derivs_at(s, 2);
        let r = q[0] - d;
        let h = q[1].dot(q[1]) + r.dot(q[2]);
        if h.is_nan() || h <= 0.0 {
            break;
        }
        let next = (s - r.dot(q[1]) / h).clamp(0.0, 1.0);
        if next == s {
            break;
        }
        s = next;
    }
    s
}

/// Two-sided (Hausdorff) distance between two curves: the larger of max over samples of one of
/// the distance to the other, each distance from [`super::nearest_parameter`] (coarse samples
/// refined by Newton projection), [`DEVIATION_SAMPLES`] samples per smooth piece. NaN if a
/// curve does not evaluate.
pub fn two_sided_deviation(a: &impl ParamCurve, b: &impl ParamCurve) -> f64 {
    one_sided(a, b).max(one_sided(b, a))
}

/// max over samples x of `from` of dist(x, `to`).
fn one_sided(from: &impl ParamCurve, to: &impl ParamCurve) -> f64 {
    let (a, b) = from.domain();
    let mut knots = vec![a];
    knots.extend(from.breaks());
    knots.push(b);
    let mut worst: f64 = 0.0;
    for w in knots.windows(2) {
        for k in 0..=DEVIATION_SAMPLES {
            let t = w[0] + (w[1] - w[0]) * k as f64 / DEVIATION_SAMPLES as f64;
            match super::nearest_parameter(to, from.eval(t)) {
                Some((_, d)) => worst = worst.max(d),
                None => return f64::NAN,
            }
        }
    }
    worst
}

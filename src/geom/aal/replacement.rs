//! The piecewise parabolic replacement curve f̃ of Käferböck 4.1: arc j the quadratic Bézier
//! p_j, c_j, p_{j+1} whose tangents at p_j are p_{j+1} − p_{j−1} (eq. (15) for its signed affine
//! arc length S_j), its affine arc length parametrisation, the line construction's next
//! intersection (4.3), and the curve parameter of a point of f̃.

// `!(x > 0.0)` and friends are deliberate here: they are also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec2;

use super::super::curve::{ParamCurve, det};
use super::super::error::{GeomError, NonFinite};
use super::SamplingMode;
use super::sampling::{Eval, sample_params};

/// The replacement curve: arc j is p_j + u e_j + u² w_j, u ∈ [0, 1] (a quadratic Bézier
/// p_j, c_j, p_{j+1}: e_j = 2 (c_j − p_j), w_j = p_j − 2 c_j + p_{j+1}).
pub(super) struct Replacement {
    pub(super) p: Vec<DVec2>,
    e: Vec<DVec2>,
    w: Vec<DVec2>,
    /// Original parameter of each sample.
    t: Vec<f64>,
    /// Signed affine arc length of each arc.
    pub(super) s: Vec<f64>,
    /// Cumulative |S_j|: cum[j] = Σ_{i<j} |S_i|.
    pub(super) cum: Vec<f64>,
}

impl Replacement {
    pub(super) fn arcs(&self) -> usize {
        self.p.len() - 1
    }

    pub(super) fn eval(&self, tau: f64) -> DVec2 {
        let n = self.arcs();
        let j = (tau.floor().max(0.0) as usize).min(n - 1);
        let u = tau - j as f64;
        self.p[j] + u * self.e[j] + u * u * self.w[j]
    }

    /// Cumulative affine arc length at τ (linear in u on each arc; continued past the end).
    pub(super) fn length_at(&self, tau: f64) -> f64 {
        let n = self.arcs();
        let j = (tau.floor().max(0.0) as usize).min(n - 1);
        let u = tau - j as f64;
        self.cum[j] + u * self.s[j].abs()
    }

    /// τ where the cumulative affine arc length reaches `target` (clamped to [0, N]).
    pub(super) fn tau_at_length(&self, target: f64) -> f64 {
        let n = self.arcs();
        let j = self
            .cum
            .partition_point(|&c| c <= target)
            .saturating_sub(1)
            .min(n - 1);
        let sj = self.s[j].abs();
        let u = if sj > 0.0 {
            ((target - self.cum[j]) / sj).clamp(0.0, 1.0)
        } else {
            0.0
        };
        j as f64 + u
    }

    /// The first τ > tau on arcs tau..arc_limit (exclusive) where det(v, f̃(τ) − x) = a; on the
    /// last arc of the curve (when `extend`) the parabola is continued past u = 1.
    #[inline]
    pub(super) fn next_vertex(
        &self,
        v: DVec2,
        x: DVec2,
        tau: f64,
        a: f64,
        arc_limit: usize,
        extend: bool,
    ) -> Option<(f64, DVec2)> {
        let n = self.arcs();
        let sigma = a.signum();
        let mut j = (tau.floor().max(0.0) as usize).min(n - 1);
        let mut u0 = tau - j as f64;
        let limit = arc_limit.min(n);
        while j < limit {
            let last = j + 1 == n;
            let c0 = sigma * (det(v, self.p[j] - x) - a);
            let c1 = sigma * det(v, self.e[j]);
            let c2 = sigma * det(v, self.w[j]);
            let umax = if last && extend { f64::INFINITY } else { 1.0 };
            // Quick rejection: negative at the arc's end and no interior maximum above zero.
            let end_val = c0 + c1 + c2;
            let may_cross = end_val >= 0.0 || umax > 1.0 || {
                c2 < 0.0 && {
                    let us = -c1 / (2.0 * c2);
                    us > u0 && us < 1.0 && c0 + us * (c1 + us * c2) >= 0.0
                }
            };
            if may_cross && let Some(u) = first_root_after(c0, c1, c2, u0, umax) {
                let pt = self.p[j] + u * self.e[j] + u * u * self.w[j];
                return Some((j as f64 + u, pt));
            }
            j += 1;
            u0 = 0.0;
        }
        None
    }
}

/// The smallest root u of c0 + c1 u + c2 u² in (u0, umax].
fn first_root_after(c0: f64, c1: f64, c2: f64, u0: f64, umax: f64) -> Option<f64> {
    let scale = c1.abs().max(c0.abs()).max(f64::MIN_POSITIVE);
    let mut best: Option<f64> = None;
    let mut consider = |r: f64| {
        if r.is_finite() && r > u0 && r <= umax && best.is_none_or(|b| r < b) {
            best = Some(r);
        }
    };
    if c2.abs() <= 1e-14 * scale {
        if c1 != 0.0 {
            consider(-c0 / c1);
        }
    } else {
        let disc = c1 * c1 - 4.0 * c2 * c0;
        if disc < 0.0 {
            return None;
        }
        let sgn = if c1 >= 0.0 { 1.0 } else { -1.0 };
        let q = -0.5 * (c1 + sgn * disc.sqrt());
        if q != 0.0 {
            consider(q / c2);
            consider(c0 / q);
        } else {
            consider(0.0);
        }
    }
    best
}

/// The replacement curve f̃ through samples of the curve on the pieces [bounds_i, bounds_{i+1}]
/// ([`sample_params`]) with the tangents of Käferböck 4.1: p_{j+1} − p_{j−1} inside, the curve's
/// exact one-sided tangents at the ends and at the bounds (never a linear ghost point; a
/// quadratic extrapolation where the curve's derivatives vanish there). Also the index of each
/// bound among the samples.
pub(super) fn replacement_curve<C: ParamCurve + ?Sized>(
    curve: &C,
    ev: &Eval<'_, C>,
    sampling: SamplingMode,
    bounds: &[f64],
    samples: usize,
) -> Result<(Replacement, Vec<usize>), GeomError> {
    let (ta, tb) = (bounds[0], bounds[bounds.len() - 1]);
    let (tt, boundary_idx) = sample_params(ev, sampling, bounds, samples)?;
    let mut pt = Vec::with_capacity(tt.len());
    for &t in &tt {
        let p = ev.point(t);
        if !p.is_finite() {
            return Err(NonFinite::CurvePoint { t, point: p }.into());
        }
        pt.push(p);
    }
    let ns = pt.len();
    let mut in_dir = vec![DVec2::ZERO; ns];
    let mut out_dir = vec![DVec2::ZERO; ns];
    for j in 1..ns - 1 {
        in_dir[j] = pt[j + 1] - pt[j - 1];
        out_dir[j] = in_dir[j];
    }
    let tscale = (tb - ta) / (ns - 1) as f64;
    let (lo, hi) = pt
        .iter()
        .fold((pt[0], pt[0]), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let size = (hi - lo).length();
    let quad_start = 4.0 * pt[1] - 3.0 * pt[0] - pt[2];
    let quad_end = 3.0 * pt[ns - 1] - 4.0 * pt[ns - 2] + pt[ns - 3];
    out_dir[0] = Eval::tangent(curve, ta, 1.0, tscale, size).unwrap_or(quad_start);
    in_dir[ns - 1] = Eval::tangent(curve, tb, -1.0, tscale, size).unwrap_or(quad_end);
    for &j in &boundary_idx[1..bounds.len() - 1] {
        let t = tt[j];
        let fwd = Eval::tangent(curve, t, 1.0, tscale, size).unwrap_or(in_dir[j]);
        let bwd = Eval::tangent(curve, t, -1.0, tscale, size).unwrap_or(in_dir[j]);
        out_dir[j] = fwd;
        in_dir[j] = bwd;
    }
    if in_dir.iter().chain(&out_dir).any(|d| !d.is_finite()) {
        return Err(NonFinite::Computed("a tangent of the curve").into());
    }
    Ok((build_replacement(pt, tt, &in_dir, &out_dir), boundary_idx))
}

/// Tangent line directions at the samples: `out_dir[j]` leaving p_j (for arc j), `in_dir[j]`
/// arriving at p_j (for arc j − 1).
pub(super) fn build_replacement(
    p: Vec<DVec2>,
    t: Vec<f64>,
    in_dir: &[DVec2],
    out_dir: &[DVec2],
) -> Replacement {
    let n = p.len() - 1;
    let mut e = Vec::with_capacity(n);
    let mut w = Vec::with_capacity(n);
    let mut s = Vec::with_capacity(n);
    for j in 0..n {
        let v = p[j + 1] - p[j];
        let d0 = out_dir[j];
        let d1 = in_dir[j + 1];
        let dd = det(d0, d1);
        // v = λ d0 + μ d1: c = p_j + λ d0 = p_{j+1} − μ d1.
        let lambda = det(v, d1) / dd;
        let mu = det(d0, v) / dd;
        let c = if lambda > 0.0 && mu > 0.0 && lambda.is_finite() && mu.is_finite() {
            p[j] + lambda * d0
        } else {
            // No convex parabola fits the tangents: a straight arc (affine length 0).
            0.5 * (p[j] + p[j + 1])
        };
        let area = det(c - p[j], p[j + 1] - c);
        s.push((4.0 * area).cbrt());
        e.push(2.0 * (c - p[j]));
        w.push(p[j] - 2.0 * c + p[j + 1]);
    }
    let mut cum = Vec::with_capacity(n + 1);
    let mut acc = 0.0;
    cum.push(0.0);
    for sj in &s {
        acc += sj.abs();
        cum.push(acc);
    }
    Replacement { p, e, w, t, s, cum }
}

/// The parameter on the original curve of f̃(τ): the point of f on the line through f̃(τ) along
/// the arc's axis w_j (Newton from the linear interpolation of the end parameters). Past the end
/// of f̃: linear extrapolation.
pub(super) fn curve_param<C: ParamCurve + ?Sized>(
    rep: &Replacement,
    ev: &Eval<'_, C>,
    tau: f64,
) -> f64 {
    let n = rep.arcs();
    let j = (tau.floor().max(0.0) as usize).min(n - 1);
    let u = tau - j as f64;
    let (t0, t1) = (rep.t[j], rep.t[j + 1]);
    let guess = t0 + u * (t1 - t0);
    if !(0.0..=1.0).contains(&u) {
        return guess;
    }
    if u == 0.0 || u == 1.0 {
        return if u == 0.0 { t0 } else { t1 };
    }
    let x = rep.eval(tau);
    let axis = rep.w[j];
    if axis.length_squared() == 0.0 {
        return guess;
    }
    let mut t = guess;
    for _ in 0..8 {
        let (f, d) = ev.point_deriv(t);
        let g = det(f - x, axis);
        let dg = det(d, axis);
        if dg == 0.0 || !dg.is_finite() {
            return guess;
        }
        let nt = t - g / dg;
        if !(nt >= t0 - (t1 - t0) && nt <= t1 + (t1 - t0)) {
            return guess;
        }
        let done = (nt - t).abs() <= 1e-13 * (t1 - t0).abs();
        t = nt;
        if done {
            break;
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::super::tests::ellipse;
    use super::*;

    #[test]
    fn eq15_matches_parabola_construction() {
        // Interior arcs with tangents p_{j+1} − p_{j−1}: S_j³ = 4 A*_j A*_{j+1}/(A*_j + B*_j + A*_{j+1}).
        let e = ellipse(2.0, 1.0, 0.0, 2.0);
        let ev: Eval<'_, _> = Eval::Generic(&e);
        let tt: Vec<f64> = (0..=20)
            .map(|j| 0.1 * j as f64 + 0.01 * (j as f64).sin())
            .collect();
        let p: Vec<DVec2> = tt.iter().map(|&t| ev.point(t)).collect();
        let mut dir = vec![DVec2::ZERO; p.len()];
        for j in 1..p.len() - 1 {
            dir[j] = p[j + 1] - p[j - 1];
        }
        dir[0] = e.derivs(0.0, 1)[1];
        dir[20] = e.derivs(2.0, 1)[1];
        let rep = build_replacement(p.clone(), tt, &dir, &dir);
        for j in 1..18 {
            let a_j = det(p[j] - p[j - 1], p[j + 1] - p[j]);
            let a_j1 = det(p[j + 1] - p[j], p[j + 2] - p[j + 1]);
            let b_j = det(p[j] - p[j - 1], p[j + 2] - p[j + 1]);
            let s15 = (4.0 * a_j * a_j1 / (a_j + b_j + a_j1)).cbrt();
            assert!(
                (rep.s[j] - s15).abs() < 1e-12 * s15,
                "arc {j}: {} vs {s15}",
                rep.s[j]
            );
        }
    }
}

//! G2 runs (`--smooth`): the off-curve points as an affine arc length polygon within each
//! inflection-free piece (Käferböck 2.5).
//!
//! A run S, c_0, …, c_{n−1}, E is the uniform quadratic B-spline of the polygon X_0 … X_{n+1} =
//! 2S − c_0, c_0, …, c_{n−1}, 2E − c_{n−1} (the virtual end vertices put the first and last
//! joints at S and E). With A_v = det(X_v − X_{v−1}, X_{v+1} − X_v), the curvatures at the joint
//! m_p = (c_{p−1} + c_p)/2 (p = 1 … n − 1) are A_p/|e|³ from arc p − 1 and A_{p+1}/|e|³ from arc
//! p, e = c_p − c_{p−1} (the same |e| both sides), so the run is curvature continuous at m_p
//! exactly when A_p = A_{p+1}: equal areas, the discrete affine arc length parametrisation.
//!
//! A parabolic arc does not inflect, so where the target inflects some joint must carry a jump
//! of the curvature's sign. Each inflection of the target (a sign change of det(C', C''), inside
//! a segment or across a joint of segments, found in closed form) frees the one joint whose foot
//! is nearest to it; every other joint gets the equal-area row A_p − A_{p+1} = 0. The pieces
//! between the freed joints are then affine arc length polygons with their own constant A (of
//! either sign) — Käferböck 4.4's concatenation, the pieces joined at an edge instead of a shared
//! vertex, so only one joint per inflection has a curvature jump.
//!
//! The fit ([`fit_run_g2`]) starts from the plain minimax fit ([`super::fit::fit_run`]) and runs
//! the same reweighted least squares with the linearised rows as a heavy penalty; after every
//! step a Newton projection (minimum-norm steps −Gᵀ(GGᵀ)⁻¹g, banded) puts the iterate back on the
//! manifold to rounding, so every iterate is G2 at its constrained joints. The certificate is the
//! same as for any run.

use glam::DVec2;

use super::fit::{Fitted, G2Start, W_G2, fit_core, fit_run, solve_banded};
use super::run::QuadraticRun;
use super::target::Target;

/// Weight of the linearised equal-area rows against the mean diagonal of the least squares
/// normal equations (per unit of |∇g|²).
const PENALTY: f64 = 1e4;

/// A projection stops when every row is within this of its areas' size (one that does not
/// converge is still accepted within the areas' rounding, [`ROUNDING_ROWS`]).
const PROJECT_REL: f64 = 1e-13;

/// The rounding of a row g = A_p − A_{p+1} in units of ε · (coordinate size) · (chord): two
/// determinants of differences of four vertices, each difference rounded once.
const ROUNDING_ROWS: f64 = 8.0;

/// The unknowns' frame of a fit: x = (a, c_1, …, c_{n−2}, b) with c_0 = S + a·t0 and
/// c_{n−1} = E − b·t1 (n ≥ 2).
pub(super) struct Frame {
    pub n: usize,
    pub s: DVec2,
    pub e: DVec2,
    pub t0: DVec2,
    pub t1: DVec2,
}

/// One equal-area row: g, its sparse gradient (unknown index, value) and its areas' size.
type Row = (f64, Vec<(usize, f64)>, f64);

/// ∂A/∂(P, Q, R) for A = det(Q − P, R − Q).
fn area_gradient(p: DVec2, q: DVec2, r: DVec2) -> [DVec2; 3] {
    let (u, v) = (q - p, r - q);
    [
        DVec2::new(-v.y, v.x),
        DVec2::new(v.y + u.y, -v.x - u.x),
        DVec2::new(-u.y, u.x),
    ]
}

impl Frame {
    /// Extended vertex v ∈ 0 … n + 1 and its dependence on the unknowns: (index, ∂X_v/∂x_index).
    fn vertex(&self, x: &[f64], v: usize) -> (DVec2, [(usize, DVec2); 2]) {
        let n = self.n;
        let nu = 2 * n - 2;
        let none = (usize::MAX, DVec2::ZERO);
        if v == 0 {
            (self.s - self.t0 * x[0], [(0, -self.t0), none])
        } else if v == 1 {
            (self.s + self.t0 * x[0], [(0, self.t0), none])
        } else if v == n {
            (self.e - self.t1 * x[nu - 1], [(nu - 1, -self.t1), none])
        } else if v == n + 1 {
            (self.e + self.t1 * x[nu - 1], [(nu - 1, self.t1), none])
        } else {
            let k = v - 1;
            (
                DVec2::new(x[2 * k - 1], x[2 * k]),
                [(2 * k - 1, DVec2::X), (2 * k, DVec2::Y)],
            )
        }
    }

    /// The row of joint p: g = A_p − A_{p+1}, its gradient (unknown index, value; sorted, at
    /// most 8 entries) and the size max(|A_p|, |A_{p+1}|).
    fn row(&self, x: &[f64], p: usize) -> Row {
        let vs: Vec<(DVec2, [(usize, DVec2); 2])> =
            (p - 1..=p + 2).map(|v| self.vertex(x, v)).collect();
        let pts: Vec<DVec2> = vs.iter().map(|v| v.0).collect();
        let a0 = (pts[1] - pts[0]).perp_dot(pts[2] - pts[1]);
        let a1 = (pts[2] - pts[1]).perp_dot(pts[3] - pts[2]);
        let g0 = area_gradient(pts[0], pts[1], pts[2]);
        let g1 = area_gradient(pts[1], pts[2], pts[3]);
        // ∂g/∂X for the four vertices.
        let dx = [g0[0], g0[1] - g1[0], g0[2] - g1[1], -g1[2]];
        let mut grad: Vec<(usize, f64)> = Vec::with_capacity(8);
        for (k, (_, deps)) in vs.iter().enumerate() {
            for &(i, d) in deps {
                if i == usize::MAX {
                    continue;
                }
                let val = dx[k].dot(d);
                match grad.iter_mut().find(|e| e.0 == i) {
                    Some(e) => e.1 += val,
                    None => grad.push((i, val)),
                }
            }
        }
        grad.sort_by_key(|e| e.0);
        (a0 - a1, grad, a0.abs().max(a1.abs()))
    }

    /// Adds ρ Σ_p (g_p + ∇g_p·(y − x))² to the normal equations of the unknowns y (upper band
    /// `band`, right-hand side `rhs`; W ≥ [`W_G2`] holds every row), ρ = [`PENALTY`] ·
    /// mean_diag / mean |∇g|².
    pub(super) fn add_penalty<const W: usize>(
        &self,
        x: &[f64],
        joints: &[usize],
        mean_diag: f64,
        band: &mut [[f64; W]],
        rhs: &mut [f64],
    ) {
        let rows: Vec<Row> = joints.iter().map(|&p| self.row(x, p)).collect();
        let g2 = rows
            .iter()
            .map(|r| r.1.iter().map(|e| e.1 * e.1).sum::<f64>())
            .sum::<f64>()
            / rows.len().max(1) as f64;
        if !(g2 > 0.0 && g2.is_finite()) {
            return;
        }
        let rho = PENALTY * mean_diag.max(1e-300) / g2;
        for (g, grad, _) in &rows {
            // Target value of ∇g·y: ∇g·x − g.
            let goal = grad.iter().map(|&(i, v)| v * x[i]).sum::<f64>() - g;
            for &(i, vi) in grad {
                rhs[i] += rho * vi * goal;
                for &(j, vj) in grad {
                    if j >= i && j - i < W {
                        band[i][j - i] += rho * vi * vj;
                    }
                }
            }
        }
    }

    /// Newton projection of x onto {g_p = 0 for p in joints} by minimum-norm steps; `false`
    /// where it does not converge or leaves the first or last off-curve point behind its end.
    pub(super) fn project(&self, x: &mut [f64], joints: &[usize]) -> bool {
        let nu = x.len();
        let chord = (self.e - self.s).length().max(1e-300);
        // Rows p and p' share unknowns only for |p − p'| ≤ 3: GGᵀ has half bandwidth 3.
        const WP: usize = 4;
        for _ in 0..30 {
            let rows: Vec<Row> = joints.iter().map(|&p| self.row(x, p)).collect();
            let floor = 1e-16 * chord * chord;
            if rows
                .iter()
                .all(|(g, _, size)| g.abs() <= PROJECT_REL * size + floor)
            {
                return x[0] > 0.0 && x[nu - 1] > 0.0 && x.iter().all(|v| v.is_finite());
            }
            let m = rows.len();
            let mut band = vec![[0.0; WP]; m];
            let mut y: Vec<f64> = rows.iter().map(|r| r.0).collect();
            for i in 0..m {
                for d in 0..WP.min(m - i) {
                    let j = i + d;
                    let mut sum = 0.0;
                    for &(a, va) in &rows[i].1 {
                        for &(b, vb) in &rows[j].1 {
                            if a == b {
                                sum += va * vb;
                            }
                        }
                    }
                    band[i][d] = sum;
                }
            }
            if !solve_banded(&mut band, &mut y) {
                return false;
            }
            for ((_, grad, _), yi) in rows.iter().zip(&y) {
                for &(i, v) in grad {
                    x[i] -= v * yi;
                }
            }
            if !x.iter().all(|v| v.is_finite()) {
                return false;
            }
        }
        // Not converged: accepted where every row is within the rounding of its areas. Each is
        // a determinant of differences of coordinates up to `mag` in size over edges up to the
        // chord, so its noise is a few ε · mag · chord, far above PROJECT_REL of the areas on a
        // short piece far from the origin (a 1/256 piece of a glyph's parabola: the rows stall
        // at 1e-12 to 2e-11 of their size, and the G2 fit had no run at 3 points or more).
        let mag = x.iter().fold(
            self.s.abs().max_element().max(self.e.abs().max_element()),
            |m, v| m.max(v.abs()),
        );
        let noise = ROUNDING_ROWS * f64::EPSILON * mag * chord;
        joints.iter().all(|&p| self.row(x, p).0.abs() <= noise)
            && x[0] > 0.0
            && x[nu - 1] > 0.0
            && x.iter().all(|v| v.is_finite())
    }
}

/// The parameters τ ∈ (0, m) where the target inflects: the sign changes of det(C', C'') along
/// it (roots inside segments, and joints of segments where the sign differs on either side),
/// stretches of zero curvature skipped (an inflection across one is put at its middle).
pub fn target_inflections(target: &Target) -> Vec<f64> {
    let mut out = Vec::new();
    // (τ where the last nonzero sign ended, that sign).
    let mut last: Option<(f64, f64)> = None;
    for (k, c) in target.segments().iter().enumerate() {
        // D(u) = det(C'(u), C''(u)) is a quadratic in u: α + βu + γu² from three values.
        let d = |u: f64| {
            let [_, d1, d2] = super::target::cubic_derivs(c, u);
            (d1.perp_dot(d2), d1.length_squared())
        };
        let (d0, _) = d(0.0);
        let (dh, _) = d(0.5);
        let (d1, _) = d(1.0);
        let alpha = d0;
        let gamma = 2.0 * (d1 + d0) - 4.0 * dh;
        let beta = d1 - d0 - gamma;
        let mut cuts = vec![0.0];
        let mut roots = quadratic_roots(gamma, beta, alpha);
        roots.retain(|&u| u > 0.0 && u < 1.0);
        roots.sort_by(f64::total_cmp);
        cuts.extend(roots);
        cuts.push(1.0);
        for w in cuts.windows(2) {
            let mid = 0.5 * (w[0] + w[1]);
            let (dm, speed2) = d(mid);
            // Zero where |κ| · |C'| ≤ 1e-9 (a straight stretch).
            let sign = if dm.abs() <= 1e-9 * speed2.max(1e-300) {
                0.0
            } else {
                dm.signum()
            };
            if sign == 0.0 {
                continue;
            }
            let start = k as f64 + w[0];
            if let Some((end, s)) = last
                && s != sign
            {
                out.push(0.5 * (end + start));
            }
            last = Some((k as f64 + w[1], sign));
        }
    }
    out
}

/// Real roots of a u² + b u + c (a linear or constant polynomial where a vanishes).
fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    let scale = a.abs().max(b.abs()).max(c.abs());
    if scale == 0.0 {
        return Vec::new();
    }
    if a.abs() <= 1e-14 * scale {
        if b.abs() <= 1e-14 * scale {
            return Vec::new();
        }
        return vec![-c / b];
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return Vec::new();
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let mut r = vec![q / a];
    if q != 0.0 {
        r.push(c / q);
    }
    r
}

/// The joints p ∈ 1 … n − 1 of a fitted run that get the equal-area row: all but the one nearest
/// (by foot) to each inflection of the target.
pub fn g2_joints(target: &Target, fitted: &Fitted) -> Vec<usize> {
    let n = fitted.run.off.len();
    if n < 2 {
        return Vec::new();
    }
    let mut free = vec![false; n];
    for tau in target_inflections(target) {
        let nearest = fitted
            .joint_feet
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 - tau).abs().total_cmp(&(b.1 - tau).abs()));
        if let Some((i, _)) = nearest {
            free[i + 1] = true;
        }
    }
    (1..n).filter(|&p| !free[p]).collect()
}

/// A G2 run with n off-curve points fitted to the target (see the module notes): G2 at every
/// joint but one per inflection of the target, the ends on the tangent rays as in
/// [`fit_run`]. `None` where [`fit_run`] has no run, or no G2 run is found near it.
pub fn fit_run_g2(
    target: &Target,
    n: usize,
    t0: DVec2,
    t1: DVec2,
    iters: usize,
    stop_below: f64,
) -> Option<Fitted> {
    let base = fit_run(target, n, t0, t1, iters, 0.0)?;
    let joints = g2_joints(target, &base);
    if joints.is_empty() {
        return Some(base);
    }
    fit_core::<W_G2>(
        target,
        n,
        (t0, t1),
        2 * iters,
        stop_below,
        Some(G2Start {
            joints: &joints,
            start: &base,
        }),
    )
}

/// The curvatures at each joint m_p (p = 1 … n − 1) of a run: (end of arc p − 1, start of arc
/// p), signed (positive turning left).
pub fn joint_curvatures(run: &QuadraticRun) -> Vec<(f64, f64)> {
    let k = |q: &[DVec2; 3], at_end: bool| {
        let (a, b) = (q[1] - q[0], q[2] - q[1]);
        let den = if at_end { b } else { a }.length();
        a.perp_dot(b) / (2.0 * den * den * den)
    };
    (1..run.off.len())
        .map(|p| (k(&run.arc(p - 1), true), k(&run.arc(p), false)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::quadratic_run::bound::hausdorff_bound;

    /// A quarter of the unit circle as one cubic (k = 0.5523) scaled to 500 units.
    fn quarter() -> Target {
        let r = 500.0;
        let k = 0.552_284_749_8 * r;
        Target::new(vec![[
            DVec2::new(r, 0.0),
            DVec2::new(r, k),
            DVec2::new(k, r),
            DVec2::new(0.0, r),
        ]])
        .expect("target")
    }

    #[test]
    fn inflections_of_an_s_curve_in_closed_form() {
        // C(u) = (u, u³ − 1.5u² + 0.5u)·100 (Bézier points from the power form): one inflection
        // where y'' = 6u − 3 = 0, u = 1/2.
        let p = |x: f64, y: f64| DVec2::new(x, y) * 100.0;
        let t = Target::new(vec![[
            p(0.0, 0.0),
            p(1.0 / 3.0, 0.5 / 3.0),
            p(2.0 / 3.0, -0.5 / 3.0),
            p(1.0, 0.0),
        ]])
        .expect("target");
        let inf = target_inflections(&t);
        assert_eq!(inf.len(), 1);
        assert!((inf[0] - 0.5).abs() < 1e-12, "{inf:?}");
        // The quarter circle has none; two segments joined G1 with opposite turning have one, at
        // the joint.
        assert!(target_inflections(&quarter()).is_empty());
        let c = quarter().segments()[0];
        let mirrored = [
            c[3],
            c[3] * 2.0 - c[2],
            c[3] * 2.0 - c[1],
            c[3] * 2.0 - c[0],
        ];
        let two = Target::new(vec![c, mirrored]).expect("target");
        let inf = target_inflections(&two);
        assert_eq!(inf, vec![1.0]);
    }

    #[test]
    fn g2_fit_has_equal_curvature_at_every_joint_and_is_certified() {
        let t = quarter();
        let t0 = DVec2::Y;
        let t1 = -DVec2::X;
        for n in 2..=8 {
            let f = fit_run_g2(&t, n, t0, t1, 8, 0.0).expect("fit");
            assert_eq!(f.run.off.len(), n);
            for (p, (a, b)) in joint_curvatures(&f.run).into_iter().enumerate() {
                assert!(
                    (a - b).abs() <= 1e-10 * a.abs().max(b.abs()),
                    "n = {n}, joint {}: {a} vs {b}",
                    p + 1
                );
                // A circle of radius 500: the curvature near 1/500.
                assert!((a * 500.0 - 1.0).abs() < 0.2, "{a}");
            }
            // Tangent rays kept: c_0 − S along t0, E − c_{n−1} along t1.
            assert!((f.run.off[0] - t.start()).perp_dot(t0).abs() < 1e-9);
            assert!((t.end() - f.run.off[n - 1]).perp_dot(t1).abs() < 1e-9);
            let b = hausdorff_bound(&t, &f.run, &f.joint_feet, 0.0, 0.005).expect("bound");
            // The plain fit is at least as close (it has more freedom); the G2 one within a
            // small factor of it.
            let plain = fit_run(&t, n, t0, t1, 8, 0.0).expect("fit");
            let bp = hausdorff_bound(&t, &plain.run, &plain.joint_feet, 0.0, 0.005).expect("b");
            assert!(
                b.upper <= 3.0 * bp.upper,
                "n = {n}: G2 {} plain {}",
                b.upper,
                bp.upper
            );
        }
    }

    #[test]
    fn g2_fit_of_short_pieces_of_a_parabola() {
        // The parabola with control point (150, 120) from (0, 0) to (300, 0), as a cubic, and
        // pieces of it 1 … 1/256 long from u = 0.3: a parabola split into n arcs is a G2 run
        // exactly, so every count 1 … 8 has one (at distance 0), the fit finds it to its
        // accuracy and every joint is G2. On the short pieces the projection's rows stall at
        // 1e-12 … 2e-11 of their size (the areas' rounding, 300 units from the origin): before
        // the rounding was accepted there, the G2 fit had no run at 3 points or more.
        let p = |x: f64, y: f64| DVec2::new(x, y);
        let q = p(150.0, 120.0);
        let c = [
            p(0.0, 0.0),
            q * (2.0 / 3.0),
            q * (2.0 / 3.0) + p(100.0, 0.0),
            p(300.0, 0.0),
        ];
        for depth in [0, 2, 4, 6, 8] {
            let w = 1.0 / f64::from(1u32 << depth);
            let u0 = 0.3f64.min(1.0 - w);
            let t = Target::new(vec![super::super::target::cubic_segment(&c, u0, u0 + w)])
                .expect("target");
            let [_, d0, _] = t.derivs(0.0);
            let [_, d1, _] = t.derivs(1.0);
            let chord = (t.end() - t.start()).length();
            for n in 1..=8 {
                let f = fit_run_g2(&t, n, d0.normalize(), d1.normalize(), 8, 0.0)
                    .unwrap_or_else(|| panic!("1/{} piece, n = {n}: no G2 run", 1 << depth));
                for (a, b) in joint_curvatures(&f.run) {
                    assert!((a - b).abs() <= 1e-9 * a.abs().max(b.abs()), "{a} vs {b}");
                }
                let d = hausdorff_bound(&t, &f.run, &f.joint_feet, 0.0, 0.005)
                    .expect("bound")
                    .upper;
                assert!(d <= 1e-7 * chord, "1/{} piece, n = {n}: {d}", 1 << depth);
            }
        }
    }

    #[test]
    fn g2_fit_of_an_s_curve_frees_one_joint() {
        let p = |x: f64, y: f64| DVec2::new(x, y) * 300.0;
        let t = Target::new(vec![[
            p(0.0, 0.0),
            p(1.0 / 3.0, 0.5 / 3.0),
            p(2.0 / 3.0, -0.5 / 3.0),
            p(1.0, 0.0),
        ]])
        .expect("target");
        let [_, d0, _] = t.derivs(0.0);
        let [_, d1, _] = t.derivs(1.0);
        let f = fit_run_g2(&t, 6, d0.normalize(), d1.normalize(), 8, 0.0).expect("fit");
        let ks = joint_curvatures(&f.run);
        let jumps = ks
            .iter()
            .filter(|(a, b)| (a - b).abs() > 1e-10 * a.abs().max(b.abs()))
            .count();
        assert_eq!(jumps, 1, "{ks:?}");
        let flips = ks.iter().filter(|(a, b)| a * b < 0.0).count();
        assert_eq!(flips, 1, "{ks:?}");
    }
}

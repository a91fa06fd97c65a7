//! Refinement of a B-spline's control polygon under the affine arc length constraints.
//!
//! Käferböck's construction (section 4) discretises the curve: the vertices go on the curve (or
//! on the vertex curve, see `output::vertex_path`) at equal affine arc length steps. That fixes
//! the polygon by (x_0, x_1, A) and leaves its B-spline's distance to the curve to chance, which
//! near an inflection, where the affine arc length density κ^(1/3) vanishes, is poor: the edges
//! there are long and the parabolic spans cannot follow the curve's cubic term.
//!
//! The equal-area conditions A_i = det(x_i − x_{i−1}, x_{i+1} − x_i) = A are only n − 2 equations
//! on the 2(n + 1) coordinates of an n-edge piece, so AAL polylines with n edges form a manifold
//! of dimension n + 4 and the construction picks one point of it. Here the polygon is moved on
//! that manifold to bring its B-spline nearer to the curve:
//!
//! - **Objective.** The B-spline is sampled at `SPAN_SAMPLES` points per span; r_j is the signed
//!   distance of sample j from the curve along the normal at its foot point. The objective is
//!   Σ_j (r_j / r_max)^p, with p doubled from 2 to 64 (towards the minimax, which is what the
//!   Hausdorff distance measures). ∂r_j/∂x_k = b_k(u_j) N_j (b the B-spline basis, N the unit
//!   normal at the foot point; the foot point's own motion is tangential and drops out to first
//!   order; at a clamped end of the curve r_j is the distance to the end point and N_j the unit
//!   vector from it).
//! - **Constraints.** Within each inflection-free piece (first, last): A_i = A_{i+1} for
//!   first + 1 ≤ i < last − 1; the B-spline's ends (the midpoints of the first and last edges)
//!   on the curve's ends. A piece's A itself is free, and so is the area at a vertex shared by
//!   two pieces (the inflection).
//! - **Step.** Levenberg–Marquardt on the Gauss–Newton model of Σ |r_j|^p (Hessian
//!   (p − 1) Σ w_j ∇r_j ∇r_jᵀ) with the linearised constraints (a KKT system, banded in the
//!   vertex order of [`kkt_order`]), then a Newton projection back onto the constraint
//!   manifold (minimum-norm steps Δ = −Cᵀ(CCᵀ)⁻¹c until |c| ≤ 1e-14 of the area scale), so
//!   every iterate is an exact AAL polyline to rounding and the B-spline stays curvature
//!   continuous at every joint of each piece.
//!
//! Cost per step: the banded elimination is O(n b²) (b ≈ 10), but the Gauss–Newton matrix is
//! assembled dense, O(n²); the search uses it up to [`MAX_EDGES`] edges.

use crate::geom::numeric::tolerance::{
    DIVISION_FLOOR, END_MARGIN, LM_DAMPING_FLOOR, LM_DAMPING_START, LM_DIAGONAL_FLOOR, SYSTEM_ZERO,
};
use glam::DVec2;

use super::super::bspline::QuadraticBSpline;
use super::super::curve::{ParamCurve, det};
use super::super::path::Path;
use super::output::foot_param;

/// Refinement is offered up to this many edges (the matrices are stored dense).
pub(super) const MAX_EDGES: usize = 60;

/// Samples of the B-spline per parabolic span in the objective.
const SPAN_SAMPLES: usize = 10;

/// Levenberg–Marquardt steps per exponent p.
const STEPS_PER_P: usize = 30;

/// ∂A_i/∂(x_{i−1}, x_i, x_{i+1}) for A_i = det(x_i − x_{i−1}, x_{i+1} − x_i).
fn area_gradient(a: DVec2, b: DVec2, c: DVec2) -> [DVec2; 3] {
    // grad_p det(p, q) = (q.y, −q.x), grad_q det(p, q) = (−p.y, p.x).
    let perp = |v: DVec2| DVec2::new(v.y, -v.x);
    [perp(b - c), perp(c - a), -perp(b - a)]
}

/// A_i of the polygon at interior vertex i.
fn area(x: &[DVec2], i: usize) -> f64 {
    det(x[i] - x[i - 1], x[i + 1] - x[i])
}

/// The constraint system of a polygon: the rows of C (sparse: (variable, coefficient)), c, and
/// each row's anchor vertex (where it goes in the banded ordering of [`kkt_order`]). Rows are in
/// the order of their vertices, so C Cᵀ is banded.
struct Constraints {
    rows: Vec<Vec<(usize, f64)>>,
    values: Vec<f64>,
    anchors: Vec<usize>,
}

fn constraints(x: &[DVec2], pieces: &[(usize, usize)], start: DVec2, end: DVec2) -> Constraints {
    let k = x.len();
    let mut c = Constraints {
        rows: Vec::new(),
        values: Vec::new(),
        anchors: Vec::new(),
    };
    // (x_0 + x_1)/2 = start, (x_{k−2} + x_{k−1})/2 = end: the first rows and the last.
    let end_rows = |i: usize, p: DVec2, c: &mut Constraints| {
        let m = 0.5 * (x[i] + x[i + 1]) - p;
        for (axis, v) in [(0, m.x), (1, m.y)] {
            c.rows
                .push(vec![(2 * i + axis, 0.5), (2 * (i + 1) + axis, 0.5)]);
            c.values.push(v);
            c.anchors.push(i + 1);
        }
    };
    end_rows(0, start, &mut c);
    for &(first, last) in pieces {
        for i in first + 1..last.saturating_sub(1) {
            // A_i − A_{i+1}.
            let mut row: Vec<(usize, f64)> = Vec::with_capacity(8);
            let g = area_gradient(x[i - 1], x[i], x[i + 1]);
            let h = area_gradient(x[i], x[i + 1], x[i + 2]);
            for (m, gm) in g.iter().enumerate() {
                row.push((2 * (i - 1 + m), gm.x));
                row.push((2 * (i - 1 + m) + 1, gm.y));
            }
            for (m, hm) in h.iter().enumerate() {
                row.push((2 * (i + m), -hm.x));
                row.push((2 * (i + m) + 1, -hm.y));
            }
            c.rows.push(row);
            c.values.push(area(x, i) - area(x, i + 1));
            c.anchors.push(i + 1);
        }
    }
    end_rows(k - 2, end, &mut c);
    c
}

/// The banded ordering of the KKT unknowns: vertex by vertex, its two coordinates followed by
/// the constraints anchored at it. Returns the position of each unknown (coordinates 0..2k,
/// then constraints) in that ordering.
fn kkt_order(k: usize, anchors: &[usize]) -> Vec<usize> {
    let nv = 2 * k;
    let mut pos = vec![0; nv + anchors.len()];
    let mut next = 0;
    let mut c = 0;
    for v in 0..k {
        pos[2 * v] = next;
        pos[2 * v + 1] = next + 1;
        next += 2;
        // Constraints are in anchor order (see [`constraints`]).
        while c < anchors.len() && anchors[c] <= v {
            pos[nv + c] = next;
            next += 1;
            c += 1;
        }
    }
    while c < anchors.len() {
        pos[nv + c] = next;
        next += 1;
        c += 1;
    }
    pos
}

/// The half bandwidth of an n×n matrix: the largest |i − j| with a_ij ≠ 0.
fn bandwidth(a: &[f64], n: usize) -> usize {
    let mut bw = 0;
    for i in 0..n {
        for j in 0..n {
            if a[i * n + j] != 0.0 {
                bw = bw.max(i.abs_diff(j));
            }
        }
    }
    bw
}

/// Solves the n×n system a·z = b in place (Gaussian elimination with partial pivoting), a
/// stored dense with half bandwidth `bw` (a_ij = 0 for |i − j| > bw; n − 1 for a full matrix):
/// the pivot is sought in the bw rows below, and a row swapped up brings nonzeros up to 2 bw
/// right of the diagonal, so O(n bw²). False when it is singular to rounding.
fn solve_banded(a: &mut [f64], b: &mut [f64], n: usize, bw: usize) -> bool {
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if !(scale > 0.0 && scale.is_finite()) {
        return false;
    }
    for col in 0..n {
        let rows_end = n.min(col + bw + 1);
        let cols_end = n.min(col + 2 * bw + 1);
        let piv = (col..rows_end)
            .max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))
            .unwrap_or(col);
        if a[piv * n + col].abs() <= SYSTEM_ZERO * scale {
            return false;
        }
        if piv != col {
            for j in col..cols_end {
                a.swap(piv * n + j, col * n + j);
            }
            b.swap(piv, col);
        }
        let d = a[col * n + col];
        for i in col + 1..rows_end {
            let f = a[i * n + col] / d;
            if f == 0.0 {
                continue;
            }
            for j in col..cols_end {
                a[i * n + j] -= f * a[col * n + j];
            }
            b[i] -= f * b[col];
        }
    }
    for col in (0..n).rev() {
        let mut s = b[col];
        for j in col + 1..n.min(col + 2 * bw + 1) {
            s -= a[col * n + j] * b[j];
        }
        b[col] = s / a[col * n + col];
    }
    b.iter().all(|v| v.is_finite())
}

/// Newton projection onto the constraint manifold (minimum-norm steps); `None` if it does not
/// reach |c| ≤ 1e-14 · scale.
fn project(
    mut x: Vec<DVec2>,
    pieces: &[(usize, usize)],
    start: DVec2,
    end: DVec2,
) -> Option<Vec<DVec2>> {
    let scale = x
        .windows(2)
        .map(|w| (w[1] - w[0]).length_squared())
        .fold(0.0, f64::max)
        .max(DIVISION_FLOOR);
    for _ in 0..12 {
        let c = constraints(&x, pieces, start, end);
        let worst = c.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if worst <= SYSTEM_ZERO * scale {
            return Some(x);
        }
        // (C Cᵀ) y = c, Δ = −Cᵀ y.
        let m = c.rows.len();
        let mut g = vec![0.0; m * m];
        for i in 0..m {
            // Rows are in vertex order and span at most four vertices (eight coordinates).
            let hi = c.rows[i].iter().map(|e| e.0).max().unwrap_or(0);
            for j in i..m {
                if c.rows[j].iter().map(|e| e.0).min().unwrap_or(usize::MAX) > hi {
                    continue;
                }
                let mut s = 0.0;
                for &(vi, ci) in &c.rows[i] {
                    for &(vj, cj) in &c.rows[j] {
                        if vi == vj {
                            s += ci * cj;
                        }
                    }
                }
                g[i * m + j] = s;
                g[j * m + i] = s;
            }
        }
        let mut y = c.values.clone();
        let bw = bandwidth(&g, m);
        if !solve_banded(&mut g, &mut y, m, bw) {
            return None;
        }
        for (row, yi) in c.rows.iter().zip(&y) {
            for &(v, cv) in row {
                let d = -cv * yi;
                if v % 2 == 0 {
                    x[v / 2].x += d;
                } else {
                    x[v / 2].y += d;
                }
            }
        }
        if !x.iter().all(|p| p.is_finite()) {
            return None;
        }
    }
    None
}

/// The B-spline samples of a polygon: (span j, basis weights, point).
fn samples(x: &[DVec2]) -> Vec<(usize, [f64; 3], DVec2)> {
    let spans = x.len() - 2;
    let mut out = Vec::with_capacity(spans * SPAN_SAMPLES + 1);
    for j in 0..spans {
        let count = if j + 1 == spans {
            SPAN_SAMPLES + 1
        } else {
            SPAN_SAMPLES
        };
        for s in 0..count {
            let u = s as f64 / SPAN_SAMPLES as f64;
            let b0 = 0.5 * (1.0 - u) * (1.0 - u);
            let b2 = 0.5 * u * u;
            let b = [b0, 1.0 - b0 - b2, b2];
            out.push((j, b, b[0] * x[j] + b[1] * x[j + 1] + b[2] * x[j + 2]));
        }
    }
    out
}

/// Foot points on f of the sample points, warm-started from `ts` (or, without, from the nearest
/// point of a dense table of f): the parameters and the signed distances along the unit normal.
struct Feet {
    t: Vec<f64>,
    r: Vec<f64>,
    /// ∂r/∂q: the unit normal, or at a clamped end the unit vector from the end point.
    n: Vec<DVec2>,
}

fn feet(f: &Path, pts: &[DVec2], ts: Option<&[f64]>, table: &[(f64, DVec2)]) -> Feet {
    let (a, b) = f.domain();
    let mut out = Feet {
        t: Vec::with_capacity(pts.len()),
        r: Vec::with_capacity(pts.len()),
        n: Vec::with_capacity(pts.len()),
    };
    for (j, &q) in pts.iter().enumerate() {
        let mut t = match ts {
            Some(ts) => ts[j],
            None => table
                .iter()
                .min_by(|p, s| {
                    (p.1 - q)
                        .length_squared()
                        .total_cmp(&(s.1 - q).length_squared())
                })
                .map_or(a, |p| p.0),
        };
        t = foot_param(f, q, t);
        let d = f.derivs(t, 1);
        let n = DVec2::new(-d[1].y, d[1].x).normalize_or_zero();
        // At a clamped end the normal distance understates the distance; use the full one,
        // whose gradient with respect to q is ±e/|e| (not the normal).
        let e = q - d[0];
        let along = e.dot(n);
        let (r, grad) = if (t <= a || t >= b) && e.length() > along.abs() * (1.0 + END_MARGIN) {
            let sign = if along < 0.0 { -1.0 } else { 1.0 };
            (sign * e.length(), sign * e / e.length())
        } else {
            (along, n)
        };
        out.t.push(t);
        out.r.push(r);
        out.n.push(grad);
    }
    out
}

/// The p-norm objective (Σ |r|^p)^(1/p) of residuals.
fn p_norm(r: &[f64], p: f64) -> f64 {
    let m = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if m == 0.0 {
        return 0.0;
    }
    m * r
        .iter()
        .map(|v| (v.abs() / m).powf(p))
        .sum::<f64>()
        .powf(1.0 / p)
}

/// The Gauss–Newton model of Σ |r_j|^p (up to the factor p r_max^(p−2)) at the samples `smp`
/// with feet `ft`: gradient g = Σ w_j r_j ∇r_j and Hessian H = (p − 1) Σ w_j ∇r_j ∇r_jᵀ (dense,
/// nv × nv), w_j = (|r_j|/r_max)^(p−2).
fn gauss_newton(
    smp: &[(usize, [f64; 3], DVec2)],
    ft: &Feet,
    p: f64,
    nv: usize,
) -> (Vec<f64>, Vec<f64>) {
    let rmax =
        ft.r.iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
            .max(DIVISION_FLOOR);
    let mut h = vec![0.0; nv * nv];
    let mut g = vec![0.0; nv];
    for (&(j, b, _), (&r, &n)) in smp.iter().zip(ft.r.iter().zip(&ft.n)) {
        let w = (r.abs() / rmax).powf(p - 2.0);
        let mut idx = [0usize; 6];
        let mut val = [0.0; 6];
        for m in 0..3 {
            idx[2 * m] = 2 * (j + m);
            idx[2 * m + 1] = 2 * (j + m) + 1;
            val[2 * m] = b[m] * n.x;
            val[2 * m + 1] = b[m] * n.y;
        }
        for a in 0..6 {
            g[idx[a]] += w * val[a] * r;
            for c in 0..6 {
                h[idx[a] * nv + idx[c]] += (p - 1.0) * w * val[a] * val[c];
            }
        }
    }
    (h, g)
}

/// The step of the damped KKT system [H + damping I, Cᵀ; C, 0] (dx, λ) = (−g, −c) with the
/// constraints `cons`, assembled in the banded ordering `pos` of [`kkt_order`] and solved by
/// [`solve_banded`]; the solution in that ordering, `None` where the system is singular.
fn kkt_step(
    h: &[f64],
    g: &[f64],
    damping: f64,
    cons: &Constraints,
    pos: &[usize],
) -> Option<Vec<f64>> {
    let nv = g.len();
    let dim = nv + cons.rows.len();
    let mut kkt = vec![0.0; dim * dim];
    let mut rhs = vec![0.0; dim];
    for i in 0..nv {
        let pi = pos[i];
        for j in 0..nv {
            kkt[pi * dim + pos[j]] = h[i * nv + j];
        }
        kkt[pi * dim + pi] += damping;
        rhs[pi] = -g[i];
    }
    for (ci, row) in cons.rows.iter().enumerate() {
        let pc = pos[nv + ci];
        // += : a row names the coordinates of x_i and x_{i+1} twice (A_i and A_{i+1}).
        for &(v, cv) in row {
            kkt[pc * dim + pos[v]] += cv;
            kkt[pos[v] * dim + pc] += cv;
        }
        rhs[pc] = -cons.values[ci];
    }
    let bw = bandwidth(&kkt, dim);
    solve_banded(&mut kkt, &mut rhs, dim, bw).then_some(rhs)
}

/// Moves the control polygon of `init` on the manifold of AAL polylines with the same pieces
/// (see the module notes) to bring its B-spline nearer to `f`, and returns the first iterate
/// whose distance as `measure` gives it is ≤ `accuracy`, or else the nearest one measured (the
/// last iterate when none came within reach). `None` when the polygon has fewer than 4 or more
/// than [`MAX_EDGES`] + 1 vertices, or the projection fails at the start.
pub(super) fn refine(
    f: &Path,
    init: &QuadraticBSpline,
    pieces: &[(usize, usize)],
    accuracy: f64,
    measure: impl Fn(&QuadraticBSpline) -> f64,
) -> Option<(QuadraticBSpline, f64)> {
    let x0 = init.control().to_vec();
    let k = x0.len();
    if !(4..=MAX_EDGES + 1).contains(&k) {
        return None;
    }
    let (ta, tb) = f.domain();
    let (start, end) = (f.eval(ta), f.eval(tb));
    let mut x = project(x0, pieces, start, end)?;
    let table: Vec<(f64, DVec2)> = {
        let m = 64 * f.segments().len().max(1);
        (0..=m)
            .map(|i| {
                let t = ta + (tb - ta) * i as f64 / m as f64;
                (t, f.eval(t))
            })
            .collect()
    };
    let mut best: Option<(QuadraticBSpline, f64)> = None;
    // `measure` (dense, two-sided) only where the samples' largest distance r_max is within
    // the accuracy: r_max is the distance to a local foot point, which is the nearest one once
    // the B-spline is this close, so a polygon with r_max above the accuracy would fail too.
    let rmax_of = |r: &[f64]| r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let consider = |x: &[DVec2], rmax: f64, best: &mut Option<(QuadraticBSpline, f64)>| -> bool {
        if rmax > accuracy {
            return false;
        }
        let Ok(sp) = QuadraticBSpline::new(x.to_vec()) else {
            return false;
        };
        let d = measure(&sp);
        if d.is_finite() && best.as_ref().is_none_or(|b| d < b.1) {
            *best = Some((sp, d));
        }
        best.as_ref().is_some_and(|b| b.1 <= accuracy)
    };
    let nv = 2 * k;
    let pts: Vec<DVec2> = samples(&x).iter().map(|s| s.2).collect();
    let mut ft = feet(f, &pts, None, &table);
    if consider(&x, rmax_of(&ft.r), &mut best) {
        return best;
    }
    for p in [2.0, 8.0, 32.0] {
        let mut mu = LM_DAMPING_START;
        let mut obj = p_norm(&ft.r, p);
        for _ in 0..STEPS_PER_P {
            let (h, g) = gauss_newton(&samples(&x), &ft, p, nv);
            let diag = (0..nv).map(|i| h[i * nv + i]).fold(0.0f64, f64::max);
            let cons = constraints(&x, pieces, start, end);
            let pos = kkt_order(k, &cons.anchors);
            let mut improved = false;
            for _ in 0..6 {
                let Some(rhs) = kkt_step(&h, &g, mu * diag.max(LM_DIAGONAL_FLOOR), &cons, &pos)
                else {
                    mu *= 10.0;
                    continue;
                };
                let mut trial = x.clone();
                for (i, q) in trial.iter_mut().enumerate() {
                    *q += DVec2::new(rhs[pos[2 * i]], rhs[pos[2 * i + 1]]);
                }
                let Some(trial) = project(trial, pieces, start, end) else {
                    mu *= 10.0;
                    continue;
                };
                let tp: Vec<DVec2> = samples(&trial).iter().map(|s| s.2).collect();
                let tf = feet(f, &tp, Some(&ft.t), &table);
                let tobj = p_norm(&tf.r, p);
                if tobj < obj {
                    x = trial;
                    ft = tf;
                    obj = tobj;
                    mu = (mu / 3.0).max(LM_DAMPING_FLOOR);
                    improved = true;
                    break;
                }
                mu *= 4.0;
            }
            if !improved {
                break;
            }
            if consider(&x, rmax_of(&ft.r), &mut best) {
                return best;
            }
        }
    }
    if best.is_none()
        && let Ok(sp) = QuadraticBSpline::new(x)
    {
        let d = measure(&sp);
        if d.is_finite() {
            best = Some((sp, d));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn area_gradient_matches_finite_differences() {
        let x = [
            DVec2::new(0.3, -1.0),
            DVec2::new(2.0, 0.5),
            DVec2::new(3.1, 2.7),
        ];
        let g = area_gradient(x[0], x[1], x[2]);
        let a = |x: &[DVec2; 3]| det(x[1] - x[0], x[2] - x[1]);
        let h = 1e-6;
        for m in 0..3 {
            for axis in 0..2 {
                let mut p = x;
                let mut q = x;
                let e = if axis == 0 {
                    DVec2::new(h, 0.0)
                } else {
                    DVec2::new(0.0, h)
                };
                p[m] += e;
                q[m] -= e;
                let fd = (a(&p) - a(&q)) / (2.0 * h);
                let an = if axis == 0 { g[m].x } else { g[m].y };
                assert!((fd - an).abs() < 1e-8, "{m} {axis}: {fd} vs {an}");
            }
        }
    }

    #[test]
    fn dense_solver_solves() {
        // (Full bandwidth.)
        // A fixed well-conditioned system against its known solution.
        let n = 4;
        let a0 = [
            4.0, 1.0, 0.0, 2.0, 1.0, 5.0, 1.0, 0.0, 0.0, 1.0, 3.0, 1.0, 2.0, 0.0, 1.0, 6.0,
        ];
        let z = [1.0, -2.0, 0.5, 3.0];
        let mut b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a0[i * n + j] * z[j]).sum())
            .collect();
        let mut a = a0.to_vec();
        assert!(solve_banded(&mut a, &mut b, n, n - 1));
        for i in 0..n {
            assert!((b[i] - z[i]).abs() < 1e-12);
        }
        let mut s = vec![1.0, 2.0, 2.0, 4.0];
        let mut r = vec![1.0, 1.0];
        assert!(!solve_banded(&mut s, &mut r, 2, 1));
    }

    #[test]
    fn banded_solve_agrees_with_the_full_one() {
        // A banded matrix (half bandwidth 3) with zeros on part of the diagonal, so that the
        // pivoting has to swap rows, as in a KKT system.
        let (n, bw) = (20, 3);
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in i.saturating_sub(bw)..n.min(i + bw + 1) {
                a[i * n + j] = if i == j && i % 3 == 1 { 0.0 } else { rnd() };
            }
        }
        let b: Vec<f64> = (0..n).map(|_| rnd()).collect();
        assert_eq!(bandwidth(&a, n), bw);
        let (mut a1, mut b1) = (a.clone(), b.clone());
        let (mut a2, mut b2) = (a.clone(), b.clone());
        assert!(solve_banded(&mut a1, &mut b1, n, bw));
        assert!(solve_banded(&mut a2, &mut b2, n, n - 1));
        for i in 0..n {
            assert!((b1[i] - b2[i]).abs() < 1e-9 * b2[i].abs().max(1.0), "{i}");
            // And it solves the system.
            let r: f64 = (0..n).map(|j| a[i * n + j] * b1[j]).sum::<f64>() - b[i];
            assert!(r.abs() < 1e-9, "{i}: residual {r}");
        }
    }

    #[test]
    fn projection_makes_the_polygon_equal_area() {
        // A perturbed regular polygon: after projection A_i are equal and the ends fixed.
        let mut x: Vec<DVec2> = (0..9)
            .map(|i| {
                let a = 0.4 * i as f64;
                DVec2::new(a.cos(), a.sin()) * (50.0 + 2.0 * (i as f64 * 1.7).sin())
            })
            .collect();
        x[4].x += 1.5;
        let start = 0.5 * (x[0] + x[1]);
        let end = 0.5 * (x[7] + x[8]);
        let p = project(x, &[(0, 8)], start, end).expect("projects");
        let a: Vec<f64> = (1..8).map(|i| area(&p, i)).collect();
        for v in &a {
            assert!((v - a[0]).abs() <= 1e-12 * a[0].abs(), "{a:?}");
        }
        assert!((0.5 * (p[0] + p[1]) - start).length() < 1e-12);
        assert!((0.5 * (p[7] + p[8]) - end).length() < 1e-12);
    }

    #[test]
    fn refined_circle_polygon_nears_the_scaled_regular_polygon_and_stays_aal() {
        use super::super::super::bezier::Bezier;
        use super::super::hausdorff_distance;
        // f: a circle of radius r over 300°, as five 60° cubics (radius error ~1e-5 r).
        let r = 50.0;
        let th = std::f64::consts::FRAC_PI_3;
        let k = 4.0 / 3.0 * (th / 4.0).tan() * r;
        let at = |a: f64, s: f64| DVec2::new(s * a.cos(), s * a.sin());
        let segs: Vec<Bezier> = (0..5)
            .map(|q| {
                let a = q as f64 * th;
                let b = a + th;
                let t0 = DVec2::new(-a.sin(), a.cos());
                let t1 = DVec2::new(-b.sin(), b.cos());
                Bezier::new(vec![
                    at(a, r),
                    at(a, r) + k * t0,
                    at(b, r) - k * t1,
                    at(b, r),
                ])
                .expect("bezier")
            })
            .collect();
        let f = Path::from_beziers(segs, false).expect("path");
        // The best scaled regular polygon (closed form): vertices at angles θ(i − ½) and radius
        // R; its B-spline's radius is R cos(θ/2) at the joints and R (6 + 2 cos θ)/8 at
        // mid-span, and equal and opposite errors there give R = 2r / (cos(θ/2) + (6 + 2 cos θ)/8).
        // With its ends pinned to the circle's (the projection) it is a feasible point, a
        // reference for the refinement started elsewhere.
        let (cj, cm) = ((th / 2.0).cos(), (6.0 + 2.0 * th.cos()) / 8.0);
        let big_r = 2.0 * r / (cj + cm);
        let measure = |sp: &QuadraticBSpline| hausdorff_distance(sp, &f, 64);
        let (start, end) = (at(0.0, r), at(5.0 * th, r));
        let scaled: Vec<DVec2> = (0..7).map(|i| at(th * (i as f64 - 0.5), big_r)).collect();
        let feasible = project(scaled, &[(0, 6)], start, end).expect("projects");
        let d_feasible = measure(&QuadraticBSpline::new(feasible).expect("spline"));
        // The start: the regular polygon whose B-spline's joints lie on the circle (radius
        // r / cos(θ/2)), so its ends are the circle's already, as the end matching of the
        // construction leaves them; its mid-spans are outside by r (6 + 2 cos θ)/(8 cos(θ/2)) − r.
        let init: Vec<DVec2> = (0..7).map(|i| at(th * (i as f64 - 0.5), r / cj)).collect();
        let init = QuadraticBSpline::new(init).expect("spline");
        let d0 = measure(&init);
        assert!((d0 - (r * cm / cj - r)).abs() < 1e-3, "{d0}");
        let (sp, d) = refine(&f, &init, &[(0, 6)], 0.0, measure).expect("refines");
        // A local optimiser: from this start it gets within 2 % of the pinned scaled polygon
        // (0.455 against 0.447; started from that polygon itself it reaches 0.34).
        // The refinement comes within 5 % of the scaled regular polygon without pinned ends
        // (closed form e), far below the pinned one.
        let e = big_r * (cm - cj) / 2.0;
        assert!(d <= 1.05 * e, "refined {d}, scaled regular polygon {e}");
        assert!(
            d < 0.7 * d_feasible,
            "refined {d}, pinned scaled polygon {d_feasible}"
        );
        // The same from an uneven equal-area polygon about 2 px off (vertex angles jittered by
        // up to 3°, radius 2 % too large).
        let uneven: Vec<DVec2> = (0..7)
            .map(|i| {
                let a = th * (i as f64 - 0.5) + (3.0 * (i as f64).sin()).to_radians();
                at(a, 1.02 * big_r)
            })
            .collect();
        let uneven = project(uneven, &[(0, 6)], start, end).expect("projects");
        let uneven = QuadraticBSpline::new(uneven).expect("spline");
        let du = measure(&uneven);
        let (_, d2) = refine(&f, &uneven, &[(0, 6)], 0.0, measure).expect("refines");
        assert!(du > 5.0 * e, "start {du}");
        assert!(
            d2 <= 1.05 * e,
            "refined {d2} from {du}, scaled regular polygon {e}"
        );
        let x = sp.control();
        let a: Vec<f64> = (1..6).map(|i| area(x, i)).collect();
        for v in &a {
            assert!((v - a[0]).abs() <= 1e-9 * a[0].abs(), "{a:?}");
        }
        assert!((0.5 * (x[0] + x[1]) - start).length() < 1e-9);
        assert!((0.5 * (x[5] + x[6]) - end).length() < 1e-9);
    }
}

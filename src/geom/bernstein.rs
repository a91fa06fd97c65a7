//! Scalar polynomials in Bernstein form on [0, 1]: evaluation, products, derivatives and exact
//! root isolation (Descartes' rule of signs on Bernstein coefficients with de Casteljau
//! subdivision, then a bracketed refinement). Used for inflections (det(f', f'')), sextactic
//! points and bounding boxes of Bézier curves.

use crate::geom::numeric::tolerance::{DOUBLE_ROOT_MERGE, DOUBLE_ROOT_VALUE, ISOLATION_FLOOR};
use std::sync::OnceLock;

use super::bezier::binomial;

/// Rows 0..=BINOM_ROWS of Pascal's triangle as f64 (exact up to row 1029 in the leading digits;
/// rows here are far below that).
const BINOM_ROWS: usize = 160;

fn binom_table() -> &'static Vec<Vec<f64>> {
    static T: OnceLock<Vec<Vec<f64>>> = OnceLock::new();
    T.get_or_init(|| {
        let mut rows: Vec<Vec<f64>> = Vec::with_capacity(BINOM_ROWS + 1);
        for n in 0..=BINOM_ROWS {
            let mut r = vec![1.0; n + 1];
            for k in 1..n {
                r[k] = rows[n - 1][k - 1] + rows[n - 1][k];
            }
            rows.push(r);
        }
        rows
    })
}

/// C(n, k) from the table (or computed for large n).
#[inline]
fn binom(n: usize, k: usize) -> f64 {
    if n <= BINOM_ROWS {
        binom_table()[n][k]
    } else {
        binomial(n, k)
    }
}

/// p(u) for Bernstein coefficients `c` (degree = len − 1) by de Casteljau.
pub fn eval(c: &[f64], u: f64) -> f64 {
    match c.len() {
        0 => 0.0,
        1 => c[0],
        n => {
            let mut buf = [0.0f64; 64];
            let mut heap;
            let b: &mut [f64] = if n <= 64 {
                buf[..n].copy_from_slice(c);
                &mut buf[..n]
            } else {
                heap = c.to_vec();
                &mut heap
            };
            for level in 1..n {
                for i in 0..n - level {
                    b[i] += (b[i + 1] - b[i]) * u;
                }
            }
            b[0]
        }
    }
}

/// p(u) in O(n) operations: Horner's scheme in s = u/(1 − u) (u ≤ ½) or (1 − u)/u (u > ½),
/// times (1 − u)^n resp. u^n. Accurate to a few ulps of Σ|c_i| B_i(u), like de Casteljau.
pub fn eval_linear(c: &[f64], u: f64) -> f64 {
    let n = c.len();
    if n <= 1 {
        return c.first().copied().unwrap_or(0.0);
    }
    let d = n - 1;
    if u <= 0.5 {
        let s = u / (1.0 - u);
        let mut acc = c[d];
        for i in (0..d).rev() {
            acc = acc * s + binom(d, i) * c[i];
        }
        acc * (1.0 - u).powi(d as i32)
    } else {
        let s = (1.0 - u) / u;
        let mut acc = c[0];
        for i in 1..=d {
            acc = acc * s + binom(d, i) * c[i];
        }
        acc * u.powi(d as i32)
    }
}

/// Product of two Bernstein polynomials (degree m + n):
/// c_k = Σ_{i+j=k} C(m,i) C(n,j) / C(m+n,k) a_i b_j.
pub fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    if a.is_empty() || b.is_empty() {
        return Vec::new();
    }
    let m = a.len() - 1;
    let n = b.len() - 1;
    let mut c = vec![0.0; m + n + 1];
    // Scaled coefficients C(n, j) b_j once, then the convolution.
    let bs: Vec<f64> = b
        .iter()
        .enumerate()
        .map(|(j, &bj)| binom(n, j) * bj)
        .collect();
    for (i, &ai) in a.iter().enumerate() {
        let ai = binom(m, i) * ai;
        for (cij, bj) in c[i..].iter_mut().zip(&bs) {
            *cij += ai * bj;
        }
    }
    for (k, ck) in c.iter_mut().enumerate() {
        *ck /= binom(m + n, k);
    }
    c
}

/// Elevate the degree by `r`.
pub fn elevate(a: &[f64], r: usize) -> Vec<f64> {
    if r == 0 || a.is_empty() {
        return a.to_vec();
    }
    let mut c = a.to_vec();
    for _ in 0..r {
        // c'_i = i/(n+1) c_{i−1} + (1 − i/(n+1)) c_i.
        let n1 = c.len() as f64;
        let mut e = Vec::with_capacity(c.len() + 1);
        e.push(c[0]);
        for i in 1..c.len() {
            let w = i as f64 / n1;
            e.push(w * c[i - 1] + (1.0 - w) * c[i]);
        }
        e.push(c[c.len() - 1]);
        c = e;
    }
    c
}

/// a + b (degrees matched by elevation).
pub fn add(a: &[f64], b: &[f64]) -> Vec<f64> {
    let n = a.len().max(b.len());
    let a = elevate(a, n - a.len());
    let b = elevate(b, n - b.len());
    a.iter().zip(&b).map(|(x, y)| x + y).collect()
}

/// s · a.
pub fn scale(a: &[f64], s: f64) -> Vec<f64> {
    a.iter().map(|x| x * s).collect()
}

/// Derivative (degree n − 1): n (c_{i+1} − c_i). The derivative of a constant is [0].
pub fn deriv(c: &[f64]) -> Vec<f64> {
    if c.len() <= 1 {
        return vec![0.0];
    }
    let n = (c.len() - 1) as f64;
    c.windows(2).map(|w| (w[1] - w[0]) * n).collect()
}

fn split(c: &[f64], u: f64) -> (Vec<f64>, Vec<f64>) {
    let n = c.len();
    let mut work = c.to_vec();
    let mut left = Vec::with_capacity(n);
    let mut right = Vec::with_capacity(n);
    left.push(work[0]);
    right.push(work[n - 1]);
    for level in 1..n {
        for i in 0..n - level {
            work[i] += (work[i + 1] - work[i]) * u;
        }
        left.push(work[0]);
        right.push(work[n - 1 - level]);
    }
    right.reverse();
    (left, right)
}

fn sign_changes(c: &[f64]) -> usize {
    let mut last = 0.0f64;
    let mut count = 0;
    for &x in c {
        if x != 0.0 {
            if last != 0.0 && (x > 0.0) != (last > 0.0) {
                count += 1;
            }
            last = x;
        }
    }
    count
}

/// All distinct roots of the Bernstein polynomial `c` in [0, 1], sorted: the roots where `c`
/// changes sign (isolated exactly) and the roots of even multiplicity (critical points of `c`
/// where it vanishes to within 1e-12 of its largest coefficient). `tol` is the parameter accuracy
/// (e.g. 1e-15). An identically zero polynomial returns an empty list (check with [`is_zero`]).
pub fn roots_in_unit(c: &[f64], tol: f64) -> Vec<f64> {
    let mut roots = sign_change_roots(c, tol);
    let scale = c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if c.len() > 2 && scale > 0.0 && scale.is_finite() {
        for r in sign_change_roots(&deriv(c), tol) {
            if eval(c, r).abs() <= DOUBLE_ROOT_VALUE * scale
                && roots.iter().all(|&x| (x - r).abs() > DOUBLE_ROOT_MERGE)
            {
                roots.push(r);
            }
        }
        roots.sort_by(f64::total_cmp);
    }
    roots
}

/// The roots in [0, 1] where the polynomial changes sign (odd multiplicity), sorted, each once,
/// plus exact zeros at 0 and 1.
pub fn sign_change_roots(c: &[f64], tol: f64) -> Vec<f64> {
    let scale = c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if c.is_empty() || scale == 0.0 || !scale.is_finite() {
        return Vec::new();
    }
    // Coefficients of one strict sign (after the scaling below): no root (convex hull), and none
    // reported by the isolation either — answered without allocating.
    if c.iter().all(|x| x / scale > 0.0) || c.iter().all(|x| x / scale < 0.0) {
        return Vec::new();
    }
    let c: Vec<f64> = c.iter().map(|x| x / scale).collect();
    let mut roots = Vec::new();
    let tol = tol.max(ISOLATION_FLOOR);
    isolate(&c, 0.0, 1.0, tol, 0, &mut roots);
    roots.sort_by(f64::total_cmp);
    // Merge duplicates found on both sides of a subdivision point (in place: a root is dropped
    // unless it is more than 64 tol above the last one kept).
    roots.dedup_by(|r, kept| {
        (*r - *kept).partial_cmp(&(64.0 * tol)) != Some(std::cmp::Ordering::Greater)
    });
    roots
}

/// Whether every coefficient is zero.
pub fn is_zero(c: &[f64]) -> bool {
    c.iter().all(|&x| x == 0.0)
}

fn isolate(c: &[f64], lo: f64, hi: f64, tol: f64, depth: usize, out: &mut Vec<f64>) {
    let n = c.len();
    // Exact zeros at the interval ends.
    if c[0] == 0.0 {
        out.push(lo);
    }
    if c[n - 1] == 0.0 {
        out.push(hi);
    }
    let v = sign_changes(c);
    if v == 0 {
        return;
    }
    if v == 1 && c[0] != 0.0 && c[n - 1] != 0.0 {
        out.push(refine(c, lo, hi, tol));
        return;
    }
    if hi - lo <= tol || depth >= 80 {
        out.push(0.5 * (lo + hi));
        return;
    }
    let (l, r) = split(c, 0.5);
    let mid = 0.5 * (lo + hi);
    // A root exactly at the midpoint is reported by both halves' end checks.
    isolate(&l, lo, mid, tol, depth + 1, out);
    isolate(&r, mid, hi, tol, depth + 1, out);
}

/// Exactly one sign change of p on the interval: Newton's method on the local Bernstein form
/// (parameter s ∈ [0, 1] ↦ lo + s (hi − lo)), safeguarded by the bracket (a bisection step
/// whenever Newton leaves it or stalls). Quadratic convergence near a simple root.
fn refine(c: &[f64], lo: f64, hi: f64, tol: f64) -> f64 {
    let dc = deriv(c);
    let eval = eval_linear;
    let (mut a, mut b) = (0.0f64, 1.0f64);
    let fa0 = c[0];
    let stol = (tol / (hi - lo).max(f64::MIN_POSITIVE)).max(4.0 * f64::EPSILON);
    // Start from the secant of the end values.
    // Start in the middle: the sign test there halves the bracket before Newton takes over, so
    // a value that is zero to rounding at an end of the interval cannot capture the iteration.
    let mut x = 0.5;
    for _ in 0..100 {
        let fx = eval(c, x);
        if fx == 0.0 {
            break;
        }
        if (fx > 0.0) == (fa0 > 0.0) {
            a = x;
        } else {
            b = x;
        }
        let dfx = eval(&dc, x);
        let newton = x - fx / dfx;
        let next = if newton >= a && newton <= b && dfx != 0.0 {
            newton
        } else {
            0.5 * (a + b)
        };
        let step = (next - x).abs();
        x = next;
        if step <= stol || b - a <= stol {
            break;
        }
    }
    lo + x * (hi - lo)
}

/// Power-basis coefficients (ascending) to Bernstein coefficients of the same degree.
pub fn from_power(p: &[f64]) -> Vec<f64> {
    let n = p.len().saturating_sub(1);
    (0..=n)
        .map(|k| {
            (0..=k)
                .map(|i| binomial(k, i) / binomial(n, i) * p[i])
                .sum()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly_from_roots(roots: &[f64], extra_degree: usize) -> Vec<f64> {
        // Π (u − r_i) · (1 + u^2)^extra as power coefficients, then Bernstein.
        let mut p = vec![1.0];
        for &r in roots {
            let mut q = vec![0.0; p.len() + 1];
            for (i, &c) in p.iter().enumerate() {
                q[i] -= r * c;
                q[i + 1] += c;
            }
            p = q;
        }
        for _ in 0..extra_degree {
            let mut q = vec![0.0; p.len() + 2];
            for (i, &c) in p.iter().enumerate() {
                q[i] += c;
                q[i + 2] += c;
            }
            p = q;
        }
        from_power(&p)
    }

    #[test]
    fn finds_planted_roots() {
        let planted = [0.0, 0.013, 0.25, 0.5, 0.5001, 0.77, 0.999, 1.0];
        let c = poly_from_roots(&planted, 3);
        let r = roots_in_unit(&c, 1e-15);
        assert_eq!(r.len(), planted.len(), "{r:?}");
        for (a, b) in r.iter().zip(planted) {
            assert!((a - b).abs() < 1e-10, "{a} vs {b}");
        }
    }

    #[test]
    fn root_at_a_subdivision_point_does_not_hide_its_neighbour() {
        // p'' of the inflection test: roots 0.2, 0.5 (the first split point), 0.85.
        let c = poly_from_roots(&[0.2, 0.5, 0.85], 0);
        let r = roots_in_unit(&c, 1e-15);
        assert_eq!(r.len(), 3, "{r:?}");
        for (a, b) in r.iter().zip([0.2, 0.5, 0.85]) {
            assert!((a - b).abs() < 1e-14);
        }
    }

    #[test]
    fn ignores_roots_outside_and_complex() {
        let c = poly_from_roots(&[-0.5, 1.5, 0.3], 4);
        let r = roots_in_unit(&c, 1e-15);
        assert_eq!(r.len(), 1);
        assert!((r[0] - 0.3).abs() < 1e-12);
    }

    #[test]
    fn double_root_reported_once() {
        let c = poly_from_roots(&[0.4, 0.4, 0.7], 0);
        let r = roots_in_unit(&c, 1e-15);
        assert!(r.iter().any(|x| (x - 0.7).abs() < 1e-12), "{r:?}");
        assert!(r.iter().any(|x| (x - 0.4).abs() < 1e-6), "{r:?}");
        assert_eq!(r.len(), 2, "{r:?}");
    }

    #[test]
    fn product_and_derivative_match_pointwise() {
        let a = [1.0, -2.0, 0.5, 3.0];
        let b = [0.3, 0.1, -1.0];
        let ab = mul(&a, &b);
        let da = deriv(&a);
        for k in 0..=20 {
            let u = k as f64 / 20.0;
            assert!((eval(&ab, u) - eval(&a, u) * eval(&b, u)).abs() < 1e-13);
            let h = 1e-6;
            let fd = (eval(&a, u + h) - eval(&a, u - h)) / (2.0 * h);
            assert!((eval(&da, u) - fd).abs() < 1e-6);
            assert!((eval(&add(&a, &b), u) - eval(&a, u) - eval(&b, u)).abs() < 1e-13);
        }
    }

    #[test]
    fn linear_time_evaluation_matches_de_casteljau() {
        let c: Vec<f64> = (0..37).map(|i| ((i * 7919) % 13) as f64 - 6.0).collect();
        for k in 0..=50 {
            let u = k as f64 / 50.0;
            let a = eval(&c, u);
            let b = eval_linear(&c, u);
            assert!(
                (a - b).abs() < 1e-12 * c.iter().map(|x| x.abs()).sum::<f64>(),
                "u {u}: {a} {b}"
            );
        }
    }

    #[test]
    fn zero_polynomial_has_no_isolated_roots() {
        assert!(roots_in_unit(&[0.0, 0.0, 0.0], 1e-15).is_empty());
        assert!(is_zero(&[0.0, 0.0]));
    }
}

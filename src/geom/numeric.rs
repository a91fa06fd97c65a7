//! Shared numerics: Gauss–Legendre quadrature (adaptive), bracketed root refinement, golden
//! section search. Every approximate routine takes its tolerance as an argument.

use std::sync::OnceLock;

/// The real cube root, to within about 2 ulp: a first guess from the exponent bits (within 4 %),
/// then three Halley steps y ← y (y³ + 2x)/(2y³ + x), each cubing the relative error (4e-2 →
/// 1e-5 → 1e-15 → rounding). Zeros, subnormals, infinities and NaN go to [`f64::cbrt`]. The
/// affine arc length density κ^(1/3) takes a cube root at every quadrature node, and this is
/// several times cheaper than the library's (which, on this target, calls a software fma).
pub fn cbrt(x: f64) -> f64 {
    let a = x.abs();
    if a.is_nan() || !(f64::MIN_POSITIVE..=f64::MAX).contains(&a) {
        return x.cbrt();
    }
    // Dividing the biased exponent (and mantissa bits) by 3 and adding back the bias's share.
    let mut y = f64::from_bits(a.to_bits() / 3 + 0x2A9F_7893_782D_A1CE);
    for _ in 0..3 {
        let y3 = y * y * y;
        y *= (y3 + 2.0 * a) / (2.0 * y3 + a);
    }
    y.copysign(x)
}

/// Nodes and weights of the n-point Gauss–Legendre rule on [−1, 1], computed once by Newton's
/// method on the Legendre polynomial P_n (no tabulated constants).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        // Initial guess (Tricomi) then Newton.
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0f64, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 {
                1.0
            } else if n == 1 {
                z
            } else {
                p1
            };
            let pn1 = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (z * pn - pn1) / (z * z - 1.0);
            let dz = pn / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    (x, w)
}

fn gl10() -> &'static (Vec<f64>, Vec<f64>) {
    static R: OnceLock<(Vec<f64>, Vec<f64>)> = OnceLock::new();
    R.get_or_init(|| gauss_legendre(10))
}

fn gl_rule(f: &mut impl FnMut(f64) -> f64, a: f64, b: f64) -> f64 {
    let (x, w) = gl10();
    let h = 0.5 * (b - a);
    let m = 0.5 * (a + b);
    x.iter()
        .zip(w)
        .map(|(xi, wi)| wi * f(m + h * xi))
        .sum::<f64>()
        * h
}

/// The most intervals [`integrate`] splits (each split costs 20 evaluations).
pub const MAX_SPLITS: usize = 1 << 14;

/// ∫_a^b f by adaptive 10-point Gauss–Legendre: an interval is accepted when the rule on it and
/// the sum over its two halves agree to `rel_tol` of the running total (or `abs_floor`). Exact for
/// polynomials of degree ≤ 19 on each accepted interval; converges fast on smooth integrands.
///
/// At most [`MAX_SPLITS`] intervals are split: an integrand that is rounding noise (the affine
/// arc length element of a straight curve, det(f', f'') ≈ 0) never meets a relative tolerance, and
/// past the budget every remaining interval is accepted as it stands.
pub fn integrate(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    rel_tol: f64,
    abs_floor: f64,
) -> f64 {
    if a == b {
        return 0.0;
    }
    let whole = gl_rule(&mut f, a, b);
    let mut total = 0.0;
    // Explicit stack: (a, b, estimate, depth).
    let mut stack = vec![(a, b, whole, 0u32)];
    let scale = whole.abs();
    let mut splits = 0usize;
    while let Some((lo, hi, est, depth)) = stack.pop() {
        let mid = 0.5 * (lo + hi);
        let l = gl_rule(&mut f, lo, mid);
        let r = gl_rule(&mut f, mid, hi);
        let err = (l + r - est).abs();
        let tol = (rel_tol * scale).max(abs_floor) * ((hi - lo) / (b - a)).abs().max(1e-3);
        if err <= tol || depth >= 40 || !err.is_finite() || splits >= MAX_SPLITS {
            total += l + r;
        } else {
            splits += 1;
            stack.push((lo, mid, l, depth + 1));
            stack.push((mid, hi, r, depth + 1));
        }
    }
    total
}

/// A root of `f` in [a, b] where f(a), f(b) have opposite signs (Illinois regula falsi with a
/// bisection safeguard), to parameter accuracy `tol`. Returns `None` without a sign change.
pub fn bracketed_root(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, tol: f64) -> Option<f64> {
    let (mut a, mut b) = (a, b);
    let (mut fa, mut fb) = (f(a), f(b));
    if !(fa.is_finite() && fb.is_finite()) {
        return None;
    }
    if fa == 0.0 {
        return Some(a);
    }
    if fb == 0.0 {
        return Some(b);
    }
    if (fa > 0.0) == (fb > 0.0) {
        return None;
    }
    let mut side = 0;
    for it in 0..300 {
        if (b - a).abs() <= tol {
            break;
        }
        let mut m = if it % 4 == 3 {
            0.5 * (a + b)
        } else {
            (a * fb - b * fa) / (fb - fa)
        };
        if !(m > a.min(b) && m < a.max(b)) {
            m = 0.5 * (a + b);
        }
        let fm = f(m);
        if fm == 0.0 || !fm.is_finite() {
            return Some(m);
        }
        if (fm > 0.0) == (fa > 0.0) {
            a = m;
            fa = fm;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = m;
            fb = fm;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    Some(0.5 * (a + b))
}

/// The minimiser of a unimodal `f` on [a, b] by golden-section search, stopping when the bracket
/// is shorter than `tol`. The interior points are recomputed from the bracket ends every step, so
/// their order never drifts. Returns (x, f(x), iterations).
pub fn golden_section(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    tol: f64,
) -> (f64, f64, usize) {
    let r = 0.5 * (5f64.sqrt() - 1.0); // 0.618…
    let (mut a, mut d) = (a.min(b), a.max(b));
    let mut b_ = d - r * (d - a);
    let mut c = a + r * (d - a);
    let mut fb = f(b_);
    let mut fc = f(c);
    let mut it = 0;
    while d - a > tol && it < 500 {
        it += 1;
        if fb < fc || fc.is_nan() {
            d = c;
            c = b_;
            fc = fb;
            b_ = d - r * (d - a);
            fb = f(b_);
        } else {
            a = b_;
            b_ = c;
            fb = fc;
            c = a + r * (d - a);
            fc = f(c);
        }
        // Rounding could put the kept point on the wrong side of the new one: recompute both
        // from the bracket ends then.
        if !(a <= b_ && b_ <= c && c <= d) {
            b_ = d - r * (d - a);
            c = a + r * (d - a);
            fb = f(b_);
            fc = f(c);
        }
    }
    let x = 0.5 * (b_ + c);
    let fx = f(x);
    (x, fx, it)
}

#[cfg(test)]
mod tests {

    #[test]
    fn cbrt_agrees_with_the_library_to_a_few_ulp() {
        // Over the whole normal range and both signs, and exact on perfect cubes.
        let mut worst = 0.0f64;
        let mut x = f64::MIN_POSITIVE;
        while x < 1e300 {
            for v in [x, 1.37 * x, 2.9 * x, 5.1 * x, 7.77 * x] {
                for s in [v, -v] {
                    let (a, b) = (cbrt(s), s.cbrt());
                    worst = worst.max(((a - b) / b).abs());
                }
            }
            x *= 10.0;
        }
        assert!(worst < 5e-16, "worst relative error {worst}");
        for k in 1..200 {
            let c = f64::from(k);
            assert!((cbrt(c * c * c) - c).abs() <= 2.0 * f64::EPSILON * c);
        }
        assert_eq!(cbrt(0.0), 0.0);
        assert!(cbrt(f64::NAN).is_nan());
        assert_eq!(cbrt(f64::INFINITY), f64::INFINITY);
        assert_eq!(cbrt(-8.0), -2.0);
        let sub = f64::MIN_POSITIVE / 8.0;
        assert_eq!(cbrt(sub), sub.cbrt());
    }

    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        let (x, w) = gauss_legendre(10);
        assert!((w.iter().sum::<f64>() - 2.0).abs() < 1e-14);
        // ∫_{-1}^{1} x^18 = 2/19.
        let s: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(18)).sum();
        assert!((s - 2.0 / 19.0).abs() < 1e-14);
    }

    #[test]
    fn adaptive_integration_reaches_1e_12() {
        let v = integrate(|t| t.cos() * (3.0 * t).exp(), 0.0, 2.0, 1e-13, 0.0);
        // ∫ e^{3t} cos t = e^{3t}(3 cos t + sin t)/10.
        let f = |t: f64| (3.0 * t).exp() * (3.0 * t.cos() + t.sin()) / 10.0;
        let exact = f(2.0) - f(0.0);
        assert!(((v - exact) / exact).abs() < 1e-12, "{v} {exact}");
        // A mild endpoint singularity still converges: ∫_0^1 t^(1/3) = 3/4.
        let s = integrate(f64::cbrt, 0.0, 1.0, 1e-12, 1e-15);
        assert!((s - 0.75).abs() < 1e-10, "{s}");
    }

    #[test]
    fn roots_and_golden_section() {
        let r = bracketed_root(|x| x * x - 2.0, 0.0, 2.0, 1e-15).expect("bracket");
        assert!((r - 2f64.sqrt()).abs() < 1e-14);
        assert!(bracketed_root(|x| x * x + 1.0, 0.0, 2.0, 1e-15).is_none());
        let (x, _, _) = golden_section(|x| (x - 0.3).powi(2), 0.0, 1.0, 1e-10);
        assert!((x - 0.3).abs() < 1e-9);
        // A very narrow minimum (like Käferböck's ψ(t1)) is found without a grid pre-search.
        let (x, _, _) = golden_section(|x| (1e-14 + (x - 0.4123).powi(2)).ln(), 0.0, 1.0, 1e-12);
        assert!((x - 0.4123).abs() < 1e-10, "{x}");
    }
}

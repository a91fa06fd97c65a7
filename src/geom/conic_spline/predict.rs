//! The complexity of optimal splines (Ghosh–Petitjean–Vegter Cor. 5.2): the predicted number of
//! parabolic arcs c1 ∫ |k|^(1/4) κ^(5/12) ds ε^(−1/4) and of conic arcs c2 ∫ |k'|^(1/5) κ^(2/5) ds
//! ε^(−1/5) of an affine spiral piece.

use super::super::curve::{ParamCurve, det};
use super::super::invariants::affine_local;
use super::SplineKind;

/// c1 = 128^(−1/4) (Cor. 5.2).
pub fn c1() -> f64 {
    128f64.powf(-0.25)
}

/// c2 = (2000 √5)^(−1/5) (Cor. 5.2).
pub fn c2() -> f64 {
    (2000.0 * 5f64.sqrt()).powf(-0.2)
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
    fn constants() {
        assert!((c1() - 0.297).abs() < 1e-3);
        assert!((c2() - 0.186).abs() < 1e-3);
    }
}

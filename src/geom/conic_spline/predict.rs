//! The complexity of optimal splines (Ghosh–Petitjean–Vegter Cor. 5.2): the predicted number of
//! parabolic arcs c1 ∫ |k|^(1/4) κ^(5/12) ds ε^(−1/4) and of conic arcs c2 ∫ |k'|^(1/5) κ^(2/5) ds
//! ε^(−1/5) of an affine spiral piece.

use super::super::curve::{ParamCurve, det};
use super::super::invariants::affine_local;
use super::super::numeric::tanh_sinh;
use super::SplineKind;

/// Relative accuracy of the Cor. 5.2 integral: the prediction is compared with counts and
/// rounded up per piece, so twelve digits leave no doubt about its rounding.
const PREDICT_REL_TOL: f64 = 1e-12;

/// c1 = 128^(−1/4) (Cor. 5.2).
pub fn c1() -> f64 {
    128f64.powf(-0.25)
}

/// c2 = (2000 √5)^(−1/5) (Cor. 5.2).
pub fn c2() -> f64 {
    (2000.0 * 5f64.sqrt()).powf(-0.2)
}

/// Cor. 5.2 for one affine spiral piece: c1 ∫|k|^(1/4) |κ|^(5/12) ds ε^(−1/4) (parabolic) or
/// c2 ∫|k'|^(1/5) |κ|^(2/5) ds ε^(−1/5) (conic), by tanh-sinh quadrature in the parameter
/// (ds = |f'| dt; [`tanh_sinh`]: the integrands vanish like |t − t*|^(1/5) at sextactic ends). Non-finite integrand values (at inflection ends) count as 0. A conic arc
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
    let j = tanh_sinh(f, t0, t1, PREDICT_REL_TOL);
    match kind {
        SplineKind::Parabolic => c1() * j * eps.powf(-0.25),
        SplineKind::Conic => c2() * j * eps.powf(-0.2),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants() {
        assert!((c1() - 0.297).abs() < 1e-3);
        assert!((c2() - 0.186).abs() < 1e-3);
    }
}

//! The numeric toolbox of the geometry core, in one place (as kurbo's `common.rs`): the one
//! bracketing root finder ([`brent_root`]), the one minimiser ([`golden_search`]), the
//! quadratures with their tables (adaptive Gauss–Legendre [`integrate`], the invertible
//! Legendre-panel integral [`CumulativeIntegral`] behind Käferböck 4.1's affine arc length
//! sampling, tanh-sinh [`tanh_sinh`] for Ghosh–Petitjean–Vegter Cor. 5.2), a fast cube root, and
//! the tolerances shared across files ([`tolerance`]). Every approximate routine takes its
//! tolerance as an argument.

mod golden;
mod quadrature;
mod roots;
pub mod tolerance;

pub use golden::{Golden, INV_PHI, golden_max, golden_search, golden_section};
pub use quadrature::{
    CumulativeIntegral, GL8_NODES, GL8_WEIGHTS, MAX_SPLITS, gauss_legendre, integrate, tanh_sinh,
};
pub use roots::{bracketed_root, brent_root};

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

#[cfg(test)]
mod tests {
    use super::*;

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
}

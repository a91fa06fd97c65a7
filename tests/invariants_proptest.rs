//! Property tests: affine invariance of the smooth invariants (Ghosh–Petitjean–Vegter Lemma 2.5)
//! and of inflections / sextactic points, for random affine maps including orientation-reversing
//! ones.

use conica::geom::critical::{inflections, sextactic_points};
use conica::geom::invariants::{affine_arc_length, affine_curvature, affine_curvature_dr};
use conica::geom::{Bezier, ParamCurve};
use glam::{DAffine2, DMat2, DVec2};
use proptest::prelude::*;

fn bezier_strategy() -> impl Strategy<Value = Bezier> {
    (3usize..=8)
        .prop_flat_map(|d| proptest::collection::vec((-2.0f64..2.0, -2.0f64..2.0), d + 1))
        .prop_map(|v| {
            let pts = v
                .iter()
                .enumerate()
                .map(|(i, &(x, y))| DVec2::new(i as f64 + 0.5 * x, y))
                .collect();
            Bezier::new(pts).expect("finite")
        })
}

fn map_strategy() -> impl Strategy<Value = DAffine2> {
    (
        -3.0f64..3.0,
        -3.0f64..3.0,
        -3.0f64..3.0,
        -3.0f64..3.0,
        -10.0f64..10.0,
        -10.0f64..10.0,
    )
        .prop_filter("well-conditioned", |&(a, b, c, d, _, _)| {
            (a * d - b * c).abs() > 0.2
        })
        .prop_map(|(a, b, c, d, e, f)| {
            DAffine2::from_mat2_translation(
                DMat2::from_cols(DVec2::new(a, b), DVec2::new(c, d)),
                DVec2::new(e, f),
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn affine_maps_scale_k_by_det_to_the_minus_two_thirds(b in bezier_strategy(), m in map_strategy()) {
        let mb = b.transformed(&m);
        let det = m.matrix2.determinant();
        let infl = inflections(&b);
        let minfl = inflections(&mb);
        prop_assert_eq!(infl.len(), minfl.len());
        for (x, y) in infl.iter().zip(&minfl) {
            prop_assert!((x - y).abs() < 1e-9);
        }
        let sx = sextactic_points(&b);
        let msx = sextactic_points(&mb);
        prop_assert_eq!(sx.len(), msx.len(), "{:?} vs {:?}", sx, msx);
        for (x, y) in sx.iter().zip(&msx) {
            prop_assert!((x - y).abs() < 1e-7);
        }
        for i in 1..10 {
            let t = i as f64 / 10.0;
            if infl.iter().any(|&s| (s - t).abs() < 0.03) || b.deriv(t).length() < 1e-2 {
                continue;
            }
            let k = affine_curvature(&b, t);
            let mk = affine_curvature(&mb, t);
            // Real cube root: det^(−2/3) = cbrt(det)^(−2) > 0 for both signs of det.
            let expect = k / det.cbrt().powi(2);
            prop_assert!((mk - expect).abs() <= 1e-7 * expect.abs().max(1.0), "{} vs {}", mk, expect);
            // dk/dr scales with det^(−1): k by det^(−2/3), r by det^(1/3).
            let dk = affine_curvature_dr(&b, t);
            let mdk = affine_curvature_dr(&mb, t);
            prop_assert!((mdk - dk / det).abs() <= 1e-6 * (dk / det).abs().max(1.0), "{} vs {}", mdk, dk / det);
        }
        // Affine arc length scales by det^(1/3) (real cube root, so a reflection flips its sign).
        let r = affine_arc_length(&b, 0.0, 1.0, 1e-12);
        let mr = affine_arc_length(&mb, 0.0, 1.0, 1e-12);
        prop_assert!((mr - det.cbrt() * r).abs() <= 1e-9 * r.abs().max(1.0));
    }
}

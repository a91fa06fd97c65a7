//! Unit tests of the critical points: the cubic fast paths against the general Bernstein
//! isolation on deterministic pseudo-random cubics.

use super::*;

/// Deterministic pseudo-random cubics (a linear congruential generator), coordinates in
/// [−50, 50], plus a parabola drawn as a cubic and a cubic with two inflections.
fn cubics() -> Vec<Vec<DVec2>> {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 100.0
    };
    let mut out: Vec<Vec<DVec2>> = (0..400)
        .map(|_| (0..4).map(|_| DVec2::new(next(), next())).collect())
        .collect();
    // The parabola (0,0) (1,2) (2,0) as a cubic: 0, 2/3, 4/3, 2 on x; 0, 4/3, 4/3, 0 on y.
    out.push(vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(2.0 / 3.0, 4.0 / 3.0),
        DVec2::new(4.0 / 3.0, 4.0 / 3.0),
        DVec2::new(2.0, 0.0),
    ]);
    out.push(vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(10.0, 8.0),
        DVec2::new(-2.0, 8.0),
        DVec2::new(8.0, 0.0),
    ]);
    out
}

#[test]
fn cubic_inflection_polynomial_is_the_bernstein_product() {
    for p in cubics() {
        let b = Bezier::new(p.clone()).expect("cubic");
        let closed = inflection_polynomial(&b);
        let product = det_poly(&b.derivative_points(1), &b.derivative_points(2));
        let scale = product.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert_eq!(closed.len(), product.len());
        for (x, y) in closed.iter().zip(&product) {
            assert!(
                (x - y).abs() <= 1e-13 * scale,
                "{p:?}: {closed:?} vs {product:?}"
            );
        }
    }
}

#[test]
fn cubic_sextactic_points_are_the_roots_of_the_general_numerator() {
    let mut with_points = 0;
    let mut three = 0;
    for p in cubics() {
        let b = Bezier::new(p.clone()).expect("cubic");
        let fast = cubic_sextactic(&p).expect("cubic");
        // The general numerator N = 3 Q' D − 8 D' Q from Bernstein products.
        let (n, size) = sextactic_polynomial_and_scale(&b);
        let d = det_poly(&b.derivative_points(1), &b.derivative_points(2));
        let dscale = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let nmax = n.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let general: Vec<f64> = if nmax <= 1e-10 * size {
            Vec::new()
        } else {
            bernstein::sign_change_roots(&n, ROOT_TOL)
                .into_iter()
                .filter(|&u| u > 0.0 && u < 1.0 && bernstein::eval(&d, u).abs() > 1e-10 * dscale)
                .collect()
        };
        assert_eq!(fast.len(), general.len(), "{p:?}: {fast:?} vs {general:?}");
        for (x, y) in fast.iter().zip(&general) {
            assert!((x - y).abs() < 1e-9, "{p:?}: {fast:?} vs {general:?}");
        }
        with_points += usize::from(!fast.is_empty());
        three += usize::from(fast.len() == 3);
    }
    // The sample exercises both factors.
    assert!(with_points > 50 && three > 0, "{with_points} {three}");
    // The parabola has none.
    let parabola = &cubics()[400];
    assert!(cubic_sextactic(parabola).expect("cubic").is_empty());
}

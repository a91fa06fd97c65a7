//! Discrete affine geometry (Käferböck sections 2 and 3): the osculating conics of one
//! quadruple, Chaikin subdivision, Lane–Riesenfeld in R³, and the B-spline continuity check.
//! No budget in the issue; these numbers are for the record.

use std::hint::black_box;

use conica::geom::bspline::QuadraticBSpline;
use conica::geom::discrete::{chaikin, lane_riesenfeld, osculating_conics};
use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec2;

/// An affine arc length polyline of `n` vertices by Käferböck eq. (4), k alternating 0.3, 0.5.
fn aal(n: usize) -> Vec<DVec2> {
    let mut x = vec![DVec2::ZERO, DVec2::new(0.2, 0.0), DVec2::new(0.38, 0.05)];
    let mut i = 1;
    while x.len() < n {
        let k = if i % 2 == 0 { 0.3 } else { 0.5 };
        let next = x[i - 1] + (3.0 - k) * (x[i + 1] - x[i]);
        x.push(next);
        i += 1;
    }
    x
}

fn bench(c: &mut Criterion) {
    let x = aal(60);
    let quad = [x[10], x[11], x[12], x[13]];
    c.bench_function(
        "osculating_conics (inner, outer, middle) of one quadruple",
        |b| b.iter(|| osculating_conics(black_box(&quad), 1e-9)),
    );
    c.bench_function("chaikin 60 vertices, 4 levels", |b| {
        b.iter(|| chaikin(black_box(&x), 4))
    });
    let x3: Vec<[f64; 3]> = (0..60)
        .map(|j| {
            let t = j as f64 * 0.1;
            [t.cos(), t.sin(), 0.3 * t]
        })
        .collect();
    c.bench_function("lane_riesenfeld degree 3, 60 vertices in R^3", |b| {
        b.iter(|| lane_riesenfeld(black_box(&x3), 3))
    });
    let s = QuadraticBSpline::new(x.clone()).expect("finite");
    c.bench_function(
        "quadratic B-spline curvature_continuity, 60 vertices",
        |b| b.iter(|| black_box(&s).curvature_continuity()),
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);

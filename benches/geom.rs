//! Speed budgets of the geometry core (issue 2, section 8): affine curvature at one parameter
//! of a degree-8 Bézier ≤ 1 µs; all inflections and sextactic points of a degree-8 Bézier ≤ 50 µs.
//! Also timed (no budget): the direct Hausdorff distance with 400 samples a side, the fallback of
//! the conic spline trials where the normal method does not apply.

use std::hint::black_box;

use conica::geom::Bezier;
use conica::geom::conic_arc::ConicArc;
use conica::geom::critical::{inflections, sextactic_points};
use conica::geom::hausdorff::{CurveSample, dense_hausdorff};
use conica::geom::invariants::{affine_curvature, affine_curvature_dr};
use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec2;

fn degree8() -> Bezier {
    // A wavy degree-8 curve with inflections (the harder case for root isolation).
    let pts = [
        (0.0, 0.0),
        (1.0, 2.0),
        (2.5, 2.6),
        (4.0, 1.0),
        (5.0, -1.5),
        (6.5, -2.0),
        (8.0, 0.5),
        (9.0, 2.5),
        (10.0, 1.0),
    ];
    Bezier::new(pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect()).expect("finite")
}

fn bench(c: &mut Criterion) {
    let b = degree8();
    c.bench_function("affine_curvature degree 8 (one parameter)", |bench| {
        bench.iter(|| affine_curvature(black_box(&b), black_box(0.37)))
    });
    c.bench_function("dk/dr degree 8 (one parameter)", |bench| {
        bench.iter(|| affine_curvature_dr(black_box(&b), black_box(0.37)))
    });
    c.bench_function("inflections + sextactic points degree 8", |bench| {
        bench.iter(|| {
            let i = inflections(black_box(&b));
            let s = sextactic_points(black_box(&b));
            (i, s)
        })
    });
    let (s0, s1) = (
        CurveSample::new(&b, 0.1).expect("regular"),
        CurveSample::new(&b, 0.2).expect("regular"),
    );
    let arc = ConicArc::parabolic(s0.p, s0.tan, s1.p, s1.tan).expect("a parabola");
    c.bench_function(
        "dense_hausdorff 400 samples a side, degree 8 on [0.1, 0.2]",
        |bench| bench.iter(|| dense_hausdorff(black_box(&b), 0.1, 0.2, black_box(&arc), 400)),
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);

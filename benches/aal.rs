//! Speed budget of issue 2, section 8: the AAL approximation of the default degree-8 curve with
//! n = 60, default sampling, golden section to its default tolerance: ≤ 1 ms median.

use conica::geom::Bezier;
use conica::geom::aal::{AalParams, affine_arc_length_polyline};
use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec2;
use std::hint::black_box;

#[derive(serde::Deserialize)]
struct Asset {
    control_points: Vec<[f64; 2]>,
}

fn default_curve() -> Bezier {
    let a: Asset =
        serde_json::from_str(include_str!("../assets/default-degree8.json")).expect("asset parses");
    Bezier::new(
        a.control_points
            .iter()
            .map(|p| DVec2::new(p[0], p[1]))
            .collect(),
    )
    .expect("valid")
}

fn bench(c: &mut Criterion) {
    let curve = default_curve();
    let params = AalParams::new(60);
    c.bench_function("aal_default_degree8_n60", |b| {
        b.iter(|| affine_arc_length_polyline(black_box(&curve), black_box(&params)))
    });
    // Parts, to see where the time goes: split points alone, and one construction with a fixed
    // t1 (preprocessing + one construction, no golden section).
    c.bench_function("aal_parts_inflections_and_cusps", |b| {
        b.iter(|| {
            let mut s = conica::geom::critical::inflections(black_box(&curve));
            s.extend(conica::geom::critical::cusps(black_box(&curve)));
            s
        })
    });
    let t1 = affine_arc_length_polyline(&curve, &params)
        .expect("approximation")
        .pieces[0]
        .golden
        .t1;
    let mut fixed = params.clone();
    fixed.fixed_t1 = Some(vec![t1]);
    c.bench_function("aal_parts_fixed_t1", |b| {
        b.iter(|| affine_arc_length_polyline(black_box(&curve), black_box(&fixed)))
    });
    let two: Asset =
        serde_json::from_str(include_str!("../assets/two-inflections.json")).expect("asset parses");
    let two = Bezier::new(
        two.control_points
            .iter()
            .map(|p| DVec2::new(p[0], p[1]))
            .collect(),
    )
    .expect("valid");
    let params50 = AalParams::new(50);
    c.bench_function("aal_two_inflections_n50", |b| {
        b.iter(|| affine_arc_length_polyline(black_box(&two), black_box(&params50)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

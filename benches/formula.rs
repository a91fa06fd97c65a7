//! Formula curve evaluation speed: the spiral `t*cos(t); t*sin(t)` as a point (f64) and with all
//! derivatives to order 6 (jets), a heavier formula, and parsing.

use std::hint::black_box;

use conica::geom::ParamCurve;
use conica::geom::formula::FormulaCurve;
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let spiral = FormulaCurve::parse("t*cos(t); t*sin(t)", "pi/6, 2*pi").expect("parses");
    c.bench_function("spiral_derivs_order6", |b| {
        b.iter(|| spiral.derivs(black_box(1.234), 6))
    });
    c.bench_function("spiral_derivs_order2", |b| {
        b.iter(|| spiral.derivs(black_box(1.234), 2))
    });
    c.bench_function("spiral_jets", |b| b.iter(|| spiral.jets(black_box(1.234))));
    c.bench_function("spiral_eval_point", |b| {
        b.iter(|| spiral.eval(black_box(1.234)))
    });
    let heavy = FormulaCurve::parse(
        "tanh(t)*exp(-t^2/3) + atan(t)/(2+sin(t)); sqrt(1+t^2)*ln(2+t) + t^t",
        "0.1, 2",
    )
    .expect("parses");
    c.bench_function("heavy_derivs_order6", |b| {
        b.iter(|| heavy.derivs(black_box(0.77), 6))
    });
    c.bench_function("parse_spiral", |b| {
        b.iter(|| FormulaCurve::parse(black_box("t*cos(t); t*sin(t)"), black_box("pi/6, 2*pi")))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

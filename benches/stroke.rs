//! Issue 7's budget: fitting a 2 000-sample stroke ≤ 5 ms median (`fit_stroke`: smoothing,
//! corners, inflections and sextactic points). Also timed: the B-spline output on that fit.

use std::f64::consts::PI;

use conica::geom::stroke::{StrokeOptions, StrokeSample, fit_stroke, stroke_bspline};
use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec2;

/// xorshift64* with Box–Muller.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }
}

/// 2 000 samples 3 units apart along a wave (x, 80 sin(x / 120)), noise σ = 0.5, with one
/// sharp turn in the middle.
fn stroke() -> Vec<StrokeSample> {
    let mut rng = Rng(7);
    let mut out = Vec::with_capacity(2000);
    let mut p = DVec2::ZERO;
    let mut x = 0.0f64;
    for i in 0..2000 {
        let dir = if i < 1000 {
            DVec2::new(1.0, (80.0 / 120.0) * (x / 120.0).cos()).normalize()
        } else {
            DVec2::new(-0.3, 1.0)
                .normalize()
                .rotate(DVec2::from_angle(0.002 * (i - 1000) as f64))
        };
        p += 3.0 * dir;
        x += 3.0 * dir.x;
        let noise = DVec2::new(rng.normal(), rng.normal()) * 0.5;
        out.push(StrokeSample {
            pos: p + noise,
            time: i as f64 / 120.0,
        });
    }
    out
}

fn bench(c: &mut Criterion) {
    let samples = stroke();
    let opts = StrokeOptions::default();
    c.bench_function("fit_stroke 2000 samples", |b| {
        b.iter(|| fit_stroke(std::hint::black_box(&samples), &opts))
    });
    if let Ok(fit) = fit_stroke(&samples, &opts) {
        let mut g = c.benchmark_group("stroke output");
        g.sample_size(10);
        g.bench_function("stroke_bspline 2000 samples, accuracy 0.5", |b| {
            b.iter(|| stroke_bspline(std::hint::black_box(&fit), 0.5))
        });
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Speed budgets of issue 3: the whole of GPV Table 1 (both kinds, eight ε) ≤ 0.5 s; the spiral at
//! ε = 1e-8: parabolic ≤ 20 ms, conic ≤ 100 ms; and the glyph segments per segment (parabolic,
//! 0.1 and 0.01 font units, without the Cor. 5.2 prediction) for the peer comparison.

#[path = "../examples/common/glyphs.rs"]
mod glyphs;

use std::f64::consts::PI;
use std::hint::black_box;

use conica::geom::Bezier;
use conica::geom::conic_spline::{
    SplineKind, SplineOptions, Tolerance, optimal_conic_spline, optimal_parabolic_spline,
    optimal_spline_with,
};
use conica::geom::curve::{Derivs, FnCurve};
use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec2;

fn spiral() -> FnCurve<impl Fn(f64, usize) -> Derivs> {
    FnCurve {
        domain: (PI / 6.0, 2.0 * PI),
        f: |t: f64, _o: usize| {
            let mut d = [DVec2::ZERO; 7];
            for (k, dk) in d.iter_mut().enumerate() {
                let e = |j: usize| {
                    let a = t + j as f64 * 0.5 * PI;
                    DVec2::new(a.cos(), a.sin())
                };
                *dk = e(k) * t
                    + if k > 0 {
                        e(k - 1) * k as f64
                    } else {
                        DVec2::ZERO
                    };
            }
            d
        },
    }
}

/// The glyph segments (empty when the data file is missing: the glyph benchmarks are skipped).
fn segments() -> Vec<Bezier> {
    glyphs::glyph_segments(glyphs::SEGMENTS_JSON).unwrap_or_default()
}

fn bench(c: &mut Criterion) {
    let s = spiral();
    let eps = [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8];
    c.bench_function("table1_all_16_splines", |b| {
        b.iter(|| {
            for &e in &eps {
                black_box(
                    optimal_parabolic_spline(&s, Tolerance::Absolute(e))
                        .map(|x| x.count)
                        .ok(),
                );
                black_box(
                    optimal_conic_spline(&s, Tolerance::Absolute(e))
                        .map(|x| x.count)
                        .ok(),
                );
            }
        })
    });
    c.bench_function("spiral_1e-8_parabolic", |b| {
        b.iter(|| {
            black_box(
                optimal_parabolic_spline(&s, Tolerance::Absolute(1e-8))
                    .map(|x| x.count)
                    .ok(),
            )
        })
    });
    c.bench_function("spiral_1e-8_conic", |b| {
        b.iter(|| {
            black_box(
                optimal_conic_spline(&s, Tolerance::Absolute(1e-8))
                    .map(|x| x.count)
                    .ok(),
            )
        })
    });
    let segs = segments();
    if !segs.is_empty() {
        for (mode, split_sextactic, tol) in [
            ("split", true, 0.1),
            ("split", true, 0.01),
            ("across", false, 0.1),
            ("across", false, 0.01),
        ] {
            let opts = SplineOptions {
                predict: false,
                split_sextactic,
            };
            c.bench_function(
                &format!("glyphs_{}_segments_parabolic_{mode}_tol_{tol}", segs.len()),
                |b| {
                    b.iter(|| {
                        for seg in &segs {
                            black_box(
                                optimal_spline_with(
                                    seg,
                                    Tolerance::Absolute(tol),
                                    SplineKind::Parabolic,
                                    &opts,
                                )
                                .map(|x| x.count)
                                .ok(),
                            );
                        }
                    })
                },
            );
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);

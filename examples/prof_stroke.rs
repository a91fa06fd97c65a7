//! Profiling aid for the pencil pipeline (the budget lives in `benches/stroke.rs`): runs
//! `fit_stroke` on the benchmark's 2 000-sample stroke many times.
use std::f64::consts::PI;

use conica::geom::stroke::{StrokeOptions, StrokeSample, fit_stroke};
use glam::DVec2;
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

fn main() {
    let samples = stroke();
    let opts = StrokeOptions::default();
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    if std::env::args().nth(2).as_deref() == Some("bspline") {
        let Ok(fit) = fit_stroke(&samples, &opts) else {
            return;
        };
        let t = std::time::Instant::now();
        for _ in 0..n {
            std::hint::black_box(conica::geom::stroke::stroke_bspline(&fit, 0.5).ok());
        }
        println!("stroke_bspline: {:?} per call", t.elapsed() / n as u32);
        if let Ok(b) = conica::geom::stroke::stroke_bspline(&fit, 0.5) {
            for r in &b.runs {
                println!("run: {} edges, distance {:.3}", r.edges, r.distance);
            }
        }
        return;
    }
    let t = std::time::Instant::now();
    for _ in 0..n {
        std::hint::black_box(fit_stroke(&samples, &opts).ok());
    }
    println!("fit_stroke: {:?} per call", t.elapsed() / n as u32);
    if let Ok(f) = fit_stroke(&samples, &opts) {
        println!(
            "segments {} runs {:?}",
            f.path.segments().len(),
            f.runs
                .iter()
                .map(|r| (r.lambda, r.residual_rms, r.lobes_removed))
                .collect::<Vec<_>>()
        );
    }
}

//! Profiling aid: the spiral's conic spline at ε = 1e-8 and the glyph segments at 0.1 units
//! (`valgrind --tool=callgrind target/release/examples/prof_spline`).
//!
//! `prof_spline skip [EPS] [TOL] [split|across] [REPS]` fits only the glyph segments: at `TOL`
//! font units (default 0.1), across sextactic points unless `split`, `REPS` times (default 1).

#[path = "common/glyphs.rs"]
mod glyphs;

use conica::geom::conic_spline::{
    SplineKind, SplineOptions, Tolerance, optimal_conic_spline, optimal_spline_with,
};
use conica::geom::formula::FormulaCurve;

fn main() -> anyhow::Result<()> {
    let spiral = FormulaCurve::parse("t*cos(t); t*sin(t)", "pi/6, 2*pi")
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let what = std::env::args().nth(1).unwrap_or_default();
    let eps: f64 = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1e-8);
    let t = std::time::Instant::now();
    if what != "skip" {
        let s = optimal_conic_spline(&spiral, Tolerance::Absolute(eps))
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        println!("conic {}: {} arcs in {:?}", eps, s.count, t.elapsed());
    }
    if what == "glyphs" || what == "skip" {
        let segs = glyphs::glyph_segments(glyphs::SEGMENTS_JSON)?;
        let arg = |i: usize| std::env::args().nth(i);
        let tol: f64 = arg(3).and_then(|s| s.parse().ok()).unwrap_or(0.1);
        let opts = SplineOptions {
            predict: false,
            split_sextactic: arg(4).as_deref() == Some("split"),
        };
        let reps: usize = arg(5).and_then(|s| s.parse().ok()).unwrap_or(1);
        let t = std::time::Instant::now();
        let mut n = 0;
        for _ in 0..reps {
            n = 0;
            for seg in &segs {
                n += optimal_spline_with(
                    seg,
                    Tolerance::Absolute(tol),
                    SplineKind::Parabolic,
                    &opts,
                )
                .map(|x| x.count)
                .unwrap_or(0);
            }
        }
        println!(
            "glyphs: {} segments, {n} arcs in {:?}",
            segs.len(),
            t.elapsed()
        );
    }
    Ok(())
}

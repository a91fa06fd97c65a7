//! Profiling aid: the spiral's conic spline at ε = 1e-8 and the glyph segments at 0.1 units
//! (`valgrind --tool=callgrind target/release/examples/prof_spline`).
//!
//! `prof_spline skip [EPS] [TOL] [split|across] [REPS]` fits only the glyph segments: at `TOL`
//! font units (default 0.1), across sextactic points unless `split`, `REPS` times (default 1).

use conica::geom::Bezier;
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
        let text = std::fs::read_to_string("../shared/data/glyphs/segments.json")?;
        let v: serde_json::Value = serde_json::from_str(&text)?;
        let segs: Vec<Bezier> = v["segments"]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|s| {
                        let p: Vec<f64> = s["p"]
                            .as_array()?
                            .iter()
                            .filter_map(|x| x.as_f64())
                            .collect();
                        Bezier::new(p.chunks(2).map(|c| glam::DVec2::new(c[0], c[1])).collect())
                            .ok()
                    })
                    .collect()
            })
            .unwrap_or_default();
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

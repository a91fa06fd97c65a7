//! A sweep of the pencil's B-spline output over random strokes: random cubic Béziers (with and
//! without inflections, loops and near-cusps), circles of random radius and turn, and sines,
//! sampled at pointer spacing with σ = 0.5 px noise, at accuracies 0.25 and 1 px. For every run
//! it checks what issue 7 asks of the output: distance to the smooth curve ≤ accuracy (dense,
//! two-sided, 512 points per piece), A_i equal within each inflection-free piece (1e-9 relative) and no curvature jump
//! at the joints inside a piece; it prints failures and the totals.
//!
//! ```text
//! cargo run --release --example sweep_pencil [STROKES]
//! ```

use std::f64::consts::PI;
use std::time::Instant;

use conica::geom::stroke::{StrokeOptions, fit_stroke, hausdorff_distance, stroke_bspline};
use conica::geom::{Bezier, det};
use glam::DVec2;

// The comparison's random numbers and stroke sampler (its rows are not used here).
#[path = "common/pencil_cases.rs"]
#[allow(dead_code)]
mod pencil_cases;
use pencil_cases::{Rng, Shape, stroke};

fn main() -> anyhow::Result<()> {
    let strokes: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(60);
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let (mut fits, mut failures, mut errors, mut points) = (0, 0, 0, 0);
    let t0 = Instant::now();
    for k in 0..strokes {
        let shape: Shape = match k % 3 {
            0 => {
                let p: Vec<DVec2> = (0..4)
                    .map(|_| DVec2::new(rng.uniform() * 400.0, rng.uniform() * 400.0))
                    .collect();
                let b = Bezier::new(p)?;
                Box::new(move |t| b.eval(t))
            }
            1 => {
                let (r, turn) = (30.0 + 150.0 * rng.uniform(), 1.0 + 4.5 * rng.uniform());
                Box::new(move |t| DVec2::from_angle(turn * t) * r)
            }
            _ => {
                let (amp, waves) = (10.0 + 60.0 * rng.uniform(), 0.5 + 2.5 * rng.uniform());
                Box::new(move |t| DVec2::new(400.0 * t, amp * (2.0 * PI * waves * t).sin()))
            }
        };
        let samples = stroke(shape.as_ref(), 3.0, 0.5, 1 + k as u64);
        let Ok(fit) = fit_stroke(&samples, &StrokeOptions::default()) else {
            continue;
        };
        for acc in [0.25, 1.0] {
            fits += 1;
            let out = match stroke_bspline(&fit, acc) {
                Ok(o) => o,
                Err(e) => {
                    errors += 1;
                    println!("stroke {k} at {acc}: error {e}");
                    continue;
                }
            };
            points += out.control_point_count();
            for (ri, (run, rb)) in fit.runs.iter().zip(&out.runs).enumerate() {
                let x = rb.spline.control();
                let d = hausdorff_distance(&rb.spline, &run.path, 512);
                let mut bad = vec![];
                // 1e-4: the checker's own error (chords of 512-point polylines, ≈ |x''|h²/8).
                if d.is_nan() || d > acc * (1.0 + 1e-4) {
                    bad.push(format!("distance {d:.4}"));
                }
                let area = |i: usize| det(x[i] - x[i - 1], x[i + 1] - x[i]);
                for &(first, last) in &rb.pieces {
                    let a: Vec<f64> = (first + 1..last).map(area).collect();
                    let big = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    if a.iter().any(|v| (v - a[0]).abs() > 1e-9 * big) {
                        bad.push(format!("unequal areas in piece {first}..{last}"));
                    }
                }
                // Curvature at the joints (from each side's own derivatives): joint j is inside
                // a piece when first + 1 ≤ j ≤ last − 2.
                let joints = rb.spline.curvature_continuity().unwrap_or_default();
                for jc in &joints {
                    let j = jc.t.round() as usize;
                    let inside = rb.pieces.iter().any(|&(f, l)| f < j && j + 1 < l);
                    if inside && (jc.relative_jump.is_nan() || jc.relative_jump >= 1e-9) {
                        bad.push(format!(
                            "curvature jump {:.2e} at joint {j}",
                            jc.relative_jump
                        ));
                    }
                }
                if joints.is_empty() {
                    bad.push("no joint curvatures".into());
                }
                if !bad.is_empty() {
                    failures += 1;
                    println!(
                        "stroke {k} at {acc}, run {ri} ({} edges): {}",
                        rb.edges,
                        bad.join(", ")
                    );
                }
            }
        }
    }
    println!(
        "{fits} B-spline outputs, {errors} errors, {failures} runs failing a check, {points} control points, {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}

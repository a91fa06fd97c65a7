//! Issue 7's peer comparison: the pencil's G2 quadratic B-spline against kurbo's curve fitting
//! on the same smoothed strokes at the same accuracy, one Hausdorff checker for both (the strokes
//! and the measurement: `examples/common/pencil_cases.rs`; `tests/pencil_compare.rs` holds the
//! goal, at most 1.5× kurbo's control points).
//!
//! ```text
//! cargo run --release --example pencil_compare
//! ```

#[path = "common/pencil_cases.rs"]
mod pencil_cases;

fn main() -> anyhow::Result<()> {
    println!(
        "| stroke | accuracy | ours: control points | ours: Hausdorff | ours: ms | kurbo: control points | kurbo: Hausdorff | kurbo: ms | ratio |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for r in pencil_cases::rows()? {
        println!(
            "| {} | {} | {} | {:.3} | {:.1} | {} | {:.3} | {:.1} | {:.2} |",
            r.stroke,
            r.accuracy,
            r.ours,
            r.ours_distance,
            r.ours_ms,
            r.kurbo,
            r.kurbo_distance,
            r.kurbo_ms,
            r.ours as f64 / r.kurbo as f64
        );
    }
    Ok(())
}

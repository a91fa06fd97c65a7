//! Issue 7, test 3: against kurbo's curve fitting on the same smoothed strokes at the same
//! accuracy, measured by one Hausdorff checker, the pencil's G2 B-spline uses at most 1.5× kurbo's
//! control points (on-curve plus off-curve for kurbo) and meets the accuracy. The strokes and
//! the measurement are shared with `examples/pencil_compare.rs`, which prints the table. Five
//! noise seeds (one test each, so they run in parallel); kurbo's fits are held to the same
//! checker, so the reference count is that of a fit that meets the accuracy.

#[path = "../examples/common/pencil_cases.rs"]
#[allow(dead_code)]
mod pencil_cases;

fn check_seed(seed: u64) {
    let rows = pencil_cases::rows_with_seed(seed).expect("the comparison runs");
    assert_eq!(rows.len(), 12);
    let worst = |f: &dyn Fn(&pencil_cases::Row) -> f64| rows.iter().map(f).fold(0.0, f64::max);
    println!(
        "seed {seed}: distance / accuracy ≤ {:.4} (ours), {:.4} (kurbo); control points ≤ {:.2}× kurbo's",
        worst(&|r| r.ours_distance / r.accuracy),
        worst(&|r| r.kurbo_distance / r.accuracy),
        worst(&|r| r.ours as f64 / r.kurbo as f64)
    );
    for r in &rows {
        let ratio = r.ours as f64 / r.kurbo as f64;
        // The checker measures between polylines of 512 points per piece, whose chords are off
        // the curves by about |x''|h²/8 (h = 1/512): below 1e-4 of the accuracy here.
        assert!(
            r.ours_distance <= r.accuracy * (1.0 + 1e-4),
            "seed {seed}: {} at {}: distance {} over the accuracy",
            r.stroke,
            r.accuracy,
            r.ours_distance
        );
        assert!(
            r.kurbo_distance <= r.accuracy * KURBO_SLACK,
            "seed {seed}: {} at {}: kurbo's distance {} over the accuracy",
            r.stroke,
            r.accuracy,
            r.kurbo_distance
        );
        assert!(
            ratio <= 1.5,
            "seed {seed}: {} at {}: {} control points against kurbo's {} ({ratio:.2}×)",
            r.stroke,
            r.accuracy,
            r.ours,
            r.kurbo
        );
    }
}

/// kurbo's fit aims at the accuracy with its own (sampled) error measure.
const KURBO_SLACK: f64 = 1.0 + 1e-4;

#[test]
fn seed_11() {
    check_seed(11);
}

#[test]
fn seed_12() {
    check_seed(12);
}

#[test]
fn seed_13() {
    check_seed(13);
}

#[test]
fn seed_14() {
    check_seed(14);
}

#[test]
fn seed_15() {
    check_seed(15);
}

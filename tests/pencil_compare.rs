//! Issue 7, test 3: against kurbo's curve fitting on the same smoothed strokes at the same
//! accuracy, measured by one Hausdorff checker, the pencil's G2 B-spline uses at most 1.5× kurbo's
//! control points (on-curve plus off-curve for kurbo) and meets the accuracy. The strokes and
//! the measurement are shared with `examples/pencil_compare.rs`, which prints the table.

#[path = "../examples/common/pencil_cases.rs"]
#[allow(dead_code)]
mod pencil_cases;

#[test]
fn bspline_counts_are_within_one_and_a_half_times_kurbos() {
    let rows = pencil_cases::rows().expect("the comparison runs");
    assert_eq!(rows.len(), 12);
    for r in &rows {
        let ratio = r.ours as f64 / r.kurbo as f64;
        // The checker measures between polylines of 512 points per piece, whose chords are off
        // the curves by about |x''|h²/8 (h = 1/512): below 1e-4 of the accuracy here.
        assert!(
            r.ours_distance <= r.accuracy * (1.0 + 1e-4),
            "{} at {}: distance {} over the accuracy",
            r.stroke,
            r.accuracy,
            r.ours_distance
        );
        assert!(
            ratio <= 1.5,
            "{} at {}: {} control points against kurbo's {} ({ratio:.2}×)",
            r.stroke,
            r.accuracy,
            r.ours,
            r.kurbo
        );
    }
}

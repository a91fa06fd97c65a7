//! The breakpoint search (Ghosh–Petitjean–Vegter Prop. 3.4 and §4): on an affine spiral the
//! distance of the optimal arc over [t_i, t] increases with t, so each breakpoint is the farthest
//! end within ε, found by a bracketed search in y = ln(h/ε) against x = ln(t − t_i).

use super::super::curve::{GeomError, ParamCurve};
use super::super::hausdorff::{CurveSample, Extrema};
use super::trial::{
    Quick, Trial, mid_displacement, quick_parabolic, seeds_of, spline_arc, trial_hinted,
};
use super::{SplineArc, SplineKind};

/// Relative parameter accuracy of each breakpoint (of the arc's span).
const BREAK_REL_TOL: f64 = 1e-9;

/// The value of ln(h/ε) the search's secant steps aim at: just inside ε, within the stopping test
/// `ln(h/ε) ≥ −4e-9`, so that a step that lands where it aims ends the search.
const SEARCH_TARGET: f64 = -2e-9;

/// The whole remaining piece is tried first only when it is at most this many times the previous
/// arc's span (a longer one is all but certain to be beyond ε; it is still tried when the search
/// reaches its end).
const WHOLE_FIRST_RATIO: f64 = 1.3;

/// x at y = `target` from the points (x_i, y_i) (at most three, latest last): inverse quadratic
/// interpolation through three, the secant through two, the power law y = p x + c through one.
/// NaN where the y values do not separate the points.
fn interpolate_x(pts: &[(f64, f64)], target: f64, p: f64) -> f64 {
    match *pts {
        [(xa, ya), (xb, yb), (xc, yc)] if ya != yb && yb != yc && ya != yc => {
            xa * (target - yb) / (ya - yb) * (target - yc) / (ya - yc)
                + xb * (target - ya) / (yb - ya) * (target - yc) / (yb - yc)
                + xc * (target - ya) / (yc - ya) * (target - yb) / (yc - yb)
        }
        [.., (xa, ya), (xb, yb)] if ya != yb => xb + (target - yb) * (xb - xa) / (yb - ya),
        [.., (xb, yb)] => xb + (target - yb) / p,
        _ => f64::NAN,
    }
}

/// Fit one affine spiral piece [a, b] from its start (see module docs).
pub fn fit_piece(
    curve: &impl ParamCurve,
    a: f64,
    b: f64,
    kind: SplineKind,
    eps: f64,
) -> Result<Vec<SplineArc>, GeomError> {
    fit_piece_observed(curve, a, b, kind, eps, &mut |_| true)
}

/// [`fit_piece`], calling `observe(t0)` (the start of the arc being searched) before every trial;
/// false stops with [`GeomError::Cancelled`].
fn fit_piece_observed(
    curve: &impl ParamCurve,
    a: f64,
    b: f64,
    kind: SplineKind,
    eps: f64,
    observe: &mut dyn FnMut(f64) -> bool,
) -> Result<Vec<SplineArc>, GeomError> {
    let mut out = Vec::with_capacity(4);
    fit_piece_into(curve, a, b, kind, eps, observe, &mut out)?;
    Ok(out)
}

/// [`fit_piece_observed`], appending the arcs to `out` (on an error some of the piece's arcs may
/// have been appended).
pub(super) fn fit_piece_into(
    curve: &impl ParamCurve,
    a: f64,
    b: f64,
    kind: SplineKind,
    eps: f64,
    observe: &mut dyn FnMut(f64) -> bool,
    out: &mut Vec<SplineArc>,
) -> Result<(), GeomError> {
    let p = match kind {
        SplineKind::Parabolic => 4.0,
        SplineKind::Conic => 5.0,
    };
    let mut t0 = a;
    let mut prev_span = 0.0f64;
    let min_step = 1e-12 * (b - a);
    // Parabolic searches steer by [`quick_parabolic`] once a trial has given the positions of
    // the displacement extrema (`seeds`: at first the middle, where a parabola's one extremum
    // usually is); the arc found is then certified by the full trial, and searched again with
    // full trials only (`full_only`) where the two disagree.
    let mut seeds = ([0.5f64, 0.0], 1usize);
    let mut full_only = kind != SplineKind::Parabolic;
    while b - t0 > min_step {
        let mut best_certified = true;
        let start = if full_only {
            None
        } else {
            CurveSample::new_at_end(curve, t0, 1.0)
        };
        // lo: feasible (≤ ε), hi: not (known once tested: the whole remaining piece [t0, b] is
        // only tested first when it is not much longer than the previous arc); y = ln(h/ε).
        let mut lo = t0;
        let mut ylo = f64::NEG_INFINITY;
        let mut best: Option<Trial> = None;
        let mut hi = b;
        let mut yhi = f64::INFINITY;
        let mut hi_known = false;
        // Whether hi's verdict is the full trial's (a quick trial's "no parabola" is: the same
        // end frame decides both).
        let mut hi_certified = true;
        // The latest finite evaluations (x, y) = (ln(t − t0), ln(h/ε)), latest last.
        let mut recent = [(f64::NAN, f64::NAN); 3];
        let mut n_recent = 0usize;
        let whole_first = prev_span <= 0.0 || b - t0 <= WHOLE_FIRST_RATIO * prev_span;
        let mut side = 0i32; // +1 lo moved last, −1 hi moved last
        let mut repeat = 0;
        for it in 0..200 {
            let tol = BREAK_REL_TOL * (lo - t0).max(1e-3 * (hi - t0));
            // Done when the bracket is tight, or when the feasible end is already at ε to within
            // a relative 4e-9 (h ∝ span^p: lo is then within ~1e-9 of the span from the root).
            if lo == b || (hi_known && hi - lo <= tol) || ylo >= -4e-9 {
                break;
            }
            let margin = 0.5 * tol;
            let inside = |t: f64| t > lo + margin && (t < hi - margin || (!hi_known && t <= hi));
            // Trial ends: the whole piece, the previous arc's span, then inverse quadratic
            // interpolation of x(y) through the three latest evaluations (the secant through two,
            // the power law h ∝ span^p through one), aimed just below ε so that a step that lands
            // where it aims ends the search; the bracket's regula falsi (Illinois) or bisection
            // where that leaves the bracket, and always after a few steps.
            let mut t = f64::NAN;
            let next_prev = prev_span > 0.0 && t0 + prev_span < hi;
            if it == 0 && whole_first {
                t = b;
            } else if (it == 0 || (it == 1 && whole_first)) && next_prev {
                // Neighbouring arcs have nearly the same span.
                t = t0 + prev_span;
            } else if it < 8 && n_recent > 0 {
                t = t0 + interpolate_x(&recent[3 - n_recent..], SEARCH_TARGET, p).exp();
            }
            if !inside(t) {
                let xl = (lo - t0).ln();
                let xh = (hi - t0).ln();
                t = if !hi_known {
                    // Feasible so far: the power law from lo, or the whole piece.
                    (t0 + (xl + (SEARCH_TARGET - ylo) / p).exp()).min(b)
                } else if !yhi.is_finite() {
                    0.5 * (lo + hi)
                } else if !ylo.is_finite() {
                    t0 + (xh - yhi / p).exp()
                } else {
                    // Illinois: halve the retained end's y when one side moved twice.
                    let (yl, yh) = match (side, repeat >= 1) {
                        (1, true) => (ylo, 0.5 * yhi),
                        (-1, true) => (0.5 * ylo, yhi),
                        _ => (ylo, yhi),
                    };
                    t0 + (xl - yl * (xh - xl) / (yh - yl)).exp()
                };
            }
            if !hi_known && t >= b - margin {
                t = b;
            } else {
                if t.is_nan() || t <= lo + margin {
                    t = lo + margin;
                }
                if t >= hi - margin {
                    t = hi - margin;
                }
            }
            if !observe(t0) {
                return Err(GeomError::Cancelled);
            }
            // The whole piece is usually within ε when it is tried first: where the displacement
            // at its middle is well inside ε, the full trial (the certificate) right away.
            let likely_whole = it == 0
                && t == b
                && start
                    .as_ref()
                    .and_then(|s0| mid_displacement(curve, s0, b))
                    .is_some_and(|d| d <= 0.8 * eps);
            // Once the latest evaluation is within 1e-4 of ε (in ln h), the interpolated step
            // all but always ends the search: take it with the full trial, which certifies it.
            let likely_last = it >= 1 && n_recent > 0 && recent[2].1.abs() < 1e-4;
            let (tr, certified) = if !full_only && seeds.1 > 0 && !likely_whole && !likely_last {
                match quick_parabolic(curve, start.as_ref(), t, &seeds.0[..seeds.1]) {
                    Quick::Done(x) => (x, false),
                    Quick::Unknown => (
                        trial_hinted(curve, start.as_ref(), t0, t, kind, eps, &[]),
                        true,
                    ),
                }
            } else {
                (
                    trial_hinted(curve, start.as_ref(), t0, t, kind, eps, &[]),
                    true,
                )
            };
            if let Some(x) = &tr {
                let s = seeds_of(x, t0, t);
                if s.1 > 0 {
                    seeds = s;
                }
            }
            let ok = tr.as_ref().is_some_and(|x| x.h <= eps);
            let new_side = if ok { 1 } else { -1 };
            repeat = if new_side == side { repeat + 1 } else { 0 };
            side = new_side;
            let y = tr
                .as_ref()
                .map_or(f64::INFINITY, |x| (x.h.max(1e-300 * eps) / eps).ln());
            if y.is_finite() {
                recent.rotate_left(1);
                recent[2] = ((t - t0).ln(), y);
                n_recent = (n_recent + 1).min(3);
            }
            if ok {
                lo = t;
                ylo = y;
                best = tr;
                best_certified = certified;
            } else {
                hi = t;
                yhi = y;
                hi_known = true;
                hi_certified = certified || tr.is_none();
            }
        }
        let Some(mut tr) = best else {
            return Err(GeomError::NoConvergence(format!(
                "no arc from t = {t0} is within ε = {eps}"
            )));
        };
        // A breakpoint that the tight bracket ended (not h(lo) at ε) is maximal by hi's verdict:
        // a quick one is confirmed by the full trial.
        if lo < b && ylo < -4e-9 && !hi_certified {
            if !observe(t0) {
                return Err(GeomError::Cancelled);
            }
            if trial_hinted(curve, start.as_ref(), t0, hi, kind, eps, &[])
                .is_some_and(|x| x.h <= eps)
            {
                full_only = true;
                continue;
            }
        }
        if !best_certified {
            if !observe(t0) {
                return Err(GeomError::Cancelled);
            }
            // Agreement to 1e-9 ε: the same extremum (d itself carries rounding noise of ~1e-12
            // relative from the cancellation in Q_μ(α) on short arcs).
            let (hints, n_hints) = extremum_hints(tr.extrema);
            match trial_hinted(curve, start.as_ref(), t0, lo, kind, eps, &hints[..n_hints]) {
                Some(full) if full.h <= eps && (full.h - tr.h).abs() <= 1e-9 * eps => tr = full,
                _ => {
                    // The quick evaluation missed something: this arc again, by full trials.
                    full_only = true;
                    continue;
                }
            }
        }
        full_only = kind != SplineKind::Parabolic;
        let s = seeds_of(&tr, t0, lo);
        if s.1 > 0 {
            seeds = s;
        }
        if lo - t0 <= min_step {
            return Err(GeomError::NoConvergence(format!("stalled at t = {t0}")));
        }
        out.push(spline_arc(t0, lo, &tr, kind));
        prev_span = lo - t0;
        t0 = lo;
    }
    Ok(())
}

/// Where a trial's nonzero displacement extrema are (the hints of the trial that certifies it).
fn extremum_hints(ex: Option<Extrema>) -> ([f64; 2], usize) {
    let mut out = [0.0; 2];
    let mut n = 0;
    if let Some(e) = ex {
        for (d, t) in [(e.d_max, e.t_max), (e.d_min, e.t_min)] {
            if d != 0.0 {
                out[n] = t;
                n += 1;
            }
        }
    }
    (out, n)
}

/// The full trial that ended the search for `arc` (a fitted arc of `kind` on `curve`), repeated
/// as the search ran it: the grid, the checks of the normal method and the refinement from the
/// arc's extrema (for conic arcs also the equioscillation search). Its distance, `None` for a
/// line or where the trial finds no admissible arc. For timing the certificates apart from the
/// search (`examples/quad_compare.rs`).
pub fn repeat_final_trial(
    curve: &impl ParamCurve,
    arc: &SplineArc,
    kind: SplineKind,
) -> Option<f64> {
    arc.arc.as_ref()?;
    let (hints, n) = extremum_hints(arc.extrema);
    trial_hinted(
        curve,
        None,
        arc.t0,
        arc.t1,
        kind,
        f64::INFINITY,
        &hints[..n],
    )
    .map(|t| t.h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::conic_spline::split::line_arc;
    use crate::geom::conic_spline::{FastBezier, SplineOptions, Tolerance, optimal_spline_with};
    use glam::DVec2;

    #[test]
    fn repeated_final_trials_reproduce_the_certificates() {
        // Each arc's distance recomputed from scratch (no start sample; Brent where a hint
        // does not bracket) against what the search reported, for both kinds; lines give None.
        let c = FastBezier::new(
            &[
                DVec2::new(0.0, 0.0),
                DVec2::new(30.0, 80.0),
                DVec2::new(110.0, 90.0),
                DVec2::new(140.0, 20.0),
            ],
            0.0,
            1.0,
        )
        .expect("cubic");
        for kind in [SplineKind::Parabolic, SplineKind::Conic] {
            let s = optimal_spline_with(
                &c,
                Tolerance::Absolute(1e-3),
                kind,
                &SplineOptions::default(),
            )
            .expect("spline");
            assert!(s.count >= 3, "{}", s.count);
            for a in &s.arcs {
                let h = repeat_final_trial(&c, a, kind).expect("admissible");
                assert!(
                    (h - a.hausdorff).abs() <= 1e-9 * a.hausdorff,
                    "{h} vs {}",
                    a.hausdorff
                );
            }
        }
        let line = line_arc(&c, 0.0, 1.0).expect("chord");
        assert!(repeat_final_trial(&c, &line, SplineKind::Parabolic).is_none());
    }
}

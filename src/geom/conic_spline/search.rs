//! The breakpoint search (Ghosh–Petitjean–Vegter Prop. 3.4 and §4): on an affine spiral the
//! distance of the optimal arc over [t_i, t] increases with t, so each breakpoint is the farthest
//! end within ε, found by a bracketed search in y = ln(h/ε) against x = ln(t − t_i).

use super::super::curve::ParamCurve;
use super::super::error::{GeomError, NoConvergence};
use super::super::hausdorff::{CurveSample, Extrema};
use super::super::numeric::tolerance::PARAM_ROUNDING;
use super::trial::{
    Quick, Trial, mid_displacement, quick_parabolic, seeds_of, spline_arc, trial_hinted,
};
use super::{SplineArc, SplineKind};

/// Relative parameter accuracy of each breakpoint (of the arc's span).
const BREAK_REL_TOL: f64 = 1e-9;

/// The bracket's accuracy is relative to at least this fraction of its upper end's span (while
/// the feasible end is still at the start, its own span is 0).
const BREAK_MIN_SCALE: f64 = 1e-3;

/// The search ends once the feasible end is this close to ε in y = ln(h/ε): h ∝ span^p (p = 4
/// or 5) puts that end within ~1e-9 of its span from the root, the accuracy of [`BREAK_REL_TOL`].
const STOP_Y: f64 = -4e-9;

/// The value of ln(h/ε) the search's secant steps aim at: just inside ε, within the stopping test
/// y ≥ [`STOP_Y`], so that a step that lands where it aims ends the search.
const SEARCH_TARGET: f64 = -2e-9;

/// The whole remaining piece is tried first only when it is at most this many times the previous
/// arc's span (a longer one is all but certain to be beyond ε; it is still tried when the search
/// reaches its end).
const WHOLE_FIRST_RATIO: f64 = 1.3;

/// Interpolated steps are taken during the first this many trials; after them only the
/// bracket's regula falsi (Illinois) and bisection, which cannot stall.
const INTERPOLATED_STEPS: usize = 8;

/// Trials per breakpoint at most (a search that runs out keeps its best feasible end).
const MAX_TRIALS: usize = 200;

/// When the whole remaining piece is tried first and the bitangent parabola's displacement at
/// its middle is within this fraction of ε, the whole piece is all but surely feasible: its full
/// trial (the certificate) is taken right away.
const LIKELY_WHOLE: f64 = 0.8;

/// Once the latest trial is within this of ε in y = ln(h/ε), the interpolated step all but always
/// ends the search: it is taken with the full trial, which certifies it.
const LIKELY_LAST_Y: f64 = 1e-4;

/// A quick trial's distance and the full trial's agree to this fraction of ε when they have found
/// the same extremum (d itself carries rounding noise of ~1e-12 relative from the cancellation
/// in Q_μ(α) on short arcs).
const QUICK_AGREES: f64 = 1e-9;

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

/// The search for one breakpoint: the farthest end t in (t0, b] whose trial is within ε, as a
/// bracket in x = ln(t − t0), y = ln(h/ε) (y increases with t by Prop. 3.4, like p x for
/// h ∝ span^p). [`BreakSearch::next_trial`] proposes the next end, [`BreakSearch::record`] takes
/// the trial's verdict there; the search knows nothing of curves or of how a trial is evaluated.
///
/// Trial ends: the whole piece (first when it is not much longer than the previous arc), the
/// previous arc's span, then inverse quadratic interpolation of x(y) through the three latest
/// evaluations (the secant through two, the power law through one), aimed just below ε; the
/// bracket's regula falsi (Illinois) or bisection where that leaves the bracket, and always after
/// [`INTERPOLATED_STEPS`] trials.
#[derive(Debug, Clone)]
struct BreakSearch {
    t0: f64,
    b: f64,
    /// The power of the distance law h ∝ span^p (4 parabolic, 5 conic).
    p: f64,
    prev_span: f64,
    whole_first: bool,
    /// Trials recorded.
    trials: usize,
    /// Feasible end (≤ ε) and its y (the trial there is the driver's: the search only sees
    /// distances, and a trial is moved once, where it is kept).
    lo: f64,
    ylo: f64,
    /// Whether the trial at `lo` is a certificate (a full trial).
    best_certified: bool,
    /// Infeasible end (known once tested: until then the whole remaining piece) and its y.
    hi: f64,
    yhi: f64,
    hi_known: bool,
    /// Whether hi's verdict is the full trial's (a quick trial's "no parabola" is: the same end
    /// frame decides both).
    hi_certified: bool,
    /// The latest finite evaluations (x, y), latest last; `n_recent` of them are set.
    recent: [(f64, f64); 3],
    n_recent: usize,
    /// +1: lo moved last, −1: hi moved last; `repeat`: how many times in a row (Illinois).
    side: i32,
    repeat: usize,
}

/// A finished [`BreakSearch`]: the feasible end, and the infeasible end.
#[derive(Debug, Clone, Copy)]
struct Found {
    lo: f64,
    ylo: f64,
    best_certified: bool,
    hi: f64,
    hi_certified: bool,
}

impl BreakSearch {
    fn new(t0: f64, b: f64, kind: SplineKind, prev_span: f64) -> Self {
        Self {
            t0,
            b,
            p: match kind {
                SplineKind::Parabolic => 4.0,
                SplineKind::Conic => 5.0,
            },
            prev_span,
            whole_first: prev_span <= 0.0 || b - t0 <= WHOLE_FIRST_RATIO * prev_span,
            trials: 0,
            lo: t0,
            ylo: f64::NEG_INFINITY,
            best_certified: true,
            hi: b,
            yhi: f64::INFINITY,
            hi_known: false,
            hi_certified: true,
            recent: [(f64::NAN, f64::NAN); 3],
            n_recent: 0,
            side: 0,
            repeat: 0,
        }
    }

    /// The bracket's accuracy.
    fn tol(&self) -> f64 {
        BREAK_REL_TOL * (self.lo - self.t0).max(BREAK_MIN_SCALE * (self.hi - self.t0))
    }

    /// Whether this is the first trial.
    fn first(&self) -> bool {
        self.trials == 0
    }

    /// y of the latest finite evaluation.
    fn latest_y(&self) -> Option<f64> {
        (self.n_recent > 0).then_some(self.recent[2].1)
    }

    /// The next trial end, or `None` when the search is over: the bracket is tight, the feasible
    /// end is at ε to within [`STOP_Y`], it is the whole piece, or the trials ran out.
    #[inline(always)]
    fn next_trial(&self) -> Option<f64> {
        let (b, lo, hi) = (self.b, self.lo, self.hi);
        let tol = self.tol();
        if self.trials >= MAX_TRIALS
            || lo == b
            || (self.hi_known && hi - lo <= tol)
            || self.ylo >= STOP_Y
        {
            return None;
        }
        let margin = 0.5 * tol;
        let inside = |t: f64| t > lo + margin && (t < hi - margin || (!self.hi_known && t <= hi));
        let mut t = self.proposed();
        if !inside(t) {
            t = self.safeguarded();
        }
        if !self.hi_known && t >= b - margin {
            t = b;
        } else {
            if t.is_nan() || t <= lo + margin {
                t = lo + margin;
            }
            if t >= hi - margin {
                t = hi - margin;
            }
        }
        Some(t)
    }

    /// The fast step: the whole piece, the previous span, or the interpolation (NaN: none).
    #[inline(always)]
    fn proposed(&self) -> f64 {
        let it = self.trials;
        let next_prev = self.prev_span > 0.0 && self.t0 + self.prev_span < self.hi;
        if it == 0 && self.whole_first {
            self.b
        } else if (it == 0 || (it == 1 && self.whole_first)) && next_prev {
            // Neighbouring arcs have nearly the same span.
            self.t0 + self.prev_span
        } else if it < INTERPOLATED_STEPS && self.n_recent > 0 {
            let pts = &self.recent[3 - self.n_recent..];
            self.t0 + interpolate_x(pts, SEARCH_TARGET, self.p).exp()
        } else {
            f64::NAN
        }
    }

    /// The safe step: the power law from lo while nothing is infeasible, bisection or the power
    /// law from hi while an end has no finite y, regula falsi (Illinois) otherwise.
    fn safeguarded(&self) -> f64 {
        let (t0, lo, hi, ylo, yhi, p) = (self.t0, self.lo, self.hi, self.ylo, self.yhi, self.p);
        let xl = (lo - t0).ln();
        let xh = (hi - t0).ln();
        if !self.hi_known {
            // Feasible so far: the power law from lo, or the whole piece.
            (t0 + (xl + (SEARCH_TARGET - ylo) / p).exp()).min(self.b)
        } else if !yhi.is_finite() {
            0.5 * (lo + hi)
        } else if !ylo.is_finite() {
            t0 + (xh - yhi / p).exp()
        } else {
            // Illinois: halve the retained end's y when one side moved twice.
            let (yl, yh) = match (self.side, self.repeat >= 1) {
                (1, true) => (ylo, 0.5 * yhi),
                (-1, true) => (0.5 * ylo, yhi),
                _ => (ylo, yhi),
            };
            t0 + (xl - yl * (xh - xl) / (yh - yl)).exp()
        }
    }

    /// The verdict of the trial at t: its distance (`None`: no admissible arc, which is
    /// infeasible), whether it is a certificate, and ε. Returns whether t is the new feasible end
    /// (whose trial the caller keeps).
    #[inline(always)]
    fn record(&mut self, t: f64, h: Option<f64>, certified: bool, eps: f64) -> bool {
        self.trials += 1;
        let ok = h.is_some_and(|h| h <= eps);
        let new_side = if ok { 1 } else { -1 };
        self.repeat = if new_side == self.side {
            self.repeat + 1
        } else {
            0
        };
        self.side = new_side;
        let y = h.map_or(f64::INFINITY, |h| (h.max(1e-300 * eps) / eps).ln());
        if y.is_finite() {
            self.recent.rotate_left(1);
            self.recent[2] = ((t - self.t0).ln(), y);
            self.n_recent = (self.n_recent + 1).min(3);
        }
        if ok {
            self.lo = t;
            self.ylo = y;
            self.best_certified = certified;
        } else {
            self.hi = t;
            self.yhi = y;
            self.hi_known = true;
            self.hi_certified = certified || h.is_none();
        }
        ok
    }

    /// The outcome.
    fn finish(&self) -> Found {
        Found {
            lo: self.lo,
            ylo: self.ylo,
            best_certified: self.best_certified,
            hi: self.hi,
            hi_certified: self.hi_certified,
        }
    }
}

/// The trials of the arcs of one piece at their two certification levels: quick parabolic trials
/// ([`quick_parabolic`]: the displacement at its extrema near the seeds, for steering) and full
/// trials ([`trial_hinted`]: the certificate).
struct Trials<'a, C: ParamCurve> {
    curve: &'a C,
    kind: SplineKind,
    eps: f64,
    /// The arc's start and its end sample (shared by its trials; `None` with full trials only).
    t0: f64,
    start: Option<CurveSample>,
    /// Relative positions of the latest trial's displacement extrema (at first the middle,
    /// where a parabola's one extremum usually is).
    seeds: ([f64; 2], usize),
    /// Full trials only (conic splines, and a parabolic arc whose quick trials misled).
    full_only: bool,
}

impl<C: ParamCurve> Trials<'_, C> {
    /// Start the trials of the arc from t0.
    fn start_arc(&mut self, t0: f64) {
        self.t0 = t0;
        self.start = if self.full_only {
            None
        } else {
            CurveSample::new_at_end(self.curve, t0, 1.0)
        };
    }

    /// The full trial over [t0, t] (hints: where the extrema were).
    fn full(&self, t: f64, hints: &[f64]) -> Option<Trial> {
        trial_hinted(
            self.curve,
            self.start.as_ref(),
            self.t0,
            t,
            self.kind,
            self.eps,
            hints,
        )
    }

    /// The trial at t that the search steers by, and whether it is a certificate: quick where it
    /// applies, full for a whole piece that is likely feasible and for a step that likely ends
    /// the search. Updates the seeds.
    fn steer(&mut self, search: &BreakSearch, t: f64) -> (Option<Trial>, bool) {
        let likely_whole = search.first()
            && t == search.b
            && self
                .start
                .as_ref()
                .and_then(|s0| mid_displacement(self.curve, s0, search.b))
                .is_some_and(|d| d <= LIKELY_WHOLE * self.eps);
        let likely_last =
            !search.first() && search.latest_y().is_some_and(|y| y.abs() < LIKELY_LAST_Y);
        let quick = !self.full_only && self.seeds.1 > 0 && !likely_whole && !likely_last;
        let (tr, certified) = if quick {
            match quick_parabolic(
                self.curve,
                self.start.as_ref(),
                t,
                &self.seeds.0[..self.seeds.1],
            ) {
                Quick::Done(x) => (x, false),
                Quick::Unknown => (self.full(t, &[]), true),
            }
        } else {
            (self.full(t, &[]), true)
        };
        if let Some(x) = &tr {
            self.reseed(x, t);
        }
        (tr, certified)
    }

    /// Seeds from the extrema of a trial over [t0, t1] (kept where it has none).
    fn reseed(&mut self, tr: &Trial, t1: f64) {
        let s = seeds_of(tr, self.t0, t1);
        if s.1 > 0 {
            self.seeds = s;
        }
    }

    /// Whether the feasible trial `tr` of a finished search is certified (false where the quick
    /// trials misled: the arc is then searched again by full trials): a breakpoint that the tight
    /// bracket ended (not h(lo) at ε) is maximal by hi's verdict, which a quick one must confirm;
    /// a quick feasible trial is replaced (in place) by the full trial, which must agree with it.
    fn certify(
        &mut self,
        found: &Found,
        tr: &mut Trial,
        b: f64,
        observe: &mut dyn FnMut(f64) -> bool,
    ) -> Result<bool, GeomError> {
        let Found {
            lo,
            ylo,
            best_certified,
            hi,
            hi_certified,
        } = *found;
        if lo < b && ylo < STOP_Y && !hi_certified {
            if !observe(self.t0) {
                return Err(GeomError::Cancelled);
            }
            if self.full(hi, &[]).is_some_and(|x| x.h <= self.eps) {
                return Ok(false);
            }
        }
        if !best_certified {
            if !observe(self.t0) {
                return Err(GeomError::Cancelled);
            }
            let (hints, n_hints) = extremum_hints(tr.extrema);
            match self.full(lo, &hints[..n_hints]) {
                Some(full)
                    if full.h <= self.eps && (full.h - tr.h).abs() <= QUICK_AGREES * self.eps =>
                {
                    *tr = full
                }
                _ => return Ok(false),
            }
        }
        Ok(true)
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
    let mut out = Vec::with_capacity(4);
    fit_piece_into(curve, a, b, kind, eps, &mut |_| true, &mut out)?;
    Ok(out)
}

/// [`fit_piece`], calling `observe(t0)` (the start of the arc being searched) before every trial
/// (false stops with [`GeomError::Cancelled`]) and appending the arcs to `out` (on an error some
/// of the piece's arcs may have been appended). Each arc: a [`BreakSearch`] steered by
/// [`Trials::steer`], then [`Trials::certify`]; where the quick trials misled, the arc again by
/// full trials.
pub(super) fn fit_piece_into<C: ParamCurve>(
    curve: &C,
    a: f64,
    b: f64,
    kind: SplineKind,
    eps: f64,
    observe: &mut dyn FnMut(f64) -> bool,
    out: &mut Vec<SplineArc>,
) -> Result<(), GeomError> {
    let min_step = PARAM_ROUNDING * (b - a);
    let full_only = kind != SplineKind::Parabolic;
    let mut trials = Trials {
        curve,
        kind,
        eps,
        t0: a,
        start: None,
        seeds: ([0.5, 0.0], 1),
        full_only,
    };
    let mut t0 = a;
    let mut prev_span = 0.0f64;
    while b - t0 > min_step {
        trials.start_arc(t0);
        let mut search = BreakSearch::new(t0, b, kind, prev_span);
        // The trial at the search's feasible end.
        let mut best: Option<Trial> = None;
        while let Some(t) = search.next_trial() {
            if !observe(t0) {
                return Err(GeomError::Cancelled);
            }
            let (tr, certified) = trials.steer(&search, t);
            if search.record(t, tr.as_ref().map(|x| x.h), certified, eps) {
                best = tr;
            }
        }
        let Some(tr) = &mut best else {
            return Err(NoConvergence::NoArcWithin { t: t0, eps }.into());
        };
        let found = search.finish();
        let lo = found.lo;
        if !trials.certify(&found, tr, b, observe)? {
            // The quick evaluation missed something: this arc again, by full trials.
            trials.full_only = true;
            continue;
        }
        let tr = &*tr;
        trials.full_only = full_only;
        trials.reseed(tr, lo);
        if lo - t0 <= min_step {
            return Err(NoConvergence::Stalled { t: t0 }.into());
        }
        out.push(spline_arc(t0, lo, tr, kind));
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

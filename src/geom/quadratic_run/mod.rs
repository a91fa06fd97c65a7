//! Cubic outlines to TrueType quadratics with the fewest stored points, certified.
//!
//! TrueType stores points, not arcs: a run of quadratic arcs whose joints are the midpoints of
//! neighbouring off-curve points stores only the off-curve points ([`QuadraticRun`]). Such a run
//! is a uniform quadratic B-spline whose control polygon is what is stored (Käferböck 2.5), so
//! the conversion is a B-spline fit: choose the off-curve points of a run between two kept
//! on-curve points so that the two-sided Hausdorff distance to the cubic source is at most the
//! tolerance T, with as few points as possible.
//!
//! - [`fit::fit_run`] fits a run with n off-curve points (minimax of the sampled distances, the
//!   ends on the source's tangent rays, so G1 wherever the source is).
//! - [`bound::hausdorff_bound`] certifies a run: a rigorous upper bound on δ_H that is cheap
//!   (polynomial arithmetic and branch and bound, no root finding) and within about
//!   [`DEFAULT_SLACK`] of the distance it bounds.
//! - [`minimal_run`] searches n: the smallest whose fit the bound certifies within T.
//! - [`smooth::fit_run_g2`] (with [`RunOptions::g2`]): the fit among runs whose off-curve points
//!   are an affine arc length polygon within each inflection-free piece, so the run is
//!   curvature continuous (G2) at every joint but one per inflection.
//!
//! Straight cubics (all control points on the chord, handles along it) become n = 0 runs: the
//! segment itself.

pub mod bound;
pub mod fit;
pub mod run;
pub mod smooth;
pub mod target;

use glam::DVec2;

pub use bound::{Bound, hausdorff_bound};
pub use fit::{Fitted, fit_run};
pub use run::QuadraticRun;
pub use target::Target;

use crate::geom::error::{Degenerate, GeomError, Invalid, NoConvergence};

/// The relative slack ρ of the branch and bound: halving stops when the bound is within (1 + ρ)
/// of the largest |E| met at a point (a 1 % looser test costs about 0.3 % more points, since the
/// count grows like T^(−1/3)).
pub const DEFAULT_SLACK: f64 = 0.005;

/// Least squares steps of a fit.
pub const DEFAULT_ITERS: usize = 8;

/// A trial's fit stops early when its sampled distances are below this fraction of T.
pub const EARLY_STOP: f64 = 0.9;

/// Most off-curve points in one run.
pub const MAX_OFF: usize = 512;

/// A run with its certified distance.
#[derive(Debug, Clone, PartialEq)]
pub struct CertifiedRun {
    /// The run.
    pub run: QuadraticRun,
    /// Certified: the two-sided Hausdorff distance to the target is at most this.
    pub distance: f64,
}

/// Options of the search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// Least squares steps per fit.
    pub iters: usize,
    /// Relative slack of the certificate.
    pub slack: f64,
    /// Report the tightest bound (one more branch and bound with goal 0) instead of the first
    /// bound below T.
    pub tight_report: bool,
    /// Fit G2 runs ([`smooth::fit_run_g2`]) instead of the plain minimax ones.
    pub g2: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            iters: DEFAULT_ITERS,
            slack: DEFAULT_SLACK,
            tight_report: true,
            g2: false,
        }
    }
}

/// The end tangents of a target (unit, direction of travel). Errors where a segment at an end is
/// a single point.
pub fn end_tangents(target: &Target) -> Result<(DVec2, DVec2), GeomError> {
    let segs = target.segments();
    let t0 = target::start_tangent(&segs[0]).ok_or(Degenerate::PointSegment { segment: 0 })?;
    let t1 = target::end_tangent(&segs[segs.len() - 1]).ok_or(Degenerate::PointSegment {
        segment: segs.len() - 1,
    })?;
    Ok((t0, t1))
}

/// Whether the target is a straight segment traversed once (every control point on the chord
/// within 1e-9 of its length, end tangents along it): a run of 0 off-curve points then keeps G1.
pub fn is_straight(target: &Target) -> bool {
    let s = target.start();
    let e = target.end();
    let d = e - s;
    let len = d.length();
    if len == 0.0 {
        return false;
    }
    let u = d / len;
    target.segments().iter().flatten().all(|p| {
        let q = *p - s;
        q.perp_dot(u).abs() <= 1e-9 * len
            && q.dot(u) >= -1e-9 * len
            && q.dot(u) <= len * (1.0 + 1e-9)
    })
}

/// One trial: the fit with n off-curve points and its bound (goal T).
fn trial(
    target: &Target,
    n: usize,
    tol: f64,
    (t0, t1): (DVec2, DVec2),
    opts: &RunOptions,
) -> Option<(Fitted, Bound)> {
    // First the fit's starting run itself (tangent intersections at the density splits, the
    // splits as its joints' feet): a cubic that is a few quadratics' worth is often within T
    // of it already, and certifying it costs a fraction of a fit.
    if !opts.g2 && n >= 2 {
        let (run, sig) = fit::initial_run(target, n, t0, t1);
        // The joints' feet, from the splits (each joint lies on the tangent there).
        let mut joint_feet: Vec<f64> = (1..n)
            .map(|p| target.foot_steps(run.arc(p)[0], sig[p], 2).0)
            .collect();
        if joint_feet.windows(2).any(|w| w[1] <= w[0])
            || joint_feet.first().is_some_and(|&t| t <= 0.0)
            || joint_feet.last().is_some_and(|&t| t >= target.len() as f64)
        {
            joint_feet = sig[1..n].to_vec();
        }
        // The distance at each arc's middle first: where one is above T, so is the bound.
        let near = (0..n).all(|p| {
            let x = run.eval(p as f64 + 0.5).0;
            let (_, [c, _, _]) = target.foot_steps(x, 0.5 * (sig[p] + sig[p + 1]), 3);
            (x - c).length() <= tol
        });
        if near
            && let Some(b) = hausdorff_bound(target, &run, &joint_feet, tol, opts.slack)
            && b.upper <= tol
        {
            let fitted = Fitted {
                run,
                joint_feet,
                sampled: b.attained,
            };
            return Some((fitted, b));
        }
    }
    // Then a fit that stops once its samples are well inside T: the search needs some run
    // within T, not the best one. If the certificate refuses it, the full fit decides.
    let fit = |stop: f64| {
        if opts.g2 {
            smooth::fit_run_g2(target, n, t0, t1, opts.iters, stop)
        } else {
            fit_run(target, n, t0, t1, opts.iters, stop)
        }
    };
    let quick = fit(EARLY_STOP * tol)?;
    if n == 1 {
        // One arc, no freedom: the target's middle against it first (a distance above T
        // there decides the trial without the bound).
        let q = quick.run.arc(0);
        let x = target.point(0.5 * target.len() as f64);
        let (y, _) = run::quad_eval(&q, run::quad_foot(&q, x, 0.5));
        if (x - y).length() > tol {
            let attained = (x - y).length();
            let b = Bound {
                upper: f64::INFINITY,
                attained,
            };
            return Some((quick, b));
        }
    }
    let b = hausdorff_bound(target, &quick.run, &quick.joint_feet, tol, opts.slack)?;
    if b.upper <= tol || n == 1 || quick.sampled >= EARLY_STOP * tol {
        return Some((quick, b));
    }
    let f = fit(0.0)?;
    let b = hausdorff_bound(target, &f.run, &f.joint_feet, tol, opts.slack)?;
    Some((f, b))
}

fn certified(target: &Target, f: Fitted, b: Bound, opts: &RunOptions) -> CertifiedRun {
    let distance = if opts.tight_report {
        hausdorff_bound(target, &f.run, &f.joint_feet, 0.0, opts.slack)
            .map_or(b.upper, |t| t.upper.min(b.upper))
    } else {
        b.upper
    };
    CertifiedRun {
        run: f.run,
        distance,
    }
}

/// The run with the fewest off-curve points that the certificate puts within `tol` of the
/// target, its first and last off-curve points on the rays from the ends along `tangents` (unit,
/// direction of travel: the target's own, [`end_tangents`], or a common direction shared with
/// a neighbour to make a joint exactly G1). `hint`: a count to start from (the search then
/// bisects below it, or climbs above it); without one it climbs from 1, jumping by the T^(−1/3)
/// law after two trials. Errors: non-positive tolerance, degenerate ends, or no certified run
/// up to [`MAX_OFF`] points.
pub fn minimal_run(
    target: &Target,
    tol: f64,
    tangents: (DVec2, DVec2),
    hint: Option<usize>,
    opts: &RunOptions,
) -> Result<CertifiedRun, GeomError> {
    if !(tol.is_finite() && tol > 0.0) {
        return Err(Invalid::Tolerance {
            name: "tolerance",
            allowed: "finite and > 0",
            value: tol,
        }
        .into());
    }
    if is_straight(target) {
        let run = QuadraticRun {
            start: target.start(),
            off: Vec::new(),
            end: target.end(),
        };
        if let Some(b) = hausdorff_bound(target, &run, &[], 0.0, opts.slack)
            && b.upper <= tol
        {
            return Ok(CertifiedRun {
                run,
                distance: b.upper,
            });
        }
    }
    let pass = |n: usize| -> Option<(Fitted, Bound)> {
        trial(target, n, tol, tangents, opts).filter(|(_, b)| b.upper <= tol)
    };
    let fail_error = || GeomError::NoConvergence(NoConvergence::NoRunCertified { tol });
    if let Some(h) = hint.filter(|&h| h >= 1) {
        let mut hi = h.min(MAX_OFF);
        let ceiling = (2 * h + 8).min(MAX_OFF);
        let mut found = pass(hi);
        while found.is_none() {
            if hi >= ceiling {
                return Err(fail_error());
            }
            hi = (hi + hi.div_ceil(4)).min(MAX_OFF);
            found = pass(hi);
        }
        let mut lo = 0;
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            match pass(mid) {
                Some(x) => {
                    hi = mid;
                    found = Some(x);
                }
                None => lo = mid,
            }
        }
        let (f, b) = found.ok_or_else(fail_error)?;
        return Ok(certified(target, f, b, opts));
    }
    // Climb: 1, 2, then the T^(−1/3) prediction from the trial at 2.
    let mut estimate = 0.0f64;
    for n in 1..=2 {
        match trial(target, n, tol, tangents, opts) {
            Some((f, b)) if b.upper <= tol => return Ok(certified(target, f, b, opts)),
            Some((f, b)) => estimate = f.sampled.max(b.attained),
            None => {}
        }
    }
    // At most MAX_OFF: a tolerance far below the estimate (1e-300) predicts more points than
    // a usize holds (`2 * predicted` overflowed).
    let predicted = if estimate > tol {
        (2.0 * (estimate / tol).cbrt()).ceil().min(MAX_OFF as f64) as usize
    } else {
        3
    };
    let mut n = predicted.saturating_sub(1).clamp(3, MAX_OFF);
    // Give up well above the prediction: a fit that the law does not describe (a tangent that
    // the target leaves at an angle, a cusp) is the caller's to split.
    let ceiling = (2 * predicted + 8).min(MAX_OFF);
    let mut found = pass(n);
    if found.is_some() {
        while n > 3 {
            match pass(n - 1) {
                Some(x) => {
                    n -= 1;
                    found = Some(x);
                }
                None => break,
            }
        }
    } else {
        while found.is_none() {
            if n >= ceiling {
                return Err(fail_error());
            }
            n += 1;
            found = pass(n);
        }
    }
    let (f, b) = found.ok_or_else(fail_error)?;
    Ok(certified(target, f, b, opts))
}

/// A run with exactly n off-curve points (for masters that must share a structure), certified:
/// the one [`minimal_run`]'s trial at n finds within `tol` (its starting run, the early-stopped
/// fit, the full fit, in that order), so that a count `minimal_run` certified is certified again
/// with the same run; where that trial finds none within `tol`, the full fit (its distance may
/// exceed `tol`). `None` where the fit has no run (n = 1 with tangents that do not meet ahead).
pub fn run_with_count(
    target: &Target,
    n: usize,
    tol: f64,
    tangents: (DVec2, DVec2),
    opts: &RunOptions,
) -> Result<Option<CertifiedRun>, GeomError> {
    if n == 0 {
        let run = QuadraticRun {
            start: target.start(),
            off: Vec::new(),
            end: target.end(),
        };
        return Ok(
            hausdorff_bound(target, &run, &[], 0.0, opts.slack).map(|b| CertifiedRun {
                run,
                distance: b.upper,
            }),
        );
    }
    if tol.is_finite()
        && tol > 0.0
        && let Some((f, b)) = trial(target, n, tol, tangents, opts)
        && b.upper <= tol
    {
        return Ok(Some(certified(target, f, b, opts)));
    }
    let (t0, t1) = tangents;
    let fitted = if opts.g2 {
        smooth::fit_run_g2(target, n, t0, t1, opts.iters, 0.0)
    } else {
        fit_run(target, n, t0, t1, opts.iters, 0.0)
    };
    let Some(f) = fitted else {
        return Ok(None);
    };
    Ok(
        hausdorff_bound(target, &f.run, &f.joint_feet, 0.0, opts.slack).map(|b| CertifiedRun {
            run: f.run,
            distance: b.upper,
        }),
    )
}

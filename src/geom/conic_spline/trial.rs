//! Trial arcs (Ghosh–Petitjean–Vegter §3): the optimal bitangent arc over [t0, t1] of a trial end
//! and its Hausdorff distance. Parabolic: the unique bitangent parabola (μ = μ_p), infeasible when
//! the piece turns by π or more; conic: the member of the pencil L0 L2 − μ M² = 0 whose displacement
//! equioscillates, max d = −min d (Cor. 3.3), found by Brent's method (golden section on the direct
//! distance where the normal method does not apply).

use super::super::conic_arc::{ConicArc, EndFrame};
use super::super::curve::ParamCurve;
use super::super::hausdorff::{
    CurveSample, Extrema, PieceGrid, arc_hausdorff, dense_hausdorff, displacement, normal_extrema,
    normal_extrema_hinted,
};
use super::super::numeric::{brent_root, golden_search};
use super::{ArcType, BezierInfo, SplineArc, SplineKind};

/// A trial arc over [t0, t] and its distance.
#[derive(Debug, Clone)]
pub(super) struct Trial {
    pub(super) arc: ConicArc,
    pub(super) h: f64,
    pub(super) extrema: Option<Extrema>,
}

/// The optimal bitangent arc over [t0, t1] of the given kind, or `None` if no admissible arc exists
/// (the piece turns too far or the ends do not bound a convex arc).
pub fn optimal_arc(
    curve: &impl ParamCurve,
    t0: f64,
    t1: f64,
    kind: SplineKind,
) -> Option<(ConicArc, f64, Option<Extrema>)> {
    trial(curve, t0, t1, kind, f64::INFINITY).map(|t| (t.arc, t.h, t.extrema))
}

/// Fill `grid` over [t0, t1] and return its end frame (`None` where the curve is singular at a
/// grid point or the ends do not bound a convex arc).
fn grid_for(curve: &impl ParamCurve, grid: &mut PieceGrid, t0: f64, t1: f64) -> Option<EndFrame> {
    if !grid.fill(curve, t0, t1) {
        return None;
    }
    let f = grid.frame()?;
    // The frame's turning is in (0, 2π); the curve's must agree (it may exceed 2π).
    if !grid.turning_is(&f) {
        return None;
    }
    Some(f)
}

/// The outcome of [`quick_parabolic`].
pub(super) enum Quick {
    /// The trial's answer: no admissible parabola (it would turn by π or more), or the
    /// displacement at its extrema near the seeds (not a certificate).
    Done(Option<Trial>),
    /// The quick evaluation does not apply here: evaluate the full trial.
    Unknown,
}

/// The parabolic trial over [t0, t1] evaluated only where it matters during the search: the
/// bitangent parabola's displacement d at its local extrema, each found by the secant method on
/// d' from a seed (the relative position u ∈ (0, 1) of an extremum of a neighbouring trial:
/// extrema move little with the end). No grid, no check of the normal method's conditions:
/// the search steers by it, and the breakpoint it finds is certified by the full [`trial`]
/// (which must agree), so a missed extremum costs a repeated search, never a wrong arc. A
/// trial beyond ε by an extremum that exists is beyond ε for the full trial too.
///
/// `start` is the end sample at t0 ([`CurveSample::new_at_end`], shared by the trials of a
/// search).
#[inline]
pub(super) fn quick_parabolic(
    curve: &impl ParamCurve,
    start: Option<&CurveSample>,
    t1: f64,
    seeds: &[f64],
) -> Quick {
    let (Some(s0), Some(s1)) = (start, CurveSample::new_at_end(curve, t1, -1.0)) else {
        return Quick::Unknown;
    };
    let t0 = s0.t;
    let Ok(f) = EndFrame::new_without_turning(s0.p, s0.tan, s1.p, s1.tan) else {
        return Quick::Unknown;
    };
    if !f.turns_below_pi() {
        return Quick::Done(None);
    }
    let Some(arc) = f.parabola_below_pi() else {
        return Quick::Unknown;
    };
    let span = t1 - t0;
    let at = |t: f64| -> Option<(f64, f64, f64)> {
        let s = CurveSample::new(curve, t)?;
        let (d, dd, _) = displacement(&f, f.mu_parabola, &s)?;
        Some((d, dd, s.kappa))
    };
    let mut ex = Extrema {
        d_max: 0.0,
        t_max: t0,
        d_min: 0.0,
        t_min: t0,
    };
    for &u in seeds {
        if !(u > 0.0 && u < 1.0) {
            return Quick::Unknown;
        }
        let mut ta = t0 + u * span;
        let mut tb = ta + 1e-3 * span * if u < 0.5 { 1.0 } else { -1.0 };
        let (Some((_, ga0, _)), Some((mut d, gb0, mut kappa))) = (at(ta), at(tb)) else {
            return Quick::Unknown;
        };
        let (mut ga, mut gb) = (ga0, gb0);
        let mut converged = false;
        for _ in 0..12 {
            if gb == 0.0 {
                converged = true;
                break;
            }
            if ga == gb {
                break;
            }
            let tc = tb - gb * (tb - ta) / (gb - ga);
            if !(tc > t0 + 1e-3 * span && tc < t1 - 1e-3 * span) {
                break;
            }
            let Some((dc, gc, kc)) = at(tc) else {
                return Quick::Unknown;
            };
            (ta, ga) = (tb, gb);
            (tb, gb, d, kappa) = (tc, gc, dc, kc);
            // d is stationary there: a step of 1e-7 of the span leaves it exact to ~1e-13.
            if (tb - ta).abs() <= 1e-7 * span {
                converged = true;
                break;
            }
        }
        // The normal method's condition at the extremum (the foot is the nearest point).
        if !converged || d * kappa >= 1.0 {
            return Quick::Unknown;
        }
        if d > ex.d_max {
            (ex.d_max, ex.t_max) = (d, tb);
        }
        if d < ex.d_min {
            (ex.d_min, ex.t_min) = (d, tb);
        }
    }
    Quick::Done(Some(Trial {
        arc,
        h: ex.abs_max(),
        extrema: Some(ex),
    }))
}

/// |d| at the middle of [t0, t1] for the bitangent parabola (`None` where there is none or
/// the normal misses it).
pub(super) fn mid_displacement(curve: &impl ParamCurve, s0: &CurveSample, t1: f64) -> Option<f64> {
    let t0 = s0.t;
    let s1 = CurveSample::new_at_end(curve, t1, -1.0)?;
    let f = EndFrame::new_without_turning(s0.p, s0.tan, s1.p, s1.tan).ok()?;
    if !f.turns_below_pi() {
        return None;
    }
    let s = CurveSample::new(curve, 0.5 * (t0 + t1))?;
    displacement(&f, f.mu_parabola, &s).map(|(d, _, _)| d.abs())
}

/// Relative positions in (0, 1) of a trial's interior displacement extrema over [t0, t1] (the
/// seeds of [`quick_parabolic`]); none where the trial has no extrema.
pub(super) fn seeds_of(tr: &Trial, t0: f64, t1: f64) -> ([f64; 2], usize) {
    let mut out = [0.0; 2];
    let mut n = 0;
    if let Some(ex) = tr.extrema {
        for (d, t) in [(ex.d_max, ex.t_max), (ex.d_min, ex.t_min)] {
            let u = (t - t0) / (t1 - t0);
            if d != 0.0 && u > 0.0 && u < 1.0 {
                out[n] = u;
                n += 1;
            }
        }
    }
    (out, n)
}

pub(super) fn trial(
    curve: &impl ParamCurve,
    t0: f64,
    t1: f64,
    kind: SplineKind,
    eps: f64,
) -> Option<Trial> {
    trial_hinted(curve, None, t0, t1, kind, eps, &[])
}

/// [`trial`] with hints for the refinement of the displacement extrema
/// ([`super::hausdorff::normal_extrema_hinted`]; parabolic trials).
pub(super) fn trial_hinted(
    curve: &impl ParamCurve,
    start: Option<&CurveSample>,
    t0: f64,
    t1: f64,
    kind: SplineKind,
    eps: f64,
    hints: &[f64],
) -> Option<Trial> {
    let mut grid = PieceGrid::blank();
    match kind {
        SplineKind::Parabolic => {
            // As `grid_for` then `turning ≥ π → None`, in the other order and without the
            // turning angle where its comparisons are plain (the parabola needs θ < π; the
            // frame's θ is not read by the measurement).
            if !grid.fill_from(curve, start, t0, t1) {
                return None;
            }
            let f = grid.frame_without_turning()?;
            if !f.turns_below_pi() || !grid.turning_below_pi_is(&f) {
                return None;
            }
            let arc = f.parabola_below_pi()?;
            Some(measure(curve, &grid, &f, arc, eps, hints))
        }
        SplineKind::Conic => {
            let f = grid_for(curve, &mut grid, t0, t1)?;
            optimal_conic(curve, &grid, &f, eps)
        }
    }
}

fn measure(
    curve: &impl ParamCurve,
    grid: &PieceGrid,
    f: &EndFrame,
    arc: ConicArc,
    eps: f64,
    hints: &[f64],
) -> Trial {
    match normal_extrema_hinted(curve, grid, f, arc.mu, hints) {
        Some(ex) => Trial {
            arc,
            h: ex.abs_max(),
            extrema: Some(ex),
        },
        None => {
            // The direct method is O(n²): a coarse pass first; a trial clearly beyond ε is
            // rejected on it (only accepted arcs need the exact value for their certificate).
            let coarse =
                dense_hausdorff(curve, grid.t0, grid.t1, &arc, 24).unwrap_or(f64::INFINITY);
            let h = if coarse > 2.0 * eps {
                coarse
            } else {
                dense_hausdorff(curve, grid.t0, grid.t1, &arc, 400).unwrap_or(f64::INFINITY)
            };
            Trial {
                arc,
                h,
                extrema: None,
            }
        }
    }
}

/// The equioscillating member of the pencil (Cor. 3.3): sense · (max d + min d) is increasing in
/// μ (raising μ moves the conic towards the chord); its zero is bracketed between pencil members
/// through interior curve points and found by Brent's method.
fn optimal_conic(
    curve: &impl ParamCurve,
    grid: &PieceGrid,
    f: &EndFrame,
    eps: f64,
) -> Option<Trial> {
    let (t0, t1) = (grid.t0, grid.t1);
    let g = |mu: f64| -> f64 {
        if !f.admits(mu) {
            return f64::NAN;
        }
        match normal_extrema(curve, grid, f, mu) {
            Some(ex) => f.sense * (ex.d_max + ex.d_min),
            None => f64::NAN,
        }
    };
    let mu_at = |u: f64| f.mu_through(curve.eval(t0 + (t1 - t0) * u));
    let mid = mu_at(0.5)?;
    let gm = g(mid);
    if gm.is_nan() {
        return fallback_conic(curve, grid, f, eps);
    }
    if gm == 0.0 {
        let arc = ConicArc::from_frame(f, mid).ok()?;
        return Some(measure(curve, grid, f, arc, eps, &[]));
    }
    // Move the intersection point towards the end that changes the sign of g.
    let (mut lo, mut glo, mut hi, mut ghi) = (mid, gm, mid, gm);
    let mut found = false;
    for &u in &[0.25, 0.1, 0.03, 0.01, 0.001, 1e-4] {
        for uu in [u, 1.0 - u] {
            let Some(m) = mu_at(uu) else { continue };
            let gv = g(m);
            if gv.is_nan() {
                continue;
            }
            if gv.signum() != gm.signum() || gv == 0.0 {
                if m < mid {
                    (lo, glo) = (m, gv);
                } else {
                    (hi, ghi) = (m, gv);
                }
                found = true;
            }
        }
        if found {
            break;
        }
    }
    if !found {
        return fallback_conic(curve, grid, f, eps);
    }
    // g is increasing in μ: the bracket [lo, hi] has g(lo) ≤ 0 ≤ g(hi) after ordering.
    if lo == mid && hi == mid {
        return fallback_conic(curve, grid, f, eps);
    }
    if lo == mid {
        glo = gm;
    }
    if hi == mid {
        ghi = gm;
    }
    let mu = brent_root(g, lo, hi, glo, ghi, 1e-15 * lo.abs().max(hi.abs()), 200)?;
    let arc = ConicArc::from_frame(f, mu).ok()?;
    Some(measure(curve, grid, f, arc, eps, &[]))
}

/// Where the normal method does not apply: minimise the direct distance over μ (golden section on
/// log μ between the members through the points at 1% and 99% of the piece).
fn fallback_conic(
    curve: &impl ParamCurve,
    grid: &PieceGrid,
    f: &EndFrame,
    eps: f64,
) -> Option<Trial> {
    let (t0, t1) = (grid.t0, grid.t1);
    let mu_at = |u: f64| f.mu_through(curve.eval(t0 + (t1 - t0) * u));
    let (m1, m2) = (mu_at(0.01)?, mu_at(0.99)?);
    let (a0, b0) = (m1.min(m2).ln(), m1.max(m2).ln());
    // Golden section in ln μ on a distance `h`; returns (ln μ, h).
    let golden = |h: &dyn Fn(f64) -> f64, iterations: usize| -> (f64, f64) {
        let g = golden_search(
            |lm, out: &mut f64| *out = h(lm),
            |p, q| p < q,
            a0,
            b0,
            0.0,
            iterations,
        );
        (g.x, g.value)
    };
    // First on the coarse direct distance (24 samples a side, O(24²) per μ): it is a lower
    // bound of the true distance (a sup over fewer points), so a best coarse value beyond 2ε
    // proves the trial infeasible without the O(400²) evaluations per μ.
    let coarse = |lm: f64| -> f64 {
        match ConicArc::from_frame(f, lm.exp()) {
            Ok(arc) => dense_hausdorff(curve, t0, t1, &arc, 24).unwrap_or(f64::INFINITY),
            Err(_) => f64::INFINITY,
        }
    };
    let (lm_coarse, h_coarse) = golden(&coarse, 25);
    if h_coarse > 2.0 * eps {
        let arc = ConicArc::from_frame(f, lm_coarse.exp()).ok()?;
        return Some(Trial {
            arc,
            h: h_coarse,
            extrema: None,
        });
    }
    let h = |lm: f64| -> f64 {
        match ConicArc::from_frame(f, lm.exp()) {
            Ok(arc) => arc_hausdorff(curve, t0, t1, &arc)
                .map(|r| r.distance)
                .unwrap_or(f64::INFINITY),
            Err(_) => f64::INFINITY,
        }
    };
    let (lm, _) = golden(&h, 60);
    let mu = lm.exp();
    let arc = ConicArc::from_frame(f, mu).ok()?;
    let rep = arc_hausdorff(curve, t0, t1, &arc).ok()?;
    Some(Trial {
        arc,
        h: rep.distance,
        extrema: rep.extrema,
    })
}

pub(super) fn spline_arc(t0: f64, t1: f64, tr: &Trial, kind: SplineKind) -> SplineArc {
    let arc = tr.arc;
    // (The implicit form and the Bézier do not need the turning angle.)
    let frame = arc.frame_without_turning();
    let arc_type = match kind {
        SplineKind::Parabolic => ArcType::Parabola,
        SplineKind::Conic => match arc.kind() {
            super::super::conic::ConicKind::Ellipse => ArcType::Ellipse,
            super::super::conic::ConicKind::Hyperbola => ArcType::Hyperbola,
            _ => ArcType::Parabola,
        },
    };
    SplineArc {
        arc_type,
        t0,
        t1,
        p0: arc.p0,
        p2: arc.p2,
        tangent0: arc.tangent0,
        tangent2: arc.tangent2,
        conic: arc.implicit_in(&frame).coeffs(),
        bezier: arc
            .rational_quad_in(&frame)
            .map(|q| BezierInfo { p1: q.p1, w: q.w }),
        hausdorff: tr.h,
        extrema: tr.extrema,
        arc: Some(arc),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::FastBezier;
    use glam::DVec2;

    #[test]
    fn quick_parabolic_trial_agrees_with_the_full_trial() {
        // An inflection-free cubic; sub-arcs of several lengths from several starts.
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
        let mut compared = 0;
        for &t0 in &[0.0, 0.2, 0.45] {
            let start = CurveSample::new_at_end(&c, t0, 1.0).expect("regular");
            for &len in &[0.02, 0.1, 0.3, 0.5] {
                let t1 = t0 + len;
                let full = trial(&c, t0, t1, SplineKind::Parabolic, 1.0);
                match quick_parabolic(&c, Some(&start), t1, &[0.5]) {
                    Quick::Done(Some(q)) => {
                        let f = full.expect("full trial");
                        // Relative 1e-9 above the rounding floor of d (cancellation in Q_μ(α):
                        // ~1e-16 of the coordinates, amplified on short arcs).
                        assert!(
                            (q.h - f.h).abs() <= 1e-9 * f.h + 1e-14 * 140.0,
                            "[{t0}, {t1}]: quick {} vs full {}",
                            q.h,
                            f.h
                        );
                        compared += 1;
                    }
                    Quick::Done(None) => assert!(full.is_none(), "[{t0}, {t1}]"),
                    Quick::Unknown => {}
                }
            }
        }
        assert!(compared >= 8, "{compared}");
    }
}

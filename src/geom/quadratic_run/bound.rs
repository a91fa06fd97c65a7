//! A certified upper bound on the two-sided Hausdorff distance between a target (a chain of
//! cubics, [`Target`]) and a quadratic run, cheap enough to decide every trial of the search.
//!
//! **The bound.** Let C: [0, m] → ℝ² be the target, R: [0, k] → ℝ² the run, and φ: [0, m] →
//! [0, k] any continuous map with φ(0) = 0 and φ(m) = k. Then
//!
//! δ_H(C, R) ≤ sup_τ |C(τ) − R(φ(τ))|.
//!
//! *Proof.* Every point C(τ) has the run point R(φ(τ)) within the supremum. By the intermediate
//! value theorem φ takes every value u ∈ [0, k], so every run point R(u) = R(φ(τ)) has the target
//! point C(τ) within it. ∎ (φ need not be monotone, only continuous and onto.)
//!
//! **The map.** φ is built to follow the foot points, so that C(τ) − R(φ(τ)) is nearly normal and
//! its length nearly the distance: the joint m_p of the run goes to its foot τ_p on the target
//! (φ(τ_p) = p), and between the knots — the τ_p and the target's segment boundaries — φ is the
//! cubic Hermite interpolant of the foot map s(τ) of arc p: values s from a Newton solve, slopes
//! ds/dτ = C'·q' / (|q'|² + (q − C)·q'') (implicit differentiation of (q(s) − C(τ))·q'(s) = 0).
//! Where the interpolant's tangential offset from the foot at an interval's middle is not small
//! beside the distance there (it inflates |E| by about δ²/2d), the interval is halved at that
//! foot, up to 16 pieces. Its Bernstein coefficients are clamped to [0, 1], so φ stays on the
//! arc. None of this needs to be exact: any continuous onto φ gives a valid bound, and a better
//! φ only a tighter one.
//!
//! **The supremum.** On each knot interval E(w) = C(w) − q(φ(w)) is a vector polynomial of degree 6
//! (C cubic, q quadratic, φ cubic), written exactly in Bernstein form by the product rule
//! (fg)_k = Σ_{i+j=k} C(3,i)C(3,j)/C(6,k) f_i g_j. By the convex hull property |E| ≤ max_j |e_j|
//! on the interval; intervals whose bound exceeds both the goal and (1 + ρ) times the largest
//! |E| met at a point are halved (de Casteljau) until they do not — branch and bound, with the
//! convergence of the control polygon to the curve (quadratic in the interval's length) making
//! each halving four times tighter. The result is rigorous up to rounding, which a margin of
//! 1e-12 relative to the coordinates' size covers.

use glam::DVec2;

use super::run::{QuadraticRun, quad_eval, quad_foot};
use super::target::{Target, cubic_derivs, cubic_segment};

/// Halvings of a knot interval at most (the bound is then what it is).
const MAX_DEPTH: u32 = 24;

/// Halvings of a knot interval of the map at most (16 Hermite pieces per segment piece).
const MAX_MAP_DEPTH: u32 = 4;

/// The map is refined where its tangential offset at an interval's middle exceeds this times
/// the distance there (an overestimate of about MAP_RATIO²/2 = 0.5 %).
const MAP_RATIO: f64 = 0.1;

/// An upper bound on δ_H and the largest |C(τ) − R(φ(τ))| met at a point (so the bound is
/// within `upper / attained` of the supremum it bounds).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    /// Certified: δ_H(target, run) ≤ upper.
    pub upper: f64,
    /// sup |E| ≥ attained (E = C − R∘φ at a point); not a lower bound of δ_H itself.
    pub attained: f64,
}

/// Slope of the foot map of arc q at the target point x with derivative dx (per τ), at the arc
/// parameter s; `fallback` where the formula has no positive denominator.
fn foot_slope(q: &[DVec2; 3], s: f64, x: DVec2, dx: DVec2, fallback: f64) -> f64 {
    let (y, dy) = quad_eval(q, s);
    let ddy = (q[2] - 2.0 * q[1] + q[0]) * 2.0;
    let den = dy.length_squared() + (y - x).dot(ddy);
    let v = dx.dot(dy) / den;
    if den > 0.0 && v.is_finite() {
        v
    } else {
        fallback
    }
}

const C3: [f64; 4] = [1.0, 3.0, 3.0, 1.0];
const C6: [f64; 7] = [1.0, 6.0, 15.0, 20.0, 15.0, 6.0, 1.0];

/// Bernstein coefficients (degree 6) of the product of two cubic Bernstein polynomials.
fn product(f: &[f64; 4], g: &[f64; 4]) -> [f64; 7] {
    let mut out = [0.0; 7];
    for i in 0..4 {
        for j in 0..4 {
            out[i + j] += C3[i] * C3[j] * f[i] * g[j];
        }
    }
    for k in 0..7 {
        out[k] /= C6[k];
    }
    out
}

/// The error polynomial E = C − q∘φ on one knot interval, as 7 Bernstein coefficients.
fn error_poly(c: &[DVec2; 4], q: &[DVec2; 3], f: &[f64; 4]) -> [DVec2; 7] {
    let g = [1.0 - f[0], 1.0 - f[1], 1.0 - f[2], 1.0 - f[3]];
    let gg = product(&g, &g);
    let fg = product(f, &g);
    let ff = product(f, f);
    let mut e = [DVec2::ZERO; 7];
    // C elevated to degree 6: the product with the constant 1.
    for i in 0..4 {
        for j in 0..4 {
            e[i + j] += c[i] * (C3[i] * C3[j]);
        }
    }
    for k in 0..7 {
        e[k] = e[k] / C6[k] - (q[0] * gg[k] + q[1] * (2.0 * fg[k]) + q[2] * ff[k]);
    }
    e
}

fn halves(e: &[DVec2; 7]) -> ([DVec2; 7], [DVec2; 7]) {
    let mut w = *e;
    let mut left = [DVec2::ZERO; 7];
    let mut right = [DVec2::ZERO; 7];
    left[0] = w[0];
    right[6] = w[6];
    for r in 1..7 {
        for i in 0..7 - r {
            w[i] = 0.5 * (w[i] + w[i + 1]);
        }
        left[r] = w[0];
        right[6 - r] = w[6 - r];
    }
    (left, right)
}

/// Branch and bound on one error polynomial: raises `state.upper` to a bound of its sup |E| and
/// `state.attained` to the largest |E| met; stops halving where the bound is below
/// max(goal, (1 + rel)·attained).
/// `stack`: scratch space (emptied first), kept by the caller between calls.
fn sup_bound(
    e: [DVec2; 7],
    goal: f64,
    rel: f64,
    upper: &mut f64,
    attained: &mut f64,
    stack: &mut Vec<([DVec2; 7], u32)>,
) {
    stack.clear();
    let mut next = Some((e, 0));
    while let Some((e, depth)) = next.take().or_else(|| stack.pop()) {
        let ends = e[0].length_squared().max(e[6].length_squared()).sqrt();
        if ends > *attained {
            *attained = ends;
            if goal > 0.0 && ends > goal {
                // Decided: the trial fails (sup |E| > goal); no bound is needed.
                *upper = f64::INFINITY;
                return;
            }
        }
        let hull = e
            .iter()
            .map(|p| p.length_squared())
            .fold(0.0, f64::max)
            .sqrt();
        let accept = goal.max((1.0 + rel) * *attained);
        if hull <= accept || depth >= MAX_DEPTH || !hull.is_finite() {
            if hull > *upper || hull.is_nan() {
                *upper = if hull.is_nan() { f64::INFINITY } else { hull };
            }
            continue;
        }
        let (l, r) = halves(&e);
        stack.push((r, depth + 1));
        next = Some((l, depth + 1));
    }
}

/// What a bound has found so far, and its scratch space.
struct Acc {
    upper: f64,
    attained: f64,
    scratch: Vec<([DVec2; 7], u32)>,
    stack: Vec<(f64, f64, f64, f64, u32)>,
}

/// One knot interval's cubic segment `c` (on [base, base + 1]) and the run's arc `q` there.
struct Piece<'a> {
    c: &'a [DVec2; 4],
    base: f64,
    q: &'a [DVec2; 3],
}

impl Piece<'_> {
    /// Bounds sup |E| on the target interval [t0, t1] mapped onto the arc's [f0, f1] (the map
    /// refined where it strays from the feet, see the module notes) into `acc`; `true` once the
    /// trial is decided (`acc.upper` = ∞).
    fn bound(
        &self,
        (t0, t1, f0, f1): (f64, f64, f64, f64),
        goal: f64,
        rel: f64,
        acc: &mut Acc,
    ) -> bool {
        let (c, base, q) = (self.c, self.base, self.q);
        let q = *q;
        acc.stack.clear();
        let mut next = Some((t0, t1, f0, f1, 0u32));
        while let Some((t0, t1, f0, f3, depth)) = next.take().or_else(|| acc.stack.pop()) {
            let (u0, u1) = (t0 - base, t1 - base);
            let h = u1 - u0;
            let [x0, d0, _] = cubic_derivs(c, u0);
            let [x1, d1, _] = cubic_derivs(c, u1);
            let chord = (f3 - f0) / h;
            let s0 = foot_slope(&q, f0, x0, d0, chord);
            let s1 = foot_slope(&q, f3, x1, d1, chord);
            let f = [
                f0,
                (f0 + h * s0 / 3.0).clamp(0.0, 1.0),
                (f3 - h * s1 / 3.0).clamp(0.0, 1.0),
                f3,
            ];
            let e = error_poly(&cubic_segment(c, u0, u1), &q, &f);
            let hull = e.iter().map(|p| p.length_squared()).fold(0.0, f64::max);
            if goal > 0.0 && hull <= goal * goal {
                // Within the goal on this map already (any map gives a bound): no need to
                // refine it or to halve.
                let ends = e[0].length_squared().max(e[6].length_squared()).sqrt();
                acc.attained = acc.attained.max(ends);
                acc.upper = acc.upper.max(hull.sqrt());
                continue;
            }
            if depth < MAX_MAP_DEPTH {
                // The Hermite map at the middle against the foot there: its tangential offset
                // δ inflates |E| by about δ²/(2d); refine the map where δ is not small beside
                // the distance (or a quarter of the goal).
                let um = 0.5 * (u0 + u1);
                let xm = cubic_derivs(c, um)[0];
                let guess = (0.5 * (f0 + f3) + h * (s0 - s1) / 8.0).clamp(0.0, 1.0);
                let sm = quad_foot(&q, xm, guess);
                let (ym, dym) = quad_eval(&q, sm);
                let delta = (guess - sm).abs() * dym.length();
                let d = (xm - ym).length();
                if delta > MAP_RATIO * d.max(0.25 * goal) {
                    let tm = base + um;
                    acc.stack.push((tm, t1, sm, f3, depth + 1));
                    next = Some((t0, tm, f0, sm, depth + 1));
                    continue;
                }
            }
            sup_bound(
                e,
                goal,
                rel,
                &mut acc.upper,
                &mut acc.attained,
                &mut acc.scratch,
            );
            if acc.upper.is_infinite() {
                return true;
            }
        }
        false
    }
}

/// A certified upper bound on δ_H(target, run) (see the module notes). `joint_feet[p − 1]` is the
/// target parameter of the foot of the run's joint m_p (p = 1 … k − 1): they must increase
/// strictly inside (0, m), else `None`. `goal`: intervals whose bound is below it are not refined
/// further (the trial's tolerance; 0 for the tightest bound), and once |E| exceeds a positive goal
/// at a point the answer is `upper` = ∞ (the trial is decided; `attained` says by how much);
/// `rel`: the relative slack ρ
/// between the bound and the largest |E| met at which halving stops.
pub fn hausdorff_bound(
    target: &Target,
    run: &QuadraticRun,
    joint_feet: &[f64],
    goal: f64,
    rel: f64,
) -> Option<Bound> {
    let k = run.arc_count();
    let m = target.len() as f64;
    if joint_feet.len() + 1 != k {
        return None;
    }
    let knot = |p: usize| match p {
        0 => 0.0,
        p if p == k => m,
        p => joint_feet[p - 1],
    };
    if (0..k).any(|p| knot(p + 1).partial_cmp(&knot(p)) != Some(std::cmp::Ordering::Greater)) {
        return None;
    }
    let scale = run
        .off
        .iter()
        .chain([&run.start, &run.end])
        .map(|p| p.abs().max_element())
        .fold(0.0, f64::max);
    let mut acc = Acc {
        upper: 0.0,
        attained: 0.0,
        // Allocated only where an interval needs halving or a finer map.
        scratch: Vec::new(),
        stack: Vec::new(),
    };
    for p in 0..k {
        let q = run.arc(p);
        let (a, b) = (knot(p), knot(p + 1));
        // Knot intervals: [a, b] split at the target's segment boundaries.
        let first_cut = a.floor() + 1.0;
        let inner = if first_cut < b {
            (b - first_cut).ceil() as usize
        } else {
            0
        };
        let cut = |i: usize| match i {
            0 => a,
            i if i > inner => b,
            i => first_cut + (i - 1) as f64,
        };
        for ci in 0..=inner {
            let (t0, t1) = (cut(ci), cut(ci + 1));
            let seg = target.locate(0.5 * (t0 + t1)).0;
            let f0 = if t0 == a {
                0.0
            } else {
                quad_foot(&q, target.point(t0), (t0 - a) / (b - a))
            };
            let f1 = if t1 == b {
                1.0
            } else {
                quad_foot(&q, target.point(t1), (t1 - a) / (b - a))
            };
            let c = &target.segments()[seg];
            let piece = Piece {
                c,
                base: seg as f64,
                q: &q,
            };
            if piece.bound((t0, t1, f0, f1), goal, rel, &mut acc) {
                return Some(Bound {
                    upper: acc.upper,
                    attained: acc.attained,
                });
            }
        }
    }
    Some(Bound {
        upper: acc.upper * (1.0 + 1e-12) + 1e-12 * scale,
        attained: acc.attained,
    })
}

//! One piece of the affine arc length polyline (Käferböck 4.2–4.3): the construction of x_{i+1}
//! as the first intersection of f̃ with the line det(x_i − x_{i−1}, z − x_i) = A, ψ = Σ (k_{i+1} −
//! k_i)² of the result, and the golden section search for the first edge's end t1.

// `!(x > 0.0)` and friends are deliberate here: they are also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec2;

use super::super::curve::det;
use super::super::numeric::{Golden, golden_search};
use super::replacement::Replacement;

/// What one construction of a piece gives: the vertices, their τ, and ψ.
#[derive(Clone, Default)]
pub(super) struct Built {
    pub(super) x: Vec<DVec2>,
    pub(super) tau: Vec<f64>,
    /// Vertices that could not be constructed (0 when complete).
    pub(super) missing: usize,
    /// Vertices before the last past the curve's end, on its continued last arc (counted only
    /// with [`PieceSpec::strict_end`]).
    pub(super) past_end: usize,
    pub(super) psi: f64,
}

impl Built {
    /// Lexicographic (missing, ψ): a total order without infinities.
    fn better_than(&self, other: &Built) -> bool {
        (self.missing, self.psi) < (other.missing, other.psi)
    }

    /// Lexicographic (missing, past_end, ψ): a construction whose vertices stay on the curve
    /// before any whose vertices run past its end, whatever their ψ.
    fn better_on_curve(&self, other: &Built) -> bool {
        (self.missing, self.past_end, self.psi) < (other.missing, other.past_end, other.psi)
    }
}

pub(super) struct PieceSpec {
    /// Number of edges m.
    pub(super) m: usize,
    pub(super) a: f64,
    /// Last arc index (exclusive) the construction may scan to.
    pub(super) arc_limit: usize,
    pub(super) extend: bool,
    /// k (local index) range whose differences make up ψ.
    pub(super) k_lo: usize,
    pub(super) k_hi: usize,
    /// For a piece that ends at an interior split: the split's τ, taken as the last vertex when
    /// the line construction finds no intersection before the curve turns away (at a cusp).
    pub(super) end_fallback: Option<f64>,
    /// Whether the search ranks constructions whose vertices before the last run past the curve's
    /// end below all that stay on it ([`Built::better_on_curve`]; else [`Built::better_than`],
    /// Käferböck's ψ alone).
    pub(super) strict_end: bool,
}

pub(super) fn construct(
    rep: &Replacement,
    spec: &PieceSpec,
    x0: DVec2,
    tau0: f64,
    tau1: f64,
    out: &mut Built,
) {
    out.x.clear();
    out.tau.clear();
    out.x.push(x0);
    out.tau.push(tau0);
    out.x.push(rep.eval(tau1));
    out.tau.push(tau1);
    out.missing = 0;
    out.past_end = 0;
    out.psi = 0.0;
    let end = rep.arcs() as f64;
    let mut prev_k: Option<f64> = None;
    for i in 1..spec.m {
        let v = out.x[i] - out.x[i - 1];
        match rep.next_vertex(v, out.x[i], out.tau[i], spec.a, spec.arc_limit, spec.extend) {
            Some((tau, pt)) => {
                if spec.strict_end && tau > end && i + 1 < spec.m {
                    out.past_end += 1;
                }
                out.x.push(pt);
                out.tau.push(tau);
            }
            None => match spec.end_fallback {
                Some(te) if i + 1 == spec.m && te > out.tau[i] => {
                    out.x.push(rep.eval(te));
                    out.tau.push(te);
                }
                _ => {
                    out.missing = spec.m - i;
                    return;
                }
            },
        }
        // k_{i−1} = 2 − det(v_{i−2}, v_i) / A once x_{i+1} exists (i − 1 ≥ 1).
        if i >= 2 {
            let kk = i - 1;
            let b = det(out.x[kk] - out.x[kk - 1], out.x[kk + 2] - out.x[kk + 1]);
            let k = 2.0 - b / spec.a;
            if kk >= spec.k_lo && kk <= spec.k_hi {
                if let Some(pk) = prev_k {
                    out.psi += (k - pk) * (k - pk);
                }
                prev_k = Some(k);
            }
        }
    }
    if !out.psi.is_finite() {
        out.missing = out.missing.max(1);
        out.psi = f64::MAX;
    }
}

/// The golden section search for t1 on [lo, hi] (Käferböck 4.2) by [`golden_search`], ψ ordered
/// by [`Built::better_than`]; stops when hi − lo ≤ tol (hi0 − lo0) or after `max_iter` steps.
pub(super) fn golden(
    rep: &Replacement,
    spec: &PieceSpec,
    x0: DVec2,
    tau0: f64,
    lo0: f64,
    hi0: f64,
    tol: f64,
    max_iter: usize,
) -> Golden<Built> {
    let better = if spec.strict_end {
        Built::better_on_curve
    } else {
        Built::better_than
    };
    golden_search(
        |t1, out: &mut Built| construct(rep, spec, x0, tau0, t1, out),
        better,
        lo0,
        hi0,
        tol * (hi0 - lo0),
        max_iter,
    )
}

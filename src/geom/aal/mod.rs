//! Approximation of a plane curve by affine arc length polylines (Käferböck, section 4).
//!
//! The steps, with the paper's numbering:
//!
//! 1. **Preprocessing (4.1).** The curve f is sampled at p_0..p_N (by default uniformly in affine
//!    arc length, see [`SamplingMode`]) and replaced by the piecewise parabolic curve f̃ with
//!    f̃(j) = p_j whose tangent at p_j is p_{j+1} − p_{j−1}; at the two ends and at inflections the
//!    exact tangent of f is used instead (never a linear ghost point). Arc j is the quadratic
//!    Bézier p_j, c_j, p_{j+1}, c_j the intersection of the two tangent lines, and its signed affine
//!    arc length is S_j = sign · |4 det(c_j − p_j, p_{j+1} − c_j)|^(1/3), which for tangents
//!    p_{j+1} − p_{j−1} is eq. (15): S_j³ = 4 A*_j A*_{j+1} / (A*_j + B*_j + A*_{j+1}).
//! 2. **Initialisation (4.2).** S = Σ |S_j|, A = (S/n)³, x_0 = f̃(0), and x_1 = f̃(t1) with t1
//!    where the affine arc length of f̃ from x_0 reaches S/n (exactly, not rounded to an integer:
//!    on a parabolic arc the affine arc length is linear in the arc's own parameter).
//! 3. **Construction (4.3).** x_{i+1} is the first intersection after x_i of f̃ with the line
//!    det(x_i − x_{i−1}, z − x_i) = A (a quadratic per arc). Past the end of f̃ the last arc is
//!    continued as a parabola, so the last vertex may lie slightly beyond the curve's end
//!    (reported in [`AalPiece::end_offset`]).
//! 4. **Golden section search (4.2)** for t1 minimising ψ(t1) = Σ (k_{i+1} − k_i)² on the bracket
//!    [t_start, t_start + 2 (t1 − t_start)]; the interior points are recomputed from the bracket
//!    ends every step (the paper's update (a, b, c, d) ↦ (a, a + c − b, b, c) drifts) and the
//!    search stops when the bracket is shorter than `tolerance` times its initial width.
//!    Where no t1 ends the polygon within [`AalPiece::end_offset`]'s bounds (the equal-area
//!    edges are longer than |A|^(1/3) where the affine curvature is large against them, as in
//!    the inner turns of a spiral, and ψ does not see a polygon that leaves the curve), the piece
//!    is built again: first with constructions that stay on the curve preferred in the search,
//!    then with |A|^(1/3) scaled by the affine length still to cover over the length covered;
//!    such a piece is kept only if its inner edges stay within a factor 1.5 of |A|^(1/3).
//!    Pieces that end well at once keep A = (S/n)³.
//! 5. **Inflections (4.4).** f is split at its inflections (zeros of det(f', f'') with a sign
//!    change); each inflection is a sample with its exact tangent. Piece i gets n_i − n_{i−1}
//!    edges with S̃_1 : … : S̃_k : S̃ ≈ n_1 : … : n_k : n, its own signed
//!    A_i = ±((S̃_i − S̃_{i−1}) / (n_i − n_{i−1}))³ (the sign of det(f', f'') on the piece), starts at
//!    the last vertex of the previous piece (shared vertices) and leaves the `skip` (l) curvature
//!    values nearest each inflection out of its ψ (the curve's own two ends are not skipped).
//!    Cusps (f' = 0, found by [`super::critical::cusps`]) are split points too: the tangent line
//!    is continuous there but its direction reverses. When the line construction finds no
//!    intersection for a piece's last vertex before the curve turns back (at a cusp), that
//!    vertex is the split point itself (its A then differs from the piece's; the affected k are
//!    inside the skipped l).
//!
//! Everything here is invariant under general affine maps x ↦ M x + v (det M ≠ 0): the vertices
//! map with M, k_i are unchanged, A ↦ det(M) A and κ^m ↦ |det M|^(−2/3) κ^m (real cube roots).
//!
//! Degenerate input gives a [`GeomError`], never a panic: non-finite coordinates
//! ([`GeomError::NonFinite`]), bad parameters ([`GeomError::Invalid`]), a curve that is a point,
//! straight, or too short/straight for n (or whose construction leaves the curve, as at a cusp)
//! ([`GeomError::Degenerate`]).
//!
//! Cost: the default degree-8 curve with n = 60 and the default 181 samples takes about 0.35 ms
//! of CPU time (preprocessing ~0.17 ms, ~45 golden-section constructions ~0.17 ms).
//!
//! The parts: [`sampling`] (evaluation and the affine arc length tables that place the samples,
//! 4.1), [`replacement`] (the piecewise parabolic replacement curve f̃, 4.1), [`construct`] (the
//! line construction and the golden section search for one piece, 4.2–4.3), [`pieces`] (the
//! split at inflections and cusps and the pieces' edges, 4.4).

// `!(x > 0.0)` and friends are deliberate here: they are also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod construct;
mod pieces;
mod replacement;
mod sampling;

use glam::DVec2;
use serde::Serialize;

use super::curve::ParamCurve;
use super::error::{Degenerate, GeomError, Invalid, NonFinite};

pub use pieces::affine_arc_length_polyline_split;

/// How the replacement curve's samples p_j are placed on f.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, Default)]
pub enum SamplingMode {
    /// Uniform in affine arc length on each inflection-free piece (the default). The tangent
    /// p_{j+1} − p_{j−1} is then parallel to f' up to O(h⁴) (f''' ∥ f' in affine arc length
    /// parametrisation), so far fewer samples reach the discretisation floor.
    #[default]
    AffineArcLength,
    /// Uniform in the curve's parameter (the paper's choice; needs |p| ≈ 20 n).
    Parameter,
}

/// Parameters of [`affine_arc_length_polyline`].
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct AalParams {
    /// Number of edges n of the polyline x_0..x_n (≥ 2).
    pub edges: usize,
    /// Number of samples |p| (points p_0..p_N, N = |p| − 1 parabolic arcs); `None` for
    /// [`default_samples`]. At least n + 1.
    pub samples: Option<usize>,
    /// Placement of the samples.
    pub sampling: SamplingMode,
    /// Golden section stops when the bracket is shorter than `tolerance` × its initial width.
    pub tolerance: f64,
    /// l: the number of curvature values nearest an inflection left out of ψ (Käferböck 4.4).
    pub skip: usize,
    /// Cap on golden-section iterations (the search reports `converged: false` when it hits it).
    pub max_iterations: usize,
    /// Fixed first-edge parameters, one per piece, in the replacement curve's parameter τ
    /// (as reported in [`GoldenDiagnostics::t1`]): the golden section is skipped and each piece
    /// is constructed from its value (to study ψ(t1), e.g. Käferböck Fig. 11). `None`: optimise.
    pub fixed_t1: Option<Vec<f64>>,
    /// The fewest edges a piece between inflections gets where the polyline has enough
    /// (n ≥ this × pieces; else 1). The default 1 is Käferböck 4.4's allocation as it stands
    /// (n_i as close to proportional as possible); 2 gives every piece a vertex triple of its
    /// own, so an area A_j with the piece's sign: needed where the polyline is a B-spline's
    /// control polygon (a quadratic B-spline's span j has the sign of A_{j+1}, so a one-edge
    /// piece at an inflection near an end leaves the B-spline without the sign change).
    pub min_piece_edges: usize,
}

/// Default golden-section tolerance (relative to the initial bracket): ψ is resolved to far
/// better than 1 % (its minimum has a relative width of about 1e-4 in t1).
pub const DEFAULT_TOLERANCE: f64 = 1e-9;

/// The default number of samples for n edges with the default sampling: 3 n + 1, at least 65
/// (on the degree-8 test curve, n = 60, 2 n + 1 samples already reach the discretisation floor
/// of κ^m; parameter-uniform sampling needs about 20 n).
pub fn default_samples(edges: usize) -> usize {
    (3 * edges + 1).max(65)
}

impl AalParams {
    /// Defaults for n edges: automatic sample count, affine arc length sampling, tolerance
    /// [`DEFAULT_TOLERANCE`], l = 2 (the paper's suggestion), at most 200 iterations.
    pub fn new(edges: usize) -> Self {
        Self {
            edges,
            samples: None,
            sampling: SamplingMode::AffineArcLength,
            tolerance: DEFAULT_TOLERANCE,
            skip: 2,
            max_iterations: 200,
            fixed_t1: None,
            min_piece_edges: 1,
        }
    }
}

impl Default for AalParams {
    fn default() -> Self {
        Self::new(60)
    }
}

/// Golden-section diagnostics of one piece.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GoldenDiagnostics {
    /// Iterations performed (0 when the piece has no ψ terms to optimise).
    pub iterations: usize,
    /// Constructions of the piece evaluated (including the final one).
    pub evaluations: usize,
    /// Initial bracket in the replacement curve's parameter (arc index + fraction).
    pub initial_bracket: (f64, f64),
    /// Final bracket in the replacement curve's parameter.
    pub bracket: (f64, f64),
    /// The initial value of t1 (replacement parameter) from the affine arc length.
    pub t1_initial: f64,
    /// The optimal t1 in the replacement curve's parameter.
    pub t1: f64,
    /// The parameter on the original curve of x_{first+1} = f̃(t1).
    pub t1_curve: f64,
    /// Whether the bracket reached the tolerance.
    pub converged: bool,
}

/// One affine arc length sub-polyline x_first..x_last (Käferböck 4.4; the whole polyline for an
/// inflection-free curve).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AalPiece {
    /// Index of the first vertex (shared with the previous piece).
    pub first: usize,
    /// Index of the last vertex (shared with the next piece).
    pub last: usize,
    /// The constant signed area A = det(x_i − x_{i−1}, x_{i+1} − x_i) of the piece.
    #[serde(rename = "A")]
    pub a: f64,
    /// ψ of the piece: Σ (k_{j+1} − k_j)² over `psi_range`.
    pub psi: f64,
    /// The k indices (j_lo, j_hi) whose consecutive differences make up ψ (empty when j_hi ≤ j_lo).
    pub psi_range: (usize, usize),
    /// Original-curve parameters of the piece's ends (an inflection or a curve end).
    pub span: (f64, f64),
    /// Signed affine arc length from the piece's end (inflection or curve end) to its last
    /// vertex, in units of one edge |A|^(1/3): positive past the end.
    pub end_offset: f64,
    /// Golden-section diagnostics.
    pub golden: GoldenDiagnostics,
}

/// The result of [`affine_arc_length_polyline`]. Arrays indexed by vertex i = 0..n as in the paper.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AalPolyline {
    /// x_0..x_n.
    pub vertices: Vec<DVec2>,
    /// Parameter on the original curve of each vertex: the point of f on the line through x_i in
    /// the replacement arc's axis direction (affinely invariant, transversal to the curve). A
    /// vertex on the continuation past the curve's end gets a parameter extrapolated linearly
    /// beyond the domain.
    pub params: Vec<f64>,
    /// The affine arc length sub-polylines (one per inflection-free piece).
    pub pieces: Vec<AalPiece>,
    /// k_i = 2 − B_i / A (Käferböck eq. (4)), i = 1..n−2; `None` where undefined or where
    /// x_{i−1}..x_{i+2} straddle an inflection.
    pub k: Vec<Option<f64>>,
    /// κ^m_i = k_i A^(−2/3) (eq. (7)), the affine curvature of the middle osculating conic.
    pub kappa_m: Vec<Option<f64>>,
    /// ψ = Σ of the pieces' ψ.
    pub psi: f64,
    /// Parameters the curve was split at: its inflections (and cusps, where f' = 0), sorted.
    pub splits: Vec<f64>,
    /// Number of samples |p| used.
    pub samples: usize,
    /// Total affine arc length S of the replacement curve (Σ |S_j|).
    pub affine_length: f64,
}

/// Approximates `curve` by concatenated affine arc length polylines x_0..x_n (Käferböck
/// section 4; see the module documentation for the steps and their equations). The curve is split
/// at its inflections ([`super::critical::inflections`]) and at its cusps
/// ([`super::critical::cusps`], where f' = 0: the tangent line is continuous there but the
/// direction reverses, so no single affine arc length polyline can follow it; each side becomes
/// a piece with its own A, like an inflection). See [`affine_arc_length_polyline_split`] to give
/// the split parameters yourself.
pub fn affine_arc_length_polyline<C: ParamCurve + ?Sized>(
    curve: &C,
    params: &AalParams,
) -> Result<AalPolyline, GeomError> {
    let (a, b) = curve.domain();
    check_domain(a, b)?;
    let mut splits = super::critical::inflections(&curve);
    let cusps = super::critical::cusps(&curve);
    splits.extend(&cusps);
    splits.sort_by(f64::total_cmp);
    affine_arc_length_polyline_split(curve, params, &splits).map_err(|e| match e {
        // Say which of the split points are cusps.
        GeomError::Degenerate(Degenerate::TooManyInflections {
            inflections, edges, ..
        }) if !cusps.is_empty() => {
            let (at_cusps, inflections) = inflections.into_iter().partition(|t| cusps.contains(t));
            Degenerate::TooManyInflections {
                inflections,
                cusps: at_cusps,
                edges,
            }
            .into()
        }
        // The construction follows a smooth curve; a failure on one with corners says where
        // (not where the curve or a piece is straight or a point: splitting cannot help).
        GeomError::Degenerate(d) if d.is_construction_failure() => {
            let corners = super::critical::corners(&curve);
            if corners.is_empty() {
                GeomError::Degenerate(d)
            } else {
                Degenerate::AtCorners {
                    cause: Box::new(d),
                    corners,
                }
                .into()
            }
        }
        other => other,
    })
}

fn check_domain(a: f64, b: f64) -> Result<(), GeomError> {
    if !(a.is_finite() && b.is_finite()) {
        return Err(NonFinite::Domain { a, b }.into());
    }
    if !(a < b) {
        return Err(Invalid::EmptyDomain { a, b }.into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::curve::FnCurve;

    pub(super) fn ellipse(
        a: f64,
        b: f64,
        t0: f64,
        t1: f64,
    ) -> FnCurve<impl Fn(f64, usize) -> super::super::Derivs> {
        FnCurve {
            domain: (t0, t1),
            f: move |t: f64, _o: usize| {
                let (s, c) = t.sin_cos();
                let mut d = [DVec2::ZERO; 7];
                for (k, dk) in d.iter_mut().enumerate() {
                    // d^k/dt^k (a cos t, b sin t) = (a cos(t + kπ/2), b sin(t + kπ/2)).
                    let (sk, ck) = match k % 4 {
                        0 => (s, c),
                        1 => (c, -s),
                        2 => (-s, -c),
                        _ => (-c, s),
                    };
                    *dk = DVec2::new(a * ck, b * sk);
                }
                d
            },
        }
    }

    #[test]
    fn golden_on_ellipse_gives_affinely_regular_polyline() {
        // On an ellipse (a cos t, b sin t) the affine arc length is (ab)^(1/3) θ, so
        // A = ab (θ/n)³. The affinely regular polygon x_i = f(iλ) has A = 2ab sin λ (1 − cos λ)
        // and k = 2 (1 − cos λ) (Käferböck Theorem 2's table); the optimum must be it. The
        // replacement parabolas (exact tangents here: f(t+h) − f(t−h) = 2 sin h f'(t)) deviate
        // from the ellipse by about h⁴/128 relative, h the sample step: 401 samples make that
        // 1e-10. The last vertex lies on the continued last parabola (past the end): looser.
        let (ea, eb, theta, n) = (2.0, 1.0, 4.0, 20usize);
        let e = ellipse(ea, eb, 0.0, theta);
        let mut p = AalParams::new(n);
        p.samples = Some(401);
        let res = affine_arc_length_polyline_split(&e, &p, &[]).expect("ok");
        assert!(res.pieces[0].end_offset > 0.0 && res.pieces[0].end_offset < 0.5);
        let a_want = ea * eb * (theta / n as f64).powi(3);
        // The replacement curve's affine length matches the ellipse's to O(h⁴).
        let a_got = res.pieces[0].a;
        assert!(
            (a_got - a_want).abs() < 1e-6 * a_want,
            "{a_got} vs {a_want}"
        );
        let mut lam = theta / n as f64;
        for _ in 0..50 {
            let f = 2.0 * lam.sin() * (1.0 - lam.cos()) - a_got / (ea * eb);
            let df = 2.0 * lam.cos() * (1.0 - lam.cos()) + 2.0 * lam.sin() * lam.sin();
            lam -= f / df;
        }
        let k_want = 2.0 * (1.0 - lam.cos());
        for j in 1..n - 1 {
            let kj = res.k[j].expect("k");
            let tol = if j == n - 2 { 1e-4 } else { 1e-6 };
            assert!(
                (kj - k_want).abs() < tol * k_want,
                "k_{j} = {kj} vs {k_want}"
            );
        }
        for (i, x) in res.vertices.iter().enumerate() {
            let want = DVec2::new(ea * (i as f64 * lam).cos(), eb * (i as f64 * lam).sin());
            let tol = if i == n { 1e-5 } else { 1e-8 };
            assert!((*x - want).length() < tol, "x_{i} = {x} vs {want}");
        }
    }
}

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

// `!(x > 0.0)` and friends are deliberate here: they are also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec2;
use serde::Serialize;

use super::bezier::{Bezier, de_casteljau};
use super::curve::{GeomError, ParamCurve, det};
use super::discrete::discrete_affine_curvature;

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

// ---------------------------------------------------------------------------------------------
// Curve evaluation with a fast path for Bézier pieces.

struct BezPiece {
    t0: f64,
    t1: f64,
    pts: Vec<DVec2>,
    d1: Vec<DVec2>,
    /// det(f'(u), f''(u)) in Bernstein form (parameter u of the piece), each coefficient
    /// multiplied by its binomial C(m, i) for the Bernstein–Horner evaluation.
    dd: Vec<f64>,
}

/// Σ c_i B_{i,m}(u) from `cb[i] = c_i C(m, i)` by the Bernstein–Horner scheme: for u ≤ 1/2,
/// (1 − u)^m Σ cb_i s^i with s = u / (1 − u); for u > 1/2 the mirrored sum in (1 − u)/u. All
/// weights are positive, so it is as stable as de Casteljau at O(m) cost.
fn bernstein_horner(cb: &[f64], u: f64) -> f64 {
    let m = cb.len() - 1;
    if u <= 0.5 {
        let w = 1.0 - u;
        let s = u / w;
        let mut acc = cb[m];
        for i in (0..m).rev() {
            acc = acc.mul_add(s, cb[i]);
        }
        acc * w.powi(m as i32)
    } else {
        let s = (1.0 - u) / u;
        let mut acc = cb[0];
        for &c in &cb[1..] {
            acc = acc.mul_add(s, c);
        }
        acc * u.powi(m as i32)
    }
}

enum Eval<'a, C: ParamCurve + ?Sized> {
    Generic(&'a C),
    Bez(Vec<BezPiece>),
}

impl<C: ParamCurve + ?Sized> Eval<'_, C> {
    fn piece(pieces: &[BezPiece], t: f64) -> &BezPiece {
        let i = pieces.partition_point(|p| p.t1 < t).min(pieces.len() - 1);
        &pieces[i]
    }

    fn point(&self, t: f64) -> DVec2 {
        match self {
            Eval::Generic(c) => c.derivs(t, 0)[0],
            Eval::Bez(ps) => {
                let p = Self::piece(ps, t);
                de_casteljau(&p.pts, (t - p.t0) / (p.t1 - p.t0))
            }
        }
    }

    /// f(t) and f'(t).
    fn point_deriv(&self, t: f64) -> (DVec2, DVec2) {
        match self {
            Eval::Generic(c) => {
                let d = c.derivs(t, 1);
                (d[0], d[1])
            }
            Eval::Bez(ps) => {
                let p = Self::piece(ps, t);
                let h = p.t1 - p.t0;
                let u = (t - p.t0) / h;
                (de_casteljau(&p.pts, u), de_casteljau(&p.d1, u) / h)
            }
        }
    }

    /// det(f'(t), f''(t)).
    fn det12(&self, t: f64) -> f64 {
        match self {
            Eval::Generic(c) => {
                let d = c.derivs(t, 2);
                det(d[1], d[2])
            }
            Eval::Bez(ps) => {
                let p = Self::piece(ps, t);
                let h = p.t1 - p.t0;
                bernstein_horner(&p.dd, (t - p.t0) / h) / (h * h * h)
            }
        }
    }

    /// The forward (side = +1, leaving t) or backward (side = −1, arriving at t) limit tangent
    /// direction: the first derivative that does not vanish, f^(m) · side^(m−1); "vanish" means
    /// |f^(m)| h^m ≤ 1e-12 · size with h the typical sample step in t and `size` the curve's
    /// extent. `None` if the first three derivatives vanish.
    fn tangent(curve: &C, t: f64, side: f64, h: f64, size: f64) -> Option<DVec2> {
        let d = curve.derivs(t, 3);
        let mut sgn = 1.0;
        for (m, dm) in d.iter().enumerate().take(4).skip(1) {
            let mag = dm.length() * h.powi(m as i32);
            if mag.is_finite() && mag > 1e-12 * size {
                return Some(*dm * sgn);
            }
            sgn *= side;
        }
        None
    }
}

fn bez_pieces(pieces: Vec<(Bezier, f64, f64)>) -> Vec<BezPiece> {
    pieces
        .into_iter()
        .map(|(b, t0, t1)| {
            let pts = b.points().to_vec();
            let d1 = b.derivative_points(1);
            let d2 = b.derivative_points(2);
            let dd = if d2.is_empty() {
                vec![0.0]
            } else {
                let x1: Vec<f64> = d1.iter().map(|p| p.x).collect();
                let y1: Vec<f64> = d1.iter().map(|p| p.y).collect();
                let x2: Vec<f64> = d2.iter().map(|p| p.x).collect();
                let y2: Vec<f64> = d2.iter().map(|p| p.y).collect();
                let a = super::bernstein::mul(&x1, &y2);
                let b = super::bernstein::mul(&y1, &x2);
                let m = a.len() - 1;
                a.iter()
                    .zip(&b)
                    .enumerate()
                    .map(|(i, (p, q))| (p - q) * super::bezier::binomial(m, i))
                    .collect()
            };
            BezPiece {
                t0,
                t1,
                pts,
                d1: if d1.is_empty() { vec![DVec2::ZERO] } else { d1 },
                dd,
            }
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Affine arc length tables: Gauss–Legendre panels with a Legendre interpolant of the density
// det(f', f'')^(1/3) on each panel, integrated exactly, for inverting r(t).

const GL_X: [f64; 8] = [
    -0.960_289_856_497_536_3,
    -0.796_666_477_413_626_7,
    -0.525_532_409_916_329,
    -0.183_434_642_495_649_8,
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const GL_W: [f64; 8] = [
    0.101_228_536_290_376_3,
    0.222_381_034_453_374_5,
    0.313_706_645_877_887_3,
    0.362_683_783_378_362,
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// (2k + 1)/(k + 1) and k/(k + 1) for the Legendre recurrence, k = 0..8.
const LEG_A: [f64; 8] = [
    1.0,
    1.5,
    5.0 / 3.0,
    1.75,
    1.8,
    11.0 / 6.0,
    13.0 / 7.0,
    1.875,
];
const LEG_B: [f64; 8] = [0.0, 0.5, 2.0 / 3.0, 0.75, 0.8, 5.0 / 6.0, 6.0 / 7.0, 0.875];
/// 1/(2k + 1), k = 0..8.
const LEG_INV: [f64; 8] = [
    1.0,
    1.0 / 3.0,
    0.2,
    1.0 / 7.0,
    1.0 / 9.0,
    1.0 / 11.0,
    1.0 / 13.0,
    1.0 / 15.0,
];

/// Legendre polynomials P_0..P_8 at x: (k + 1) P_{k+1} = (2k + 1) x P_k − k P_{k−1}.
fn legendre(x: f64) -> [f64; 9] {
    let mut p = [0.0; 9];
    p[0] = 1.0;
    p[1] = x;
    for k in 1..8 {
        p[k + 1] = LEG_A[k] * x * p[k] - LEG_B[k] * p[k - 1];
    }
    p
}

/// P_0..P_8 at the eight Gauss–Legendre nodes ([`legendre`] of each), computed once.
fn node_legendre() -> &'static [[f64; 9]; 8] {
    static NODES: std::sync::OnceLock<[[f64; 9]; 8]> = std::sync::OnceLock::new();
    NODES.get_or_init(|| GL_X.map(legendre))
}

#[derive(Clone, Copy)]
struct Panel {
    ta: f64,
    tb: f64,
    /// Affine arc length from the table's start to ta.
    ra: f64,
    /// Legendre coefficients of the density interpolant on [ta, tb] (x ∈ [−1, 1]).
    c: [f64; 8],
}

impl Panel {
    fn new<C: ParamCurve + ?Sized>(ev: &Eval<'_, C>, ta: f64, tb: f64) -> Self {
        let h = 0.5 * (tb - ta);
        let m = 0.5 * (ta + tb);
        let mut rho = [0.0; 8];
        for i in 0..8 {
            let v = super::numeric::cbrt(ev.det12(m + h * GL_X[i]).abs());
            rho[i] = if v.is_finite() { v } else { f64::NAN };
        }
        // c_k = (2k + 1)/2 Σ_i w_i ρ_i P_k(x_i), with P_k at the nodes computed once.
        let nodes = node_legendre();
        let mut c = [0.0; 8];
        for i in 0..8 {
            let wr = GL_W[i] * rho[i];
            for k in 0..8 {
                c[k] += wr * nodes[i][k];
            }
        }
        for (k, ck) in c.iter_mut().enumerate() {
            *ck *= (2.0 * k as f64 + 1.0) * 0.5;
        }
        Panel { ta, tb, ra: 0.0, c }
    }

    /// ∫ over the whole panel (GL quadrature = 2 c_0 · h).
    fn integral(&self) -> f64 {
        self.c[0] * (self.tb - self.ta)
    }

    /// ∫_{ta}^{ta + (x+1) h} of the interpolant, and the interpolant at x.
    fn partial(&self, x: f64) -> (f64, f64) {
        let p = legendre(x);
        let h = 0.5 * (self.tb - self.ta);
        let mut r = self.c[0] * (x + 1.0);
        let mut d = self.c[0];
        for k in 1..8 {
            r += self.c[k] * (p[k + 1] - p[k - 1]) * LEG_INV[k];
            d += self.c[k] * p[k];
        }
        (r * h, d)
    }
}

struct ArcTable {
    panels: Vec<Panel>,
    total: f64,
}

impl ArcTable {
    /// Adaptive panels on [ta, tb]. The first panels end at the curve's breaks (segment joints,
    /// where ∛|det(f', f'')| may have a kink or a jump that no polynomial panel resolves: a
    /// panel across one would be split 40 times), at least 8 of them.
    fn new<C: ParamCurve + ?Sized>(ev: &Eval<'_, C>, ta: f64, tb: f64) -> Result<Self, GeomError> {
        let mut edges: Vec<f64> = match ev {
            Eval::Bez(ps) => ps.iter().map(|p| p.t0).collect(),
            Eval::Generic(c) => c.breaks(),
        };
        let eps = 1e-12 * (tb - ta).abs();
        edges.retain(|&t| t.is_finite() && t > ta + eps && t < tb - eps);
        edges.push(ta);
        edges.push(tb);
        edges.sort_by(f64::total_cmp);
        edges.dedup();
        let per = 8usize.div_ceil(edges.len() - 1);
        let mut stack: Vec<(Panel, usize)> = Vec::new();
        for w in edges.windows(2).rev() {
            for i in (0..per).rev() {
                let a = w[0] + (w[1] - w[0]) * i as f64 / per as f64;
                let b = if i + 1 == per {
                    w[1]
                } else {
                    w[0] + (w[1] - w[0]) * (i + 1) as f64 / per as f64
                };
                stack.push((Panel::new(ev, a, b), 0));
            }
        }
        let estimate: f64 = stack.iter().map(|(p, _)| p.integral().abs()).sum();
        if !estimate.is_finite() {
            return Err(GeomError::NonFinite(
                "det(f', f'') is not finite on the curve".into(),
            ));
        }
        let tol = 1e-11 * estimate;
        let mut panels = Vec::new();
        while let Some((p, depth)) = stack.pop() {
            let tail = (p.c[6].abs() + p.c[7].abs()) * (p.tb - p.ta);
            if tail <= tol || depth >= 40 {
                panels.push(p);
            } else {
                let mid = 0.5 * (p.ta + p.tb);
                stack.push((Panel::new(ev, mid, p.tb), depth + 1));
                stack.push((Panel::new(ev, p.ta, mid), depth + 1));
            }
        }
        let mut r = 0.0;
        for p in panels.iter_mut() {
            p.ra = r;
            r += p.integral();
        }
        Ok(ArcTable { panels, total: r })
    }

    /// The parameter t where the affine arc length from the start reaches `target`.
    fn invert(&self, target: f64) -> f64 {
        let i = self
            .panels
            .partition_point(|p| p.ra + p.integral() < target)
            .min(self.panels.len() - 1);
        let p = &self.panels[i];
        let local = target - p.ra;
        let h = 0.5 * (p.tb - p.ta);
        let whole = p.integral();
        let (mut lo, mut hi) = (-1.0f64, 1.0f64);
        let mut x = if whole > 0.0 {
            (2.0 * local / whole - 1.0).clamp(-1.0, 1.0)
        } else {
            0.0
        };
        for _ in 0..60 {
            let (r, d) = p.partial(x);
            let f = r - local;
            if f > 0.0 {
                hi = x;
            } else {
                lo = x;
            }
            let step = f / (d * h);
            if f == 0.0 || step.abs() <= 1e-14 {
                x = (x - step).clamp(lo, hi);
                break;
            }
            let mut nx = x - step;
            if nx <= lo || nx >= hi || !step.is_finite() {
                nx = 0.5 * (lo + hi);
            }
            x = nx;
        }
        p.ta + (x + 1.0) * h
    }
}

// ---------------------------------------------------------------------------------------------
// The piecewise parabolic replacement curve f̃ (Käferböck 4.1).

/// The replacement curve: arc j is p_j + u e_j + u² w_j, u ∈ [0, 1] (a quadratic Bézier
/// p_j, c_j, p_{j+1}: e_j = 2 (c_j − p_j), w_j = p_j − 2 c_j + p_{j+1}).
struct Replacement {
    p: Vec<DVec2>,
    e: Vec<DVec2>,
    w: Vec<DVec2>,
    /// Original parameter of each sample.
    t: Vec<f64>,
    /// Signed affine arc length of each arc.
    s: Vec<f64>,
    /// Cumulative |S_j|: cum[j] = Σ_{i<j} |S_i|.
    cum: Vec<f64>,
}

impl Replacement {
    fn arcs(&self) -> usize {
        self.p.len() - 1
    }

    fn eval(&self, tau: f64) -> DVec2 {
        let n = self.arcs();
        let j = (tau.floor().max(0.0) as usize).min(n - 1);
        let u = tau - j as f64;
        self.p[j] + u * self.e[j] + u * u * self.w[j]
    }

    /// Cumulative affine arc length at τ (linear in u on each arc; continued past the end).
    fn length_at(&self, tau: f64) -> f64 {
        let n = self.arcs();
        let j = (tau.floor().max(0.0) as usize).min(n - 1);
        let u = tau - j as f64;
        self.cum[j] + u * self.s[j].abs()
    }

    /// τ where the cumulative affine arc length reaches `target` (clamped to [0, N]).
    fn tau_at_length(&self, target: f64) -> f64 {
        let n = self.arcs();
        let j = self
            .cum
            .partition_point(|&c| c <= target)
            .saturating_sub(1)
            .min(n - 1);
        let sj = self.s[j].abs();
        let u = if sj > 0.0 {
            ((target - self.cum[j]) / sj).clamp(0.0, 1.0)
        } else {
            0.0
        };
        j as f64 + u
    }

    /// The first τ > tau on arcs tau..arc_limit (exclusive) where det(v, f̃(τ) − x) = a; on the
    /// last arc of the curve (when `extend`) the parabola is continued past u = 1.
    fn next_vertex(
        &self,
        v: DVec2,
        x: DVec2,
        tau: f64,
        a: f64,
        arc_limit: usize,
        extend: bool,
    ) -> Option<(f64, DVec2)> {
        let n = self.arcs();
        let sigma = a.signum();
        let mut j = (tau.floor().max(0.0) as usize).min(n - 1);
        let mut u0 = tau - j as f64;
        let limit = arc_limit.min(n);
        while j < limit {
            let last = j + 1 == n;
            let c0 = sigma * (det(v, self.p[j] - x) - a);
            let c1 = sigma * det(v, self.e[j]);
            let c2 = sigma * det(v, self.w[j]);
            let umax = if last && extend { f64::INFINITY } else { 1.0 };
            // Quick rejection: negative at the arc's end and no interior maximum above zero.
            let end_val = c0 + c1 + c2;
            let may_cross = end_val >= 0.0 || umax > 1.0 || {
                c2 < 0.0 && {
                    let us = -c1 / (2.0 * c2);
                    us > u0 && us < 1.0 && c0 + us * (c1 + us * c2) >= 0.0
                }
            };
            if may_cross && let Some(u) = first_root_after(c0, c1, c2, u0, umax) {
                let pt = self.p[j] + u * self.e[j] + u * u * self.w[j];
                return Some((j as f64 + u, pt));
            }
            j += 1;
            u0 = 0.0;
        }
        None
    }
}

/// The smallest root u of c0 + c1 u + c2 u² in (u0, umax].
fn first_root_after(c0: f64, c1: f64, c2: f64, u0: f64, umax: f64) -> Option<f64> {
    let scale = c1.abs().max(c0.abs()).max(f64::MIN_POSITIVE);
    let mut best: Option<f64> = None;
    let mut consider = |r: f64| {
        if r.is_finite() && r > u0 && r <= umax && best.is_none_or(|b| r < b) {
            best = Some(r);
        }
    };
    if c2.abs() <= 1e-14 * scale {
        if c1 != 0.0 {
            consider(-c0 / c1);
        }
    } else {
        let disc = c1 * c1 - 4.0 * c2 * c0;
        if disc < 0.0 {
            return None;
        }
        let sgn = if c1 >= 0.0 { 1.0 } else { -1.0 };
        let q = -0.5 * (c1 + sgn * disc.sqrt());
        if q != 0.0 {
            consider(q / c2);
            consider(c0 / q);
        } else {
            consider(0.0);
        }
    }
    best
}

/// Tangent line directions at the samples: `out_dir[j]` leaving p_j (for arc j), `in_dir[j]`
/// arriving at p_j (for arc j − 1).
fn build_replacement(
    p: Vec<DVec2>,
    t: Vec<f64>,
    in_dir: &[DVec2],
    out_dir: &[DVec2],
) -> Replacement {
    let n = p.len() - 1;
    let mut e = Vec::with_capacity(n);
    let mut w = Vec::with_capacity(n);
    let mut s = Vec::with_capacity(n);
    for j in 0..n {
        let v = p[j + 1] - p[j];
        let d0 = out_dir[j];
        let d1 = in_dir[j + 1];
        let dd = det(d0, d1);
        // v = λ d0 + μ d1: c = p_j + λ d0 = p_{j+1} − μ d1.
        let lambda = det(v, d1) / dd;
        let mu = det(d0, v) / dd;
        let c = if lambda > 0.0 && mu > 0.0 && lambda.is_finite() && mu.is_finite() {
            p[j] + lambda * d0
        } else {
            // No convex parabola fits the tangents: a straight arc (affine length 0).
            0.5 * (p[j] + p[j + 1])
        };
        let area = det(c - p[j], p[j + 1] - c);
        s.push((4.0 * area).cbrt());
        e.push(2.0 * (c - p[j]));
        w.push(p[j] - 2.0 * c + p[j + 1]);
    }
    let mut cum = Vec::with_capacity(n + 1);
    let mut acc = 0.0;
    cum.push(0.0);
    for sj in &s {
        acc += sj.abs();
        cum.push(acc);
    }
    Replacement { p, e, w, t, s, cum }
}

// ---------------------------------------------------------------------------------------------
// Construction and golden section for one piece.

/// What one construction of a piece gives: the vertices, their τ, and ψ.
#[derive(Clone, Default)]
struct Built {
    x: Vec<DVec2>,
    tau: Vec<f64>,
    /// Vertices that could not be constructed (0 when complete).
    missing: usize,
    psi: f64,
}

impl Built {
    /// Lexicographic (missing, ψ): a total order without infinities.
    fn better_than(&self, other: &Built) -> bool {
        (self.missing, self.psi) < (other.missing, other.psi)
    }
}

struct PieceSpec {
    /// Number of edges m.
    m: usize,
    a: f64,
    /// Last arc index (exclusive) the construction may scan to.
    arc_limit: usize,
    extend: bool,
    /// k (local index) range whose differences make up ψ.
    k_lo: usize,
    k_hi: usize,
    /// For a piece that ends at an interior split: the split's τ, taken as the last vertex when
    /// the line construction finds no intersection before the curve turns away (at a cusp).
    end_fallback: Option<f64>,
}

fn construct(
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
    out.psi = 0.0;
    let mut prev_k: Option<f64> = None;
    for i in 1..spec.m {
        let v = out.x[i] - out.x[i - 1];
        match rep.next_vertex(v, out.x[i], out.tau[i], spec.a, spec.arc_limit, spec.extend) {
            Some((tau, pt)) => {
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

const INV_PHI: f64 = 0.618_033_988_749_894_8;

/// Golden section search for t1 on [lo, hi] (Käferböck 4.2) with the interior points recomputed
/// from the bracket ends each step; stops when hi − lo ≤ tol (hi0 − lo0).
fn golden(
    rep: &Replacement,
    spec: &PieceSpec,
    x0: DVec2,
    tau0: f64,
    lo0: f64,
    hi0: f64,
    tol: f64,
    max_iter: usize,
) -> (f64, Built, usize, usize, (f64, f64), bool) {
    let mut a = lo0;
    let mut d = hi0;
    let mut b = d - INV_PHI * (d - a);
    let mut c = a + INV_PHI * (d - a);
    let mut fb = Built::default();
    let mut fc = Built::default();
    construct(rep, spec, x0, tau0, b, &mut fb);
    construct(rep, spec, x0, tau0, c, &mut fc);
    let mut evals = 2;
    let mut iters = 0;
    let width0 = hi0 - lo0;
    let mut converged = false;
    while iters < max_iter {
        if d - a <= tol * width0 {
            converged = true;
            break;
        }
        iters += 1;
        if !fc.better_than(&fb) {
            // Minimum in [a, c]: c ← b, new b from the ends.
            d = c;
            c = b;
            std::mem::swap(&mut fc, &mut fb);
            b = d - INV_PHI * (d - a);
            if !(a < b && b < c) {
                b = 0.5 * (a + c);
                if !(a < b && b < c) {
                    break;
                }
            }
            construct(rep, spec, x0, tau0, b, &mut fb);
        } else {
            a = b;
            b = c;
            std::mem::swap(&mut fb, &mut fc);
            c = a + INV_PHI * (d - a);
            if !(b < c && c < d) {
                c = 0.5 * (b + d);
                if !(b < c && c < d) {
                    break;
                }
            }
            construct(rep, spec, x0, tau0, c, &mut fc);
        }
        evals += 1;
    }
    let t1 = 0.5 * (b + c);
    let mut best = Built::default();
    construct(rep, spec, x0, tau0, t1, &mut best);
    evals += 1;
    // Keep the better of the midpoint and the two interior points.
    let (t1, best) = if fb.better_than(&best) && fb.better_than(&fc) {
        (b, fb)
    } else if fc.better_than(&best) {
        (c, fc)
    } else {
        (t1, best)
    };
    (t1, best, iters, evals, (a, d), converged)
}

// ---------------------------------------------------------------------------------------------
// The public entry.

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
    splits.extend(super::critical::cusps(&curve));
    splits.sort_by(f64::total_cmp);
    affine_arc_length_polyline_split(curve, params, &splits).map_err(|e| match e {
        // The construction follows a smooth curve; a failure on one with corners says where.
        GeomError::Degenerate(m) => {
            // (Not where the curve or a piece is straight or a point: splitting cannot help.)
            let c = if m.contains("is straight") || m.contains("single point") {
                Vec::new()
            } else {
                super::critical::corners(&curve)
            };
            if c.is_empty() {
                GeomError::Degenerate(m)
            } else {
                let at: Vec<String> = c.iter().take(4).map(|t| format!("{t:.4}")).collect();
                let more = if c.len() > 4 { ", …" } else { "" };
                GeomError::Degenerate(format!(
                    "{m}; the curve has {} corner(s), at t = {}{more}, and affine arc length \
                     polylines need a curve without corners (split it there)",
                    c.len(),
                    at.join(", ")
                ))
            }
        }
        other => other,
    })
}

fn check_domain(a: f64, b: f64) -> Result<(), GeomError> {
    if !(a.is_finite() && b.is_finite()) {
        return Err(GeomError::NonFinite(format!("domain [{a}, {b}]")));
    }
    if !(a < b) {
        return Err(GeomError::Invalid(format!("empty domain [{a}, {b}]")));
    }
    Ok(())
}

/// As [`affine_arc_length_polyline`], with the inflection parameters given (sorted, strictly
/// inside the domain; others are ignored). Each gives a piece boundary, a sample with the exact
/// tangent, and a shared vertex.
pub fn affine_arc_length_polyline_split<C: ParamCurve + ?Sized>(
    curve: &C,
    params: &AalParams,
    inflections: &[f64],
) -> Result<AalPolyline, GeomError> {
    let (ta, tb) = curve.domain();
    check_domain(ta, tb)?;
    let n = params.edges;
    if n < 2 {
        return Err(GeomError::Invalid(format!(
            "need at least 2 edges, got {n}"
        )));
    }
    let samples = params.samples.unwrap_or_else(|| default_samples(n));
    if samples < n + 1 || samples < 3 {
        return Err(GeomError::Invalid(format!(
            "{samples} samples are too few for {n} edges (need at least n + 1)"
        )));
    }
    if !(params.tolerance > 0.0 && params.tolerance < 1.0) {
        return Err(GeomError::Invalid(format!(
            "golden-section tolerance must lie in (0, 1), got {}",
            params.tolerance
        )));
    }
    let mut splits: Vec<f64> = inflections
        .iter()
        .copied()
        .filter(|t| t.is_finite() && *t > ta && *t < tb)
        .collect();
    splits.sort_by(f64::total_cmp);
    // Inflections within 1e-6 of the domain's length of an end or of each other are rounding
    // artefacts (e.g. a segment cut at an inflection) and would give empty pieces.
    let eps = 1e-6 * (tb - ta);
    splits.retain(|t| *t - ta > eps && tb - *t > eps);
    splits.dedup_by(|x, y| (*x - *y).abs() <= eps);
    let bounds: Vec<f64> = std::iter::once(ta)
        .chain(splits.iter().copied())
        .chain(std::iter::once(tb))
        .collect();
    let q = bounds.len() - 1;
    if let Some(v) = &params.fixed_t1
        && v.len() != q
    {
        return Err(GeomError::Invalid(format!(
            "fixed_t1 has {} values for {q} pieces",
            v.len()
        )));
    }
    if q > n {
        return Err(GeomError::Degenerate(format!(
            "{} inflections need at least {q} edges, got {n}",
            q - 1
        )));
    }
    if samples < 3 * q + 1 {
        return Err(GeomError::Invalid(format!(
            "{samples} samples are too few for {q} inflection-free pieces"
        )));
    }

    let ev: Eval<'_, C> = match curve.bernstein_pieces() {
        Some(p) if !p.is_empty() => Eval::Bez(bez_pieces(p)),
        _ => Eval::Generic(curve),
    };

    // Sample allocation per piece: proportional to the affine (or parameter) length, ≥ 3 arcs.
    let mut tables = Vec::with_capacity(q);
    let mut weights = Vec::with_capacity(q);
    for i in 0..q {
        match params.sampling {
            SamplingMode::AffineArcLength => {
                let tab = ArcTable::new(&ev, bounds[i], bounds[i + 1])?;
                weights.push(tab.total);
                tables.push(Some(tab));
            }
            SamplingMode::Parameter => {
                weights.push(bounds[i + 1] - bounds[i]);
                tables.push(None);
            }
        }
    }
    let wsum: f64 = weights.iter().sum();
    if !wsum.is_finite() {
        return Err(GeomError::NonFinite("the curve's affine arc length".into()));
    }
    if wsum <= 0.0 {
        return Err(GeomError::Degenerate(
            "the curve is straight (det(f', f'') ≡ 0)".into(),
        ));
    }
    let arcs = allocate(samples - 1, &weights, 3);

    // Samples, with exact tangents at the ends and the inflections.
    let mut pt = Vec::with_capacity(samples);
    let mut tt = Vec::with_capacity(samples);
    let mut boundary_idx = vec![0usize];
    for i in 0..q {
        let (a, b) = (bounds[i], bounds[i + 1]);
        let m = arcs[i];
        if i == 0 {
            tt.push(a);
        }
        for k in 1..=m {
            let t = if k == m {
                b
            } else {
                // A straight piece (affine arc length 0, e.g. a cubic written as a line with
                // its handles on its ends) has nothing to invert: uniform in the parameter.
                match &tables[i] {
                    Some(tab) if tab.total > 0.0 => tab.invert(tab.total * k as f64 / m as f64),
                    _ => a + (b - a) * k as f64 / m as f64,
                }
            };
            tt.push(t);
        }
        boundary_idx.push(tt.len() - 1);
    }
    for &t in &tt {
        let p = ev.point(t);
        if !p.is_finite() {
            return Err(GeomError::NonFinite(format!("f({t}) = ({}, {})", p.x, p.y)));
        }
        pt.push(p);
    }
    let ns = pt.len();
    let mut in_dir = vec![DVec2::ZERO; ns];
    let mut out_dir = vec![DVec2::ZERO; ns];
    for j in 1..ns - 1 {
        in_dir[j] = pt[j + 1] - pt[j - 1];
        out_dir[j] = in_dir[j];
    }
    let tscale = (tb - ta) / (ns - 1) as f64;
    let (lo, hi) = pt
        .iter()
        .fold((pt[0], pt[0]), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let size = (hi - lo).length();
    let quad_start = 4.0 * pt[1] - 3.0 * pt[0] - pt[2];
    let quad_end = 3.0 * pt[ns - 1] - 4.0 * pt[ns - 2] + pt[ns - 3];
    out_dir[0] = Eval::tangent(curve, ta, 1.0, tscale, size).unwrap_or(quad_start);
    in_dir[ns - 1] = Eval::tangent(curve, tb, -1.0, tscale, size).unwrap_or(quad_end);
    for &j in &boundary_idx[1..q] {
        let t = tt[j];
        let fwd = Eval::tangent(curve, t, 1.0, tscale, size).unwrap_or(in_dir[j]);
        let bwd = Eval::tangent(curve, t, -1.0, tscale, size).unwrap_or(in_dir[j]);
        out_dir[j] = fwd;
        in_dir[j] = bwd;
    }
    if in_dir.iter().chain(&out_dir).any(|d| !d.is_finite()) {
        return Err(GeomError::NonFinite("a tangent of the curve".into()));
    }
    let rep = build_replacement(pt, tt, &in_dir, &out_dir);

    // Degeneracy: a point, or straight to rounding.
    let chord: f64 = rep.p.windows(2).map(|w| (w[1] - w[0]).length()).sum();
    let s_total = rep.cum[rep.arcs()];
    if !(chord > 0.0) {
        return Err(GeomError::Degenerate("the curve is a single point".into()));
    }
    if !(s_total.powi(3) > 1e-12 * chord * chord) {
        return Err(GeomError::Degenerate(format!(
            "the curve is straight: affine arc length {s_total:e} for Euclidean length {chord:e}"
        )));
    }

    // Piece lengths S̃ and edge allocation n_i (Käferböck 4.4, step 2).
    let piece_len: Vec<f64> = (0..q)
        .map(|i| rep.cum[boundary_idx[i + 1]] - rep.cum[boundary_idx[i]])
        .collect();
    let piece_sign: Vec<f64> = (0..q)
        .map(|i| {
            let s: f64 = rep.s[boundary_idx[i]..boundary_idx[i + 1]].iter().sum();
            if s < 0.0 { -1.0 } else { 1.0 }
        })
        .collect();
    if let Some(i) = piece_len.iter().position(|&l| !(l > 0.0)) {
        return Err(GeomError::Degenerate(format!(
            "piece {i} of the curve (between inflections) is straight"
        )));
    }
    let mut nb = vec![0usize];
    let mut acc = 0.0;
    for i in 0..q {
        acc += piece_len[i];
        let ideal = if i + 1 == q {
            n
        } else {
            (n as f64 * acc / s_total).round() as usize
        };
        let lo = nb[i] + 1;
        let hi = n - (q - 1 - i);
        nb.push(ideal.clamp(lo, hi));
    }

    // Construct the pieces one after the other.
    let mut vertices: Vec<DVec2> = vec![rep.p[0]];
    let mut taus: Vec<f64> = vec![0.0];
    let mut pieces = Vec::with_capacity(q);
    let n_arcs = rep.arcs();
    for i in 0..q {
        let m = nb[i + 1] - nb[i];
        let edge = piece_len[i] / m as f64;
        let a_piece = piece_sign[i] * edge.powi(3);
        let x0 = *vertices.last().unwrap_or(&rep.p[0]);
        let tau0 = *taus.last().unwrap_or(&0.0);
        let end_arc = boundary_idx[i + 1];
        let last_piece = i + 1 == q;
        let lookahead = (4 * n_arcs.div_ceil(n)).max(8);
        let skip_start = if i > 0 { params.skip } else { 0 };
        let skip_end = if last_piece { 0 } else { params.skip };
        // k_j (local) exist for j = 1..m−2.
        let (mut k_lo, mut k_hi) = (
            1 + skip_start,
            (m as isize - 2 - skip_end as isize).max(0) as usize,
        );
        if k_hi <= k_lo && m >= 4 {
            k_lo = 1;
            k_hi = m - 2;
        }
        let spec = PieceSpec {
            m,
            a: a_piece,
            arc_limit: if last_piece {
                n_arcs
            } else {
                (end_arc + lookahead).min(n_arcs)
            },
            extend: true,
            k_lo,
            k_hi,
            end_fallback: if last_piece {
                None
            } else {
                Some(end_arc as f64)
            },
        };
        let t1_init = rep
            .tau_at_length(rep.length_at(tau0) + edge)
            .max(tau0 + 1e-9 * edge.max(1e-300))
            .min(n_arcs as f64);
        let (t1, built, iterations, evaluations, bracket, converged, initial_bracket);
        let fixed = params.fixed_t1.as_ref().and_then(|v| v.get(i).copied());
        if let Some(ft) = fixed {
            if !(ft.is_finite() && ft > tau0 && ft <= n_arcs as f64) {
                return Err(GeomError::Invalid(format!(
                    "fixed t1 = {ft} of piece {i} must lie in ({tau0}, {n_arcs}]"
                )));
            }
            let mut bb = Built::default();
            construct(&rep, &spec, x0, tau0, ft, &mut bb);
            t1 = ft;
            built = bb;
            iterations = 0;
            evaluations = 1;
            bracket = (ft, ft);
            initial_bracket = bracket;
            converged = true;
        } else if m == 1 {
            let tau_end = end_arc as f64;
            let bb = Built {
                x: vec![x0, rep.p[end_arc]],
                tau: vec![tau0, tau_end],
                ..Default::default()
            };
            t1 = tau_end;
            built = bb;
            iterations = 0;
            evaluations = 0;
            bracket = (tau_end, tau_end);
            initial_bracket = bracket;
            converged = true;
        } else if k_hi <= k_lo {
            let mut bb = Built::default();
            construct(&rep, &spec, x0, tau0, t1_init, &mut bb);
            t1 = t1_init;
            built = bb;
            iterations = 0;
            evaluations = 1;
            bracket = (t1_init, t1_init);
            initial_bracket = bracket;
            converged = true;
        } else {
            let hi = (tau0 + 2.0 * (t1_init - tau0)).min(n_arcs as f64);
            initial_bracket = (tau0, hi);
            let r = golden(
                &rep,
                &spec,
                x0,
                tau0,
                tau0,
                hi,
                params.tolerance,
                params.max_iterations,
            );
            t1 = r.0;
            built = r.1;
            iterations = r.2;
            evaluations = r.3;
            bracket = r.4;
            converged = r.5;
        }
        if built.missing > 0 {
            return Err(GeomError::Degenerate(format!(
                "piece {i}: the construction with A = {a_piece:e} leaves the curve after {} of {m} \
                 edges (curve too short or too curved for n = {n}, or a cusp)",
                m - built.missing
            )));
        }
        // All vertices but the piece's last must lie on the curve itself.
        let tau_last = *built.tau.last().unwrap_or(&tau0);
        if let Some(&bad) = built.tau[..built.tau.len() - 1]
            .iter()
            .find(|&&t| t > n_arcs as f64)
        {
            return Err(GeomError::Degenerate(format!(
                "piece {i}: vertices run past the curve's end (τ = {bad}), the curve is too short or \
                 irregular for n = {n} (a cusp, or a straight stretch, where the affine arc length \
                 is 0: an equal-area polygon cannot follow a line)"
            )));
        }
        let end_offset = (rep.length_at(tau_last) - rep.cum[end_arc]) / edge;
        if end_offset.abs() > 2.0 {
            return Err(GeomError::Degenerate(format!(
                "piece {i}: the last vertex misses the piece's end by {end_offset:.3} edges \
                 (curve too irregular for n = {n}, or a cusp)"
            )));
        }
        vertices.extend_from_slice(&built.x[1..]);
        taus.extend_from_slice(&built.tau[1..]);
        pieces.push(AalPiece {
            first: nb[i],
            last: nb[i + 1],
            a: a_piece,
            psi: 0.0,
            psi_range: (nb[i] + k_lo, nb[i] + k_hi),
            span: (bounds[i], bounds[i + 1]),
            end_offset,
            golden: GoldenDiagnostics {
                iterations,
                evaluations,
                initial_bracket,
                bracket,
                t1_initial: t1_init,
                t1,
                t1_curve: curve_param(&rep, &ev, t1),
                converged,
            },
        });
    }

    // Output: parameters, k (discrete.rs), κ^m, ψ.
    let params_out: Vec<f64> = taus
        .iter()
        .map(|&tau| curve_param(&rep, &ev, tau))
        .collect();
    let k_all = discrete_affine_curvature(&vertices);
    let mut k = vec![None; n + 1];
    let mut kappa_m = vec![None; n + 1];
    for pc in &pieces {
        let scale = pc.a.cbrt().powi(-2);
        for j in pc.first + 1..(pc.last.saturating_sub(1)) {
            if j + 2 <= pc.last {
                k[j] = k_all[j];
                kappa_m[j] = k_all[j].map(|kj| kj * scale);
            }
        }
    }
    let mut psi = 0.0;
    for pc in pieces.iter_mut() {
        let (lo, hi) = pc.psi_range;
        let mut s = 0.0;
        for j in lo..hi {
            if let (Some(a), Some(b)) = (k[j], k[j + 1]) {
                s += (b - a) * (b - a);
            }
        }
        pc.psi = s;
        psi += s;
    }
    if vertices.iter().any(|v| !v.is_finite()) || !psi.is_finite() {
        return Err(GeomError::NonFinite("the constructed polyline".into()));
    }
    Ok(AalPolyline {
        vertices,
        params: params_out,
        pieces,
        k,
        kappa_m,
        psi,
        splits,
        samples: ns,
        affine_length: s_total,
    })
}

/// Splits `total` items over weights, each at least `min` (largest remainders).
fn allocate(total: usize, weights: &[f64], min: usize) -> Vec<usize> {
    let q = weights.len();
    let free = total - min * q;
    let wsum: f64 = weights.iter().sum();
    let ideal: Vec<f64> = weights.iter().map(|w| free as f64 * w / wsum).collect();
    let mut out: Vec<usize> = ideal.iter().map(|x| x.floor() as usize).collect();
    let mut rest = free - out.iter().sum::<usize>();
    let mut order: Vec<usize> = (0..q).collect();
    order.sort_by(|&a, &b| (ideal[b] - ideal[b].floor()).total_cmp(&(ideal[a] - ideal[a].floor())));
    for &i in &order {
        if rest == 0 {
            break;
        }
        out[i] += 1;
        rest -= 1;
    }
    out.iter().map(|x| x + min).collect()
}

/// The parameter on the original curve of f̃(τ): the point of f on the line through f̃(τ) along
/// the arc's axis w_j (Newton from the linear interpolation of the end parameters). Past the end
/// of f̃: linear extrapolation.
fn curve_param<C: ParamCurve + ?Sized>(rep: &Replacement, ev: &Eval<'_, C>, tau: f64) -> f64 {
    let n = rep.arcs();
    let j = (tau.floor().max(0.0) as usize).min(n - 1);
    let u = tau - j as f64;
    let (t0, t1) = (rep.t[j], rep.t[j + 1]);
    let guess = t0 + u * (t1 - t0);
    if !(0.0..=1.0).contains(&u) {
        return guess;
    }
    if u == 0.0 || u == 1.0 {
        return if u == 0.0 { t0 } else { t1 };
    }
    let x = rep.eval(tau);
    let axis = rep.w[j];
    if axis.length_squared() == 0.0 {
        return guess;
    }
    let mut t = guess;
    for _ in 0..8 {
        let (f, d) = ev.point_deriv(t);
        let g = det(f - x, axis);
        let dg = det(d, axis);
        if dg == 0.0 || !dg.is_finite() {
            return guess;
        }
        let nt = t - g / dg;
        if !(nt >= t0 - (t1 - t0) && nt <= t1 + (t1 - t0)) {
            return guess;
        }
        let done = (nt - t).abs() <= 1e-13 * (t1 - t0).abs();
        t = nt;
        if done {
            break;
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::curve::FnCurve;

    fn ellipse(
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
    fn eq15_matches_parabola_construction() {
        // Interior arcs with tangents p_{j+1} − p_{j−1}: S_j³ = 4 A*_j A*_{j+1}/(A*_j + B*_j + A*_{j+1}).
        let e = ellipse(2.0, 1.0, 0.0, 2.0);
        let ev: Eval<'_, _> = Eval::Generic(&e);
        let tt: Vec<f64> = (0..=20)
            .map(|j| 0.1 * j as f64 + 0.01 * (j as f64).sin())
            .collect();
        let p: Vec<DVec2> = tt.iter().map(|&t| ev.point(t)).collect();
        let mut dir = vec![DVec2::ZERO; p.len()];
        for j in 1..p.len() - 1 {
            dir[j] = p[j + 1] - p[j - 1];
        }
        dir[0] = e.derivs(0.0, 1)[1];
        dir[20] = e.derivs(2.0, 1)[1];
        let rep = build_replacement(p.clone(), tt, &dir, &dir);
        for j in 1..18 {
            let a_j = det(p[j] - p[j - 1], p[j + 1] - p[j]);
            let a_j1 = det(p[j + 1] - p[j], p[j + 2] - p[j + 1]);
            let b_j = det(p[j] - p[j - 1], p[j + 2] - p[j + 1]);
            let s15 = (4.0 * a_j * a_j1 / (a_j + b_j + a_j1)).cbrt();
            assert!(
                (rep.s[j] - s15).abs() < 1e-12 * s15,
                "arc {j}: {} vs {s15}",
                rep.s[j]
            );
        }
    }

    #[test]
    fn bernstein_horner_matches_de_casteljau() {
        let c: Vec<f64> = (0..14)
            .map(|i| ((i * 7 % 5) as f64 - 2.0) * (1.0 + 0.1 * i as f64))
            .collect();
        let m = c.len() - 1;
        let cb: Vec<f64> = c
            .iter()
            .enumerate()
            .map(|(i, x)| x * crate::geom::bezier::binomial(m, i))
            .collect();
        let scale = c.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for k in 0..=100 {
            let u = k as f64 / 100.0;
            let want = crate::geom::bernstein::eval(&c, u);
            assert!(
                (bernstein_horner(&cb, u) - want).abs() < 1e-13 * scale,
                "{u}"
            );
        }
    }

    /// A G1 path of three parabolic arcs with curvature jumps at the joints (t = 1, 2: inside
    /// 8 uniform panels of [0, 3]): the panels start at the joints, so the table stays small, and its total is the closed form Σ ∛det(f', f'')
    /// (constant on a parabola: for the quadratic P0 P1 P2 it is 4 [P1 − P0, P2 − P1]).
    #[test]
    fn arc_table_panels_start_at_the_joints() {
        let v = DVec2::new;
        let q1 = [v(0.0, 0.0), v(1.0, 0.0), v(2.0, 1.0)];
        let q2 = [v(2.0, 1.0), v(4.0, 3.0), v(4.0, 7.0)];
        let q3 = [v(4.0, 7.0), v(4.0, 11.0), v(1.0, 12.0)];
        let path = crate::geom::path::Path::from_beziers(
            [q1, q2, q3]
                .iter()
                .map(|q| Bezier::new(q.to_vec()).expect("quadratic"))
                .collect(),
            false,
        )
        .expect("path");
        let want: f64 = [q1, q2, q3]
            .iter()
            .map(|q| (4.0 * det(q[1] - q[0], q[2] - q[1])).cbrt())
            .sum();
        let pieces = path.bernstein_pieces().expect("pieces");
        let ev: Eval<'_, crate::geom::path::Path> = Eval::Bez(bez_pieces(pieces));
        let tab = ArcTable::new(&ev, 0.0, 3.0).expect("table");
        assert!(
            (tab.total - want).abs() < 1e-13 * want,
            "{} vs {want}",
            tab.total
        );
        assert!(tab.panels.len() <= 16, "{} panels", tab.panels.len());
    }

    #[test]
    fn arc_table_of_ellipse_is_linear() {
        // det(f', f'') = ab: affine arc length (ab)^(1/3) (t − t0); inversion must be exact.
        let e = ellipse(3.0, 0.5, 0.2, 5.0);
        let ev: Eval<'_, _> = Eval::Generic(&e);
        let tab = ArcTable::new(&ev, 0.2, 5.0).expect("table");
        let rate = 1.5f64.cbrt();
        assert!((tab.total - rate * 4.8).abs() < 1e-13);
        for k in 1..10 {
            let t = tab.invert(tab.total * k as f64 / 10.0);
            assert!((t - (0.2 + 0.48 * k as f64)).abs() < 1e-12, "{t}");
        }
    }

    #[test]
    fn arc_table_of_cubic_with_endpoint_inflection() {
        // f = (t, t³) on [0, 1]: det = 6 t, r(t) = 6^(1/3) · (3/4) t^(4/3).
        let c = Bezier::new(vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0 / 3.0, 0.0),
            DVec2::new(2.0 / 3.0, 0.0),
            DVec2::new(1.0, 1.0),
        ])
        .expect("valid");
        let ev: Eval<'_, Bezier> = Eval::Bez(bez_pieces(c.bernstein_pieces().expect("pieces")));
        let tab = ArcTable::new(&ev, 0.0, 1.0).expect("table");
        let r = |t: f64| 6f64.cbrt() * 0.75 * t.powf(4.0 / 3.0);
        assert!(
            (tab.total - r(1.0)).abs() < 1e-11,
            "{} vs {}",
            tab.total,
            r(1.0)
        );
        for k in 1..10 {
            let t = tab.invert(r(1.0) * k as f64 / 10.0);
            let want = (k as f64 / 10.0).powf(0.75);
            assert!((t - want).abs() < 1e-9, "{t} vs {want}");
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

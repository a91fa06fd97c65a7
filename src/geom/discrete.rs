//! Discrete affine geometry of polylines (Käferböck, sections 2 and 3): affine polyline
//! coordinates, discrete affine curvature, normals and evolute; the inner, outer and middle
//! osculating conics with their affine curvatures (eq. (7)); Chaikin subdivision, Lane–Riesenfeld
//! refinement in R^n (Theorem 5) and the discrete affine lengths L_n (eqs. (3), (8)).
//!
//! Indexing follows the paper: for a polyline x_0..x_N, `A[i]` and `k[i]` are indexed by the
//! vertex i they belong to; entries where the quantity is undefined are `None`.

use glam::{DAffine2, DVec2};

use super::conic::{Conic, ConicKind, veronese_row};
use super::curve::det;
use super::error::{Degenerate, GeomError, Invalid, NonFinite};

/// Affine polyline coordinates (Käferböck eq. (1)): A_i = det(v_{i−1}, v_i) for i = 1..N−1 and
/// B_i = det(v_{i−1}, v_{i+1}) for i = 1..N−2, with v_i = x_{i+1} − x_i.
/// Returned as vectors of length N+1 (`None` where undefined: A_0, A_N, B_0, B_{N−1}, B_N).
pub fn affine_polyline_coords(x: &[DVec2]) -> (Vec<Option<f64>>, Vec<Option<f64>>) {
    let n = x.len();
    let mut a = vec![None; n];
    let mut b = vec![None; n];
    if n < 3 {
        return (a, b);
    }
    let v: Vec<DVec2> = x.windows(2).map(|w| w[1] - w[0]).collect();
    for i in 1..n - 1 {
        a[i] = Some(det(v[i - 1], v[i]));
        if i + 1 < v.len() {
            b[i] = Some(det(v[i - 1], v[i + 1]));
        }
    }
    (a, b)
}

/// Discrete affine curvature (Käferböck eq. (4)) of the quadruple x_{i−1}..x_{i+2} of an affine
/// arc length polyline with constant A: k_i = 2 − B_i / A, for i = 1..N−2 (`None` elsewhere).
/// For a polyline that is not exactly equal-area, A is taken as the mean of A_i and A_{i+1}
/// (the definition via δ³x_{i−1} + k_i δx_i = 0 then holds only approximately).
pub fn discrete_affine_curvature(x: &[DVec2]) -> Vec<Option<f64>> {
    let (a, b) = affine_polyline_coords(x);
    let n = x.len();
    let mut k = vec![None; n];
    for i in 1..n.saturating_sub(2) {
        if let (Some(ai), Some(ai1), Some(bi)) = (a[i], a[i + 1], b[i]) {
            let am = 0.5 * (ai + ai1);
            if am != 0.0 {
                k[i] = Some(2.0 - bi / am);
            }
        }
    }
    k
}

/// Discrete affine normals n_i = x_{i−1} − 2 x_i + x_{i+1} (Käferböck section 2.3), i = 1..N−1.
pub fn discrete_affine_normals(x: &[DVec2]) -> Vec<Option<DVec2>> {
    let n = x.len();
    let mut out = vec![None; n];
    for i in 1..n.saturating_sub(1) {
        out[i] = Some(x[i - 1] - 2.0 * x[i] + x[i + 1]);
    }
    out
}

/// The discrete affine evolute (Käferböck eq. (5)): ξ_i = x_i + n_i / k_i, the intersection of
/// the consecutive affine normal lines at x_i and x_{i+1}; i = 1..N−2. `None` where k_i = 0 (the
/// evolute point is ideal) or undefined.
pub fn affine_evolute(x: &[DVec2]) -> Vec<Option<DVec2>> {
    let k = discrete_affine_curvature(x);
    let nrm = discrete_affine_normals(x);
    (0..x.len())
        .map(|i| match (k[i], nrm[i]) {
            (Some(ki), Some(ni)) if ki != 0.0 => Some(x[i] + ni / ki),
            _ => None,
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Osculating conics of an affine arc length quadruple (Käferböck section 2.4, Theorem 2).
// ---------------------------------------------------------------------------------------------

/// Which of the three discrete osculating conics of Käferböck's Theorem 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OsculatingConic {
    /// Centre ξ_i, tangent to the three edges x_{i−1}x_i, x_i x_{i+1}, x_{i+1}x_{i+2}.
    Inner,
    /// Centre ξ_i, through the four vertices x_{i−1}, …, x_{i+2}.
    Outer,
    /// Centre ξ_i, the geometric mean of the inner and the outer conic.
    Middle,
}

/// The (constant) affine curvatures κ^o, κ^i, κ^m of the three osculating conics (Käferböck
/// eq. (7)).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OsculatingCurvatures {
    /// κ^o_i = A^(−2/3) k_i (1 − k_i/4)^(1/3).
    pub outer: f64,
    /// κ^i_i = A^(−2/3) k_i (1 − k_i/4)^(−1/3).
    pub inner: f64,
    /// κ^m_i = A^(−2/3) k_i.
    pub middle: f64,
}

impl OsculatingCurvatures {
    /// The curvature of the chosen conic.
    pub fn get(&self, which: OsculatingConic) -> f64 {
        match which {
            OsculatingConic::Inner => self.inner,
            OsculatingConic::Outer => self.outer,
            OsculatingConic::Middle => self.middle,
        }
    }
}

/// The affine curvatures of the outer, inner and middle osculating conics of an affine arc length
/// quadruple with area A and discrete curvature k (Käferböck eq. (7)):
///
/// κ^o = A^(−2/3) k (1 − k/4)^(1/3),  κ^i = A^(−2/3) k (1 − k/4)^(−1/3),  κ^m = A^(−2/3) k,
///
/// with real cube roots, so that A < 0 (the mirror image; both k and the conics' curvatures are
/// invariant under reflections) gives the same values as |A|.
///
/// Errors: non-finite input ([`GeomError::NonFinite`]), A = 0 or k ≥ 4 ([`GeomError::Degenerate`]:
/// for k ≥ 4 the quadruple has no osculating conic with centre ξ_i).
pub fn osculating_curvatures(a: f64, k: f64) -> Result<OsculatingCurvatures, GeomError> {
    if !a.is_finite() {
        return Err(NonFinite::Value {
            name: "A",
            value: a,
        }
        .into());
    }
    if !k.is_finite() {
        return Err(NonFinite::Value {
            name: "k",
            value: k,
        }
        .into());
    }
    if a == 0.0 {
        return Err(Degenerate::ZeroArea.into());
    }
    if k >= 4.0 {
        return Err(Degenerate::NoOsculatingConic { k }.into());
    }
    let ca = a.cbrt();
    let middle = k / (ca * ca);
    let q = (1.0 - 0.25 * k).cbrt();
    Ok(OsculatingCurvatures {
        outer: middle * q,
        inner: middle / q,
        middle,
    })
}

/// k where osculating conics exist: finite and below 4 (Käferböck eq. (7)).
fn check_k(k: f64) -> Result<(), GeomError> {
    if !k.is_finite() {
        return Err(NonFinite::Value {
            name: "curvature k",
            value: k,
        }
        .into());
    }
    if k >= 4.0 {
        return Err(Degenerate::NoOsculatingConic { k }.into());
    }
    Ok(())
}

/// The type of the inner and outer (and middle) osculating conics by the sign of k (Käferböck
/// eq. (6)): hyperbola for k < 0, parabola for k = 0 (|k| ≤ `zero_tol`), ellipse for 0 < k < 4.
/// Errors: non-finite k, or k ≥ 4 (no osculating conic).
pub fn osculating_conic_kind(k: f64, zero_tol: f64) -> Result<ConicKind, GeomError> {
    check_k(k)?;
    Ok(if k.abs() <= zero_tol {
        ConicKind::Parabola
    } else if k < 0.0 {
        ConicKind::Hyperbola
    } else {
        ConicKind::Ellipse
    })
}

/// The discrete affine invariants of one affine arc length quadruple x_{i−1}, …, x_{i+2}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AalQuadruple {
    /// A = (A_i + A_{i+1}) / 2 (equal for an exact affine arc length polyline).
    pub a: f64,
    /// k_i = 2 − B_i / A (Käferböck eq. (4)).
    pub k: f64,
    /// The discrete affine evolute point ξ_i (eq. (5), the mean of its two expressions);
    /// `None` for k = 0, where it is the ideal point of the direction `normal`.
    pub centre: Option<DVec2>,
    /// (n_i + n_{i+1}) / 2, the mean discrete affine normal (parallel to the axis when k = 0).
    pub normal: DVec2,
}

/// Checks and measures an affine arc length quadruple `[x_{i−1}, x_i, x_{i+1}, x_{i+2}]`.
///
/// `aal_tol` is the allowed relative difference |A_i − A_{i+1}| / max(|A_i|, |A_{i+1}|) (use
/// e.g. 1e-9 for polylines built exactly by eq. (4)).
///
/// Errors: non-finite coordinates ([`GeomError::NonFinite`]); coincident consecutive vertices or
/// A_i = 0 / A_{i+1} = 0 (three collinear vertices, relative to the edge lengths) or k ≥ 4
/// ([`GeomError::Degenerate`]); A_i and A_{i+1} of different signs or further apart than
/// `aal_tol`, or a negative or NaN `aal_tol` ([`GeomError::Invalid`]).
pub fn aal_quadruple(quad: &[DVec2; 4], aal_tol: f64) -> Result<AalQuadruple, GeomError> {
    if aal_tol.is_nan() || aal_tol < 0.0 {
        return Err(Invalid::Tolerance {
            name: "affine arc length tolerance",
            allowed: "≥ 0",
            value: aal_tol,
        }
        .into());
    }
    if let Some(index) = quad.iter().position(|p| !p.is_finite()) {
        return Err(NonFinite::QuadrupleVertex {
            index,
            point: quad[index],
        }
        .into());
    }
    let v = [quad[1] - quad[0], quad[2] - quad[1], quad[3] - quad[2]];
    if v.contains(&DVec2::ZERO) {
        return Err(Degenerate::CoincidentVertices.into());
    }
    let a1 = det(v[0], v[1]);
    let a2 = det(v[1], v[2]);
    const COLLINEAR: f64 = 1e-13;
    if a1.abs() <= COLLINEAR * v[0].length() * v[1].length()
        || a2.abs() <= COLLINEAR * v[1].length() * v[2].length()
    {
        return Err(Degenerate::CollinearVertices.into());
    }
    if a1.signum() != a2.signum() || (a1 - a2).abs() > aal_tol * a1.abs().max(a2.abs()) {
        return Err(Invalid::NotAalQuadruple { a1, a2 }.into());
    }
    let a = 0.5 * (a1 + a2);
    let k = 2.0 - det(v[0], v[2]) / a;
    check_k(k)?;
    let n1 = v[1] - v[0];
    let n2 = v[2] - v[1];
    let normal = 0.5 * (n1 + n2);
    let centre = (k != 0.0).then(|| 0.5 * (quad[1] + quad[2]) + normal / k);
    Ok(AalQuadruple {
        a,
        k,
        centre,
        normal,
    })
}

/// The three osculating conics of one quadruple, with the quadruple's invariants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OsculatingConics {
    /// A, k_i, ξ_i of the quadruple.
    pub quad: AalQuadruple,
    /// Centre ξ_i, through the four vertices.
    pub outer: Conic,
    /// Centre ξ_i, tangent to the three edges (at their midpoints).
    pub inner: Conic,
    /// Centre ξ_i, the geometric mean of inner and outer.
    pub middle: Conic,
}

impl OsculatingConics {
    /// The chosen conic.
    pub fn get(&self, which: OsculatingConic) -> Conic {
        match which {
            OsculatingConic::Inner => self.inner,
            OsculatingConic::Outer => self.outer,
            OsculatingConic::Middle => self.middle,
        }
    }

    /// Their affine curvatures by Käferböck eq. (7) (from A and k, not from the conics).
    pub fn curvatures(&self) -> Result<OsculatingCurvatures, GeomError> {
        osculating_curvatures(self.quad.a, self.quad.k)
    }
}

/// The inner, outer and middle osculating conics of the affine arc length quadruple
/// `quad = [x_{i−1}, x_i, x_{i+1}, x_{i+2}]` (Käferböck section 2.4, Theorem 2), as implicit
/// conics.
///
/// Each conic is the null vector (least squares, Householder QR with column pivoting, in a frame
/// centred at the midpoint of x_i x_{i+1} and scaled to the quadruple's size) of linear conditions
/// on its six coefficients:
/// - all three have centre ξ_i = x_i + n_i / k_i (eq. (5)): with ξ_i in homogeneous coordinates
///   Z = (k x̄ + n̄, k), the condition [M | g] Z = 0 is linear and for k = 0 says that the
///   conic is a parabola with axis direction n̄ (ξ_i ideal);
/// - outer: through the four vertices; and tangent at x_i parallel to x_{i+1} − x_{i−1}, at
///   x_{i+1} parallel to x_{i+2} − x_i. The tangent conditions hold for every affine arc length
///   quadruple (it is affinely an arc of an affinely regular polygon, symmetric about each vertex)
///   and are implied by the others except at k = 2, where the four vertices form a parallelogram
///   and the conics through them with centre ξ_i form a pencil; they select the paper's conic.
/// - inner: tangent to each of the three edges at its midpoint (point and tangent direction).
///   Why the midpoints (the paper's symmetry argument, without its normal form): each edge is a
///   chord of the outer conic; the affine reflection in the diameter conjugate to that chord
///   swaps the chord's end points and maps every conic homothetic to the outer one about ξ_i to
///   itself, so such a conic tangent to the edge touches it at the reflection's fixed point, the
///   midpoint. Six conditions for three unknowns beyond the centre: the system is consistent only
///   because the inner conic exists as claimed (the tests check tangency independently, by the
///   line–conic discriminant).
/// - middle: the member of the pencil of outer and inner (scaled to the same quadratic part)
///   whose size about ξ_i is the geometric mean: with σ = (1 − k/4)^(1/2) the ratio inner : outer,
///   C_m = (1 − t) C_o + t C_i with t = 1 / (1 + σ), i.e. the outer conic scaled about ξ_i by
///   (1 − k/4)^(1/4); for k = 0 this is the translation by n̄/16 (half of the inner conic's
///   translation n̄/8 = (0, A/8) in the paper's normal form).
///
/// Signs: each conic's equation is negative on the concave side (where the affine normals point)
/// near the polyline. Coefficients are normalised (largest magnitude 1).
///
/// Accuracy: on random quadruples with |k| < 3.95 the conics' affine curvatures (Prop. 2.4)
/// match eq. (7) to better than 1e-9 relative; what remains is the rounding of the six
/// coefficients themselves (for thin quadruples one ulp of coefficient noise moves S T^(−2/3) by
/// ~1e-9). As k → 4 the touching points m_{i−1,i} and m_{i+1,i+2} merge and the inner conic's
/// conditions degenerate: its error grows like ε / (1 − k/4)² (6e-4 relative at k = 3.999999),
/// the outer's and middle's like ε / (1 − k/4).
///
/// Errors: those of [`aal_quadruple`] (non-finite, coincident or collinear vertices, not affine
/// arc length within `aal_tol`, k ≥ 4), and [`GeomError::Degenerate`] if a linear system is rank
/// deficient.
pub fn osculating_conics(quad: &[DVec2; 4], aal_tol: f64) -> Result<OsculatingConics, GeomError> {
    let q = aal_quadruple(quad, aal_tol)?;
    let o = 0.5 * (quad[1] + quad[2]);
    let scale = quad
        .iter()
        .map(|p| (*p - o).length())
        .fold(0.0f64, f64::max);
    let p = quad.map(|x| (x - o) / scale);
    let nl = q.normal / scale;
    // Homogeneous local centre (k·0 + n̄', k): the local midpoint is the origin.
    let z = [nl.x, nl.y, q.k];
    let centre_rows = [
        [z[0], z[1], 0.0, z[2], 0.0, 0.0],
        [0.0, z[0], z[1], 0.0, z[2], 0.0],
    ];

    let outer_rows = [
        veronese_row(p[0]),
        veronese_row(p[1]),
        veronese_row(p[2]),
        veronese_row(p[3]),
        centre_rows[0],
        centre_rows[1],
        tangent_row(p[1], p[2] - p[0]),
        tangent_row(p[2], p[3] - p[1]),
    ];
    let mid = |j: usize| 0.5 * (p[j] + p[j + 1]);
    let inner_rows = [
        centre_rows[0],
        centre_rows[1],
        veronese_row(mid(0)),
        tangent_row(mid(0), p[1] - p[0]),
        veronese_row(mid(1)),
        tangent_row(mid(1), p[2] - p[1]),
        veronese_row(mid(2)),
        tangent_row(mid(2), p[3] - p[2]),
    ];

    // (`let … else`, not `ok_or`: the error value is built only where it is returned.)
    let Some(mut outer) = null_vector_ls(&outer_rows) else {
        return Err(Degenerate::RankDeficient { which: "outer" }.into());
    };
    let Some(mut inner) = null_vector_ls(&inner_rows) else {
        return Err(Degenerate::RankDeficient { which: "inner" }.into());
    };

    // Signs: Q decreases towards the concave side (the direction of n̄) at a point on the conic.
    let (pl1, pl2) = (p[1], 0.5 * (p[1] + p[2]));
    if grad_local(&outer, pl1).dot(nl) > 0.0 {
        outer = outer.map(|c| -c);
    }
    if grad_local(&inner, pl2).dot(nl) > 0.0 {
        inner = inner.map(|c| -c);
    }
    // Scale the inner conic to the outer's quadratic and linear part (they agree up to a factor).
    let dot5 = |u: &[f64; 6], w: &[f64; 6]| (0..5).map(|j| u[j] * w[j]).sum::<f64>();
    let lam = dot5(&inner, &outer) / dot5(&outer, &outer);
    if !(lam.is_finite() && lam > 0.0) {
        return Err(Degenerate::NotHomothetic.into());
    }
    let sigma = (1.0 - 0.25 * q.k).sqrt();
    let t = 1.0 / (1.0 + sigma);
    let middle: [f64; 6] = std::array::from_fn(|j| (1.0 - t) * outer[j] + t * inner[j] / lam);

    let map = DAffine2::from_scale_angle_translation(DVec2::splat(scale), 0.0, o);
    let to_global = |v: [f64; 6]| -> Result<Conic, GeomError> {
        let Some(c) = Conic::new(v[0], v[1], v[2], v[3], v[4], v[5]).transformed(&map) else {
            return Err(Degenerate::ZeroSizeQuadruple.into());
        };
        let c = c.normalized();
        if c.coeffs().iter().all(|x| x.is_finite()) {
            Ok(c)
        } else {
            Err(NonFinite::Computed("osculating conic coefficients").into())
        }
    };
    Ok(OsculatingConics {
        quad: q,
        outer: to_global(outer)?,
        inner: to_global(inner)?,
        middle: to_global(middle)?,
    })
}

/// One osculating conic of the quadruple `[x_{i−1}, x_i, x_{i+1}, x_{i+2}]`; see
/// [`osculating_conics`] for the construction and the errors.
pub fn osculating_conic(
    quad: &[DVec2; 4],
    which: OsculatingConic,
    aal_tol: f64,
) -> Result<Conic, GeomError> {
    osculating_conics(quad, aal_tol).map(|c| c.get(which))
}

/// The osculating conic belonging to vertex i (the quadruple x_{i−1}..x_{i+2}, i = 1..N−2) of the
/// polyline x_0..x_N; [`GeomError::Invalid`] for an index outside that range, otherwise as
/// [`osculating_conics`].
pub fn osculating_conic_at(
    x: &[DVec2],
    i: usize,
    which: OsculatingConic,
    aal_tol: f64,
) -> Result<Conic, GeomError> {
    if i == 0 || i + 2 >= x.len() {
        return Err(Invalid::ConicIndex {
            index: i,
            max: x.len() as isize - 3,
            vertices: x.len(),
        }
        .into());
    }
    let quad = [x[i - 1], x[i], x[i + 1], x[i + 2]];
    osculating_conic(&quad, which, aal_tol)
}

/// The osculating conics of every quadruple of the polyline x_0..x_N, indexed by i = 1..N−2 as in
/// the paper (a vector of length N + 1); `None` where undefined (i = 0, N − 1, N) or where
/// [`osculating_conics`] reports an error for the quadruple (degenerate, not affine arc length
/// within `aal_tol`, k ≥ 4).
pub fn osculating_conics_along(x: &[DVec2], aal_tol: f64) -> Vec<Option<OsculatingConics>> {
    let n = x.len();
    (0..n)
        .map(|i| {
            if i == 0 || i + 2 >= n {
                return None;
            }
            osculating_conics(&[x[i - 1], x[i], x[i + 1], x[i + 2]], aal_tol).ok()
        })
        .collect()
}

/// ½∇Q(p)·t = (a p.x + b p.y + d) t.x + (b p.x + c p.y + e) t.y = 0: the tangent at p is t's
/// direction (given that p is on the conic).
fn tangent_row(p: DVec2, t: DVec2) -> [f64; 6] {
    [p.x * t.x, p.y * t.x + p.x * t.y, p.y * t.y, t.x, t.y, 0.0]
}

fn grad_local(v: &[f64; 6], p: DVec2) -> DVec2 {
    Conic::new(v[0], v[1], v[2], v[3], v[4], v[5]).gradient(p)
}

/// A unit vector x minimising |R x| for the (consistent, rank-5) system of rows, by Householder
/// QR with column pivoting: the rows are normalised, the first five pivot columns give the
/// triangular R₁₁, and x = (−R₁₁⁻¹ r, 1) in pivot order. `None` if the rank is below 5
/// (|R₄₄| ≤ 1e-10 |R₀₀|) or there are fewer than 5 nonzero rows. Works on the stack.
fn null_vector_ls<const R: usize>(rows: &[[f64; 6]; R]) -> Option<[f64; 6]> {
    let mut a = [[0.0f64; 6]; R];
    let mut m = 0;
    for r in rows {
        let n = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        if n > 0.0 && n.is_finite() {
            a[m] = r.map(|x| x / n);
            m += 1;
        }
    }
    if m < 5 {
        return None;
    }
    let mut perm = [0usize, 1, 2, 3, 4, 5];
    for k in 0..5 {
        // Pivot: the remaining column with the largest norm below row k.
        let norms: [f64; 6] =
            std::array::from_fn(|j| (k..m).map(|i| a[i][j] * a[i][j]).sum::<f64>());
        let best = (k..6).max_by(|&i, &j| norms[i].total_cmp(&norms[j]))?;
        if best != k {
            for row in a.iter_mut() {
                row.swap(k, best);
            }
            perm.swap(k, best);
        }
        let norm = norms[best].sqrt();
        if norm == 0.0 {
            return None;
        }
        let alpha = if a[k][k] > 0.0 { -norm } else { norm };
        // Householder vector u = a[k..m][k] − α e_k.
        let mut u = [0.0f64; R];
        for i in k..m {
            u[i - k] = a[i][k];
        }
        u[0] -= alpha;
        let uu = u.iter().map(|x| x * x).sum::<f64>();
        if uu == 0.0 {
            continue;
        }
        for j in k..6 {
            let s = (k..m).map(|i| u[i - k] * a[i][j]).sum::<f64>();
            let f = 2.0 * s / uu;
            for i in k..m {
                a[i][j] -= f * u[i - k];
            }
        }
    }
    let r00 = a[0][0].abs();
    let r44 = a[4][4].abs();
    if r44.is_nan() || r44 <= 1e-10 * r00 {
        return None;
    }
    // Back substitution R₁₁ y = −r.
    let mut y = [0.0f64; 6];
    y[5] = 1.0;
    for k in (0..5).rev() {
        let s = a[k][5] + ((k + 1)..5).map(|j| a[k][j] * y[j]).sum::<f64>();
        y[k] = -s / a[k][k];
    }
    let mut x = [0.0f64; 6];
    for (j, &pj) in perm.iter().enumerate() {
        x[pj] = y[j];
    }
    let n = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    if !(n.is_finite() && n > 0.0) {
        return None;
    }
    Some(x.map(|v| v / n))
}

// ---------------------------------------------------------------------------------------------
// Affine lengths, Chaikin and Lane–Riesenfeld (Käferböck sections 2.2, 2.5 and 3).
// ---------------------------------------------------------------------------------------------

/// The most vertices a subdivision may produce (guards against runaway level counts).
pub const MAX_SUBDIVISION_POINTS: usize = 1 << 24;

/// The discrete affine length of a planar polyline (Käferböck eq. (3)):
/// L₂(x_0, …, x_N) = Σ_{i=1}^{N−1} A_i^(1/3), with the real cube root (negative for A_i < 0).
/// Fewer than 3 vertices give 0. Errors: non-finite coordinates.
pub fn affine_length_l2(x: &[DVec2]) -> Result<f64, GeomError> {
    check_finite_2d(x)?;
    Ok(x.windows(3)
        .map(|w| det(w[1] - w[0], w[2] - w[1]).cbrt())
        .sum())
}

/// Chaikin subdivision (Käferböck section 2.5), applied `levels` times: each step replaces
/// x_0, …, x_N by x_{1/4}, x_{3/4}, …, x_{N−1/4} with x_{i±1/4} = ¾ x_i + ¼ x_{i±1} (2N
/// vertices). It keeps L₂ and maps each A_i to two areas A_i / 8. `levels = 0` returns a copy.
///
/// Errors: fewer than 2 vertices ([`GeomError::Invalid`]), non-finite coordinates, or more than
/// [`MAX_SUBDIVISION_POINTS`] vertices in the result ([`GeomError::Invalid`]).
pub fn chaikin(x: &[DVec2], levels: usize) -> Result<Vec<DVec2>, GeomError> {
    check_finite_2d(x)?;
    if x.len() < 2 {
        return Err(Invalid::TooFew {
            what: "Chaikin subdivision",
            items: "vertices",
            needed: 2,
            got: x.len(),
        }
        .into());
    }
    check_subdivision_size(x.len() - 1, levels)?;
    let mut cur = x.to_vec();
    for _ in 0..levels {
        let mut next = Vec::with_capacity(2 * (cur.len() - 1));
        for w in cur.windows(2) {
            // Both new points with one capacity check.
            next.extend_from_slice(&[0.75 * w[0] + 0.25 * w[1], 0.25 * w[0] + 0.75 * w[1]]);
        }
        cur = next;
    }
    Ok(cur)
}

/// One Lane–Riesenfeld refinement of degree n = `degree` of a polyline x_0, …, x_N in R^D
/// (Käferböck Theorem 5): x' = μⁿ(x_0, x_0, x_1, x_1, …, x_N, x_N), where μ averages consecutive
/// entries; x' has 2(N + 1) − n vertices. Degree 2 is one Chaikin step. With D = n, each discrete
/// affine length L_n (eq. (8)) of x' is half the corresponding one of x (eq. (10)): the elements
/// 2j and 2j + 1 of x' come from element j of x, so the total L_n is preserved.
///
/// Errors: degree 0, a polyline with 2(N + 1) ≤ n, or non-finite coordinates.
pub fn lane_riesenfeld<const D: usize>(
    x: &[[f64; D]],
    degree: usize,
) -> Result<Vec<[f64; D]>, GeomError> {
    check_finite_nd(x)?;
    if degree == 0 {
        return Err(Invalid::ZeroDegree.into());
    }
    if 2 * x.len() <= degree {
        return Err(Invalid::TooFew {
            what: "Lane–Riesenfeld refinement of this degree",
            items: "vertices",
            needed: degree / 2 + 1,
            got: x.len(),
        }
        .into());
    }
    check_subdivision_size(x.len(), 1)?;
    let mut cur: Vec<[f64; D]> = x.iter().flat_map(|p| [*p, *p]).collect();
    for _ in 0..degree {
        cur = cur
            .windows(2)
            .map(|w| std::array::from_fn(|d| 0.5 * (w[0][d] + w[1][d])))
            .collect();
    }
    Ok(cur)
}

/// The discrete affine lengths of a polyline in R^D (Käferböck Definition 3, eq. (8)): for each
/// element x_i, …, x_{i+D}, i = 0..N−D,
/// L_D = det(δx_i, …, δx_{i+D−1})^(2/(D(D+1))),
/// taken as sign(det)·|det|^(2/(D(D+1))) — the real root where one exists (D = 2: the real cube
/// root, L_2 = A_{i+1}^(1/3) as in eq. (3)), and for D ≡ 3, 0 (mod 4), where an even root of a
/// negative determinant has no real value, the signed root, which keeps eq. (10) exact. The
/// determinant is computed by Gaussian elimination with partial pivoting.
///
/// Fewer than D + 1 vertices give no elements. Errors: D = 0 or non-finite coordinates.
pub fn affine_lengths<const D: usize>(x: &[[f64; D]]) -> Result<Vec<f64>, GeomError> {
    check_finite_nd(x)?;
    if D == 0 {
        return Err(Invalid::ZeroDimension.into());
    }
    if x.len() < D + 1 {
        return Ok(Vec::new());
    }
    let dx: Vec<[f64; D]> = x
        .windows(2)
        .map(|w| std::array::from_fn(|d| w[1][d] - w[0][d]))
        .collect();
    let p = 2.0 / (D * (D + 1)) as f64;
    Ok(dx
        .windows(D)
        .map(|cols| {
            let dt = det_columns::<D>(cols);
            dt.signum() * dt.abs().powf(p)
        })
        .collect())
}

/// The total discrete affine length Σ L_D of a polyline in R^D (see [`affine_lengths`]).
pub fn affine_length<const D: usize>(x: &[[f64; D]]) -> Result<f64, GeomError> {
    Ok(affine_lengths(x)?.iter().sum())
}

/// det of the D×D matrix with the given columns (Gaussian elimination, partial pivoting).
fn det_columns<const D: usize>(cols: &[[f64; D]]) -> f64 {
    // Work on the transpose (rows = the given vectors): same determinant.
    let mut m: Vec<[f64; D]> = cols.to_vec();
    let mut det = 1.0;
    for k in 0..D {
        let piv = (k..D).max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()));
        let Some(piv) = piv else { return 0.0 };
        if m[piv][k] == 0.0 {
            return 0.0;
        }
        if piv != k {
            m.swap(piv, k);
            det = -det;
        }
        let pk = m[k];
        det *= pk[k];
        for row in m.iter_mut().skip(k + 1) {
            let f = row[k] / pk[k];
            if f != 0.0 {
                for j in k..D {
                    row[j] -= f * pk[j];
                }
            }
        }
    }
    det
}

fn check_finite_2d(x: &[DVec2]) -> Result<(), GeomError> {
    match x.iter().position(|p| !p.is_finite()) {
        Some(index) => Err(NonFinite::Vertex {
            index,
            point: x[index],
        }
        .into()),
        None => Ok(()),
    }
}

fn check_finite_nd<const D: usize>(x: &[[f64; D]]) -> Result<(), GeomError> {
    match x.iter().position(|p| p.iter().any(|c| !c.is_finite())) {
        Some(vertex) => {
            let axis = x[vertex].iter().position(|c| !c.is_finite()).unwrap_or(0);
            Err(NonFinite::Coordinate {
                vertex,
                axis,
                value: x[vertex][axis],
            }
            .into())
        }
        None => Ok(()),
    }
}

/// `edges_or_points · 2^levels` must stay below [`MAX_SUBDIVISION_POINTS`].
fn check_subdivision_size(n: usize, levels: usize) -> Result<(), GeomError> {
    let fits = levels < 48
        && n.checked_mul(1usize << levels.min(47))
            .is_some_and(|v| v.saturating_mul(2) <= MAX_SUBDIVISION_POINTS);
    if fits {
        Ok(())
    } else {
        Err(Invalid::SubdivisionTooLarge {
            edges: n,
            levels,
            max: MAX_SUBDIVISION_POINTS,
        }
        .into())
    }
}

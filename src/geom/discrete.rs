//! Discrete affine geometry of polylines (Käferböck, sections 2 and 3): affine polyline
//! coordinates, discrete affine curvature, normals and evolute.
//!
//! Indexing follows the paper: for a polyline x_0..x_N, `A[i]` and `k[i]` are indexed by the
//! vertex i they belong to; entries where the quantity is undefined are `None`.

use glam::DVec2;

use super::curve::det;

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

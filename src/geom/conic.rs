//! Conics in implicit form a x² + 2b xy + c y² + 2d x + 2e y + f = 0: type, centre, affine
//! curvature (Ghosh–Petitjean–Vegter Prop. 2.4), the conic through five points, affine images and
//! a parametrisation for sampling arcs.

use glam::{DAffine2, DMat2, DMat3, DVec2, DVec3};

use super::error::{Degenerate, GeomError, NonFinite};

/// a x² + 2b xy + c y² + 2d x + 2e y + f = 0.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Conic {
    /// Coefficient of x².
    pub a: f64,
    /// Half the coefficient of xy.
    pub b: f64,
    /// Coefficient of y².
    pub c: f64,
    /// Half the coefficient of x.
    pub d: f64,
    /// Half the coefficient of y.
    pub e: f64,
    /// Constant term.
    pub f: f64,
}

/// The affine type of a conic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ConicKind {
    /// S > 0 with real points.
    Ellipse,
    /// S = 0, non-degenerate.
    Parabola,
    /// S < 0, non-degenerate.
    Hyperbola,
    /// T = 0 (line pairs, double lines, a point) or no real points.
    Degenerate,
}

impl std::fmt::Display for ConicKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ConicKind::Ellipse => "ellipse",
            ConicKind::Parabola => "parabola",
            ConicKind::Hyperbola => "hyperbola",
            ConicKind::Degenerate => "degenerate",
        })
    }
}

/// A parametrisation of a non-degenerate conic (one branch for a hyperbola).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ConicParam {
    /// x(θ) = centre + u cos θ + v sin θ.
    Ellipse {
        /// Centre.
        centre: DVec2,
        /// First conjugate semi-diameter.
        u: DVec2,
        /// Second conjugate semi-diameter.
        v: DVec2,
    },
    /// x(θ) = centre + u cosh θ + v sinh θ (the branch containing centre + u).
    Hyperbola {
        /// Centre.
        centre: DVec2,
        /// Semi-axis to the vertex of this branch.
        u: DVec2,
        /// Conjugate semi-axis.
        v: DVec2,
    },
    /// x(θ) = origin + θ u + θ² v.
    Parabola {
        /// A point of the parabola.
        origin: DVec2,
        /// Tangent at `origin`.
        u: DVec2,
        /// Second-order term (axis direction).
        v: DVec2,
    },
}

impl ConicParam {
    /// The point at parameter θ.
    pub fn point(&self, th: f64) -> DVec2 {
        match *self {
            ConicParam::Ellipse { centre, u, v } => centre + u * th.cos() + v * th.sin(),
            ConicParam::Hyperbola { centre, u, v } => centre + u * th.cosh() + v * th.sinh(),
            ConicParam::Parabola { origin, u, v } => origin + u * th + v * (th * th),
        }
    }

    /// The parameter of a point on (or near) the conic.
    pub fn param_of(&self, p: DVec2) -> f64 {
        match *self {
            ConicParam::Ellipse { centre, u, v } => {
                let m = DMat2::from_cols(u, v);
                let q = m.inverse() * (p - centre);
                q.y.atan2(q.x)
            }
            ConicParam::Hyperbola { centre, u, v } => {
                let m = DMat2::from_cols(u, v);
                let q = m.inverse() * (p - centre);
                q.y.asinh()
            }
            ConicParam::Parabola { origin, u, v } => {
                let m = DMat2::from_cols(u, v);
                let q = m.inverse() * (p - origin);
                q.x
            }
        }
    }

    /// `n + 1` points from θ0 to θ1.
    pub fn sample(&self, th0: f64, th1: f64, n: usize) -> Vec<DVec2> {
        let n = n.max(1);
        (0..=n)
            .map(|i| self.point(th0 + (th1 - th0) * i as f64 / n as f64))
            .collect()
    }
}

impl Conic {
    /// From the six coefficients.
    pub fn new(a: f64, b: f64, c: f64, d: f64, e: f64, f: f64) -> Self {
        Self { a, b, c, d, e, f }
    }

    /// The coefficients `[a, b, c, d, e, f]`.
    pub fn coeffs(&self) -> [f64; 6] {
        [self.a, self.b, self.c, self.d, self.e, self.f]
    }

    /// The symmetric 3×3 matrix [[a b d] [b c e] [d e f]].
    pub fn matrix(&self) -> DMat3 {
        DMat3::from_cols(
            DVec3::new(self.a, self.b, self.d),
            DVec3::new(self.b, self.c, self.e),
            DVec3::new(self.d, self.e, self.f),
        )
    }

    /// From a symmetric 3×3 matrix.
    pub fn from_matrix(m: DMat3) -> Self {
        Self::new(
            m.x_axis.x, m.x_axis.y, m.y_axis.y, m.x_axis.z, m.y_axis.z, m.z_axis.z,
        )
    }

    /// The value of the quadratic form at p.
    pub fn value(&self, p: DVec2) -> f64 {
        let (x, y) = (p.x, p.y);
        self.a * x * x
            + 2.0 * self.b * x * y
            + self.c * y * y
            + 2.0 * self.d * x
            + 2.0 * self.e * y
            + self.f
    }

    /// The gradient of the quadratic form at p.
    pub fn gradient(&self, p: DVec2) -> DVec2 {
        DVec2::new(
            2.0 * (self.a * p.x + self.b * p.y + self.d),
            2.0 * (self.b * p.x + self.c * p.y + self.e),
        )
    }

    /// S = ac − b² (sign gives the type).
    pub fn s(&self) -> f64 {
        self.a * self.c - self.b * self.b
    }

    /// T = det of the 3×3 matrix (zero for degenerate conics).
    pub fn t(&self) -> f64 {
        self.matrix().determinant()
    }

    /// Scale so that the largest coefficient has magnitude 1 (the conic is unchanged).
    pub fn normalized(&self) -> Self {
        let m = self.coeffs().iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if m == 0.0 || !m.is_finite() {
            return *self;
        }
        let k = 1.0 / m;
        Self::new(
            self.a * k,
            self.b * k,
            self.c * k,
            self.d * k,
            self.e * k,
            self.f * k,
        )
    }

    /// The affine type, with `rel_tol` (relative to the coefficients' scale) deciding S = 0 and T = 0.
    pub fn kind_with_tol(&self, rel_tol: f64) -> ConicKind {
        let n = self.normalized();
        let s = n.s();
        let t = n.t();
        if t.abs() <= rel_tol {
            return ConicKind::Degenerate;
        }
        if s.abs() <= rel_tol {
            return ConicKind::Parabola;
        }
        if s < 0.0 {
            return ConicKind::Hyperbola;
        }
        // S > 0: real ellipse iff (a + c) T < 0.
        if (n.a + n.c) * t < 0.0 {
            ConicKind::Ellipse
        } else {
            ConicKind::Degenerate
        }
    }

    /// The affine type with a default tolerance of 1e-12.
    pub fn kind(&self) -> ConicKind {
        self.kind_with_tol(1e-12)
    }

    /// The centre (solution of the linear part of the gradient); `None` for parabolas.
    pub fn centre(&self) -> Option<DVec2> {
        let s = self.s();
        let n = self.normalized().s();
        if n.abs() <= 1e-14 {
            return None;
        }
        let x = (self.b * self.e - self.c * self.d) / s;
        let y = (self.b * self.d - self.a * self.e) / s;
        Some(DVec2::new(x, y))
    }

    /// The (constant) affine curvature k = S T^(−2/3) (Ghosh–Petitjean–Vegter Prop. 2.4), with
    /// the real cube root; independent of the scaling of the coefficients. `None` for degenerate
    /// conics (T = 0).
    pub fn affine_curvature(&self) -> Option<f64> {
        let n = self.normalized();
        let t = n.t();
        if t.abs() <= 1e-300 {
            return None;
        }
        let ct = t.cbrt();
        Some(n.s() / (ct * ct))
    }

    /// The image under an affine map x ↦ M x + v: the conic Q(M⁻¹(x − v)) = 0. `None` if M is
    /// singular.
    pub fn transformed(&self, map: &DAffine2) -> Option<Self> {
        let inv = map.inverse();
        if !inv.is_finite() {
            return None;
        }
        // Homogeneous inverse H: x_old = H x_new.
        let m = inv.matrix2;
        let h = DMat3::from_cols(
            DVec3::new(m.x_axis.x, m.x_axis.y, 0.0),
            DVec3::new(m.y_axis.x, m.y_axis.y, 0.0),
            DVec3::new(inv.translation.x, inv.translation.y, 1.0),
        );
        Some(Self::from_matrix(h.transpose() * self.matrix() * h))
    }

    /// The conic through five points (null vector of the 5×6 Veronese system by elimination with
    /// full pivoting). Errors if four are collinear or the points do not determine a unique conic.
    pub fn through_five_points(pts: &[DVec2; 5]) -> Result<Self, GeomError> {
        if pts.iter().any(|p| !p.is_finite()) {
            return Err(NonFinite::Computed("a point of the five").into());
        }
        // Centre and scale for conditioning.
        let c = pts.iter().copied().sum::<DVec2>() / 5.0;
        let s = pts.iter().map(|p| (*p - c).length()).fold(0.0f64, f64::max);
        if s == 0.0 {
            return Err(Degenerate::CoincidentPoints.into());
        }
        let rows: Vec<[f64; 6]> = pts.iter().map(|p| veronese_row((*p - c) / s)).collect();
        let v = null_vector_5x6(&rows).ok_or(Degenerate::NoUniqueConic)?;
        let local = Conic::new(v[0], v[1], v[2], v[3], v[4], v[5]);
        // Undo the normalisation: x_local = (x − c)/s.
        let map = DAffine2::from_scale_angle_translation(DVec2::splat(s), 0.0, c);
        local
            .transformed(&map)
            .map(|k| k.normalized())
            .ok_or(GeomError::Degenerate(Degenerate::NoUniqueConic))
    }

    /// A parametrisation for sampling (one branch of a hyperbola: the one nearest `near`).
    /// `None` for degenerate conics.
    pub fn parametrization(&self, near: DVec2) -> Option<ConicParam> {
        let kind = self.kind();
        let n = self.normalized();
        match kind {
            ConicKind::Degenerate => None,
            ConicKind::Ellipse | ConicKind::Hyperbola => {
                let centre = n.centre()?;
                let rhs = -n.value(centre); // (x−c)ᵀ M (x−c) = rhs
                let (l1, e1, l2, e2) = sym_eigen(n.a, n.b, n.c);
                if kind == ConicKind::Ellipse {
                    let r1 = (rhs / l1).sqrt();
                    let r2 = (rhs / l2).sqrt();
                    Some(ConicParam::Ellipse {
                        centre,
                        u: e1 * r1,
                        v: e2 * r2,
                    })
                } else {
                    // The axis whose eigenvalue has the sign of rhs carries the vertices.
                    let (lu, eu, lv, ev) = if (l1 > 0.0) == (rhs > 0.0) {
                        (l1, e1, l2, e2)
                    } else {
                        (l2, e2, l1, e1)
                    };
                    let ru = (rhs / lu).sqrt();
                    let rv = (-rhs / lv).sqrt();
                    let mut u = eu * ru;
                    if (near - centre).dot(u) < 0.0 {
                        u = -u;
                    }
                    Some(ConicParam::Hyperbola {
                        centre,
                        u,
                        v: ev * rv,
                    })
                }
            }
            ConicKind::Parabola => {
                // M = λ w wᵀ with w the non-null eigenvector.
                let (l1, e1, l2, e2) = sym_eigen(n.a, n.b, n.c);
                let (lam, w, z) = if l1.abs() >= l2.abs() {
                    (l1, e1, e2)
                } else {
                    (l2, e2, e1)
                };
                let g = DVec2::new(n.d, n.e);
                let gz = g.dot(z);
                if gz.abs() < 1e-300 {
                    return None;
                }
                // x = α w + β(α) z, β = −(λ α² + 2 (g·w) α + f) / (2 g·z).
                let gw = g.dot(w);
                let beta = |al: f64| -(lam * al * al + 2.0 * gw * al + n.f) / (2.0 * gz);
                let origin = w * 0.0 + z * beta(0.0);
                let u = w + z * (-(2.0 * gw) / (2.0 * gz));
                let v = z * (-lam / (2.0 * gz));
                Some(ConicParam::Parabola { origin, u, v })
            }
        }
    }
}

/// Eigen-decomposition of the symmetric matrix [[a b] [b c]]: (λ1, e1, λ2, e2), λ1 ≥ λ2.
pub fn sym_eigen(a: f64, b: f64, c: f64) -> (f64, DVec2, f64, DVec2) {
    let m = 0.5 * (a + c);
    let r = (0.25 * (a - c) * (a - c) + b * b).sqrt();
    let l1 = m + r;
    let l2 = m - r;
    let th = 0.5 * (2.0 * b).atan2(a - c);
    let e1 = DVec2::new(th.cos(), th.sin());
    let e2 = e1.perp();
    (l1, e1, l2, e2)
}

/// A unit null vector of a 5×6 matrix by Gaussian elimination with complete pivoting; `None` when
/// the rank is below 5.
pub fn null_vector_5x6(rows: &[[f64; 6]]) -> Option<[f64; 6]> {
    let mut m: Vec<[f64; 6]> = rows.to_vec();
    let mut cols: [usize; 6] = [0, 1, 2, 3, 4, 5];
    let scale = m
        .iter()
        .flat_map(|r| r.iter())
        .fold(0.0f64, |a, x| a.max(x.abs()));
    if scale == 0.0 {
        return None;
    }
    for k in 0..5 {
        // Complete pivot.
        let (mut pi, mut pj, mut best) = (k, k, 0.0);
        for (i, row) in m.iter().enumerate().skip(k) {
            for j in k..6 {
                if row[cols[j]].abs() > best {
                    best = row[cols[j]].abs();
                    pi = i;
                    pj = j;
                }
            }
        }
        if best <= 1e-13 * scale {
            return None;
        }
        m.swap(k, pi);
        cols.swap(k, pj);
        let piv = m[k][cols[k]];
        for i in 0..5 {
            if i != k {
                let f = m[i][cols[k]] / piv;
                if f != 0.0 {
                    let rowk = m[k];
                    for j in 0..6 {
                        m[i][j] -= f * rowk[j];
                    }
                }
            }
        }
    }
    // x[cols[5]] = 1, x[cols[k]] = −m[k][cols[5]] / m[k][cols[k]].
    let mut x = [0.0; 6];
    x[cols[5]] = 1.0;
    for k in 0..5 {
        x[cols[k]] = -m[k][cols[5]] / m[k][cols[k]];
    }
    let n = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    Some(x.map(|v| v / n))
}

/// [x², 2xy, y², 2x, 2y, 1]: Q(p) = 0 as a row in the coefficients (a, b, c, d, e, f).
pub fn veronese_row(p: DVec2) -> [f64; 6] {
    [
        p.x * p.x,
        2.0 * p.x * p.y,
        p.y * p.y,
        2.0 * p.x,
        2.0 * p.y,
        1.0,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ellipse_affine_curvature_closed_form() {
        // x²/a² + y²/b² = 1 has affine curvature (ab)^(-2/3).
        let (a, b) = (3.0f64, 0.5f64);
        let k = Conic::new(1.0 / (a * a), 0.0, 1.0 / (b * b), 0.0, 0.0, -1.0);
        assert_eq!(k.kind(), ConicKind::Ellipse);
        let expect = (a * b).powf(-2.0 / 3.0);
        assert!((k.affine_curvature().expect("non-degenerate") - expect).abs() < 1e-14);
        // Scaling the equation does not change it.
        let k2 = Conic::new(-7.0 / (a * a), 0.0, -7.0 / (b * b), 0.0, 0.0, 7.0);
        assert!((k2.affine_curvature().expect("non-degenerate") - expect).abs() < 1e-14);
    }

    #[test]
    fn hyperbola_and_parabola() {
        // x²/a² − y²/b² = 1: k = −(ab)^(-2/3).
        let (a, b) = (2.0f64, 1.5f64);
        let h = Conic::new(1.0 / (a * a), 0.0, -1.0 / (b * b), 0.0, 0.0, -1.0);
        assert_eq!(h.kind(), ConicKind::Hyperbola);
        assert!((h.affine_curvature().expect("nd") + (a * b).powf(-2.0 / 3.0)).abs() < 1e-14);
        // y = x²: k = 0.
        let p = Conic::new(1.0, 0.0, 0.0, 0.0, -0.5, 0.0);
        assert_eq!(p.kind(), ConicKind::Parabola);
        assert!(p.affine_curvature().expect("nd").abs() < 1e-15);
        assert_eq!(
            Conic::new(1.0, 0.0, -1.0, 0.0, 0.0, 0.0).kind(),
            ConicKind::Degenerate
        );
        assert_eq!(
            Conic::new(1.0, 0.0, 1.0, 0.0, 0.0, 1.0).kind(),
            ConicKind::Degenerate
        );
    }

    #[test]
    fn five_points_and_parametrisation_round_trip() {
        let centre = DVec2::new(1.0, -2.0);
        let u = DVec2::new(3.0, 1.0);
        let v = DVec2::new(-0.5, 2.0);
        let pts = [0.1, 1.0, 2.2, 3.5, 5.0].map(|t: f64| centre + u * t.cos() + v * t.sin());
        let k = Conic::through_five_points(&pts).expect("unique");
        assert_eq!(k.kind(), ConicKind::Ellipse);
        assert!((k.centre().expect("central") - centre).length() < 1e-12);
        let par = k.parametrization(pts[0]).expect("param");
        for p in par.sample(0.0, 6.0, 12) {
            assert!(k.value(p).abs() < 1e-12);
        }
        // Affine curvature is the area-based (|det(u, v)|)^(-2/3).
        let expect = u.perp_dot(v).abs().powf(-2.0 / 3.0);
        assert!((k.affine_curvature().expect("nd") - expect).abs() < 1e-12);
        // Hyperbola and parabola samplings lie on their conics.
        let h = Conic::new(0.25, 0.3, -1.0, 0.2, -0.1, -1.0);
        let hp = h.parametrization(DVec2::new(5.0, 0.0)).expect("param");
        for p in hp.sample(-2.0, 2.0, 8) {
            assert!(h.value(p).abs() < 1e-10, "{}", h.value(p));
        }
        let pa = Conic::new(1.0, 1.0, 1.0, 0.3, -0.7, 0.2);
        let pp = pa.parametrization(DVec2::ZERO).expect("param");
        for p in pp.sample(-3.0, 3.0, 8) {
            assert!(pa.value(p).abs() < 1e-10, "{}", pa.value(p));
        }
    }

    #[test]
    fn transform_follows_lemma_2_5() {
        let k = Conic::new(1.0, 0.2, 2.0, 0.3, -0.4, -1.0);
        let m = DAffine2::from_cols_array(&[2.0, 1.0, -0.5, 1.5, 3.0, -1.0]);
        let det = m.matrix2.determinant();
        let mk = k.transformed(&m).expect("invertible");
        let ka = k.affine_curvature().expect("nd");
        let kb = mk.affine_curvature().expect("nd");
        assert!((kb - det.powf(-2.0 / 3.0) * ka).abs() < 1e-12 * ka.abs());
        let p = k.parametrization(DVec2::ZERO).expect("param").point(0.7);
        assert!(mk.value(m.transform_point2(p)).abs() < 1e-12);
    }
}

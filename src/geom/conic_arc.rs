//! Bitangent conic arcs in pencil form (Ghosh–Petitjean–Vegter, sections 3.1–3.2).
//!
//! Every conic tangent to the line L0 at P0 and to the line L2 at P2 belongs to the pencil
//!
//! ```text
//!     Q_μ(x) = L0(x) · L2(x) − μ · M(x)² = 0,
//!     L0(x) = [T0, x − P0],   L2(x) = [T2, x − P2],   M(x) = [ĉ, x − P0],
//! ```
//!
//! with T0, T2 the unit end tangents (direction of traversal), ĉ = (P2 − P0)/|P2 − P0| the unit
//! chord and [u, v] the determinant. The arc is the part of Q_μ = 0 on the side of the chord into
//! which T0 points. μ is dimensionless and similarity invariant; with
//!
//! ```text
//!     μ_p = −[T0, T2]² / (4 [T0, ĉ] [T2, ĉ])
//! ```
//!
//! the conic is a hyperbola for 0 < μ < μ_p, a parabola for μ = μ_p and an ellipse for μ > μ_p
//! (the determinant of the quadratic part is S(μ) = −[T0,T2]²/4 − μ [T0,ĉ][T2,ĉ]). Unlike a rational
//! quadratic Bézier, the form needs no control point, so arcs with parallel end tangents (half an
//! ellipse) and arcs that turn by more than π are represented too. Where the tangent lines meet on
//! the arc's side of the chord (turning < π) the arc is also the rational quadratic Bézier
//! (P0, P1, P2; 1, w, 1) with w² = μ_p / μ (from τ1² = 4 w² τ0 τ2 in barycentric coordinates of the
//! control triangle).
//!
//! Validity: the end configuration needs [T0, ĉ] and [T2, ĉ] of opposite signs (the chord lies on
//! the turning side of both tangents) and μ > 0; if the arc turns by π or more only ellipses
//! (μ > μ_p) give a bounded arc from P0 to P2. Anything else is a `GeomError::Invalid`.

use glam::DVec2;

use super::conic::{Conic, ConicKind};
use super::curve::det;
use super::error::{Degenerate, GeomError, Invalid, NonFinite};

/// Turning angles at least this close to π count as parallel end tangents for the Bézier form.
pub const NEAR_PI: f64 = std::f64::consts::PI - 1e-7;

/// A rational quadratic Bézier (p0, p1, p2) with weights (1, w, 1).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RationalQuad {
    /// Start point.
    pub p0: DVec2,
    /// Control point (intersection of the end tangents).
    pub p1: DVec2,
    /// End point.
    pub p2: DVec2,
    /// Weight of the control point: w < 1 ellipse, w = 1 parabola, w > 1 hyperbola.
    pub w: f64,
}

impl RationalQuad {
    /// B(u) = ((1−u)² p0 + 2w u(1−u) p1 + u² p2) / ((1−u)² + 2w u(1−u) + u²), u ∈ [0, 1].
    pub fn eval(&self, u: f64) -> DVec2 {
        let a = (1.0 - u) * (1.0 - u);
        let b = 2.0 * self.w * u * (1.0 - u);
        let c = u * u;
        (self.p0 * a + self.p1 * b + self.p2 * c) / (a + b + c)
    }

    /// B'(u) (quotient rule).
    pub fn deriv(&self, u: f64) -> DVec2 {
        let a = (1.0 - u) * (1.0 - u);
        let b = 2.0 * self.w * u * (1.0 - u);
        let c = u * u;
        let da = -2.0 * (1.0 - u);
        let db = 2.0 * self.w * (1.0 - 2.0 * u);
        let dc = 2.0 * u;
        let num = self.p0 * a + self.p1 * b + self.p2 * c;
        let dnum = self.p0 * da + self.p1 * db + self.p2 * dc;
        let den = a + b + c;
        let dden = da + db + dc;
        (dnum * den - num * dden) / (den * den)
    }

    /// Split at u = 1/2 into two rational quadratics (weights renormalised to (1, w', 1) with
    /// w' = sqrt((1 + w) / 2)).
    pub fn split_half(&self) -> (RationalQuad, RationalQuad) {
        let m = self.eval(0.5);
        let s = 1.0 + self.w;
        let q0 = (self.p0 + self.p1 * self.w) / s;
        let q1 = (self.p1 * self.w + self.p2) / s;
        let w2 = (0.5 * s).sqrt();
        (
            RationalQuad {
                p0: self.p0,
                p1: q0,
                p2: m,
                w: w2,
            },
            RationalQuad {
                p0: m,
                p1: q1,
                p2: self.p2,
                w: w2,
            },
        )
    }
}

/// A conic arc tangent to given lines at its two end points, in pencil form (see module docs).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ConicArc {
    /// Start point P0.
    pub p0: DVec2,
    /// End point P2.
    pub p2: DVec2,
    /// Unit tangent at P0 (direction of traversal).
    pub tangent0: DVec2,
    /// Unit tangent at P2 (direction of traversal).
    pub tangent2: DVec2,
    /// The pencil parameter μ > 0.
    pub mu: f64,
}

/// The end configuration of a bitangent arc: points, unit tangents and unit chord, with the
/// quantities every member of the pencil shares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndFrame {
    /// Start point.
    pub p0: DVec2,
    /// End point.
    pub p2: DVec2,
    /// Unit tangent at the start.
    pub t0: DVec2,
    /// Unit tangent at the end.
    pub t2: DVec2,
    /// Unit chord (p2 − p0)/|p2 − p0|.
    pub chord: DVec2,
    /// Chord length.
    pub chord_len: f64,
    /// +1 for an arc turning left (counter-clockwise), −1 for turning right.
    pub sense: f64,
    /// The turning angle θ ∈ (0, 2π) from T0 to T2 in the sense of turning.
    pub turning: f64,
    /// μ of the parabola of the pencil (0 for parallel tangents).
    pub mu_parabola: f64,
}

impl EndFrame {
    /// Validate end points and tangents. Errors: non-finite input, coincident end points, zero
    /// tangents, or tangents that do not both turn towards the chord ([T0, ĉ] [T2, ĉ] ≥ 0).
    pub fn new(p0: DVec2, tan0: DVec2, p2: DVec2, tan2: DVec2) -> Result<Self, GeomError> {
        Ok(Self::new_without_turning(p0, tan0, p2, tan2)?.with_turning())
    }

    /// The frame with its turning angle θ computed (as [`EndFrame::new`] computes it).
    pub fn with_turning(mut self) -> Self {
        let mut turning = (self.sense * det(self.t0, self.t2)).atan2(self.t0.dot(self.t2));
        if turning <= 0.0 {
            turning += std::f64::consts::TAU;
        }
        self.turning = turning;
        self
    }

    /// [`EndFrame::new`] without the turning angle θ (`turning` is NaN: its atan2 is the
    /// costliest part of the frame), for evaluations of the pencil that only ask whether θ < π
    /// ([`EndFrame::turns_below_pi`]); the other fields are those of [`EndFrame::new`].
    pub fn new_without_turning(
        p0: DVec2,
        tan0: DVec2,
        p2: DVec2,
        tan2: DVec2,
    ) -> Result<Self, GeomError> {
        if !(p0.is_finite() && p2.is_finite() && tan0.is_finite() && tan2.is_finite()) {
            return Err(NonFinite::Computed("conic arc end data").into());
        }
        let c = p2 - p0;
        let chord_len = c.length();
        let l0 = tan0.length();
        let l2 = tan2.length();
        let scale = p0.abs().max(p2.abs()).max_element().max(1e-300);
        if chord_len <= 1e-15 * scale || l0 == 0.0 || l2 == 0.0 {
            return Err(Degenerate::ConicArcEnds.into());
        }
        let chord = c / chord_len;
        let t0 = tan0 / l0;
        let t2 = tan2 / l2;
        let a0 = det(t0, chord);
        let a2 = det(t2, chord);
        if a0 * a2 >= 0.0 {
            return Err(Invalid::NotConvex.into());
        }
        let sense = if a0 > 0.0 { 1.0 } else { -1.0 };
        let cr = det(t0, t2);
        let mu_parabola = -(cr * cr) / (4.0 * a0 * a2);
        Ok(Self {
            p0,
            p2,
            t0,
            t2,
            chord,
            chord_len,
            sense,
            turning: f64::NAN,
            mu_parabola,
        })
    }

    /// Whether the turning θ is below π, decided as `turning < π` of [`EndFrame::new`] decides
    /// it ([`EndFrame::turns_below`] with the limit π).
    pub fn turns_below_pi(&self) -> bool {
        self.turns_below(std::f64::consts::PI)
    }

    /// Whether the turning θ is below `limit` ∈ (0, π], decided as `turning < limit` of
    /// [`EndFrame::new`] decides it, without θ where that is plain (the field is not read: this
    /// holds for frames of [`EndFrame::new_without_turning`] too). With y = sense [T0, T2] and
    /// x = T0·T2, θ = atan2(y, x) (+2π where that is ≤ 0), so θ ≥ π ≥ limit wherever y ≤ 0 (±0
    /// included: θ is then π or 2π). For y > 0, θ ∈ (0, π]:
    ///
    /// * limit ≥ π − 1/2: θ ≤ π/2 when x ≥ 0; for x < 0, θ = π − atan(r), r = y/|x|, where
    ///   atan(r) ≥ r − r³/3 ≥ r/2 for r ≤ 1 and atan(r) > π/4 > 1/2 + 0.28 for r > 1, so
    ///   r > 2(π − limit) + 1e-12 puts θ below the limit by more than 4e-13, far beyond the
    ///   rounding of atan2 and of the test (~1e-16 relative).
    /// * limit < π/2: θ ≥ π/2 when x ≤ 0; for x > 0, θ = atan(r), r = y/x, with
    ///   r − r³/3 ≤ atan(r) ≤ r, so r < limit (1 − 1e-9) decides θ < limit and r − r³/3 >
    ///   limit (1 + 1e-9) decides θ > limit, again by far more than the rounding.
    ///
    /// Only the slivers in between (and limits in [π/2, π − 1/2)) compute atan2, and compare
    /// as [`EndFrame::new`] would.
    pub fn turns_below(&self, limit: f64) -> bool {
        let y = self.sense * det(self.t0, self.t2);
        let x = self.t0.dot(self.t2);
        if y.is_nan() || y <= 0.0 {
            return false;
        }
        let half = std::f64::consts::FRAC_PI_2;
        // (y ≥ 1e-300: |x| ≤ 1 for unit tangents, so atan2 does not underflow to 0, which
        // EndFrame::new would turn into 2π.)
        let plain = y >= 1e-300;
        if plain && limit >= std::f64::consts::PI - 0.5 {
            if x >= 0.0 || y > (2.0 * (std::f64::consts::PI - limit) + 1e-12) * -x {
                return true;
            }
        } else if plain && limit < half {
            if x <= 0.0 {
                return false;
            }
            let r = y / x;
            if r < limit * (1.0 - 1e-9) {
                return true;
            }
            if r - r * r * r / 3.0 > limit * (1.0 + 1e-9) {
                return false;
            }
        }
        let mut turning = y.atan2(x);
        if turning <= 0.0 {
            turning += std::f64::consts::TAU;
        }
        turning < limit
    }

    /// (L0(x), L2(x), M(x)).
    #[inline]
    pub fn lines(&self, x: DVec2) -> (f64, f64, f64) {
        (
            det(self.t0, x - self.p0),
            det(self.t2, x - self.p2),
            det(self.chord, x - self.p0),
        )
    }

    /// The μ of the pencil member through x: L0 L2 / M² (`None` on the chord line).
    pub fn mu_through(&self, x: DVec2) -> Option<f64> {
        let (l0, l2, m) = self.lines(x);
        let r = l0 * l2 / (m * m);
        (m != 0.0 && r.is_finite()).then_some(r)
    }

    /// Whether a member μ of the pencil gives a bounded arc from P0 to P2 with the given tangents.
    pub fn admits(&self, mu: f64) -> bool {
        mu.is_finite() && mu > 0.0 && (self.turning < std::f64::consts::PI || mu > self.mu_parabola)
    }

    /// The parabola of the pencil (μ = μ_p) of a frame already known to turn by less than π
    /// ([`EndFrame::turns_below_pi`]; `turning` may be NaN): what `ConicArc::from_frame(f, μ_p)`
    /// gives there, which admits μ_p exactly when it is finite and positive; `None` otherwise.
    pub fn parabola_below_pi(&self) -> Option<ConicArc> {
        let mu = self.mu_parabola;
        (mu.is_finite() && mu > 0.0).then_some(ConicArc {
            p0: self.p0,
            p2: self.p2,
            tangent0: self.t0,
            tangent2: self.t2,
            mu,
        })
    }
}

impl ConicArc {
    /// The member μ of the pencil through the given ends (see module docs for validity).
    pub fn new(p0: DVec2, tan0: DVec2, p2: DVec2, tan2: DVec2, mu: f64) -> Result<Self, GeomError> {
        let f = EndFrame::new(p0, tan0, p2, tan2)?;
        Self::from_frame(&f, mu)
    }

    /// The member μ of the pencil of a validated frame.
    pub fn from_frame(f: &EndFrame, mu: f64) -> Result<Self, GeomError> {
        if !mu.is_finite() {
            return Err(NonFinite::Value {
                name: "pencil parameter μ",
                value: mu,
            }
            .into());
        }
        if !f.admits(mu) {
            return Err(Invalid::NoBoundedArc {
                mu,
                turning: f.turning,
                mu_parabola: f.mu_parabola,
            }
            .into());
        }
        Ok(Self {
            p0: f.p0,
            p2: f.p2,
            tangent0: f.t0,
            tangent2: f.t2,
            mu,
        })
    }

    /// The unique bitangent parabolic arc (μ = μ_p). Errors when the arc would turn by π or more
    /// (a parabola turns by less than π), or the ends are invalid.
    pub fn parabolic(p0: DVec2, tan0: DVec2, p2: DVec2, tan2: DVec2) -> Result<Self, GeomError> {
        let f = EndFrame::new(p0, tan0, p2, tan2)?;
        if f.turning >= std::f64::consts::PI {
            return Err(Invalid::ParabolaTurnsPi.into());
        }
        Self::from_frame(&f, f.mu_parabola)
    }

    /// The arc given as a rational quadratic Bézier with weights (1, w, 1), w > 0.
    pub fn from_rational_quad(q: &RationalQuad) -> Result<Self, GeomError> {
        if !(q.w.is_finite() && q.w > 0.0) {
            return Err(Invalid::NonPositiveWeight.into());
        }
        let f = EndFrame::new(q.p0, q.p1 - q.p0, q.p2, q.p2 - q.p1)?;
        Self::from_frame(&f, f.mu_parabola / (q.w * q.w))
    }

    /// The end frame (validated at construction, so this cannot fail for a constructed arc).
    pub fn frame(&self) -> EndFrame {
        self.frame_without_turning().with_turning()
    }

    /// [`ConicArc::frame`] without the turning angle (`turning` is NaN; see
    /// [`EndFrame::new_without_turning`]): enough for the implicit form and the rational Bézier.
    pub fn frame_without_turning(&self) -> EndFrame {
        let c = self.p2 - self.p0;
        let chord_len = c.length();
        let chord = c / chord_len;
        let a0 = det(self.tangent0, chord);
        let a2 = det(self.tangent2, chord);
        let sense = if a0 > 0.0 { 1.0 } else { -1.0 };
        let cr = det(self.tangent0, self.tangent2);
        EndFrame {
            p0: self.p0,
            p2: self.p2,
            t0: self.tangent0,
            t2: self.tangent2,
            chord,
            chord_len,
            sense,
            turning: f64::NAN,
            mu_parabola: -(cr * cr) / (4.0 * a0 * a2),
        }
    }

    /// Q_μ(x) = L0 L2 − μ M² (the pencil form; zero on the conic).
    pub fn q(&self, x: DVec2) -> f64 {
        let f = self.frame();
        let (l0, l2, m) = f.lines(x);
        l0 * l2 - self.mu * m * m
    }

    /// The turning angle θ ∈ (0, 2π) of the arc.
    pub fn turning(&self) -> f64 {
        self.frame().turning
    }

    /// The affine type: by μ against μ_p (relative tolerance 1e-12 for the parabola).
    pub fn kind(&self) -> ConicKind {
        let mp = self.frame().mu_parabola;
        if (self.mu - mp).abs() <= 1e-12 * mp.abs().max(self.mu.abs()) {
            ConicKind::Parabola
        } else if self.mu > mp {
            ConicKind::Ellipse
        } else {
            ConicKind::Hyperbola
        }
    }

    /// The implicit coefficients a x² + 2b xy + c y² + 2d x + 2e y + f = 0 of Q_μ, expanded from
    /// L(x) = n·x + k with n0 = T0^⊥, n2 = T2^⊥, n_m = ĉ^⊥ (⊥: rotation by +90°), then normalised
    /// so that the largest coefficient has magnitude 1.
    pub fn implicit(&self) -> Conic {
        self.implicit_in(&self.frame())
    }

    /// [`ConicArc::implicit`] with the arc's frame given (`f` = [`ConicArc::frame`]).
    pub fn implicit_in(&self, f: &EndFrame) -> Conic {
        let n0 = f.t0.perp();
        let n2 = f.t2.perp();
        let nm = f.chord.perp();
        let k0 = -n0.dot(f.p0);
        let k2 = -n2.dot(f.p2);
        let km = -nm.dot(f.p0);
        let mu = self.mu;
        Conic::new(
            n0.x * n2.x - mu * nm.x * nm.x,
            0.5 * (n0.x * n2.y + n0.y * n2.x) - mu * nm.x * nm.y,
            n0.y * n2.y - mu * nm.y * nm.y,
            0.5 * (n0.x * k2 + n2.x * k0) - mu * nm.x * km,
            0.5 * (n0.y * k2 + n2.y * k0) - mu * nm.y * km,
            k0 * k2 - mu * km * km,
        )
        .normalized()
    }

    /// The intersection of the end tangent lines, when it lies on the arc's side of the chord
    /// (turning < π − 1e-7: closer to π the control point is numerically at infinity); `None`
    /// otherwise.
    pub fn control_point(&self) -> Option<DVec2> {
        Self::control_point_in(&self.frame())
    }

    /// [`ConicArc::control_point`] from the arc's frame ([`ConicArc::frame`]).
    fn control_point_in(f: &EndFrame) -> Option<DVec2> {
        // `f.turning >= NEAR_PI`, without reading θ (frames without it qualify).
        if !f.turns_below(NEAR_PI) {
            return None;
        }
        let den = det(f.t2, f.t0);
        if den == 0.0 {
            return None;
        }
        // p0 + a t0 on L2 = 0: [t2, p0 + a t0 − p2] = 0.
        let a = det(f.t2, f.p2 - f.p0) / den;
        let p1 = f.p0 + f.t0 * a;
        p1.is_finite().then_some(p1)
    }

    /// The rational quadratic Bézier (p0, p1, p2, w) with w = sqrt(μ_p / μ), where one exists
    /// (turning < π); `None` for arcs with parallel end tangents or turning by π or more.
    pub fn rational_quad(&self) -> Option<RationalQuad> {
        self.rational_quad_in(&self.frame())
    }

    /// [`ConicArc::rational_quad`] with the arc's frame given (`f` = [`ConicArc::frame`]: the
    /// frame is computed once where several of these are needed).
    pub fn rational_quad_in(&self, f: &EndFrame) -> Option<RationalQuad> {
        let p1 = Self::control_point_in(f)?;
        let w = (f.mu_parabola / self.mu).sqrt();
        (w.is_finite() && w > 0.0).then_some(RationalQuad {
            p0: self.p0,
            p1,
            p2: self.p2,
            w,
        })
    }

    /// The angle φ_c ∈ (0, π) between T0 and the chord, in the sense of turning: the arc is swept
    /// by the rays from P0 with directions rotating from T0 (φ = 0) to ĉ (φ = φ_c).
    pub fn ray_span(&self) -> f64 {
        let f = self.frame();
        (f.sense * det(f.t0, f.chord)).atan2(f.t0.dot(f.chord))
    }

    /// The point of the arc on the ray from P0 at angle φ ∈ [0, φ_c] from T0 (in the sense of
    /// turning): P0 + r v with r = −[T0, v] L2(P0) / ([T0, v][T2, v] − μ [ĉ, v]²), the second
    /// intersection of the ray with Q_μ = 0.
    pub fn point_on_ray(&self, phi: f64) -> DVec2 {
        let f = self.frame();
        let (s, c) = (f.sense * phi).sin_cos();
        let v = DVec2::new(f.t0.x * c - f.t0.y * s, f.t0.x * s + f.t0.y * c);
        let l2p0 = det(f.t2, f.p0 - f.p2);
        let a = det(f.t0, v);
        let den = a * det(f.t2, v) - self.mu * det(f.chord, v).powi(2);
        f.p0 + v * (-a * l2p0 / den)
    }

    /// `n + 1` points from P0 to P2 (equal steps of the ray angle; n ≥ 1).
    pub fn sample(&self, n: usize) -> Vec<DVec2> {
        let n = n.max(1);
        let span = self.ray_span();
        let mut pts: Vec<DVec2> = (0..=n)
            .map(|i| self.point_on_ray(span * i as f64 / n as f64))
            .collect();
        pts[0] = self.p0;
        pts[n] = self.p2;
        pts
    }

    /// Whether x lies on the arc's side of the chord (or on the chord line).
    pub fn on_arc_side(&self, x: DVec2) -> bool {
        let f = self.frame();
        let m = det(f.chord, x - f.p0);
        // T0 points into the side where sense · M < 0.
        f.sense * m <= 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn circle_arc(a: f64, b: f64) -> ConicArc {
        // Unit circle from angle a to angle b (counter-clockwise): it is an ellipse of the pencil.
        let p = |t: f64| DVec2::new(t.cos(), t.sin());
        let tn = |t: f64| DVec2::new(-t.sin(), t.cos());
        let f = EndFrame::new(p(a), tn(a), p(b), tn(b)).expect("valid");
        let mu = f.mu_through(p(0.5 * (a + b))).expect("off chord");
        ConicArc::from_frame(&f, mu).expect("admissible")
    }

    #[test]
    fn circle_arcs_of_any_turning_lie_on_the_circle() {
        for &(a, b) in &[(0.0, 0.3), (0.2, 2.0), (0.0, PI), (-1.0, 3.5), (0.0, 6.0)] {
            let arc = circle_arc(a, b);
            assert_eq!(arc.kind(), ConicKind::Ellipse);
            assert!((arc.turning() - (b - a)).abs() < 1e-12);
            for p in arc.sample(40) {
                assert!((p.length() - 1.0).abs() < 1e-12, "{a} {b}: {}", p.length());
                // The implicit form vanishes there too.
                assert!(arc.implicit().value(p).abs() < 1e-12);
            }
            // The samples go the long way round for turning > π: their polar angles are
            // monotone from a to b.
            let pts = arc.sample(60);
            let mut prev = a;
            for p in &pts[1..] {
                let mut ang = p.y.atan2(p.x);
                while ang < prev - 1e-9 {
                    ang += 2.0 * PI;
                }
                assert!(ang >= prev - 1e-9 && ang <= b + 1e-9);
                prev = ang;
            }
            // Rational Bézier only below π.
            assert_eq!(arc.rational_quad().is_some(), b - a < PI - 1e-12);
        }
    }

    #[test]
    fn parabola_and_weights() {
        // y = x² from x = −1 to x = 2: tangents (1, 2x); control point (0.5, −2).
        let p0 = DVec2::new(-1.0, 1.0);
        let p2 = DVec2::new(2.0, 4.0);
        let arc =
            ConicArc::parabolic(p0, DVec2::new(1.0, -2.0), p2, DVec2::new(1.0, 4.0)).expect("ok");
        assert_eq!(arc.kind(), ConicKind::Parabola);
        let q = arc.rational_quad().expect("turning < π");
        assert!((q.p1 - DVec2::new(0.5, -2.0)).length() < 1e-12);
        assert!((q.w - 1.0).abs() < 1e-12);
        for p in arc.sample(20) {
            assert!((p.y - p.x * p.x).abs() < 1e-11, "{p}");
        }
        let imp = arc.implicit();
        assert_eq!(imp.kind(), ConicKind::Parabola);
        // Round trip through the Bézier and other weights.
        for w in [0.3, 0.9, 1.0, 1.7, 5.0] {
            let rq = RationalQuad { w, ..q };
            let a = ConicArc::from_rational_quad(&rq).expect("valid");
            assert!((a.rational_quad().expect("has").w - w).abs() < 1e-12);
            let k = a.implicit();
            for i in 0..=10 {
                let x = rq.eval(i as f64 / 10.0);
                assert!(k.value(x).abs() < 1e-12, "w {w}");
                assert!(a.q(x).abs() < 1e-12, "w {w}");
            }
            let want = if w < 1.0 {
                ConicKind::Ellipse
            } else if w > 1.0 {
                ConicKind::Hyperbola
            } else {
                ConicKind::Parabola
            };
            assert_eq!(a.kind(), want);
            assert_eq!(k.kind(), want);
        }
    }

    #[test]
    fn invalid_configurations_are_errors() {
        let o = DVec2::ZERO;
        let x = DVec2::X;
        // Coincident ends.
        assert!(ConicArc::new(o, x, o, x, 1.0).is_err());
        // S-shaped (tangents on opposite sides of the chord).
        assert!(
            ConicArc::new(
                o,
                DVec2::new(1.0, 1.0),
                DVec2::new(2.0, 0.0),
                DVec2::new(1.0, 1.0),
                1.0
            )
            .is_err()
        );
        // Parabola of a half circle.
        assert!(ConicArc::parabolic(x, DVec2::Y, -x, -DVec2::Y).is_err());
        // μ ≤ 0, NaN.
        assert!(
            ConicArc::new(
                o,
                DVec2::new(1.0, 1.0),
                DVec2::new(2.0, 0.0),
                DVec2::new(1.0, -1.0),
                -1.0
            )
            .is_err()
        );
        assert!(
            ConicArc::new(
                o,
                DVec2::new(f64::NAN, 1.0),
                DVec2::new(2.0, 0.0),
                DVec2::new(1.0, -1.0),
                1.0
            )
            .is_err()
        );
        // A hyperbola cannot turn by more than π.
        let f = EndFrame::new(x, DVec2::Y, DVec2::new(-0.5, -0.8), DVec2::new(0.8, -0.5))
            .expect("valid");
        assert!(f.turning > PI);
        assert!(ConicArc::from_frame(&f, 0.5 * f.mu_parabola).is_err());
        assert!(ConicArc::from_frame(&f, 2.0 * f.mu_parabola).is_ok());
    }

    #[test]
    fn turns_below_agrees_with_the_turning_angle() {
        // End tangents turning by θ over the chord along +x, for θ from well inside (0, 2π) to
        // within a few ulps of each tested limit on both sides, both senses; `turns_below`
        // must decide `turning < limit` exactly as the computed angle does.
        let limits = [1e-5, 0.3, 1.0, 2.0, PI - 0.5, NEAR_PI, PI];
        let mut angles = vec![0.1, 0.7, 1.5, 2.5, 3.0, 3.1, 4.0, 6.0];
        for &l in &limits {
            for k in 0..45 {
                let e = l * 10f64.powi(-k / 3 - 1);
                angles.extend([l - e, l + e]);
            }
            for u in [-3.0, -1.0, 0.0, 1.0, 3.0] {
                angles.push(l + u * l * f64::EPSILON);
            }
        }
        let (mut checked, mut close) = (0, 0);
        for &theta in &angles {
            for &a in &[1e-6, 0.05, 0.3, 1.0] {
                for &sense in &[1.0f64, -1.0] {
                    // T0 at angle sense·a above the chord, T2 turned by θ from it (in the sense).
                    let t0 = DVec2::from_angle(sense * a);
                    let t2 = DVec2::from_angle(sense * (a - theta));
                    let (p0, p2) = (DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.0));
                    let Ok(f) = EndFrame::new(p0, t0, p2, t2) else {
                        continue;
                    };
                    let g = EndFrame::new_without_turning(p0, t0, p2, t2).expect("same frame");
                    assert!(g.turning.is_nan());
                    assert_eq!((g.p0, g.t0, g.t2, g.chord), (f.p0, f.t0, f.t2, f.chord));
                    assert_eq!(g.mu_parabola.to_bits(), f.mu_parabola.to_bits());
                    assert_eq!(g.with_turning().turning.to_bits(), f.turning.to_bits());
                    assert_eq!(g.turns_below_pi(), f.turning < PI, "θ {theta}, a {a}");
                    for &l in &limits {
                        assert_eq!(g.turns_below(l), f.turning < l, "θ {theta}, limit {l}");
                        if (f.turning - l).abs() <= 1e-9 * l {
                            close += 1;
                        }
                    }
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000 && close > 100, "{checked} {close}");
    }
}

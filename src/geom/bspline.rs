//! The uniform quadratic B-spline of a control polyline x_0, …, x_N (Käferböck section 2.5):
//! evaluation, derivatives, Euclidean curvature, the exact chain of quadratic Bézier arcs, and the
//! curvature-continuity check at the joints (curvature continuous ⇔ the control polyline is an
//! affine arc length polyline).
//!
//! Parameter: t ∈ [0, N − 1]. Segment j = 0..N−2 covers [j, j + 1] with u = t − j:
//!
//! p_j(u) = ½(1 − u)² x_j + (½ + u − u²) x_{j+1} + ½u² x_{j+2}
//!        = x_{j+1} − ½(1 − u)² v_j + ½u² v_{j+1}        (v_j = x_{j+1} − x_j),
//!
//! the quadratic Bézier arc with control points (x_j + x_{j+1})/2, x_{j+1}, (x_{j+1} + x_{j+2})/2.
//! With the knots t_j = j of Käferböck's Theorem 4 this is f(τ) = Σ B_j²(τ) x_j at τ = t + 2.

use glam::DVec2;

use super::bezier::Bezier;
use super::curve::{Derivs, MAX_DERIV, ParamCurve, det};
use super::error::{Degenerate, GeomError, NonFinite};

/// A uniform quadratic B-spline curve, given by its control polygon (at least 3 finite points).
/// Serialises as `{"control": [[x, y], …]}`; deserialisation validates like [`Self::new`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "BSplineRepr")]
pub struct QuadraticBSpline {
    control: Vec<DVec2>,
}

#[derive(serde::Deserialize)]
struct BSplineRepr {
    control: Vec<DVec2>,
}

impl TryFrom<BSplineRepr> for QuadraticBSpline {
    type Error = GeomError;
    fn try_from(r: BSplineRepr) -> Result<Self, GeomError> {
        Self::new(r.control)
    }
}

/// The Euclidean curvature on both sides of one joint of a [`QuadraticBSpline`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct JointCurvature {
    /// The joint's parameter t = j (between segments j − 1 and j), j = 1..N−2; the joint point
    /// is the edge midpoint (x_j + x_{j+1}) / 2.
    pub t: f64,
    /// κ at the end of segment j − 1 (from its own derivatives).
    pub left: f64,
    /// κ at the start of segment j.
    pub right: f64,
    /// right / left; by Käferböck section 2.5 this is A_{j+1} / A_j. `None` where left = 0.
    pub ratio: Option<f64>,
    /// |right − left| / max(|left|, |right|) (0 when both vanish).
    pub relative_jump: f64,
}

impl QuadraticBSpline {
    /// The B-spline of a control polygon. Errors: fewer than 3 points ([`GeomError::Invalid`]),
    /// a NaN or infinite coordinate ([`GeomError::NonFinite`]). Coincident points are allowed
    /// (the curve then has a point with zero velocity, where curvature reports an error).
    pub fn new(control: Vec<DVec2>) -> Result<Self, GeomError> {
        crate::geom::error::check_control_points(&control, "a quadratic B-spline", 3)?;
        Ok(Self { control })
    }

    /// The control polygon x_0, …, x_N.
    pub fn control(&self) -> &[DVec2] {
        &self.control
    }

    /// The number of parabolic segments, N − 1.
    pub fn segment_count(&self) -> usize {
        self.control.len() - 2
    }

    /// The segment containing t and the local parameter u = t − j (t is clamped to the segment
    /// range; the joint t = j belongs to segment j, the end t = N − 1 to the last segment; t
    /// outside the domain extrapolates the end segment's polynomial).
    fn locate(&self, t: f64) -> (usize, f64) {
        super::curve::unit_piece(t, self.segment_count())
    }

    /// p(t) and its derivatives up to `order` (p'(t) = (1 − u) v_j + u v_{j+1},
    /// p''(t) = v_{j+1} − v_j, higher ones zero); see the module formula.
    pub fn derivs_at(&self, t: f64, order: usize) -> Derivs {
        let (j, u) = self.locate(t);
        let x = &self.control;
        let (v0, v1) = (x[j + 1] - x[j], x[j + 2] - x[j + 1]);
        let mut d = [DVec2::ZERO; MAX_DERIV + 1];
        d[0] = x[j + 1] - 0.5 * (1.0 - u) * (1.0 - u) * v0 + 0.5 * u * u * v1;
        if order >= 1 {
            d[1] = (1.0 - u) * v0 + u * v1;
        }
        if order >= 2 {
            d[2] = v1 - v0;
        }
        d
    }

    /// The Euclidean curvature κ(t) = det(p', p'') / |p'|³. Errors: a point with zero velocity
    /// ([`GeomError::Degenerate`]) or a non-finite t.
    pub fn curvature(&self, t: f64) -> Result<f64, GeomError> {
        if !t.is_finite() {
            return Err(NonFinite::Value {
                name: "parameter t",
                value: t,
            }
            .into());
        }
        let d = self.derivs_at(t, 2);
        curvature_of(d[1], d[2])
    }

    /// The exact chain of quadratic Bézier arcs: segment j has control points
    /// (x_j + x_{j+1})/2, x_{j+1}, (x_{j+1} + x_{j+2})/2 and parameter u = t − j. Errors only if
    /// a midpoint overflows ([`GeomError::NonFinite`]).
    pub fn to_quadratic_beziers(&self) -> Result<Vec<Bezier>, GeomError> {
        self.control
            .windows(3)
            .map(|w| Bezier::new(vec![0.5 * w[0] + 0.5 * w[1], w[1], 0.5 * w[1] + 0.5 * w[2]]))
            .collect()
    }

    /// The curvature on both sides of each joint t = j, j = 1..N−2 (Käferböck section 2.5): from
    /// the left segment's end, κ⁻ = det(p'_{j−1}(1), p''_{j−1}) / |p'|³ = A_j / |v_j|³, and from
    /// the right segment's start, κ⁺ = A_{j+1} / |v_j|³; the jump ratio is A_{j+1} / A_j, so the
    /// spline is curvature continuous iff its control polygon is an affine arc length polyline.
    /// Each value here is evaluated from the segments' own derivatives. Errors: a joint with zero
    /// velocity (a zero edge v_j), [`GeomError::Degenerate`].
    pub fn curvature_continuity(&self) -> Result<Vec<JointCurvature>, GeomError> {
        let x = &self.control;
        (1..self.segment_count())
            .map(|j| {
                // Segment j − 1 at u = 1 and segment j at u = 0, each from its own control points.
                let (a0, a1) = (x[j] - x[j - 1], x[j + 1] - x[j]);
                let (b0, b1) = (x[j + 1] - x[j], x[j + 2] - x[j + 1]);
                let left = curvature_of(a1, a1 - a0)?;
                let right = curvature_of(b0, b1 - b0)?;
                let big = left.abs().max(right.abs());
                let relative_jump = if big == 0.0 {
                    0.0
                } else {
                    (right - left).abs() / big
                };
                Ok(JointCurvature {
                    t: j as f64,
                    left,
                    right,
                    ratio: (left != 0.0).then(|| right / left),
                    relative_jump,
                })
            })
            .collect()
    }

    /// The largest [`JointCurvature::relative_jump`] (0 for a single segment).
    pub fn max_relative_curvature_jump(&self) -> Result<f64, GeomError> {
        Ok(self
            .curvature_continuity()?
            .iter()
            .map(|j| j.relative_jump)
            .fold(0.0, f64::max))
    }
}

fn curvature_of(d1: DVec2, d2: DVec2) -> Result<f64, GeomError> {
    let s = d1.length();
    if s == 0.0 {
        return Err(Degenerate::ZeroVelocity.into());
    }
    let k = det(d1, d2) / (s * s * s);
    if k.is_finite() {
        Ok(k)
    } else {
        Err(NonFinite::Computed("curvature").into())
    }
}

impl ParamCurve for QuadraticBSpline {
    fn domain(&self) -> (f64, f64) {
        (0.0, self.segment_count() as f64)
    }
    fn derivs(&self, t: f64, order: usize) -> Derivs {
        self.derivs_at(t, order)
    }
    /// The joints t = 1, …, N − 2.
    fn breaks(&self) -> Vec<f64> {
        (1..self.segment_count()).map(|j| j as f64).collect()
    }
    /// The exact quadratic Bézier chain of [`QuadraticBSpline::to_quadratic_beziers`].
    fn bernstein_pieces(&self) -> Option<Vec<(Bezier, f64, f64)>> {
        self.to_quadratic_beziers().ok().map(|v| {
            v.into_iter()
                .enumerate()
                .map(|(j, b)| (b, j as f64, (j + 1) as f64))
                .collect()
        })
    }
}

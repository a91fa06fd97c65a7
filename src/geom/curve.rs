//! The one small set of traits every algorithm takes: a parametric plane curve on a closed
//! interval with derivatives up to order [`MAX_DERIV`].
//!
//! Bézier curves, paths and formula curves implement [`ParamCurve`]. Algorithms that can do
//! better on polynomial pieces (exact root isolation of det(f', f'')) ask
//! [`ParamCurve::bernstein_pieces`]; everything else uses only `domain` and `derivs`.

use glam::DVec2;

use super::bezier::Bezier;

/// Highest derivative order every [`ParamCurve`] provides (dk/dr needs 5, its derivative 6).
pub const MAX_DERIV: usize = 6;

/// `d[k]` is the k-th derivative f^(k)(t) for k = 0..=MAX_DERIV (entries above the requested
/// order may be zero).
pub type Derivs = [DVec2; MAX_DERIV + 1];

/// A parametric plane curve f: [a, b] → R² (f64 throughout).
pub trait ParamCurve {
    /// The parameter interval `(a, b)`, a < b.
    fn domain(&self) -> (f64, f64);

    /// f(t), f'(t), …, f^(order)(t) with `order ≤ MAX_DERIV`; entries above `order` are
    /// unspecified (usually zero). Must be exact up to rounding (no finite differences).
    fn derivs(&self, t: f64, order: usize) -> Derivs;

    /// f(t), f'(t), f''(t): `derivs(t, 2)`'s first three entries (a curve with a cheaper way
    /// to the frame of its Hausdorff samples overrides this; the values must be the same).
    fn jet2(&self, t: f64) -> [DVec2; 3] {
        let d = self.derivs(t, 2);
        [d[0], d[1], d[2]]
    }

    /// f(t).
    fn eval(&self, t: f64) -> DVec2 {
        self.derivs(t, 0)[0]
    }

    /// f'(t).
    fn deriv(&self, t: f64) -> DVec2 {
        self.derivs(t, 1)[1]
    }

    /// Interior parameters where the curve is not smooth (joints of a path). Algorithms that
    /// integrate or search split there. Sorted, strictly inside the domain.
    fn breaks(&self) -> Vec<f64> {
        Vec::new()
    }

    /// Where the curve is piecewise polynomial: its pieces as Bézier curves with the parameter
    /// sub-interval `[t0, t1]` each covers (the Bézier's own parameter u ∈ [0, 1] maps to
    /// t = t0 + u (t1 − t0)). `None` for curves that are not (formula curves).
    fn bernstein_pieces(&self) -> Option<Vec<(Bezier, f64, f64)>> {
        None
    }

    /// Where the curve is a chain of conic arcs and line segments, one per interval between its
    /// domain ends and [`Self::breaks`]: the sign of det(f', f'') on each (+1 or −1 on an arc,
    /// 0 on a line). Affine curvature is constant on a conic, so such a curve has no sextactic
    /// points, no cusps inside its pieces and inflections only at joints, and
    /// [`super::critical`] answers from the signs instead of searching (a search would find the
    /// rounding noise of dk/dr ≡ 0). `None` for other curves.
    fn conic_chain_signs(&self) -> Option<Vec<f64>> {
        None
    }
}

/// A reference is the curve it points to: every method forwards (a default method here would
/// silently drop the curve's own answer, e.g. a conic chain's exact signs).
impl<C: ParamCurve + ?Sized> ParamCurve for &C {
    fn domain(&self) -> (f64, f64) {
        (**self).domain()
    }
    fn derivs(&self, t: f64, order: usize) -> Derivs {
        (**self).derivs(t, order)
    }
    fn jet2(&self, t: f64) -> [DVec2; 3] {
        (**self).jet2(t)
    }
    fn eval(&self, t: f64) -> DVec2 {
        (**self).eval(t)
    }
    fn deriv(&self, t: f64) -> DVec2 {
        (**self).deriv(t)
    }
    fn breaks(&self) -> Vec<f64> {
        (**self).breaks()
    }
    fn bernstein_pieces(&self) -> Option<Vec<(Bezier, f64, f64)>> {
        (**self).bernstein_pieces()
    }
    fn conic_chain_signs(&self) -> Option<Vec<f64>> {
        (**self).conic_chain_signs()
    }
}

/// For a curve made of `pieces` unit-parameter pieces (piece j on [j, j + 1]): the piece
/// containing t and the local parameter u = t − j. The joint t = j belongs to piece j, the end
/// to the last piece; t outside the domain (or NaN) goes to the end pieces with u outside
/// [0, 1], so a piece's own formula extrapolates.
pub fn unit_piece(t: f64, pieces: usize) -> (usize, f64) {
    let last = pieces.saturating_sub(1);
    let j = if t.is_nan() || t <= 0.0 {
        0
    } else {
        (t.floor() as usize).min(last)
    };
    (j, t - j as f64)
}

/// The determinant [u, v] = u.x v.y − u.y v.x.
#[inline]
pub fn det(u: DVec2, v: DVec2) -> f64 {
    u.perp_dot(v)
}

/// Distance from `p` to the segment [a, b] (to a when a = b).
#[inline]
pub fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let l2 = ab.length_squared();
    let t = if l2 > 0.0 {
        ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + t * ab)).length()
}

/// A curve given by a closure returning the derivatives (tests, adapters).
pub struct FnCurve<F: Fn(f64, usize) -> Derivs> {
    /// Parameter interval.
    pub domain: (f64, f64),
    /// `f(t, order)` returns the derivatives up to `order`.
    pub f: F,
}

impl<F: Fn(f64, usize) -> Derivs> std::fmt::Debug for FnCurve<F> {
    fn fmt(&self, fmt: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        fmt.debug_struct("FnCurve")
            .field("domain", &self.domain)
            .finish()
    }
}

impl<F: Fn(f64, usize) -> Derivs> ParamCurve for FnCurve<F> {
    fn domain(&self) -> (f64, f64) {
        self.domain
    }
    fn derivs(&self, t: f64, order: usize) -> Derivs {
        (self.f)(t, order)
    }
}

pub use super::error::GeomError;

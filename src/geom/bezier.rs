//! Bézier curves of any degree (1..=[`MAX_DEGREE`] and beyond): evaluation by de Casteljau,
//! hodographs (derivatives of any order), subdivision, degree elevation, reversal, bounding box and
//! affine maps. The parameter is u ∈ [0, 1].

use glam::{DAffine2, DVec2};

use super::curve::{Derivs, MAX_DERIV, ParamCurve};
use super::error::GeomError;

/// The highest degree the editor and the tests exercise; the code itself has no limit.
pub const MAX_DEGREE: usize = 20;

/// A Bézier curve with control points `p[0..=d]` (degree d = len − 1 ≥ 1).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "BezierRepr", into = "BezierRepr")]
pub struct Bezier {
    points: Vec<DVec2>,
}

/// The serialised form (control points), validated again when read.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
struct BezierRepr {
    points: Vec<DVec2>,
}

impl TryFrom<BezierRepr> for Bezier {
    type Error = GeomError;
    fn try_from(r: BezierRepr) -> Result<Self, GeomError> {
        Bezier::new(r.points)
    }
}

impl From<Bezier> for BezierRepr {
    fn from(b: Bezier) -> Self {
        BezierRepr { points: b.points }
    }
}

/// Binomial coefficient C(n, k) as f64 (exact for the degrees used here).
pub fn binomial(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    let k = k.min(n - k);
    let mut r = 1.0f64;
    for i in 0..k {
        r = r * (n - i) as f64 / (i + 1) as f64;
    }
    r.round()
}

impl Bezier {
    /// A Bézier from its control points: at least 2, all finite.
    pub fn new(points: Vec<DVec2>) -> Result<Self, GeomError> {
        crate::geom::error::check_control_points(&points, "a Bézier curve", 2)?;
        Ok(Self { points })
    }

    /// Control points.
    pub fn points(&self) -> &[DVec2] {
        &self.points
    }

    /// Mutable control points (the caller keeps them finite).
    pub fn points_mut(&mut self) -> &mut Vec<DVec2> {
        &mut self.points
    }

    /// Degree d.
    pub fn degree(&self) -> usize {
        self.points.len() - 1
    }

    /// f(u) by de Casteljau's algorithm (stable for any degree).
    pub fn eval(&self, u: f64) -> DVec2 {
        de_casteljau(&self.points, u)
    }

    /// The hodograph: the derivative curve, of degree d − 1 (for d = 1, a constant "curve"
    /// returned with one control point in [`Self::hodograph_points`]).
    pub fn hodograph_points(&self) -> Vec<DVec2> {
        let d = self.degree() as f64;
        self.points.windows(2).map(|w| (w[1] - w[0]) * d).collect()
    }

    /// Control points of the k-th derivative (a Bézier of degree d − k); empty when k > d.
    pub fn derivative_points(&self, k: usize) -> Vec<DVec2> {
        let mut pts = self.points.clone();
        for _ in 0..k {
            if pts.len() <= 1 {
                return Vec::new();
            }
            let d = (pts.len() - 1) as f64;
            pts = pts.windows(2).map(|w| (w[1] - w[0]) * d).collect();
        }
        pts
    }

    /// f^(k)(u) for any k (zero when k > d).
    pub fn derivative(&self, u: f64, k: usize) -> DVec2 {
        let pts = self.derivative_points(k);
        if pts.is_empty() {
            DVec2::ZERO
        } else {
            de_casteljau(&pts, u)
        }
    }

    /// f(u), f'(u), …, f^(order)(u) with `order ≤ MAX_DERIV`, from one de Casteljau triangle:
    /// the level with k + 1 points gives f^(k)(u) = d!/(d − k)! Δ^k of those points.
    pub fn derivs_at(&self, u: f64, order: usize) -> Derivs {
        let mut out = [DVec2::ZERO; MAX_DERIV + 1];
        let n = self.points.len();
        let d = n - 1;
        let order = order.min(MAX_DERIV).min(d);
        let mut stack = [DVec2::ZERO; 32];
        let mut heap;
        let buf: &mut [DVec2] = if n <= 32 {
            stack[..n].copy_from_slice(&self.points);
            &mut stack[..n]
        } else {
            heap = self.points.clone();
            &mut heap
        };
        // After `level` steps the buffer holds d − level + 1 points.
        let mut level = 0;
        loop {
            let remaining = d - level; // points - 1
            if remaining <= order {
                // k = remaining: Δ^k of these k + 1 points, times d!/(d − k)!.
                let k = remaining;
                let mut diff = [DVec2::ZERO; MAX_DERIV + 1];
                diff[..=k].copy_from_slice(&buf[..=k]);
                for m in 0..k {
                    for i in 0..k - m {
                        diff[i] = diff[i + 1] - diff[i];
                    }
                }
                let mut fac = 1.0;
                for j in 0..k {
                    fac *= (d - j) as f64;
                }
                out[k] = diff[0] * fac;
            }
            if remaining == 0 {
                break;
            }
            for i in 0..remaining {
                buf[i] = buf[i].lerp(buf[i + 1], u);
            }
            level += 1;
        }
        out
    }

    /// Split at u into the pieces on [0, u] and [u, 1].
    pub fn subdivide(&self, u: f64) -> (Bezier, Bezier) {
        let n = self.points.len();
        let mut left = Vec::with_capacity(n);
        let mut right = Vec::with_capacity(n);
        let mut work = self.points.clone();
        left.push(work[0]);
        right.push(work[n - 1]);
        for level in 1..n {
            for i in 0..n - level {
                work[i] = work[i].lerp(work[i + 1], u);
            }
            left.push(work[0]);
            right.push(work[n - 1 - level]);
        }
        right.reverse();
        (Bezier { points: left }, Bezier { points: right })
    }

    /// The piece on [u0, u1] reparametrised to [0, 1] (u0 > u1 gives the reversed piece).
    pub fn segment(&self, u0: f64, u1: f64) -> Bezier {
        let (_, right) = self.subdivide(u0);
        if (1.0 - u0).abs() < f64::MIN_POSITIVE {
            return right;
        }
        let s = (u1 - u0) / (1.0 - u0);
        right.subdivide(s).0
    }

    /// The same curve as a Bézier of degree d + 1.
    pub fn elevate(&self) -> Bezier {
        let n = self.degree();
        let p = &self.points;
        let mut q = Vec::with_capacity(n + 2);
        q.push(p[0]);
        for i in 1..=n {
            let a = i as f64 / (n + 1) as f64;
            q.push(p[i - 1] * a + p[i] * (1.0 - a));
        }
        q.push(p[n]);
        Bezier { points: q }
    }

    /// The same curve traversed backwards (f(1 − u)).
    pub fn reversed(&self) -> Bezier {
        let mut p = self.points.clone();
        p.reverse();
        Bezier { points: p }
    }

    /// The image under an affine map x ↦ M x + v (Bézier curves are affinely invariant).
    pub fn transformed(&self, map: &DAffine2) -> Bezier {
        Bezier {
            points: self
                .points
                .iter()
                .map(|&p| map.transform_point2(p))
                .collect(),
        }
    }

    /// Tight axis-aligned bounding box `(min, max)`: end points and the interior extrema of each
    /// coordinate (roots of the hodograph's components, isolated exactly in Bernstein form).
    pub fn bounding_box(&self) -> (DVec2, DVec2) {
        let mut lo = self.points[0].min(self.points[self.degree()]);
        let mut hi = self.points[0].max(self.points[self.degree()]);
        let hod = self.hodograph_points();
        for axis in 0..2 {
            let coeffs: Vec<f64> = hod.iter().map(|p| p[axis]).collect();
            for u in super::bernstein::roots_in_unit(&coeffs, 1e-15) {
                let p = self.eval(u);
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        (lo, hi)
    }

    /// Bounding box of the control polygon (contains the curve; cheap).
    pub fn control_box(&self) -> (DVec2, DVec2) {
        let mut lo = self.points[0];
        let mut hi = self.points[0];
        for &p in &self.points {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        (lo, hi)
    }
}

/// de Casteljau evaluation of the Bézier with control points `pts` at u.
pub fn de_casteljau(pts: &[DVec2], u: f64) -> DVec2 {
    match pts.len() {
        0 => DVec2::ZERO,
        1 => pts[0],
        2 => pts[0].lerp(pts[1], u),
        n if n <= 32 => {
            let mut buf = [DVec2::ZERO; 32];
            buf[..n].copy_from_slice(pts);
            for level in 1..n {
                for i in 0..n - level {
                    buf[i] = buf[i].lerp(buf[i + 1], u);
                }
            }
            buf[0]
        }
        n => {
            let mut buf = pts.to_vec();
            for level in 1..n {
                for i in 0..n - level {
                    buf[i] = buf[i].lerp(buf[i + 1], u);
                }
            }
            buf[0]
        }
    }
}

impl ParamCurve for Bezier {
    fn domain(&self) -> (f64, f64) {
        (0.0, 1.0)
    }
    fn derivs(&self, t: f64, order: usize) -> Derivs {
        self.derivs_at(t, order)
    }
    fn bernstein_pieces(&self) -> Option<Vec<(Bezier, f64, f64)>> {
        Some(vec![(self.clone(), 0.0, 1.0)])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Bezier {
        Bezier::new(vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(3.0, 3.0),
            DVec2::new(4.0, 0.5),
            DVec2::new(6.0, -1.0),
        ])
        .expect("valid")
    }

    /// Power-basis evaluation Σ C(d,i) u^i (1−u)^(d−i) p_i as the independent reference.
    fn bernstein_sum(p: &[DVec2], u: f64) -> DVec2 {
        let d = p.len() - 1;
        p.iter()
            .enumerate()
            .map(|(i, &pi)| pi * binomial(d, i) * u.powi(i as i32) * (1.0 - u).powi((d - i) as i32))
            .sum()
    }

    #[test]
    fn eval_matches_bernstein_sum_up_to_degree_20() {
        for d in 1..=MAX_DEGREE {
            let pts: Vec<DVec2> = (0..=d)
                .map(|i| {
                    DVec2::new(
                        (i as f64 * 0.7).sin() * 3.0,
                        (i as f64 * 1.3).cos() + i as f64,
                    )
                })
                .collect();
            let b = Bezier::new(pts.clone()).expect("valid");
            for k in 0..=10 {
                let u = k as f64 / 10.0;
                let diff = (b.eval(u) - bernstein_sum(&pts, u)).length();
                assert!(diff < 1e-9, "degree {d} u {u}: {diff}");
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences_of_closed_form() {
        // Closed form of the cubic (t, t^3) as a Bézier: derivative (1, 3t^2), second (0, 6t).
        let b = Bezier::new(vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0 / 3.0, 0.0),
            DVec2::new(2.0 / 3.0, 0.0),
            DVec2::new(1.0, 1.0),
        ])
        .expect("valid");
        for k in 0..=8 {
            let t = k as f64 / 8.0;
            let d = b.derivs_at(t, 4);
            assert!((d[0] - DVec2::new(t, t * t * t)).length() < 1e-14);
            assert!((d[1] - DVec2::new(1.0, 3.0 * t * t)).length() < 1e-13);
            assert!((d[2] - DVec2::new(0.0, 6.0 * t)).length() < 1e-12);
            assert!((d[3] - DVec2::new(0.0, 6.0)).length() < 1e-12);
            assert_eq!(d[4], DVec2::ZERO);
            assert!((b.derivative(t, 2) - d[2]).length() < 1e-12);
        }
    }

    #[test]
    fn one_pass_derivatives_match_hodographs_up_to_degree_20() {
        for d in 1..=MAX_DEGREE {
            let pts: Vec<DVec2> = (0..=d)
                .map(|i| DVec2::new(i as f64, ((i * i) % 7) as f64 - 3.0))
                .collect();
            let b = Bezier::new(pts).expect("valid");
            for j in 0..=4 {
                let u = j as f64 / 4.0;
                let all = b.derivs_at(u, MAX_DERIV);
                for (k, v) in all.iter().enumerate() {
                    let h = b.derivative(u, k);
                    assert!(
                        (*v - h).length()
                            <= 1e-12 * h.length().max(1.0) * (d as f64).powi(k as i32),
                        "d {d} k {k}"
                    );
                }
            }
        }
    }

    #[test]
    fn subdivision_reproduces_curve() {
        let b = sample();
        let (l, r) = b.subdivide(0.3);
        for k in 0..=10 {
            let s = k as f64 / 10.0;
            assert!((l.eval(s) - b.eval(0.3 * s)).length() < 1e-13);
            assert!((r.eval(s) - b.eval(0.3 + 0.7 * s)).length() < 1e-13);
        }
        let seg = b.segment(0.2, 0.9);
        for k in 0..=10 {
            let s = k as f64 / 10.0;
            assert!((seg.eval(s) - b.eval(0.2 + 0.7 * s)).length() < 1e-12);
        }
    }

    #[test]
    fn elevation_and_reversal_keep_the_curve() {
        let b = sample();
        let e = b.elevate().elevate();
        assert_eq!(e.degree(), b.degree() + 2);
        let r = b.reversed();
        for k in 0..=10 {
            let u = k as f64 / 10.0;
            assert!((e.eval(u) - b.eval(u)).length() < 1e-13);
            assert!((r.eval(u) - b.eval(1.0 - u)).length() < 1e-13);
        }
    }

    #[test]
    fn bounding_box_is_tight() {
        let b = sample();
        let (lo, hi) = b.bounding_box();
        let mut dlo = DVec2::splat(f64::INFINITY);
        let mut dhi = DVec2::splat(f64::NEG_INFINITY);
        for k in 0..=100_000 {
            let p = b.eval(k as f64 / 100_000.0);
            dlo = dlo.min(p);
            dhi = dhi.max(p);
        }
        assert!(
            (lo - dlo).length() < 1e-8 && (hi - dhi).length() < 1e-8,
            "{lo} {hi} {dlo} {dhi}"
        );
    }

    #[test]
    fn affine_map_commutes_with_evaluation() {
        let b = sample();
        let m = DAffine2::from_cols_array(&[2.0, 0.5, -1.0, 0.3, 4.0, -2.0]);
        let mb = b.transformed(&m);
        for k in 0..=10 {
            let u = k as f64 / 10.0;
            assert!((mb.eval(u) - m.transform_point2(b.eval(u))).length() < 1e-12);
        }
    }

    #[test]
    fn rejects_bad_input() {
        assert!(Bezier::new(vec![DVec2::ZERO]).is_err());
        assert!(Bezier::new(vec![DVec2::ZERO, DVec2::new(f64::NAN, 0.0)]).is_err());
        assert!(Bezier::new(vec![DVec2::ZERO, DVec2::new(f64::INFINITY, 0.0)]).is_err());
    }
}

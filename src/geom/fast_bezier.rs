//! A Bézier piece of degree ≤ 7 with its hodographs precomputed, for the many evaluations of the
//! conic spline search (f, f', f'' of cubics in one de Casteljau triangle); the same curve as
//! [`super::bezier::Bezier`] on a sub-interval [t0, t1] of a path's parameter.

use glam::DVec2;

use super::curve::{Derivs, MAX_DERIV, ParamCurve};

/// A Bézier piece of degree ≤ 7 with its derivative control points precomputed: f^(k)(t) by de
/// Casteljau on the k-th hodograph, scaled by (t1 − t0)^(−k) for the parameter t = t0 + u (t1 − t0).
#[derive(Debug, Clone)]
pub struct FastBezier {
    /// Parameter of the piece's start.
    pub t0: f64,
    /// Parameter of the piece's end.
    pub t1: f64,
    hodo: [[DVec2; 8]; 7],
    len: [usize; 7],
}

impl FastBezier {
    /// Whether [`FastBezier::new`] accepts these arguments.
    pub fn accepts(points: &[DVec2], t0: f64, t1: f64) -> bool {
        !(points.is_empty() || points.len() > 8 || t1.is_nan() || t0.is_nan() || t1 <= t0)
    }

    /// `None` for degree > 7, no points, or an empty interval.
    pub fn new(points: &[DVec2], t0: f64, t1: f64) -> Option<Self> {
        if !Self::accepts(points, t0, t1) {
            return None;
        }
        let mut hodo = [[DVec2::ZERO; 8]; 7];
        let mut len = [0usize; 7];
        hodo[0][..points.len()].copy_from_slice(points);
        len[0] = points.len();
        // The k-th hodograph from the (k−1)-th; higher ones of a point are zero (len 0).
        for k in 1..7 {
            let m = len[k - 1];
            if m <= 1 {
                break;
            }
            let d = (m - 1) as f64;
            for i in 0..m - 1 {
                hodo[k][i] = (hodo[k - 1][i + 1] - hodo[k - 1][i]) * d;
            }
            len[k] = m - 1;
        }
        Some(Self { t0, t1, hodo, len })
    }
}

impl ParamCurve for FastBezier {
    fn domain(&self) -> (f64, f64) {
        (self.t0, self.t1)
    }
    #[inline]
    fn jet2(&self, t: f64) -> [DVec2; 3] {
        if self.len[0] == 4 {
            return self.cubic_jet2(t);
        }
        let d = self.derivs(t, 2);
        [d[0], d[1], d[2]]
    }
    fn derivs(&self, t: f64, order: usize) -> Derivs {
        let h = self.t1 - self.t0;
        let u = (t - self.t0) / h;
        let mut out = [DVec2::ZERO; MAX_DERIV + 1];
        if self.len[0] == 4 && order <= 2 {
            let [p, d1, d2] = self.cubic_jet2(t);
            out[0] = p;
            out[1] = d1;
            out[2] = d2;
            return out;
        }
        let mut scale = 1.0;
        for k in 0..=order.min(MAX_DERIV) {
            let n = self.len[k];
            if n == 0 {
                break;
            }
            out[k] = de_casteljau_small(&self.hodo[k], n, u) * scale;
            scale /= h;
        }
        out
    }
}

impl FastBezier {
    /// f, f', f'' of a cubic (glyph outlines): one de Casteljau triangle gives f, and f', f''
    /// from the differences of its second and first levels.
    #[inline]
    fn cubic_jet2(&self, t: f64) -> [DVec2; 3] {
        let h = self.t1 - self.t0;
        let u = (t - self.t0) / h;
        let p = &self.hodo[0];
        let lerp = |a: DVec2, b: DVec2| a + (b - a) * u;
        let (a0, a1, a2) = (lerp(p[0], p[1]), lerp(p[1], p[2]), lerp(p[2], p[3]));
        let (b0, b1) = (lerp(a0, a1), lerp(a1, a2));
        [
            lerp(b0, b1),
            (b1 - b0) * (3.0 / h),
            (a2 - a1 * 2.0 + a0) * (6.0 / (h * h)),
        ]
    }
}

/// The point at u of the Bézier with the first n ≤ 8 of the control points `b` (de Casteljau;
/// unrolled for the degrees of glyph outlines, the same operations in the same order otherwise).
#[inline]
fn de_casteljau_small(b: &[DVec2; 8], n: usize, u: f64) -> DVec2 {
    let lerp = |p: DVec2, q: DVec2| p + (q - p) * u;
    match n {
        1 => b[0],
        2 => lerp(b[0], b[1]),
        3 => {
            let (p0, p1) = (lerp(b[0], b[1]), lerp(b[1], b[2]));
            lerp(p0, p1)
        }
        4 => {
            let (p0, p1, p2) = (lerp(b[0], b[1]), lerp(b[1], b[2]), lerp(b[2], b[3]));
            let (q0, q1) = (lerp(p0, p1), lerp(p1, p2));
            lerp(q0, q1)
        }
        _ => {
            let mut w = *b;
            for level in 1..n {
                for i in 0..n - level {
                    w[i] += (w[i + 1] - w[i]) * u;
                }
            }
            w[0]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_bezier_matches_the_core_bezier() {
        let pts = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 3.0),
            DVec2::new(4.0, -1.0),
            DVec2::new(6.0, 2.0),
            DVec2::new(7.5, 0.5),
        ];
        let b = crate::geom::bezier::Bezier::new(pts.clone()).expect("valid");
        let f = FastBezier::new(&pts, 2.0, 5.0).expect("degree 4");
        for i in 0..=10 {
            let u = i as f64 / 10.0;
            let want = b.derivs(u, 6);
            let got = f.derivs(2.0 + 3.0 * u, 6);
            for k in 0..=6 {
                let scaled = want[k] / 3f64.powi(k as i32);
                assert!(
                    (got[k] - scaled).length() <= 1e-12 * (1.0 + scaled.length()),
                    "{k}"
                );
            }
        }
        assert!(FastBezier::new(&pts, 1.0, 1.0).is_none());
        // Cubics up to f'' take their own path.
        let cubic = pts[..4].to_vec();
        let b = crate::geom::bezier::Bezier::new(cubic.clone()).expect("valid");
        let f = FastBezier::new(&cubic, -1.0, 1.0).expect("cubic");
        for i in 0..=10 {
            let u = i as f64 / 10.0;
            let want = b.derivs(u, 2);
            let got = f.derivs(-1.0 + 2.0 * u, 2);
            for k in 0..=2 {
                let scaled = want[k] / 2f64.powi(k as i32);
                assert!(
                    (got[k] - scaled).length() <= 1e-13 * (1.0 + scaled.length()),
                    "{k}"
                );
            }
        }
    }
}

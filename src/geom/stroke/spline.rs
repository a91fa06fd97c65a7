//! Clamped uniform cubic B-splines on [0, L] with m intervals of length h = L / m (the stroke
//! smoothing's curve; Cox–de Boor basis, The NURBS Book A2.2) and their Bézier segments.

use crate::geom::numeric::tolerance::KNOT_INTERVAL;
use glam::DVec2;

use super::super::bezier::Bezier;
use super::super::error::GeomError;

pub(super) struct Spline {
    pub(super) h: f64,
    pub(super) m: usize,
    pub(super) ctrl: Vec<DVec2>,
}

/// Knot u_k of the clamped knot vector (0,0,0,0,h,2h,…,L,L,L,L) with index k (0-based, length
/// m + 7); given as the knot position in units of h.
pub(super) fn knot(m: usize, k: usize) -> f64 {
    (k.saturating_sub(3)).min(m) as f64
}

/// The span j (0..m) containing x = t/h and the four nonzero basis values N_{j..j+3}
/// (Cox–de Boor, The NURBS Book A2.2).
pub(super) fn basis(m: usize, x: f64) -> (usize, [f64; 4]) {
    let j = if x.is_nan() || x <= 0.0 {
        0
    } else {
        (x.floor() as usize).min(m - 1)
    };
    let kspan = j + 3; // knot index of the span's left end
    let mut n = [0.0; 4];
    let mut left = [0.0; 4];
    let mut right = [0.0; 4];
    n[0] = 1.0;
    for d in 1..=3 {
        left[d] = x - knot(m, kspan + 1 - d);
        right[d] = knot(m, kspan + d) - x;
        let mut saved = 0.0;
        for r in 0..d {
            let den = right[r + 1] + left[d - r];
            let tmp = if den == 0.0 { 0.0 } else { n[r] / den };
            n[r] = saved + right[r + 1] * tmp;
            saved = left[d - r] * tmp;
        }
        n[d] = saved;
    }
    (j, n)
}

impl Spline {
    pub(super) fn eval(&self, t: f64) -> DVec2 {
        let (j, n) = basis(self.m, t / self.h);
        (0..4).map(|r| n[r] * self.ctrl[j + r]).sum()
    }

    /// The Bézier control points of span j. Inside (2 ≤ j ≤ m − 3, uniform knots around the
    /// span) the classical conversion of a uniform cubic B-spline span: (c₀ + 4c₁ + c₂)/6,
    /// (2c₁ + c₂)/3, (c₁ + 2c₂)/3, (c₁ + 4c₂ + c₃)/6. Near the clamped ends: the span's values at
    /// u = 0, 1/3, 2/3, 1 through the inverse of the cubic Bernstein interpolation matrix (exact
    /// up to rounding).
    pub(super) fn bezier(&self, j: usize) -> [DVec2; 4] {
        if j >= 2 && j + 3 <= self.m {
            let c = &self.ctrl[j..j + 4];
            return [
                (c[0] + 4.0 * c[1] + c[2]) / 6.0,
                (2.0 * c[1] + c[2]) / 3.0,
                (c[1] + 2.0 * c[2]) / 3.0,
                (c[1] + 4.0 * c[2] + c[3]) / 6.0,
            ];
        }
        let q: Vec<DVec2> = (0..4)
            .map(|i| {
                let x = j as f64 + i as f64 / 3.0;
                let (jj, n) = basis(self.m, x);
                (0..4).map(|r| n[r] * self.ctrl[jj + r]).sum()
            })
            .collect();
        // Inverse of the Bernstein interpolation at u = 0, 1/3, 2/3, 1.
        [
            q[0],
            (-5.0 * q[0] + 18.0 * q[1] - 9.0 * q[2] + 2.0 * q[3]) / 6.0,
            (2.0 * q[0] - 9.0 * q[1] + 18.0 * q[2] - 5.0 * q[3]) / 6.0,
            q[3],
        ]
    }

    /// Position and first two derivatives (with respect to t) at t, from the span's Bézier
    /// points.
    pub(super) fn jet(&self, t: f64) -> (DVec2, DVec2, DVec2) {
        let x = t / self.h;
        let j = if x.is_nan() || x <= 0.0 {
            0
        } else {
            (x.floor() as usize).min(self.m - 1)
        };
        let u = x - j as f64;
        let [b0, b1, b2, b3] = self.bezier(j);
        let v = 1.0 - u;
        let f =
            b0 * (v * v * v) + b1 * (3.0 * v * v * u) + b2 * (3.0 * v * u * u) + b3 * (u * u * u);
        let (d0, d1, d2) = (b1 - b0, b2 - b1, b3 - b2);
        let fp = (d0 * (v * v) + d1 * (2.0 * v * u) + d2 * (u * u)) * (3.0 / self.h);
        let fpp = ((d1 - d0) * v + (d2 - d1) * u) * (6.0 / (self.h * self.h));
        (f, fp, fpp)
    }

    pub(super) fn beziers(&self) -> Result<Vec<Bezier>, GeomError> {
        (0..self.m)
            .map(|j| Bezier::new(self.bezier(j).to_vec()))
            .collect()
    }

    /// The parameter of the foot point of `q` on the spline, searched on [a, b] (coarse
    /// sampling, then Newton steps on |f(t) − q|²).
    pub(super) fn foot_point(&self, q: DVec2, a: f64, b: f64) -> f64 {
        let steps = 48;
        let mut best = (f64::INFINITY, a);
        for i in 0..=steps {
            let t = a + (b - a) * i as f64 / steps as f64;
            let d = (self.eval(t) - q).length_squared();
            if d < best.0 {
                best = (d, t);
            }
        }
        let mut t = best.1;
        for _ in 0..4 {
            let (f, fp, fpp) = self.jet(t);
            let r = f - q;
            let den = fp.length_squared() + r.dot(fpp);
            if !(den > 0.0 && den.is_finite()) {
                break;
            }
            t = (t - r.dot(fp) / den).clamp(a, b);
        }
        t
    }

    /// The Bézier segments of the spline restricted to [t0, t1] (spline parameter).
    pub(super) fn trimmed_beziers(&self, t0: f64, t1: f64) -> Result<Vec<Bezier>, GeomError> {
        let all = self.beziers()?;
        let (x0, x1) = (t0 / self.h, t1 / self.h);
        let last = self.m - 1;
        let i0 = (x0.floor().max(0.0) as usize).min(last);
        let i1 = ((x1.ceil() as usize).max(1) - 1).min(last).max(i0);
        let mut out = Vec::with_capacity(i1 - i0 + 1);
        for i in i0..=i1 {
            let u0 = if i == i0 {
                (x0 - i as f64).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let u1 = if i == i1 {
                (x1 - i as f64).clamp(0.0, 1.0)
            } else {
                1.0
            };
            if u1 - u0 < KNOT_INTERVAL && i1 > i0 {
                continue;
            }
            out.push(if u0 == 0.0 && u1 == 1.0 {
                all[i].clone()
            } else {
                all[i].segment(u0, u1)
            });
        }
        Ok(out)
    }
}

//! The implied-midpoint quadratic run: TrueType's way of storing a chain of quadratic Bézier
//! arcs. On-curve start S, off-curve points c_0 … c_{n−1}, on-curve end E; arc p has control
//! point c_p and ends m_p, m_{p+1} with m_0 = S, m_n = E and m_p = (c_{p−1} + c_p)/2 in between
//! (the implied on-curve points). For n ≥ 2 this is the uniform quadratic B-spline of the
//! polygon S, S, c_0, …, c_{n−1}, E, E clamped at its ends (Käferböck 2.5): the arcs join C1 at
//! every implied point, and G2 there exactly when A_p = A_{p+1} for the polygon's areas.
//! n = 0 is the straight segment S E.

use glam::DVec2;

/// A run S, c_0, …, c_{n−1}, E (n = `off.len()`).
#[derive(Debug, Clone, PartialEq)]
pub struct QuadraticRun {
    /// The on-curve start point.
    pub start: DVec2,
    /// The off-curve points (what TrueType stores besides the ends).
    pub off: Vec<DVec2>,
    /// The on-curve end point.
    pub end: DVec2,
}

impl QuadraticRun {
    /// Number of quadratic arcs (n, or 1 for a straight run whose arc is the segment).
    pub fn arc_count(&self) -> usize {
        self.off.len().max(1)
    }

    /// Arc p as (m_p, c_p, m_{p+1}); a straight run's one arc has its control at the midpoint.
    pub fn arc(&self, p: usize) -> [DVec2; 3] {
        let n = self.off.len();
        if n == 0 {
            return [self.start, self.start.lerp(self.end, 0.5), self.end];
        }
        let a = if p == 0 {
            self.start
        } else {
            0.5 * (self.off[p - 1] + self.off[p])
        };
        let b = if p + 1 == n {
            self.end
        } else {
            0.5 * (self.off[p] + self.off[p + 1])
        };
        [a, self.off[p], b]
    }

    /// All arcs in order.
    pub fn arcs(&self) -> Vec<[DVec2; 3]> {
        (0..self.arc_count()).map(|p| self.arc(p)).collect()
    }

    /// Point and derivative at u ∈ [0, arc_count] (arc p on [p, p + 1]).
    pub fn eval(&self, u: f64) -> (DVec2, DVec2) {
        let k = self.arc_count();
        let u = u.clamp(0.0, k as f64);
        let p = (u.floor() as usize).min(k - 1);
        quad_eval(&self.arc(p), u - p as f64)
    }
}

/// Point and derivative of the quadratic Bézier arc q at s.
pub fn quad_eval(q: &[DVec2; 3], s: f64) -> (DVec2, DVec2) {
    let v = 1.0 - s;
    let p = q[0] * (v * v) + q[1] * (2.0 * s * v) + q[2] * (s * s);
    let d = ((q[1] - q[0]) * v + (q[2] - q[1]) * s) * 2.0;
    (p, d)
}

/// Foot point parameter on the arc q of `p`, near s0: Newton on (q(s) − p)·q'(s) = 0, clamped to
/// [0, 1].
pub fn quad_foot(q: &[DVec2; 3], p: DVec2, s0: f64) -> f64 {
    let dd = (q[2] - 2.0 * q[1] + q[0]) * 2.0;
    let mut s = s0.clamp(0.0, 1.0);
    for _ in 0..10 {
        let (x, d) = quad_eval(q, s);
        let r = x - p;
        let g = r.dot(d);
        let gp = d.length_squared() + r.dot(dd);
        if gp <= 0.0 || !gp.is_finite() {
            break;
        }
        let ns = (s - g / gp).clamp(0.0, 1.0);
        let done = (ns - s).abs() < 1e-14;
        s = ns;
        if done {
            break;
        }
    }
    s
}

//! The curve a run is fitted to: a chain of cubic Bézier segments (lines and quadratics elevated),
//! parameter τ ∈ [0, m] with segment i on [i, i + 1]. Evaluation, derivatives and foot points.

use glam::DVec2;

use crate::geom::error::{GeomError, Invalid, NonFinite};

/// A chain of cubic segments, consecutive ones sharing end points.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    segs: Vec<[DVec2; 4]>,
}

/// Cubic control points of a Bézier segment of degree 1, 2 or 3 (exact degree elevation).
pub fn as_cubic(points: &[DVec2]) -> Result<[DVec2; 4], GeomError> {
    match points {
        [a, b] => Ok([*a, a.lerp(*b, 1.0 / 3.0), a.lerp(*b, 2.0 / 3.0), *b]),
        [a, c, b] => Ok([
            *a,
            *a + (*c - *a) * (2.0 / 3.0),
            *b + (*c - *b) * (2.0 / 3.0),
            *b,
        ]),
        [a, b, c, d] => Ok([*a, *b, *c, *d]),
        _ => Err(Invalid::SegmentPoints {
            points: points.len(),
        }
        .into()),
    }
}

/// Unit tangent at the start of a cubic: towards the first control point that differs from the
/// start (P1, else P2, else P3). `None` for a cubic that is one point.
pub fn start_tangent(c: &[DVec2; 4]) -> Option<DVec2> {
    let scale = c.iter().map(|p| p.abs().max_element()).fold(1.0, f64::max);
    let eps = 1e-14 * scale;
    c[1..]
        .iter()
        .map(|p| *p - c[0])
        .find(|d| d.length() > eps)
        .map(DVec2::normalize)
}

/// Unit tangent at the end of a cubic (direction of travel), like [`start_tangent`].
pub fn end_tangent(c: &[DVec2; 4]) -> Option<DVec2> {
    start_tangent(&[c[3], c[2], c[1], c[0]]).map(|t| -t)
}

impl Target {
    /// A chain of cubics. Errors: empty, non-finite, or a gap between consecutive segments.
    pub fn new(segs: Vec<[DVec2; 4]>) -> Result<Self, GeomError> {
        if segs.is_empty() {
            return Err(Invalid::TooFew {
                what: "a run",
                items: "segments",
                needed: 1,
                got: 0,
            }
            .into());
        }
        if let Some(i) = segs.iter().flatten().position(|p| !p.is_finite()) {
            return Err(NonFinite::PathControlPoint {
                segment: i / 4,
                index: i % 4,
                point: segs[i / 4][i % 4],
            }
            .into());
        }
        for (i, w) in segs.windows(2).enumerate() {
            if w[0][3] != w[1][0] {
                return Err(Invalid::NotConnected {
                    from: i,
                    to: i + 1,
                    gap: (w[1][0] - w[0][3]).length(),
                    tolerance: 0.0,
                }
                .into());
            }
        }
        Ok(Self { segs })
    }

    /// The segments.
    pub fn segments(&self) -> &[[DVec2; 4]] {
        &self.segs
    }

    /// Number of segments m (the domain is [0, m]).
    pub fn len(&self) -> usize {
        self.segs.len()
    }

    /// Always false (a target has at least one segment).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The start point.
    pub fn start(&self) -> DVec2 {
        self.segs[0][0]
    }

    /// The end point.
    pub fn end(&self) -> DVec2 {
        self.segs[self.segs.len() - 1][3]
    }

    /// Segment index and local parameter of τ (τ clamped to [0, m]; τ = i belongs to segment i,
    /// τ = m to the last).
    pub fn locate(&self, t: f64) -> (usize, f64) {
        let m = self.segs.len();
        let t = t.clamp(0.0, m as f64);
        // t ≥ 0 (NaN: 0): the cast truncates, as floor would.
        let i = (t as usize).min(m - 1);
        (i, t - i as f64)
    }

    /// Point, first and second derivative at τ.
    pub fn derivs(&self, t: f64) -> [DVec2; 3] {
        let (i, u) = self.locate(t);
        cubic_derivs(&self.segs[i], u)
    }

    /// Point at τ.
    pub fn point(&self, t: f64) -> DVec2 {
        let (i, u) = self.locate(t);
        cubic_point(&self.segs[i], u)
    }

    /// Foot point parameter of `p` near `t0`: Newton on (C(τ) − p)·C'(τ) = 0 from `t0`, moving
    /// into the neighbouring segment where a step leaves the current one, clamped to [0, m].
    /// A local solve: the caller's start must be near the foot.
    pub fn foot(&self, p: DVec2, t0: f64) -> f64 {
        self.foot_steps(p, t0, 12).0
    }

    /// [`Target::foot`] with at most `steps` Newton steps, and the point and derivatives at the
    /// parameter returned (evaluated there: the last evaluation is at the answer, so that a
    /// caller that measures there needs no other). From a start near the foot one step leaves
    /// the tangential error squared, which moves the normal distance to second order only.
    pub fn foot_steps(&self, p: DVec2, t0: f64, steps: usize) -> (f64, [DVec2; 3]) {
        let m = self.segs.len() as f64;
        let mut t = t0.clamp(0.0, m);
        for k in 0..=steps {
            let derivs = self.derivs(t);
            if k == steps {
                return (t, derivs);
            }
            let [c, d1, d2] = derivs;
            let r = c - p;
            let g = r.dot(d1);
            let gp = d1.length_squared() + r.dot(d2);
            if gp <= 0.0 || !gp.is_finite() {
                // Not convex here: a small gradient step instead.
                let step = -g / d1.length_squared().max(1e-300);
                let nt = (t + step.clamp(-0.25, 0.25)).clamp(0.0, m);
                if (nt - t).abs() < 1e-15 {
                    return (t, derivs);
                }
                t = nt;
                continue;
            }
            let step = (-g / gp).clamp(-0.5, 0.5);
            let nt = (t + step).clamp(0.0, m);
            if (nt - t).abs() < 1e-13 {
                return (nt, if nt == t { derivs } else { self.derivs(nt) });
            }
            t = nt;
        }
        (t, self.derivs(t))
    }
}

/// Point of a cubic at u (de Casteljau).
pub fn cubic_point(c: &[DVec2; 4], u: f64) -> DVec2 {
    let v = 1.0 - u;
    c[0] * (v * v * v) + c[1] * (3.0 * v * v * u) + c[2] * (3.0 * v * u * u) + c[3] * (u * u * u)
}

/// Point, first and second derivatives of a cubic at u.
pub fn cubic_derivs(c: &[DVec2; 4], u: f64) -> [DVec2; 3] {
    let v = 1.0 - u;
    let d0 = c[1] - c[0];
    let d1 = c[2] - c[1];
    let d2 = c[3] - c[2];
    let p = cubic_point(c, u);
    let d = (d0 * (v * v) + d1 * (2.0 * u * v) + d2 * (u * u)) * 3.0;
    let dd = ((d1 - d0) * v + (d2 - d1) * u) * 6.0;
    [p, d, dd]
}

/// The cubic restricted to [u0, u1] (blossoming), reparametrised to [0, 1].
pub fn cubic_segment(c: &[DVec2; 4], u0: f64, u1: f64) -> [DVec2; 4] {
    let blossom = |a: f64, b: f64, d: f64| -> DVec2 {
        let l1 = [c[0].lerp(c[1], a), c[1].lerp(c[2], a), c[2].lerp(c[3], a)];
        let l2 = [l1[0].lerp(l1[1], b), l1[1].lerp(l1[2], b)];
        l2[0].lerp(l2[1], d)
    };
    [
        blossom(u0, u0, u0),
        blossom(u0, u0, u1),
        blossom(u0, u1, u1),
        blossom(u1, u1, u1),
    ]
}

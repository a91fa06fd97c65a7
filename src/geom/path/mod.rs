//! Paths: sequences of line, quadratic and cubic Bézier segments (what SVG import produces),
//! open or closed, with each joint classified as a corner, G1 (tangent-continuous) or G2
//! (curvature-continuous).
//!
//! As a [`ParamCurve`] a path with n segments has the domain [0, n]; segment i covers
//! [i, i + 1] with its own Bézier parameter u = t − i, so derivatives with respect to t are the
//! segment's derivatives with respect to u. At an interior joint t = i the segment *starting* there
//! is evaluated (right-continuous); t = n evaluates the end of the last segment.

use glam::{DAffine2, DVec2};

use super::bezier::Bezier;
use super::curve::{Derivs, ParamCurve, det};
use super::error::{GeomError, Invalid, NonFinite};

/// Default relative tolerance for "consecutive segments share their end points": the gap between
/// the end of one segment and the start of the next may be at most this times the diagonal of the
/// path's control-point bounding box. Accepted gaps are closed by moving the start point of the
/// following segment onto the end of the previous one.
pub const DEFAULT_JOIN_TOLERANCE: f64 = 1e-9;

/// Relative size (times the control-box diagonal) below which a handle (a control point minus the
/// end point it belongs to) counts as zero length.
pub const ZERO_HANDLE_TOLERANCE: f64 = 1e-12;

/// How a joint between two segments (or the closing joint of a closed path) is classified.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum JointKind {
    /// The unit tangents differ by more than the angle tolerance (this includes cusps, where
    /// the tangents are opposite, and joints where a tangent is undefined because a segment has
    /// zero length).
    Corner,
    /// Same unit tangent (within the angle tolerance), but the signed curvatures differ by more
    /// than the relative curvature tolerance, or a one-sided curvature is infinite.
    G1,
    /// Same unit tangent and same signed curvature (within the tolerances).
    G2,
}

/// Tolerances of the joint classification.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointTolerances {
    /// Largest angle (radians) between the incoming and outgoing unit tangents of a G1 joint.
    pub angle: f64,
    /// Largest relative curvature jump |κ⁻ − κ⁺| / max(|κ⁻|, |κ⁺|) of a G2 joint. Curvatures with
    /// |κ| · L below `angle` (L the control-box diagonal of the two segments, so the curve turns
    /// by less than the angle tolerance over its own size) count as zero.
    pub curvature: f64,
}

impl JointTolerances {
    /// 1e-4 rad (≈ 0.006°) and a relative curvature jump of 1e-3: generous enough for SVG files
    /// written with six or more significant digits, strict enough to see any designed corner.
    pub const DEFAULT: JointTolerances = JointTolerances {
        angle: 1e-4,
        curvature: 1e-3,
    };
}

impl Default for JointTolerances {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// One classified joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    /// The joint is between segment `index` and segment `index + 1` (for the closing joint of a
    /// closed path: between the last segment and segment 0).
    pub index: usize,
    /// Path parameter of the joint: `index + 1` (the closing joint has t = n ≡ 0).
    pub t: f64,
    /// The classification.
    pub kind: JointKind,
    /// Signed turning angle (radians, in (−π, π]) from the incoming to the outgoing tangent;
    /// NaN where a tangent is undefined (zero-length segment).
    pub angle: f64,
    /// One-sided signed curvatures (κ at the end of the incoming segment, κ at the start of the
    /// outgoing one); ±inf at a zero-length handle whose segment bends there, NaN where the tangent
    /// is undefined.
    pub curvature: (f64, f64),
}

/// A path of Bézier segments of degree 1..=3, consecutive segments sharing end points.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "PathRepr", into = "PathRepr")]
pub struct Path {
    segments: Vec<Bezier>,
    closed: bool,
}

/// The serialised form: validated again when read.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
struct PathRepr {
    segments: Vec<Bezier>,
    closed: bool,
}

impl TryFrom<PathRepr> for Path {
    type Error = GeomError;
    fn try_from(r: PathRepr) -> Result<Self, GeomError> {
        Path::from_beziers(r.segments, r.closed)
    }
}

impl From<Path> for PathRepr {
    fn from(p: Path) -> Self {
        PathRepr {
            segments: p.segments,
            closed: p.closed,
        }
    }
}

/// Diagonal of the bounding box of all control points (0 for an empty list).
fn control_extent(segments: &[Bezier]) -> f64 {
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for s in segments {
        for &p in s.points() {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    if lo.x > hi.x { 0.0 } else { (hi - lo).length() }
}

impl Path {
    /// A path from its segments with the default join tolerance, see [`Self::with_tolerance`].
    pub fn from_beziers(segments: Vec<Bezier>, closed: bool) -> Result<Self, GeomError> {
        Self::with_tolerance(segments, closed, DEFAULT_JOIN_TOLERANCE)
    }

    /// A path from its segments. Errors ([`GeomError`]) on: no segments; a segment of degree
    /// outside 1..=3; a non-finite control point; a gap between the end of segment i and the start
    /// of segment i + 1 (and, when `closed`, between the end of the last and the start of the
    /// first) larger than `rel_tol` times the control-box diagonal. Accepted gaps are closed
    /// exactly by moving the later start point (so evaluation is continuous to the last bit).
    pub fn with_tolerance(
        mut segments: Vec<Bezier>,
        closed: bool,
        rel_tol: f64,
    ) -> Result<Self, GeomError> {
        if segments.is_empty() {
            return Err(Invalid::TooFew {
                what: "a path",
                items: "segments",
                needed: 1,
                got: 0,
            }
            .into());
        }
        if !(rel_tol.is_finite() && rel_tol >= 0.0) {
            return Err(Invalid::Tolerance {
                name: "join tolerance",
                allowed: "finite and ≥ 0",
                value: rel_tol,
            }
            .into());
        }
        for (i, s) in segments.iter().enumerate() {
            let n = s.points().len();
            if !(2..=4).contains(&n) {
                return Err(Invalid::SegmentDegree {
                    segment: i,
                    points: n,
                }
                .into());
            }
            if let Some(j) = s.points().iter().position(|p| !p.is_finite()) {
                return Err(NonFinite::PathControlPoint {
                    segment: i,
                    index: j,
                    point: s.points()[j],
                }
                .into());
            }
        }
        let tol = rel_tol * control_extent(&segments);
        let n = segments.len();
        let pairs = if closed { n } else { n - 1 };
        for i in 0..pairs {
            let j = (i + 1) % n;
            let end = *segments[i].points().last().unwrap_or(&DVec2::ZERO);
            let start = segments[j].points()[0];
            let gap = (end - start).length();
            if gap > tol {
                return Err(Invalid::NotConnected {
                    from: i,
                    to: j,
                    gap,
                    tolerance: tol,
                }
                .into());
            }
            segments[j].points_mut()[0] = end;
        }
        Ok(Self { segments, closed })
    }

    /// A polyline through `points` (at least 2, all finite); `closed` adds the closing line
    /// unless the last point already equals the first.
    pub fn polyline(points: &[DVec2], closed: bool) -> Result<Self, GeomError> {
        if points.len() < 2 {
            return Err(Invalid::TooFew {
                what: "a polyline",
                items: "points",
                needed: 2,
                got: points.len(),
            }
            .into());
        }
        let mut segs = Vec::with_capacity(points.len());
        for w in points.windows(2) {
            segs.push(Bezier::new(vec![w[0], w[1]])?);
        }
        let first = points[0];
        let last = points[points.len() - 1];
        if closed && first != last {
            segs.push(Bezier::new(vec![last, first])?);
        }
        Self::from_beziers(segs, closed)
    }

    /// The segments in order.
    pub fn segments(&self) -> &[Bezier] {
        &self.segments
    }

    /// Segment i, if it exists.
    pub fn segment(&self, i: usize) -> Option<&Bezier> {
        self.segments.get(i)
    }

    /// Number of segments (the length of the parameter domain).
    pub fn len(&self) -> usize {
        self.segments.len()
    }

    /// Always false: a path has at least one segment (kept for the `len` convention).
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// Whether the path is closed (its last segment ends at the first one's start).
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// Start point.
    pub fn start(&self) -> DVec2 {
        self.segments[0].points()[0]
    }

    /// End point (equals [`Self::start`] for a closed path).
    pub fn end(&self) -> DVec2 {
        let last = &self.segments[self.segments.len() - 1];
        last.points()[last.degree()]
    }

    /// Which segment and local parameter u ∈ [0, 1] the path parameter t falls in (t is clamped
    /// to the domain; NaN goes to segment 0 with u = NaN).
    pub fn locate(&self, t: f64) -> (usize, f64) {
        let n = self.segments.len();
        if t.is_nan() {
            return (0, t);
        }
        let t = t.clamp(0.0, n as f64);
        let i = (t.floor() as usize).min(n - 1);
        (i, t - i as f64)
    }

    /// The same path traversed backwards: segments in reverse order, each reversed, so that
    /// `reversed().eval(n − t) == eval(t)`.
    pub fn reversed(&self) -> Path {
        Path {
            segments: self.segments.iter().rev().map(Bezier::reversed).collect(),
            closed: self.closed,
        }
    }

    /// The image under the affine map x ↦ M x + v (applied to the control points; exact).
    pub fn transformed(&self, map: &DAffine2) -> Path {
        Path {
            segments: self.segments.iter().map(|s| s.transformed(map)).collect(),
            closed: self.closed,
        }
    }

    /// Tight axis-aligned bounding box `(min, max)` of the curve (union of the segments' tight
    /// boxes, see [`Bezier::bounding_box`]).
    pub fn bounding_box(&self) -> (DVec2, DVec2) {
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for s in &self.segments {
            let (a, b) = s.bounding_box();
            lo = lo.min(a);
            hi = hi.max(b);
        }
        (lo, hi)
    }

    /// Classify every joint with the default tolerances ([`JointTolerances::DEFAULT`]).
    pub fn joints(&self) -> Vec<Joint> {
        self.classify_joints(&JointTolerances::DEFAULT)
    }

    /// Classify every joint: the n − 1 interior ones in order and, for a closed path, the closing
    /// joint last. See [`Self::classify_joint`].
    pub fn classify_joints(&self, tol: &JointTolerances) -> Vec<Joint> {
        let n = self.segments.len();
        let count = if self.closed { n } else { n - 1 };
        (0..count)
            .map(|i| self.classify_joint(i, tol))
            .collect::<Vec<_>>()
    }

    /// Classify the joint between segment `i` and the next (segment 0 after the last one).
    ///
    /// Tangent directions at an end come from the first non-zero derivative there (a zero-length
    /// handle makes f' vanish; then f'' — or f''' — gives the direction). For a Bézier this is the
    /// direction to the nearest control point that differs from the end point (for f'(0) = 0,
    /// f''(0) = d(d − 1)(p₂ − p₀), and so on), which is what is used. One-sided curvatures are
    /// κ = (d − 1)/d · [Δp₀, Δp₁] / |Δp₀|³ at the start and the mirror formula at the end; with a
    /// zero-length handle on a cubic the curvature there is infinite with the sign of [f'', f''']
    /// unless p₀, p₂, p₃ are collinear (then the segment is straight near the end and κ = 0).
    ///
    /// Corner: an undefined tangent, or an angle > `tol.angle` between the tangents (a cusp has
    /// angle π). G2: tangents agree and the signed curvatures agree to `tol.curvature` relative
    /// (both finite). Otherwise G1.
    pub fn classify_joint(&self, i: usize, tol: &JointTolerances) -> Joint {
        let n = self.segments.len();
        let i = i.min(n - 1);
        let a = &self.segments[i];
        let b = &self.segments[(i + 1) % n];
        let scale =
            control_extent(std::slice::from_ref(a)).max(control_extent(std::slice::from_ref(b)));
        let eps = ZERO_HANDLE_TOLERANCE * scale;
        let ta = end_tangent(&a.reversed(), eps).map(|v| -v);
        let tb = end_tangent(b, eps);
        let ka = -end_curvature(&a.reversed(), eps);
        let kb = end_curvature(b, eps);
        let t = (i + 1) as f64;
        let (ta, tb) = match (ta, tb) {
            (Some(ta), Some(tb)) => (ta, tb),
            _ => {
                return Joint {
                    index: i,
                    t,
                    kind: JointKind::Corner,
                    angle: f64::NAN,
                    curvature: (f64::NAN, f64::NAN),
                };
            }
        };
        let angle = det(ta, tb).atan2(ta.dot(tb));
        let kind = if angle.abs() > tol.angle {
            JointKind::Corner
        } else if !(ka.is_finite() && kb.is_finite()) {
            JointKind::G1
        } else {
            let floor = tol.angle / scale.max(f64::MIN_POSITIVE);
            let big = ka.abs().max(kb.abs());
            if big <= floor || (ka - kb).abs() <= tol.curvature * big {
                JointKind::G2
            } else {
                JointKind::G1
            }
        };
        Joint {
            index: i,
            t,
            kind,
            angle,
            curvature: (ka, kb),
        }
    }
}

/// Unit tangent (direction of travel) at the start u = 0 of a Bézier: the direction to the first
/// control point farther than `eps` from p₀. `None` when all control points coincide.
fn end_tangent(b: &Bezier, eps: f64) -> Option<DVec2> {
    let p = b.points();
    p.iter()
        .skip(1)
        .map(|&q| q - p[0])
        .find(|v| v.length() > eps)
        .map(|v| v.normalize())
}

/// Signed curvature at the start u = 0 of a Bézier of degree ≤ 3 (see
/// [`Path::classify_joint`]). NaN when all control points coincide.
fn end_curvature(b: &Bezier, eps: f64) -> f64 {
    let p = b.points();
    let d = b.degree();
    if d < 2 {
        return if (p[1] - p[0]).length() > eps {
            0.0
        } else {
            f64::NAN
        };
    }
    let h0 = p[1] - p[0];
    if h0.length() > eps {
        let dd = d as f64;
        return (dd - 1.0) / dd * det(h0, p[2] - p[1]) / h0.length().powi(3);
    }
    // Zero-length first handle.
    if d == 3 {
        let a = p[2] - p[0]; // ∝ f''(0) when p₁ = p₀
        let c = p[3] - p[0];
        if a.length() > eps {
            // f''(0) = 6(p₂ − p₀), f'''(0) = 6(p₃ − 3p₂ + 2p₀) when p₁ = p₀: [f'', f'''] ∝ [a, c].
            let cross = det(a, c);
            return if cross.abs() > eps * a.length().max(c.length()) {
                cross.signum() * f64::INFINITY
            } else {
                0.0
            };
        }
        return if c.length() > eps { 0.0 } else { f64::NAN };
    }
    // Quadratic with p₁ = p₀: a straight segment.
    if (p[2] - p[0]).length() > eps {
        0.0
    } else {
        f64::NAN
    }
}

impl ParamCurve for Path {
    fn domain(&self) -> (f64, f64) {
        (0.0, self.segments.len() as f64)
    }

    fn derivs(&self, t: f64, order: usize) -> Derivs {
        let (i, u) = self.locate(t);
        self.segments[i].derivs_at(u, order)
    }

    fn breaks(&self) -> Vec<f64> {
        (1..self.segments.len()).map(|i| i as f64).collect()
    }

    fn bernstein_pieces(&self) -> Option<Vec<(Bezier, f64, f64)>> {
        Some(
            self.segments
                .iter()
                .enumerate()
                .map(|(i, s)| (s.clone(), i as f64, (i + 1) as f64))
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests;

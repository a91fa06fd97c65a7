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
mod tests {
    use super::*;

    fn bz(pts: &[(f64, f64)]) -> Bezier {
        Bezier::new(pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect()).expect("valid")
    }

    /// Quadratic ending at (1, 0) with tangent (1, 0): end curvature
    /// κ = 1/2 · [p₁ − p₀, p₂ − p₁] / |p₂ − p₁|³ = 1/2 · [(1, −0.5), (1, 0)] = 0.25.
    fn incoming() -> Bezier {
        bz(&[(-1.0, 0.5), (0.0, 0.0), (1.0, 0.0)])
    }

    /// Cubic starting at (1, 0) with p₁ = (2, 0): κ(0) = 2/3 · [(1,0), (x − 2, y)] = 2y/3.
    fn outgoing(p2: (f64, f64)) -> Bezier {
        bz(&[(1.0, 0.0), (2.0, 0.0), p2, (3.0, 1.0)])
    }

    #[test]
    fn g2_joint_with_matched_closed_form_curvature() {
        // 2y/3 = 1/4 ⇒ y = 3/8.
        let p = Path::from_beziers(vec![incoming(), outgoing((2.5, 0.375))], false).expect("ok");
        let j = p.joints();
        assert_eq!(j.len(), 1);
        assert_eq!(j[0].kind, JointKind::G2);
        assert!((j[0].curvature.0 - 0.25).abs() < 1e-15);
        assert!((j[0].curvature.1 - 0.25).abs() < 1e-15);
        assert_eq!(j[0].t, 1.0);
        // Cross-check the one-sided curvatures with det(f', f'')/|f'|³ from the path's derivatives.
        let left = p.segments()[0].derivs_at(1.0, 2);
        let right = p.derivs(1.0, 2);
        let kl = det(left[1], left[2]) / left[1].length().powi(3);
        let kr = det(right[1], right[2]) / right[1].length().powi(3);
        assert!((kl - 0.25).abs() < 1e-14 && (kr - 0.25).abs() < 1e-14);
    }

    #[test]
    fn g1_joint_when_curvature_jumps() {
        // y = 1/2 ⇒ κ⁺ = 1/3 versus κ⁻ = 1/4: relative jump 1/4.
        let p = Path::from_beziers(vec![incoming(), outgoing((2.5, 0.5))], false).expect("ok");
        let j = p.joints()[0];
        assert_eq!(j.kind, JointKind::G1);
        assert!((j.curvature.1 - 1.0 / 3.0).abs() < 1e-15);
        // A loose curvature tolerance accepts it as G2.
        let loose = JointTolerances {
            angle: 1e-4,
            curvature: 0.3,
        };
        assert_eq!(p.classify_joint(0, &loose).kind, JointKind::G2);
    }

    #[test]
    fn corner_and_cusp() {
        // Outgoing handle (1, 0.1): turning angle atan(0.1).
        let b = bz(&[(1.0, 0.0), (2.0, 0.1), (2.5, 0.5), (3.0, 1.0)]);
        let p = Path::from_beziers(vec![incoming(), b], false).expect("ok");
        let j = p.joints()[0];
        assert_eq!(j.kind, JointKind::Corner);
        assert!((j.angle - 0.1f64.atan()).abs() < 1e-15);
        // Going straight back: a cusp, angle π.
        let back = bz(&[(1.0, 0.0), (0.0, 0.0), (-1.0, -1.0)]);
        let p = Path::from_beziers(vec![incoming(), back], false).expect("ok");
        let j = p.joints()[0];
        assert_eq!(j.kind, JointKind::Corner);
        assert!((j.angle.abs() - std::f64::consts::PI).abs() < 1e-15);
    }

    #[test]
    fn zero_length_handles_use_first_nonzero_derivative() {
        // Outgoing cubic with p₁ = p₀: direction from f''(0) ∝ p₂ − p₀ = (1, 0): tangent-continuous.
        // [f'', f'''] ∝ [(1,0), (2,1)] = 1 ≠ 0: infinite curvature, hence G1 and not G2.
        let b = bz(&[(1.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 1.0)]);
        let p = Path::from_beziers(vec![incoming(), b], false).expect("ok");
        let j = p.joints()[0];
        assert_eq!(j.kind, JointKind::G1);
        assert!(j.angle.abs() < 1e-15);
        assert_eq!(j.curvature.1, f64::INFINITY);
        // Both handles collapsed, straight continuation along the x axis: p₀ = p₁ = p₂ gives the
        // direction p₃ − p₀, a line (κ = 0); the incoming line has κ = 0 too: G2.
        let line = bz(&[(0.0, 0.0), (1.0, 0.0)]);
        let c = bz(&[(1.0, 0.0), (1.0, 0.0), (1.0, 0.0), (3.0, 0.0)]);
        let p = Path::from_beziers(vec![line, c], false).expect("ok");
        assert_eq!(p.joints()[0].kind, JointKind::G2);
        // The incoming segment with a collapsed end handle: p₂ = p₃ on a cubic. Direction at the
        // end is p₃ − p₁ = (1, 0) (travel direction), and the outgoing line continues it.
        let a = bz(&[(-2.0, 1.0), (0.0, 0.0), (1.0, 0.0), (1.0, 0.0)]);
        let l = bz(&[(1.0, 0.0), (5.0, 0.0)]);
        let p = Path::from_beziers(vec![a, l], false).expect("ok");
        let j = p.joints()[0];
        assert!(j.angle.abs() < 1e-15, "{j:?}");
        assert_eq!(j.kind, JointKind::G1);
        // The control polygon turns from (2, −1) to (1, 0), counter-clockwise: the infinite
        // one-sided curvature must carry the sign of the interior's det(f', f'') > 0.
        let d = p.segments()[0].derivs_at(0.9, 2);
        assert!(det(d[1], d[2]) > 0.0);
        assert_eq!(j.curvature.0, f64::INFINITY);
    }

    #[test]
    fn zero_length_segment_is_a_corner() {
        let l1 = bz(&[(0.0, 0.0), (1.0, 0.0)]);
        let dot = bz(&[(1.0, 0.0), (1.0, 0.0)]);
        let l2 = bz(&[(1.0, 0.0), (2.0, 0.0)]);
        let p = Path::from_beziers(vec![l1, dot, l2], false).expect("ok");
        let j = p.joints();
        assert_eq!(j[0].kind, JointKind::Corner);
        assert!(j[0].angle.is_nan());
    }

    /// Four cubic arcs approximating the unit circle with handle length k: every joint is G2 by
    /// symmetry, with κ = 2/3 · k(1 − k)/k³ = 2(1 − k)/(3k²) on both sides.
    fn circle(k: f64) -> Path {
        let q = |x: f64, y: f64, r: u32| {
            let (s, c) = (f64::from(r) * std::f64::consts::FRAC_PI_2).sin_cos();
            DVec2::new(c * x - s * y, s * x + c * y)
        };
        let segs = (0..4)
            .map(|r| {
                Bezier::new(vec![
                    q(1.0, 0.0, r),
                    q(1.0, k, r),
                    q(k, 1.0, r),
                    q(0.0, 1.0, r),
                ])
                .expect("valid")
            })
            .collect();
        Path::from_beziers(segs, true).expect("closed")
    }

    #[test]
    fn closed_path_classifies_its_closing_joint() {
        let k = 0.5522847498;
        let p = circle(k);
        let j = p.joints();
        assert_eq!(j.len(), 4);
        let kappa = 2.0 * (1.0 - k) / (3.0 * k * k);
        for jt in &j {
            assert_eq!(jt.kind, JointKind::G2, "{jt:?}");
            assert!((jt.curvature.0 - kappa).abs() < 1e-12);
            assert!((jt.curvature.1 - kappa).abs() < 1e-12);
        }
        assert_eq!(j[3].index, 3);
        assert_eq!(j[3].t, 4.0);
        // A closed square: four corners of π/2.
        let sq = Path::polyline(
            &[
                DVec2::new(0.0, 0.0),
                DVec2::new(1.0, 0.0),
                DVec2::new(1.0, 1.0),
                DVec2::new(0.0, 1.0),
            ],
            true,
        )
        .expect("square");
        let j = sq.joints();
        assert_eq!(j.len(), 4);
        for jt in j {
            assert_eq!(jt.kind, JointKind::Corner);
            assert!((jt.angle - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        }
        // An open path has no closing joint.
        let open = Path::from_beziers(p.segments().to_vec(), false).expect("open");
        assert_eq!(open.joints().len(), 3);
    }

    #[test]
    fn evaluation_is_continuous_across_joints_and_matches_segments() {
        let p = circle(0.55);
        assert_eq!(p.domain(), (0.0, 4.0));
        assert_eq!(p.breaks(), vec![1.0, 2.0, 3.0]);
        for i in 1..4 {
            let t = i as f64;
            let l = p.eval(t - 1e-12);
            let r = p.eval(t + 1e-12);
            assert!((l - r).length() < 1e-11);
            assert_eq!(p.eval(t), p.segments()[i].eval(0.0));
        }
        assert_eq!(p.eval(4.0), p.segments()[3].eval(1.0));
        assert!((p.eval(4.0) - p.eval(0.0)).length() < 1e-15);
        let d = p.derivs(2.25, 3);
        let e = p.segments()[2].derivs_at(0.25, 3);
        assert_eq!(d, e);
        let pieces = p.bernstein_pieces().expect("polynomial");
        assert_eq!(pieces.len(), 4);
        assert_eq!(pieces[2].1, 2.0);
        assert_eq!(pieces[2].2, 3.0);
        // Out-of-domain and NaN parameters do not panic.
        assert_eq!(p.eval(-3.0), p.start());
        assert_eq!(p.eval(9.0), p.end());
        assert!(p.eval(f64::NAN).is_nan());
    }

    #[test]
    fn reversal_traverses_backwards_and_mirrors_joints() {
        let p = Path::from_beziers(
            vec![
                incoming(),
                outgoing((2.5, 0.375)),
                bz(&[(3.0, 1.0), (4.0, 3.0)]),
            ],
            false,
        )
        .expect("ok");
        let r = p.reversed();
        for k in 0..=30 {
            let t = k as f64 / 10.0;
            assert!((r.eval(3.0 - t) - p.eval(t)).length() < 1e-14);
        }
        let jp: Vec<_> = p.joints().iter().map(|j| j.kind).collect();
        let mut jr: Vec<_> = r.joints().iter().map(|j| j.kind).collect();
        jr.reverse();
        assert_eq!(jp, jr);
        // Curvature changes sign under reversal.
        let a = p.joints()[0].curvature;
        let b = r.joints()[1].curvature;
        assert!((a.0 + b.1).abs() < 1e-14 && (a.1 + b.0).abs() < 1e-14);
    }

    #[test]
    fn affine_map_and_bounding_box() {
        let p = circle(0.5522847498);
        let m = DAffine2::from_cols_array(&[2.0, 0.5, -1.0, 0.3, 4.0, -2.0]);
        let q = p.transformed(&m);
        for k in 0..=40 {
            let t = k as f64 / 10.0;
            assert!((q.eval(t) - m.transform_point2(p.eval(t))).length() < 1e-12);
        }
        // The four arcs reach the axes' extremes exactly at their end points: box [−1, 1]².
        let (lo, hi) = p.bounding_box();
        assert!((lo + DVec2::ONE).length() < 1e-12 && (hi - DVec2::ONE).length() < 1e-12);
    }

    #[test]
    fn rejects_bad_input_and_snaps_small_gaps() {
        assert!(Path::from_beziers(vec![], false).is_err());
        let far = bz(&[(1.1, 0.0), (2.0, 0.0)]);
        let e = Path::from_beziers(vec![incoming(), far], false);
        assert!(matches!(e, Err(GeomError::Invalid(_))));
        // Closed but not closing.
        assert!(Path::from_beziers(vec![incoming()], true).is_err());
        // Degree 4 is not a path segment.
        let quartic = bz(&[(1.0, 0.0), (2.0, 0.0), (3.0, 0.0), (4.0, 0.0), (5.0, 1.0)]);
        assert!(Path::from_beziers(vec![incoming(), quartic], false).is_err());
        // A gap of 1e-12 is snapped: evaluation at the joint is continuous to the bit.
        let near = bz(&[(1.0 + 1e-12, 0.0), (2.0, 0.0)]);
        let p = Path::from_beziers(vec![incoming(), near], false).expect("snapped");
        assert_eq!(p.segments()[1].points()[0], DVec2::new(1.0, 0.0));
        // Non-finite control points that bypassed Bezier::new (e.g. through serde) are rejected.
        let json = r#"{"segments":[{"points":[[0.0,0.0],[1.0,0.0]]},{"points":[[1.0,0.0]]}],"closed":false}"#;
        assert!(serde_json::from_str::<Path>(json).is_err());
        let bad = Bezier::new(vec![DVec2::new(1.0, 0.0), DVec2::new(2.0, 0.0)]).expect("ok");
        let mut bad2 = bad.clone();
        bad2.points_mut()[1] = DVec2::new(f64::NAN, 0.0);
        assert!(matches!(
            Path::from_beziers(vec![bad, bad2], false),
            Err(GeomError::NonFinite(_))
        ));
        assert!(Path::polyline(&[DVec2::ZERO], false).is_err());
    }

    #[test]
    fn paths_feed_the_polynomial_algorithms() {
        // S-cubic (0,0),(1,1),(2,−1),(3,0): x = 3u, y = 3u(1 − u)(1 − 2u), so y'' = 0 at u = 1/2.
        // Two copies end to end: inflections at t = 0.5 and 1.5, and at the G1 joint t = 1 the
        // curvature flips from +1/√2 (end of the first copy) to −1/√2 (start of the second).
        let s1 = bz(&[(0.0, 0.0), (1.0, 1.0), (2.0, -1.0), (3.0, 0.0)]);
        let s2 = bz(&[(3.0, 0.0), (4.0, 1.0), (5.0, -1.0), (6.0, 0.0)]);
        let p = Path::from_beziers(vec![s1, s2], false).expect("ok");
        let j = p.joints()[0];
        assert_eq!(j.kind, JointKind::G1);
        let r = std::f64::consts::FRAC_1_SQRT_2;
        assert!((j.curvature.0 - r).abs() < 1e-15 && (j.curvature.1 + r).abs() < 1e-15);
        let infl = crate::geom::critical::inflections(&p);
        assert_eq!(infl.len(), 3, "{infl:?}");
        for (got, want) in infl.iter().zip([0.5, 1.0, 1.5]) {
            assert!((got - want).abs() < 1e-12, "{infl:?}");
        }
    }

    use proptest::prelude::*;

    /// Random connected paths: degrees 1..=3, control points in [−10, 10]²; with `smooth`, the
    /// first handle of every quadratic or cubic after the first segment continues the incoming
    /// end handle (a G1 joint by construction).
    fn random_path() -> impl Strategy<Value = (Path, bool)> {
        (
            prop::collection::vec(
                (
                    1usize..=3,
                    prop::collection::vec((-10.0f64..10.0, -10.0f64..10.0), 3),
                ),
                1..6,
            ),
            (-10.0f64..10.0, -10.0f64..10.0),
            any::<bool>(),
            prop::collection::vec(0.2f64..3.0, 6),
        )
            .prop_filter_map("degenerate handle", |(segs, start, smooth, lambdas)| {
                let mut out: Vec<Bezier> = Vec::new();
                let mut cur = DVec2::new(start.0, start.1);
                for (i, (deg, pts)) in segs.iter().enumerate() {
                    let mut cp = vec![cur];
                    cp.extend(pts.iter().take(*deg).map(|&(x, y)| DVec2::new(x, y)));
                    if smooth && i > 0 && *deg >= 2 {
                        let prev = out[i - 1].points();
                        let h = cur - prev[prev.len() - 2];
                        if h.length() < 1e-3 {
                            return None;
                        }
                        cp[1] = cur + h * lambdas[i];
                    }
                    cur = cp[cp.len() - 1];
                    out.push(Bezier::new(cp).ok()?);
                }
                let p = Path::from_beziers(out, false).ok()?;
                Some((p, smooth))
            })
    }

    proptest! {
        #[test]
        fn reversal_affine_maps_and_boxes((p, smooth) in random_path(),
                                          m in prop::array::uniform6(-3.0f64..3.0)) {
            let n = p.len() as f64;
            let r = p.reversed();
            prop_assert_eq!(&r.reversed(), &p);
            let scale = control_extent(p.segments()).max(1.0);
            let (lo, hi) = p.bounding_box();
            for k in 0..=50 {
                let t = n * k as f64 / 50.0;
                prop_assert!((r.eval(n - t) - p.eval(t)).length() < 1e-12 * scale);
                let q = p.eval(t);
                prop_assert!(q.cmpge(lo - 1e-9 * scale).all() && q.cmple(hi + 1e-9 * scale).all());
            }
            let kinds: Vec<_> = p.joints().iter().map(|j| j.kind).collect();
            let mut rkinds: Vec<_> = r.joints().iter().map(|j| j.kind).collect();
            rkinds.reverse();
            prop_assert_eq!(&kinds, &rkinds);
            if smooth {
                // Joints into a quadratic or cubic were built tangent-continuous (lines were not).
                for j in p.joints() {
                    if p.segments()[j.index + 1].degree() >= 2 {
                        prop_assert!(j.kind != JointKind::Corner, "{:?}", j);
                    }
                }
            }
            let map = DAffine2::from_cols_array(&m);
            if map.matrix2.determinant().abs() > 0.1 {
                let q = p.transformed(&map);
                for k in 0..=20 {
                    let t = n * k as f64 / 20.0;
                    let want = map.transform_point2(p.eval(t));
                    prop_assert!((q.eval(t) - want).length() < 1e-11 * scale * 10.0);
                }
            }
        }
    }

    #[test]
    fn serde_round_trip() {
        let p = circle(0.55);
        let s = serde_json::to_string(&p).expect("serialise");
        let q: Path = serde_json::from_str(&s).expect("deserialise");
        // serde_json's default float parser is not correctly rounded (its `float_roundtrip`
        // feature is), so compare to a few ulps.
        assert_eq!(p.len(), q.len());
        assert_eq!(p.is_closed(), q.is_closed());
        for (a, b) in p.segments().iter().zip(q.segments()) {
            for (u, v) in a.points().iter().zip(b.points()) {
                assert!((*u - *v).length() < 1e-15);
            }
        }
    }
}

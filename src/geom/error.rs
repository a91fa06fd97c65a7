//! The errors of the geometry core. A [`GeomError`] says what kind of trouble it is (non-finite
//! input, invalid input, a degenerate curve, no convergence, cancelled) and carries the case with
//! its data: [`NonFinite`], [`Invalid`], [`Degenerate`], [`NoConvergence`], each with its
//! `Display` text. Code that must tell cases apart matches on these enums, never on the text
//! (lyon's plain error enums; thiserror here, anyhow only at the command line's edge).

use glam::DVec2;

use super::formula::FormulaError;

/// Errors shared by the geometry core: degenerate or invalid input never panics.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeomError {
    /// A coordinate, parameter or result is NaN or infinite.
    #[error("non-finite input: {0}")]
    NonFinite(NonFinite),
    /// The input has the wrong shape or a parameter is out of its range.
    #[error("invalid input: {0}")]
    Invalid(Invalid),
    /// The curve is degenerate for the requested operation (straight, a point, a corner...).
    #[error("degenerate curve: {0}")]
    Degenerate(Degenerate),
    /// An iterative method did not reach its tolerance.
    #[error("no convergence: {0}")]
    NoConvergence(NoConvergence),
    /// The caller asked the computation to stop (its inputs changed).
    #[error("cancelled")]
    Cancelled,
}

/// A control polygon of at least `needed` points, all finite: the first check of every curve
/// built from control points (`what` names the curve, as "a Bézier curve").
pub(crate) fn check_control_points(
    points: &[DVec2],
    what: &'static str,
    needed: usize,
) -> Result<(), GeomError> {
    if points.len() < needed {
        return Err(Invalid::TooFew {
            what,
            items: "control points",
            needed,
            got: points.len(),
        }
        .into());
    }
    if let Some(index) = points.iter().position(|p| !p.is_finite()) {
        return Err(NonFinite::ControlPoint {
            index,
            point: points[index],
        }
        .into());
    }
    Ok(())
}

impl From<NonFinite> for GeomError {
    fn from(e: NonFinite) -> Self {
        GeomError::NonFinite(e)
    }
}

impl From<Invalid> for GeomError {
    fn from(e: Invalid) -> Self {
        GeomError::Invalid(e)
    }
}

impl From<Degenerate> for GeomError {
    fn from(e: Degenerate) -> Self {
        GeomError::Degenerate(e)
    }
}

impl From<NoConvergence> for GeomError {
    fn from(e: NoConvergence) -> Self {
        GeomError::NoConvergence(e)
    }
}

/// A point as `(x, y)`.
struct Pt(DVec2);

impl std::fmt::Display for Pt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}, {})", self.0.x, self.0.y)
    }
}

fn pt(p: &DVec2) -> Pt {
    Pt(*p)
}

/// What is not finite.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NonFinite {
    /// The parameter domain.
    #[error("domain [{a}, {b}]")]
    Domain {
        /// Start.
        a: f64,
        /// End.
        b: f64,
    },
    /// A control point of a Bézier curve or B-spline.
    #[error("control point {index} is {}", pt(point))]
    ControlPoint {
        /// Its index.
        index: usize,
        /// Its coordinates.
        point: DVec2,
    },
    /// A control point of a path segment.
    #[error("path segment {segment}, control point {index} is {}", pt(point))]
    PathControlPoint {
        /// The segment.
        segment: usize,
        /// The control point's index in it.
        index: usize,
        /// Its coordinates.
        point: DVec2,
    },
    /// An end point of a piece of a conic path.
    #[error("conic path piece {piece} has the end point {}", pt(point))]
    PiecePoint {
        /// The piece.
        piece: usize,
        /// The point.
        point: DVec2,
    },
    /// A polyline vertex.
    #[error("vertex {index} is {}", pt(point))]
    Vertex {
        /// Its index.
        index: usize,
        /// Its coordinates.
        point: DVec2,
    },
    /// A point of a quadruple of polyline vertices.
    #[error("vertex {index} of the quadruple is {}", pt(point))]
    QuadrupleVertex {
        /// Its index (0..4).
        index: usize,
        /// Its coordinates.
        point: DVec2,
    },
    /// The curve's point at a parameter.
    #[error("f({t}) = {}", pt(point))]
    CurvePoint {
        /// The parameter.
        t: f64,
        /// The point.
        point: DVec2,
    },
    /// The curve at a parameter (its point or a derivative).
    #[error("curve at t = {t}")]
    CurveAt {
        /// The parameter.
        t: f64,
    },
    /// A coordinate of a vertex in R^D.
    #[error("vertex {vertex}, coordinate {axis} is {value}")]
    Coordinate {
        /// The vertex.
        vertex: usize,
        /// The coordinate's index.
        axis: usize,
        /// Its value.
        value: f64,
    },
    /// A pen sample of a stroke.
    #[error("sample {index}: {} at {time}", pt(point))]
    StrokeSample {
        /// Its index.
        index: usize,
        /// Its position.
        point: DVec2,
        /// Its time.
        time: f64,
    },
    /// A named input number (a tolerance, an option, a parameter).
    #[error("{name} = {value}")]
    Value {
        /// What it is.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A formula's value or derivative.
    #[error("{0}")]
    Formula(Box<FormulaError>),
    /// A quantity computed from the input (named), e.g. a Hausdorff distance.
    #[error("{0}")]
    Computed(&'static str),
}

/// How the input is invalid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Invalid {
    /// A tolerance outside its range.
    #[error("{name} must be {allowed}, got {value}")]
    Tolerance {
        /// Which tolerance.
        name: &'static str,
        /// Its range in words, e.g. "> 0", "in (0, 1)".
        allowed: &'static str,
        /// The value given.
        value: f64,
    },
    /// Another parameter outside its range.
    #[error("{name} must be {allowed}, got {value}")]
    OutOfRange {
        /// Which parameter.
        name: &'static str,
        /// Its range in words.
        allowed: &'static str,
        /// The value given.
        value: f64,
    },
    /// A parameter interval [a, b] that is empty (b ≤ a).
    #[error("empty domain [{a}, {b}]")]
    EmptyDomain {
        /// Start.
        a: f64,
        /// End.
        b: f64,
    },
    /// Too few of something (control points, edges, vertices, samples, segments).
    #[error("{what} needs at least {needed} {items}, got {got}")]
    TooFew {
        /// What needs them, e.g. "a Bézier curve".
        what: &'static str,
        /// The items, e.g. "control points".
        items: &'static str,
        /// How many are needed.
        needed: usize,
        /// How many were given.
        got: usize,
    },
    /// An affine arc length polyline's sample count too small for its edges.
    #[error("{samples} samples are too few for {edges} edges (need at least n + 1)")]
    SamplesForEdges {
        /// Samples given.
        samples: usize,
        /// Edges n.
        edges: usize,
    },
    /// An affine arc length polyline's sample count too small for its pieces.
    #[error("{samples} samples are too few for {pieces} inflection-free pieces")]
    SamplesForPieces {
        /// Samples given.
        samples: usize,
        /// Pieces.
        pieces: usize,
    },
    /// Fixed first-edge parameters: not one per piece.
    #[error("fixed_t1 has {given} values for {pieces} pieces")]
    FixedT1Count {
        /// Values given.
        given: usize,
        /// Pieces.
        pieces: usize,
    },
    /// A fixed first-edge parameter outside its piece.
    #[error("fixed t1 = {value} of piece {piece} must lie in ({lo}, {hi}]")]
    FixedT1Range {
        /// The piece.
        piece: usize,
        /// The value.
        value: f64,
        /// The open lower end.
        lo: f64,
        /// The closed upper end.
        hi: f64,
    },
    /// A path segment of an unsupported degree.
    #[error(
        "path segment {segment} has {points} control points; lines, quadratics and cubics (2 to \
         4) are allowed"
    )]
    SegmentDegree {
        /// The segment.
        segment: usize,
        /// Its control points.
        points: usize,
    },
    /// Consecutive path segments (or a closed path's ends) that do not meet.
    #[error("path is not connected: {} are {gap:e} apart (tolerance {tolerance:e})", gap_what(*from, *to))]
    NotConnected {
        /// The segment that ends.
        from: usize,
        /// The segment that should start there (0 for a closed path's closing gap).
        to: usize,
        /// The gap.
        gap: f64,
        /// The join tolerance.
        tolerance: f64,
    },
    /// Consecutive pieces of a conic path that do not meet.
    #[error("conic path pieces {from} and {to} do not meet (gap {gap})")]
    PiecesDoNotMeet {
        /// The first piece.
        from: usize,
        /// The next piece.
        to: usize,
        /// The gap.
        gap: f64,
    },
    /// A joint index that does not exist.
    #[error("no joint {0}")]
    NoJoint(usize),
    /// A piece of a conic path that is itself invalid.
    #[error("conic path piece {index}: {error}")]
    ConicPathPiece {
        /// The piece.
        index: usize,
        /// Why.
        error: Box<GeomError>,
    },
    /// End tangents that do not bound a convex arc over the chord.
    #[error("end tangents do not bound a convex arc over the chord")]
    NotConvex,
    /// A pencil parameter μ with no bounded arc.
    #[error("no bounded arc for μ = {mu} (turning {turning:.4} rad, μ_p = {mu_parabola})")]
    NoBoundedArc {
        /// μ.
        mu: f64,
        /// The frame's turning angle.
        turning: f64,
        /// The parabola's μ.
        mu_parabola: f64,
    },
    /// A parabolic arc asked to turn by π or more.
    #[error("a parabolic arc cannot turn by π or more")]
    ParabolaTurnsPi,
    /// A rational quadratic with weight ≤ 0.
    #[error("rational quadratic weight must be > 0")]
    NonPositiveWeight,
    /// Four vertices that are not an affine arc length quadruple (A_i ≠ A_{i+1}).
    #[error("not an affine arc length quadruple: A_i = {a1}, A_(i+1) = {a2}")]
    NotAalQuadruple {
        /// A_i.
        a1: f64,
        /// A_{i+1}.
        a2: f64,
    },
    /// An osculating conic index outside the polyline.
    #[error(
        "osculating conic index {index} outside 1..={max} of a polyline with {vertices} vertices"
    )]
    ConicIndex {
        /// The index asked for.
        index: usize,
        /// The largest valid index.
        max: isize,
        /// The polyline's vertices.
        vertices: usize,
    },
    /// A subdivision that would exceed its vertex budget.
    #[error("subdivision of {edges} edges by {levels} levels exceeds {max} vertices")]
    SubdivisionTooLarge {
        /// Edges.
        edges: usize,
        /// Levels.
        levels: usize,
        /// The budget.
        max: usize,
    },
    /// Lane–Riesenfeld refinement of degree 0.
    #[error("Lane–Riesenfeld refinement needs degree ≥ 1")]
    ZeroDegree,
    /// Affine length in a space of dimension 0.
    #[error("affine length in R^0")]
    ZeroDimension,
    /// A path without pieces where one is needed.
    #[error("empty path")]
    EmptyPath,
    /// A segment with a number of control points other than 2 to 4.
    #[error("a segment of {points} points (lines, quadratics and cubics only)")]
    SegmentPoints {
        /// Its control points.
        points: usize,
    },
    /// A formula that does not parse, or a bad range.
    #[error("{0}")]
    Formula(Box<FormulaError>),
    /// An affine map that is singular or too close to it (its image would be a line).
    #[error(
        "the affine map is singular: det = {det:e}, |det| / (‖A‖²/2) = {relative:e} (needs ≥ \
         {min:e})"
    )]
    SingularMap {
        /// det A.
        det: f64,
        /// |det A| / (‖A‖²_F / 2): 1 for a similarity.
        relative: f64,
        /// The smallest accepted ratio.
        min: f64,
    },
}

/// Where the second end of a [`Invalid::NotConnected`] gap is.
fn gap_what(from: usize, to: usize) -> String {
    if to == 0 {
        "the closing joint (last segment's end to first segment's start)".to_string()
    } else {
        format!("segment {from}'s end and segment {to}'s start")
    }
}

/// Why the curve is degenerate for the operation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Degenerate {
    /// All of the curve is one point.
    #[error("the curve is a single point")]
    SinglePoint,
    /// det(f', f'') ≡ 0.
    #[error("the curve is straight (det(f', f'') ≡ 0)")]
    Straight,
    /// Straight to rounding: its affine arc length is nothing against its length.
    #[error(
        "the curve is straight: affine arc length {affine_length:e} for Euclidean length {length:e}"
    )]
    NearlyStraight {
        /// Its affine arc length.
        affine_length: f64,
        /// Its Euclidean length (of the sample polygon).
        length: f64,
    },
    /// One inflection-free piece is straight.
    #[error("piece {piece} of the curve (between inflections) is straight")]
    StraightPiece {
        /// The piece.
        piece: usize,
    },
    /// A straight piece that starts and ends at the same point.
    #[error("closed straight piece on [{t0}, {t1}]")]
    ClosedStraightPiece {
        /// Start.
        t0: f64,
        /// End.
        t1: f64,
    },
    /// More inflection-free pieces than edges: each piece between inflections and cusps needs
    /// an edge of its own.
    #[error(
        "{} need{} at least {} edges, got {edges}",
        split_points(inflections, cusps),
        if inflections.len() + cusps.len() == 1 { "s" } else { "" },
        inflections.len() + cusps.len() + 1
    )]
    TooManyInflections {
        /// The inflections' parameters.
        inflections: Vec<f64>,
        /// The cusps' parameters.
        cusps: Vec<f64>,
        /// Edges n asked for.
        edges: usize,
    },
    /// The equal-area construction found no next vertex on the curve.
    #[error(
        "piece {piece}: the construction with A = {area:e} leaves the curve after {built} of \
         {edges} edges (curve too short or too curved for n = {n}, or a cusp)"
    )]
    LeavesCurve {
        /// The piece.
        piece: usize,
        /// Its A.
        area: f64,
        /// Edges constructed.
        built: usize,
        /// Its edges.
        edges: usize,
        /// Edges of the whole polyline.
        n: usize,
    },
    /// Vertices before a piece's last lie past the curve's end.
    #[error(
        "piece {piece}: vertices run past the curve's end (τ = {tau}), the curve is too short or \
         irregular for n = {n} (a cusp, or a straight stretch, where the affine arc length is 0: \
         an equal-area polygon cannot follow a line)"
    )]
    RunsPastEnd {
        /// The piece.
        piece: usize,
        /// The first vertex's replacement parameter past the end.
        tau: f64,
        /// Edges of the whole polyline.
        n: usize,
    },
    /// A piece's last vertex far from the piece's end.
    #[error(
        "piece {piece}: the last vertex misses the piece's end by {offset:.3} edges (curve too \
         irregular for n = {n}, or a cusp)"
    )]
    MissesEnd {
        /// The piece.
        piece: usize,
        /// Signed affine arc length from the end, in edges.
        offset: f64,
        /// Edges of the whole polyline.
        n: usize,
    },
    /// A failure of the construction on a curve with corners, which it cannot follow.
    #[error(
        "{cause}; the curve has {} corner(s), at t = {}, and affine arc length polylines need a \
         curve without corners (split it there)",
        corners.len(),
        list_params(corners)
    )]
    AtCorners {
        /// What failed.
        cause: Box<Degenerate>,
        /// The corners' parameters.
        corners: Vec<f64>,
    },
    /// A segment that is one point where a run needs its tangent.
    #[error("segment {segment} is a point (a run that starts or ends there needs its tangent)")]
    PointSegment {
        /// The segment (in the target's or the contour's numbering, from 0).
        segment: usize,
    },
    /// f' = 0 at a parameter (a cusp) where the operation needs a regular point.
    #[error("a cusp at t = {t} (f' = 0)")]
    Cusp {
        /// The parameter (of the segment or curve in question).
        t: f64,
    },
    /// f' = 0 somewhere on an interval.
    #[error("singular curve point (f' = 0) on [{t0}, {t1}]")]
    Singular {
        /// Start.
        t0: f64,
        /// End.
        t1: f64,
    },
    /// A sub-arc of a conic arc without a frame, or one that turns by π.
    #[error("sub-arc {index} of the conic arc has no rational quadratic (turns by π or more)")]
    SubArc {
        /// Its index.
        index: usize,
    },
    /// A conic arc with coincident ends or a zero tangent.
    #[error("conic arc with coincident ends or zero tangent")]
    ConicArcEnds,
    /// Five points that are one point.
    #[error("five coincident points")]
    CoincidentPoints,
    /// Five points that do not fix one conic.
    #[error("the five points do not fix a unique conic")]
    NoUniqueConic,
    /// A = 0 in an affine arc length polyline.
    #[error("A = 0: the polyline is not an affine arc length polyline")]
    ZeroArea,
    /// Three consecutive vertices on a line.
    #[error("A = 0: three consecutive vertices are collinear")]
    CollinearVertices,
    /// Consecutive vertices that coincide.
    #[error("coincident consecutive vertices in the quadruple")]
    CoincidentVertices,
    /// k ≥ 4: no osculating conic (Käferböck eq. (7) needs k < 4).
    #[error("k = {k} ≥ 4: no osculating conic (Käferböck eq. (7) needs k < 4)")]
    NoOsculatingConic {
        /// The discrete affine curvature.
        k: f64,
    },
    /// The conditions of an osculating conic are rank-deficient.
    #[error("{which} osculating conic: rank-deficient conditions")]
    RankDeficient {
        /// "inner" or "outer".
        which: &'static str,
    },
    /// Inner and outer osculating conics that are not homothetic.
    #[error("inner and outer osculating conics are not homothetic")]
    NotHomothetic,
    /// A quadruple of zero size.
    #[error("zero-size quadruple")]
    ZeroSizeQuadruple,
    /// f' = 0: curvature undefined.
    #[error("zero velocity: curvature undefined")]
    ZeroVelocity,
    /// A stroke run whose end velocity vanishes.
    #[error("zero end velocity of a stroke run")]
    ZeroEndVelocity,
    /// A stroke run of zero length.
    #[error("a stroke run of zero length")]
    ZeroLengthRun,
    /// A stroke run too short for an affine arc length polyline.
    #[error("AAL polyline too short")]
    AalTooShort,
    /// No affine arc length polyline could be built for a stroke run.
    #[error("no AAL polyline for the run")]
    NoAalPolyline,
    /// The stroke smoothing's linear system is singular.
    #[error("smoothing system is singular")]
    SingularSmoothing,
}

impl Degenerate {
    /// Whether this is a failure of the affine arc length polyline's construction to follow the
    /// curve (which a corner of the curve may explain), not a curve that is a point or straight.
    pub fn is_construction_failure(&self) -> bool {
        matches!(
            self,
            Degenerate::LeavesCurve { .. }
                | Degenerate::RunsPastEnd { .. }
                | Degenerate::MissesEnd { .. }
                | Degenerate::TooManyInflections { .. }
        )
    }
}

/// "2 inflections at t = 0.2500, 0.7500 and 1 cusp at t = 0.5000".
fn split_points(inflections: &[f64], cusps: &[f64]) -> String {
    let part = |ts: &[f64], one: &str, many: &str| {
        let name = if ts.len() == 1 { one } else { many };
        format!("{} {name} at t = {}", ts.len(), list_params(ts))
    };
    match (inflections.is_empty(), cusps.is_empty()) {
        (_, true) => part(inflections, "inflection", "inflections"),
        (true, false) => part(cusps, "cusp", "cusps"),
        (false, false) => format!(
            "{} and {}",
            part(inflections, "inflection", "inflections"),
            part(cusps, "cusp", "cusps")
        ),
    }
}

/// Up to four parameters to 4 decimals, then "…".
fn list_params(ts: &[f64]) -> String {
    let mut s: Vec<String> = ts.iter().take(4).map(|t| format!("{t:.4}")).collect();
    if ts.len() > 4 {
        s.push("…".into());
    }
    s.join(", ")
}

/// What did not converge.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NoConvergence {
    /// No arc from a breakpoint is within ε.
    #[error("no arc from t = {t} is within ε = {eps:e}")]
    NoArcWithin {
        /// The breakpoint.
        t: f64,
        /// ε.
        eps: f64,
    },
    /// The breakpoint search did not advance.
    #[error("stalled at t = {t}")]
    Stalled {
        /// Where.
        t: f64,
    },
    /// No B-spline within the accuracy.
    #[error("no B-spline with ≤ {max_edges} edges within {accuracy}")]
    NoBSpline {
        /// The edge budget.
        max_edges: usize,
        /// The accuracy.
        accuracy: f64,
    },
    /// No quadratic run is certified within the tolerance.
    #[error("no run is certified within {tol:e} (the search gave up at its ceiling)")]
    NoRunCertified {
        /// The tolerance.
        tol: f64,
    },
    /// No common segment count certifies every master of a font.
    #[error("no common count certifies every master within {tol:e}")]
    NoCommonCount {
        /// The tolerance.
        tol: f64,
    },
    /// The B-spline search lost its candidate.
    #[error("B-spline search lost its candidate")]
    LostCandidate,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_are_listed_with_their_parameters() {
        let e = GeomError::from(Degenerate::AtCorners {
            cause: Box::new(Degenerate::MissesEnd {
                piece: 0,
                offset: 2.5,
                n: 20,
            }),
            corners: vec![1.0, 2.0, 3.0, 4.0, 5.0],
        });
        assert_eq!(
            e.to_string(),
            "degenerate curve: piece 0: the last vertex misses the piece's end by 2.500 edges \
             (curve too irregular for n = 20, or a cusp); the curve has 5 corner(s), at t = \
             1.0000, 2.0000, 3.0000, 4.0000, …, and affine arc length polylines need a curve \
             without corners (split it there)"
        );
    }

    #[test]
    fn inflections_and_cusps_need_one_edge_more() {
        let e = Degenerate::TooManyInflections {
            inflections: vec![0.25, 0.5, 0.75],
            cusps: vec![],
            edges: 2,
        };
        assert_eq!(
            e.to_string(),
            "3 inflections at t = 0.2500, 0.5000, 0.7500 need at least 4 edges, got 2"
        );
        let e = Degenerate::TooManyInflections {
            inflections: vec![0.25],
            cusps: vec![0.5, 1.0],
            edges: 3,
        };
        assert_eq!(
            e.to_string(),
            "1 inflection at t = 0.2500 and 2 cusps at t = 0.5000, 1.0000 need at least 4 edges, \
             got 3"
        );
        let e = Degenerate::TooManyInflections {
            inflections: vec![],
            cusps: vec![0.5],
            edges: 1,
        };
        assert_eq!(
            e.to_string(),
            "1 cusp at t = 0.5000 needs at least 2 edges, got 1"
        );
    }
}

//! Tolerances shared by several parts of the geometry core, each with why it has its value.
//! (Tolerances of one algorithm are named where that algorithm lives.) All are relative: to a
//! curve's size (the largest distance of its points from its start, or its bounding box) or to
//! the length of its parameter domain.

/// Lengths below this fraction of a curve's size are rounding: points closer are one point, and
/// a curve that stays closer than this to a line is straight. Coordinates carry ~1e-16 relative
/// error and evaluating a Bézier of degree ≤ 7 or a formula amplifies it by at most ~1e3, so this
/// leaves two orders of magnitude above the noise, far below any feature a drawing holds.
pub const SIZE_ROUNDING: f64 = 1e-12;

/// Parameter intervals shorter than this fraction of the domain are empty: split points and joint
/// parameters are located to ~1e-15 of the domain, so a shorter piece is the same point found
/// twice, not geometry to approximate.
pub const PARAM_ROUNDING: f64 = 1e-12;

/// Split points closer than this fraction of the domain are one point (a cusp also found as an
/// inflection, an inflection at a joint): the Bernstein root isolation and the sampled root
/// finders agree to far better than this, while distinct features of a real curve are far
/// farther apart.
pub const SPLIT_MERGE: f64 = 1e-9;

/// The one-sided tangents of the corner test are taken this fraction of the domain either side
/// of a joint: close enough that a smooth curve's tangent turns by only ~1e-7 rad (below the
/// test's 1e-4), far enough from the joint that the two evaluations are on the two segments.
pub const CORNER_PROBE: f64 = 1e-7;

// Critical points (`geom::critical`).

/// A polynomial (the sextactic numerator N) is identically zero when its Bernstein coefficients
/// are below this fraction of the bound of the terms it is the difference of: for a conic drawn
/// as a Bézier the terms cancel exactly and leave rounding of ~1e-13 of the bound (degree ≤ 7),
/// while any other curve keeps N at a fair fraction of it.
pub const CANCELLED_TERMS: f64 = 1e-10;

/// A root of N where det(f', f'') is below this fraction of its largest Bernstein coefficient is
/// an inflection (N vanishes there with the determinant), not a sextactic point: a simple root of
/// the determinant located to 1e-15 leaves it ~1e-15 of its size, a sextactic point far more.
pub const DET_VANISHES: f64 = 1e-10;

/// A sign change whose located root still has |f| above this fraction of |f| at the bracket's ends
/// is a pole (f through ±∞), not a zero: at a simple zero bracketed to 1e-15 of the domain |f| is
/// ~1e-15 of the ends', through a pole it grows instead.
pub const POLE_RATIO: f64 = 1e-6;

/// Straight stretches that meet to this fraction of the domain are end to end (the whole curve
/// straight): their ends are located to ~1e-12 of the domain, three orders below.
pub const STRETCH_JOIN: f64 = 1e-9;

/// Sine of the angle between the one-sided unit tangents above which a joint is a corner:
/// 1e-4 rad (≈ 0.006°) is far above the ~1e-7 rad the tangent turns over [`CORNER_PROBE`] on a
/// smooth curve and far below any designed corner.
pub const CORNER_SINE: f64 = 1e-4;

/// 1 − cos of the same angle above which a joint is a corner: (1.4e-4)²/2 = 1e-8, the angle of
/// [`CORNER_SINE`] seen by the cosine, which also sees a reversal (sine 0, cosine −1).
pub const CORNER_COSINE_GAP: f64 = 1e-8;

/// A point where |f'| is below this fraction of the hodograph's size (or of the typical sampled
/// speed) is a cusp: a minimum of |f'| located to 1e-14 of the domain leaves |f'| ~1e-14 of the
/// speed at a true zero, and a regular point's speed is a fair fraction of the typical one.
pub const CUSP_SPEED: f64 = 1e-9;

/// The golden-section tolerance, as a fraction of the domain, of a sampled minimum of |f'|:
/// near the f64 resolution of the parameter, so |f'| at the minimum is rounding at a true cusp.
pub const CUSP_MINIMUM_PARAM: f64 = 1e-14;

/// Bernstein coefficients below this fraction of the largest are zeros for the sign of a
/// polynomial at an end (the determinant's coefficients are differences of products of
/// coordinates, exact to ~1e-16 of the largest).
pub const COEFFICIENT_ZERO: f64 = 1e-14;

/// dk/dr below this fraction of κ² (which has the units of dk/dr) all along a piece: the piece is
/// a conic arc (every point sextactic), as dk/dr ≡ 0 to rounding (~1e-12 of κ² for degree ≤ 7).
pub const CONIC_DK_DR: f64 = 1e-9;

/// Sign changes of dk/dr within this fraction of the domain of an inflection are its pole, not
/// sextactic points: the grid's sign change there is located to ~1e-12, and a true sextactic point
/// this close to an inflection is below the grid's resolution (1/4096) anyway.
pub const NEAR_INFLECTION: f64 = 1e-6;

// Bernstein root isolation (`geom::bernstein`).

/// A critical point of a polynomial (a root of its derivative) where |p| is below this fraction
/// of the largest coefficient is a double root (touching zero without a sign change): evaluation
/// in Bernstein form is accurate to ~1e-15 of the coefficients.
pub const DOUBLE_ROOT_VALUE: f64 = 1e-12;

/// A double root within this distance (in u ∈ [0, 1]) of a root already found is that root.
pub const DOUBLE_ROOT_MERGE: f64 = 1e-9;

/// The finest root isolation width in u: a few ulps of 1, the resolution of u itself.
pub const ISOLATION_FLOOR: f64 = 1e-16;

// Pencil strokes (`geom::stroke`).

/// Values (pivots, residuals, back-substitution diagonals) below this fraction of the system's
/// scale are zero: the systems are assembled from coordinates exact to ~1e-16 relative.
pub const SYSTEM_ZERO: f64 = 1e-14;

/// The stroke band's diagonal entries below this fraction of the largest make the band singular
/// (a factorisation of a well-posed band keeps its pivots within ~1e3 of each other).
pub const BAND_PIVOT: f64 = 1e-13;

/// A positive floor for scales that divide (a residual maximum, a cell size): keeps an all-zero
/// input from dividing by zero without changing any nonzero one.
pub const DIVISION_FLOOR: f64 = 1e-300;

/// The smallest cell size and extent of the distance grid, in units: a stroke of one point still
/// gets a grid of one cell.
pub const GRID_CELL_FLOOR: f64 = 1e-12;

/// Pen samples closer than this fraction of the stroke's extent, and parameters closer than this
/// fraction of the span (a corner and a joint, two offset samples), are one: pen positions carry
/// at least ~1e-6 of the extent as noise, so nothing closer is geometry.
pub const STROKE_MERGE: f64 = 1e-9;

/// The Newton iteration for a foot parameter stops when a step is below this fraction of the
/// parameter interval (or of 1): the resolution of the parameter.
pub const FOOT_STEP: f64 = 1e-13;

/// Determinants of 2 × 2 Newton systems below this are singular (the extensions' system is in
/// units of the stroke, scaled to ~1).
pub const NEWTON_DET_FLOOR: f64 = 1e-12;

/// A point beyond a piece's end counts as outside (distance to the end point) only when farther
/// than the normal offset by this relative margin, so that a foot at the end is not flipped by
/// rounding.
pub const END_MARGIN: f64 = 1e-9;

/// The Levenberg–Marquardt damping of the stroke refinement: its start (a small fraction of the
/// Hessian's diagonal, close to Gauss–Newton), its floor, and the diagonal's floor.
pub const LM_DAMPING_START: f64 = 1e-3;
/// See [`LM_DAMPING_START`].
pub const LM_DAMPING_FLOOR: f64 = 1e-9;
/// See [`LM_DAMPING_START`].
pub const LM_DIAGONAL_FLOOR: f64 = 1e-12;

/// The largest B-spline the stroke fit tries (edges): far above a hand-drawn stroke's need (a few
/// hundred) and small enough that the failure is quick.
pub const MAX_STROKE_EDGES: usize = 4096;

/// A bracket narrower than this (in the parameter of the line search) is converged.
pub const BRACKET_WIDTH: f64 = 1e-9;

/// Spline knot intervals shorter than this (in u) are empty.
pub const KNOT_INTERVAL: f64 = 1e-9;

/// An Illinois step of the stroke's run search stays this fraction of the bracket inside it, so
/// the bracket shrinks at every step even where the secant lands on an end.
pub const ILLINOIS_MARGIN: f64 = 1e-3;

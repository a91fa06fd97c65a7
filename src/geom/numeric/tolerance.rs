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

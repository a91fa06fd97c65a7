//! Affine maps x ↦ A x + b of every curve kind, and the maps an editor offers (move, rotate,
//! scale, flip), validated: a singular or non-finite map is a typed error, never a curve
//! crushed onto a line.
//!
//! Every kind maps exactly (up to rounding), with its parametrisation kept, so that
//! `apply(c, A, b)` evaluated at t is A c(t) + b:
//! - Bézier curves, paths and uniform quadratic B-splines: the control points map (Bézier and
//!   B-spline curves are affinely invariant);
//! - formula curves: the expressions are wrapped, x' = a₁₁·(x) + a₁₂·(y) + b₁ and likewise y'
//!   (coefficients that are 0 drop their term, 1 drops its factor; numbers are written as
//!   shortest round-trip decimals, so they parse back to the same f64);
//! - conic paths: end points and tangents map, and μ is the pencil member through the image of
//!   the arc's middle point ([`super::conic_path`]); the parameter (the ray angle from P0) is
//!   not affinely invariant, so a conic path keeps its point set and ends, not its parameter.
//!
//! What the maps do to the affine invariants (Ghosh–Petitjean–Vegter section 2.1): with
//! δ = det A, the image α̃ = A α has [α̃', α̃''] = δ [α', α''], so its affine arc length element
//! (2.3) is φ̃ = δ^(1/3) φ (real cube root: a reflection reverses the sign of the signed
//! length) and its affine arc length parameter r̃ = δ^(1/3) r. Then γ̃(r̃) = A γ(r̃ δ^(−1/3)) has
//! k̃ = [γ̃'', γ̃'''] = δ · δ^(−2/3) · δ^(−1) [γ'', γ'''] = δ^(−2/3) k, i.e. k̃ = |δ|^(−2/3) k.
//! Equi-affine maps (δ = 1) leave both unchanged, which is why the paper works with them; see
//! [`affine_length_factor`] and [`affine_curvature_factor`].

use glam::{DAffine2, DMat2, DVec2};

use super::any::AnyCurve;
use super::bezier::Bezier;
use super::bspline::QuadraticBSpline;
use super::conic_arc::{ConicArc, EndFrame};
use super::conic_path::{ConicPath, ConicPiece};
use super::error::{GeomError, Invalid, NonFinite};
use super::formula::FormulaCurve;
use super::path::Path;

/// Smallest accepted |det A| / (‖A‖²_F / 2): the ratio is 1 for a similarity and about
/// 2 σ_min / σ_max (the inverse condition number, doubled) for a very anisotropic map. Below
/// it the image is a line to rounding, and the map is refused.
pub const MIN_RELATIVE_DET: f64 = 1e-12;

/// Checks that x ↦ A x + b is finite and invertible: every entry finite
/// ([`NonFinite::Value`], also for a determinant that overflows), and |det A| ≥ [`MIN_RELATIVE_DET`] · ‖A‖²_F / 2
/// ([`Invalid::SingularMap`]; the zero matrix included).
pub fn check_map(map: &DAffine2) -> Result<(), GeomError> {
    let m = map.matrix2;
    let entries = [
        ("affine map entry a11", m.x_axis.x),
        ("affine map entry a21", m.x_axis.y),
        ("affine map entry a12", m.y_axis.x),
        ("affine map entry a22", m.y_axis.y),
        ("affine map translation b1", map.translation.x),
        ("affine map translation b2", map.translation.y),
    ];
    if let Some(&(name, value)) = entries.iter().find(|(_, v)| !v.is_finite()) {
        return Err(NonFinite::Value { name, value }.into());
    }
    let det = m.determinant();
    if !det.is_finite() {
        return Err(NonFinite::Value {
            name: "determinant of the affine map",
            value: det,
        }
        .into());
    }
    let half_norm2 = 0.5 * (m.x_axis.length_squared() + m.y_axis.length_squared());
    let relative = if half_norm2 > 0.0 {
        det.abs() / half_norm2
    } else {
        0.0
    };
    if relative < MIN_RELATIVE_DET {
        return Err(Invalid::SingularMap {
            det,
            relative,
            min: MIN_RELATIVE_DET,
        }
        .into());
    }
    Ok(())
}

/// The image of `curve` under x ↦ A x + b (`a` the 2×2 matrix, `b` the translation); see
/// [`apply_map`].
pub fn apply(curve: &AnyCurve, a: DMat2, b: DVec2) -> Result<AnyCurve, GeomError> {
    apply_map(curve, &DAffine2::from_mat2_translation(a, b))
}

/// The image of `curve` under an affine map (see the module documentation for each kind).
/// Errors: a singular or non-finite map ([`check_map`]); an image that overflows f64
/// ([`NonFinite`]); a formula whose wrapped text does not parse (cannot happen for texts the
/// formula parser accepted; reported as [`Invalid::Formula`]). A formula image is checked for
/// overflow at 17 samples where the original is finite there.
pub fn apply_map(curve: &AnyCurve, map: &DAffine2) -> Result<AnyCurve, GeomError> {
    check_map(map)?;
    match curve {
        AnyCurve::Bezier { bezier } => Ok(map_bezier(bezier, map)?.into()),
        AnyCurve::Path { path } => {
            let segs = path
                .segments()
                .iter()
                .map(|s| map_bezier(s, map))
                .collect::<Result<Vec<_>, _>>()?;
            // The map is applied to each shared end point by the same arithmetic, so the
            // segments still meet exactly.
            Ok(Path::from_beziers(segs, path.is_closed())?.into())
        }
        AnyCurve::BSpline { bspline } => {
            let c = bspline
                .control()
                .iter()
                .map(|p| map.transform_point2(*p))
                .collect();
            Ok(QuadraticBSpline::new(c)?.into())
        }
        AnyCurve::Formula { formula } => Ok(map_formula(formula, map)?.into()),
        AnyCurve::Conic { conic } => Ok(map_conic(conic, map)?.into()),
    }
}

/// Each control point mapped; the constructor rejects an overflow to ±inf.
fn map_bezier(b: &Bezier, map: &DAffine2) -> Result<Bezier, GeomError> {
    Bezier::new(
        b.points()
            .iter()
            .map(|p| map.transform_point2(*p))
            .collect(),
    )
}

/// A number as formula text: shortest round-trip decimal, negatives as `(-v)`.
fn number_text(v: f64) -> String {
    if v.is_sign_negative() {
        format!("(-{:?})", -v)
    } else {
        format!("{v:?}")
    }
}

/// The text of c₁·(x) + c₂·(y) + d, leaving out zero terms and unit factors.
fn linear_text(c1: f64, x: &str, c2: f64, y: &str, d: f64) -> String {
    let term = |c: f64, s: &str| -> Option<String> {
        if c == 0.0 {
            None
        } else if c == 1.0 {
            Some(format!("({s})"))
        } else if c == -1.0 {
            Some(format!("(-({s}))"))
        } else {
            Some(format!("{}*({s})", number_text(c)))
        }
    };
    let mut parts: Vec<String> = [term(c1, x), term(c2, y)].into_iter().flatten().collect();
    if d != 0.0 || parts.is_empty() {
        parts.push(number_text(d));
    }
    parts.join(" + ")
}

/// x' = a₁₁ x + a₁₂ y + b₁, y' = a₂₁ x + a₂₂ y + b₂ as wrapped texts, on the same range (and
/// range text).
fn map_formula(f: &FormulaCurve, map: &DAffine2) -> Result<FormulaCurve, GeomError> {
    let m = map.matrix2;
    let (x, y) = (f.x_src(), f.y_src());
    let xs = linear_text(m.x_axis.x, x, m.y_axis.x, y, map.translation.x);
    let ys = linear_text(m.x_axis.y, x, m.y_axis.y, y, map.translation.y);
    let out = match f.range_src() {
        Some(r) => FormulaCurve::parse(&format!("{xs}; {ys}"), r),
        None => FormulaCurve::new(&xs, &ys, f.range()),
    };
    let g = out.map_err(|e| GeomError::from(Invalid::Formula(Box::new(e))))?;
    // An image that overflows where the curve itself was finite: checked at a few samples
    // (a singularity of the formula itself stays what it was).
    if f.validate_with(IMAGE_CHECK_SAMPLES, 0).is_ok() {
        g.validate_with(IMAGE_CHECK_SAMPLES, 0)
            .map_err(|e| NonFinite::Formula(Box::new(e)))?;
    }
    Ok(g)
}

/// Samples at which a mapped formula curve is checked for overflow.
const IMAGE_CHECK_SAMPLES: usize = 17;

/// Lines map their ends; an arc maps its ends and tangents, and takes the pencil member through
/// the image of its middle point (errors: a frame the map makes non-finite, a middle point on
/// the image chord, which an invertible map cannot produce except by rounding).
fn map_conic(c: &ConicPath, map: &DAffine2) -> Result<ConicPath, GeomError> {
    let p = |q: DVec2| map.transform_point2(q);
    let pieces = c
        .pieces()
        .iter()
        .map(|piece| -> Result<ConicPiece, GeomError> {
            match piece {
                ConicPiece::Line { p0, p2 } => Ok(ConicPiece::Line {
                    p0: p(*p0),
                    p2: p(*p2),
                }),
                ConicPiece::Arc { arc } => {
                    let mid = p(arc.point_on_ray(0.5 * arc.ray_span()));
                    let f = EndFrame::new(
                        p(arc.p0),
                        map.transform_vector2(arc.tangent0),
                        p(arc.p2),
                        map.transform_vector2(arc.tangent2),
                    )?;
                    let mu = f.mu_through(mid).ok_or(NonFinite::Computed(
                        "the pencil parameter μ of a mapped conic arc",
                    ))?;
                    Ok(ConicPiece::Arc {
                        arc: ConicArc::from_frame(&f, mu)?,
                    })
                }
            }
        })
        .collect::<Result<Vec<_>, GeomError>>()?;
    ConicPath::new(pieces)
}

/// The translation x ↦ x + v.
pub fn translation(v: DVec2) -> DAffine2 {
    DAffine2::from_translation(v)
}

/// The map A about a fixed point c: x ↦ c + A (x − c).
pub fn about(center: DVec2, a: DMat2) -> DAffine2 {
    DAffine2::from_mat2_translation(a, center - a * center)
}

/// (cos θ, sin θ) for θ in degrees, exact (0, ±1) at multiples of 90° so that quarter turns
/// are exact permutations of the coordinates.
fn cos_sin_degrees(deg: f64) -> (f64, f64) {
    let quarter = deg / 90.0;
    if quarter == quarter.round() && quarter.abs() < 1e15 {
        match (quarter as i64).rem_euclid(4) {
            0 => (1.0, 0.0),
            1 => (0.0, 1.0),
            2 => (-1.0, 0.0),
            _ => (0.0, -1.0),
        }
    } else {
        let (s, c) = deg.to_radians().sin_cos();
        (c, s)
    }
}

/// Rotation by `deg` degrees counter-clockwise (the document is y-up) about `center`; exact at
/// multiples of 90°.
pub fn rotation_degrees(center: DVec2, deg: f64) -> DAffine2 {
    let (c, s) = cos_sin_degrees(deg);
    about(
        center,
        DMat2::from_cols(DVec2::new(c, s), DVec2::new(-s, c)),
    )
}

/// Scaling by `sx`, `sy` along the axes about `center` (a negative factor flips).
pub fn scaling(center: DVec2, sx: f64, sy: f64) -> DAffine2 {
    about(center, DMat2::from_diagonal(DVec2::new(sx, sy)))
}

/// Which way a flip mirrors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flip {
    /// Left ↔ right: x ↦ 2c_x − x (mirror in the vertical line through the centre).
    Horizontal,
    /// Top ↔ bottom: y ↦ 2c_y − y (mirror in the horizontal line through the centre).
    Vertical,
}

/// The mirror of [`Flip`] through `center` (exact: negation and one subtraction).
pub fn flip(center: DVec2, which: Flip) -> DAffine2 {
    match which {
        Flip::Horizontal => scaling(center, -1.0, 1.0),
        Flip::Vertical => scaling(center, 1.0, -1.0),
    }
}

/// The factor δ^(1/3) (real cube root, δ = det A) by which the map multiplies the signed
/// affine arc length of every curve (Ghosh–Petitjean–Vegter (2.3); see the module docs).
pub fn affine_length_factor(map: &DAffine2) -> f64 {
    map.matrix2.determinant().cbrt()
}

/// The factor |δ|^(−2/3) by which the map multiplies the affine curvature k of every curve
/// (from k = [γ'', γ'''] in affine arc length, Ghosh–Petitjean–Vegter (2.5); module docs).
pub fn affine_curvature_factor(map: &DAffine2) -> f64 {
    map.matrix2.determinant().abs().powf(-2.0 / 3.0)
}

#[cfg(test)]
mod tests;

//! Split points of the curve (Ghosh–Petitjean–Vegter §2.5): path joints and corners, cusps,
//! inflections and sextactic points (dk/dr = 0), between which the curve is an affine spiral; and
//! the straight pieces, which become line segments.

use glam::DVec2;

use super::super::bezier::Bezier;
use super::super::critical::{critical_points_in, is_corner};
use super::super::curve::{ParamCurve, det};
use super::super::error::{Degenerate, GeomError, Invalid, NonFinite};
use super::super::numeric::tolerance::{CORNER_PROBE, SIZE_ROUNDING, SPLIT_MERGE};
use super::{ArcType, BreakReason, Breakpoint, SplineArc};

/// Samples (intervals) of the straightness test and of the curve's rough size. A Bézier piece's
/// distance from a line is a polynomial of degree ≤ 7 in t: within rounding of zero at 65
/// equally spaced points it is within rounding everywhere (by Lagrange interpolation), so the
/// test is exact for glyph and path segments; for other curves it is a sampling test.
pub(super) const STRAIGHT_SAMPLES: usize = 64;

/// A sampled inflection or sextactic point is dropped where the curve is straight within this
/// fraction of the domain either side: on a straight stretch (D ≡ 0) the sign changes of D and
/// dk/dr are rounding, and a real one is at least this far from a straight stretch's end.
const STRAIGHT_NEIGHBOURHOOD: f64 = 1e-3;

/// Split points of the curve: joints, cusps, inflections, sextactic points (sorted, with reasons).
pub fn split_points(curve: &impl ParamCurve) -> Vec<Breakpoint> {
    split_points_with(curve, true)
}

/// [`split_points`], optionally without the sextactic points.
pub fn split_points_with(curve: &impl ParamCurve, sextactic: bool) -> Vec<Breakpoint> {
    split_points_in(curve, sextactic, curve.bernstein_pieces().as_deref())
}

/// [`split_points_with`] with the polynomial pieces given (`curve.bernstein_pieces()`).
pub(super) fn split_points_in(
    curve: &impl ParamCurve,
    sextactic: bool,
    bern: Option<&[(Bezier, f64, f64)]>,
) -> Vec<Breakpoint> {
    let (a, b) = curve.domain();
    let span = b - a;
    let mut out: Vec<Breakpoint> = Vec::new();
    for t in curve.breaks() {
        if t > a && t < b {
            let corner = is_corner(curve, t, CORNER_PROBE * span);
            out.push(Breakpoint {
                t,
                reason: if corner {
                    BreakReason::Corner
                } else {
                    BreakReason::Joint
                },
            });
        }
    }
    let near =
        |out: &[Breakpoint], t: f64| out.iter().any(|q| (q.t - t).abs() <= SPLIT_MERGE * span);
    let (cusp, infl, sext) = critical_points_in(curve, bern, sextactic);
    for t in cusp {
        if t > a && t < b && !near(&out, t) {
            out.push(Breakpoint {
                t,
                reason: BreakReason::Cusp,
            });
        }
    }
    // Straight stretches (D ≡ 0): the sampled sign changes of D and dk/dr there are rounding.
    // (Polynomial pieces are handled exactly by `critical`.)
    let poly = bern.is_some();
    let size = if poly {
        0.0
    } else {
        rough_size(curve, None).unwrap_or(0.0)
    };
    let straight_at = |t: f64| {
        let h = STRAIGHT_NEIGHBOURHOOD * span;
        !poly && is_straight(curve, (t - h).max(a), (t + h).min(b), size)
    };
    for t in infl {
        if straight_at(t) {
            continue;
        }
        if t > a && t < b && !near(&out, t) {
            out.push(Breakpoint {
                t,
                reason: BreakReason::Inflection,
            });
        }
    }
    for t in sext {
        if straight_at(t) {
            continue;
        }
        if t > a && t < b && !near(&out, t) {
            out.push(Breakpoint {
                t,
                reason: BreakReason::Sextactic,
            });
        }
    }
    out.sort_by(|p, q| p.t.total_cmp(&q.t));
    out
}

/// Size of the curve from [`STRAIGHT_SAMPLES`] + 1 samples, or from the control points of
/// polynomial pieces (largest distance from the start point; 0 for a point).
pub(super) fn rough_size(
    curve: &impl ParamCurve,
    bern: Option<&[(Bezier, f64, f64)]>,
) -> Result<f64, GeomError> {
    if let Some(pieces) = bern {
        let p0 = pieces.first().and_then(|p| p.0.points().first().copied());
        let p0 = p0.ok_or(Invalid::EmptyPath)?;
        let mut m = 0.0f64;
        for (segment, p) in pieces.iter().enumerate() {
            for (index, q) in p.0.points().iter().enumerate() {
                if !q.is_finite() {
                    return Err(NonFinite::PathControlPoint {
                        segment,
                        index,
                        point: *q,
                    }
                    .into());
                }
                m = m.max((*q - p0).length());
            }
        }
        return Ok(m);
    }
    let (a, b) = curve.domain();
    let p0 = curve.eval(a);
    let mut m = 0.0f64;
    let n = STRAIGHT_SAMPLES as f64;
    for i in 0..=STRAIGHT_SAMPLES {
        let t = a + (b - a) * i as f64 / n;
        let p = curve.eval(t);
        if !p.is_finite() {
            return Err(NonFinite::CurvePoint { t, point: p }.into());
        }
        m = m.max((p - p0).length());
    }
    Ok(m)
}

/// Whether the curve is straight on [t0, t1]: [`STRAIGHT_SAMPLES`] + 1 samples within
/// [`SIZE_ROUNDING`] × (curve size) of the chord line.
pub(super) fn is_straight(curve: &impl ParamCurve, t0: f64, t1: f64, diag: f64) -> bool {
    let p0 = curve.eval(t0);
    let p1 = curve.eval(t1);
    let c = p1 - p0;
    let len = c.length();
    if len == 0.0 {
        return false;
    }
    let u = c / len;
    let n = STRAIGHT_SAMPLES as f64;
    (0..=STRAIGHT_SAMPLES).all(|i| {
        let p = curve.eval(t0 + (t1 - t0) * i as f64 / n);
        det(u, p - p0).abs() <= SIZE_ROUNDING * diag
    })
}

pub(super) fn line_arc(curve: &impl ParamCurve, t0: f64, t1: f64) -> Result<SplineArc, GeomError> {
    let p0 = curve.eval(t0);
    let p2 = curve.eval(t1);
    let c = p2 - p0;
    let u = c.normalize_or_zero();
    if u == DVec2::ZERO {
        return Err(Degenerate::ClosedStraightPiece { t0, t1 }.into());
    }
    // Largest distance of the piece from the segment (it is straight to rounding).
    let n = u.perp();
    let samples = STRAIGHT_SAMPLES as f64;
    let h = (0..=STRAIGHT_SAMPLES)
        .map(|i| det(u, curve.eval(t0 + (t1 - t0) * i as f64 / samples) - p0).abs())
        .fold(0.0f64, f64::max);
    Ok(SplineArc {
        arc_type: ArcType::Line,
        t0,
        t1,
        p0,
        p2,
        tangent0: u,
        tangent2: u,
        conic: [0.0, 0.0, 0.0, 0.5 * n.x, 0.5 * n.y, -n.dot(p0)],
        bezier: None,
        hausdorff: h,
        extrema: None,
        arc: None,
    })
}

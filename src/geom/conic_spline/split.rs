//! Split points of the curve (Ghosh–Petitjean–Vegter §2.5): path joints and corners, cusps,
//! inflections and sextactic points (dk/dr = 0), between which the curve is an affine spiral; and
//! the straight pieces, which become line segments.

use glam::DVec2;

use super::super::bezier::Bezier;
use super::super::critical::{critical_points_in, is_corner};
use super::super::curve::{GeomError, ParamCurve, det};
use super::{ArcType, BreakReason, Breakpoint, SplineArc};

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
            let corner = is_corner(curve, t, 1e-7 * span);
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
    let near = |out: &[Breakpoint], t: f64| out.iter().any(|q| (q.t - t).abs() <= 1e-9 * span);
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
        let h = 1e-3 * span;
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

/// Size of the curve from 65 samples (largest distance from the start point; 0 for a point).
pub(super) fn rough_size(
    curve: &impl ParamCurve,
    bern: Option<&[(Bezier, f64, f64)]>,
) -> Result<f64, GeomError> {
    if let Some(pieces) = bern {
        let p0 = pieces.first().and_then(|p| p.0.points().first().copied());
        let p0 = p0.ok_or_else(|| GeomError::Invalid("empty path".into()))?;
        let mut m = 0.0f64;
        for q in pieces.iter().flat_map(|p| p.0.points().iter()) {
            if !q.is_finite() {
                return Err(GeomError::NonFinite("control point".into()));
            }
            m = m.max((*q - p0).length());
        }
        return Ok(m);
    }
    let (a, b) = curve.domain();
    let p0 = curve.eval(a);
    let mut m = 0.0f64;
    for i in 0..=64 {
        let p = curve.eval(a + (b - a) * i as f64 / 64.0);
        if !p.is_finite() {
            return Err(GeomError::NonFinite("curve point".into()));
        }
        m = m.max((p - p0).length());
    }
    Ok(m)
}

/// Whether the curve is straight on [t0, t1]: 65 samples within 1e-12 × (curve size) of the
/// chord line.
pub(super) fn is_straight(curve: &impl ParamCurve, t0: f64, t1: f64, diag: f64) -> bool {
    let p0 = curve.eval(t0);
    let p1 = curve.eval(t1);
    let c = p1 - p0;
    let len = c.length();
    if len == 0.0 {
        return false;
    }
    let u = c / len;
    (0..=64).all(|i| {
        let p = curve.eval(t0 + (t1 - t0) * i as f64 / 64.0);
        det(u, p - p0).abs() <= 1e-12 * diag
    })
}

pub(super) fn line_arc(curve: &impl ParamCurve, t0: f64, t1: f64) -> Result<SplineArc, GeomError> {
    let p0 = curve.eval(t0);
    let p2 = curve.eval(t1);
    let c = p2 - p0;
    let u = c.normalize_or_zero();
    if u == DVec2::ZERO {
        return Err(GeomError::Degenerate("closed straight piece".into()));
    }
    // Largest distance of the piece from the segment (it is straight to rounding).
    let n = u.perp();
    let h = (0..=64)
        .map(|i| det(u, curve.eval(t0 + (t1 - t0) * i as f64 / 64.0) - p0).abs())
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

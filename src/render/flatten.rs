//! Curves to polylines for the stroke renderer, to a tolerance in document units. For a view at
//! `scale` physical pixels per unit, pass `doc_tolerance(0.1, scale)` to stay within 0.1 px.
//!
//! Error bound used (linear interpolation of a C² curve on [t₀, t₁], h = t₁ − t₀):
//! `|f(t) − ℓ(t)| ≤ h²/8 · max |f''|`, where ℓ is the chord parametrised linearly; the
//! chord's distance from the curve is at most that. `max |f''|` is estimated from f'' at the
//! ends and the middle, and the middle point's distance from the chord is also checked, so an
//! interval is accepted when both are ≤ the tolerance.

use glam::DVec2;

use crate::geom::{GeomError, Invalid, NonFinite, ParamCurve};

/// Deepest bisection of one interval (2⁻⁴⁰ of it).
const MAX_DEPTH: u32 = 40;
/// Largest number of points one call returns; past it intervals are no longer split.
pub const MAX_POINTS: usize = 1 << 22;

/// The tolerance in document units that corresponds to `px` physical pixels at `scale` physical
/// pixels per unit. Non-positive or non-finite input gives +∞ (then anything is accepted, so
/// callers should check the camera first).
pub fn doc_tolerance(px: f64, scale: f64) -> f64 {
    let t = px / scale;
    if t.is_finite() && t > 0.0 {
        t
    } else {
        f64::INFINITY
    }
}

fn check_args(t0: f64, t1: f64, tol: f64) -> Result<(), GeomError> {
    if !(t0.is_finite() && t1.is_finite()) {
        return Err(NonFinite::Domain { a: t0, b: t1 }.into());
    }
    if t1 <= t0 {
        return Err(Invalid::EmptyDomain { a: t0, b: t1 }.into());
    }
    if tol.is_nan() || tol <= 0.0 {
        return Err(Invalid::Tolerance {
            name: "flattening tolerance",
            allowed: "> 0",
            value: tol,
        }
        .into());
    }
    Ok(())
}

/// Distance from `p` to the segment `[a, b]`.
pub fn dist_to_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let l2 = ab.length_squared();
    let t = if l2 > 0.0 {
        ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + t * ab)).length()
}

/// Flattens a [`ParamCurve`] over its domain to a polyline whose chords stay within `tol`
/// (document units) of the curve, splitting at the curve's `breaks` so corners are kept.
///
/// Degenerate input: `tol ≤ 0` or NaN → `GeomError::Invalid`; an evaluation that is not finite
/// → `GeomError::NonFinite` (no NaN reaches the renderer). A constant curve gives its point
/// repeated at the interval ends.
pub fn flatten_curve<C: ParamCurve + ?Sized>(curve: &C, tol: f64) -> Result<Vec<DVec2>, GeomError> {
    let (a, b) = curve.domain();
    check_args(a, b, tol)?;
    let mut knots = vec![a];
    knots.extend(curve.breaks().into_iter().filter(|t| *t > a && *t < b));
    knots.push(b);
    let eval = |t: f64| -> Result<(DVec2, DVec2), GeomError> {
        let d = curve.derivs(t, 2);
        if d[0].is_finite() && d[2].is_finite() {
            Ok((d[0], d[2]))
        } else {
            Err(NonFinite::CurveAt { t }.into())
        }
    };
    let mut out = vec![eval(a)?.0];
    for w in knots.windows(2) {
        let n0 = 8;
        for k in 0..n0 {
            let s0 = w[0] + (w[1] - w[0]) * (k as f64) / (n0 as f64);
            let s1 = if k + 1 == n0 {
                w[1]
            } else {
                w[0] + (w[1] - w[0]) * ((k + 1) as f64) / (n0 as f64)
            };
            let e0 = eval(s0)?;
            let e1 = eval(s1)?;
            subdivide_derivs(&eval, (s0, e0), (s1, e1), tol, 0, &mut out)?;
        }
    }
    Ok(out)
}

type Sample = (f64, (DVec2, DVec2));

fn subdivide_derivs(
    eval: &dyn Fn(f64) -> Result<(DVec2, DVec2), GeomError>,
    (t0, (p0, a0)): Sample,
    (t1, (p1, a1)): Sample,
    tol: f64,
    depth: u32,
    out: &mut Vec<DVec2>,
) -> Result<(), GeomError> {
    let tm = 0.5 * (t0 + t1);
    let (pm, am) = eval(tm)?;
    let h = t1 - t0;
    let m = a0.length().max(a1.length()).max(am.length());
    let bound = h * h / 8.0 * m;
    let mid_err = dist_to_segment(pm, p0, p1);
    if (bound <= tol && mid_err <= tol) || depth >= MAX_DEPTH || out.len() >= MAX_POINTS {
        out.push(p1);
        return Ok(());
    }
    subdivide_derivs(eval, (t0, (p0, a0)), (tm, (pm, am)), tol, depth + 1, out)?;
    subdivide_derivs(eval, (tm, (pm, am)), (t1, (p1, a1)), tol, depth + 1, out)
}

/// Flattens a curve given only as a closure `t ↦ f(t)` on `[t0, t1]` (no derivatives): 16
/// uniform pieces to start, then bisection until the points at ¼, ½ and ¾ of each interval lie
/// within `tol` of its chord. Without derivatives this is a sampled check, not a bound: features
/// narrower than 1/64 of the domain between samples can be missed.
///
/// Degenerate input as for [`flatten_curve`].
pub fn flatten_fn(
    f: impl Fn(f64) -> DVec2,
    t0: f64,
    t1: f64,
    tol: f64,
) -> Result<Vec<DVec2>, GeomError> {
    check_args(t0, t1, tol)?;
    let eval = |t: f64| -> Result<DVec2, GeomError> {
        let p = f(t);
        if p.is_finite() {
            Ok(p)
        } else {
            Err(NonFinite::CurveAt { t }.into())
        }
    };
    let mut out = vec![eval(t0)?];
    let n0 = 16;
    for k in 0..n0 {
        let s0 = t0 + (t1 - t0) * (k as f64) / (n0 as f64);
        let s1 = if k + 1 == n0 {
            t1
        } else {
            t0 + (t1 - t0) * ((k + 1) as f64) / (n0 as f64)
        };
        let (p0, p1) = (eval(s0)?, eval(s1)?);
        subdivide_points(&eval, (s0, p0), (s1, p1), tol, 0, &mut out)?;
    }
    Ok(out)
}

fn subdivide_points(
    eval: &dyn Fn(f64) -> Result<DVec2, GeomError>,
    (t0, p0): (f64, DVec2),
    (t1, p1): (f64, DVec2),
    tol: f64,
    depth: u32,
    out: &mut Vec<DVec2>,
) -> Result<(), GeomError> {
    let h = t1 - t0;
    let pm = eval(t0 + 0.5 * h)?;
    let q1 = eval(t0 + 0.25 * h)?;
    let q3 = eval(t0 + 0.75 * h)?;
    let err = dist_to_segment(pm, p0, p1)
        .max(dist_to_segment(q1, p0, p1))
        .max(dist_to_segment(q3, p0, p1));
    if err <= tol || depth >= MAX_DEPTH || out.len() >= MAX_POINTS {
        out.push(p1);
        return Ok(());
    }
    let tm = t0 + 0.5 * h;
    subdivide_points(eval, (t0, p0), (tm, pm), tol, depth + 1, out)?;
    subdivide_points(eval, (tm, pm), (t1, p1), tol, depth + 1, out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::MAX_DERIV;
    use crate::geom::curve::FnCurve;

    /// A circle of radius r as a ParamCurve with exact derivatives.
    fn circle(r: f64) -> FnCurve<impl Fn(f64, usize) -> [DVec2; MAX_DERIV + 1]> {
        FnCurve {
            domain: (0.0, std::f64::consts::TAU),
            f: move |t: f64, _order: usize| {
                let mut d = [DVec2::ZERO; MAX_DERIV + 1];
                // d^k/dt^k (cos t, sin t) = (cos(t + kπ/2), sin(t + kπ/2))
                for (k, dk) in d.iter_mut().enumerate() {
                    let s = t + k as f64 * std::f64::consts::FRAC_PI_2;
                    *dk = r * DVec2::new(s.cos(), s.sin());
                }
                d
            },
        }
    }

    /// Largest distance between a chord and a circle of radius r centred at 0 (the sagitta
    /// r − √(r² − c²/4) of each chord), and the smallest radius of the vertices.
    fn max_sagitta(pts: &[DVec2], r: f64) -> f64 {
        pts.windows(2)
            .map(|w| {
                let c = (w[1] - w[0]).length();
                r - (r * r - c * c / 4.0).max(0.0).sqrt()
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn circle_is_within_tolerance_with_few_points() {
        for &(r, tol) in &[(1.0, 1e-3), (1.0, 1e-6), (250.0, 0.1), (1e-3, 1e-7)] {
            let pts = flatten_curve(&circle(r), tol).expect("flatten");
            for p in &pts {
                assert!(
                    (p.length() - r).abs() < 1e-12 * r.max(1.0),
                    "vertex off the circle"
                );
            }
            let err = max_sagitta(&pts, r);
            assert!(err <= tol, "r {r} tol {tol}: error {err}");
            // The fewest chords of sagitta ≤ tol: π / acos(1 − tol/r); bisection may use up to 2×.
            let best = std::f64::consts::PI / (1.0 - tol / r).acos();
            let n = (pts.len() - 1) as f64;
            assert!(
                n >= best * 0.999 && n <= 2.2 * best + 16.0,
                "r {r} tol {tol}: {n} chords, optimum {best}"
            );
        }
    }

    #[test]
    fn closure_flattening_meets_the_tolerance_on_a_parabola() {
        // y = x² on [−1, 1]: the chord of [a, b] has its largest deviation (b − a)²/4 at the middle.
        let tol = 1e-4;
        let pts = flatten_fn(|t| DVec2::new(t, t * t), -1.0, 1.0, tol).expect("flatten");
        for w in pts.windows(2) {
            let h = w[1].x - w[0].x;
            assert!(
                h * h / 4.0 <= tol * 1.000001,
                "chord [{}, {}] deviates {}",
                w[0].x,
                w[1].x,
                h * h / 4.0
            );
        }
        assert_eq!(pts.first(), Some(&DVec2::new(-1.0, 1.0)));
        assert_eq!(pts.last(), Some(&DVec2::new(1.0, 1.0)));
    }

    #[test]
    fn bad_input_is_an_error_not_a_nan() {
        assert!(matches!(
            flatten_fn(|t| DVec2::new(t, 0.0), 0.0, 1.0, 0.0),
            Err(GeomError::Invalid(_))
        ));
        assert!(matches!(
            flatten_fn(|t| DVec2::new(t, 0.0), 1.0, 0.0, 0.1),
            Err(GeomError::Invalid(_))
        ));
        assert!(matches!(
            flatten_fn(|t| DVec2::new(t, 0.0), 0.0, f64::NAN, 0.1),
            Err(GeomError::NonFinite(_))
        ));
        assert!(matches!(
            flatten_fn(|t| DVec2::new(1.0 / (t - 0.5), 0.0), 0.0, 1.0, 0.1),
            Err(GeomError::NonFinite(_))
        ));
        assert!(matches!(
            flatten_curve(&circle(1.0), f64::NAN),
            Err(GeomError::Invalid(_))
        ));
        assert_eq!(doc_tolerance(0.1, 0.0), f64::INFINITY);
        assert_eq!(doc_tolerance(0.1, 1000.0), 1e-4);
    }
}

//! Curves to polylines for the stroke renderer, to a tolerance in document units. For a view at
//! `scale` physical pixels per unit, pass `doc_tolerance(0.1, scale)` to stay within 0.1 px.
//!
//! Error bound used (linear interpolation of a C² curve on [t₀, t₁], h = t₁ − t₀):
//! `|f(t) − ℓ(t)| ≤ h²/8 · max |f''|`, where ℓ is the chord parametrised linearly; the
//! chord's distance from the curve is at most that. `max |f''|` is estimated from f'' at the
//! ends and the middle, and the middle point's distance from the chord is also checked, so an
//! interval is accepted when both are ≤ the tolerance.

use glam::DVec2;

use super::clip::Region;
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

/// Distance from `p` to the segment `[a, b]` ([`crate::geom::curve::segment_distance`]).
pub use crate::geom::curve::segment_distance as dist_to_segment;

/// Flattens a [`ParamCurve`] over its domain to a polyline whose chords stay within `tol`
/// (document units) of the curve, splitting at the curve's `breaks` so corners are kept.
///
/// Degenerate input: `tol ≤ 0` or NaN → `GeomError::Invalid`; an evaluation that is not finite
/// → `GeomError::NonFinite` (no NaN reaches the renderer). A constant curve gives its point
/// repeated at the interval ends.
pub fn flatten_curve<C: ParamCurve + ?Sized>(curve: &C, tol: f64) -> Result<Vec<DVec2>, GeomError> {
    Ok(flatten_samples(curve, tol, MAX_POINTS)?
        .into_iter()
        .map(|(_, p)| p)
        .collect())
}

/// Why [`flatten_samples`] gave no polyline.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlattenError {
    /// The domain or the tolerance is unusable.
    #[error(transparent)]
    Input(#[from] GeomError),
    /// The curve or its second derivative is not finite at `t` (a pole, a square root of a
    /// negative number…).
    #[error("non-finite input: curve at t = {t}")]
    NotFinite {
        /// The parameter.
        t: f64,
    },
}

impl From<FlattenError> for GeomError {
    fn from(e: FlattenError) -> Self {
        match e {
            FlattenError::Input(g) => g,
            FlattenError::NotFinite { t } => NonFinite::CurveAt { t }.into(),
        }
    }
}

/// [`flatten_curve`] with each vertex's parameter, and at most about `max_points` vertices
/// (past that, intervals are no longer split: the chords are longer than `tol`).
pub fn flatten_samples<C: ParamCurve + ?Sized>(
    curve: &C,
    tol: f64,
    max_points: usize,
) -> Result<Vec<(f64, DVec2)>, FlattenError> {
    let (a, b) = curve.domain();
    check_args(a, b, tol)?;
    let mut knots = vec![a];
    knots.extend(curve.breaks().into_iter().filter(|t| *t > a && *t < b));
    knots.push(b);
    let eval = |t: f64| -> Result<(DVec2, DVec2), FlattenError> {
        let d = curve.derivs(t, 2);
        if d[0].is_finite() && d[2].is_finite() {
            Ok((d[0], d[2]))
        } else {
            Err(FlattenError::NotFinite { t })
        }
    };
    let mut out = vec![(a, eval(a)?.0)];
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
            subdivide_derivs(&eval, (s0, e0), (s1, e1), tol, 0, max_points, &mut out)?;
        }
    }
    Ok(out)
}

type Sample = (f64, (DVec2, DVec2));

/// Bisects [t0, t1] until the chord is within `tol` (or `out` holds `max_points`), pushing each
/// accepted interval's end.
fn subdivide_derivs(
    eval: &dyn Fn(f64) -> Result<(DVec2, DVec2), FlattenError>,
    (t0, (p0, a0)): Sample,
    (t1, (p1, a1)): Sample,
    tol: f64,
    depth: u32,
    max_points: usize,
    out: &mut Vec<(f64, DVec2)>,
) -> Result<(), FlattenError> {
    let tm = 0.5 * (t0 + t1);
    let (pm, am) = eval(tm)?;
    let h = t1 - t0;
    let m = a0.length().max(a1.length()).max(am.length());
    let bound = h * h / 8.0 * m;
    let mid_err = dist_to_segment(pm, p0, p1);
    if (bound <= tol && mid_err <= tol) || depth >= MAX_DEPTH || out.len() >= max_points {
        out.push((t1, p1));
        return Ok(());
    }
    let (l, r) = ((t0, (p0, a0)), (tm, (pm, am)));
    subdivide_derivs(eval, l, r, tol, depth + 1, max_points, out)?;
    subdivide_derivs(eval, r, (t1, (p1, a1)), tol, depth + 1, max_points, out)
}

/// The part of a curve near the view, flattened to a fine tolerance.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ViewFlattening {
    /// Vertices; a NaN point separates runs (the renderer splits strokes there).
    pub points: Vec<DVec2>,
    /// The vertex budget forced a coarser tolerance than the one asked for.
    pub simplified: bool,
    /// The tolerance used (document units).
    pub tolerance: f64,
}

/// Flattens the part of `curve` that lies in `region` to `tol`, starting from a coarse
/// flattening of the whole curve ([`flatten_samples`] at `coarse_tol`, the vertices' parameters
/// included): a coarse interval whose chord, grown by four times the coarse tolerance, misses
/// the region is skipped (a separator is written instead); the others are bisected to `tol`,
/// skipping every sub-interval whose chord grown by twice its own error bound misses the region.
/// So the cost follows what is visible, not the zoom: at 10¹² px/unit a curve costs a few
/// hundred vertices.
///
/// At most `max_points` vertices: when the region's part needs more, the tolerance is raised
/// (×4 per try) until it fits, and [`ViewFlattening::simplified`] says so. `tol ≥ coarse_tol`
/// returns the coarse vertices. Evaluations that are not finite end a run (no NaN vertex is
/// ever written as a vertex).
pub fn flatten_visible<C: ParamCurve + ?Sized>(
    curve: &C,
    coarse: &[(f64, DVec2)],
    coarse_tol: f64,
    tol: f64,
    region: &Region,
    max_points: usize,
) -> ViewFlattening {
    let whole = |tolerance: f64, simplified: bool| ViewFlattening {
        points: coarse.iter().map(|s| s.1).collect(),
        simplified,
        tolerance,
    };
    if !(tol.is_finite() && tol > 0.0) || tol >= coarse_tol || !region.is_valid() {
        return whole(coarse_tol, false);
    }
    let eval = |t: f64| -> Result<(DVec2, DVec2), GeomError> {
        let d = curve.derivs(t, 2);
        if d[0].is_finite() && d[2].is_finite() {
            Ok((d[0], d[2]))
        } else {
            Err(NonFinite::CurveAt { t }.into())
        }
    };
    let mut tol_k = tol;
    for attempt in 0..8 {
        if tol_k >= coarse_tol {
            break;
        }
        let mut runs = Runs::default();
        let mut over = false;
        let grow = 4.0 * coarse_tol;
        for w in coarse.windows(2) {
            let ((t0, p0), (t1, p1)) = (w[0], w[1]);
            if t1.partial_cmp(&t0) != Some(std::cmp::Ordering::Greater) {
                continue;
            }
            let lo = p0.min(p1) - DVec2::splat(grow);
            let hi = p0.max(p1) + DVec2::splat(grow);
            if !region.intersects_box(lo, hi) {
                runs.gap();
                continue;
            }
            let (Ok(e0), Ok(e1)) = (eval(t0), eval(t1)) else {
                runs.gap();
                continue;
            };
            if refine_visible(
                &eval,
                (t0, e0),
                (t1, e1),
                tol_k,
                region,
                0,
                &mut runs,
                max_points,
            )
            .is_err()
            {
                runs.gap();
            }
            if runs.pts.len() > max_points {
                over = true;
                break;
            }
        }
        if !over {
            return ViewFlattening {
                points: runs.pts,
                simplified: attempt > 0,
                tolerance: tol_k,
            };
        }
        tol_k *= 4.0;
    }
    whole(coarse_tol, true)
}

/// Vertices with NaN separators between runs.
#[derive(Default)]
struct Runs {
    pts: Vec<DVec2>,
    open: bool,
}

impl Runs {
    fn start(&mut self, p: DVec2) {
        if !self.open {
            if !self.pts.is_empty() {
                self.pts.push(DVec2::NAN);
            }
            self.pts.push(p);
            self.open = true;
        }
    }
    fn push(&mut self, p: DVec2) {
        self.pts.push(p);
    }
    fn gap(&mut self) {
        self.open = false;
    }
}

fn refine_visible(
    eval: &dyn Fn(f64) -> Result<(DVec2, DVec2), GeomError>,
    (t0, (p0, a0)): Sample,
    (t1, (p1, a1)): Sample,
    tol: f64,
    region: &Region,
    depth: u32,
    out: &mut Runs,
    max_points: usize,
) -> Result<(), GeomError> {
    let tm = 0.5 * (t0 + t1);
    let (pm, am) = eval(tm)?;
    let h = t1 - t0;
    let m = a0.length().max(a1.length()).max(am.length());
    let bound = h * h / 8.0 * m;
    let mid_err = dist_to_segment(pm, p0, p1);
    let grow = DVec2::splat(2.0 * bound.max(mid_err) + tol);
    if !region.intersects_box(p0.min(p1).min(pm) - grow, p0.max(p1).max(pm) + grow) {
        out.gap();
        return Ok(());
    }
    if (bound <= tol && mid_err <= tol) || depth >= MAX_DEPTH || out.pts.len() > max_points {
        out.start(p0);
        out.push(p1);
        return Ok(());
    }
    refine_visible(
        eval,
        (t0, (p0, a0)),
        (tm, (pm, am)),
        tol,
        region,
        depth + 1,
        out,
        max_points,
    )?;
    refine_visible(
        eval,
        (tm, (pm, am)),
        (t1, (p1, a1)),
        tol,
        region,
        depth + 1,
        out,
        max_points,
    )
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

    /// Distance from `p` to the runs of a polyline with NaN separators.
    fn dist_to_runs(p: DVec2, pts: &[DVec2]) -> f64 {
        pts.windows(2)
            .filter(|w| w[0].is_finite() && w[1].is_finite())
            .map(|w| dist_to_segment(p, w[0], w[1]))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn the_visible_part_is_flattened_finely_and_the_rest_skipped() {
        let r = 100.0;
        let c = circle(r);
        let coarse_tol = 1e-2;
        let coarse = flatten_samples(&c, coarse_tol, MAX_POINTS).expect("coarse");
        // A view 1e-6 wide around the point at angle 1 (a zoom of ~1e9 px/unit), 1e-10 tolerance.
        let at = r * DVec2::new(1f64.cos(), 1f64.sin());
        for (size, tol) in [(1e-6, 1e-10), (1e-3, 1e-7), (30.0, 1e-3)] {
            let region = Region::around(at, DVec2::splat(size));
            let v = flatten_visible(&c, &coarse, coarse_tol, tol, &region, 100_000);
            assert!(!v.simplified && v.tolerance == tol);
            // Every point of the circle inside the region is within tol of the drawing.
            let mut checked = 0;
            for k in 0..=20_000 {
                let t = 1.0 + (k as f64 / 10_000.0 - 1.0) * size / r;
                let p = r * DVec2::new(t.cos(), t.sin());
                if region.contains(p) {
                    checked += 1;
                    let d = dist_to_runs(p, &v.points);
                    assert!(d <= tol * 1.01, "size {size}: {p} is {d} from the drawing");
                }
            }
            assert!(checked > 1000);
            // Only what is near the region: far fewer points than the whole circle at tol.
            let whole = std::f64::consts::PI / (1.0 - tol / r).acos();
            assert!(
                (v.points.len() as f64) < 0.05 * whole + 200.0,
                "size {size}: {} points, the whole circle needs {whole}",
                v.points.len()
            );
        }
        // A region the circle misses: nothing drawn.
        let away = Region::around(DVec2::ZERO, DVec2::splat(10.0));
        let v = flatten_visible(&c, &coarse, coarse_tol, 1e-9, &away, 100_000);
        assert!(
            v.points.iter().all(|p| !p.is_finite()),
            "{}",
            v.points.len()
        );
        // A budget too small for the tolerance: coarser, and said so.
        let region = Region::around(at, DVec2::splat(50.0));
        let v = flatten_visible(&c, &coarse, coarse_tol, 1e-9, &region, 500);
        assert!(v.simplified && v.tolerance > 1e-9 && v.points.len() <= 600);
        // Coarse enough already: the coarse vertices.
        let v = flatten_visible(&c, &coarse, coarse_tol, 0.1, &region, 500);
        assert_eq!(v.points.len(), coarse.len());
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

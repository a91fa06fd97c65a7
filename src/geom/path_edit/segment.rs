//! Edits of one segment: a node inserted at a parameter (exact de Casteljau subdivision), a
//! line turned into a curve and back, and the parameter of the curve point nearest to a click.

use glam::DVec2;

use super::{EditError, rebuild};
use crate::geom::bezier::Bezier;
use crate::geom::curve::ParamCurve;
use crate::geom::path::Path;

/// Inserts a node at path parameter t (segment i = ⌊t⌋ split at u = t − i by de Casteljau, so
/// the shape is unchanged to rounding: the two halves are exactly the segment restricted to
/// [0, u] and [u, 1]). Returns the new path and the new node's number (i + 1). Errors: t not
/// strictly inside a segment (at a node or outside the domain, or NaN).
pub fn insert_node(path: &Path, t: f64) -> Result<(Path, usize), EditError> {
    let n = path.len();
    let i = t.floor();
    let u = t - i;
    if !(t > 0.0 && t < n as f64 && u > 0.0) {
        return Err(EditError::NotInsideSegment { t, segments: n });
    }
    let i = i as usize;
    let (left, right) = path.segments()[i].subdivide(u);
    let mut segs: Vec<Bezier> = path.segments().to_vec();
    segs[i] = right;
    segs.insert(i, left);
    Ok((rebuild(segs, path.is_closed())?, i + 1))
}

/// Errors unless `segment` is a segment of the path.
fn check_segment(path: &Path, segment: usize) -> Result<(), EditError> {
    if segment < path.len() {
        Ok(())
    } else {
        Err(EditError::NoSegment {
            segment,
            segments: path.len(),
        })
    }
}

/// The path with segment `segment` replaced by a cubic of the same shape: a line p0 → p1 gets
/// the handles p0 + (p1 − p0)/3 and p0 + 2(p1 − p0)/3 (the same points with the same linear
/// parametrisation, so dragging a handle then bends it), a quadratic is degree-elevated
/// (exact). A cubic is returned unchanged.
pub fn line_to_curve(path: &Path, segment: usize) -> Result<Path, EditError> {
    check_segment(path, segment)?;
    let mut segs: Vec<Bezier> = path.segments().to_vec();
    let s = &segs[segment];
    segs[segment] = match s.degree() {
        1 | 2 => {
            let mut e = s.elevate();
            while e.degree() < 3 {
                e = e.elevate();
            }
            e
        }
        _ => s.clone(),
    };
    rebuild(segs, path.is_closed())
}

/// The path with segment `segment` replaced by the straight line between its end points (its
/// handles dropped).
pub fn curve_to_line(path: &Path, segment: usize) -> Result<Path, EditError> {
    check_segment(path, segment)?;
    let mut segs: Vec<Bezier> = path.segments().to_vec();
    let p = segs[segment].points();
    segs[segment] = Bezier::new(vec![p[0], p[p.len() - 1]])?;
    rebuild(segs, path.is_closed())
}

/// Samples per smooth piece (between breaks) of the coarse search of [`nearest_parameter`].
const NEAREST_SAMPLES: usize = 64;

/// The parameter t of the curve point nearest to `p`, and its distance: on each smooth piece
/// (between breaks) every local minimum of the distance at [`NEAREST_SAMPLES`] + 1 samples,
/// refined inside its two neighbouring steps (so a refinement can only improve the distance);
/// the best wins. `None` when the curve does not evaluate to finite points
/// or `p` is not finite.
pub fn nearest_parameter(curve: &impl ParamCurve, p: DVec2) -> Option<(f64, f64)> {
    if !p.is_finite() {
        return None;
    }
    let (a, b) = curve.domain();
    let mut knots = vec![a];
    knots.extend(curve.breaks());
    knots.push(b);
    knots
        .windows(2)
        .filter_map(|w| nearest_on_piece(curve, p, w[0], w[1]))
        .min_by(|x, y| x.1.total_cmp(&y.1))
}

/// [`nearest_parameter`] on the piece [t0, t1], by branch and bound over the sample
/// intervals: on an interval whose end points are at distances d_k, d_{k+1} and a chord c_k
/// apart, no point is nearer than min(d_k, d_{k+1}) − [`ARC_OVER_CHORD`] · c_k / 2 (the arc
/// between two samples is taken at most that much longer than its chord); intervals are
/// refined in order of that bound until none can beat the best point found. A curve that
/// folds back within one sample step (a tight turn) is therefore still searched where the
/// sampled distances have no local minimum.
fn nearest_on_piece(curve: &impl ParamCurve, p: DVec2, t0: f64, t1: f64) -> Option<(f64, f64)> {
    let h = (t1 - t0) / NEAREST_SAMPLES as f64;
    let ts: Vec<f64> = (0..=NEAREST_SAMPLES)
        .map(|k| {
            if k == NEAREST_SAMPLES {
                t1
            } else {
                t0 + h * k as f64
            }
        })
        .collect();
    let pts: Vec<DVec2> = ts.iter().map(|&t| curve.eval(t)).collect();
    if pts.iter().any(|q| !q.is_finite()) {
        return None;
    }
    let ds: Vec<f64> = pts.iter().map(|q| (*q - p).length()).collect();
    let (mut best_t, mut best_d) = ts
        .iter()
        .zip(&ds)
        .map(|(t, d)| (*t, *d))
        .min_by(|a, b| a.1.total_cmp(&b.1))?;
    let mut bounds: Vec<(f64, usize)> = (0..NEAREST_SAMPLES)
        .map(|k| {
            let chord = (pts[k + 1] - pts[k]).length();
            (ds[k].min(ds[k + 1]) - 0.5 * ARC_OVER_CHORD * chord, k)
        })
        .collect();
    bounds.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (bound, k) in bounds {
        if bound >= best_d {
            break;
        }
        let (t, d) = refine_foot(curve, p, ts[k], ds[k], ts[k], ts[k + 1]);
        if d < best_d {
            (best_t, best_d) = (t, d);
        }
    }
    Some((best_t, best_d))
}

/// How much longer than its chord the arc between two samples of [`nearest_on_piece`] is
/// taken to be at most (1 for a straight piece; a 90° turn within one step gives about 1.1).
const ARC_OVER_CHORD: f64 = 1.5;

/// The nearest point to p on [lo, hi] (the sample t at distance `dist` being one candidate):
/// golden section on |f(s) − p|² (robust where Newton's step overshoots, at a tight turn where
/// |f'| is small), then Newton steps on (f(s) − p)·f'(s) = 0 from there, whose end point is
/// taken when it is as near to rounding (the distance is flat at the foot, so only Newton
/// resolves the foot's parameter).
fn refine_foot(
    curve: &impl ParamCurve,
    p: DVec2,
    t: f64,
    dist: f64,
    lo: f64,
    hi: f64,
) -> (f64, f64) {
    let at = |s: f64| (curve.eval(s) - p).length();
    let (g, _, _) = crate::geom::numeric::golden_section(
        |s| (curve.eval(s) - p).length_squared(),
        lo,
        hi,
        1e-12 * (hi - lo),
    );
    let (mut best_t, mut best_d) = if at(g) < dist { (g, at(g)) } else { (t, dist) };
    let mut s = g;
    for _ in 0..8 {
        let d = curve.derivs(s, 2);
        let r = d[0] - p;
        let hess = d[1].dot(d[1]) + r.dot(d[2]);
        if hess.is_nan() || hess <= 0.0 {
            return (best_t, best_d);
        }
        let next = (s - r.dot(d[1]) / hess).clamp(lo, hi);
        if next == s {
            break;
        }
        s = next;
    }
    let dn = at(s);
    if dn <= best_d * (1.0 + 1e-12) + f64::MIN_POSITIVE {
        (best_t, best_d) = (s, dn.min(best_d));
    }
    (best_t, best_d)
}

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
/// (between breaks) the best of [`NEAREST_SAMPLES`] + 1 samples, refined by Newton steps on
/// (f(t) − p)·f'(t) = 0 kept inside that sample's bracket (so a refinement can only improve
/// the distance); the best piece wins. `None` when the curve does not evaluate to finite points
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

/// [`nearest_parameter`] on the piece [t0, t1].
fn nearest_on_piece(curve: &impl ParamCurve, p: DVec2, t0: f64, t1: f64) -> Option<(f64, f64)> {
    let h = (t1 - t0) / NEAREST_SAMPLES as f64;
    let mut best: Option<(f64, f64)> = None; // (distance, t)
    for k in 0..=NEAREST_SAMPLES {
        let t = if k == NEAREST_SAMPLES {
            t1
        } else {
            t0 + h * k as f64
        };
        let d = (curve.eval(t) - p).length();
        if d.is_finite() && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, t));
        }
    }
    let (mut dist, mut t) = best?;
    let (lo, hi) = ((t - h).max(t0), (t + h).min(t1));
    let mut s = t;
    for _ in 0..20 {
        let d = curve.derivs(s, 2);
        let r = d[0] - p;
        let g = r.dot(d[1]);
        let hess = d[1].dot(d[1]) + r.dot(d[2]);
        if hess.is_nan() || hess <= 0.0 {
            break;
        }
        let next = (s - g / hess).clamp(lo, hi);
        if next == s {
            break;
        }
        s = next;
        let dn = (curve.eval(s) - p).length();
        if dn < dist {
            (dist, t) = (dn, s);
        }
    }
    Some((t, dist))
}

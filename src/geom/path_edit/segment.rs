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
    let pieces = curve.bernstein_pieces();
    knots
        .windows(2)
        .filter_map(|w| nearest_on_piece(curve, pieces.as_deref(), p, w[0], w[1]))
        .min_by(|x, y| x.1.total_cmp(&y.1))
}

/// An interval [a, b] with the distances at its ends and its lower bound, ordered so that a
/// max-heap pops the lowest bound first.
#[derive(Debug, Clone, Copy)]
struct Interval {
    bound: f64,
    a: f64,
    b: f64,
    da: f64,
    db: f64,
}

impl PartialEq for Interval {
    fn eq(&self, o: &Self) -> bool {
        self.bound.total_cmp(&o.bound).is_eq()
    }
}
impl Eq for Interval {}
impl PartialOrd for Interval {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Interval {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        o.bound.total_cmp(&self.bound)
    }
}

/// [`nearest_parameter`] on the piece [t0, t1], by branch and bound over parameter intervals:
/// with M a bound on the speed |f'| over the piece ([`speed_bound`]), every point of the arc
/// over [a, b] is within (b − a) M / 2 along the curve of an end, so none is nearer to p than
/// min(d_a, d_b) − (b − a) M / 2. Intervals whose bound cannot beat the best point found are
/// dropped, the others halved, down to a width where [`refine_foot`] finishes. A curve that
/// folds back between two samples (a tight turn) is searched there too.
fn nearest_on_piece(
    curve: &impl ParamCurve,
    pieces: Option<&[(Bezier, f64, f64)]>,
    p: DVec2,
    t0: f64,
    t1: f64,
) -> Option<(f64, f64)> {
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
    let ds: Vec<f64> = ts.iter().map(|&t| (curve.eval(t) - p).length()).collect();
    if ds.iter().any(|d| !d.is_finite()) {
        return None;
    }
    let k_best = (0..ds.len()).min_by(|&i, &j| ds[i].total_cmp(&ds[j]))?;
    let (mut best_t, mut best_d) = (ts[k_best], ds[k_best]);
    // The intervals beside the nearest sample first: usually the answer, so that the search
    // below only has to confirm it.
    for k in [k_best.saturating_sub(1), k_best] {
        if k < NEAREST_SAMPLES {
            let (t, d) = refine_foot(curve, p, ts[k], ds[k], ts[k], ts[k + 1]);
            if d < best_d {
                (best_t, best_d) = (t, d);
            }
        }
    }
    let speed = SpeedBound::new(pieces, t0, t1);
    // A distance this small is zero to rounding: nothing can be nearer in a meaningful way.
    let zero = 1e-13 * (p.length() + speed.over(curve, t0, t1) * (t1 - t0));
    if best_d <= zero {
        return Some((best_t, best_d));
    }
    let interval = |a: f64, b: f64, da: f64, db: f64| Interval {
        bound: da.min(db) - 0.5 * (b - a) * speed.over(curve, a, b),
        a,
        b,
        da,
        db,
    };
    let mut heap: std::collections::BinaryHeap<Interval> = (0..NEAREST_SAMPLES)
        .map(|k| interval(ts[k], ts[k + 1], ds[k], ds[k + 1]))
        .collect();
    let leaf = h / LEAF_DIVISOR;
    let mut budget = MAX_INTERVALS;
    while let Some(iv) = heap.pop() {
        if iv.bound >= best_d || best_d <= zero {
            break; // the lowest bound left cannot win
        }
        budget = budget.saturating_sub(1);
        if iv.b - iv.a <= leaf || budget == 0 {
            let (t, d) = refine_foot(curve, p, iv.a, iv.da, iv.a, iv.b);
            if d < best_d {
                (best_t, best_d) = (t, d);
            }
            continue;
        }
        let m = 0.5 * (iv.a + iv.b);
        let dm = (curve.eval(m) - p).length();
        if dm < best_d {
            (best_t, best_d) = (m, dm);
        }
        heap.push(interval(iv.a, m, iv.da, dm));
        heap.push(interval(m, iv.b, dm, iv.db));
    }
    Some((best_t, best_d))
}

/// Intervals of [`nearest_on_piece`] are refined directly below the sample step divided by this.
const LEAF_DIVISOR: f64 = 4.0;

/// Most intervals one [`nearest_on_piece`] search splits before refining what is left directly.
const MAX_INTERVALS: usize = 4096;

/// Bounds on the speed |f'| over sub-intervals of one smooth piece [t0, t1].
struct SpeedBound {
    /// The hodograph of the polynomial piece covering [t0, t1] and that piece's span (a, b) in
    /// the curve's parameter, where the curve has Bernstein pieces.
    hodograph: Option<(Bezier, f64, f64)>,
}

impl SpeedBound {
    fn new(pieces: Option<&[(Bezier, f64, f64)]>, t0: f64, t1: f64) -> Self {
        let hodograph = pieces.and_then(|ps| {
            ps.iter()
                .find(|(_, a, b)| *a <= t0 && *b >= t1 && b > a)
                .and_then(|(bz, a, b)| {
                    let h = Bezier::new(bz.hodograph_points()).ok()?;
                    Some((h, *a, *b))
                })
        });
        Self { hodograph }
    }

    /// A bound on |f'| over [a, b]: for a polynomial piece the largest control point of its
    /// hodograph restricted to [a, b] (the convex hull property; exact up to rounding),
    /// otherwise twice the largest of |f'| at a, (a + b)/2 and b (a safety factor, not a proof).
    fn over(&self, curve: &impl ParamCurve, a: f64, b: f64) -> f64 {
        if let Some((h, pa, pb)) = &self.hodograph {
            let w = pb - pa;
            let part = h.segment((a - pa) / w, (b - pa) / w);
            let m = part.points().iter().map(|v| v.length()).fold(0.0, f64::max);
            if m.is_finite() {
                return m / w;
            }
        }
        2.0 * [a, 0.5 * (a + b), b]
            .iter()
            .map(|&t| curve.deriv(t).length())
            .fold(0.0, f64::max)
    }
}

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
        1e-9 * (hi - lo),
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

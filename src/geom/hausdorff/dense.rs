//! The direct two-sided Hausdorff distance (the reference of the tests and the fallback where the
//! normal method of [`super`] does not apply): both curves sampled, the nearest sample of the other
//! curve for each, the foot point refined between its neighbours, the largest distances refined by
//! golden section. Cost O(n) foot solves a side, each after a nearest-sample search over the
//! samples sorted by x.

use glam::DVec2;

use super::super::conic_arc::ConicArc;
use super::super::curve::ParamCurve;
use super::super::error::{GeomError, NonFinite};
use super::super::numeric::{brent_root, golden_max};
use super::rational_pieces;

/// Independent two-sided Hausdorff distance (reference for tests, fallback for the normal
/// method) between the curve on [t0, t1] and the arc, the arc taken as rational quadratic Bézier
/// pieces ([`rational_pieces`]); see [`dense_hausdorff_fns`]. Cost O(n²).
pub fn dense_hausdorff(
    curve: &impl ParamCurve,
    t0: f64,
    t1: f64,
    arc: &ConicArc,
    n: usize,
) -> Result<f64, GeomError> {
    let pieces = rational_pieces(arc)?;
    let k = pieces.len() as f64;
    let arc_pt = |v: f64| -> (DVec2, DVec2) {
        let i = (v.floor().max(0.0) as usize).min(pieces.len() - 1);
        let u = (v - i as f64).clamp(0.0, 1.0);
        (pieces[i].eval(u), pieces[i].deriv(u))
    };
    let crv_pt = |t: f64| -> (DVec2, DVec2) {
        let d = curve.derivs(t, 1);
        (d[0], d[1])
    };
    dense_hausdorff_fns(&crv_pt, (t0, t1), &arc_pt, (0.0, k), n)
}

/// Sample points ordered by x, for the nearest sample of [`dense_hausdorff_fns`]: the same
/// answer as scanning every sample (the first index of the smallest squared distance), found by
/// walking out from p's x on both sides until the gap in x alone exceeds the best distance
/// (each distance is at least its x part, also in floating point: fl(a + b) ≥ a for b ≥ 0).
struct ByX {
    /// Indices into the points, by increasing x.
    order: Vec<usize>,
    /// Their x, in that order.
    xs: Vec<f64>,
}

impl ByX {
    fn new(pts: &[DVec2]) -> Self {
        let mut order: Vec<usize> = (0..pts.len()).collect();
        order.sort_by(|&i, &j| pts[i].x.total_cmp(&pts[j].x));
        let xs = order.iter().map(|&i| pts[i].x).collect();
        Self { order, xs }
    }

    /// The index of the sample nearest p (the first of equals, as a scan in index order
    /// finds it) and its squared distance; (0, ∞) when no distance is below ∞ (a non-finite p).
    fn nearest(&self, pts: &[DVec2], p: DVec2) -> (usize, f64) {
        let mut best = 0;
        let mut bd = f64::INFINITY;
        let consider = |i: usize, best: &mut usize, bd: &mut f64| {
            let dd = (pts[i] - p).length_squared();
            if dd < *bd || (dd == *bd && i < *best) {
                *bd = dd;
                *best = i;
            }
        };
        if !p.is_finite() {
            return (best, bd);
        }
        let start = self.xs.partition_point(|&x| x < p.x);
        // Left: indices < l still to see; right: indices ≥ r.
        let (mut l, mut r) = (start, start);
        loop {
            let gap_l = (l > 0).then(|| p.x - self.xs[l - 1]);
            let gap_r = (r < self.xs.len()).then(|| self.xs[r] - p.x);
            let open_l = gap_l.is_some_and(|g| g * g <= bd);
            let open_r = gap_r.is_some_and(|g| g * g <= bd);
            match (open_l, open_r) {
                (false, false) => break,
                (true, false) => {
                    l -= 1;
                    consider(self.order[l], &mut best, &mut bd);
                }
                (false, true) => {
                    consider(self.order[r], &mut best, &mut bd);
                    r += 1;
                }
                (true, true) => {
                    if gap_l <= gap_r {
                        l -= 1;
                        consider(self.order[l], &mut best, &mut bd);
                    } else {
                        consider(self.order[r], &mut best, &mut bd);
                        r += 1;
                    }
                }
            }
        }
        (best, bd)
    }
}

/// Parameter accuracy of the foot points of the direct method, relative to the bracketing
/// sample interval: the distance is read at the foot, and near rounding there keeps the
/// certificate as exact as the samples allow.
const FOOT_T_TOL: f64 = 1e-15;

/// Two-sided Hausdorff distance between two parametric curves given as closures u ↦ (x(u), x'(u))
/// on parameter intervals (piecewise smooth is fine). Each is sampled at `n` + 1 equally spaced
/// parameters; for every sample the nearest sample of the other curve brackets the foot point,
/// refined by Brent's method on (x(u) − p)·x'(u) = 0; the largest distance each way is then refined
/// by golden-section search around the three largest samples. Cost O(n²) distance evaluations.
/// Errors if a sample is not finite.
pub fn dense_hausdorff_fns(
    a: &dyn Fn(f64) -> (DVec2, DVec2),
    (a0, a1): (f64, f64),
    b: &dyn Fn(f64) -> (DVec2, DVec2),
    (b0, b1): (f64, f64),
    n: usize,
) -> Result<f64, GeomError> {
    let n = n.max(8);
    let pa: Vec<f64> = (0..=n)
        .map(|i| a0 + (a1 - a0) * i as f64 / n as f64)
        .collect();
    let pb: Vec<f64> = (0..=n)
        .map(|i| b0 + (b1 - b0) * i as f64 / n as f64)
        .collect();
    let xa: Vec<DVec2> = pa.iter().map(|&t| a(t).0).collect();
    let xb: Vec<DVec2> = pb.iter().map(|&t| b(t).0).collect();
    if xa.iter().chain(xb.iter()).any(|p| !p.is_finite()) {
        return Err(NonFinite::Computed("a curve sample").into());
    }
    // Distance from p to the side given by (params, points, evaluator, x-sorted points).
    fn dist_to(
        p: DVec2,
        params: &[f64],
        pts: &[DVec2],
        eval: &dyn Fn(f64) -> (DVec2, DVec2),
        by_x: &ByX,
    ) -> f64 {
        let (best, bd) = by_x.nearest(pts, p);
        let mut dmin = bd.sqrt();
        let g = |u: f64| {
            let (x, dx) = eval(u);
            (x - p).dot(dx)
        };
        let lo = best.saturating_sub(1);
        let hi = (best + 1).min(pts.len() - 1);
        for (i, j) in [(lo, best), (best, hi)] {
            if i == j {
                continue;
            }
            let (ua, ub) = (params[i], params[j]);
            let (ga, gb) = (g(ua), g(ub));
            if ga < 0.0
                && gb > 0.0
                && let Some(u) = brent_root(g, ua, ub, ga, gb, FOOT_T_TOL * (ub - ua).abs(), 100)
            {
                dmin = dmin.min((eval(u).0 - p).length());
            }
        }
        dmin
    }
    let mut h = 0.0f64;
    for side in 0..2 {
        type Eval<'a> = &'a dyn Fn(f64) -> (DVec2, DVec2);
        let (from_params, from_eval, to_params, to_pts, to_eval): (
            &[f64],
            Eval,
            &[f64],
            &[DVec2],
            Eval,
        ) = if side == 0 {
            (&pa, a, &pb, &xb, b)
        } else {
            (&pb, b, &pa, &xa, a)
        };
        let by_x = ByX::new(to_pts);
        let dist = |u: f64| dist_to(from_eval(u).0, to_params, to_pts, to_eval, &by_x);
        let vals: Vec<f64> = from_params.iter().map(|&u| dist(u)).collect();
        let mut order: Vec<usize> = (0..vals.len()).collect();
        order.sort_by(|&i, &j| vals[j].total_cmp(&vals[i]));
        for &i in order.iter().take(3) {
            h = h.max(vals[i]);
            let lo = from_params[i.saturating_sub(1)];
            let hi = from_params[(i + 1).min(from_params.len() - 1)];
            h = h.max(golden_max(dist, lo, hi, 60));
        }
    }
    if !h.is_finite() {
        return Err(NonFinite::Computed("Hausdorff distance").into());
    }
    Ok(h)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_sample_by_x_is_the_first_nearest_of_a_scan() {
        // The scan it replaced: the first index of the smallest squared distance.
        let scan = |pts: &[DVec2], p: DVec2| {
            let mut best = 0;
            let mut bd = f64::INFINITY;
            for (i, q) in pts.iter().enumerate() {
                let dd = (*q - p).length_squared();
                if dd < bd {
                    bd = dd;
                    best = i;
                }
            }
            (best, bd)
        };
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut checked = 0;
        for case in 0..300 {
            let n = 1 + (rnd() * 60.0) as usize;
            // Integer coordinates on a small grid in a third of the cases: many exact ties
            // (duplicates, equal distances), which the first index must break as the scan does.
            let grid = case % 3 == 0;
            let pt = |rnd: &mut dyn FnMut() -> f64, s: f64| {
                if grid {
                    DVec2::new((rnd() * 6.0).floor(), (rnd() * 6.0).floor())
                } else {
                    DVec2::new(rnd() - 0.5, rnd() - 0.5) * s
                }
            };
            let scale = 10f64.powi((rnd() * 12.0) as i32 - 6);
            let pts: Vec<DVec2> = (0..n).map(|_| pt(&mut rnd, scale)).collect();
            let by_x = ByX::new(&pts);
            for _ in 0..20 {
                let p = pt(&mut rnd, scale * 1.5);
                assert_eq!(by_x.nearest(&pts, p), scan(&pts, p), "case {case}, p {p}");
                checked += 1;
            }
            // Samples themselves, and a point far away.
            for &p in pts.iter().take(5).chain([DVec2::splat(1e3 * scale)].iter()) {
                assert_eq!(by_x.nearest(&pts, p), scan(&pts, p), "case {case}, p {p}");
            }
        }
        assert_eq!(checked, 6000);
        // A non-finite point: nothing is nearer than ∞, as in the scan.
        let pts = [DVec2::new(1.0, 2.0), DVec2::new(3.0, 4.0)];
        let p = DVec2::new(f64::NAN, 0.0);
        assert_eq!(ByX::new(&pts).nearest(&pts, p), scan(&pts, p));
        assert_eq!(ByX::new(&pts).nearest(&pts, p), (0, f64::INFINITY));
    }
}

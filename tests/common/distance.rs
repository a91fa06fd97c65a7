//! The tests' own distances between curves, independent of `geom::hausdorff` and
//! `geom::stroke`: foot points by Newton's method inside the bracket of the nearest sample, the
//! largest distances refined by golden section, closed-form point–segment distances. Included
//! with `#[path]` by the tests that need them.

use glam::DVec2;

/// A curve given by its jet u ↦ (x, x', x'').
pub type Jet<'a> = &'a dyn Fn(f64) -> [DVec2; 3];

/// `n` + 1 equally spaced samples (u, x(u)) on [u0, u1].
pub fn jet_samples(jet: Jet, (u0, u1): (f64, f64), n: usize) -> Vec<(f64, DVec2)> {
    (0..=n)
        .map(|i| {
            let u = u0 + (u1 - u0) * i as f64 / n as f64;
            (u, jet(u)[0])
        })
        .collect()
}

/// Distance from p to the curve: the nearest sample brackets the foot point, which Newton's
/// method on g(u) = (x(u) − p)·x'(u) (g' = |x'|² + (x − p)·x'') refines inside the bracket
/// (bisection where a step would leave it); the bracket's ends are candidates too, so a foot at
/// an end of the curve is found.
pub fn foot_distance(jet: Jet, samples: &[(f64, DVec2)], p: DVec2) -> f64 {
    let (i, _) = samples
        .iter()
        .enumerate()
        .min_by(|a, b| {
            (a.1.1 - p)
                .length_squared()
                .total_cmp(&(b.1.1 - p).length_squared())
        })
        .expect("samples");
    let (i0, i1) = (i.saturating_sub(1), (i + 1).min(samples.len() - 1));
    let mut best = samples[i0..=i1]
        .iter()
        .map(|s| (s.1 - p).length())
        .fold(f64::INFINITY, f64::min);
    let g = |u: f64| {
        let x = jet(u);
        (
            (x[0] - p).dot(x[1]),
            x[1].length_squared() + (x[0] - p).dot(x[2]),
            x[0],
        )
    };
    // The foot inside the bracket, if g changes sign there (else the nearest end is the foot).
    for (mut lo, mut hi) in [(samples[i0].0, samples[i].0), (samples[i].0, samples[i1].0)] {
        if lo == hi || !(g(lo).0 < 0.0 && g(hi).0 > 0.0) {
            continue;
        }
        let mut u = 0.5 * (lo + hi);
        for _ in 0..100 {
            let (gu, dg, x) = g(u);
            best = best.min((x - p).length());
            if gu < 0.0 {
                lo = u
            } else {
                hi = u
            }
            let step = u - gu / dg;
            let next = if dg > 0.0 && step > lo && step < hi {
                step
            } else {
                0.5 * (lo + hi)
            };
            if (next - u).abs() <= 1e-16 * (1.0 + u.abs()) || hi - lo <= 1e-16 * (1.0 + u.abs()) {
                break;
            }
            u = next;
        }
        best = best.min((jet(u)[0] - p).length());
    }
    best
}

/// max over u of `d(u)`: the largest of the values at `us`, each of the three largest refined
/// by golden section between its neighbours.
pub fn refined_max(d: &dyn Fn(f64) -> f64, us: &[f64]) -> f64 {
    let vals: Vec<f64> = us.iter().map(|&u| d(u)).collect();
    let mut order: Vec<usize> = (0..us.len()).collect();
    order.sort_by(|&a, &b| vals[b].total_cmp(&vals[a]));
    let mut best = vals[order[0]];
    let r = 0.5 * (5f64.sqrt() - 1.0);
    for &i in order.iter().take(3) {
        let (mut a, mut b) = (us[i.saturating_sub(1)], us[(i + 1).min(us.len() - 1)]);
        for _ in 0..80 {
            let c = b - r * (b - a);
            let e = a + r * (b - a);
            let (fc, fe) = (d(c), d(e));
            best = best.max(fc).max(fe);
            if fc > fe { b = e } else { a = c }
        }
    }
    best
}

/// The two-sided Hausdorff distance between two curves on their parameter intervals, with
/// `na` + 1 and `nb` + 1 samples (each direction: foot distances of one curve's samples to the
/// other, the largest refined; the foot points are bracketed by a quarter as many samples of the
/// other curve, at least 64).
pub fn two_sided_distance(
    a: Jet,
    da: (f64, f64),
    na: usize,
    b: Jet,
    db: (f64, f64),
    nb: usize,
) -> f64 {
    let (sa, sb) = (jet_samples(a, da, na), jet_samples(b, db, nb));
    let (ca, cb) = (
        jet_samples(a, da, (na / 4).max(64)),
        jet_samples(b, db, (nb / 4).max(64)),
    );
    let ua: Vec<f64> = sa.iter().map(|s| s.0).collect();
    let ub: Vec<f64> = sb.iter().map(|s| s.0).collect();
    let ab = refined_max(&|u| foot_distance(b, &cb, a(u)[0]), &ua);
    let ba = refined_max(&|u| foot_distance(a, &ca, b(u)[0]), &ub);
    ab.max(ba)
}

/// Distance from p to the segment [a, b], in closed form (the projection clamped to the ends).
#[allow(dead_code)]
pub fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let u = ((p - a).dot(d) / d.length_squared()).clamp(0.0, 1.0);
    (a + d * u - p).length()
}

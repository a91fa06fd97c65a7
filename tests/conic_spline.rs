//! Ghosh–Petitjean–Vegter optimal parabolic and conic splines: the paper's Table 1 and Table 2,
//! certification by an independent dense Hausdorff computation, maximality of every breakpoint,
//! equioscillation, conic reproduction, similarity invariance and the ε^(−1/4), ε^(−1/5) laws.

use conica::geom::conic_spline::{
    ArcType, BreakReason, ConicSpline, SplineKind, Tolerance, optimal_arc, optimal_conic_spline,
    optimal_parabolic_spline,
};
use conica::geom::curve::{Derivs, FnCurve};
use conica::geom::{AnyCurve, GeomError, ParamCurve};
use glam::DVec2;
use std::f64::consts::PI;

/// (cos(ωt + kπ/2), sin(ωt + kπ/2)) ω^k: the k-th derivative of (cos ωt, sin ωt).
fn e_deriv(w: f64, t: f64, k: usize) -> DVec2 {
    let a = w * t + k as f64 * 0.5 * PI;
    DVec2::new(a.cos(), a.sin()) * w.powi(k as i32)
}

/// The spiral (t cos t, t sin t), t ∈ [π/6, 2π] (GPV §6.1). Leibniz: (t e)^(k) = t e^(k) + k e^(k−1).
fn spiral() -> FnCurve<impl Fn(f64, usize) -> Derivs> {
    FnCurve {
        domain: (PI / 6.0, 2.0 * PI),
        f: |t: f64, _o: usize| {
            let mut d = [DVec2::ZERO; 7];
            for (k, dk) in d.iter_mut().enumerate() {
                *dk = e_deriv(1.0, t, k) * t;
                if k > 0 {
                    *dk += e_deriv(1.0, t, k - 1) * k as f64;
                }
            }
            d
        },
    }
}

/// Cayley's sextic 4 cos³(t/3) (cos t, sin t), t ∈ [−3π/4, 3π/4] (GPV §6.2). With
/// 4 cos³(u) = 3 cos u + cos 3u it is 1/2 (1, 0) + 3/2 e(4t/3) + 3/2 e(2t/3) + 1/2 e(2t).
fn cayley() -> FnCurve<impl Fn(f64, usize) -> Derivs> {
    FnCurve {
        domain: (-0.75 * PI, 0.75 * PI),
        f: |t: f64, _o: usize| {
            let mut d = [DVec2::ZERO; 7];
            for (k, dk) in d.iter_mut().enumerate() {
                *dk = e_deriv(4.0 / 3.0, t, k) * 1.5
                    + e_deriv(2.0 / 3.0, t, k) * 1.5
                    + e_deriv(2.0, t, k) * 0.5;
            }
            d[0] += DVec2::new(0.5, 0.0);
            d
        },
    }
}

const EPS: [f64; 8] = [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8];

/// Ghosh–Petitjean–Vegter Table 1 (spiral): experimental = theoretical.
const TABLE1_PAR: [usize; 8] = [5, 9, 15, 26, 46, 82, 145, 257];
const TABLE1_CON: [usize; 8] = [3, 4, 6, 9, 13, 21, 32, 51];
/// Table 2 (Cayley's sextic): parabolic exp. = th.; conic exp. 4 4 6 8 12 18 28 44, th. 2 4 6 ...
const TABLE2_PAR: [usize; 8] = [6, 8, 14, 24, 44, 76, 134, 238];
const TABLE2_CON_EXP: [usize; 8] = [4, 4, 6, 8, 12, 18, 28, 44];
const TABLE2_CON_TH: [usize; 8] = [2, 4, 6, 8, 12, 18, 28, 44];

/// Independent signed distances from the curve to the arc: for dense curve samples, the nearest
/// point of the arc's rational quadratic Bézier pieces (foot point by bisection on
/// (B(u) − p)·B'(u)), signed by the curve's left normal; the extremes refined by golden section.
/// Returns (max, min).
fn signed_extremes(
    curve: &impl ParamCurve,
    t0: f64,
    t1: f64,
    arc: &conica::geom::conic_arc::ConicArc,
) -> (f64, f64) {
    let pieces = conica::geom::hausdorff::rational_pieces(arc).expect("pieces");
    let m = 200;
    let arc_samples: Vec<(usize, f64, DVec2)> = pieces
        .iter()
        .enumerate()
        .flat_map(|(i, q)| {
            (0..=m).map(move |j| (i, j as f64 / m as f64, q.eval(j as f64 / m as f64)))
        })
        .collect();
    let signed = |t: f64| -> f64 {
        let d = curve.derivs(t, 1);
        let p = d[0];
        let nrm = d[1].normalize().perp();
        let (mut bi, mut bu, mut bd) = (0, 0.0, f64::INFINITY);
        for &(i, u, x) in &arc_samples {
            let dd = (x - p).length_squared();
            if dd < bd {
                (bi, bu, bd) = (i, u, dd);
            }
        }
        let q = &pieces[bi];
        let g = |u: f64| (q.eval(u) - p).dot(q.deriv(u));
        let h = 1.0 / m as f64;
        let (mut lo, mut hi) = ((bu - h).max(0.0), (bu + h).min(1.0));
        let mut best = q.eval(bu);
        if g(lo) < 0.0 && g(hi) > 0.0 {
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if g(mid) < 0.0 { lo = mid } else { hi = mid }
            }
            best = q.eval(0.5 * (lo + hi));
        } else {
            for u in [lo, hi] {
                if (q.eval(u) - p).length() < (best - p).length() {
                    best = q.eval(u);
                }
            }
        }
        let v = best - p;
        v.length().copysign(v.dot(nrm))
    };
    let n = 400;
    let ts: Vec<f64> = (0..=n)
        .map(|i| t0 + (t1 - t0) * i as f64 / n as f64)
        .collect();
    let vals: Vec<f64> = ts.iter().map(|&t| signed(t)).collect();
    let refine = |sign: f64| -> f64 {
        let (i, _) = vals
            .iter()
            .enumerate()
            .max_by(|a, b| (sign * a.1).total_cmp(&(sign * b.1)))
            .expect("samples");
        let (mut a, mut b) = (ts[i.saturating_sub(1)], ts[(i + 1).min(n)]);
        let r = 0.5 * (5f64.sqrt() - 1.0);
        let mut best = sign * vals[i];
        for _ in 0..80 {
            let c = b - r * (b - a);
            let d = a + r * (b - a);
            let (fc, fd) = (sign * signed(c), sign * signed(d));
            best = best.max(fc).max(fd);
            if fc > fd { b = d } else { a = c }
        }
        sign * best.max(0.0)
    };
    (refine(1.0), refine(-1.0))
}

// ---- The tests' own two-sided distance (nothing from geom::hausdorff or geom::conic_arc). ----

#[path = "common/distance.rs"]
mod distance;
use distance::{foot_distance, jet_samples, refined_max, segment_distance, two_sided_distance};

/// A conic arc on the rays from P0: x(φ) = P0 + r(φ) v(φ), v = R(sφ) T0 for φ ∈ [0, φ_c] (φ_c the
/// angle from T0 to the chord ĉ in the turning sense s), r = −[T0, v] [T2, P0 − P2] /
/// ([T0, v][T2, v] − μ [ĉ, v]²): the second intersection of the ray with the pencil member
/// [T0, x − P0][T2, x − P2] − μ [ĉ, x − P0]² = 0 (Ghosh–Petitjean–Vegter 3.1). Derivatives by the
/// quotient rule with v' = s v⊥ and [w, v]'' = −[w, v].
struct RayArc {
    p0: DVec2,
    t0: DVec2,
    t2: DVec2,
    c: DVec2,
    k: f64,
    mu: f64,
    s: f64,
    span: f64,
}

impl RayArc {
    fn new(a: &conica::geom::conic_arc::ConicArc) -> Self {
        let c = (a.p2 - a.p0).normalize();
        let s = a.tangent0.perp_dot(c).signum();
        RayArc {
            p0: a.p0,
            t0: a.tangent0,
            t2: a.tangent2,
            c,
            k: a.tangent2.perp_dot(a.p0 - a.p2),
            mu: a.mu,
            s,
            span: (s * a.tangent0.perp_dot(c)).atan2(a.tangent0.dot(c)),
        }
    }

    fn jet(&self, phi: f64) -> [DVec2; 3] {
        let (sn, cs) = (self.s * phi).sin_cos();
        let v = DVec2::new(
            self.t0.x * cs - self.t0.y * sn,
            self.t0.x * sn + self.t0.y * cs,
        );
        let v1 = v.perp() * self.s;
        let v2 = -v;
        let f = |w: DVec2| (w.perp_dot(v), w.perp_dot(v1), w.perp_dot(v2));
        let (a, a1, a2) = f(self.t0);
        let (b, b1, b2) = f(self.t2);
        let (m, m1, m2) = f(self.c);
        let (n, n1, n2) = (-a * self.k, -a1 * self.k, -a2 * self.k);
        let d = a * b - self.mu * m * m;
        let d1 = a1 * b + a * b1 - 2.0 * self.mu * m * m1;
        let d2 = a2 * b + 2.0 * a1 * b1 + a * b2 - 2.0 * self.mu * (m1 * m1 + m * m2);
        let r = n / d;
        let r1 = (n1 - r * d1) / d;
        let r2 = (n2 - 2.0 * r1 * d1 - r * d2) / d;
        [
            self.p0 + v * r,
            v * r1 + v1 * r,
            v * r2 + v1 * (2.0 * r1) + v2 * r,
        ]
    }
}

/// The two-sided distance between the curve on [t0, t1] and an arc of the spline: the pencil arc
/// through [`RayArc`], a line arc through the closed-form distance to its segment.
fn arc_distance(curve: &impl ParamCurve, a: &conica::geom::conic_spline::SplineArc) -> f64 {
    let cj = |t: f64| {
        let d = curve.derivs(t, 2);
        [d[0], d[1], d[2]]
    };
    match &a.arc {
        Some(arc) if a.arc_type != ArcType::Line => {
            let r = RayArc::new(arc);
            two_sided_distance(
                &cj,
                (a.t0, a.t1),
                400,
                &|phi| r.jet(phi),
                (0.0, r.span),
                400,
            )
        }
        _ => {
            // Curve → segment: closed form per point; segment → curve: foot points on the curve.
            let n = 400;
            let ts: Vec<f64> = (0..=n)
                .map(|i| a.t0 + (a.t1 - a.t0) * i as f64 / n as f64)
                .collect();
            let to_seg = refined_max(&|t| segment_distance(curve.eval(t), a.p0, a.p2), &ts);
            let sc = jet_samples(&cj, (a.t0, a.t1), n);
            let us: Vec<f64> = (0..=n).map(|i| i as f64 / n as f64).collect();
            let to_curve = refined_max(&|u| foot_distance(&cj, &sc, a.p0.lerp(a.p2, u)), &us);
            to_seg.max(to_curve)
        }
    }
}

/// Certification, maximality and (conic) equioscillation of every arc, by computations
/// independent of the code under test's displacement machinery.
fn check_spline(curve: &impl ParamCurve, s: &ConicSpline, eps: f64, what: &str) {
    assert!(s.max_hausdorff <= eps, "{what}: max {}", s.max_hausdorff);
    for (i, a) in s.arcs.iter().enumerate() {
        let dense = arc_distance(curve, a);
        assert!(
            dense <= eps * (1.0 + 1e-6),
            "{what} arc {i}: dense {dense:e} > ε"
        );
        assert!(
            (dense - a.hausdorff).abs() <= 1e-5 * eps,
            "{what} arc {i}: dense {dense:e} vs reported {:e}",
            a.hausdorff
        );
        // End tangency: the arc's ends and tangents are the curve's. The tangent is f'/|f'|,
        // at a cusp (f' = 0 up to rounding) ±f''/|f''| (leaving / arriving), and at a path's
        // joint the end tangent is the limit from the left (t1 belongs to the next segment).
        let tangent = |t: f64, leaving: bool| {
            let d = curve.derivs(t, 2);
            if d[1].length() > 1e-9 * d[2].length() {
                d[1].normalize()
            } else if leaving {
                d[2].normalize()
            } else {
                -d[2].normalize()
            }
        };
        let (p0, p2) = (curve.eval(a.t0), curve.eval(a.t1));
        assert!((a.p0 - p0).length() < 1e-12 && (a.p2 - p2).length() < 1e-12);
        assert!(
            (a.tangent0 - tangent(a.t0, true)).length() < 1e-12,
            "{what} arc {i}: start tangent {} vs {}",
            a.tangent0,
            tangent(a.t0, true)
        );
        let left = curve.derivs(a.t1 - 1e-9 * (a.t1 - a.t0), 1)[1].normalize();
        assert!(
            (a.tangent2 - tangent(a.t1, false)).length() < 1e-12
                || (a.tangent2 - left).length() < 1e-6,
            "{what} arc {i}: end tangent {} vs {}",
            a.tangent2,
            tangent(a.t1, false)
        );
        let Some(arc) = a.arc else {
            assert_eq!(a.arc_type, ArcType::Line, "{what} arc {i}: no pencil form");
            continue;
        };
        if s.kind == SplineKind::Conic {
            // Agreement to 1e-6 relative, above the rounding floor of the distance computation
            // (10 ulp of the coordinates; it matters only for a piece's short last arc).
            let (dmax, dmin) = signed_extremes(curve, a.t0, a.t1, &arc);
            let scale = dmax.max(-dmin);
            let floor = 10.0 * f64::EPSILON * a.p0.abs().max(a.p2.abs()).max_element();
            assert!(
                (dmax + dmin).abs() <= 1e-6 * scale + floor,
                "{what} arc {i}: no equioscillation {dmax:e} {dmin:e}"
            );
            if a.hausdorff > 0.5 * eps {
                assert!(
                    (dmax + dmin).abs() <= 1e-6 * scale,
                    "{what} arc {i}: {dmax:e} {dmin:e}"
                );
            }
        }
    }
    // Maximality: every breakpoint found by the search (not a piece end) moved later by 1e-4 of
    // its arc's span gives an optimal arc beyond ε (or none at all).
    for p in &s.pieces {
        let arcs: Vec<_> = s
            .arcs
            .iter()
            .filter(|a| a.t0 >= p.t0 && a.t1 <= p.t1)
            .collect();
        for a in arcs.iter().take(arcs.len().saturating_sub(1)) {
            let t = a.t1 + 1e-4 * (a.t1 - a.t0);
            let h = optimal_arc(curve, a.t0, t, s.kind).map_or(f64::INFINITY, |x| x.1);
            assert!(
                h > eps,
                "{what}: breakpoint {} not maximal ({h:e} ≤ {eps:e})",
                a.t1
            );
        }
    }
}

#[test]
fn table_1_spiral_counts_predictions_and_certificates() {
    let c = spiral();
    for (i, &e) in EPS.iter().enumerate() {
        let p = optimal_parabolic_spline(&c, Tolerance::Absolute(e)).expect("parabolic");
        let q = optimal_conic_spline(&c, Tolerance::Absolute(e)).expect("conic");
        assert_eq!(p.count, TABLE1_PAR[i], "parabolic ε = {e:e}: {}", show(&p));
        assert_eq!(q.count, TABLE1_CON[i], "conic ε = {e:e}: {}", show(&q));
        assert_eq!(
            p.predicted.rounded, TABLE1_PAR[i],
            "parabolic theory ε = {e:e}"
        );
        assert_eq!(q.predicted.rounded, TABLE1_CON[i], "conic theory ε = {e:e}");
        // The spiral is one affine spiral: no split points.
        assert_eq!(p.pieces.len(), 1);
        check_spline(&c, &p, e, &format!("spiral parabolic {e:e}"));
        check_spline(&c, &q, e, &format!("spiral conic {e:e}"));
    }
}

#[test]
fn table_2_cayley_counts_predictions_and_certificates() {
    let c = cayley();
    for (i, &e) in EPS.iter().enumerate() {
        let p = optimal_parabolic_spline(&c, Tolerance::Absolute(e)).expect("parabolic");
        let q = optimal_conic_spline(&c, Tolerance::Absolute(e)).expect("conic");
        // The sextactic point t = 0 is found by the code and is the only split.
        for s in [&p, &q] {
            let inner: Vec<_> = s
                .breaks
                .iter()
                .filter(|b| b.reason != BreakReason::Start && b.reason != BreakReason::End)
                .collect();
            assert_eq!(inner.len(), 1, "{:?}", s.breaks);
            assert_eq!(inner[0].reason, BreakReason::Sextactic);
            assert!(inner[0].t.abs() < 1e-9, "{}", inner[0].t);
        }
        assert_eq!(p.count, TABLE2_PAR[i], "parabolic ε = {e:e}: {}", show(&p));
        assert_eq!(
            p.predicted.rounded, TABLE2_PAR[i],
            "parabolic theory ε = {e:e}"
        );
        assert_eq!(
            q.predicted.rounded, TABLE2_CON_TH[i],
            "conic theory ε = {e:e}"
        );
        if i == 0 {
            // The one deviation: each half of the sextic turns by exactly π (the tangent angle is
            // 4t/3 + π/2), so one half ellipse — parallel end tangents, no finite control point —
            // covers it within 0.1, where the paper needed two arcs per half.
            assert_eq!(q.count, 2);
            assert!(q.count < TABLE2_CON_EXP[i]);
            for a in &q.arcs {
                assert_eq!(a.arc_type, ArcType::Ellipse);
                assert!(a.bezier.is_none());
                assert!(a.tangent0.dot(a.tangent2) < -1.0 + 1e-12);
            }
        } else {
            assert_eq!(q.count, TABLE2_CON_EXP[i], "conic ε = {e:e}: {}", show(&q));
        }
        check_spline(&c, &p, e, &format!("cayley parabolic {e:e}"));
        check_spline(&c, &q, e, &format!("cayley conic {e:e}"));
    }
}

/// A curve mapped by x ↦ s R(θ) x + v (derivatives of order ≥ 1 are not translated).
fn similar<C: ParamCurve>(
    c: C,
    s: f64,
    th: f64,
    v: DVec2,
) -> FnCurve<impl Fn(f64, usize) -> Derivs> {
    let rot = DVec2::new(th.cos(), th.sin());
    FnCurve {
        domain: c.domain(),
        f: move |t: f64, o: usize| {
            let mut d = c.derivs(t, o);
            for (k, dk) in d.iter_mut().enumerate() {
                *dk = rot.rotate(*dk) * s + if k == 0 { v } else { DVec2::ZERO };
            }
            d
        },
    }
}

/// The curve traversed backwards: t ↦ c(a + b − t), k-th derivative times (−1)^k.
fn reversed<C: ParamCurve>(c: C) -> FnCurve<impl Fn(f64, usize) -> Derivs> {
    let (a, b) = c.domain();
    FnCurve {
        domain: (a, b),
        f: move |t: f64, o: usize| {
            let mut d = c.derivs(a + b - t, o);
            for (k, dk) in d.iter_mut().enumerate() {
                if k % 2 == 1 {
                    *dk = -*dk;
                }
            }
            d
        },
    }
}

#[test]
fn similarity_invariance_and_direction_of_traversal() {
    let s = 37.5;
    let moved = similar(spiral(), s, 1.1, DVec2::new(-250.0, 1234.0));
    let back = reversed(spiral());
    for (i, &e) in EPS.iter().enumerate().step_by(2) {
        let p = optimal_parabolic_spline(&moved, Tolerance::Absolute(e * s)).expect("ok");
        let q = optimal_conic_spline(&moved, Tolerance::Absolute(e * s)).expect("ok");
        assert_eq!(p.count, TABLE1_PAR[i], "moved parabolic {e:e}");
        assert_eq!(q.count, TABLE1_CON[i], "moved conic {e:e}");
        assert!(p.max_hausdorff <= e * s && q.max_hausdorff <= e * s);
        let p = optimal_parabolic_spline(&back, Tolerance::Absolute(e)).expect("ok");
        let q = optimal_conic_spline(&back, Tolerance::Absolute(e)).expect("ok");
        assert_eq!(p.count, TABLE1_PAR[i], "reversed parabolic {e:e}");
        assert_eq!(q.count, TABLE1_CON[i], "reversed conic {e:e}");
    }
    // An absolute tolerance is the ε used, as given; a relative one is relative to the bounding
    // box diagonal (here from 100 001 samples of the curve).
    let abs = optimal_conic_spline(&moved, Tolerance::Absolute(1e-4 * s)).expect("ok");
    assert_eq!(abs.tolerance, 1e-4 * s);
    let (lo, hi) = (0..=100000).fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), i| {
        let (a, b) = moved.domain();
        let p = moved.eval(a + (b - a) * i as f64 / 100000.0);
        (lo.min(p), hi.max(p))
    });
    let rel = optimal_conic_spline(&moved, Tolerance::Relative(1e-4 * s / (hi - lo).length()))
        .expect("ok");
    assert!(
        (rel.tolerance / (1e-4 * s) - 1.0).abs() < 1e-6,
        "{}",
        rel.tolerance
    );
    assert_eq!(rel.count, abs.count);
}

#[test]
fn scaling_laws_of_cor_5_2() {
    let c = spiral();
    let fit = |kind: SplineKind| -> f64 {
        let pts: Vec<(f64, f64)> = EPS[4..]
            .iter()
            .map(|&e| {
                let s = match kind {
                    SplineKind::Parabolic => optimal_parabolic_spline(&c, Tolerance::Absolute(e)),
                    SplineKind::Conic => optimal_conic_spline(&c, Tolerance::Absolute(e)),
                }
                .expect("ok");
                (e.ln(), (s.count as f64).ln())
            })
            .collect();
        let n = pts.len() as f64;
        let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
        let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
        let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
        sxy / sxx
    };
    let sp = fit(SplineKind::Parabolic);
    let sc = fit(SplineKind::Conic);
    assert!((sp + 0.25).abs() <= 0.03 * 0.25, "parabolic slope {sp}");
    assert!((sc + 0.2).abs() <= 0.03 * 0.2, "conic slope {sc}");
}

fn ellipse(a: f64, b: f64, t0: f64, t1: f64) -> FnCurve<impl Fn(f64, usize) -> Derivs> {
    FnCurve {
        domain: (t0, t1),
        f: move |t: f64, _o: usize| {
            let mut d = [DVec2::ZERO; 7];
            for (k, dk) in d.iter_mut().enumerate() {
                let e = e_deriv(1.0, t, k);
                *dk = DVec2::new(a * e.x, b * e.y);
            }
            d
        },
    }
}

fn hyperbola(a: f64, b: f64, t0: f64, t1: f64) -> FnCurve<impl Fn(f64, usize) -> Derivs> {
    FnCurve {
        domain: (t0, t1),
        f: move |t: f64, _o: usize| {
            let mut d = [DVec2::ZERO; 7];
            for (k, dk) in d.iter_mut().enumerate() {
                let (c, s) = (t.cosh(), t.sinh());
                *dk = if k % 2 == 0 {
                    DVec2::new(a * c, b * s)
                } else {
                    DVec2::new(a * s, b * c)
                };
            }
            d
        },
    }
}

fn parabola(t0: f64, t1: f64) -> FnCurve<impl Fn(f64, usize) -> Derivs> {
    FnCurve {
        domain: (t0, t1),
        f: |t: f64, _o: usize| {
            let mut d = [DVec2::ZERO; 7];
            d[0] = DVec2::new(t, t * t);
            d[1] = DVec2::new(1.0, 2.0 * t);
            d[2] = DVec2::new(0.0, 2.0);
            d
        },
    }
}

#[test]
fn conics_are_reproduced() {
    let moved_ellipse = similar(ellipse(3.0, 1.2, 0.3, 2.6), 2.0, 0.4, DVec2::new(5.0, -3.0));
    let big_ellipse = ellipse(2.0, 0.7, -0.5, 4.4); // turns by more than π
    let hyp = similar(
        hyperbola(1.5, 0.8, -1.4, 1.1),
        0.7,
        -2.0,
        DVec2::new(1.0, 2.0),
    );
    let par = similar(parabola(-2.0, 3.0), 1.3, 0.9, DVec2::new(-4.0, 0.5));
    for &e in &EPS {
        for (name, c, want) in [
            (
                "ellipse",
                &moved_ellipse as &dyn ParamCurveDyn,
                ArcType::Ellipse,
            ),
            ("ellipse > π", &big_ellipse, ArcType::Ellipse),
            ("hyperbola", &hyp, ArcType::Hyperbola),
        ] {
            let s = c.conic(e);
            assert_eq!(s.count, 1, "{name} ε = {e:e}");
            assert_eq!(s.arcs[0].arc_type, want, "{name}");
            assert!(s.max_hausdorff <= 1e-9, "{name}: {}", s.max_hausdorff);
        }
        let s = optimal_parabolic_spline(&par, Tolerance::Absolute(e)).expect("ok");
        assert_eq!(s.count, 1, "parabola ε = {e:e}");
        assert!(s.max_hausdorff <= 1e-10, "{}", s.max_hausdorff);
        let s = optimal_conic_spline(&par, Tolerance::Absolute(e)).expect("ok");
        assert_eq!(s.count, 1, "parabola (conic spline) ε = {e:e}");
    }
}

/// Object-safe wrapper so that differently typed curves share a loop.
trait ParamCurveDyn {
    fn conic(&self, e: f64) -> ConicSpline;
}
impl<C: ParamCurve> ParamCurveDyn for C {
    fn conic(&self, e: f64) -> ConicSpline {
        optimal_conic_spline(self, Tolerance::Absolute(e)).expect("ok")
    }
}

#[test]
fn bad_input_is_an_error() {
    let c = spiral();
    for e in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(optimal_parabolic_spline(&c, Tolerance::Absolute(e)).is_err());
        assert!(optimal_conic_spline(&c, Tolerance::Relative(e)).is_err());
    }
    let point = FnCurve {
        domain: (0.0, 1.0),
        f: |_t: f64, _o: usize| {
            let mut d = [DVec2::ZERO; 7];
            d[0] = DVec2::new(1.0, 2.0);
            d
        },
    };
    assert!(matches!(
        optimal_conic_spline(&point, Tolerance::Absolute(1e-3)),
        Err(GeomError::Degenerate(_))
    ));
    let empty = FnCurve {
        domain: (1.0, 1.0),
        f: |t: f64, o: usize| spiral().derivs(t, o),
    };
    assert!(optimal_conic_spline(&empty, Tolerance::Absolute(1e-3)).is_err());
    let nan = FnCurve {
        domain: (0.0, 1.0),
        f: |_t: f64, _o: usize| [DVec2::NAN; 7],
    };
    assert!(optimal_parabolic_spline(&nan, Tolerance::Absolute(1e-3)).is_err());
}

#[test]
fn straight_pieces_are_lines() {
    let line = FnCurve {
        domain: (0.0, 2.0),
        f: |t: f64, _o: usize| {
            let mut d = [DVec2::ZERO; 7];
            d[0] = DVec2::new(1.0 + 3.0 * t, -2.0 + t);
            d[1] = DVec2::new(3.0, 1.0);
            d
        },
    };
    let s = optimal_conic_spline(&line, Tolerance::Absolute(1e-6)).expect("ok");
    assert_eq!(s.count, 1);
    assert_eq!(s.arcs[0].arc_type, ArcType::Line);
    check_spline(&line, &s, 1e-6, "line");
    // Exported as one straight segment (the SVG round trip gives the document's coordinates).
    let back = exported_back(&s, 1e-7);
    let AnyCurve::Path { path } = &back else {
        panic!("a path")
    };
    assert_eq!(path.len(), 1);
    assert_eq!(
        path.segments()[0].points(),
        &[DVec2::new(1.0, -2.0), DVec2::new(7.0, 0.0)]
    );
}

/// Straight segments inside a path become line arcs whose certificate is the true two-sided
/// distance (closed form point–segment distances in the check), beside certified conic arcs; a
/// straight curve that stops and turns back (a cusp on a line) is covered too.
#[test]
fn line_arcs_inside_a_path_are_certified() {
    use conica::geom::Bezier;
    use conica::geom::path::Path;
    let v = DVec2::new;
    let path = Path::from_beziers(
        vec![
            Bezier::new(vec![v(0.0, 0.0), v(1.0, 2.0), v(3.0, 2.5), v(4.0, 2.0)]).expect("a"),
            Bezier::new(vec![v(4.0, 2.0), v(8.0, 2.0)]).expect("line"),
            Bezier::new(vec![v(8.0, 2.0), v(9.0, 2.0), v(10.0, 0.0), v(11.0, -2.0)]).expect("b"),
        ],
        false,
    )
    .expect("path");
    // x(t) = 6t(1 − t) + t² runs from 0 to 1.8 (t = 0.6, where x' = y' = 0) and back to 1.
    let back = Bezier::new(vec![v(0.0, 0.0), v(3.0, 0.0), v(1.0, 0.0)]).expect("turns back");
    for eps in [1e-2, 1e-5] {
        for s in [
            optimal_parabolic_spline(&path, Tolerance::Absolute(eps)).expect("parabolic"),
            optimal_conic_spline(&path, Tolerance::Absolute(eps)).expect("conic"),
        ] {
            let lines = s
                .arcs
                .iter()
                .filter(|a| a.arc_type == ArcType::Line)
                .count();
            assert_eq!(lines, 1, "{:?}", s.kind);
            check_spline(&path, &s, eps, &format!("path {:?} {eps:e}", s.kind));
        }
        let s = optimal_conic_spline(&back, Tolerance::Absolute(eps)).expect("back");
        check_spline(&back, &s, eps, &format!("turning back {eps:e}"));
        let far = s
            .arcs
            .iter()
            .map(|a| a.p0.x.max(a.p2.x))
            .fold(0.0, f64::max);
        assert!((far - 1.8).abs() < 1e-9, "the arcs reach x = 1.8: {far}");
    }
}

/// The spline through the app's SVG writer (`Geometry::Spline`), as path data and read back.
fn exported(s: &ConicSpline, hyperbola_tol: f64) -> (String, AnyCurve) {
    use conica::app::svg_export::{ExportOptions, Geometry, Layer, Style, export_svg};
    use conica::app::svg_import::{ImportOptions, import_svg};
    let layer = Layer {
        name: "spline".into(),
        style: Style::default(),
        items: vec![Geometry::Spline {
            arcs: s.arcs.clone(),
            hyperbola_tol,
        }],
    };
    let (svg, _) = export_svg(&[layer], &ExportOptions::default()).expect("export");
    let d = svg
        .split(" d=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .expect("path data")
        .to_string();
    let opts = ImportOptions {
        arc_tolerance: 1e-9,
        ..ImportOptions::default()
    };
    let back = import_svg(&svg, &opts).expect("import").document;
    (d, back.curves[0].curve.clone())
}

fn exported_back(s: &ConicSpline, hyperbola_tol: f64) -> AnyCurve {
    exported(s, hyperbola_tol).1
}

#[test]
fn svg_export_follows_the_spline() {
    // Parabolic: one Q per arc. Conic: A for ellipses, quadratics within ε/10 for hyperbolas.
    let c = spiral();
    let p = optimal_parabolic_spline(&c, Tolerance::Absolute(1e-3)).expect("ok");
    let (d, _) = exported(&p, 1e-4);
    assert!(d.starts_with('M'));
    assert_eq!(d.matches('Q').count(), p.count);
    let h = optimal_conic_spline(&hyperbola(1.5, 0.8, -1.4, 1.1), Tolerance::Absolute(1e-3))
        .expect("ok");
    let (d, back) = exported(&h, 1e-4);
    assert!(d.matches('Q').count() >= 1 && !d.contains('C'), "{d}");
    // The claim: hyperbolic arcs become quadratics within ε/10 of the arc. Measured both ways
    // between the exported path and the union of the spline's arcs (foot points on each), and
    // the arcs themselves are within ε of the curve (their certificate), so the path is within
    // ε + ε/10 of the curve.
    let eps_export = 1e-4;
    let back_jet = |u: f64| back.jet2(u);
    let arcs: Vec<RayArc> = h
        .arcs
        .iter()
        .map(|a| RayArc::new(a.arc.as_ref().expect("pencil form")))
        .collect();
    let arc_samples: Vec<Vec<(f64, DVec2)>> = arcs
        .iter()
        .map(|r| jet_samples(&|u| r.jet(u), (0.0, r.span), 400))
        .collect();
    let to_arcs = |p: DVec2| {
        arcs.iter()
            .zip(&arc_samples)
            .map(|(r, sm)| foot_distance(&|u| r.jet(u), sm, p))
            .fold(f64::INFINITY, f64::min)
    };
    let (a, b) = back.domain();
    let pieces = (b - a).round().max(1.0) as usize;
    let back_samples = jet_samples(&back_jet, (a, b), 400 * pieces);
    let us: Vec<f64> = back_samples.iter().map(|s| s.0).collect();
    let path_to_arcs = refined_max(&|u| to_arcs(back.eval(u)), &us);
    let mut arcs_to_path: f64 = 0.0;
    for (r, sm) in arcs.iter().zip(&arc_samples) {
        let phis: Vec<f64> = sm.iter().map(|s| s.0).collect();
        let d = refined_max(
            &|u| foot_distance(&back_jet, &back_samples, r.jet(u)[0]),
            &phis,
        );
        arcs_to_path = arcs_to_path.max(d);
    }
    println!("exported hyperbola: {path_to_arcs:e} / {arcs_to_path:e} (bound {eps_export:e})");
    assert!(path_to_arcs <= eps_export, "{path_to_arcs:e}");
    assert!(arcs_to_path <= eps_export, "{arcs_to_path:e}");
    // The curve's own distance to the path, through its foot points on the path.
    let hyp = hyperbola(1.5, 0.8, -1.4, 1.1);
    let ts: Vec<f64> = (0..=2000)
        .map(|i| -1.4 + 2.5 * f64::from(i) / 2000.0)
        .collect();
    let curve_to_path = refined_max(
        &|t| foot_distance(&back_jet, &back_samples, hyp.eval(t)),
        &ts,
    );
    assert!(
        curve_to_path <= h.max_hausdorff + eps_export,
        "{curve_to_path:e} > {:e} + ε/10",
        h.max_hausdorff
    );
    let cay = optimal_conic_spline(&cayley(), Tolerance::Absolute(0.1)).expect("ok");
    let (d, _) = exported(&cay, 0.01);
    // Two half ellipses, each as two A commands (pieces of at most 2π/3 of the ellipse's angle).
    assert_eq!(d.matches('A').count(), 4, "{d}");
}

fn show(s: &ConicSpline) -> String {
    format!(
        "count {} predicted {:.4}/{} max_h {:e}",
        s.count, s.predicted.real, s.predicted.rounded, s.max_hausdorff
    )
}

#[test]
fn observed_fit_reports_progress_and_can_be_cancelled() {
    use conica::geom::conic_spline::{SplineKind, SplineOptions, optimal_spline_observed};
    let c = spiral();
    let tol = Tolerance::Absolute(1e-5);
    // Observing does not change the result.
    let mut seen = Vec::new();
    let s = optimal_spline_observed(
        &c,
        tol,
        SplineKind::Conic,
        &SplineOptions::default(),
        &mut |f| {
            seen.push(f);
            true
        },
    )
    .expect("fit");
    let plain = optimal_conic_spline(&c, tol).expect("fit");
    assert_eq!(s, plain);
    // Progress lies in [0, 1], never decreases, starts at 0 and reaches the start of the last
    // arc (the fraction of the domain covered before its search).
    assert!(seen.windows(2).all(|w| w[1] >= w[0]), "monotone");
    assert_eq!(seen.first().copied(), Some(0.0));
    let (a, b) = c.domain();
    let last_start = (s.arcs.last().expect("arcs").t0 - a) / (b - a);
    assert!((seen.last().copied().expect("calls") - last_start).abs() < 1e-12);
    // Stopping after 10 trials cancels the fit.
    let mut calls = 0;
    let r = optimal_spline_observed(
        &c,
        tol,
        SplineKind::Conic,
        &SplineOptions::default(),
        &mut |_| {
            calls += 1;
            calls <= 10
        },
    );
    assert_eq!(r, Err(GeomError::Cancelled));
    assert_eq!(calls, 11);
}

#[test]
fn a_control_point_on_the_end_point_still_fits() {
    // C p0 p0 p2 p3: f'(0) = 0, the curve leaves p0 in the direction of f''(0) = 6 (p2 − p0); at
    // the end likewise for C p0 p1 p3 p3 with direction p3 − p1.
    let cases = [
        [(0.0, 0.0), (0.0, 0.0), (4.0, 6.0), (10.0, 5.0)],
        [(0.0, 0.0), (3.0, 5.0), (10.0, 4.0), (10.0, 4.0)],
    ];
    for pts in cases {
        let p: Vec<DVec2> = pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect();
        let b = conica::geom::Bezier::new(p.clone()).expect("bezier");
        for eps in [1e-2, 1e-4] {
            for s in [
                optimal_parabolic_spline(&b, Tolerance::Absolute(eps)).expect("parabolic"),
                optimal_conic_spline(&b, Tolerance::Absolute(eps)).expect("conic"),
            ] {
                let first = s.arcs.first().expect("arcs");
                let last = s.arcs.last().expect("arcs");
                let t_start = if p[1] == p[0] {
                    p[2] - p[0]
                } else {
                    p[1] - p[0]
                };
                let t_end = if p[2] == p[3] {
                    p[3] - p[1]
                } else {
                    p[3] - p[2]
                };
                assert!((first.tangent0 - t_start.normalize()).length() < 1e-9);
                assert!((last.tangent2 - t_end.normalize()).length() < 1e-9);
                for a in &s.arcs {
                    let d = arc_distance(&b, a);
                    assert!(d <= eps * (1.0 + 1e-6), "{d} > {eps}");
                    assert!(
                        (d - a.hausdorff).abs() <= 1e-4 * eps + 1e-3 * a.hausdorff,
                        "{d} vs {}",
                        a.hausdorff
                    );
                }
            }
        }
    }
}

/// A zero-length segment inside a path (drawing programs write `L` to the current point, as
/// tango-edit-find.svg does) is no piece of the curve: the fit equals that of the path without
/// it.
#[test]
fn zero_length_segments_are_skipped() {
    use conica::geom::Bezier;
    use conica::geom::path::Path;
    let v = DVec2::new;
    let a = Bezier::new(vec![v(0.0, 0.0), v(1.0, 2.0), v(3.0, 2.5), v(4.0, 1.0)]).expect("a");
    let b = Bezier::new(vec![v(4.0, 1.0), v(5.0, -0.5), v(6.0, -1.0), v(8.0, 0.0)]).expect("b");
    let dot = Bezier::new(vec![v(4.0, 1.0), v(4.0, 1.0)]).expect("dot");
    let with = Path::from_beziers(vec![a.clone(), dot, b.clone()], false).expect("path");
    let without = Path::from_beziers(vec![a, b], false).expect("path");
    for tol in [1e-2, 1e-4] {
        for fit in [optimal_parabolic_spline, optimal_conic_spline] {
            let s1 = fit(&with, Tolerance::Absolute(tol)).expect("fits with the dot");
            let s2 = fit(&without, Tolerance::Absolute(tol)).expect("fits");
            assert_eq!(s1.count, s2.count);
            assert!((s1.max_hausdorff - s2.max_hausdorff).abs() <= 1e-9 * tol);
        }
    }
}

//! Inflections (sign changes of D = det(f', f'')), cusps (f' = 0) and sextactic points
//! (zeros of dk/dr) of a [`ParamCurve`].
//!
//! **Polynomial pieces** (Bézier curves, paths): D is a polynomial, and so is the numerator of
//! dk/dr, N = 3 Q' D − 8 D' Q with Q = 9 D E + 3 D D'' − 5 D'² (E = det(f'', f''')), since
//! k = Q / (9 D^(8/3)). Their roots are isolated exactly in Bernstein form
//! ([`super::bernstein`]), so none is missed. At a path joint where the curvature changes sign
//! the joint itself is reported as an inflection.
//!
//! **Other curves** (formula curves): the function is sampled on a uniform grid of
//! [`GRID_SAMPLES`] intervals per piece and every sign change is refined by a bracketed root
//! finder. What can be missed: a pair of zeros closer together than the grid spacing (the sign
//! changes twice between samples), and zeros of even multiplicity (no sign change: the curvature
//! touches zero without changing sign — not an inflection in the sense of a curvature sign change).

use glam::DVec2;

use super::bernstein;
use super::bezier::Bezier;
use super::curve::{ParamCurve, det};
use super::invariants::affine_local;
use super::numeric::bracketed_root;

/// Grid intervals per smooth piece for curves without polynomial structure.
pub const GRID_SAMPLES: usize = 4096;

const ROOT_TOL: f64 = 1e-15;

/// Bernstein coefficients of a component of a Bézier's point list.
fn component(p: &[DVec2], axis: usize) -> Vec<f64> {
    p.iter().map(|q| q[axis]).collect()
}

/// det(P, Q) of two Bézier vector polynomials as a Bernstein polynomial.
fn det_poly(p: &[DVec2], q: &[DVec2]) -> Vec<f64> {
    if p.is_empty() || q.is_empty() {
        return vec![0.0];
    }
    let a = bernstein::mul(&component(p, 0), &component(q, 1));
    let b = bernstein::mul(&component(p, 1), &component(q, 0));
    a.iter().zip(&b).map(|(x, y)| x - y).collect()
}

/// D(u) = det(f'(u), f''(u)) of a Bézier as a Bernstein polynomial on [0, 1] (of degree
/// 2n − 3 for degree n; for a cubic from [`cubic_d_and_n`]).
pub fn inflection_polynomial(b: &Bezier) -> Vec<f64> {
    if let Some((d, _, _)) = cubic_d_and_n(b) {
        return d.to_vec();
    }
    det_poly(&b.derivative_points(1), &b.derivative_points(2))
}

/// Power-form coefficients (lowest first) of degree ≤ 3 to Bernstein coefficients of degree 3
/// on [0, 1]: b_k = Σ_{i ≤ k} C(k, i) / C(3, i) c_i.
fn power3_to_bernstein(c: [f64; 4]) -> [f64; 4] {
    [
        c[0],
        c[0] + c[1] / 3.0,
        c[0] + 2.0 * c[1] / 3.0 + c[2] / 3.0,
        c[0] + c[1] + c[2] + c[3],
    ]
}

/// For a cubic Bézier, D = det(f', f'') and the sextactic numerator N = 3 Q' D − 8 D' Q (module
/// docs) in closed form, as degree-3 Bernstein coefficients, with the size of N's cancelling
/// terms (as in [`sextactic_polynomial_and_scale`]). With f = a₀ + a₁u + a₂u² + a₃u³ and
/// [x, y] = det(x, y): D = d₀ + d₁u + d₂u² with d₀ = 2[a₁, a₂], d₁ = 6[a₁, a₃],
/// d₂ = 6[a₂, a₃]; E = det(f'', f''') = 12[a₂, a₃] = 2d₂ is constant, so
/// Q = 9DE + 3DD'' − 5D'² = 24d₂D − 5D'² = q₀ + q₁u + q₂u² with q₀ = 24d₂d₀ − 5d₁²,
/// q₁ = 4d₁d₂, q₂ = 4d₂²; and N is a cubic (its u³ coefficient 6q₂d₂ − 16d₂q₂). The general
/// route multiplies Bernstein polynomials of degree 6 with allocations; this one is what the
/// pencil's and the glyphs' many cubic segments need. `None` for other degrees.
fn cubic_d_and_n(b: &Bezier) -> Option<([f64; 4], [f64; 4], f64)> {
    let [p0, p1, p2, p3] = *b.points() else {
        return None;
    };
    let a1 = 3.0 * (p1 - p0);
    let a2 = 3.0 * (p2 - 2.0 * p1 + p0);
    let a3 = p3 - 3.0 * p2 + 3.0 * p1 - p0;
    let (d0, d1, d2) = (2.0 * det(a1, a2), 6.0 * det(a1, a3), 6.0 * det(a2, a3));
    let (q0, q1, q2) = (24.0 * d2 * d0 - 5.0 * d1 * d1, 4.0 * d1 * d2, 4.0 * d2 * d2);
    // 3 Q' D and 8 D' Q, power form.
    let t1 = [
        3.0 * q1 * d0,
        3.0 * (q1 * d1 + 2.0 * q2 * d0),
        3.0 * (q1 * d2 + 2.0 * q2 * d1),
        6.0 * q2 * d2,
    ];
    let t2 = [
        8.0 * d1 * q0,
        8.0 * (d1 * q1 + 2.0 * d2 * q0),
        8.0 * (d1 * q2 + 2.0 * d2 * q1),
        16.0 * d2 * q2,
    ];
    let dn = power3_to_bernstein([d0, d1, d2, 0.0]);
    let b1 = power3_to_bernstein(t1);
    let b2 = power3_to_bernstein(t2);
    let n = [b1[0] - b2[0], b1[1] - b2[1], b1[2] - b2[2], b1[3] - b2[3]];
    let m = |p: &[f64]| p.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let size = m(&b1) + m(&b2) + m(&dn).powi(3);
    Some((dn, n, size))
}

/// The numerator N(u) = 3 Q' D − 8 D' Q of dk/dt (see the module docs) as a Bernstein polynomial.
pub fn sextactic_polynomial(b: &Bezier) -> Vec<f64> {
    sextactic_polynomial_and_scale(b).0
}

/// N and the size of the two terms that cancel in it (max |coefficient| of 3Q'D plus that of
/// 8D'Q and max|D|³). N small against it means N ≡ 0 up to rounding: a conic arc, every point sextactic.
fn sextactic_polynomial_and_scale(b: &Bezier) -> (Vec<f64>, f64) {
    let d = inflection_polynomial(b);
    let d1 = bernstein::deriv(&d);
    let d2 = bernstein::deriv(&d1);
    let d3 = bernstein::deriv(&d2);
    let e = det_poly(&b.derivative_points(2), &b.derivative_points(3));
    let e1 = bernstein::deriv(&e);
    use bernstein::{add, mul, scale};
    let q = add(
        &add(&scale(&mul(&d, &e), 9.0), &scale(&mul(&d, &d2), 3.0)),
        &scale(&mul(&d1, &d1), -5.0),
    );
    let q1 = add(
        &add(
            &scale(&add(&mul(&d1, &e), &mul(&d, &e1)), 9.0),
            &scale(&add(&mul(&d1, &d2), &mul(&d, &d3)), 3.0),
        ),
        &scale(&mul(&d1, &d2), -10.0),
    );
    let t1 = scale(&mul(&q1, &d), 3.0);
    let t2 = scale(&mul(&d1, &q), -8.0);
    let m = |p: &[f64]| p.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    // N has the units of D³: rounding noise on a conic arc is tiny against max|D|³.
    let size = m(&t1) + m(&t2) + m(&d).powi(3);
    (add(&t1, &t2), size)
}

fn grid_sign_changes(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> Vec<f64> {
    let mut out = Vec::new();
    let h = (b - a) / n as f64;
    let mut t_prev = a;
    let mut f_prev = f(a);
    for i in 1..=n {
        let t = if i == n { b } else { a + h * i as f64 };
        let ft = f(t);
        if f_prev.is_finite() && ft.is_finite() {
            if f_prev == 0.0 && i == 1 {
                // A zero at the start of the piece is a piece end, not reported here.
            } else if ft == 0.0 && i < n {
                out.push(t);
            } else if f_prev != 0.0
                && (ft > 0.0) != (f_prev > 0.0)
                && ft != 0.0
                && let Some(r) = bracketed_root(&f, t_prev, t, ROOT_TOL * (b - a).abs().max(1.0))
                // A sign change through a pole (|f| large at the "root") is not a zero.
                && f(r).abs() <= 1e-6 * f_prev.abs().max(ft.abs())
            {
                out.push(r);
            }
        }
        t_prev = t;
        f_prev = ft;
    }
    out
}

fn smooth_pieces(c: &impl ParamCurve) -> Vec<(f64, f64)> {
    let (a, b) = c.domain();
    let mut cuts: Vec<f64> = c.breaks().into_iter().filter(|&t| t > a && t < b).collect();
    cuts.sort_by(f64::total_cmp);
    let mut out = Vec::new();
    let mut lo = a;
    for t in cuts {
        out.push((lo, t));
        lo = t;
    }
    out.push((lo, b));
    out
}

fn sorted_unique(mut v: Vec<f64>, eps: f64) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    let mut out: Vec<f64> = Vec::with_capacity(v.len());
    for t in v {
        if out.last().is_none_or(|&l| t - l > eps) {
            out.push(t);
        }
    }
    out
}

/// Parameters where f' = 0 (cusps and other singular points), sorted. For polynomial pieces the
/// common roots of x'(u) and y'(u); for other curves local minima of |f'| that vanish to 1e-9 of
/// the curve's typical speed.
pub fn cusps(c: &impl ParamCurve) -> Vec<f64> {
    let mut out = Vec::new();
    if let Some(pieces) = c.bernstein_pieces() {
        for (b, t0, t1) in pieces {
            let h = b.derivative_points(1);
            let scale = h.iter().fold(0.0f64, |m, p| m.max(p.length()));
            if scale == 0.0 {
                continue;
            }
            // f' = 0 needs both components to vanish: a component whose Bernstein coefficients
            // all have one strict sign never does (convex hull property).
            let hx = component(&h, 0);
            let hy = component(&h, 1);
            let one_sign = |c: &[f64]| c.iter().all(|&v| v > 0.0) || c.iter().all(|&v| v < 0.0);
            if one_sign(&hx) || one_sign(&hy) {
                continue;
            }
            let cand = if bernstein::is_zero(&hx) {
                bernstein::roots_in_unit(&hy, ROOT_TOL)
            } else {
                bernstein::roots_in_unit(&hx, ROOT_TOL)
            };
            for u in cand {
                if de_len(&h, u) <= 1e-9 * scale {
                    out.push(t0 + u * (t1 - t0));
                }
            }
        }
    } else {
        for (a, b) in smooth_pieces(c) {
            let n = GRID_SAMPLES;
            let h = (b - a) / n as f64;
            let speed: Vec<f64> = (0..=n)
                .map(|i| c.deriv(a + h * i as f64).length())
                .collect();
            let typical = speed
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .fold(0.0, f64::max);
            for i in 1..n {
                if speed[i] <= speed[i - 1] && speed[i] <= speed[i + 1] {
                    // Golden refine the minimum of |f'| on [t_{i−1}, t_{i+1}].
                    let (t, v, _) = super::numeric::golden_section(
                        |t| c.deriv(t).length(),
                        a + h * (i - 1) as f64,
                        a + h * (i + 1) as f64,
                        1e-14 * (b - a),
                    );
                    if v <= 1e-9 * typical {
                        out.push(t);
                    }
                }
            }
        }
    }
    sorted_unique(out, 1e-12)
}

fn de_len(h: &[DVec2], u: f64) -> f64 {
    super::bezier::de_casteljau(h, u).length()
}

/// All inflections: parameters where det(f', f'') changes sign (Käferböck 4.4, GPV section 6),
/// sorted. Zeros at singular points (cusps) are excluded; a straight piece (D ≡ 0) has none.
pub fn inflections(c: &impl ParamCurve) -> Vec<f64> {
    let (ta, tb) = c.domain();
    let mut out = Vec::new();
    if let Some(pieces) = c.bernstein_pieces() {
        let mut prev_end_sign: Option<f64> = None;
        for (b, t0, t1) in &pieces {
            let d = inflection_polynomial(b);
            let scale = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let (lo, hi) = b.control_box();
            // D scales like length²: compare with the squared size of the control polygon.
            if scale <= 1e-14 * (hi - lo).length_squared() {
                prev_end_sign = None;
                continue;
            }
            for u in bernstein::sign_change_roots(&d, ROOT_TOL) {
                if u > 0.0 && u < 1.0 {
                    out.push(t0 + u * (t1 - t0));
                }
            }
            // Curvature sign change across a joint.
            let start = d
                .iter()
                .copied()
                .find(|&x| x.abs() > 1e-14 * scale)
                .unwrap_or(0.0);
            if let Some(s) = prev_end_sign
                && s * start < 0.0
            {
                out.push(*t0);
            }
            prev_end_sign = d.iter().rev().copied().find(|&x| x.abs() > 1e-14 * scale);
        }
    } else {
        for (a, b) in smooth_pieces(c) {
            out.extend(grid_sign_changes(
                |t| {
                    let d = c.derivs(t, 2);
                    det(d[1], d[2])
                },
                a,
                b,
                GRID_SAMPLES,
            ));
        }
    }
    let cusp = cusps(c);
    let span = (tb - ta).abs();
    out.retain(|&t| t > ta && t < tb && cusp.iter().all(|&s| (s - t).abs() > 1e-9 * span));
    sorted_unique(out, 1e-12 * span)
}

/// All sextactic points: parameters where dk/dr changes sign (the osculating conic has 6-point
/// contact; Ghosh–Petitjean–Vegter section 2.5), away from inflections and cusps, sorted.
pub fn sextactic_points(c: &impl ParamCurve) -> Vec<f64> {
    let (ta, tb) = c.domain();
    let span = (tb - ta).abs();
    let mut out = Vec::new();
    if let Some(pieces) = c.bernstein_pieces() {
        for (b, t0, t1) in &pieces {
            let (d, n, size) = match cubic_d_and_n(b) {
                Some((d, n, size)) => (d.to_vec(), n.to_vec(), size),
                None => {
                    let (n, size) = sextactic_polynomial_and_scale(b);
                    (inflection_polynomial(b), n, size)
                }
            };
            let dscale = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let nmax = n.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            if dscale == 0.0 || nmax <= 1e-10 * size {
                continue;
            }
            for u in bernstein::sign_change_roots(&n, ROOT_TOL) {
                if u > 0.0 && u < 1.0 && bernstein::eval(&d, u).abs() > 1e-10 * dscale {
                    out.push(t0 + u * (t1 - t0));
                }
            }
        }
    } else {
        for (a, b) in smooth_pieces(c) {
            // A conic arc (dk/dr ≡ 0 to rounding, measured against κ², which has the units of
            // dk/dr) has every point sextactic: report none.
            let probe = (0..=64).map(|i| a + (b - a) * i as f64 / 64.0);
            let (mut dk_max, mut kap2_max) = (0.0f64, 0.0f64);
            for t in probe {
                let d = c.derivs(t, 5);
                let v = affine_local(&d).dk_dr;
                if v.is_finite() {
                    dk_max = dk_max.max(v.abs());
                }
                let kap = super::invariants::euclidean_curvature_derivs(&d).0;
                if kap.is_finite() {
                    kap2_max = kap2_max.max(kap * kap);
                }
            }
            if dk_max <= 1e-9 * kap2_max {
                continue;
            }
            out.extend(grid_sign_changes(
                |t| affine_local(&c.derivs(t, 5)).dk_dr,
                a,
                b,
                GRID_SAMPLES,
            ));
        }
        // Sign changes of dk/dr through the pole at an inflection are not sextactic points.
        let infl = inflections(c);
        out.retain(|&t| infl.iter().all(|&s| (s - t).abs() > 1e-6 * span));
    }
    let cusp = cusps(c);
    out.retain(|&t| t > ta && t < tb && cusp.iter().all(|&s| (s - t).abs() > 1e-9 * span));
    sorted_unique(out, 1e-12 * span)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form for cubics against the general route (products of Bernstein
    /// polynomials of degree 6): the same polynomials D and N, value by value.
    #[test]
    fn cubic_closed_form_matches_the_bernstein_products() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 200.0 - 100.0
        };
        for _ in 0..200 {
            let pts: Vec<DVec2> = (0..4).map(|_| DVec2::new(next(), next())).collect();
            let Ok(b) = Bezier::new(pts) else { continue };
            let (d, n, size) = cubic_d_and_n(&b).expect("a cubic");
            let d_gen = det_poly(&b.derivative_points(1), &b.derivative_points(2));
            let (n_gen, size_gen) = sextactic_polynomial_and_scale(&b);
            let dmax = d_gen.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for i in 0..=20 {
                let u = i as f64 / 20.0;
                let (dv, dg) = (bernstein::eval(&d, u), bernstein::eval(&d_gen, u));
                assert!((dv - dg).abs() <= 1e-12 * dmax, "D at {u}: {dv} vs {dg}");
                let (nv, ng) = (bernstein::eval(&n, u), bernstein::eval(&n_gen, u));
                assert!(
                    (nv - ng).abs() <= 1e-11 * size_gen,
                    "N at {u}: {nv} vs {ng}"
                );
            }
            assert!(size > 0.1 * size_gen && size < 10.0 * size_gen);
        }
    }
}

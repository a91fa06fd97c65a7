//! Euclidean and affine differential invariants of a smooth [`ParamCurve`].
//!
//! Notation: f' = df/dt for the curve's own parameter t; D = det(f', f''), E = det(f'', f''');
//! φ = D^(1/3) with the **real** cube root (so both orientations work: φ < 0 on clockwise arcs);
//! r is affine arc length (dr/dt = φ), s Euclidean arc length. Where a quantity is undefined
//! (f' = 0, or D = 0 for affine quantities) the functions return `None` or a non-finite value as
//! documented; they never panic.

use glam::DVec2;

use super::conic::{Conic, ConicKind};
use super::curve::{Derivs, ParamCurve, det};
use super::numeric::integrate;

/// The default relative accuracy of arc length integrals.
pub const DEFAULT_ACCURACY: f64 = 1e-12;

/// Signed Euclidean curvature κ = det(f', f'') / |f'|³ (positive where the curve turns left).
/// NaN where f' = 0.
pub fn euclidean_curvature(c: &impl ParamCurve, t: f64) -> f64 {
    let d = c.derivs(t, 2);
    det(d[1], d[2]) / d[1].length().powi(3)
}

/// Euclidean curvature and its derivatives with respect to arc length: (κ, dκ/ds, d²κ/ds²), from
/// derivatives up to order 4 by the chain rule (v = |f'|):
/// κ = D/v³, κ_s = κ'/v, κ_ss = κ''/v² − κ' v'/v³.
pub fn euclidean_curvature_derivs(d: &Derivs) -> (f64, f64, f64) {
    let (f1, f2, f3, f4) = (d[1], d[2], d[3], d[4]);
    let g = f1.dot(f1);
    let g1 = 2.0 * f1.dot(f2);
    let g2 = 2.0 * (f2.dot(f2) + f1.dot(f3));
    let v = g.sqrt();
    let v1 = g1 / (2.0 * v);
    let v2 = (g2 - 2.0 * v1 * v1) / (2.0 * v);
    let dd = det(f1, f2);
    let dd1 = det(f1, f3);
    let dd2 = det(f2, f3) + det(f1, f4);
    let v3 = v * v * v;
    let k = dd / v3;
    let k1 = dd1 / v3 - 3.0 * dd * v1 / (v3 * v);
    let k2 = dd2 / v3 - 6.0 * dd1 * v1 / (v3 * v) - 3.0 * dd * v2 / (v3 * v)
        + 12.0 * dd * v1 * v1 / (v3 * v * v);
    (k, k1 / v, k2 / (v * v) - k1 * v1 / (v3))
}

/// dκ/ds at t.
pub fn euclidean_curvature_ds(c: &impl ParamCurve, t: f64) -> f64 {
    euclidean_curvature_derivs(&c.derivs(t, 4)).1
}

/// Unit tangent f'/|f'| (NaN where f' = 0).
pub fn unit_tangent(c: &impl ParamCurve, t: f64) -> DVec2 {
    let d = c.deriv(t);
    d / d.length()
}

/// Unit normal: the tangent turned by +90° (the curve's left); the centre of curvature is
/// f + N/κ with signed κ.
pub fn unit_normal(c: &impl ParamCurve, t: f64) -> DVec2 {
    unit_tangent(c, t).perp()
}

/// The Euclidean evolute point (centre of curvature) f + N/κ; `None` where κ = 0 or f' = 0.
pub fn euclidean_evolute(c: &impl ParamCurve, t: f64) -> Option<DVec2> {
    let d = c.derivs(t, 2);
    let v = d[1].length();
    let k = det(d[1], d[2]) / (v * v * v);
    (k.is_finite() && k != 0.0).then(|| d[0] + d[1].perp() / v / k)
}

/// One tooth of a curvature comb: the point, the unit normal and κ (the app scales the tooth).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CombTooth {
    /// Curve parameter.
    pub t: f64,
    /// Curve point.
    pub point: DVec2,
    /// Unit normal (left).
    pub normal: DVec2,
    /// Signed curvature.
    pub kappa: f64,
}

/// Curvature comb data at `n + 1` parameters uniform on the domain (teeth where f' = 0 are
/// omitted). The tooth tip drawn by the editor is `point − scale · κ · normal`.
pub fn curvature_comb(c: &impl ParamCurve, n: usize) -> Vec<CombTooth> {
    let (a, b) = c.domain();
    let n = n.max(1);
    (0..=n)
        .filter_map(|i| {
            let t = a + (b - a) * i as f64 / n as f64;
            let d = c.derivs(t, 2);
            let v = d[1].length();
            if v == 0.0 || !v.is_finite() {
                return None;
            }
            Some(CombTooth {
                t,
                point: d[0],
                normal: d[1].perp() / v,
                kappa: det(d[1], d[2]) / (v * v * v),
            })
        })
        .collect()
}

/// Split [t0, t1] at the curve's `breaks()` (and the extra points given) for integration.
fn pieces(c: &impl ParamCurve, t0: f64, t1: f64, extra: &[f64]) -> Vec<(f64, f64)> {
    let (lo, hi) = (t0.min(t1), t0.max(t1));
    let mut cuts: Vec<f64> = c
        .breaks()
        .into_iter()
        .chain(extra.iter().copied())
        .filter(|&t| t > lo && t < hi)
        .collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let mut out = Vec::with_capacity(cuts.len() + 1);
    let mut a = lo;
    for t in cuts {
        out.push((a, t));
        a = t;
    }
    out.push((a, hi));
    out
}

/// Euclidean arc length ∫ |f'| dt from t0 to t1 (negative if t1 < t0), adaptive Gauss–Legendre
/// split at the curve's breaks, to relative accuracy `tol`.
pub fn arc_length(c: &impl ParamCurve, t0: f64, t1: f64, tol: f64) -> f64 {
    let s: f64 = pieces(c, t0, t1, &[])
        .iter()
        .map(|&(a, b)| integrate(|t| c.deriv(t).length(), a, b, tol, 0.0))
        .sum();
    if t1 < t0 { -s } else { s }
}

/// The affine arc length element dr/dt = φ = det(f', f'')^(1/3) (real cube root: negative on
/// clockwise arcs, zero at inflections).
pub fn affine_arc_length_element(c: &impl ParamCurve, t: f64) -> f64 {
    let d = c.derivs(t, 2);
    det(d[1], d[2]).cbrt()
}

/// Signed affine arc length ∫ det(f', f'')^(1/3) dt from t0 to t1 (Käferböck section 2.2;
/// Ghosh–Petitjean–Vegter (2.3)), adaptive Gauss–Legendre split at breaks and inflections
/// (where the integrand has a cube-root kink), to relative accuracy `tol` on smooth pieces.
/// Across an inflection the signed integrand changes sign; see [`total_affine_arc_length`].
pub fn affine_arc_length(c: &impl ParamCurve, t0: f64, t1: f64, tol: f64) -> f64 {
    let infl = super::critical::inflections(c);
    let s: f64 = pieces(c, t0, t1, &infl)
        .iter()
        .map(|&(a, b)| integrate(|t| affine_arc_length_element(c, t), a, b, tol, 0.0))
        .sum();
    if t1 < t0 { -s } else { s }
}

/// ∫ |det(f', f'')|^(1/3) dt (Käferböck section 4.4's S̃): the affine length with every
/// inflection-free piece counted positive.
pub fn total_affine_arc_length(c: &impl ParamCurve, t0: f64, t1: f64, tol: f64) -> f64 {
    let infl = super::critical::inflections(c);
    pieces(c, t0, t1, &infl)
        .iter()
        .map(|&(a, b)| integrate(|t| affine_arc_length_element(c, t).abs(), a, b, tol, 0.0))
        .sum()
}

/// The quantities of Prop. 2.3 at one parameter, from derivatives up to order 5.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AffineLocal {
    /// φ = D^(1/3) (real cube root).
    pub phi: f64,
    /// Affine curvature k.
    pub k: f64,
    /// dk/dr (derivative with respect to affine arc length); NaN if not requested.
    pub dk_dr: f64,
    /// Affine tangent t = f'/φ.
    pub tangent: DVec2,
    /// Affine normal n = dt/dr = f''/φ² − f' φ̇/φ³.
    pub normal: DVec2,
}

/// Affine curvature by Ghosh–Petitjean–Vegter Prop. 2.3, k = [f'', f''']/φ⁵ + (φ̈ φ − 3 φ̇²)/φ⁴,
/// with φ = D^(1/3), φ̇ = D'/(3φ²), φ̈ = D''/(3φ²) − 2 D' φ̇/(3φ³) (D' = [f', f'''],
/// D'' = [f'', f'''] + [f', f⁗]). NaN at inflections (D = 0) and where f' = 0.
pub fn affine_curvature_prop_2_3(d: &Derivs) -> f64 {
    let dd = det(d[1], d[2]);
    let dd1 = det(d[1], d[3]);
    let e = det(d[2], d[3]);
    let dd2 = e + det(d[1], d[4]);
    let phi = dd.cbrt();
    let p2 = phi * phi;
    let phi1 = dd1 / (3.0 * p2);
    let phi2 = dd2 / (3.0 * p2) - 2.0 * dd1 * phi1 / (3.0 * p2 * phi);
    e / (p2 * p2 * phi) + (phi2 * phi - 3.0 * phi1 * phi1) / (p2 * p2)
}

/// The affine invariants at t: φ, k, dk/dr, affine tangent and normal. With Q = 9DE + 3DD'' − 5D'²
/// (so that k = Q/(9 φ⁸), Prop. 2.3 rewritten in D), dk/dt = (Q' − 8 Q D'/(3D))/(9 φ⁸) and
/// dk/dr = (dk/dt)/φ, where Q' = 9(D'E + DE') + 3(D'D'' + DD''') − 10 D'D'', E' = [f'', f⁗],
/// D''' = 2[f'', f⁗] + [f', f⁽⁵⁾]. Values are non-finite at inflections and where f' = 0.
#[inline]
pub fn affine_local(d: &Derivs) -> AffineLocal {
    let dd = det(d[1], d[2]);
    let dd1 = det(d[1], d[3]);
    let e = det(d[2], d[3]);
    let e1 = det(d[2], d[4]);
    let dd2 = e + det(d[1], d[4]);
    let dd3 = 2.0 * e1 + det(d[1], d[5]);
    let phi = dd.cbrt();
    let p2 = phi * phi;
    let p8 = p2 * p2 * p2 * p2;
    let q = 9.0 * dd * e + 3.0 * dd * dd2 - 5.0 * dd1 * dd1;
    let q1 = 9.0 * (dd1 * e + dd * e1) + 3.0 * (dd1 * dd2 + dd * dd3) - 10.0 * dd1 * dd2;
    let k = q / (9.0 * p8);
    let dk_dt = (q1 - 8.0 * q * dd1 / (3.0 * dd)) / (9.0 * p8);
    let phi1 = dd1 / (3.0 * p2);
    AffineLocal {
        phi,
        k,
        dk_dr: dk_dt / phi,
        tangent: d[1] / phi,
        normal: d[2] / p2 - d[1] * (phi1 / (p2 * phi)),
    }
}

/// Affine curvature k at t (Prop. 2.3). NaN at inflections and singular points.
pub fn affine_curvature(c: &impl ParamCurve, t: f64) -> f64 {
    affine_local(&c.derivs(t, 4)).k
}

/// dk/dr at t: the derivative of affine curvature with respect to affine arc length.
pub fn affine_curvature_dr(c: &impl ParamCurve, t: f64) -> f64 {
    affine_local(&c.derivs(t, 5)).dk_dr
}

/// Affine tangent f'/φ and affine normal at t (Ghosh–Petitjean–Vegter (2.7), (2.9)).
pub fn affine_frame(c: &impl ParamCurve, t: f64) -> (DVec2, DVec2) {
    let a = affine_local(&c.derivs(t, 4));
    (a.tangent, a.normal)
}

/// The smooth affine evolute point f + n/k (the centre of the osculating conic); `None` where
/// k = 0 (the centre is ideal: the osculating conic is a parabola) or undefined.
pub fn smooth_affine_evolute(c: &impl ParamCurve, t: f64) -> Option<DVec2> {
    let d = c.derivs(t, 4);
    let a = affine_local(&d);
    (a.k.is_finite() && a.k != 0.0 && a.normal.is_finite()).then(|| d[0] + a.normal / a.k)
}

/// The osculating conic at t (5-point contact): in the affine frame (p; t, n) at the point the
/// curve is y = x²/2 + k x⁴/8 + O(x⁵) (Ghosh–Petitjean–Vegter Lemma 2.2), and the conic
/// X² + k Y² − 2Y = 0 has the same expansion; its centre p + n/k lies on the affine evolute and
/// its affine curvature is k. `None` at inflections and singular points.
pub fn osculating_conic(c: &impl ParamCurve, t: f64) -> Option<(Conic, ConicKind)> {
    let d = c.derivs(t, 4);
    let a = affine_local(&d);
    if !(a.k.is_finite() && a.tangent.is_finite() && a.normal.is_finite()) {
        return None;
    }
    let local = Conic::new(1.0, 0.0, a.k, 0.0, -1.0, 0.0);
    let map =
        glam::DAffine2::from_mat2_translation(glam::DMat2::from_cols(a.tangent, a.normal), d[0]);
    let conic = local.transformed(&map)?.normalized();
    // |k| below 1e-9 κ^(4/3) (the same units) is a parabola up to rounding.
    let kappa = det(d[1], d[2]) / d[1].length().powi(3);
    let kind = if a.k.abs() <= 1e-9 * kappa.abs().powf(4.0 / 3.0) {
        ConicKind::Parabola
    } else if a.k > 0.0 {
        ConicKind::Ellipse
    } else {
        ConicKind::Hyperbola
    };
    Some((conic, kind))
}

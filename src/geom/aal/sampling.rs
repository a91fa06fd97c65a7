//! Curve evaluation for the affine arc length polyline (a fast path for Bézier pieces:
//! det(f', f'') in Bernstein form) and the affine arc length tables r(t) = ∫ det(f', f'')^(1/3) dt
//! that place the samples p_j uniformly in affine arc length (Käferböck 4.1, preprocessing;
//! Ghosh–Petitjean–Vegter §2.1 for the affine arc length of a general curve).

// `!(x > 0.0)` and friends are deliberate here: they are also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec2;

use super::super::bezier::{Bezier, de_casteljau};
use super::super::curve::{ParamCurve, det};
use super::super::error::{Degenerate, GeomError, NonFinite};
use super::super::numeric::tolerance::SIZE_ROUNDING;
use super::super::numeric::{CumulativeIntegral, cbrt};
use super::SamplingMode;

pub(super) struct BezPiece {
    t0: f64,
    t1: f64,
    pts: Vec<DVec2>,
    d1: Vec<DVec2>,
    /// det(f'(u), f''(u)) in Bernstein form (parameter u of the piece), each coefficient
    /// multiplied by its binomial C(m, i) for the Bernstein–Horner evaluation.
    dd: Vec<f64>,
}

/// Σ c_i B_{i,m}(u) from `cb[i] = c_i C(m, i)` by the Bernstein–Horner scheme: for u ≤ 1/2,
/// (1 − u)^m Σ cb_i s^i with s = u / (1 − u); for u > 1/2 the mirrored sum in (1 − u)/u. All
/// weights are positive, so it is as stable as de Casteljau at O(m) cost.
#[inline]
fn bernstein_horner(cb: &[f64], u: f64) -> f64 {
    let m = cb.len() - 1;
    if u <= 0.5 {
        let w = 1.0 - u;
        let s = u / w;
        let mut acc = cb[m];
        for i in (0..m).rev() {
            acc = acc.mul_add(s, cb[i]);
        }
        acc * w.powi(m as i32)
    } else {
        let s = (1.0 - u) / u;
        let mut acc = cb[0];
        for &c in &cb[1..] {
            acc = acc.mul_add(s, c);
        }
        acc * u.powi(m as i32)
    }
}

pub(super) enum Eval<'a, C: ParamCurve + ?Sized> {
    Generic(&'a C),
    Bez(Vec<BezPiece>),
}

impl<'a, C: ParamCurve + ?Sized> Eval<'a, C> {
    /// The fast path where the curve has Bézier pieces, else the curve itself.
    pub(super) fn of(curve: &'a C) -> Self {
        match curve.bernstein_pieces() {
            Some(p) if !p.is_empty() => Eval::Bez(bez_pieces(p)),
            _ => Eval::Generic(curve),
        }
    }

    #[inline]
    fn piece(pieces: &[BezPiece], t: f64) -> &BezPiece {
        let i = pieces.partition_point(|p| p.t1 < t).min(pieces.len() - 1);
        &pieces[i]
    }

    #[inline]
    pub(super) fn point(&self, t: f64) -> DVec2 {
        match self {
            Eval::Generic(c) => c.derivs(t, 0)[0],
            Eval::Bez(ps) => {
                let p = Self::piece(ps, t);
                de_casteljau(&p.pts, (t - p.t0) / (p.t1 - p.t0))
            }
        }
    }

    /// f(t) and f'(t).
    #[inline]
    pub(super) fn point_deriv(&self, t: f64) -> (DVec2, DVec2) {
        match self {
            Eval::Generic(c) => {
                let d = c.derivs(t, 1);
                (d[0], d[1])
            }
            Eval::Bez(ps) => {
                let p = Self::piece(ps, t);
                let h = p.t1 - p.t0;
                let u = (t - p.t0) / h;
                (de_casteljau(&p.pts, u), de_casteljau(&p.d1, u) / h)
            }
        }
    }

    /// det(f'(t), f''(t)).
    #[inline]
    pub(super) fn det12(&self, t: f64) -> f64 {
        match self {
            Eval::Generic(c) => {
                let d = c.derivs(t, 2);
                det(d[1], d[2])
            }
            Eval::Bez(ps) => {
                let p = Self::piece(ps, t);
                let h = p.t1 - p.t0;
                bernstein_horner(&p.dd, (t - p.t0) / h) / (h * h * h)
            }
        }
    }

    /// The forward (side = +1, leaving t) or backward (side = −1, arriving at t) limit tangent
    /// direction: the first derivative that does not vanish, f^(m) · side^(m−1); "vanish" means
    /// |f^(m)| h^m ≤ [`SIZE_ROUNDING`] · size with h the typical sample step in t and `size` the curve's
    /// extent. `None` if the first three derivatives vanish.
    pub(super) fn tangent(curve: &C, t: f64, side: f64, h: f64, size: f64) -> Option<DVec2> {
        let d = curve.derivs(t, 3);
        let mut sgn = 1.0;
        for (m, dm) in d.iter().enumerate().take(4).skip(1) {
            let mag = dm.length() * h.powi(m as i32);
            if mag.is_finite() && mag > SIZE_ROUNDING * size {
                return Some(*dm * sgn);
            }
            sgn *= side;
        }
        None
    }
}

pub(super) fn bez_pieces(pieces: Vec<(Bezier, f64, f64)>) -> Vec<BezPiece> {
    pieces
        .into_iter()
        .map(|(b, t0, t1)| {
            let pts = b.points().to_vec();
            let d1 = b.derivative_points(1);
            let d2 = b.derivative_points(2);
            let dd = if d2.is_empty() {
                vec![0.0]
            } else {
                let x1: Vec<f64> = d1.iter().map(|p| p.x).collect();
                let y1: Vec<f64> = d1.iter().map(|p| p.y).collect();
                let x2: Vec<f64> = d2.iter().map(|p| p.x).collect();
                let y2: Vec<f64> = d2.iter().map(|p| p.y).collect();
                let a = super::super::bernstein::mul(&x1, &y2);
                let b = super::super::bernstein::mul(&y1, &x2);
                let m = a.len() - 1;
                a.iter()
                    .zip(&b)
                    .enumerate()
                    .map(|(i, (p, q))| (p - q) * super::super::bezier::binomial(m, i))
                    .collect()
            };
            BezPiece {
                t0,
                t1,
                pts,
                d1: if d1.is_empty() { vec![DVec2::ZERO] } else { d1 },
                dd,
            }
        })
        .collect()
}

/// Relative accuracy of the affine arc length tables (of the piece's total): far below the
/// O(h⁴) of the replacement curve, so the sample placement never limits κ^m.
const ARC_TABLE_REL_TOL: f64 = 1e-11;

/// The affine arc length table r(t) = ∫_{ta}^t det(f', f'')^(1/3) of the curve on [ta, tb]
/// ([`CumulativeIntegral`]), its first panels ending at the curve's breaks (segment joints, where
/// ∛|det(f', f'')| may have a kink or a jump).
pub(super) fn arc_table<C: ParamCurve + ?Sized>(
    ev: &Eval<'_, C>,
    ta: f64,
    tb: f64,
) -> Result<CumulativeIntegral, GeomError> {
    let breaks: Vec<f64> = match ev {
        Eval::Bez(ps) => ps.iter().map(|p| p.t0).collect(),
        Eval::Generic(c) => c.breaks(),
    };
    CumulativeIntegral::new(
        |t| cbrt(ev.det12(t).abs()),
        ta,
        tb,
        breaks,
        ARC_TABLE_REL_TOL,
    )
    .ok_or(GeomError::NonFinite(NonFinite::Computed(
        "det(f', f'') is not finite on the curve",
    )))
}

/// The sample parameters t_0..t_N over the pieces [bounds_i, bounds_{i+1}] (Käferböck 4.1): each
/// piece gets sample arcs in proportion to its affine arc length (or parameter length, with
/// [`SamplingMode::Parameter`]), at least 3, placed uniformly in it; the bounds are samples.
/// Also the index of each bound among the samples.
pub(super) fn sample_params<C: ParamCurve + ?Sized>(
    ev: &Eval<'_, C>,
    sampling: SamplingMode,
    bounds: &[f64],
    samples: usize,
) -> Result<(Vec<f64>, Vec<usize>), GeomError> {
    let q = bounds.len() - 1;
    let mut tables = Vec::with_capacity(q);
    let mut weights = Vec::with_capacity(q);
    for i in 0..q {
        match sampling {
            SamplingMode::AffineArcLength => {
                let tab = arc_table(ev, bounds[i], bounds[i + 1])?;
                weights.push(tab.total());
                tables.push(Some(tab));
            }
            SamplingMode::Parameter => {
                weights.push(bounds[i + 1] - bounds[i]);
                tables.push(None);
            }
        }
    }
    let wsum: f64 = weights.iter().sum();
    if !wsum.is_finite() {
        return Err(NonFinite::Computed("the curve's affine arc length").into());
    }
    if wsum <= 0.0 {
        return Err(if is_single_point(ev, bounds[0], bounds[q]) {
            Degenerate::SinglePoint
        } else {
            Degenerate::Straight
        }
        .into());
    }
    let arcs = allocate(samples - 1, &weights, 3);
    let mut tt = Vec::with_capacity(samples);
    let mut boundary_idx = vec![0usize];
    for i in 0..q {
        let (a, b) = (bounds[i], bounds[i + 1]);
        let m = arcs[i];
        if i == 0 {
            tt.push(a);
        }
        for k in 1..=m {
            let t = if k == m {
                b
            } else {
                // A straight piece (affine arc length 0, e.g. a cubic written as a line with
                // its handles on its ends) has nothing to invert: uniform in the parameter.
                match &tables[i] {
                    Some(tab) if tab.total() > 0.0 => tab.invert(tab.total() * k as f64 / m as f64),
                    _ => a + (b - a) * k as f64 / m as f64,
                }
            };
            tt.push(t);
        }
        boundary_idx.push(tt.len() - 1);
    }
    Ok((tt, boundary_idx))
}

/// Whether the curve on [ta, tb] is one point: 65 samples within rounding of the first
/// ([`SIZE_ROUNDING`] of its coordinates' size).
fn is_single_point<C: ParamCurve + ?Sized>(ev: &Eval<'_, C>, ta: f64, tb: f64) -> bool {
    let p0 = ev.point(ta);
    let tol = SIZE_ROUNDING * p0.abs().max_element();
    (1..=64).all(|i| (ev.point(ta + (tb - ta) * f64::from(i) / 64.0) - p0).length() <= tol)
}

/// Splits `total` items over weights, each at least `min` (largest remainders).
fn allocate(total: usize, weights: &[f64], min: usize) -> Vec<usize> {
    let q = weights.len();
    let free = total - min * q;
    let wsum: f64 = weights.iter().sum();
    let ideal: Vec<f64> = weights.iter().map(|w| free as f64 * w / wsum).collect();
    let mut out: Vec<usize> = ideal.iter().map(|x| x.floor() as usize).collect();
    let mut rest = free - out.iter().sum::<usize>();
    let mut order: Vec<usize> = (0..q).collect();
    order.sort_by(|&a, &b| (ideal[b] - ideal[b].floor()).total_cmp(&(ideal[a] - ideal[a].floor())));
    for &i in &order {
        if rest == 0 {
            break;
        }
        out[i] += 1;
        rest -= 1;
    }
    out.iter().map(|x| x + min).collect()
}

#[cfg(test)]
mod tests {
    use super::super::tests::ellipse;
    use super::*;

    #[test]
    fn bernstein_horner_matches_de_casteljau() {
        let c: Vec<f64> = (0..14)
            .map(|i| ((i * 7 % 5) as f64 - 2.0) * (1.0 + 0.1 * i as f64))
            .collect();
        let m = c.len() - 1;
        let cb: Vec<f64> = c
            .iter()
            .enumerate()
            .map(|(i, x)| x * crate::geom::bezier::binomial(m, i))
            .collect();
        let scale = c.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for k in 0..=100 {
            let u = k as f64 / 100.0;
            let want = crate::geom::bernstein::eval(&c, u);
            assert!(
                (bernstein_horner(&cb, u) - want).abs() < 1e-13 * scale,
                "{u}"
            );
        }
    }

    /// A G1 path of three parabolic arcs with curvature jumps at the joints (t = 1, 2: inside
    /// 8 uniform panels of [0, 3]): the panels start at the joints, so the table stays small, and its total is the closed form Σ ∛det(f', f'')
    /// (constant on a parabola: for the quadratic P0 P1 P2 it is 4 [P1 − P0, P2 − P1]).
    #[test]
    fn arc_table_panels_start_at_the_joints() {
        let v = DVec2::new;
        let q1 = [v(0.0, 0.0), v(1.0, 0.0), v(2.0, 1.0)];
        let q2 = [v(2.0, 1.0), v(4.0, 3.0), v(4.0, 7.0)];
        let q3 = [v(4.0, 7.0), v(4.0, 11.0), v(1.0, 12.0)];
        let path = crate::geom::path::Path::from_beziers(
            [q1, q2, q3]
                .iter()
                .map(|q| Bezier::new(q.to_vec()).expect("quadratic"))
                .collect(),
            false,
        )
        .expect("path");
        let want: f64 = [q1, q2, q3]
            .iter()
            .map(|q| (4.0 * det(q[1] - q[0], q[2] - q[1])).cbrt())
            .sum();
        let pieces = path.bernstein_pieces().expect("pieces");
        let ev: Eval<'_, crate::geom::path::Path> = Eval::Bez(bez_pieces(pieces));
        let tab = arc_table(&ev, 0.0, 3.0).expect("table");
        assert!(
            (tab.total() - want).abs() < 1e-13 * want,
            "{} vs {want}",
            tab.total()
        );
        assert!(tab.panels() <= 16, "{} panels", tab.panels());
    }

    #[test]
    fn arc_table_of_ellipse_is_linear() {
        // det(f', f'') = ab: affine arc length (ab)^(1/3) (t − t0); inversion must be exact.
        let e = ellipse(3.0, 0.5, 0.2, 5.0);
        let ev: Eval<'_, _> = Eval::Generic(&e);
        let tab = arc_table(&ev, 0.2, 5.0).expect("table");
        let rate = 1.5f64.cbrt();
        assert!((tab.total() - rate * 4.8).abs() < 1e-13);
        for k in 1..10 {
            let t = tab.invert(tab.total() * k as f64 / 10.0);
            assert!((t - (0.2 + 0.48 * k as f64)).abs() < 1e-12, "{t}");
        }
    }

    #[test]
    fn arc_table_of_cubic_with_endpoint_inflection() {
        // f = (t, t³) on [0, 1]: det = 6 t, r(t) = 6^(1/3) · (3/4) t^(4/3).
        let c = Bezier::new(vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0 / 3.0, 0.0),
            DVec2::new(2.0 / 3.0, 0.0),
            DVec2::new(1.0, 1.0),
        ])
        .expect("valid");
        let ev: Eval<'_, Bezier> = Eval::Bez(bez_pieces(c.bernstein_pieces().expect("pieces")));
        let tab = arc_table(&ev, 0.0, 1.0).expect("table");
        let r = |t: f64| 6f64.cbrt() * 0.75 * t.powf(4.0 / 3.0);
        assert!(
            (tab.total() - r(1.0)).abs() < 1e-11,
            "{} vs {}",
            tab.total(),
            r(1.0)
        );
        for k in 1..10 {
            let t = tab.invert(r(1.0) * k as f64 / 10.0);
            let want = (k as f64 / 10.0).powf(0.75);
            assert!((t - want).abs() < 1e-9, "{t} vs {want}");
        }
    }
}

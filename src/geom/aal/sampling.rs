//! Curve evaluation for the affine arc length polyline (a fast path for Bézier pieces:
//! det(f', f'') in Bernstein form) and the affine arc length tables r(t) = ∫ det(f', f'')^(1/3) dt
//! that place the samples p_j uniformly in affine arc length (Käferböck 4.1, preprocessing;
//! Ghosh–Petitjean–Vegter §2.1 for the affine arc length of a general curve).

// `!(x > 0.0)` and friends are deliberate here: they are also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec2;

use super::super::bezier::{Bezier, de_casteljau};
use super::super::curve::{GeomError, ParamCurve, det};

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

impl<C: ParamCurve + ?Sized> Eval<'_, C> {
    fn piece(pieces: &[BezPiece], t: f64) -> &BezPiece {
        let i = pieces.partition_point(|p| p.t1 < t).min(pieces.len() - 1);
        &pieces[i]
    }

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
    /// |f^(m)| h^m ≤ 1e-12 · size with h the typical sample step in t and `size` the curve's
    /// extent. `None` if the first three derivatives vanish.
    pub(super) fn tangent(curve: &C, t: f64, side: f64, h: f64, size: f64) -> Option<DVec2> {
        let d = curve.derivs(t, 3);
        let mut sgn = 1.0;
        for (m, dm) in d.iter().enumerate().take(4).skip(1) {
            let mag = dm.length() * h.powi(m as i32);
            if mag.is_finite() && mag > 1e-12 * size {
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

// ---------------------------------------------------------------------------------------------
// Affine arc length tables: Gauss–Legendre panels with a Legendre interpolant of the density
// det(f', f'')^(1/3) on each panel, integrated exactly, for inverting r(t).

const GL_X: [f64; 8] = [
    -0.960_289_856_497_536_3,
    -0.796_666_477_413_626_7,
    -0.525_532_409_916_329,
    -0.183_434_642_495_649_8,
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const GL_W: [f64; 8] = [
    0.101_228_536_290_376_3,
    0.222_381_034_453_374_5,
    0.313_706_645_877_887_3,
    0.362_683_783_378_362,
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// (2k + 1)/(k + 1) and k/(k + 1) for the Legendre recurrence, k = 0..8.
const LEG_A: [f64; 8] = [
    1.0,
    1.5,
    5.0 / 3.0,
    1.75,
    1.8,
    11.0 / 6.0,
    13.0 / 7.0,
    1.875,
];
const LEG_B: [f64; 8] = [0.0, 0.5, 2.0 / 3.0, 0.75, 0.8, 5.0 / 6.0, 6.0 / 7.0, 0.875];
/// 1/(2k + 1), k = 0..8.
const LEG_INV: [f64; 8] = [
    1.0,
    1.0 / 3.0,
    0.2,
    1.0 / 7.0,
    1.0 / 9.0,
    1.0 / 11.0,
    1.0 / 13.0,
    1.0 / 15.0,
];

/// Legendre polynomials P_0..P_8 at x: (k + 1) P_{k+1} = (2k + 1) x P_k − k P_{k−1}.
fn legendre(x: f64) -> [f64; 9] {
    let mut p = [0.0; 9];
    p[0] = 1.0;
    p[1] = x;
    for k in 1..8 {
        p[k + 1] = LEG_A[k] * x * p[k] - LEG_B[k] * p[k - 1];
    }
    p
}

/// P_0..P_8 at the eight Gauss–Legendre nodes ([`legendre`] of each), computed once.
fn node_legendre() -> &'static [[f64; 9]; 8] {
    static NODES: std::sync::OnceLock<[[f64; 9]; 8]> = std::sync::OnceLock::new();
    NODES.get_or_init(|| GL_X.map(legendre))
}

#[derive(Clone, Copy)]
struct Panel {
    ta: f64,
    tb: f64,
    /// Affine arc length from the table's start to ta.
    ra: f64,
    /// Legendre coefficients of the density interpolant on [ta, tb] (x ∈ [−1, 1]).
    c: [f64; 8],
}

impl Panel {
    fn new<C: ParamCurve + ?Sized>(ev: &Eval<'_, C>, ta: f64, tb: f64) -> Self {
        let h = 0.5 * (tb - ta);
        let m = 0.5 * (ta + tb);
        let mut rho = [0.0; 8];
        for i in 0..8 {
            let v = super::super::numeric::cbrt(ev.det12(m + h * GL_X[i]).abs());
            rho[i] = if v.is_finite() { v } else { f64::NAN };
        }
        // c_k = (2k + 1)/2 Σ_i w_i ρ_i P_k(x_i), with P_k at the nodes computed once.
        let nodes = node_legendre();
        let mut c = [0.0; 8];
        for i in 0..8 {
            let wr = GL_W[i] * rho[i];
            for k in 0..8 {
                c[k] += wr * nodes[i][k];
            }
        }
        for (k, ck) in c.iter_mut().enumerate() {
            *ck *= (2.0 * k as f64 + 1.0) * 0.5;
        }
        Panel { ta, tb, ra: 0.0, c }
    }

    /// ∫ over the whole panel (GL quadrature = 2 c_0 · h).
    fn integral(&self) -> f64 {
        self.c[0] * (self.tb - self.ta)
    }

    /// ∫_{ta}^{ta + (x+1) h} of the interpolant, and the interpolant at x.
    fn partial(&self, x: f64) -> (f64, f64) {
        let p = legendre(x);
        let h = 0.5 * (self.tb - self.ta);
        let mut r = self.c[0] * (x + 1.0);
        let mut d = self.c[0];
        for k in 1..8 {
            r += self.c[k] * (p[k + 1] - p[k - 1]) * LEG_INV[k];
            d += self.c[k] * p[k];
        }
        (r * h, d)
    }
}

pub(super) struct ArcTable {
    panels: Vec<Panel>,
    pub(super) total: f64,
}

impl ArcTable {
    /// Adaptive panels on [ta, tb]. The first panels end at the curve's breaks (segment joints,
    /// where ∛|det(f', f'')| may have a kink or a jump that no polynomial panel resolves: a
    /// panel across one would be split 40 times), at least 8 of them.
    pub(super) fn new<C: ParamCurve + ?Sized>(
        ev: &Eval<'_, C>,
        ta: f64,
        tb: f64,
    ) -> Result<Self, GeomError> {
        let mut edges: Vec<f64> = match ev {
            Eval::Bez(ps) => ps.iter().map(|p| p.t0).collect(),
            Eval::Generic(c) => c.breaks(),
        };
        let eps = 1e-12 * (tb - ta).abs();
        edges.retain(|&t| t.is_finite() && t > ta + eps && t < tb - eps);
        edges.push(ta);
        edges.push(tb);
        edges.sort_by(f64::total_cmp);
        edges.dedup();
        let per = 8usize.div_ceil(edges.len() - 1);
        let mut stack: Vec<(Panel, usize)> = Vec::new();
        for w in edges.windows(2).rev() {
            for i in (0..per).rev() {
                let a = w[0] + (w[1] - w[0]) * i as f64 / per as f64;
                let b = if i + 1 == per {
                    w[1]
                } else {
                    w[0] + (w[1] - w[0]) * (i + 1) as f64 / per as f64
                };
                stack.push((Panel::new(ev, a, b), 0));
            }
        }
        let estimate: f64 = stack.iter().map(|(p, _)| p.integral().abs()).sum();
        if !estimate.is_finite() {
            return Err(GeomError::NonFinite(
                "det(f', f'') is not finite on the curve".into(),
            ));
        }
        let tol = 1e-11 * estimate;
        let mut panels = Vec::new();
        while let Some((p, depth)) = stack.pop() {
            let tail = (p.c[6].abs() + p.c[7].abs()) * (p.tb - p.ta);
            if tail <= tol || depth >= 40 {
                panels.push(p);
            } else {
                let mid = 0.5 * (p.ta + p.tb);
                stack.push((Panel::new(ev, mid, p.tb), depth + 1));
                stack.push((Panel::new(ev, p.ta, mid), depth + 1));
            }
        }
        let mut r = 0.0;
        for p in panels.iter_mut() {
            p.ra = r;
            r += p.integral();
        }
        Ok(ArcTable { panels, total: r })
    }

    /// The parameter t where the affine arc length from the start reaches `target`.
    pub(super) fn invert(&self, target: f64) -> f64 {
        let i = self
            .panels
            .partition_point(|p| p.ra + p.integral() < target)
            .min(self.panels.len() - 1);
        let p = &self.panels[i];
        let local = target - p.ra;
        let h = 0.5 * (p.tb - p.ta);
        let whole = p.integral();
        let (mut lo, mut hi) = (-1.0f64, 1.0f64);
        let mut x = if whole > 0.0 {
            (2.0 * local / whole - 1.0).clamp(-1.0, 1.0)
        } else {
            0.0
        };
        for _ in 0..60 {
            let (r, d) = p.partial(x);
            let f = r - local;
            if f > 0.0 {
                hi = x;
            } else {
                lo = x;
            }
            let step = f / (d * h);
            if f == 0.0 || step.abs() <= 1e-14 {
                x = (x - step).clamp(lo, hi);
                break;
            }
            let mut nx = x - step;
            if nx <= lo || nx >= hi || !step.is_finite() {
                nx = 0.5 * (lo + hi);
            }
            x = nx;
        }
        p.ta + (x + 1.0) * h
    }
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
        let tab = ArcTable::new(&ev, 0.0, 3.0).expect("table");
        assert!(
            (tab.total - want).abs() < 1e-13 * want,
            "{} vs {want}",
            tab.total
        );
        assert!(tab.panels.len() <= 16, "{} panels", tab.panels.len());
    }

    #[test]
    fn arc_table_of_ellipse_is_linear() {
        // det(f', f'') = ab: affine arc length (ab)^(1/3) (t − t0); inversion must be exact.
        let e = ellipse(3.0, 0.5, 0.2, 5.0);
        let ev: Eval<'_, _> = Eval::Generic(&e);
        let tab = ArcTable::new(&ev, 0.2, 5.0).expect("table");
        let rate = 1.5f64.cbrt();
        assert!((tab.total - rate * 4.8).abs() < 1e-13);
        for k in 1..10 {
            let t = tab.invert(tab.total * k as f64 / 10.0);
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
        let tab = ArcTable::new(&ev, 0.0, 1.0).expect("table");
        let r = |t: f64| 6f64.cbrt() * 0.75 * t.powf(4.0 / 3.0);
        assert!(
            (tab.total - r(1.0)).abs() < 1e-11,
            "{} vs {}",
            tab.total,
            r(1.0)
        );
        for k in 1..10 {
            let t = tab.invert(r(1.0) * k as f64 / 10.0);
            let want = (k as f64 / 10.0).powf(0.75);
            assert!((t - want).abs() < 1e-9, "{t} vs {want}");
        }
    }
}

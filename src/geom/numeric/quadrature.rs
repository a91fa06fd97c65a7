//! Quadratures and their tables: adaptive 10-point Gauss–Legendre ([`integrate`]; the
//! Euclidean and affine arc lengths of [`super::super::invariants`]), the 8-point rule's table
//! with a Legendre interpolant per panel, integrated and inverted exactly ([`CumulativeIntegral`]:
//! the affine arc length r(t) = ∫ det(f', f'')^(1/3) dt that places Käferböck 4.1's samples),
//! and tanh-sinh ([`tanh_sinh`]: Ghosh–Petitjean–Vegter Cor. 5.2, whose integrands vanish like
//! |t − t*|^(1/5) at the ends of affine spirals).

use std::sync::OnceLock;

/// Nodes and weights of the n-point Gauss–Legendre rule on [−1, 1], computed once by Newton's
/// method on the Legendre polynomial P_n (no tabulated constants).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        // Initial guess (Tricomi) then Newton.
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0f64, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 {
                1.0
            } else if n == 1 {
                z
            } else {
                p1
            };
            let pn1 = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (z * pn - pn1) / (z * z - 1.0);
            let dz = pn / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    (x, w)
}

fn gl10() -> &'static (Vec<f64>, Vec<f64>) {
    static R: OnceLock<(Vec<f64>, Vec<f64>)> = OnceLock::new();
    R.get_or_init(|| gauss_legendre(10))
}

fn gl_rule(f: &mut impl FnMut(f64) -> f64, a: f64, b: f64) -> f64 {
    let (x, w) = gl10();
    let h = 0.5 * (b - a);
    let m = 0.5 * (a + b);
    x.iter()
        .zip(w)
        .map(|(xi, wi)| wi * f(m + h * xi))
        .sum::<f64>()
        * h
}

/// The most intervals [`integrate`] splits (each split costs 20 evaluations).
pub const MAX_SPLITS: usize = 1 << 14;

/// ∫_a^b f by adaptive 10-point Gauss–Legendre: an interval is accepted when the rule on it and
/// the sum over its two halves agree to `rel_tol` of the running total (or `abs_floor`). Exact for
/// polynomials of degree ≤ 19 on each accepted interval; converges fast on smooth integrands.
///
/// At most [`MAX_SPLITS`] intervals are split: an integrand that is rounding noise (the affine
/// arc length element of a straight curve, det(f', f'') ≈ 0) never meets a relative tolerance, and
/// past the budget every remaining interval is accepted as it stands.
pub fn integrate(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    rel_tol: f64,
    abs_floor: f64,
) -> f64 {
    if a == b {
        return 0.0;
    }
    let whole = gl_rule(&mut f, a, b);
    let mut total = 0.0;
    // Explicit stack: (a, b, estimate, depth).
    let mut stack = vec![(a, b, whole, 0u32)];
    let scale = whole.abs();
    let mut splits = 0usize;
    while let Some((lo, hi, est, depth)) = stack.pop() {
        let mid = 0.5 * (lo + hi);
        let l = gl_rule(&mut f, lo, mid);
        let r = gl_rule(&mut f, mid, hi);
        let err = (l + r - est).abs();
        let tol = (rel_tol * scale).max(abs_floor) * ((hi - lo) / (b - a)).abs().max(1e-3);
        if err <= tol || depth >= 40 || !err.is_finite() || splits >= MAX_SPLITS {
            total += l + r;
        } else {
            splits += 1;
            stack.push((lo, mid, l, depth + 1));
            stack.push((mid, hi, r, depth + 1));
        }
    }
    total
}

// ---------------------------------------------------------------------------------------------
// The 8-point rule and Legendre panels: a density interpolated on each panel by its Legendre
// expansion through the 8 Gauss nodes, integrated exactly (and so invertible by Newton).

/// Nodes of the 8-point Gauss–Legendre rule on [−1, 1] (the roots of P_8, ascending; equal to
/// [`gauss_legendre`]`(8)` to rounding, tabulated so that every panel uses the same bits).
pub const GL8_NODES: [f64; 8] = [
    -0.960_289_856_497_536_3,
    -0.796_666_477_413_626_7,
    -0.525_532_409_916_329,
    -0.183_434_642_495_649_8,
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
/// Weights of the 8-point Gauss–Legendre rule on [−1, 1] (in the order of [`GL8_NODES`]).
pub const GL8_WEIGHTS: [f64; 8] = [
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
    static NODES: OnceLock<[[f64; 9]; 8]> = OnceLock::new();
    NODES.get_or_init(|| GL8_NODES.map(legendre))
}

/// A panel [ta, tb] of a [`CumulativeIntegral`]: the Legendre coefficients of the degree-7
/// interpolant of the density through the 8 Gauss–Legendre nodes.
#[derive(Debug, Clone, Copy)]
struct LegendrePanel {
    ta: f64,
    tb: f64,
    /// Integral from the table's start to ta.
    ra: f64,
    /// Legendre coefficients of the density interpolant on [ta, tb] (x ∈ [−1, 1]).
    c: [f64; 8],
}

impl LegendrePanel {
    /// The panel of `density` on [ta, tb] (a non-finite density value makes its coefficients NaN).
    #[inline]
    fn new(density: &impl Fn(f64) -> f64, ta: f64, tb: f64) -> Self {
        let h = 0.5 * (tb - ta);
        let m = 0.5 * (ta + tb);
        let mut rho = [0.0; 8];
        for i in 0..8 {
            let v = density(m + h * GL8_NODES[i]);
            rho[i] = if v.is_finite() { v } else { f64::NAN };
        }
        // c_k = (2k + 1)/2 Σ_i w_i ρ_i P_k(x_i), with P_k at the nodes computed once.
        let nodes = node_legendre();
        let mut c = [0.0; 8];
        for i in 0..8 {
            let wr = GL8_WEIGHTS[i] * rho[i];
            for k in 0..8 {
                c[k] += wr * nodes[i][k];
            }
        }
        for (k, ck) in c.iter_mut().enumerate() {
            *ck *= (2.0 * k as f64 + 1.0) * 0.5;
        }
        LegendrePanel { ta, tb, ra: 0.0, c }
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

/// The first partition of a [`CumulativeIntegral`] has at least this many panels, so that the
/// total that scales its tolerance is already good to a few digits on a smooth density.
const MIN_PANELS: usize = 8;

/// A panel is halved at most this many times (2^−40 ≈ 1e-12 of its first width, where the
/// parameter itself starts to round): a kink or jump that no polynomial resolves stops there.
const MAX_PANEL_DEPTH: usize = 40;

/// A table has at most this many panels per panel of its first partition (and at least
/// [`MAX_PANELS`]): a density that is rounding noise (∛|det(f', f'')| on a stretch where the
/// determinant is below its rounding error, e.g. a degree-12 Bézier's flat top) never meets a
/// relative tolerance, and halving every panel to [`MAX_PANEL_DEPTH`] would make 2^40 of them
/// (the editor fuzzer's episode 0xa8c6d821ac34e260 went past 20 GB). Past the budget, panels are
/// kept as they are: the table is then as good as its density.
const PANELS_PER_FIRST_PANEL: usize = 64;
/// The least panel budget: 16 384 panels (1.4 MB, 131 072 density values, tens of milliseconds)
/// are far more than a smooth density needs at a relative tolerance of 1e-11 (tens to hundreds).
const MAX_PANELS: usize = 1 << 14;

/// Breaks within this fraction of the interval's length of an end, or of each other, are that
/// end (rounding of joint parameters), not a panel of their own.
const BREAK_MERGE: f64 = 1e-12;

/// Newton steps on a panel stop below this step in the panel's coordinate x ∈ [−1, 1] (a few ulp
/// of x: the interpolant's integral is a polynomial, so Newton converges quadratically to it).
const INVERT_STEP_TOL: f64 = 1e-14;

/// ∫_{ta}^t ρ for a density ρ ≥ 0, tabulated by adaptive Legendre panels and invertible: the
/// first panels end at given breaks (joints of a path, where the density may have a kink or a
/// jump that no polynomial panel resolves: a panel across one would be halved 40 times), a panel
/// is halved until the sum of |c_6| and |c_7| (the interpolant's highest terms) times its width
/// is at most `rel_tol` of the total, within a budget of panels ([`MAX_PANELS`]: a noisy
/// density gets a table of bounded size, as accurate as the noise allows).
#[derive(Debug, Clone)]
pub struct CumulativeIntegral {
    panels: Vec<LegendrePanel>,
    total: f64,
}

impl CumulativeIntegral {
    /// The table of `density` on [ta, tb] with first panels ending at `breaks` (any order; those
    /// outside (ta, tb) or not finite are ignored). `None` where the density is not finite.
    pub fn new(
        density: impl Fn(f64) -> f64,
        ta: f64,
        tb: f64,
        mut breaks: Vec<f64>,
        rel_tol: f64,
    ) -> Option<Self> {
        let eps = BREAK_MERGE * (tb - ta).abs();
        breaks.retain(|&t| t.is_finite() && t > ta + eps && t < tb - eps);
        breaks.push(ta);
        breaks.push(tb);
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        let edges = breaks;
        let per = MIN_PANELS.div_ceil(edges.len() - 1);
        let mut stack: Vec<(LegendrePanel, usize)> = Vec::new();
        for w in edges.windows(2).rev() {
            for i in (0..per).rev() {
                let a = w[0] + (w[1] - w[0]) * i as f64 / per as f64;
                let b = if i + 1 == per {
                    w[1]
                } else {
                    w[0] + (w[1] - w[0]) * (i + 1) as f64 / per as f64
                };
                stack.push((LegendrePanel::new(&density, a, b), 0));
            }
        }
        let estimate: f64 = stack.iter().map(|(p, _)| p.integral().abs()).sum();
        if !estimate.is_finite() {
            return None;
        }
        let tol = rel_tol * estimate;
        let budget = MAX_PANELS.max(PANELS_PER_FIRST_PANEL * stack.len());
        let mut panels = Vec::new();
        while let Some((p, depth)) = stack.pop() {
            let tail = (p.c[6].abs() + p.c[7].abs()) * (p.tb - p.ta);
            let full = panels.len() + stack.len() + 2 > budget;
            if tail <= tol || depth >= MAX_PANEL_DEPTH || full {
                panels.push(p);
            } else {
                let mid = 0.5 * (p.ta + p.tb);
                stack.push((LegendrePanel::new(&density, mid, p.tb), depth + 1));
                stack.push((LegendrePanel::new(&density, p.ta, mid), depth + 1));
            }
        }
        let mut r = 0.0;
        for p in panels.iter_mut() {
            p.ra = r;
            r += p.integral();
        }
        Some(CumulativeIntegral { panels, total: r })
    }

    /// ∫_{ta}^{tb} ρ.
    pub fn total(&self) -> f64 {
        self.total
    }

    /// Number of panels.
    pub fn panels(&self) -> usize {
        self.panels.len()
    }

    /// The parameter t where the integral from ta reaches `target` (Newton on the panel's
    /// interpolant, safeguarded by bisection).
    pub fn invert(&self, target: f64) -> f64 {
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
            if f == 0.0 || step.abs() <= INVERT_STEP_TOL {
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

// ---------------------------------------------------------------------------------------------
// Tanh-sinh

/// ∫_a^b f by tanh-sinh (double exponential) quadrature: t = m + r tanh(π/2 sinh τ), halving the
/// step in τ from 1/2 down to 1/128 until two levels agree to `rel_tol`; robust against algebraic
/// end point singularities, never more than 2·3.2·128 + 1 ≈ 820 evaluations.
pub fn tanh_sinh(f: impl Fn(f64) -> f64, a: f64, b: f64, rel_tol: f64) -> f64 {
    if a == b {
        return 0.0;
    }
    let m = 0.5 * (a + b);
    let r = 0.5 * (b - a);
    let hp = 0.5 * std::f64::consts::PI;
    let tmax = 3.2f64;
    // Contribution of the node pair ±τ (and the centre for τ = 0).
    let node = |tau: f64| -> f64 {
        let u = hp * tau.sinh();
        let ch = u.cosh();
        let w = hp * tau.cosh() / (ch * ch);
        // 1 − tanh(u) = 1 / (e^u cosh u), exact for large u.
        let comp = 1.0 / (u.exp() * ch);
        let (lo, hi) = (a + r * comp, b - r * comp);
        if tau == 0.0 {
            return w * f(m);
        }
        let mut s = 0.0;
        if lo > a && lo < b {
            s += w * f(lo);
        }
        if hi > a && hi < b {
            s += w * f(hi);
        }
        s
    };
    let mut h = 0.5f64;
    let n0 = (tmax / h) as i64;
    let mut sum: f64 = (0..=n0).map(|k| node(k as f64 * h)).sum();
    let mut prev = sum * h * r;
    for _ in 0..6 {
        h *= 0.5;
        let n = (tmax / h) as i64;
        sum += (0..=n)
            .filter(|k| k % 2 == 1)
            .map(|k| node(k as f64 * h))
            .sum::<f64>();
        let cur = sum * h * r;
        if (cur - prev).abs() <= rel_tol * cur.abs() {
            return cur;
        }
        prev = cur;
    }
    prev
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        let (x, w) = gauss_legendre(10);
        assert!((w.iter().sum::<f64>() - 2.0).abs() < 1e-14);
        // ∫_{-1}^{1} x^18 = 2/19.
        let s: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(18)).sum();
        assert!((s - 2.0 / 19.0).abs() < 1e-14);
    }

    #[test]
    fn adaptive_integration_reaches_1e_12() {
        let v = integrate(|t| t.cos() * (3.0 * t).exp(), 0.0, 2.0, 1e-13, 0.0);
        // ∫ e^{3t} cos t = e^{3t}(3 cos t + sin t)/10.
        let f = |t: f64| (3.0 * t).exp() * (3.0 * t.cos() + t.sin()) / 10.0;
        let exact = f(2.0) - f(0.0);
        assert!(((v - exact) / exact).abs() < 1e-12, "{v} {exact}");
        // A mild endpoint singularity still converges: ∫_0^1 t^(1/3) = 3/4.
        let s = integrate(f64::cbrt, 0.0, 1.0, 1e-12, 1e-15);
        assert!((s - 0.75).abs() < 1e-10, "{s}");
    }

    #[test]
    fn tanh_sinh_handles_end_point_singularities() {
        // ∫_0^1 x^(1/5) dx = 5/6; ∫_{-1}^{2} |x|^(1/4) dx = (4/5)(1 + 2^(5/4)) (interior kink).
        let v = tanh_sinh(|x: f64| x.powf(0.2), 0.0, 1.0, 1e-13);
        assert!((v - 5.0 / 6.0).abs() < 1e-12, "{v}");
        let w = tanh_sinh(|x: f64| x.abs().powf(0.25), -1.0, 0.0, 1e-13)
            + tanh_sinh(|x: f64| x.abs().powf(0.25), 0.0, 2.0, 1e-13);
        assert!((w - 0.8 * (1.0 + 2f64.powf(1.25))).abs() < 1e-11, "{w}");
        let s = tanh_sinh(|x: f64| x.sin(), 0.0, std::f64::consts::PI, 1e-14);
        assert!((s - 2.0).abs() < 1e-13);
    }

    #[test]
    fn the_8_point_table_is_the_computed_rule() {
        // Newton on P_8 (the weights from P_8' at the nodes, which loses a few digits).
        let (x, w) = gauss_legendre(8);
        for i in 0..8 {
            assert!(
                (x[i] - GL8_NODES[i]).abs() <= 4.0 * f64::EPSILON,
                "node {i}"
            );
            assert!(
                (w[i] - GL8_WEIGHTS[i]).abs() <= 1e-14,
                "weight {i}: {}",
                w[i] - GL8_WEIGHTS[i]
            );
        }
        assert!((GL8_WEIGHTS.iter().sum::<f64>() - 2.0).abs() <= 4.0 * f64::EPSILON);
    }

    #[test]
    fn cumulative_integral_inverts_closed_forms() {
        // ρ = 3 t² on [0, 2]: ∫ = t³ (degree 2: exact on every panel); t(r) = ∛r.
        let c = CumulativeIntegral::new(|t| 3.0 * t * t, 0.0, 2.0, vec![], 1e-11).expect("finite");
        assert!((c.total() - 8.0).abs() < 1e-13);
        assert_eq!(c.panels(), MIN_PANELS);
        for k in 1..10 {
            let r = 0.8 * k as f64;
            assert!((c.invert(r) - r.cbrt()).abs() < 1e-13, "{r}");
        }
        // A jump at a break: ρ = 1 on [0, 1), 3 on [1, 2]; the first panels end there.
        let c = CumulativeIntegral::new(
            |t| if t < 1.0 { 1.0 } else { 3.0 },
            0.0,
            2.0,
            vec![1.0],
            1e-11,
        )
        .expect("finite");
        assert!((c.total() - 4.0).abs() < 1e-13, "{}", c.total());
        assert!((c.invert(2.5) - 1.5).abs() < 1e-13);
        assert!(c.panels() <= 2 * MIN_PANELS);
        assert!(CumulativeIntegral::new(|_| f64::NAN, 0.0, 1.0, vec![], 1e-11).is_none());
    }

    #[test]
    fn cumulative_integral_of_noise_stays_within_its_budget() {
        // A density that is rounding noise: values in [1, 2) from a hash of t's bits, so no
        // panel ever meets the tolerance. The table must stop at its budget (without it, 2^40
        // panels), and its total lies between the noise's bounds times the interval's length.
        let noise = |t: f64| {
            let mut z = t.to_bits().wrapping_mul(0x9e37_79b9_7f4a_7c15);
            z ^= z >> 29;
            z = z.wrapping_mul(0xbf58_476d_1ce4_e5b9);
            1.0 + (z >> 11) as f64 / (1u64 << 53) as f64
        };
        let c = CumulativeIntegral::new(noise, 0.25, 0.75, vec![], 1e-11).expect("finite");
        assert!(c.panels() <= MAX_PANELS, "{} panels", c.panels());
        assert!(c.panels() > MIN_PANELS, "the noise was not refined at all");
        // Each panel's Gauss-Legendre sum of values in [1, 2) lies in [1, 2) × its width.
        assert!(
            c.total() >= 0.5 && c.total() < 1.0,
            "total {} outside [0.5, 1)",
            c.total()
        );
        // The table is monotone and inverts within its range.
        let r = 0.5 * c.total();
        let t = c.invert(r);
        assert!(t > 0.25 && t < 0.75, "{t}");
        // A first partition of many panels (a long path's segments) gets a budget in proportion.
        let breaks: Vec<f64> = (1..1000).map(|i| i as f64 / 1000.0).collect();
        let c = CumulativeIntegral::new(noise, 0.0, 1.0, breaks, 1e-11).expect("finite");
        assert!(c.panels() >= 1000 && c.panels() <= PANELS_PER_FIRST_PANEL * 1000);
    }
}

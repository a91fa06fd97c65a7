//! Forward-mode truncated Taylor arithmetic ("jets") to order [`JET_ORDER`] = 6.
//!
//! A [`Jet`] holds the Taylor coefficients c_k = f^(k)(t₀)/k! (k = 0..=6) of a function at a
//! point; [`Taylor<N>`] is the same with N coefficients (the formula curve uses N = order + 1 so
//! that asking for f' and f'' only costs what they need). Arithmetic on jets is arithmetic on power series truncated after degree 6, so
//! evaluating an expression on the jet of the identity (t₀, 1, 0, …) gives the *exact* derivatives
//! of the expression up to order 6, up to rounding (no finite differences). Every elementary
//! function uses the standard recurrence obtained from a first-order differential equation it
//! satisfies (Griewank & Walther, *Evaluating Derivatives*, ch. 13):
//!
//! * product: c_k = Σ_{j=0}^{k} a_j b_{k−j}; quotient: q_k = (a_k − Σ_{j=1}^{k} b_j q_{k−j}) / b₀;
//! * e = exp(a): e_k = (1/k) Σ_{j=1}^{k} j a_j e_{k−j}   (e' = a' e);
//! * l = ln(a): l_k = (a_k − (1/k) Σ_{j=1}^{k−1} j l_j a_{k−j}) / a₀   (a l' = a');
//! * s = √a: s_k = (a_k − Σ_{j=1}^{k−1} s_j s_{k−j}) / (2 s₀)   (s² = a);
//! * p = a^r (r constant): p_k = (1/(k a₀)) Σ_{j=1}^{k} (r j − (k − j)) a_j p_{k−j}   (a p' = r a' p);
//! * sin/cos (and sinh/cosh) together: s_k = (1/k) Σ j a_j c_{k−j}, c_k = ∓(1/k) Σ j a_j s_{k−j};
//! * tan, tanh: t' = a' (1 ± t²), with the jet of 1 ± t² built alongside;
//! * atan, asin, acos: r' = ± a' / q with q = 1 + a² or q = √(1 − a²):
//!   r_{m+1} = ((m+1) a_{m+1} − Σ_{j=0}^{m−1} (j+1) r_{j+1} q_{m−j}) / ((m+1) q₀).
//!
//! **Domain behaviour.** Outside a function's domain, or where it is not differentiable, the
//! recurrences produce non-finite coefficients rather than panicking: `ln` of a₀ ≤ 0 gives a NaN
//! (or −inf) value; `sqrt` at a₀ = 0 has value 0 but infinite/NaN derivatives (a division by
//! 2 s₀ = 0), and NaN below 0; `asin`/`acos` at a₀ = ±1 have infinite/NaN derivatives and NaN
//! beyond; `powf` with a non-integer exponent needs a₀ > 0 (NaN below, inf/NaN derivatives at 0);
//! division by a jet with b₀ = 0 gives inf/NaN. `abs` is exact wherever |a| is smooth: for a₀ ≠ 0
//! it is ±a; at a₀ = 0 the lowest non-zero coefficient a_m decides — m even: |a| = sign(a_m) a is
//! smooth and exact; m odd: |a| has a kink in its m-th derivative, so c_0..c_{m−1} = 0 are exact and
//! c_m.. are NaN. [`Jet::is_finite`] tells whether a result is usable; the formula curve turns a
//! non-finite result into a clear error (`FormulaCurve::validate`).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Highest Taylor order carried (the geometry needs f' … f^(6)).
pub const JET_ORDER: usize = 6;

/// Number of coefficients, `JET_ORDER + 1`.
pub const JET_LEN: usize = JET_ORDER + 1;

/// Truncated Taylor series with N coefficients: `c[k]` = f^(k)(t₀)/k! for k < N. Coefficient k
/// of every result depends only on coefficients ≤ k of the inputs, so a shorter series gives the
/// same leading coefficients, bit for bit, for less work (N² for products).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Taylor<const N: usize> {
    /// Taylor coefficients c_0 … c_{N−1}.
    pub c: [f64; N],
}

/// The jet of order 6 (7 coefficients) that the geometry uses.
pub type Jet = Taylor<JET_LEN>;

/// k! for k = 0..=6.
const FACTORIAL: [f64; JET_LEN] = [1.0, 1.0, 2.0, 6.0, 24.0, 120.0, 720.0];

/// k! as f64.
fn factorial(k: usize) -> f64 {
    if k < JET_LEN {
        FACTORIAL[k]
    } else {
        (1..=k).map(|i| i as f64).product()
    }
}

impl<const N: usize> Default for Taylor<N> {
    fn default() -> Self {
        Self::constant(0.0)
    }
}

impl<const N: usize> Taylor<N> {
    /// The jet of a constant: (v, 0, …, 0).
    #[inline]
    pub const fn constant(v: f64) -> Self {
        let mut c = [0.0; N];
        c[0] = v;
        Self { c }
    }

    /// The jet of the independent variable at t₀: (t₀, 1, 0, …, 0).
    #[inline]
    pub const fn variable(t0: f64) -> Self {
        let mut c = [0.0; N];
        c[0] = t0;
        if N > 1 {
            c[1] = 1.0;
        }
        Self { c }
    }

    /// From Taylor coefficients.
    #[inline]
    pub const fn from_coeffs(c: [f64; N]) -> Self {
        Self { c }
    }

    /// The value c₀ = f(t₀).
    #[inline]
    pub fn value(&self) -> f64 {
        self.c[0]
    }

    /// The k-th derivative f^(k)(t₀) = k! c_k (k ≤ 6; 0 beyond).
    #[inline]
    pub fn derivative(&self, k: usize) -> f64 {
        if k < N { self.c[k] * factorial(k) } else { 0.0 }
    }

    /// All derivatives f(t₀), f'(t₀), …, f^(6)(t₀).
    #[inline]
    pub fn derivatives(&self) -> [f64; N] {
        let mut d = self.c;
        for k in 2..N {
            d[k] *= factorial(k);
        }
        d
    }

    /// Whether all coefficients are finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.c.iter().all(|v| v.is_finite())
    }

    /// Index of the first non-finite coefficient (its derivative order), if any.
    pub fn first_non_finite(&self) -> Option<usize> {
        self.c.iter().position(|v| !v.is_finite())
    }

    /// Multiply by a scalar.
    #[inline]
    pub fn scale(self, s: f64) -> Self {
        let mut c = self.c;
        for v in &mut c {
            *v *= s;
        }
        Self { c }
    }

    /// 1/a by the quotient recurrence.
    pub fn recip(self) -> Self {
        Taylor::<N>::constant(1.0) / self
    }

    /// a^n for an integer n, by repeated squaring (exact at a₀ = 0 for n ≥ 0; n < 0 is
    /// 1/a^|n|, non-finite at a₀ = 0). a^0 = 1.
    pub fn powi(self, n: i32) -> Self {
        let mut result = Taylor::<N>::constant(1.0);
        let mut base = self;
        let mut e = n.unsigned_abs();
        while e > 0 {
            if e & 1 == 1 {
                result = result * base;
            }
            e >>= 1;
            if e > 0 {
                base = base * base;
            }
        }
        if n < 0 { result.recip() } else { result }
    }

    /// a^r for a constant real r: p₀ = a₀^r and the recurrence a p' = r a' p. Needs a₀ > 0 for
    /// non-integer r (see the module docs); integer r should use [`Self::powi`].
    pub fn powf(self, r: f64) -> Self {
        let a = &self.c;
        let mut p = [0.0; N];
        p[0] = a[0].powf(r);
        for k in 1..N {
            let mut s = 0.0;
            for j in 1..=k {
                s += (r * j as f64 - (k - j) as f64) * a[j] * p[k - j];
            }
            p[k] = s / (k as f64 * a[0]);
        }
        Self { c: p }
    }

    /// a^b for a jet exponent: exp(b ln a), with the value taken as a₀.powf(b₀) (more accurate
    /// than exp(b₀ ln a₀)). Needs a₀ > 0.
    pub fn pow(self, b: Taylor<N>) -> Self {
        let m = b * self.ln();
        exp_with_value(m, self.c[0].powf(b.c[0]))
    }

    /// √a (see the module docs at a₀ ≤ 0).
    pub fn sqrt(self) -> Self {
        let a = &self.c;
        let mut s = [0.0; N];
        s[0] = a[0].sqrt();
        let two_s0 = 2.0 * s[0];
        for k in 1..N {
            let mut acc = a[k];
            for j in 1..k {
                acc -= s[j] * s[k - j];
            }
            s[k] = acc / two_s0;
        }
        Self { c: s }
    }

    /// e^a.
    pub fn exp(self) -> Self {
        exp_with_value(self, self.c[0].exp())
    }

    /// ln a (NaN/−inf for a₀ ≤ 0).
    pub fn ln(self) -> Self {
        let a = &self.c;
        let mut l = [0.0; N];
        l[0] = a[0].ln();
        for k in 1..N {
            let mut acc = 0.0;
            for j in 1..k {
                acc += j as f64 * l[j] * a[k - j];
            }
            l[k] = (a[k] - acc / k as f64) / a[0];
        }
        Self { c: l }
    }

    /// (sin a, cos a) by the coupled recurrence.
    pub fn sin_cos(self) -> (Self, Self) {
        let a = &self.c;
        let mut s = [0.0; N];
        let mut c = [0.0; N];
        (s[0], c[0]) = a[0].sin_cos();
        for k in 1..N {
            let mut ss = 0.0;
            let mut cc = 0.0;
            for j in 1..=k {
                let ja = j as f64 * a[j];
                ss += ja * c[k - j];
                cc += ja * s[k - j];
            }
            let inv_k = 1.0 / k as f64;
            s[k] = ss * inv_k;
            c[k] = -cc * inv_k;
        }
        (Self { c: s }, Self { c })
    }

    /// sin a.
    pub fn sin(self) -> Self {
        self.sin_cos().0
    }

    /// cos a.
    pub fn cos(self) -> Self {
        self.sin_cos().1
    }

    /// (sinh a, cosh a) by the coupled recurrence.
    pub fn sinh_cosh(self) -> (Self, Self) {
        let a = &self.c;
        let mut s = [0.0; N];
        let mut c = [0.0; N];
        s[0] = a[0].sinh();
        c[0] = a[0].cosh();
        for k in 1..N {
            let mut ss = 0.0;
            let mut cc = 0.0;
            for j in 1..=k {
                let ja = j as f64 * a[j];
                ss += ja * c[k - j];
                cc += ja * s[k - j];
            }
            let inv_k = 1.0 / k as f64;
            s[k] = ss * inv_k;
            c[k] = cc * inv_k;
        }
        (Self { c: s }, Self { c })
    }

    /// sinh a.
    pub fn sinh(self) -> Self {
        self.sinh_cosh().0
    }

    /// cosh a.
    pub fn cosh(self) -> Self {
        self.sinh_cosh().1
    }

    /// tan a, from t' = a'(1 + t²) (poles of tan give huge or non-finite values).
    pub fn tan(self) -> Self {
        tan_like(self, self.c[0].tan(), 1.0)
    }

    /// tanh a, from t' = a'(1 − t²).
    pub fn tanh(self) -> Self {
        tan_like(self, self.c[0].tanh(), -1.0)
    }

    /// atan a, from r' = a' / (1 + a²).
    pub fn atan(self) -> Self {
        let q = Taylor::<N>::constant(1.0) + self * self;
        inverse_like(self, self.c[0].atan(), &q, 1.0)
    }

    /// asin a, from r' = a' / √(1 − a²) (non-finite derivatives at a₀ = ±1, NaN beyond).
    pub fn asin(self) -> Self {
        let q = (Taylor::<N>::constant(1.0) - self * self).sqrt();
        inverse_like(self, self.c[0].asin(), &q, 1.0)
    }

    /// acos a, from r' = −a' / √(1 − a²) (as `asin`).
    pub fn acos(self) -> Self {
        let q = (Taylor::<N>::constant(1.0) - self * self).sqrt();
        inverse_like(self, self.c[0].acos(), &q, -1.0)
    }

    /// |a|, exact where |a| is smooth; see the module docs for a₀ = 0.
    pub fn abs(self) -> Self {
        let a0 = self.c[0];
        if a0 > 0.0 {
            return self;
        }
        if a0 < 0.0 {
            return -self;
        }
        if a0.is_nan() {
            return Taylor::<N>::constant(f64::NAN);
        }
        match self.c.iter().position(|&v| v != 0.0) {
            None => Taylor::<N>::constant(0.0),
            Some(m) => {
                let lead = self.c[m];
                if !lead.is_finite() {
                    let mut c = [0.0; N];
                    for v in &mut c[m..] {
                        *v = f64::NAN;
                    }
                    return Self { c };
                }
                if m % 2 == 0 {
                    let mut r = if lead > 0.0 { self } else { -self };
                    r.c[0] = 0.0;
                    r
                } else {
                    let mut c = [0.0; N];
                    for v in &mut c[m..] {
                        *v = f64::NAN;
                    }
                    Self { c }
                }
            }
        }
    }
}

/// exp recurrence with a given value e₀.
fn exp_with_value<const N: usize>(a: Taylor<N>, e0: f64) -> Taylor<N> {
    let a = &a.c;
    let mut e = [0.0; N];
    e[0] = e0;
    for k in 1..N {
        let mut acc = 0.0;
        for j in 1..=k {
            acc += j as f64 * a[j] * e[k - j];
        }
        e[k] = acc / k as f64;
    }
    Taylor { c: e }
}

/// t' = a' (1 + σ t²) with t₀ given; w = 1 + σ t² is built alongside.
fn tan_like<const N: usize>(a: Taylor<N>, t0: f64, sigma: f64) -> Taylor<N> {
    let a = &a.c;
    let mut t = [0.0; N];
    let mut w = [0.0; N];
    t[0] = t0;
    w[0] = 1.0 + sigma * t0 * t0;
    for k in 1..N {
        let mut acc = 0.0;
        for j in 1..=k {
            acc += j as f64 * a[j] * w[k - j];
        }
        t[k] = acc / k as f64;
        // w_k = σ Σ_{i=0}^{k} t_i t_{k−i}
        let mut sq = 0.0;
        for i in 0..=k {
            sq += t[i] * t[k - i];
        }
        w[k] = sigma * sq;
    }
    Taylor { c: t }
}

/// r' = σ a' / q with r₀ given.
fn inverse_like<const N: usize>(a: Taylor<N>, r0: f64, q: &Taylor<N>, sigma: f64) -> Taylor<N> {
    let a = &a.c;
    let q = &q.c;
    let mut r = [0.0; N];
    r[0] = r0;
    for m in 0..N.saturating_sub(1) {
        // Σ_{j=0}^{m} (j+1) r_{j+1} q_{m−j} = σ (m+1) a_{m+1}
        let mut acc = sigma * (m + 1) as f64 * a[m + 1];
        for j in 0..m {
            acc -= (j + 1) as f64 * r[j + 1] * q[m - j];
        }
        r[m + 1] = acc / ((m + 1) as f64 * q[0]);
    }
    Taylor { c: r }
}

impl<const N: usize> Add for Taylor<N> {
    type Output = Self;
    #[inline]
    fn add(self, o: Taylor<N>) -> Taylor<N> {
        let mut c = self.c;
        for k in 0..N {
            c[k] += o.c[k];
        }
        Taylor { c }
    }
}

impl<const N: usize> Sub for Taylor<N> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Taylor<N>) -> Taylor<N> {
        let mut c = self.c;
        for k in 0..N {
            c[k] -= o.c[k];
        }
        Taylor { c }
    }
}

impl<const N: usize> Neg for Taylor<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Taylor<N> {
        let mut c = self.c;
        for v in &mut c {
            *v = -*v;
        }
        Taylor { c }
    }
}

impl<const N: usize> Mul for Taylor<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Taylor<N>) -> Taylor<N> {
        let a = &self.c;
        let b = &o.c;
        let mut c = [0.0; N];
        for k in 0..N {
            // Start from a₀ b_k so that c₀ is exactly the f64 product (sign of zero included).
            let mut s = a[0] * b[k];
            for j in 1..=k {
                s += a[j] * b[k - j];
            }
            c[k] = s;
        }
        Taylor { c }
    }
}

impl<const N: usize> Div for Taylor<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: Taylor<N>) -> Taylor<N> {
        let a = &self.c;
        let b = &o.c;
        let mut q = [0.0; N];
        for k in 0..N {
            let mut s = a[k];
            for j in 1..=k {
                s -= b[j] * q[k - j];
            }
            // Divide (not multiply by 1/b₀) so that q₀ is exactly the f64 quotient.
            q[k] = s / b[0];
        }
        Taylor { c: q }
    }
}

impl<const N: usize> Add<f64> for Taylor<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: f64) -> Taylor<N> {
        self.c[0] += o;
        self
    }
}

impl<const N: usize> Sub<f64> for Taylor<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: f64) -> Taylor<N> {
        self.c[0] -= o;
        self
    }
}

impl<const N: usize> Mul<f64> for Taylor<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: f64) -> Taylor<N> {
        self.scale(o)
    }
}

impl<const N: usize> Div<f64> for Taylor<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: f64) -> Taylor<N> {
        self.scale(1.0 / o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (1.0 + b.abs())
    }

    fn assert_derivs(j: Jet, expect: [f64; JET_LEN], tol: f64, what: &str) {
        let d = j.derivatives();
        for k in 0..JET_LEN {
            assert!(
                close(d[k], expect[k], tol),
                "{what}: order {k}: jet {} vs closed form {}",
                d[k],
                expect[k]
            );
        }
    }

    #[test]
    fn polynomial_products_are_exact() {
        // (t² + 1)(t³ − 2t) = t⁵ − t³ − 2t; derivatives at t = 1.5 by hand.
        let t = Jet::variable(1.5);
        let p = (t * t + 1.0) * (t.powi(3) - t * 2.0);
        let x: f64 = 1.5;
        let expect = [
            x.powi(5) - x.powi(3) - 2.0 * x,
            5.0 * x.powi(4) - 3.0 * x * x - 2.0,
            20.0 * x.powi(3) - 6.0 * x,
            60.0 * x * x - 6.0,
            120.0 * x,
            120.0,
            0.0,
        ];
        assert_derivs(p, expect, 1e-14, "poly");
    }

    #[test]
    fn reciprocal_and_quotient() {
        // 1/t: f^(k) = (−1)^k k! t^(−k−1).
        let x: f64 = 0.7;
        let r = Jet::variable(x).recip();
        let mut e = [0.0; JET_LEN];
        for k in 0..JET_LEN {
            e[k] = (-1f64).powi(k as i32) * FACTORIAL[k] * x.powi(-(k as i32) - 1);
        }
        assert_derivs(r, e, 1e-13, "1/t");
        // t^-3 via powi and via powf agree with d^k t^-3 = (−3)(−4)…(−3−k+1) t^(−3−k).
        let p = Jet::variable(x).powi(-3);
        let q = Jet::variable(x).powf(-3.0);
        let mut e = [0.0; JET_LEN];
        let mut fall = 1.0;
        for k in 0..JET_LEN {
            e[k] = fall * x.powi(-3 - k as i32);
            fall *= -3.0 - k as f64;
        }
        assert_derivs(p, e, 1e-12, "t^-3 powi");
        assert_derivs(q, e, 1e-12, "t^-3 powf");
    }

    #[test]
    fn powf_real_exponent_falling_factorial() {
        // d^k t^r = r(r−1)…(r−k+1) t^(r−k).
        let (x, r) = (1.3f64, 2.5f64);
        let p = Jet::variable(x).powf(r);
        let mut e = [0.0; JET_LEN];
        let mut fall = 1.0;
        for k in 0..JET_LEN {
            e[k] = fall * x.powf(r - k as f64);
            fall *= r - k as f64;
        }
        assert_derivs(p, e, 1e-13, "t^2.5");
        // sqrt is t^(1/2).
        let s = Jet::variable(x).sqrt();
        let h = Jet::variable(x).powf(0.5);
        assert_derivs(s, h.derivatives(), 1e-13, "sqrt vs powf");
    }

    #[test]
    fn exp_ln_chain() {
        // exp(2t): 2^k e^(2t); ln(t): (−1)^(k−1) (k−1)! / t^k.
        let x: f64 = 0.4;
        let e = (Jet::variable(x) * 2.0).exp();
        let mut ex = [0.0; JET_LEN];
        for k in 0..JET_LEN {
            ex[k] = 2f64.powi(k as i32) * (2.0 * x).exp();
        }
        assert_derivs(e, ex, 1e-13, "exp(2t)");
        let l = Jet::variable(x).ln();
        let mut lx = [x.ln(); JET_LEN];
        for k in 1..JET_LEN {
            lx[k] = (-1f64).powi(k as i32 - 1) * FACTORIAL[k - 1] / x.powi(k as i32);
        }
        assert_derivs(l, lx, 1e-13, "ln t");
    }

    #[test]
    fn trig_and_hyperbolic_cycles() {
        // sin(3t): 3^k sin(3t + kπ/2); cosh(t): cosh, sinh alternating.
        let x: f64 = 0.9;
        let (s, c) = (Jet::variable(x) * 3.0).sin_cos();
        let mut es = [0.0; JET_LEN];
        let mut ec = [0.0; JET_LEN];
        for k in 0..JET_LEN {
            let ph = 3.0 * x + k as f64 * std::f64::consts::FRAC_PI_2;
            es[k] = 3f64.powi(k as i32) * ph.sin();
            ec[k] = 3f64.powi(k as i32) * ph.cos();
        }
        assert_derivs(s, es, 1e-13, "sin 3t");
        assert_derivs(c, ec, 1e-13, "cos 3t");
        let (sh, ch) = Jet::variable(x).sinh_cosh();
        for k in 0..JET_LEN {
            let (a, b) = if k % 2 == 0 {
                (x.sinh(), x.cosh())
            } else {
                (x.cosh(), x.sinh())
            };
            assert!(close(sh.derivative(k), a, 1e-14));
            assert!(close(ch.derivative(k), b, 1e-14));
        }
    }

    #[test]
    fn tan_and_tanh_closed_forms() {
        // With T = tan t: T' = 1+T², T'' = 2T(1+T²), T''' = (1+T²)(2+6T²),
        // T⁗ = (1+T²)(16T + 24T³), T⁽⁵⁾ = (1+T²)(16 + 120T² + 120T⁴),
        // T⁽⁶⁾ = (1+T²)(272T + 960T³ + 720T⁵) (differentiate p(T)(1+T²) repeatedly by hand).
        // tanh x = −i tan(ix), so tanh⁽ⁿ⁾ = iⁿ⁻¹ Pₙ(i·tanh) with Pₙ the tan polynomials above.
        let x: f64 = 0.6;
        let tt = x.tan();
        let u = 1.0 + tt * tt;
        let e = [
            tt,
            u,
            2.0 * tt * u,
            u * (2.0 + 6.0 * tt * tt),
            u * (16.0 * tt + 24.0 * tt.powi(3)),
            u * (16.0 + 120.0 * tt * tt + 120.0 * tt.powi(4)),
            u * (272.0 * tt + 960.0 * tt.powi(3) + 720.0 * tt.powi(5)),
        ];
        assert_derivs(Jet::variable(x).tan(), e, 1e-13, "tan");
        let h = x.tanh();
        let v = 1.0 - h * h;
        let e = [
            h,
            v,
            -2.0 * h * v,
            v * (-2.0 + 6.0 * h * h),
            v * (16.0 * h - 24.0 * h.powi(3)),
            v * (16.0 - 120.0 * h * h + 120.0 * h.powi(4)),
            v * (-272.0 * h + 960.0 * h.powi(3) - 720.0 * h.powi(5)),
        ];
        assert_derivs(Jet::variable(x).tanh(), e, 1e-13, "tanh");
    }

    #[test]
    fn inverse_trig_series_at_zero() {
        // Maclaurin series: atan t = t − t³/3 + t⁵/5; asin t = t + t³/6 + 3t⁵/40;
        // acos t = π/2 − asin t. Taylor coefficients read off directly.
        let z = Jet::variable(0.0);
        let a = z.atan().c;
        let expect = [0.0, 1.0, 0.0, -1.0 / 3.0, 0.0, 0.2, 0.0];
        for k in 0..JET_LEN {
            assert!(close(a[k], expect[k], 1e-15), "atan c{k}");
        }
        let s = z.asin().c;
        let expect = [0.0, 1.0, 0.0, 1.0 / 6.0, 0.0, 3.0 / 40.0, 0.0];
        for k in 0..JET_LEN {
            assert!(close(s[k], expect[k], 1e-15), "asin c{k}");
        }
        let c = z.acos().c;
        assert!(close(c[0], std::f64::consts::FRAC_PI_2, 1e-15));
        for k in 1..JET_LEN {
            assert!(close(c[k], -expect[k], 1e-15), "acos c{k}");
        }
    }

    #[test]
    fn inverse_trig_away_from_zero() {
        // asin'(x) = (1−x²)^(−1/2); asin''(x) = x (1−x²)^(−3/2);
        // asin'''(x) = (1 + 2x²)(1−x²)^(−5/2). atan'(x) = 1/(1+x²), atan'' = −2x/(1+x²)²,
        // atan''' = (6x² − 2)/(1+x²)³.
        let x: f64 = 0.35;
        let w = 1.0 - x * x;
        let s = Jet::variable(x).asin();
        assert!(close(s.derivative(1), w.powf(-0.5), 1e-14));
        assert!(close(s.derivative(2), x * w.powf(-1.5), 1e-14));
        assert!(close(
            s.derivative(3),
            (1.0 + 2.0 * x * x) * w.powf(-2.5),
            1e-14
        ));
        let c = Jet::variable(x).acos();
        assert!(close(c.value(), x.acos(), 1e-15));
        assert!(close(
            c.derivative(3),
            -(1.0 + 2.0 * x * x) * w.powf(-2.5),
            1e-14
        ));
        let q = 1.0 + x * x;
        let a = Jet::variable(x).atan();
        assert!(close(a.derivative(1), 1.0 / q, 1e-15));
        assert!(close(a.derivative(2), -2.0 * x / (q * q), 1e-14));
        assert!(close(
            a.derivative(3),
            (6.0 * x * x - 2.0) / q.powi(3),
            1e-14
        ));
    }

    #[test]
    fn abs_is_exact_where_smooth_and_nan_at_kinks() {
        let x = Jet::variable(-0.5);
        assert_eq!(x.abs(), -x);
        // |t²| at 0 is t² exactly; |t| at 0 has a kink in the first derivative; |t³| in the third.
        let z = Jet::variable(0.0);
        assert_eq!((z * z).abs(), z * z);
        let k1 = z.abs();
        assert_eq!(k1.c[0], 0.0);
        assert!(k1.c[1].is_nan());
        let k3 = z.powi(3).abs();
        assert_eq!(&k3.c[..3], &[0.0, 0.0, 0.0]);
        assert!(k3.c[3].is_nan());
        assert_eq!(k3.first_non_finite(), Some(3));
        assert_eq!(Jet::constant(0.0).abs(), Jet::constant(0.0));
    }

    #[test]
    fn domain_edges_are_non_finite_not_panics() {
        assert!(!Jet::variable(0.0).ln().is_finite());
        assert!(!Jet::variable(-1.0).ln().is_finite());
        let s = Jet::variable(0.0).sqrt();
        assert_eq!(s.c[0], 0.0);
        assert!(!s.is_finite());
        assert!(!Jet::variable(1.0).asin().is_finite());
        assert!(!Jet::variable(-1.0).acos().is_finite());
        assert!(!(Jet::constant(1.0) / Jet::variable(0.0)).is_finite());
        assert!(!Jet::variable(-2.0).powf(0.5).is_finite());
        // Integer powers are fine at 0 and below.
        assert!(Jet::variable(0.0).powi(5).is_finite());
        assert_eq!(Jet::variable(-2.0).powi(3).value(), -8.0);
        assert_eq!(Jet::variable(3.0).powi(0), Jet::constant(1.0));
    }

    #[test]
    fn jet_power_t_to_the_t() {
        // f = t^t: f' = f (ln t + 1), f'' = f ((ln t + 1)² + 1/t),
        // f''' = f ((ln t + 1)³ + 3(ln t + 1)/t − 1/t²).
        let x: f64 = 1.7;
        let t = Jet::variable(x);
        let f = t.pow(t);
        let v = x.powf(x);
        let l = x.ln() + 1.0;
        assert!(close(f.derivative(0), v, 1e-15));
        assert!(close(f.derivative(1), v * l, 1e-14));
        assert!(close(f.derivative(2), v * (l * l + 1.0 / x), 1e-14));
        assert!(close(
            f.derivative(3),
            v * (l.powi(3) + 3.0 * l / x - 1.0 / (x * x)),
            1e-13
        ));
    }
}

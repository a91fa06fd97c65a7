//! Bracketing root finding: Brent's method (inverse quadratic interpolation and secant steps
//! guarded by bisection), the one root finder of the crate: the equioscillating member of a
//! conic pencil (Ghosh–Petitjean–Vegter Cor. 3.3), the displacement extrema and foot points of
//! the Hausdorff distance, and the sign changes of det(f', f'') and dk/dr on sampled curves.

/// Brent's root finder on [a, b] with f(a) = fa, f(b) = fb of opposite signs (or one zero), to a
/// parameter accuracy of `xtol` (plus 2 ulp of the root), in at most `max_iterations` steps.
/// Returns `None` if the bracket is invalid or f returns a non-finite value.
#[inline]
pub fn brent_root(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    xtol: f64,
    max_iterations: usize,
) -> Option<f64> {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return Some(a);
    }
    if fb == 0.0 {
        return Some(b);
    }
    if !(fa.is_finite() && fb.is_finite()) || fa.signum() == fb.signum() {
        return None;
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..max_iterations {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Some(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
        if !fb.is_finite() {
            return None;
        }
    }
    Some(b)
}

/// Steps [`bracketed_root`] allows [`brent_root`]: Brent needs at most about (log₂ of the
/// bracket over the tolerance)² steps, and 52² bounds that for any f64 bracket.
const BRACKETED_MAX_ITERATIONS: usize = 300;

/// A root of `f` in [a, b] where f(a), f(b) have opposite signs ([`brent_root`] after evaluating
/// the ends), to parameter accuracy `tol`. Returns `None` without a sign change or where f is not
/// finite at an end or an iterate.
pub fn bracketed_root(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, tol: f64) -> Option<f64> {
    let (fa, fb) = (f(a), f(b));
    brent_root(f, a, b, fa, fb, tol, BRACKETED_MAX_ITERATIONS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_cubic_root() {
        let r = brent_root(|x| x * x * x - 2.0, 0.0, 2.0, -2.0, 6.0, 1e-15, 100).expect("root");
        assert!((r - 2f64.cbrt()).abs() < 1e-14);
    }

    #[test]
    fn bracketed_root_needs_a_sign_change() {
        let r = bracketed_root(|x| x * x - 2.0, 0.0, 2.0, 1e-15).expect("bracket");
        assert!((r - 2f64.sqrt()).abs() < 1e-14);
        assert!(bracketed_root(|x| x * x + 1.0, 0.0, 2.0, 1e-15).is_none());
        assert!(bracketed_root(|x| x.ln(), 0.0, 2.0, 1e-15).is_none());
        // A root at an end is returned as it is.
        assert_eq!(bracketed_root(|x| x - 1.0, 1.0, 2.0, 1e-15), Some(1.0));
    }
}

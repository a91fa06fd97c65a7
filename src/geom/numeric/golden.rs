//! Golden-section search: the one minimiser of the crate (Käferböck 4.2 uses it for the first
//! edge t1 of an affine arc length polyline; the conic spline's fallback trial, the dense
//! Hausdorff distance and the cusp refinement use it too).

// `!(a < b)` is deliberate: it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

/// 1/φ = (√5 − 1)/2, correctly rounded.
pub const INV_PHI: f64 = 0.618_033_988_749_894_8;

/// The outcome of [`golden_search`].
#[derive(Debug, Clone, PartialEq)]
pub struct Golden<T> {
    /// The best point found.
    pub x: f64,
    /// Its value.
    pub value: T,
    /// Bracket reductions performed.
    pub iterations: usize,
    /// Evaluations of the function (including the final one at the bracket's middle).
    pub evaluations: usize,
    /// The final bracket.
    pub bracket: (f64, f64),
    /// Whether the bracket got shorter than the tolerance (false: the iteration cap, or a
    /// bracket that rounding no longer splits).
    pub converged: bool,
}

/// Golden-section search on [lo, hi] for the point whose value is best by `better(p, q)` ("p
/// is strictly better than q"; for minimisation of numbers `p < q`): `eval(x, out)` writes the
/// value at x into `out` (a buffer reused across evaluations, so values that own memory are not
/// allocated anew). The interior points are recomputed from the bracket ends every step (the
/// update (a, b, c, d) ↦ (a, a + c − b, b, c) drifts), a step that rounding cannot place between
/// the ends takes the middle instead or ends the search, and the search stops when the bracket is
/// no longer than `width` or after `max_iterations` reductions. On a tie the left part is kept.
/// At the end the bracket's middle is evaluated too and the best of it and the two interior
/// points is returned.
pub fn golden_search<T: Default>(
    mut eval: impl FnMut(f64, &mut T),
    better: impl Fn(&T, &T) -> bool,
    lo: f64,
    hi: f64,
    width: f64,
    max_iterations: usize,
) -> Golden<T> {
    let (mut a, mut d) = (lo, hi);
    let mut b = d - INV_PHI * (d - a);
    let mut c = a + INV_PHI * (d - a);
    let mut fb = T::default();
    let mut fc = T::default();
    eval(b, &mut fb);
    eval(c, &mut fc);
    let mut evaluations = 2;
    let mut iterations = 0;
    let mut converged = false;
    while iterations < max_iterations {
        if d - a <= width {
            converged = true;
            break;
        }
        iterations += 1;
        if !better(&fc, &fb) {
            // The best is in [a, c]: c ← b, a new b from the ends.
            d = c;
            c = b;
            std::mem::swap(&mut fc, &mut fb);
            b = d - INV_PHI * (d - a);
            if !(a < b && b < c) {
                b = 0.5 * (a + c);
                if !(a < b && b < c) {
                    break;
                }
            }
            eval(b, &mut fb);
        } else {
            a = b;
            b = c;
            std::mem::swap(&mut fb, &mut fc);
            c = a + INV_PHI * (d - a);
            if !(b < c && c < d) {
                c = 0.5 * (b + d);
                if !(b < c && c < d) {
                    break;
                }
            }
            eval(c, &mut fc);
        }
        evaluations += 1;
    }
    let mid = 0.5 * (b + c);
    let mut fm = T::default();
    eval(mid, &mut fm);
    evaluations += 1;
    let (x, value) = if better(&fb, &fm) && better(&fb, &fc) {
        (b, fb)
    } else if better(&fc, &fm) {
        (c, fc)
    } else {
        (mid, fm)
    };
    Golden {
        x,
        value,
        iterations,
        evaluations,
        bracket: (a, d),
        converged,
    }
}

/// The minimiser of a unimodal `f` on [a, b] ([`golden_search`] with `<`, at most 500 steps),
/// stopping when the bracket is shorter than `tol`. Returns (x, f(x), iterations).
pub fn golden_section(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    tol: f64,
) -> (f64, f64, usize) {
    let g = golden_search(
        |x, out: &mut f64| *out = f(x),
        |p, q| p < q,
        a.min(b),
        a.max(b),
        tol,
        500,
    );
    (g.x, g.value, g.iterations)
}

/// The largest value of f seen by [`golden_search`] for its maximum on [a, b] in `iterations`
/// steps (a lower bound of max f; the maximum itself where f is unimodal).
pub fn golden_max(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, iterations: usize) -> f64 {
    let mut seen = f64::NEG_INFINITY;
    let g = golden_search(
        |x, out: &mut f64| {
            *out = f(x);
            seen = seen.max(*out);
        },
        |p, q| p > q,
        a,
        b,
        0.0,
        iterations,
    );
    seen.max(g.value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_section_finds_wide_and_narrow_minima() {
        let (x, _, _) = golden_section(|x| (x - 0.3).powi(2), 0.0, 1.0, 1e-10);
        assert!((x - 0.3).abs() < 1e-9);
        // A very narrow minimum (like Käferböck's ψ(t1)) is found without a grid pre-search.
        let (x, _, _) = golden_section(|x| (1e-14 + (x - 0.4123).powi(2)).ln(), 0.0, 1.0, 1e-12);
        assert!((x - 0.4123).abs() < 1e-10, "{x}");
    }

    #[test]
    fn golden_search_counts_and_converges() {
        // Each reduction keeps 1/φ of the bracket: [0, 1] to 1e-6 takes ⌈ln 1e-6 / ln(1/φ)⌉ = 29.
        let g = golden_search(
            |x, out: &mut f64| *out = (x - 0.7).abs(),
            |p, q| p < q,
            0.0,
            1.0,
            1e-6,
            100,
        );
        assert!(g.converged);
        assert_eq!(g.iterations, 29);
        assert_eq!(g.evaluations, g.iterations + 3);
        assert!(g.bracket.0 <= 0.7 && 0.7 <= g.bracket.1);
        assert!((g.x - 0.7).abs() < 1e-6);
        // The cap stops it unconverged.
        let g = golden_search(
            |x, out: &mut f64| *out = x * x,
            |p, q| p < q,
            -1.0,
            1.0,
            0.0,
            5,
        );
        assert!(!g.converged && g.iterations == 5);
    }

    #[test]
    fn golden_max_finds_the_maximum() {
        // max of sin on [0, 3] is 1 at π/2.
        let m = golden_max(f64::sin, 0.0, 3.0, 60);
        assert!((m - 1.0).abs() < 1e-15, "{m}");
    }
}

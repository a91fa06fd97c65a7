//! Käferböck sections 2 and 3: osculating conics and eq. (7), Theorem 1, Chaikin and
//! Lane–Riesenfeld (Theorem 5), and the uniform quadratic B-spline (section 2.5).
//!
//! Every expected number is computed here independently: AAL polylines are built from eq. (4)
//! with planted k, conic curvatures come from Prop. 2.4 (`Conic::affine_curvature`), tangency
//! from the line–conic discriminant, determinants from explicit expansions, B-spline values from
//! the basis recursion of Theorem 4's proof.

use conica::geom::bspline::QuadraticBSpline;
use conica::geom::discrete::{
    OsculatingConic, aal_quadruple, affine_length, affine_length_l2, affine_lengths,
    affine_polyline_coords, chaikin, discrete_affine_curvature, lane_riesenfeld, osculating_conic,
    osculating_conic_at, osculating_conic_kind, osculating_conics, osculating_conics_along,
    osculating_curvatures,
};
use conica::geom::{Conic, ConicKind, GeomError, ParamCurve};
use glam::{DMat2, DVec2};

/// SplitMix64: a small seeded generator, so every run sees the same cases.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn point(&mut self) -> DVec2 {
        DVec2::new(self.uniform(-1.0, 1.0), self.uniform(-1.0, 1.0))
    }
}

fn det2(u: DVec2, v: DVec2) -> f64 {
    u.x * v.y - u.y * v.x
}

/// Three random vertices with |A| ≥ 0.05 and the requested sign of A.
fn random_triple(rng: &mut Rng, positive: bool) -> [DVec2; 3] {
    loop {
        let t = [rng.point(), rng.point(), rng.point()];
        let a = det2(t[1] - t[0], t[2] - t[1]);
        if a.abs() >= 0.05 && (a > 0.0) == positive {
            return t;
        }
    }
}

/// Three random vertices with edges ≥ 0.3 long meeting at an angle with |sin| ≥ 0.3 (so that long
/// polylines built from them stay well-conditioned).
fn fat_triple(rng: &mut Rng, positive: bool) -> [DVec2; 3] {
    loop {
        let t = random_triple(rng, positive);
        let (v0, v1) = (t[1] - t[0], t[2] - t[1]);
        let (l0, l1) = (v0.length(), v1.length());
        if l0 >= 0.3 && l1 >= 0.3 && det2(v0, v1).abs() >= 0.3 * l0 * l1 {
            return t;
        }
    }
}

/// The distance of p[5] from the conic through p[0..5], measured after the affine map that sends
/// p[0], p[1], p[2] to (0, 0), (1, 0), (0, 1) (lying on a conic is affinely invariant; the map
/// keeps `Conic::through_five_points` well conditioned), relative to the mapped points' size.
fn sixth_point_off_conic(p: &[DVec2]) -> f64 {
    let m = DMat2::from_cols(p[1] - p[0], p[2] - p[0]).inverse();
    let q: Vec<DVec2> = p[..6].iter().map(|x| m * (*x - p[0])).collect();
    let size = q.iter().map(|x| x.length()).fold(0.0, f64::max);
    let c = Conic::through_five_points(&[q[0], q[1], q[2], q[3], q[4]]).expect("5 points");
    distance(&c, q[5]) / size
}

/// An AAL polyline by eq. (4): x_{i+2} = x_{i−1} + (3 − k_i)(x_{i+1} − x_i), i = 1, 2, …
fn build_aal(start: [DVec2; 3], ks: &[f64]) -> Vec<DVec2> {
    let mut x = start.to_vec();
    for (j, &k) in ks.iter().enumerate() {
        let i = j + 1;
        let next = x[i - 1] + (3.0 - k) * (x[i + 1] - x[i]);
        x.push(next);
    }
    x
}

/// Q(p + s d) = α s² + β s + γ.
fn on_line(c: &Conic, p: DVec2, d: DVec2) -> (f64, f64, f64) {
    let alpha = c.a * d.x * d.x + 2.0 * c.b * d.x * d.y + c.c * d.y * d.y;
    let beta = 2.0 * ((c.a * p.x + c.b * p.y + c.d) * d.x + (c.b * p.x + c.c * p.y + c.e) * d.y);
    (alpha, beta, c.value(p))
}

/// First-order distance of p from the conic, |Q(p)| / |∇Q(p)|.
fn distance(c: &Conic, p: DVec2) -> f64 {
    c.value(p).abs() / c.gradient(p).length()
}

fn rel_err(got: f64, want: f64) -> f64 {
    (got - want).abs() / want.abs()
}

fn expected_kind(k: f64) -> ConicKind {
    if k < 0.0 {
        ConicKind::Hyperbola
    } else {
        ConicKind::Ellipse
    }
}

// ---------------------------------------------------------------------------------------------
// Test 1: eq. (7) against Prop. 2.4 on the constructed conics.
// ---------------------------------------------------------------------------------------------

#[test]
fn eq7_matches_prop_2_4_on_random_aal_quadruples() {
    let mut rng = Rng(0x5EED_0001);
    let mut worst = [0.0f64; 3];
    let mut worst_geom = 0.0f64;
    let cases = 4000;
    for case in 0..cases {
        let positive = case % 2 == 0;
        let t = random_triple(&mut rng, positive);
        let k = rng.uniform(-3.95, 3.95);
        let quad = [t[0], t[1], t[2], t[0] + (3.0 - k) * (t[2] - t[1])];
        let a = det2(t[1] - t[0], t[2] - t[1]);
        let size = quad
            .iter()
            .map(|p| (*p - quad[0]).length())
            .fold(0.0, f64::max);
        let oc = osculating_conics(&quad, 1e-9).expect("AAL quadruple with |k| < 4");
        // Planted invariants come back.
        assert!(rel_err(oc.quad.a, a) < 1e-12, "A: {} vs {a}", oc.quad.a);
        assert!((oc.quad.k - k).abs() < 1e-9, "k: {} vs {k}", oc.quad.k);

        // Eq. (7), computed here, and the library's eq. (7), against Prop. 2.4 on the conics.
        let ca = a.cbrt();
        let base = k / (ca * ca);
        let q = (1.0 - k / 4.0).cbrt();
        let want = [base * q, base / q, base]; // outer, inner, middle
        let lib = oc.curvatures().expect("eq. (7)");
        let conics = [oc.outer, oc.inner, oc.middle];
        for j in 0..3 {
            let got = conics[j].affine_curvature().expect("non-degenerate conic");
            let e = rel_err(got, want[j]);
            worst[j] = worst[j].max(e);
            assert!(
                e <= 1e-9,
                "case {case}, conic {j}: k = {k}, {got} vs {}",
                want[j]
            );
            let lib_j = [lib.outer, lib.inner, lib.middle][j];
            assert!(rel_err(lib_j, want[j]) <= 1e-9);
            // Types by eq. (6).
            assert_eq!(conics[j].kind(), expected_kind(k), "case {case}, k = {k}");
        }
        assert_eq!(
            osculating_conic_kind(k, 1e-12).expect("k < 4"),
            expected_kind(k)
        );

        // All three have centre ξ_i = x_i + n_i / k (eq. (5), computed here).
        let xi = quad[1] + (quad[0] - 2.0 * quad[1] + quad[2]) / k;
        let xi2 = quad[2] + (quad[1] - 2.0 * quad[2] + quad[3]) / k;
        assert!((xi - xi2).length() <= 1e-12 * (1.0 + xi.length()));
        for c in conics {
            let got = c.centre().expect("central conic");
            let e = (got - xi).length() / (size + xi.length());
            worst_geom = worst_geom.max(e);
            assert!(e < 1e-9, "case {case}: centre {got} vs {xi}");
        }
        // Outer conic through the four vertices.
        for p in quad {
            let e = distance(&oc.outer, p) / size;
            worst_geom = worst_geom.max(e);
            assert!(e < 1e-9, "case {case}: outer misses a vertex by {e}");
        }
        // Inner conic tangent to the three edges, touching at their midpoints.
        for j in 0..3 {
            let (al, be, ga) = on_line(&oc.inner, quad[j], quad[j + 1] - quad[j]);
            let disc = (be * be - 4.0 * al * ga).abs() / (be * be + (4.0 * al * ga).abs());
            assert!(disc < 1e-9, "case {case}: edge {j} not tangent ({disc})");
            let s = -be / (2.0 * al);
            assert!(
                (s - 0.5).abs() < 1e-9,
                "case {case}: touches edge {j} at {s}"
            );
        }
        // Homothety about ξ along the axis through m = (x_i + x_{i+1})/2: radii s_o, s_i, s_m
        // (in units of |m − ξ|), inner : outer = (1 − k/4)^(1/2), middle the geometric mean.
        let m = 0.5 * (quad[1] + quad[2]);
        let radius = |c: &Conic| {
            let (al, _, ga) = on_line(c, xi, m - xi);
            (-ga / al).sqrt()
        };
        let (so, si, sm) = (radius(&oc.outer), radius(&oc.inner), radius(&oc.middle));
        assert!((si - 1.0).abs() < 1e-9, "case {case}: inner radius {si}");
        assert!(rel_err(si / so, (1.0 - k / 4.0).sqrt()) < 1e-9);
        assert!(rel_err(sm * sm, so * si) < 1e-9);
        // The one-conic API agrees.
        let mid = osculating_conic(&quad, OsculatingConic::Middle, 1e-9).expect("same input");
        assert_eq!(mid, oc.middle);
    }
    println!("eq. (7) vs Prop. 2.4, worst relative error (outer, inner, middle): {worst:?}");
    println!("worst relative geometric residual: {worst_geom:e}");
}

#[test]
fn parabolic_quadruple_k_zero() {
    // x_j = (j, j²), j = −1..2: A = 2, k = 0 exactly (the paper's normal form with λ = 1).
    let quad = [
        DVec2::new(-1.0, 1.0),
        DVec2::new(0.0, 0.0),
        DVec2::new(1.0, 1.0),
        DVec2::new(2.0, 4.0),
    ];
    let oc = osculating_conics(&quad, 0.0).expect("AAL");
    assert_eq!(oc.quad.k, 0.0);
    assert_eq!(oc.quad.centre, None);
    let n = DVec2::new(0.0, 2.0); // n_i = x_{i−1} − 2x_i + x_{i+1}
    for c in [oc.outer, oc.inner, oc.middle] {
        assert_eq!(c.kind(), ConicKind::Parabola);
        assert!(c.affine_curvature().expect("nd").abs() < 1e-12);
        // Axis direction n: M n = 0.
        assert!((c.a * n.x + c.b * n.y).abs() < 1e-13 && (c.b * n.x + c.c * n.y).abs() < 1e-13);
    }
    // The outer conic passes through the four points of y = x².
    for p in quad {
        assert!(distance(&oc.outer, p) < 1e-13);
    }
    // Along the axis through m = (0.5, 0.5): outer at m − n/8, inner at m, middle at m − n/16,
    // i.e. inner = outer translated by n/8 = (0, A/8) (Käferböck's proof of Theorem 2).
    let m = DVec2::new(0.5, 0.5);
    let root = |c: &Conic| {
        let (al, be, ga) = on_line(c, m, n);
        assert!(al.abs() < 1e-13);
        -ga / be
    };
    assert!((root(&oc.outer) + 0.125).abs() < 1e-13);
    assert!(root(&oc.inner).abs() < 1e-13);
    assert!((root(&oc.middle) + 0.0625).abs() < 1e-13);
    // The outer parabola is y = x², the inner y = x² + 1/4 (normal form (i, λi² + λ/4)).
    let want_outer = Conic::new(1.0, 0.0, 0.0, 0.0, -0.5, 0.0);
    let want_inner = Conic::new(1.0, 0.0, 0.0, 0.0, -0.5, 0.25);
    for (got, want) in [(oc.outer, want_outer), (oc.inner, want_inner)] {
        let g = got.coeffs();
        let s = g[0];
        for (x, y) in g.iter().zip(want.coeffs()) {
            assert!((x / s - y).abs() < 1e-13, "{got:?}");
        }
    }
    assert_eq!(osculating_conic_kind(0.0, 0.0), Ok(ConicKind::Parabola));
    let kap = osculating_curvatures(2.0, 0.0).expect("k = 0");
    assert_eq!((kap.outer, kap.inner, kap.middle), (0.0, 0.0, 0.0));
}

#[test]
fn random_near_parabolic_quadruples() {
    // k = 0 planted, so the computed k is rounding-sized and the centre is (nearly) ideal.
    let mut rng = Rng(7);
    for case in 0..500 {
        let t = random_triple(&mut rng, case % 2 == 0);
        let k = [0.0, 1e-9, -1e-9, 1e-6][case % 4];
        let quad = [t[0], t[1], t[2], t[0] + (3.0 - k) * (t[2] - t[1])];
        let a = det2(t[1] - t[0], t[2] - t[1]);
        let oc = osculating_conics(&quad, 1e-9).expect("AAL");
        let scale = a.abs().cbrt().powi(-2);
        let want = [k * (1.0 - k / 4.0).cbrt(), k / (1.0 - k / 4.0).cbrt(), k];
        for (c, w) in [oc.outer, oc.inner, oc.middle].iter().zip(want) {
            let got = c.affine_curvature().expect("nd");
            assert!(
                (got - w * scale).abs() <= 1e-9 * scale,
                "case {case}: {got}"
            );
        }
        for p in quad {
            assert!(distance(&oc.outer, p) < 1e-10);
        }
        for j in 0..3 {
            let (al, be, _) = on_line(&oc.inner, quad[j], quad[j + 1] - quad[j]);
            assert!((-be / (2.0 * al) - 0.5).abs() < 1e-8, "case {case}");
        }
    }
}

#[test]
fn parallelogram_k_two_gives_the_circles() {
    // A square, k = 2: the conics through the vertices with centre 0 form a pencil; the outer
    // osculating conic is the circle r = 1, the inner the circle r = 1/√2 (normal form, λ = π/2).
    let quad = [
        DVec2::new(0.0, -1.0),
        DVec2::new(1.0, 0.0),
        DVec2::new(0.0, 1.0),
        DVec2::new(-1.0, 0.0),
    ];
    let oc = osculating_conics(&quad, 0.0).expect("AAL");
    assert_eq!(oc.quad.k, 2.0);
    for (c, r2) in [(oc.outer, 1.0), (oc.inner, 0.5), (oc.middle, 0.5f64.sqrt())] {
        let g = c.coeffs();
        let s = g[0];
        let want = [1.0, 0.0, 1.0, 0.0, 0.0, -r2];
        for (x, y) in g.iter().zip(want) {
            assert!((x / s - y).abs() < 1e-14, "{c:?}");
        }
        // A circle of radius r has affine curvature r^(−4/3).
        let r: f64 = f64::sqrt(r2);
        assert!(rel_err(c.affine_curvature().expect("nd"), r.powf(-4.0 / 3.0)) < 1e-13);
    }
    // Random parallelograms (affine images of the square): still eq. (7).
    let mut rng = Rng(3);
    for case in 0..300 {
        let t = random_triple(&mut rng, case % 2 == 1);
        let quad = [t[0], t[1], t[2], t[0] + (t[2] - t[1])];
        let a = det2(t[1] - t[0], t[2] - t[1]);
        let oc = osculating_conics(&quad, 1e-9).expect("AAL");
        let ca = a.cbrt();
        let want = 2.0 / (ca * ca);
        let q = 0.5f64.cbrt();
        let got = [oc.outer, oc.inner, oc.middle].map(|c| c.affine_curvature().expect("nd"));
        assert!(rel_err(got[0], want * q) < 1e-9, "case {case}");
        assert!(rel_err(got[1], want / q) < 1e-9, "case {case}");
        assert!(rel_err(got[2], want) < 1e-9, "case {case}");
    }
}

#[test]
fn osculating_conic_degenerate_input() {
    let t = [
        DVec2::new(0.0, 0.0),
        DVec2::new(1.0, 0.0),
        DVec2::new(1.5, 1.0),
    ];
    let aal = |k: f64| [t[0], t[1], t[2], t[0] + (3.0 - k) * (t[2] - t[1])];
    // k ≥ 4: no osculating conic.
    for k in [4.0, 4.5, 10.0] {
        assert!(matches!(
            osculating_conics(&aal(k), 1e-9),
            Err(GeomError::Degenerate(_))
        ));
    }
    assert!(matches!(
        osculating_curvatures(1.0, 4.0),
        Err(GeomError::Degenerate(_))
    ));
    assert!(matches!(
        osculating_curvatures(0.0, 1.0),
        Err(GeomError::Degenerate(_))
    ));
    assert!(matches!(
        osculating_curvatures(f64::NAN, 1.0),
        Err(GeomError::NonFinite(_))
    ));
    assert!(osculating_conic_kind(4.0, 0.0).is_err());
    assert!(osculating_conic_kind(f64::INFINITY, 0.0).is_err());
    // A = 0 (collinear), coincident vertices, NaN, not equal-area.
    let collinear = [
        DVec2::ZERO,
        DVec2::X,
        DVec2::new(2.0, 0.0),
        DVec2::new(3.0, 1.0),
    ];
    assert!(matches!(
        osculating_conics(&collinear, 1e-9),
        Err(GeomError::Degenerate(_))
    ));
    let coincident = [DVec2::ZERO, DVec2::ZERO, DVec2::X, DVec2::Y];
    assert!(matches!(
        osculating_conics(&coincident, 1e-9),
        Err(GeomError::Degenerate(_))
    ));
    let mut nan = aal(1.0);
    nan[2].y = f64::NAN;
    assert!(matches!(
        osculating_conics(&nan, 1e-9),
        Err(GeomError::NonFinite(_))
    ));
    let mut skew = aal(1.0);
    skew[3] += DVec2::new(0.01, -0.02);
    assert!(matches!(
        osculating_conics(&skew, 1e-9),
        Err(GeomError::Invalid(_))
    ));
    // An inflection: A_i and A_{i+1} of opposite signs, rejected whatever the tolerance.
    let s_shape = [
        DVec2::ZERO,
        DVec2::X,
        DVec2::new(2.0, 1.0),
        DVec2::new(4.0, 1.0),
    ];
    assert!(matches!(
        osculating_conics(&s_shape, 10.0),
        Err(GeomError::Invalid(_))
    ));
    assert!(matches!(
        aal_quadruple(&s_shape, 10.0),
        Err(GeomError::Invalid(_))
    ));
    let q = aal_quadruple(&aal(1.5), 1e-9).expect("AAL");
    assert!((q.k - 1.5).abs() < 1e-12);
    // Index checks of the polyline form.
    let x = build_aal([t[0], t[1], t[2]], &[1.0, 0.5]);
    assert!(osculating_conic_at(&x, 0, OsculatingConic::Outer, 1e-9).is_err());
    assert!(osculating_conic_at(&x, 3, OsculatingConic::Outer, 1e-9).is_err());
    let c = osculating_conic_at(&x, 2, OsculatingConic::Outer, 1e-9).expect("i = 2");
    for p in &x[1..5] {
        assert!(distance(&c, *p) < 1e-12);
    }
}

// ---------------------------------------------------------------------------------------------
// Test 2: Theorem 1 both ways; affinely regular ⇔ constant k.
// ---------------------------------------------------------------------------------------------

#[test]
fn theorem_1_alternating_k_lies_on_one_conic() {
    let mut rng = Rng(11);
    let mut worst_on = 0.0f64;
    let mut least_off = f64::INFINITY;
    for case in 0..300 {
        let start = fat_triple(&mut rng, case % 2 == 0);
        let (ka, kb) = (rng.uniform(-1.0, 3.5), rng.uniform(-1.0, 3.5));
        let ks: Vec<f64> = (0..8).map(|j| if j % 2 == 0 { ka } else { kb }).collect();
        let x = build_aal(start, &ks);
        // The planted curvatures come back (eq. (4)).
        let k = discrete_affine_curvature(&x);
        for i in 1..x.len() - 2 {
            let e = (k[i].expect("defined") - ks[i - 1]).abs();
            assert!(e < 1e-9, "case {case}: k_{i} off by {e}, ks {ks:?}");
        }
        for w in x.windows(6) {
            let e = sixth_point_off_conic(w);
            worst_on = worst_on.max(e);
            assert!(e < 1e-9, "case {case}: sixth vertex off the conic by {e}");
        }
        // Break the alternation once: k_{i+1} ≠ k_{i−1} ⇒ x_{i+3} leaves the conic.
        let dk = if rng.uniform(0.0, 1.0) < 0.5 {
            0.3
        } else {
            -0.3
        };
        let ks_bad = [ka, kb, ka + dk];
        let y = build_aal(start, &ks_bad);
        let e = sixth_point_off_conic(&y);
        least_off = least_off.min(e);
        assert!(
            e > 1e-6,
            "case {case}: non-alternating k but on a conic ({e})"
        );
    }
    println!(
        "Theorem 1: worst on-conic residual {worst_on:e}, least off-conic distance {least_off:e}"
    );
}

/// Points of a conic constructed as an AAL polyline: x_{i+1} is the second intersection of the
/// conic with the line through x_{i−2} parallel to x_i − x_{i−1} (= {z : det(x_i − x_{i−1},
/// z − x_i) = A}, Käferböck's proof of Theorem 1).
fn aal_on_conic(c: &Conic, start: [DVec2; 3], n: usize) -> Vec<DVec2> {
    let mut x = start.to_vec();
    while x.len() < n {
        let i = x.len() - 1;
        let w = x[i] - x[i - 1];
        let p = x[i - 2];
        let (al, be, _) = on_line(c, p, w);
        x.push(p + (-be / al) * w);
    }
    x
}

#[test]
fn theorem_1_points_on_a_conic_have_alternating_k() {
    let mut rng = Rng(12);
    let mut worst = 0.0f64;
    let mut least_alternation = f64::INFINITY;
    for case in 0..300 {
        // An ellipse, a hyperbola branch or a parabola with random affine frame.
        let centre = rng.point();
        let (u, v) = (rng.point(), rng.point());
        if det2(u, v).abs() < 0.1 {
            continue;
        }
        let kind = case % 3;
        let f = |th: f64| match kind {
            0 => centre + u * th.cos() + v * th.sin(),
            1 => centre + u * th.cosh() + v * th.sinh(),
            _ => centre + u * th + v * (th * th),
        };
        let th0 = rng.uniform(-0.5, 0.0);
        let (h1, h2) = (rng.uniform(0.2, 0.6), rng.uniform(0.2, 0.6));
        let start = [f(th0), f(th0 + h1), f(th0 + h1 + h2)];
        let conic = Conic::through_five_points(&[f(-1.0), f(-0.3), f(0.2), f(0.7), f(1.1)])
            .expect("five points on a conic");
        let x = aal_on_conic(&conic, start, 10);
        let size = x.iter().map(|p| (*p - x[0]).length()).fold(0.0, f64::max);
        for p in &x {
            assert!(distance(&conic, *p) < 1e-9 * size);
        }
        let (a, _) = affine_polyline_coords(&x);
        let a1 = a[1].expect("A_1");
        for ai in a.iter().flatten() {
            assert!(rel_err(*ai, a1) < 1e-9, "case {case}: not equal-area");
        }
        let k: Vec<f64> = discrete_affine_curvature(&x)
            .into_iter()
            .flatten()
            .collect();
        for i in 1..k.len() - 1 {
            let e = (k[i - 1] - k[i + 1]).abs() / (1.0 + k[i].abs());
            worst = worst.max(e);
            assert!(e < 1e-8, "case {case} kind {kind}: k = {k:?}");
        }
        least_alternation = least_alternation.min((k[0] - k[1]).abs());
    }
    println!(
        "on-conic AAL: worst |k_(i−1) − k_(i+1)| {worst:e}; least |k_0 − k_1| {least_alternation:e}"
    );
}

#[test]
fn affinely_regular_iff_constant_k() {
    let mut rng = Rng(13);
    for case in 0..300 {
        // ⇒: the orbit of an equiaffine map x ↦ L x + t has k_i = 2 − tr L (L + L⁻¹ = tr L · I).
        let mut l = DMat2::from_cols(rng.point(), rng.point());
        let d = l.determinant();
        if d < 0.05 {
            continue;
        }
        l *= 1.0 / d.sqrt();
        let tr = l.x_axis.x + l.y_axis.y;
        if tr.abs() > 2.5 {
            continue; // keep the orbit from growing too fast
        }
        let t = rng.point();
        let mut x = vec![rng.point()];
        for _ in 0..8 {
            let p = *x.last().expect("nonempty");
            x.push(l * p + t);
        }
        let (a, _) = affine_polyline_coords(&x);
        let a1 = a[1].expect("A_1");
        if a1.abs() < 1e-3 {
            continue;
        }
        let k = discrete_affine_curvature(&x);
        for ki in k.iter().flatten() {
            assert!(
                (ki - (2.0 - tr)).abs() < 1e-8,
                "case {case}: {ki} vs {}",
                2.0 - tr
            );
        }
        // ⇐: constant k by eq. (4) is an orbit: the affine map with (x0, x1, x2) ↦ (x1, x2, x3)
        // maps every x_j to x_{j+1} and has det 1; with non-constant k it does not.
        let start = fat_triple(&mut rng, case % 2 == 0);
        let kc = rng.uniform(-1.0, 3.5);
        for (ks, regular) in [
            (vec![kc; 7], true),
            (vec![kc, kc + 0.4, kc, kc + 0.4, kc, kc + 0.4, kc], false),
        ] {
            let y = build_aal(start, &ks);
            let src = DMat2::from_cols(y[1] - y[0], y[2] - y[0]);
            let dst = DMat2::from_cols(y[2] - y[1], y[3] - y[1]);
            let m = dst * src.inverse();
            let tv = y[1] - m * y[0];
            let worst = (0..y.len() - 1)
                .map(|j| (m * y[j] + tv - y[j + 1]).length())
                .fold(0.0, f64::max);
            if regular {
                assert!((m.determinant() - 1.0).abs() < 1e-9);
                assert!(
                    worst < 1e-9,
                    "case {case}: constant k but not an orbit ({worst})"
                );
            } else {
                assert!(worst > 1e-3, "case {case}: alternating k but an orbit");
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Test 3: Chaikin and Lane–Riesenfeld.
// ---------------------------------------------------------------------------------------------

fn l2_here(x: &[DVec2]) -> (f64, f64) {
    // (L₂, Σ|A_i|^(1/3)) with A_i by determinants computed here.
    let mut s = 0.0;
    let mut sa = 0.0;
    for w in x.windows(3) {
        let a = det2(w[1] - w[0], w[2] - w[1]);
        s += a.cbrt();
        sa += a.abs().cbrt();
    }
    (s, sa)
}

#[test]
fn chaikin_preserves_l2_and_divides_areas_by_eight() {
    let mut rng = Rng(21);
    for case in 0..200 {
        let n = 3 + (case % 12);
        let x: Vec<DVec2> = if case % 2 == 0 {
            (0..n).map(|_| rng.point()).collect()
        } else {
            // Convex-ish: a noisy ellipse arc.
            let (a, b) = (rng.uniform(0.5, 2.0), rng.uniform(0.5, 2.0));
            (0..n)
                .map(|j| {
                    let th = 0.4 * j as f64 + rng.uniform(-0.1, 0.1);
                    DVec2::new(a * th.cos(), b * th.sin())
                })
                .collect()
        };
        let (l_here, l_abs) = l2_here(&x);
        assert!((affine_length_l2(&x).expect("finite") - l_here).abs() <= 1e-14 * l_abs);
        let mut len = n;
        for levels in 1..=4 {
            let y = chaikin(&x, levels).expect("subdivision");
            len = 2 * (len - 1);
            assert_eq!(y.len(), len);
            let (ly, _) = l2_here(&y);
            assert!(
                (ly - l_here).abs() <= 1e-12 * l_abs,
                "case {case} level {levels}: {ly} vs {l_here}"
            );
        }
        // One step: A'_{2i−1} = A'_{2i} = A_i / 8.
        let y = chaikin(&x, 1).expect("subdivision");
        for i in 1..n - 1 {
            let ai = det2(x[i] - x[i - 1], x[i + 1] - x[i]);
            for j in [2 * i - 1, 2 * i] {
                let aj = det2(y[j] - y[j - 1], y[j + 1] - y[j]);
                let scale = (x[i] - x[i - 1]).length() * (x[i + 1] - x[i]).length();
                assert!(
                    (aj - ai / 8.0).abs() <= 1e-15 * scale.max(1.0),
                    "case {case}"
                );
            }
        }
    }
}

#[test]
fn chaikin_of_aal_polyline_has_a_over_eight() {
    let mut rng = Rng(22);
    let mut worst = 0.0f64;
    for case in 0..200 {
        let start = fat_triple(&mut rng, case % 2 == 0);
        let ks: Vec<f64> = (0..6).map(|_| rng.uniform(-0.5, 3.0)).collect();
        let x = build_aal(start, &ks);
        let a = det2(x[1] - x[0], x[2] - x[1]);
        // The built polyline is equal-area up to the rounding of its construction.
        let defect = x
            .windows(3)
            .map(|w| rel_err(det2(w[1] - w[0], w[2] - w[1]), a))
            .fold(0.0, f64::max);
        let y = chaikin(&x, 3).expect("subdivision");
        let (ay, _) = affine_polyline_coords(&y);
        let want = a / 512.0;
        // Rounding: each subdivided vertex carries an error of a few ulps of its coordinates.
        let big = y.iter().map(|p| p.abs().max_element()).fold(0.0, f64::max);
        for j in 1..y.len() - 1 {
            let v = ay[j].expect("interior");
            let edges = (y[j] - y[j - 1]).length() + (y[j + 1] - y[j]).length();
            let rounding = 16.0 * f64::EPSILON * big * edges / want.abs();
            assert!(
                rel_err(v, want) <= defect + rounding,
                "case {case}: {v} vs {want}"
            );
            worst = worst.max(rel_err(v, want));
        }
    }
    println!(
        "Chaikin of AAL polylines, 3 levels: worst relative deviation of A' from A/512: {worst:e}"
    );
}

#[test]
fn chaikin_errors_and_lane_riesenfeld_degree_2_agrees() {
    assert!(chaikin(&[DVec2::ZERO], 1).is_err());
    assert!(matches!(
        chaikin(&[DVec2::ZERO, DVec2::new(f64::NAN, 0.0)], 1),
        Err(GeomError::NonFinite(_))
    ));
    assert!(matches!(
        chaikin(&[DVec2::ZERO, DVec2::X], 60),
        Err(GeomError::Invalid(_))
    ));
    assert_eq!(
        chaikin(&[DVec2::ZERO, DVec2::X], 0).expect("copy"),
        vec![DVec2::ZERO, DVec2::X]
    );
    let x = [
        DVec2::ZERO,
        DVec2::new(1.0, 2.0),
        DVec2::new(3.0, 1.0),
        DVec2::new(4.0, 4.0),
    ];
    let c = chaikin(&x, 1).expect("ok");
    let arr: Vec<[f64; 2]> = x.iter().map(|p| [p.x, p.y]).collect();
    let lr = lane_riesenfeld(&arr, 2).expect("ok");
    assert_eq!(lr.len(), c.len());
    for (a, b) in lr.iter().zip(&c) {
        assert!((a[0] - b.x).abs() < 1e-15 && (a[1] - b.y).abs() < 1e-15);
    }
    // L_2 by eq. (8) is eq. (3).
    let l8 = affine_length(&arr).expect("ok");
    assert!((l8 - l2_here(&x).0).abs() < 1e-14);
    assert!(lane_riesenfeld(&arr, 0).is_err());
    assert!(lane_riesenfeld(&arr[..1], 2).is_err());
    assert!(lane_riesenfeld(&[[0.0, f64::INFINITY]], 1).is_err());
}

fn det3(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    // Triple product a · (b × c).
    a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
        + a[2] * (b[0] * c[1] - b[1] * c[0])
}

fn det4(m: [[f64; 4]; 4]) -> f64 {
    // Laplace expansion along the first vector.
    let minor = |skip: usize| {
        let cols: Vec<[f64; 3]> = (0..4)
            .filter(|&j| j != skip)
            .map(|j| [m[1][j], m[2][j], m[3][j]])
            .collect();
        det3(
            [cols[0][0], cols[1][0], cols[2][0]],
            [cols[0][1], cols[1][1], cols[2][1]],
            [cols[0][2], cols[1][2], cols[2][2]],
        )
    };
    (0..4)
        .map(|j| if j % 2 == 0 { 1.0 } else { -1.0 } * m[0][j] * minor(j))
        .sum()
}

fn diffs<const D: usize>(x: &[[f64; D]]) -> Vec<[f64; D]> {
    x.windows(2)
        .map(|w| std::array::from_fn(|d| w[1][d] - w[0][d]))
        .collect()
}

#[test]
fn lane_riesenfeld_degree_3_halves_l3() {
    let mut rng = Rng(31);
    for case in 0..300 {
        let n = 4 + case % 8;
        let x: Vec<[f64; 3]> = (0..n)
            .map(|_| {
                [
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                ]
            })
            .collect();
        let y = lane_riesenfeld(&x, 3).expect("refinement");
        assert_eq!(y.len(), 2 * n - 3);
        let dx = diffs(&x);
        let dy = diffs(&y);
        for j in 0..n - 3 {
            let d = det3(dx[j], dx[j + 1], dx[j + 2]);
            for jj in [2 * j, 2 * j + 1] {
                let e = det3(dy[jj], dy[jj + 1], dy[jj + 2]);
                assert!(
                    (e - d / 64.0).abs() < 1e-15 * (1.0 + d.abs()),
                    "case {case}"
                );
            }
        }
        // The same through eq. (8): each L_3 halves, the total is preserved.
        let lx = affine_lengths(&x).expect("finite");
        let ly = affine_lengths(&y).expect("finite");
        assert_eq!(ly.len(), 2 * lx.len());
        for (j, l) in lx.iter().enumerate() {
            let d = det3(dx[j], dx[j + 1], dx[j + 2]);
            assert!((l - d.signum() * d.abs().powf(1.0 / 6.0)).abs() < 1e-12);
            assert!((ly[2 * j] - l / 2.0).abs() < 1e-12 && (ly[2 * j + 1] - l / 2.0).abs() < 1e-12);
        }
        let total = affine_length(&x).expect("finite");
        assert!((affine_length(&y).expect("finite") - total).abs() < 1e-11);
    }
}

#[test]
fn lane_riesenfeld_degree_4_in_r4() {
    let mut rng = Rng(32);
    for case in 0..100 {
        let n = 5 + case % 6;
        let x: Vec<[f64; 4]> = (0..n)
            .map(|_| std::array::from_fn(|_| rng.uniform(-1.0, 1.0)))
            .collect();
        let y = lane_riesenfeld(&x, 4).expect("refinement");
        let dx = diffs(&x);
        let dy = diffs(&y);
        for j in 0..n - 4 {
            let d = det4([dx[j], dx[j + 1], dx[j + 2], dx[j + 3]]);
            for jj in [2 * j, 2 * j + 1] {
                let e = det4([dy[jj], dy[jj + 1], dy[jj + 2], dy[jj + 3]]);
                assert!(
                    (e - d / 1024.0).abs() < 1e-14 * (1.0 + d.abs()),
                    "case {case}"
                );
            }
        }
        let lx = affine_lengths(&x).expect("finite");
        for (j, l) in lx.iter().enumerate() {
            let d = det4([dx[j], dx[j + 1], dx[j + 2], dx[j + 3]]);
            assert!((l - d.signum() * d.abs().powf(0.1)).abs() < 1e-12);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Test 4: the uniform quadratic B-spline.
// ---------------------------------------------------------------------------------------------

#[test]
fn bspline_of_aal_polygon_is_curvature_continuous() {
    let mut rng = Rng(41);
    let mut worst = 0.0f64;
    for case in 0..300 {
        let start = fat_triple(&mut rng, case % 2 == 0);
        let ks: Vec<f64> = (0..7).map(|_| rng.uniform(-1.0, 3.5)).collect();
        let x = build_aal(start, &ks);
        let s = QuadraticBSpline::new(x.clone()).expect("valid");
        let joints = s.curvature_continuity().expect("no zero edges");
        assert_eq!(joints.len(), x.len() - 3);
        for j in &joints {
            worst = worst.max(j.relative_jump);
            assert!(j.relative_jump < 1e-9, "case {case}: {j:?}");
        }
        // Independent: κ from each side's Bézier arc at the joint.
        let bz = s.to_quadratic_beziers().expect("finite");
        for (j, jc) in joints.iter().enumerate() {
            let kb = |b: &conica::geom::Bezier, u: f64| {
                let (d1, d2) = (b.derivative(u, 1), b.derivative(u, 2));
                det2(d1, d2) / d1.length().powi(3)
            };
            assert!(rel_err(jc.left, kb(&bz[j], 1.0)) < 1e-9);
            assert!(rel_err(jc.right, kb(&bz[j + 1], 0.0)) < 1e-9);
        }
    }
    println!("AAL B-spline: worst relative curvature jump {worst:e}");
}

#[test]
fn bspline_of_non_aal_polygon_jumps_by_area_ratio() {
    let mut rng = Rng(42);
    for case in 0..300 {
        let n = 4 + case % 9;
        let x: Vec<DVec2> = (0..n).map(|_| rng.point()).collect();
        let s = QuadraticBSpline::new(x.clone()).expect("valid");
        let joints = s.curvature_continuity().expect("no zero edges");
        for (idx, jc) in joints.iter().enumerate() {
            let j = idx + 1;
            assert_eq!(jc.t, j as f64);
            let aj = det2(x[j] - x[j - 1], x[j + 1] - x[j]);
            let aj1 = det2(x[j + 1] - x[j], x[j + 2] - x[j + 1]);
            let ratio = jc.ratio.expect("left curvature nonzero");
            assert!(
                rel_err(ratio, aj1 / aj) < 1e-12,
                "case {case}: {ratio} vs {}",
                aj1 / aj
            );
            // The curvature itself at the joint: A / |v_j|³ from each side.
            let v3 = (x[j + 1] - x[j]).length().powi(3);
            assert!(rel_err(jc.left, aj / v3) < 1e-12 && rel_err(jc.right, aj1 / v3) < 1e-12);
            if rel_err(aj1, aj) > 1e-3 {
                assert!(jc.relative_jump > 1e-4);
            }
        }
    }
}

/// B_j^k(τ) for the knots t_j = j by the recursion of Käferböck's proof of Theorem 4.
fn basis(j: i64, k: u32, tau: f64) -> f64 {
    if k == 0 {
        let jf = j as f64;
        return if tau >= jf && tau < jf + 1.0 {
            1.0
        } else {
            0.0
        };
    }
    let (jf, kf) = (j as f64, k as f64);
    (tau - jf) / kf * basis(j, k - 1, tau) + (jf + kf + 1.0 - tau) / kf * basis(j + 1, k - 1, tau)
}

#[test]
fn bezier_chain_equals_bspline_basis_evaluation() {
    let mut rng = Rng(43);
    for case in 0..100 {
        let n = 3 + case % 10;
        let x: Vec<DVec2> = (0..n).map(|_| rng.point()).collect();
        let s = QuadraticBSpline::new(x.clone()).expect("valid");
        let (t0, t1) = s.domain();
        assert_eq!((t0, t1), (0.0, (n - 2) as f64));
        assert_eq!(s.breaks(), (1..n - 2).map(|j| j as f64).collect::<Vec<_>>());
        let pieces = s.bernstein_pieces().expect("polynomial");
        assert_eq!(pieces.len(), n - 2);
        for m in 0..=40 {
            // Avoid the very end (the basis recursion uses half-open intervals).
            let t = (t1 - 1e-12) * m as f64 / 40.0;
            let tau = t + 2.0;
            let want: DVec2 = (0..n).map(|j| basis(j as i64, 2, tau) * x[j]).sum();
            let unity: f64 = (0..n).map(|j| basis(j as i64, 2, tau)).sum();
            assert!((unity - 1.0).abs() < 1e-14);
            assert!((s.eval(t) - want).length() < 1e-14, "case {case}, t = {t}");
            let seg = (t.floor() as usize).min(n - 3);
            let (bz, a, b) = &pieces[seg];
            let u = (t - a) / (b - a);
            assert!((bz.eval(u) - want).length() < 1e-14);
            // Derivative against a central difference of the basis sum (away from joints).
            if (t - t.round()).abs() > 1e-3 {
                let h = 1e-6;
                let f = |tt: f64| -> DVec2 {
                    (0..n).map(|j| basis(j as i64, 2, tt + 2.0) * x[j]).sum()
                };
                let fd = (f(t + h) - f(t - h)) / (2.0 * h);
                assert!((s.deriv(t) - fd).length() < 1e-7);
                assert!((bz.derivative(u, 1) / (b - a) - s.deriv(t)).length() < 1e-13);
                assert!((bz.derivative(u, 2) - s.derivs(t, 2)[2]).length() < 1e-13);
                let kb = det2(bz.derivative(u, 1), bz.derivative(u, 2))
                    / bz.derivative(u, 1).length().powi(3);
                assert!(rel_err(s.curvature(t).expect("regular"), kb) < 1e-11);
            }
        }
        // Joint points are the edge midpoints.
        for j in 1..n - 2 {
            assert!((s.eval(j as f64) - 0.5 * (x[j] + x[j + 1])).length() < 1e-15);
        }
    }
}

#[test]
fn bspline_input_validation_and_serde() {
    assert!(matches!(
        QuadraticBSpline::new(vec![DVec2::ZERO, DVec2::X]),
        Err(GeomError::Invalid(_))
    ));
    assert!(matches!(
        QuadraticBSpline::new(vec![DVec2::ZERO, DVec2::X, DVec2::new(f64::NAN, 1.0)]),
        Err(GeomError::NonFinite(_))
    ));
    let s = QuadraticBSpline::new(vec![DVec2::ZERO, DVec2::X, DVec2::new(1.0, 1.0), DVec2::Y])
        .expect("valid");
    let json = serde_json::to_string(&s).expect("serialise");
    assert_eq!(
        json,
        r#"{"control":[[0.0,0.0],[1.0,0.0],[1.0,1.0],[0.0,1.0]]}"#
    );
    let back: QuadraticBSpline = serde_json::from_str(&json).expect("deserialise");
    assert_eq!(back, s);
    assert!(
        serde_json::from_str::<QuadraticBSpline>(r#"{"control":[[0.0,0.0],[1.0,0.0]]}"#).is_err()
    );
    // A zero edge: the joint's velocity vanishes, the check reports it instead of dividing by 0.
    let z = QuadraticBSpline::new(vec![DVec2::ZERO, DVec2::X, DVec2::X, DVec2::Y]).expect("valid");
    assert!(matches!(
        z.curvature_continuity(),
        Err(GeomError::Degenerate(_))
    ));
    assert!(matches!(z.curvature(1.0), Err(GeomError::Degenerate(_))));
    assert!(s.curvature(f64::NAN).is_err());
}

#[test]
fn osculating_conics_are_affinely_covariant() {
    // For x ↦ M x + t (det M ≠ 0, either sign), the conics of the image quadruple are the images
    // of the conics (same normalised coefficients), k is unchanged, A' = det(M) A, and the
    // curvatures scale by det(M)^(−2/3) (Lemma 2.5 of Ghosh–Petitjean–Vegter).
    let mut rng = Rng(51);
    let mut worst = 0.0f64;
    for case in 0..500 {
        let t = fat_triple(&mut rng, case % 2 == 0);
        let k = rng.uniform(-2.0, 3.8);
        let quad = [t[0], t[1], t[2], t[0] + (3.0 - k) * (t[2] - t[1])];
        let m = glam::DAffine2::from_mat2_translation(
            DMat2::from_cols(rng.point(), rng.point()),
            rng.point(),
        );
        let d = m.matrix2.determinant();
        if d.abs() < 0.1 {
            continue;
        }
        let quad2 = quad.map(|p| m.transform_point2(p));
        let (oc, oc2) = (
            osculating_conics(&quad, 1e-9).expect("AAL"),
            osculating_conics(&quad2, 1e-9).expect("AAL image"),
        );
        assert!((oc2.quad.k - oc.quad.k).abs() < 1e-9);
        assert!(rel_err(oc2.quad.a, d * oc.quad.a) < 1e-9);
        let cd = d.cbrt();
        for w in [
            OsculatingConic::Outer,
            OsculatingConic::Inner,
            OsculatingConic::Middle,
        ] {
            let image = oc.get(w).transformed(&m).expect("invertible").normalized();
            let direct = oc2.get(w);
            for (x, y) in image.coeffs().iter().zip(direct.coeffs()) {
                worst = worst.max((x - y).abs());
                assert!(
                    (x - y).abs() < 1e-8,
                    "case {case} {w:?}: {image:?} vs {direct:?}"
                );
            }
            let (ka, kb) = (
                oc.get(w).affine_curvature().expect("nd"),
                direct.affine_curvature().expect("nd"),
            );
            assert!(rel_err(kb, ka / (cd * cd)) < 1e-8, "case {case} {w:?}");
        }
    }
    println!("affine covariance of the osculating conics: worst coefficient difference {worst:e}");
}

#[test]
fn nearly_degenerate_k_close_to_four() {
    // k → 4⁻: the inner conic shrinks like (1 − k/4)^(1/2) but stays a valid ellipse.
    let t = [DVec2::ZERO, DVec2::X, DVec2::new(1.2, 0.9)];
    let a = det2(t[1] - t[0], t[2] - t[1]);
    for k in [3.99, 3.9999, 3.999999] {
        let quad = [t[0], t[1], t[2], t[0] + (3.0 - k) * (t[2] - t[1])];
        let oc = osculating_conics(&quad, 1e-9).expect("k < 4");
        let base = k / a.cbrt().powi(2);
        let q = (1.0 - k / 4.0).cbrt();
        let got = [oc.outer, oc.inner, oc.middle].map(|c| c.affine_curvature().expect("nd"));
        // k itself carries an error of ε relative to 4 − k. The inner conic is fixed by three
        // touching points that pair up (m_(i−1,i) → m_(i+1,i+2) as k → 4), which costs another
        // factor 1/(1 − k/4): the documented error growth of the construction.
        let tol = 1e-12 / (1.0 - k / 4.0);
        let tol_inner = 1e-15 / (1.0 - k / 4.0).powi(2);
        assert!(rel_err(got[0], base * q) < tol, "k = {k}: {}", got[0]);
        assert!(rel_err(got[1], base / q) < tol_inner, "k = {k}: {}", got[1]);
        assert!(rel_err(got[2], base) < tol, "k = {k}: {}", got[2]);
        // The outer ellipse is long and thin here (T of the normalised equation ~1e-14 at
        // k = 3.999999), below `Conic::kind`'s default threshold; decide with a finer one.
        for c in [oc.outer, oc.inner, oc.middle] {
            assert_eq!(c.kind_with_tol(1e-20), ConicKind::Ellipse, "k = {k}");
        }
    }
}

#[test]
fn osculating_conics_along_a_polyline() {
    // A long AAL polyline with varying k: entry i is the quadruple x_(i−1)..x_(i+2)'s conics.
    let start = [DVec2::ZERO, DVec2::X, DVec2::new(1.3, 0.8)];
    let ks = [1.0, 0.5, -0.3, 2.0, 0.0, 3.0, 1.5];
    let x = build_aal(start, &ks);
    let all = osculating_conics_along(&x, 1e-9);
    assert_eq!(all.len(), x.len());
    assert!(all[0].is_none() && all[x.len() - 2].is_none() && all[x.len() - 1].is_none());
    for i in 1..x.len() - 2 {
        let oc = all[i].expect("AAL quadruple");
        assert!((oc.quad.k - ks[i - 1]).abs() < 1e-12);
        for p in &x[i - 1..i + 3] {
            assert!(distance(&oc.outer, *p) < 1e-12);
        }
    }
    // A vertex moved off the equal-area condition: its quadruples drop out, others stay.
    let mut y = x.clone();
    y[5] += DVec2::new(0.05, 0.0);
    let some: Vec<bool> = osculating_conics_along(&y, 1e-9)
        .iter()
        .map(Option::is_some)
        .collect();
    assert_eq!(
        some,
        [
            false, true, true, false, false, false, false, true, false, false
        ]
    );
}

#[test]
fn bspline_as_param_curve_with_the_invariants() {
    // Through the ParamCurve trait: Euclidean curvature agrees with each Bézier piece's (via the
    // shared invariants code), and every piece is a parabola, so the affine curvature vanishes.
    use conica::geom::invariants::{affine_curvature, euclidean_curvature};
    let mut rng = Rng(61);
    let x = build_aal(fat_triple(&mut rng, true), &[1.0, 0.2, 2.5, 0.7, 1.9]);
    let s = QuadraticBSpline::new(x).expect("valid");
    let pieces = s.bernstein_pieces().expect("polynomial");
    for m in 0..50 {
        let t = 0.01 + (s.domain().1 - 0.02) * m as f64 / 49.0;
        let (bz, a, b) = pieces
            .iter()
            .find(|(_, a, b)| t >= *a && t <= *b)
            .expect("covered");
        let u = (t - a) / (b - a);
        let kb = euclidean_curvature(bz, u);
        assert!(rel_err(s.curvature(t).expect("regular"), kb) < 1e-10);
        assert!(rel_err(euclidean_curvature(&s, t), kb) < 1e-10);
        assert!(affine_curvature(&s, t).abs() < 1e-9);
    }
}

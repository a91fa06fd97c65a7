//! Tests of [`super::Path`]: construction, joints, reversal, affine maps, serde.

use super::*;

fn bz(pts: &[(f64, f64)]) -> Bezier {
    Bezier::new(pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect()).expect("valid")
}

/// Quadratic ending at (1, 0) with tangent (1, 0): end curvature
/// κ = 1/2 · [p₁ − p₀, p₂ − p₁] / |p₂ − p₁|³ = 1/2 · [(1, −0.5), (1, 0)] = 0.25.
fn incoming() -> Bezier {
    bz(&[(-1.0, 0.5), (0.0, 0.0), (1.0, 0.0)])
}

/// Cubic starting at (1, 0) with p₁ = (2, 0): κ(0) = 2/3 · [(1,0), (x − 2, y)] = 2y/3.
fn outgoing(p2: (f64, f64)) -> Bezier {
    bz(&[(1.0, 0.0), (2.0, 0.0), p2, (3.0, 1.0)])
}

#[test]
fn g2_joint_with_matched_closed_form_curvature() {
    // 2y/3 = 1/4 ⇒ y = 3/8.
    let p = Path::from_beziers(vec![incoming(), outgoing((2.5, 0.375))], false).expect("ok");
    let j = p.joints();
    assert_eq!(j.len(), 1);
    assert_eq!(j[0].kind, JointKind::G2);
    assert!((j[0].curvature.0 - 0.25).abs() < 1e-15);
    assert!((j[0].curvature.1 - 0.25).abs() < 1e-15);
    assert_eq!(j[0].t, 1.0);
    // Cross-check the one-sided curvatures with det(f', f'')/|f'|³ from the path's derivatives.
    let left = p.segments()[0].derivs_at(1.0, 2);
    let right = p.derivs(1.0, 2);
    let kl = det(left[1], left[2]) / left[1].length().powi(3);
    let kr = det(right[1], right[2]) / right[1].length().powi(3);
    assert!((kl - 0.25).abs() < 1e-14 && (kr - 0.25).abs() < 1e-14);
}

#[test]
fn g1_joint_when_curvature_jumps() {
    // y = 1/2 ⇒ κ⁺ = 1/3 versus κ⁻ = 1/4: relative jump 1/4.
    let p = Path::from_beziers(vec![incoming(), outgoing((2.5, 0.5))], false).expect("ok");
    let j = p.joints()[0];
    assert_eq!(j.kind, JointKind::G1);
    assert!((j.curvature.1 - 1.0 / 3.0).abs() < 1e-15);
    // A loose curvature tolerance accepts it as G2.
    let loose = JointTolerances {
        angle: 1e-4,
        curvature: 0.3,
    };
    assert_eq!(p.classify_joint(0, &loose).kind, JointKind::G2);
}

#[test]
fn corner_and_cusp() {
    // Outgoing handle (1, 0.1): turning angle atan(0.1).
    let b = bz(&[(1.0, 0.0), (2.0, 0.1), (2.5, 0.5), (3.0, 1.0)]);
    let p = Path::from_beziers(vec![incoming(), b], false).expect("ok");
    let j = p.joints()[0];
    assert_eq!(j.kind, JointKind::Corner);
    assert!((j.angle - 0.1f64.atan()).abs() < 1e-15);
    // Going straight back: a cusp, angle π.
    let back = bz(&[(1.0, 0.0), (0.0, 0.0), (-1.0, -1.0)]);
    let p = Path::from_beziers(vec![incoming(), back], false).expect("ok");
    let j = p.joints()[0];
    assert_eq!(j.kind, JointKind::Corner);
    assert!((j.angle.abs() - std::f64::consts::PI).abs() < 1e-15);
}

#[test]
fn zero_length_handles_use_first_nonzero_derivative() {
    // Outgoing cubic with p₁ = p₀: direction from f''(0) ∝ p₂ − p₀ = (1, 0): tangent-continuous.
    // [f'', f'''] ∝ [(1,0), (2,1)] = 1 ≠ 0: infinite curvature, hence G1 and not G2.
    let b = bz(&[(1.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 1.0)]);
    let p = Path::from_beziers(vec![incoming(), b], false).expect("ok");
    let j = p.joints()[0];
    assert_eq!(j.kind, JointKind::G1);
    assert!(j.angle.abs() < 1e-15);
    assert_eq!(j.curvature.1, f64::INFINITY);
    // Both handles collapsed, straight continuation along the x axis: p₀ = p₁ = p₂ gives the
    // direction p₃ − p₀, a line (κ = 0); the incoming line has κ = 0 too: G2.
    let line = bz(&[(0.0, 0.0), (1.0, 0.0)]);
    let c = bz(&[(1.0, 0.0), (1.0, 0.0), (1.0, 0.0), (3.0, 0.0)]);
    let p = Path::from_beziers(vec![line, c], false).expect("ok");
    assert_eq!(p.joints()[0].kind, JointKind::G2);
    // The incoming segment with a collapsed end handle: p₂ = p₃ on a cubic. Direction at the
    // end is p₃ − p₁ = (1, 0) (travel direction), and the outgoing line continues it.
    let a = bz(&[(-2.0, 1.0), (0.0, 0.0), (1.0, 0.0), (1.0, 0.0)]);
    let l = bz(&[(1.0, 0.0), (5.0, 0.0)]);
    let p = Path::from_beziers(vec![a, l], false).expect("ok");
    let j = p.joints()[0];
    assert!(j.angle.abs() < 1e-15, "{j:?}");
    assert_eq!(j.kind, JointKind::G1);
    // The control polygon turns from (2, −1) to (1, 0), counter-clockwise: the infinite
    // one-sided curvature must carry the sign of the interior's det(f', f'') > 0.
    let d = p.segments()[0].derivs_at(0.9, 2);
    assert!(det(d[1], d[2]) > 0.0);
    assert_eq!(j.curvature.0, f64::INFINITY);
}

#[test]
fn zero_length_segment_is_a_corner() {
    let l1 = bz(&[(0.0, 0.0), (1.0, 0.0)]);
    let dot = bz(&[(1.0, 0.0), (1.0, 0.0)]);
    let l2 = bz(&[(1.0, 0.0), (2.0, 0.0)]);
    let p = Path::from_beziers(vec![l1, dot, l2], false).expect("ok");
    let j = p.joints();
    assert_eq!(j[0].kind, JointKind::Corner);
    assert!(j[0].angle.is_nan());
}

/// Four cubic arcs approximating the unit circle with handle length k: every joint is G2 by
/// symmetry, with κ = 2/3 · k(1 − k)/k³ = 2(1 − k)/(3k²) on both sides.
fn circle(k: f64) -> Path {
    let q = |x: f64, y: f64, r: u32| {
        let (s, c) = (f64::from(r) * std::f64::consts::FRAC_PI_2).sin_cos();
        DVec2::new(c * x - s * y, s * x + c * y)
    };
    let segs = (0..4)
        .map(|r| {
            Bezier::new(vec![
                q(1.0, 0.0, r),
                q(1.0, k, r),
                q(k, 1.0, r),
                q(0.0, 1.0, r),
            ])
            .expect("valid")
        })
        .collect();
    Path::from_beziers(segs, true).expect("closed")
}

#[test]
fn closed_path_classifies_its_closing_joint() {
    let k = 0.5522847498;
    let p = circle(k);
    let j = p.joints();
    assert_eq!(j.len(), 4);
    let kappa = 2.0 * (1.0 - k) / (3.0 * k * k);
    for jt in &j {
        assert_eq!(jt.kind, JointKind::G2, "{jt:?}");
        assert!((jt.curvature.0 - kappa).abs() < 1e-12);
        assert!((jt.curvature.1 - kappa).abs() < 1e-12);
    }
    assert_eq!(j[3].index, 3);
    assert_eq!(j[3].t, 4.0);
    // A closed square: four corners of π/2.
    let sq = Path::polyline(
        &[
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 1.0),
        ],
        true,
    )
    .expect("square");
    let j = sq.joints();
    assert_eq!(j.len(), 4);
    for jt in j {
        assert_eq!(jt.kind, JointKind::Corner);
        assert!((jt.angle - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }
    // An open path has no closing joint.
    let open = Path::from_beziers(p.segments().to_vec(), false).expect("open");
    assert_eq!(open.joints().len(), 3);
}

#[test]
fn evaluation_is_continuous_across_joints_and_matches_segments() {
    let p = circle(0.55);
    assert_eq!(p.domain(), (0.0, 4.0));
    assert_eq!(p.breaks(), vec![1.0, 2.0, 3.0]);
    for i in 1..4 {
        let t = i as f64;
        let l = p.eval(t - 1e-12);
        let r = p.eval(t + 1e-12);
        assert!((l - r).length() < 1e-11);
        assert_eq!(p.eval(t), p.segments()[i].eval(0.0));
    }
    assert_eq!(p.eval(4.0), p.segments()[3].eval(1.0));
    assert!((p.eval(4.0) - p.eval(0.0)).length() < 1e-15);
    let d = p.derivs(2.25, 3);
    let e = p.segments()[2].derivs_at(0.25, 3);
    assert_eq!(d, e);
    let pieces = p.bernstein_pieces().expect("polynomial");
    assert_eq!(pieces.len(), 4);
    assert_eq!(pieces[2].1, 2.0);
    assert_eq!(pieces[2].2, 3.0);
    // Out-of-domain and NaN parameters do not panic.
    assert_eq!(p.eval(-3.0), p.start());
    assert_eq!(p.eval(9.0), p.end());
    assert!(p.eval(f64::NAN).is_nan());
}

#[test]
fn reversal_traverses_backwards_and_mirrors_joints() {
    let p = Path::from_beziers(
        vec![
            incoming(),
            outgoing((2.5, 0.375)),
            bz(&[(3.0, 1.0), (4.0, 3.0)]),
        ],
        false,
    )
    .expect("ok");
    let r = p.reversed();
    for k in 0..=30 {
        let t = k as f64 / 10.0;
        assert!((r.eval(3.0 - t) - p.eval(t)).length() < 1e-14);
    }
    let jp: Vec<_> = p.joints().iter().map(|j| j.kind).collect();
    let mut jr: Vec<_> = r.joints().iter().map(|j| j.kind).collect();
    jr.reverse();
    assert_eq!(jp, jr);
    // Curvature changes sign under reversal.
    let a = p.joints()[0].curvature;
    let b = r.joints()[1].curvature;
    assert!((a.0 + b.1).abs() < 1e-14 && (a.1 + b.0).abs() < 1e-14);
}

#[test]
fn affine_map_and_bounding_box() {
    let p = circle(0.5522847498);
    let m = DAffine2::from_cols_array(&[2.0, 0.5, -1.0, 0.3, 4.0, -2.0]);
    let q = p.transformed(&m);
    for k in 0..=40 {
        let t = k as f64 / 10.0;
        assert!((q.eval(t) - m.transform_point2(p.eval(t))).length() < 1e-12);
    }
    // The four arcs reach the axes' extremes exactly at their end points: box [−1, 1]².
    let (lo, hi) = p.bounding_box();
    assert!((lo + DVec2::ONE).length() < 1e-12 && (hi - DVec2::ONE).length() < 1e-12);
}

#[test]
fn rejects_bad_input_and_snaps_small_gaps() {
    assert!(Path::from_beziers(vec![], false).is_err());
    let far = bz(&[(1.1, 0.0), (2.0, 0.0)]);
    let e = Path::from_beziers(vec![incoming(), far], false);
    assert!(matches!(e, Err(GeomError::Invalid(_))));
    // Closed but not closing.
    assert!(Path::from_beziers(vec![incoming()], true).is_err());
    // Degree 4 is not a path segment.
    let quartic = bz(&[(1.0, 0.0), (2.0, 0.0), (3.0, 0.0), (4.0, 0.0), (5.0, 1.0)]);
    assert!(Path::from_beziers(vec![incoming(), quartic], false).is_err());
    // A gap of 1e-12 is snapped: evaluation at the joint is continuous to the bit.
    let near = bz(&[(1.0 + 1e-12, 0.0), (2.0, 0.0)]);
    let p = Path::from_beziers(vec![incoming(), near], false).expect("snapped");
    assert_eq!(p.segments()[1].points()[0], DVec2::new(1.0, 0.0));
    // Non-finite control points that bypassed Bezier::new (e.g. through serde) are rejected.
    let json =
        r#"{"segments":[{"points":[[0.0,0.0],[1.0,0.0]]},{"points":[[1.0,0.0]]}],"closed":false}"#;
    assert!(serde_json::from_str::<Path>(json).is_err());
    let bad = Bezier::new(vec![DVec2::new(1.0, 0.0), DVec2::new(2.0, 0.0)]).expect("ok");
    let mut bad2 = bad.clone();
    bad2.points_mut()[1] = DVec2::new(f64::NAN, 0.0);
    assert!(matches!(
        Path::from_beziers(vec![bad, bad2], false),
        Err(GeomError::NonFinite(_))
    ));
    assert!(Path::polyline(&[DVec2::ZERO], false).is_err());
}

#[test]
fn paths_feed_the_polynomial_algorithms() {
    // S-cubic (0,0),(1,1),(2,−1),(3,0): x = 3u, y = 3u(1 − u)(1 − 2u), so y'' = 0 at u = 1/2.
    // Two copies end to end: inflections at t = 0.5 and 1.5, and at the G1 joint t = 1 the
    // curvature flips from +1/√2 (end of the first copy) to −1/√2 (start of the second).
    let s1 = bz(&[(0.0, 0.0), (1.0, 1.0), (2.0, -1.0), (3.0, 0.0)]);
    let s2 = bz(&[(3.0, 0.0), (4.0, 1.0), (5.0, -1.0), (6.0, 0.0)]);
    let p = Path::from_beziers(vec![s1, s2], false).expect("ok");
    let j = p.joints()[0];
    assert_eq!(j.kind, JointKind::G1);
    let r = std::f64::consts::FRAC_1_SQRT_2;
    assert!((j.curvature.0 - r).abs() < 1e-15 && (j.curvature.1 + r).abs() < 1e-15);
    let infl = crate::geom::critical::inflections(&p);
    assert_eq!(infl.len(), 3, "{infl:?}");
    for (got, want) in infl.iter().zip([0.5, 1.0, 1.5]) {
        assert!((got - want).abs() < 1e-12, "{infl:?}");
    }
}

use proptest::prelude::*;

/// Random connected paths: degrees 1..=3, control points in [−10, 10]²; with `smooth`, the
/// first handle of every quadratic or cubic after the first segment continues the incoming
/// end handle (a G1 joint by construction).
fn random_path() -> impl Strategy<Value = (Path, bool)> {
    (
        prop::collection::vec(
            (
                1usize..=3,
                prop::collection::vec((-10.0f64..10.0, -10.0f64..10.0), 3),
            ),
            1..6,
        ),
        (-10.0f64..10.0, -10.0f64..10.0),
        any::<bool>(),
        prop::collection::vec(0.2f64..3.0, 6),
    )
        .prop_filter_map("degenerate handle", |(segs, start, smooth, lambdas)| {
            let mut out: Vec<Bezier> = Vec::new();
            let mut cur = DVec2::new(start.0, start.1);
            for (i, (deg, pts)) in segs.iter().enumerate() {
                let mut cp = vec![cur];
                cp.extend(pts.iter().take(*deg).map(|&(x, y)| DVec2::new(x, y)));
                if smooth && i > 0 && *deg >= 2 {
                    let prev = out[i - 1].points();
                    let h = cur - prev[prev.len() - 2];
                    if h.length() < 1e-3 {
                        return None;
                    }
                    cp[1] = cur + h * lambdas[i];
                }
                cur = cp[cp.len() - 1];
                out.push(Bezier::new(cp).ok()?);
            }
            let p = Path::from_beziers(out, false).ok()?;
            Some((p, smooth))
        })
}

proptest! {
    #[test]
    fn reversal_affine_maps_and_boxes((p, smooth) in random_path(),
                                      m in prop::array::uniform6(-3.0f64..3.0)) {
        let n = p.len() as f64;
        let r = p.reversed();
        prop_assert_eq!(&r.reversed(), &p);
        let scale = control_extent(p.segments()).max(1.0);
        let (lo, hi) = p.bounding_box();
        for k in 0..=50 {
            let t = n * k as f64 / 50.0;
            prop_assert!((r.eval(n - t) - p.eval(t)).length() < 1e-12 * scale);
            let q = p.eval(t);
            prop_assert!(q.cmpge(lo - 1e-9 * scale).all() && q.cmple(hi + 1e-9 * scale).all());
        }
        let kinds: Vec<_> = p.joints().iter().map(|j| j.kind).collect();
        let mut rkinds: Vec<_> = r.joints().iter().map(|j| j.kind).collect();
        rkinds.reverse();
        prop_assert_eq!(&kinds, &rkinds);
        if smooth {
            // Joints into a quadratic or cubic were built tangent-continuous (lines were not).
            for j in p.joints() {
                if p.segments()[j.index + 1].degree() >= 2 {
                    prop_assert!(j.kind != JointKind::Corner, "{:?}", j);
                }
            }
        }
        let map = DAffine2::from_cols_array(&m);
        if map.matrix2.determinant().abs() > 0.1 {
            let q = p.transformed(&map);
            for k in 0..=20 {
                let t = n * k as f64 / 20.0;
                let want = map.transform_point2(p.eval(t));
                prop_assert!((q.eval(t) - want).length() < 1e-11 * scale * 10.0);
            }
        }
    }
}

#[test]
fn serde_round_trip() {
    let p = circle(0.55);
    let s = serde_json::to_string(&p).expect("serialise");
    let q: Path = serde_json::from_str(&s).expect("deserialise");
    // serde_json's default float parser is not correctly rounded (its `float_roundtrip`
    // feature is), so compare to a few ulps.
    assert_eq!(p.len(), q.len());
    assert_eq!(p.is_closed(), q.is_closed());
    for (a, b) in p.segments().iter().zip(q.segments()) {
        for (u, v) in a.points().iter().zip(b.points()) {
            assert!((*u - *v).length() < 1e-15);
        }
    }
}

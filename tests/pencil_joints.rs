//! The pencil's G2 B-spline at inflections (issue 13, item 7): a wavy stroke drawn with the
//! default settings gives a B-spline whose only curvature jumps are at its inflection joints
//! (Käferböck 4.4: the affine arc length polylines of the inflection-free pieces share a vertex
//! near each inflection, where the curvature changes sign), reported as such and not as
//! defects; "Restore AAL" succeeds on every pencil stroke (≥ 100 random ones).
#![cfg(feature = "gui")]

use conica::app::editor::tools::pencil::{PencilOptions, restore_aal, stroke_curve};
use conica::geom::bspline::{JointKind, QuadraticBSpline};
use conica::geom::critical::inflections;
use conica::geom::stroke::StrokeSample;
use conica::geom::{AnyCurve, ParamCurve};
use glam::DVec2;

/// splitmix64.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// A hand-drawn-like stroke in screen pixels (zoom 1): a wave of random length, amplitude,
/// wave count and slant, sampled every ~3 px with half a pixel of jitter, as a pointer gives it.
fn wavy_stroke(rng: &mut Rng) -> Vec<StrokeSample> {
    let len = rng.range(150.0, 700.0);
    let amp = rng.range(10.0, 90.0);
    let waves = rng.range(0.6, 3.2);
    let slant = rng.range(-0.6, 0.6);
    let phase = rng.range(0.0, std::f64::consts::TAU);
    let f = |u: f64| {
        DVec2::new(
            len * u,
            slant * len * u + amp * (std::f64::consts::TAU * waves * u + phase).sin(),
        )
    };
    let dense: Vec<DVec2> = (0..=4000).map(|i| f(f64::from(i) / 4000.0)).collect();
    let mut out = Vec::new();
    let (mut acc, mut next) = (0.0, 0.0);
    for w in dense.windows(2) {
        let l = (w[1] - w[0]).length();
        while next <= acc + l {
            let u = if l > 0.0 { (next - acc) / l } else { 0.0 };
            let jitter = DVec2::new(rng.range(-0.5, 0.5), rng.range(-0.5, 0.5));
            out.push(StrokeSample {
                pos: w[0].lerp(w[1], u) + jitter,
                time: out.len() as f64 / 120.0,
            });
            next += 3.0;
        }
        acc += l;
    }
    out
}

fn bspline_of(c: &AnyCurve) -> Option<&QuadraticBSpline> {
    match c {
        AnyCurve::BSpline { bspline } => Some(bspline),
        _ => None,
    }
}

#[test]
fn pencil_bsplines_jump_only_at_their_inflection_joints_and_restore_aal_works() {
    let mut rng = Rng(0x0713_0007);
    let opts = PencilOptions::default();
    let (mut strokes, mut with_inflections, mut inflection_joints) = (0, 0, 0);
    let (mut restored, mut restored_infl) = (0, 0);
    let mut failures = Vec::new();
    for k in 0..120 {
        let samples = wavy_stroke(&mut rng);
        let (curve, _) = stroke_curve(&samples, &opts, 1.0)
            .unwrap_or_else(|e| panic!("stroke {k}: the pencil made no curve: {e}"));
        let Some(b) = bspline_of(&curve) else {
            // A stroke with a corner becomes a path (no B-spline joints to check).
            continue;
        };
        strokes += 1;
        let joints = b.joint_kinds().expect("joints");
        let infl = inflections(b).len();
        let n_infl = joints
            .iter()
            .filter(|j| j.kind == JointKind::Inflection)
            .count();
        if infl > 0 {
            with_inflections += 1;
            assert!(
                n_infl > 0,
                "stroke {k}: {infl} inflections but no inflection joint"
            );
        }
        inflection_joints += n_infl;
        for j in &joints {
            match j.kind {
                JointKind::Broken => failures.push(format!(
                    "stroke {k}: joint {} broken (jump {:.2e}, κ⁻ {:.3e}, κ⁺ {:.3e})",
                    j.joint.t, j.joint.relative_jump, j.joint.left, j.joint.right
                )),
                JointKind::Continuous => assert!(
                    j.joint.relative_jump <= conica::geom::bspline::JOINT_JUMP_TOL,
                    "stroke {k}: joint {} called continuous with jump {}",
                    j.joint.t,
                    j.joint.relative_jump
                ),
                JointKind::Inflection => {}
            }
        }
        // Every inflection joint is next to a sign change of the curvature (the shared vertex
        // of two pieces' polylines).
        for (i, j) in joints.iter().enumerate() {
            if j.kind == JointKind::Inflection {
                let near = (i.saturating_sub(1)..(i + 2).min(joints.len()))
                    .any(|m| joints[m].joint.left * joints[m].joint.right < 0.0);
                assert!(
                    near,
                    "stroke {k}: inflection joint {} without a sign change",
                    j.joint.t
                );
            }
        }
        match restore_aal(b) {
            Ok(r) => {
                assert_eq!(r.control().len(), b.control().len(), "stroke {k}");
                // The restored B-spline is the AAL polyline of the curve: continuous at every
                // joint but its inflection joints — also where an inflection lies in an end
                // span (each piece gets two edges, so its own area A and sign; see
                // `restore_aal`).
                let rk = r.joint_kinds().expect("joints");
                for j in &rk {
                    if j.kind == JointKind::Broken {
                        failures.push(format!(
                            "stroke {k}: restored, broken at joint {} of {} (jump {:.2e})",
                            j.joint.t,
                            rk.len(),
                            j.joint.relative_jump
                        ));
                    }
                }
                let n_restored_infl = rk
                    .iter()
                    .filter(|j| j.kind == JointKind::Inflection)
                    .count();
                if n_infl > 0 {
                    restored_infl += usize::from(n_restored_infl > 0);
                }
                restored += 1;
                let (a0, a1) = r.domain();
                assert!(r.eval(a0).is_finite() && r.eval(a1).is_finite());
            }
            Err(e) => failures.push(format!("stroke {k}: Restore AAL failed: {e}")),
        }
    }
    assert!(
        failures.is_empty(),
        "{} failure(s):\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(strokes >= 100, "only {strokes} strokes became B-splines");
    assert_eq!(restored, strokes, "Restore AAL works on every stroke");
    eprintln!(
        "{strokes} pencil B-splines ({with_inflections} with inflections, {inflection_joints} \
         inflection joints); Restore AAL: {restored} restored, {restored_infl} of them with \
         inflection joints, none broken"
    );
    assert!(with_inflections >= 50 && inflection_joints >= with_inflections);
}

//! Affine arc length polylines (Käferböck section 4): issue 2, section 6, tests 5, 7, 8, 9.

use conica::geom::aal::{AalParams, SamplingMode, affine_arc_length_polyline};
use conica::geom::{Bezier, ParamCurve, det};
use glam::DVec2;

#[derive(serde::Deserialize)]
struct Asset {
    control_points: Vec<[f64; 2]>,
}

fn asset(text: &str) -> Bezier {
    let a: Asset = serde_json::from_str(text).expect("asset parses");
    Bezier::new(a.control_points.iter().map(|p| DVec2::new(p[0], p[1])).collect()).expect("valid")
}

fn default_curve() -> Bezier {
    asset(include_str!("../assets/default-degree8.json"))
}

fn two_inflections() -> Bezier {
    asset(include_str!("../assets/two-inflections.json"))
}

/// Smooth affine curvature, Prop. 2.3 form: k = [f'', f'''] D^(−5/3) − ½ (D^(−2/3))'',
/// D = [f', f''] (temporary local reference).
fn k_smooth(c: &impl ParamCurve, t: f64) -> f64 {
    let f = c.derivs(t, 4);
    let d = det(f[1], f[2]);
    let d1 = det(f[1], f[3]);
    let d2 = det(f[2], f[3]) + det(f[1], f[4]);
    let dc = d.cbrt();
    det(f[2], f[3]) / dc.powi(5) + (d2 / dc.powi(5) - 5.0 / 3.0 * d1 * d1 / dc.powi(8)) / 3.0
}

fn max_rel_dev(c: &Bezier, res: &conica::geom::aal::AalPolyline) -> (f64, f64) {
    let mut worst = 0.0f64;
    let mut sum = 0.0;
    let mut cnt = 0;
    for i in 1..res.vertices.len() - 2 {
        if let Some(km) = res.kappa_m[i] {
            let tm = (res.params[i - 1] + res.params[i] + res.params[i + 1] + res.params[i + 2]) / 4.0;
            let k = k_smooth(c, tm);
            let r = ((km - k) / k).abs();
            worst = worst.max(r);
            sum += r;
            cnt += 1;
        }
    }
    (worst, sum / cnt as f64)
}

#[test]
fn explore() {
    let c = default_curve();
    for (mode, samples) in [
        (SamplingMode::AffineArcLength, None),
        (SamplingMode::AffineArcLength, Some(121)),
        (SamplingMode::AffineArcLength, Some(200)),
        (SamplingMode::AffineArcLength, Some(1000)),
        (SamplingMode::Parameter, Some(200)),
        (SamplingMode::Parameter, Some(1000)),
    ] {
        let mut p = AalParams::new(60);
        p.sampling = mode;
        p.samples = samples;
        match affine_arc_length_polyline(&c, &p) {
            Ok(res) => {
                let (w, m) = max_rel_dev(&c, &res);
                println!(
                    "{mode:?} {samples:?}: psi {:e} max {w:e} mean {m:e} iters {} end_off {} t1 {} ",
                    res.psi, res.pieces[0].golden.iterations, res.pieces[0].end_offset, res.pieces[0].golden.t1
                );
                let mut devs = String::new();
                for i in 1..res.vertices.len() - 2 {
                    if let Some(km) = res.kappa_m[i] {
                        let tm = (res.params[i - 1] + res.params[i] + res.params[i + 1] + res.params[i + 2]) / 4.0;
                        devs += &format!("{:.1e} ", (km - k_smooth(&c, tm)) / k_smooth(&c, tm));
                    }
                }
                println!("  {devs}");
            }
            Err(e) => println!("{mode:?} {samples:?}: error {e}"),
        }
    }
    let c = two_inflections();
    let res = affine_arc_length_polyline(&c, &AalParams::new(50)).expect("ok");
    println!("infl {:?}", res.inflections);
    for pc in &res.pieces {
        println!("{} {} A {:e} psi {:e} off {} {:?}", pc.first, pc.last, pc.a, pc.psi, pc.end_offset, pc.psi_range);
    }
}

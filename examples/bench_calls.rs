//! The bodies of `benches/{aal,conic_spline,discrete,geom}.rs` run a fixed number of times, for
//! instruction counts under callgrind that compare two commits exactly (criterion's adaptive
//! iteration counts and a shared machine's timing noise do not): `bench_calls NAME ITERS`, the
//! cost of one iteration being (I(ITERS) − I(0)) / ITERS. See `docs/bench-callgrind.md`. Also
//! the bodies of `benches/{formula,stroke}.rs` and the rest of `benches/discrete.rs`.
#[path = "common/glyphs.rs"]
mod glyphs;

use std::f64::consts::PI;
use std::hint::black_box;

use conica::geom::aal::{AalParams, affine_arc_length_polyline};
use conica::geom::bspline::QuadraticBSpline;
use conica::geom::conic_spline::{
    SplineKind, SplineOptions, Tolerance, optimal_conic_spline, optimal_parabolic_spline,
    optimal_spline_with,
};
use conica::geom::critical::{inflections, sextactic_points};
use conica::geom::curve::{Derivs, FnCurve};
use conica::geom::discrete::{chaikin, lane_riesenfeld, osculating_conics};
use conica::geom::formula::FormulaCurve;
use conica::geom::invariants::{affine_curvature, affine_curvature_dr};
use conica::geom::stroke::{StrokeOptions, StrokeSample, fit_stroke, stroke_bspline};
use conica::geom::{Bezier, ParamCurve};
use glam::DVec2;

#[derive(serde::Deserialize)]
struct Asset {
    control_points: Vec<[f64; 2]>,
}
fn asset(text: &str) -> Bezier {
    let a: Asset = serde_json::from_str(text).expect("asset");
    Bezier::new(
        a.control_points
            .iter()
            .map(|p| DVec2::new(p[0], p[1]))
            .collect(),
    )
    .expect("valid")
}
fn spiral() -> FnCurve<impl Fn(f64, usize) -> Derivs> {
    FnCurve {
        domain: (PI / 6.0, 2.0 * PI),
        f: |t: f64, _o: usize| {
            let mut d = [DVec2::ZERO; 7];
            for (k, dk) in d.iter_mut().enumerate() {
                let e = |j: usize| {
                    let a = t + j as f64 * 0.5 * PI;
                    DVec2::new(a.cos(), a.sin())
                };
                *dk = e(k) * t
                    + if k > 0 {
                        e(k - 1) * k as f64
                    } else {
                        DVec2::ZERO
                    };
            }
            d
        },
    }
}
fn segments() -> Vec<Bezier> {
    glyphs::glyph_segments(glyphs::SEGMENTS_JSON).expect("the glyph segments")
}

fn aal_seq(n: usize) -> Vec<DVec2> {
    let mut x = vec![DVec2::ZERO, DVec2::new(0.2, 0.0), DVec2::new(0.38, 0.05)];
    let mut i = 1;
    while x.len() < n {
        let k = if i % 2 == 0 { 0.3 } else { 0.5 };
        let next = x[i - 1] + (3.0 - k) * (x[i + 1] - x[i]);
        x.push(next);
        i += 1;
    }
    x
}
fn degree8() -> Bezier {
    let pts = [
        (0.0, 0.0),
        (1.0, 2.0),
        (2.5, 2.6),
        (4.0, 1.0),
        (5.0, -1.5),
        (6.5, -2.0),
        (8.0, 0.5),
        (9.0, 2.5),
        (10.0, 1.0),
    ];
    Bezier::new(pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect()).expect("finite")
}

/// `benches/formula.rs`'s spiral.
fn spiral_formula() -> FormulaCurve {
    FormulaCurve::parse("t*cos(t); t*sin(t)", "pi/6, 2*pi").expect("parses")
}

/// `benches/stroke.rs`'s stroke: xorshift64* with Box–Muller noise on a wave with one turn.
fn stroke() -> Vec<StrokeSample> {
    let mut state = 7u64;
    let mut uniform = || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        ((state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let mut normal = || {
        let (u1, u2) = (uniform(), uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    };
    let mut out = Vec::with_capacity(2000);
    let mut p = DVec2::ZERO;
    let mut x = 0.0f64;
    for i in 0..2000 {
        let dir = if i < 1000 {
            DVec2::new(1.0, (80.0 / 120.0) * (x / 120.0).cos()).normalize()
        } else {
            DVec2::new(-0.3, 1.0)
                .normalize()
                .rotate(DVec2::from_angle(0.002 * (i - 1000) as f64))
        };
        p += 3.0 * dir;
        x += 3.0 * dir.x;
        let noise = DVec2::new(normal(), normal()) * 0.5;
        out.push(StrokeSample {
            pos: p + noise,
            time: i as f64 / 120.0,
        });
    }
    out
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(name), Some(iters)) = (args.get(1), args.get(2)) else {
        eprintln!("usage: bench_calls NAME ITERS");
        std::process::exit(2);
    };
    let name = name.as_str();
    let iters: usize = iters.parse().expect("ITERS: a count");
    let def = asset(include_str!("../assets/default-degree8.json"));
    match name {
        "aal_default_degree8_n60" => {
            let p = AalParams::new(60);
            for _ in 0..iters {
                black_box(affine_arc_length_polyline(black_box(&def), black_box(&p)).ok());
            }
        }
        "aal_parts_inflections_and_cusps" => {
            for _ in 0..iters {
                let mut s = conica::geom::critical::inflections(black_box(&def));
                s.extend(conica::geom::critical::cusps(black_box(&def)));
                black_box(s);
            }
        }
        "aal_parts_fixed_t1" => {
            let p = AalParams::new(60);
            let t1 = affine_arc_length_polyline(&def, &p).expect("aal").pieces[0]
                .golden
                .t1;
            let mut fixed = p.clone();
            fixed.fixed_t1 = Some(vec![t1]);
            for _ in 0..iters {
                black_box(affine_arc_length_polyline(black_box(&def), black_box(&fixed)).ok());
            }
        }
        "aal_two_inflections_n50" => {
            let two = asset(include_str!("../assets/two-inflections.json"));
            let p = AalParams::new(50);
            for _ in 0..iters {
                black_box(affine_arc_length_polyline(black_box(&two), black_box(&p)).ok());
            }
        }
        "table1_all_16_splines" => {
            let s = spiral();
            let eps = [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8];
            for _ in 0..iters {
                for &e in &eps {
                    black_box(
                        optimal_parabolic_spline(&s, Tolerance::Absolute(e))
                            .map(|x| x.count)
                            .ok(),
                    );
                    black_box(
                        optimal_conic_spline(&s, Tolerance::Absolute(e))
                            .map(|x| x.count)
                            .ok(),
                    );
                }
            }
        }
        "spiral_1e-8_parabolic" => {
            let s = spiral();
            for _ in 0..iters {
                black_box(
                    optimal_parabolic_spline(&s, Tolerance::Absolute(1e-8))
                        .map(|x| x.count)
                        .ok(),
                );
            }
        }
        "spiral_1e-8_conic" => {
            let s = spiral();
            for _ in 0..iters {
                black_box(
                    optimal_conic_spline(&s, Tolerance::Absolute(1e-8))
                        .map(|x| x.count)
                        .ok(),
                );
            }
        }
        g if g.starts_with("glyphs_") => {
            // glyphs_{split,across}_{0.1,0.01}
            let parts: Vec<&str> = g.split('_').collect();
            let split_sextactic = parts[1] == "split";
            let tol: f64 = parts[2].parse().expect("tol");
            let segs = segments();
            let opts = SplineOptions {
                predict: false,
                split_sextactic,
            };
            for _ in 0..iters {
                for seg in &segs {
                    black_box(
                        optimal_spline_with(
                            seg,
                            Tolerance::Absolute(tol),
                            SplineKind::Parabolic,
                            &opts,
                        )
                        .map(|x| x.count)
                        .ok(),
                    );
                }
            }
        }
        "osculating_conics" => {
            let x = aal_seq(60);
            let quad = [x[10], x[11], x[12], x[13]];
            for _ in 0..iters {
                black_box(osculating_conics(black_box(&quad), 1e-9).ok());
            }
        }
        "affine_curvature" => {
            let b = degree8();
            for _ in 0..iters {
                black_box(affine_curvature(black_box(&b), black_box(0.37)));
            }
        }
        "affine_curvature_dr" => {
            let b = degree8();
            for _ in 0..iters {
                black_box(affine_curvature_dr(black_box(&b), black_box(0.37)));
            }
        }
        "dense_hausdorff" => {
            let b = degree8();
            let (s0, s1) = (
                conica::geom::hausdorff::CurveSample::new(&b, 0.1).expect("regular"),
                conica::geom::hausdorff::CurveSample::new(&b, 0.2).expect("regular"),
            );
            let arc = conica::geom::conic_arc::ConicArc::parabolic(s0.p, s0.tan, s1.p, s1.tan)
                .expect("a parabola");
            for _ in 0..iters {
                black_box(
                    conica::geom::hausdorff::dense_hausdorff(&b, 0.1, 0.2, black_box(&arc), 400)
                        .ok(),
                );
            }
        }
        "inflections_sextactic" => {
            let b = degree8();
            for _ in 0..iters {
                black_box((inflections(black_box(&b)), sextactic_points(black_box(&b))));
            }
        }
        "spiral_derivs_order6" => {
            let c = spiral_formula();
            for _ in 0..iters {
                black_box(c.derivs(black_box(1.234), 6));
            }
        }
        "spiral_derivs_order2" => {
            let c = spiral_formula();
            for _ in 0..iters {
                black_box(c.derivs(black_box(1.234), 2));
            }
        }
        "spiral_jets" => {
            let c = spiral_formula();
            for _ in 0..iters {
                black_box(c.jets(black_box(1.234)));
            }
        }
        "spiral_eval_point" => {
            let c = spiral_formula();
            for _ in 0..iters {
                black_box(c.eval(black_box(1.234)));
            }
        }
        "heavy_derivs_order6" => {
            let c = FormulaCurve::parse(
                "tanh(t)*exp(-t^2/3) + atan(t)/(2+sin(t)); sqrt(1+t^2)*ln(2+t) + t^t",
                "0.1, 2",
            )
            .expect("parses");
            for _ in 0..iters {
                black_box(c.derivs(black_box(0.77), 6));
            }
        }
        "parse_spiral" => {
            for _ in 0..iters {
                black_box(
                    FormulaCurve::parse(black_box("t*cos(t); t*sin(t)"), black_box("pi/6, 2*pi"))
                        .ok(),
                );
            }
        }
        "chaikin" => {
            let x = aal_seq(60);
            for _ in 0..iters {
                black_box(chaikin(black_box(&x), 4).ok());
            }
        }
        "lane_riesenfeld" => {
            let x3: Vec<[f64; 3]> = (0..60)
                .map(|j| {
                    let t = j as f64 * 0.1;
                    [t.cos(), t.sin(), 0.3 * t]
                })
                .collect();
            for _ in 0..iters {
                black_box(lane_riesenfeld(black_box(&x3), 3).ok());
            }
        }
        "curvature_continuity" => {
            let s = QuadraticBSpline::new(aal_seq(60)).expect("finite");
            for _ in 0..iters {
                black_box(black_box(&s).curvature_continuity().ok());
            }
        }
        "fit_stroke" => {
            let samples = stroke();
            let opts = StrokeOptions::default();
            for _ in 0..iters {
                black_box(fit_stroke(black_box(&samples), &opts).ok());
            }
        }
        "stroke_bspline" => {
            let samples = stroke();
            let fit = fit_stroke(&samples, &StrokeOptions::default()).expect("fit");
            for _ in 0..iters {
                black_box(stroke_bspline(black_box(&fit), 0.5).ok());
            }
        }
        "dump" => {
            // Every result these benchmarks compute, printed exactly (f64 as shortest round-trip
            // text), for comparing two commits' outputs bit for bit (`bench_calls dump 1`).
            let segs = segments();
            for split_sextactic in [true, false] {
                let opts = SplineOptions {
                    predict: false,
                    split_sextactic,
                };
                for tol in [0.1, 0.01] {
                    for seg in &segs {
                        let r = optimal_spline_with(
                            seg,
                            Tolerance::Absolute(tol),
                            SplineKind::Parabolic,
                            &opts,
                        );
                        println!("{:?}", r.map(|x| serde_json::to_string(&x).ok()).ok());
                    }
                }
            }
            let s = spiral();
            for e in [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8] {
                for r in [
                    optimal_parabolic_spline(&s, Tolerance::Absolute(e)),
                    optimal_conic_spline(&s, Tolerance::Absolute(e)),
                ] {
                    println!("{:?}", r.map(|x| serde_json::to_string(&x).ok()).ok());
                }
            }
            for n in [50, 60] {
                println!(
                    "{:?}",
                    affine_arc_length_polyline(&def, &AalParams::new(n)).ok()
                );
            }
            let b = degree8();
            println!("{:?} {:?}", inflections(&b), sextactic_points(&b));
            println!("{:?}", conica::geom::critical::cusps(&def));
            println!(
                "{:?} {:?}",
                affine_curvature(&b, 0.37),
                affine_curvature_dr(&b, 0.37)
            );
            let x = aal_seq(60);
            println!(
                "{:?}",
                osculating_conics(&[x[10], x[11], x[12], x[13]], 1e-9).ok()
            );
            println!("{:?}", chaikin(&x, 4).ok());
            let fit = fit_stroke(&stroke(), &StrokeOptions::default());
            println!("{:?}", fit.map(|f| serde_json::to_string(&f).ok()).ok());
            let c = spiral_formula();
            println!("{:?} {:?}", c.derivs(1.234, 6), c.jets(1.234));
            for (t0, t1) in [(0.1, 0.2), (0.3, 0.34), (0.6, 0.75)] {
                let s0 = conica::geom::hausdorff::CurveSample::new(&b, t0);
                let s1 = conica::geom::hausdorff::CurveSample::new(&b, t1);
                if let (Some(s0), Some(s1)) = (s0, s1)
                    && let Ok(arc) =
                        conica::geom::conic_arc::ConicArc::parabolic(s0.p, s0.tan, s1.p, s1.tan)
                {
                    for n in [24, 400] {
                        let h = conica::geom::hausdorff::dense_hausdorff(&b, t0, t1, &arc, n);
                        println!("dense {t0} {t1} {n}: {:?}", h.ok());
                    }
                }
            }
        }
        _ => panic!("unknown {name}"),
    }
}

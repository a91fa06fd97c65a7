//! Peer comparison on the glyph outlines: Conica's optimal parabolic spline (Ghosh–Petitjean–Vegter)
//! against kurbo's `CubicBez::to_quads` and fontTools' cu2qu `curve_to_quadratic`, per cubic
//! segment of `segments.json`, at 1, 0.1 and 0.01 font units.
//!
//! ```text
//! python3 examples/cu2qu_compare.py            # writes target/cu2qu_splines.json, times cu2qu
//! cargo run --release --example quad_compare [SEGMENTS_JSON] [CU2QU_JSON]
//! ```
//!
//! For each method: the number of quadratic pieces, the true two-sided Hausdorff distance between
//! each cubic and its quadratic spline measured by Conica's dense checker
//! (`hausdorff::dense_hausdorff_fns`, the same for all three), the number of segments whose
//! spline is not tangent to the cubic at the segment ends (G1 across segment joints), and the time
//! per segment (cu2qu's from the Python script, compiled module).

use std::time::Instant;

#[path = "common/glyphs.rs"]
mod glyphs;

use anyhow::Context;
use conica::geom::Bezier;
use conica::geom::ParamCurve;
use conica::geom::conic_spline::{
    ConicSpline, FastBezier, SplineKind, SplineOptions, Tolerance, optimal_spline_with,
    repeat_final_trial,
};
use conica::geom::hausdorff::dense_hausdorff_fns;
use glam::DVec2;
use kurbo::{CubicBez, Point};

/// A quadratic spline: pieces (q0, q1, q2).
type Quads = Vec<[DVec2; 3]>;

fn quad_eval(q: &[DVec2; 3], u: f64) -> (DVec2, DVec2) {
    let p = q[0] * (1.0 - u) * (1.0 - u) + q[1] * 2.0 * u * (1.0 - u) + q[2] * u * u;
    let d = (q[1] - q[0]) * 2.0 * (1.0 - u) + (q[2] - q[1]) * 2.0 * u;
    (p, d)
}

/// True two-sided Hausdorff distance between the cubic and the whole quadratic spline.
fn true_error(cubic: &Bezier, quads: &Quads) -> f64 {
    let k = quads.len();
    let spline = |v: f64| -> (DVec2, DVec2) {
        let i = (v.floor().max(0.0) as usize).min(k - 1);
        quad_eval(&quads[i], (v - i as f64).clamp(0.0, 1.0))
    };
    let cub = |t: f64| -> (DVec2, DVec2) {
        let d = cubic.derivs(t, 1);
        (d[0], d[1])
    };
    let n = (60 * k).max(400);
    dense_hausdorff_fns(&cub, (0.0, 1.0), &spline, (0.0, k as f64), n).unwrap_or(f64::INFINITY)
}

/// Whether the spline is tangent to the cubic at both segment ends (angle below 1e-9 rad).
fn g1_at_ends(cubic: &Bezier, quads: &Quads) -> bool {
    let (Some(first), Some(last)) = (quads.first(), quads.last()) else {
        return false;
    };
    let t0 = cubic.deriv(0.0).normalize_or_zero();
    let t1 = cubic.deriv(1.0).normalize_or_zero();
    let q0 = (first[1] - first[0]).normalize_or_zero();
    let q1 = (last[2] - last[1]).normalize_or_zero();
    let ok = |a: DVec2, b: DVec2| a.perp_dot(b).abs() < 1e-9 && a.dot(b) > 0.0;
    ok(t0, q0) && ok(t1, q1)
}

/// Seconds to repeat, for every arc of the splines, the full trial that ended its search (the
/// certificate: grid, checks and refinement from the arc's extrema;
/// `conic_spline::repeat_final_trial`), on the `FastBezier` evaluation the search uses (best of
/// 3): the part of the conversion that certifies, as opposed to the part that searches.
fn certificate_seconds(cubics: &[Bezier], splines: &[ConicSpline]) -> anyhow::Result<f64> {
    let fast: Vec<FastBezier> = cubics
        .iter()
        .map(|c| FastBezier::new(c.points(), 0.0, 1.0).context("cubic segment"))
        .collect::<anyhow::Result<_>>()?;
    let mut best = f64::INFINITY;
    let mut checked = 0usize;
    for _ in 0..3 {
        checked = 0;
        let t = Instant::now();
        for (curve, s) in fast.iter().zip(splines) {
            for a in s.arcs.iter().filter(|a| a.arc.is_some()) {
                let h = repeat_final_trial(curve, a, SplineKind::Parabolic)
                    .context("the repeated certificate finds no arc")?;
                anyhow::ensure!(
                    (h - a.hausdorff).abs() <= 1e-9 * a.hausdorff.max(1e-300),
                    "the repeated certificate disagrees: {h} against {}",
                    a.hausdorff
                );
                checked += 1;
            }
        }
        best = best.min(t.elapsed().as_secs_f64());
    }
    anyhow::ensure!(checked > 0, "no arc to certify");
    Ok(best)
}

struct Row {
    name: &'static str,
    count: usize,
    max_err: f64,
    over: usize,
    not_g1: usize,
    us: f64,
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let seg_path = args
        .get(1)
        .cloned()
        .unwrap_or_else(|| glyphs::SEGMENTS_JSON.into());
    let cu2qu_path = args
        .get(2)
        .cloned()
        .unwrap_or_else(|| "target/cu2qu_splines.json".into());
    let cubics = glyphs::glyph_segments(&seg_path)?;
    let cu2qu: Option<serde_json::Value> = std::fs::read_to_string(&cu2qu_path)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    if cu2qu.is_none() {
        eprintln!(
            "({cu2qu_path} not found: run examples/cu2qu_compare.py first for the cu2qu rows)"
        );
    }
    println!("{} cubic segments from {seg_path}\n", cubics.len());
    println!(
        "| tol (units) | method | quadratics | max true error | segments over tol | segments not G1 at ends | µs / segment |"
    );
    println!("|---|---|---|---|---|---|---|");
    for tol in [1.0, 0.1, 0.01] {
        let mut rows = Vec::new();
        // Ours, both modes: time the conversion alone (best of 3), then measure.
        for (name, opts) in [
            (
                "conica GPV parabolic (split at sextactic)",
                SplineOptions {
                    predict: false,
                    split_sextactic: true,
                },
            ),
            (
                "conica GPV parabolic (across sextactic)",
                SplineOptions {
                    predict: false,
                    split_sextactic: false,
                },
            ),
        ] {
            let mut ours = Vec::new();
            let mut best = f64::INFINITY;
            for _ in 0..3 {
                let t = Instant::now();
                ours = cubics
                    .iter()
                    .map(|c| {
                        optimal_spline_with(
                            c,
                            Tolerance::Absolute(tol),
                            SplineKind::Parabolic,
                            &opts,
                        )
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                best = best.min(t.elapsed().as_secs_f64());
            }
            let ours_q: Vec<Quads> = ours
                .iter()
                .map(|s| {
                    s.arcs
                        .iter()
                        .map(|a| match a.bezier {
                            Some(b) => [a.p0, b.p1, a.p2],
                            None => [a.p0, 0.5 * (a.p0 + a.p2), a.p2],
                        })
                        .collect()
                })
                .collect();
            let reported_over = ours.iter().filter(|s| s.max_hausdorff > tol).count();
            anyhow::ensure!(
                reported_over == 0,
                "a reported certificate exceeds the tolerance"
            );
            let cert = certificate_seconds(&cubics, &ours)?;
            println!(
                "<!-- {name} at {tol}: {:.2} µs / segment, of which the certificates {:.2} -->",
                best / cubics.len() as f64 * 1e6,
                cert / cubics.len() as f64 * 1e6
            );
            rows.push((name, ours_q, best / cubics.len() as f64 * 1e6));
        }
        // kurbo.
        let kc: Vec<CubicBez> = cubics
            .iter()
            .map(|c| {
                let p = c.points();
                let pt = |q: DVec2| Point::new(q.x, q.y);
                CubicBez::new(pt(p[0]), pt(p[1]), pt(p[2]), pt(p[3]))
            })
            .collect();
        let mut kq: Vec<Quads> = Vec::new();
        let mut best = f64::INFINITY;
        for _ in 0..3 {
            let t = Instant::now();
            kq = kc
                .iter()
                .map(|c| {
                    c.to_quads(tol)
                        .map(|(_, _, q)| {
                            let v = |p: Point| DVec2::new(p.x, p.y);
                            [v(q.p0), v(q.p1), v(q.p2)]
                        })
                        .collect()
                })
                .collect();
            best = best.min(t.elapsed().as_secs_f64());
        }
        rows.push(("kurbo to_quads", kq, best / cubics.len() as f64 * 1e6));
        // cu2qu (from the Python run).
        if let Some(cq) = cu2qu.as_ref().and_then(|j| j.get(format!("{tol:?}"))) {
            let us = cq["us_per_segment"].as_f64().unwrap_or(f64::NAN);
            let mut all = Vec::new();
            for sp in cq["splines"].as_array().context("splines")? {
                let pts: Vec<DVec2> = sp
                    .as_array()
                    .context("points")?
                    .iter()
                    .filter_map(|p| Some(DVec2::new(p[0].as_f64()?, p[1].as_f64()?)))
                    .collect();
                let n = pts.len() - 2; // off-curve points
                let on = |i: usize| -> DVec2 {
                    if i == 0 {
                        pts[0]
                    } else if i == n {
                        pts[n + 1]
                    } else {
                        0.5 * (pts[i] + pts[i + 1])
                    }
                };
                all.push(
                    (1..=n)
                        .map(|i| [on(i - 1), pts[i], on(i)])
                        .collect::<Quads>(),
                );
            }
            anyhow::ensure!(
                all.len() == cubics.len(),
                "cu2qu file does not match the segments"
            );
            rows.push(("fontTools cu2qu", all, us));
        }
        for (name, quads, us) in rows {
            let errs: Vec<f64> = cubics
                .iter()
                .zip(&quads)
                .map(|(c, q)| true_error(c, q))
                .collect();
            let r = Row {
                name,
                count: quads.iter().map(|q| q.len()).sum(),
                max_err: errs.iter().copied().fold(0.0, f64::max),
                over: errs.iter().filter(|&&e| e > tol * (1.0 + 1e-6)).count(),
                not_g1: cubics
                    .iter()
                    .zip(&quads)
                    .filter(|(c, q)| !g1_at_ends(c, q))
                    .count(),
                us,
            };
            println!(
                "| {tol} | {} | {} | {:.6} | {} | {} | {:.2} |",
                r.name, r.count, r.max_err, r.over, r.not_g1, r.us
            );
        }
    }
    Ok(())
}

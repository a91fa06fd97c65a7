//! Temporary: prints every number of a set of computations bit-exactly, to diff two versions.
#[path = "common/glyphs.rs"]
mod glyphs;
use conica::geom::aal::{AalParams, affine_arc_length_polyline};
use conica::geom::conic_spline::{SplineKind, SplineOptions, Tolerance, optimal_spline_with};
use conica::geom::formula::FormulaCurve;
use conica::geom::{Bezier, ParamCurve};
use glam::DVec2;
use std::fmt::Write;

fn spline_fp(out: &mut String, name: &str, c: &impl ParamCurve, tol: f64, kind: SplineKind) {
    match optimal_spline_with(c, Tolerance::Absolute(tol), kind, &SplineOptions::default()) {
        Ok(s) => {
            let _ = write!(
                out,
                "{name} {tol:e} {kind:?} n={} pred={:x} max={:x}",
                s.count,
                s.predicted.real.to_bits(),
                s.max_hausdorff.to_bits()
            );
            for a in &s.arcs {
                let _ = write!(out, " {:x}/{:x}", a.t1.to_bits(), a.hausdorff.to_bits());
            }
            out.push('\n');
        }
        Err(e) => {
            let _ = writeln!(out, "{name} {tol:e} {kind:?} ERR {e}");
        }
    }
}

fn main() {
    let mut out = String::new();
    let segs = glyphs::glyph_segments(glyphs::SEGMENTS_JSON).unwrap_or_default();
    let step = (segs.len() / 300).max(1);
    for (i, s) in segs.iter().enumerate().step_by(step) {
        for tol in [0.1, 0.01] {
            spline_fp(&mut out, &format!("seg{i}"), s, tol, SplineKind::Parabolic);
        }
        spline_fp(&mut out, &format!("seg{i}"), s, 0.1, SplineKind::Conic);
    }
    let forms = [
        ("t*cos(t); t*sin(t)", "pi/6, 2*pi"),
        ("cos(t)^3; sin(t)^3", "0.1, 1.4"),
        ("t; t^3 - t", "-2, 2"),
        ("t^2; t^3", "-1, 1"),
        ("cos(t) + 0.3*cos(3*t); sin(t) - 0.3*sin(3*t)", "0, 6"),
    ];
    for (f, r) in forms {
        let c = FormulaCurve::parse(f, r).expect("formula");
        let _ = writeln!(
            out,
            "{f} infl {:?}",
            conica::geom::critical::inflections(&c)
                .iter()
                .map(|t| format!("{:x}", t.to_bits()))
                .collect::<Vec<_>>()
        );
        let _ = writeln!(
            out,
            "{f} cusps {:?}",
            conica::geom::critical::cusps(&c)
                .iter()
                .map(|t| format!("{:x}", t.to_bits()))
                .collect::<Vec<_>>()
        );
        for tol in [1e-2, 1e-4] {
            spline_fp(&mut out, f, &c, tol, SplineKind::Parabolic);
            spline_fp(&mut out, f, &c, tol, SplineKind::Conic);
        }
        match affine_arc_length_polyline(&c, &AalParams::new(30)) {
            Ok(p) => {
                let _ = write!(out, "{f} aal psi={:x}", p.psi.to_bits());
                for v in &p.vertices {
                    let _ = write!(out, " {:x},{:x}", v.x.to_bits(), v.y.to_bits());
                }
                for pc in &p.pieces {
                    let _ = write!(
                        out,
                        " it={} ev={}",
                        pc.golden.iterations, pc.golden.evaluations
                    );
                }
                out.push('\n');
            }
            Err(e) => {
                let _ = writeln!(out, "{f} aal ERR {e}");
            }
        }
    }
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/default-degree8.json"
    ))
    .expect("asset");
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    let pts: Vec<DVec2> = v["control_points"]
        .as_array()
        .expect("cp")
        .iter()
        .map(|p| DVec2::new(p[0].as_f64().unwrap_or(0.0), p[1].as_f64().unwrap_or(0.0)))
        .collect();
    let b = Bezier::new(pts).expect("bez");
    for n in [20, 60, 100] {
        let p = affine_arc_length_polyline(&b, &AalParams::new(n)).expect("aal");
        let _ = write!(out, "deg8 n={n} psi={:x}", p.psi.to_bits());
        for v in &p.vertices {
            let _ = write!(out, " {:x},{:x}", v.x.to_bits(), v.y.to_bits());
        }
        for pc in &p.pieces {
            let _ = write!(
                out,
                " it={} ev={} t1={:x}",
                pc.golden.iterations,
                pc.golden.evaluations,
                pc.golden.t1.to_bits()
            );
        }
        out.push('\n');
    }
    for tol in [1e-2, 1e-4, 1e-6] {
        spline_fp(&mut out, "deg8", &b, tol, SplineKind::Parabolic);
        spline_fp(&mut out, "deg8", &b, tol, SplineKind::Conic);
    }
    print!("{out}");
}

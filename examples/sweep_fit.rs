//! Robustness sweep: every curve of every SVG file in `../shared/data/svg` fitted by the optimal
//! parabolic and conic splines at relative tolerances 1e-2, 1e-3 and 1e-4; prints every failure
//! and the totals. Then the affine arc length polyline (40 edges) of every curve: the errors by
//! kind (a straight curve or a corner is an error of the construction, with its reason), and
//! any polyline with a non-finite vertex or a "non-finite input" error (there should be none:
//! the files hold no NaN).
//!
//! ```text
//! cargo run --release --example sweep_fit [DIR]
//! ```
use conica::app::svg_import::{ImportOptions, import_svg};
use conica::geom::GeomError;
use conica::geom::aal::{AalParams, affine_arc_length_polyline};
use conica::geom::conic_spline::{Tolerance, optimal_conic_spline, optimal_parabolic_spline};

fn main() -> anyhow::Result<()> {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "../shared/data/svg".into());
    let mut files: Vec<_> = std::fs::read_dir(&dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "svg"))
        .collect();
    files.sort();
    let (mut fits, mut failures) = (0usize, 0usize);
    let t = std::time::Instant::now();
    for f in &files {
        let text = std::fs::read_to_string(f)?;
        let doc = import_svg(&text, &ImportOptions::default())?.document;
        for (i, c) in doc.curves.iter().enumerate() {
            for tol in [1e-2, 1e-3, 1e-4] {
                for (kind, r) in [
                    (
                        "parabolic",
                        optimal_parabolic_spline(&c.curve, Tolerance::Relative(tol)),
                    ),
                    (
                        "conic",
                        optimal_conic_spline(&c.curve, Tolerance::Relative(tol)),
                    ),
                ] {
                    fits += 1;
                    if let Err(e) = r {
                        failures += 1;
                        println!("{} curve {i} {kind} {tol}: {e}", f.display());
                    }
                }
            }
        }
    }
    println!(
        "{fits} fits of {} files, {failures} failures, {:.1} s",
        files.len(),
        t.elapsed().as_secs_f64()
    );
    let (mut built, mut bad) = (0usize, 0usize);
    let mut reasons: std::collections::BTreeMap<String, usize> = Default::default();
    for f in &files {
        let text = std::fs::read_to_string(f)?;
        let doc = import_svg(&text, &ImportOptions::default())?.document;
        for (i, c) in doc.curves.iter().enumerate() {
            match affine_arc_length_polyline(&c.curve, &AalParams::new(40)) {
                Ok(p) if p.vertices.iter().all(|v| v.is_finite()) => built += 1,
                Ok(_) => {
                    bad += 1;
                    println!(
                        "{} curve {i}: polyline with a non-finite vertex",
                        f.display()
                    );
                }
                Err(GeomError::NonFinite(m)) => {
                    bad += 1;
                    println!("{} curve {i}: {m}", f.display());
                }
                Err(e) => {
                    // The reason without its numbers (up to a bracket, digits as N).
                    let text = e.to_string();
                    let mut r = String::new();
                    for ch in text.chars().take_while(|&ch| ch != '(') {
                        if !(ch.is_ascii_digit() && r.ends_with('N')) {
                            r.push(if ch.is_ascii_digit() { 'N' } else { ch });
                        }
                    }
                    *reasons.entry(r.trim().to_string()).or_default() += 1;
                }
            }
        }
    }
    println!("AAL polylines (40 edges): {built} built, {bad} non-finite; errors by reason:");
    for (r, n) in reasons {
        println!("  {n} × {r}");
    }
    Ok(())
}

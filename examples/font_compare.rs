//! `font-quadratic` against fontTools' cu2qu and kurbo's `CubicBez::approx_spline` (cu2qu's
//! algorithm, compiled Rust) on the shared fonts.
//!
//! ```text
//! python3 examples/cu2qu_compare.py ../shared/data/glyphs/segments.json
//! python3 examples/cu2qu_font.py ../shared/data/fonts/NimbusRoman-Regular.otf target/cu2qu_glyphs.json
//! python3 examples/cu2qu_font.py ../shared/data/fonts/NimbusRoman-Regular.otf target/cu2qu_all.json ALL
//! cargo run --release --no-default-features --example font_compare [DATA_DIR]
//! ```
//!
//! Prints, per tolerance (1, 0.1, 0.01 font units): the stored points of the 962 cubics of
//! `glyphs/segments.json`, each converted on its own as segment mode does (ours) beside cu2qu's
//! (from `cu2qu_compare.py`'s JSON), each with its start point; the stored TrueType points of A–Z a–z 0–9
//! (segment and contour mode, and contour mode with `--smooth`, ours; cu2qu's from its JSON; the
//! source's), and for the whole font
//! in segment mode at each tolerance the time per cubic segment on one core (rayon with one
//! thread), beside kurbo's `approx_spline` on the same segments and cu2qu's from its JSON (run
//! the Python script just before, on the same machine, for comparable numbers).

use std::path::{Path, PathBuf};
use std::time::Instant;

use conica::app::font::convert::{
    ConvertOptions, Mode, convert_masters, convert_outlines, read_outlines,
};
use conica::app::font::{FontFile, Segment};
use conica::geom::quadratic_run::{RunOptions, Target, end_tangents, minimal_run};
use kurbo::{CubicBez, Point};

// Its default path goes unused: the segments are read from the data folder given.
#[allow(dead_code)]
#[path = "common/glyphs.rs"]
mod glyphs;

const CHARS: &str = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";

fn data_dir(arg: Option<String>) -> PathBuf {
    if let Some(a) = arg {
        return PathBuf::from(a);
    }
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    for c in [
        here.join("../shared/data"),
        PathBuf::from("/work/shared/data"),
    ] {
        if c.is_dir() {
            return c;
        }
    }
    here.join("../shared/data")
}

fn cu2qu(path: &str) -> Option<serde_json::Value> {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
}

/// Stored TrueType points of the segments of `glyphs/segments.json`, each converted on its
/// own as segment mode converts a cubic (`minimal_run` with the cubic's own end tangents) and
/// counted with its start point; beside cu2qu's from `target/cu2qu_splines.json`
/// (`python3 examples/cu2qu_compare.py`), counted the same way.
fn segments_table(data: &Path) -> anyhow::Result<()> {
    let path = data.join("glyphs/segments.json");
    let segs = glyphs::glyph_segments(&path.to_string_lossy())?;
    let splines = cu2qu("target/cu2qu_splines.json");
    println!(
        "{} cubic segments of glyphs/segments.json, each with its start point:\n",
        segs.len()
    );
    println!("| T | cu2qu | ours (segment mode per cubic) |");
    println!("|---|---|---|");
    for tol in [1.0, 0.1, 0.01] {
        let mut ours = segs.len();
        for b in &segs {
            let p = b.points();
            anyhow::ensure!(p.len() == 4, "a segment that is not a cubic");
            let target = Target::new(vec![[p[0], p[1], p[2], p[3]]])?;
            let tangents = end_tangents(&target)?;
            let opts = RunOptions {
                tight_report: false,
                ..RunOptions::default()
            };
            ours += minimal_run(&target, tol, tangents, None, &opts)?
                .run
                .off
                .len();
        }
        let key = format!("{tol:?}");
        let theirs = splines.as_ref().and_then(|v| {
            v[&key]["splines"].as_array().map(|a| {
                a.iter()
                    .map(|r| r.as_array().map_or(0, |r| r.len().saturating_sub(2)) + 1)
                    .sum::<usize>()
            })
        });
        println!(
            "| {tol} | {} | {ours}{} |",
            theirs.map_or("–".into(), |c| c.to_string()),
            theirs.map_or(String::new(), |c| format!(
                " ({:.3}×)",
                ours as f64 / c as f64
            ))
        );
    }
    println!();
    Ok(())
}

fn main() -> anyhow::Result<()> {
    let data = data_dir(std::env::args().nth(1));
    segments_table(&data)?;
    let font = FontFile::open(&data.join("fonts/NimbusRoman-Regular.otf"))?;
    let glyph_cu2qu = cu2qu("target/cu2qu_glyphs.json");
    let all_cu2qu = cu2qu("target/cu2qu_all.json");
    let names: Vec<String> = CHARS
        .chars()
        .map(|c| font.name_for_char(c).map(str::to_string))
        .collect::<Result<_, _>>()?;
    let all: Vec<String> = font.glyphs().iter().map(|g| g.name.clone()).collect();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let outlines = read_outlines(&[&font], &all)?;
    // The whole font's cubic segments (for µs per segment and kurbo).
    let mut cubics = Vec::new();
    for n in &all {
        for c in font.glyph(n)?.contours {
            for s in c.segments {
                if let Segment::Cubic(p) = s {
                    let pt = |q: glam::DVec2| Point::new(q.x, q.y);
                    cubics.push(CubicBez::new(pt(p[0]), pt(p[1]), pt(p[2]), pt(p[3])));
                }
            }
        }
    }
    println!(
        "NimbusRoman-Regular: {} glyphs, {} cubic segments; A–Z a–z 0–9: {} glyphs\n",
        all.len(),
        cubics.len(),
        names.len()
    );
    println!(
        "| T | source points | cu2qu | ours, segment | ours, contour | ours, contour --smooth | whole font, segment mode, µs per cubic on one core: ours / kurbo approx_spline / cu2qu |"
    );
    println!("|---|---|---|---|---|---|---|");
    for tol in [1.0, 0.1, 0.01] {
        let seg = convert_masters(&[&font], &names, &ConvertOptions::new(tol, Mode::Segment))?.1;
        let con = convert_masters(&[&font], &names, &ConvertOptions::new(tol, Mode::Contour))?.1;
        let mut smooth_opts = ConvertOptions::new(tol, Mode::Contour);
        smooth_opts.run.g2 = true;
        let smooth = convert_masters(&[&font], &names, &smooth_opts)?.1;
        let key = format!("{tol:?}");
        let c_glyphs = glyph_cu2qu
            .as_ref()
            .and_then(|v| v[&key]["stored"].as_u64());
        let mut opts = ConvertOptions::new(tol, Mode::Segment);
        opts.run.tight_report = false;
        let mut best = f64::INFINITY;
        for _ in 0..3 {
            // The conversion alone (the summary's time: outlines are read before it starts).
            let r = one.install(|| convert_outlines(&all, &outlines, &opts))?;
            best = best.min(r.1.seconds);
            anyhow::ensure!(r.1.worst <= tol, "a certificate above T");
        }
        let mut kb = f64::INFINITY;
        let mut kcount = 0;
        for _ in 0..3 {
            let t = Instant::now();
            kcount = 0;
            for c in &cubics {
                kcount += c.approx_spline(tol).map_or(0, |s| s.points().len() - 1);
            }
            kb = kb.min(t.elapsed().as_secs_f64());
        }
        let c_us = all_cu2qu
            .as_ref()
            .and_then(|v| v[&key]["us_per_segment"].as_f64());
        let ratio = |x: usize| {
            c_glyphs.map_or(String::new(), |c| format!(" ({:.3}×)", x as f64 / c as f64))
        };
        println!(
            "| {tol} | {} | {} | {}{} | {}{} | {}{} | {:.2} / {:.2} / {} |",
            seg.points_in,
            c_glyphs.map_or("–".into(), |c| c.to_string()),
            seg.points_out,
            ratio(seg.points_out),
            con.points_out,
            ratio(con.points_out),
            smooth.points_out,
            ratio(smooth.points_out),
            best / cubics.len() as f64 * 1e6,
            kb / cubics.len() as f64 * 1e6,
            c_us.map_or("–".into(), |u| format!("{u:.2}"))
        );
        let _ = kcount;
    }
    Ok(())
}

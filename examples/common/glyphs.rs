//! The glyph outlines' cubic segments (`../shared/data/glyphs/segments.json`: `{"segments":
//! [{"p": [x0, y0, …, x3, y3]}, …]}`), shared by `examples/quad_compare.rs`,
//! `examples/prof_spline.rs` and `benches/conic_spline.rs` (included with `#[path]`).

use anyhow::Context;
use conica::geom::Bezier;
use glam::DVec2;

/// The default location, from the crate root.
pub const SEGMENTS_JSON: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../shared/data/glyphs/segments.json"
);

/// The cubic segments of a segments file; errors name the file and the malformed entry.
pub fn glyph_segments(path: &str) -> anyhow::Result<Vec<Bezier>> {
    let text = std::fs::read_to_string(path).with_context(|| path.to_string())?;
    let v: serde_json::Value = serde_json::from_str(&text).with_context(|| path.to_string())?;
    let mut cubics = Vec::new();
    for (i, s) in v["segments"]
        .as_array()
        .context("no \"segments\" array")?
        .iter()
        .enumerate()
    {
        let p: Vec<f64> = s["p"]
            .as_array()
            .with_context(|| format!("segment {i}: no \"p\""))?
            .iter()
            .filter_map(serde_json::Value::as_f64)
            .collect();
        anyhow::ensure!(p.len() == 8, "segment {i}: {} numbers, not 8", p.len());
        cubics.push(Bezier::new(
            p.chunks(2).map(|c| DVec2::new(c[0], c[1])).collect(),
        )?);
    }
    Ok(cubics)
}

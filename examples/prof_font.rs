//! Profiling aid: the whole of NimbusRoman-Regular.otf in `font-quadratic` segment mode on one
//! core (`perf record target/release/examples/prof_font [TOL] [REPS]`), the report's distance left
//! to the first bound below T as in `benches/font.rs`. Prints µs per cubic (best wall time, and
//! the mean CPU time, which a loaded machine inflates less) and the stored points.

use conica::app::font::convert::{ConvertOptions, Mode, convert_outlines, read_outlines};
use conica::app::font::{FontFile, Segment};

fn main() -> anyhow::Result<()> {
    let tol: f64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    let reps: usize = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let here = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = [
        here.join("../shared/data/fonts/NimbusRoman-Regular.otf"),
        std::path::PathBuf::from("/work/shared/data/fonts/NimbusRoman-Regular.otf"),
    ]
    .into_iter()
    .find(|p| p.is_file())
    .unwrap_or_else(|| here.join("../shared/data/fonts/NimbusRoman-Regular.otf"));
    let font = FontFile::open(&path)?;
    let names: Vec<String> = font.glyphs().iter().map(|g| g.name.clone()).collect();
    let outlines = read_outlines(&[&font], &names)?;
    let cubics = outlines
        .iter()
        .flat_map(|g| &g[0].contours)
        .flat_map(|c| &c.segments)
        .filter(|s| matches!(s, Segment::Cubic(_)))
        .count();
    let mut opts = ConvertOptions::new(tol, Mode::Segment);
    opts.run.tight_report = false;
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let mut best = f64::INFINITY;
    let mut summary = None;
    let cpu0 = cpu_seconds();
    for _ in 0..reps {
        let r = one.install(|| convert_outlines(&names, &outlines, &opts))?;
        best = best.min(r.1.seconds);
        summary = Some(r.1);
    }
    let cpu = cpu_seconds().zip(cpu0).map(|(b, a)| b - a);
    if let Some(c) = cpu {
        println!(
            "T = {tol}: {:.2} µs of CPU time per cubic (mean of {reps}, /proc/self/stat)",
            c / (reps * cubics) as f64 * 1e6
        );
    }
    if let Some(s) = summary {
        println!(
            "T = {tol}: {cubics} cubics, {:.2} µs per cubic (best of {reps}), points {} -> {}, worst {:.6}",
            best / cubics as f64 * 1e6,
            s.points_in,
            s.points_out,
            s.worst
        );
    }
    Ok(())
}

/// User + system CPU seconds of this process so far (Linux: /proc/self/stat, clock ticks of
/// 1/100 s): a time that a loaded machine's waiting does not inflate.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name's closing parenthesis; utime and stime are fields 14, 15.
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = f.get(11)?.parse().ok()?;
    let stime: f64 = f.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

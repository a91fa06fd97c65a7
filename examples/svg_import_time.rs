//! Times the SVG import of files (the issue 14 budget: each file ≤ 1 s in release), also of
//! generated worst cases: 100 000 nested groups, a chain of 50 000 `use` references, a `use`
//! expansion that stops at `MAX_USE_INSTANCES`.
//!
//! `cargo run --release --example svg_import_time [FILE.svg …]` (no files: the shared SVGs
//! beside the repository and the generated cases). `--profile test` (opt-level 1, the test
//! binaries' profile, slower than release) needs no release build of the dependencies.

use std::time::Instant;

use conica::app::svg_import::{ImportOptions, import_svg};

const NS: &str = r#"xmlns="http://www.w3.org/2000/svg""#;

fn generated() -> Vec<(String, String)> {
    let mut out = Vec::new();
    let d = 100_000;
    out.push((
        format!("{d} nested <g transform>"),
        format!(
            "<svg {NS}>{}<path d=\"M1 0 L2 0 A1 1 0 0 1 3 3\"/>{}</svg>",
            "<g transform=\"scale(1.0001)\">".repeat(d),
            "</g>".repeat(d)
        ),
    ));
    out.push((
        format!("{d} nested <svg viewBox>"),
        format!(
            "<svg {NS}>{}<rect width=\"1\" height=\"1\" rx=\"0.1\"/>{}</svg>",
            "<svg viewBox=\"0 0 10 10\" width=\"10\" height=\"10\">".repeat(d),
            "</svg>".repeat(d)
        ),
    ));
    let n = 50_000;
    let mut s = format!("<svg {NS}><use href=\"#g1\"/><defs>");
    for k in 1..n {
        s.push_str(&format!(
            "<g id=\"g{k}\"><use href=\"#g{}\" x=\"1\"/></g>",
            k + 1
        ));
    }
    s.push_str(&format!(
        "<g id=\"g{n}\"><path d=\"M0 0 L0 1\"/></g></defs></svg>"
    ));
    out.push((format!("a chain of {n} use references"), s));
    let mut s = format!("<svg {NS}><defs><g id=\"g0\"><path d=\"M0 0 L1 1\"/></g>");
    for k in 1..=40 {
        s.push_str(&format!(
            "<g id=\"g{k}\"><use href=\"#g{0}\"/><use href=\"#g{0}\" x=\"1\"/></g>",
            k - 1
        ));
    }
    s.push_str("</defs><use href=\"#g40\"/></svg>");
    out.push(("2^40 use instances (stops at the limit)".to_string(), s));
    out
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut cases: Vec<(String, String)> = Vec::new();
    if args.is_empty() {
        let here = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let dir = [
            here.join("../shared/data"),
            here.join("shared/data"),
            std::path::PathBuf::from("/work/shared/data"),
        ]
        .into_iter()
        .find(|d| d.join("svg").is_dir())
        .unwrap_or_default();
        for sub in ["svg", "glyphs"] {
            if let Ok(rd) = std::fs::read_dir(dir.join(sub)) {
                let mut files: Vec<_> = rd
                    .flatten()
                    .map(|e| e.path())
                    .filter(|p| p.extension().is_some_and(|e| e == "svg"))
                    .collect();
                files.sort();
                for f in files {
                    if let Ok(t) = std::fs::read_to_string(&f) {
                        cases.push((f.display().to_string(), t));
                    }
                }
            }
        }
        cases.extend(generated());
    } else {
        for a in args {
            match std::fs::read_to_string(&a) {
                Ok(t) => cases.push((a, t)),
                Err(e) => eprintln!("{a}: {e}"),
            }
        }
    }
    let mut worst = 0.0f64;
    for (name, text) in &cases {
        // best of 3
        let mut best = f64::INFINITY;
        let mut curves = 0;
        for _ in 0..3 {
            let t = Instant::now();
            let r = import_svg(text, &ImportOptions::default());
            best = best.min(t.elapsed().as_secs_f64());
            curves = r.map(|i| i.document.curves.len()).unwrap_or(0);
        }
        worst = worst.max(best);
        println!(
            "{:>9.3} ms  {:>7} curves  {:>9} bytes  {name}",
            best * 1e3,
            curves,
            text.len()
        );
    }
    println!("slowest: {:.3} ms", worst * 1e3);
}

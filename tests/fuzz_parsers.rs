//! Fuzzing (proptest) of the SVG path-data parser, the whole SVG importer (also on documents
//! nested up to 100 000 levels deep) and the formula parser: no input panics or overflows the
//! stack, and what comes out is well-formed.
//!
//! Cases per property: `CONICA_FUZZ_CASES` (default 100 000 each). Long run:
//! `CONICA_FUZZ_CASES=5000000 cargo test --release --test fuzz_parsers`.

use conica::app::svg_import::{ImportOptions, import_svg, parse_path_data};
use conica::geom::ParamCurve;
use conica::geom::formula::FormulaCurve;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

fn cases(default: u32) -> u32 {
    std::env::var("CONICA_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn runner(n: u32) -> TestRunner {
    TestRunner::new(Config {
        cases: n,
        failure_persistence: None,
        max_shrink_iters: 2000,
        ..Config::default()
    })
}

/// Path-data-like text: mostly the grammar's own characters, sometimes anything.
fn path_text() -> impl Strategy<Value = String> {
    let token = prop_oneof![
        8 => proptest::sample::select(vec![
            "M", "m", "L", "l", "H", "h", "V", "v", "C", "c", "S", "s", "Q", "q", "T", "t", "A",
            "a", "Z", "z", " ", ",", "-", "+", ".", "e", "E", "0", "1", "2", "9", "1e308", "1e-320",
            "\n", "\t", "00", "11", ".5", "-.5e-3",
        ])
        .prop_map(str::to_string),
        2 => (-1e6f64..1e6).prop_map(|x| format!("{x}")),
        1 => any::<char>().prop_map(|c| c.to_string()),
    ];
    proptest::collection::vec(token, 0..40).prop_map(|v| v.concat())
}

#[test]
fn path_data_parser_never_panics() {
    let n = cases(100_000);
    let start = std::time::Instant::now();
    runner(n)
        .run(&path_text(), |d| {
            let p = parse_path_data(&d);
            for s in &p.subpaths {
                prop_assert!(s.start.is_finite());
                for g in &s.segments {
                    prop_assert!(g.end().is_finite());
                }
            }
            if let Some(e) = &p.error {
                prop_assert!(e.offset <= d.len());
                prop_assert!(d.is_char_boundary(e.offset));
                prop_assert!(e.line >= 1 && e.column >= 1);
            }
            Ok(())
        })
        .expect("path-data fuzz");
    println!("path data: {n} cases in {:.2?}", start.elapsed());
}

fn svg_text() -> impl Strategy<Value = String> {
    let attr = prop_oneof![
        path_text().prop_map(|d| format!(" d=\"{}\"", xml_escape(&d))),
        proptest::sample::select(vec![
            " transform=\"rotate(30) scale(2 -1e300)\"",
            " transform=\"matrix(0 0 0 0 0 0)\"",
            " transform=\"translate(\"",
            " x=\"1e400\"",
            " width=\"-5\"",
            " r=\"50%\"",
            " rx=\"1e-300\"",
            " points=\"0 0 1\"",
            " viewBox=\"0 0 0 0\"",
            " style=\"display:none\"",
            " href=\"#a\"",
            " id=\"a\"",
            " height=\"3mm\"",
            " systemLanguage=\"fr\"",
            " requiredExtensions=\"\"",
            " requiredFeatures=\"x\"",
            " style=\"transform: rotate(1deg) scale(\"",
            " style=\"transform-origin: 50% 50%; transform: scale(2) skewX(90deg)\"",
            " style=\"transform: translate(1em, 1e308px)\"",
            " font-size=\"-1em\"",
            " font-size=\"1e308\"",
            " rx=\"0\"",
            " ry=\"5\"",
            " width=\"5em\"",
            " href=\"#top\"",
        ])
        .prop_map(str::to_string),
    ];
    let tag = proptest::sample::select(vec![
        "path", "rect", "circle", "ellipse", "line", "polyline", "polygon", "g", "use", "svg",
        "symbol", "defs", "text", "switch",
    ]);
    let el = (tag, proptest::collection::vec(attr, 0..4))
        .prop_map(|(t, a)| format!("<{t}{}/>", a.concat()));
    let group =
        proptest::collection::vec(el, 0..6).prop_map(|v| format!("<g id=\"a\">{}</g>", v.concat()));
    (
        proptest::collection::vec(group, 0..3),
        proptest::sample::select(vec!["", " viewBox=\"0 0 10 10\" width=\"2in\""]),
        proptest::sample::select(vec![" xmlns=\"http://www.w3.org/2000/svg\"", ""]),
    )
        .prop_map(|(g, root, ns)| format!("<svg{ns} id=\"top\"{root}>{}</svg>", g.concat()))
}

fn xml_escape(s: &str) -> String {
    s.chars()
        .filter(|c| !c.is_control() || *c == '\n' || *c == '\t')
        .collect::<String>()
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('"', "&quot;")
}

#[test]
fn svg_importer_never_panics() {
    let n = cases(100_000);
    let start = std::time::Instant::now();
    runner(n)
        .run(&svg_text(), |s| {
            if let Ok(imp) = import_svg(&s, &ImportOptions::default()) {
                for c in &imp.document.curves {
                    for p in c.curve.control_points() {
                        prop_assert!(p.is_finite(), "{s}");
                    }
                }
            }
            Ok(())
        })
        .expect("importer fuzz");
    println!("svg importer: {n} cases in {:.2?}", start.elapsed());
}

/// Documents of deep nesting: a pattern of containers (groups with transforms and styles,
/// nested `svg` viewports, `switch`, `a`, conditions) repeated to a depth of up to 100 000
/// (log-uniform), a shape or a `use` at the bottom (of an outer group: recursive; of a defs
/// element; of a chain of defs groups), and the file sometimes cut short.
fn deep_svg() -> impl Strategy<Value = String> {
    let open = proptest::sample::select(vec![
        r#"<g transform="scale(1.0001)">"#,
        r#"<g transform="rotate(0.01) translate(1e-3 0)">"#,
        r#"<g style="transform: rotate(0.001deg)">"#,
        r#"<g id="a">"#,
        r#"<svg viewBox="0 0 10 10" width="10" height="10">"#,
        r#"<switch>"#,
        r#"<a>"#,
        r#"<g systemLanguage="en">"#,
        r#"<g font-size="101%">"#,
        r#"<g transform="matrix(0 0 0 0 0 0)">"#,
        r#"<g transform="qwe">"#,
    ]);
    let bottom = proptest::sample::select(vec![
        r#"<path d="M0 0 L1 1 A1 1 0 0 1 2 2z"/>"#,
        r#"<rect width="1em" height="1ex" rx="1"/>"#,
        r##"<use href="#a"/>"##,
        r##"<use href="#top"/>"##,
        r##"<use href="#d"/>"##,
        r##"<use href="#c0"/>"##,
        r#"<circle r="1"/>"#,
    ]);
    (
        0.0f64..5.0,
        proptest::collection::vec(open, 1..4),
        bottom,
        0usize..40,
        proptest::bool::weighted(0.1),
    )
        .prop_map(|(log_depth, pattern, bottom, chain, cut)| {
            let depth = 10f64.powf(log_depth) as usize;
            let mut s = String::from(
                r#"<svg xmlns="http://www.w3.org/2000/svg" id="top"><defs><path id="d" d="M0 0 L1 0"/>"#,
            );
            for k in 0..chain {
                s.push_str(&format!(
                    "<g id=\"c{k}\"><use href=\"#c{}\"/><use href=\"#c{}\"/></g>",
                    k + 1,
                    k + 1
                ));
            }
            s.push_str(&format!("<g id=\"c{chain}\"><use href=\"#d\"/></g></defs>"));
            let mut closes = Vec::with_capacity(depth);
            for k in 0..depth {
                let o = pattern[k % pattern.len()];
                s.push_str(o);
                let tag = &o[1..o.find([' ', '>']).unwrap_or(o.len())];
                closes.push(tag);
            }
            s.push_str(bottom);
            for tag in closes.iter().rev() {
                s.push_str("</");
                s.push_str(tag);
                s.push('>');
            }
            s.push_str("</svg>");
            if cut {
                s.truncate(s.len() / 2);
            }
            s
        })
}

#[test]
fn svg_importer_survives_deep_nesting() {
    // Each case is up to 100 000 levels (a few MB of text): a thousandth of the other
    // properties' cases, at least 24.
    let n = (cases(100_000) / 1000).max(24);
    let start = std::time::Instant::now();
    // A small stack: any recursion that follows the input's depth fails here.
    let handle = std::thread::Builder::new()
        .stack_size(256 * 1024)
        .spawn(move || {
            let slowest = std::cell::Cell::new(0.0f64);
            runner(n)
                .run(&deep_svg(), |s| {
                    let t = std::time::Instant::now();
                    if let Ok(imp) = import_svg(&s, &ImportOptions::default()) {
                        for c in &imp.document.curves {
                            for p in c.curve.control_points() {
                                prop_assert!(p.is_finite());
                            }
                        }
                    }
                    slowest.set(slowest.get().max(t.elapsed().as_secs_f64()));
                    Ok(())
                })
                .expect("deep nesting fuzz");
            slowest.get()
        })
        .expect("thread");
    let slowest = handle.join().expect("no stack overflow");
    println!(
        "deep nesting: {n} cases in {:.2?}, slowest {:.0} ms",
        start.elapsed(),
        slowest * 1e3
    );
}

fn formula_text() -> impl Strategy<Value = String> {
    let token = prop_oneof![
        8 => proptest::sample::select(vec![
            "t", "t", "x", "pi", "e", "(", ")", "+", "-", "*", "/", "^", ",", " ", "sin", "cos",
            "tan", "exp", "ln", "log", "sqrt", "abs", "sinh", "cosh", "atan", "asin", "0", "1",
            "2.5", "1e308", "1e-9", ".", ";",
        ])
        .prop_map(str::to_string),
        1 => any::<char>().prop_map(|c| c.to_string()),
    ];
    proptest::collection::vec(token, 0..24).prop_map(|v| v.concat())
}

#[test]
fn formula_parser_never_panics() {
    let n = cases(100_000);
    let start = std::time::Instant::now();
    let strat = (
        formula_text(),
        formula_text(),
        proptest::sample::select(vec!["0, 1", "-pi, pi", "1, 0", "0, 1e300", "a, b", "0,"]),
    );
    runner(n)
        .run(&strat, |(x, y, r)| {
            let text = format!("{x}; {y}");
            if let Ok(f) = FormulaCurve::parse(&text, r) {
                let (a, b) = f.domain();
                for t in [a, 0.5 * (a + b), b] {
                    let _ = f.derivs(t, 6);
                }
            }
            Ok(())
        })
        .expect("formula fuzz");
    println!("formula: {n} cases in {:.2?}", start.elapsed());
}

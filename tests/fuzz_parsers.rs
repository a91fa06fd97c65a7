//! Fuzzing (proptest) of the SVG path-data parser, the whole SVG importer and the formula parser:
//! no input panics, and what comes out is well-formed.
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
    )
        .prop_map(|(g, root)| {
            format!(
                "<svg xmlns=\"http://www.w3.org/2000/svg\"{root}>{}</svg>",
                g.concat()
            )
        })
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

//! The layers of `../shared/design/ARCHITECTURE.md` as a test: `src/geom` (the mathematics) uses
//! nothing of egui, wgpu, rfd or eframe and nothing of `crate::app` or `crate::render`;
//! `src/render` (the GPU canvas) nothing of `crate::app`, eframe or rfd. Every `.rs` file below
//! those folders is read with its comments and string literals blanked out, then searched for
//! the forbidden crates and for paths into the forbidden modules (`crate::app`, `crate::{app,
//! …}`, `super::super::app` from as deep as the file is). The checker's own tests plant each kind
//! of violation and show it caught.

use std::path::{Path, PathBuf};

/// What a layer must not use: external crates by name, and modules of this crate.
struct Rule {
    crates: &'static [&'static str],
    modules: &'static [&'static str],
}

const GEOM: Rule = Rule {
    crates: &[
        "egui",
        "egui_wgpu",
        "egui_plot",
        "egui_kittest",
        "eframe",
        "wgpu",
        "rfd",
    ],
    modules: &["app", "render"],
};

const RENDER: Rule = Rule {
    crates: &["eframe", "rfd"],
    modules: &["app"],
};

/// The text with comments (line, block, doc) and the contents of string and char literals
/// replaced by spaces, newlines kept (so line numbers stay right).
fn code_only(src: &str) -> String {
    let c: Vec<char> = src.chars().collect();
    let mut out = String::with_capacity(src.len());
    let mut i = 0;
    let blank = |ch: char| if ch == '\n' { '\n' } else { ' ' };
    while i < c.len() {
        if c[i] == '/' && c.get(i + 1) == Some(&'/') {
            while i < c.len() && c[i] != '\n' {
                out.push(' ');
                i += 1;
            }
        } else if c[i] == '/' && c.get(i + 1) == Some(&'*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    out.push(blank(c[i]));
                    i += 1;
                }
            }
        } else if c[i] == 'r' && matches!(c.get(i + 1), Some('"') | Some('#')) && {
            // A raw string r"…" or r#"…"#.
            let mut j = i + 1;
            while c.get(j) == Some(&'#') {
                j += 1;
            }
            c.get(j) == Some(&'"') && (i == 0 || !(c[i - 1].is_alphanumeric() || c[i - 1] == '_'))
        } {
            let mut hashes = 0;
            i += 1;
            while c[i] == '#' {
                hashes += 1;
                i += 1;
            }
            i += 1;
            out.push_str(&" ".repeat(hashes + 2));
            while i < c.len() {
                if c[i] == '"' && (0..hashes).all(|k| c.get(i + 1 + k) == Some(&'#')) {
                    out.push_str(&" ".repeat(hashes + 1));
                    i += 1 + hashes;
                    break;
                }
                out.push(blank(c[i]));
                i += 1;
            }
        } else if c[i] == '"' {
            out.push(' ');
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    out.push(' ');
                    i += 1;
                }
                if i < c.len() {
                    out.push(blank(c[i]));
                    i += 1;
                }
            }
            out.push(' ');
            i += 1;
        } else if c[i] == '\''
            && (c.get(i + 2) == Some(&'\'')
                || (c.get(i + 1) == Some(&'\\') && c.get(i + 3) == Some(&'\'')))
        {
            // A char literal ('x' or '\n'); a lifetime ('a) is left alone.
            let len = if c[i + 1] == '\\' { 4 } else { 3 };
            out.push_str(&" ".repeat(len));
            i += len;
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

/// The identifier tokens of code (`::` kept as its own token), with their line numbers.
fn tokens(code: &str) -> Vec<(String, usize)> {
    let mut out = Vec::new();
    for (n, line) in code.lines().enumerate() {
        let c: Vec<char> = line.chars().collect();
        let mut i = 0;
        while i < c.len() {
            if c[i].is_alphabetic() || c[i] == '_' {
                let s = i;
                while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                    i += 1;
                }
                out.push((c[s..i].iter().collect(), n + 1));
            } else if c[i] == ':' && c.get(i + 1) == Some(&':') {
                out.push(("::".into(), n + 1));
                i += 2;
            } else if "{},;".contains(c[i]) {
                out.push((c[i].to_string(), n + 1));
                i += 1;
            } else {
                i += 1;
            }
        }
    }
    out
}

/// The violations of `rule` in the file text `src` of a module `depth` levels below the crate
/// root (`src/geom/x.rs`: 2; `src/geom/aal/mod.rs`: 2; `src/geom/aal/x.rs`: 3).
fn violations(src: &str, depth: usize, rule: &Rule) -> Vec<String> {
    let t = tokens(&code_only(src));
    let word = |k: usize| t.get(k).map(|x| x.0.as_str());
    let mut out = Vec::new();
    for k in 0..t.len() {
        let (tok, line) = (&t[k].0, t[k].1);
        let after_path = k > 0 && word(k - 1) == Some("::");
        // An external crate: a path that starts with it (`egui::…`, `use egui`, `use ::egui`).
        let two_back = k.checked_sub(2).and_then(word);
        let leading_colons = after_path && (!is_ident(two_back) || two_back == Some("use"));
        if rule.crates.contains(&tok.as_str()) && (!after_path || leading_colons) {
            out.push(format!("line {line}: crate `{tok}`"));
        }
        // `crate :: app`, `crate :: { …, app, … }`, or `super ::` × depth then `app`.
        let root_end = if tok == "crate" {
            Some(k)
        } else if tok == "super" && (k == 0 || word(k - 1) != Some("::")) {
            let mut j = k;
            let mut n = 1;
            while word(j + 1) == Some("::") && word(j + 2) == Some("super") {
                j += 2;
                n += 1;
            }
            (n >= depth).then_some(j)
        } else {
            None
        };
        if let Some(j) = root_end {
            if word(j + 1) != Some("::") {
                continue;
            }
            let mut names = Vec::new();
            if word(j + 2) == Some("{") {
                let mut m = j + 3;
                let mut nest = 0;
                while let Some(w) = word(m) {
                    match w {
                        "{" => nest += 1,
                        "}" if nest == 0 => break,
                        "}" => nest -= 1,
                        _ if nest == 0 && word(m - 1) != Some("::") => names.push(w.to_string()),
                        _ => {}
                    }
                    m += 1;
                }
            } else if let Some(w) = word(j + 2) {
                names.push(w.to_string());
            }
            for name in names {
                if rule.modules.contains(&name.as_str()) {
                    out.push(format!("line {line}: module `crate::{name}`"));
                }
            }
        }
    }
    out
}

fn is_ident(w: Option<&str>) -> bool {
    w.is_some_and(|w| w.chars().all(|c| c.is_alphanumeric() || c == '_'))
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The module depth of a file below `src` (the crate root `lib.rs` is 0).
fn depth(src_dir: &Path, file: &Path) -> usize {
    let rel = file.strip_prefix(src_dir).expect("below src");
    let parts = rel.components().count();
    if rel.file_name().is_some_and(|f| f == "mod.rs") {
        parts - 1
    } else {
        parts
    }
}

fn check_layer(layer: &str, rule: &Rule) {
    let src_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src_dir.join(layer), &mut files);
    assert!(files.len() > 5, "{layer}: only {} files found", files.len());
    let mut found = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        for v in violations(&text, depth(&src_dir, f), rule) {
            found.push(format!("{}: {v}", f.display()));
        }
    }
    assert!(
        found.is_empty(),
        "layering violations in src/{layer}:\n{}",
        found.join("\n")
    );
}

#[test]
fn geom_uses_no_ui_gpu_or_app() {
    check_layer("geom", &GEOM);
}

#[test]
fn render_uses_no_app_eframe_or_rfd() {
    check_layer("render", &RENDER);
}

#[test]
fn the_checker_catches_planted_violations() {
    let caught = |src: &str, depth: usize| violations(src, depth, &GEOM);
    // Each planted line is one violation.
    for (src, depth) in [
        ("use egui::Color32;", 2),
        ("fn f() { let _ = egui::Vec2::ZERO; }", 2),
        ("use ::wgpu;", 2),
        ("extern crate rfd;", 2),
        ("use eframe as ef;", 3),
        ("use crate::app::document::Document;", 2),
        ("use crate::{geom, render::Scene};", 2),
        ("fn f(_: &crate::render::Scene) {}", 3),
        ("use super::super::app::cli;", 2),
        ("use super::super::super::render;", 3),
    ] {
        let v = caught(src, depth);
        assert_eq!(v.len(), 1, "{src}: {v:?}");
    }
    // Not violations: comments, strings, other crates' paths, paths that stay inside geom.
    for (src, depth) in [
        ("// egui draws this; see crate::app::canvas", 2),
        ("/* wgpu */ fn f() {}", 2),
        ("const S: &str = \"crate::app and egui\";", 2),
        ("const R: &str = r#\"use rfd;\"#;", 2),
        ("use super::super::curve::det;", 3),
        ("use super::app_like::x;", 2),
        ("use crate::geom::numeric::render_scale;", 2),
        ("fn f<'a>(x: &'a str) -> char { 'e' }", 2),
        ("use glam::egui_like;", 2),
    ] {
        let v = caught(src, depth);
        assert!(v.is_empty(), "{src}: {v:?}");
    }
    // `super::app` is geom's sibling only from geom's own mod.rs or a file directly in it.
    assert_eq!(caught("use super::app;", 1).len(), 1);
    assert!(caught("use super::app;", 2).is_empty());
    // The render rule allows egui (its callbacks' types) but not eframe.
    assert!(violations("use egui::Rect;", 2, &RENDER).is_empty());
    assert_eq!(violations("use eframe::egui_wgpu;", 2, &RENDER).len(), 1);
}

/// Most lines of a file in `src/geom`.
const MAX_FILE_LINES: usize = 800;
/// Most lines of a function in `src/geom`, from its `fn` line to its closing brace.
const MAX_FN_LINES: usize = 120;
/// Functions allowed to be longer: (file below `src/geom`, name, why).
const LONGER: &[(&str, &str, &str)] = &[];

/// Each function with a body in `src`: (name, first line, lines from `fn` to its closing
/// brace). Trait methods without a body and `fn` pointer types are skipped.
fn functions(src: &str) -> Vec<(String, usize, usize)> {
    let code = code_only(src);
    let c: Vec<char> = code.chars().collect();
    let line_at = |i: usize| 1 + c[..i].iter().filter(|&&ch| ch == '\n').count();
    let ident = |ch: char| ch.is_alphanumeric() || ch == '_';
    let mut out = Vec::new();
    let mut i = 0;
    while i + 2 < c.len() {
        let is_fn = c[i] == 'f'
            && c[i + 1] == 'n'
            && c[i + 2].is_whitespace()
            && (i == 0 || !ident(c[i - 1]));
        if !is_fn {
            i += 1;
            continue;
        }
        let start = i;
        let mut j = i + 2;
        while j < c.len() && c[j].is_whitespace() {
            j += 1;
        }
        let name: String = c[j..].iter().take_while(|&&ch| ident(ch)).collect();
        if name.is_empty() {
            i = j;
            continue;
        }
        // The signature ends at the body's `{` or at `;` (no body), outside () and [].
        let mut depth = 0i32;
        while j < c.len() {
            match c[j] {
                '(' | '[' => depth += 1,
                ')' | ']' => depth -= 1,
                '{' | ';' if depth == 0 => break,
                _ => {}
            }
            j += 1;
        }
        if j >= c.len() || c[j] == ';' {
            i = j;
            continue;
        }
        let mut nest = 0;
        let mut k = j;
        while k < c.len() {
            match c[k] {
                '{' => nest += 1,
                '}' => {
                    nest -= 1;
                    if nest == 0 {
                        break;
                    }
                }
                _ => {}
            }
            k += 1;
        }
        let (a, b) = (line_at(start), line_at(k.min(c.len() - 1)));
        out.push((name, a, b - a + 1));
        // Nested functions are measured too: go on inside the body.
        i = j + 1;
    }
    out
}

#[test]
fn geom_files_and_functions_stay_small() {
    let src_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let geom = src_dir.join("geom");
    let mut files = Vec::new();
    rust_files(&geom, &mut files);
    assert!(files.len() > 20, "only {} files found", files.len());
    let mut found = Vec::new();
    let mut measured = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let rel = f.strip_prefix(&geom).expect("below geom");
        let rel = rel.to_string_lossy().replace('\\', "/");
        let lines = text.lines().count();
        if lines > MAX_FILE_LINES {
            found.push(format!("src/geom/{rel}: {lines} lines"));
        }
        for (name, line, len) in functions(&text) {
            measured += 1;
            let allowed = LONGER.iter().any(|(p, n, _)| *p == rel && *n == name);
            if len > MAX_FN_LINES && !allowed {
                found.push(format!("src/geom/{rel}:{line}: fn {name} has {len} lines"));
            }
        }
    }
    assert!(measured > 500, "only {measured} functions found");
    assert!(
        found.is_empty(),
        "over {MAX_FILE_LINES} lines a file or {MAX_FN_LINES} a function:\n{}",
        found.join("\n")
    );
}

#[test]
fn the_function_measure_counts_bodies_only() {
    let src = "trait T {\n    fn no_body(&self) -> [u8; 2];\n}\n\
               fn outer(x: [u8; 2]) -> impl Fn() {\n    // fn in a comment {\n    \
               let s = \"fn in a string {\";\n    fn inner() {}\n    move || {}\n}\n\
               type P = fn(u8) -> u8;\nstruct S { f: P }\n";
    let f = functions(src);
    assert_eq!(
        f,
        vec![("outer".to_string(), 4, 6), ("inner".to_string(), 7, 1)],
        "{src}"
    );
    // A planted long function is over the limit.
    let long = format!(
        "fn long() {{\n{}}}\n",
        "    let _ = 1;\n".repeat(MAX_FN_LINES)
    );
    assert_eq!(
        functions(&long),
        vec![("long".to_string(), 1, MAX_FN_LINES + 2)]
    );
}

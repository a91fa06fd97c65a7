//! End-to-end runs of `conica fit`, `export`, `render` and file input (`FILE --curve N`).

use std::path::{Path, PathBuf};
use std::process::Command;

fn conica(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_conica"))
        .args(args)
        .output()
        .expect("spawn conica");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("conica-cli-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

fn shared_data() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    for p in [
        here.join("../shared/data"),
        here.join("shared/data"),
        PathBuf::from("/work/shared/data"),
    ] {
        if p.is_dir() {
            return p;
        }
    }
    panic!("shared/data not found beside the repository");
}

/// The degree-8 default curve as a `--bezier` argument.
fn default_bezier() -> String {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/default-degree8.json"),
    )
    .expect("asset");
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    v["control_points"]
        .as_array()
        .expect("points")
        .iter()
        .map(|p| format!("{},{}", p[0], p[1]))
        .collect::<Vec<_>>()
        .join(" ")
}

const SPIRAL: &str = "t*cos(t); t*sin(t)";
const SPIRAL_RANGE: &str = "pi/6, 2*pi";

/// Every command in a path's data, with its numbers (absolute coordinates as written).
fn path_commands(d: &str) -> Vec<svgtypes::PathSegment> {
    svgtypes::PathParser::from(d)
        .collect::<Result<Vec<_>, _>>()
        .expect("valid path data")
}

fn svg_paths_by_group(svg: &str) -> Vec<(String, Vec<String>)> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    doc.descendants()
        .filter(|n| n.has_tag_name("g"))
        .map(|g| {
            let id = g.attribute("id").unwrap_or_default().to_string();
            let ds = g
                .descendants()
                .filter(|n| n.has_tag_name("path"))
                .filter_map(|p| p.attribute("d").map(str::to_string))
                .collect();
            (id, ds)
        })
        .collect()
}

#[test]
fn fit_json_gives_table_1_counts_with_certified_arcs() {
    // Ghosh–Petitjean–Vegter Table 1 (the spiral), ε = 1e-3: 15 parabolic, 6 conic arcs.
    for (kind, expected) in [("parabolic", 15u64), ("conic", 6)] {
        let svg = tmp(&format!("spiral-{kind}.svg"));
        let (code, out, err) = conica(&[
            "fit",
            "--expr",
            SPIRAL,
            "--range",
            SPIRAL_RANGE,
            "--kind",
            kind,
            "--tolerance",
            "1e-3",
            "--json",
            "-o",
            svg.to_str().expect("utf-8 path"),
        ]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).expect("json");
        assert_eq!(v["count"].as_u64(), Some(expected), "{kind}");
        let arcs = v["arcs"].as_array().expect("arcs");
        assert_eq!(arcs.len() as u64, expected);
        assert!(v["predicted"]["real"].as_f64().expect("real") > 0.0);
        assert!(v["predicted"]["rounded"].as_u64().is_some());
        assert!(!v["pieces"].as_array().expect("pieces").is_empty());
        let mut max_h = 0.0f64;
        let (a, b) = (std::f64::consts::PI / 6.0, 2.0 * std::f64::consts::PI);
        let mut t_prev = a;
        for (i, arc) in arcs.iter().enumerate() {
            let h = arc["hausdorff"].as_f64().expect("hausdorff");
            assert!(h <= 1e-3 * (1.0 + 1e-6), "{kind} arc {i}: {h}");
            max_h = max_h.max(h);
            let t0 = arc["t0"].as_f64().expect("t0");
            let t1 = arc["t1"].as_f64().expect("t1");
            assert!(
                (t0 - t_prev).abs() < 1e-12 && t1 > t0,
                "{kind} arc {i} range"
            );
            t_prev = t1;
            // The arc's ends lie on the spiral at t0, t1 (closed form).
            let p0 = &arc["p0"];
            let (x, y) = (t0 * t0.cos(), t0 * t0.sin());
            assert!((p0[0].as_f64().expect("x") - x).abs() < 1e-9);
            assert!((p0[1].as_f64().expect("y") - y).abs() < 1e-9);
            let ty = arc["type"].as_str().expect("type");
            if kind == "parabolic" {
                assert_eq!(ty, "parabola");
            } else {
                assert!(["parabola", "ellipse", "hyperbola", "line"].contains(&ty));
            }
            assert_eq!(arc["conic"].as_array().map(Vec::len), Some(6));
        }
        assert!((t_prev - b).abs() < 1e-12);
        assert_eq!(v["max_hausdorff"].as_f64(), Some(max_h));

        // The SVG: the curve and the fit; parabolic arcs are one exact `Q` each.
        let text = std::fs::read_to_string(&svg).expect("svg written");
        let groups = svg_paths_by_group(&text);
        let fit = groups
            .iter()
            .find(|(id, _)| id == "fit")
            .expect("fit group");
        let cmds: Vec<_> = fit.1.iter().flat_map(|d| path_commands(d)).collect();
        if kind == "parabolic" {
            let quads = cmds
                .iter()
                .filter(|c| matches!(c, svgtypes::PathSegment::Quadratic { .. }))
                .count();
            assert_eq!(quads as u64, expected);
        }
        assert!(
            text.contains(&format!("{expected} arcs")),
            "comment states the count"
        );
    }
}

#[test]
fn fit_rejects_bad_tolerances_and_degenerate_curves() {
    for eps in ["0", "-1", "nan", "inf"] {
        let (code, _, err) = conica(&["fit", "--bezier", "0,0 1,1 2,0", "--tolerance", eps]);
        assert_ne!(code, 0, "ε = {eps}");
        assert!(err.contains("tolerance"), "ε = {eps}: {err}");
    }
    let (code, _, err) = conica(&["fit", "--bezier", "1,1 1,1 1,1", "--tolerance", "0.1"]);
    assert_ne!(code, 0);
    assert!(err.starts_with("error:"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn file_input_with_curve_index() {
    let glyphs = shared_data().join("glyphs/Cantarell-Regular.svg");
    let g = glyphs.to_str().expect("utf-8");
    let (code, out, err) = conica(&["info", g, "--curve", "3", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["kind"], "path");
    let (code, _, err) = conica(&["info", g, "--curve", "100000"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("--curve 100000") && err.contains("curve(s)"),
        "{err}"
    );
    // Without --curve: the first curve, and a note on stderr.
    let (code, _, err) = conica(&["info", g]);
    assert_eq!(code, 0);
    assert!(err.contains("using curve 0"), "{err}");
    // A missing file and a broken project file: clear errors.
    let (code, _, err) = conica(&["info", "/nonexistent/x.conica.json"]);
    assert_ne!(code, 0);
    assert!(err.contains("/nonexistent/x.conica.json"), "{err}");
    let broken = tmp("broken.conica.json");
    std::fs::write(&broken, "{\"version\": 1, \"document\": {\"curves\": [").expect("write");
    let (code, _, err) = conica(&["info", broken.to_str().expect("utf-8")]);
    assert_ne!(code, 0);
    assert!(err.contains("line 1"), "{err}");
}

#[test]
fn export_writes_each_layer_with_exact_primitives() {
    let out_svg = tmp("default.svg");
    let bez = default_bezier();
    let (code, out, err) = conica(&[
        "export",
        "--bezier",
        &bez,
        "-o",
        out_svg.to_str().expect("utf-8"),
        "--layers",
        "curve,polygon,polyline,bspline,conics,fit,comb,evolute",
        "-n",
        "12",
        "--kind",
        "parabolic",
        "--tolerance",
        "1e-3",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("wrote"), "{out}");
    let text = std::fs::read_to_string(&out_svg).expect("written");
    let groups = svg_paths_by_group(&text);
    for layer in [
        "curve", "polygon", "polyline", "bspline", "conics", "fit", "comb", "evolute",
    ] {
        let g = groups.iter().find(|(id, _)| id == layer);
        assert!(
            g.is_some_and(|(_, ds)| !ds.is_empty()),
            "layer {layer} missing in {text}"
        );
    }
    // The polyline as `conica polyline` computes it, with the same n (y flipped in the file).
    let (code, out, err) = conica(&["polyline", "--bezier", &bez, "-n", "12", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let verts: Vec<(f64, f64)> = v["vertices"]
        .as_array()
        .expect("vertices")
        .iter()
        .map(|p| (p[0].as_f64().expect("x"), p[1].as_f64().expect("y")))
        .collect();
    assert_eq!(verts.len(), 13);
    let find = |name: &str| {
        let (_, ds) = groups.iter().find(|(id, _)| id == name).expect("group");
        ds.iter().flat_map(|d| path_commands(d)).collect::<Vec<_>>()
    };
    let poly = find("polyline");
    let mut pts = Vec::new();
    for c in &poly {
        match *c {
            svgtypes::PathSegment::MoveTo { abs: true, x, y }
            | svgtypes::PathSegment::LineTo { abs: true, x, y } => pts.push((x, -y)),
            ref other => panic!("unexpected polyline command {other:?}"),
        }
    }
    assert_eq!(pts.len(), verts.len());
    for (p, q) in pts.iter().zip(&verts) {
        assert_eq!(p, q, "shortest round-trip numbers keep every bit");
    }
    // The B-spline is the exact chain of n − 1 quadratics between the edge midpoints, with the
    // inner vertices as control points.
    let bs = find("bspline");
    let quads: Vec<_> = bs
        .iter()
        .filter_map(|c| match *c {
            svgtypes::PathSegment::Quadratic {
                abs: true,
                x1,
                y1,
                x,
                y,
            } => Some(((x1, -y1), (x, -y))),
            _ => None,
        })
        .collect();
    assert_eq!(quads.len(), 11);
    for (i, (c, e)) in quads.iter().enumerate() {
        let v1 = verts[i + 1];
        let m = (
            0.5 * (verts[i + 1].0 + verts[i + 2].0),
            0.5 * (verts[i + 1].1 + verts[i + 2].1),
        );
        assert!((c.0 - v1.0).abs() < 1e-12 && (c.1 - v1.1).abs() < 1e-12);
        assert!((e.0 - m.0).abs() < 1e-12 && (e.1 - m.1).abs() < 1e-12);
    }
    // The degree-8 curve is written as cubics within the stated tolerance, and the file says so.
    assert!(text.contains("degree"), "approximation comment");
    assert!(text.contains("n = 12"), "polyline parameters in a comment");

    // --precision: at most that many significant digits.
    let (code, _, err) = conica(&[
        "export",
        "--bezier",
        &bez,
        "-o",
        out_svg.to_str().expect("utf-8"),
        "--layers",
        "polyline",
        "-n",
        "12",
        "--precision",
        "4",
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&out_svg).expect("written");
    let groups = svg_paths_by_group(&text);
    let (_, ds) = groups
        .iter()
        .find(|(id, _)| id == "polyline")
        .expect("group");
    for num in ds[0]
        .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
        .filter(|s| !s.is_empty())
    {
        let mantissa = num.split('e').next().unwrap_or_default();
        let digits: String = mantissa
            .chars()
            .filter(char::is_ascii_digit)
            .collect::<String>()
            .trim_start_matches('0')
            .to_string();
        assert!(
            digits.len() <= 4,
            "{num} has more than 4 significant digits"
        );
    }
    // Unknown layer: an error naming the choices.
    let (code, _, err) = conica(&[
        "export",
        "--bezier",
        &bez,
        "-o",
        out_svg.to_str().expect("utf-8"),
        "--layers",
        "curve,bogus",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("bogus") && err.contains("polyline"), "{err}");
}

#[test]
fn export_of_a_real_file_keeps_its_curves() {
    let src = shared_data().join("svg/openclipart-clock01.svg");
    let out_svg = tmp("clock.svg");
    let (code, _, err) = conica(&[
        "export",
        src.to_str().expect("utf-8"),
        "-o",
        out_svg.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("import report"),
        "skipped elements are listed: {err}"
    );
    let (code, out, err) = conica(&["info", out_svg.to_str().expect("utf-8"), "--curve", "0"]);
    assert_eq!(code, 0, "{err}: re-import of the export");
    assert!(out.contains("kind: path"), "{out}");
}

#[cfg(feature = "gui")]
#[test]
fn render_writes_a_png_that_frames_the_curve() {
    let png = tmp("default.png");
    let bez = default_bezier();
    let (w, h) = (320u32, 240u32);
    let (code, out, err) = conica(&[
        "render",
        "--bezier",
        &bez,
        "-o",
        png.to_str().expect("utf-8"),
        "--width",
        &w.to_string(),
        "--height",
        &h.to_string(),
        "--layers",
        "curve",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("wrote"), "{out}");
    let img = image::open(&png).expect("a PNG").to_rgba8();
    assert_eq!(img.dimensions(), (w, h));
    // Background white; the inked box is the curve's box fitted with a 24 px margin: it touches
    // the margin on both sides of one axis and is centred on the other.
    let mut lo = (u32::MAX, u32::MAX);
    let mut hi = (0u32, 0u32);
    for (x, y, p) in img.enumerate_pixels() {
        if p[0] < 128 {
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
    }
    assert!(lo.0 <= hi.0, "nothing drawn");
    let near = |a: u32, b: u32| (i64::from(a) - i64::from(b)).abs() <= 3;
    let fills_x = near(lo.0, 24) && near(hi.0, w - 1 - 24);
    let fills_y = near(lo.1, 24) && near(hi.1, h - 1 - 24);
    assert!(fills_x || fills_y, "inked box {lo:?}..{hi:?}");
    // The curve's aspect (its exact bounding box) is kept: the inked box has the same shape, to
    // the stroke's width.
    let pts: Vec<glam::DVec2> = bez
        .split(' ')
        .map(|p| {
            let (x, y) = p.split_once(',').expect("x,y");
            glam::DVec2::new(x.parse().expect("x"), y.parse().expect("y"))
        })
        .collect();
    let (blo, bhi) = conica::geom::Bezier::new(pts)
        .expect("bezier")
        .bounding_box();
    let scale = f64::min(
        f64::from(w - 48) / (bhi.x - blo.x),
        f64::from(h - 48) / (bhi.y - blo.y),
    );
    let (iw, ih) = (f64::from(hi.0 - lo.0), f64::from(hi.1 - lo.1));
    assert!((iw - scale * (bhi.x - blo.x)).abs() <= 4.0, "width {iw}");
    assert!((ih - scale * (bhi.y - blo.y)).abs() <= 4.0, "height {ih}");
}

#[test]
fn export_csv_of_a_circle_has_the_closed_forms() {
    // Circle of radius R = 2: s = R t, r = R^(2/3) t, κ = 1/R, k = (R·R)^(−2/3) (the ellipse's
    // (ab)^(−2/3)); the affine arc
    // length polyline of a circle is affinely regular, so κ^m_i = k there too.
    let csv = tmp("circle.csv");
    let (code, _, err) = conica(&[
        "export",
        "--expr",
        "2*cos(t); 2*sin(t)",
        "--range",
        "0, 3",
        "-n",
        "12",
        "-o",
        csv.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&csv).expect("written");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("source,index,t,s,r,kappa,k,kappa_m"));
    let r23 = 2f64.powf(2.0 / 3.0);
    let (mut curve_rows, mut poly_rows) = (0, 0);
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        assert_eq!(f.len(), 8, "{l}");
        let v = |i: usize| f[i].parse::<f64>().expect("number");
        let t = v(2);
        assert!((v(3) - 2.0 * t).abs() < 1e-9, "s: {l}");
        assert!((v(4) - r23 * t).abs() < 1e-9, "r: {l}");
        assert!((v(5) - 0.5).abs() < 1e-9, "kappa: {l}");
        assert!((v(6) - 1.0 / (r23 * r23)).abs() < 1e-9, "k: {l}");
        match f[0] {
            "curve" => {
                curve_rows += 1;
                assert!(f[7].is_empty());
            }
            "polyline" => {
                poly_rows += 1;
                if !f[7].is_empty() {
                    let k = 1.0 / (r23 * r23);
                    // Discretisation: κ^m_i − k = O(θ²) for edges turning by θ = 0.25 here
                    // (measured 0.53 %).
                    assert!((v(7) - k).abs() < 1e-2 * k, "kappa_m: {l}");
                }
            }
            other => panic!("source {other}"),
        }
    }
    assert_eq!(curve_rows, 1001);
    assert_eq!(poly_rows, 13);
}

#[test]
fn exact_arcs_flag_keeps_svg_arcs_as_formula_curves() {
    let svg = tmp("circle.svg");
    std::fs::write(
        &svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg"><circle cx="0" cy="0" r="2"/></svg>"#,
    )
    .expect("write");
    let s = svg.to_str().expect("utf-8");
    let (code, out, err) = conica(&["info", s, "--exact-arcs", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["kind"], "formula");
    // Length of the exact circle: 2π r.
    let len = v["length"].as_f64().expect("length");
    assert!((len - 4.0 * std::f64::consts::PI).abs() < 1e-9, "{len}");
    let (code, out, err) = conica(&["info", s, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["kind"], "path");
}

/// A project file of a line (curve 0), a quadratic (curve 1, hidden) and a cubic (curve 2):
/// written with the library's own project writer, so the test reads what a saved document holds.
fn three_curve_project(name: &str, hide_1: bool, with_1: bool) -> PathBuf {
    use conica::app::document::{CurveItem, Document};
    use conica::geom::Bezier;
    let v = glam::DVec2::new;
    let item = |name: &str, visible: bool, pts: Vec<glam::DVec2>| CurveItem {
        name: name.into(),
        visible,
        nodes: Vec::new(),
        curve: Bezier::new(pts).expect("bezier").into(),
    };
    let mut curves = vec![item("line", true, vec![v(0.0, 0.0), v(4.0, 1.0)])];
    if with_1 {
        curves.push(item(
            "quadratic",
            !hide_1,
            vec![v(0.0, 3.0), v(2.0, 6.0), v(4.0, 3.0)],
        ));
    }
    curves.push(item(
        "cubic",
        true,
        vec![v(5.0, 0.0), v(6.0, 3.0), v(8.0, -1.0), v(9.0, 2.0)],
    ));
    let doc = Document {
        curves,
        ..Document::default()
    };
    let p = tmp(name);
    std::fs::write(
        &p,
        conica::app::project::project_to_string(&doc).expect("project"),
    )
    .expect("write");
    p
}

/// The path commands' letters of the `curve` layer of an exported file.
fn curve_layer_commands(svg: &Path) -> Vec<char> {
    let text = std::fs::read_to_string(svg).expect("written");
    let groups = svg_paths_by_group(&text);
    let (_, ds) = groups
        .iter()
        .find(|(id, _)| id == "curve")
        .expect("curve layer");
    ds.iter()
        .flat_map(|d| path_commands(d))
        .map(|s| match s {
            svgtypes::PathSegment::MoveTo { .. } => 'M',
            svgtypes::PathSegment::LineTo { .. } => 'L',
            svgtypes::PathSegment::Quadratic { .. } => 'Q',
            svgtypes::PathSegment::CurveTo { .. } => 'C',
            _ => '?',
        })
        .collect()
}

/// README: `export`/`render` use all visible curves unless `--curve` (which picks one, hidden or
/// not). The curves are told apart by their degree: `export` writes a line as `L`, a quadratic
/// as `Q`, a cubic as `C`.
#[test]
fn export_and_render_use_the_visible_curves_unless_curve_is_given() {
    let hidden = three_curve_project("hidden.conica.json", true, true);
    let h = hidden.to_str().expect("utf-8");
    let out = tmp("visible.svg");
    let o = out.to_str().expect("utf-8");
    let run = |extra: &[&str]| {
        let mut args = vec!["export", h, "-o", o, "--layers", "curve"];
        args.extend_from_slice(extra);
        let (code, _, err) = conica(&args);
        assert_eq!(code, 0, "{extra:?}: {err}");
        curve_layer_commands(&out)
    };
    assert_eq!(run(&[]), vec!['M', 'L', 'M', 'C'], "curves 0 and 2, not 1");
    assert_eq!(
        run(&["--curve", "1"]),
        vec!['M', 'Q'],
        "the hidden one, asked for"
    );
    assert_eq!(run(&["--curve", "2"]), vec!['M', 'C']);
    #[cfg(feature = "gui")]
    {
        // render: the image with the hidden curve is the image without it, and differs from
        // the one with it shown.
        let shown = three_curve_project("shown.conica.json", false, true);
        let without = three_curve_project("without.conica.json", false, false);
        let png = |f: &Path, name: &str| {
            let p = tmp(name);
            let (code, _, err) = conica(&[
                "render",
                f.to_str().expect("utf-8"),
                "-o",
                p.to_str().expect("utf-8"),
                "--width",
                "200",
                "--height",
                "150",
                "--layers",
                "curve",
            ]);
            assert_eq!(code, 0, "{err}");
            image::open(&p).expect("a PNG").to_rgba8().into_raw()
        };
        let (a, b, c) = (
            png(&hidden, "hidden.png"),
            png(&without, "without.png"),
            png(&shown, "shown.png"),
        );
        assert!(a == b, "a hidden curve is not drawn");
        assert!(a != c, "a shown curve is drawn");
    }
}

/// Distance from p to the segment [a, b] (closed form).
fn seg_dist(p: glam::DVec2, a: glam::DVec2, b: glam::DVec2) -> f64 {
    let d = b - a;
    let l = d.length_squared();
    let u = if l > 0.0 {
        ((p - a).dot(d) / l).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + d * u - p).length()
}

/// Distance from p to a polyline.
fn poly_dist(p: glam::DVec2, line: &[glam::DVec2]) -> f64 {
    line.windows(2)
        .map(|w| seg_dist(p, w[0], w[1]))
        .fold(f64::INFINITY, f64::min)
}

/// README: `fit -o` writes hyperbolic arcs as quadratics within ε/10. The spline's arcs come
/// from `fit --json` (each as its rational quadratic p0, p1, w, p2: the test's own evaluation),
/// the written path from the SVG's `fit` group (y flipped back); both are sampled densely
/// (polyline chords off the curves by < 1e-8 here) and compared both ways.
#[test]
fn fit_svg_writes_hyperbolic_arcs_within_a_tenth_of_the_tolerance() {
    use glam::DVec2;
    let eps = 1e-3;
    let svg = tmp("hyperbola-fit.svg");
    let (code, out, err) = conica(&[
        "fit",
        "--expr",
        "1.5*cosh(t); 0.8*sinh(t)",
        "--range",
        "-1.4,1.1",
        "--kind",
        "conic",
        "--tolerance",
        &eps.to_string(),
        "--json",
        "-o",
        svg.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let pt =
        |x: &serde_json::Value| DVec2::new(x[0].as_f64().expect("x"), x[1].as_f64().expect("y"));
    let mut arcs: Vec<Vec<DVec2>> = Vec::new();
    let mut hyperbolic = 0;
    for a in v["arcs"].as_array().expect("arcs") {
        let (p0, p2) = (pt(&a["p0"]), pt(&a["p2"]));
        let n = 2000;
        let line: Vec<DVec2> = if a["bezier"].is_null() {
            vec![p0, p2]
        } else {
            let p1 = pt(&a["bezier"]["p1"]);
            let w = a["bezier"]["w"].as_f64().expect("w");
            (0..=n)
                .map(|i| {
                    let u = f64::from(i) / f64::from(n);
                    let (b0, b1, b2) = ((1.0 - u) * (1.0 - u), 2.0 * u * (1.0 - u) * w, u * u);
                    (p0 * b0 + p1 * b1 + p2 * b2) / (b0 + b1 + b2)
                })
                .collect()
        };
        hyperbolic += usize::from(a["type"] == "hyperbola");
        arcs.push(line);
    }
    assert!(
        hyperbolic >= 1,
        "the fit of a hyperbola has hyperbolic arcs"
    );
    // The written path: M, Q and L only (no cubic, no elliptic A), in document coordinates.
    let text = std::fs::read_to_string(&svg).expect("written");
    let groups = svg_paths_by_group(&text);
    let (_, ds) = groups
        .iter()
        .find(|(id, _)| id == "fit")
        .expect("fit group");
    let mut path: Vec<DVec2> = Vec::new();
    let mut cur = DVec2::ZERO;
    for seg in ds.iter().flat_map(|d| path_commands(d)) {
        let doc = |x: f64, y: f64| DVec2::new(x, -y);
        match seg {
            svgtypes::PathSegment::MoveTo { abs: true, x, y } => {
                cur = doc(x, y);
                path.push(cur);
            }
            svgtypes::PathSegment::LineTo { abs: true, x, y } => {
                cur = doc(x, y);
                path.push(cur);
            }
            svgtypes::PathSegment::Quadratic {
                abs: true,
                x1,
                y1,
                x,
                y,
            } => {
                let (q0, q1, q2) = (cur, doc(x1, y1), doc(x, y));
                for i in 1..=200 {
                    let u = f64::from(i) / 200.0;
                    path.push(
                        q0 * ((1.0 - u) * (1.0 - u)) + q1 * (2.0 * u * (1.0 - u)) + q2 * (u * u),
                    );
                }
                cur = q2;
            }
            other => panic!("unexpected path command {other:?}"),
        }
    }
    let path_to_arcs = path
        .iter()
        .map(|&p| {
            arcs.iter()
                .map(|a| poly_dist(p, a))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max);
    let arcs_to_path = arcs
        .iter()
        .flat_map(|a| a.iter().step_by(4))
        .map(|&p| poly_dist(p, &path))
        .fold(0.0, f64::max);
    println!("fit -o, hyperbola: path → arcs {path_to_arcs:e}, arcs → path {arcs_to_path:e}");
    assert!(path_to_arcs <= eps / 10.0, "{path_to_arcs:e} > ε/10");
    assert!(arcs_to_path <= eps / 10.0, "{arcs_to_path:e} > ε/10");
}

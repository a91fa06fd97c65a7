//! SVG import: every real file in shared/data imports (with a report), its curves rasterise like
//! the original (both through usvg/resvg's own parser and tiny-skia, one plain 1 px black stroke),
//! and the path-data edge cases, each as its own test.

use std::path::PathBuf;

use conica::app::svg_export::{ExportOptions, Style, document_layer, export_svg};
use conica::app::svg_import::{
    ArcKind, ImportOptions, ImportSpace, PathDataErrorKind, PathSeg, arc_cubics, arc_to_center,
    cubic_arc_error, import_svg, parse_path_data,
};
use conica::geom::{AnyCurve, ParamCurve};
use glam::DVec2;
use resvg::tiny_skia;
use resvg::usvg;

fn data_dir() -> Option<PathBuf> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    [
        here.join("../shared/data"),
        here.join("shared/data"),
        PathBuf::from("/work/shared/data"),
    ]
    .into_iter()
    .find(|c| c.join("svg").is_dir())
}

fn data_files() -> Vec<PathBuf> {
    let Some(d) = data_dir() else {
        panic!("shared/data not found beside the repository");
    };
    let mut v: Vec<PathBuf> = std::fs::read_dir(d.join("svg"))
        .expect("svg dir")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    v.push(d.join("glyphs/Cantarell-Regular.svg"));
    v.push(d.join("glyphs/NimbusRoman-Regular.svg"));
    v.sort();
    v
}

// ----------------------------------------------------------------------------------------------
// Restyling and rasterisation (independent of the code under test: usvg parses both files)
// ----------------------------------------------------------------------------------------------

const SVG_NS: &str = "http://www.w3.org/2000/svg";
const XLINK_NS: &str = "http://www.w3.org/1999/xlink";

/// Presentation attributes removed so that every shape gets the root's plain style.
const STYLE_ATTRS: &[&str] = &[
    "style",
    "class",
    "fill",
    "stroke",
    "stroke-width",
    "stroke-dasharray",
    "stroke-opacity",
    "fill-opacity",
    "opacity",
    "filter",
    "clip-path",
    "mask",
    "marker-start",
    "marker-mid",
    "marker-end",
    "marker",
    "vector-effect",
    "paint-order",
    "stroke-linejoin",
    "stroke-linecap",
];

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('"', "&quot;")
}

/// Rewrites an SVG keeping only SVG-namespace elements and their geometric attributes, with
/// `fill="none" stroke="black"` on the root (display:none kept as an attribute).
fn restyle(text: &str) -> String {
    let doc = roxmltree::Document::parse_with_options(
        text,
        roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        },
    )
    .expect("xml");
    let mut out = String::new();
    fn walk(n: roxmltree::Node, out: &mut String, root: bool) {
        if !n.is_element() || n.tag_name().namespace() != Some(SVG_NS) {
            return;
        }
        let tag = n.tag_name().name();
        if matches!(
            tag,
            "style" | "script" | "text" | "title" | "desc" | "metadata"
        ) {
            return;
        }
        out.push('<');
        out.push_str(tag);
        if root {
            out.push_str(&format!(
                " xmlns=\"{SVG_NS}\" xmlns:xlink=\"{XLINK_NS}\" fill=\"none\" stroke=\"black\""
            ));
        }
        for a in n.attributes() {
            let name = a.name();
            if a.namespace() == Some(XLINK_NS) && name == "href" {
                out.push_str(&format!(" xlink:href=\"{}\"", esc(a.value())));
                continue;
            }
            if a.namespace().is_some() || STYLE_ATTRS.contains(&name) {
                continue;
            }
            out.push_str(&format!(" {}=\"{}\"", name, esc(a.value())));
        }
        let hidden = n.attribute("style").is_some_and(|s| {
            s.split(';').any(|d| {
                d.split_once(':')
                    .is_some_and(|(k, v)| k.trim() == "display" && v.trim() == "none")
            })
        });
        if hidden {
            out.push_str(" display=\"none\"");
        }
        if let Some(v) = n.attribute("style").and_then(|s| {
            s.split(';').find_map(|d| {
                d.split_once(':')
                    .filter(|(k, _)| k.trim() == "visibility")
                    .map(|(_, v)| v.trim().to_string())
            })
        }) {
            out.push_str(&format!(" visibility=\"{v}\""));
        }
        out.push('>');
        for c in n.children() {
            walk(c, out, false);
        }
        out.push_str(&format!("</{tag}>"));
    }
    walk(doc.root_element(), &mut out, true);
    out
}

/// All paths of a usvg tree in pixel space. The transform is accumulated from the group
/// transforms on the way down (usvg 0.45's `abs_transform` counts a `use` translation twice for
/// paths inside a `use` of a transformed element, e.g. openclipart-cartoon_tree_01).
fn collect(g: &usvg::Group, ts: tiny_skia::Transform, out: &mut Vec<tiny_skia::Path>) {
    let ts = ts.pre_concat(g.transform());
    for n in g.children() {
        match n {
            usvg::Node::Group(c) => collect(c, ts, out),
            usvg::Node::Path(p) => {
                if p.is_visible()
                    && let Some(q) = p.data().clone().transform(ts)
                {
                    out.push(q);
                }
            }
            _ => {}
        }
    }
}

/// Renders the SVG's geometry with a 1 px black stroke on white, scaled by `scale`.
fn raster(svg: &str, w: u32, h: u32, scale: f32) -> Vec<u8> {
    let tree = usvg::Tree::from_str(&restyle(svg), &usvg::Options::default()).expect("usvg");
    let mut paths = Vec::new();
    collect(tree.root(), tiny_skia::Transform::identity(), &mut paths);
    let mut pm = tiny_skia::Pixmap::new(w, h).expect("pixmap");
    pm.fill(tiny_skia::Color::WHITE);
    let mut paint = tiny_skia::Paint::default();
    paint.set_color(tiny_skia::Color::BLACK);
    paint.anti_alias = true;
    let stroke = tiny_skia::Stroke {
        width: 1.0,
        ..Default::default()
    };
    for p in paths {
        if let Some(p) = p.transform(tiny_skia::Transform::from_scale(scale, scale)) {
            pm.stroke_path(&p, &paint, &stroke, tiny_skia::Transform::identity(), None);
        }
    }
    pm.pixels().iter().map(|c| c.red()).collect()
}

struct Diff {
    mean: f64,
    inked_mean: f64,
    inked: usize,
}

fn compare(a: &[u8], b: &[u8]) -> Diff {
    let mut sum = 0.0;
    let mut inked = 0usize;
    for (x, y) in a.iter().zip(b) {
        let d = (f64::from(*x) - f64::from(*y)).abs() / 255.0;
        sum += d;
        if *x < 250 || *y < 250 {
            inked += 1;
        }
    }
    Diff {
        mean: sum / a.len() as f64,
        inked_mean: sum / inked.max(1) as f64,
        inked,
    }
}

#[test]
fn every_real_file_imports_and_rasterises_like_the_original() {
    let mut lines = Vec::new();
    for path in data_files() {
        let text = std::fs::read_to_string(&path).expect("read");
        let opts = ImportOptions {
            space: ImportSpace::Pixels,
            ..ImportOptions::default()
        };
        let imp = import_svg(&text, &opts).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let name = path
            .file_name()
            .expect("name")
            .to_string_lossy()
            .into_owned();
        assert!(!imp.document.curves.is_empty(), "{name}: no curves");
        let (vw, vh) = imp.report.viewport_px.expect("viewport");
        // Export in the same pixel frame.
        let eo = ExportOptions {
            view_box: Some([0.0, 0.0, vw, vh]),
            width_px: vw,
            ..ExportOptions::default()
        };
        let (svg, _) =
            export_svg(&[document_layer(&imp.document, Style::default())], &eo).expect("export");
        let tree = usvg::Tree::from_str(&restyle(&text), &usvg::Options::default()).expect("usvg");
        let size = tree.size();
        let scale = 600.0 / size.width().max(size.height());
        let (w, h) = (
            (size.width() * scale).ceil() as u32,
            (size.height() * scale).ceil() as u32,
        );
        let a = raster(&text, w, h, scale);
        let b = raster(&svg, w, h, scale);
        let d = compare(&a, &b);
        if let Some(dir) = std::env::var_os("CONICA_RASTER_DUMP") {
            for (tag, px) in [("orig", &a), ("export", &b)] {
                let mut pm = tiny_skia::Pixmap::new(w, h).expect("pixmap");
                for (o, g) in pm.pixels_mut().iter_mut().zip(px.iter()) {
                    *o = tiny_skia::PremultipliedColorU8::from_rgba(*g, *g, *g, 255).expect("rgba");
                }
                pm.save_png(PathBuf::from(&dir).join(format!("{name}.{tag}.png")))
                    .expect("png");
            }
        }
        lines.push(format!(
            "{name}: {} curves, {} skipped, {} arcs -> {} cubics; raster {w}x{h}: mean |diff| {:.5}% (over {} inked pixels {:.3}%)",
            imp.document.curves.len(),
            imp.report.skipped.len(),
            imp.report.arcs_converted,
            imp.report.arc_cubics,
            d.mean * 100.0,
            d.inked,
            d.inked_mean * 100.0
        ));
        for s in &imp.report.skipped {
            lines.push(format!(
                "    skipped <{}> {:?}: {}",
                s.element, s.id, s.reason
            ));
        }
        // Measured (tiny-skia 0.11, usvg 0.45): the mean difference is at most 0.082 %
        // (openclipart-clock01), over the inked pixels at most 3.40 % (openclipart-cartoon_tree_01);
        // it comes from the arcs alone (usvg flattens the original's arcs to cubics within 0.1
        // user units, Conica's export holds its cubics within 1e-6 of the size): files without
        // arcs (the glyphs, player_play, yoga) differ by 0. The bounds are those measurements
        // with a margin of about 20 %: 0.1 % and 4 %; and 0 without arcs.
        assert!(d.mean < 0.001, "{name}: mean difference {}", d.mean);
        assert!(d.inked > 0, "{name}: nothing drawn");
        assert!(
            d.inked_mean < 0.04,
            "{name}: mean difference over inked pixels {}",
            d.inked_mean
        );
        if imp.report.arcs_converted == 0 {
            assert!(
                d.mean < 1e-9,
                "{name}: no arcs, yet a difference {}",
                d.mean
            );
        }
    }
    println!("{}", lines.join("\n"));
}

#[test]
fn files_with_text_gradients_metadata_report_them() {
    // The README says gradients, filters, text and metadata appear: some file must report each.
    let mut reasons = Vec::new();
    for path in data_files() {
        let text = std::fs::read_to_string(&path).expect("read");
        let imp = import_svg(&text, &ImportOptions::default()).expect("import");
        for s in imp.report.skipped {
            reasons.push(s.element);
        }
    }
    for el in ["radialGradient", "metadata", "text", "image"] {
        assert!(
            reasons.iter().any(|r| r == el),
            "no file reported <{el}>: {reasons:?}"
        );
    }
}

// ----------------------------------------------------------------------------------------------
// Structure: transforms, use, units, shapes
// ----------------------------------------------------------------------------------------------

fn paths_of(svg: &str, opts: &ImportOptions) -> Vec<conica::geom::path::Path> {
    import_svg(svg, opts)
        .expect("import")
        .document
        .curves
        .into_iter()
        .map(|c| match c.curve {
            AnyCurve::Path { path } => path,
            other => panic!("not a path: {other:?}"),
        })
        .collect()
}

fn no_flip() -> ImportOptions {
    ImportOptions {
        flip_y: false,
        ..ImportOptions::default()
    }
}

#[test]
fn transforms_nest_and_use_translates() {
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink">
      <defs><path id="p" d="M1 0 L2 0"/></defs>
      <g transform="translate(10 20)"><g transform="scale(2)">
        <use xlink:href="#p" x="1" y="1"/>
        <use href="#p" transform="rotate(90)"/>
      </g></g>
      <path d="M0 0 L1 0" transform="matrix(1 0 0 1 5 5) skewX(45)"/>
    </svg>"##;
    let p = paths_of(svg, &no_flip());
    assert_eq!(p.len(), 3);
    // translate(10,20) scale(2) translate(1,1): (1,0) -> (10+2*2, 20+2*1) = (14, 22)
    assert_eq!(p[0].start(), DVec2::new(14.0, 22.0));
    assert_eq!(p[0].end(), DVec2::new(16.0, 22.0));
    // rotate(90): (1,0) -> (0,1) -> scale 2 -> (0,2) -> translate -> (10, 22)
    assert!((p[1].start() - DVec2::new(10.0, 22.0)).length() < 1e-12);
    assert!((p[1].end() - DVec2::new(10.0, 24.0)).length() < 1e-12);
    // skewX(45) of (1,0) is (1,0); then +5,5
    assert!((p[2].end() - DVec2::new(6.0, 5.0)).length() < 1e-12);
    // the defs path itself is not drawn
}

#[test]
fn symbol_through_use_gets_its_viewbox() {
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg">
      <symbol id="s" viewBox="0 0 10 10"><path d="M0 0 L10 10"/></symbol>
      <use href="#s" x="100" y="0" width="20" height="20"/>
    </svg>"##;
    let p = paths_of(svg, &no_flip());
    assert_eq!(p.len(), 1);
    assert!((p[0].start() - DVec2::new(100.0, 0.0)).length() < 1e-12);
    assert!((p[0].end() - DVec2::new(120.0, 20.0)).length() < 1e-12);
}

#[test]
fn circular_use_is_reported_not_followed() {
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg">
      <g id="a"><path d="M0 0 L1 1"/><use href="#a"/></g>
    </svg>"##;
    let imp = import_svg(svg, &no_flip()).expect("import");
    assert!(
        imp.report
            .skipped
            .iter()
            .any(|s| s.reason.contains("recursive"))
    );
    // The group's own path, and nothing of the recursive reference.
    assert_eq!(imp.document.curves.len(), 1);
}

#[test]
fn units_and_viewbox_in_pixel_space() {
    // 100mm wide, viewBox 0..10: one user unit is 10 mm = 37.795… px.
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="50mm" viewBox="0 0 10 5">
      <line x1="0" y1="0" x2="10" y2="5"/>
      <rect x="1in" y="0" width="1pt" height="1pc"/>
    </svg>"##;
    let opts = ImportOptions {
        space: ImportSpace::Pixels,
        flip_y: false,
        ..ImportOptions::default()
    };
    let imp = import_svg(svg, &opts).expect("import");
    let (w, h) = imp.report.viewport_px.expect("vp");
    assert!((w - 100.0 * 96.0 / 25.4).abs() < 1e-9);
    assert!((h - 50.0 * 96.0 / 25.4).abs() < 1e-9);
    let p = paths_of(svg, &opts);
    assert!((p[0].end() - DVec2::new(w, h)).length() < 1e-9);
    // rect: x = 96 user units, width 4/3, height 16 (then ×37.795 px per unit)
    let k = w / 10.0;
    let (lo, hi) = p[1].bounding_box();
    assert!((lo.x - 96.0 * k).abs() < 1e-9 && (hi.x - (96.0 + 4.0 / 3.0) * k).abs() < 1e-9);
    assert!((hi.y - 16.0 * k).abs() < 1e-9);
    // In user units the numbers are the file's own.
    let u = paths_of(svg, &no_flip());
    assert_eq!(u[0].end(), DVec2::new(10.0, 5.0));
}

#[test]
fn percent_lengths_use_the_viewport() {
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 200 100">
      <line x1="10%" y1="50%" x2="100%" y2="0"/>
      <circle cx="0" cy="0" r="10%"/>
    </svg>"##;
    let p = paths_of(svg, &no_flip());
    assert_eq!(p[0].start(), DVec2::new(20.0, 50.0));
    assert_eq!(p[0].end(), DVec2::new(200.0, 0.0));
    // r = 10% of sqrt((200² + 100²)/2)
    let r = 0.1 * ((200f64.powi(2) + 100f64.powi(2)) / 2.0).sqrt();
    assert!((p[1].start() - DVec2::new(r, 0.0)).length() < 1e-12);
}

#[test]
fn flip_y_negates_y() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M1 2 L3 4"/></svg>"#;
    let p = paths_of(svg, &ImportOptions::default());
    assert_eq!(p[0].start(), DVec2::new(1.0, -2.0));
    assert_eq!(p[0].end(), DVec2::new(3.0, -4.0));
}

/// Largest distance from sampled points of the path to the ellipse ((x−cx)/rx)² + ((y−cy)/ry)² = 1,
/// measured along the ray from the centre (an upper bound of nothing, a lower bound of the
/// Hausdorff distance's radial part; for circles it is exact).
fn circle_dev(p: &conica::geom::path::Path, c: DVec2, r: f64) -> f64 {
    let (a, b) = p.domain();
    let mut m: f64 = 0.0;
    for i in 0..=4000 {
        let q = p.eval(a + (b - a) * i as f64 / 4000.0);
        m = m.max(((q - c).length() - r).abs());
    }
    m
}

#[test]
fn circles_meet_the_stated_tolerance() {
    for (r, rel) in [(1.0, 1e-6), (50.0, 1e-3), (1000.0, 1e-8), (3.0, 1e-10)] {
        let svg = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100"><circle cx="7" cy="-3" r="{r}"/></svg>"#
        );
        let opts = ImportOptions {
            flip_y: false,
            arc_tolerance: rel,
            ..ImportOptions::default()
        };
        let imp = import_svg(&svg, &opts).expect("import");
        let tol = rel * (2f64).sqrt() * 100.0;
        assert!((imp.report.arc_tolerance_abs - tol).abs() < 1e-12 * tol);
        let p = paths_of(&svg, &opts);
        assert!(p[0].is_closed());
        let dev = circle_dev(&p[0], DVec2::new(7.0, -3.0), r);
        assert!(
            dev <= tol * (1.0 + 1e-6) + 1e-12 * r,
            "r {r} rel {rel}: dev {dev} > tol {tol}"
        );
        // …and not absurdly many pieces: one fewer would break the bound.
        let n = imp.report.arc_cubics / 4;
        if n > 1 {
            let e = r * cubic_arc_error(std::f64::consts::FRAC_PI_2 / (n - 1) as f64);
            assert!(
                e > tol,
                "r {r} rel {rel}: {n} pieces per quarter, {} would do ({e} ≤ {tol})",
                n - 1
            );
        }
        assert!(imp.report.notes.iter().any(|n| n.contains("converted to")));
    }
}

#[test]
fn ellipse_and_rounded_rect_stay_on_their_curves() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">
        <ellipse cx="50" cy="40" rx="30" ry="10"/>
        <rect x="10" y="10" width="40" height="20" rx="5"/>
        </svg>"#;
    let p = paths_of(svg, &no_flip());
    let tol = 1e-6 * 2f64.sqrt() * 100.0;
    let (a, b) = p[0].domain();
    for i in 0..=2000 {
        let q = p[0].eval(a + (b - a) * i as f64 / 2000.0);
        // implicit value error ≈ 2·dist/r: scale back to a distance estimate
        let v = ((q.x - 50.0) / 30.0).powi(2) + ((q.y - 40.0) / 10.0).powi(2) - 1.0;
        assert!(
            v.abs() * 10.0 / 2.0 <= tol * 1.01,
            "ellipse point {q} off by {v}"
        );
    }
    // rounded rect: 4 lines + 4 arcs; ry defaults to rx
    let (lo, hi) = p[1].bounding_box();
    assert!(
        (lo - DVec2::new(10.0, 10.0)).length() < 1e-12
            && (hi - DVec2::new(50.0, 30.0)).length() < 1e-12
    );
    let (a, b) = p[1].domain();
    for i in 0..=2000 {
        let q = p[1].eval(a + (b - a) * i as f64 / 2000.0);
        let c = DVec2::new(q.x.clamp(15.0, 45.0), q.y.clamp(15.0, 25.0));
        let d = (q - c).length();
        let on_edge = (q.x - 10.0).abs() < 1e-9
            || (q.x - 50.0).abs() < 1e-9
            || (q.y - 10.0).abs() < 1e-9
            || (q.y - 30.0).abs() < 1e-9;
        assert!(on_edge || (d - 5.0).abs() <= tol * 1.01, "rect point {q}");
    }
}

#[test]
fn polygon_closes_polyline_odd_count_reports() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg">
        <polygon points="0,0 10,0 10,10"/>
        <polyline id="pl" points="0 0 1 1 2"/>
        </svg>"#;
    let imp = import_svg(svg, &no_flip()).expect("import");
    let p = paths_of(svg, &no_flip());
    assert!(p[0].is_closed());
    assert_eq!(p[0].len(), 3);
    assert!(!p[1].is_closed());
    assert_eq!(p[1].len(), 1);
    assert!(
        imp.report
            .skipped
            .iter()
            .any(|s| s.id.as_deref() == Some("pl") && s.reason.contains("odd"))
    );
}

#[test]
fn unsupported_elements_are_listed_never_dropped() {
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape">
        <text id="t">hi</text><image id="im" href="x.png"/>
        <filter id="f"/><linearGradient id="g"/><inkscape:perspective id="ip"/>
        <path id="hidden" d="M0 0 L1 1" style="display:none"/>
        <path id="clipped" d="M0 0 L1 1" clip-path="url(#c)"/>
        </svg>"##;
    let imp = import_svg(svg, &no_flip()).expect("import");
    for (el, id) in [
        ("text", "t"),
        ("image", "im"),
        ("filter", "f"),
        ("linearGradient", "g"),
        ("inkscape:perspective", "ip"),
        ("path", "hidden"),
        ("path", "clipped"),
    ] {
        assert!(
            imp.report
                .skipped
                .iter()
                .any(|s| s.element == el && s.id.as_deref() == Some(id)),
            "<{el} id={id}> not reported: {:?}",
            imp.report.skipped
        );
    }
    assert_eq!(imp.document.curves.len(), 1);
}

#[test]
fn visibility_hidden_imports_invisible() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"><g visibility="hidden"><path d="M0 0 L1 1"/><path visibility="visible" d="M0 0 L2 1"/></g></svg>"#;
    let imp = import_svg(svg, &no_flip()).expect("import");
    assert!(!imp.document.curves[0].visible);
    assert!(imp.document.curves[1].visible);
}

#[test]
fn not_svg_and_bad_xml_are_errors() {
    assert!(import_svg("<html/>", &ImportOptions::default()).is_err());
    assert!(
        import_svg(
            "<svg xmlns=\"http://www.w3.org/2000/svg\">",
            &ImportOptions::default()
        )
        .is_err()
    );
    assert!(import_svg("", &ImportOptions::default()).is_err());
}

// ----------------------------------------------------------------------------------------------
// Path data edge cases
// ----------------------------------------------------------------------------------------------

fn ends(d: &str) -> Vec<Vec<DVec2>> {
    let p = parse_path_data(d);
    assert!(p.error.is_none(), "{d}: {:?}", p.error);
    p.subpaths
        .iter()
        .map(|s| {
            std::iter::once(s.start)
                .chain(s.segments.iter().map(|g| g.end()))
                .collect()
        })
        .collect()
}

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

#[test]
fn implicit_lineto_after_moveto() {
    assert_eq!(
        ends("M0 0L1 1 2 2"),
        vec![vec![v(0., 0.), v(1., 1.), v(2., 2.)]]
    );
    assert_eq!(
        ends("M0 0 1 1 2 2"),
        vec![vec![v(0., 0.), v(1., 1.), v(2., 2.)]]
    );
    // relative moveto: implicit relative linetos
    assert_eq!(
        ends("m1 1 1 1 1 1"),
        vec![vec![v(1., 1.), v(2., 2.), v(3., 3.)]]
    );
}

#[test]
fn relative_moveto_after_closepath() {
    // After z the current point is the subpath start (10,10); m is relative to it.
    let e = ends("M10 10 l5 0 l0 5 z m1 1 l1 0");
    assert_eq!(
        e[0],
        vec![v(10., 10.), v(15., 10.), v(15., 15.), v(10., 10.)]
    );
    assert_eq!(e[1], vec![v(11., 11.), v(12., 11.)]);
    let p = parse_path_data("M10 10 l5 0 l0 5 z m1 1 l1 0");
    assert!(p.subpaths[0].closed && !p.subpaths[1].closed);
    // A drawing command right after z starts a new subpath at the old start.
    let e = ends("M10 10 h5 v5 z l1 1");
    assert_eq!(e[1], vec![v(10., 10.), v(11., 11.)]);
}

#[test]
fn numbers_run_together() {
    // 1e-3.5-2 is three numbers: 1e-3, .5, -2.
    let p = parse_path_data("M1e-3.5-2 0");
    assert!(p.error.is_none());
    let e = ends("M1e-3.5-2 0");
    assert_eq!(e[0], vec![v(1e-3, 0.5), v(-2.0, 0.0)]);
    assert_eq!(ends("M.5.5L-.5-.5")[0], vec![v(0.5, 0.5), v(-0.5, -0.5)]);
    assert_eq!(ends("M1E2,+3e+1")[0], vec![v(100.0, 30.0)]);
}

#[test]
fn compact_arc_flags() {
    // a rx ry rot large sweep x y with flags run together: "0 0110 10" = 0, 0,1, 10 10? no: flags are single chars
    let p = parse_path_data("M0 0a5 5 0 1110 0");
    assert!(p.error.is_none(), "{:?}", p.error);
    match p.subpaths[0].segments[0] {
        PathSeg::Arc {
            large_arc,
            sweep,
            to,
            ..
        } => {
            assert!(large_arc && sweep);
            assert_eq!(to, v(10.0, 0.0));
        }
        ref s => panic!("{s:?}"),
    }
}

#[test]
fn arc_with_zero_radius_is_a_line() {
    assert_eq!(
        arc_to_center(v(0., 0.), v(3., 4.), v(0., 5.), 0.0, false, true),
        ArcKind::Line
    );
    assert_eq!(
        arc_to_center(v(0., 0.), v(3., 4.), v(5., 0.), 30.0, true, false),
        ArcKind::Line
    );
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 A0 5 0 0 1 3 4"/></svg>"#;
    let p = paths_of(svg, &no_flip());
    assert_eq!(p[0].segments()[0].points(), &[v(0., 0.), v(3., 4.)]);
    // Identical end points: the arc is omitted.
    assert_eq!(
        arc_to_center(v(1., 1.), v(1., 1.), v(5., 5.), 0.0, false, true),
        ArcKind::Omitted
    );
}

#[test]
fn out_of_range_flags_are_errors() {
    // SVG's grammar allows only 0 and 1: anything else stops the path before that command.
    let a = parse_path_data("M0 0 L1 0 A10 10 0 2 -3 20 0");
    let e = a.error.expect("an error");
    assert_eq!((e.line, e.column, e.command), (1, 20, Some('A')));
    assert_eq!(e.kind, PathDataErrorKind::ArcFlag("'2'".to_string()));
    assert_eq!(a.subpaths.len(), 1);
    assert_eq!(a.subpaths[0].segments, vec![PathSeg::Line(v(1.0, 0.0))]);
    // negative radii are taken as absolute values
    let s1 =
        r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 A-10 -10 0 0 1 20 0"/></svg>"#;
    let s2 = r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 A10 10 0 0 1 20 0"/></svg>"#;
    assert_eq!(paths_of(s1, &no_flip()), paths_of(s2, &no_flip()));
}

#[test]
fn radii_too_small_are_scaled_up() {
    // Chord 10, radius 1: scaled to 5, a half circle with centre (5, 0).
    match arc_to_center(v(0., 0.), v(10., 0.), v(1., 1.), 0.0, false, true) {
        ArcKind::Arc(a) => {
            assert!((a.radii - v(5., 5.)).length() < 1e-12);
            assert!((a.dtheta.abs() - std::f64::consts::PI).abs() < 1e-12);
            for c in arc_cubics(v(0., 0.), v(10., 0.), &a, 8) {
                for k in 0..=10 {
                    let q = conica::geom::bezier::de_casteljau(&c, k as f64 / 10.0);
                    assert!(((q - v(5., 0.)).length() - 5.0).abs() < 1e-6);
                }
            }
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn huge_radii_give_an_almost_straight_arc() {
    // 1e150: a proper arc (Λ = 2.5e-299); 1e300: Λ underflows to 0 and the arc is the line it
    // equals in f64 (sagitta 1.25e-299).
    for r in [1e150, 1e300] {
        match arc_to_center(v(0., 0.), v(10., 0.), v(r, r), 0.0, false, true) {
            ArcKind::Arc(a) => {
                let cs = arc_cubics(v(0., 0.), v(10., 0.), &a, 1);
                assert_eq!(cs.len(), 1);
                for p in cs[0] {
                    assert!(p.is_finite());
                    // the sagitta of a 10-chord on radius r is 12.5/r: the controls are on the
                    // chord up to rounding of the chord's size
                    assert!(p.y.abs() < 1e-14 && p.x > -1e-9 && p.x < 10.0 + 1e-9, "{p}");
                }
                assert!((cs[0][1] - v(10.0 / 3.0, 0.0)).length() < 1e-9);
                assert!(r < 1e200);
            }
            ArcKind::Line => assert!(r > 1e200),
            ArcKind::Omitted => panic!("omitted"),
        }
    }
    // Through the importer: finite, on the chord.
    let svg =
        r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 A1e300 1e300 0 0 1 10 0"/></svg>"#;
    let p = paths_of(svg, &no_flip());
    assert_eq!(p[0].end(), v(10.0, 0.0));
    // A large-arc with huge radius goes all the way round a huge circle: still finite.
    let big = parse_path_data("M0 0 A1e300 1e300 0 1 1 10 0");
    assert!(big.error.is_none());
    let svg =
        r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 A1e300 1e300 0 1 1 10 0"/></svg>"#;
    let imp = import_svg(svg, &no_flip()).expect("import");
    for c in &imp.document.curves {
        for q in c.curve.control_points() {
            assert!(q.is_finite());
        }
    }
}

#[test]
fn smooth_commands_reflect() {
    let p = parse_path_data("M0 0 C1 1 2 1 3 0 S5 -1 6 0 Q7 1 8 0 T10 0 s1 1 2 0 t2 0");
    assert!(p.error.is_none());
    let s = &p.subpaths[0].segments;
    assert_eq!(s[1], PathSeg::Cubic(v(4., -1.), v(5., -1.), v(6., 0.)));
    assert_eq!(s[3], PathSeg::Quad(v(9., -1.), v(10., 0.)));
    // s after a T: no cubic control to reflect → first control = current point
    assert_eq!(s[4], PathSeg::Cubic(v(10., 0.), v(11., 1.), v(12., 0.)));
    // t after an s: no quadratic control → control = current point
    assert_eq!(s[5], PathSeg::Quad(v(12., 0.), v(14., 0.)));
}

#[test]
fn horizontal_vertical_relative_and_absolute() {
    assert_eq!(
        ends("M1 2 H5 v3 h-2 V0")[0],
        vec![v(1., 2.), v(5., 2.), v(5., 5.), v(3., 5.), v(3., 0.)]
    );
}

#[test]
fn error_stops_and_keeps_what_parsed() {
    let p = parse_path_data("M0 0 L1 1 L2 x M5 5 L6 6");
    let e = p.error.expect("error");
    assert_eq!((e.line, e.column), (1, 14));
    assert_eq!(p.subpaths.len(), 1);
    assert_eq!(p.subpaths[0].segments.len(), 1);
    // multi-line position
    let p = parse_path_data("M0 0\nL1 1\n  L2 2 #");
    let e = p.error.expect("error");
    assert_eq!((e.line, e.column), (3, 8));
    assert_eq!(p.subpaths[0].segments.len(), 2);
    // must start with moveto
    let p = parse_path_data("L1 1");
    assert!(p.error.is_some() && p.subpaths.is_empty());
    // the importer reports it with the element id
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"><path id="bad" d="M0 0 L1 1 L2"/></svg>"#;
    let imp = import_svg(svg, &no_flip()).expect("import");
    assert_eq!(imp.document.curves.len(), 1);
    let s = imp
        .report
        .skipped
        .iter()
        .find(|s| s.id.as_deref() == Some("bad"))
        .expect("reported");
    assert!(s.reason.contains("column 13"), "{}", s.reason);
}

#[test]
fn lone_moveto_and_empty_data() {
    assert!(parse_path_data("").subpaths.is_empty());
    assert!(parse_path_data("   ").error.is_none());
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"><path id="m" d="M1 1"/></svg>"#;
    let imp = import_svg(svg, &no_flip()).expect("import");
    assert!(imp.document.curves.is_empty());
    assert!(
        imp.report
            .skipped
            .iter()
            .any(|s| s.id.as_deref() == Some("m"))
    );
}

#[test]
fn every_subpath_is_a_curve() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"><path id="two" d="M0 0 L1 0 L1 1 Z M5 5 L6 6"/></svg>"#;
    let imp = import_svg(svg, &no_flip()).expect("import");
    assert_eq!(imp.document.curves.len(), 2);
    assert_eq!(imp.document.curves[0].name, "two #1");
    let p = paths_of(svg, &no_flip());
    assert!(p[0].is_closed() && p[0].len() == 3);
    assert!(!p[1].is_closed());
}

/// Cross-check against svgtypes' own path parser (a second, independent implementation) on the
/// real files: same end points for every segment.
#[test]
fn path_parser_agrees_with_svgtypes_on_real_files() {
    let mut checked = 0;
    for path in data_files() {
        let text = std::fs::read_to_string(&path).expect("read");
        let doc = roxmltree::Document::parse_with_options(
            &text,
            roxmltree::ParsingOptions {
                allow_dtd: true,
                ..Default::default()
            },
        )
        .expect("xml");
        for n in doc.descendants().filter(|n| n.has_tag_name("path")) {
            let Some(d) = n.attribute("d") else { continue };
            let mine = parse_path_data(d);
            let mut theirs: Vec<DVec2> = Vec::new();
            let mut start = v(0.0, 0.0);
            // svgtypes may emit a MoveTo after ClosePath (for a drawing command after z) where
            // our parser starts the next subpath itself: skip a MoveTo onto the current point
            // right after a ClosePath.
            let mut after_close = false;
            for s in svgtypes::SimplifyingPathParser::from(d) {
                match s {
                    Ok(svgtypes::SimplePathSegment::MoveTo { x, y }) => {
                        if !(after_close && theirs.last() == Some(&v(x, y))) {
                            theirs.push(v(x, y));
                        }
                        start = v(x, y);
                        after_close = false;
                    }
                    Ok(svgtypes::SimplePathSegment::LineTo { x, y })
                    | Ok(svgtypes::SimplePathSegment::Quadratic { x, y, .. })
                    | Ok(svgtypes::SimplePathSegment::CurveTo { x, y, .. }) => {
                        theirs.push(v(x, y));
                        after_close = false;
                    }
                    Ok(svgtypes::SimplePathSegment::ClosePath) => {
                        // z draws a line back to the start where the current point is elsewhere
                        if theirs.last() != Some(&start) {
                            theirs.push(start);
                        }
                        after_close = true;
                    }
                    Err(_) => break,
                }
            }
            let mut ours = Vec::new();
            for s in &mine.subpaths {
                if !(ours.last() == Some(&s.start) && s.segments.is_empty()) {
                    ours.push(s.start);
                }
                for g in &s.segments {
                    ours.push(g.end());
                }
            }
            // Without arcs the two lists must be the same, point for point.
            if !d.contains(['A', 'a']) {
                assert_eq!(ours.len(), theirs.len(), "{}: {d}", path.display());
                for (p, q) in ours.iter().zip(&theirs) {
                    assert!(
                        (*p - *q).length() <= 1e-9 * (1.0 + p.length()),
                        "{p} vs {q}"
                    );
                }
            }
            // svgtypes splits arcs into cubics; compare the set of our end points in order
            // as a subsequence of theirs.
            let mut j = 0;
            for p in &ours {
                while j < theirs.len() && (theirs[j] - *p).length() > 1e-9 * (1.0 + p.length()) {
                    j += 1;
                }
                assert!(
                    j < theirs.len(),
                    "{}: point {p} not found in svgtypes' output",
                    path.display()
                );
                j += 1;
            }
            checked += 1;
        }
    }
    assert!(checked > 100, "only {checked} paths");
}

#[test]
fn relative_coordinates_that_overflow_are_an_error() {
    // Found by the long fuzz run: 1e308 + 1e308 overflows to +inf in a relative command.
    for d in [
        "M1e308-865878.96h1e308",
        "M1e308 0 l1e308 0",
        "m1e308 1 m1e308 1",
    ] {
        let r = parse_path_data(d);
        let e = r.error.as_ref().expect("an error");
        assert_eq!(e.kind, PathDataErrorKind::CoordinateOverflow, "{d}: {e}");
        for s in &r.subpaths {
            assert!(s.start.is_finite());
            assert!(s.segments.iter().all(|g| g.is_finite()), "{d}");
        }
    }
}

#[test]
fn exact_arcs_become_exact_ellipse_formulas() {
    let opts = ImportOptions {
        exact_arcs: true,
        flip_y: false,
        ..ImportOptions::default()
    };
    // A circle element: its four quarter arcs join into one formula curve on the circle.
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"><circle cx="3" cy="-2" r="5"/></svg>"#;
    let imp = import_svg(svg, &opts).expect("import");
    assert_eq!(imp.document.curves.len(), 1);
    let c = &imp.document.curves[0].curve;
    assert!(matches!(c, AnyCurve::Formula { .. }), "{c:?}");
    let (a, b) = c.domain();
    assert!(((b - a).abs() - 2.0 * std::f64::consts::PI).abs() < 1e-12);
    for i in 0..=64 {
        let p = c.eval(a + (b - a) * f64::from(i) / 64.0);
        assert!(((p - DVec2::new(3.0, -2.0)).length() - 5.0).abs() < 1e-12);
    }
    // A path: line, rotated elliptical arc, line → path, formula, path; the arc's ends are the
    // path's points and every point satisfies the rotated ellipse's equation (radii 5, 3, 30°).
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M -4 0 L 0 0 A 5 3 30 0 1 6 2 L 6 8"/></svg>"#;
    let imp = import_svg(svg, &opts).expect("import");
    let curves: Vec<&AnyCurve> = imp.document.curves.iter().map(|c| &c.curve).collect();
    assert_eq!(curves.len(), 3, "{curves:?}");
    assert!(matches!(curves[0], AnyCurve::Path { .. }));
    assert!(matches!(curves[2], AnyCurve::Path { .. }));
    let arc = curves[1];
    assert!(matches!(arc, AnyCurve::Formula { .. }));
    let (a, b) = arc.domain();
    assert!((arc.eval(a) - DVec2::new(0.0, 0.0)).length() < 1e-12);
    assert!((arc.eval(b) - DVec2::new(6.0, 2.0)).length() < 1e-12);
    // Centre from the SVG implementation notes (F.6.5), computed here independently.
    let phi = 30f64.to_radians();
    let (rx, ry) = (5.0, 3.0);
    let (p1, p2) = (DVec2::new(0.0, 0.0), DVec2::new(6.0, 2.0));
    let rot =
        |v: DVec2, t: f64| DVec2::new(t.cos() * v.x - t.sin() * v.y, t.sin() * v.x + t.cos() * v.y);
    let h = rot((p1 - p2) * 0.5, -phi);
    let lam = (h.x / rx).powi(2) + (h.y / ry).powi(2);
    assert!(lam < 1.0, "radii large enough");
    let k = ((rx * rx * ry * ry - rx * rx * h.y * h.y - ry * ry * h.x * h.x)
        / (rx * rx * h.y * h.y + ry * ry * h.x * h.x))
        .sqrt();
    // large-arc 0, sweep 1: the sign is −(fA == fS) → +.
    let cp = DVec2::new(k * rx * h.y / ry, -k * ry * h.x / rx);
    let centre = rot(cp, phi) + (p1 + p2) * 0.5;
    for i in 0..=32 {
        let p = arc.eval(a + (b - a) * f64::from(i) / 32.0);
        let q = rot(p - centre, -phi);
        let e = (q.x / rx).powi(2) + (q.y / ry).powi(2);
        assert!((e - 1.0).abs() < 1e-12, "{e}");
    }
    // The report says the arcs were kept exact.
    assert!(imp.report.notes.iter().any(|n| n.contains("kept exact")));
}

//! SVG export: round trips keep every coordinate, exact primitives where SVG has them, stated
//! approximations within their tolerance, clean numbers.

use std::path::PathBuf;

use conica::app::document::{CurveItem, Document};
use conica::app::numfmt::Precision;
use conica::app::svg_export::{
    Colour, ExportError, ExportOptions, Geometry, InvalidExport, Layer, Style, document_layer,
    export_svg,
};
use conica::app::svg_import::{ImportOptions, import_svg};
use conica::geom::conic::ConicParam;
use conica::geom::formula::FormulaCurve;
use conica::geom::path::Path;
use conica::geom::{AnyCurve, Bezier, ParamCurve};
use glam::DVec2;

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

fn data_files() -> Vec<PathBuf> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let d = [
        here.join("../shared/data"),
        here.join("shared/data"),
        PathBuf::from("/work/shared/data"),
    ]
    .into_iter()
    .find(|c| c.join("svg").is_dir())
    .expect("shared/data");
    let mut out: Vec<PathBuf> = std::fs::read_dir(d.join("svg"))
        .expect("dir")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    out.push(d.join("glyphs/Cantarell-Regular.svg"));
    out.push(d.join("glyphs/NimbusRoman-Regular.svg"));
    out.sort();
    out
}

fn export_doc(doc: &Document, opts: &ExportOptions) -> String {
    export_svg(&[document_layer(doc, Style::default())], opts)
        .expect("export")
        .0
}

fn assert_same_geometry(a: &Document, b: &Document, rel: f64, what: &str) {
    assert_eq!(a.curves.len(), b.curves.len(), "{what}: curve count");
    let mut scale: f64 = 0.0;
    for c in &a.curves {
        for p in c.curve.control_points() {
            scale = scale.max(p.abs().max_element());
        }
    }
    for (i, (x, y)) in a.curves.iter().zip(&b.curves).enumerate() {
        let (AnyCurve::Path { path: p }, AnyCurve::Path { path: q }) = (&x.curve, &y.curve) else {
            panic!("{what}: curve {i} not a path");
        };
        assert_eq!(p.is_closed(), q.is_closed(), "{what}: curve {i} closed");
        assert_eq!(p.len(), q.len(), "{what}: curve {i} segment count");
        for (s, t) in p.segments().iter().zip(q.segments()) {
            assert_eq!(s.degree(), t.degree(), "{what}: curve {i} degree");
            for (a, b) in s.points().iter().zip(t.points()) {
                assert!(
                    (*a - *b).abs().max_element() <= rel * scale,
                    "{what}: curve {i}: {a} vs {b}"
                );
            }
        }
    }
}

#[test]
fn svg_document_svg_document_keeps_every_coordinate() {
    for f in data_files() {
        let text = std::fs::read_to_string(&f).expect("read");
        let d1 = import_svg(&text, &ImportOptions::default())
            .expect("import")
            .document;
        let s1 = export_doc(&d1, &ExportOptions::default());
        let d2 = import_svg(&s1, &ImportOptions::default())
            .expect("reimport")
            .document;
        // Shortest round-trip numbers: identical to the last bit (1e-12 relative is the bound
        // asked for; 0 is what we get).
        assert_same_geometry(&d1, &d2, 0.0, &f.display().to_string());
        // …and the second export is the same text.
        let s2 = export_doc(&d2, &ExportOptions::default());
        assert_eq!(s1, s2, "{}", f.display());
    }
}

#[test]
fn significant_digits_round_trip_within_their_precision() {
    for f in data_files().into_iter().take(4) {
        let text = std::fs::read_to_string(&f).expect("read");
        let d1 = import_svg(&text, &ImportOptions::default())
            .expect("import")
            .document;
        let opts = ExportOptions {
            precision: Precision::Significant(8),
            ..ExportOptions::default()
        };
        let s = export_doc(&d1, &opts);
        let d2 = import_svg(&s, &ImportOptions::default())
            .expect("reimport")
            .document;
        assert_same_geometry(&d1, &d2, 1e-7, &f.display().to_string());
    }
}

fn path_doc(p: Path) -> Document {
    Document {
        curves: vec![CurveItem {
            name: "c".into(),
            visible: true,
            nodes: Vec::new(),
            curve: p.into(),
        }],
        ..Document::default()
    }
}

#[test]
fn clean_numbers_never_artefacts() {
    let p = Path::from_beziers(
        vec![Bezier::new(vec![v(212.16, 0.1), v(0.3, -1e-300), v(1e21, 7.0)]).expect("b")],
        false,
    )
    .expect("path");
    let s = export_doc(&path_doc(p), &ExportOptions::default());
    assert!(s.contains("M212.16,-0.1 Q0.3,1e-300 1e21,-7"), "{s}");
    assert!(!s.contains("9999999") && !s.contains("0000001"), "{s}");
}

#[test]
fn lines_quads_cubics_are_written_exactly() {
    let segs = vec![
        Bezier::new(vec![v(0., 0.), v(1., 0.)]).expect("l"),
        Bezier::new(vec![v(1., 0.), v(2., 1.), v(3., 0.)]).expect("q"),
        Bezier::new(vec![v(3., 0.), v(4., 1.), v(5., -1.), v(6., 0.)]).expect("c"),
        Bezier::new(vec![v(6., 0.), v(0., 0.)]).expect("closing"),
    ];
    let p = Path::from_beziers(segs, true).expect("path");
    let s = export_doc(&path_doc(p.clone()), &ExportOptions::default());
    assert!(
        s.contains("d=\"M0,0 L1,0 Q2,-1 3,0 C4,-1 5,1 6,0 Z\""),
        "{s}"
    );
    assert!(s.contains("nothing approximated"));
    let back = import_svg(&s, &ImportOptions::default())
        .expect("import")
        .document;
    assert_eq!(back.curves[0].curve, AnyCurve::from(p));
}

#[test]
fn viewbox_fits_the_content_with_margin() {
    let p = Path::polyline(&[v(10., 20.), v(30., 60.)], false).expect("p");
    let (s, st) = export_svg(
        &[document_layer(&path_doc(p), Style::default())],
        &ExportOptions::default(),
    )
    .expect("e");
    // content x 10..30, svg y -60..-20; extent 40, margin 2% = 0.8
    let vb = st.view_box;
    for (a, b) in vb.iter().zip([9.2, -60.8, 21.6, 41.6]) {
        assert!((a - b).abs() < 1e-12, "{vb:?}");
    }
    assert!(s.contains("viewBox=\"9.2 -60.8 21.6 41.6\""), "{s}");
}

#[test]
fn ellipse_arcs_are_elliptic_a_commands() {
    // A rotated ellipse with conjugate (non-orthogonal) semi-diameters.
    let param = ConicParam::Ellipse {
        centre: v(1.0, 2.0),
        u: v(3.0, 1.0),
        v: v(-0.5, 2.0),
    };
    let (th0, th1) = (0.3, 0.3 + 5.5);
    let layer = Layer {
        name: "conics".into(),
        style: Style::default(),
        items: vec![Geometry::ConicArc {
            param,
            theta0: th0,
            theta1: th1,
        }],
    };
    let (s, st) = export_svg(&[layer], &ExportOptions::default()).expect("export");
    assert_eq!(st.approx_cubics, 0);
    let d = s
        .split(" d=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .expect("d");
    // 5.5 rad in pieces of at most 2π/3: three A commands, nothing else
    assert_eq!(d.matches('A').count(), 3, "{d}");
    assert!(!d.contains('C') && !d.contains('L'), "{d}");
    // Import it back (arcs → cubics within 1e-9 of the drawing) and check every point against
    // the implicit equation of the ellipse: q = M⁻¹(p − c) has |q| = 1.
    let opts = ImportOptions {
        arc_tolerance: 1e-9,
        ..ImportOptions::default()
    };
    let back = import_svg(&s, &opts).expect("import");
    let m = glam::DMat2::from_cols(v(3.0, 1.0), v(-0.5, 2.0)).inverse();
    let c = &back.document.curves[0].curve;
    let (a, b) = c.domain();
    for i in 0..=3000 {
        let p = c.eval(a + (b - a) * i as f64 / 3000.0);
        let q = m * (p - v(1.0, 2.0));
        assert!((q.length() - 1.0).abs() < 1e-7, "{p}: |q| = {}", q.length());
    }
    // end points are the arc's ends
    let e0 = param.point(th0);
    let e1 = param.point(th1);
    assert!((c.eval(a) - e0).length() < 1e-12 && (c.eval(b) - e1).length() < 1e-12);
}

#[test]
fn parabolic_arcs_are_exact_quadratics() {
    let param = ConicParam::Parabola {
        origin: v(0.5, -1.0),
        u: v(1.0, 0.25),
        v: v(-0.2, 0.7),
    };
    let layer = Layer {
        name: "p".into(),
        style: Style::default(),
        items: vec![Geometry::ConicArc {
            param,
            theta0: -1.0,
            theta1: 2.0,
        }],
    };
    let (s, _) = export_svg(&[layer], &ExportOptions::default()).expect("export");
    let back = import_svg(&s, &ImportOptions::default())
        .expect("import")
        .document;
    let AnyCurve::Path { path } = &back.curves[0].curve else {
        panic!()
    };
    assert_eq!(path.len(), 1);
    let q = &path.segments()[0];
    assert_eq!(q.degree(), 2);
    for i in 0..=20 {
        let u = i as f64 / 20.0;
        let th = -1.0 + 3.0 * u;
        assert!((q.eval(u) - param.point(th)).length() < 1e-14, "u {u}");
    }
}

#[test]
fn quadratic_bspline_is_its_exact_q_chain() {
    let d = vec![v(0., 0.), v(2., 3.), v(5., 3.), v(6., 0.), v(9., -1.)];
    for closed in [false, true] {
        let layer = Layer {
            name: "bs".into(),
            style: Style::default(),
            items: vec![Geometry::QuadBSpline {
                control: d.clone(),
                closed,
            }],
        };
        let (s, _) = export_svg(&[layer], &ExportOptions::default()).expect("export");
        let back = import_svg(&s, &ImportOptions::default())
            .expect("import")
            .document;
        let AnyCurve::Path { path } = &back.curves[0].curve else {
            panic!()
        };
        let n = d.len();
        assert_eq!(path.len(), if closed { n } else { n - 2 });
        for (i, seg) in path.segments().iter().enumerate() {
            let p = seg.points();
            assert_eq!(p.len(), 3);
            // uniform quadratic B-spline: segment i is (mid(d_i, d_i+1), d_i+1, mid(d_i+1, d_i+2))
            assert_eq!(p[1], d[(i + 1) % n]);
            assert_eq!(p[0], (d[i % n] + d[(i + 1) % n]) * 0.5);
            assert_eq!(p[2], (d[(i + 1) % n] + d[(i + 2) % n]) * 0.5);
        }
        assert_eq!(path.is_closed(), closed);
    }
}

#[path = "common/distance.rs"]
mod distance;

/// The two-sided distance between two curves (the tests' own foot-point distance), with `per`
/// samples per unit of each curve's parameter (at least 2000 each).
fn true_distance(a: &dyn ParamCurve, b: &dyn ParamCurve, per: usize) -> f64 {
    let n = |c: &dyn ParamCurve| {
        let (u0, u1) = c.domain();
        ((u1 - u0) * per as f64).ceil().max(2000.0) as usize
    };
    distance::two_sided_distance(
        &|u| a.jet2(u),
        a.domain(),
        n(a),
        &|u| b.jet2(u),
        b.domain(),
        n(b),
    )
}

fn sample(c: &dyn ParamCurve, n: usize) -> Vec<DVec2> {
    let (a, b) = c.domain();
    (0..=n)
        .map(|i| c.eval(a + (b - a) * i as f64 / n as f64))
        .collect()
}

#[test]
fn high_degree_bezier_becomes_cubics_within_tolerance() {
    let b = Bezier::new(vec![
        v(0., 0.),
        v(1., 4.),
        v(3., -2.),
        v(5., 5.),
        v(7., -1.),
        v(9., 2.),
        v(10., 0.),
    ])
    .expect("b");
    let (lo, hi) = b.bounding_box();
    let size = (hi - lo).length();
    let b_samples = distance::jet_samples(&|u| b.jet2(u), (0.0, 1.0), 4000);
    for tol in [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8] {
        let doc = Document {
            curves: vec![CurveItem {
                name: "b".into(),
                visible: true,
                nodes: Vec::new(),
                curve: b.clone().into(),
            }],
            ..Document::default()
        };
        let opts = ExportOptions {
            tolerance: tol,
            ..ExportOptions::default()
        };
        let (s, st) = export_svg(&[document_layer(&doc, Style::default())], &opts).expect("export");
        assert_eq!(st.high_degree, 1);
        assert!(s.contains("1 Bézier curve(s) of degree > 3"), "{s}");
        assert!(s.contains(&format!("{} cubic(s)", st.approx_cubics)));
        let eps = tol * size;
        assert!((st.epsilon - eps).abs() < 1e-12 * eps);
        let back = import_svg(&s, &ImportOptions::default())
            .expect("import")
            .document;
        let c = &back.curves[0].curve;
        // The true two-sided distance (foot points on both curves), held to the tolerance.
        let d = true_distance(&b, c, 64);
        println!(
            "tol {tol:e}: {} cubics, distance {d:e} (ε {eps:e})",
            st.approx_cubics
        );
        assert!(d <= eps, "tol {tol}: distance {d:e} > ε = {eps:e}");
        // The Hermite pieces interpolate the curve: every joint lies on it (to the rounding of
        // the shortest round-trip decimals).
        let AnyCurve::Path { path } = c else { panic!() };
        assert_eq!(path.len(), st.approx_cubics);
        for (k, seg) in path.segments().iter().enumerate() {
            for q in [seg.points()[0], seg.points()[3]] {
                let off = distance::foot_distance(&|u| b.jet2(u), &b_samples, q);
                assert!(
                    off <= 1e-12 * size,
                    "tol {tol}: joint of cubic {k} {off:e} off"
                );
            }
        }
    }
}

#[test]
fn formula_and_hyperbola_are_approximated_and_said_so() {
    let f = FormulaCurve::parse("cos(t); sin(t)", "0, 2*pi").expect("formula");
    let hyp = ConicParam::Hyperbola {
        centre: v(0., 0.),
        u: v(1., 0.),
        v: v(0., 1.),
    };
    let layers = [
        Layer {
            name: "f".into(),
            style: Style::default(),
            items: vec![Geometry::Curve(f.into())],
        },
        Layer {
            name: "h".into(),
            style: Style::default(),
            items: vec![Geometry::ConicArc {
                param: hyp,
                theta0: -1.5,
                theta1: 1.5,
            }],
        },
    ];
    let opts = ExportOptions {
        tolerance: 1e-6,
        ..ExportOptions::default()
    };
    let (s, st) = export_svg(&layers, &opts).expect("export");
    assert_eq!((st.formulas, st.hyperbolic), (1, 1));
    assert!(s.contains("1 formula curve(s), 1 hyperbolic arc(s)"), "{s}");
    let back = import_svg(&s, &ImportOptions::default())
        .expect("import")
        .document;
    let eps = st.epsilon;
    // circle: |p| = 1 within eps
    for p in sample(&back.curves[0].curve, 2000) {
        assert!((p.length() - 1.0).abs() <= eps * 1.0001, "{p}");
    }
    // hyperbola x² − y² = 1: distance ≈ |x² − y² − 1| / |∇| with |∇| = 2|p|
    for p in sample(&back.curves[1].curve, 2000) {
        let g = (p.x * p.x - p.y * p.y - 1.0).abs() / (2.0 * p.length());
        assert!(g <= eps * 1.01, "{p}: {g}");
    }
}

#[test]
fn layers_keep_their_style_and_segments() {
    let layer = Layer {
        name: "comb teeth".into(),
        style: Style {
            stroke: Colour {
                rgb: [255, 0, 16],
                alpha: 0.5,
            },
            width_px: 2.0,
            fill: None,
        },
        items: vec![Geometry::Segments(vec![
            [v(0., 0.), v(0., 1.)],
            [v(1., 0.), v(1., 2.)],
        ])],
    };
    let opts = ExportOptions {
        width_px: 100.0,
        margin: 0.0,
        ..ExportOptions::default()
    };
    let (s, st) = export_svg(&[layer], &opts).expect("export");
    assert!(
        s.contains("stroke=\"#ff0010\"") && s.contains("stroke-opacity=\"0.5\""),
        "{s}"
    );
    // viewBox 1 wide, 100 px: 2 px = 0.02 user units
    assert_eq!(st.view_box[2], 1.0);
    assert!(s.contains("stroke-width=\"0.02\""), "{s}");
    assert!(s.contains("d=\"M0,0 L0,-1 M1,0 L1,-2\""), "{s}");
    assert!(s.contains("id=\"comb_teeth\""));
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let empty = Layer {
        name: "e".into(),
        style: Style::default(),
        items: vec![],
    };
    assert_eq!(
        export_svg(&[empty], &ExportOptions::default()).err(),
        Some(ExportError::Empty)
    );
    let p = Path::polyline(&[v(0., 0.), v(1., 1.)], false).expect("p");
    let doc = path_doc(p);
    let bad_w = Style {
        width_px: f64::NAN,
        ..Style::default()
    };
    let e = export_svg(&[document_layer(&doc, bad_w)], &ExportOptions::default()).err();
    assert!(
        matches!(
            &e,
            Some(ExportError::Invalid(InvalidExport::StrokeWidth { layer, width }))
                if layer == "curves" && width.is_nan()
        ),
        "{e:?}"
    );
    let bad_tol = ExportOptions {
        tolerance: 0.0,
        ..ExportOptions::default()
    };
    assert_eq!(
        export_svg(&[document_layer(&doc, Style::default())], &bad_tol).err(),
        Some(ExportError::Invalid(InvalidExport::Option {
            name: "tolerance",
            allowed: "a positive number",
            value: 0.0
        }))
    );
    let short = Layer {
        name: "s".into(),
        style: Style::default(),
        items: vec![Geometry::QuadBSpline {
            control: vec![v(0., 0.), v(1., 1.)],
            closed: false,
        }],
    };
    assert_eq!(
        export_svg(&[short], &ExportOptions::default()).err(),
        Some(ExportError::Invalid(InvalidExport::TooFew {
            what: "a quadratic B-spline",
            items: "control points",
            needed: 3,
            got: 2
        }))
    );
    let dot = Layer {
        name: "d".into(),
        style: Style::default(),
        items: vec![Geometry::Polyline {
            points: vec![v(0., 0.)],
            closed: false,
        }],
    };
    assert_eq!(
        export_svg(&[dot], &ExportOptions::default()).err(),
        Some(ExportError::Invalid(InvalidExport::TooFew {
            what: "a polyline",
            items: "points",
            needed: 2,
            got: 1
        }))
    );
    let flat_box = ExportOptions {
        view_box: Some([0.0, 0.0, 10.0, 0.0]),
        ..ExportOptions::default()
    };
    assert_eq!(
        export_svg(&[document_layer(&doc, Style::default())], &flat_box).err(),
        Some(ExportError::Invalid(InvalidExport::ViewBox([
            0.0, 0.0, 10.0, 0.0
        ])))
    );
}

#[test]
fn hidden_curves_are_not_exported() {
    let a = Path::polyline(&[v(0., 0.), v(1., 1.)], false).expect("p");
    let b = Path::polyline(&[v(5., 5.), v(6., 6.)], false).expect("p");
    let doc = Document {
        curves: vec![
            CurveItem {
                name: "a".into(),
                visible: true,
                nodes: Vec::new(),
                curve: a.into(),
            },
            CurveItem {
                name: "b".into(),
                visible: false,
                nodes: Vec::new(),
                curve: b.into(),
            },
        ],
        ..Document::default()
    };
    let (_, st) = export_svg(
        &[document_layer(&doc, Style::default())],
        &ExportOptions::default(),
    )
    .expect("e");
    assert_eq!(st.paths, 1);
}

// ----------------------------------------------------------------------------------------------
// The documented cross-renderer check (docs/export-check.md): run by hand, needs Chromium.
// ----------------------------------------------------------------------------------------------

fn check_dir() -> PathBuf {
    std::env::var_os("CONICA_EXPORT_CHECK_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("export-check"))
}

/// Step 1: export every real file (600 px wide, 1 px black stroke) with an HTML page for each.
#[test]
#[ignore = "writes files for the manual Chromium/Inkscape check (docs/export-check.md)"]
fn write_export_check_files() {
    let dir = check_dir();
    std::fs::create_dir_all(&dir).expect("mkdir");
    for f in data_files() {
        let text = std::fs::read_to_string(&f).expect("read");
        let doc = import_svg(&text, &ImportOptions::default())
            .expect("import")
            .document;
        let opts = ExportOptions {
            width_px: 600.0,
            ..ExportOptions::default()
        };
        let svg = export_doc(&doc, &opts);
        let stem = f.file_stem().expect("stem").to_string_lossy().into_owned();
        std::fs::write(dir.join(format!("{stem}.svg")), &svg).expect("write");
        let html = format!(
            "<!doctype html><html><body style=\"margin:0;background:#fff\"><img src=\"{stem}.svg\" style=\"display:block\"></body></html>\n"
        );
        std::fs::write(dir.join(format!("{stem}.html")), html).expect("write");
    }
}

/// Step 3: compare each `NAME.chromium.png` (Chromium's headless screenshot) with resvg's
/// render of `NAME.svg`; prints the mean absolute difference and fails above 1%.
#[test]
#[ignore = "needs the Chromium screenshots of docs/export-check.md"]
fn compare_with_chromium_screenshots() {
    // CONICA_EXPORT_CHECK_RENDERER=inkscape compares `NAME.inkscape.png` instead.
    let renderer =
        std::env::var("CONICA_EXPORT_CHECK_RENDERER").unwrap_or_else(|_| "chromium".into());
    let dir = check_dir();
    let mut n = 0;
    for e in std::fs::read_dir(&dir).expect("dir").flatten() {
        let p = e.path();
        let name = p.file_name().expect("n").to_string_lossy().into_owned();
        let Some(stem) = name.strip_suffix(&format!(".{renderer}.png")) else {
            continue;
        };
        let shot = resvg::tiny_skia::Pixmap::load_png(&p).expect("png");
        let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).expect("svg");
        let tree =
            resvg::usvg::Tree::from_str(&svg, &resvg::usvg::Options::default()).expect("usvg");
        let (w, h) = (
            tree.size().width().ceil() as u32,
            tree.size().height().ceil() as u32,
        );
        let mut pm = resvg::tiny_skia::Pixmap::new(w, h).expect("pixmap");
        pm.fill(resvg::tiny_skia::Color::WHITE);
        resvg::render(
            &tree,
            resvg::tiny_skia::Transform::identity(),
            &mut pm.as_mut(),
        );
        let (cw, ch) = (w.min(shot.width()), h.min(shot.height()));
        let mut sum = 0.0;
        let mut inked = 0usize;
        for y in 0..ch {
            for x in 0..cw {
                let a = pm.pixel(x, y).expect("px");
                let b = shot.pixel(x, y).expect("px");
                // grey level of the (opaque) pixels
                let ga = f64::from(a.red()) + f64::from(a.green()) + f64::from(a.blue());
                let gb = f64::from(b.red()) + f64::from(b.green()) + f64::from(b.blue());
                sum += (ga - gb).abs() / (3.0 * 255.0);
                if ga < 3.0 * 250.0 || gb < 3.0 * 250.0 {
                    inked += 1;
                }
            }
        }
        let mean = sum / f64::from(cw * ch);
        // The same after a 3×3 box blur of both: anti-aliasing of 1 px lines differs between
        // the rasterisers (coverage of a line on a pixel edge), geometry does not.
        let grey = |pm: &resvg::tiny_skia::Pixmap, x: u32, y: u32| -> f64 {
            let c = pm.pixel(x, y).expect("px");
            (f64::from(c.red()) + f64::from(c.green()) + f64::from(c.blue())) / (3.0 * 255.0)
        };
        let blur = |pm: &resvg::tiny_skia::Pixmap, x: u32, y: u32| -> f64 {
            let mut t = 0.0;
            for dy in 0..3 {
                for dx in 0..3 {
                    t += grey(pm, x + dx - 1, y + dy - 1);
                }
            }
            t / 9.0
        };
        let mut bsum = 0.0;
        for y in 1..ch - 1 {
            for x in 1..cw - 1 {
                bsum += (blur(&pm, x, y) - blur(&shot, x, y)).abs();
            }
        }
        let bmean = bsum / f64::from((cw - 2) * (ch - 2));
        println!(
            "{stem}: resvg {w}x{h}, {renderer} {}x{}: mean |diff| {:.4}% (over {inked} inked pixels {:.2}%), after 3x3 blur {:.4}%",
            shot.width(),
            shot.height(),
            mean * 100.0,
            sum / inked.max(1) as f64 * 100.0,
            bmean * 100.0
        );
        assert!(bmean < 0.01, "{stem}: {bmean}");
        n += 1;
    }
    assert!(n > 0, "no screenshots in {}", dir.display());
}

/// The document's conic curve kind (an optimal conic spline kept as a curve): half an ellipse
/// (one arc with parallel end tangents) and a parabolic arc export as exact `A` and `Q`, and
/// import back onto the same ellipse; the curve survives a project file unchanged.
#[test]
fn conic_curve_kind_exports_exactly_and_round_trips() {
    use conica::geom::conic_arc::{ConicArc, EndFrame};
    use conica::geom::conic_path::{ConicPath, ConicPiece};
    // Upper half of the ellipse x²/9 + y²/4 = 1, from (3, 0) to (−3, 0).
    let f = EndFrame::new(v(3.0, 0.0), v(0.0, 1.0), v(-3.0, 0.0), v(0.0, -1.0)).expect("frame");
    let mu = f.mu_through(v(0.0, 2.0)).expect("mu");
    let half = ConicArc::from_frame(&f, mu).expect("arc");
    let para = ConicArc::parabolic(v(-3.0, 0.0), v(0.0, -1.0), v(-1.0, -3.0), v(1.0, 0.0))
        .expect("parabola");
    let conic = ConicPath::new(vec![
        ConicPiece::Arc { arc: half },
        ConicPiece::Arc { arc: para },
    ])
    .expect("path");
    let doc = Document {
        curves: vec![CurveItem {
            name: "c".into(),
            visible: true,
            nodes: Vec::new(),
            curve: conic.clone().into(),
        }],
        ..Document::default()
    };
    let s = export_doc(&doc, &ExportOptions::default());
    let d = s
        .split(" d=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .expect("d");
    assert!(d.contains('A') && d.contains('Q'), "{d}");
    assert!(!d.contains('C'), "{d}");
    let opts = ImportOptions {
        arc_tolerance: 1e-9,
        ..ImportOptions::default()
    };
    let back = import_svg(&s, &opts).expect("import");
    let c = &back.document.curves[0].curve;
    let (a, b) = c.domain();
    let mut on_ellipse = 0;
    for i in 0..=2000 {
        let p = c.eval(a + (b - a) * i as f64 / 2000.0);
        if p.y > 1e-9 {
            let q = p.x * p.x / 9.0 + p.y * p.y / 4.0;
            assert!((q - 1.0).abs() < 1e-7, "{p}: {q}");
            on_ellipse += 1;
        }
    }
    assert!(on_ellipse > 500);
    // Project file round trip: the same pieces.
    let json = serde_json::to_string(&doc.curves[0].curve).expect("json");
    let again: AnyCurve = serde_json::from_str(&json).expect("parse");
    assert_eq!(again, doc.curves[0].curve);
}

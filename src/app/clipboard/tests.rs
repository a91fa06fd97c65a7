//! Tests of the clipboard model (issue 17, test 4 at the model level): the text parses with
//! `svgtypes` (a parser independent of ours) to the same geometry within 1e-9, pastes give
//! identical curves offset by the stated rule, `<path>` elements and whole documents paste,
//! junk text gives clear errors.

use glam::DVec2;

use super::*;
use crate::geom::bspline::QuadraticBSpline;
use crate::geom::formula::FormulaCurve;
use crate::geom::path::Path;
use crate::geom::{Bezier, ParamCurve};

fn pt(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

fn item(name: &str, curve: AnyCurve) -> CurveItem {
    CurveItem::new(name, curve)
}

/// An open path of a line, a quadratic and a cubic with awkward numbers, and a closed one.
fn paths() -> Vec<Path> {
    let open = Path::from_beziers(
        vec![
            Bezier::new(vec![pt(0.1, -0.2), pt(1.0 / 3.0, 2.0 / 7.0)]).expect("l"),
            Bezier::new(vec![
                pt(1.0 / 3.0, 2.0 / 7.0),
                pt(1e-7, 12345.678),
                pt(-3.5, 1e6),
            ])
            .expect("q"),
            Bezier::new(vec![
                pt(-3.5, 1e6),
                pt(std::f64::consts::PI, -std::f64::consts::E),
                pt(0.0, -0.0),
                pt(7.25, 1e-12),
            ])
            .expect("c"),
        ],
        false,
    )
    .expect("open");
    let closed = Path::from_beziers(
        vec![
            Bezier::new(vec![pt(0.0, 0.0), pt(2.0, 1.0), pt(4.0, 0.0)]).expect("q"),
            Bezier::new(vec![pt(4.0, 0.0), pt(4.0, 3.0)]).expect("l"),
            Bezier::new(vec![pt(4.0, 3.0), pt(2.0, 5.0), pt(1.0, 4.0), pt(0.0, 0.0)]).expect("c"),
        ],
        true,
    )
    .expect("closed");
    let square = Path::polyline(
        &[pt(0.0, 0.0), pt(1.0, 0.0), pt(1.0, 1.0), pt(0.0, 1.0)],
        true,
    )
    .expect("square");
    vec![open, closed, square]
}

/// Subpaths of path data by svgtypes, in document coordinates (y negated back): each a list of
/// segments as control point lists, and whether it was closed.
fn svgtypes_subpaths(text: &str) -> Vec<(Vec<Vec<DVec2>>, bool)> {
    use svgtypes::SimplePathSegment as S;
    let mut out: Vec<(Vec<Vec<DVec2>>, bool)> = Vec::new();
    let mut cur = DVec2::ZERO;
    let mut start = DVec2::ZERO;
    let doc = |x: f64, y: f64| pt(x, -y);
    for seg in svgtypes::SimplifyingPathParser::from(text) {
        match seg.expect("svgtypes parses the clipboard text") {
            S::MoveTo { x, y } => {
                cur = doc(x, y);
                start = cur;
                out.push((Vec::new(), false));
            }
            S::LineTo { x, y } => {
                let p = doc(x, y);
                out.last_mut().expect("subpath").0.push(vec![cur, p]);
                cur = p;
            }
            S::Quadratic { x1, y1, x, y } => {
                let p = doc(x, y);
                out.last_mut()
                    .expect("subpath")
                    .0
                    .push(vec![cur, doc(x1, y1), p]);
                cur = p;
            }
            S::CurveTo {
                x1,
                y1,
                x2,
                y2,
                x,
                y,
            } => {
                let p = doc(x, y);
                let seg = vec![cur, doc(x1, y1), doc(x2, y2), p];
                out.last_mut().expect("subpath").0.push(seg);
                cur = p;
            }
            S::ClosePath => {
                let sub = out.last_mut().expect("subpath");
                if cur != start {
                    sub.0.push(vec![cur, start]);
                }
                sub.1 = true;
                cur = start;
            }
        }
    }
    out
}

fn assert_same_segments(got: &[Vec<DVec2>], want: &Path, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: segment count");
    for (g, w) in got.iter().zip(want.segments()) {
        assert_eq!(g.len(), w.points().len(), "{what}: degree");
        for (a, b) in g.iter().zip(w.points()) {
            assert!(
                (*a - *b).length() <= 1e-9 * (1.0 + b.length()),
                "{what}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn the_clipboard_text_parses_with_svgtypes_to_the_same_geometry() {
    let ps = paths();
    let curves: Vec<AnyCurve> = ps.iter().cloned().map(Into::into).collect();
    let text = copy_text(&curves).expect("copy");
    let subs = svgtypes_subpaths(&text);
    assert_eq!(subs.len(), ps.len());
    for (i, ((segs, closed), p)) in subs.iter().zip(&ps).enumerate() {
        assert_eq!(*closed, p.is_closed(), "path {i}");
        assert_same_segments(segs, p, &format!("path {i}"));
    }
    // Shortest round-trip numbers: even bit for bit here.
    let (segs, _) = &subs[0];
    assert_eq!(segs[1][1], pt(1e-7, 12345.678));
    assert_eq!(segs[0][1], pt(1.0 / 3.0, 2.0 / 7.0));
}

#[test]
fn every_kind_copies_as_path_data_near_its_curve() {
    // Béziers of degree ≤ 3 and B-splines are exact; formula curves are cubics within the
    // clipboard tolerance of their size.
    let cubic =
        Bezier::new(vec![pt(0.0, 0.0), pt(1.0, 2.0), pt(3.0, 2.0), pt(4.0, 0.0)]).expect("cubic");
    let bs = QuadraticBSpline::new(vec![pt(0.0, 0.0), pt(1.0, 2.0), pt(3.0, 3.0), pt(5.0, 1.0)])
        .expect("bspline");
    let f = FormulaCurve::parse("3*cos(t); 2*sin(t)", "0, 3").expect("formula");
    let curves: Vec<AnyCurve> = vec![cubic.clone().into(), bs.clone().into(), f.clone().into()];
    let text = copy_text(&curves).expect("copy");
    let subs = svgtypes_subpaths(&text);
    assert_eq!(subs.len(), 3);
    let one = Path::from_beziers(vec![cubic], false).expect("p");
    assert_same_segments(&subs[0].0, &one, "cubic");
    let chain = Path::from_beziers(bs.to_quadratic_beziers().expect("q"), false).expect("p");
    assert_same_segments(&subs[1].0, &chain, "bspline");
    // The formula's cubics stay within 1e-6 of the copied curves' size (a few units) of it.
    let segs: Vec<Bezier> = subs[2]
        .0
        .iter()
        .map(|s| Bezier::new(s.clone()).expect("seg"))
        .collect();
    let approx = Path::from_beziers(segs, false).expect("approx");
    let d = crate::geom::stroke::hausdorff_distance(&approx, &f, 4096);
    assert!(d < 1e-5, "{d}");
}

#[test]
fn copy_then_paste_gives_identical_curves_offset_by_the_rule() {
    let items: Vec<CurveItem> = paths()
        .into_iter()
        .enumerate()
        .map(|(i, p)| item(&format!("c{i}"), p.into()))
        .chain([item(
            "f",
            FormulaCurve::parse("t; t^2", "-1, 1").expect("f").into(),
        )])
        .collect();
    let mut cb = Clipboard::default();
    let text = cb.copy(&items).expect("copy");
    let zoom = 40.0;
    for n in 1..=3 {
        let pasted = cb.paste(&text, zoom).expect("paste");
        let step = PASTE_STEP_PX / zoom * n as f64;
        assert_eq!(pasted.offset, pt(step, -step));
        assert!(pasted.notes.is_empty());
        assert_eq!(pasted.items.len(), items.len());
        for (a, b) in items.iter().zip(&pasted.items) {
            assert_eq!(a.curve.kind_name(), b.curve.kind_name(), "exact kind kept");
            assert_eq!(a.name, b.name);
            let (t0, t1) = a.curve.domain();
            assert_eq!(b.curve.domain(), (t0, t1));
            for k in 0..=16 {
                let t = t0 + (t1 - t0) * k as f64 / 16.0;
                let moved = a.curve.eval(t) + pasted.offset;
                assert!((b.curve.eval(t) - moved).length() <= 1e-12 * (1.0 + moved.length()));
            }
        }
    }
    // Duplicate: one step, the clipboard untouched.
    let d = duplicate(&items, zoom).expect("dup");
    assert_eq!(
        d[0].curve.control_points()[0],
        items[0].curve.control_points()[0] + pt(0.25, -0.25)
    );
}

#[test]
fn text_from_elsewhere_pastes_in_place_first_then_steps() {
    let mut cb = Clipboard::default();
    let text = "M 10,20 C 30,20 40,40 40,60";
    let first = cb.paste(text, 10.0).expect("paste");
    assert_eq!(first.offset, DVec2::ZERO);
    assert_eq!(first.items.len(), 1);
    let pts = first.items[0].curve.control_points();
    assert_eq!(
        pts,
        vec![
            pt(10.0, -20.0),
            pt(30.0, -20.0),
            pt(40.0, -40.0),
            pt(40.0, -60.0)
        ]
    );
    let second = cb.paste(text, 10.0).expect("again");
    assert_eq!(second.offset, pt(1.0, -1.0));
    // After a copy of other curves, that text no longer matches and is parsed again.
    let other = [item("x", paths().remove(2).into())];
    let copied = cb.copy(&other).expect("copy");
    assert_ne!(copied, text);
    assert_eq!(cb.paste(text, 10.0).expect("paste").offset, DVec2::ZERO);
}

#[test]
fn a_path_element_and_a_whole_document_paste_their_curves() {
    let element = r#"<path style="fill:none;stroke:#000000" d="m 0,0 h 10 v 10 z" id="path1" inkscape:label="box"/>"#;
    let (items, notes) = parse_text(element).expect("element");
    assert!(notes.is_empty(), "{notes:?}");
    assert_eq!(items.len(), 1);
    let AnyCurve::Path { path } = &items[0].curve else {
        panic!("a path")
    };
    assert!(path.is_closed());
    assert_eq!(
        items[0].curve.control_points(),
        vec![pt(0.0, 0.0), pt(10.0, 0.0), pt(10.0, -10.0), pt(0.0, 0.0)]
    );
    // Several elements, one inside a transformed group.
    let two = r#"<path d="M0 0 L1 1"/><g transform="translate(5 0)"><path d="M0 0 Q1 1 2 0"/></g>"#;
    let (items, _) = parse_text(two).expect("two");
    assert_eq!(items.len(), 2);
    assert_eq!(
        items[1].curve.control_points(),
        vec![pt(5.0, 0.0), pt(6.0, -1.0), pt(7.0, 0.0)]
    );
    let doc = r#"<?xml version="1.0"?>
<!-- from Inkscape -->
<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">
  <circle cx="50" cy="50" r="20"/>
  <text x="0" y="10">hello</text>
</svg>"#;
    let (items, notes) = parse_text(doc).expect("document");
    assert_eq!(items.len(), 1);
    assert!(notes.iter().any(|n| n.contains("text")), "{notes:?}");
    // The circle's cubics lie within the import's arc tolerance of radius 20 about (50, −50).
    let c = &items[0].curve;
    let (a, b) = c.domain();
    for k in 0..=64 {
        let p = c.eval(a + (b - a) * k as f64 / 64.0);
        assert!(((p - pt(50.0, -50.0)).length() - 20.0).abs() < 1e-3);
    }
    // What we copy pastes back through the same reader to the same control points.
    let ps = paths();
    let curves: Vec<AnyCurve> = ps.iter().cloned().map(Into::into).collect();
    let (items, _) = parse_text(&copy_text(&curves).expect("copy")).expect("round trip");
    assert_eq!(items.len(), ps.len());
    for (it, p) in items.iter().zip(&ps) {
        assert_eq!(
            it.curve.control_points(),
            AnyCurve::from(p.clone()).control_points()
        );
    }
}

#[test]
fn junk_text_gives_clear_errors_and_partial_path_data_says_where_it_stopped() {
    assert!(matches!(parse_text(""), Err(ClipboardError::Empty)));
    assert!(matches!(parse_text("  \n\t "), Err(ClipboardError::Empty)));
    match parse_text("hello world") {
        Err(e @ ClipboardError::NotPathData(_)) => {
            let msg = e.to_string();
            assert!(msg.contains("not SVG path data"), "{msg}");
            assert!(msg.contains("column 1"), "{msg}");
        }
        other => panic!("{other:?}"),
    }
    // A lone moveto draws nothing.
    assert!(matches!(
        parse_text("M 1 2"),
        Err(ClipboardError::NoCurves(_))
    ));
    assert!(matches!(
        parse_text("<svg><unclosed"),
        Err(ClipboardError::NotSvg(SvgImportError::Xml(_)))
    ));
    assert!(matches!(
        parse_text("<html><body/></html>"),
        Err(ClipboardError::NoCurves(_))
    ));
    assert!(matches!(
        parse_text("<?xml version=\"1.0\"?><html/>"),
        Err(ClipboardError::NotSvg(SvgImportError::NotSvg(_)))
    ));
    assert!(matches!(
        parse_text(r#"<text x="1">only text</text>"#),
        Err(ClipboardError::NoCurves(_))
    ));
    // Path data that breaks part way keeps its first subpath and says so.
    let (items, notes) = parse_text("M0,0 L1,1 L2,0 M5,5 L6,x").expect("partial");
    assert!(!items.is_empty());
    assert!(!notes.is_empty(), "the error is reported");
    // Quotes and ampersands in path-like text cannot break out of the attribute.
    assert!(parse_text("M0,0 L1,1\" onload=\"x").is_ok_and(|(i, n)| i.len() == 1 && !n.is_empty()));
    let big = "M0,0 L1,1 ".repeat(MAX_CLIPBOARD_BYTES / 10 + 1);
    assert!(matches!(parse_text(&big), Err(ClipboardError::TooLarge(_))));
    // Copy of nothing, and a zoom that is no number.
    assert!(matches!(copy_text(&[]), Err(ClipboardError::NothingToCopy)));
    assert!(matches!(
        paste_offset(1, 0.0),
        Err(ClipboardError::Offset(_))
    ));
    assert!(matches!(
        paste_offset(1, f64::NAN),
        Err(ClipboardError::Offset(_))
    ));
}

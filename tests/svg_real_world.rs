//! SVG import of files as the world writes them (issue 14, items 1–10): each found failure as its
//! own test, with the expected result computed here from the SVG specification (and what
//! browsers draw), never from the importer.

use conica::app::svg_export::{ExportOptions, Style, document_layer, export_svg};
use conica::app::svg_import::{ImportOptions, SvgImport, import_svg};
use conica::geom::AnyCurve;
use conica::geom::path::Path;
use glam::DVec2;

const NS: &str = r#"xmlns="http://www.w3.org/2000/svg""#;

fn opts() -> ImportOptions {
    ImportOptions {
        flip_y: false,
        ..ImportOptions::default()
    }
}

fn import(svg: &str) -> SvgImport {
    import_svg(svg, &opts()).unwrap_or_else(|e| panic!("{e}\n{svg}"))
}

fn paths(imp: &SvgImport) -> Vec<&Path> {
    imp.document
        .curves
        .iter()
        .map(|c| match &c.curve {
            AnyCurve::Path { path } => path,
            other => panic!("not a path: {other:?}"),
        })
        .collect()
}

/// The report entries (skipped) of the element with this id.
fn reasons(imp: &SvgImport, id: &str) -> Vec<String> {
    imp.report
        .skipped
        .iter()
        .filter(|s| s.id.as_deref() == Some(id))
        .map(|s| s.reason.clone())
        .collect()
}

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

fn close(a: DVec2, b: DVec2, tol: f64) -> bool {
    (a - b).length() <= tol
}

// ----------------------------------------------------------------------------------------------
// 1. Depth: no input's nesting can overflow the stack.
// ----------------------------------------------------------------------------------------------

/// `depth` nested `<g transform="scale(1.0001)">` around one line from (1, 0) to (2, 0).
fn nested(depth: usize) -> String {
    let mut s = format!("<svg {NS}>");
    for _ in 0..depth {
        s.push_str(r#"<g transform="scale(1.0001)">"#);
    }
    s.push_str(r#"<path d="M1 0 L2 0"/>"#);
    for _ in 0..depth {
        s.push_str("</g>");
    }
    s.push_str("</svg>");
    s
}

#[test]
fn deep_nesting_imports_without_overflowing_the_stack() {
    // The issue's file: 20 000 levels (660 KB) aborted with a stack overflow; 100 000 must import
    // too. Run on a thread with a small stack (256 KiB) so that any recursion that follows the
    // input's depth fails here whatever the platform's default stack.
    for depth in [20_000usize, 100_000] {
        let svg = nested(depth);
        let imp = std::thread::Builder::new()
            .stack_size(256 * 1024)
            .spawn(move || import(&svg))
            .expect("thread")
            .join()
            .expect("the import must not overflow its stack");
        let p = paths(&imp);
        assert_eq!(p.len(), 1, "depth {depth}");
        // The composed scale: 1.0001^depth (each level rounds once: relative error ≤ depth·ε).
        let k = 1.0001f64.powf(depth as f64);
        let tol = 1e-16 * depth as f64 * 4.0 * k;
        assert!(close(p[0].start(), v(k, 0.0), tol), "{}", p[0].start());
        assert!(
            close(p[0].end(), v(2.0 * k, 0.0), 2.0 * tol),
            "{}",
            p[0].end()
        );
    }
}

#[test]
fn a_long_chain_of_use_references_imports() {
    // use#1 → g#1 → use#2 → g#2 … → a path: 50 000 levels of references, none recursive, each
    // translating by (1, 0); the path is drawn once, 50 000 to the right. (Each level's
    // recursion check is a range query, and the curve's name shows 6 of the 50 000 labels.)
    let n = 50_000;
    let mut s = format!("<svg {NS}><use href=\"#g1\"/><defs>");
    for k in 1..n {
        s.push_str(&format!(
            "<g id=\"g{k}\"><use href=\"#g{}\" x=\"1\"/></g>",
            k + 1
        ));
    }
    s.push_str(&format!(
        "<g id=\"g{n}\"><path d=\"M0 0 L0 1\" transform=\"translate(1 0)\"/></g></defs></svg>"
    ));
    let imp = std::thread::Builder::new()
        .stack_size(256 * 1024)
        .spawn(move || import(&s))
        .expect("thread")
        .join()
        .expect("no stack overflow");
    let p = paths(&imp);
    assert_eq!(p.len(), 1, "{}", imp.report);
    assert_eq!(p[0].start(), v(n as f64, 0.0));
    let name = &imp.document.curves[0].name;
    assert!(name.len() < 100, "{name}");
    assert!(name.contains(&format!("…({})…", n - 6)), "{name}");
}

#[test]
fn exponential_use_expansion_stops_at_a_stated_limit() {
    // g0 holds a path; g(k) holds two uses of g(k−1): drawing g40 would draw 2^40 paths. The
    // import stops at the stated limit, quickly, and says so.
    let mut s = format!("<svg {NS}><defs><g id=\"g0\"><path d=\"M0 0 L1 1\"/></g>");
    for k in 1..=40 {
        s.push_str(&format!(
            "<g id=\"g{k}\"><use href=\"#g{0}\"/><use href=\"#g{0}\" x=\"1\"/></g>",
            k - 1
        ));
    }
    s.push_str("</defs><use id=\"bomb\" href=\"#g40\"/></svg>");
    let t = std::time::Instant::now();
    let imp = import(&s);
    let secs = t.elapsed().as_secs_f64();
    assert!(
        imp.report
            .skipped
            .iter()
            .any(|s| s.reason.contains("instanced through <use>")),
        "{}",
        imp.report
    );
    let limit = conica::app::svg_import::MAX_USE_INSTANCES;
    assert!(imp.document.curves.len() <= limit);
    assert!(imp.document.curves.len() >= limit / 8);
    // (a debug build: the release import is far quicker)
    assert!(secs < 30.0, "{secs} s");
}

// ----------------------------------------------------------------------------------------------
// 2. Conditional processing: requiredExtensions, systemLanguage, switch.
// ----------------------------------------------------------------------------------------------

/// The structure Adobe Illustrator writes: entities in the DTD, a `<switch>` whose first child is
/// a `foreignObject` requiring Illustrator's own extension (its private data inside), and the
/// drawing in the `<g>` after it.
const ILLUSTRATOR: &str = r##"<?xml version="1.0" encoding="utf-8"?>
<!-- Generator: Adobe Illustrator 16.0.0, SVG Export Plug-In . SVG Version: 6.00 Build 0)  -->
<!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" "http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd" [
	<!ENTITY ns_extend "http://ns.adobe.com/Extensibility/1.0/">
	<!ENTITY ns_ai "http://ns.adobe.com/AdobeIllustrator/10.0/">
	<!ENTITY ns_graphs "http://ns.adobe.com/Graphs/1.0/">
	<!ENTITY ns_vars "http://ns.adobe.com/Variables/1.0/">
	<!ENTITY ns_imrep "http://ns.adobe.com/ImageReplacement/1.0/">
	<!ENTITY ns_sfw "http://ns.adobe.com/SaveForWeb/1.0/">
	<!ENTITY ns_custom "http://ns.adobe.com/GenericCustomNamespace/1.0/">
	<!ENTITY ns_adobe_xpath "http://ns.adobe.com/XPath/1.0/">
]>
<svg version="1.1" id="Layer_1" xmlns:x="&ns_extend;" xmlns:i="&ns_ai;" xmlns:graph="&ns_graphs;"
	 xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" x="0px" y="0px"
	 width="100px" height="50px" viewBox="0 0 100 50" enable-background="new 0 0 100 50" xml:space="preserve">
<switch>
	<foreignObject requiredExtensions="&ns_ai;" x="0" y="0" width="1" height="1">
		<i:pgfRef  xlink:href="#adobe_illustrator_pgf">
		</i:pgfRef>
	</foreignObject>
	<g i:extraneous="self">
		<rect id="box" x="10" y="10" fill="#FF0000" width="30" height="20"/>
		<path id="wave" fill="none" stroke="#000000" d="M50,25c5-10,10-10,15,0s10,10,15,0"/>
	</g>
</switch>
<i:pgf  id="adobe_illustrator_pgf">
	<![CDATA[
	eJzt1E1uwjAQBeC9T+ELJPJ4zDyzbrlEd12w6P0X2KZJ1SqAVHXFl0iW/DKZH9vJ9/fvH5/l4/T8
	]]>
</i:pgf>
</svg>"##;

#[test]
fn illustrator_switch_imports_the_drawing() {
    let imp = import(ILLUSTRATOR);
    let p = paths(&imp);
    assert_eq!(p.len(), 2, "{}", imp.report);
    let (lo, hi) = p[0].bounding_box();
    assert_eq!((lo, hi), (v(10.0, 10.0), v(40.0, 30.0)));
    assert_eq!(p[1].start(), v(50.0, 25.0));
    assert_eq!(p[1].end(), v(80.0, 25.0));
    // The foreignObject is reported as not chosen, with the reason.
    let fo = imp
        .report
        .skipped
        .iter()
        .find(|s| s.element == "foreignObject")
        .expect("foreignObject reported");
    assert!(fo.reason.contains("requiredExtensions"), "{}", fo.reason);
}

#[test]
fn switch_chooses_the_first_child_that_passes() {
    let svg = format!(
        r#"<svg {NS} xmlns:i="http://ns.adobe.com/AdobeIllustrator/10.0/">
        <switch>
          <i:pgf id="private"/>
          <desc>a description is never the choice</desc>
          <path id="fr" systemLanguage="fr" d="M0 0 L1 0"/>
          <path id="ext" requiredExtensions="http://example.com/unknown" d="M0 0 L2 0"/>
          <path id="en" systemLanguage="de, en-US" d="M0 0 L3 0"/>
          <path id="any" d="M0 0 L4 0"/>
        </switch></svg>"#
    );
    let imp = import(&svg);
    let p = paths(&imp);
    assert_eq!(p.len(), 1, "{}", imp.report);
    assert_eq!(p[0].end(), v(3.0, 0.0));
    assert!(reasons(&imp, "any").iter().any(|r| r.contains("switch")));
    assert!(
        reasons(&imp, "fr")
            .iter()
            .any(|r| r.contains("systemLanguage"))
    );
}

#[test]
fn conditional_attributes_apply_outside_switch_too() {
    let svg = format!(
        r#"<svg {NS}>
        <path id="fr" systemLanguage="fr" d="M0 0 L1 0"/>
        <g id="ext" requiredExtensions="http://ns.adobe.com/AdobeIllustrator/10.0/"><path d="M0 0 L2 0"/></g>
        <g id="empty" requiredExtensions=""><path d="M0 0 L5 0"/></g>
        <path id="feat" requiredFeatures="http://www.w3.org/TR/SVG11/feature#NoSuchFeature" d="M0 0 L3 0"/>
        <path id="xhtml" requiredExtensions="http://www.w3.org/1999/xhtml" d="M0 0 L4 0"/>
        </svg>"#
    );
    let imp = import(&svg);
    let ends: Vec<DVec2> = paths(&imp).iter().map(|p| p.end()).collect();
    // requiredFeatures is ignored (SVG 2 and browsers); XHTML is an extension browsers support.
    assert_eq!(ends, vec![v(3.0, 0.0), v(4.0, 0.0)], "{}", imp.report);
    for id in ["fr", "ext", "empty"] {
        assert!(!reasons(&imp, id).is_empty(), "{id} not reported");
    }
    assert!(
        imp.report
            .notes
            .iter()
            .any(|n| n.contains("requiredFeatures"))
    );
}

// ----------------------------------------------------------------------------------------------
// 3. A root <svg> without xmlns.
// ----------------------------------------------------------------------------------------------

#[test]
fn root_without_namespace_is_read_as_svg() {
    let svg = r#"<svg width="20" height="10" viewBox="0 0 20 10">
        <g transform="translate(1 1)"><rect width="5" height="4"/></g>
        <circle cx="15" cy="5" r="2"/></svg>"#;
    let imp = import(svg);
    let p = paths(&imp);
    assert_eq!(p.len(), 2, "{}", imp.report);
    assert_eq!(p[0].bounding_box(), (v(1.0, 1.0), v(6.0, 5.0)));
    assert!(
        imp.report.notes.iter().any(|n| n.contains("namespace")),
        "{}",
        imp.report
    );
    // An element in another namespace stays outside SVG; a root that is not <svg> is refused.
    let other =
        r#"<svg xmlns:x="http://example.com/x"><x:path d="M0 0 L1 1"/><path d="M0 0 L2 2"/></svg>"#;
    assert_eq!(import(other).document.curves.len(), 1);
    assert!(import_svg("<html><svg/></html>", &opts()).is_err());
}

// ----------------------------------------------------------------------------------------------
// 4. A rounded rect with a zero radius.
// ----------------------------------------------------------------------------------------------

#[test]
fn zero_radius_rect_has_square_corners() {
    for radii in [r#"rx="5" ry="0""#, r#"rx="0" ry="5""#, r#"rx="0""#] {
        for exact_arcs in [false, true] {
            let svg = format!(
                r#"<svg {NS}><rect id="r" x="10" y="20" width="40" height="30" {radii}/></svg>"#
            );
            let o = ImportOptions {
                exact_arcs,
                ..opts()
            };
            let imp = import_svg(&svg, &o).expect("import");
            assert!(reasons(&imp, "r").is_empty(), "{radii}: {}", imp.report);
            let p = paths(&imp);
            assert_eq!(p.len(), 1, "{radii} exact {exact_arcs}");
            assert!(p[0].is_closed());
            // Square corners: the four corners in order, straight edges.
            let pts: Vec<DVec2> = std::iter::once(p[0].start())
                .chain(
                    p[0].segments()
                        .iter()
                        .map(|s| *s.points().last().expect("point")),
                )
                .collect();
            assert_eq!(
                pts,
                vec![
                    v(10.0, 20.0),
                    v(50.0, 20.0),
                    v(50.0, 50.0),
                    v(10.0, 50.0),
                    v(10.0, 20.0)
                ],
                "{radii}"
            );
            assert!(p[0].segments().iter().all(|s| s.points().len() == 2));
        }
    }
}

// ----------------------------------------------------------------------------------------------
// 5. em and ex against the computed font size.
// ----------------------------------------------------------------------------------------------

#[test]
fn em_and_ex_use_the_computed_font_size() {
    let svg = format!(
        r#"<svg {NS}>
        <g font-size="20"><rect id="a" width="5em" height="1em"/></g>
        <g style="font-size:10px"><g font-size="150%"><rect width="2em" height="2ex"/></g></g>
        <g font-size="2em"><rect width="1em" height="1em"/></g>
        <rect width="1em" height="1em"/>
        <g font-size="12pt"><rect width="1em" height="1em"/></g>
        <g font-size="x-large"><rect width="1em" height="1em"/></g>
        <rect font-size="8" width="3em" height="1em"/>
        <g font-size="-4"><rect id="neg" width="1em" height="1em"/></g>
        </svg>"#
    );
    let imp = import(&svg);
    let sizes: Vec<DVec2> = paths(&imp)
        .iter()
        .map(|p| {
            let (lo, hi) = p.bounding_box();
            hi - lo
        })
        .collect();
    let expect = [
        v(100.0, 20.0),
        // 150% of 10 = 15: 2em = 30, 2ex = 15 (ex is half the font size)
        v(30.0, 15.0),
        // 2em of the initial 16 px
        v(32.0, 32.0),
        v(16.0, 16.0),
        // 12pt = 16 px
        v(16.0, 16.0),
        // x-large = 3/2 × medium (CSS Fonts 4)
        v(24.0, 24.0),
        // the element's own font-size
        v(24.0, 8.0),
        // a negative font-size is invalid: the parent's (16) applies
        v(16.0, 16.0),
    ];
    assert_eq!(sizes.len(), expect.len(), "{}", imp.report);
    for (got, want) in sizes.iter().zip(expect) {
        assert!(close(*got, want, 1e-12), "{got} != {want}");
    }
}

// ----------------------------------------------------------------------------------------------
// 6. Recursive use draws none of the recursive reference.
// ----------------------------------------------------------------------------------------------

#[test]
fn recursive_use_draws_nothing_of_the_recursion() {
    let cases = [
        // A group containing a use of itself: the group's path once.
        format!(
            r##"<svg {NS}><g id="a"><path d="M0 0 L1 1"/><use id="u" href="#a" x="5"/></g></svg>"##
        ),
        // A use of the root.
        format!(
            r##"<svg {NS} id="root"><path d="M0 0 L1 1"/><use id="u" href="#root" x="5"/></svg>"##
        ),
        // A use of itself.
        format!(r##"<svg {NS}><path d="M0 0 L1 1"/><use id="u" href="#u" x="5"/></svg>"##),
    ];
    for svg in &cases {
        let imp = import(svg);
        let p = paths(&imp);
        assert_eq!(p.len(), 1, "{svg}\n{}", imp.report);
        assert_eq!(p[0].start(), v(0.0, 0.0));
        assert!(
            reasons(&imp, "u").iter().any(|r| r.contains("recursive")),
            "{}",
            imp.report
        );
    }
    // Mutual recursion through two groups: each group's own path once, the references inside
    // draw nothing of a group that is already being drawn.
    let svg = format!(
        r##"<svg {NS}><g id="a"><path d="M0 0 L1 0"/><use href="#b" y="10"/></g>
        <g id="b"><path d="M0 0 L2 0"/><use href="#a" y="20"/></g></svg>"##
    );
    let imp = import(&svg);
    let mut ends: Vec<DVec2> = paths(&imp).iter().map(|p| p.end()).collect();
    ends.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    // a: its path, and through use#b, b's path at y 10 (b's use of a is recursive there);
    // b: its path, and a's path at y 20 (a's use of b is recursive there).
    assert_eq!(
        ends,
        vec![v(1.0, 0.0), v(1.0, 20.0), v(2.0, 0.0), v(2.0, 10.0)],
        "{}",
        imp.report
    );
}

// ----------------------------------------------------------------------------------------------
// 7. Path data errors: drawn up to the last good command, reported where it stopped.
// ----------------------------------------------------------------------------------------------

#[test]
fn bad_arc_flags_stop_the_path_there() {
    for flag in ["-1", "6", "7", "2"] {
        let svg =
            format!(r#"<svg {NS}><path id="p" d="M0 0 L5 0 A10 10 0 {flag} 1 20 0 L30 0"/></svg>"#);
        let imp = import(&svg);
        let p = paths(&imp);
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].len(), 1, "flag {flag}: only the L before the arc");
        assert_eq!(p[0].end(), v(5.0, 0.0));
        let r = reasons(&imp, "p");
        // The flag stands at byte 19 (column 20).
        assert!(
            r.iter()
                .any(|r| r.contains("column 20") && r.contains("flag")),
            "flag {flag}: {r:?}"
        );
    }
    // Also the sweep flag, and flags run together.
    let imp = import(&format!(
        r#"<svg {NS}><path id="p" d="M0 0 a5 5 0 015 5 a5 5 0 0 9 5 5"/></svg>"#
    ));
    assert_eq!(paths(&imp)[0].end(), v(5.0, 5.0));
    assert!(reasons(&imp, "p").iter().any(|r| r.contains("flag")));
}

// ----------------------------------------------------------------------------------------------
// 8. transform in style; an invalid transform attribute.
// ----------------------------------------------------------------------------------------------

#[test]
fn style_transform_applies_and_invalid_attribute_is_ignored() {
    let svg = format!(
        r#"<svg {NS}>
        <path id="s" style="transform:scale(2)" d="M1 1 L2 2"/>
        <path id="q" transform="qwe" d="M1 1 L2 2"/>
        <path id="o" transform="translate(100 0)" style="fill:none; transform: rotate(90deg) translate(10px, 0)" d="M0 0 L1 0"/>
        <path id="bad" transform="translate(100 0)" style="transform: rotate(90)" d="M0 0 L1 0"/>
        <path id="origin" style="transform: rotate(180deg); transform-origin: 10px 20px" d="M10 0 L10 10"/>
        <g style="transform:translateX(1in)"><path d="M0 0 L1 0"/></g>
        </svg>"#
    );
    let imp = import(&svg);
    let p = paths(&imp);
    assert_eq!(p.len(), 6, "{}", imp.report);
    let t = 1e-12;
    assert!(close(p[0].start(), v(2.0, 2.0), t) && close(p[0].end(), v(4.0, 4.0), t));
    // An invalid attribute is as if absent: drawn untransformed, and reported.
    assert_eq!((p[1].start(), p[1].end()), (v(1.0, 1.0), v(2.0, 2.0)));
    assert!(!reasons(&imp, "q").is_empty());
    // The style's transform replaces the attribute: rotate(90°)·translate(10, 0).
    assert!(close(p[2].start(), v(0.0, 10.0), t), "{}", p[2].start());
    assert!(close(p[2].end(), v(0.0, 11.0), t), "{}", p[2].end());
    // An invalid CSS transform (a unitless angle) is dropped: the attribute applies.
    assert!(close(p[3].start(), v(100.0, 0.0), t));
    assert!(!reasons(&imp, "bad").is_empty());
    // A half turn about (10, 20): (10, 0) → (10, 40), (10, 10) → (10, 30).
    assert!(close(p[4].start(), v(10.0, 40.0), t), "{}", p[4].start());
    assert!(close(p[4].end(), v(10.0, 30.0), t));
    assert!(close(p[5].start(), v(96.0, 0.0), t));
}

// ----------------------------------------------------------------------------------------------
// 9. A singular matrix imports nothing.
// ----------------------------------------------------------------------------------------------

#[test]
fn singular_transform_imports_nothing_and_says_so() {
    for t in [
        "matrix(0 0 0 0 0 0)",
        "scale(0)",
        "scale(1 0)",
        "matrix(1 2 2 4 5 5)",
    ] {
        let svg = format!(
            r#"<svg {NS}><path id="z" transform="{t}" d="M1 1 L2 3"/><g id="g" transform="{t}"><rect width="1" height="1"/></g></svg>"#
        );
        let imp = import(&svg);
        assert!(imp.document.curves.is_empty(), "{t}: {}", imp.report);
        assert!(
            reasons(&imp, "z").iter().any(|r| r.contains("singular")),
            "{t}: {}",
            imp.report
        );
        assert!(reasons(&imp, "g").iter().any(|r| r.contains("singular")));
    }
}

// ----------------------------------------------------------------------------------------------
// 10. --exact-arcs keeps Z.
// ----------------------------------------------------------------------------------------------

/// The `d` attributes of an export of the import with exact arcs.
fn exported_d(svg: &str) -> Vec<String> {
    let o = ImportOptions {
        exact_arcs: true,
        ..opts()
    };
    let imp = import_svg(svg, &o).expect("import");
    let (text, _) = export_svg(
        &[document_layer(&imp.document, Style::default())],
        &ExportOptions::default(),
    )
    .expect("export");
    let doc = roxmltree::Document::parse(&text).expect("xml");
    doc.descendants()
        .filter(|n| n.has_tag_name("path"))
        .filter_map(|n| n.attribute("d").map(str::to_string))
        .collect()
}

#[test]
fn exact_arcs_export_keeps_closepath() {
    // A plain rect, a circle, a rounded rect and a closed path with an arc: one subpath each,
    // closed with Z.
    let svg = format!(
        r#"<svg {NS}>
        <rect x="0" y="0" width="10" height="5"/>
        <circle cx="30" cy="0" r="4"/>
        <rect x="50" y="0" width="10" height="8" rx="2"/>
        <path d="M70 0 L80 0 A5 5 0 0 1 70 0 Z"/>
        <path d="M90 0 L95 5"/>
        </svg>"#
    );
    let ds = exported_d(&svg);
    assert_eq!(ds.len(), 5, "{ds:#?}");
    for d in &ds[..4] {
        assert!(d.trim_end().ends_with('Z'), "{d}");
        assert_eq!(d.matches('M').count(), 1, "one subpath: {d}");
    }
    // An open path stays open.
    assert!(!ds[4].contains('Z'), "{}", ds[4]);
    // The plain rect is exact: M and three L (the closing edge is the Z).
    assert_eq!(ds[0].matches('L').count(), 3, "{}", ds[0]);
}

/// The import-then-export round trip keeps the closed shapes closed also without exact arcs.
#[test]
fn cubic_arcs_export_keeps_closepath() {
    let imp = import(&format!(
        r#"<svg {NS}><rect width="10" height="5" rx="1"/><circle cx="30" cy="0" r="4"/></svg>"#
    ));
    let (text, _) = export_svg(
        &[document_layer(&imp.document, Style::default())],
        &ExportOptions::default(),
    )
    .expect("export");
    assert_eq!(text.matches('Z').count(), 2, "{text}");
}

// ----------------------------------------------------------------------------------------------
// Where usvg (the differential test's reference) deviates, the SVG specification's answer.
// ----------------------------------------------------------------------------------------------

#[test]
fn where_usvg_deviates_conica_follows_the_spec() {
    let svg = format!(
        r##"<svg {NS} width="200" height="200" viewBox="0 0 200 200">
        <defs><symbol id="s" viewBox="0 0 200 200" preserveAspectRatio="none">
          <line id="l" x1="0" y1="0" x2="0" y2="50%"/></symbol></defs>
        <use id="u1" href="#s" width="100" height="100"/>
        <use id="u2" href="#s" width="100" height="10%" x="50"/>
        <svg id="n" transform="scale(0.5)" x="100" width="50" height="50"><path d="M0 0 L10 0"/></svg>
        <path id="arcs" d="M0 150 A5 5 0 0 1 10 150 A5 5 0 1 1 10 150"/>
        </svg>"##
    );
    let imp = import(&svg);
    let p = paths(&imp);
    assert_eq!(p.len(), 4, "{}", imp.report);
    // % inside a symbol with a viewBox refers to the viewBox (100 of 200), mapped onto the
    // use's 100 × 100: 50 (usvg: 50% of the use's 100, then scaled: 25).
    assert_eq!(p[0].end(), v(0.0, 50.0));
    // height="10%" of the root's 200 = 20: the symbol's 200 user units onto 20 (usvg: 0.2).
    assert!(close(p[1].end(), v(50.0, 10.0), 1e-12), "{}", p[1].end());
    // A nested svg's transform applies once (usvg: twice): scale(0.5) of x = 100 + 10.
    assert!(close(p[2].start(), v(50.0, 0.0), 1e-12), "{}", p[2].start());
    assert!(close(p[2].end(), v(55.0, 0.0), 1e-12), "{}", p[2].end());
    // An arc to the current point is omitted (SVG 1.1 F.6.2): the path is the first half circle
    // (usvg: starts the second from its f32 end point and draws almost a full circle).
    let (lo, hi) = p[3].bounding_box();
    assert!(close(lo, v(0.0, 145.0), 1e-9) && close(hi, v(10.0, 150.0), 1e-9));
}

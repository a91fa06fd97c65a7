//! Differential test of the SVG importer against usvg (resvg 0.45's parser, an independent
//! implementation): on every real SVG file in shared/data and on generated documents (nested
//! groups and transforms, `use`/`symbol`/nested `svg` with viewBox and preserveAspectRatio, every
//! unit, shapes with missing or negative attributes, path data with every command and malformed
//! tails, `switch` and conditional attributes), the geometry Conica imports equals usvg's, shape
//! for shape and subpath for subpath, within 1e-6 of the drawing's size — or the difference is
//! explained: by Conica's import report (it names the element it did not draw, or drew up to a
//! path-data error), or by a known deviation of usvg from the SVG specification and browsers,
//! each named below with the rule that recognises it.
//!
//! How the two are compared:
//! - Real files: both read the same text, first restyled (paint removed, `fill="none"
//!   stroke="black"` on the root, so that usvg keeps every shape; every shape and `use` gets an
//!   id so that the two sides can be matched).
//! - Generated documents: Conica reads the document; usvg reads the same document except where
//!   usvg is known to deviate from browsers (below), where it reads what browsers make of
//!   Conica's text, written the way usvg reads right: a CSS `transform: rotate(30deg)` as the
//!   attribute `transform="rotate(30)"`, a nested `svg`'s transform on a group around it, no
//!   `requiredFeatures` (browsers ignore it), no `requiredExtensions` naming XHTML (browsers pass
//!   it). So those features are compared too, against usvg's reading of their meaning.
//! - Conica imports in CSS pixels (the root viewBox applied), y down, arcs as cubics within
//!   1e-9 of the drawing's size. usvg's paths are mapped to pixels through their groups'
//!   transforms, in f64.
//! - A shape is the run of subpaths of one element (a `use` counts as one element: usvg clears
//!   the ids inside its instance). Two subpaths are equal when the distance from each of 9
//!   points per segment of either to the other (kurbo's nearest point: a sampled Hausdorff
//!   distance) and the distance of their open ends are within the tolerance: 1e-6 × the
//!   drawing's size (the diagonal of its viewport in pixels), plus usvg's own errors, which the
//!   test bounds: usvg converts elliptical arcs to cubics within 0.1 user units (kurbo's
//!   `Arc::to_cubic_beziers(0.1)`), so a subpath from an element with arcs gets 0.1 × the norm
//!   of its transform more; usvg computes in f32, so every subpath gets 2⁻²² × its largest
//!   coordinate more (4 roundings of f32: the number, the arc's cubic, the composed transform,
//!   the product). The generated documents draw in user units of 10⁵–10⁶, where both bounds
//!   mostly stay below 1e-7 of the size (the test counts the pairs where they do not: shapes
//!   far outside the viewport, transforms that magnify); the real files (icons of 48 px with
//!   arcs of radius 2) are where the arc bound dominates, and the test prints it.
//! - A difference is explained by the report only where Conica drew nothing of an element that
//!   usvg drew, and the report says that element (or one inside it) was not drawn; two drawings
//!   of one element must agree.
//!
//! Known deviations of usvg (where Conica follows the SVG specification and browsers); the
//! first four are avoided in the generated documents as said above, all are recognised in a
//! text usvg reads:
//! - `requiredFeatures`: usvg evaluates it against its own feature list; SVG 2 removed the
//!   attribute and browsers ignore it (always true).
//! - `requiredExtensions`: usvg fails every value; browsers accept the XHTML and MathML
//!   namespaces.
//! - A CSS `transform` in `style` with units (`rotate(30deg)`, `translate(5px, 0)`): usvg reads
//!   the declaration with the SVG attribute syntax, fails, and ignores it; browsers apply it.
//! - The `transform` of a nested `<svg>` (SVG 2 allows it; browsers apply it once): usvg applies
//!   it twice (to the group it makes of the element and again to its viewport's group).
//! - Percentages inside a `symbol` that has a viewBox: usvg resolves them against the `use`'s
//!   width and height; they refer to the viewBox, the symbol's user space (as in a nested
//!   `svg`).
//! - A percentage `width` or `height` on a `use` of a `symbol`: usvg resolves it against the
//!   viewport it has already scaled by that percentage (1% becomes 0.01%).
//! - A singular `transform` whose columns are not zero (`matrix(1 2 2 4 0 0)`): usvg draws the
//!   collapsed shape; browsers draw nothing for a non-invertible transform.
//! - An arc to the current point right after an arc: SVG omits it; usvg starts it from its f32
//!   cubic's end, a hair away from the arc's end point, and draws an almost full ellipse.
//!
//! Cases: `CONICA_SVG_DIFF_CASES` generated documents (default 1 000). Long run:
//! `CONICA_SVG_DIFF_CASES=100000 cargo test --release --test svg_differential`.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::PathBuf;

use conica::app::svg_import::{ImportOptions, ImportSpace, import_svg};
use conica::geom::AnyCurve;
use glam::{DAffine2, DVec2};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use resvg::usvg;

const SVG_NS: &str = "http://www.w3.org/2000/svg";
const XLINK_NS: &str = "http://www.w3.org/1999/xlink";

// ----------------------------------------------------------------------------------------------
// Geometry of both sides
// ----------------------------------------------------------------------------------------------

/// One subpath in pixels: Bézier segments (2 to 4 control points each), closed or not.
#[derive(Debug, Clone)]
struct Sub {
    segs: Vec<Vec<DVec2>>,
    closed: bool,
    /// Extra tolerance this side's own approximations need (usvg: arcs and f32).
    slack: f64,
    /// The part of `slack` for usvg's arc approximation.
    arc_slack: f64,
}

impl Sub {
    fn start(&self) -> DVec2 {
        self.segs[0][0]
    }
    fn end(&self) -> DVec2 {
        *self.segs[self.segs.len() - 1]
            .last()
            .expect("segments have points")
    }
    /// All control points within `eps` of the first: nothing visible to compare.
    fn degenerate(&self, eps: f64) -> bool {
        let p0 = self.start();
        self.segs
            .iter()
            .flatten()
            .all(|p| (*p - p0).length() <= eps)
    }
}

/// The shapes of one side: (key, subpaths) in document order, consecutive subpaths of one key
/// joined.
type Shapes = Vec<(String, Vec<Sub>)>;

fn push_sub(shapes: &mut Shapes, key: &str, sub: Sub) {
    match shapes.last_mut() {
        Some((k, subs)) if k == key => subs.push(sub),
        _ => shapes.push((key.to_string(), vec![sub])),
    }
}

/// Conica's curves, keyed by their element: the name's first component (a `use` prefix, or the
/// element's id) without the " #k" subpath suffix.
fn ours(imp: &conica::app::svg_import::SvgImport) -> Shapes {
    let mut out = Shapes::new();
    for c in &imp.document.curves {
        let AnyCurve::Path { path } = &c.curve else {
            panic!("not a path: {:?}", c.curve)
        };
        let first = c.name.split('/').next().unwrap_or("");
        let key = first.split(" #").next().unwrap_or("").to_string();
        let segs = path
            .segments()
            .iter()
            .map(|b| b.points().to_vec())
            .collect();
        push_sub(
            &mut out,
            &key,
            Sub {
                segs,
                closed: path.is_closed(),
                slack: 0.0,
                arc_slack: 0.0,
            },
        );
    }
    out
}

fn ts64(t: usvg::Transform) -> DAffine2 {
    DAffine2::from_cols_array(&[
        f64::from(t.sx),
        f64::from(t.ky),
        f64::from(t.kx),
        f64::from(t.sy),
        f64::from(t.tx),
        f64::from(t.ty),
    ])
}

/// Largest singular value of the linear part.
fn norm(m: &DAffine2) -> f64 {
    let a = m.matrix2;
    let (p, q, r, s) = (a.x_axis.x, a.y_axis.x, a.x_axis.y, a.y_axis.y);
    let t = p * p + q * q + r * r + s * s;
    let d = p * s - q * r;
    (0.5 * (t + (t * t - 4.0 * d * d).max(0.0).sqrt())).sqrt()
}

/// usvg's paths in pixels (group transforms composed in f64), keyed by the path's id or, inside
/// a `use` (whose instance has no ids), the nearest group id. `arc_keys`: the keys whose
/// elements have elliptical arcs.
fn theirs(tree: &usvg::Tree, arc_keys: &dyn Fn(&str) -> bool) -> Shapes {
    let mut out = Shapes::new();
    fn walk(
        g: &usvg::Group,
        ts: DAffine2,
        key: &str,
        arc_keys: &dyn Fn(&str) -> bool,
        out: &mut Shapes,
    ) {
        let ts = ts * ts64(g.transform());
        let key = if g.id().is_empty() { key } else { g.id() };
        for n in g.children() {
            match n {
                usvg::Node::Group(c) => walk(c, ts, key, arc_keys, out),
                usvg::Node::Path(p) => {
                    let key = if p.id().is_empty() { key } else { p.id() };
                    let arcs = arc_keys(key);
                    let nt = norm(&ts);
                    let mut cur: Option<Sub> = None;
                    let mut start = DVec2::ZERO;
                    let mut last = DVec2::ZERO;
                    let mut big: f64 = 0.0;
                    let mut flush = |cur: &mut Option<Sub>, big: &mut f64| {
                        if let Some(mut s) = cur.take() {
                            s.arc_slack = if arcs { 0.1 * nt } else { 0.0 };
                            s.slack = 2f64.powi(-22) * *big + s.arc_slack;
                            if !s.segs.is_empty() {
                                push_sub(out, key, s);
                            }
                        }
                        *big = 0.0;
                    };
                    let pt = |q: usvg::tiny_skia_path::Point, big: &mut f64| {
                        let l = DVec2::new(f64::from(q.x), f64::from(q.y));
                        let p = ts.transform_point2(l);
                        *big = big
                            .max(p.length())
                            .max(nt * l.length() + ts.translation.length());
                        p
                    };
                    use usvg::tiny_skia_path::PathSegment as S;
                    for seg in p.data().segments() {
                        match seg {
                            S::MoveTo(q) => {
                                flush(&mut cur, &mut big);
                                start = pt(q, &mut big);
                                last = start;
                                cur = Some(Sub {
                                    segs: Vec::new(),
                                    closed: false,
                                    slack: 0.0,
                                    arc_slack: 0.0,
                                });
                            }
                            S::LineTo(q) => {
                                let b = pt(q, &mut big);
                                if let Some(s) = cur.as_mut() {
                                    s.segs.push(vec![last, b]);
                                }
                                last = b;
                            }
                            S::QuadTo(c, q) => {
                                let c = pt(c, &mut big);
                                let b = pt(q, &mut big);
                                if let Some(s) = cur.as_mut() {
                                    s.segs.push(vec![last, c, b]);
                                }
                                last = b;
                            }
                            S::CubicTo(c1, c2, q) => {
                                let c1 = pt(c1, &mut big);
                                let c2 = pt(c2, &mut big);
                                let b = pt(q, &mut big);
                                if let Some(s) = cur.as_mut() {
                                    s.segs.push(vec![last, c1, c2, b]);
                                }
                                last = b;
                            }
                            S::Close => {
                                if let Some(s) = cur.as_mut() {
                                    if last != start {
                                        s.segs.push(vec![last, start]);
                                    }
                                    if s.segs.is_empty() {
                                        // "M p Z": a zero-length closed subpath.
                                        s.segs.push(vec![start, start]);
                                    }
                                    s.closed = true;
                                }
                                last = start;
                            }
                        }
                    }
                    flush(&mut cur, &mut big);
                }
                _ => {}
            }
        }
    }
    walk(tree.root(), DAffine2::IDENTITY, "", arc_keys, &mut out);
    out
}

// ----------------------------------------------------------------------------------------------
// Distances
// ----------------------------------------------------------------------------------------------

fn bez(p: &[DVec2], t: f64) -> DVec2 {
    let mut q: Vec<DVec2> = p.to_vec();
    for k in (1..q.len()).rev() {
        for i in 0..k {
            q[i] = q[i].lerp(q[i + 1], t);
        }
    }
    q[0]
}

/// Distance from `q` to one Bézier segment: the least of kurbo's nearest point (its quintic
/// solver for cubics: independent of both importers, and exact where sampling fails, as on the
/// thin image of a circle under a nearly singular transform) and of 33 samples (kurbo misses
/// on degenerate segments that fold back, such as a quadratic whose ends coincide). Each is the
/// distance to a point of the segment, so the least is an upper bound that is tight.
fn dist_seg(q: DVec2, p: &[DVec2]) -> f64 {
    use kurbo::ParamCurveNearest;
    let k = |v: DVec2| kurbo::Point::new(v.x, v.y);
    let kq = k(q);
    let d2 = match p.len() {
        2 => {
            return kurbo::Line::new(k(p[0]), k(p[1]))
                .nearest(kq, 1e-12)
                .distance_sq
                .sqrt();
        }
        3 => {
            kurbo::QuadBez::new(k(p[0]), k(p[1]), k(p[2]))
                .nearest(kq, 1e-12)
                .distance_sq
        }
        _ => {
            kurbo::CubicBez::new(k(p[0]), k(p[1]), k(p[2]), k(p[3]))
                .nearest(kq, 1e-12)
                .distance_sq
        }
    };
    (0..=32)
        .map(|i| (bez(p, f64::from(i) / 32.0) - q).length())
        .fold(d2.sqrt(), f64::min)
}

/// Distance from `q` to a subpath: segments whose control box (a lower bound, by the convex
/// hull property) is farther than the best so far are skipped.
fn dist(q: DVec2, s: &Sub) -> f64 {
    let lower = |p: &[DVec2]| {
        let (lo, hi) = p
            .iter()
            .fold((p[0], p[0]), |(lo, hi), x| (lo.min(*x), hi.max(*x)));
        (q - q.clamp(lo, hi)).length()
    };
    let mut order: Vec<(f64, usize)> = s
        .segs
        .iter()
        .enumerate()
        .map(|(k, p)| (lower(p), k))
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best = f64::INFINITY;
    for (lb, k) in order {
        if lb >= best {
            break;
        }
        best = best.min(dist_seg(q, &s.segs[k]));
    }
    best
}

/// The sampled one-sided distance from `a` to `b` (9 points a segment).
fn one_sided(a: &Sub, b: &Sub) -> f64 {
    let mut m: f64 = 0.0;
    for p in &a.segs {
        for i in 0..=8 {
            m = m.max(dist(bez(p, f64::from(i) / 8.0), b));
        }
    }
    m
}

/// Whether two subpaths are the same geometry within `tol`.
fn same(a: &Sub, b: &Sub, tol: f64) -> Result<(), String> {
    let tol = tol + a.slack + b.slack;
    if a.closed != b.closed {
        return Err(format!("closed {} vs {}", a.closed, b.closed));
    }
    if !a.closed {
        let (ds, de) = (
            (a.start() - b.start()).length(),
            (a.end() - b.end()).length(),
        );
        if ds > tol || de > tol {
            return Err(format!("ends differ by {ds:e}, {de:e} (tol {tol:e})"));
        }
    }
    let (d1, d2) = (one_sided(a, b), one_sided(b, a));
    if d1 > tol || d2 > tol {
        return Err(format!("distance {d1:e} / {d2:e} > tol {tol:e}"));
    }
    Ok(())
}

// ----------------------------------------------------------------------------------------------
// The source document: elements by key, for explanations
// ----------------------------------------------------------------------------------------------

struct Source<'a, 'i> {
    ids: HashMap<&'a str, roxmltree::Node<'a, 'i>>,
}

impl<'a, 'i> Source<'a, 'i> {
    fn new(doc: &'a roxmltree::Document<'i>) -> Self {
        let mut ids = HashMap::new();
        for n in doc.descendants().filter(|n| n.is_element()) {
            if let Some(id) = n.attribute("id") {
                ids.entry(id).or_insert(n);
            }
        }
        Source { ids }
    }

    /// The elements a key stands for: the element, its descendants, and through `use` the
    /// referenced subtrees (a bounded number of expansions), with every ancestor of the key
    /// element (whose attributes apply to it).
    fn elements(&self, key: &str) -> Vec<roxmltree::Node<'a, 'i>> {
        let Some(&n) = self.ids.get(key) else {
            return Vec::new();
        };
        let mut out: Vec<roxmltree::Node> = n.ancestors().filter(|a| a.is_element()).collect();
        let mut todo = vec![n];
        while let Some(m) = todo.pop() {
            if out.len() > 10_000 {
                break;
            }
            for d in m.descendants().filter(|d| d.is_element()) {
                out.push(d);
                if d.has_tag_name((SVG_NS, "use"))
                    && let Some(t) = d
                        .attribute((XLINK_NS, "href"))
                        .or_else(|| d.attribute("href"))
                        .and_then(|h| h.strip_prefix('#'))
                        .and_then(|h| self.ids.get(h))
                {
                    todo.push(*t);
                    out.extend(t.ancestors().filter(|a| a.is_element()));
                }
            }
        }
        out
    }

    fn has_arcs(&self, key: &str) -> bool {
        self.elements(key)
            .iter()
            .any(|n| match n.tag_name().name() {
                "circle" | "ellipse" => true,
                "rect" => n.has_attribute("rx") || n.has_attribute("ry"),
                "path" => n.attribute("d").is_some_and(|d| d.contains(['a', 'A'])),
                _ => false,
            })
    }

    /// A known deviation of usvg that explains a difference on this key, if any (looked for in
    /// the text usvg read).
    fn usvg_deviation(&self, key: &str) -> Option<&'static str> {
        let els = self.elements(key);
        if els.iter().any(|n| n.has_attribute("requiredFeatures")) {
            return Some("usvg evaluates requiredFeatures (SVG 2 and browsers ignore it)");
        }
        if els.iter().any(|n| {
            n.attribute("requiredExtensions")
                .is_some_and(|v| v.contains("http://www.w3.org/1999/xhtml"))
        }) {
            return Some("usvg fails every requiredExtensions (browsers accept XHTML, MathML)");
        }
        if els.iter().any(|n| {
            n.attribute("style").is_some_and(|s| {
                s.split(';').any(|d| {
                    d.split_once(':').is_some_and(|(k, v)| {
                        k.trim() == "transform"
                            && ["deg", "rad", "turn", "px"].iter().any(|u| v.contains(u))
                    })
                })
            })
        }) {
            return Some("usvg ignores a CSS transform with units (browsers apply it)");
        }
        if els.iter().any(|n| {
            n.has_tag_name((SVG_NS, "svg"))
                && n.parent_element().is_some()
                && (n.has_attribute("transform")
                    || n.attribute("style")
                        .is_some_and(|s| s.contains("transform")))
        }) {
            return Some("usvg applies the transform of a nested <svg> twice");
        }
        if els.iter().any(|n| {
            n.has_tag_name((SVG_NS, "use"))
                && ["width", "height"]
                    .iter()
                    .any(|a| n.attribute(*a).is_some_and(|v| v.trim_end().ends_with('%')))
        }) {
            return Some("usvg takes a use's percentage width or height twice");
        }
        if els.iter().any(|n| {
            n.has_tag_name((SVG_NS, "symbol"))
                && n.has_attribute("viewBox")
                && n.descendants()
                    .any(|d| d.attributes().any(|a| a.value().ends_with('%')))
        }) {
            return Some("usvg resolves % inside a symbol with a viewBox against the use's size");
        }
        if els.iter().any(|n| {
            n.attribute("transform")
                .and_then(|t| t.parse::<svgtypes::Transform>().ok())
                .is_some_and(|t| t.a * t.d - t.b * t.c == 0.0)
        }) {
            return Some("usvg draws a singular transform (browsers draw nothing)");
        }
        if els
            .iter()
            .filter_map(|n| n.attribute("d"))
            .any(arc_to_the_current_point_after_an_arc)
        {
            return Some(
                "usvg draws an arc to the current point after an arc (it starts from its f32 \
                 cubic's end, not the arc's end point; SVG omits such an arc)",
            );
        }
        None
    }
}

/// Whether path data holds an elliptical arc whose end point is the current point, right after
/// another arc (read with svgtypes' own parser).
fn arc_to_the_current_point_after_an_arc(d: &str) -> bool {
    use svgtypes::PathSegment as P;
    let (mut cur, mut start) = (DVec2::ZERO, DVec2::ZERO);
    let mut after_arc = false;
    for seg in svgtypes::PathParser::from(d) {
        let Ok(seg) = seg else { break };
        let rel = |abs: bool, x: f64, y: f64, cur: DVec2| {
            if abs {
                DVec2::new(x, y)
            } else {
                cur + DVec2::new(x, y)
            }
        };
        let (end, arc) = match seg {
            P::MoveTo { abs, x, y } => {
                let p = rel(abs, x, y, cur);
                start = p;
                (p, false)
            }
            P::LineTo { abs, x, y } | P::SmoothQuadratic { abs, x, y } => {
                (rel(abs, x, y, cur), false)
            }
            P::HorizontalLineTo { abs, x } => {
                (DVec2::new(if abs { x } else { cur.x + x }, cur.y), false)
            }
            P::VerticalLineTo { abs, y } => {
                (DVec2::new(cur.x, if abs { y } else { cur.y + y }), false)
            }
            P::CurveTo { abs, x, y, .. }
            | P::SmoothCurveTo { abs, x, y, .. }
            | P::Quadratic { abs, x, y, .. } => (rel(abs, x, y, cur), false),
            P::EllipticalArc { abs, x, y, .. } => {
                let p = rel(abs, x, y, cur);
                if after_arc && p == cur {
                    return true;
                }
                (p, true)
            }
            P::ClosePath { .. } => (start, false),
        };
        cur = end;
        after_arc = arc;
    }
    false
}

/// Whether Conica's report explains that it drew less of `key` than usvg: a skipped entry of
/// one of the key's elements saying it was not drawn, or drawn only up to an error.
fn report_explains(
    imp: &conica::app::svg_import::SvgImport,
    src: &Source,
    key: &str,
) -> Option<String> {
    let els = src.elements(key);
    let ids: Vec<&str> = els.iter().filter_map(|n| n.attribute("id")).collect();
    const NOT_DRAWN: &[&str] = &[
        "not rendered",
        "not drawn",
        "nothing",
        "not imported",
        "drawn up to",
        "not chosen",
        "singular",
        "overflow",
        "not a length",
        "fewer than two",
        "points:",
    ];
    imp.report
        .skipped
        .iter()
        .find(|s| {
            s.id.as_deref().is_some_and(|i| ids.contains(&i))
                && NOT_DRAWN.iter().any(|w| s.reason.contains(w))
                // (where a referenced element stands in <defs> says nothing of its instance)
                && !s.reason.contains("not drawn directly")
        })
        .map(|s| s.reason.clone())
}

// ----------------------------------------------------------------------------------------------
// The comparison of one document
// ----------------------------------------------------------------------------------------------

#[derive(Default, Debug)]
struct Tally {
    documents: usize,
    shapes_equal: usize,
    subpaths_equal: usize,
    explained_by_report: usize,
    explained_usvg: HashMap<&'static str, usize>,
    usvg_refused: usize,
    /// Subpath pairs whose tolerance was mostly usvg's arc bound.
    arc_bound_dominant: usize,
    largest_rel_distance: f64,
    /// The same for those within usvg's arc bound.
    largest_arc_distance: f64,
    /// Subpath pairs (not within the arc bound) whose tolerance was mostly usvg's f32 bound.
    weak: usize,
    /// The longest import, seconds.
    slowest_import: f64,
}

/// Compares Conica's import of `text` with usvg's of `usvg_text` (the same document, or one
/// that browsers draw the same and usvg reads without its deviations); `Err` names an
/// unexplained difference.
fn compare(text: &str, usvg_text: &str, tally: &mut Tally) -> Result<(), String> {
    tally.documents += 1;
    let opts = ImportOptions {
        space: ImportSpace::Pixels,
        flip_y: false,
        arc_tolerance: 1e-9,
        exact_arcs: false,
    };
    let uopt = usvg::Options {
        // Browsers' initial font size (CSS `medium`); usvg's default is 12.
        font_size: 16.0,
        ..usvg::Options::default()
    };
    let doc = roxmltree::Document::parse_with_options(
        text,
        roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        },
    )
    .map_err(|e| format!("xml: {e}"))?;
    let src = Source::new(&doc);
    let usvg_doc = roxmltree::Document::parse_with_options(
        usvg_text,
        roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        },
    )
    .map_err(|e| format!("xml: {e}"))?;
    let usvg_src = Source::new(&usvg_doc);
    let t0 = std::time::Instant::now();
    let imp = import_svg(text, &opts).map_err(|e| format!("conica refused: {e}"))?;
    let secs = t0.elapsed().as_secs_f64();
    tally.slowest_import = tally.slowest_import.max(secs);
    if secs > 5.0 {
        return Err(format!("import took {secs} s"));
    }
    let tree = match usvg::Tree::from_str(usvg_text, &uopt) {
        Ok(t) => t,
        Err(_) => {
            tally.usvg_refused += 1;
            return Ok(());
        }
    };
    let size = imp.report.drawing_size;
    let tol = 1e-6 * size;
    let a = ours(&imp);
    let b = theirs(&tree, &|k| usvg_src.has_arcs(k));
    let degenerate = |s: &Sub| s.degenerate(tol + s.slack);
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        let ka = a.get(i).map(|x| x.0.as_str());
        let kb = b.get(j).map(|x| x.0.as_str());
        if ka.is_some() && ka == kb {
            let (key, sa) = &a[i];
            let sb = &b[j].1;
            match compare_shape(sa, sb, tol, &degenerate, tally) {
                Ok(()) => tally.shapes_equal += 1,
                Err(e) => {
                    // (A shape both draw must be the same: the report explains only shapes
                    // Conica did not draw at all.)
                    if let Some(d) = usvg_src.usvg_deviation(key) {
                        *tally.explained_usvg.entry(d).or_default() += 1;
                    } else {
                        return Err(format!(
                            "shape {key}: {e}\nours {sa:?}\nusvg {sb:?}\nreport:\n{}",
                            imp.report
                        ));
                    }
                }
            }
            i += 1;
            j += 1;
            continue;
        }
        // Keys differ: the side whose key does not appear on the other side further on has an
        // extra shape.
        let a_later = ka.is_some_and(|k| b[j..].iter().any(|x| x.0 == k));
        let b_later = kb.is_some_and(|k| a[i..].iter().any(|x| x.0 == k));
        let usvg_extra = match (ka, kb) {
            (_, None) => false,
            (None, Some(_)) => true,
            (Some(_), Some(_)) => a_later || !b_later,
        };
        if usvg_extra {
            // usvg drew a shape Conica did not.
            let key = kb.unwrap_or("");
            if b[j].1.iter().all(degenerate) {
                // nothing visible
            } else if let Some(r) = report_explains(&imp, &src, key) {
                tally.explained_by_report += 1;
                verbose(|| {
                    format!("explained: usvg drew {key}, Conica did not\n  by: {r}\n{text}")
                });
            } else if let Some(d) = usvg_src.usvg_deviation(key) {
                *tally.explained_usvg.entry(d).or_default() += 1;
            } else {
                return Err(format!(
                    "usvg drew {key}, Conica did not:\n{:?}\nreport:\n{}",
                    b[j].1, imp.report
                ));
            }
            j += 1;
        } else {
            // Conica drew a shape usvg did not.
            let key = ka.unwrap_or("");
            if a[i].1.iter().all(degenerate) {
            } else if let Some(d) = usvg_src.usvg_deviation(key) {
                *tally.explained_usvg.entry(d).or_default() += 1;
            } else {
                return Err(format!(
                    "Conica drew {key}, usvg did not:\n{:?}\nreport:\n{}",
                    a[i].1, imp.report
                ));
            }
            i += 1;
        }
    }
    Ok(())
}

/// Prints when `CONICA_SVG_DIFF_VERBOSE` is set.
fn verbose(f: impl FnOnce() -> String) {
    if std::env::var_os("CONICA_SVG_DIFF_VERBOSE").is_some() {
        println!("{}", f());
    }
}

/// Compares two shapes subpath for subpath (subpaths with nothing visible may be missing on
/// either side).
fn compare_shape(
    a: &[Sub],
    b: &[Sub],
    tol: f64,
    degenerate: &dyn Fn(&Sub) -> bool,
    tally: &mut Tally,
) -> Result<(), String> {
    let a: Vec<&Sub> = a.iter().filter(|s| !degenerate(s)).collect();
    let b: Vec<&Sub> = b.iter().filter(|s| !degenerate(s)).collect();
    if a.len() != b.len() {
        return Err(format!("{} subpaths vs usvg's {}", a.len(), b.len()));
    }
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        same(x, y, tol).map_err(|e| format!("subpath {}: {e}", k + 1))?;
        tally.subpaths_equal += 1;
        let d = one_sided(x, y).max(one_sided(y, x));
        let rel = d / (tol / 1e-6);
        if y.arc_slack > tol {
            tally.arc_bound_dominant += 1;
            tally.largest_arc_distance = tally.largest_arc_distance.max(rel);
        } else if x.slack + y.slack > tol {
            tally.weak += 1;
        } else {
            tally.largest_rel_distance = tally.largest_rel_distance.max(rel);
        }
    }
    Ok(())
}

// ----------------------------------------------------------------------------------------------
// Real files
// ----------------------------------------------------------------------------------------------

fn data_files() -> Vec<PathBuf> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let d = [
        here.join("../shared/data"),
        here.join("shared/data"),
        PathBuf::from("/work/shared/data"),
    ]
    .into_iter()
    .find(|c| c.join("svg").is_dir())
    .expect("shared/data not found beside the repository");
    let mut v: Vec<PathBuf> = std::fs::read_dir(d.join("svg"))
        .expect("svg dir")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    for g in std::fs::read_dir(d.join("glyphs"))
        .expect("glyphs dir")
        .flatten()
    {
        if g.path().extension().is_some_and(|e| e == "svg") {
            v.push(g.path());
        }
    }
    v.sort();
    v
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('"', "&quot;")
}

/// Properties of `style` that change geometry (kept); every other (paint) declaration is
/// dropped.
const GEOMETRY_PROPERTIES: &[&str] = &[
    "display",
    "visibility",
    "transform",
    "transform-origin",
    "font-size",
];

/// Presentation attributes of paint, removed so that every shape gets the root's stroke.
const PAINT_ATTRS: &[&str] = &[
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

/// Rewrites a file for the comparison: SVG elements only (their geometric attributes and the
/// geometric part of `style`), `fill="none" stroke="black"` on the root, an id on every shape
/// and `use` that has none.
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
    let mut counter = 0usize;
    fn walk(n: roxmltree::Node, out: &mut String, root: bool, counter: &mut usize) {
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
            let _ = write!(
                out,
                " xmlns=\"{SVG_NS}\" xmlns:xlink=\"{XLINK_NS}\" fill=\"none\" stroke=\"black\""
            );
        }
        for a in n.attributes() {
            let name = a.name();
            if a.namespace() == Some(XLINK_NS) && name == "href" {
                let _ = write!(out, " xlink:href=\"{}\"", esc(a.value()));
                continue;
            }
            if a.namespace().is_some() || PAINT_ATTRS.contains(&name) || name == "style" {
                continue;
            }
            let _ = write!(out, " {}=\"{}\"", name, esc(a.value()));
        }
        if let Some(style) = n.attribute("style") {
            let kept: Vec<&str> = style
                .split(';')
                .filter(|d| {
                    d.split_once(':')
                        .is_some_and(|(k, _)| GEOMETRY_PROPERTIES.contains(&k.trim()))
                })
                .collect();
            if !kept.is_empty() {
                let _ = write!(out, " style=\"{}\"", esc(&kept.join(";")));
            }
        }
        let shape = matches!(
            tag,
            "path" | "rect" | "circle" | "ellipse" | "line" | "polyline" | "polygon" | "use"
        );
        if shape && n.attribute("id").is_none() {
            *counter += 1;
            let _ = write!(out, " id=\"__e{counter}\"");
        }
        out.push('>');
        for c in n.children() {
            walk(c, out, false, counter);
        }
        let _ = write!(out, "</{tag}>");
    }
    walk(doc.root_element(), &mut out, true, &mut counter);
    out
}

#[test]
fn every_real_file_matches_usvg() {
    let mut lines = Vec::new();
    let mut total = Tally::default();
    for path in data_files() {
        let text = std::fs::read_to_string(&path).expect("read");
        let restyled = restyle(&text);
        let mut t = Tally::default();
        compare(&restyled, &restyled, &mut t).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(t.usvg_refused, 0, "{}", path.display());
        assert!(t.shapes_equal > 0, "{}: nothing compared", path.display());
        lines.push(format!(
            "{}: {} shapes equal ({} subpaths, largest distance {:.2e} of the size; {} within \
             usvg's arc bound, largest distance there {:.2e}), {} explained by the report, {:?} \
             by usvg's deviations",
            path.file_name().expect("name").to_string_lossy(),
            t.shapes_equal,
            t.subpaths_equal,
            t.largest_rel_distance,
            t.arc_bound_dominant,
            t.largest_arc_distance,
            t.explained_by_report,
            t.explained_usvg,
        ));
        total.shapes_equal += t.shapes_equal;
    }
    println!("{}", lines.join("\n"));
}

// ----------------------------------------------------------------------------------------------
// Generated documents
// ----------------------------------------------------------------------------------------------

fn cases(default: u32) -> u32 {
    std::env::var("CONICA_SVG_DIFF_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// A number of the drawing's scale (10⁵–10⁶ user units), signed.
fn big() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => (-1e6f64..1e6).prop_map(|x| (x * 8.0).round() / 8.0),
        1 => Just(0.0),
    ]
}

fn pos() -> impl Strategy<Value = f64> {
    (1e4f64..8e5).prop_map(|x| x.round())
}

/// A length: a number in one of the units (scaled so that it stays of the drawing's size).
fn length(positive: bool) -> impl Strategy<Value = String> {
    let n = if positive {
        (1e4f64..8e5).boxed()
    } else {
        (-8e5f64..8e5).boxed()
    };
    (
        n,
        proptest::sample::select(vec![
            "", "px", "mm", "cm", "in", "pt", "pc", "em", "ex", "%",
        ]),
    )
        .prop_map(|(x, u)| {
            let k = match u {
                "mm" => 25.4 / 96.0,
                "cm" => 2.54 / 96.0,
                "in" => 1.0 / 96.0,
                "pt" => 0.75,
                "pc" => 1.0 / 16.0,
                "em" => 1.0 / 16.0,
                "ex" => 1.0 / 8.0,
                "%" => 1e-4,
                _ => 1.0,
            };
            format!("{}{u}", (x * k * 1000.0).round() / 1000.0)
        })
}

fn transform() -> impl Strategy<Value = String> {
    let one = prop_oneof![
        (big(), big()).prop_map(|(x, y)| format!("translate({x} {y})")),
        (0.3f64..3.0, proptest::bool::ANY)
            .prop_map(|(s, neg)| format!("scale({})", if neg { -s } else { s })),
        (0.3f64..3.0, 0.3f64..3.0).prop_map(|(a, b)| format!("scale({a},{b})")),
        (-360.0f64..360.0).prop_map(|a| format!("rotate({a})")),
        (-360.0f64..360.0, big(), big()).prop_map(|(a, x, y)| format!("rotate({a} {x} {y})")),
        (-60.0f64..60.0).prop_map(|a| format!("skewX({a})")),
        (-60.0f64..60.0).prop_map(|a| format!("skewY({a})")),
        (
            -2.0f64..2.0,
            -2.0f64..2.0,
            -2.0f64..2.0,
            -2.0f64..2.0,
            big(),
            big()
        )
            .prop_map(|(a, b, c, d, e, f)| format!("matrix({a} {b} {c} {d} {e} {f})")),
    ];
    proptest::collection::vec(one, 1..3).prop_map(|v| v.join(" "))
}

/// Path data: every command, absolute and relative, numbers of the drawing's scale, sometimes a
/// malformed tail.
fn path_data() -> impl Strategy<Value = String> {
    let num = || big().prop_map(|x| format!("{x}"));
    let cmd = prop_oneof![
        (num(), num()).prop_map(|(x, y)| format!("L{x},{y}")),
        (num(), num()).prop_map(|(x, y)| format!("l{x} {y}")),
        num().prop_map(|x| format!("H{x}")),
        num().prop_map(|x| format!("v{x}")),
        (num(), num(), num(), num(), num(), num())
            .prop_map(|(a, b, c, d, e, f)| format!("C{a} {b} {c} {d} {e} {f}")),
        (num(), num(), num(), num()).prop_map(|(a, b, c, d)| format!("s{a},{b} {c},{d}")),
        (num(), num(), num(), num()).prop_map(|(a, b, c, d)| format!("Q{a} {b} {c} {d}")),
        (num(), num()).prop_map(|(x, y)| format!("T{x} {y}")),
        (pos(), pos(), -180.0f64..180.0, 0..2u8, 0..2u8, num(), num())
            .prop_map(|(rx, ry, r, la, sw, x, y)| format!("A{rx} {ry} {r} {la} {sw} {x} {y}")),
        (pos(), pos(), 0..2u8, 0..2u8, num(), num())
            .prop_map(|(rx, ry, la, sw, x, y)| format!("a{rx},{ry} 0 {la}{sw} {x},{y}")),
        Just("z".to_string()),
        (num(), num()).prop_map(|(x, y)| format!("Z m{x} {y}")),
        (num(), num()).prop_map(|(x, y)| format!("M{x} {y}")),
    ];
    let tail = prop_oneof![
        6 => Just(String::new()),
        1 => Just(" L 5".to_string()),
        1 => Just(" A 1 1 0 2 0 5 5".to_string()),
        1 => Just(" x".to_string()),
        1 => Just(" Z 3".to_string()),
        1 => Just(" C 1 2 3".to_string()),
        1 => Just(",".to_string()),
    ];
    (num(), num(), proptest::collection::vec(cmd, 1..7), tail)
        .prop_map(|(x, y, c, t)| format!("M{x} {y} {}{t}", c.join(" ")))
}

/// A shape element (without id; ids are given when the document is written).
fn shape() -> impl Strategy<Value = String> {
    let opt = |s: BoxedStrategy<String>, name: &'static str| {
        proptest::option::weighted(0.85, s)
            .prop_map(move |v| v.map(|v| format!(" {name}=\"{v}\"")).unwrap_or_default())
    };
    prop_oneof![
        3 => path_data().prop_map(|d| format!("<path d=\"{d}\"")),
        2 => (
            opt(length(false).boxed(), "x"),
            opt(length(false).boxed(), "y"),
            opt(length(true).boxed(), "width"),
            opt(length(true).boxed(), "height"),
            proptest::option::weighted(0.4, length(false)),
            proptest::option::weighted(0.4, prop_oneof![length(false), Just("0".to_string())]),
        )
            .prop_map(|(x, y, w, h, rx, ry)| {
                let r = |n: &str, v: Option<String>| {
                    v.map(|v| format!(" {n}=\"{v}\"")).unwrap_or_default()
                };
                format!("<rect{x}{y}{w}{h}{}{}", r("rx", rx), r("ry", ry))
            }),
        1 => (
            opt(length(false).boxed(), "cx"),
            opt(length(false).boxed(), "cy"),
            opt(length(false).boxed(), "r"),
        )
            .prop_map(|(a, b, c)| format!("<circle{a}{b}{c}")),
        1 => (
            opt(length(false).boxed(), "cx"),
            opt(length(false).boxed(), "cy"),
            opt(length(true).boxed(), "rx"),
            opt(length(true).boxed(), "ry"),
        )
            .prop_map(|(a, b, c, d)| format!("<ellipse{a}{b}{c}{d}")),
        1 => (
            opt(length(false).boxed(), "x1"),
            opt(length(false).boxed(), "y1"),
            opt(length(false).boxed(), "x2"),
            opt(length(false).boxed(), "y2"),
        )
            .prop_map(|(a, b, c, d)| format!("<line{a}{b}{c}{d}")),
        1 => (
            proptest::bool::ANY,
            proptest::collection::vec(big(), 2..9),
        )
            .prop_map(|(closed, v)| {
                let pts: Vec<String> = v.iter().map(|x| x.to_string()).collect();
                format!(
                    "<{} points=\"{}\"",
                    if closed { "polygon" } else { "polyline" },
                    pts.join(" ")
                )
            }),
    ]
}

/// The attributes of one element, as Conica reads them and as usvg is given them: the same, or
/// where usvg deviates from browsers, what browsers make of Conica's text in a form usvg reads
/// the same way (a CSS rotation with units as the equivalent `transform` attribute; a
/// `requiredFeatures` left out, as browsers ignore it; a `requiredExtensions` that browsers
/// pass left out).
#[derive(Debug, Clone, Default)]
struct Attrs {
    ours: String,
    /// usvg's attributes other than its transform.
    usvg: String,
    /// usvg's transform attribute value.
    usvg_transform: Option<String>,
}

impl Attrs {
    /// usvg's attributes with the transform on the element.
    fn usvg_all(&self) -> String {
        match &self.usvg_transform {
            Some(t) => format!("{} transform=\"{t}\"", self.usvg),
            None => self.usvg.clone(),
        }
    }
}

#[derive(Debug, Clone)]
enum StyleKind {
    Scale(f64),
    Rotate(f64),
    DisplayNone,
}

/// Attributes that any element may carry (each at most once): transform, font-size (for em and
/// ex), a conditional attribute, a style, visibility.
fn common_attrs() -> impl Strategy<Value = Attrs> {
    let tr = prop_oneof![
        9 => transform(),
        1 => Just("qwe".to_string()),
    ];
    let font = prop_oneof![
        (8.0f64..64.0).prop_map(|f| format!(" font-size=\"{}\"", f.round())),
        proptest::sample::select(vec!["150%", "0.5em", "2em"])
            .prop_map(|f| format!(" font-size=\"{f}\"")),
    ];
    // (ours, usvg's)
    let cond = prop_oneof![
        4 => proptest::sample::select(vec!["en", "fr", "en-US", "de, en", "fr-CA"]).prop_map(|l| {
            let a = format!(" systemLanguage=\"{l}\"");
            (a.clone(), a)
        }),
        1 => proptest::sample::select(vec![
            "http://www.w3.org/TR/SVG11/feature#Shape",
            "http://example.com/feature",
        ])
        .prop_map(|f| (format!(" requiredFeatures=\"{f}\""), String::new())),
        1 => Just((
            " requiredExtensions=\"http://www.w3.org/1999/xhtml\"".to_string(),
            String::new()
        )),
        1 => Just({
            let a = " requiredExtensions=\"http://ns.adobe.com/AdobeIllustrator/10.0/\"".to_string();
            (a.clone(), a)
        }),
    ];
    let style = prop_oneof![
        (0.3f64..3.0).prop_map(StyleKind::Scale),
        (-90.0f64..90.0).prop_map(StyleKind::Rotate),
        Just(StyleKind::DisplayNone),
    ];
    (
        proptest::option::weighted(0.3, tr),
        proptest::option::weighted(0.08, font),
        proptest::option::weighted(0.12, cond),
        proptest::option::weighted(0.1, style),
        proptest::option::weighted(0.04, Just(())),
    )
        .prop_map(|(tr, font, cond, style, hidden)| {
            let mut a = Attrs::default();
            let mut push = |o: &str, u: &str| {
                a.ours.push_str(o);
                a.usvg.push_str(u);
            };
            if let Some(f) = &font {
                push(f, f);
            }
            if let Some((o, u)) = &cond {
                push(o, u);
            }
            if hidden.is_some() {
                push(" visibility=\"hidden\"", " visibility=\"hidden\"");
            }
            if let Some(t) = &tr {
                a.ours.push_str(&format!(" transform=\"{t}\""));
                a.usvg_transform = Some(t.clone());
            }
            match style {
                Some(StyleKind::Scale(k)) => {
                    a.ours
                        .push_str(&format!(" style=\"transform: scale({k})\""));
                    a.usvg_transform = Some(format!("scale({k})"));
                }
                Some(StyleKind::Rotate(d)) => {
                    a.ours
                        .push_str(&format!(" style=\"transform: rotate({d}deg)\""));
                    a.usvg_transform = Some(format!("rotate({d})"));
                }
                Some(StyleKind::DisplayNone) => {
                    a.ours.push_str(" style=\"display:none\"");
                    a.usvg.push_str(" style=\"display:none\"");
                }
                None => {}
            }
            a
        })
}

fn aspect() -> impl Strategy<Value = String> {
    (
        proptest::sample::select(vec![
            "none", "xMinYMin", "xMidYMin", "xMaxYMin", "xMinYMid", "xMidYMid", "xMaxYMid",
            "xMinYMax", "xMidYMax", "xMaxYMax",
        ]),
        proptest::bool::ANY,
    )
        .prop_map(|(a, slice)| {
            if slice && a != "none" {
                format!("{a} slice")
            } else {
                a.to_string()
            }
        })
}

fn view_box() -> impl Strategy<Value = String> {
    let corner = || prop_oneof![3 => Just(0.0), 1 => (-2e5f64..2e5).prop_map(f64::round)];
    (corner(), corner(), 3e5f64..2e6, 3e5f64..2e6)
        .prop_map(|(x, y, w, h)| format!("{x} {y} {} {}", w.round(), h.round()))
}

/// An element tree: shapes, groups, nested svg, switch; `uses` of the defs (by index).
#[derive(Debug, Clone)]
enum El {
    Shape(String, Attrs),
    Group(Attrs, Vec<El>),
    /// Attributes, then the viewport's own (x, y, width, height, viewBox, preserveAspectRatio).
    Svg(Attrs, String, Vec<El>),
    Switch(Attrs, Vec<El>),
    /// Attributes, the use's own (x, y or width, height), the def referenced.
    Use(Attrs, String, usize),
}

fn element() -> impl Strategy<Value = El> {
    let leaf = prop_oneof![
        4 => (shape(), common_attrs()).prop_map(|(s, a)| El::Shape(s, a)),
        1 => (common_attrs(), length(false), length(false), 0..4usize)
            .prop_map(|(a, x, y, k)| El::Use(a, format!(" x=\"{x}\" y=\"{y}\""), k)),
        1 => (common_attrs(), length(true), length(true), 0..4usize).prop_map(
            |(a, w, h, k)| El::Use(a, format!(" width=\"{w}\" height=\"{h}\""), k)
        ),
    ];
    leaf.prop_recursive(3, 24, 4, |inner| {
        prop_oneof![
            3 => (common_attrs(), proptest::collection::vec(inner.clone(), 1..4))
                .prop_map(|(a, c)| El::Group(a, c)),
            1 => (
                common_attrs(),
                length(false),
                length(false),
                length(true),
                length(true),
                proptest::option::of(view_box()),
                aspect(),
                proptest::collection::vec(inner.clone(), 1..3),
            )
                .prop_map(|(a, x, y, w, h, vb, par, c)| {
                    let vb = vb.map(|v| format!(" viewBox=\"{v}\"")).unwrap_or_default();
                    El::Svg(
                        a,
                        format!(
                            " x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\"{vb} \
                             preserveAspectRatio=\"{par}\""
                        ),
                        c,
                    )
                }),
            1 => (common_attrs(), proptest::collection::vec(inner, 1..4))
                .prop_map(|(a, c)| El::Switch(a, c)),
        ]
    })
}

/// Writes elements, Conica's text and usvg's; every element gets a unique id (`e1`, `e2`…); uses
/// refer to `d0`…`d3`. A nested `svg` with a transform is given to usvg inside a group that has
/// the transform and the other attributes (usvg applies the transform of a nested `svg` twice;
/// the two are the same in SVG 2).
fn write_el(e: &El, ours: &mut String, usvg: &mut String, next: &mut usize) {
    *next += 1;
    let id = format!("e{next}");
    match e {
        El::Shape(s, a) => {
            let _ = write!(ours, "{s} id=\"{id}\"{}/>", a.ours);
            let _ = write!(usvg, "{s} id=\"{id}\"{}/>", a.usvg_all());
        }
        El::Use(a, own, k) => {
            let _ = write!(ours, "<use id=\"{id}\" href=\"#d{k}\"{own}{}/>", a.ours);
            let _ = write!(
                usvg,
                "<use id=\"{id}\" href=\"#d{k}\"{own}{}/>",
                a.usvg_all()
            );
        }
        El::Svg(a, own, c) => {
            let _ = write!(ours, "<svg id=\"{id}\"{}{own}>", a.ours);
            // (The group takes all the attributes: in a switch it must be the choice the svg
            // would be.)
            if a.usvg_transform.is_some() {
                let _ = write!(usvg, "<g{}><svg id=\"{id}\"{own}>", a.usvg_all());
            } else {
                let _ = write!(usvg, "<svg id=\"{id}\"{}{own}>", a.usvg);
            }
            for x in c {
                write_el(x, ours, usvg, next);
            }
            ours.push_str("</svg>");
            usvg.push_str("</svg>");
            if a.usvg_transform.is_some() {
                usvg.push_str("</g>");
            }
        }
        El::Group(a, c) | El::Switch(a, c) => {
            let tag = if matches!(e, El::Group(..)) {
                "g"
            } else {
                "switch"
            };
            let _ = write!(ours, "<{tag} id=\"{id}\"{}>", a.ours);
            let _ = write!(usvg, "<{tag} id=\"{id}\"{}>", a.usvg_all());
            for x in c {
                write_el(x, ours, usvg, next);
            }
            let _ = write!(ours, "</{tag}>");
            let _ = write!(usvg, "</{tag}>");
        }
    }
}

/// The defs the uses refer to: d0, d1 shapes or groups of shapes, d2 a symbol with a viewBox,
/// d3 a symbol without one (none of them holds a use: no reference is recursive).
fn defs() -> impl Strategy<Value = (String, String)> {
    (
        shape(),
        proptest::collection::vec(shape(), 1..3),
        view_box(),
        aspect(),
        proptest::collection::vec(shape(), 1..3),
        proptest::collection::vec(shape(), 1..3),
        common_attrs(),
    )
        .prop_map(|(s0, g1, vb, par, sym, sym2, a)| {
            let mut d = [String::new(), String::new()];
            for (side, attrs) in [a.ours.clone(), a.usvg_all()].iter().enumerate() {
                let d = &mut d[side];
                let _ = write!(d, "<defs>{s0} id=\"d0\"/><g id=\"d1\"{attrs}>");
                for (k, s) in g1.iter().enumerate() {
                    let _ = write!(d, "{s} id=\"d1s{k}\"/>");
                }
                let _ = write!(
                    d,
                    "</g><symbol id=\"d2\" viewBox=\"{vb}\" preserveAspectRatio=\"{par}\">"
                );
                for (k, s) in sym.iter().enumerate() {
                    let _ = write!(d, "{s} id=\"d2s{k}\"/>");
                }
                d.push_str("</symbol><symbol id=\"d3\">");
                for (k, s) in sym2.iter().enumerate() {
                    let _ = write!(d, "{s} id=\"d3s{k}\"/>");
                }
                d.push_str("</symbol></defs>");
            }
            let [a, b] = d;
            (a, b)
        })
}

/// A document: (Conica's text, usvg's text).
fn document() -> impl Strategy<Value = (String, String)> {
    (
        (100.0f64..2000.0, 100.0f64..2000.0),
        proptest::sample::select(vec!["", "px", "mm", "in", "pt", "cm", "pc"]),
        view_box(),
        aspect(),
        defs(),
        proptest::collection::vec(element(), 1..5),
    )
        .prop_map(|((w, h), unit, vb, par, (defs_ours, defs_usvg), els)| {
            let k = match unit {
                "mm" => 25.4 / 96.0,
                "in" => 1.0 / 96.0,
                "pt" => 0.75,
                "cm" => 2.54 / 96.0,
                "pc" => 1.0 / 16.0,
                _ => 1.0,
            };
            let (w, h) = (
                (w * k * 100.0).round() / 100.0,
                (h * k * 100.0).round() / 100.0,
            );
            let root = format!(
                "<svg xmlns=\"{SVG_NS}\" xmlns:xlink=\"{XLINK_NS}\" width=\"{w}{unit}\" \
                 height=\"{h}{unit}\" viewBox=\"{vb}\" preserveAspectRatio=\"{par}\" \
                 fill=\"none\" stroke=\"black\">"
            );
            let mut ours = format!("{root}{defs_ours}");
            let mut usvg = format!("{root}{defs_usvg}");
            let mut next = 0;
            for e in &els {
                write_el(e, &mut ours, &mut usvg, &mut next);
            }
            ours.push_str("</svg>");
            usvg.push_str("</svg>");
            (ours, usvg)
        })
}

#[test]
fn generated_documents_match_usvg() {
    let n = cases(1000);
    let start = std::time::Instant::now();
    let tally = std::cell::RefCell::new(Tally::default());
    let mut runner = TestRunner::new(Config {
        cases: n,
        failure_persistence: None,
        max_shrink_iters: 500,
        ..Config::default()
    });
    runner
        .run(&document(), |(ours, theirs)| {
            compare(&ours, &theirs, &mut tally.borrow_mut()).map_err(|e| {
                TestCaseError::fail(format!(
                    "{e}\nConica's text:\n{ours}\nusvg's text:\n{theirs}"
                ))
            })
        })
        .expect("differential");
    let t = tally.into_inner();
    println!(
        "{n} documents in {:.1?}: {} shapes equal ({} subpaths; largest distance {:.2e} of the \
         size; {} more whose tolerance is mostly usvg's f32 error bound; {} within usvg's \
         arc bound, largest distance there {:.2e}), {} explained by the report, {:?} by usvg's \
         deviations, {} refused by usvg; slowest import {:.1} ms",
        start.elapsed(),
        t.shapes_equal,
        t.subpaths_equal,
        t.largest_rel_distance,
        t.weak,
        t.arc_bound_dominant,
        t.largest_arc_distance,
        t.explained_by_report,
        t.explained_usvg,
        t.usvg_refused,
        t.slowest_import * 1e3
    );
    // The comparison must not be vacuous: most shapes compare equal.
    assert!(t.shapes_equal as f64 >= 0.5 * t.documents as f64, "{t:?}");
}

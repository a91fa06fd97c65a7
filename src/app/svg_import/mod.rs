//! SVG import: every `path`, `rect` (with rx/ry), `circle`, `ellipse`, `line`, `polyline` and
//! `polygon`, through nested `g`/`a`/`svg`/`switch`, `use` (x/y, `href` and `xlink:href`, symbols),
//! every form of `transform`, `viewBox` with `preserveAspectRatio`, and lengths in px, mm, cm, in,
//! pt, pc, em, ex and %. Each subpath becomes one [`CurveItem`](crate::app::document::CurveItem)
//! holding a [`Path`](crate::geom::path::Path) (closed where the subpath ends with `z`).
//!
//! Coordinates: by default the document is in the user units of the root `<svg>` (the numbers of
//! the file, `viewBox` not applied) with y pointing up, i.e. a document point is (x, −y) of the
//! SVG user space; [`ImportOptions`] chooses CSS pixels (root viewBox → width/height applied) and
//! whether to flip y. [`super::svg_export`] uses the same convention, so SVG → document → SVG
//! keeps every number.
//!
//! Elliptical arcs (and circles, ellipses, rounded rect corners) become cubic Béziers, the
//! number per arc chosen from the error bound of the standard cubic arc: a cubic with handles
//! h = 4/3·tan(β/4) on a unit-circle arc of angle β deviates radially by at most
//! e(β) = (2/27)·sin⁶(β/4)/cos²(β/4) (Goldapp 1991); the affine image of the unit circle under
//! the arc's matrix R(φ)·diag(rx, ry) followed by the element's transform T deviates by at most
//! ‖T‖·max(rx, ry)·e(β), and n pieces are used with that ≤ the tolerance
//! ([`ImportOptions::arc_tolerance`] × the drawing's size, default 1e-6). The report says so.
//!
//! What is not geometry (text, images, gradients, filters, metadata, editor data…) is listed in
//! the [`ImportReport`], never silently dropped. Errors in a file follow the SVG specification
//! and what browsers draw:
//! - malformed path data (an arc flag other than 0 or 1 included) is drawn up to the last good
//!   command, and the report says where it stopped (line, column, command);
//! - an invalid `transform` attribute is ignored (the element drawn untransformed); a CSS
//!   `transform` in `style` (CSS syntax, with units) overrides the attribute, about its
//!   `transform-origin`; a transform that makes the element's space singular draws nothing;
//! - conditional processing (`requiredExtensions`, `systemLanguage`) decides on every element,
//!   and a `switch` draws its first SVG child that passes ([`USER_LANGUAGES`]; `requiredFeatures`
//!   is ignored, as SVG 2 and browsers do);
//! - a `use` whose reference contains it draws nothing of the recursion; the elements instanced
//!   through `use` are bounded by [`MAX_USE_INSTANCES`];
//! - em and ex are of the computed `font-size` (16 px initially; ex is half of it);
//! - a root `<svg>` without the SVG namespace is read as SVG (as Inkscape does), and the report
//!   says so.
//!
//! The walk keeps its own stack (see `walk`): no file's nesting can overflow the thread's stack.

mod arc;
mod conditional;
mod curves;
mod error;
mod path_data;
mod report;
mod shapes;
mod transform;
mod units;
mod walk;

use std::collections::HashMap;
use std::str::FromStr;

use glam::{DAffine2, DVec2};

use super::document::Document;

pub use arc::{ArcKind, CenterArc, arc_cubics, arc_to_center, cubic_arc_error, cubics_for_arc};
pub use conditional::USER_LANGUAGES;
pub use error::{CurveError, SvgImportError};
pub use path_data::{
    ParsedPathData, PathDataError, PathDataErrorKind, PathSeg, Subpath, parse_path_data,
};
pub use report::{ImportReport, Skipped};
pub use transform::CssTransformError;
pub use walk::MAX_USE_INSTANCES;

use transform::{parse_view_box, viewbox_map};
use units::Axis;
use walk::{State, Walker, qualified_name};

const SVG_NS: &str = "http://www.w3.org/2000/svg";
const XLINK_NS: &str = "http://www.w3.org/1999/xlink";

/// Default arc-to-cubic tolerance, relative to the drawing's size (diagonal of the root viewport).
pub const DEFAULT_ARC_TOLERANCE: f64 = 1e-6;

/// Which coordinates the document gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ImportSpace {
    /// User units of the root `<svg>` (its `viewBox` is not applied).
    #[default]
    UserUnits,
    /// CSS pixels: the root `viewBox` is mapped onto `width`×`height`.
    Pixels,
}

/// Import options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImportOptions {
    /// Coordinates of the document.
    pub space: ImportSpace,
    /// Map SVG's y-down to the document's y-up: a point (x, y) becomes (x, −y).
    pub flip_y: bool,
    /// Arc-to-cubic tolerance relative to the drawing's size.
    pub arc_tolerance: f64,
    /// Keep elliptical arcs exact: each becomes a formula curve c + N·(cos t, sin t) (consecutive
    /// arcs of one ellipse, such as a `circle`, are joined into one), and the subpath is split
    /// around it. Otherwise (default) arcs become cubics within `arc_tolerance`.
    pub exact_arcs: bool,
}

impl Default for ImportOptions {
    fn default() -> Self {
        Self {
            space: ImportSpace::UserUnits,
            flip_y: true,
            arc_tolerance: DEFAULT_ARC_TOLERANCE,
            exact_arcs: false,
        }
    }
}

/// A document read from SVG, with its report.
#[derive(Debug, Clone, PartialEq)]
pub struct SvgImport {
    /// The curves (one per subpath), default settings, a view fitted to the curves.
    pub document: Document,
    /// What was skipped and how arcs were converted.
    pub report: ImportReport,
}

/// Imports an SVG document from its text.
pub fn import_svg(text: &str, opts: &ImportOptions) -> Result<SvgImport, SvgImportError> {
    let xml = roxmltree::Document::parse_with_options(
        text,
        roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        },
    )?;
    let root = xml.root_element();
    let no_namespace = match (root.tag_name().namespace(), root.tag_name().name()) {
        (Some(SVG_NS), "svg") => false,
        (None, "svg") => true,
        _ => return Err(SvgImportError::NotSvg(qualified_name(&root))),
    };
    let mut ids = HashMap::new();
    for n in xml.descendants().filter(|n| n.is_element()) {
        if let Some(id) = n.attribute("id") {
            ids.entry(id).or_insert(n);
        }
    }
    let mut w = Walker::new(ids, opts.exact_arcs, no_namespace);
    if no_namespace {
        w.report.notes.push(
            "the root <svg> declares no namespace (no xmlns=\"http://www.w3.org/2000/svg\"): \
             read as SVG, elements without a namespace as SVG elements (as Inkscape does; a \
             browser shows such a file as plain XML)"
                .to_string(),
        );
    }
    // Root viewport.
    let vb = root.attribute("viewBox").and_then(parse_view_box);
    if root.attribute("viewBox").is_some() && vb.is_none() {
        w.report
            .skip("svg", root.attribute("id"), "invalid viewBox: ignored");
    }
    let mut probe = State {
        ctm: DAffine2::IDENTITY,
        viewport: vb.map_or(DVec2::new(100.0, 100.0), |v| DVec2::new(v[2], v[3])),
        hidden: false,
        prefix: None,
        font_size: walk::INITIAL_FONT_SIZE,
    };
    probe.font_size = w.font_size(&root, &probe);
    let abs_len = |w: &mut Walker, attr: &str, axis: Axis| -> Option<f64> {
        let s = root.attribute(attr)?;
        let l = svgtypes::Length::from_str(s).ok()?;
        if l.unit == svgtypes::LengthUnit::Percent {
            // % of an unknown outer viewport: take the viewBox size.
            let v = vb?;
            let base = match axis {
                Axis::X => v[2],
                _ => v[3],
            };
            return Some(l.number / 100.0 * base);
        }
        let v = w.resolve(l, axis, &probe);
        (v > 0.0 && v.is_finite()).then_some(v)
    };
    let width = abs_len(&mut w, "width", Axis::X);
    let height = abs_len(&mut w, "height", Axis::Y);
    let (vw, vh) = match (width, height, vb) {
        (Some(a), Some(b), _) => (a, b),
        (Some(a), None, Some(v)) => (a, a * v[3] / v[2]),
        (None, Some(b), Some(v)) => (b * v[2] / v[3], b),
        (None, None, Some(v)) => (v[2], v[3]),
        (Some(a), None, None) => (a, 150.0),
        (None, Some(b), None) => (300.0, b),
        (None, None, None) => (300.0, 150.0),
    };
    w.report.viewport_px = Some((vw, vh));
    w.report.view_box = vb;
    let par = root
        .attribute("preserveAspectRatio")
        .and_then(|s| svgtypes::AspectRatio::from_str(s).ok())
        .unwrap_or_default();
    let to_px = match vb {
        Some(v) => viewbox_map(v, par, 0.0, 0.0, vw, vh),
        None => DAffine2::IDENTITY,
    };
    let flip = if opts.flip_y {
        DAffine2::from_scale(DVec2::new(1.0, -1.0))
    } else {
        DAffine2::IDENTITY
    };
    let (ctm, size) = match opts.space {
        ImportSpace::UserUnits => (
            flip,
            vb.map_or(DVec2::new(vw, vh).length(), |v| {
                DVec2::new(v[2], v[3]).length()
            }),
        ),
        ImportSpace::Pixels => (flip * to_px, DVec2::new(vw, vh).length()),
    };
    let rel = if opts.arc_tolerance.is_finite() && opts.arc_tolerance > 0.0 {
        opts.arc_tolerance
    } else {
        w.report.notes.push(format!(
            "arc tolerance {} is not a positive number: used the default {DEFAULT_ARC_TOLERANCE}",
            opts.arc_tolerance
        ));
        DEFAULT_ARC_TOLERANCE
    };
    w.tol = rel * size;
    w.report.drawing_size = size;
    w.report.arc_tolerance_abs = w.tol;
    let st = State {
        ctm,
        // The user space's viewport: the viewBox, or without one the viewport itself.
        viewport: vb.map_or(DVec2::new(vw, vh), |v| DVec2::new(v[2], v[3])),
        hidden: false,
        prefix: None,
        font_size: probe.font_size,
    };
    match conditional::evaluate(&root) {
        Ok(()) => w.walk(root, &st),
        Err(c) => w.report.skip(
            "svg",
            root.attribute("id"),
            format!("{c}: nothing rendered"),
        ),
    }
    if w.ex_used {
        w.report
            .notes
            .push("ex lengths taken as half the font size (no font metrics at hand)".to_string());
    }
    if w.report.arcs_converted > 0 && opts.exact_arcs {
        w.report.notes.push(format!(
            "{} elliptical arc(s) (circles, ellipses and rounded corners included) kept exact as \
             formula curves c + N·(cos t, sin t) (consecutive arcs of one ellipse joined; their \
             subpaths split around them)",
            w.report.arcs_converted
        ));
    } else if w.report.arcs_converted > 0 {
        w.report.notes.push(format!(
            "{} elliptical arc(s) (circles, ellipses and rounded corners included) converted to {} \
             cubic Bézier segment(s) within {:e} document units ({:e} of the drawing size {}), \
             pieces chosen from the cubic arc error bound (2/27)·sin⁶(β/4)/cos²(β/4)",
            w.report.arcs_converted, w.report.arc_cubics, w.tol, rel, size
        ));
    }
    let mut document = Document {
        curves: w.curves,
        ..Document::default()
    };
    fit_view(&mut document);
    Ok(SvgImport {
        document,
        report: w.report,
    })
}

/// Reads and imports an SVG file.
pub fn import_svg_file(
    path: &std::path::Path,
    opts: &ImportOptions,
) -> Result<SvgImport, SvgImportError> {
    let text = std::fs::read_to_string(path).map_err(|e| SvgImportError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    import_svg(&text, opts)
}

/// Centres the view on the curves and zooms so that they span about 800 pixels.
fn fit_view(doc: &mut Document) {
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for c in &doc.curves {
        if let crate::geom::AnyCurve::Path { path } = &c.curve {
            let (a, b) = path.bounding_box();
            lo = lo.min(a);
            hi = hi.max(b);
        }
    }
    if lo.x <= hi.x {
        let c = (lo + hi) * 0.5;
        doc.view.center = [c.x, c.y];
        let ext = (hi - lo).max_element();
        if ext > 0.0 && ext.is_finite() {
            doc.view.zoom = 800.0 / ext;
        }
    }
}

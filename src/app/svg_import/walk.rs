//! The element walk: structure (`g`, `a`, nested `svg`, `defs`, `symbol`), `use`, `switch`,
//! and what each element that is not geometry is reported as.

use std::collections::HashMap;
use std::str::FromStr;

use glam::{DAffine2, DVec2};

use super::report::ImportReport;
use super::transform::{parse_view_box, svg_transform, viewbox_map};
use super::units::Axis;
use super::{SVG_NS, XLINK_NS};
use crate::app::document::CurveItem;

/// Deepest nesting of `use` references (a cycle is detected before this).
const MAX_USE_DEPTH: usize = 32;

#[derive(Clone)]
pub(super) struct State {
    /// User space of the element → document.
    pub(super) ctm: DAffine2,
    /// Current viewport size in user units (for % lengths).
    pub(super) viewport: DVec2,
    /// Inherited `visibility: hidden`.
    pub(super) hidden: bool,
    /// Name prefix from enclosing `use` elements.
    pub(super) prefix: String,
}

pub(super) struct Walker<'a, 'input> {
    pub(super) ids: HashMap<&'a str, roxmltree::Node<'a, 'input>>,
    pub(super) report: ImportReport,
    pub(super) curves: Vec<CurveItem>,
    /// Absolute tolerance in document units.
    pub(super) tol: f64,
    /// [`ImportOptions::exact_arcs`].
    pub(super) exact_arcs: bool,
    pub(super) use_stack: Vec<roxmltree::NodeId>,
    pub(super) counters: HashMap<String, usize>,
    pub(super) em_used: bool,
}

pub(super) fn qualified_name(n: &roxmltree::Node) -> String {
    let tag = n.tag_name();
    match tag.namespace() {
        Some(SVG_NS) | None => tag.name().to_string(),
        Some(ns) => match n.lookup_prefix(ns) {
            Some(p) if !p.is_empty() => format!("{p}:{}", tag.name()),
            _ => format!("{{{ns}}}{}", tag.name()),
        },
    }
}

/// A property from the `style` attribute or the presentation attribute.
pub(super) fn property<'a>(n: &roxmltree::Node<'a, '_>, name: &str) -> Option<String> {
    if let Some(style) = n.attribute("style") {
        for decl in style.split(';') {
            if let Some((k, v)) = decl.split_once(':')
                && k.trim() == name
            {
                return Some(v.trim().trim_end_matches("!important").trim().to_string());
            }
        }
    }
    n.attribute(name).map(|s| s.trim().to_string())
}

impl<'a, 'input> Walker<'a, 'input> {
    pub(super) fn name_for(&mut self, n: &roxmltree::Node, st: &State) -> String {
        let base = match n.attribute("id") {
            Some(id) => id.to_string(),
            None => {
                let tag = n.tag_name().name().to_string();
                let k = self.counters.entry(tag.clone()).or_insert(0);
                *k += 1;
                format!("{tag} {k}")
            }
        };
        if st.prefix.is_empty() {
            base
        } else {
            format!("{}/{}", st.prefix, base)
        }
    }

    pub(super) fn children(&mut self, n: roxmltree::Node<'a, 'input>, st: &State) {
        for c in n.children() {
            if c.is_element() {
                self.element(c, st);
            }
        }
    }

    pub(super) fn element(&mut self, n: roxmltree::Node<'a, 'input>, parent: &State) {
        let name = qualified_name(&n);
        let id = n.attribute("id");
        if n.tag_name().namespace() != Some(SVG_NS) {
            self.report.skip(
                &name,
                id,
                "element outside the SVG namespace (editor or application data): no geometry",
            );
            return;
        }
        if property(&n, "display").as_deref() == Some("none") {
            self.report.skip(&name, id, "display: none (not rendered)");
            return;
        }
        let mut st = parent.clone();
        if let Some(t) = n.attribute("transform") {
            match svgtypes::Transform::from_str(t) {
                Ok(t) => st.ctm = parent.ctm * svg_transform(t),
                Err(e) => {
                    self.report.skip(
                        &name,
                        id,
                        format!("invalid transform \"{t}\" ({e}): the element is not rendered"),
                    );
                    return;
                }
            }
        }
        match property(&n, "visibility").as_deref() {
            Some("hidden") | Some("collapse") => st.hidden = true,
            Some("visible") => st.hidden = false,
            _ => {}
        }
        let tag = n.tag_name().name();
        match tag {
            "g" | "a" => self.children(n, &st),
            "switch" => {
                let mut first = true;
                for c in n.children().filter(|c| c.is_element()) {
                    if first {
                        self.element(c, &st);
                        first = false;
                    } else {
                        self.report.skip(
                            &qualified_name(&c),
                            c.attribute("id"),
                            "alternative of a <switch> after the first: not rendered",
                        );
                    }
                }
            }
            "svg" => self.nested_svg(n, &st, None),
            "use" => self.use_element(n, &st),
            "path" | "rect" | "circle" | "ellipse" | "line" | "polyline" | "polygon" => {
                for attr in ["clip-path", "mask", "filter"] {
                    if let Some(v) = property(&n, attr)
                        && v != "none"
                    {
                        self.report.skip(
                            &name,
                            id,
                            format!("{attr}={v} ignored: geometry imported without it"),
                        );
                    }
                }
                self.shape(n, &st)
            }
            "defs" => {
                for c in n.children().filter(|c| c.is_element()) {
                    self.undrawn(c, "inside <defs>");
                }
            }
            "symbol" => self.report.skip(
                &name,
                id,
                "symbol: not drawn directly (imported where a <use> references it)",
            ),
            "linearGradient" | "radialGradient" | "pattern" => {
                self.report.skip(&name, id, "paint server (fill/stroke style): no geometry")
            }
            "filter" => self.report.skip(&name, id, "filter effect: not imported"),
            "clipPath" | "mask" => self
                .report
                .skip(&name, id, "clipping path / mask: not drawn, not applied"),
            "marker" => self.report.skip(&name, id, "marker: not drawn"),
            "text" | "tspan" | "textPath" => {
                self.report.skip(&name, id, "text is not imported (convert it to paths first)")
            }
            "image" => self.report.skip(&name, id, "raster image: not imported"),
            "foreignObject" => self.report.skip(&name, id, "foreign object: not imported"),
            "style" => self.report.skip(
                &name,
                id,
                "style sheet: not applied (only style attributes and presentation attributes are read)",
            ),
            "script" => self.report.skip(&name, id, "script: not run"),
            "metadata" | "title" | "desc" => {
                self.report.skip(&name, id, "metadata: no geometry")
            }
            _ => self.report.skip(&name, id, "element not supported: not imported"),
        }
    }

    /// Reports an element that is not rendered where it stands (children of `<defs>`).
    fn undrawn(&mut self, n: roxmltree::Node<'a, 'input>, wher: &str) {
        let name = qualified_name(&n);
        let id = n.attribute("id");
        let reason = match n.tag_name().name() {
            "linearGradient" | "radialGradient" | "pattern" => {
                "paint server (fill/stroke style): no geometry"
            }
            "filter" => "filter effect: not imported",
            "clipPath" | "mask" => "clipping path / mask: not drawn, not applied",
            "marker" => "marker: not drawn",
            "style" => "style sheet: not applied",
            "text" => "text is not imported",
            _ => "not drawn directly (imported where a <use> references it)",
        };
        self.report.skip(&name, id, format!("{wher}: {reason}"));
    }

    /// A nested `<svg>` (or a `<symbol>` instanced by `<use>`): a new viewport.
    fn nested_svg(&mut self, n: roxmltree::Node<'a, 'input>, st: &State, size: Option<(f64, f64)>) {
        let x = self.length(&n, "x", Axis::X, st, 0.0);
        let y = self.length(&n, "y", Axis::Y, st, 0.0);
        let (mut w, mut h) = (
            self.length(&n, "width", Axis::X, st, st.viewport.x),
            self.length(&n, "height", Axis::Y, st, st.viewport.y),
        );
        if let Some((uw, uh)) = size {
            w = uw;
            h = uh;
        }
        if !(w > 0.0 && h > 0.0) {
            self.report.skip(
                &qualified_name(&n),
                n.attribute("id"),
                "viewport of zero width or height: not rendered",
            );
            return;
        }
        let mut inner = st.clone();
        let par = n
            .attribute("preserveAspectRatio")
            .and_then(|s| svgtypes::AspectRatio::from_str(s).ok())
            .unwrap_or_default();
        match n.attribute("viewBox").and_then(parse_view_box) {
            Some(vb) => {
                inner.ctm = st.ctm * viewbox_map(vb, par, x, y, w, h);
                inner.viewport = DVec2::new(vb[2], vb[3]);
            }
            None => {
                inner.ctm = st.ctm * DAffine2::from_translation(DVec2::new(x, y));
                inner.viewport = DVec2::new(w, h);
            }
        }
        self.report.notes.push(format!(
            "nested viewport <{}>{}: content imported unclipped",
            n.tag_name().name(),
            n.attribute("id")
                .map(|i| format!(" id=\"{i}\""))
                .unwrap_or_default()
        ));
        self.children(n, &inner);
    }

    fn use_element(&mut self, n: roxmltree::Node<'a, 'input>, st: &State) {
        let name = qualified_name(&n);
        let id = n.attribute("id");
        let href = n
            .attribute((XLINK_NS, "href"))
            .or_else(|| n.attribute("href"));
        let Some(href) = href else {
            self.report
                .skip(&name, id, "use without href: nothing to draw");
            return;
        };
        let Some(target_id) = href.trim().strip_prefix('#') else {
            self.report.skip(
                &name,
                id,
                format!("reference {href} to another file: not followed"),
            );
            return;
        };
        let Some(&target) = self.ids.get(target_id) else {
            self.report
                .skip(&name, id, format!("reference #{target_id} not found"));
            return;
        };
        if self.use_stack.contains(&target.id()) || self.use_stack.len() >= MAX_USE_DEPTH {
            self.report.skip(
                &name,
                id,
                format!("reference #{target_id} is circular: not drawn"),
            );
            return;
        }
        let x = self.length(&n, "x", Axis::X, st, 0.0);
        let y = self.length(&n, "y", Axis::Y, st, 0.0);
        let mut inner = st.clone();
        inner.ctm = st.ctm * DAffine2::from_translation(DVec2::new(x, y));
        let label = id
            .map(str::to_string)
            .unwrap_or_else(|| format!("use→{target_id}"));
        inner.prefix = if st.prefix.is_empty() {
            label
        } else {
            format!("{}/{}", st.prefix, label)
        };
        self.use_stack.push(target.id());
        let tag = target.tag_name().name();
        if target.tag_name().namespace() == Some(SVG_NS) && (tag == "symbol" || tag == "svg") {
            if property(&target, "display").as_deref() == Some("none") && tag == "svg" {
                self.report
                    .skip(tag, Some(target_id), "display: none (not rendered)");
            } else {
                let w = n
                    .attribute("width")
                    .map(|_| self.length(&n, "width", Axis::X, st, 0.0));
                let h = n
                    .attribute("height")
                    .map(|_| self.length(&n, "height", Axis::Y, st, 0.0));
                let size = match (w, h) {
                    (None, None) if tag == "svg" => None,
                    _ => Some((
                        w.unwrap_or_else(|| {
                            self.length(&target, "width", Axis::X, st, st.viewport.x)
                        }),
                        h.unwrap_or_else(|| {
                            self.length(&target, "height", Axis::Y, st, st.viewport.y)
                        }),
                    )),
                };
                let mut s2 = inner.clone();
                if let Some(t) = target.attribute("transform").filter(|_| tag == "symbol")
                    && let Ok(t) = svgtypes::Transform::from_str(t)
                {
                    s2.ctm = inner.ctm * svg_transform(t);
                }
                self.nested_svg(target, &s2, size);
            }
        } else {
            self.element(target, &inner);
        }
        self.use_stack.pop();
    }
}

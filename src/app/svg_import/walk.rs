//! The element walk: structure (`g`, `a`, nested `svg`, `defs`, `symbol`), `use`, `switch` and
//! conditional processing, and what each element that is not geometry is reported as.
//!
//! The walk keeps its own stack of pending elements (a `Vec` on the heap), so the depth of the
//! input's nesting costs memory, never the thread's stack: 100 000 nested groups import like
//! one. `use` elements are expanded in place; a reference that would contain itself is not drawn
//! (browsers draw none of a recursive reference), and the number of elements instanced through
//! `use` is bounded ([`MAX_USE_INSTANCES`]) so that a file of references to references cannot
//! expand exponentially.

use std::collections::{BTreeSet, HashMap};
use std::rc::Rc;
use std::str::FromStr;

use glam::{DAffine2, DVec2};

use super::conditional::{self, ConditionFailed};
use super::report::ImportReport;
use super::transform::{
    CssContext, parse_css_transform, parse_transform_origin, parse_view_box, svg_transform,
    viewbox_map,
};
use super::units::Axis;
use super::{SVG_NS, XLINK_NS};
use crate::app::document::CurveItem;

/// Most elements instanced through `use` in one import (each element of a referenced subtree
/// counts once per instance). Beyond it the remaining references are not expanded, and the
/// report says so: a file of nested references (each `use` of a group of two `use`s of the
/// previous group...) would otherwise expand to 2^depth copies.
pub const MAX_USE_INSTANCES: usize = 200_000;

/// The initial font size (CSS `medium`, browsers' default): 16 px.
pub(super) const INITIAL_FONT_SIZE: f64 = 16.0;

#[derive(Clone)]
pub(super) struct State {
    /// User space of the element → document.
    pub(super) ctm: DAffine2,
    /// Current viewport size in user units (for % lengths).
    pub(super) viewport: DVec2,
    /// Inherited `visibility: hidden`.
    pub(super) hidden: bool,
    /// The enclosing `use` elements' labels, innermost first (shared: cloning a state is O(1)
    /// however deep the references nest).
    pub(super) prefix: Option<Rc<Label>>,
    /// Computed `font-size` in user units (for em and ex lengths).
    pub(super) font_size: f64,
}

/// One `use` label of a curve's name, with the labels of the `use` elements around it.
#[derive(Debug)]
pub(super) struct Label {
    text: String,
    outer: Option<Rc<Label>>,
    /// Labels from the outermost to this one.
    depth: usize,
    /// The outermost [`NAME_LABELS`]/2 labels, joined ("u1/u2/u3/").
    head: Rc<str>,
}

/// Most `use` labels a curve's name shows: the outermost and the innermost halves, with the
/// count of those left out between them, so that a name costs O(1) however deep the references
/// nest.
const NAME_LABELS: usize = 6;

impl Label {
    fn new(text: String, outer: Option<Rc<Label>>) -> Self {
        let depth = outer.as_ref().map_or(0, |l| l.depth) + 1;
        let head: Rc<str> = match &outer {
            Some(o) if depth > NAME_LABELS / 2 => o.head.clone(),
            Some(o) => format!("{}{text}/", o.head).into(),
            None => format!("{text}/").into(),
        };
        Label {
            text,
            outer,
            depth,
            head,
        }
    }
}

impl Drop for Label {
    /// Drops the chain of outer labels iteratively (a recursive drop of 100 000 nested labels
    /// would overflow the stack).
    fn drop(&mut self) {
        let mut next = self.outer.take();
        while let Some(rc) = next {
            next = match Rc::try_unwrap(rc) {
                Ok(mut l) => l.outer.take(),
                Err(_) => None,
            };
        }
    }
}

/// The name prefix of the `use` labels, outermost first ("u1/u2/").
fn prefix_text(p: &Option<Rc<Label>>) -> String {
    let Some(l) = p else {
        return String::new();
    };
    let inner = if l.depth <= NAME_LABELS {
        l.depth - (l.depth.min(NAME_LABELS / 2))
    } else {
        NAME_LABELS / 2
    };
    // The innermost `inner` labels, innermost first.
    let mut tail = Vec::with_capacity(inner);
    let mut cur = Some(l);
    for _ in 0..inner {
        if let Some(c) = cur {
            tail.push(c.text.as_str());
            cur = c.outer.as_ref();
        }
    }
    let mut out = l.head.to_string();
    if l.depth > NAME_LABELS {
        out.push_str(&format!("…({})…/", l.depth - NAME_LABELS));
    }
    for t in tail.iter().rev() {
        out.push_str(t);
        out.push('/');
    }
    out
}

/// The width and height a `use` gives the `symbol` or `svg` it instances (where it states them).
#[derive(Clone, Copy, Default)]
pub(super) struct UseSize {
    width: Option<f64>,
    height: Option<f64>,
}

/// A pending step of the walk.
enum Task<'a, 'input> {
    /// Walk an element with its parent's state (`Some`: as the target of a `use`).
    Element(roxmltree::Node<'a, 'input>, State, Option<UseSize>),
    /// The content of the innermost `use` is done.
    EndUse,
}

pub(super) struct Walker<'a, 'input> {
    pub(super) ids: HashMap<&'a str, roxmltree::Node<'a, 'input>>,
    pub(super) report: ImportReport,
    pub(super) curves: Vec<CurveItem>,
    /// Absolute tolerance in document units.
    pub(super) tol: f64,
    /// [`super::ImportOptions::exact_arcs`].
    pub(super) exact_arcs: bool,
    /// The `use` elements whose content is being walked, outermost first, and their node ids.
    use_chain: Vec<roxmltree::Node<'a, 'input>>,
    use_chain_ids: BTreeSet<u32>,
    /// [`subtree_end`] of the `use` targets met so far.
    subtree_ends: HashMap<u32, u32>,
    /// Nested viewports (`svg`, instanced `symbol`) walked.
    nested_viewports: usize,
    /// Elements instanced through `use` so far.
    use_instances: usize,
    pub(super) counters: HashMap<String, usize>,
    /// An `ex` length was resolved (taken as half the font size).
    pub(super) ex_used: bool,
    /// `requiredFeatures` was met (and ignored).
    features_seen: bool,
    /// The root `<svg>` has no namespace: elements without one are read as SVG.
    no_namespace: bool,
    tasks: Vec<Task<'a, 'input>>,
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

/// A property from the `style` attribute (its last declaration of that name, as CSS cascades)
/// or else the presentation attribute.
pub(super) fn property<'a>(n: &roxmltree::Node<'a, '_>, name: &str) -> Option<String> {
    style_declaration(n, name).or_else(|| n.attribute(name).map(|s| s.trim().to_string()))
}

/// A declaration of the `style` attribute only (the last of that name), `!important` removed.
pub(super) fn style_declaration(n: &roxmltree::Node, name: &str) -> Option<String> {
    let style = n.attribute("style")?;
    style.split(';').rev().find_map(|decl| {
        let (k, v) = decl.split_once(':')?;
        (k.trim() == name).then(|| v.trim().trim_end_matches("!important").trim().to_string())
    })
}

/// The id of the first node after `n`'s subtree (node ids follow document order, and a subtree
/// is a contiguous run of them), `u32::MAX` when the subtree runs to the end.
fn subtree_end(n: roxmltree::Node) -> u32 {
    std::iter::successors(Some(n), |a| a.parent())
        .find_map(|a| a.next_sibling())
        .map_or(u32::MAX, |s| s.id().get())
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
        format!("{}{base}", prefix_text(&st.prefix))
    }

    /// A walker for a document (`no_namespace`: the root `<svg>` has no namespace).
    pub(super) fn new(
        ids: HashMap<&'a str, roxmltree::Node<'a, 'input>>,
        exact_arcs: bool,
        no_namespace: bool,
    ) -> Self {
        Walker {
            ids,
            report: ImportReport::default(),
            curves: Vec::new(),
            tol: 0.0,
            exact_arcs,
            use_chain: Vec::new(),
            use_chain_ids: BTreeSet::new(),
            subtree_ends: HashMap::new(),
            nested_viewports: 0,
            use_instances: 0,
            counters: HashMap::new(),
            ex_used: false,
            features_seen: false,
            no_namespace,
            tasks: Vec::new(),
        }
    }

    /// Whether an element is an SVG element (in the SVG namespace; or in none, where the root
    /// has none).
    pub(super) fn is_svg(&self, n: &roxmltree::Node) -> bool {
        match n.tag_name().namespace() {
            Some(ns) => ns == SVG_NS,
            None => self.no_namespace,
        }
    }

    /// Walks the children of the root element, depth first, in document order.
    pub(super) fn walk(&mut self, root: roxmltree::Node<'a, 'input>, st: &State) {
        self.children(root, st);
        while let Some(task) = self.tasks.pop() {
            match task {
                Task::Element(n, st, size) => self.element(n, &st, size),
                Task::EndUse => {
                    if let Some(u) = self.use_chain.pop() {
                        self.use_chain_ids.remove(&u.id().get());
                    }
                }
            }
        }
        if self.nested_viewports > 0 {
            self.report.notes.push(format!(
                "{} nested viewport(s) (svg, or symbol through use): content imported unclipped",
                self.nested_viewports
            ));
        }
        if self.features_seen {
            self.report.notes.push(
                "requiredFeatures ignored (SVG 2 removed it; browsers treat it as passing)"
                    .to_string(),
            );
        }
    }

    /// Schedules the element children of `n` (first child walked first).
    fn children(&mut self, n: roxmltree::Node<'a, 'input>, st: &State) {
        for c in n.children().rev().filter(|c| c.is_element()) {
            self.tasks.push(Task::Element(c, st.clone(), None));
        }
    }

    /// Walks one element (`size`: it is the target of a `use`, with the size the `use` gives).
    fn element(&mut self, n: roxmltree::Node<'a, 'input>, parent: &State, size: Option<UseSize>) {
        let name = qualified_name(&n);
        let id = n.attribute("id");
        if !self.use_chain.is_empty() {
            self.use_instances += 1;
            if self.use_instances == MAX_USE_INSTANCES + 1 {
                self.report.skip(
                    &name,
                    id,
                    format!(
                        "more than {MAX_USE_INSTANCES} elements instanced through <use>: this \
                         and the remaining instances are not drawn"
                    ),
                );
            }
            if self.use_instances > MAX_USE_INSTANCES {
                return;
            }
        }
        if !self.is_svg(&n) {
            self.report.skip(
                &name,
                id,
                "element outside the SVG namespace (editor or application data): no geometry",
            );
            return;
        }
        if let Err(c) = self.conditions(&n) {
            self.report.skip(&name, id, format!("{c}: not rendered"));
            return;
        }
        // (A symbol is instanced whatever its own display, as browsers do.)
        let instanced_symbol = size.is_some() && n.tag_name().name() == "symbol";
        if !instanced_symbol && property(&n, "display").as_deref() == Some("none") {
            self.report.skip(&name, id, "display: none (not rendered)");
            return;
        }
        let mut st = parent.clone();
        st.font_size = self.font_size(&n, parent);
        let Some(t) = self.element_transform(&n, &st) else {
            return;
        };
        st.ctm = parent.ctm * t;
        match property(&n, "visibility").as_deref() {
            Some("hidden") | Some("collapse") => st.hidden = true,
            Some("visible") => st.hidden = false,
            _ => {}
        }
        let tag = n.tag_name().name();
        match tag {
            "g" | "a" => self.children(n, &st),
            "switch" => self.switch(n, &st),
            "svg" => self.nested_svg(n, &st, size),
            "symbol" if size.is_some() => self.nested_svg(n, &st, size),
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

    /// Conditional processing of an element ([`conditional::evaluate`]), noting
    /// `requiredFeatures` (ignored).
    fn conditions(&mut self, n: &roxmltree::Node) -> Result<(), ConditionFailed> {
        if n.has_attribute("requiredFeatures") {
            self.features_seen = true;
        }
        conditional::evaluate(n)
    }

    /// The element's own transform: the CSS `transform` of its `style` where that is valid (it
    /// overrides the attribute), else the `transform` attribute where that is valid (an invalid
    /// one is ignored, as SVG says: the element is drawn untransformed), about its
    /// `transform-origin`. `None` (reported) where the element's user space becomes singular or
    /// overflows: nothing of it can be drawn.
    fn element_transform(&mut self, n: &roxmltree::Node, st: &State) -> Option<DAffine2> {
        let name = qualified_name(n);
        let id = n.attribute("id");
        let cx = CssContext {
            font_size: st.font_size,
            viewport: st.viewport,
        };
        let mut t = None;
        if let Some(v) = style_declaration(n, "transform") {
            match parse_css_transform(&v, &cx) {
                Ok(m) => t = Some(m),
                Err(e) => self.report.skip(
                    &name,
                    id,
                    format!(
                        "style transform \"{v}\" is not a valid CSS transform ({e}): the \
                         declaration is ignored"
                    ),
                ),
            }
        }
        if t.is_none()
            && let Some(a) = n.attribute("transform")
        {
            match svgtypes::Transform::from_str(a) {
                Ok(m) => t = Some(svg_transform(m)),
                Err(e) => self.report.skip(
                    &name,
                    id,
                    format!(
                        "invalid transform attribute \"{a}\" ({e}): ignored, the element is \
                         drawn untransformed (SVG: an invalid attribute is as if not given)"
                    ),
                ),
            }
        }
        let mut t = t.unwrap_or(DAffine2::IDENTITY);
        if t != DAffine2::IDENTITY
            && let Some(o) = property(n, "transform-origin")
        {
            match parse_transform_origin(&o, &cx) {
                Some(p) => {
                    t = DAffine2::from_translation(p) * t * DAffine2::from_translation(-p);
                }
                None => self.report.skip(
                    &name,
                    id,
                    format!("transform-origin \"{o}\" is not valid: ignored (origin 0 0)"),
                ),
            }
        }
        let ctm = st.ctm * t;
        let det = ctm.matrix2.determinant();
        if !(det.is_finite() && ctm.translation.is_finite()) {
            self.report.skip(
                &name,
                id,
                "its transforms overflow (coordinates beyond f64): nothing imported",
            );
            return None;
        }
        if det == 0.0 {
            self.report.skip(
                &name,
                id,
                "its transform is singular (determinant 0: the element collapses onto a line or \
                 a point, browsers draw nothing): nothing imported",
            );
            return None;
        }
        Some(t)
    }

    /// A `<switch>`: the first direct child that is an SVG element a switch can choose and that
    /// passes conditional processing is walked; every other child is reported.
    fn switch(&mut self, n: roxmltree::Node<'a, 'input>, st: &State) {
        let mut chosen = None;
        for c in n.children().filter(|c| c.is_element()) {
            let name = qualified_name(&c);
            let id = c.attribute("id");
            if chosen.is_some() {
                self.report.skip(
                    &name,
                    id,
                    "alternative of a <switch> after the chosen one: not rendered",
                );
                continue;
            }
            if !self.is_svg(&c) || !conditional::switch_candidate(c.tag_name().name()) {
                self.report.skip(
                    &name,
                    id,
                    "not an element a <switch> can choose (outside SVG or not rendered): skipped",
                );
                continue;
            }
            match self.conditions(&c) {
                Ok(()) => chosen = Some(c),
                Err(e) => self
                    .report
                    .skip(&name, id, format!("{e}: not chosen by the <switch>")),
            }
        }
        if let Some(c) = chosen {
            self.tasks.push(Task::Element(c, st.clone(), None));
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

    /// A nested `<svg>` (or a `<symbol>` instanced by `<use>`): a new viewport. `st` is the
    /// element's own state (its transform applied); `size` the `use`'s width and height.
    fn nested_svg(&mut self, n: roxmltree::Node<'a, 'input>, st: &State, size: Option<UseSize>) {
        let x = self.length(&n, "x", Axis::X, st, 0.0);
        let y = self.length(&n, "y", Axis::Y, st, 0.0);
        let size = size.unwrap_or_default();
        // A use's width/height override the element's; `symbol` and `svg` default to 100%.
        let w = match size.width {
            Some(w) => w,
            None => self.length(&n, "width", Axis::X, st, st.viewport.x),
        };
        let h = match size.height {
            Some(h) => h,
            None => self.length(&n, "height", Axis::Y, st, st.viewport.y),
        };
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
        self.nested_viewports += 1;
        self.children(n, &inner);
    }

    /// A `use`: its target is walked in place, translated by (x, y), unless the reference is
    /// recursive — the target contains this `use` or a `use` whose content is being walked (so
    /// drawing it would draw itself) — in which case nothing of it is drawn.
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
        // The target's subtree is the run of node ids [a, b).
        let a = target.id().get();
        let b = *self
            .subtree_ends
            .entry(a)
            .or_insert_with(|| subtree_end(target));
        let inside = |id: u32| a <= id && id < b;
        if inside(n.id().get()) || self.use_chain_ids.range(a..b).next().is_some() {
            self.report.skip(
                &name,
                id,
                format!("reference #{target_id} is recursive (it contains this <use>): not drawn"),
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
        inner.prefix = Some(Rc::new(Label::new(label, st.prefix.clone())));
        let dim = |w: &mut Self, attr: &str, axis: Axis| {
            n.attribute(attr).map(|_| w.length(&n, attr, axis, st, 0.0))
        };
        let size = UseSize {
            width: dim(self, "width", Axis::X),
            height: dim(self, "height", Axis::Y),
        };
        self.use_chain.push(n);
        self.use_chain_ids.insert(n.id().get());
        self.tasks.push(Task::EndUse);
        self.tasks.push(Task::Element(target, inner, Some(size)));
    }
}

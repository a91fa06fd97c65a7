//! SVG export of curves and overlay layers as plain geometry.
//!
//! Exact primitives wherever SVG has them: line segments `L`, quadratic `Q` and cubic `C`
//! Bézier segments, elliptic arcs `A` (a conic arc that is an ellipse), parabolic arcs as their
//! exact `Q`, the uniform quadratic B-spline as its exact chain of `Q` between edge midpoints.
//! Bézier curves of degree > 3, formula curves and hyperbolic arcs become cubic Hermite pieces
//! (end points and end tangents of the curve) split in halves until the deviation sampled at 16
//! parameters per piece is ≤ ε = tolerance × size (size: diagonal of the content's bounding box;
//! default tolerance 1e-4); a comment in the file states the parameters and counts.
//!
//! Coordinates: the document is y-up; with [`ExportOptions::flip_y`] (default) a document point
//! (x, y) is written as (x, −y), the convention of [`super::svg_import`]. Numbers go through
//! [`super::numfmt`] (shortest round-trip, or a number of significant digits).

use std::fmt::Write as _;

use glam::{DMat2, DVec2};

use super::document::Document;
use super::numfmt::{NonFiniteNumber, Precision, write_number};
use crate::geom::conic::ConicParam;
use crate::geom::conic_arc::{ConicArc, RationalQuad};
use crate::geom::conic_path::ConicPiece;
use crate::geom::conic_spline::{ArcType, SplineArc};
use crate::geom::{AnyCurve, Bezier, ParamCurve};

/// Default approximation tolerance relative to the content size.
pub const DEFAULT_EXPORT_TOLERANCE: f64 = 1e-4;

/// Deepest halving of one piece in the cubic approximation (2^24 pieces at most per curve).
const MAX_SPLIT_DEPTH: u32 = 24;

/// An sRGB colour with opacity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Colour {
    /// Red, green, blue (0–255).
    pub rgb: [u8; 3],
    /// Opacity 0–1.
    pub alpha: f64,
}

impl Colour {
    /// Opaque black.
    pub const BLACK: Colour = Colour {
        rgb: [0, 0, 0],
        alpha: 1.0,
    };
}

/// How a layer is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Style {
    /// Stroke colour.
    pub stroke: Colour,
    /// Stroke width in output pixels (converted to user units with the file's scale).
    pub width_px: f64,
    /// Fill colour (`None`: no fill).
    pub fill: Option<Colour>,
}

impl Default for Style {
    fn default() -> Self {
        Self {
            stroke: Colour::BLACK,
            width_px: 1.0,
            fill: None,
        }
    }
}

/// One piece of geometry to export (document coordinates).
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// A document curve (paths exactly; degree > 3 and formula curves approximated).
    Curve(AnyCurve),
    /// A polyline (the affine arc length polyline, an evolute polygon…).
    Polyline {
        /// Vertices.
        points: Vec<DVec2>,
        /// Add the closing edge.
        closed: bool,
    },
    /// The uniform quadratic B-spline of control points d_0…d_m: the exact chain of quadratic
    /// Béziers (mid(d_i, d_{i+1}), d_{i+1}, mid(d_{i+1}, d_{i+2})); closed: indices cyclic.
    QuadBSpline {
        /// Control points (at least 3).
        control: Vec<DVec2>,
        /// Cyclic.
        closed: bool,
    },
    /// An arc θ ∈ [θ0, θ1] of a parametrised conic (ellipse → `A`, parabola → `Q`,
    /// hyperbola → cubics within the tolerance).
    ConicArc {
        /// The conic.
        param: ConicParam,
        /// Start parameter.
        theta0: f64,
        /// End parameter.
        theta1: f64,
    },
    /// Separate line segments (comb teeth, normals).
    Segments(Vec<[DVec2; 2]>),
    /// A parabolic or conic spline (Ghosh–Petitjean–Vegter): lines `L`, parabolic arcs their
    /// exact `Q`, elliptic arcs `A`, hyperbolic arcs quadratic Béziers within `hyperbola_tol`
    /// (absolute; the rational quadratic halved until each half taken with weight 1 is that close).
    Spline {
        /// The arcs, in order.
        arcs: Vec<SplineArc>,
        /// Absolute tolerance for the hyperbolic arcs' quadratics (ε/10 of the fit).
        hyperbola_tol: f64,
    },
}

/// A named group of geometry with one style.
#[derive(Debug, Clone, PartialEq)]
pub struct Layer {
    /// Name (written as the group's `id`, sanitised, and in a comment).
    pub name: String,
    /// Style.
    pub style: Style,
    /// The geometry.
    pub items: Vec<Geometry>,
}

/// Export options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExportOptions {
    /// Number formatting.
    pub precision: Precision,
    /// Approximation tolerance relative to the content size.
    pub tolerance: f64,
    /// Write document (x, y) as (x, −y).
    pub flip_y: bool,
    /// Margin around the content, relative to its larger side (the viewBox fits the content).
    pub margin: f64,
    /// An explicit viewBox (x, y, width, height) in output coordinates instead of the fitted one.
    pub view_box: Option<[f64; 4]>,
    /// Output width in pixels (height follows the viewBox's aspect).
    pub width_px: f64,
}

impl Default for ExportOptions {
    fn default() -> Self {
        Self {
            precision: Precision::Shortest,
            tolerance: DEFAULT_EXPORT_TOLERANCE,
            flip_y: true,
            margin: 0.02,
            view_box: None,
            width_px: 800.0,
        }
    }
}

/// What the export did.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ExportStats {
    /// `<path>` elements written.
    pub paths: usize,
    /// Bézier curves of degree > 3 approximated.
    pub high_degree: usize,
    /// Formula curves approximated.
    pub formulas: usize,
    /// Hyperbolic arcs approximated.
    pub hyperbolic: usize,
    /// Cubics written for those approximations.
    pub approx_cubics: usize,
    /// Largest sampled deviation of an approximation (document units).
    pub max_deviation: f64,
    /// The absolute tolerance ε (document units).
    pub epsilon: f64,
    /// The content size (bounding-box diagonal, document units).
    pub size: f64,
    /// The viewBox written.
    pub view_box: [f64; 4],
}

/// Why an export failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExportError {
    /// Nothing to export.
    #[error("nothing to export: no geometry in the chosen layers")]
    Empty,
    /// A non-finite number.
    #[error("{0}")]
    NonFinite(#[from] NonFiniteNumber),
    /// Bad input (option or geometry).
    #[error("{0}")]
    Invalid(#[from] InvalidExport),
    /// The approximation did not reach the tolerance.
    #[error("cannot approximate {what} within ε = {eps:e}")]
    NoConvergence {
        /// Which item.
        what: String,
        /// The tolerance.
        eps: f64,
    },
}

/// What is wrong with an export's options or geometry.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InvalidExport {
    /// An option (or a tolerance) outside its range.
    #[error("{name} must be {allowed}, got {value}")]
    Option {
        /// The option.
        name: &'static str,
        /// Its range in words.
        allowed: &'static str,
        /// The value given.
        value: f64,
    },
    /// A conic arc's parameter range that is not finite or empty.
    #[error("conic arc parameters {th0}..{th1} must be finite and different")]
    ConicArcParams {
        /// Start.
        th0: f64,
        /// End.
        th1: f64,
    },
    /// Geometry with too few points.
    #[error("{what} needs {needed} {items}, got {got}")]
    TooFew {
        /// The geometry, e.g. "a polyline".
        what: &'static str,
        /// Its items, e.g. "points".
        items: &'static str,
        /// How many it needs.
        needed: usize,
        /// How many it has.
        got: usize,
    },
    /// A viewBox that is not finite or has no area.
    #[error("invalid viewBox {0:?}")]
    ViewBox([f64; 4]),
    /// A layer's stroke width that is negative or not a number.
    #[error("layer {layer}: stroke width {width} is not a non-negative number")]
    StrokeWidth {
        /// The layer's name.
        layer: String,
        /// The width given.
        width: f64,
    },
}

/// The visible curves of a document as one layer.
pub fn document_layer(doc: &Document, style: Style) -> Layer {
    Layer {
        name: "curves".into(),
        style,
        items: doc
            .curves
            .iter()
            .filter(|c| c.visible)
            .map(|c| Geometry::Curve(c.curve.clone()))
            .collect(),
    }
}

/// One output primitive in document coordinates.
#[derive(Debug, Clone, Copy)]
enum Prim {
    Move(DVec2),
    Line(DVec2),
    Quad(DVec2, DVec2),
    Cubic(DVec2, DVec2, DVec2),
    /// Arc (radii, rotation in degrees in *output* coordinates, large, sweep, end).
    Arc(DVec2, f64, bool, bool, DVec2),
    Close,
}

struct Builder<'o> {
    opts: &'o ExportOptions,
    eps: f64,
    stats: ExportStats,
}

/// Cubic Hermite pieces of f on [a, b] with |H(u) − f(t)| ≤ eps at 16 samples per piece.
fn hermite_cubics(
    f: &dyn Fn(f64) -> (DVec2, DVec2),
    a: f64,
    b: f64,
    eps: f64,
    out: &mut Vec<[DVec2; 4]>,
    max_dev: &mut f64,
    depth: u32,
) -> bool {
    let (p0, d0) = f(a);
    let (p3, d3) = f(b);
    let h = (b - a) / 3.0;
    let c = [p0, p0 + d0 * h, p3 - d3 * h, p3];
    if !c.iter().all(|p| p.is_finite()) {
        return false;
    }
    let mut dev: f64 = 0.0;
    for k in 1..16 {
        let u = k as f64 / 16.0;
        let q = crate::geom::bezier::de_casteljau(&c, u);
        let (p, _) = f(a + u * (b - a));
        dev = dev.max((q - p).length());
    }
    if dev <= eps {
        *max_dev = max_dev.max(dev);
        out.push(c);
        return true;
    }
    if depth >= MAX_SPLIT_DEPTH {
        return false;
    }
    let m = 0.5 * (a + b);
    hermite_cubics(f, a, m, eps, out, max_dev, depth + 1)
        && hermite_cubics(f, m, b, eps, out, max_dev, depth + 1)
}

impl Builder<'_> {
    fn approx(
        &mut self,
        what: &str,
        f: &dyn Fn(f64) -> (DVec2, DVec2),
        cuts: &[f64],
        prims: &mut Vec<Prim>,
    ) -> Result<(), ExportError> {
        let mut pieces = Vec::new();
        let mut dev = 0.0;
        for w in cuts.windows(2) {
            if !hermite_cubics(f, w[0], w[1], self.eps, &mut pieces, &mut dev, 0) {
                return Err(ExportError::NoConvergence {
                    what: what.into(),
                    eps: self.eps,
                });
            }
        }
        self.stats.max_deviation = self.stats.max_deviation.max(dev);
        self.stats.approx_cubics += pieces.len();
        if let Some(first) = pieces.first() {
            prims.push(Prim::Move(first[0]));
        }
        for c in pieces {
            prims.push(Prim::Cubic(c[1], c[2], c[3]));
        }
        Ok(())
    }

    fn curve(&mut self, c: &AnyCurve, prims: &mut Vec<Prim>) -> Result<(), ExportError> {
        match c {
            AnyCurve::Path { path } => {
                let segs = path.segments();
                prims.push(Prim::Move(path.start()));
                let n = segs.len();
                for (i, s) in segs.iter().enumerate() {
                    let p = s.points();
                    let last_closing_line =
                        path.is_closed() && i + 1 == n && p.len() == 2 && n > 1 && p[0] != p[1];
                    if last_closing_line {
                        break;
                    }
                    prims.push(bezier_prim(p));
                }
                if path.is_closed() {
                    prims.push(Prim::Close);
                }
            }
            AnyCurve::Bezier { bezier } => {
                let p = bezier.points();
                if p.len() <= 4 {
                    prims.push(Prim::Move(p[0]));
                    prims.push(bezier_prim(p));
                } else {
                    self.stats.high_degree += 1;
                    let b: &Bezier = bezier;
                    let f = |u: f64| {
                        let d = b.derivs_at(u, 1);
                        (d[0], d[1])
                    };
                    // Split at least into degree pieces so every Hermite piece starts close.
                    let k = b.degree();
                    let cuts: Vec<f64> = (0..=k).map(|i| i as f64 / k as f64).collect();
                    self.approx(&format!("a Bézier curve of degree {k}"), &f, &cuts, prims)?;
                }
            }
            AnyCurve::BSpline { bspline } => {
                // Its exact chain of quadratic Béziers: from the first edge's midpoint, each
                // control point x_{i+1} to the next edge midpoint.
                let c = bspline.control();
                let mid = |i: usize| (c[i] + c[i + 1]) * 0.5;
                prims.push(Prim::Move(mid(0)));
                for i in 0..c.len() - 2 {
                    prims.push(Prim::Quad(c[i + 1], mid(i + 1)));
                }
            }
            AnyCurve::Conic { conic } => {
                // Exact where SVG can say it; hyperbolic arcs within the export tolerance.
                let pieces: Vec<ArcPiece> = conic
                    .pieces()
                    .iter()
                    .map(|p| match p {
                        ConicPiece::Line { p0, p2 } => (ArcType::Line, *p0, *p2, None),
                        ConicPiece::Arc { arc } => (p.arc_type(), arc.p0, arc.p2, Some(*arc)),
                    })
                    .collect();
                let eps = self.eps;
                self.conic_pieces(&pieces, eps, prims)?;
            }
            AnyCurve::Formula { formula } => {
                self.stats.formulas += 1;
                let (a, b) = formula.domain();
                let mut cuts = vec![a];
                let br = formula.breaks();
                let steps = 8;
                let mut pts = br.clone();
                for i in 1..steps {
                    pts.push(a + (b - a) * i as f64 / steps as f64);
                }
                pts.sort_by(f64::total_cmp);
                cuts.extend(pts.into_iter().filter(|t| *t > a && *t < b));
                cuts.push(b);
                cuts.dedup();
                let f = |t: f64| {
                    let d = formula.derivs(t, 1);
                    (d[0], d[1])
                };
                self.approx(
                    &format!("the formula curve {}", formula.formula()),
                    &f,
                    &cuts,
                    prims,
                )?;
            }
        }
        Ok(())
    }

    fn conic_arc(
        &mut self,
        param: &ConicParam,
        th0: f64,
        th1: f64,
        prims: &mut Vec<Prim>,
    ) -> Result<(), ExportError> {
        if !(th0.is_finite() && th1.is_finite()) || th0 == th1 {
            return Err(InvalidExport::ConicArcParams { th0, th1 }.into());
        }
        match *param {
            ConicParam::Ellipse { centre, u, v } => {
                let flip = if self.opts.flip_y { -1.0 } else { 1.0 };
                // Output-space matrix M' = F·[u v].
                let m = DMat2::from_cols(DVec2::new(u.x, flip * u.y), DVec2::new(v.x, flip * v.y));
                let q = m * m.transpose();
                let (l1, e1, l2, _) =
                    crate::geom::conic::sym_eigen(q.x_axis.x, q.y_axis.x, q.y_axis.y);
                let rx = l1.max(0.0).sqrt();
                let ry = l2.max(0.0).sqrt();
                let det = m.determinant();
                if ry.is_nan() || ry <= 1e-12 * rx {
                    // Degenerate (flat) ellipse: no A can represent it.
                    let _ = centre;
                    let f = |t: f64| (param.point(t), -u * t.sin() + v * t.cos());
                    return self.approx("a flat elliptic arc", &f, &[th0, th1], prims);
                }
                let rot = e1.y.atan2(e1.x).to_degrees();
                let total = th1 - th0;
                let full = std::f64::consts::TAU;
                let total = total.clamp(-full, full);
                let n = ((total.abs() / (full / 3.0)).ceil() as usize).max(1);
                prims.push(Prim::Move(param.point(th0)));
                for i in 0..n {
                    let b = if i + 1 == n {
                        th0 + total
                    } else {
                        th0 + total * (i + 1) as f64 / n as f64
                    };
                    let piece = total / n as f64;
                    let large = piece.abs() > std::f64::consts::PI;
                    let sweep = det * piece > 0.0;
                    prims.push(Prim::Arc(
                        DVec2::new(rx, ry),
                        rot,
                        large,
                        sweep,
                        param.point(b),
                    ));
                }
            }
            ConicParam::Parabola { origin, u, v } => {
                let p = |t: f64| origin + u * t + v * (t * t);
                let d = |t: f64| u + v * (2.0 * t);
                let c = p(th0) + d(th0) * ((th1 - th0) * 0.5);
                prims.push(Prim::Move(p(th0)));
                prims.push(Prim::Quad(c, p(th1)));
            }
            ConicParam::Hyperbola { centre, u, v } => {
                self.stats.hyperbolic += 1;
                let f = |t: f64| {
                    (
                        centre + u * t.cosh() + v * t.sinh(),
                        u * t.sinh() + v * t.cosh(),
                    )
                };
                let cuts: Vec<f64> = (0..=4)
                    .map(|i| th0 + (th1 - th0) * i as f64 / 4.0)
                    .collect();
                self.approx("a hyperbolic arc", &f, &cuts, prims)?;
            }
        }
        Ok(())
    }

    fn spline(
        &mut self,
        arcs: &[SplineArc],
        hyperbola_tol: f64,
        prims: &mut Vec<Prim>,
    ) -> Result<(), ExportError> {
        let pieces: Vec<ArcPiece> = arcs
            .iter()
            .map(|a| (a.arc_type, a.p0, a.p2, a.arc))
            .collect();
        self.conic_pieces(&pieces, hyperbola_tol, prims)
    }

    /// Conic arcs and lines (type, start, end, pencil form): parabolic arcs as exact `Q`,
    /// elliptic arcs as exact `A`, hyperbolic arcs as quadratics within `hyperbola_tol`.
    fn conic_pieces(
        &mut self,
        arcs: &[ArcPiece],
        hyperbola_tol: f64,
        prims: &mut Vec<Prim>,
    ) -> Result<(), ExportError> {
        if !(hyperbola_tol.is_finite() && hyperbola_tol > 0.0) {
            return Err(InvalidExport::Option {
                name: "hyperbola tolerance",
                allowed: "a positive number",
                value: hyperbola_tol,
            }
            .into());
        }
        let mut cur: Option<DVec2> = None;
        for &(arc_type, p0, p2, ref arc) in arcs {
            let joined = cur.is_some_and(|c| (c - p0).length() <= 1e-12 * (1.0 + p0.length()));
            let mut sub = Vec::new();
            match (arc_type, arc) {
                (ArcType::Line, _) | (_, None) => {
                    sub.push(Prim::Move(p0));
                    sub.push(Prim::Line(p2));
                }
                (ArcType::Parabola, Some(arc)) => match arc.rational_quad() {
                    Some(q) => {
                        sub.push(Prim::Move(p0));
                        sub.push(Prim::Quad(q.p1, q.p2));
                    }
                    None => sub.push(Prim::Line(p2)),
                },
                (ArcType::Ellipse, Some(arc)) => {
                    let conic = arc.implicit();
                    let param = conic.parametrization(p0);
                    match param {
                        Some(param @ ConicParam::Ellipse { .. }) => {
                            let full = std::f64::consts::TAU;
                            let t0 = param.param_of(p0);
                            let t2 = param.param_of(p2);
                            let tm = param.param_of(arc.point_on_ray(0.5 * arc.ray_span()));
                            let ccw = |t: f64| (t - t0).rem_euclid(full);
                            let d = ccw(t2);
                            // Go the way that passes the arc's middle point.
                            let t1 = if ccw(tm) <= d {
                                t0 + d
                            } else {
                                t0 - (full - d)
                            };
                            self.conic_arc(&param, t0, t1, &mut sub)?;
                        }
                        _ => {
                            // Numerically not an ellipse: its rational quadratic halves.
                            self.rational_quads(
                                arc.rational_quad(),
                                (p0, p2),
                                hyperbola_tol,
                                &mut sub,
                            );
                        }
                    }
                }
                (ArcType::Hyperbola, Some(arc)) => {
                    self.stats.hyperbolic += 1;
                    self.rational_quads(arc.rational_quad(), (p0, p2), hyperbola_tol, &mut sub);
                }
            }
            // Continue the current subpath where the arc starts at its end.
            if joined && matches!(sub.first(), Some(Prim::Move(_))) {
                sub.remove(0);
            } else if !matches!(sub.first(), Some(Prim::Move(_))) {
                sub.insert(0, Prim::Move(p0));
            }
            prims.extend(sub);
            cur = Some(p2);
        }
        Ok(())
    }

    /// A rational quadratic as polynomial quadratics within `tol` (halving; sampled deviation
    /// with a margin of 1.5 over the midpoint deviation).
    fn rational_quads(
        &mut self,
        q: Option<RationalQuad>,
        (p0, p2): (DVec2, DVec2),
        tol: f64,
        prims: &mut Vec<Prim>,
    ) {
        prims.push(Prim::Move(p0));
        let Some(q) = q else {
            prims.push(Prim::Line(p2));
            return;
        };
        let mut stack = vec![(q, 0u32)];
        let mut dev = 0.0f64;
        while let Some((q, depth)) = stack.pop() {
            let mut d = 0.0f64;
            for i in 1..16 {
                let u = f64::from(i) / 16.0;
                let poly =
                    q.p0 * ((1.0 - u) * (1.0 - u)) + q.p1 * (2.0 * u * (1.0 - u)) + q.p2 * (u * u);
                d = d.max((q.eval(u) - poly).length());
            }
            if 1.5 * d <= tol || depth >= MAX_SPLIT_DEPTH {
                dev = dev.max(d);
                prims.push(Prim::Quad(q.p1, q.p2));
            } else {
                let (l, r) = q.split_half();
                stack.push((r, depth + 1));
                stack.push((l, depth + 1));
            }
        }
        self.stats.max_deviation = self.stats.max_deviation.max(dev);
    }

    fn item(&mut self, g: &Geometry) -> Result<Vec<Prim>, ExportError> {
        let mut prims = Vec::new();
        match g {
            Geometry::Curve(c) => self.curve(c, &mut prims)?,
            Geometry::Polyline { points, closed } => {
                if points.len() < 2 {
                    return Err(InvalidExport::TooFew {
                        what: "a polyline",
                        items: "points",
                        needed: 2,
                        got: points.len(),
                    }
                    .into());
                }
                prims.push(Prim::Move(points[0]));
                for &p in &points[1..] {
                    prims.push(Prim::Line(p));
                }
                if *closed {
                    prims.push(Prim::Close);
                }
            }
            Geometry::QuadBSpline { control, closed } => {
                let n = control.len();
                if n < 3 {
                    return Err(InvalidExport::TooFew {
                        what: "a quadratic B-spline",
                        items: "control points",
                        needed: 3,
                        got: n,
                    }
                    .into());
                }
                let mid = |i: usize, j: usize| (control[i % n] + control[j % n]) * 0.5;
                let count = if *closed { n } else { n - 2 };
                prims.push(Prim::Move(mid(0, 1)));
                for i in 0..count {
                    prims.push(Prim::Quad(control[(i + 1) % n], mid(i + 1, i + 2)));
                }
                if *closed {
                    prims.push(Prim::Close);
                }
            }
            Geometry::ConicArc {
                param,
                theta0,
                theta1,
            } => self.conic_arc(param, *theta0, *theta1, &mut prims)?,
            Geometry::Segments(segs) => {
                for s in segs {
                    prims.push(Prim::Move(s[0]));
                    prims.push(Prim::Line(s[1]));
                }
            }
            Geometry::Spline {
                arcs,
                hyperbola_tol,
            } => self.spline(arcs, *hyperbola_tol, &mut prims)?,
        }
        Ok(prims)
    }
}

/// A conic piece for `Builder::conic_pieces`: type, start, end, pencil form (`None`: a line).
type ArcPiece = (ArcType, DVec2, DVec2, Option<ConicArc>);

fn bezier_prim(p: &[DVec2]) -> Prim {
    match p.len() {
        2 => Prim::Line(p[1]),
        3 => Prim::Quad(p[1], p[2]),
        _ => Prim::Cubic(p[1], p[2], p[3]),
    }
}

/// A bounding box of a geometry item in document coordinates (exact for Bézier and polyline
/// geometry, the control box for B-splines, 257 samples for formula curves and conic arcs:
/// only used to fit the viewBox and to size the tolerance).
pub fn item_bounds(g: &Geometry) -> Option<(DVec2, DVec2)> {
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    let mut add = |p: DVec2| {
        if p.is_finite() {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    };
    match g {
        Geometry::Curve(AnyCurve::Path { path }) => {
            let (a, b) = path.bounding_box();
            add(a);
            add(b);
        }
        Geometry::Curve(AnyCurve::Bezier { bezier }) => {
            let (a, b) = bezier.bounding_box();
            add(a);
            add(b);
        }
        Geometry::Curve(AnyCurve::BSpline { bspline }) => {
            // Inside the control polygon's hull.
            bspline.control().iter().for_each(|&p| add(p));
        }
        Geometry::Curve(AnyCurve::Conic { conic }) => {
            for p in conic.pieces() {
                match p {
                    ConicPiece::Arc { arc } => arc.sample(32).into_iter().for_each(&mut add),
                    ConicPiece::Line { p0, p2 } => {
                        add(*p0);
                        add(*p2);
                    }
                }
            }
        }
        Geometry::Curve(c @ AnyCurve::Formula { .. }) => {
            let (a, b) = c.domain();
            for i in 0..=256 {
                add(c.eval(a + (b - a) * i as f64 / 256.0));
            }
        }
        Geometry::Polyline { points, .. }
        | Geometry::QuadBSpline {
            control: points, ..
        } => points.iter().for_each(|&p| add(p)),
        Geometry::ConicArc {
            param,
            theta0,
            theta1,
        } => {
            for i in 0..=256 {
                add(param.point(theta0 + (theta1 - theta0) * i as f64 / 256.0));
            }
        }
        Geometry::Segments(s) => s.iter().flatten().for_each(|&p| add(p)),
        Geometry::Spline { arcs, .. } => {
            for a in arcs {
                match &a.arc {
                    Some(arc) => arc.sample(32).into_iter().for_each(&mut add),
                    None => {
                        add(a.p0);
                        add(a.p2);
                    }
                }
            }
        }
    }
    (lo.x <= hi.x).then_some((lo, hi))
}

fn colour_attr(c: Colour) -> String {
    format!("#{:02x}{:02x}{:02x}", c.rgb[0], c.rgb[1], c.rgb[2])
}

fn sanitize_id(s: &str) -> String {
    let mut out: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !out.starts_with(|c: char| c.is_ascii_alphabetic()) {
        out.insert(0, 'l');
    }
    out
}

/// Adds one `<!-- note -->` line per note after the XML declaration of an exported file (or at
/// its start), for the parameters and counts behind computed layers.
pub fn insert_comments<'a>(text: &mut String, notes: impl IntoIterator<Item = &'a String>) {
    let comments: String = notes
        .into_iter()
        .map(|n| format!("<!-- {} -->\n", comment_safe(n)))
        .collect();
    match text.find("?>\n") {
        Some(i) => text.insert_str(i + 3, &comments),
        None => text.insert_str(0, &comments),
    }
}

fn comment_safe(s: &str) -> String {
    s.replace("--", "- -")
}

/// Writes the layers as an SVG document; returns the text and what was done.
pub fn export_svg(
    layers: &[Layer],
    opts: &ExportOptions,
) -> Result<(String, ExportStats), ExportError> {
    if !(opts.tolerance.is_finite() && opts.tolerance > 0.0) {
        return Err(InvalidExport::Option {
            name: "tolerance",
            allowed: "a positive number",
            value: opts.tolerance,
        }
        .into());
    }
    if !(opts.width_px.is_finite() && opts.width_px > 0.0) {
        return Err(InvalidExport::Option {
            name: "width",
            allowed: "positive",
            value: opts.width_px,
        }
        .into());
    }
    if !(opts.margin.is_finite() && opts.margin >= 0.0) {
        return Err(InvalidExport::Option {
            name: "margin",
            allowed: "≥ 0",
            value: opts.margin,
        }
        .into());
    }
    // Content bounds (document coordinates).
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for l in layers {
        for g in &l.items {
            if let Some((a, b)) = item_bounds(g) {
                lo = lo.min(a);
                hi = hi.max(b);
            }
        }
    }
    if lo.x > hi.x {
        return Err(ExportError::Empty);
    }
    let size = (hi - lo).length();
    let size_for_eps = if size > 0.0 { size } else { 1.0 };
    let eps = opts.tolerance * size_for_eps;
    let fy = if opts.flip_y { -1.0 } else { 1.0 };
    let out_pt = |p: DVec2| DVec2::new(p.x, fy * p.y);
    let vb = match opts.view_box {
        Some(v) => {
            if !(v.iter().all(|x| x.is_finite()) && v[2] > 0.0 && v[3] > 0.0) {
                return Err(InvalidExport::ViewBox(v).into());
            }
            v
        }
        None => {
            let a = out_pt(lo);
            let b = out_pt(hi);
            let (mn, mx) = (a.min(b), a.max(b));
            let ext = (mx - mn).max_element();
            let ext = if ext > 0.0 { ext } else { 1.0 };
            let m = opts.margin * ext;
            let w = (mx.x - mn.x + 2.0 * m).max(ext * 1e-6);
            let h = (mx.y - mn.y + 2.0 * m).max(ext * 1e-6);
            [mn.x - m, mn.y - m, w, h]
        }
    };
    let width_px = opts.width_px;
    let height_px = width_px * vb[3] / vb[2];
    let units_per_px = vb[2] / width_px;

    let mut b = Builder {
        opts,
        eps,
        stats: ExportStats {
            epsilon: eps,
            size,
            view_box: vb,
            ..ExportStats::default()
        },
    };
    let prec = opts.precision;
    let mut body = String::new();
    for layer in layers {
        let st = layer.style;
        if !(st.width_px.is_finite() && st.width_px >= 0.0) {
            return Err(InvalidExport::StrokeWidth {
                layer: layer.name.clone(),
                width: st.width_px,
            }
            .into());
        }
        let _ = write!(
            body,
            "  <g id=\"{}\" stroke=\"{}\"",
            sanitize_id(&layer.name),
            colour_attr(st.stroke)
        );
        if st.stroke.alpha < 1.0 {
            body.push_str(" stroke-opacity=\"");
            write_number(
                &mut body,
                st.stroke.alpha.clamp(0.0, 1.0),
                Precision::Significant(4),
            )?;
            body.push('"');
        }
        body.push_str(" stroke-width=\"");
        write_number(&mut body, st.width_px * units_per_px, prec)?;
        body.push('"');
        match st.fill {
            Some(f) => {
                let _ = write!(body, " fill=\"{}\"", colour_attr(f));
                if f.alpha < 1.0 {
                    body.push_str(" fill-opacity=\"");
                    write_number(
                        &mut body,
                        f.alpha.clamp(0.0, 1.0),
                        Precision::Significant(4),
                    )?;
                    body.push('"');
                }
            }
            None => body.push_str(" fill=\"none\""),
        }
        body.push_str(" stroke-linejoin=\"round\" stroke-linecap=\"round\">\n");
        let mut items = Vec::with_capacity(layer.items.len());
        for g in &layer.items {
            let prims = b.item(g)?;
            if !prims.is_empty() {
                items.push((g, prims));
            }
        }
        for prims in close_chains(items, 1e-9 * size_for_eps) {
            body.push_str("    <path d=\"");
            write_prims(&mut body, &prims, &out_pt, prec)?;
            body.push_str("\"/>\n");
            b.stats.paths += 1;
        }
        body.push_str("  </g>\n");
    }
    let stats = b.stats;
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = write!(s, "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"");
    for (i, v) in vb.iter().enumerate() {
        if i > 0 {
            s.push(' ');
        }
        write_number(&mut s, *v, prec)?;
    }
    s.push_str("\" width=\"");
    write_number(&mut s, width_px, Precision::Significant(6))?;
    s.push_str("\" height=\"");
    write_number(&mut s, height_px, Precision::Significant(6))?;
    s.push_str("\">\n");
    let numbers = match prec {
        Precision::Shortest => "shortest round-trip decimals".to_string(),
        Precision::Significant(d) => format!("{d} significant digits"),
    };
    let _ = writeln!(
        s,
        "  <!-- Conica export. Coordinates: document (x, y) written as (x, {}y); numbers: {numbers}. -->",
        if opts.flip_y { "-" } else { "" }
    );
    let approx = stats.high_degree + stats.formulas + stats.hyperbolic;
    if approx > 0 {
        let _ = writeln!(
            s,
            "  <!-- Approximated by cubic Hermite pieces: {} Bézier curve(s) of degree > 3, {} formula curve(s), {} hyperbolic arc(s) -> {} cubic(s); tolerance {:e} x size {} = eps {:e} (16 samples per piece), largest sampled deviation {:e}. Everything else is exact (L, Q, C, A). -->",
            stats.high_degree,
            stats.formulas,
            stats.hyperbolic,
            stats.approx_cubics,
            opts.tolerance,
            stats.size,
            stats.epsilon,
            stats.max_deviation
        );
    } else {
        s.push_str("  <!-- Exact primitives only (L, Q, C, A): nothing approximated. -->\n");
    }
    for l in layers {
        let _ = writeln!(s, "  <!-- layer: {} -->", comment_safe(&l.name));
    }
    s.push_str(&body);
    s.push_str("</svg>\n");
    Ok((s, stats))
}

/// The SVG path data (`d` attribute text) of document curves, each curve its own subpath(s) in
/// order (no chaining of curves into closed subpaths, unlike [`export_svg`]), with the same
/// primitives, approximations (tolerance × the curves' size), y flip and number format as
/// [`export_svg`]. For the clipboard: the text parses back to the same geometry. Errors: no
/// curves ([`ExportError::Empty`]), bad options, non-finite numbers, an approximation that does
/// not converge.
pub fn path_data(
    curves: &[AnyCurve],
    opts: &ExportOptions,
) -> Result<(String, ExportStats), ExportError> {
    if !(opts.tolerance.is_finite() && opts.tolerance > 0.0) {
        return Err(InvalidExport::Option {
            name: "tolerance",
            allowed: "a positive number",
            value: opts.tolerance,
        }
        .into());
    }
    let items: Vec<Geometry> = curves.iter().cloned().map(Geometry::Curve).collect();
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for (a, b) in items.iter().filter_map(item_bounds) {
        lo = lo.min(a);
        hi = hi.max(b);
    }
    if lo.x > hi.x {
        return Err(ExportError::Empty);
    }
    let size = (hi - lo).length();
    let eps = opts.tolerance * if size > 0.0 { size } else { 1.0 };
    let fy = if opts.flip_y { -1.0 } else { 1.0 };
    let out_pt = |p: DVec2| DVec2::new(p.x, fy * p.y);
    let mut b = Builder {
        opts,
        eps,
        stats: ExportStats {
            epsilon: eps,
            size,
            ..ExportStats::default()
        },
    };
    let mut text = String::new();
    for g in &items {
        let prims = b.item(g)?;
        if prims.is_empty() {
            continue;
        }
        if !text.is_empty() {
            text.push(' ');
        }
        write_prims(&mut text, &prims, &out_pt, opts.precision)?;
        b.stats.paths += 1;
    }
    Ok((text, b.stats))
}

/// The end point of a primitive (`None` for `Close`).
fn prim_end(p: &Prim) -> Option<DVec2> {
    match *p {
        Prim::Move(a) | Prim::Line(a) | Prim::Quad(_, a) | Prim::Cubic(_, _, a) => Some(a),
        Prim::Arc(_, _, _, _, a) => Some(a),
        Prim::Close => None,
    }
}

/// The (start, end) of a curve's primitives where they are one open subpath: a single `Move`
/// first, no `Close`.
fn open_ends(prims: &[Prim]) -> Option<(DVec2, DVec2)> {
    let Some(Prim::Move(start)) = prims.first() else {
        return None;
    };
    if prims[1..]
        .iter()
        .any(|p| matches!(p, Prim::Move(_) | Prim::Close))
    {
        return None;
    }
    Some((*start, prims.last().and_then(prim_end)?))
}

/// The `<path>` data of a layer's items: each item alone, except that a run of consecutive
/// document curves that are open subpaths, each starting where the previous one ends (within
/// `gap`), and the last ending where the first starts, is one closed subpath (the later curves'
/// moves dropped, a `Z` at the end). That is the form of a closed SVG subpath imported with exact
/// arcs (its lines and exact elliptic arcs are separate curves), of a closed formula curve such
/// as a full ellipse, and of curves a user drew end to end around a region. A single Bézier
/// path keeps its own closedness (an open path whose ends meet stays open).
fn close_chains(items: Vec<(&Geometry, Vec<Prim>)>, gap: f64) -> Vec<Vec<Prim>> {
    let near = |a: DVec2, b: DVec2| (a - b).length() <= gap;
    let chainable = |g: &Geometry, prims: &[Prim]| {
        matches!(g, Geometry::Curve(_))
            .then(|| open_ends(prims))
            .flatten()
    };
    let mut out = Vec::with_capacity(items.len());
    let mut i = 0;
    while i < items.len() {
        let mut closed_at = None;
        if let Some((start, mut end)) = chainable(items[i].0, &items[i].1) {
            let single_may_close = !matches!(items[i].0, Geometry::Curve(AnyCurve::Path { .. }));
            let mut j = i;
            loop {
                if near(end, start) && (j > i || single_may_close) {
                    closed_at = Some(j);
                    break;
                }
                match items.get(j + 1).and_then(|(g, p)| chainable(g, p)) {
                    Some((s, e)) if near(s, end) => {
                        j += 1;
                        end = e;
                    }
                    _ => break,
                }
            }
        }
        match closed_at {
            Some(j) => {
                let mut prims = Vec::new();
                for (k, (_, p)) in items[i..=j].iter().enumerate() {
                    prims.extend_from_slice(if k == 0 { p } else { &p[1..] });
                }
                prims.push(Prim::Close);
                out.push(prims);
                i = j + 1;
            }
            None => {
                out.push(items[i].1.clone());
                i += 1;
            }
        }
    }
    out
}

fn write_prims(
    out: &mut String,
    prims: &[Prim],
    map: &dyn Fn(DVec2) -> DVec2,
    prec: Precision,
) -> Result<(), ExportError> {
    let pt = |out: &mut String, p: DVec2| -> Result<(), ExportError> {
        let q = map(p);
        write_number(out, q.x, prec)?;
        out.push(',');
        write_number(out, q.y, prec)?;
        Ok(())
    };
    for (i, p) in prims.iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        match *p {
            Prim::Move(a) => {
                out.push('M');
                pt(out, a)?;
            }
            Prim::Line(a) => {
                out.push('L');
                pt(out, a)?;
            }
            Prim::Quad(c, a) => {
                out.push('Q');
                pt(out, c)?;
                out.push(' ');
                pt(out, a)?;
            }
            Prim::Cubic(c1, c2, a) => {
                out.push('C');
                pt(out, c1)?;
                out.push(' ');
                pt(out, c2)?;
                out.push(' ');
                pt(out, a)?;
            }
            Prim::Arc(r, rot, large, sweep, a) => {
                out.push('A');
                write_number(out, r.x, prec)?;
                out.push(',');
                write_number(out, r.y, prec)?;
                out.push(' ');
                write_number(out, rot, prec)?;
                out.push(' ');
                out.push(if large { '1' } else { '0' });
                out.push(' ');
                out.push(if sweep { '1' } else { '0' });
                out.push(' ');
                pt(out, a)?;
            }
            Prim::Close => out.push('Z'),
        }
    }
    Ok(())
}

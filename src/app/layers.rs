//! Export layers: the document's curves and the analysis results the command line writes to SVG
//! (`conica export`, `polyline -o`, `fit -o`) and renders to PNG (`conica render`). Each layer is
//! computed here from the document and its settings (polyline n, fit kind and ε), with one style
//! per layer (the canvas's light theme colours).
//!
//! A curve for which an analysis fails (a straight line has no affine arc length polyline, a
//! cusp stops the fit) leaves that layer out for that curve and adds a warning; it never aborts
//! the whole export.

use std::str::FromStr;

use anyhow::{Result, bail};
use glam::DVec2;

use crate::app::document::{Document, FitKind, PolylineSettings};
use crate::app::svg_export::{Colour, Geometry, Layer, Style};
use crate::geom::aal::{AalParams, AalPolyline, affine_arc_length_polyline};
use crate::geom::conic_spline::{
    ConicSpline, SplineKind, SplineOptions, Tolerance, optimal_spline_with,
};
use crate::geom::discrete::{OsculatingConic, osculating_conics};
use crate::geom::invariants::{curvature_comb, euclidean_evolute};
use crate::geom::{AnyCurve, ConicKind, ParamCurve};

/// One exportable layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LayerKind {
    /// The document's curves.
    Curve,
    /// Control polygons of Bézier and path curves.
    Polygon,
    /// The affine arc length polyline (Käferböck section 4).
    Polyline,
    /// Its uniform quadratic B-spline (exact chain of `Q`).
    BSpline,
    /// Inner, outer and middle osculating conics at one polyline vertex.
    Conics,
    /// The parabolic or conic spline fit (Ghosh–Petitjean–Vegter).
    Fit,
    /// The Euclidean curvature comb.
    Comb,
    /// The Euclidean evolute.
    Evolute,
}

impl LayerKind {
    /// Every layer, in drawing order.
    pub const ALL: [LayerKind; 8] = [
        LayerKind::Curve,
        LayerKind::Polygon,
        LayerKind::Comb,
        LayerKind::Evolute,
        LayerKind::Polyline,
        LayerKind::BSpline,
        LayerKind::Conics,
        LayerKind::Fit,
    ];

    /// The name used on the command line and as the SVG group id.
    pub fn name(self) -> &'static str {
        match self {
            LayerKind::Curve => "curve",
            LayerKind::Polygon => "polygon",
            LayerKind::Polyline => "polyline",
            LayerKind::BSpline => "bspline",
            LayerKind::Conics => "conics",
            LayerKind::Fit => "fit",
            LayerKind::Comb => "comb",
            LayerKind::Evolute => "evolute",
        }
    }

    /// The layer's style (light theme: dark curve, coloured overlays).
    pub fn style(self) -> Style {
        let c = |r, g, b, alpha| Colour {
            rgb: [r, g, b],
            alpha,
        };
        let (stroke, width_px) = match self {
            LayerKind::Curve => (c(20, 20, 25, 1.0), 2.0),
            LayerKind::Polygon => (c(110, 115, 125, 0.8), 1.0),
            LayerKind::Polyline => (c(30, 100, 220, 1.0), 1.5),
            LayerKind::BSpline => (c(0, 150, 150, 1.0), 1.5),
            LayerKind::Conics => (c(150, 60, 200, 0.9), 1.0),
            LayerKind::Fit => (c(220, 110, 0, 1.0), 1.5),
            LayerKind::Comb => (c(200, 40, 90, 0.6), 0.75),
            LayerKind::Evolute => (c(90, 140, 40, 0.9), 1.0),
        };
        Style {
            stroke,
            width_px,
            fill: None,
        }
    }
}

impl FromStr for LayerKind {
    type Err = anyhow::Error;
    fn from_str(s: &str) -> Result<Self> {
        LayerKind::ALL
            .into_iter()
            .find(|k| k.name() == s.trim())
            .ok_or_else(|| {
                let names: Vec<&str> = LayerKind::ALL.iter().map(|k| k.name()).collect();
                anyhow::anyhow!(
                    "unknown layer '{}': choose from {}",
                    s.trim(),
                    names.join(",")
                )
            })
    }
}

/// Parses "curve,polyline,fit" (commas and/or spaces).
pub fn parse_layers(s: &str) -> Result<Vec<LayerKind>> {
    let mut out = Vec::new();
    for part in s.split([',', ' ']).filter(|p| !p.trim().is_empty()) {
        let k: LayerKind = part.parse()?;
        if !out.contains(&k) {
            out.push(k);
        }
    }
    if out.is_empty() {
        bail!("--layers: no layer named");
    }
    Ok(out)
}

/// The affine arc length polyline parameters of the document's settings.
pub fn aal_params(s: &PolylineSettings) -> AalParams {
    let mut p = AalParams::new(s.edges);
    p.samples = s.samples.map(|m| m.max(s.edges + 1));
    p.tolerance = s.tolerance;
    p.skip = s.skip;
    p
}

/// ε as a tolerance: relative to the curve's bounding-box diagonal, or absolute.
pub fn fit_tolerance(eps: f64, relative: bool) -> Tolerance {
    if relative {
        Tolerance::Relative(eps)
    } else {
        Tolerance::Absolute(eps)
    }
}

/// The optimal parabolic or conic spline of one curve (the CLI's and the export's fit).
pub fn fit_curve(curve: &AnyCurve, kind: FitKind, eps: f64, relative: bool) -> Result<ConicSpline> {
    optimal_spline_with(
        curve,
        fit_tolerance(eps, relative),
        spline_kind(kind),
        &SplineOptions::default(),
    )
    .map_err(|e| anyhow::anyhow!("{e}"))
}

/// The spline kind of a fit kind.
pub fn spline_kind(k: FitKind) -> SplineKind {
    match k {
        FitKind::Parabolic => SplineKind::Parabolic,
        FitKind::Conic => SplineKind::Conic,
    }
}

/// What was computed, for the file's comment and the command's report.
#[derive(Debug, Clone, Default)]
pub struct LayerReport {
    /// Human-readable notes (parameters and counts).
    pub notes: Vec<String>,
    /// Layers left out for a curve, with the reason.
    pub warnings: Vec<String>,
}

/// Sampled pieces of the part of a conic that lies within `reach` of `near` (ellipses whole).
fn conic_geometry(conic: &crate::geom::Conic, near: DVec2, reach: f64) -> Vec<Geometry> {
    let Some(param) = conic.parametrization(near) else {
        return Vec::new();
    };
    let t = param.param_of(near);
    match conic.kind() {
        ConicKind::Ellipse => vec![Geometry::ConicArc {
            param,
            theta0: t,
            theta1: t + std::f64::consts::TAU,
        }],
        _ => {
            // Grow the parameter range on both sides until the points leave the disc.
            let mut lo = t;
            let mut hi = t;
            let mut step = 0.05;
            for _ in 0..60 {
                let far_lo = (param.point(lo - step) - near).length() > reach;
                let far_hi = (param.point(hi + step) - near).length() > reach;
                if !far_lo {
                    lo -= step;
                }
                if !far_hi {
                    hi += step;
                }
                if far_lo && far_hi {
                    step *= 0.5;
                    if step < 1e-3 {
                        break;
                    }
                } else {
                    step *= 1.5;
                }
            }
            if hi - lo > 1e-9 {
                vec![Geometry::ConicArc {
                    param,
                    theta0: lo,
                    theta1: hi,
                }]
            } else {
                Vec::new()
            }
        }
    }
}

fn curve_size(c: &AnyCurve) -> f64 {
    crate::geom::critical::sampled_size(c)
}

/// Evolute polylines of a curve: the centres of curvature at `n + 1` parameters, split where the
/// curvature is so small that the centre lies farther than `reach` from the curve point.
pub fn evolute_pieces(c: &impl ParamCurve, n: usize, reach: f64) -> Vec<Vec<DVec2>> {
    let (a, b) = c.domain();
    let mut out = Vec::new();
    let mut cur: Vec<DVec2> = Vec::new();
    for i in 0..=n {
        let t = a + (b - a) * i as f64 / n as f64;
        match euclidean_evolute(c, t) {
            Some(e) if e.is_finite() && (e - c.eval(t)).length() <= reach => cur.push(e),
            _ => {
                if cur.len() >= 2 {
                    out.push(std::mem::take(&mut cur));
                } else {
                    cur.clear();
                }
            }
        }
    }
    if cur.len() >= 2 {
        out.push(cur);
    }
    out
}

/// The layers of the document's visible curves, in [`LayerKind::ALL`]'s order.
pub fn build_layers(doc: &Document, kinds: &[LayerKind]) -> (Vec<Layer>, LayerReport) {
    let mut report = LayerReport::default();
    let mut layers = Vec::new();
    let visible: Vec<(usize, &AnyCurve)> = doc
        .curves
        .iter()
        .enumerate()
        .filter(|(_, c)| c.visible)
        .map(|(i, c)| (i, &c.curve))
        .collect();
    let needs_polyline = kinds.iter().any(|k| {
        matches!(
            k,
            LayerKind::Polyline | LayerKind::BSpline | LayerKind::Conics
        )
    });
    let mut polylines: Vec<Option<AalPolyline>> = Vec::new();
    if needs_polyline {
        let params = aal_params(&doc.polyline);
        for &(i, c) in &visible {
            match affine_arc_length_polyline(c, &params) {
                Ok(p) => polylines.push(Some(p)),
                Err(e) => {
                    report
                        .warnings
                        .push(format!("curve {i}: no affine arc length polyline: {e}"));
                    polylines.push(None);
                }
            }
        }
        report.notes.push(format!(
            "affine arc length polyline: n = {} edges, {} samples, golden-section tolerance {:e}, l = {}",
            doc.polyline.edges,
            doc.polyline
                .samples
                .unwrap_or_else(|| crate::geom::aal::default_samples(doc.polyline.edges))
                .max(doc.polyline.edges + 1),
            doc.polyline.tolerance,
            doc.polyline.skip
        ));
    }
    for kind in LayerKind::ALL {
        if !kinds.contains(&kind) {
            continue;
        }
        let mut items = Vec::new();
        match kind {
            LayerKind::Curve => {
                items.extend(visible.iter().map(|(_, c)| Geometry::Curve((*c).clone())));
            }
            LayerKind::Polygon => {
                for (_, c) in &visible {
                    if !matches!(c, AnyCurve::Formula { .. }) {
                        let pts = c.control_points();
                        if pts.len() >= 2 {
                            items.push(Geometry::Polyline {
                                points: pts,
                                closed: false,
                            });
                        }
                    }
                }
            }
            LayerKind::Polyline => {
                for p in polylines.iter().flatten() {
                    if p.vertices.len() >= 2 {
                        items.push(Geometry::Polyline {
                            points: p.vertices.clone(),
                            closed: false,
                        });
                    }
                }
            }
            LayerKind::BSpline => {
                for p in polylines.iter().flatten() {
                    // One B-spline per inflection-free piece (its control polygon is AAL).
                    for q in &p.pieces {
                        let ctrl = p.vertices[q.first..=q.last].to_vec();
                        if ctrl.len() >= 3 {
                            items.push(Geometry::QuadBSpline {
                                control: ctrl,
                                closed: false,
                            });
                        }
                    }
                }
            }
            LayerKind::Conics => {
                for (p, (ci, _)) in polylines.iter().zip(&visible) {
                    let Some(p) = p else { continue };
                    let x = &p.vertices;
                    if x.len() < 4 {
                        continue;
                    }
                    let i = doc.overlays.discrete_conic_index.clamp(1, x.len() - 3);
                    let quad = [x[i - 1], x[i], x[i + 1], x[i + 2]];
                    let reach = 4.0
                        * quad
                            .iter()
                            .map(|q| (*q - x[i]).length())
                            .fold(0.0, f64::max);
                    match osculating_conics(&quad, 1e-6) {
                        Ok(cs) => {
                            for which in [
                                OsculatingConic::Inner,
                                OsculatingConic::Outer,
                                OsculatingConic::Middle,
                            ] {
                                items.extend(conic_geometry(&cs.get(which), x[i], reach));
                            }
                            report.notes.push(format!(
                                "curve {ci}: inner/outer/middle osculating conics at polyline vertex {i}"
                            ));
                        }
                        Err(e) => report.warnings.push(format!(
                            "curve {ci}: no osculating conics at vertex {i}: {e}"
                        )),
                    }
                }
            }
            LayerKind::Fit => {
                let f = &doc.fit;
                for &(i, c) in &visible {
                    match fit_curve(c, f.kind, f.epsilon, f.relative) {
                        Ok(s) => {
                            report.notes.push(format!(
                                "curve {i}: {} spline, ε = {:e}{}: {} arcs (predicted {:.2} → {}), certified max Hausdorff {:e}",
                                match f.kind {
                                    FitKind::Parabolic => "parabolic",
                                    FitKind::Conic => "conic",
                                },
                                f.epsilon,
                                if f.relative { " (relative)" } else { "" },
                                s.count,
                                s.predicted.real,
                                s.predicted.rounded,
                                s.max_hausdorff
                            ));
                            items.push(Geometry::Spline {
                                arcs: s.arcs,
                                hyperbola_tol: s.tolerance / 10.0,
                            });
                        }
                        Err(e) => report.warnings.push(format!("curve {i}: no fit: {e}")),
                    }
                }
            }
            LayerKind::Comb => {
                for (_, c) in &visible {
                    let size = curve_size(c);
                    let teeth = curvature_comb(*c, doc.overlays.comb_density.max(2));
                    let kmax = teeth.iter().map(|t| t.kappa.abs()).fold(0.0, f64::max);
                    if kmax == 0.0 || !kmax.is_finite() {
                        continue;
                    }
                    let scale = doc.overlays.comb_scale * size / kmax;
                    let tips: Vec<DVec2> = teeth
                        .iter()
                        .map(|t| t.point - t.normal * (scale * t.kappa))
                        .collect();
                    items.push(Geometry::Segments(
                        teeth
                            .iter()
                            .zip(&tips)
                            .map(|(t, &q)| [t.point, q])
                            .collect(),
                    ));
                    if tips.len() >= 2 {
                        items.push(Geometry::Polyline {
                            points: tips,
                            closed: false,
                        });
                    }
                }
            }
            LayerKind::Evolute => {
                for (_, c) in &visible {
                    let reach = 3.0 * curve_size(c);
                    for piece in evolute_pieces(*c, 1024, reach) {
                        items.push(Geometry::Polyline {
                            points: piece,
                            closed: false,
                        });
                    }
                }
            }
        }
        if !items.is_empty() {
            layers.push(Layer {
                name: kind.name().to_string(),
                style: kind.style(),
                items,
            });
        }
    }
    (layers, report)
}

/// Bounds of the layers' content (document coordinates).
pub fn layers_bounds(layers: &[Layer]) -> Option<(DVec2, DVec2)> {
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for g in layers.iter().flat_map(|l| &l.items) {
        if let Some((a, b)) = crate::app::svg_export::item_bounds(g) {
            lo = lo.min(a);
            hi = hi.max(b);
        }
    }
    (lo.x <= hi.x).then_some((lo, hi))
}

/// The layers as a canvas scene: every item flattened to within `tol` (document units), the
/// layer's colour and width (in pixels) kept. Items that cannot be flattened (non-finite) are
/// left out.
#[cfg(feature = "gui")]
pub fn scene_of_layers(layers: &[Layer], tol: f64) -> crate::render::Scene {
    use crate::render::{Rgba, Scene, StrokeStyle, flatten_curve, flatten_fn};
    let mut scene = Scene::new();
    for l in layers {
        let c = l.style.stroke;
        let colour = Rgba::from_rgba8(
            c.rgb[0],
            c.rgb[1],
            c.rgb[2],
            (c.alpha.clamp(0.0, 1.0) * 255.0).round() as u8,
        );
        let style = StrokeStyle::solid(l.style.width_px as f32, colour);
        let mut add = |pts: Vec<DVec2>, closed: bool| {
            if pts.len() >= 2 {
                if closed {
                    scene.closed_loop(pts, style.clone());
                } else {
                    scene.polyline(pts, style.clone());
                }
            }
        };
        for g in &l.items {
            match g {
                Geometry::Curve(c) => {
                    if let Ok(p) = flatten_curve(c, tol) {
                        let closed = matches!(c, AnyCurve::Path { path } if path.is_closed());
                        add(p, closed);
                    }
                }
                Geometry::Polyline { points, closed } => add(points.clone(), *closed),
                Geometry::QuadBSpline { control, closed } => {
                    // The exact chain of quadratic Béziers (geom::bspline); a closed polygon
                    // repeats its first two vertices.
                    let mut ctrl = control.clone();
                    if *closed && control.len() >= 2 {
                        ctrl.extend_from_slice(&control[..2]);
                    }
                    let spans = crate::geom::bspline::QuadraticBSpline::new(ctrl)
                        .and_then(|b| b.to_quadratic_beziers())
                        .unwrap_or_default();
                    let mut pts: Vec<DVec2> = Vec::new();
                    for span in &spans {
                        if let Ok(p) = flatten_curve(span, tol) {
                            if !pts.is_empty() {
                                pts.pop();
                            }
                            pts.extend(p);
                        }
                    }
                    add(pts, false);
                }
                Geometry::ConicArc {
                    param,
                    theta0,
                    theta1,
                } => {
                    if let Ok(p) = flatten_fn(|t| param.point(t), *theta0, *theta1, tol) {
                        add(p, false);
                    }
                }
                Geometry::Segments(segs) => {
                    for s in segs {
                        add(s.to_vec(), false);
                    }
                }
                Geometry::Spline { arcs, .. } => {
                    let mut pts: Vec<DVec2> = Vec::new();
                    for a in arcs {
                        let piece = match &a.arc {
                            Some(arc) => {
                                let span = arc.ray_span();
                                flatten_fn(|u| arc.point_on_ray(u * span), 0.0, 1.0, tol)
                                    .unwrap_or_default()
                            }
                            None => vec![a.p0, a.p2],
                        };
                        if !pts.is_empty() {
                            pts.pop();
                        }
                        pts.extend(piece);
                    }
                    add(pts, false);
                }
            }
        }
    }
    scene
}

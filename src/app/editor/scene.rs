//! Turns the document and the derived cache into the canvas's [`Scene`] (plain data; the GPU
//! renderer draws it). Only reads; the order of layers is: comb fills, overlays, curves,
//! control polygons, markers, tool previews.

use glam::DVec2;

use super::derived::DerivedCache;
use super::theme::{OverlayId, Palette};
use crate::app::document::Document;
use crate::render::{Dash, Grid, Marker, MarkerShape, Rgba, Scene, StrokeStyle};

/// What the scene is built from besides the document and the cache.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SceneExtras {
    /// The curve in focus (the side panel's).
    pub focus: Option<usize>,
    /// The curves with anything selected (drawn highlighted), ascending.
    pub selected_curves: Vec<usize>,
    /// The curves selected as a whole, ascending (drawn with a halo).
    pub whole_curves: Vec<usize>,
    /// Selected control points (curve, index), ascending.
    pub selected_points: Vec<(usize, usize)>,
    /// A point to highlight (linked hover from a plot or the canvas).
    pub highlight: Option<DVec2>,
    /// The polyline vertex under the cursor (curve, index).
    pub hovered_vertex: Option<(usize, usize)>,
    /// A tool's preview polyline (document units).
    pub preview_line: Vec<DVec2>,
    /// A tool's preview points.
    pub preview_points: Vec<DVec2>,
    /// A tool's preview of the curve it will make (solid).
    pub preview_curve: Vec<DVec2>,
    /// The selection box corners.
    pub selection_box: Option<(DVec2, DVec2)>,
    /// The fitted arc under the cursor (curve, arc index).
    pub hovered_arc: Option<(usize, usize)>,
    /// Where a dragged point snapped (drawn as a ring with a cross).
    pub snap_target: Option<DVec2>,
}

/// Relative curvature jump above which a B-spline joint counts as not curvature continuous.
pub use crate::geom::bspline::JOINT_JUMP_TOL;

/// The joints j (at the edge midpoint (x_j + x_{j+1}) / 2) of a quadratic B-spline that are not
/// curvature continuous and are no inflection joints ([`crate::geom::bspline::JointKind`]):
/// the defects to ring.
pub fn broken_joints(b: &crate::geom::bspline::QuadraticBSpline) -> Vec<usize> {
    joints_of_kind(b, crate::geom::bspline::JointKind::Broken)
}

/// The inflection joints of a quadratic B-spline (Käferböck 4.4: where its curvature changes
/// sign, at the vertex two inflection-free pieces' polylines share).
pub fn inflection_joints(b: &crate::geom::bspline::QuadraticBSpline) -> Vec<usize> {
    joints_of_kind(b, crate::geom::bspline::JointKind::Inflection)
}

fn joints_of_kind(
    b: &crate::geom::bspline::QuadraticBSpline,
    kind: crate::geom::bspline::JointKind,
) -> Vec<usize> {
    b.joint_kinds()
        .map(|v| {
            v.iter()
                .filter(|j| j.kind == kind)
                .map(|j| j.joint.t as usize)
                .collect()
        })
        .unwrap_or_default()
}

/// The marker of each control point: on paths, anchors by node type (corner: square, smooth:
/// circle, symmetric: diamond) and handles as small circles; squares elsewhere.
pub fn marker_shapes(item: &crate::app::document::CurveItem) -> Vec<(MarkerShape, f32)> {
    use super::nodes::{NodeKind, Role, Topology, nodes_of};
    let crate::geom::AnyCurve::Path { path } = &item.curve else {
        return Vec::new();
    };
    let topo = Topology::of(path);
    let kinds = nodes_of(&item.nodes, path, &topo);
    (0..topo.points)
        .map(|i| match topo.role(i) {
            Role::Anchor(k) => match kinds.get(k) {
                Some(NodeKind::Smooth) => (MarkerShape::Circle, 8.0),
                Some(NodeKind::Symmetric) => (MarkerShape::Diamond, 9.0),
                _ => (MarkerShape::Square, 7.0),
            },
            Role::Handle { .. } | Role::Free => (MarkerShape::Circle, 5.5),
        })
        .collect()
}

/// Builds the scene (lengths of markers and strokes are in screen pixels; the renderer scales).
pub fn build_scene(
    doc: &Document,
    cache: &DerivedCache,
    extras: &SceneExtras,
    pal: &Palette,
) -> Scene {
    let mut s = Scene::new();
    s.grid = Some(Grid::default());
    let ov = &doc.overlays;
    for (ci, (item, entry)) in doc.curves.iter().zip(&cache.entries).enumerate() {
        let Some(e) = entry else { continue };
        if !item.visible {
            continue;
        }
        let sm = &e.smooth;
        let size = (sm.bbox.1 - sm.bbox.0).length().max(1e-12);
        if ov.curvature_comb && !sm.comb.is_empty() {
            let col = pal.overlay(OverlayId::CurvatureComb);
            // Scale so that the largest tooth is comb_scale × the curve's size.
            let kmax = sm.comb.iter().map(|c| c.kappa.abs()).fold(0.0, f64::max);
            let scale = if kmax > 0.0 {
                ov.comb_scale * size / kmax
            } else {
                0.0
            };
            let tips: Vec<DVec2> = sm
                .comb
                .iter()
                .map(|c| c.point - scale * c.kappa * c.normal)
                .collect();
            for (c, tip) in sm.comb.iter().zip(&tips) {
                s.polyline(
                    vec![c.point, *tip],
                    StrokeStyle::solid(1.0, col.with_alpha(0.6)),
                );
            }
            s.polyline(tips, StrokeStyle::solid(1.5, col));
        }
        if ov.euclidean_evolute {
            let col = pal.overlay(OverlayId::EuclideanEvolute);
            for piece in &sm.evolute {
                s.polyline(piece.clone(), StrokeStyle::solid(1.5, col));
            }
        }
        if ov.affine_evolute {
            let col = pal.overlay(OverlayId::AffineEvolute);
            for piece in &sm.affine_evolute {
                s.polyline(
                    piece.clone(),
                    StrokeStyle::solid(1.5, col).dashed(Dash::new(6.0, 3.0)),
                );
            }
        }
        if ov.affine_normals {
            let col = pal.overlay(OverlayId::AffineNormals);
            let len = 0.08 * size;
            for (p, n) in &sm.affine_normals {
                let l = n.length();
                if l > 0.0 {
                    let tip = *p + *n / l * len;
                    s.polyline(vec![*p, tip], StrokeStyle::solid(1.2, col));
                    let mut m = Marker::new(tip, MarkerShape::Arrowhead, 7.0, col);
                    m.angle = (-(n.y).atan2(n.x)) as f32;
                    m.outline_width = 0.0;
                    s.marker(m);
                }
            }
        }
        if let Some(p) = e
            .polyline
            .as_deref()
            .filter(|_| ov.aal_polyline || ov.discrete_normals || ov.discrete_evolute)
        {
            if ov.aal_polyline {
                let col = pal.overlay(OverlayId::AalPolyline);
                s.polyline(p.vertices.clone(), StrokeStyle::solid(1.5, col));
                for (i, v) in p.vertices.iter().enumerate() {
                    let hov = extras.hovered_vertex == Some((ci, i));
                    let mut m = Marker::new(
                        *v,
                        MarkerShape::Circle,
                        if hov { 9.0 } else { 5.0 },
                        if hov { pal.highlight } else { col },
                    );
                    m.outline_width = 0.0;
                    s.marker(m);
                }
            }
            if ov.discrete_normals {
                let col = pal.overlay(OverlayId::DiscreteNormals);
                for (x, n) in p.vertices.iter().zip(&p.normals) {
                    if let Some(n) = n {
                        // n_i is second-order small: draw it scaled to a readable length.
                        let l = n.length();
                        if l > 0.0 {
                            s.polyline(
                                vec![*x, *x + *n / l * 0.06 * size],
                                StrokeStyle::solid(1.2, col),
                            );
                        }
                    }
                }
            }
            if ov.discrete_evolute {
                let col = pal.overlay(OverlayId::DiscreteEvolute);
                let pts: Vec<DVec2> = p.evolute.iter().flatten().copied().collect();
                for q in &pts {
                    let mut m = Marker::new(*q, MarkerShape::Diamond, 5.0, col);
                    m.outline_width = 0.0;
                    s.marker(m);
                }
            }
        }
        if let Some(d) = e.discrete.as_deref() {
            if ov.bspline && d.bspline.len() >= 2 {
                s.polyline(
                    d.bspline.clone(),
                    StrokeStyle::solid(1.5, pal.overlay(OverlayId::BSpline)),
                );
            }
            if ov.chaikin_levels > 0 {
                let col = pal.overlay(OverlayId::Chaikin);
                let n = d.chaikin.len().max(1) as f32;
                for (l, pts) in d.chaikin.iter().enumerate() {
                    let a = 0.35 + 0.65 * (l as f32 + 1.0) / n;
                    let c = if l + 1 == d.chaikin.len() {
                        col
                    } else {
                        col.with_alpha(a)
                    };
                    s.polyline(pts.clone(), StrokeStyle::solid(1.0, c));
                }
            }
        }
        if ov.fit
            && let Some(f) = e.fit()
        {
            for (ai, (ty, pts)) in f.arcs.iter().enumerate() {
                let hov = extras.hovered_arc == Some((ci, ai));
                s.polyline(
                    pts.clone(),
                    StrokeStyle::solid(if hov { 4.5 } else { 3.0 }, pal.arc(*ty)),
                );
            }
            let col = pal.overlay(OverlayId::Fit);
            let ends = f
                .spline
                .arcs
                .iter()
                .map(|a| a.p0)
                .chain(f.spline.arcs.last().map(|a| a.p2));
            for p in ends {
                let mut m = Marker::new(p, MarkerShape::Cross, 9.0, col);
                m.angle = std::f32::consts::FRAC_PI_4;
                m.outline_width = 0.0;
                s.marker(m);
            }
        }
        // The curve itself; a curve selected whole gets a halo under it.
        let selected = extras.selected_curves.binary_search(&ci).is_ok()
            || (extras.selected_curves.is_empty() && extras.focus == Some(ci));
        let col = if selected {
            pal.curve_selected
        } else {
            pal.curve
        };
        if extras.whole_curves.binary_search(&ci).is_ok() {
            s.polyline(
                e.drawn().to_vec(),
                StrokeStyle::solid(7.0, pal.curve_selected.with_alpha(0.28)),
            );
        }
        s.polyline(
            e.drawn().to_vec(),
            StrokeStyle::solid(if selected { 2.5 } else { 2.0 }, col),
        );
        if ov.control_polygon {
            let cp = item.curve.control_points();
            if cp.len() >= 2 {
                let col = pal.overlay(OverlayId::ControlPolygon);
                s.polyline(
                    cp.clone(),
                    StrokeStyle::solid(1.0, col).dashed(Dash::new(4.0, 3.0)),
                );
                let shapes = marker_shapes(item);
                for (i, p) in cp.iter().enumerate() {
                    let sel = extras.selected_points.binary_search(&(ci, i)).is_ok();
                    let (shape, size) =
                        shapes.get(i).copied().unwrap_or((MarkerShape::Square, 7.0));
                    let mut m = Marker::new(
                        *p,
                        shape,
                        if sel { size + 2.0 } else { size },
                        if sel {
                            pal.handle_selected
                        } else {
                            pal.background
                        },
                    );
                    m.outline = if sel { pal.handle_selected } else { pal.handle };
                    m.outline_width = 1.5;
                    s.marker(m);
                }
            }
        }
        // A B-spline's joints where it is not curvature continuous (its polygon's areas differ
        // there, Käferböck 2.5); inflection joints (Käferböck 4.4) are no defect and not marked.
        if ov.control_polygon
            && let crate::geom::AnyCurve::BSpline { bspline } = &item.curve
        {
            for j in broken_joints(bspline) {
                let c = bspline.control();
                let mut m = Marker::new(
                    0.5 * (c[j] + c[j + 1]),
                    MarkerShape::Circle,
                    13.0,
                    Rgba::TRANSPARENT,
                );
                m.outline = pal.broken_joint;
                m.outline_width = 2.0;
                s.marker(m);
            }
        }
        if ov.critical_points {
            for (_, p) in &sm.inflections {
                s.marker(Marker::new(*p, MarkerShape::Circle, 10.0, pal.inflection));
            }
            for (_, p) in &sm.sextactic {
                s.marker(Marker::new(*p, MarkerShape::Diamond, 10.0, pal.sextactic));
            }
        }
    }
    if let Some(o) = &cache.osculating
        && ov.osculating_conic
    {
        let col = pal.overlay(OverlayId::OsculatingConic);
        for piece in &o.pieces {
            s.polyline(piece.clone(), StrokeStyle::solid(1.5, col));
        }
        let mut m = Marker::new(o.point, MarkerShape::Circle, 12.0, col);
        m.outline = pal.curve;
        s.marker(m);
    }
    if let Some(dc) = &cache.discrete_conics
        && ov.discrete_conics
    {
        let col = pal.overlay(OverlayId::DiscreteConics);
        let dashes = [Some(Dash::new(3.0, 3.0)), None, Some(Dash::new(8.0, 3.0))];
        for (pieces, dash) in dc.pieces.iter().zip(dashes) {
            for piece in pieces {
                let mut st = StrokeStyle::solid(1.3, col);
                st.dash = dash.clone();
                s.polyline(piece.clone(), st);
            }
        }
        if let Some(c) = dc.conics.quad.centre {
            s.marker(Marker::new(c, MarkerShape::Cross, 9.0, col));
        }
    }
    if let Some(h) = extras.highlight {
        let mut m = Marker::new(h, MarkerShape::Circle, 12.0, Rgba::TRANSPARENT);
        m.outline = pal.highlight;
        m.outline_width = 2.5;
        s.marker(m);
    }
    if extras.preview_line.len() >= 2 {
        s.polyline(
            extras.preview_line.clone(),
            StrokeStyle::solid(1.5, pal.preview).dashed(Dash::new(5.0, 4.0)),
        );
    }
    if extras.preview_curve.len() >= 2 {
        s.polyline(
            extras.preview_curve.clone(),
            StrokeStyle::solid(2.0, pal.preview),
        );
    }
    for p in &extras.preview_points {
        s.marker(Marker::new(*p, MarkerShape::Square, 7.0, pal.preview));
    }
    if let Some(p) = extras.snap_target {
        let mut m = Marker::new(p, MarkerShape::Circle, 16.0, Rgba::TRANSPARENT);
        m.outline = pal.highlight;
        m.outline_width = 2.0;
        s.marker(m);
        let mut x = Marker::new(p, MarkerShape::Cross, 10.0, pal.highlight);
        x.outline_width = 0.0;
        s.marker(x);
    }
    if let Some((a, b)) = extras.selection_box {
        let corners = vec![a, DVec2::new(b.x, a.y), b, DVec2::new(a.x, b.y)];
        s.polygon(corners.clone(), pal.preview.with_alpha(0.12));
        s.closed_loop(corners, StrokeStyle::solid(1.0, pal.preview));
    }
    s
}

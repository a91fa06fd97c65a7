//! Light and dark themes: egui visuals and the canvas colours of every overlay (the legend shows
//! the same colours), and the overlay list the side panel and legend walk.

use serde::{Deserialize, Serialize};

use crate::app::document::Overlays;
use crate::geom::conic_spline::ArcType;
use crate::render::Rgba;

/// Light or dark.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ThemeKind {
    /// Dark background.
    #[default]
    Dark,
    /// Light background.
    Light,
}

/// Every toggleable overlay.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OverlayId {
    /// Control polygon.
    ControlPolygon,
    /// Euclidean curvature comb.
    CurvatureComb,
    /// Euclidean evolute.
    EuclideanEvolute,
    /// Inflection and sextactic markers.
    CriticalPoints,
    /// Smooth affine normals.
    AffineNormals,
    /// Smooth affine evolute.
    AffineEvolute,
    /// Osculating conic at the marker.
    OsculatingConic,
    /// Affine arc length polyline.
    AalPolyline,
    /// Discrete affine normals n_i.
    DiscreteNormals,
    /// Discrete affine evolute ξ_i.
    DiscreteEvolute,
    /// Inner, outer and middle osculating conics at one polyline vertex.
    DiscreteConics,
    /// Uniform quadratic B-spline of the polyline.
    BSpline,
    /// Chaikin subdivision of the polyline.
    Chaikin,
    /// The parabolic or conic spline fit (arcs coloured by type, breakpoints marked).
    Fit,
}

impl OverlayId {
    /// All overlays in panel order.
    pub const ALL: [OverlayId; 14] = [
        OverlayId::ControlPolygon,
        OverlayId::CurvatureComb,
        OverlayId::EuclideanEvolute,
        OverlayId::CriticalPoints,
        OverlayId::AffineNormals,
        OverlayId::AffineEvolute,
        OverlayId::OsculatingConic,
        OverlayId::AalPolyline,
        OverlayId::DiscreteNormals,
        OverlayId::DiscreteEvolute,
        OverlayId::DiscreteConics,
        OverlayId::BSpline,
        OverlayId::Chaikin,
        OverlayId::Fit,
    ];

    /// The label in the panel and legend.
    pub fn label(self) -> &'static str {
        match self {
            OverlayId::ControlPolygon => "Control polygon",
            OverlayId::CurvatureComb => "Curvature comb",
            OverlayId::EuclideanEvolute => "Euclidean evolute",
            OverlayId::CriticalPoints => "Inflections / sextactic points",
            OverlayId::AffineNormals => "Affine normals",
            OverlayId::AffineEvolute => "Affine evolute",
            OverlayId::OsculatingConic => "Osculating conic",
            OverlayId::AalPolyline => "Affine arc length polyline",
            OverlayId::DiscreteNormals => "Discrete affine normals n_i",
            OverlayId::DiscreteEvolute => "Discrete affine evolute ξ_i",
            OverlayId::DiscreteConics => "Inner / outer / middle osculating conics",
            OverlayId::BSpline => "Quadratic B-spline of the polyline",
            OverlayId::Chaikin => "Chaikin subdivision",
            OverlayId::Fit => "Parabolic / conic spline fit",
        }
    }

    /// Whether it is on.
    pub fn get(self, o: &Overlays) -> bool {
        match self {
            OverlayId::ControlPolygon => o.control_polygon,
            OverlayId::CurvatureComb => o.curvature_comb,
            OverlayId::EuclideanEvolute => o.euclidean_evolute,
            OverlayId::CriticalPoints => o.critical_points,
            OverlayId::AffineNormals => o.affine_normals,
            OverlayId::AffineEvolute => o.affine_evolute,
            OverlayId::OsculatingConic => o.osculating_conic,
            OverlayId::AalPolyline => o.aal_polyline,
            OverlayId::DiscreteNormals => o.discrete_normals,
            OverlayId::DiscreteEvolute => o.discrete_evolute,
            OverlayId::DiscreteConics => o.discrete_conics,
            OverlayId::BSpline => o.bspline,
            OverlayId::Chaikin => o.chaikin_levels > 0,
            OverlayId::Fit => o.fit,
        }
    }

    /// Switches it.
    pub fn set(self, o: &mut Overlays, on: bool) {
        let slot = match self {
            OverlayId::ControlPolygon => &mut o.control_polygon,
            OverlayId::CurvatureComb => &mut o.curvature_comb,
            OverlayId::EuclideanEvolute => &mut o.euclidean_evolute,
            OverlayId::CriticalPoints => &mut o.critical_points,
            OverlayId::AffineNormals => &mut o.affine_normals,
            OverlayId::AffineEvolute => &mut o.affine_evolute,
            OverlayId::OsculatingConic => &mut o.osculating_conic,
            OverlayId::AalPolyline => &mut o.aal_polyline,
            OverlayId::DiscreteNormals => &mut o.discrete_normals,
            OverlayId::DiscreteEvolute => &mut o.discrete_evolute,
            OverlayId::DiscreteConics => &mut o.discrete_conics,
            OverlayId::BSpline => &mut o.bspline,
            OverlayId::Fit => &mut o.fit,
            OverlayId::Chaikin => {
                o.chaikin_levels = if on { o.chaikin_levels.max(2) } else { 0 };
                return;
            }
        };
        *slot = on;
    }
}

/// Canvas colours of one theme.
#[derive(Debug, Clone, PartialEq)]
pub struct Palette {
    /// Canvas background.
    pub background: Rgba,
    /// Curves.
    pub curve: Rgba,
    /// The selected curve.
    pub curve_selected: Rgba,
    /// Control points.
    pub handle: Rgba,
    /// Selected control points.
    pub handle_selected: Rgba,
    /// Inflection markers.
    pub inflection: Rgba,
    /// Sextactic markers.
    pub sextactic: Rgba,
    /// Highlight (linked hover).
    pub highlight: Rgba,
    /// Tool previews and the selection box.
    pub preview: Rgba,
    /// B-spline joints that are not curvature continuous.
    pub broken_joint: Rgba,
}

impl Palette {
    /// The palette of a theme.
    pub fn of(kind: ThemeKind) -> Palette {
        match kind {
            ThemeKind::Dark => Palette {
                background: Rgba::from_rgba8(24, 26, 30, 255),
                curve: Rgba::from_rgba8(235, 235, 240, 255),
                curve_selected: Rgba::from_rgba8(255, 255, 255, 255),
                handle: Rgba::from_rgba8(150, 160, 175, 255),
                handle_selected: Rgba::from_rgba8(255, 200, 60, 255),
                inflection: Rgba::from_rgba8(255, 80, 80, 255),
                sextactic: Rgba::from_rgba8(80, 220, 120, 255),
                highlight: Rgba::from_rgba8(255, 230, 0, 255),
                preview: Rgba::from_rgba8(120, 180, 255, 220),
                broken_joint: Rgba::from_rgba8(255, 120, 40, 255),
            },
            ThemeKind::Light => Palette {
                background: Rgba::from_rgba8(250, 249, 245, 255),
                curve: Rgba::from_rgba8(20, 20, 25, 255),
                curve_selected: Rgba::from_rgba8(0, 0, 0, 255),
                handle: Rgba::from_rgba8(110, 115, 125, 255),
                handle_selected: Rgba::from_rgba8(220, 120, 0, 255),
                inflection: Rgba::from_rgba8(210, 30, 30, 255),
                sextactic: Rgba::from_rgba8(20, 150, 60, 255),
                highlight: Rgba::from_rgba8(230, 140, 0, 255),
                preview: Rgba::from_rgba8(30, 100, 220, 220),
                broken_joint: Rgba::from_rgba8(220, 90, 0, 255),
            },
        }
    }

    /// The colour of an overlay (shared by canvas and legend).
    pub fn overlay(&self, id: OverlayId) -> Rgba {
        let c = |r, g, b| Rgba::from_rgba8(r, g, b, 255);
        match id {
            OverlayId::ControlPolygon => self.handle.with_alpha(0.8),
            OverlayId::CurvatureComb => c(70, 150, 255),
            OverlayId::EuclideanEvolute => c(170, 110, 255),
            OverlayId::CriticalPoints => self.inflection,
            OverlayId::AffineNormals => c(0, 170, 170),
            OverlayId::AffineEvolute => c(230, 90, 200),
            OverlayId::OsculatingConic => c(255, 150, 40),
            OverlayId::AalPolyline => c(40, 190, 90),
            OverlayId::DiscreteNormals => c(120, 200, 40),
            OverlayId::DiscreteEvolute => c(200, 60, 120),
            OverlayId::DiscreteConics => c(255, 110, 80),
            OverlayId::BSpline => c(90, 200, 255),
            OverlayId::Chaikin => c(200, 200, 90),
            OverlayId::Fit => c(250, 250, 250).with_alpha(0.9),
        }
    }

    /// The colour of a fitted arc of a type (the fit's legend).
    pub fn arc(&self, t: ArcType) -> Rgba {
        let c = |r, g, b| Rgba::from_rgba8(r, g, b, 255);
        match t {
            ArcType::Parabola => c(60, 200, 230),
            ArcType::Ellipse => c(240, 170, 40),
            ArcType::Hyperbola => c(230, 70, 160),
            ArcType::Line => c(150, 150, 150),
        }
    }
}

/// An egui colour from a canvas colour.
pub fn to_color32(c: Rgba) -> egui::Color32 {
    let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    egui::Color32::from_rgba_unmultiplied(q(c.r), q(c.g), q(c.b), q(c.a))
}

/// egui visuals of a theme.
pub fn visuals(kind: ThemeKind) -> egui::Visuals {
    match kind {
        ThemeKind::Dark => egui::Visuals::dark(),
        ThemeKind::Light => egui::Visuals::light(),
    }
}

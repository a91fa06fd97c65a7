//! The document model: curves with names and visibility, the overlay and analysis settings, and
//! the view. Plain serde data; it changes only through the editor's commands (undo, autosave and
//! tests see every change). The project file (`*.conica.json`) wraps it with a version number.

use serde::{Deserialize, Serialize};

use crate::geom::AnyCurve;

/// One curve of the document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveItem {
    /// Shown in the curve list.
    pub name: String,
    /// Hidden curves are neither drawn nor analysed.
    #[serde(default = "yes")]
    pub visible: bool,
    /// The geometry.
    pub curve: AnyCurve,
    /// A path's node types, one per anchor (`app::editor::nodes`); empty, or not one per
    /// anchor, means "read them off the geometry".
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub nodes: Vec<NodeKind>,
}

impl CurveItem {
    /// A visible curve named `name` (node types from its geometry).
    pub fn new(name: impl Into<String>, curve: AnyCurve) -> Self {
        CurveItem {
            name: name.into(),
            visible: true,
            curve,
            nodes: Vec::new(),
        }
    }
}

/// The type of a path's node (anchor): how its two handles move together. One model for the
/// geometry core and the editor: `geom::path_edit`'s (serialised as "corner", "smooth",
/// "symmetric").
pub use crate::geom::path_edit::NodeKind;

fn yes() -> bool {
    true
}

/// Which analysis overlays are shown, with their parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Overlays {
    /// The control polygon of Bézier and path curves.
    pub control_polygon: bool,
    /// The Euclidean curvature comb.
    pub curvature_comb: bool,
    /// Comb tooth length per unit curvature, as a fraction of the curve's size.
    pub comb_scale: f64,
    /// Teeth per curve.
    pub comb_density: usize,
    /// The Euclidean evolute.
    pub euclidean_evolute: bool,
    /// Inflection and sextactic point markers.
    pub critical_points: bool,
    /// Smooth affine normals.
    pub affine_normals: bool,
    /// The smooth affine evolute.
    pub affine_evolute: bool,
    /// The osculating conic at a marker dragged along the curve.
    pub osculating_conic: bool,
    /// The marker's parameter on the selected curve (fraction of its domain).
    pub osculating_at: f64,
    /// The affine arc length polyline with its vertices.
    pub aal_polyline: bool,
    /// Discrete affine normals n_i.
    pub discrete_normals: bool,
    /// The discrete affine evolute ξ_i.
    pub discrete_evolute: bool,
    /// Inner, outer and middle osculating conics at one polyline vertex.
    pub discrete_conics: bool,
    /// The vertex index for the discrete conics when the cursor is not over the polyline.
    pub discrete_conic_index: usize,
    /// The uniform quadratic B-spline of the polyline.
    pub bspline: bool,
    /// Chaikin subdivision levels to draw (0 = none).
    pub chaikin_levels: u32,
    /// The parabolic or conic spline fit.
    pub fit: bool,
}

impl Default for Overlays {
    fn default() -> Self {
        Self {
            control_polygon: true,
            curvature_comb: false,
            comb_scale: 0.15,
            comb_density: 200,
            euclidean_evolute: false,
            critical_points: true,
            affine_normals: false,
            affine_evolute: false,
            osculating_conic: false,
            osculating_at: 0.5,
            aal_polyline: true,
            discrete_normals: false,
            discrete_evolute: false,
            discrete_conics: false,
            discrete_conic_index: 10,
            bspline: false,
            chaikin_levels: 0,
            fit: false,
        }
    }
}

/// Parameters of the affine arc length polyline (Käferböck section 4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PolylineSettings {
    /// Number of edges n.
    pub edges: usize,
    /// Samples |p| of the parabolic replacement curve (`None`: `geom::aal::default_samples`).
    pub samples: Option<usize>,
    /// Golden-section stopping tolerance (relative to the search bracket).
    pub tolerance: f64,
    /// Values l left out of ψ next to an inflection.
    pub skip: usize,
}

impl Default for PolylineSettings {
    fn default() -> Self {
        Self {
            edges: 60,
            samples: None,
            tolerance: crate::geom::aal::DEFAULT_TOLERANCE,
            skip: 2,
        }
    }
}

/// Parabolic or conic spline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FitKind {
    /// Bitangent parabolic arcs.
    Parabolic,
    /// Optimal bitangent conic arcs.
    Conic,
}

/// Parameters of the spline fit (Ghosh–Petitjean–Vegter).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FitSettings {
    /// Parabolic or conic.
    pub kind: FitKind,
    /// The Hausdorff tolerance ε.
    pub epsilon: f64,
    /// ε relative to the curve's bounding-box diagonal (else absolute).
    pub relative: bool,
}

impl Default for FitSettings {
    fn default() -> Self {
        Self {
            kind: FitKind::Conic,
            epsilon: 1e-3,
            relative: true,
        }
    }
}

/// The canvas view: the document point at the centre and the zoom (screen pixels per unit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct View {
    /// Document point at the canvas centre.
    pub center: [f64; 2],
    /// Pixels per document unit.
    pub zoom: f64,
}

impl Default for View {
    fn default() -> Self {
        Self {
            center: [0.0, 0.0],
            zoom: 50.0,
        }
    }
}

/// The whole document.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Document {
    /// The curves, in drawing order.
    pub curves: Vec<CurveItem>,
    /// Overlay toggles and parameters.
    #[serde(default)]
    pub overlays: Overlays,
    /// Affine arc length polyline parameters.
    #[serde(default)]
    pub polyline: PolylineSettings,
    /// Spline fit parameters.
    #[serde(default)]
    pub fit: FitSettings,
    /// The view.
    #[serde(default)]
    pub view: View,
}

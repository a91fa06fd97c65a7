//! [`AnyCurve`]: one of the document's curve kinds, dispatching [`ParamCurve`] to it.

use glam::{DAffine2, DVec2};

use super::bezier::Bezier;
use super::bspline::QuadraticBSpline;
use super::conic_path::ConicPath;
use super::curve::{Derivs, ParamCurve};
use super::formula::FormulaCurve;
use super::path::Path;

/// A Bézier curve, a path of line/quadratic/cubic segments, a formula curve, a uniform quadratic
/// B-spline or a chain of conic arcs.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum AnyCurve {
    /// One Bézier curve of any degree.
    Bezier {
        /// The curve.
        bezier: Bezier,
    },
    /// A path.
    Path {
        /// The path.
        path: Path,
    },
    /// A formula curve `x(t); y(t)` on a range.
    Formula {
        /// The curve.
        formula: FormulaCurve,
    },
    /// A uniform quadratic B-spline (its control polygon is editable; curvature continuous at
    /// a joint iff the neighbouring areas A_j, A_{j+1} of the polygon are equal, Käferböck 2.5).
    #[serde(rename = "bspline")]
    BSpline {
        /// The curve.
        bspline: QuadraticBSpline,
    },
    /// A chain of conic arcs and segments (an optimal conic spline kept as a curve).
    Conic {
        /// The curve.
        conic: ConicPath,
    },
}

impl From<ConicPath> for AnyCurve {
    fn from(conic: ConicPath) -> Self {
        AnyCurve::Conic { conic }
    }
}

impl From<Bezier> for AnyCurve {
    fn from(bezier: Bezier) -> Self {
        AnyCurve::Bezier { bezier }
    }
}

impl From<Path> for AnyCurve {
    fn from(path: Path) -> Self {
        AnyCurve::Path { path }
    }
}

impl From<QuadraticBSpline> for AnyCurve {
    fn from(bspline: QuadraticBSpline) -> Self {
        AnyCurve::BSpline { bspline }
    }
}

impl From<FormulaCurve> for AnyCurve {
    fn from(formula: FormulaCurve) -> Self {
        AnyCurve::Formula { formula }
    }
}

impl AnyCurve {
    /// "bezier", "path", "formula", "bspline" or "conic".
    pub fn kind_name(&self) -> &'static str {
        match self {
            AnyCurve::Bezier { .. } => "bezier",
            AnyCurve::Path { .. } => "path",
            AnyCurve::Formula { .. } => "formula",
            AnyCurve::BSpline { .. } => "bspline",
            AnyCurve::Conic { .. } => "conic",
        }
    }

    /// The Bézier degree, where the curve is one Bézier.
    pub fn degree(&self) -> Option<usize> {
        match self {
            AnyCurve::Bezier { bezier } => Some(bezier.degree()),
            _ => None,
        }
    }

    /// Editable control points (Bézier and path curves; formula curves have none).
    pub fn control_points(&self) -> Vec<DVec2> {
        match self {
            AnyCurve::Bezier { bezier } => bezier.points().to_vec(),
            AnyCurve::Path { path } => {
                let mut pts = Vec::new();
                for (i, s) in path.segments().iter().enumerate() {
                    let skip = usize::from(i > 0);
                    pts.extend_from_slice(&s.points()[skip..]);
                }
                pts
            }
            AnyCurve::Formula { .. } => Vec::new(),
            AnyCurve::BSpline { bspline } => bspline.control().to_vec(),
            AnyCurve::Conic { conic } => conic.joints(),
        }
    }

    /// The image under an affine map (a formula curve is returned unchanged and `None`: its text
    /// cannot be mapped exactly).
    pub fn transformed(&self, map: &DAffine2) -> Option<AnyCurve> {
        match self {
            AnyCurve::Bezier { bezier } => Some(bezier.transformed(map).into()),
            AnyCurve::Path { path } => Some(path.transformed(map).into()),
            AnyCurve::Formula { .. } => None,
            AnyCurve::BSpline { bspline } => {
                let c = bspline
                    .control()
                    .iter()
                    .map(|p| map.transform_point2(*p))
                    .collect();
                QuadraticBSpline::new(c).ok().map(Into::into)
            }
            AnyCurve::Conic { conic } => conic.transformed(map).map(Into::into),
        }
    }
}

impl ParamCurve for AnyCurve {
    fn domain(&self) -> (f64, f64) {
        match self {
            AnyCurve::Bezier { bezier } => bezier.domain(),
            AnyCurve::Path { path } => path.domain(),
            AnyCurve::Formula { formula } => formula.domain(),
            AnyCurve::BSpline { bspline } => bspline.domain(),
            AnyCurve::Conic { conic } => conic.domain(),
        }
    }
    fn derivs(&self, t: f64, order: usize) -> Derivs {
        match self {
            AnyCurve::Bezier { bezier } => bezier.derivs(t, order),
            AnyCurve::Path { path } => path.derivs(t, order),
            AnyCurve::Formula { formula } => formula.derivs(t, order),
            AnyCurve::BSpline { bspline } => bspline.derivs(t, order),
            AnyCurve::Conic { conic } => conic.derivs(t, order),
        }
    }
    fn breaks(&self) -> Vec<f64> {
        match self {
            AnyCurve::Bezier { bezier } => bezier.breaks(),
            AnyCurve::Path { path } => path.breaks(),
            AnyCurve::Formula { formula } => formula.breaks(),
            AnyCurve::BSpline { bspline } => bspline.breaks(),
            AnyCurve::Conic { conic } => conic.breaks(),
        }
    }
    fn bernstein_pieces(&self) -> Option<Vec<(Bezier, f64, f64)>> {
        match self {
            AnyCurve::Bezier { bezier } => bezier.bernstein_pieces(),
            AnyCurve::Path { path } => path.bernstein_pieces(),
            AnyCurve::Formula { formula } => formula.bernstein_pieces(),
            AnyCurve::BSpline { bspline } => bspline.bernstein_pieces(),
            AnyCurve::Conic { conic } => conic.bernstein_pieces(),
        }
    }
    fn conic_chain_signs(&self) -> Option<Vec<f64>> {
        match self {
            AnyCurve::Conic { conic } => conic.conic_chain_signs(),
            _ => None,
        }
    }
}

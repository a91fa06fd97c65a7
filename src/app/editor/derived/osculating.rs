//! The osculating conic at the marker, with its read-outs.

use glam::DVec2;

use super::*;
use crate::geom::invariants::{affine_curvature, euclidean_curvature, osculating_conic};
use crate::geom::{AnyCurve, ConicKind, ParamCurve};

/// The osculating conic at a marker, with its read-outs.
#[derive(Debug, Clone, PartialEq)]
pub struct OsculatingReadout {
    /// The curve index.
    pub curve: usize,
    /// The parameter.
    pub t: f64,
    /// The point.
    pub point: DVec2,
    /// Euclidean curvature κ.
    pub kappa: f64,
    /// Radius 1/|κ|.
    pub radius: f64,
    /// Affine curvature k.
    pub k: f64,
    /// Ellipse, parabola or hyperbola (None at inflections).
    pub kind: Option<ConicKind>,
    /// Sampled conic pieces near the point.
    pub pieces: Vec<Vec<DVec2>>,
}

/// The osculating conic at `t` sampled over a range around the point (ellipses whole).
pub fn osculating_readout(curve: &AnyCurve, index: usize, t: f64, size: f64) -> OsculatingReadout {
    let point = curve.eval(t);
    let kappa = euclidean_curvature(curve, t);
    let k = affine_curvature(curve, t);
    let (kind, pieces) = match osculating_conic(curve, t) {
        Some((conic, kind)) => {
            let pieces = match conic.parametrization(point) {
                Some(par) => {
                    let th0 = par.param_of(point);
                    let (span, count) = match kind {
                        ConicKind::Ellipse => (std::f64::consts::PI, 400),
                        _ => (12.0, 2400),
                    };
                    // Keep what lies within twice the curve's size of the point.
                    let reach = 2.0 * size.max(1e-9);
                    let pts = par.sample(th0 - span, th0 + span, count);
                    split_pieces(
                        pts.into_iter()
                            .map(|q| ((q - point).length() < reach).then_some(q)),
                        point,
                        reach,
                    )
                }
                None => Vec::new(),
            };
            (Some(kind), pieces)
        }
        None => (None, Vec::new()),
    };
    OsculatingReadout {
        curve: index,
        t,
        point,
        kappa,
        radius: 1.0 / kappa.abs(),
        k,
        kind,
        pieces,
    }
}

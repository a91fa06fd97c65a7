//! The affine arc length polyline of a curve (`geom::aal`, Käferböck section 4) and what is
//! derived from it: discrete normals, ξ_i, the quadratic B-spline and Chaikin levels, the
//! discrete osculating conics.

use glam::DVec2;

use super::*;
use crate::app::document::PolylineSettings;
use crate::geom::aal::{AalParams, AalPolyline, affine_arc_length_polyline};
use crate::geom::bspline::QuadraticBSpline;
use crate::geom::discrete::{OsculatingConics, affine_evolute, chaikin, discrete_affine_normals};
use crate::geom::{AnyCurve, Conic, ConicKind};

/// The affine arc length polyline of one curve (`geom::aal`, Käferböck section 4) and its
/// discrete invariants.
#[derive(Debug, Clone, PartialEq)]
pub struct PolylineDerived {
    /// The settings it was computed for.
    pub settings: PolylineSettings,
    /// Vertices x_0..x_n.
    pub vertices: Vec<DVec2>,
    /// Curve parameters of the vertices (as `geom::aal` reports them).
    pub params: Vec<f64>,
    /// The smooth curve's affine arc length at each vertex's parameter (the plot's x axis).
    pub r: Vec<f64>,
    /// κ^m_i = k_i |A|^(−2/3) (Käferböck eq. (7)).
    pub kappa_m: Vec<Option<f64>>,
    /// Discrete affine normals n_i.
    pub normals: Vec<Option<DVec2>>,
    /// Discrete affine evolute ξ_i.
    pub evolute: Vec<Option<DVec2>>,
    /// The full result of `geom::aal::affine_arc_length_polyline`.
    pub aal: AalPolyline,
}

/// The `geom::aal` parameters of the document's polyline settings.
pub fn aal_params(settings: &PolylineSettings) -> AalParams {
    let mut p = AalParams::new(settings.edges);
    p.samples = settings.samples;
    p.tolerance = settings.tolerance;
    p.skip = settings.skip;
    p
}

/// Linear interpolation of the samples' total affine arc length at parameter `t` (clamped to
/// the sampled range).
pub fn r_at(samples: &[Sample], t: f64) -> f64 {
    let Some(first) = samples.first() else {
        return 0.0;
    };
    let i = samples.partition_point(|s| s.t < t);
    if i == 0 {
        return first.r;
    }
    let Some(b) = samples.get(i) else {
        return samples.last().map_or(0.0, |s| s.r);
    };
    let a = samples[i - 1];
    let f = if b.t > a.t {
        (t - a.t) / (b.t - a.t)
    } else {
        0.0
    };
    a.r + f * (b.r - a.r)
}

/// The affine arc length polyline of `curve` with the document's settings
/// (`geom::aal::affine_arc_length_polyline`) and its discrete invariants; `samples` are the
/// curve's smooth samples (for the vertices' affine arc length r). Errors are `geom`'s message.
pub fn polyline_derived(
    curve: &AnyCurve,
    settings: &PolylineSettings,
    samples: &[Sample],
) -> Result<PolylineDerived, DerivedError> {
    let aal = affine_arc_length_polyline(curve, &aal_params(settings))?;
    let vertices = aal.vertices.clone();
    Ok(PolylineDerived {
        settings: settings.clone(),
        r: aal.params.iter().map(|&t| r_at(samples, t)).collect(),
        params: aal.params.clone(),
        kappa_m: aal.kappa_m.clone(),
        normals: discrete_affine_normals(&vertices),
        evolute: affine_evolute(&vertices),
        vertices,
        aal,
    })
}

/// Relative area tolerance for the discrete osculating conics of the polyline (`geom::aal`
/// builds A_i equal to rounding; quadruples across a piece boundary fail it).
pub const DISCRETE_AAL_TOL: f64 = 1e-6;

/// Polyline-derived curves that depend on overlay parameters.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DiscreteExtras {
    /// The uniform quadratic B-spline of the vertices, sampled.
    pub bspline: Vec<DVec2>,
    /// Chaikin levels 1..=L.
    pub chaikin: Vec<Vec<DVec2>>,
}

/// The three discrete osculating conics at one vertex (Käferböck Theorem 2), sampled.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteConicsReadout {
    /// Curve index.
    pub curve: usize,
    /// Vertex index i (the quadruple x_{i−1}..x_{i+2}).
    pub index: usize,
    /// The conics and the quadruple's invariants.
    pub conics: OsculatingConics,
    /// Sampled inner, outer, middle conics.
    pub pieces: [Vec<Vec<DVec2>>; 3],
}

/// Samples a conic near `near` within `reach` of it.
pub fn sample_conic(conic: &Conic, near: DVec2, reach: f64) -> Vec<Vec<DVec2>> {
    let Some(par) = conic.parametrization(near) else {
        return Vec::new();
    };
    let th0 = par.param_of(near);
    let (span, count) = match conic.kind() {
        ConicKind::Ellipse => (std::f64::consts::PI, 400),
        _ => (12.0, 2400),
    };
    let pts = par.sample(th0 - span, th0 + span, count);
    split_pieces(
        pts.into_iter()
            .map(|q| ((q - near).length() < reach).then_some(q)),
        near,
        reach,
    )
}

pub(super) fn discrete_extras(p: &PolylineDerived, levels: u32) -> DiscreteExtras {
    let bspline = QuadraticBSpline::new(p.vertices.clone())
        .and_then(|b| b.to_quadratic_beziers())
        .map(|segs| {
            let mut out = Vec::new();
            for (j, s) in segs.iter().enumerate() {
                for k in usize::from(j > 0)..=16 {
                    out.push(s.eval(k as f64 / 16.0));
                }
            }
            out
        })
        .unwrap_or_default();
    let chaikin = (1..=levels as usize)
        .filter_map(|l| chaikin(&p.vertices, l).ok())
        .collect();
    DiscreteExtras { bspline, chaikin }
}

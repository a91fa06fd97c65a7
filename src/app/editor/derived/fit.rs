//! The spline fit (`geom::conic_spline`, Ghosh–Petitjean–Vegter) and ψ(t1) of the polyline's
//! first piece (Käferböck section 4.2).

use glam::DVec2;

use super::*;
use crate::app::document::FitSettings;
use crate::geom::AnyCurve;
use crate::geom::aal::affine_arc_length_polyline;
use crate::geom::conic_spline::{
    ArcType, ConicSpline, SplineOptions, Tolerance, optimal_spline_observed,
};

/// The spline fit of one curve (`geom::conic_spline`, Ghosh–Petitjean–Vegter) with its arcs
/// sampled for drawing.
#[derive(Debug, Clone, PartialEq)]
pub struct FitDerived {
    /// The settings it was computed for.
    pub settings: FitSettings,
    /// The spline and its certificate.
    pub spline: ConicSpline,
    /// Each arc's type and points (arc ends exact).
    pub arcs: Vec<(ArcType, Vec<DVec2>)>,
}

/// Points per drawn fitted arc.
pub const ARC_SAMPLES: usize = 32;

/// The tolerance of the document's fit settings.
pub fn fit_tolerance(settings: &FitSettings) -> Tolerance {
    crate::app::layers::fit_tolerance(settings.epsilon, settings.relative)
}

/// The optimal parabolic or conic spline of `curve` within the settings' ε
/// (`optimal_parabolic_spline` / `optimal_conic_spline`, exactly as `geom` computes it).
pub fn fit_derived(curve: &AnyCurve, settings: &FitSettings) -> Result<FitDerived, DerivedError> {
    fit_derived_observed(curve, settings, &mut |_| true)
}

/// [`fit_derived`] with progress and cancellation
/// ([`crate::geom::conic_spline::optimal_spline_observed`]: `observe(fraction)` returning false
/// stops the search).
pub fn fit_derived_observed(
    curve: &AnyCurve,
    settings: &FitSettings,
    observe: &mut dyn FnMut(f64) -> bool,
) -> Result<FitDerived, DerivedError> {
    let tol = fit_tolerance(settings);
    let kind = crate::app::layers::spline_kind(settings.kind);
    let spline = optimal_spline_observed(curve, tol, kind, &SplineOptions::default(), observe)?;
    let arcs = spline
        .arcs
        .iter()
        .map(|a| {
            let pts = match &a.arc {
                Some(arc) => arc.sample(ARC_SAMPLES),
                None => vec![a.p0, a.p2],
            };
            (a.arc_type, pts)
        })
        .collect();
    Ok(FitDerived {
        settings: settings.clone(),
        spline,
        arcs,
    })
}

/// ψ(t1) of the first piece of a curve's polyline around its optimum (Käferböck section 4.2,
/// Fig. 11's companion): t1 over a fifth of the golden section's initial bracket centred on the
/// optimum, the other pieces at their optimum; values where the construction fails are left out.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PsiDerived {
    /// (t1, ψ) pairs, t1 in the replacement curve's parameter.
    pub points: Vec<[f64; 2]>,
    /// The optimal t1 found by the golden section.
    pub optimum: f64,
}

/// Points of the ψ(t1) plot.
pub const PSI_POINTS: usize = 48;

/// Evaluates ψ(t1) of piece 0 at [`PSI_POINTS`] + 1 values around its optimum.
pub fn psi_derived(curve: &AnyCurve, poly: &PolylineDerived) -> Result<PsiDerived, DerivedError> {
    let pieces = &poly.aal.pieces;
    let first = pieces.first().ok_or(DerivedError::NoPolylinePiece)?;
    // Around the optimum: a tenth of the golden section's initial bracket on each side (further
    // out the construction often leaves the curve and ψ is undefined).
    let (b0, b1) = first.golden.initial_bracket;
    let w = 0.1 * (b1 - b0);
    let opt = first.golden.t1;
    let (lo, hi) = ((opt - w).max(b0), (opt + w).min(b1));
    let mut params = aal_params(&poly.settings);
    let base: Vec<f64> = pieces.iter().map(|p| p.golden.t1).collect();
    let mut points = Vec::with_capacity(PSI_POINTS + 1);
    for i in 0..=PSI_POINTS {
        let t1 = lo + (hi - lo) * i as f64 / PSI_POINTS as f64;
        let mut fixed = base.clone();
        fixed[0] = t1;
        params.fixed_t1 = Some(fixed);
        if let Ok(p) = affine_arc_length_polyline(curve, &params)
            && let Some(q) = p.pieces.first()
            && q.psi.is_finite()
        {
            points.push([t1, q.psi]);
        }
    }
    Ok(PsiDerived {
        points,
        optimum: first.golden.t1,
    })
}

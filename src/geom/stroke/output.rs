//! The pencil's outputs beyond the cubic path: the curvature-continuous quadratic B-spline
//! (Käferböck sections 2.5, 4, 4.4) and the parabolic/conic spline selection.

use super::super::aal::{AalParams, affine_arc_length_polyline};
use super::super::bspline::QuadraticBSpline;
use super::super::critical::inflections;
use super::super::curve::GeomError;
use super::super::path::Path;
use super::{StrokeFit, hausdorff_distance};

/// Which curve the pencil produces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum StrokeOutputKind {
    /// The smoothing spline's cubic path.
    CubicPath,
    /// Curvature-continuous uniform quadratic B-splines with AAL control polygons.
    QuadraticBSpline,
    /// Optimal parabolic spline within ε (Ghosh–Petitjean–Vegter).
    ParabolicSpline,
    /// Optimal conic spline within ε (Ghosh–Petitjean–Vegter).
    ConicSpline,
}

/// Errors of [`stroke_output`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StrokeError {
    /// The geometry failed (bad input, degenerate stroke).
    #[error(transparent)]
    Geom(#[from] GeomError),
    /// The parabolic/conic spline output needs `geom::conic_spline`, which this build lacks.
    #[error("the parabolic/conic spline output is not available in this build")]
    ConicSplineUnavailable,
}

/// An output curve of [`stroke_output`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum StrokeOutput {
    /// See [`StrokeOutputKind::CubicPath`].
    CubicPath(Path),
    /// See [`StrokeOutputKind::QuadraticBSpline`].
    QuadraticBSpline(StrokeBSpline),
}

/// The B-spline output: one B-spline per corner-free run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StrokeBSpline {
    /// Per run, in order.
    pub runs: Vec<RunBSpline>,
}

impl StrokeBSpline {
    /// Total number of control points.
    pub fn control_point_count(&self) -> usize {
        self.runs.iter().map(|r| r.spline.control().len()).sum()
    }
}

/// The B-spline of one corner-free run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunBSpline {
    /// The uniform quadratic B-spline; its control polygon is the AAL polyline.
    pub spline: QuadraticBSpline,
    /// Number of polygon edges n.
    pub edges: usize,
    /// Vertex index ranges (first, last) of the inflection-free pieces (shared vertices at the
    /// inflections); A_i is constant within each.
    pub pieces: Vec<(usize, usize)>,
    /// Measured two-sided distance (Hausdorff, [`hausdorff_distance`]) to the run's smooth curve.
    pub distance: f64,
}

// ---------------------------------------------------------------------------------------------
// B-spline output.

/// The run's path extended at both ends by `e0`, `e1` (arc length, approximately): the end
/// segments' polynomials continued beyond u = 0 and u = 1.
fn extended(path: &Path, e0: f64, e1: f64) -> Result<Path, GeomError> {
    let mut segs = path.segments().to_vec();
    let n = segs.len();
    let v0 = segs[0].derivative(0.0, 1).length();
    let v1 = segs[n - 1].derivative(1.0, 1).length();
    if !(v0 > 0.0 && v1 > 0.0) {
        return Err(GeomError::Degenerate(
            "zero end velocity of a stroke run".into(),
        ));
    }
    let du0 = (e0 / v0).min(0.5);
    let du1 = (e1 / v1).min(0.5);
    if n == 1 {
        segs[0] = segs[0].segment(-du0, 1.0 + du1);
    } else {
        segs[0] = segs[0].segment(-du0, 1.0);
        segs[n - 1] = segs[n - 1].segment(0.0, 1.0 + du1);
    }
    Path::from_beziers(segs, false)
}

/// The B-spline of one run for n edges: the AAL polyline of the run extended by half an edge at
/// each end (the quadratic B-spline starts and ends at the midpoints of the first and last
/// edges), two rounds.
fn run_bspline_for(
    run: &Path,
    edges: usize,
) -> Result<(QuadraticBSpline, Vec<(usize, usize)>), GeomError> {
    let mut ext = extended(run, 0.0, 0.0)?;
    let mut params = AalParams::new(edges);
    params.samples = None;
    let mut last = None;
    for _ in 0..2 {
        let poly = affine_arc_length_polyline(&ext, &params)?;
        let v = &poly.vertices;
        let k = v.len();
        if k < 3 {
            return Err(GeomError::Degenerate("AAL polyline too short".into()));
        }
        let e0 = 0.5 * (v[1] - v[0]).length();
        let e1 = 0.5 * (v[k - 1] - v[k - 2]).length();
        last = Some(poly);
        ext = extended(run, e0, e1)?;
    }
    let poly = affine_arc_length_polyline(&ext, &params).or_else(|e| last.ok_or(e))?;
    let pieces = poly.pieces.iter().map(|p| (p.first, p.last)).collect();
    Ok((QuadraticBSpline::new(poly.vertices)?, pieces))
}

/// One trial n of the B-spline search: the spline, its pieces and its measured distance.
type Trial = (QuadraticBSpline, Vec<(usize, usize)>, f64);

/// Samples per smooth piece used when measuring output accuracy.
const MEASURE_SAMPLES: usize = 24;

/// The curvature-continuous quadratic B-splines of a fit (Käferböck sections 2.5, 4 and 4.4):
/// for each corner-free run, the uniform quadratic B-spline whose control polygon is the affine
/// arc length polyline of the run (via [`affine_arc_length_polyline`]; constant A_i on each
/// inflection-free piece, so the spline is curvature continuous at every joint inside a piece,
/// pieces joined at the inflections with a shared vertex). n is the smallest number of edges with
/// Hausdorff distance ≤ `accuracy` to the run: doubling from a lower bound until the accuracy is
/// met, bisection between the last failure and the first success, then a monotone check that
/// n − 1 and n − 2 fail too (if one passes, the search continues below it).
///
/// Errors: accuracy not finite or ≤ 0 ([`GeomError::Invalid`]); a run the AAL construction
/// cannot handle (straight, cusp) ([`GeomError::Degenerate`]); no n up to 4096 meets the accuracy
/// ([`GeomError::NoConvergence`]).
pub fn stroke_bspline(fit: &StrokeFit, accuracy: f64) -> Result<StrokeBSpline, GeomError> {
    if !(accuracy.is_finite() && accuracy > 0.0) {
        return Err(GeomError::Invalid(format!(
            "accuracy must be finite and > 0, got {accuracy}"
        )));
    }
    let mut runs = Vec::new();
    for run in &fit.runs {
        let path = &run.path;
        let nin = inflections(path).len();
        let mut cache: std::collections::BTreeMap<usize, Option<Trial>> = Default::default();
        let mut try_n = |n: usize| -> Option<Trial> {
            cache
                .entry(n)
                .or_insert_with(|| {
                    let (sp, pieces) = run_bspline_for(path, n).ok()?;
                    let d = hausdorff_distance(&sp, path, MEASURE_SAMPLES);
                    (d.is_finite()).then_some((sp, pieces, d))
                })
                .clone()
        };
        let ok = |r: &Option<Trial>| r.as_ref().is_some_and(|r| r.2 <= accuracy);
        let n_min = 2 * (nin + 1) + 1;
        let mut lo = n_min - 1; // fails (or below the range)
        let mut hi = n_min;
        while !ok(&try_n(hi)) {
            lo = hi;
            hi *= 2;
            if hi > 4096 {
                return Err(GeomError::NoConvergence(format!(
                    "no B-spline with ≤ 4096 edges within {accuracy}"
                )));
            }
        }
        loop {
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                if ok(&try_n(mid)) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            // Monotone check below the candidate.
            let below = (1..=2)
                .filter_map(|k| hi.checked_sub(k))
                .filter(|&n| n >= n_min)
                .find(|&n| ok(&try_n(n)));
            match below {
                Some(n) => {
                    hi = n;
                    lo = n_min.saturating_sub(1).max(n.saturating_sub(n / 2 + 1));
                    while lo >= n_min && ok(&try_n(lo)) {
                        hi = lo;
                        lo = n_min.saturating_sub(1).max(lo / 2);
                    }
                }
                None => break,
            }
        }
        let (spline, pieces, distance) = try_n(hi)
            .ok_or_else(|| GeomError::NoConvergence("B-spline search lost its candidate".into()))?;
        runs.push(RunBSpline {
            spline,
            edges: hi,
            pieces,
            distance,
        });
    }
    Ok(StrokeBSpline { runs })
}

/// The output the user chose. The parabolic/conic spline kinds give
/// [`StrokeError::ConicSplineUnavailable`] (this build has no `geom::conic_spline`).
pub fn stroke_output(
    fit: &StrokeFit,
    kind: StrokeOutputKind,
    accuracy: f64,
) -> Result<StrokeOutput, StrokeError> {
    match kind {
        StrokeOutputKind::CubicPath => Ok(StrokeOutput::CubicPath(fit.path.clone())),
        StrokeOutputKind::QuadraticBSpline => Ok(StrokeOutput::QuadraticBSpline(stroke_bspline(
            fit, accuracy,
        )?)),
        StrokeOutputKind::ParabolicSpline | StrokeOutputKind::ConicSpline => {
            Err(StrokeError::ConicSplineUnavailable)
        }
    }
}

//! A curve's smooth overlays: parameter samples with s, r, κ, k, the comb, evolutes, inflections
//! and sextactic points (everything independent of the polyline settings and of the view).

use glam::DVec2;

use crate::geom::critical::critical_points;
use crate::geom::invariants::{
    CombTooth, affine_curvature, affine_frame, curvature_comb, euclidean_curvature,
    euclidean_evolute, smooth_affine_evolute,
};
use crate::geom::{AnyCurve, ParamCurve, det};
use crate::render::flatten::{FlattenError, flatten_samples};

/// Parameter samples per curve for plots and sampled overlays.
pub const PLOT_SAMPLES: usize = 400;
/// Smooth affine normals drawn per curve.
pub const NORMAL_COUNT: usize = 40;

/// One sample of the smooth curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Parameter.
    pub t: f64,
    /// f(t).
    pub point: DVec2,
    /// Euclidean arc length from the start.
    pub s: f64,
    /// Total affine arc length ∫|det(f', f'')|^(1/3) from the start.
    pub r: f64,
    /// Euclidean curvature κ.
    pub kappa: f64,
    /// Affine curvature k (NaN at inflections).
    pub k: f64,
}

/// What one curve's smooth overlays need (independent of the polyline settings and of the
/// view).
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothDerived {
    /// The whole curve flattened to [`SmoothDerived::coarse_tol`] (its size times
    /// [`COARSE_FLATTEN`]): drawn as it is while a pixel is larger than that, refined near the
    /// view ([`CurveEntry::view`]) when zoomed in further.
    pub flattened: Vec<DVec2>,
    /// The parameters of the vertices of [`SmoothDerived::flattened`].
    pub flattened_t: Vec<f64>,
    /// The tolerance of [`SmoothDerived::flattened`] (document units).
    pub coarse_tol: f64,
    /// The coarse flattening hit [`COARSE_MAX_POINTS`] (a pathological curve: its drawing is
    /// simplified).
    pub coarse_simplified: bool,
    /// A parameter where the curve (or a derivative up to the second) is not a finite number:
    /// it is not drawn there, and the polyline and the fit are not attempted.
    pub undefined_at: Option<f64>,
    /// Uniform parameter samples with s, r, κ, k.
    pub samples: Vec<Sample>,
    /// Inflections (t, point).
    pub inflections: Vec<(f64, DVec2)>,
    /// Sextactic points (t, point).
    pub sextactic: Vec<(f64, DVec2)>,
    /// Cusps and other singular points, f' = 0 (t, point).
    pub cusps: Vec<(f64, DVec2)>,
    /// Curvature comb teeth.
    pub comb: Vec<CombTooth>,
    /// Euclidean evolute pieces (split where κ = 0 or the point runs off).
    pub evolute: Vec<Vec<DVec2>>,
    /// Smooth affine normals: (point, affine normal vector n).
    pub affine_normals: Vec<(DVec2, DVec2)>,
    /// Smooth affine evolute pieces.
    pub affine_evolute: Vec<Vec<DVec2>>,
    /// Bounding box of the flattened curve.
    pub bbox: (DVec2, DVec2),
}

/// Splits a sampled locus into drawable pieces: undefined points, points farther than 50·size
/// from `centre`, and jumps longer than `size` break it.
pub(super) fn split_pieces(
    pts: impl Iterator<Item = Option<DVec2>>,
    centre: DVec2,
    size: f64,
) -> Vec<Vec<DVec2>> {
    let mut out: Vec<Vec<DVec2>> = Vec::new();
    let mut cur: Vec<DVec2> = Vec::new();
    let limit = 50.0 * size.max(1e-12);
    for p in pts {
        match p {
            Some(q) if q.is_finite() && (q - centre).length() < limit => {
                // A jump of more than the curve's size breaks the piece (passing through ∞).
                if let Some(&last) = cur.last()
                    && (q - last).length() > size
                {
                    out.push(std::mem::take(&mut cur));
                }
                cur.push(q);
            }
            _ => {
                if !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out.retain(|v| v.len() >= 2);
    out
}

/// The coarse flattening's tolerance relative to the curve's size.
pub const COARSE_FLATTEN: f64 = 1e-4;
/// Most vertices of a coarse flattening.
pub const COARSE_MAX_POINTS: usize = 200_000;
/// Most vertices the view flattenings of all curves hold together (24 bytes each on the GPU):
/// past it a curve is drawn with a coarser tolerance, and the canvas says so.
pub const VIEW_POINT_BUDGET: usize = 1 << 20;

/// A size for a curve before it is flattened: the diagonal of the box of 65 samples and its
/// control points (0 for a point or a curve that does not evaluate).
pub fn curve_size(curve: &AnyCurve) -> f64 {
    let (a, b) = curve.domain();
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    let pts = (0..=64)
        .map(|i| curve.eval(a + (b - a) * f64::from(i) / 64.0))
        .chain(curve.control_points());
    for p in pts.filter(|p| p.is_finite()) {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    let d = (hi - lo).length();
    if d.is_finite() { d } else { 0.0 }
}

/// Computes a curve's smooth overlays (`comb_density`: the number of teeth).
pub fn smooth_derived(curve: &AnyCurve, comb_density: usize) -> SmoothDerived {
    let size = curve_size(curve);
    // A point (size 0) flattens to its ends whatever the tolerance.
    let coarse_tol = (COARSE_FLATTEN * size).max(f64::MIN_POSITIVE);
    let (coarse, mut undefined_at) = match flatten_samples(curve, coarse_tol, COARSE_MAX_POINTS) {
        Ok(c) => (c, None),
        Err(FlattenError::NotFinite { t }) => (Vec::new(), Some(t)),
        Err(FlattenError::Input(_)) => (Vec::new(), None),
    };
    let coarse_simplified = coarse.len() >= COARSE_MAX_POINTS;
    let flattened: Vec<DVec2> = coarse.iter().map(|s| s.1).collect();
    let flattened_t: Vec<f64> = coarse.iter().map(|s| s.0).collect();
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for p in &flattened {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    if flattened.is_empty() {
        lo = DVec2::ZERO;
        hi = DVec2::ZERO;
    }
    let size = (hi - lo).length();
    let (a, b) = curve.domain();
    let n = PLOT_SAMPLES;
    let mut samples = Vec::with_capacity(n + 1);
    let (mut s, mut r) = (0.0, 0.0);
    let mut prev: Option<(DVec2, f64)> = None;
    for i in 0..=n {
        let t = a + (b - a) * i as f64 / n as f64;
        let d = curve.derivs(t, 2);
        if undefined_at.is_none() && !(d[0].is_finite() && d[1].is_finite() && d[2].is_finite()) {
            undefined_at = Some(t);
        }
        let speed = d[1].length();
        let phi = det(d[1], d[2]).abs().cbrt();
        if let Some((v0, p0)) = prev {
            let h = (b - a) / n as f64;
            s += 0.5 * h * (v0.length() + speed);
            r += 0.5 * h * (p0 + phi);
        }
        prev = Some((d[1], phi));
        samples.push(Sample {
            t,
            point: d[0],
            s,
            r,
            kappa: euclidean_curvature(curve, t),
            k: affine_curvature(curve, t),
        });
    }
    let pts =
        |v: Vec<f64>| -> Vec<(f64, DVec2)> { v.into_iter().map(|t| (t, curve.eval(t))).collect() };
    let (cusp, infl, sext) = critical_points(curve, true);
    let mid = 0.5 * (lo + hi);
    let evolute = split_pieces(
        samples.iter().map(|sm| euclidean_evolute(curve, sm.t)),
        mid,
        size,
    );
    let affine_evolute = split_pieces(
        samples.iter().map(|sm| smooth_affine_evolute(curve, sm.t)),
        mid,
        size,
    );
    let affine_normals = (0..=NORMAL_COUNT)
        .filter_map(|i| {
            let t = a + (b - a) * i as f64 / NORMAL_COUNT as f64;
            let (_, nrm) = affine_frame(curve, t);
            nrm.is_finite().then(|| (curve.eval(t), nrm))
        })
        .collect();
    SmoothDerived {
        flattened,
        flattened_t,
        coarse_tol,
        coarse_simplified,
        undefined_at,
        samples,
        inflections: pts(infl),
        sextactic: pts(sext),
        cusps: pts(cusp),
        comb: curvature_comb(curve, comb_density.clamp(2, 5000)),
        evolute,
        affine_normals,
        affine_evolute,
        bbox: (lo, hi),
    }
}

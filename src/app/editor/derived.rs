//! The derived-geometry cache: everything the overlays and plots show, per curve, recomputed
//! only when that curve (or the settings it depends on) changed. Polylines whose cost is large
//! (many samples) are computed on a [`Worker`] thread; the last good result stays until the new
//! one is ready.

use std::sync::Arc;

use glam::DVec2;

use super::worker::{JobCtl, Worker};
use crate::app::document::{Document, PolylineSettings};
use crate::geom::critical::{inflections, sextactic_points};
use crate::geom::bspline::QuadraticBSpline;
use crate::geom::discrete::{
    OsculatingConics, affine_evolute, affine_polyline_coords, chaikin, discrete_affine_normals,
    osculating_conics,
};
use crate::geom::invariants::{
    CombTooth, affine_curvature, affine_frame, curvature_comb, euclidean_curvature,
    euclidean_evolute, osculating_conic, smooth_affine_evolute,
};
use crate::geom::{AnyCurve, Conic, ConicKind, ParamCurve, det};
use crate::render::{doc_tolerance, flatten_curve};

/// Parameter samples per curve for plots and sampled overlays.
pub const PLOT_SAMPLES: usize = 400;
/// Smooth affine normals drawn per curve.
pub const NORMAL_COUNT: usize = 40;
/// Polylines with at least this many samples are computed on the worker thread.
pub const BACKGROUND_SAMPLES: usize = 50_000;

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

/// What one curve's smooth overlays need (independent of the polyline settings).
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothDerived {
    /// The curve flattened for drawing.
    pub flattened: Vec<DVec2>,
    /// Uniform parameter samples with s, r, κ, k.
    pub samples: Vec<Sample>,
    /// Inflections (t, point).
    pub inflections: Vec<(f64, DVec2)>,
    /// Sextactic points (t, point).
    pub sextactic: Vec<(f64, DVec2)>,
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

/// The affine arc length polyline of one curve and its discrete invariants.
#[derive(Debug, Clone, PartialEq)]
pub struct PolylineDerived {
    /// The settings it was computed for.
    pub settings: PolylineSettings,
    /// Vertices x_0..x_n.
    pub vertices: Vec<DVec2>,
    /// Curve parameters of the vertices.
    pub params: Vec<f64>,
    /// Total affine arc length at each vertex.
    pub r: Vec<f64>,
    /// κ^m_i = k_i |A|^(−2/3) (Käferböck eq. (7)), with k_i from eq. (4).
    pub kappa_m: Vec<Option<f64>>,
    /// Discrete affine normals n_i.
    pub normals: Vec<Option<DVec2>>,
    /// Discrete affine evolute ξ_i.
    pub evolute: Vec<Option<DVec2>>,
}

/// The equal-affine-arc-length polyline of a curve: vertices x_i = f(t_i) with
/// ∫_{a}^{t_i} |det(f', f'')|^(1/3) dt = i·S/n, S the total affine arc length (Käferböck
/// section 4's starting point; the paper's construction then refines it to exactly equal
/// areas A = det(x_i − x_{i−1}, x_{i+1} − x_i), which `geom::aal` implements — the editor uses
/// that when it lands on main). The integral is Simpson's rule on `samples` cells; t_i by
/// linear inversion within a cell. Each vertex's κ^m_i = k_i |Ā_i|^(−2/3), with k_i of
/// Käferböck eq. (4) and Ā_i the mean of A_i and A_{i+1}.
///
/// Degenerate input: fewer than 2 edges or 2 samples, or a curve with zero total affine length
/// (a straight line) → `None`; `None` also when cancelled.
pub fn equal_affine_length_polyline(
    curve: &impl ParamCurve,
    settings: &PolylineSettings,
    ctl: Option<&JobCtl>,
) -> Option<PolylineDerived> {
    let n = settings.edges;
    let m = settings.samples;
    if n < 2 || m < 2 {
        return None;
    }
    let (a, b) = curve.domain();
    let phi = |t: f64| {
        let d = curve.derivs(t, 2);
        det(d[1], d[2]).abs().cbrt()
    };
    let h = (b - a) / m as f64;
    let mut cum = Vec::with_capacity(m + 1);
    cum.push(0.0);
    let mut f0 = phi(a);
    for j in 0..m {
        if j % 4096 == 0
            && let Some(c) = ctl
        {
            if c.cancelled() {
                return None;
            }
            c.set_progress(j as f32 / m as f32);
        }
        let t0 = a + h * j as f64;
        let f1 = phi(t0 + 0.5 * h);
        let f2 = phi(t0 + h);
        let prev = cum[j];
        cum.push(prev + h / 6.0 * (f0 + 4.0 * f1 + f2));
        f0 = f2;
    }
    let total = cum[m];
    if !(total.is_finite() && total > 0.0) {
        return None;
    }
    let mut params = Vec::with_capacity(n + 1);
    let mut r = Vec::with_capacity(n + 1);
    let mut j = 0usize;
    for i in 0..=n {
        let target = total * i as f64 / n as f64;
        while j + 1 < m && cum[j + 1] < target {
            j += 1;
        }
        let (c0, c1) = (cum[j], cum[j + 1]);
        let frac = if c1 > c0 {
            ((target - c0) / (c1 - c0)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let t = if i == n { b } else { a + h * (j as f64 + frac) };
        params.push(t);
        r.push(target);
    }
    let vertices: Vec<DVec2> = params.iter().map(|&t| curve.eval(t)).collect();
    let (aa, bb) = affine_polyline_coords(&vertices);
    let mut kappa_m = vec![None; n + 1];
    for i in 1..n.saturating_sub(1) {
        if let (Some(ai), Some(ai1), Some(bi)) = (aa[i], aa[i + 1], bb[i]) {
            let am = 0.5 * (ai + ai1);
            // Across an inflection A changes sign: no curvature there.
            if am != 0.0 && ai * ai1 > 0.0 {
                let k = 2.0 - bi / am;
                kappa_m[i] = Some(k * am.abs().powf(-2.0 / 3.0));
            }
        }
    }
    Some(PolylineDerived {
        settings: settings.clone(),
        normals: discrete_affine_normals(&vertices),
        evolute: affine_evolute(&vertices),
        vertices,
        params,
        r,
        kappa_m,
    })
}

/// Splits a sampled locus into drawable pieces: undefined points, points farther than 50·size
/// from `centre`, and jumps longer than `size` break it.
fn split_pieces(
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

/// Computes a curve's smooth overlays. `flatten_tol` is in document units; `comb_density` the
/// number of teeth.
pub fn smooth_derived(curve: &AnyCurve, flatten_tol: f64, comb_density: usize) -> SmoothDerived {
    let flattened = flatten_curve(curve, flatten_tol).unwrap_or_default();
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
    let pts = |v: Vec<f64>| -> Vec<(f64, DVec2)> { v.into_iter().map(|t| (t, curve.eval(t))).collect() };
    let mid = 0.5 * (lo + hi);
    let evolute = split_pieces(samples.iter().map(|sm| euclidean_evolute(curve, sm.t)), mid, size);
    let affine_evolute =
        split_pieces(samples.iter().map(|sm| smooth_affine_evolute(curve, sm.t)), mid, size);
    let affine_normals = (0..=NORMAL_COUNT)
        .filter_map(|i| {
            let t = a + (b - a) * i as f64 / NORMAL_COUNT as f64;
            let (_, nrm) = affine_frame(curve, t);
            nrm.is_finite().then(|| (curve.eval(t), nrm))
        })
        .collect();
    SmoothDerived {
        flattened,
        samples,
        inflections: pts(inflections(curve)),
        sextactic: pts(sextactic_points(curve)),
        comb: curvature_comb(curve, comb_density.clamp(2, 5000)),
        evolute,
        affine_normals,
        affine_evolute,
        bbox: (lo, hi),
    }
}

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
                        pts.into_iter().map(|q| ((q - point).length() < reach).then_some(q)),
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

/// Relative area tolerance for the discrete osculating conics of the editor's polyline (equal
/// affine arc length sampling gives areas equal only to O(h); `geom::aal`'s exact polylines
/// would pass 1e-9).
pub const DISCRETE_AAL_TOL: f64 = 0.05;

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
        pts.into_iter().map(|q| ((q - near).length() < reach).then_some(q)),
        near,
        reach,
    )
}

fn discrete_extras(p: &PolylineDerived, levels: u32) -> DiscreteExtras {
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

/// The cache entry of one curve.
#[derive(Debug)]
pub struct CurveEntry {
    key_curve: AnyCurve,
    key_tol: f64,
    key_density: usize,
    /// Smooth overlays.
    pub smooth: Arc<SmoothDerived>,
    /// The polyline (the last good one while a background job runs).
    pub polyline: Option<Arc<PolylineDerived>>,
    poly_key: Option<(AnyCurve, PolylineSettings)>,
    worker: Worker<PolylineDerived>,
    /// B-spline and Chaikin levels of the polyline.
    pub discrete: Option<Arc<DiscreteExtras>>,
    discrete_key: Option<(usize, u32)>,
}

impl CurveEntry {
    /// Whether a background polyline job is running.
    pub fn pending(&self) -> bool {
        self.worker.pending()
    }
    /// Progress of the background job.
    pub fn progress(&self) -> Option<f32> {
        self.worker.progress()
    }
}

/// Counters of what the last updates recomputed (for tests and the status bar).
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct CacheStats {
    /// Smooth recomputations.
    pub smooth: u64,
    /// Polyline computations started (synchronous or background).
    pub polyline: u64,
}

/// The per-curve cache.
#[derive(Debug, Default)]
pub struct DerivedCache {
    /// Entries, parallel to `doc.curves`.
    pub entries: Vec<Option<CurveEntry>>,
    /// Osculating conic read-out for the selected curve.
    pub osculating: Option<OsculatingReadout>,
    osc_key: Option<(AnyCurve, f64)>,
    /// What was recomputed so far.
    pub stats: CacheStats,
    /// The polyline vertex under the cursor (curve, index), set by the app before `update`.
    pub hovered_vertex: Option<(usize, usize)>,
    /// Discrete osculating conics at the hovered (or chosen) vertex.
    pub discrete_conics: Option<DiscreteConicsReadout>,
    dconic_key: Option<(usize, usize, usize)>,
    /// Bumped whenever anything in the cache changed.
    pub generation: u64,
}

/// The flattening tolerance for a scale (physical pixels per unit), bucketed to powers of two so
/// that small zoom changes do not re-flatten: ≤ 0.1 px at any scale up to the bucket's top.
pub fn flatten_tolerance(scale: f64) -> f64 {
    let bucket = if scale.is_finite() && scale > 0.0 {
        2f64.powf(scale.log2().ceil())
    } else {
        1.0
    };
    let t = doc_tolerance(0.1, bucket);
    if t.is_finite() { t } else { 1e-3 }
}

impl DerivedCache {
    /// An empty cache.
    pub fn new() -> Self {
        DerivedCache::default()
    }

    /// Brings the cache up to date with `doc` at `scale` physical px per unit; `osc_curve` is
    /// the curve the osculating marker is on. Returns true if anything changed.
    pub fn update(&mut self, doc: &Document, scale: f64, osc_curve: Option<usize>) -> bool {
        let tol = flatten_tolerance(scale);
        let mut changed = false;
        self.entries.resize_with(doc.curves.len(), || None);
        for (i, item) in doc.curves.iter().enumerate() {
            let slot = &mut self.entries[i];
            let fresh = match slot {
                Some(e) => {
                    e.key_curve != item.curve
                        || e.key_tol != tol
                        || e.key_density != doc.overlays.comb_density
                }
                None => true,
            };
            if fresh {
                let smooth = Arc::new(smooth_derived(&item.curve, tol, doc.overlays.comb_density));
                self.stats.smooth += 1;
                changed = true;
                match slot {
                    Some(e) => {
                        e.smooth = smooth;
                        e.key_curve = item.curve.clone();
                        e.key_tol = tol;
                        e.key_density = doc.overlays.comb_density;
                    }
                    None => {
                        *slot = Some(CurveEntry {
                            key_curve: item.curve.clone(),
                            key_tol: tol,
                            key_density: doc.overlays.comb_density,
                            smooth,
                            polyline: None,
                            poly_key: None,
                            worker: Worker::new(),
                            discrete: None,
                            discrete_key: None,
                        });
                    }
                }
            }
            let Some(e) = slot.as_mut() else { continue };
            let want = (item.curve.clone(), doc.polyline.clone());
            if e.poly_key.as_ref() != Some(&want) {
                self.stats.polyline += 1;
                if doc.polyline.samples >= BACKGROUND_SAMPLES {
                    let (c, st) = want.clone();
                    e.worker
                        .submit(move |ctl| equal_affine_length_polyline(&c, &st, Some(ctl)));
                } else {
                    // Cheap: compute now; a background job still running is superseded.
                    e.worker.supersede();
                    e.polyline =
                        equal_affine_length_polyline(&item.curve, &doc.polyline, None).map(Arc::new);
                    changed = true;
                }
                e.poly_key = Some(want);
            }
            if e.worker.poll()
                && let Some((_, r)) = e.worker.latest()
            {
                e.polyline = Some(Arc::new(r.clone()));
                changed = true;
            }
            let levels = doc.overlays.chaikin_levels.min(8);
            let want_d = e.polyline.as_ref().map(|p| (Arc::as_ptr(p) as usize, levels));
            if e.discrete_key != want_d {
                e.discrete = e.polyline.as_deref().map(|p| Arc::new(discrete_extras(p, levels)));
                e.discrete_key = want_d;
                changed = true;
            }
        }
        if self.entries.len() > doc.curves.len() {
            self.entries.truncate(doc.curves.len());
            changed = true;
        }
        // Osculating conic on the chosen curve.
        let osc = osc_curve.and_then(|ci| doc.curves.get(ci).map(|it| (ci, it)));
        match osc {
            Some((ci, it)) if doc.overlays.osculating_conic => {
                let key = (it.curve.clone(), doc.overlays.osculating_at);
                if self.osc_key.as_ref() != Some(&key) || self.osculating.as_ref().map(|o| o.curve) != Some(ci) {
                    let (a, b) = it.curve.domain();
                    let t = a + (b - a) * doc.overlays.osculating_at.clamp(0.0, 1.0);
                    let size = self.entries[ci]
                        .as_ref()
                        .map(|e| (e.smooth.bbox.1 - e.smooth.bbox.0).length())
                        .unwrap_or(1.0);
                    self.osculating = Some(osculating_readout(&it.curve, ci, t, size));
                    self.osc_key = Some(key);
                    changed = true;
                }
            }
            _ => {
                if self.osculating.take().is_some() {
                    changed = true;
                }
                self.osc_key = None;
            }
        }
        // Discrete osculating conics at the hovered vertex or the chosen index.
        let want = if doc.overlays.discrete_conics {
            match self.hovered_vertex {
                Some((ci, i)) => Some((ci, i)),
                None => osc_curve.map(|ci| (ci, doc.overlays.discrete_conic_index)),
            }
        } else {
            None
        };
        let key = want.and_then(|(ci, i)| {
            let p = self.entries.get(ci)?.as_ref()?.polyline.as_ref()?;
            Some((ci, i, Arc::as_ptr(p) as usize))
        });
        if key != self.dconic_key {
            self.discrete_conics = key.and_then(|(ci, i, _)| {
                let e = self.entries.get(ci)?.as_ref()?;
                let p = e.polyline.as_ref()?;
                let x = &p.vertices;
                if i == 0 || i + 2 >= x.len() {
                    return None;
                }
                let conics = osculating_conics(&[x[i - 1], x[i], x[i + 1], x[i + 2]], DISCRETE_AAL_TOL).ok()?;
                let near = 0.5 * (x[i] + x[i + 1]);
                let reach = 1.5 * (e.smooth.bbox.1 - e.smooth.bbox.0).length().max(1e-9);
                let pieces = [conics.inner, conics.outer, conics.middle].map(|c| sample_conic(&c, near, reach));
                Some(DiscreteConicsReadout {
                    curve: ci,
                    index: i,
                    conics,
                    pieces,
                })
            });
            self.dconic_key = key;
            changed = true;
        }
        if changed {
            self.generation += 1;
        }
        changed
    }

    /// Whether any background job is running.
    pub fn pending(&self) -> bool {
        self.entries.iter().flatten().any(CurveEntry::pending)
    }

    /// Mean progress of the running background jobs.
    pub fn progress(&self) -> Option<f32> {
        let p: Vec<f32> = self.entries.iter().flatten().filter_map(CurveEntry::progress).collect();
        (!p.is_empty()).then(|| p.iter().sum::<f32>() / p.len() as f32)
    }

    /// The bounding box of all visible curves.
    pub fn bbox(&self, doc: &Document) -> Option<(DVec2, DVec2)> {
        let mut out: Option<(DVec2, DVec2)> = None;
        for (e, it) in self.entries.iter().zip(&doc.curves) {
            if let (Some(e), true) = (e, it.visible) {
                if e.smooth.flattened.is_empty() {
                    continue;
                }
                let (lo, hi) = e.smooth.bbox;
                out = Some(match out {
                    Some((a, b)) => (a.min(lo), b.max(hi)),
                    None => (lo, hi),
                });
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Bezier;

    #[test]
    fn parabola_polyline_has_equal_areas_and_zero_curvature() {
        // f(t) = (t, t²): det(f', f'') = 2, so the affine arc length is 2^(1/3) t: equal affine
        // length means equal parameter steps, and a parabola's affine curvature is 0.
        let b = Bezier::new(vec![DVec2::new(0.0, 0.0), DVec2::new(0.5, 0.0), DVec2::new(1.0, 1.0)])
            .expect("bezier");
        let st = PolylineSettings {
            edges: 10,
            samples: 200,
            ..PolylineSettings::default()
        };
        let p = equal_affine_length_polyline(&b, &st, None).expect("polyline");
        for (i, t) in p.params.iter().enumerate() {
            assert!((t - i as f64 / 10.0).abs() < 1e-9, "t_{i} = {t}");
        }
        for k in p.kappa_m.iter().flatten() {
            assert!(k.abs() < 1e-6, "κ^m = {k}");
        }
        assert!((p.r[10] - 2f64.cbrt()).abs() < 1e-9);
    }

    #[test]
    fn circle_kappa_m_approaches_the_affine_curvature() {
        // Unit circle: affine curvature k = 1 (|det| = 1, κ = 1: k = κ^(4/3) = 1).
        let c = crate::geom::formula::FormulaCurve::parse("cos(t); sin(t)", "0, 2*pi").expect("formula");
        let st = PolylineSettings {
            edges: 200,
            samples: 2000,
            ..PolylineSettings::default()
        };
        let p = equal_affine_length_polyline(&c, &st, None).expect("polyline");
        for k in p.kappa_m.iter().flatten() {
            assert!((k - 1.0).abs() < 1e-3, "κ^m = {k}");
        }
    }

    #[test]
    fn straight_line_gives_none() {
        let b = Bezier::new(vec![DVec2::ZERO, DVec2::new(1.0, 1.0)]).expect("bezier");
        assert!(equal_affine_length_polyline(&b, &PolylineSettings::default(), None).is_none());
    }
}

//! The derived-geometry cache: everything the overlays and plots show, per curve, recomputed
//! only when that curve (or the settings it depends on) changed. The affine arc length polyline
//! (`geom::aal`), the spline fit (`geom::conic_spline`) and ψ(t1) are [`Slot`]s: computed on the
//! UI thread while that is quick, on a [`Worker`] thread once a run took longer than
//! [`SYNC_BUDGET_MS`]; the last good result stays until the new one is ready, and a superseded
//! result is dropped.

mod fit;
mod osculating;
mod polyline;
mod slot;
mod smooth;

pub use fit::*;
pub use osculating::*;
pub use polyline::*;
pub use slot::*;
pub use smooth::*;

use std::sync::Arc;

use glam::DVec2;

use crate::app::document::{Document, FitKind, FitSettings, PolylineSettings};
use crate::geom::aal::default_samples;
use crate::geom::discrete::osculating_conics;
use crate::geom::{AnyCurve, GeomError, ParamCurve};
use crate::render::Region;
use crate::render::flatten::{ViewFlattening, doc_tolerance, flatten_visible};

/// Why a derived result (polyline, fit, ψ plot) is missing: shown in its place.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DerivedError {
    /// The geometry refused the curve (`geom`'s kind and data).
    #[error(transparent)]
    Geom(#[from] GeomError),
    /// The curve does not evaluate at a parameter (its formula or range).
    #[error(
        "the curve is not defined at t = {t:.6} (a coordinate or a derivative is not a finite \
         number): change its formula or its range"
    )]
    Undefined {
        /// The first parameter found where it does not evaluate.
        t: f64,
    },
    /// The polyline has no piece to plot ψ(t1) of.
    #[error("no polyline piece")]
    NoPolylinePiece,
}

/// What a curve's view flattening is made for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CanvasView {
    /// The region near the view that is flattened finely (the viewport with a margin).
    pub region: Region,
    /// The flattening tolerance (document units, ≤ 0.1 physical px).
    pub tolerance: f64,
}

/// The cache entry of one curve.
#[derive(Debug)]
pub struct CurveEntry {
    key_curve: AnyCurve,
    key_density: usize,
    /// Smooth overlays.
    pub smooth: Arc<SmoothDerived>,
    /// The curve flattened near the view to the view's tolerance (`None` while the coarse
    /// flattening is fine enough: then that is drawn).
    pub view: Option<Arc<ViewFlattening>>,
    view_key: Option<(CanvasView, usize)>,
    /// The affine arc length polyline.
    pub poly: Slot<PolyKey, PolylineDerived>,
    /// The polyline (the last good one while a background job runs).
    pub polyline: Option<Arc<PolylineDerived>>,
    /// The spline fit.
    pub fit: Slot<(AnyCurve, FitSettings), FitDerived>,
    /// ψ(t1) of the polyline's first piece.
    pub psi: Slot<(AnyCurve, ById<PolylineDerived>), PsiDerived>,
    /// B-spline and Chaikin levels of the polyline.
    pub discrete: Option<Arc<DiscreteExtras>>,
    /// (polyline run, levels) the extras were made for (a run count, not an address: a freed
    /// result's address can be reused by the next).
    discrete_key: Option<(u64, u32)>,
}

impl CurveEntry {
    /// The vertices the canvas draws (NaN separates runs): the view flattening, else the coarse
    /// one.
    pub fn drawn(&self) -> &[DVec2] {
        match &self.view {
            Some(v) => &v.points,
            None => &self.smooth.flattened,
        }
    }

    /// Whether the drawing of this curve is simpler than the view asks for (a vertex budget).
    pub fn simplified(&self) -> bool {
        self.smooth.coarse_simplified || self.view.as_ref().is_some_and(|v| v.simplified)
    }

    /// Whether a background job of this curve is running.
    pub fn pending(&self) -> bool {
        self.poly.pending() || self.fit.pending() || self.psi.pending()
    }
    /// Progress of the background jobs.
    pub fn progress(&self) -> Option<f32> {
        [
            self.poly.progress(),
            self.fit.progress(),
            self.psi.progress(),
        ]
        .into_iter()
        .flatten()
        .reduce(f32::min)
    }
    /// The current fit.
    pub fn fit(&self) -> Option<&FitDerived> {
        self.fit.value.as_deref()
    }
}

/// Counters of what the last updates recomputed (for tests and the status bar).
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct CacheStats {
    /// Smooth recomputations.
    pub smooth: u64,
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
    dconic_key: Option<(usize, usize, u64)>,
    /// Where slow computations run.
    pub policy: BackgroundPolicy,
    /// Compute ψ(t1) for this curve (the plot tab is open).
    pub want_psi: Option<usize>,
    /// Compute the fit even when its overlay is off (the Hausdorff plot is open).
    pub want_fit: bool,
    /// Bumped whenever anything in the cache changed.
    pub generation: u64,
    /// The region of the canvas's view with its margin (set by the app before `update`; `None`:
    /// the coarse flattenings only).
    pub view_region: Option<Region>,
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
        let mut changed = false;
        let ov = &doc.overlays;
        let policy = self.policy;
        // Near the view, curves are flattened to 0.1 px at `scale` (bucketed to powers of 2).
        let view = self.view_region.map(|region| CanvasView {
            region,
            tolerance: flatten_tolerance(scale),
        });
        let visible = doc.curves.iter().filter(|c| c.visible).count().max(1);
        let budget = (VIEW_POINT_BUDGET / visible).max(4096);
        self.entries.resize_with(doc.curves.len(), || None);
        for (i, item) in doc.curves.iter().enumerate() {
            let slot = &mut self.entries[i];
            let fresh = match slot {
                Some(e) => e.key_curve != item.curve || e.key_density != ov.comb_density,
                None => true,
            };
            if fresh {
                let smooth = Arc::new(smooth_derived(&item.curve, ov.comb_density));
                self.stats.smooth += 1;
                changed = true;
                match slot {
                    Some(e) => {
                        e.smooth = smooth;
                        e.key_curve = item.curve.clone();
                        e.key_density = ov.comb_density;
                        // The old curve's fine flattening goes too (when the new curve needs
                        // none, `view_key` stays `None` and nothing below would replace it).
                        e.view = None;
                        e.view_key = None;
                    }
                    None => {
                        *slot = Some(CurveEntry {
                            key_curve: item.curve.clone(),
                            key_density: ov.comb_density,
                            smooth,
                            view: None,
                            view_key: None,
                            poly: Slot::default(),
                            polyline: None,
                            fit: Slot::default(),
                            psi: Slot::default(),
                            discrete: None,
                            discrete_key: None,
                        });
                    }
                }
            }
            if let Some(e) = slot.as_mut() {
                // The fine flattening near the view, where a pixel is smaller than the coarse
                // tolerance.
                let want = view
                    .filter(|v| item.visible && v.tolerance < e.smooth.coarse_tol)
                    .map(|v| (v, budget));
                if e.view_key != want {
                    e.view = want.map(|(v, budget)| {
                        let coarse: Vec<(f64, DVec2)> = e
                            .smooth
                            .flattened_t
                            .iter()
                            .copied()
                            .zip(e.smooth.flattened.iter().copied())
                            .collect();
                        Arc::new(flatten_visible(
                            &item.curve,
                            &coarse,
                            e.smooth.coarse_tol,
                            v.tolerance,
                            &v.region,
                            budget,
                        ))
                    });
                    e.view_key = want;
                    changed = true;
                }
            }
            let Some(e) = slot.as_mut() else { continue };
            let active = item.visible;
            // The polyline depends on the curve and its settings; its r values on the samples,
            // which change with the curve only (the flattening tolerance does not move them).
            // (Always computed: the affine curvature plot shows κ^m_i.)
            let poly_want = active.then(|| {
                (
                    item.curve.clone(),
                    doc.polyline.clone(),
                    ById(e.smooth.clone()),
                )
            });
            // Compare without the samples' identity (they follow the curve).
            let poly_want = match (&poly_want, &e.poly.key) {
                (Some(w), Some(k)) if w.0 == k.0 && w.1 == k.1 => Some(k.clone()),
                _ => poly_want,
            };
            // Cost ∝ samples × edges (preprocessing and golden-section constructions).
            let poly_ratio = match (&poly_want, &e.poly.key) {
                (Some(w), Some(k)) => {
                    let cost = |s: &PolylineSettings| {
                        let n = s.edges.max(2) as f64;
                        s.samples.unwrap_or_else(|| default_samples(s.edges)) as f64 * n
                    };
                    cost(&w.1) / cost(&k.1)
                }
                _ => 1.0,
            };
            let undefined = e.smooth.undefined_at.map(|t| DerivedError::Undefined { t });
            changed |= match (&poly_want, &undefined) {
                (Some(w), Some(msg)) => e.poly.fail(w.clone(), msg.clone()),
                _ => e
                    .poly
                    .update(poly_want, policy, poly_ratio, compute_polyline),
            };
            let newest = e.poly.value.clone();
            if e.polyline.as_ref().map(Arc::as_ptr) != newest.as_ref().map(Arc::as_ptr) {
                e.polyline = newest;
                changed = true;
            }
            let fit_want = (active && (ov.fit || self.want_fit))
                .then(|| (item.curve.clone(), doc.fit.clone()));
            // Arc count ∝ ε^(−1/4) (parabolic) or ε^(−1/5) (conic), Cor. 5.2.
            let fit_ratio = match (&fit_want, &e.fit.key) {
                (Some(w), Some(k)) if w.1.kind == k.1.kind && w.1.relative == k.1.relative => {
                    let p = if w.1.kind == FitKind::Parabolic {
                        0.25
                    } else {
                        0.2
                    };
                    (k.1.epsilon / w.1.epsilon).powf(p)
                }
                _ => 1.0,
            };
            changed |= match (&fit_want, &undefined) {
                (Some(w), Some(msg)) => e.fit.fail(w.clone(), msg.clone()),
                _ => e.fit.update(fit_want, policy, fit_ratio, compute_fit),
            };
            let psi_want = match (&e.polyline, self.want_psi) {
                (Some(p), Some(ci)) if ci == i && active => {
                    Some((item.curve.clone(), ById(p.clone())))
                }
                _ => None,
            };
            changed |= e.psi.update(psi_want, policy, 1.0, compute_psi);
            let levels = ov.chaikin_levels.min(8);
            let want_d = e.polyline.as_ref().map(|_| (e.poly.runs, levels));
            if e.discrete_key != want_d {
                e.discrete = e
                    .polyline
                    .as_deref()
                    .map(|p| Arc::new(discrete_extras(p, levels)));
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
            Some((ci, it)) if ov.osculating_conic => {
                let key = (it.curve.clone(), ov.osculating_at);
                if self.osc_key.as_ref() != Some(&key)
                    || self.osculating.as_ref().map(|o| o.curve) != Some(ci)
                {
                    let (a, b) = it.curve.domain();
                    let t = a + (b - a) * ov.osculating_at.clamp(0.0, 1.0);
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
        let want = if ov.discrete_conics {
            match self.hovered_vertex {
                Some((ci, i)) => Some((ci, i)),
                None => osc_curve.map(|ci| (ci, ov.discrete_conic_index)),
            }
        } else {
            None
        };
        let key = want.and_then(|(ci, i)| {
            let e = self.entries.get(ci)?.as_ref()?;
            e.polyline.as_ref()?;
            Some((ci, i, e.poly.runs))
        });
        if key != self.dconic_key {
            self.discrete_conics = key.and_then(|(ci, i, _)| {
                let e = self.entries.get(ci)?.as_ref()?;
                let p = e.polyline.as_ref()?;
                let x = &p.vertices;
                if i == 0 || i + 2 >= x.len() {
                    return None;
                }
                let conics =
                    osculating_conics(&[x[i - 1], x[i], x[i + 1], x[i + 2]], DISCRETE_AAL_TOL)
                        .ok()?;
                let near = 0.5 * (x[i] + x[i + 1]);
                let reach = 1.5 * (e.smooth.bbox.1 - e.smooth.bbox.0).length().max(1e-9);
                let pieces = [conics.inner, conics.outer, conics.middle]
                    .map(|c| sample_conic(&c, near, reach));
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
        let p: Vec<f32> = self
            .entries
            .iter()
            .flatten()
            .filter_map(CurveEntry::progress)
            .collect();
        (!p.is_empty()).then(|| p.iter().sum::<f32>() / p.len() as f32)
    }

    /// The bounding box of all visible curves and their control points.
    pub fn bbox(&self, doc: &Document) -> Option<(DVec2, DVec2)> {
        let mut out: Option<(DVec2, DVec2)> = None;
        for (e, it) in self.entries.iter().zip(&doc.curves) {
            if let (Some(e), true) = (e, it.visible) {
                if e.smooth.flattened.is_empty() {
                    continue;
                }
                let (mut lo, mut hi) = e.smooth.bbox;
                for p in it.curve.control_points().iter().filter(|p| p.is_finite()) {
                    lo = lo.min(*p);
                    hi = hi.max(*p);
                }
                out = Some(match out {
                    Some((a, b)) => (a.min(lo), b.max(hi)),
                    None => (lo, hi),
                });
            }
        }
        out
    }
}

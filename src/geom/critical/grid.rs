//! The grid side of [`super`]: curves without polynomial structure (formula curves) sampled on
//! [`GRID_SAMPLES`] intervals per smooth piece, each sample's D = det(f', f'') with its
//! flat-aware sign (the module docs of [`super`]: a flat sample is straight to rounding), the
//! straight stretches as runs of flat samples, and sign changes refined by a bracketed root.

use glam::DVec2;

use super::super::curve::{ParamCurve, det};
use super::super::numeric::bracketed_root;
use super::super::numeric::tolerance::POLE_RATIO;
use super::{FLAT_ANGLE, FLAT_CURVATURE, GRID_SAMPLES, ROOT_TOL};

/// The sign changes of f on n intervals of [a, b], each refined to a root (see the module docs).
pub(super) fn grid_sign_changes(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> Vec<f64> {
    let mut out = Vec::new();
    let h = (b - a) / n as f64;
    let mut t_prev = a;
    let mut f_prev = f(a);
    for i in 1..=n {
        let t = if i == n { b } else { a + h * i as f64 };
        let ft = f(t);
        if f_prev.is_finite() && ft.is_finite() {
            if f_prev == 0.0 && i == 1 {
                // A zero at the start of the piece is a piece end, not reported here.
            } else if ft == 0.0 && i < n {
                out.push(t);
            } else if f_prev != 0.0
                && (ft > 0.0) != (f_prev > 0.0)
                && ft != 0.0
                && let Some(r) = bracketed_root(&f, t_prev, t, ROOT_TOL * (b - a).abs().max(1.0))
                // A sign change through a pole (|f| large at the "root") is not a zero.
                && f(r).abs() <= POLE_RATIO * f_prev.abs().max(ft.abs())
            {
                out.push(r);
            }
        }
        t_prev = t;
        f_prev = ft;
    }
    out
}

pub(super) fn smooth_pieces(c: &impl ParamCurve) -> Vec<(f64, f64)> {
    let (a, b) = c.domain();
    let mut cuts: Vec<f64> = c.breaks().into_iter().filter(|&t| t > a && t < b).collect();
    cuts.sort_by(f64::total_cmp);
    let mut out = Vec::new();
    let mut lo = a;
    for t in cuts {
        out.push((lo, t));
        lo = t;
    }
    out.push((lo, b));
    out
}

/// The diagonal of the box of 257 samples of the curve (0 when none is finite, or the diagonal
/// overflows): the size the scaled tolerances here and the editor's layers are relative to.
pub fn sampled_size(c: &(impl ParamCurve + ?Sized)) -> f64 {
    let (a, b) = c.domain();
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for i in 0..=256 {
        let p = c.eval(a + (b - a) * f64::from(i) / 256.0);
        if p.is_finite() {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    let d = (hi - lo).length();
    if d.is_finite() { d } else { 0.0 }
}

/// The sign of D = det(f', f'') at a sample, 0 where the sample is flat (see the module docs),
/// NaN where D is not finite. `size` is the curve's size L.
fn flat_sign(d1: DVec2, d2: DVec2, size: f64) -> f64 {
    let dd = det(d1, d2);
    if !dd.is_finite() {
        return f64::NAN;
    }
    let s = d1.length();
    if dd.abs() <= FLAT_ANGLE * s * d2.length() || dd.abs() * size <= FLAT_CURVATURE * s * s * s {
        0.0
    } else {
        dd.signum()
    }
}

/// A smooth piece sampled on the grid: each sample's parameter, D and flat-aware sign.
pub(super) struct GridScan {
    samples: Vec<GridSample>,
}

#[derive(Debug, Clone, Copy)]
struct GridSample {
    t: f64,
    d: f64,
    sign: f64,
}

pub(super) fn grid_scan(c: &impl ParamCurve, a: f64, b: f64, size: f64) -> GridScan {
    let n = GRID_SAMPLES;
    let h = (b - a) / n as f64;
    // One exact-size collect (no capacity check per sample).
    let samples = (0..=n)
        .map(|i| {
            let t = if i == n { b } else { a + h * i as f64 };
            let d = c.derivs(t, 2);
            GridSample {
                t,
                d: det(d[1], d[2]),
                sign: flat_sign(d[1], d[2], size),
            }
        })
        .collect();
    GridScan { samples }
}

/// A curve without polynomial structure on the grid, one [`GridScan`] per smooth piece (with the
/// piece's ends): the scan the inflections and the sextactic points' straight stretches share.
pub(super) type PieceScans = Vec<(f64, f64, GridScan)>;

pub(super) fn piece_scans(c: &impl ParamCurve) -> PieceScans {
    let size = sampled_size(c);
    smooth_pieces(c)
        .into_iter()
        .map(|(a, b)| (a, b, grid_scan(c, a, b, size)))
        .collect()
}

impl GridScan {
    /// The runs of at least two flat samples: straight stretches, as parameter intervals.
    pub(super) fn stretches(&self) -> Vec<(f64, f64)> {
        let s = &self.samples;
        let mut out = Vec::new();
        // The first flat sample of the current run.
        let mut start: Option<usize> = None;
        for (i, x) in s.iter().enumerate() {
            match (x.sign == 0.0, start) {
                (true, None) => start = Some(i),
                (false, Some(j)) => {
                    if i - j >= 2 {
                        out.push((s[j].t, s[i - 1].t));
                    }
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(j) = start
            && s.len() - j >= 2
        {
            out.push((s[j].t, s[s.len() - 1].t));
        }
        out
    }

    /// The sign changes of D between non-flat samples with at most one flat sample between
    /// them, each refined to a zero of D (a sign change through a pole is none).
    pub(super) fn inflections(&self, c: &impl ParamCurve) -> Vec<f64> {
        let mut out = Vec::new();
        let mut last: Option<usize> = None;
        let d_at = |t: f64| {
            let d = c.derivs(t, 2);
            det(d[1], d[2])
        };
        let g = &self.samples;
        for j in 0..g.len() {
            let s = g[j].sign;
            if s.is_nan() {
                last = None;
                continue;
            }
            if s == 0.0 {
                continue;
            }
            if let Some(i) = last
                && g[i].sign * s < 0.0
                && j - i <= 2
            {
                let (ta, tb) = (g[i].t, g[j].t);
                let span = (tb - ta).abs().max(f64::MIN_POSITIVE);
                let r = if j - i == 2 && g[i + 1].d == 0.0 {
                    // D vanishes exactly at the flat sample between.
                    Some(g[i + 1].t)
                } else {
                    bracketed_root(d_at, ta, tb, ROOT_TOL * span.max(1.0))
                };
                if let Some(r) = r
                    && d_at(r).abs() <= POLE_RATIO * g[i].d.abs().max(g[j].d.abs())
                {
                    out.push(r);
                }
            }
            last = Some(j);
        }
        out
    }
}

//! One corner-free run of a stroke (steps 3 and 4 of [`super`]): the penalised least-squares
//! cubic B-spline (a P-spline) with λ chosen for the smoothing tolerance, the foot-point
//! reparametrisation, and the stiffening of lobes that are noise, not shape.

use crate::geom::numeric::tolerance::{BRACKET_WIDTH, ILLINOIS_MARGIN};
use glam::DVec2;

use super::super::bezier::Bezier;
use super::super::critical::inflections;
use super::super::curve::{ParamCurve, segment_distance};
use super::super::error::{Degenerate, GeomError};
use super::super::path::Path;
use super::band::{BandQr, W};
use super::spline::{Spline, basis};
use super::{LOBE_STIFFENING, MAX_LOBE_ROUNDS, PENALTY_ORDER, REPARAM_ROUNDS, StrokeOptions};

/// The penalised least-squares problem of one run, with everything that does not depend on λ.
struct RunProblem {
    pts: Vec<DVec2>,
    t: Vec<f64>,
    len: f64,
    m: usize,
    fix_start: Option<DVec2>,
    fix_end: Option<DVec2>,
    weights: Vec<f64>,
    /// Weights of the third-difference (parabola) penalty, zero except over stiffened lobes.
    weights3: Vec<f64>,
}

impl RunProblem {
    fn ncoef(&self) -> usize {
        self.m + 3
    }

    fn h(&self) -> f64 {
        self.len / self.m as f64
    }

    /// The penalty's difference stencil.
    fn stencil() -> &'static [f64] {
        if PENALTY_ORDER == 4 {
            &[1.0, -4.0, 6.0, -4.0, 1.0]
        } else {
            &[-1.0, 3.0, -3.0, 1.0]
        }
    }

    /// The data rows B c ≈ p reduced to R (fixed end coefficients moved to the right-hand side,
    /// plus one row c_k = v for each), and Σ of the squared basis values (the trace of BᵀB).
    /// Rows go in by their first column (the samples' parameters are sorted), so each rotation
    /// sequence ends within the band: O(rows · W²).
    fn data(&self) -> (BandQr, f64) {
        let n = self.ncoef();
        let mut qr = BandQr::new(n);
        let h = self.h();
        let mut trace = 0.0;
        let mut unit = [0.0; W];
        unit[0] = 1.0;
        if let Some(v) = self.fix_start {
            qr.add_row(0, unit, v);
        }
        for (p, &t) in self.pts.iter().zip(&self.t) {
            let (j, b) = basis(self.m, t / h);
            let mut row = [0.0; W];
            let mut y = *p;
            for r in 0..4 {
                let col = j + r;
                trace += b[r] * b[r];
                match (col, self.fix_start, self.fix_end) {
                    (0, Some(v), _) => y -= b[r] * v,
                    (c, _, Some(v)) if c == n - 1 => y -= b[r] * v,
                    _ => row[r] = b[r],
                }
            }
            qr.add_row(j, row, y);
        }
        if let Some(v) = self.fix_end {
            qr.add_row(n - 1, unit, v);
        }
        (qr, trace)
    }

    /// Σ_j w_j Σ d² (the trace of DᵀWD).
    fn penalty_trace(&self) -> f64 {
        let d = Self::stencil();
        let q = d.len();
        let dd: f64 = d.iter().map(|x| x * x).sum();
        (0..self.ncoef().saturating_sub(q - 1))
            .map(|j| self.weights[j.min(self.weights.len() - 1)] * dd)
            .sum::<f64>()
            .max(f64::MIN_POSITIVE)
    }

    /// The penalty rows √(λ w_j) Δ^q c ≈ 0 (and the parabola rows over stiffened lobes) with
    /// first column j, for [`Self::solve`].
    fn penalty_rows(&self, j: usize, lambda: f64, out: &mut Vec<([f64; W], DVec2)>) {
        out.clear();
        let n = self.ncoef();
        let d = Self::stencil();
        let q = d.len();
        if j + q <= n {
            let w = (lambda * self.weights[j.min(self.weights.len() - 1)]).sqrt();
            let mut row = [0.0; W];
            // Fixed coefficients move w·d·v to the right-hand side.
            let mut y = DVec2::ZERO;
            for (r, &dr) in d.iter().enumerate() {
                match (j + r, self.fix_start, self.fix_end) {
                    (0, Some(v), _) => y -= w * dr * v,
                    (c, _, Some(v)) if c == n - 1 => y -= w * dr * v,
                    _ => row[r] = w * dr,
                }
            }
            out.push((row, y));
        }
        // The parabola penalty over stiffened lobes, Δ³ rows with the same relative scale
        // (Σ d² = 20 for Δ³ against 70 for Δ⁴).
        let d3 = [-1.0, 3.0, -3.0, 1.0];
        if j + 4 <= n && self.weights3[j] != 0.0 {
            let w = (lambda * self.weights3[j] * 70.0 / 20.0).sqrt();
            let mut row = [0.0; W];
            let mut y = DVec2::ZERO;
            for (r, &dr) in d3.iter().enumerate() {
                match (j + r, self.fix_start, self.fix_end) {
                    (0, Some(v), _) => y -= w * dr * v,
                    (c, _, Some(v)) if c == n - 1 => y -= w * dr * v,
                    _ => row[r] = w * dr,
                }
            }
            out.push((row, y));
        }
    }

    /// Solves the data rows (already reduced to their factor R) stacked with the weighted
    /// penalty rows at λ. R's rows and the penalty rows go into a fresh factor in the order of
    /// their first column, so every row's rotations end within the band (O(n · W²) per λ; a
    /// penalty row added after all of R would travel to the last column).
    fn solve(&self, data: &BandQr, lambda: f64) -> Option<Spline> {
        let n = self.ncoef();
        let mut qr = BandQr::new(n);
        let mut rows = Vec::with_capacity(2);
        for j in 0..n {
            if data.filled[j] {
                qr.add_row(j, data.r[j], data.y[j]);
            }
            self.penalty_rows(j, lambda, &mut rows);
            for &(row, y) in &rows {
                qr.add_row(j, row, y);
            }
        }
        let ctrl = qr.solve()?;
        Some(Spline {
            h: self.h(),
            m: self.m,
            ctrl,
        })
    }

    fn rms(&self, s: &Spline) -> f64 {
        let sum: f64 = self
            .pts
            .iter()
            .zip(&self.t)
            .map(|(p, &t)| (s.eval(t) - *p).length_squared())
            .sum();
        (sum / self.pts.len() as f64).sqrt()
    }

    /// λ (relative to the trace ratio) with rms(λ) ≈ target: the largest residual ≤ target
    /// within 1 %, found by the Illinois variant of regula falsi on ln rms against log₁₀ λ
    /// (monotone increasing), bracketed from `guess` (log₁₀ λ of an earlier fit of the same run)
    /// by doubling steps, or from the whole range [−12, 12] without one. (A search that keeps its
    /// feasible end, like the conic spline's breakpoint search: Brent's method would end on
    /// either side of the target.)
    fn fit_lambda(&self, target: f64, guess: Option<f64>) -> Result<(Spline, f64, f64), GeomError> {
        let (data, tr_a) = self.data();
        let h = self.h();
        let search = LambdaSearch {
            problem: self,
            scale: tr_a / self.penalty_trace(),
            bases: self.t.iter().map(|&t| basis(self.m, t / h)).collect(),
            data,
            target,
        };
        let bracket = match guess.filter(|l| l.is_finite()) {
            Some(l0) => search.bracket_from(l0.clamp(LAMBDA_RANGE.0, LAMBDA_RANGE.1))?,
            None => search.bracket_whole()?,
        };
        let (lo, hi) = match bracket {
            Bracket::Done(s, l, r) => return Ok((s, 10f64.powf(l), r)),
            Bracket::Found(lo, hi) => (lo, hi),
        };
        let lo = search.illinois(lo, hi);
        let s = match lo.2 {
            Some(s) => s,
            None => search.at(lo.0).ok_or_else(singular)?.0,
        };
        let r = search.rms(&s);
        Ok((s, 10f64.powf(lo.0), r))
    }

    /// One Newton step of the foot-point projection for every sample parameter, kept sorted.
    fn reparametrise(&mut self, s: &Spline) {
        let len = self.len;
        let h = self.h();
        for (p, t) in self.pts.iter().zip(self.t.iter_mut()) {
            for _ in 0..2 {
                let (f, fp, fpp) = s.jet(*t);
                let r = f - *p;
                let den = fp.length_squared() + r.dot(fpp);
                if den > 0.0 && den.is_finite() {
                    let step = (r.dot(fp) / den).clamp(-h, h);
                    *t = (*t - step).clamp(0.0, len);
                }
            }
        }
        for i in 1..self.t.len() {
            if self.t[i] < self.t[i - 1] {
                self.t[i] = self.t[i - 1];
            }
        }
    }
}

/// Fits one run; returns the spline, λ, RMS and lobes removed.
pub(super) fn fit_run(
    pts: &[DVec2],
    fix_start: Option<DVec2>,
    fix_end: Option<DVec2>,
    opts: &StrokeOptions,
    spacing: f64,
) -> Result<RunFit, GeomError> {
    let mut t = Vec::with_capacity(pts.len());
    let mut s = 0.0;
    t.push(0.0);
    for w in pts.windows(2) {
        s += (w[1] - w[0]).length();
        t.push(s);
    }
    if s.is_nan() || s <= 0.0 {
        return Err(Degenerate::ZeroLengthRun.into());
    }
    let h = opts
        .knot_spacing
        .unwrap_or((3.0 * spacing).max(6.0 * opts.smoothing_tolerance));
    // At least 1 interval; at most one per two samples so the system stays determined.
    let m = ((s / h).round() as usize).clamp(1, (pts.len() / 2).max(1));
    let mut prob = RunProblem {
        pts: pts.to_vec(),
        t,
        len: s,
        m,
        fix_start,
        fix_end,
        weights: vec![1.0; m],
        weights3: vec![0.0; m + 3],
    };
    let tol = opts.smoothing_tolerance;
    let (mut spl, mut lambda, mut rms) = prob.fit_lambda(tol, None)?;
    for _ in 0..REPARAM_ROUNDS {
        prob.reparametrise(&spl);
        (spl, lambda, rms) = prob.fit_lambda(tol, Some(lambda.log10()))?;
    }
    // Lobe stiffening.
    let mut removed = 0;
    let (data, tr_a) = prob.data();
    // λ stays relative to the unstiffened penalty's trace.
    let scale = tr_a / prob.penalty_trace();
    // Free ends: the curve ends at the foot points of the first and last samples.
    let ends = |spl: &Spline, prob: &RunProblem| -> (f64, f64) {
        let n = prob.t.len();
        let len = prob.len;
        let reach = 2.0 * spl.h;
        let t0 = if prob.fix_start.is_some() {
            0.0
        } else {
            spl.foot_point(
                prob.pts[0],
                0.0,
                (prob.t[3.min(n - 1)] + reach).min(0.5 * len),
            )
        };
        let t1 = if prob.fix_end.is_some() {
            len
        } else {
            let b = (prob.t[n.saturating_sub(4)] - reach).max(0.5 * len);
            spl.foot_point(prob.pts[n - 1], b, len)
        };
        (t0, t1.max(t0))
    };
    // The final curve's segments and inflections (the last round's, kept for the caller).
    let mut round = 0;
    let (path, inf) = loop {
        let (t0, t1) = ends(&spl, &prob);
        let offset = (t0 / spl.h).floor();
        let path = Path::from_beziers(spl.trimmed_beziers(t0, t1)?, false)?;
        let inf = inflections(&path);
        if inf.is_empty() || round == MAX_LOBE_ROUNDS {
            break (path, inf);
        }
        round += 1;
        let (t_a, t_b) = path.domain();
        let mut bounds = vec![t_a];
        bounds.extend(&inf);
        bounds.push(t_b);
        let mut changed = false;
        for w in bounds.windows(2) {
            let (a, b) = (w[0], w[1]);
            let (pa, pb) = (path.eval(a), path.eval(b));
            let height = (1..32)
                .map(|i| segment_distance(path.eval(a + (b - a) * i as f64 / 32.0), pa, pb))
                .fold(0.0, f64::max);
            if height < tol {
                let (a, b) = (a + offset, b + offset);
                // Penalty rows j touch spans j−3..j; stiffen those meeting [a − 1, b + 1].
                let lo = (a.floor() as usize).saturating_sub(1);
                let hi = ((b.ceil() as usize) + 3).min(prob.weights.len());
                for wj in &mut prob.weights[lo.min(hi)..hi] {
                    *wj *= LOBE_STIFFENING;
                }
                for wj in &mut prob.weights3[lo.min(hi)..hi] {
                    *wj = (*wj * LOBE_STIFFENING).max(1.0);
                }
                changed = true;
                removed += 1;
            }
        }
        if !changed {
            break (path, inf);
        }
        // A system made singular by the stiffening keeps the previous curve.
        let Some(next) = prob.solve(&data, scale * lambda) else {
            break (path, inf);
        };
        spl = next;
        rms = prob.rms(&spl);
    };
    Ok(RunFit {
        segments: path.segments().to_vec(),
        inflections: inf,
        lambda,
        rms,
        removed,
    })
}

/// What [`fit_run`] returns.
pub(super) struct RunFit {
    pub(super) segments: Vec<Bezier>,
    /// Inflections of the run's path (segment parameter, run-local).
    pub(super) inflections: Vec<f64>,
    pub(super) lambda: f64,
    pub(super) rms: f64,
    pub(super) removed: usize,
}

/// The range of log₁₀ λ (relative to the trace ratio) searched by [`RunProblem::fit_lambda`].
const LAMBDA_RANGE: (f64, f64) = (-12.0, 12.0);

fn singular() -> GeomError {
    GeomError::Degenerate(Degenerate::SingularSmoothing)
}

/// A bracket end of the λ search: log₁₀ λ, ln(rms/target) and, at the feasible end, the fit.
type LoEnd = (f64, f64, Option<Spline>);

/// The bracket of the λ search, or its answer where a range end decides it.
enum Bracket {
    /// The fit, log₁₀ λ and rms.
    Done(Spline, f64, f64),
    /// lo (rms ≤ target) and hi (above it, or no fit: ln ratio NaN).
    Found(LoEnd, (f64, f64)),
}

/// The search of [`RunProblem::fit_lambda`]: the run's data factor and what does not change
/// with λ.
struct LambdaSearch<'a> {
    problem: &'a RunProblem,
    data: BandQr,
    scale: f64,
    bases: Vec<(usize, [f64; 4])>,
    target: f64,
}

impl LambdaSearch<'_> {
    fn rms(&self, s: &Spline) -> f64 {
        let sum: f64 = self
            .problem
            .pts
            .iter()
            .zip(&self.bases)
            .map(|(p, (j, b))| {
                let c = &s.ctrl[*j..*j + 4];
                (b[0] * c[0] + b[1] * c[1] + b[2] * c[2] + b[3] * c[3] - *p).length_squared()
            })
            .sum();
        (sum / self.problem.pts.len() as f64).sqrt()
    }

    /// The fit and its rms at log₁₀ λ = l (`None` where the system is singular).
    fn at(&self, l: f64) -> Option<(Spline, f64)> {
        let s = self.problem.solve(&self.data, self.scale * 10f64.powf(l))?;
        let r = self.rms(&s);
        r.is_finite().then_some((s, r))
    }

    fn g(&self, r: f64) -> f64 {
        (r / self.target).ln()
    }

    /// Bracket by doubling steps from l0, up while feasible, down while not.
    fn bracket_from(&self, l0: f64) -> Result<Bracket, GeomError> {
        let (lo_end, hi_end) = LAMBDA_RANGE;
        let target = self.target;
        let mut step = 0.5;
        match self.at(l0) {
            Some((s, r)) if r <= target => {
                let mut lo = (l0, self.g(r), Some(s));
                loop {
                    let l = (lo.0 + step).min(hi_end);
                    match self.at(l) {
                        Some((s, r)) if r <= target => {
                            if l >= hi_end {
                                return Ok(Bracket::Done(s, l, r));
                            }
                            lo = (l, self.g(r), Some(s));
                        }
                        Some((_, r)) => return Ok(Bracket::Found(lo, (l, self.g(r)))),
                        None => return Ok(Bracket::Found(lo, (l, f64::NAN))),
                    }
                    step *= 2.0;
                }
            }
            other => {
                let mut hi = (l0, other.map_or(f64::NAN, |(_, r)| self.g(r)));
                loop {
                    let l = (hi.0 - step).max(lo_end);
                    match self.at(l) {
                        Some((s, r)) if r <= target => {
                            return Ok(Bracket::Found((l, self.g(r), Some(s)), hi));
                        }
                        Some((s, r)) if l <= lo_end => return Ok(Bracket::Done(s, l, r)),
                        Some((_, r)) => hi = (l, self.g(r)),
                        None if l <= lo_end => return Err(singular()),
                        None => hi = (l, f64::NAN),
                    }
                    step *= 2.0;
                }
            }
        }
    }

    /// Bracket by the whole range (backing off from a top that makes the system singular).
    fn bracket_whole(&self) -> Result<Bracket, GeomError> {
        let (lo_end, hi_end) = LAMBDA_RANGE;
        let mut top = hi_end;
        let (s_hi, r_hi) = loop {
            match self.at(top) {
                Some(v) => break v,
                None if top - 2.0 < lo_end => return Err(singular()),
                None => top -= 2.0,
            }
        };
        if r_hi <= self.target {
            return Ok(Bracket::Done(s_hi, top, r_hi));
        }
        let (s_lo, r_lo) = self.at(lo_end).ok_or_else(singular)?;
        if r_lo >= self.target {
            return Ok(Bracket::Done(s_lo, lo_end, r_lo));
        }
        Ok(Bracket::Found(
            (lo_end, self.g(r_lo), Some(s_lo)),
            (top, self.g(r_hi)),
        ))
    }

    /// Illinois iteration from the bracket (bisection where a value is missing) until lo is
    /// within 1 % of the target; returns the feasible end.
    fn illinois(&self, mut lo: LoEnd, mut hi: (f64, f64)) -> LoEnd {
        let mut side = 0i8;
        for _ in 0..60 {
            if -lo.1 < 0.01 || hi.0 - lo.0 < BRACKET_WIDTH {
                break;
            }
            let l = if hi.1.is_finite() && lo.1.is_finite() && hi.1 > lo.1 {
                let l = (lo.0 * hi.1 - hi.0 * lo.1) / (hi.1 - lo.1);
                let margin = ILLINOIS_MARGIN * (hi.0 - lo.0);
                l.clamp(lo.0 + margin, hi.0 - margin)
            } else {
                0.5 * (lo.0 + hi.0)
            };
            match self.at(l) {
                Some((s, r)) if r <= self.target => {
                    lo = (l, self.g(r), Some(s));
                    if side == -1 {
                        hi.1 *= 0.5;
                    }
                    side = -1;
                }
                Some((_, r)) => {
                    hi = (l, self.g(r));
                    if side == 1 {
                        lo.1 *= 0.5;
                    }
                    side = 1;
                }
                None => {
                    hi = (l, f64::NAN);
                    side = 0;
                }
            }
        }
        lo
    }
}

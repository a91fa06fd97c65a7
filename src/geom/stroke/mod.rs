//! From a freehand stroke (noisy pointer samples) to curves: the pencil pipeline of issue 7.
//!
//! [`fit_stroke`] is the one entry point; it runs these steps:
//!
//! 1. **Cleaning.** Non-finite samples are an error; consecutive samples closer than 1e-9 of the
//!    stroke's extent are merged.
//! 2. **Corners.** Cumulative chord length s_i along the samples; at each sample the turning
//!    angle θ_i = ∠(p_i − p(s_i − w), p(s_i + w) − p_i) over a window w
//!    ([`StrokeOptions::corner_window`]). Runs of samples with |θ_i| above
//!    [`StrokeOptions::corner_angle`] give one corner each, at their largest |θ| (non-maximum
//!    suppression). A smooth curve of curvature κ turns by about κ w over the window and the
//!    noise σ adds about 2σ/w, so corners are those with θ well above both.
//! 3. **Smoothing (per corner-free run).** A penalised least-squares cubic B-spline (a
//!    "P-spline", Eilers & Marx 1996) on clamped uniform knots of spacing h in the chord-length
//!    parameter t: minimise
//!
//!    Σ_i |f(t_i) − p_i|² + λ Σ_j w_j |Δ⁴c_j|² (+ λ Σ_j v_j |Δ³c_j|² over stiffened lobes),
//!
//!    with c_j the control points and Δ^q the q-th difference ([`PENALTY_ORDER`] = 4). On
//!    uniform knots Σ|Δ⁴c_j|² is a discrete ∫|f''''|²; for t close to arc length
//!    f'''' = (κ'' − κ³) N − 3κκ' T, so the penalty acts on the change of curvature, and its
//!    high-frequency cut-off is sharper than that of Δ³ (whose |f'''|² = κ'² + κ⁴ also shrinks
//!    tight bends: with Δ³ the bias at a bend of radius ≈ 30 reached 3 units for a tolerance of
//!    1, against 2 with Δ⁴). The least-squares problem is banded and solved by Givens QR of the
//!    stacked rows taken in order of their first column (condition of the design, not its
//!    square; O(n) per λ). λ is chosen by regula falsi (Illinois) on ln RMS against log λ
//!    so that the residual RMS √(mean |f(t_i) − p_i|²) equals the smoothing tolerance
//!    ([`StrokeOptions::smoothing_tolerance`]; the residual is monotone in λ; when even the
//!    largest λ, 1e12 relative to the traces, leaves a smaller residual, that one is used). Then
//!    the samples' parameters are corrected by Newton steps of the foot-point projection
//!    (Schneider-style reparametrisation, [`REPARAM_ROUNDS`] rounds) and λ is chosen again. A
//!    run end that meets a corner is constrained to the corner sample; a free stroke end is
//!    trimmed to the foot point of the first/last sample (the end spans otherwise run on past
//!    the stroke, penalty only).
//! 4. **No spurious inflections.** The run's inflections (the core's
//!    [`super::critical::inflections`]) cut it into lobes; a lobe whose height over its chord is
//!    below the smoothing tolerance is noise, not shape (also a lobe between an end and the
//!    first inflection): the weights w_j over the lobe are multiplied by [`LOBE_STIFFENING`],
//!    the parabola penalty v_j is switched on there (and multiplied likewise on later rounds),
//!    and the run is refitted with the same λ, up to [`MAX_LOBE_ROUNDS`] times. The Δ³ null
//!    space is the parabolas, which have no inflection, so the lobe flattens out.
//! 5. **Critical points.** The runs' cubic segments form one [`Path`] (corners are its corner
//!    joints); its inflections (without the corner joints, where the curvature changes sign
//!    across a corner) and sextactic points come from [`super::critical`].
//!
//! From a [`StrokeFit`] the outputs are: the cubic [`Path`] itself ([`StrokeFit::path`]); the
//! curvature-continuous quadratic B-splines ([`stroke_bspline`]: per corner-free run an affine
//! arc length polyline as control polygon, Käferböck section 4 with 4.4 at inflections); the
//! optimal parabolic/conic spline within ε ([`stroke_output`], `geom::conic_spline`). The
//! B-spline's control vertices lie on a *vertex curve* just outside the smooth curve, so that
//! the B-spline itself (not its polygon) follows the curve to O(Δ⁴) (see `output.rs`).
//!
//! Units: everything is in the stroke's units (the editor converts its pixel tolerances).

use glam::DVec2;

use super::bezier::Bezier;
use super::critical::{inflections, sextactic_points};
use super::curve::ParamCurve;
use super::error::{Degenerate, GeomError, Invalid, NonFinite};
use super::path::Path;

mod output;
mod refine;
pub use output::{
    RunBSpline, StrokeBSpline, StrokeError, StrokeOutput, StrokeOutputKind, stroke_bspline,
    stroke_output,
};

/// Order of the difference penalty.
pub const PENALTY_ORDER: usize = 4;
/// Rounds of foot-point reparametrisation after the chord-length fit.
pub const REPARAM_ROUNDS: usize = 2;
/// Factor applied to the penalty weights over a lobe judged to be noise.
pub const LOBE_STIFFENING: f64 = 10.0;
/// Most rounds of lobe stiffening per run.
pub const MAX_LOBE_ROUNDS: usize = 12;

/// One pointer sample: position (stroke units) and time stamp (seconds; only its order is used,
/// samples must be given in drawing order).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StrokeSample {
    /// Position.
    pub pos: DVec2,
    /// Time stamp in seconds.
    pub time: f64,
}

/// Settings of [`fit_stroke`] (all lengths in the stroke's units).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StrokeOptions {
    /// Target residual RMS of the smooth curve against the samples (> 0); also the lobe height
    /// below which a pair of inflections is noise.
    pub smoothing_tolerance: f64,
    /// Turning angle (radians, in (0, π)) over the corner window above which a corner is kept.
    pub corner_angle: f64,
    /// Half-width w (arc length) of the corner window (> 0).
    pub corner_window: f64,
    /// Knot spacing h of the smoothing spline; `None`: max(3 × mean sample spacing,
    /// 6 × smoothing tolerance) (the penalty, not the knots, sets the smoothness; finer knots
    /// only cost time).
    pub knot_spacing: Option<f64>,
}

impl Default for StrokeOptions {
    /// 1 unit smoothing, corners above 60° over a 10 unit window, automatic knots.
    fn default() -> Self {
        Self {
            smoothing_tolerance: 1.0,
            corner_angle: std::f64::consts::FRAC_PI_3,
            corner_window: 10.0,
            knot_spacing: None,
        }
    }
}

/// One corner-free run of the fit.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StrokeRun {
    /// The run's smooth curve (cubic segments, C2 inside the run).
    pub path: Path,
    /// Its parameter range in [`StrokeFit::path`] (segment indices).
    pub span: (f64, f64),
    /// Indices (into the cleaned samples) of the run's first and last sample.
    pub samples: (usize, usize),
    /// The smoothing weight λ chosen (relative to the trace of BᵀB over that of DᵀD).
    pub lambda: f64,
    /// Achieved residual RMS (distance from each sample to its foot point on the curve).
    pub residual_rms: f64,
    /// Lobes stiffened as noise.
    pub lobes_removed: usize,
}

/// The result of [`fit_stroke`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StrokeFit {
    /// The whole smooth curve: the runs' segments in order, corners as joints.
    pub path: Path,
    /// The corner-free runs.
    pub runs: Vec<StrokeRun>,
    /// Parameters of the corners in `path` (joints between runs).
    pub corners: Vec<f64>,
    /// Inflections of `path` (not counting corners), sorted.
    pub inflections: Vec<f64>,
    /// Sextactic points of `path`, sorted.
    pub sextactic_points: Vec<f64>,
    /// The cleaned samples the fit used.
    pub samples: Vec<DVec2>,
}

// ---------------------------------------------------------------------------------------------
// Banded least squares by Givens rotations.

/// Row width: the difference penalty of order 4 touches 5 consecutive coefficients.
const W: usize = 5;

/// The upper-triangular band factor R (R(i, i + k) = `r[i][k]`) of a least-squares problem
/// min |M c − y|² whose rows each have at most W consecutive nonzeros, built row by row with
/// Givens rotations (cond(R) = cond(M), not its square as with the normal equations), and the
/// rotated right-hand side.
#[derive(Clone)]
struct BandQr {
    r: Vec<[f64; W]>,
    y: Vec<DVec2>,
    filled: Vec<bool>,
}

impl BandQr {
    fn new(n: usize) -> Self {
        Self {
            r: vec![[0.0; W]; n],
            y: vec![DVec2::ZERO; n],
            filled: vec![false; n],
        }
    }

    /// Adds the row with coefficients `row` at columns start.. and right-hand side `y`.
    fn add_row(&mut self, start: usize, mut row: [f64; W], mut y: DVec2) {
        let n = self.r.len();
        let mut i = start;
        while i < n {
            // Rows taken in order of their first column end within the band (after W steps the
            // row is exactly zero); the test only runs where that could fail.
            if (!self.filled[i] || i >= start + W) && row.iter().all(|&v| v == 0.0) {
                return;
            }
            if !self.filled[i] {
                self.r[i] = row;
                self.y[i] = y;
                self.filled[i] = true;
                return;
            }
            let ri = &mut self.r[i];
            let (a, b) = (ri[0], row[0]);
            let mut next = [0.0; W];
            if b != 0.0 {
                // a² + b² cannot overflow here: entries are basis values (≤ 1) and
                // √λ-scaled stencils, far below 1e150.
                let rho = (a * a + b * b).sqrt();
                let (c, s) = (a / rho, b / rho);
                ri[0] = rho;
                for k in 1..W {
                    let (u, v) = (ri[k], row[k]);
                    ri[k] = c * u + s * v;
                    next[k - 1] = c * v - s * u;
                }
                let (u, v) = (self.y[i], y);
                self.y[i] = c * u + s * v;
                y = c * v - s * u;
            } else {
                next[..W - 1].copy_from_slice(&row[1..]);
            }
            row = next;
            i += 1;
        }
    }

    /// Back substitution; `None` where R is (numerically) singular.
    fn solve(&self) -> Option<Vec<DVec2>> {
        let n = self.r.len();
        let big = self.r.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
        let mut c = vec![DVec2::ZERO; n];
        for i in (0..n).rev() {
            let d = self.r[i][0];
            if !self.filled[i] || d.is_nan() || d.abs() <= 1e-13 * big {
                return None;
            }
            let mut v = self.y[i];
            for k in 1..W {
                if i + k < n {
                    v -= self.r[i][k] * c[i + k];
                }
            }
            c[i] = v / d;
        }
        c.iter().all(|p| p.is_finite()).then_some(c)
    }
}

// ---------------------------------------------------------------------------------------------
// Clamped uniform cubic B-splines on [0, L] with m intervals of length h = L / m.

struct Spline {
    h: f64,
    m: usize,
    ctrl: Vec<DVec2>,
}

/// Knot u_k of the clamped knot vector (0,0,0,0,h,2h,…,L,L,L,L) with index k (0-based, length
/// m + 7); given as the knot position in units of h.
fn knot(m: usize, k: usize) -> f64 {
    (k.saturating_sub(3)).min(m) as f64
}

/// The span j (0..m) containing x = t/h and the four nonzero basis values N_{j..j+3}
/// (Cox–de Boor, The NURBS Book A2.2).
fn basis(m: usize, x: f64) -> (usize, [f64; 4]) {
    let j = if x.is_nan() || x <= 0.0 {
        0
    } else {
        (x.floor() as usize).min(m - 1)
    };
    let kspan = j + 3; // knot index of the span's left end
    let mut n = [0.0; 4];
    let mut left = [0.0; 4];
    let mut right = [0.0; 4];
    n[0] = 1.0;
    for d in 1..=3 {
        left[d] = x - knot(m, kspan + 1 - d);
        right[d] = knot(m, kspan + d) - x;
        let mut saved = 0.0;
        for r in 0..d {
            let den = right[r + 1] + left[d - r];
            let tmp = if den == 0.0 { 0.0 } else { n[r] / den };
            n[r] = saved + right[r + 1] * tmp;
            saved = left[d - r] * tmp;
        }
        n[d] = saved;
    }
    (j, n)
}

impl Spline {
    fn eval(&self, t: f64) -> DVec2 {
        let (j, n) = basis(self.m, t / self.h);
        (0..4).map(|r| n[r] * self.ctrl[j + r]).sum()
    }

    /// The Bézier control points of span j. Inside (2 ≤ j ≤ m − 3, uniform knots around the
    /// span) the classical conversion of a uniform cubic B-spline span: (c₀ + 4c₁ + c₂)/6,
    /// (2c₁ + c₂)/3, (c₁ + 2c₂)/3, (c₁ + 4c₂ + c₃)/6. Near the clamped ends: the span's values at
    /// u = 0, 1/3, 2/3, 1 through the inverse of the cubic Bernstein interpolation matrix (exact
    /// up to rounding).
    fn bezier(&self, j: usize) -> [DVec2; 4] {
        if j >= 2 && j + 3 <= self.m {
            let c = &self.ctrl[j..j + 4];
            return [
                (c[0] + 4.0 * c[1] + c[2]) / 6.0,
                (2.0 * c[1] + c[2]) / 3.0,
                (c[1] + 2.0 * c[2]) / 3.0,
                (c[1] + 4.0 * c[2] + c[3]) / 6.0,
            ];
        }
        let q: Vec<DVec2> = (0..4)
            .map(|i| {
                let x = j as f64 + i as f64 / 3.0;
                let (jj, n) = basis(self.m, x);
                (0..4).map(|r| n[r] * self.ctrl[jj + r]).sum()
            })
            .collect();
        // Inverse of the Bernstein interpolation at u = 0, 1/3, 2/3, 1.
        [
            q[0],
            (-5.0 * q[0] + 18.0 * q[1] - 9.0 * q[2] + 2.0 * q[3]) / 6.0,
            (2.0 * q[0] - 9.0 * q[1] + 18.0 * q[2] - 5.0 * q[3]) / 6.0,
            q[3],
        ]
    }

    /// Position and first two derivatives (with respect to t) at t, from the span's Bézier
    /// points.
    fn jet(&self, t: f64) -> (DVec2, DVec2, DVec2) {
        let x = t / self.h;
        let j = if x.is_nan() || x <= 0.0 {
            0
        } else {
            (x.floor() as usize).min(self.m - 1)
        };
        let u = x - j as f64;
        let [b0, b1, b2, b3] = self.bezier(j);
        let v = 1.0 - u;
        let f =
            b0 * (v * v * v) + b1 * (3.0 * v * v * u) + b2 * (3.0 * v * u * u) + b3 * (u * u * u);
        let (d0, d1, d2) = (b1 - b0, b2 - b1, b3 - b2);
        let fp = (d0 * (v * v) + d1 * (2.0 * v * u) + d2 * (u * u)) * (3.0 / self.h);
        let fpp = ((d1 - d0) * v + (d2 - d1) * u) * (6.0 / (self.h * self.h));
        (f, fp, fpp)
    }

    fn beziers(&self) -> Result<Vec<Bezier>, GeomError> {
        (0..self.m)
            .map(|j| Bezier::new(self.bezier(j).to_vec()))
            .collect()
    }

    /// The parameter of the foot point of `q` on the spline, searched on [a, b] (coarse
    /// sampling, then Newton steps on |f(t) − q|²).
    fn foot_point(&self, q: DVec2, a: f64, b: f64) -> f64 {
        let steps = 48;
        let mut best = (f64::INFINITY, a);
        for i in 0..=steps {
            let t = a + (b - a) * i as f64 / steps as f64;
            let d = (self.eval(t) - q).length_squared();
            if d < best.0 {
                best = (d, t);
            }
        }
        let mut t = best.1;
        for _ in 0..4 {
            let (f, fp, fpp) = self.jet(t);
            let r = f - q;
            let den = fp.length_squared() + r.dot(fpp);
            if !(den > 0.0 && den.is_finite()) {
                break;
            }
            t = (t - r.dot(fp) / den).clamp(a, b);
        }
        t
    }

    /// The Bézier segments of the spline restricted to [t0, t1] (spline parameter).
    fn trimmed_beziers(&self, t0: f64, t1: f64) -> Result<Vec<Bezier>, GeomError> {
        let all = self.beziers()?;
        let (x0, x1) = (t0 / self.h, t1 / self.h);
        let last = self.m - 1;
        let i0 = (x0.floor().max(0.0) as usize).min(last);
        let i1 = ((x1.ceil() as usize).max(1) - 1).min(last).max(i0);
        let mut out = Vec::with_capacity(i1 - i0 + 1);
        for i in i0..=i1 {
            let u0 = if i == i0 {
                (x0 - i as f64).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let u1 = if i == i1 {
                (x1 - i as f64).clamp(0.0, 1.0)
            } else {
                1.0
            };
            if u1 - u0 < 1e-9 && i1 > i0 {
                continue;
            }
            out.push(if u0 == 0.0 && u1 == 1.0 {
                all[i].clone()
            } else {
                all[i].segment(u0, u1)
            });
        }
        Ok(out)
    }
}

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
    /// by doubling steps, or from the whole range [−12, 12] without one.
    fn fit_lambda(&self, target: f64, guess: Option<f64>) -> Result<(Spline, f64, f64), GeomError> {
        const RANGE: (f64, f64) = (-12.0, 12.0);
        let (data, tr_a) = self.data();
        let scale = tr_a / self.penalty_trace();
        let fail = || GeomError::Degenerate(Degenerate::SingularSmoothing);
        let h = self.h();
        let bases: Vec<(usize, [f64; 4])> = self.t.iter().map(|&t| basis(self.m, t / h)).collect();
        let rms = |s: &Spline| -> f64 {
            let sum: f64 = self
                .pts
                .iter()
                .zip(&bases)
                .map(|(p, (j, b))| {
                    let c = &s.ctrl[*j..*j + 4];
                    (b[0] * c[0] + b[1] * c[1] + b[2] * c[2] + b[3] * c[3] - *p).length_squared()
                })
                .sum();
            (sum / self.pts.len() as f64).sqrt()
        };
        let at = |l: f64| -> Option<(Spline, f64)> {
            let s = self.solve(&data, scale * 10f64.powf(l))?;
            let r = rms(&s);
            r.is_finite().then_some((s, r))
        };
        let g = |r: f64| (r / target).ln();
        // Bracket: lo with rms ≤ target (or the range's lower end), hi above it.
        let mut lo: (f64, f64, Option<Spline>);
        let mut hi: (f64, f64);
        if let Some(l0) = guess.filter(|l| l.is_finite()) {
            let l0 = l0.clamp(RANGE.0, RANGE.1);
            match at(l0) {
                Some((s, r)) if r <= target => {
                    lo = (l0, g(r), Some(s));
                    let mut step = 0.5;
                    loop {
                        let l = (lo.0 + step).min(RANGE.1);
                        match at(l) {
                            Some((s, r)) if r <= target => {
                                if l >= RANGE.1 {
                                    return Ok((s, 10f64.powf(l), r));
                                }
                                lo = (l, g(r), Some(s));
                            }
                            Some((_, r)) => {
                                hi = (l, g(r));
                                break;
                            }
                            None => {
                                hi = (l, f64::NAN);
                                break;
                            }
                        }
                        step *= 2.0;
                    }
                }
                other => {
                    hi = (l0, other.map_or(f64::NAN, |(_, r)| g(r)));
                    let mut step = 0.5;
                    loop {
                        let l = (hi.0 - step).max(RANGE.0);
                        match at(l) {
                            Some((s, r)) if r <= target => {
                                lo = (l, g(r), Some(s));
                                break;
                            }
                            Some((s, r)) if l <= RANGE.0 => {
                                return Ok((s, 10f64.powf(l), r));
                            }
                            Some((_, r)) => hi = (l, g(r)),
                            None if l <= RANGE.0 => return Err(fail()),
                            None => hi = (l, f64::NAN),
                        }
                        step *= 2.0;
                    }
                }
            }
        } else {
            // Very large λ can make the system numerically singular: back off.
            let mut top = RANGE.1;
            let (s_hi, r_hi) = loop {
                match at(top) {
                    Some(v) => break v,
                    None if top - 2.0 < RANGE.0 => return Err(fail()),
                    None => top -= 2.0,
                }
            };
            if r_hi <= target {
                return Ok((s_hi, 10f64.powf(top), r_hi));
            }
            let (s_lo, r_lo) = at(RANGE.0).ok_or_else(fail)?;
            if r_lo >= target {
                return Ok((s_lo, 10f64.powf(RANGE.0), r_lo));
            }
            lo = (RANGE.0, g(r_lo), Some(s_lo));
            hi = (top, g(r_hi));
        }
        // Illinois iteration; bisection where a value is missing.
        let mut side = 0i8;
        for _ in 0..60 {
            if -lo.1 < 0.01 || hi.0 - lo.0 < 1e-9 {
                break;
            }
            let l = if hi.1.is_finite() && lo.1.is_finite() && hi.1 > lo.1 {
                let l = (lo.0 * hi.1 - hi.0 * lo.1) / (hi.1 - lo.1);
                let margin = 1e-3 * (hi.0 - lo.0);
                l.clamp(lo.0 + margin, hi.0 - margin)
            } else {
                0.5 * (lo.0 + hi.0)
            };
            match at(l) {
                Some((s, r)) if r <= target => {
                    lo = (l, g(r), Some(s));
                    if side == -1 {
                        hi.1 *= 0.5;
                    }
                    side = -1;
                }
                Some((_, r)) => {
                    hi = (l, g(r));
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
        let s = match lo.2 {
            Some(s) => s,
            None => at(lo.0).ok_or_else(fail)?.0,
        };
        let r = rms(&s);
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

/// Distance from `q` to the chord a–b (segment).
fn seg_dist(q: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let l2 = d.length_squared();
    let u = if l2 > 0.0 {
        ((q - a).dot(d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (q - (a + u * d)).length()
}

/// Fits one run; returns the spline, λ, RMS and lobes removed.
fn fit_run(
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
                .map(|i| seg_dist(path.eval(a + (b - a) * i as f64 / 32.0), pa, pb))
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
struct RunFit {
    segments: Vec<Bezier>,
    /// Inflections of the run's path (segment parameter, run-local).
    inflections: Vec<f64>,
    lambda: f64,
    rms: f64,
    removed: usize,
}

/// Corner sample indices (see the module docs, step 2).
fn find_corners(pts: &[DVec2], s: &[f64], opts: &StrokeOptions) -> Vec<usize> {
    let n = pts.len();
    let w = opts.corner_window;
    let mut theta = vec![0.0f64; n];
    let (mut a, mut b) = (0usize, 0usize);
    for i in 0..n {
        while a + 1 < i && s[a + 1] <= s[i] - w {
            a += 1;
        }
        if b < i {
            b = i;
        }
        while b < n && s[b] < s[i] + w {
            b += 1;
        }
        if s[i] - s[a] < w || b >= n {
            continue;
        }
        let d1 = pts[i] - pts[a];
        let d2 = pts[b] - pts[i];
        theta[i] = d1.perp_dot(d2).atan2(d1.dot(d2)).abs();
    }
    let mut corners = Vec::new();
    let mut i = 0;
    while i < n {
        if theta[i] > opts.corner_angle {
            let mut best = i;
            let mut j = i;
            while j < n && (theta[j] > opts.corner_angle || s[j] - s[best] < w) {
                if theta[j] > theta[best] {
                    best = j;
                }
                j += 1;
                if j < n && theta[j] <= opts.corner_angle && s[j] - s[best] >= w {
                    break;
                }
            }
            // Keep at least a few samples in every run.
            if best >= 4 && best + 4 < n && corners.last().is_none_or(|&c| best >= c + 4) {
                corners.push(best);
            }
            i = j.max(i + 1);
        } else {
            i += 1;
        }
    }
    corners
}

/// Fits a smooth curve with corners to a freehand stroke (the pipeline in the module docs).
///
/// Errors: a non-finite sample or option, options out of range (tolerance or window ≤ 0,
/// corner angle outside (0, π)) ([`GeomError::NonFinite`] / [`GeomError::Invalid`]); fewer than
/// 4 distinct samples or a stroke of zero length ([`GeomError::Invalid`] /
/// [`GeomError::Degenerate`]). A straight stroke gives straight cubic segments (no inflections).
pub fn fit_stroke(samples: &[StrokeSample], opts: &StrokeOptions) -> Result<StrokeFit, GeomError> {
    for (name, v) in [
        ("smoothing_tolerance", opts.smoothing_tolerance),
        ("corner_angle", opts.corner_angle),
        ("corner_window", opts.corner_window),
    ] {
        if !v.is_finite() {
            return Err(NonFinite::Value { name, value: v }.into());
        }
    }
    if opts.smoothing_tolerance <= 0.0 {
        return Err(Invalid::Tolerance {
            name: "smoothing tolerance",
            allowed: "> 0",
            value: opts.smoothing_tolerance,
        }
        .into());
    }
    if opts.corner_window <= 0.0 {
        return Err(Invalid::OutOfRange {
            name: "corner window",
            allowed: "> 0",
            value: opts.corner_window,
        }
        .into());
    }
    if !(opts.corner_angle > 0.0 && opts.corner_angle < std::f64::consts::PI) {
        return Err(Invalid::OutOfRange {
            name: "corner angle",
            allowed: "in (0, π)",
            value: opts.corner_angle,
        }
        .into());
    }
    if let Some(h) = opts.knot_spacing
        && !(h.is_finite() && h > 0.0)
    {
        return Err(Invalid::OutOfRange {
            name: "knot spacing",
            allowed: "finite and > 0",
            value: h,
        }
        .into());
    }
    if let Some((i, s)) = samples
        .iter()
        .enumerate()
        .find(|(_, s)| !s.pos.is_finite() || !s.time.is_finite())
    {
        return Err(NonFinite::StrokeSample {
            index: i,
            point: s.pos,
            time: s.time,
        }
        .into());
    }
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for s in samples {
        lo = lo.min(s.pos);
        hi = hi.max(s.pos);
    }
    let extent = if samples.is_empty() {
        0.0
    } else {
        (hi - lo).length()
    };
    let mut pts: Vec<DVec2> = Vec::with_capacity(samples.len());
    for s in samples {
        if pts
            .last()
            .is_none_or(|q| (s.pos - *q).length() > 1e-9 * extent)
        {
            pts.push(s.pos);
        }
    }
    if pts.len() < 4 {
        return Err(Invalid::TooFew {
            what: "a stroke",
            items: "distinct samples",
            needed: 4,
            got: pts.len(),
        }
        .into());
    }
    let mut s = Vec::with_capacity(pts.len());
    s.push(0.0);
    for w in pts.windows(2) {
        let last = *s.last().unwrap_or(&0.0);
        s.push(last + (w[1] - w[0]).length());
    }
    let total = *s.last().unwrap_or(&0.0);
    let spacing = total / (pts.len() - 1) as f64;
    let corners = find_corners(&pts, &s, opts);

    let mut cuts = vec![0usize];
    cuts.extend(&corners);
    cuts.push(pts.len() - 1);
    let mut runs = Vec::new();
    let mut segs: Vec<Bezier> = Vec::new();
    let mut corner_params = Vec::new();
    // The runs' inflections (the whole path's, but for the curvature sign changes at corners).
    let mut infl: Vec<f64> = Vec::new();
    for (k, w) in cuts.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        let fix_start = (k > 0).then_some(pts[a]);
        let fix_end = (k + 2 < cuts.len()).then_some(pts[b]);
        let RunFit {
            segments: bz,
            inflections: run_infl,
            lambda,
            rms,
            removed: lobes,
        } = fit_run(&pts[a..=b], fix_start, fix_end, opts, spacing)?;
        let t0 = segs.len() as f64;
        infl.extend(run_infl.iter().map(|&t| t + t0));
        if k > 0 {
            corner_params.push(t0);
        }
        segs.extend(bz.iter().cloned());
        runs.push(StrokeRun {
            path: Path::from_beziers(bz, false)?,
            span: (t0, segs.len() as f64),
            samples: (a, b),
            lambda,
            residual_rms: rms,
            lobes_removed: lobes,
        });
    }
    let path = Path::from_beziers(segs, false)?;
    let span = path.domain().1;
    let near_corner = |t: f64| corner_params.iter().any(|&c| (c - t).abs() < 1e-9 * span);
    infl.retain(|&t| !near_corner(t));
    let sext: Vec<f64> = sextactic_points(&path)
        .into_iter()
        .filter(|&t| !near_corner(t))
        .collect();
    Ok(StrokeFit {
        path,
        runs,
        corners: corner_params,
        inflections: infl,
        sextactic_points: sext,
        samples: pts,
    })
}

// ---------------------------------------------------------------------------------------------
// Distances.

/// Points of a curve at `per_piece` equal parameter steps on each smooth piece (between its
/// breaks), ends included.
fn dense_points(c: &impl ParamCurve, per_piece: usize) -> Vec<DVec2> {
    let (a, b) = c.domain();
    let mut knots = vec![a];
    knots.extend(c.breaks());
    knots.push(b);
    let mut out = Vec::new();
    for w in knots.windows(2) {
        for i in 0..per_piece {
            out.push(c.eval(w[0] + (w[1] - w[0]) * i as f64 / per_piece as f64));
        }
    }
    out.push(c.eval(b));
    out
}

/// Distance from q to a polyline.
fn polyline_distance(q: DVec2, poly: &[DVec2], grid: &Grid) -> f64 {
    grid.nearest(q, poly)
}

/// A uniform bucket grid over polyline segments for nearest-segment queries.
struct Grid {
    lo: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    buckets: Vec<Vec<usize>>,
}

impl Grid {
    fn new(poly: &[DVec2]) -> Self {
        let (mut lo, mut hi) = (poly[0], poly[0]);
        for p in poly {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let ext = (hi - lo).max(DVec2::splat(1e-12));
        let nseg = poly.len().saturating_sub(1).max(1);
        let cell = ((ext.x * ext.y / nseg as f64).sqrt())
            .max(ext.max_element() / 256.0)
            .max(1e-12);
        let nx = ((ext.x / cell) as usize + 1).min(1024);
        let ny = ((ext.y / cell) as usize + 1).min(1024);
        let mut buckets = vec![Vec::new(); nx * ny];
        let idx = |p: DVec2| -> (usize, usize) {
            let x = (((p.x - lo.x) / cell) as usize).min(nx - 1);
            let y = (((p.y - lo.y) / cell) as usize).min(ny - 1);
            (x, y)
        };
        for i in 0..poly.len().saturating_sub(1) {
            let (ax, ay) = idx(poly[i].min(poly[i + 1]));
            let (bx, by) = idx(poly[i].max(poly[i + 1]));
            for x in ax..=bx {
                for y in ay..=by {
                    buckets[y * nx + x].push(i);
                }
            }
        }
        Self {
            lo,
            cell,
            nx,
            ny,
            buckets,
        }
    }

    fn nearest(&self, q: DVec2, poly: &[DVec2]) -> f64 {
        if poly.len() == 1 {
            return (q - poly[0]).length();
        }
        let cx = ((q.x - self.lo.x) / self.cell).floor() as i64;
        let cy = ((q.y - self.lo.y) / self.cell).floor() as i64;
        let mut best = f64::INFINITY;
        let mut r: i64 = 0;
        loop {
            for x in (cx - r)..=(cx + r) {
                for y in (cy - r)..=(cy + r) {
                    if (x - cx).abs() != r && (y - cy).abs() != r {
                        continue;
                    }
                    if x < 0 || y < 0 || x >= self.nx as i64 || y >= self.ny as i64 {
                        continue;
                    }
                    for &i in &self.buckets[y as usize * self.nx + x as usize] {
                        best = best.min(seg_dist(q, poly[i], poly[i + 1]));
                    }
                }
            }
            // Every segment within distance r·cell of q has been seen.
            if best <= r as f64 * self.cell {
                return best;
            }
            r += 1;
            if r as usize > self.nx.max(self.ny) + 1 {
                return best;
            }
        }
    }
}

/// Two-sided (Hausdorff) distance between two curves, each sampled at `per_piece` points per
/// smooth piece: max over the samples of either of the distance to the other's dense polyline.
/// The polyline's chordal error (≤ κ ℓ²/8 for chords of length ℓ) bounds the error; choose
/// `per_piece` so that it is negligible. NaN if either curve evaluates to a non-finite point.
pub fn hausdorff_distance(a: &impl ParamCurve, b: &impl ParamCurve, per_piece: usize) -> f64 {
    let per_piece = per_piece.max(1);
    let pa = dense_points(a, per_piece);
    let pb = dense_points(b, per_piece);
    if pa.iter().chain(&pb).any(|p| !p.is_finite()) {
        return f64::NAN;
    }
    let ga = Grid::new(&pa);
    let gb = Grid::new(&pb);
    let d1 = pa
        .iter()
        .map(|q| polyline_distance(*q, &pb, &gb))
        .fold(0.0, f64::max);
    let d2 = pb
        .iter()
        .map(|q| polyline_distance(*q, &pa, &ga))
        .fold(0.0, f64::max);
    d1.max(d2)
}

//! Fitting a run with a given number n of off-curve points to a target, minimising the largest
//! distance: the first off-curve point on the target's start tangent ray (c_0 = S + a·T_0), the
//! last on its end tangent ray (c_{n−1} = E − b·T_1), so the run is G1 with whatever continues the
//! target at its ends; the others free. 2n − 2 unknowns for n ≥ 2; for n = 1 the one point is
//! the intersection of the two tangents (no freedom).
//!
//! **Method** (tangent-distance minimisation with Lawson's reweighting). The run is sampled at
//! fixed parameters, `SAMPLES` per arc; each sample B_j has its foot point C(τ_j) on the target
//! with unit normal ν_j there. The residual r_j = ν_j·(B_j − C(τ_j)) is the sample's signed
//! distance, and for fixed feet it is linear in the unknowns (B_j is linear in the control
//! points). Each step solves the weighted linear least squares problem min Σ w_j r_j² (banded
//! normal equations: a sample touches 3 control points), moves the feet by Newton, and
//! multiplies each weight by |r_j| (Lawson: the weighted L2 solutions tend to the minimax one).
//! The best iterate by max |r_j| is kept. The samples measure one side only and between samples
//! nothing: the certificate ([`super::bound`]) decides.

use glam::DVec2;

use super::run::QuadraticRun;
use super::smooth::Frame;
use super::target::Target;

/// Samples per arc.
pub const SAMPLES: usize = 6;

/// Newton steps of the samples' feet per iteration after the first.
const FOOT_STEPS: usize = 1;

/// Newton steps of the samples' feet on the starting run (from the split parameters).
const START_FOOT_STEPS: usize = 4;

/// A fitted run with the target parameters of its joints' feet and its largest sampled distance.
#[derive(Debug, Clone, PartialEq)]
pub struct Fitted {
    /// The run.
    pub run: QuadraticRun,
    /// Foot parameters of the joints m_1 … m_{n−1} on the target.
    pub joint_feet: Vec<f64>,
    /// Largest |r_j| over the samples (a lower estimate of the distance).
    pub sampled: f64,
}

/// The single off-curve point of a one-arc run: the intersection S + a T_0 = E − b T_1 of the
/// end tangents, if a > 0 and b > 0.
pub fn tangent_intersection(s: DVec2, t0: DVec2, e: DVec2, t1: DVec2) -> Option<DVec2> {
    let den = t0.perp_dot(t1);
    let d = e - s;
    let a = d.perp_dot(t1) / den;
    let b = t0.perp_dot(d) / den;
    let c = s + t0 * a;
    (a > 0.0 && b > 0.0 && c.is_finite()).then_some(c)
}

/// Split parameters σ_0 = 0 < … < σ_n = m at equal shares of ∫ |C'| (|κ| + κ_0)^(1/3) dτ (the
/// affine arc length element, kept positive through inflections by κ_0 = 1/length).
pub fn density_splits(target: &Target, n: usize) -> Vec<f64> {
    const PER_SEG: usize = 8;
    let m = target.len();
    let steps = m * PER_SEG;
    // First pass: speed and |κ| per sample (into `cum`, two slots each), and the length.
    let mut cum = vec![0.0; 2 * (steps + 1)];
    let mut len = 0.0;
    let mut prev = target.start();
    for j in 0..=steps {
        let t = j as f64 / PER_SEG as f64;
        let [p, d1, d2] = target.derivs(t);
        len += (p - prev).length();
        prev = p;
        let sp = d1.length();
        let kappa = if sp > 0.0 {
            (d1.perp_dot(d2) / (sp * sp * sp)).abs()
        } else {
            0.0
        };
        cum[2 * j] = sp;
        cum[2 * j + 1] = kappa;
    }
    // Second pass: the cumulative density in place (slot j, read before it is written).
    let k0 = 1.0 / len.max(1e-300);
    let mut last_rho = cum[0] * (cum[1] + k0).cbrt();
    cum[0] = 0.0;
    for j in 1..=steps {
        let rho = cum[2 * j] * (cum[2 * j + 1] + k0).cbrt();
        cum[j] = cum[j - 1] + 0.5 * (rho + last_rho);
        last_rho = rho;
    }
    cum.truncate(steps + 1);
    let total = cum[steps];
    let mut out = Vec::with_capacity(n + 1);
    out.push(0.0);
    let mut j = 0;
    for p in 1..n {
        let goal = total * p as f64 / n as f64;
        while j < steps && cum[j + 1] < goal {
            j += 1;
        }
        let span = cum[(j + 1).min(steps)] - cum[j];
        let frac = if span > 0.0 {
            ((goal - cum[j]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let t = (j as f64 + frac) / PER_SEG as f64;
        let last = *out.last().unwrap_or(&0.0);
        out.push(t.max(last + 1e-9).min(m as f64));
    }
    out.push(m as f64);
    out
}

/// A first run with n off-curve points: the target split by [`density_splits`], each part's
/// control point at the intersection of its end tangents (or, where they do not meet ahead, at
/// the quadratic Hermite estimate (X_0 + X_1)/2 + h(D_0 − D_1)/4); the first and last projected
/// onto the end tangent rays.
pub fn initial_run(target: &Target, n: usize, t0: DVec2, t1: DVec2) -> (QuadraticRun, Vec<f64>) {
    let sig = density_splits(target, n);
    let mut off = Vec::with_capacity(n);
    for p in 0..n {
        let (a, b) = (sig[p], sig[p + 1]);
        let [x0, d0, _] = target.derivs(a);
        let [x1, d1, _] = target.derivs(b - 1e-12 * (b - a));
        let h = b - a;
        let guess = match (d0.try_normalize(), d1.try_normalize()) {
            (Some(u0), Some(u1)) => tangent_intersection(x0, u0, x1, u1)
                .filter(|c| (*c - x0).length() < 2.0 * (x1 - x0).length()),
            _ => None,
        };
        off.push(guess.unwrap_or_else(|| 0.5 * (x0 + x1) + (d0 - d1) * (h / 4.0)));
    }
    let s = target.start();
    let e = target.end();
    let chord = (e - s).length().max(1e-300);
    let a = (off[0] - s).dot(t0).max(1e-3 * chord);
    off[0] = s + t0 * a;
    let b = (e - off[n - 1]).dot(t1).max(1e-3 * chord);
    off[n - 1] = e - t1 * b;
    (
        QuadraticRun {
            start: s,
            off,
            end: e,
        },
        sig,
    )
}

/// Band width (half bandwidth + 1) of the normal equations in the unknown order a, c_1, …,
/// c_{n−2}, b: a sample touches three control points, five unknowns apart at most.
const W_PLAIN: usize = 6;

/// Band width with the G2 rows of [`super::smooth`]: a row touches four control points.
pub(super) const W_G2: usize = 8;

/// Solves the symmetric positive definite banded system (upper band, `band[i][d]` = A[i][i+d],
/// d < W) in place by Cholesky; `false` if not positive definite.
pub(super) fn solve_banded<const W: usize>(band: &mut [[f64; W]], rhs: &mut [f64]) -> bool {
    const { assert!(W >= 1) };
    let bw = W - 1;
    let n = rhs.len();
    for i in 0..n {
        let mut s = band[i][0];
        for k in i.saturating_sub(bw)..i {
            let u = band[k][i - k];
            s -= u * u;
        }
        if s.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        let d = s.sqrt();
        band[i][0] = d;
        for j in i + 1..(i + bw + 1).min(n) {
            let mut t = band[i][j - i];
            for k in j.saturating_sub(bw)..i {
                t -= band[k][i - k] * band[k][j - k];
            }
            band[i][j - i] = t / d;
        }
    }
    for i in 0..n {
        let mut y = rhs[i];
        for k in i.saturating_sub(bw)..i {
            y -= band[k][i - k] * rhs[k];
        }
        rhs[i] = y / band[i][0];
    }
    for i in (0..n).rev() {
        let mut x = rhs[i];
        for j in i + 1..(i + bw + 1).min(n) {
            x -= band[i][j - i] * rhs[j];
        }
        rhs[i] = x / band[i][0];
    }
    true
}

/// Weights of the control points (c_{p−1}, c_p, c_{p+1}) and of S, E in arc p at s (n ≥ 2).
fn basis(p: usize, n: usize, s: f64) -> ([f64; 3], f64, f64) {
    let v = 1.0 - s;
    let (mut prev, mut cur, mut next, mut start, mut end) = (0.0, 2.0 * s * v, 0.0, 0.0, 0.0);
    if p == 0 {
        start = v * v;
    } else {
        prev = 0.5 * v * v;
        cur += 0.5 * v * v;
    }
    if p + 1 == n {
        end = s * s;
    } else {
        next = 0.5 * s * s;
        cur += 0.5 * s * s;
    }
    ([prev, cur, next], start, end)
}

/// Fits a run with n ≥ 1 off-curve points (see the module notes); `iters` least squares steps,
/// fewer when the largest sampled distance falls below `stop_below` (0: never; a search that
/// only needs some run within T stops there and certifies). `None` where no run with the first
/// and last points ahead on the tangent rays exists (n = 1 with tangents that do not meet
/// ahead) or the input is degenerate.
pub fn fit_run(
    target: &Target,
    n: usize,
    t0: DVec2,
    t1: DVec2,
    iters: usize,
    stop_below: f64,
) -> Option<Fitted> {
    fit_core::<W_PLAIN>(target, n, (t0, t1), iters, stop_below, None)
}

/// G2 rows for [`fit_core`]: the joints p whose neighbouring areas must be equal, and the run
/// (with its joints' feet) to start from.
pub(super) struct G2Start<'a> {
    /// Joints p ∈ 1 … n − 1, increasing.
    pub joints: &'a [usize],
    /// The starting run and the target parameters of its joints' feet.
    pub start: &'a Fitted,
}

/// The samples of a fit: `SAMPLES` fixed parameters (arc p, s) per arc of the run, each with its
/// foot τ_j on the target, the unit normal ν_j there, the residual r_j = ν_j·(B_j − C(τ_j)) and
/// Lawson's weight w_j.
struct Samples {
    params: Vec<(usize, f64)>,
    feet: Vec<f64>,
    normals: Vec<DVec2>,
    r: Vec<f64>,
    w: Vec<f64>,
}

impl Samples {
    /// The samples of an n-arc run, their feet at the same share of the split parameters `sig`
    /// (σ_0 … σ_n) as the samples of their arcs; unit weights.
    fn new(n: usize, sig: &[f64]) -> Self {
        let ns = n * SAMPLES;
        let params: Vec<(usize, f64)> = (0..ns)
            .map(|j| (j / SAMPLES, ((j % SAMPLES) as f64 + 0.5) / SAMPLES as f64))
            .collect();
        let feet = params
            .iter()
            .map(|&(p, u)| sig[p] + u * (sig[p + 1] - sig[p]))
            .collect();
        Self {
            params,
            feet,
            normals: vec![DVec2::ZERO; ns],
            r: vec![0.0; ns],
            w: vec![1.0; ns],
        }
    }

    /// Moves every foot by at most `steps` Newton steps (warm-started from the last: one is
    /// enough after the first measure, see [`Target::foot_steps`]) and sets the normals and
    /// residuals there; returns the largest |r_j|.
    fn measure(&mut self, target: &Target, run: &QuadraticRun, steps: usize) -> f64 {
        let mut worst = 0.0f64;
        for (j, &(p, u)) in self.params.iter().enumerate() {
            let b = run.eval(p as f64 + u).0;
            let (t, [c, d, _]) = target.foot_steps(b, self.feet[j], steps);
            self.feet[j] = t;
            let nv = d.perp().normalize_or_zero();
            self.normals[j] = nv;
            self.r[j] = nv.dot(b - c);
            worst = worst.max(self.r[j].abs());
        }
        worst
    }

    /// Lawson's update: w_j ← w_j |r_j|, normalised to a largest weight of 1 and floored at
    /// 1e-8.
    fn reweight(&mut self) {
        let mut mx = 0.0f64;
        for (w, r) in self.w.iter_mut().zip(&self.r) {
            *w *= r.abs();
            mx = mx.max(*w);
        }
        if mx > 0.0 {
            for w in self.w.iter_mut() {
                *w = (*w / mx).max(1e-8);
            }
        }
    }

    /// The weighted least squares problem of the residuals linearised at the current feet
    /// (fixed feet and normals: r_j is then linear in the unknowns), as banded normal equations
    /// (`band` and `rhs` overwritten).
    fn normal_equations<const W: usize>(
        &self,
        target: &Target,
        frame: &Frame,
        band: &mut [[f64; W]],
        rhs: &mut [f64],
    ) {
        let Frame { n, s, e, t0, t1 } = *frame;
        let nu = rhs.len();
        band.iter_mut().for_each(|row| *row = [0.0; W]);
        rhs.iter_mut().for_each(|v| *v = 0.0);
        for (j, &(p, u)) in self.params.iter().enumerate() {
            let (cw, ws, we) = basis(p, n, u);
            let nv = self.normals[j];
            let c = target.point(self.feet[j]);
            // Residual = f + Σ J_i x_i.
            let mut f = nv.dot(s * ws + e * we - c);
            let mut idx = [0usize; 6];
            let mut val = [0.0f64; 6];
            let mut cnt = 0;
            for (o, &cf) in cw.iter().enumerate() {
                if cf == 0.0 {
                    continue;
                }
                let k = p + o - 1;
                if k == 0 {
                    f += cf * nv.dot(s);
                    idx[cnt] = 0;
                    val[cnt] = cf * nv.dot(t0);
                    cnt += 1;
                } else if k == n - 1 {
                    f += cf * nv.dot(e);
                    idx[cnt] = nu - 1;
                    val[cnt] = -cf * nv.dot(t1);
                    cnt += 1;
                } else {
                    idx[cnt] = 2 * k - 1;
                    val[cnt] = cf * nv.x;
                    idx[cnt + 1] = 2 * k;
                    val[cnt + 1] = cf * nv.y;
                    cnt += 2;
                }
            }
            let wj = self.w[j];
            for a in 0..cnt {
                rhs[idx[a]] -= wj * val[a] * f;
                for b in 0..cnt {
                    if idx[b] >= idx[a] {
                        band[idx[a]][idx[b] - idx[a]] += wj * val[a] * val[b];
                    }
                }
            }
        }
    }
}

impl Frame {
    /// The unknowns x = (a, c_1, …, c_{n−2}, b) of a run with n ≥ 2 off-curve points.
    fn unknowns(&self, run: &QuadraticRun) -> Vec<f64> {
        let n = self.n;
        let nu = 2 * n - 2;
        let mut x = vec![0.0; nu];
        x[0] = (run.off[0] - self.s).dot(self.t0);
        for k in 1..n - 1 {
            x[2 * k - 1] = run.off[k].x;
            x[2 * k] = run.off[k].y;
        }
        x[nu - 1] = (self.e - run.off[n - 1]).dot(self.t1);
        x
    }

    /// The run's off-curve points from the unknowns.
    fn apply(&self, x: &[f64], run: &mut QuadraticRun) {
        let n = self.n;
        run.off[0] = self.s + self.t0 * x[0];
        for k in 1..n - 1 {
            run.off[k] = DVec2::new(x[2 * k - 1], x[2 * k]);
        }
        run.off[n - 1] = self.e - self.t1 * x[x.len() - 1];
    }
}

/// The run of one arc: its control point at the tangents' intersection (no freedom).
fn single_arc(s: DVec2, t0: DVec2, e: DVec2, t1: DVec2) -> Option<Fitted> {
    let c = tangent_intersection(s, t0, e, t1)?;
    Some(Fitted {
        run: QuadraticRun {
            start: s,
            off: vec![c],
            end: e,
        },
        joint_feet: Vec::new(),
        sampled: 0.0,
    })
}

/// The starting run of a fit with n ≥ 2 points and its split parameters σ_0 … σ_n: the G2
/// start's run with its joints' feet, or [`initial_run`]. `None` for a G2 start of another
/// count.
fn starting_run(
    target: &Target,
    n: usize,
    (t0, t1): (DVec2, DVec2),
    g2: &Option<G2Start>,
) -> Option<(QuadraticRun, Vec<f64>)> {
    match g2 {
        Some(g) if g.start.run.off.len() == n && g.start.joint_feet.len() + 1 == n => {
            let mut sig = Vec::with_capacity(n + 1);
            sig.push(0.0);
            sig.extend_from_slice(&g.start.joint_feet);
            sig.push(target.len() as f64);
            Some((g.start.run.clone(), sig))
        }
        Some(_) => None,
        None => Some(initial_run(target, n, t0, t1)),
    }
}

/// One damped least squares step from the unknowns x: the weighted normal equations of the
/// samples, a light damping towards x (it keeps weakly sampled points in place) and with
/// `joints` the equal-area penalty rows; `None` where the system is not positive definite or
/// its solution not finite.
fn least_squares_step<const W: usize>(
    samples: &Samples,
    target: &Target,
    frame: &Frame,
    x: &[f64],
    joints: &[usize],
) -> Option<Vec<f64>> {
    let nu = x.len();
    let mut band = vec![[0.0; W]; nu];
    let mut rhs = vec![0.0; nu];
    samples.normal_equations(target, frame, &mut band, &mut rhs);
    let mean_diag = band.iter().map(|r| r[0]).sum::<f64>() / nu as f64;
    let lambda = 1e-9 * mean_diag.max(1e-300);
    for i in 0..nu {
        band[i][0] += lambda;
        rhs[i] += lambda * x[i];
    }
    if !joints.is_empty() {
        frame.add_penalty(x, joints, mean_diag, &mut band, &mut rhs);
    }
    (solve_banded(&mut band, &mut rhs) && rhs.iter().all(|v| v.is_finite())).then_some(rhs)
}

/// The target parameters of the feet of the joints m_1 … m_{n−1} of a run, from the feet of
/// the samples on either side.
fn joint_feet_of(target: &Target, run: &QuadraticRun, feet: &[f64]) -> Vec<f64> {
    let n = run.off.len();
    let m = target.len() as f64;
    (1..n)
        .map(|p| {
            let guess = 0.5 * (feet[p * SAMPLES - 1] + feet[p * SAMPLES]);
            let mp = 0.5 * (run.off[p - 1] + run.off[p]);
            target.foot(mp, guess).clamp(0.0, m)
        })
        .collect()
}

/// The fit of [`fit_run`]; with `g2`, every iterate is projected onto the equal-area manifold of
/// its joints ([`super::smooth`]) and each least squares step carries those rows linearised as
/// a heavy penalty, so the minimax is sought among G2 runs. `W`: the band width of the normal
/// equations ([`W_PLAIN`], or [`W_G2`] with `g2`).
pub(super) fn fit_core<const W: usize>(
    target: &Target,
    n: usize,
    (t0, t1): (DVec2, DVec2),
    iters: usize,
    stop_below: f64,
    g2: Option<G2Start>,
) -> Option<Fitted> {
    let s = target.start();
    let e = target.end();
    if n == 1 {
        return single_arc(s, t0, e, t1);
    }
    let (mut run, sig) = starting_run(target, n, (t0, t1), &g2)?;
    let joints: &[usize] = g2.as_ref().map_or(&[], |g| g.joints);
    let frame = Frame { n, s, e, t0, t1 };
    let mut x = frame.unknowns(&run);
    if !joints.is_empty() && !frame.project(&mut x, joints) {
        return None;
    }
    let nu = x.len();
    let chord = (e - s).length().max(1e-300);
    let mut samples = Samples::new(n, &sig);
    frame.apply(&x, &mut run);
    let mut best = samples.measure(target, &run, START_FOOT_STEPS);
    let mut best_x = x.clone();
    let mut best_feet = samples.feet.clone();
    for it in 0..iters {
        let Some(mut next) = least_squares_step::<W>(&samples, target, &frame, &x, joints) else {
            break;
        };
        next[0] = next[0].max(1e-6 * chord);
        next[nu - 1] = next[nu - 1].max(1e-6 * chord);
        if !joints.is_empty() && !frame.project(&mut next, joints) {
            // The last feasible iterate stays the best one met.
            break;
        }
        x = next;
        frame.apply(&x, &mut run);
        let worst = samples.measure(target, &run, FOOT_STEPS);
        if worst < best {
            best = worst;
            best_x.copy_from_slice(&x);
            best_feet.copy_from_slice(&samples.feet);
        }
        if best < stop_below {
            break;
        }
        if it >= 1 {
            // Lawson's update (after two plain least squares steps have settled the feet).
            samples.reweight();
        }
    }
    frame.apply(&best_x, &mut run);
    let joint_feet = joint_feet_of(target, &run, &best_feet);
    Some(Fitted {
        run,
        joint_feet,
        sampled: best,
    })
}

//! Banded least squares by Givens rotations, for the stroke smoothing's penalised fit (the rows
//! of a P-spline touch at most [`W`] consecutive coefficients).

use crate::geom::numeric::tolerance::BAND_PIVOT;
use glam::DVec2;

/// Row width: the difference penalty of order 4 touches 5 consecutive coefficients.
pub(super) const W: usize = 5;

/// The upper-triangular band factor R (R(i, i + k) = `r[i][k]`) of a least-squares problem
/// min |M c − y|² whose rows each have at most W consecutive nonzeros, built row by row with
/// Givens rotations (cond(R) = cond(M), not its square as with the normal equations), and the
/// rotated right-hand side.
#[derive(Clone)]
pub(super) struct BandQr {
    pub(super) r: Vec<[f64; W]>,
    pub(super) y: Vec<DVec2>,
    pub(super) filled: Vec<bool>,
}

impl BandQr {
    pub(super) fn new(n: usize) -> Self {
        Self {
            r: vec![[0.0; W]; n],
            y: vec![DVec2::ZERO; n],
            filled: vec![false; n],
        }
    }

    /// Adds the row with coefficients `row` at columns start.. and right-hand side `y`.
    pub(super) fn add_row(&mut self, start: usize, mut row: [f64; W], mut y: DVec2) {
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
    pub(super) fn solve(&self) -> Option<Vec<DVec2>> {
        let n = self.r.len();
        let big = self.r.iter().map(|r| r[0].abs()).fold(0.0, f64::max);
        let mut c = vec![DVec2::ZERO; n];
        for i in (0..n).rev() {
            let d = self.r[i][0];
            if !self.filled[i] || d.is_nan() || d.abs() <= BAND_PIVOT * big {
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

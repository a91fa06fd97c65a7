//! Two-sided distances between curves by dense polylines and a uniform grid of their segments
//! (the pencil's measure of how far an output is from the smooth fit).

use crate::geom::numeric::tolerance::GRID_CELL_FLOOR;
use glam::DVec2;

use super::super::curve::{ParamCurve, segment_distance};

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
        let ext = (hi - lo).max(DVec2::splat(GRID_CELL_FLOOR));
        let nseg = poly.len().saturating_sub(1).max(1);
        let cell = ((ext.x * ext.y / nseg as f64).sqrt())
            .max(ext.max_element() / 256.0)
            .max(GRID_CELL_FLOOR);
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
                        best = best.min(segment_distance(q, poly[i], poly[i + 1]));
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

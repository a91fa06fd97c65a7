//! Ear-clipping triangulation of a simple polygon (f64), for filled areas.
//!
//! A vertex b with neighbours a, c is an ear when the turn a→b→c is convex (same sign as the
//! polygon's area) and no other remaining vertex lies in the triangle abc; clipping ears one by
//! one triangulates any simple polygon (Meisters' two-ears theorem) in O(n²).
//!
//! Degenerate input: fewer than three points or zero area → no triangles. Collinear vertices are
//! dropped without a triangle. Self-intersecting polygons have no ear at some step; then the
//! vertex at the scan position is clipped anyway so the loop always ends (the fill may overlap
//! itself there).

use glam::DVec2;

use crate::geom::det;

/// Triangles as index triples into `pts` (counter-clockwise in document space).
pub fn triangulate(pts: &[DVec2]) -> Vec<[usize; 3]> {
    let n = pts.len();
    if n < 3 {
        return Vec::new();
    }
    let area2: f64 = (0..n).map(|i| det(pts[i], pts[(i + 1) % n])).sum();
    if area2.is_nan() || area2 == 0.0 {
        return Vec::new();
    }
    let mut idx: Vec<usize> = if area2 > 0.0 {
        (0..n).collect()
    } else {
        (0..n).rev().collect()
    };
    let mut out = Vec::with_capacity(n - 2);
    let mut k = 0usize;
    let mut misses = 0usize;
    while idx.len() > 3 {
        let m = idx.len();
        k %= m;
        let (ia, ib, ic) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
        let (a, b, c) = (pts[ia], pts[ib], pts[ic]);
        let turn = det(b - a, c - b);
        if turn == 0.0 {
            idx.remove(k);
            misses = 0;
            continue;
        }
        let is_ear = turn > 0.0
            && !idx.iter().any(|&j| {
                j != ia && j != ib && j != ic && pts[j] != a && pts[j] != b && pts[j] != c && {
                    let p = pts[j];
                    det(b - a, p - a) >= 0.0 && det(c - b, p - b) >= 0.0 && det(a - c, p - c) >= 0.0
                }
            });
        if is_ear || misses >= m {
            out.push([ia, ib, ic]);
            idx.remove(k);
            misses = 0;
        } else {
            k += 1;
            misses += 1;
        }
    }
    if idx.len() == 3 {
        let (a, b, c) = (pts[idx[0]], pts[idx[1]], pts[idx[2]]);
        if det(b - a, c - b) != 0.0 {
            out.push([idx[0], idx[1], idx[2]]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(pts: &[DVec2], tris: &[[usize; 3]]) -> f64 {
        tris.iter()
            .map(|t| 0.5 * det(pts[t[1]] - pts[t[0]], pts[t[2]] - pts[t[0]]))
            .sum()
    }

    #[test]
    fn l_shape_area_is_exact_and_all_triangles_ccw() {
        // An L of area 3 (three unit squares), given clockwise.
        let pts: Vec<DVec2> = [(0., 0.), (0., 2.), (1., 2.), (1., 1.), (2., 1.), (2., 0.)]
            .iter()
            .map(|&(x, y)| DVec2::new(x, y))
            .collect();
        let tris = triangulate(&pts);
        assert_eq!(tris.len(), 4);
        assert!((area(&pts, &tris) - 3.0).abs() < 1e-12);
        for t in &tris {
            assert!(det(pts[t[1]] - pts[t[0]], pts[t[2]] - pts[t[0]]) > 0.0);
        }
    }

    #[test]
    fn comb_like_strip_area_matches_shoelace() {
        // A strip between y = sin x and y = sin x + 1 + x²/10: a non-convex simple polygon.
        let n = 200;
        let xs: Vec<f64> = (0..n).map(|i| i as f64 * 0.05).collect();
        let mut pts: Vec<DVec2> = xs.iter().map(|&x| DVec2::new(x, x.sin())).collect();
        pts.extend(
            xs.iter()
                .rev()
                .map(|&x| DVec2::new(x, x.sin() + 1.0 + x * x / 10.0)),
        );
        let shoelace: f64 = 0.5
            * (0..pts.len())
                .map(|i| det(pts[i], pts[(i + 1) % pts.len()]))
                .sum::<f64>();
        let tris = triangulate(&pts);
        assert_eq!(tris.len(), pts.len() - 2);
        assert!((area(&pts, &tris) - shoelace.abs()).abs() < 1e-9 * shoelace.abs());
    }

    #[test]
    fn degenerate_inputs_give_no_triangles() {
        assert!(triangulate(&[]).is_empty());
        assert!(triangulate(&[DVec2::ZERO, DVec2::X]).is_empty());
        assert!(triangulate(&[DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)]).is_empty());
    }
}

//! The part of a scene near the view: a [`Region`] (the viewport in document units with a margin)
//! and [`Scene::clip_to`], which cuts strokes and polygons at it and drops markers outside it, in
//! f64.
//!
//! Why: at deep zoom a polyline vertex far outside the view lies millions of pixels away, and a
//! chord between two such vertices, drawn in f32 on the GPU, wanders by a fraction of that
//! distance (≈ 6·10⁻⁸ of it) — across the screen, where it does not belong. Cut at a region a
//! few viewports wide, every vertex the GPU sees lies within a few thousand pixels of the view,
//! so the drawing is exact to a small fraction of a pixel at every zoom, and the buffers hold
//! only what can be seen.
//!
//! The cut ends of a stroke lie outside the viewport (the region's margin is wider than any
//! stroke or marker), so its caps and joins there are never seen; a dashed stroke's pattern keeps
//! its phase along the original stroke (the dash offset of each cut piece is advanced by the
//! length cut away), so panning never makes dashes jump.

use glam::DVec2;

use super::scene::{Polygon, Scene, Stroke};

/// An axis-aligned rectangle in document units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Region {
    /// The lower-left corner (smallest x and y).
    pub min: DVec2,
    /// The upper-right corner.
    pub max: DVec2,
}

impl Region {
    /// The rectangle spanned by two corners (in any order).
    pub fn new(a: DVec2, b: DVec2) -> Self {
        Region {
            min: a.min(b),
            max: a.max(b),
        }
    }

    /// The rectangle of `size` (width, height) centred at `centre`.
    pub fn around(centre: DVec2, size: DVec2) -> Self {
        Region::new(centre - 0.5 * size, centre + 0.5 * size)
    }

    /// Finite corners, `min ≤ max`.
    pub fn is_valid(&self) -> bool {
        self.min.is_finite() && self.max.is_finite() && self.min.cmple(self.max).all()
    }

    /// Width and height.
    pub fn size(&self) -> DVec2 {
        self.max - self.min
    }

    /// The centre.
    pub fn centre(&self) -> DVec2 {
        0.5 * (self.min + self.max)
    }

    /// Grown by `d` on every side.
    pub fn expanded(&self, d: f64) -> Self {
        Region {
            min: self.min - DVec2::splat(d),
            max: self.max + DVec2::splat(d),
        }
    }

    /// Whether `p` lies inside (boundary included).
    pub fn contains(&self, p: DVec2) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// Whether the box `[lo, hi]` lies inside.
    pub fn contains_box(&self, lo: DVec2, hi: DVec2) -> bool {
        lo.cmpge(self.min).all() && hi.cmple(self.max).all()
    }

    /// Whether the box `[lo, hi]` meets this region.
    pub fn intersects_box(&self, lo: DVec2, hi: DVec2) -> bool {
        lo.cmple(self.max).all() && hi.cmpge(self.min).all()
    }

    /// The part of the segment `[a, b]` inside, as parameters `0 ≤ u0 ≤ u1 ≤ 1` along it
    /// (Liang–Barsky); `None` when it misses.
    pub fn clip_segment(&self, a: DVec2, b: DVec2) -> Option<(f64, f64)> {
        let d = b - a;
        let (mut u0, mut u1) = (0.0f64, 1.0f64);
        for (p, q) in [
            (-d.x, a.x - self.min.x),
            (d.x, self.max.x - a.x),
            (-d.y, a.y - self.min.y),
            (d.y, self.max.y - a.y),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    u0 = u0.max(r);
                } else {
                    u1 = u1.min(r);
                }
                if u0 > u1 {
                    return None;
                }
            }
        }
        Some((u0, u1))
    }
}

/// Axis-aligned bounds of the finite points; `None` when there are none.
pub fn bounds_of(pts: &[DVec2]) -> Option<(DVec2, DVec2)> {
    let mut out: Option<(DVec2, DVec2)> = None;
    for &p in pts.iter().filter(|p| p.is_finite()) {
        out = Some(match out {
            None => (p, p),
            Some((lo, hi)) => (lo.min(p), hi.max(p)),
        });
    }
    out
}

/// The pieces of an open polyline inside `region`, each with the length of the polyline before
/// its first point (document units). Non-finite points split the polyline (their neighbours'
/// segments are dropped), as the renderer does.
pub fn clip_polyline(pts: &[DVec2], region: &Region) -> Vec<(Vec<DVec2>, f64)> {
    let mut out: Vec<(Vec<DVec2>, f64)> = Vec::new();
    let mut cur: Vec<DVec2> = Vec::new();
    let mut cur_start = 0.0;
    let mut along = 0.0;
    let flush = |cur: &mut Vec<DVec2>, start: f64, out: &mut Vec<(Vec<DVec2>, f64)>| {
        if !cur.is_empty() {
            out.push((std::mem::take(cur), start));
        }
    };
    if pts.len() == 1 {
        if pts[0].is_finite() && region.contains(pts[0]) {
            out.push((vec![pts[0]], 0.0));
        }
        return out;
    }
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        if !(a.is_finite() && b.is_finite()) {
            flush(&mut cur, cur_start, &mut out);
            continue;
        }
        let len = (b - a).length();
        match region.clip_segment(a, b) {
            Some((u0, u1)) => {
                let (p, q) = (a + (b - a) * u0, a + (b - a) * u1);
                let p = if u0 == 0.0 { a } else { p };
                let q = if u1 == 1.0 { b } else { q };
                if u0 > 0.0 || cur.is_empty() {
                    flush(&mut cur, cur_start, &mut out);
                    cur_start = along + len * u0;
                    cur.push(p);
                }
                cur.push(q);
                if u1 < 1.0 {
                    flush(&mut cur, cur_start, &mut out);
                }
            }
            None => flush(&mut cur, cur_start, &mut out),
        }
        along += len;
    }
    flush(&mut cur, cur_start, &mut out);
    out
}

/// A polygon cut by `region` (Sutherland–Hodgman; the polygon's non-finite vertices dropped).
pub fn clip_polygon(pts: &[DVec2], region: &Region) -> Vec<DVec2> {
    let mut poly: Vec<DVec2> = pts.iter().copied().filter(|p| p.is_finite()).collect();
    // Each edge of the region as (axis, bound, keep the side ≥ bound?).
    for (axis, bound, keep_above) in [
        (0, region.min.x, true),
        (0, region.max.x, false),
        (1, region.min.y, true),
        (1, region.max.y, false),
    ] {
        if poly.is_empty() {
            break;
        }
        let inside = |p: DVec2| {
            if keep_above {
                p[axis] >= bound
            } else {
                p[axis] <= bound
            }
        };
        let mut out = Vec::with_capacity(poly.len() + 4);
        for i in 0..poly.len() {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            let (ia, ib) = (inside(a), inside(b));
            if ia {
                out.push(a);
            }
            if ia != ib {
                let u = (bound - a[axis]) / (b[axis] - a[axis]);
                let mut p = a + (b - a) * u;
                p[axis] = bound;
                out.push(p);
            }
        }
        poly = out;
    }
    poly
}

impl Scene {
    /// Cuts the scene at `region` (see the module docs): strokes and polygons that leave it are
    /// cut at its edge, markers outside it are dropped, everything inside is kept exactly. `zoom`
    /// (logical px per document unit) turns the length cut off a dashed stroke into the dash
    /// offset of the piece that follows, so the pattern keeps its phase. An invalid region keeps
    /// the scene as it is.
    pub fn clip_to(&mut self, region: &Region, zoom: f64) {
        if !region.is_valid() {
            return;
        }
        self.origin = region.centre();
        let strokes = std::mem::take(&mut self.strokes);
        for s in strokes {
            match bounds_of(&s.points) {
                None => {}
                Some((lo, hi)) if region.contains_box(lo, hi) => self.strokes.push(s),
                Some((lo, hi)) if !region.intersects_box(lo, hi) => {}
                Some(_) => self.push_clipped(s, region, zoom),
            }
        }
        let polygons = std::mem::take(&mut self.polygons);
        for p in polygons {
            match bounds_of(&p.points) {
                None => {}
                Some((lo, hi)) if region.contains_box(lo, hi) => self.polygons.push(p),
                Some((lo, hi)) if !region.intersects_box(lo, hi) => {}
                Some(_) => {
                    let points = clip_polygon(&p.points, region);
                    if points.len() >= 3 {
                        self.polygons.push(Polygon {
                            points,
                            fill: p.fill,
                        });
                    }
                }
            }
        }
        self.markers
            .retain(|m| m.pos.is_finite() && region.contains(m.pos));
    }

    fn push_clipped(&mut self, s: Stroke, region: &Region, zoom: f64) {
        let mut pts = s.points;
        // Length along the original stroke before the cut polyline's first point.
        let mut before = 0.0;
        let mut perimeter = f64::INFINITY;
        if s.closed && pts.len() > 2 && pts.iter().all(|p| p.is_finite()) {
            // Cut open at a vertex outside the region (the caller saw one: the loop leaves it),
            // so that no piece is split at the loop's start; the closing segment is an ordinary
            // one.
            if let Some(k) = pts.iter().position(|p| !region.contains(*p)) {
                before = pts[..=k].windows(2).map(|w| (w[1] - w[0]).length()).sum();
                pts.rotate_left(k);
            }
            let first = pts[0];
            pts.push(first);
            perimeter = pts.windows(2).map(|w| (w[1] - w[0]).length()).sum();
        }
        for (piece, start) in clip_polyline(&pts, region) {
            let start = (start + before) % perimeter;
            let mut style = s.style.clone();
            if let Some(d) = style.dash.as_mut() {
                let period: f64 = d
                    .normalized()
                    .map(|p| p.iter().map(|&v| f64::from(v)).sum())
                    .unwrap_or(0.0);
                if period > 0.0 && zoom.is_finite() && start > 0.0 {
                    let shift = (start * zoom).rem_euclid(period);
                    d.offset = ((f64::from(d.offset) + shift).rem_euclid(period)) as f32;
                }
            }
            self.strokes.push(Stroke {
                points: piece,
                closed: false,
                style,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::scene::{Dash, Marker, MarkerShape, Rgba, StrokeStyle};

    fn unit() -> Region {
        Region::new(DVec2::ZERO, DVec2::ONE)
    }

    #[test]
    fn segments_are_cut_at_the_edges() {
        let r = unit();
        // Horizontal through the middle, from x = −1 to 2: the inside is u ∈ [1/3, 2/3].
        let (u0, u1) = r
            .clip_segment(DVec2::new(-1.0, 0.5), DVec2::new(2.0, 0.5))
            .expect("hits");
        assert!((u0 - 1.0 / 3.0).abs() < 1e-15 && (u1 - 2.0 / 3.0).abs() < 1e-15);
        assert!(
            r.clip_segment(DVec2::new(-1.0, 2.0), DVec2::new(2.0, 2.0))
                .is_none()
        );
        // A diagonal passing the corner (1, 1) outside: x + y = 3.
        assert!(
            r.clip_segment(DVec2::new(2.5, 0.5), DVec2::new(0.5, 2.5))
                .is_none()
        );
        assert_eq!(
            r.clip_segment(DVec2::new(0.2, 0.2), DVec2::new(0.8, 0.3)),
            Some((0.0, 1.0))
        );
    }

    #[test]
    fn a_polyline_leaving_and_reentering_gives_two_pieces_with_their_offsets() {
        // (−1, .5) → (.5, .5) → (.5, 3) → (2, 3) → (2, .5)?  Simpler: in, out, in.
        let pts = vec![
            DVec2::new(-1.0, 0.5),
            DVec2::new(0.5, 0.5),
            DVec2::new(0.5, 2.0),
            DVec2::new(0.7, 2.0),
            DVec2::new(0.7, 0.2),
        ];
        let pieces = clip_polyline(&pts, &unit());
        assert_eq!(pieces.len(), 2);
        let (a, sa) = &pieces[0];
        assert_eq!(
            a,
            &vec![
                DVec2::new(0.0, 0.5),
                DVec2::new(0.5, 0.5),
                DVec2::new(0.5, 1.0)
            ]
        );
        assert!((sa - 1.0).abs() < 1e-15);
        let (b, sb) = &pieces[1];
        assert_eq!(b, &vec![DVec2::new(0.7, 1.0), DVec2::new(0.7, 0.2)]);
        // 1.5 + 1.5 + 0.2 + 1.0 along the polyline before (0.7, 1).
        assert!((sb - 4.2).abs() < 1e-12, "{sb}");
    }

    #[test]
    fn clipping_keeps_inside_strokes_and_markers_and_advances_dash_phase() {
        let mut s = Scene::new();
        let inside = vec![DVec2::new(0.1, 0.1), DVec2::new(0.9, 0.9)];
        s.polyline(inside.clone(), StrokeStyle::solid(1.0, Rgba::BLACK));
        s.polyline(
            vec![DVec2::new(-9.5, 0.5), DVec2::new(0.5, 0.5)],
            StrokeStyle::solid(1.0, Rgba::BLACK).dashed(Dash::new(6.0, 4.0)),
        );
        s.marker(Marker::new(
            DVec2::new(0.5, 0.5),
            MarkerShape::Circle,
            5.0,
            Rgba::BLACK,
        ));
        s.marker(Marker::new(
            DVec2::new(5.0, 0.5),
            MarkerShape::Circle,
            5.0,
            Rgba::BLACK,
        ));
        s.polygon(
            vec![
                DVec2::new(-1.0, -1.0),
                DVec2::new(2.0, -1.0),
                DVec2::new(0.5, 2.0),
            ],
            Rgba::BLACK,
        );
        s.clip_to(&unit(), 3.0);
        assert_eq!(s.strokes[0].points, inside);
        assert_eq!(
            s.strokes[1].points,
            vec![DVec2::new(0.0, 0.5), DVec2::new(0.5, 0.5)]
        );
        // 9.5 units cut off at 3 px/unit = 28.5 px; the period is 10 px: offset 8.5.
        let off = s.strokes[1].style.dash.as_ref().expect("dash").offset;
        assert!((off - 8.5).abs() < 1e-5, "{off}");
        assert_eq!(s.markers.len(), 1);
        // The triangle is cut to a polygon inside the square.
        assert!(s.polygons[0].points.iter().all(|p| unit().contains(*p)));
        assert!(s.polygons[0].points.len() >= 4);
    }

    #[test]
    fn a_closed_loop_crossing_the_edge_is_cut_open() {
        let mut s = Scene::new();
        s.closed_loop(
            vec![
                DVec2::new(0.5, 0.5),
                DVec2::new(1.5, 0.5),
                DVec2::new(1.5, 0.8),
                DVec2::new(0.5, 0.8),
            ],
            StrokeStyle::solid(1.0, Rgba::BLACK),
        );
        s.clip_to(&unit(), 1.0);
        assert_eq!(s.strokes.len(), 1);
        assert!(!s.strokes[0].closed);
        assert_eq!(
            s.strokes[0].points,
            vec![
                DVec2::new(1.0, 0.8),
                DVec2::new(0.5, 0.8),
                DVec2::new(0.5, 0.5),
                DVec2::new(1.0, 0.5)
            ]
        );
    }
}

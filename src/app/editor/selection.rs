//! The selection: control points and whole curves, across curves, and the curve in focus (the
//! one whose read-outs the side panel shows).
//!
//! A selected point is `(curve, point)` in `AnyCurve::control_points` numbering. A curve can be
//! selected as a whole (click on its drawing, Ctrl+A) without any of its points. The focus
//! follows the last curve clicked; it stays when the selection is emptied (Esc), so that the
//! side panel keeps showing something.

use std::collections::BTreeSet;

use glam::DVec2;

use crate::app::document::Document;

/// What is selected.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Selection {
    /// The curve whose read-outs the side panel shows (the last one clicked).
    pub focus: Option<usize>,
    points: BTreeSet<(usize, usize)>,
    curves: BTreeSet<usize>,
}

impl Selection {
    /// Nothing selected, focus on `focus`.
    pub fn focused(focus: Option<usize>) -> Self {
        Selection {
            focus,
            ..Selection::default()
        }
    }

    /// Whether nothing (no point, no curve) is selected.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty() && self.curves.is_empty()
    }

    /// Deselects everything (the focus stays).
    pub fn clear(&mut self) {
        self.points.clear();
        self.curves.clear();
    }

    /// The selected points, by curve then index.
    pub fn points(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.points.iter().copied()
    }

    /// The number of selected points.
    pub fn point_count(&self) -> usize {
        self.points.len()
    }

    /// The selected point indices of curve `c`, ascending.
    pub fn points_of(&self, c: usize) -> Vec<usize> {
        self.points
            .range((c, 0)..=(c, usize::MAX))
            .map(|&(_, i)| i)
            .collect()
    }

    /// The curves selected as a whole, ascending.
    pub fn curves(&self) -> impl Iterator<Item = usize> + '_ {
        self.curves.iter().copied()
    }

    /// Whether curve `c` is selected as a whole.
    pub fn has_curve(&self, c: usize) -> bool {
        self.curves.contains(&c)
    }

    /// Whether point `i` of curve `c` is selected.
    pub fn has_point(&self, c: usize, i: usize) -> bool {
        self.points.contains(&(c, i))
    }

    /// The curves with anything selected (whole, or some of their points), ascending.
    pub fn touched(&self) -> Vec<usize> {
        let mut v: BTreeSet<usize> = self.curves.clone();
        v.extend(self.points.iter().map(|&(c, _)| c));
        v.into_iter().collect()
    }

    /// Selects point `i` of curve `c` alone (`add`: keeps the rest); focus on `c`.
    pub fn select_point(&mut self, c: usize, i: usize, add: bool) {
        if !add {
            self.clear();
        }
        self.points.insert((c, i));
        self.focus = Some(c);
    }

    /// Shift-click on a point: toggles it; focus on `c`.
    pub fn toggle_point(&mut self, c: usize, i: usize) {
        if !self.points.remove(&(c, i)) {
            self.points.insert((c, i));
        }
        self.focus = Some(c);
    }

    /// Selects curve `c` as a whole (`add`: keeps the rest); focus on `c`.
    pub fn select_curve(&mut self, c: usize, add: bool) {
        if !add {
            self.clear();
        }
        self.curves.insert(c);
        self.focus = Some(c);
    }

    /// Shift-click on a curve: toggles it; focus on `c`.
    pub fn toggle_curve(&mut self, c: usize) {
        if !self.curves.remove(&c) {
            self.curves.insert(c);
        }
        self.focus = Some(c);
    }

    /// Every visible curve as a whole (Ctrl+A); the focus stays, or goes to the first.
    pub fn select_all(&mut self, doc: &Document) {
        self.clear();
        self.curves
            .extend((0..doc.curves.len()).filter(|&c| doc.curves[c].visible));
        if self.focus.is_none_or(|f| f >= doc.curves.len()) {
            self.focus = self.curves.iter().next().copied();
        }
    }

    /// Box select: the control points of every visible curve inside `[lo, hi]` (`add`: keeps
    /// the rest). The focus goes to the first curve with a point inside, if any.
    pub fn select_box(&mut self, doc: &Document, a: DVec2, b: DVec2, add: bool) {
        let (lo, hi) = (a.min(b), a.max(b));
        if !add {
            self.clear();
        }
        let mut first = None;
        for (c, it) in doc.curves.iter().enumerate() {
            if !it.visible {
                continue;
            }
            for (i, p) in it.curve.control_points().iter().enumerate() {
                if p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y {
                    self.points.insert((c, i));
                    first.get_or_insert(c);
                }
            }
        }
        if let Some(c) = first {
            self.focus = Some(c);
        }
    }

    /// Every point the selection moves: the selected points, and all points of the curves
    /// selected as a whole, by curve.
    pub fn moved_points(&self, doc: &Document) -> Vec<(usize, Vec<usize>)> {
        self.touched()
            .into_iter()
            .filter_map(|c| {
                let n = doc.curves.get(c)?.curve.control_points().len();
                let idx: Vec<usize> = if self.curves.contains(&c) {
                    (0..n).collect()
                } else {
                    self.points_of(c).into_iter().filter(|&i| i < n).collect()
                };
                (!idx.is_empty()).then_some((c, idx))
            })
            .collect()
    }

    /// Drops what no longer exists in `doc` (after undo, a delete, a new document); the focus
    /// moves to the last curve when its curve is gone.
    pub fn clamp(&mut self, doc: &Document) {
        let n = doc.curves.len();
        self.curves.retain(|&c| c < n);
        self.points.retain(|&(c, i)| {
            doc.curves
                .get(c)
                .is_some_and(|it| i < it.curve.control_points().len())
        });
        if self.focus.is_some_and(|f| f >= n) {
            self.focus = n.checked_sub(1);
        }
    }

    /// After curve `index` was removed: indices above it shift down.
    pub fn curve_removed(&mut self, index: usize) {
        self.curves = self
            .curves
            .iter()
            .filter(|&&c| c != index)
            .map(|&c| if c > index { c - 1 } else { c })
            .collect();
        self.points = self
            .points
            .iter()
            .filter(|&&(c, _)| c != index)
            .map(|&(c, i)| if c > index { (c - 1, i) } else { (c, i) })
            .collect();
        self.focus = match self.focus {
            Some(f) if f > index => Some(f - 1),
            Some(f) if f == index => index.checked_sub(1).or(Some(0)),
            f => f,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::document::CurveItem;
    use crate::geom::Bezier;

    fn doc3() -> Document {
        let mk = |dx: f64| CurveItem {
            name: format!("c{dx}"),
            visible: true,
            nodes: Vec::new(),
            curve: Bezier::new(vec![
                DVec2::new(dx, 0.0),
                DVec2::new(dx + 1.0, 1.0),
                DVec2::new(dx + 2.0, 0.0),
            ])
            .expect("bezier")
            .into(),
        };
        Document {
            curves: vec![mk(0.0), mk(10.0), mk(20.0)],
            ..Document::default()
        }
    }

    #[test]
    fn box_select_spans_every_visible_curve() {
        let d = doc3();
        let mut s = Selection::default();
        s.select_box(&d, DVec2::new(-1.0, 0.5), DVec2::new(30.0, 2.0), false);
        // The middle point (y = 1) of each of the three curves.
        assert_eq!(s.points().collect::<Vec<_>>(), vec![(0, 1), (1, 1), (2, 1)]);
        s.select_box(&d, DVec2::new(-1.0, -1.0), DVec2::new(0.5, 0.5), true);
        assert_eq!(s.point_count(), 4);
        assert_eq!(s.points_of(0), vec![0, 1]);
    }

    #[test]
    fn click_shift_click_select_all_and_clamp() {
        let d = doc3();
        let mut s = Selection::default();
        s.select_point(1, 2, false);
        s.toggle_point(2, 0);
        assert_eq!(s.touched(), vec![1, 2]);
        s.toggle_point(2, 0);
        assert_eq!(s.touched(), vec![1]);
        s.select_all(&d);
        assert_eq!(s.curves().collect::<Vec<_>>(), vec![0, 1, 2]);
        assert_eq!(s.point_count(), 0);
        assert_eq!(s.moved_points(&d).len(), 3);
        s.curve_removed(0);
        assert_eq!(s.curves().collect::<Vec<_>>(), vec![0, 1]);
        let mut short = d.clone();
        short.curves.truncate(1);
        s.clamp(&short);
        assert_eq!(s.curves().collect::<Vec<_>>(), vec![0]);
        assert_eq!(s.focus, Some(0));
        s.clear();
        assert!(s.is_empty());
        assert_eq!(s.focus, Some(0), "Esc keeps the focus");
    }
}

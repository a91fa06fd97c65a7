//! The selection box of the select tool: the bounding box of the control points of the curves
//! selected whole, with eight scale handles (corners and edge midpoints, just outside the box),
//! a rotate handle above its top edge, and its inside to move. Dragging a scale handle keeps the
//! opposite corner (or edge) fixed, Shift scales uniformly; the rotate handle, or a corner
//! dragged with Ctrl, turns the selection about the box centre (Shift: in steps of 15°). The map
//! of a drag is one `DAffine2` from where the drag started (`geom::affine_map` applies it to
//! every kind of curve exactly).

use glam::{DAffine2, DMat2, DVec2};

use super::{Selection, ViewXf};
use crate::app::document::Document;
use crate::geom::ParamCurve;
use crate::geom::affine_map;

/// How far (screen points) the scale handles sit outside the box, along the outward diagonal or
/// normal.
pub const HANDLE_OFFSET: f32 = 8.0;
/// How far (screen points) above the top edge the rotate handle sits.
pub const ROTATE_OFFSET: f32 = 28.0;
/// Hit radius of a handle, in screen points.
pub const HANDLE_HIT: f32 = 6.0;
/// Half the side of a drawn scale handle, in screen points.
const HANDLE_HALF: f32 = 4.0;
/// The rotation step with Shift, in degrees.
pub const ROTATE_STEP_DEG: f64 = 15.0;

/// What part of the box a drag grabbed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Grip {
    /// A scale handle: `ix`, `iy` ∈ {−1, 0, 1} say which side in document axes (x right, y
    /// up); a corner has both non-zero, an edge midpoint one.
    Scale {
        /// −1 left, 0 middle, 1 right.
        ix: i8,
        /// −1 bottom, 0 middle, 1 top.
        iy: i8,
    },
    /// The rotate handle (or a corner dragged with Ctrl).
    Rotate,
    /// Inside the box.
    Move,
}

/// The finite points that span a curve's box: its control points, or for a curve without them
/// (a formula) 65 samples. The selection box and the centre of rotations and flips use it.
pub fn box_points(c: &crate::geom::AnyCurve) -> Vec<DVec2> {
    let mut pts = c.control_points();
    if pts.is_empty() {
        let (a, b) = c.domain();
        pts = (0..=64)
            .map(|k| c.eval(a + (b - a) * f64::from(k) / 64.0))
            .collect();
    }
    pts.retain(|p| p.is_finite());
    pts
}

/// The selection box, in document units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelBox {
    /// Lower left corner.
    pub lo: DVec2,
    /// Upper right corner.
    pub hi: DVec2,
}

impl SelBox {
    /// The box of the visible curves selected whole (their control points; a curve without
    /// control points, a formula, by 65 samples) and of the selected points of other curves;
    /// `None` when nothing selected has a finite point, or the selection is one point.
    pub fn of(doc: &Document, sel: &Selection) -> Option<SelBox> {
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for ci in sel.curves() {
            let Some(it) = doc.curves.get(ci).filter(|it| it.visible) else {
                continue;
            };
            for p in box_points(&it.curve) {
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        // Selected points of curves not selected whole: the box of at least two of them (one
        // point moves by its own drag). The points come ordered by curve: each curve's control
        // points are read once (this runs every frame, for the paint and the hover cursor).
        let mut points = 0;
        let mut current: Option<(usize, Vec<DVec2>)> = None;
        for (ci, pi) in sel.points().filter(|&(ci, _)| !sel.has_curve(ci)) {
            if current.as_ref().is_none_or(|(c, _)| *c != ci) {
                let cps = doc
                    .curves
                    .get(ci)
                    .filter(|it| it.visible)
                    .map_or_else(Vec::new, |it| it.curve.control_points());
                current = Some((ci, cps));
            }
            let Some(p) = current
                .as_ref()
                .and_then(|(_, cps)| cps.get(pi).copied())
                .filter(|p| p.is_finite())
            else {
                continue;
            };
            lo = lo.min(p);
            hi = hi.max(p);
            points += 1;
        }
        if points == 1 && sel.curves().next().is_none() {
            return None;
        }
        (lo.x <= hi.x && lo.y <= hi.y).then_some(SelBox { lo, hi })
    }

    /// The centre.
    pub fn centre(&self) -> DVec2 {
        0.5 * (self.lo + self.hi)
    }

    /// The point of the box at side (`ix`, `iy`): −1 the low side, 1 the high side, 0 the
    /// middle.
    pub fn at(&self, ix: i8, iy: i8) -> DVec2 {
        let pick = |i: i8, lo: f64, hi: f64| match i {
            i if i < 0 => lo,
            0 => 0.5 * (lo + hi),
            _ => hi,
        };
        DVec2::new(
            pick(ix, self.lo.x, self.hi.x),
            pick(iy, self.lo.y, self.hi.y),
        )
    }

    /// The handles and where they are on screen: the four corners, the four edge midpoints,
    /// then the rotate handle.
    pub fn handles(&self, xf: &ViewXf) -> Vec<(Grip, egui::Pos2)> {
        const SIDES: [(i8, i8); 8] = [
            (-1, -1),
            (1, -1),
            (1, 1),
            (-1, 1),
            (0, -1),
            (1, 0),
            (0, 1),
            (-1, 0),
        ];
        let mut out: Vec<(Grip, egui::Pos2)> = SIDES
            .iter()
            .map(|&(ix, iy)| {
                // Screen y runs down: the outward direction is (ix, −iy).
                let dir = egui::vec2(f32::from(ix), -f32::from(iy)).normalized();
                let p = xf.pos_on_screen(self.at(ix, iy)) + dir * HANDLE_OFFSET;
                (Grip::Scale { ix, iy }, p)
            })
            .collect();
        let top = xf.pos_on_screen(self.at(0, 1));
        out.push((Grip::Rotate, top - egui::vec2(0.0, ROTATE_OFFSET)));
        out
    }

    /// The grip under the screen point `p`: a handle within [`HANDLE_HIT`] (the nearest; with
    /// `ctrl` a corner rotates), else `Move` inside the box, else `None`.
    pub fn grip_at(&self, xf: &ViewXf, p: egui::Pos2, ctrl: bool) -> Option<Grip> {
        let best = self
            .handles(xf)
            .into_iter()
            .map(|(g, q)| (g, q.distance(p)))
            .filter(|(_, d)| *d <= HANDLE_HIT)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((g, _)) = best {
            return Some(match g {
                Grip::Scale { ix, iy } if ctrl && ix != 0 && iy != 0 => Grip::Rotate,
                g => g,
            });
        }
        let r = egui::Rect::from_two_pos(xf.pos_on_screen(self.lo), xf.pos_on_screen(self.hi));
        r.contains(p).then_some(Grip::Move)
    }

    /// The map of a drag of `grip` from `start` to `now` (document units); `uniform`: Shift
    /// (scale: both axes by the factor along the grabbed corner's diagonal, or of the grabbed
    /// edge; rotate: to a multiple of [`ROTATE_STEP_DEG`]). `None` where the drag has no
    /// direction or the map would be singular (the handle on the fixed side).
    pub fn map(&self, grip: Grip, start: DVec2, now: DVec2, uniform: bool) -> Option<DAffine2> {
        let d = now - start;
        if !d.is_finite() {
            return None;
        }
        let map = match grip {
            Grip::Move => affine_map::translation(d),
            Grip::Scale { ix, iy } => {
                let fixed = self.at(-ix, -iy);
                let g = self.at(ix, iy);
                let (u, v) = (g - fixed, g + d - fixed);
                let factor = |i: i8, u: f64, v: f64| {
                    if i != 0 && u != 0.0 { v / u } else { 1.0 }
                };
                let (mut sx, mut sy) = (factor(ix, u.x, v.x), factor(iy, u.y, v.y));
                if uniform {
                    let s = if ix != 0 && iy != 0 {
                        let l2 = u.length_squared();
                        if l2 == 0.0 {
                            return None;
                        }
                        u.dot(v) / l2
                    } else if ix != 0 {
                        sx
                    } else {
                        sy
                    };
                    (sx, sy) = (s, s);
                }
                affine_map::scaling(fixed, sx, sy)
            }
            Grip::Rotate => {
                let c = self.centre();
                let (a, b) = (start - c, now - c);
                if a.length_squared() == 0.0 || b.length_squared() == 0.0 {
                    return None;
                }
                let mut angle = a.perp_dot(b).atan2(a.dot(b));
                if uniform {
                    let step = ROTATE_STEP_DEG.to_radians();
                    angle = (angle / step).round() * step;
                }
                affine_map::about(c, DMat2::from_angle(angle))
            }
        };
        affine_map::check_map(&map).ok().map(|_| map)
    }

    /// Draws the box (a thin outline), its scale handles (squares) and its rotate handle (a
    /// circle on a stem) with the painter, in `color`.
    pub fn paint(&self, painter: &egui::Painter, xf: &ViewXf, color: egui::Color32) {
        let r = egui::Rect::from_two_pos(xf.pos_on_screen(self.lo), xf.pos_on_screen(self.hi));
        let stroke = egui::Stroke::new(1.0, color);
        painter.rect_stroke(r, 0.0, stroke, egui::StrokeKind::Middle);
        let fill = color.gamma_multiply(0.35);
        for (g, p) in self.handles(xf) {
            match g {
                Grip::Rotate => {
                    painter.line_segment([egui::pos2(p.x, r.min.y), p], stroke);
                    painter.circle(p, HANDLE_HALF + 1.0, fill, stroke);
                }
                _ => {
                    let h = egui::Rect::from_center_size(p, egui::Vec2::splat(2.0 * HANDLE_HALF));
                    painter.rect(h, 0.0, fill, stroke, egui::StrokeKind::Middle);
                }
            }
        }
    }
}

/// The cursor over a grip.
pub fn cursor(g: Grip) -> egui::CursorIcon {
    match g {
        Grip::Move => egui::CursorIcon::Move,
        Grip::Rotate => egui::CursorIcon::Alias,
        Grip::Scale { ix: 0, .. } => egui::CursorIcon::ResizeVertical,
        Grip::Scale { iy: 0, .. } => egui::CursorIcon::ResizeHorizontal,
        Grip::Scale { ix, iy } if ix == iy => egui::CursorIcon::ResizeNeSw,
        Grip::Scale { .. } => egui::CursorIcon::ResizeNwSe,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bx() -> SelBox {
        SelBox {
            lo: DVec2::new(1.0, 2.0),
            hi: DVec2::new(5.0, 4.0),
        }
    }

    #[test]
    fn a_corner_drag_keeps_the_opposite_corner_and_moves_the_grabbed_one_with_the_pointer() {
        let b = bx();
        let d = DVec2::new(2.0, -0.5);
        let m = b
            .map(Grip::Scale { ix: 1, iy: 1 }, b.hi, b.hi + d, false)
            .expect("map");
        assert_eq!(m.transform_point2(b.lo), b.lo);
        assert!((m.transform_point2(b.hi) - (b.hi + d)).length() < 1e-12);
        // An edge handle scales one axis only.
        let e = b
            .map(
                Grip::Scale { ix: -1, iy: 0 },
                b.at(-1, 0),
                b.at(-1, 0) + d,
                false,
            )
            .expect("map");
        let q = DVec2::new(2.0, 3.5);
        assert_eq!(e.transform_point2(q).y, q.y);
        assert_eq!(e.transform_point2(DVec2::new(5.0, 0.0)).x, 5.0);
        // Onto the fixed side: singular, no map.
        assert!(
            b.map(Grip::Scale { ix: 1, iy: 0 }, b.at(1, 0), b.at(-1, 0), false)
                .is_none()
        );
    }

    #[test]
    fn grips_sit_outside_the_box_and_ctrl_turns_a_corner_into_rotate() {
        let b = bx();
        let rect = egui::Rect::from_min_size(egui::pos2(0.0, 0.0), egui::vec2(400.0, 300.0));
        let xf = ViewXf::new(rect, crate::render::Camera::new(b.centre(), 20.0));
        let hs = b.handles(&xf);
        assert_eq!(hs.len(), 9);
        // The top right corner's handle: 8 px out along the diagonal (screen y down).
        let (g, p) = hs[2];
        assert_eq!(g, Grip::Scale { ix: 1, iy: 1 });
        let c = xf.pos_on_screen(b.hi);
        let d = p - c;
        assert!((d.length() - HANDLE_OFFSET).abs() < 1e-4 && d.x > 0.0 && d.y < 0.0);
        assert_eq!(b.grip_at(&xf, p, false), Some(Grip::Scale { ix: 1, iy: 1 }));
        assert_eq!(b.grip_at(&xf, p, true), Some(Grip::Rotate));
        // An edge handle stays a scale handle with Ctrl.
        let (ge, pe) = hs[5];
        assert_eq!(b.grip_at(&xf, pe, true), Some(ge));
        assert_eq!(
            b.grip_at(&xf, xf.pos_on_screen(b.centre()), false),
            Some(Grip::Move)
        );
        assert_eq!(b.grip_at(&xf, egui::pos2(1.0, 1.0), false), None);
    }

    #[test]
    fn uniform_scale_and_rotation_steps() {
        let b = bx();
        let m = b
            .map(
                Grip::Scale { ix: 1, iy: 1 },
                b.hi,
                b.hi + DVec2::new(4.0, 0.0),
                true,
            )
            .expect("map");
        // u = (4, 2), v = (8, 2): s = u·v / |u|² = 36 / 20.
        let s = 36.0 / 20.0;
        assert!(
            (m.matrix2 - DMat2::from_diagonal(DVec2::splat(s))).abs_diff_eq(DMat2::ZERO, 1e-15)
        );
        let c = b.centre();
        let r = b
            .map(Grip::Rotate, c + DVec2::X, c + DVec2::new(1.0, 0.3), true)
            .expect("map");
        // atan(0.3) ≈ 16.7° rounds to 15°.
        let want = 15f64.to_radians();
        assert!((r.matrix2.x_axis.y.atan2(r.matrix2.x_axis.x) - want).abs() < 1e-12);
        assert!((r.transform_point2(c) - c).length() < 1e-12);
    }
}

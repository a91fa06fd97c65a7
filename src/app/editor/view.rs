//! The view onto the document: the camera (centre and zoom, `render::Camera`) and the canvas
//! rectangle it was last laid out in.
//!
//! Two coordinate spaces, two types: document points are `glam::DVec2` (f64, y up), screen
//! points are `egui::Pos2` (f32 logical pixels, y down). [`ViewXf`] is the only place that maps
//! between them, and it does so through `Camera::pos_on_screen` / `Camera::pos_in_doc` (the
//! same formula the GPU's camera uniform uses), so the editor and the renderer cannot disagree.

use glam::DVec2;

use crate::render::{Camera, Region};

/// The smallest zoom (logical px per document unit).
pub const MIN_ZOOM: f64 = 1e-6;
/// The largest zoom (logical px per document unit), where f64 coordinates allow it
/// ([`View::max_zoom_at`]).
pub const MAX_ZOOM: f64 = 1e12;

/// Screen ↔ document for one canvas rectangle and camera (egui points; y up in the document).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewXf {
    /// The canvas rectangle.
    pub rect: egui::Rect,
    /// The camera (pixel ratio 1: logical pixels).
    pub camera: Camera,
}

impl ViewXf {
    /// The transform of `camera` (its pixel ratio is ignored: egui works in logical pixels)
    /// over `rect`.
    pub fn new(rect: egui::Rect, camera: Camera) -> Self {
        ViewXf {
            rect,
            camera: Camera::new(camera.centre, camera.zoom),
        }
    }

    /// Logical pixels per document unit.
    pub fn zoom(&self) -> f64 {
        self.camera.zoom
    }

    /// The document point at the rectangle's centre.
    pub fn centre(&self) -> DVec2 {
        self.camera.centre
    }

    fn size(&self) -> DVec2 {
        DVec2::new(f64::from(self.rect.width()), f64::from(self.rect.height()))
    }

    fn origin(&self) -> DVec2 {
        DVec2::new(f64::from(self.rect.min.x), f64::from(self.rect.min.y))
    }

    /// The document point under a screen position (`screen_from_doc` inverted).
    pub fn pos_in_doc(&self, p: egui::Pos2) -> DVec2 {
        let q = DVec2::new(f64::from(p.x), f64::from(p.y)) - self.origin();
        self.camera.pos_in_doc(q, self.size())
    }

    /// The screen position of a document point in f64 (exact far outside the canvas, where the
    /// f32 of [`Self::pos_on_screen`] is not).
    pub fn pos_on_screen_f64(&self, d: DVec2) -> DVec2 {
        self.origin() + self.camera.pos_on_screen(d, self.size())
    }

    /// The screen position of a document point.
    pub fn pos_on_screen(&self, d: DVec2) -> egui::Pos2 {
        let s = self.pos_on_screen_f64(d);
        egui::pos2(s.x as f32, s.y as f32)
    }

    /// A screen distance (points) as a document length.
    pub fn doc_len(&self, screen: f32) -> f64 {
        f64::from(screen) / self.camera.zoom
    }
}

/// The camera and what the canvas was last laid out with.
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    /// Centre and zoom (logical px per unit; pixel ratio 1).
    pub camera: Camera,
    /// The transform of the last frame's canvas.
    pub last: Option<ViewXf>,
    /// The region near the view that is flattened finely and drawn, with the flattening
    /// tolerance it was made for (kept while the viewport stays inside it at that tolerance).
    pub region: Option<(Region, f64)>,
}

impl View {
    /// A view at `centre` with `zoom` (a non-finite or non-positive zoom becomes 50).
    pub fn new(centre: DVec2, zoom: f64) -> Self {
        let zoom = if zoom.is_finite() && zoom > 0.0 {
            zoom
        } else {
            50.0
        };
        View {
            camera: Camera::new(centre, zoom),
            last: None,
            region: None,
        }
    }

    /// The document point at the canvas centre.
    pub fn centre(&self) -> DVec2 {
        self.camera.centre
    }

    /// Logical pixels per document unit.
    pub fn zoom(&self) -> f64 {
        self.camera.zoom
    }

    /// The transform over `rect` with the current camera.
    pub fn xf(&self, rect: egui::Rect) -> ViewXf {
        ViewXf::new(rect, self.camera)
    }

    /// Pans by a screen displacement (points).
    pub fn pan_screen(&mut self, d: egui::Vec2) {
        self.camera.centre -= DVec2::new(f64::from(d.x), -f64::from(d.y)) / self.camera.zoom;
    }

    /// Zooms by `factor` keeping the document point under `anchor` (screen) fixed.
    pub fn zoom_at(&mut self, rect: egui::Rect, anchor: egui::Pos2, factor: f64) {
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        let xf = self.xf(rect);
        let before = xf.pos_in_doc(anchor);
        let new_zoom = (self.camera.zoom * factor).clamp(MIN_ZOOM, Self::max_zoom_at(before));
        if !(new_zoom.is_finite() && new_zoom > 0.0) {
            return;
        }
        let after = ViewXf::new(rect, Camera::new(xf.centre(), new_zoom)).pos_in_doc(anchor);
        self.camera.zoom = new_zoom;
        self.camera.centre += before - after;
    }

    /// Frames the box `[lo, hi]` in `rect` (with a 40-point margin).
    pub fn frame_box(&mut self, lo: DVec2, hi: DVec2, rect: egui::Rect) {
        let cam = Camera::fit(
            lo,
            hi,
            DVec2::new(f64::from(rect.width()), f64::from(rect.height())),
            40.0,
        );
        if cam.is_valid() {
            self.camera = Camera::new(cam.centre, cam.zoom);
            self.clamp();
        }
    }

    /// The largest zoom at `centre`: [`MAX_ZOOM`], or less where a logical pixel would be
    /// narrower than four spacings of f64 values there (deeper zoom would show nothing but
    /// rounding).
    pub fn max_zoom_at(centre: DVec2) -> f64 {
        let m = centre.x.abs().max(centre.y.abs()).max(1.0);
        // The spacing of f64 values near m: 2^(exponent − 52).
        let ulp = if m.is_finite() {
            f64::from_bits(m.to_bits() + 1) - m
        } else {
            return MIN_ZOOM;
        };
        (0.25 / ulp).clamp(MIN_ZOOM, MAX_ZOOM)
    }

    /// Keeps the view usable whatever set it (a file, a fit, a test): a finite centre and a
    /// zoom between [`MIN_ZOOM`] and [`View::max_zoom_at`] the centre.
    pub fn clamp(&mut self) {
        if !self.camera.centre.is_finite() {
            self.camera.centre = DVec2::ZERO;
        }
        let cap = Self::max_zoom_at(self.camera.centre);
        let z = self.camera.zoom;
        self.camera.zoom = if z.is_finite() && z > 0.0 {
            z.clamp(MIN_ZOOM, cap)
        } else {
            50.0f64.min(cap)
        };
    }

    /// The region near the view (the viewport with one viewport's margin on every side) that
    /// the curves are flattened finely in and the scene is cut to; kept while the viewport
    /// stays inside it and the flattening tolerance `tol` is the same.
    pub fn update_region(&mut self, rect: egui::Rect, tol: f64) -> Option<Region> {
        let size = DVec2::new(f64::from(rect.width()), f64::from(rect.height())) / self.zoom();
        let vp = Region::around(self.centre(), size);
        if !vp.is_valid() || rect.width() < 1.0 || rect.height() < 1.0 {
            self.region = None;
            return None;
        }
        match self.region {
            Some((r, t)) if t == tol && r.contains_box(vp.min, vp.max) => Some(r),
            _ => {
                let r = Region::around(self.centre(), 3.0 * size);
                self.region = Some((r, tol));
                Some(r)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn screen_and_document_round_trip_and_match_the_camera() {
        let rect = egui::Rect::from_min_size(egui::pos2(10.0, 20.0), egui::vec2(800.0, 600.0));
        let xf = ViewXf::new(rect, Camera::new(DVec2::new(3.0, -2.0), 40.0));
        // The centre of the rectangle shows the camera's centre.
        let c = xf.pos_on_screen_f64(DVec2::new(3.0, -2.0));
        assert_eq!(c, DVec2::new(410.0, 320.0));
        // One unit right and up: 40 points right and up (y down on screen).
        let d = xf.pos_on_screen_f64(DVec2::new(4.0, -1.0));
        assert_eq!(d, DVec2::new(450.0, 280.0));
        let p = egui::pos2(123.0, 456.0);
        let q = xf.pos_on_screen(xf.pos_in_doc(p));
        assert!((q - p).length() < 1e-3, "{q:?} vs {p:?}");
    }

    #[test]
    fn zoom_at_keeps_the_anchor() {
        let rect = egui::Rect::from_min_size(egui::pos2(10.0, 20.0), egui::vec2(800.0, 600.0));
        let mut v = View::new(DVec2::new(1.5, 2.5), 50.0);
        let anchor = egui::pos2(123.0, 456.0);
        let before = v.xf(rect).pos_in_doc(anchor);
        v.zoom_at(rect, anchor, 3.7);
        let after = v.xf(rect).pos_in_doc(anchor);
        assert!((before - after).length() < 1e-9, "{before} vs {after}");
        assert!((v.zoom() - 185.0).abs() < 1e-9);
    }
}

//! The view onto the document: centre, zoom and device pixel ratio, and the viewport it is drawn
//! into. Passed to the GPU as a uniform each frame, so panning and zooming never touch the vertex
//! buffers.
//!
//! Screen from document (physical pixels, origin at the viewport's top-left, y down):
//!
//! ```text
//! x_px = w/2 + (x − c_x) · s,    y_px = h/2 − (y − c_y) · s,    s = zoom · pixels_per_point
//! ```
//!
//! Deep zoom: positions and the centre are each sent as an f32 pair (hi, lo) with
//! hi + lo = the f64 value to about 48 bits, and the shader forms
//! `(p_hi − c_hi) + (p_lo − c_lo)` before scaling, so the error on screen is relative to the
//! on-screen distance from the centre (about 6·10⁻⁸ of it), not to the coordinates' magnitude.

use glam::DVec2;

/// Splits an f64 into `(hi, lo)` f32s with `hi = f32(v)`, `lo = f32(v − hi)`; non-finite or
/// out-of-f32-range values give `(0, 0)` (callers filter those out first).
#[inline]
pub fn split_f64(v: f64) -> (f32, f32) {
    let hi = v as f32;
    if !hi.is_finite() {
        return (0.0, 0.0);
    }
    let lo = (v - f64::from(hi)) as f32;
    (hi, lo)
}

/// Pan, zoom and device pixel ratio.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The document point shown at the viewport's centre.
    pub centre: DVec2,
    /// Logical pixels (egui points) per document unit.
    pub zoom: f64,
    /// Physical pixels per logical pixel.
    pub pixels_per_point: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            centre: DVec2::ZERO,
            zoom: 1.0,
            pixels_per_point: 1.0,
        }
    }
}

impl Camera {
    /// A camera at `centre` with `zoom` logical px per unit and pixel ratio 1.
    pub fn new(centre: DVec2, zoom: f64) -> Self {
        Camera {
            centre,
            zoom,
            pixels_per_point: 1.0,
        }
    }

    /// Physical pixels per document unit, `zoom · pixels_per_point`.
    pub fn scale(&self) -> f64 {
        self.zoom * f64::from(self.pixels_per_point)
    }

    /// Whether centre, zoom and pixel ratio are finite and the scales positive.
    pub fn is_valid(&self) -> bool {
        self.centre.is_finite()
            && self.zoom.is_finite()
            && self.zoom > 0.0
            && self.pixels_per_point.is_finite()
            && self.pixels_per_point > 0.0
    }

    /// Physical pixel position (viewport's top-left origin, y down) of a document point, in f64.
    pub fn pos_on_screen(&self, pos_in_doc: DVec2, viewport_px: DVec2) -> DVec2 {
        let s = self.scale();
        DVec2::new(
            0.5 * viewport_px.x + (pos_in_doc.x - self.centre.x) * s,
            0.5 * viewport_px.y - (pos_in_doc.y - self.centre.y) * s,
        )
    }

    /// The document point at a physical pixel position (inverse of [`Self::pos_on_screen`]).
    pub fn pos_in_doc(&self, pos_on_screen: DVec2, viewport_px: DVec2) -> DVec2 {
        let s = self.scale();
        DVec2::new(
            self.centre.x + (pos_on_screen.x - 0.5 * viewport_px.x) / s,
            self.centre.y - (pos_on_screen.y - 0.5 * viewport_px.y) / s,
        )
    }

    /// A camera that shows the box `[min, max]` inside a viewport of `viewport_points` logical
    /// pixels with `margin` logical pixels free on each side. Degenerate boxes (a point, a line)
    /// get a zoom from the other dimension or 1; non-finite input gives the default camera.
    pub fn fit(min: DVec2, max: DVec2, viewport_points: DVec2, margin: f64) -> Camera {
        if !(min.is_finite() && max.is_finite() && viewport_points.is_finite()) {
            return Camera::default();
        }
        let size = (max - min).abs();
        let avail = (viewport_points - DVec2::splat(2.0 * margin)).max(DVec2::splat(1.0));
        let zx = if size.x > 0.0 {
            avail.x / size.x
        } else {
            f64::INFINITY
        };
        let zy = if size.y > 0.0 {
            avail.y / size.y
        } else {
            f64::INFINITY
        };
        let mut zoom = zx.min(zy);
        if !zoom.is_finite() || zoom <= 0.0 {
            zoom = 1.0;
        }
        Camera::new(0.5 * (min + max), zoom)
    }
}

/// Where the canvas lies in the render target, in physical pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viewport {
    /// Top-left corner in the target (framebuffer) pixels.
    pub origin: [f32; 2],
    /// Width and height in physical pixels.
    pub size: [f32; 2],
}

impl Viewport {
    /// A viewport covering a whole `width × height` target.
    pub fn full(width: u32, height: u32) -> Self {
        Viewport {
            origin: [0.0, 0.0],
            size: [width as f32, height as f32],
        }
    }
}

/// The grid spacing for a zoom: the smallest of 1, 2, 5 × 10^k document units whose on-screen
/// length `spacing · scale` is at least `min_px` (physical pixels). Non-positive or non-finite
/// input gives 1.
pub fn grid_spacing(scale: f64, min_px: f64) -> f64 {
    if !(scale.is_finite() && scale > 0.0 && min_px.is_finite() && min_px > 0.0) {
        return 1.0;
    }
    let raw = min_px / scale;
    let k = raw.log10().floor();
    let base = 10f64.powf(k);
    for m in [1.0, 2.0, 5.0, 10.0] {
        let s = m * base;
        if s * scale >= min_px * (1.0 - 1e-12) {
            return s;
        }
    }
    10.0 * base
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_recovers_the_f64_to_about_48_bits() {
        for v in [
            0.0,
            1.0 / 3.0,
            1_000.123_456_789_012,
            -2000.456e3,
            1e-30,
            123_456_789.987_654_3,
        ] {
            let (hi, lo) = split_f64(v);
            let back = f64::from(hi) + f64::from(lo);
            assert!(
                (back - v).abs() <= v.abs() * 2f64.powi(-47) + 1e-300,
                "{v}: {back}"
            );
        }
        assert_eq!(split_f64(f64::NAN), (0.0, 0.0));
        assert_eq!(split_f64(1e300), (0.0, 0.0));
    }

    #[test]
    fn screen_and_document_transforms_are_inverse() {
        let cam = Camera {
            centre: DVec2::new(3.5, -2.0),
            zoom: 40.0,
            pixels_per_point: 2.0,
        };
        let vp = DVec2::new(800.0, 600.0);
        assert_eq!(cam.pos_on_screen(cam.centre, vp), DVec2::new(400.0, 300.0));
        // One unit right is 80 physical px right; one unit up is 80 px up (y down on screen).
        assert_eq!(
            cam.pos_on_screen(cam.centre + DVec2::new(1.0, 1.0), vp),
            DVec2::new(480.0, 220.0)
        );
        let p = DVec2::new(-7.25, 11.0);
        let q = cam.pos_in_doc(cam.pos_on_screen(p, vp), vp);
        assert!((q - p).length() < 1e-12);
    }

    #[test]
    fn grid_spacing_is_the_smallest_nice_step_above_the_minimum() {
        // 12 px minimum at 1 px/unit → 20 (10 is too small, 20 is the next of 1-2-5).
        assert_eq!(grid_spacing(1.0, 12.0), 20.0);
        assert_eq!(grid_spacing(1.0, 10.0), 10.0);
        assert_eq!(grid_spacing(100.0, 12.0), 0.2);
        assert!((grid_spacing(1e7, 12.0) - 2e-6).abs() < 1e-18);
        assert_eq!(grid_spacing(0.001, 12.0), 20_000.0);
        assert_eq!(grid_spacing(f64::NAN, 12.0), 1.0);
        for k in -20..20 {
            let scale = 1.37f64 * 10f64.powi(k);
            let s = grid_spacing(scale, 12.0);
            assert!(
                s * scale >= 12.0 * (1.0 - 1e-9) && s * scale < 12.0 * 2.5 + 1e-9,
                "scale {scale}: {s}"
            );
        }
    }

    #[test]
    fn fit_frames_the_box() {
        let cam = Camera::fit(
            DVec2::new(-1.0, 0.0),
            DVec2::new(3.0, 1.0),
            DVec2::new(440.0, 240.0),
            20.0,
        );
        assert_eq!(cam.centre, DVec2::new(1.0, 0.5));
        assert_eq!(cam.zoom, 100.0);
        assert_eq!(
            Camera::fit(DVec2::ONE, DVec2::ONE, DVec2::new(100.0, 100.0), 0.0).zoom,
            1.0
        );
    }
}

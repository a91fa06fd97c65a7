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
        let zx = if size.x > 0.0 { avail.x / size.x } else { f64::INFINITY };
        let zy = if size.y > 0.0 { avail.y / size.y } else { f64::INFINITY };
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

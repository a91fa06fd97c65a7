//! GPU data layouts (`#[repr(C)]`, bytemuck, sizes asserted) and the CPU side of building them
//! from a [`Scene`]: the part of an upload that does not need a device, so it can be tested and
//! benchmarked on its own.

use bytemuck::{Pod, Zeroable};
use glam::DVec2;

use super::camera::{Camera, Viewport, grid_spacing, split_f64};
use super::scene::{
    Cap, Grid, Join, Marker, MarkerShape, Polygon, Rgba, Scene, Stroke, StrokeStyle,
};
use super::triangulate::triangulate;

/// Per-frame camera uniform (group 0, binding 0).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuCamera {
    /// Camera centre, high f32 parts.
    pub centre_hi: [f32; 2],
    /// Camera centre, low f32 parts.
    pub centre_lo: [f32; 2],
    /// Viewport size, physical px.
    pub viewport_size: [f32; 2],
    /// Viewport's top-left in the target, physical px.
    pub viewport_origin: [f32; 2],
    /// Physical px per document unit.
    pub scale: f32,
    /// Physical px per logical px.
    pub pixels_per_point: f32,
    /// 1 when the target is an sRGB format (shader outputs linear values).
    pub srgb_target: u32,
    /// Padding.
    pub _pad: u32,
}
const _: () = assert!(std::mem::size_of::<GpuCamera>() == 48);

impl GpuCamera {
    /// The uniform for a camera, viewport and target kind. An invalid camera gives scale 0
    /// (the shaders then draw nothing).
    pub fn new(camera: &Camera, viewport: Viewport, srgb_target: bool) -> Self {
        let valid = camera.is_valid();
        let (cxh, cxl) = split_f64(camera.centre.x);
        let (cyh, cyl) = split_f64(camera.centre.y);
        GpuCamera {
            centre_hi: [cxh, cyh],
            centre_lo: [cxl, cyl],
            viewport_size: viewport.size,
            viewport_origin: viewport.origin,
            scale: if valid { camera.scale() as f32 } else { 0.0 },
            pixels_per_point: if valid { camera.pixels_per_point } else { 1.0 },
            srgb_target: u32::from(srgb_target),
            _pad: 0,
        }
    }
}

/// Per-frame grid uniform (group 0, binding 1).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuGrid {
    /// Minor line colour (straight alpha).
    pub minor_colour: [f32; 4],
    /// Major line colour.
    pub major_colour: [f32; 4],
    /// Axis colour.
    pub axis_colour: [f32; 4],
    /// fract(centre / minor spacing), x and y.
    pub minor_phase: [f32; 2],
    /// fract(centre / major spacing).
    pub major_phase: [f32; 2],
    /// Screen position (physical px) of the y axis (x = 0) and of the x axis (y = 0), clamped.
    pub axis_px: [f32; 2],
    /// Minor and major spacing on screen, physical px.
    pub spacing_px: [f32; 2],
    /// Line width and axis width, physical px.
    pub widths: [f32; 2],
    /// Fade of the minor lines in [0, 1].
    pub minor_alpha: f32,
    /// 1 when the grid is drawn.
    pub enabled: u32,
}
const _: () = assert!(std::mem::size_of::<GpuGrid>() == 96);

fn fract(v: f64) -> f32 {
    (v - v.floor()) as f32
}

impl GpuGrid {
    /// The grid uniform for a camera (spacing chosen by [`grid_spacing`]).
    pub fn new(grid: Option<&Grid>, camera: &Camera, viewport: Viewport) -> Self {
        let Some(g) = grid.filter(|_| camera.is_valid()) else {
            return GpuGrid::zeroed();
        };
        let ppp = f64::from(camera.pixels_per_point);
        let scale = camera.scale();
        let min_px = f64::from(g.min_spacing_px.max(1.0)) * ppp;
        let minor = grid_spacing(scale, min_px);
        let major = 10.0 * minor;
        let c = camera.centre;
        let axis = camera.pos_on_screen(
            DVec2::ZERO,
            DVec2::new(f64::from(viewport.size[0]), f64::from(viewport.size[1])),
        );
        let clamp = |v: f64| v.clamp(-1e6, 1e6) as f32;
        // Minor lines fade in from the minimum spacing to 2.5× it.
        let minor_alpha = (((minor * scale) / min_px - 1.0) / 1.5).clamp(0.0, 1.0) as f32;
        GpuGrid {
            minor_colour: g.minor.sanitized().to_array(),
            major_colour: g.major.sanitized().to_array(),
            axis_colour: g.axis.sanitized().to_array(),
            minor_phase: [fract(c.x / minor), fract(c.y / minor)],
            major_phase: [fract(c.x / major), fract(c.y / major)],
            axis_px: [clamp(axis.x), clamp(axis.y)],
            spacing_px: [(minor * scale) as f32, (major * scale) as f32],
            widths: [
                (f64::from(g.line_width.max(0.0)) * ppp) as f32,
                (f64::from(g.axis_width.max(0.0)) * ppp) as f32,
            ],
            minor_alpha,
            enabled: 1,
        }
    }
}

/// One polyline vertex (the stroke pipeline's per-instance data, bound four times at offsets of
/// one vertex so instance i sees vertices i … i+3: previous, start, end, next).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuPoint {
    /// Position, high f32 parts.
    pub hi: [f32; 2],
    /// Position, low f32 parts.
    pub lo: [f32; 2],
    /// Length along the polyline from its first vertex, document units (for dashes).
    pub dist: f32,
    /// Style slot (bits 0–7) and flags [`GpuPoint::SEPARATOR`], [`GpuPoint::GHOST`].
    pub meta: u32,
}
const _: () = assert!(std::mem::size_of::<GpuPoint>() == 24);

impl GpuPoint {
    /// Not a vertex: ends the polyline before it.
    pub const SEPARATOR: u32 = 1 << 8;
    /// A neighbour only (closed loops): no segment starts or ends here.
    pub const GHOST: u32 = 1 << 9;

    fn separator() -> Self {
        GpuPoint {
            hi: [0.0; 2],
            lo: [0.0; 2],
            dist: 0.0,
            meta: Self::SEPARATOR,
        }
    }

    fn new(p: DVec2, dist: f64, slot: u32, flags: u32) -> Self {
        let (xh, xl) = split_f64(p.x);
        let (yh, yl) = split_f64(p.y);
        GpuPoint {
            hi: [xh, yh],
            lo: [xl, yl],
            dist: dist as f32,
            meta: slot | flags,
        }
    }
}

/// A stroke style in the style table (a uniform array of [`STYLES_PER_CHUNK`]).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuStrokeStyle {
    /// Colour (straight alpha; alpha already scaled for sub-pixel widths).
    pub colour: [f32; 4],
    /// Dash entries 0–3 (logical px).
    pub dash_a: [f32; 4],
    /// Dash entries 4–7.
    pub dash_b: [f32; 4],
    /// Half width (logical px, ≥ 0.5 physical px after scaling in the shader).
    pub half_width: f32,
    /// Dash offset (logical px).
    pub dash_offset: f32,
    /// Miter limit in half widths.
    pub miter_limit: f32,
    /// Bits 0–1 join (0 round, 1 miter), 2–3 cap (0 butt, 1 round, 2 square), 4–7 dash count.
    pub flags: u32,
}
const _: () = assert!(std::mem::size_of::<GpuStrokeStyle>() == 64);

/// Styles per uniform chunk: 256 × 64 B = 16 KiB, the smallest uniform binding wgpu guarantees.
pub const STYLES_PER_CHUNK: usize = 256;

impl GpuStrokeStyle {
    /// The GPU form of a style (sanitised: NaN widths give nothing drawn, alpha 0).
    pub fn new(style: &StrokeStyle) -> Self {
        let mut colour = style.colour.sanitized();
        let width = if style.width.is_finite() {
            style.width.max(0.0)
        } else {
            0.0
        };
        if width == 0.0 {
            colour.a = 0.0;
        }
        let mut dash = [0.0f32; 8];
        let mut count = 0u32;
        if let Some(p) = style.dash.as_ref().and_then(|d| d.normalized()) {
            for (k, v) in p.iter().enumerate() {
                dash[k] = *v;
            }
            count = p.len() as u32;
        }
        let offset = style
            .dash
            .as_ref()
            .map(|d| if d.offset.is_finite() { d.offset } else { 0.0 })
            .unwrap_or(0.0);
        let join = match style.join {
            Join::Round => 0,
            Join::Miter => 1,
        };
        let cap = match style.cap {
            Cap::Butt => 0,
            Cap::Round => 1,
            Cap::Square => 2,
        };
        let miter_limit = if style.miter_limit.is_finite() {
            style.miter_limit.max(1.0)
        } else {
            4.0
        };
        GpuStrokeStyle {
            colour: colour.to_array(),
            dash_a: [dash[0], dash[1], dash[2], dash[3]],
            dash_b: [dash[4], dash[5], dash[6], dash[7]],
            half_width: 0.5 * width,
            dash_offset: offset,
            miter_limit,
            flags: join | (cap << 2) | (count << 4),
        }
    }
}

/// One marker instance.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuMarker {
    /// Position, high f32 parts.
    pub hi: [f32; 2],
    /// Position, low f32 parts.
    pub lo: [f32; 2],
    /// Size (logical px).
    pub size: f32,
    /// Rotation (radians, counter-clockwise on screen).
    pub angle: f32,
    /// Outline width (logical px).
    pub outline_width: f32,
    /// 0 circle, 1 square, 2 diamond, 3 cross, 4 arrowhead.
    pub shape: u32,
    /// Fill, packed RGBA8 (straight alpha, sRGB).
    pub fill: u32,
    /// Outline, packed RGBA8.
    pub outline: u32,
}
const _: () = assert!(std::mem::size_of::<GpuMarker>() == 40);

impl GpuMarker {
    fn new(m: &Marker, origin: DVec2) -> Option<Self> {
        if !(m.pos.is_finite() && m.size.is_finite() && m.size > 0.0) {
            return None;
        }
        let q = m.pos - origin;
        let (xh, xl) = split_f64(q.x);
        let (yh, yl) = split_f64(q.y);
        Some(GpuMarker {
            hi: [xh, yh],
            lo: [xl, yl],
            size: m.size,
            angle: if m.angle.is_finite() { m.angle } else { 0.0 },
            outline_width: if m.outline_width.is_finite() {
                m.outline_width.max(0.0)
            } else {
                0.0
            },
            shape: match m.shape {
                MarkerShape::Circle => 0,
                MarkerShape::Square => 1,
                MarkerShape::Diamond => 2,
                MarkerShape::Cross => 3,
                MarkerShape::Arrowhead => 4,
            },
            fill: m.fill.to_packed(),
            outline: m.outline.to_packed(),
        })
    }
}

/// One vertex of a filled triangle.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuFillVertex {
    /// Position, high f32 parts.
    pub hi: [f32; 2],
    /// Position, low f32 parts.
    pub lo: [f32; 2],
    /// Packed RGBA8 (straight alpha, sRGB).
    pub colour: u32,
}
const _: () = assert!(std::mem::size_of::<GpuFillVertex>() == 20);

/// A run of stroke instances drawn with one style chunk.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StrokeBatch {
    /// Index of the style chunk (its byte offset is `chunk · STYLES_PER_CHUNK · 64`).
    pub chunk: u32,
    /// First instance (= index of the "previous" vertex).
    pub first_instance: u32,
    /// Number of instances.
    pub instance_count: u32,
}

/// Everything an upload writes to the GPU, built on the CPU.
#[derive(Clone, Debug, Default)]
pub struct SceneData {
    /// Polyline vertices with separators (see [`GpuPoint`]).
    pub points: Vec<GpuPoint>,
    /// Style table, `STYLES_PER_CHUNK` per chunk (the last chunk padded).
    pub styles: Vec<GpuStrokeStyle>,
    /// Draw ranges.
    pub batches: Vec<StrokeBatch>,
    /// Marker instances.
    pub markers: Vec<GpuMarker>,
    /// Fill triangles (three vertices each).
    pub fill: Vec<GpuFillVertex>,
    /// The grid, copied for the per-frame uniform.
    pub grid: Option<Grid>,
    /// The point positions are relative to ([`Scene::origin`]).
    pub origin: DVec2,
}

impl SceneData {
    /// Builds the GPU arrays of a scene: splits polylines at non-finite points, drops repeated
    /// vertices, assigns style slots (consecutive equal styles share one), triangulates polygons.
    pub fn build(scene: &Scene) -> Self {
        let origin = if scene.origin.is_finite() {
            scene.origin
        } else {
            DVec2::ZERO
        };
        let mut data = SceneData {
            grid: scene.grid.clone(),
            origin,
            ..SceneData::default()
        };
        let seg_estimate: usize = scene.strokes.iter().map(|s| s.points.len() + 4).sum();
        data.points.reserve(seg_estimate + 2);
        data.points.push(GpuPoint::separator());
        // The last style seen and whether it is visible (equal consecutive styles share a slot).
        let mut last: Option<(&StrokeStyle, bool)> = None;
        let mut slot: u32 = 0;
        let mut chunk_start_instance = 0u32;
        let mut runs: Vec<&[DVec2]> = Vec::new();
        for stroke in &scene.strokes {
            let visible = match last {
                Some((st, vis)) if *st == stroke.style => vis,
                _ => {
                    let style = GpuStrokeStyle::new(&stroke.style);
                    let vis = style.colour[3] > 0.0;
                    if vis {
                        if !data.styles.is_empty()
                            && data.styles.len().is_multiple_of(STYLES_PER_CHUNK)
                        {
                            // Close the batch of the full chunk: its instances end at the
                            // current point.
                            let end = (data.points.len() as u32).saturating_sub(1);
                            data.batches.push(StrokeBatch {
                                chunk: (data.styles.len() / STYLES_PER_CHUNK - 1) as u32,
                                first_instance: chunk_start_instance,
                                instance_count: end.saturating_sub(chunk_start_instance),
                            });
                            chunk_start_instance = end;
                        }
                        slot = (data.styles.len() % STYLES_PER_CHUNK) as u32;
                        data.styles.push(style);
                    }
                    last = Some((&stroke.style, vis));
                    vis
                }
            };
            if !visible {
                continue;
            }
            runs.clear();
            finite_runs(&stroke.points, &mut runs);
            let closed = stroke.closed && runs.len() == 1;
            for run in &runs {
                if closed {
                    push_closed_run(&mut data.points, run, stroke, slot, origin);
                } else {
                    push_open_run(&mut data.points, run, stroke, slot, origin);
                }
            }
        }
        data.points.push(GpuPoint::separator());
        data.points.push(GpuPoint::separator());
        if !data.styles.is_empty() {
            let n_inst = (data.points.len() as u32).saturating_sub(3);
            data.batches.push(StrokeBatch {
                chunk: ((data.styles.len() - 1) / STYLES_PER_CHUNK) as u32,
                first_instance: chunk_start_instance,
                instance_count: n_inst.saturating_sub(chunk_start_instance),
            });
            let padded = data.styles.len().div_ceil(STYLES_PER_CHUNK) * STYLES_PER_CHUNK;
            data.styles.resize(padded, GpuStrokeStyle::zeroed());
        }
        data.markers = scene
            .markers
            .iter()
            .filter_map(|m| GpuMarker::new(m, origin))
            .collect();
        for poly in &scene.polygons {
            push_polygon(&mut data.fill, poly, origin);
        }
        data
    }

    /// Number of drawn stroke instances (segments plus the few separators between polylines).
    pub fn instance_count(&self) -> u32 {
        self.batches.iter().map(|b| b.instance_count).sum()
    }

    /// Byte sizes of the four GPU arrays (points, styles, markers, fill).
    pub fn byte_sizes(&self) -> [u64; 4] {
        fn bytes<T>(v: &[T]) -> u64 {
            (v.len() as u64).saturating_mul(std::mem::size_of::<T>() as u64)
        }
        [
            bytes(&self.points),
            bytes(&self.styles),
            bytes(&self.markers),
            bytes(&self.fill),
        ]
    }

    /// Whether every array fits in a buffer of `max_buffer_size` bytes (`device.limits()`).
    pub fn fits(&self, max_buffer_size: u64) -> bool {
        self.byte_sizes().iter().all(|&b| b <= max_buffer_size)
    }

    /// Cuts the arrays so that each fits in `max_buffer_size` bytes: the stroke points past the
    /// limit (the strokes drawn last lose their ends; the batches are shortened to match), the
    /// style chunks past it (with their batches), the markers and fill triangles past it.
    /// Returns whether anything was cut.
    pub fn fit_limits(&mut self, max_buffer_size: u64) -> bool {
        let cap =
            |size: usize| usize::try_from(max_buffer_size / size as u64).unwrap_or(usize::MAX);
        let mut cut = false;
        let pmax = cap(std::mem::size_of::<GpuPoint>());
        if self.points.len() > pmax {
            self.points.truncate(pmax.saturating_sub(2));
            self.points.push(GpuPoint::separator());
            self.points.push(GpuPoint::separator());
            let n_inst = (self.points.len() as u32).saturating_sub(3);
            for b in &mut self.batches {
                b.instance_count = b
                    .instance_count
                    .min(n_inst.saturating_sub(b.first_instance));
            }
            cut = true;
        }
        let smax = cap(std::mem::size_of::<GpuStrokeStyle>()) / STYLES_PER_CHUNK * STYLES_PER_CHUNK;
        if self.styles.len() > smax {
            self.styles.truncate(smax);
            self.batches
                .retain(|b| (b.chunk as usize + 1) * STYLES_PER_CHUNK <= smax);
            cut = true;
        }
        self.batches.retain(|b| b.instance_count > 0);
        let mmax = cap(std::mem::size_of::<GpuMarker>());
        if self.markers.len() > mmax {
            self.markers.truncate(mmax);
            cut = true;
        }
        let fmax = cap(std::mem::size_of::<GpuFillVertex>()) / 3 * 3;
        if self.fill.len() > fmax {
            self.fill.truncate(fmax);
            cut = true;
        }
        cut
    }
}

/// Maximal runs of finite points.
fn finite_runs<'a>(pts: &'a [DVec2], out: &mut Vec<&'a [DVec2]>) {
    let mut start = 0;
    for (i, p) in pts.iter().enumerate() {
        if !p.is_finite() {
            if i > start {
                out.push(&pts[start..i]);
            }
            start = i + 1;
        }
    }
    if start < pts.len() {
        out.push(&pts[start..]);
    }
}

/// An open run: vertices (exact repeats dropped) and a separator; a single point becomes a
/// zero-length segment (a dot for round and square caps, nothing for butt caps).
fn push_open_run(
    out: &mut Vec<GpuPoint>,
    run: &[DVec2],
    stroke: &Stroke,
    slot: u32,
    origin: DVec2,
) {
    let start = out.len();
    let mut dist = 0.0;
    let mut prev: Option<DVec2> = None;
    for &p in run {
        if let Some(q) = prev {
            if q == p {
                continue;
            }
            dist += (p - q).length();
        }
        out.push(GpuPoint::new(p - origin, dist, slot, 0));
        prev = Some(p);
    }
    match out.len() - start {
        0 => return,
        1 => {
            if stroke.style.cap == Cap::Butt {
                out.truncate(start);
                return;
            }
            let p = out[start];
            out.push(p);
        }
        _ => {}
    }
    out.push(GpuPoint::separator());
}

/// A closed run: ghost(last), p0 … p(n−1), p0, ghost(p1), separator — the closing segment
/// p(n−1)→p0 has both neighbours, and so does p0→p1. Fewer than three distinct points: drawn
/// as an open run.
fn push_closed_run(
    out: &mut Vec<GpuPoint>,
    run: &[DVec2],
    stroke: &Stroke,
    slot: u32,
    origin: DVec2,
) {
    let mut pts: Vec<DVec2> = Vec::with_capacity(run.len());
    for &p in run {
        if pts.last() != Some(&p) {
            pts.push(p);
        }
    }
    if pts.len() > 2 && pts.first() == pts.last() {
        pts.pop();
    }
    if pts.len() < 3 {
        push_open_run(out, &pts, stroke, slot, origin);
        return;
    }
    for p in &mut pts {
        *p -= origin;
    }
    let n = pts.len();
    let last = pts[n - 1];
    let closing = (pts[0] - last).length();
    out.push(GpuPoint::new(last, -closing, slot, GpuPoint::GHOST));
    let mut dist = 0.0;
    let mut prev = pts[0];
    for &p in &pts {
        dist += (p - prev).length();
        out.push(GpuPoint::new(p, dist, slot, 0));
        prev = p;
    }
    dist += closing;
    out.push(GpuPoint::new(pts[0], dist, slot, 0));
    dist += (pts[1] - pts[0]).length();
    out.push(GpuPoint::new(pts[1], dist, slot, GpuPoint::GHOST));
    out.push(GpuPoint::separator());
}

fn push_polygon(out: &mut Vec<GpuFillVertex>, poly: &Polygon, origin: DVec2) {
    let fill: Rgba = poly.fill.sanitized();
    if fill.a <= 0.0 {
        return;
    }
    let pts: Vec<DVec2> = poly
        .points
        .iter()
        .copied()
        .filter(|p| p.is_finite())
        .collect();
    let colour = fill.to_packed();
    for tri in triangulate(&pts) {
        for &i in &tri {
            let p = pts[i] - origin;
            let (xh, xl) = split_f64(p.x);
            let (yh, yl) = split_f64(p.y);
            out.push(GpuFillVertex {
                hi: [xh, yh],
                lo: [xl, yl],
                colour,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::scene::Rgba;

    fn style(w: f32) -> StrokeStyle {
        StrokeStyle::solid(w, Rgba::BLACK)
    }

    fn real_segments(d: &SceneData) -> usize {
        // Instance i draws points[i+1] → points[i+2] unless either is a separator or ghost.
        let skip = GpuPoint::SEPARATOR | GpuPoint::GHOST;
        (0..d.points.len().saturating_sub(3))
            .filter(|&i| (d.points[i + 1].meta | d.points[i + 2].meta) & skip == 0)
            .count()
    }

    #[test]
    fn polylines_split_at_non_finite_points_and_loops_close() {
        let mut s = Scene::new();
        s.polyline(
            vec![
                DVec2::ZERO,
                DVec2::X,
                DVec2::new(f64::NAN, 0.0),
                DVec2::Y,
                DVec2::ONE,
                DVec2::ONE,
            ],
            style(2.0),
        );
        s.closed_loop(
            vec![DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y],
            style(2.0),
        );
        let d = SceneData::build(&s);
        // 1 + 1 (the repeated point dropped) + 4 (closed square) segments.
        assert_eq!(real_segments(&d), 6);
        assert_eq!(d.styles.len(), STYLES_PER_CHUNK);
        assert_eq!(d.batches.len(), 1);
        assert_eq!(d.batches[0].instance_count as usize, d.points.len() - 3);
        assert!(
            d.points
                .iter()
                .all(|p| p.hi[0].is_finite() && p.dist.is_finite())
        );
        // The scene's count splits at the NaN too (it keeps the repeated point): 1 + 2 + 4.
        assert_eq!(s.segment_count(), 7);
    }

    #[test]
    fn more_than_256_styles_make_several_batches_covering_every_segment() {
        let mut s = Scene::new();
        for k in 0..600 {
            let y = k as f64;
            s.polyline(
                vec![DVec2::new(0.0, y), DVec2::new(1.0, y), DVec2::new(2.0, y)],
                style(1.0 + k as f32 * 0.01),
            );
        }
        let d = SceneData::build(&s);
        assert_eq!(d.batches.len(), 3);
        assert_eq!(d.styles.len(), 3 * STYLES_PER_CHUNK);
        // Batches tile the instance range without gaps or overlap.
        let mut next = 0;
        for b in &d.batches {
            assert_eq!(b.first_instance, next);
            next += b.instance_count;
        }
        assert_eq!(next as usize, d.points.len() - 3);
        // Every drawn segment's style slot is that of its stroke within its chunk.
        for b in &d.batches {
            for i in b.first_instance..b.first_instance + b.instance_count {
                let p0 = d.points[i as usize + 1];
                if p0.meta & (GpuPoint::SEPARATOR | GpuPoint::GHOST) != 0 {
                    continue;
                }
                let slot = (p0.meta & 255) as usize;
                let k = p0.hi[1] as usize; // y = stroke index
                assert_eq!(b.chunk as usize * STYLES_PER_CHUNK + slot, k);
                let st = d.styles[b.chunk as usize * STYLES_PER_CHUNK + slot];
                assert!((st.half_width - 0.5 * (1.0 + k as f32 * 0.01)).abs() < 1e-6);
            }
        }
        assert_eq!(real_segments(&d), 1200);
    }

    #[test]
    fn equal_consecutive_styles_share_a_slot_and_invisible_strokes_are_dropped() {
        let mut s = Scene::new();
        for _ in 0..1000 {
            s.polyline(vec![DVec2::ZERO, DVec2::X], style(2.0));
        }
        s.polyline(
            vec![DVec2::ZERO, DVec2::X],
            StrokeStyle::solid(2.0, Rgba::BLACK.with_alpha(0.0)),
        );
        s.polyline(vec![DVec2::ZERO, DVec2::X], style(f32::NAN));
        let d = SceneData::build(&s);
        assert_eq!(d.styles.len(), STYLES_PER_CHUNK);
        assert_eq!(real_segments(&d), 1000);
    }

    #[test]
    fn dash_lengths_accumulate_in_document_units() {
        let mut s = Scene::new();
        s.polyline(
            vec![DVec2::ZERO, DVec2::new(3.0, 4.0), DVec2::new(3.0, 10.0)],
            style(1.0),
        );
        let d = SceneData::build(&s);
        let dists: Vec<f32> = d
            .points
            .iter()
            .filter(|p| p.meta & GpuPoint::SEPARATOR == 0)
            .map(|p| p.dist)
            .collect();
        assert_eq!(dists, vec![0.0, 5.0, 11.0]);
    }
}

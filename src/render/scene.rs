//! The plain data the app hands the renderer: strokes, markers, filled polygons and a grid, in
//! document coordinates (f64). Styles (widths, dash lengths, marker sizes) are in logical screen
//! pixels (egui points); the renderer multiplies them by the device pixel ratio.
//!
//! # Colour convention
//!
//! [`Rgba`] holds sRGB-encoded components with *straight* (unassociated) alpha, all in [0, 1] —
//! what a user writes as "red at 30 %". The renderer premultiplies and blends with
//! `src·1 + dst·(1 − α_src)` (premultiplied "over"). On the non-sRGB targets egui uses
//! (`Rgba8Unorm`, `Bgra8Unorm`) the blend happens on the sRGB-encoded values, exactly like egui's own
//! painter: a pixel of colour `c` and alpha `α` over a background `b` becomes `c·α + b·(1 − α)`
//! in encoded values. On an sRGB target the shader outputs linear values (decoded before
//! premultiplying), so opaque colours come out the same and blends happen in linear light.

use glam::DVec2;

/// A colour: sRGB-encoded r, g, b and straight alpha, each in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rgba {
    /// Red (sRGB-encoded).
    pub r: f32,
    /// Green (sRGB-encoded).
    pub g: f32,
    /// Blue (sRGB-encoded).
    pub b: f32,
    /// Straight alpha (opacity).
    pub a: f32,
}

impl Rgba {
    /// Opaque black.
    pub const BLACK: Rgba = Rgba::new(0.0, 0.0, 0.0, 1.0);
    /// Opaque white.
    pub const WHITE: Rgba = Rgba::new(1.0, 1.0, 1.0, 1.0);
    /// Fully transparent.
    pub const TRANSPARENT: Rgba = Rgba::new(0.0, 0.0, 0.0, 0.0);

    /// From components in [0, 1] (sRGB-encoded colour, straight alpha).
    pub const fn new(r: f32, g: f32, b: f32, a: f32) -> Self {
        Rgba { r, g, b, a }
    }

    /// From 8-bit sRGB components and an 8-bit straight alpha.
    pub fn from_rgba8(r: u8, g: u8, b: u8, a: u8) -> Self {
        Rgba::new(
            f32::from(r) / 255.0,
            f32::from(g) / 255.0,
            f32::from(b) / 255.0,
            f32::from(a) / 255.0,
        )
    }

    /// The same colour with alpha `a`.
    pub fn with_alpha(self, a: f32) -> Self {
        Rgba { a, ..self }
    }

    /// Components clamped to [0, 1]; NaN becomes 0 (a NaN colour never reaches the GPU).
    pub fn sanitized(self) -> Self {
        let f = |v: f32| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
        Rgba::new(f(self.r), f(self.g), f(self.b), f(self.a))
    }

    /// As `[r, g, b, a]`.
    pub fn to_array(self) -> [f32; 4] {
        [self.r, self.g, self.b, self.a]
    }

    /// Packed as `r | g << 8 | b << 16 | a << 24` (8 bits each, rounded), after [`Self::sanitized`].
    pub fn to_packed(self) -> u32 {
        let c = self.sanitized();
        let q = |v: f32| (v * 255.0).round() as u32;
        q(c.r) | (q(c.g) << 8) | (q(c.b) << 16) | (q(c.a) << 24)
    }
}

/// How two segments of a stroke meet.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Join {
    /// A circular arc of the stroke's half width around the vertex.
    #[default]
    Round,
    /// The outer edges extended to their intersection while the miter length is at most
    /// `miter_limit` half widths (SVG's rule), a bevel beyond.
    Miter,
}

/// How an open stroke ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Cap {
    /// Flat, exactly at the end point.
    Butt,
    /// A half disc of the half width.
    #[default]
    Round,
    /// Flat, extended by the half width.
    Square,
}

/// A dash pattern: alternating on/off lengths in logical pixels, starting with "on".
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Dash {
    /// On, off, on, off … lengths (px); at most [`Dash::MAX_ENTRIES`] are used. An odd count is
    /// repeated once (SVG's rule) so that on and off alternate.
    pub pattern: Vec<f32>,
    /// Shift of the pattern along the stroke (px).
    pub offset: f32,
}

impl Dash {
    /// Most entries the GPU style holds.
    pub const MAX_ENTRIES: usize = 8;

    /// A simple `on`/`off` dash.
    pub fn new(on: f32, off: f32) -> Self {
        Dash {
            pattern: vec![on, off],
            offset: 0.0,
        }
    }

    /// The entries the renderer uses: finite, non-negative, an even count at most
    /// [`Self::MAX_ENTRIES`]; `None` when that leaves no pattern or a zero period (solid).
    pub fn normalized(&self) -> Option<Vec<f32>> {
        let mut p: Vec<f32> = self
            .pattern
            .iter()
            .map(|&v| if v.is_finite() { v.max(0.0) } else { 0.0 })
            .collect();
        if p.len() % 2 == 1 {
            let again = p.clone();
            p.extend(again);
        }
        p.truncate(Self::MAX_ENTRIES);
        let period: f32 = p.iter().sum();
        if p.is_empty() || period.is_nan() || period <= 1e-3 {
            return None;
        }
        // All "off" zero: solid.
        if p.iter().skip(1).step_by(2).all(|&v| v == 0.0) {
            return None;
        }
        Some(p)
    }
}

/// The look of a stroke.
#[derive(Clone, Debug, PartialEq)]
pub struct StrokeStyle {
    /// Full width in logical pixels (constant on screen at any zoom). Widths below one physical
    /// pixel are drawn one pixel wide with proportionally less alpha.
    pub width: f32,
    /// Colour (sRGB, straight alpha).
    pub colour: Rgba,
    /// Dashes; `None` for a solid stroke.
    pub dash: Option<Dash>,
    /// Joins between segments.
    pub join: Join,
    /// Caps of open strokes.
    pub cap: Cap,
    /// Miter limit in half widths (SVG's `stroke-miterlimit`, default 4).
    pub miter_limit: f32,
}

impl StrokeStyle {
    /// A solid stroke with round joins and caps.
    pub fn solid(width: f32, colour: Rgba) -> Self {
        StrokeStyle {
            width,
            colour,
            dash: None,
            join: Join::Round,
            cap: Cap::Round,
            miter_limit: 4.0,
        }
    }

    /// The same style, dashed.
    pub fn dashed(mut self, dash: Dash) -> Self {
        self.dash = Some(dash);
        self
    }

    /// The same style with these joins and caps.
    pub fn with_join_cap(mut self, join: Join, cap: Cap) -> Self {
        self.join = join;
        self.cap = cap;
        self
    }
}

/// A polyline (or closed loop) in document coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Stroke {
    /// The vertices. Non-finite vertices are skipped: the polyline is split there.
    pub points: Vec<DVec2>,
    /// Whether the last vertex joins back to the first.
    pub closed: bool,
    /// Width, colour, dashes, joins and caps.
    pub style: StrokeStyle,
}

/// Marker shapes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MarkerShape {
    /// A disc of diameter `size`.
    Circle,
    /// An axis-aligned square of side `size` (rotated by `angle`).
    Square,
    /// A square standing on a corner, corner to corner `size`.
    Diamond,
    /// A plus sign `size` across with bars `size / 4` thick (an × when rotated by 45°).
    Cross,
    /// A triangle with its tip at the position pointing along `angle`, `size` long and
    /// `0.8 size` wide at its base.
    Arrowhead,
}

/// A marker: a small shape of constant screen size at a document position.
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// Where (document coordinates). Non-finite positions are skipped.
    pub pos: DVec2,
    /// The shape.
    pub shape: MarkerShape,
    /// Size in logical pixels (see [`MarkerShape`]).
    pub size: f32,
    /// Rotation on screen, radians, counter-clockwise (0 = arrowheads point to +x).
    pub angle: f32,
    /// Fill colour.
    pub fill: Rgba,
    /// Outline colour (drawn centred on the shape's edge, over the fill).
    pub outline: Rgba,
    /// Outline width in logical pixels (0 = none).
    pub outline_width: f32,
}

impl Marker {
    /// A marker with a fill, a one-pixel black outline and no rotation.
    pub fn new(pos: DVec2, shape: MarkerShape, size: f32, fill: Rgba) -> Self {
        Marker {
            pos,
            shape,
            size,
            angle: 0.0,
            fill,
            outline: Rgba::BLACK,
            outline_width: 1.0,
        }
    }
}

/// A filled polygon (simple; translucent areas such as a curvature comb's hull). Triangulated by
/// ear clipping in f64; vertices that are non-finite are dropped. Self-intersecting input still
/// draws (an ear-clipping fallback) but may show overlaps. Edges are not anti-aliased.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    /// The boundary, either orientation, not repeating the first vertex.
    pub points: Vec<DVec2>,
    /// Fill colour.
    pub fill: Rgba,
}

/// The background grid with axes. Minor spacing is the smallest of 1, 2, 5 × 10^k document
/// units that is at least `min_spacing_px` on screen; major lines every 10 minor ones; the axes
/// x = 0 and y = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Smallest minor spacing on screen, logical px.
    pub min_spacing_px: f32,
    /// Minor line colour (its alpha fades in as the spacing grows).
    pub minor: Rgba,
    /// Major line colour.
    pub major: Rgba,
    /// Axis colour.
    pub axis: Rgba,
    /// Grid line width, logical px.
    pub line_width: f32,
    /// Axis width, logical px.
    pub axis_width: f32,
}

impl Default for Grid {
    fn default() -> Self {
        Grid {
            min_spacing_px: 12.0,
            minor: Rgba::new(0.5, 0.5, 0.5, 0.18),
            major: Rgba::new(0.5, 0.5, 0.5, 0.4),
            axis: Rgba::new(0.35, 0.35, 0.35, 0.9),
            line_width: 1.0,
            axis_width: 1.5,
        }
    }
}

/// Everything the canvas shows. Drawn in a fixed layer order: grid, polygons, strokes, markers;
/// within a layer in the order given.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Scene {
    /// Background grid (none when `None`).
    pub grid: Option<Grid>,
    /// Filled areas.
    pub polygons: Vec<Polygon>,
    /// Polylines.
    pub strokes: Vec<Stroke>,
    /// Markers.
    pub markers: Vec<Marker>,
    /// Positions reach the GPU relative to this point (f64 subtraction first, then f32): put it
    /// near the view for exact deep zoom ([`Scene::clip_to`] does). Drawing does not depend on
    /// it otherwise.
    pub origin: DVec2,
}

impl Scene {
    /// An empty scene.
    pub fn new() -> Self {
        Scene::default()
    }

    /// Adds an open polyline.
    pub fn polyline(&mut self, points: Vec<DVec2>, style: StrokeStyle) -> &mut Self {
        self.strokes.push(Stroke {
            points,
            closed: false,
            style,
        });
        self
    }

    /// Adds a closed loop.
    pub fn closed_loop(&mut self, points: Vec<DVec2>, style: StrokeStyle) -> &mut Self {
        self.strokes.push(Stroke {
            points,
            closed: true,
            style,
        });
        self
    }

    /// Adds a marker.
    pub fn marker(&mut self, marker: Marker) -> &mut Self {
        self.markers.push(marker);
        self
    }

    /// Adds a filled polygon.
    pub fn polygon(&mut self, points: Vec<DVec2>, fill: Rgba) -> &mut Self {
        self.polygons.push(Polygon { points, fill });
        self
    }

    /// Number of stroke segments: each maximal run of finite points of an open stroke gives
    /// (points − 1); a closed stroke without non-finite points gives one per point (before
    /// repeated points are dropped).
    pub fn segment_count(&self) -> usize {
        self.strokes
            .iter()
            .map(|s| {
                let runs: Vec<usize> = s
                    .points
                    .split(|p| !p.is_finite())
                    .map(<[DVec2]>::len)
                    .filter(|&n| n > 0)
                    .collect();
                if s.closed && runs.len() == 1 && runs[0] > 2 {
                    runs[0]
                } else {
                    runs.iter().map(|n| n - 1).sum()
                }
            })
            .sum()
    }

    /// Axis-aligned bounds `(min, max)` of all finite stroke, polygon and marker points; `None`
    /// when there are none.
    pub fn bounds(&self) -> Option<(DVec2, DVec2)> {
        let pts = self
            .strokes
            .iter()
            .flat_map(|s| s.points.iter())
            .chain(self.polygons.iter().flat_map(|p| p.points.iter()))
            .chain(self.markers.iter().map(|m| &m.pos))
            .filter(|p| p.is_finite());
        let mut out: Option<(DVec2, DVec2)> = None;
        for &p in pts {
            out = Some(match out {
                None => (p, p),
                Some((lo, hi)) => (lo.min(p), hi.max(p)),
            });
        }
        out
    }
}

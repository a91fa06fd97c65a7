//! Fonts: glyph outlines from OpenType/TrueType files (`skrifa`: CFF and glyf outlines, the
//! default instance of a variable font) and from UFO sources (`norad`), in font units with y
//! up; and ([`convert`]) the conversion of whole fonts to TrueType quadratics written as UFO.
//!
//! A glyph's contours become [`Contour`]s of line, quadratic and cubic segments exactly as the
//! font stores them (TrueType's implied on-curve points are the midpoints of their neighbouring
//! off-curve points; a UFO `qcurve` the same). Errors name the file, the glyph and the contour.

pub mod convert;
pub mod ufo;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::DVec2;
use skrifa::instance::{LocationRef, Size};
use skrifa::outline::{DrawSettings, OutlinePen};
use skrifa::prelude::{FontRef, GlyphId};
use skrifa::{GlyphNames, MetadataProvider};

use crate::geom::path::Path as GeomPath;
use crate::geom::{Bezier, GeomError};

/// What can go wrong reading a font.
#[derive(Debug, thiserror::Error)]
pub enum FontError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The bytes are not an OpenType/TrueType font (or a table is broken).
    #[error("{path}: not a readable font: {reason}")]
    NotAFont {
        /// The file.
        path: PathBuf,
        /// What the parser said.
        reason: String,
    },
    /// The UFO could not be read.
    #[error("{path}: not a readable UFO: {reason}")]
    Ufo {
        /// The directory.
        path: PathBuf,
        /// What norad said.
        reason: String,
    },
    /// No glyph of that name.
    #[error("{path}: no glyph named '{name}'")]
    MissingGlyph {
        /// The font.
        path: PathBuf,
        /// The name asked for.
        name: String,
    },
    /// No glyph maps that character.
    #[error("{path}: no glyph for the character {ch:?} (U+{code:04X})")]
    MissingChar {
        /// The font.
        path: PathBuf,
        /// The character.
        ch: char,
        /// Its code point.
        code: u32,
    },
    /// A glyph's outline data is broken (a truncated or malformed table).
    #[error("{path}: glyph '{glyph}': broken outline data: {reason}")]
    Outline {
        /// The font.
        path: PathBuf,
        /// The glyph.
        glyph: String,
        /// What went wrong.
        reason: String,
    },
    /// A contour that a font cannot hold (a lone off-curve point, an off-curve point before a
    /// line, more than two off-curve points before a `curve` point).
    #[error("{path}: glyph '{glyph}', contour {contour}: {reason}")]
    Contour {
        /// The font.
        path: PathBuf,
        /// The glyph.
        glyph: String,
        /// Contour index (0 = first).
        contour: usize,
        /// What is wrong.
        reason: String,
    },
    /// Neither a font file nor a UFO.
    #[error("{path}: unsupported font format ({reason})")]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}

/// One segment of a contour, in font units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment {
    /// A straight line.
    Line([DVec2; 2]),
    /// A quadratic Bézier arc (start, control, end).
    Quad([DVec2; 3]),
    /// A cubic Bézier arc.
    Cubic([DVec2; 4]),
}

impl Segment {
    /// The control points (2, 3 or 4).
    pub fn points(&self) -> &[DVec2] {
        match self {
            Segment::Line(p) => p,
            Segment::Quad(p) => p,
            Segment::Cubic(p) => p,
        }
    }

    /// The start point.
    pub fn start(&self) -> DVec2 {
        self.points()[0]
    }

    /// The end point.
    pub fn end(&self) -> DVec2 {
        let p = self.points();
        p[p.len() - 1]
    }
}

/// A contour: segments end to end; closed contours end where they start.
#[derive(Debug, Clone, PartialEq)]
pub struct Contour {
    /// The segments.
    pub segments: Vec<Segment>,
    /// Whether the contour is closed (fonts' contours are).
    pub closed: bool,
}

impl Contour {
    /// The contour as a geometry path (font units, y up). Errors for an empty contour.
    pub fn to_path(&self) -> Result<GeomPath, GeomError> {
        let segs = self
            .segments
            .iter()
            .map(|s| Bezier::new(s.points().to_vec()))
            .collect::<Result<Vec<_>, _>>()?;
        GeomPath::from_beziers(segs, self.closed)
    }
}

/// A glyph's outline.
#[derive(Debug, Clone, PartialEq)]
pub struct Glyph {
    /// The glyph name.
    pub name: String,
    /// Unicode characters that map to it.
    pub chars: Vec<char>,
    /// Advance width in font units.
    pub advance: f64,
    /// The contours (composite glyphs flattened).
    pub contours: Vec<Contour>,
}

/// A glyph as listed by a font: name and characters.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GlyphInfo {
    /// The glyph name.
    pub name: String,
    /// Unicode characters that map to it.
    pub chars: Vec<char>,
}

/// An open font file: OpenType/TrueType (CFF or glyf; variable fonts at their default instance)
/// or a UFO directory.
#[derive(Debug)]
pub struct FontFile {
    path: PathBuf,
    kind: Kind,
    glyphs: Vec<GlyphInfo>,
    by_name: HashMap<String, usize>,
    by_char: HashMap<char, usize>,
    units_per_em: f64,
}

enum Kind {
    Sfnt { data: Vec<u8>, ids: Vec<GlyphId> },
    Ufo(Box<norad::Font>),
}

impl std::fmt::Debug for Kind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Kind::Sfnt { data, .. } => write!(f, "Sfnt({} bytes)", data.len()),
            Kind::Ufo(_) => write!(f, "Ufo"),
        }
    }
}

/// Whether a path names a font Conica reads (by extension: .otf, .ttf, .ufo).
pub fn is_font_path(path: &Path) -> bool {
    matches!(
        path.extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref(),
        Some("otf" | "ttf" | "ufo")
    )
}

/// Collects skrifa's pen calls into contours.
struct Collector {
    contours: Vec<Contour>,
    current: Vec<Segment>,
    start: DVec2,
    at: DVec2,
}

impl Collector {
    fn new() -> Self {
        Self {
            contours: Vec::new(),
            current: Vec::new(),
            start: DVec2::ZERO,
            at: DVec2::ZERO,
        }
    }
    fn finish(&mut self, closed: bool) {
        if self.current.is_empty() {
            return;
        }
        if closed && self.at != self.start {
            self.current.push(Segment::Line([self.at, self.start]));
        }
        self.contours.push(Contour {
            segments: std::mem::take(&mut self.current),
            closed,
        });
    }
}

fn p(x: f32, y: f32) -> DVec2 {
    DVec2::new(f64::from(x), f64::from(y))
}

impl OutlinePen for Collector {
    fn move_to(&mut self, x: f32, y: f32) {
        self.finish(true);
        self.start = p(x, y);
        self.at = self.start;
    }
    fn line_to(&mut self, x: f32, y: f32) {
        let q = p(x, y);
        self.current.push(Segment::Line([self.at, q]));
        self.at = q;
    }
    fn quad_to(&mut self, cx0: f32, cy0: f32, x: f32, y: f32) {
        let q = p(x, y);
        self.current.push(Segment::Quad([self.at, p(cx0, cy0), q]));
        self.at = q;
    }
    fn curve_to(&mut self, cx0: f32, cy0: f32, cx1: f32, cy1: f32, x: f32, y: f32) {
        let q = p(x, y);
        self.current
            .push(Segment::Cubic([self.at, p(cx0, cy0), p(cx1, cy1), q]));
        self.at = q;
    }
    fn close(&mut self) {
        self.finish(true);
    }
}

impl FontFile {
    /// Opens a font: a `.ufo` directory with norad, anything else as OpenType/TrueType.
    pub fn open(path: &Path) -> Result<Self, FontError> {
        let is_ufo = path.is_dir()
            || path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("ufo"));
        if is_ufo {
            Self::open_ufo(path)
        } else {
            let data = std::fs::read(path).map_err(|source| FontError::Io {
                path: path.to_path_buf(),
                source,
            })?;
            Self::from_sfnt(path, data)
        }
    }

    /// Reads OpenType/TrueType bytes (`path` names them in messages).
    pub fn from_sfnt(path: &Path, data: Vec<u8>) -> Result<Self, FontError> {
        let not_font = |reason: String| FontError::NotAFont {
            path: path.to_path_buf(),
            reason,
        };
        let font = FontRef::new(&data).map_err(|e| not_font(e.to_string()))?;
        if font.outline_glyphs().format().is_none() {
            return Err(not_font(
                "no outlines: neither a glyf nor a CFF table can be read".into(),
            ));
        }
        let units_per_em = f64::from(
            font.metrics(Size::unscaled(), LocationRef::default())
                .units_per_em,
        );
        if units_per_em.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return Err(not_font("no head table (units per em)".into()));
        }
        let mut chars: HashMap<GlyphId, Vec<char>> = HashMap::new();
        for (code, gid) in font.charmap().mappings() {
            if let Some(c) = char::from_u32(code) {
                chars.entry(gid).or_default().push(c);
            }
        }
        let names = GlyphNames::new(&font);
        let mut glyphs = Vec::new();
        let mut ids = Vec::new();
        for (gid, name) in names.iter() {
            let mut cs = chars.remove(&gid).unwrap_or_default();
            cs.sort_unstable();
            glyphs.push(GlyphInfo {
                name: name.as_str().to_string(),
                chars: cs,
            });
            ids.push(gid);
        }
        Ok(Self::indexed(
            path,
            Kind::Sfnt { data, ids },
            glyphs,
            units_per_em,
        ))
    }

    fn open_ufo(path: &Path) -> Result<Self, FontError> {
        let font = norad::Font::load(path).map_err(|e| FontError::Ufo {
            path: path.to_path_buf(),
            reason: error_chain(&e),
        })?;
        let units_per_em = font.font_info.units_per_em.map_or(1000.0, |u| u.as_f64());
        let mut glyphs: Vec<GlyphInfo> = font
            .default_layer()
            .iter()
            .map(|g| GlyphInfo {
                name: g.name().to_string(),
                chars: g.codepoints.iter().collect(),
            })
            .collect();
        glyphs.sort_by(|a, b| a.name.cmp(&b.name));
        Ok(Self::indexed(
            path,
            Kind::Ufo(Box::new(font)),
            glyphs,
            units_per_em,
        ))
    }

    fn indexed(path: &Path, kind: Kind, glyphs: Vec<GlyphInfo>, units_per_em: f64) -> Self {
        let mut by_name = HashMap::new();
        let mut by_char = HashMap::new();
        for (i, g) in glyphs.iter().enumerate() {
            by_name.entry(g.name.clone()).or_insert(i);
            for &c in &g.chars {
                by_char.entry(c).or_insert(i);
            }
        }
        Self {
            path: path.to_path_buf(),
            kind,
            glyphs,
            by_name,
            by_char,
            units_per_em,
        }
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Units per em.
    pub fn units_per_em(&self) -> f64 {
        self.units_per_em
    }

    /// Whether this is a UFO source.
    pub fn is_ufo(&self) -> bool {
        matches!(self.kind, Kind::Ufo(_))
    }

    /// The UFO itself (for UFO sources).
    pub fn ufo(&self) -> Option<&norad::Font> {
        match &self.kind {
            Kind::Ufo(f) => Some(f),
            Kind::Sfnt { .. } => None,
        }
    }

    /// The glyphs: in glyph id order for font files, by name for UFOs.
    pub fn glyphs(&self) -> &[GlyphInfo] {
        &self.glyphs
    }

    /// The glyph name that a character maps to.
    pub fn name_for_char(&self, ch: char) -> Result<&str, FontError> {
        self.by_char
            .get(&ch)
            .map(|&i| self.glyphs[i].name.as_str())
            .ok_or(FontError::MissingChar {
                path: self.path.clone(),
                ch,
                code: u32::from(ch),
            })
    }

    /// The outline of the glyph with this name.
    pub fn glyph(&self, name: &str) -> Result<Glyph, FontError> {
        let &i = self
            .by_name
            .get(name)
            .ok_or_else(|| FontError::MissingGlyph {
                path: self.path.clone(),
                name: name.to_string(),
            })?;
        let info = &self.glyphs[i];
        match &self.kind {
            Kind::Sfnt { data, ids } => {
                let broken = |reason: String| FontError::Outline {
                    path: self.path.clone(),
                    glyph: name.to_string(),
                    reason,
                };
                let font = FontRef::new(data).map_err(|e| broken(e.to_string()))?;
                let gid = ids[i];
                let outlines = font.outline_glyphs();
                let mut pen = Collector::new();
                if let Some(g) = outlines.get(gid) {
                    let settings = DrawSettings::unhinted(Size::unscaled(), LocationRef::default());
                    g.draw(settings, &mut pen)
                        .map_err(|e| broken(e.to_string()))?;
                    pen.finish(true);
                } else if font.table_data(skrifa::Tag::new(b"glyf")).is_some()
                    || font.table_data(skrifa::Tag::new(b"CFF ")).is_some()
                {
                    // An empty glyph (a space) has no outline entry: no contours.
                } else {
                    return Err(broken("no outline".into()));
                }
                let advance = font
                    .glyph_metrics(Size::unscaled(), LocationRef::default())
                    .advance_width(gid)
                    .map_or(0.0, f64::from);
                Ok(Glyph {
                    name: info.name.clone(),
                    chars: info.chars.clone(),
                    advance,
                    contours: pen.contours,
                })
            }
            Kind::Ufo(font) => {
                let g = font.default_layer().get_glyph(name).ok_or_else(|| {
                    FontError::MissingGlyph {
                        path: self.path.clone(),
                        name: name.to_string(),
                    }
                })?;
                ufo::glyph_from_ufo(&self.path, g, font.default_layer())
            }
        }
    }

    /// The glyph by name or by character (exactly one of them).
    pub fn glyph_by(&self, name: Option<&str>, ch: Option<char>) -> Result<Glyph, FontError> {
        match (name, ch) {
            (Some(n), _) => self.glyph(n),
            (None, Some(c)) => {
                let n = self.name_for_char(c)?.to_string();
                self.glyph(&n)
            }
            (None, None) => Err(FontError::MissingGlyph {
                path: self.path.clone(),
                name: String::new(),
            }),
        }
    }
}

/// An error and its causes, one line.
pub(crate) fn error_chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cur = e.source();
    while let Some(c) = cur {
        s.push_str(": ");
        s.push_str(&c.to_string());
        cur = c.source();
    }
    s
}

/// A document of glyphs side by side (font units, y up): glyph k is moved right by the advances
/// of the ones before it (plus a tenth of an em between them); each contour is one path curve,
/// named "glyph, contour i". Contours without segments are left out.
pub fn glyphs_document(
    glyphs: &[Glyph],
    units_per_em: f64,
) -> Result<crate::app::document::Document, GeomError> {
    use crate::app::document::{CurveItem, Document};
    let mut curves = Vec::new();
    let mut x = 0.0;
    for g in glyphs {
        let shift = glam::DAffine2::from_translation(DVec2::new(x, 0.0));
        for (i, c) in g.contours.iter().enumerate() {
            if c.segments.is_empty() {
                continue;
            }
            let path = c.to_path()?.transformed(&shift);
            curves.push(CurveItem {
                name: format!("{}, contour {i}", g.name),
                visible: true,
                nodes: Vec::new(),
                curve: path.into(),
            });
        }
        let (lo, hi) = glyph_x_extent(g);
        let width = if g.advance > 0.0 {
            g.advance
        } else {
            (hi - lo).max(0.0)
        };
        x += width + 0.1 * units_per_em;
    }
    Ok(Document {
        curves,
        ..Document::default()
    })
}

fn glyph_x_extent(g: &Glyph) -> (f64, f64) {
    let xs = g
        .contours
        .iter()
        .flat_map(|c| c.segments.iter())
        .flat_map(|s| s.points().iter().map(|p| p.x));
    xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    })
}

/// A glyph chooser's query: a glyph whose name contains it (case-insensitively), or that a
/// single typed character maps to, or `U+XXXX`. Returns indices into [`FontFile::glyphs`],
/// exact matches first.
pub fn search_glyphs(font: &FontFile, query: &str) -> Vec<usize> {
    let q = query.trim();
    if q.is_empty() {
        return (0..font.glyphs().len()).collect();
    }
    let lower = q.to_lowercase();
    let code = q
        .strip_prefix("U+")
        .or_else(|| q.strip_prefix("u+"))
        .and_then(|h| u32::from_str_radix(h, 16).ok())
        .and_then(char::from_u32);
    let single = {
        let mut it = q.chars();
        match (it.next(), it.next()) {
            (Some(c), None) => Some(c),
            _ => None,
        }
    };
    let mut exact = Vec::new();
    let mut partial = Vec::new();
    for (i, g) in font.glyphs().iter().enumerate() {
        let by_char = single.is_some_and(|c| g.chars.contains(&c))
            || code.is_some_and(|c| g.chars.contains(&c));
        if g.name == q || by_char {
            exact.push(i);
        } else if g.name.to_lowercase().contains(&lower) {
            partial.push(i);
        }
    }
    exact.extend(partial);
    exact
}

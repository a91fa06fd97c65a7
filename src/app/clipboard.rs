//! The clipboard's model: curves to SVG path data text (what Inkscape, a browser or a text
//! editor accepts), clipboard text back to curves (bare path data, `<path …/>` or other SVG
//! elements, or a whole SVG document, all through [`super::svg_import`]), and the paste offset.
//!
//! # Text
//!
//! Copy writes one path data string, each curve its own subpath(s) in order, through
//! [`super::svg_export::path_data`]: lines, quadratics and cubics exactly, with shortest
//! round-trip numbers (so the text parses back to the same f64s), y flipped as in SVG files
//! (a document point (x, y) is written (x, −y), the import's convention), formula curves,
//! Béziers of degree > 3 and hyperbolic arcs as cubics within [`CLIPBOARD_TOLERANCE`] of the
//! copied curves' size, elliptic arcs as `A`. Paste reads the text as SVG: text whose first
//! non-blank character is `<` is XML (a document, or elements wrapped into one), anything else
//! is path data. Every subpath becomes one curve.
//!
//! # Exact copies inside Conica
//!
//! The text loses what SVG cannot say (a formula, a B-spline, a conic path's pencil form), so
//! [`Clipboard`] keeps the copied curves themselves too: a paste whose text is still the text
//! this clipboard wrote pastes those curves, exactly; any other text is parsed.
//!
//! # Paste offset
//!
//! The n-th paste of curves copied in Conica (n = 1, 2, …) is moved by n · [`PASTE_STEP_PX`]
//! screen pixels right and down (so copies do not hide their original and a series of pastes
//! steps away from it), converted to document units with the view's zoom: n · s · (1, −1) / zoom
//! (document y is up). Text from another program is pasted where its coordinates say the first
//! time (a drawing pasted from Inkscape keeps its place) and then steps likewise. Duplicate is
//! one step, without the clipboard.

use glam::DVec2;

use super::document::CurveItem;
use super::numfmt::Precision;
use super::svg_export::{ExportError, ExportOptions, path_data};
use super::svg_import::{
    ImportOptions, PathDataError, SvgImportError, import_svg, parse_path_data,
};
use crate::geom::AnyCurve;
use crate::geom::affine_map::{apply_map, translation};

/// Approximation tolerance for the curves SVG has no exact primitive for, relative to the
/// copied curves' size (tighter than the file export's default: a clipboard is for editing).
pub const CLIPBOARD_TOLERANCE: f64 = 1e-6;

/// Screen pixels one paste step moves (right and down).
pub const PASTE_STEP_PX: f64 = 10.0;

/// Largest clipboard text read (bytes); larger text is refused, not parsed.
pub const MAX_CLIPBOARD_BYTES: usize = 64 << 20;

/// The SVG namespace and the prefixes Inkscape's copied elements use, declared on the wrapper
/// of pasted elements so that they parse as XML.
const WRAPPER_OPEN: &str = "<svg xmlns=\"http://www.w3.org/2000/svg\" \
    xmlns:xlink=\"http://www.w3.org/1999/xlink\" \
    xmlns:svg=\"http://www.w3.org/2000/svg\" \
    xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" \
    xmlns:sodipodi=\"http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd\">";

/// Why a copy or paste did nothing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ClipboardError {
    /// Copy with nothing selected.
    #[error("nothing to copy: no curves selected")]
    NothingToCopy,
    /// A curve could not be written as path data.
    #[error("cannot copy as SVG path data: {0}")]
    Export(#[from] ExportError),
    /// Empty (or blank) clipboard text.
    #[error("the clipboard is empty")]
    Empty,
    /// Clipboard text too large to read.
    #[error("the clipboard text is {} bytes, more than the {} read", .0, MAX_CLIPBOARD_BYTES)]
    TooLarge(usize),
    /// Text that is neither SVG nor path data (the path data error says where it failed).
    #[error("the clipboard text is not SVG path data or SVG: {0}")]
    NotPathData(PathDataError),
    /// XML that is not SVG, or not well-formed.
    #[error("the clipboard text is not SVG: {0}")]
    NotSvg(#[from] SvgImportError),
    /// SVG without any geometry.
    #[error("the clipboard's SVG has no curves{}", skipped_note(.0))]
    NoCurves(Vec<String>),
    /// A non-finite zoom or a moved curve that does not exist in f64.
    #[error("cannot place the pasted curves: {0}")]
    Offset(String),
}

fn skipped_note(notes: &[String]) -> String {
    if notes.is_empty() {
        String::new()
    } else {
        format!(" ({})", notes.join("; "))
    }
}

/// Curves read from clipboard text, with what the reading had to say (skipped elements, a
/// path data error after which the rest was dropped, arc conversions).
#[derive(Debug, Clone, PartialEq)]
pub struct Pasted {
    /// The curves, in order, already moved by the paste offset.
    pub items: Vec<CurveItem>,
    /// Notes for the status line (empty when everything was read).
    pub notes: Vec<String>,
    /// The document offset that was applied.
    pub offset: DVec2,
}

/// The path data text of the curves (see the module docs). Errors: no curves, a curve that
/// does not export.
pub fn copy_text(curves: &[AnyCurve]) -> Result<String, ClipboardError> {
    if curves.is_empty() {
        return Err(ClipboardError::NothingToCopy);
    }
    let opts = ExportOptions {
        precision: Precision::Shortest,
        tolerance: CLIPBOARD_TOLERANCE,
        ..ExportOptions::default()
    };
    Ok(path_data(curves, &opts)?.0)
}

/// Reads clipboard text as curves (in document coordinates, not offset): path data, SVG
/// elements or an SVG document. Path data that fails part way keeps what parsed before the
/// error (as SVG renders it) and says so in the notes; text with no curve at all is an error.
pub fn parse_text(text: &str) -> Result<(Vec<CurveItem>, Vec<String>), ClipboardError> {
    if text.len() > MAX_CLIPBOARD_BYTES {
        return Err(ClipboardError::TooLarge(text.len()));
    }
    let t = text.trim_start_matches('\u{feff}').trim();
    if t.is_empty() {
        return Err(ClipboardError::Empty);
    }
    let svg = if t.starts_with('<') {
        if is_document(t) {
            t.to_string()
        } else {
            format!("{WRAPPER_OPEN}{t}</svg>")
        }
    } else {
        // Bare path data: fail early with the parser's own error when nothing parses.
        let parsed = parse_path_data(t);
        let drawn = parsed.subpaths.iter().any(|s| !s.segments.is_empty());
        if let (false, Some(e)) = (drawn, parsed.error) {
            return Err(ClipboardError::NotPathData(e));
        }
        format!("{WRAPPER_OPEN}<path d=\"{}\"/></svg>", xml_escape(t))
    };
    let imported = import_svg(&svg, &ImportOptions::default())?;
    let notes: Vec<String> = imported
        .report
        .skipped
        .iter()
        .map(|s| format!("<{}>: {}", s.element, s.reason))
        .collect();
    if imported.document.curves.is_empty() {
        return Err(ClipboardError::NoCurves(notes));
    }
    Ok((imported.document.curves, notes))
}

/// Whether XML text is a whole document (an XML declaration, a doctype, or an `<svg` root
/// possibly after comments), not a fragment of elements.
fn is_document(t: &str) -> bool {
    let mut rest = t;
    loop {
        rest = rest.trim_start();
        if rest.starts_with("<?") || rest.starts_with("<!DOCTYPE") {
            return true;
        }
        if let Some(after) = rest.strip_prefix("<!--") {
            match after.find("-->") {
                Some(i) => rest = &after[i + 3..],
                None => return false,
            }
            continue;
        }
        return rest.starts_with("<svg") || rest.starts_with("<svg:svg");
    }
}

/// Escapes text for a double-quoted XML attribute.
fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

/// The document offset of paste step n at `zoom` pixels per document unit:
/// n · [`PASTE_STEP_PX`] · (1, −1) / zoom (right and down on screen). Errors: a zoom that is not
/// a positive finite number.
pub fn paste_offset(step: usize, zoom: f64) -> Result<DVec2, ClipboardError> {
    if !(zoom.is_finite() && zoom > 0.0) {
        return Err(ClipboardError::Offset(format!(
            "the zoom {zoom} is not a positive number"
        )));
    }
    Ok(DVec2::new(1.0, -1.0) * (step as f64 * PASTE_STEP_PX / zoom))
}

/// The items moved by `offset` (each curve through [`apply_map`], so every kind moves exactly
/// as a translation of its points).
pub fn offset_items(items: &[CurveItem], offset: DVec2) -> Result<Vec<CurveItem>, ClipboardError> {
    if offset == DVec2::ZERO {
        return Ok(items.to_vec());
    }
    let map = translation(offset);
    items
        .iter()
        .map(|it| {
            let curve = apply_map(&it.curve, &map)
                .map_err(|e| ClipboardError::Offset(format!("{}: {e}", it.name)))?;
            Ok(CurveItem {
                curve,
                ..it.clone()
            })
        })
        .collect()
}

/// Duplicate (Ctrl+D): copies of the items one paste step away.
pub fn duplicate(items: &[CurveItem], zoom: f64) -> Result<Vec<CurveItem>, ClipboardError> {
    offset_items(items, paste_offset(1, zoom)?)
}

/// The last copy (or paste of foreign text): its text, its curves and how often it was pasted.
#[derive(Debug, Clone, PartialEq)]
struct Entry {
    text: String,
    items: Vec<CurveItem>,
    /// Offset steps the next paste takes.
    next_step: usize,
}

/// The editor's side of the clipboard: what it last copied (see the module docs). The system
/// clipboard itself is the UI's; this only turns selections into text and text into curves.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Clipboard {
    last: Option<Entry>,
}

impl Clipboard {
    /// Copies the items: returns the text for the system clipboard and remembers the items
    /// for exact pastes. Errors: no items, a curve that does not export (nothing remembered).
    pub fn copy(&mut self, items: &[CurveItem]) -> Result<String, ClipboardError> {
        let curves: Vec<AnyCurve> = items.iter().map(|i| i.curve.clone()).collect();
        let text = copy_text(&curves)?;
        self.last = Some(Entry {
            text: text.clone(),
            items: items.to_vec(),
            next_step: 1,
        });
        Ok(text)
    }

    /// Pastes the system clipboard's `text` at `zoom` (pixels per document unit): the remembered
    /// curves if the text is the one [`Self::copy`] wrote, otherwise the curves the text
    /// describes; moved by the paste offset (module docs). The document is not touched: the
    /// caller adds [`Pasted::items`] as one undoable step.
    pub fn paste(&mut self, text: &str, zoom: f64) -> Result<Pasted, ClipboardError> {
        let (items, notes, step) = match &self.last {
            Some(e) if e.text == text => (e.items.clone(), Vec::new(), e.next_step),
            _ => {
                let (items, notes) = parse_text(text)?;
                self.last = Some(Entry {
                    text: text.to_string(),
                    items: items.clone(),
                    next_step: 0,
                });
                (items, notes, 0)
            }
        };
        let offset = paste_offset(step, zoom)?;
        let items = offset_items(&items, offset)?;
        if let Some(e) = self.last.as_mut() {
            e.next_step = step + 1;
        }
        Ok(Pasted {
            items,
            notes,
            offset,
        })
    }
}

#[cfg(test)]
mod tests;

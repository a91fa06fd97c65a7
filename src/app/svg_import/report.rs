//! The import report: what was skipped (element, id, reason) and general notes.

use std::fmt;

/// One thing that was not imported (or only partly).
#[derive(Debug, Clone, PartialEq)]
pub struct Skipped {
    /// Element name (`text`, `path`, `inkscape:namedview`, …).
    pub element: String,
    /// Its `id`, where it has one.
    pub id: Option<String>,
    /// Why.
    pub reason: String,
}

/// What the import did besides producing curves.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ImportReport {
    /// Elements (and parts of elements) that were not imported, with the reason.
    pub skipped: Vec<Skipped>,
    /// General notes (arc conversion, assumed units, …).
    pub notes: Vec<String>,
    /// Elliptical arcs (including circles, ellipses and rounded corners) converted to cubics.
    pub arcs_converted: usize,
    /// Cubics produced by those arcs.
    pub arc_cubics: usize,
    /// The absolute tolerance (document units) used for the arc conversion.
    pub arc_tolerance_abs: f64,
    /// The drawing size that tolerance is relative to (document units).
    pub drawing_size: f64,
    /// Root viewport in CSS pixels (width, height), where the file states or implies it.
    pub viewport_px: Option<(f64, f64)>,
    /// Root `viewBox` (x, y, width, height) in user units, where present.
    pub view_box: Option<[f64; 4]>,
}

impl ImportReport {
    pub(super) fn skip(&mut self, element: &str, id: Option<&str>, reason: impl Into<String>) {
        self.skipped.push(Skipped {
            element: element.to_string(),
            id: id.map(str::to_string),
            reason: reason.into(),
        });
    }
}

impl fmt::Display for ImportReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for n in &self.notes {
            writeln!(f, "note: {n}")?;
        }
        for s in &self.skipped {
            match &s.id {
                Some(id) => writeln!(f, "skipped <{}> id=\"{}\": {}", s.element, id, s.reason)?,
                None => writeln!(f, "skipped <{}>: {}", s.element, s.reason)?,
            }
        }
        Ok(())
    }
}

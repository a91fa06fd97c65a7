//! Typed errors: what stops the whole import, and what stops one subpath.

/// Errors that stop the whole import.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SvgImportError {
    /// Not well-formed XML.
    #[error("not well-formed XML: {0}")]
    Xml(#[from] roxmltree::Error),
    /// The root element is not `<svg>` (in the SVG namespace, or in none).
    #[error("the root element is <{0}>, not <svg>")]
    NotSvg(String),
    /// The file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The OS error.
        message: String,
    },
}

/// Why one subpath could not become document curves (the rest of the import goes on; the
/// report names the subpath and this error).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CurveError {
    /// A Bézier segment or the path of them was refused by the geometry core (non-finite
    /// coordinates after the element's transform, a disconnected path).
    #[error(transparent)]
    Geometry(#[from] crate::geom::GeomError),
    /// An exact arc's formula curve was refused (its numbers overflow the formula syntax).
    #[error("exact arc: {0}")]
    ExactArc(#[from] crate::geom::formula::FormulaError),
}

//! Errors that stop the whole import.

/// Errors that stop the whole import.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SvgImportError {
    /// Not well-formed XML.
    #[error("not well-formed XML: {0}")]
    Xml(String),
    /// The root element is not `<svg>` in the SVG namespace.
    #[error("the root element is <{0}>, not <svg> (in the SVG namespace)")]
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

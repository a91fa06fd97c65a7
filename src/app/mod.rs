//! The editor, file formats and the command line.

pub mod cli;
pub mod document;
pub mod fileio;
pub mod numfmt;
pub mod project;
pub mod svg_export;
pub mod svg_import;

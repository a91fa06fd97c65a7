//! The editor, file formats and the command line.

#[cfg(feature = "gui")]
pub mod canvas;
pub mod cli;
pub mod clipboard;
pub mod curvature_csv;
pub mod document;
#[cfg(feature = "gui")]
pub mod editor;
pub mod fileio;
pub mod font;
pub mod layers;
pub mod numfmt;
pub mod project;
pub mod svg_export;
pub mod svg_import;

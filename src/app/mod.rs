//! The editor, file formats and the command line.

#[cfg(feature = "gui")]
pub mod canvas;
pub mod cli;
pub mod document;
#[cfg(feature = "gui")]
pub mod editor;

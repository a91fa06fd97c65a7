//! The editor, file formats and the command line.

pub mod cli;
pub mod document;

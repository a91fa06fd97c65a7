//! Conica: a curve editor that shows what classical and affine differential geometry say about a
//! curve. Three layers: [`geom`] (the mathematics), `render` (the GPU canvas) and [`app`] (the
//! editor, files and the command line). See `ARCHITECTURE.md` in the design folder.

pub mod app;
pub mod geom;
#[cfg(feature = "gui")]
pub mod render;

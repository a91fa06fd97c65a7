//! The GPU canvas: wgpu pipelines that draw a [`Scene`] (strokes, markers, filled polygons, a
//! grid) seen through a [`Camera`], into an egui paint callback (the bridge is
//! `crate::app::canvas`) or an offscreen texture ([`OffscreenRenderer`]) with the same code.
//!
//! Knows nothing of egui's widgets or of the document; uses `crate::geom` only for its plain
//! value types and the [`ParamCurve`](crate::geom::ParamCurve) trait (in [`flatten`]).
//!
//! Quality: strokes are anti-aliased analytically (signed distance in the fragment shader,
//! constant width in screen pixels at any zoom), each pixel is blended once even at joints,
//! colours are premultiplied (see [`scene`] for the colour convention), and positions keep
//! sub-pixel precision at deep zoom (see [`camera`]).

pub mod camera;
pub mod clip;
pub mod flatten;
pub mod gpu;
pub mod offscreen;
pub mod renderer;
pub mod scene;
pub mod triangulate;

pub use camera::{Camera, Viewport, grid_spacing, split_f64};
pub use clip::Region;
pub use flatten::{doc_tolerance, flatten_curve, flatten_fn};
pub use gpu::SceneData;
pub use offscreen::{OffscreenRenderer, encode_png, open_device};
pub use renderer::{RenderTarget, Renderer, SHADERS, UploadReport, shader_source};
pub use scene::{
    Cap, Dash, Grid, Join, Marker, MarkerShape, Polygon, Rgba, Scene, Stroke, StrokeStyle,
};

/// Errors of the GPU canvas (never panics: no adapter, device loss and bad sizes come back here).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    /// wgpu found no adapter (no GPU driver, no software rasteriser).
    #[error("no wgpu adapter: install a GPU driver or Mesa (llvmpipe/lavapipe)")]
    NoAdapter,
    /// The adapter refused a device.
    #[error("cannot open a wgpu device: {0}")]
    Device(String),
    /// Rendering or read-back failed.
    #[error("GPU error: {0}")]
    Gpu(String),
    /// An image size of zero or above the device's limit.
    #[error("image size {width}×{height} not in 1..={max}")]
    Size {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The device's largest texture side.
        max: u32,
    },
    /// A texture format the offscreen renderer does not read back.
    #[error("unsupported texture format {0}")]
    Unsupported(String),
    /// Writing a file failed.
    #[error("cannot write image: {0}")]
    Io(String),
}

//! The mathematics: curves, Euclidean and affine invariants, Käferböck's discrete affine geometry
//! and affine arc length polylines, Ghosh–Petitjean–Vegter conic splines. f64 throughout; no UI,
//! GPU, threads or file dialogs here.

pub mod aal;
pub mod affine_map;
pub mod any;
pub mod bernstein;
pub mod bezier;
pub mod bspline;
pub mod conic;
pub mod critical;
pub mod curve;
pub mod discrete;
pub mod error;
pub mod fast_bezier;
pub mod formula;
pub mod invariants;
pub mod jet;
pub mod numeric;
pub mod path;
pub mod path_edit;
pub mod quadratic_run;
pub mod stroke;

pub use any::AnyCurve;
pub use bezier::Bezier;
pub use conic::{Conic, ConicKind};
pub use curve::{Derivs, MAX_DERIV, ParamCurve, det};
pub use error::{Degenerate, GeomError, Invalid, NoConvergence, NonFinite};
pub use fast_bezier::FastBezier;
pub mod conic_arc;
pub mod conic_path;
pub mod conic_spline;
pub mod hausdorff;

//! CSV of the curvature data of one curve: the smooth curve sampled uniformly in its parameter
//! (t, s, r, κ, k) and the affine arc length polyline's vertices (their parameter, s, r, κ, k
//! there, and κ^m_i = k_i A^(−2/3), Käferböck section 4).
//!
//! Columns: `source,index,t,s,r,kappa,k,kappa_m`. `source` is `curve` for the samples and
//! `polyline` for the vertices; s is the Euclidean and r the affine arc length from the start of
//! the domain (r counted positive on every inflection-free piece); `kappa_m` is empty for curve
//! rows and where the polyline leaves it undefined (ends, quadruples straddling an inflection).
//! Numbers are the shortest decimals that read back to the same f64; non-finite values (k at an
//! inflection) are written as empty fields.

use std::fmt::Write as _;

use crate::geom::ParamCurve;
use crate::geom::aal::AalPolyline;
use crate::geom::invariants::{
    DEFAULT_ACCURACY, affine_curvature, arc_length, euclidean_curvature, total_affine_arc_length,
};

/// The header line.
pub const HEADER: &str = "source,index,t,s,r,kappa,k,kappa_m";

fn num(out: &mut String, v: f64) {
    if v.is_finite() {
        // Rust's `Display` for f64 is the shortest round-trip decimal.
        let _ = write!(out, "{v}");
    }
}

/// The CSV text: `samples + 1` rows of the curve, then one row per polyline vertex.
pub fn curvature_csv(
    curve: &impl ParamCurve,
    samples: usize,
    polyline: Option<&AalPolyline>,
) -> String {
    let (a, b) = curve.domain();
    let n = samples.max(1);
    let mut out = String::with_capacity(64 * (n + 2));
    out.push_str(HEADER);
    out.push('\n');
    let row =
        |out: &mut String, source: &str, index: usize, t: f64, s: f64, r: f64, km: Option<f64>| {
            let _ = write!(out, "{source},{index},");
            num(out, t);
            out.push(',');
            num(out, s);
            out.push(',');
            num(out, r);
            out.push(',');
            num(out, euclidean_curvature(curve, t));
            out.push(',');
            num(out, affine_curvature(curve, t));
            out.push(',');
            if let Some(k) = km {
                num(out, k);
            }
            out.push('\n');
        };
    // Cumulative lengths between consecutive samples (each integral over a short interval).
    let (mut s, mut r, mut t_prev) = (0.0, 0.0, a);
    for i in 0..=n {
        let t = if i == n {
            b
        } else {
            a + (b - a) * i as f64 / n as f64
        };
        if i > 0 {
            s += arc_length(curve, t_prev, t, DEFAULT_ACCURACY);
            r += total_affine_arc_length(curve, t_prev, t, DEFAULT_ACCURACY);
        }
        row(&mut out, "curve", i, t, s, r, None);
        t_prev = t;
    }
    if let Some(p) = polyline {
        for (i, &t) in p.params.iter().enumerate() {
            let s = arc_length(curve, a, t, DEFAULT_ACCURACY);
            let r = total_affine_arc_length(curve, a, t, DEFAULT_ACCURACY);
            row(
                &mut out,
                "polyline",
                i,
                t,
                s,
                r,
                p.kappa_m.get(i).copied().flatten(),
            );
        }
    }
    out
}

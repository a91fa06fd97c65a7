//! Elliptical arcs: endpoint → centre parametrisation (SVG 1.1 F.6.5–F.6.6) and their cubic
//! Bézier approximation with the Goldapp error bound.

use glam::{DMat2, DVec2};

/// Most cubics for one elliptical arc (reached only for absurd tolerances).
const MAX_CUBICS_PER_ARC: usize = 1024;

/// Radial error bound of the standard cubic approximation of a unit-circle arc of angle β:
/// e(β) = (2/27)·sin⁶(β/4)/cos²(β/4) (Goldapp 1991).
pub fn cubic_arc_error(beta: f64) -> f64 {
    let q = beta.abs() / 4.0;
    2.0 / 27.0 * q.sin().powi(6) / (q.cos() * q.cos())
}

/// An SVG elliptical arc in the centre parametrisation relative to its start point:
/// p(θ) = c + M·(cos θ, sin θ), M = R(φ)·diag(rx, ry), θ from `theta1` to `theta1 + dtheta`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CenterArc {
    /// R(φ)·diag(rx, ry) with the corrected radii.
    pub m: DMat2,
    /// Start angle.
    pub theta1: f64,
    /// Signed sweep.
    pub dtheta: f64,
    /// Corrected radii (rx, ry) ≥ 0.
    pub radii: DVec2,
}

/// What an SVG arc command is, after the specification's out-of-range handling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ArcKind {
    /// Identical end points: the segment is omitted.
    Omitted,
    /// A zero radius: a straight line.
    Line,
    /// A proper arc.
    Arc(CenterArc),
}

/// Endpoint → centre conversion (SVG 1.1 implementation notes F.6.5, with F.6.6's radius
/// correction: radii too small are scaled up by √Λ, Λ = x1'²/rx² + y1'²/ry²). Written in the
/// scaled quantities ax = x1'/rx, ay = y1'/ry so that huge radii neither overflow nor cancel:
/// the minor sweep is 2·asin(√Λ), the start angle that of (ax − k·ay, ay + k·ax) with
/// k = ±√((1 − Λ)/Λ).
pub fn arc_to_center(
    p1: DVec2,
    p2: DVec2,
    radii: DVec2,
    rotation_deg: f64,
    large_arc: bool,
    sweep: bool,
) -> ArcKind {
    if p1 == p2 {
        return ArcKind::Omitted;
    }
    let mut rx = radii.x.abs();
    let mut ry = radii.y.abs();
    if rx == 0.0 || ry == 0.0 || !rx.is_finite() || !ry.is_finite() {
        return ArcKind::Line;
    }
    let phi = rotation_deg.rem_euclid(360.0).to_radians();
    let (s, c) = phi.sin_cos();
    let h = (p1 - p2) * 0.5;
    let x1 = c * h.x + s * h.y;
    let y1 = -s * h.x + c * h.y;
    let mut ax = x1 / rx;
    let mut ay = y1 / ry;
    let lambda = ax * ax + ay * ay;
    if lambda.is_nan() || lambda <= 0.0 || !lambda.is_finite() {
        return ArcKind::Line;
    }
    let mut k = 0.0;
    if lambda >= 1.0 {
        let r = lambda.sqrt();
        rx *= r;
        ry *= r;
        ax /= r;
        ay /= r;
    } else {
        k = ((1.0 - lambda) / lambda).sqrt();
        if large_arc == sweep {
            k = -k;
        }
    }
    let minor = 2.0 * lambda.min(1.0).sqrt().asin();
    let mut dtheta = if large_arc {
        2.0 * std::f64::consts::PI - minor
    } else {
        minor
    };
    if !sweep {
        dtheta = -dtheta;
    }
    let u = DVec2::new(ax - k * ay, ay + k * ax);
    let theta1 = u.y.atan2(u.x);
    let m = DMat2::from_cols(DVec2::new(c * rx, s * rx), DVec2::new(-s * ry, c * ry));
    if !rx.is_finite() || !ry.is_finite() {
        return ArcKind::Line;
    }
    ArcKind::Arc(CenterArc {
        m,
        theta1,
        dtheta,
        radii: DVec2::new(rx, ry),
    })
}

impl super::path_data::PathSeg {
    /// What the segment is as an arc from `from` ([`arc_to_center`]); `None` for the other
    /// segments.
    pub fn arc_kind(&self, from: DVec2) -> Option<ArcKind> {
        match *self {
            super::path_data::PathSeg::Arc {
                radii,
                rotation_deg,
                large_arc,
                sweep,
                to,
            } => Some(arc_to_center(
                from,
                to,
                radii,
                rotation_deg,
                large_arc,
                sweep,
            )),
            _ => None,
        }
    }
}

/// Number of cubics for an arc of sweep `dtheta` with largest radius `r` (times the transform
/// norm `scale`) so that `scale·r·e(|dtheta|/n) ≤ tol`; at least one per quarter turn.
pub fn cubics_for_arc(dtheta: f64, r: f64, scale: f64, tol: f64) -> usize {
    let a = dtheta.abs();
    // (the 1e-9 keeps a quarter turn that rounding made a hair longer at one piece)
    let mut n = ((a / std::f64::consts::FRAC_PI_2 - 1e-9).ceil() as usize).max(1);
    while n < MAX_CUBICS_PER_ARC && scale * r * cubic_arc_error(a / n as f64) > tol {
        n += 1;
    }
    n
}

/// The cubics of an arc from `p1` to `p2` (end points exact), `n` pieces. Points are computed
/// relative to `p1` with the identities cos θ − cos θ1 = −2 sin((θ+θ1)/2) sin((θ−θ1)/2),
/// sin θ − sin θ1 = 2 cos((θ+θ1)/2) sin((θ−θ1)/2), so that no huge centre is subtracted.
pub fn arc_cubics(p1: DVec2, p2: DVec2, arc: &CenterArc, n: usize) -> Vec<[DVec2; 4]> {
    let n = n.max(1);
    let beta = arc.dtheta / n as f64;
    let hk = 4.0 / 3.0 * (beta / 4.0).tan();
    let t1 = arc.theta1;
    let point = |th: f64| -> DVec2 {
        let sm = (th + t1) * 0.5;
        let sd = ((th - t1) * 0.5).sin();
        p1 + arc.m * DVec2::new(-2.0 * sm.sin() * sd, 2.0 * sm.cos() * sd)
    };
    let tangent = |th: f64| -> DVec2 { arc.m * DVec2::new(-th.sin(), th.cos()) };
    let mut out = Vec::with_capacity(n);
    let mut a = p1;
    for i in 0..n {
        let ta = t1 + beta * i as f64;
        let tb = t1 + beta * (i + 1) as f64;
        let b = if i + 1 == n { p2 } else { point(tb) };
        let c1 = a + tangent(ta) * hk;
        let c2 = b - tangent(tb) * hk;
        out.push([a, c1, c2, b]);
        a = b;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_bound_matches_sampled_radial_error() {
        // The classical quarter-circle value is ≈ 2.7e-4; for each sweep the largest sampled
        // | |p| − 1 | of the cubic must stay below the bound and come within 0.1% of it (the
        // bound is tight).
        assert!((cubic_arc_error(std::f64::consts::FRAC_PI_2) - 2.7e-4).abs() < 0.03e-4);
        for beta in [0.1, 0.5, 1.0, std::f64::consts::FRAC_PI_2, 2.0] {
            let arc = CenterArc {
                m: DMat2::IDENTITY,
                theta1: 0.0,
                dtheta: beta,
                radii: DVec2::ONE,
            };
            let c = arc_cubics(DVec2::X, DVec2::new(beta.cos(), beta.sin()), &arc, 1)[0];
            let mut m: f64 = 0.0;
            for k in 0..=20000 {
                let p = crate::geom::bezier::de_casteljau(&c, k as f64 / 20000.0);
                m = m.max((p.length() - 1.0).abs());
            }
            let e = cubic_arc_error(beta);
            assert!(m <= e * (1.0 + 1e-9) + 1e-15, "β {beta}: {m} > {e}");
            assert!(m >= 0.999 * e, "β {beta}: {m} ≪ {e}");
        }
    }
}

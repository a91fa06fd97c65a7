//! Transforms and viewports: the `transform` attribute's matrices, their norm, and the
//! `viewBox` → viewport map of `preserveAspectRatio`.

use std::str::FromStr;

use glam::{DAffine2, DVec2};

/// Largest singular value of the linear part (how much the map can stretch a length).
pub(super) fn map_norm(m: &DAffine2) -> f64 {
    let a = m.matrix2;
    let (p, q, r, s) = (a.x_axis.x, a.y_axis.x, a.x_axis.y, a.y_axis.y);
    let t = p * p + q * q + r * r + s * s;
    let d = p * s - q * r;
    let disc = (t * t - 4.0 * d * d).max(0.0).sqrt();
    ((t + disc) * 0.5).sqrt()
}

pub(super) fn svg_transform(t: svgtypes::Transform) -> DAffine2 {
    DAffine2::from_cols_array(&[t.a, t.b, t.c, t.d, t.e, t.f])
}

/// The viewBox → viewport map of `preserveAspectRatio` (SVG 1.1 §7.8).
pub(super) fn viewbox_map(
    vb: [f64; 4],
    par: svgtypes::AspectRatio,
    x: f64,
    y: f64,
    w: f64,
    h: f64,
) -> DAffine2 {
    use svgtypes::Align as A;
    let sx = w / vb[2];
    let sy = h / vb[3];
    if par.align == A::None {
        return DAffine2::from_translation(DVec2::new(x, y))
            * DAffine2::from_scale(DVec2::new(sx, sy))
            * DAffine2::from_translation(DVec2::new(-vb[0], -vb[1]));
    }
    let s = if par.slice { sx.max(sy) } else { sx.min(sy) };
    let (fx, fy) = match par.align {
        A::XMinYMin => (0.0, 0.0),
        A::XMidYMin => (0.5, 0.0),
        A::XMaxYMin => (1.0, 0.0),
        A::XMinYMid => (0.0, 0.5),
        A::XMidYMid | A::None => (0.5, 0.5),
        A::XMaxYMid => (1.0, 0.5),
        A::XMinYMax => (0.0, 1.0),
        A::XMidYMax => (0.5, 1.0),
        A::XMaxYMax => (1.0, 1.0),
    };
    let tx = x + (w - vb[2] * s) * fx;
    let ty = y + (h - vb[3] * s) * fy;
    DAffine2::from_translation(DVec2::new(tx, ty))
        * DAffine2::from_scale(DVec2::splat(s))
        * DAffine2::from_translation(DVec2::new(-vb[0], -vb[1]))
}

pub(super) fn parse_view_box(s: &str) -> Option<[f64; 4]> {
    let v = svgtypes::ViewBox::from_str(s).ok()?;
    let a = [v.x, v.y, v.w, v.h];
    (a.iter().all(|x| x.is_finite()) && v.w > 0.0 && v.h > 0.0).then_some(a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_norm_is_largest_singular_value() {
        let m = DAffine2::from_cols_array(&[3.0, 0.0, 0.0, -2.0, 5.0, 5.0]);
        assert!((map_norm(&m) - 3.0).abs() < 1e-15);
        let r = DAffine2::from_angle(0.7) * m;
        assert!((map_norm(&r) - 3.0).abs() < 1e-12);
    }
}

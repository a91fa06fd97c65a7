//! Transforms and viewports: the `transform` attribute (SVG syntax, read by svgtypes), the CSS
//! `transform` property of a `style` attribute (CSS Transforms 1 syntax: angles with units,
//! lengths with units, arguments separated by commas), `transform-origin`, the norm of a map,
//! and the `viewBox` → viewport map of `preserveAspectRatio`.

use std::str::FromStr;

use glam::{DAffine2, DVec2};

/// Why a CSS `transform` declaration is invalid (it is then ignored, as CSS says).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CssTransformError {
    /// Not a list of `name(arguments)`.
    #[error("expected a transform function at byte {0}")]
    Syntax(usize),
    /// A function CSS does not define (or a 3-D one, which has no 2-D meaning here).
    #[error("unknown or 3-D transform function {0}()")]
    UnknownFunction(String),
    /// Wrong number or kind of arguments.
    #[error("{function}(): {message}")]
    Arguments {
        /// The function.
        function: String,
        /// What is wrong.
        message: String,
    },
}

/// Sizes a CSS transform's relative lengths refer to: the font size (em, ex) and the reference
/// box (percentages; `transform-box: view-box`, the initial value: the current viewport).
#[derive(Debug, Clone, Copy)]
pub(super) struct CssContext {
    /// Computed font size in user units.
    pub(super) font_size: f64,
    /// Current viewport (width, height) in user units.
    pub(super) viewport: DVec2,
}

impl CssContext {
    /// A CSS length (a number with a unit; a bare 0) in user units; `axis` picks the percentage
    /// base (0: x, 1: y).
    fn length(&self, s: &str, axis: usize) -> Option<f64> {
        use svgtypes::LengthUnit as U;
        let l = svgtypes::Length::from_str(s.trim()).ok()?;
        let k = match l.unit {
            U::None if l.number == 0.0 => 0.0,
            U::None => return None,
            U::Px => 1.0,
            U::In => 96.0,
            U::Cm => 96.0 / 2.54,
            U::Mm => 96.0 / 25.4,
            U::Pt => 4.0 / 3.0,
            U::Pc => 16.0,
            U::Em => self.font_size,
            U::Ex => self.font_size / 2.0,
            U::Percent => self.viewport[axis] / 100.0,
        };
        let v = l.number * k;
        v.is_finite().then_some(v)
    }
}

/// A CSS angle in radians: deg, grad, rad, turn; a bare number only when it is 0.
fn css_angle(s: &str) -> Option<f64> {
    let s = s.trim();
    let a = svgtypes::Angle::from_str(s).ok()?;
    let unitless = s
        .bytes()
        .last()
        .is_some_and(|c| c.is_ascii_digit() || c == b'.');
    if unitless && a.number != 0.0 {
        return None;
    }
    let r = a.to_degrees().to_radians();
    r.is_finite().then_some(r)
}

/// A CSS number, or a percentage where `percent` allows it (scale(50%) = scale(0.5)).
fn css_number(s: &str, percent: bool) -> Option<f64> {
    let s = s.trim();
    let (t, k) = match s.strip_suffix('%') {
        Some(t) if percent => (t, 0.01),
        Some(_) => return None,
        None => (s, 1.0),
    };
    let v = svgtypes::Number::from_str(t).ok()?.0 * k;
    v.is_finite().then_some(v)
}

/// Parses the value of the CSS `transform` property (`none`, or transform functions separated
/// by whitespace: matrix, translate, translateX/Y, scale, scaleX/Y, rotate, rotateZ, skew,
/// skewX/Y) into the matrix it denotes (functions compose left to right, as in SVG).
pub(super) fn parse_css_transform(
    value: &str,
    cx: &CssContext,
) -> Result<DAffine2, CssTransformError> {
    let v = value.trim();
    if v.eq_ignore_ascii_case("none") {
        return Ok(DAffine2::IDENTITY);
    }
    let mut m = DAffine2::IDENTITY;
    let mut rest = v;
    let mut any = false;
    while !rest.trim_start().is_empty() {
        let at = value.len() - rest.trim_start().len();
        let r = rest.trim_start();
        let open = r.find('(').ok_or(CssTransformError::Syntax(at))?;
        let name = &r[..open];
        if name.is_empty() || !name.bytes().all(|c| c.is_ascii_alphanumeric() || c == b'-') {
            return Err(CssTransformError::Syntax(at));
        }
        let close = r[open..]
            .find(')')
            .map(|k| k + open)
            .ok_or(CssTransformError::Syntax(at))?;
        let args: Vec<&str> = r[open + 1..close].split(',').collect();
        m *= css_function(name, &args, cx)?;
        any = true;
        rest = &r[close + 1..];
    }
    if !any {
        return Err(CssTransformError::Syntax(0));
    }
    Ok(m)
}

fn css_function(name: &str, args: &[&str], cx: &CssContext) -> Result<DAffine2, CssTransformError> {
    let lower = name.to_ascii_lowercase();
    let bad = |message: &str| CssTransformError::Arguments {
        function: name.to_string(),
        message: message.to_string(),
    };
    let count = |lo: usize, hi: usize| {
        if args.len() < lo || args.len() > hi || args.iter().any(|a| a.trim().is_empty()) {
            Err(bad(&format!(
                "takes {} argument(s) separated by commas, got \"{}\"",
                if lo == hi {
                    lo.to_string()
                } else {
                    format!("{lo} to {hi}")
                },
                args.join(",")
            )))
        } else {
            Ok(())
        }
    };
    let len = |s: &str, axis: usize| {
        cx.length(s, axis).ok_or_else(|| {
            bad(&format!(
                "\"{}\" is not a length (units required)",
                s.trim()
            ))
        })
    };
    let ang = |s: &str| {
        css_angle(s).ok_or_else(|| {
            bad(&format!(
                "\"{}\" is not an angle (deg, rad, grad, turn)",
                s.trim()
            ))
        })
    };
    let num = |s: &str| {
        css_number(s, true).ok_or_else(|| bad(&format!("\"{}\" is not a number", s.trim())))
    };
    Ok(match lower.as_str() {
        "matrix" => {
            count(6, 6)?;
            let mut v = [0.0; 6];
            for (o, a) in v.iter_mut().zip(args) {
                *o = css_number(a, false)
                    .ok_or_else(|| bad(&format!("\"{}\" is not a number", a.trim())))?;
            }
            DAffine2::from_cols_array(&v)
        }
        "translate" => {
            count(1, 2)?;
            let x = len(args[0], 0)?;
            let y = if args.len() == 2 {
                len(args[1], 1)?
            } else {
                0.0
            };
            DAffine2::from_translation(DVec2::new(x, y))
        }
        "translatex" => {
            count(1, 1)?;
            DAffine2::from_translation(DVec2::new(len(args[0], 0)?, 0.0))
        }
        "translatey" => {
            count(1, 1)?;
            DAffine2::from_translation(DVec2::new(0.0, len(args[0], 1)?))
        }
        "scale" => {
            count(1, 2)?;
            let x = num(args[0])?;
            let y = if args.len() == 2 { num(args[1])? } else { x };
            DAffine2::from_scale(DVec2::new(x, y))
        }
        "scalex" => {
            count(1, 1)?;
            DAffine2::from_scale(DVec2::new(num(args[0])?, 1.0))
        }
        "scaley" => {
            count(1, 1)?;
            DAffine2::from_scale(DVec2::new(1.0, num(args[0])?))
        }
        "rotate" | "rotatez" => {
            count(1, 1)?;
            DAffine2::from_angle(ang(args[0])?)
        }
        "skew" => {
            count(1, 2)?;
            let ax = ang(args[0])?;
            let ay = if args.len() == 2 { ang(args[1])? } else { 0.0 };
            skew(ax, ay)
        }
        "skewx" => {
            count(1, 1)?;
            skew(ang(args[0])?, 0.0)
        }
        "skewy" => {
            count(1, 1)?;
            skew(0.0, ang(args[0])?)
        }
        _ => return Err(CssTransformError::UnknownFunction(name.to_string())),
    })
}

/// The skew matrix [[1, tan ax], [tan ay, 1]].
fn skew(ax: f64, ay: f64) -> DAffine2 {
    DAffine2::from_cols_array(&[1.0, ay.tan(), ax.tan(), 1.0, 0.0, 0.0])
}

/// The point a `transform-origin` value names (CSS Transforms 1: one to three values, keywords
/// `left center right top bottom`, lengths, percentages of the reference box; the z value is
/// ignored), in user units. `None` when the value is invalid.
pub(super) fn parse_transform_origin(value: &str, cx: &CssContext) -> Option<DVec2> {
    let o = svgtypes::TransformOrigin::from_str(value.trim()).ok()?;
    let r = |l: svgtypes::Length, axis: usize| -> Option<f64> {
        use svgtypes::LengthUnit as U;
        // Presentation attributes may give bare numbers (user units).
        let s = match l.unit {
            U::None => return l.number.is_finite().then_some(l.number),
            U::Px => "px",
            U::In => "in",
            U::Cm => "cm",
            U::Mm => "mm",
            U::Pt => "pt",
            U::Pc => "pc",
            U::Em => "em",
            U::Ex => "ex",
            U::Percent => "%",
        };
        cx.length(&format!("{}{s}", l.number), axis)
    };
    Some(DVec2::new(r(o.x_offset, 0)?, r(o.y_offset, 1)?))
}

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

//! Lengths and units: px, in, cm, mm, pt, pc, % of the viewport, and em and ex of the element's
//! computed `font-size` (CSS Values 4; ex is taken as half the font size, the CSS fallback where
//! no font metrics are at hand).

use std::str::FromStr;

use super::walk::{INITIAL_FONT_SIZE, State, Walker, property, qualified_name};

/// CSS pixels per absolute unit (px, in, cm, mm, pt, pc); `None` for the relative ones.
fn unit_px(u: svgtypes::LengthUnit) -> Option<f64> {
    use svgtypes::LengthUnit as U;
    Some(match u {
        U::None | U::Px => 1.0,
        U::In => 96.0,
        U::Cm => 96.0 / 2.54,
        U::Mm => 96.0 / 25.4,
        U::Pt => 4.0 / 3.0,
        U::Pc => 16.0,
        U::Em | U::Ex | U::Percent => return None,
    })
}

/// The CSS absolute-size keywords (CSS Fonts 4 §2.5: scaling factors of `medium` = 16 px).
const FONT_SIZE_KEYWORDS: &[(&str, f64)] = &[
    ("xx-small", 3.0 / 5.0),
    ("x-small", 3.0 / 4.0),
    ("small", 8.0 / 9.0),
    ("medium", 1.0),
    ("large", 6.0 / 5.0),
    ("x-large", 3.0 / 2.0),
    ("xx-large", 2.0),
    ("xxx-large", 3.0),
];

/// Ratio of the relative keywords `larger` and `smaller` (CSS leaves it to the user agent; 1.2
/// is the one CSS 2 suggests).
const FONT_SIZE_STEP: f64 = 1.2;

#[derive(Clone, Copy)]
pub(super) enum Axis {
    X,
    Y,
    Other,
}

impl Walker<'_, '_> {
    /// The length attribute `attr` of `n` in user units (`default` where it is absent; reported
    /// and `default` where it is not a length).
    pub(super) fn length(
        &mut self,
        n: &roxmltree::Node,
        attr: &str,
        axis: Axis,
        st: &State,
        default: f64,
    ) -> f64 {
        let Some(s) = n.attribute(attr) else {
            return default;
        };
        match svgtypes::Length::from_str(s) {
            Ok(l) if l.number.is_finite() => self.resolve(l, axis, st),
            _ => {
                self.report.skip(
                    &qualified_name(n),
                    n.attribute("id"),
                    format!("attribute {attr}=\"{s}\" is not a length; used {default}"),
                );
                default
            }
        }
    }

    /// An optional length attribute: `None` where it is absent, `auto`, or not a length (that
    /// reported).
    pub(super) fn optional_length(
        &mut self,
        n: &roxmltree::Node,
        attr: &str,
        axis: Axis,
        st: &State,
    ) -> Option<f64> {
        let s = n.attribute(attr)?;
        if s.trim() == "auto" {
            return None;
        }
        match svgtypes::Length::from_str(s) {
            Ok(l) if l.number.is_finite() => Some(self.resolve(l, axis, st)),
            _ => {
                self.report.skip(
                    &qualified_name(n),
                    n.attribute("id"),
                    format!("attribute {attr}=\"{s}\" is not a length: taken as auto"),
                );
                None
            }
        }
    }

    /// A length in user units: absolute units by their CSS size, em and ex of the computed font
    /// size, % of the viewport (width, height, or the normalised diagonal √((w² + h²)/2)).
    pub(super) fn resolve(&mut self, l: svgtypes::Length, axis: Axis, st: &State) -> f64 {
        use svgtypes::LengthUnit as U;
        match l.unit {
            U::Em => l.number * st.font_size,
            U::Ex => {
                self.ex_used = true;
                l.number * st.font_size / 2.0
            }
            U::Percent => {
                let v = st.viewport;
                let base = match axis {
                    Axis::X => v.x,
                    Axis::Y => v.y,
                    Axis::Other => (v.length_squared() / 2.0).sqrt(),
                };
                l.number / 100.0 * base
            }
            u => l.number * unit_px(u).unwrap_or(1.0),
        }
    }

    /// The computed `font-size` of `n` (user units) from its property and the parent's: lengths
    /// (em, ex and % of the parent's), the absolute and relative keywords, `inherit`. An invalid
    /// or negative value is reported and the parent's size inherited.
    pub(super) fn font_size(&mut self, n: &roxmltree::Node, parent: &State) -> f64 {
        use svgtypes::LengthUnit as U;
        let Some(v) = property(n, "font-size") else {
            return parent.font_size;
        };
        let p = parent.font_size;
        let lower = v.to_ascii_lowercase();
        if let Some(&(_, k)) = FONT_SIZE_KEYWORDS.iter().find(|(w, _)| *w == lower) {
            return INITIAL_FONT_SIZE * k;
        }
        let size = match lower.as_str() {
            "inherit" | "unset" => Some(p),
            "initial" => Some(INITIAL_FONT_SIZE),
            "larger" => Some(p * FONT_SIZE_STEP),
            "smaller" => Some(p / FONT_SIZE_STEP),
            _ => svgtypes::Length::from_str(&v).ok().map(|l| match l.unit {
                U::Em => l.number * p,
                U::Ex => l.number * p / 2.0,
                U::Percent => l.number / 100.0 * p,
                u => l.number * unit_px(u).unwrap_or(1.0),
            }),
        };
        match size {
            Some(s) if s.is_finite() && s >= 0.0 => s,
            _ => {
                self.report.skip(
                    &qualified_name(n),
                    n.attribute("id"),
                    format!("font-size \"{v}\" is not a valid size: the parent's ({p}) is used"),
                );
                p
            }
        }
    }
}

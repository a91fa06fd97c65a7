//! Lengths and units: px, in, cm, mm, pt, pc, em, ex and % of the viewport.

use std::str::FromStr;

use glam::DVec2;

use super::walk::{State, Walker, qualified_name};

/// CSS pixels per unit (px, in, cm, mm, pt, pc); em and ex assume a 16 px font.
fn unit_px(u: svgtypes::LengthUnit) -> Option<f64> {
    use svgtypes::LengthUnit as U;
    Some(match u {
        U::None | U::Px => 1.0,
        U::In => 96.0,
        U::Cm => 96.0 / 2.54,
        U::Mm => 96.0 / 25.4,
        U::Pt => 4.0 / 3.0,
        U::Pc => 16.0,
        U::Em => 16.0,
        U::Ex => 8.0,
        U::Percent => return None,
    })
}

#[derive(Clone, Copy)]
pub(super) enum Axis {
    X,
    Y,
    Other,
}

impl<'a, 'input> Walker<'a, 'input> {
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
            Ok(l) if l.number.is_finite() => self.resolve(l, axis, st.viewport),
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

    pub(super) fn resolve(&mut self, l: svgtypes::Length, axis: Axis, viewport: DVec2) -> f64 {
        if matches!(l.unit, svgtypes::LengthUnit::Em | svgtypes::LengthUnit::Ex) {
            self.em_used = true;
        }
        match unit_px(l.unit) {
            Some(k) => l.number * k,
            None => {
                let base = match axis {
                    Axis::X => viewport.x,
                    Axis::Y => viewport.y,
                    Axis::Other => (viewport.length_squared() / 2.0).sqrt(),
                };
                l.number / 100.0 * base
            }
        }
    }
}

//! The bottom plots (egui_plot): affine curvature k against affine arc length r with the
//! polyline's κ^m_i as points (Käferböck Fig. 11), Euclidean curvature κ(s), and the tabs whose
//! data comes from modules not yet on main (ψ(t1): `geom::aal`; Hausdorff per arc:
//! `geom::conic_spline`). Hover is linked both ways through a curve parameter.

use egui_plot::{Line, Plot, Points, VLine};
use serde::{Deserialize, Serialize};

use super::derived::{CurveEntry, Sample};

/// The plot tabs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum PlotTab {
    /// k(r) with κ^m_i.
    #[default]
    AffineCurvature,
    /// κ(s).
    Curvature,
    /// ψ(t1).
    Psi,
    /// Hausdorff error per fitted arc.
    Hausdorff,
}

impl PlotTab {
    /// All tabs.
    pub const ALL: [PlotTab; 4] = [
        PlotTab::AffineCurvature,
        PlotTab::Curvature,
        PlotTab::Psi,
        PlotTab::Hausdorff,
    ];

    /// Tab label.
    pub fn label(self) -> &'static str {
        match self {
            PlotTab::AffineCurvature => "Affine curvature k(r)",
            PlotTab::Curvature => "Curvature κ(s)",
            PlotTab::Psi => "ψ(t₁)",
            PlotTab::Hausdorff => "Hausdorff per arc",
        }
    }
}

/// A point of a curve that the canvas and the plots both highlight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoverLink {
    /// Curve index.
    pub curve: usize,
    /// Curve parameter.
    pub t: f64,
}

/// The series a tab plots (x, y), before reduction.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlotData {
    /// The smooth line.
    pub line: Vec<[f64; 2]>,
    /// The discrete points (κ^m_i at r_i).
    pub points: Vec<[f64; 2]>,
}

/// The data of a tab for one curve's cache entry. Non-finite values are left out.
pub fn plot_data(entry: &CurveEntry, tab: PlotTab) -> PlotData {
    let sm = &entry.smooth;
    let fin = |p: [f64; 2]| p[0].is_finite() && p[1].is_finite();
    match tab {
        PlotTab::AffineCurvature => PlotData {
            line: sm.samples.iter().map(|s| [s.r, s.k]).filter(|p| fin(*p)).collect(),
            points: entry
                .polyline
                .as_deref()
                .map(|p| {
                    p.r.iter()
                        .zip(&p.kappa_m)
                        .filter_map(|(r, k)| k.map(|k| [*r, k]))
                        .filter(|p| fin(*p))
                        .collect()
                })
                .unwrap_or_default(),
        },
        PlotTab::Curvature => PlotData {
            line: sm.samples.iter().map(|s| [s.s, s.kappa]).filter(|p| fin(*p)).collect(),
            points: Vec::new(),
        },
        PlotTab::Psi | PlotTab::Hausdorff => PlotData::default(),
    }
}

/// Reduces a series sorted by x to at most about `2·width` points: per pixel column the first,
/// the lowest and the highest point (so peaks survive). Shorter series are returned unchanged.
pub fn reduce_to_width(pts: &[[f64; 2]], width: usize) -> Vec<[f64; 2]> {
    let width = width.max(1);
    if pts.len() <= 2 * width {
        return pts.to_vec();
    }
    let (x0, x1) = (pts[0][0], pts[pts.len() - 1][0]);
    let span = (x1 - x0).max(f64::MIN_POSITIVE);
    let mut out = Vec::with_capacity(3 * width);
    let mut i = 0;
    while i < pts.len() {
        let col = (((pts[i][0] - x0) / span) * width as f64).floor();
        let mut j = i;
        let (mut lo, mut hi) = (i, i);
        while j < pts.len() && (((pts[j][0] - x0) / span) * width as f64).floor() == col {
            if pts[j][1] < pts[lo][1] {
                lo = j;
            }
            if pts[j][1] > pts[hi][1] {
                hi = j;
            }
            j += 1;
        }
        let mut idx = [i, lo, hi];
        idx.sort_unstable();
        let mut last = usize::MAX;
        for k in idx {
            if k != last {
                out.push(pts[k]);
                last = k;
            }
        }
        i = j;
    }
    out
}

/// The x value of a parameter on a tab's axis (r or s), from the nearest sample.
pub fn x_of_t(samples: &[Sample], t: f64, tab: PlotTab) -> Option<f64> {
    let s = samples.iter().min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))?;
    Some(match tab {
        PlotTab::Curvature => s.s,
        _ => s.r,
    })
}

/// The parameter of the sample nearest to x on a tab's axis.
pub fn t_of_x(samples: &[Sample], x: f64, tab: PlotTab) -> Option<f64> {
    let key = |s: &Sample| match tab {
        PlotTab::Curvature => s.s,
        _ => s.r,
    };
    samples
        .iter()
        .min_by(|a, b| (key(a) - x).abs().total_cmp(&(key(b) - x).abs()))
        .map(|s| s.t)
}

/// Shows the plot of `tab` for curve `ci`; returns the hover the plot reports.
pub fn show_plot(
    ui: &mut egui::Ui,
    entry: Option<&CurveEntry>,
    ci: usize,
    tab: PlotTab,
    link: Option<HoverLink>,
    line_colour: egui::Color32,
    point_colour: egui::Color32,
) -> Option<HoverLink> {
    let Some(entry) = entry else {
        ui.label("No curve selected.");
        return None;
    };
    match tab {
        PlotTab::Psi => {
            ui.label(
                "ψ(t₁) needs the golden-section search of geom::aal (Käferböck section 4), which is \
                 not on main yet; this tab fills in when it lands.",
            );
            return None;
        }
        PlotTab::Hausdorff => {
            ui.label(
                "The Hausdorff error per fitted arc needs geom::conic_spline \
                 (Ghosh–Petitjean–Vegter), which is not on main yet.",
            );
            return None;
        }
        _ => {}
    }
    let data = plot_data(entry, tab);
    let width = ui.available_width().max(1.0) as usize;
    let line = reduce_to_width(&data.line, width);
    let points = data.points;
    let (xname, yname) = match tab {
        PlotTab::Curvature => ("s", "κ"),
        _ => ("r", "k"),
    };
    let link_x = link
        .filter(|l| l.curve == ci)
        .and_then(|l| x_of_t(&entry.smooth.samples, l.t, tab));
    let resp = Plot::new(("conica-plot", tab as u8))
        .x_axis_label(xname)
        .y_axis_label(yname)
        .allow_scroll(false)
        .show(ui, |pu| {
            pu.line(Line::new(if tab == PlotTab::Curvature { "κ(s)" } else { "k(r)" }, line).color(line_colour));
            if !points.is_empty() {
                pu.points(Points::new("κᵐᵢ", points).radius(3.0).color(point_colour));
            }
            if let Some(x) = link_x {
                pu.vline(VLine::new("hover", x).color(egui::Color32::from_rgb(255, 200, 0)));
            }
            pu.pointer_coordinate()
        });
    if resp.response.hovered()
        && let Some(p) = resp.inner
    {
        return t_of_x(&entry.smooth.samples, p.x, tab).map(|t| HoverLink { curve: ci, t });
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduction_keeps_extremes_and_bounds_the_length() {
        let pts: Vec<[f64; 2]> = (0..10_000)
            .map(|i| {
                let x = i as f64 / 9999.0;
                [x, if i == 5003 { 10.0 } else { (x * 20.0).sin() }]
            })
            .collect();
        let r = reduce_to_width(&pts, 100);
        assert!(r.len() <= 300, "{}", r.len());
        assert!(r.iter().any(|p| p[1] == 10.0), "the spike survives");
        assert!(r.windows(2).all(|w| w[0][0] <= w[1][0]), "sorted");
        assert_eq!(reduce_to_width(&pts[..50], 100).len(), 50);
    }
}

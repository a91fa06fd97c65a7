//! The bottom plots (egui_plot): affine curvature k against affine arc length r with the
//! polyline's κ^m_i as points (Käferböck Fig. 11), Euclidean curvature κ(s), ψ(t1) of the
//! polyline's first piece around the golden section's optimum, and the Hausdorff error of each
//! fitted arc against ε. Hover is linked both ways through a curve parameter.

use egui_plot::{HLine, Line, Plot, Points, VLine};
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
            PlotTab::Psi => "ψ(t1)",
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
            line: sm
                .samples
                .iter()
                .map(|s| [s.r, s.k])
                .filter(|p| fin(*p))
                .collect(),
            // κ^m_i belongs to the quadruple x_{i−1}..x_{i+2}: plotted at the middle of its
            // central edge, (r_i + r_{i+1}) / 2.
            points: entry
                .polyline
                .as_deref()
                .map(|p| {
                    p.kappa_m
                        .iter()
                        .enumerate()
                        .filter_map(|(i, k)| {
                            let r = 0.5 * (p.r.get(i)? + p.r.get(i + 1)?);
                            k.map(|k| [r, k])
                        })
                        .filter(|p| fin(*p))
                        .collect()
                })
                .unwrap_or_default(),
        },
        PlotTab::Curvature => PlotData {
            line: sm
                .samples
                .iter()
                .map(|s| [s.s, s.kappa])
                .filter(|p| fin(*p))
                .collect(),
            points: Vec::new(),
        },
        PlotTab::Psi => PlotData {
            line: entry
                .psi
                .value
                .as_deref()
                .map(|p| p.points.iter().copied().filter(|p| fin(*p)).collect())
                .unwrap_or_default(),
            points: Vec::new(),
        },
        PlotTab::Hausdorff => PlotData {
            line: Vec::new(),
            points: entry
                .fit()
                .map(|f| {
                    f.spline
                        .arcs
                        .iter()
                        .enumerate()
                        .map(|(i, a)| [i as f64, a.hausdorff])
                        .filter(|p| fin(*p))
                        .collect()
                })
                .unwrap_or_default(),
        },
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
    let s = samples
        .iter()
        .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))?;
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
        // Keep the panel's height (no jump when a plot appears).
        ui.allocate_space(ui.available_size());
        return None;
    };
    let data = plot_data(entry, tab);
    let width = ui.available_width().max(1.0) as usize;
    let line = reduce_to_width(&data.line, width);
    let points = data.points;
    let (xname, yname) = match tab {
        PlotTab::Curvature => ("s", "κ"),
        PlotTab::AffineCurvature => ("r", "k"),
        PlotTab::Psi => ("t1 (replacement curve parameter)", "ψ"),
        PlotTab::Hausdorff => ("arc", "Hausdorff distance"),
    };
    match tab {
        PlotTab::Psi if entry.psi.value.is_none() => {
            ui.label(entry.psi.error.as_deref().unwrap_or("computing ψ(t1)…"));
            ui.allocate_space(ui.available_size());
            return None;
        }
        PlotTab::Hausdorff if entry.fit().is_none() => {
            ui.label(entry.fit.error.as_deref().unwrap_or("computing the fit…"));
            ui.allocate_space(ui.available_size());
            return None;
        }
        _ => {}
    }
    let link_x = match tab {
        PlotTab::AffineCurvature | PlotTab::Curvature => link
            .filter(|l| l.curve == ci)
            .and_then(|l| x_of_t(&entry.smooth.samples, l.t, tab)),
        PlotTab::Hausdorff => link.filter(|l| l.curve == ci).and_then(|l| {
            let f = entry.fit()?;
            f.spline
                .arcs
                .iter()
                .position(|a| l.t >= a.t0.min(a.t1) && l.t <= a.t0.max(a.t1))
                .map(|i| i as f64)
        }),
        PlotTab::Psi => None,
    };
    let psi_opt = entry.psi.value.as_deref().map(|p| p.optimum);
    let eps = entry.fit().map(|f| f.spline.tolerance);
    let resp = Plot::new(("conica-plot", tab as u8))
        .x_axis_label(xname)
        .y_axis_label(yname)
        .allow_scroll(false)
        .show(ui, |pu| {
            let name = match tab {
                PlotTab::Curvature => "κ(s)",
                PlotTab::AffineCurvature => "k(r)",
                PlotTab::Psi => "ψ(t1)",
                PlotTab::Hausdorff => "",
            };
            if !line.is_empty() {
                pu.line(Line::new(name, line).color(line_colour));
            }
            if !points.is_empty() {
                let pname = if tab == PlotTab::Hausdorff {
                    "arc error"
                } else {
                    "κ^m_i"
                };
                pu.points(Points::new(pname, points).radius(3.0).color(point_colour));
            }
            if tab == PlotTab::Psi
                && let Some(x) = psi_opt
            {
                pu.vline(VLine::new("optimal t1", x).color(point_colour));
            }
            if tab == PlotTab::Hausdorff
                && let Some(e) = eps
            {
                pu.hline(HLine::new("ε", e).color(egui::Color32::from_rgb(230, 80, 80)));
            }
            if let Some(x) = link_x {
                pu.vline(VLine::new("hover", x).color(egui::Color32::from_rgb(255, 200, 0)));
            }
            pu.pointer_coordinate()
        });
    if resp.response.hovered()
        && let Some(p) = resp.inner
    {
        return match tab {
            PlotTab::AffineCurvature | PlotTab::Curvature => {
                t_of_x(&entry.smooth.samples, p.x, tab).map(|t| HoverLink { curve: ci, t })
            }
            PlotTab::Hausdorff => {
                let f = entry.fit()?;
                let i = p.x.round();
                (i >= 0.0)
                    .then(|| f.spline.arcs.get(i as usize))
                    .flatten()
                    .map(|a| HoverLink {
                        curve: ci,
                        t: 0.5 * (a.t0 + a.t1),
                    })
            }
            PlotTab::Psi => None,
        };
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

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

/// The y range a plot shows of `ys` so that singular values do not flatten the rest (the values
/// next to inflections, where k → ±∞, that Käferböck's Fig. 13 leaves out): from the 5 % and
/// 95 % quantiles of the values whose index is not in `near_singular`, widened by three times
/// their spread (or, for a constant, by a tenth of its size). `None` when there are no finite
/// values.
pub fn robust_range(ys: &[f64], near_singular: &[bool]) -> Option<(f64, f64)> {
    let mut v: Vec<f64> = ys
        .iter()
        .enumerate()
        .filter(|(i, y)| y.is_finite() && !near_singular.get(*i).copied().unwrap_or(false))
        .map(|(_, y)| *y)
        .collect();
    if v.is_empty() {
        v = ys.iter().copied().filter(|y| y.is_finite()).collect();
    }
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let q = |f: f64| v[((v.len() - 1) as f64 * f).round() as usize];
    let (lo, hi) = (q(0.05), q(0.95));
    let spread = hi - lo;
    let pad = if spread > 0.0 {
        3.0 * spread
    } else {
        0.1 * lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE)
    };
    Some((lo - pad, hi + pad))
}

/// A series split into the runs that lie in `range` (values outside, and non-finite ones, break
/// it): what is drawn.
pub fn runs_in_range(pts: &[[f64; 2]], range: (f64, f64)) -> Vec<Vec<[f64; 2]>> {
    let mut out: Vec<Vec<[f64; 2]>> = Vec::new();
    let mut cur: Vec<[f64; 2]> = Vec::new();
    for p in pts {
        if p[1].is_finite() && p[1] >= range.0 && p[1] <= range.1 {
            cur.push(*p);
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// The samples within two of an inflection or a cusp of the curve (where k and κ are singular).
fn near_singular(entry: &CurveEntry) -> Vec<bool> {
    let sm = &entry.smooth;
    let n = sm.samples.len();
    let mut near = vec![false; n];
    for &(t, _) in sm.inflections.iter().chain(&sm.cusps) {
        let i = sm.samples.partition_point(|s| s.t < t);
        for j in i.saturating_sub(2)..(i + 2).min(n) {
            near[j] = true;
        }
    }
    near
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
    let mut data = plot_data(entry, tab);
    let eps = entry.fit().map(|f| f.spline.tolerance);
    if tab == PlotTab::Hausdorff
        && let Some(e) = eps.filter(|e| *e > 0.0)
    {
        // H / ε: the certificate's margin at a glance (≤ 1 everywhere).
        for p in &mut data.points {
            p[1] /= e;
        }
    }
    // The range that leaves out the singular values next to inflections and cusps (k, κ).
    let range = match tab {
        PlotTab::AffineCurvature | PlotTab::Curvature => {
            let ys: Vec<f64> = data.line.iter().map(|p| p[1]).collect();
            let near = if data.line.len() == entry.smooth.samples.len() {
                near_singular(entry)
            } else {
                Vec::new()
            };
            robust_range(&ys, &near)
        }
        _ => None,
    };
    let width = ui.available_width().max(1.0) as usize;
    let (lines, points, cut) = match range {
        Some(r) => {
            let runs = runs_in_range(&data.line, r);
            let kept: usize = runs.iter().map(Vec::len).sum();
            let pts: Vec<[f64; 2]> = data
                .points
                .iter()
                .copied()
                .filter(|p| p[1] >= r.0 && p[1] <= r.1)
                .collect();
            let cut = kept < data.line.len() || pts.len() < data.points.len();
            let lines = runs.iter().map(|l| reduce_to_width(l, width)).collect();
            (lines, pts, cut)
        }
        None => (vec![reduce_to_width(&data.line, width)], data.points, false),
    };
    let (xname, yname) = match tab {
        PlotTab::Curvature => ("s (arc length)", "κ (curvature, 1/length)"),
        PlotTab::AffineCurvature => ("r (affine arc length)", "k (affine curvature)"),
        PlotTab::Psi => ("t1 (replacement curve parameter)", "ψ (Käferböck eq. (9))"),
        PlotTab::Hausdorff => ("arc", "H / ε (Hausdorff distance / tolerance)"),
    };
    match tab {
        PlotTab::Psi if entry.psi.value.is_none() => {
            let t = entry
                .psi
                .error
                .as_ref()
                .map_or_else(|| "computing ψ(t1)…".to_string(), ToString::to_string);
            ui.label(super::messages::displayable(ui.ctx(), &t).into_owned());
            ui.allocate_space(ui.available_size());
            return None;
        }
        PlotTab::Hausdorff if entry.fit().is_none() => {
            let t = entry
                .fit
                .error
                .as_ref()
                .map_or_else(|| "computing the fit…".to_string(), ToString::to_string);
            ui.label(super::messages::displayable(ui.ctx(), &t).into_owned());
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
    if cut {
        ui.small("values next to inflections and cusps, where k and κ grow without bound, are left out of the plot");
    }
    let resp = Plot::new(("conica-plot", tab as u8))
        .x_axis_label(xname)
        .y_axis_label(yname)
        .y_axis_min_width(48.0)
        .allow_scroll(false)
        .show(ui, |pu| {
            let name = match tab {
                PlotTab::Curvature => "κ(s)",
                PlotTab::AffineCurvature => "k(r)",
                PlotTab::Psi => "ψ(t1)",
                PlotTab::Hausdorff => "",
            };
            for line in lines.into_iter().filter(|l| !l.is_empty()) {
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
            if tab == PlotTab::Hausdorff && eps.is_some() {
                pu.hline(HLine::new("H = ε", 1.0).color(egui::Color32::from_rgb(230, 80, 80)));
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
    fn the_robust_range_leaves_out_the_spikes_next_to_inflections() {
        // A k(r)-like series: smooth values in [−1, 1] and, next to an inflection at index 200,
        // values running off to −4e11 (the shape of k ∝ D^(−8/3) there).
        let ys: Vec<f64> = (0..400)
            .map(|i| {
                let d = (i as f64 - 200.0).abs();
                if d < 4.0 {
                    -4e11 / (1.0 + d).powi(8)
                } else {
                    (i as f64 / 40.0).sin()
                }
            })
            .collect();
        let mut near = vec![false; 400];
        for n in &mut near[198..202] {
            *n = true;
        }
        let (lo, hi) = robust_range(&ys, &near).expect("range");
        assert!(
            lo < -1.0 && hi > 1.0,
            "the smooth values stay in: {lo} {hi}"
        );
        assert!(lo > -10.0 && hi < 10.0, "the spikes stay out: {lo} {hi}");
        let pts: Vec<[f64; 2]> = ys.iter().enumerate().map(|(i, y)| [i as f64, *y]).collect();
        let runs = runs_in_range(&pts, (lo, hi));
        // The spike's 7 samples (|i − 200| < 4, all below −2e6) are cut out, splitting the line in two.
        assert_eq!(runs.len(), 2);
        assert_eq!(runs.iter().map(Vec::len).sum::<usize>(), 400 - 7);
        // Without the flags the quantiles alone keep the spikes out too.
        let (lo2, hi2) = robust_range(&ys, &[]).expect("range");
        assert!(lo2 > -10.0 && hi2 < 10.0 && lo2 < -1.0);
        assert_eq!(robust_range(&[f64::NAN], &[]), None);
        // A constant gets a band around it.
        let (a, b) = robust_range(&[2.0; 10], &[]).expect("range");
        assert!(a < 2.0 && b > 2.0);
    }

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

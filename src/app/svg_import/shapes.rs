//! Shapes: `path`, `rect`, `circle`, `ellipse`, `line`, `polyline`, `polygon` as subpaths in
//! user units, then as document curves.

use glam::DVec2;

use super::path_data::{PathSeg, Subpath, parse_path_data};
use super::units::Axis;
use super::walk::{State, Walker, qualified_name};
use crate::app::document::CurveItem;

impl<'a, 'input> Walker<'a, 'input> {
    pub(super) fn shape(&mut self, n: roxmltree::Node<'a, 'input>, st: &State) {
        let name = qualified_name(&n);
        let id = n.attribute("id");
        let tag = n.tag_name().name();
        let mut subpaths: Vec<Subpath> = Vec::new();
        match tag {
            "path" => {
                let d = n.attribute("d").unwrap_or("");
                let parsed = parse_path_data(d);
                if let Some(e) = &parsed.error {
                    let segments: usize = parsed.subpaths.iter().map(|s| s.segments.len()).sum();
                    self.report.skip(
                        &name,
                        id,
                        format!(
                            "{e}; drawn up to the last good command before it (SVG's rule): \
                             {segments} segment(s) in {} subpath(s) imported",
                            parsed.subpaths.len()
                        ),
                    );
                }
                subpaths = parsed.subpaths;
            }
            "rect" => {
                let x = self.length(&n, "x", Axis::X, st, 0.0);
                let y = self.length(&n, "y", Axis::Y, st, 0.0);
                let w = self.length(&n, "width", Axis::X, st, 0.0);
                let h = self.length(&n, "height", Axis::Y, st, 0.0);
                if !(w > 0.0 && h > 0.0) {
                    self.report
                        .skip(&name, id, "rect of zero (or negative) size: not rendered");
                    return;
                }
                // SVG 2 §10.2: an absent, `auto`, invalid or negative radius is auto (the other
                // one's value, 0 where both are auto); each is clamped to half the side; a zero
                // radius (either one) means square corners.
                let rx_a = self.optional_length(&n, "rx", Axis::X, st);
                let ry_a = self.optional_length(&n, "ry", Axis::Y, st);
                let valid = |v: Option<f64>| v.filter(|v| *v >= 0.0);
                let (rx, ry) = auto_radii(valid(rx_a), valid(ry_a));
                let (rx, ry) = if rx > 0.0 && ry > 0.0 {
                    (rx.min(w / 2.0), ry.min(h / 2.0))
                } else {
                    (0.0, 0.0)
                };
                let p = |px: f64, py: f64| DVec2::new(px, py);
                let arc = |to: DVec2| quarter_arc(rx, ry, to);
                let segs = if rx > 0.0 && ry > 0.0 {
                    vec![
                        PathSeg::Line(p(x + w - rx, y)),
                        arc(p(x + w, y + ry)),
                        PathSeg::Line(p(x + w, y + h - ry)),
                        arc(p(x + w - rx, y + h)),
                        PathSeg::Line(p(x + rx, y + h)),
                        arc(p(x, y + h - ry)),
                        PathSeg::Line(p(x, y + ry)),
                        arc(p(x + rx, y)),
                    ]
                } else {
                    vec![
                        PathSeg::Line(p(x + w, y)),
                        PathSeg::Line(p(x + w, y + h)),
                        PathSeg::Line(p(x, y + h)),
                        PathSeg::Line(p(x, y)),
                    ]
                };
                subpaths.push(Subpath {
                    start: p(x + rx, y),
                    segments: remove_zero_lines(p(x + rx, y), segs),
                    closed: true,
                });
            }
            "circle" | "ellipse" => {
                let cx = self.length(&n, "cx", Axis::X, st, 0.0);
                let cy = self.length(&n, "cy", Axis::Y, st, 0.0);
                let (rx, ry) = if tag == "circle" {
                    let r = self.length(&n, "r", Axis::Other, st, 0.0);
                    (r, r)
                } else {
                    let rx = n
                        .attribute("rx")
                        .map(|_| self.length(&n, "rx", Axis::X, st, 0.0));
                    let ry = n
                        .attribute("ry")
                        .map(|_| self.length(&n, "ry", Axis::Y, st, 0.0));
                    auto_radii(rx, ry)
                };
                if !(rx > 0.0 && ry > 0.0) {
                    self.report
                        .skip(&name, id, "zero (or negative) radius: not rendered");
                    return;
                }
                let arc = |to: DVec2| quarter_arc(rx, ry, to);
                let start = DVec2::new(cx + rx, cy);
                subpaths.push(Subpath {
                    start,
                    segments: vec![
                        arc(DVec2::new(cx, cy + ry)),
                        arc(DVec2::new(cx - rx, cy)),
                        arc(DVec2::new(cx, cy - ry)),
                        arc(start),
                    ],
                    closed: true,
                });
            }
            "line" => {
                let a = DVec2::new(
                    self.length(&n, "x1", Axis::X, st, 0.0),
                    self.length(&n, "y1", Axis::Y, st, 0.0),
                );
                let b = DVec2::new(
                    self.length(&n, "x2", Axis::X, st, 0.0),
                    self.length(&n, "y2", Axis::Y, st, 0.0),
                );
                subpaths.push(Subpath {
                    start: a,
                    segments: vec![PathSeg::Line(b)],
                    closed: false,
                });
            }
            "polyline" | "polygon" => {
                let text = n.attribute("points").unwrap_or("");
                let mut nums = Vec::new();
                let mut bad = None;
                for v in svgtypes::NumberListParser::from(text) {
                    match v {
                        Ok(v) if v.is_finite() => nums.push(v),
                        Ok(v) => {
                            bad = Some(format!("number {v} out of range"));
                            break;
                        }
                        Err(e) => {
                            bad = Some(e.to_string());
                            break;
                        }
                    }
                }
                if nums.len() % 2 == 1 {
                    nums.pop();
                    bad.get_or_insert_with(|| "odd number of coordinates".to_string());
                }
                if let Some(b) = bad {
                    self.report.skip(
                        &name,
                        id,
                        format!(
                            "points: {b}; the {} point(s) before it were imported",
                            nums.len() / 2
                        ),
                    );
                }
                let pts: Vec<DVec2> = nums.chunks(2).map(|c| DVec2::new(c[0], c[1])).collect();
                if pts.len() < 2 {
                    self.report
                        .skip(&name, id, "fewer than two points: nothing to draw");
                    return;
                }
                subpaths.push(Subpath {
                    start: pts[0],
                    segments: pts[1..].iter().map(|&p| PathSeg::Line(p)).collect(),
                    closed: tag == "polygon",
                });
                if tag == "polygon"
                    && let Some(s) = subpaths.last_mut()
                    && pts[pts.len() - 1] != pts[0]
                {
                    s.segments.push(PathSeg::Line(pts[0]));
                }
            }
            _ => {}
        }
        let base = self.name_for(&n, st);
        let count = subpaths.len();
        for (k, sp) in subpaths.into_iter().enumerate() {
            let label = if count > 1 {
                format!("{base} #{}", k + 1)
            } else {
                base.clone()
            };
            match self.subpath_to_curves(&sp, &st.ctm) {
                Ok(curves) if !curves.is_empty() => {
                    let many = curves.len() > 1;
                    for (j, curve) in curves.into_iter().enumerate() {
                        self.curves.push(CurveItem {
                            name: if many {
                                format!("{label} ({})", j + 1)
                            } else {
                                label.clone()
                            },
                            visible: !st.hidden,
                            nodes: Vec::new(),
                            curve,
                        });
                    }
                }
                Ok(_) => self.report.skip(
                    &name,
                    id,
                    format!(
                        "subpath {} has no segments (a lone moveto): nothing to draw",
                        k + 1
                    ),
                ),
                Err(e) => {
                    self.report
                        .skip(&name, id, format!("subpath {} not imported: {e}", k + 1))
                }
            }
        }
    }
}

fn remove_zero_lines(start: DVec2, segs: Vec<PathSeg>) -> Vec<PathSeg> {
    let mut cur = start;
    let mut out = Vec::with_capacity(segs.len());
    for s in segs {
        if let PathSeg::Line(p) = s
            && p == cur
        {
            continue;
        }
        cur = s.end();
        out.push(s);
    }
    out
}

/// The radii of a rect's corners or an ellipse from their attributes (`None`: auto): an auto
/// radius takes the other one's value, both auto are 0 (SVG 2 §10.2, §10.4).
fn auto_radii(rx: Option<f64>, ry: Option<f64>) -> (f64, f64) {
    match (rx, ry) {
        (None, None) => (0.0, 0.0),
        (Some(a), None) => (a, a),
        (None, Some(b)) => (b, b),
        (Some(a), Some(b)) => (a, b),
    }
}

/// A quarter of an axis-aligned ellipse of radii (rx, ry), swept positively, to `to` (the
/// corners of a rounded rect, the four quarters of a circle or an ellipse).
fn quarter_arc(rx: f64, ry: f64, to: DVec2) -> PathSeg {
    PathSeg::Arc {
        radii: DVec2::new(rx, ry),
        rotation_deg: 0.0,
        large_arc: false,
        sweep: true,
        to,
    }
}

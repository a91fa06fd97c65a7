//! UFO contours (`norad`) to and from [`Contour`]s, and the atomic write of a UFO directory.
//!
//! A closed UFO contour is a cyclic list of points: `line` after no off-curve point, `curve` after
//! two (one: a quadratic, as fontTools' pens read it), `qcurve` after any number (TrueType's
//! implied on-curve midpoints between neighbouring off-curve points); a contour of off-curve
//! points only is a closed quadratic run with every on-curve point implied. An open contour
//! starts with `move`.

use std::path::{Path, PathBuf};

use glam::{DAffine2, DVec2};
use norad::{ContourPoint, PointType};

use super::{Contour, FontError, Glyph, Segment, error_chain};

fn pt(p: &ContourPoint) -> DVec2 {
    DVec2::new(p.x, p.y)
}

/// The segments of a UFO contour. `Ok(None)` for a contour that has no segment (a single
/// on-curve point, as old UFOs use for anchors). Errors: a lone off-curve point, an off-curve
/// point before a `line` or `move`, more than two before a `curve`, off-curve points at the end
/// of an open contour, a non-finite coordinate.
pub fn contour_from_points(
    path: &Path,
    glyph: &str,
    index: usize,
    points: &[ContourPoint],
) -> Result<Option<Contour>, FontError> {
    let err = |reason: String| FontError::Contour {
        path: path.to_path_buf(),
        glyph: glyph.to_string(),
        contour: index,
        reason,
    };
    if points.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return Err(err("a coordinate is not a finite number".into()));
    }
    let n = points.len();
    if n == 0 {
        return Ok(None);
    }
    let open = points[0].typ == PointType::Move;
    if let Some(i) = points.iter().skip(1).position(|p| p.typ == PointType::Move) {
        return Err(err(format!(
            "point {}: a move point inside the contour",
            i + 1
        )));
    }
    let on = |p: &ContourPoint| p.typ != PointType::OffCurve;
    if !points.iter().any(on) {
        // All off-curve: a closed quadratic run whose on-curve points are all implied.
        if n < 2 {
            return Err(err("a lone off-curve point".into()));
        }
        let mut segs = Vec::with_capacity(n);
        for i in 0..n {
            let a = pt(&points[i]);
            let b = pt(&points[(i + 1) % n]);
            let c = pt(&points[(i + 2) % n]);
            segs.push(Segment::Quad([0.5 * (a + b), b, 0.5 * (b + c)]));
        }
        return Ok(Some(Contour {
            segments: segs,
            closed: true,
        }));
    }
    // Start at the first on-curve point (an open contour's move point).
    let first = points.iter().position(on).unwrap_or(0);
    let order: Vec<&ContourPoint> = if open {
        points.iter().collect()
    } else {
        (0..n).map(|k| &points[(first + k) % n]).collect()
    };
    if open && order.last().is_some_and(|p| p.typ == PointType::OffCurve) {
        return Err(err(
            "off-curve points after the last point of an open contour".into(),
        ));
    }
    let mut segs = Vec::new();
    let mut at = pt(order[0]);
    let mut offs: Vec<DVec2> = Vec::new();
    let steps: Vec<&ContourPoint> = if open {
        order[1..].to_vec()
    } else {
        let mut v = order[1..].to_vec();
        v.push(order[0]);
        v
    };
    for (k, p) in steps.iter().enumerate() {
        let q = pt(p);
        match p.typ {
            PointType::OffCurve => {
                offs.push(q);
                continue;
            }
            PointType::Line | PointType::Move => {
                if !offs.is_empty() {
                    return Err(err(format!(
                        "point {k}: a line point after {} off-curve point(s)",
                        offs.len()
                    )));
                }
                if q != at {
                    segs.push(Segment::Line([at, q]));
                }
            }
            PointType::Curve => match offs.len() {
                0 => {
                    if q != at {
                        segs.push(Segment::Line([at, q]));
                    }
                }
                1 => segs.push(Segment::Quad([at, offs[0], q])),
                2 => segs.push(Segment::Cubic([at, offs[0], offs[1], q])),
                m => {
                    return Err(err(format!(
                        "point {k}: a curve point after {m} off-curve points (cubics have two)"
                    )));
                }
            },
            PointType::QCurve => {
                if offs.is_empty() {
                    if q != at {
                        segs.push(Segment::Line([at, q]));
                    }
                } else {
                    let mut start = at;
                    for j in 0..offs.len() {
                        let end = if j + 1 == offs.len() {
                            q
                        } else {
                            0.5 * (offs[j] + offs[j + 1])
                        };
                        segs.push(Segment::Quad([start, offs[j], end]));
                        start = end;
                    }
                }
            }
        }
        offs.clear();
        at = q;
    }
    if segs.is_empty() {
        return Ok(None);
    }
    Ok(Some(Contour {
        segments: segs,
        closed: !open,
    }))
}

fn affine(t: &norad::AffineTransform) -> DAffine2 {
    DAffine2::from_cols_array(&[
        t.x_scale, t.xy_scale, t.yx_scale, t.y_scale, t.x_offset, t.y_offset,
    ])
}

fn transformed(c: &Contour, m: &DAffine2) -> Contour {
    let map = |p: DVec2| m.transform_point2(p);
    Contour {
        segments: c
            .segments
            .iter()
            .map(|s| match s {
                Segment::Line(p) => Segment::Line(p.map(map)),
                Segment::Quad(p) => Segment::Quad(p.map(map)),
                Segment::Cubic(p) => Segment::Cubic(p.map(map)),
            })
            .collect(),
        closed: c.closed,
    }
}

fn collect(
    path: &Path,
    g: &norad::Glyph,
    layer: &norad::Layer,
    m: DAffine2,
    depth: usize,
    out: &mut Vec<Contour>,
) -> Result<(), FontError> {
    for (i, c) in g.contours.iter().enumerate() {
        if let Some(c) = contour_from_points(path, g.name(), i, &c.points)? {
            out.push(transformed(&c, &m));
        }
    }
    for comp in &g.components {
        if depth > 16 {
            return Err(FontError::Outline {
                path: path.to_path_buf(),
                glyph: g.name().to_string(),
                reason: "components nested more than 16 deep (a cycle?)".into(),
            });
        }
        let base = layer
            .get_glyph(&comp.base)
            .ok_or_else(|| FontError::Outline {
                path: path.to_path_buf(),
                glyph: g.name().to_string(),
                reason: format!("component of the missing glyph '{}'", comp.base),
            })?;
        collect(
            path,
            base,
            layer,
            m * affine(&comp.transform),
            depth + 1,
            out,
        )?;
    }
    Ok(())
}

/// A UFO glyph's outline, components flattened.
pub fn glyph_from_ufo(
    path: &Path,
    g: &norad::Glyph,
    layer: &norad::Layer,
) -> Result<Glyph, FontError> {
    let mut contours = Vec::new();
    collect(path, g, layer, DAffine2::IDENTITY, 0, &mut contours)?;
    Ok(Glyph {
        name: g.name().to_string(),
        chars: g.codepoints.iter().collect(),
        advance: g.width,
        contours,
    })
}

/// Writes the UFO to `out` without leaving a half-written one: it is saved into a fresh sibling
/// directory first, which then replaces `out` by renames (an existing `out` is moved aside and
/// removed only after the new one is in place). On an error nothing is left behind.
pub fn save_atomic(font: &norad::Font, out: &Path) -> Result<(), FontError> {
    let parent = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let name = out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out.ufo".into());
    let pid = std::process::id();
    let tmp = parent.join(format!(".{name}.tmp-{pid}"));
    let old = parent.join(format!(".{name}.old-{pid}"));
    let io = |source: std::io::Error| FontError::Io {
        path: out.to_path_buf(),
        source,
    };
    if tmp.exists() {
        std::fs::remove_dir_all(&tmp).map_err(io)?;
    }
    if let Err(e) = font.save(&tmp) {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(FontError::Ufo {
            path: out.to_path_buf(),
            reason: error_chain(&e),
        });
    }
    let had_old = out.exists();
    if had_old && let Err(e) = std::fs::rename(out, &old) {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(io(e));
    }
    if let Err(e) = std::fs::rename(&tmp, out) {
        if had_old {
            let _ = std::fs::rename(&old, out);
        }
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(io(e));
    }
    if had_old {
        if old.is_dir() {
            std::fs::remove_dir_all(&old).map_err(io)?;
        } else {
            std::fs::remove_file(&old).map_err(io)?;
        }
    }
    Ok(())
}

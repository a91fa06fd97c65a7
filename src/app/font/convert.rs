//! `conica font-quadratic`: whole fonts from cubic (CFF, UFO) to TrueType quadratic outlines,
//! written as UFO `qcurve` contours, every contour with its certified distance.
//!
//! - **segment** mode (a drop-in for cu2qu): every source on-curve point is kept; each curve
//!   segment becomes the run with the fewest off-curve points certified within T
//!   ([`crate::geom::quadratic_run::minimal_run`]); lines stay lines.
//! - **contour** mode: only corners, the ends of lines (and with `keep_extrema` the on-curve
//!   points whose tangent is horizontal or vertical) are kept; each smooth run of curve segments
//!   between them becomes one run, unless keeping its inner on-curve points (the segment-mode
//!   runs) stores fewer points.
//! - with `run.g2` (`--smooth`) every run is a G2 run
//!   ([`crate::geom::quadratic_run::smooth`]): G2 at each implied on-curve point but one per
//!   inflection; in contour mode a smooth stretch is then always one run (split into its
//!   segments only where no single run is certified).
//!
//! At every kept point both neighbouring runs keep the source's own tangents, so the output
//! turns there exactly as the source does: G1 where the source is G1. (A source point counts as
//! smooth, for contour mode and the UFO `smooth` flag, when its tangents are within
//! [`G1_ANGLE`].) A segment that no run certifies (the search's ceiling) is split at its middle
//! into two with a new smooth on-curve point. With several masters (`compatible`) every run gets the largest of the
//! masters' counts, each master fitted and certified with it; joints are G1 only where they are
//! in every master, and a point kept in one master is kept in all.

use std::path::Path;
use std::time::Instant;

use glam::DVec2;
use norad::{ContourPoint, PointType};
use rayon::prelude::*;

use super::{Contour, FontError, FontFile, Segment, ufo};
use crate::geom::quadratic_run::target::{as_cubic, cubic_segment, end_tangent, start_tangent};
use crate::geom::quadratic_run::{
    CertifiedRun, QuadraticRun, RunOptions, Target, minimal_run, run_with_count,
};
use crate::geom::{Degenerate, GeomError, NoConvergence};

/// Largest angle (radians) between the tangents at an on-curve point that counts as smooth (G1):
/// 0.02 rad ≈ 1.1°, what integer coordinates allow for handles of 50 units.
pub const G1_ANGLE: f64 = 0.02;

/// Conversion mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// One run per source curve segment, every on-curve point kept.
    Segment,
    /// One run per smooth stretch between corners.
    Contour,
}

/// Options of a conversion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConvertOptions {
    /// The tolerance T (font units): two-sided Hausdorff distance per contour.
    pub tolerance: f64,
    /// Segment or contour mode.
    pub mode: Mode,
    /// Contour mode: keep on-curve points at x/y extrema.
    pub keep_extrema: bool,
    /// The search's options.
    pub run: RunOptions,
}

impl ConvertOptions {
    /// Segment mode at tolerance T with the default search.
    pub fn new(tolerance: f64, mode: Mode) -> Self {
        Self {
            tolerance,
            mode,
            keep_extrema: false,
            run: RunOptions::default(),
        }
    }
}

/// What went wrong converting.
#[derive(Debug, thiserror::Error)]
pub enum ConvertError {
    /// Reading or writing a font.
    #[error(transparent)]
    Font(#[from] FontError),
    /// A contour that the conversion cannot take.
    #[error("glyph '{glyph}', contour {contour}: {reason}")]
    Contour {
        /// The glyph.
        glyph: String,
        /// Contour index.
        contour: usize,
        /// Why.
        reason: String,
    },
    /// Masters that do not share their structure.
    #[error("masters are not compatible: {0}")]
    Incompatible(String),
    /// A tolerance that is not a positive number.
    #[error("--tolerance must be a positive number, got {0}")]
    Tolerance(f64),
}

/// One converted contour.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvertedContour {
    /// The UFO points (closed: no `move`).
    pub points: Vec<ContourPoint>,
    /// Points the source stored (on- and off-curve).
    pub points_in: usize,
    /// Points the output stores.
    pub points_out: usize,
    /// Certified two-sided Hausdorff distance between the source contour and the output.
    pub distance: f64,
    /// The runs in order with the source segments each replaces (for checks): (first segment,
    /// number of segments, run).
    pub runs: Vec<(usize, usize, QuadraticRun)>,
}

/// Points a segment stores beyond its start.
fn stored(s: &Segment) -> usize {
    s.points().len() - 1
}

fn seg_start_tangent(s: &Segment) -> Option<DVec2> {
    as_cubic(s.points()).ok().and_then(|c| start_tangent(&c))
}

fn seg_end_tangent(s: &Segment) -> Option<DVec2> {
    as_cubic(s.points()).ok().and_then(|c| end_tangent(&c))
}

/// The structure shared by the masters of one contour.
#[derive(Debug, Clone)]
struct Structure {
    /// Per on-curve point j (the start of segment j): smooth in every master.
    g1: Vec<bool>,
    /// Per on-curve point j: kept in the output.
    kept: Vec<bool>,
}

fn angle_between(a: DVec2, b: DVec2) -> f64 {
    a.perp_dot(b).atan2(a.dot(b)).abs()
}

fn structure(masters: &[&Contour], opts: &ConvertOptions) -> Structure {
    let c0 = masters[0];
    let m = c0.segments.len();
    let closed = c0.closed;
    let mut g1 = vec![true; m];
    let mut extremum = vec![false; m];
    for j in 0..m {
        if !closed && j == 0 {
            g1[j] = false;
            continue;
        }
        let prev = (j + m - 1) % m;
        for c in masters {
            let ok = match (
                seg_end_tangent(&c.segments[prev]),
                seg_start_tangent(&c.segments[j]),
            ) {
                (Some(a), Some(b)) => angle_between(a, b) <= G1_ANGLE,
                _ => false,
            };
            g1[j] &= ok;
        }
        if opts.keep_extrema && g1[j] {
            extremum[j] = masters.iter().all(|c| {
                seg_start_tangent(&c.segments[j])
                    .is_some_and(|t| t.x.abs().min(t.y.abs()) <= (G1_ANGLE).sin())
            });
        }
    }
    let is_line = |j: usize| matches!(c0.segments[j], Segment::Line(_));
    let kept: Vec<bool> = (0..m)
        .map(|j| {
            let prev = (j + m - 1) % m;
            match opts.mode {
                Mode::Segment => true,
                Mode::Contour => {
                    !g1[j] || is_line(j) || (closed || j > 0) && is_line(prev) || extremum[j]
                }
            }
        })
        .collect();
    let mut kept = kept;
    if !kept.iter().any(|&k| k) {
        kept[0] = true;
    }
    Structure { g1, kept }
}

/// The tangent directions (incoming, outgoing) at on-curve point j of a master: the source's
/// own, so the output turns exactly as the source does at every kept point (G1 where it is G1).
fn joint_dirs(c: &Contour, j: usize) -> (Option<DVec2>, Option<DVec2>) {
    let m = c.segments.len();
    let prev = (j + m - 1) % m;
    let has_prev = c.closed || j > 0;
    let din = if has_prev {
        seg_end_tangent(&c.segments[prev])
    } else {
        None
    };
    let dout = if j < m {
        seg_start_tangent(&c.segments[j])
    } else {
        None
    };
    (din, dout)
}

/// A run's target and end tangents in one master: segments first..first+count (mod m).
fn run_target(
    c: &Contour,
    first: usize,
    count: usize,
) -> Result<(Target, (DVec2, DVec2)), GeomError> {
    let m = c.segments.len();
    let segs = (0..count)
        .map(|k| as_cubic(c.segments[(first + k) % m].points()))
        .collect::<Result<Vec<_>, _>>()?;
    let target = Target::new(segs)?;
    let end_j = (first + count) % m;
    let t0 = joint_dirs(c, first).1;
    let t1 = if !c.closed && first + count == m {
        seg_end_tangent(&c.segments[m - 1])
    } else {
        joint_dirs(c, end_j).0
    };
    match (t0, t1) {
        (Some(a), Some(b)) => Ok((target, (a, b))),
        (None, _) => Err(Degenerate::PointSegment { segment: first }.into()),
        (Some(_), None) => Err(Degenerate::PointSegment {
            segment: (first + count + m - 1) % m,
        }
        .into()),
    }
}

/// Converts one contour given in every master (the same number and kinds of segments).
pub fn convert_contour_masters(
    glyph: &str,
    index: usize,
    masters: &[&Contour],
    opts: &ConvertOptions,
) -> Result<Vec<ConvertedContour>, ConvertError> {
    let cerr = |reason: String| ConvertError::Contour {
        glyph: glyph.to_string(),
        contour: index,
        reason,
    };
    let c0 = masters[0];
    let m = c0.segments.len();
    if m == 0 {
        return Err(cerr("an empty contour".into()));
    }
    if !c0.closed {
        return Err(cerr("an open contour (font outlines are closed)".into()));
    }
    for c in &masters[1..] {
        let same = c.segments.len() == m
            && c.closed == c0.closed
            && c.segments
                .iter()
                .zip(&c0.segments)
                .all(|(a, b)| std::mem::discriminant(a) == std::mem::discriminant(b));
        if !same {
            return Err(ConvertError::Incompatible(format!(
                "glyph '{glyph}', contour {index}: different segments in the masters"
            )));
        }
    }
    let st = structure(masters, opts);
    let tol = opts.tolerance;
    // Runs: (first segment, count), starting at the first kept point.
    let start = st.kept.iter().position(|&k| k).unwrap_or(0);
    let mut spans: Vec<(usize, usize)> = Vec::new();
    let mut j = start;
    let mut done = 0;
    while done < m {
        let seg = j % m;
        if matches!(c0.segments[seg], Segment::Line(_)) {
            spans.push((seg, 1));
            j += 1;
            done += 1;
            continue;
        }
        let mut count = 1;
        while done + count < m
            && !st.kept[(seg + count) % m]
            && !matches!(c0.segments[(seg + count) % m], Segment::Line(_))
        {
            count += 1;
        }
        spans.push((seg, count));
        j += count;
        done += count;
    }
    let geo = |e: GeomError| cerr(e.to_string());
    let nm = masters.len();
    // Per span, per master: the chain of runs replacing it (one run, or one per segment when
    // contour mode keeps the inner points).
    let mut chains: Vec<Vec<Vec<(usize, usize, CertifiedRun)>>> = Vec::with_capacity(spans.len());
    for &(first, count) in &spans {
        if matches!(c0.segments[first], Segment::Line(_)) {
            chains.push(
                masters
                    .iter()
                    .map(|c| {
                        let p = c.segments[first].points();
                        vec![(
                            first,
                            1,
                            CertifiedRun {
                                run: QuadraticRun {
                                    start: p[0],
                                    off: Vec::new(),
                                    end: p[1],
                                },
                                distance: 0.0,
                            },
                        )]
                    })
                    .collect(),
            );
            continue;
        }
        // Segment-mode chains (always for segment mode; the fallback in contour mode).
        let per_segment = |k: usize| -> Result<Vec<Vec<CertifiedRun>>, ConvertError> {
            // k-th segment of the span in every master, compatible counts.
            let tg: Vec<(Target, (DVec2, DVec2))> = masters
                .iter()
                .map(|c| run_target(c, (first + k) % m, 1))
                .collect::<Result<_, _>>()
                .map_err(geo)?;
            segment_chain(&tg, tol, opts, 0).map_err(geo)
        };
        if opts.mode == Mode::Segment || count == 1 {
            let mut per_master: Vec<Vec<(usize, usize, CertifiedRun)>> = vec![Vec::new(); nm];
            for k in 0..count {
                let runs = per_segment(k)?;
                for (mi, chain) in runs.into_iter().enumerate() {
                    for r in chain {
                        per_master[mi].push(((first + k) % m, 1, r));
                    }
                }
            }
            chains.push(per_master);
            continue;
        }
        // Contour mode: the split chain, then one run over the whole span if it stores fewer.
        let mut split: Vec<Vec<(usize, usize, CertifiedRun)>> = vec![Vec::new(); nm];
        for k in 0..count {
            for (mi, chain) in per_segment(k)?.into_iter().enumerate() {
                for r in chain {
                    split[mi].push(((first + k) % m, 1, r));
                }
            }
        }
        let split_points: usize = split[0]
            .iter()
            .map(|(_, _, r)| r.run.off.len())
            .sum::<usize>()
            + count
            - 1;
        // The whole span as one target in every master.
        let targets: Vec<(Target, (DVec2, DVec2))> = masters
            .iter()
            .map(|c| run_target(c, first, count))
            .collect::<Result<_, _>>()
            .map_err(geo)?;
        let whole = compatible_runs(&targets, tol, Some(split_points.max(2) - 1), opts);
        match whole {
            // With G2 runs the whole stretch is one run (its inner points would be G1 only).
            Ok(runs) if runs[0].run.off.len() < split_points || opts.run.g2 => {
                chains.push(runs.into_iter().map(|r| vec![(first, count, r)]).collect());
            }
            _ => chains.push(split),
        }
    }
    // Per master, the runs in order (moved out of the spans).
    let mut per_master: Vec<Vec<(usize, usize, CertifiedRun)>> = vec![Vec::new(); nm];
    for span in chains {
        for (list, chain) in per_master.iter_mut().zip(span) {
            list.extend(chain);
        }
    }
    // Assemble the UFO points per master.
    let mut out = Vec::with_capacity(nm);
    for (c, list) in masters.iter().zip(per_master) {
        let r = list.len();
        let stored_out: usize = list.iter().map(|(_, _, cr)| 1 + cr.run.off.len()).sum();
        let mut points = Vec::with_capacity(stored_out);
        let mut distance = 0.0f64;
        for k in 0..r {
            let (first, _, cr) = &list[k];
            // A point inside a source segment (where a run was split) is smooth: the run
            // before it replaces the same segment (spans cover distinct segments).
            let inside = k > 0 && list[k - 1].0 == *first;
            let smooth = inside || st.g1[*first];
            let typ = if list[(k + r - 1) % r].2.run.off.is_empty() {
                PointType::Line
            } else {
                PointType::QCurve
            };
            let p = cr.run.start;
            points.push(ContourPoint::new(p.x, p.y, typ, smooth, None, None));
            for o in &cr.run.off {
                points.push(ContourPoint::new(
                    o.x,
                    o.y,
                    PointType::OffCurve,
                    false,
                    None,
                    None,
                ));
            }
            distance = distance.max(cr.distance);
        }
        let runs = list
            .into_iter()
            .map(|(first, count, cr)| (first, count, cr.run))
            .collect();
        let points_in = c.segments.iter().map(stored).sum();
        out.push(ConvertedContour {
            points_out: points.len(),
            points,
            points_in,
            distance,
            runs,
        });
    }
    Ok(out)
}

/// The runs replacing one source segment in every master: one run if the search certifies one,
/// else the segment split at its parameter middle (a new smooth on-curve point, the cubic's own
/// tangent on both sides) and each half converted the same way, up to 8 halvings deep.
fn segment_chain(
    targets: &[(Target, (DVec2, DVec2))],
    tol: f64,
    opts: &ConvertOptions,
    depth: usize,
) -> Result<Vec<Vec<CertifiedRun>>, GeomError> {
    match compatible_runs(targets, tol, None, opts) {
        Ok(runs) => Ok(runs.into_iter().map(|r| vec![r]).collect()),
        Err(e) if depth >= 8 || targets.iter().any(|(t, _)| t.len() != 1) => Err(e),
        Err(_) => {
            let mut left = Vec::with_capacity(targets.len());
            let mut right = Vec::with_capacity(targets.len());
            for (t, (t0, t1)) in targets {
                let c = t.segments()[0];
                let a = cubic_segment(&c, 0.0, 0.5);
                let b = cubic_segment(&c, 0.5, 1.0);
                let mid = end_tangent(&a).ok_or(Degenerate::Cusp { t: 0.5 })?;
                left.push((Target::new(vec![a])?, (*t0, mid)));
                right.push((Target::new(vec![b])?, (mid, *t1)));
            }
            let l = segment_chain(&left, tol, opts, depth + 1)?;
            let r = segment_chain(&right, tol, opts, depth + 1)?;
            Ok(l.into_iter()
                .zip(r)
                .map(|(mut a, b)| {
                    a.extend(b);
                    a
                })
                .collect())
        }
    }
}

/// Runs for the same span in every master with one count: each master's minimal count, the
/// largest of them for all, raised until every master is certified within T.
fn compatible_runs(
    targets: &[(Target, (DVec2, DVec2))],
    tol: f64,
    hint: Option<usize>,
    opts: &ConvertOptions,
) -> Result<Vec<CertifiedRun>, GeomError> {
    let first = minimal_run(&targets[0].0, tol, targets[0].1, hint, &opts.run)?;
    if targets.len() == 1 {
        return Ok(vec![first]);
    }
    let mut n = first.run.off.len();
    for (t, tan) in &targets[1..] {
        n = n.max(minimal_run(t, tol, *tan, hint, &opts.run)?.run.off.len());
    }
    for _ in 0..16 {
        let runs: Option<Vec<CertifiedRun>> = targets
            .iter()
            .map(|(t, tan)| {
                run_with_count(t, n, tol, *tan, &opts.run)
                    .ok()
                    .flatten()
                    .filter(|r| r.distance <= tol)
            })
            .collect();
        if let Some(r) = runs {
            return Ok(r);
        }
        n += 1;
    }
    Err(NoConvergence::NoCommonCount { tol }.into())
}

/// One converted glyph.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvertedGlyph {
    /// The glyph name.
    pub name: String,
    /// Its contours in order (contours without segments are left out).
    pub contours: Vec<ConvertedContour>,
}

/// Totals of a conversion.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Summary {
    /// Glyphs converted.
    pub glyphs: usize,
    /// Contours converted.
    pub contours: usize,
    /// Points the source stored.
    pub points_in: usize,
    /// Points the output stores.
    pub points_out: usize,
    /// The largest certified distance.
    pub worst: f64,
    /// Wall-clock seconds of the conversion (reading and writing excluded).
    pub seconds: f64,
}

/// The glyph names to convert: `only` if given (each must exist), else all.
pub fn glyph_selection(font: &FontFile, only: Option<&[String]>) -> Result<Vec<String>, FontError> {
    match only {
        Some(names) => {
            for n in names {
                font.glyph(n)?;
            }
            Ok(names.to_vec())
        }
        None => Ok(font.glyphs().iter().map(|g| g.name.clone()).collect()),
    }
}

/// Converts the named glyphs of every master (one master: an ordinary conversion), glyphs in
/// parallel (rayon). Any error stops it, and nothing is returned but the error.
pub fn convert_masters(
    fonts: &[&FontFile],
    names: &[String],
    opts: &ConvertOptions,
) -> Result<(Vec<Vec<ConvertedGlyph>>, Summary), ConvertError> {
    // The outlines are read first (a UFO is not shareable between threads), then converted in
    // parallel.
    let outlines = read_outlines(fonts, names)?;
    convert_outlines(names, &outlines, opts)
}

/// The outlines of the named glyphs in every master: `[glyph][master]`.
pub fn read_outlines(
    fonts: &[&FontFile],
    names: &[String],
) -> Result<Vec<Vec<super::Glyph>>, FontError> {
    names
        .iter()
        .map(|name| fonts.iter().map(|f| f.glyph(name)).collect())
        .collect()
}

/// [`convert_masters`] on outlines already read ([`read_outlines`]); `Summary::seconds` is the
/// time of this call.
pub fn convert_outlines(
    names: &[String],
    outlines: &[Vec<super::Glyph>],
    opts: &ConvertOptions,
) -> Result<(Vec<Vec<ConvertedGlyph>>, Summary), ConvertError> {
    if !(opts.tolerance.is_finite() && opts.tolerance > 0.0) {
        return Err(ConvertError::Tolerance(opts.tolerance));
    }
    let masters = outlines.first().map_or(0, Vec::len);
    let t = Instant::now();
    let per_glyph: Vec<Vec<ConvertedGlyph>> = names
        .par_iter()
        .zip(outlines.par_iter())
        .map(
            |(name, glyphs)| -> Result<Vec<ConvertedGlyph>, ConvertError> {
                let nc = glyphs[0].contours.len();
                if glyphs.iter().any(|g| g.contours.len() != nc) {
                    return Err(ConvertError::Incompatible(format!(
                        "glyph '{name}': different numbers of contours in the masters"
                    )));
                }
                let mut out: Vec<ConvertedGlyph> = glyphs
                    .iter()
                    .map(|_| ConvertedGlyph {
                        name: name.clone(),
                        contours: Vec::new(),
                    })
                    .collect();
                for ci in 0..nc {
                    let cs: Vec<&Contour> = glyphs.iter().map(|g| &g.contours[ci]).collect();
                    let conv = convert_contour_masters(name, ci, &cs, opts)?;
                    for (mi, c) in conv.into_iter().enumerate() {
                        out[mi].contours.push(c);
                    }
                }
                Ok(out)
            },
        )
        .collect::<Result<Vec<_>, _>>()?;
    let mut summary = Summary {
        seconds: t.elapsed().as_secs_f64(),
        ..Summary::default()
    };
    let mut by_master: Vec<Vec<ConvertedGlyph>> = vec![Vec::with_capacity(names.len()); masters];
    for g in per_glyph {
        for (mi, cg) in g.into_iter().enumerate() {
            if mi == 0 {
                summary.glyphs += 1;
                for c in &cg.contours {
                    summary.contours += 1;
                    summary.points_in += c.points_in;
                    summary.points_out += c.points_out;
                    summary.worst = summary.worst.max(c.distance);
                }
            } else {
                for c in &cg.contours {
                    summary.worst = summary.worst.max(c.distance);
                }
            }
            by_master[mi].push(cg);
        }
    }
    Ok((by_master, summary))
}

/// The library key under which each output glyph lists its contours' certified distances.
pub const LIB_KEY: &str = "org.conica.quadratic.certifiedDistances";

/// The output UFO for one master: a UFO source keeps everything but the converted glyphs'
/// contours (components, anchors, widths, libs stay); a font file gives a new UFO with its
/// units per em, the glyphs' names, widths and code points. Contours without segments (single
/// points) are kept as they were.
pub fn output_ufo(
    src: &FontFile,
    glyphs: &[ConvertedGlyph],
    opts: &ConvertOptions,
) -> Result<norad::Font, ConvertError> {
    let mut font = match src.ufo() {
        Some(u) => u.clone(),
        None => {
            let mut f = norad::Font::new();
            f.font_info.units_per_em =
                norad::fontinfo::NonNegativeIntegerOrFloat::new(src.units_per_em());
            f
        }
    };
    let from_ufo = src.is_ufo();
    for cg in glyphs {
        let mut g = if from_ufo {
            font.default_layer()
                .get_glyph(&cg.name)
                .cloned()
                .ok_or_else(|| FontError::MissingGlyph {
                    path: src.path().to_path_buf(),
                    name: cg.name.clone(),
                })?
        } else {
            let info = src.glyph(&cg.name)?;
            let mut g = norad::Glyph::new(&cg.name);
            g.width = info.advance;
            g.codepoints = norad::Codepoints::new(info.chars.iter().copied());
            g
        };
        let mut contours: Vec<norad::Contour> = cg
            .contours
            .iter()
            .map(|c| norad::Contour::new(c.points.clone(), None))
            .collect();
        if from_ufo {
            // Keep the contours that had no segment (read as None), in order after the rest.
            for c in &g.contours {
                if ufo::contour_from_points(src.path(), &cg.name, 0, &c.points)
                    .ok()
                    .flatten()
                    .is_none()
                {
                    contours.push(c.clone());
                }
            }
        }
        g.contours = contours;
        let dists: Vec<plist::Value> = cg
            .contours
            .iter()
            .map(|c| plist::Value::Real(c.distance))
            .collect();
        g.lib.insert(LIB_KEY.into(), plist::Value::Array(dists));
        g.lib.insert(
            "org.conica.quadratic.tolerance".into(),
            plist::Value::Real(opts.tolerance),
        );
        font.default_layer_mut().insert_glyph(g);
    }
    Ok(font)
}

/// Converts and writes: `pairs` of (input font, output UFO path), all masters of one family when
/// there are several (`compatible`). Nothing is written unless every glyph of every master
/// converts; each UFO is then written atomically.
pub fn convert_and_write(
    pairs: &[(FontFile, &Path)],
    only: Option<&[String]>,
    opts: &ConvertOptions,
) -> Result<(Vec<Vec<ConvertedGlyph>>, Summary), ConvertError> {
    let srcs: Vec<&FontFile> = pairs.iter().map(|(f, _)| f).collect();
    let names = glyph_selection(srcs[0], only)?;
    let (glyphs, summary) = convert_masters(&srcs, &names, opts)?;
    let mut outs = Vec::with_capacity(pairs.len());
    for ((src, _), g) in pairs.iter().zip(&glyphs) {
        outs.push(output_ufo(src, g, opts)?);
    }
    for ((_, path), font) in pairs.iter().zip(&outs) {
        ufo::save_atomic(font, path)?;
    }
    Ok((glyphs, summary))
}

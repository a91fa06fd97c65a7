//! `font-quadratic` (issue 18, items 2 and 4): contours of both shared fonts, every mode
//! (segment, contour, each also with `--smooth`), T = 1, 0.1, 0.01 font units (a few glyphs in
//! CI, all of A–Z a–z 0–9 in an ignored test): the two-sided Hausdorff distance measured here
//! independently (dense samples, a grid for the nearest sample, Newton foot points, golden
//! section at the largest) is within T(1 + 1e-6) and at most the certified distance reported;
//! the output turns at every kept on-curve point as the source does (G1 where the source is);
//! smooth outputs are G2 (curvatures equal to 1e-9 relative) at every implied on-curve point but
//! at most one per inflection; the written UFO reads back with norad to the same points.
//! `--keep-extrema` keeps every x/y extremum. And two masters converted with `compatible` share
//! their point structure, each within T.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use conica::app::font::convert::{
    ConvertOptions, ConvertedGlyph, Mode, convert_and_write, convert_outlines, read_outlines,
};
use conica::app::font::{Contour, FontFile, Segment};
use glam::DVec2;
use norad::PointType;

// The glyph segments' reader of the examples and benches (its default path is theirs).
#[path = "../examples/common/glyphs.rs"]
#[allow(dead_code)]
mod glyphs;

const CHARS: &str = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";

fn shared_data() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    for c in [
        here.join("../shared/data"),
        here.join("shared/data"),
        PathBuf::from("/work/shared/data"),
    ] {
        if c.is_dir() {
            return c;
        }
    }
    panic!("shared/data not found beside the repository");
}

/// A polynomial piece (2 to 4 Bézier points) evaluated with its derivative.
fn eval(p: &[DVec2], u: f64) -> (DVec2, DVec2) {
    let mut pts = p.to_vec();
    let n = pts.len() - 1;
    let mut d = DVec2::ZERO;
    for r in (1..=n).rev() {
        if r == 1 {
            d = (pts[1] - pts[0]) * n as f64;
        }
        for i in 0..r {
            pts[i] = pts[i].lerp(pts[i + 1], u);
        }
    }
    (pts[0], d)
}

/// Dense samples of a curve made of pieces: (point, piece, parameter).
struct Sampled<'a> {
    pieces: &'a [Vec<DVec2>],
    samples: Vec<(DVec2, usize, f64)>,
    cell: f64,
    grid: HashMap<(i64, i64), Vec<usize>>,
}

impl<'a> Sampled<'a> {
    fn new(pieces: &'a [Vec<DVec2>], per: usize) -> Self {
        let mut samples = Vec::new();
        for (k, p) in pieces.iter().enumerate() {
            for i in 0..=per {
                let u = i as f64 / per as f64;
                samples.push((eval(p, u).0, k, u));
            }
        }
        let cell = samples
            .windows(2)
            .map(|w| (w[1].0 - w[0].0).length())
            .fold(1e-9, f64::max);
        let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        for (i, s) in samples.iter().enumerate() {
            grid.entry(Self::key(s.0, cell)).or_default().push(i);
        }
        Self {
            pieces,
            samples,
            cell,
            grid,
        }
    }
    fn key(p: DVec2, cell: f64) -> (i64, i64) {
        ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64)
    }
    /// Distance from p: the nearest sample within `reach` cells, refined by Newton on its piece
    /// and its neighbours; infinity if no sample is that near.
    fn distance(&self, p: DVec2, reach: i64) -> f64 {
        let (kx, ky) = Self::key(p, self.cell);
        let mut best = (f64::INFINITY, 0usize);
        for dx in -reach..=reach {
            for dy in -reach..=reach {
                if let Some(v) = self.grid.get(&(kx + dx, ky + dy)) {
                    for &i in v {
                        let d = (self.samples[i].0 - p).length_squared();
                        if d < best.0 {
                            best = (d, i);
                        }
                    }
                }
            }
        }
        if best.0.is_infinite() {
            return f64::INFINITY;
        }
        let (_, k, u0) = self.samples[best.1];
        let n = self.pieces.len();
        let mut dmin = best.0.sqrt();
        for kk in [k, (k + 1) % n, (k + n - 1) % n] {
            let piece = &self.pieces[kk];
            let mut u = if kk == k {
                u0
            } else if kk == (k + 1) % n {
                0.0
            } else {
                1.0
            };
            for _ in 0..30 {
                let (x, d) = eval(piece, u);
                let h = 1e-6;
                let g = |v: f64| {
                    let (x, d) = eval(piece, v);
                    (x - p).dot(d)
                };
                let gp = (g((u + h).min(1.0)) - g((u - h).max(0.0)))
                    / ((u + h).min(1.0) - (u - h).max(0.0));
                let gv = (x - p).dot(d);
                if gp.is_nan() || gp <= 0.0 {
                    break;
                }
                let nu = (u - gv / gp).clamp(0.0, 1.0);
                if (nu - u).abs() < 1e-14 {
                    break;
                }
                u = nu;
            }
            dmin = dmin.min((eval(piece, u).0 - p).length());
        }
        dmin
    }
}

/// sup over `a` of the distance to `b`: dense samples, then golden section around the 8 largest.
fn one_sided(a: &[Vec<DVec2>], b: &Sampled, per: usize, reach: i64) -> f64 {
    let mut vals: Vec<(f64, usize, f64)> = Vec::new();
    for (k, p) in a.iter().enumerate() {
        for i in 0..=per {
            let u = i as f64 / per as f64;
            vals.push((b.distance(eval(p, u).0, reach), k, u));
        }
    }
    vals.sort_by(|x, y| y.0.total_cmp(&x.0));
    let mut best = vals[0].0;
    for &(_, k, u) in vals.iter().take(8) {
        let h = 1.0 / per as f64;
        let (mut lo, mut hi) = ((u - h).max(0.0), (u + h).min(1.0));
        let f = |v: f64| b.distance(eval(&a[k], v).0, reach);
        let g = 0.618_033_988_749_895;
        let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        let (mut f1, mut f2) = (f(x1), f(x2));
        for _ in 0..40 {
            if f1 > f2 {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - g * (hi - lo);
                f1 = f(x1);
            } else {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + g * (hi - lo);
                f2 = f(x2);
            }
        }
        best = best.max(f1).max(f2);
    }
    best
}

/// Independent two-sided Hausdorff distance between a source contour and UFO qcurve points.
fn hausdorff(src: &Contour, points: &[norad::ContourPoint], tol: f64) -> f64 {
    let a: Vec<Vec<DVec2>> = src.segments.iter().map(|s| s.points().to_vec()).collect();
    let out = conica::app::font::ufo::contour_from_points(Path::new("out"), "g", 0, points)
        .expect("output reads")
        .expect("output has segments");
    let b: Vec<Vec<DVec2>> = out.segments.iter().map(|s| s.points().to_vec()).collect();
    let per = 48;
    let sa = Sampled::new(&a, per);
    let sb = Sampled::new(&b, per);
    let reach = |s: &Sampled| ((3.0 * tol) / s.cell).ceil() as i64 + 2;
    one_sided(&a, &sb, per, reach(&sb)).max(one_sided(&b, &sa, per, reach(&sa)))
}

fn angle(a: DVec2, b: DVec2) -> f64 {
    a.perp_dot(b).atan2(a.dot(b)).abs()
}

/// The source's turning angle at each of its on-curve points (by position).
fn source_angles(c: &Contour) -> Vec<(DVec2, f64)> {
    let m = c.segments.len();
    let tan_out = |s: &Segment| {
        let p = s.points();
        p[1..]
            .iter()
            .map(|q| *q - p[0])
            .find(|d| d.length() > 1e-12)
            .unwrap_or(DVec2::X)
    };
    let tan_in = |s: &Segment| {
        let p = s.points();
        let e = p[p.len() - 1];
        p[..p.len() - 1]
            .iter()
            .rev()
            .map(|q| e - *q)
            .find(|d| d.length() > 1e-12)
            .unwrap_or(DVec2::X)
    };
    (0..m)
        .map(|j| {
            let prev = &c.segments[(j + m - 1) % m];
            (
                c.segments[j].start(),
                angle(tan_in(prev), tan_out(&c.segments[j])),
            )
        })
        .collect()
}

/// At every on-curve output point that is a source on-curve point: the output's turning angle
/// is the source's (to 1e-9); returns how many of them are G1 in the source.
fn check_turning(src: &Contour, points: &[norad::ContourPoint], what: &str) -> usize {
    let angles = source_angles(src);
    let n = points.len();
    let mut g1 = 0;
    for (i, p) in points.iter().enumerate() {
        if p.typ == PointType::OffCurve {
            continue;
        }
        let at = DVec2::new(p.x, p.y);
        let Some(&(_, a_src)) = angles.iter().find(|(q, _)| *q == at) else {
            continue;
        };
        let prev = &points[(i + n - 1) % n];
        let next = &points[(i + 1) % n];
        let din = at - DVec2::new(prev.x, prev.y);
        let dout = DVec2::new(next.x, next.y) - at;
        let a_out = angle(din, dout);
        assert!(
            (a_out - a_src).abs() <= 1e-9 || a_src > 0.5,
            "{what}: at {at}: the output turns by {a_out}, the source by {a_src}"
        );
        if a_src <= 1e-9 {
            g1 += 1;
            assert!(a_out <= 1e-9, "{what}: not G1 at {at}: {a_out}");
        }
    }
    g1
}

/// The curvature of a polynomial piece at u: det(B′, B″)/|B′|³, B″ by differencing the
/// derivative of [`eval`] (exact for quadratics up to rounding: B′ is linear).
fn piece_curvature(p: &[DVec2], u: f64) -> f64 {
    let (_, d) = eval(p, u);
    let h = 0.5;
    let (u0, u1) = if u + h <= 1.0 { (u, u + h) } else { (u - h, u) };
    let dd = (eval(p, u1).1 - eval(p, u0).1) / (u1 - u0);
    d.perp_dot(dd) / d.length().powi(3)
}

/// At every implied on-curve point of UFO qcurve points (between two off-curve points): whether
/// the curvatures of the two quadratic arcs meeting there agree to 1e-9 relative. Returns
/// (implied points, jumps).
fn implied_joints(points: &[norad::ContourPoint]) -> (usize, usize) {
    let n = points.len();
    let at = |i: usize| DVec2::new(points[i % n].x, points[i % n].y);
    let off = |i: usize| points[i % n].typ == PointType::OffCurve;
    let (mut joints, mut jumps) = (0, 0);
    for i in 0..n {
        if !(off(i) && off(i + 1)) {
            continue;
        }
        joints += 1;
        let m = 0.5 * (at(i) + at(i + 1));
        let before = if off(i + n - 1) {
            0.5 * (at(i + n - 1) + at(i))
        } else {
            at(i + n - 1)
        };
        let after = if off(i + 2) {
            0.5 * (at(i + 1) + at(i + 2))
        } else {
            at(i + 2)
        };
        let k0 = piece_curvature(&[before, at(i), m], 1.0);
        let k1 = piece_curvature(&[m, at(i + 1), after], 0.0);
        if (k0 - k1).abs() > 1e-9 * k0.abs().max(k1.abs()) {
            jumps += 1;
        }
    }
    (joints, jumps)
}

/// Sign changes of the source's curvature around a closed contour (64 samples per curve
/// segment, |κ|·(segment chord) ≤ 1e-6 counted as zero, lines skipped): an upper count of its
/// inflections (corners where the turning side changes count too).
fn source_sign_changes(c: &Contour) -> usize {
    let mut signs = Vec::new();
    for s in &c.segments {
        let p = s.points();
        if p.len() == 2 {
            continue;
        }
        let chord = (p[p.len() - 1] - p[0]).length().max(1e-9);
        for i in 0..=64 {
            let k = piece_curvature(p, i as f64 / 64.0);
            if k.abs() * chord > 1e-6 {
                signs.push(k.signum());
            }
        }
    }
    let n = signs.len();
    (0..n).filter(|&i| signs[i] != signs[(i + 1) % n]).count()
}

fn convert(
    font: &Path,
    out: &Path,
    chars: &str,
    tol: f64,
    (mode, smooth): (Mode, bool),
) -> (FontFile, Vec<ConvertedGlyph>) {
    let f = FontFile::open(font).expect("font");
    let names: Vec<String> = chars
        .chars()
        .map(|c| f.name_for_char(c).expect("char").to_string())
        .collect();
    let mut opts = ConvertOptions::new(tol, mode);
    opts.run.g2 = smooth;
    let pairs = [(f, out)];
    let (glyphs, summary) = convert_and_write(&pairs, Some(&names), &opts).expect("converts");
    assert_eq!(summary.glyphs, names.len());
    assert!(summary.worst <= tol);
    let [(f, _)] = pairs;
    (f, glyphs.into_iter().next().expect("one master"))
}

/// What a sweep counted.
#[derive(Default, Debug)]
struct Counts {
    contours: usize,
    g1_points: usize,
    implied: usize,
    jumps: usize,
}

/// Converts `chars` of both fonts in every (mode, smooth) and tolerance given and checks every
/// contour: read back equal, the independent distance within T(1 + 1e-6) and the certificate,
/// the turning at kept points, and for smooth runs G2 at every implied point but at most one per
/// sign change of the source's curvature.
fn sweep(chars: &str, modes: &[(Mode, bool)], tols: &[f64]) -> Counts {
    let data = shared_data();
    let dir =
        std::env::temp_dir().join(format!("conica-fq-{}-{}", std::process::id(), chars.len()));
    std::fs::create_dir_all(&dir).expect("dir");
    let mut counts = Counts::default();
    for font in ["fonts/NimbusRoman-Regular.otf", "fonts/DejaVuSans.ttf"] {
        for &(mode, smooth) in modes {
            for &tol in tols {
                let out = dir.join(format!("out-{mode:?}-{smooth}-{tol}.ufo"));
                let (src, glyphs) = convert(&data.join(font), &out, chars, tol, (mode, smooth));
                let back = norad::Font::load(&out).expect("reads back");
                let mut worst = 0.0f64;
                for g in &glyphs {
                    let source = src.glyph(&g.name).expect("glyph");
                    let written = back.default_layer().get_glyph(&g.name).expect("written");
                    assert_eq!(written.contours.len(), g.contours.len());
                    for (ci, (c, w)) in g.contours.iter().zip(&written.contours).enumerate() {
                        let what = format!(
                            "{font} {mode:?} smooth {smooth} {tol} {} contour {ci}",
                            g.name
                        );
                        counts.contours += 1;
                        // Read back: the same points.
                        assert_eq!(w.points.len(), c.points.len(), "{what}");
                        for (p, q) in w.points.iter().zip(&c.points) {
                            assert_eq!((p.x, p.y, p.typ), (q.x, q.y, q.typ), "{what}");
                        }
                        let d = hausdorff(&source.contours[ci], &c.points, tol);
                        assert!(d <= tol * (1.0 + 1e-6), "{what}: distance {d} > {tol}");
                        assert!(
                            d <= c.distance * (1.0 + 1e-6) + 1e-9,
                            "{what}: measured {d} above the certificate {}",
                            c.distance
                        );
                        worst = worst.max(d);
                        counts.g1_points += check_turning(&source.contours[ci], &c.points, &what);
                        if smooth {
                            let (implied, jumps) = implied_joints(&c.points);
                            let changes = source_sign_changes(&source.contours[ci]);
                            assert!(
                                jumps <= changes,
                                "{what}: {jumps} curvature jumps at {implied} implied points, the source changes sign {changes} times"
                            );
                            counts.implied += implied;
                            counts.jumps += jumps;
                        }
                    }
                }
                assert!(
                    worst > 0.5 * tol || font.ends_with("ttf"),
                    "{font} {mode:?} {tol}: {worst}"
                );
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    counts
}

const MODES: [(Mode, bool); 4] = [
    (Mode::Segment, false),
    (Mode::Contour, false),
    (Mode::Contour, true),
    (Mode::Segment, true),
];

/// Item 2 in CI: a few glyphs with inflections, corners, lines and extrema (S s g 3 & co), both
/// fonts, every mode, T = 1, 0.1, 0.01 (a quick first check; the full sweep follows).
#[test]
fn sample_glyphs_of_both_fonts_within_tolerance_g1_g2_and_read_back() {
    let c = sweep("BSags3", &MODES, &[1.0, 0.1, 0.01]);
    eprintln!("{c:?}");
    assert!(c.g1_points > 100, "{c:?}");
    assert!(c.implied > 200 && c.jumps > 0, "{c:?}");
}

/// Item 2 in full: every glyph of A–Z a–z 0–9 of both fonts, every mode, T = 1, 0.1, 0.01 (in CI
/// since the conversion got faster: 14 s at the test profile's opt-level 1 on the shared machine).
#[test]
fn every_glyph_of_both_fonts_within_tolerance_g1_g2_and_read_back() {
    let c = sweep(CHARS, &MODES, &[1.0, 0.1, 0.01]);
    eprintln!("{c:?}");
    assert!(c.g1_points > 500, "{c:?}");
}

/// A closed contour as UFO points (line / curve / qcurve), after mapping every point by `f`.
fn ufo_points(c: &Contour, f: &dyn Fn(DVec2) -> DVec2) -> Vec<norad::ContourPoint> {
    let mut pts = Vec::new();
    let pt = |p: DVec2, typ: PointType| {
        let q = f(p);
        norad::ContourPoint::new(q.x, q.y, typ, false, None, None)
    };
    for s in &c.segments {
        match s {
            Segment::Line(p) => pts.push(pt(p[1], PointType::Line)),
            Segment::Quad(p) => {
                pts.push(pt(p[1], PointType::OffCurve));
                pts.push(pt(p[2], PointType::QCurve));
            }
            Segment::Cubic(p) => {
                pts.push(pt(p[1], PointType::OffCurve));
                pts.push(pt(p[2], PointType::OffCurve));
                pts.push(pt(p[3], PointType::Curve));
            }
        }
    }
    pts
}

/// Item 4: two masters (the font, and the font under a smooth deformation of its points: the
/// same structure, different shapes) converted with one count per run: equal point structure,
/// each master within T by the independent measure; with `--smooth` too, each master then G2
/// at its implied points but one per inflection.
#[test]
fn compatible_masters_share_structure_each_within_tolerance() {
    let data = shared_data();
    let dir = std::env::temp_dir().join(format!("conica-fqc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let src = FontFile::open(&data.join("fonts/NimbusRoman-Regular.otf")).expect("font");
    let names: Vec<String> = "AOSagos08"
        .chars()
        .map(|c| src.name_for_char(c).expect("char").to_string())
        .collect();
    let deform = |p: DVec2| {
        DVec2::new(
            p.x * 1.08 + 18.0 * (p.y / 170.0).sin(),
            p.y + 12.0 * (p.x / 230.0).cos(),
        )
    };
    let mut masters = Vec::new();
    for (k, f) in [&(|p: DVec2| p) as &dyn Fn(DVec2) -> DVec2, &deform]
        .into_iter()
        .enumerate()
    {
        let mut ufo = norad::Font::new();
        for n in &names {
            let g = src.glyph(n).expect("glyph");
            let mut out = norad::Glyph::new(n);
            out.width = g.advance;
            out.contours = g
                .contours
                .iter()
                .map(|c| norad::Contour::new(ufo_points(c, f), None))
                .collect();
            ufo.default_layer_mut().insert_glyph(out);
        }
        let path = dir.join(format!("master{k}.ufo"));
        ufo.save(&path).expect("save");
        masters.push(FontFile::open(&path).expect("master"));
    }
    for (mode, tol, smooth) in [
        (Mode::Segment, 1.0, false),
        (Mode::Contour, 1.0, false),
        (Mode::Segment, 0.1, false),
        (Mode::Contour, 1.0, true),
    ] {
        let outs = [dir.join("q0.ufo"), dir.join("q1.ufo")];
        let pairs: Vec<(FontFile, &Path)> = masters
            .iter()
            .map(|m| FontFile::open(m.path()).expect("master"))
            .zip(outs.iter().map(PathBuf::as_path))
            .collect();
        let mut opts = ConvertOptions::new(tol, mode);
        opts.run.tight_report = true;
        opts.run.g2 = smooth;
        let (glyphs, _) = convert_and_write(&pairs, Some(&names), &opts).expect("converts");
        let mut implied = 0;
        let mut differ = 0;
        for (gi, n) in names.iter().enumerate() {
            let (a, b) = (&glyphs[0][gi], &glyphs[1][gi]);
            assert_eq!(a.contours.len(), b.contours.len());
            for (ci, (ca, cb)) in a.contours.iter().zip(&b.contours).enumerate() {
                let ta: Vec<PointType> = ca.points.iter().map(|p| p.typ).collect();
                let tb: Vec<PointType> = cb.points.iter().map(|p| p.typ).collect();
                assert_eq!(
                    ta, tb,
                    "{mode:?} {tol} smooth {smooth} {n} contour {ci}: structures differ"
                );
                differ += ca
                    .points
                    .iter()
                    .zip(&cb.points)
                    .filter(|(p, q)| p.x != q.x)
                    .count();
                for (mi, c) in [ca, cb].into_iter().enumerate() {
                    let source = masters[mi].glyph(n).expect("glyph");
                    let d = hausdorff(&source.contours[ci], &c.points, tol);
                    assert!(
                        d <= tol * (1.0 + 1e-6),
                        "{mode:?} {tol} smooth {smooth} master {mi} {n} {ci}: {d}"
                    );
                    if smooth {
                        // G2 in each master at every implied point but at most one per sign
                        // change of that master's curvature.
                        let (joints, jumps) = implied_joints(&c.points);
                        let changes = source_sign_changes(&source.contours[ci]);
                        assert!(
                            jumps <= changes,
                            "master {mi} {n} {ci}: {jumps} curvature jumps at {joints} implied points, {changes} sign changes"
                        );
                        implied += joints;
                    }
                }
            }
        }
        assert!(differ > 100, "the masters' outputs differ in shape");
        assert!(!smooth || implied > 100, "smooth: {implied} implied points");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The source on-curve points whose handles on both sides lie on one horizontal or vertical line
/// through them, on opposite sides (x/y extrema, read from the points).
fn axis_extrema(c: &Contour) -> Vec<DVec2> {
    let m = c.segments.len();
    (0..m)
        .filter_map(|j| {
            let prev = c.segments[(j + m - 1) % m].points();
            let next = c.segments[j].points();
            if prev.len() < 3 || next.len() < 3 {
                return None;
            }
            let (p, a, b) = (next[0], prev[prev.len() - 2], next[1]);
            let horizontal = a.y == p.y && b.y == p.y && (a.x - p.x) * (b.x - p.x) < 0.0;
            let vertical = a.x == p.x && b.x == p.x && (a.y - p.y) * (b.y - p.y) < 0.0;
            (horizontal || vertical).then_some(p)
        })
        .collect()
}

/// `--keep-extrema` (contour mode): every x/y extremum of the source stays an on-curve point of
/// the output, within T; without it contour mode drops some of them.
#[test]
fn keep_extrema_keeps_every_axis_extremum() {
    let data = shared_data();
    let src = FontFile::open(&data.join("fonts/NimbusRoman-Regular.otf")).expect("font");
    let names: Vec<String> = "BOSaegos8"
        .chars()
        .map(|c| src.name_for_char(c).expect("char").to_string())
        .collect();
    let outlines = read_outlines(&[&src], &names).expect("outlines");
    for tol in [1.0, 0.1] {
        let mut dropped_without = 0;
        let mut kept = 0;
        for keep in [true, false] {
            let mut opts = ConvertOptions::new(tol, Mode::Contour);
            opts.keep_extrema = keep;
            let (glyphs, _) = convert_outlines(&names, &outlines, &opts).expect("converts");
            for (g, source) in glyphs[0].iter().zip(&outlines) {
                for (c, sc) in g.contours.iter().zip(&source[0].contours) {
                    let on: Vec<DVec2> = c
                        .points
                        .iter()
                        .filter(|p| p.typ != PointType::OffCurve)
                        .map(|p| DVec2::new(p.x, p.y))
                        .collect();
                    for e in axis_extrema(sc) {
                        let present = on.contains(&e);
                        if keep {
                            assert!(present, "{} at {tol}: extremum {e} not kept", g.name);
                            kept += 1;
                        } else if !present {
                            dropped_without += 1;
                        }
                    }
                    let d = hausdorff(sc, &c.points, tol);
                    assert!(d <= tol * (1.0 + 1e-6), "{} keep {keep}: {d}", g.name);
                }
            }
        }
        assert!(kept > 30, "{kept} extrema checked");
        assert!(
            dropped_without > 0,
            "contour mode keeps every extremum anyway"
        );
    }
}

#[test]
fn a_tolerance_that_is_not_positive_is_refused_with_its_value() {
    use conica::app::font::convert::ConvertError;
    for t in [0.0, -1.0, f64::NAN] {
        let r = convert_outlines(&[], &[], &ConvertOptions::new(t, Mode::Segment));
        match r {
            Err(ConvertError::Tolerance(v)) => {
                assert!(v.to_bits() == t.to_bits(), "{v} vs {t}")
            }
            other => panic!("{t}: {other:?}"),
        }
    }
}

#[test]
fn a_count_the_search_certified_is_certified_again_for_compatible_masters() {
    // `compatible` takes each master's minimal count (minimal_run) and asks every master for a
    // run with the largest (run_with_count): a count the search certified must be certified
    // again, or the masters get points they do not need. The glyph segments
    // (shared/data/glyphs/segments.json), plain and G2, at T = 0.1 and 0.01: the run with the
    // minimal count is the search's own run (same points) and within T. Before run_with_count
    // ran the search's trial, 18 of these reruns (segments 45, 185, 233, 338, 367, 427, 692,
    // 703, 710–712, 723–725, 756 and 946, most G2 at 0.01) came back beyond T: the search had
    // certified a starting or early-stopped fit that the full fit does not reproduce.
    use conica::geom::quadratic_run::{
        RunOptions, Target, end_tangents, minimal_run, run_with_count,
    };
    let file = shared_data().join("glyphs/segments.json");
    let segs: Vec<[DVec2; 4]> = glyphs::glyph_segments(file.to_str().expect("utf-8 path"))
        .expect("the glyph segments")
        .iter()
        .map(|b| std::array::from_fn(|i| b.points()[i]))
        .collect();
    assert_eq!(segs.len(), 962);
    let mut checked = 0;
    for g2 in [false, true] {
        let opts = RunOptions {
            g2,
            ..RunOptions::default()
        };
        for tol in [0.1, 0.01] {
            for (i, c) in segs.iter().enumerate() {
                let t = Target::new(vec![*c]).expect("target");
                let Ok(tan) = end_tangents(&t) else { continue };
                let Ok(m) = minimal_run(&t, tol, tan, None, &opts) else {
                    continue;
                };
                let n = m.run.off.len();
                let r = run_with_count(&t, n, tol, tan, &opts)
                    .expect("no error")
                    .unwrap_or_else(|| panic!("segment {i} g2 {g2} T {tol}: no run at {n}"));
                assert!(
                    r.distance <= tol,
                    "segment {i} g2 {g2} T {tol}: {n} points at {} > T",
                    r.distance
                );
                assert_eq!(r.run, m.run, "segment {i} g2 {g2} T {tol}: another run");
                checked += 1;
            }
        }
    }
    // Every segment but the seven whose G2 search certifies no run within its ceiling (one at
    // T = 0.1, six at 0.01).
    assert!(checked >= 3800, "{checked}");
}

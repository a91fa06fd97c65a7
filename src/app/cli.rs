//! The command line: `conica info`, `conica polyline`, … Every subcommand takes one input curve:
//! `--bezier "x0,y0 x1,y1 …"`, `--expr "X(t); Y(t)" --range A,B`, or a file with `--curve N`.
//! Errors go to stderr with a non-zero exit code; no input makes it panic.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, Parser, Subcommand};
use glam::DVec2;
use serde_json::json;

use crate::app::document::{CurveItem, Document, FitKind};
use crate::app::layers::{LayerKind, build_layers, fit_curve, parse_layers};
use crate::app::project::read_project;
use crate::app::svg_export::{ExportOptions, Geometry, Layer, export_svg};
use crate::app::svg_import::{ImportOptions, import_svg_file};
use crate::app::{fileio, font, numfmt::Precision};
use crate::geom::aal::{AalParams, AalPolyline, SamplingMode, affine_arc_length_polyline};
use crate::geom::conic_spline::ConicSpline;
use crate::geom::critical::{
    cusps, inflections, is_straight, sextactic_points, straight_stretches,
};
use crate::geom::formula::FormulaCurve;
use crate::geom::invariants::{
    DEFAULT_ACCURACY, affine_arc_length, arc_length, total_affine_arc_length,
};
use crate::geom::{AnyCurve, Bezier, ParamCurve};

/// Conica: affine differential geometry of plane curves.
#[derive(Debug, Parser)]
#[command(name = "conica", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// A project or SVG file to open in the editor.
    file: Option<std::path::PathBuf>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Degree/kind, Euclidean and affine length, inflections, sextactic points and cusps.
    Info {
        #[command(flatten)]
        input: InputArgs,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// The affine arc length polyline of the curve (Käferböck section 4).
    Polyline {
        #[command(flatten)]
        input: InputArgs,
        /// Number of edges n (vertices x_0..x_n).
        #[arg(short = 'n', long = "edges", default_value_t = 60)]
        edges: usize,
        /// Samples |p| of the parabolic replacement curve (default: 3n + 1, at least 65).
        #[arg(long)]
        samples: Option<usize>,
        /// Sample uniformly in the curve's parameter instead of in affine arc length.
        #[arg(long)]
        parameter_sampling: bool,
        /// Golden-section stopping tolerance (relative to the initial bracket).
        #[arg(long, default_value_t = crate::geom::aal::DEFAULT_TOLERANCE)]
        tolerance: f64,
        /// l: curvature values next to an inflection left out of ψ.
        #[arg(long = "skip", default_value_t = 2)]
        skip: usize,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
        /// Also write the curve and the polyline as SVG.
        #[arg(short = 'o', long = "output", value_name = "OUT.svg")]
        output: Option<PathBuf>,
    },
    /// The optimal parabolic or conic spline within a Hausdorff tolerance (Ghosh–Petitjean–Vegter).
    Fit {
        #[command(flatten)]
        input: InputArgs,
        /// Parabolic or conic arcs.
        #[arg(long, value_enum, default_value_t = KindArg::Conic)]
        kind: KindArg,
        /// The Hausdorff tolerance ε (absolute, or relative with --relative).
        #[arg(
            long = "tolerance",
            short = 't',
            value_name = "EPS",
            allow_hyphen_values = true
        )]
        tolerance: f64,
        /// ε is relative to the diagonal of the curve's bounding box.
        #[arg(long)]
        relative: bool,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
        /// Also write the spline (with the curve) as SVG.
        #[arg(short = 'o', long = "output", value_name = "OUT.svg")]
        output: Option<PathBuf>,
    },
    /// Write chosen layers of the document (all its visible curves) as SVG, or with `-o OUT.csv`
    /// the curvature data of one curve (t, s, r, κ, k and the polyline's κ^m_i).
    Export {
        #[command(flatten)]
        input: InputArgs,
        #[command(flatten)]
        layers: LayerArgs,
        /// The SVG (or CSV) file to write.
        #[arg(short = 'o', long = "output", value_name = "OUT.svg")]
        output: PathBuf,
        /// Significant digits of the numbers (default: the shortest that reads back exactly).
        #[arg(long, value_name = "D")]
        precision: Option<u32>,
        /// Tolerance, relative to the content's size, for what SVG cannot say exactly (Béziers of
        /// degree > 3, formula curves, hyperbolic arcs).
        #[arg(long, default_value_t = crate::app::svg_export::DEFAULT_EXPORT_TOLERANCE)]
        approx_tolerance: f64,
    },
    /// Convert a font's outlines to TrueType quadratics (UFO `qcurve` contours) within a
    /// certified Hausdorff tolerance, with fewer points than cu2qu.
    #[command(name = "font-quadratic")]
    FontQuadratic {
        /// IN OUT: a UFO or OTF/TTF to read and the UFO to write; with --compatible, further
        /// IN OUT pairs for the other masters.
        #[arg(value_name = "IN OUT", num_args = 2.., required = true)]
        files: Vec<PathBuf>,
        /// The tolerance T in font units (two-sided Hausdorff distance of every contour).
        #[arg(
            long = "tolerance",
            short = 't',
            value_name = "T",
            allow_hyphen_values = true
        )]
        tolerance: f64,
        /// segment: keep every on-curve point; contour: keep corners (and line ends) only.
        #[arg(long, value_enum, default_value_t = ModeArg::Segment)]
        mode: ModeArg,
        /// Each run's control polygon an affine arc length polygon within each inflection-free
        /// piece: G2 at every implied point but one per inflection (contour mode: one run per
        /// smooth stretch).
        #[arg(long)]
        smooth: bool,
        /// The same number of points per run in every master (give several IN OUT pairs).
        #[arg(long)]
        compatible: bool,
        /// Contour mode: keep the on-curve points at x/y extrema.
        #[arg(long)]
        keep_extrema: bool,
        /// Convert only these glyphs (comma-separated names).
        #[arg(long, value_name = "NAMES")]
        glyphs: Option<String>,
        /// Convert only the glyphs of these characters.
        #[arg(long, value_name = "CHARS")]
        chars: Option<String>,
        /// Print the report (per glyph and contour: points in/out, certified distance) as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Render chosen layers of the document to a PNG image (the canvas's offscreen renderer).
    Render {
        #[command(flatten)]
        input: InputArgs,
        #[command(flatten)]
        layers: LayerArgs,
        /// The PNG file to write.
        #[arg(short = 'o', long = "output", value_name = "OUT.png")]
        output: PathBuf,
        /// Image width in pixels.
        #[arg(long, default_value_t = 1200)]
        width: u32,
        /// Image height in pixels.
        #[arg(long, default_value_t = 800)]
        height: u32,
    },
}

/// `--mode` of font-quadratic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum ModeArg {
    /// Every on-curve point kept, one run per cubic (a drop-in for cu2qu).
    Segment,
    /// One run per smooth stretch between corners.
    Contour,
}

/// `--kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum KindArg {
    /// Bitangent parabolic arcs.
    Parabolic,
    /// Optimal bitangent conic arcs (types may vary).
    Conic,
}

impl From<KindArg> for FitKind {
    fn from(k: KindArg) -> Self {
        match k {
            KindArg::Parabolic => FitKind::Parabolic,
            KindArg::Conic => FitKind::Conic,
        }
    }
}

/// Which layers, and the settings of the computed ones (defaults: the document's).
#[derive(Debug, Args)]
struct LayerArgs {
    /// Comma-separated: curve,polygon,polyline,bspline,conics,fit,comb,evolute.
    #[arg(long, default_value = "curve")]
    layers: String,
    /// Polyline edges n (default: the document's, 60 for an inline curve).
    #[arg(short = 'n', long = "edges")]
    edges: Option<usize>,
    /// Fit kind for the fit layer (default: the document's).
    #[arg(long, value_enum)]
    kind: Option<KindArg>,
    /// Fit tolerance ε for the fit layer (default: the document's).
    #[arg(long = "tolerance", value_name = "EPS", allow_hyphen_values = true)]
    tolerance: Option<f64>,
    /// The fit tolerance is relative to the curve's size (a --tolerance given without it is
    /// absolute; without --tolerance the document's setting holds).
    #[arg(long)]
    relative: bool,
    /// The fit tolerance is absolute.
    #[arg(long, conflicts_with = "relative")]
    absolute: bool,
}

impl LayerArgs {
    fn apply(&self, doc: &mut Document) -> Result<Vec<LayerKind>> {
        if let Some(n) = self.edges {
            if n < 2 {
                bail!("--edges must be at least 2, got {n}");
            }
            doc.polyline.edges = n;
        }
        if let Some(k) = self.kind {
            doc.fit.kind = k.into();
        }
        if let Some(e) = self.tolerance {
            check_eps(e)?;
            doc.fit.epsilon = e;
            // As for `conica fit`: a tolerance given here is absolute unless --relative.
            doc.fit.relative = false;
        }
        if self.relative {
            doc.fit.relative = true;
        }
        if self.absolute {
            doc.fit.relative = false;
        }
        parse_layers(&self.layers)
    }
}

fn check_eps(e: f64) -> Result<()> {
    if !(e.is_finite() && e > 0.0) {
        bail!("--tolerance must be a positive number, got {e}");
    }
    Ok(())
}

/// The input: one curve given inline, or a file (SVG or project) with `--curve N`.
#[derive(Debug, Args)]
pub struct InputArgs {
    /// An SVG file or a project file (`*.conica.json`).
    #[arg(value_name = "FILE")]
    file: Option<PathBuf>,
    /// Which curve of the file (0 = the first; `conica info FILE` lists them).
    #[arg(long, value_name = "N")]
    curve: Option<usize>,
    /// SVG input: keep elliptical arcs exact (as formula curves) instead of converting them to
    /// cubics within 1e-6 of the drawing's size.
    #[arg(long)]
    exact_arcs: bool,
    /// One Bézier curve of degree d: "x0,y0 x1,y1 ... xd,yd".
    #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["expr", "file"])]
    bezier: Option<String>,
    /// A formula curve "X(t); Y(t)" (needs --range).
    #[arg(
        long,
        allow_hyphen_values = true,
        requires = "range",
        conflicts_with = "file"
    )]
    expr: Option<String>,
    /// The parameter range "A,B" of --expr; A and B may be expressions like pi/6 or -3*pi/4.
    #[arg(long, allow_hyphen_values = true)]
    range: Option<String>,
    /// Font input (.otf, .ttf, .ufo): the glyph of this name (its contours are the curves).
    #[arg(long, value_name = "NAME", conflicts_with = "char")]
    glyph: Option<String>,
    /// Font input: the glyph of this character.
    #[arg(long = "char", value_name = "C")]
    char: Option<char>,
}

/// Parse "x0,y0 x1,y1 …" (commas and/or whitespace between numbers).
pub fn parse_bezier(text: &str) -> Result<Bezier> {
    let nums: Vec<&str> = text
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .collect();
    if !nums.len().is_multiple_of(2) {
        bail!(
            "--bezier: {} numbers given; expected pairs \"x,y\"",
            nums.len()
        );
    }
    let mut pts = Vec::with_capacity(nums.len() / 2);
    for (i, pair) in nums.chunks(2).enumerate() {
        let x: f64 = pair[0]
            .parse()
            .map_err(|_| anyhow!("--bezier: point {i}: '{}' is not a number", pair[0]))?;
        let y: f64 = pair[1]
            .parse()
            .map_err(|_| anyhow!("--bezier: point {i}: '{}' is not a number", pair[1]))?;
        pts.push(DVec2::new(x, y));
    }
    Bezier::new(pts).map_err(|e| anyhow!("--bezier: {e}"))
}

/// Reads a document from an SVG or project file (by extension; `.svg`/`.svgz` are SVG). The
/// SVG import report (what was skipped) is printed to stderr.
pub fn read_document(path: &std::path::Path, exact_arcs: bool) -> Result<Document> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    if ext == "svg" {
        let opts = ImportOptions {
            exact_arcs,
            ..ImportOptions::default()
        };
        let imp = import_svg_file(path, &opts).map_err(|e| anyhow!("{}: {e}", path.display()))?;
        let report = imp.report.to_string();
        if !report.is_empty() {
            eprint!("{}: import report:\n{report}", path.display());
        }
        Ok(imp.document)
    } else {
        read_project(path).map_err(|e| anyhow!("{e}"))
    }
}

/// The contours of one glyph of a font as a document (font units, y up).
pub fn read_glyph_document(
    path: &std::path::Path,
    glyph: Option<&str>,
    ch: Option<char>,
) -> Result<Document> {
    let f = font::FontFile::open(path)?;
    if glyph.is_none() && ch.is_none() {
        bail!(
            "{}: a font; choose a glyph with --glyph NAME or --char C (`conica info {}` lists them)",
            path.display(),
            path.display()
        );
    }
    let g = f.glyph_by(glyph, ch)?;
    let doc = font::glyphs_document(std::slice::from_ref(&g), f.units_per_em())
        .map_err(|e| anyhow!("{}: glyph '{}': {e}", path.display(), g.name))?;
    Ok(doc)
}

impl InputArgs {
    /// The whole input as a document (one curve for --bezier/--expr; with --curve, that curve).
    fn load_document(&self) -> Result<Document> {
        if (self.glyph.is_some() || self.char.is_some())
            && !self.file.as_deref().is_some_and(font::is_font_path)
        {
            bail!("--glyph/--char need a font file (.otf, .ttf or .ufo)");
        }
        if let Some(path) = &self.file {
            let mut doc = if font::is_font_path(path) {
                read_glyph_document(path, self.glyph.as_deref(), self.char)?
            } else {
                read_document(path, self.exact_arcs)?
            };
            if doc.curves.is_empty() {
                bail!("{}: the file holds no curves", path.display());
            }
            if let Some(n) = self.curve {
                if n >= doc.curves.len() {
                    bail!(
                        "--curve {n}: {} holds {} curve(s), numbered 0..{}",
                        path.display(),
                        doc.curves.len(),
                        doc.curves.len() - 1
                    );
                }
                let mut item = doc.curves.swap_remove(n);
                item.visible = true;
                doc.curves = vec![item];
            }
            return Ok(doc);
        }
        if self.curve.is_some_and(|n| n > 0) {
            bail!("--curve: an inline curve is curve 0");
        }
        let curve: AnyCurve = if let Some(b) = &self.bezier {
            parse_bezier(b)?.into()
        } else if let Some(e) = &self.expr {
            let range = self.range.as_deref().unwrap_or_default();
            let f =
                FormulaCurve::parse(e, range).map_err(|err| anyhow!("--expr/--range: {err}"))?;
            f.validate().map_err(|err| anyhow!("--expr: {err}"))?;
            f.into()
        } else {
            bail!(
                "no input curve: give a FILE (SVG or project), --bezier \"x0,y0 x1,y1 ...\" or --expr \"X(t); Y(t)\" --range A,B"
            )
        };
        Ok(Document {
            curves: vec![CurveItem {
                name: "curve".into(),
                visible: true,
                nodes: Vec::new(),
                curve,
            }],
            ..Document::default()
        })
    }

    /// One curve: the inline one, or `--curve N` of the file (the first when not given; a note
    /// on stderr says so when the file holds more).
    fn load(&self) -> Result<AnyCurve> {
        let doc = self.load_document()?;
        if self.file.is_some() && self.curve.is_none() && doc.curves.len() > 1 {
            eprintln!(
                "note: the file holds {} curves; using curve 0 (choose with --curve N)",
                doc.curves.len()
            );
        }
        doc.curves
            .into_iter()
            .next()
            .map(|c| c.curve)
            .ok_or_else(|| anyhow!("no curve"))
    }
}

fn pt(p: DVec2) -> serde_json::Value {
    json!([p.x, p.y])
}

#[allow(clippy::too_many_arguments)]
fn font_quadratic(
    out: &mut impl Write,
    files: &[PathBuf],
    tolerance: f64,
    mode: ModeArg,
    (smooth, compatible, keep_extrema): (bool, bool, bool),
    glyphs: Option<&str>,
    chars: Option<&str>,
    json: bool,
) -> Result<()> {
    use crate::app::font::convert::{ConvertOptions, Mode, convert_and_write};
    check_eps(tolerance)?;
    if !files.len().is_multiple_of(2) {
        bail!(
            "font-quadratic takes IN OUT pairs; {} paths given",
            files.len()
        );
    }
    if files.len() > 2 && !compatible {
        bail!("several IN OUT pairs are masters of one family: add --compatible");
    }
    if keep_extrema && mode != ModeArg::Contour {
        bail!("--keep-extrema is for --mode contour (segment mode keeps every on-curve point)");
    }
    let mut pairs = Vec::new();
    for pair in files.chunks(2) {
        let (inp, outp) = (&pair[0], &pair[1]);
        if inp == outp {
            bail!("{}: the output must differ from the input", outp.display());
        }
        if outp.exists() && !outp.is_dir() {
            bail!("{}: exists and is not a UFO directory", outp.display());
        }
        pairs.push((font::FontFile::open(inp)?, outp.as_path()));
    }
    let mut only: Option<Vec<String>> = glyphs.map(|g| {
        g.split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect()
    });
    if let Some(cs) = chars {
        let names = only.get_or_insert_with(Vec::new);
        for c in cs.chars() {
            names.push(pairs[0].0.name_for_char(c)?.to_string());
        }
    }
    let mut opts = ConvertOptions::new(
        tolerance,
        match mode {
            ModeArg::Segment => Mode::Segment,
            ModeArg::Contour => Mode::Contour,
        },
    );
    opts.keep_extrema = keep_extrema;
    opts.run.g2 = smooth;
    let (glyphs, s) = convert_and_write(&pairs, only.as_deref(), &opts)?;
    if json {
        let v = json!({
            "tolerance": tolerance,
            "glyphs": s.glyphs, "contours": s.contours,
            "points_in": s.points_in, "points_out": s.points_out,
            "worst_distance": s.worst, "seconds": s.seconds,
            "masters": glyphs.iter().zip(&pairs).map(|(gs, (_, p))| json!({
                "output": p.display().to_string(),
                "glyphs": gs.iter().map(|g| json!({
                    "name": g.name,
                    "contours": g.contours.iter().map(|c| json!({
                        "points_in": c.points_in, "points_out": c.points_out,
                        "distance": c.distance,
                    })).collect::<Vec<_>>(),
                })).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
        });
        writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
    } else {
        writeln!(
            out,
            "{} glyphs, {} contours: {} points in, {} points out ({:.3}×); worst certified distance {:.6} (tolerance {}); {:.3} s on {} threads",
            s.glyphs,
            s.contours,
            s.points_in,
            s.points_out,
            s.points_out as f64 / s.points_in.max(1) as f64,
            s.worst,
            tolerance,
            s.seconds,
            rayon::current_num_threads()
        )?;
        for (_, p) in &pairs {
            writeln!(out, "wrote {}", p.display())?;
        }
    }
    Ok(())
}

fn segment_counts(c: &font::Contour) -> (usize, usize, usize) {
    let mut n = (0, 0, 0);
    for s in &c.segments {
        match s {
            font::Segment::Line(_) => n.0 += 1,
            font::Segment::Quad(_) => n.1 += 1,
            font::Segment::Cubic(_) => n.2 += 1,
        }
    }
    n
}

/// A glyph's summary as JSON: name, characters, advance, contours with their segment counts.
fn glyph_json(g: &font::Glyph) -> serde_json::Value {
    json!({
        "name": g.name,
        "chars": g.chars.iter().map(|c| c.to_string()).collect::<Vec<_>>(),
        "advance": g.advance,
        "contours": g.contours.iter().map(|c| {
            let (l, q, k) = segment_counts(c);
            json!({"lines": l, "quadratics": q, "cubics": k, "closed": c.closed})
        }).collect::<Vec<_>>(),
    })
}

fn print_font_info(out: &mut impl Write, f: &font::FontFile, json: bool) -> Result<()> {
    let kind = if f.is_ufo() {
        "UFO"
    } else {
        "OpenType/TrueType"
    };
    if json {
        let v = json!({
            "format": kind,
            "units_per_em": f.units_per_em(),
            "glyphs": f.glyphs().iter().map(|g| json!({
                "name": g.name,
                "chars": g.chars.iter().map(|c| c.to_string()).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
        });
        writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
        return Ok(());
    }
    writeln!(out, "format:       {kind}")?;
    writeln!(out, "units per em: {}", f.units_per_em())?;
    writeln!(out, "glyphs:       {}", f.glyphs().len())?;
    for g in f.glyphs().iter().take(40) {
        let cs: String = g.chars.iter().take(4).collect();
        writeln!(out, "  {:<24} {cs}", g.name)?;
    }
    if f.glyphs().len() > 40 {
        writeln!(
            out,
            "  … ({} more; --json lists all)",
            f.glyphs().len() - 40
        )?;
    }
    writeln!(out, "choose one with --glyph NAME or --char C")?;
    Ok(())
}

/// The `info` report as JSON.
pub fn info_json(curve: &impl ParamCurve, kind: &str, degree: Option<usize>) -> serde_json::Value {
    let (a, b) = curve.domain();
    let list = |ts: Vec<f64>| -> Vec<serde_json::Value> {
        ts.into_iter()
            .map(|t| json!({"t": t, "point": pt(curve.eval(t))}))
            .collect()
    };
    json!({
        "kind": kind,
        "degree": degree,
        "domain": [a, b],
        "length": arc_length(curve, a, b, DEFAULT_ACCURACY),
        "affine_length": affine_arc_length(curve, a, b, DEFAULT_ACCURACY),
        "total_affine_length": total_affine_arc_length(curve, a, b, DEFAULT_ACCURACY),
        "inflections": list(inflections(curve)),
        "sextactic": list(sextactic_points(curve)),
        "cusps": list(cusps(curve)),
        "straight": is_straight(curve),
        "straight_stretches": straight_stretches(curve)
            .into_iter()
            .map(|(t0, t1)| json!([t0, t1]))
            .collect::<Vec<_>>(),
    })
}

fn print_info(out: &mut impl Write, v: &serde_json::Value) -> Result<()> {
    let f = |k: &str| v[k].as_f64().unwrap_or(f64::NAN);
    match v["degree"].as_u64() {
        Some(d) => writeln!(
            out,
            "kind: {}, degree {d}",
            v["kind"].as_str().unwrap_or("?")
        )?,
        None => writeln!(out, "kind: {}", v["kind"].as_str().unwrap_or("?"))?,
    }
    writeln!(out, "domain: [{}, {}]", v["domain"][0], v["domain"][1])?;
    writeln!(out, "euclidean length: {}", f("length"))?;
    writeln!(
        out,
        "affine length: {} (signed), {} (inflection-free pieces counted positive)",
        f("affine_length"),
        f("total_affine_length")
    )?;
    let stretches = v["straight_stretches"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    if v["straight"].as_bool() == Some(true) {
        writeln!(
            out,
            "straight: the whole curve (det(f', f'') = 0 to rounding)"
        )?;
    } else if !stretches.is_empty() {
        writeln!(out, "straight stretches: {}", stretches.len())?;
        for s in stretches {
            writeln!(out, "  t in [{}, {}]", s[0], s[1])?;
        }
    }
    for (key, name) in [
        ("inflections", "inflections"),
        ("sextactic", "sextactic points"),
        ("cusps", "cusps"),
    ] {
        let items = v[key].as_array().cloned().unwrap_or_default();
        writeln!(out, "{name}: {}", items.len())?;
        for it in items {
            writeln!(
                out,
                "  t = {}  at ({}, {})",
                it["t"], it["point"][0], it["point"][1]
            )?;
        }
    }
    Ok(())
}

/// The `polyline` report as JSON (vertices, params, pieces, k, kappa_m, psi, diagnostics).
pub fn polyline_json(p: &AalPolyline) -> serde_json::Value {
    let opt = |v: &[Option<f64>]| -> Vec<serde_json::Value> {
        v.iter()
            .map(|x| x.map_or(serde_json::Value::Null, |x| json!(x)))
            .collect()
    };
    json!({
        "vertices": p.vertices.iter().map(|&v| pt(v)).collect::<Vec<_>>(),
        "params": p.params,
        "pieces": p.pieces.iter().map(|q| json!({
            "first": q.first, "last": q.last, "A": q.a, "psi": q.psi,
            "psi_range": [q.psi_range.0, q.psi_range.1], "span": [q.span.0, q.span.1],
            "end_offset": q.end_offset, "golden": q.golden,
        })).collect::<Vec<_>>(),
        "k": opt(&p.k),
        "kappa_m": opt(&p.kappa_m),
        "psi": p.psi,
        "splits": p.splits,
        "samples": p.samples,
        "affine_length": p.affine_length,
    })
}

fn run_command(cmd: Command) -> Result<()> {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    match cmd {
        Command::FontQuadratic {
            files,
            tolerance,
            mode,
            smooth,
            compatible,
            keep_extrema,
            glyphs,
            chars,
            json,
        } => {
            return font_quadratic(
                &mut out,
                &files,
                tolerance,
                mode,
                (smooth, compatible, keep_extrema),
                glyphs.as_deref(),
                chars.as_deref(),
                json,
            );
        }
        Command::Info { input, json } => {
            if let Some(path) = input.file.as_deref().filter(|p| font::is_font_path(p)) {
                let f = font::FontFile::open(path)?;
                if input.glyph.is_none() && input.char.is_none() {
                    return print_font_info(&mut out, &f, json);
                }
                let g = f.glyph_by(input.glyph.as_deref(), input.char)?;
                let gv = glyph_json(&g);
                if json {
                    let curve = input.load()?;
                    let mut v = info_json(&curve, curve.kind_name(), curve.degree());
                    v["glyph"] = gv;
                    writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
                } else {
                    writeln!(
                        out,
                        "glyph:      {} {}",
                        g.name,
                        g.chars
                            .iter()
                            .map(|c| format!("U+{:04X}", u32::from(*c)))
                            .collect::<Vec<_>>()
                            .join(" ")
                    )?;
                    writeln!(out, "advance:    {}", g.advance)?;
                    writeln!(out, "contours:   {}", g.contours.len())?;
                    for (i, c) in g.contours.iter().enumerate() {
                        let (l, q, k) = segment_counts(c);
                        writeln!(out, "  contour {i}: {l} lines, {q} quadratics, {k} cubics")?;
                    }
                    let curve = input.load()?;
                    let v = info_json(&curve, curve.kind_name(), curve.degree());
                    writeln!(
                        out,
                        "curve {} (choose with --curve N):",
                        input.curve.unwrap_or(0)
                    )?;
                    print_info(&mut out, &v)?;
                }
                return Ok(());
            }
            let curve = input.load()?;
            let v = info_json(&curve, curve.kind_name(), curve.degree());
            if json {
                writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
            } else {
                print_info(&mut out, &v)?;
            }
        }
        Command::Polyline {
            input,
            edges,
            samples,
            parameter_sampling,
            tolerance,
            skip,
            json,
            output,
        } => {
            let curve = input.load()?;
            let mut params = AalParams::new(edges);
            params.samples = samples;
            params.sampling = if parameter_sampling {
                SamplingMode::Parameter
            } else {
                SamplingMode::AffineArcLength
            };
            if !(tolerance.is_finite() && tolerance > 0.0) {
                bail!("--tolerance must be a positive number, got {tolerance}");
            }
            params.tolerance = tolerance;
            params.skip = skip;
            let p = affine_arc_length_polyline(&curve, &params)
                .map_err(|e| anyhow!("polyline: {e}"))?;
            if let Some(path) = &output {
                let layers = curve_and_layer(
                    &curve,
                    LayerKind::Polyline,
                    Geometry::Polyline {
                        points: p.vertices.clone(),
                        closed: false,
                    },
                );
                let note = format!(
                    "affine arc length polyline: n = {edges} edges, {} samples, psi = {:e}",
                    p.samples, p.psi
                );
                write_svg(path, &layers, &ExportOptions::default(), &[note])?;
            }
            if json {
                writeln!(out, "{}", serde_json::to_string(&polyline_json(&p))?)?;
            } else {
                writeln!(
                    out,
                    "affine arc length polyline: {} edges, {} piece(s), ψ = {:e}",
                    p.vertices.len().saturating_sub(1),
                    p.pieces.len(),
                    p.psi
                )?;
                for q in &p.pieces {
                    writeln!(
                        out,
                        "  piece x_{}..x_{}: A = {:e}, ψ = {:e}",
                        q.first, q.last, q.a, q.psi
                    )?;
                }
                for (i, v) in p.vertices.iter().enumerate() {
                    let km = p.kappa_m.get(i).copied().flatten();
                    match km {
                        Some(km) => writeln!(
                            out,
                            "  x_{i} = ({}, {})  t = {}  κ^m = {km}",
                            v.x, v.y, p.params[i]
                        )?,
                        None => writeln!(out, "  x_{i} = ({}, {})  t = {}", v.x, v.y, p.params[i])?,
                    }
                }
            }
        }
        Command::Fit {
            input,
            kind,
            tolerance,
            relative,
            json,
            output,
        } => {
            check_eps(tolerance)?;
            let curve = input.load()?;
            let s = fit_curve(&curve, kind.into(), tolerance, relative)
                .map_err(|e| anyhow!("fit: {e}"))?;
            if let Some(path) = &output {
                let layers = curve_and_layer(
                    &curve,
                    LayerKind::Fit,
                    Geometry::Spline {
                        arcs: s.arcs.clone(),
                        hyperbola_tol: s.tolerance / 10.0,
                    },
                );
                let note = format!(
                    "{} spline, epsilon = {:e} ({}): {} arcs, predicted {:.3} (rounded per piece {}), certified max Hausdorff {:e}",
                    fit_kind_name(kind.into()),
                    s.tolerance,
                    if relative {
                        "relative input"
                    } else {
                        "absolute"
                    },
                    s.count,
                    s.predicted.real,
                    s.predicted.rounded,
                    s.max_hausdorff
                );
                write_svg(path, &layers, &ExportOptions::default(), &[note])?;
            }
            if json {
                writeln!(out, "{}", serde_json::to_string(&fit_json(&s, &curve))?)?;
            } else {
                print_fit(&mut out, &s)?;
            }
        }
        Command::Export {
            input,
            layers,
            output,
            precision,
            approx_tolerance,
        } => {
            let mut doc = input.load_document()?;
            let kinds = layers.apply(&mut doc)?;
            let is_csv = output
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
            if is_csv {
                // The curvature data of one curve (the first, or --curve N).
                let Some(item) = doc.curves.iter().find(|c| c.visible) else {
                    bail!("no visible curve to export");
                };
                let p = affine_arc_length_polyline(
                    &item.curve,
                    &crate::app::layers::aal_params(&doc.polyline),
                );
                if let Err(e) = &p {
                    eprintln!("warning: no affine arc length polyline (κ^m rows left out): {e}");
                }
                let text =
                    crate::app::curvature_csv::curvature_csv(&item.curve, 1000, p.as_ref().ok());
                fileio::atomic_write(&output, text.as_bytes()).map_err(|e| anyhow!("{e}"))?;
                writeln!(
                    out,
                    "wrote {}: curvature data of curve '{}'",
                    output.display(),
                    item.name
                )?;
                return Ok(());
            }
            let mut opts = ExportOptions {
                tolerance: approx_tolerance,
                ..ExportOptions::default()
            };
            if let Some(d) = precision {
                if !(1..=17).contains(&d) {
                    bail!("--precision must be 1..=17 significant digits, got {d}");
                }
                opts.precision = Precision::Significant(d);
            }
            let (ls, report) = build_layers(&doc, &kinds);
            for w in &report.warnings {
                eprintln!("warning: {w}");
            }
            let stats = write_svg(&output, &ls, &opts, &report.notes)?;
            writeln!(
                out,
                "wrote {}: {} layer(s), {} path(s){}",
                output.display(),
                ls.len(),
                stats.paths,
                if stats.approx_cubics > 0 {
                    format!(
                        ", {} cubic(s) approximating within {:e} (max deviation {:e})",
                        stats.approx_cubics, stats.epsilon, stats.max_deviation
                    )
                } else {
                    String::new()
                }
            )?;
            for n in &report.notes {
                writeln!(out, "  {n}")?;
            }
        }
        Command::Render {
            input,
            layers,
            output,
            width,
            height,
        } => {
            let mut doc = input.load_document()?;
            let kinds = layers.apply(&mut doc)?;
            let (ls, report) = build_layers(&doc, &kinds);
            for w in &report.warnings {
                eprintln!("warning: {w}");
            }
            render_png(&output, &ls, width, height)?;
            writeln!(out, "wrote {} ({width}×{height})", output.display())?;
            for n in &report.notes {
                writeln!(out, "  {n}")?;
            }
        }
    }
    Ok(())
}

/// The curve's layer and one computed layer (`polyline -o`, `fit -o`).
fn curve_and_layer(curve: &AnyCurve, kind: LayerKind, item: Geometry) -> Vec<Layer> {
    vec![
        Layer {
            name: LayerKind::Curve.name().into(),
            style: LayerKind::Curve.style(),
            items: vec![Geometry::Curve(curve.clone())],
        },
        Layer {
            name: kind.name().into(),
            style: kind.style(),
            items: vec![item],
        },
    ]
}

fn fit_kind_name(k: FitKind) -> &'static str {
    match k {
        FitKind::Parabolic => "parabolic",
        FitKind::Conic => "conic",
    }
}

/// Exports `layers` to `path` atomically, with `notes` as comments.
fn write_svg(
    path: &std::path::Path,
    layers: &[Layer],
    opts: &ExportOptions,
    notes: &[String],
) -> Result<crate::app::svg_export::ExportStats> {
    let (mut text, stats) = export_svg(layers, opts).map_err(|e| anyhow!("export: {e}"))?;
    crate::app::svg_export::insert_comments(&mut text, notes);
    fileio::atomic_write(path, text.as_bytes()).map_err(|e| anyhow!("{e}"))?;
    Ok(stats)
}

#[cfg(feature = "gui")]
fn render_png(path: &std::path::Path, layers: &[Layer], width: u32, height: u32) -> Result<()> {
    use crate::render::{Camera, OffscreenRenderer, Rgba, doc_tolerance};
    if !(1..=16384).contains(&width) || !(1..=16384).contains(&height) {
        bail!("--width and --height must be 1..=16384 pixels, got {width}×{height}");
    }
    let Some((lo, hi)) = crate::app::layers::layers_bounds(layers) else {
        bail!("nothing to render: the chosen layers are empty");
    };
    let camera = Camera::fit(
        lo,
        hi,
        DVec2::new(f64::from(width), f64::from(height)),
        24.0,
    );
    let tol = doc_tolerance(0.1, camera.scale());
    let scene = crate::app::layers::scene_of_layers(layers, tol);
    let mut r = OffscreenRenderer::new().map_err(|e| anyhow!("render: {e}"))?;
    let img = r
        .render(
            &scene,
            &camera,
            width,
            height,
            Rgba::from_rgba8(255, 255, 255, 255),
        )
        .map_err(|e| anyhow!("render: {e}"))?;
    let bytes = crate::render::encode_png(&img).map_err(|e| anyhow!("{e}"))?;
    fileio::atomic_write(path, &bytes).map_err(|e| anyhow!("{e}"))?;
    Ok(())
}

#[cfg(not(feature = "gui"))]
fn render_png(_: &std::path::Path, _: &[Layer], _: u32, _: u32) -> Result<()> {
    bail!("this build has no renderer (built without the `gui` feature)")
}

/// The `fit` report as JSON: count, predicted (real, rounded), max_hausdorff, pieces (with the
/// reasons for their ends), breakpoints, and the arcs.
pub fn fit_json(s: &ConicSpline, curve: &impl ParamCurve) -> serde_json::Value {
    let arcs: Vec<serde_json::Value> = s
        .arcs
        .iter()
        .map(|a| {
            json!({
                "type": a.arc_type,
                "t0": a.t0, "t1": a.t1,
                "p0": pt(a.p0), "p2": pt(a.p2),
                "tangent0": pt(a.tangent0), "tangent2": pt(a.tangent2),
                "conic": a.conic,
                "bezier": a.bezier.map(|b| json!({"p1": pt(b.p1), "w": b.w})),
                "hausdorff": a.hausdorff,
            })
        })
        .collect();
    json!({
        "kind": s.kind,
        "tolerance": s.tolerance,
        "count": s.count,
        "predicted": {"real": s.predicted.real, "rounded": s.predicted.rounded},
        "max_hausdorff": s.max_hausdorff,
        "pieces": s.pieces,
        "breakpoints": s.breaks.iter().map(|b| json!({
            "t": b.t, "reason": b.reason, "point": pt(curve.eval(b.t)),
        })).collect::<Vec<_>>(),
        "arcs": arcs,
    })
}

fn print_fit(out: &mut impl Write, s: &ConicSpline) -> Result<()> {
    writeln!(
        out,
        "{} arcs within ε = {:e}; predicted {:.3} (per piece rounded up: {}); certified max Hausdorff {:e}",
        s.count, s.tolerance, s.predicted.real, s.predicted.rounded, s.max_hausdorff
    )?;
    writeln!(out, "pieces: {}", s.pieces.len())?;
    for p in &s.pieces {
        writeln!(out, "  {}", serde_json::to_string(p)?)?;
    }
    for (i, a) in s.arcs.iter().enumerate() {
        writeln!(
            out,
            "  arc {i}: {} t = [{}, {}]  ({}, {}) → ({}, {})  hausdorff {:e}",
            serde_json::to_value(a.arc_type)?.as_str().unwrap_or("?"),
            a.t0,
            a.t1,
            a.p0.x,
            a.p0.y,
            a.p2.x,
            a.p2.y,
            a.hausdorff
        )?;
    }
    Ok(())
}

/// Run the command line with the process arguments; returns the exit code.
pub fn run() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = e.exit_code();
            let _ = e.print();
            return code;
        }
    };
    match cli.command {
        Some(cmd) => match run_command(cmd).context("conica") {
            Ok(()) => 0,
            Err(e) => {
                // A closed pipe (`conica … | head`) is not an error of ours.
                if e.root_cause()
                    .downcast_ref::<std::io::Error>()
                    .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
                {
                    return 0;
                }
                eprintln!("error: {:#}", e.root_cause());
                1
            }
        },
        #[cfg(feature = "gui")]
        None => crate::app::editor::run_editor(cli.file),
        #[cfg(not(feature = "gui"))]
        None => {
            eprintln!(
                "this build has no editor window (built without the `gui` feature); see `conica --help`"
            );
            let _ = cli.file;
            2
        }
    }
}

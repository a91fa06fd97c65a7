//! The command line: `conica info`, `conica polyline`, … Every subcommand takes one input curve:
//! `--bezier "x0,y0 x1,y1 …"`, `--expr "X(t); Y(t)" --range A,B`, or a file with `--curve N`.
//! Errors go to stderr with a non-zero exit code; no input makes it panic.

use std::io::Write;

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, Parser, Subcommand};
use glam::DVec2;
use serde_json::json;

use crate::geom::aal::{AalParams, AalPolyline, SamplingMode, affine_arc_length_polyline};
use crate::geom::critical::{cusps, inflections, sextactic_points};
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
    },
}

/// One input curve.
#[derive(Debug, Args)]
pub struct InputArgs {
    /// One Bézier curve of degree d: "x0,y0 x1,y1 ... xd,yd".
    #[arg(long, allow_hyphen_values = true, conflicts_with = "expr")]
    bezier: Option<String>,
    /// A formula curve "X(t); Y(t)" (needs --range).
    #[arg(long, allow_hyphen_values = true, requires = "range")]
    expr: Option<String>,
    /// The parameter range "A,B" of --expr; A and B may be expressions like pi/6 or -3*pi/4.
    #[arg(long, allow_hyphen_values = true)]
    range: Option<String>,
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

impl InputArgs {
    fn load(&self) -> Result<AnyCurve> {
        if let Some(b) = &self.bezier {
            return Ok(parse_bezier(b)?.into());
        }
        if let Some(e) = &self.expr {
            let range = self.range.as_deref().unwrap_or_default();
            let f =
                FormulaCurve::parse(e, range).map_err(|err| anyhow!("--expr/--range: {err}"))?;
            f.validate().map_err(|err| anyhow!("--expr: {err}"))?;
            return Ok(f.into());
        }
        bail!(
            "no input curve: give --bezier \"x0,y0 x1,y1 ...\" or --expr \"X(t); Y(t)\" --range A,B"
        )
    }
}

fn pt(p: DVec2) -> serde_json::Value {
    json!([p.x, p.y])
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
        Command::Info { input, json } => {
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

//! Every flag of the command line that the README names, run end to end with an expectation
//! computed here: closed forms (sextactic points, cusps), the paper's tables and Cor. 5.2
//! (`fit --json`'s `predicted`), the measured behaviour of the sampling modes, the ψ range of
//! `--skip`, the tolerance meaning of `--relative` / `--absolute`, the true distance bounded by
//! `--approx-tolerance` and the rounding of `--precision`.

use std::path::{Path, PathBuf};
use std::process::Command;

use conica::app::svg_import::{ImportOptions, import_svg};
use conica::geom::conic_spline::{Tolerance, optimal_conic_spline};
use conica::geom::{Bezier, ParamCurve};
use glam::DVec2;

#[path = "common/distance.rs"]
#[allow(dead_code)]
mod distance;

fn conica(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_conica"))
        .args(args)
        .output()
        .expect("spawn conica");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = conica(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).expect("json")
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("conica-cli-flags-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

/// An asset's control points as a `--bezier` argument and as a curve.
fn asset(name: &str) -> (String, Bezier) {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("assets")
            .join(name),
    )
    .expect("asset");
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    let pts: Vec<DVec2> = v["control_points"]
        .as_array()
        .expect("points")
        .iter()
        .map(|p| DVec2::new(p[0].as_f64().expect("x"), p[1].as_f64().expect("y")))
        .collect();
    (bezier_arg(&pts), Bezier::new(pts).expect("bezier"))
}

fn bezier_arg(pts: &[DVec2]) -> String {
    pts.iter()
        .map(|p| format!("{:?},{:?}", p.x, p.y))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A polynomial in t (power coefficients, lowest first) as Bernstein coefficients of degree n:
/// b_i = Σ_{j ≤ i} C(i, j) / C(n, j) a_j.
fn bernstein(a: &[f64], n: usize) -> Vec<f64> {
    let c = |n: usize, k: usize| (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64);
    (0..=n)
        .map(|i| {
            (0..=i.min(a.len() - 1))
                .map(|j| c(i, j) / c(n, j) * a[j])
                .sum()
        })
        .collect()
}

fn poly_mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

fn ts(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("list")
        .iter()
        .map(|e| e["t"].as_f64().expect("t"))
        .collect()
}

#[test]
fn info_reports_sextactic_points_and_cusps_at_their_closed_forms() {
    // The graph y = u²/2 + u⁴/12: y'' = 1 + u² > 0 (no inflection), and with N = 3y''y'''' − 5y'''²
    // = 6 − 14u² the affine curvature is N / (9 y''^(8/3)), whose derivative vanishes where
    // N' y'' − (8/3) N y''' = u (140u²/3 − 60) = 0: u = 0 and u = ±3/√7. On u = −0.5 + 2.5 t,
    // t ∈ [0, 1]: the sextactic points t = 0.2 and t = (3/√7 + 0.5)/2.5.
    let u = [-0.5, 2.5];
    let u2 = poly_mul(&u, &u);
    let u4 = poly_mul(&u2, &u2);
    let y: Vec<f64> = (0..5)
        .map(|i| 0.5 * u2.get(i).copied().unwrap_or(0.0) + u4[i] / 12.0)
        .collect();
    let (bx, by) = (bernstein(&u, 4), bernstein(&y, 4));
    let pts: Vec<DVec2> = bx
        .iter()
        .zip(&by)
        .map(|(x, y)| DVec2::new(*x, *y))
        .collect();
    let v = json(&["info", "--bezier", &bezier_arg(&pts), "--json"]);
    assert_eq!(v["degree"], 4);
    assert!(ts(&v["inflections"]).is_empty());
    assert!(ts(&v["cusps"]).is_empty());
    let sext = ts(&v["sextactic"]);
    let want = [0.2, (3.0 / 7f64.sqrt() + 0.5) / 2.5];
    assert_eq!(sext.len(), 2, "{sext:?}");
    for (i, (got, w)) in sext.iter().zip(want).enumerate() {
        assert!((got - w).abs() < 1e-10, "{got} vs {w}");
        let uu = -0.5 + 2.5 * w;
        let p = &v["sextactic"][i]["point"];
        assert!((p[0].as_f64().expect("x") - uu).abs() < 1e-9);
        assert!((p[1].as_f64().expect("y") - (uu * uu / 2.0 + uu.powi(4) / 12.0)).abs() < 1e-9);
    }
    let (code, text, _) = conica(&["info", "--bezier", &bezier_arg(&pts)]);
    assert_eq!(code, 0);
    assert!(
        text.contains("sextactic points: 2") && text.contains("cusps: 0"),
        "{text}"
    );

    // C (0,0) (1,1) (0,1) (1,0): x' = 3(2t − 1)², y' = 3(1 − 2t), both zero at t = 1/2 only: a
    // cusp at B(1/2) = (P0 + 3P1 + 3P2 + P3)/8 = (0.5, 0.75).
    let v = json(&["info", "--bezier", "0,0 1,1 0,1 1,0", "--json"]);
    let cusps = ts(&v["cusps"]);
    assert_eq!(cusps.len(), 1, "{cusps:?}");
    assert!((cusps[0] - 0.5).abs() < 1e-10, "{cusps:?}");
    let p = &v["cusps"][0]["point"];
    assert!((p[0].as_f64().expect("x") - 0.5).abs() < 1e-12);
    assert!((p[1].as_f64().expect("y") - 0.75).abs() < 1e-12);
    let (_, text, _) = conica(&["info", "--bezier", "0,0 1,1 0,1 1,0"]);
    assert!(text.contains("cusps: 1"), "{text}");
}

/// Smooth affine curvature from derivatives (the Prop. 2.3 form, written here):
/// k = [f'', f'''] D^(−5/3) + (D'' D^(−5/3) − 5/3 D'² D^(−8/3)) / 3, D = [f', f''].
fn k_of(f: &[DVec2]) -> f64 {
    let det = |a: DVec2, b: DVec2| a.x * b.y - a.y * b.x;
    let d = det(f[1], f[2]);
    let d1 = det(f[1], f[3]);
    let d2 = det(f[2], f[3]) + det(f[1], f[4]);
    let dc = d.cbrt();
    det(f[2], f[3]) / dc.powi(5) + (d2 / dc.powi(5) - 5.0 / 3.0 * d1 * d1 / dc.powi(8)) / 3.0
}

/// (max relative deviation of κ^m_i from k at the mean parameter of its quadruple) of a
/// `polyline --json` result.
fn kappa_deviation(b: &Bezier, v: &serde_json::Value) -> f64 {
    let t: Vec<f64> = v["params"]
        .as_array()
        .expect("params")
        .iter()
        .map(|x| x.as_f64().expect("t"))
        .collect();
    let km = v["kappa_m"].as_array().expect("kappa_m");
    let mut worst: f64 = 0.0;
    for i in 1..t.len() - 2 {
        if let Some(k) = km[i].as_f64() {
            let tm = (t[i - 1] + t[i] + t[i + 1] + t[i + 2]) / 4.0;
            let ks = k_of(&b.derivs(tm, 4));
            worst = worst.max(((k - ks) / ks).abs());
        }
    }
    worst
}

#[test]
fn polyline_samples_and_parameter_sampling_flags() {
    // Measured in tests/aal.rs on this curve (n = 60): parameter sampling with 200 samples
    // deviates by 21 %, with 1000 by 0.19 %; affine arc length sampling with 200 by < 0.3 %.
    let (arg, b) = asset("default-degree8.json");
    let run = |extra: &[&str]| {
        let mut args = vec!["polyline", "--bezier", &arg, "-n", "60", "--json"];
        args.extend_from_slice(extra);
        json(&args)
    };
    let default = run(&[]);
    assert_eq!(default["samples"], 181, "3n + 1");
    let aal200 = run(&["--samples", "200"]);
    let par200 = run(&["--samples", "200", "--parameter-sampling"]);
    let par1000 = run(&["--samples", "1000", "--parameter-sampling"]);
    assert_eq!(aal200["samples"], 200);
    assert_eq!(par200["samples"], 200);
    assert_eq!(par1000["samples"], 1000);
    let (a, p2, p10) = (
        kappa_deviation(&b, &aal200),
        kappa_deviation(&b, &par200),
        kappa_deviation(&b, &par1000),
    );
    println!("κ^m deviation: affine 200 {a:e}, parameter 200 {p2:e}, parameter 1000 {p10:e}");
    assert!(a < 3e-3, "{a}");
    assert!(p2 > 0.15, "{p2}");
    assert!(p10 < 3e-3, "{p10}");
}

#[test]
fn polyline_skip_sets_the_psi_range() {
    // ψ of each piece sums (k_{j+1} − k_j)² over j = lo..hi − 1 with lo = first + 1 (+ l after an
    // inflection) and hi = last − 2 (− l before one) (Käferböck 4.4).
    let (arg, _) = asset("two-inflections.json");
    let mut vertices = vec![];
    for l in [0usize, 1, 2, 3] {
        let ls = l.to_string();
        let mut args = vec!["polyline", "--bezier", arg.as_str(), "-n", "50", "--json"];
        if l != 2 {
            args.extend_from_slice(&["--skip", &ls]);
        }
        let v = json(&args);
        let pieces = v["pieces"].as_array().expect("pieces");
        assert_eq!(pieces.len(), 3);
        let k: Vec<Option<f64>> = v["k"]
            .as_array()
            .expect("k")
            .iter()
            .map(serde_json::Value::as_f64)
            .collect();
        let mut total = 0.0;
        for (i, pc) in pieces.iter().enumerate() {
            let first = pc["first"].as_u64().expect("first") as usize;
            let last = pc["last"].as_u64().expect("last") as usize;
            let lo = first + 1 + if i > 0 { l } else { 0 };
            let hi = last - 2 - if i < 2 { l } else { 0 };
            let range = (
                pc["psi_range"][0].as_u64().expect("lo") as usize,
                pc["psi_range"][1].as_u64().expect("hi") as usize,
            );
            assert_eq!(range, (lo, hi), "l = {l}, piece {i}");
            let psi: f64 = (lo..hi)
                .map(|j| {
                    let d = k[j + 1].expect("k in range") - k[j].expect("k in range");
                    d * d
                })
                .sum();
            let got = pc["psi"].as_f64().expect("psi");
            assert!(
                (got - psi).abs() <= 1e-12 * psi,
                "l = {l}, piece {i}: {got} vs {psi}"
            );
            total += psi;
        }
        let got = v["psi"].as_f64().expect("psi");
        assert!((got - total).abs() <= 1e-12 * total);
        vertices.push(v["vertices"].clone());
    }
    // l changes what is minimised, so the polylines differ.
    assert_ne!(vertices[0], vertices[3]);
}

/// The comment `export` writes for the fit layer: (ε as written, relative?, arcs, certified max).
fn fit_note(svg: &str) -> (f64, bool, usize, f64) {
    let line = svg
        .lines()
        .find(|l| l.contains("spline, ε = "))
        .expect("fit comment");
    let after = line.split("ε = ").nth(1).expect("ε");
    let eps: f64 = after
        .split([' ', ':'])
        .next()
        .expect("number")
        .parse()
        .expect("ε parses");
    let relative = line.contains("(relative)");
    let arcs: usize = line
        .split(": ")
        .nth(2)
        .and_then(|r| r.split(' ').next())
        .expect("arcs")
        .parse()
        .expect("count parses");
    let max: f64 = line
        .split("certified max Hausdorff ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .expect("max")
        .parse()
        .expect("max parses");
    (eps, relative, arcs, max)
}

/// Bounding box diagonal from dense samples.
fn diagonal(c: &impl ParamCurve) -> f64 {
    let (lo, hi) = (0..=100_000).fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), i| {
        let p = c.eval(f64::from(i) / 100_000.0);
        (lo.min(p), hi.max(p))
    });
    (hi - lo).length()
}

#[test]
fn export_relative_and_absolute_fit_tolerances() {
    let (arg, b) = asset("default-degree8.json");
    let diag = diagonal(&b);
    let out = tmp("fit.svg");
    let o = out.to_str().expect("utf-8");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "export",
            "--bezier",
            arg.as_str(),
            "-o",
            o,
            "--layers",
            "fit",
        ];
        args.extend_from_slice(extra);
        let (code, _, err) = conica(&args);
        assert_eq!(code, 0, "{extra:?}: {err}");
        fit_note(&std::fs::read_to_string(&out).expect("written"))
    };
    let count = |t: Tolerance| optimal_conic_spline(&b, t).expect("fit").count;
    // An inline curve's document: conic, ε = 1e-3 relative to the curve's size.
    let cases: [(&[&str], f64, bool); 5] = [
        (&[], 1e-3, true),
        (&["--absolute"], 1e-3, false),
        (&["--tolerance", "0.5"], 0.5, false),
        (&["--tolerance", "5e-4", "--relative"], 5e-4, true),
        (&["--tolerance", "0.5", "--absolute"], 0.5, false),
    ];
    for (extra, eps, relative) in cases {
        let (e, rel, arcs, max) = run(extra);
        assert_eq!((e, rel), (eps, relative), "{extra:?}");
        let (tol, abs) = if relative {
            (Tolerance::Relative(eps), eps * diag)
        } else {
            (Tolerance::Absolute(eps), eps)
        };
        assert_eq!(arcs, count(tol), "{extra:?}: the arcs of that tolerance");
        assert!(
            max <= abs * (1.0 + 1e-9),
            "{extra:?}: certified {max} > {abs}"
        );
    }
    // Both at once is refused by the argument parser.
    let (code, _, err) = conica(&[
        "export",
        "--bezier",
        &arg,
        "-o",
        o,
        "--layers",
        "fit",
        "--relative",
        "--absolute",
    ]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn export_approx_tolerance_bounds_the_true_distance() {
    // Degree 8 becomes cubics within R × the content's size, measured by the tests' own
    // two-sided foot-point distance between the curve and the file read back.
    let (arg, b) = asset("default-degree8.json");
    let size = diagonal(&b);
    let out = tmp("approx.svg");
    let o = out.to_str().expect("utf-8");
    let mut counts = vec![];
    for r in ["1e-4", "1e-6", "1e-8"] {
        let (code, _, err) =
            conica(&["export", "--bezier", &arg, "-o", o, "--approx-tolerance", r]);
        assert_eq!(code, 0, "{err}");
        let text = std::fs::read_to_string(&out).expect("written");
        let back = import_svg(&text, &ImportOptions::default())
            .expect("import")
            .document;
        let c = &back.curves[0].curve;
        let (u0, u1) = c.domain();
        let n = ((u1 - u0) * 64.0).ceil().max(2000.0) as usize;
        let d = distance::two_sided_distance(
            &|t| b.jet2(t),
            (0.0, 1.0),
            2000,
            &|u| c.jet2(u),
            (u0, u1),
            n,
        );
        let eps = r.parse::<f64>().expect("r") * size;
        println!(
            "--approx-tolerance {r}: {} cubics, distance {d:e} (ε {eps:e})",
            u1 - u0
        );
        assert!(d <= eps, "{r}: {d:e} > {eps:e}");
        counts.push(u1 - u0);
    }
    assert!(counts[0] < counts[1] && counts[1] < counts[2], "{counts:?}");
}

/// All numbers of a path's data, in order.
fn numbers(d: &str) -> Vec<(String, f64)> {
    d.split(|c: char| {
        !(c.is_ascii_digit() || c == '.' || c == 'e' || c == 'E' || c == '-' || c == '+')
    })
    .filter(|s| !s.is_empty())
    .map(|s| (s.to_string(), s.parse().expect("number")))
    .collect()
}

fn polyline_data(svg: &str) -> String {
    let g = svg
        .split("<g")
        .find(|g| g.contains("id=\"polyline\""))
        .expect("polyline group");
    g.split(" d=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .expect("path data")
        .to_string()
}

#[test]
fn export_precision_rounds_to_significant_digits() {
    let (arg, _) = asset("default-degree8.json");
    let v = json(&["polyline", "--bezier", &arg, "-n", "12", "--json"]);
    // The exact vertices as written in the file (y flipped: SVG's axis points down).
    let exact: Vec<f64> = v["vertices"]
        .as_array()
        .expect("vertices")
        .iter()
        .flat_map(|p| [p[0].as_f64().expect("x"), -p[1].as_f64().expect("y")])
        .collect();
    let out = tmp("precision.svg");
    let o = out.to_str().expect("utf-8");
    for d in [None, Some(3usize), Some(6)] {
        let mut args = vec![
            "export",
            "--bezier",
            arg.as_str(),
            "-o",
            o,
            "--layers",
            "polyline",
            "-n",
            "12",
        ];
        let ds = d.map(|d| d.to_string()).unwrap_or_default();
        if d.is_some() {
            args.extend_from_slice(&["--precision", &ds]);
        }
        let (code, _, err) = conica(&args);
        assert_eq!(code, 0, "{err}");
        let nums = numbers(&polyline_data(
            &std::fs::read_to_string(&out).expect("written"),
        ));
        assert_eq!(nums.len(), exact.len(), "{d:?}");
        for ((text, got), x) in nums.iter().zip(&exact) {
            match d {
                // Shortest round trip: the same f64, in no more characters than Rust's shortest.
                None => {
                    assert_eq!(got, x, "{text}");
                    assert!(
                        text.len() <= format!("{x}").len().max(format!("{x:e}").len()),
                        "{text} vs {x}"
                    );
                }
                // D significant digits: the value rounded to D digits.
                Some(d) => {
                    let want: f64 = format!("{:.*e}", d - 1, x).parse().expect("rounded");
                    assert!(
                        (got - want).abs() <= 1e-12 * want.abs(),
                        "{text} vs {want} ({x})"
                    );
                }
            }
        }
    }
}

// ---- fit --json: predicted against the paper's tables and Cor. 5.2 computed here ----

const EPS: [f64; 8] = [1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8];
/// Ghosh–Petitjean–Vegter Table 1 (spiral) and Table 2's theoretical columns (Cayley's sextic).
const TABLE1_PAR: [u64; 8] = [5, 9, 15, 26, 46, 82, 145, 257];
const TABLE1_CON: [u64; 8] = [3, 4, 6, 9, 13, 21, 32, 51];
const TABLE2_PAR: [u64; 8] = [6, 8, 14, 24, 44, 76, 134, 238];
const TABLE2_CON_TH: [u64; 8] = [2, 4, 6, 8, 12, 18, 28, 44];

/// The spiral t (cos t, sin t): f^(k) = t e^(k) + k e^(k−1) with e^(k) = (cos(t + kπ/2), sin(…)).
fn spiral_derivs(t: f64) -> [DVec2; 6] {
    let e = |k: usize| {
        let a = t + k as f64 * 0.5 * std::f64::consts::PI;
        DVec2::new(a.cos(), a.sin())
    };
    let mut d = [DVec2::ZERO; 6];
    for (k, dk) in d.iter_mut().enumerate() {
        *dk = e(k) * t
            + if k > 0 {
                e(k - 1) * k as f64
            } else {
                DVec2::ZERO
            };
    }
    d
}

/// Cor. 5.2's integrals over the spiral, by composite Simpson in t (4000 intervals):
/// ∫ |k|^(1/4) κ^(5/12) ds and ∫ |k'|^(1/5) κ^(2/5) ds, where k' is the derivative of k with
/// respect to affine arc length r (Theorem 5.1's expansion is in r: D(0,0,0) = −k'(0) κ^(1/3)/40
/// with ρ = κ^(1/3) σ), dk/dr = (dk/dt) / D^(1/3), dk/dt by central differences of k. (With
/// dk/ds instead the conic count at ε = 0.1 would round to 2, not Table 1's 3.)
fn spiral_integrals() -> (f64, f64) {
    let (a, b) = (std::f64::consts::PI / 6.0, 2.0 * std::f64::consts::PI);
    let k = |t: f64| k_of(&spiral_derivs(t));
    let f = |t: f64| {
        let d = spiral_derivs(t);
        let speed = d[1].length();
        let kappa = (d[1].x * d[2].y - d[1].y * d[2].x).abs() / speed.powi(3);
        let h = 1e-4;
        let dr_dt = (d[1].x * d[2].y - d[1].y * d[2].x).cbrt();
        let dk_dr = (k(t + h) - k(t - h)) / (2.0 * h) / dr_dt;
        (
            k(t).abs().powf(0.25) * kappa.powf(5.0 / 12.0) * speed,
            dk_dr.abs().powf(0.2) * kappa.powf(0.4) * speed,
        )
    };
    let n = 4000;
    let h = (b - a) / n as f64;
    let (mut p, mut c) = (0.0, 0.0);
    for i in 0..=n {
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let (x, y) = f(a + h * i as f64);
        p += w * x;
        c += w * y;
    }
    (p * h / 3.0, c * h / 3.0)
}

#[test]
fn fit_json_predicted_matches_the_tables_and_cor_5_2() {
    let (ip, ic) = spiral_integrals();
    let c1 = 128f64.powf(-0.25);
    let c2 = (2000.0 * 5f64.sqrt()).powf(-0.2);
    for (i, &e) in EPS.iter().enumerate() {
        let es = format!("{e:e}");
        for (kind, table, real) in [
            ("parabolic", TABLE1_PAR[i], c1 * ip * e.powf(-0.25)),
            ("conic", TABLE1_CON[i], c2 * ic * e.powf(-0.2)),
        ] {
            let v = json(&[
                "fit",
                "--expr",
                "t*cos(t); t*sin(t)",
                "--range",
                "pi/6, 2*pi",
                "--kind",
                kind,
                "--tolerance",
                &es,
                "--json",
            ]);
            let got = v["predicted"]["real"].as_f64().expect("real");
            assert!(
                (got - real).abs() <= 1e-6 * real,
                "spiral {kind} {e:e}: {got} vs {real}"
            );
            assert_eq!(
                v["predicted"]["rounded"].as_u64(),
                Some(table),
                "spiral {kind} {e:e}"
            );
            assert_eq!(
                real.ceil() as u64,
                table,
                "the table is Cor. 5.2 rounded up"
            );
        }
        for (kind, table) in [("parabolic", TABLE2_PAR[i]), ("conic", TABLE2_CON_TH[i])] {
            let v = json(&[
                "fit",
                "--expr",
                "4*cos(t/3)^3*cos(t); 4*cos(t/3)^3*sin(t)",
                "--range",
                "-3*pi/4, 3*pi/4",
                "--kind",
                kind,
                "--tolerance",
                &es,
                "--json",
            ]);
            assert_eq!(
                v["predicted"]["rounded"].as_u64(),
                Some(table),
                "Cayley {kind} {e:e}"
            );
            // Two affine spiral pieces (split at the sextactic point t = 0), each rounded up:
            // the real prediction is within one of the rounded sum per piece.
            let real = v["predicted"]["real"].as_f64().expect("real");
            assert!(
                real <= table as f64 && real > table as f64 - 2.0,
                "{real} vs {table}"
            );
        }
    }
}

/// README: `--help` on each subcommand lists everything the README's synopsis names.
#[test]
fn help_of_each_subcommand_lists_its_flags() {
    let input = ["--curve", "--exact-arcs", "--bezier", "--expr", "--range"];
    let cases: [(&str, &[&str]); 5] = [
        ("info", &["--json"]),
        (
            "polyline",
            &[
                "--edges",
                "--samples",
                "--parameter-sampling",
                "--tolerance",
                "--skip",
                "--json",
                "--output",
            ],
        ),
        (
            "fit",
            &["--kind", "--tolerance", "--relative", "--json", "--output"],
        ),
        (
            "export",
            &[
                "--output",
                "--layers",
                "--precision",
                "--approx-tolerance",
                "--edges",
                "--kind",
                "--tolerance",
                "--relative",
                "--absolute",
            ],
        ),
        ("render", &["--output", "--width", "--height", "--layers"]),
    ];
    for (sub, flags) in cases {
        let (code, out, err) = conica(&[sub, "--help"]);
        assert_eq!(code, 0, "{sub}: {err}");
        for f in input.iter().chain(flags.iter()) {
            assert!(
                out.contains(f),
                "`conica {sub} --help` does not name {f}:\n{out}"
            );
        }
    }
    // The short forms the synopsis uses.
    let (_, out, _) = conica(&["polyline", "--help"]);
    assert!(
        out.contains("-n, --edges") && out.contains("-o, --output"),
        "{out}"
    );
}

fn det(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

fn pt(v: &serde_json::Value) -> DVec2 {
    DVec2::new(v[0].as_f64().expect("x"), v[1].as_f64().expect("y"))
}

/// Checks every arc of a `fit --json` answer against its own conic coefficients: the ends on
/// a x² + 2b xy + c y² + 2d x + 2e y + f = 0, the end tangents tangent to it, the Bézier form's
/// middle point on it, and the type from the discriminant b² − ac.
fn check_fit_arcs(v: &serde_json::Value) {
    for (i, a) in v["arcs"].as_array().expect("arcs").iter().enumerate() {
        let ty = a["type"].as_str().expect("type");
        let (p0, p2) = (pt(&a["p0"]), pt(&a["p2"]));
        let (t0, t2) = (pt(&a["tangent0"]), pt(&a["tangent2"]));
        assert!((t0.length() - 1.0).abs() < 1e-12 && (t2.length() - 1.0).abs() < 1e-12);
        let q: Vec<f64> = a["conic"]
            .as_array()
            .expect("conic")
            .iter()
            .map(|x| x.as_f64().expect("coefficient"))
            .collect();
        assert_eq!(q.len(), 6);
        let value = |p: DVec2| {
            q[0] * p.x * p.x
                + 2.0 * q[1] * p.x * p.y
                + q[2] * p.y * p.y
                + 2.0 * q[3] * p.x
                + 2.0 * q[4] * p.y
                + q[5]
        };
        let grad = |p: DVec2| {
            DVec2::new(
                2.0 * (q[0] * p.x + q[1] * p.y + q[3]),
                2.0 * (q[1] * p.x + q[2] * p.y + q[4]),
            )
        };
        let scale = (p2 - p0).length();
        // Rounding floors: 64 ulp of the sizes of the terms summed (an arc ending at a cusp is a
        // sliver of a nearly degenerate conic, whose gradient there is tiny).
        let terms = |p: DVec2| {
            q[0].abs() * p.x * p.x
                + 2.0 * (q[1] * p.x * p.y).abs()
                + q[2].abs() * p.y * p.y
                + 2.0 * (q[3] * p.x).abs()
                + 2.0 * (q[4] * p.y).abs()
                + q[5].abs()
        };
        let floor = |p: DVec2| 64.0 * f64::EPSILON * terms(p);
        for (p, t) in [(p0, t0), (p2, t2)] {
            let g = grad(p);
            assert!(
                value(p).abs() <= 1e-9 * g.length() * scale + floor(p),
                "arc {i} ({ty}): end off its conic: Q = {:e}, |∇Q| = {:e}, {a}",
                value(p),
                g.length()
            );
            assert!(
                g.dot(t).abs() <= 1e-8 * g.length() + floor(p) / scale.max(1e-300),
                "arc {i} ({ty}): not tangent at an end"
            );
        }
        let disc = q[1] * q[1] - q[0] * q[2];
        let norm = q[0].abs().max(q[1].abs()).max(q[2].abs()).powi(2);
        match ty {
            "ellipse" => assert!(disc < -1e-9 * norm, "arc {i}: {disc}"),
            "hyperbola" => assert!(disc > 1e-9 * norm, "arc {i}: {disc}"),
            "parabola" => assert!(disc.abs() <= 1e-6 * norm, "arc {i}: {disc}"),
            "line" => {}
            other => panic!("arc {i}: type {other}"),
        }
        if let Some(b) = a["bezier"].as_object() {
            let p1 = pt(&b["p1"]);
            let w = b["w"].as_f64().expect("w");
            // P1 is where the end tangents meet; the rational midpoint lies on the conic.
            assert!(
                det(p1 - p0, t0).abs() <= 1e-9 * scale && det(p1 - p2, t2).abs() <= 1e-9 * scale
            );
            let m = (p0 + p1 * (2.0 * w) + p2) / (2.0 + 2.0 * w);
            assert!(
                value(m).abs() <= 1e-9 * grad(m).length() * scale + floor(m),
                "arc {i}: midpoint off"
            );
            if ty == "parabola" {
                assert!((w - 1.0).abs() < 1e-9, "a parabola has w = 1: {w}");
            }
        }
    }
}

/// README: `fit --json`'s `pieces` carry the reasons at their ends (inflection, sextactic,
/// corner, cusp, start/end), each at its closed-form parameter, and every arc lies on its own
/// conic `[a, b, c, d, e, f]`.
#[test]
fn fit_json_reasons_and_conics() {
    let reasons = |v: &serde_json::Value| -> Vec<(String, f64)> {
        v["breakpoints"]
            .as_array()
            .expect("breakpoints")
            .iter()
            .map(|b| {
                (
                    b["reason"].as_str().expect("reason").to_string(),
                    b["t"].as_f64().expect("t"),
                )
            })
            .collect()
    };
    let inner = |v: &serde_json::Value, reason: &str| -> Vec<f64> {
        reasons(v)
            .into_iter()
            .filter(|(r, _)| r == reason)
            .map(|(_, t)| t)
            .collect()
    };
    // Cayley's sextic: the sextactic point t = 0 at (4, 0) (GPV §6.2).
    let v = json(&[
        "fit",
        "--expr",
        "4*cos(t/3)^3*cos(t); 4*cos(t/3)^3*sin(t)",
        "--range",
        "-3*pi/4, 3*pi/4",
        "--tolerance",
        "1e-3",
        "--json",
    ]);
    let s = inner(&v, "sextactic");
    assert_eq!(s.len(), 1);
    assert!(s[0].abs() < 1e-9);
    let pieces = v["pieces"].as_array().expect("pieces");
    assert_eq!(pieces.len(), 2);
    assert_eq!(
        (pieces[0]["start"].as_str(), pieces[0]["end"].as_str()),
        (Some("start"), Some("sextactic"))
    );
    assert_eq!(
        (pieces[1]["start"].as_str(), pieces[1]["end"].as_str()),
        (Some("sextactic"), Some("end"))
    );
    check_fit_arcs(&v);
    // The point-symmetric cubic (0,0) (1,2) (2,−2) (3,0): its inflection is at t = 1/2.
    let v = json(&[
        "fit",
        "--bezier",
        "0,0 1,2 2,-2 3,0",
        "--tolerance",
        "1e-4",
        "--json",
    ]);
    let s = inner(&v, "inflection");
    assert_eq!(s.len(), 1, "{:?}", reasons(&v));
    assert!((s[0] - 0.5).abs() < 1e-12);
    check_fit_arcs(&v);
    // The cusp of C (0,0) (1,1) (0,1) (1,0) at t = 1/2.
    let v = json(&[
        "fit",
        "--bezier",
        "0,0 1,1 0,1 1,0",
        "--tolerance",
        "1e-4",
        "--json",
    ]);
    let s = inner(&v, "cusp");
    assert_eq!(s.len(), 1, "{:?}", reasons(&v));
    assert!((s[0] - 0.5).abs() < 1e-9);
    check_fit_arcs(&v);
    // A corner: a cubic then a line meeting at an angle (an SVG path; joint at t = 1).
    let svg = tmp("corner.svg");
    std::fs::write(
        &svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M 0 0 C 1 -2 3 -2.5 4 -2 L 8 -3"/></svg>"#,
    )
    .expect("write");
    let v = json(&[
        "fit",
        svg.to_str().expect("utf-8"),
        "--tolerance",
        "1e-4",
        "--json",
    ]);
    let s = inner(&v, "corner");
    assert_eq!(s, vec![1.0], "{:?}", reasons(&v));
    check_fit_arcs(&v);
    let types: Vec<&str> = v["arcs"]
        .as_array()
        .expect("arcs")
        .iter()
        .filter_map(|a| a["type"].as_str())
        .collect();
    assert_eq!(
        types.last(),
        Some(&"line"),
        "the straight leg is a line arc"
    );
}

/// README: `polyline --json`'s `splits` are the inflection parameters, `k` and `kappa_m` are
/// `null` where a quadruple straddles an inflection; `-o` writes the curve and the polyline.
#[test]
fn polyline_json_splits_and_nulls_and_svg_output() {
    // The two-inflection asset: its inflections by bisection on det(f', f'') here.
    let (arg, b) = asset("two-inflections.json");
    let d = |t: f64| {
        let f = b.derivs(t, 2);
        det(f[1], f[2])
    };
    let mut roots = vec![];
    let n = 1000;
    for i in 0..n {
        let (mut lo, mut hi) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
        if d(lo) * d(hi) < 0.0 {
            for _ in 0..100 {
                let m = 0.5 * (lo + hi);
                if d(lo) * d(m) <= 0.0 { hi = m } else { lo = m }
            }
            roots.push(0.5 * (lo + hi));
        }
    }
    assert_eq!(roots.len(), 2);
    let out = tmp("polyline.svg");
    let v = json(&[
        "polyline",
        "--bezier",
        &arg,
        "-n",
        "50",
        "--json",
        "-o",
        out.to_str().expect("utf-8"),
    ]);
    let splits: Vec<f64> = v["splits"]
        .as_array()
        .expect("splits")
        .iter()
        .map(|x| x.as_f64().expect("t"))
        .collect();
    assert_eq!(splits.len(), 2);
    for (s, r) in splits.iter().zip(&roots) {
        assert!((s - r).abs() < 1e-10, "{s} vs {r}");
    }
    let k = v["k"].as_array().expect("k");
    let km = v["kappa_m"].as_array().expect("kappa_m");
    assert_eq!((k.len(), km.len()), (51, 51));
    let pieces = v["pieces"].as_array().expect("pieces");
    for pc in &pieces[..2] {
        // The shared vertex j: the quadruples x_{j−2..j+1} and x_{j−1..j+2} straddle it.
        let j = pc["last"].as_u64().expect("last") as usize;
        for i in [j - 1, j] {
            assert!(
                k[i].is_null() && km[i].is_null(),
                "k_{i} straddles an inflection"
            );
        }
        assert!(k[j - 2].is_number() && k[j + 1].is_number());
    }
    let text = std::fs::read_to_string(&out).expect("svg written");
    assert!(
        text.contains("id=\"curve\"") && text.contains("id=\"polyline\""),
        "{text}"
    );
    let nums = numbers(&polyline_data(&text));
    let verts: Vec<f64> = v["vertices"]
        .as_array()
        .expect("vertices")
        .iter()
        .flat_map(|p| [p[0].as_f64().expect("x"), -p[1].as_f64().expect("y")])
        .collect();
    assert_eq!(
        nums.iter().map(|n| n.1).collect::<Vec<_>>(),
        verts,
        "the vertices, exactly"
    );
}

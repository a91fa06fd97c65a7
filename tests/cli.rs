//! End-to-end runs of the `conica` binary.

use std::process::Command;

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

#[test]
fn info_json_reports_planted_inflection() {
    // The cubic (u, u³ − 1.5u² + 0.6u) written as a Bézier: y'' = 6u − 3, one inflection at u = ½.
    // Power → Bernstein for degree 3: b0 = p0, b1 = p0 + p1/3, b2 = p0 + 2p1/3 + p2/3, b3 = Σp.
    let y = [0.0, 0.6, -1.5, 1.0];
    let b = [
        y[0],
        y[0] + y[1] / 3.0,
        y[0] + 2.0 * y[1] / 3.0 + y[2] / 3.0,
        y.iter().sum::<f64>(),
    ];
    let arg = format!(
        "0,{} {},{} {},{} 1,{}",
        b[0],
        1.0 / 3.0,
        b[1],
        2.0 / 3.0,
        b[2],
        b[3]
    );
    let (code, out, err) = conica(&["info", "--bezier", &arg, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["kind"], "bezier");
    assert_eq!(v["degree"], 3);
    let infl = v["inflections"].as_array().expect("array");
    assert_eq!(infl.len(), 1);
    assert!((infl[0]["t"].as_f64().expect("t") - 0.5).abs() < 1e-12);
    // Euclidean length of a straight segment in a second call.
    let (code, out, _) = conica(&["info", "--bezier", "0,0 3,4", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert!((v["length"].as_f64().expect("length") - 5.0).abs() < 1e-12);
}

#[test]
fn info_on_a_formula_with_negative_range() {
    // The ellipse (2 cos t, sin t) on [−3π/4, 3π/4]: affine length (ab)^(1/3) · 3π/2.
    let (code, out, err) = conica(&[
        "info",
        "--expr",
        "2*cos(t); sin(t)",
        "--range",
        "-3*pi/4,3*pi/4",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let r = v["affine_length"].as_f64().expect("number");
    let exact = 2f64.cbrt() * 1.5 * std::f64::consts::PI;
    assert!((r - exact).abs() < 1e-11 * exact, "{r} vs {exact}");
    assert_eq!(v["inflections"].as_array().map(Vec::len), Some(0));
    // Text output mentions the same numbers.
    let (code, text, _) = conica(&[
        "info",
        "--expr",
        "2*cos(t); sin(t)",
        "--range",
        "-3*pi/4,3*pi/4",
    ]);
    assert_eq!(code, 0);
    assert!(text.contains("inflections: 0"), "{text}");
}

#[test]
fn errors_go_to_stderr_with_nonzero_exit() {
    let (code, out, err) = conica(&["info", "--expr", "t*cos(t; t", "--range", "0,1"]);
    assert_ne!(code, 0);
    assert!(out.is_empty());
    // The README quotes this line.
    assert_eq!(
        err.trim_end(),
        "error: --expr/--range: formula: expected ')' at column 7, found ';'"
    );
    let (code, _, err) = conica(&["info", "--bezier", "0,0 1,nan"]);
    assert_ne!(code, 0);
    assert!(err.contains("non-finite"), "{err}");
    let (code, _, err) = conica(&["info", "--bezier", "0,0 1"]);
    assert_ne!(code, 0);
    assert!(err.contains("pairs"), "{err}");
    let (code, _, err) = conica(&["info"]);
    assert_ne!(code, 0);
    assert!(err.contains("no input curve"), "{err}");
    let (code, _, _) = conica(&["info", "--bogus"]);
    assert_eq!(code, 2);
}

#[test]
fn polyline_json_is_an_affine_arc_length_polyline_on_the_curve() {
    use conica::geom::Bezier;
    use glam::DVec2;
    let pts = "0,0 4,-1 8,0 11,3 12,7 10,10 6,11 2,9.5 0,6";
    let (code, out, err) = conica(&["polyline", "--bezier", pts, "-n", "30", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let verts: Vec<DVec2> = v["vertices"]
        .as_array()
        .expect("vertices")
        .iter()
        .map(|p| DVec2::new(p[0].as_f64().expect("x"), p[1].as_f64().expect("y")))
        .collect();
    assert_eq!(verts.len(), 31);
    let params: Vec<f64> = v["params"]
        .as_array()
        .expect("params")
        .iter()
        .map(|t| t.as_f64().expect("t"))
        .collect();
    assert_eq!(params.len(), 31);
    assert_eq!(v["k"].as_array().map(Vec::len), Some(31));
    assert_eq!(v["kappa_m"].as_array().map(Vec::len), Some(31));
    assert!(v["k"][0].is_null());
    // Independent checks: each vertex is the curve at its parameter; the areas A_i recomputed
    // from the vertices are all the reported A; k_i recomputed by eq. (4) matches.
    let b = Bezier::new(
        pts.split(' ')
            .map(|p| {
                let (x, y) = p.split_once(',').expect("pair");
                DVec2::new(x.parse().expect("x"), y.parse().expect("y"))
            })
            .collect(),
    )
    .expect("finite");
    // Vertices lie on the parabolic replacement curve (Käferböck 4.1), within its tiny distance
    // from the curve: 1e-8 of the curve's size (≈ 12) here. The last vertex may lie past the
    // curve's end, on the continued last parabola (A = (S/n)³, Käferböck 4.2): checked apart.
    assert!((verts[30] - b.eval(1.0)).length() < 0.1, "{}", verts[30]);
    for (x, t) in verts.iter().zip(&params).take(30) {
        assert!(
            (b.eval(*t) - *x).length() < 1e-8 * 12.0,
            "{x} vs {}",
            b.eval(*t)
        );
    }
    let a = v["pieces"][0]["A"].as_f64().expect("A");
    for i in 1..30 {
        let ai = (verts[i] - verts[i - 1]).perp_dot(verts[i + 1] - verts[i]);
        assert!((ai - a).abs() < 1e-9 * a.abs(), "A_{i} = {ai} vs {a}");
    }
    for i in 1..29 {
        let bi = (verts[i] - verts[i - 1]).perp_dot(verts[i + 2] - verts[i + 1]);
        let k = 2.0 - bi / a;
        let got = v["k"][i].as_f64().expect("k_i defined inside");
        assert!((got - k).abs() < 1e-9, "k_{i}: {got} vs {k}");
        let km = v["kappa_m"][i].as_f64().expect("kappa_m");
        assert!((km - k / a.cbrt().powi(2)).abs() < 1e-9 * km.abs().max(1.0));
    }
    // A straight line is an error, not a panic.
    let (code, _, err) = conica(&["polyline", "--bezier", "0,0 1,1 2,2", "-n", "10"]);
    assert_ne!(code, 0);
    assert!(err.contains("straight"), "{err}");
}

/// Built without the `gui` feature (`.ci/run` runs this file that way too): the command line
/// works, the window and the renderer say that they are not in this build.
#[cfg(not(feature = "gui"))]
#[test]
fn without_the_gui_feature_the_window_and_renderer_say_so() {
    let (code, _, err) = conica(&[]);
    assert_eq!(code, 2);
    assert!(err.contains("without the `gui` feature"), "{err}");
    let out = std::env::temp_dir().join(format!("conica-nogui-{}.png", std::process::id()));
    let (code, _, err) = conica(&[
        "render",
        "--bezier",
        "0,0 1,2 3,0",
        "-o",
        out.to_str().expect("utf-8"),
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("no renderer"), "{err}");
    assert!(!out.exists(), "nothing written");
    let (code, out, err) = conica(&["info", "--bezier", "0,0 3,4", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert!((v["length"].as_f64().expect("length") - 5.0).abs() < 1e-12);
}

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
    assert!(
        err.contains("column 7") && err.contains("expected ')'"),
        "{err}"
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

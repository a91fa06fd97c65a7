//! Every kind of error a user can cause from the command line, end to end: the message on stderr
//! names its category and its case with the case's data (the parameter of a corner or a cusp,
//! the offending value, the counts), and the exit code is non-zero. Each expected message is
//! built here from the input (closed forms for the parameters), not copied from a run.

use std::f64::consts::PI;
use std::process::Command;

fn conica(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_conica"))
        .args(args)
        .output()
        .expect("spawn conica");
    assert!(
        out.stdout.is_empty() || !out.status.success(),
        "expected a failure: {args:?}"
    );
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The stderr of a failing run, checked for a non-zero exit and no panic.
fn error_of(args: &[&str]) -> String {
    let (code, err) = conica(args);
    assert_ne!(code, 0, "{args:?} succeeded: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    err
}

fn expect(args: &[&str], want: &str) {
    let err = error_of(args);
    assert!(err.contains(want), "{args:?}:\n got  {err}\n want {want}");
}

/// A temporary SVG with one path.
fn svg_with_path(name: &str, d: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("conica-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(name);
    std::fs::write(
        &path,
        format!(r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="-10 -10 40 40"><path d="{d}"/></svg>"#),
    )
    .expect("write svg");
    path
}

const CUBIC: &str = "0,0 1,2 3,2 4,0";

#[test]
fn non_finite_control_point_names_its_index_and_value() {
    expect(
        &["polyline", "--bezier", "0,0 1,2 nan,2 4,0"],
        "non-finite input: control point 2 is (NaN, 2)",
    );
    expect(
        &["fit", "--bezier", "0,0 inf,2 4,0", "-t", "0.1"],
        "non-finite input: control point 1 is (inf, 2)",
    );
}

#[test]
fn too_few_control_points_say_how_many() {
    expect(
        &["info", "--bezier", "3,4"],
        "invalid input: a Bézier curve needs at least 2 control points, got 1",
    );
}

#[test]
fn tolerance_out_of_range_names_the_tolerance_its_range_and_value() {
    expect(
        &["polyline", "--bezier", CUBIC, "--tolerance", "2"],
        "invalid input: golden-section tolerance must be in (0, 1), got 2",
    );
}

#[test]
fn too_few_samples_for_the_edges() {
    expect(
        &["polyline", "--bezier", CUBIC, "-n", "10", "--samples", "5"],
        "invalid input: 5 samples are too few for 10 edges (need at least n + 1)",
    );
}

#[test]
fn a_straight_curve_is_straight() {
    // Collinear control points: det(f', f'') ≡ 0.
    expect(
        &["polyline", "--bezier", "0,0 1,1 3,3"],
        "degenerate curve: the curve is straight (det(f', f'') ≡ 0)",
    );
}

#[test]
fn a_nearly_straight_curve_reports_its_affine_and_euclidean_length() {
    // The parabola 0,0 1,h 2,0 with h = 1e-13: det(f', f'') = 4 det(P1 − P0, P2 − P1) = −8h, so
    // its affine arc length is (8h)^(1/3) over u ∈ [0, 1]; its length is 2 to rounding.
    let err = error_of(&["polyline", "--bezier", "0,0 1,1e-13 2,0"]);
    let prefix = "degenerate curve: the curve is straight: affine arc length ";
    let at = err.find(prefix).unwrap_or_else(|| panic!("{err}"));
    let rest = &err[at + prefix.len()..];
    let (s, rest) = rest.split_once(" for Euclidean length ").expect("length");
    let s: f64 = s.parse().expect("affine length");
    let len: f64 = rest.trim().parse().expect("euclidean length");
    let want = (8e-13f64).cbrt();
    assert!((s - want).abs() < 1e-6 * want, "{s} vs {want}");
    assert!((len - 2.0).abs() < 1e-9, "{len}");
}

#[test]
fn a_single_point_is_a_single_point() {
    expect(
        &["polyline", "--bezier", "1,1 1,1 1,1"],
        "degenerate curve: the curve is a single point",
    );
    expect(
        &["fit", "--bezier", "1,1 1,1", "-t", "0.1"],
        "degenerate curve: the curve is a single point",
    );
}

#[test]
fn too_many_inflections_for_n_lists_them() {
    // (t, sin t) on [0, 7] inflects at π and 2π: three pieces need three edges.
    expect(
        &[
            "polyline",
            "--expr",
            "t; sin(t)",
            "--range",
            "0,7",
            "-n",
            "2",
        ],
        &format!(
            "degenerate curve: 2 inflections at t = {:.4}, {:.4} need at least 3 edges, got 2",
            PI,
            2.0 * PI
        ),
    );
}

#[test]
fn cusps_are_named_with_their_parameters() {
    // The astroid (cos³t, sin³t) has cusps at t = π/2 and π (f' = 0) and no inflections.
    expect(
        &[
            "polyline",
            "--expr",
            "cos(t)^3; sin(t)^3",
            "--range",
            "0.3,3.5",
            "-n",
            "2",
        ],
        &format!(
            "degenerate curve: 2 cusps at t = {:.4}, {:.4} need at least 3 edges, got 2",
            0.5 * PI,
            PI
        ),
    );
}

#[test]
fn a_failure_at_a_corner_names_the_corner() {
    // Two parabolic arcs meeting at (0, 6) at an angle: the path's parameter is 1 there.
    let svg = svg_with_path("corner.svg", "M0 0 Q5 2 0 6 Q2 11 -3 15");
    let file = svg.to_str().expect("utf-8 path");
    let err = error_of(&["polyline", file, "-n", "20"]);
    assert!(err.contains("degenerate curve: piece 0: "), "{err}");
    assert!(
        err.contains(
            "the curve has 1 corner(s), at t = 1.0000, and affine arc length polylines need a \
             curve without corners (split it there)"
        ),
        "{err}"
    );
}

#[test]
fn no_arc_within_a_tolerance_below_rounding() {
    expect(
        &["fit", "--bezier", CUBIC, "-t", "1e-300"],
        "no convergence: no arc from t = 0 is within ε = 1e-300",
    );
}

#[test]
fn formula_errors_name_the_coordinate_order_and_parameter() {
    // √t has an infinite derivative at 0.
    expect(
        &["info", "--expr", "t; sqrt(t)", "--range", "0,1"],
        "the 1st derivative of y(t) is inf at t = 0",
    );
    expect(
        &["info", "--expr", "t; t^2", "--range", "1,1"],
        "range: need finite a < b, got a = 1, b = 1",
    );
}

#[test]
fn vertices_that_run_past_the_end_say_where() {
    // A parabolic arc, a straight stretch (affine arc length 0) and another arc, joined with
    // continuous tangents: the equal-area construction cannot follow the line.
    let svg = svg_with_path("stretch.svg", "M0 0 Q5 0 10 5 L20 15 Q25 20 35 20");
    let file = svg.to_str().expect("utf-8 path");
    let err = error_of(&["polyline", file, "-n", "10"]);
    let prefix = "degenerate curve: piece 0: vertices run past the curve's end (τ = ";
    let at = err.find(prefix).unwrap_or_else(|| panic!("{err}"));
    let tau: f64 = err[at + prefix.len()..]
        .split(')')
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{err}"));
    // n = 10 takes the default 65 samples: the replacement curve f̃ has 64 arcs, τ ∈ [0, 64].
    assert!(tau > 64.0, "{tau}");
    assert!(err.contains("irregular for n = 10"), "{err}");
}

#[test]
fn a_construction_that_leaves_the_curve_says_after_how_many_edges() {
    // Two quarter turns joined by a straight stretch with a sharp bend into it.
    let svg = svg_with_path(
        "leaves.svg",
        "M0 0 C10 0 10 0 10 10 L10 30 C10 40 10 40 20 40",
    );
    let file = svg.to_str().expect("utf-8 path");
    let err = error_of(&["polyline", file, "-n", "10"]);
    let prefix = "degenerate curve: piece 0: the construction with A = ";
    let at = err.find(prefix).unwrap_or_else(|| panic!("{err}"));
    let rest = &err[at + prefix.len()..];
    let (area, rest) = rest.split_once(" leaves the curve after ").expect("leaves");
    let area: f64 = area.parse().expect("A");
    assert!(area.is_finite() && area != 0.0, "{area}");
    let (built, rest) = rest.split_once(" of 10 edges").expect("of 10 edges");
    let built: usize = built.parse().expect("built");
    assert!(built < 10, "{built}");
    assert!(
        rest.starts_with(" (curve too short or too curved for n = 10"),
        "{err}"
    );
}

/// A UFO (written by norad into a fresh temporary folder `tag`) with one glyph 'a' of one
/// closed contour; returns the folder, the UFO and the path of an output UFO that does not exist.
fn one_glyph_ufo(
    tag: &str,
    points: &[(f64, f64, norad::PointType)],
) -> (std::path::PathBuf, std::path::PathBuf, std::path::PathBuf) {
    let dir = std::env::temp_dir().join(format!("conica-errors-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    let ufo = dir.join("in.ufo");
    let mut font = norad::Font::new();
    let mut g = norad::Glyph::new("a");
    g.contours.push(norad::Contour::new(
        points
            .iter()
            .map(|&(x, y, t)| norad::ContourPoint::new(x, y, t, false, None, None))
            .collect(),
        None,
    ));
    font.default_layer_mut().insert_glyph(g);
    font.save(&ufo).expect("save");
    let out = dir.join("never.ufo");
    (dir, ufo, out)
}

/// `font-quadratic IN OUT -t tol` fails with `want`, and writes nothing.
fn expect_font_error(tag: &str, points: &[(f64, f64, norad::PointType)], tol: &str, want: &str) {
    let (dir, ufo, out) = one_glyph_ufo(tag, points);
    expect(
        &[
            "font-quadratic",
            ufo.to_str().expect("utf-8 path"),
            out.to_str().expect("utf-8 path"),
            "-t",
            tol,
        ],
        want,
    );
    assert!(!out.exists(), "nothing written");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_font_segment_that_is_a_point_is_named() {
    // A closed contour whose second segment (from its second on-curve point) is a cubic with
    // all four points at (100, 0): no tangent for the run that ends there.
    use norad::PointType::{Curve, Line, OffCurve};
    expect_font_error(
        "font",
        &[
            (0.0, 0.0, Line),
            (100.0, 0.0, Line),
            (100.0, 0.0, OffCurve),
            (100.0, 0.0, OffCurve),
            (100.0, 0.0, Curve),
            (50.0, 80.0, Line),
        ],
        "1",
        "glyph 'a', contour 0: degenerate curve: segment 1 is a point (a run that starts or ends \
         there needs its tangent)",
    );
}

#[test]
fn a_font_cusp_that_halving_cannot_pass_names_its_parameter() {
    // The cubic P0 = P1 = (1000, 0), P2 = (1000, 3e-11), P3 = (1000, -3e-11) has
    // f'(1/2) = (3/4)(P3 + P2 − P1 − P0) = 0: a cusp at t = 1/2. No run is certified within
    // 1e-14 (a tenth of the spacing of f64 numbers at 1000, 2^-43 ≈ 1.1e-13), so the conversion
    // halves the segment; the half up to the cusp has its control points within 7.5e-12 of its
    // end, below the tangent threshold (1e-14 of the coordinates' size, 1e-11): no tangent there.
    use norad::PointType::{Curve, Line, OffCurve};
    expect_font_error(
        "cusp",
        &[
            (0.0, 0.0, Line),
            (1000.0, 0.0, Line),
            (1000.0, 0.0, OffCurve),
            (1000.0, 3e-11, OffCurve),
            (1000.0, -3e-11, Curve),
            (500.0, 800.0, Line),
        ],
        "1e-14",
        &format!(
            "glyph 'a', contour 0: degenerate curve: a cusp at t = {} (f' = 0)",
            0.5
        ),
    );
}

#[test]
fn no_run_certified_within_a_tolerance_below_rounding() {
    // An arc of size 1e-8 at x = 1000, where f64 numbers are 2^-43 ≈ 1.1e-13 apart: no run, and
    // no half of it down to the last halving, is certified within 1e-14.
    use norad::PointType::{Curve, Line, OffCurve};
    expect_font_error(
        "no-run",
        &[
            (0.0, 0.0, Line),
            (1000.0, 0.0, Line),
            (1000.0 + 3e-9, 4e-9, OffCurve),
            (1000.0 + 7e-9, 4e-9, OffCurve),
            (1000.0 + 1e-8, 0.0, Curve),
            (500.0, 800.0, Line),
        ],
        "1e-14",
        &format!(
            "glyph 'a', contour 0: no convergence: no run is certified within {:e} (the search \
             gave up at its ceiling)",
            1e-14
        ),
    );
}

#[test]
fn a_tolerance_far_below_rounding_is_a_clear_error_not_an_overflow() {
    // -t 1e-300 on an ordinary arc: the T^(-1/3) prediction of the point count (about 1e100)
    // overflowed `2 * predicted` (a panic in debug builds); now it is capped at the most points
    // a run may have, and the search ends with the no-run error.
    use norad::PointType::{Curve, Line, OffCurve};
    expect_font_error(
        "tiny-tol",
        &[
            (0.0, 0.0, Line),
            (100.0, 0.0, Line),
            (160.0, 0.0, OffCurve),
            (200.0, 40.0, OffCurve),
            (200.0, 100.0, Curve),
            (50.0, 80.0, Line),
        ],
        "1e-300",
        &format!(
            "glyph 'a', contour 0: no convergence: no run is certified within {:e} (the search \
             gave up at its ceiling)",
            1e-300
        ),
    );
}

#[test]
fn compatible_g2_masters_without_a_common_count_are_named() {
    // Two masters of one glyph, --compatible --smooth at T = 1e-7 (found by a random search over
    // master pairs): master A's cubic is exactly a parabola (control point (84.34, 82.63) degree
    // elevated), master B runs almost straight past its end (to x ≈ 377) and folds back to it
    // (end tangent reversed). Each converts alone at this T (A with 4 stored points, B with 53),
    // and the two convert under --compatible without --smooth; with --smooth the segment is
    // halved 8 times and a piece still has no count, among the 16 tried above the masters'
    // minimal counts, whose G2 runs certify both within T. (The pair of the last stop, at
    // T = 1e-6, converts since the G2 fit accepts its equal-area rows within their rounding.)
    use norad::PointType::{Curve, Line, OffCurve};
    let master = |tag: &str, p1: (f64, f64), p2: (f64, f64)| {
        one_glyph_ufo(
            tag,
            &[
                (0.0, 0.0, Line),
                (p1.0, p1.1, OffCurve),
                (p2.0, p2.1, OffCurve),
                (300.0, 0.0, Curve),
                (150.0, -400.0, Line),
            ],
        )
    };
    let (dir_a, in_a, out_a) = master(
        "common-a",
        (56.224_754_597_630_92, 55.086_726_104_185_49),
        (156.224_754_597_630_92, 55.086_726_104_185_49),
    );
    let (dir_b, in_b, out_b) = master(
        "common-b",
        (334.357_060_381_024_8, 6.709_674_081_797_035e-5),
        (376.746_950_284_406, 0.000_753_555_817_937_952_3),
    );
    let path = |p: &std::path::Path| p.to_str().expect("utf-8 path").to_string();
    let args = [
        "font-quadratic".to_string(),
        path(&in_a),
        path(&out_a),
        path(&in_b),
        path(&out_b),
        "--compatible".to_string(),
        "--smooth".to_string(),
        "-t".to_string(),
        "1e-7".to_string(),
    ];
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    expect(
        &args,
        &format!(
            "glyph 'a', contour 0: no convergence: no common count certifies every master within \
             {:e}",
            1e-7
        ),
    );
    assert!(!out_a.exists() && !out_b.exists(), "nothing written");
    // Each master alone, and the two without --smooth, convert.
    let converts = |a: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_conica"))
            .args(a)
            .output()
            .expect("spawn conica");
        assert!(
            out.status.success(),
            "{a:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    let t = ["-t", "1e-7"];
    for (input, output) in [(&in_a, &out_a), (&in_b, &out_b)] {
        let (i, o) = (path(input), path(output));
        converts(&[&["font-quadratic", &i, &o, "--smooth"][..], &t].concat());
    }
    converts(&[&args[..6], &t].concat());
    let _ = std::fs::remove_dir_all(&dir_a);
    let _ = std::fs::remove_dir_all(&dir_b);
}

#[test]
fn a_project_path_segment_of_five_points_is_refused() {
    // A project file whose path's second segment has 5 control points (a quartic): paths hold
    // lines, quadratics and cubics only.
    use conica::app::document::{CurveItem, Document};
    use conica::geom::Bezier;
    use conica::geom::path::Path;
    let v = glam::DVec2::new;
    let segs = vec![
        Bezier::new(vec![v(0.0, 0.0), v(1.0, 2.0), v(3.0, 2.0), v(4.0, 0.0)]).expect("cubic"),
        Bezier::new(vec![v(4.0, 0.0), v(6.0, -1.0), v(8.0, 0.0)]).expect("quadratic"),
    ];
    let path = Path::from_beziers(segs, false).expect("path");
    let doc = Document {
        curves: vec![CurveItem::new("p", path.into())],
        ..Document::default()
    };
    let text = conica::app::project::project_to_string(&doc).expect("project");
    let mut val: serde_json::Value = serde_json::from_str(&text).expect("json");
    let seg = &mut val["document"]["curves"][0]["curve"]["path"]["segments"][1]["points"];
    assert_eq!(seg.as_array().map(Vec::len), Some(3), "{seg}");
    *seg = serde_json::json!([
        [4.0, 0.0],
        [5.0, -1.0],
        [6.0, -1.0],
        [7.0, -1.0],
        [8.0, 0.0]
    ]);
    let dir = std::env::temp_dir().join(format!("conica-errors-seg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join("quartic.conica.json");
    std::fs::write(&file, serde_json::to_string(&val).expect("json")).expect("write");
    expect(
        &["info", file.to_str().expect("utf-8 path")],
        &format!(
            "invalid input: path segment {} has {} control points; lines, quadratics and cubics \
             (2 to 4) are allowed",
            1, 5
        ),
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_export_option_out_of_range_names_it_and_its_value() {
    let dir = std::env::temp_dir().join(format!("conica-errors-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let out = dir.join("never.svg");
    expect(
        &[
            "export",
            "--bezier",
            CUBIC,
            "-o",
            out.to_str().expect("utf-8 path"),
            "--approx-tolerance",
            "0",
        ],
        &format!("export: tolerance must be a positive number, got {}", 0.0),
    );
    assert!(!out.exists(), "nothing written");
    let _ = std::fs::remove_dir_all(&dir);
}

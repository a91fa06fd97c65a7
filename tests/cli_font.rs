//! The command line on fonts (issue 18): `info FONT --glyph/--char`, fonts as the input of other
//! commands, `font-quadratic` end to end (and nothing written when it fails).

use std::path::{Path, PathBuf};
use std::process::Command;

fn conica(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_conica"))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn shared(rel: &str) -> String {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    for c in [
        here.join("../shared/data"),
        here.join("shared/data"),
        PathBuf::from("/work/shared/data"),
    ] {
        if c.is_dir() {
            return c.join(rel).display().to_string();
        }
    }
    panic!("shared/data not found beside the repository");
}

#[test]
fn info_and_inputs_from_fonts() {
    let otf = shared("fonts/NimbusRoman-Regular.otf");
    let (ok, out, err) = conica(&["info", &otf]);
    assert!(ok, "{err}");
    assert!(
        out.contains("units per em: 1000") && out.contains("glyphs:"),
        "{out}"
    );
    let (ok, out, err) = conica(&["info", &otf, "--char", "B", "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["glyph"]["name"], "B");
    assert_eq!(v["kind"], "path");
    let ttf = shared("fonts/DejaVuSans.ttf");
    let (ok, out, err) = conica(&["info", &ttf, "--glyph", "g", "--curve", "1"]);
    assert!(ok, "{err}");
    assert!(out.contains("quadratics"), "{out}");
    // A glyph is an input like any other: the conic spline of a contour of 'o'.
    let (ok, out, err) = conica(&[
        "fit",
        &otf,
        "--char",
        "o",
        "--kind",
        "parabolic",
        "--tolerance",
        "0.5",
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert!(v["max_hausdorff"].as_f64().expect("h") <= 0.5);
    // Errors.
    let (ok, _, err) = conica(&["info", &otf, "--glyph", "nonesuch"]);
    assert!(!ok && err.contains("no glyph named 'nonesuch'"), "{err}");
    let (ok, _, err) = conica(&["info", &otf, "--char", "日"]);
    assert!(!ok && err.contains("U+65E5"), "{err}");
    let (ok, _, err) = conica(&["fit", &otf, "--kind", "conic", "--tolerance", "1"]);
    assert!(!ok && err.contains("--glyph NAME or --char C"), "{err}");
}

#[test]
fn font_quadratic_end_to_end_and_nothing_written_on_error() {
    let dir = std::env::temp_dir().join(format!("conica-cli-font-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let otf = shared("fonts/NimbusRoman-Regular.otf");
    let out = dir.join("q.ufo");
    let o = out.display().to_string();
    let (ok, text, err) = conica(&[
        "font-quadratic",
        &otf,
        &o,
        "--tolerance",
        "0.5",
        "--mode",
        "contour",
        "--chars",
        "Bo8",
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    assert_eq!(v["glyphs"], 3);
    assert!(v["worst_distance"].as_f64().expect("d") <= 0.5);
    assert!(v["points_out"].as_u64() < v["points_in"].as_u64());
    let ufo = norad::Font::load(&out).expect("a UFO");
    assert_eq!(ufo.default_layer().len(), 3);
    // --smooth: G2 runs, within T.
    let (ok, text, err) = conica(&[
        "font-quadratic",
        &otf,
        &o,
        "--tolerance",
        "0.5",
        "--mode",
        "contour",
        "--smooth",
        "--chars",
        "Bo8S",
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    assert_eq!(v["glyphs"], 4);
    assert!(v["worst_distance"].as_f64().expect("d") <= 0.5);
    // Converting again replaces it.
    let (ok, _, err) = conica(&["font-quadratic", &otf, &o, "-t", "1", "--glyphs", "A"]);
    assert!(ok, "{err}");
    assert_eq!(
        norad::Font::load(&out)
            .expect("a UFO")
            .default_layer()
            .len(),
        1
    );
    // A bad input writes nothing: not a font; a UFO with an open contour.
    let junk = dir.join("junk.otf");
    std::fs::write(&junk, b"not a font").expect("write");
    let o2 = dir.join("never.ufo");
    let (ok, _, err) = conica(&[
        "font-quadratic",
        &junk.display().to_string(),
        &o2.display().to_string(),
        "-t",
        "1",
    ]);
    assert!(!ok && err.contains("not a readable font"), "{err}");
    assert!(!o2.exists());
    let open = dir.join("open.ufo");
    let mut f = norad::Font::new();
    let mut g = norad::Glyph::new("a");
    let p = |x: f64, y: f64, t| norad::ContourPoint::new(x, y, t, false, None, None);
    use norad::PointType::{Curve, Line, Move, OffCurve};
    g.contours.push(norad::Contour::new(
        vec![
            p(0.0, 0.0, Move),
            p(10.0, 40.0, OffCurve),
            p(30.0, 40.0, OffCurve),
            p(40.0, 0.0, Curve),
            p(60.0, 0.0, Line),
        ],
        None,
    ));
    f.default_layer_mut().insert_glyph(g);
    f.save(&open).expect("save");
    let (ok, _, err) = conica(&[
        "font-quadratic",
        &open.display().to_string(),
        &o2.display().to_string(),
        "-t",
        "1",
    ]);
    assert!(!ok && err.contains("an open contour"), "{err}");
    assert!(!o2.exists());
    // A truncated font (cut in its CFF table), a missing glyph, a lone off-curve point: a clear
    // error, nothing written.
    let bytes = std::fs::read(&otf).expect("font");
    let cut = dir.join("cut.otf");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).expect("write");
    let (ok, _, err) = conica(&[
        "font-quadratic",
        &cut.display().to_string(),
        &o2.display().to_string(),
        "-t",
        "1",
    ]);
    assert!(
        !ok && (err.contains("not a readable font") || err.contains("broken outline data")),
        "{err}"
    );
    assert!(!o2.exists());
    let (ok, _, err) = conica(&[
        "font-quadratic",
        &otf,
        &o2.display().to_string(),
        "-t",
        "1",
        "--glyphs",
        "A,no-such-glyph",
    ]);
    assert!(
        !ok && err.contains("no glyph named 'no-such-glyph'"),
        "{err}"
    );
    assert!(!o2.exists());
    let lone = dir.join("lone.ufo");
    let mut f = norad::Font::new();
    let mut g = norad::Glyph::new("a");
    g.contours
        .push(norad::Contour::new(vec![p(10.0, 10.0, OffCurve)], None));
    f.default_layer_mut().insert_glyph(g);
    f.save(&lone).expect("save");
    let (ok, _, err) = conica(&[
        "font-quadratic",
        &lone.display().to_string(),
        &o2.display().to_string(),
        "-t",
        "1",
    ]);
    assert!(!ok && err.contains("off-curve"), "{err}");
    assert!(!o2.exists());
    // No stray temporary directories are left beside the output.
    let stray: Vec<_> = std::fs::read_dir(&dir)
        .expect("dir")
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(stray.is_empty(), "{stray:?}");
    let (ok, _, err) = conica(&["font-quadratic", &otf, &o, "-t", "0"]);
    assert!(
        !ok && err.contains("--tolerance must be a positive number"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn compatible_identical_masters_are_each_the_single_master_conversion() {
    // Two copies of one font under --compatible: every run's minimal count is the same in both,
    // so the common count is that count, and each master's run with it must be the one the
    // single-master conversion writes (before run_with_count ran the count search's trial, a run
    // that the search had certified from its starting or early-stopped fit came back from the
    // full fit beyond T and got a point more: 4 134 points against 4 130 for these glyphs at
    // T = 0.01 --smooth). Compared glyph by glyph, every point.
    let dir = std::env::temp_dir().join(format!("conica-cli-compat-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let otf = shared("fonts/NimbusRoman-Regular.otf");
    let path = |name: &str| dir.join(name).display().to_string();
    let chars = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
    for (mode, smooth) in [("segment", true), ("contour", false), ("contour", true)] {
        let mut single = vec![
            "font-quadratic",
            &otf,
            "",
            "-t",
            "0.01",
            "--mode",
            mode,
            "--chars",
            chars,
        ];
        if smooth {
            single.push("--smooth");
        }
        let (s, a, b) = (path("single.ufo"), path("a.ufo"), path("b.ufo"));
        single[2] = &s;
        let (ok, _, err) = conica(&single);
        assert!(ok, "{err}");
        let mut compat = single.clone();
        compat[2] = &a;
        compat.extend([otf.as_str(), b.as_str(), "--compatible"]);
        let (ok, _, err) = conica(&compat);
        assert!(ok, "{err}");
        let load = |p: &str| norad::Font::load(p).expect("a UFO");
        let (one, ma, mb) = (load(&s), load(&a), load(&b));
        let mut glyphs = 0;
        for g in one.default_layer().iter() {
            for m in [&ma, &mb] {
                let h = m.default_layer().get_glyph(g.name()).expect("the glyph");
                assert_eq!(
                    h.contours,
                    g.contours,
                    "{mode} smooth {smooth}: glyph {}",
                    g.name()
                );
            }
            glyphs += 1;
        }
        assert_eq!(glyphs, chars.len(), "{mode} smooth {smooth}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

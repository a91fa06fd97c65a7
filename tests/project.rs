//! Project files, atomic saves, recovery copies and the autosave limiter.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use conica::app::document::{CurveItem, Document, FitKind};
use conica::app::fileio::{AutosaveLimiter, RecoveryStore, atomic_write, atomic_write_with};
use conica::app::project::{
    ProjectError, open_project_into, project_from_str, project_to_string, read_project,
    write_project,
};
use conica::app::svg_import::{ImportOptions, import_svg};
use conica::geom::Bezier;
use conica::geom::formula::FormulaCurve;
use conica::geom::path::Path;
use glam::DVec2;

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

/// A fresh, empty folder under the target directory (removed at the start of each run).
fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("project-tests")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("mkdir");
    d
}

fn rich_document() -> Document {
    let mut doc = Document::default();
    doc.curves.push(CurveItem {
        name: "quintic".into(),
        visible: true,
        nodes: Vec::new(),
        curve: Bezier::new(vec![
            v(0.1, 0.2),
            v(1.0 / 3.0, -7e-300),
            v(2.5, 1e22),
            v(-0.0, 3.0),
            v(4.0, 5.0),
            v(6.0, 0.0),
        ])
        .expect("b")
        .into(),
    });
    doc.curves.push(CurveItem {
        name: "path «ü»".into(),
        visible: false,
        nodes: Vec::new(),
        curve: Path::from_beziers(
            vec![
                Bezier::new(vec![v(0., 0.), v(1., 2.), v(3., 0.)]).expect("q"),
                Bezier::new(vec![v(3., 0.), v(4., 1.), v(5., 1.), v(0., 0.)]).expect("c"),
            ],
            true,
        )
        .expect("path")
        .into(),
    });
    doc.curves.push(CurveItem {
        name: "formula".into(),
        visible: true,
        nodes: Vec::new(),
        curve: FormulaCurve::parse("t^2 - 1; sin(3*t)/3", "-pi/2, 3*pi/4")
            .expect("f")
            .into(),
    });
    doc.overlays.curvature_comb = true;
    doc.overlays.comb_scale = 0.123456789012345;
    doc.polyline.edges = 17;
    doc.fit.kind = FitKind::Parabolic;
    doc.fit.epsilon = 2.5e-7;
    doc.view.center = [0.1 + 0.2, -1e-5];
    doc.view.zoom = 123.456;
    doc
}

#[test]
fn project_document_project_is_byte_identical() {
    let doc = rich_document();
    let a = project_to_string(&doc).expect("write");
    assert!(a.starts_with("{\n  \"version\": 1,"), "{a}");
    let back = project_from_str(&a).expect("read");
    assert_eq!(back, doc);
    let b = project_to_string(&back).expect("write again");
    assert_eq!(a, b);
}

#[test]
fn real_files_survive_the_project_round_trip() {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let d = [
        here.join("../shared/data"),
        PathBuf::from("/work/shared/data"),
    ]
    .into_iter()
    .find(|c| c.join("svg").is_dir())
    .expect("shared/data");
    for f in ["svg/tango-edit-find.svg", "glyphs/NimbusRoman-Regular.svg"] {
        let text = std::fs::read_to_string(d.join(f)).expect("read");
        let doc = import_svg(&text, &ImportOptions::default())
            .expect("import")
            .document;
        let a = project_to_string(&doc).expect("write");
        let back = project_from_str(&a).expect("read");
        assert_eq!(back, doc, "{f}");
        assert_eq!(project_to_string(&back).expect("write"), a, "{f}");
    }
}

#[test]
fn newer_version_says_so() {
    let text = project_to_string(&rich_document())
        .expect("write")
        .replacen("\"version\": 1", "\"version\": 7", 1);
    match project_from_str(&text) {
        Err(ProjectError::NewerVersion { found: 7, .. }) => {}
        other => panic!("{other:?}"),
    }
    let msg = project_from_str(&text).expect_err("err").to_string();
    assert!(msg.contains("version 7") && msg.contains("newer"), "{msg}");
}

#[test]
fn missing_or_strange_version_is_an_error() {
    for t in [
        "{\"document\": {\"curves\": []}}",
        "{\"version\": \"1\", \"document\": {}}",
        "{\"version\": -1}",
        "{\"version\": 0, \"document\": {\"curves\": []}}",
    ] {
        assert!(
            matches!(project_from_str(t), Err(ProjectError::BadVersion { .. })),
            "{t}"
        );
    }
}

#[test]
fn broken_json_says_where() {
    // Line 3, column 14 is the stray character.
    let text = "{\n  \"version\": 1,\n  \"document\": x\n}";
    match project_from_str(text) {
        Err(ProjectError::Syntax { line, column, .. }) => assert_eq!((line, column), (3, 15)),
        other => panic!("{other:?}"),
    }
    // A structural error (a Bézier with one point) also gets a position.
    let good = project_to_string(&rich_document()).expect("write");
    let mut val: serde_json::Value = serde_json::from_str(&good).expect("json");
    val["document"]["curves"][0]["curve"]["bezier"]["points"] = serde_json::json!([[1.0, 2.0]]);
    let bad = serde_json::to_string_pretty(&val).expect("json");
    let k = bad.find("\"points\"").expect("points");
    let line = bad[..k].matches('\n').count() + 1;
    match project_from_str(&bad) {
        Err(ProjectError::Syntax {
            line: l, message, ..
        }) => {
            // serde reports a validation error at the end of the offending object
            assert!(l >= line && l <= line + 10, "{l} vs {line}");
            assert!(message.contains("control points"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    // truncated file
    let t = project_to_string(&rich_document()).expect("w");
    assert!(matches!(
        project_from_str(&t[..t.len() / 2]),
        Err(ProjectError::Syntax { .. })
    ));
}

#[test]
fn a_failed_open_leaves_the_document_untouched() {
    let dir = scratch("open");
    let bad = dir.join("bad.conica.json");
    std::fs::write(&bad, "{\"version\": 1, \"document\": {\"curves\": [}").expect("write");
    let mut doc = rich_document();
    let before = doc.clone();
    let err = open_project_into(&bad, &mut doc).expect_err("error");
    assert!(err.to_string().contains("bad.conica.json"), "{err}");
    assert_eq!(doc, before);
    // and a good one replaces it
    let good = dir.join("good.conica.json");
    write_project(&good, &Document::default()).expect("save");
    open_project_into(&good, &mut doc).expect("open");
    assert_eq!(doc, Document::default());
}

#[test]
fn saving_nan_settings_is_refused() {
    let mut doc = rich_document();
    doc.view.zoom = f64::NAN;
    assert!(matches!(
        project_to_string(&doc),
        Err(ProjectError::NotFinite(_))
    ));
}

fn leftovers(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .expect("dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect()
}

#[test]
fn atomic_save_failure_keeps_the_old_file() {
    let dir = scratch("atomic");
    let target = dir.join("doc.conica.json");
    write_project(&target, &rich_document()).expect("first save");
    let old = std::fs::read(&target).expect("read");
    // A writer that fails half way (disk full after some bytes).
    let r = atomic_write_with(&target, |w| {
        w.write_all(b"{\"version\": 1, \"docu")?;
        Err(std::io::Error::other("simulated: no space left on device"))
    });
    let e = r.expect_err("must fail");
    assert!(e.to_string().contains("simulated"), "{e}");
    assert_eq!(std::fs::read(&target).expect("read"), old);
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    assert_eq!(
        read_project(&target).expect("still readable"),
        rich_document()
    );
    // Renaming onto a folder fails: the folder and its content stay.
    let sub = dir.join("folder");
    std::fs::create_dir(&sub).expect("mkdir");
    std::fs::write(sub.join("keep"), b"x").expect("w");
    assert!(atomic_write(&sub, b"data").is_err());
    assert_eq!(std::fs::read(sub.join("keep")).expect("r"), b"x");
    assert!(leftovers(&dir).is_empty());
    // A missing folder is an error, not a panic.
    assert!(atomic_write(&dir.join("no/such/dir/f.json"), b"x").is_err());
    // And a good write replaces the content.
    atomic_write(&target, b"new").expect("write");
    assert_eq!(std::fs::read(&target).expect("r"), b"new");
}

#[cfg(unix)]
#[test]
fn read_only_folder_fails_cleanly() {
    use std::os::unix::fs::PermissionsExt;
    let dir = scratch("readonly");
    let target = dir.join("doc.conica.json");
    std::fs::write(&target, b"old").expect("w");
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o555)).expect("chmod");
    let r = atomic_write(&target, b"new");
    // root ignores folder permissions: then the write succeeds, and that is all we can check.
    let writable = r.is_ok();
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o755)).expect("chmod back");
    if writable {
        assert_eq!(std::fs::read(&target).expect("r"), b"new");
    } else {
        let e = r.expect_err("err").to_string();
        assert!(e.contains("temporary"), "{e}");
        assert_eq!(std::fs::read(&target).expect("r"), b"old");
    }
    assert!(leftovers(&dir).is_empty());
}

#[test]
fn recovery_copy_restores_the_document_exactly() {
    let dir = scratch("recovery");
    let store = RecoveryStore::at(dir.join("rec"));
    let key = "/home/user/drawing.conica.json";
    let doc = rich_document();
    assert!(store.read(key).expect("read").is_none());
    let path = store.write(key, &doc).expect("write");
    assert!(path.starts_with(dir.join("rec")));
    let (info, back) = store.read(key).expect("read").expect("present");
    assert_eq!(info.key, key);
    assert_eq!(back, doc);
    // the offer after a crash: list finds it
    let (list, bad) = store.list().expect("list");
    assert!(bad.is_empty());
    assert_eq!(list.len(), 1);
    assert_eq!(list[0].info.key, key);
    // a second document gets its own file; a corrupt file is reported, not hidden
    store
        .write("untitled-2", &Document::default())
        .expect("write");
    std::fs::write(
        store.path_for("broken"),
        "{\"key\":\"broken\",\"written_unix_s\":1}\n{\"version\": 1, \"document\": [",
    )
    .expect("w");
    let (list, bad) = store.list().expect("list");
    assert_eq!(list.len(), 2);
    assert_eq!(bad.len(), 1);
    let msg = bad[0].to_string();
    assert!(msg.contains("line 2"), "{msg}");
    // discard removes it; discarding again is fine
    store.discard(key).expect("discard");
    assert!(store.read(key).expect("read").is_none());
    store.discard(key).expect("discard twice");
}

/// The variables `fileio::data_dir` reads (cleared for the child runs below).
const DATA_DIR_VARS: [&str; 4] = ["XDG_DATA_HOME", "HOME", "APPDATA", "LOCALAPPDATA"];

/// Runs this test binary's `data_dir_store_is_under_the_data_folder` again in a child process
/// with only `env` set among [`DATA_DIR_VARS`]; the child prints what `RecoveryStore::in_data_dir`
/// gave (`DIR <path>` or `ERR <message>`). The environment of this process is never changed.
fn data_dir_in_child(env: &[(&str, &str)]) -> String {
    let mut cmd = std::process::Command::new(std::env::current_exe().expect("test binary"));
    cmd.args([
        "--exact",
        "data_dir_store_is_under_the_data_folder",
        "--nocapture",
        "--test-threads=1",
    ]);
    for k in DATA_DIR_VARS {
        cmd.env_remove(k);
    }
    cmd.env("CONICA_DATA_DIR_CHILD", "1");
    for (k, v) in env {
        cmd.env(k, v);
    }
    let out = cmd.output().expect("run the child");
    assert!(out.status.success(), "child failed: {out:?}");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .find_map(|l| l.split_once("CHILD ").map(|(_, rest)| rest))
        .expect("the child's answer")
        .to_string()
}

#[test]
fn data_dir_store_is_under_the_data_folder() {
    if std::env::var_os("CONICA_DATA_DIR_CHILD").is_some() {
        match RecoveryStore::in_data_dir() {
            Ok(s) => println!("\nCHILD DIR {}", s.dir().display()),
            Err(e) => println!("\nCHILD ERR {e}"),
        }
        return;
    }
    if cfg!(windows) || cfg!(target_os = "macos") {
        // The folders named in `fileio::data_dir`'s documentation for those systems.
        let got = data_dir_in_child(&[("HOME", "/h"), ("APPDATA", "C:\\A")]);
        let want = if cfg!(windows) {
            "DIR C:\\A\\Conica\\recovery"
        } else {
            "DIR /h/Library/Application Support/Conica/recovery"
        };
        assert_eq!(got, want);
        return;
    }
    // $XDG_DATA_HOME/conica/recovery when it is absolute…
    assert_eq!(
        data_dir_in_child(&[("XDG_DATA_HOME", "/x/data"), ("HOME", "/h")]),
        "DIR /x/data/conica/recovery"
    );
    // …else ~/.local/share/conica/recovery (a relative or empty XDG_DATA_HOME is ignored, as the
    // XDG base directory specification says)…
    for xdg in ["rel/data", ""] {
        assert_eq!(
            data_dir_in_child(&[("XDG_DATA_HOME", xdg), ("HOME", "/h")]),
            "DIR /h/.local/share/conica/recovery",
            "XDG_DATA_HOME={xdg:?}"
        );
    }
    // …and an error that says why when neither is set.
    let got = data_dir_in_child(&[]);
    assert!(
        got.starts_with("ERR ") && got.contains("XDG_DATA_HOME") && got.contains("HOME"),
        "{got}"
    );
    // The store's files are in its folder, one per key.
    let s = RecoveryStore::at("/x/data/conica/recovery");
    let (a, b) = (s.path_for("untitled"), s.path_for("/some/file.conica.json"));
    assert_eq!(
        a.parent(),
        Some(std::path::Path::new("/x/data/conica/recovery"))
    );
    assert_ne!(a, b);
    assert!(a.to_string_lossy().ends_with(".recovery.conica.json"));
}

#[test]
fn autosave_every_30_s_and_at_boundaries_rate_limited() {
    let t0 = Instant::now();
    let s = |x: u64| t0 + Duration::from_millis(x);
    let mut a = AutosaveLimiter::new(Duration::from_secs(30), Duration::from_secs(2));
    // clean: never
    assert!(!a.should_write(s(0), false));
    assert!(!a.should_write(s(100_000), false));
    // dirty from 100 s on: not before 130 s
    assert!(!a.should_write(s(100_000), true));
    assert!(!a.should_write(s(129_999), true));
    assert!(a.should_write(s(130_000), true));
    a.written(s(130_000));
    // an undo boundary 1 s later waits for the 2 s gap…
    a.undo_boundary(s(131_000));
    assert!(!a.should_write(s(131_000), true));
    assert!(!a.should_write(s(131_999), true));
    // …and is then written
    assert!(a.should_write(s(132_000), true));
    a.written(s(132_000));
    assert!(!a.should_write(s(140_000), true));
    assert!(a.should_write(s(162_000), true));
    // saving clears everything
    a.saved();
    assert!(!a.should_write(s(200_000), false));
    a.undo_boundary(s(300_000));
    assert!(a.should_write(s(300_000), true));
}

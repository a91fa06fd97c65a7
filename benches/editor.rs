//! Editor budgets, with every overlay on:
//! - recomputing the derived geometry after moving one control point (≤ 4 ms median; issue 5,
//!   on the default document);
//! - the same after scaling one curve (the selection box's edit; issue 17);
//! - building the frame's scene (≤ 1 ms; issue 5);
//! - the zoom sweep (issue 13): the UI logic of a frame (the CPU time of `EditorApp::show`,
//!   what the status bar's frame time shows) from zoom 1e-3 to the cap, on the default document
//!   and on `shared/data/svg/openclipart-clock01.svg`, with every overlay and the plots on, in
//!   the real window's policy (slow derived work goes to a worker thread): mean < 8 ms at
//!   every zoom (the mean of this thread's CPU time per frame; the CPU clock ticks in 4 ms).
//!   Each measured frame is a wheel notch (in, then out: the view's flattening region is
//!   rebuilt) with the pointer on a curve. The budget is checked in this thread's CPU
//!   time (the machine is shared; wall time includes waiting for a core). The table printed at
//!   the end has the mean, the 90th percentile and the largest frame per zoom, and the wall
//!   time median of `show()`.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use conica::app::editor::derived::{BackgroundPolicy, DerivedCache};
use conica::app::editor::scene::{SceneExtras, build_scene};
use conica::app::editor::theme::{OverlayId, Palette, ThemeKind};
use conica::app::editor::{EditorApp, default_document};
use conica::geom::{AnyCurve, ParamCurve};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use egui_kittest::Harness;
use glam::DVec2;

fn all_on() -> conica::app::document::Document {
    let mut doc = default_document();
    for id in OverlayId::ALL {
        id.set(&mut doc.overlays, true);
    }
    doc
}

fn bench(c: &mut Criterion) {
    let mut doc = all_on();
    let scale = doc.view.zoom;
    let mut cache = DerivedCache::new();
    // Everything on this thread: the benchmark measures the whole recomputation.
    cache.policy = BackgroundPolicy::Never;
    cache.update(&doc, scale, Some(0));
    // Every overlay's data is there (the benchmark measures real work).
    for e in cache.entries.iter() {
        let e = e.as_ref().expect("entry");
        assert!(e.polyline.is_some() && e.fit().is_some() && e.discrete.is_some());
    }
    assert!(cache.osculating.is_some() && cache.discrete_conics.is_some());
    let mut flip = 1.0;
    c.bench_function("editor/recompute_after_moving_one_point", |b| {
        b.iter(|| {
            if let AnyCurve::Bezier { bezier } = &mut doc.curves[0].curve {
                bezier.points_mut()[4] += DVec2::new(1e-3 * flip, 0.0);
            }
            flip = -flip;
            black_box(cache.update(&doc, scale, Some(0)));
        })
    });
    // The selection box's edits (issue 17): curve 0 scaled about its box corner by a factor and
    // back, every kind of curve through `affine_map::apply_map` as the canvas does.
    let lo = doc.curves[0]
        .curve
        .control_points()
        .into_iter()
        .fold(DVec2::splat(f64::INFINITY), DVec2::min);
    let mut grow = true;
    c.bench_function("editor/recompute_after_scaling_a_curve", |b| {
        b.iter(|| {
            let s = if grow { 1.001 } else { 1.0 / 1.001 };
            grow = !grow;
            let map = conica::geom::affine_map::scaling(lo, s, s);
            if let Ok(c) = conica::geom::affine_map::apply_map(&doc.curves[0].curve, &map) {
                doc.curves[0].curve = c;
            }
            black_box(cache.update(&doc, scale, Some(0)));
        })
    });
    let pal = Palette::of(ThemeKind::Dark);
    let extras = SceneExtras {
        focus: Some(0),
        selected_curves: vec![0],
        selected_points: vec![(0, 4)],
        ..SceneExtras::default()
    };
    c.bench_function("editor/build_scene", |b| {
        b.iter(|| black_box(build_scene(&doc, &cache, &extras, &pal)))
    });
}

/// This thread's CPU time so far (Linux `/proc/thread-self/schedstat`): the budget is checked
/// in CPU time, as in `benches/render.rs`, because the 2-core machine is shared and wall time
/// includes waiting for a core. `None` where the file is missing (then wall time is used).
fn thread_cpu() -> Option<Duration> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = s.split_whitespace().next()?.parse().ok()?;
    Some(Duration::from_nanos(ns))
}

/// The UI-logic budget of a frame (ms, mean CPU time at every zoom).
const FRAME_BUDGET_MS: f64 = 8.0;

/// `shared/data/svg/openclipart-clock01.svg` beside the repository.
fn clock_svg() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    [
        here.join("../shared/data/svg/openclipart-clock01.svg"),
        here.join("shared/data/svg/openclipart-clock01.svg"),
        PathBuf::from("/work/shared/data/svg/openclipart-clock01.svg"),
    ]
    .into_iter()
    .find(|p| p.is_file())
    .expect("shared/data/svg/openclipart-clock01.svg not found beside the repository")
}

fn with_every_overlay(mut doc: conica::app::document::Document) -> conica::app::document::Document {
    for id in OverlayId::ALL {
        id.set(&mut doc.overlays, true);
    }
    doc
}

fn wheel(lines: f32) -> egui::Event {
    egui::Event::MouseWheel {
        unit: egui::MouseWheelUnit::Line,
        delta: egui::vec2(0.0, lines),
        phase: egui::TouchPhase::Move,
        modifiers: egui::Modifiers::NONE,
        source: egui::MouseWheelSource::Wheel,
    }
}

/// The editor in a 1280 × 800 window (no GPU: the UI logic is measured, not the rasteriser).
fn window(doc: conica::app::document::Document) -> Harness<'static, EditorApp> {
    let mut app = EditorApp::new(doc, None);
    app.settings.show_plots = true;
    app.cache.policy = BackgroundPolicy::Auto;
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .with_pixels_per_point(1.0)
        .with_max_steps(60)
        .build_ui_state(|ui, app: &mut EditorApp| app.show(ui), app);
    h.run_steps(3);
    h
}

/// Frames (with a pointer move) until the derived cache has no background work (at most `max`).
fn settle(h: &mut Harness<'static, EditorApp>, at: egui::Pos2, max: Duration) {
    let t0 = Instant::now();
    loop {
        h.input_mut().events.push(egui::Event::PointerMoved(at));
        h.step();
        if !h.state().cache.pending() || t0.elapsed() > max {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Puts the view at `zoom` (clamped to the cap there) centred on `anchor`; returns the zoom
/// set and the anchor on screen.
fn view_at(h: &mut Harness<'static, EditorApp>, anchor: DVec2, zoom: f64) -> (f64, egui::Pos2) {
    let z = zoom.min(conica::app::editor::view::View::max_zoom_at(anchor));
    {
        let app = h.state_mut();
        app.view.camera.zoom = z;
        app.view.camera.centre = anchor;
    }
    h.step();
    let xf = h.state().view.last.expect("the canvas was laid out");
    (z, xf.pos_on_screen(anchor))
}

fn percentile(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    let i = ((v.len() as f64 - 1.0) * q).round() as usize;
    v[i.min(v.len() - 1)]
}

fn zoom_sweep(c: &mut Criterion) {
    let clock = conica::app::svg_import::import_svg_file(
        &clock_svg(),
        &conica::app::svg_import::ImportOptions::default(),
    )
    .expect("the clock imports")
    .document;
    let docs = [
        ("default", with_every_overlay(default_document())),
        ("clock01", with_every_overlay(clock)),
    ];
    // 1e-3, 1e-2, …, 1e12 (the cap, or the cap at the anchor where f64 spacing lowers it).
    let zooms: Vec<f64> = (-3..=12).map(|e| 10f64.powi(e)).collect();
    let mut table: Vec<(String, f64, f64, f64, f64, f64, usize)> = Vec::new();
    let mut group = c.benchmark_group("editor/frame_ui_logic");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_millis(600));
    for (name, doc) in docs {
        let curves = doc.curves.len();
        let mut h = window(doc);
        // Everything the overlays need at the fitted view, as a user waits for it once.
        let rect = h.state().view.last.expect("canvas").rect;
        h.state_mut().fit_to_content(rect);
        settle(&mut h, rect.center(), Duration::from_secs(60));
        // A point a third along the longest-drawn curve: the sweep zooms in on it.
        let anchor = {
            let app = h.state();
            let ci = (0..curves)
                .max_by_key(|&i| {
                    app.cache.entries[i]
                        .as_ref()
                        .map_or(0, |e| e.smooth.samples.len())
                })
                .unwrap_or(0);
            let cv = &app.doc().curves[ci].curve;
            let (a, b) = cv.domain();
            cv.eval(a + (b - a) / 3.0)
        };
        for &zoom in &zooms {
            let (z, at) = view_at(&mut h, anchor, zoom);
            settle(&mut h, at, Duration::from_secs(5));
            let mut frames: Vec<f64> = Vec::new();
            let mut walls: Vec<f64> = Vec::new();
            let mut dir = 1.0;
            group.bench_function(BenchmarkId::new(name, format!("{z:.0e}")), |b| {
                b.iter_custom(|iters| {
                    let mut total = Duration::ZERO;
                    for _ in 0..iters {
                        h.input_mut().events.push(egui::Event::PointerMoved(at));
                        h.input_mut().events.push(wheel(dir));
                        dir = -dir;
                        let c0 = thread_cpu();
                        h.step();
                        let wall = h.state().frame_stats.last_ms;
                        // The whole frame's CPU time on this thread (egui's layout and
                        // tessellation included: at least show()'s share of it).
                        let ms = match (c0, thread_cpu()) {
                            (Some(a), Some(b)) => (b - a).as_secs_f64() * 1e3,
                            _ => wall,
                        };
                        frames.push(ms);
                        walls.push(wall);
                        total += Duration::from_secs_f64(ms * 1e-3);
                    }
                    total
                })
            });
            let n = frames.len();
            // The CPU clock is tick-granular (4 ms): its mean over the frames, not a median.
            let med = frames.iter().sum::<f64>() / n.max(1) as f64;
            let p90 = percentile(&mut frames, 0.9);
            let max = percentile(&mut frames, 1.0);
            let wall = percentile(&mut walls, 0.5);
            table.push((name.to_string(), z, med, p90, max, wall, n));
        }
    }
    group.finish();
    eprintln!(
        "\nUI logic per frame (ms of this thread's CPU; wall: show()'s wall-clock median; wheel \
         notch at the pointer, every overlay and the plots on):"
    );
    eprintln!(
        "{:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>7}",
        "doc", "zoom", "cpu mean", "p90", "max", "wall", "frames"
    );
    for (name, z, med, p90, max, wall, n) in &table {
        eprintln!("{name:>8} {z:>8.0e} {med:>8.2} {p90:>8.2} {max:>8.2} {wall:>8.2} {n:>7}");
    }
    for (name, z, med, _, _, _, _) in &table {
        assert!(
            *med < FRAME_BUDGET_MS,
            "{name} at zoom {z:e}: the UI logic takes {med:.2} ms a frame (budget {FRAME_BUDGET_MS} ms)"
        );
    }
}

criterion_group!(benches, bench, zoom_sweep);
criterion_main!(benches);

//! The UI fuzzer (issue 13): random event sequences on random documents, through egui_kittest
//! on the wgpu renderer (software adapter; fails without one).
//!
//! Events: pointer moves, clicks and drags on the canvas (on curves, control points and
//! anywhere), the wheel (a notch or a burst to either end of the zoom range), the trackpad,
//! middle-button pans, keys and shortcuts, pencil strokes, clicks on every kind of widget the
//! window shows (menus and their items, buttons, check boxes, radio buttons, tabs), slider
//! drags, text typed into focused fields, undo and redo. Documents: the default document, one
//! curve of every kind, degenerate curves (coincident points, collinear points, straight
//! formulas, cusps, a formula undefined on part of its range), huge and tiny coordinates, and
//! curves from the SVG drawings in `shared/data/svg`.
//!
//! After every event: no panic (a missing glyph panics too: kittest's fonts are strict), no NaN
//! or infinity in the document, the scene within the device's buffer limits (every 16th event
//! the canvas renders: the upload must neither fail nor raise a device error), and undo back to
//! a random earlier step gives that step's document exactly (and redo the current one).
//!
//! Seeded and reproducible: `CONICA_FUZZ_SEED` (default below), `CONICA_FUZZ_EVENTS` (default
//! 10 000, half in each of two tests that run in parallel, in episodes of [`EPISODE`] events
//! with a fresh window and document each); a failure prints the seed of its episode and the
//! events before it, and `CONICA_FUZZ_EPISODE=<seed>` replays that episode alone (background
//! pencil fits are waited for after every event, so a replay sees the same states).
//! `CONICA_FUZZ_KEEP_GOING=1` makes a long run report a failing episode and go on;
//! `CONICA_FUZZ_SKIP=k` starts a run at its episode k (to resume a long run);
//! `CONICA_FUZZ_FULL_UNDO=1` (for replays) checks undo to every earlier depth after every event.
//! An episode's events depend on the event mix, so a failing seed is kept as a test of its own
//! (the noise panels in geom::numeric::quadrature, the curve list's rename and delete in
//! editor_robust), not as a seed. Memory is bounded:
//! a watchdog aborts the process, naming the episode and event, when its resident set exceeds
//! `CONICA_FUZZ_RSS_MB` (default [`RSS_LIMIT_MB`]), and a run fails when its resident set grows
//! by more than [`RSS_GROWTH_MB`] from its 5th episode to its last. No event
//! writes into the repository: the dialogs start in the episode's temporary folder, and after
//! every episode the repository's files are compared with those before the run.
#![cfg(feature = "gui")]

mod robust_support;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use conica::app::document::Document;
use conica::app::editor::derived::BackgroundPolicy;
use conica::app::editor::theme::OverlayId;
use conica::app::editor::tools::ToolKind;
use conica::app::editor::{EditorApp, default_document};
use conica::geom::AnyCurve;
use conica::geom::bspline::QuadraticBSpline;
use egui::accesskit::Role;
use egui::{Event, Key, Modifiers, PointerButton, Pos2, pos2, vec2};
use egui_kittest::kittest::{NodeT, Queryable};
use glam::DVec2;
use robust_support::{Rig, bezier, check_state, every_kind, formula, item, rig};

/// Events per episode (a fresh window and document).
const EPISODE: usize = 250;
/// The seed when `CONICA_FUZZ_SEED` is not set.
const DEFAULT_SEED: u64 = 0x13c0_41ca;
/// The resident set (MB) at which the watchdog aborts a run: an episode holds a window, a
/// device and a few documents (~150–250 MB measured), so a few GB means a runaway.
const RSS_LIMIT_MB: u64 = 3072;
/// The most a run's resident set may grow from its 5th episode to its last: every episode
/// starts afresh, so growth across episodes is a leak. glibc's per-thread malloc arenas grow
/// it without one (a 230 000-event run: 177 -> 368 MB in one process; with MALLOC_ARENA_MAX=1
/// it stayed at 131-135 MB over 80 episodes), so a long run sets MALLOC_ARENA_MAX=1.
const RSS_GROWTH_MB: u64 = 600;
/// Window size.
const W: f32 = 1000.0;
const H: f32 = 720.0;

/// splitmix64: small, fast, and the same on every machine.
#[derive(Debug, Clone)]
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f32, b: f32) -> f32 {
        a + (b - a) * self.unit() as f32
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[self.below(v.len())]
    }
}

fn env_u64(name: &str) -> Option<u64> {
    let v = std::env::var(name).ok()?;
    let v = v.trim();
    match v.strip_prefix("0x") {
        Some(h) => u64::from_str_radix(h, 16).ok(),
        None => v.parse().ok(),
    }
}

/// This process's resident set in MB (Linux; 0 where /proc is not there).
fn rss_mb() -> u64 {
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|t| t.split_whitespace().nth(1)?.parse::<u64>().ok())
        .map_or(0, |pages| pages * 4096 / (1 << 20))
}

/// The episode and event each fuzz thread is at, for the memory watchdog's report.
static PLACES: std::sync::Mutex<Vec<Option<(u64, usize)>>> = std::sync::Mutex::new(Vec::new());

/// Sets this thread's place (slot `slot`) for the watchdog.
fn set_place(slot: usize, seed: u64, event: usize) {
    let mut p = PLACES
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if p.len() <= slot {
        p.resize(slot + 1, None);
    }
    p[slot] = Some((seed, event));
}

/// Starts (once) a thread that aborts the process when its resident set exceeds the limit,
/// printing where every fuzz thread was: a runaway allocation would otherwise take the machine
/// down with it, and no panic would name the episode.
fn start_watchdog() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let limit = env_u64("CONICA_FUZZ_RSS_MB").unwrap_or(RSS_LIMIT_MB);
        std::thread::spawn(move || {
            loop {
                std::thread::sleep(std::time::Duration::from_millis(100));
                let mb = rss_mb();
                if mb > limit {
                    let places = PLACES
                        .lock()
                        .unwrap_or_else(std::sync::PoisonError::into_inner)
                        .clone();
                    for (seed, event) in places.into_iter().flatten() {
                        eprintln!(
                            "editor_fuzz: resident set {mb} MB > {limit} MB: a thread was at episode {seed:#x} event {event} (replay: CONICA_FUZZ_EPISODE={seed:#x} CONICA_FUZZ_VERBOSE=1)"
                        );
                    }
                    std::process::abort();
                }
            }
        });
    });
}

/// `shared/data/svg` beside the repository (as the SVG import tests find it).
fn shared_svgs() -> Vec<PathBuf> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = [
        here.join("../shared/data/svg"),
        here.join("shared/data/svg"),
        PathBuf::from("/work/shared/data/svg"),
    ]
    .into_iter()
    .find(|d| d.is_dir())
    .expect("shared/data/svg not found beside the repository");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("read shared/data/svg")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "svg"))
        .collect();
    v.sort();
    assert!(!v.is_empty(), "no SVG files in {}", dir.display());
    v
}

/// Degenerate and extreme curves.
fn degenerate_curves() -> Vec<(&'static str, AnyCurve)> {
    let ctrl_dup = vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(1.0, 1.0),
        DVec2::new(1.0, 1.0),
        DVec2::new(2.0, 0.0),
        DVec2::new(3.0, 1.0),
    ];
    vec![
        (
            "point",
            bezier(&[(1.0, 1.0), (1.0, 1.0), (1.0, 1.0), (1.0, 1.0)]),
        ),
        (
            "collinear",
            bezier(&[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0), (3.0, 3.0)]),
        ),
        (
            "line back and forth",
            bezier(&[(0.0, 0.0), (3.0, 0.0), (-1.0, 0.0), (2.0, 0.0)]),
        ),
        (
            "cusp",
            bezier(&[(0.0, 0.0), (1.0, 1.0), (0.0, 1.0), (1.0, 0.0)]),
        ),
        ("segment", bezier(&[(0.0, 0.0), (2.0, 1.0)])),
        (
            "coincident ends",
            bezier(&[(0.0, 0.0), (2.0, 3.0), (-2.0, 3.0), (0.0, 0.0)]),
        ),
        ("straight formula", formula("t; 2*t", "0, 3")),
        ("tiny bend", formula("t; 2*t + 1e-6*t^3", "-3, 3")),
        ("straight t^3", formula("t^3; 2*t^3", "-1, 1")),
        ("half defined", formula("sqrt(t); t", "-1, 1")),
        ("pole", formula("t; 1/t", "-1, 1")),
        ("fast wiggle", formula("t; sin(200*t)/50", "0, 3")),
        ("circle", formula("cos(t); sin(t)", "0, 2*pi")),
        (
            "huge",
            bezier(&[(1e7, 1e7), (1e7 + 3e6, 2e7), (1e7 + 6e6, 0.0), (2e7, 1e7)]),
        ),
        (
            "tiny",
            bezier(&[(1e-7, 0.0), (2e-7, 3e-7), (4e-7, -1e-7), (5e-7, 2e-7)]),
        ),
        (
            "bspline with a repeated point",
            QuadraticBSpline::new(ctrl_dup).expect("bspline").into(),
        ),
        (
            "degree 12",
            bezier(
                &(0..13)
                    .map(|i| (i as f64, if i % 2 == 0 { 0.0 } else { 2.0 }))
                    .collect::<Vec<_>>(),
            ),
        ),
    ]
}

/// A random document for an episode.
fn random_document(rng: &mut Rng, svgs: &[PathBuf]) -> Document {
    let mut doc = match rng.below(5) {
        0 => default_document(),
        1 => every_kind(),
        2 => {
            let mut d = Document::default();
            let all = degenerate_curves();
            for _ in 0..1 + rng.below(3) {
                let (name, c) = rng.pick(&all).clone();
                d.curves.push(item(name, c));
            }
            d
        }
        3 => {
            let p = rng.pick(svgs);
            let imp = conica::app::svg_import::import_svg_file(
                p,
                &conica::app::svg_import::ImportOptions::default(),
            )
            .unwrap_or_else(|e| panic!("{} does not import: {e}", p.display()));
            let mut d = imp.document;
            // A few of its curves (every overlay of hundreds of curves is a benchmark's job).
            let n = d.curves.len();
            if n > 4 {
                let start = rng.below(n - 3);
                d.curves = d.curves[start..(start + 1 + rng.below(4)).min(n)].to_vec();
            }
            d
        }
        _ => {
            let mut d = default_document();
            let all = degenerate_curves();
            let (name, c) = rng.pick(&all).clone();
            d.curves.push(item(name, c));
            d
        }
    };
    for id in OverlayId::ALL {
        if rng.chance(0.3) {
            let on = rng.chance(0.5);
            id.set(&mut doc.overlays, on);
        }
    }
    doc
}

/// What one event did (for the failure report: the fields are read through `Debug`).
#[derive(Debug, Clone)]
#[allow(dead_code)]
enum Ev {
    Hover(Pos2),
    Click(Pos2),
    DoubleClick(Pos2),
    Drag(Pos2, Pos2),
    MiddleDrag(Pos2, Pos2),
    Wheel(Pos2, f32),
    WheelBurst(Pos2, f32, usize),
    Trackpad(Pos2, egui::Vec2),
    Key(Key, Modifiers),
    Widget(String, Pos2),
    Slider(String, Pos2, f32),
    Type(String),
    Pencil(Pos2, usize),
    UndoRedo(bool),
    AltDrag(Pos2, Pos2),
    BoxDrag(Pos2, Pos2, Modifiers),
    RightClick(Pos2),
    Clipboard(String),
}

const KEYS: &[Key] = &[
    Key::V,
    Key::B,
    Key::P,
    Key::D,
    Key::F,
    Key::I,
    Key::E,
    Key::Delete,
    Key::Backspace,
    Key::Escape,
    Key::Enter,
    Key::ArrowLeft,
    Key::ArrowRight,
    Key::ArrowUp,
    Key::ArrowDown,
    Key::Plus,
    Key::Minus,
    Key::Equals,
    Key::F1,
    Key::Space,
    Key::Tab,
];

const SHORTCUTS: &[(Key, Modifiers)] = &[
    (Key::Z, Modifiers::COMMAND),
    (Key::Z, Modifiers::COMMAND.plus(Modifiers::SHIFT)),
    (Key::Y, Modifiers::COMMAND),
    (Key::S, Modifiers::COMMAND),
    (Key::S, Modifiers::COMMAND.plus(Modifiers::SHIFT)),
    (Key::O, Modifiers::COMMAND),
    (Key::N, Modifiers::COMMAND),
    (Key::ArrowLeft, Modifiers::SHIFT),
    (Key::ArrowUp, Modifiers::SHIFT),
    // Issue 17's Edit commands: select all, node types, snapping.
    (Key::A, Modifiers::COMMAND),
    (Key::C, Modifiers::SHIFT),
    (Key::S, Modifiers::SHIFT),
    (Key::Y, Modifiers::SHIFT),
    (Key::G, Modifiers::SHIFT),
    (Key::D, Modifiers::COMMAND),
    (Key::K, Modifiers::COMMAND.plus(Modifiers::SHIFT)),
    (Key::J, Modifiers::COMMAND),
    (Key::R, Modifiers::SHIFT),
    (Key::B, Modifiers::SHIFT),
    (Key::Insert, Modifiers::NONE),
    (Key::U, Modifiers::SHIFT),
    (Key::L, Modifiers::SHIFT),
    (Key::OpenBracket, Modifiers::COMMAND),
    (Key::CloseBracket, Modifiers::COMMAND),
    (Key::H, Modifiers::NONE),
    (Key::H, Modifiers::SHIFT),
];

const TEXTS: &[&str] = &[
    "t*cos(t); t*sin(t)",
    "t; 2*t",
    "t; t^2",
    "cos(t); sin(",
    "1/t; t",
    "t; 2*t + 1e-6*t^3",
    "0, 2*pi",
    "1e300*t; t",
    "x",
    "",
    "-1, 1",
    "sqrt(t); log(t)",
    "Courbe née",
];

struct Fuzz {
    rng: Rng,
    r: Rig,
    /// A second canvas renderer on the window's device: the scene is uploaded to it every
    /// few events (what the paint callback does when a frame is drawn, without drawing).
    uploader: conica::render::Renderer,
    limits: wgpu::Limits,
    /// snapshots[d]: the document at undo depth d (`None`: an event made several steps at once
    /// and the ones in between were not seen).
    snapshots: Vec<Option<Document>>,
    log: Vec<Ev>,
    events: usize,
}

impl Fuzz {
    fn app(&self) -> &EditorApp {
        self.r.h.state()
    }

    fn canvas(&self) -> egui::Rect {
        self.app()
            .view
            .last
            .map(|x| x.rect)
            .unwrap_or(egui::Rect::from_min_size(pos2(0.0, 0.0), vec2(W, H)))
    }

    fn any_point(&mut self) -> Pos2 {
        pos2(self.rng.range(0.0, W), self.rng.range(0.0, H))
    }

    fn canvas_point(&mut self) -> Pos2 {
        let c = self.canvas().shrink(2.0);
        pos2(
            self.rng.range(c.min.x, c.max.x),
            self.rng.range(c.min.y, c.max.y),
        )
    }

    /// A point of a random visible curve, or one of its control points, on screen (else any
    /// canvas point).
    fn curve_point(&mut self) -> Pos2 {
        let app = self.r.h.state();
        let Some(xf) = app.view.last else {
            return self.canvas_point();
        };
        let mut cands: Vec<Pos2> = Vec::new();
        for (it, e) in app.doc().curves.iter().zip(&app.cache.entries) {
            if let Some(e) = e {
                cands.extend(
                    e.smooth
                        .samples
                        .iter()
                        .step_by(20)
                        .map(|s| xf.pos_on_screen(s.point)),
                );
            }
            cands.extend(
                it.curve
                    .control_points()
                    .iter()
                    .map(|p| xf.pos_on_screen(*p)),
            );
        }
        cands.retain(|p| xf.rect.shrink(3.0).contains(*p));
        if cands.is_empty() {
            return self.canvas_point();
        }
        let p = *self.rng.pick(&cands);
        p + vec2(self.rng.range(-2.0, 2.0), self.rng.range(-2.0, 2.0))
    }

    /// The widgets on screen: (role, label, rect).
    fn widgets(&self) -> Vec<(Role, String, egui::Rect)> {
        self.r
            .h
            .query_all_by(|n| {
                matches!(
                    n.role(),
                    Role::Button
                        | Role::CheckBox
                        | Role::RadioButton
                        | Role::Slider
                        | Role::Tab
                        | Role::MenuItem
                        | Role::ComboBox
                        | Role::TextInput
                        | Role::Link
                ) && !n.is_disabled()
            })
            .map(|n| {
                let a = n.accesskit_node();
                (a.role(), a.label().unwrap_or_default(), n.rect())
            })
            .filter(|(_, _, r)| r.is_finite() && r.width() > 0.0 && r.height() > 0.0)
            .filter(|(_, l, _)| !l.contains("Quit"))
            // The file dialog stays in the episode's temporary folder: "Up" and "Home" would
            // let a random Save land anywhere (the repository, the home folder).
            .filter(|(_, l, _)| l != "Up" && l != "Home")
            .collect()
    }

    fn step(&mut self, n: usize) {
        self.r.h.run_steps(n);
    }

    /// One frame with these input events (all in the same frame, as a busy window gets them).
    fn frame(&mut self, evs: Vec<Event>) {
        self.r.h.input_mut().events.extend(evs);
        self.r.h.step();
    }

    fn button(p: Pos2, button: PointerButton, pressed: bool) -> Event {
        Event::PointerButton {
            pos: p,
            button,
            pressed,
            modifiers: Modifiers::NONE,
        }
    }

    /// A frame 50 ms after the last one (kittest's frames are 0.25 s apart: too slow for a
    /// double click).
    fn quick_frame(&mut self, evs: Vec<Event>) {
        let t = self.r.h.ctx.input(|i| i.time) + 0.05;
        self.r.h.input_mut().time = Some(t);
        self.frame(evs);
    }

    /// A double click that egui sees as one (a node inserted on a path segment).
    fn double_click(&mut self, p: Pos2) {
        self.click(p);
        self.quick_frame(vec![Self::button(p, PointerButton::Primary, true)]);
        self.quick_frame(vec![Self::button(p, PointerButton::Primary, false)]);
    }

    /// A point to start a drag of the selection box from: one of its handles or inside it,
    /// when curves are selected whole.
    fn box_grip_point(&mut self) -> Option<Pos2> {
        use conica::app::editor::tools::transform_box::SelBox;
        let app = self.app();
        let xf = app.view.last?;
        let b = SelBox::of(app.doc(), &app.selection)?;
        let mut pts: Vec<Pos2> = b.handles(&xf).into_iter().map(|(_, p)| p).collect();
        pts.push(xf.pos_on_screen(b.centre()));
        let k = self.rng.below(pts.len());
        Some(pts[k])
    }

    fn click(&mut self, p: Pos2) {
        self.frame(vec![
            Event::PointerMoved(p),
            Self::button(p, PointerButton::Primary, true),
        ]);
        self.frame(vec![Self::button(p, PointerButton::Primary, false)]);
    }

    fn drag(&mut self, a: Pos2, b: Pos2, button: PointerButton, moves: usize) {
        self.frame(vec![Event::PointerMoved(a), Self::button(a, button, true)]);
        for k in 1..=moves {
            let f = k as f32 / moves as f32;
            self.frame(vec![Event::PointerMoved(a + (b - a) * f)]);
        }
        self.frame(vec![Self::button(b, button, false)]);
    }

    fn wheel_event(lines: f32) -> Event {
        Event::MouseWheel {
            unit: egui::MouseWheelUnit::Line,
            delta: vec2(0.0, lines),
            phase: egui::TouchPhase::Move,
            modifiers: Modifiers::NONE,
            source: egui::MouseWheelSource::Wheel,
        }
    }

    fn key(&mut self, key: Key, modifiers: Modifiers) {
        let ev = |pressed| Event::Key {
            key,
            physical_key: None,
            pressed,
            repeat: false,
            modifiers,
        };
        self.frame(vec![ev(true), ev(false)]);
    }

    /// One random event.
    fn event(&mut self) -> Ev {
        let roll = self.rng.below(100);
        match roll {
            0..=5 => {
                let p = self.any_point();
                self.frame(vec![Event::PointerMoved(p)]);
                Ev::Hover(p)
            }
            6..=12 => {
                let p = if self.rng.chance(0.5) {
                    self.curve_point()
                } else {
                    self.any_point()
                };
                self.click(p);
                Ev::Click(p)
            }
            13..=14 => {
                let p = self.curve_point();
                if self.rng.chance(0.5) {
                    // The canvas's context menu (a random widget click may then hit it).
                    self.frame(vec![
                        Event::PointerMoved(p),
                        Self::button(p, PointerButton::Secondary, true),
                    ]);
                    self.frame(vec![Self::button(p, PointerButton::Secondary, false)]);
                    return Ev::RightClick(p);
                }
                self.double_click(p);
                Ev::DoubleClick(p)
            }
            15..=24 => {
                // A third of the drags, where curves are selected whole: the selection box's
                // handles (scale, rotate; Shift uniform) or its inside (move).
                let grip = if self.rng.chance(0.33) {
                    self.box_grip_point()
                } else {
                    None
                };
                let a = grip.unwrap_or_else(|| self.curve_point());
                let b = if self.rng.chance(0.2) {
                    // Far off the canvas: the pointer leaves the window.
                    a + vec2(
                        self.rng.range(-2000.0, 2000.0),
                        self.rng.range(-2000.0, 2000.0),
                    )
                } else {
                    a + vec2(self.rng.range(-150.0, 150.0), self.rng.range(-150.0, 150.0))
                };
                let moves = 1 + self.rng.below(4);
                if grip.is_some() && self.rng.chance(0.4) {
                    // Shift: uniform scale, 15° rotation steps; Ctrl: a corner rotates.
                    let m = if self.rng.chance(0.5) {
                        Modifiers::SHIFT
                    } else {
                        Modifiers::COMMAND
                    };
                    self.frame(vec![Event::ModifiersChanged(m)]);
                    self.drag(a, b, PointerButton::Primary, moves);
                    self.frame(vec![Event::ModifiersChanged(Modifiers::NONE)]);
                    return Ev::BoxDrag(a, b, m);
                }
                if self.rng.chance(0.2) {
                    // Alt breaks a smooth node's handle pair.
                    self.frame(vec![Event::ModifiersChanged(Modifiers::ALT)]);
                    self.drag(a, b, PointerButton::Primary, moves);
                    self.frame(vec![Event::ModifiersChanged(Modifiers::NONE)]);
                    return Ev::AltDrag(a, b);
                }
                self.drag(a, b, PointerButton::Primary, moves);
                Ev::Drag(a, b)
            }
            25..=26 => {
                let a = self.canvas_point();
                let b = a + vec2(self.rng.range(-300.0, 300.0), self.rng.range(-300.0, 300.0));
                self.drag(a, b, PointerButton::Middle, 2);
                Ev::MiddleDrag(a, b)
            }
            27..=35 => {
                let p = if self.rng.chance(0.6) {
                    self.curve_point()
                } else {
                    self.canvas_point()
                };
                let lines = [-3.0, -2.0, -1.0, 1.0, 2.0, 3.0][self.rng.below(6)];
                self.frame(vec![Event::PointerMoved(p), Self::wheel_event(lines)]);
                Ev::Wheel(p, lines)
            }
            36..=38 => {
                // To an end of the zoom range (and past it): a fast spin, its notches in one
                // frame, then a few more frames of it.
                let p = self.curve_point();
                let dir = if self.rng.chance(0.6) { 10.0 } else { -10.0 };
                let n = 2 + self.rng.below(4);
                for _ in 0..n {
                    let mut evs = vec![Event::PointerMoved(p)];
                    evs.extend((0..5).map(|_| Self::wheel_event(dir)));
                    self.frame(evs);
                }
                Ev::WheelBurst(p, dir, 5 * n)
            }
            39..=40 => {
                let p = self.canvas_point();
                let d = vec2(self.rng.range(-400.0, 400.0), self.rng.range(-400.0, 400.0));
                self.frame(vec![
                    Event::PointerMoved(p),
                    Event::MouseWheel {
                        unit: egui::MouseWheelUnit::Point,
                        delta: d,
                        phase: egui::TouchPhase::Move,
                        modifiers: Modifiers::NONE,
                        source: egui::MouseWheelSource::Trackpad,
                    },
                ]);
                Ev::Trackpad(p, d)
            }
            41..=50 => {
                let k = *self.rng.pick(KEYS);
                self.key(k, Modifiers::NONE);
                Ev::Key(k, Modifiers::NONE)
            }
            51..=56 => {
                let (k, m) = *self.rng.pick(SHORTCUTS);
                self.key(k, m);
                Ev::Key(k, m)
            }
            57..=77 => {
                let w = self.widgets();
                if w.is_empty() {
                    self.step(1);
                    return Ev::Hover(pos2(0.0, 0.0));
                }
                let (role, label, rect) = self.rng.pick(&w).clone();
                if role == Role::Slider {
                    let a = rect.center();
                    let dx = self.rng.range(-rect.width(), rect.width());
                    self.drag(a, a + vec2(dx, 0.0), PointerButton::Primary, 2);
                    return Ev::Slider(label, a, dx);
                }
                let p = rect.center();
                self.click(p);
                Ev::Widget(label, p)
            }
            78..=81 if self.rng.chance(0.3) => {
                // The clipboard: the platform's Copy / Cut events, or a paste of what was
                // copied last, of junk or of an SVG element.
                let ev = match self.rng.below(4) {
                    0 => Event::Copy,
                    1 => Event::Cut,
                    2 => Event::Paste(
                        self.app()
                            .clipboard_text
                            .clone()
                            .unwrap_or_else(|| "M 0 0 L 1 1".into()),
                    ),
                    _ => Event::Paste(
                        [
                            "<path d=\"M 0 0 C 10 20 30 20 40 0\"/>",
                            "M 1e308 0 L",
                            "x",
                            "",
                        ][self.rng.below(4)]
                        .into(),
                    ),
                };
                self.frame(vec![ev.clone()]);
                Ev::Clipboard(format!("{ev:?}"))
            }
            78..=81 => {
                let t = self.rng.pick(TEXTS).to_string();
                let mut evs = vec![Event::Text(t.clone())];
                if self.rng.chance(0.5) {
                    evs.push(Event::Key {
                        key: Key::Enter,
                        physical_key: None,
                        pressed: true,
                        repeat: false,
                        modifiers: Modifiers::NONE,
                    });
                }
                self.frame(evs);
                Ev::Type(t)
            }
            82..=84 => {
                // A wavy pencil stroke with the pencil tool, two pointer samples per frame.
                self.r.h.state_mut().set_tool(ToolKind::Pencil);
                let a = self.canvas_point();
                let n = 8 + self.rng.below(30);
                let amp = self.rng.range(5.0, 60.0);
                let len = self.rng.range(40.0, 500.0);
                let freq = self.rng.range(0.5, 3.0);
                self.frame(vec![
                    Event::PointerMoved(a),
                    Self::button(a, PointerButton::Primary, true),
                ]);
                let mut last = a;
                let mut evs = Vec::new();
                for k in 1..=n {
                    let f = k as f32 / n as f32;
                    last = a + vec2(len * f, amp * (std::f32::consts::TAU * freq * f).sin());
                    evs.push(Event::PointerMoved(last));
                    if evs.len() == 2 {
                        self.frame(std::mem::take(&mut evs));
                    }
                }
                evs.push(Self::button(last, PointerButton::Primary, false));
                self.frame(evs);
                Ev::Pencil(a, n)
            }
            _ => {
                let undo = self.rng.chance(0.6);
                if undo {
                    self.key(Key::Z, Modifiers::COMMAND);
                } else {
                    self.key(Key::Z, Modifiers::COMMAND | Modifiers::SHIFT);
                }
                Ev::UndoRedo(undo)
            }
        }
    }

    /// Runs frames until background work is done, so that the state after an event does not
    /// depend on thread timing: pencil fits (they add curves) always, the derived cache's jobs
    /// for at most 30 ms (a fit at a tiny ε may take longer; it goes on meanwhile, as in the
    /// app).
    fn settle(&mut self) {
        let t0 = std::time::Instant::now();
        for _ in 0..2000 {
            let pencil = self.app().tools.pencil.fitting();
            let cache = self.app().cache.pending() && t0.elapsed().as_secs_f64() < 0.03;
            if !(pencil || cache) {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(2));
            self.step(1);
        }
    }

    fn check(&mut self) -> Result<(), String> {
        check_state(self.app(), &self.limits)
    }

    /// Uploads the current scene as the canvas would: it must fit and raise no device error.
    fn check_upload(&mut self) -> Result<(), String> {
        let scene = self.r.h.state().scene().clone();
        self.uploader.upload(&self.r.device, &self.r.queue, &scene);
        let rep = self.uploader.report();
        if let Some(e) = &rep.error {
            return Err(format!("the device refused the scene: {e}"));
        }
        if rep.truncated {
            return Err("the scene was cut to the device's limits".into());
        }
        Ok(())
    }

    /// Records the document at the current undo depth (deeper records are unreachable now).
    fn record(&mut self) {
        let d = self.app().history().undo_len();
        self.snapshots.truncate(d + 1);
        while self.snapshots.len() <= d {
            self.snapshots.push(None);
        }
        self.snapshots[d] = Some(self.app().doc().clone());
    }

    /// Undo one step at a time down to depth 0, each known depth's document checked, then redo
    /// back (`CONICA_FUZZ_FULL_UNDO`, for replays: names the first step whose undo is wrong;
    /// draws nothing from the random sequence, so the replay's events stay the same).
    fn check_undo_all(&mut self) -> Result<(), String> {
        let mut state = self.app().document.clone();
        let d = state.history().undo_len();
        let mut k = d;
        while k > 0 {
            state.undo();
            k -= 1;
            if let Some(Some(want)) = self.snapshots.get(k)
                && *state.doc() != *want
            {
                return Err(format!(
                    "undo from depth {d} to {k} (one step at a time, on a copy) does not give that step's document: {}",
                    doc_diff(state.doc(), want)
                ));
            }
        }
        Ok(())
    }

    /// Undo to a random earlier depth must give that depth's document; redo back, the current
    /// one.
    fn check_undo(&mut self) -> Result<(), String> {
        let d = self.app().history().undo_len();
        if d == 0 || self.snapshots.len() <= d {
            return Ok(());
        }
        let known: Vec<usize> = (0..d).filter(|&k| self.snapshots[k].is_some()).collect();
        if known.is_empty() {
            return Ok(());
        }
        let k = *self.rng.pick(&known);
        let now = self.app().doc().clone();
        for _ in k..d {
            self.r.h.state_mut().undo();
        }
        let want = self.snapshots[k].clone().unwrap_or_default();
        if *self.app().doc() != want {
            return Err(format!(
                "undo from depth {d} to {k} does not give that step's document: {}",
                doc_diff(self.app().doc(), &want)
            ));
        }
        for _ in k..d {
            self.r.h.state_mut().redo();
        }
        if *self.app().doc() != now {
            return Err(format!(
                "redo from depth {k} to {d} does not give the document back"
            ));
        }
        self.step(1);
        Ok(())
    }
}

/// Where two documents differ (for failure messages).
fn doc_diff(a: &Document, b: &Document) -> String {
    if a.curves.len() != b.curves.len() {
        return format!("{} curves instead of {}", a.curves.len(), b.curves.len());
    }
    for (i, (x, y)) in a.curves.iter().zip(&b.curves).enumerate() {
        if x != y {
            return format!("curve {i}: {x:?}\n  instead of {y:?}");
        }
    }
    if a.overlays != b.overlays {
        return format!("overlays {:?}\n  instead of {:?}", a.overlays, b.overlays);
    }
    if a.polyline != b.polyline {
        return format!("polyline {:?} instead of {:?}", a.polyline, b.polyline);
    }
    if a.fit != b.fit {
        return format!("fit {:?} instead of {:?}", a.fit, b.fit);
    }
    "something else differs".into()
}

/// One episode: a random document, `n` random events.
fn episode(seed: u64, n: usize, svgs: &[PathBuf], slot: usize) -> usize {
    start_watchdog();
    let mut rng = Rng(seed);
    let doc = random_document(&mut rng, svgs);
    if std::env::var_os("CONICA_FUZZ_VERBOSE").is_some() {
        let names: Vec<&str> = doc.curves.iter().map(|c| c.name.as_str()).collect();
        eprintln!("episode {seed:#x}: {} curves {names:?}", names.len());
    }
    let dir = std::env::temp_dir().join(format!("conica-fuzz-{}-{seed:x}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    // Saves and exports go to a temporary folder (the dialogs start there, also for an untitled
    // document: Ctrl+N, then Save As).
    let mut app = EditorApp::new(doc, Some(dir.join("fuzz.conica.json")));
    app.files.start_dir = Some(dir.clone());
    // The menus' Paste reads fixed text, not this machine's clipboard (reproducible): an SVG
    // path from another program, or no clipboard at all.
    app.paste_source = conica::app::editor::path_actions::PasteSource::Fixed(if rng.chance(0.5) {
        Ok("<path d=\"M 0 0 C 10 20 30 20 40 0 L 50 -5\"/>".into())
    } else {
        Err("no system clipboard is available (fuzzer)".into())
    });
    // The app's own policy: slow work moves to workers (the fuzzer waits a little for it).
    app.cache.policy = BackgroundPolicy::Auto;
    app.settings.show_plots = rng.chance(0.7);
    let r = rig(app, W, H);
    let limits = r.device.limits();
    let uploader = conica::render::Renderer::new(
        &r.device,
        conica::render::RenderTarget::new(wgpu::TextureFormat::Rgba8Unorm),
    );
    let mut f = Fuzz {
        rng,
        r,
        uploader,
        limits,
        snapshots: Vec::new(),
        log: Vec::new(),
        events: 0,
    };
    f.record();
    let result = catch_unwind(AssertUnwindSafe(|| {
        for i in 0..n {
            set_place(slot, seed, i);
            let t0 = std::time::Instant::now();
            let ev = f.event();
            let t1 = t0.elapsed().as_secs_f64() * 1e3;
            if std::env::var_os("CONICA_FUZZ_VERBOSE").is_some() {
                eprintln!("  {i:4} {t1:9.1} ms {ev:?}");
            }
            f.log.push(ev);
            let t2 = std::time::Instant::now();
            f.settle();
            if std::env::var_os("CONICA_FUZZ_VERBOSE").is_some() {
                let ms = t2.elapsed().as_secs_f64() * 1e3;
                eprintln!("  {i:4} {ms:9.1} ms settle");
                if ms > 500.0 {
                    let app = f.app();
                    for (ci, e) in app.cache.entries.iter().enumerate() {
                        if let Some(e) = e {
                            eprintln!(
                                "       curve {ci} {}: polyline {:.1} ms fit {:.1} ms psi {:.1} ms, frame {:.1} ms",
                                app.doc().curves[ci].curve.kind_name(),
                                e.poly.last_ms(),
                                e.fit.last_ms(),
                                e.psi.last_ms(),
                                app.frame_stats.last_ms
                            );
                        }
                    }
                    eprintln!("       polyline settings {:?}", app.doc().polyline);
                }
            }
            f.events += 1;
            if let Err(e) = f.check() {
                return Err(format!("event {i}: {e}"));
            }
            let t3 = std::time::Instant::now();
            if i % 4 == 3
                && let Err(e) = f.check_upload()
            {
                return Err(format!("event {i}: {e}"));
            }
            if std::env::var_os("CONICA_FUZZ_VERBOSE").is_some() {
                eprintln!("  {i:4} {:9.1} ms upload", t3.elapsed().as_secs_f64() * 1e3);
            }
            // A whole frame drawn through the paint callback, once in a while (slow on the
            // software rasteriser).
            if i % 125 == 124 {
                f.r.render()
                    .map_err(|e| format!("event {i}: render: {e}"))?;
                if let Err(e) = f.check() {
                    return Err(format!("event {i} (rendered): {e}"));
                }
            }
            f.record();
            if std::env::var_os("CONICA_FUZZ_FULL_UNDO").is_some()
                && let Err(e) = f.check_undo_all()
            {
                return Err(format!("event {i}: {e}"));
            }
            if i % 25 == 24
                && let Err(e) = f.check_undo()
            {
                return Err(format!("event {i}: {e}"));
            }
        }
        Ok(())
    }));
    let _ = std::fs::remove_dir_all(&dir);
    let tail = |log: &[Ev]| {
        log.iter()
            .rev()
            .take(12)
            .rev()
            .map(|e| format!("  {e:?}"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    match result {
        Ok(Ok(())) => f.events,
        Ok(Err(msg)) => panic!(
            "editor_fuzz failed: {msg}\nepisode seed {seed:#x} (replay: CONICA_FUZZ_EPISODE={seed:#x}); last events:\n{}",
            tail(&f.log)
        ),
        Err(p) => {
            eprintln!(
                "editor_fuzz: panic in episode seed {seed:#x} (replay: CONICA_FUZZ_EPISODE={seed:#x}) at event {}; last events:\n{}",
                f.log.len(),
                tail(&f.log)
            );
            std::panic::resume_unwind(p)
        }
    }
}

/// The files in the repository (not `target/` or `.git`), to check that no event saved into it.
fn repo_files() -> std::collections::BTreeSet<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut out = std::collections::BTreeSet::new();
    let mut stack = vec![root.clone()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if d == root && (e.file_name() == "target" || e.file_name() == ".git") {
                continue;
            }
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                stack.push(p);
            } else {
                out.insert(p);
            }
        }
    }
    out
}

/// Runs `total` events from the master seed `seed` (episodes of [`EPISODE`] events). With
/// `CONICA_FUZZ_KEEP_GOING` set (long runs), a failing episode is reported and the run goes on;
/// the test fails at the end with every failing seed. A progress line every 20 episodes of a
/// run longer than the default.
fn run(seed: u64, total: usize, slot: usize) {
    let svgs = shared_svgs();
    let before = repo_files();
    let keep_going = std::env::var_os("CONICA_FUZZ_KEEP_GOING").is_some();
    let t0 = std::time::Instant::now();
    let mut master = Rng(seed);
    let mut done = 0;
    let mut episodes = 0;
    let mut failed: Vec<u64> = Vec::new();
    // Resuming a long run: its first episodes are skipped (each episode depends on its seed only).
    for _ in 0..env_u64("CONICA_FUZZ_SKIP").unwrap_or(0) {
        master.next();
        done += EPISODE;
    }
    let mut rss_early = None;
    while done < total {
        let n = EPISODE.min(total - done);
        let e0 = std::time::Instant::now();
        let s = master.next();
        if keep_going {
            match catch_unwind(AssertUnwindSafe(|| episode(s, n, &svgs, slot))) {
                Ok(k) => done += k,
                Err(_) => {
                    // The panic message (with the seed and the last events) is on stderr.
                    eprintln!("editor_fuzz: episode {s:#x} FAILED (the run goes on)");
                    failed.push(s);
                    done += n;
                }
            }
        } else {
            done += episode(s, n, &svgs, slot);
        }
        episodes += 1;
        // Nothing an event saved or exported lands in the repository.
        let new: Vec<PathBuf> = repo_files().difference(&before).cloned().collect();
        assert!(
            new.is_empty(),
            "episode {s:#x} wrote into the repository: {new:?} (replay: CONICA_FUZZ_EPISODE={s:#x})"
        );
        if std::env::var_os("CONICA_FUZZ_VERBOSE").is_some() {
            eprintln!(
                "episode {s:#x}: {:.1} s, resident set {} MB",
                e0.elapsed().as_secs_f64(),
                rss_mb()
            );
        }
        if episodes == 5 {
            rss_early = Some(rss_mb());
        }
        if total > 10_000 && episodes % 20 == 0 {
            eprintln!(
                "editor_fuzz: seed {seed:#x}: {done} of {total} events, {} failed episode(s), {:.0} s, resident set {} MB",
                failed.len(),
                t0.elapsed().as_secs_f64(),
                rss_mb()
            );
        }
    }
    eprintln!(
        "editor_fuzz: seed {seed:#x}: {done} events in {episodes} episodes, {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    // No leak across episodes (both halves run in one process, so the bound is on the sum).
    if let Some(early) = rss_early {
        let last = rss_mb();
        eprintln!("editor_fuzz: resident set {early} MB after 5 episodes, {last} MB at the end");
        assert!(
            last <= early + RSS_GROWTH_MB,
            "the resident set grew from {early} MB (5th episode) to {last} MB: a leak across episodes"
        );
    }
    assert!(
        failed.is_empty(),
        "{} episode(s) failed: {}",
        failed.len(),
        failed
            .iter()
            .map(|s| format!("CONICA_FUZZ_EPISODE={s:#x}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    assert!(done >= total);
}

/// The events of a run: `CONICA_FUZZ_EVENTS`, else 10 000 (half in each of the two tests,
/// which run in parallel).
fn half_of_the_events() -> usize {
    env_u64("CONICA_FUZZ_EVENTS")
        .map_or(10_000, |v| v as usize)
        .div_ceil(2)
}

#[test]
fn random_event_sequences_keep_the_editor_sound() {
    if let Some(seed) = env_u64("CONICA_FUZZ_EPISODE") {
        let n = env_u64("CONICA_FUZZ_EVENTS").map_or(EPISODE, |v| v as usize);
        let done = episode(seed, n, &shared_svgs(), 0);
        eprintln!("editor_fuzz: episode {seed:#x}: {done} events");
        return;
    }
    let seed = env_u64("CONICA_FUZZ_SEED").unwrap_or(DEFAULT_SEED);
    run(seed, half_of_the_events(), 0);
}

#[test]
fn random_event_sequences_keep_the_editor_sound_second_half() {
    if env_u64("CONICA_FUZZ_EPISODE").is_some() {
        return;
    }
    let seed = env_u64("CONICA_FUZZ_SEED").unwrap_or(DEFAULT_SEED);
    run(seed ^ 0x5eed_0000_0000_0001, half_of_the_events(), 1);
}

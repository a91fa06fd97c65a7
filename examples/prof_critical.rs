//! Quick component timings of critical-point finding (best of 20 batches; for profiling only —
//! the budgets live in `benches/geom.rs`).
use conica::geom::Bezier;
use conica::geom::bernstein;
use conica::geom::critical::*;
use glam::DVec2;
use std::time::{Duration, Instant};

fn best<T>(name: &str, mut f: impl FnMut() -> T) {
    let n = 200;
    let mut best = Duration::MAX;
    for _ in 0..20 {
        let t = Instant::now();
        for _ in 0..n {
            std::hint::black_box(f());
        }
        best = best.min(t.elapsed() / n);
    }
    println!("{name}: {best:?}");
}

fn main() {
    let pts = [
        (0.0, 0.0),
        (1.0, 2.0),
        (2.5, 2.6),
        (4.0, 1.0),
        (5.0, -1.5),
        (6.5, -2.0),
        (8.0, 0.5),
        (9.0, 2.5),
        (10.0, 1.0),
    ];
    let Ok(b) = Bezier::new(pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect()) else {
        return;
    };
    best("inflections", || inflections(&b));
    best("sextactic", || sextactic_points(&b));
    best("cusps", || cusps(&b));
    best("sextactic poly", || sextactic_polynomial(&b));
    let p = sextactic_polynomial(&b);
    best("N roots", || bernstein::sign_change_roots(&p, 1e-15));
}

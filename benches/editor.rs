//! Editor budgets (issue 5), on the default document with every overlay on:
//! - recomputing the derived geometry after moving one control point (≤ 4 ms median);
//! - building the frame's scene (≤ 1 ms).

use std::hint::black_box;

use conica::app::editor::default_document;
use conica::app::editor::derived::{BackgroundPolicy, DerivedCache};
use conica::app::editor::scene::{SceneExtras, build_scene};
use conica::app::editor::theme::{OverlayId, Palette, ThemeKind};
use conica::geom::AnyCurve;
use criterion::{Criterion, criterion_group, criterion_main};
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

criterion_group!(benches, bench);
criterion_main!(benches);

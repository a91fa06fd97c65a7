//! Speed of `font-quadratic` (issue 18, item 5): the whole of NimbusRoman-Regular.otf in segment
//! mode at 1 font unit on one core (rayon with one thread; the outlines read once before, as
//! cu2qu's timing also leaves reading out), the certified distance of the report left to the
//! first bound below T; and the same on all cores.
//! `examples/font_compare.rs` prints it per cubic segment beside cu2qu and kurbo.
//!
//! Budget (issue 18, item 5): less time per core than compiled cu2qu on the same machine, i.e.
//! 8 875 cubics × cu2qu's µs per segment (`python3 examples/cu2qu_font.py FONT OUT ALL`: 1.9 µs on
//! an idle core, so ≤ 17 ms for the one-core case). Measured on the loaded shared machine by CPU
//! time (`examples/cu2qu_cpu.py` beside `examples/prof_font`): about 0.65× cu2qu's (README).

use std::hint::black_box;
use std::path::{Path, PathBuf};

use conica::app::font::FontFile;
use conica::app::font::convert::{ConvertOptions, Mode, convert_outlines, read_outlines};
use criterion::{Criterion, criterion_group, criterion_main};

fn font_path() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    for c in [
        here.join("../shared/data/fonts/NimbusRoman-Regular.otf"),
        PathBuf::from("/work/shared/data/fonts/NimbusRoman-Regular.otf"),
    ] {
        if c.is_file() {
            return c;
        }
    }
    here.join("../shared/data/fonts/NimbusRoman-Regular.otf")
}

fn bench(c: &mut Criterion) {
    let font = FontFile::open(&font_path()).expect("the shared NimbusRoman-Regular.otf");
    let names: Vec<String> = font.glyphs().iter().map(|g| g.name.clone()).collect();
    let outlines = read_outlines(&[&font], &names).expect("outlines");
    let mut opts = ConvertOptions::new(1.0, Mode::Segment);
    opts.run.tight_report = false;
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a thread pool");
    let mut g = c.benchmark_group("font_quadratic");
    g.sample_size(10);
    g.bench_function("nimbus_whole_font_segment_1unit_one_core", |b| {
        b.iter(|| {
            one.install(|| convert_outlines(black_box(&names), &outlines, &opts))
                .expect("converts")
        })
    });
    g.bench_function("nimbus_whole_font_segment_1unit_all_cores", |b| {
        b.iter(|| convert_outlines(black_box(&names), &outlines, &opts).expect("converts"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

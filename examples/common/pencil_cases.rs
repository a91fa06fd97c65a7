//! The strokes and the measurement of issue 7's peer comparison, shared by
//! `examples/pencil_compare.rs` (which prints the table) and `tests/pencil_compare.rs` (which
//! holds the goal), both including this file with `#[path]`: the pencil's G2 quadratic
//! B-spline (AAL control polygon per inflection-free piece) against kurbo's curve fitting
//! (`simplify_bezpath` with `SimplifyOptLevel::Optimize`, i.e. `fit_to_bezpath_opt` per
//! corner-free subpath; cubic, G1) on the same smoothed strokes at the same accuracy, both
//! measured by one Hausdorff checker (`geom::stroke::hausdorff_distance`, dense two-sided)
//! against the smooth curve.
//!
//! Counts are control points: on-curve plus off-curve for kurbo's cubics (1 + 3 per segment per
//! subpath), the B-spline control points for ours.

use std::f64::consts::PI;
use std::time::Instant;

use conica::geom::Bezier;
use conica::geom::path::Path;
use conica::geom::stroke::{
    StrokeOptions, StrokeSample, fit_stroke, hausdorff_distance, stroke_bspline,
};
use glam::DVec2;
use kurbo::simplify::{SimplifyOptLevel, SimplifyOptions, simplify_bezpath};
use kurbo::{BezPath, PathEl, Point};

/// A test stroke's shape on [0, 1].
pub type Shape = Box<dyn Fn(f64) -> DVec2>;

/// xorshift64* with Box–Muller.
pub struct Rng(pub u64);

impl Rng {
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    pub fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }
}

/// Samples about `spacing` apart in arc length along f on [0, 1], with Gaussian noise σ.
pub fn stroke(f: &dyn Fn(f64) -> DVec2, spacing: f64, sigma: f64, seed: u64) -> Vec<StrokeSample> {
    let dense: Vec<DVec2> = (0..=20_000).map(|i| f(f64::from(i) / 20_000.0)).collect();
    let mut rng = Rng(seed);
    let mut out = vec![];
    let mut acc = 0.0;
    let mut next = 0.0;
    for (i, w) in dense.windows(2).enumerate() {
        let l = (w[1] - w[0]).length();
        while next <= acc + l {
            let u = if l > 0.0 { (next - acc) / l } else { 0.0 };
            let p = w[0].lerp(w[1], u);
            let noise = DVec2::new(rng.normal(), rng.normal()) * sigma;
            out.push(StrokeSample {
                pos: p + noise,
                time: i as f64 / 1000.0,
            });
            next += spacing;
        }
        acc += l;
    }
    out
}

fn to_kurbo(path: &Path) -> Vec<PathEl> {
    let p = |v: DVec2| Point::new(v.x, v.y);
    let mut els = vec![PathEl::MoveTo(p(path.start()))];
    for s in path.segments() {
        let mut c = s.clone();
        while c.degree() < 3 {
            c = c.elevate();
        }
        let q = c.points();
        els.push(PathEl::CurveTo(p(q[1]), p(q[2]), p(q[3])));
    }
    els
}

/// kurbo's result as Conica paths (one per subpath) and its control-point count.
fn from_kurbo(b: &BezPath) -> (Vec<Path>, usize) {
    let v = |p: Point| DVec2::new(p.x, p.y);
    let mut paths = vec![];
    let mut segs: Vec<Bezier> = vec![];
    let mut cur = DVec2::ZERO;
    let mut count = 0;
    let mut flush = |segs: &mut Vec<Bezier>| {
        if !segs.is_empty()
            && let Ok(p) = Path::from_beziers(std::mem::take(segs), false)
        {
            paths.push(p);
        }
    };
    for el in b.elements() {
        match *el {
            PathEl::MoveTo(p) => {
                flush(&mut segs);
                cur = v(p);
                count += 1;
            }
            PathEl::LineTo(p) => {
                if let Ok(s) = Bezier::new(vec![cur, v(p)]) {
                    segs.push(s);
                }
                cur = v(p);
                count += 1;
            }
            PathEl::QuadTo(a, p) => {
                if let Ok(s) = Bezier::new(vec![cur, v(a), v(p)]) {
                    segs.push(s);
                }
                cur = v(p);
                count += 2;
            }
            PathEl::CurveTo(a, b2, p) => {
                if let Ok(s) = Bezier::new(vec![cur, v(a), v(b2), v(p)]) {
                    segs.push(s);
                }
                cur = v(p);
                count += 3;
            }
            PathEl::ClosePath => {}
        }
    }
    flush(&mut segs);
    (paths, count)
}

/// Hausdorff distance between the smooth curve and a set of pieces (each piece checked against
/// the part of the smooth curve it approximates: the union, two-sided).
fn distance_to_union(smooth: &Path, pieces: &[Path]) -> f64 {
    let Ok(joined) = Path::from_beziers(
        pieces
            .iter()
            .flat_map(|p| p.segments().iter().cloned())
            .collect(),
        false,
    ) else {
        return f64::NAN;
    };
    hausdorff_distance(smooth, &joined, 512)
}

/// One row of the comparison.
pub struct Row {
    pub stroke: &'static str,
    pub accuracy: f64,
    pub ours: usize,
    pub ours_distance: f64,
    pub ours_ms: f64,
    pub kurbo: usize,
    pub kurbo_distance: f64,
    pub kurbo_ms: f64,
}

/// The comparison's rows: four strokes (σ = 0.5 px noise, 3 px spacing, noise seed 11),
/// accuracies 0.25, 0.5, 1.
pub fn rows() -> anyhow::Result<Vec<Row>> {
    rows_with_seed(11)
}

/// [`rows`] with another noise seed.
pub fn rows_with_seed(seed: u64) -> anyhow::Result<Vec<Row>> {
    let deg8 = Bezier::new(
        [
            (0.0, 0.0),
            (60.0, 160.0),
            (160.0, 200.0),
            (260.0, 120.0),
            (300.0, 0.0),
            (360.0, -100.0),
            (460.0, -60.0),
            (520.0, 60.0),
            (600.0, 80.0),
        ]
        .iter()
        .map(|&(x, y)| DVec2::new(x, y))
        .collect(),
    )?;
    let s_curve = Bezier::new(vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(150.0, 150.0),
        DVec2::new(150.0, -150.0),
        DVec2::new(300.0, 0.0),
    ])?;
    let cases: Vec<(&'static str, Shape)> = vec![
        (
            "circle r=80, 300°",
            Box::new(|t| {
                let a = 300f64.to_radians() * t;
                DVec2::new(80.0 * a.cos(), 80.0 * a.sin())
            }),
        ),
        ("degree-8 Bézier", Box::new(move |t| deg8.eval(t))),
        (
            "two inflections",
            Box::new(|t| {
                let u = 0.6 + 8.2 * t;
                DVec2::new(60.0 * u, 40.0 * u.sin())
            }),
        ),
        (
            "S + corner",
            Box::new(move |t| {
                if t <= 0.5 {
                    s_curve.eval(2.0 * t)
                } else {
                    // A straight leg leaving the S's end at 110° to its tangent.
                    let end = DVec2::new(300.0, 0.0);
                    let d = DVec2::from_angle(-110f64.to_radians())
                        .rotate(DVec2::new(1.0, 1.0).normalize());
                    end + d * (300.0 * (t - 0.5))
                }
            }),
        ),
    ];
    let mut out = vec![];
    for (name, f) in &cases {
        let samples = stroke(f.as_ref(), 3.0, 0.5, seed);
        let fit = fit_stroke(&samples, &StrokeOptions::default())?;
        for acc in [0.25, 0.5, 1.0] {
            let t = Instant::now();
            let ours = stroke_bspline(&fit, acc)?;
            let ours_ms = t.elapsed().as_secs_f64() * 1e3;
            // Per corner-free run against the run's smooth curve (the runs' B-splines meet at
            // the corners only up to the accuracy, so they are not one path).
            let ours_h = ours
                .runs
                .iter()
                .zip(&fit.runs)
                .map(|(r, run)| hausdorff_distance(&r.spline, &run.path, 512))
                .fold(0.0, f64::max);
            let els = to_kurbo(&fit.path);
            let opts = SimplifyOptions::default().opt_level(SimplifyOptLevel::Optimize);
            let t = Instant::now();
            let k = simplify_bezpath(els, acc, &opts);
            let k_ms = t.elapsed().as_secs_f64() * 1e3;
            let (k_paths, k_count) = from_kurbo(&k);
            out.push(Row {
                stroke: name,
                accuracy: acc,
                ours: ours.control_point_count(),
                ours_distance: ours_h,
                ours_ms,
                kurbo: k_count,
                kurbo_distance: distance_to_union(&fit.path, &k_paths),
                kurbo_ms: k_ms,
            });
        }
    }
    Ok(out)
}

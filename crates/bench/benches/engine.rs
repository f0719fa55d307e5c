//! Engine benchmarks: detection, matching, correspondence and interpolation.
//!
//! `cargo bench -p shapemorph-bench --bench engine`

use divan::{black_box, Bencher};
use shapemorph::{
    spec::SamplingParams,
    stage::{
        CostMatrix, CostTables, Descriptor, FeatureDetector, MatchProblem, Matcher,
        PathInterpolator, SampledContour,
    },
    Contour,
};
use shapemorph_bench::{spiky_polygon, wavy_polygon};
use shapemorph_fixtures::Lcg;

fn main() {
    divan::main();
}

/// IPAN detection on contours of 500, 2000 and 8000 vertices (samples = vertex count, so
/// every vertex is a sample).
#[divan::bench(args = [500, 2000, 8000])]
fn detect_ipan(b: Bencher, n: usize) {
    let c = Contour::polygon(&wavy_polygon(n, 1)).unwrap();
    let s = SampledContour::new(&c, &SamplingParams { samples: n }).unwrap();
    let det = shapemorph::ipan::Ipan::default();
    b.bench(|| det.detect(black_box(&s)).unwrap());
}

/// Covariance descriptors and cost tables for a 2000-vertex contour.
#[divan::bench]
fn describe_covariance_2000(b: Bencher) {
    let c = Contour::polygon(&wavy_polygon(2000, 2)).unwrap();
    let s = SampledContour::new(&c, &SamplingParams { samples: 2000 }).unwrap();
    let f = shapemorph::ipan::Ipan::default().detect(&s).unwrap();
    let d = shapemorph::covariance::CovarianceDescriptor::default();
    b.bench(|| {
        let desc = d.describe(black_box(&s), &f).unwrap();
        d.costs(&desc, &desc).unwrap()
    });
}

fn random_tables(m: usize, n: usize, seed: u64) -> CostTables {
    let mut rng = Lcg(seed);
    CostTables {
        similarity: CostMatrix::from_fn(m, n, |_, _| rng.range(0.0, 0.1)),
        discard_source: (0..m).map(|_| rng.range(0.0, 0.05)).collect(),
        discard_target: (0..n).map(|_| rng.range(0.0, 0.05)).collect(),
    }
}

/// The skip DP over all cyclic shifts, against the number of features per side.
#[divan::bench(args = [10, 25, 50, 100, 200])]
fn match_skip_dp_closed(b: Bencher, features: usize) {
    let t = random_tables(features, features, 3);
    let m = shapemorph::skip_dp::SkipDp::default();
    b.bench(|| {
        m.match_features(&MatchProblem {
            closed: true,
            forward: black_box(&t),
            reversed: None,
        })
        .unwrap()
    });
}

/// A full correspondence (sampling, detection, descriptors, matching, vertex correspondence,
/// interpolation set-up) of two 2000-vertex contours with the default pipeline.
#[divan::bench(sample_count = 20)]
fn full_correspondence_2000(b: Bencher) {
    let a = Contour::polygon(&wavy_polygon(2000, 4)).unwrap();
    let t = Contour::polygon(&spiky_polygon(2000, 9)).unwrap();
    let p = shapemorph::default_pipeline();
    b.bench(|| p.morph(black_box(&a), black_box(&t)).unwrap());
}

fn interp_inputs(n: usize) -> (Vec<kurbo::Point>, Vec<kurbo::Point>) {
    (wavy_polygon(n, 5), spiky_polygon(n, 11))
}

/// One intrinsic frame; divan's counter reports time per vertex.
#[divan::bench(args = [64, 256, 1024, 4096, 16384, 65536])]
fn frame_intrinsic(b: Bencher, n: usize) {
    let (a, t) = interp_inputs(n);
    let i = shapemorph::intrinsic::Intrinsic::default()
        .prepare(&a, &t, true)
        .unwrap();
    let mut out = Vec::with_capacity(n);
    b.counter(divan::counter::ItemsCount::new(n))
        .bench_local(|| {
            i.frame_into(black_box(0.37), &mut out);
            black_box(&out);
        });
}

/// One linear frame, side by side with the intrinsic one.
#[divan::bench(args = [64, 256, 1024, 4096, 16384, 65536])]
fn frame_linear(b: Bencher, n: usize) {
    let (a, t) = interp_inputs(n);
    let i = shapemorph::linear::Linear::default()
        .prepare(&a, &t, true)
        .unwrap();
    let mut out = Vec::with_capacity(n);
    b.counter(divan::counter::ItemsCount::new(n))
        .bench_local(|| {
            i.frame_into(black_box(0.37), &mut out);
            black_box(&out);
        });
}

/// The paper's Figure 8 on synthetic outlines: a full correspondence of two 300-vertex
/// contours with the default pipeline, against the number of samples (the paper's claim: the
/// cost stays nearly flat, the work being in the features).
#[divan::bench(args = [512, 2048, 8192], sample_count = 20)]
fn correspondence_by_samples(b: Bencher, samples: usize) {
    let a = Contour::polygon(&wavy_polygon(300, 4)).unwrap();
    let t = Contour::polygon(&spiky_polygon(300, 9)).unwrap();
    let mut p = shapemorph::default_pipeline();
    p.sampling.samples = samples;
    b.bench(|| p.morph(black_box(&a), black_box(&t)).unwrap());
}

/// The vertex correspondence of a 2000-vertex wavy outline and a 2000-vertex spiky one by
/// the default pipeline: the polygons a 2000-vertex morph interpolates.
fn morph_2000() -> (Vec<kurbo::Point>, Vec<kurbo::Point>) {
    let a = Contour::polygon(&wavy_polygon(2000, 4)).unwrap();
    let t = Contour::polygon(&spiky_polygon(2000, 9)).unwrap();
    let m = shapemorph::default_pipeline().morph(&a, &t).unwrap();
    let c = m.correspondence();
    (c.source.clone(), c.target.clone())
}

/// Preparing the interpolation of a 2000-vertex morph: intrinsic, and simple (intrinsic and
/// the exact test of both ends), side by side.
#[divan::bench(args = ["intrinsic", "simple"])]
fn prepare_2000(b: Bencher, kind: &str) {
    let (a, t) = morph_2000();
    let i: Box<dyn PathInterpolator> = match kind {
        "simple" => Box::new(shapemorph::simple::Simple::default()),
        _ => Box::new(shapemorph::intrinsic::Intrinsic::default()),
    };
    b.bench_local(|| i.prepare(black_box(&a), black_box(&t), true).unwrap());
}

/// A frame of a 2000-vertex morph: intrinsic, and simple (the intrinsic frame and its exact
/// test; these frames are simple, so nothing is mended), side by side.
#[divan::bench(args = ["intrinsic", "simple"])]
fn frame_2000(b: Bencher, kind: &str) {
    let (a, t) = morph_2000();
    let i = match kind {
        "simple" => shapemorph::simple::Simple::default().prepare(&a, &t, true),
        _ => shapemorph::intrinsic::Intrinsic::default().prepare(&a, &t, true),
    }
    .unwrap();
    let mut out = Vec::with_capacity(a.len());
    b.bench_local(|| {
        i.frame_into(black_box(0.37), &mut out);
        black_box(&out);
    });
}

/// The exact simplicity test of one 2000-vertex frame (the sweep), against the
/// brute-force test of every pair of edges.
#[divan::bench(args = ["sweep", "brute-force"])]
fn simplicity_test_2000(b: Bencher, kind: &str) {
    let (a, _) = morph_2000();
    b.bench_local(|| match kind {
        "sweep" => shapemorph::numerics::simplicity::is_simple(black_box(&a), true),
        _ => shapemorph::numerics::simplicity::is_simple_brute_force(black_box(&a), true),
    });
}

/// A mended frame: a 2000-vertex star into itself turned half round with its start moved a
/// third of the way, whose intrinsic frames cross in the middle; the stretch's plan made
/// before timing (the first mended frame of a stretch also tests its paths).
#[divan::bench]
fn frame_2000_mended(b: Bencher) {
    let a = spiky_polygon(2000, 9);
    let t: Vec<kurbo::Point> = (0..2000)
        .map(|k| {
            let p = a[(k + 667) % 2000];
            kurbo::Point::new(-p.x, -p.y * 0.5)
        })
        .collect();
    let i = shapemorph::simple::SimpleInterpolation::new(
        &a,
        &t,
        true,
        &shapemorph::simple::Simple::default(),
        None,
    )
    .unwrap();
    let mut out = Vec::with_capacity(a.len());
    let how = i.mended(0.5, &mut out);
    assert!(shapemorph::numerics::simplicity::is_simple(&out, true));
    b.bench_local(|| {
        i.mended(black_box(0.5), &mut out);
        black_box(how);
    });
}

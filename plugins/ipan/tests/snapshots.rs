//! Snapshots of the features of every fixture shape (input fraction to 1e-6, kind).

mod common;

use common::*;
use shapemorph_core::FeatureKind;

fn kind_word(k: FeatureKind) -> &'static str {
    match k {
        FeatureKind::Corner => "corner",
        FeatureKind::Endpoint => "endpoint",
        FeatureKind::Virtual => "virtual",
    }
}

#[test]
fn fixture_features() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../../../snapshots/ipan");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        for (name, path) in shapes() {
            let (s, f) = detect(&path, 512);
            let mut text = String::new();
            for (x, k) in fractions(&s, &f) {
                let r = (x * 1e6).round() / 1e6;
                let r = if r == 0.0 { 0.0 } else { r };
                text += &format!("{r:.6} {}\n", kind_word(k));
            }
            insta::assert_snapshot!(name, text);
        }
    });
}

/// Detection time at 500, 2000 and 8000 vertices: the fish outline as a polygon of that many
/// vertices (evenly spaced in its cubics' parameter), and a random star-shaped polygon (a
/// jagged worst case), each sampled with as many uniform samples as it has vertices. Run with
/// `cargo test --release -p shapemorph-ipan --test snapshots -- --ignored --nocapture`.
#[test]
#[ignore]
fn timing() {
    use kurbo::ParamCurve;
    use shapemorph_core::{fixtures, Contour, FeatureDetector, SampledContour, SamplingParams};
    let mut rng = fixtures::Lcg(1);
    for n in [500, 2000, 8000] {
        let segs: Vec<kurbo::PathSeg> = fixtures::fish().segments().collect();
        let per = n / segs.len();
        let fish: Vec<kurbo::Point> = segs
            .iter()
            .flat_map(|s| (0..per).map(move |k| s.eval(k as f64 / per as f64)))
            .collect();
        let star = fixtures::random_polygon(&mut rng, n, 100.0);
        for (name, pts) in [("fish", fish), ("random", star)] {
            let c = Contour::polygon(&pts).unwrap();
            let s = SampledContour::new(&c, &SamplingParams { samples: n }).unwrap();
            let d = shapemorph_ipan::Ipan::default();
            let t = std::time::Instant::now();
            let reps = 5;
            let mut count = 0;
            for _ in 0..reps {
                count = d.detect(&s).unwrap().len();
            }
            println!(
                "{name} {} vertices, {} samples: {:?} per detect, {count} features",
                pts.len(),
                s.len(),
                t.elapsed() / reps
            );
        }
    }
}

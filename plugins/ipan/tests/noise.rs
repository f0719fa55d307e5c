//! The detector's noise adaptation: a no-op on clean outlines, fewer spurious corners and the
//! real ones kept on noisy ones, its parameters validated by name.

mod common;

use common::*;
use kurbo::{Point, Vec2};
use shapemorph_core::{Contour, FeatureDetector, FeatureKind, SampledContour, SamplingParams};
use shapemorph_fixtures::{self as fixtures, Lcg};
use shapemorph_ipan::Ipan;

/// The detector that never adapts (and otherwise the defaults).
fn never() -> Ipan {
    Ipan {
        noise_threshold: 1.0,
        ..Ipan::default()
    }
}

/// Every vertex moved along its normal (from its neighbours) by a Gaussian of standard
/// deviation `sigma`.
fn add_noise(p: &[Point], sigma: f64, rng: &mut Lcg) -> Vec<Point> {
    let n = p.len();
    (0..n)
        .map(|i| {
            let d = p[(i + 1) % n] - p[(i + n - 1) % n];
            let normal = Vec2::new(-d.y, d.x) / d.hypot();
            let u1 = rng.next_f64().max(1e-300);
            let u2 = rng.next_f64();
            let g = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            p[i] + normal * (sigma * g)
        })
        .collect()
}

fn perimeter(p: &[Point]) -> f64 {
    (0..p.len())
        .map(|i| p[i].distance(p[(i + 1) % p.len()]))
        .sum()
}

/// On clean outlines (the fixtures' curves and polygons, a dense polygon of a smooth blob,
/// open and closed, at three densities) the default detector finds exactly the features of
/// the one that never adapts.
#[test]
fn clean_outlines_keep_their_features() {
    let blob: Vec<Point> = (0..800)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 800.0;
            let r = 40.0 + 6.0 * (5.0 * a).sin() + 2.0 * (3.0 * a).cos();
            Point::new(r * a.cos(), r * a.sin())
        })
        .collect();
    let mut contours: Vec<Contour> = fixtures::all()
        .into_iter()
        .map(|(_, p)| Contour::from_bezpath(&p).unwrap())
        .collect();
    for poly in [
        fixtures::animal(),
        fixtures::star(9, 10.0, 4.0),
        fixtures::subdivide_edges(&fixtures::star(5, 10.0, 4.0), 1, 40),
        blob,
    ] {
        contours.push(Contour::polygon(&poly).unwrap());
        contours.push(Contour::polyline(&poly).unwrap());
    }
    let mut compared = 0;
    for c in &contours {
        for samples in [256, 512, 2048] {
            let s = SampledContour::new(c, &SamplingParams { samples }).unwrap();
            let got = Ipan::default().detect(&s).unwrap();
            assert_eq!(got, never().detect(&s).unwrap(), "{samples} samples");
            compared += got.len();
        }
    }
    assert!(compared > 500, "{compared}");
}

/// A star of 6 tips (turns of 132°) and 6 notches (72°) as a polygon of 600 vertices under
/// normal noise of 1% of its perimeter, five draws: with the adaptation nearly every tip has a
/// corner within 2.5% of the perimeter, and most corners do, notches included (the coarser copy rounds them the most),
/// and there are fewer corners than without it, which finds corners of the noise's own.
#[test]
fn noisy_outlines_lose_the_noise_corners() {
    let star = fixtures::star(6, 50.0, 25.0);
    let dense = fixtures::subdivide_edges(&star, 1, 49);
    assert_eq!(dense.len(), 600);
    let per = perimeter(&dense);
    let (mut adapted, mut plain, mut found, mut tips) = (0, 0, 0, 0);
    for seed in 1..6 {
        let noisy = add_noise(&dense, 0.01 * per, &mut Lcg(seed));
        let s = sampled(&fixtures::polygon_to_path(&noisy), 512);
        assert!(shapemorph_core::smoothing::noise_level(&s, 0.008) > 0.005);
        let corners = |d: &Ipan| -> Vec<Point> {
            d.detect(&s)
                .unwrap()
                .iter()
                .filter(|f| f.kind == FeatureKind::Corner)
                .map(|f| s.input_point(f.index))
                .collect()
        };
        let with = corners(&Ipan::default());
        for (k, corner) in star.iter().enumerate() {
            let near = with
                .iter()
                .map(|q| q.distance(*corner))
                .fold(f64::INFINITY, f64::min);
            let hit = usize::from(near <= 0.025 * per);
            // The star's vertices alternate tip, notch.
            if k % 2 == 0 {
                tips += hit;
            }
            found += hit;
        }
        adapted += with.len();
        plain += corners(&never()).len();
    }
    assert!(tips >= 28, "{tips} of 30 tips found");
    assert!(found >= 48, "{found} of 60 corners found");
    assert!(
        adapted < plain,
        "{adapted} corners adapted, {plain} without"
    );
}

/// Out-of-range noise parameters are errors that name the field.
#[test]
fn noise_parameters_are_validated_by_name() {
    for (field, d) in [
        (
            "noise_threshold",
            Ipan {
                noise_threshold: -0.1,
                ..Ipan::default()
            },
        ),
        (
            "noise_threshold",
            Ipan {
                noise_threshold: 1.5,
                ..Ipan::default()
            },
        ),
        (
            "noise_smoothing",
            Ipan {
                noise_smoothing: f64::NAN,
                ..Ipan::default()
            },
        ),
        (
            "noise_smoothing",
            Ipan {
                noise_smoothing: 101.0,
                ..Ipan::default()
            },
        ),
        (
            "persistence",
            Ipan {
                persistence: -1.0,
                ..Ipan::default()
            },
        ),
        (
            "persistence",
            Ipan {
                persistence: f64::INFINITY,
                ..Ipan::default()
            },
        ),
    ] {
        let e = FeatureDetector::validate(&d).unwrap_err();
        assert_eq!(e.field, field, "{e}");
    }
    // The ends of the ranges are fine, and a spec may leave the fields out.
    let d: Ipan = serde_json::from_str(r#"{"noise_threshold": 1.0, "persistence": 0.0}"#).unwrap();
    FeatureDetector::validate(&d).unwrap();
    assert_eq!(d.noise_smoothing, Ipan::default().noise_smoothing);
}

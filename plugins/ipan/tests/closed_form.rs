//! Shapes whose features are known in closed form, the noise case, and bad parameters.

mod common;

use common::*;
use kurbo::{BezPath, Point};
use shapemorph_core::{Contour, FeatureDetector, FeatureKind, SampledContour, SamplingParams};
use shapemorph_fixtures as fixtures;
use shapemorph_ipan::Ipan;

/// Indices of the inserted samples (polygon vertices here).
fn vertex_indices(s: &SampledContour) -> Vec<usize> {
    (0..s.len())
        .filter(|&k| s.samples()[k].kind.is_inserted())
        .collect()
}

#[test]
fn square_gives_exactly_its_corners() {
    for samples in [64, 256, 512, 2048] {
        let (s, f) = detect(&poly(&fixtures::square(100.0)), samples);
        let idx: Vec<usize> = f.iter().map(|x| x.index).collect();
        assert_eq!(idx, vertex_indices(&s), "{samples} samples");
        for x in &f {
            assert_eq!(x.kind, FeatureKind::Corner);
            // A right angle: sharpness π/2, a little less on the smoothed copy (the corner is
            // rounded over 2.5 sigma).
            assert!(
                x.strength > 1.2 && x.strength <= std::f64::consts::FRAC_PI_2,
                "{}",
                x.strength
            );
        }
    }
}

#[test]
fn star_gives_its_ten_vertices() {
    let (s, f) = detect(&poly(&fixtures::star(5, 50.0, 20.0)), 512);
    let idx: Vec<usize> = f.iter().map(|x| x.index).collect();
    let verts = vertex_indices(&s);
    assert_eq!(verts.len(), 10);
    assert_eq!(idx, verts);
    assert!(f.iter().all(|x| x.kind == FeatureKind::Corner));
    // Tips are sharper than the concave inner vertices.
    for x in &f {
        let p = s.input_point(x.index);
        let tip = p.to_vec2().hypot() > 35.0;
        assert_eq!(tip, x.strength > 1.5, "{p:?} strength {}", x.strength);
    }
}

#[test]
fn l_shape_and_cross_give_their_vertices() {
    for pts in [fixtures::l_shape(), fixtures::cross()] {
        let (s, f) = detect(&poly(&pts), 512);
        let idx: Vec<usize> = f.iter().map(|x| x.index).collect();
        assert_eq!(idx, vertex_indices(&s));
        assert!(f.iter().all(|x| x.kind == FeatureKind::Corner));
    }
}

/// Input fraction of a point of the rounded rectangle's outline, walking from (0, 0) along
/// (100, 0), (100, 30), the quarter circle, (70, 60), (0, 60). Perimeter 260 + 15π.
fn rounded_rect_perimeter() -> f64 {
    260.0 + 15.0 * std::f64::consts::PI
}

#[test]
fn rounded_rect_gives_three_corners_and_no_corner_on_the_round() {
    let (s, f) = detect(&fixtures::rounded_rect(), 512);
    let per = rounded_rect_perimeter();
    let corners: Vec<f64> = f
        .iter()
        .filter(|x| x.kind == FeatureKind::Corner)
        .map(|x| s.input_fraction(x.index))
        .collect();
    // The three sharp corners (0,0), (100,0), (0,60), exactly at their vertices.
    let want = [
        0.0,
        100.0 / per,
        (200.0 + 15.0 * std::f64::consts::PI) / per,
    ];
    assert_eq!(corners.len(), 3, "{f:?}");
    for (a, b) in corners.iter().zip(want) {
        // (the perimeter is that of the cubic, 1e-5 off the quarter circle's)
        assert!((a - b).abs() < 1e-4, "{corners:?} vs {want:?}");
    }
    // The rounded corner (arc from (100,30) to (70,60), fractions [130, 130 + 15π] / per, with
    // the straight stretches next to it) holds no corner, only virtual features. Documented
    // exception: with the default tolerance (2% of the perimeter, 6.14 units) no single
    // feature there can do: the polygon (100,0)-(100,30)-(70,60)-(0,60) through the two joins
    // still misses the arc by 30 (1 - cos 45°) = 8.8 units, and one point on the arc leaves
    // the chord to (100,0) or to (0,60) at least 8.6 units from the arc. Douglas-Peucker adds
    // exactly two, both on the arc.
    let virt: Vec<Point> = f
        .iter()
        .filter(|x| x.kind == FeatureKind::Virtual)
        .map(|x| s.input_point(x.index))
        .collect();
    assert_eq!(virt.len(), 2, "{f:?}");
    for p in &virt {
        let r = (*p - Point::new(70.0, 30.0)).hypot();
        assert!(
            (r - 30.0).abs() < 0.01 && p.x >= 70.0 && p.y >= 30.0,
            "{p:?} is not on the arc"
        );
    }
    // And a looser tolerance gives at most one there (the 3 corners plus one).
    let loose = Ipan {
        virtual_tolerance: 0.05,
        ..Ipan::default()
    };
    let f2 = loose.detect(&s).unwrap();
    assert_eq!(
        f2.iter().filter(|x| x.kind == FeatureKind::Corner).count(),
        3
    );
    assert!(f2.len() <= 4, "{f2:?}");
}

#[test]
fn circle_gets_evenly_spread_virtual_features() {
    for (r, samples) in [(50.0, 512), (1.0, 256), (1000.0, 2048)] {
        let (s, f) = detect(&fixtures::circle(r), samples);
        let k = f.len();
        assert!(k >= 4, "{f:?}");
        assert!(f.iter().all(|x| x.kind == FeatureKind::Virtual));
        let fr: Vec<f64> = fractions(&s, &f).iter().map(|x| x.0).collect();
        let ideal = 1.0 / k as f64;
        for i in 0..k {
            let gap = (fr[(i + 1) % k] - fr[i]).rem_euclid(1.0);
            assert!(
                (gap - ideal).abs() <= 0.1 * ideal,
                "gap {gap} vs {ideal}: {fr:?}"
            );
        }
        // The polygon through them approximates the circle within the tolerance:
        // r (1 - cos(π / k)) <= 0.02 * 2πr.
        let dev = (1.0 - (std::f64::consts::PI / k as f64).cos()) / std::f64::consts::TAU;
        assert!(dev <= 0.02, "{k} features deviate {dev}");
    }
}

#[test]
fn ellipse_gets_its_axis_ends() {
    let e = kurbo::Ellipse::new((0.0, 0.0), (80.0, 30.0), 0.3);
    let mut path = kurbo::Shape::to_path(&e, 1e-9);
    path.close_path();
    let (s, f) = detect(&path, 512);
    assert!(f.len() >= 4);
    // The two ends of the major axis are features (tight enough to be IPAN corners: radius of
    // curvature b²/a = 11.25, 3.2% of the perimeter).
    let axis = kurbo::Vec2::new(0.3f64.cos(), 0.3f64.sin());
    let ends = f
        .iter()
        .filter(|x| {
            let p = s.input_point(x.index).to_vec2();
            p.dot(axis).abs() > 79.9
        })
        .count();
    assert_eq!(ends, 2, "{f:?}");
}

#[test]
fn open_polyline_gives_ends_and_sharp_turns() {
    // A right angle at (100, 0), a 120° turn at (100, 80), then a gentle 10° bend that must
    // stay unmarked (and within the virtual tolerance of the chord).
    let dir = |deg: f64| kurbo::Vec2::new(deg.to_radians().cos(), deg.to_radians().sin());
    let bend = Point::new(100.0, 80.0) + 60.0 * dir(210.0);
    let last = bend + 50.0 * dir(220.0);
    let pts = [
        Point::new(0.0, 0.0),
        Point::new(100.0, 0.0),
        Point::new(100.0, 80.0),
        bend,
        last,
    ];
    let c = Contour::polyline(&pts).unwrap();
    let s = SampledContour::new(&c, &SamplingParams::default()).unwrap();
    let f = Ipan::default().detect(&s).unwrap();
    check_well_formed(&s, &f);
    let got: Vec<(Point, FeatureKind)> =
        f.iter().map(|x| (s.input_point(x.index), x.kind)).collect();
    let want = [
        (pts[0], FeatureKind::Endpoint),
        (pts[1], FeatureKind::Corner),
        (pts[2], FeatureKind::Corner),
        (pts[4], FeatureKind::Endpoint),
    ];
    assert_eq!(got.len(), want.len(), "{got:?}");
    for ((p, k), (q, l)) in got.iter().zip(want) {
        assert!((*p - q).hypot() < 1e-9 && *k == l, "{got:?}");
    }
    // Without smoothing the result is the same (the ends stay put either way).
    let raw = Ipan {
        smoothing: 0.0,
        ..Ipan::default()
    }
    .detect(&s)
    .unwrap();
    assert_eq!(
        raw.iter().map(|x| x.index).collect::<Vec<_>>(),
        f.iter().map(|x| x.index).collect::<Vec<_>>()
    );
}

#[test]
fn open_arc_gets_virtual_features_between_its_ends() {
    // A half circle as an open path: no corner, the ends, and virtual features in between.
    let arc = kurbo::Arc::new((0.0, 0.0), (50.0, 50.0), 0.0, std::f64::consts::PI, 0.0);
    let mut path = BezPath::new();
    path.move_to((50.0, 0.0));
    for el in arc.append_iter(1e-9) {
        path.push(el);
    }
    let (s, f) = detect(&path, 512);
    assert!(f.iter().all(|x| x.kind != FeatureKind::Corner), "{f:?}");
    assert!(f.len() >= 3);
    // The polygon through the features is within the tolerance of every sample.
    let pts = s.points();
    for w in f.windows(2) {
        for k in w[0].index..w[1].index {
            let d = seg_dist(pts[k], pts[w[0].index], pts[w[1].index]);
            assert!(d <= 0.02 + 1e-12, "sample {k} is {d} away");
        }
    }
}

fn seg_dist(p: Point, a: Point, b: Point) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.hypot2()).clamp(0.0, 1.0);
    p.distance(a + t * ab)
}

#[test]
fn polygon_through_features_is_within_tolerance_on_every_fixture() {
    // Douglas-Peucker runs on the raw samples, which are then within the tolerance exactly;
    // with `smoothed_unit` it runs on the smoothed copy (checked here on the raw samples,
    // which the smoothing moves by well under 0.1% of the perimeter on these clean fixtures).
    // At 4096 samples (more than the smoothing grid has points) Douglas-Peucker measures
    // the grid points, each standing for the sample nearest it.
    let sm = Ipan::default().smoothing;
    for (smoothing, smoothed_unit, samples, slack) in [
        (0.0, false, 512, 1e-12),
        (sm, false, 512, 1e-12),
        (sm, true, 512, 1e-3),
        (sm, false, 4096, 1e-12),
        (sm, true, 4096, 1e-3),
    ] {
        let ipan = Ipan {
            smoothing,
            smoothed_unit,
            ..Ipan::default()
        };
        within_tolerance(&ipan, samples, slack);
    }
}

fn within_tolerance(ipan: &Ipan, samples: usize, slack: f64) {
    for (name, path) in shapes() {
        let s = sampled(&path, samples);
        let f = ipan.detect(&s).unwrap();
        check_well_formed(&s, &f);
        let pts = s.points();
        let n = s.len();
        let m = f.len();
        for i in 0..m {
            let (a, b) = (f[i].index, f[(i + 1) % m].index);
            let mut k = (a + 1) % n;
            while k != b {
                let d = seg_dist(pts[k], pts[a], pts[b]);
                assert!(
                    d <= 0.02 + slack,
                    "{name}: sample {k} is {d} from the polygon"
                );
                k = (k + 1) % n;
            }
        }
        assert!(m >= 4, "{name}");
    }
}

#[test]
fn triangle_gets_a_fourth_feature_mid_edge() {
    let pts = [
        Point::new(0.0, 0.0),
        Point::new(100.0, 0.0),
        Point::new(30.0, 60.0),
    ];
    let (s, f) = detect(&poly(&pts), 512);
    assert_eq!(
        f.iter().filter(|x| x.kind == FeatureKind::Corner).count(),
        3
    );
    let v: Vec<&shapemorph_core::Feature> = f
        .iter()
        .filter(|x| x.kind == FeatureKind::Virtual)
        .collect();
    assert_eq!(v.len(), 1, "{f:?}");
    // On the longest edge, (0,0)-(100,0), at its middle (within a sample spacing).
    let p = s.input_point(v[0].index);
    assert!((p - Point::new(50.0, 0.0)).hypot() < 0.5, "{p:?}");
}

/// A square of side 100 whose bottom edge carries, between x = 20 and x = 80, a zig-zag of
/// 45° teeth of amplitude `amp` (a fraction of the perimeter of the resulting shape, which the
/// teeth lengthen: about 340 + 60 √5), kept away from the corners.
fn zigzag_square(amp: f64) -> (BezPath, f64) {
    let per = 340.0 + 60.0 * 5f64.sqrt();
    let a = amp * per;
    let mut pts = vec![Point::new(0.0, 0.0), Point::new(20.0, 0.0)];
    let mut x = 20.0 + a;
    let mut up = true;
    while x < 80.0 - a {
        pts.push(Point::new(x, if up { a } else { -a }));
        up = !up;
        x += a;
    }
    pts.push(Point::new(80.0, 0.0));
    pts.push(Point::new(100.0, 0.0));
    pts.push(Point::new(100.0, 100.0));
    pts.push(Point::new(0.0, 100.0));
    (poly(&pts), a)
}

#[test]
fn zigzag_below_d_min_adds_no_feature() {
    // Sample-scale noise: teeth 0.1 to 0.5 d_min high (0.2% to 1.1% of the perimeter of arc
    // per tooth, 1 to 6 samples). Teeth of 45° close to d_min high have an arc-length period
    // of 4% of the perimeter, five times the smoothing width: they are shape at IPAN's own
    // scale rather than noise, and come out as corners.
    for amp_frac in [0.1, 0.25, 0.5] {
        let amp = amp_frac * 0.01;
        let (path, a) = zigzag_square(amp);
        let (s, f) = detect(&path, 512);
        let got: Vec<Point> = f.iter().map(|x| s.input_point(x.index)).collect();
        let want = [
            Point::new(0.0, 0.0),
            Point::new(100.0, 0.0),
            Point::new(100.0, 100.0),
            Point::new(0.0, 100.0),
        ];
        assert_eq!(got.len(), 4, "amplitude {a}: {got:?} {f:?}");
        for (p, q) in got.iter().zip(want) {
            assert!((*p - q).hypot() < 1e-9, "amplitude {a}: {got:?}");
        }
        assert!(f.iter().all(|x| x.kind == FeatureKind::Corner));
    }
    // The smoothing is what does it: on the raw samples the teeth are corners.
    let (path, _) = zigzag_square(0.005);
    let s = sampled(&path, 512);
    let raw = Ipan {
        smoothing: 0.0,
        ..Ipan::default()
    }
    .detect(&s)
    .unwrap();
    assert!(raw.len() > 4, "{raw:?}");
}

#[test]
fn bad_parameters_name_the_field() {
    let d = Ipan::default();
    assert!(d.validate().is_ok());
    let cases: Vec<(Ipan, &str)> = vec![
        (
            Ipan {
                d_min: 0.0,
                ..d.clone()
            },
            "d_min",
        ),
        (
            Ipan {
                d_min: -0.1,
                ..d.clone()
            },
            "d_min",
        ),
        (
            Ipan {
                d_min: 0.02,
                ..d.clone()
            },
            "d_min",
        ),
        (
            Ipan {
                d_min: 0.03,
                ..d.clone()
            },
            "d_min",
        ),
        (
            Ipan {
                d_min: f64::NAN,
                ..d.clone()
            },
            "d_min",
        ),
        (
            Ipan {
                d_max: 0.6,
                ..d.clone()
            },
            "d_max",
        ),
        (
            Ipan {
                d_max: f64::INFINITY,
                ..d.clone()
            },
            "d_max",
        ),
        (
            Ipan {
                d_max: 0.0,
                ..d.clone()
            },
            "d_max",
        ),
        (
            Ipan {
                alpha_max: 0.0,
                ..d.clone()
            },
            "alpha_max",
        ),
        (
            Ipan {
                alpha_max: 180.0,
                ..d.clone()
            },
            "alpha_max",
        ),
        (
            Ipan {
                alpha_max: f64::NAN,
                ..d.clone()
            },
            "alpha_max",
        ),
        (
            Ipan {
                smoothing: -0.001,
                ..d.clone()
            },
            "smoothing",
        ),
        (
            Ipan {
                smoothing: 0.2,
                ..d.clone()
            },
            "smoothing",
        ),
        (
            Ipan {
                smoothing: f64::NAN,
                ..d.clone()
            },
            "smoothing",
        ),
        (
            Ipan {
                virtual_tolerance: 0.0,
                ..d.clone()
            },
            "virtual_tolerance",
        ),
        (
            Ipan {
                virtual_tolerance: f64::INFINITY,
                ..d.clone()
            },
            "virtual_tolerance",
        ),
        (
            Ipan {
                min_features: 2,
                ..d.clone()
            },
            "min_features",
        ),
    ];
    let s = sampled(&poly(&fixtures::square(1.0)), 64);
    for (bad, field) in cases {
        let e = bad.validate().unwrap_err();
        assert_eq!(e.field, field, "{bad:?}");
        assert!(e.message.contains("must be"), "{}", e.message);
        // detect refuses too, with the same error.
        assert!(matches!(bad.detect(&s), Err(shapemorph_core::Error::Spec(x)) if x.field == field));
    }
    // Edges of the allowed ranges are accepted.
    for ok in [
        Ipan {
            smoothing: 0.0,
            ..d.clone()
        },
        Ipan {
            smoothing: 0.1,
            ..d.clone()
        },
        Ipan {
            d_max: 0.5,
            ..d.clone()
        },
        Ipan {
            min_features: 3,
            ..d.clone()
        },
        Ipan {
            alpha_max: 179.9,
            ..d.clone()
        },
    ] {
        assert!(ok.validate().is_ok(), "{ok:?}");
        assert!(ok.detect(&s).is_ok());
    }
}

#[test]
fn serde_defaults_and_unknown_fields() {
    let d: Ipan = serde_json::from_str("{}").unwrap();
    assert_eq!(d, Ipan::default());
    let p: Ipan = serde_json::from_str(r#"{"d_max": 0.03}"#).unwrap();
    assert_eq!(p.d_max, 0.03);
    assert_eq!(p.d_min, 0.01);
    assert!(serde_json::from_str::<Ipan>(r#"{"dmax": 0.03}"#).is_err());
    // Through the trait object, with its tag.
    let b: Box<dyn FeatureDetector> =
        serde_json::from_str(r#"{"type": "ipan", "alpha_max": 120}"#).unwrap();
    let s = sampled(&poly(&fixtures::square(1.0)), 64);
    assert_eq!(b.detect(&s).unwrap().len(), 4);
}

#[test]
fn extreme_parameters_do_not_panic() {
    let shapes = [
        poly(&fixtures::star(5, 50.0, 20.0)),
        fixtures::circle(10.0),
        fixtures::fish(),
    ];
    let params = [
        Ipan {
            d_min: 1e-6,
            d_max: 0.5,
            alpha_max: 179.0,
            smoothing: 0.1,
            virtual_tolerance: 1e-6,
            min_features: 1000,
            smoothed_unit: true,
            noise_threshold: 0.0,
            noise_smoothing: 100.0,
            persistence: 100.0,
        },
        Ipan {
            d_min: 0.49,
            d_max: 0.5,
            alpha_max: 1.0,
            smoothing: 0.0,
            virtual_tolerance: 1.0,
            min_features: 3,
            smoothed_unit: true,
            noise_threshold: 1.0,
            noise_smoothing: 0.0,
            persistence: 0.0,
        },
    ];
    for path in &shapes {
        for p in &params {
            let s = sampled(path, 64);
            let f = p.detect(&s).unwrap();
            check_well_formed(&s, &f);
            assert!(f.len() >= p.min_features.min(s.len()));
        }
    }
    // A polyline of two points: just its ends.
    let s = SampledContour::new(
        &Contour::polyline(&[Point::ZERO, Point::new(1.0, 0.0)]).unwrap(),
        &SamplingParams { samples: 8 },
    )
    .unwrap();
    let f = Ipan::default().detect(&s).unwrap();
    assert_eq!(
        f.iter().map(|x| x.index).collect::<Vec<_>>(),
        vec![0, s.len() - 1]
    );
}

//! The default pipeline's feature matching end to end (IPAN features, covariance costs, the
//! skip DP, paper §2 - §3): a shape matched against a transformed copy of itself pairs every
//! feature with its own image, and noise on one part is skipped with `max_skip = 2` but not
//! with `max_skip = 0` (paper §5, Figure 9).
//!
//! Measure: the distance between a pair's target feature point and the true image of its
//! source feature point, as a fraction of the target's perimeter.

use std::f64::consts::TAU;

use shapemorph::kurbo::{Affine, Point, Vec2};
use shapemorph::skip_dp::SkipDp;
use shapemorph::{
    numerics::one_to_one,
    spec::SamplingParams,
    stage::{Analysis, Matching},
    Contour,
};
use shapemorph_fixtures as fixtures;
use shapemorph_fixtures::Lcg;

/// The default pipeline's analysis with `samples` uniform samples.
fn analyze(c: &Contour, samples: usize) -> Analysis {
    let mut p = shapemorph::default_pipeline();
    // Rotated copies: the paper's invariance (`keep` prefers the upright alignment).
    p.pose = shapemorph::Pose::Free;
    p.sampling = SamplingParams { samples };
    p.analyze(c).unwrap()
}

/// How a shape maps onto itself: rotations of order `order` about `centre` (`0`: every
/// rotation, a circle).
#[derive(Clone, Copy, Debug)]
struct Symmetry {
    centre: Point,
    order: usize,
}

const NONE: Symmetry = Symmetry {
    centre: Point::ORIGIN,
    order: 1,
};

/// A source shape and its transformed copy; `map` takes a source input point to its image.
struct Case {
    name: String,
    source: Contour,
    target: Contour,
    map: Affine,
    symmetry: Symmetry,
}

fn self_match_cases() -> Vec<Case> {
    let mut rng = Lcg(0x5e1f);
    let sym = |x: f64, y: f64, order: usize| Symmetry {
        centre: Point::new(x, y),
        order,
    };
    let mut polygons: Vec<(String, Vec<Point>, Symmetry)> = vec![
        ("square".into(), fixtures::square(100.0), sym(50.0, 50.0, 4)),
        (
            "star".into(),
            fixtures::star(5, 50.0, 20.0),
            sym(0.0, 0.0, 5),
        ),
        ("l_shape".into(), fixtures::l_shape(), NONE),
        ("cross".into(), fixtures::cross(), sym(50.0, 50.0, 4)),
        ("animal".into(), fixtures::animal(), NONE),
    ];
    for k in 0..10 {
        let n = rng.below(5, 14);
        polygons.push((
            format!("random{k}"),
            fixtures::random_polygon(&mut rng, n, 50.0),
            NONE,
        ));
    }
    let mut cases = Vec::new();
    for (name, pts, symmetry) in polygons {
        let map = fixtures::random_similarity(&mut rng);
        let k = rng.below(1, pts.len());
        // Another start vertex and extra vertices on every other edge.
        let moved = fixtures::subdivide_edges(&fixtures::rotate_start(&pts, k), 2, 2);
        let target: Vec<Point> = moved.iter().map(|p| map * *p).collect();
        cases.push(Case {
            name,
            source: Contour::polygon(&pts).unwrap(),
            target: Contour::polygon(&target).unwrap(),
            map,
            symmetry,
        });
    }
    let curves = [
        ("bean", NONE),
        ("circle", sym(0.0, 0.0, 0)),
        ("fish", NONE),
        ("leaf", sym(50.0, 50.0, 2)),
        ("rounded_rect", NONE),
    ];
    for (name, symmetry) in curves {
        let path = fixtures::all()
            .into_iter()
            .find(|(n, _)| *n == name)
            .unwrap()
            .1;
        let map = fixtures::random_similarity(&mut rng);
        let segs = path.segments().count();
        let moved = fixtures::rotate_path_start(&path, rng.below(1, segs));
        cases.push(Case {
            name: name.into(),
            source: Contour::from_bezpath(&path).unwrap(),
            target: Contour::from_bezpath(&(map * moved)).unwrap(),
            map,
            symmetry,
        });
    }
    cases
}

/// Each pair's distance from its target point to the image of its source point under `map`,
/// as a fraction of `perimeter`.
fn pair_errors(a: &Analysis, b: &Analysis, m: &Matching, map: Affine, perimeter: f64) -> Vec<f64> {
    m.pairs
        .iter()
        .map(|p| {
            let s = map * a.feature_point(p.source).point;
            let t = b.feature_point(p.target).point;
            (s - t).hypot() / perimeter
        })
        .collect()
}

fn rotation_about(c: Point, angle: f64) -> Affine {
    Affine::translate(c.to_vec2()) * Affine::rotate(angle) * Affine::translate(-c.to_vec2())
}

/// The worst pair error under the best symmetry of the source (the image of a symmetric
/// shape is only defined up to its symmetries).
fn worst_error(case: &Case, a: &Analysis, b: &Analysis, m: &Matching) -> f64 {
    let per = case.target.perimeter();
    let c = case.symmetry.centre;
    let angles: Vec<f64> = match case.symmetry.order {
        0 => {
            // Every rotation: the one the first pair implies.
            let p = m.pairs[0];
            let s = a.feature_point(p.source).point - c;
            let t = case.map.inverse() * b.feature_point(p.target).point - c;
            vec![t.atan2() - s.atan2()]
        }
        k => (0..k).map(|r| TAU * r as f64 / k as f64).collect(),
    };
    angles
        .iter()
        .map(|&g| {
            let errs = pair_errors(a, b, m, case.map * rotation_about(c, g), per);
            errs.into_iter().fold(0.0, f64::max)
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn self_match_pairs_every_feature_with_its_image() {
    let mut pipeline = shapemorph::default_pipeline();
    // Rotated copies: the paper's invariance (`keep` prefers the upright alignment).
    pipeline.pose = shapemorph::Pose::Free;
    let cases = self_match_cases();
    assert!(cases.len() >= 20);
    for case in &cases {
        // Other sampling density on the target.
        let a = analyze(&case.source, 512);
        let b = analyze(&case.target, 777);
        let m = pipeline.match_analyses(&a, &b).unwrap();
        let worst = worst_error(case, &a, &b, &m);
        let what = format!(
            "{}: {} / {} features, {} pairs, discarded {:?} / {:?}, cost {:.2e}, worst {:.4}",
            case.name,
            a.features.len(),
            b.features.len(),
            m.pairs.len(),
            m.discarded_source,
            m.discarded_target,
            m.cost,
            worst
        );
        println!("{what}");
        // Every feature paired once, with its own image.
        assert_eq!(a.features.len(), b.features.len(), "{what}");
        assert!(
            m.discarded_source.is_empty() && m.discarded_target.is_empty(),
            "{what}"
        );
        assert_eq!(one_to_one(&m.pairs).len(), a.features.len(), "{what}");
        assert!(worst <= 0.01, "{what}");
        // Near-zero cost: a few thousandths per feature at most (the descriptor's SimCost
        // runs from 0 to 2 times the feature size).
        assert!(m.cost <= 4e-3 * a.features.len() as f64, "{what}");
    }
}

/// `pts` with edges `edges` (from vertex `i` to `i + 1`) replaced by zigzags of `teeth` teeth
/// sticking out by `amplitude` (input units) to the left of the edge direction.
fn with_noise(pts: &[Point], edges: &[usize], teeth: usize, amplitude: f64) -> Vec<Point> {
    let n = pts.len();
    let mut out = Vec::new();
    for i in 0..n {
        let a = pts[i];
        let b = pts[(i + 1) % n];
        out.push(a);
        if edges.contains(&i) {
            let d = b - a;
            let normal = Vec2::new(-d.y, d.x) / d.hypot();
            for k in 0..teeth {
                let f = (k as f64 + 0.5) / teeth as f64;
                out.push(a + d * (f - 0.25 / teeth as f64));
                out.push(a + d * f + normal * amplitude);
                out.push(a + d * (f + 0.25 / teeth as f64));
            }
        }
    }
    out
}

/// The animal's four legs: the two edges that get noise and the four corner vertices.
const LEGS: [([usize; 2], [usize; 4]); 4] = [
    ([8, 10], [8, 9, 10, 11]),
    ([12, 14], [12, 13, 14, 15]),
    ([16, 18], [16, 17, 18, 19]),
    ([20, 22], [20, 21, 22, 23]),
];

/// The animal against a similar copy with noise on one leg, matched with `max_skip`: the
/// errors of the pairs whose source feature is a corner of that leg.
fn leg_errors(leg: usize, teeth: usize, amplitude: f64, max_skip: usize) -> Vec<f64> {
    let src = fixtures::animal();
    let source = Contour::polygon(&src).unwrap();
    let (edges, corners) = LEGS[leg];
    let map = Affine::translate((30.0, -10.0)) * Affine::rotate(0.7) * Affine::scale(1.7);
    let noisy = with_noise(&src, &edges, teeth, amplitude * source.perimeter());
    let target = Contour::polygon(&noisy.iter().map(|p| map * *p).collect::<Vec<_>>()).unwrap();
    let mut p = shapemorph::default_pipeline();
    // Rotated copies: the paper's invariance (`keep` prefers the upright alignment).
    p.pose = shapemorph::Pose::Free;
    p.matcher = std::sync::Arc::new(SkipDp {
        max_skip,
        lambda: 1.0,
    });
    let a = p.analyze(&source).unwrap();
    let b = p.analyze(&target).unwrap();
    let m = p.match_analyses(&a, &b).unwrap();
    // The true image is the clean shape's: noise leaves the leg's corners where they were.
    let per = source.perimeter() * 1.7;
    let on_leg = |k: usize| {
        let q = a.feature_point(k).point;
        corners.iter().any(|&v| (src[v] - q).hypot() < 1e-9)
    };
    assert!(
        (0..a.features.len()).any(on_leg),
        "the leg has feature points"
    );
    let errs = pair_errors(&a, &b, &m, map, per);
    m.pairs
        .iter()
        .zip(errs)
        .filter(|(p, _)| on_leg(p.source))
        .map(|(_, e)| e)
        .collect()
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Paper Figure 9 in miniature: teeth sticking out of both sides of the front leg (leg 3),
/// as a noisy bump on one part. The measure: the distance from each pair's target point to
/// the true image of its source point, over the perimeter, for the pairs whose source feature
/// is a corner of that leg. With skips (C = 2) every such pair is within 2.5% of the
/// perimeter; without (C = 0) the teeth must be paired and the leg's mean error is at least
/// 1.5 times larger. Four bumps: 3 teeth of 1%, 4 of 1.2%, 5 of 1% and 5 of 1.5% of the
/// perimeter. (Teeth of 2% are as large as the detector's `d_max`: they are parts, not
/// noise, and with them even the skips leave one leg pair 3% off.)
/// (The other three legs are also tried, on average, below: the animal's four legs look
/// alike, so a noisy leg can be taken for its neighbour with or without skips.)
#[test]
fn noise_on_one_part_is_skipped() {
    for (teeth, amplitude) in [(3, 0.01), (4, 0.012), (5, 0.01), (5, 0.015)] {
        let with_skips = leg_errors(3, teeth, amplitude, 2);
        let without = leg_errors(3, teeth, amplitude, 0);
        println!("{teeth} teeth of {amplitude}: C = 2 {with_skips:?}, C = 0 {without:?}");
        assert!(!with_skips.is_empty() && !without.is_empty());
        assert!(with_skips.iter().all(|&e| e <= 0.025), "{with_skips:?}");
        assert!(
            mean(&without) > 1.5 * mean(&with_skips),
            "{teeth} teeth of {amplitude}: C = 0 {without:?} vs C = 2 {with_skips:?}"
        );
    }
}

/// Over every leg and three noise levels, skips give the noisy leg's pairs a smaller mean
/// error. Not every variant improves: the
/// four legs look alike and a noisy leg is sometimes matched to its neighbour.
#[test]
fn skips_help_on_average_over_noisy_legs() {
    let (mut with_skips, mut without) = (Vec::new(), Vec::new());
    for leg in 0..LEGS.len() {
        for (teeth, amplitude) in [(3, 0.015), (4, 0.012), (3, 0.01)] {
            with_skips.extend(leg_errors(leg, teeth, amplitude, 2));
            without.extend(leg_errors(leg, teeth, amplitude, 0));
        }
    }
    let (w, wo) = (mean(&with_skips), mean(&without));
    println!("mean leg pair error: C = 2 {w:.4}, C = 0 {wo:.4}");
    assert!(w < wo, "C = 2 {w} vs C = 0 {wo}");
}

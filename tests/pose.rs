//! The pose: `keep` (the default) keeps shapes drawn in one frame upright, in place and at
//! their size; `free` is the paper's invariance to rotation, scale and position.

use shapemorph::kurbo::{Affine, Circle, Point, Shape as _};
use shapemorph::{
    numerics::{pose, Similarity},
    Contour, Pipeline, Pose, Shape,
};
use shapemorph_fixtures as fixtures;

fn with_pose(pose: Pose) -> Pipeline {
    Pipeline {
        pose,
        ..shapemorph::default_pipeline()
    }
}

fn turn_degrees(m: &shapemorph::Morph) -> f64 {
    let f = Similarity::fit(&m.frame(0.0), &m.frame(1.0)).expect("a fit");
    f.rotation.to_degrees()
}

fn area(p: &[Point]) -> f64 {
    let n = p.len();
    0.5 * (0..n)
        .map(|k| p[k].to_vec2().cross(p[(k + 1) % n].to_vec2()))
        .sum::<f64>()
}

/// An L into a T of the same height: the paper's matching turns the L over to fit its
/// corners onto the T's; drawn in one frame, the letters stay upright.
#[test]
fn keep_does_not_turn_an_l_into_a_t() {
    let l = Contour::polygon(&fixtures::l_shape()).unwrap();
    let t = Contour::polygon(&[
        Point::new(0.0, 0.0),
        Point::new(3.0, 0.0),
        Point::new(3.0, 1.0),
        Point::new(2.0, 1.0),
        Point::new(2.0, 4.0),
        Point::new(1.0, 4.0),
        Point::new(1.0, 1.0),
        Point::new(0.0, 1.0),
    ])
    .unwrap();
    let keep = with_pose(Pose::Keep).morph(&l, &t).unwrap();
    assert!(turn_degrees(&keep).abs() <= 15.0, "{}", turn_degrees(&keep));
    // Every inner frame has the blend of the two areas (it would swell otherwise).
    let (a0, a1) = (area(&keep.frame(0.0)).abs(), area(&keep.frame(1.0)).abs());
    for k in 1..10 {
        let t = f64::from(k) / 10.0;
        let a = area(&keep.frame(t)).abs();
        assert!((a / (a0 + t * (a1 - a0)) - 1.0).abs() < 1e-9, "t = {t}");
    }
    assert!(keep.blends_area());
    let free = with_pose(Pose::Free).morph(&l, &t).unwrap();
    assert!(!free.blends_area());
}

/// A copy turned by 20 degrees, scaled and moved still matches its true image under
/// `keep`: the features fit far better under the turn than upright.
#[test]
fn keep_still_matches_a_turned_copy() {
    let src = fixtures::animal();
    let sim =
        Affine::translate((40.0, -12.0)) * Affine::rotate(20f64.to_radians()) * Affine::scale(1.7);
    let tgt: Vec<Point> = fixtures::rotate_start(&src, 5)
        .iter()
        .map(|p| sim * *p)
        .collect();
    let (a, b) = (
        Contour::polygon(&src).unwrap(),
        Contour::polygon(&tgt).unwrap(),
    );
    let p = with_pose(Pose::Keep);
    let (aa, bb) = (p.analyze(&a).unwrap(), p.analyze(&b).unwrap());
    let m = p.match_analyses(&aa, &bb).unwrap();
    let per = b.perimeter();
    for pair in shapemorph::numerics::one_to_one(&m.pairs) {
        let truth = sim * aa.feature_point(pair.source).point;
        let got = bb.feature_point(pair.target).point;
        assert!(truth.distance(got) / per < 0.025, "{pair:?}");
    }
    // The implied similarity is the true one.
    let f = pose::implied_similarity(&aa, &bb, &m, &p.correspondence).unwrap();
    assert!((f.rotation.to_degrees() - 20.0).abs() < 1.0, "{f:?}");
    assert!((f.scale - 1.7).abs() < 0.05, "{f:?}");
}

/// A part that is the very same contour at both ends (the dot of an i and of a j) does not
/// move in any frame under `keep`, whatever the main outline does.
#[test]
fn a_part_the_same_at_both_ends_stays_where_it_is() {
    let dot = Circle::new((50.0, 125.0), 8.0).to_path(1e-3);
    let mut a = fixtures::polygon_to_path(&fixtures::l_shape());
    a.extend(dot.iter());
    let mut b = fixtures::polygon_to_path(&fixtures::cross());
    b.apply_affine(Affine::translate((-5.0, 2.0)));
    b.extend(dot.iter());
    let (a, b) = (
        Shape::from_bezpath(&a).unwrap(),
        Shape::from_bezpath(&b).unwrap(),
    );
    let m = with_pose(Pose::Keep).morph_shapes(&a, &b).unwrap();
    let k = (0..m.contour_count())
        .find(|&k| m.pairs()[k].source == Some(1))
        .unwrap();
    assert_eq!(m.pairs()[k].target, Some(1));
    let rest = m.frame(0.0)[k].clone();
    for t in [0.25, 0.5, 0.75, 1.0] {
        let f = m.frame(t);
        for (p, q) in f[k].iter().zip(&rest) {
            assert!((*p - *q).hypot() < 1e-9, "t = {t}: {p:?} vs {q:?}");
        }
    }
}

#[test]
fn pose_reads_from_a_spec_and_bad_values_name_the_field() {
    let p = Pipeline::from_toml("pose = \"free\"\n").unwrap();
    assert_eq!(p.pose, Pose::Free);
    assert_eq!(Pipeline::from_toml("").unwrap().pose, Pose::Keep);
    let back = Pipeline::from_toml(&p.to_toml().unwrap()).unwrap();
    assert_eq!(back.pose, Pose::Free);
    let e = Pipeline::from_toml("pose = \"upright\"\n").unwrap_err();
    assert_eq!(e.field, "pose", "{e}");
    assert!(e.to_string().contains("`keep`, `free`"), "{e}");
    let e = Pipeline::from_json(r#"{"pose": 3}"#).unwrap_err();
    assert_eq!(e.field, "pose", "{e}");
    // The minimal spec writes the pose before the tables, and reads back as written.
    let mut q = Pipeline::from_toml("[sampling]\nsamples = 300\n").unwrap();
    q.pose = Pose::Free;
    let text = q.to_minimal_toml().unwrap();
    assert_eq!(text, "pose = \"free\"\n\n[sampling]\nsamples = 300\n");
    assert_eq!(Pipeline::from_toml(&text).unwrap(), q);
    assert_ne!(q, shapemorph::default_pipeline());
}

/// The bounding-box diagonal of a polygon.
fn diagonal(p: &[Point]) -> f64 {
    let (mut lo, mut hi) = (p[0], p[0]);
    for q in p {
        lo = Point::new(lo.x.min(q.x), lo.y.min(q.y));
        hi = Point::new(hi.x.max(q.x), hi.y.max(q.y));
    }
    lo.distance(hi)
}

/// A hook bent up into the same hook bent down: the intrinsic in-between blends the turn
/// at the bend from +90 to -90 degrees, so half way it is a straight bar 1.2 times as long
/// as either end is across. `keep` holds every inner frame within `REACH` of the larger
/// end; `free` (the paper's interpolation) lets it reach.
#[test]
fn keep_limits_the_reach_of_a_hook_that_straightens() {
    let hook = |up: f64| -> Contour {
        let mut p: Vec<Point> = (0..=40).map(|k| Point::new(k as f64 * 0.5, 0.0)).collect();
        p.extend((1..=12).map(|k| Point::new(20.0, up * k as f64 * 0.5)));
        Contour::polyline(&p).unwrap()
    };
    let (a, b) = (hook(1.0), hook(-1.0));
    let reach = |m: &shapemorph::Morph| {
        let ends = diagonal(&m.frame(0.0)).max(diagonal(&m.frame(1.0)));
        (1..32)
            .map(|k| diagonal(&m.frame(k as f64 / 32.0)) / ends)
            .fold(0.0, f64::max)
    };
    let free = with_pose(Pose::Free).morph(&a, &b).unwrap();
    let keep = with_pose(Pose::Keep).morph(&a, &b).unwrap();
    assert!(reach(&free) > 1.15, "{}", reach(&free));
    assert!(!free.limits_reach());
    assert!(keep.limits_reach());
    assert!(
        reach(&keep) <= shapemorph::numerics::morph::REACH + 1e-3,
        "{}",
        reach(&keep)
    );
    // The ends are the inputs' own.
    assert_eq!(keep.frame(0.0), free.frame(0.0));
    // The blend comes and goes smoothly: no vertex moves much farther from one frame to
    // the next (t by 1/128) than in the interpolator's own frames.
    let step = |m: &shapemorph::Morph| {
        (1..=128)
            .map(|k| {
                let (p, q) = (m.frame((k - 1) as f64 / 128.0), m.frame(k as f64 / 128.0));
                p.iter()
                    .zip(&q)
                    .map(|(a, b)| a.distance(*b))
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max)
    };
    assert!(
        step(&keep) <= 1.5 * step(&free),
        "{} {}",
        step(&keep),
        step(&free)
    );
}

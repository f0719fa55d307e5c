//! Shapes of several contours: the shape model, the contour assignment (closed forms and
//! invariances), unequal counts, and the placement of parts in rotation morphs.

use std::f64::consts::PI;

use shapemorph::kurbo::{Affine, BezPath, Point, Shape as _};
use shapemorph::{Contour, Error, FillRule, Pipeline, Shape, ShapeMorph};
use shapemorph_fixtures::{self as fixtures, Lcg};

fn shape_of(polys: &[Vec<Point>]) -> Shape {
    Shape::from_contours(polys.iter().map(|p| Contour::polygon(p).unwrap()).collect()).unwrap()
}

/// The shape moved by `m`, contours in the order `perm` (new contour `k` is old `perm[k]`),
/// each polygon's start moved by `k + 1` vertices and every other edge split in three.
fn copy(polys: &[Vec<Point>], m: Affine, perm: &[usize]) -> Vec<Vec<Point>> {
    perm.iter()
        .enumerate()
        .map(|(k, &i)| {
            let p: Vec<Point> = polys[i].iter().map(|q| m * *q).collect();
            let p = fixtures::rotate_start(&p, k + 1);
            fixtures::subdivide_edges(&p, 2, 2)
        })
        .collect()
}

fn permutations(n: usize) -> Vec<Vec<usize>> {
    if n == 1 {
        return vec![vec![0]];
    }
    let mut out = Vec::new();
    for p in permutations(n - 1) {
        for k in 0..n {
            let mut q = p.clone();
            q.insert(k, n - 1);
            out.push(q);
        }
    }
    out
}

fn area(poly: &[Point]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|k| {
            let (a, b) = (poly[k], poly[(k + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum::<f64>()
        / 2.0
}

fn winding(poly: &[Point], p: Point) -> i32 {
    let n = poly.len();
    let mut w = 0;
    for k in 0..n {
        let (a, b) = (poly[k], poly[(k + 1) % n]);
        let cross = (b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y);
        if a.y <= p.y {
            if b.y > p.y && cross > 0.0 {
                w += 1;
            }
        } else if b.y <= p.y && cross < 0.0 {
            w -= 1;
        }
    }
    w
}

#[test]
fn nesting_and_holes_from_the_geometry() {
    let s = shape_of(&fixtures::letter_b());
    assert_eq!(s.len(), 3);
    assert_eq!(s.parent(0), None);
    assert_eq!(s.parent(1), Some(0));
    assert_eq!(s.parent(2), Some(0));
    assert!(!s.is_hole(0) && s.is_hole(1) && s.is_hole(2));
    assert_eq!(s.children(0), vec![1, 2]);
    // Holes given the same direction as the outline are no holes under nonzero, holes under
    // evenodd.
    let same: Vec<Vec<Point>> = fixtures::letter_b()
        .into_iter()
        .map(|mut p| {
            if area(&p) < 0.0 {
                p[1..].reverse();
            }
            p
        })
        .collect();
    let contours: Vec<Contour> = same.iter().map(|p| Contour::polygon(p).unwrap()).collect();
    let nz = Shape::from_contours(contours.clone()).unwrap();
    assert!(!nz.is_hole(1));
    let eo = Shape::from_contours_with_rule(contours, FillRule::EvenOdd).unwrap();
    assert!(eo.is_hole(1) && eo.is_hole(2));
    assert!((eo.area() - s.area()).abs() < 1e-9);
}

#[test]
fn ring_area_is_the_annulus() {
    let ring = Shape::from_bezpath(&fixtures::ring()).unwrap();
    assert!(ring.is_hole(1));
    let exact = PI * (50.0f64.powi(2) - 25.0f64.powi(2));
    assert!(
        (ring.area() - exact).abs() < 1e-3 * exact,
        "{}",
        ring.area()
    );
}

#[test]
fn bad_paths_name_the_subpath() {
    let mut p = fixtures::ring();
    p.move_to((0.0, 0.0));
    p.line_to((0.0, 0.0));
    p.close_path();
    let e = Shape::from_bezpath(&p).unwrap_err();
    assert!(
        matches!(e, shapemorph::ShapeError::Contour { index: 2, .. }),
        "{e}"
    );
    assert_eq!(
        Shape::from_bezpath(&BezPath::new()).unwrap_err(),
        shapemorph::ShapeError::Empty
    );
    let mut q = BezPath::new();
    q.move_to((0.0, 0.0));
    q.line_to((f64::NAN, 1.0));
    let e = Shape::from_bezpath(&q).unwrap_err().to_string();
    assert!(e.contains("non-finite x"), "{e}");
}

#[test]
fn one_contour_shapes_morph_exactly_as_contours() {
    let pipe = shapemorph::default_pipeline();
    let a = Contour::from_bezpath(&fixtures::fish()).unwrap();
    let b = Contour::polygon(&fixtures::star(5, 50.0, 20.0)).unwrap();
    let m = pipe.morph(&a, &b).unwrap();
    let s = pipe
        .morph_shapes(&Shape::from(a.clone()), &Shape::from(b.clone()))
        .unwrap();
    for t in [0.0, 0.25, 0.5, 0.9, 1.0] {
        assert_eq!(s.frame(t), vec![m.frame(t)]);
    }
    assert_eq!(s.morph(0).unwrap().pairs(), m.pairs());
}

/// Every permutation of the contours of a small shape, rotated, scaled, moved, re-started and
/// resampled, pairs every contour with its true image.
#[test]
fn assignment_is_invariant_to_order_rotation_and_sampling() {
    let mut pipe = shapemorph::default_pipeline();
    // Rotated copies: the paper's invariance (`keep` prefers the upright alignment).
    pipe.pose = shapemorph::Pose::Free;
    let mut rng = Lcg(7);
    for (name, polys) in [
        ("eight", fixtures::figure_eight()),
        ("face", fixtures::face()),
        ("b", fixtures::letter_b()),
    ] {
        let a = pipe.analyze_shape(&shape_of(&polys)).unwrap();
        for perm in permutations(polys.len()) {
            let m = fixtures::random_similarity(&mut rng);
            let b = pipe
                .analyze_shape(&shape_of(&copy(&polys, m, &perm)))
                .unwrap();
            let asg = pipe.assign(&a, &b).unwrap();
            for (i, _) in polys.iter().enumerate() {
                let want = perm.iter().position(|&p| p == i);
                assert_eq!(asg.target_of(i), want, "{name} {perm:?} {:?}", asg.pairs);
            }
            // The transform is the one applied.
            let q = Point::new(3.0, 4.0);
            let d = (asg.transform.to_affine() * q - m * q).hypot();
            assert!(d < 0.02 * m.determinant().sqrt() * 100.0, "{name} {d}");
        }
    }
}

fn hole_inside_and_area(morph: &ShapeMorph, frames: usize, outer: usize, holes: &[usize]) {
    let a0: f64 = {
        let f = morph.frame(0.0);
        area(&f[outer]).abs() - holes.iter().map(|&h| area(&f[h]).abs()).sum::<f64>()
    };
    for k in 0..=frames {
        let t = k as f64 / frames as f64;
        let f = morph.frame(t);
        for &h in holes {
            for p in &f[h] {
                assert!(
                    winding(&f[outer], *p) != 0,
                    "t = {t}: a vertex of hole {h} is outside"
                );
            }
        }
        let a = area(&f[outer]).abs() - holes.iter().map(|&h| area(&f[h]).abs()).sum::<f64>();
        assert!(
            (a / a0 - 1.0).abs() < 0.02,
            "t = {t}: area {a} against {a0}"
        );
    }
}

/// Rotating an "8" by 180 degrees keeps its holes inside in every frame, with the area held.
#[test]
fn rotation_morphs_keep_holes_inside() {
    let pipe = shapemorph::default_pipeline();
    for (polys, angle) in [
        (fixtures::figure_eight(), PI),
        (fixtures::figure_eight(), PI / 2.0),
        (fixtures::face(), 0.75 * PI),
        (fixtures::letter_b(), PI),
    ] {
        let a = shape_of(&polys);
        let m = Affine::rotate(angle);
        let b = shape_of(&copy(&polys, m, &(0..polys.len()).collect::<Vec<_>>()));
        let morph = pipe.morph_shapes(&a, &b).unwrap();
        assert!(morph.pairs().iter().all(|p| p.is_paired()));
        let holes: Vec<usize> = (1..polys.len()).collect();
        hole_inside_and_area(&morph, 20, 0, &holes);
    }
}

/// Without placement each hole moves on its own straight line: through the middle of a
/// rotating "8".
#[test]
fn independent_placement_cuts_across() {
    let mut pipe = shapemorph::default_pipeline();
    // Rotated copies: the paper's invariance (`keep` prefers the upright alignment).
    pipe.pose = shapemorph::Pose::Free;
    pipe.contours.placement = shapemorph::Placement::Independent;
    let polys = fixtures::figure_eight();
    let a = shape_of(&polys);
    let b = shape_of(&copy(&polys, Affine::rotate(PI), &[0, 1, 2]));
    let morph = pipe.morph_shapes(&a, &b).unwrap();
    let f = morph.frame(0.5);
    let c1 = shapemorph::kurbo::Point::new(
        f[1].iter().map(|p| p.x).sum::<f64>() / f[1].len() as f64,
        f[1].iter().map(|p| p.y).sum::<f64>() / f[1].len() as f64,
    );
    assert!(c1.to_vec2().hypot() < 5.0, "{c1:?}");
}

#[test]
fn unequal_counts_grow_and_shrink() {
    let pipe = shapemorph::default_pipeline();
    let b = shape_of(&fixtures::letter_b());
    let p = shape_of(&fixtures::letter_p());
    for (src, tgt) in [(&b, &p), (&p, &b)] {
        let morph = pipe.morph_shapes(src, tgt).unwrap();
        assert_eq!(morph.contour_count(), 3);
        let first = morph.frame(0.0);
        let last = morph.frame(1.0);
        let counts = morph.vertex_counts();
        for t in [0.0, 0.3, 0.7, 1.0] {
            let f = morph.frame(t);
            assert!(f.iter().flatten().all(|q| q.is_finite()));
            let got: Vec<usize> = f.iter().map(Vec::len).collect();
            assert_eq!(got, counts);
        }
        // The first frame is the source's contours, the last the target's; the unpaired one
        // is a single point at its vanished end.
        for (k, pair) in morph.pairs().iter().enumerate() {
            match (pair.source, pair.target) {
                (Some(i), Some(j)) => {
                    let sa = area(&first[k]);
                    let ta = area(&last[k]);
                    assert!((sa - src.contour(i).signed_area()).abs() < 1e-6);
                    assert!((ta.abs() - tgt.contour(j).signed_area().abs()).abs() < 1e-6);
                }
                (Some(i), None) => {
                    assert!((area(&first[k]) - src.contour(i).signed_area()).abs() < 1e-6);
                    assert!(last[k].iter().all(|q| *q == last[k][0]));
                    // It closes inside the target's outline.
                    assert!(winding(&last[0], last[k][0]) != 0);
                }
                (None, Some(j)) => {
                    assert!(first[k].iter().all(|q| *q == first[k][0]));
                    assert!(
                        (area(&last[k]).abs() - tgt.contour(j).signed_area().abs()).abs() < 1e-6
                    );
                }
                (None, None) => unreachable!(),
            }
        }
        // The B's upper hole pairs with the P's hole; the lower one has no partner.
        let asg = morph.assignment();
        if src.len() == 3 {
            assert_eq!(asg.target_of(1), Some(1));
            assert_eq!(asg.target_of(2), None);
        } else {
            assert_eq!(asg.source_of(1), Some(1));
        }
    }
}

#[test]
fn user_pairs_are_honoured_and_checked() {
    let mut pipe = shapemorph::default_pipeline();
    let b = shape_of(&fixtures::letter_b());
    let p = shape_of(&fixtures::letter_p());
    pipe.contours.pairs = "2=1,1=-".parse().unwrap();
    let morph = pipe.morph_shapes(&b, &p).unwrap();
    assert_eq!(morph.assignment().target_of(2), Some(1));
    assert_eq!(morph.assignment().target_of(1), None);
    assert_eq!(morph.assignment().target_of(0), Some(0));
    pipe.contours.pairs = "3=0".parse().unwrap();
    let e = pipe.morph_shapes(&b, &p).unwrap_err();
    assert!(matches!(e, Error::Spec(_)), "{e}");
    assert!(
        e.to_string().contains("source contour 3 does not exist"),
        "{e}"
    );
    assert!("0=1,1=1".parse::<shapemorph::spec::PairOverride>().is_err());
    assert!("0:1".parse::<shapemorph::spec::PairOverride>().is_err());
    assert!("x=1".parse::<shapemorph::spec::PairOverride>().is_err());
}

#[test]
fn index_assigner_pairs_by_order() {
    let pipe = Pipeline::from_toml("[assigner]\ntype = \"index\"\n").unwrap();
    let polys = fixtures::face();
    let a = pipe.analyze_shape(&shape_of(&polys)).unwrap();
    let b = pipe
        .analyze_shape(&shape_of(&copy(&polys, Affine::IDENTITY, &[0, 3, 1, 2])))
        .unwrap();
    let asg = pipe.assign(&a, &b).unwrap();
    for i in 0..4 {
        assert_eq!(asg.target_of(i), Some(i));
    }
}

#[test]
fn open_and_closed_contours_pair_only_with_their_kind() {
    let pipe = shapemorph::default_pipeline();
    let closed = Contour::polygon(&fixtures::square(10.0)).unwrap();
    let open = Contour::polyline(&[
        Point::new(0.0, 20.0),
        Point::new(10.0, 25.0),
        Point::new(20.0, 20.0),
    ])
    .unwrap();
    let a = Shape::from_contours(vec![closed.clone(), open.clone()]).unwrap();
    let b = Shape::from_contours(vec![open, closed]).unwrap();
    let morph = pipe.morph_shapes(&a, &b).unwrap();
    assert_eq!(morph.assignment().target_of(0), Some(1));
    assert_eq!(morph.assignment().target_of(1), Some(0));
    let f = morph.frame(0.5);
    assert!(f.iter().flatten().all(|q| q.is_finite()));
    // A fixed pair of a closed and an open contour is refused, naming both.
    let mut pipe = shapemorph::default_pipeline();
    pipe.contours.pairs = "0=0".parse().unwrap();
    let e = pipe.morph_shapes(&a, &b).unwrap_err();
    assert!(matches!(e, Error::Incompatible(_)), "{e}");
    assert!(
        e.to_string()
            .contains("the fixed pair 0=0 joins a closed source contour to an open target contour"),
        "{e}"
    );
}

#[test]
fn frames_are_deterministic_and_allocation_free_in_shape() {
    let pipe = shapemorph::default_pipeline();
    let a = shape_of(&fixtures::face());
    let b = shape_of(&fixtures::letter_b());
    let m1 = pipe.morph_shapes(&a, &b).unwrap();
    let m2 = pipe.morph_shapes(&a, &b).unwrap();
    let mut out = Vec::new();
    m1.frame_into(0.4, &mut out);
    let caps: Vec<usize> = out.iter().map(Vec::capacity).collect();
    m1.frame_into(0.6, &mut out);
    assert_eq!(caps, out.iter().map(Vec::capacity).collect::<Vec<_>>());
    assert_eq!(out, m2.frame(0.6));
    // The frame as a path: one closed subpath per contour, through the frame's points.
    let path = m1.frame_path(0.6);
    let moves = path
        .elements()
        .iter()
        .filter(|e| matches!(e, shapemorph::kurbo::PathEl::MoveTo(_)))
        .count();
    assert_eq!(moves, m1.contour_count());
    let n: usize = out.iter().map(Vec::len).sum();
    assert_eq!(path.segments().count(), n);
    assert!(path.bounding_box().area() > 0.0);
}

/// A grid of round parts whose sizes vary independently on the two sides (no largest part is
/// the image of a largest one): every part pairs with the one in its place.
#[test]
fn a_grid_of_parts_pairs_by_place() {
    let mut rng = Lcg(11);
    let grid = |rng: &mut Lcg, jitter: f64, n: usize| -> Vec<Vec<Point>> {
        (0..36)
            .map(|i| {
                let c = Point::new(
                    30.0 * (i % 6) as f64 + rng.range(0.0, jitter),
                    30.0 * (i / 6) as f64 + rng.range(0.0, jitter),
                );
                fixtures::circle_polygon(c, rng.range(8.0, 11.0), n, true)
            })
            .collect()
    };
    let a = shape_of(&grid(&mut rng, 0.0, 24));
    let b = shape_of(&grid(&mut rng, 5.0, 30));
    let pipe = shapemorph::default_pipeline();
    let asg = pipe
        .assign(
            &pipe.analyze_shape(&a).unwrap(),
            &pipe.analyze_shape(&b).unwrap(),
        )
        .unwrap();
    for i in 0..36 {
        assert_eq!(asg.target_of(i), Some(i), "{:?}", asg.pairs);
    }
}

/// Round parts (a circular head, round eyes) have no corners to say how they turn: their
/// feature points must go where the whole shape's similarity takes them (the frame refined
/// on every outline, virtual features placed through it), not wherever each circle's own
/// samples put them.
#[test]
fn round_parts_turn_with_the_whole() {
    let pipe = shapemorph::default_pipeline();
    let mut rng = Lcg(11);
    let polys = fixtures::face();
    let a = pipe.analyze_shape(&shape_of(&polys)).unwrap();
    for perm in [vec![0, 1, 2, 3], vec![2, 0, 3, 1], vec![3, 2, 1, 0]] {
        let m = fixtures::random_similarity(&mut rng);
        let b = pipe
            .analyze_shape(&shape_of(&copy(&polys, m, &perm)))
            .unwrap();
        let morph = pipe.morph_shape_analyses(&a, &b).unwrap();
        for (k, pair) in morph.pairs().iter().enumerate() {
            let i = pair.source.unwrap();
            assert_eq!(pair.target, perm.iter().position(|&p| p == i));
            let per = morph.morph(k).unwrap().target().contour.perimeter();
            for fp in morph.morph(k).unwrap().pairs() {
                let d = (m * fp.source.point - fp.target.point).hypot();
                assert!(
                    d <= 0.01 * per,
                    "{perm:?} contour {i}: feature off its image by {:.2}% of the perimeter",
                    100.0 * d / per
                );
            }
        }
    }
}

/// Shapes of several contours: counters, holes, separate parts.
fn several_contours() -> Vec<Shape> {
    vec![
        shape_of(&fixtures::letter_b()),
        shape_of(&fixtures::letter_p()),
        shape_of(&fixtures::figure_eight()),
        shape_of(&fixtures::face()),
        Shape::from_bezpath(&fixtures::ring()).unwrap(),
    ]
}

/// The analyses of a frame contour are the ones its morph matched: every feature pair of
/// its correspondence names a feature of each, at the point `Morph::pairs` reports; for
/// parts placed on their reference's frame the target's differ from the shape's own
/// (virtual features moved there), which this checks happens.
#[test]
fn analyses_name_the_features_of_the_correspondence() {
    let p = shapemorph::default_pipeline();
    let shapes = several_contours();
    let mut moved = 0;
    for a in &shapes {
        for b in &shapes {
            let m = p.morph_shapes(a, b).unwrap();
            for k in 0..m.contour_count() {
                let Some(cm) = m.morph(k) else {
                    continue;
                };
                let (Some(sa), Some(ta)) = m.analyses(k) else {
                    panic!("pair {k} without analyses");
                };
                let reported = cm.pairs();
                for (fp, mp) in cm.correspondence().pairs.iter().zip(&reported) {
                    assert_eq!(sa.feature_point(fp.source).point, mp.source.point);
                    assert_eq!(ta.feature_point(fp.target).point, mp.target.point);
                }
                let j = m.pairs()[k].target.unwrap();
                if ta.features != m.target().contour(j).features {
                    moved += 1;
                }
            }
            assert!(matches!(m.analyses(m.contour_count()), (None, None)));
        }
    }
    assert!(moved > 0, "no target had its features moved");
}

/// `match_shapes` is the morph's matching without the morph: the same contour pairs, the same
/// matcher results, the same one-to-one feature pairs and analyses, pair by pair, on shapes of
/// one and several contours (holes, parts placed on their reference's frame, contours that
/// appear or vanish), closed and open.
#[test]
fn matching_is_the_morphs_matching() {
    let p = shapemorph::default_pipeline();
    let open =
        |poly: Vec<Point>| Shape::from_contours(vec![Contour::polyline(&poly).unwrap()]).unwrap();
    let mut rng = Lcg(5150);
    let mut shapes = several_contours();
    shapes.push(shape_of(&[fixtures::star(5, 50.0, 20.0)]));
    shapes.push(shape_of(&[fixtures::random_polygon(&mut rng, 300, 40.0)]));
    let mut pairs = Vec::new();
    for a in &shapes {
        for b in &shapes {
            pairs.push((a.clone(), b.clone()));
        }
    }
    let arc: Vec<Point> = (0..40)
        .map(|k| Point::new(k as f64, (k as f64 * 0.3).sin() * 8.0))
        .collect();
    let hook: Vec<Point> = (0..55)
        .map(|k| {
            let a = k as f64 * 0.08;
            Point::new(20.0 * a.cos(), 30.0 * a.sin())
        })
        .collect();
    pairs.push((open(arc.clone()), open(hook.clone())));
    pairs.push((open(hook), open(arc)));
    let mut morphed = 0;
    for (a, b) in &pairs {
        let m = p.morph_shapes(a, b).unwrap();
        let s = p.match_shapes(a, b).unwrap();
        assert_eq!(s.pairs(), m.pairs());
        assert_eq!(s.contour_count(), m.contour_count());
        assert_eq!(s.source().len(), m.source().len());
        assert_eq!(s.target().len(), m.target().len());
        for k in 0..=m.contour_count() {
            assert_eq!(s.matching(k).is_some(), m.morph(k).is_some(), "pair {k}");
            if let (Some(sm), Some(mm)) = (s.matching(k), m.morph(k)) {
                morphed += 1;
                assert_eq!(&sm.matching, mm.matching());
                assert_eq!(sm.pairs, mm.correspondence().pairs);
                assert_eq!(sm.source.features, mm.source().features);
                assert_eq!(sm.target.features, mm.target().features);
            }
            let features = |x: (
                Option<&shapemorph::stage::Analysis>,
                Option<&shapemorph::stage::Analysis>,
            )| {
                (
                    x.0.map(|a| a.features.clone()),
                    x.1.map(|a| a.features.clone()),
                )
            };
            assert_eq!(features(s.analyses(k)), features(m.analyses(k)), "pair {k}");
        }
    }
    assert!(morphed >= pairs.len());
}

/// What only a morph needs is no matching error: polygons whose size overflows double
/// precision (the intrinsic interpolator refuses them) cannot morph, and still match, alone
/// and as the part of a shape that is morphed first (the one whose frame guides the others).
#[test]
fn matching_needs_no_morph() {
    let p = shapemorph::default_pipeline();
    let blob = |cx: f64, r: f64| -> Vec<Point> {
        (0..40)
            .map(|k| {
                let a = 2.0 * PI * k as f64 / 40.0;
                let s = 1.0 + 0.3 * (k % 3) as f64;
                Point::new(cx + r * s * a.cos(), r * a.sin())
            })
            .collect()
    };
    let alone = shape_of(&[blob(0.0, 1e307)]);
    let Err(e) = p.morph_shapes(&alone, &alone) else {
        panic!("a polygon of size 1e307 morphed");
    };
    assert!(e.to_string().contains("overflows"), "{e}");
    let m = p.match_shapes(&alone, &alone).unwrap();
    let pair = m.matching(0).expect("paired");
    assert!(!pair.pairs.is_empty());
    assert_eq!(pair.matching.cost, 0.0);
    // The huge outline is the anchor, morphed before the small part inside it.
    let two = shape_of(&[blob(0.0, 1e307), blob(2e306, 1e305)]);
    assert!(p.morph_shapes(&two, &two).is_err());
    let m = p.match_shapes(&two, &two).unwrap();
    assert_eq!(m.contour_count(), 2);
    for k in 0..2 {
        assert!(
            m.matching(k).is_some_and(|c| !c.pairs.is_empty()),
            "pair {k}"
        );
    }
}

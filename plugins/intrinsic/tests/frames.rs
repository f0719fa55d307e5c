//! Frames of the intrinsic interpolator: ends, closure, congruence under rotation, wrapped
//! angles, degenerate inputs, open polygons, no allocation.

use std::f64::consts::PI;

use kurbo::{Affine, Point, Vec2};
use shapemorph_core::{Error, Interpolation, PathInterpolator};
use shapemorph_fixtures::{self as fixtures, Lcg};
use shapemorph_intrinsic::{Anchor, Intrinsic, IntrinsicInterpolation};
use shapemorph_linear::Linear;

const DEG: f64 = PI / 180.0;
const ANCHORS: [Anchor; 2] = [Anchor::Centroid, Anchor::FirstVertex];

fn prepare(a: &[Point], b: &[Point], closed: bool, anchor: Anchor) -> IntrinsicInterpolation {
    IntrinsicInterpolation::new(a, b, closed, anchor).expect("valid input")
}

fn frame(i: &dyn Interpolation, t: f64) -> Vec<Point> {
    let mut out = Vec::new();
    i.frame_into(t, &mut out);
    out
}

fn formula(i: &IntrinsicInterpolation, t: f64) -> Vec<Point> {
    let mut out = Vec::new();
    i.formula_frame_into(t, &mut out);
    out
}

/// Diagonal of the bounding box of both polygons: "their size".
fn size(a: &[Point], b: &[Point]) -> f64 {
    let (mut lo, mut hi) = (
        Point::new(f64::MAX, f64::MAX),
        Point::new(f64::MIN, f64::MIN),
    );
    for p in a.iter().chain(b) {
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    (hi - lo).hypot()
}

fn max_dist(a: &[Point], b: &[Point]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(p, q)| p.distance(*q))
        .fold(0.0, f64::max)
}

fn area(p: &[Point]) -> f64 {
    let n = p.len();
    0.5 * (0..n)
        .map(|i| p[i].to_vec2().cross(p[(i + 1) % n].to_vec2()))
        .sum::<f64>()
}

/// Edge lengths and turning angles measured on a vertex list.
fn lengths_and_turns(p: &[Point], closed: bool) -> (Vec<f64>, Vec<f64>) {
    let n = p.len();
    let m = if closed { n } else { n - 1 };
    let e: Vec<Vec2> = (0..m).map(|i| p[(i + 1) % n] - p[i]).collect();
    let lengths = e.iter().map(|v| v.hypot()).collect();
    let turns = (0..m)
        .filter(|&i| closed || i > 0)
        .map(|i| {
            let (u, v) = (e[(i + m - 1) % m], e[i]);
            u.cross(v).atan2(u.dot(v))
        })
        .collect();
    (lengths, turns)
}

/// Angle difference, folded into `[0, π]`.
fn angle_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

/// Checks a closed frame closes: the rebuilt edges sum to zero, and the edge from the last
/// vertex back to the first has the interpolated heading and (tweaked) length. Returns whether
/// the frame was intrinsic (not the linear fallback).
fn assert_closes(i: &IntrinsicInterpolation, t: f64, scale: f64, what: &str) -> bool {
    let p = formula(i, t);
    assert!(
        p.iter().all(|q| q.is_finite()),
        "{what}: non-finite frame at t={t}: {p:?}"
    );
    let Some(edges) = i.frame_edges(t) else {
        return false;
    };
    assert_eq!(edges.len(), p.len());
    let sum = edges
        .iter()
        .fold(Vec2::ZERO, |s, &(h, l)| s + l * Vec2::new(h.cos(), h.sin()));
    assert!(
        sum.hypot() <= 1e-9 * scale,
        "{what}: rebuilt edges sum to {sum:?} at t={t} (size {scale})"
    );
    // Every edge of the vertex list, the closing one included, is the rebuilt edge.
    let n = p.len();
    for (k, &(h, l)) in edges.iter().enumerate() {
        let actual = p[(k + 1) % n] - p[k];
        let expected = l * Vec2::new(h.cos(), h.sin());
        assert!(
            (actual - expected).hypot() <= 1e-9 * scale,
            "{what}: edge {k} of {n} is {actual:?}, rebuilt {expected:?}, t={t}"
        );
    }
    true
}

/// Pairs of closed polygons with equal vertex counts: random star-shaped polygons under random
/// similarities, fixtures against each other.
fn closed_pairs() -> Vec<(String, Vec<Point>, Vec<Point>)> {
    let mut rng = Lcg(0x5eed_1993);
    let mut v = Vec::new();
    for k in 0..24 {
        let n = 3 + rng.below(0, 40);
        let a = fixtures::random_polygon(&mut rng, n, 50.0);
        let b: Vec<Point> = fixtures::random_polygon(&mut rng, n, 50.0)
            .into_iter()
            .map(|p| fixtures::random_similarity(&mut rng) * p)
            .collect();
        // Half the pairs: the target a similar copy of a different polygon, unrotated start.
        let b = if k % 2 == 0 {
            let s = fixtures::random_similarity(&mut rng);
            fixtures::random_polygon(&mut rng, n, 50.0)
                .into_iter()
                .map(|p| s * p)
                .collect()
        } else {
            b
        };
        v.push((format!("random {k} (n={n})"), a, b));
    }
    let star = fixtures::star(5, 50.0, 20.0);
    let square = fixtures::subdivide_edges(&fixtures::square(80.0), 1, 2);
    assert_eq!(star.len(), 10);
    v.push(("star/square".into(), star.clone(), square[..10].to_vec()));
    let l = fixtures::l_shape();
    let cross = fixtures::cross();
    let l12 = fixtures::subdivide_edges(&l, 1, 1);
    assert_eq!(l12.len(), cross.len());
    v.push(("l/cross".into(), l12, cross));
    let animal = fixtures::animal();
    let moved: Vec<Point> = animal.iter().map(|&p| Affine::rotate(2.0) * p).collect();
    v.push((
        "animal/rotated start".into(),
        animal.clone(),
        fixtures::rotate_start(&moved, 3),
    ));
    v
}

#[test]
fn frames_0_and_1_are_the_inputs() {
    for (what, a, b) in closed_pairs() {
        for (closed, anchor) in [true, false]
            .into_iter()
            .flat_map(|c| ANCHORS.map(|a| (c, a)))
        {
            let i = prepare(&a, &b, closed, anchor);
            let s = size(&a, &b);
            assert_eq!(frame(&i, 0.0), a, "{what}");
            assert_eq!(frame(&i, 1.0), b, "{what}");
            // The formula itself, without the shortcut, and just inside the ends.
            for (t, want) in [(0.0, &a), (1.0, &b), (1e-12, &a), (1.0 - 1e-12, &b)] {
                let d = max_dist(&formula(&i, t), want);
                assert!(
                    d <= 1e-9 * s,
                    "{what} closed={closed} {anchor:?} t={t}: off by {d}"
                );
                let d = max_dist(&frame(&i, t), want);
                assert!(d <= 1e-9 * s, "{what} frame_into t={t}: off by {d}");
            }
        }
    }
}

#[test]
fn every_closed_frame_closes() {
    let mut intrinsic = 0;
    for (what, a, b) in closed_pairs() {
        for anchor in ANCHORS {
            let i = prepare(&a, &b, true, anchor);
            let s = size(&a, &b);
            for k in -4..=36 {
                let t = f64::from(k) / 32.0;
                intrinsic += usize::from(assert_closes(&i, t, s, &what));
            }
        }
    }
    // None of these pairs is singular.
    assert_eq!(intrinsic, closed_pairs().len() * 2 * 41);
}

#[test]
fn placement_follows_the_anchor() {
    for (what, a, b) in closed_pairs() {
        let s = size(&a, &b);
        let mean = |p: &[Point]| {
            (p.iter().fold(Vec2::ZERO, |s, q| s + q.to_vec2()) / p.len() as f64).to_point()
        };
        let c = prepare(&a, &b, true, Anchor::Centroid);
        let f = prepare(&a, &b, true, Anchor::FirstVertex);
        for t in [0.25, 0.5, 0.9] {
            let want = mean(&a).lerp(mean(&b), t);
            let got = mean(&frame(&c, t));
            assert!(
                got.distance(want) <= 1e-9 * s,
                "{what}: centroid {got:?} != {want:?}"
            );
            let p0 = frame(&f, t)[0];
            let want = a[0].lerp(b[0], t);
            assert!(
                p0.distance(want) <= 1e-12 * s,
                "{what}: vertex 0 {p0:?} != {want:?}"
            );
            // The two anchors differ by a translation only.
            let shift = frame(&c, t)[0] - p0;
            let moved: Vec<Point> = frame(&f, t).iter().map(|&p| p + shift).collect();
            assert!(max_dist(&moved, &frame(&c, t)) <= 1e-9 * s, "{what}");
        }
    }
}

/// `shape` morphed into a copy rotated by `angle` about its centroid (and scaled by `scale`,
/// moved by `offset`), vertex order aligned.
fn check_rotated_copy(name: &str, shape: &[Point], closed: bool, angle: f64, scale: f64) {
    let n = shape.len() as f64;
    let c = (shape.iter().fold(Vec2::ZERO, |s, p| s + p.to_vec2()) / n).to_point();
    let offset = Vec2::new(30.0, -12.5);
    let similarity = |t: f64| {
        Affine::translate(c.to_vec2() + t * offset)
            * Affine::rotate(t * angle)
            * Affine::scale(1.0 - t + t * scale)
            * Affine::translate(-c.to_vec2())
    };
    let target: Vec<Point> = shape.iter().map(|&p| similarity(1.0) * p).collect();
    let s = size(shape, &target);
    let i = prepare(shape, &target, closed, Anchor::Centroid);
    let linear = Linear::default().prepare(shape, &target, closed).unwrap();
    let (l0, turns0) = lengths_and_turns(shape, closed);
    for k in 0..=20 {
        let t = f64::from(k) / 20.0;
        let f = frame(&i, t);
        // Closed form: the similarity at t (rotation along the shorter arc, centroid blended).
        let want: Vec<Point> = shape.iter().map(|&p| similarity(t) * p).collect();
        let d = max_dist(&f, &want);
        assert!(
            d <= 1e-9 * s,
            "{name} {:.0}°: frame {t} off the rotated copy by {d}",
            angle / DEG
        );
        let (l, turns) = lengths_and_turns(&f, closed);
        let grow = 1.0 - t + t * scale;
        for (x, y) in l.iter().zip(&l0) {
            assert!(
                (x - grow * y).abs() <= 1e-9 * s,
                "{name}: edge length {x} vs {}",
                grow * y
            );
        }
        for (x, y) in turns.iter().zip(&turns0) {
            assert!(
                angle_gap(*x, *y) <= 1e-9,
                "{name}: turning angle {x} vs {y} at t={t}"
            );
        }
        if closed {
            assert_closes(&i, t, s, name);
        }
    }
    if closed {
        let a0 = area(shape);
        let mid = 0.5 * (1.0 + scale);
        let intrinsic_ratio = area(&frame(&i, 0.5)) / (a0 * mid * mid);
        let linear_ratio = area(&frame(linear.as_ref(), 0.5)) / (a0 * mid * mid);
        let msg = format!(
            "{name} rotated {:.0}°: area at t=0.5 over the congruent area: intrinsic \
             {intrinsic_ratio:.9}, linear {linear_ratio:.6}",
            angle / DEG
        );
        assert!((intrinsic_ratio - 1.0).abs() <= 1e-9, "{msg}");
        // The linear blend at t = 1/2 is ½ (I + s R(φ)) about the centroid: its area factor
        // is det = (1 + 2 s cos φ + s²) / 4 (cos²(φ/2) for s = 1).
        let expected = (1.0 + 2.0 * scale * angle.cos() + scale * scale) / (1.0 + scale).powi(2);
        assert!(
            (linear_ratio - expected).abs() <= 1e-9,
            "{msg}, expected {expected}"
        );
        assert!(linear_ratio < 0.6, "{msg}");
        println!("{msg}");
    }
}

#[test]
fn rotated_copy_stays_congruent_while_linear_shrinks() {
    let mut rng = Lcg(90170);
    let shapes = [
        ("star", fixtures::star(5, 50.0, 20.0)),
        ("l_shape", fixtures::l_shape()),
        ("cross", fixtures::cross()),
        ("animal", fixtures::animal()),
        ("random", fixtures::random_polygon(&mut rng, 200, 40.0)),
    ];
    for (name, shape) in &shapes {
        for angle in [90.0 * DEG, 170.0 * DEG, -170.0 * DEG] {
            check_rotated_copy(name, shape, true, angle, 1.0);
        }
        check_rotated_copy(name, shape, true, 120.0 * DEG, 2.5);
    }
}

/// Coils that wind a thousand times and more: the headings' running sums reach thousands of
/// radians. Past the fast `sin_cos`'s range (8192 rad: the 1400-turn coil) a frame takes the
/// checked path; both stay on the closed form.
#[test]
fn many_turn_coils_rotate_rigidly() {
    for turns in [1200, 1400] {
        let per_turn = 6;
        let coil: Vec<Point> = (0..turns * per_turn)
            .map(|k| {
                let a = 2.0 * PI * k as f64 / per_turn as f64 + 0.1;
                let r = 40.0 + 3.0 * (k % 2) as f64;
                Point::new(r * a.cos(), r * a.sin())
            })
            .collect();
        check_rotated_copy(&format!("{turns}-turn coil"), &coil, true, 100.0 * DEG, 1.5);
    }
}

#[test]
fn open_polygons_rotate_rigidly_too() {
    let mut rng = Lcg(7);
    let arc: Vec<Point> = (0..40)
        .map(|k| {
            let a = 3.0 * k as f64 / 39.0;
            Point::new(50.0 * a.cos(), 30.0 * a.sin())
        })
        .collect();
    let zigzag: Vec<Point> = (0..15)
        .map(|k| {
            Point::new(
                k as f64 * 4.0,
                if k % 2 == 0 {
                    0.0
                } else {
                    7.0 + rng.range(0.0, 3.0)
                },
            )
        })
        .collect();
    for (name, shape) in [
        ("arc", arc),
        ("zigzag", zigzag),
        ("segment", vec![Point::ZERO, Point::new(3.0, 4.0)]),
    ] {
        for angle in [90.0 * DEG, 170.0 * DEG, -170.0 * DEG] {
            check_rotated_copy(name, &shape, false, angle, 1.0);
        }
        check_rotated_copy(name, &shape, false, 45.0 * DEG, 0.4);
    }
}

#[test]
fn open_frames_interpolate_lengths_and_turns() {
    // Open: nothing is tweaked, so every frame has exactly the interpolated intrinsics.
    let a: Vec<Point> = [(0.0, 0.0), (10.0, 0.0), (10.0, 5.0), (4.0, 9.0), (4.0, 9.0)]
        .map(|(x, y)| Point::new(x, y))
        .to_vec();
    let b: Vec<Point> = [(0.0, 0.0), (3.0, 3.0), (6.0, 0.0), (9.0, 3.0), (14.0, 1.0)]
        .map(|(x, y)| Point::new(x, y))
        .to_vec();
    let (la, ta) = lengths_and_turns(&a, false);
    let (lb, tb) = lengths_and_turns(&b, false);
    let i = prepare(&a, &b, false, Anchor::FirstVertex);
    assert_eq!(i.angle_shifts(), 0);
    for t in [0.1, 0.5, 0.8] {
        let f = frame(&i, t);
        assert_eq!(f.len(), 5);
        let (l, turns) = lengths_and_turns(&f, false);
        for k in 0..4 {
            let want = (1.0 - t) * la[k] + t * lb[k];
            assert!((l[k] - want).abs() < 1e-12, "edge {k}: {} vs {want}", l[k]);
        }
        // The last edge of `a` has zero length: its heading is its predecessor's, so the turn
        // into it is 0 at t = 0 and the measured turns are the blend of (θ_1, θ_2, 0) and B's.
        for k in 0..2 {
            let want = (1.0 - t) * ta[k] + t * tb[k];
            assert!(
                angle_gap(turns[k], want) < 1e-12,
                "turn {k}: {} vs {want}",
                turns[k]
            );
        }
        let want = t * tb[2];
        assert!(
            angle_gap(turns[2], want) < 1e-12,
            "turn 2: {} vs {want}",
            turns[2]
        );
        assert!(f[0].distance(Point::ZERO) < 1e-15);
    }
}

fn pts(v: &[(f64, f64)]) -> Vec<Point> {
    v.iter().map(|&(x, y)| Point::new(x, y)).collect()
}

/// A CCW polygon whose vertex 1 turns +170° (a spike) and one whose vertex 1 turns -170° (a
/// notch), both with turning number 1.
fn spike_and_notch() -> (Vec<Point>, Vec<Point>) {
    let tip = |a: f64| (10.0 + 10.0 * (a * DEG).cos(), 10.0 * (a * DEG).sin());
    let spike = pts(&[
        (0.0, 0.0),
        (10.0, 0.0),
        tip(170.0),
        (-2.0, 3.0),
        (-6.0, 0.0),
        (-4.0, -4.0),
        (-1.0, -3.0),
    ]);
    let notch = pts(&[
        (0.0, 0.0),
        (10.0, 0.0),
        tip(-170.0),
        (0.152, -6.0),
        (20.0, -6.0),
        (20.0, 6.0),
        (-5.0, 6.0),
    ]);
    (spike, notch)
}

fn assert_sane(i: &IntrinsicInterpolation, a: &[Point], b: &[Point], what: &str) -> usize {
    let s = size(a, b).max(f64::MIN_POSITIVE);
    let mut fallbacks = 0;
    for k in 0..=32 {
        let t = f64::from(k) / 32.0;
        let f = formula(i, t);
        assert!(
            f.iter().all(|p| p.is_finite()),
            "{what}: NaN or infinity at t={t}: {f:?}"
        );
        // Nothing flies away: every vertex stays near both inputs.
        let far = f.iter().map(|p| a[0].distance(*p)).fold(0.0, f64::max);
        assert!(
            far <= 10.0 * s + 1e-300,
            "{what}: vertex {far} away at t={t} (size {s})"
        );
        if !assert_closes(i, t, s, what) {
            fallbacks += 1;
            let mut lin = Vec::new();
            Linear::default()
                .prepare(a, b, true)
                .unwrap()
                .frame_into(t, &mut lin);
            // The linear blend (to rounding: `Linear` returns the target itself at t = 1).
            let d = max_dist(&f, &lin);
            assert!(
                d <= 1e-12 * s,
                "{what}: the fallback is {d} off the linear blend"
            );
        }
    }
    fallbacks
}

#[test]
fn wrapped_turning_angles_do_not_blow_up() {
    let (spike, notch) = spike_and_notch();
    let (_, ts) = lengths_and_turns(&spike, true);
    let (_, tn) = lengths_and_turns(&notch, true);
    assert!((ts[1] - 170.0 * DEG).abs() < 1e-9 && (tn[1] + 170.0 * DEG).abs() < 1e-9);
    assert!((ts.iter().sum::<f64>() - 2.0 * PI).abs() < 1e-9, "{ts:?}");
    assert!((tn.iter().sum::<f64>() - 2.0 * PI).abs() < 1e-9, "{tn:?}");

    // Same turning number: totals agree, the angle opens through 0 (the only way that keeps
    // the others), nothing to reconcile.
    let i = prepare(&spike, &notch, true, Anchor::Centroid);
    assert_eq!(i.angle_shifts(), 0);
    assert_eq!(assert_sane(&i, &spike, &notch, "spike/notch"), 0);

    // The mirror image: the tip turns -170° and the turning number is -1. Two shifts; the
    // first at the tip, which then turns through 180° (a 20° sweep) instead of through 0.
    let mirror: Vec<Point> = spike.iter().map(|p| Point::new(p.x, -p.y)).collect();
    let i = prepare(&spike, &mirror, true, Anchor::Centroid);
    assert_eq!(i.angle_shifts(), 2);
    assert_sane(&i, &spike, &mirror, "spike/mirror");
    let (_, mid) = lengths_and_turns(&formula(&i, 0.5), true);
    assert!(
        angle_gap(mid[1], PI) < 1e-9,
        "tip turns {} at t=0.5",
        mid[1] / DEG
    );
    for k in [0.25, 0.75] {
        let (_, turns) = lengths_and_turns(&formula(&i, k), true);
        assert!(
            turns[1].abs() > 170.0 * DEG - 1e-9,
            "tip turns {} at t={k}",
            turns[1] / DEG
        );
    }

    // Turning numbers 1 and 0 (a rectangle against a bow tie): one shift.
    let rect = pts(&[(0.0, 0.0), (10.0, 0.0), (10.0, 1.0), (0.0, 1.0)]);
    let bowtie = pts(&[(0.0, 0.0), (10.0, 0.0), (0.0, 1.0), (10.0, 1.0)]);
    let i = prepare(&rect, &bowtie, true, Anchor::Centroid);
    assert_eq!(i.angle_shifts(), 1);
    assert_sane(&i, &rect, &bowtie, "rect/bowtie");
}

#[test]
fn near_degenerate_inputs_stay_finite_and_closed() {
    let tri = pts(&[(0.0, 0.0), (1.0, 0.0), (0.3, 0.8)]);
    let sliver = pts(&[(0.0, 0.0), (1.0, 0.0), (0.5, 1e-9)]);
    let sliver2 = pts(&[(0.0, 0.0), (1.0, 1e-9), (0.5, -1e-9)]);
    let collinear = pts(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]);
    let point = pts(&[(0.4, 0.4); 3]);
    // Most frames of these are intrinsic; a sliver end (headings within 1e-9 of parallel)
    // is the linear blend, and so is every frame between two slivers.
    for (what, a, b, most_fallbacks) in [
        ("triangle/sliver", &tri, &sliver, 1),
        ("sliver/sliver", &sliver, &sliver2, 33),
        ("sliver/collinear", &sliver, &collinear, 2),
        ("triangle/collinear", &tri, &collinear, 1),
        ("point/triangle", &point, &tri, 1),
        ("triangle/point", &tri, &point, 1),
    ] {
        for anchor in ANCHORS {
            let i = prepare(a, b, true, anchor);
            let fallbacks = assert_sane(&i, a, b, what);
            assert!(
                fallbacks <= most_fallbacks,
                "{what}: {fallbacks} linear frames"
            );
        }
    }
    // All headings parallel at every t: every frame is the linear blend.
    let collinear2 = pts(&[(0.0, 1.0), (3.0, 1.0), (5.0, 1.0)]);
    let i = prepare(&collinear, &collinear2, true, Anchor::Centroid);
    assert_eq!(assert_sane(&i, &collinear, &collinear2, "collinear"), 33);
    let i = prepare(&point, &point, true, Anchor::Centroid);
    assert_eq!(assert_sane(&i, &point, &point, "point"), 33);

    // Duplicate vertices and tiny edges, at different places in the two polygons.
    let sq = fixtures::square(10.0);
    let a = pts(&[
        (0.0, 0.0),
        (0.0, 0.0),
        (10.0, 0.0),
        (10.0, 1e-14),
        (10.0, 10.0),
        (0.0, 10.0),
        (0.0, 10.0),
    ]);
    let b = pts(&[
        (1.0, 1.0),
        (6.0, 0.0),
        (12.0, 3.0),
        (12.0, 3.0),
        (12.0, 3.0 + 1e-13),
        (7.0, 12.0),
        (1.0, 1.0 + 1e-15),
    ]);
    assert_eq!(sq.len(), 4);
    for anchor in ANCHORS {
        let i = prepare(&a, &b, true, anchor);
        assert_eq!(assert_sane(&i, &a, &b, "duplicates"), 0);
        let open = prepare(&a, &b, false, anchor);
        for k in 0..=16 {
            let f = frame(&open, f64::from(k) / 16.0);
            assert!(f.iter().all(|p| p.is_finite()), "open duplicates: {f:?}");
        }
    }
}

#[test]
fn random_degenerate_sweep() {
    let mut rng = Lcg(42);
    for round in 0..60 {
        let n = 3 + rng.below(0, 30);
        let mut a = fixtures::random_polygon(&mut rng, n, 10.0);
        let mut b = fixtures::random_polygon(&mut rng, n, 10.0);
        // Duplicate or nearly duplicate some vertices, squash some to a line.
        for p in [&mut a, &mut b] {
            for _ in 0..rng.below(0, n) {
                let k = rng.below(1, n);
                let eps = [0.0, 1e-15, 1e-9][rng.below(0, 3)];
                p[k] = p[k - 1] + Vec2::new(eps, -eps);
            }
            if rng.next_f64() < 0.2 {
                p.iter_mut().for_each(|q| q.y *= 1e-10);
            }
        }
        let what = format!("round {round}");
        let closed = prepare(&a, &b, true, Anchor::Centroid);
        assert_sane(&closed, &a, &b, &what);
        let open = prepare(&a, &b, false, Anchor::Centroid);
        for k in 0..=8 {
            let f = formula(&open, f64::from(k) / 8.0);
            assert!(f.iter().all(|p| p.is_finite()), "{what} open: {f:?}");
        }
    }
}

#[test]
fn frame_into_does_not_allocate_after_the_first_call() {
    let mut rng = Lcg(3);
    let a = fixtures::random_polygon(&mut rng, 500, 10.0);
    let b = fixtures::random_polygon(&mut rng, 500, 10.0);
    let collinear = pts(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]);
    let collinear2 = pts(&[(0.0, 1.0), (3.0, 1.0), (5.0, 1.0)]);
    for (a, b, closed) in [
        (&a, &b, true),
        (&a, &b, false),
        (&collinear, &collinear2, true),
    ] {
        let i = Intrinsic::default().prepare(a, b, closed).unwrap();
        let mut out = Vec::new();
        i.frame_into(0.5, &mut out);
        assert_eq!(out.len(), a.len());
        let (cap, ptr) = (out.capacity(), out.as_ptr());
        for k in -2..=34 {
            i.frame_into(f64::from(k) / 32.0, &mut out);
            assert_eq!(
                (out.capacity(), out.as_ptr()),
                (cap, ptr),
                "reallocated at k={k}"
            );
            assert_eq!(out.len(), a.len());
        }
        // A buffer sized exactly is never grown either.
        let mut exact = Vec::with_capacity(a.len());
        let cap = exact.capacity();
        for t in [0.0, 0.3, 1.0] {
            i.frame_into(t, &mut exact);
            assert_eq!(exact.capacity(), cap);
        }
    }
}

#[test]
fn bad_inputs_are_stage_errors() {
    let tri = pts(&[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]);
    let cases: [(&[Point], &[Point], bool, &str); 5] = [
        (&tri, &tri[..2], true, "same vertex count"),
        (&tri[..2], &tri[..2], true, "at least 3"),
        (&tri[..1], &tri[..1], false, "at least 2"),
        (
            &tri,
            &[Point::new(0.0, 0.0), Point::new(f64::NAN, 0.0), Point::ZERO],
            true,
            "target vertex 1",
        ),
        (
            &[Point::new(0.0, f64::INFINITY), Point::ZERO],
            &tri[..2],
            false,
            "source vertex 0",
        ),
    ];
    for (a, b, closed, needle) in cases {
        match Intrinsic::default().prepare(a, b, closed) {
            Err(Error::Stage { stage, message }) => {
                assert_eq!(stage, "intrinsic");
                assert!(message.contains(needle), "{message:?} lacks {needle:?}");
            }
            other => panic!("expected a stage error, got {other:?}"),
        }
    }
    let huge = pts(&[(0.0, 0.0), (1e308, 0.0), (-1e308, 1e308)]);
    assert!(matches!(
        Intrinsic::default().prepare(&huge, &huge, true),
        Err(Error::Stage { .. })
    ));
}

#[test]
fn spec_fields() {
    let i: Intrinsic = serde_json::from_str("{}").unwrap();
    assert_eq!(i.anchor, Anchor::Centroid);
    let i: Intrinsic = serde_json::from_str(r#"{"anchor": "first-vertex"}"#).unwrap();
    assert_eq!(i.anchor, Anchor::FirstVertex);
    assert!(serde_json::from_str::<Intrinsic>(r#"{"anchor": "vertex"}"#).is_err());
    assert!(serde_json::from_str::<Intrinsic>(r#"{"anchr": "centroid"}"#).is_err());
    let boxed: Box<dyn PathInterpolator> =
        serde_json::from_str(r#"{"type": "intrinsic", "anchor": "centroid"}"#).unwrap();
    assert!(boxed.validate().is_ok());
    let json = serde_json::to_string(&Intrinsic::default() as &dyn PathInterpolator).unwrap();
    assert_eq!(json, r#"{"type":"intrinsic","anchor":"centroid"}"#);
    assert!(shapemorph_core::stages()
        .iter()
        .any(|s| s.tag == "intrinsic"));
}

#[test]
fn large_polygons_reproduce_the_ends_and_close() {
    let mut rng = Lcg(65536);
    let n = 16384;
    let blob = |rng: &mut Lcg, rx: f64, ry: f64| -> Vec<Point> {
        (0..n)
            .map(|k| {
                let a = 2.0 * PI * k as f64 / n as f64;
                let r = 1.0 + 0.05 * (7.0 * a).sin() + rng.range(-1e-3, 1e-3);
                Point::new(rx * r * a.cos(), ry * r * a.sin())
            })
            .collect()
    };
    let a = blob(&mut rng, 50.0, 30.0);
    let b: Vec<Point> = blob(&mut rng, 20.0, 60.0)
        .into_iter()
        .map(|p| Affine::rotate(2.5) * p + Vec2::new(100.0, 0.0))
        .collect();
    let i = prepare(&a, &b, true, Anchor::Centroid);
    let s = size(&a, &b);
    for (t, want) in [(0.0, &a), (1.0, &b)] {
        let d = max_dist(&formula(&i, t), want);
        assert!(d <= 1e-9 * s, "t={t}: off by {d}");
    }
    for t in [0.1, 0.5, 0.7] {
        assert!(assert_closes(&i, t, s, "blob"));
    }
}

/// Where the least-change closing would flip an edge (a negative length), the frame is solved
/// again with that edge nearly pinned: over random pairs of polygons (squashed, so lengths
/// change a lot), none gets more flipped edges, every such frame still closes, and at least a
/// third end up with none (measured: 46 of 123; the re-solve is refused where it would change
/// an edge by more than twice the first solve's largest change).
#[test]
fn flipped_edges_are_pinned() {
    use shapemorph_fixtures::random_polygon;
    let mut rng = Lcg(41);
    let (mut flipping, mut fixed) = (0usize, 0usize);
    for _ in 0..300 {
        let n = rng.below(5, 12);
        let a = random_polygon(&mut rng, n, 50.0);
        let b: Vec<Point> = random_polygon(&mut rng, n, 50.0)
            .iter()
            .map(|p| Point::new(p.x * 3.0, p.y * 0.3))
            .collect();
        let i = IntrinsicInterpolation::new(&a, &b, true, Anchor::Centroid).unwrap();
        for k in 1..10 {
            let t = k as f64 / 10.0;
            let (before, after) = i.flipped_edges(t);
            assert!(
                after <= before,
                "t = {t}: {before} flipped edges became {after}"
            );
            if before > 0 {
                flipping += 1;
                fixed += usize::from(after == 0);
                let edges = i.frame_edges(t).unwrap();
                let sum = edges.iter().fold(Point::ORIGIN, |acc, (h, l)| {
                    Point::new(acc.x + l * h.cos(), acc.y + l * h.sin())
                });
                let size: f64 = edges.iter().map(|(_, l)| l.abs()).sum();
                assert!(
                    sum.to_vec2().hypot() <= 1e-9 * size,
                    "t = {t}: open by {sum:?}"
                );
                // The frame itself (built optimistically, then again with the pins) has the
                // pinned closing's edges.
                assert!(assert_closes(&i, t, size, "flipping"));
            }
        }
    }
    println!("{flipping} frames would flip an edge, {fixed} have none after pinning");
    assert!(
        flipping >= 20,
        "the sweep should meet flipping frames: {flipping}"
    );
    assert!(fixed * 3 >= flipping, "{fixed} of {flipping}");
}

/// Vertices near the largest double: the plain vertex centroid (their sum) would overflow,
/// and so would the blend of two centroids far apart; frames stay finite and between.
#[test]
fn frames_stay_finite_near_the_largest_double() {
    let p = |x: f64, y: f64| Point::new(x, y);
    let a = [
        p(-8.1e307, 0.0),
        p(-7.3e307, -1.5e100),
        p(-6.7e307, -2.9e100),
        p(-5.9e307, -4.6e100),
    ];
    let b = [p(0.0, 0.0), p(40.0, 10.0), p(60.0, -20.0), p(100.0, 0.0)];
    let far = [
        p(1.6e308, 0.0),
        p(1.65e308, 1.0),
        p(1.7e308, 0.0),
        p(1.75e308, 1.0),
    ];
    for anchor in ANCHORS {
        for (x, y) in [(&a, &b), (&b, &a), (&a, &far)] {
            let i = prepare(x, y, false, anchor);
            for t in [0.2, 0.37, 0.5, 0.8] {
                let f = frame(&i, t);
                assert!(f.iter().all(|q| q.is_finite()), "{anchor:?} t = {t}: {f:?}");
                let lo = x.iter().chain(y).map(|q| q.x).fold(f64::INFINITY, f64::min);
                let hi = x
                    .iter()
                    .chain(y)
                    .map(|q| q.x)
                    .fold(f64::NEG_INFINITY, f64::max);
                let span = hi - lo;
                assert!(f
                    .iter()
                    .all(|q| q.x >= lo - 0.5 * span && q.x <= hi + 0.5 * span));
            }
        }
    }
}

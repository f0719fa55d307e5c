//! Shapes of several contours morphed with the `"simple"` interpolator: in every inner frame
//! every contour is simple, a hole inside its outline at both ends stays inside, and a part
//! apart at both ends stays apart, checked by brute force (every pair of edges, winding
//! numbers) on random shapes with holes and separate parts.

use std::f64::consts::TAU;
use std::sync::Arc;

use proptest::prelude::*;
use shapemorph::kurbo::Point;
use shapemorph::numerics::simplicity::{is_simple_brute_force, segments_meet};
use shapemorph::{Contour, Pipeline, Shape};
use shapemorph_fixtures::Lcg;

/// A polygon star-shaped about `c`, radii in `[r0, r1]`, counter-clockwise unless `hole`.
fn star(rng: &mut Lcg, n: usize, c: Point, r0: f64, r1: f64, hole: bool) -> Vec<Point> {
    let mut angles: Vec<f64> = (0..n).map(|_| rng.range(0.0, TAU)).collect();
    angles.sort_by(f64::total_cmp);
    let mut p: Vec<Point> = angles
        .iter()
        .map(|&a| {
            let r = rng.range(r0, r1);
            Point::new(c.x + r * a.cos(), c.y + r * a.sin())
        })
        .collect();
    if hole {
        p.reverse();
    }
    p
}

/// An outline with a hole and a separate part beside it (a part only when `part`).
fn shape(rng: &mut Lcg, n: usize, part: bool) -> Shape {
    let hx = rng.range(-0.1, 0.1);
    let mut contours = vec![
        Contour::polygon(&star(rng, n, Point::ORIGIN, 0.6, 1.0, false)).unwrap(),
        Contour::polygon(&star(rng, n / 2 + 3, Point::new(hx, 0.0), 0.1, 0.45, true)).unwrap(),
    ];
    if part {
        let c = Point::new(rng.range(1.6, 2.0), rng.range(-0.5, 0.5));
        contours.push(Contour::polygon(&star(rng, n / 2 + 3, c, 0.2, 0.5, false)).unwrap());
    }
    Shape::from_contours(contours).unwrap()
}

fn winding(p: &[Point], q: Point) -> i32 {
    let n = p.len();
    let mut w = 0;
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        let cross = (b.x - a.x) * (q.y - a.y) - (q.x - a.x) * (b.y - a.y);
        if a.y <= q.y && b.y > q.y && cross > 0.0 {
            w += 1;
        } else if a.y > q.y && b.y <= q.y && cross < 0.0 {
            w -= 1;
        }
    }
    w
}

/// How two closed polygons lie, by brute force: 3 crossing, 1 `a` inside `b`, 2 `b` inside
/// `a`, 0 apart.
fn relation(a: &[Point], b: &[Point]) -> u8 {
    let (n, m) = (a.len(), b.len());
    for i in 0..n {
        for j in 0..m {
            if segments_meet(a[i], a[(i + 1) % n], b[j], b[(j + 1) % m]) {
                return 3;
            }
        }
    }
    if winding(b, a[0]) != 0 {
        1
    } else if winding(a, b[0]) != 0 {
        2
    } else {
        0
    }
}

fn simple_pipeline() -> Pipeline {
    let mut p = shapemorph::default_pipeline();
    p.interpolator = Arc::new(shapemorph::simple::Simple::default());
    p
}

fn check(a: &Shape, b: &Shape, extra: f64) -> Result<(), TestCaseError> {
    let m = simple_pipeline().morph_shapes(a, b).unwrap();
    prop_assert!(m.keeps_frames_valid());
    let (f0, f1) = (m.frame(0.0), m.frame(1.0));
    let k = f0.len();
    let times = (1..20).map(|i| i as f64 / 20.0).chain([extra]);
    for t in times {
        let f = m.frame(t);
        for c in 0..k {
            if is_simple_brute_force(&f0[c], true) && is_simple_brute_force(&f1[c], true) {
                prop_assert!(
                    is_simple_brute_force(&f[c], true),
                    "contour {} crosses itself at t = {}",
                    c,
                    t
                );
            }
            for d in c + 1..k {
                let (r0, r1) = (relation(&f0[c], &f0[d]), relation(&f1[c], &f1[d]));
                if r0 == r1 && r0 != 3 {
                    prop_assert_eq!(
                        relation(&f[c], &f[d]),
                        r0,
                        "contours {} and {} at t = {}",
                        c,
                        d,
                        t
                    );
                }
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 16,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(27),
        ..ProptestConfig::default()
    })]

    /// Random outlines with a hole, and with a part beside them, into others.
    #[test]
    fn holes_stay_inside_and_parts_apart(seed in any::<u64>(), n in 6usize..30,
                                         part in any::<bool>(), t in 0.0f64..1.0) {
        let mut rng = Lcg(seed);
        let a = shape(&mut rng, n, part);
        let b = shape(&mut rng, n + 3, part);
        check(&a, &b, t)?;
    }
}

/// A shape whose hole, under the intrinsic interpolator, leaves its outline part way (a thin
/// ring whose hole is matched turned): the simple pipeline keeps it inside.
#[test]
fn a_hole_that_intrinsic_lets_out_stays_in() {
    let ring = |r_out: f64, r_in: f64, dx: f64| {
        let c = |r: f64, x: f64, hole: bool| {
            let mut p: Vec<Point> = (0..24)
                .map(|k| {
                    let a = TAU * k as f64 / 24.0;
                    Point::new(x + r * a.cos(), 0.6 * r * a.sin())
                })
                .collect();
            if hole {
                p.reverse();
            }
            Contour::polygon(&p).unwrap()
        };
        Shape::from_contours(vec![c(r_out, 0.0, false), c(r_in, dx, true)]).unwrap()
    };
    let (a, b) = (ring(1.0, 0.8, -0.15), ring(1.0, 0.8, 0.15));
    check(&a, &b, 0.5).unwrap();
    let m = simple_pipeline().morph_shapes(&a, &b).unwrap();
    let inv = m.invariants().unwrap();
    assert!(inv.ends_valid());
    for i in 1..20 {
        assert!(inv.holds(&m.frame(i as f64 / 20.0)));
    }
}

/// The spec names it; frames at the ends are the inputs.
#[test]
fn usable_by_name_in_a_spec() {
    let p = Pipeline::from_toml("[interpolator]\ntype = \"simple\"\ncheckpoints = 32\n").unwrap();
    assert_eq!(shapemorph::stage::stage_tag(&p.interpolator), "simple");
    let e =
        Pipeline::from_toml("[interpolator]\ntype = \"simple\"\ncheckpoints = 0\n").unwrap_err();
    assert!(e.to_string().contains("checkpoints"), "{e}");
    let mut rng = Lcg(3);
    let (a, b) = (shape(&mut rng, 12, true), shape(&mut rng, 16, true));
    let m = p.morph_shapes(&a, &b).unwrap();
    let d = shapemorph::default_pipeline().morph_shapes(&a, &b).unwrap();
    assert_eq!(m.frame(0.0), d.frame(0.0));
    assert_eq!(m.frame(1.0), d.frame(1.0));
}

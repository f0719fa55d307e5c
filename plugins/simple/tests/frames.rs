//! Every inner frame of a `"simple"` interpolation is simple, checked by the brute-force
//! test on all pairs of edges, on random simple polygons; and the swept test agrees with
//! the brute-force one on the intrinsic frames, which do cross.

use std::f64::consts::TAU;

use kurbo::Point;
use proptest::prelude::*;
use shapemorph_core::simplicity::{is_simple, is_simple_brute_force, Mended};
use shapemorph_core::{Interpolation, PathInterpolator};
use shapemorph_fixtures::Lcg;
use shapemorph_intrinsic::Intrinsic;
use shapemorph_simple::{Simple, SimpleInterpolation};

/// A polygon star-shaped about the origin (angles sorted, radii in `[0.2, 1]`), twisted by
/// `twist` radians per unit of radius (a spiral: no longer star-shaped, and not always
/// simple), rotated by `turn`, its start moved by `shift` vertices.
fn polygon(rng: &mut Lcg, n: usize, twist: f64, turn: f64, shift: usize) -> Vec<Point> {
    let mut angles: Vec<f64> = (0..n).map(|_| rng.range(0.0, TAU)).collect();
    angles.sort_by(f64::total_cmp);
    let p: Vec<Point> = angles
        .iter()
        .map(|&a| {
            let r = rng.range(0.2, 1.0);
            let a = a + twist * r + turn;
            Point::new(r * a.cos(), r * a.sin())
        })
        .collect();
    (0..n).map(|k| p[(k + shift) % n]).collect()
}

/// A random simple polygon: tried with less twist each time the brute-force test says it
/// is not simple (untwisted, star-shaped, it is).
fn simple_polygon(rng: &mut Lcg, n: usize, twist: f64, turn: f64, shift: usize) -> Vec<Point> {
    let mut twist = twist;
    loop {
        let p = polygon(rng, n, twist, turn, shift);
        if twist == 0.0 || is_simple_brute_force(&p, true) {
            return p;
        }
        twist = if twist < 0.1 { 0.0 } else { twist * 0.8 };
    }
}

fn times(extra: &[f64]) -> Vec<f64> {
    (1..40)
        .map(|k| k as f64 / 40.0)
        .chain(extra.iter().copied())
        .collect()
}

fn check(a: &[Point], b: &[Point], extra: &[f64]) -> Result<usize, TestCaseError> {
    let s = Simple::default().prepare(a, b, true).unwrap();
    let i = Intrinsic::default().prepare(a, b, true).unwrap();
    let (mut f, mut g) = (Vec::new(), Vec::new());
    s.frame_into(0.0, &mut f);
    prop_assert_eq!(&f, &a.to_vec());
    s.frame_into(1.0, &mut f);
    prop_assert_eq!(&f, &b.to_vec());
    let mut crossing = 0;
    for t in times(extra) {
        s.frame_into(t, &mut f);
        prop_assert_eq!(f.len(), a.len());
        prop_assert!(
            is_simple_brute_force(&f, true),
            "frame at t = {} crosses",
            t
        );
        prop_assert!(is_simple(&f, true));
        i.frame_into(t, &mut g);
        let brute = is_simple_brute_force(&g, true);
        prop_assert_eq!(
            is_simple(&g, true),
            brute,
            "swept and brute-force tests disagree at t = {}",
            t
        );
        crossing += usize::from(!brute);
    }
    Ok(crossing)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 48,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(27),
        ..ProptestConfig::default()
    })]

    /// Random simple polygons of 5 to 60 vertices, spirals included, the target turned and
    /// its start moved (which makes intrinsic frames cross).
    #[test]
    fn every_inner_frame_is_simple(seed in any::<u64>(), n in 5usize..60,
                                   twist in 0.0f64..6.0, turn in -3.0f64..3.0,
                                   shift in 0usize..60, t in 0.0f64..1.0) {
        let mut rng = Lcg(seed);
        let a = simple_polygon(&mut rng, n, twist, 0.0, 0);
        let b = simple_polygon(&mut rng, n, 6.0 - twist, turn, shift % n);
        prop_assert!(is_simple_brute_force(&a, true) && is_simple_brute_force(&b, true));
        check(&a, &b, &[t])?;
    }
}

/// The random pairs above do make intrinsic frames cross, and the repair mends them all
/// (a fixed set of seeds: the property test's claim is not empty).
#[test]
fn intrinsic_frames_cross_and_simple_ones_do_not() {
    let mut crossing = 0;
    let mut mended = 0;
    for seed in 0..60u64 {
        let mut rng = Lcg(seed + 1000);
        let n = 8 + (seed as usize % 30);
        let a = simple_polygon(&mut rng, n, 2.0, 0.0, 0);
        let b = simple_polygon(&mut rng, n, 4.0, 2.5, seed as usize % n);
        crossing += check(&a, &b, &[]).unwrap();
        let s = SimpleInterpolation::new(&a, &b, true, &Simple::default(), None).unwrap();
        let mut f = Vec::new();
        mended += times(&[])
            .into_iter()
            .filter(|&t| s.mended(t, &mut f) != Mended::Raw)
            .count();
    }
    assert!(crossing > 50, "only {crossing} crossing intrinsic frames");
    assert!(mended >= crossing, "{mended} mended, {crossing} crossing");
}

/// Simple frames are intrinsic frames, bit for bit, where those are simple.
#[test]
fn simple_frames_are_the_intrinsic_ones_where_those_are_simple() {
    let mut rng = Lcg(5);
    let a = simple_polygon(&mut rng, 40, 1.0, 0.0, 0);
    let b = simple_polygon(&mut rng, 40, 1.0, 1.0, 3);
    let s = Simple::default().prepare(&a, &b, true).unwrap();
    let i = Intrinsic::default().prepare(&a, &b, true).unwrap();
    let (mut f, mut g) = (Vec::new(), Vec::new());
    for t in times(&[]) {
        s.frame_into(t, &mut f);
        i.frame_into(t, &mut g);
        if is_simple_brute_force(&g, true) {
            assert_eq!(f, g, "t = {t}");
        }
    }
}

/// Ends that cross themselves: the intrinsic frames, with a note; a contour vanishing to a
/// point keeps working; open polylines too.
#[test]
fn bad_and_degenerate_ends() {
    let eight = [(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)].map(Point::from);
    let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(Point::from);
    let s = SimpleInterpolation::new(&eight, &square, true, &Simple::default(), None).unwrap();
    assert!(!s.ends_simple());
    assert!(s.note().unwrap().contains("crosses itself"));
    let i = Intrinsic::default().prepare(&eight, &square, true).unwrap();
    let (mut f, mut g) = (Vec::new(), Vec::new());
    s.frame_into(0.3, &mut f);
    i.frame_into(0.3, &mut g);
    assert_eq!(f, g);
    // Into a point: every frame a shrinking square, the last one a point.
    let point = [Point::new(0.5, 0.5); 4];
    let s = Simple::default().prepare(&square, &point, true).unwrap();
    assert!(s.note().is_none());
    for t in times(&[1.0]) {
        s.frame_into(t, &mut f);
        assert!(f.iter().all(|p| p.is_finite()));
        assert!(is_simple_brute_force(&f, true), "t = {t}");
    }
    // Open polylines.
    let zig = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (2.0, 1.0)].map(Point::from);
    let zag = [(0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, 2.0)].map(Point::from);
    let s = Simple::default().prepare(&zig, &zag, false).unwrap();
    s.frame_into(0.5, &mut f);
    assert!(is_simple_brute_force(&f, false));
    // Errors name the stage; no panic on bad input.
    let e = Simple::default()
        .prepare(&square, &square[..3], true)
        .unwrap_err();
    assert!(e.to_string().contains("simple"), "{e}");
    let nan = [
        Point::new(f64::NAN, 0.0),
        Point::new(1.0, 0.0),
        Point::new(0.0, 1.0),
    ];
    assert!(Simple::default().prepare(&nan, &nan, true).is_err());
    let bad = Simple {
        checkpoints: 0,
        ..Simple::default()
    };
    assert!(bad.validate().is_err());
    assert!(SimpleInterpolation::new(&square, &square, true, &bad, None).is_err());
}

#[test]
fn spec_round_trip() {
    let s: Box<dyn PathInterpolator> =
        serde_json::from_str(r#"{"type": "simple", "checkpoints": 16}"#).unwrap();
    assert!(s.validate().is_ok());
    let e = serde_json::from_str::<Box<dyn PathInterpolator>>(r#"{"type": "simple", "nope": 1}"#);
    assert!(e.is_err());
}

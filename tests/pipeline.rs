//! The pipeline end to end with the baseline stages: frame(0) and frame(1) reproduce the
//! inputs, the correspondence is sound, and the same input gives the same output.

use shapemorph::kurbo::{Affine, Point};
use shapemorph::{Contour, Error, Pipeline};
use shapemorph_fixtures as fixtures;

/// Every input vertex appears, in order (either direction for closed polygons: frames run
/// in the source's direction), among the frame's vertices, and every frame vertex lies on
/// the input outline.
fn assert_same_polygon(got: &[Point], want: &[Point], closed: bool) {
    if closed && !in_order(got, want) {
        let rev: Vec<Point> = want.iter().rev().copied().collect();
        assert!(
            in_order(got, &rev),
            "input vertices missing or out of order"
        );
    } else {
        assert!(
            in_order(got, want),
            "input vertices missing or out of order"
        );
    }
    on_outline(got, want, closed);
}

fn in_order(got: &[Point], want: &[Point]) -> bool {
    let Some(start) = got.iter().position(|q| *q == want[0]) else {
        return false;
    };
    let got: Vec<Point> = got[start..].iter().chain(&got[..start]).copied().collect();
    let mut k = 0;
    for p in want {
        match (k..got.len()).find(|&i| got[i] == *p) {
            Some(i) => k = i,
            None => return false,
        }
    }
    true
}

fn on_outline(got: &[Point], want: &[Point], closed: bool) {
    let n = want.len();
    let edges = if closed { n } else { n - 1 };
    for q in got {
        let on = (0..edges).any(|i| {
            let a = want[i];
            let b = want[(i + 1) % n];
            let ab = b - a;
            let t = ((*q - a).dot(ab) / ab.hypot2()).clamp(0.0, 1.0);
            (a + ab * t - *q).hypot() < 1e-9 * (1.0 + ab.hypot())
        });
        assert!(on, "frame vertex {q:?} is off the input outline");
    }
}

#[test]
fn baseline_frames_reproduce_the_inputs() {
    let p = shapemorph::flubber_pipeline();
    let shapes = [
        fixtures::star(5, 50.0, 20.0),
        fixtures::cross(),
        fixtures::l_shape(),
        fixtures::animal(),
    ];
    for a in &shapes {
        for b in &shapes {
            let morph = p
                .morph(&Contour::polygon(a).unwrap(), &Contour::polygon(b).unwrap())
                .unwrap();
            assert_same_polygon(&morph.frame(0.0), a, true);
            assert_same_polygon(&morph.frame(1.0), b, true);
            assert_eq!(morph.frame(0.5).len(), morph.vertex_count());
        }
    }
}

#[test]
fn clockwise_and_open_inputs() {
    let p = shapemorph::flubber_pipeline();
    let mut cw = fixtures::cross();
    cw.reverse();
    let star = fixtures::star(5, 50.0, 20.0);
    let morph = p
        .morph(
            &Contour::polygon(&cw).unwrap(),
            &Contour::polygon(&star).unwrap(),
        )
        .unwrap();
    assert_same_polygon(&morph.frame(0.0), &cw, true);
    assert_same_polygon(&morph.frame(1.0), &star, true);
    let a = [
        Point::new(0.0, 0.0),
        Point::new(10.0, 5.0),
        Point::new(20.0, 0.0),
    ];
    let b = [
        Point::new(0.0, 0.0),
        Point::new(0.0, 30.0),
        Point::new(5.0, 40.0),
        Point::new(9.0, 30.0),
    ];
    let morph = p
        .morph(
            &Contour::polyline(&a).unwrap(),
            &Contour::polyline(&b).unwrap(),
        )
        .unwrap();
    assert!(!morph.is_closed());
    assert_same_polygon(&morph.frame(0.0), &a, false);
    assert_same_polygon(&morph.frame(1.0), &b, false);
}

#[test]
fn closed_against_open_is_refused() {
    let p = shapemorph::flubber_pipeline();
    let a = Contour::polygon(&fixtures::cross()).unwrap();
    let b = Contour::polyline(&fixtures::l_shape()).unwrap();
    match p.morph(&a, &b) {
        Err(Error::Incompatible(m)) => assert!(
            matches!(m, shapemorph::Incompatibility::Kinds { .. }),
            "{m}"
        ),
        other => panic!("expected an incompatibility error, got {other:?}"),
    }
}

#[test]
fn deterministic() {
    let p = shapemorph::flubber_pipeline();
    let a = Contour::polygon(&fixtures::animal()).unwrap();
    let b = Contour::from_bezpath(&fixtures::fish()).unwrap();
    let m1 = p.morph(&a, &b).unwrap();
    let m2 = p.morph(&a, &b).unwrap();
    assert_eq!(m1.correspondence(), m2.correspondence());
    for t in [0.0, 0.25, 0.5, 1.0] {
        assert_eq!(m1.frame(t), m2.frame(t));
    }
}

#[test]
fn frame_into_does_not_reallocate() {
    let p = shapemorph::flubber_pipeline();
    let a = Contour::polygon(&fixtures::animal()).unwrap();
    let b = Contour::polygon(&fixtures::cross()).unwrap();
    let m = p.morph(&a, &b).unwrap();
    let mut out = Vec::with_capacity(m.vertex_count());
    let ptr = out.as_ptr();
    for k in 0..=10 {
        m.frame_into(k as f64 / 10.0, &mut out);
    }
    assert_eq!(out.as_ptr(), ptr);
    assert_eq!(out.capacity(), m.vertex_count());
}

#[test]
fn baseline_is_invariant_to_similarity() {
    // flubber's offset search on centred, perimeter-normalised positions is translation and
    // scale invariant (not rotation invariant: that is one of its weaknesses).
    let p = shapemorph::flubber_pipeline();
    let a = fixtures::animal();
    let b = fixtures::cross();
    let t = Affine::translate((300.0, -20.0)) * Affine::scale(2.5);
    let moved: Vec<Point> = b.iter().map(|q| t * *q).collect();
    let m1 = p
        .morph(
            &Contour::polygon(&a).unwrap(),
            &Contour::polygon(&b).unwrap(),
        )
        .unwrap();
    let m2 = p
        .morph(
            &Contour::polygon(&a).unwrap(),
            &Contour::polygon(&moved).unwrap(),
        )
        .unwrap();
    let s1 = &m1.correspondence().target_s;
    let s2 = &m2.correspondence().target_s;
    assert_eq!(s1.len(), s2.len());
    for (x, y) in s1.iter().zip(s2) {
        assert!((x - y).abs() < 1e-9);
    }
}

#[test]
fn custom_spec_pipeline_runs() {
    let p = Pipeline::from_toml(
        "[sampling]\nsamples = 64\n[detector]\ntype = \"every-sample\"\n[descriptor]\ntype = \"position\"\n\
         [matcher]\ntype = \"cyclic-offset\"\n[interpolator]\ntype = \"linear\"\n",
    )
    .unwrap();
    let a = Contour::from_bezpath(&fixtures::leaf()).unwrap();
    let b = Contour::from_bezpath(&fixtures::bean()).unwrap();
    let m = p.morph(&a, &b).unwrap();
    assert!(m.source().sampled.len() >= 64);
    assert!(m.vertex_count() >= 64);
}

/// A dense traced outline (40,000 vertices, above `simplify_above`) morphs with frames of
/// the vertices that matter: far fewer, all of them input vertices, and the first frame
/// within the tolerance of the full polygon (brute force: input vertices against the
/// simplified polygon's edges). With the simplification off nothing is dropped.
#[test]
fn dense_outlines_keep_the_vertices_that_matter() {
    use shapemorph::kurbo::{Line, ParamCurveNearest};
    let n = 40_000;
    let blob: Vec<Point> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            let r = 100.0 + 10.0 * (5.0 * a).sin() + 3.0 * (17.0 * a).cos();
            Point::new(r * a.cos(), r * a.sin())
        })
        .collect();
    let a = Contour::polygon(&blob).unwrap();
    let b = Contour::polygon(&fixtures::square(100.0)).unwrap();
    let p = shapemorph::default_pipeline();
    let m = p.morph(&a, &b).unwrap();
    let frame0 = m.frame(0.0);
    assert!(
        frame0.len() < n / 10,
        "{} of {n} vertices kept",
        frame0.len()
    );
    let diag = |v: &[Point]| {
        let r = v
            .iter()
            .fold(shapemorph::kurbo::Rect::from_points(v[0], v[0]), |r, p| {
                r.union_pt(*p)
            });
        r.width().hypot(r.height())
    };
    let tol = p.correspondence.simplify_tolerance * diag(&blob);
    let edges: Vec<Line> = (0..frame0.len())
        .map(|k| Line::new(frame0[k], frame0[(k + 1) % frame0.len()]))
        .collect();
    for (k, q) in blob.iter().enumerate().step_by(7) {
        let d = edges
            .iter()
            .map(|e| e.nearest(*q, 0.0).distance_sq)
            .fold(f64::INFINITY, f64::min)
            .sqrt();
        assert!(
            d <= tol * (1.0 + 1e-9),
            "vertex {k} is {d} from the frame (tolerance {tol})"
        );
    }
    // Every kept vertex is an input vertex (nothing moves).
    for q in &frame0 {
        assert!(
            blob.iter().any(|p| p.distance(*q) < 1e-9),
            "{q:?} is not an input vertex"
        );
    }
    // Below the threshold: every vertex.
    let mut all = p.clone();
    all.correspondence.simplify_above = 0;
    assert!(all.morph(&a, &b).unwrap().frame(0.0).len() >= n);
}

//! Curve frames: `Morph::frame_bezpath` and `ShapeMorph::frame_bezpath` against closed forms.

use shapemorph::kurbo::{Circle, ParamCurve, ParamCurveNearest, PathEl, Point, Shape as _};
use shapemorph::{Contour, Shape};
use shapemorph_fixtures as fixtures;

fn cubics(p: &shapemorph::kurbo::BezPath) -> usize {
    p.elements()
        .iter()
        .filter(|e| matches!(e, PathEl::CurveTo(..)))
        .count()
}

/// The closed form: a circle of radius 50 at t = 0 and tolerance 0.01 is a few
/// cubics within 0.01 of the circle (the frame's 500-odd vertices lie on it).
#[test]
fn a_circle_frame_is_a_few_cubics_on_the_circle() {
    let pipe = shapemorph::default_pipeline();
    let c = Contour::from_bezpath(&Circle::new(Point::ORIGIN, 50.0).to_path(1e-9)).unwrap();
    let morph = pipe.morph(&c, &c).unwrap();
    assert!(morph.vertex_count() > 100);
    let path = morph.frame_bezpath(0.0, 0.01);
    assert!(cubics(&path) <= 8, "{} cubics", cubics(&path));
    for seg in path.segments() {
        for k in 0..=20 {
            let r = seg.eval(f64::from(k) / 20.0).to_vec2().hypot();
            assert!((r - 50.0).abs() <= 0.011, "radius {r}");
        }
    }
    // It starts at the frame's vertex 0.
    assert_eq!(path.elements()[0], PathEl::MoveTo(morph.frame(0.0)[0]));
}

/// A star keeps its corners as on-curve points and its sides straight, and every frame
/// vertex is within the tolerance of the path, in between frames too.
#[test]
fn corners_stay_corners_and_frames_stay_within_the_tolerance() {
    let pipe = shapemorph::default_pipeline();
    let a = Contour::polygon(&fixtures::star(5, 50.0, 20.0)).unwrap();
    let b = Contour::from_bezpath(&fixtures::fish()).unwrap();
    let morph = pipe.morph(&a, &b).unwrap();
    let star = morph.frame_bezpath(0.0, 1e-3);
    let ends: Vec<Point> = star.segments().map(|s| s.end()).collect();
    for q in fixtures::star(5, 50.0, 20.0) {
        assert!(
            ends.iter().any(|e| e.distance(q) < 1e-6),
            "corner {q:?} lost"
        );
    }
    for t in [0.0, 0.3, 0.5, 1.0] {
        let tol = 0.05;
        let path = morph.frame_bezpath(t, tol);
        let frame = morph.frame(t);
        assert!(
            path.segments().count() < frame.len() / 2,
            "t = {t}: no fewer segments"
        );
        for q in &frame {
            let d = path
                .segments()
                .map(|s| s.nearest(*q, 1e-9).distance_sq)
                .fold(f64::INFINITY, f64::min)
                .sqrt();
            assert!(d <= 1.05 * tol, "t = {t}: vertex {q:?} off by {d}");
        }
    }
}

/// A shape's curve frame has one subpath per contour, in frame order, closed ones closed.
#[test]
fn shape_frames_have_a_subpath_per_contour() {
    let pipe = shapemorph::default_pipeline();
    let polys = fixtures::face();
    let s =
        Shape::from_contours(polys.iter().map(|p| Contour::polygon(p).unwrap()).collect()).unwrap();
    let b = Shape::from_bezpath(&fixtures::ring()).unwrap();
    let morph = pipe.morph_shapes(&s, &b).unwrap();
    for t in [0.0, 0.5, 1.0] {
        let path = morph.frame_bezpath(t, 0.01);
        let moves = path
            .elements()
            .iter()
            .filter(|e| matches!(e, PathEl::MoveTo(_)))
            .count();
        let closes = path
            .elements()
            .iter()
            .filter(|e| matches!(e, PathEl::ClosePath))
            .count();
        assert_eq!(moves, morph.contour_count(), "t = {t}");
        assert_eq!(closes, morph.contour_count(), "t = {t}");
        assert!(path.is_finite());
    }
}

/// `correspondence.curve_tolerance` sets the vertex density on curves in input units: the
/// frame's chords keep within it of a circle, and a tenth of the tolerance takes about
/// √10 times the vertices.
#[test]
fn curve_tolerance_sets_the_vertex_density_in_input_units() {
    let c = Contour::from_bezpath(&Circle::new(Point::ORIGIN, 50.0).to_path(1e-9)).unwrap();
    let mut counts = Vec::new();
    for tol in [0.01, 0.001] {
        let mut pipe = shapemorph::default_pipeline();
        pipe.correspondence.curve_tolerance = tol;
        let morph = pipe.morph(&c, &c).unwrap();
        let f = morph.frame(0.0);
        for k in 0..f.len() {
            let mid = f[k].midpoint(f[(k + 1) % f.len()]);
            let sag = 50.0 - mid.to_vec2().hypot();
            assert!(sag <= tol * 1.0001, "{tol}: sagitta {sag}");
        }
        counts.push(f.len() as f64);
    }
    let ratio = counts[1] / counts[0];
    assert!((2.8..3.6).contains(&ratio), "{counts:?}");
    // Out of range is a spec error naming the field.
    let e =
        shapemorph::Pipeline::from_toml("[correspondence]\ncurve_tolerance = -1.0\n").unwrap_err();
    assert_eq!(e.field, "correspondence.curve_tolerance");
}

fn structure(p: &shapemorph::kurbo::BezPath) -> Vec<std::mem::Discriminant<PathEl>> {
    p.elements().iter().map(std::mem::discriminant).collect()
}

/// Frames fitted together share one command structure (an animated SVG interpolates
/// between them instead of stepping), each within the tolerance of its frame's vertices,
/// corners kept; a shape's frames too, contour by contour.
#[test]
fn compatible_frames_share_one_structure_within_the_tolerance() {
    let pipe = shapemorph::default_pipeline();
    let a = Contour::polygon(&fixtures::star(5, 50.0, 20.0)).unwrap();
    let b = Contour::from_bezpath(&fixtures::fish()).unwrap();
    let morph = pipe.morph(&a, &b).unwrap();
    let ts: Vec<f64> = (0..=10).map(|k| f64::from(k) / 10.0).collect();
    let tol = 0.05;
    let paths = morph.frames_bezpath(&ts, tol);
    assert_eq!(paths.len(), ts.len());
    for (p, &t) in paths.iter().zip(&ts) {
        assert_eq!(structure(p), structure(&paths[0]), "t = {t}");
        let frame = morph.frame(t);
        assert_eq!(p.elements()[0], PathEl::MoveTo(frame[0]));
        for q in &frame {
            let d = p
                .segments()
                .map(|s| s.nearest(*q, 1e-9).distance_sq)
                .fold(f64::INFINITY, f64::min)
                .sqrt();
            assert!(d <= 1.01 * tol, "t = {t}: {q:?} off by {d}");
        }
        assert!(p.segments().count() < frame.len() / 2);
    }
    let ends: Vec<Point> = paths[0].segments().map(|s| s.end()).collect();
    for q in fixtures::star(5, 50.0, 20.0) {
        assert!(
            ends.iter().any(|e| e.distance(q) < 1e-9),
            "corner {q:?} lost"
        );
    }
    let s = Shape::from_bezpath(&fixtures::ring()).unwrap();
    let polys = fixtures::face();
    let face =
        Shape::from_contours(polys.iter().map(|p| Contour::polygon(p).unwrap()).collect()).unwrap();
    let sm = pipe.morph_shapes(&face, &s).unwrap();
    let paths = sm.frames_bezpath(&ts, 0.01);
    for p in &paths {
        assert_eq!(structure(p), structure(&paths[0]));
    }
}

/// What the frame methods document for the values they replace: `t` clamped to `[0, 1]`
/// with NaN as 0, and a tolerance that is not a positive finite number as the finest fit.
#[test]
fn non_finite_t_and_tolerances_behave_as_documented() {
    let a = Contour::from_bezpath(&fixtures::fish()).unwrap();
    let b = Contour::polygon(&fixtures::star(5, 50.0, 20.0)).unwrap();
    let m = shapemorph::morph(&a, &b).unwrap();
    assert_eq!(m.frame(f64::NAN), m.frame(0.0));
    assert_eq!(m.frame(f64::NEG_INFINITY), m.frame(0.0));
    assert_eq!(m.frame(7.0), m.frame(1.0));
    let finest = m.frame_bezpath(0.5, 1e-9 * extent(&m.frame(0.5)));
    for tol in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(m.frame_bezpath(0.5, tol), finest, "{tol}");
        assert_eq!(m.frame_bezpath(f64::NAN, tol), m.frame_bezpath(0.0, tol));
    }
    let (sa, sb) = (
        Shape::from_contours(vec![a]).unwrap(),
        Shape::from_contours(vec![b]).unwrap(),
    );
    let sm = shapemorph::default_pipeline()
        .morph_shapes(&sa, &sb)
        .unwrap();
    assert_eq!(sm.frame(f64::NAN), sm.frame(0.0));
    assert_eq!(sm.frame(f64::INFINITY), sm.frame(1.0));
    assert_eq!(sm.frame_bezpath(0.5, f64::NAN), sm.frame_bezpath(0.5, 0.0));
}

fn extent(points: &[shapemorph::kurbo::Point]) -> f64 {
    points
        .iter()
        .fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()))
}

//! Fitting one frame: a polygon or polyline as cubic Béziers, its repeated points dropped.

use kurbo::{BezPath, Point};

use super::compatible::fit_compatible;

/// `points` (a polygon when `closed`, else a polyline) as cubic Béziers that keep within
/// `tolerance` (input units) of every point, starting at `points[0]`; corners (see
/// [`CORNER_TURN`](super::CORNER_TURN)) stay corners, a closed path ends with
/// `ClosePath`. A `tolerance` that is not positive and finite is taken as 1e-9 of the
/// points' extent. Repeated points are dropped; a path of one distinct point is a
/// `MoveTo` (and `ClosePath`).
///
/// ```
/// use shapemorph_core::curves::fit_polyline;
/// use kurbo::{ParamCurve, PathEl, Point};
///
/// let circle: Vec<Point> = (0..400)
///     .map(|k| {
///         let a = std::f64::consts::TAU * k as f64 / 400.0;
///         Point::new(50.0 * a.cos(), 50.0 * a.sin())
///     })
///     .collect();
/// let path = fit_polyline(&circle, true, 0.01);
/// let cubics = path.elements().iter().filter(|e| matches!(e, PathEl::CurveTo(..))).count();
/// assert!(cubics <= 8);
/// for seg in path.segments() {
///     for k in 0..=10 {
///         let r = seg.eval(k as f64 / 10.0).to_vec2().hypot();
///         assert!((r - 50.0).abs() < 0.011);
///     }
/// }
/// ```
#[must_use]
pub fn fit_polyline(points: &[Point], closed: bool, tolerance: f64) -> BezPath {
    let mut path = BezPath::new();
    fit_into(points, closed, tolerance, &mut path);
    path
}

/// The points with repeats dropped (and, when `closed`, a last point equal to the first):
/// the vertices [`fit_polyline`] fits.
///
/// ```
/// use shapemorph_core::curves::distinct_vertices;
/// use kurbo::Point;
/// let (a, b) = (Point::new(0.0, 0.0), Point::new(1.0, 0.0));
/// assert_eq!(distinct_vertices(&[a, a, b, b, a], true), vec![a, b]);
/// assert_eq!(distinct_vertices(&[a, b, a], false), vec![a, b, a]);
/// ```
#[must_use]
pub fn distinct_vertices(points: &[Point], closed: bool) -> Vec<Point> {
    let mut pts: Vec<Point> = Vec::with_capacity(points.len());
    for &p in points {
        if pts.last() != Some(&p) {
            pts.push(p);
        }
    }
    if closed && pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
    pts
}

/// [`fit_polyline`] appended to `path` as one more subpath.
pub fn fit_into(points: &[Point], closed: bool, tolerance: f64, path: &mut BezPath) {
    let pts = distinct_vertices(points, closed);
    let Some(&first) = pts.first() else {
        return;
    };
    if pts.len() == 1 {
        path.move_to(first);
        if closed {
            path.close_path();
        }
        return;
    }
    let fitted = fit_compatible(&[pts], closed, tolerance);
    if let Some(p) = fitted.into_iter().next() {
        path.extend(p);
    }
}

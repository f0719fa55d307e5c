//! Frames as curves: a polygon or polyline frame fitted with cubic Béziers within a
//! tolerance in input units, corners kept as corners.
//!
//! A frame is a dense polygon through corresponding vertices. Between its corners (vertices
//! that turn by more than [`CORNER_TURN`]) the points lie on a smooth curve; each such run
//! is read as the cubic Hermite spline through its points (tangents from the neighbouring
//! chords, by chord length), which follows a smooth outline far closer than the chords
//! do, and that spline is fitted by kurbo's curve fitter ([`kurbo::fit_to_bezpath_opt`]).

use std::ops::Range;

use kurbo::{fit_to_bezpath_opt, BezPath, CurveFitSample, ParamCurveFit, PathEl, Point, Vec2};

/// A frame vertex whose edges turn by more than this (radians, 25°) is a corner: the fit
/// starts and ends a curve there. Frames of smooth outlines turn by a few degrees a vertex
/// at the default sampling density.
pub const CORNER_TURN: f64 = 25.0 * std::f64::consts::PI / 180.0;

/// `points` (a polygon when `closed`, else a polyline) as cubic Béziers that keep within
/// `tolerance` (input units) of the smooth curve through the points, starting at
/// `points[0]`; corners (see [`CORNER_TURN`]) stay corners, a closed path ends with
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

/// [`fit_polyline`] appended to `path` as one more subpath.
pub fn fit_into(points: &[Point], closed: bool, tolerance: f64, path: &mut BezPath) {
    let mut pts: Vec<Point> = Vec::with_capacity(points.len());
    for &p in points {
        if pts.last() != Some(&p) {
            pts.push(p);
        }
    }
    if closed && pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
    let Some(&first) = pts.first() else {
        return;
    };
    let tol = if tolerance.is_finite() && tolerance > 0.0 {
        tolerance
    } else {
        let extent = pts
            .iter()
            .fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
        (1e-9 * extent).max(f64::MIN_POSITIVE)
    };
    let n = pts.len();
    if n == 1 {
        path.move_to(first);
        if closed {
            path.close_path();
        }
        return;
    }
    // Corners; a closed frame without any is one periodic run.
    let turn = |k: usize| -> f64 {
        let (a, b, c) = (pts[(k + n - 1) % n], pts[k], pts[(k + 1) % n]);
        let (u, v) = (b - a, c - b);
        u.cross(v).atan2(u.dot(v)).abs()
    };
    let corners: Vec<usize> = if closed {
        (0..n).filter(|&k| n > 2 && turn(k) > CORNER_TURN).collect()
    } else {
        (1..n - 1).filter(|&k| turn(k) > CORNER_TURN).collect()
    };
    path.move_to(first);
    if closed && corners.is_empty() {
        let mut ring = pts.clone();
        ring.push(first);
        fit_run(&ring, true, tol, path);
        path.close_path();
        return;
    }
    // Runs between breaks, from vertex 0 (a break of its own: the frame's start).
    let mut breaks: Vec<usize> = vec![0];
    breaks.extend(corners.iter().copied().filter(|&k| k != 0));
    let ends: Vec<usize> = if closed {
        breaks.iter().skip(1).copied().chain([n]).collect()
    } else {
        breaks.iter().skip(1).copied().chain([n - 1]).collect()
    };
    for (&a, &b) in breaks.iter().zip(&ends) {
        let run: Vec<Point> = (a..=b).map(|k| pts[k % n]).collect();
        fit_run(&run, false, tol, path);
    }
    if closed {
        path.close_path();
    }
}

/// One run of points (the first already the path's current point) appended as cubics.
fn fit_run(run: &[Point], periodic: bool, tol: f64, path: &mut BezPath) {
    if run.len() == 2 {
        path.line_to(run[1]);
        return;
    }
    let spline = Spline::new(run, periodic);
    if spline.length.is_nan() || spline.length <= 0.0 {
        path.line_to(run[run.len() - 1]);
        return;
    }
    let fitted = fit_to_bezpath_opt(&spline, tol);
    let start = path.elements().len();
    for el in fitted.elements() {
        match el {
            PathEl::MoveTo(_) => {}
            PathEl::ClosePath => {}
            el => path.push(*el),
        }
    }
    // The fit's ends are the run's ends up to rounding: pin them exactly.
    let end = run[run.len() - 1];
    if path.elements().len() == start {
        path.line_to(end);
    } else if let Some(PathEl::CurveTo(_, _, p) | PathEl::QuadTo(_, p) | PathEl::LineTo(p)) =
        path.elements_mut().last_mut()
    {
        *p = end;
    }
    let ok = path.elements()[start..].iter().all(|e| match e {
        PathEl::CurveTo(a, b, c) => a.is_finite() && b.is_finite() && c.is_finite(),
        PathEl::QuadTo(a, b) => a.is_finite() && b.is_finite(),
        PathEl::LineTo(a) => a.is_finite(),
        _ => true,
    });
    if !ok {
        path.truncate(start);
        for p in &run[1..] {
            path.line_to(*p);
        }
    }
}

/// The cubic Hermite spline through some points, parametrised by chord length over
/// `[0, 1]`; tangents are the chord-length-weighted means of the two neighbouring chords'
/// directions (one-sided at the ends of an open run; wrapped when `periodic`, the last
/// point then equal to the first).
struct Spline {
    pts: Vec<Point>,
    tangents: Vec<Vec2>,
    /// Cumulative chord length at every point.
    cum: Vec<f64>,
    length: f64,
}

impl Spline {
    fn new(run: &[Point], periodic: bool) -> Spline {
        let n = run.len();
        let mut cum = Vec::with_capacity(n);
        let mut s = 0.0;
        cum.push(0.0);
        for w in run.windows(2) {
            s += (w[1] - w[0]).hypot();
            cum.push(s);
        }
        let dir = |a: Point, b: Point| {
            let d = b - a;
            let l = d.hypot();
            if l > 0.0 {
                d / l
            } else {
                Vec2::ZERO
            }
        };
        let mean = |a: Vec2, b: Vec2| {
            let m = a + b;
            let l = m.hypot();
            if l > 0.0 {
                m / l
            } else {
                b
            }
        };
        let mut tangents = vec![Vec2::ZERO; n];
        for k in 0..n {
            tangents[k] = if k == 0 || k == n - 1 {
                if periodic {
                    mean(dir(run[n - 2], run[n - 1]), dir(run[0], run[1]))
                } else if k == 0 {
                    dir(run[0], run[1])
                } else {
                    dir(run[n - 2], run[n - 1])
                }
            } else {
                mean(dir(run[k - 1], run[k]), dir(run[k], run[k + 1]))
            };
        }
        Spline {
            pts: run.to_vec(),
            tangents,
            cum,
            length: s,
        }
    }

    /// The point and its derivative with respect to the parameter at `t`.
    fn eval(&self, t: f64) -> (Point, Vec2) {
        let n = self.pts.len();
        let s = t.clamp(0.0, 1.0) * self.length;
        let k = match self.cum.binary_search_by(|c| c.total_cmp(&s)) {
            Ok(k) => k.min(n - 2),
            Err(k) => k.saturating_sub(1).min(n - 2),
        };
        let h = self.cum[k + 1] - self.cum[k];
        if h.is_nan() || h <= 0.0 {
            return (self.pts[k], self.tangents[k] * self.length);
        }
        let u = ((s - self.cum[k]) / h).clamp(0.0, 1.0);
        let (p0, p1) = (self.pts[k].to_vec2(), self.pts[k + 1].to_vec2());
        let (m0, m1) = (self.tangents[k] * h, self.tangents[k + 1] * h);
        let (u2, u3) = (u * u, u * u * u);
        let p = p0 * (2.0 * u3 - 3.0 * u2 + 1.0)
            + m0 * (u3 - 2.0 * u2 + u)
            + p1 * (-2.0 * u3 + 3.0 * u2)
            + m1 * (u3 - u2);
        let d = p0 * (6.0 * u2 - 6.0 * u)
            + m0 * (3.0 * u2 - 4.0 * u + 1.0)
            + p1 * (-6.0 * u2 + 6.0 * u)
            + m1 * (3.0 * u2 - 2.0 * u);
        // d/dt = d/du * du/ds * ds/dt.
        (p.to_point(), d * (self.length / h))
    }
}

impl ParamCurveFit for Spline {
    fn sample_pt_tangent(&self, t: f64, _sign: f64) -> CurveFitSample {
        let (p, tangent) = self.eval(t);
        CurveFitSample { p, tangent }
    }

    fn sample_pt_deriv(&self, t: f64) -> (Point, Vec2) {
        self.eval(t)
    }

    fn break_cusp(&self, _: Range<f64>) -> Option<f64> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use kurbo::{ParamCurve, ParamCurveNearest, Shape};

    fn circle(n: usize, r: f64) -> Vec<Point> {
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                Point::new(r * a.cos(), r * a.sin())
            })
            .collect()
    }

    #[test]
    fn a_square_keeps_its_corners_and_straight_sides() {
        let mut pts = Vec::new();
        let c = [
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Point::new(10.0, 10.0),
            Point::new(0.0, 10.0),
        ];
        for k in 0..4 {
            for j in 0..20 {
                pts.push(c[k].lerp(c[(k + 1) % 4], j as f64 / 20.0));
            }
        }
        let path = fit_polyline(&pts, true, 1e-3);
        // Every corner is an on-curve point of the path.
        let ends: Vec<Point> = path.segments().map(|s| s.end()).collect();
        for q in c {
            assert!(ends.iter().any(|e| e.distance(q) < 1e-9), "{q:?} {ends:?}");
        }
        for seg in path.segments() {
            for k in 0..=8 {
                let p = seg.eval(k as f64 / 8.0);
                let off = [p.x, 10.0 - p.x, p.y, 10.0 - p.y]
                    .into_iter()
                    .map(f64::abs)
                    .fold(f64::INFINITY, f64::min);
                assert!(off < 1e-3, "{p:?}");
            }
        }
        assert!((path.area().abs() - 100.0).abs() < 0.05);
    }

    #[test]
    fn an_open_arc_starts_and_ends_at_its_ends() {
        let arc: Vec<Point> = circle(200, 30.0).into_iter().take(60).collect();
        let path = fit_polyline(&arc, false, 1e-3);
        let segs: Vec<_> = path.segments().collect();
        assert!(segs.len() <= 4, "{}", segs.len());
        assert_eq!(segs[0].start(), arc[0]);
        assert_eq!(segs[segs.len() - 1].end(), arc[59]);
        for seg in &segs {
            let r = seg.eval(0.5).to_vec2().hypot();
            assert!((r - 30.0).abs() < 2e-3);
        }
    }

    #[test]
    fn degenerate_input_gives_a_degenerate_subpath() {
        let p = Point::new(1.0, 2.0);
        let path = fit_polyline(&[p, p, p], true, 0.1);
        assert_eq!(path.elements(), &[PathEl::MoveTo(p), PathEl::ClosePath]);
        assert!(fit_polyline(&[], true, 0.1).elements().is_empty());
        let line = fit_polyline(&[p, Point::new(3.0, 2.0)], false, f64::NAN);
        assert_eq!(line.elements().len(), 2);
    }

    #[test]
    fn the_fit_keeps_within_the_tolerance_of_the_points() {
        let pts = circle(300, 100.0);
        for tol in [1.0, 0.1, 0.001] {
            let path = fit_polyline(&pts, true, tol);
            for q in &pts {
                let d = path
                    .segments()
                    .map(|s| s.nearest(*q, 1e-9).distance_sq)
                    .fold(f64::INFINITY, f64::min)
                    .sqrt();
                assert!(d <= tol * 1.05 + 1e-9, "{tol}: {d}");
            }
        }
    }
}

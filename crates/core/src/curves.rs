//! Frames as curves: a polygon or polyline frame fitted with cubic Béziers within a
//! tolerance in input units, corners kept as corners.
//!
//! A frame is a dense polygon through corresponding vertices. Between its corners (vertices
//! that turn by more than [`CORNER_TURN`]) the points lie on a smooth curve; each such run
//! is read as the cubic Hermite spline through its points (tangents from the neighbouring
//! chords, by chord length), which follows a smooth outline far closer than the chords
//! do, and that spline is fitted by kurbo's curve fitter ([`kurbo::fit_to_bezpath_opt`]).

use std::ops::Range;

use kurbo::{
    fit_to_bezpath_opt, BezPath, CurveFitSample, ParamCurve, ParamCurveDeriv, ParamCurveFit,
    PathEl, Point, Vec2,
};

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
    // kurbo's fitter estimates its error from samples of the spline; the vertices are the
    // measure here, so a fit that strays from one is redone with half the accuracy.
    let mut accuracy = tol;
    let mut fitted = fit_to_bezpath_opt(&spline, accuracy);
    for _ in 0..4 {
        let segs: Vec<kurbo::PathSeg> = fitted.segments().collect();
        let worst = run
            .iter()
            .map(|q| {
                segs.iter()
                    .map(|s| kurbo::ParamCurveNearest::nearest(s, *q, 1e-9 * tol).distance_sq)
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
            .sqrt();
        if worst <= tol {
            break;
        }
        accuracy *= 0.5;
        fitted = fit_to_bezpath_opt(&spline, accuracy);
    }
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

/// Frames of one morph (every frame the same number of vertices, vertex `k` corresponding
/// across frames) as paths of **one command structure**: the same break vertices, and the
/// same commands in the same order in every frame, only the points differing. A browser
/// interpolates an SVG `d` attribute (SMIL, CSS) only between paths of identical structure;
/// fitted one by one, frames would step instead.
///
/// The breaks are vertex 0 (and an open frame's last vertex) and every vertex that is a
/// corner (see [`CORNER_TURN`]) in any frame; between two breaks, a run of vertices is one
/// cubic in every frame (fitted by least squares with its end tangents fixed, Schneider's
/// method), split at its middle vertex until every frame's cubic keeps within `tolerance`
/// (input units) of that frame's vertices; a run of one edge is a line. Frames whose vertex
/// counts differ are fitted one by one ([`fit_polyline`]).
///
/// ```
/// use shapemorph_core::curves::fit_compatible;
/// use kurbo::{PathEl, Point};
///
/// // A circle turning into an ellipse: every frame has the same commands.
/// let frames: Vec<Vec<Point>> = [1.0, 1.5, 2.0]
///     .iter()
///     .map(|&w| {
///         (0..200)
///             .map(|k| {
///                 let a = std::f64::consts::TAU * k as f64 / 200.0;
///                 Point::new(50.0 * w * a.cos(), 50.0 * a.sin())
///             })
///             .collect()
///     })
///     .collect();
/// let paths = fit_compatible(&frames, true, 0.01);
/// let kinds = |p: &kurbo::BezPath| -> Vec<std::mem::Discriminant<PathEl>> {
///     p.elements().iter().map(std::mem::discriminant).collect()
/// };
/// assert!(paths.iter().all(|p| kinds(p) == kinds(&paths[0])));
/// assert!(paths[0].elements().len() < 40);
/// ```
#[must_use]
pub fn fit_compatible(frames: &[Vec<Point>], closed: bool, tolerance: f64) -> Vec<BezPath> {
    let Some(first) = frames.first() else {
        return Vec::new();
    };
    let n = first.len();
    if frames.iter().any(|f| f.len() != n) {
        return frames
            .iter()
            .map(|f| fit_polyline(f, closed, tolerance))
            .collect();
    }
    if n < 3 {
        // A point or one segment, in every frame alike (even where a frame's points meet).
        return frames
            .iter()
            .map(|f| {
                let mut path = BezPath::new();
                if let Some((&p, rest)) = f.split_first() {
                    path.move_to(p);
                    for &q in rest {
                        path.line_to(q);
                    }
                    if closed {
                        path.close_path();
                    }
                }
                path
            })
            .collect();
    }
    let tol = frames
        .iter()
        .map(|f| {
            if tolerance.is_finite() && tolerance > 0.0 {
                tolerance
            } else {
                let extent = f
                    .iter()
                    .fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
                (1e-9 * extent).max(f64::MIN_POSITIVE)
            }
        })
        .fold(f64::INFINITY, f64::min);
    // Corners of any frame.
    let turn = |f: &[Point], k: usize| -> f64 {
        let (a, b, c) = (f[(k + n - 1) % n], f[k], f[(k + 1) % n]);
        let (u, v) = (b - a, c - b);
        if u.hypot2() == 0.0 || v.hypot2() == 0.0 {
            return 0.0;
        }
        u.cross(v).atan2(u.dot(v)).abs()
    };
    let inner = if closed { 0..n } else { 1..n - 1 };
    let corner: Vec<bool> = (0..n)
        .map(|k| inner.contains(&k) && frames.iter().any(|f| turn(f, k) > CORNER_TURN))
        .collect();
    let mut breaks: Vec<usize> = (0..n).filter(|&k| k == 0 || corner[k]).collect();
    breaks.push(if closed { n } else { n - 1 });
    // Runs of vertex indices (the last one of a closed frame ends at n, which is vertex 0).
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for w in breaks.windows(2) {
        split_run(frames, closed, &corner, w[0], w[1], tol, &mut runs);
    }
    frames
        .iter()
        .map(|f| {
            let mut path = BezPath::new();
            path.move_to(f[0]);
            for &(a, b) in &runs {
                let end = f[b % n];
                if b - a == 1 {
                    path.line_to(end);
                } else {
                    let (p1, p2) = fit_cubic(f, closed, &corner, a, b);
                    path.curve_to(p1, p2, end);
                }
            }
            if closed {
                path.close_path();
            }
            path
        })
        .collect()
}

/// Splits the run `a..=b` (vertex indices, `b` up to `n`) at its middle vertex until every
/// frame's cubic fits within `tol`, pushing the runs in order.
fn split_run(
    frames: &[Vec<Point>],
    closed: bool,
    corner: &[bool],
    a: usize,
    b: usize,
    tol: f64,
    out: &mut Vec<(usize, usize)>,
) {
    if b - a <= 1
        || frames.iter().all(|f| {
            let (p1, p2) = fit_cubic(f, closed, corner, a, b);
            cubic_error(f, a, b, p1, p2) <= tol
        })
    {
        out.push((a, b));
        return;
    }
    let m = a + (b - a) / 2;
    split_run(frames, closed, corner, a, m, tol, out);
    split_run(frames, closed, corner, m, b, tol, out);
}

/// The unit tangent of frame `f` at vertex `k` going forward: one-sided at a corner or an
/// open frame's end (`side` -1 takes the incoming edge, +1 the outgoing), else the mean of
/// the two edges' directions.
fn tangent_at(f: &[Point], closed: bool, corner: &[bool], k: usize, side: i32) -> Vec2 {
    let n = f.len();
    let dir = |a: Point, b: Point| {
        let d = b - a;
        let l = d.hypot();
        if l > 0.0 {
            d / l
        } else {
            Vec2::ZERO
        }
    };
    let k = k % n;
    let has_prev = closed || k > 0;
    let has_next = closed || k + 1 < n;
    let incoming = has_prev.then(|| dir(f[(k + n - 1) % n], f[k]));
    let outgoing = has_next.then(|| dir(f[k], f[(k + 1) % n]));
    let one_sided = corner[k] || incoming.is_none() || outgoing.is_none();
    match (incoming, outgoing) {
        (Some(i), Some(o)) if !one_sided => {
            let m = i + o;
            let l = m.hypot();
            if l > 0.0 {
                m / l
            } else {
                o
            }
        }
        (Some(i), Some(o)) => {
            if side < 0 {
                i
            } else {
                o
            }
        }
        (Some(i), None) => i,
        (None, Some(o)) => o,
        (None, None) => Vec2::ZERO,
    }
}

/// Chord-length parameters of the vertices `a..=b` of `f` (indices mod its length).
fn chord_params(f: &[Point], a: usize, b: usize) -> Vec<f64> {
    let n = f.len();
    let mut u = Vec::with_capacity(b - a + 1);
    let mut s = 0.0;
    u.push(0.0);
    for k in a..b {
        s += (f[(k + 1) % n] - f[k % n]).hypot();
        u.push(s);
    }
    if s > 0.0 {
        for x in &mut u {
            *x /= s;
        }
    } else {
        let m = (b - a) as f64;
        for (i, x) in u.iter_mut().enumerate() {
            *x = i as f64 / m;
        }
    }
    u
}

/// The inner control points of the cubic from vertex `a` to vertex `b` of `f` with the end
/// tangents fixed, fitted by least squares to the vertices between (two rounds of Newton
/// reparametrisation); the chord's thirds where the system is singular or turns back.
fn fit_cubic(f: &[Point], closed: bool, corner: &[bool], a: usize, b: usize) -> (Point, Point) {
    let n = f.len();
    let (p0, p3) = (f[a % n], f[b % n]);
    let t0 = tangent_at(f, closed, corner, a, 1);
    let t3 = tangent_at(f, closed, corner, b, -1);
    let chord = (p3 - p0).hypot();
    let fallback = (p0 + t0 * (chord / 3.0), p3 - t3 * (chord / 3.0));
    let mut u = chord_params(f, a, b);
    let mut best = fallback;
    for round in 0..3 {
        let (mut c11, mut c12, mut c22, mut x1, mut x2) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (i, &t) in u.iter().enumerate() {
            let s = 1.0 - t;
            let (b0, b1, b2, b3) = (s * s * s, 3.0 * s * s * t, 3.0 * s * t * t, t * t * t);
            let a1 = t0 * b1;
            let a2 = -t3 * b2;
            let r =
                f[(a + i) % n].to_vec2() - (p0.to_vec2() * (b0 + b1) + p3.to_vec2() * (b2 + b3));
            c11 += a1.dot(a1);
            c12 += a1.dot(a2);
            c22 += a2.dot(a2);
            x1 += r.dot(a1);
            x2 += r.dot(a2);
        }
        let det = c11 * c22 - c12 * c12;
        let (al1, al2) = if det.abs() > 1e-12 * (c11 * c22).abs().max(f64::MIN_POSITIVE) {
            ((x1 * c22 - x2 * c12) / det, (c11 * x2 - c12 * x1) / det)
        } else {
            (chord / 3.0, chord / 3.0)
        };
        let eps = 1e-6 * chord;
        let (al1, al2) = if al1 > eps && al2 > eps && al1.is_finite() && al2.is_finite() {
            (al1, al2)
        } else {
            (chord / 3.0, chord / 3.0)
        };
        best = (p0 + t0 * al1, p3 - t3 * al2);
        if round == 2 {
            break;
        }
        // Newton step on every interior parameter.
        let c = kurbo::CubicBez::new(p0, best.0, best.1, p3);
        let d1 = c.deriv();
        let d2 = d1.deriv();
        for (i, t) in u.iter_mut().enumerate().skip(1) {
            if i + 1 == b - a + 1 {
                break;
            }
            let q = f[(a + i) % n];
            let e = c.eval(*t) - q;
            let v = d1.eval(*t).to_vec2();
            let w = d2.eval(*t).to_vec2();
            let den = v.dot(v) + e.dot(w);
            if den.abs() > 0.0 && den.is_finite() {
                *t = (*t - e.dot(v) / den).clamp(0.0, 1.0);
            }
        }
    }
    if best.0.is_finite() && best.1.is_finite() {
        best
    } else {
        fallback
    }
}

/// The largest distance from the vertices `a..=b` of `f` to the cubic `f[a], p1, p2, f[b]`
/// (each vertex against a fine sampling of the cubic).
fn cubic_error(f: &[Point], a: usize, b: usize, p1: Point, p2: Point) -> f64 {
    let n = f.len();
    let c = kurbo::CubicBez::new(f[a % n], p1, p2, f[b % n]);
    let samples = (4 * (b - a)).clamp(16, 256);
    let pts: Vec<Point> = (0..=samples)
        .map(|k| c.eval(k as f64 / samples as f64))
        .collect();
    (a..=b)
        .map(|k| {
            let q = f[k % n];
            pts.windows(2)
                .map(|w| {
                    let ab = w[1] - w[0];
                    let l2 = ab.hypot2();
                    let t = if l2 > 0.0 {
                        ((q - w[0]).dot(ab) / l2).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    (q - (w[0] + t * ab)).hypot()
                })
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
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
    fn compatible_fits_of_tiny_and_collapsing_contours_keep_one_structure() {
        let kinds = |p: &BezPath| -> Vec<std::mem::Discriminant<PathEl>> {
            p.elements().iter().map(std::mem::discriminant).collect()
        };
        let (a, b) = (Point::new(0.0, 0.0), Point::new(3.0, 1.0));
        for closed in [false, true] {
            for frames in [
                vec![vec![a, b], vec![a, a]],
                vec![vec![a], vec![b]],
                vec![vec![a, b, Point::new(1.0, 5.0)], vec![b, b, b]],
                vec![circle(40, 2.0), vec![a; 40]],
            ] {
                let paths = fit_compatible(&frames, closed, 1e-3);
                assert_eq!(paths.len(), frames.len());
                for p in &paths {
                    assert_eq!(kinds(p), kinds(&paths[0]), "{frames:?}");
                    assert!(p.elements().iter().all(|e| match e {
                        PathEl::MoveTo(q) | PathEl::LineTo(q) => q.is_finite(),
                        PathEl::CurveTo(x, y, z) => x.is_finite() && y.is_finite() && z.is_finite(),
                        _ => true,
                    }));
                }
            }
        }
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

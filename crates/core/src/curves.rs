//! Frames as curves: a polygon or polyline frame fitted with cubic Béziers within a
//! tolerance in input units, corners kept as corners.
//!
//! A frame is a dense polygon through corresponding vertices. Between its corners (vertices
//! that turn by more than [`CORNER_TURN`]) the points lie on a smooth curve; each run of
//! vertices is one cubic fitted by least squares with its end tangents fixed (Schneider's
//! method), each run the longest from its start whose cubic keeps within the tolerance of
//! every vertex. The same fit serves one frame ([`fit_polyline`]) and a set of frames that must
//! share one command structure ([`fit_compatible`]). Its work is bounded (a bisection per
//! cubic). Measured by `eval curves` beside kurbo's optimising fitter run frame by frame, it
//! writes 0.7-1.1 times kurbo's bytes while sharing one structure across frames, and kurbo's
//! fitter can take seconds on a frame whose vertices nearly double back.

use kurbo::{BezPath, ParamCurve, ParamCurveDeriv, ParamCurveNearest, Point, Vec2};

/// A frame vertex whose edges turn by more than this (radians, 25°) is a corner: the fit
/// starts and ends a curve there. Frames of smooth outlines turn by a few degrees a vertex
/// at the default sampling density.
pub const CORNER_TURN: f64 = 25.0 * std::f64::consts::PI / 180.0;

/// `points` (a polygon when `closed`, else a polyline) as cubic Béziers that keep within
/// `tolerance` (input units) of every point, starting at `points[0]`; corners (see
/// [`CORNER_TURN`]) stay corners, a closed path ends with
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

/// Frames of one morph (every frame the same number of vertices, vertex `k` corresponding
/// across frames) as paths of **one command structure**: the same break vertices, and the
/// same commands in the same order in every frame, only the points differing. A browser
/// interpolates an SVG `d` attribute (SMIL, CSS) only between paths of identical structure;
/// fitted one by one, frames would step instead.
///
/// The breaks are vertex 0 (and an open frame's last vertex) and every vertex that is a
/// corner (see [`CORNER_TURN`]) in any frame; between two breaks, runs of vertices are one
/// cubic each in every frame (fitted by least squares with its end tangents fixed,
/// Schneider's method, its two arms then scaled to the least largest error), each run the
/// longest from its start whose cubic keeps within `tolerance` (input units) of every
/// frame's vertices; a run of one edge is a line. Frames whose vertex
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
pub fn fit_compatible<F: AsRef<[Point]>>(
    frames: &[F],
    closed: bool,
    tolerance: f64,
) -> Vec<BezPath> {
    let frames: Vec<&[Point]> = frames.iter().map(AsRef::as_ref).collect();
    let frames = frames.as_slice();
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
    // The fit squares coordinates (Newton steps, distances), which overflow beyond about
    // 1e154 and underflow below 1e-154: far from 1, it runs on the frames scaled by a power of
    // two (exact, and the fit scales with its input), its control points scaled back and its
    // on-curve points the frames' own.
    let extent = frames
        .iter()
        .flat_map(|f| f.iter())
        .fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
    let exp = binary_exponent(extent);
    if extent == 0.0 || !extent.is_finite() || exp.abs() <= FIT_EXPONENT_RANGE {
        return fit_structure(frames, frames, closed, tol, 0);
    }
    let scaled: Vec<Vec<Point>> = frames
        .iter()
        .map(|f| {
            f.iter()
                .map(|&p| Point::new(scale_pow2(p.x, -exp), scale_pow2(p.y, -exp)))
                .collect()
        })
        .collect();
    let scaled: Vec<&[Point]> = scaled.iter().map(Vec::as_slice).collect();
    let tol = scale_pow2(tol, -exp).max(f64::MIN_POSITIVE);
    fit_structure(&scaled, frames, closed, tol, exp)
}

/// Coordinates whose largest magnitude has a binary exponent within this of 0 are fitted as
/// they are (their squares neither overflow nor lose precision to underflow).
const FIT_EXPONENT_RANGE: i32 = 256;

/// The binary exponent `e` of a positive finite `x` (`2^e <= x < 2^(e+1)`), subnormals
/// included; 0 for 0.
fn binary_exponent(x: f64) -> i32 {
    if x == 0.0 || !x.is_finite() {
        return 0;
    }
    let bits = x.abs().to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 {
        // Subnormal: the exponent of its leading bit.
        let mantissa = bits & ((1u64 << 52) - 1);
        -1022 - (mantissa.leading_zeros() as i32 - 11)
    } else {
        biased - 1023
    }
}

/// `x * 2^e`, in two exactly representable steps (each factor a normal power of two), so
/// exact whenever the result is normal; `e` within ±2044.
fn scale_pow2(x: f64, e: i32) -> f64 {
    let pow2 = |k: i32| f64::from_bits(((k + 1023) as u64) << 52);
    let half = e / 2;
    x * pow2(half) * pow2(e - half)
}

/// The fit of [`fit_compatible`] (same-length frames of at least 3 vertices): the structure
/// and control points found on `fit` (the frames scaled by `2^-exp`), the on-curve points
/// taken from `frames`, the control points scaled back by `2^exp` (an endpoint where that
/// overflows).
fn fit_structure(
    fit: &[&[Point]],
    frames: &[&[Point]],
    closed: bool,
    tol: f64,
    exp: i32,
) -> Vec<BezPath> {
    let n = fit[0].len();
    // Corners of any frame.
    let turn = |f: &[Point], k: usize| -> f64 {
        let (a, b, c) = (f[(k + n - 1) % n], f[k], f[(k + 1) % n]);
        crate::geom::turning_angle(b - a, c - b).abs()
    };
    let inner = if closed { 0..n } else { 1..n - 1 };
    let corner: Vec<bool> = (0..n)
        .map(|k| inner.contains(&k) && fit.iter().any(|f| turn(f, k) > CORNER_TURN))
        .collect();
    let mut breaks: Vec<usize> = (0..n).filter(|&k| k == 0 || corner[k]).collect();
    breaks.push(if closed { n } else { n - 1 });
    // Runs of vertex indices (the last one of a closed frame ends at n, which is vertex 0).
    let arcs: Vec<Vec<f64>> = fit.iter().map(|f| prefix_arc(f)).collect();
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let fitted = FitFrames {
        frames: fit,
        arcs: &arcs,
        closed,
        corner: &corner,
    };
    for w in breaks.windows(2) {
        split_run(&fitted, w[0], w[1], tol, &mut runs);
    }
    let unscale = |p: Point, or: Point| {
        if exp == 0 {
            return p;
        }
        let q = Point::new(scale_pow2(p.x, exp), scale_pow2(p.y, exp));
        if q.is_finite() {
            q
        } else {
            or
        }
    };
    fit.iter()
        .zip(frames)
        .zip(&arcs)
        .map(|((f, out), arc)| {
            let mut path = BezPath::new();
            path.move_to(out[0]);
            for &(a, b) in &runs {
                let end = out[b % n];
                if b - a == 1 {
                    path.line_to(end);
                } else {
                    let (p1, p2) = fit_cubic(f, arc, closed, &corner, a, b, 1);
                    path.curve_to(unscale(p1, out[a % n]), unscale(p2, end), end);
                }
            }
            if closed {
                path.close_path();
            }
            path
        })
        .collect()
}

/// [`fit_compatible`] for frames of several contours (`frames[i][k]` is contour `k` of frame
/// `i`, every frame the same contours, `closed[k]` whether contour `k` is closed): each frame
/// one path, contour `k` its subpath `k`, every contour fitted with one structure across
/// the frames.
#[must_use]
pub fn fit_compatible_contours<F: AsRef<[Vec<Point>]>>(
    frames: &[F],
    closed: &[bool],
    tolerance: f64,
) -> Vec<BezPath> {
    let mut out: Vec<BezPath> = frames.iter().map(|_| BezPath::new()).collect();
    for (k, &c) in closed.iter().enumerate() {
        let part: Vec<&[Point]> = frames
            .iter()
            .map(|f| f.as_ref().get(k).map_or(&[][..], Vec::as_slice))
            .collect();
        for (path, sub) in out.iter_mut().zip(fit_compatible(&part, c, tolerance)) {
            path.extend(sub);
        }
    }
    out
}

/// The frames a structure is fitted to: each frame's vertices and prefix arc length, whether
/// they are closed, and which vertices are corners.
#[derive(Clone, Copy, Debug)]
struct FitFrames<'a> {
    frames: &'a [&'a [Point]],
    arcs: &'a [Vec<f64>],
    closed: bool,
    corner: &'a [bool],
}

/// Above this many vertices left in a run, [`split_run`] searches with quick checks.
const DENSE_RUN: usize = 2048;

/// The vertices a quick check of a run looks at.
const QUICK_VERTICES: usize = 64;

/// Cuts the run `a..=b` (vertex indices, `b` up to `n`) into runs that every frame's cubic
/// fits within `tol`, greedily: from each start, the farthest end that fits (found by
/// bisection; one edge always fits, as a line), pushing the runs in order.
fn split_run(fit: &FitFrames<'_>, a: usize, b: usize, tol: f64, out: &mut Vec<(usize, usize)>) {
    let FitFrames {
        frames,
        arcs,
        closed,
        corner,
    } = *fit;
    let check = |s: usize, e: usize, stride: usize| {
        e - s <= 1
            || frames.iter().zip(arcs).all(|(f, arc)| {
                let (p1, p2) = fit_cubic(f, arc, closed, corner, s, e, stride);
                cubic_error(f, arc, s, e, p1, p2, stride) <= tol
            })
    };
    let fits = |s: usize, e: usize| check(s, e, 1);
    let first = out.len();
    let mut s = a;
    while s < b {
        if b - s > DENSE_RUN {
            // A long run of dense vertices: grow the run by doubling and bisect, checking
            // every `stride`-th vertex only (a fit's cost then does not grow with the run),
            // then confirm the run on every vertex, shortening it until it holds.
            let quick = |e: usize| check(s, e, ((e - s) / QUICK_VERTICES).max(1));
            let (mut good, mut bad) = (s + 1, None);
            let mut len = 2;
            while bad.is_none() && good < b {
                let e = (s + len).min(b);
                if quick(e) {
                    good = e;
                } else {
                    bad = Some(e);
                }
                len *= 2;
            }
            if let Some(mut hi) = bad {
                while hi - good > 1 {
                    let m = good + (hi - good) / 2;
                    if quick(m) {
                        good = m;
                    } else {
                        hi = m;
                    }
                }
            }
            while good - s > 1 && !fits(s, good) {
                good = s + (good - s) * 3 / 4;
            }
            out.push((s, good.max(s + 1)));
            s = good.max(s + 1);
            continue;
        }
        if fits(s, b) {
            out.push((s, b));
            break;
        }
        let (mut lo, mut hi) = (s + 1, b);
        while hi - lo > 1 {
            let m = lo + (hi - lo) / 2;
            if fits(s, m) {
                lo = m;
            } else {
                hi = m;
            }
        }
        out.push((s, lo));
        s = lo;
    }
    // A short last run (often one edge, drawn as a line) shares the previous one's length
    // when the two halves of their union both fit.
    let k = out.len();
    if k >= first + 2 {
        let ((s0, e0), (s1, e1)) = (out[k - 2], out[k - 1]);
        if 2 * (e1 - s1) < e0 - s0 {
            let m = s0 + (e1 - s0) / 2;
            if m > s0 && m < e1 && fits(s0, m) && fits(m, e1) {
                out[k - 2] = (s0, m);
                out[k - 1] = (m, e1);
            }
        }
    }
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
    let unit = |v: Vec2, or: Vec2| {
        let l = v.hypot();
        if l > 0.0 && l.is_finite() {
            v / l
        } else {
            or
        }
    };
    let k = k % n;
    let has_prev = closed || k > 0;
    let has_next = closed || k + 1 < n;
    let incoming = has_prev.then(|| dir(f[(k + n - 1) % n], f[k]));
    let outgoing = has_next.then(|| dir(f[k], f[(k + 1) % n]));
    let one_sided = corner[k] || incoming.is_none() || outgoing.is_none();
    // The central tangent at a smooth vertex `j` (both neighbours there), if it is one.
    let central = |j: usize| -> Option<Vec2> {
        let j = j % n;
        let inner = (closed || (j > 0 && j + 1 < n)) && !corner[j];
        inner.then(|| {
            let (i, o) = (dir(f[(j + n - 1) % n], f[j]), dir(f[j], f[(j + 1) % n]));
            unit(i + o, o)
        })
    };
    match (incoming, outgoing) {
        (Some(i), Some(o)) if !one_sided => unit(i + o, o),
        // One-sided (a corner, an open end): the chord's direction turned by as much again
        // as the neighbour's tangent differs from it, which is exact on a circle.
        (Some(i), _) if side < 0 || outgoing.is_none() => match central(k + n - 1) {
            Some(t) => unit(i * 2.0 - t, i),
            None => i,
        },
        (_, Some(o)) => match central(k + 1) {
            Some(t) => unit(o * 2.0 - t, o),
            None => o,
        },
        (Some(i), None) => i,
        (None, None) => Vec2::ZERO,
    }
}

/// Chord-length parameters of the vertices `a..=b` of `f` (indices mod its length), every
/// `stride`-th one and the last, as `(offset from a, parameter)`; `arc` is the frame's
/// prefix arc length (`arc[k]` the length from vertex 0 to vertex `k`, up to `n`).
fn chord_params(arc: &[f64], a: usize, b: usize, stride: usize) -> Vec<(usize, f64)> {
    let total = arc[b] - arc[a];
    let m = b - a;
    let at = |i: usize| {
        if total > 0.0 {
            (arc[a + i] - arc[a]) / total
        } else {
            i as f64 / m as f64
        }
    };
    let mut u: Vec<(usize, f64)> = (0..m).step_by(stride.max(1)).map(|i| (i, at(i))).collect();
    u.push((m, 1.0));
    u
}

/// The prefix arc length of the polygon `f`: `n + 1` entries, the last the closed length.
fn prefix_arc(f: &[Point]) -> Vec<f64> {
    let n = f.len();
    let mut arc = Vec::with_capacity(n + 1);
    let mut s = 0.0;
    arc.push(0.0);
    for k in 0..n {
        s += (f[(k + 1) % n] - f[k]).hypot();
        arc.push(s);
    }
    arc
}

/// The inner control points of the cubic from vertex `a` to vertex `b` of `f` with the end
/// tangents fixed, fitted by least squares to the vertices between (two rounds of Newton
/// reparametrisation); the chord's thirds where the system is singular or turns back.
fn fit_cubic(
    f: &[Point],
    arc: &[f64],
    closed: bool,
    corner: &[bool],
    a: usize,
    b: usize,
    stride: usize,
) -> (Point, Point) {
    let n = f.len();
    let (p0, p3) = (f[a % n], f[b % n]);
    let t0 = tangent_at(f, closed, corner, a, 1);
    let t3 = tangent_at(f, closed, corner, b, -1);
    let chord = (p3 - p0).hypot();
    let fallback = (p0 + t0 * (chord / 3.0), p3 - t3 * (chord / 3.0));
    let mut u = chord_params(arc, a, b, stride);
    let mut best = fallback;
    for round in 0..3 {
        let (mut c11, mut c12, mut c22, mut x1, mut x2) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for &(i, t) in &u {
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
        let last = u.len() - 1;
        for (i, t) in u[1..last].iter_mut() {
            if let Some(next) = newton_step(&c, &d1, &d2, f[(a + *i) % n], *t) {
                *t = next;
            }
        }
    }
    if !(best.0.is_finite() && best.1.is_finite()) {
        return fallback;
    }
    // Least squares spreads the error; the tolerance bounds the largest. Scale the two
    // control arms together (golden section) to the least largest error, measured on at most
    // a few hundred of the vertices (the caller checks the result on all of them).
    let golden_stride = stride.max((b - a) / QUICK_VERTICES);
    let (a1, a2) = (best.0 - p0, best.1 - p3);
    let at = |s: f64| (p0 + a1 * s, p3 + a2 * s);
    let err = |s: f64| {
        let (q1, q2) = at(s);
        cubic_error(f, arc, a, b, q1, q2, golden_stride)
    };
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (0.8, 1.2);
    let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut e1, mut e2) = (err(x1), err(x2));
    for _ in 0..12 {
        if e1 <= e2 {
            hi = x2;
            x2 = x1;
            e2 = e1;
            x1 = hi - g * (hi - lo);
            e1 = err(x1);
        } else {
            lo = x1;
            x1 = x2;
            e1 = e2;
            x2 = lo + g * (hi - lo);
            e2 = err(x2);
        }
    }
    let (s, e) = if e1 <= e2 { (x1, e1) } else { (x2, e2) };
    if e <= err(1.0) {
        at(s)
    } else {
        best
    }
}

/// The largest distance between the polygon `a..=b` of `f` and the cubic `f[a], p1, p2,
/// f[b]`: from each vertex to the cubic (projected by Newton's method from its chord-length
/// parameter, the vertices running along the cubic in order; the nearer of that and the
/// cubic's ends), and from the cubic's point halfway between two consecutive vertices'
/// parameters to their edge, where a curve bows away from a long edge. With `stride` over 1,
/// only every `stride`-th vertex (and the last), and no edges: the quick check of a search.
fn cubic_error(
    f: &[Point],
    arc: &[f64],
    a: usize,
    b: usize,
    p1: Point,
    p2: Point,
    stride: usize,
) -> f64 {
    let n = f.len();
    let c = kurbo::CubicBez::new(f[a % n], p1, p2, f[b % n]);
    let d1 = c.deriv();
    let d2 = d1.deriv();
    let u = chord_params(arc, a, b, stride);
    let mut worst = 0.0f64;
    let mut prev: Option<f64> = None;
    for &(i, u0) in &u {
        let q = f[(a + i) % n];
        let mut t = u0;
        for _ in 0..4 {
            let Some(next) = newton_step(&c, &d1, &d2, q, t) else {
                break;
            };
            t = next;
        }
        let d = (c.eval(t) - q)
            .hypot()
            .min((c.p0 - q).hypot())
            .min((c.p3 - q).hypot());
        worst = worst.max(d);
        if let Some(tp) = prev.filter(|_| stride <= 1) {
            let k = a + i - 1;
            let edge = kurbo::Line::new(f[k % n], q);
            let mid = c.eval(0.5 * (tp + t.max(tp)));
            let off = edge.nearest(mid, 0.0).distance_sq.sqrt();
            worst = worst.max(off - sagitta(f, k));
        }
        prev = Some(t);
    }
    worst
}

/// How far a smooth curve through the vertices may bow away from the edge `k -> k + 1` of
/// the closed or open polygon `f`: the sagitta `l θ / 8` of an arc whose chord is the edge
/// and which turns by the mean `θ` of the turns at the edge's two ends, as the chords of a
/// densely sampled curve do; none for an edge over twice as long as one of its neighbours
/// (a straight stretch of the outline, which the curve keeps to).
fn sagitta(f: &[Point], k: usize) -> f64 {
    let n = f.len();
    if n < 4 {
        return 0.0;
    }
    let at = |j: usize| f[j % n];
    let (p0, p1, p2, p3) = (at(k + n - 1), at(k), at(k + 1), at(k + 2));
    let (u, v, w) = (p1 - p0, p2 - p1, p3 - p2);
    let l = v.hypot();
    if l > 2.0 * u.hypot().min(w.hypot()) {
        return 0.0;
    }
    let angle = |a: Vec2, b: Vec2| crate::geom::turning_angle(a, b).abs();
    l * 0.5 * (angle(u, v) + angle(v, w)) / 8.0
}

/// One Newton step from parameter `t` toward the point of the cubic `c` nearest `q` (`d1`,
/// `d2` its derivatives), clamped to `[0, 1]`; `None` where the step is undefined.
fn newton_step(
    c: &kurbo::CubicBez,
    d1: &kurbo::QuadBez,
    d2: &kurbo::Line,
    q: Point,
    t: f64,
) -> Option<f64> {
    let e = c.eval(t) - q;
    let v = d1.eval(t).to_vec2();
    let w = d2.eval(t).to_vec2();
    let den = v.dot(v) + e.dot(w);
    (den.abs() > 0.0 && den.is_finite()).then(|| (t - e.dot(v) / den).clamp(0.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use kurbo::{ParamCurveNearest, PathEl, Shape};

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
            assert!(
                (r - 30.0).abs() < 2e-3,
                "radius {r} of {} segments",
                segs.len()
            );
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
    fn fits_far_from_unit_scale_are_the_unit_fit_scaled_exactly() {
        // The fit scales with its input: at 2^±600 (where squares of coordinates overflow or
        // underflow) it is the fit at unit scale with every point scaled by the same power of
        // two, bit for bit.
        let wavy: Vec<Point> = (0..300)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 300.0;
                let r = 1.0 + 0.2 * (5.0 * a).sin();
                Point::new(r * a.cos(), r * a.sin())
            })
            .collect();
        let square =
            [(0.0, 0.0), (1.5, 0.0), (1.5, 1.5), (0.0, 1.5)].map(|(x, y)| Point::new(x, y));
        for closed in [true, false] {
            let frames = vec![
                wavy.clone(),
                wavy.iter().map(|p| Point::new(p.x * 1.3, p.y)).collect(),
            ];
            let unit = fit_compatible(&frames, closed, 1e-3);
            for e in [600, -600, 1000, -1060] {
                let s = |p: Point| Point::new(scale_pow2(p.x, e), scale_pow2(p.y, e));
                let big: Vec<Vec<Point>> = frames
                    .iter()
                    .map(|f| f.iter().map(|&p| s(p)).collect())
                    .collect();
                let fitted = fit_compatible(&big, closed, scale_pow2(1e-3, e));
                assert_eq!(fitted.len(), unit.len());
                for (f, u) in fitted.iter().zip(&unit) {
                    assert!(f.is_finite(), "{e}");
                    if e > -1000 {
                        let want: Vec<PathEl> = u
                            .elements()
                            .iter()
                            .map(|&el| match el {
                                PathEl::MoveTo(p) => PathEl::MoveTo(s(p)),
                                PathEl::LineTo(p) => PathEl::LineTo(s(p)),
                                PathEl::CurveTo(a, b, c) => PathEl::CurveTo(s(a), s(b), s(c)),
                                other => other,
                            })
                            .collect();
                        assert_eq!(f.elements(), &want[..], "{e} {closed}");
                    } else {
                        // Near the smallest doubles, points are rounded to subnormals: the
                        // same structure, the control points near the scaled ones.
                        assert_eq!(f.elements().len(), u.elements().len(), "{e}");
                    }
                }
            }
            let polyline = fit_polyline(
                &square.map(|p| (p.to_vec2() * 1e300).to_point()),
                closed,
                1e290,
            );
            assert!(polyline.is_finite());
            assert_eq!(polyline.elements()[0], PathEl::MoveTo(Point::ZERO));
        }
        assert_eq!(binary_exponent(1.0), 0);
        assert_eq!(binary_exponent(f64::MAX), 1023);
        assert_eq!(binary_exponent(f64::MIN_POSITIVE), -1022);
        assert_eq!(binary_exponent(f64::from_bits(1)), -1074);
        assert_eq!(binary_exponent(f64::from_bits(3)), -1073);
        assert_eq!(scale_pow2(f64::from_bits(1), 1074), 1.0);
        assert_eq!(scale_pow2(1.0, 1023), f64::MAX / (2.0 - f64::EPSILON));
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
                    assert!(p.is_finite());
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

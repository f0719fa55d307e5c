//! The fit of a run of vertices: the greedy split into runs, end tangents, chord-length
//! parameters, the least-squares cubic with fixed tangents, and its error.

use kurbo::{ParamCurve, ParamCurveDeriv, ParamCurveNearest, Point, Vec2};

/// The frames a structure is fitted to: each frame's vertices and prefix arc length, whether
/// they are closed, and which vertices are corners.
#[derive(Clone, Copy, Debug)]
pub(super) struct FitFrames<'a> {
    pub(super) frames: &'a [&'a [Point]],
    pub(super) arcs: &'a [Vec<f64>],
    pub(super) closed: bool,
    pub(super) corner: &'a [bool],
}

/// Above this many vertices left in a run, [`split_run`] searches with quick checks.
const DENSE_RUN: usize = 2048;

/// The vertices a quick check of a run looks at.
const QUICK_VERTICES: usize = 64;

/// Cuts the run `a..=b` (vertex indices, `b` up to `n`) into runs that every frame's cubic
/// fits within `tol`, greedily: from each start, the farthest end that fits (found by
/// bisection; one edge always fits, as a line), pushing the runs in order.
pub(super) fn split_run(
    fit: &FitFrames<'_>,
    a: usize,
    b: usize,
    tol: f64,
    out: &mut Vec<(usize, usize)>,
) {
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
    let dir = crate::geom::direction;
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
pub(super) fn prefix_arc(f: &[Point]) -> Vec<f64> {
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
pub(super) fn fit_cubic(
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

//! Measures of one segment: its points, arc length (without overflow), unit-size copy, and
//! the parameters of a curve's inflections and cusps.

use kurbo::{
    CubicBez, Line, ParamCurve, ParamCurveArclen, ParamCurveDeriv, PathSeg, Point, QuadBez,
};

use super::ARCLEN_ACCURACY;

pub(super) fn seg_points(s: &PathSeg) -> Vec<Point> {
    match *s {
        PathSeg::Line(l) => vec![l.p0, l.p1],
        PathSeg::Quad(q) => vec![q.p0, q.p1, q.p2],
        PathSeg::Cubic(c) => vec![c.p0, c.p1, c.p2, c.p3],
    }
}

pub(super) fn set_end(s: &mut PathSeg, p: Point) {
    match s {
        PathSeg::Line(l) => l.p1 = p,
        PathSeg::Quad(q) => q.p2 = p,
        PathSeg::Cubic(c) => c.p3 = p,
    }
}

/// Arc length of a segment, with relative accuracy [`ARCLEN_ACCURACY`].
pub(crate) fn seg_len(s: &PathSeg) -> f64 {
    if let PathSeg::Line(l) = s {
        // What `seg_arclen` gives a line, without the scale.
        return dist(l.p0, l.p1);
    }
    let scale = chord_scale(&seg_points(s));
    seg_arclen(s, scale * ARCLEN_ACCURACY)
}

/// Arc length of a segment to `accuracy` (input units). Lines use `f64::hypot`; curves are
/// measured on their unit-size copy ([`unit_seg`]) and scaled back, so coordinates of 1e300
/// or 1e-300 neither overflow nor underflow (kurbo's lengths square the coordinates).
pub(crate) fn seg_arclen(s: &PathSeg, accuracy: f64) -> f64 {
    match s {
        PathSeg::Line(l) => dist(l.p0, l.p1),
        _ => {
            let (unit, k) = unit_seg(s);
            if k > 0.0 {
                k * unit.arclen(accuracy / k)
            } else {
                0.0
            }
        }
    }
}

/// The segment moved to start at the origin and divided by its extent `k` (the largest
/// coordinate difference from its start), and `k`. Arc-length parameters, inflections and
/// cusps are the same on the copy (a similarity), and its coordinates are at most 1 in size.
/// `k` is 0 for a segment whose points all coincide (the copy is then the segment itself).
pub(crate) fn unit_seg(s: &PathSeg) -> (PathSeg, f64) {
    let pts = seg_points(s);
    let o = pts[0];
    let k = pts
        .iter()
        .map(|p| (p.x - o.x).abs().max((p.y - o.y).abs()))
        .fold(0.0, f64::max);
    if !(k > 0.0 && k.is_finite()) {
        return (*s, k);
    }
    (map_seg(s, |p| scaled(p, o, k)), k)
}

pub(super) fn map_seg(s: &PathSeg, f: impl Fn(Point) -> Point) -> PathSeg {
    match *s {
        PathSeg::Line(l) => PathSeg::Line(Line::new(f(l.p0), f(l.p1))),
        PathSeg::Quad(q) => PathSeg::Quad(QuadBez::new(f(q.p0), f(q.p1), f(q.p2))),
        PathSeg::Cubic(c) => PathSeg::Cubic(CubicBez::new(f(c.p0), f(c.p1), f(c.p2), f(c.p3))),
    }
}

/// `(p - o) / k` by components (kurbo divides by multiplying with `1 / k`, which overflows
/// for a subnormal `k`).
pub(super) fn scaled(p: Point, o: Point, k: f64) -> Point {
    Point::new((p.x - o.x) / k, (p.y - o.y) / k)
}

/// Distance without overflow or underflow of the squares (kurbo's `distance` squares).
/// Whether every point of `s` (ends and control points) is its start.
pub(super) fn seg_is_point(s: &PathSeg) -> bool {
    match *s {
        PathSeg::Line(l) => l.p1 == l.p0,
        PathSeg::Quad(q) => q.p1 == q.p0 && q.p2 == q.p0,
        PathSeg::Cubic(c) => c.p1 == c.p0 && c.p2 == c.p0 && c.p3 == c.p0,
    }
}

pub(super) fn dist(a: Point, b: Point) -> f64 {
    (a.x - b.x).hypot(a.y - b.y)
}

fn chord_scale(p: &[Point]) -> f64 {
    p.windows(2).map(|w| dist(w[0], w[1])).sum::<f64>()
}

/// Parameters of a cubic's inflections and cusps in (0, 1), sorted.
pub(crate) fn cubic_special_params(c: &CubicBez) -> Vec<f64> {
    // On the unit-size copy: the tests below square and cube coordinates.
    let c = &match unit_seg(&PathSeg::Cubic(*c)) {
        (PathSeg::Cubic(u), k) if k > 0.0 => u,
        _ => *c,
    };
    let mut ts: Vec<f64> = c.inflections().into_iter().collect();
    // A cusp: the derivative vanishes. Solve x'(t) = 0 and keep roots where y'(t) also vanishes.
    let d = c.deriv();
    let scale = chord_scale(&[c.p0, c.p1, c.p2, c.p3]).max(f64::MIN_POSITIVE);
    for t in quad_roots_x(&d) {
        if t > 0.0 && t < 1.0 && d.eval(t).to_vec2().hypot() <= 1e-9 * scale {
            ts.push(t);
        }
    }
    ts.retain(|t| *t > 1e-9 && *t < 1.0 - 1e-9);
    ts.sort_by(f64::total_cmp);
    ts.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    ts
}

/// Parameters of a quadratic's cusp (its derivative vanishes) in (0, 1).
pub(crate) fn quad_special_params(q: &QuadBez) -> Vec<f64> {
    let q = &match unit_seg(&PathSeg::Quad(*q)) {
        (PathSeg::Quad(u), k) if k > 0.0 => u,
        _ => *q,
    };
    let d = q.deriv();
    let scale = chord_scale(&[q.p0, q.p1, q.p2]).max(f64::MIN_POSITIVE);
    // d(t) = a + t (b - a); minimise |d(t)|.
    let a = d.p0.to_vec2();
    let b = d.p1.to_vec2();
    let ab = b - a;
    let den = ab.hypot2();
    if den == 0.0 {
        return vec![];
    }
    let t = -a.dot(ab) / den;
    if t > 1e-9 && t < 1.0 - 1e-9 && d.eval(t).to_vec2().hypot() <= 1e-9 * scale {
        vec![t]
    } else {
        vec![]
    }
}

fn quad_roots_x(d: &QuadBez) -> Vec<f64> {
    // Bernstein to power basis of x(t).
    let (p0, p1, p2) = (d.p0.x, d.p1.x, d.p2.x);
    let a = p0 - 2.0 * p1 + p2;
    let b = 2.0 * (p1 - p0);
    let c = p0;
    kurbo::common::solve_quadratic(c, b, a)
        .into_iter()
        .collect()
}

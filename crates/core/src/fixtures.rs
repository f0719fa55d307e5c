//! Hand-drawn test shapes shared by the tests and benchmarks of every crate, plus a small
//! deterministic random generator for property sweeps. Coordinates are in an arbitrary unit
//! space of about 100 across.

use std::f64::consts::TAU;

use kurbo::{Affine, BezPath, ParamCurve, Point, Shape};

/// A tiny deterministic pseudo-random generator (PCG-style LCG), so sweeps are reproducible
/// without a dependency.
#[derive(Clone, Debug)]
pub struct Lcg(pub u64);

impl Lcg {
    /// Next value, uniform in `[0, 1)`.
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Next value, uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// Next integer, uniform in `[lo, hi)`.
    pub fn below(&mut self, lo: usize, hi: usize) -> usize {
        lo + ((hi - lo) as f64 * self.next_f64()) as usize % (hi - lo).max(1)
    }
}

/// An axis-aligned square with corner `(0, 0)`, counter-clockwise in the shoelace sense.
#[must_use]
pub fn square(size: f64) -> Vec<Point> {
    vec![
        Point::new(0.0, 0.0),
        Point::new(size, 0.0),
        Point::new(size, size),
        Point::new(0.0, size),
    ]
}

/// A regular star of `points` tips (2 * points vertices), outer radius `r_out`, inner `r_in`,
/// centred on the origin, first tip on the +x axis.
#[must_use]
pub fn star(points: usize, r_out: f64, r_in: f64) -> Vec<Point> {
    (0..2 * points)
        .map(|k| {
            let a = TAU * k as f64 / (2 * points) as f64;
            let r = if k % 2 == 0 { r_out } else { r_in };
            Point::new(r * a.cos(), r * a.sin())
        })
        .collect()
}

/// An L: 6 vertices, one of them concave.
#[must_use]
pub fn l_shape() -> Vec<Point> {
    vec![
        Point::new(0.0, 0.0),
        Point::new(60.0, 0.0),
        Point::new(60.0, 25.0),
        Point::new(25.0, 25.0),
        Point::new(25.0, 100.0),
        Point::new(0.0, 100.0),
    ]
}

/// A plus-shaped cross: 12 vertices, 4 of them concave.
#[must_use]
pub fn cross() -> Vec<Point> {
    let (a, b) = (35.0, 65.0);
    vec![
        Point::new(a, 0.0),
        Point::new(b, 0.0),
        Point::new(b, a),
        Point::new(100.0, a),
        Point::new(100.0, b),
        Point::new(b, b),
        Point::new(b, 100.0),
        Point::new(a, 100.0),
        Point::new(a, b),
        Point::new(0.0, b),
        Point::new(0.0, a),
        Point::new(a, a),
    ]
}

/// A 100 x 60 rectangle whose corner at `(100, 60)` is rounded by one wide cubic (radius 30).
/// Three sharp corners remain.
#[must_use]
pub fn rounded_rect() -> BezPath {
    let mut p = BezPath::new();
    p.move_to((0.0, 0.0));
    p.line_to((100.0, 0.0));
    p.line_to((100.0, 30.0));
    // Quarter circle of radius 30 centred on (70, 30), as one cubic.
    let k = 0.5522847498 * 30.0;
    p.curve_to((100.0, 30.0 + k), (70.0 + k, 60.0), (70.0, 60.0));
    p.line_to((0.0, 60.0));
    p.close_path();
    p
}

/// kurbo's Bézier circle of radius `r` centred on the origin.
#[must_use]
pub fn circle(r: f64) -> BezPath {
    kurbo::Circle::new((0.0, 0.0), r).to_path(1e-9)
}

/// A fish: a body of cubics with a forked tail (two sharp corners at the tail tips, one at
/// the fork, a pointed mouth).
#[must_use]
pub fn fish() -> BezPath {
    let mut p = BezPath::new();
    p.move_to((0.0, 50.0)); // mouth
    p.curve_to((20.0, 20.0), (55.0, 18.0), (75.0, 42.0));
    p.line_to((100.0, 20.0)); // upper tail tip
    p.curve_to((95.0, 38.0), (92.0, 45.0), (88.0, 50.0)); // fork
    p.curve_to((92.0, 55.0), (95.0, 62.0), (100.0, 80.0)); // lower tail tip
    p.line_to((75.0, 58.0));
    p.curve_to((55.0, 82.0), (20.0, 80.0), (0.0, 50.0));
    p.close_path();
    p
}

/// A leaf: two cubics meeting at a sharp tip and a sharp stem end.
#[must_use]
pub fn leaf() -> BezPath {
    let mut p = BezPath::new();
    p.move_to((0.0, 50.0));
    p.curve_to((25.0, 0.0), (75.0, 0.0), (100.0, 50.0));
    p.curve_to((75.0, 100.0), (25.0, 100.0), (0.0, 50.0));
    p.close_path();
    p
}

/// A kidney bean: one smooth closed curve of four cubics with a concave side.
#[must_use]
pub fn bean() -> BezPath {
    let mut p = BezPath::new();
    p.move_to((10.0, 30.0));
    p.curve_to((20.0, 0.0), (80.0, 0.0), (90.0, 30.0));
    p.curve_to((100.0, 60.0), (80.0, 80.0), (65.0, 70.0));
    p.curve_to((55.0, 62.0), (45.0, 62.0), (35.0, 70.0));
    p.curve_to((20.0, 80.0), (0.0, 60.0), (10.0, 30.0));
    p.close_path();
    p
}

/// A simple four-legged animal silhouette (polygon): head, two ears, four legs, a tail.
#[must_use]
pub fn animal() -> Vec<Point> {
    [
        (10.0, 20.0),
        (14.0, 8.0),
        (18.0, 16.0),
        (22.0, 8.0),
        (26.0, 20.0),
        (30.0, 28.0),
        (80.0, 28.0),
        (96.0, 14.0),
        (90.0, 30.0),
        (88.0, 60.0),
        (82.0, 60.0),
        (80.0, 42.0),
        (70.0, 42.0),
        (68.0, 60.0),
        (62.0, 60.0),
        (60.0, 42.0),
        (44.0, 42.0),
        (42.0, 60.0),
        (36.0, 60.0),
        (34.0, 42.0),
        (26.0, 42.0),
        (24.0, 60.0),
        (18.0, 60.0),
        (18.0, 36.0),
        (8.0, 32.0),
    ]
    .iter()
    .map(|&(x, y)| Point::new(x, y))
    .collect()
}

/// Every named fixture as a path, sorted by name: `(name, path)`.
#[must_use]
pub fn all() -> Vec<(&'static str, BezPath)> {
    vec![
        ("animal", polygon_to_path(&animal())),
        ("bean", bean()),
        ("circle", circle(50.0)),
        ("cross", polygon_to_path(&cross())),
        ("fish", fish()),
        ("l_shape", polygon_to_path(&l_shape())),
        ("leaf", leaf()),
        ("rounded_rect", rounded_rect()),
        ("square", polygon_to_path(&square(100.0))),
        ("star", polygon_to_path(&star(5, 50.0, 20.0))),
    ]
}

/// A closed polygon as a path.
#[must_use]
pub fn polygon_to_path(points: &[Point]) -> BezPath {
    crate::polygon_path(points, true)
}

/// A random star-shaped polygon: `n` vertices at increasing angles with radii in
/// `[0.5, 1.0] * size`.
#[must_use]
pub fn random_polygon(rng: &mut Lcg, n: usize, size: f64) -> Vec<Point> {
    let mut angles: Vec<f64> = (0..n).map(|_| rng.range(0.0, TAU)).collect();
    angles.sort_by(f64::total_cmp);
    angles
        .iter()
        .map(|a| {
            let r = size * rng.range(0.5, 1.0);
            Point::new(r * a.cos(), r * a.sin())
        })
        .collect()
}

/// A random similarity: rotation in `[0, 2π)`, scale in `[0.3, 3]`, translation up to 500.
#[must_use]
pub fn random_similarity(rng: &mut Lcg) -> Affine {
    Affine::translate((rng.range(-500.0, 500.0), rng.range(-500.0, 500.0)))
        * Affine::rotate(rng.range(0.0, TAU))
        * Affine::scale(rng.range(0.3, 3.0))
}

/// The polygon with its start moved to vertex `k`.
#[must_use]
pub fn rotate_start(points: &[Point], k: usize) -> Vec<Point> {
    let k = k % points.len().max(1);
    points[k..].iter().chain(&points[..k]).copied().collect()
}

/// The closed path with its start moved to segment `k` (the same outline, another start).
#[must_use]
pub fn rotate_path_start(path: &BezPath, k: usize) -> BezPath {
    let segs: Vec<kurbo::PathSeg> = path.segments().collect();
    if segs.is_empty() {
        return path.clone();
    }
    let k = k % segs.len();
    let mut out = BezPath::new();
    out.move_to(segs[k].start());
    for s in segs[k..].iter().chain(&segs[..k]) {
        match s {
            kurbo::PathSeg::Line(l) => out.line_to(l.p1),
            kurbo::PathSeg::Quad(q) => out.quad_to(q.p1, q.p2),
            kurbo::PathSeg::Cubic(c) => out.curve_to(c.p1, c.p2, c.p3),
        }
    }
    out.close_path();
    out
}

/// The polygon with `extra` evenly spaced vertices inserted on every `every`-th edge (the same
/// shape, unevenly spaced vertices).
#[must_use]
pub fn subdivide_edges(points: &[Point], every: usize, extra: usize) -> Vec<Point> {
    let n = points.len();
    let mut out = Vec::new();
    for i in 0..n {
        let a = points[i];
        let b = points[(i + 1) % n];
        out.push(a);
        if every > 0 && i % every == 0 {
            for k in 1..=extra {
                out.push(a.lerp(b, k as f64 / (extra + 1) as f64));
            }
        }
    }
    out
}

/// A circle of radius `r` about `centre` as a polygon of `n` vertices, counter-clockwise in
/// the shoelace sense when `ccw`, clockwise otherwise.
#[must_use]
pub fn circle_polygon(centre: Point, r: f64, n: usize, ccw: bool) -> Vec<Point> {
    let mut v: Vec<Point> = (0..n)
        .map(|k| {
            let a = TAU * k as f64 / n as f64;
            Point::new(centre.x + r * a.cos(), centre.y + r * a.sin())
        })
        .collect();
    if !ccw {
        v[1..].reverse();
    }
    v
}

/// A compound path of closed polygons.
#[must_use]
pub fn compound(polygons: &[Vec<Point>]) -> BezPath {
    let mut p = BezPath::new();
    for poly in polygons {
        p.extend(polygon_to_path(poly));
    }
    p
}

/// A ring: an outer circle of radius 50 and a hole of radius 25 running the other way,
/// about the origin (cubic Béziers).
#[must_use]
pub fn ring() -> BezPath {
    let mut p = circle(50.0);
    p.extend(circle(25.0).reverse_subpaths());
    p
}

/// An "8": a tall rounded outline (a polygon, 100 high) with a smaller hole above a larger one
/// (so that no rotation maps it onto itself), holes running against the outline.
#[must_use]
pub fn figure_eight() -> Vec<Vec<Point>> {
    // Outline: two overlapping discs (radii 28 above, 32 below) joined at a waist.
    let mut outline = Vec::new();
    let n = 48;
    for k in 0..n {
        let a = TAU * k as f64 / n as f64;
        let (s, c) = a.sin_cos();
        let (cy, r) = if s < 0.0 { (-22.0, 28.0) } else { (20.0, 32.0) };
        let waist = 1.0 - 0.18 * (1.0 - s.abs()).powi(3);
        outline.push(Point::new(r * c * waist, cy + r * s));
    }
    vec![
        outline,
        circle_polygon(Point::new(0.0, -24.0), 12.0, 24, false),
        circle_polygon(Point::new(0.0, 22.0), 16.0, 24, false),
    ]
}

/// A "B": an outline with two bowls and a hole in each (the lower one larger).
#[must_use]
pub fn letter_b() -> Vec<Vec<Point>> {
    let outline = vec![
        Point::new(0.0, 0.0),
        Point::new(0.0, 100.0),
        Point::new(45.0, 100.0),
        Point::new(62.0, 92.0),
        Point::new(68.0, 77.0),
        Point::new(62.0, 60.0),
        Point::new(52.0, 53.0),
        Point::new(66.0, 46.0),
        Point::new(72.0, 28.0),
        Point::new(66.0, 10.0),
        Point::new(48.0, 0.0),
    ];
    let upper = vec![
        Point::new(16.0, 60.0),
        Point::new(42.0, 60.0),
        Point::new(51.0, 70.0),
        Point::new(51.0, 80.0),
        Point::new(42.0, 87.0),
        Point::new(16.0, 87.0),
    ];
    let lower = vec![
        Point::new(16.0, 13.0),
        Point::new(45.0, 13.0),
        Point::new(55.0, 22.0),
        Point::new(55.0, 36.0),
        Point::new(45.0, 45.0),
        Point::new(16.0, 45.0),
    ];
    vec![outline, upper, lower]
}

/// A "P": an outline with one bowl and its hole.
#[must_use]
pub fn letter_p() -> Vec<Vec<Point>> {
    let outline = vec![
        Point::new(0.0, 0.0),
        Point::new(0.0, 100.0),
        Point::new(45.0, 100.0),
        Point::new(64.0, 90.0),
        Point::new(70.0, 72.0),
        Point::new(64.0, 54.0),
        Point::new(45.0, 44.0),
        Point::new(16.0, 44.0),
        Point::new(16.0, 0.0),
    ];
    let hole = vec![
        Point::new(16.0, 58.0),
        Point::new(42.0, 58.0),
        Point::new(53.0, 66.0),
        Point::new(53.0, 78.0),
        Point::new(42.0, 86.0),
        Point::new(16.0, 86.0),
    ];
    vec![outline, hole]
}

/// A face: a round head with two eyes of different sizes and a wide mouth as holes.
#[must_use]
pub fn face() -> Vec<Vec<Point>> {
    let mouth: Vec<Point> = (0..24)
        .map(|k| {
            let a = -TAU * k as f64 / 24.0;
            Point::new(30.0 * a.cos(), -25.0 + 8.0 * a.sin())
        })
        .collect();
    vec![
        circle_polygon(Point::ORIGIN, 60.0, 64, true),
        circle_polygon(Point::new(-22.0, 18.0), 9.0, 20, false),
        circle_polygon(Point::new(22.0, 18.0), 12.0, 20, false),
        mouth,
    ]
}

//! Geometry for the evaluation: arc-length resampling, noise, warps, areas, self-intersection,
//! crossings between polygons and winding numbers.

use std::f64::consts::TAU;

use kurbo::{Affine, Point, Vec2};
use shapemorph::numerics::geom;
use shapemorph_fixtures::Lcg;

/// Shoelace signed area of a closed polygon ([`geom::polygon_area`]).
#[must_use]
pub fn signed_area(p: &[Point]) -> f64 {
    geom::polygon_area(p)
}

/// Perimeter of a closed polygon.
#[must_use]
pub fn perimeter(p: &[Point]) -> f64 {
    let n = p.len();
    (0..n).map(|i| p[i].distance(p[(i + 1) % n])).sum()
}

/// `count` points on the closed polygon `p` at arc-length fractions `(k + phase) / count`.
#[must_use]
pub fn resample(p: &[Point], count: usize, phase: f64) -> Vec<Point> {
    let n = p.len();
    let mut cum = Vec::with_capacity(n + 1);
    cum.push(0.0);
    for i in 0..n {
        let l = cum[i] + p[i].distance(p[(i + 1) % n]);
        cum.push(l);
    }
    let total = cum[n];
    let mut out = Vec::with_capacity(count);
    let mut seg = 0usize;
    for k in 0..count {
        let a = ((k as f64 + phase) / count as f64).rem_euclid(1.0) * total;
        // Fractions increase with k except for one wrap; restart the search there.
        if seg >= n || cum[seg] > a {
            seg = 0;
        }
        while seg + 1 < n && cum[seg + 1] <= a {
            seg += 1;
        }
        let l = cum[seg + 1] - cum[seg];
        let f = if l > 0.0 { (a - cum[seg]) / l } else { 0.0 };
        out.push(p[seg].lerp(p[(seg + 1) % n], f));
    }
    out
}

/// A standard normal deviate (Box-Muller).
pub fn gaussian(rng: &mut Lcg) -> f64 {
    let u1 = rng.next_f64().max(1e-300);
    let u2 = rng.next_f64();
    (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
}

/// Moves every vertex along its normal by a Gaussian of standard deviation `sigma`.
#[must_use]
pub fn add_normal_noise(p: &[Point], sigma: f64, rng: &mut Lcg) -> Vec<Point> {
    let n = p.len();
    (0..n)
        .map(|i| {
            let d = p[(i + 1) % n] - p[(i + n - 1) % n];
            let len = d.hypot();
            let normal = if len > 0.0 {
                Vec2::new(-d.y, d.x) / len
            } else {
                Vec2::ZERO
            };
            p[i] + normal * (sigma * gaussian(rng))
        })
        .collect()
}

/// A mild smooth non-rigid warp: a displacement field of one sine period across the shape's
/// bounding box, of amplitude `amount` times the box diagonal.
#[derive(Clone, Copy, Debug)]
pub struct Warp {
    origin: Point,
    period: f64,
    amplitude: f64,
    phase: (f64, f64),
}

impl Warp {
    /// A warp for a shape with the given points.
    pub fn new(p: &[Point], amount: f64, rng: &mut Lcg) -> Warp {
        let (mut lo, mut hi) = (p[0], p[0]);
        for q in p {
            lo = Point::new(lo.x.min(q.x), lo.y.min(q.y));
            hi = Point::new(hi.x.max(q.x), hi.y.max(q.y));
        }
        let diag = lo.distance(hi);
        Warp {
            origin: lo,
            period: diag,
            amplitude: amount * diag,
            phase: (rng.range(0.0, TAU), rng.range(0.0, TAU)),
        }
    }

    /// The identity warp.
    pub fn none() -> Warp {
        Warp {
            origin: Point::ORIGIN,
            period: 1.0,
            amplitude: 0.0,
            phase: (0.0, 0.0),
        }
    }

    /// The warped point.
    #[must_use]
    pub fn apply(&self, q: Point) -> Point {
        if self.amplitude == 0.0 {
            return q;
        }
        let x = (q.x - self.origin.x) / self.period;
        let y = (q.y - self.origin.y) / self.period;
        Point::new(
            q.x + self.amplitude * (TAU * y + self.phase.0).sin(),
            q.y + self.amplitude * (TAU * x + self.phase.1).sin(),
        )
    }
}

/// A random similarity: rotation in `[0, 2π)`, scale in `[0.5, 2]`, translation up to 200.
pub fn random_similarity(rng: &mut Lcg) -> Affine {
    Affine::translate((rng.range(-200.0, 200.0), rng.range(-200.0, 200.0)))
        * Affine::rotate(rng.range(0.0, TAU))
        * Affine::scale(rng.range(0.5, 2.0))
}

fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b - a).cross(c - a)
}

fn segments_cross(a: Point, b: Point, c: Point, d: Point) -> bool {
    let d1 = orient(c, d, a);
    let d2 = orient(c, d, b);
    let d3 = orient(a, b, c);
    let d4 = orient(a, b, d);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |p: Point, q: Point, r: Point| -> bool {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    (d1 == 0.0 && on(c, d, a))
        || (d2 == 0.0 && on(c, d, b))
        || (d3 == 0.0 && on(a, b, c))
        || (d4 == 0.0 && on(a, b, d))
}

/// Whether two non-adjacent edges of the closed polygon touch or cross (zero-length edges are
/// skipped). A sweep over x keeps it near O(n log n) for outlines.
#[must_use]
pub fn self_intersects(p: &[Point]) -> bool {
    let n = p.len();
    if n < 4 {
        return false;
    }
    let mut edges: Vec<(f64, f64, usize)> = (0..n)
        .filter(|&i| p[i] != p[(i + 1) % n])
        .map(|i| {
            let a = p[i];
            let b = p[(i + 1) % n];
            (a.x.min(b.x), a.x.max(b.x), i)
        })
        .collect();
    edges.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)));
    for (k, &(_, max_x, i)) in edges.iter().enumerate() {
        let (a, b) = (p[i], p[(i + 1) % n]);
        for &(min_x2, _, j) in &edges[k + 1..] {
            if min_x2 > max_x {
                break;
            }
            let adjacent = j == (i + 1) % n || i == (j + 1) % n;
            if adjacent {
                continue;
            }
            let (c, d) = (p[j], p[(j + 1) % n]);
            if a.y.max(b.y) < c.y.min(d.y) || c.y.max(d.y) < a.y.min(b.y) {
                continue;
            }
            if segments_cross(a, b, c, d) {
                return true;
            }
        }
    }
    false
}

/// The pairs `(a, b)`, `a < b`, of closed polygons among `polygons` whose edges touch or cross
/// (zero-length edges are skipped; a polygon's own edges are not compared with each other). A
/// sweep over x, as in [`self_intersects`].
#[must_use]
pub fn crossing_pairs(polygons: &[Vec<Point>]) -> Vec<(usize, usize)> {
    let mut edges: Vec<(f64, f64, usize, usize)> = Vec::new();
    for (c, p) in polygons.iter().enumerate() {
        let n = p.len();
        for i in 0..n {
            let (a, b) = (p[i], p[(i + 1) % n]);
            if a != b {
                edges.push((a.x.min(b.x), a.x.max(b.x), c, i));
            }
        }
    }
    edges.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)).then(a.3.cmp(&b.3)));
    let seg = |c: usize, i: usize| {
        let p = &polygons[c];
        (p[i], p[(i + 1) % p.len()])
    };
    let mut found: Vec<(usize, usize)> = Vec::new();
    for (k, &(_, max_x, c1, i)) in edges.iter().enumerate() {
        let (a, b) = seg(c1, i);
        for &(min_x2, _, c2, j) in &edges[k + 1..] {
            if min_x2 > max_x {
                break;
            }
            if c1 == c2 {
                continue;
            }
            let key = (c1.min(c2), c1.max(c2));
            if found.contains(&key) {
                continue;
            }
            let (c, d) = seg(c2, j);
            if a.y.max(b.y) < c.y.min(d.y) || c.y.max(d.y) < a.y.min(b.y) {
                continue;
            }
            if segments_cross(a, b, c, d) {
                found.push(key);
            }
        }
    }
    found.sort_unstable();
    found
}

/// The winding number of the closed polygon `p` around `q` (0 outside; points on an edge
/// may count either way).
#[must_use]
pub fn winding_number(p: &[Point], q: Point) -> i32 {
    let n = p.len();
    let mut w = 0;
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        if a.y <= q.y {
            if b.y > q.y && orient(a, b, q) > 0.0 {
                w += 1;
            }
        } else if b.y <= q.y && orient(a, b, q) < 0.0 {
            w -= 1;
        }
    }
    w
}

/// The angle (degrees, in [-180, 180]) by which point list `b` is turned from `a` (least
/// squares, about their centroids; the lists correspond one to one, the longer one cut to
/// the shorter; 0 when either is empty).
#[must_use]
pub fn best_turn(a: &[Point], b: &[Point]) -> f64 {
    let n = a.len().min(b.len());
    if n == 0 {
        return 0.0;
    }
    let ga = a[..n]
        .iter()
        .fold(kurbo::Vec2::ZERO, |s, p| s + p.to_vec2())
        / n as f64;
    let gb = b[..n]
        .iter()
        .fold(kurbo::Vec2::ZERO, |s, p| s + p.to_vec2())
        / n as f64;
    let (mut dot, mut cross) = (0.0, 0.0);
    for (p, q) in a[..n].iter().zip(&b[..n]) {
        let (u, v) = (p.to_vec2() - ga, q.to_vec2() - gb);
        dot += u.dot(v);
        cross += u.cross(v);
    }
    cross.atan2(dot).to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(p: &[Point]) -> bool {
        let n = p.len();
        for i in 0..n {
            for j in i + 1..n {
                if j == i + 1 || (i == 0 && j == n - 1) {
                    continue;
                }
                if p[i] == p[(i + 1) % n] || p[j] == p[(j + 1) % n] {
                    continue;
                }
                if segments_cross(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]) {
                    return true;
                }
            }
        }
        false
    }

    #[test]
    fn sweep_matches_brute_force() {
        let mut rng = Lcg(11);
        let mut crossing = 0;
        for _ in 0..400 {
            let n = rng.below(4, 12);
            let p: Vec<Point> = (0..n)
                .map(|_| Point::new(rng.range(0.0, 10.0), rng.range(0.0, 10.0)))
                .collect();
            let want = brute(&p);
            crossing += usize::from(want);
            assert_eq!(self_intersects(&p), want, "{p:?}");
        }
        // Both answers occur in the sample.
        assert!(crossing > 20 && crossing < 390, "{crossing}");
        // A convex polygon does not self-intersect; a bow tie does.
        let sq = shapemorph_fixtures::square(1.0);
        assert!(!self_intersects(&sq));
        let bow = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(1.0, 0.0),
            Point::new(0.0, 1.0),
        ];
        assert!(self_intersects(&bow));
    }

    #[test]
    fn resampling_stays_on_the_outline() {
        let sq = shapemorph_fixtures::square(2.0);
        let r = resample(&sq, 8, 0.0);
        assert_eq!(r[0], Point::new(0.0, 0.0));
        assert_eq!(r[1], Point::new(1.0, 0.0));
        assert_eq!(r[2], Point::new(2.0, 0.0));
        let r = resample(&sq, 16, 0.5);
        assert_eq!(r.len(), 16);
        for q in &r {
            let on_edge = q.x == 0.0 || q.x == 2.0 || q.y == 0.0 || q.y == 2.0;
            assert!(on_edge, "{q:?}");
        }
        assert!((perimeter(&sq) - 8.0).abs() < 1e-12);
        assert!((signed_area(&sq) - 4.0).abs() < 1e-12);
    }

    #[test]
    fn crossings_between_polygons_and_winding() {
        let sq = shapemorph_fixtures::square(10.0);
        let inner: Vec<Point> = shapemorph_fixtures::square(2.0)
            .iter()
            .map(|p| *p + Vec2::new(4.0, 4.0))
            .collect();
        let across: Vec<Point> = shapemorph_fixtures::square(4.0)
            .iter()
            .map(|p| *p + Vec2::new(8.0, 4.0))
            .collect();
        let far: Vec<Point> = sq.iter().map(|p| *p + Vec2::new(30.0, 0.0)).collect();
        let polys = vec![sq.clone(), inner.clone(), across, far];
        assert_eq!(crossing_pairs(&polys), vec![(0, 2)]);
        assert_eq!(winding_number(&sq, Point::new(5.0, 5.0)), 1);
        assert_eq!(winding_number(&sq, Point::new(15.0, 5.0)), 0);
        let rev: Vec<Point> = sq.iter().rev().copied().collect();
        assert_eq!(winding_number(&rev, Point::new(5.0, 5.0)), -1);
        // Brute force agrees on random polygons.
        let mut rng = Lcg(5);
        for _ in 0..200 {
            let polys: Vec<Vec<Point>> = (0..3)
                .map(|_| {
                    let n = rng.below(3, 7);
                    (0..n)
                        .map(|_| Point::new(rng.range(0.0, 10.0), rng.range(0.0, 10.0)))
                        .collect()
                })
                .collect();
            let mut want = Vec::new();
            for a in 0..3 {
                for b in a + 1..3 {
                    let (p, q) = (&polys[a], &polys[b]);
                    let hit = (0..p.len()).any(|i| {
                        (0..q.len()).any(|j| {
                            segments_cross(p[i], p[(i + 1) % p.len()], q[j], q[(j + 1) % q.len()])
                        })
                    });
                    if hit {
                        want.push((a, b));
                    }
                }
            }
            assert_eq!(crossing_pairs(&polys), want);
        }
    }
}

//! Plane geometry shared by the core and the stages: turning angles, polygon areas and
//! centroids, distances to segments, a Douglas-Peucker driver and named tolerances.
//!
//! Each formula is written here once; the callers keep their own fallbacks (what a centroid
//! of nothing is, when a span is worth splitting). The functions are exact where the
//! callers' results depend on their bits: the same expression, evaluated in the same order,
//! as the copies they replace.

use std::f64::consts::PI;

use kurbo::{Point, Vec2};

/// The unit vector from `a` to `b`; zero when they coincide.
///
/// ```
/// use shapemorph_core::geom::direction;
/// use shapemorph_core::kurbo::{Point, Vec2};
///
/// assert_eq!(direction(Point::new(1.0, 1.0), Point::new(1.0, 4.0)), Vec2::new(0.0, 1.0));
/// assert_eq!(direction(Point::new(2.0, 3.0), Point::new(2.0, 3.0)), Vec2::ZERO);
/// ```
#[must_use]
pub fn direction(a: Point, b: Point) -> Vec2 {
    let d = b - a;
    let l = d.hypot();
    if l > 0.0 {
        d / l
    } else {
        Vec2::ZERO
    }
}

/// The diagonal of the bounding box of `points`; 0 when there are none.
///
/// ```
/// use shapemorph_core::geom::bbox_diagonal;
/// use shapemorph_core::kurbo::Point;
///
/// let p = [Point::new(0.0, 0.0), Point::new(3.0, 1.0), Point::new(1.0, 4.0)];
/// assert_eq!(bbox_diagonal(&p), 5.0);
/// assert_eq!(bbox_diagonal(&[]), 0.0);
/// ```
#[must_use]
pub fn bbox_diagonal(points: &[Point]) -> f64 {
    let Some(&first) = points.first() else {
        return 0.0;
    };
    let r = points
        .iter()
        .fold(kurbo::Rect::from_points(first, first), |r, q| {
            r.union_pt(*q)
        });
    r.width().hypot(r.height())
}

/// The signed angle that turns direction `u` onto direction `v`, in `(-π, π]` (positive
/// counter-clockwise); 0 when either vector is zero (its squared length is 0).
///
/// Unsigned turns are `turning_angle(u, v).abs()`.
///
/// ```
/// use shapemorph_core::geom::turning_angle;
/// use shapemorph_core::kurbo::Vec2;
///
/// let right = turning_angle(Vec2::new(1.0, 0.0), Vec2::new(0.0, 2.0));
/// assert!((right - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// // Back on itself is +π, never -π.
/// assert_eq!(turning_angle(Vec2::new(1.0, 0.0), Vec2::new(-1.0, -0.0)), std::f64::consts::PI);
/// assert_eq!(turning_angle(Vec2::ZERO, Vec2::new(1.0, 0.0)), 0.0);
/// ```
#[must_use]
#[inline]
pub fn turning_angle(u: Vec2, v: Vec2) -> f64 {
    if u.hypot2() == 0.0 || v.hypot2() == 0.0 {
        return 0.0;
    }
    let a = u.cross(v).atan2(u.dot(v));
    if a <= -PI {
        PI
    } else {
        a
    }
}

/// The signed area of the closed polygon `p` by the shoelace formula, about its first vertex
/// (for precision far from the origin); positive when counter-clockwise, 0 when empty.
///
/// ```
/// use shapemorph_core::geom::polygon_area;
/// use shapemorph_core::kurbo::Point;
///
/// let square = [(1e9, 1e9), (1e9 + 2.0, 1e9), (1e9 + 2.0, 1e9 + 2.0), (1e9, 1e9 + 2.0)];
/// let p: Vec<Point> = square.iter().map(|&(x, y)| Point::new(x, y)).collect();
/// assert_eq!(polygon_area(&p), 4.0);
/// ```
#[must_use]
pub fn polygon_area(p: &[Point]) -> f64 {
    let Some(&o) = p.first() else {
        return 0.0;
    };
    let mut s = 0.0;
    for w in p.windows(2) {
        s += (w[0] - o).cross(w[1] - o);
    }
    0.5 * s
}

/// The centroid of the region the closed polygon `p` encloses (the shoelace moments about its
/// first vertex); `None` when it encloses no area (or an infinite one), where the caller
/// chooses its fallback (the vertex mean, the length centroid, ...).
///
/// ```
/// use shapemorph_core::geom::area_centroid;
/// use shapemorph_core::kurbo::Point;
///
/// let tri = [Point::new(0.0, 0.0), Point::new(3.0, 0.0), Point::new(0.0, 3.0)];
/// assert_eq!(area_centroid(&tri), Some(Point::new(1.0, 1.0)));
/// assert_eq!(area_centroid(&[Point::ORIGIN, Point::new(1.0, 1.0)]), None);
/// ```
#[must_use]
pub fn area_centroid(p: &[Point]) -> Option<Point> {
    let n = p.len();
    let o = p.first()?.to_vec2();
    let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let u = p[k] - o;
        let v = p[(k + 1) % n] - o;
        let cross = u.x * v.y - v.x * u.y;
        a += cross;
        cx += (u.x + v.x) * cross;
        cy += (u.y + v.y) * cross;
    }
    if a == 0.0 || !a.is_finite() {
        return None;
    }
    Some(Point::new(cx / (3.0 * a), cy / (3.0 * a)) + o)
}

/// The point of the segment `a b` nearest `p` (`a` when the segment is a point).
///
/// ```
/// use shapemorph_core::geom::nearest_on_segment;
/// use shapemorph_core::kurbo::Point;
///
/// let (a, b) = (Point::new(0.0, 0.0), Point::new(2.0, 0.0));
/// assert_eq!(nearest_on_segment(Point::new(1.0, 5.0), a, b), Point::new(1.0, 0.0));
/// assert_eq!(nearest_on_segment(Point::new(-3.0, 1.0), a, b), a);
/// ```
#[must_use]
#[inline]
pub fn nearest_on_segment(p: Point, a: Point, b: Point) -> Point {
    let ab = b - a;
    let len2 = ab.hypot2();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    a + t * ab
}

/// The distance from `p` to the segment `a b`.
///
/// ```
/// use shapemorph_core::geom::segment_distance;
/// use shapemorph_core::kurbo::Point;
///
/// let (a, b) = (Point::new(0.0, 0.0), Point::new(2.0, 0.0));
/// assert_eq!(segment_distance(Point::new(5.0, 4.0), a, b), 5.0);
/// ```
#[must_use]
#[inline]
pub fn segment_distance(p: Point, a: Point, b: Point) -> f64 {
    p.distance(nearest_on_segment(p, a, b))
}

/// A segment prepared for the squared distances of many points from it (the reciprocal of
/// its squared length computed once: no division a point, so a loop over points
/// vectorises). The values agree with [`segment_distance`] squared to rounding, not bit for
/// bit.
///
/// ```
/// use shapemorph_core::geom::Chord;
/// use shapemorph_core::kurbo::Point;
///
/// let chord = Chord::new(Point::new(0.0, 0.0), Point::new(4.0, 0.0));
/// assert_eq!(chord.distance_sq(Point::new(1.0, 3.0)), 9.0);
/// assert_eq!(chord.distance_sq(Point::new(7.0, 4.0)), 25.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chord {
    start: Point,
    dir: Vec2,
    /// `1 / |dir|²`, 0 for a point.
    inv_len2: f64,
}

impl Chord {
    /// The segment from `start` to `end`.
    #[must_use]
    pub fn new(start: Point, end: Point) -> Chord {
        let dir = end - start;
        let len2 = dir.hypot2();
        Chord {
            start,
            dir,
            inv_len2: if len2 > 0.0 { 1.0 / len2 } else { 0.0 },
        }
    }

    /// The squared distance from `p` to the segment.
    #[must_use]
    #[inline]
    pub fn distance_sq(&self, p: Point) -> f64 {
        let v = p - self.start;
        let t = (v.dot(self.dir) * self.inv_len2).clamp(0.0, 1.0);
        (v - self.dir * t).hypot2()
    }
}

/// Douglas-Peucker on the span `start .. end` of some vertex sequence: the indices strictly
/// inside it that the simplification keeps, in the order they were found.
///
/// `split(i, j, scratch)` decides a span: the index strictly between `i` and `j` to keep (the
/// farthest vertex, when it is beyond the caller's tolerance) or `None` to drop the span's
/// interior. The driver then splits the span there and continues with both halves (a
/// stack, `(i, k)` below `(k, j)`). The caller chooses what "far" means (one polygon or
/// several, exact or squared distances) and how indices wrap; `scratch` is a buffer of the
/// caller's, one per thread, reused from span to span.
///
/// With `parallel_from: Some(m)`, a span with `j - i >= m` splits its halves on two
/// threads (see [`crate::parallel::join`]); the kept set is the same whatever the thread
/// count, only the order of the list varies.
///
/// ```
/// use shapemorph_core::geom::{douglas_peucker, segment_distance};
/// use shapemorph_core::kurbo::Point;
///
/// // A tent with two vertices near its sides: only the apex is beyond 0.5.
/// let p: Vec<Point> = [(0.0, 0.0), (1.0, 0.9), (2.0, 2.0), (3.0, 1.1), (4.0, 0.0)]
///     .iter()
///     .map(|&(x, y)| Point::new(x, y))
///     .collect();
/// let farthest = |i: usize, j: usize, _: &mut ()| {
///     (i + 1..j)
///         .map(|k| (k, segment_distance(p[k], p[i], p[j])))
///         .filter(|&(_, d)| d > 0.5)
///         .max_by(|a, b| a.1.total_cmp(&b.1))
///         .map(|(k, _)| k)
/// };
/// let mut kept = douglas_peucker(0, 4, None, &farthest);
/// kept.sort_unstable();
/// assert_eq!(kept, [2]);
/// ```
pub fn douglas_peucker<S, F>(
    start: usize,
    end: usize,
    parallel_from: Option<usize>,
    split: &F,
) -> Vec<usize>
where
    S: Default,
    F: Fn(usize, usize, &mut S) -> Option<usize> + Sync,
{
    let mut scratch = S::default();
    let mut kept = Vec::new();
    let mut stack = vec![(start, end)];
    while let Some((i, j)) = stack.pop() {
        let Some(k) = split(i, j, &mut scratch) else {
            continue;
        };
        kept.push(k);
        if parallel_from.is_some_and(|m| j - i >= m) {
            let (l, r) = crate::parallel::join(
                || douglas_peucker(i, k, parallel_from, split),
                || douglas_peucker(k, j, parallel_from, split),
            );
            kept.extend(l);
            kept.extend(r);
        } else {
            stack.push((i, k));
            stack.push((k, j));
        }
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (the tests need no other dependency).
    fn values(n: usize) -> impl Iterator<Item = f64> {
        let mut s = 0x2545_f491_4f6c_dd1du64;
        (0..n).map(move |_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        })
    }

    #[test]
    fn the_unsigned_turn_is_the_turn_of_the_absolute_cross_product() {
        // ipan's `min_angle` took atan2(|u × v|, u · v): the same bits as |turning_angle|.
        let v: Vec<f64> = values(40_000).collect();
        for w in v.chunks_exact(4) {
            let (a, b) = (Vec2::new(w[0], w[1]), Vec2::new(w[2], w[3]));
            assert_eq!(
                turning_angle(a, b).abs().to_bits(),
                a.cross(b).abs().atan2(a.dot(b)).to_bits()
            );
            assert_eq!(turning_angle(a, b), -turning_angle(b, a));
        }
    }

    #[test]
    fn turning_angles_of_the_axes() {
        let x = Vec2::new(2.0, 0.0);
        assert_eq!(turning_angle(x, x), 0.0);
        assert_eq!(turning_angle(x, Vec2::new(0.0, -1.0)), -PI / 2.0);
        assert_eq!(turning_angle(x, Vec2::new(-1.0, 0.0)), PI);
        assert_eq!(turning_angle(x, Vec2::new(-1.0, -0.0)), PI);
        assert_eq!(turning_angle(x, Vec2::ZERO), 0.0);
    }

    #[test]
    fn areas_and_centroids_of_a_square_and_its_reverse() {
        let mut sq = vec![
            Point::new(1.0, 1.0),
            Point::new(3.0, 1.0),
            Point::new(3.0, 3.0),
            Point::new(1.0, 3.0),
        ];
        assert_eq!(polygon_area(&sq), 4.0);
        assert_eq!(area_centroid(&sq), Some(Point::new(2.0, 2.0)));
        sq.reverse();
        assert_eq!(polygon_area(&sq), -4.0);
        assert_eq!(area_centroid(&sq), Some(Point::new(2.0, 2.0)));
        assert_eq!(polygon_area(&[]), 0.0);
        assert_eq!(area_centroid(&[]), None);
    }

    #[test]
    fn chord_and_segment_distances_agree() {
        let v: Vec<f64> = values(60_000).collect();
        for w in v.chunks_exact(6) {
            let (p, a, b) = (
                Point::new(w[0], w[1]),
                Point::new(w[2], w[3]),
                Point::new(w[4], w[5]),
            );
            let d = segment_distance(p, a, b);
            let e = Chord::new(a, b).distance_sq(p).sqrt();
            assert!((d - e).abs() <= 1e-12 * (1.0 + d), "{d} {e}");
            // Against the brute force over the segment's points.
            let brute = (0..=1000)
                .map(|k| p.distance(a.lerp(b, f64::from(k) / 1000.0)))
                .fold(f64::INFINITY, f64::min);
            assert!(d <= brute + 1e-12 && brute - d <= (b - a).hypot() * 1e-3);
        }
        let a = Point::new(1.0, 1.0);
        assert_eq!(segment_distance(Point::new(4.0, 5.0), a, a), 5.0);
        assert_eq!(Chord::new(a, a).distance_sq(Point::new(4.0, 5.0)), 25.0);
    }

    /// Douglas-Peucker written plainly (recursion), for comparison.
    fn plain(p: &[Point], i: usize, j: usize, tol: f64, out: &mut Vec<usize>) {
        let far = (i + 1..j)
            .map(|k| (k, segment_distance(p[k], p[i], p[j])))
            .fold(None, |b: Option<(usize, f64)>, (k, d)| match b {
                Some((_, e)) if e >= d => b,
                _ => Some((k, d)),
            });
        if let Some((k, d)) = far {
            if d > tol {
                out.push(k);
                plain(p, i, k, tol, out);
                plain(p, k, j, tol, out);
            }
        }
    }

    #[test]
    fn the_driver_keeps_what_plain_douglas_peucker_keeps_sequential_or_parallel() {
        let v: Vec<f64> = values(2 * 3000).collect();
        let p: Vec<Point> = v
            .chunks_exact(2)
            .enumerate()
            .map(|(k, w)| Point::new(k as f64 * 0.01, w[0] * (1.0 + w[1].abs())))
            .collect();
        let n = p.len();
        for tol in [0.01, 0.3, 1.0, 5.0] {
            let mut want = Vec::new();
            plain(&p, 0, n - 1, tol, &mut want);
            want.sort_unstable();
            let split = |i: usize, j: usize, seen: &mut usize| {
                *seen += 1;
                let mut best: Option<(usize, f64)> = None;
                for k in i + 1..j {
                    let d = segment_distance(p[k], p[i], p[j]);
                    if best.is_none_or(|(_, e)| d > e) {
                        best = Some((k, d));
                    }
                }
                best.filter(|&(_, d)| d > tol).map(|(k, _)| k)
            };
            for parallel in [None, Some(64), Some(1)] {
                let mut got = douglas_peucker(0, n - 1, parallel, &split);
                got.sort_unstable();
                assert_eq!(got, want, "tol {tol}, parallel {parallel:?}");
            }
        }
    }
}

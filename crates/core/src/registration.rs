//! The common frame of two shapes refined on their outlines: iterated closest points (ICP)
//! from the assigner's similarity, over every paired contour's samples.
//!
//! The assigner's transform comes from a few matched features or centroids; on round parts
//! (an o, the dots of an ö) those features fall wherever the samples put them, so the
//! transform can be a few degrees off, and a few degrees move a far dot by much of its own
//! size. The outlines themselves fix the rotation far better: each source sample mapped by
//! the frame is paired with the nearest point of its partner's outline, and the frame
//! refitted to those pairs, until it settles.

use kurbo::{Point, Vec2};

use crate::sampling::SampledContour;
use crate::similarity::Similarity;

/// Source samples taken from each contour (evenly by index).
const SOURCE_POINTS: usize = 64;
/// Target outline vertices kept of each contour (evenly by index).
const TARGET_POINTS: usize = 256;
/// Most refits.
const ITERATIONS: usize = 20;
/// Pairs farther than this many times the median distance are left out of a refit (the
/// parts of two different shapes that have no counterpart).
const TRIM: f64 = 2.5;

/// `start` refined by iterated closest points over the pairs of contours `(source,
/// target)`, when the two shapes turn out to lie over each other; `None` when they do not
/// (two different shapes: the assigner's frame stands). The scale is kept (nearest points
/// pull it down); rotation and translation are refitted. The refinement also starts from
/// `start` turned by every twelfth of a turn about the source's centroid, and takes one of
/// those when its outlines come closer than [`BETTER`] times the refined `start`'s: a
/// nearly symmetric shape (an o, a #) that its features matched at a symmetric turn is set
/// right by its whole outline. "Lie over each other" is a mean distance of the mapped
/// source samples to their partners' outlines within [`OVERLAY`] of the largest target
/// perimeter. Without `turned` (two shapes drawn in one frame), only `start` is refined.
pub(crate) fn refine(
    pairs: &[(&SampledContour, &SampledContour)],
    start: Similarity,
    turned: bool,
) -> Option<Similarity> {
    if !start.is_finite() || pairs.is_empty() {
        return None;
    }
    let fine = Cloud::new(pairs, SOURCE_POINTS, TARGET_POINTS);
    let (base, base_mean) = fine.icp(start, ITERATIONS);
    let coarse = Cloud::new(pairs, COARSE_SOURCE, COARSE_TARGET);
    let c = crate::similarity::mean(&coarse.sources.concat());
    let reach = OVERLAY
        * pairs
            .iter()
            .map(|(_, t)| t.frame().scale)
            .fold(0.0, f64::max);
    // The turned starts run coarse; the best few of them are then refined like `start`.
    let turns = if turned { TURNS } else { 1 };
    let mut rough: Vec<(Similarity, f64)> = (1..turns)
        .map(|k| {
            let theta = std::f64::consts::TAU * k as f64 / TURNS as f64;
            let lin = Similarity {
                rotation: start.rotation + theta,
                translation: Vec2::ZERO,
                ..start
            };
            let turned = Similarity {
                translation: start.apply(c).to_vec2() - lin.linear(c.to_vec2()),
                ..lin
            };
            coarse.icp(turned, COARSE_ITERATIONS)
        })
        .collect();
    rough.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut best = (base, base_mean);
    for &(r, _) in rough.iter().take(REFINED) {
        let (s, m) = fine.icp(r, ITERATIONS);
        if m < BETTER * best.1 {
            best = (s, m);
        }
    }
    let (frame, mean) = best;
    (frame.is_finite() && mean <= reach).then_some(frame)
}

/// Starts: `start` turned by every `1 / TURNS` of a turn (a # lies over itself only
/// within about a twelfth of a turn of its true rotation).
const TURNS: usize = 12;
/// The turned starts refined finely after their coarse passes (the best by the coarse mean).
const REFINED: usize = 3;
/// Source samples taken from each contour in the coarse passes from turned starts.
const COARSE_SOURCE: usize = 24;
/// Target outline vertices kept of each contour in the coarse passes.
const COARSE_TARGET: usize = 96;
/// Most refits of a coarse pass.
const COARSE_ITERATIONS: usize = 8;
/// Two shapes lie over each other when the mapped source samples come within this
/// fraction of the largest target perimeter of their partners' outlines on average (a
/// copy with noise of 0.1% of each perimeter comes to about 0.08%; a "!" turned over an
/// "i" to about 1%).
const OVERLAY: f64 = 0.003;
/// A turned start is taken when its outlines come closer than this times the refined
/// `start`'s.
const BETTER: f64 = 0.8;

/// The points of one refinement: source samples per pair and target polylines.
struct Cloud {
    sources: Vec<Vec<Point>>,
    targets: Vec<(Vec<Point>, bool)>,
}

impl Cloud {
    fn new(pairs: &[(&SampledContour, &SampledContour)], ns: usize, nt: usize) -> Cloud {
        let pick = |c: &SampledContour, most: usize| -> Vec<Point> {
            let n = c.len();
            let step = n.div_ceil(most).max(1);
            (0..n).step_by(step).map(|k| c.input_point(k)).collect()
        };
        Cloud {
            sources: pairs.iter().map(|(s, _)| pick(s, ns)).collect(),
            targets: pairs
                .iter()
                .map(|(_, t)| (pick(t, nt), t.is_closed()))
                .collect(),
        }
    }

    /// Every source point mapped by `frame`, with its nearest target point, the unit
    /// normal of the target there, and the distance.
    fn closest(&self, frame: &Similarity) -> Vec<Near> {
        let mut out = Vec::new();
        for (src, (tgt, closed)) in self.sources.iter().zip(&self.targets) {
            for &p in src {
                let q = frame.apply(p);
                let (c, normal, d) = nearest_on_polyline(tgt, *closed, q);
                out.push(Near {
                    mapped: q,
                    on: c,
                    normal,
                    distance: d,
                });
            }
        }
        out
    }

    /// The mean distance of the mapped source points to their targets (`None` when not
    /// finite).
    fn mean(&self, frame: &Similarity) -> Option<f64> {
        let c = self.closest(frame);
        let m = c.iter().map(|x| x.distance).sum::<f64>() / c.len().max(1) as f64;
        m.is_finite().then_some(m)
    }

    /// Up to `iterations` point-to-line refits from `start` (pairs farther than [`TRIM`]
    /// times the median distance left out), and the mean distance at the end (infinite
    /// when not finite).
    fn icp(&self, start: Similarity, iterations: usize) -> (Similarity, f64) {
        let mut frame = start;
        for _ in 0..iterations {
            let mut near = self.closest(&frame);
            let mut d: Vec<f64> = near.iter().map(|x| x.distance).collect();
            d.sort_by(f64::total_cmp);
            let median = d.get(d.len() / 2).copied().unwrap_or(0.0);
            if median > 0.0 {
                near.retain(|x| x.distance <= TRIM * median);
            }
            let Some((turn, shift, pivot)) = step(&near) else {
                break;
            };
            let rot = Similarity {
                scale: 1.0,
                rotation: turn,
                translation: Vec2::ZERO,
            };
            let next = Similarity {
                scale: frame.scale,
                rotation: frame.rotation + turn,
                translation: rot.linear(frame.translation - pivot) + pivot + shift,
            };
            if !next.is_finite() {
                break;
            }
            let size = frame.scale.max(f64::MIN_POSITIVE);
            let moved = turn.abs() + shift.hypot() / size;
            frame = next;
            if moved.is_nan() || moved <= 1e-10 {
                break;
            }
        }
        (frame, self.mean(&frame).unwrap_or(f64::INFINITY))
    }
}

/// A mapped source point and the nearest point of its target outline.
struct Near {
    mapped: Point,
    on: Point,
    normal: Vec2,
    distance: f64,
}

/// The small turn (about the returned pivot, the mapped points' centroid) and shift that
/// bring the mapped points onto the target's tangent lines in the least-squares sense
/// (point-to-line ICP, linearised in the turn). `None` when the system is singular.
fn step(near: &[Near]) -> Option<(f64, Vec2, Vec2)> {
    if near.len() < 3 {
        return None;
    }
    let n = near.len() as f64;
    let pivot = near
        .iter()
        .fold(Vec2::ZERO, |a, x| a + x.mapped.to_vec2() / n);
    // Unknowns (turn, shift x, shift y); row a = (J(p - c)·n, n.x, n.y), b = -(p - q)·n.
    let mut m = [[0.0f64; 3]; 3];
    let mut v = [0.0f64; 3];
    for x in near {
        let r = x.mapped.to_vec2() - pivot;
        let a = [-r.y * x.normal.x + r.x * x.normal.y, x.normal.x, x.normal.y];
        let b = -(x.mapped - x.on).dot(x.normal);
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += a[i] * a[j];
            }
            v[i] += a[i] * b;
        }
    }
    let sol = solve3(m, v)?;
    // A linearised turn is trusted up to a tenth of a radian a step.
    let turn = sol[0].clamp(-0.1, 0.1);
    Some((turn, Vec2::new(sol[1], sol[2]), pivot))
}

/// Solves the symmetric 3x3 system `m x = v` (Cramer's rule); `None` when singular.
fn solve3(m: [[f64; 3]; 3], v: [f64; 3]) -> Option<[f64; 3]> {
    let det = |a: [[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(m);
    let scale = m.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
    if d.is_nan() || d.abs() <= 1e-12 * scale.powi(3) {
        return None;
    }
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut a = m;
        for i in 0..3 {
            a[i][k] = v[i];
        }
        *xk = det(a) / d;
    }
    x.iter().all(|x| x.is_finite()).then_some(x)
}

/// The point of the polyline (closed when `closed`) nearest `q`, the unit normal of its
/// segment there (zero on a degenerate one), and the distance.
fn nearest_on_polyline(pts: &[Point], closed: bool, q: Point) -> (Point, Vec2, f64) {
    let n = pts.len();
    if n == 1 {
        return (pts[0], Vec2::ZERO, pts[0].distance(q));
    }
    let m = if closed { n } else { n - 1 };
    let mut best = (pts[0], Vec2::ZERO, f64::INFINITY);
    for k in 0..m {
        let (a, b) = (pts[k], pts[(k + 1) % n]);
        let c = crate::geom::nearest_on_segment(q, a, b);
        let d2 = (q - c).hypot2();
        if d2 < best.2 {
            best = (c, b - a, d2);
        }
    }
    let len = best.1.hypot();
    let normal = if len > 0.0 {
        Vec2::new(-best.1.y, best.1.x) / len
    } else {
        Vec2::ZERO
    };
    (best.0, normal, best.2.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contour::Contour;
    use crate::sampling::SamplingParams;

    fn sampled(points: &[Point]) -> SampledContour {
        SampledContour::new(
            &Contour::polygon(points).unwrap(),
            &SamplingParams::default(),
        )
        .unwrap()
    }

    /// An ellipse with a bump (so that its turn is fixed) under `s`.
    fn blob(s: &Similarity, n: usize, phase: f64) -> Vec<Point> {
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * (k as f64 + phase) / n as f64;
                let r = 1.0 + 0.15 * (3.0 * a).cos();
                s.apply(Point::new(2.0 * r * a.cos(), r * a.sin()))
            })
            .collect()
    }

    #[test]
    fn refine_recovers_a_rotation_from_a_rough_start() {
        let truth = Similarity {
            scale: 1.5,
            rotation: 0.7,
            translation: Vec2::new(3.0, -2.0),
        };
        let a = sampled(&blob(&Similarity::default(), 400, 0.0));
        let b = sampled(&blob(&truth, 333, 0.37));
        let rough = Similarity {
            rotation: 0.7 + 0.2,
            translation: truth.translation + Vec2::new(0.3, 0.1),
            ..truth
        };
        let r = refine(&[(&a, &b)], rough, true).unwrap();
        assert!((r.rotation - 0.7).abs() < 2e-3, "{r:?}");
        assert!((r.translation - truth.translation).hypot() < 5e-3, "{r:?}");
        assert_eq!(r.scale, 1.5);
    }

    #[test]
    fn refine_keeps_an_exact_start() {
        let truth = Similarity {
            scale: 0.5,
            rotation: -2.0,
            translation: Vec2::new(1.0, 1.0),
        };
        let a = sampled(&blob(&Similarity::default(), 300, 0.0));
        let b = sampled(&blob(&truth, 300, 0.0));
        let r = refine(&[(&a, &b)], truth, true).unwrap();
        assert!((r.rotation - truth.rotation).abs() < 1e-6, "{r:?}");
    }
}

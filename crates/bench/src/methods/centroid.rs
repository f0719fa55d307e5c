//! flubber's pairing of pieces, as a contour assigner for the evaluation: the pairing that
//! minimises the sum of squared distances between the raw area centroids of the two sides'
//! contours, with no alignment of the shapes (flubber's `separate`/`combine` order pieces so,
//! `src/order.js`: every permutation for up to 8 pieces, the index order above that).

use kurbo::{Point, Vec2};
use serde::{Deserialize, Serialize};
use shapemorph::{
    numerics::{geom, Similarity},
    stage::{AssignProblem, Assignment, ContourAssigner, ContourPair},
    Error,
};

shapemorph::stage::register_stage!(
    Assigner,
    "bench/centroid",
    "pairs contours by raw centroid distance without alignment (flubber's piece order; the evaluation's baseline)"
);

/// The most contours a side may have for the exhaustive search; above it, flubber keeps the
/// index order, and so does this assigner.
pub const MAX_PERMUTED: usize = 8;

/// The flubber-style assigner (see the module docs). Contours beyond the smaller side's count,
/// and pairs the problem forbids (closed with open, the user's fixed pairs), are left alone.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Centroid {}

/// The area centroid of a closed polygon ([`geom::area_centroid`]), its vertex mean when it
/// encloses nothing (the origin when empty).
#[must_use]
pub fn centroid_or_mean(p: &[Point]) -> Point {
    if p.is_empty() {
        return Point::ORIGIN;
    }
    geom::area_centroid(p).unwrap_or_else(|| {
        (p.iter().fold(Vec2::ZERO, |s, q| s + q.to_vec2()) / p.len() as f64).to_point()
    })
}

/// flubber's `bestOrder`: the permutation of `0..n` with the least sum of `cost[i][order[i]]`,
/// by depth-first search with pruning, in the same order (so ties resolve the same way).
fn best_order(cost: &[Vec<f64>]) -> Vec<usize> {
    fn permute(
        cost: &[Vec<f64>],
        left: &mut Vec<usize>,
        order: &mut Vec<usize>,
        sum: f64,
        min: &mut f64,
        best: &mut Vec<usize>,
    ) {
        for i in 0..left.len() {
            let cur = left.remove(i);
            let d = cost[cur][order.len()];
            if sum + d < *min {
                order.push(cur);
                if left.is_empty() {
                    *min = sum + d;
                    best.clone_from(order);
                } else {
                    permute(cost, left, order, sum + d, min, best);
                }
                order.pop();
            }
            left.insert(i, cur);
        }
    }
    let n = cost.len();
    let mut best: Vec<usize> = (0..n).collect();
    let mut left = best.clone();
    let mut min = f64::INFINITY;
    permute(cost, &mut left, &mut Vec::new(), 0.0, &mut min, &mut best);
    best
}

#[typetag::serde(name = "bench/centroid")]
impl ContourAssigner for Centroid {
    fn assign(&self, problem: &AssignProblem<'_>) -> Result<Assignment, Error> {
        let centroids = |a: &shapemorph::ShapeAnalysis| -> Vec<Point> {
            a.contours()
                .iter()
                .map(|c| {
                    let pts: Vec<Point> = (0..c.sampled.len())
                        .map(|k| c.sampled.input_point(k))
                        .collect();
                    centroid_or_mean(&pts)
                })
                .collect()
        };
        let (cs, ct) = (centroids(problem.source()), centroids(problem.target()));
        let free_s: Vec<usize> = (0..cs.len())
            .filter(|&i| problem.fixed().for_source(i).is_none())
            .collect();
        let free_t: Vec<usize> = (0..ct.len())
            .filter(|&j| problem.fixed().for_target(j).is_none())
            .collect();
        let k = free_s.len().min(free_t.len());
        // Which free target each of the first k free sources takes (flubber's `order[i]` is
        // the start piece of end piece i; the same search over the square table).
        let chosen: Vec<(usize, usize)> = if free_s.len() <= MAX_PERMUTED
            && free_t.len() <= MAX_PERMUTED
            && free_s.len() == free_t.len()
        {
            // cost[a][b]: start piece a to end piece b.
            let cost: Vec<Vec<f64>> = free_s
                .iter()
                .map(|&i| free_t.iter().map(|&j| (cs[i] - ct[j]).hypot2()).collect())
                .collect();
            // order[b] = the start piece of end piece b.
            let order = best_order(&cost);
            order
                .iter()
                .enumerate()
                .map(|(b, &a)| (free_s[a], free_t[b]))
                .collect()
        } else {
            (0..k).map(|x| (free_s[x], free_t[x])).collect()
        };
        let mut pairs: Vec<ContourPair> = problem.fixed().contour_pairs();
        let mut used_s = vec![false; cs.len()];
        let mut used_t = vec![false; ct.len()];
        for (i, j) in chosen {
            if problem.allowed(i, j) {
                used_s[i] = true;
                used_t[j] = true;
                pairs.push(ContourPair {
                    source: Some(i),
                    target: Some(j),
                    cost: (cs[i] - ct[j]).hypot2().sqrt(),
                });
            }
        }
        for &i in free_s.iter().filter(|&&i| !used_s[i]) {
            pairs.push(ContourPair {
                source: Some(i),
                target: None,
                cost: 0.0,
            });
        }
        for &j in free_t.iter().filter(|&&j| !used_t[j]) {
            pairs.push(ContourPair {
                source: None,
                target: Some(j),
                cost: 0.0,
            });
        }
        // No alignment: the unpaired contours are placed by the shift between the mean
        // centroids and the ratio of the filled areas.
        let mean = |c: &[Point]| c.iter().fold(Vec2::ZERO, |s, q| s + q.to_vec2()) / c.len() as f64;
        let (ms, mt) = (mean(&cs), mean(&ct));
        let scale =
            (problem.target().shape().area().abs() / problem.source().shape().area().abs()).sqrt();
        let scale = if scale.is_finite() && scale > 0.0 {
            scale
        } else {
            1.0
        };
        Ok(Assignment {
            pairs,
            transform: Similarity {
                scale,
                rotation: 0.0,
                translation: mt - ms * scale,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use shapemorph::{Contour, Shape};
    use shapemorph_fixtures as fixtures;

    fn shape(polys: &[Vec<Point>]) -> Shape {
        Shape::from_contours(polys.iter().map(|p| Contour::polygon(p).unwrap()).collect()).unwrap()
    }

    #[test]
    fn pairs_by_raw_centroids_and_is_fooled_by_a_turn() {
        let mut p = shapemorph::default_pipeline();
        p.assigner = std::sync::Arc::new(Centroid::default());
        let dot = |x: f64, y: f64| fixtures::circle_polygon(Point::new(x, y), 5.0, 24, true);
        let a = shape(&[dot(0.0, 0.0), dot(100.0, 0.0), dot(0.0, 60.0)]);
        // The same three dots, listed in another order and moved a little: found.
        let b = shape(&[dot(3.0, 62.0), dot(2.0, 1.0), dot(98.0, 3.0)]);
        let sa = p.analyze_shape(&a).unwrap();
        let sb = p.analyze_shape(&b).unwrap();
        let m = p.assign(&sa, &sb).unwrap();
        assert_eq!(
            (m.target_of(0), m.target_of(1), m.target_of(2)),
            (Some(1), Some(2), Some(0))
        );
        // Turned by a half turn about (50, 30), in the same order: the raw centroids mislead.
        let c = shape(&[dot(100.0, 60.0), dot(0.0, 60.0), dot(100.0, 0.0)]);
        let sc = p.analyze_shape(&c).unwrap();
        let m = p.assign(&sa, &sc).unwrap();
        assert_ne!(m.target_of(0), Some(0));
        assert_eq!(shapemorph::stage::stage_tag(&*p.assigner), "bench/centroid");
    }

    #[test]
    fn best_order_is_the_exhaustive_optimum() {
        let mut rng = fixtures::Lcg(3);
        for _ in 0..50 {
            let n = rng.below(1, 6);
            let cost: Vec<Vec<f64>> = (0..n)
                .map(|_| (0..n).map(|_| rng.range(0.0, 10.0)).collect())
                .collect();
            let order = best_order(&cost);
            let total = |o: &[usize]| o.iter().enumerate().map(|(b, &a)| cost[a][b]).sum::<f64>();
            // Every permutation by Heap's algorithm.
            let mut perm: Vec<usize> = (0..n).collect();
            let mut best = total(&perm);
            let mut c = vec![0usize; n];
            let mut i = 0;
            while i < n {
                if c[i] < i {
                    if i % 2 == 0 {
                        perm.swap(0, i);
                    } else {
                        perm.swap(c[i], i);
                    }
                    best = best.min(total(&perm));
                    c[i] += 1;
                    i = 0;
                } else {
                    c[i] = 0;
                    i += 1;
                }
            }
            assert!((total(&order) - best).abs() < 1e-12);
        }
    }
}

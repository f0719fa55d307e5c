//! Copies of a shape under a known similarity, its own symmetries, and its contours named.

use kurbo::{Affine, ParamCurveNearest, Point};
use shapemorph::{Contour, Shape};
use shapemorph_fixtures::Lcg;

use super::SYMMETRY;
use crate::geometry::{add_normal_noise, perimeter, random_similarity, resample};

/// The kind of every contour of `s` (an index into [`KINDS`]).
pub(super) fn kinds(s: &Shape) -> Vec<usize> {
    let largest = (0..s.len()).filter(|&i| s.is_outer(i)).max_by(|&a, &b| {
        s.contour(a)
            .signed_area()
            .abs()
            .total_cmp(&s.contour(b).signed_area().abs())
            .then(b.cmp(&a))
    });
    (0..s.len())
        .map(|i| {
            if Some(i) == largest {
                0
            } else if s.is_hole(i) {
                2
            } else if s.is_outer(i) {
                1
            } else {
                3
            }
        })
        .collect()
}

/// Distance from `q` to the closed polygon `p`.
pub(super) fn distance_to_polygon(p: &[Point], q: Point) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| {
            kurbo::Line::new(p[i], p[(i + 1) % n])
                .nearest(q, 1e-9)
                .distance_sq
        })
        .fold(f64::INFINITY, f64::min)
        .sqrt()
}

/// A shape's own turn symmetries: rotations about the length centroid of its outlines by
/// `k / n` of a turn (n = 2..=8) that lay every outline over the shape's outlines to within
/// [`SYMMETRY`] of the square root of its filled area on average (an O, an 8, a #, the two
/// bars of an =). The source alone decides them, whatever a method does.
pub(super) fn symmetries(src: &Shape, dense: &[Vec<Point>]) -> Vec<Symmetry> {
    let (mut sum, mut len) = (kurbo::Vec2::ZERO, 0.0);
    for d in dense {
        for k in 0..d.len() {
            let (p, q) = (d[k], d[(k + 1) % d.len()]);
            let l = p.distance(q);
            sum += l * p.midpoint(q).to_vec2();
            len += l;
        }
    }
    if len.is_nan() || len <= 0.0 {
        return Vec::new();
    }
    let c = (sum / len).to_point();
    let size = src.area().abs().sqrt();
    let thin = |d: &Vec<Point>, most: usize| -> Vec<Point> {
        d.iter().step_by((d.len() / most).max(1)).copied().collect()
    };
    let probes: Vec<Vec<Point>> = dense.iter().map(|d| thin(d, 100)).collect();
    let outlines: Vec<Vec<Point>> = dense.iter().map(|d| thin(d, 1500)).collect();
    let mut out: Vec<(f64, Affine)> = Vec::new();
    for n in 2..=8u32 {
        for k in 1..n {
            let angle = std::f64::consts::TAU * f64::from(k) / f64::from(n);
            if out.iter().any(|(a, _)| (a - angle).abs() < 1e-9) {
                continue;
            }
            let r = Affine::translate(c.to_vec2())
                * Affine::rotate(angle)
                * Affine::translate(-c.to_vec2());
            let (mut total, mut count) = (0.0, 0usize);
            for q in probes.iter().flatten() {
                let m = r * *q;
                total += outlines
                    .iter()
                    .map(|o| distance_to_polygon(o, m))
                    .fold(f64::INFINITY, f64::min);
                count += 1;
            }
            if count > 0 && total / (count as f64) <= SYMMETRY * size {
                out.push((angle, r));
            }
        }
    }
    // Where each contour lands: the contour whose centroid is nearest its turned centroid.
    let centroids: Vec<Point> = dense
        .iter()
        .map(|d| {
            let n = d.len().max(1) as f64;
            d.iter().fold(Point::ORIGIN, |a, p| a + p.to_vec2() / n)
        })
        .collect();
    out.into_iter()
        .map(|(_, r)| Symmetry {
            turn: r,
            onto: centroids
                .iter()
                .map(|c| {
                    let m = r * *c;
                    (0..centroids.len())
                        .min_by(|&a, &b| {
                            centroids[a]
                                .distance(m)
                                .total_cmp(&centroids[b].distance(m))
                        })
                        .unwrap_or(0)
                })
                .collect(),
        })
        .collect()
}

/// A copy of a shape and what is known of it.
pub(super) struct Copy {
    pub(super) shape: Shape,
    /// `image[i]`: the copy's index of source contour `i`'s image.
    pub(super) image: Vec<usize>,
    pub(super) sim: Affine,
    /// The clean perimeter of every contour of the copy.
    pub(super) perimeters: Vec<f64>,
}

/// The perturbed copy: similarity, a random order other than the given one, new start points
/// and vertices, noise of `noise` times each contour's perimeter (`absolute`: the longest
/// contour's, for every contour).
pub(super) fn make_copy(
    dense: &[Vec<Point>],
    noise: f64,
    absolute: bool,
    rng: &mut Lcg,
) -> Result<Copy, String> {
    let n = dense.len();
    let longest = dense.iter().map(|c| perimeter(c)).fold(0.0, f64::max);
    let sim = random_similarity(rng);
    let identity: Vec<usize> = (0..n).collect();
    // order[j]: the source contour listed at place j of the copy.
    let mut order = identity.clone();
    while n > 1 && order == identity {
        for k in (1..n).rev() {
            let r = rng.below(0, k + 1);
            order.swap(k, r);
        }
    }
    let mut image = vec![0usize; n];
    let mut contours = Vec::with_capacity(n);
    let mut perimeters = Vec::with_capacity(n);
    for (j, &i) in order.iter().enumerate() {
        image[i] = j;
        let count = rng.below(250, 900);
        let phase = rng.next_f64() * count as f64;
        let clean = resample(&dense[i], count, phase);
        let moved = if noise > 0.0 {
            let unit = if absolute {
                longest
            } else {
                perimeter(&dense[i])
            };
            add_normal_noise(&clean, noise * unit, rng)
        } else {
            clean.clone()
        };
        let pts: Vec<Point> = moved.iter().map(|p| sim * *p).collect();
        let clean_t: Vec<Point> = clean.iter().map(|p| sim * *p).collect();
        perimeters.push(perimeter(&clean_t));
        contours.push(Contour::polygon(&pts).map_err(|e| format!("contour {i} of the copy: {e}"))?);
    }
    let shape = Shape::from_contours(contours).map_err(|e| format!("the copy: {e}"))?;
    Ok(Copy {
        shape,
        image,
        sim,
        perimeters,
    })
}

/// What a contour is, for the failure list.
pub(super) fn describe(s: &Shape, i: usize) -> String {
    let total: f64 = s
        .contours()
        .iter()
        .map(|c| c.signed_area().abs())
        .sum::<f64>()
        .max(f64::MIN_POSITIVE);
    let role = if s.is_hole(i) {
        "hole"
    } else if s.is_outer(i) {
        "outer"
    } else {
        "nested"
    };
    format!(
        "#{i} ({role}, {:.1}% of the area)",
        100.0 * s.contour(i).signed_area().abs() / total
    )
}

/// One of a shape's own symmetries (see [`symmetries`]): the turn, and the source contour
/// each contour's turned outline lands on.
#[derive(Clone, Debug)]
pub(super) struct Symmetry {
    pub(super) turn: Affine,
    pub(super) onto: Vec<usize>,
}

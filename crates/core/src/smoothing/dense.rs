//! Smoothed polylines denser than the samples: `smooth_dense` and `smooth_marked`.

use kurbo::Point;

use crate::sampling::SampledContour;

use super::{next_sample, smoothed_at, smoothed_samples};

/// The same smoothed curve as [`smooth_points`](super::smooth_points), evaluated at every sample and, between two
/// samples farther apart than `sigma / 4`, at evenly spaced points in between, so that the
/// polyline through the result follows the smoothed curve at any sampling density. Returns
/// the points and, for each sample, the index of its point.
#[must_use]
pub fn smooth_dense(c: &SampledContour, sigma: f64) -> (Vec<Point>, Vec<usize>) {
    let pts = c.points();
    let n = pts.len();
    if sigma <= 0.0 || n < 3 {
        return (pts.to_vec(), (0..n).collect());
    }
    let closed = c.is_closed();
    let grid = c.smoothed_grid(sigma);
    let at_samples = smoothed_samples(c, sigma, grid.as_deref());
    let mut out = Vec::with_capacity(2 * n);
    let mut at = Vec::with_capacity(n);
    for i in 0..n {
        at.push(out.len());
        // `smoothed_at(.., i, 0.0)`, computed once with the contour.
        out.push(at_samples[i]);
        if let Some(k) = next_sample(i, n, closed, true).filter(|_| closed || i + 1 < n) {
            let len = c.forward_distance(i, k);
            let parts = (len / (DENSE * sigma)).ceil();
            if parts > 1.0 && parts.is_finite() {
                let parts = parts as usize;
                for q in 1..parts {
                    let x = len * q as f64 / parts as f64;
                    out.push(smoothed_at(c, sigma, grid.as_deref(), i, x));
                }
            }
        }
    }
    (out, at)
}

/// The same smoothed curve as [`smooth_dense`], as a polyline whose points do not depend on
/// how densely the contour is sampled, with the samples `marks` among its vertices. Returns
/// the points and each mark's vertex index. Marks past the last sample stand for the last
/// sample; marks that do not ascend get [`smooth_dense`]'s polyline.
///
/// On a closed contour with a grid ([`SampledContour::smoothed_grid`]) the points are the grid
/// points (one every `sigma / 8` of arc length), each mark's smoothed point inserted at its
/// arc length: a fixed number of points for a given `sigma` however many samples there are,
/// so what is measured on it does not change with the sampling density, and costs no more at
/// 8192 samples than at 512. Elsewhere (open contours, where the grid does not reach the ends;
/// too few samples for a grid) it is [`smooth_dense`]'s polyline.
///
/// ```
/// use shapemorph_core::{smooth_marked, Contour, SampledContour, SamplingParams};
/// // A regular star of 5 tips, first tip on +x.
/// let star = |n: usize, r_out: f64, r_in: f64| -> Vec<shapemorph_core::kurbo::Point> {
///     let a = |k: usize| std::f64::consts::TAU * k as f64 / (2 * n) as f64;
///     let r = |k: usize| if k % 2 == 0 { r_out } else { r_in };
///     (0..2 * n).map(|k| shapemorph_core::kurbo::Point::new(r(k) * a(k).cos(), r(k) * a(k).sin())).collect()
/// };
/// let c = Contour::polygon(&star(5, 50.0, 20.0)).unwrap();
/// for samples in [512, 4096] {
///     let s = SampledContour::new(&c, &SamplingParams { samples }).unwrap();
///     let (points, at) = smooth_marked(&s, 0.008, &[0, 7]);
///     assert_eq!(points.len(), 1000 + 2); // the grid and the two marks
///     assert_eq!(at.len(), 2);
/// }
/// ```
#[must_use]
pub fn smooth_marked(c: &SampledContour, sigma: f64, marks: &[usize]) -> (Vec<Point>, Vec<usize>) {
    let last = c.len().saturating_sub(1);
    let marks: Vec<usize> = marks.iter().map(|&k| k.min(last)).collect();
    let ascending = marks.windows(2).all(|w| w[0] < w[1]);
    let grid = if ascending && c.is_closed() && sigma > 0.0 && c.len() >= 3 {
        c.smoothed_grid(sigma)
    } else {
        None
    };
    let Some(g) = grid.filter(|g| g.is_closed()) else {
        let (pts, at) = smooth_dense(c, sigma);
        return (pts, marks.iter().map(|&k| at[k]).collect());
    };
    let (grid_pts, h) = (g.points(), g.step());
    let smp = c.samples();
    let mut out = Vec::with_capacity(grid_pts.len() + marks.len());
    let mut at = Vec::with_capacity(marks.len());
    let mut j = 0;
    for &k in &marks {
        let s = smp[k].s;
        while j < grid_pts.len() && (j as f64) * h < s {
            out.push(grid_pts[j]);
            j += 1;
        }
        at.push(out.len());
        out.push(smoothed_at(c, sigma, Some(&g), k, 0.0));
    }
    out.extend_from_slice(&grid_pts[j..]);
    (out, at)
}

/// The longest step, in standard deviations, between two points of the smoothed polyline.
const DENSE: f64 = 0.25;

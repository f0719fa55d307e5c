//! The boundary noise of a contour estimated from the contour itself (`noise_level`).

use kurbo::Point;

use crate::sampling::{SampleKind, SampledContour};

use super::smooth_with_grid;

/// The fewest vertices (polygon vertices, curve joins) that [`noise_level`] estimates from:
/// an outline of fewer is drawn, not traced or scanned, and its level is 0.
pub const NOISE_MIN_BENDS: usize = 32;

/// Beyond this many vertices on a closed contour, [`noise_level`] takes the median of this
/// many, evenly strided, read from the smoothing grid.
const NOISE_MAX_VERTICES: usize = 4096;

/// `Φ⁻¹(3/4)`: the median of `|e|` for a standard Gaussian `e`.
const HALF_NORMAL_MEDIAN: f64 = 0.674_489_75;

/// The boundary noise of `c` estimated from the contour itself, as a fraction of the length
/// of its smoothed copy (deviation `sigma`, see [`smooth_points`](super::smooth_points); noise does not lengthen
/// that copy the way it lengthens the raw polyline): the standard deviation of a Gaussian
/// displacement of every vertex that would give the vertices' distances from the smoothed
/// copy their median size.
///
/// On a clean outline a vertex lies on the smoothed copy to within the curvature's bias
/// (`σ² κ / 2`, a few hundredths of a percent for bends of the outline's size) except near
/// corners, which the median ignores; on a noisy one, by about the noise. The distances are
/// taken at the input's vertices (polygon vertices, curve joins: traced, scanned and drawn
/// outlines come as polylines, the noise on their vertices): the uniform samples between them
/// lie on the chords and tell nothing of the noise, and those on curves would count a tightly
/// winding curve's bias as noise. An outline with fewer vertices than one every `sigma` of
/// its length on average (125 at 0.008), or than [`NOISE_MIN_BENDS`], has level 0: there the
/// smoothing sees the outline's corners (the serifs of a glyph, the vertices of a polygon
/// drawn by hand), not noise of its vertices; so do a `sigma` of 0 and a degenerate outline.
/// Beyond 4096 vertices on a closed contour the median is of 4096 of them, evenly strided,
/// read from the smoothing grid, and the length is the grid's: the cost does not grow with
/// the vertex count beyond a pass over the samples.
///
/// ```
/// use shapemorph_core::{smoothing::noise_level, Contour, SampledContour, SamplingParams};
/// // A clean square: no noise.
/// let c = Contour::polygon(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)].map(shapemorph_core::kurbo::Point::from)).unwrap();
/// let s = SampledContour::new(&c, &SamplingParams::default()).unwrap();
/// assert_eq!(noise_level(&s, 0.008), 0.0);
/// ```
#[must_use]
pub fn noise_level(c: &SampledContour, sigma: f64) -> f64 {
    let pts = c.points();
    let n = pts.len();
    if sigma.is_nan() || sigma <= 0.0 || n < 3 {
        return 0.0;
    }
    let smp = c.samples();
    let vertices: Vec<usize> = (0..n)
        .filter(|&k| smp[k].kind == SampleKind::Vertex)
        .collect();
    // Fewer vertices than one a deviation: the smoothing sees the outline's corners, not noise.
    if (vertices.len() as f64) < (1.0 / sigma).max(NOISE_MIN_BENDS as f64) {
        return 0.0;
    }
    let closed_len = |q: &[Point], closed: bool| {
        let mut len: f64 = q.windows(2).map(|w| w[0].distance(w[1])).sum();
        if closed && q.len() > 1 {
            len += q[q.len() - 1].distance(q[0]);
        }
        len
    };
    let grid = c
        .smoothed_grid(sigma)
        .filter(|g| g.is_closed() && c.is_closed());
    let (len, mut d): (f64, Vec<f64>) = match grid {
        // Many vertices on a closed contour: the median of evenly strided ones, each read
        // from the grid (the smoothed samples, one a vertex, are not needed), and the grid's
        // length: the cost stops growing with the vertex count.
        Some(g) if vertices.len() > NOISE_MAX_VERTICES => {
            let stride = vertices.len().div_ceil(NOISE_MAX_VERTICES);
            let d = vertices
                .iter()
                .step_by(stride)
                .map(|&k| pts[k].distance(g.point_at(smp[k].s)))
                .collect();
            (closed_len(g.points(), true), d)
        }
        _ => {
            let (q, _) = smooth_with_grid(c, sigma);
            let d = vertices.iter().map(|&k| pts[k].distance(q[k])).collect();
            (closed_len(&q, c.is_closed()), d)
        }
    };
    if !(len > 0.0 && len.is_finite()) {
        return 0.0;
    }
    let mid = d.len() / 2;
    let (_, median, _) = d.select_nth_unstable_by(mid, f64::total_cmp);
    let level = *median / HALF_NORMAL_MEDIAN / len;
    if level.is_finite() {
        level
    } else {
        0.0
    }
}

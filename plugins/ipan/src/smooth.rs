//! Arc-length Gaussian smoothing of the sample positions (paper §2: the detector runs on a
//! smoothed copy so that sample-scale noise does not make corners).

use kurbo::{Point, Vec2};
use shapemorph_core::SampledContour;

/// The kernel is cut at this many standard deviations (weight `e^-8`, about 3e-4).
const CUTOFF: f64 = 4.0;

/// The positions of `c`'s samples convolved with a Gaussian of standard deviation `sigma`
/// (a fraction of the perimeter) in arc length.
///
/// The samples are not uniform (inserted points sit between uniform ones), so each sample is
/// weighted by the arc length it stands for (half its two neighbouring intervals): the sum is
/// the trapezoid rule for the convolution integral along the sample polyline, and does not
/// depend on the sampling density. Closed contours wrap. On an open contour the kernel of a
/// sample shrinks so that it never reaches past an end (`sigma_i = min(sigma, e_i / 4)`, `e_i`
/// the arc length to the nearer end): the kernel stays symmetric, so the ends stay put and
/// nothing near an end is pulled inwards.
pub(crate) fn smooth(c: &SampledContour, sigma: f64) -> Vec<Point> {
    let pts = c.points();
    let n = pts.len();
    if sigma <= 0.0 || n < 3 {
        return pts.to_vec();
    }
    let smp = c.samples();
    let closed = c.is_closed();
    // Arc length each sample stands for.
    let weight: Vec<f64> = (0..n)
        .map(|j| {
            let before = if j > 0 {
                smp[j].s - smp[j - 1].s
            } else if closed {
                c.forward_distance(n - 1, 0)
            } else {
                0.0
            };
            let after = if j + 1 < n {
                smp[j + 1].s - smp[j].s
            } else if closed {
                c.forward_distance(n - 1, 0)
            } else {
                0.0
            };
            0.5 * (before + after)
        })
        .collect();
    let last_s = smp[n - 1].s;
    (0..n)
        .map(|i| {
            let si = smp[i].s;
            let sig = if closed {
                sigma
            } else {
                sigma.min(si.min(last_s - si).max(0.0) / CUTOFF)
            };
            if sig <= 0.0 {
                return pts[i];
            }
            let reach = CUTOFF * sig;
            let inv = 1.0 / (2.0 * sig * sig);
            let p = pts[i];
            let mut wsum = weight[i];
            let mut acc = Vec2::ZERO;
            for forward in [true, false] {
                let mut j = i;
                for _ in 1..n {
                    j = match step(j, n, closed, forward) {
                        Some(j) => j,
                        None => break,
                    };
                    let d = if forward {
                        c.forward_distance(i, j)
                    } else {
                        c.forward_distance(j, i)
                    };
                    // `reach <= 0.4` on closed contours (smoothing <= 0.1), so the two walks
                    // never meet.
                    if d > reach {
                        break;
                    }
                    let g = weight[j] * (-d * d * inv).exp();
                    wsum += g;
                    acc += g * (pts[j] - p);
                }
            }
            if wsum > 0.0 {
                p + acc / wsum
            } else {
                p
            }
        })
        .collect()
}

/// The next sample forwards or backwards, wrapping on closed contours.
#[inline]
pub(crate) fn step(j: usize, n: usize, closed: bool, forward: bool) -> Option<usize> {
    if forward {
        if j + 1 < n {
            Some(j + 1)
        } else if closed {
            Some(0)
        } else {
            None
        }
    } else if j > 0 {
        Some(j - 1)
    } else if closed {
        Some(n - 1)
    } else {
        None
    }
}

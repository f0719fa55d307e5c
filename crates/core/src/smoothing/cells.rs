//! The smoothing grid built: the polyline's exact mean over each cell and their discrete
//! Gaussian convolution (`SmoothedGrid::new`).

use kurbo::{Point, Vec2};

use crate::sampling::SampledContour;

use super::{SmoothedGrid, CUTOFF};

/// The grid step, in standard deviations.
const GRID_STEP: f64 = 0.125;

/// The discrete convolution of the cell means with the symmetric kernel `weights` (`w_0`, then
/// `w_q` for offsets `±q`), normalised by the weights that fall on the grid (all of them on a
/// closed grid, which wraps; fewer near the ends of an open one). The grid is padded by the
/// kernel's reach on each side so that the inner loop does no index arithmetic; each sum is
/// taken in the order `w_0`, then `-q` and `+q` for `q = 1, 2, …`.
fn convolve(raw: &[Point], weights: &[f64], closed: bool) -> Vec<Point> {
    let count = raw.len();
    let reach = weights.len() - 1;
    // `padded[k + reach]` is cell `k` (wrapped on a closed grid, absent past an open end).
    let padded: Vec<Option<Vec2>> = (0..count + 2 * reach)
        .map(|k| {
            let k = k as isize - reach as isize;
            let idx = if closed {
                Some(k.rem_euclid(count as isize) as usize)
            } else {
                usize::try_from(k).ok().filter(|&x| x < count)
            };
            idx.map(|x| raw[x].to_vec2())
        })
        .collect();
    let full = weights[1..].iter().fold(weights[0], |acc, &w| acc + w + w);
    (0..count)
        .map(|j| {
            let c = j + reach;
            let mut acc = padded[c].unwrap_or(Vec2::ZERO) * weights[0];
            if closed || (j >= reach && j + reach < count) {
                for (q, &w) in weights.iter().enumerate().skip(1) {
                    acc += padded[c - q].unwrap_or(Vec2::ZERO) * w;
                    acc += padded[c + q].unwrap_or(Vec2::ZERO) * w;
                }
                return (acc / full).to_point();
            }
            let mut wsum = weights[0];
            for (q, &w) in weights.iter().enumerate().skip(1) {
                for v in [padded[c - q], padded[c + q]].into_iter().flatten() {
                    acc += v * w;
                    wsum += w;
                }
            }
            (acc / wsum).to_point()
        })
        .collect()
}

/// The mean of the polyline of `c` over each grid cell `[(j - ½) h, (j + ½) h]` (wrapping on
/// a closed contour, clipped to `[0, total]` on an open one), integrated exactly piece by
/// piece: a corner between two grid points counts in full, as in the exact integral, where
/// a point sample of the polyline would cut it.
fn cell_means(c: &SampledContour, h: f64, count: usize, total: f64) -> Vec<Point> {
    let smp = c.samples();
    let pts = c.points();
    let n = pts.len();
    let closed = c.is_closed();
    // The polyline's vertices by arc length; a closed one unrolled so that every cell's span
    // (from -h/2 to 1 - h/2) lies on it: the vertices of the period before from the last
    // one at or before 1 - h/2, the period itself, and the next period's first vertex (the
    // segments outside the span add nothing).
    // Only the samples where the polyline bends: it runs straight through the others.
    let all: Vec<usize>;
    let bends = match c.bends() {
        Some(b) if !b.is_empty() => b,
        _ => {
            all = (0..n).collect();
            &all
        }
    };
    let nb = bends.len();
    let verts: Vec<(f64, Point)> = if closed {
        let from = bends
            .partition_point(|&k| smp[k].s <= 1.0 - 0.5 * h)
            .saturating_sub(1);
        let mut v = Vec::with_capacity(2 * nb + 1 - from);
        v.extend(bends[from..].iter().map(|&k| (smp[k].s - 1.0, pts[k])));
        v.extend(bends.iter().map(|&k| (smp[k].s, pts[k])));
        v.push((smp[bends[0]].s + 1.0, pts[bends[0]]));
        v
    } else {
        let mut v: Vec<(f64, Point)> = bends.iter().map(|&k| (smp[k].s, pts[k])).collect();
        // An open polyline's ends are samples 0 and n - 1 (always inserted points).
        if bends[0] != 0 {
            v.insert(0, (smp[0].s, pts[0]));
        }
        if bends[nb - 1] != n - 1 {
            v.push((smp[n - 1].s, pts[n - 1]));
        }
        v
    };
    let (start, end) = if closed {
        (-0.5 * h, 1.0 - 0.5 * h)
    } else {
        (0.0, total)
    };
    let mut sum = vec![Vec2::ZERO; count];
    let mut width = vec![0.0f64; count];
    for w in verts.windows(2) {
        let ((ua, pa), (ub, pb)) = (w[0], w[1]);
        let (lo, hi) = (ua.max(start), ub.min(end));
        if hi <= lo || ub <= ua {
            continue;
        }
        let at = |u: f64| pa.lerp(pb, ((u - ua) / (ub - ua)).clamp(0.0, 1.0));
        let mut u = lo;
        while u < hi {
            // Cell `j` spans [(j - ½) h, (j + ½) h].
            // `as usize` is the floor here (a negative or NaN value saturates to 0), without
            // a libm call.
            let mut j = ((u / h + 0.5) as usize).min(count - 1);
            if j + 1 < count && (j as f64 + 0.5) * h <= u {
                // Rounding put `u` on its cell's upper boundary: it starts the next cell.
                j += 1;
            }
            let upper = (j as f64 + 0.5) * h;
            let v = if j + 1 == count || upper >= hi {
                hi
            } else {
                upper
            };
            sum[j] += (at(u).to_vec2() + at(v).to_vec2()) * (0.5 * (v - u));
            width[j] += v - u;
            u = v;
        }
    }
    (0..count)
        .map(|j| {
            if width[j] > 0.0 {
                (sum[j] / width[j]).to_point()
            } else if j == 0 {
                pts[0]
            } else {
                pts[n - 1]
            }
        })
        .collect()
}

impl SmoothedGrid {
    /// The grid for `c` at `sigma`, or `None` where the exact integral is as cheap (a
    /// kernel spanning only a few samples, or too few samples for the grid to pay).
    pub(crate) fn new(c: &SampledContour, sigma: f64) -> Option<SmoothedGrid> {
        let smp = c.samples();
        let pts = c.points();
        let n = pts.len();
        let closed = c.is_closed();
        let total = if closed { 1.0 } else { smp[n - 1].s };
        if total.is_nan() || total <= 0.0 {
            return None;
        }
        let cells = (total / (GRID_STEP * sigma)).ceil();
        if !(cells.is_finite() && cells <= 4.0 * n as f64) || cells < 16.0 {
            return None;
        }
        let m = cells as usize;
        let h = total / m as f64;
        let count = if closed { m } else { m + 1 };
        let raw = cell_means(c, h, count, total);
        let reach = (CUTOFF * sigma / h).floor() as usize;
        // The cell means are the polyline already blurred by a box of width h (variance
        // h²/12): the discrete kernel makes up the rest of the Gaussian's variance.
        let inner = (sigma * sigma - h * h / 12.0).sqrt();
        let weights: Vec<f64> = (0..=reach)
            .map(|q| {
                let u = q as f64 * h / inner;
                (-0.5 * u * u).exp()
            })
            .collect();
        let smoothed = convolve(&raw, &weights, closed);
        Some(SmoothedGrid {
            pts: smoothed,
            h,
            closed,
            margin: CUTOFF * sigma + 2.0 * h,
            total,
        })
    }
}

//! Arc-length Gaussian smoothing of sample positions (paper §2: the detector runs on a
//! smoothed copy so that sample-scale noise does not make corners; the descriptors may be
//! measured on one so that noise does not add to their normal variance).

use std::sync::Arc;

use kurbo::{Point, Vec2};

use crate::sampling::{SampleKind, SampledContour};

pub(crate) mod grid;

pub use grid::SmoothedGrid;

/// The kernel is cut at this many standard deviations (weight `e^-8`, about 3e-4).
const CUTOFF: f64 = 4.0;

/// The positions of `c`'s samples convolved with a Gaussian of standard deviation `sigma`
/// (a fraction of the perimeter) in arc length, one point per sample.
///
/// The convolution is of the sample polyline (piecewise linear in arc length), so the result
/// depends on the polyline only, not on how densely it is sampled: a polygon smooths to the
/// same curve at 256 or 1024 samples. It is computed on a uniform grid of `sigma / 8` (the
/// polyline's exact mean over each cell, a discrete Gaussian, Catmull-Rom between grid
/// points), within `1e-4 sigma` of the exact integral and in time linear in the samples;
/// where the grid would not pay (a kernel spanning few samples) and near an open contour's
/// ends, the integral is taken exactly, segment by segment in closed form. Closed contours wrap. On an open
/// contour the kernel of a sample shrinks so that it never reaches past an end
/// (`sigma_i = min(sigma, e_i / 4)`, `e_i` the arc length to the nearer end): the kernel stays
/// symmetric, so the ends stay put and nothing near an end is pulled inwards. `sigma <= 0`
/// returns the samples unchanged.
#[must_use]
pub fn smooth_points(c: &SampledContour, sigma: f64) -> Vec<Point> {
    smooth_with_grid(c, sigma).0.to_vec()
}

/// [`smooth_points`], and the grid it read the smoothed curve from where it used one (see
/// [`SmoothedGrid`]), for a caller that walks the smoothed curve at a bounded resolution. The
/// points are shared with the contour's cache (no copy: the stages that smooth at the same
/// scale read the same points).
///
/// ```
/// use shapemorph_core::{smooth_with_grid, Contour, SampledContour, SamplingParams};
/// // A regular star of 5 tips, first tip on +x.
/// let star = |n: usize, r_out: f64, r_in: f64| -> Vec<shapemorph_core::kurbo::Point> {
///     let a = |k: usize| std::f64::consts::TAU * k as f64 / (2 * n) as f64;
///     let r = |k: usize| if k % 2 == 0 { r_out } else { r_in };
///     (0..2 * n).map(|k| shapemorph_core::kurbo::Point::new(r(k) * a(k).cos(), r(k) * a(k).sin())).collect()
/// };
/// let c = Contour::polygon(&star(5, 50.0, 20.0)).unwrap();
/// let s = SampledContour::new(&c, &SamplingParams { samples: 2048 }).unwrap();
/// let (points, grid) = smooth_with_grid(&s, 0.008);
/// assert_eq!(points.len(), s.len());
/// let grid = grid.unwrap();
/// assert_eq!(grid.points().len(), 1000); // a step of sigma / 8 around the perimeter
/// ```
#[must_use]
pub fn smooth_with_grid(
    c: &SampledContour,
    sigma: f64,
) -> (Arc<Vec<Point>>, Option<Arc<SmoothedGrid>>) {
    let pts = c.points();
    if sigma <= 0.0 || pts.len() < 3 {
        return (Arc::new(pts.to_vec()), None);
    }
    let grid = c.smoothed_grid(sigma);
    let out = smoothed_samples(c, sigma, grid.as_deref());
    (out, grid)
}

/// The smoothed position of every sample (kept with the contour, so computed once per
/// `sigma`).
fn smoothed_samples(
    c: &SampledContour,
    sigma: f64,
    grid: Option<&SmoothedGrid>,
) -> Arc<Vec<Point>> {
    c.grid_cache().samples(sigma, || match grid {
        // On a closed grid every sample reads the grid (`smoothed_at` at offset 0, without
        // its per-sample tests).
        Some(g) if g.is_closed() && c.is_closed() => {
            c.samples().iter().map(|smp| g.point_at(smp.s)).collect()
        }
        _ => (0..c.len())
            .map(|i| smoothed_at(c, sigma, grid, i, 0.0))
            .collect(),
    })
}

/// The smoothed point at arc offset `x` past sample `i`: read from the grid where it covers
/// that arc length, else the exact integral ([`smooth_at`]).
fn smoothed_at(
    c: &SampledContour,
    sigma: f64,
    grid: Option<&SmoothedGrid>,
    i: usize,
    x: f64,
) -> Point {
    let s = c.samples()[i].s + x;
    let s = if c.is_closed() && s >= 1.0 {
        s - 1.0
    } else {
        s
    };
    match grid {
        Some(g) if g.covers(s) => g.at(s),
        _ => smooth_at(c, sigma, i, x),
    }
}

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

/// The same smoothed curve as [`smooth_points`], evaluated at every sample and, between two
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

/// The smoothed position of the point at arc offset `x` (at most the segment's length) past
/// sample `i` along the polyline.
fn smooth_at(c: &SampledContour, sigma: f64, i: usize, x: f64) -> Point {
    let pts = c.points();
    let smp = c.samples();
    let n = pts.len();
    let closed = c.is_closed();
    let si = smp[i].s + x;
    let sig = if closed {
        sigma
    } else {
        sigma.min(si.min(smp[n - 1].s - si).max(0.0) / CUTOFF)
    };
    let p = match next_sample(i, n, closed, true) {
        Some(k) if x > 0.0 => {
            let len = c.forward_distance(i, k);
            pts[i].lerp(pts[k], if len > 0.0 { (x / len).min(1.0) } else { 0.0 })
        }
        _ => pts[i],
    };
    if sig <= 0.0 {
        return p;
    }
    let reach = CUTOFF * sig;
    let kernel = Kernel::new(sig);
    let mut wsum = 0.0;
    let mut acc = Vec2::ZERO;
    for forward in [true, false] {
        // Walk the polyline outwards from the point: segment from `a` (arc offset `ua`) to
        // the next sample `k` (offset `ub`). `reach <= 0.4` on closed contours (smoothing
        // <= 0.1), so the two walks never meet.
        let (mut j, mut ua, mut a) = (i, 0.0, Vec2::ZERO);
        // The kernel's integrals at the current segment's start: a segment starts where the
        // one before it ended, so each end is evaluated once.
        let mut at_a = kernel.at(ua);
        let mut first = true;
        for _ in 0..n {
            let (k, ub) = if first && !forward {
                // Backwards, the first segment ends at sample `i` itself.
                (i, x)
            } else {
                let Some(k) = next_sample(j, n, closed, forward) else {
                    break;
                };
                let ub = if forward {
                    c.forward_distance(i, k) - x
                } else {
                    c.forward_distance(k, i) + x
                };
                (k, ub)
            };
            first = false;
            let mut b = pts[k] - p;
            let mut end = ub;
            if ub > reach {
                // Clip the segment where the kernel is cut.
                let f = if ub > ua {
                    (reach - ua) / (ub - ua)
                } else {
                    0.0
                };
                b = a + (b - a) * f;
                end = reach;
            }
            let at_end = kernel.at(end);
            if end > ua {
                let (w, m) = kernel.between(at_a, at_end);
                // ∫ (a + (u - ua) / (end - ua) (b - a)) g(u) du.
                acc += a * w + (b - a) * ((m - ua * w) / (end - ua));
                wsum += w;
            }
            if ub > reach {
                break;
            }
            (j, ua, a) = (k, ub, pts[k] - p);
            at_a = at_end;
        }
    }
    if wsum > 0.0 {
        p + acc / wsum
    } else {
        p
    }
}

/// The Gaussian `g(u) = exp(-u² / 2σ²)` of [`smooth_at`], for its integrals over segments.
struct Kernel {
    sigma: f64,
    /// `1 / (σ √2)`.
    k: f64,
}

/// What an integral over a segment needs of `g` at one end `u`: `erf(u / σ√2)` and
/// `exp(-u² / 2σ²)`.
#[derive(Clone, Copy)]
struct KernelAt {
    erf: f64,
    exp: f64,
}

impl Kernel {
    fn new(sigma: f64) -> Kernel {
        Kernel {
            sigma,
            k: 1.0 / (sigma * std::f64::consts::SQRT_2),
        }
    }

    /// `g`'s integrals at `u` (one `exp` serves both).
    fn at(&self, u: f64) -> KernelAt {
        let x = u * self.k;
        let exp = (-(x * x)).exp();
        KernelAt {
            erf: erf_with(x, exp),
            exp,
        }
    }

    /// `(∫ g, ∫ u g)` over `u` between the two ends.
    fn between(&self, u0: KernelAt, u1: KernelAt) -> (f64, f64) {
        let s = self.sigma;
        let w = s * (0.5 * std::f64::consts::PI).sqrt() * (u1.erf - u0.erf);
        let m = s * s * (u0.exp - u1.exp);
        (w, m)
    }
}

/// The error function, to about 1e-7 (Abramowitz & Stegun 1964, 7.1.26), given
/// `exp(-x²)`.
fn erf_with(x: f64, exp_minus_x2: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let y = 1.0
        - t * (0.254_829_592
            + t * (-0.284_496_736
                + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))))
            * exp_minus_x2;
    if x < 0.0 {
        -y
    } else {
        y
    }
}

/// The fewest vertices (polygon vertices, curve joins) that [`noise_level`] estimates from:
/// an outline of fewer is drawn, not traced or scanned, and its level is 0.
pub const NOISE_MIN_BENDS: usize = 32;

/// Beyond this many vertices on a closed contour, [`noise_level`] takes the median of this
/// many, evenly strided, read from the smoothing grid.
const NOISE_MAX_VERTICES: usize = 4096;

/// `Φ⁻¹(3/4)`: the median of `|e|` for a standard Gaussian `e`.
const HALF_NORMAL_MEDIAN: f64 = 0.674_489_75;

/// The boundary noise of `c` estimated from the contour itself, as a fraction of the length
/// of its smoothed copy (deviation `sigma`, see [`smooth_points`]; noise does not lengthen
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

/// The sample after (`forward`) or before `j` among `n`, wrapping on closed contours.
#[inline]
#[must_use]
pub fn next_sample(j: usize, n: usize, closed: bool, forward: bool) -> Option<usize> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Contour, SamplingParams};
    use shapemorph_fixtures as fixtures;

    /// A circle of `n` vertices, each moved along its radius by a Gaussian of standard
    /// deviation `noise` times the circle's perimeter (Box-Muller on the fixtures' generator).
    fn noisy_circle(n: usize, noise: f64, seed: u64) -> Vec<Point> {
        let mut rng = fixtures::Lcg(seed);
        let r = 50.0;
        let per = std::f64::consts::TAU * r;
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                let u1 = rng.next_f64().max(1e-300);
                let u2 = rng.next_f64();
                let g = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
                let rr = r + noise * per * g;
                Point::new(rr * a.cos(), rr * a.sin())
            })
            .collect()
    }

    /// The estimate recovers the noise put on a circle, at any vertex count (250 to 9000:
    /// fewer and more than the 512 samples, past the 4096 read from the grid), to within a
    /// quarter (the smoothed copy keeps a little of the noise, most where a kernel spans few
    /// vertices); a clean circle's is the curvature's bias (`σ² κ / 2`, 2e-4 here), far
    /// below; a polygon of few vertices has none.
    #[test]
    fn noise_level_recovers_the_noise() {
        for n in [250, 900, 2000, 9000] {
            let clean = noise_level(&sampled(&noisy_circle(n, 0.0, 1), true, 512), 0.008);
            assert!(clean < 5e-4, "{n} vertices, clean: {clean}");
            for noise in [0.003, 0.01, 0.02] {
                for seed in 1..4 {
                    let c = sampled(&noisy_circle(n, noise, seed), true, 512);
                    let got = noise_level(&c, 0.008);
                    assert!(
                        (got / noise - 1.0).abs() < 0.25,
                        "{n} vertices, noise {noise}, seed {seed}: {got}"
                    );
                }
            }
        }
        let square = sampled(&fixtures::square(3.0), true, 512);
        assert_eq!(noise_level(&square, 0.008), 0.0);
        let star = sampled(&fixtures::star(7, 10.0, 4.0), true, 512);
        assert_eq!(noise_level(&star, 0.008), 0.0);
        // 100 vertices, every one a corner (a jagged star): fewer than one a deviation.
        let jagged = sampled(&fixtures::star(50, 10.0, 9.0), true, 512);
        assert_eq!(noise_level(&jagged, 0.008), 0.0);
        // Its vertices are corners to the smoothing at 0.008, and the median sees them.
        assert!(noise_level(&jagged, 0.02) > 0.005);
        // No smoothing, no estimate.
        assert_eq!(
            noise_level(&sampled(&noisy_circle(600, 0.01, 1), true, 512), 0.0),
            0.0
        );
    }

    /// The estimate does not depend on the outline's placement, size or start point, nor on
    /// its direction; an open outline has one too.
    #[test]
    fn noise_level_is_invariant() {
        let pts = noisy_circle(700, 0.005, 9);
        let base = noise_level(&sampled(&pts, true, 512), 0.008);
        let moved: Vec<Point> = pts
            .iter()
            .map(|p| Point::new(3.0 * p.y - 100.0, -3.0 * p.x + 7.0))
            .collect();
        let reversed: Vec<Point> = pts.iter().rev().copied().collect();
        let started = fixtures::rotate_start(&pts, 123);
        for other in [moved, reversed, started] {
            let got = noise_level(&sampled(&other, true, 512), 0.008);
            assert!((got / base - 1.0).abs() < 1e-3, "{got} against {base}");
        }
        let open = noise_level(&sampled(&pts, false, 512), 0.008);
        assert!((open / base - 1.0).abs() < 0.1, "{open} against {base}");
    }

    fn sampled(points: &[Point], closed: bool, n: usize) -> SampledContour {
        let c = Contour::from_points(points, closed).unwrap();
        SampledContour::new(&c, &SamplingParams { samples: n }).unwrap()
    }

    #[test]
    fn the_grid_follows_the_exact_integral() {
        for (shape, closed) in [
            (fixtures::star(5, 50.0, 20.0), true),
            (fixtures::star(7, 50.0, 45.0), false),
            (
                (0..300)
                    .map(|k| {
                        let a = std::f64::consts::TAU * k as f64 / 300.0;
                        let r = 40.0 + 6.0 * (9.0 * a).sin() + 2.0 * (31.0 * a).cos();
                        Point::new(r * a.cos(), r * a.sin())
                    })
                    .collect(),
                true,
            ),
        ] {
            for sigma in [0.004, 0.008, 0.03] {
                let c = sampled(&shape, closed, 1024);
                let grid = smooth_points(&c, sigma);
                let worst = (0..c.len())
                    .map(|i| (grid[i] - smooth_at(&c, sigma, i, 0.0)).hypot())
                    .fold(0.0, f64::max);
                // Positions are in the normalised frame (perimeter 1).
                println!("sigma {sigma}: {worst:e} ({:e} sigma)", worst / sigma);
                assert!(worst < 2e-4 * sigma, "sigma {sigma}: off by {worst}");
            }
        }
    }

    /// IPAN skips the grid points less than `d_min` of arc length from an apex, as nearer
    /// than `d_min`: that needs neighbouring grid points of a closed contour no farther apart
    /// than one step of arc length. Jagged and spiky outlines, where cell means move fastest.
    #[test]
    fn grid_points_are_at_most_a_step_apart() {
        let mut rng = fixtures::Lcg(5);
        let shapes = [
            fixtures::star(5, 50.0, 20.0),
            fixtures::star(40, 50.0, 5.0),
            fixtures::random_polygon(&mut rng, 400, 50.0),
            fixtures::random_polygon(&mut rng, 3000, 50.0),
        ];
        let mut grids = 0;
        for shape in &shapes {
            for (samples, sigma) in [(4096, 0.008), (8192, 0.002), (2048, 0.03)] {
                let c = sampled(shape, true, samples);
                let Some(g) = c.smoothed_grid(sigma) else {
                    continue;
                };
                grids += 1;
                let (p, h) = (g.points(), g.step());
                for j in 0..p.len() {
                    let d = (p[(j + 1) % p.len()] - p[j]).hypot();
                    assert!(d <= h * (1.0 + 1e-9), "step {j}: {d} > {h}");
                }
            }
        }
        assert_eq!(grids, 12);
    }

    #[test]
    fn straight_line_stays_put_and_ends_are_fixed() {
        let line = [Point::new(0.0, 0.0), Point::new(10.0, 0.0)];
        let s = sampled(&line, false, 64);
        let q = smooth_points(&s, 0.05);
        for (a, b) in s.points().iter().zip(&q) {
            assert!(
                (a.y - b.y).abs() < 1e-12 && (a.x - b.x).abs() < 1e-6,
                "{a:?} {b:?}"
            );
        }
        assert_eq!(q[0], s.points()[0]);
        assert_eq!(q[q.len() - 1], s.points()[s.len() - 1]);
    }

    #[test]
    fn marked_polylines_hold_the_marks_and_not_the_density() {
        let star = fixtures::star(5, 50.0, 20.0);
        let polylines: Vec<(Vec<Point>, Vec<usize>, SampledContour)> = [300, 1024, 8192]
            .into_iter()
            .map(|n| {
                let c = sampled(&star, true, n);
                // The star's tips and notches: inserted samples.
                let marks: Vec<usize> = (0..c.len())
                    .filter(|&k| c.samples()[k].kind.is_inserted())
                    .collect();
                let (pts, at) = smooth_marked(&c, 0.008, &marks);
                for (&k, &v) in marks.iter().zip(&at) {
                    let want = smoothed_samples(&c, 0.008, c.smoothed_grid(0.008).as_deref())[k];
                    assert!((pts[v] - want).hypot() < 1e-15, "mark {k} at {n} samples");
                }
                (pts, at, c)
            })
            .collect();
        // The same grid and the same marks at every density, to rounding (a mark that falls
        // on a grid point may land on either side of it: the two points coincide).
        let length = |p: &[Point]| {
            (0..p.len())
                .map(|k| (p[(k + 1) % p.len()] - p[k]).hypot())
                .sum::<f64>()
        };
        let (base, base_at, _) = &polylines[0];
        for (pts, at, _) in &polylines[1..] {
            assert_eq!(pts.len(), base.len());
            assert!(at.iter().zip(base_at).all(|(a, b)| a.abs_diff(*b) <= 1));
            for (&a, &b) in at.iter().zip(base_at) {
                assert!((pts[a] - base[b]).hypot() < 1e-12);
            }
            assert!((length(pts) - length(base)).abs() < 1e-12);
        }
        // Marks out of order, or past the end: the dense polyline, every mark a vertex.
        let c = &polylines[1].2;
        let (pts, at) = smooth_marked(c, 0.008, &[9, 3, c.len() + 5]);
        assert_eq!(at.len(), 3);
        assert!(at.iter().all(|&v| v < pts.len()));
        assert!(at[0] > at[1] && at[2] == *at.iter().max().unwrap());
    }

    #[test]
    fn independent_of_sampling_density() {
        let star = fixtures::star(5, 50.0, 20.0);
        let a = sampled(&star, true, 256);
        let b = sampled(&star, true, 1024);
        let qa = smooth_points(&a, 0.01);
        let qb = smooth_points(&b, 0.01);
        // The star's vertices are samples of both: compare there.
        for (i, x) in a.samples().iter().enumerate() {
            if x.kind.is_inserted() {
                let j = b
                    .samples()
                    .iter()
                    .position(|y| (y.u - x.u).abs() < 1e-12)
                    .unwrap();
                assert!((qa[i] - qb[j]).hypot() < 1e-6, "{:?} {:?}", qa[i], qb[j]);
            }
        }
        // A corner is pulled inwards: smoothing moves the tip towards the centre.
        let tip = a
            .samples()
            .iter()
            .position(|x| x.kind.is_inserted())
            .unwrap();
        assert!(qa[tip].to_vec2().hypot() < a.points()[tip].to_vec2().hypot());
        let (dense, at) = smooth_dense(&a, 0.01);
        assert!(dense.len() >= a.len());
        for (i, k) in at.iter().enumerate() {
            assert!((dense[*k] - qa[i]).hypot() < 1e-12);
        }
    }
}

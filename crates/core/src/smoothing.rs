//! Arc-length Gaussian smoothing of sample positions (paper §2: the detector runs on a
//! smoothed copy so that sample-scale noise does not make corners; the descriptors may be
//! measured on one so that noise does not add to their normal variance).

use kurbo::{Point, Vec2};

use crate::sampling::SampledContour;

/// The kernel is cut at this many standard deviations (weight `e^-8`, about 3e-4).
const CUTOFF: f64 = 4.0;

/// The positions of `c`'s samples convolved with a Gaussian of standard deviation `sigma`
/// (a fraction of the perimeter) in arc length, one point per sample.
///
/// The convolution integral is taken exactly along the sample polyline (piecewise linear in
/// arc length: each segment contributes closed-form integrals of the Gaussian and of `u` times
/// it), so the result depends on the polyline only, not on how densely it is sampled: a
/// polygon smooths to the same curve at 256 or 1024 samples. Closed contours wrap. On an open
/// contour the kernel of a sample shrinks so that it never reaches past an end
/// (`sigma_i = min(sigma, e_i / 4)`, `e_i` the arc length to the nearer end): the kernel stays
/// symmetric, so the ends stay put and nothing near an end is pulled inwards. `sigma <= 0`
/// returns the samples unchanged.
#[must_use]
pub fn smooth_points(c: &SampledContour, sigma: f64) -> Vec<Point> {
    let pts = c.points();
    if sigma <= 0.0 || pts.len() < 3 {
        return pts.to_vec();
    }
    (0..pts.len())
        .map(|i| smooth_at(c, sigma, i, 0.0))
        .collect()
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
    let mut out = Vec::with_capacity(2 * n);
    let mut at = Vec::with_capacity(n);
    for i in 0..n {
        at.push(out.len());
        out.push(smooth_at(c, sigma, i, 0.0));
        if let Some(k) = next_sample(i, n, closed, true).filter(|_| closed || i + 1 < n) {
            let len = c.forward_distance(i, k);
            let parts = (len / (DENSE * sigma)).ceil();
            if parts > 1.0 && parts.is_finite() {
                let parts = parts as usize;
                for q in 1..parts {
                    out.push(smooth_at(c, sigma, i, len * q as f64 / parts as f64));
                }
            }
        }
    }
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
    let mut wsum = 0.0;
    let mut acc = Vec2::ZERO;
    for forward in [true, false] {
        // Walk the polyline outwards from the point: segment from `a` (arc offset `ua`) to
        // the next sample `k` (offset `ub`). `reach <= 0.4` on closed contours (smoothing
        // <= 0.1), so the two walks never meet.
        let (mut j, mut ua, mut a) = (i, 0.0, Vec2::ZERO);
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
            if end > ua {
                let (w, m) = segment_integrals(ua, end, sig);
                // ∫ (a + (u - ua) / (end - ua) (b - a)) g(u) du.
                acc += a * w + (b - a) * ((m - ua * w) / (end - ua));
                wsum += w;
            }
            if ub > reach {
                break;
            }
            (j, ua, a) = (k, ub, pts[k] - p);
        }
    }
    if wsum > 0.0 {
        p + acc / wsum
    } else {
        p
    }
}

/// `(∫ g, ∫ u g)` over `u` in `[u0, u1]` for `g(u) = exp(-u² / 2σ²)`.
fn segment_integrals(u0: f64, u1: f64, sigma: f64) -> (f64, f64) {
    let k = 1.0 / (sigma * std::f64::consts::SQRT_2);
    let w = sigma * (0.5 * std::f64::consts::PI).sqrt() * (erf(u1 * k) - erf(u0 * k));
    let m = sigma * sigma * ((-(u0 * k).powi(2)).exp() - (-(u1 * k).powi(2)).exp());
    (w, m)
}

/// The error function, to about 1e-7 (Abramowitz & Stegun 1964, 7.1.26).
fn erf(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let y = 1.0
        - t * (0.254_829_592
            + t * (-0.284_496_736
                + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))))
            * (-x * x).exp();
    if x < 0.0 {
        -y
    } else {
        y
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
    use crate::{fixtures, Contour, SamplingParams};

    fn sampled(points: &[Point], closed: bool, n: usize) -> SampledContour {
        let c = Contour::from_points(points, closed).unwrap();
        SampledContour::new(&c, &SamplingParams { samples: n }).unwrap()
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

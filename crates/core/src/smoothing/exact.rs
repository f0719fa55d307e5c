//! The exact integral: the walk along the polyline from a point, outwards both ways, each
//! segment integrated against the kernel in closed form.

use kurbo::{Point, Vec2};

use crate::sampling::SampledContour;

use super::kernel::Kernel;
use super::{next_sample, CUTOFF};

/// The smoothed position of the point at arc offset `x` (at most the segment's length) past
/// sample `i` along the polyline.
pub(super) fn smooth_at(c: &SampledContour, sigma: f64, i: usize, x: f64) -> Point {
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

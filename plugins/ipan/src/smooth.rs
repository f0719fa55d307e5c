//! The unit the detector measures its Euclidean parameters in (the smoothing itself is the
//! core's, shared with the descriptor).

use kurbo::Point;
use shapemorph_core::SampledContour;

/// The length of the polyline through `q` (closed when `c` is) over the length of `c`'s
/// sample polyline.
pub(crate) fn length_ratio(c: &SampledContour, q: &[Point]) -> f64 {
    let n = q.len();
    if n < 2 {
        return 1.0;
    }
    let mut len: f64 = q.windows(2).map(|w| w[0].distance(w[1])).sum();
    if c.is_closed() {
        len += q[n - 1].distance(q[0]);
    }
    let total = c.polyline_len();
    if total > 0.0 && len > 0.0 && len.is_finite() {
        (len / total).min(1.0)
    } else {
        1.0
    }
}

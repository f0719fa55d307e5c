//! The joint simplification: Douglas-Peucker on the source and target polygons at once.

use kurbo::Point;

use crate::geom::{self, bbox_diagonal, Chord};

/// Which vertices of the corresponding polygons `a` and `b` to keep: every anchor, and
/// between consecutive anchors (cyclically when `closed`) the vertices Douglas-Peucker keeps
/// when a vertex counts as far from a chord if it is farther than `rel` of its own polygon's
/// bounding-box diagonal in either polygon.
pub(super) fn simplify_jointly(
    a: &[Point],
    b: &[Point],
    anchors: &[usize],
    closed: bool,
    rel: f64,
) -> Vec<bool> {
    let n = a.len();
    let (ta, tb) = (rel * bbox_diagonal(a), rel * bbox_diagonal(b));
    let mut keep = vec![false; n];
    let mut ends: Vec<usize> = anchors.iter().copied().filter(|&k| k < n).collect();
    ends.sort_unstable();
    ends.dedup();
    if ends.is_empty() {
        ends.push(0);
    }
    if !closed {
        ends.push(n - 1);
        ends.dedup();
    }
    for &k in &ends {
        keep[k] = true;
    }
    // Squared distances over squared tolerances: the same order as the distances over the
    // tolerances, without a root or a division a vertex.
    let (wa, wb) = (1.0 / (ta * ta), 1.0 / (tb * tb));
    let spans: Vec<(usize, usize)> = if closed {
        let m = ends.len();
        (0..m)
            .map(|x| {
                let (i, j) = (ends[x], ends[(x + 1) % m]);
                (i, if j > i { j } else { j + n })
            })
            .collect()
    } else {
        ends.windows(2).map(|w| (w[0], w[1])).collect()
    };
    let dp = JointDp { a, b, wa, wb };
    for k in dp.spans(&spans) {
        keep[k] = true;
    }
    keep
}

/// Spans at least this long split in parallel once their farthest vertex is found.
const PARALLEL_SPAN: usize = 4096;

/// Douglas-Peucker on two corresponding polygons at once: a vertex is far from a chord when
/// either polygon's squared distance, times that polygon's weight, exceeds 1.
struct JointDp<'a> {
    a: &'a [Point],
    b: &'a [Point],
    wa: f64,
    wb: f64,
}

impl JointDp<'_> {
    /// The vertices kept strictly inside the spans `(i, j)` (indices past the end wrap once);
    /// spans and their halves run in parallel where the `rayon` feature is on. The kept set
    /// is the same whatever the thread count; only the order of the list varies with it.
    fn spans(&self, spans: &[(usize, usize)]) -> Vec<usize> {
        match spans {
            [] => Vec::new(),
            [(i, j)] => self.span(*i, *j),
            _ => {
                let (l, r) = spans.split_at(spans.len() / 2);
                let (mut l, r) = crate::parallel::join(|| self.spans(l), || self.spans(r));
                l.extend(r);
                l
            }
        }
    }

    /// The vertices kept strictly inside the span `(i, j)` ([`geom::douglas_peucker`];
    /// halves of spans at least [`PARALLEL_SPAN`] long run in parallel).
    fn span(&self, i: usize, j: usize) -> Vec<usize> {
        let n = self.a.len();
        // Spans run at most once round (`j < i + n`): one subtraction wraps an index.
        let at = |k: usize| if k >= n { k - n } else { k };
        let split = |i: usize, j: usize, errors: &mut Vec<f64>| self.split(i, j, errors);
        let mut kept = geom::douglas_peucker(i, j, Some(PARALLEL_SPAN), &split);
        for k in &mut kept {
            *k = at(*k);
        }
        kept
    }

    /// The vertex strictly inside the span `(i, j)` of the first largest error, when that
    /// error is over 1; `errors` is scratch.
    fn split(&self, i: usize, j: usize, errors: &mut Vec<f64>) -> Option<usize> {
        let &JointDp { a, b, wa, wb } = self;
        if j <= i + 1 {
            return None;
        }
        let n = a.len();
        let at = |k: usize| if k >= n { k - n } else { k };
        let (ca, cb) = (
            Chord::new(a[at(i)], a[at(j)]),
            Chord::new(b[at(i)], b[at(j)]),
        );
        // The span's errors, computed in one loop without a branch (it vectorises), then
        // searched. The interior `i + 1 .. j` as at most two runs of the arrays, in order.
        errors.clear();
        let first = (i + 1).min(n)..j.min(n);
        let second = (i + 1).max(n) - n..j.saturating_sub(n);
        for run in [first, second] {
            errors.extend(a[run.clone()].iter().zip(&b[run]).map(|(&pa, &pb)| {
                let (ea, eb) = (ca.distance_sq(pa) * wa, cb.distance_sq(pb) * wb);
                // A plain select, not `f64::max` (no NaN here: the points are finite).
                if ea > eb {
                    ea
                } else {
                    eb
                }
            }));
        }
        // The first largest error over 1 (the same vertex the step-by-step search chose).
        let mut best = (0usize, 1.0f64);
        for (x, &e) in errors.iter().enumerate() {
            if e > best.1 {
                best = (i + 1 + x, e);
            }
        }
        (best.1 > 1.0).then_some(best.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Douglas-Peucker on two polygons at once, written plainly: recursion, kurbo's nearest
    /// point on a line for the distances, and the first largest of `d / tolerance` over 1.
    fn plain_joint_dp(
        a: &[Point],
        b: &[Point],
        anchors: &[usize],
        closed: bool,
        rel: f64,
    ) -> Vec<bool> {
        use kurbo::{Line, ParamCurveNearest};
        let n = a.len();
        let (ta, tb) = (rel * bbox_diagonal(a), rel * bbox_diagonal(b));
        let mut keep = vec![false; n];
        let mut ends: Vec<usize> = anchors.to_vec();
        if !closed {
            ends.push(n - 1);
        }
        for &k in &ends {
            keep[k] = true;
        }
        fn rec(a: &[Point], b: &[Point], t: (f64, f64), i: usize, j: usize, keep: &mut [bool]) {
            let n = a.len();
            let mut best = (0, 1.0);
            for k in i + 1..j {
                let d = |v: &[Point], tol: f64| {
                    Line::new(v[i % n], v[j % n])
                        .nearest(v[k % n], 0.0)
                        .distance_sq
                        .sqrt()
                        / tol
                };
                let e = d(a, t.0).max(d(b, t.1));
                if e > best.1 {
                    best = (k, e);
                }
            }
            if best.1 > 1.0 {
                keep[best.0 % n] = true;
                rec(a, b, t, i, best.0, keep);
                rec(a, b, t, best.0, j, keep);
            }
        }
        let m = ends.len();
        for x in 0..if closed { m } else { m - 1 } {
            let (i, j) = (ends[x], ends[(x + 1) % m]);
            let j = if j > i { j } else { j + n };
            rec(a, b, (ta, tb), i, j, &mut keep);
        }
        keep
    }

    /// The joint simplification keeps what the plain recursion keeps, on noisy polygons long
    /// enough for its spans to split in parallel, closed (a span wrapping past the end) and
    /// open, with one anchor and with several; and the same on one thread as on the pool.
    #[test]
    fn joint_simplification_is_plain_douglas_peucker() {
        let mut rng = shapemorph_fixtures::Lcg(17);
        let n = 3 * PARALLEL_SPAN + 123;
        let noisy = |rng: &mut shapemorph_fixtures::Lcg, lobes: f64, noise: f64| -> Vec<Point> {
            (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    let r = 100.0 + 20.0 * (lobes * a).sin() + rng.range(-noise, noise);
                    Point::new(r * a.cos(), r * a.sin())
                })
                .collect()
        };
        let a = noisy(&mut rng, 5.0, 0.2);
        let b = noisy(&mut rng, 3.0, 0.0);
        for (anchors, closed) in [
            (vec![n - 500], true),
            (vec![0, 4000, 4001, 9000, n - 7], true),
            (vec![0, 2500, 11_000], false),
        ] {
            let plain = plain_joint_dp(&a, &b, &anchors, closed, 1e-4);
            let fast = simplify_jointly(&a, &b, &anchors, closed, 1e-4);
            let kept = fast.iter().filter(|k| **k).count();
            assert!(kept > n / 4 && kept < n, "{kept} of {n} kept");
            assert!(fast == plain, "anchors {anchors:?}, closed {closed}");
            #[cfg(feature = "rayon")]
            {
                let one = rayon::ThreadPoolBuilder::new()
                    .num_threads(1)
                    .build()
                    .unwrap()
                    .install(|| simplify_jointly(&a, &b, &anchors, closed, 1e-4));
                assert!(one == fast);
            }
        }
    }
}

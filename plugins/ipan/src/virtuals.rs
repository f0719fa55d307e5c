//! Virtual feature points (paper §5): extra features so that the polygon through the features
//! approximates the contour within a tolerance (Douglas-Peucker on the samples).

use kurbo::Point;
use shapemorph_core::SampledContour;

/// Two deviations or lengths closer than this (perimeter fractions) are a tie. It sits far
/// above floating-point noise (about 1e-16) and the error of kurbo's Bézier circle (about
/// 1e-11), and far below any difference a shape can show at the sampling density, so ties
/// between symmetric samples break by a rule rather than by rounding.
const TIE: f64 = 1e-9;

/// Distance from `p` to the segment `a b`.
fn segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let ab = b - a;
    let len2 = ab.hypot2();
    if len2 <= 0.0 {
        return p.distance(a);
    }
    let t = ((p - a).dot(ab) / len2).clamp(0.0, 1.0);
    p.distance(a + t * ab)
}

/// The samples strictly between features `i` and `j`, walking forward (wrapping on closed
/// contours).
fn interior(c: &SampledContour, i: usize, j: usize) -> impl Iterator<Item = usize> {
    let n = c.len();
    let count = if j > i { j - i - 1 } else { n - i - 1 + j };
    (1..=count).map(move |k| (i + k) % n)
}

/// The interior sample of gap `i -> j` farthest from the chord, and its distance; ties go
/// to the first along the gap (a rule that does not depend on where the contour starts).
fn farthest(c: &SampledContour, i: usize, j: usize) -> Option<(usize, f64)> {
    let pts = c.points();
    let (a, b) = (pts[i], pts[j]);
    let mut best: Option<(usize, f64)> = None;
    for k in interior(c, i, j) {
        let d = segment_distance(pts[k], a, b);
        if best.is_none_or(|(_, bd)| d > bd + TIE) {
            best = Some((k, d));
        }
    }
    best
}

/// Douglas-Peucker on gap `i -> j`: the samples it adds, in no particular order.
fn douglas_peucker(c: &SampledContour, i: usize, j: usize, tol: f64, out: &mut Vec<usize>) {
    let mut stack = vec![(i, j)];
    while let Some((a, b)) = stack.pop() {
        if let Some((k, d)) = farthest(c, a, b) {
            if d > tol {
                out.push(k);
                stack.push((a, k));
                stack.push((k, b));
            }
        }
    }
}

/// The virtual features to add to `features` (sorted sample indices; on an open contour they
/// include both ends), sorted.
///
/// A closed contour with no feature is anchored at its sample farthest from its centroid
/// (ties: an inserted point, then the lowest index), one with a single feature also at the
/// sample farthest from it; every gap between consecutive features then gets Douglas-Peucker
/// with tolerance `tol`. A closed contour left with fewer than `min_features` features has its
/// longest gap (by arc length) split at the sample farthest from its chord, or at its arc
/// midpoint when the gap is straight, until it has enough.
pub(crate) fn virtual_features(
    c: &SampledContour,
    features: &[usize],
    tol: f64,
    min_features: usize,
) -> Vec<usize> {
    let n = c.len();
    let pts = c.points();
    let mut added = Vec::new();
    if !c.is_closed() {
        for w in features.windows(2) {
            douglas_peucker(c, w[0], w[1], tol, &mut added);
        }
        added.sort_unstable();
        return added;
    }
    let mut anchors = features.to_vec();
    if anchors.is_empty() {
        let centre = c.moments().range(0.0, c.polyline_len()).mean();
        let smp = c.samples();
        let dist: Vec<f64> = pts.iter().map(|p| p.distance(centre)).collect();
        let far = dist.iter().copied().fold(0.0, f64::max);
        let first = (0..n)
            .filter(|&k| dist[k] >= far - TIE)
            .min_by_key(|&k| (!smp[k].kind.is_inserted(), k))
            .unwrap_or(0);
        anchors.push(first);
        added.push(first);
    }
    if anchors.len() == 1 {
        let a = anchors[0];
        // The whole loop as one gap: its "chord" is the point itself.
        if let Some((b, _)) = farthest(c, a, a) {
            anchors.push(b);
            anchors.sort_unstable();
            added.push(b);
        }
    }
    let m = anchors.len();
    if m >= 2 {
        for k in 0..m {
            douglas_peucker(c, anchors[k], anchors[(k + 1) % m], tol, &mut added);
        }
    }
    let mut all: Vec<usize> = anchors
        .iter()
        .copied()
        .chain(added.iter().copied())
        .collect();
    all.sort_unstable();
    all.dedup();
    let target = min_features.min(n);
    while all.len() < target && all.len() >= 2 {
        let Some(k) = split_longest_gap(c, &all) else {
            break;
        };
        added.push(k);
        let at = all.partition_point(|&x| x < k);
        all.insert(at, k);
    }
    added.sort_unstable();
    added.dedup();
    added
}

/// The sample that splits the longest gap between consecutive features of `all` (sorted, at
/// least 2): the farthest from the chord, or the nearest to the gap's arc midpoint when the
/// gap is straight. Ties between gaps go to the lowest start index.
fn split_longest_gap(c: &SampledContour, all: &[usize]) -> Option<usize> {
    let m = all.len();
    let mut best: Option<(usize, usize, f64)> = None;
    for k in 0..m {
        let (i, j) = (all[k], all[(k + 1) % m]);
        if interior(c, i, j).next().is_none() {
            continue;
        }
        let len = c.forward_distance(i, j);
        if best.is_none_or(|(_, _, bl)| len > bl + TIE) {
            best = Some((i, j, len));
        }
    }
    let (i, j, len) = best?;
    match farthest(c, i, j) {
        Some((k, d)) if d > TIE => Some(k),
        _ => {
            let mid = 0.5 * len;
            let mut pick: Option<(usize, f64)> = None;
            for k in interior(c, i, j) {
                let off = (c.forward_distance(i, k) - mid).abs();
                if pick.is_none_or(|(_, bo)| off < bo - TIE) {
                    pick = Some((k, off));
                }
            }
            pick.map(|(k, _)| k)
        }
    }
}

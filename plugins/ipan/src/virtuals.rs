//! Virtual feature points (paper §5): extra features so that the polygon through the features
//! approximates the contour within a tolerance (Douglas-Peucker on the samples, or on the
//! smoothing grid of a dense closed contour: [`Outline`]).

use kurbo::Point;
use shapemorph_core::geom::{self, segment_distance};
use shapemorph_core::{SampledContour, SmoothedGrid};

use crate::corners::nearest_to_arc;

/// The copy of the contour the virtual features are measured on.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Outline<'a> {
    /// A point a sample (the smoothed samples, or the raw ones).
    Samples(&'a [Point]),
    /// The grid of a closed contour's smoothed curve, where it has fewer points than the
    /// contour has samples: a sample's point is read from it, and the points a gap's chord
    /// is measured against are the grid points inside the gap, each standing for the sample
    /// nearest it. The cost then does not grow with the sample count.
    Grid(&'a SmoothedGrid),
}

impl Outline<'_> {
    /// The point of sample `k`.
    fn at(&self, c: &SampledContour, k: usize) -> Point {
        match self {
            Outline::Samples(p) => p[k],
            Outline::Grid(g) => g.point_at(c.samples()[k].s),
        }
    }
}

/// Two deviations or lengths closer than this (perimeter fractions) are a tie. It sits above
/// floating-point noise (about 1e-16), the error of kurbo's Bézier circle (about 1e-11) and
/// that of the smoothing grid (about 1e-4 of its deviation, a few 1e-7), and far below any
/// difference a shape can show at the sampling density (a sample step is 2e-3 at 512
/// samples), so ties between symmetric samples break by a rule rather than by rounding.
const TIE: f64 = 1e-5;

/// The samples strictly between features `i` and `j`, walking forward (wrapping on closed
/// contours).
fn interior(c: &SampledContour, i: usize, j: usize) -> impl Iterator<Item = usize> {
    let n = c.len();
    let count = if j > i { j - i - 1 } else { n - i - 1 + j };
    (1..=count).map(move |k| (i + k) % n)
}

/// Two bumps of a gap whose deviations from the chord differ by less than this fraction of
/// the largest are a tie. Sampled maxima are off the true ones by up to about 1e-4 of the
/// perimeter at 256 samples, so without it a mirror-symmetric gap (the two lobes of a bean)
/// would split at whichever lobe the samples happen to favour.
const BUMP_TIE: f64 = 1e-3;

/// The interior sample of gap `i -> j` farthest from the chord, and its distance: the first
/// along the gap (a rule that does not depend on where the contour starts) of the local
/// maxima of the distance that come within [`BUMP_TIE`] of the largest.
fn farthest(c: &SampledContour, o: Outline<'_>, i: usize, j: usize) -> Option<(usize, f64)> {
    let pts = match o {
        Outline::Samples(pts) => pts,
        Outline::Grid(g) => return farthest_on_grid(c, g, i, j),
    };
    let (a, b) = (pts[i], pts[j]);
    let dev: Vec<(usize, f64)> = interior(c, i, j)
        .map(|k| (k, segment_distance(pts[k], a, b)))
        .collect();
    first_top(&dev)
}

/// Of `dev` (candidates along a gap and their deviations), the first local maximum that
/// comes within [`BUMP_TIE`] of the largest.
fn first_top<T: Copy>(dev: &[(T, f64)]) -> Option<(T, f64)> {
    let top = dev.iter().map(|x| x.1).fold(f64::NEG_INFINITY, f64::max);
    if dev.is_empty() {
        return None;
    }
    let floor = top - (BUMP_TIE * top).max(TIE);
    // The chord's ends have deviation 0, so a maximum next to them is still a local one.
    let m = dev.len();
    (0..m)
        .find(|&k| {
            let d = dev[k].1;
            let left = if k > 0 { dev[k - 1].1 } else { 0.0 };
            let right = if k + 1 < m { dev[k + 1].1 } else { 0.0 };
            d >= floor && d >= left && d >= right
        })
        .map(|k| dev[k])
}

/// [`farthest`] on the grid ([`Outline::Grid`]): the grid points strictly inside gap
/// `i -> j` (the whole turn when `i == j`) against the chord between the two samples'
/// points; the sample nearest the chosen grid point (inside the gap) and its deviation.
fn farthest_on_grid(
    c: &SampledContour,
    g: &SmoothedGrid,
    i: usize,
    j: usize,
) -> Option<(usize, f64)> {
    let o = Outline::Grid(g);
    let (a, b) = (o.at(c, i), o.at(c, j));
    let (pts, h) = (g.points(), g.step());
    let m = pts.len();
    let si = c.samples()[i].s;
    let len = if i == j {
        1.0
    } else {
        c.forward_distance(i, j)
    };
    // `as usize` is the floor of the non-negative ratio.
    let first = (si / h) as usize + 1;
    let dev: Vec<(f64, f64)> = (first..first + m)
        .map(|k| (k as f64 * h - si, k % m))
        .take_while(|&(x, _)| x < len)
        .map(|(x, k)| (x, segment_distance(pts[k], a, b)))
        .collect();
    let (x, d) = first_top(&dev)?;
    let n = c.len();
    // Samples strictly inside the gap: forward of `i` by fewer steps than `j` is.
    let span = if i == j { n } else { (j + n - i) % n };
    let inside = |k: usize| k != i && (k + n - i) % n < span;
    let (mut k, _) = nearest_to_arc(c, si + x);
    if k == i {
        k = (k + 1) % n;
    } else if k == j {
        k = (k + n - 1) % n;
    }
    inside(k).then_some((k, d))
}

/// Douglas-Peucker on gap `i -> j`: the samples it adds, in no particular order.
fn douglas_peucker(
    c: &SampledContour,
    o: Outline<'_>,
    i: usize,
    j: usize,
    tol: f64,
    out: &mut Vec<usize>,
) {
    let split = |a: usize, b: usize, _: &mut ()| {
        farthest(c, o, a, b).and_then(|(k, d)| (d > tol).then_some(k))
    };
    out.extend(geom::douglas_peucker(i, j, None, &split));
}

/// The virtual features to add to `features` (sorted sample indices; on an open contour they
/// include both ends), sorted.
///
/// A closed contour with no feature is anchored at the two inserted points farthest apart
/// (see [`diameter`]), one with a single feature also at the sample farthest from it; every gap between consecutive features then gets Douglas-Peucker
/// with tolerance `tol`. A closed contour left with fewer than `min_features` features has its
/// longest gap (by arc length) split at the sample farthest from its chord, or at its arc
/// midpoint when the gap is straight, until it has enough.
pub(crate) fn virtual_features(
    c: &SampledContour,
    o: Outline<'_>,
    features: &[usize],
    tol: f64,
    min_features: usize,
) -> Vec<usize> {
    let n = c.len();
    let mut added = Vec::new();
    if !c.is_closed() {
        for w in features.windows(2) {
            douglas_peucker(c, o, w[0], w[1], tol, &mut added);
        }
        added.sort_unstable();
        return added;
    }
    let mut anchors = features.to_vec();
    if anchors.is_empty() {
        for k in diameter(c, o) {
            anchors.push(k);
            added.push(k);
        }
        anchors.sort_unstable();
        anchors.dedup();
    }
    if anchors.len() == 1 {
        let a = anchors[0];
        // The whole loop as one gap: its "chord" is the point itself.
        if let Some((b, _)) = farthest(c, o, a, a) {
            anchors.push(b);
            anchors.sort_unstable();
            added.push(b);
        }
    }
    let m = anchors.len();
    if m >= 2 {
        for k in 0..m {
            douglas_peucker(c, o, anchors[k], anchors[(k + 1) % m], tol, &mut added);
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

/// Two anchors for a closed contour without features: the two inserted points (polygon
/// vertices, curve joins) farthest apart. Inserted points sit at the same place at every
/// sampling density and start point, and the pair is symmetric, so a mirror-symmetric blob
/// does not flip between two equally good anchors. Ties (a circle, a regular polygon: pairs
/// within [`TIE`] of the farthest) go to the lowest indices. With a single inserted point,
/// it and the sample farthest from it. The pair is found by rotating calipers on the convex
/// hull, in `O(m log m)` for `m` inserted points.
fn diameter(c: &SampledContour, o: Outline<'_>) -> Vec<usize> {
    let ins: Vec<usize> = (0..c.len())
        .filter(|&k| c.samples()[k].kind.is_inserted())
        .collect();
    match (ins.len(), o) {
        (0, _) => vec![0],
        (1, Outline::Samples(pts)) => {
            let a = ins[0];
            let mut best: Option<(usize, f64)> = None;
            for k in (0..c.len()).filter(|&k| k != a) {
                let d = pts[k].distance(pts[a]);
                if best.is_none_or(|(_, bd)| d > bd + TIE) {
                    best = Some((k, d));
                }
            }
            best.map_or(vec![a], |(b, _)| vec![a, b])
        }
        (1, Outline::Grid(g)) => {
            // The grid point farthest from it, and the sample nearest that point.
            let a = ins[0];
            let pa = o.at(c, a);
            let mut best: Option<(usize, f64)> = None;
            for (k, p) in g.points().iter().enumerate() {
                let d = p.distance(pa);
                if best.is_none_or(|(_, bd)| d > bd + TIE) {
                    best = Some((k, d));
                }
            }
            match best.map(|(k, _)| nearest_to_arc(c, k as f64 * g.step()).0) {
                Some(b) if b != a => vec![a, b],
                _ => vec![a],
            }
        }
        _ => {
            // The inserted points' own points, in their order: the ties `farthest_pair`
            // breaks by the lowest index break the same way by sample index.
            let pos: Vec<Point> = ins.iter().map(|&k| o.at(c, k)).collect();
            let all: Vec<usize> = (0..ins.len()).collect();
            let (i, j) = farthest_pair(&pos, &all);
            if i == j {
                vec![ins[i]]
            } else {
                vec![ins[i], ins[j]]
            }
        }
    }
}

/// The farthest pair among the points `pts[k]` for `k` in `among` (at least one), as indices
/// `(i, j)` with `i <= j`: of the pairs within [`TIE`] of the largest distance, the
/// lexicographically smallest. The candidates are the antipodal pairs of the convex hull
/// (rotating calipers), which hold every farthest pair.
fn farthest_pair(pts: &[Point], among: &[usize]) -> (usize, usize) {
    let hull = convex_hull(pts, among);
    let h = hull.len();
    if h < 2 {
        return (among[0], among[0]);
    }
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    if h == 2 {
        pairs.push((hull[0], hull[1]));
    } else {
        let p = |k: usize| pts[hull[k % h]];
        let area = |a: usize, b: usize, c: usize| (p(b) - p(a)).cross(p(c) - p(a)).abs();
        let mut j = 1;
        for i in 0..h {
            let ni = i + 1;
            while area(i, ni, j + 1) > area(i, ni, j) {
                j += 1;
            }
            pairs.push((hull[i], hull[j % h]));
            pairs.push((hull[ni % h], hull[j % h]));
            // A parallel edge opposite: its far end is antipodal too.
            if area(i, ni, j + 1) == area(i, ni, j) {
                pairs.push((hull[i], hull[(j + 1) % h]));
                pairs.push((hull[ni % h], hull[(j + 1) % h]));
            }
        }
    }
    let dist = |(a, b): (usize, usize)| pts[a].distance(pts[b]);
    let top = pairs
        .iter()
        .map(|&q| dist(q))
        .fold(f64::NEG_INFINITY, f64::max);
    pairs
        .into_iter()
        .filter(|&q| dist(q) >= top - TIE)
        .map(|(a, b)| (a.min(b), a.max(b)))
        .filter(|(a, b)| a != b)
        .min()
        .unwrap_or((hull[0], hull[1]))
}

/// The convex hull of the points `pts[k]`, `k` in `among`, as indices in counter-clockwise
/// order without collinear or repeated points (Andrew's monotone chain; a repeated point
/// keeps its lowest index).
fn convex_hull(pts: &[Point], among: &[usize]) -> Vec<usize> {
    let mut order: Vec<usize> = among.to_vec();
    order.sort_by(|&a, &b| {
        pts[a]
            .x
            .total_cmp(&pts[b].x)
            .then(pts[a].y.total_cmp(&pts[b].y))
            .then(a.cmp(&b))
    });
    order.dedup_by(|b, a| pts[*a] == pts[*b]);
    if order.len() < 3 {
        return order;
    }
    let cross = |o: usize, a: usize, b: usize| (pts[a] - pts[o]).cross(pts[b] - pts[o]);
    let mut hull: Vec<usize> = Vec::with_capacity(2 * order.len());
    for pass in [false, true] {
        let start = hull.len();
        let it: Box<dyn Iterator<Item = &usize>> = if pass {
            Box::new(order.iter().rev())
        } else {
            Box::new(order.iter())
        };
        for &k in it {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], k) <= 0.0
            {
                hull.pop();
            }
            hull.push(k);
        }
        hull.pop();
    }
    hull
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
    // On the raw samples: the smoothed copy bends near the gap's ends (its corners are
    // rounded), which would make every straight gap look curved there.
    match farthest(c, Outline::Samples(c.points()), i, j) {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The brute-force farthest distance among `among`.
    fn brute(pts: &[Point], among: &[usize]) -> f64 {
        let mut best = 0.0f64;
        for (x, &i) in among.iter().enumerate() {
            for &j in &among[x + 1..] {
                best = best.max(pts[i].distance(pts[j]));
            }
        }
        best
    }

    #[test]
    fn calipers_find_the_farthest_pair() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for trial in 0..300 {
            let n = 2 + trial % 60;
            let pts: Vec<Point> = (0..n)
                .map(|_| {
                    if trial % 3 == 0 {
                        // On a grid: many collinear points and equal distances.
                        Point::new((rnd() * 5.0).floor(), (rnd() * 5.0).floor())
                    } else {
                        Point::new(rnd(), rnd() * 0.3)
                    }
                })
                .collect();
            let among: Vec<usize> = (0..n).collect();
            let (i, j) = farthest_pair(&pts, &among);
            let want = brute(&pts, &among);
            if want > 0.0 {
                assert!(i < j, "trial {trial}: ({i}, {j})");
            }
            assert!(
                (pts[i].distance(pts[j]) - want).abs() <= TIE,
                "trial {trial}: {} against {want}",
                pts[i].distance(pts[j])
            );
        }
    }

    #[test]
    fn ties_go_to_the_lowest_indices() {
        // A regular 12-gon: six diameters tie; the first vertex and its opposite win.
        let pts: Vec<Point> = (0..12)
            .map(|k| {
                let a = std::f64::consts::TAU * f64::from(k) / 12.0 + 0.3;
                Point::new(a.cos(), a.sin())
            })
            .collect();
        let among: Vec<usize> = (0..12).collect();
        assert_eq!(farthest_pair(&pts, &among), (0, 6));
        // Collinear points: the ends.
        let line: Vec<Point> = (0..5)
            .map(|k| Point::new(f64::from(k), 2.0 * f64::from(k)))
            .collect();
        assert_eq!(farthest_pair(&line, &[0, 1, 2, 3, 4]), (0, 4));
        // One point, repeated.
        let same = vec![Point::new(1.0, 1.0); 3];
        assert_eq!(farthest_pair(&same, &[0, 1, 2]), (0, 0));
    }
}

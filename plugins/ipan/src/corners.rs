//! IPAN99 corner detection (Chetverikov & Szabo 1999) over every sample (or every point of
//! the smoothing grid of a dense closed contour), on the smoothed positions, with the snap to
//! inserted points (paper §2).

use std::cmp::Ordering;
use std::f64::consts::{PI, TAU};

use kurbo::{Point, Vec2};
use shapemorph_core::geom::turning_angle;
use shapemorph_core::{SampledContour, SmoothedGrid};

use shapemorph_core::next_sample as step;

/// IPAN's parameters in the normalised frame (perimeter 1).
#[derive(Clone, Copy, Debug)]
pub(crate) struct IpanParams {
    pub d_min: f64,
    pub d_max: f64,
    /// Largest admissible opening angle, radians.
    pub alpha_max: f64,
}

/// A corner found by IPAN: sample index and sharpness `π - α`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Corner {
    pub index: usize,
    pub sharpness: f64,
}

/// Largest arc length (perimeter fraction) a side's search may walk on a closed contour, so
/// the two sides never overlap.
const HALF_TURN: f64 = 0.5;

/// Pass 1 of IPAN99: the sharpness `π - α` of every sample with an admissible triangle.
///
/// For sample `p` the search walks outward on each side and collects the samples `p±` with
/// `d_min <= |p - p±| <= d_max`, stopping at the first sample farther than `d_max`, plus
/// the point where the polyline between the last sample inside and that one crosses the
/// circle of radius `d_max` (so the widest triangle does not depend on where the samples
/// happen to fall: without it a triangle's sharpness moves by several degrees between 256 and
/// 1024 samples); `α` is
/// the smallest opening angle over all pairs, admissible when `α <= α_max`. The cost is
/// `O(n k log k)` with `k` the samples within `d_max`.
///
/// Where the smoothed curve comes with a grid coarser than the samples (`grid`: a closed
/// contour with more samples than grid points), the triangles are the grid's instead (apexes
/// at every grid point, side points a quarter of `d_min` apart: [`side_stride`]):
/// [`Sharpness::Grid`]: the same smoothed curve at a resolution that does not grow with the
/// sample count, so the pass costs a fixed amount, and so do the corners chosen from it
/// ([`corners`]). An open contour with more samples than its grid keeps an apex at every
/// sample, but its side points are found by search a fixed arc length apart ([`open_side`]):
/// `O(n)` rather than `O(n k log k)`.
pub(crate) fn sharpness(
    c: &SampledContour,
    q: &[Point],
    grid: Option<&SmoothedGrid>,
    p: &IpanParams,
) -> Sharpness {
    let n = c.len();
    let closed = c.is_closed();
    let on = grid.filter(|g| on_grid(c, g));
    let mut minus: Vec<Vec2> = Vec::new();
    let mut plus: Vec<Vec2> = Vec::new();
    let mut angles: Vec<f64> = Vec::new();
    if let Some(g) = on {
        // Triangles on the grid (apexes at every grid point, side points every `stride`-th
        // from the apex), read at each sample by linear interpolation between the grid
        // points around it.
        let (pts, h) = (g.points(), g.step());
        let m = pts.len();
        let sides = GridSides::new(h, m, p);
        let at_grid: Vec<Option<f64>> = (0..m)
            .map(|j| {
                sides.walk::<true>(pts, j, p, &mut plus);
                sides.walk::<false>(pts, j, p, &mut minus);
                opening(&plus, &minus, &mut angles, p)
            })
            .collect();
        return Sharpness::Grid { at_grid, step: h };
    }
    // An open contour denser than its smoothing grid: side points [`OPEN_SIDE_SPACING`] grid
    // steps apart in arc length, found by search, not by a walk over every sample.
    let spacing = grid
        .filter(|g| !closed && denser(c, g))
        .map(|g| OPEN_SIDE_SPACING * g.step());
    Sharpness::Samples(
        (0..n)
            .map(|i| {
                if !closed && (i == 0 || i + 1 == n) {
                    // An end has only one side (it is a feature anyway).
                    return None;
                }
                let one_side = |forward: bool, out: &mut Vec<Vec2>| match spacing {
                    Some(h) => open_side(c, q, i, forward, p, h, out),
                    None => side(c, q, i, forward, p, out),
                };
                one_side(true, &mut plus);
                if plus.is_empty() {
                    return None;
                }
                one_side(false, &mut minus);
                opening(&plus, &minus, &mut angles, p)
            })
            .collect(),
    )
}

/// The spacing in arc length of a dense open contour's side points ([`open_side`]), in steps
/// of its smoothing grid (the smoothed curve varies on the scale of eight). Measured on 96
/// open polylines (40 Kimia-99 and 56 MPEG-7 outlines cut open at their first vertex),
/// features at 2048 and 8192 samples against those at 512 (share within 0.5% of the
/// perimeter): 98.3% and 98.1% with every sample a side point, 98.3% and 98.0% at half a
/// step, 97.9% and 98.0% at one step, 97.7% and 98.0% at the closed grid's spacing.
const OPEN_SIDE_SPACING: f64 = 0.5;

/// [`side`] on a dense open contour: the side points are the first sample at or past
/// `NEAR_ARC d_min` of arc length from `q[i]` (nearer is surely nearer than `d_min`, as on the
/// grid: the smoothed copy is 1-Lipschitz in arc length), then the first at or past `spacing`
/// of arc length beyond the last, out to `d_max` (the side ends where the chord from the last
/// point inside leaves the disc) or the contour's end. Each is found by a binary search over
/// the samples' arc lengths (galloping from the last), so a side costs a few steps a point
/// however dense the samples.
fn open_side(
    c: &SampledContour,
    q: &[Point],
    i: usize,
    forward: bool,
    p: &IpanParams,
    spacing: f64,
    out: &mut Vec<Vec2>,
) {
    out.clear();
    let smp = c.samples();
    let n = smp.len();
    let si = smp[i].s;
    let arc = |j: usize| {
        if forward {
            smp[j].s - si
        } else {
            si - smp[j].s
        }
    };
    // The first sample on the side past `from` (walking away from `i`) at or past `target`
    // of arc: a galloping search from `from` (the next point is near: within `spacing`), then
    // a binary one over the last stride.
    let find = |from: usize, target: f64| -> Option<usize> {
        // Samples left on the side beyond `from`, and the `k`-th of them.
        let left = if forward { n - 1 - from } else { from };
        let nth = |k: usize| if forward { from + k } else { from - k };
        let (mut lo, mut hi) = (0usize, 1usize);
        while hi <= left && arc(nth(hi)) < target {
            lo = hi;
            hi *= 2;
        }
        // The answer, if any, is the first `k` in `(lo, min(hi, left)]` at or past `target`.
        let hi = hi.min(left);
        let (mut a, mut b) = (lo + 1, hi + 1);
        while a < b {
            let mid = a + (b - a) / 2;
            if arc(nth(mid)) < target {
                a = mid + 1;
            } else {
                b = mid;
            }
        }
        (a <= left).then(|| nth(a))
    };
    let Some(mut at) = find(i, NEAR_ARC * p.d_min) else {
        return;
    };
    // The point before it on the side (the apex itself when it is the first sample).
    let mut prev = q[if forward { at - 1 } else { at + 1 }];
    loop {
        if !side_point(q[i], prev, q[at], p, out) {
            break;
        }
        prev = q[at];
        match find(at, arc(at) + spacing) {
            Some(k) => at = k,
            None => break,
        }
    }
}

/// The sharpness of IPAN's candidates ([`sharpness`]).
pub(crate) enum Sharpness {
    /// One value a sample.
    Samples(Vec<Option<f64>>),
    /// One value a grid point of the smoothed curve, `step` of arc length apart from arc
    /// length 0 (a closed contour: the last is followed by the first).
    Grid {
        at_grid: Vec<Option<f64>>,
        step: f64,
    },
}

/// IPAN's corners from the sharpness: non-maximum suppression within `d_max` of arc length,
/// then the snap of each survivor to an inserted point within `d_min` ([`snap`]); sample
/// indices, each with its sharpness, in no particular order.
///
/// On the grid ([`Sharpness::Grid`]) the suppression runs over the grid points, each peak is
/// refined by the parabola through it and its two neighbours, and the sample nearest the
/// refined peak is the corner before the snap: the cost does not grow with the sample count
/// beyond a search per corner. (Over samples read between grid points, the peaks would be the
/// samples next to the grid's peaks, at a cost a sample.)
pub(crate) fn corners(
    c: &SampledContour,
    sharp: &Sharpness,
    d_min: f64,
    d_max: f64,
) -> Vec<Corner> {
    match sharp {
        Sharpness::Samples(v) => suppress(c, v, d_max)
            .into_iter()
            .map(|k| Corner {
                index: snap(c, v, k.index, d_min),
                sharpness: k.sharpness,
            })
            .collect(),
        Sharpness::Grid { at_grid, step: h } => grid_peaks(at_grid, *h, d_max)
            .into_iter()
            .map(|(j, sharpness)| {
                let m = at_grid.len();
                let y = |k: usize| at_grid[k % m];
                let x = match (y(j + m - 1), y(j + 1)) {
                    (Some(y0), Some(y2)) => parabola_peak(y0, sharpness, y2, *h, *h),
                    _ => 0.0,
                };
                let peak = j as f64 * h + x;
                let (i, offset) = nearest_to_arc(c, peak);
                Corner {
                    index: snap_from(c, i, offset, d_min),
                    sharpness,
                }
            })
            .collect(),
    }
}

/// The grid points that survive non-maximum suppression within `d_max` (and short of half a
/// turn), with their sharpness: no grid point in the window is sharper, or as sharp and
/// earlier.
fn grid_peaks(at: &[Option<f64>], h: f64, d_max: f64) -> Vec<(usize, f64)> {
    let m = at.len();
    let mut reach = 0;
    while reach + 1 < m && (reach + 1) as f64 * h <= d_max && ((reach + 1) as f64) * h < HALF_TURN {
        reach += 1;
    }
    let beats = |k: usize, j: usize, a: f64| {
        at[k].is_some_and(|b| match b.total_cmp(&a) {
            Ordering::Greater => true,
            Ordering::Equal => k < j,
            Ordering::Less => false,
        })
    };
    let mut out = Vec::new();
    for (j, v) in at.iter().enumerate() {
        let Some(a) = *v else { continue };
        // The neighbours first: on a slope one of them is sharper.
        let beaten = (1..=reach).any(|k| beats((j + k) % m, j, a) || beats((j + m - k) % m, j, a));
        if !beaten {
            out.push((j, a));
        }
    }
    out
}

/// The offset of the vertex of the parabola through `(-a, y0)`, `(0, y1)`, `(b, y2)` from the
/// middle point, within half a step of it; 0 where the parabola does not open downward.
fn parabola_peak(y0: f64, y1: f64, y2: f64, a: f64, b: f64) -> f64 {
    // y = y1 + c1 x + c2 x².
    let c2 = (b * (y0 - y1) + a * (y2 - y1)) / (a * b * (a + b));
    if c2 >= 0.0 || !c2.is_finite() {
        return 0.0;
    }
    let c1 = (y2 - y1 - c2 * b * b) / b;
    (-c1 / (2.0 * c2)).clamp(-0.5 * a, 0.5 * b)
}

/// The sample of a closed contour nearest arc length `s` (wrapped into the turn), and the
/// signed arc offset from it to `s`; the one behind on a tie.
pub(crate) fn nearest_to_arc(c: &SampledContour, s: f64) -> (usize, f64) {
    let smp = c.samples();
    let n = smp.len();
    let s = s.rem_euclid(1.0);
    // The first sample at or past `s`, and the one before it (cyclically).
    let k = smp.partition_point(|x| x.s < s);
    let (ahead, behind) = (k % n, (k + n - 1) % n);
    let gap = |d: f64| d.rem_euclid(1.0);
    let (da, db) = (gap(smp[ahead].s - s), gap(s - smp[behind].s));
    if da < db {
        (ahead, -da)
    } else {
        (behind, db)
    }
}

/// Whether IPAN runs on `grid`, the grid of `c`'s smoothed curve, rather than on the
/// smoothed samples: a closed contour with more samples than grid points.
pub(crate) fn on_grid(c: &SampledContour, grid: &SmoothedGrid) -> bool {
    c.is_closed() && denser(c, grid)
}

/// Whether `c` has more samples than `grid`, the grid of its smoothed curve, has points
/// (the grid of a closed contour is closed, of an open one open).
fn denser(c: &SampledContour, grid: &SmoothedGrid) -> bool {
    grid.is_closed() == c.is_closed() && grid.points().len() < c.len()
}

/// The sharpness `π - α` of the triangles with side points `plus` and `minus` (unit
/// directions from the apex), `α` their smallest opening angle; `None` where a side has no
/// point or `α > α_max`. `angles` is scratch for [`min_angle`].
fn opening(plus: &[Vec2], minus: &[Vec2], angles: &mut Vec<f64>, p: &IpanParams) -> Option<f64> {
    if plus.is_empty() || minus.is_empty() {
        return None;
    }
    let alpha = min_angle(plus, minus, angles);
    (alpha <= p.alpha_max).then_some(PI - alpha)
}

/// Unit directions from `q[i]` to the admissible samples on one side.
fn side(
    c: &SampledContour,
    q: &[Point],
    i: usize,
    forward: bool,
    p: &IpanParams,
    out: &mut Vec<Vec2>,
) {
    out.clear();
    let n = q.len();
    let closed = c.is_closed();
    let mut j = i;
    let mut prev = q[i];
    for _ in 1..n {
        j = match step(j, n, closed, forward) {
            Some(j) => j,
            None => break,
        };
        if closed {
            let arc = if forward {
                c.forward_distance(i, j)
            } else {
                c.forward_distance(j, i)
            };
            if arc >= HALF_TURN {
                break;
            }
        }
        if !side_point(q[i], prev, q[j], p, out) {
            break;
        }
        prev = q[j];
    }
}

/// One side point `at` of the triangle at `apex` (`prev` the point before it on that side):
/// its unit direction when it is admissible (between `d_min` and `d_max` away); past `d_max`, the
/// direction where the curve leaves the disc of radius `d_max` (so the widest triangle side
/// does not depend on how densely the contour is sampled), and `false`: the side ends.
#[inline(always)]
fn side_point(apex: Point, prev: Point, at: Point, p: &IpanParams, out: &mut Vec<Vec2>) -> bool {
    let v: Vec2 = at - apex;
    let d = v.hypot();
    if d > p.d_max {
        if let Some(w) = leave_disc(prev - apex, v, p.d_max) {
            let dw = w.hypot();
            if dw >= p.d_min {
                out.push(w * (1.0 / dw));
            }
        }
        return false;
    }
    if d >= p.d_min {
        // One division, not two (within an ulp of `v / d`).
        out.push(v * (1.0 / d));
    }
    true
}

/// [`side`] on the grid of a closed contour's smoothed curve, for the apexes at grid points:
/// the side points of apex `j` are the grid points `j ± (1 + t stride)`, `t = 0, 1, ...`
/// ([`side_stride`]), out to `d_max` or half a turn.
///
/// The grid is 1-Lipschitz in arc length (cell means of the polyline, then weights that sum
/// to one), and arc length here is at least the distance in the frame: a point less than
/// `d_min` of arc away is nearer than `d_min`, not a side point, and does not end the side.
/// (The margin [`NEAR_ARC`] covers rounding.) Those points, the same for every apex, are
/// stepped over at once.
struct GridSides {
    /// Grid points.
    m: usize,
    stride: usize,
    /// The first step `t` at or past `NEAR_ARC d_min` of arc.
    first: usize,
    /// The number of steps within half a turn.
    steps: usize,
}

impl GridSides {
    /// The sides on a grid of `m` points a step `h` apart, side points [`side_stride`] apart.
    fn new(h: f64, m: usize, p: &IpanParams) -> GridSides {
        GridSides::with_stride(h, m, side_stride(h, m, p), p)
    }

    fn with_stride(h: f64, m: usize, stride: usize, p: &IpanParams) -> GridSides {
        let arc = |t: usize| (1 + t * stride) as f64 * h;
        let near = NEAR_ARC * p.d_min;
        let mut steps = 0;
        while 1 + steps * stride < m && arc(steps) < HALF_TURN {
            steps += 1;
        }
        let mut first = 0;
        while first < steps && arc(first) < near {
            first += 1;
        }
        GridSides {
            m,
            stride,
            first,
            steps,
        }
    }

    /// The grid point `k` steps of the grid from `j`, forward or back (`k < m`).
    #[inline]
    fn at<const FORWARD: bool>(&self, j: usize, k: usize) -> usize {
        if FORWARD {
            let i = j + k;
            if i >= self.m {
                i - self.m
            } else {
                i
            }
        } else if j >= k {
            j - k
        } else {
            j + self.m - k
        }
    }

    /// The unit directions from grid point `j` to its side points in one direction
    /// (`FORWARD`: increasing arc length).
    fn walk<const FORWARD: bool>(
        &self,
        pts: &[Point],
        j: usize,
        p: &IpanParams,
        out: &mut Vec<Vec2>,
    ) {
        out.clear();
        let apex = pts[j];
        let mut prev = if self.first == 0 {
            apex
        } else {
            pts[self.at::<FORWARD>(j, 1 + (self.first - 1) * self.stride)]
        };
        for t in self.first..self.steps {
            let at = pts[self.at::<FORWARD>(j, 1 + t * self.stride)];
            if !side_point(apex, prev, at, p, out) {
                break;
            }
            prev = at;
        }
    }
}

/// The stride of a triangle's side points on a grid of `m` points a step `h` apart: the
/// largest that keeps them at most [`SIDE_SPACING`] `d_min` apart (at least 1; at most an
/// eighth of the grid). The grid's step follows the smoothing (an eighth of its deviation);
/// the side points need only resolve the annulus between `d_min` and `d_max`: a quarter of
/// `d_min` apart puts about four of them on each side when `d_max = 2 d_min` (the
/// default; the default sampling, 512 samples a perimeter, is as dense), and a side still
/// ends where the chord from its last point inside crosses the circle of radius `d_max`.
/// The apexes stay at every grid point: the sharpness read at a sample is interpolated
/// between them.
fn side_stride(h: f64, m: usize, p: &IpanParams) -> usize {
    let k = (SIDE_SPACING * p.d_min / h).floor();
    if k.is_finite() && k >= 1.0 {
        (k as usize).min((m / 8).max(1))
    } else {
        1
    }
}

/// The widest spacing of a triangle's side points on the grid, in `d_min`. Measured on 117
/// shapes (the bundled examples, 40 Kimia-99, 40 MPEG-7), features at 2048 and 8192 samples
/// against those at 512 (share within 0.5% of the perimeter): 98.5% and 98.0%, as with every
/// grid point; spacing the apexes as well dropped it to 97.8% and 97.4%.
const SIDE_SPACING: f64 = 0.25;

/// Below this fraction of `d_min` of arc length, a grid point is surely nearer the apex than
/// `d_min` (see [`GridSides`]).
const NEAR_ARC: f64 = 0.999;

/// The point where the segment from `a` (inside the disc of radius `r` about the origin) to
/// `b` (outside it) crosses the circle.
fn leave_disc(a: Vec2, b: Vec2, r: f64) -> Option<Vec2> {
    let ab = b - a;
    let qa = ab.hypot2();
    if qa <= 0.0 {
        return None;
    }
    // |a + t ab| = r: qa t² + 2 (a·ab) t + (|a|² - r²) = 0, the root in [0, 1].
    let half_b = a.dot(ab);
    let c = a.hypot2() - r * r;
    let disc = half_b * half_b - qa * c;
    if disc < 0.0 {
        return None;
    }
    let t = ((-half_b + disc.sqrt()) / qa).clamp(0.0, 1.0);
    Some(a + t * ab)
}

/// Circular distance between two angles, in `[0, π]`.
#[inline]
fn angle_between(a: f64, b: f64) -> f64 {
    let d = (a - b).abs();
    if d > PI {
        TAU - d
    } else {
        d
    }
}

/// Up to this many pairs of directions, [`min_angle`] compares every pair.
const BRUTE_PAIRS: usize = 256;

/// The largest `x · y` over `b` (`-∞` where every product is NaN): the same maximum as a
/// walk keeping the strictly larger, in four lanes.
#[inline]
fn row_max(x: Vec2, b: &[Vec2]) -> f64 {
    let larger = |m: f64, d: f64| if d > m { d } else { m };
    let mut lanes = [f64::NEG_INFINITY; 4];
    let chunks = b.chunks_exact(4);
    let rest = chunks.remainder();
    for c in chunks {
        for (m, &y) in lanes.iter_mut().zip(c) {
            *m = larger(*m, x.dot(y));
        }
    }
    for (m, &y) in lanes.iter_mut().zip(rest) {
        *m = larger(*m, x.dot(y));
    }
    larger(larger(lanes[0], lanes[1]), larger(lanes[2], lanes[3]))
}

/// The smallest angle between a unit direction of `a` and one of `b` (both non-empty).
///
/// Few pairs: the pair of largest dot product (smallest angle), whose angle is then taken
/// once, as `atan2(|a × b|, a · b)`. Many: the directions' angles, `a`'s sorted into
/// `angles` (scratch), each of `b`'s against its cyclic neighbours there.
fn min_angle(a: &[Vec2], b: &[Vec2], angles: &mut Vec<f64>) -> f64 {
    if a.len() * b.len() <= BRUTE_PAIRS {
        // The first pair of the largest dot product in row-major order: the first row whose
        // largest is strictly above the rows before, then that row's first largest. A row's
        // largest is gathered in independent lanes (no chain of dependent comparisons).
        let (mut best, mut row) = (f64::NEG_INFINITY, 0);
        for (i, &x) in a.iter().enumerate() {
            let row_best = row_max(x, b);
            if row_best > best {
                best = row_best;
                row = i;
            }
        }
        let x = a[row];
        let y = b
            .iter()
            .copied()
            .find(|&y| x.dot(y) == best)
            .unwrap_or(b[0]);
        return turning_angle(x, y).abs();
    }
    // The nearest direction of `a` to `y` on the circle is a cyclic neighbour of `y`'s
    // insertion point in the sorted angles.
    angles.clear();
    angles.extend(a.iter().map(|u| u.y.atan2(u.x)));
    angles.sort_by(f64::total_cmp);
    let m = angles.len();
    let mut best = PI;
    for u in b {
        let y = u.y.atan2(u.x);
        let k = angles.partition_point(|x| *x < y);
        best = best.min(angle_between(angles[k % m], y));
        best = best.min(angle_between(angles[(k + m - 1) % m], y));
    }
    best
}

/// Whether candidate `j` beats candidate `i` in non-maximum suppression: sharper, then an
/// inserted point, then the lower index (a total order, so exactly one candidate of any
/// cluster survives).
fn beats(c: &SampledContour, sharp: &[Option<f64>], j: usize, i: usize) -> bool {
    let (Some(sj), Some(si)) = (sharp[j], sharp[i]) else {
        return false;
    };
    let smp = c.samples();
    sj.total_cmp(&si)
        .then_with(|| smp[j].kind.is_inserted().cmp(&smp[i].kind.is_inserted()))
        .then_with(|| i.cmp(&j))
        == Ordering::Greater
}

/// Walks from `i` in one direction while the arc length stays within `reach`, calling `f`
/// with each sample and its arc distance; stops early when `f` returns `false`.
fn walk(
    c: &SampledContour,
    i: usize,
    forward: bool,
    reach: f64,
    mut f: impl FnMut(usize, f64) -> bool,
) {
    let n = c.len();
    let closed = c.is_closed();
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
        if d > reach || (closed && d >= HALF_TURN) || !f(j, d) {
            break;
        }
    }
}

/// Samples a block of [`suppress`]'s skip list: a walk steps over a whole block whose
/// sharpest candidate is less sharp than the one it checks.
const BLOCK: usize = 32;

/// Pass 2 of IPAN99: a candidate survives unless a candidate within `d_max` of arc length is
/// sharper (suppressed candidates still suppress others).
///
/// Most candidates lie on a slope, where an adjacent sample beats them: those are checked
/// first. Only the peaks walk their window, and a walk steps over every block of [`BLOCK`]
/// samples that lies inside the window and holds nothing as sharp (the block maxima, taken
/// once): the windows of dense samples cost a fixed number of steps, not one a sample.
pub(crate) fn suppress(c: &SampledContour, sharp: &[Option<f64>], d_max: f64) -> Vec<Corner> {
    let mut out = Vec::new();
    let n = c.len();
    let closed = c.is_closed();
    // The sharpest of each block by `total_cmp` (the order `beats` compares by); `-∞` for a
    // block without a candidate.
    let top: Vec<f64> = sharp
        .chunks(BLOCK)
        .map(|b| {
            b.iter().flatten().fold(f64::NEG_INFINITY, |m, &x| {
                if x.total_cmp(&m) == Ordering::Greater {
                    x
                } else {
                    m
                }
            })
        })
        .collect();
    // Whether sample `j` lies in the window of `i` on the side `forward`.
    let in_window = |i: usize, j: usize, forward: bool| {
        let d = if forward {
            c.forward_distance(i, j)
        } else {
            c.forward_distance(j, i)
        };
        d <= d_max && !(closed && d >= HALF_TURN)
    };
    // Whether a candidate in the window of `i` on the side `forward` beats it: a walk out to
    // the window's end, block by block where it can.
    let beaten = |i: usize, si: f64, forward: bool| -> bool {
        let mut at = i;
        loop {
            let Some(j) = step(at, n, closed, forward) else {
                return false;
            };
            if j == i || !in_window(i, j, forward) {
                return false;
            }
            // The block `j` opens in the walk's direction, if it does and does not hold `i`:
            // stepped over when nothing in it is as sharp. (Arc length grows along the walk,
            // so where the window ends inside the block, the next sample is past it too.)
            let (lo, hi) = (
                (j / BLOCK) * BLOCK,
                ((j / BLOCK) * BLOCK + BLOCK).min(n) - 1,
            );
            let opens = if forward { j == lo } else { j == hi };
            if opens && !(lo..=hi).contains(&i) && top[j / BLOCK].total_cmp(&si) == Ordering::Less {
                at = if forward { hi } else { lo };
                continue;
            }
            if beats(c, sharp, j, i) {
                return true;
            }
            at = j;
        }
    };
    for (i, s) in sharp.iter().enumerate() {
        let Some(sharpness) = *s else { continue };
        // An adjacent sample in the window that beats `i`: the common case, without a walk.
        let neighbour_beats = |forward: bool| {
            step(i, n, closed, forward)
                .is_some_and(|j| j != i && beats(c, sharp, j, i) && in_window(i, j, forward))
        };
        if neighbour_beats(true) || neighbour_beats(false) {
            continue;
        }
        if !beaten(i, sharpness, true) && !beaten(i, sharpness, false) {
            out.push(Corner {
                index: i,
                sharpness,
            });
        }
    }
    out
}

/// Two snap targets whose distances from a corner differ by less than this fraction of
/// `d_min` are a tie, which goes to the one behind (earlier in processing order). A corner
/// merged from two mirror-image corners closer than `d_max` (a narrow leg of a silhouette)
/// peaks half-way between them; its exact position then moves by a hair with the sampling,
/// and "the nearest" alone would flip between the two.
const SNAP_TIE: f64 = 0.1;

/// The peak of the sharpness around local maximum `m`, as an offset in arc length from
/// sample `m` (a parabola through `m` and its two neighbours; 0 when a neighbour is not a
/// candidate). Sub-sample accuracy makes the snap below independent of the sampling density.
fn refine(c: &SampledContour, sharp: &[Option<f64>], m: usize) -> f64 {
    let n = c.len();
    let closed = c.is_closed();
    let (Some(l), Some(r)) = (step(m, n, closed, false), step(m, n, closed, true)) else {
        return 0.0;
    };
    let (Some(y0), Some(y1), Some(y2)) = (sharp[l], sharp[m], sharp[r]) else {
        return 0.0;
    };
    let a = c.forward_distance(l, m);
    let b = c.forward_distance(m, r);
    if a <= 0.0 || b <= 0.0 {
        return 0.0;
    }
    parabola_peak(y0, y1, y2, a, b)
}

/// Whether sample `j` is a point a corner may snap to: a cusp or an inflection, or a polygon
/// vertex or curve join where the outline really turns. A vertex that only splits a straight
/// edge (or a join where two curves meet smoothly) is not a corner of the shape, so a corner
/// next to it stays where the shape has it: the same polygon with its edges subdivided has
/// the same corners.
fn snap_target(c: &SampledContour, j: usize) -> bool {
    use shapemorph_core::SampleKind;
    match c.samples()[j].kind {
        SampleKind::Uniform => false,
        SampleKind::Cusp | SampleKind::Inflection => true,
        SampleKind::Vertex => {
            let n = c.len();
            let closed = c.is_closed();
            let (Some(l), Some(r)) = (step(j, n, closed, false), step(j, n, closed, true)) else {
                return true;
            };
            let q = c.points();
            let (a, b) = (q[j] - q[l], q[r] - q[j]);
            turning_angle(b, a).abs() > STRAIGHT
        }
    }
}

/// Turning angles below this (radians) count as straight for [`snap_target`].
const STRAIGHT: f64 = 1e-6;

/// Where corner `m` (a local maximum of the sharpness) is reported: the nearest inserted
/// sample where the outline turns (polygon vertex, curve join, cusp, inflection: see
/// [`snap_target`]) within `d_min` of arc length of its refined peak, or else the sample
/// nearest the peak. Near-ties go to the one behind.
fn snap(c: &SampledContour, sharp: &[Option<f64>], m: usize, d_min: f64) -> usize {
    snap_from(c, m, refine(c, sharp, m), d_min)
}

/// [`snap`] for the peak at arc offset `x` from sample `m`.
fn snap_from(c: &SampledContour, m: usize, x: f64, d_min: f64) -> usize {
    // Nearest inserted sample on each side of the peak: (distance, index).
    let mut behind: Option<(f64, usize)> = None;
    let mut ahead: Option<(f64, usize)> = None;
    let mut offer = |t: f64, j: usize| {
        let slot = if t <= 0.0 { &mut behind } else { &mut ahead };
        if t.abs() <= d_min && slot.is_none_or(|(e, _)| t.abs() < e) {
            *slot = Some((t.abs(), j));
        }
    };
    if snap_target(c, m) {
        offer(-x, m);
    }
    for forward in [false, true] {
        walk(c, m, forward, d_min + x.abs(), |j, d| {
            if snap_target(c, j) {
                // Signed arc offset of sample `j` from the peak.
                offer(if forward { d - x } else { -d - x }, j);
            }
            true
        });
    }
    match (behind, ahead) {
        (Some((eb, b)), Some((ea, a))) => {
            if ea < eb - SNAP_TIE * d_min {
                a
            } else {
                b
            }
        }
        (Some((_, b)), None) => b,
        (None, Some((_, a))) => a,
        (None, None) => nearest_sample(c, m, x),
    }
}

/// The sample nearest the point at arc offset `x` from sample `m`.
fn nearest_sample(c: &SampledContour, m: usize, x: f64) -> usize {
    let n = c.len();
    let closed = c.is_closed();
    if x > 0.0 {
        if let Some(r) = step(m, n, closed, true) {
            if c.forward_distance(m, r) - x < x {
                return r;
            }
        }
    } else if x < 0.0 {
        if let Some(l) = step(m, n, closed, false) {
            if c.forward_distance(l, m) + x < -x {
                return l;
            }
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_angle_agrees_with_brute_force_on_angles() {
        let mut rng = shapemorph_core::fixtures::Lcg(7);
        let mut scratch = Vec::new();
        // Both ways: few pairs (dot products) and many (sorted angles).
        for _ in 0..400 {
            let na = rng.below(1, 40);
            let nb = rng.below(1, 40);
            let a: Vec<f64> = (0..na).map(|_| rng.range(-PI, PI)).collect();
            let b: Vec<f64> = (0..nb).map(|_| rng.range(-PI, PI)).collect();
            let brute = a
                .iter()
                .flat_map(|x| b.iter().map(move |y| angle_between(*x, *y)))
                .fold(PI, f64::min);
            let unit = |t: &f64| Vec2::new(t.cos(), t.sin());
            let (ua, ub): (Vec<Vec2>, Vec<Vec2>) =
                (a.iter().map(unit).collect(), b.iter().map(unit).collect());
            let got = min_angle(&ua, &ub, &mut scratch);
            assert!((got - brute).abs() <= 1e-12, "{got} against {brute}");
        }
        // Opposite and equal directions: the ends of the range, exactly.
        let x = [Vec2::new(1.0, 0.0)];
        assert_eq!(min_angle(&x, &[Vec2::new(-1.0, 0.0)], &mut scratch), PI);
        assert_eq!(min_angle(&x, &x, &mut scratch), 0.0);
    }

    /// The grid sides, which step over the points surely nearer than `d_min` at once, are a
    /// plain walk over every `stride`-th grid point from the apex, at every apex of shapes with
    /// corners and curves, both ways, for strides 1 to 4.
    #[test]
    fn grid_sides_are_a_plain_walk_over_the_stride() {
        use shapemorph_core::{fixtures, Contour, SampledContour, SamplingParams};
        let shapes = [
            Contour::polygon(&fixtures::star(7, 10.0, 4.0)).unwrap(),
            Contour::polygon(&fixtures::animal()).unwrap(),
            Contour::from_bezpath(&fixtures::fish()).unwrap(),
        ];
        let p = IpanParams {
            d_min: 0.01,
            d_max: 0.02,
            alpha_max: 150f64.to_radians(),
        };
        let mut walked = 0;
        for c in &shapes {
            let s = SampledContour::new(c, &SamplingParams { samples: 4096 }).unwrap();
            let g = s.smoothed_grid(0.008).unwrap();
            let (pts, h) = (g.points(), g.step());
            let m = pts.len();
            for stride in 1..=4 {
                let sides = GridSides::with_stride(h, m, stride, &p);
                for forward in [true, false] {
                    for j in 0..m {
                        let apex = pts[j];
                        let mut got = Vec::new();
                        if forward {
                            sides.walk::<true>(pts, j, &p, &mut got);
                        } else {
                            sides.walk::<false>(pts, j, &p, &mut got);
                        }
                        let mut want = Vec::new();
                        let mut prev = apex;
                        for t in 0..m {
                            let k = 1 + t * stride;
                            if k as f64 * h >= HALF_TURN {
                                break;
                            }
                            let idx = if forward {
                                (j + k) % m
                            } else {
                                (j + m * k - k) % m
                            };
                            if !side_point(apex, prev, pts[idx], &p, &mut want) {
                                break;
                            }
                            prev = pts[idx];
                        }
                        assert_eq!(got, want, "apex {j}, stride {stride}, forward {forward}");
                        walked += usize::from(!want.is_empty());
                    }
                }
            }
        }
        assert!(walked > 10_000, "{walked}");
    }

    /// Suppression by blocks keeps exactly the candidates a plain check of every sample in the
    /// window keeps: random sharpness with long plateaus and ties (where the tie-breaks
    /// decide), gaps without candidates, on closed and open contours of polygons (inserted
    /// points among the uniform ones), windows from a few samples to past half a turn.
    #[test]
    fn suppression_by_blocks_is_the_plain_check() {
        use shapemorph_core::{fixtures, Contour, SampledContour, SamplingParams};
        let mut rng = fixtures::Lcg(11);
        let star = fixtures::star(9, 10.0, 4.0);
        let shapes = [
            Contour::polygon(&star).unwrap(),
            Contour::polyline(&star).unwrap(),
            Contour::polygon(&fixtures::square(3.0)).unwrap(),
        ];
        let mut kept = 0;
        for c in &shapes {
            for samples in [8, 40, 300, 2000] {
                let s = SampledContour::new(c, &SamplingParams { samples }).unwrap();
                let n = s.len();
                for round in 0..12 {
                    // A few levels (ties), runs of equal values, runs of `None`.
                    let levels = 1 + round % 4;
                    let mut sharp = Vec::with_capacity(n);
                    while sharp.len() < n {
                        let run = rng.below(1, 90);
                        let v = match rng.below(0, 5) {
                            0 => None,
                            _ => Some(rng.below(0, levels) as f64 * 0.25 + 0.5),
                        };
                        for _ in 0..run.min(n - sharp.len()) {
                            sharp.push(v);
                        }
                    }
                    for d_max in [0.003, 0.02, 0.11, 0.5] {
                        let got: Vec<usize> = suppress(&s, &sharp, d_max)
                            .iter()
                            .map(|k| k.index)
                            .collect();
                        let closed = s.is_closed();
                        let want: Vec<usize> = (0..n)
                            .filter(|&i| {
                                sharp[i].is_some()
                                    && !(0..n).any(|j| {
                                        let near = |d: f64| d <= d_max && !(closed && d >= 0.5);
                                        let (f, b) =
                                            (s.forward_distance(i, j), s.forward_distance(j, i));
                                        // On an open contour the window runs along the line.
                                        let inside = if closed {
                                            near(f) || near(b)
                                        } else {
                                            (j > i && near(f)) || (j < i && near(b))
                                        };
                                        j != i && inside && beats(&s, &sharp, j, i)
                                    })
                            })
                            .collect();
                        assert_eq!(got, want, "{samples} samples, d_max {d_max}, round {round}");
                        kept += got.len();
                    }
                }
            }
        }
        assert!(kept > 1000, "{kept}");
    }

    /// The grid's suppression against a plain check of every grid point in the window, and
    /// the sample nearest an arc length against a search of every sample.
    #[test]
    fn grid_peaks_and_nearest_sample_are_the_plain_searches() {
        use shapemorph_core::{fixtures, Contour, SampledContour, SamplingParams};
        let mut rng = fixtures::Lcg(3);
        let mut kept = 0;
        for m in [5, 64, 1000] {
            let h = 1.0 / m as f64;
            for round in 0..20 {
                let levels = 1 + round % 3;
                let at: Vec<Option<f64>> = (0..m)
                    .map(|_| (rng.below(0, 6) > 0).then(|| rng.below(0, levels) as f64))
                    .collect();
                for d_max in [0.5 * h, 0.02, 0.3, 0.5] {
                    let got: Vec<usize> = grid_peaks(&at, h, d_max).iter().map(|p| p.0).collect();
                    let want: Vec<usize> = (0..m)
                        .filter(|&j| {
                            let Some(a) = at[j] else { return false };
                            !(0..m).any(|k| {
                                let steps = k.abs_diff(j).min(m - k.abs_diff(j));
                                let d = steps as f64 * h;
                                let beats = at[k].is_some_and(|b| b > a || (b == a && k < j));
                                k != j && d <= d_max && d < HALF_TURN && beats
                            })
                        })
                        .collect();
                    assert_eq!(got, want, "m {m}, d_max {d_max}, round {round}");
                    kept += got.len();
                }
            }
        }
        assert!(kept > 500, "{kept}");
        let c = Contour::polygon(&fixtures::star(5, 10.0, 3.0)).unwrap();
        let s = SampledContour::new(&c, &SamplingParams { samples: 64 }).unwrap();
        for k in 0..2000 {
            let x = rng.range(-0.5, 1.5);
            let (i, offset) = nearest_to_arc(&s, x);
            let gap = |j: usize| {
                let d = (s.samples()[j].s - x).rem_euclid(1.0);
                d.min(1.0 - d)
            };
            let best = (0..s.len()).map(gap).fold(f64::INFINITY, f64::min);
            assert!(gap(i) <= best + 1e-15, "{k}: {x}");
            assert!(
                (s.samples()[i].s + offset - x)
                    .rem_euclid(1.0)
                    .min(1.0 - (s.samples()[i].s + offset - x).rem_euclid(1.0))
                    < 1e-12
            );
        }
    }

    /// The side points of a dense open contour, found by galloping search, are those a plain
    /// walk over every sample picks by the same rule (the first at or past `NEAR_ARC d_min`
    /// of arc, then the first at or past a spacing beyond the last, out to `d_max`).
    #[test]
    fn open_sides_are_the_plain_walks() {
        use shapemorph_core::{fixtures, Contour, SampledContour, SamplingParams};
        let p = IpanParams {
            d_min: 0.01,
            d_max: 0.02,
            alpha_max: 150f64.to_radians(),
        };
        let star = fixtures::star(9, 10.0, 4.0);
        let c = Contour::polyline(&star).unwrap();
        let mut checked = 0;
        for samples in [600, 5000] {
            let s = SampledContour::new(&c, &SamplingParams { samples }).unwrap();
            let q = shapemorph_core::smooth_points(&s, 0.008);
            let (smp, n) = (s.samples(), s.len());
            for spacing in [0.0005, 0.002, 0.007] {
                for i in 1..n - 1 {
                    for forward in [true, false] {
                        let mut got = Vec::new();
                        open_side(&s, &q, i, forward, &p, spacing, &mut got);
                        let arc = |j: usize| (smp[j].s - smp[i].s).abs();
                        let order: Vec<usize> = if forward {
                            (i + 1..n).collect()
                        } else {
                            (0..i).rev().collect()
                        };
                        let mut want = Vec::new();
                        let mut target = NEAR_ARC * p.d_min;
                        let mut prev = None;
                        for (x, &j) in order.iter().enumerate() {
                            if arc(j) < target {
                                continue;
                            }
                            let before = prev.unwrap_or(if x == 0 { i } else { order[x - 1] });
                            if !side_point(q[i], q[before], q[j], &p, &mut want) {
                                break;
                            }
                            prev = Some(j);
                            target = arc(j) + spacing;
                        }
                        assert_eq!(
                            got, want,
                            "{samples} samples, sample {i}, forward {forward}"
                        );
                        checked += usize::from(!want.is_empty());
                    }
                }
            }
        }
        assert!(checked > 10_000, "{checked}");
    }

    #[test]
    fn angle_between_wraps() {
        assert!((angle_between(3.0, -3.0) - (TAU - 6.0)).abs() < 1e-15);
        assert_eq!(angle_between(0.5, 0.25), 0.25);
    }
}

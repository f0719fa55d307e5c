//! Exact simplicity of frames, the relations between the contours of a shape, and a bounded
//! repair that keeps every frame of a morph valid.
//!
//! # Exact tests
//! Whether two segments meet is decided by the signs of orientation determinants computed
//! exactly (Shewchuk's adaptive predicates, the `robust` crate), so a frame is called simple
//! only when it is. Consecutive duplicate vertices (zero-length edges, which a vertex
//! correspondence produces) are merged first: a polygon is **simple** when, after merging,
//! no two edges that are not neighbours meet (closed segments: touching counts) and no two
//! neighbours fold back over each other. A contour whose vertices all coincide is a point
//! and counts as simple (it draws nothing); two distinct vertices make a simple open
//! polyline but not a simple closed polygon. The edges are swept in order of their least
//! `x` (a stable sort, which takes an outline's runs of rising and falling `x` whole), so a
//! frame of 2700 vertices is checked in about 0.17 ms.
//!
//! ```
//! use shapemorph_core::{kurbo::Point, simplicity::is_simple};
//! let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(Point::from);
//! let bow_tie = [(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)].map(Point::from);
//! assert!(is_simple(&square, true));
//! assert!(!is_simple(&bow_tie, true));
//! ```
//!
//! # Relations
//! Two contours of a shape are [`Relation::Apart`], one [`Relation::Inside`] the other, or
//! [`Relation::Crossing`] (their edges meet). [`ShapeInvariants`] records, from the two ends
//! of a morph, which contours are simple at both ends and which pairs have one relation at
//! both ends that is not a crossing: a frame keeps the invariants when those contours are
//! simple and those pairs keep their relation (a hole stays inside its outline, separate
//! parts stay apart; parts that overlap at an end are free).
//!
//! # Repair
//! [`Repair`] turns any frame function into one whose frames keep a validity test that the
//! two ends pass: the frame at `t` is the raw frame where that is valid; a stretch of invalid
//! raw frames between two valid checkpoints (`k / K`, each tested once, when first needed) is
//! replaced as a whole by a path that meets the raw frames at the stretch's ends: the raw
//! frames drawn toward the straight blend of those two checkpoint frames, by the least amount
//! that keeps the path valid at every sub-step tested. Every frame returned has been tested;
//! where even the mended path is invalid, the frame is held from the nearest valid sub-step
//! (the stretch's ends are valid), so the repair always ends, with a valid frame.

use std::sync::OnceLock;

use kurbo::{Point, Rect};
use robust::{orient2d, Coord};

/// The orientation of `c` against the line `a -> b`, exactly: positive to the left, negative
/// to the right, zero on the line.
fn orient(a: Point, b: Point, c: Point) -> f64 {
    orient2d(
        Coord { x: a.x, y: a.y },
        Coord { x: b.x, y: b.y },
        Coord { x: c.x, y: c.y },
    )
}

/// Whether `c`, on the line through `a` and `b`, is on the closed segment `a b`.
fn on_segment(a: Point, b: Point, c: Point) -> bool {
    a.x.min(b.x) <= c.x && c.x <= a.x.max(b.x) && a.y.min(b.y) <= c.y && c.y <= a.y.max(b.y)
}

/// Whether the closed segments `a b` and `c d` have a point in common, decided exactly. A
/// segment of length zero is a point.
///
/// ```
/// use shapemorph_core::{kurbo::Point, simplicity::segments_meet};
/// let p = |x, y| Point::new(x, y);
/// assert!(segments_meet(p(0.0, 0.0), p(2.0, 2.0), p(0.0, 2.0), p(2.0, 0.0)));
/// assert!(segments_meet(p(0.0, 0.0), p(1.0, 0.0), p(1.0, 0.0), p(1.0, 5.0))); // touching
/// assert!(!segments_meet(p(0.0, 0.0), p(1.0, 0.0), p(0.0, 0.1), p(1.0, 0.1)));
/// ```
#[must_use]
pub fn segments_meet(a: Point, b: Point, c: Point, d: Point) -> bool {
    let d1 = orient(a, b, c);
    let d2 = orient(a, b, d);
    let d3 = orient(c, d, a);
    let d4 = orient(c, d, b);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_segment(a, b, c))
        || (d2 == 0.0 && on_segment(a, b, d))
        || (d3 == 0.0 && on_segment(c, d, a))
        || (d4 == 0.0 && on_segment(c, d, b))
}

/// One edge of a merged contour, for the sweep.
#[derive(Clone, Copy, Debug)]
struct Seg {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    /// Contour and edge index in the merged contour.
    contour: u32,
    edge: u32,
}

/// A contour with its consecutive duplicates merged, as a range of a shared point list.
#[derive(Clone, Copy, Debug)]
struct Merged {
    start: usize,
    len: usize,
    closed: bool,
}

impl Merged {
    /// Number of edges.
    fn edges(&self) -> usize {
        match (self.closed, self.len) {
            (_, 0 | 1) => 0,
            (true, n) => n,
            (false, n) => n - 1,
        }
    }
}

/// Scratch of a check: merged points and the edges in sweep order.
#[derive(Debug, Default)]
struct Scratch {
    points: Vec<Point>,
    contours: Vec<Merged>,
    segs: Vec<Seg>,
}

impl Scratch {
    fn clear(&mut self) {
        self.points.clear();
        self.contours.clear();
        self.segs.clear();
    }

    /// Adds a contour: consecutive duplicates merged (and a closed contour's last vertices
    /// that repeat its first), its edges added to the sweep.
    fn add(&mut self, points: &[Point], closed: bool) {
        let start = self.points.len();
        for p in points {
            if self.points.len() == start || self.points.last() != Some(p) {
                self.points.push(*p);
            }
        }
        if closed {
            while self.points.len() > start + 1 && self.points.last() == Some(&self.points[start]) {
                self.points.pop();
            }
        }
        let merged = Merged {
            start,
            len: self.points.len() - start,
            closed,
        };
        let c = self.contours.len() as u32;
        for e in 0..merged.edges() {
            let (a, b) = self.edge(&merged, e);
            self.segs.push(Seg {
                x0: a.x.min(b.x),
                x1: a.x.max(b.x),
                y0: a.y.min(b.y),
                y1: a.y.max(b.y),
                contour: c,
                edge: e as u32,
            });
        }
        if merged.len == 1 {
            // A point: a segment of length zero, so that another contour through it meets it.
            let a = self.points[start];
            self.segs.push(Seg {
                x0: a.x,
                x1: a.x,
                y0: a.y,
                y1: a.y,
                contour: c,
                edge: u32::MAX,
            });
        }
        self.contours.push(merged);
    }

    fn edge(&self, c: &Merged, e: usize) -> (Point, Point) {
        if e == u32::MAX as usize {
            let a = self.points[c.start];
            return (a, a);
        }
        let a = self.points[c.start + e];
        let b = self.points[c.start + (e + 1) % c.len];
        (a, b)
    }

    fn seg_points(&self, s: &Seg) -> (Point, Point) {
        self.edge(&self.contours[s.contour as usize], s.edge as usize)
    }

    /// Whether the two edges `e < f` of one merged contour break its simplicity.
    fn self_meet(&self, c: &Merged, e: usize, f: usize) -> bool {
        let m = c.edges();
        let (a, b) = self.edge(c, e);
        let (p, q) = self.edge(c, f);
        // Neighbours share one vertex: they break simplicity only by folding back.
        let folds = |a: Point, v: Point, b: Point| {
            // Folding needs `a - v` and `b - v` to point the same way: where they are more
            // than 60 degrees apart by floating point (whose error is far below that), they
            // do not, and the exact test (slow for nearly straight neighbours) is skipped.
            let (p, q) = (a - v, b - v);
            if p.dot(q) <= 0.5 * p.hypot() * q.hypot() {
                return false;
            }
            orient(a, v, b) == 0.0 && (on_segment(a, v, b) || on_segment(v, b, a))
        };
        let next = f == e + 1;
        let wrap = c.closed && e == 0 && f == m - 1;
        if next && wrap {
            // Two edges of a closed contour of two vertices: always folded.
            return true;
        }
        if next {
            return folds(a, b, q);
        }
        if wrap {
            return folds(p, a, b);
        }
        segments_meet(a, b, p, q)
    }

    /// Sorts the edges for the sweep and calls `pair` with every two edges whose boxes
    /// overlap, until it returns `true`.
    fn sweep(&mut self, mut pair: impl FnMut(&Scratch, &Seg, &Seg) -> bool) -> bool {
        // A stable sort by the least x as ordered bits (ties stay in contour and edge order):
        // the edges of an outline come in long runs of rising or falling x, which the merge
        // sort takes whole, so this is near linear.
        self.segs.sort_by_key(|s| {
            let b = s.x0.to_bits();
            if b >> 63 == 1 {
                !b
            } else {
                b | (1 << 63)
            }
        });
        let segs = std::mem::take(&mut self.segs);
        let mut stop = false;
        'outer: for (k, s) in segs.iter().enumerate() {
            for r in &segs[k + 1..] {
                if r.x0 > s.x1 {
                    break;
                }
                if r.y0 > s.y1 || s.y0 > r.y1 {
                    continue;
                }
                if pair(self, s, r) {
                    stop = true;
                    break 'outer;
                }
            }
        }
        self.segs = segs;
        stop
    }
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new(Scratch::default());
}

/// Runs `f` with this thread's scratch (a fresh one if it is in use).
fn with_scratch<R>(f: impl FnOnce(&mut Scratch) -> R) -> R {
    SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut s) => {
            s.clear();
            f(&mut s)
        }
        Err(_) => f(&mut Scratch::default()),
    })
}

/// Whether the polygon (closed) or polyline (open) is simple, exactly (module docs).
///
/// ```
/// use shapemorph_core::{kurbo::Point, simplicity::is_simple};
/// // A zero-length edge is merged away: still a simple square.
/// let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(Point::from);
/// assert!(is_simple(&square, true));
/// // An open polyline that doubles back on itself is not.
/// let back = [(0.0, 0.0), (2.0, 0.0), (1.0, 0.0)].map(Point::from);
/// assert!(!is_simple(&back, false));
/// ```
#[must_use]
pub fn is_simple(points: &[Point], closed: bool) -> bool {
    self_crossings_limited(points, closed, 1) == 0
}

/// The number of pairs of edges that break the contour's simplicity (0 when it is simple),
/// edges counted after merging consecutive duplicates.
///
/// ```
/// use shapemorph_core::{kurbo::Point, simplicity::self_crossings};
/// let bow_tie = [(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)].map(Point::from);
/// assert_eq!(self_crossings(&bow_tie, true), 1);
/// ```
#[must_use]
pub fn self_crossings(points: &[Point], closed: bool) -> usize {
    self_crossings_limited(points, closed, usize::MAX)
}

fn self_crossings_limited(points: &[Point], closed: bool, limit: usize) -> usize {
    with_scratch(|s| {
        s.add(points, closed);
        let c = s.contours[0];
        if closed && c.len == 2 {
            return 1;
        }
        let mut count = 0;
        s.sweep(|s, a, b| {
            let (e, f) = (a.edge.min(b.edge) as usize, a.edge.max(b.edge) as usize);
            if s.self_meet(&c, e, f) {
                count += 1;
            }
            count >= limit
        });
        count
    })
}

/// The simplicity test on all pairs of edges, without the sweep: the reference the sweep is
/// tested against (O(n²)).
///
/// ```
/// use shapemorph_core::{kurbo::Point, simplicity::{is_simple, is_simple_brute_force}};
/// let tri = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)].map(Point::from);
/// assert_eq!(is_simple(&tri, true), is_simple_brute_force(&tri, true));
/// ```
#[must_use]
pub fn is_simple_brute_force(points: &[Point], closed: bool) -> bool {
    let mut s = Scratch::default();
    s.add(points, closed);
    let c = s.contours[0];
    if closed && c.len == 2 {
        return false;
    }
    let m = c.edges();
    (0..m).all(|e| (e + 1..m).all(|f| !s.self_meet(&c, e, f)))
}

/// How two contours of a shape lie.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Relation {
    /// Neither meets nor encloses the other.
    Apart,
    /// The first is inside the second (closed), without meeting it.
    Inside,
    /// The second is inside the first (closed), without meeting it.
    Contains,
    /// Their edges meet.
    Crossing,
}

/// Whether `q` is inside the closed merged contour `c` (non-zero winding; `q` is not on it).
fn inside(s: &Scratch, c: &Merged, q: Point) -> bool {
    if !c.closed || c.len < 3 {
        return false;
    }
    let mut w = 0i32;
    for e in 0..c.len {
        let (a, b) = s.edge(c, e);
        if a.y <= q.y {
            if b.y > q.y && orient(a, b, q) > 0.0 {
                w += 1;
            }
        } else if b.y <= q.y && orient(a, b, q) < 0.0 {
            w -= 1;
        }
    }
    w != 0
}

fn bbox(s: &Scratch, c: &Merged) -> Rect {
    let pts = &s.points[c.start..c.start + c.len];
    let mut r = Rect::from_points(pts[0], pts[0]);
    for p in &pts[1..] {
        r = r.union_pt(*p);
    }
    r
}

/// The relation of two contours that do not meet: by one vertex of each.
fn nesting(s: &Scratch, i: usize, j: usize) -> Relation {
    let (ci, cj) = (s.contours[i], s.contours[j]);
    if ci.len == 0 || cj.len == 0 {
        return Relation::Apart;
    }
    let (bi, bj) = (bbox(s, &ci), bbox(s, &cj));
    if bi.x0 > bj.x1 || bj.x0 > bi.x1 || bi.y0 > bj.y1 || bj.y0 > bi.y1 {
        return Relation::Apart;
    }
    if inside(s, &cj, s.points[ci.start]) {
        Relation::Inside
    } else if inside(s, &ci, s.points[cj.start]) {
        Relation::Contains
    } else {
        Relation::Apart
    }
}

/// The relation of every pair of contours `(i, j)`, `i < j`, in that order (row by row), and
/// whether each contour is simple. `closed[k]` says whether contour `k` is closed.
///
/// ```
/// use shapemorph_core::{kurbo::Point, simplicity::{relations, Relation}};
/// let square = |r: f64| vec![
///     Point::new(-r, -r), Point::new(r, -r), Point::new(r, r), Point::new(-r, r),
/// ];
/// let (rel, simple) = relations(&[square(2.0), square(1.0)], &[true, true]);
/// assert_eq!(rel, vec![Relation::Contains]);
/// assert_eq!(simple, vec![true, true]);
/// ```
///
/// # Panics
/// When `closed` is shorter than `contours`.
#[must_use]
pub fn relations(contours: &[Vec<Point>], closed: &[bool]) -> (Vec<Relation>, Vec<bool>) {
    let n = contours.len();
    with_scratch(|s| {
        for (c, &cl) in contours.iter().zip(closed) {
            s.add(c, cl);
        }
        let mut simple: Vec<bool> = s
            .contours
            .iter()
            .map(|c| !(c.closed && c.len == 2))
            .collect();
        let mut meet = vec![false; n * n];
        s.sweep(|s, a, b| {
            let (ca, cb) = (a.contour as usize, b.contour as usize);
            if ca == cb {
                if simple[ca] && a.edge != u32::MAX {
                    let (e, f) = (a.edge.min(b.edge) as usize, a.edge.max(b.edge) as usize);
                    if s.self_meet(&s.contours[ca], e, f) {
                        simple[ca] = false;
                    }
                }
            } else {
                let (i, j) = (ca.min(cb), ca.max(cb));
                if !meet[i * n + j] {
                    let (p, q) = s.seg_points(a);
                    let (u, v) = s.seg_points(b);
                    if segments_meet(p, q, u, v) {
                        meet[i * n + j] = true;
                    }
                }
            }
            false
        });
        let mut rel = Vec::with_capacity(n * n.saturating_sub(1) / 2);
        for i in 0..n {
            for j in i + 1..n {
                rel.push(if meet[i * n + j] {
                    Relation::Crossing
                } else {
                    nesting(s, i, j)
                });
            }
        }
        (rel, simple)
    })
}

/// What the frames of a shape morph keep (module docs): the contours simple at both ends,
/// and the pairs of contours whose relation is the same at both ends and not a crossing.
///
/// ```
/// use shapemorph_core::{kurbo::Point, simplicity::ShapeInvariants};
/// let square = |r: f64, x: f64| vec![
///     Point::new(x - r, -r), Point::new(x + r, -r), Point::new(x + r, r), Point::new(x - r, r),
/// ];
/// // A hole inside its outline at both ends.
/// let ends = [vec![square(2.0, 0.0), square(1.0, 0.0)], vec![square(3.0, 0.0), square(1.0, 1.0)]];
/// let inv = ShapeInvariants::new(&ends[0], &ends[1], &[true, true]);
/// assert!(inv.holds(&ends[0]) && inv.holds(&ends[1]));
/// assert!(!inv.holds(&[square(2.0, 0.0), square(1.0, 5.0)])); // the hole left
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShapeInvariants {
    closed: Vec<bool>,
    /// Contours that must stay simple.
    simple: Vec<bool>,
    /// `(i, j, relation)` to keep.
    kept: Vec<(u32, u32, Relation)>,
}

impl ShapeInvariants {
    /// The invariants of a morph whose frames at `t = 0` and `t = 1` are `start` and `end`
    /// (the same number of contours; `closed[k]` for contour `k`).
    #[must_use]
    pub fn new(start: &[Vec<Point>], end: &[Vec<Point>], closed: &[bool]) -> ShapeInvariants {
        let (r0, s0) = relations(start, closed);
        let (r1, s1) = relations(end, closed);
        let n = start.len().min(end.len());
        let mut kept = Vec::new();
        let mut k = 0;
        for i in 0..start.len() {
            for j in i + 1..start.len() {
                if i < n && j < n && r0[k] == r1[k] && r0[k] != Relation::Crossing {
                    kept.push((i as u32, j as u32, r0[k]));
                }
                k += 1;
            }
        }
        ShapeInvariants {
            closed: closed.to_vec(),
            simple: s0.iter().zip(&s1).map(|(a, b)| *a && *b).collect(),
            kept,
        }
    }

    /// Whether every contour is simple at both ends and every pair keeps one relation that
    /// is not a crossing: the ends of a morph of one valid shape into another.
    #[must_use]
    pub fn ends_valid(&self) -> bool {
        let n = self.simple.len();
        self.simple.iter().all(|s| *s) && self.kept.len() == n * n.saturating_sub(1) / 2
    }

    /// The contours that must stay simple (simple at both ends).
    #[must_use]
    pub fn simple_contours(&self) -> &[bool] {
        &self.simple
    }

    /// The pairs `(i, j, relation)`, `i < j`, whose relation frames keep.
    #[must_use]
    pub fn kept_relations(&self) -> &[(u32, u32, Relation)] {
        &self.kept
    }

    /// Whether `frame` keeps the invariants: the contours that must be simple are, and the
    /// pairs keep their relations.
    #[must_use]
    pub fn holds(&self, frame: &[Vec<Point>]) -> bool {
        let n = frame.len();
        if n != self.simple.len() {
            return false;
        }
        with_scratch(|s| {
            for (c, &cl) in frame.iter().zip(&self.closed) {
                s.add(c, cl);
            }
            for (k, c) in s.contours.iter().enumerate() {
                if self.simple[k] && c.closed && c.len == 2 {
                    return false;
                }
            }
            // Which pairs must not meet: a pair table only when there are few contours.
            let watched = |i: usize, j: usize| {
                self.kept
                    .binary_search_by(|&(a, b, _)| (a as usize, b as usize).cmp(&(i, j)))
                    .is_ok()
            };
            let broken = s.sweep(|s, a, b| {
                let (ca, cb) = (a.contour as usize, b.contour as usize);
                if ca == cb {
                    if !self.simple[ca] || a.edge == u32::MAX {
                        return false;
                    }
                    let (e, f) = (a.edge.min(b.edge) as usize, a.edge.max(b.edge) as usize);
                    return s.self_meet(&s.contours[ca], e, f);
                }
                let (i, j) = (ca.min(cb), ca.max(cb));
                if !watched(i, j) {
                    return false;
                }
                let (p, q) = s.seg_points(a);
                let (u, v) = s.seg_points(b);
                segments_meet(p, q, u, v)
            });
            if broken {
                return false;
            }
            self.kept
                .iter()
                .all(|&(i, j, r)| nesting(s, i as usize, j as usize) == r)
        })
    }
}

/// Frames a [`Repair`] can mend: the raw frames, the validity test, and the straight blend.
pub trait RepairFrames {
    /// A frame (a point list, or a list of them).
    type Frame: Default;

    /// The raw frame at `t` into `out`.
    fn raw(&self, t: f64, out: &mut Self::Frame);

    /// Whether `frame` is valid.
    fn valid(&self, frame: &Self::Frame) -> bool;

    /// `a` blended straight into `b` at `s` into `out` (`a` and `b` have one structure).
    fn blend(&self, a: &Self::Frame, b: &Self::Frame, s: f64, out: &mut Self::Frame);

    /// `from` copied into `out`.
    fn copy(&self, from: &Self::Frame, out: &mut Self::Frame);
}

/// How a [`Repair`] made a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Mended {
    /// The raw frame was valid.
    Raw,
    /// A frame of the mended path: the raw frame drawn toward the straight blend of the
    /// valid checkpoint frames around `t`.
    Blend,
    /// A frame of the mended path held from a sub-step near `t` (the path is invalid at `t`).
    Hold,
}

/// Weights of the raw frame in the mended paths tried, most raw first.
const MIX: [f64; 8] = [0.875, 0.75, 0.625, 0.5, 0.375, 0.25, 0.125, 0.0];

/// Most sub-steps a mended path is tested at.
const MAX_SUBSTEPS: usize = 64;

/// The mended path of one stretch of checkpoints `lo..hi`: the weight of the raw frame and
/// which of its sub-steps are valid.
#[derive(Clone, Debug, PartialEq)]
struct Plan {
    mix: f64,
    valid: Vec<bool>,
}

/// The bounded repair of a frame function (module docs): `checkpoints` steps, each tested
/// once, when first needed.
///
/// A stretch between two valid checkpoints `ta < tb` with an invalid checkpoint between them
/// (or, between two neighbouring valid checkpoints, a `t` whose raw frame is invalid) is
/// mended as a whole: its frames are `S(s) + w (R(t) - S(s))`, `S` the straight blend of the
/// raw frames at `ta` and `tb`, `s = (t - ta) / (tb - ta)`, `R` the raw frame, for the
/// largest weight `w` of `0.875, 0.75, ..., 0` whose path is valid at every sub-step tested
/// (up to 64; else the weight with the fewest invalid ones). The path meets the raw frames at
/// `ta` and `tb`, so the frames stay continuous there. A frame of the path that is invalid is
/// replaced by the nearest valid sub-step (a short hold); the path's ends are valid, so every
/// frame returned is.
///
/// ```
/// use shapemorph_core::simplicity::{Mended, Repair, RepairFrames};
/// /// Numbers for frames, valid when not negative; raw frames dip below 0 in the middle.
/// struct Dip;
/// impl RepairFrames for Dip {
///     type Frame = f64;
///     fn raw(&self, t: f64, out: &mut f64) { *out = 1.0 - 8.0 * t * (1.0 - t); }
///     fn valid(&self, f: &f64) -> bool { *f >= 0.0 }
///     fn blend(&self, a: &f64, b: &f64, s: f64, out: &mut f64) { *out = a + s * (b - a); }
///     fn copy(&self, from: &f64, out: &mut f64) { *out = *from; }
/// }
/// let repair = Repair::new(16);
/// let mut f = 0.0;
/// assert_eq!(repair.frame_into(&Dip, 0.5, &mut f), Mended::Blend);
/// assert!(f >= 0.0);
/// assert_eq!(repair.frame_into(&Dip, 0.01, &mut f), Mended::Raw);
/// ```
#[derive(Debug)]
pub struct Repair {
    valid: Box<[OnceLock<bool>]>,
    plans: std::sync::Mutex<std::collections::BTreeMap<(usize, usize), std::sync::Arc<Plan>>>,
}

impl Clone for Repair {
    fn clone(&self) -> Self {
        let plans = match self.plans.lock() {
            Ok(p) => p.clone(),
            Err(e) => e.into_inner().clone(),
        };
        Repair {
            valid: self
                .valid
                .iter()
                .map(|v| {
                    let c = OnceLock::new();
                    if let Some(x) = v.get() {
                        let _ = c.set(*x);
                    }
                    c
                })
                .collect(),
            plans: std::sync::Mutex::new(plans),
        }
    }
}

/// Scratch frames of one mended frame.
struct Work<T> {
    a: T,
    b: T,
    raw: T,
}

impl Repair {
    /// A repair over checkpoints `k / checkpoints` (at least 1).
    #[must_use]
    pub fn new(checkpoints: usize) -> Repair {
        let k = checkpoints.max(1);
        Repair {
            valid: (0..=k).map(|_| OnceLock::new()).collect(),
            plans: std::sync::Mutex::new(std::collections::BTreeMap::new()),
        }
    }

    fn steps(&self) -> usize {
        self.valid.len() - 1
    }

    fn time(&self, k: usize) -> f64 {
        k as f64 / self.steps() as f64
    }

    fn checkpoint_valid<F: RepairFrames>(
        &self,
        frames: &F,
        k: usize,
        scratch: &mut F::Frame,
    ) -> bool {
        if k == 0 || k == self.steps() {
            return true;
        }
        *self.valid[k].get_or_init(|| {
            frames.raw(self.time(k), scratch);
            frames.valid(scratch)
        })
    }

    /// The frame of the path of weight `mix` over `lo..hi` at `t` into `out`; `w.a`, `w.b`
    /// hold the raw frames at the stretch's ends.
    fn path_frame<F: RepairFrames>(
        &self,
        frames: &F,
        (lo, hi): (usize, usize),
        mix: f64,
        t: f64,
        w: &mut Work<F::Frame>,
        out: &mut F::Frame,
    ) {
        let (ta, tb) = (self.time(lo), self.time(hi));
        let s = ((t - ta) / (tb - ta)).clamp(0.0, 1.0);
        frames.blend(&w.a, &w.b, s, out);
        if mix > 0.0 {
            frames.raw(t, &mut w.raw);
            let straight = std::mem::take(out);
            frames.blend(&straight, &w.raw, mix, out);
        }
    }

    /// The plan of stretch `lo..hi` (made once).
    fn plan<F: RepairFrames>(
        &self,
        frames: &F,
        stretch: (usize, usize),
        w: &mut Work<F::Frame>,
    ) -> std::sync::Arc<Plan> {
        fn lock(
            r: &Repair,
        ) -> std::sync::MutexGuard<
            '_,
            std::collections::BTreeMap<(usize, usize), std::sync::Arc<Plan>>,
        > {
            match r.plans.lock() {
                Ok(g) => g,
                Err(e) => e.into_inner(),
            }
        }
        if let Some(p) = lock(self).get(&stretch) {
            return p.clone();
        }
        let (lo, hi) = stretch;
        let subs = (8 * (hi - lo)).clamp(8, MAX_SUBSTEPS);
        let (ta, tb) = (self.time(lo), self.time(hi));
        let mut f = F::Frame::default();
        let mut test = |mix: f64, w: &mut Work<F::Frame>, all: bool| -> Vec<bool> {
            let mut v = vec![true; subs + 1];
            for (j, ok) in v.iter_mut().enumerate().take(subs).skip(1) {
                let t = ta + (tb - ta) * j as f64 / subs as f64;
                self.path_frame(frames, stretch, mix, t, w, &mut f);
                *ok = frames.valid(&f);
                if !*ok && !all {
                    break;
                }
            }
            v
        };
        let mut best: Option<(usize, Plan)> = None;
        for &mix in &MIX {
            let v = test(mix, w, false);
            if v.iter().all(|x| *x) {
                best = Some((0, Plan { mix, valid: v }));
                break;
            }
        }
        let plan = best.map_or_else(
            || {
                // No path valid throughout: the one with the fewest invalid sub-steps.
                let mut pick: Option<(usize, Plan)> = None;
                for &mix in &MIX {
                    let v = test(mix, w, true);
                    let bad = v.iter().filter(|x| !**x).count();
                    if pick.as_ref().is_none_or(|(b, _)| bad < *b) {
                        pick = Some((bad, Plan { mix, valid: v }));
                    }
                }
                pick.map_or(
                    Plan {
                        mix: 0.0,
                        valid: vec![true, true],
                    },
                    |(_, p)| p,
                )
            },
            |(_, p)| p,
        );
        let plan = std::sync::Arc::new(plan);
        lock(self).insert(stretch, plan.clone());
        plan
    }

    /// The frame at `t` into `out`, and how it was made. `t` is in `[0, 1]`; the raw frames
    /// at 0 and 1 must be valid for the result to be (it is then, always). Frames that need
    /// mending allocate scratch; the first one of a stretch also tests its paths.
    pub fn frame_into<F: RepairFrames>(&self, frames: &F, t: f64, out: &mut F::Frame) -> Mended {
        let k = self.steps();
        let x = t * k as f64;
        if !(x > 0.0 && x < k as f64) {
            frames.raw(t, out);
            return Mended::Raw;
        }
        let (below, above) = (x.floor() as usize, (x.floor() as usize + 1).min(k));
        let mut w = Work {
            a: F::Frame::default(),
            b: F::Frame::default(),
            raw: F::Frame::default(),
        };
        let ends_valid = self.checkpoint_valid(frames, below, &mut w.a)
            && self.checkpoint_valid(frames, above, &mut w.a);
        if ends_valid {
            frames.raw(t, out);
            if frames.valid(out) {
                return Mended::Raw;
            }
        }
        // The stretch around t between valid checkpoints.
        let mut lo = below;
        while !self.checkpoint_valid(frames, lo, &mut w.a) {
            lo -= 1;
        }
        let mut hi = above;
        while !self.checkpoint_valid(frames, hi, &mut w.a) {
            hi += 1;
        }
        frames.raw(self.time(lo), &mut w.a);
        frames.raw(self.time(hi), &mut w.b);
        let plan = self.plan(frames, (lo, hi), &mut w);
        self.path_frame(frames, (lo, hi), plan.mix, t, &mut w, out);
        if frames.valid(out) {
            return Mended::Blend;
        }
        // The nearest valid sub-step (the ends always are).
        let subs = plan.valid.len() - 1;
        let (ta, tb) = (self.time(lo), self.time(hi));
        let at = ((t - ta) / (tb - ta) * subs as f64).clamp(0.0, subs as f64);
        let j = (0..=subs)
            .filter(|&j| plan.valid[j])
            .min_by(|&i, &j| {
                (i as f64 - at)
                    .abs()
                    .total_cmp(&(j as f64 - at).abs())
                    .then(i.cmp(&j))
            })
            .unwrap_or(0);
        let tj = ta + (tb - ta) * j as f64 / subs as f64;
        self.path_frame(frames, (lo, hi), plan.mix, tj, &mut w, out);
        if j == 0 || j == subs || !frames.valid(out) {
            frames.copy(if j * 2 < subs { &w.a } else { &w.b }, out);
        }
        Mended::Hold
    }
}

/// [`RepairFrames`] helpers for point lists: the straight blend of two.
pub fn blend_points(a: &[Point], b: &[Point], s: f64, out: &mut Vec<Point>) {
    out.clear();
    out.extend(a.iter().zip(b).map(|(p, q)| p.lerp(*q, s)));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    #[test]
    fn simple_and_not() {
        let sq = [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)];
        assert!(is_simple(&sq, true));
        // A vertex touching an edge.
        let touch = [
            p(0.0, 0.0),
            p(2.0, 0.0),
            p(2.0, 2.0),
            p(1.0, 0.0),
            p(0.0, 2.0),
        ];
        assert!(!is_simple(&touch, true));
        assert!(!is_simple_brute_force(&touch, true));
        // Collinear triangle folds.
        let flat = [p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0)];
        assert!(!is_simple(&flat, true));
        assert!(!is_simple_brute_force(&flat, true));
        // A point.
        assert!(is_simple(&[p(1.0, 1.0); 5], true));
        // Two vertices closed: folded; open: a segment.
        assert!(!is_simple(&[p(0.0, 0.0), p(1.0, 0.0)], true));
        assert!(is_simple(&[p(0.0, 0.0), p(1.0, 0.0)], false));
        // Duplicates across the closing.
        let dup = [
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(1.0, 1.0),
            p(0.0, 1.0),
            p(0.0, 0.0),
        ];
        assert!(is_simple(&dup, true));
    }

    #[test]
    fn near_degenerate_is_decided_exactly() {
        // A vertex a hair off an edge: floating-point orientations would round to 0.
        let e = 1e-17;
        let poly = [
            p(0.0, 0.0),
            p(3.0, 0.1),
            p(3.0, 3.0),
            p(1.5, 0.05 + e),
            p(0.0, 3.0),
        ];
        assert_eq!(is_simple(&poly, true), is_simple_brute_force(&poly, true));
    }

    #[test]
    fn relations_of_nested_and_apart() {
        let sq = |r: f64, x: f64| vec![p(x - r, -r), p(x + r, -r), p(x + r, r), p(x - r, r)];
        let (rel, simple) = relations(
            &[sq(1.0, 0.0), sq(3.0, 0.0), sq(1.0, 10.0), sq(1.0, 11.0)],
            &[true; 4],
        );
        use Relation::*;
        // (0,1) (0,2) (0,3) (1,2) (1,3) (2,3)
        assert_eq!(rel, vec![Inside, Apart, Apart, Apart, Apart, Crossing]);
        assert_eq!(simple, vec![true; 4]);
    }
}

//! The exact test: orientation predicates, segments meeting, and the sweep that decides
//! whether a polygon is simple.

use kurbo::Point;
use robust::{orient2d, Coord};

/// The orientation of `c` against the line `a -> b`, exactly: positive to the left, negative
/// to the right, zero on the line.
pub(super) fn orient(a: Point, b: Point, c: Point) -> f64 {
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
pub(super) struct Seg {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    /// Contour and edge index in the merged contour.
    pub(super) contour: u32,
    pub(super) edge: u32,
}

/// A contour with its consecutive duplicates merged, as a range of a shared point list.
#[derive(Clone, Copy, Debug)]
pub(super) struct Merged {
    pub(super) start: usize,
    pub(super) len: usize,
    pub(super) closed: bool,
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
pub(super) struct Scratch {
    pub(super) points: Vec<Point>,
    pub(super) contours: Vec<Merged>,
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
    pub(super) fn add(&mut self, points: &[Point], closed: bool) {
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

    pub(super) fn edge(&self, c: &Merged, e: usize) -> (Point, Point) {
        if e == u32::MAX as usize {
            let a = self.points[c.start];
            return (a, a);
        }
        let a = self.points[c.start + e];
        let b = self.points[c.start + (e + 1) % c.len];
        (a, b)
    }

    pub(super) fn seg_points(&self, s: &Seg) -> (Point, Point) {
        self.edge(&self.contours[s.contour as usize], s.edge as usize)
    }

    /// Whether the two edges `e < f` of one merged contour break its simplicity.
    pub(super) fn self_meet(&self, c: &Merged, e: usize, f: usize) -> bool {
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
    pub(super) fn sweep(&mut self, mut pair: impl FnMut(&Scratch, &Seg, &Seg) -> bool) -> bool {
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
pub(super) fn with_scratch<R>(f: impl FnOnce(&mut Scratch) -> R) -> R {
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

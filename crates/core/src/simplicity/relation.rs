//! The relations between the contours of a shape (apart, inside, crossing) and the
//! invariants a shape morph's frames keep.

use kurbo::{Point, Rect};

use super::exact::{orient, segments_meet, with_scratch, Merged, Scratch};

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

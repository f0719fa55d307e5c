//! The breaks of a contour (the points where the output must have a vertex) and its points
//! at arc lengths, one query or a walk.

use kurbo::{ParamCurve, PathSeg, Point};

use super::CorrespondenceParams;
use crate::contour::Contour;

/// A point on a contour at which the output polygon must have a vertex.
#[derive(Clone, Copy, Debug)]
pub(super) struct Break {
    /// Processing-order arc length.
    arc: f64,
    /// The exact point there.
    point: Point,
}

/// Segment joins (exact) and, on curves, evenly spaced points no farther apart than
/// `resolution * perimeter`.
pub(super) fn breaks(c: &Contour, params: &CorrespondenceParams) -> Vec<Break> {
    let total = c.perimeter();
    let step = params.curve_resolution * total;
    let finest = 1e-6 * total;
    let mut out = Vec::with_capacity(c.segments().len() + 1);
    for (i, seg) in c.segments().iter().enumerate() {
        let a0 = c.segment_start(i);
        let a1 = c.segment_start(i + 1);
        out.push(Break {
            arc: a0,
            point: seg.start(),
        });
        if !matches!(seg, PathSeg::Line(_)) {
            let len = if params.curve_tolerance > 0.0 {
                let k = max_curvature(seg);
                if k > 0.0 {
                    (8.0 * params.curve_tolerance / k).sqrt().max(finest)
                } else {
                    a1 - a0
                }
            } else {
                step
            };
            let pieces = ((a1 - a0) / len).ceil().clamp(1.0, 1e9) as usize;
            for k in 1..pieces {
                let arc = a0 + (a1 - a0) * k as f64 / pieces as f64;
                let (j, t) = c.locate(arc);
                out.push(Break {
                    arc,
                    point: c.segments()[j].eval(t),
                });
            }
        }
    }
    if !c.is_closed() {
        let last = c.segments().len() - 1;
        out.push(Break {
            arc: total,
            point: c.segments()[last].end(),
        });
    }
    out
}

/// The largest curvature of a curve segment, over 65 evenly spaced parameters (0 for a line;
/// infinite at a cusp).
fn max_curvature(seg: &PathSeg) -> f64 {
    use kurbo::ParamCurveCurvature;
    (0..=64)
        .map(|k| {
            let t = f64::from(k) / 64.0;
            match seg {
                PathSeg::Line(_) => 0.0,
                PathSeg::Quad(q) => q.curvature(t).abs(),
                PathSeg::Cubic(c) => c.curvature(t).abs(),
            }
        })
        .filter(|k| !k.is_nan())
        .fold(0.0, f64::max)
}

/// The contour as a polygon in the input's direction, vertex 0 at the input's start: every
/// segment join exactly and, on curves, the points a correspondence of the contour with
/// itself would have under `params`.
pub(crate) fn outline_vertices(c: &Contour, params: &CorrespondenceParams) -> Vec<Point> {
    let mut v: Vec<Point> = breaks(c, params).iter().map(|b| b.point).collect();
    if c.is_closed() && c.is_reversed() {
        v[1..].reverse();
    } else if c.is_reversed() {
        v.reverse();
    }
    v
}

/// The point at arc length `arc`, exact when a break is there: [`ArcLookup`] for one query.
pub(super) fn point_at_arc(c: &Contour, br: &[Break], arc: f64) -> Point {
    ArcLookup::new(c, br).at(arc)
}

/// Points at arc lengths of one contour, exact at its breaks. Queries whose arc lengths
/// ascend resume both searches (the break, the segment) where the last one ended, so a
/// walk along the contour costs a pass, not a search a point; any other query searches.
pub(super) struct ArcLookup<'a> {
    c: &'a Contour,
    br: &'a [Break],
    /// The last query's arc length (`+∞` before the first: that one searches).
    last: f64,
    /// The first break at or past `last - tol`.
    k: usize,
    /// The last segment starting at or before `last`.
    seg: usize,
}

impl<'a> ArcLookup<'a> {
    pub(super) fn new(c: &'a Contour, br: &'a [Break]) -> Self {
        ArcLookup {
            c,
            br,
            last: f64::INFINITY,
            k: 0,
            seg: 0,
        }
    }

    pub(super) fn at(&mut self, arc: f64) -> Point {
        let (c, br) = (self.c, self.br);
        let total = c.perimeter();
        let arc = if c.is_closed() {
            if (0.0..total).contains(&arc) {
                arc
            } else {
                arc.rem_euclid(total)
            }
        } else {
            arc.clamp(0.0, total)
        };
        let tol = total * 1e-12;
        let ascending = arc >= self.last;
        // `br.partition_point(|b| b.arc < arc - tol)`, resumed when ascending.
        let k = if ascending {
            let mut k = self.k;
            while k < br.len() && br[k].arc < arc - tol {
                k += 1;
            }
            k
        } else {
            br.partition_point(|b| b.arc < arc - tol)
        };
        // The last segment whose start is at or before `arc` (as `Contour::locate` finds).
        let n = c.segments().len();
        let seg = if ascending {
            let mut i = self.seg;
            while i + 1 < n && c.segment_start(i + 1) <= arc {
                i += 1;
            }
            i
        } else {
            c.locate(arc).0
        };
        (self.last, self.k, self.seg) = (arc, k, seg);
        if k < br.len() && (br[k].arc - arc).abs() <= tol {
            return br[k].point;
        }
        if c.is_closed() && k == br.len() && (total - arc) <= tol {
            return br[0].point;
        }
        c.segments()[seg].eval(c.locate_in(seg, arc))
    }
}

/// Calls `f(fraction, point)` for every break strictly inside the arc that starts at `start`
/// and runs `len` forward (or backward when `backward`).
pub(super) fn collect_breaks(
    br: &[Break],
    total: f64,
    closed: bool,
    start: f64,
    len: f64,
    backward: bool,
    mut f: impl FnMut(f64, Point),
) {
    if len <= 0.0 {
        return;
    }
    let tol = total * 1e-12;
    let inside = |d: f64| d > tol && d < len - tol;
    // The breaks ascend by arc length: only those about the arc are visited (the test on
    // each is the exact one), in ascending order, or cyclically from `start` on a closed
    // contour read forward.
    let margin = 4.0 * tol;
    if closed && !backward {
        let n = br.len();
        let first = br.partition_point(|b| b.arc < start - margin);
        for step in 0..n {
            let (idx, wrapped) = if first + step < n {
                (first + step, false)
            } else {
                (first + step - n, true)
            };
            let b = &br[idx];
            let offset = if wrapped {
                b.arc + total - start
            } else {
                b.arc - start
            };
            if offset > len + margin {
                break;
            }
            let d = (b.arc - start).rem_euclid(total);
            if inside(d) {
                f(d / len, b.point);
            }
        }
        return;
    }
    let (lo, hi) = if backward {
        (start - len - margin, start + margin)
    } else {
        (start - margin, start + len + margin)
    };
    let from = br.partition_point(|b| b.arc < lo);
    let to = br.partition_point(|b| b.arc <= hi);
    for b in &br[from..to.max(from)] {
        let d = if backward {
            start - b.arc
        } else {
            b.arc - start
        };
        if inside(d) {
            f(d / len, b.point);
        }
    }
}

//! Building a contour: from points, paths or segments, checked (finite, enough distinct
//! points, not too many segments) and oriented.

use kurbo::{BezPath, Line, ParamCurve, ParamCurveArea, PathEl, PathSeg, Point};

use std::sync::Arc;

use crate::error::ContourError;

use super::segment::{dist, map_seg, scaled, seg_is_point, seg_len, seg_points, set_end};
use super::{Contour, MAX_SEGMENTS};

impl Contour {
    /// A closed polygon through `points` (the closing edge is implied; a repeated first point at
    /// the end is dropped).
    pub fn polygon(points: &[Point]) -> Result<Contour, ContourError> {
        Contour::from_points(points, true)
    }

    /// An open polyline through `points`.
    pub fn polyline(points: &[Point]) -> Result<Contour, ContourError> {
        Contour::from_points(points, false)
    }

    /// A polygon (`closed`) or polyline through `points`.
    pub fn from_points(points: &[Point], closed: bool) -> Result<Contour, ContourError> {
        if points.is_empty() {
            return Err(ContourError::Empty);
        }
        for (index, p) in points.iter().enumerate() {
            check_point(index, *p)?;
        }
        // The closing edge too, without growing the vector.
        let mut segs: Vec<PathSeg> = Vec::with_capacity(points.len());
        segs.extend(
            points
                .windows(2)
                .map(|w| PathSeg::Line(Line::new(w[0], w[1]))),
        );
        if closed && points.len() > 1 {
            segs.push(PathSeg::Line(Line::new(
                points[points.len() - 1],
                points[0],
            )));
        }
        Contour::from_segments(segs, closed, distinct_count(points.iter().copied()))
    }

    /// A contour from a kurbo path of exactly one subpath. It is closed when the path has a
    /// `ClosePath` element or ends where it starts, to 1e-9 of its size (kurbo's
    /// `Ellipse::to_path` does not close its path), open otherwise. Use
    /// [`Contour::from_bezpath_as`] to say which.
    pub fn from_bezpath(path: &BezPath) -> Result<Contour, ContourError> {
        let has_close = path
            .elements()
            .iter()
            .any(|e| matches!(e, PathEl::ClosePath));
        let mut segs = path.segments();
        let first = segs.next();
        let extent = kurbo::Shape::bounding_box(path);
        let tol = 1e-9 * (extent.width() + extent.height());
        let returns = match (first, segs.last()) {
            (Some(a), Some(b)) => dist(a.start(), b.end()) <= tol,
            _ => false,
        };
        Contour::from_bezpath_as(path, has_close || returns)
    }

    /// A contour from a kurbo path of exactly one subpath, closed or open as told (an open
    /// path told to be closed gets its closing line).
    pub fn from_bezpath_as(path: &BezPath, closed: bool) -> Result<Contour, ContourError> {
        let els = path.elements();
        if els.is_empty() {
            return Err(ContourError::Empty);
        }
        let mut subpaths = 0usize;
        let mut drawn_since_move = false;
        let mut have_current = false;
        for (index, el) in els.iter().enumerate() {
            for p in el_points(el) {
                check_point(index, p).map_err(|e| match e {
                    ContourError::NonFinite {
                        index,
                        coordinate,
                        value,
                    } => ContourError::NonFiniteElement {
                        element: index,
                        coordinate,
                        value,
                    },
                    e => e,
                })?;
            }
            match el {
                PathEl::MoveTo(_) => {
                    have_current = true;
                    drawn_since_move = false;
                }
                PathEl::ClosePath => {}
                _ => {
                    if !have_current {
                        return Err(ContourError::NoMoveTo { element: index });
                    }
                    if !drawn_since_move {
                        subpaths += 1;
                        drawn_since_move = true;
                    }
                }
            }
        }
        if subpaths > 1 {
            return Err(ContourError::MultipleSubpaths { count: subpaths });
        }
        let mut segs: Vec<PathSeg> = path.segments().collect();
        if segs.is_empty() {
            // A lone move-to: one point.
            return Err(ContourError::TooFewPoints {
                found: 1,
                needed: if closed { 3 } else { 2 },
                closed,
            });
        }
        let first = segs[0].start();
        let last = segs[segs.len() - 1].end();
        if closed && last != first {
            segs.push(PathSeg::Line(Line::new(last, first)));
        }
        if !closed {
            // A path with a ClosePath read as open: drop the implied closing line only if
            // kurbo added one at the very end.
            if let Some(PathEl::ClosePath) = els.last() {
                if segs.len() > 1 {
                    if let PathSeg::Line(l) = segs[segs.len() - 1] {
                        if l.p1 == first {
                            segs.pop();
                        }
                    }
                }
            }
        }
        let distinct = distinct_count(segs.iter().flat_map(|s| seg_points(s).into_iter()));
        Contour::from_segments(segs, closed, distinct)
    }

    pub(super) fn from_segments(
        segs: Vec<PathSeg>,
        closed: bool,
        distinct: usize,
    ) -> Result<Contour, ContourError> {
        let needed = if closed { 3 } else { 2 };
        let drawn = segs.iter().filter(|s| !seg_is_point(s)).count();
        if drawn > MAX_SEGMENTS {
            return Err(ContourError::TooManySegments {
                found: drawn,
                max: MAX_SEGMENTS,
            });
        }
        if distinct < needed {
            return Err(ContourError::TooFewPoints {
                found: distinct,
                needed,
                closed,
            });
        }
        // Drop segments whose points all coincide, then any whose length vanishes next to
        // the perimeter.
        let segs: Vec<PathSeg> = segs.into_iter().filter(|s| !seg_is_point(s)).collect();
        let lens: Vec<f64> = segs.iter().map(seg_len).collect();
        let total: f64 = lens.iter().sum();
        if !total.is_finite() {
            return Err(ContourError::Overflow);
        }
        if total <= 0.0 || segs.is_empty() {
            return Err(ContourError::ZeroLength);
        }
        if total < f64::MIN_POSITIVE {
            // Subnormal: a few significant digits at most, and `1 / perimeter` overflows.
            return Err(ContourError::Underflow { perimeter: total });
        }
        let keep_tol = total * 1e-13;
        // The kept segments, compacted in place (the first `w` of `kept`).
        let mut kept = segs;
        // Each kept segment's length, while it is still the one measured above.
        let mut kept_len: Vec<Option<f64>> = Vec::with_capacity(kept.len());
        let mut w = 0usize;
        for (r, l) in lens.into_iter().enumerate() {
            let s = kept[r];
            if l > keep_tol {
                kept[w] = s;
                w += 1;
                kept_len.push(Some(l));
            } else if w > 0 {
                // Keep the chain connected: the previous segment ends where this one ended.
                set_end(&mut kept[w - 1], s.end());
                if let Some(l) = kept_len.last_mut() {
                    *l = None;
                }
            }
        }
        kept.truncate(w);
        if kept.is_empty() {
            return Err(ContourError::ZeroLength);
        }
        if closed {
            // The chain must return to its start exactly.
            let start = kept[0].start();
            let n = kept.len();
            set_end(&mut kept[n - 1], start);
            kept_len[n - 1] = None;
        }
        // The orientation comes from the area of the contour moved to its start point and
        // divided by the perimeter (at most 1/(4π)), so that neither 1e300 nor 1e-300
        // coordinates over- or underflow the squared terms of the shoelace formula.
        let normal_area: f64 = if closed {
            let origin = kept[0].start();
            kept.iter()
                .map(|s| map_seg(s, |p| scaled(p, origin, total)).signed_area())
                .sum()
        } else {
            0.0
        };
        if !normal_area.is_finite() {
            return Err(ContourError::Overflow);
        }
        let signed_area = normal_area * total * total;
        let reversed = closed && normal_area < 0.0;
        let mut segs = kept;
        if reversed {
            segs.reverse();
            kept_len.reverse();
            for (s, l) in segs.iter_mut().zip(&mut kept_len) {
                *s = s.reverse();
                // A line's length is the same either way round (its coordinate differences
                // only change sign); a curve's is measured again.
                if !matches!(s, PathSeg::Line(_)) {
                    *l = None;
                }
            }
        }
        let mut seg_start = Vec::with_capacity(segs.len() + 1);
        let mut acc = 0.0;
        for (s, l) in segs.iter().zip(&kept_len) {
            seg_start.push(acc);
            acc += l.unwrap_or_else(|| seg_len(s));
        }
        seg_start.push(acc);
        if !acc.is_finite() || acc <= 0.0 {
            return Err(ContourError::Overflow);
        }
        let polygon = segs.iter().all(|s| matches!(s, PathSeg::Line(_)));
        Ok(Contour {
            segs: Arc::new(segs),
            seg_start: Arc::new(seg_start),
            closed,
            reversed,
            polygon,
            signed_area,
            normal_area,
        })
    }
}

pub(super) fn check_point(index: usize, p: Point) -> Result<(), ContourError> {
    if !p.x.is_finite() {
        return Err(ContourError::NonFinite {
            index,
            coordinate: "x",
            value: p.x,
        });
    }
    if !p.y.is_finite() {
        return Err(ContourError::NonFinite {
            index,
            coordinate: "y",
            value: p.y,
        });
    }
    Ok(())
}

/// The points of a path element (none for `ClosePath`).
pub(crate) fn el_points(el: &PathEl) -> Vec<Point> {
    match *el {
        PathEl::MoveTo(p) | PathEl::LineTo(p) => vec![p],
        PathEl::QuadTo(a, b) => vec![a, b],
        PathEl::CurveTo(a, b, c) => vec![a, b, c],
        PathEl::ClosePath => vec![],
    }
}

/// The number of distinct points, counted up to [`DISTINCT_ENOUGH`] (every contour needs at
/// most that many; past it the count stops): one pass, at most that many comparisons a point.
pub(super) fn distinct_count(points: impl Iterator<Item = Point>) -> usize {
    let mut seen: [Point; DISTINCT_ENOUGH] = [Point::ZERO; DISTINCT_ENOUGH];
    let mut count = 0;
    for p in points {
        // `==` as the sort and dedup this replaces compared (bitwise but for ±0).
        if !seen[..count].contains(&p) {
            seen[count] = p;
            count += 1;
            if count == DISTINCT_ENOUGH {
                break;
            }
        }
    }
    count
}

/// The most distinct points any contour needs (a closed one: 3).
const DISTINCT_ENOUGH: usize = 3;

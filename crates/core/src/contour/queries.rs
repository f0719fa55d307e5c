//! The queries of a contour: its kind, perimeter, area and segments, arc-length fractions
//! both ways, and the point at an arc length.

use kurbo::{BezPath, ParamCurve, ParamCurveArclen, PathEl, PathSeg, Point};

use super::segment::unit_seg;
use super::{Contour, ARCLEN_ACCURACY};

impl Contour {
    /// Whether the contour is closed.
    #[must_use]
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// Whether every segment is a straight line (a polygon or polyline).
    #[must_use]
    pub fn is_polygon(&self) -> bool {
        self.polygon
    }

    /// Whether the processing order is the reverse of the input's direction (a clockwise
    /// closed input).
    #[must_use]
    pub fn is_reversed(&self) -> bool {
        self.reversed
    }

    /// Total arc length, in input units.
    #[must_use]
    pub fn perimeter(&self) -> f64 {
        self.seg_start[self.segs.len()]
    }

    /// Signed shoelace area in input coordinates (0 for open contours). Computed as the area
    /// of the perimeter-normalised contour times the perimeter squared, so it saturates to
    /// `±inf` or `0` for extreme coordinates (beyond about 1e154 or below 1e-154); the
    /// orientation ([`Contour::is_reversed`]) is decided on the normalised area and stays right.
    #[must_use]
    pub fn signed_area(&self) -> f64 {
        self.signed_area
    }

    /// The size of the contour: the square root of its enclosed area (closed contours, as
    /// `sqrt(|signed_area|)` but without overflow or underflow for extreme coordinates) or its
    /// length (open contours).
    ///
    /// ```
    /// let c = shapemorph_core::Contour::polygon(&[(0.0, 0.0), (1e300, 0.0), (1e300, 1e300), (0.0, 1e300)].map(shapemorph_core::kurbo::Point::from))?;
    /// assert!((c.size() / 1e300 - 1.0).abs() < 1e-12);
    /// # Ok::<(), shapemorph_core::ContourError>(())
    /// ```
    #[must_use]
    pub fn size(&self) -> f64 {
        if self.closed {
            self.normal_area.abs().sqrt() * self.perimeter()
        } else {
            self.perimeter()
        }
    }

    /// Segments in processing order (counter-clockwise for closed contours).
    #[must_use]
    pub fn segments(&self) -> &[PathSeg] {
        &self.segs
    }

    /// Arc length at the start of processing segment `i` (`i == len` gives the perimeter).
    #[must_use]
    pub fn segment_start(&self, i: usize) -> f64 {
        self.seg_start[i]
    }

    /// The contour as a kurbo path in the input's direction.
    #[must_use]
    pub fn to_bezpath(&self) -> BezPath {
        let mut els = Vec::with_capacity(self.segs.len() + 2);
        // A validated contour has a segment; its input-order start is the path's start.
        if let Some(first) = self.input_segments().next() {
            els.push(PathEl::MoveTo(first.start()));
        }
        els.extend(self.input_segments().map(|s| match s {
            PathSeg::Line(l) => PathEl::LineTo(l.p1),
            PathSeg::Quad(q) => PathEl::QuadTo(q.p1, q.p2),
            PathSeg::Cubic(c) => PathEl::CurveTo(c.p1, c.p2, c.p3),
        }));
        if self.closed {
            els.push(PathEl::ClosePath);
        }
        BezPath::from_vec(els)
    }

    /// The segments in the input's direction (the processing order walked backwards, each
    /// segment reversed, for a reversed contour).
    pub(crate) fn input_segments(&self) -> impl Iterator<Item = PathSeg> + '_ {
        let reversed = self.reversed;
        let n = self.segs.len();
        (0..n).map(move |i| {
            if reversed {
                self.segs[n - 1 - i].reverse()
            } else {
                self.segs[i]
            }
        })
    }

    /// Converts a processing-order arc-length fraction to the input's own fraction.
    #[must_use]
    pub fn input_fraction(&self, u: f64) -> f64 {
        input_fraction(u, self.reversed)
    }

    /// Converts an input arc-length fraction to the processing-order fraction.
    #[must_use]
    pub fn processing_fraction(&self, s: f64) -> f64 {
        // The map is its own inverse.
        self.input_fraction(s)
    }

    /// Segment index and curve parameter at processing-order arc length `arc` (input units).
    #[must_use]
    pub fn locate(&self, arc: f64) -> (usize, f64) {
        let n = self.segs.len();
        let total = self.perimeter();
        let arc = arc.clamp(0.0, total);
        // Last segment whose start is <= arc.
        let i = match self.seg_start[..n].binary_search_by(|s| s.total_cmp(&arc)) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        };
        (i.min(n - 1), self.locate_in(i.min(n - 1), arc))
    }

    /// The parameter `t` of arc length `arc` (within `[0, perimeter]`) on segment `i`, the
    /// last whose start is at or before it ([`Contour::locate`] without the search).
    #[inline]
    pub(crate) fn locate_in(&self, i: usize, arc: f64) -> f64 {
        let local = arc - self.seg_start[i];
        let len = self.seg_start[i + 1] - self.seg_start[i];
        match self.segs[i] {
            PathSeg::Line(_) => (local / len).clamp(0.0, 1.0),
            seg => {
                if local <= 0.0 {
                    0.0
                } else if local >= len {
                    1.0
                } else {
                    // On the unit-size copy: kurbo squares coordinates (module `unit_seg`).
                    let (unit, k) = unit_seg(&seg);
                    if k > 0.0 {
                        unit.inv_arclen(local / k, len / k * ARCLEN_ACCURACY)
                    } else {
                        0.0
                    }
                }
            }
        }
    }

    /// The point at processing-order arc-length fraction `u` (wrapped for closed contours).
    #[must_use]
    pub fn point_at(&self, u: f64) -> Point {
        let u = if self.closed {
            u.rem_euclid(1.0)
        } else {
            u.clamp(0.0, 1.0)
        };
        let (i, t) = self.locate(u * self.perimeter());
        self.segs[i].eval(t)
    }
}

/// A processing-order arc-length fraction `u` in the input's own terms: `1 - u` (wrapped to
/// `[0, 1)`) when processing walks the input backwards, `u` otherwise. Its own inverse.
pub(crate) fn input_fraction(u: f64, reversed: bool) -> f64 {
    if reversed {
        let s = 1.0 - u;
        if s >= 1.0 {
            s - 1.0
        } else {
            s
        }
    } else {
        u
    }
}

//! The validated contour: one closed or open planar curve, checked and oriented.

use kurbo::{
    BezPath, CubicBez, Line, ParamCurve, ParamCurveArclen, ParamCurveArea, ParamCurveDeriv, PathEl,
    PathSeg, Point, QuadBez,
};

use std::sync::Arc;

use crate::error::ContourError;

/// One closed or open planar curve of lines, quadratics and cubics, validated.
///
/// A contour keeps the caller's coordinates and direction. Internally every stage works on the
/// *processing order*: closed contours are processed counter-clockwise (positive shoelace area
/// in the input's own coordinates), so a clockwise input is walked backwards. Positions are
/// reported back as arc-length fractions `s` in `[0, 1)` (open: `[0, 1]`) measured from the
/// input's own start point in the input's own direction.
///
/// Cloning is cheap: the segments are shared (an [`Arc`]), not copied, so analyses, shapes
/// and morphs that keep their contour do not each hold a copy of a big one.
#[derive(Clone, Debug, PartialEq)]
pub struct Contour {
    /// Segments in processing order, zero-length ones dropped. Shared by the contour's
    /// clones; a `Vec` rather than a slice so that building a contour moves the vector it
    /// built in instead of copying it (for a big input, megabytes of fresh pages).
    segs: Arc<Vec<PathSeg>>,
    /// Arc length at the start of each processing segment; one more entry: the perimeter.
    seg_start: Arc<Vec<f64>>,
    closed: bool,
    reversed: bool,
    polygon: bool,
    signed_area: f64,
    /// The shoelace area of the contour scaled to perimeter 1.
    normal_area: f64,
}

/// The most segments (polygon edges, curve pieces) a contour may have; longer inputs are
/// rejected with [`ContourError::TooManySegments`] rather than processed.
///
/// Every polygon vertex becomes a sample (paper §2: vertices are inserted exactly); the
/// default stages' work grows linearly with the sample count (smoothing and the corner search
/// run on a grid of fixed resolution), so the bound is memory: a morph of a 1,048,576-vertex
/// polygon with a square takes a few seconds and a few hundred MB in a release build.
pub const MAX_SEGMENTS: usize = 1 << 20;

/// Relative accuracy of arc-length computations on curves, as a fraction of a segment's length.
pub const ARCLEN_ACCURACY: f64 = 1e-10;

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

    fn from_segments(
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

fn check_point(index: usize, p: Point) -> Result<(), ContourError> {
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

fn seg_points(s: &PathSeg) -> Vec<Point> {
    match *s {
        PathSeg::Line(l) => vec![l.p0, l.p1],
        PathSeg::Quad(q) => vec![q.p0, q.p1, q.p2],
        PathSeg::Cubic(c) => vec![c.p0, c.p1, c.p2, c.p3],
    }
}

fn set_end(s: &mut PathSeg, p: Point) {
    match s {
        PathSeg::Line(l) => l.p1 = p,
        PathSeg::Quad(q) => q.p2 = p,
        PathSeg::Cubic(c) => c.p3 = p,
    }
}

/// Arc length of a segment, with relative accuracy [`ARCLEN_ACCURACY`].
pub(crate) fn seg_len(s: &PathSeg) -> f64 {
    if let PathSeg::Line(l) = s {
        // What `seg_arclen` gives a line, without the scale.
        return dist(l.p0, l.p1);
    }
    let scale = chord_scale(&seg_points(s));
    seg_arclen(s, scale * ARCLEN_ACCURACY)
}

/// Arc length of a segment to `accuracy` (input units). Lines use `f64::hypot`; curves are
/// measured on their unit-size copy ([`unit_seg`]) and scaled back, so coordinates of 1e300
/// or 1e-300 neither overflow nor underflow (kurbo's lengths square the coordinates).
pub(crate) fn seg_arclen(s: &PathSeg, accuracy: f64) -> f64 {
    match s {
        PathSeg::Line(l) => dist(l.p0, l.p1),
        _ => {
            let (unit, k) = unit_seg(s);
            if k > 0.0 {
                k * unit.arclen(accuracy / k)
            } else {
                0.0
            }
        }
    }
}

/// The segment moved to start at the origin and divided by its extent `k` (the largest
/// coordinate difference from its start), and `k`. Arc-length parameters, inflections and
/// cusps are the same on the copy (a similarity), and its coordinates are at most 1 in size.
/// `k` is 0 for a segment whose points all coincide (the copy is then the segment itself).
pub(crate) fn unit_seg(s: &PathSeg) -> (PathSeg, f64) {
    let pts = seg_points(s);
    let o = pts[0];
    let k = pts
        .iter()
        .map(|p| (p.x - o.x).abs().max((p.y - o.y).abs()))
        .fold(0.0, f64::max);
    if !(k > 0.0 && k.is_finite()) {
        return (*s, k);
    }
    (map_seg(s, |p| scaled(p, o, k)), k)
}

fn map_seg(s: &PathSeg, f: impl Fn(Point) -> Point) -> PathSeg {
    match *s {
        PathSeg::Line(l) => PathSeg::Line(Line::new(f(l.p0), f(l.p1))),
        PathSeg::Quad(q) => PathSeg::Quad(QuadBez::new(f(q.p0), f(q.p1), f(q.p2))),
        PathSeg::Cubic(c) => PathSeg::Cubic(CubicBez::new(f(c.p0), f(c.p1), f(c.p2), f(c.p3))),
    }
}

/// `(p - o) / k` by components (kurbo divides by multiplying with `1 / k`, which overflows
/// for a subnormal `k`).
fn scaled(p: Point, o: Point, k: f64) -> Point {
    Point::new((p.x - o.x) / k, (p.y - o.y) / k)
}

/// Distance without overflow or underflow of the squares (kurbo's `distance` squares).
/// Whether every point of `s` (ends and control points) is its start.
fn seg_is_point(s: &PathSeg) -> bool {
    match *s {
        PathSeg::Line(l) => l.p1 == l.p0,
        PathSeg::Quad(q) => q.p1 == q.p0 && q.p2 == q.p0,
        PathSeg::Cubic(c) => c.p1 == c.p0 && c.p2 == c.p0 && c.p3 == c.p0,
    }
}

fn dist(a: Point, b: Point) -> f64 {
    (a.x - b.x).hypot(a.y - b.y)
}

fn chord_scale(p: &[Point]) -> f64 {
    p.windows(2).map(|w| dist(w[0], w[1])).sum::<f64>()
}

/// The number of distinct points, counted up to [`DISTINCT_ENOUGH`] (every contour needs at
/// most that many; past it the count stops): one pass, at most that many comparisons a point.
fn distinct_count(points: impl Iterator<Item = Point>) -> usize {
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

/// Parameters of a cubic's inflections and cusps in (0, 1), sorted.
pub(crate) fn cubic_special_params(c: &CubicBez) -> Vec<f64> {
    // On the unit-size copy: the tests below square and cube coordinates.
    let c = &match unit_seg(&PathSeg::Cubic(*c)) {
        (PathSeg::Cubic(u), k) if k > 0.0 => u,
        _ => *c,
    };
    let mut ts: Vec<f64> = c.inflections().into_iter().collect();
    // A cusp: the derivative vanishes. Solve x'(t) = 0 and keep roots where y'(t) also vanishes.
    let d = c.deriv();
    let scale = chord_scale(&[c.p0, c.p1, c.p2, c.p3]).max(f64::MIN_POSITIVE);
    for t in quad_roots_x(&d) {
        if t > 0.0 && t < 1.0 && d.eval(t).to_vec2().hypot() <= 1e-9 * scale {
            ts.push(t);
        }
    }
    ts.retain(|t| *t > 1e-9 && *t < 1.0 - 1e-9);
    ts.sort_by(f64::total_cmp);
    ts.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    ts
}

/// Parameters of a quadratic's cusp (its derivative vanishes) in (0, 1).
pub(crate) fn quad_special_params(q: &QuadBez) -> Vec<f64> {
    let q = &match unit_seg(&PathSeg::Quad(*q)) {
        (PathSeg::Quad(u), k) if k > 0.0 => u,
        _ => *q,
    };
    let d = q.deriv();
    let scale = chord_scale(&[q.p0, q.p1, q.p2]).max(f64::MIN_POSITIVE);
    // d(t) = a + t (b - a); minimise |d(t)|.
    let a = d.p0.to_vec2();
    let b = d.p1.to_vec2();
    let ab = b - a;
    let den = ab.hypot2();
    if den == 0.0 {
        return vec![];
    }
    let t = -a.dot(ab) / den;
    if t > 1e-9 && t < 1.0 - 1e-9 && d.eval(t).to_vec2().hypot() <= 1e-9 * scale {
        vec![t]
    } else {
        vec![]
    }
}

fn quad_roots_x(d: &QuadBez) -> Vec<f64> {
    // Bernstein to power basis of x(t).
    let (p0, p1, p2) = (d.p0.x, d.p1.x, d.p2.x);
    let a = p0 - 2.0 * p1 + p2;
    let b = 2.0 * (p1 - p0);
    let c = p0;
    kurbo::common::solve_quadratic(c, b, a)
        .into_iter()
        .collect()
}

/// An error unless both contours are closed or both open.
pub(crate) fn same_kind(source_closed: bool, target_closed: bool) -> Result<(), crate::Error> {
    if source_closed != target_closed {
        return Err(crate::Error::Incompatible(crate::Incompatibility::Kinds {
            source_closed,
            target_closed,
        }));
    }
    Ok(())
}

/// [`Contour::from_bezpath`]: a path of exactly one subpath.
///
/// ```
/// use shapemorph_core::{Contour, ContourError, kurbo::{BezPath, Circle, Shape as _}};
/// let c = Contour::try_from(&Circle::new((0.0, 0.0), 5.0).to_path(1e-6))?;
/// assert!(c.is_closed());
/// assert_eq!(Contour::try_from(&BezPath::new()), Err(ContourError::Empty));
/// # Ok::<(), ContourError>(())
/// ```
impl TryFrom<&BezPath> for Contour {
    type Error = ContourError;

    fn try_from(path: &BezPath) -> Result<Contour, ContourError> {
        Contour::from_bezpath(path)
    }
}

/// [`Contour::polygon`]: a closed contour through the points.
///
/// ```
/// use shapemorph_core::{Contour, kurbo::Point};
/// let pts = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(0.0, 1.0)];
/// let c = Contour::try_from(&pts[..])?;
/// assert!(c.is_closed() && c.is_polygon());
/// # Ok::<(), shapemorph_core::ContourError>(())
/// ```
impl TryFrom<&[Point]> for Contour {
    type Error = ContourError;

    fn try_from(points: &[Point]) -> Result<Contour, ContourError> {
        Contour::polygon(points)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sq() -> Vec<Point> {
        vec![
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(0.0, 1.0),
        ]
    }

    #[test]
    fn square_perimeter_and_orientation() {
        let c = Contour::polygon(&sq()).unwrap();
        assert_eq!(c.perimeter(), 4.0);
        assert!(!c.is_reversed());
        assert_eq!(c.signed_area(), 1.0);
        let mut cw = sq();
        cw.reverse();
        let c = Contour::polygon(&cw).unwrap();
        assert!(c.is_reversed());
        assert_eq!(c.signed_area(), -1.0);
        // The processing start is the input's start point.
        assert_eq!(c.segments()[0].start(), cw[0]);
        // Input fraction 0.25 along the clockwise input is processing fraction 0.75.
        assert!((c.processing_fraction(0.25) - 0.75).abs() < 1e-15);
        assert_eq!(c.point_at(c.processing_fraction(0.25)), cw[1]);
    }

    #[test]
    fn repeated_closing_point_is_dropped() {
        let mut p = sq();
        p.push(p[0]);
        let c = Contour::polygon(&p).unwrap();
        assert_eq!(c.segments().len(), 4);
    }

    #[test]
    fn rejections() {
        let nan = [
            Point::new(0.0, 0.0),
            Point::new(f64::NAN, 1.0),
            Point::new(1.0, 1.0),
        ];
        assert!(matches!(
            Contour::polygon(&nan),
            Err(ContourError::NonFinite { index: 1, coordinate: "x", value }) if value.is_nan()
        ));
        let inf = [Point::new(0.0, 0.0), Point::new(0.0, f64::INFINITY)];
        assert!(matches!(
            Contour::polyline(&inf),
            Err(ContourError::NonFinite {
                index: 1,
                coordinate: "y",
                ..
            })
        ));
        assert_eq!(Contour::polygon(&[]), Err(ContourError::Empty));
        assert_eq!(
            Contour::polygon(&[Point::new(1.0, 2.0)]),
            Err(ContourError::TooFewPoints {
                found: 1,
                needed: 3,
                closed: true
            })
        );
        assert_eq!(
            Contour::polyline(&[Point::new(1.0, 2.0), Point::new(1.0, 2.0)]),
            Err(ContourError::TooFewPoints {
                found: 1,
                needed: 2,
                closed: false
            })
        );
        assert_eq!(
            Contour::polygon(&[Point::new(0.0, 0.0), Point::new(1.0, 0.0)]),
            Err(ContourError::TooFewPoints {
                found: 2,
                needed: 3,
                closed: true
            })
        );
        let mut two = BezPath::new();
        two.move_to((0.0, 0.0));
        two.line_to((1.0, 0.0));
        two.move_to((5.0, 0.0));
        two.line_to((6.0, 0.0));
        assert_eq!(
            Contour::from_bezpath(&two),
            Err(ContourError::MultipleSubpaths { count: 2 })
        );
        let mut zero = BezPath::new();
        zero.move_to((3.0, 3.0));
        zero.curve_to((3.0, 3.0), (3.0, 3.0), (3.0, 3.0));
        assert!(matches!(
            Contour::from_bezpath(&zero),
            Err(ContourError::TooFewPoints { .. })
        ));
        assert_eq!(
            Contour::from_bezpath(&BezPath::new()),
            Err(ContourError::Empty)
        );
        let huge = [
            Point::new(-1e308, 0.0),
            Point::new(1e308, 0.0),
            Point::new(1e308, 1e308),
        ];
        assert_eq!(Contour::polygon(&huge), Err(ContourError::Overflow));
    }

    #[test]
    fn bezpath_closed_and_open() {
        let circle = kurbo::Circle::new((0.0, 0.0), 10.0);
        let path = kurbo::Shape::to_path(&circle, 1e-9);
        let c = Contour::from_bezpath(&path).unwrap();
        assert!(c.is_closed());
        assert!(!c.is_polygon());
        assert!((c.perimeter() - 20.0 * std::f64::consts::PI).abs() < 1e-2);
        let ellipse =
            kurbo::Shape::to_path(&kurbo::Ellipse::new((0.0, 0.0), (20.0, 10.0), 0.3), 1e-6);
        assert!(Contour::from_bezpath(&ellipse).unwrap().is_closed());
        assert!(!Contour::from_bezpath_as(&ellipse, false)
            .unwrap()
            .is_closed());
        let mut open = BezPath::new();
        open.move_to((0.0, 0.0));
        open.quad_to((1.0, 1.0), (2.0, 0.0));
        let c = Contour::from_bezpath(&open).unwrap();
        assert!(!c.is_closed());
        assert!(!c.is_reversed());
    }

    #[test]
    fn cubic_inflection_found() {
        let c = CubicBez::new((0.0, 0.0), (1.0, 1.0), (2.0, -1.0), (3.0, 0.0));
        let ts = cubic_special_params(&c);
        assert_eq!(ts.len(), 1);
        assert!((ts[0] - 0.5).abs() < 1e-9);
        // A cusp: control points crossed so the curve stops and turns back.
        let cusp = CubicBez::new((0.0, 0.0), (2.0, 1.0), (0.0, 1.0), (2.0, 0.0));
        let ts = cubic_special_params(&cusp);
        assert!(ts.iter().any(|t| (t - 0.5).abs() < 1e-6), "{ts:?}");
    }
}

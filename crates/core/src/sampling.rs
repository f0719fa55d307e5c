//! Dense semi-uniform sampling by arc length (paper §2).

use std::sync::{Arc, OnceLock};

use kurbo::{ParamCurve, PathSeg, Point, Rect};
use serde::{Deserialize, Serialize};

use crate::contour::{
    cubic_special_params, quad_special_params, seg_arclen, seg_len, unit_seg, Contour,
    ARCLEN_ACCURACY,
};
use crate::error::SpecError;
use crate::moments::{Moments, PolylineMoments};
use crate::smoothing::grid::{GridCache, SmoothedGrid};

/// Sampling parameters (the `[sampling]` section of a spec).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SamplingParams {
    /// Number of uniform samples along the contour (default 512). Inserted points (polygon
    /// vertices, curve joins, cusps, inflections) come on top, so a contour may have more.
    pub samples: usize,
}

impl Default for SamplingParams {
    fn default() -> Self {
        SamplingParams { samples: 512 }
    }
}

/// Largest accepted `samples` (as many as [`crate::MAX_SEGMENTS`]): the analysis is linear
/// in the sample count, so the bound is memory.
pub const MAX_SAMPLES: usize = 1 << 20;

impl SamplingParams {
    /// Checks the parameters; the error names the field.
    pub fn validate(&self) -> Result<(), SpecError> {
        if self.samples < 8 || self.samples > MAX_SAMPLES {
            return Err(SpecError::new(
                "samples",
                format!(
                    "must be an integer in [8, {MAX_SAMPLES}], got {}",
                    self.samples
                ),
            ));
        }
        Ok(())
    }
}

/// Why a sample is where it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SampleKind {
    /// A uniform arc-length sample.
    Uniform,
    /// A polygon vertex, a curve join, or an end of an open contour: inserted exactly.
    Vertex,
    /// A cusp inside a curve segment: inserted exactly.
    Cusp,
    /// An inflection inside a cubic segment: inserted exactly.
    Inflection,
}

impl SampleKind {
    /// Whether the sample was inserted exactly rather than placed uniformly.
    #[must_use]
    pub fn is_inserted(self) -> bool {
        self != SampleKind::Uniform
    }
}

/// One sample of a contour.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Position in the contour's normalised frame (see [`NormalFrame`]).
    pub pos: Point,
    /// Arc-length fraction along the polyline through the samples, in processing order
    /// (the coordinate every window uses).
    pub s: f64,
    /// Arc-length fraction along the contour itself, in processing order.
    pub u: f64,
    /// Why the sample is there.
    pub kind: SampleKind,
}

/// Translation and uniform scale from input coordinates to the normalised frame, where the
/// contour's perimeter is 1 and its bounding box is centred on the origin.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct NormalFrame {
    /// Input point that maps to the origin.
    pub center: Point,
    /// Input length that maps to 1 (the perimeter).
    pub scale: f64,
}

impl NormalFrame {
    /// Input coordinates to the normalised frame.
    #[must_use]
    pub fn to_normal(&self, p: Point) -> Point {
        Point::new(
            (p.x - self.center.x) / self.scale,
            (p.y - self.center.y) / self.scale,
        )
    }

    /// Normalised frame back to input coordinates.
    #[must_use]
    pub fn to_input(&self, p: Point) -> Point {
        Point::new(
            self.center.x + p.x * self.scale,
            self.center.y + p.y * self.scale,
        )
    }
}

/// A contour sampled densely and semi-uniformly, with the prefix moments of the polyline
/// through its samples.
#[derive(Clone, Debug)]
pub struct SampledContour {
    // Shared (cloning a sampled contour, as analyses and morphs do, copies no samples).
    samples: Arc<[Sample]>,
    points: Arc<[Point]>,
    closed: bool,
    reversed: bool,
    frame: NormalFrame,
    /// Length of the polyline through the samples (normalised frame).
    polyline_len: f64,
    /// Prefix moments of that polyline, built on first use (the default pipeline's stages
    /// measure a smoothed copy instead). Equality ignores it: it follows from the points.
    moments: OnceLock<PolylineMoments>,
    /// The samples where the polyline may bend, ascending, where that is not all of them:
    /// the uniform samples inside a straight segment are left out (the polyline runs
    /// straight through them).
    bends: Option<Arc<[usize]>>,
    grids: GridCache,
}

impl PartialEq for SampledContour {
    fn eq(&self, o: &Self) -> bool {
        self.samples == o.samples
            && self.points == o.points
            && self.closed == o.closed
            && self.reversed == o.reversed
            && self.frame == o.frame
            && self.polyline_len.to_bits() == o.polyline_len.to_bits()
    }
}

impl SampledContour {
    /// Samples `contour` (paper §2): `params.samples` uniform samples by arc
    /// length, every segment join, cusp and inflection inserted exactly, and uniform samples
    /// closer than half a spacing to an inserted one dropped.
    pub fn new(contour: &Contour, params: &SamplingParams) -> Result<SampledContour, SpecError> {
        params.validate().map_err(|e| e.in_section("sampling"))?;
        let segs = contour.segments();
        let total = contour.perimeter();
        let closed = contour.is_closed();
        // (arc, segment, t, kind) of every sample.
        // Room for every join (a polygon inserts nothing else).
        let mut inserted: Vec<(f64, usize, f64, SampleKind)> = Vec::with_capacity(segs.len() + 1);
        for (i, seg) in segs.iter().enumerate() {
            let a0 = contour.segment_start(i);
            inserted.push((a0, i, 0.0, SampleKind::Vertex));
            let specials: Vec<(f64, SampleKind)> = match seg {
                PathSeg::Line(_) => vec![],
                PathSeg::Quad(q) => quad_special_params(q)
                    .into_iter()
                    .map(|t| (t, SampleKind::Cusp))
                    .collect(),
                PathSeg::Cubic(c) => {
                    let infl: Vec<f64> = match unit_seg(seg) {
                        (PathSeg::Cubic(u), k) if k > 0.0 => u.inflections().into_iter().collect(),
                        _ => c.inflections().into_iter().collect(),
                    };
                    cubic_special_params(c)
                        .into_iter()
                        .map(|t| {
                            let kind = if infl.iter().any(|x| (x - t).abs() < 1e-9) {
                                SampleKind::Inflection
                            } else {
                                SampleKind::Cusp
                            };
                            (t, kind)
                        })
                        .collect()
                }
            };
            // Measured only where there is a special point (a line has none).
            if !specials.is_empty() {
                let len = seg_len(seg);
                for (t, kind) in specials {
                    let a = a0 + seg_arclen(&seg.subsegment(0.0..t), len * ARCLEN_ACCURACY);
                    inserted.push((a, i, t, kind));
                }
            }
        }
        if !closed {
            let last = segs.len() - 1;
            inserted.push((total, last, 1.0, SampleKind::Vertex));
        }
        // Joins come in order and a segment's special points ascend, so the list is almost
        // always sorted already: checked first (a stable sort of a sorted list leaves it as it
        // is), without the sort's scratch copy.
        if !inserted.is_sorted_by(|a, b| a.0.total_cmp(&b.0).is_le()) {
            inserted.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        // Coincident inserted points (an inflection at a join): keep the first.
        inserted.dedup_by(|b, a| (b.0 - a.0).abs() <= total * 1e-12);

        let n = params.samples;
        let spacing = total / n as f64;
        let uniform_count = if closed { n } else { n + 1 };
        // The uniform grid of a closed contour is anchored at a point of the shape itself, not
        // at the input's start, so that moving the start point leaves the samples where they
        // were (an open contour's start is an end, already canonical).
        let phase = if closed {
            anchor_arc(contour).rem_euclid(spacing)
        } else {
            0.0
        };
        let mut next_ins = 0usize;
        // The uniform arcs ascend: the segment holding each is found by walking on from the
        // previous one's (the last segment whose start is at or before it, as
        // `Contour::locate` finds by search). Made one at a time, as the merge below takes
        // them (no list of them).
        let (seg_count, mut seg) = (segs.len(), 0usize);
        let half = 0.5 * spacing;
        let mut k = 0usize;
        let mut next_uniform = || {
            while k < uniform_count {
                let a = phase + k as f64 * spacing;
                k += 1;
                // `min(total)` and `clamp(0, total)` for the finite, non-negative arcs here.
                let a = if a > total { total } else { a };
                // Dropped when nearer than half a spacing to an inserted point (cyclic on
                // closed contours).
                while next_ins < inserted.len() && inserted[next_ins].0 < a {
                    next_ins += 1;
                }
                let too_near = (next_ins < inserted.len() && inserted[next_ins].0 - a < half)
                    || (next_ins > 0 && a - inserted[next_ins - 1].0 < half)
                    || (closed
                        && (total - a + inserted[0].0 < half
                            || a + total - inserted[inserted.len() - 1].0 < half));
                if too_near {
                    continue;
                }
                let a_in = if a < 0.0 { 0.0 } else { a };
                while seg + 1 < seg_count && contour.segment_start(seg + 1) <= a_in {
                    seg += 1;
                }
                let t = contour.locate_in(seg, a_in);
                return Some((a, seg, t, SampleKind::Uniform));
            }
            None
        };
        // Both lists ascend by arc length: merged in the order of a stable sort of the
        // inserted points followed by the uniform ones by (arc, kind descending).
        let before = |x: &(f64, usize, f64, SampleKind), y: &(f64, usize, f64, SampleKind)| {
            x.0.total_cmp(&y.0).then(x.3.cmp(&y.3).reverse()) != std::cmp::Ordering::Greater
        };
        let mut raw: Vec<(Point, f64, SampleKind)> =
            Vec::with_capacity(inserted.len() + uniform_count);
        let mut bends = Vec::new();
        let mut i = 0usize;
        let mut pending = next_uniform();
        while i < inserted.len() || pending.is_some() {
            let (a, seg, t, kind) = match pending {
                Some(x) if i == inserted.len() || !before(&inserted[i], &x) => {
                    pending = next_uniform();
                    x
                }
                _ => {
                    i += 1;
                    inserted[i - 1]
                }
            };
            let p = if t == 0.0 {
                segs[seg].start()
            } else if t == 1.0 {
                segs[seg].end()
            } else {
                segs[seg].eval(t)
            };
            if kind != SampleKind::Uniform || !matches!(segs[seg], PathSeg::Line(_)) {
                bends.push(raw.len());
            }
            raw.push((p, a / total, kind));
        }
        let bends = (bends.len() < raw.len()).then_some(bends);

        let bbox = raw
            .iter()
            .fold(Rect::from_points(raw[0].0, raw[0].0), |r, s| {
                r.union_pt(s.0)
            });
        let frame = NormalFrame {
            center: bbox.center(),
            scale: total,
        };
        let points: Arc<[Point]> = raw.iter().map(|r| frame.to_normal(r.0)).collect();
        // Cumulative lengths of the polyline, summed as its prefix moments sum them.
        let mut cum = Vec::with_capacity(points.len());
        let mut acc = 0.0;
        for (k, p) in points.iter().enumerate() {
            cum.push(acc);
            if let Some(q) = points.get(k + 1) {
                acc += p.distance(*q);
            }
        }
        if closed && points.len() > 1 {
            acc += points[points.len() - 1].distance(points[0]);
        }
        let plen = acc;
        let samples = raw
            .iter()
            .zip(points.iter())
            .zip(&cum)
            .map(|((r, p), &arc)| Sample {
                pos: *p,
                s: if plen > 0.0 { arc / plen } else { 0.0 },
                u: r.1,
                kind: r.2,
            })
            .collect::<Arc<[Sample]>>();
        Ok(SampledContour {
            samples,
            points,
            closed,
            reversed: contour.is_reversed(),
            frame,
            polyline_len: plen,
            moments: OnceLock::new(),
            bends: bends.map(Arc::from),
            grids: GridCache::default(),
        })
    }

    /// The contour's samples smoothed by a Gaussian of deviation `sigma` (a fraction of the
    /// perimeter) on a uniform grid of arc length ([`SmoothedGrid`]), or `None` where the
    /// grid would not be coarser than four points a sample (or `sigma` is not positive). Built
    /// once per `sigma` and kept: the stages that smooth at the same scale share it.
    ///
    /// ```
    /// use shapemorph_core::{Contour, SampledContour, SamplingParams};
    /// use std::sync::Arc;
    ///
    /// // A regular star of 5 tips, first tip on +x.
    /// let star = |n: usize, r_out: f64, r_in: f64| -> Vec<shapemorph_core::kurbo::Point> {
    ///     let a = |k: usize| std::f64::consts::TAU * k as f64 / (2 * n) as f64;
    ///     let r = |k: usize| if k % 2 == 0 { r_out } else { r_in };
    ///     (0..2 * n).map(|k| shapemorph_core::kurbo::Point::new(r(k) * a(k).cos(), r(k) * a(k).sin())).collect()
    /// };
    /// let c = Contour::polygon(&star(5, 50.0, 20.0)).unwrap();
    /// let s = SampledContour::new(&c, &SamplingParams { samples: 2048 }).unwrap();
    /// let grid = s.smoothed_grid(0.008).unwrap();
    /// assert_eq!(grid.points().len(), 1000); // a step of sigma / 8 around the perimeter
    /// assert!(Arc::ptr_eq(&grid, &s.smoothed_grid(0.008).unwrap()));
    /// ```
    #[must_use]
    pub fn smoothed_grid(&self, sigma: f64) -> Option<Arc<SmoothedGrid>> {
        if sigma.is_nan() || sigma <= 0.0 {
            return None;
        }
        self.grids.grid(sigma, || SmoothedGrid::new(self, sigma))
    }

    /// The samples where the polyline through the samples may bend, ascending (`None`: all
    /// of them); the others lie inside straight segments.
    pub(crate) fn bends(&self) -> Option<&[usize]> {
        self.bends.as_deref()
    }

    /// What is kept of this contour's smoothings.
    pub(crate) fn grid_cache(&self) -> &GridCache {
        &self.grids
    }

    /// The samples in processing order.
    #[must_use]
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// The sample positions (normalised frame) in processing order.
    #[must_use]
    pub fn points(&self) -> &[Point] {
        &self.points
    }

    /// Number of samples.
    #[must_use]
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether there are no samples (never true for a sampled valid contour).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Whether the contour is closed.
    #[must_use]
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// Whether processing order runs against the input's direction.
    #[must_use]
    pub fn is_reversed(&self) -> bool {
        self.reversed
    }

    /// The normalised frame the sample positions live in.
    #[must_use]
    pub fn frame(&self) -> &NormalFrame {
        &self.frame
    }

    /// Prefix moments of the polyline through the samples. Its arc lengths are in normalised
    /// units: multiply a window fraction by [`SampledContour::polyline_len`].
    #[must_use]
    pub fn moments(&self) -> &PolylineMoments {
        self.moments
            .get_or_init(|| PolylineMoments::new(&self.points, self.closed))
    }

    /// Length of the polyline through the samples in the normalised frame (1 for polygons,
    /// slightly less for curves).
    #[must_use]
    pub fn polyline_len(&self) -> f64 {
        self.polyline_len
    }

    /// Sample `k`'s position in input coordinates.
    #[must_use]
    pub fn input_point(&self, k: usize) -> Point {
        self.frame.to_input(self.points[k])
    }

    /// Sample `k`'s arc-length fraction from the input's own start in the input's direction.
    #[must_use]
    pub fn input_fraction(&self, k: usize) -> f64 {
        crate::contour::input_fraction(self.samples[k].u, self.reversed)
    }

    /// Arc-length distance (polyline fraction) from sample `i` forward to sample `j`; on a
    /// closed contour it wraps, on an open one it is `s_j - s_i` (negative when `j < i`).
    #[must_use]
    pub fn forward_distance(&self, i: usize, j: usize) -> f64 {
        let d = self.samples[j].s - self.samples[i].s;
        if self.closed && d < 0.0 {
            d + 1.0
        } else {
            d
        }
    }

    /// Shortest arc-length distance (polyline fraction) between samples `i` and `j`.
    #[must_use]
    pub fn arc_distance(&self, i: usize, j: usize) -> f64 {
        let d = (self.samples[j].s - self.samples[i].s).abs();
        if self.closed {
            d.min(1.0 - d)
        } else {
            d
        }
    }
}

/// Arc length of the segment join farthest from the length-weighted centroid of the polyline
/// through the joins: a point found by the shape alone, whatever its start point, rotation,
/// scale or position (the first in processing order when several are equally far, which
/// only a symmetric shape has).
fn anchor_arc(contour: &Contour) -> f64 {
    let segs = contour.segments();
    // In perimeter units about the first join, so that no size overflows.
    let (o, total) = (segs[0].start(), contour.perimeter());
    let joins: Vec<Point> = segs
        .iter()
        .map(|s| Point::new((s.start().x - o.x) / total, (s.start().y - o.y) / total))
        .collect();
    // The length-weighted centroid of the closed polyline through the joins: its moments
    // summed directly (no prefix sums: only the total is needed).
    let n = joins.len();
    let (mut len, mut mx, mut my) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let m = Moments::segment(joins[k], joins[if k + 1 == n { 0 } else { k + 1 }]);
        len += m.len;
        mx += m.x;
        my += m.y;
    }
    let c = Moments {
        len,
        x: mx,
        y: my,
        ..Moments::default()
    }
    .mean();
    let dist = |p: Point| (p.x - c.x).hypot(p.y - c.y);
    let scale = joins.iter().map(|p| dist(*p)).fold(0.0, f64::max);
    let mut best = (f64::NEG_INFINITY, 0usize);
    for (i, p) in joins.iter().enumerate() {
        // Distances relative to the farthest, so rounding ties do not depend on the start.
        let d = dist(*p) / scale;
        if d > best.0 + 1e-12 {
            best = (d, i);
        }
    }
    contour.segment_start(best.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use kurbo::{Affine, BezPath, Shape};

    fn blob() -> BezPath {
        let mut p = BezPath::new();
        p.move_to((0.0, 0.0));
        p.curve_to((4.0, -2.0), (8.0, 2.0), (10.0, 0.0));
        p.line_to((10.0, 6.0));
        p.quad_to((5.0, 9.0), (0.0, 6.0));
        p.close_path();
        p
    }

    fn sample(path: &BezPath, n: usize) -> SampledContour {
        SampledContour::new(
            &Contour::from_bezpath(path).unwrap(),
            &SamplingParams { samples: n },
        )
        .unwrap()
    }

    #[test]
    fn inserted_points_are_exact() {
        let path = blob();
        let c = Contour::from_bezpath(&path).unwrap();
        let s = sample(&path, 64);
        let frame = s.frame();
        for seg in c.segments() {
            let p = seg.start();
            assert!(
                s.samples()
                    .iter()
                    .enumerate()
                    .any(|(k, x)| x.kind == SampleKind::Vertex
                        && s.input_point(k) == frame.to_input(frame.to_normal(p))),
                "join {p:?} missing"
            );
        }
        // Exactly the 4 joins and the cubic's inflection are inserted.
        let inserted: Vec<SampleKind> = s
            .samples()
            .iter()
            .map(|x| x.kind)
            .filter(|k| k.is_inserted())
            .collect();
        assert_eq!(
            inserted
                .iter()
                .filter(|k| **k == SampleKind::Vertex)
                .count(),
            4
        );
        assert_eq!(
            inserted
                .iter()
                .filter(|k| **k == SampleKind::Inflection)
                .count(),
            1
        );
        // Samples are sorted and no uniform one is within half a spacing of an inserted one.
        let smp = s.samples();
        for w in smp.windows(2) {
            assert!(w[1].u > w[0].u);
            if w[0].kind.is_inserted() != w[1].kind.is_inserted() {
                assert!(w[1].u - w[0].u >= 0.5 / 64.0 - 1e-12);
            }
        }
    }

    #[test]
    fn polygon_vertices_survive_bit_exactly() {
        let pts = [
            Point::new(0.1, 0.3),
            Point::new(7.7, 0.2),
            Point::new(7.9, 5.3),
            Point::new(3.3, 2.9),
            Point::new(0.4, 5.1),
        ];
        let c = Contour::polygon(&pts).unwrap();
        let s = SampledContour::new(&c, &SamplingParams { samples: 100 }).unwrap();
        let verts: Vec<usize> = (0..s.len())
            .filter(|&k| s.samples()[k].kind.is_inserted())
            .collect();
        assert_eq!(verts.len(), 5);
        for (k, p) in verts.iter().zip(pts) {
            let q = s.input_point(*k);
            assert!((q - p).hypot() < 1e-12, "{q:?} vs {p:?}");
        }
        // For polygons the polyline fraction is the contour fraction.
        for x in s.samples() {
            assert!((x.s - x.u).abs() < 1e-12);
        }
    }

    /// Sample fractions of the inserted points, in the input's own terms.
    fn inserted_fractions(s: &SampledContour) -> Vec<f64> {
        let mut v: Vec<f64> = (0..s.len())
            .filter(|&k| s.samples()[k].kind.is_inserted())
            .map(|k| s.input_fraction(k))
            .collect();
        v.sort_by(f64::total_cmp);
        v
    }

    #[test]
    fn invariant_under_similarity_and_start_point() {
        let path = blob();
        let base = sample(&path, 256);
        let base_fr = inserted_fractions(&base);
        let t = Affine::translate((40.0, -7.0)) * Affine::rotate(1.1) * Affine::scale(3.5);
        let moved = sample(&(t * path.clone()), 256);
        let moved_fr = inserted_fractions(&moved);
        assert_eq!(base_fr.len(), moved_fr.len());
        for (a, b) in base_fr.iter().zip(&moved_fr) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
        // Same shape, clockwise input: processing order is reversed, fractions still refer
        // to the input.
        let pts = [
            Point::new(0.0, 0.0),
            Point::new(0.0, 3.0),
            Point::new(5.0, 3.0),
            Point::new(5.0, 0.0),
        ];
        let cw = SampledContour::new(&Contour::polygon(&pts).unwrap(), &SamplingParams::default())
            .unwrap();
        assert!(cw.is_reversed());
        let fr = inserted_fractions(&cw);
        let want = [0.0, 3.0 / 16.0, 8.0 / 16.0, 11.0 / 16.0];
        for (a, b) in fr.iter().zip(want) {
            assert!((a - b).abs() < 1e-12, "{fr:?}");
        }
        // Start point moved: the same set of positions, shifted by the start's fraction.
        let shifted = [pts[2], pts[3], pts[0], pts[1]];
        let sh = SampledContour::new(
            &Contour::polygon(&shifted).unwrap(),
            &SamplingParams::default(),
        )
        .unwrap();
        let mut fr2: Vec<f64> = inserted_fractions(&sh)
            .iter()
            .map(|f| (f + 8.0 / 16.0).rem_euclid(1.0))
            .collect();
        fr2.sort_by(f64::total_cmp);
        for (a, b) in fr.iter().zip(&fr2) {
            assert!((a - b).abs() < 1e-12, "{fr:?} vs {fr2:?}");
        }
        // Uniform spacing is the same under scaling (a circle, no inserted points but joins).
        let circle = kurbo::Circle::new((0.0, 0.0), 1.0).to_path(1e-9);
        let a = sample(&circle, 128);
        let b = sample(&(Affine::scale(1000.0) * circle), 128);
        assert_eq!(a.len(), b.len());
        for (x, y) in a.samples().iter().zip(b.samples()) {
            assert!((x.u - y.u).abs() < 1e-9 && (x.pos - y.pos).hypot() < 1e-9);
        }
    }

    #[test]
    fn samples_do_not_depend_on_the_start_point() {
        // Shapes without symmetry: a symmetric one (a cross) has several equally good anchors
        // and its samples are then the same only up to the symmetry.
        for (name, pts) in [
            ("animal", shapemorph_fixtures::animal()),
            (
                "random",
                shapemorph_fixtures::random_polygon(&mut shapemorph_fixtures::Lcg(5), 40, 100.0),
            ),
            ("l_shape", shapemorph_fixtures::l_shape()),
        ] {
            let base = SampledContour::new(
                &Contour::polygon(&pts).unwrap(),
                &SamplingParams { samples: 300 },
            )
            .unwrap();
            for k in 1..pts.len() {
                let moved = shapemorph_fixtures::rotate_start(&pts, k);
                let s = SampledContour::new(
                    &Contour::polygon(&moved).unwrap(),
                    &SamplingParams { samples: 300 },
                )
                .unwrap();
                assert_eq!(s.len(), base.len(), "{name} start {k}");
                // The same points, in input coordinates, up to a rotation of the indices.
                let first = s.input_point(0);
                let off = (0..base.len())
                    .min_by(|&i, &j| {
                        (base.input_point(i) - first)
                            .hypot()
                            .total_cmp(&(base.input_point(j) - first).hypot())
                    })
                    .unwrap();
                for i in 0..s.len() {
                    let d = (s.input_point(i) - base.input_point((i + off) % base.len())).hypot();
                    assert!(d < 1e-9, "{name} start {k}: sample {i} moved by {d}");
                }
            }
        }
    }

    #[test]
    fn open_contour_has_both_ends() {
        let pts = [
            Point::new(0.0, 0.0),
            Point::new(4.0, 0.0),
            Point::new(4.0, 3.0),
        ];
        let s = SampledContour::new(
            &Contour::polyline(&pts).unwrap(),
            &SamplingParams { samples: 14 },
        )
        .unwrap();
        let first = s.samples()[0];
        let last = s.samples()[s.len() - 1];
        assert_eq!((first.u, first.kind), (0.0, SampleKind::Vertex));
        assert_eq!((last.u, last.kind), (1.0, SampleKind::Vertex));
        assert_eq!(s.input_point(s.len() - 1), pts[2]);
    }

    #[test]
    fn bad_sample_count_names_the_field() {
        let c = Contour::from_bezpath(&blob()).unwrap();
        let e = SampledContour::new(&c, &SamplingParams { samples: 2 }).unwrap_err();
        assert_eq!(e.field, "sampling.samples");
    }
}

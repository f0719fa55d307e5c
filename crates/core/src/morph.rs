//! The morph of one contour into another: the analyses, the matching, the vertex
//! correspondence and the prepared interpolation.

use kurbo::{BezPath, PathEl, Point};
use serde::Serialize;

use crate::analysis::{Analysis, FeaturePoint};
use crate::correspondence::Correspondence;
use crate::geom::bbox_diagonal;
use crate::stage::{FeaturePair, Interpolation, Matching};

/// A matched pair in the inputs' own terms.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MatchedPair {
    /// The source feature.
    pub source: FeaturePoint,
    /// The target feature.
    pub target: FeaturePoint,
    /// `SimCost` of the pair.
    pub cost: f64,
}

/// A prepared morph between two contours: `frame(t)` is cheap. Cloning is cheap too: the
/// prepared interpolation is shared.
#[derive(Clone, Debug)]
pub struct Morph {
    source: Analysis,
    target: Analysis,
    matching: Matching,
    correspondence: Correspondence,
    /// Shared: a prepared interpolation is read-only, so clones of a morph share it.
    interpolation: std::sync::Arc<dyn Interpolation>,
    /// The two ends' areas (absolute), when every inner frame is scaled about its vertex
    /// centroid to the linear blend of them (see [`Morph::blends_area`]).
    area: Option<(f64, f64)>,
    /// How far each inner frame is blended toward the linear in-between, sampled at
    /// `t = k / REACH_STEPS` (empty: not at all; see [`Morph::with_limited_reach`]).
    reach: Vec<f64>,
}

impl Morph {
    pub(crate) fn from_parts(
        source: Analysis,
        target: Analysis,
        matching: Matching,
        correspondence: Correspondence,
        interpolation: Box<dyn Interpolation>,
    ) -> Morph {
        Morph {
            source,
            target,
            matching,
            correspondence,
            interpolation: interpolation.into(),
            area: None,
            reach: Vec::new(),
        }
    }

    /// The same morph with every inner frame (`0 < t < 1`) of a closed contour scaled about
    /// its vertex centroid so that its area is the linear blend of the ends' areas (the
    /// pipeline does it under [`crate::Pose::Keep`]: an intrinsic in-between of a spiky and
    /// a round outline would otherwise swell to several times either). A frame whose area
    /// is zero, not finite, or off by more than a factor of 16 is left as the interpolator
    /// made it.
    #[must_use]
    pub(crate) fn with_blended_area(mut self) -> Morph {
        if self.correspondence.closed {
            let (a, b) = (
                crate::geom::polygon_area(&self.correspondence.source).abs(),
                crate::geom::polygon_area(&self.correspondence.target).abs(),
            );
            if a.is_finite() && b.is_finite() && a + b > 0.0 {
                self.area = Some((a, b));
            }
        }
        self
    }

    /// The same morph with every inner frame kept within [`REACH`] times the larger end's
    /// bounding-box diagonal (the pipeline does it under [`crate::Pose::Keep`], after
    /// [`Morph::with_blended_area`]): an intrinsic in-between keeps its edge lengths, so a
    /// stroke that swings round to its new place (the top of a 2 into the stem of a 6, a
    /// spiral unrolling) sweeps far past both ends. Where a frame would reach farther, it
    /// is blended toward the linear in-between of the two ends (vertex by vertex) by the
    /// least share that brings it within while keeping the blended area (a coarse scan,
    /// then bisection, at `t = k / REACH_STEPS`, interpolated linearly between); frames
    /// that stay within are the interpolator's own, and when no share brings one of them
    /// within, every frame is (so the frames move smoothly in `t`).
    #[must_use]
    pub(crate) fn with_limited_reach(mut self) -> Morph {
        let c = &self.correspondence;
        if c.source.is_empty() || c.source.len() != c.target.len() {
            return self;
        }
        let limit = REACH * bbox_diagonal(&c.source).max(bbox_diagonal(&c.target));
        if !(limit.is_finite() && limit > 0.0) {
            return self;
        }
        let mut shares = vec![0.0; REACH_STEPS + 1];
        let mut raw = Vec::with_capacity(c.source.len());
        let mut blend = Vec::with_capacity(c.source.len());
        for (k, share) in shares.iter_mut().enumerate().take(REACH_STEPS).skip(1) {
            let t = k as f64 / REACH_STEPS as f64;
            self.interpolation.frame_into(t, &mut raw);
            // Within the limit, and (a closed contour) at the blended area: a linear
            // in-between of two different outlines can fold to next to no area, which no
            // scaling restores.
            let fits = |a: f64, blend: &mut Vec<Point>| {
                self.blend_into(&raw, t, a, blend);
                bbox_diagonal(blend) <= limit && self.keeps_blended_area(blend, t)
            };
            if bbox_diagonal({
                self.blend_into(&raw, t, 0.0, &mut blend);
                &blend
            }) <= limit
            {
                continue;
            }
            // The first share of a coarse scan that fits, then bisection below it. When no
            // share fits one frame, the morph is left as the interpolator's throughout: a
            // frame left raw between blended neighbours would jump (by up to the shapes'
            // size in one step of t).
            let Some(j) =
                (1..=REACH_SCAN).find(|&j| fits(j as f64 / REACH_SCAN as f64, &mut blend))
            else {
                return self;
            };
            let (mut lo, mut hi) = (
                (j - 1) as f64 / REACH_SCAN as f64,
                j as f64 / REACH_SCAN as f64,
            );
            for _ in 0..REACH_BISECTIONS {
                let mid = 0.5 * (lo + hi);
                if fits(mid, &mut blend) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            *share = hi;
        }
        if !shares.iter().any(|&a| a > 0.0) {
            return self;
        }
        // The least shares can change fast in `t` (a frame that needs most of the linear
        // in-between next to one that needs none): raise them to a ramp falling by at most
        // `1 / REACH_RAMP` of a share a step, so the blend comes and goes smoothly.
        let ramp: Vec<f64> = (0..=REACH_STEPS)
            .map(|k| {
                shares
                    .iter()
                    .enumerate()
                    .map(|(j, &a)| a * (1.0 - k.abs_diff(j) as f64 / REACH_RAMP as f64).max(0.0))
                    .fold(0.0, f64::max)
            })
            .collect();
        self.reach = ramp;
        // Between the checked frames the share is interpolated, and a blend there can still
        // fold: check a finer grid, and where one frame would not keep the blended area,
        // leave the morph as the interpolator's (a frame falling back alone would jump).
        if self.area.is_some() {
            let steps = REACH_STEPS * REACH_CHECK;
            for m in 1..steps {
                let t = m as f64 / steps as f64;
                let share = self.reach_share(t);
                if share <= 0.0 {
                    continue;
                }
                self.interpolation.frame_into(t, &mut raw);
                self.blend_into(&raw, t, share, &mut blend);
                if !self.keeps_blended_area(&blend, t) {
                    self.reach = Vec::new();
                    return self;
                }
            }
        }
        self
    }

    /// Whether some inner frames are blended toward the linear in-between to keep within
    /// [`REACH`] (see the pipeline's [`crate::Pose`]).
    ///
    /// ```
    /// // Under `pose = "keep"` (the default) a morph whose intrinsic frames sweep far past
    /// // both ends limits them; the `shapemorph` facade's tests show one.
    /// assert!(shapemorph_core::morph::REACH > 1.0);
    /// ```
    #[must_use]
    pub fn limits_reach(&self) -> bool {
        !self.reach.is_empty()
    }

    /// `raw` (the interpolator's frame at `t`) blended toward the linear in-between by
    /// `share`, then scaled to the blended area when the morph does that, into `out`.
    fn blend_into(&self, raw: &[Point], t: f64, share: f64, out: &mut Vec<Point>) {
        out.clear();
        out.extend_from_slice(raw);
        self.toward_linear(out, t, share);
        if let Some((a, b)) = self.area {
            if t > 0.0 && t < 1.0 {
                scale_to_area(out, a + t * (b - a));
            }
        }
    }

    /// Moves every vertex of `frame` (at `t`) toward its linear in-between by `share`.
    fn toward_linear(&self, frame: &mut [Point], t: f64, share: f64) {
        if share > 0.0 {
            let c = &self.correspondence;
            for ((p, a), b) in frame.iter_mut().zip(&c.source).zip(&c.target) {
                *p = p.lerp(a.lerp(*b, t), share);
            }
        }
    }

    /// Whether `frame` (at `t`) has [`REACH_AREA`] to its inverse of the blended area, when
    /// the morph blends the area (always, when it does not).
    fn keeps_blended_area(&self, frame: &[Point], t: f64) -> bool {
        self.area.is_none_or(|(a0, a1)| {
            let r = crate::geom::polygon_area(frame).abs() / (a0 + t * (a1 - a0));
            (REACH_AREA..=1.0 / REACH_AREA).contains(&r)
        })
    }

    /// The share of the linear in-between in the frame at `t` (0 when reach is not limited).
    fn reach_share(&self, t: f64) -> f64 {
        if self.reach.is_empty() || t <= 0.0 || t >= 1.0 {
            return 0.0;
        }
        let x = t * REACH_STEPS as f64;
        let k = (x.floor() as usize).min(REACH_STEPS - 1);
        let f = x - k as f64;
        self.reach[k] + f * (self.reach[k + 1] - self.reach[k])
    }

    /// Whether the two ends are the same polygon, vertex for vertex, within [`AT_REST`] of
    /// the larger bounding-box diagonal: a part that does not change (the dot of an i into
    /// the dot of a j).
    ///
    /// ```
    /// // `shapemorph::default_pipeline().morph(&c, &c)?.is_at_rest()` is true for any
    /// // contour `c`; the `shapemorph` facade's tests show it.
    /// assert!(shapemorph_core::morph::AT_REST < 1e-3);
    /// ```
    #[must_use]
    pub fn is_at_rest(&self) -> bool {
        let c = &self.correspondence;
        if c.source.is_empty() || c.source.len() != c.target.len() {
            return false;
        }
        let tol = AT_REST * bbox_diagonal(&c.source).max(bbox_diagonal(&c.target));
        c.source
            .iter()
            .zip(&c.target)
            .all(|(p, q)| (*p - *q).hypot() <= tol)
    }

    /// Whether inner frames are scaled to the blend of the ends' areas (see the pipeline's
    /// [`crate::Pose`]).
    ///
    /// ```
    /// use shapemorph_core::Pose;
    /// // `shapemorph::default_pipeline()` keeps the pose: its morphs of closed contours
    /// // blend the area; with `pose = "free"` they are the interpolator's own frames.
    /// assert_eq!(Pose::default(), Pose::Keep);
    /// ```
    #[must_use]
    pub fn blends_area(&self) -> bool {
        self.area.is_some()
    }

    /// The source's analysis.
    #[must_use]
    pub fn source(&self) -> &Analysis {
        &self.source
    }

    /// The target's analysis.
    #[must_use]
    pub fn target(&self) -> &Analysis {
        &self.target
    }

    /// The matcher's answer (all pairs, discards, total cost, alignment).
    #[must_use]
    pub fn matching(&self) -> &Matching {
        &self.matching
    }

    /// The one-to-one feature pairs in the inputs' own terms, in path order.
    #[must_use]
    pub fn pairs(&self) -> Vec<MatchedPair> {
        self.correspondence
            .pairs
            .iter()
            .map(|p: &FeaturePair| MatchedPair {
                source: self.source.feature_point(p.source),
                target: self.target.feature_point(p.target),
                cost: p.cost,
            })
            .collect()
    }

    /// The vertex correspondence the frames interpolate.
    #[must_use]
    pub fn correspondence(&self) -> &Correspondence {
        &self.correspondence
    }

    /// The interpolation's note, if it has one (see [`Interpolation::note`]).
    #[must_use]
    pub fn note(&self) -> Option<String> {
        self.interpolation.note()
    }

    /// Whether the interpolation keeps its frames simple (see
    /// [`Interpolation::keeps_frames_simple`]).
    #[must_use]
    pub fn keeps_frames_simple(&self) -> bool {
        self.interpolation.keeps_frames_simple()
    }

    /// Whether the frames are closed polygons.
    #[must_use]
    pub fn is_closed(&self) -> bool {
        self.correspondence.closed
    }

    /// Number of vertices of every frame.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.interpolation.vertex_count()
    }

    /// The frame at `t`. Vertex 0 of a closed frame is at the source's own start point (of an
    /// open one, at one of the source's ends).
    ///
    /// Every `t` is accepted: one outside `[0, 1]` is clamped to it (`-1` and `-∞` give the
    /// source, `2` and `+∞` the target), and NaN is taken as 0, the source. The same holds
    /// for every frame method of [`Morph`] and [`crate::ShapeMorph`].
    ///
    /// ```
    /// use shapemorph_core::{Morph, Pipeline};
    /// fn check(morph: &Morph) {
    ///     assert_eq!(morph.frame(f64::NAN), morph.frame(0.0));
    ///     assert_eq!(morph.frame(-3.0), morph.frame(0.0));
    ///     assert_eq!(morph.frame(f64::INFINITY), morph.frame(1.0));
    /// }
    /// // With the `shapemorph` facade: `check(&shapemorph::morph(&a, &b)?)`.
    /// # let _ = check;
    /// ```
    #[must_use]
    pub fn frame(&self, t: f64) -> Vec<Point> {
        let mut out = Vec::with_capacity(self.vertex_count());
        self.frame_into(t, &mut out);
        out
    }

    /// Writes the frame at `t` into `out` (replacing its contents); no allocation once `out`
    /// has room for [`Morph::vertex_count`] points. `t` is clamped to `[0, 1]` and NaN taken
    /// as 0, as in [`Morph::frame`].
    pub fn frame_into(&self, t: f64, out: &mut Vec<Point>) {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        self.interpolation.frame_into(t, out);
        let share = self.reach_share(t);
        self.toward_linear(out, t, share);
        if let Some((a, b)) = self.area {
            if t > 0.0 && t < 1.0 && !scale_to_area(out, a + t * (b - a)) && share > 0.0 {
                // The blend between two checked shares folded: the interpolator's frame.
                self.interpolation.frame_into(t, out);
                scale_to_area(out, a + t * (b - a));
            }
        }
    }

    /// The frame at `t` as a kurbo path (closed with `ClosePath` when the contours are); `t`
    /// as in [`Morph::frame`].
    #[must_use]
    pub fn frame_path(&self, t: f64) -> BezPath {
        polygon_path(&self.frame(t), self.is_closed())
    }

    /// The frame at `t` as cubic Béziers within `tolerance` (input units) of the smooth
    /// curve through the frame's vertices, corners kept as corners (see
    /// [`crate::curves::fit_polyline`], whose example shows the fit of a circle); it starts
    /// at the frame's vertex 0. The `shapemorph` crate's docs show it on a morph.
    ///
    /// `t` as in [`Morph::frame`]. A `tolerance` that is not a positive finite number (0, a
    /// negative one, NaN, an infinity) is taken as 1e-9 of the frame's extent (its largest
    /// coordinate magnitude): the finest fit, which keeps every vertex. Pass a large finite
    /// number for the coarsest fit.
    #[must_use]
    pub fn frame_bezpath(&self, t: f64, tolerance: f64) -> BezPath {
        crate::curves::fit_polyline(&self.frame(t), self.is_closed(), tolerance)
    }

    /// The frames at `ts` as cubic Béziers of one command structure (the same commands in
    /// every frame, only the points differ; see [`crate::curves::fit_compatible`]), each
    /// within `tolerance` (input units) of its frame's vertices: what an animated SVG needs
    /// for the browser to interpolate between keyframes rather than step. `ts` and
    /// `tolerance` as in [`Morph::frame`] and [`Morph::frame_bezpath`].
    #[must_use]
    pub fn frames_bezpath(&self, ts: &[f64], tolerance: f64) -> Vec<BezPath> {
        let frames: Vec<Vec<Point>> = ts.iter().map(|&t| self.frame(t)).collect();
        crate::curves::fit_compatible(&frames, self.is_closed(), tolerance)
    }
}

/// How near the two ends of a morph must be, vertex for vertex, per bounding-box diagonal,
/// for [`Morph::is_at_rest`].
pub const AT_REST: f64 = 1e-4;

/// The largest bounding-box diagonal of an inner frame, per the larger end's, under
/// [`crate::Pose::Keep`] (see `Morph::with_limited_reach`).
pub const REACH: f64 = 1.1;

/// Inner frames at `t = k / REACH_STEPS` are checked against [`REACH`].
const REACH_STEPS: usize = 32;

/// A share of the linear in-between fades over this many steps of `1 / REACH_STEPS` on
/// either side of the frames that need it.
const REACH_RAMP: usize = 8;

/// The blended frames of a limited morph are checked at `t = m / (REACH_STEPS * REACH_CHECK)`.
const REACH_CHECK: usize = 8;

/// Shares of the linear in-between tried in turn (`j / REACH_SCAN`) before the bisection.
const REACH_SCAN: usize = 16;

/// Bisection steps for the share of the linear in-between (to 1/1024).
const REACH_BISECTIONS: usize = 6;

/// A blend toward the linear in-between must keep this share of the blended area (and at
/// most its inverse) after scaling to it.
const REACH_AREA: f64 = 0.8;

/// Scales `points` about their vertex centroid to area `target` (see
/// `Morph::with_blended_area`); false, and `points` left as they are, when that takes a
/// factor of 16 or more (or the area is zero or not finite).
fn scale_to_area(points: &mut [Point], target: f64) -> bool {
    let now = crate::geom::polygon_area(points).abs();
    let k = (target / now).sqrt();
    if !(k.is_finite() && k > 1.0 / 4.0 && k < 4.0) {
        return false;
    }
    if k == 1.0 {
        return true;
    }
    let c = crate::similarity::mean(points);
    for p in points.iter_mut() {
        *p = c + (*p - c) * k;
    }
    true
}

/// A polygon or polyline as a kurbo path.
#[must_use]
pub fn polygon_path(points: &[Point], closed: bool) -> BezPath {
    let mut els = Vec::with_capacity(points.len() + 1);
    if let Some((first, rest)) = points.split_first() {
        els.push(PathEl::MoveTo(*first));
        els.extend(rest.iter().map(|p| PathEl::LineTo(*p)));
        if closed {
            els.push(PathEl::ClosePath);
        }
    }
    BezPath::from_vec(els)
}

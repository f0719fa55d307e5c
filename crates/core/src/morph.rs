//! The morph of one contour into another: the analyses, the matching, the vertex
//! correspondence and the prepared interpolation.

use kurbo::{BezPath, PathEl, Point};
use serde::Serialize;

use crate::analysis::{Analysis, FeaturePoint};
use crate::correspondence::Correspondence;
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
        }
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

    /// The frame at `t`, clamped to `[0, 1]` (NaN is taken as 0). Vertex 0 of a closed frame
    /// is at the source's own start point (of an open one, at one of the source's ends).
    #[must_use]
    pub fn frame(&self, t: f64) -> Vec<Point> {
        let mut out = Vec::with_capacity(self.vertex_count());
        self.frame_into(t, &mut out);
        out
    }

    /// Writes the frame at `t` into `out` (replacing its contents); no allocation once `out`
    /// has room for [`Morph::vertex_count`] points.
    pub fn frame_into(&self, t: f64, out: &mut Vec<Point>) {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        self.interpolation.frame_into(t, out);
    }

    /// The frame at `t` as a kurbo path (closed with `ClosePath` when the contours are).
    #[must_use]
    pub fn frame_path(&self, t: f64) -> BezPath {
        polygon_path(&self.frame(t), self.is_closed())
    }

    /// The frame at `t` as cubic Béziers within `tolerance` (input units) of the smooth
    /// curve through the frame's vertices, corners kept as corners (see
    /// [`crate::curves::fit_polyline`], whose example shows the fit of a circle); it starts
    /// at the frame's vertex 0. The `shapemorph` crate's docs show it on a morph.
    #[must_use]
    pub fn frame_bezpath(&self, t: f64, tolerance: f64) -> BezPath {
        crate::curves::fit_polyline(&self.frame(t), self.is_closed(), tolerance)
    }

    /// The frames at `ts` as cubic Béziers of one command structure (the same commands in
    /// every frame, only the points differ; see [`crate::curves::fit_compatible`]), each
    /// within `tolerance` (input units) of its frame's vertices: what an animated SVG needs
    /// for the browser to interpolate between keyframes rather than step.
    #[must_use]
    pub fn frames_bezpath(&self, ts: &[f64], tolerance: f64) -> Vec<BezPath> {
        let frames: Vec<Vec<Point>> = ts.iter().map(|&t| self.frame(t)).collect();
        crate::curves::fit_compatible(&frames, self.is_closed(), tolerance)
    }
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

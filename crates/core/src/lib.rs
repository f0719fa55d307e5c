//! The core of shapemorph: the contour and shape models, dense sampling, length-weighted
//! moments, the five stage traits, the pipeline and its spec, the vertex correspondence, and
//! the morphs of contours and of shapes.
//!
//! Stages live in plugin crates; the `shapemorph` facade crate links the bundled ones.

mod analysis;
mod assign;
mod contour;
mod correspondence;
pub mod curves;
mod error;
/// Test support (hand-drawn shapes, a seeded generator) shared by the workspace's tests and
/// benchmarks; not part of the API.
#[doc(hidden)]
pub mod fixtures;
mod moments;
mod morph;
mod pipeline;
mod registration;
mod registry;
mod sampling;
mod shape;
mod shape_morph;
mod similarity;
pub mod smoothing;
mod spec;
mod stage;

/// Runs `a` and `b`, in parallel on rayon's pool when the `rayon` feature is on.
#[cfg(feature = "rayon")]
fn join<A: Send, B: Send>(a: impl FnOnce() -> A + Send, b: impl FnOnce() -> B + Send) -> (A, B) {
    rayon::join(a, b)
}

/// Runs `a` and `b`, one after the other (the `rayon` feature is off).
#[cfg(not(feature = "rayon"))]
fn join<A, B>(a: impl FnOnce() -> A, b: impl FnOnce() -> B) -> (A, B) {
    (a(), b())
}

/// `f` of every index of `range`, in order; halves of the range run in parallel (see
/// [`join`]) when `parallel`.
fn map_range<T: Send>(
    range: std::ops::Range<usize>,
    parallel: bool,
    f: &(impl Fn(usize) -> T + Sync),
) -> Vec<T> {
    if !parallel || range.len() < 2 {
        return range.map(f).collect();
    }
    let mid = range.start + range.len() / 2;
    let (mut l, r) = join(
        || map_range(range.start..mid, true, f),
        || map_range(mid..range.end, true, f),
    );
    l.extend(r);
    l
}

pub use analysis::{Analysis, FeaturePoint, ShapeAnalysis};
pub use assign::{AssignProblem, Assignment, ContourAssigner, ContourPair, PairOverride};
pub use morph::{polygon_path, MatchedPair, Morph};
pub use shape::{FillRule, Shape};
pub use shape_morph::{ContourParams, Placement, ShapeMorph};
pub use similarity::Similarity;

pub use contour::{Contour, ARCLEN_ACCURACY, MAX_SEGMENTS};
pub use correspondence::{correspond, one_to_one, Correspondence, CorrespondenceParams};
pub use error::{
    check_range, check_range_open_low, ContourError, Error, Incompatibility, ShapeError, SpecError,
};
pub use moments::{Covariance, Moments, PolylineMoments};
pub use pipeline::{
    stage_tag, Pipeline, DEFAULT_ASSIGNER, DEFAULT_DESCRIPTOR, DEFAULT_DETECTOR,
    DEFAULT_INTERPOLATOR, DEFAULT_MATCHER, SECTIONS,
};
pub use registry::{stages, unlisted_stages, StageInfo, StageKind, UNLISTED};
pub use sampling::{NormalFrame, Sample, SampleKind, SampledContour, SamplingParams, MAX_SAMPLES};
#[doc(hidden)]
pub use smoothing::{
    next_sample, smooth_dense, smooth_marked, smooth_points, smooth_with_grid, SmoothedGrid,
};
pub use stage::{
    Alignment, CostMatrix, CostTables, Descriptor, Descriptors, Feature, FeatureDetector,
    FeatureKind, FeaturePair, Interpolation, MatchProblem, Matcher, Matching, PathInterpolator,
};

#[doc(hidden)]
pub use inventory;
pub use kurbo;

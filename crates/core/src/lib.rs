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
/// Plane geometry written once: turning angles, polygon areas and centroids, segment
/// distances, Douglas-Peucker.
pub mod geom;
mod moments;
pub mod morph;
mod open_closed;
pub mod parallel;
mod pipeline;
pub mod pose;
mod registration;
mod registry;
mod sampling;
mod shape;
mod shape_matching;
mod shape_morph;
mod shape_simplicity;
mod similarity;
pub mod simplicity;
pub mod smoothing;
mod spec;
mod spec_write;
mod stage;
mod stage_checks;

pub use analysis::{Analysis, FeaturePoint, ShapeAnalysis};
pub use assign::{AssignProblem, Assignment, ContourAssigner, ContourPair, PairOverride};
pub use morph::{polygon_path, MatchedPair, Morph};
pub use pose::{ParsePoseError, Pose};
pub use shape::{FillRule, Shape};
pub use shape_matching::{ContourMatching, ShapeMatching};
pub use shape_morph::{ContourParams, Placement, ShapeMorph};
pub use similarity::Similarity;

pub use contour::{Contour, ARCLEN_ACCURACY, MAX_SEGMENTS};
pub use correspondence::{correspond, one_to_one, Correspondence, CorrespondenceParams};
pub use error::{
    check_range, check_range_open_low, ContourError, Error, Incompatibility, ShapeError, SpecError,
};
pub use moments::{Covariance, Moments, PolylineMoments};
pub use pipeline::{
    Pipeline, DEFAULT_ASSIGNER, DEFAULT_DESCRIPTOR, DEFAULT_DETECTOR, DEFAULT_INTERPOLATOR,
    DEFAULT_MATCHER, SECTIONS,
};
pub use registry::{stages, unlisted_stages, StageInfo, StageKind, UNLISTED};
pub use sampling::{NormalFrame, Sample, SampleKind, SampledContour, SamplingParams, MAX_SAMPLES};
#[doc(hidden)]
pub use smoothing::{
    next_sample, smooth_dense, smooth_marked, smooth_points, smooth_with_grid, SmoothedGrid,
};
pub use stage::{
    stage_tag, Alignment, CostMatrix, CostTables, CostTablesError, Descriptor, Descriptors,
    Feature, FeatureDetector, FeatureKind, FeaturePair, Interpolation, MatchProblem, Matcher,
    Matching, PathInterpolator, Tagged,
};

#[doc(hidden)]
pub use inventory;
pub use kurbo;

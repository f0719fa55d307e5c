//! The core of shapemorph: the contour and shape models, dense sampling, length-weighted
//! moments, the five stage traits, the pipeline and its spec, the vertex correspondence, and
//! the morphs of contours and of shapes.
//!
//! Stages live in plugin crates; the `shapemorph` facade crate links the bundled ones.

// The models: contours, their closure and shapes.
/// `Contour`: one validated outline or stroke of lines and Bézier segments.
mod contour;
/// Open contours into closed ones (strokes into outlines) and back.
mod open_closed;
/// `Shape`: contours with their nesting and fill rule.
mod shape;

// The geometry and numerics the stages share.
/// Plane geometry written once: turning angles, polygon areas and centroids, segment
/// distances, Douglas-Peucker.
pub mod geom;
/// Length-weighted moments of a polyline over any arc range.
mod moments;
/// Data parallelism that follows the `rayon` feature.
pub mod parallel;
/// Dense semi-uniform sampling by arc length (paper §2).
mod sampling;
/// Similarity transforms and their least-squares fit.
mod similarity;
/// Exact simplicity of frames and the bounded repair that keeps frames valid.
pub mod simplicity;
/// Arc-length Gaussian smoothing of sample positions.
pub mod smoothing;

// The stages and what they produce.
/// What a pipeline knows of one input: samples, features, descriptors.
mod analysis;
/// The contour assigner trait and its problem (which contour becomes which).
mod assign;
/// The list of stage types, for `shapemorph stages` and error messages.
mod registry;
/// The five stage traits and the values they exchange.
mod stage;
/// The checks of every stage's output.
mod stage_checks;

// The runs: pipeline, spec, matching and morphs.
/// The vertex correspondence of two matched contours.
mod correspondence;
/// Frames as curves: polygons fitted with cubic Béziers, corners kept.
pub mod curves;
/// The core's error types.
mod error;
/// The morph of one contour into another.
pub mod morph;
/// The pipeline: one stage of each kind and the runs of contours.
mod pipeline;
/// The pose: whether a matching keeps the drawing's frame or is free of it.
pub mod pose;
/// The morph of one shape of several contours into another.
mod shape_morph;
/// Whole frames of a shape morph kept valid.
mod shape_simplicity;
/// The runs of shapes: contour pairing, its prior and registration, the shape matching.
mod shapes;
/// The spec: reading a pipeline from TOML or JSON.
mod spec;
/// The spec written as a user would, only what differs from the defaults.
mod spec_write;

pub use analysis::{Analysis, FeaturePoint, ShapeAnalysis};
pub use assign::{AssignProblem, Assignment, ContourAssigner, ContourPair, PairOverride};
pub use morph::{polygon_path, MatchedPair, Morph};
pub use pose::{ParsePoseError, Pose};
pub use shape::{FillRule, Shape};
pub use shape_morph::{ContourParams, Placement, ShapeMorph};
pub use shapes::matching::{ContourMatching, ShapeMatching};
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

//! The core of shapemorph: the contour model, dense sampling, length-weighted moments, the
//! four stage traits, the pipeline and its spec, and the vertex correspondence.
//!
//! Stages live in plugin crates; the `shapemorph` facade crate links the bundled ones.

mod contour;
mod correspondence;
mod error;
pub mod fixtures;
mod moments;
mod pipeline;
mod registry;
mod sampling;
mod smoothing;
mod stage;

pub use contour::{Contour, ARCLEN_ACCURACY, MAX_SEGMENTS};
pub use correspondence::{correspond, one_to_one, Correspondence, CorrespondenceParams};
pub use error::{check_range, check_range_open_low, ContourError, Error, SpecError};
pub use moments::{Covariance, Moments, PolylineMoments};
pub use pipeline::{
    polygon_path, stage_tag, Analysis, FeaturePoint, MatchedPair, Morph, Pipeline,
    DEFAULT_DESCRIPTOR, DEFAULT_DETECTOR, DEFAULT_INTERPOLATOR, DEFAULT_MATCHER, SECTIONS,
};
pub use registry::{stages, StageInfo, StageKind};
pub use sampling::{NormalFrame, Sample, SampleKind, SampledContour, SamplingParams, MAX_SAMPLES};
pub use smoothing::{next_sample, smooth_dense, smooth_points};
pub use stage::{
    Alignment, CostMatrix, CostTables, Descriptor, Descriptors, Feature, FeatureDetector,
    FeatureKind, FeaturePair, Interpolation, MatchProblem, Matcher, Matching, PathInterpolator,
};

#[doc(hidden)]
pub use inventory;
pub use kurbo;

//! shapemorph: perceptually based planar shape morphing.
//!
//! Two shapes (polygons or kurbo Bézier paths, closed or open) morph so that their
//! perceptually important parts stay in correspondence: feature points are found by IPAN99
//! over dense samples ([`ipan`]), described by covariance descriptors over a region of support
//! ([`covariance`]), matched by a dynamic program that may skip small features
//! ([`skip_dp`]), and interpolated intrinsically by edge lengths and turning angles
//! ([`intrinsic`]).
//!
//! Shapes of several contours (holes, separate parts) morph contour by contour: a
//! [`ContourAssigner`](stage::ContourAssigner) ([`assign`]) decides which contour becomes which, contours without a
//! partner grow from or shrink to a point, and the parts follow the motion of the whole.
//!
//! ```
//! use shapemorph::{Shape, kurbo::{Circle, Rect, Shape as _}};
//! // A ring (a hole running against its outline) into a square: the hole closes up.
//! let mut ring = Circle::new((0.0, 0.0), 10.0).to_path(1e-3);
//! ring.extend(Circle::new((0.0, 0.0), 4.0).to_path(1e-3).reverse_subpaths());
//! let square = Rect::new(-8.0, -8.0, 8.0, 8.0).to_path(1e-3);
//! let pipeline = shapemorph::default_pipeline();
//! let ring = pipeline.analyze_shape(&Shape::from_bezpath(&ring)?)?; // analysed once
//! let morph = pipeline.morph_shape_analyses(&ring, &pipeline.analyze_shape(&Shape::from_bezpath(&square)?)?)?;
//! assert_eq!(morph.contour_count(), 2);
//! assert_eq!(morph.pairs()[1].target, None); // the hole has no partner
//! let last = morph.frame(1.0);
//! assert!(last[1].iter().all(|p| *p == last[1][0])); // a point: draws nothing
//! let mut frame = Vec::new();
//! morph.frame_into(0.5, &mut frame); // one point list per contour
//! assert_eq!(frame.len(), 2);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! `match_shapes` stops at the feature matching (what `shapemorph match` prints): the same
//! contour pairs and feature pairs as the morph, without its vertex correspondences and
//! interpolations.
//!
//! ```
//! use shapemorph::{Contour, Shape};
//! let pipeline = shapemorph::default_pipeline();
//! // A five-pointed star of outer radius `r`, first tip on +x.
//! let star = |r: f64| -> Result<Shape, Box<dyn std::error::Error>> {
//!     let tips = (0..10).map(|k| {
//!         let (a, r) = (std::f64::consts::TAU * k as f64 / 10.0, if k % 2 == 0 { r } else { 0.4 * r });
//!         shapemorph::kurbo::Point::new(r * a.cos(), r * a.sin())
//!     });
//!     Ok(Shape::from_contours(vec![Contour::polygon(&tips.collect::<Vec<_>>())?])?)
//! };
//! let (big, small) = (star(50.0)?, star(30.0)?);
//! let matching = pipeline.match_shapes(&big, &small)?;
//! let pair = matching.matching(0).expect("one contour each, paired");
//! assert_eq!(pair.pairs.len(), 10); // tips to tips, notches to notches
//! let morph = pipeline.morph_shapes(&big, &small)?;
//! assert_eq!(pair.pairs, morph.morph(0).unwrap().correspondence().pairs);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The `"simple"` interpolator ([`simple`]) keeps every in-between frame simple, and with it
//! the shape: holes stay inside their outlines, parts stay apart. Where the ends themselves
//! cross, the frames are the intrinsic ones, and the morph's notes say so.
//!
//! ```
//! use std::sync::Arc;
//! use shapemorph::{kurbo::Point, numerics::simplicity::{is_simple, Mended}, Contour, Shape};
//! let mut pipeline = shapemorph::default_pipeline();
//! pipeline.interpolator = Arc::new(shapemorph::simple::Simple::default());
//! // A five-pointed star of outer radius `r`, first tip on +x.
//! let star = |r: f64| -> Result<Shape, Box<dyn std::error::Error>> {
//!     let tips = (0..10).map(|k| {
//!         let (a, r) = (std::f64::consts::TAU * k as f64 / 10.0, if k % 2 == 0 { r } else { 0.4 * r });
//!         shapemorph::kurbo::Point::new(r * a.cos(), r * a.sin())
//!     });
//!     Ok(Shape::from_contours(vec![Contour::polygon(&tips.collect::<Vec<_>>())?])?)
//! };
//! let morph = pipeline.morph_shapes(&star(50.0)?, &star(30.0)?)?;
//! let mut frame = Vec::new();
//! let how = morph.frame_mended(0.5, &mut frame); // Raw: the intrinsic frame was simple
//! assert!(matches!(how, Mended::Raw | Mended::Blend | Mended::Hold));
//! assert!(is_simple(&frame[0], true));
//! assert!(morph.invariants().is_some_and(|i| i.ends_valid()));
//! // A figure eight at both ends: morphed all the same, with a note.
//! let eight = [(0.0, 0.0), (10.0, 10.0), (10.0, 0.0), (0.0, 10.0)].map(Point::from);
//! let eight = Shape::from_contours(vec![Contour::polygon(&eight)?])?;
//! let morph = pipeline.morph_shapes(&eight, &eight)?;
//! assert_eq!(morph.notes().len(), 1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! This crate is the facade: it re-exports the core and links every bundled stage, so a
//! spec can name any of them.
//!
//! Its root holds what a user of the morphs names, and no more:
//!
//! - the entry points: [`default_pipeline`], [`flubber_pipeline`], [`morph`] and
//!   [`Pipeline`] (read from a spec, or built from stages);
//! - the inputs [`Contour`], [`Shape`], [`FillRule`] and the outputs [`Morph`],
//!   [`ShapeMorph`], [`ShapeAnalysis`], [`ShapeMatching`] (kept to analyse once, or to
//!   match without morphing);
//! - [`Pose`] and [`Placement`], the `contours` parameters a user sets most;
//! - [`Error`] and the errors its variants carry ([`ContourError`], [`ShapeError`],
//!   [`SpecError`], [`Incompatibility`]), which a user matches on;
//! - [`kurbo`] (the points and paths), the bundled stages' crates ([`assign`], [`baseline`],
//!   [`covariance`], [`intrinsic`], [`ipan`], [`linear`], [`simple`], [`skip_dp`]), `svg`
//!   (feature `svg`: files in and out) and [`shapemorph_core`] itself;
//! - three modules for the rest: [`stage`] for authors of stages (the stage traits, the values
//!   they exchange, [`register_stage!`](stage::register_stage) and the list of stage types),
//!   [`spec`] for spec support (the sections' parameters, range checks, default tags, input
//!   limits) and [`numerics`] for the low-level numerics (geometry, moments, smoothing,
//!   the vertex correspondence, similarity fits, simplicity, curves).
//!
//! Everything public in the core is in one of these places, and under
//! `shapemorph::shapemorph_core` as well.
//!
//! ```
//! use shapemorph::{Contour, kurbo::Point};
//! let square = Contour::polygon(&[
//!     Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0), Point::new(0.0, 1.0),
//! ]).unwrap();
//! let diamond = Contour::polygon(&[
//!     Point::new(0.0, -1.0), Point::new(1.0, 0.0), Point::new(0.0, 1.0), Point::new(-1.0, 0.0),
//! ]).unwrap();
//! let morph = shapemorph::default_pipeline().morph(&square, &diamond).unwrap();
//! let halfway = morph.frame(0.5);
//! assert_eq!(halfway.len(), morph.vertex_count());
//! ```

// The root: the entry points (`default_pipeline`, `flubber_pipeline`, `morph`, `Pipeline`),
// the types a user names when morphing, the errors a user matches on, kurbo, the bundled
// stages' crates, `svg`, the core itself, and three modules for the rest (`stage`, `spec`,
// `numerics`). tests/root.rs holds the list: a new root item is a decision, not an accident.

/// The pipeline: one stage of each kind, the spec sections' parameters, and the runs
/// (`analyze_shape`, `match_shapes`, `morph_shapes`, ...).
pub use shapemorph_core::Pipeline;

// The inputs: one contour, a shape of several, and the fill rule that decides the holes.
pub use shapemorph_core::{Contour, FillRule, Shape};

// The outputs: the morph of one contour, of a shape, a shape's analysis and its matching.
pub use shapemorph_core::{Morph, ShapeAnalysis, ShapeMatching, ShapeMorph};

// What a user sets on a pipeline's `contours` most: whether the matching keeps the drawing's
// frame, and how the parts follow the whole.
pub use shapemorph_core::{Placement, Pose};

// The errors: [`Error`] and the ones its variants carry, which a user matches on.
pub use shapemorph_core::{ContourError, Error, Incompatibility, ShapeError, SpecError};

/// The curves crate whose points and paths the API takes and gives.
pub use shapemorph_core::kurbo;

/// The core crate under its own name, for code written against `shapemorph_core` and for its
/// rarely used internals (e.g. the `#[doc(hidden)]` smoothing helpers). It is not called
/// `core`: `use shapemorph::*` would then hide the standard library's `core`.
///
/// ```
/// use shapemorph::*;
/// let (mut x, mut y) = (1, 2);
/// core::mem::swap(&mut x, &mut y); // the standard `core`, not shadowed
/// assert_eq!((x, y), (2, 1));
/// assert_eq!(shapemorph_core::MAX_SEGMENTS, shapemorph::spec::MAX_SEGMENTS);
/// ```
pub use shapemorph_core;

/// For authors of stages: the five stage traits, the values they take and give, the
/// per-contour results of a pipeline's runs, and the list of stage types.
///
/// A stage of one's own implements a trait with `#[typetag::serde(name = "my-crate/my-stage")]`
/// and describes itself with [`register_stage!`](crate::stage::register_stage); its
/// `validate` checks its parameters, with [`spec::check_range`] for the usual bounds. See
/// `examples/custom_stage.rs`.
///
/// ```
/// use shapemorph::stage::{stage_tag, stages, StageKind};
/// let pipeline = shapemorph::default_pipeline();
/// assert_eq!(stage_tag(&pipeline.detector), "ipan");
/// assert!(stages().iter().any(|s| s.kind == StageKind::Detector && s.tag == "ipan"));
/// ```
pub mod stage {
    // The five stage traits, and the type tag of a stage.
    pub use shapemorph_core::{
        ContourAssigner, Descriptor, FeatureDetector, Matcher, PathInterpolator, Tagged,
    };

    // What a detector sees and finds: the dense samples of a contour, and its features.
    pub use shapemorph_core::{
        Feature, FeatureKind, FeaturePoint, Sample, SampleKind, SampledContour,
    };

    // What a descriptor and a matcher exchange: descriptors, cost tables and the matching.
    pub use shapemorph_core::{
        Alignment, CostMatrix, CostTables, CostTablesError, Descriptors, FeaturePair, MatchProblem,
        Matching,
    };

    // What an interpolator gives, and what a contour assigner takes and gives.
    pub use shapemorph_core::{AssignProblem, Assignment, ContourPair, Interpolation};

    // The per-contour results of a pipeline's runs: one contour's analysis (samples,
    // features, descriptors) and one contour pair's matching.
    pub use shapemorph_core::{Analysis, ContourMatching};

    // The list of stage types: what `shapemorph stages` prints and a spec's errors name.
    pub use shapemorph_core::{stage_tag, stages, unlisted_stages, StageInfo, StageKind, UNLISTED};

    /// Lists a stage type for `shapemorph stages` (its kind, tag and one-line summary).
    pub use shapemorph_core::register_stage;
}

/// Spec support: the parameters of a pipeline's sections, the range checks of a stage's
/// `validate`, the default stage tags, the sections a spec may have, and the input limits.
///
/// ```
/// use shapemorph::spec::{check_range, DEFAULT_DETECTOR, SECTIONS};
/// assert_eq!(DEFAULT_DETECTOR, "ipan");
/// assert!(SECTIONS.contains(&"sampling"));
/// assert!(check_range("sigma", 2.0, 0.0, 1.0).is_err());
/// ```
pub mod spec {
    // The parameters of the `sampling`, `contours` and `correspondence` sections, and one
    // pair of the `contours.pairs` overrides.
    pub use shapemorph_core::{ContourParams, CorrespondenceParams, PairOverride, SamplingParams};

    /// The error of a pose that does not read.
    pub use shapemorph_core::ParsePoseError;

    // The range checks a stage's `validate` makes of its parameters.
    pub use shapemorph_core::{check_range, check_range_open_low};

    // The stage tags of an empty spec, and the sections a spec may have.
    pub use shapemorph_core::{
        DEFAULT_ASSIGNER, DEFAULT_DESCRIPTOR, DEFAULT_DETECTOR, DEFAULT_INTERPOLATOR,
        DEFAULT_MATCHER, SECTIONS,
    };

    // The limits of an input: segments of a contour, samples of a sampling.
    pub use shapemorph_core::{MAX_SAMPLES, MAX_SEGMENTS};
}

/// The low-level numerics the stages and morphs are built of: plane geometry, sampling
/// frames, moments, smoothing, the vertex correspondence, similarity fits, frame simplicity,
/// frames as curves, and the core's `morph` and `pose` modules (their constants and fits).
///
/// ```
/// use shapemorph::numerics::{geom, simplicity::is_simple};
/// use shapemorph::kurbo::Point;
/// let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(Point::from);
/// assert_eq!(geom::polygon_area(&square), 1.0);
/// assert!(is_simple(&square, true));
/// ```
pub mod numerics {
    // Plane geometry, data parallelism, smoothing, exact simplicity and frames as curves.
    pub use shapemorph_core::{curves, geom, parallel, simplicity, smoothing};

    // The morph of one contour (its constants, `REACH` and `AT_REST`), and the pose (its
    // similarity fit, `implied_similarity`).
    pub use shapemorph_core::{morph, pose};

    /// Similarity transforms and their least-squares fit.
    pub use shapemorph_core::Similarity;

    // The vertex correspondence of two matched contours.
    pub use shapemorph_core::{correspond, one_to_one, Correspondence, MatchedPair};

    // Length-weighted moments of a polyline, and the normalising frame of a sampling.
    pub use shapemorph_core::{Covariance, Moments, NormalFrame, PolylineMoments};

    // Polygons as kurbo paths, and the accuracy of arc lengths.
    pub use shapemorph_core::{polygon_path, ARCLEN_ACCURACY};

    // The smoothing helpers, also in [`smoothing`].
    #[doc(hidden)]
    pub use shapemorph_core::{
        next_sample, smooth_dense, smooth_marked, smooth_points, smooth_with_grid, SmoothedGrid,
    };
}

/// Contour assigners for shapes of several contours: `procrustes` (default) and `index`.
#[doc(inline)]
pub use shapemorph_assign as assign;
/// Baseline stages: what today's tools do (flubber's method).
#[doc(inline)]
pub use shapemorph_baseline as baseline;
/// The covariance descriptor and its costs (paper §2.1-§3.2).
#[doc(inline)]
pub use shapemorph_covariance as covariance;
/// Sederberg's intrinsic interpolation (paper §4).
#[doc(inline)]
pub use shapemorph_intrinsic as intrinsic;
/// The IPAN99 feature detector (paper §2).
#[doc(inline)]
pub use shapemorph_ipan as ipan;
/// Per-vertex linear interpolation.
#[doc(inline)]
pub use shapemorph_linear as linear;
/// Intrinsic interpolation whose frames never cross themselves (`"simple"`).
#[doc(inline)]
pub use shapemorph_simple as simple;
/// The skip dynamic program (paper §3.3-§3.5).
#[doc(inline)]
pub use shapemorph_skip_dp as skip_dp;
/// SVG and JSON point lists in, and the outputs (animated SVG, one SVG per frame, an HTML
/// preview, JSON frames, Lottie, plots) out: feature `svg`, on by default.
///
/// ```
/// use shapemorph::svg::{animated_svg, read_svg, Frames, WriteOptions};
///
/// // Every filled element and subpath is a contour (transforms applied); the hole of the
/// // ring runs against its outline under the non-zero rule.
/// let ring = br#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">
///   <path d="M10 50A40 40 0 1 0 90 50A40 40 0 1 0 10 50Z M30 50A20 20 0 1 1 70 50A20 20 0 1 1 30 50Z"/>
/// </svg>"#;
/// let square = br#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">
///   <rect x="20" y="20" width="60" height="60" fill="teal"/>
/// </svg>"#;
/// let (source, target) = (read_svg(ring)?.shape()?, read_svg(square)?.shape()?);
/// assert_eq!((source.len(), target.len()), (2, 1));
/// let morph = shapemorph::default_pipeline().morph_shapes(&source, &target)?;
///
/// let closed = (0..morph.contour_count()).map(|k| morph.is_closed(k)).collect();
/// let frames = Frames::uniform(30, closed, morph.fill_rule(), |t| morph.frame(t));
/// let svg = animated_svg(&frames, &WriteOptions::default());
/// assert!(svg.starts_with("<?xml") && svg.contains("<animate"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[cfg(feature = "svg")]
#[doc(inline)]
pub use shapemorph_svg as svg;

/// The paper's pipeline with its default parameters: `"ipan"`, `"covariance"`, `"skip-dp"`,
/// `"intrinsic"`. The same as an empty spec.
#[must_use]
pub fn default_pipeline() -> Pipeline {
    Pipeline::new(
        ipan::Ipan::default(),
        covariance::CovarianceDescriptor::default(),
        skip_dp::SkipDp::default(),
        intrinsic::Intrinsic::default(),
        assign::Procrustes::default(),
    )
}

/// flubber's method as a pipeline: every sample a feature, centred positions, the best cyclic
/// offset, linear blending; for shapes of several contours, contour `k` with contour `k`
/// (`interpolateAll`), each contour placed by its own blend, no priors.
#[must_use]
pub fn flubber_pipeline() -> Pipeline {
    let mut p = Pipeline::new(
        baseline::EverySample::default(),
        baseline::Position::default(),
        baseline::CyclicOffset::default(),
        linear::Linear::default(),
        assign::Index::default(),
    );
    p.contours.placement = Placement::Independent;
    p.contours.position_prior = 0.0;
    p.contours.anchor_prior = 0.0;
    p
}

/// Morphs `source` into `target` with the default pipeline.
pub fn morph(source: &Contour, target: &Contour) -> Result<Morph, Error> {
    default_pipeline().morph(source, target)
}

/// The README's code examples, compiled and run as doc tests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

//! The pipeline: sampling parameters, one stage of each kind, and the runs that analyse,
//! match and morph contours (the runs of shapes are in [`crate::shapes`]).

use std::sync::Arc;

use serde::Serialize;

use crate::analysis::{Analysis, ShapeAnalysis};
use crate::assign::ContourAssigner;
use crate::contour::{same_kind, Contour};
use crate::correspondence::{correspond, CorrespondenceParams};
use crate::error::{Error, SpecError};
use crate::morph::Morph;
use crate::pose::Pose;
use crate::registry::StageKind;
use crate::sampling::{SampledContour, SamplingParams};
use crate::shape::Shape;
use crate::shape_morph::ContourParams;
use crate::stage::{
    Alignment, CostTables, Descriptor, Descriptors, Feature, FeatureDetector, MatchProblem,
    Matcher, Matching, PathInterpolator,
};
use crate::stage_checks::{
    by_stage, check_costs, check_descriptors, check_features, check_interpolation, check_matching,
};

pub(crate) mod keep;

/// Type tag of the default feature detector (IPAN99, paper §2).
pub const DEFAULT_DETECTOR: &str = "ipan";
/// Type tag of the default descriptor (covariance descriptors, paper §2.1-§3.2).
pub const DEFAULT_DESCRIPTOR: &str = "covariance";
/// Type tag of the default matcher (the skip dynamic program, paper §3.3-§3.5).
pub const DEFAULT_MATCHER: &str = "skip-dp";
/// Type tag of the default interpolator (Sederberg's intrinsic interpolation, paper §4).
pub const DEFAULT_INTERPOLATOR: &str = "intrinsic";
/// Type tag of the default contour assigner (pairing in a common similarity frame).
pub const DEFAULT_ASSIGNER: &str = "procrustes";

/// The sections a spec may have.
pub const SECTIONS: [&str; 8] = [
    "sampling",
    "detector",
    "descriptor",
    "matcher",
    "correspondence",
    "interpolator",
    "assigner",
    "contours",
];

/// A morphing pipeline: sampling, one stage of each kind, the correspondence parameters and
/// the contour parameters of shapes. It serializes to the spec format (TOML or JSON), stages
/// named by type tag, and deserializes from it (a partial spec fills the defaults, as
/// [`Pipeline::from_value`]). Stages are read-only once built and shared behind `Arc`, so a
/// clone is cheap and a pipeline can be used from many threads at once.
#[derive(Clone, Debug, Serialize)]
pub struct Pipeline {
    /// `keep` (default): the two inputs are drawn in one frame, and the morph turns, scales
    /// and moves them only as far as their features ask; `free`: the paper's matching under
    /// any rotation, scale and position (see [`Pose`]).
    pub pose: Pose,
    /// Dense semi-uniform sampling.
    pub sampling: SamplingParams,
    /// Feature points among the samples.
    pub detector: Arc<dyn FeatureDetector>,
    /// Per-feature descriptors and the cost tables.
    pub descriptor: Arc<dyn Descriptor>,
    /// Feature correspondence.
    pub matcher: Arc<dyn Matcher>,
    /// Vertex correspondence from feature pairs.
    pub correspondence: CorrespondenceParams,
    /// In-between shapes.
    pub interpolator: Arc<dyn PathInterpolator>,
    /// Which contour of a shape becomes which contour of the other.
    pub assigner: Arc<dyn ContourAssigner>,
    /// The user's fixed contour pairs and how contours are placed.
    pub contours: ContourParams,
}

impl Pipeline {
    /// A pipeline of the given stages with default sampling, correspondence and contour
    /// parameters.
    pub fn new(
        detector: impl FeatureDetector + 'static,
        descriptor: impl Descriptor + 'static,
        matcher: impl Matcher + 'static,
        interpolator: impl PathInterpolator + 'static,
        assigner: impl ContourAssigner + 'static,
    ) -> Pipeline {
        Pipeline {
            pose: Pose::default(),
            sampling: SamplingParams::default(),
            detector: Arc::new(detector),
            descriptor: Arc::new(descriptor),
            matcher: Arc::new(matcher),
            correspondence: CorrespondenceParams::default(),
            interpolator: Arc::new(interpolator),
            assigner: Arc::new(assigner),
            contours: ContourParams::default(),
        }
    }

    /// The spec as TOML.
    pub fn to_toml(&self) -> Result<String, Error> {
        toml::to_string(self)
            .map_err(|e| Error::Internal(format!("spec does not serialize to TOML: {e}")))
    }

    /// The spec as pretty JSON.
    pub fn to_json(&self) -> Result<String, Error> {
        serde_json::to_string_pretty(self)
            .map_err(|e| Error::Internal(format!("spec does not serialize to JSON: {e}")))
    }

    /// Checks every parameter; the error names the field (`detector.d_max`).
    pub fn validate(&self) -> Result<(), SpecError> {
        self.sampling
            .validate()
            .map_err(|e| e.in_section("sampling"))?;
        let stages: [(StageKind, Result<(), SpecError>); 5] = [
            (StageKind::Detector, self.detector.validate()),
            (StageKind::Descriptor, self.descriptor.validate()),
            (StageKind::Matcher, self.matcher.validate()),
            (StageKind::Interpolator, self.interpolator.validate()),
            (StageKind::Assigner, self.assigner.validate()),
        ];
        for (kind, r) in stages {
            r.map_err(|e| e.in_section(kind.section()))?;
        }
        self.correspondence
            .validate()
            .map_err(|e| e.in_section("correspondence"))?;
        self.contours
            .validate()
            .map_err(|e| e.in_section("contours"))?;
        Ok(())
    }

    /// Samples a contour, finds its features and describes them.
    pub fn analyze(&self, contour: &Contour) -> Result<Analysis, Error> {
        self.validate()?;
        self.analyze_valid(contour)
    }

    pub(crate) fn analyze_valid(&self, contour: &Contour) -> Result<Analysis, Error> {
        let sampled = SampledContour::new(contour, &self.sampling)?;
        let features = by_stage(&*self.detector, self.detector.detect(&sampled))?;
        check_features(&features, &sampled, &*self.detector)?;
        let descriptors = self.describe(&sampled, &features)?;
        Ok(Analysis {
            contour: contour.clone(),
            sampled,
            features,
            descriptors,
        })
    }

    /// Analyses every contour of a shape.
    pub fn analyze_shape(&self, shape: &Shape) -> Result<ShapeAnalysis, Error> {
        self.validate()?;
        let contours = shape
            .contours()
            .iter()
            .enumerate()
            .map(|(index, c)| {
                self.analyze_valid(c).map_err(|e| match e {
                    Error::Contour(error) => {
                        Error::Shape(crate::error::ShapeError::Contour { index, error })
                    }
                    other => other,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(ShapeAnalysis::new(shape.clone(), contours))
    }

    /// Matches the features of two analysed contours, under the pipeline's [`Pose`]: with
    /// `free` the matcher's best alignment under any rotation and scale; with `keep` the
    /// alignment whose cost plus the motion it implies is least (see
    /// [`Pipeline::match_kept`]).
    pub fn match_analyses(&self, source: &Analysis, target: &Analysis) -> Result<Matching, Error> {
        match self.pose {
            Pose::Free => self.match_free(source, target),
            Pose::Keep => self.match_kept(source, target),
        }
    }

    /// The matcher's own answer: the best alignment under any rotation, scale and position.
    pub(crate) fn match_free(
        &self,
        source: &Analysis,
        target: &Analysis,
    ) -> Result<Matching, Error> {
        self.match_tables(source, target, &|_, _| {})
    }

    /// Matches with the cost tables changed by `adjust` (told whether the target runs
    /// backwards) before the matcher sees them.
    pub(crate) fn match_tables(
        &self,
        source: &Analysis,
        target: &Analysis,
        adjust: &dyn Fn(&mut CostTables, bool),
    ) -> Result<Matching, Error> {
        let closed = source.sampled.is_closed();
        same_kind(closed, target.sampled.is_closed())?;
        let (ns, nt) = (source.features.len(), target.features.len());
        let mut forward = self.costs(&source.descriptors, &target.descriptors, ns, nt)?;
        adjust(&mut forward, false);
        let reversed_tables = if closed {
            None
        } else {
            let d = &*self.descriptor;
            let rev = by_stage(d, d.reversed(&target.descriptors))?;
            check_descriptors(&rev, nt, d, "reversed")?;
            let mut t = self.costs(&source.descriptors, &rev, ns, nt)?;
            adjust(&mut t, true);
            Some(t)
        };
        let problem = MatchProblem {
            closed,
            forward: &forward,
            reversed: reversed_tables.as_ref(),
        };
        let m = by_stage(&*self.matcher, self.matcher.match_features(&problem))?;
        check_matching(&m, ns, nt, closed, &*self.matcher)?;
        Ok(m)
    }

    /// The descriptor's rows for `features`, checked.
    pub(crate) fn describe(
        &self,
        sampled: &SampledContour,
        features: &[Feature],
    ) -> Result<Descriptors, Error> {
        let d = &*self.descriptor;
        let descriptors = by_stage(d, d.describe(sampled, features))?;
        check_descriptors(&descriptors, features.len(), d, "described")?;
        Ok(descriptors)
    }

    /// The descriptor's cost tables for `ns` source and `nt` target features, checked.
    fn costs(
        &self,
        source: &Descriptors,
        target: &Descriptors,
        ns: usize,
        nt: usize,
    ) -> Result<CostTables, Error> {
        let d = &*self.descriptor;
        let t = by_stage(d, d.costs(source, target))?;
        check_costs(&t, ns, nt, d)?;
        Ok(t)
    }

    /// Analyses both contours, matches them, builds the vertex correspondence and prepares the
    /// interpolation.
    pub fn morph(&self, source: &Contour, target: &Contour) -> Result<Morph, Error> {
        // Before any analysis: a mismatch is known from the inputs alone.
        same_kind(source.is_closed(), target.is_closed())?;
        let a = self.analyze(source)?;
        let b = self.analyze(target)?;
        let matching = self.match_analyses(&a, &b)?;
        self.morph_matched(a, b, matching)
    }

    /// The morph of two analysed contours (analyses made by this pipeline's sampling,
    /// detector and descriptor): one source analysed once can morph into many targets.
    pub fn morph_analyses(&self, source: &Analysis, target: &Analysis) -> Result<Morph, Error> {
        self.validate()?;
        let matching = self.match_analyses(source, target)?;
        self.morph_matched(source.clone(), target.clone(), matching)
    }

    /// The correspondence and the prepared interpolation of two matched analyses.
    pub(crate) fn morph_matched(
        &self,
        a: Analysis,
        b: Analysis,
        matching: Matching,
    ) -> Result<Morph, Error> {
        self.morph_turning(a, b, matching, None)
    }

    /// As `morph_matched`, the interpolation told the turn to take when one is given.
    pub(crate) fn morph_turning(
        &self,
        a: Analysis,
        b: Analysis,
        matching: Matching,
        turn: Option<f64>,
    ) -> Result<Morph, Error> {
        let su = crate::pose::feature_positions(&a);
        let tu = crate::pose::feature_positions(&b);
        let reversed = matches!(matching.alignment, Alignment::Open { reversed: true });
        let correspondence = correspond(
            &a.contour,
            &b.contour,
            &su,
            &tu,
            &matching.pairs,
            reversed,
            &self.correspondence,
        )?;
        let correspondence = correspondence.starting_at_source_start();
        let interpolation = match turn {
            Some(t) => self.interpolator.prepare_turning(
                &correspondence.source,
                &correspondence.target,
                correspondence.closed,
                t,
            ),
            None => self.interpolator.prepare(
                &correspondence.source,
                &correspondence.target,
                correspondence.closed,
            ),
        };
        let interpolation = by_stage(&*self.interpolator, interpolation)?;
        check_interpolation(
            &*interpolation,
            correspondence.source.len(),
            &*self.interpolator,
        )?;
        let morph = Morph::from_parts(a, b, matching, correspondence, interpolation);
        Ok(match self.pose {
            Pose::Keep => morph.with_blended_area().with_limited_reach(),
            Pose::Free => morph,
        })
    }
}

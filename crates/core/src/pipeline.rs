//! The pipeline: sampling parameters, one stage of each kind, and the runs that analyse,
//! match and morph contours and shapes.

use std::sync::Arc;

use serde::Serialize;

use crate::analysis::{Analysis, ShapeAnalysis};
use crate::assign::{check_assignment, AssignProblem, Assignment, ContourAssigner, ContourPair};
use crate::contour::{same_kind, Contour};
use crate::correspondence::{correspond, CorrespondenceParams};
use crate::error::{Error, SpecError};
use crate::morph::Morph;
use crate::pose::{self, Pose};
use crate::registry::StageKind;
use crate::sampling::{SampledContour, SamplingParams};
use crate::shape::Shape;
use crate::shape_matching::{ContourMatching, ShapeMatching};
use crate::shape_morph::{anchor_part, ContourParams, Placement, ShapeMorph};
use crate::similarity::Similarity;
use crate::stage::{
    stage_tag, Alignment, CostTables, Descriptor, Descriptors, Feature, FeatureDetector,
    FeatureKind, MatchProblem, Matcher, Matching, PathInterpolator,
};
use crate::stage_checks::{
    by_stage, check_costs, check_descriptors, check_features, check_interpolation, check_matching,
};

/// One contour pair of two shapes, as [`Pipeline::pair_shapes`] leaves it: morphed, or only
/// matched.
enum Built {
    Morph(Box<Morph>),
    Matched(Box<ContourMatching>),
}

/// Both shapes' analyses, the contour assignment and every pair, in frame order.
type PairedShapes = (ShapeAnalysis, ShapeAnalysis, Assignment, Vec<Option<Built>>);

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

    fn analyze_valid(&self, contour: &Contour) -> Result<Analysis, Error> {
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
    fn match_free(&self, source: &Analysis, target: &Analysis) -> Result<Matching, Error> {
        self.match_tables(source, target, &|_, _| {})
    }

    /// The matching of two contours drawn in one frame ([`Pose::Keep`]): the matcher's own
    /// best alignment, the alignments it finds with a position prior in the upright frame
    /// (no turn; the two contours' box centres and size ratio) at the weights
    /// [`KEEP_PRIORS`], and for closed contours the features paired along the cyclic offset
    /// that lays the two outlines nearest each other in that frame (flubber's alignment), each
    /// scored by its descriptors' cost (pairs' similarity and discards, as the skip DP counts
    /// them at `λ = 1`) plus [`KEEP_WEIGHT`] times the
    /// motion it implies ([`pose::motion_penalty`] of [`pose::implied_similarity`]) in units
    /// of the cost of discarding every feature of both contours (half their discard costs'
    /// sum); the least score wins, ties to the matcher's own. When the matcher's own
    /// alignment already implies next to no motion (below [`KEEP_AT_REST`]) it is taken
    /// as it is, without the other runs.
    pub fn match_kept(&self, source: &Analysis, target: &Analysis) -> Result<Matching, Error> {
        let m0 = self.match_free(source, target)?;
        let ratio = target.contour.size() / source.contour.size();
        let penalty = |m: &Matching| {
            pose::implied_similarity(source, target, m).map(|f| pose::motion_penalty(&f, ratio))
        };
        let Some(p0) = penalty(&m0) else {
            return Ok(m0);
        };
        let upright = upright_frame(source, target);
        if p0 <= KEEP_AT_REST || !upright.is_finite() {
            return Ok(m0);
        }
        let tables = self
            .descriptor
            .costs(&source.descriptors, &target.descriptors)?;
        check_costs(
            &tables,
            source.features.len(),
            target.features.len(),
            &*self.descriptor,
        )?;
        let whole = 0.5
            * (tables.discard_source.iter().sum::<f64>()
                + tables.discard_target.iter().sum::<f64>());
        let unit = if whole.is_finite() && whole > 0.0 {
            KEEP_WEIGHT * whole
        } else {
            KEEP_WEIGHT
        };
        let score = |m: &Matching, p: f64| pose::descriptor_cost(m, &tables) + unit * p;
        let mut best_score = score(&m0, p0);
        let mut best = m0;
        let mut consider = |m: Matching| {
            if let Some(p) = penalty(&m) {
                let s = score(&m, p);
                if s < best_score * (1.0 - 1e-9) {
                    best_score = s;
                    best = m;
                }
            }
        };
        for w in KEEP_PRIORS {
            consider(self.match_with_prior(source, target, &upright, w)?.0);
        }
        // Built here, in range by construction (not the matcher's answer).
        if let Some(m) = pose::offset_matching(source, target, &upright, &tables) {
            consider(m);
        }
        Ok(best)
    }

    /// Matches with the cost tables changed by `adjust` (told whether the target runs
    /// backwards) before the matcher sees them.
    fn match_tables(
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
    fn describe(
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
    fn morph_turning(
        &self,
        a: Analysis,
        b: Analysis,
        matching: Matching,
        turn: Option<f64>,
    ) -> Result<Morph, Error> {
        let su: Vec<f64> = a
            .features
            .iter()
            .map(|f| a.sampled.samples()[f.index].u)
            .collect();
        let tu: Vec<f64> = b
            .features
            .iter()
            .map(|f| b.sampled.samples()[f.index].u)
            .collect();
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
            Pose::Keep => morph.with_blended_area(),
            Pose::Free => morph,
        })
    }

    /// Which contour of `source` becomes which contour of `target`: the assigner's answer,
    /// checked, with the user's fixed pairs honoured, in frame order.
    pub fn assign(
        &self,
        source: &ShapeAnalysis,
        target: &ShapeAnalysis,
    ) -> Result<Assignment, Error> {
        self.validate()?;
        self.assign_keeping(source, target).map(|(a, _)| a)
    }

    fn assign_keeping(
        &self,
        source: &ShapeAnalysis,
        target: &ShapeAnalysis,
    ) -> Result<(Assignment, Matchings), Error> {
        self.contours.pairs.check(source.len(), target.len())?;
        for &(i, j) in self.contours.pairs.entries() {
            if let (Some(i), Some(j)) = (i, j) {
                let (a, b) = (
                    source.shape().contour(i).is_closed(),
                    target.shape().contour(j).is_closed(),
                );
                if a != b {
                    return Err(Error::Incompatible(crate::Incompatibility::FixedPair {
                        source: i,
                        target: j,
                        source_closed: a,
                    }));
                }
            }
        }
        let multi = source.len() > 1 || target.len() > 1;
        let matcher = |a: &Analysis, b: &Analysis| {
            if multi && self.pose == Pose::Free {
                self.match_least_turn(a, b)
            } else {
                self.match_analyses(a, b)
            }
        };
        let problem =
            AssignProblem::new(source, target, &self.contours.pairs, &matcher).with_pose(self.pose);
        let mut assignment = by_stage(&*self.assigner, self.assigner.assign(&problem))?;
        check_assignment(
            &mut assignment,
            &problem,
            stage_tag(&*self.assigner).to_owned(),
        )?;
        Ok((assignment, problem.into_matchings()))
    }

    /// Analyses both shapes, pairs their contours, morphs every pair and prepares the
    /// placement of the parts. Shapes of one contour each give the same frames as
    /// [`Pipeline::morph`].
    pub fn morph_shapes(&self, source: &Shape, target: &Shape) -> Result<ShapeMorph, Error> {
        let a = self.analyze_shape(source)?;
        let b = self.analyze_shape(target)?;
        self.morph_shape_analyses_valid(a, b)
    }

    /// The morph of two analysed shapes (see [`Pipeline::morph_shapes`]).
    pub fn morph_shape_analyses(
        &self,
        source: &ShapeAnalysis,
        target: &ShapeAnalysis,
    ) -> Result<ShapeMorph, Error> {
        self.validate()?;
        self.morph_shape_analyses_valid(source.clone(), target.clone())
    }

    fn morph_shape_analyses_valid(
        &self,
        a: ShapeAnalysis,
        b: ShapeAnalysis,
    ) -> Result<ShapeMorph, Error> {
        let (a, b) = crate::open_closed::cut_to_match(self, a, b)?;
        let (a, b, assignment, built) = self.pair_shapes(a, b, true)?;
        let morphs = built
            .into_iter()
            .map(|part| match part {
                None => Ok(None),
                Some(Built::Morph(m)) => Ok(Some(*m)),
                Some(Built::Matched(_)) => Err(Error::Internal(
                    "a contour pair matched but not morphed".to_owned(),
                )),
            })
            .collect::<Result<Vec<_>, Error>>()?;
        ShapeMorph::new(
            a,
            b,
            assignment,
            morphs,
            &self.contours,
            &self.correspondence,
            self.pose,
        )
    }

    /// Analyses both shapes, pairs their contours and matches the features of every pair,
    /// without the vertex correspondences and interpolations a morph adds: what
    /// `shapemorph match` reports. The pairs and matchings are those of
    /// [`Pipeline::morph_shapes`] (on shapes of several contours, the pairs matched before the
    /// last are still morphed: their fitted frames and turns guide the pairs after them).
    /// What only a morph needs is no error here: where the vertex correspondence or the
    /// interpolation of a pair fails (the intrinsic interpolator refuses polygons whose size
    /// overflows double precision, say), `morph_shapes` fails and this still matches that
    /// pair, the pairs after it then matched without its guidance.
    /// The `shapemorph` facade's crate docs show two stars matched.
    pub fn match_shapes(&self, source: &Shape, target: &Shape) -> Result<ShapeMatching, Error> {
        let a = self.analyze_shape(source)?;
        let b = self.analyze_shape(target)?;
        self.match_shape_analyses_valid(a, b)
    }

    /// The matching of two analysed shapes (see [`Pipeline::match_shapes`]).
    pub fn match_shape_analyses(
        &self,
        source: &ShapeAnalysis,
        target: &ShapeAnalysis,
    ) -> Result<ShapeMatching, Error> {
        self.validate()?;
        self.match_shape_analyses_valid(source.clone(), target.clone())
    }

    fn match_shape_analyses_valid(
        &self,
        a: ShapeAnalysis,
        b: ShapeAnalysis,
    ) -> Result<ShapeMatching, Error> {
        let (a, b) = crate::open_closed::cut_to_match(self, a, b)?;
        let (a, b, assignment, built) = self.pair_shapes(a, b, false)?;
        let parts = built
            .into_iter()
            .map(|part| {
                part.map(|p| match p {
                    // The correspondence's pairs are the one-to-one pairs of this matching.
                    Built::Morph(m) => ContourMatching::new(
                        m.source().clone(),
                        m.target().clone(),
                        m.matching().clone(),
                    ),
                    Built::Matched(c) => *c,
                })
            })
            .collect();
        Ok(ShapeMatching::new(a, b, assignment, parts))
    }

    /// The contour assignment of two shapes and every pair's morph, in frame order (`None`
    /// for a contour that appears or vanishes); with `morph_last` false the last pair
    /// matched (the only one of two single contours) is matched only, no morph built.
    fn pair_shapes(
        &self,
        a: ShapeAnalysis,
        b: ShapeAnalysis,
        morph_last: bool,
    ) -> Result<PairedShapes, Error> {
        // Nothing can pair when every contour of one shape is closed and every contour of the
        // other open: that is an incompatibility, as for two contours.
        let kinds = |s: &ShapeAnalysis| {
            let closed = s
                .shape()
                .contours()
                .iter()
                .filter(|c| c.is_closed())
                .count();
            (closed > 0, closed < s.len())
        };
        let ((a_closed, a_open), (b_closed, b_open)) = (kinds(&a), kinds(&b));
        if !((a_closed && b_closed) || (a_open && b_open)) {
            same_kind(a_closed, b_closed)?;
        }
        let (assignment, mut matchings) = self.assign_keeping(&a, &b)?;
        let n = assignment.pairs.len();
        let paired: Vec<bool> = assignment
            .pairs
            .iter()
            .map(ContourPair::is_paired)
            .collect();
        let anchor = anchor_part(&assignment, a.shape(), &paired);
        // Shapes of several contours: each pair after the anchor is matched with a prior on
        // position in the frame of its reference (its parent's pair, else the whole), and
        // turns on the branch nearest its reference's turn; so round eyes do not spin and
        // the halves of a 180° turn go the same way round.
        let multi = a.len() > 1 || b.len() > 1;
        let follow = self.contours.placement == Placement::Follow;
        let mut order: Vec<usize> = (0..n).filter(|&k| paired[k]).collect();
        order.sort_by_key(|&k| {
            (
                Some(k) != anchor,
                assignment.pairs[k].source.map_or(0, |i| a.shape().depth(i)),
                k,
            )
        });
        let part_of_source = |i: usize| assignment.pairs.iter().position(|p| p.source == Some(i));
        // The common frame refined on the outlines of every pair, when the two shapes lie
        // over each other (see `registration`).
        let prior = self.contours.position_prior;
        let overlaid = if multi && prior > 0.0 {
            let pairs: Vec<(&SampledContour, &SampledContour)> = order
                .iter()
                .filter_map(|&k| {
                    let p = &assignment.pairs[k];
                    Some((&a.contour(p.source?).sampled, &b.contour(p.target?).sampled))
                })
                .collect();
            crate::registration::refine(&pairs, assignment.transform, self.pose == Pose::Free)
        } else {
            None
        };
        let mut morphs: Vec<Option<Built>> = (0..n).map(|_| None).collect();
        let mut fits: Vec<Option<Similarity>> = vec![None; n];
        let mut turns: Vec<Option<f64>> = vec![None; n];
        for &k in &order {
            let (Some(i), Some(j)) = (assignment.pairs[k].source, assignment.pairs[k].target)
            else {
                continue;
            };
            let reference = a
                .shape()
                .parent(i)
                .and_then(part_of_source)
                .filter(|&q| morphs[q].is_some())
                .or(anchor.filter(|&q| q != k && morphs[q].is_some()));
            // A hole is placed in its parent's fitted frame; any other part in the refined
            // common frame where the shapes lie over each other, else in the anchor's.
            let frame = a
                .shape()
                .parent(i)
                .and_then(part_of_source)
                .and_then(|q| fits[q])
                .or(overlaid)
                .or(reference.and_then(|q| fits[q]))
                .unwrap_or(assignment.transform);
            let mut anchored = None;
            // Drawn in one frame, a part that is the very same contour at both ends (the dot
            // of an i into the dot of a j) is matched with itself, and stays where it is.
            let same = self.pose == Pose::Keep && a.contour(i).contour == b.contour(j).contour;
            let m = if same {
                self.match_free(a.contour(i), b.contour(j))?
            } else if multi && prior > 0.0 && (Some(k) != anchor || overlaid.is_some()) {
                let local = local_frame(&frame, a.contour(i), b.contour(j));
                let t = self.anchored_target(a.contour(i), b.contour(j), &local)?;
                let m = self
                    .match_with_prior(
                        a.contour(i),
                        t.as_ref().unwrap_or(b.contour(j)),
                        &local,
                        prior,
                    )?
                    .0;
                anchored = t;
                m
            } else {
                match matchings.remove(&(i, j)) {
                    Some(m) => m,
                    None if multi && self.pose == Pose::Free => {
                        self.match_least_turn(a.contour(i), b.contour(j))?
                    }
                    None => self.match_analyses(a.contour(i), b.contour(j))?,
                }
            };
            let turn = match reference.and_then(|q| turns[q]) {
                Some(t) if multi && follow => Some(t),
                _ => None,
            };
            let target = anchored.unwrap_or_else(|| b.contour(j).clone());
            let last = Some(&k) == order.last();
            if last && !morph_last {
                morphs[k] = Some(Built::Matched(Box::new(ContourMatching::new(
                    a.contour(i).clone(),
                    target,
                    m,
                ))));
                continue;
            }
            // Matching only: a pair whose morph fails (its vertex correspondence or its
            // interpolation refuses the two contours) is still matched, and the pairs after it
            // go without its guidance.
            let kept = (!morph_last).then(|| (m.clone(), target.clone()));
            let morph = match self.morph_turning(a.contour(i).clone(), target, m, turn) {
                Ok(morph) => morph,
                Err(e) => {
                    let Some((m, target)) = kept else {
                        return Err(e);
                    };
                    morphs[k] = Some(Built::Matched(Box::new(ContourMatching::new(
                        a.contour(i).clone(),
                        target,
                        m,
                    ))));
                    continue;
                }
            };
            // The fit and the turn only guide the pairs after this one: the last pair (the
            // only one of two single contours) skips them, and their two frames.
            if last {
                morphs[k] = Some(Built::Morph(Box::new(morph)));
                continue;
            }
            let c = morph.correspondence();
            fits[k] = Similarity::fit(&c.source, &c.target);
            turns[k] = match turn {
                Some(t) => fits[k].map(|f| unwrap_near(f.rotation, t)),
                // The turn the interpolator took, on the branch of its frame at t = 1/2.
                None => {
                    let half = Similarity::fit(&morph.frame(0.0), &morph.frame(0.5));
                    match (fits[k], half) {
                        (Some(f), Some(h)) => Some(unwrap_near(f.rotation, 2.0 * h.rotation)),
                        (Some(f), None) => Some(f.rotation),
                        _ => None,
                    }
                }
            };
            morphs[k] = Some(Built::Morph(Box::new(morph)));
        }
        Ok((a, b, assignment, morphs))
    }

    /// The matching of two contours with `weight` times the distance of every feature pair
    /// in the common frame `frame` (source mapped onto target, per target perimeter, over the
    /// larger feature count) added to its similarity cost (a quarter of that for two
    /// corners), and the sum of the prior over the pairs it chose. The matching reports the
    /// descriptors' own costs (the prior taken out of every pair and of the total).
    fn match_with_prior(
        &self,
        source: &Analysis,
        target: &Analysis,
        frame: &Similarity,
        weight: f64,
    ) -> Result<(Matching, f64), Error> {
        let prior = Prior::new(source, target, frame, weight);
        let add = |t: &mut CostTables, reversed: bool| {
            let n = prior.tp.len();
            let cols = t.similarity.cols;
            for r in 0..prior.sp.len() {
                for c in 0..cols {
                    let j = if reversed { n - 1 - c } else { c };
                    t.similarity.data[r * cols + c] += prior.cost(r, j);
                }
            }
        };
        let mut m = self.match_tables(source, target, &add)?;
        // Report the descriptors' own costs: the prior chose the pairs, it is no `SimCost`.
        let mut sum = 0.0;
        for p in &mut m.pairs {
            let c = prior.cost(p.source, p.target);
            sum += c;
            p.cost = (p.cost - c).max(0.0);
        }
        m.cost = (m.cost - sum).max(0.0);
        Ok((m, sum))
    }

    /// The target's analysis with its virtual features moved to where the source's fall:
    /// every virtual feature of `source` mapped by `frame` (source onto target) onto the
    /// target's nearest sample, the target's corners and ends kept, and the target's own
    /// virtual features kept only where no mapped one comes within [`ANCHOR_GAP`] of them;
    /// the descriptors computed afresh. Virtual features carry no shape (they subdivide
    /// smooth arcs, and on a round part they fall wherever the samples put the farthest
    /// pair), so a round eye or dot is otherwise matched at an arbitrary turn; placed
    /// through the common frame, its points go where the whole shape takes them. `None`
    /// when no source virtual feature lands within [`ANCHOR_REACH`] of the target (the
    /// frame does not lay the two contours over each other) or nothing would change.
    fn anchored_target(
        &self,
        source: &Analysis,
        target: &Analysis,
        frame: &Similarity,
    ) -> Result<Option<Analysis>, Error> {
        let ts = &target.sampled;
        let n = ts.len();
        if n == 0 || !frame.is_finite() {
            return Ok(None);
        }
        let pts: Vec<kurbo::Point> = (0..n).map(|k| ts.input_point(k)).collect();
        let reach = ANCHOR_REACH * target.contour.perimeter();
        let mut mapped: Vec<usize> = Vec::new();
        for (k, f) in source.features.iter().enumerate() {
            if f.kind != FeatureKind::Virtual {
                continue;
            }
            let p = frame.apply(source.feature_point(k).point);
            let nearest = pts
                .iter()
                .enumerate()
                .map(|(q, t)| (q, (*t - p).hypot2()))
                .min_by(|x, y| x.1.total_cmp(&y.1));
            if let Some((q, d2)) = nearest {
                if d2.sqrt() <= reach {
                    mapped.push(q);
                }
            }
        }
        if mapped.is_empty() {
            return Ok(None);
        }
        let far =
            |q: usize, from: &[usize]| from.iter().all(|&m| ts.arc_distance(q, m) > ANCHOR_GAP);
        let mut features: Vec<Feature> = target
            .features
            .iter()
            .filter(|f| f.kind != FeatureKind::Virtual)
            .copied()
            .collect();
        let fixed: Vec<usize> = features.iter().map(|f| f.index).collect();
        for &q in &mapped {
            if far(q, &fixed) {
                features.push(Feature {
                    index: q,
                    kind: FeatureKind::Virtual,
                    strength: 0.0,
                });
            }
        }
        features.sort_by_key(|f| f.index);
        features.dedup_by_key(|f| f.index);
        if features.len() < 2 || features == target.features {
            return Ok(None);
        }
        check_features(&features, ts, &*self.detector)?;
        let descriptors = self.describe(ts, &features)?;
        Ok(Some(Analysis {
            contour: target.contour.clone(),
            sampled: target.sampled.clone(),
            features,
            descriptors,
        }))
    }

    /// The pipeline's matching of two contours of shapes: where another alignment that
    /// turns less (in the frame of the two contours' box centres and sizes, without
    /// rotation) costs at most [`TURN_TIE`] more by the descriptors alone, that one. An
    /// outline its descriptors cannot orient (an O, a ring) then turns the least; any other
    /// keeps the paper's rotation-free match. Off when `contours.anchor_prior` is 0.
    fn match_least_turn(&self, source: &Analysis, target: &Analysis) -> Result<Matching, Error> {
        let m0 = self.match_free(source, target)?;
        let w = self.contours.anchor_prior;
        let plain = upright_frame(source, target);
        if w <= 0.0 || !plain.is_finite() {
            return Ok(m0);
        }
        let (m1, _) = self.match_with_prior(source, target, &plain, w)?;
        Ok(if m1.cost <= m0.cost * (1.0 + TURN_TIE) + 1e-12 {
            m1
        } else {
            m0
        })
    }
}

/// The position-prior weights of the upright alignments [`Pipeline::match_kept`] tries
/// beside the matcher's own.
pub const KEEP_PRIORS: [f64; 4] = [0.5, 3.0, 10.0, 40.0];

/// The weight of the implied motion against the descriptors' cost in
/// [`Pipeline::match_kept`], in units of the cost of discarding both contours' features.
/// Measured by `eval pose` (weights 1, 2, 4, 8): glyph pairs turning at most 15 degrees
/// 52, 67, 74, 83%; MPEG-7 copies turned by up to 30 degrees still 98-100% of feature
/// pairs within 2.5% of their true image (97.4% under `free`).
pub const KEEP_WEIGHT: f64 = 8.0;

/// A matching that implies a motion penalty at most this ([`pose::motion_penalty`]: a turn
/// of about 2 degrees) is kept without trying upright alignments.
pub const KEEP_AT_REST: f64 = 0.01;

/// The frame of no turn between two contours: their box centres laid over each other, scaled
/// by their size ratio.
fn upright_frame(source: &Analysis, target: &Analysis) -> Similarity {
    let (ca, cb) = (&source.contour, &target.contour);
    let (ba, bb) = (
        kurbo::Shape::bounding_box(&ca.to_bezpath()),
        kurbo::Shape::bounding_box(&cb.to_bezpath()),
    );
    let scale = cb.size() / ca.size();
    Similarity {
        scale,
        rotation: 0.0,
        translation: bb.center().to_vec2() - ba.center().to_vec2() * scale,
    }
}

/// How much more (relative) than the best match by the descriptors a match that turns less
/// may cost and still be taken (see `Pipeline::match_least_turn`). Measured by `eval multi`
/// and `eval strips-multi`: 0.02 keeps 91.9% of feature pairs within 2.5% on rotated copies
/// and stops 0 -> 8 turning, 0.1 keeps 91.1% and stops keyhole -> ring turning too; rotation
/// morphs keep every hole inside with either.
const TURN_TIE: f64 = 0.1;

/// The frame of one pair of parts: the rotation of `frame` (the common frame of their
/// reference), the two parts' own size ratio, and the translation that lays the source's
/// centroid (of its samples' polyline, by length) onto the target's. Small parts (dots,
/// eyes) are placed by themselves: a fraction of a degree of error in the reference's fit
/// moves a far dot by much of its own size, but not its own centroid.
fn local_frame(frame: &Similarity, source: &Analysis, target: &Analysis) -> Similarity {
    let (cs, ct) = (
        length_centroid(&source.sampled),
        length_centroid(&target.sampled),
    );
    let scale = target.contour.size() / source.contour.size();
    let linear = Similarity {
        scale,
        rotation: frame.rotation,
        translation: kurbo::Vec2::ZERO,
    };
    let local = Similarity {
        translation: ct.to_vec2() - linear.apply(cs).to_vec2(),
        ..linear
    };
    if local.is_finite() {
        local
    } else {
        *frame
    }
}

/// The centroid of the polyline through a contour's samples (input coordinates), by length.
fn length_centroid(c: &SampledContour) -> kurbo::Point {
    let m = c.moments();
    c.frame().to_input(m.range(0.0, m.total_len()).mean())
}

/// A source virtual feature mapped by the common frame farther than this (fraction of the
/// target's perimeter) from every target sample is not placed (see
/// `Pipeline::anchored_target`).
const ANCHOR_REACH: f64 = 0.1;

/// A mapped virtual feature closer than this (polyline fraction) to a target corner is left
/// out, and a target's own virtual feature this close to a placed feature is dropped.
const ANCHOR_GAP: f64 = 0.02;

/// The position prior of a contour pair's feature pairs (see `ContourParams::position_prior`).
struct Prior {
    sp: Vec<kurbo::Point>,
    tp: Vec<kurbo::Point>,
    sv: Vec<bool>,
    tv: Vec<bool>,
    per: f64,
    scale: f64,
}

impl Prior {
    fn new(source: &Analysis, target: &Analysis, frame: &Similarity, weight: f64) -> Prior {
        let sp: Vec<kurbo::Point> = (0..source.features.len())
            .map(|k| frame.apply(source.feature_point(k).point))
            .collect();
        let tp: Vec<kurbo::Point> = target.feature_points().iter().map(|f| f.point).collect();
        let virt = |a: &Analysis| -> Vec<bool> {
            a.features
                .iter()
                .map(|f| f.kind == FeatureKind::Virtual)
                .collect()
        };
        let scale = weight / (sp.len().max(tp.len()).max(1) as f64);
        Prior {
            sv: virt(source),
            tv: virt(target),
            per: target.contour.perimeter(),
            scale,
            sp,
            tp,
        }
    }

    /// The prior of source feature `r` with target feature `j` (in the target's order).
    /// Corners pair mostly by their shape (a quarter of the weight): the prior decides where
    /// a virtual feature (on a smooth arc, where the descriptors cannot tell one place from
    /// another) takes part, and between the corners of a symmetric part.
    fn cost(&self, r: usize, j: usize) -> f64 {
        let w = if self.sv[r] || self.tv[j] { 1.0 } else { 0.25 };
        let d = ((self.sp[r] - self.tp[j]).hypot() / self.per).min(1.0);
        if d.is_finite() {
            w * self.scale * d
        } else {
            0.0
        }
    }
}

/// The matchings an assigner computed, by `(source contour, target contour)`.
type Matchings = std::collections::BTreeMap<(usize, usize), Matching>;

/// `h + 2πk` nearest `near`.
fn unwrap_near(h: f64, near: f64) -> f64 {
    h + std::f64::consts::TAU * ((near - h) / std::f64::consts::TAU).round()
}

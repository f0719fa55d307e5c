//! The runs of shapes of several contours: the contour assignment, every pair's matching or
//! morph (with the position prior and the anchored virtual features of [`prior`]) and the
//! refined common frame ([`registration`]).

pub(crate) mod matching;
mod prior;
mod registration;

use crate::analysis::{Analysis, ShapeAnalysis};
use crate::assign::{check_assignment, AssignProblem, Assignment, ContourPair};
use crate::contour::same_kind;
use crate::error::Error;
use crate::morph::Morph;
use crate::pipeline::Pipeline;
use crate::pose::Pose;
use crate::sampling::SampledContour;
use crate::shape::Shape;
use crate::shape_morph::{anchor_part, Placement, ShapeMorph};
use crate::similarity::Similarity;
use crate::stage::{stage_tag, Matching};
use crate::stage_checks::by_stage;

use matching::{ContourMatching, ShapeMatching};
use prior::{local_frame, unwrap_near};

/// One contour pair of two shapes, as [`Pipeline::pair_shapes`] leaves it: morphed, or only
/// matched.
enum Built {
    Morph(Box<Morph>),
    Matched(Box<ContourMatching>),
}

/// Both shapes' analyses, the contour assignment and every pair, in frame order.
type PairedShapes = (ShapeAnalysis, ShapeAnalysis, Assignment, Vec<Option<Built>>);

impl Pipeline {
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
            registration::refine(&pairs, assignment.transform, self.pose == Pose::Free)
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
}

/// The matchings an assigner computed, by `(source contour, target contour)`.
type Matchings = std::collections::BTreeMap<(usize, usize), Matching>;

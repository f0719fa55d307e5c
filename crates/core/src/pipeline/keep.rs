//! The matching of two contours drawn in one frame ([`Pose::Keep`](crate::pose::Pose::Keep)):
//! the matcher's own alignment against upright ones, scored by their descriptors' cost and
//! the motion they imply.

use crate::analysis::Analysis;
use crate::error::Error;
use crate::pose;
use crate::similarity::Similarity;
use crate::stage::Matching;
use crate::stage_checks::check_costs;

use super::Pipeline;

impl Pipeline {
    /// The matching of two contours drawn in one frame ([`Pose::Keep`](crate::pose::Pose::Keep)): the matcher's own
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
            pose::implied_similarity(source, target, m, &self.correspondence)
                .map(|f| pose::motion_penalty(&f, ratio))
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
        // The upright runs side by side (a whole skip DP over every start each), then the
        // penalty (a vertex correspondence) of each alignment not already scored, side by
        // side too: most of what keep adds to free. They are considered in the order of
        // KEEP_PRIORS, then the offset's, so the answer is the same whatever the thread
        // count; an alignment seen before (the same pairs and discards) scores the same
        // to within rounding, far below the 1e-9 a candidate must win by, so it is skipped.
        let run = |w: &f64| {
            self.match_with_prior(source, target, &upright, *w)
                .map(|(m, _)| m)
        };
        let mut candidates = Vec::with_capacity(KEEP_PRIORS.len() + 1);
        for r in each_side_by_side(&KEEP_PRIORS, &run) {
            candidates.push(r?);
        }
        // Built here, in range by construction (not the matcher's answer).
        candidates.extend(pose::offset_matching(source, target, &upright, &tables));
        let mut fresh: Vec<Matching> = Vec::with_capacity(candidates.len());
        for m in candidates {
            if !same_alignment(&m, &best) && !fresh.iter().any(|f| same_alignment(&m, f)) {
                fresh.push(m);
            }
        }
        let mut consider = |m: Matching, p: Option<f64>| {
            if let Some(p) = p {
                let s = score(&m, p);
                if s < best_score * (1.0 - 1e-9) {
                    best_score = s;
                    best = m;
                }
            }
        };
        let penalties = each_side_by_side(&fresh, &|m: &Matching| penalty(m));
        for (m, p) in fresh.into_iter().zip(penalties) {
            consider(m, p);
        }
        Ok(best)
    }
}

/// `f` of every item, in order, the halves on two threads ([`crate::parallel::join`]).
fn each_side_by_side<I: Sync, T: Send>(items: &[I], f: &(dyn Fn(&I) -> T + Sync)) -> Vec<T> {
    match items {
        [] => Vec::new(),
        [x] => vec![f(x)],
        _ => {
            let (l, r) = items.split_at(items.len() / 2);
            let (mut a, b) =
                crate::parallel::join(|| each_side_by_side(l, f), || each_side_by_side(r, f));
            a.extend(b);
            a
        }
    }
}

/// Whether two matchings pair the same features and discard the same ones, in the same
/// alignment (their costs may differ in the last bits).
fn same_alignment(a: &Matching, b: &Matching) -> bool {
    a.alignment == b.alignment
        && a.discarded_source == b.discarded_source
        && a.discarded_target == b.discarded_target
        && a.pairs.len() == b.pairs.len()
        && a.pairs
            .iter()
            .zip(&b.pairs)
            .all(|(p, q)| (p.source, p.target) == (q.source, q.target))
}

/// The position-prior weights of the upright alignments [`Pipeline::match_kept`] tries
/// beside the matcher's own.
pub const KEEP_PRIORS: [f64; 4] = [0.5, 3.0, 10.0, 40.0];

/// The weight of the implied motion against the descriptors' cost in
/// [`Pipeline::match_kept`], in units of the cost of discarding both contours' features.
/// Measured by `eval pose` with the motion of the vertex correspondence (weights 6, 8, 10,
/// 12, 16, 24): glyph pairs turning at most 15 degrees 93, 95, 95, 95, 95, 95%, dotted
/// letters 75, 75, 75, 88, 88, 88%, MPEG-7 cross-class pairs 88, 90, 90, 90, 90, 90%;
/// MPEG-7 copies turned by up to 30 degrees 98.7, 98.7, 98.7, 98.5, 95.9, 92.1% of feature
/// pairs within 2.5% of their true image (97.6% under `free`). From 12 on, the motion
/// outweighs plain corners: the bundled L into V drops the pairs of their top corners (5
/// pairs and 3 discards at 8, 3 and 7 at 12), so 8.
pub const KEEP_WEIGHT: f64 = 8.0;

/// A matching that implies a motion penalty at most this ([`pose::motion_penalty`]: a turn
/// of about 2 degrees) is kept without trying upright alignments.
pub const KEEP_AT_REST: f64 = 0.01;

/// The frame of no turn between two contours: their box centres laid over each other, scaled
/// by their size ratio.
pub(crate) fn upright_frame(source: &Analysis, target: &Analysis) -> Similarity {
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

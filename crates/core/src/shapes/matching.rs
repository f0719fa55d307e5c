//! The feature matching of two shapes without their morph: contour pairs and, for each pair,
//! the one-to-one feature pairs (what `shapemorph match` reports).

use crate::analysis::{Analysis, ShapeAnalysis};
use crate::assign::{Assignment, ContourPair};
use crate::correspondence::one_to_one;
use crate::stage::{FeaturePair, Matching};

/// The matching of one contour pair.
///
/// Built by the pipeline only (`#[non_exhaustive]`: fields may be added). Its `pairs` are the
/// one-to-one pairs a morph uses; `matching.pairs` are the matcher's own, where a feature may
/// appear more than once.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct ContourMatching {
    /// The source contour's analysis.
    pub source: Analysis,
    /// The target analysis the source was matched against: the target contour's, or, for a
    /// part placed on its reference's frame, that analysis with its virtual features moved to
    /// where the source's fall (see [`crate::ShapeMorph::analyses`]).
    pub target: Analysis,
    /// The matcher's result: its pairs (a feature may appear in several), discarded features,
    /// cost and alignment.
    pub matching: Matching,
    /// The one-to-one feature pairs (paper §4, [`crate::one_to_one`] of the matching's pairs),
    /// in path order: the pairs a morph's correspondence is built from.
    pub pairs: Vec<FeaturePair>,
}

impl ContourMatching {
    /// The matching of `source` against `target`, its one-to-one pairs derived from it.
    pub(crate) fn new(source: Analysis, target: Analysis, matching: Matching) -> ContourMatching {
        ContourMatching {
            pairs: one_to_one(&matching.pairs),
            source,
            target,
            matching,
        }
    }
}

/// The analyses of entry `k` of `pairs` when it is not a pair that was matched: the shape's
/// own analysis of each contour it names; `(None, None)` when `k` is out of range. The
/// fallback of [`ShapeMatching::analyses`] and [`crate::ShapeMorph::analyses`].
pub(crate) fn shape_analyses<'a>(
    pairs: &[ContourPair],
    source: &'a ShapeAnalysis,
    target: &'a ShapeAnalysis,
    k: usize,
) -> (Option<&'a Analysis>, Option<&'a Analysis>) {
    let Some(p) = pairs.get(k) else {
        return (None, None);
    };
    (
        p.source.map(|i| source.contour(i)),
        p.target.map(|j| target.contour(j)),
    )
}

/// The accessors [`ShapeMatching`] and [`crate::ShapeMorph`] share: both hold the two
/// shapes' analyses (`source`, `target`) and their contour `assignment`.
macro_rules! shape_pair_accessors {
    () => {
        /// The source shape's analysis.
        #[must_use]
        pub fn source(&self) -> &ShapeAnalysis {
            &self.source
        }

        /// The target shape's analysis.
        #[must_use]
        pub fn target(&self) -> &ShapeAnalysis {
            &self.target
        }

        /// The contour assignment, in frame order.
        #[must_use]
        pub fn assignment(&self) -> &Assignment {
            &self.assignment
        }

        /// The contour pairs with their costs, in frame order: entry `k` is contour pair `k`.
        #[must_use]
        pub fn pairs(&self) -> &[ContourPair] {
            &self.assignment.pairs
        }
    };
}
pub(crate) use shape_pair_accessors;

/// The contour pairs of two shapes and the feature matching of each, built by
/// [`crate::Pipeline::match_shapes`].
///
/// Entry `k` is the `k`-th contour pair in frame order, as in [`crate::ShapeMorph`]: the same
/// pairs and the same matchings as the morph of the two shapes, without the vertex
/// correspondences and interpolations (and where a morph would fail on those, still matched:
/// see [`crate::Pipeline::match_shapes`]). The `shapemorph` facade's crate docs show two stars
/// matched.
#[derive(Clone, Debug)]
pub struct ShapeMatching {
    source: ShapeAnalysis,
    target: ShapeAnalysis,
    assignment: Assignment,
    parts: Vec<Option<ContourMatching>>,
}

impl ShapeMatching {
    pub(crate) fn new(
        source: ShapeAnalysis,
        target: ShapeAnalysis,
        assignment: Assignment,
        parts: Vec<Option<ContourMatching>>,
    ) -> ShapeMatching {
        ShapeMatching {
            source,
            target,
            assignment,
            parts,
        }
    }

    shape_pair_accessors!();

    /// The number of contour pairs (each paired, appearing or vanishing contour is one).
    #[must_use]
    pub fn contour_count(&self) -> usize {
        self.parts.len()
    }

    /// The matching of contour pair `k` when it pairs two contours (`None` for a contour
    /// that appears or vanishes, or when `k` is out of range).
    #[must_use]
    pub fn matching(&self, k: usize) -> Option<&ContourMatching> {
        self.parts.get(k).and_then(Option::as_ref)
    }

    /// The analyses of pair `k`'s source and target contours, where it has them: for a pair,
    /// the two matched (whose features [`ContourMatching::pairs`] names); for a contour that
    /// appears or vanishes, the shape's analysis; `(None, None)` when `k` is out of range. As
    /// [`crate::ShapeMorph::analyses`].
    #[must_use]
    pub fn analyses(&self, k: usize) -> (Option<&Analysis>, Option<&Analysis>) {
        match self.matching(k) {
            Some(m) => (Some(&m.source), Some(&m.target)),
            None => shape_analyses(&self.assignment.pairs, &self.source, &self.target, k),
        }
    }
}

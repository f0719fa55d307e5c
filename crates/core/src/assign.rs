//! The fifth stage: which contour of the source shape becomes which contour of the target.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::fmt::{self, Debug};
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::analysis::{Analysis, ShapeAnalysis};
use crate::error::{Error, SpecError};
use crate::pose::Pose;
use crate::similarity::Similarity;
use crate::stage::Matching;

/// One entry of an assignment: a source contour and its target contour, or a contour of one
/// side that has no partner (it grows from a point or shrinks to one).
///
/// ```
/// use shapemorph_core::ContourPair;
/// let p = ContourPair { source: Some(0), target: None, cost: 1.0 };
/// assert!(!p.is_paired());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContourPair {
    /// Index of the source contour, `None` for a target contour that appears.
    pub source: Option<usize>,
    /// Index of the target contour, `None` for a source contour that vanishes.
    pub target: Option<usize>,
    /// The assigner's cost of this entry (0 or more; for an unpaired contour, the cost of
    /// leaving it without a partner).
    pub cost: f64,
}

impl ContourPair {
    /// Whether both sides are named.
    #[must_use]
    pub fn is_paired(&self) -> bool {
        self.source.is_some() && self.target.is_some()
    }
}

/// An assigner's answer: every source and every target contour named exactly once, and the
/// similarity transform that brings the source shape onto the target's place, size and
/// rotation (used to place the contours that have no partner).
///
/// ```
/// use shapemorph_core::{Assignment, ContourPair, Similarity};
/// let mut a = Assignment {
///     pairs: vec![
///         ContourPair { source: None, target: Some(0), cost: 1.0 },
///         ContourPair { source: Some(1), target: Some(1), cost: 0.25 },
///         ContourPair { source: Some(0), target: None, cost: 1.0 },
///     ],
///     transform: Similarity::IDENTITY,
/// };
/// a.sort(); // frame order: by source, then the appearing targets
/// assert_eq!(a.pairs[0].source, Some(0));
/// assert_eq!(a.target_of(1), Some(1));
/// assert_eq!(a.source_of(0), None);
/// assert_eq!(a.cost(), 2.25);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Assignment {
    /// The entries. The pipeline puts them in frame order: entries with a source contour by
    /// source index, then target-only entries by target index.
    pub pairs: Vec<ContourPair>,
    /// Source shape coordinates to target shape coordinates.
    pub transform: Similarity,
}

impl Assignment {
    /// Total cost of all entries.
    #[must_use]
    pub fn cost(&self) -> f64 {
        self.pairs.iter().map(|p| p.cost).sum()
    }

    /// The target paired with source contour `i`, if any.
    #[must_use]
    pub fn target_of(&self, i: usize) -> Option<usize> {
        self.pairs
            .iter()
            .find(|p| p.source == Some(i))
            .and_then(|p| p.target)
    }

    /// The source paired with target contour `j`, if any.
    #[must_use]
    pub fn source_of(&self, j: usize) -> Option<usize> {
        self.pairs
            .iter()
            .find(|p| p.target == Some(j))
            .and_then(|p| p.source)
    }

    /// Sorts the entries into frame order (see [`Assignment::pairs`]).
    pub fn sort(&mut self) {
        self.pairs.sort_by_key(|p| match (p.source, p.target) {
            (Some(i), _) => (0, i),
            (None, Some(j)) => (1, j),
            (None, None) => (2, 0),
        });
    }
}

/// The user's pairing of contours, which an assigner must honour: `"0=1,1=0,2=-"` pairs
/// source 0 with target 1, source 1 with target 0, and leaves source 2 without a partner
/// (`-=3` leaves target 3 without one). Contours it does not name are the assigner's to pair.
///
/// ```
/// use shapemorph_core::PairOverride;
/// let o: PairOverride = "0=1, 1=0, 2=-".parse()?;
/// assert_eq!(o.entries(), &[(Some(0), Some(1)), (Some(1), Some(0)), (Some(2), None)]);
/// assert_eq!(o.to_string(), "0=1,1=0,2=-");
/// assert!("0=1,0=2".parse::<PairOverride>().is_err());
/// # Ok::<(), shapemorph_core::SpecError>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PairOverride {
    entries: Vec<(Option<usize>, Option<usize>)>,
}

impl PairOverride {
    /// The entries, in the order written.
    #[must_use]
    pub fn entries(&self) -> &[(Option<usize>, Option<usize>)] {
        &self.entries
    }

    /// The entries as contour pairs of cost 0, in the order written: where an assigner's
    /// list of pairs starts.
    ///
    /// ```
    /// use shapemorph_core::PairOverride;
    ///
    /// let o: PairOverride = "0=1,2=-".parse()?;
    /// let pairs = o.contour_pairs();
    /// assert_eq!((pairs[0].source, pairs[0].target, pairs[0].cost), (Some(0), Some(1), 0.0));
    /// assert_eq!((pairs[1].source, pairs[1].target), (Some(2), None));
    /// # Ok::<(), shapemorph_core::SpecError>(())
    /// ```
    #[must_use]
    pub fn contour_pairs(&self) -> Vec<ContourPair> {
        self.entries
            .iter()
            .map(|&(source, target)| ContourPair {
                source,
                target,
                cost: 0.0,
            })
            .collect()
    }

    /// Whether nothing is fixed.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// What the override says of source contour `i`: `Some(Some(j))` paired with `j`,
    /// `Some(None)` without a partner, `None` nothing.
    #[must_use]
    pub fn for_source(&self, i: usize) -> Option<Option<usize>> {
        self.entries
            .iter()
            .find(|(s, _)| *s == Some(i))
            .map(|(_, t)| *t)
    }

    /// What the override says of target contour `j` (as [`PairOverride::for_source`]).
    #[must_use]
    pub fn for_target(&self, j: usize) -> Option<Option<usize>> {
        self.entries
            .iter()
            .find(|(_, t)| *t == Some(j))
            .map(|(s, _)| *s)
    }

    /// Checks every index names a contour of shapes of `m` source and `n` target contours.
    pub fn check(&self, m: usize, n: usize) -> Result<(), Error> {
        for (s, t) in &self.entries {
            if let Some(i) = s.filter(|i| *i >= m) {
                return Err(Error::Spec(SpecError::new(
                    "contours.pairs",
                    format!(
                        "source contour {i} does not exist: the source has {m} (0 to {})",
                        m - 1
                    ),
                )));
            }
            if let Some(j) = t.filter(|j| *j >= n) {
                return Err(Error::Spec(SpecError::new(
                    "contours.pairs",
                    format!(
                        "target contour {j} does not exist: the target has {n} (0 to {})",
                        n - 1
                    ),
                )));
            }
        }
        Ok(())
    }
}

impl FromStr for PairOverride {
    type Err = SpecError;

    fn from_str(text: &str) -> Result<Self, SpecError> {
        let err = |m: String| SpecError::new("contours.pairs", m);
        let mut entries: Vec<(Option<usize>, Option<usize>)> = Vec::new();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let Some((a, b)) = item.split_once('=') else {
                return Err(err(format!(
                    "`{item}` is not SOURCE=TARGET (indices from 0, or - for no partner)"
                )));
            };
            let side = |x: &str, what: &str| -> Result<Option<usize>, SpecError> {
                let x = x.trim();
                if x == "-" {
                    Ok(None)
                } else {
                    x.parse::<usize>().map(Some).map_err(|_| {
                        err(format!(
                            "`{item}`: the {what} `{x}` is not a contour index (0, 1, ...) or -"
                        ))
                    })
                }
            };
            let (s, t) = (side(a, "source")?, side(b, "target")?);
            if s.is_none() && t.is_none() {
                return Err(err(format!("`{item}` names no contour")));
            }
            if let Some(i) = s {
                if entries.iter().any(|(x, _)| *x == Some(i)) {
                    return Err(err(format!("source contour {i} is named twice")));
                }
            }
            if let Some(j) = t {
                if entries.iter().any(|(_, y)| *y == Some(j)) {
                    return Err(err(format!("target contour {j} is named twice")));
                }
            }
            entries.push((s, t));
        }
        Ok(PairOverride { entries })
    }
}

impl fmt::Display for PairOverride {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let side = |x: Option<usize>| x.map_or("-".to_owned(), |i| i.to_string());
        let items: Vec<String> = self
            .entries
            .iter()
            .map(|(s, t)| format!("{}={}", side(*s), side(*t)))
            .collect();
        f.write_str(&items.join(","))
    }
}

impl Serialize for PairOverride {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

impl<'de> Deserialize<'de> for PairOverride {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        text.parse()
            .map_err(|e: SpecError| serde::de::Error::custom(e.message))
    }
}

/// The matching of contour `i` of the source against contour `j` of the target, by the
/// pipeline's descriptor and matcher.
type MatchFn<'a> = dyn Fn(&Analysis, &Analysis) -> Result<Matching, Error> + 'a;

/// What an assigner is asked: the two analysed shapes, the user's fixed pairs, and the
/// pipeline's own contour matching (results are kept, so the pipeline reuses them for the
/// pairs it morphs).
pub struct AssignProblem<'a> {
    source: &'a ShapeAnalysis,
    target: &'a ShapeAnalysis,
    fixed: &'a PairOverride,
    matcher: &'a MatchFn<'a>,
    cache: RefCell<BTreeMap<(usize, usize), Result<Matching, Error>>>,
    pose: Pose,
}

impl Debug for AssignProblem<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("AssignProblem")
            .field("source_contours", &self.source.len())
            .field("target_contours", &self.target.len())
            .field("fixed", &self.fixed)
            .finish_non_exhaustive()
    }
}

impl<'a> AssignProblem<'a> {
    /// A problem over two analysed shapes; `matcher` matches one source contour's analysis
    /// against one target contour's.
    pub fn new(
        source: &'a ShapeAnalysis,
        target: &'a ShapeAnalysis,
        fixed: &'a PairOverride,
        matcher: &'a MatchFn<'a>,
    ) -> Self {
        AssignProblem {
            source,
            target,
            fixed,
            matcher,
            cache: RefCell::new(BTreeMap::new()),
            pose: Pose::default(),
        }
    }

    /// The same problem under `pose`: with [`Pose::Keep`] (the default) the two shapes are
    /// drawn in one frame, and an assigner should prefer a common frame that turns and
    /// scales them no more than the evidence asks; with [`Pose::Free`] any similarity.
    #[must_use]
    pub fn with_pose(mut self, pose: Pose) -> Self {
        self.pose = pose;
        self
    }

    /// The pose the two shapes are matched under (see [`AssignProblem::with_pose`]).
    #[must_use]
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// The source shape and its contours' analyses.
    #[must_use]
    pub fn source(&self) -> &ShapeAnalysis {
        self.source
    }

    /// The target shape and its contours' analyses.
    #[must_use]
    pub fn target(&self) -> &ShapeAnalysis {
        self.target
    }

    /// The user's fixed pairs.
    #[must_use]
    pub fn fixed(&self) -> &PairOverride {
        self.fixed
    }

    /// Whether source contour `i` may pair with target contour `j`: both closed or both open,
    /// and the user's override does not say otherwise.
    #[must_use]
    pub fn allowed(&self, i: usize, j: usize) -> bool {
        if self.source.shape().contour(i).is_closed() != self.target.shape().contour(j).is_closed()
        {
            return false;
        }
        let by_source = self.fixed.for_source(i);
        let by_target = self.fixed.for_target(j);
        match (by_source, by_target) {
            (Some(t), _) => t == Some(j),
            (None, Some(s)) => s == Some(i),
            (None, None) => true,
        }
    }

    /// Whether source contour `i` may stay without a partner.
    #[must_use]
    pub fn may_leave_source(&self, i: usize) -> bool {
        !matches!(self.fixed.for_source(i), Some(Some(_)))
    }

    /// Whether target contour `j` may stay without a partner.
    #[must_use]
    pub fn may_leave_target(&self, j: usize) -> bool {
        !matches!(self.fixed.for_target(j), Some(Some(_)))
    }

    /// The pipeline's feature matching of source contour `i` against target contour `j`
    /// (computed once per pair; an error for a closed contour against an open one).
    pub fn match_contours(&self, i: usize, j: usize) -> Result<Matching, Error> {
        if let Some(r) = self.cache.borrow().get(&(i, j)) {
            return r.clone();
        }
        let r = (self.matcher)(self.source.contour(i), self.target.contour(j));
        self.cache.borrow_mut().insert((i, j), r.clone());
        r
    }

    /// The matchings computed so far, by `(source, target)`.
    pub(crate) fn into_matchings(self) -> BTreeMap<(usize, usize), Matching> {
        self.cache
            .into_inner()
            .into_iter()
            .filter_map(|(k, r)| r.ok().map(|m| (k, m)))
            .collect()
    }
}

/// Decides which contour of the source shape becomes which contour of the target shape.
///
/// An assigner names every source and every target contour exactly once (paired, or alone),
/// pairs only closed with closed and open with open, honours [`AssignProblem::fixed`], and
/// gives finite costs of 0 or more; the pipeline checks all of that.
///
/// A custom assigner is one impl (its crate depends on `serde` and `typetag`); a spec then
/// names it by its tag under `[assigner]`:
///
/// ```
/// use serde::{Deserialize, Serialize};
/// use shapemorph_core::{AssignProblem, Assignment, ContourAssigner, ContourPair, Error, Similarity};
///
/// /// Pairs the `k`-th source contour with the `k`-th target contour from the end.
/// #[derive(Debug, Default, Serialize, Deserialize)]
/// #[serde(deny_unknown_fields)]
/// struct Reversed {}
///
/// #[typetag::serde(name = "mycrate/reversed")]
/// impl ContourAssigner for Reversed {
///     fn assign(&self, problem: &AssignProblem<'_>) -> Result<Assignment, Error> {
///         let (m, n) = (problem.source().len(), problem.target().len());
///         let mut pairs = Vec::new();
///         for i in 0..m.max(n) {
///             let (s, t) = ((i < m).then_some(i), (i < n).then(|| n - 1 - i));
///             match (s, t) {
///                 (Some(i), Some(j)) if problem.allowed(i, j) => pairs.push(ContourPair {
///                     source: Some(i), target: Some(j), cost: 0.0,
///                 }),
///                 _ => {
///                     // Kinds differ or one side is done: each alone.
///                     for (source, target) in [(s, None), (None, t)] {
///                         if source.is_some() || target.is_some() {
///                             pairs.push(ContourPair { source, target, cost: 0.0 });
///                         }
///                     }
///                 }
///             }
///         }
///         Ok(Assignment { pairs, transform: Similarity::IDENTITY })
///     }
/// }
///
/// let a: Box<dyn ContourAssigner> = serde_json::from_str(r#"{"type": "mycrate/reversed"}"#)?;
/// assert_eq!(shapemorph_core::stage_tag(&*a), "mycrate/reversed");
/// # Ok::<(), serde_json::Error>(())
/// ```
#[typetag::serde(tag = "type")]
pub trait ContourAssigner: Debug + Send + Sync {
    /// Checks the parameters; the error names the field (without the section).
    fn validate(&self) -> Result<(), SpecError> {
        Ok(())
    }

    /// The assignment.
    fn assign(&self, problem: &AssignProblem<'_>) -> Result<Assignment, Error>;
}

impl crate::stage::Tagged for dyn ContourAssigner + '_ {
    fn type_tag(&self) -> &'static str {
        self.typetag_name()
    }
}

/// Checks an assigner's answer against the problem and puts it in frame order.
pub(crate) fn check_assignment(
    a: &mut Assignment,
    problem: &AssignProblem<'_>,
    stage: String,
) -> Result<(), Error> {
    let m = problem.source().len();
    let n = problem.target().len();
    let err = |message: String| Error::Stage {
        stage: stage.clone(),
        message,
    };
    let mut seen_s = vec![false; m];
    let mut seen_t = vec![false; n];
    for p in &a.pairs {
        if !(p.cost.is_finite() && p.cost >= 0.0) {
            return Err(err(format!("a contour pair has cost {}", p.cost)));
        }
        if let Some(i) = p.source {
            if i >= m || std::mem::replace(&mut seen_s[i], true) {
                return Err(err(format!(
                    "source contour {i} is out of range or named twice ({m} contours)"
                )));
            }
        }
        if let Some(j) = p.target {
            if j >= n || std::mem::replace(&mut seen_t[j], true) {
                return Err(err(format!(
                    "target contour {j} is out of range or named twice ({n} contours)"
                )));
            }
        }
        match (p.source, p.target) {
            (Some(i), Some(j)) if !problem.allowed(i, j) => {
                return Err(err(format!(
                    "paired source contour {i} with target contour {j}, which the contour kinds or the fixed pairs forbid"
                )))
            }
            (Some(i), None) if !problem.may_leave_source(i) => {
                return Err(err(format!("left source contour {i} alone against the fixed pairs")))
            }
            (None, Some(j)) if !problem.may_leave_target(j) => {
                return Err(err(format!("left target contour {j} alone against the fixed pairs")))
            }
            (None, None) => return Err(err("an entry names no contour".into())),
            _ => {}
        }
    }
    if let Some(i) = seen_s.iter().position(|s| !s) {
        return Err(err(format!("source contour {i} is not named")));
    }
    if let Some(j) = seen_t.iter().position(|s| !s) {
        return Err(err(format!("target contour {j} is not named")));
    }
    if !a.transform.is_finite() {
        return Err(err(format!(
            "the transform is not finite: {:?}",
            a.transform
        )));
    }
    a.sort();
    Ok(())
}

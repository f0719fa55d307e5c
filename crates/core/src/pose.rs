//! The pose: whether the two inputs are drawn in one frame (`keep`, the default) or may be
//! matched under any rotation, scale and position (`free`, the paper's invariance).
//!
//! A matching implies a similarity between the two contours: the least-squares fit of its
//! feature pairs ([`implied_similarity`]). Under [`Pose::Keep`] that motion costs: its turn,
//! and its change of scale beyond what the two contours' sizes explain
//! ([`motion_penalty`]). The pipeline weighs it against the descriptors' cost: where the
//! features fit clearly better under a turn (a rotated copy), the turn wins; where they fit
//! about as well (most pairs of different shapes), the upright alignment does.

use std::fmt;
use std::str::FromStr;

use kurbo::Point;
use serde::{Deserialize, Serialize};

use crate::analysis::Analysis;
use crate::similarity::Similarity;
use crate::stage::Matching;

/// How the correspondence treats the two inputs' frames.
///
/// ```
/// use shapemorph_core::Pose;
/// assert_eq!(Pose::default(), Pose::Keep);
/// assert_eq!("free".parse::<Pose>(), Ok(Pose::Free));
/// assert_eq!(Pose::Keep.to_string(), "keep");
/// assert!("upright".parse::<Pose>().unwrap_err().to_string().contains("`keep`, `free`"));
/// let p: Pose = serde_json::from_str("\"free\"")?;
/// assert_eq!(p, Pose::Free);
/// # Ok::<(), serde_json::Error>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Pose {
    /// The two shapes are drawn in one frame (letters on one baseline, icons of one set):
    /// the morph turns, scales and moves them only as far as their features ask. A part
    /// that is the same at both ends stays where it is.
    #[default]
    Keep,
    /// Any rotation, scale and position: the paper's similarity-invariant matching, for a
    /// rotated or scaled copy of a shape.
    Free,
}

impl Pose {
    /// Every pose, in the order the help lists them.
    pub const ALL: [Pose; 2] = [Pose::Keep, Pose::Free];

    /// The name a spec and the command line use.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Pose::Keep => "keep",
            Pose::Free => "free",
        }
    }
}

impl fmt::Display for Pose {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A pose name that is neither `keep` nor `free`.
///
/// ```
/// use shapemorph_core::{ParsePoseError, Pose};
/// let e: ParsePoseError = "spin".parse::<Pose>().unwrap_err();
/// assert_eq!(e.to_string(), "unknown pose `spin`; the poses are `keep`, `free`");
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParsePoseError {
    given: String,
}

impl fmt::Display for ParsePoseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown pose `{}`; the poses are `keep`, `free`",
            self.given
        )
    }
}

impl std::error::Error for ParsePoseError {}

impl FromStr for Pose {
    type Err = ParsePoseError;

    fn from_str(s: &str) -> Result<Pose, ParsePoseError> {
        Pose::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| ParsePoseError { given: s.to_owned() })
    }
}

/// The similarity a matching implies between two analysed contours: the least-squares fit
/// (rotation and translation; scale from the spreads, see [`Similarity::fit`]) of its
/// feature pairs' positions, source onto target. `None` when fewer than two pairs, or the
/// points of one side have no spread.
///
/// The `shapemorph` facade's `pose` tests check it against the rotation of turned copies;
/// `shapemorph match` reports it.
#[must_use]
pub fn implied_similarity(
    source: &Analysis,
    target: &Analysis,
    matching: &Matching,
) -> Option<Similarity> {
    let (sp, tp): (Vec<Point>, Vec<Point>) = matching
        .pairs
        .iter()
        .filter(|p| p.source < source.features.len() && p.target < target.features.len())
        .map(|p| {
            (
                source.feature_point(p.source).point,
                target.feature_point(p.target).point,
            )
        })
        .unzip();
    Similarity::fit(&sp, &tp)
}

/// The motion a similarity implies, beyond what the shapes explain: its turn as
/// `|rotation| / π` (0 upright, 1/6 for 30 degrees, 1 upside down) plus the squared log of its scale
/// over `size_ratio` (the target's size over the source's) times [`SCALE_WEIGHT`].
///
/// ```
/// use shapemorph_core::{pose::motion_penalty, Similarity, kurbo::Vec2};
/// let upright = Similarity { scale: 2.0, rotation: 0.0, translation: Vec2::new(5.0, 1.0) };
/// assert_eq!(motion_penalty(&upright, 2.0), 0.0);
/// let flipped = Similarity { rotation: std::f64::consts::PI, ..upright };
/// assert!((motion_penalty(&flipped, 2.0) - 1.0).abs() < 1e-12);
/// ```
#[must_use]
pub fn motion_penalty(sim: &Similarity, size_ratio: f64) -> f64 {
    let r = sim.rotation.rem_euclid(std::f64::consts::TAU);
    let turn = r.min(std::f64::consts::TAU - r) / std::f64::consts::PI;
    let swell = if size_ratio > 0.0 && size_ratio.is_finite() && sim.scale > 0.0 {
        (sim.scale / size_ratio).ln().powi(2)
    } else {
        0.0
    };
    let p = turn + SCALE_WEIGHT * swell;
    if p.is_finite() {
        p
    } else {
        0.0
    }
}

/// Weight of the squared log scale against the turn in [`motion_penalty`]: a scale off by
/// a factor of 2 costs about as much as a turn of 45 degrees.
pub const SCALE_WEIGHT: f64 = 0.5;

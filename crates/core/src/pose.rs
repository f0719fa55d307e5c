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
use crate::correspondence::{correspond, one_to_one, CorrespondenceParams};
use crate::sampling::SampledContour;
use crate::similarity::Similarity;
use crate::stage::{Alignment, CostTables, FeaturePair, Matching};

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
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize,
)]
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
            .ok_or_else(|| ParsePoseError {
                given: s.to_owned(),
            })
    }
}

/// The similarity a matching implies between two analysed contours: the least-squares fit
/// (rotation and translation; scale from the spreads, see [`Similarity::fit`]) of the
/// vertices of the correspondence it gives ([`correspond`] with `params`: the arcs between
/// matched features mapped by proportional length) onto their partners. It is the rotation
/// a morph's frames show from `t = 0` to `t = 1`, vertex for vertex. `None` when fewer than
/// two one-to-one pairs, the correspondence fails, or the vertices of one side have no
/// spread.
///
/// The `shapemorph` facade's tests check it against the rotation of turned copies;
/// `shapemorph match` reports it.
#[must_use]
pub fn implied_similarity(
    source: &Analysis,
    target: &Analysis,
    matching: &Matching,
    params: &CorrespondenceParams,
) -> Option<Similarity> {
    if one_to_one(&matching.pairs).len() < 2 {
        return None;
    }
    let su = feature_positions(source);
    let tu = feature_positions(target);
    let reversed = matches!(matching.alignment, Alignment::Open { reversed: true });
    let c = correspond(
        &source.contour,
        &target.contour,
        &su,
        &tu,
        &matching.pairs,
        reversed,
        params,
    )
    .ok()?;
    Similarity::fit(&c.source, &c.target)
}

/// The processing-order arc-length fraction of every feature of `a`.
pub(crate) fn feature_positions(a: &Analysis) -> Vec<f64> {
    a.features
        .iter()
        .map(|f| a.sampled.samples()[f.index].u)
        .collect()
}

/// The point of a sampled contour at arc-length fraction `u` (processing order), in input
/// coordinates: between the two samples around it, by their fractions.
fn point_at(c: &SampledContour, u: f64) -> Point {
    let u = if c.is_closed() {
        u.rem_euclid(1.0)
    } else {
        u.clamp(0.0, 1.0)
    };
    let samples = c.samples();
    let k = samples.partition_point(|x| x.u <= u).saturating_sub(1);
    let k2 = if k + 1 < samples.len() {
        k + 1
    } else if c.is_closed() {
        0
    } else {
        k
    };
    let (u0, u1) = (
        samples[k].u,
        if k2 == 0 && k != 0 {
            1.0
        } else {
            samples[k2].u
        },
    );
    let f = if u1 > u0 {
        ((u - u0) / (u1 - u0)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    c.input_point(k).lerp(c.input_point(k2), f)
}

/// Points a closed contour is compared at by [`offset_matching`].
const OFFSET_POINTS: usize = 256;

/// Farthest (arc-length fraction) a target feature may lie from a source feature's image
/// and still be paired with it by [`offset_matching`].
const OFFSET_REACH: f64 = 0.04;

/// The alignment today's tools take, as a matching of two closed contours: the target's
/// start moved to the cyclic offset (by arc length) whose points come nearest the source's
/// mapped by `frame`, in least squares (flubber's offset search, at [`OFFSET_POINTS`]
/// points); then every source feature paired with the target feature nearest its image
/// under that offset, when within [`OFFSET_REACH`], in path order, each target feature
/// once. Costs from `tables` (the similarity of each pair and the discard costs of the
/// rest). `None` for open contours or fewer than two pairs.
pub(crate) fn offset_matching(
    source: &Analysis,
    target: &Analysis,
    frame: &Similarity,
    tables: &CostTables,
) -> Option<Matching> {
    let (ss, ts) = (&source.sampled, &target.sampled);
    if !ss.is_closed() || !ts.is_closed() || !frame.is_finite() {
        return None;
    }
    let n = OFFSET_POINTS;
    let sp: Vec<Point> = (0..n)
        .map(|k| frame.apply(point_at(ss, k as f64 / n as f64)))
        .collect();
    let tp: Vec<Point> = (0..n).map(|k| point_at(ts, k as f64 / n as f64)).collect();
    let mut best: Option<(f64, usize)> = None;
    for j in 0..n {
        let d: f64 = (0..n).map(|k| (sp[k] - tp[(k + j) % n]).hypot2()).sum();
        if d.is_finite() && best.is_none_or(|(b, _)| d < b) {
            best = Some((d, j));
        }
    }
    let delta = best?.1 as f64 / n as f64;
    let tu = feature_positions(target);
    let cyc = |a: f64, b: f64| {
        let d = (a - b).rem_euclid(1.0);
        d.min(1.0 - d)
    };
    // Each source feature's nearest target feature, in source order.
    let mut cand: Vec<(usize, usize, f64)> = Vec::new();
    for (i, f) in source.features.iter().enumerate() {
        let image = ss.samples()[f.index].u + delta;
        let nearest =
            (0..tu.len()).min_by(|&x, &y| cyc(tu[x], image).total_cmp(&cyc(tu[y], image)));
        if let Some(j) = nearest {
            let d = cyc(tu[j], image);
            if d <= OFFSET_REACH {
                cand.push((i, j, d));
            }
        }
    }
    // Each target feature once (the nearest source), then the targets cyclically ascending
    // from the first pair's.
    let mut taken: Vec<Option<usize>> = vec![None; tu.len()];
    for (k, &(_, j, d)) in cand.iter().enumerate() {
        if taken[j].is_none_or(|q| d < cand[q].2) {
            taken[j] = Some(k);
        }
    }
    let kept: Vec<(usize, usize)> = cand
        .iter()
        .enumerate()
        .filter(|(k, c)| taken[c.1] == Some(*k))
        .map(|(_, c)| (c.0, c.1))
        .collect();
    let first = kept.first()?.1;
    let nt = tu.len();
    let mut pairs: Vec<FeaturePair> = Vec::new();
    let mut last = 0usize;
    for (k, &(i, j)) in kept.iter().enumerate() {
        let rel = (j + nt - first) % nt;
        if k > 0 && rel <= last {
            continue;
        }
        last = rel;
        let cost = tables.similarity.get(i, j);
        pairs.push(FeaturePair {
            source: i,
            target: j,
            cost,
        });
    }
    if pairs.len() < 2 {
        return None;
    }
    let alignment = Alignment::Cyclic {
        source_start: pairs[0].source,
        target_start: pairs[0].target,
    };
    let mut m = Matching::from_pairs(
        pairs,
        source.features.len(),
        target.features.len(),
        0.0,
        alignment,
    );
    m.cost = descriptor_cost(&m, tables);
    m.cost.is_finite().then_some(m)
}

/// What a matching costs by the descriptors alone: the similarity cost of every pair and
/// the discard cost of every feature it leaves out (the skip DP's total at `λ = 1`).
pub(crate) fn descriptor_cost(m: &Matching, tables: &CostTables) -> f64 {
    let pairs: f64 = m.pairs.iter().map(|p| p.cost).sum();
    let ds: f64 = m
        .discarded_source
        .iter()
        .filter_map(|&i| tables.discard_source.get(i))
        .sum();
    let dt: f64 = m
        .discarded_target
        .iter()
        .filter_map(|&j| tables.discard_target.get(j))
        .sum();
    pairs + ds + dt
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

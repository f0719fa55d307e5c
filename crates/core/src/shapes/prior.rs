//! The position prior of a pair of contours of shapes, the target's virtual features
//! anchored through the common frame, and the least-turn matching.

use crate::analysis::Analysis;
use crate::error::Error;
use crate::pipeline::keep::upright_frame;
use crate::pipeline::Pipeline;
use crate::sampling::SampledContour;
use crate::similarity::Similarity;
use crate::stage::{CostTables, Feature, FeatureKind, Matching};
use crate::stage_checks::check_features;

impl Pipeline {
    /// The matching of two contours with `weight` times the distance of every feature pair
    /// in the common frame `frame` (source mapped onto target, per target perimeter, over the
    /// larger feature count) added to its similarity cost (a quarter of that for two
    /// corners), and the sum of the prior over the pairs it chose. The matching reports the
    /// descriptors' own costs (the prior taken out of every pair and of the total).
    pub(crate) fn match_with_prior(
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
    pub(super) fn anchored_target(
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
    pub(super) fn match_least_turn(
        &self,
        source: &Analysis,
        target: &Analysis,
    ) -> Result<Matching, Error> {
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
pub(super) fn local_frame(frame: &Similarity, source: &Analysis, target: &Analysis) -> Similarity {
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

/// `h + 2πk` nearest `near`.
pub(super) fn unwrap_near(h: f64, near: f64) -> f64 {
    h + std::f64::consts::TAU * ((near - h) / std::f64::consts::TAU).round()
}

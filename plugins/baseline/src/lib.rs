//! What today's morphing tools do, as stages, so every comparison has a baseline.
//!
//! flubber's method: every sample is a feature ([`EverySample`], `"every-sample"`), each
//! described by its position on the centred, perimeter-normalised contour ([`Position`],
//! `"position"`), and the cyclic offset that minimises the sum of squared distances pairs them
//! index by index with no skips ([`CyclicOffset`], `"cyclic-offset"`).
//!
//! The sample-level dynamic program of the methods the paper compares with (paper §1.1,
//! Figure 8): detector `"every-sample"`, descriptor [`TurningAngle`] (`"turning-angle"`),
//! matcher [`SampleDp`] (`"sample-dp"`).

mod sample_dp;
mod turning;

pub use sample_dp::{SampleDp, Steps};
pub use turning::TurningAngle;

use serde::{Deserialize, Serialize};
use shapemorph_core::{
    Alignment, CostMatrix, CostTables, Descriptor, Descriptors, Error, Feature, FeatureDetector,
    FeatureKind, FeaturePair, MatchProblem, Matcher, Matching, SampledContour,
};

/// Every sample is a feature point.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EverySample {}

shapemorph_core::register_stage!(
    Detector,
    "every-sample",
    "every sample is a feature (flubber-style baseline)"
);

#[typetag::serde(name = "every-sample")]
impl FeatureDetector for EverySample {
    fn detect(&self, contour: &SampledContour) -> Result<Vec<Feature>, Error> {
        let n = contour.len();
        Ok((0..n)
            .map(|index| Feature {
                index,
                kind: if !contour.is_closed() && (index == 0 || index + 1 == n) {
                    FeatureKind::Endpoint
                } else {
                    FeatureKind::Virtual
                },
                strength: 0.0,
            })
            .collect())
    }
}

/// A feature's position relative to the contour's length-weighted centroid, in perimeter
/// units. Similarity is the squared distance; discarding is never allowed (infinite cost).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Position {}

shapemorph_core::register_stage!(
    Descriptor,
    "position",
    "centred position; squared distance (flubber-style baseline)"
);

#[typetag::serde(name = "position")]
impl Descriptor for Position {
    fn describe(
        &self,
        contour: &SampledContour,
        features: &[Feature],
    ) -> Result<Descriptors, Error> {
        let m = contour.moments();
        let c = m.range(0.0, m.total_len()).mean();
        Ok(Descriptors {
            names: vec!["x".into(), "y".into()],
            rows: features
                .iter()
                .map(|f| {
                    let p = contour.points()[f.index];
                    vec![p.x - c.x, p.y - c.y]
                })
                .collect(),
        })
    }

    fn reversed(&self, descriptors: &Descriptors) -> Result<Descriptors, Error> {
        let mut d = descriptors.clone();
        d.rows.reverse();
        Ok(d)
    }

    fn costs(&self, source: &Descriptors, target: &Descriptors) -> Result<CostTables, Error> {
        let sq =
            |a: &[f64], b: &[f64]| -> f64 { a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum() };
        Ok(CostTables {
            similarity: CostMatrix::from_fn(source.len(), target.len(), |i, j| {
                sq(&source.rows[i], &target.rows[j])
            }),
            discard_source: vec![f64::INFINITY; source.len()],
            discard_target: vec![f64::INFINITY; target.len()],
        })
    }
}

/// Pairs source feature `i` with target feature `round(i n / m) + b` for the offset `b` of
/// least total similarity cost (closed contours), or end to end in the cheaper orientation
/// (open contours). With equal counts this is flubber's best rotation.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CyclicOffset {}

shapemorph_core::register_stage!(
    Matcher,
    "cyclic-offset",
    "index pairing at the best cyclic offset (flubber-style baseline)"
);

#[typetag::serde(name = "cyclic-offset")]
impl Matcher for CyclicOffset {
    fn match_features(&self, problem: &MatchProblem<'_>) -> Result<Matching, Error> {
        let t = problem.forward;
        let m = t.similarity.rows;
        let n = t.similarity.cols;
        if m == 0 || n == 0 {
            return Err(Error::Stage {
                stage: "cyclic-offset".into(),
                message: "nothing to match".into(),
            });
        }
        if problem.closed {
            let map: Vec<usize> = (0..m).map(|i| ((i * n + m / 2) / m) % n).collect();
            let mut best = (f64::INFINITY, 0usize);
            for b in 0..n {
                let c: f64 = (0..m).map(|i| t.similarity.get(i, (map[i] + b) % n)).sum();
                if c < best.0 {
                    best = (c, b);
                }
            }
            let b = best.1;
            let pairs: Vec<FeaturePair> = (0..m)
                .map(|i| {
                    let j = (map[i] + b) % n;
                    FeaturePair {
                        source: i,
                        target: j,
                        cost: t.similarity.get(i, j),
                    }
                })
                .collect();
            return Ok(Matching::from_pairs(
                pairs,
                m,
                n,
                best.0,
                Alignment::Cyclic {
                    source_start: 0,
                    target_start: b % n,
                },
            ));
        }
        let map = |i: usize| -> usize {
            if m == 1 {
                0
            } else {
                (i * (n - 1) + (m - 1) / 2) / (m - 1)
            }
        };
        let cost_of =
            |tab: &CostTables| -> f64 { (0..m).map(|i| tab.similarity.get(i, map(i))).sum() };
        let fwd = cost_of(t);
        let rev = problem.reversed.map(cost_of).unwrap_or(f64::INFINITY);
        let reversed = rev < fwd;
        let tab = if reversed {
            problem.reversed.unwrap_or(t)
        } else {
            t
        };
        let pairs = (0..m)
            .map(|i| {
                let k = map(i);
                FeaturePair {
                    source: i,
                    target: if reversed { n - 1 - k } else { k },
                    cost: tab.similarity.get(i, k),
                }
            })
            .collect();
        Ok(Matching::from_pairs(
            pairs,
            m,
            n,
            fwd.min(rev),
            Alignment::Open { reversed },
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use shapemorph_core::CostMatrix;

    fn tables(m: usize, n: usize, f: impl FnMut(usize, usize) -> f64) -> CostTables {
        CostTables {
            similarity: CostMatrix::from_fn(m, n, f),
            discard_source: vec![f64::INFINITY; m],
            discard_target: vec![f64::INFINITY; n],
        }
    }

    #[test]
    fn finds_the_offset() {
        // Costs are zero exactly on the diagonal shifted by 3.
        let t = tables(8, 8, |i, j| if j == (i + 3) % 8 { 0.0 } else { 1.0 });
        let m = CyclicOffset::default()
            .match_features(&MatchProblem {
                closed: true,
                forward: &t,
                reversed: None,
            })
            .unwrap();
        assert_eq!(m.cost, 0.0);
        assert_eq!(
            m.alignment,
            Alignment::Cyclic {
                source_start: 0,
                target_start: 3
            }
        );
        assert!(m.pairs.iter().all(|p| p.target == (p.source + 3) % 8));
    }

    #[test]
    fn open_picks_the_cheaper_orientation() {
        let fwd = tables(3, 3, |_, _| 1.0);
        let rev = tables(3, 3, |i, j| if i == j { 0.0 } else { 1.0 });
        let m = CyclicOffset::default()
            .match_features(&MatchProblem {
                closed: false,
                forward: &fwd,
                reversed: Some(&rev),
            })
            .unwrap();
        assert_eq!(m.alignment, Alignment::Open { reversed: true });
        let targets: Vec<usize> = m.pairs.iter().map(|p| p.target).collect();
        assert_eq!(targets, vec![2, 1, 0]);
    }
}

//! `"turning-angle"`: the local turning angle at every feature, the cost of the sample-level
//! dynamic programs the paper compares with (paper §1.1, §5: DP over all samples with a local
//! cost; Cohen, Elber & Barequet 1997 use tangent directions, Sebastian, Klein & Kimia 2003
//! bending angles).
//!
//! For a feature at polyline arc length `s` the angle is the total turning of the sample
//! polyline within the window `(s - w, s + w)`, `w = window · L` (`L` the length of the sample
//! polyline): the sum of the signed exterior angles of the samples there, i.e. the change of
//! heading across the window. It measures the same turn however densely the contour is
//! sampled: a polygon corner of exterior angle `α` gives `α` at every sample closer than `w`
//! to it, whatever their offsets; on a smooth curve it tends to `∫ κ ds` over the window.
//! Left turns (convex corners of a counter-clockwise contour) are positive; two sharp turns
//! inside one window may add up past `π`. On an open contour the window is clipped at the
//! ends, which do not turn.
//!
//! (The angle between the chords to `p(s ± w)` was tried first: it varies continuously with
//! a sample's offset from a corner, so two samplings of one corner disagree by up to about a
//! radian at the samples next to it, which swamped real differences between corners.)
//!
//! Descriptor columns: `turning_angle` (radians) and `step`, the arc-length fraction from the
//! feature to the next one (closed contours wrap; the last feature of an open contour has 0).
//!
//! Costs: `SimCost(S_i, T_j) = |θ(S_i) - θ(T_j)|`, deliberately unweighted by the segment
//! lengths (the angle is already density independent; a weighting only rescales the total),
//! and `DisCost = gap` for every feature (default 0.5 rad, a fixed price so that a skip is
//! preferred to a pair only when the two turns differ by more than about 29°).

use serde::{Deserialize, Serialize};
use shapemorph_core::geom::turning_angle;
use shapemorph_core::{
    check_range, check_range_open_low, CostMatrix, CostTables, Descriptor, Descriptors, Error,
    Feature, SampledContour, SpecError,
};

/// Local turning angle over an arc-length window, with a fixed skip price.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TurningAngle {
    /// Half-width of the window, as a fraction of the perimeter (default 0.01, in (0, 0.25]).
    pub window: f64,
    /// Discard cost of every feature, in radians (default 0.5, in [0, 1e6]).
    pub gap: f64,
}

impl Default for TurningAngle {
    fn default() -> Self {
        TurningAngle {
            window: 0.01,
            gap: 0.5,
        }
    }
}

shapemorph_core::register_stage!(
    Descriptor,
    "turning-angle",
    "local turning angle over an arc-length window; |Δθ| (sample-level DP baseline)"
);

const ANGLE: &str = "turning_angle";
const STEP: &str = "step";

/// Signed angle from `u` to `v` in `(-π, π]` ([`turning_angle`]); 0 when either is
/// degenerate (the product of the lengths at most 1e-24).
fn signed_angle(u: kurbo::Vec2, v: kurbo::Vec2) -> f64 {
    if u.hypot() * v.hypot() <= 1e-24 {
        return 0.0;
    }
    turning_angle(u, v)
}

/// The sample polyline's turning function: the arc length of every sample and the prefix sums
/// of the signed exterior angles at the samples.
struct Turning {
    arcs: Vec<f64>,
    /// `prefix[k]` is the sum of the exterior angles of samples `0 .. k`.
    prefix: Vec<f64>,
    len: f64,
    closed: bool,
}

impl Turning {
    fn new(contour: &SampledContour) -> Turning {
        let p = contour.points();
        let n = p.len();
        let closed = contour.is_closed();
        let mut prefix = Vec::with_capacity(n + 1);
        let mut acc = 0.0;
        prefix.push(acc);
        for k in 0..n {
            let turn = if closed && n >= 3 {
                signed_angle(p[k] - p[(k + n - 1) % n], p[(k + 1) % n] - p[k])
            } else if !closed && k > 0 && k + 1 < n {
                signed_angle(p[k] - p[k - 1], p[k + 1] - p[k])
            } else {
                0.0
            };
            acc += turn;
            prefix.push(acc);
        }
        Turning {
            arcs: (0..n).map(|k| contour.moments().arc_at(k)).collect(),
            prefix,
            len: contour.polyline_len(),
            closed,
        }
    }

    /// Sum of the exterior angles of the samples with arc length strictly inside `(lo, hi)`,
    /// `0 <= lo <= hi <= len`.
    fn sum(&self, lo: f64, hi: f64) -> f64 {
        let a = self.arcs.partition_point(|&c| c <= lo);
        let b = self.arcs.partition_point(|&c| c < hi);
        if b > a {
            self.prefix[b] - self.prefix[a]
        } else {
            0.0
        }
    }

    /// The total turning of the polyline strictly within `w` of arc length `a` (paper §1.1's
    /// local cost; exterior angles, left turns positive). Boundaries are pulled in by a
    /// rounding margin so that a sample exactly `w` from a corner never sees it.
    fn around(&self, a: f64, w: f64) -> f64 {
        let eps = 1e-9 * self.len;
        let (lo, hi) = (a - w + eps, a + w - eps);
        if hi <= lo {
            return 0.0;
        }
        if !self.closed {
            return self.sum(lo.max(-1.0), hi.min(self.len + 1.0));
        }
        // Include the sample at arc 0 when the window wraps below 0.
        if lo < 0.0 {
            self.sum(lo + self.len, self.len) + self.sum(-1.0, hi)
        } else if hi > self.len {
            self.sum(lo, self.len) + self.sum(-1.0, hi - self.len)
        } else {
            self.sum(lo, hi)
        }
    }
}

fn column(d: &Descriptors, name: &str) -> Result<usize, Error> {
    let k = d.column(name).ok_or_else(|| Error::Stage {
        stage: "turning-angle".into(),
        message: format!("descriptors have no `{name}` column"),
    })?;
    if d.rows.iter().any(|r| r.len() <= k) {
        return Err(Error::Stage {
            stage: "turning-angle".into(),
            message: format!("a descriptor row has no `{name}` value"),
        });
    }
    Ok(k)
}

#[typetag::serde(name = "turning-angle")]
impl Descriptor for TurningAngle {
    fn validate(&self) -> Result<(), SpecError> {
        check_range_open_low("window", self.window, 0.0, 0.25)?;
        check_range("gap", self.gap, 0.0, 1e6)
    }

    fn describe(
        &self,
        contour: &SampledContour,
        features: &[Feature],
    ) -> Result<Descriptors, Error> {
        let len = contour.polyline_len();
        let samples = contour.samples();
        let n = features.len();
        let turning = Turning::new(contour);
        let w = self.window * len;
        let rows = features
            .iter()
            .enumerate()
            .map(|(k, f)| {
                let theta = turning.around(samples[f.index].s * len, w);
                let step = if k + 1 < n {
                    contour.forward_distance(f.index, features[k + 1].index)
                } else if contour.is_closed() && n > 1 {
                    contour.forward_distance(f.index, features[0].index)
                } else if contour.is_closed() {
                    1.0
                } else {
                    0.0
                };
                vec![theta, step]
            })
            .collect();
        Ok(Descriptors {
            names: vec![ANGLE.into(), STEP.into()],
            rows,
        })
    }

    /// Rows reversed, angles negated (a left turn is a right turn the other way), and each
    /// step is the one to the new next feature. The last row of an open contour has step 0,
    /// which is how an open contour is told from a closed one here.
    fn reversed(&self, descriptors: &Descriptors) -> Result<Descriptors, Error> {
        let a = column(descriptors, ANGLE)?;
        let s = column(descriptors, STEP)?;
        let rows = &descriptors.rows;
        let n = rows.len();
        let closed = rows.last().is_some_and(|r| r[s] > 0.0);
        let out = (0..n)
            .map(|k| {
                let mut r = rows[n - 1 - k].clone();
                r[a] = if r[a] == 0.0 { 0.0 } else { -r[a] };
                // New next feature of reversed row k is old row n - 2 - k (cyclically).
                r[s] = if k + 1 < n {
                    rows[n - 2 - k][s]
                } else if closed {
                    rows[n - 1][s]
                } else {
                    0.0
                };
                r
            })
            .collect();
        Ok(Descriptors {
            names: descriptors.names.clone(),
            rows: out,
        })
    }

    fn costs(&self, source: &Descriptors, target: &Descriptors) -> Result<CostTables, Error> {
        let sa = column(source, ANGLE)?;
        let ta = column(target, ANGLE)?;
        let s: Vec<f64> = source.rows.iter().map(|r| r[sa]).collect();
        let t: Vec<f64> = target.rows.iter().map(|r| r[ta]).collect();
        let mut data = Vec::with_capacity(s.len() * t.len());
        for &x in &s {
            data.extend(t.iter().map(|&y| (x - y).abs()));
        }
        Ok(CostTables {
            similarity: CostMatrix {
                rows: s.len(),
                cols: t.len(),
                data,
            },
            discard_source: vec![self.gap; s.len()],
            discard_target: vec![self.gap; t.len()],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::EverySample;
    use kurbo::Point;
    use shapemorph_core::{fixtures, Contour, FeatureDetector, SamplingParams};
    use std::f64::consts::{FRAC_PI_2, PI};

    fn sampled(points: &[Point], closed: bool, samples: usize) -> SampledContour {
        let c = Contour::from_points(points, closed).unwrap();
        SampledContour::new(&c, &SamplingParams { samples }).unwrap()
    }

    fn describe(c: &SampledContour) -> Descriptors {
        let f = EverySample::default().detect(c).unwrap();
        TurningAngle::default().describe(c, &f).unwrap()
    }

    #[test]
    fn square_corners_turn_a_quarter_and_edges_are_straight() {
        for samples in [64, 400] {
            let c = sampled(&fixtures::square(100.0), true, samples);
            let d = describe(&c);
            let mut total = 0.0;
            for (k, r) in d.rows.iter().enumerate() {
                let s = c.samples()[k];
                // Distance (perimeter fraction) to the nearest corner at s = 0, 1/4, 1/2, 3/4.
                let to_corner = (s.s * 4.0 - (s.s * 4.0).round()).abs() / 4.0;
                if to_corner < 0.0099 {
                    assert!(
                        (r[0] - FRAC_PI_2).abs() < 1e-9,
                        "near a corner {k}: {}",
                        r[0]
                    );
                } else if to_corner > 0.0101 {
                    assert!(r[0].abs() < 1e-9, "edge sample {k}: {}", r[0]);
                }
                total += r[1];
            }
            assert!((total - 1.0).abs() < 1e-9, "steps sum to the perimeter");
        }
    }

    #[test]
    fn clockwise_input_is_processed_counter_clockwise() {
        let mut sq = fixtures::square(10.0);
        sq.reverse();
        let c = sampled(&sq, true, 40);
        let d = describe(&c);
        let corners: Vec<f64> = (0..c.len())
            .filter(|&k| c.samples()[k].kind.is_inserted())
            .map(|k| d.rows[k][0])
            .collect();
        assert_eq!(corners.len(), 4);
        assert!(corners.iter().all(|a| (a - FRAC_PI_2).abs() < 1e-9));
    }

    #[test]
    fn the_angle_does_not_depend_on_the_sampling_density() {
        // The tip of a star: the same arc-length window whatever the sample count.
        let star = fixtures::star(5, 50.0, 20.0);
        let coarse = sampled(&star, true, 100);
        let fine = sampled(&star, true, 1000);
        let tip = |c: &SampledContour| describe(c).rows[0][0];
        assert_eq!(coarse.samples()[0].pos, fine.samples()[0].pos);
        assert!((tip(&coarse) - tip(&fine)).abs() < 1e-9);
        assert!(tip(&coarse) > 0.0, "a tip is a left turn");
    }

    #[test]
    fn reversed_matches_describing_the_reversed_polyline() {
        let pts = vec![
            Point::new(0.0, 0.0),
            Point::new(40.0, 0.0),
            Point::new(40.0, 30.0),
            Point::new(70.0, 10.0),
        ];
        let mut back = pts.clone();
        back.reverse();
        let fwd = describe(&sampled(&pts, false, 50));
        let rev = describe(&sampled(&back, false, 50));
        let r = TurningAngle::default().reversed(&fwd).unwrap();
        assert_eq!(r.len(), rev.len());
        for (a, b) in r.rows.iter().zip(&rev.rows) {
            assert!((a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9);
        }
        assert_eq!(fwd.rows[0][0], 0.0, "an end point does not turn");
        assert_eq!(fwd.rows.last().unwrap()[1], 0.0);
    }

    #[test]
    fn reversed_closed_keeps_steps_cyclic() {
        let c = sampled(&fixtures::l_shape(), true, 30);
        let d = describe(&c);
        let r = TurningAngle::default().reversed(&d).unwrap();
        let n = d.len();
        for k in 0..n {
            assert_eq!(r.rows[k][0], -d.rows[n - 1 - k][0]);
            // Reversed k -> k + 1 is old n-1-k -> n-2-k: the old step of n-2-k (cyclic).
            assert_eq!(r.rows[k][1], d.rows[(2 * n - 2 - k) % n][1]);
        }
        let twice = TurningAngle::default().reversed(&r).unwrap();
        assert_eq!(twice, d);
    }

    #[test]
    fn costs_are_angle_differences_and_gaps() {
        let d = |a: &[f64]| Descriptors {
            names: vec![ANGLE.into(), STEP.into()],
            rows: a.iter().map(|&x| vec![x, 0.1]).collect(),
        };
        let t = TurningAngle {
            window: 0.01,
            gap: 0.25,
        }
        .costs(&d(&[0.0, PI]), &d(&[-1.0, 0.5, 2.0]))
        .unwrap();
        assert_eq!(t.similarity.rows, 2);
        assert_eq!(t.similarity.get(0, 0), 1.0);
        assert_eq!(t.similarity.get(1, 2), PI - 2.0);
        assert_eq!(t.discard_source, vec![0.25; 2]);
        assert_eq!(t.discard_target, vec![0.25; 3]);
        t.check().unwrap();
    }

    #[test]
    fn validate_names_the_field() {
        let bad = TurningAngle {
            window: 0.0,
            ..TurningAngle::default()
        };
        assert!(bad.validate().unwrap_err().to_string().contains("window"));
        let bad = TurningAngle {
            gap: -1.0,
            ..TurningAngle::default()
        };
        assert!(bad.validate().unwrap_err().to_string().contains("gap"));
        TurningAngle::default().validate().unwrap();
    }
}

//! `"covariance"`: the paper's feature descriptors and matching costs (paper §2.1, §2.2,
//! §3.1, §3.2).
//!
//! Every feature point `P_i` is described by
//! - its *feature variation* `σ = ξ λ_N / (λ_N + λ_T)`: the length-weighted covariance of the
//!   contour over an arc-length window around it (the region of support), with the tangent
//!   eigenvector chosen by the window's chord, signed by convexity `ξ`;
//! - the variations `σ(ROL)`, `σ(ROR)` of its two *feature elements*, the arcs to the previous
//!   and to the next feature point, and their mean, the *feature side variation* `τ`;
//! - the lengths `ρ_L`, `ρ_R` of those elements as fractions of the whole contour, and their
//!   mean, the *feature size* `ρ`.
//!
//! All of them are invariant under translation, rotation, uniform scale, the start point and
//! the sampling density. Describing `k` features costs O(k log n) on `n` samples (prefix sums
//! of the polyline's moments); the cost tables of `m` against `n` features cost O(mn).
//!
//! **On a smoothed copy (the default; a measured change from the paper, which describes
//! the raw samples).** The covariances, windows and
//! lengths are taken on the polyline smoothed by an arc-length Gaussian (standard deviation
//! `smoothing`, 0.8% of the perimeter, as the detector's), lengths measured along it. On a
//! closed contour that is the smoothed curve on a grid of its own (a point every eighth of
//! the deviation, the features' points inserted: `shapemorph_core::smooth_marked`), so a
//! polygon's values do not depend on the sampling density to within rounding, and describing
//! costs the same at 8192 samples as at 512; on an open one, the smoothed samples with points
//! added between those far apart.
//! On the raw samples, boundary noise adds its variance to `λ_N` and its zig-zag to the
//! element lengths. Measured by `eval accuracy` (share of pairs within 2.5% of the perimeter
//! against resampled noisy copies, with the `ipan` detector measuring in the smoothed unit): raw descriptors
//! 97.9 / 97.2 / 91.7 / 82.0 / 57.5 (clean / 0.1% / 0.3% / 0.5% / 1% noise), smoothed
//! 99.5 / 97.7 / 91.9 / 86.9 / 69.3; warp 94.1 -> 94.2. `smoothing = 0` gives the paper's
//! descriptor on the raw samples, with the closed forms below.
//!
//! **Noise and the discard cost (`noise_threshold`, `noise_discard`; a measured change from
//! the paper).** Which terms boundary noise moves, measured by `eval accuracy`'s protocol
//! (239 Kimia-99 and MPEG-7 shapes against resampled, moved, noisy copies): for each source
//! feature with a target feature within 2.5% of the perimeter of its true image, the mean
//! difference of each term between the two, against that between the source feature and the
//! target's other features (more than 5% away), and the share of such wrong partners the
//! true one is nearer than (clean / 0.3% / 1% noise):
//!
//! | term | true pair | wrong pair | true nearer |
//! |---|---|---|---|
//! | `σ` | 0.008 / 0.041 / 0.098 | 0.35 / 0.35 / 0.40 | 98% / 93% / 86% |
//! | `σ(ROL)`, `σ(ROR)` | 0.004 / 0.014 / 0.022 | 0.025 / 0.028 / 0.027 | 93% / 72% / 58% |
//! | `ρ_L`, `ρ_R` | 0.003 / 0.013 / 0.025 | 0.042 / 0.042 / 0.046 | 95% / 81% / 72% |
//!
//! The side variation and the sizes depend on the neighbouring features, and noise moves
//! those: it is the features that shift (at 0.5% noise a quarter of the source corners have
//! their nearest target feature 1-2.5% of the perimeter away, 9% more than 2.5%), more than
//! the descriptor values at a place. A feature whose partner has moved away is then paired
//! with a neighbour rather than dropped, because the paper's discard cost charges its size
//! `ω_ρ ρ` however plain it is: a flat feature on a smooth arc is as dear to drop as a
//! corner of the same span. So on a contour whose estimated noise passes `noise_threshold`
//! (0: any estimate; an outline of few vertices, vector art, estimates 0 and keeps the
//! paper's cost exactly), the size term of the discard cost is weighed by `noise_discard`
//! (0.25). The estimate travels with the descriptors as the [`NOISE_COLUMN`] (only on such
//! a contour), and each side's discard costs follow their own contour's. Measured by `eval
//! accuracy` (within 2.5%, clean / 0.1 / 0.3 / 0.5 / 1 / 2% noise): 99.7 / 96.0 / 92.1 /
//! 88.1 / 78.1 / 41.7 with the paper's cost, 99.9 / 96.2 / 92.9 / 89.3 / 79.0 / 42.9 with
//! 0.25 (warp 93.6 -> 93.9, traced 256 / 64 px 99.0 / 91.9 -> 99.1 / 92.2), with 1% fewer
//! pairs; the right pairs stay as many (the pairs it drops are wrong ones). Tuned on the
//! even-numbered shapes over three seeds, checked on the odd ones (noise 0.3%: 91.8 -> 92.6,
//! 1%: 75.9 -> 76.9); 0.1 and 0 gain a little more share but drop right pairs too, and
//! thresholds of 0.1-0.4% gain less. The bundled example shapes (vector art) match byte for
//! byte as before. Measured and not kept: taking the noise's expected residual variance
//! off `λ_N` (no gain; more than that loses at 1-2% noise), and describing a noisy
//! contour on a copy smoothed to its noise (the two sides are then described at different
//! scales: 1% noise 76 -> 70% at 1.5 times the noise).
//!
//! Conventions: an end of an open contour has one element, the missing one counts as `σ = 0`,
//! `ρ = 0`. A closed contour with a single feature has the whole loop as both its elements
//! (`ρ_L = ρ_R = 1`).

mod costs;
mod region;

pub use costs::{discard_cost, similarity_cost, FeatureRow};
pub use region::{FeatureElement, RegionOfSupport, MIN_CHORD_FRACTION};

use serde::{Deserialize, Serialize};
use shapemorph_core::{
    check_range, check_range_open_low, CostMatrix, CostTables, Descriptor, Descriptors, Error,
    Feature, PolylineMoments, SampledContour, SpecError,
};

/// The type tag of this stage.
pub const TAG: &str = "covariance";

/// Column names of the descriptor rows, in order: `σ`, `σ(ROL)`, `σ(ROR)`, `τ`, `ρ_L`, `ρ_R`,
/// `ρ`.
pub const COLUMNS: [&str; 7] = [
    "feature_variation",
    "left_variation",
    "right_variation",
    "side_variation",
    "left_size",
    "right_size",
    "size",
];

/// The name of the column that carries the contour's estimated boundary noise
/// (`shapemorph_core::smoothing::noise_level`, a fraction of the smoothed length), the same
/// on every row, after the [`COLUMNS`]: present only where the estimate passes
/// [`CovarianceDescriptor::noise_threshold`] (see "Noise and the discard cost" in the crate
/// docs), so a clean outline's descriptors are exactly the paper's columns.
///
/// ```
/// use shapemorph_core::kurbo::Point;
/// use shapemorph_core::{Contour, Descriptor, Feature, FeatureKind, SampledContour, SamplingParams};
/// use shapemorph_covariance::{CovarianceDescriptor, COLUMNS, NOISE_COLUMN};
///
/// let corners = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)].map(|(x, y)| Point::new(x, y));
/// let square = Contour::polygon(&corners).unwrap();
/// let c = SampledContour::new(&square, &SamplingParams::default()).unwrap();
/// let f = [Feature { index: 0, kind: FeatureKind::Corner, strength: 1.0 }];
/// // A polygon of four vertices estimates no noise: the paper's columns only.
/// let d = CovarianceDescriptor::default().describe(&c, &f).unwrap();
/// assert_eq!(d.names, COLUMNS);
/// assert!(d.column(NOISE_COLUMN).is_none());
/// ```
pub const NOISE_COLUMN: &str = "noise";

/// How far the weights may be from summing to 1.
pub const WEIGHT_SUM_TOLERANCE: f64 = 1e-9;

/// The paper's covariance descriptor (paper §2.1, §2.2) and its costs (paper §3.1, §3.2).
///
/// ```
/// use shapemorph_core::kurbo::Point;
/// use shapemorph_core::{Contour, Descriptor, Feature, FeatureKind, SampledContour, SamplingParams};
/// use shapemorph_covariance::CovarianceDescriptor;
///
/// // A square, features at its four corners.
/// let square = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)].map(|(x, y)| Point::new(x, y));
/// let c = SampledContour::new(&Contour::polygon(&square).unwrap(), &SamplingParams::default()).unwrap();
/// let features: Vec<Feature> = (0..c.len())
///     .filter(|&k| c.samples()[k].kind.is_inserted())
///     .map(|index| Feature { index, kind: FeatureKind::Corner, strength: 0.0 })
///     .collect();
/// // On the raw samples (no smoothing, the default) the values have closed forms.
/// let d = CovarianceDescriptor { smoothing: 0.0, ..CovarianceDescriptor::default() };
/// let rows = d.describe(&c, &features).unwrap();
/// let sigma = rows.column("feature_variation").unwrap();
/// let size = rows.column("size").unwrap();
/// for row in &rows.rows {
///     // A convex right angle: r = 1 / (1 + 4 tan²(45°)) = 1/5; each side is a quarter.
///     assert!((row[sigma] - 0.2).abs() < 1e-9);
///     assert!((row[size] - 0.25).abs() < 1e-12);
/// }
/// // Matching the square against itself costs nothing.
/// let costs = d.costs(&rows, &rows).unwrap();
/// assert_eq!(costs.similarity.get(2, 2), 0.0);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CovarianceDescriptor {
    /// Half-width of the region of support on each side of a feature point, as a fraction of
    /// the perimeter, in `(0, 0.5]` (default 0.05; the paper's `h` of 20-30 samples at a 2 px
    /// spacing, made independent of size and density).
    pub support: f64,
    /// `ω_σ`, weight of the feature variation difference (default 1/3, paper §5).
    pub w_sigma: f64,
    /// `ω_τ`, weight of the side variation difference (default 1/3, paper §5).
    pub w_tau: f64,
    /// `ω_ρ`, weight of the size difference (default 1/3, paper §5).
    pub w_rho: f64,
    /// Standard deviation of the arc-length Gaussian that smooths the copy of the samples the
    /// descriptors are measured on, as a fraction of the perimeter, in `[0, 0.1]` (default
    /// 0.008, the detector's: the measured better choice under noise, see the crate docs; 0
    /// measures on the raw samples, as the paper does).
    pub smoothing: f64,
    /// The boundary noise, estimated from the contour itself as a fraction of its smoothed
    /// length (`shapemorph_core::smoothing::noise_level` at `smoothing`), above which the
    /// contour's discard costs weigh the feature size by `noise_discard`, in `[0, 1]`
    /// (default 0: any outline with an estimate, which an outline of few vertices, vector
    /// art, does not have; 1: never). See "Noise and the discard cost" in the crate docs.
    pub noise_threshold: f64,
    /// On a contour whose noise passes `noise_threshold`, the weight of the size term in the
    /// discard cost relative to the paper's (`ω_ρ ρ`), in `[0, 1]` (default 0.25, measured;
    /// 1 is the paper's cost everywhere).
    pub noise_discard: f64,
}

impl Default for CovarianceDescriptor {
    fn default() -> Self {
        CovarianceDescriptor {
            support: 0.05,
            w_sigma: 1.0 / 3.0,
            w_tau: 1.0 / 3.0,
            w_rho: 1.0 / 3.0,
            smoothing: 0.008,
            noise_threshold: 0.0,
            noise_discard: 0.25,
        }
    }
}

shapemorph_core::register_stage!(
    Descriptor,
    "covariance",
    "covariance feature variation, side variation and size over arc-length windows (the paper's)"
);

fn stage_error(message: impl Into<String>) -> Error {
    Error::Stage {
        stage: TAG.into(),
        message: message.into(),
    }
}

impl CovarianceDescriptor {
    /// The descriptor row of every feature, as typed values.
    pub fn feature_rows(
        &self,
        contour: &SampledContour,
        features: &[Feature],
    ) -> Result<Vec<FeatureRow>, Error> {
        Descriptor::validate(self).map_err(|e| Error::Spec(e.in_section("descriptor")))?;
        let n = contour.len();
        for (k, f) in features.iter().enumerate() {
            if f.index >= n {
                return Err(stage_error(format!(
                    "feature {k} is at sample {}, the contour has {n} samples",
                    f.index
                )));
            }
            if k > 0 && f.index <= features[k - 1].index {
                return Err(stage_error(format!(
                    "features must be strictly ascending by sample index: feature {k} is at \
                     sample {} after sample {}",
                    f.index,
                    features[k - 1].index
                )));
            }
        }
        let total = contour.polyline_len();
        if !(total > 0.0 && total.is_finite()) {
            return Err(stage_error(format!(
                "the sample polyline has length {total}"
            )));
        }
        let closed = contour.is_closed();
        // The polyline the descriptors are measured on: the raw samples, or the smoothed
        // curve at a resolution of its own (`smooth_marked`: the same at any sampling
        // density); `at[t]` is feature `t`'s vertex on it, and lengths are measured along it.
        let smoothed;
        let own;
        let (pm, pts, at, total) = if self.smoothing > 0.0 {
            let marks: Vec<usize> = features.iter().map(|f| f.index).collect();
            smoothed = shapemorph_core::smooth_marked(contour, self.smoothing, &marks);
            own = PolylineMoments::new(&smoothed.0, closed);
            let t = own.total_len();
            (&own, &smoothed.0[..], smoothed.1, t)
        } else {
            let at = features.iter().map(|f| f.index).collect();
            (contour.moments(), contour.points(), at, total)
        };
        let k = features.len();
        // gaps[t]: the element from feature t forward to the next one (ROR of t, ROL of t + 1);
        // on a closed contour the last wraps to the first, and a single feature's is the loop.
        let gap_count = if closed { k } else { k.saturating_sub(1) };
        let mut gaps = Vec::with_capacity(gap_count);
        for t in 0..gap_count {
            let e = FeatureElement::on(pm, pts, at[t], at[(t + 1) % k])
                .ok_or_else(|| stage_error("feature outside the contour"))?;
            gaps.push((e.variation(), e.size(total)));
        }
        let mut rows = Vec::with_capacity(k);
        for t in 0..k {
            let ros = RegionOfSupport::on(pm, pts, closed, at[t], self.support)
                .ok_or_else(|| stage_error("feature outside the contour"))?;
            let left = if closed {
                gaps[(t + k - 1) % k]
            } else if t > 0 {
                gaps[t - 1]
            } else {
                (0.0, 0.0)
            };
            let right = if t < gap_count { gaps[t] } else { (0.0, 0.0) };
            rows.push(FeatureRow {
                feature_variation: ros.feature_variation(),
                left_variation: left.0,
                right_variation: right.0,
                side_variation: 0.5 * (left.0 + right.0),
                left_size: left.1,
                right_size: right.1,
                size: 0.5 * (left.1 + right.1),
            });
        }
        Ok(rows)
    }
}

impl CovarianceDescriptor {
    /// The contour's estimated boundary noise where it passes `noise_threshold` and the
    /// discard cost depends on it (`noise_discard` below 1, a smoothed copy); `None`
    /// elsewhere.
    fn noise(&self, contour: &SampledContour) -> Option<f64> {
        if self.noise_discard >= 1.0 || self.noise_threshold >= 1.0 || self.smoothing <= 0.0 {
            return None;
        }
        let level = shapemorph_core::smoothing::noise_level(contour, self.smoothing);
        (level > self.noise_threshold).then_some(level)
    }
}

/// The value of the [`NOISE_COLUMN`] of `d` (the same on every row; the first row's), or
/// `None` without that column or without rows.
fn noise_of(d: &Descriptors, what: &str) -> Result<Option<f64>, Error> {
    let Some(c) = d.column(NOISE_COLUMN) else {
        return Ok(None);
    };
    let Some(row) = d.rows.first() else {
        return Ok(None);
    };
    match row.get(c) {
        Some(v) if v.is_finite() && *v >= 0.0 => Ok(Some(*v)),
        Some(v) => Err(stage_error(format!(
            "{what} descriptor row 0, `{NOISE_COLUMN}` is {v}: it must be a finite number, not negative"
        ))),
        None => Err(stage_error(format!(
            "{what} descriptor row 0 has {} values for {} columns",
            row.len(),
            d.names.len()
        ))),
    }
}

/// The typed rows of `d`, columns looked up by name.
fn parse(d: &Descriptors, what: &str) -> Result<Vec<FeatureRow>, Error> {
    let mut idx = [0usize; 7];
    for (slot, name) in idx.iter_mut().zip(COLUMNS) {
        *slot = d.column(name).ok_or_else(|| {
            stage_error(format!(
                "the {what} descriptors have no `{name}` column (columns: {:?}): they come from \
                 another descriptor stage",
                d.names
            ))
        })?;
    }
    d.rows
        .iter()
        .enumerate()
        .map(|(r, row)| {
            let get = |c: usize| -> Result<f64, Error> {
                let v = *row.get(idx[c]).ok_or_else(|| {
                    stage_error(format!(
                        "{what} descriptor row {r} has {} values for {} columns",
                        row.len(),
                        d.names.len()
                    ))
                })?;
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(stage_error(format!(
                        "{what} descriptor row {r}, `{}` is {v}",
                        COLUMNS[c]
                    )))
                }
            };
            Ok(FeatureRow {
                feature_variation: get(0)?,
                left_variation: get(1)?,
                right_variation: get(2)?,
                side_variation: get(3)?,
                left_size: get(4)?,
                right_size: get(5)?,
                size: get(6)?,
            })
        })
        .collect()
}

fn to_descriptors(rows: &[FeatureRow]) -> Descriptors {
    Descriptors {
        names: COLUMNS.iter().map(|s| (*s).to_owned()).collect(),
        rows: rows.iter().map(FeatureRow::to_vec).collect(),
    }
}

#[typetag::serde(name = "covariance")]
impl Descriptor for CovarianceDescriptor {
    fn validate(&self) -> Result<(), SpecError> {
        check_range_open_low("support", self.support, 0.0, 0.5).map_err(|e| {
            SpecError::new(
                e.field,
                format!("{} (a fraction of the perimeter)", e.message),
            )
        })?;
        check_range("smoothing", self.smoothing, 0.0, 0.1)?;
        check_range("noise_threshold", self.noise_threshold, 0.0, 1.0)?;
        check_range("noise_discard", self.noise_discard, 0.0, 1.0)?;
        for (field, w) in [
            ("w_sigma", self.w_sigma),
            ("w_tau", self.w_tau),
            ("w_rho", self.w_rho),
        ] {
            check_range(field, w, 0.0, 1.0)?;
        }
        let sum = self.w_sigma + self.w_tau + self.w_rho;
        if (sum - 1.0).abs() > WEIGHT_SUM_TOLERANCE {
            return Err(SpecError::new(
                "w_sigma",
                format!(
                    "the weights w_sigma + w_tau + w_rho must sum to 1 (within \
                     {WEIGHT_SUM_TOLERANCE}), got {} + {} + {} = {sum}",
                    self.w_sigma, self.w_tau, self.w_rho
                ),
            ));
        }
        Ok(())
    }

    fn describe(
        &self,
        contour: &SampledContour,
        features: &[Feature],
    ) -> Result<Descriptors, Error> {
        let mut d = to_descriptors(&self.feature_rows(contour, features)?);
        if let Some(level) = self.noise(contour) {
            d.names.push(NOISE_COLUMN.to_owned());
            for row in &mut d.rows {
                row.push(level);
            }
        }
        Ok(d)
    }

    fn reversed(&self, descriptors: &Descriptors) -> Result<Descriptors, Error> {
        let rows: Vec<FeatureRow> = parse(descriptors, "given")?
            .iter()
            .rev()
            .map(FeatureRow::reversed)
            .collect();
        let mut d = to_descriptors(&rows);
        if let Some(level) = noise_of(descriptors, "given")? {
            d.names.push(NOISE_COLUMN.to_owned());
            for row in &mut d.rows {
                row.push(level);
            }
        }
        Ok(d)
    }

    fn costs(&self, source: &Descriptors, target: &Descriptors) -> Result<CostTables, Error> {
        Descriptor::validate(self).map_err(|e| Error::Spec(e.in_section("descriptor")))?;
        let s = parse(source, "source")?;
        let t = parse(target, "target")?;
        let w = [self.w_sigma, self.w_tau, self.w_rho];
        // The discard weights of each side: the size term weighed down on a noisy contour.
        let discard_w = |d: &Descriptors, what: &str| -> Result<[f64; 3], Error> {
            Ok(match noise_of(d, what)? {
                Some(level) if level > self.noise_threshold => {
                    [w[0], w[1], w[2] * self.noise_discard]
                }
                _ => w,
            })
        };
        let (ws, wt) = (discard_w(source, "source")?, discard_w(target, "target")?);
        Ok(CostTables {
            similarity: CostMatrix::from_fn(s.len(), t.len(), |i, j| {
                similarity_cost(&s[i], &t[j], w)
            }),
            discard_source: s.iter().map(|r| discard_cost(r, ws)).collect(),
            discard_target: t.iter().map(|r| discard_cost(r, wt)).collect(),
        })
    }
}

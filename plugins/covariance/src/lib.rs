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
}

impl Default for CovarianceDescriptor {
    fn default() -> Self {
        CovarianceDescriptor {
            support: 0.05,
            w_sigma: 1.0 / 3.0,
            w_tau: 1.0 / 3.0,
            w_rho: 1.0 / 3.0,
            smoothing: 0.008,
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
        Ok(to_descriptors(&self.feature_rows(contour, features)?))
    }

    fn reversed(&self, descriptors: &Descriptors) -> Result<Descriptors, Error> {
        let rows: Vec<FeatureRow> = parse(descriptors, "given")?
            .iter()
            .rev()
            .map(FeatureRow::reversed)
            .collect();
        Ok(to_descriptors(&rows))
    }

    fn costs(&self, source: &Descriptors, target: &Descriptors) -> Result<CostTables, Error> {
        Descriptor::validate(self).map_err(|e| Error::Spec(e.in_section("descriptor")))?;
        let s = parse(source, "source")?;
        let t = parse(target, "target")?;
        let w = [self.w_sigma, self.w_tau, self.w_rho];
        Ok(CostTables {
            similarity: CostMatrix::from_fn(s.len(), t.len(), |i, j| {
                similarity_cost(&s[i], &t[j], w)
            }),
            discard_source: s.iter().map(|r| discard_cost(r, w)).collect(),
            discard_target: t.iter().map(|r| discard_cost(r, w)).collect(),
        })
    }
}

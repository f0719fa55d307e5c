//! `"ipan"`: the paper's feature detector (paper §2, §5).
//!
//! Every sample of the contour is a candidate. Corners are chosen among them by IPAN99
//! (Chetverikov & Szabo 1999) run on a copy of the samples smoothed by an arc-length
//! Gaussian, then moved onto a nearby inserted point (polygon vertex, curve join) so that a
//! polygon's corners are reported exactly at its vertices. Both ends of an open contour are
//! always features. A contour with too few corners (a circle, an ellipse, a smooth blob) gets
//! *virtual* features so that the polygon through the features approximates it within a
//! tolerance (paper §5).
//!
//! All lengths are fractions of the perimeter, so the result does not depend on the shape's
//! size, position or orientation.
//!
//! ```
//! use shapemorph_core::{fixtures, Contour, FeatureDetector, FeatureKind, SampledContour, SamplingParams};
//! let c = Contour::polygon(&fixtures::square(10.0)).unwrap();
//! let s = SampledContour::new(&c, &SamplingParams::default()).unwrap();
//! let f = shapemorph_ipan::Ipan::default().detect(&s).unwrap();
//! assert_eq!(f.len(), 4);
//! assert!(f.iter().all(|f| f.kind == FeatureKind::Corner));
//! ```

mod corners;
mod smooth;
mod virtuals;

use serde::{Deserialize, Serialize};
use shapemorph_core::{
    check_range, check_range_open_low, Error, Feature, FeatureDetector, FeatureKind,
    SampledContour, SpecError, MAX_SAMPLES,
};

use crate::corners::IpanParams;

/// The paper's feature detector: IPAN99 corners over every sample of a smoothed copy, the
/// ends of open contours, and virtual features where the corners alone do not approximate
/// the contour (paper §2, §5).
///
/// Lengths are fractions of the perimeter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Ipan {
    /// IPAN's `d_min`: the nearest a triangle's side point may be (Euclidean; default 0.01).
    /// Also the reach of the snap to an inserted point (arc length).
    pub d_min: f64,
    /// IPAN's `d_max`: the farthest a triangle's side point may be (Euclidean; default 0.02).
    /// Also the reach of non-maximum suppression (arc length).
    pub d_max: f64,
    /// IPAN's `α_max` in degrees: the widest opening angle that still makes a corner
    /// (default 150).
    pub alpha_max: f64,
    /// Standard deviation of the arc-length Gaussian that smooths the copy IPAN runs on
    /// (default 0.008; 0 turns smoothing off).
    pub smoothing: f64,
    /// Douglas-Peucker tolerance for virtual features: the largest distance of a sample from
    /// the polygon through the features (default 0.02).
    pub virtual_tolerance: f64,
    /// The fewest features a closed contour gets, counting virtual ones (default 4; at least
    /// 3, the fewest that make a polygon). Open contours have at least their two ends.
    pub min_features: usize,
}

impl Default for Ipan {
    fn default() -> Self {
        Ipan {
            d_min: 0.01,
            d_max: 0.02,
            alpha_max: 150.0,
            smoothing: 0.008,
            virtual_tolerance: 0.02,
            min_features: 4,
        }
    }
}

shapemorph_core::register_stage!(
    Detector,
    "ipan",
    "IPAN99 corners over every sample of a smoothed copy, plus virtual features (paper §2, §5)"
);

impl Ipan {
    /// The corner pass alone (no endpoints, no virtual features): IPAN99 on the smoothed
    /// samples, non-maximum suppression, the snap to inserted points. Sorted by index, each
    /// with its sharpness `π - α` in radians.
    pub fn corners(&self, contour: &SampledContour) -> Result<Vec<Feature>, Error> {
        self.validate()?;
        Ok(self.corner_pass(contour))
    }

    fn corner_pass(&self, c: &SampledContour) -> Vec<Feature> {
        let smoothed = smooth::smooth(c, self.smoothing);
        let params = IpanParams {
            d_min: self.d_min,
            d_max: self.d_max,
            alpha_max: self.alpha_max.to_radians(),
        };
        let sharp = corners::sharpness(c, &smoothed, &params);
        let mut out: Vec<Feature> = corners::suppress(c, &sharp, self.d_max)
            .into_iter()
            .map(|k| Feature {
                index: corners::snap(c, &sharp, k.index, self.d_min),
                kind: FeatureKind::Corner,
                strength: k.sharpness,
            })
            .collect();
        // Two corners may snap to one vertex: keep the sharper.
        out.sort_by(|a, b| {
            a.index
                .cmp(&b.index)
                .then(b.strength.total_cmp(&a.strength))
        });
        out.dedup_by_key(|f| f.index);
        out
    }
}

#[typetag::serde(name = "ipan")]
impl FeatureDetector for Ipan {
    fn validate(&self) -> Result<(), SpecError> {
        check_range_open_low("d_max", self.d_max, 0.0, 0.5)?;
        if !self.d_min.is_finite() || self.d_min <= 0.0 || self.d_min >= self.d_max {
            return Err(SpecError::new(
                "d_min",
                format!(
                    "must be a finite number in (0, d_max) = (0, {}), got {}",
                    self.d_max, self.d_min
                ),
            ));
        }
        if !self.alpha_max.is_finite() || self.alpha_max <= 0.0 || self.alpha_max >= 180.0 {
            return Err(SpecError::new(
                "alpha_max",
                format!(
                    "must be a finite angle in degrees in (0, 180), got {}",
                    self.alpha_max
                ),
            ));
        }
        check_range("smoothing", self.smoothing, 0.0, 0.1)?;
        check_range_open_low("virtual_tolerance", self.virtual_tolerance, 0.0, 1.0)?;
        if self.min_features < 3 || self.min_features > MAX_SAMPLES {
            return Err(SpecError::new(
                "min_features",
                format!(
                    "must be an integer in [3, {MAX_SAMPLES}] (a closed contour needs 3 features \
                     for a polygon), got {}",
                    self.min_features
                ),
            ));
        }
        Ok(())
    }

    fn detect(&self, contour: &SampledContour) -> Result<Vec<Feature>, Error> {
        FeatureDetector::validate(self)?;
        let n = contour.len();
        if n == 0 {
            return Err(Error::Stage {
                stage: "ipan".into(),
                message: "the contour has no samples".into(),
            });
        }
        let mut features = self.corner_pass(contour);
        if !contour.is_closed() {
            // The ends are always features; a corner snapped onto one becomes the end.
            features.retain(|f| f.index != 0 && f.index + 1 != n);
            let end = |index| Feature {
                index,
                kind: FeatureKind::Endpoint,
                strength: 0.0,
            };
            features.insert(0, end(0));
            if n > 1 {
                features.push(end(n - 1));
            }
        }
        let indices: Vec<usize> = features.iter().map(|f| f.index).collect();
        let extra = virtuals::virtual_features(
            contour,
            &indices,
            self.virtual_tolerance,
            self.min_features,
        );
        features.extend(extra.into_iter().map(|index| Feature {
            index,
            kind: FeatureKind::Virtual,
            strength: 0.0,
        }));
        features.sort_by_key(|f| f.index);
        features.dedup_by_key(|f| f.index);
        Ok(features)
    }
}

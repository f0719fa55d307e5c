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
//! **Dense contours.** The smoothed copy is a curve on a grid of arc length (a point every
//! eighth of the smoothing's deviation, 1000 points at the defaults). On a closed contour with
//! more samples than that, the whole detector runs on the grid: the triangles, the
//! suppression (each surviving peak refined by the parabola through its neighbours, then
//! reported at the sample nearest it and snapped as above), Douglas-Peucker for the virtual
//! features (each grid point standing for the sample nearest it) and the length unit. The
//! cost then stops growing with the sample count beyond a search per feature, and the
//! features stay where they are at 512 samples: measured on 117 shapes (the bundled examples,
//! 40 Kimia-99, 40 MPEG-7), 98.5% of the features at 2048 and at 8192 samples are within 0.5%
//! of the perimeter of one at 512.
//!
//! **Noise and the length unit (the default, measured; `smoothed_unit`).** Boundary noise lengthens the raw
//! polyline (its zig-zag adds length: normal noise of 0.3% of the perimeter on a polygon of
//! 900 vertices makes it about 3 times longer), so a perimeter fraction of the raw polyline
//! would be a different Euclidean size on a noisy copy than on the clean shape. The Euclidean
//! parameters (`d_min` and `d_max` in the triangle test, the Douglas-Peucker tolerance of the
//! virtual features) can therefore be fractions of the length of the *smoothed* copy, with
//! Douglas-Peucker on that copy too (`smoothed_unit = true`). Arc-length windows (smoothing, suppression, snap)
//! stay fractions of the raw polyline, which noise spreads evenly. The Gaussian is integrated
//! exactly along the polyline, so the smoothed copy does not depend on the sampling density.
//! Measured by `eval accuracy` (239 Kimia-99 and MPEG-7 shapes against resampled, moved and
//! noisy copies; share of pairs within 2.5% of the perimeter, clean / 0.1% / 0.3% / 0.5% / 1%
//! noise / warp), together with the `covariance` descriptor on a smoothed copy
//! (`smoothing = 0.008`): 98.4 / 93.8 / 78.5 / 65.4 / 35.5 / 94.2 with both off,
//! 99.5 / 97.7 / 91.9 / 86.9 / 69.3 / 94.2 with both on; the share of source features with a target feature near their true image at 0.3%
//! noise went from 81.5% to 95.4%.
//!
//! **Noisy outlines (`noise_threshold`, `noise_smoothing`, `persistence`).** A traced,
//! scanned or hand-drawn outline carries noise of its own, and at 0.5% of the perimeter and
//! more the smoothing at 0.8% leaves enough of it to make corners. The detector estimates the
//! noise from the contour itself (`shapemorph_core::smoothing::noise_level`: the median
//! distance of its vertices from the smoothed copy, a fraction of that copy's length, which
//! the noise does not inflate). Where it passes `noise_threshold` (0.5%) the contour is
//! judged at its own scale of noise: the smoothing grows to `noise_smoothing` times the noise
//! (if that is more than `smoothing`), and a corner is kept only where a corner of a copy
//! smoothed `persistence` (2) times more lies within `d_max` of arc length: a real corner
//! persists across the scales, one of the noise appears at one only. (The coarser copy's
//! triangles see less of a turn, so the turn asked of them is the fine one's over the square
//! root of the ratio.) Below the threshold nothing changes, and a clean outline gets exactly
//! the features it got before the adaptation (the estimate is taken at the input's vertices,
//! and is 0 on an outline of fewer than one vertex a deviation of the smoothing, where the
//! smoothing sees corners: a polygon of a few vertices, a glyph of curves; pixel-traced
//! silhouettes of Kimia-99 and MPEG-7 come to 0.05-0.48%; 441 pairs of the bundled example
//! shapes match byte for byte as before). Since each contour of a shape is analysed on its
//! own, a dot under the same absolute noise as its letter is judged at its own, larger,
//! noise. Measured by `eval accuracy` (share of pairs within 2.5% of the perimeter, noise
//! 0.3 / 0.5 / 1 / 2%): 92.3 / 86.4 / 67.5 / 32.2 without the adaptation, 92.1 / 88.1 / 78.1 /
//! 41.7 with it (clean, 0.1% noise, warp and the traced bitmaps are unchanged: their
//! estimates stay below the threshold); by `eval multi`, on shapes of several contours under
//! noise of 0.1% of their longest contour's perimeter, pairs within 2.5% 95.7% -> 99.8%
//! (icons 77.8% -> 99.4%). A threshold of 0.3% adapts some clean silhouettes and costs 1% of
//! their pairs; scaling `d_min` and `d_max` with the coarser smoothing, or a persistence of
//! 1.5 or 3, measured no better. What adapting costs: a star's notches (turns of 72°) are
//! rounded the most at the coarser scale, and a few of them are lost at 1% noise.
//!
//! ```
//! use shapemorph_core::{Contour, FeatureDetector, FeatureKind, SampledContour, SamplingParams};
//! let c = Contour::polygon(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)].map(shapemorph_core::kurbo::Point::from)).unwrap();
//! let s = SampledContour::new(&c, &SamplingParams::default()).unwrap();
//! let f = shapemorph_ipan::Ipan::default().detect(&s).unwrap();
//! assert_eq!(f.len(), 4);
//! assert!(f.iter().all(|f| f.kind == FeatureKind::Corner));
//! ```

mod corners;
mod smooth;
mod virtuals;

use std::sync::Arc;

use kurbo::Point;
use serde::{Deserialize, Serialize};
use shapemorph_core::{
    check_range, check_range_open_low, Error, Feature, FeatureDetector, FeatureKind,
    SampledContour, SmoothedGrid, SpecError, MAX_SAMPLES,
};

use crate::corners::IpanParams;

/// The largest smoothing the noise adaptation reaches (the bound `smoothing` is validated
/// against).
const MAX_SMOOTHING: f64 = 0.1;
use crate::virtuals::Outline;

/// The smoothed copy IPAN runs on ([`Ipan::smoothed`]).
enum Smoothed {
    /// The smoothed samples, and the grid they were read from (if any).
    Samples(Arc<Vec<Point>>, Option<Arc<SmoothedGrid>>),
    /// The grid of a closed contour's smoothed curve, coarser than the samples.
    Grid(Arc<SmoothedGrid>),
}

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
    /// Measure the Euclidean parameters (`d_min`, `d_max`, `virtual_tolerance`) in units of
    /// the smoothed copy's length rather than the raw polyline's, and run Douglas-Peucker on
    /// the smoothed copy (default true: under boundary noise the raw length is inflated by the
    /// noise itself; see "Noise and the length unit" in the crate docs).
    pub smoothed_unit: bool,
    /// The boundary noise (estimated from the contour itself, as a fraction of its smoothed
    /// length: `shapemorph_core::smoothing::noise_level`) above which the detector adapts to
    /// it, in `[0, 1]` (default 0.005; 1 never adapts). Below it, nothing changes: see "Noisy
    /// outlines" in the crate docs.
    pub noise_threshold: f64,
    /// On a noisy outline, the smoothing is at least this many times the estimated noise
    /// (default 1; 0 keeps `smoothing`), in `[0, 100]`.
    pub noise_smoothing: f64,
    /// On a noisy outline, a corner is kept only where a corner of a copy smoothed this many
    /// times more lies within `d_max` of arc length of it: it persists across the scales
    /// (default 2; 0 or 1 keeps every corner), in `[0, 100]`.
    pub persistence: f64,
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
            smoothed_unit: true,
            noise_threshold: 0.005,
            noise_smoothing: 1.0,
            persistence: 2.0,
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
    /// samples (or on the smoothing grid of a dense closed contour: see "Dense contours" in
    /// the crate docs), non-maximum suppression, the snap to inserted points. Sorted by
    /// index, each with its sharpness `π - α` in radians.
    ///
    /// ```
    /// use shapemorph_core::{Contour, SampleKind, SampledContour, SamplingParams};
    /// let c = Contour::polygon(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)].map(shapemorph_core::kurbo::Point::from)).unwrap();
    /// // More samples than the smoothing grid's 1000 points: the corners come from the grid,
    /// // and still land on the square's vertices.
    /// let s = SampledContour::new(&c, &SamplingParams { samples: 4096 }).unwrap();
    /// let corners = shapemorph_ipan::Ipan::default().corners(&s).unwrap();
    /// assert_eq!(corners.len(), 4);
    /// assert!(corners.iter().all(|f| s.samples()[f.index].kind == SampleKind::Vertex));
    /// ```
    pub fn corners(&self, contour: &SampledContour) -> Result<Vec<Feature>, Error> {
        self.validate()?;
        let (copy, unit) = self.smoothed(contour);
        Ok(self.corner_pass(contour, &copy, unit))
    }

    /// The smoothed copy IPAN runs on, and its length over the raw polyline's: the unit the
    /// Euclidean parameters are measured in. On a closed contour with more samples than the
    /// smoothing grid has points, the grid alone (the smoothed samples are not needed: the
    /// triangles, the suppression and Douglas-Peucker all run on it); else the smoothed
    /// samples and the grid they were read from, if any.
    fn smoothed(&self, c: &SampledContour) -> (Smoothed, f64) {
        let ratio = |q: &[Point]| {
            if self.smoothed_unit {
                smooth::length_ratio(c, q)
            } else {
                1.0
            }
        };
        if self.smoothing > 0.0 && c.len() >= 3 {
            if let Some(g) = c.smoothed_grid(self.smoothing) {
                if corners::on_grid(c, &g) {
                    let unit = ratio(g.points());
                    return (Smoothed::Grid(g), unit);
                }
            }
        }
        let (smoothed, grid) = shapemorph_core::smooth_with_grid(c, self.smoothing);
        let unit = ratio(&smoothed);
        (Smoothed::Samples(smoothed, grid), unit)
    }

    /// The detector adapted to `c`'s boundary noise where the noise estimated at the
    /// smoothing's scale passes `noise_threshold` (see "Noisy outlines" in the crate docs);
    /// `None` (this detector, unchanged) elsewhere.
    fn adapted(&self, c: &SampledContour) -> Option<Ipan> {
        if self.noise_threshold >= 1.0 || self.smoothing <= 0.0 {
            return None;
        }
        let level = shapemorph_core::smoothing::noise_level(c, self.smoothing);
        if level <= self.noise_threshold {
            return None;
        }
        Some(Ipan {
            smoothing: self
                .smoothing
                .max(self.noise_smoothing * level)
                .min(MAX_SMOOTHING),
            ..self.clone()
        })
    }

    fn corner_pass(&self, c: &SampledContour, copy: &Smoothed, unit: f64) -> Vec<Feature> {
        let params = IpanParams {
            d_min: self.d_min * unit,
            d_max: self.d_max * unit,
            alpha_max: self.alpha_max.to_radians(),
        };
        let sharp = match copy {
            Smoothed::Samples(q, grid) => corners::sharpness(c, q, grid.as_deref(), &params),
            Smoothed::Grid(g) => corners::sharpness(c, &[], Some(g), &params),
        };
        let mut out: Vec<Feature> = corners::corners(c, &sharp, self.d_min, self.d_max)
            .into_iter()
            .map(|k| Feature {
                index: k.index,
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
        check_range("noise_threshold", self.noise_threshold, 0.0, 1.0)?;
        check_range("noise_smoothing", self.noise_smoothing, 0.0, 100.0)?;
        check_range("persistence", self.persistence, 0.0, 100.0)?;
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
        let adapted = self.adapted(contour);
        let this = adapted.as_ref().unwrap_or(self);
        let (copy, unit) = this.smoothed(contour);
        let mut features = this.corner_pass(contour, &copy, unit);
        if adapted.is_some() && this.persistence > 1.0 {
            // The coarser copy's corners are rounder: the triangles, as large as before, see
            // less of their turn, and the turn asked of them is the fine one's over the
            // square root of the scale ratio (measured: the full turn loses the notches of a
            // star, a turn over the whole ratio keeps corners of the noise).
            let coarse = Ipan {
                smoothing: (this.smoothing * this.persistence).min(MAX_SMOOTHING),
                alpha_max: 180.0 - (180.0 - this.alpha_max) / this.persistence.sqrt(),
                ..this.clone()
            };
            let (cc, cu) = coarse.smoothed(contour);
            let kept = coarse.corner_pass(contour, &cc, cu);
            features.retain(|f| {
                kept.iter()
                    .any(|g| contour.arc_distance(f.index, g.index) <= this.d_max)
            });
        }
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
        let outline = match &copy {
            _ if !this.smoothed_unit => Outline::Samples(contour.points()),
            Smoothed::Samples(q, _) => Outline::Samples(q),
            Smoothed::Grid(g) => Outline::Grid(g),
        };
        let extra = virtuals::virtual_features(
            contour,
            outline,
            &indices,
            this.virtual_tolerance * unit,
            this.min_features,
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

//! The `[contours]` section of a spec: `ContourParams` and the `Placement` of parts.

use serde::{Deserialize, Serialize};

use crate::assign::PairOverride;

/// How the parts of a shape are placed relative to each other.
///
/// ```
/// use shapemorph_core::Placement;
/// assert_eq!(Placement::default(), Placement::Follow);
/// let p: Placement = serde_json::from_str("\"independent\"")?;
/// assert_eq!(p, Placement::Independent);
/// # Ok::<(), serde_json::Error>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Placement {
    /// Every part follows the measured motion of its reference (see the module docs).
    #[default]
    Follow,
    /// Every part is placed by its own interpolator (its vertex centroid moves on a straight
    /// line), as in tools that morph each subpath alone.
    Independent,
}

/// The `[contours]` section of a spec: the user's fixed pairs and the placement of parts.
///
/// ```
/// use shapemorph_core::{ContourParams, Placement};
/// let p: ContourParams = serde_json::from_str(r#"{"pairs": "0=1,1=0,2=-"}"#)?;
/// assert_eq!(p.pairs.to_string(), "0=1,1=0,2=-");
/// assert_eq!(p.placement, Placement::Follow);
/// # Ok::<(), serde_json::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ContourParams {
    /// Fixed pairs, `"SOURCE=TARGET,..."` with indices from 0 or `-` for no partner (GSAP's
    /// `shapeIndex`); the assigner pairs the contours it does not name.
    pub pairs: PairOverride,
    /// `"follow"` (default) or `"independent"`.
    pub placement: Placement,
    /// Weight of the position prior with which the contour pairs of a shape of several
    /// contours are matched (default 3; 0 turns it off, with what it brings below).
    ///
    /// - **The frame.** When the two shapes lie over each other under the assigner's
    ///   similarity refined on every paired outline (iterated closest points, also from
    ///   turned starts, so a nearly symmetric o or # is set right by its whole outline), that
    ///   refined frame; otherwise the anchor keeps the pipeline's own matching and the others
    ///   take the anchor's fitted frame. A hole takes its parent pair's fitted frame. Each pair
    ///   then uses the frame's turn with its own size ratio and centroids, so a small far dot
    ///   is not thrown off by a fraction of a degree of the whole.
    /// - **Virtual features.** The target's virtual features (which subdivide smooth arcs and
    ///   carry no shape) are replaced by the source's, mapped through that frame onto the
    ///   target: a round eye or dot goes where the whole shape takes it.
    /// - **The prior.** Each feature pair's distance in that frame, per target perimeter and
    ///   capped at 1, over the larger feature count, times this weight, is added to its
    ///   similarity cost (a quarter of it for two corners); reported costs leave it out.
    ///
    /// Measured by `eval multi` (120 glyphs and icons against rotated, reordered, resampled
    /// copies): feature pairs within 2.5% of the perimeter 100% clean / 99.1% under 0.1%
    /// noise, against 91.1% / 83.1% with the prior alone in the anchor's frame.
    pub position_prior: f64,
    /// Weight of the same prior for the anchor (the main outline) in the frame of no turn
    /// (the two outlines' box centres and sizes) when the two shapes do not lie over each
    /// other: an outline that its descriptors cannot orient (an O, a ring, a rounded plate)
    /// then turns less, where it costs at most a tenth more by the descriptors (default 0.5;
    /// 0 keeps the paper's rotation-free matching). It stops the keyhole -> ring and 0 -> 8
    /// examples turning (`eval strips-multi`).
    pub anchor_prior: f64,
}

impl Default for ContourParams {
    fn default() -> Self {
        ContourParams {
            pairs: PairOverride::default(),
            placement: Placement::Follow,
            position_prior: 3.0,
            anchor_prior: 0.5,
        }
    }
}

impl ContourParams {
    /// Checks the parameters; the error names the field.
    pub fn validate(&self) -> Result<(), crate::SpecError> {
        crate::check_range("position_prior", self.position_prior, 0.0, 100.0)?;
        crate::check_range("anchor_prior", self.anchor_prior, 0.0, 100.0)
    }
}

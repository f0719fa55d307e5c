//! `"ipan"`: placeholder until the stage lands (replaced by its issue's work).

use serde::{Deserialize, Serialize};
use shapemorph_core::*;

/// Placeholder.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ipan {}

shapemorph_core::register_stage!(Detector, "ipan", "placeholder");

#[typetag::serde(name = "ipan")]
impl FeatureDetector for Ipan {
    fn detect(&self, _c: &SampledContour) -> Result<Vec<Feature>, Error> {
        Err(Error::Stage { stage: "ipan".into(), message: "not built yet".into() })
    }
}

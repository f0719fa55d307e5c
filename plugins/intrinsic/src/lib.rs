//! `"intrinsic"`: placeholder until the stage lands (replaced by its issue's work).

use serde::{Deserialize, Serialize};
use shapemorph_core::*;

/// Placeholder.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Intrinsic {}

shapemorph_core::register_stage!(Interpolator, "intrinsic", "placeholder");

#[typetag::serde(name = "intrinsic")]
impl PathInterpolator for Intrinsic {
    fn prepare(&self, _s: &[kurbo::Point], _t: &[kurbo::Point], _c: bool) -> Result<Box<dyn Interpolation>, Error> {
        Err(Error::Stage { stage: "intrinsic".into(), message: "not built yet".into() })
    }
}

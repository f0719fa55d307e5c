//! `"covariance"`: placeholder until the stage lands (replaced by its issue's work).

use serde::{Deserialize, Serialize};
use shapemorph_core::*;

/// Placeholder.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CovarianceDescriptor {}

shapemorph_core::register_stage!(Descriptor, "covariance", "placeholder");

#[typetag::serde(name = "covariance")]
impl Descriptor for CovarianceDescriptor {
    fn describe(&self, _c: &SampledContour, _f: &[Feature]) -> Result<Descriptors, Error> {
        Err(Error::Stage { stage: "covariance".into(), message: "not built yet".into() })
    }
    fn reversed(&self, d: &Descriptors) -> Result<Descriptors, Error> { Ok(d.clone()) }
    fn costs(&self, _s: &Descriptors, _t: &Descriptors) -> Result<CostTables, Error> {
        Err(Error::Stage { stage: "covariance".into(), message: "not built yet".into() })
    }
}

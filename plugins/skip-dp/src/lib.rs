//! `"skip-dp"`: placeholder until the stage lands (replaced by its issue's work).

use serde::{Deserialize, Serialize};
use shapemorph_core::*;

/// Placeholder.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SkipDp {}

shapemorph_core::register_stage!(Matcher, "skip-dp", "placeholder");

#[typetag::serde(name = "skip-dp")]
impl Matcher for SkipDp {
    fn match_features(&self, _p: &MatchProblem<'_>) -> Result<Matching, Error> {
        Err(Error::Stage { stage: "skip-dp".into(), message: "not built yet".into() })
    }
}

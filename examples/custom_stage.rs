//! An embedder's own stage: a feature detector that takes every k-th sample, registered with
//! typetag here in the example alone, and selected from a spec by its tag.
//!
//! Run with `cargo run --example custom_stage`.

use serde::{Deserialize, Serialize};
use shapemorph::{
    fixtures, Contour, Error, Feature, FeatureDetector, FeatureKind, Pipeline, SampledContour,
    SpecError,
};

/// Every `k`-th sample is a feature (and both ends of an open contour).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EveryKth {
    /// Take one sample in `k`.
    pub k: usize,
}

impl Default for EveryKth {
    fn default() -> Self {
        EveryKth { k: 16 }
    }
}

shapemorph::register_stage!(
    Detector,
    "every-kth",
    "every k-th sample (the custom-stage example)"
);

#[typetag::serde(name = "every-kth")]
impl FeatureDetector for EveryKth {
    fn validate(&self) -> Result<(), SpecError> {
        if self.k == 0 {
            return Err(SpecError::new("k", "must be an integer >= 1, got 0"));
        }
        Ok(())
    }

    fn detect(&self, contour: &SampledContour) -> Result<Vec<Feature>, Error> {
        let n = contour.len();
        let mut idx: Vec<usize> = (0..n).step_by(self.k).collect();
        if !contour.is_closed() && idx.last() != Some(&(n - 1)) {
            idx.push(n - 1);
        }
        Ok(idx
            .into_iter()
            .map(|index| Feature {
                index,
                kind: FeatureKind::Virtual,
                strength: 0.0,
            })
            .collect())
    }
}

/// The spec an embedder would keep in a config file.
pub const SPEC: &str = r#"
[sampling]
samples = 256

[detector]
type = "every-kth"
k = 32
"#;

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let pipeline = Pipeline::from_toml(SPEC)?;
    let star = Contour::polygon(&fixtures::star(5, 50.0, 20.0))?;
    let cross = Contour::polygon(&fixtures::cross())?;
    let morph = pipeline.morph(&star, &cross)?;
    println!(
        "every-kth found {} features on the star and {} on the cross; {} pairs; {} vertices a frame",
        morph.source().features.len(),
        morph.target().features.len(),
        morph.pairs().len(),
        morph.vertex_count()
    );
    println!("spec in use:\n{}", pipeline.to_toml()?);
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn custom_stage_is_loaded_from_the_spec_and_used() {
        let pipeline = Pipeline::from_toml(SPEC).unwrap();
        assert_eq!(shapemorph::stage_tag(&pipeline.detector), "every-kth");
        let star = Contour::polygon(&fixtures::star(5, 50.0, 20.0)).unwrap();
        let a = pipeline.analyze(&star).unwrap();
        // 256 uniform samples, the 10 vertices on top; every 32nd of them.
        let n = a.sampled.len();
        assert_eq!(a.features.len(), n.div_ceil(32));
        assert!(a.features.iter().all(|f| f.index % 32 == 0));
        // It is listed, and a bad parameter names its field.
        assert!(shapemorph::stages().iter().any(|s| s.tag == "every-kth"));
        let e = Pipeline::from_toml("[detector]\ntype = \"every-kth\"\nk = 0\n").unwrap_err();
        assert_eq!(e.field, "detector.k");
        // It round-trips through the spec.
        let again = Pipeline::from_toml(&pipeline.to_toml().unwrap()).unwrap();
        assert_eq!(again.to_toml().unwrap(), pipeline.to_toml().unwrap());
    }
}

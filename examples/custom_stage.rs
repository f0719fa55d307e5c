//! An embedder's own stage: a feature detector that takes every k-th sample, registered with
//! typetag here in the example alone, and selected from a spec by its tag. The tag follows
//! the convention for stages of other crates, `crate-name/stage-name` (a bare tag could
//! collide with a bundled stage's, and two linked stages with one tag make it unusable);
//! `deny_unknown_fields` makes a misspelt parameter an error, as for the bundled stages.
//!
//! Run with `cargo run --example custom_stage`.

use serde::{Deserialize, Serialize};
use shapemorph::kurbo::Point;
use shapemorph::{
    stage::{Feature, FeatureDetector, FeatureKind, SampledContour},
    Contour, Error, Pipeline, SpecError,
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

shapemorph::stage::register_stage!(
    Detector,
    "custom-stage-example/every-kth",
    "every k-th sample (the custom-stage example)"
);

#[typetag::serde(name = "custom-stage-example/every-kth")]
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
type = "custom-stage-example/every-kth"
k = 32
"#;

/// A five-pointed star: tips at radius 50, notches at 20.
fn star() -> Vec<Point> {
    (0..10)
        .map(|k| {
            let r = if k % 2 == 0 { 50.0 } else { 20.0 };
            let a = std::f64::consts::PI * k as f64 / 5.0;
            Point::new(r * a.cos(), r * a.sin())
        })
        .collect()
}

/// A plus sign of arms 20 wide and 60 long.
fn cross() -> Vec<Point> {
    [
        (-10.0, -30.0),
        (10.0, -30.0),
        (10.0, -10.0),
        (30.0, -10.0),
        (30.0, 10.0),
        (10.0, 10.0),
        (10.0, 30.0),
        (-10.0, 30.0),
        (-10.0, 10.0),
        (-30.0, 10.0),
        (-30.0, -10.0),
        (-10.0, -10.0),
    ]
    .into_iter()
    .map(|(x, y)| Point::new(x, y))
    .collect()
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let pipeline = Pipeline::from_toml(SPEC)?;
    let star = Contour::polygon(&star())?;
    let cross = Contour::polygon(&cross())?;
    let morph = pipeline.morph(&star, &cross)?;
    println!(
        "every-kth found {} features on the star and {} on the cross; {} pairs; {} vertices a frame",
        morph.source().features.len(),
        morph.target().features.len(),
        morph.pairs().len(),
        morph.vertex_count()
    );
    println!(
        "spec in use (what differs from the defaults):\n{}",
        pipeline.to_minimal_toml()?
    );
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
        assert_eq!(
            shapemorph::stage::stage_tag(&pipeline.detector),
            "custom-stage-example/every-kth"
        );
        let star = Contour::polygon(&star()).unwrap();
        let a = pipeline.analyze(&star).unwrap();
        // 256 uniform samples, the 10 vertices on top; every 32nd of them.
        let n = a.sampled.len();
        assert_eq!(a.features.len(), n.div_ceil(32));
        assert!(a.features.iter().all(|f| f.index % 32 == 0));
        // It is listed, and a bad parameter names its field.
        assert!(shapemorph::stage::stages()
            .iter()
            .any(|s| s.tag == "custom-stage-example/every-kth"));
        assert!(shapemorph::stage::unlisted_stages().is_empty());
        let spec = |field: &str| {
            format!("[detector]\ntype = \"custom-stage-example/every-kth\"\n{field}\n")
        };
        let e = Pipeline::from_toml(&spec("k = 0")).unwrap_err();
        assert_eq!(e.field, "detector.k");
        // A misspelt field is an error, not silently the default.
        let e = Pipeline::from_toml(&spec("kk = 9")).unwrap_err();
        assert!(e.to_string().contains("unknown field `kk`"), "{e}");
        // It round-trips through the spec, in full and as written.
        let again = Pipeline::from_toml(&pipeline.to_toml().unwrap()).unwrap();
        assert_eq!(again, pipeline);
        let minimal = pipeline.to_minimal_toml().unwrap();
        assert_eq!(minimal, SPEC.trim_start());
        assert_eq!(Pipeline::from_toml(&minimal).unwrap(), pipeline);
    }
}

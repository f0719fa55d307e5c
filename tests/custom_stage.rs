//! A crate's own stages, as an embedder writes them: a complete custom detector named from a
//! spec, the check that catches a stage not described with `register_stage!`, and the error
//! a tag collision gives. (A test binary of its own: the colliding tag only breaks here.)

use serde::{Deserialize, Serialize};
use shapemorph::kurbo::Point;
use shapemorph::{
    stage::{
        Feature, FeatureDetector, FeatureKind, Interpolation, PathInterpolator, SampledContour,
        StageKind,
    },
    Contour, Error, Pipeline,
};
use shapemorph_fixtures as fixtures;

/// Every `step`-th sample is a feature (and an open contour's two ends).
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct EveryNth {
    step: usize,
}

shapemorph::stage::register_stage!(Detector, "tests/every-nth", "every step-th sample");

#[typetag::serde(name = "tests/every-nth")]
impl FeatureDetector for EveryNth {
    fn validate(&self) -> Result<(), shapemorph::SpecError> {
        if self.step == 0 {
            return Err(shapemorph::SpecError::new("step", "must be at least 1"));
        }
        Ok(())
    }

    fn detect(&self, c: &SampledContour) -> Result<Vec<Feature>, Error> {
        let n = c.len();
        let mut idx: Vec<usize> = (0..n).step_by(self.step).collect();
        if !c.is_closed() && idx.last() != Some(&(n - 1)) {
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

/// A stage someone forgot to describe with `register_stage!`.
#[derive(Debug, Serialize, Deserialize)]
struct Forgotten {}

#[typetag::serde(name = "tests/forgotten")]
impl FeatureDetector for Forgotten {
    fn detect(&self, c: &SampledContour) -> Result<Vec<Feature>, Error> {
        EveryNth { step: 10 }.detect(c)
    }
}

/// A stage that takes a bundled stage's tag.
#[derive(Debug, Serialize, Deserialize)]
struct NotLinear {}

#[typetag::serde(name = "linear")]
impl PathInterpolator for NotLinear {
    fn prepare(&self, _: &[Point], _: &[Point], _: bool) -> Result<Box<dyn Interpolation>, Error> {
        Err(Error::Internal("never built".into()))
    }
}

#[test]
fn a_custom_stage_is_named_from_a_spec_and_listed() {
    let p = Pipeline::from_toml("[detector]\ntype = \"tests/every-nth\"\nstep = 16\n").unwrap();
    let a = Contour::from_bezpath(&fixtures::fish()).unwrap();
    let b = Contour::polygon(&fixtures::star(5, 50.0, 20.0)).unwrap();
    let m = p.morph(&a, &b).unwrap();
    assert!(m.source().features.len() >= 8);
    assert!(p.to_toml().unwrap().contains("tests/every-nth"));
    let listed = shapemorph::stage::stages();
    assert!(listed.iter().any(|s| s.kind == StageKind::Detector
        && s.tag == "tests/every-nth"
        && s.summary == "every step-th sample"));
    // Its parameters are checked like a bundled stage's.
    let e = Pipeline::from_toml("[detector]\ntype = \"tests/every-nth\"\nstep = 0\n").unwrap_err();
    assert_eq!(e.field, "detector.step", "{e}");
}

#[test]
fn a_stage_not_described_is_still_listed_and_caught() {
    let unlisted = shapemorph::stage::unlisted_stages();
    assert_eq!(unlisted.len(), 1, "{unlisted:?}");
    assert_eq!(unlisted[0].tag, "tests/forgotten");
    assert_eq!(unlisted[0].summary, shapemorph::stage::UNLISTED);
    // A spec can name it, and an unknown type's error lists it among the known ones.
    assert!(Pipeline::from_toml("[detector]\ntype = \"tests/forgotten\"\n").is_ok());
    let e = Pipeline::from_toml("[detector]\ntype = \"nope\"\n").unwrap_err();
    assert!(
        e.message.contains("`tests/forgotten`") && e.message.contains("`ipan`"),
        "{e}"
    );
}

#[test]
fn a_tag_collision_is_explained() {
    let e = Pipeline::from_toml("[interpolator]\ntype = \"linear\"\n").unwrap_err();
    assert_eq!(e.field, "interpolator.type");
    assert!(e.message.contains("share the tag `linear`"), "{e}");
    assert!(e.message.contains("crate-name/stage-name"), "{e}");
    // The other bundled interpolator is untouched.
    assert!(Pipeline::from_toml("[interpolator]\ntype = \"intrinsic\"\n").is_ok());
}

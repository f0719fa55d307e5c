//! The embedder's API: pipelines held in configurations (Clone, Deserialize), cheap clones of
//! morphs, and the thread-safety of what an embedder shares.

use shapemorph::fixtures;
use shapemorph::{Analysis, Contour, Morph, Pipeline, Shape, ShapeAnalysis, ShapeMorph};

#[derive(Clone, Debug, serde::Deserialize)]
struct Config {
    frames: usize,
    pipeline: Pipeline,
}

#[test]
fn a_pipeline_deserializes_from_the_spec_format_with_defaults() {
    let c: Config = serde_json::from_str(
        r#"{"frames": 5, "pipeline": {"sampling": {"samples": 300}, "matcher": {"type": "skip-dp"}}}"#,
    )
    .unwrap();
    assert_eq!(c.frames, 5);
    let mut want = shapemorph::default_pipeline();
    want.sampling.samples = 300;
    assert_eq!(c.pipeline.to_json().unwrap(), want.to_json().unwrap());
    // The same as reading the spec itself.
    let direct = Pipeline::from_json(r#"{"sampling": {"samples": 300}}"#).unwrap();
    assert_eq!(c.pipeline.to_json().unwrap(), direct.to_json().unwrap());
    // TOML configurations too.
    let t: Config = toml::from_str("frames = 2\n[pipeline.detector]\ntype = \"ipan\"\n").unwrap();
    assert_eq!(
        t.pipeline.to_json().unwrap(),
        shapemorph::default_pipeline().to_json().unwrap()
    );
}

#[test]
fn a_bad_pipeline_in_a_config_names_the_field() {
    let e = serde_json::from_str::<Config>(
        r#"{"frames": 1, "pipeline": {"matcher": {"type": "nope"}}}"#,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("matcher") && e.contains("nope"), "{e}");
    let e = serde_json::from_str::<Config>(
        r#"{"frames": 1, "pipeline": {"sampling": {"samples": -4}}}"#,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("sampling.samples"), "{e}");
}

#[test]
fn clones_are_equal_and_morph_alike() {
    let p = shapemorph::default_pipeline();
    let q = p.clone();
    assert_eq!(p.to_toml().unwrap(), q.to_toml().unwrap());
    let a = Contour::from_bezpath(&fixtures::fish()).unwrap();
    let b = Contour::polygon(&fixtures::star(5, 50.0, 20.0)).unwrap();
    let m = q.morph(&a, &b).unwrap();
    let n = m.clone();
    for t in [0.0, 0.37, 1.0] {
        assert_eq!(m.frame(t), n.frame(t));
    }
    let s = Shape::from_bezpath(&fixtures::ring()).unwrap();
    let sm = p.morph_shapes(&s, &s).unwrap();
    assert_eq!(sm.clone().frame(0.5), sm.frame(0.5));
}

#[test]
fn what_an_embedder_shares_is_send_and_sync() {
    fn shared<T: Send + Sync + Clone + 'static>() {}
    shared::<Pipeline>();
    shared::<Morph>();
    shared::<ShapeMorph>();
    shared::<Analysis>();
    shared::<ShapeAnalysis>();
}

#[test]
fn every_bundled_stage_is_described() {
    assert!(
        shapemorph::unlisted_stages().is_empty(),
        "{:?}",
        shapemorph::unlisted_stages()
    );
    assert!(shapemorph::stages().len() >= 10);
}

//! The embedder's API: pipelines held in configurations (Clone, Deserialize), cheap clones of
//! morphs, and the thread-safety of what an embedder shares.

use shapemorph::{stage::Analysis, Contour, Morph, Pipeline, Shape, ShapeAnalysis, ShapeMorph};
use shapemorph_fixtures as fixtures;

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
        shapemorph::stage::unlisted_stages().is_empty(),
        "{:?}",
        shapemorph::stage::unlisted_stages()
    );
    assert!(shapemorph::stage::stages().len() >= 10);
}

/// Every frame starts where the source does: vertex 0 of a closed frame is at the source's
/// own start point, whatever feature the matching began with (and an open one's at its end).
#[test]
fn frame_vertex_zero_is_the_source_start() {
    let p = shapemorph::default_pipeline();
    let star = fixtures::star(5, 50.0, 20.0);
    let fish = fixtures::fish();
    let a = Contour::polygon(&star).unwrap();
    let b = Contour::from_bezpath(&fish).unwrap();
    for k in 0..star.len() {
        let turned = Contour::polygon(&fixtures::rotate_start(&star, k)).unwrap();
        let m = p.morph(&turned, &b).unwrap();
        assert_eq!(m.frame(0.0)[0], star[k], "start {k}");
        assert_eq!(m.correspondence().source[0], star[k]);
    }
    let m = p.morph(&b, &a).unwrap();
    let start = match fish.elements()[0] {
        shapemorph::kurbo::PathEl::MoveTo(q) => q,
        _ => unreachable!(),
    };
    assert!(m.frame(0.0)[0].distance(start) < 1e-9);
    let s = Shape::from_bezpath(&fixtures::ring()).unwrap();
    let sm = p.morph_shapes(&s, &s).unwrap();
    let f = sm.frame(0.0);
    for (k, pair) in sm.pairs().iter().enumerate() {
        let c = s.contour(pair.source.unwrap());
        assert!(f[k][0].distance(c.point_at(0.0)) < 1e-9, "contour {k}");
    }
}

/// Every public error type is a standard error that crosses threads, and each message is
/// printed once: a wrapping error's message holds its cause's, so it gives no `source()`
/// (anyhow's `{:#}` and `{:?}` walk the chain and would print the cause twice).
#[test]
fn errors_are_std_errors_printed_once() {
    fn std_error<E: std::error::Error + Send + Sync + 'static>() {}
    std_error::<shapemorph::Error>();
    std_error::<shapemorph::ContourError>();
    std_error::<shapemorph::ShapeError>();
    std_error::<shapemorph::SpecError>();
    std_error::<shapemorph::Incompatibility>();
    let once = |e: shapemorph::Error, inner: &str| {
        let report = anyhow::Error::new(e.clone());
        for text in [format!("{report:#}"), format!("{report:?}"), e.to_string()] {
            assert_eq!(text.matches(inner).count(), 1, "{text}");
        }
    };
    let pairs = Pipeline::from_toml("[contours]\npairs = \"0=7\"\n").unwrap();
    let square =
        Shape::from_contours(vec![Contour::polygon(&fixtures::star(4, 2.0, 1.0)).unwrap()])
            .unwrap();
    let e = pairs.morph_shapes(&square, &square).unwrap_err();
    assert!(matches!(e, shapemorph::Error::Spec(_)), "{e}");
    once(e, "target contour 7");
    once(
        shapemorph::Error::from(shapemorph::Incompatibility::Kinds {
            source_closed: false,
            target_closed: true,
        }),
        "the source is open",
    );
    once(shapemorph::ContourError::Empty.into(), "the shape is empty");
    let mut path = shapemorph::kurbo::BezPath::new();
    path.move_to((0.0, 0.0));
    path.line_to((1.0, 0.0));
    path.close_path();
    let e = Shape::from_bezpath(&path).unwrap_err();
    once(e.into(), "needs at least 3 distinct points");
    once(
        Pipeline::from_json("{")
            .map_err(shapemorph::Error::from)
            .unwrap_err(),
        "not valid JSON",
    );
}

/// A glob import of the facade hides nothing of the standard library's: `core` is still the
/// standard `core`, and the core crate goes by its own name.
#[test]
fn a_glob_import_keeps_the_standard_core() {
    use shapemorph::*;
    let (mut x, mut y) = (1, 2);
    core::mem::swap(&mut x, &mut y);
    assert_eq!((x, y), (2, 1));
    assert_eq!(shapemorph_core::MAX_SEGMENTS, spec::MAX_SEGMENTS);
}

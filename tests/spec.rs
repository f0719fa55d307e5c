//! Pipeline specs: round trips through TOML and JSON, defaults, and the message each bad spec
//! gives (snapshots).

use shapemorph::Pipeline;

fn settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path("../snapshots/spec");
    s.set_prepend_module_to_snapshot(false);
    s
}

#[test]
fn empty_spec_is_the_default_pipeline() {
    let from_empty = Pipeline::from_toml("").unwrap();
    let default = shapemorph::default_pipeline();
    assert_eq!(from_empty.to_toml().unwrap(), default.to_toml().unwrap());
    assert_eq!(
        Pipeline::try_default().unwrap().to_json().unwrap(),
        default.to_json().unwrap()
    );
}

#[test]
fn default_spec_snapshot_and_round_trips() {
    let p = shapemorph::default_pipeline();
    let toml = p.to_toml().unwrap();
    settings().bind(|| insta::assert_snapshot!("default_spec_toml", toml));
    let json = p.to_json().unwrap();
    settings().bind(|| insta::assert_snapshot!("default_spec_json", json));
    // TOML -> pipeline -> TOML and JSON -> pipeline -> JSON are fixed points, and both
    // formats describe the same pipeline.
    let from_toml = Pipeline::from_toml(&toml).unwrap();
    assert_eq!(from_toml.to_toml().unwrap(), toml);
    let from_json = Pipeline::from_json(&json).unwrap();
    assert_eq!(from_json.to_json().unwrap(), json);
    assert_eq!(from_json.to_toml().unwrap(), toml);
}

#[test]
fn a_spec_names_only_what_it_changes() {
    let p = Pipeline::from_toml("[sampling]\nsamples = 300\n\n[interpolator]\ntype = \"linear\"\n")
        .unwrap();
    assert_eq!(p.sampling.samples, 300);
    assert_eq!(shapemorph::stage::stage_tag(&p.interpolator), "linear");
    assert_eq!(
        shapemorph::stage::stage_tag(&p.detector),
        shapemorph::spec::DEFAULT_DETECTOR
    );
    assert_eq!(
        shapemorph::stage::stage_tag(&p.matcher),
        shapemorph::spec::DEFAULT_MATCHER
    );
    // A stage section without `type` is the default stage with changed parameters.
    let d = shapemorph::default_pipeline().to_json().unwrap();
    let p = Pipeline::from_toml("[matcher]\nmax_skip = 1\n").unwrap();
    assert_eq!(shapemorph::stage::stage_tag(&p.matcher), "skip-dp");
    assert_ne!(p.to_json().unwrap(), d);
    // The flubber baseline from a spec.
    let flubber = "[detector]\ntype = \"every-sample\"\n[descriptor]\ntype = \"position\"\n\
                   [matcher]\ntype = \"cyclic-offset\"\n[interpolator]\ntype = \"linear\"\n[assigner]\ntype = \"index\"\n\
                   [contours]\nplacement = \"independent\"\nposition_prior = 0.0\nanchor_prior = 0.0\n";
    let p = Pipeline::from_toml(flubber).unwrap();
    assert_eq!(
        p.to_toml().unwrap(),
        shapemorph::flubber_pipeline().to_toml().unwrap()
    );
}

#[test]
fn bad_specs_say_what_is_wrong() {
    let cases: &[(&str, &str)] = &[
        ("unknown_detector_type", "[detector]\ntype = \"harris\"\n"),
        ("unknown_matcher_type", "[matcher]\ntype = \"hungarian\"\n"),
        (
            "unknown_field",
            "[detector]\ntype = \"ipan\"\nd_maxx = 0.03\n",
        ),
        ("unknown_sampling_field", "[sampling]\nsample = 100\n"),
        ("unknown_section", "[smoothing]\nsigma = 1\n"),
        ("wrong_type", "[sampling]\nsamples = \"many\"\n"),
        ("wrong_type_of_type", "[detector]\ntype = 3\n"),
        ("section_not_a_table", "detector = \"ipan\"\n"),
        ("negative_samples", "[sampling]\nsamples = -5\n"),
        ("too_few_samples", "[sampling]\nsamples = 3\n"),
        (
            "out_of_range_curve_resolution",
            "[correspondence]\ncurve_resolution = 0.0\n",
        ),
        ("not_toml", "[detector\ntype = \"ipan\"\n"),
        (
            "detector_d_min_not_below_d_max",
            "[detector]\nd_min = 0.05\n",
        ),
        (
            "detector_alpha_out_of_range",
            "[detector]\nalpha_max = 200.0\n",
        ),
        (
            "descriptor_weights_do_not_sum_to_one",
            "[descriptor]\nw_sigma = 0.9\n",
        ),
        (
            "descriptor_negative_weight",
            "[descriptor]\nw_tau = -0.1\nw_sigma = 0.7666666666666667\n",
        ),
        (
            "descriptor_support_too_wide",
            "[descriptor]\nsupport = 0.7\n",
        ),
        ("matcher_skip_out_of_range", "[matcher]\nmax_skip = 99\n"),
        ("matcher_lambda_not_finite", "[matcher]\nlambda = nan\n"),
        (
            "interpolator_unknown_anchor",
            "[interpolator]\nanchor = \"middle\"\n",
        ),
    ];
    let mut report = String::new();
    for (name, spec) in cases {
        let e = match Pipeline::from_toml(spec) {
            Ok(_) => panic!("{name}: accepted a bad spec"),
            Err(e) => e,
        };
        report.push_str(&format!("{name}:\n  field: {}\n  error: {e}\n", e.field));
    }
    for (name, spec) in [
        ("json_not_an_object", "[1, 2]"),
        (
            "json_unknown_type",
            r#"{"interpolator": {"type": "spline"}}"#,
        ),
        ("json_broken", r#"{"sampling": {"samples": 10"#),
    ] {
        let e = Pipeline::from_json(spec).unwrap_err();
        report.push_str(&format!("{name}:\n  field: {}\n  error: {e}\n", e.field));
    }
    settings().bind(|| insta::assert_snapshot!("bad_specs", report));
}

#[test]
fn stage_list_is_sorted_and_complete() {
    let stages = shapemorph::stage::stages();
    let tags: Vec<(String, &str)> = stages
        .iter()
        .map(|s| (format!("{:?}", s.kind), s.tag))
        .collect();
    for want in [
        "ipan",
        "every-sample",
        "covariance",
        "position",
        "skip-dp",
        "cyclic-offset",
        "intrinsic",
        "linear",
        "simple",
    ] {
        assert!(
            tags.iter().any(|(_, t)| *t == want),
            "{want} not listed: {tags:?}"
        );
    }
    let mut sorted = stages.clone();
    sorted.sort_by(|a, b| (a.kind, a.tag).cmp(&(b.kind, b.tag)));
    assert_eq!(stages, sorted);
}

#[test]
fn pipelines_compare_by_spec_and_default_to_the_papers() {
    let d = shapemorph::default_pipeline();
    assert_eq!(Pipeline::default(), d);
    assert_eq!(d.clone(), d);
    assert_ne!(d, shapemorph::flubber_pipeline());
    let mut p = d.clone();
    p.sampling.samples = 300;
    assert_ne!(p, d);
    assert_eq!(
        p,
        Pipeline::from_toml("[sampling]\nsamples = 300\n").unwrap()
    );
}

/// The minimal form writes what a user's partial spec set, as it set it, and reads back as
/// the same pipeline.
#[test]
fn the_minimal_spec_writes_only_what_differs_from_the_defaults() {
    assert_eq!(Pipeline::default().to_minimal_toml().unwrap(), "");
    assert_eq!(
        Pipeline::default().minimal_spec().unwrap(),
        serde_json::json!({})
    );
    let written = "[sampling]\nsamples = 300\n\n[detector]\nd_max = 0.05\n\n\
                   [interpolator]\ntype = \"linear\"\n\n[contours]\npairs = \"0=1,1=0\"\nplacement = \"independent\"\n";
    let p = Pipeline::from_toml(written).unwrap();
    assert_eq!(p.to_minimal_toml().unwrap(), written);
    assert_eq!(
        Pipeline::from_toml(&p.to_minimal_toml().unwrap()).unwrap(),
        p
    );
    // A field set to its default value is not written.
    let p =
        Pipeline::from_toml("[sampling]\nsamples = 300\n[matcher]\ntype = \"skip-dp\"\n").unwrap();
    assert_eq!(p.to_minimal_toml().unwrap(), "[sampling]\nsamples = 300\n");
    let flubber = shapemorph::flubber_pipeline();
    let text = flubber.to_minimal_toml().unwrap();
    assert_eq!(Pipeline::from_toml(&text).unwrap(), flubber, "{text}");
    assert_eq!(
        text,
        "[detector]\ntype = \"every-sample\"\n\n[descriptor]\ntype = \"position\"\n\n\
         [matcher]\ntype = \"cyclic-offset\"\n\n[interpolator]\ntype = \"linear\"\n\n\
         [assigner]\ntype = \"index\"\n\n\
         [contours]\nanchor_prior = 0.0\nplacement = \"independent\"\nposition_prior = 0.0\n"
    );
}

/// Every linked stage type, as the only change from the default pipeline: its minimal spec
/// is its `type` alone, and reads back as the same pipeline.
#[test]
fn every_stage_types_minimal_spec_reads_back() {
    for s in shapemorph::stage::stages() {
        let spec = format!("[{}]\ntype = \"{}\"\n", s.kind.section(), s.tag);
        let p = Pipeline::from_toml(&spec).unwrap();
        let minimal = p.to_minimal_toml().unwrap();
        if s.tag == s.kind.default_tag() {
            assert_eq!(minimal, "", "{}", s.tag);
        } else {
            assert_eq!(minimal, spec, "{}", s.tag);
        }
        assert_eq!(Pipeline::from_toml(&minimal).unwrap(), p, "{}", s.tag);
    }
}

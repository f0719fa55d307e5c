//! Parameters: defaults, the spec's serde form, and bad values naming their field. Bad
//! features are stage errors.

mod common;

use common::*;
use shapemorph_core::{stages, Descriptor, Error, Feature, FeatureKind, StageKind};
use shapemorph_covariance::{CovarianceDescriptor, COLUMNS};
use shapemorph_fixtures as fixtures;

fn with(f: impl FnOnce(&mut CovarianceDescriptor)) -> CovarianceDescriptor {
    let mut d = CovarianceDescriptor::default();
    f(&mut d);
    d
}

#[test]
fn defaults_are_the_papers() {
    let d = CovarianceDescriptor::default();
    assert_eq!(d.support, 0.05);
    assert_eq!(
        (d.w_sigma, d.w_tau, d.w_rho),
        (1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0)
    );
    assert!(Descriptor::validate(&d).is_ok());
    assert!(stages()
        .iter()
        .any(|s| s.kind == StageKind::Descriptor && s.tag == "covariance"));
}

#[test]
fn spec_form_round_trips_and_rejects_unknown_fields() {
    let boxed: Box<dyn Descriptor> = Box::new(CovarianceDescriptor::default());
    let json = serde_json::to_value(&boxed).unwrap();
    assert_eq!(json["type"], "covariance");
    assert_eq!(json["support"], 0.05);
    let back: Box<dyn Descriptor> = serde_json::from_value(json).unwrap();
    assert_eq!(format!("{back:?}"), format!("{boxed:?}"));
    // Missing fields take their defaults.
    let partial: Box<dyn Descriptor> =
        serde_json::from_str(r#"{"type": "covariance", "support": 0.03}"#).unwrap();
    assert_eq!(
        format!("{partial:?}"),
        format!("{:?}", with(|d| d.support = 0.03))
    );
    let e =
        serde_json::from_str::<Box<dyn Descriptor>>(r#"{"type": "covariance", "suport": 0.03}"#)
            .unwrap_err();
    assert!(e.to_string().contains("suport"), "{e}");
}

#[test]
fn bad_parameters_name_their_field() {
    let third = 1.0 / 3.0;
    let cases: Vec<(CovarianceDescriptor, &str, &str)> = vec![
        (with(|d| d.support = 0.0), "support", "(0, 0.5]"),
        (with(|d| d.support = -0.1), "support", "(0, 0.5]"),
        (with(|d| d.support = 0.51), "support", "(0, 0.5]"),
        (with(|d| d.support = f64::NAN), "support", "(0, 0.5]"),
        (with(|d| d.support = f64::INFINITY), "support", "(0, 0.5]"),
        (
            with(|d| {
                d.w_sigma = -0.2;
                d.w_tau = 0.6;
                d.w_rho = 0.6;
            }),
            "w_sigma",
            "[0, 1]",
        ),
        (with(|d| d.w_tau = f64::NAN), "w_tau", "[0, 1]"),
        (
            with(|d| {
                d.w_sigma = 0.0;
                d.w_tau = -0.5;
                d.w_rho = 1.5;
            }),
            "w_tau",
            "[0, 1]",
        ),
        (with(|d| d.w_rho = f64::NEG_INFINITY), "w_rho", "[0, 1]"),
        (with(|d| d.w_sigma = 0.5), "w_sigma", "sum to 1"),
        (with(|d| d.w_rho = third + 1e-8), "w_sigma", "sum to 1"),
    ];
    for (d, field, allowed) in cases {
        let e = Descriptor::validate(&d).unwrap_err();
        assert_eq!(e.field, field, "{d:?}: {e}");
        assert!(e.message.contains(allowed), "{d:?}: {e}");
        // describe and costs refuse too, naming the field within its section.
        let c = sampled_points(&fixtures::square(1.0), true, 64);
        match d.describe(&c, &features(&[0])) {
            Err(Error::Spec(e)) => assert_eq!(e.field, format!("descriptor.{field}")),
            other => panic!("{other:?}"),
        }
    }
    // Within tolerance, and the widest support, are fine.
    assert!(Descriptor::validate(&with(|d| d.w_rho = third + 1e-10)).is_ok());
    assert!(Descriptor::validate(&with(|d| d.support = 0.5)).is_ok());
    assert!(Descriptor::validate(&with(|d| {
        d.w_sigma = 1.0;
        d.w_tau = 0.0;
        d.w_rho = 0.0;
    }))
    .is_ok());
}

#[test]
fn bad_features_are_stage_errors() {
    let d = CovarianceDescriptor::default();
    let c = sampled_points(&fixtures::square(1.0), true, 64);
    let f = |index| Feature {
        index,
        kind: FeatureKind::Corner,
        strength: 0.0,
    };
    for bad in [vec![f(c.len())], vec![f(3), f(2)], vec![f(3), f(3)]] {
        match d.describe(&c, &bad) {
            Err(Error::Stage { stage, .. }) => assert_eq!(stage, "covariance"),
            other => panic!("{other:?}"),
        }
    }
    let empty = d.describe(&c, &[]).unwrap();
    assert!(empty.is_empty());
    assert_eq!(empty.names, COLUMNS);
    // The widest support on a closed contour (the window is the whole loop) still works.
    let wide = with(|d| d.support = 0.5);
    let rows = wide.feature_rows(&c, &features(&[0, 10])).unwrap();
    assert!(rows.iter().all(|r| r.feature_variation.is_finite()));
}

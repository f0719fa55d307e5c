//! Every stage's output is checked, and a stage that breaks its trait's contract fails with
//! an error naming its type tag (not "a bug in shapemorph"): a descriptor's NaN or negative
//! costs, tables or rows of the wrong size; a detector's NaN strength; a matcher's pairs out
//! of path order or NaN costs; an interpolation's frames of the wrong length or not finite;
//! any stage's internal error.

use serde::{Deserialize, Serialize};
use shapemorph::covariance::CovarianceDescriptor;
use shapemorph::kurbo::Point;
use shapemorph::skip_dp::SkipDp;
use shapemorph::{
    stage::{
        CostTables, Descriptor, Descriptors, Feature, FeatureDetector, Interpolation, MatchProblem,
        Matcher, Matching, PathInterpolator, SampledContour,
    },
    Contour, Error, Pipeline,
};
use shapemorph_fixtures as fixtures;

/// The covariance descriptor, with one output broken as `fault` says.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FaultyDescriptor {
    fault: String,
}

shapemorph::stage::register_stage!(Descriptor, "tests/faulty-descriptor", "covariance, broken");

#[typetag::serde(name = "tests/faulty-descriptor")]
impl Descriptor for FaultyDescriptor {
    fn describe(&self, c: &SampledContour, f: &[Feature]) -> Result<Descriptors, Error> {
        let mut d = CovarianceDescriptor::default().describe(c, f)?;
        match self.fault.as_str() {
            "rows" => {
                d.rows.pop();
            }
            "row-width" => d.rows[0].push(1.0),
            "internal" => return Err(Error::Internal("lost track".into())),
            _ => {}
        }
        Ok(d)
    }

    fn reversed(&self, d: &Descriptors) -> Result<Descriptors, Error> {
        let mut r = CovarianceDescriptor::default().reversed(d)?;
        if self.fault == "reversed" {
            r.rows.pop();
        }
        Ok(r)
    }

    fn costs(&self, s: &Descriptors, t: &Descriptors) -> Result<CostTables, Error> {
        let mut c = CovarianceDescriptor::default().costs(s, t)?;
        match self.fault.as_str() {
            "nan-cost" => c.similarity.data[1] = f64::NAN,
            "negative-discard" => c.discard_target[0] = -1.0,
            "table-shape" => {
                c.discard_source.pop();
            }
            "table-size" => {
                // Consistent tables, one source feature short.
                let cols = c.similarity.cols;
                c.similarity.rows -= 1;
                c.similarity.data.truncate(c.similarity.rows * cols);
                c.discard_source.pop();
            }
            _ => {}
        }
        Ok(c)
    }
}

/// The skip DP, its answer broken as `fault` says.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FaultyMatcher {
    fault: String,
}

shapemorph::stage::register_stage!(Matcher, "tests/faulty-matcher", "skip-dp, broken");

#[typetag::serde(name = "tests/faulty-matcher")]
impl Matcher for FaultyMatcher {
    fn match_features(&self, p: &MatchProblem<'_>) -> Result<Matching, Error> {
        let mut m = SkipDp::default().match_features(p)?;
        match self.fault.as_str() {
            "order" => m.pairs.swap(1, 3),
            "nan-cost" => m.pairs[0].cost = f64::NAN,
            "discard" => m.discarded_target.push(10_000),
            _ => {}
        }
        Ok(m)
    }
}

/// Every feature's strength NaN.
#[derive(Debug, Serialize, Deserialize)]
struct NanStrength {}

shapemorph::stage::register_stage!(Detector, "tests/nan-strength", "ipan, strengths NaN");

#[typetag::serde(name = "tests/nan-strength")]
impl FeatureDetector for NanStrength {
    fn detect(&self, c: &SampledContour) -> Result<Vec<Feature>, Error> {
        let mut f = shapemorph::ipan::Ipan::default().detect(c)?;
        f[0].strength = f64::NAN;
        Ok(f)
    }
}

/// Linear blending whose frames are broken as `fault` says.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FaultyInterpolator {
    fault: String,
}

shapemorph::stage::register_stage!(Interpolator, "tests/faulty-interpolator", "linear, broken");

#[derive(Debug)]
struct Broken {
    a: Vec<Point>,
    b: Vec<Point>,
    fault: String,
}

impl Interpolation for Broken {
    fn vertex_count(&self) -> usize {
        self.a.len() + usize::from(self.fault == "count")
    }

    fn frame_into(&self, t: f64, out: &mut Vec<Point>) {
        out.clear();
        out.extend(self.a.iter().zip(&self.b).map(|(a, b)| a.lerp(*b, t)));
        match self.fault.as_str() {
            "length" => {
                out.pop();
            }
            "nan" => out[2].x = f64::NAN,
            _ => {}
        }
    }
}

#[typetag::serde(name = "tests/faulty-interpolator")]
impl PathInterpolator for FaultyInterpolator {
    fn prepare(&self, a: &[Point], b: &[Point], _: bool) -> Result<Box<dyn Interpolation>, Error> {
        Ok(Box::new(Broken {
            a: a.to_vec(),
            b: b.to_vec(),
            fault: self.fault.clone(),
        }))
    }
}

/// The error of morphing two stars with `spec`; it must be the failure of stage `tag`.
fn failure(spec: &str, tag: &str) -> String {
    let p = Pipeline::from_toml(spec).unwrap();
    let a = Contour::polygon(&fixtures::star(5, 50.0, 20.0)).unwrap();
    let b = Contour::from_bezpath(&fixtures::fish()).unwrap();
    let e = p.morph(&a, &b).unwrap_err();
    let text = e.to_string();
    assert!(!text.contains("bug in shapemorph"), "{text}");
    match e {
        Error::Stage { stage, message } => {
            assert_eq!(stage, tag, "{text}");
            message
        }
        other => panic!("not a stage error: {other}"),
    }
}

fn descriptor(fault: &str) -> String {
    failure(
        &format!("[descriptor]\ntype = \"tests/faulty-descriptor\"\nfault = \"{fault}\"\n"),
        "tests/faulty-descriptor",
    )
}

#[test]
fn a_descriptors_nan_cost_names_its_tag() {
    let m = descriptor("nan-cost");
    assert_eq!(m, "similarity cost 1 is NaN, not a number >= 0");
    let e = Pipeline::from_toml(
        "[descriptor]\ntype = \"tests/faulty-descriptor\"\nfault = \"nan-cost\"\n",
    )
    .unwrap()
    .morph(
        &Contour::polygon(&fixtures::star(5, 50.0, 20.0)).unwrap(),
        &Contour::from_bezpath(&fixtures::fish()).unwrap(),
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "stage `tests/faulty-descriptor` failed: similarity cost 1 is NaN, not a number >= 0"
    );
    assert!(descriptor("negative-discard").starts_with("target discard cost 0 is -1"));
}

#[test]
fn a_descriptors_tables_and_rows_of_the_wrong_size_name_its_tag() {
    assert!(descriptor("table-shape").contains("cost tables disagree"));
    let m = descriptor("table-size");
    assert!(
        m.contains("cost tables for") && m.contains("features, there are"),
        "{m}"
    );
    assert!(descriptor("rows").starts_with("described"));
    assert!(descriptor("row-width").contains("values for"));
    assert!(descriptor("internal").contains("lost track"));
}

#[test]
fn a_descriptors_reversed_rows_are_checked_on_open_contours() {
    let p = Pipeline::from_toml(
        "[descriptor]\ntype = \"tests/faulty-descriptor\"\nfault = \"reversed\"\n",
    )
    .unwrap();
    let line = |k: f64| {
        Contour::polyline(&[
            Point::new(0.0, 0.0),
            Point::new(10.0, k),
            Point::new(20.0, 0.0),
            Point::new(30.0, 2.0 * k),
        ])
        .unwrap()
    };
    match p.morph(&line(4.0), &line(6.0)).unwrap_err() {
        Error::Stage { stage, message } => {
            assert_eq!(stage, "tests/faulty-descriptor");
            assert!(message.starts_with("reversed"), "{message}");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn a_detectors_nan_strength_names_its_tag() {
    let m = failure(
        "[detector]\ntype = \"tests/nan-strength\"\n",
        "tests/nan-strength",
    );
    assert!(m.contains("strength NaN"), "{m}");
}

#[test]
fn a_matchers_bad_answer_names_its_tag() {
    let matcher = |fault: &str| {
        failure(
            &format!("[matcher]\ntype = \"tests/faulty-matcher\"\nfault = \"{fault}\"\n"),
            "tests/faulty-matcher",
        )
    };
    assert!(matcher("order").contains("path order"));
    assert!(matcher("nan-cost").contains("has cost NaN"));
    assert!(matcher("discard").contains("discarded target feature 10000"));
    // The unbroken wrapper passes every check: the checks accept the skip DP's answers.
    assert!(
        Pipeline::from_toml("[matcher]\ntype = \"tests/faulty-matcher\"\nfault = \"\"\n")
            .unwrap()
            .morph(
                &Contour::polygon(&fixtures::star(5, 50.0, 20.0)).unwrap(),
                &Contour::from_bezpath(&fixtures::fish()).unwrap(),
            )
            .is_ok()
    );
}

#[test]
fn an_interpolations_bad_frames_name_its_tag() {
    let interp = |fault: &str| {
        failure(
            &format!("[interpolator]\ntype = \"tests/faulty-interpolator\"\nfault = \"{fault}\"\n"),
            "tests/faulty-interpolator",
        )
    };
    assert!(interp("count").starts_with("prepared"));
    assert!(interp("length").contains("the frame at t = 0.5 has"));
    assert!(interp("nan").contains("vertex 2 of the frame at t = 0.5 is not finite"));
}

#[test]
fn the_stages_here_are_listed() {
    assert!(shapemorph::stage::unlisted_stages().is_empty());
}

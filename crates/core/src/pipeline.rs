//! The pipeline (sampling parameters and one stage of each kind), its spec, and the morph it
//! builds.

use kurbo::{BezPath, Point};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::contour::Contour;
use crate::correspondence::{correspond, Correspondence, CorrespondenceParams};
use crate::error::{Error, SpecError};
use crate::sampling::{SampledContour, SamplingParams};
use crate::stage::{
    Alignment, Descriptor, Descriptors, Feature, FeatureDetector, FeatureKind, FeaturePair,
    Interpolation, MatchProblem, Matcher, Matching, PathInterpolator,
};

/// Type tag of the default feature detector (IPAN99, paper §2).
pub const DEFAULT_DETECTOR: &str = "ipan";
/// Type tag of the default descriptor (covariance descriptors, paper §2.1-§3.2).
pub const DEFAULT_DESCRIPTOR: &str = "covariance";
/// Type tag of the default matcher (the skip dynamic program, paper §3.3-§3.5).
pub const DEFAULT_MATCHER: &str = "skip-dp";
/// Type tag of the default interpolator (Sederberg's intrinsic interpolation, paper §4).
pub const DEFAULT_INTERPOLATOR: &str = "intrinsic";

/// The sections a spec may have.
pub const SECTIONS: [&str; 6] = [
    "sampling",
    "detector",
    "descriptor",
    "matcher",
    "correspondence",
    "interpolator",
];

/// A morphing pipeline: sampling, one stage of each kind, and the correspondence
/// parameters. It serializes to the spec format (TOML or JSON), stages named by type tag.
#[derive(Debug, Serialize)]
pub struct Pipeline {
    /// Dense semi-uniform sampling.
    pub sampling: SamplingParams,
    /// Feature points among the samples.
    pub detector: Box<dyn FeatureDetector>,
    /// Per-feature descriptors and the cost tables.
    pub descriptor: Box<dyn Descriptor>,
    /// Feature correspondence.
    pub matcher: Box<dyn Matcher>,
    /// Vertex correspondence from feature pairs.
    pub correspondence: CorrespondenceParams,
    /// In-between shapes.
    pub interpolator: Box<dyn PathInterpolator>,
}

impl Pipeline {
    /// A pipeline of the given stages with default sampling and correspondence.
    pub fn new(
        detector: impl FeatureDetector + 'static,
        descriptor: impl Descriptor + 'static,
        matcher: impl Matcher + 'static,
        interpolator: impl PathInterpolator + 'static,
    ) -> Pipeline {
        Pipeline {
            sampling: SamplingParams::default(),
            detector: Box::new(detector),
            descriptor: Box::new(descriptor),
            matcher: Box::new(matcher),
            correspondence: CorrespondenceParams::default(),
            interpolator: Box::new(interpolator),
        }
    }

    /// The default pipeline, built from an empty spec: every stage by its default tag. Fails
    /// only when a default stage is not linked in (use the `shapemorph` facade crate, which
    /// links them all).
    pub fn try_default() -> Result<Pipeline, SpecError> {
        Pipeline::from_value(Value::Object(Map::new()))
    }

    /// Reads a TOML spec.
    pub fn from_toml(text: &str) -> Result<Pipeline, SpecError> {
        let table: toml::Table = toml::from_str(text).map_err(|e| {
            let at = e
                .span()
                .map(|r| {
                    let before = &text[..r.start.min(text.len())];
                    let line = before.matches('\n').count() + 1;
                    let col = before.len() - before.rfind('\n').map_or(0, |k| k + 1) + 1;
                    format!(" (line {line}, column {col})")
                })
                .unwrap_or_default();
            SpecError::new("", format!("not valid TOML{at}: {}", e.message()))
        })?;
        if let Some((path, v)) = non_finite(&toml::Value::Table(table.clone()), String::new()) {
            return Err(SpecError::new(
                path,
                format!("must be a finite number, got {v}"),
            ));
        }
        let value = serde_json::to_value(table)
            .map_err(|e| SpecError::new("", format!("unsupported TOML value: {e}")))?;
        Pipeline::from_value(value)
    }

    /// Reads a JSON spec.
    pub fn from_json(text: &str) -> Result<Pipeline, SpecError> {
        let value: Value = serde_json::from_str(text)
            .map_err(|e| SpecError::new("", format!("not valid JSON: {e}")))?;
        Pipeline::from_value(value)
    }

    /// Reads a spec from a JSON value. Missing sections take defaults, a stage section without
    /// `type` is the default stage of that kind; unknown sections, unknown stage types,
    /// unknown fields, wrong types and out-of-range values are errors that name the field.
    pub fn from_value(value: Value) -> Result<Pipeline, SpecError> {
        let Value::Object(mut map) = value else {
            return Err(SpecError::new("", "a spec must be a table of sections"));
        };
        let mut unknown: Vec<&String> = map
            .keys()
            .filter(|k| !SECTIONS.contains(&k.as_str()))
            .collect();
        unknown.sort();
        if let Some(k) = unknown.first() {
            return Err(SpecError::new(
                k.as_str(),
                format!("unknown section; the sections are {}", quoted(&SECTIONS)),
            ));
        }
        let sampling: SamplingParams = plain_section(&mut map, "sampling")?;
        let correspondence: CorrespondenceParams = plain_section(&mut map, "correspondence")?;
        let detector: Box<dyn FeatureDetector> =
            stage_section(&mut map, "detector", DEFAULT_DETECTOR)?;
        let descriptor: Box<dyn Descriptor> =
            stage_section(&mut map, "descriptor", DEFAULT_DESCRIPTOR)?;
        let matcher: Box<dyn Matcher> = stage_section(&mut map, "matcher", DEFAULT_MATCHER)?;
        let interpolator: Box<dyn PathInterpolator> =
            stage_section(&mut map, "interpolator", DEFAULT_INTERPOLATOR)?;
        let p = Pipeline {
            sampling,
            detector,
            descriptor,
            matcher,
            correspondence,
            interpolator,
        };
        p.validate()?;
        Ok(p)
    }

    /// The spec as TOML.
    pub fn to_toml(&self) -> Result<String, Error> {
        toml::to_string(self)
            .map_err(|e| Error::Internal(format!("spec does not serialize to TOML: {e}")))
    }

    /// The spec as pretty JSON.
    pub fn to_json(&self) -> Result<String, Error> {
        serde_json::to_string_pretty(self)
            .map_err(|e| Error::Internal(format!("spec does not serialize to JSON: {e}")))
    }

    /// Checks every parameter; the error names the field (`detector.d_max`).
    pub fn validate(&self) -> Result<(), SpecError> {
        self.sampling
            .validate()
            .map_err(|e| e.in_section("sampling"))?;
        self.detector
            .validate()
            .map_err(|e| e.in_section("detector"))?;
        self.descriptor
            .validate()
            .map_err(|e| e.in_section("descriptor"))?;
        self.matcher
            .validate()
            .map_err(|e| e.in_section("matcher"))?;
        self.correspondence
            .validate()
            .map_err(|e| e.in_section("correspondence"))?;
        self.interpolator
            .validate()
            .map_err(|e| e.in_section("interpolator"))?;
        Ok(())
    }

    /// Samples a contour, finds its features and describes them.
    pub fn analyze(&self, contour: &Contour) -> Result<Analysis, Error> {
        self.validate()?;
        let sampled = SampledContour::new(contour, &self.sampling)?;
        let features = self.detector.detect(&sampled)?;
        check_features(&features, &sampled, &*self.detector)?;
        let descriptors = self.descriptor.describe(&sampled, &features)?;
        if descriptors.len() != features.len() {
            return Err(stage_error(
                &*self.descriptor,
                format!(
                    "described {} features, there are {}",
                    descriptors.len(),
                    features.len()
                ),
            ));
        }
        Ok(Analysis {
            sampled,
            features,
            descriptors,
        })
    }

    /// Matches the features of two analysed contours.
    pub fn match_analyses(&self, source: &Analysis, target: &Analysis) -> Result<Matching, Error> {
        let closed = source.sampled.is_closed();
        same_kind(closed, target.sampled.is_closed())?;
        let forward = self
            .descriptor
            .costs(&source.descriptors, &target.descriptors)?;
        forward.check()?;
        let reversed_tables = if closed {
            None
        } else {
            let rev = self.descriptor.reversed(&target.descriptors)?;
            let t = self.descriptor.costs(&source.descriptors, &rev)?;
            t.check()?;
            Some(t)
        };
        let problem = MatchProblem {
            closed,
            forward: &forward,
            reversed: reversed_tables.as_ref(),
        };
        let m = self.matcher.match_features(&problem)?;
        check_matching(
            &m,
            source.features.len(),
            target.features.len(),
            &*self.matcher,
        )?;
        Ok(m)
    }

    /// Analyses both contours, matches them, builds the vertex correspondence and prepares the
    /// interpolation.
    pub fn morph(&self, source: &Contour, target: &Contour) -> Result<Morph, Error> {
        // Before any analysis: a mismatch is known from the inputs alone.
        same_kind(source.is_closed(), target.is_closed())?;
        let a = self.analyze(source)?;
        let b = self.analyze(target)?;
        let matching = self.match_analyses(&a, &b)?;
        let su: Vec<f64> = a
            .features
            .iter()
            .map(|f| a.sampled.samples()[f.index].u)
            .collect();
        let tu: Vec<f64> = b
            .features
            .iter()
            .map(|f| b.sampled.samples()[f.index].u)
            .collect();
        let reversed = matches!(matching.alignment, Alignment::Open { reversed: true });
        let correspondence = correspond(
            source,
            target,
            &su,
            &tu,
            &matching.pairs,
            reversed,
            &self.correspondence,
        )?;
        let interpolation = self.interpolator.prepare(
            &correspondence.source,
            &correspondence.target,
            correspondence.closed,
        )?;
        if interpolation.vertex_count() != correspondence.source.len() {
            return Err(stage_error(
                &*self.interpolator,
                format!(
                    "prepared {} vertices for a correspondence of {}",
                    interpolation.vertex_count(),
                    correspondence.source.len()
                ),
            ));
        }
        Ok(Morph {
            source: a,
            target: b,
            matching,
            correspondence,
            interpolation,
        })
    }
}

/// An error unless both contours are closed or both open.
pub(crate) fn same_kind(source_closed: bool, target_closed: bool) -> Result<(), Error> {
    let word = |closed: bool| if closed { "closed" } else { "open" };
    if source_closed != target_closed {
        return Err(Error::Incompatible(format!(
            "the source is {} and the target is {}; both must be closed or both open",
            word(source_closed),
            word(target_closed)
        )));
    }
    Ok(())
}

fn quoted(items: &[&str]) -> String {
    items
        .iter()
        .map(|s| format!("`{s}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn plain_section<T: for<'de> Deserialize<'de> + Default>(
    map: &mut Map<String, Value>,
    name: &str,
) -> Result<T, SpecError> {
    match map.remove(name) {
        None => Ok(T::default()),
        Some(v @ Value::Object(_)) => serde_json::from_value::<T>(v.clone()).map_err(|e| {
            let field =
                failing_field::<T>(&v, None).map_or(name.to_owned(), |f| format!("{name}.{f}"));
            SpecError::new(field, clean_serde(&e.to_string()))
        }),
        Some(_) => Err(SpecError::new(name, "must be a table")),
    }
}

fn stage_section<T: ?Sized>(
    map: &mut Map<String, Value>,
    name: &str,
    default_tag: &str,
) -> Result<Box<T>, SpecError>
where
    Box<T>: for<'de> Deserialize<'de>,
{
    let mut v = match map.remove(name) {
        None => Value::Object(Map::new()),
        Some(v @ Value::Object(_)) => v,
        Some(_) => return Err(SpecError::new(name, "must be a table with a `type`")),
    };
    let obj = v.as_object_mut().expect("checked to be an object");
    match obj.get("type") {
        None => {
            obj.insert("type".into(), Value::String(default_tag.into()));
        }
        Some(Value::String(_)) => {}
        Some(_) => {
            return Err(SpecError::new(
                format!("{name}.type"),
                "must be a string naming a stage type",
            ))
        }
    }
    let tag = obj["type"].as_str().unwrap_or_default().to_owned();
    let kind = SECTIONS_KIND
        .iter()
        .find(|(s, _)| *s == name)
        .map(|(_, k)| *k);
    serde_json::from_value::<Box<T>>(v.clone()).map_err(|e| {
        let msg = e.to_string();
        if msg.starts_with(&format!("unknown variant `{tag}`")) {
            let known: Vec<&str> = crate::registry::stages()
                .into_iter()
                .filter(|s| Some(s.kind) == kind)
                .map(|s| s.tag)
                .collect();
            SpecError::new(
                format!("{name}.type"),
                format!(
                    "unknown {name} type `{tag}`; the known types are {}",
                    quoted(&known)
                ),
            )
        } else {
            let field = failing_field::<Box<T>>(&v, Some(&tag))
                .map_or(name.to_owned(), |f| format!("{name}.{f}"));
            SpecError::new(field, format!("stage `{tag}`: {}", clean_serde(&msg)))
        }
    })
}

/// The first field (in name order) that fails to deserialize on its own: serde's messages
/// say what was wrong but not where.
fn failing_field<T: for<'de> Deserialize<'de>>(v: &Value, tag: Option<&str>) -> Option<String> {
    let obj = v.as_object()?;
    let mut keys: Vec<&String> = obj.keys().filter(|k| k.as_str() != "type").collect();
    keys.sort();
    keys.into_iter()
        .find(|k| {
            let mut one = Map::new();
            if let Some(tag) = tag {
                one.insert("type".into(), Value::String(tag.into()));
            }
            one.insert((*k).clone(), obj[k.as_str()].clone());
            serde_json::from_value::<T>(Value::Object(one)).is_err()
        })
        .cloned()
}

const SECTIONS_KIND: [(&str, crate::registry::StageKind); 4] = [
    ("detector", crate::registry::StageKind::Detector),
    ("descriptor", crate::registry::StageKind::Descriptor),
    ("matcher", crate::registry::StageKind::Matcher),
    ("interpolator", crate::registry::StageKind::Interpolator),
];

/// The first float that is not finite (TOML has `nan` and `inf`; JSON has neither), by path.
fn non_finite(v: &toml::Value, path: String) -> Option<(String, f64)> {
    let join = |k: &str| {
        if path.is_empty() {
            k.to_owned()
        } else {
            format!("{path}.{k}")
        }
    };
    match v {
        toml::Value::Float(f) if !f.is_finite() => Some((path, *f)),
        toml::Value::Table(t) => t.iter().find_map(|(k, x)| non_finite(x, join(k))),
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| non_finite(x, format!("{path}[{i}]"))),
        _ => None,
    }
}

/// serde_json appends " at line 0 column 0" to errors from values; drop it.
fn clean_serde(msg: &str) -> String {
    match msg.find(" at line ") {
        Some(k) => msg[..k].to_owned(),
        None => msg.to_owned(),
    }
}

fn stage_error<S: serde::Serialize + ?Sized>(stage: &S, message: String) -> Error {
    Error::Stage {
        stage: stage_tag(stage),
        message,
    }
}

/// The type tag a boxed stage serializes with.
pub fn stage_tag<S: serde::Serialize + ?Sized>(stage: &S) -> String {
    serde_json::to_value(stage)
        .ok()
        .and_then(|v| v.get("type").and_then(|t| t.as_str()).map(str::to_owned))
        .unwrap_or_else(|| "?".into())
}

fn check_features(
    features: &[Feature],
    sampled: &SampledContour,
    detector: &dyn FeatureDetector,
) -> Result<(), Error> {
    let n = sampled.len();
    let err = |m: String| stage_error(detector, m);
    if features.is_empty() {
        return Err(err("found no feature points".into()));
    }
    for w in features.windows(2) {
        if w[1].index <= w[0].index {
            return Err(err(format!(
                "feature indices must be strictly ascending, got {} then {}",
                w[0].index, w[1].index
            )));
        }
    }
    if let Some(f) = features.iter().find(|f| f.index >= n) {
        return Err(err(format!("feature at sample {} of {n}", f.index)));
    }
    if !sampled.is_closed()
        && (features[0].index != 0 || features[features.len() - 1].index != n - 1)
    {
        return Err(err("an open contour's two ends must be features".into()));
    }
    Ok(())
}

fn check_matching(m: &Matching, ns: usize, nt: usize, matcher: &dyn Matcher) -> Result<(), Error> {
    if let Some(p) = m.pairs.iter().find(|p| p.source >= ns || p.target >= nt) {
        return Err(stage_error(
            matcher,
            format!(
                "pair ({}, {}) is out of range ({ns} source, {nt} target features)",
                p.source, p.target
            ),
        ));
    }
    if m.pairs.is_empty() {
        return Err(stage_error(matcher, "matched no feature".into()));
    }
    Ok(())
}

/// A contour analysed by a pipeline: samples, features and their descriptors.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// The samples.
    pub sampled: SampledContour,
    /// The feature points (indices into the samples).
    pub features: Vec<Feature>,
    /// One descriptor row per feature.
    pub descriptors: Descriptors,
}

/// A feature point reported in the input's own terms.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FeaturePoint {
    /// Index of the feature in processing order.
    pub feature: usize,
    /// Corner, endpoint or virtual.
    pub kind: FeatureKind,
    /// Arc-length fraction from the input's start in the input's direction.
    pub s: f64,
    /// Position in input coordinates.
    pub point: Point,
}

impl Analysis {
    /// Feature `k` in the input's own terms.
    #[must_use]
    pub fn feature_point(&self, k: usize) -> FeaturePoint {
        let f = self.features[k];
        FeaturePoint {
            feature: k,
            kind: f.kind,
            s: self.sampled.input_fraction(f.index),
            point: self.sampled.input_point(f.index),
        }
    }

    /// Every feature in the input's own terms, in processing order.
    #[must_use]
    pub fn feature_points(&self) -> Vec<FeaturePoint> {
        (0..self.features.len())
            .map(|k| self.feature_point(k))
            .collect()
    }
}

/// A matched pair in the inputs' own terms.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MatchedPair {
    /// The source feature.
    pub source: FeaturePoint,
    /// The target feature.
    pub target: FeaturePoint,
    /// `SimCost` of the pair.
    pub cost: f64,
}

/// A prepared morph between two contours: `frame(t)` is cheap.
#[derive(Debug)]
pub struct Morph {
    source: Analysis,
    target: Analysis,
    matching: Matching,
    correspondence: Correspondence,
    interpolation: Box<dyn Interpolation>,
}

impl Morph {
    /// The source's analysis.
    #[must_use]
    pub fn source(&self) -> &Analysis {
        &self.source
    }

    /// The target's analysis.
    #[must_use]
    pub fn target(&self) -> &Analysis {
        &self.target
    }

    /// The matcher's answer (all pairs, discards, total cost, alignment).
    #[must_use]
    pub fn matching(&self) -> &Matching {
        &self.matching
    }

    /// The one-to-one feature pairs in the inputs' own terms, in path order.
    #[must_use]
    pub fn pairs(&self) -> Vec<MatchedPair> {
        self.correspondence
            .pairs
            .iter()
            .map(|p: &FeaturePair| MatchedPair {
                source: self.source.feature_point(p.source),
                target: self.target.feature_point(p.target),
                cost: p.cost,
            })
            .collect()
    }

    /// The vertex correspondence the frames interpolate.
    #[must_use]
    pub fn correspondence(&self) -> &Correspondence {
        &self.correspondence
    }

    /// Whether the frames are closed polygons.
    #[must_use]
    pub fn is_closed(&self) -> bool {
        self.correspondence.closed
    }

    /// Number of vertices of every frame.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.interpolation.vertex_count()
    }

    /// The frame at `t`, clamped to `[0, 1]` (NaN is taken as 0).
    #[must_use]
    pub fn frame(&self, t: f64) -> Vec<Point> {
        let mut out = Vec::with_capacity(self.vertex_count());
        self.frame_into(t, &mut out);
        out
    }

    /// Writes the frame at `t` into `out` (replacing its contents); no allocation once `out`
    /// has room for [`Morph::vertex_count`] points.
    pub fn frame_into(&self, t: f64, out: &mut Vec<Point>) {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        self.interpolation.frame_into(t, out);
    }

    /// The frame at `t` as a kurbo path (closed with `ClosePath` when the contours are).
    #[must_use]
    pub fn frame_path(&self, t: f64) -> BezPath {
        polygon_path(&self.frame(t), self.is_closed())
    }
}

/// A polygon or polyline as a kurbo path.
#[must_use]
pub fn polygon_path(points: &[Point], closed: bool) -> BezPath {
    let mut path = BezPath::new();
    if let Some((first, rest)) = points.split_first() {
        path.move_to(*first);
        for p in rest {
            path.line_to(*p);
        }
        if closed {
            path.close_path();
        }
    }
    path
}

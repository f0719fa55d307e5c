//! The spec: a pipeline read from and written to TOML or JSON, stages named by type tag,
//! errors naming the field.

use serde::Deserialize;
use serde_json::{Map, Value};

use crate::assign::ContourAssigner;
use crate::correspondence::CorrespondenceParams;
use crate::error::SpecError;
use crate::pipeline::{Pipeline, SECTIONS};
use crate::pose::Pose;
use crate::registry::StageKind;
use crate::sampling::SamplingParams;
use crate::shape_morph::ContourParams;
use crate::stage::{Descriptor, FeatureDetector, Matcher, PathInterpolator};

impl Pipeline {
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
            .filter(|k| !SECTIONS.contains(&k.as_str()) && k.as_str() != "pose")
            .collect();
        unknown.sort();
        if let Some(k) = unknown.first() {
            return Err(SpecError::new(
                k.as_str(),
                format!(
                    "unknown section; the sections are {} (and the key `pose`)",
                    quoted(&SECTIONS)
                ),
            ));
        }
        let pose = match map.remove("pose") {
            None => Pose::default(),
            Some(Value::String(s)) => s
                .parse::<Pose>()
                .map_err(|e| SpecError::new("pose", e.to_string()))?,
            Some(other) => {
                return Err(SpecError::new(
                    "pose",
                    format!("must be the string \"keep\" or \"free\", got {other}"),
                ))
            }
        };
        let sampling: SamplingParams = plain_section(&mut map, "sampling")?;
        let correspondence: CorrespondenceParams = plain_section(&mut map, "correspondence")?;
        let contours: ContourParams = plain_section(&mut map, "contours")?;
        let detector: Box<dyn FeatureDetector> = stage_section(&mut map, StageKind::Detector)?;
        let descriptor: Box<dyn Descriptor> = stage_section(&mut map, StageKind::Descriptor)?;
        let matcher: Box<dyn Matcher> = stage_section(&mut map, StageKind::Matcher)?;
        let interpolator: Box<dyn PathInterpolator> =
            stage_section(&mut map, StageKind::Interpolator)?;
        let assigner: Box<dyn ContourAssigner> = stage_section(&mut map, StageKind::Assigner)?;
        let p = Pipeline {
            pose,
            sampling,
            detector: detector.into(),
            descriptor: descriptor.into(),
            matcher: matcher.into(),
            correspondence,
            interpolator: interpolator.into(),
            assigner: assigner.into(),
            contours,
        };
        p.validate()?;
        Ok(p)
    }
}

/// A pipeline deserializes from the spec format, exactly as [`Pipeline::from_value`] reads
/// it: a partial spec fills the defaults, and the errors name the field. So a struct of an
/// embedder's own configuration can hold a `Pipeline` and derive `Deserialize`.
///
/// ```
/// # use shapemorph_core::Pipeline;
/// #[derive(Debug, serde::Deserialize)]
/// struct Config {
///     frames: usize,
///     pipeline: Pipeline,
/// }
/// // An error names the field (with the `shapemorph` facade, which links the stage
/// // plugins, a partial spec such as `{"sampling": {"samples": 300}}` reads).
/// let err = serde_json::from_str::<Config>(r#"{"frames": 3, "pipeline": {"sampling": {"samples": "many"}}}"#)
///     .unwrap_err();
/// assert!(err.to_string().contains("sampling"), "{err}");
/// ```
impl<'de> Deserialize<'de> for Pipeline {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Pipeline, D::Error> {
        let value = Value::deserialize(d)?;
        Pipeline::from_value(value).map_err(serde::de::Error::custom)
    }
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
    kind: StageKind,
) -> Result<Box<T>, SpecError>
where
    Box<T>: for<'de> Deserialize<'de>,
{
    let name = kind.section();
    let default_tag = kind.default_tag();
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
    serde_json::from_value::<Box<T>>(v.clone()).map_err(|e| {
        let msg = e.to_string();
        if msg.starts_with(&format!("unknown variant `{tag}`")) {
            let known: Vec<&str> = crate::registry::stages()
                .into_iter()
                .filter(|s| s.kind == kind)
                .map(|s| s.tag)
                .collect();
            SpecError::new(
                format!("{name}.type"),
                format!(
                    "unknown {name} type `{tag}`; the known types are {}",
                    quoted(&known)
                ),
            )
        } else if msg.starts_with("non-unique tag") {
            SpecError::new(
                format!("{name}.type"),
                format!(
                    "two linked {name} types share the tag `{tag}`, so neither can be named; \
                     a stage from another crate must take a tag of its own, by convention \
                     `crate-name/stage-name`"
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

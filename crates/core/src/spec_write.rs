//! What a pipeline is equal to, its default, and its spec written as a user would: only what
//! differs from the defaults.

use serde_json::{Map, Value};

use crate::assign::ContourAssigner;
use crate::error::Error;
use crate::pipeline::{Pipeline, SECTIONS};
use crate::registry::StageKind;
use crate::stage::{Descriptor, FeatureDetector, Matcher, PathInterpolator};

/// The paper's pipeline, as an empty spec gives it ([`Pipeline::try_default`]).
///
/// # Panics
///
/// When a default stage is not linked into the program, which only happens with
/// `shapemorph-core` alone: the `shapemorph` facade links every bundled stage (and its
/// `default_pipeline()` is this pipeline).
///
/// ```
/// # use shapemorph_core::Pipeline;
/// // With the `shapemorph` facade:
/// // assert_eq!(Pipeline::default(), shapemorph::default_pipeline());
/// // assert_eq!(Pipeline::default().to_minimal_toml()?, "");
/// // `shapemorph-core` alone links no stage: there is no default to build.
/// assert!(Pipeline::try_default().is_err());
/// ```
impl Default for Pipeline {
    fn default() -> Pipeline {
        match Pipeline::try_default() {
            Ok(p) => p,
            Err(e) => panic!("the default pipeline needs the bundled stages linked in (the `shapemorph` crate links them): {e}"),
        }
    }
}

/// Two pipelines are equal when their specs are: the same stage types with the same
/// parameters, and the same sampling, correspondence and contour parameters (what
/// [`Pipeline::to_json`] writes).
///
/// ```
/// # use shapemorph_core::Pipeline;
/// // With the `shapemorph` facade:
/// // let mut p = shapemorph::default_pipeline();
/// // assert_eq!(p, p.clone());
/// // p.sampling.samples = 300;
/// // assert_ne!(p, shapemorph::default_pipeline());
/// ```
impl PartialEq for Pipeline {
    fn eq(&self, other: &Pipeline) -> bool {
        match (spec_value(self), spec_value(other)) {
            (Ok(a), Ok(b)) => a == b,
            _ => false,
        }
    }
}

impl Pipeline {
    /// The spec as TOML with only what differs from the defaults: a section's fields that
    /// differ from its defaults, a stage's `type` when it is not the default one and the
    /// parameters that differ from that stage type's own defaults (all of them, for a stage
    /// type that cannot be built from its `type` alone). The default pipeline writes nothing;
    /// a partial spec read and written back gives what it set. It reads back as the same
    /// pipeline. Sections in spec order, `type` first, then the fields by name.
    ///
    /// ```
    /// # use shapemorph_core::Pipeline;
    /// // With the `shapemorph` facade, which links the stages:
    /// // let p = Pipeline::from_toml("[sampling]\nsamples = 300\n[matcher]\nmax_skip = 2\n")?;
    /// // assert_eq!(p.to_minimal_toml()?, "[sampling]\nsamples = 300\n\n[matcher]\nmax_skip = 2\n");
    /// // (the `shapemorph` crate's docs run it)
    /// ```
    pub fn to_minimal_toml(&self) -> Result<String, Error> {
        let minimal = self.minimal_spec()?;
        let mut out = String::new();
        // Plain values (the pose) before the tables, as TOML needs.
        for (k, v) in ordered(&minimal) {
            if !v.is_object() {
                out.push_str(&toml_line(k, v)?);
            }
        }
        for (k, v) in ordered(&minimal) {
            let Value::Object(fields) = v else { continue };
            if !out.is_empty() {
                out.push('\n');
            }
            out.push_str(&format!("[{}]\n", toml_key(k)));
            let mut keys: Vec<&String> = fields.keys().collect();
            keys.sort_by_key(|k| (k.as_str() != "type", k.as_str()));
            for f in keys {
                out.push_str(&toml_line(f, &fields[f])?);
            }
        }
        Ok(out)
    }

    /// The spec of [`Pipeline::to_minimal_toml`] as a JSON value: only what differs from
    /// the defaults ([`Pipeline::from_value`] reads it back as the same pipeline).
    ///
    /// ```
    /// # use shapemorph_core::Pipeline;
    /// // With the `shapemorph` facade:
    /// // let p = Pipeline::from_json(r#"{"sampling": {"samples": 300}}"#)?;
    /// // assert_eq!(p.minimal_spec()?, serde_json::json!({"sampling": {"samples": 300}}));
    /// ```
    pub fn minimal_spec(&self) -> Result<Value, Error> {
        let full = spec_value(self)?;
        let base = spec_value(&Pipeline::try_default()?)?;
        let (Value::Object(full), Value::Object(base)) = (full, base) else {
            return Err(Error::Internal("a spec is not a table".into()));
        };
        let mut out = Map::new();
        for (key, value) in full {
            let kept = match StageKind::from_section(&key) {
                Some(kind) => minimal_stage(kind, value)?,
                None => difference(value, base.get(&key)),
            };
            if let Some(v) = kept {
                out.insert(key, v);
            }
        }
        Ok(Value::Object(out))
    }
}

/// The spec as a JSON value.
fn spec_value(p: &Pipeline) -> Result<Value, Error> {
    serde_json::to_value(p)
        .map_err(|e| Error::Internal(format!("spec does not serialize to JSON: {e}")))
}

/// The entries of a spec table in spec order: the sections of [`SECTIONS`] in that order,
/// any other key after them by name.
fn ordered(m: &Value) -> Vec<(&String, &Value)> {
    let Value::Object(m) = m else {
        return Vec::new();
    };
    let mut v: Vec<(&String, &Value)> = m.iter().collect();
    let rank = |k: &str| {
        SECTIONS
            .iter()
            .position(|s| *s == k)
            .unwrap_or(SECTIONS.len())
    };
    v.sort_by(|a, b| (rank(a.0), a.0).cmp(&(rank(b.0), b.0)));
    v
}

/// What of `value` differs from `base`: for two tables, the entries that differ (`None`
/// when none does); otherwise `value` when it differs.
fn difference(value: Value, base: Option<&Value>) -> Option<Value> {
    match (value, base) {
        (Value::Object(v), Some(Value::Object(b))) => {
            let kept: Map<String, Value> =
                v.into_iter().filter(|(k, x)| b.get(k) != Some(x)).collect();
            (!kept.is_empty()).then_some(Value::Object(kept))
        }
        (v, b) => (b != Some(&v)).then_some(v),
    }
}

/// A stage section without what its type's own defaults give, and without its `type` when
/// that is the kind's default.
fn minimal_stage(kind: StageKind, value: Value) -> Result<Option<Value>, Error> {
    let Value::Object(mut fields) = value else {
        return Ok(Some(value));
    };
    let Some(tag) = fields
        .get("type")
        .and_then(Value::as_str)
        .map(str::to_owned)
    else {
        return Ok(Some(Value::Object(fields)));
    };
    let mut only_type = Map::new();
    only_type.insert("type".into(), Value::String(tag.clone()));
    let defaults = stage_defaults(kind, Value::Object(only_type))?;
    if let Some(Value::Object(d)) = defaults {
        fields.retain(|k, v| k == "type" || d.get(k) != Some(v));
    }
    if tag == kind.default_tag() {
        fields.remove("type");
    }
    Ok((!fields.is_empty()).then_some(Value::Object(fields)))
}

/// The spec of the stage of kind `kind` that `spec` (a `type` alone) builds, or `None` when
/// that type needs more than its `type`.
fn stage_defaults(kind: StageKind, spec: Value) -> Result<Option<Value>, Error> {
    fn build<T: ?Sized>(spec: Value) -> Result<Option<Value>, Error>
    where
        Box<T>: serde::de::DeserializeOwned + serde::Serialize,
    {
        match serde_json::from_value::<Box<T>>(spec) {
            Ok(stage) => serde_json::to_value(&stage)
                .map(Some)
                .map_err(|e| Error::Internal(format!("a stage does not serialize: {e}"))),
            Err(_) => Ok(None),
        }
    }
    match kind {
        StageKind::Detector => build::<dyn FeatureDetector>(spec),
        StageKind::Descriptor => build::<dyn Descriptor>(spec),
        StageKind::Matcher => build::<dyn Matcher>(spec),
        StageKind::Interpolator => build::<dyn PathInterpolator>(spec),
        StageKind::Assigner => build::<dyn ContourAssigner>(spec),
    }
}

/// `key = value` and a newline, the value inline.
fn toml_line(key: &str, value: &Value) -> Result<String, Error> {
    let v = toml::Value::try_from(value)
        .map_err(|e| Error::Internal(format!("spec value `{key}` is not TOML: {e}")))?;
    Ok(format!("{} = {v}\n", toml_key(key)))
}

/// A key bare when TOML allows it, else quoted.
fn toml_key(key: &str) -> String {
    let bare = !key.is_empty()
        && key
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-');
    if bare {
        key.to_owned()
    } else {
        toml::Value::String(key.to_owned()).to_string()
    }
}

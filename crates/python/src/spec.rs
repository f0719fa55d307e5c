//! Specs from Python: a dict (any JSON-like value), a TOML or JSON string, a file, or the
//! defaults.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::{Map, Number, Value};
use shapemorph::SpecError;

use crate::errors::spec_error;

/// `value` as JSON, the field path `at` named in errors.
fn to_json(value: &Bound<'_, PyAny>, at: &str) -> Result<Value, SpecError> {
    let join = |k: &str| {
        if at.is_empty() {
            k.to_owned()
        } else {
            format!("{at}.{k}")
        }
    };
    if value.is_none() {
        return Err(SpecError::new(
            at,
            "None is not a spec value (leave the field out for its default)",
        ));
    }
    if let Ok(b) = value.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if value.is_instance_of::<PyInt>() {
        if let Ok(i) = value.extract::<i64>() {
            return Ok(Value::from(i));
        }
        if let Ok(u) = value.extract::<u64>() {
            return Ok(Value::from(u));
        }
        return Err(SpecError::new(at, "the integer is too large"));
    }
    if let Ok(f) = value.cast::<PyFloat>() {
        let x = f.value();
        return Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| SpecError::new(at, format!("must be a finite number, got {x}")));
    }
    if let Ok(s) = value.cast::<PyString>() {
        return s
            .to_str()
            .map(|s| Value::String(s.to_owned()))
            .map_err(|e| SpecError::new(at, format!("not a valid string: {e}")));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        let mut map = Map::new();
        for (k, v) in d.iter() {
            let Ok(k) = k.extract::<String>() else {
                return Err(SpecError::new(
                    at,
                    "the keys of a spec table must be strings",
                ));
            };
            let v = to_json(&v, &join(&k))?;
            map.insert(k, v);
        }
        return Ok(Value::Object(map));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        let items = value
            .try_iter()
            .map_err(|e| SpecError::new(at, e.to_string()))?;
        for (i, v) in items.enumerate() {
            let v = v.map_err(|e| SpecError::new(at, e.to_string()))?;
            out.push(to_json(&v, &join(&i.to_string()))?);
        }
        return Ok(Value::Array(out));
    }
    let kind = value
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "object".to_owned());
    Err(SpecError::new(
        at,
        format!("a spec value is a dict, list, str, int, float or bool, got {kind}"),
    ))
}

/// The pipeline of `spec`: None for the defaults, a dict, a TOML or JSON string (JSON when
/// it opens with `{`), or the path of a spec file (TOML, or JSON by extension).
pub(crate) fn pipeline(spec: Option<&Bound<'_, PyAny>>) -> PyResult<shapemorph::Pipeline> {
    let Some(spec) = spec.filter(|s| !s.is_none()) else {
        return Ok(shapemorph::default_pipeline());
    };
    let py = spec.py();
    let text_spec = |text: &str, json: bool| {
        if json {
            shapemorph::Pipeline::from_json(text)
        } else {
            shapemorph::Pipeline::from_toml(text)
        }
    };
    if let Ok(s) = spec.cast::<PyString>() {
        let text = s.to_str()?;
        return text_spec(text, text.trim_start().starts_with('{')).map_err(spec_error);
    }
    if spec.is_instance(&py.import("os")?.getattr("PathLike")?)? {
        let path: PathBuf = spec.extract()?;
        let text = std::fs::read_to_string(&path).map_err(|e| {
            pyo3::exceptions::PyOSError::new_err(format!("cannot read {}: {e}", path.display()))
        })?;
        let json = match path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
        {
            Some(e) => e == "json",
            None => text.trim_start().starts_with('{'),
        };
        return text_spec(&text, json)
            .map_err(|e| crate::errors::spec_error_in(e, &path.display().to_string()));
    }
    if spec.is_instance_of::<PyDict>() {
        let value = to_json(spec, "").map_err(spec_error)?;
        return shapemorph::Pipeline::from_value(value).map_err(spec_error);
    }
    Err(pyo3::exceptions::PyTypeError::new_err(format!(
        "a spec is None, a dict, a TOML or JSON string or a file path, got {}",
        spec.get_type().name()?
    )))
}

//! `shapemorph spec`: the default spec, or a spec file in full, as TOML or JSON.

use std::path::Path;

use shapemorph::Pipeline;

use crate::input::pipeline;
use crate::Failure;

/// Prints the default spec, or the spec file `spec` with every default filled in.
pub(super) fn run(_default: bool, spec: Option<&Path>, json: bool) -> Result<(), Failure> {
    let p = match spec {
        Some(path) => pipeline(Some(path))?,
        None => Pipeline::try_default().map_err(|e| {
            Failure::Other(format!(
                "internal error: the default spec does not build: {e}"
            ))
        })?,
    };
    let text = if json {
        p.to_json().map(|s| s + "\n")
    } else {
        p.to_toml()
    };
    print!("{}", text.map_err(|e| Failure::Other(e.to_string()))?);
    Ok(())
}

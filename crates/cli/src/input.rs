//! Input reading: the spec as a pipeline, the shapes of the inputs (both sides of a
//! two-shape command in parallel), their outlines and names, and how pipeline errors map to
//! exit codes.

use std::path::Path;

use shapemorph::{Error, Pipeline, Shape};
use shapemorph_svg::Input;

use crate::args::Common;
use crate::files::{ext, is_stdio, read_bytes, read_input_quietly};
use crate::Failure;

/// The pipeline of `--spec`, or the paper's default one.
pub(crate) fn pipeline(spec: Option<&Path>) -> Result<Pipeline, Failure> {
    let Some(path) = spec else {
        return Ok(shapemorph::default_pipeline());
    };
    let bytes = read_bytes(path)?;
    let text = std::str::from_utf8(&bytes).map_err(|_| {
        Failure::BadInput(format!(
            "{}: the spec is not UTF-8 text",
            crate::files::shown(path)
        ))
    })?;
    let json = match ext(path).as_deref() {
        Some("json") => true,
        Some(_) => false,
        // Standard input, or a file without an extension: JSON when it opens with `{`.
        None => text.trim_start().starts_with('{'),
    };
    let p = if json {
        Pipeline::from_json(text)
    } else {
        Pipeline::from_toml(text)
    };
    p.map_err(|e| Failure::BadInput(format!("{}: invalid spec: {e}", crate::files::shown(path))))
}

/// Sorts a pipeline error into bad input (exit 2) or another failure (exit 1).
pub(crate) fn failure(e: Error) -> Failure {
    match e {
        // Fixed pairs that do not fit the shapes come from `--pair` as often as from a spec.
        Error::Spec(s) if s.field == "contours.pairs" => Failure::BadInput(format!(
            "the fixed contour pairs (`--pair`, or `contours.pairs` of the spec) do not fit the shapes: {}",
            s.message
        )),
        Error::Contour(_) | Error::Shape(_) | Error::Spec(_) | Error::Incompatible(_) => {
            Failure::BadInput(e.to_string())
        }
        other => Failure::Other(other.to_string()),
    }
}

/// The input as a shape (every contour, or the largest one alone with `--largest`). Any size
/// is written: JSON exactly, SVG with the decimals the shape's size needs.
pub(crate) fn shape(
    path: &Path,
    (input, whole): (&Input, Option<Shape>),
    common: &Common,
) -> Result<Shape, Failure> {
    // `read_input` gives the whole shape only without `--largest`.
    if let Some(whole) = whole {
        return Ok(whole);
    }
    let bad = |e: shapemorph_svg::InputError| {
        Failure::BadInput(format!("{}: {e}", crate::files::shown(path)))
    };
    let s = if common.largest {
        Shape::from(input.contour().map_err(bad)?)
    } else {
        input.shape().map_err(bad)?
    };
    Ok(s)
}

/// The two inputs of a two-shape command, each read and then passed to `side` (with its
/// whole shape, see [`read_input`]), the two sides in parallel: reading and analysing a big
/// input takes most of a command's time, and the sides do not depend on each other. What
/// `side` returns does not depend on the thread it ran on, so neither does the output. The
/// notes are printed and the errors reported as reading one input after the other would: the
/// source's note, then its error if any, then the target's. Standard input can be read only
/// once, so with `-` on either side the two are read in order.
pub(crate) fn both_sides<T: Send>(
    src: &Path,
    tgt: &Path,
    common: &Common,
    side: impl Fn(&Path, Input, Option<Shape>) -> Result<T, Failure> + Sync,
) -> Result<(T, T), Failure> {
    let one = |path: &Path| -> Result<(Option<String>, Result<T, Failure>), Failure> {
        let (input, whole, note) = read_input_quietly(path, common.open, common.largest)?;
        Ok((note, side(path, input, whole)))
    };
    let report = |read: Result<(Option<String>, Result<T, Failure>), Failure>| {
        let (note, result) = read?;
        if let Some(note) = note {
            eprintln!("{note}");
        }
        result
    };
    if is_stdio(src) || is_stdio(tgt) {
        let a = report(one(src))?;
        let b = report(one(tgt))?;
        return Ok((a, b));
    }
    let (a, b) = rayon::join(|| one(src), || one(tgt));
    let a = report(a)?;
    let b = report(b)?;
    Ok((a, b))
}

/// The pipeline of `--spec` with `--pair` applied.
pub(crate) fn pipeline_for(common: &Common) -> Result<Pipeline, Failure> {
    let mut p = pipeline(common.spec.as_deref())?;
    if let Some(pairs) = &common.pair {
        p.contours.pairs = pairs.clone();
    }
    if let Some(pose) = common.pose {
        p.pose = pose;
    }
    Ok(p)
}

/// The drawn outline of an input: every subpath, or the largest with `--largest`.
pub(crate) fn outline(input: &Input, common: &Common) -> shapemorph::kurbo::BezPath {
    if common.largest {
        input.path().clone()
    } else {
        input.all_paths()
    }
}

/// A file name as titles and plot labels name it (`standard input` for `-`).
pub(crate) fn display_name(path: &Path) -> String {
    if crate::files::is_stdio(path) {
        return "standard input".into();
    }
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

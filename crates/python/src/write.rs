//! `Morph.write`: the outputs of `shapemorph morph`, made by shapemorph-svg from the same
//! frames with the same defaults ([`shapemorph_svg::render`]), so the same inputs give the
//! same bytes as the CLI. Every file goes to a temporary name in its directory first and is
//! renamed into place ([`shapemorph_svg::Rendered::write`]): a failure leaves nothing behind,
//! and an input is never overwritten.

use std::path::{Path, PathBuf};

use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use shapemorph::kurbo::Point;
use shapemorph_svg::{
    default_tolerance, fit_curves, render, Easing, Format, Frames, Rendered, WriteError,
    WriteOptions, MAX_OUTPUT_POINTS,
};

use crate::errors::InternalError;
use crate::morph::{check_tolerance, Morph};

/// How a morph is written: the options of `shapemorph morph`, checked.
#[derive(Debug)]
pub(crate) struct Drawing {
    format: Format,
    count: usize,
    ease: Easing,
    duration: f64,
    tolerance: Option<f64>,
    polyline: bool,
    precision: Option<u8>,
    title: Option<String>,
}

impl Drawing {
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        path: &Path,
        format: Option<&str>,
        count: usize,
        ease: &str,
        duration: f64,
        tolerance: Option<f64>,
        polyline: bool,
        precision: Option<u8>,
        title: Option<String>,
    ) -> PyResult<Drawing> {
        let format = match format {
            Some(name) => Format::from_name(name).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "format must be 'svg', 'frames', 'html', 'json' or 'lottie', got {name:?}"
                ))
            })?,
            None => Format::from_extension(path).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "{}: no format given and none follows from the extension (.svg, .html, .json); say format='svg', 'frames', 'html', 'json' or 'lottie'",
                    path.display()
                ))
            })?,
        };
        if !(2..=10000).contains(&count) {
            return Err(PyValueError::new_err(format!(
                "frames must be from 2 to 10000, got {count}"
            )));
        }
        let ease: Easing = ease
            .parse()
            .map_err(|e: shapemorph_svg::EasingError| PyValueError::new_err(e.to_string()))?;
        if !(duration.is_finite() && duration > 0.0 && duration <= 3600.0) {
            return Err(PyValueError::new_err(format!(
                "duration must be in (0, 3600] seconds, got {duration}"
            )));
        }
        let tolerance = tolerance.map(check_tolerance).transpose()?;
        if tolerance.is_some() && polyline {
            return Err(PyValueError::new_err(
                "tolerance and polyline=True do not go together: polylines are the exact frames",
            ));
        }
        if precision.is_some_and(|p| p > 12) {
            return Err(PyValueError::new_err(format!(
                "precision must be from 0 to 12 decimals, got {}",
                precision.unwrap_or(0)
            )));
        }
        Ok(Drawing {
            format,
            count,
            ease,
            duration,
            tolerance,
            polyline,
            precision,
            title,
        })
    }
}

/// A file name as titles name it.
fn display_name(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// A write error as Python sees it: `OSError` (with the errno and the path) when the file
/// system failed, `ValueError` when the path itself is at fault.
fn write_error(e: WriteError) -> PyErr {
    match e {
        WriteError::Io {
            ref path,
            ref source,
        } => PyOSError::new_err((
            source.raw_os_error().unwrap_or(0),
            e.to_string(),
            path.display().to_string(),
        )),
        WriteError::NotADirectory(_) => {
            PyValueError::new_err(format!("{e} (format 'frames' writes a directory)"))
        }
        e => PyValueError::new_err(e.to_string()),
    }
}

/// The frames and their text, as `shapemorph morph` makes them (frames computed in
/// parallel, in order; curves fitted to them within the tolerance unless polylines).
fn render_morph(m: &Morph, drawing: &Drawing, name: &str) -> Result<Rendered, String> {
    let morph = &m.inner;
    let closed: Vec<bool> = (0..morph.contour_count())
        .map(|k| morph.is_closed(k))
        .collect();
    let times = Frames::eased_times(drawing.count, drawing.ease);
    let computed: Vec<Vec<Vec<Point>>> = {
        use rayon::prelude::*;
        times.par_iter().map(|&t| morph.frame(t)).collect()
    };
    let mut frames = Frames::uniform(drawing.count, closed, morph.fill_rule(), |_| Vec::new());
    for ((f, t), contours) in frames.frames.iter_mut().zip(&times).zip(computed) {
        f.t = *t;
        f.contours = contours;
    }
    if !frames.is_finite() {
        return Err(
            "internal error (a bug in shapemorph): the interpolator produced a non-finite coordinate"
                .into(),
        );
    }
    let mut tolerance = None;
    if drawing.format != Format::Json && !drawing.polyline {
        let tol = drawing
            .tolerance
            .unwrap_or_else(|| default_tolerance(&frames));
        (frames, tolerance) = fit_curves(frames, tol);
    }
    let opts = WriteOptions::for_morph(drawing.precision, drawing.duration, tolerance);
    Ok(render(drawing.format, frames, m.fills, name, &opts))
}

/// `Morph.write`.
pub(crate) fn write_morph(
    py: Python<'_>,
    m: &Morph,
    path: &Path,
    drawing: &Drawing,
) -> PyResult<()> {
    let inputs: Vec<&Path> = m.files.iter().flatten().map(PathBuf::as_path).collect();
    if drawing.format != Format::Frames {
        shapemorph_svg::refuse_overwrite(path, &inputs).map_err(write_error)?;
    }
    let points = drawing.count.saturating_mul(m.inner.vertex_count());
    if points > MAX_OUTPUT_POINTS {
        return Err(PyValueError::new_err(format!(
            "{} frames of {} vertices are {points} points, more than the {MAX_OUTPUT_POINTS} written at most; lower frames or simplify the shapes",
            drawing.count,
            m.inner.vertex_count()
        )));
    }
    // The CLI's title: the inputs' file names where both came from files.
    let name = drawing.title.clone().unwrap_or_else(|| match &m.files {
        [Some(a), Some(b)] => format!("shapemorph: {} to {}", display_name(a), display_name(b)),
        _ => "shapemorph".to_owned(),
    });
    let out = py
        .detach(|| {
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                render_morph(m, drawing, &name)
            }))
        })
        .map_err(crate::errors::panic_error)?
        .map_err(InternalError::new_err)?;
    out.write(path, &inputs).map_err(write_error)
}

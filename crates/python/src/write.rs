//! `Morph.write`: the outputs of `shapemorph morph`, made by shapemorph-svg from the same
//! frames with the same defaults, so the same inputs give the same bytes as the CLI. Every
//! file goes to a temporary name in its directory first and is renamed into place: a failure
//! leaves nothing behind, and an input is never overwritten.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use shapemorph::kurbo::{BezPath, Point};
use shapemorph_svg::{
    animated_svg, frame_svgs, frames_json, html_preview, lottie, Easing, Frames, WriteOptions,
};

use crate::errors::InternalError;
use crate::morph::{check_tolerance, Morph};

/// The most points (frames times vertices) one output holds, as the CLI: about 320 MB.
const MAX_OUTPUT_POINTS: usize = 20_000_000;
/// Decimals of SVG and HTML coordinates unless `precision` says, as the CLI.
const DEFAULT_PRECISION: u8 = 3;
/// The tolerance of curve frames relative to the frames' bounding-box diagonal, as the CLI.
const RELATIVE_TOLERANCE: f64 = 1e-3;

/// What to write.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Svg,
    Frames,
    Html,
    Json,
    Lottie,
}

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
            Some("svg") => Format::Svg,
            Some("frames") => Format::Frames,
            Some("html") => Format::Html,
            Some("json") => Format::Json,
            Some("lottie") => Format::Lottie,
            Some(other) => {
                return Err(PyValueError::new_err(format!(
                    "format must be 'svg', 'frames', 'html', 'json' or 'lottie', got {other:?}"
                )))
            }
            None => match path
                .extension()
                .map(|e| e.to_string_lossy().to_ascii_lowercase())
                .as_deref()
            {
                Some("svg") => Format::Svg,
                Some("html" | "htm") => Format::Html,
                Some("json") => Format::Json,
                _ => {
                    return Err(PyValueError::new_err(format!(
                        "{}: no format given and none follows from the extension (.svg, .html, .json); say format='svg', 'frames', 'html', 'json' or 'lottie'",
                        path.display()
                    )))
                }
            },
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

fn os_error(what: &Path, e: &std::io::Error) -> PyErr {
    PyOSError::new_err((
        e.raw_os_error().unwrap_or(0),
        format!("cannot write {}: {e}", what.display()),
        what.display().to_string(),
    ))
}

/// Refuses an output that is one of the inputs (compared as canonical paths).
fn refuse_overwrite(out: &Path, inputs: &[&Path]) -> PyResult<()> {
    let Ok(o) = fs::canonicalize(out) else {
        return Ok(());
    };
    for i in inputs {
        if fs::canonicalize(i).is_ok_and(|c| c == o) {
            return Err(PyValueError::new_err(format!(
                "the output {} is the input {}; refusing to overwrite an input",
                out.display(),
                i.display()
            )));
        }
    }
    Ok(())
}

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// A temporary name for `name` in `dir`.
fn temp_name(dir: &Path, name: &str) -> PathBuf {
    let k = COUNTER.fetch_add(1, Ordering::Relaxed);
    dir.join(format!(".{name}.tmp-{}-{k}", std::process::id()))
}

fn parent_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

fn name_of(path: &Path) -> PyResult<String> {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| PyValueError::new_err(format!("{}: not a file name", path.display())))
}

/// Writes a new file (failing if it exists) with `bytes`.
fn write_new(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut f = fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)?;
    f.write_all(bytes)
}

/// Writes `bytes` to `path` through a temporary file and a rename.
fn write_atomic(path: &Path, bytes: &[u8]) -> PyResult<()> {
    if path.is_dir() {
        return Err(PyValueError::new_err(format!(
            "the output {} is a directory",
            path.display()
        )));
    }
    let tmp = temp_name(parent_of(path), &name_of(path)?);
    write_new(&tmp, bytes)
        .and_then(|()| fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = fs::remove_file(&tmp);
            os_error(path, &e)
        })
}

/// Writes the named files into the directory `dir` (created when missing): a new directory
/// is built under a temporary name and renamed into place; into an existing one every file
/// goes to a temporary name first and is renamed once all are written.
fn write_dir_atomic(dir: &Path, files: &[(String, String)], inputs: &[&Path]) -> PyResult<()> {
    if dir.exists() && !dir.is_dir() {
        return Err(PyValueError::new_err(format!(
            "the output {} exists and is not a directory (format 'frames' writes a directory)",
            dir.display()
        )));
    }
    if dir.is_dir() {
        for (name, _) in files {
            refuse_overwrite(&dir.join(name), inputs)?;
        }
        let mut temps: Vec<(PathBuf, PathBuf)> = Vec::with_capacity(files.len());
        let clean = |temps: &[(PathBuf, PathBuf)]| {
            for (t, _) in temps {
                let _ = fs::remove_file(t);
            }
        };
        for (name, text) in files {
            let tmp = temp_name(dir, name);
            if let Err(e) = write_new(&tmp, text.as_bytes()) {
                let _ = fs::remove_file(&tmp);
                clean(&temps);
                return Err(os_error(&dir.join(name), &e));
            }
            temps.push((tmp, dir.join(name)));
        }
        for (k, (tmp, dest)) in temps.iter().enumerate() {
            if let Err(e) = fs::rename(tmp, dest) {
                clean(&temps[k..]);
                return Err(os_error(dest, &e));
            }
        }
        return Ok(());
    }
    let tmp = temp_name(parent_of(dir), &name_of(dir)?);
    let res = (|| -> std::io::Result<()> {
        fs::create_dir(&tmp)?;
        for (name, text) in files {
            write_new(&tmp.join(name), text.as_bytes())?;
        }
        fs::rename(&tmp, dir)
    })();
    res.map_err(|e| {
        let _ = fs::remove_dir_all(&tmp);
        os_error(dir, &e)
    })
}

/// The output's text: one file, or the named files of format 'frames'.
enum Output {
    File(String),
    Dir(Vec<(String, String)>),
}

/// The frames and their text, as `shapemorph morph` makes them (frames computed in
/// parallel, in order; curves fitted to them within the tolerance unless polylines).
fn render(m: &Morph, drawing: &Drawing, name: &str) -> Result<Output, String> {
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
        let tol = drawing.tolerance.unwrap_or_else(|| {
            let b = frames.bounds().unwrap_or_default();
            RELATIVE_TOLERANCE * b.width().hypot(b.height())
        });
        let polygons: Vec<&[Vec<Point>]> = frames
            .frames
            .iter()
            .map(|f| f.contours.as_slice())
            .collect();
        let curves = shapemorph::curves::fit_compatible_contours(&polygons, &frames.closed, tol);
        if curves.iter().all(BezPath::is_finite) {
            frames = frames.with_curves(curves);
            tolerance = Some(tol);
        }
    }
    let opts = WriteOptions {
        precision: drawing.precision.unwrap_or(DEFAULT_PRECISION),
        duration: drawing.duration,
        curve_tolerance: if drawing.precision.is_none() {
            tolerance
        } else {
            None
        },
    };
    Ok(match drawing.format {
        Format::Svg => Output::File(animated_svg(&frames, &opts)),
        Format::Json => Output::File(frames_json(&frames, &opts)),
        Format::Lottie => Output::File(lottie(&frames.with_fills(m.fills), name, &opts)),
        Format::Html => Output::File(html_preview(&frames, name, &opts)),
        Format::Frames => {
            let svgs = frame_svgs(&frames, &opts);
            let width = (svgs.len() - 1).to_string().len().max(3);
            Output::Dir(
                svgs.into_iter()
                    .enumerate()
                    .map(|(k, s)| (format!("frame-{k:0width$}.svg"), s))
                    .collect(),
            )
        }
    })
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
        refuse_overwrite(path, &inputs)?;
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
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| render(m, drawing, &name)))
        })
        .map_err(crate::errors::panic_error)?
        .map_err(InternalError::new_err)?;
    match out {
        Output::File(text) => write_atomic(path, text.as_bytes()),
        Output::Dir(files) => write_dir_atomic(path, &files, &inputs),
    }
}

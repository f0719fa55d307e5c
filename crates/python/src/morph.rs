//! `shapemorph.Morph`: frames as numpy arrays, curve frames as SVG path data, and the CLI's
//! outputs.

use std::cell::RefCell;
use std::path::PathBuf;
use std::sync::Arc;

use numpy::{PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use shapemorph::kurbo::{Point, Shape as _};
use shapemorph::ShapeMorph;
use shapemorph_svg::Color;

use crate::write::{write_morph, Drawing};

/// The most points `Morph.frames` returns in one call (1.6 GB of float64).
const MAX_FRAMES_POINTS: usize = 100_000_000;

/// A prepared morph between two shapes: `frame(t)` is cheap.
///
/// Frame contour `k` is `contour_pairs[k]`: source contours first, in the source's order
/// (each paired or vanishing), then the target contours that appear. Every frame has the same
/// contours with the same vertex counts; a vanished contour is one whose vertices all
/// coincide. Usable from many threads at once (frames are computed without the GIL).
#[pyclass(frozen, module = "shapemorph")]
#[derive(Debug)]
pub struct Morph {
    pub(crate) inner: Arc<ShapeMorph>,
    pub(crate) fills: [Option<Color>; 2],
    pub(crate) files: [Option<PathBuf>; 2],
}

impl Morph {
    pub(crate) fn new(
        morph: ShapeMorph,
        fills: [Option<Color>; 2],
        files: [Option<PathBuf>; 2],
    ) -> Morph {
        Morph {
            inner: Arc::new(morph),
            fills,
            files,
        }
    }
}

thread_local! {
    /// Each thread's frame buffer: a frame is computed into it without allocating once it
    /// holds room for the morph's vertices, then copied into the arrays.
    static SCRATCH: RefCell<Vec<Vec<Point>>> = const { RefCell::new(Vec::new()) };
}

/// Writes the frame at `t` into `out`, one slice of `2 * N` coordinates per contour.
fn write_frame(m: &ShapeMorph, t: f64, out: &mut [&mut [f64]]) {
    SCRATCH.with(|buf| {
        let mut buf = buf.borrow_mut();
        m.frame_into(t, &mut buf);
        for (dst, contour) in out.iter_mut().zip(buf.iter()) {
            for (d, p) in dst.chunks_exact_mut(2).zip(contour) {
                d[0] = p.x;
                d[1] = p.y;
            }
        }
    });
}

/// `t` if it is a finite number in `[0, 1]`.
pub(crate) fn check_t(t: f64) -> PyResult<f64> {
    if t.is_finite() && (0.0..=1.0).contains(&t) {
        Ok(t)
    } else {
        Err(PyValueError::new_err(format!(
            "t must be a finite number in [0, 1], got {t}"
        )))
    }
}

/// The times of `frames(ts)`: a sequence of numbers or a 1-D array.
fn times(ts: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let v: Vec<f64> = match ts.extract::<PyReadonlyArray1<'_, f64>>() {
        Ok(a) => a.as_array().to_vec(),
        Err(_) => ts.extract().map_err(|_| {
            PyValueError::new_err("ts must be a sequence of numbers or a 1-D array of them")
        })?,
    };
    for t in &v {
        check_t(*t)?;
    }
    Ok(v)
}

/// Decimals of SVG path data that keep the rounding within a tenth of `tolerance`.
fn decimals_for(tolerance: f64) -> u8 {
    let d = (5.0 / tolerance).log10().ceil();
    if d.is_finite() {
        d.clamp(0.0, 17.0) as u8
    } else {
        17
    }
}

/// A tolerance given by the caller: a finite distance above 0.
pub(crate) fn check_tolerance(tolerance: f64) -> PyResult<f64> {
    if tolerance.is_finite() && tolerance > 0.0 {
        Ok(tolerance)
    } else {
        Err(PyValueError::new_err(format!(
            "tolerance must be a finite distance above 0, got {tolerance}"
        )))
    }
}

#[pymethods]
impl Morph {
    /// The frame at `t` in [0, 1] (0 the source, 1 the target): one (N, 2) float64 array
    /// per contour.
    fn frame<'py>(&self, py: Python<'py>, t: f64) -> PyResult<Vec<Bound<'py, PyArray2<f64>>>> {
        let t = check_t(t)?;
        let arrays: Vec<_> = self
            .inner
            .vertex_counts()
            .into_iter()
            .map(|n| PyArray2::<f64>::zeros(py, [n, 2], false))
            .collect();
        {
            let mut views: Vec<_> = arrays.iter().map(PyArrayMethods::readwrite).collect();
            let mut out = views
                .iter_mut()
                .map(|v| v.as_slice_mut())
                .collect::<Result<Vec<_>, _>>()?;
            let m = &self.inner;
            crate::detached(py, || {
                write_frame(m, t, &mut out);
                Ok(())
            })?;
        }
        Ok(arrays)
    }

    /// The frames at every `t` of `ts` (a sequence or 1-D array), computed in parallel in one
    /// call: one (len(ts), N, 2) float64 array per contour, so that `frames(ts)[k][i]` is
    /// `frame(ts[i])[k]`.
    fn frames<'py>(
        &self,
        py: Python<'py>,
        ts: &Bound<'py, PyAny>,
    ) -> PyResult<Vec<Bound<'py, PyArray3<f64>>>> {
        let ts = times(ts)?;
        let counts = self.inner.vertex_counts();
        let points = ts.len().saturating_mul(self.inner.vertex_count());
        if points > MAX_FRAMES_POINTS {
            return Err(PyValueError::new_err(format!(
                "{} frames of {} vertices are {points} points, more than the {MAX_FRAMES_POINTS} one call returns; ask for fewer at a time",
                ts.len(),
                self.inner.vertex_count()
            )));
        }
        let arrays: Vec<_> = counts
            .iter()
            .map(|&n| PyArray3::<f64>::zeros(py, [ts.len(), n, 2], false))
            .collect();
        {
            let mut views: Vec<_> = arrays.iter().map(PyArrayMethods::readwrite).collect();
            let whole = views
                .iter_mut()
                .map(|v| v.as_slice_mut())
                .collect::<Result<Vec<_>, _>>()?;
            // Frame i's slice of every contour's array.
            let mut per_frame: Vec<Vec<&mut [f64]>> = (0..ts.len()).map(|_| Vec::new()).collect();
            for (slice, &n) in whole.into_iter().zip(&counts) {
                for (f, chunk) in per_frame.iter_mut().zip(slice.chunks_mut((2 * n).max(1))) {
                    f.push(chunk);
                }
            }
            let m = &self.inner;
            crate::detached(py, || {
                use rayon::prelude::*;
                per_frame
                    .par_iter_mut()
                    .zip(&ts)
                    .for_each(|(out, &t)| write_frame(m, t, out));
                Ok(())
            })?;
        }
        Ok(arrays)
    }

    /// The frame at `t` as SVG path data of cubic Béziers within `tolerance` (input units;
    /// default 1e-3 of the frame's bounding-box diagonal) of the exact frame, corners kept,
    /// every contour a subpath; coordinates with `precision` decimals (default: as many as
    /// keep the rounding within a tenth of the tolerance).
    #[pyo3(signature = (t, tolerance = None, precision = None))]
    fn frame_path(
        &self,
        py: Python<'_>,
        t: f64,
        tolerance: Option<f64>,
        precision: Option<u8>,
    ) -> PyResult<String> {
        let t = check_t(t)?;
        let tolerance = tolerance.map(check_tolerance).transpose()?;
        let m = &self.inner;
        crate::detached(py, || {
            let tol = tolerance.unwrap_or_else(|| {
                let b = m.frame_path(t).bounding_box();
                1e-3 * b.width().hypot(b.height())
            });
            // A frame of one point (every contour vanished) has no size: any tolerance fits.
            let tol = if tol > 0.0 && tol.is_finite() {
                tol
            } else {
                1e-9
            };
            let path = m.frame_bezpath(t, tol);
            Ok(shapemorph_svg::bezpath_d(
                &path,
                precision.unwrap_or_else(|| decimals_for(tol)),
            ))
        })
    }

    /// Writes the morph as the CLI's `shapemorph morph` does: `format` 'svg' (an animated
    /// SVG), 'html' (a preview page), 'json' (every frame's exact polygons), 'lottie' or
    /// 'frames' (`path` a directory receiving frame-000.svg, ...); by default from the
    /// extension (.svg, .html, .json). `frames` frames (2 to 10000, both ends included),
    /// evenly spaced in time with t eased by `ease` (a CSS timing function); `duration`
    /// seconds a pass; curve frames within `tolerance` unless `polyline`; `precision`
    /// decimals in SVG and HTML. The file is written whole or not at all, and never over an
    /// input.
    #[pyo3(signature = (path, format = None, *, frames = 30, ease = "linear", duration = 2.0, tolerance = None, polyline = false, precision = None, title = None))]
    #[allow(clippy::too_many_arguments)]
    fn write(
        &self,
        py: Python<'_>,
        path: PathBuf,
        format: Option<&str>,
        frames: usize,
        ease: &str,
        duration: f64,
        tolerance: Option<f64>,
        polyline: bool,
        precision: Option<u8>,
        title: Option<String>,
    ) -> PyResult<()> {
        let drawing = Drawing::new(
            &path, format, frames, ease, duration, tolerance, polyline, precision, title,
        )?;
        write_morph(py, self, &path, &drawing)
    }

    /// The number of contours of every frame.
    #[getter]
    fn contour_count(&self) -> usize {
        self.inner.contour_count()
    }

    /// The vertex count of each contour (the same in every frame).
    #[getter]
    fn vertex_counts(&self) -> Vec<usize> {
        self.inner.vertex_counts()
    }

    /// Whether each contour is closed.
    #[getter]
    fn closed(&self) -> Vec<bool> {
        (0..self.inner.contour_count())
            .map(|k| self.inner.is_closed(k))
            .collect()
    }

    /// Which contour became which: (source, target, cost) for each frame contour, None for
    /// a contour that vanishes or appears.
    #[getter]
    fn contour_pairs(&self) -> Vec<(Option<usize>, Option<usize>, f64)> {
        crate::pipeline::pair_tuples(self.inner.pairs())
    }

    /// The fill rule of the frames: 'nonzero' or 'evenodd'.
    #[getter]
    fn fill_rule(&self) -> String {
        self.inner.fill_rule().to_string()
    }

    fn __repr__(&self) -> String {
        format!(
            "Morph({} contour{}, {} vertices)",
            self.inner.contour_count(),
            if self.inner.contour_count() == 1 {
                ""
            } else {
                "s"
            },
            self.inner.vertex_count()
        )
    }
}

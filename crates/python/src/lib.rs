//! Python bindings of shapemorph: the extension module `shapemorph._shapemorph`, which the
//! Python package `shapemorph` (python/shapemorph) re-exports.
//!
//! The bindings are thin: shapes are converted to [`shapemorph::Shape`], the work is done by
//! [`shapemorph::Pipeline`] and [`shapemorph::ShapeMorph`] with the GIL released, the outputs
//! are written by `shapemorph-svg` as the CLI writes them, and every library error becomes an
//! exception of the `shapemorph.Error` family carrying the library's message. A panic in the
//! library is caught and raised as `shapemorph.InternalError`, never as pyo3's
//! `PanicException`.

use std::panic::{catch_unwind, AssertUnwindSafe};

use pyo3::prelude::*;

mod errors;
mod morph;
mod pipeline;
mod shape;
mod spec;
mod write;

pub use errors::{
    Error, IncompatibleError, InputError, InternalError, ShapeError, SpecError, StageError,
};

/// Runs `f` without the GIL (other Python threads run meanwhile), a panic caught and raised
/// as `InternalError`.
pub(crate) fn detached<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> Result<T, shapemorph::Error> + Send,
) -> PyResult<T> {
    py.detach(|| catch_unwind(AssertUnwindSafe(f)))
        .map_err(errors::panic_error)?
        .map_err(errors::to_py)
}

/// Every stage type a spec can name: a list of dicts `{"kind", "section", "tag", "summary"}`,
/// sorted by kind and tag (what `shapemorph stages` lists).
#[pyfunction]
fn stages(py: Python<'_>) -> PyResult<Vec<Bound<'_, pyo3::types::PyDict>>> {
    // Name both bundled pipelines so that every bundled stage crate is linked in.
    let _ = std::hint::black_box(shapemorph::flubber_pipeline as fn() -> shapemorph::Pipeline);
    let _ = std::hint::black_box(shapemorph::default_pipeline as fn() -> shapemorph::Pipeline);
    shapemorph::stage::stages()
        .into_iter()
        .map(|s| {
            let d = pyo3::types::PyDict::new(py);
            d.set_item("kind", s.kind.to_string())?;
            d.set_item("section", s.kind.section())?;
            d.set_item("tag", s.tag)?;
            d.set_item("summary", s.summary)?;
            Ok(d)
        })
        .collect()
}

/// The extension module.
#[pymodule]
fn _shapemorph(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("Error", py.get_type::<Error>())?;
    // The attributes' values where an error names nothing.
    py.get_type::<SpecError>().setattr("field", "")?;
    py.get_type::<ShapeError>().setattr("contour", py.None())?;
    py.get_type::<StageError>().setattr("stage", "")?;
    m.add("SpecError", py.get_type::<SpecError>())?;
    m.add("ShapeError", py.get_type::<ShapeError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("IncompatibleError", py.get_type::<IncompatibleError>())?;
    m.add("StageError", py.get_type::<StageError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    m.add_class::<shape::Shape>()?;
    m.add_class::<pipeline::Pipeline>()?;
    m.add_class::<pipeline::Analysis>()?;
    m.add_class::<pipeline::Features>()?;
    m.add_class::<pipeline::Matching>()?;
    m.add_class::<pipeline::FeaturePairs>()?;
    m.add_class::<morph::Morph>()?;
    m.add_function(wrap_pyfunction!(stages, m)?)?;
    m.add_function(wrap_pyfunction!(shape::read_svg, m)?)?;
    m.add_function(wrap_pyfunction!(pipeline::analyze, m)?)?;
    m.add_function(wrap_pyfunction!(pipeline::match_shapes, m)?)?;
    m.add_function(wrap_pyfunction!(pipeline::morph, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

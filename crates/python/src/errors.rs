//! The exceptions: `shapemorph.Error` and one subclass for each kind of library error, each
//! with the library's message (its `Display`).

use pyo3::exceptions::PyException;
use pyo3::prelude::*;

pyo3::create_exception!(
    shapemorph,
    Error,
    PyException,
    "The base of every shapemorph error: its message is the library's."
);
pyo3::create_exception!(
    shapemorph,
    SpecError,
    Error,
    "A pipeline spec could not be read or holds a value no stage accepts; `field` is the dotted path of the field at fault (`detector.d_max`), or '' for the whole spec."
);
pyo3::create_exception!(
    shapemorph,
    ShapeError,
    Error,
    "A shape or one of its contours is not usable (empty, non-finite, degenerate, too large); `contour` is the index of the contour at fault, or None."
);
pyo3::create_exception!(
    shapemorph,
    InputError,
    Error,
    "An SVG document, path data or JSON point list could not be read."
);
pyo3::create_exception!(
    shapemorph,
    IncompatibleError,
    Error,
    "Two valid shapes cannot be matched or morphed (closed against open)."
);
pyo3::create_exception!(
    shapemorph,
    StageError,
    Error,
    "A stage failed on a valid input; `stage` is its type tag."
);
pyo3::create_exception!(
    shapemorph,
    InternalError,
    Error,
    "A bug in shapemorph: an internal invariant did not hold (or the library panicked)."
);

/// An exception of type `T` with `message` and the attribute `name` set to `value`.
fn with_attr<'py, T: pyo3::PyTypeInfo>(
    py: Python<'py>,
    message: String,
    name: &str,
    value: impl IntoPyObject<'py>,
) -> PyErr {
    let err = PyErr::new::<T, _>(message);
    if let Err(e) = err.value(py).setattr(name, value) {
        return e;
    }
    err
}

/// The index of the contour a shape error names, if any.
fn contour_of(e: &shapemorph::ShapeError) -> Option<usize> {
    match e {
        shapemorph::ShapeError::Contour { index, .. } => Some(*index),
        _ => None,
    }
}

/// A library error as the exception of its kind.
pub(crate) fn to_py(e: shapemorph::Error) -> PyErr {
    Python::attach(|py| {
        let message = e.to_string();
        match e {
            shapemorph::Error::Spec(s) => with_attr::<SpecError>(py, message, "field", s.field),
            shapemorph::Error::Shape(s) => {
                with_attr::<ShapeError>(py, message, "contour", contour_of(&s))
            }
            shapemorph::Error::Contour(_) => {
                with_attr::<ShapeError>(py, message, "contour", None::<usize>)
            }
            shapemorph::Error::Incompatible(_) => PyErr::new::<IncompatibleError, _>(message),
            shapemorph::Error::Stage { stage, .. } => {
                with_attr::<StageError>(py, message, "stage", stage)
            }
            _ => PyErr::new::<InternalError, _>(message),
        }
    })
}

/// A spec error as `SpecError` (with the library's `invalid spec: ` in front, as
/// [`shapemorph::Error::Spec`] writes it).
pub(crate) fn spec_error(e: shapemorph::SpecError) -> PyErr {
    to_py(shapemorph::Error::Spec(e))
}

/// A spec error read from file `what`, as the CLI reports it: `what: invalid spec: ...`.
pub(crate) fn spec_error_in(e: shapemorph::SpecError, what: &str) -> PyErr {
    Python::attach(|py| {
        let message = format!("{what}: {}", shapemorph::Error::Spec(e.clone()));
        with_attr::<SpecError>(py, message, "field", e.field)
    })
}

/// A shape error as `ShapeError`.
pub(crate) fn shape_error(e: shapemorph::ShapeError) -> PyErr {
    to_py(shapemorph::Error::Shape(e))
}

/// A reading error: `ShapeError` when what was read is not a usable shape, `InputError`
/// otherwise; `what` (a file name) goes in front of the message when given.
pub(crate) fn input_error(e: shapemorph_svg::InputError, what: Option<&str>) -> PyErr {
    let message = match what {
        Some(w) => format!("{w}: {e}"),
        None => e.to_string(),
    };
    Python::attach(|py| match &e {
        shapemorph_svg::InputError::Shape(s) => {
            with_attr::<ShapeError>(py, message, "contour", contour_of(s))
        }
        shapemorph_svg::InputError::Contour(_) => {
            with_attr::<ShapeError>(py, message, "contour", None::<usize>)
        }
        _ => PyErr::new::<InputError, _>(message),
    })
}

/// A panic caught at the boundary, as `InternalError` with the panic's message.
pub(crate) fn panic_error(payload: Box<dyn std::any::Any + Send>) -> PyErr {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic".to_owned());
    PyErr::new::<InternalError, _>(format!("internal error (a bug in shapemorph): {what}"))
}

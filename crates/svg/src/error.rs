//! The crate's error type: what was wrong with an input, and where.

use std::fmt;

use shapemorph::{ContourError, ShapeError};

/// Why an input shape could not be read.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum InputError {
    /// The bytes are not UTF-8 text.
    NotUtf8 {
        /// Byte offset of the first invalid byte.
        offset: usize,
    },
    /// The text is not an SVG document usvg can read.
    NotSvg(String),
    /// The SVG holds no path or basic shape (only text, images, or nothing).
    NoShape,
    /// The text is neither an SVG document nor a JSON point list.
    UnknownFormat,
    /// The point list is not well-formed JSON of the expected shape.
    PointList {
        /// Index of the contour at fault, in a list of several contours.
        contour: Option<usize>,
        /// Index of the point at fault, when one is.
        point: Option<usize>,
        /// Line and column (from 1) where the problem was found.
        line: usize,
        /// Column, from 1.
        column: usize,
        /// What was wrong.
        message: String,
    },
    /// A point list coordinate is `NaN`, an infinity, or too large for a double.
    NonFinite {
        /// Index of the contour, in a list of several contours.
        contour: Option<usize>,
        /// Index of the point.
        point: usize,
        /// `"x"` or `"y"`.
        coordinate: &'static str,
        /// The token as written.
        token: String,
    },
    /// The chosen outline is not a usable contour.
    Contour(ContourError),
    /// A subpath of the shape is not a usable contour.
    Shape(ShapeError),
    /// A subpath of an SVG element is not a usable contour (and no other subpath of the
    /// file is, or it is not merely degenerate).
    Element {
        /// The element, named: `<path id="leaf">`, or `<rect> (element 4)` by its index in
        /// document order, from 0.
        element: String,
        /// The subpath's index among the file's subpaths, from 0.
        subpath: usize,
        /// Why.
        error: ContourError,
    },
    /// Nothing is drawn because path data stops at an error (SVG draws path data up to its
    /// first error): `NaN` or another token that is not a number, a missing coordinate.
    PathData {
        /// The first element whose path data has an error, named as in
        /// [`InputError::Element`].
        element: String,
        /// The error, with its position in the path data.
        message: String,
    },
    /// Path data holds an arc whose radius is over [`crate::MAX_ARC_RADIUS`].
    ArcTooLarge {
        /// The element's tag name.
        element: String,
        /// The element's index among the document's elements, in document order from 0.
        index: usize,
        /// The larger of the arc's two radii.
        radius: f64,
    },
    /// An element's `stroke-width` is negative or not a finite number.
    StrokeWidth {
        /// The element, as `<path id="x"> (element 3)`: its tag, its id if it has one, and
        /// its index among the document's elements in document order from 0.
        element: String,
        /// The width as written.
        value: String,
    },
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InputError::NotUtf8 { offset } => {
                write!(f, "not UTF-8 text (invalid byte at offset {offset})")
            }
            InputError::NotSvg(m) => write!(f, "not a valid SVG file: {m}"),
            InputError::NoShape => write!(
                f,
                "the SVG has no shape to morph (no path, rect, circle, ellipse, polygon or polyline; text and images are ignored)"
            ),
            InputError::UnknownFormat => write!(
                f,
                "neither an SVG file nor a JSON point list [[x, y], ...]"
            ),
            InputError::PointList {
                contour,
                point,
                line,
                column,
                message,
            } => {
                let c = contour.map_or(String::new(), |c| format!(", contour {c}"));
                match point {
                    Some(p) => write!(
                        f,
                        "point list{c}, point {p} (line {line}, column {column}): {message}"
                    ),
                    None => write!(f, "point list{c} (line {line}, column {column}): {message}"),
                }
            }
            InputError::NonFinite {
                contour,
                point,
                coordinate,
                token,
            } => {
                let c = contour.map_or(String::new(), |c| format!(", contour {c}"));
                write!(
                    f,
                    "point list{c}, point {point}: the {coordinate} coordinate is `{token}`, not a finite number"
                )
            }
            InputError::Contour(e) => write!(f, "not a usable contour: {e}"),
            InputError::Shape(e) => write!(f, "not a usable shape: {e}"),
            InputError::Element {
                element,
                subpath,
                error,
            } => write!(
                f,
                "{element} (subpath {subpath}) is not a usable contour: {error}"
            ),
            InputError::PathData { element, message } => write!(
                f,
                "the SVG has no shape to morph: the path data of {element} is drawn only up to its first error ({message})"
            ),
            InputError::ArcTooLarge {
                element,
                index,
                radius,
            } => write!(
                f,
                "<{element}> (element {index}) has an arc of radius {radius:e}, more than the {:e} accepted (it would become billions of curve pieces)",
                crate::MAX_ARC_RADIUS
            ),
            InputError::StrokeWidth { element, value } => write!(
                f,
                "{element} has stroke-width \"{value}\": a stroke width must be a finite number, 0 or more"
            ),
        }
    }
}

/// The message of a wrapping variant ([`InputError::Contour`], [`InputError::Shape`]) holds
/// the wrapped error's, so `source()` is `None`: a report that walks the chain prints each
/// message once.
impl std::error::Error for InputError {}

impl From<ContourError> for InputError {
    fn from(e: ContourError) -> Self {
        InputError::Contour(e)
    }
}

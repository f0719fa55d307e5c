//! The core's error type: what was wrong, and where.

use std::fmt;

/// Everything that can go wrong in the core and in the stages it drives.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// The input contour is not usable.
    Contour(ContourError),
    /// The input shape is not usable (one of its contours, or no contour at all).
    Shape(ShapeError),
    /// A pipeline spec could not be read or holds a value no stage accepts.
    Spec(SpecError),
    /// The source and target cannot be matched (closed against open).
    Incompatible(Incompatibility),
    /// A stage failed on a valid input; `stage` is its type tag.
    Stage {
        /// The type tag of the stage that failed.
        stage: String,
        /// What went wrong.
        message: String,
    },
    /// A bug: an internal invariant did not hold.
    Internal(String),
}

/// Why two valid inputs cannot be morphed into each other.
///
/// ```
/// use shapemorph_core::{Error, Incompatibility};
/// let e = Error::Incompatible(Incompatibility::Kinds { source_closed: true, target_closed: false });
/// assert_eq!(
///     e.to_string(),
///     "incompatible shapes: the source is closed and the target is open; both must be closed or both open"
/// );
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Incompatibility {
    /// One input is closed and the other open: two contours, or every contour of one shape
    /// against every contour of the other.
    Kinds {
        /// Whether the source is closed.
        source_closed: bool,
        /// Whether the target is closed.
        target_closed: bool,
    },
    /// A fixed pair (`contours.pairs`, `--pair`) joins a closed contour to an open one.
    FixedPair {
        /// The source contour of the pair.
        source: usize,
        /// The target contour of the pair.
        target: usize,
        /// Whether the source contour is closed.
        source_closed: bool,
    },
}

impl fmt::Display for Incompatibility {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let word = |closed: bool| if closed { "closed" } else { "open" };
        match *self {
            Incompatibility::Kinds {
                source_closed,
                target_closed,
            } => write!(
                f,
                "the source is {} and the target is {}; both must be closed or both open",
                word(source_closed),
                word(target_closed)
            ),
            Incompatibility::FixedPair {
                source,
                target,
                source_closed,
            } => write!(
                f,
                "the fixed pair {source}={target} joins {} source contour to {} target contour; both must be closed or both open",
                if source_closed { "a closed" } else { "an open" },
                if source_closed { "an open" } else { "a closed" },
            ),
        }
    }
}

impl std::error::Error for Incompatibility {}

/// Why a contour was rejected (validation: non-finite, empty, degenerate, too large).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ContourError {
    /// The path or point list holds nothing.
    Empty,
    /// A coordinate of a point list is NaN or infinite.
    NonFinite {
        /// Which point, from 0.
        index: usize,
        /// `"x"` or `"y"`.
        coordinate: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A coordinate of a path element is NaN or infinite.
    NonFiniteElement {
        /// Which path element, from 0 (`MoveTo` included).
        element: usize,
        /// `"x"` or `"y"`.
        coordinate: &'static str,
        /// The offending value.
        value: f64,
    },
    /// Too few distinct points for the contour kind.
    TooFewPoints {
        /// Distinct points found.
        found: usize,
        /// Needed: 3 for a closed contour, 2 for an open one.
        needed: usize,
        /// Whether the contour is closed.
        closed: bool,
    },
    /// All segments have zero length.
    ZeroLength,
    /// The path has more than one subpath; a contour is one.
    MultipleSubpaths {
        /// How many subpaths the path has.
        count: usize,
    },
    /// A path element that needs a current point came first.
    NoMoveTo {
        /// Index of the path element.
        element: usize,
    },
    /// The contour's extent overflows f64 arithmetic (perimeter or area not finite).
    Overflow,
    /// The perimeter is below `f64::MIN_POSITIVE` (about 2.2e-308, a subnormal number):
    /// too small for double precision to describe the shape.
    Underflow {
        /// The perimeter, in input units.
        perimeter: f64,
    },
    /// More segments than [`crate::MAX_SEGMENTS`] (the work of feature detection grows with
    /// the square of the vertex count).
    TooManySegments {
        /// Segments of the input (zero-length ones not counted).
        found: usize,
        /// The limit.
        max: usize,
    },
}

/// Why a shape was rejected: it has no contour, or one of its contours is not valid.
///
/// ```
/// use shapemorph_core::{Shape, ShapeError, ContourError, kurbo::BezPath};
/// let mut p = BezPath::new();
/// p.move_to((0.0, 0.0));
/// p.line_to((1.0, 0.0));
/// p.line_to((0.0, 1.0));
/// p.close_path();
/// p.move_to((5.0, 5.0));
/// p.line_to((5.0, 5.0)); // a point: no contour
/// let e = Shape::from_bezpath(&p).unwrap_err();
/// assert!(matches!(e, ShapeError::Contour { index: 1, error: ContourError::TooFewPoints { .. } }), "{e}");
/// assert_eq!(e.to_string(), "contour 1: an open contour needs at least 2 distinct points, found 1");
/// assert!(std::error::Error::source(&e).is_none()); // the message holds the contour's
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ShapeError {
    /// The path or list holds no contour that draws anything.
    Empty,
    /// Contour `index` (among the shape's contours, or the path's subpaths that draw, from 0)
    /// is not valid.
    Contour {
        /// Which contour.
        index: usize,
        /// Why.
        error: ContourError,
    },
    /// The path as a whole is malformed before it is split into contours (`error` names the
    /// path element).
    Path {
        /// Why.
        error: ContourError,
    },
}

/// A spec error: which field, and what was wrong with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SpecError {
    /// Dotted path of the field (`detector.d_max`), or empty when the whole spec is at fault.
    pub field: String,
    /// What was wrong, with the allowed values where that helps.
    pub message: String,
}

impl SpecError {
    /// A new error about `field`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        SpecError {
            field: field.into(),
            message: message.into(),
        }
    }

    /// The same error with `section.` put in front of its field.
    #[must_use]
    pub fn in_section(mut self, section: &str) -> Self {
        self.field = if self.field.is_empty() {
            section.to_owned()
        } else {
            format!("{section}.{}", self.field)
        };
        self
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Contour(e) => write!(f, "invalid contour: {e}"),
            Error::Shape(e) => write!(f, "invalid shape: {e}"),
            Error::Spec(e) => write!(f, "invalid spec: {e}"),
            Error::Incompatible(m) => write!(f, "incompatible shapes: {m}"),
            Error::Stage { stage, message } => write!(f, "stage `{stage}` failed: {message}"),
            Error::Internal(m) => write!(f, "internal error (a bug in shapemorph): {m}"),
        }
    }
}

impl fmt::Display for ContourError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ContourError::Empty => write!(f, "the shape is empty"),
            ContourError::NonFinite {
                index,
                coordinate,
                value,
            } => write!(
                f,
                "point {index} has a non-finite {coordinate} coordinate ({value})"
            ),
            ContourError::NonFiniteElement {
                element,
                coordinate,
                value,
            } => write!(
                f,
                "path element {element} has a non-finite {coordinate} coordinate ({value})"
            ),
            ContourError::TooFewPoints {
                found,
                needed,
                closed,
            } => write!(
                f,
                "{} contour needs at least {needed} distinct points, found {found}",
                if *closed { "a closed" } else { "an open" }
            ),
            ContourError::ZeroLength => write!(f, "the contour has zero length"),
            ContourError::MultipleSubpaths { count } => write!(
                f,
                "the path has {count} subpaths; a contour is exactly one (pick one first)"
            ),
            ContourError::NoMoveTo { element } => {
                write!(f, "path element {element} draws before any move-to")
            }
            ContourError::Overflow => write!(
                f,
                "the contour's size overflows double precision (perimeter or area is not finite)"
            ),
            ContourError::Underflow { perimeter } => write!(
                f,
                "the contour is too small for double precision (perimeter {perimeter:e}, below {:e}); scale it up",
                f64::MIN_POSITIVE
            ),
            ContourError::TooManySegments { found, max } => write!(
                f,
                "the contour has {found} segments, more than the {max} accepted; simplify it first"
            ),
        }
    }
}

impl fmt::Display for ShapeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShapeError::Empty => write!(f, "the shape has no contour that draws anything"),
            ShapeError::Contour { index, error } => write!(f, "contour {index}: {error}"),
            ShapeError::Path { error } => write!(f, "{error}"),
        }
    }
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.field.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "`{}`: {}", self.field, self.message)
        }
    }
}

/// The message of every error already holds the message of the error it wraps (an
/// [`Error::Spec`] prints its [`SpecError`], a [`ShapeError::Contour`] its [`ContourError`]),
/// so `source()` is `None`: a report that walks the chain (anyhow's `{:#}`, `{:?}`) prints
/// each message once. Match on the variant for the wrapped error itself.
///
/// ```
/// use shapemorph_core::{ContourError, Error};
/// let e = Error::from(ContourError::Empty);
/// assert_eq!(e.to_string(), "invalid contour: the shape is empty");
/// assert!(std::error::Error::source(&e).is_none());
/// assert!(matches!(e, Error::Contour(ContourError::Empty)));
/// ```
impl std::error::Error for Error {}
/// As [`Error`]: the message holds the contour's, so `source()` is `None`.
impl std::error::Error for ShapeError {}
impl std::error::Error for ContourError {}
impl std::error::Error for SpecError {}

impl From<ContourError> for Error {
    fn from(e: ContourError) -> Self {
        Error::Contour(e)
    }
}

impl From<ShapeError> for Error {
    fn from(e: ShapeError) -> Self {
        Error::Shape(e)
    }
}

impl From<Incompatibility> for Error {
    fn from(e: Incompatibility) -> Self {
        Error::Incompatible(e)
    }
}

impl From<SpecError> for Error {
    fn from(e: SpecError) -> Self {
        Error::Spec(e)
    }
}

/// Checks that `value` is finite and in `[lo, hi]`; the error names `field`.
pub fn check_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), SpecError> {
    if !value.is_finite() || value < lo || value > hi {
        return Err(SpecError::new(
            field,
            format!("must be a finite number in [{lo}, {hi}], got {value}"),
        ));
    }
    Ok(())
}

/// Checks that `value` is finite and in `(lo, hi]`; the error names `field`.
pub fn check_range_open_low(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), SpecError> {
    if !value.is_finite() || value <= lo || value > hi {
        return Err(SpecError::new(
            field,
            format!("must be a finite number in ({lo}, {hi}], got {value}"),
        ));
    }
    Ok(())
}

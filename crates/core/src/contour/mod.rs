//! The validated contour: one closed or open planar curve, checked and oriented.

use kurbo::{BezPath, PathSeg, Point};

use std::sync::Arc;

use crate::error::ContourError;

mod build;
mod queries;
mod segment;

pub(crate) use build::el_points;
pub(crate) use queries::input_fraction;
pub(crate) use segment::{
    cubic_special_params, quad_special_params, seg_arclen, seg_len, unit_seg,
};

/// One closed or open planar curve of lines, quadratics and cubics, validated.
///
/// A contour keeps the caller's coordinates and direction. Internally every stage works on the
/// *processing order*: closed contours are processed counter-clockwise (positive shoelace area
/// in the input's own coordinates), so a clockwise input is walked backwards. Positions are
/// reported back as arc-length fractions `s` in `[0, 1)` (open: `[0, 1]`) measured from the
/// input's own start point in the input's own direction.
///
/// Cloning is cheap: the segments are shared (an [`Arc`]), not copied, so analyses, shapes
/// and morphs that keep their contour do not each hold a copy of a big one.
#[derive(Clone, Debug, PartialEq)]
pub struct Contour {
    /// Segments in processing order, zero-length ones dropped. Shared by the contour's
    /// clones; a `Vec` rather than a slice so that building a contour moves the vector it
    /// built in instead of copying it (for a big input, megabytes of fresh pages).
    segs: Arc<Vec<PathSeg>>,
    /// Arc length at the start of each processing segment; one more entry: the perimeter.
    seg_start: Arc<Vec<f64>>,
    closed: bool,
    reversed: bool,
    polygon: bool,
    signed_area: f64,
    /// The shoelace area of the contour scaled to perimeter 1.
    normal_area: f64,
}

/// The most segments (polygon edges, curve pieces) a contour may have; longer inputs are
/// rejected with [`ContourError::TooManySegments`] rather than processed.
///
/// Every polygon vertex becomes a sample (paper §2: vertices are inserted exactly); the
/// default stages' work grows linearly with the sample count (smoothing and the corner search
/// run on a grid of fixed resolution), so the bound is memory: a morph of a 1,048,576-vertex
/// polygon with a square takes a few seconds and a few hundred MB in a release build.
pub const MAX_SEGMENTS: usize = 1 << 20;

/// Relative accuracy of arc-length computations on curves, as a fraction of a segment's length.
pub const ARCLEN_ACCURACY: f64 = 1e-10;

/// An error unless both contours are closed or both open.
pub(crate) fn same_kind(source_closed: bool, target_closed: bool) -> Result<(), crate::Error> {
    if source_closed != target_closed {
        return Err(crate::Error::Incompatible(crate::Incompatibility::Kinds {
            source_closed,
            target_closed,
        }));
    }
    Ok(())
}

/// [`Contour::from_bezpath`]: a path of exactly one subpath.
///
/// ```
/// use shapemorph_core::{Contour, ContourError, kurbo::{BezPath, Circle, Shape as _}};
/// let c = Contour::try_from(&Circle::new((0.0, 0.0), 5.0).to_path(1e-6))?;
/// assert!(c.is_closed());
/// assert_eq!(Contour::try_from(&BezPath::new()), Err(ContourError::Empty));
/// # Ok::<(), ContourError>(())
/// ```
impl TryFrom<&BezPath> for Contour {
    type Error = ContourError;

    fn try_from(path: &BezPath) -> Result<Contour, ContourError> {
        Contour::from_bezpath(path)
    }
}

/// [`Contour::polygon`]: a closed contour through the points.
///
/// ```
/// use shapemorph_core::{Contour, kurbo::Point};
/// let pts = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(0.0, 1.0)];
/// let c = Contour::try_from(&pts[..])?;
/// assert!(c.is_closed() && c.is_polygon());
/// # Ok::<(), shapemorph_core::ContourError>(())
/// ```
impl TryFrom<&[Point]> for Contour {
    type Error = ContourError;

    fn try_from(points: &[Point]) -> Result<Contour, ContourError> {
        Contour::polygon(points)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use kurbo::{CubicBez, ParamCurve};

    fn sq() -> Vec<Point> {
        vec![
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(0.0, 1.0),
        ]
    }

    #[test]
    fn square_perimeter_and_orientation() {
        let c = Contour::polygon(&sq()).unwrap();
        assert_eq!(c.perimeter(), 4.0);
        assert!(!c.is_reversed());
        assert_eq!(c.signed_area(), 1.0);
        let mut cw = sq();
        cw.reverse();
        let c = Contour::polygon(&cw).unwrap();
        assert!(c.is_reversed());
        assert_eq!(c.signed_area(), -1.0);
        // The processing start is the input's start point.
        assert_eq!(c.segments()[0].start(), cw[0]);
        // Input fraction 0.25 along the clockwise input is processing fraction 0.75.
        assert!((c.processing_fraction(0.25) - 0.75).abs() < 1e-15);
        assert_eq!(c.point_at(c.processing_fraction(0.25)), cw[1]);
    }

    #[test]
    fn repeated_closing_point_is_dropped() {
        let mut p = sq();
        p.push(p[0]);
        let c = Contour::polygon(&p).unwrap();
        assert_eq!(c.segments().len(), 4);
    }

    #[test]
    fn rejections() {
        let nan = [
            Point::new(0.0, 0.0),
            Point::new(f64::NAN, 1.0),
            Point::new(1.0, 1.0),
        ];
        assert!(matches!(
            Contour::polygon(&nan),
            Err(ContourError::NonFinite { index: 1, coordinate: "x", value }) if value.is_nan()
        ));
        let inf = [Point::new(0.0, 0.0), Point::new(0.0, f64::INFINITY)];
        assert!(matches!(
            Contour::polyline(&inf),
            Err(ContourError::NonFinite {
                index: 1,
                coordinate: "y",
                ..
            })
        ));
        assert_eq!(Contour::polygon(&[]), Err(ContourError::Empty));
        assert_eq!(
            Contour::polygon(&[Point::new(1.0, 2.0)]),
            Err(ContourError::TooFewPoints {
                found: 1,
                needed: 3,
                closed: true
            })
        );
        assert_eq!(
            Contour::polyline(&[Point::new(1.0, 2.0), Point::new(1.0, 2.0)]),
            Err(ContourError::TooFewPoints {
                found: 1,
                needed: 2,
                closed: false
            })
        );
        assert_eq!(
            Contour::polygon(&[Point::new(0.0, 0.0), Point::new(1.0, 0.0)]),
            Err(ContourError::TooFewPoints {
                found: 2,
                needed: 3,
                closed: true
            })
        );
        let mut two = BezPath::new();
        two.move_to((0.0, 0.0));
        two.line_to((1.0, 0.0));
        two.move_to((5.0, 0.0));
        two.line_to((6.0, 0.0));
        assert_eq!(
            Contour::from_bezpath(&two),
            Err(ContourError::MultipleSubpaths { count: 2 })
        );
        let mut zero = BezPath::new();
        zero.move_to((3.0, 3.0));
        zero.curve_to((3.0, 3.0), (3.0, 3.0), (3.0, 3.0));
        assert!(matches!(
            Contour::from_bezpath(&zero),
            Err(ContourError::TooFewPoints { .. })
        ));
        assert_eq!(
            Contour::from_bezpath(&BezPath::new()),
            Err(ContourError::Empty)
        );
        let huge = [
            Point::new(-1e308, 0.0),
            Point::new(1e308, 0.0),
            Point::new(1e308, 1e308),
        ];
        assert_eq!(Contour::polygon(&huge), Err(ContourError::Overflow));
    }

    #[test]
    fn bezpath_closed_and_open() {
        let circle = kurbo::Circle::new((0.0, 0.0), 10.0);
        let path = kurbo::Shape::to_path(&circle, 1e-9);
        let c = Contour::from_bezpath(&path).unwrap();
        assert!(c.is_closed());
        assert!(!c.is_polygon());
        assert!((c.perimeter() - 20.0 * std::f64::consts::PI).abs() < 1e-2);
        let ellipse =
            kurbo::Shape::to_path(&kurbo::Ellipse::new((0.0, 0.0), (20.0, 10.0), 0.3), 1e-6);
        assert!(Contour::from_bezpath(&ellipse).unwrap().is_closed());
        assert!(!Contour::from_bezpath_as(&ellipse, false)
            .unwrap()
            .is_closed());
        let mut open = BezPath::new();
        open.move_to((0.0, 0.0));
        open.quad_to((1.0, 1.0), (2.0, 0.0));
        let c = Contour::from_bezpath(&open).unwrap();
        assert!(!c.is_closed());
        assert!(!c.is_reversed());
    }

    #[test]
    fn cubic_inflection_found() {
        let c = CubicBez::new((0.0, 0.0), (1.0, 1.0), (2.0, -1.0), (3.0, 0.0));
        let ts = cubic_special_params(&c);
        assert_eq!(ts.len(), 1);
        assert!((ts[0] - 0.5).abs() < 1e-9);
        // A cusp: control points crossed so the curve stops and turns back.
        let cusp = CubicBez::new((0.0, 0.0), (2.0, 1.0), (0.0, 1.0), (2.0, 0.0));
        let ts = cubic_special_params(&cusp);
        assert!(ts.iter().any(|t| (t - 0.5).abs() < 1e-6), "{ts:?}");
    }
}

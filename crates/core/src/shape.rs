//! The shape: an ordered set of contours with their nesting (which contour lies inside which)
//! and the fill rule that says which regions are filled.

use std::fmt;

use kurbo::{BezPath, PathEl, Point, Rect, Shape as _};
use serde::{Deserialize, Serialize};

use crate::contour::{el_points, Contour};
use crate::error::{ContourError, ShapeError};

/// How a shape of several contours says what is inside (SVG's `fill-rule`).
///
/// ```
/// use shapemorph_core::FillRule;
/// assert_eq!(FillRule::default(), FillRule::NonZero);
/// assert_eq!(FillRule::EvenOdd.to_string(), "evenodd");
/// ```
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum FillRule {
    /// A point is inside when the contours wind around it a non-zero number of times (SVG's
    /// default): a hole runs the other way round from the contour that holds it.
    #[default]
    NonZero,
    /// A point is inside when it lies inside an odd number of contours: every contour nested
    /// in a filled region is a hole, whatever its direction.
    EvenOdd,
}

impl fmt::Display for FillRule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FillRule::NonZero => "nonzero",
            FillRule::EvenOdd => "evenodd",
        })
    }
}

/// One or several contours: separate parts, holes, islands in holes, open strokes.
///
/// The nesting is computed from the geometry: the *parent* of a closed contour is the smallest
/// closed contour that encloses it (none for an outermost contour and for every open contour).
/// Whether a contour is a *hole* follows from the nesting, the fill rule and, under
/// [`FillRule::NonZero`], the contours' directions: a hole is filled just outside and empty just
/// inside. Contours keep the order, the coordinates and the direction they were given in.
///
/// ```
/// use shapemorph_core::{Shape, kurbo::{Circle, BezPath, Shape as _}};
/// // A ring: an outer circle and a hole running the other way round.
/// let mut path = Circle::new((0.0, 0.0), 10.0).to_path(1e-3);
/// path.extend(Circle::new((0.0, 0.0), 5.0).to_path(1e-3).reverse_subpaths());
/// let ring = Shape::from_bezpath(&path)?;
/// assert_eq!(ring.len(), 2);
/// assert_eq!(ring.parent(1), Some(0));
/// assert!(ring.is_hole(1) && !ring.is_hole(0));
/// assert!((ring.area() - std::f64::consts::PI * 75.0).abs() < 0.1);
/// # Ok::<(), shapemorph_core::ShapeError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    contours: Vec<Contour>,
    parents: Vec<Option<usize>>,
    depths: Vec<usize>,
    holes: Vec<bool>,
    fill_rule: FillRule,
}

impl Shape {
    /// A shape of the given contours under the non-zero fill rule.
    pub fn from_contours(contours: Vec<Contour>) -> Result<Shape, ShapeError> {
        Shape::from_contours_with_rule(contours, FillRule::NonZero)
    }

    /// A shape of the given contours under `fill_rule`.
    pub fn from_contours_with_rule(
        contours: Vec<Contour>,
        fill_rule: FillRule,
    ) -> Result<Shape, ShapeError> {
        if contours.is_empty() {
            return Err(ShapeError::Empty);
        }
        let parents = nesting(&contours);
        let n = contours.len();
        let mut depths = vec![0usize; n];
        // Parents are strictly larger, so walking up always ends; depth by memo.
        for i in 0..n {
            let mut d = 0;
            let mut p = parents[i];
            while let Some(q) = p {
                d += 1;
                p = parents[q];
            }
            depths[i] = d;
        }
        let sign = |i: usize| -> i64 {
            if contours[i].signed_area() >= 0.0 {
                1
            } else {
                -1
            }
        };
        // Winding number just inside each closed contour (outside its children).
        let mut winding = vec![0i64; n];
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&i| depths[i]);
        for &i in &order {
            if contours[i].is_closed() {
                winding[i] = parents[i].map_or(0, |p| winding[p]) + sign(i);
            }
        }
        let filled = |w: i64, depth_inside: usize| match fill_rule {
            FillRule::NonZero => w != 0,
            FillRule::EvenOdd => depth_inside % 2 == 1,
        };
        let holes = (0..n)
            .map(|i| {
                if !contours[i].is_closed() {
                    return false;
                }
                let outside = parents[i].map_or(0, |p| winding[p]);
                filled(outside, depths[i]) && !filled(winding[i], depths[i] + 1)
            })
            .collect();
        Ok(Shape {
            contours,
            parents,
            depths,
            holes,
            fill_rule,
        })
    }

    /// Every subpath of `path` as a contour, under the non-zero fill rule. A subpath is closed
    /// when it has a `ClosePath` or ends where it starts (as [`Contour::from_bezpath`] decides).
    /// Move-tos that draw nothing are skipped; a subpath that is not a valid contour is an error
    /// naming its index among the subpaths that draw.
    pub fn from_bezpath(path: &BezPath) -> Result<Shape, ShapeError> {
        Shape::from_bezpath_with_rule(path, FillRule::NonZero)
    }

    /// Every subpath of `path` as a contour, under `fill_rule`.
    pub fn from_bezpath_with_rule(
        path: &BezPath,
        fill_rule: FillRule,
    ) -> Result<Shape, ShapeError> {
        let subpaths = split_subpaths(path)?;
        let contours = subpaths
            .iter()
            .enumerate()
            .map(|(index, p)| {
                Contour::from_bezpath(p).map_err(|error| ShapeError::Contour { index, error })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Shape::from_contours_with_rule(contours, fill_rule)
    }

    /// The contours, in the order given.
    #[must_use]
    pub fn contours(&self) -> &[Contour] {
        &self.contours
    }

    /// Contour `i`.
    ///
    /// # Panics
    /// When `i` is not below [`Shape::len`].
    #[must_use]
    pub fn contour(&self, i: usize) -> &Contour {
        &self.contours[i]
    }

    /// The number of contours (at least 1).
    #[must_use]
    pub fn len(&self) -> usize {
        self.contours.len()
    }

    /// Always `false`: a shape has at least one contour.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.contours.is_empty()
    }

    /// The smallest closed contour enclosing contour `i`, if any.
    #[must_use]
    pub fn parent(&self, i: usize) -> Option<usize> {
        self.parents[i]
    }

    /// The contours whose parent is `i`, ascending.
    #[must_use]
    pub fn children(&self, i: usize) -> Vec<usize> {
        (0..self.len())
            .filter(|&k| self.parents[k] == Some(i))
            .collect()
    }

    /// How many contours enclose contour `i` (0 for an outermost or open contour).
    #[must_use]
    pub fn depth(&self, i: usize) -> usize {
        self.depths[i]
    }

    /// Whether contour `i` is a hole: the region just outside it is filled and the region just
    /// inside it is not.
    #[must_use]
    pub fn is_hole(&self, i: usize) -> bool {
        self.holes[i]
    }

    /// The fill rule.
    #[must_use]
    pub fn fill_rule(&self) -> FillRule {
        self.fill_rule
    }

    /// The filled area: outer contours count positive, holes negative (nested contours that
    /// are neither add nothing). Open contours enclose nothing.
    #[must_use]
    pub fn area(&self) -> f64 {
        (0..self.len())
            .filter(|&i| self.contours[i].is_closed())
            .map(|i| {
                let a = self.contours[i].signed_area().abs();
                if self.holes[i] {
                    -a
                } else if self.is_outer(i) {
                    a
                } else {
                    0.0
                }
            })
            .sum()
    }

    /// Whether contour `i` is an outer boundary: empty just outside, filled just inside.
    #[must_use]
    pub fn is_outer(&self, i: usize) -> bool {
        if !self.contours[i].is_closed() || self.holes[i] {
            return false;
        }
        match self.parents[i] {
            None => true,
            // Inside a hole: empty outside.
            Some(p) => self.holes[p],
        }
    }

    /// The whole shape as one kurbo path, every contour a subpath in its own direction.
    #[must_use]
    pub fn to_bezpath(&self) -> BezPath {
        let mut path = BezPath::new();
        for c in &self.contours {
            path.extend(c.to_bezpath());
        }
        path
    }

    /// The bounding box of every contour.
    #[must_use]
    pub fn bounding_box(&self) -> Rect {
        self.contours
            .iter()
            .map(|c| {
                // As `c.to_bezpath().bounding_box()` (the union of the segments' boxes, the
                // segments in the input's direction), without building the path.
                c.input_segments()
                    .map(|s| kurbo::ParamCurveExtrema::bounding_box(&s))
                    .reduce(|a, b| a.union(b))
                    .unwrap_or_default()
            })
            .reduce(|a, b| a.union(b))
            .unwrap_or_default()
    }
}

impl From<Contour> for Shape {
    fn from(c: Contour) -> Shape {
        Shape::from_contours(vec![c]).expect("one contour is never empty")
    }
}

impl TryFrom<&BezPath> for Shape {
    type Error = ShapeError;

    fn try_from(path: &BezPath) -> Result<Shape, ShapeError> {
        Shape::from_bezpath(path)
    }
}

impl TryFrom<Vec<Contour>> for Shape {
    type Error = ShapeError;

    fn try_from(contours: Vec<Contour>) -> Result<Shape, ShapeError> {
        Shape::from_contours(contours)
    }
}

/// The subpaths of `path` that draw something, each as a path of its own. Non-finite
/// coordinates and drawing before a move-to are reported with the element's index in `path`.
pub(crate) fn split_subpaths(path: &BezPath) -> Result<Vec<BezPath>, ShapeError> {
    let mut out: Vec<BezPath> = Vec::new();
    let mut cur = BezPath::new();
    let mut drawn = false;
    let mut have_current = false;
    let bad = |error: ContourError| ShapeError::Path { error };
    for (element, el) in path.elements().iter().enumerate() {
        for p in el_points(el) {
            if !p.x.is_finite() {
                return Err(bad(ContourError::NonFiniteElement {
                    element,
                    coordinate: "x",
                    value: p.x,
                }));
            }
            if !p.y.is_finite() {
                return Err(bad(ContourError::NonFiniteElement {
                    element,
                    coordinate: "y",
                    value: p.y,
                }));
            }
        }
        match el {
            PathEl::MoveTo(p) => {
                if drawn {
                    out.push(std::mem::take(&mut cur));
                } else {
                    cur.truncate(0);
                }
                cur.move_to(*p);
                drawn = false;
                have_current = true;
            }
            PathEl::ClosePath => {
                if drawn {
                    cur.close_path();
                    let start = cur.elements().first().and_then(|e| match e {
                        PathEl::MoveTo(p) => Some(*p),
                        _ => None,
                    });
                    out.push(std::mem::take(&mut cur));
                    // SVG: after Z the current point is the subpath's start.
                    if let Some(s) = start {
                        cur.move_to(s);
                    }
                    drawn = false;
                }
            }
            _ => {
                if !have_current {
                    return Err(bad(ContourError::NoMoveTo { element }));
                }
                cur.push(*el);
                drawn = true;
            }
        }
    }
    if drawn {
        out.push(cur);
    }
    if out.is_empty() {
        return Err(ShapeError::Empty);
    }
    Ok(out)
}

/// The parent of every contour: the closed contour of least area that encloses it.
fn nesting(contours: &[Contour]) -> Vec<Option<usize>> {
    let n = contours.len();
    if n < 2 {
        // Nothing to be inside of (and no paths to build for a single big outline).
        return vec![None; n];
    }
    let paths: Vec<BezPath> = contours.iter().map(Contour::to_bezpath).collect();
    let boxes: Vec<Rect> = paths.iter().map(|p| p.bounding_box()).collect();
    let areas: Vec<f64> = contours.iter().map(Contour::size).collect();
    // Three probe points on each contour: a majority decides, so a contour that touches its
    // parent at one point is still inside it.
    let probes: Vec<[Point; 3]> = contours
        .iter()
        .map(|c| {
            [
                c.point_at(0.0),
                c.point_at(1.0 / 3.0),
                c.point_at(2.0 / 3.0),
            ]
        })
        .collect();
    (0..n)
        .map(|i| {
            if !contours[i].is_closed() {
                return None;
            }
            let mut best: Option<usize> = None;
            for j in 0..n {
                if j == i || !contours[j].is_closed() {
                    continue;
                }
                // Strictly larger (ties: the earlier contour holds the later one), and its box
                // holds ours.
                let larger = areas[j] > areas[i] || (areas[j] == areas[i] && j < i);
                if !larger || !contains_rect(boxes[j], boxes[i]) {
                    continue;
                }
                let inside = probes[i]
                    .iter()
                    .filter(|p| paths[j].winding(**p) != 0)
                    .count();
                if inside >= 2 && best.is_none_or(|b| areas[j] < areas[b]) {
                    best = Some(j);
                }
            }
            best
        })
        .collect()
}

fn contains_rect(outer: Rect, inner: Rect) -> bool {
    // A little slack: a hole may touch its parent's box.
    let slack = 1e-9 * (outer.width() + outer.height());
    inner.x0 >= outer.x0 - slack
        && inner.y0 >= outer.y0 - slack
        && inner.x1 <= outer.x1 + slack
        && inner.y1 <= outer.y1 + slack
}

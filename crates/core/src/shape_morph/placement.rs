//! Part placement and motion: complex arithmetic on vectors, the measured motion of a
//! reference, a point inside a contour, and the anchor part.

use kurbo::{BezPath, Point, Shape as _, Vec2};

use crate::assign::Assignment;
use crate::correspondence::{outline_vertices, CorrespondenceParams};
use crate::shape::Shape;
use crate::similarity::mean;

/// `a * b` for complex numbers held as vectors.
pub(super) fn cmul(a: Vec2, b: Vec2) -> Vec2 {
    Vec2::new(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x)
}

/// `1 / a` for a complex number (0 for 0).
pub(super) fn cinv(a: Vec2) -> Vec2 {
    let n = a.hypot2();
    if n > 0.0 && n.is_finite() {
        Vec2::new(a.x / n, -a.y / n)
    } else {
        Vec2::new(1.0, 0.0)
    }
}

/// Offsets interpolated by angle (the shorter way) and length; linearly when either is 0.
pub(super) fn polar_lerp(a: Vec2, b: Vec2, t: f64) -> Vec2 {
    let (la, lb) = (a.hypot(), b.hypot());
    let tiny = 1e-12 * (la + lb);
    if la <= tiny || lb <= tiny {
        return a.lerp(b, t);
    }
    let (aa, ab) = (a.atan2(), b.atan2());
    let mut d = ab - aa;
    if d > std::f64::consts::PI {
        d -= std::f64::consts::TAU;
    } else if d < -std::f64::consts::PI {
        d += std::f64::consts::TAU;
    }
    Vec2::from_angle(aa + t * d) * (la + t * (lb - la))
}

/// The motion taking `rest` (centred) to `points`: `scale * e^{i rotation}` with the rotation
/// of least squares and the scale that matches the spreads.
pub(super) fn motion(rest: &[Vec2], rest_norm: f64, unit: f64, points: &[Point]) -> (Vec2, Point) {
    let g = mean(points);
    if rest.len() != points.len() || rest_norm <= 0.0 || unit.is_nan() || unit <= 0.0 {
        return (Vec2::new(1.0, 0.0), g);
    }
    let (mut re, mut im, mut qq) = (0.0, 0.0, 0.0);
    for (p, q) in rest.iter().zip(points) {
        let b = (*q - g) / unit;
        re += p.x * b.x + p.y * b.y;
        im += p.x * b.y - p.y * b.x;
        qq += b.hypot2();
    }
    let len = re.hypot(im);
    let scale = (qq / rest_norm).sqrt();
    let rot = if len > 0.0 && len.is_finite() {
        Vec2::new(re / len, im / len)
    } else {
        Vec2::new(1.0, 0.0)
    };
    if scale.is_finite() {
        (rot * scale, g)
    } else {
        (rot, g)
    }
}

/// A point inside closed contour `j` of `shape` and outside its children, nearest to `near`:
/// `near` itself when it is; else the nearest of a 24 x 24 grid over the contour's box; else
/// the contour's vertex centroid.
pub(super) fn interior_point(shape: &Shape, j: usize, near: Point) -> Point {
    let c = shape.contour(j);
    if !c.is_closed() {
        return near;
    }
    let path = c.to_bezpath();
    let holes: Vec<BezPath> = shape
        .children(j)
        .into_iter()
        .map(|k| shape.contour(k).to_bezpath())
        .collect();
    let inside = |p: Point| path.winding(p) != 0 && holes.iter().all(|h| h.winding(p) == 0);
    if inside(near) {
        return near;
    }
    let b = path.bounding_box();
    let n = 24;
    let mut best: Option<(f64, Point)> = None;
    for a in 0..n {
        for k in 0..n {
            let p = Point::new(
                b.x0 + b.width() * (a as f64 + 0.5) / n as f64,
                b.y0 + b.height() * (k as f64 + 0.5) / n as f64,
            );
            if inside(p) {
                let d = (p - near).hypot2();
                if best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, p));
                }
            }
        }
    }
    best.map_or_else(
        || {
            let coarse = CorrespondenceParams {
                curve_resolution: 0.01,
                ..CorrespondenceParams::default()
            };
            mean(&outline_vertices(c, &coarse))
        },
        |(_, p)| p,
    )
}

/// The anchor among the paired entries: the paired outermost contour of largest size (any
/// paired contour when no outermost one is paired).
pub(crate) fn anchor_part(assignment: &Assignment, ss: &Shape, paired: &[bool]) -> Option<usize> {
    let size = |k: usize| ss.contour(assignment.pairs[k].source.unwrap_or(0)).size();
    let mut anchor: Option<usize> = None;
    for k in (0..assignment.pairs.len()).filter(|&k| paired[k]) {
        let i = assignment.pairs[k].source.unwrap_or(0);
        let root = ss.parent(i).is_none();
        let better = match anchor {
            None => true,
            Some(a) => {
                let ai = assignment.pairs[a].source.unwrap_or(0);
                let a_root = ss.parent(ai).is_none();
                (root && !a_root) || (root == a_root && size(k) > size(a))
            }
        };
        if better {
            anchor = Some(k);
        }
    }
    anchor
}

//! Open contours into closed ones (strokes into outlines, and back): each closed contour is
//! cut open where the matcher says, the cut of lowest matching cost among the candidates,
//! and the shapes are then morphed as open contours (frames drawn as strokes, a closed end
//! drawn as its outline run once round from the cut).

use kurbo::{BezPath, ParamCurve, PathEl, PathSeg};

use crate::analysis::{Analysis, ShapeAnalysis};
use crate::contour::Contour;
use crate::error::Error;
use crate::pipeline::Pipeline;
use crate::shape::Shape;

/// Evenly spaced cuts tried besides the closed contour's features.
const EVEN_CUTS: usize = 32;

/// `contour` (closed) cut open at processing-order arc-length fraction `u`: one open path
/// from the point at `u` once round, back to it, in processing order. `None` where the cut
/// is not a valid contour.
pub(crate) fn cut_open(contour: &Contour, u: f64) -> Option<Contour> {
    let segs = contour.segments();
    let n = segs.len();
    if n == 0 || !contour.is_closed() {
        return None;
    }
    let (i, t) = contour.locate(u.rem_euclid(1.0) * contour.perimeter());
    let start = segs[i].eval(t);
    let mut els = vec![PathEl::MoveTo(start)];
    let push = |els: &mut Vec<PathEl>, s: PathSeg| match s {
        PathSeg::Line(l) => els.push(PathEl::LineTo(l.p1)),
        PathSeg::Quad(q) => els.push(PathEl::QuadTo(q.p1, q.p2)),
        PathSeg::Cubic(c) => els.push(PathEl::CurveTo(c.p1, c.p2, c.p3)),
    };
    // The rest of the cut segment, every other segment, then the cut segment's start.
    if t < 1.0 {
        push(&mut els, segs[i].subsegment(t..1.0));
    }
    for k in 1..n {
        push(&mut els, segs[(i + k) % n]);
    }
    if t > 0.0 {
        push(&mut els, segs[i].subsegment(0.0..t));
    }
    Contour::from_bezpath_as(&BezPath::from_vec(els), false).ok()
}

/// The most contour pairs (source contours times target contours) [`cut_to_match`] tries
/// each cut of every closed contour against; larger shapes are left as they are.
const MAX_PAIRS: usize = 64;

/// Where every contour of one shape is closed and every contour of the other open (which
/// could not pair at all): each closed contour replaced by its cut (and its analysis) whose
/// matching with one of the open contours costs least, among cuts at each of its features
/// and at [`EVEN_CUTS`] evenly spaced places (ties: the earlier feature, then the earlier
/// place, then the earlier open contour), so that the shapes pair as two open ones. Other
/// pairs of shapes, and shapes of more than [`MAX_PAIRS`] contour pairs, come back as they
/// are.
pub(crate) fn cut_to_match(
    pipeline: &Pipeline,
    a: ShapeAnalysis,
    b: ShapeAnalysis,
) -> Result<(ShapeAnalysis, ShapeAnalysis), Error> {
    let kind = |s: &ShapeAnalysis| {
        let closed = s
            .contours()
            .iter()
            .filter(|c| c.contour.is_closed())
            .count();
        if closed == s.len() {
            Some(true)
        } else if closed == 0 {
            Some(false)
        } else {
            None
        }
    };
    let (Some(ca), Some(cb)) = (kind(&a), kind(&b)) else {
        return Ok((a, b));
    };
    if ca == cb || a.len().saturating_mul(b.len()) > MAX_PAIRS {
        return Ok((a, b));
    }
    let (open, closed) = if ca { (&b, &a) } else { (&a, &b) };
    let mut cuts = Vec::with_capacity(closed.len());
    for c in closed.contours() {
        match best_cut(pipeline, open.contours(), c)? {
            Some(cut) => cuts.push(cut),
            None => return Ok((a, b)),
        }
    }
    let contours: Vec<Contour> = cuts.iter().map(|c| c.contour.clone()).collect();
    let shape = Shape::from_contours_with_rule(contours, closed.shape().fill_rule())?;
    let cut = ShapeAnalysis::new(shape, cuts);
    Ok(if ca { (cut, b) } else { (a, cut) })
}

/// The analysed cut of `closed` whose matching with one of `open` (open as the source or
/// the target: the cost is the same) costs least; `None` when no cut is a valid contour.
fn best_cut(
    pipeline: &Pipeline,
    open: &[Analysis],
    closed: &Analysis,
) -> Result<Option<Analysis>, Error> {
    let samples = closed.sampled.samples();
    let mut cuts: Vec<f64> = closed
        .features
        .iter()
        .filter_map(|f| samples.get(f.index).map(|s| s.u))
        .collect();
    cuts.extend((0..EVEN_CUTS).map(|k| k as f64 / EVEN_CUTS as f64));
    let mut best: Option<(f64, Analysis)> = None;
    for u in cuts {
        let Some(contour) = cut_open(&closed.contour, u) else {
            continue;
        };
        let analysis = pipeline.analyze(&contour)?;
        for o in open {
            let cost = pipeline.match_analyses(o, &analysis)?.cost;
            if best.as_ref().is_none_or(|(c, _)| cost < *c) {
                best = Some((cost, analysis.clone()));
            }
        }
    }
    Ok(best.map(|(_, a)| a))
}

#[cfg(test)]
mod tests {
    use super::*;
    use kurbo::{Point, Shape as _};

    fn square() -> Contour {
        Contour::polygon(&[
            Point::new(0.0, 0.0),
            Point::new(4.0, 0.0),
            Point::new(4.0, 4.0),
            Point::new(0.0, 4.0),
        ])
        .unwrap()
    }

    /// A cut runs once round from the cut point back to it: the same length, open, its ends
    /// at the point of the cut.
    #[test]
    fn a_cut_is_the_outline_once_round() {
        let c = square();
        for u in [0.0, 0.125, 0.25, 0.6, 0.99] {
            let cut = cut_open(&c, u).unwrap();
            assert!(!cut.is_closed());
            assert!((cut.perimeter() - 16.0).abs() < 1e-9, "{u}");
            let p = c.point_at(u);
            let path = cut.to_bezpath();
            let els = path.elements();
            let PathEl::MoveTo(start) = els[0] else {
                panic!("{els:?}")
            };
            assert!((start - p).hypot() < 1e-9);
            assert!((path.segments().last().unwrap().end() - p).hypot() < 1e-9);
            // The area it encloses (closing the path) is the square's.
            assert!((path.area().abs() - 16.0).abs() < 1e-9);
        }
    }
}

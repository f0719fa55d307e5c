//! An open contour into a closed one (a stroke into an outline, and back): the closed
//! contour is cut open where the matcher says, the cut of lowest matching cost among the
//! candidates, and the pair is then morphed as two open contours (frames drawn as one
//! stroke, the closed end drawn as its outline run once round from the cut).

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

/// Where both shapes are one contour, one open and the other closed: the closed one
/// replaced by its cut (and its analysis) whose matching with the open one costs least,
/// among cuts at each of its features and at [`EVEN_CUTS`] evenly spaced places (ties: the
/// earlier feature, then the earlier place). Other pairs of shapes come back as they are.
pub(crate) fn cut_to_match(
    pipeline: &Pipeline,
    a: ShapeAnalysis,
    b: ShapeAnalysis,
) -> Result<(ShapeAnalysis, ShapeAnalysis), Error> {
    if a.len() != 1 || b.len() != 1 {
        return Ok((a, b));
    }
    let (ca, cb) = (
        a.contour(0).contour.is_closed(),
        b.contour(0).contour.is_closed(),
    );
    if ca == cb {
        return Ok((a, b));
    }
    let (open, closed) = if ca { (&b, &a) } else { (&a, &b) };
    let best = best_cut(pipeline, open.contour(0), closed.contour(0))?;
    let Some(cut) = best else {
        return Ok((a, b));
    };
    let shape = Shape::from(cut.contour.clone());
    let cut = ShapeAnalysis::new(shape, vec![cut]);
    Ok(if ca { (cut, b) } else { (a, cut) })
}

/// The analysed cut of `closed` whose matching with `open` (open as the source or the
/// target: the cost is the same) costs least; `None` when no cut is a valid contour.
fn best_cut(
    pipeline: &Pipeline,
    open: &Analysis,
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
        let cost = pipeline.match_analyses(open, &analysis)?.cost;
        if best.as_ref().is_none_or(|(c, _)| cost < *c) {
            best = Some((cost, analysis));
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

//! An open contour into a closed one and back (a stroke into an outline): the closed one is
//! cut where matching costs least, the pair morphed as two open contours whose ends are the
//! inputs.

use shapemorph::kurbo::Point;
use shapemorph::{Contour, Shape};
use shapemorph_fixtures as fixtures;

fn square() -> Vec<Point> {
    fixtures::square(4.0)
}

/// The square cut open at vertex `k`, once round.
fn square_cut_at(k: usize) -> Contour {
    let s = square();
    let mut p: Vec<Point> = (0..=s.len()).map(|i| s[(k + i) % s.len()]).collect();
    p.dedup();
    Contour::polyline(&p).unwrap()
}

#[test]
fn a_line_into_a_square_and_back() {
    let p = shapemorph::default_pipeline();
    let line = Contour::polyline(&[
        Point::new(0.0, 0.0),
        Point::new(2.0, -1.0),
        Point::new(4.0, 0.0),
        Point::new(4.0, 4.0),
    ])
    .unwrap();
    let square = Contour::polygon(&square()).unwrap();
    let (a, b) = (Shape::from(line.clone()), Shape::from(square.clone()));
    for (src, tgt) in [(&a, &b), (&b, &a)] {
        let m = p.morph_shapes(src, tgt).unwrap();
        assert_eq!(m.contour_count(), 1);
        // Drawn as one stroke.
        assert!(!m.is_closed(0));
        let (first, last) = (m.frame(0.0), m.frame(1.0));
        // The ends are the inputs: every input vertex is a vertex of its end frame, and an
        // end frame's vertices lie on its input.
        for (frame, input) in [(&first[0], src.contour(0)), (&last[0], tgt.contour(0))] {
            let path = input.to_bezpath();
            for q in frame {
                let d = shapemorph::kurbo::Shape::path_segments(&path, 1e-9)
                    .map(|s| {
                        shapemorph::kurbo::ParamCurveNearest::nearest(&s, *q, 1e-9).distance_sq
                    })
                    .fold(f64::INFINITY, f64::min);
                assert!(d.sqrt() < 1e-6, "{q:?} is {} off its input", d.sqrt());
            }
        }
        // The closed end runs once round: its two ends meet.
        let closed_end = if src.contour(0).is_closed() {
            &first[0]
        } else {
            &last[0]
        };
        let (s, e) = (closed_end[0], *closed_end.last().unwrap());
        assert!((s - e).hypot() < 1e-9, "{s:?} {e:?}");
    }
    // The cut chosen costs no more than cutting at any corner.
    let chosen = p
        .match_shapes(&a, &b)
        .unwrap()
        .matching(0)
        .unwrap()
        .matching
        .cost;
    for k in 0..4 {
        let c = p.morph(&line, &square_cut_at(k)).unwrap().matching().cost;
        assert!(chosen <= c + 1e-12, "corner {k}: {c} < {chosen}");
    }
}

/// Shapes all closed into shapes all open (which could not pair at all): every closed
/// contour is cut open and the parts pair as open contours.
#[test]
fn closed_parts_into_open_parts() {
    let p = shapemorph::default_pipeline();
    let moved = |dx: f64| -> Vec<Point> { square().iter().map(|q| *q + (dx, 0.0)).collect() };
    let closed = Shape::from_contours(vec![
        Contour::polygon(&moved(0.0)).unwrap(),
        Contour::polygon(&moved(10.0)).unwrap(),
    ])
    .unwrap();
    let open = Shape::from_contours(vec![
        Contour::polyline(&[
            Point::new(0.0, 0.0),
            Point::new(4.0, 1.0),
            Point::new(4.0, 4.0),
        ])
        .unwrap(),
        Contour::polyline(&[Point::new(10.0, 0.0), Point::new(14.0, 4.0)]).unwrap(),
    ])
    .unwrap();
    for (src, tgt) in [(&closed, &open), (&open, &closed)] {
        let m = p.morph_shapes(src, tgt).unwrap();
        assert_eq!(m.contour_count(), 2);
        assert!((0..2).all(|k| !m.is_closed(k)));
        assert!(
            m.pairs().iter().all(|pair| pair.is_paired()),
            "{:?}",
            m.pairs()
        );
    }
}

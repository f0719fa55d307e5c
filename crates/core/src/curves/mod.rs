//! Frames as curves: a polygon or polyline frame fitted with cubic Béziers within a
//! tolerance in input units, corners kept as corners.
//!
//! A frame is a dense polygon through corresponding vertices. Between its corners (vertices
//! that turn by more than [`CORNER_TURN`]) the points lie on a smooth curve; each run of
//! vertices is one cubic fitted by least squares with its end tangents fixed (Schneider's
//! method), each run the longest from its start whose cubic keeps within the tolerance of
//! every vertex. The same fit serves one frame ([`fit_polyline`]) and a set of frames that must
//! share one command structure ([`fit_compatible`]). Its work is bounded (a bisection per
//! cubic). Measured by `eval curves` beside kurbo's optimising fitter run frame by frame, it
//! writes 0.7-1.1 times kurbo's bytes while sharing one structure across frames, and kurbo's
//! fitter can take seconds on a frame whose vertices nearly double back.

mod compatible;
mod frame;
mod run;

pub use compatible::{fit_compatible, fit_compatible_contours};
pub use frame::{distinct_vertices, fit_into, fit_polyline};

/// A frame vertex whose edges turn by more than this (radians, 25°) is a corner: the fit
/// starts and ends a curve there. Frames of smooth outlines turn by a few degrees a vertex
/// at the default sampling density.
pub const CORNER_TURN: f64 = 25.0 * std::f64::consts::PI / 180.0;

#[cfg(test)]
mod tests {
    use super::compatible::{binary_exponent, scale_pow2};
    use super::*;
    use kurbo::{BezPath, ParamCurve, ParamCurveNearest, PathEl, Point, Shape};

    fn circle(n: usize, r: f64) -> Vec<Point> {
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                Point::new(r * a.cos(), r * a.sin())
            })
            .collect()
    }

    #[test]
    fn a_square_keeps_its_corners_and_straight_sides() {
        let mut pts = Vec::new();
        let c = [
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Point::new(10.0, 10.0),
            Point::new(0.0, 10.0),
        ];
        for k in 0..4 {
            for j in 0..20 {
                pts.push(c[k].lerp(c[(k + 1) % 4], j as f64 / 20.0));
            }
        }
        let path = fit_polyline(&pts, true, 1e-3);
        // Every corner is an on-curve point of the path.
        let ends: Vec<Point> = path.segments().map(|s| s.end()).collect();
        for q in c {
            assert!(ends.iter().any(|e| e.distance(q) < 1e-9), "{q:?} {ends:?}");
        }
        for seg in path.segments() {
            for k in 0..=8 {
                let p = seg.eval(k as f64 / 8.0);
                let off = [p.x, 10.0 - p.x, p.y, 10.0 - p.y]
                    .into_iter()
                    .map(f64::abs)
                    .fold(f64::INFINITY, f64::min);
                assert!(off < 1e-3, "{p:?}");
            }
        }
        assert!((path.area().abs() - 100.0).abs() < 0.05);
    }

    #[test]
    fn an_open_arc_starts_and_ends_at_its_ends() {
        let arc: Vec<Point> = circle(200, 30.0).into_iter().take(60).collect();
        let path = fit_polyline(&arc, false, 1e-3);
        let segs: Vec<_> = path.segments().collect();
        assert!(segs.len() <= 4, "{}", segs.len());
        assert_eq!(segs[0].start(), arc[0]);
        assert_eq!(segs[segs.len() - 1].end(), arc[59]);
        for seg in &segs {
            let r = seg.eval(0.5).to_vec2().hypot();
            assert!(
                (r - 30.0).abs() < 2e-3,
                "radius {r} of {} segments",
                segs.len()
            );
        }
    }

    #[test]
    fn degenerate_input_gives_a_degenerate_subpath() {
        let p = Point::new(1.0, 2.0);
        let path = fit_polyline(&[p, p, p], true, 0.1);
        assert_eq!(path.elements(), &[PathEl::MoveTo(p), PathEl::ClosePath]);
        assert!(fit_polyline(&[], true, 0.1).elements().is_empty());
        let line = fit_polyline(&[p, Point::new(3.0, 2.0)], false, f64::NAN);
        assert_eq!(line.elements().len(), 2);
    }

    #[test]
    fn fits_far_from_unit_scale_are_the_unit_fit_scaled_exactly() {
        // The fit scales with its input: at 2^±600 (where squares of coordinates overflow or
        // underflow) it is the fit at unit scale with every point scaled by the same power of
        // two, bit for bit.
        let wavy: Vec<Point> = (0..300)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 300.0;
                let r = 1.0 + 0.2 * (5.0 * a).sin();
                Point::new(r * a.cos(), r * a.sin())
            })
            .collect();
        let square =
            [(0.0, 0.0), (1.5, 0.0), (1.5, 1.5), (0.0, 1.5)].map(|(x, y)| Point::new(x, y));
        for closed in [true, false] {
            let frames = vec![
                wavy.clone(),
                wavy.iter().map(|p| Point::new(p.x * 1.3, p.y)).collect(),
            ];
            let unit = fit_compatible(&frames, closed, 1e-3);
            for e in [600, -600, 1000, -1060] {
                let s = |p: Point| Point::new(scale_pow2(p.x, e), scale_pow2(p.y, e));
                let big: Vec<Vec<Point>> = frames
                    .iter()
                    .map(|f| f.iter().map(|&p| s(p)).collect())
                    .collect();
                let fitted = fit_compatible(&big, closed, scale_pow2(1e-3, e));
                assert_eq!(fitted.len(), unit.len());
                for (f, u) in fitted.iter().zip(&unit) {
                    assert!(f.is_finite(), "{e}");
                    if e > -1000 {
                        let want: Vec<PathEl> = u
                            .elements()
                            .iter()
                            .map(|&el| match el {
                                PathEl::MoveTo(p) => PathEl::MoveTo(s(p)),
                                PathEl::LineTo(p) => PathEl::LineTo(s(p)),
                                PathEl::CurveTo(a, b, c) => PathEl::CurveTo(s(a), s(b), s(c)),
                                other => other,
                            })
                            .collect();
                        assert_eq!(f.elements(), &want[..], "{e} {closed}");
                    } else {
                        // Near the smallest doubles, points are rounded to subnormals: the
                        // same structure, the control points near the scaled ones.
                        assert_eq!(f.elements().len(), u.elements().len(), "{e}");
                    }
                }
            }
            let polyline = fit_polyline(
                &square.map(|p| (p.to_vec2() * 1e300).to_point()),
                closed,
                1e290,
            );
            assert!(polyline.is_finite());
            assert_eq!(polyline.elements()[0], PathEl::MoveTo(Point::ZERO));
        }
        assert_eq!(binary_exponent(1.0), 0);
        assert_eq!(binary_exponent(f64::MAX), 1023);
        assert_eq!(binary_exponent(f64::MIN_POSITIVE), -1022);
        assert_eq!(binary_exponent(f64::from_bits(1)), -1074);
        assert_eq!(binary_exponent(f64::from_bits(3)), -1073);
        assert_eq!(scale_pow2(f64::from_bits(1), 1074), 1.0);
        assert_eq!(scale_pow2(1.0, 1023), f64::MAX / (2.0 - f64::EPSILON));
    }

    #[test]
    fn compatible_fits_of_tiny_and_collapsing_contours_keep_one_structure() {
        let kinds = |p: &BezPath| -> Vec<std::mem::Discriminant<PathEl>> {
            p.elements().iter().map(std::mem::discriminant).collect()
        };
        let (a, b) = (Point::new(0.0, 0.0), Point::new(3.0, 1.0));
        for closed in [false, true] {
            for frames in [
                vec![vec![a, b], vec![a, a]],
                vec![vec![a], vec![b]],
                vec![vec![a, b, Point::new(1.0, 5.0)], vec![b, b, b]],
                vec![circle(40, 2.0), vec![a; 40]],
            ] {
                let paths = fit_compatible(&frames, closed, 1e-3);
                assert_eq!(paths.len(), frames.len());
                for p in &paths {
                    assert_eq!(kinds(p), kinds(&paths[0]), "{frames:?}");
                    assert!(p.is_finite());
                }
            }
        }
    }

    #[test]
    fn the_fit_keeps_within_the_tolerance_of_the_points() {
        let pts = circle(300, 100.0);
        for tol in [1.0, 0.1, 0.001] {
            let path = fit_polyline(&pts, true, tol);
            for q in &pts {
                let d = path
                    .segments()
                    .map(|s| s.nearest(*q, 1e-9).distance_sq)
                    .fold(f64::INFINITY, f64::min)
                    .sqrt();
                assert!(d <= tol * 1.05 + 1e-9, "{tol}: {d}");
            }
        }
    }
}

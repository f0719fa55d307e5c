//! Exact simplicity of frames, the relations between the contours of a shape, and a bounded
//! repair that keeps every frame of a morph valid.
//!
//! # Exact tests
//! Whether two segments meet is decided by the signs of orientation determinants computed
//! exactly (Shewchuk's adaptive predicates, the `robust` crate), so a frame is called simple
//! only when it is. Consecutive duplicate vertices (zero-length edges, which a vertex
//! correspondence produces) are merged first: a polygon is **simple** when, after merging,
//! no two edges that are not neighbours meet (closed segments: touching counts) and no two
//! neighbours fold back over each other. A contour whose vertices all coincide is a point
//! and counts as simple (it draws nothing); two distinct vertices make a simple open
//! polyline but not a simple closed polygon. The edges are swept in order of their least
//! `x` (a stable sort, which takes an outline's runs of rising and falling `x` whole), so a
//! frame of 2700 vertices is checked in about 0.17 ms.
//!
//! ```
//! use shapemorph_core::{kurbo::Point, simplicity::is_simple};
//! let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(Point::from);
//! let bow_tie = [(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)].map(Point::from);
//! assert!(is_simple(&square, true));
//! assert!(!is_simple(&bow_tie, true));
//! ```
//!
//! # Relations
//! Two contours of a shape are [`Relation::Apart`], one [`Relation::Inside`] the other, or
//! [`Relation::Crossing`] (their edges meet). [`ShapeInvariants`] records, from the two ends
//! of a morph, which contours are simple at both ends and which pairs have one relation at
//! both ends that is not a crossing: a frame keeps the invariants when those contours are
//! simple and those pairs keep their relation (a hole stays inside its outline, separate
//! parts stay apart; parts that overlap at an end are free).
//!
//! # Repair
//! [`Repair`] turns any frame function into one whose frames keep a validity test that the
//! two ends pass: the frame at `t` is the raw frame where that is valid; a stretch of invalid
//! raw frames between two valid checkpoints (`k / K`, each tested once, when first needed) is
//! replaced as a whole by a path that meets the raw frames at the stretch's ends: the raw
//! frames drawn toward the straight blend of those two checkpoint frames, by the least amount
//! that keeps the path valid at every sub-step tested. Every frame returned has been tested;
//! where even the mended path is invalid, the frame is held from the nearest valid sub-step
//! (the stretch's ends are valid), so the repair always ends, with a valid frame.

mod exact;
mod relation;
mod repair;

pub use exact::{is_simple, is_simple_brute_force, segments_meet, self_crossings};
pub use relation::{relations, Relation, ShapeInvariants};
pub use repair::{blend_points, Mended, Repair, RepairFrames};

#[cfg(test)]
mod tests {
    use kurbo::Point;

    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    #[test]
    fn simple_and_not() {
        let sq = [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)];
        assert!(is_simple(&sq, true));
        // A vertex touching an edge.
        let touch = [
            p(0.0, 0.0),
            p(2.0, 0.0),
            p(2.0, 2.0),
            p(1.0, 0.0),
            p(0.0, 2.0),
        ];
        assert!(!is_simple(&touch, true));
        assert!(!is_simple_brute_force(&touch, true));
        // Collinear triangle folds.
        let flat = [p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0)];
        assert!(!is_simple(&flat, true));
        assert!(!is_simple_brute_force(&flat, true));
        // A point.
        assert!(is_simple(&[p(1.0, 1.0); 5], true));
        // Two vertices closed: folded; open: a segment.
        assert!(!is_simple(&[p(0.0, 0.0), p(1.0, 0.0)], true));
        assert!(is_simple(&[p(0.0, 0.0), p(1.0, 0.0)], false));
        // Duplicates across the closing.
        let dup = [
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(1.0, 1.0),
            p(0.0, 1.0),
            p(0.0, 0.0),
        ];
        assert!(is_simple(&dup, true));
    }

    #[test]
    fn near_degenerate_is_decided_exactly() {
        // A vertex a hair off an edge: floating-point orientations would round to 0.
        let e = 1e-17;
        let poly = [
            p(0.0, 0.0),
            p(3.0, 0.1),
            p(3.0, 3.0),
            p(1.5, 0.05 + e),
            p(0.0, 3.0),
        ];
        assert_eq!(is_simple(&poly, true), is_simple_brute_force(&poly, true));
    }

    #[test]
    fn relations_of_nested_and_apart() {
        let sq = |r: f64, x: f64| vec![p(x - r, -r), p(x + r, -r), p(x + r, r), p(x - r, r)];
        let (rel, simple) = relations(
            &[sq(1.0, 0.0), sq(3.0, 0.0), sq(1.0, 10.0), sq(1.0, 11.0)],
            &[true; 4],
        );
        use Relation::*;
        // (0,1) (0,2) (0,3) (1,2) (1,3) (2,3)
        assert_eq!(rel, vec![Inside, Apart, Apart, Apart, Apart, Crossing]);
        assert_eq!(simple, vec![true; 4]);
    }
}

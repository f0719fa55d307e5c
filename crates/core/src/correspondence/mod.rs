//! From feature pairs to a vertex correspondence (paper §4): one-to-one pairs, then the
//! proportional-length principle between consecutive pairs.

use kurbo::Point;
use serde::{Deserialize, Serialize};

use crate::error::{check_range_open_low, SpecError};
use crate::stage::FeaturePair;

mod arcs;
mod build;
mod pairs;
mod simplify;

pub(crate) use arcs::outline_vertices;
pub use build::correspond;
pub use pairs::one_to_one;

/// Parameters of the vertex correspondence (the `[correspondence]` section of a spec).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CorrespondenceParams {
    /// Longest piece of a curve segment between two output vertices, as a fraction of the
    /// perimeter (default 1/256). Polygon edges are never subdivided: their vertices are
    /// reproduced exactly.
    pub curve_resolution: f64,
    /// When above 0, the vertex density on curves is set by this tolerance in input units
    /// instead: each curve segment is cut into equal arc-length pieces whose chords keep
    /// within it of the curve (from the segment's largest curvature `κ`, pieces no longer
    /// than `√(8 · tolerance / κ)`), and never shorter than 1e-6 of the perimeter (default
    /// 0: `curve_resolution` decides).
    pub curve_tolerance: f64,
    /// Above this many vertices (default 16384; 0: never) the correspondence keeps only the
    /// vertices that matter: the feature pairs' vertices, and of the others those that
    /// Douglas-Peucker, run on the source and the target together, needs to keep both
    /// polygons within `simplify_tolerance` of their full versions. A traced outline of
    /// hundreds of thousands of vertices then morphs with frames of a few thousand.
    pub simplify_above: usize,
    /// The tolerance of that simplification, a fraction of each shape's bounding-box
    /// diagonal (default 1e-4, a tenth of the default curve-drawing tolerance).
    pub simplify_tolerance: f64,
}

impl Default for CorrespondenceParams {
    fn default() -> Self {
        CorrespondenceParams {
            curve_resolution: 1.0 / 256.0,
            curve_tolerance: 0.0,
            simplify_above: 16384,
            simplify_tolerance: 1e-4,
        }
    }
}

impl CorrespondenceParams {
    /// Checks the parameters; the error names the field.
    pub fn validate(&self) -> Result<(), SpecError> {
        check_range_open_low("curve_resolution", self.curve_resolution, 1e-6, 0.5)?;
        crate::error::check_range("curve_tolerance", self.curve_tolerance, 0.0, f64::MAX)?;
        check_range_open_low("simplify_tolerance", self.simplify_tolerance, 0.0, 0.1)
    }
}

/// Two polygons with vertex `i` of one corresponding to vertex `i` of the other.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Correspondence {
    /// Source polygon, in the source's input coordinates.
    pub source: Vec<Point>,
    /// Target polygon, in the target's input coordinates.
    pub target: Vec<Point>,
    /// Each source vertex's arc-length fraction in the source input's own terms.
    pub source_s: Vec<f64>,
    /// Each target vertex's arc-length fraction in the target input's own terms.
    pub target_s: Vec<f64>,
    /// Whether both are closed.
    pub closed: bool,
    /// The one-to-one feature pairs the correspondence was built from, in path order.
    pub pairs: Vec<FeaturePair>,
}

impl Correspondence {
    /// The same closed correspondence with its vertices turned so that vertex 0 is the one
    /// at the source's own start point (the least `source_s`), so that every frame starts
    /// where the source does; an open one unchanged (its vertex 0 is an end).
    #[must_use]
    pub fn starting_at_source_start(mut self) -> Correspondence {
        if !self.closed || self.source.is_empty() {
            return self;
        }
        let k = (0..self.source_s.len())
            .min_by(|&a, &b| self.source_s[a].total_cmp(&self.source_s[b]))
            .unwrap_or(0);
        if k > 0 && self.source_s.len() == self.source.len() {
            self.source.rotate_left(k);
            self.target.rotate_left(k);
            self.source_s.rotate_left(k);
            if self.target_s.len() == self.source.len() {
                self.target_s.rotate_left(k);
            }
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contour::Contour;

    fn pair(source: usize, target: usize, cost: f64) -> FeaturePair {
        FeaturePair {
            source,
            target,
            cost,
        }
    }

    fn square(size: f64) -> Vec<Point> {
        vec![
            Point::new(0.0, 0.0),
            Point::new(size, 0.0),
            Point::new(size, size),
            Point::new(0.0, size),
        ]
    }

    #[test]
    fn polygon_vertices_reproduced_and_proportional() {
        // Square against a rectangle with an extra vertex on one edge; corners paired.
        let s = Contour::polygon(&square(1.0)).unwrap();
        let t_pts = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(4.0, 0.0),
            Point::new(4.0, 2.0),
            Point::new(0.0, 2.0),
        ];
        let t = Contour::polygon(&t_pts).unwrap();
        let su = [0.0, 0.25, 0.5, 0.75];
        let tu = [0.0, 4.0 / 12.0, 6.0 / 12.0, 10.0 / 12.0];
        let pairs = [
            pair(0, 0, 0.0),
            pair(1, 1, 0.0),
            pair(2, 2, 0.0),
            pair(3, 3, 0.0),
        ];
        let c = correspond(
            &s,
            &t,
            &su,
            &tu,
            &pairs,
            false,
            &CorrespondenceParams::default(),
        )
        .unwrap();
        assert_eq!(c.source.len(), 5);
        assert_eq!(c.target.len(), 5);
        for p in square(1.0) {
            assert!(c.source.contains(&p));
        }
        for p in t_pts {
            assert!(c.target.contains(&p));
        }
        // The target's extra vertex at a quarter of its first edge sits on the source's first
        // edge at a quarter too.
        let k = c
            .target
            .iter()
            .position(|p| *p == Point::new(1.0, 0.0))
            .unwrap();
        assert!((c.source[k] - Point::new(0.25, 0.0)).hypot() < 1e-12);
    }

    #[test]
    fn clockwise_source_reported_in_its_own_direction() {
        let mut cw = square(1.0);
        cw.reverse();
        let s = Contour::polygon(&cw).unwrap();
        let t = Contour::polygon(&square(2.0)).unwrap();
        let su = [0.0];
        let tu = [0.0];
        let c = correspond(
            &s,
            &t,
            &su,
            &tu,
            &[pair(0, 0, 0.0)],
            false,
            &CorrespondenceParams::default(),
        )
        .unwrap();
        assert_eq!(c.source, cw);
        for w in c.source_s.windows(2) {
            assert!(w[1] > w[0]);
        }
    }

    #[test]
    fn open_reversed_target() {
        let s = Contour::polyline(&[Point::new(0.0, 0.0), Point::new(2.0, 0.0)]).unwrap();
        let t = Contour::polyline(&[
            Point::new(0.0, 5.0),
            Point::new(0.0, 1.0),
            Point::new(0.0, 0.0),
        ])
        .unwrap();
        let c = correspond(
            &s,
            &t,
            &[0.0, 1.0],
            &[0.0, 1.0],
            &[pair(0, 1, 0.0), pair(1, 0, 0.0)],
            true,
            &CorrespondenceParams::default(),
        )
        .unwrap();
        assert_eq!(
            c.target,
            vec![
                Point::new(0.0, 0.0),
                Point::new(0.0, 1.0),
                Point::new(0.0, 5.0)
            ]
        );
        assert_eq!(c.source[0], Point::new(0.0, 0.0));
        assert!((c.source[1] - Point::new(0.4, 0.0)).hypot() < 1e-12);
        assert_eq!(c.source[2], Point::new(2.0, 0.0));
    }
}

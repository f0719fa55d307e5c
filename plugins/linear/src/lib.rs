//! `"linear"`: the per-vertex linear blend `(1 - t) A_i + t B_i`, the interpolation today's
//! morphing tools use. It shrinks shapes that rotate: the intrinsic interpolator does not.

use kurbo::Point;
use serde::{Deserialize, Serialize};
use shapemorph_core::{Error, Interpolation, PathInterpolator};

/// Per-vertex linear interpolation.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Linear {}

shapemorph_core::register_stage!(
    Interpolator,
    "linear",
    "per-vertex linear blend (the usual baseline)"
);

#[typetag::serde(name = "linear")]
impl PathInterpolator for Linear {
    fn prepare(
        &self,
        source: &[Point],
        target: &[Point],
        closed: bool,
    ) -> Result<Box<dyn Interpolation>, Error> {
        Ok(Box::new(LinearInterpolation::new(source, target, closed)?))
    }
}

/// A prepared linear interpolation.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearInterpolation {
    source: Vec<Point>,
    target: Vec<Point>,
}

impl LinearInterpolation {
    /// Checks the polygons are compatible and keeps them.
    pub fn new(source: &[Point], target: &[Point], closed: bool) -> Result<Self, Error> {
        let min = if closed { 3 } else { 2 };
        if source.len() != target.len() || source.len() < min {
            return Err(Error::Stage {
                stage: "linear".into(),
                message: format!(
                    "needs two polygons of the same vertex count (at least {min}), got {} and {}",
                    source.len(),
                    target.len()
                ),
            });
        }
        Ok(LinearInterpolation {
            source: source.to_vec(),
            target: target.to_vec(),
        })
    }
}

impl Interpolation for LinearInterpolation {
    fn vertex_count(&self) -> usize {
        self.source.len()
    }

    fn frame_into(&self, t: f64, out: &mut Vec<Point>) {
        out.clear();
        // Exact at both ends: lerp(a, b, 1) may round away from b.
        if t == 1.0 {
            out.extend_from_slice(&self.target);
            return;
        }
        out.extend(
            self.source
                .iter()
                .zip(&self.target)
                .map(|(a, b)| a.lerp(*b, t)),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_and_midpoint() {
        let a = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(0.0, 1.0),
        ];
        let b = [
            Point::new(2.0, 0.0),
            Point::new(3.0, 0.0),
            Point::new(2.0, 3.0),
        ];
        let i = Linear::default().prepare(&a, &b, true).unwrap();
        let mut out = Vec::new();
        i.frame_into(0.0, &mut out);
        assert_eq!(out, a);
        i.frame_into(1.0, &mut out);
        assert_eq!(out, b);
        i.frame_into(0.5, &mut out);
        assert_eq!(out[2], Point::new(1.0, 2.0));
    }

    #[test]
    fn mismatched_lengths_are_an_error() {
        let a = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(0.0, 1.0),
        ];
        let e = Linear::default().prepare(&a, &a[..2], true).unwrap_err();
        assert!(e.to_string().contains("same vertex count"), "{e}");
    }
}

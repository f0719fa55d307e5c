//! Shared by the fuzz targets: the bounded morph every target ends in.
//!
//! Bounds (so one input cannot hang the fuzzer): inputs over `MAX_INPUT` bytes are skipped,
//! contours over `MAX_SEGMENTS` segments are not morphed, specs over `MAX_SAMPLES` samples are
//! not morphed, nor contours with more than `MAX_FEATURES` features. Past these the engine's own cost grows (see tests/hardening.rs and the
//! hardening report), which is not what the fuzzer looks for.

#![allow(dead_code)]

use shapemorph::kurbo::Point;
use shapemorph::{fixtures, Contour, Pipeline};

pub const MAX_INPUT: usize = 64 * 1024;
pub const MAX_SEGMENTS: usize = 2_000;
pub const MAX_SAMPLES: usize = 2_048;
pub const MAX_FEATURES: usize = 128;

/// A fixed partner of the same kind as `c`.
pub fn partner(closed: bool) -> Contour {
    if closed {
        Contour::polygon(&fixtures::star(5, 50.0, 20.0)).expect("fixture")
    } else {
        Contour::polyline(&[
            Point::new(0.0, 0.0),
            Point::new(40.0, 10.0),
            Point::new(60.0, -20.0),
            Point::new(100.0, 0.0),
        ])
        .expect("fixture")
    }
}

/// Morphs `c` with its partner both ways under `pipeline`; on success the frames must be
/// finite, frame(0) and frame(1) the correspondence's polygons, and the same morph twice the
/// same frames. Errors are fine (they are reported, not panics).
pub fn morph_checked(pipeline: &Pipeline, c: &Contour) {
    if c.segments().len() > MAX_SEGMENTS {
        return;
    }
    let other = partner(c.is_closed());
    // The skip DP is O(C m n^2) in features over every cyclic start (and the cost tables are
    // dense m x n): a spec that makes every sample a feature takes half a minute per morph in
    // release. Not what the fuzzer looks for (reported as a limit to set in skip-dp).
    let (Ok(x), Ok(y)) = (pipeline.analyze(c), pipeline.analyze(&other)) else {
        return;
    };
    if x.features.len().max(y.features.len()) > MAX_FEATURES {
        return;
    }
    for (a, b) in [(c, &other), (&other, c)] {
        let Ok(m) = pipeline.morph(a, b) else {
            continue;
        };
        let corr = m.correspondence();
        assert_eq!(m.frame(0.0), corr.source, "frame(0) is not the source");
        assert_eq!(m.frame(1.0), corr.target, "frame(1) is not the target");
        let half = m.frame(0.5);
        assert_eq!(half.len(), m.vertex_count());
        assert!(
            half.iter().all(|p| p.x.is_finite() && p.y.is_finite()),
            "frame(0.5) has a non-finite point"
        );
        let again = pipeline.morph(a, b).expect("the same morph succeeded once");
        assert_eq!(again.frame(0.5), half, "not deterministic");
    }
}

//! Shared by the fuzz targets: the bounded morph every target ends in.
//!
//! Bounds (so one input cannot hang the fuzzer): inputs over `MAX_INPUT` bytes are skipped,
//! contours over `MAX_SEGMENTS` segments are not morphed, specs over `MAX_SAMPLES` samples are
//! not morphed, nor contours with more than `MAX_FEATURES` features. Past these the engine's own cost grows (see tests/hardening.rs and the
//! hardening report), which is not what the fuzzer looks for.

#![allow(dead_code)]

use shapemorph::kurbo::{BezPath, PathEl, Point, Shape as _};
use shapemorph_fixtures as fixtures;
use shapemorph::{Contour, Pipeline, Shape};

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

/// At most this many contours in a fuzzed shape (the assigner's work grows with their product).
pub const MAX_CONTOURS: usize = 24;

/// A fixed shape of several contours: a "B" (an outline and two holes) beside an open stroke.
pub fn partner_shape() -> Shape {
    let mut contours: Vec<Contour> = fixtures::letter_b()
        .iter()
        .map(|p| Contour::polygon(p).expect("fixture"))
        .collect();
    contours.push(partner(false));
    Shape::from_contours(contours).expect("fixture")
}

/// Morphs `s` with the fixed shape both ways under `pipeline`; on success the matching alone
/// ([`Pipeline::match_shapes`]) is the morph's, every frame has the
/// same contours with the same vertex counts, all finite, contour by contour equal to the
/// inputs' at `t = 0` and `t = 1` where paired, and the same morph twice gives the same frame.
pub fn shape_morph_checked(pipeline: &Pipeline, s: &Shape) {
    if s.len() > MAX_CONTOURS
        || s.contours()
            .iter()
            .map(|c| c.segments().len())
            .sum::<usize>()
            > MAX_SEGMENTS
    {
        return;
    }
    let Ok(a) = pipeline.analyze_shape(s) else {
        return;
    };
    if a.contours().iter().any(|c| c.features.len() > MAX_FEATURES) {
        return;
    }
    let other = partner_shape();
    for (x, y) in [(s, &other), (&other, s)] {
        let Ok(m) = pipeline.morph_shapes(x, y) else {
            continue;
        };
        // The matching alone is the morph's.
        let matched = pipeline
            .match_shapes(x, y)
            .expect("the morph succeeded, so its matching does");
        assert_eq!(matched.pairs(), m.pairs(), "contour pairs of the matching alone");
        for k in 0..m.contour_count() {
            let want = m.morph(k).map(|p| (p.matching(), &p.correspondence().pairs));
            let got = matched.matching(k).map(|c| (&c.matching, &c.pairs));
            assert_eq!(got, want, "matching alone of contour pair {k}");
        }
        let counts = m.vertex_counts();
        assert_eq!(counts.len(), m.contour_count());
        for t in [0.0, 0.37, 0.5, 1.0] {
            let f = m.frame(t);
            let got: Vec<usize> = f.iter().map(Vec::len).collect();
            assert_eq!(got, counts, "vertex counts change at t = {t}");
            assert!(
                f.iter()
                    .flatten()
                    .all(|p| p.x.is_finite() && p.y.is_finite()),
                "frame({t}) has a non-finite point"
            );
        }
        let (f0, f1) = (m.frame(0.0), m.frame(1.0));
        for k in 0..m.contour_count() {
            if let Some(pm) = m.morph(k) {
                assert_eq!(f0[k], pm.correspondence().source, "frame(0) contour {k}");
                assert_eq!(f1[k], pm.correspondence().target, "frame(1) contour {k}");
            }
        }
        let again = pipeline
            .morph_shapes(x, y)
            .expect("the same morph succeeded once");
        assert_eq!(again.frame(0.5), m.frame(0.5), "not deterministic");
        // Curve frames: finite, one command structure across frames, a subpath a contour.
        let b = m.frame_path(0.5).bounding_box();
        let tol = 1e-3 * b.width().hypot(b.height());
        let curves = m.frames_bezpath(&[0.0, 0.5, 1.0], tol);
        let kinds = |p: &BezPath| -> Vec<std::mem::Discriminant<PathEl>> {
            p.elements().iter().map(std::mem::discriminant).collect()
        };
        for (c, p) in curves.iter().zip([0.0, 0.5, 1.0]) {
            assert_eq!(
                kinds(c),
                kinds(&curves[0]),
                "curve structure changes at t = {p}"
            );
            assert!(c.is_finite(), "curve frame {p} is not finite");
        }
        assert!(
            m.frame_bezpath(0.5, tol).is_finite(),
            "frame_bezpath(0.5) is not finite"
        );
    }
}

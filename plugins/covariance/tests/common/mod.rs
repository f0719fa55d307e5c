//! Helpers shared by the covariance tests.
#![allow(dead_code)]

use shapemorph_core::kurbo::{BezPath, Point};
use shapemorph_core::{Contour, Feature, FeatureKind, SampledContour, SamplingParams};
use shapemorph_covariance::{CovarianceDescriptor, FeatureRow};

/// A polygon (`closed`) or polyline sampled with `samples` uniform samples.
pub fn sampled_points(points: &[Point], closed: bool, samples: usize) -> SampledContour {
    let c = Contour::from_points(points, closed).expect("valid contour");
    SampledContour::new(&c, &SamplingParams { samples }).expect("sampled")
}

/// A path sampled with `samples` uniform samples.
pub fn sampled_path(path: &BezPath, samples: usize) -> SampledContour {
    let c = Contour::from_bezpath(path).expect("valid contour");
    SampledContour::new(&c, &SamplingParams { samples }).expect("sampled")
}

/// Features at the given sample indices (sorted, deduplicated).
pub fn features(indices: &[usize]) -> Vec<Feature> {
    let mut v = indices.to_vec();
    v.sort_unstable();
    v.dedup();
    v.into_iter()
        .map(|index| Feature {
            index,
            kind: FeatureKind::Corner,
            strength: 0.0,
        })
        .collect()
}

/// The sample whose input position is `p` (an inserted point: polygon vertex or curve join).
pub fn sample_at(c: &SampledContour, p: Point) -> usize {
    let (k, d) = (0..c.len())
        .map(|k| (k, (c.input_point(k) - p).hypot()))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("samples");
    let scale = c.frame().scale;
    assert!(d <= 1e-9 * scale, "no sample at {p:?} (nearest {d})");
    assert!(
        c.samples()[k].kind.is_inserted(),
        "sample at {p:?} is not inserted"
    );
    k
}

/// Describes `c` with features at the samples at the input positions `points`, and returns the
/// rows in the order of `points`.
pub fn rows_at(d: &CovarianceDescriptor, c: &SampledContour, points: &[Point]) -> Vec<FeatureRow> {
    let idx: Vec<usize> = points.iter().map(|p| sample_at(c, *p)).collect();
    let feats = features(&idx);
    assert_eq!(feats.len(), points.len(), "two points on one sample");
    let rows = d.feature_rows(c, &feats).expect("described");
    idx.iter()
        .map(|k| rows[feats.iter().position(|f| f.index == *k).unwrap()])
        .collect()
}

/// The largest absolute difference between two rows' values.
pub fn row_diff(a: &FeatureRow, b: &FeatureRow) -> f64 {
    a.to_vec()
        .iter()
        .zip(b.to_vec())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Asserts two lists of rows agree within `tol`.
pub fn assert_rows_close(a: &[FeatureRow], b: &[FeatureRow], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: row counts");
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        let d = row_diff(x, y);
        assert!(d <= tol, "{what}: row {k} differs by {d}:\n{x:?}\n{y:?}");
    }
}

/// The start points of a path's segments (its joins; polygon vertices for a polygon).
pub fn joins(path: &BezPath) -> Vec<Point> {
    use shapemorph_core::kurbo::ParamCurve;
    path.segments().map(|s| s.start()).collect()
}

/// The descriptor on the raw samples (no smoothing): the closed forms are about it.
pub fn raw() -> CovarianceDescriptor {
    CovarianceDescriptor {
        smoothing: 0.0,
        ..CovarianceDescriptor::default()
    }
}

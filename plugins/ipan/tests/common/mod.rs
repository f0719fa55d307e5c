//! Helpers shared by the integration tests.
#![allow(dead_code)]

use kurbo::{BezPath, ParamCurve, PathSeg, Point};
use shapemorph_core::{
    Contour, Feature, FeatureDetector, FeatureKind, SampledContour, SamplingParams,
};
use shapemorph_fixtures as fixtures;
use shapemorph_ipan::Ipan;

/// Samples a path with `samples` uniform samples (the defaults otherwise).
pub fn sampled(path: &BezPath, samples: usize) -> SampledContour {
    SampledContour::new(
        &Contour::from_bezpath(path).unwrap(),
        &SamplingParams { samples },
    )
    .unwrap()
}

/// The default detector's features.
pub fn detect(path: &BezPath, samples: usize) -> (SampledContour, Vec<Feature>) {
    let s = sampled(path, samples);
    let f = Ipan::default().detect(&s).unwrap();
    check_well_formed(&s, &f);
    (s, f)
}

/// What the pipeline checks: ascending, in range, ends of open contours included.
pub fn check_well_formed(s: &SampledContour, f: &[Feature]) {
    assert!(!f.is_empty());
    for w in f.windows(2) {
        assert!(w[0].index < w[1].index, "not ascending: {f:?}");
    }
    assert!(f.iter().all(|x| x.index < s.len()));
    if !s.is_closed() {
        assert_eq!(f[0].index, 0);
        assert_eq!(f[f.len() - 1].index, s.len() - 1);
        assert_eq!(f[0].kind, FeatureKind::Endpoint);
        assert_eq!(f[f.len() - 1].kind, FeatureKind::Endpoint);
    }
}

/// Features as (input fraction, kind), sorted by fraction.
pub fn fractions(s: &SampledContour, f: &[Feature]) -> Vec<(f64, FeatureKind)> {
    let mut v: Vec<(f64, FeatureKind)> = f
        .iter()
        .map(|x| (s.input_fraction(x.index), x.kind))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

/// Cyclic distance between two fractions.
pub fn cyc(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(1.0);
    d.min(1.0 - d)
}

/// Whether two sets of fractions match one to one within `tol` (cyclically when `closed`):
/// same count, and the i-th of one matches the i-th of the other after the best cyclic
/// alignment. Returns a description of the mismatch.
pub fn match_sets(a: &[f64], b: &[f64], tol: f64, closed: bool) -> Result<(), String> {
    let mut a = a.to_vec();
    let mut b = b.to_vec();
    let norm = |x: f64| if closed { x.rem_euclid(1.0) } else { x };
    a.iter_mut().for_each(|x| *x = norm(*x));
    b.iter_mut().for_each(|x| *x = norm(*x));
    a.sort_by(f64::total_cmp);
    b.sort_by(f64::total_cmp);
    if a.len() != b.len() {
        return Err(format!(
            "{} vs {} features: {a:?} vs {b:?}",
            a.len(),
            b.len()
        ));
    }
    let n = a.len();
    let shifts = if closed { n } else { 1 };
    let dist = |x: f64, y: f64| if closed { cyc(x, y) } else { (x - y).abs() };
    for sh in 0..shifts {
        let worst = (0..n)
            .map(|i| dist(a[i], b[(i + sh) % n]))
            .fold(0.0, f64::max);
        if worst <= tol {
            return Ok(());
        }
    }
    Err(format!("no alignment within {tol}: {a:?} vs {b:?}"))
}

/// The segments of a closed path (as kurbo sees them, closing line included).
pub fn segments(path: &BezPath) -> Vec<PathSeg> {
    path.segments().collect()
}

/// A closed path from segments.
pub fn from_segments(segs: &[PathSeg]) -> BezPath {
    let mut p = BezPath::new();
    p.move_to(segs[0].start());
    for s in segs {
        match *s {
            PathSeg::Line(l) => p.line_to(l.p1),
            PathSeg::Quad(q) => p.quad_to(q.p1, q.p2),
            PathSeg::Cubic(c) => p.curve_to(c.p1, c.p2, c.p3),
        }
    }
    p.close_path();
    p
}

/// Arc length of each segment.
pub fn seg_lengths(segs: &[PathSeg]) -> Vec<f64> {
    use kurbo::ParamCurveArclen;
    segs.iter().map(|s| s.arclen(1e-12)).collect()
}

/// The same closed path started at segment `k`, and the input fraction of its new start.
pub fn rotate_start(path: &BezPath, k: usize) -> (BezPath, f64) {
    let segs = segments(path);
    let lens = seg_lengths(&segs);
    let total: f64 = lens.iter().sum();
    let k = k % segs.len();
    let rotated: Vec<PathSeg> = segs[k..].iter().chain(&segs[..k]).copied().collect();
    (
        from_segments(&rotated),
        lens[..k].iter().sum::<f64>() / total,
    )
}

/// The same closed path traversed the other way (same start point).
pub fn reverse(path: &BezPath) -> BezPath {
    let segs = segments(path);
    let rev: Vec<PathSeg> = segs.iter().rev().map(|s| s.reverse()).collect();
    from_segments(&rev)
}

/// Every fixture as a closed path.
pub fn shapes() -> Vec<(String, BezPath)> {
    fixtures::all()
        .into_iter()
        .map(|(n, p)| (n.to_string(), p))
        .collect()
}

/// A closed polygon path.
pub fn poly(points: &[Point]) -> BezPath {
    fixtures::polygon_to_path(points)
}

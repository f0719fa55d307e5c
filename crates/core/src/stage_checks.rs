//! The checks of every stage's output: a stage that breaks its trait's contract (a NaN cost,
//! tables of the wrong size, features out of order, a frame of the wrong length) fails with
//! an error naming its type tag, not as a fault of shapemorph.

use kurbo::Point;

use crate::error::Error;
use crate::sampling::SampledContour;
use crate::stage::{
    Alignment, CostTables, Descriptor, Descriptors, Feature, FeatureDetector, Interpolation,
    Matcher, Matching, PathInterpolator, Tagged,
};

/// A failure of the stage `stage`.
pub(crate) fn stage_error<S: Tagged + ?Sized>(stage: &S, message: String) -> Error {
    Error::Stage {
        stage: stage.type_tag().to_owned(),
        message,
    }
}

/// What a stage call returned, with an internal error (which a stage has no business
/// returning as shapemorph's fault) reported as the stage's own failure.
pub(crate) fn by_stage<T, S: Tagged + ?Sized>(stage: &S, r: Result<T, Error>) -> Result<T, Error> {
    r.map_err(|e| match e {
        Error::Internal(m) => stage_error(stage, m),
        other => other,
    })
}

/// A detector's features: at least one, strictly ascending, on the samples, strengths that
/// are numbers, and both ends of an open contour.
pub(crate) fn check_features(
    features: &[Feature],
    sampled: &SampledContour,
    detector: &dyn FeatureDetector,
) -> Result<(), Error> {
    let n = sampled.len();
    let err = |m: String| stage_error(detector, m);
    if features.is_empty() {
        return Err(err("found no feature points".into()));
    }
    for w in features.windows(2) {
        if w[1].index <= w[0].index {
            return Err(err(format!(
                "feature indices must be strictly ascending, got {} then {}",
                w[0].index, w[1].index
            )));
        }
    }
    if let Some(f) = features.iter().find(|f| f.index >= n) {
        return Err(err(format!("feature at sample {} of {n}", f.index)));
    }
    if let Some(f) = features.iter().find(|f| f.strength.is_nan()) {
        return Err(err(format!(
            "the feature at sample {} has strength NaN",
            f.index
        )));
    }
    if !sampled.is_closed()
        && (features[0].index != 0 || features[features.len() - 1].index != n - 1)
    {
        return Err(err("an open contour's two ends must be features".into()));
    }
    Ok(())
}

/// A descriptor's rows: one per feature (`count`), each as wide as the names.
pub(crate) fn check_descriptors(
    d: &Descriptors,
    count: usize,
    descriptor: &dyn Descriptor,
    what: &str,
) -> Result<(), Error> {
    if d.len() != count {
        return Err(stage_error(
            descriptor,
            format!("{what} {} features, there are {count}", d.len()),
        ));
    }
    if let Some((k, row)) = d
        .rows
        .iter()
        .enumerate()
        .find(|(_, r)| r.len() != d.names.len())
    {
        return Err(stage_error(
            descriptor,
            format!(
                "{what} feature {k} with {} values for {} names",
                row.len(),
                d.names.len()
            ),
        ));
    }
    Ok(())
}

/// A descriptor's cost tables for `m` source and `n` target features.
pub(crate) fn check_costs(
    t: &CostTables,
    m: usize,
    n: usize,
    descriptor: &dyn Descriptor,
) -> Result<(), Error> {
    t.check()
        .map_err(|e| stage_error(descriptor, e.to_string()))?;
    let (rows, cols) = (t.discard_source.len(), t.discard_target.len());
    if (rows, cols) != (m, n) {
        return Err(stage_error(
            descriptor,
            format!("cost tables for {rows}x{cols} features, there are {m}x{n}"),
        ));
    }
    Ok(())
}

/// A matcher's answer for `ns` source and `nt` target features: at least one pair, every
/// pair and discard on a feature, costs that are numbers not below 0, and the pairs in path
/// order (ascending along both contours, cyclically for closed ones; the target descending
/// when an open one runs backwards).
pub(crate) fn check_matching(
    m: &Matching,
    ns: usize,
    nt: usize,
    closed: bool,
    matcher: &dyn Matcher,
) -> Result<(), Error> {
    let err = |message: String| stage_error(matcher, message);
    if let Some(p) = m.pairs.iter().find(|p| p.source >= ns || p.target >= nt) {
        return Err(err(format!(
            "pair ({}, {}) is out of range ({ns} source, {nt} target features)",
            p.source, p.target
        )));
    }
    if m.pairs.is_empty() {
        return Err(err("matched no feature".into()));
    }
    if let Some(p) = m.pairs.iter().find(|p| p.cost.is_nan() || p.cost < 0.0) {
        return Err(err(format!(
            "pair ({}, {}) has cost {}",
            p.source, p.target, p.cost
        )));
    }
    if m.cost.is_nan() || m.cost < 0.0 {
        return Err(err(format!("the total cost is {}", m.cost)));
    }
    for (side, list, count) in [
        ("source", &m.discarded_source, ns),
        ("target", &m.discarded_target, nt),
    ] {
        if let Some(&k) = list.iter().find(|&&k| k >= count) {
            return Err(err(format!("discarded {side} feature {k} of {count}")));
        }
    }
    let reversed = matches!(m.alignment, Alignment::Open { reversed: true });
    let source: Vec<usize> = m.pairs.iter().map(|p| p.source).collect();
    let target: Vec<usize> = m.pairs.iter().map(|p| p.target).collect();
    let ordered = |v: &[usize], down: bool| {
        let descents = v
            .windows(2)
            .filter(|w| if down { w[1] > w[0] } else { w[1] < w[0] })
            .count();
        if closed {
            // Around the contour once: at most one step back, the wrap, counting the step
            // from the last pair to the first.
            let wrap = v.len() > 1 && v[0] < v[v.len() - 1];
            descents + usize::from(wrap) <= 1
        } else {
            descents == 0
        }
    };
    if !ordered(&source, false) || !ordered(&target, reversed) {
        return Err(err(
            "the pairs are not in path order (ascending along both contours)".into(),
        ));
    }
    Ok(())
}

/// A prepared interpolation of `count` vertices: it says `count`, and its halfway frame has
/// that many points, all finite.
pub(crate) fn check_interpolation(
    interpolation: &dyn Interpolation,
    count: usize,
    interpolator: &dyn PathInterpolator,
) -> Result<(), Error> {
    let err = |message: String| stage_error(interpolator, message);
    if interpolation.vertex_count() != count {
        return Err(err(format!(
            "prepared {} vertices for a correspondence of {count}",
            interpolation.vertex_count()
        )));
    }
    let mut frame: Vec<Point> = Vec::with_capacity(count);
    interpolation.frame_into(0.5, &mut frame);
    if frame.len() != count {
        return Err(err(format!(
            "the frame at t = 0.5 has {} points, the interpolation {count} vertices",
            frame.len()
        )));
    }
    if let Some(k) = frame.iter().position(|p| !p.is_finite()) {
        return Err(err(format!(
            "vertex {k} of the frame at t = 0.5 is not finite ({:?})",
            frame[k]
        )));
    }
    Ok(())
}

//! The features do not depend on the shape's placement, start point, direction or sampling
//! density: the same input fractions within 0.5% of the perimeter.

mod common;

use common::*;
use kurbo::{Affine, BezPath};
use shapemorph_fixtures::{self as fixtures, Lcg};

const TOL: f64 = 0.005;

/// Corners whose sharpness is this close (degrees) to the threshold `180 - α_max` may come
/// and go: a threshold detector flips there, and the measured sharpness moves by up to about
/// 0.4° between 256 and 1024 samples (the smoothing's quadrature at half a sigma spacing).
const BORDERLINE_DEG: f64 = 1.0;

/// Feature fractions of `path` sampled with `samples`, without borderline corners (counted).
fn feature_fractions_counted(path: &BezPath, samples: usize, borderline: &mut usize) -> Vec<f64> {
    let (s, f) = detect(path, samples);
    let mut v = Vec::new();
    for x in &f {
        let edge = x.kind == shapemorph_core::FeatureKind::Corner
            && (x.strength.to_degrees() - 30.0).abs() < BORDERLINE_DEG;
        if edge {
            *borderline += 1;
        } else {
            v.push(s.input_fraction(x.index));
        }
    }
    v.sort_by(f64::total_cmp);
    v
}

/// Feature fractions of `path` sampled with `samples`.
fn feature_fractions(path: &BezPath, samples: usize) -> Vec<f64> {
    let (s, f) = detect(path, samples);
    fractions(&s, &f).iter().map(|x| x.0).collect()
}

/// Fixtures plus random star-shaped polygons, some with extra vertices on their edges.
fn sweep_shapes() -> Vec<(String, BezPath)> {
    let mut v = shapes();
    let mut rng = Lcg(20260501);
    for k in 0..16 {
        let n = rng.below(5, 16);
        let mut pts = fixtures::random_polygon(&mut rng, n, 100.0);
        if k % 3 == 2 {
            pts = fixtures::subdivide_edges(&pts, 2, rng.below(1, 4));
        }
        v.push((format!("random{k}"), poly(&pts)));
    }
    v
}

/// A transformed copy: what was done, the path, its sample count, and the map from a fraction
/// of the original to the copy's.
type Variant = (String, BezPath, usize, Box<dyn Fn(f64) -> f64>);

/// The transformed copies of a shape, each with how to map a fraction of the original to the
/// copy's fraction; `symmetric` ones (a circle has no distinguished point) are compared up to
/// a common rotation.
fn variants(path: &BezPath, rng: &mut Lcg) -> Vec<Variant> {
    let mut v: Vec<Variant> = Vec::new();
    for k in 0..2 {
        let t = fixtures::random_similarity(rng);
        v.push((
            format!("similarity{k}"),
            t * path.clone(),
            512,
            Box::new(|f| f),
        ));
    }
    v.push((
        "rotate 90".into(),
        Affine::rotate(std::f64::consts::FRAC_PI_2) * path.clone(),
        512,
        Box::new(|f| f),
    ));
    let nseg = segments(path).len();
    for _ in 0..2 {
        let k = rng.below(1, nseg);
        let (p, start) = rotate_start(path, k);
        v.push((
            format!("start at segment {k}"),
            p,
            512,
            Box::new(move |f| (f - start).rem_euclid(1.0)),
        ));
    }
    v.push((
        "reversed".into(),
        reverse(path),
        512,
        Box::new(|f| (1.0 - f).rem_euclid(1.0)),
    ));
    let (p, start) = rotate_start(&reverse(path), nseg / 2);
    v.push((
        "reversed, moved start, scaled".into(),
        Affine::scale(0.01) * p,
        512,
        Box::new(move |f| ((1.0 - f) - start).rem_euclid(1.0)),
    ));
    v.push(("2x samples".into(), path.clone(), 1024, Box::new(|f| f)));
    // Far more samples than the smoothing grid has points: the corners come from the grid.
    v.push(("8x samples".into(), path.clone(), 4096, Box::new(|f| f)));
    v.push(("0.5x samples".into(), path.clone(), 256, Box::new(|f| f)));
    v
}

/// Whether `a` and `b` match after some common rotation (for shapes without a distinguished
/// point).
fn match_up_to_rotation(a: &[f64], b: &[f64], tol: f64) -> Result<(), String> {
    if a.is_empty() || a.len() != b.len() {
        return Err(format!("{a:?} vs {b:?}"));
    }
    for &y in b {
        let shift = y - a[0];
        let moved: Vec<f64> = a.iter().map(|x| x + shift).collect();
        if match_sets(&moved, b, tol, true).is_ok() {
            return Ok(());
        }
    }
    Err(format!("no rotation aligns {a:?} with {b:?}"))
}

#[test]
fn features_are_invariant() {
    let mut rng = Lcg(99);
    let mut failures = Vec::new();
    let mut checked = 0;
    let mut borderline = 0;
    for (name, path) in sweep_shapes() {
        for (what, copy, samples, map) in variants(&path, &mut rng) {
            let mut edge = 0;
            let base = feature_fractions_counted(&path, 512, &mut edge);
            let want: Vec<f64> = base.iter().map(|f| map(*f)).collect();
            let got = feature_fractions_counted(&copy, samples, &mut edge);
            borderline += usize::from(edge > 0);
            checked += 1;
            let res = if name == "circle" {
                // A circle has no distinguished point: the detector anchors at the start (the
                // lowest index among equally distant samples), so moving the start turns the
                // features with it. Compare up to a rotation.
                match_up_to_rotation(&want, &got, TOL)
            } else {
                match_sets(&want, &got, TOL, true)
            };
            if let Err(e) = res {
                failures.push(format!("{name} / {what}: {e}"));
            }
        }
    }
    assert!(checked >= 200, "{checked}");
    // Borderline corners are rare: they must not hollow the sweep out.
    assert!(
        borderline <= checked / 20,
        "{borderline} of {checked} variants had a borderline corner"
    );
    assert!(
        failures.is_empty(),
        "{} of {checked} variants differ:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn open_contours_are_invariant() {
    // Open paths: similarity and density; reversing an open path flips its fractions.
    let mut rng = Lcg(5);
    let mut failures = Vec::new();
    for k in 0..10 {
        let n = rng.below(4, 12);
        let pts = fixtures::random_polygon(&mut rng, n, 100.0);
        let path = shapemorph_core::polygon_path(&pts, false);
        let base = feature_fractions(&path, 512);
        let t = fixtures::random_similarity(&mut rng);
        for (what, got) in [
            ("similarity", feature_fractions(&(t * path.clone()), 512)),
            ("2x", feature_fractions(&path, 1024)),
            ("0.5x", feature_fractions(&path, 256)),
            // Denser than the smoothing grid: side points by search, a grid step apart.
            ("8x", feature_fractions(&path, 4096)),
        ] {
            if let Err(e) = match_sets(&base, &got, TOL, false) {
                failures.push(format!("open{k} / {what}: {e}"));
            }
        }
    }
    // The fish outline cut open at its mouth, as cubics.
    let fish = fixtures::fish();
    let mut open = BezPath::new();
    for el in fish.elements() {
        if *el != kurbo::PathEl::ClosePath {
            open.push(*el);
        }
    }
    let base = feature_fractions(&open, 512);
    let t = fixtures::random_similarity(&mut rng);
    for (what, got) in [
        ("similarity", feature_fractions(&(t * open.clone()), 512)),
        ("2x", feature_fractions(&open, 1024)),
        ("0.5x", feature_fractions(&open, 256)),
        ("8x", feature_fractions(&open, 4096)),
    ] {
        if let Err(e) = match_sets(&base, &got, TOL, false) {
            failures.push(format!("open fish / {what}: {e}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

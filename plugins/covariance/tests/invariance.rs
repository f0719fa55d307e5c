//! Descriptors do not change under similarity, start point, sampling density, uneven polygon
//! vertices or input orientation. Features sit at polygon vertices / curve joins, which the
//! sampler inserts exactly whatever the density.

mod common;

use common::*;
use shapemorph_core::kurbo::{Affine, BezPath, Point};
use shapemorph_covariance::CovarianceDescriptor;
use shapemorph_fixtures::{self as fixtures, Lcg};

/// The invariance tolerance the issue asks for.
const TOL: f64 = 1e-3;

/// The descriptor on the raw samples (the default) and on a smoothed copy: both invariant.
/// The paper's raw descriptor and the default, on a copy smoothed at 0.8% of the perimeter.
fn descriptors() -> [CovarianceDescriptor; 2] {
    [
        CovarianceDescriptor {
            smoothing: 0.0,
            ..CovarianceDescriptor::default()
        },
        CovarianceDescriptor {
            smoothing: 0.008,
            ..CovarianceDescriptor::default()
        },
    ]
}

fn polygons() -> Vec<(String, Vec<Point>)> {
    let mut v = vec![
        ("square".to_owned(), fixtures::square(100.0)),
        ("star".to_owned(), fixtures::star(5, 50.0, 20.0)),
        ("l_shape".to_owned(), fixtures::l_shape()),
        ("cross".to_owned(), fixtures::cross()),
        ("animal".to_owned(), fixtures::animal()),
    ];
    let mut rng = Lcg(5);
    for k in 0..8 {
        let n = rng.below(4, 16);
        v.push((
            format!("random{k}"),
            fixtures::random_polygon(&mut rng, n, 50.0),
        ));
    }
    v
}

fn curves() -> Vec<(&'static str, BezPath)> {
    ["bean", "circle", "fish", "leaf", "rounded_rect"]
        .iter()
        .map(|n| {
            let p = fixtures::all().into_iter().find(|(m, _)| m == n).unwrap().1;
            (*n, p)
        })
        .collect()
}

fn max_diff(
    a: &[shapemorph_covariance::FeatureRow],
    b: &[shapemorph_covariance::FeatureRow],
) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| row_diff(x, y))
        .fold(0.0, f64::max)
}

#[test]
fn invariant_under_similarity() {
    for d in descriptors() {
        let mut rng = Lcg(8);
        let (mut worst_poly, mut worst_curve) = (0.0_f64, 0.0_f64);
        for (name, pts) in polygons() {
            let base = rows_at(&d, &sampled_points(&pts, true, 512), &pts);
            for _ in 0..3 {
                let t = fixtures::random_similarity(&mut rng);
                let moved: Vec<Point> = pts.iter().map(|p| t * *p).collect();
                let rows = rows_at(&d, &sampled_points(&moved, true, 512), &moved);
                let e = max_diff(&base, &rows);
                assert!(e < 1e-6, "{name}: {e}");
                worst_poly = worst_poly.max(e);
            }
        }
        for (name, path) in curves() {
            let j = joins(&path);
            let base = rows_at(&d, &sampled_path(&path, 512), &j);
            for t in [
                Affine::translate((300.0, -20.0)),
                Affine::rotate(2.0),
                Affine::scale(0.01),
                fixtures::random_similarity(&mut rng),
            ] {
                let moved = t * path.clone();
                let mj: Vec<Point> = j.iter().map(|p| t * *p).collect();
                let rows = rows_at(&d, &sampled_path(&moved, 512), &mj);
                let e = max_diff(&base, &rows);
                assert!(e < TOL, "{name}: {e}");
                worst_curve = worst_curve.max(e);
            }
        }
        eprintln!("similarity: worst polygon difference {worst_poly:e}, curve {worst_curve:e}");
    }
}

#[test]
fn invariant_under_start_point() {
    for d in descriptors() {
        let mut worst = 0.0_f64;
        for (name, pts) in polygons() {
            let base = rows_at(&d, &sampled_points(&pts, true, 512), &pts);
            for k in [1, 2, pts.len() - 1] {
                let moved = fixtures::rotate_start(&pts, k);
                let rows = rows_at(&d, &sampled_points(&moved, true, 512), &pts);
                let e = max_diff(&base, &rows);
                assert!(e < TOL, "{name} from vertex {k}: {e}");
                worst = worst.max(e);
            }
        }
        for (name, path) in curves() {
            let j = joins(&path);
            let base = rows_at(&d, &sampled_path(&path, 512), &j);
            for k in 1..j.len() {
                let moved = fixtures::rotate_path_start(&path, k);
                let rows = rows_at(&d, &sampled_path(&moved, 512), &j);
                let e = max_diff(&base, &rows);
                assert!(e < TOL, "{name} from segment {k}: {e}");
                worst = worst.max(e);
            }
        }
        eprintln!("start point: worst difference {worst:e}");
    }
}

#[test]
fn invariant_under_sampling_density() {
    for d in descriptors() {
        let (mut worst_poly, mut worst_curve) = (0.0_f64, 0.0_f64);
        for (name, pts) in polygons() {
            let base = rows_at(&d, &sampled_points(&pts, true, 512), &pts);
            for n in [256, 1024] {
                let rows = rows_at(&d, &sampled_points(&pts, true, n), &pts);
                let e = max_diff(&base, &rows);
                assert!(e < TOL, "{name} at {n} samples: {e}");
                worst_poly = worst_poly.max(e);
            }
        }
        for (name, path) in curves() {
            let j = joins(&path);
            let base = rows_at(&d, &sampled_path(&path, 512), &j);
            for n in [256, 1024] {
                let rows = rows_at(&d, &sampled_path(&path, n), &j);
                let e = max_diff(&base, &rows);
                assert!(e < TOL, "{name} at {n} samples: {e}");
                worst_curve = worst_curve.max(e);
            }
        }
        eprintln!(
            "density 0.5x / 2x: worst polygon difference {worst_poly:e}, curve {worst_curve:e}"
        );
    }
}

/// On the default smoothed copy a polygon's descriptors are measured on the smoothed curve at
/// a resolution of its own (`smooth_marked`), so the sample count changes them only by
/// rounding, not by the 1e-3 allowed above.
#[test]
fn smoothed_polygon_descriptors_do_not_depend_on_the_sampling_density() {
    let d = CovarianceDescriptor::default();
    let mut worst = 0.0_f64;
    for (name, pts) in polygons() {
        let base = rows_at(&d, &sampled_points(&pts, true, 512), &pts);
        for n in [300, 2048, 8192] {
            let rows = rows_at(&d, &sampled_points(&pts, true, n), &pts);
            let e = max_diff(&base, &rows);
            assert!(e < 1e-8, "{name} at {n} samples: {e}");
            worst = worst.max(e);
        }
    }
    eprintln!("smoothed, 300 to 8192 samples: worst polygon difference {worst:e}");
}

#[test]
fn invariant_under_unevenly_spaced_vertices() {
    for d in descriptors() {
        let mut worst = 0.0_f64;
        for (name, pts) in polygons() {
            let base = rows_at(&d, &sampled_points(&pts, true, 512), &pts);
            for (every, extra) in [(1, 1), (2, 3), (3, 40)] {
                let dense = fixtures::subdivide_edges(&pts, every, extra);
                let rows = rows_at(&d, &sampled_points(&dense, true, 512), &pts);
                let e = max_diff(&base, &rows);
                assert!(e < TOL, "{name} subdivided ({every}, {extra}): {e}");
                worst = worst.max(e);
            }
        }
        eprintln!("uneven vertices: worst difference {worst:e}");
    }
}

#[test]
fn clockwise_input_gives_the_same_descriptors() {
    for d in descriptors() {
        for (name, pts) in polygons() {
            let cw: Vec<Point> = pts.iter().rev().copied().collect();
            let c = sampled_points(&cw, true, 512);
            assert!(c.is_reversed(), "{name}");
            let base = rows_at(&d, &sampled_points(&pts, true, 512), &pts);
            let rows = rows_at(&d, &c, &pts);
            let e = max_diff(&base, &rows);
            assert!(e < TOL, "{name}: {e}");
        }
    }
}

/// Boundary noise (every vertex of a finely subdivided square moved along the normal by up to
/// 0.3% of the perimeter) moves the corners' descriptors less on the smoothed copy than on the
/// raw samples: on the raw ones the noise adds its own variance and zig-zag length.
#[test]
fn smoothing_damps_boundary_noise() {
    let clean = fixtures::square(100.0);
    let dense = fixtures::subdivide_edges(&clean, 1, 150);
    let mut rng = Lcg(17);
    let n = dense.len();
    let noisy: Vec<Point> = (0..n)
        .map(|i| {
            let p = dense[i];
            let is_corner = clean.iter().any(|c| (*c - p).hypot() < 1e-9);
            if is_corner {
                return p;
            }
            let d = dense[(i + 1) % n] - dense[(i + n - 1) % n];
            let normal = shapemorph_core::kurbo::Vec2::new(-d.y, d.x) / d.hypot();
            p + normal * (rng.range(-1.0, 1.0) * 0.003 * 400.0)
        })
        .collect();
    let [raw, smooth] = descriptors();
    let err = |d: &CovarianceDescriptor| {
        let a = rows_at(d, &sampled_points(&dense, true, 512), &clean);
        let b = rows_at(d, &sampled_points(&noisy, true, 512), &clean);
        max_diff(&a, &b)
    };
    let (e_raw, e_smooth) = (err(&raw), err(&smooth));
    // Measured: 0.0086 raw, 0.0066 smoothed.
    assert!(e_smooth < 0.9 * e_raw, "raw {e_raw}, smoothed {e_smooth}");
}

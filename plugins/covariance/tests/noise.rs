//! The discard cost on noisy outlines (`noise_threshold`, `noise_discard`): the noise column
//! only where the estimate passes the threshold, the size term of the discard cost weighed
//! down there and nowhere else, the paper's costs on clean outlines, bad values refused.

mod common;

use common::*;
use kurbo::{Point, Vec2};
use shapemorph_core::{smoothing::noise_level, Descriptor, Descriptors, Error, SampledContour};
use shapemorph_covariance::{
    discard_cost, similarity_cost, CovarianceDescriptor, FeatureRow, COLUMNS, NOISE_COLUMN,
};
use shapemorph_fixtures::{self as fixtures, Lcg};

/// The paper's discard cost everywhere.
fn paper() -> CovarianceDescriptor {
    CovarianceDescriptor {
        noise_discard: 1.0,
        ..CovarianceDescriptor::default()
    }
}

/// A smooth blob of `n` vertices, every vertex moved along its normal by a Gaussian of
/// standard deviation `noise` times the perimeter (0: clean).
fn blob(n: usize, noise: f64, seed: u64) -> SampledContour {
    let clean: Vec<Point> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            let r = 40.0 + 6.0 * (5.0 * a).sin() + 2.0 * (3.0 * a).cos();
            Point::new(r * a.cos(), r * a.sin())
        })
        .collect();
    let perimeter: f64 = (0..n).map(|i| clean[i].distance(clean[(i + 1) % n])).sum();
    let mut rng = Lcg(seed);
    let noisy: Vec<Point> = (0..n)
        .map(|i| {
            let d = clean[(i + 1) % n] - clean[(i + n - 1) % n];
            let normal = Vec2::new(-d.y, d.x) / d.hypot();
            let u1 = rng.next_f64().max(1e-300);
            let u2 = rng.next_f64();
            let g = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            clean[i] + normal * (noise * perimeter * g)
        })
        .collect();
    sampled_points(&noisy, true, 512)
}

/// Features every `step` samples.
fn every(c: &SampledContour, step: usize) -> Vec<shapemorph_core::Feature> {
    features(&(0..c.len()).step_by(step).collect::<Vec<_>>())
}

fn typed(d: &Descriptors) -> Vec<FeatureRow> {
    let col = |name: &str| d.column(name).unwrap();
    d.rows
        .iter()
        .map(|r| FeatureRow {
            feature_variation: r[col(COLUMNS[0])],
            left_variation: r[col(COLUMNS[1])],
            right_variation: r[col(COLUMNS[2])],
            side_variation: r[col(COLUMNS[3])],
            left_size: r[col(COLUMNS[4])],
            right_size: r[col(COLUMNS[5])],
            size: r[col(COLUMNS[6])],
        })
        .collect()
}

/// Clean outlines of few vertices (every fixture: vector art) estimate no noise: their
/// descriptors are exactly the paper's columns and their costs the paper's.
#[test]
fn clean_outlines_keep_the_papers_columns_and_costs() {
    let d = CovarianceDescriptor::default();
    for (name, path) in fixtures::all() {
        let c = sampled_path(&path, 512);
        assert_eq!(noise_level(&c, d.smoothing), 0.0, "{name}");
        let f = every(&c, 37);
        let ours = d.describe(&c, &f).unwrap();
        assert_eq!(ours.names, COLUMNS, "{name}");
        assert_eq!(ours, paper().describe(&c, &f).unwrap(), "{name}");
        assert_eq!(
            d.costs(&ours, &ours).unwrap(),
            paper().costs(&ours, &ours).unwrap(),
            "{name}"
        );
    }
}

/// On a noisy outline the estimate travels as the last column, the same on every row, the
/// paper's columns unchanged; reversing keeps it.
#[test]
fn a_noisy_outline_carries_its_noise() {
    let d = CovarianceDescriptor::default();
    let c = blob(600, 0.005, 7);
    let level = noise_level(&c, d.smoothing);
    assert!(level > 0.003 && level < 0.008, "{level}");
    let f = every(&c, 29);
    let ours = d.describe(&c, &f).unwrap();
    let mut names: Vec<&str> = COLUMNS.to_vec();
    names.push(NOISE_COLUMN);
    assert_eq!(ours.names, names);
    let col = ours.column(NOISE_COLUMN).unwrap();
    assert!(ours.rows.iter().all(|r| r[col] == level));
    // The paper's columns are the paper's values.
    let theirs = paper().describe(&c, &f).unwrap();
    for (a, b) in ours.rows.iter().zip(&theirs.rows) {
        assert_eq!(a[..COLUMNS.len()], b[..]);
    }
    let back = d.reversed(&ours).unwrap();
    assert_eq!(back.names, ours.names);
    assert!(back.rows.iter().all(|r| r[col] == level));
    assert_eq!(d.reversed(&back).unwrap(), ours);
    // Above the threshold only: a threshold over the estimate drops the column.
    let high = CovarianceDescriptor {
        noise_threshold: 2.0 * level,
        ..CovarianceDescriptor::default()
    };
    assert_eq!(high.describe(&c, &f).unwrap(), theirs);
}

/// Each side's discard costs follow its own contour: the noisy side's weigh the size by
/// `noise_discard` (closed form), the clean side's and the similarities are the paper's.
#[test]
fn the_noisy_sides_discards_weigh_the_size_down() {
    let d = CovarianceDescriptor::default();
    let w = [d.w_sigma, d.w_tau, d.w_rho];
    let noisy = blob(600, 0.005, 11);
    let clean = sampled_path(&fixtures::bean(), 512);
    let dn = d.describe(&noisy, &every(&noisy, 31)).unwrap();
    let dc = d.describe(&clean, &every(&clean, 41)).unwrap();
    assert!(dn.column(NOISE_COLUMN).is_some() && dc.column(NOISE_COLUMN).is_none());
    let (rn, rc) = (typed(&dn), typed(&dc));
    for (s, t, rs, rt, s_noisy) in [(&dn, &dc, &rn, &rc, true), (&dc, &dn, &rc, &rn, false)] {
        let ours = d.costs(s, t).unwrap();
        let theirs = paper().costs(s, t).unwrap();
        assert_eq!(ours.similarity, theirs.similarity);
        for (i, r) in rs.iter().enumerate() {
            assert_eq!(ours.similarity.get(i, 0), similarity_cost(r, &rt[0], w));
        }
        let down = [w[0], w[1], w[2] * d.noise_discard];
        let (noisy_side, clean_side) = if s_noisy {
            (&ours.discard_source, &ours.discard_target)
        } else {
            (&ours.discard_target, &ours.discard_source)
        };
        let (rows_noisy, rows_clean) = if s_noisy { (rs, rt) } else { (rt, rs) };
        for (c, r) in noisy_side.iter().zip(rows_noisy.iter()) {
            assert_eq!(*c, discard_cost(r, down));
            assert!(*c < discard_cost(r, w));
        }
        for (c, r) in clean_side.iter().zip(rows_clean.iter()) {
            assert_eq!(*c, discard_cost(r, w));
        }
    }
    // noise_discard = 1 is the paper's cost, and needs no column.
    let p = paper().describe(&noisy, &every(&noisy, 31)).unwrap();
    assert_eq!(p.names, COLUMNS);
}

/// A noise column that is not a number that is not negative is a stage error naming it; the
/// new fields are validated by name.
#[test]
fn bad_noise_values_and_fields_are_errors() {
    let d = CovarianceDescriptor::default();
    let c = blob(600, 0.005, 3);
    let good = d.describe(&c, &every(&c, 40)).unwrap();
    let col = good.column(NOISE_COLUMN).unwrap();
    for bad in [f64::NAN, -0.01, f64::INFINITY] {
        let mut b = good.clone();
        b.rows[0][col] = bad;
        for e in [d.costs(&b, &good).unwrap_err(), d.reversed(&b).unwrap_err()] {
            match e {
                Error::Stage { stage, message } => {
                    assert_eq!(stage, "covariance");
                    assert!(message.contains(NOISE_COLUMN), "{message}");
                }
                other => panic!("{other:?}"),
            }
        }
    }
    for (field, v) in [
        ("noise_threshold", -0.1),
        ("noise_threshold", 1.5),
        ("noise_threshold", f64::NAN),
        ("noise_discard", -0.5),
        ("noise_discard", 1.01),
        ("noise_discard", f64::INFINITY),
    ] {
        let mut bad = CovarianceDescriptor::default();
        match field {
            "noise_threshold" => bad.noise_threshold = v,
            _ => bad.noise_discard = v,
        }
        let e = Descriptor::validate(&bad).unwrap_err();
        assert_eq!(e.field, field, "{v}: {e}");
        match bad.describe(&c, &every(&c, 40)) {
            Err(Error::Spec(e)) => assert_eq!(e.field, format!("descriptor.{field}")),
            other => panic!("{other:?}"),
        }
    }
}

//! The cost tables: closed-form values, SimCost(a, a) = 0, symmetry, bounds, column lookup.

mod common;

use common::*;
use shapemorph_core::{CostTables, Descriptor, Descriptors, Error, SampleKind};
use shapemorph_covariance::{
    discard_cost, similarity_cost, CovarianceDescriptor, FeatureRow, COLUMNS,
};
use shapemorph_fixtures::{self as fixtures, Lcg};

/// The fixtures' descriptors, features at their inserted points plus every 50th sample.
fn fixture_descriptors(d: &CovarianceDescriptor) -> Vec<(&'static str, Descriptors)> {
    fixtures::all()
        .iter()
        .map(|(name, path)| {
            let c = sampled_path(path, 512);
            let idx: Vec<usize> = (0..c.len())
                .filter(|&k| c.samples()[k].kind != SampleKind::Uniform || k % 50 == 0)
                .collect();
            (*name, d.describe(&c, &features(&idx)).unwrap())
        })
        .collect()
}

fn row(v: [f64; 7]) -> Descriptors {
    Descriptors {
        names: COLUMNS.iter().map(|s| (*s).to_owned()).collect(),
        rows: vec![v.to_vec()],
    }
}

fn check_bounds(t: &CostTables) {
    t.check().unwrap();
    assert!(t.similarity.data.iter().all(|c| (0.0..=2.0).contains(c)));
    assert!(t
        .discard_source
        .iter()
        .chain(&t.discard_target)
        .all(|c| *c >= 0.0 && c.is_finite()));
}

#[test]
fn closed_form_costs() {
    let d = CovarianceDescriptor::default();
    // S: σ = 0.6, σ(ROL) = 0.2, σ(ROR) = 0.4, τ = 0.3, ρ_L = 0.1, ρ_R = 0.3, ρ = 0.2.
    // T: σ = -0.2, σ(ROL) = 0.1, σ(ROR) = 0.1, τ = 0.1, ρ_L = 0.2, ρ_R = 0.2, and ρ = 0.25
    //    (not their mean: the costs read the stored ρ, and Ψ must pick the larger).
    let s = row([0.6, 0.2, 0.4, 0.3, 0.1, 0.3, 0.2]);
    let t = row([-0.2, 0.1, 0.1, 0.1, 0.2, 0.2, 0.25]);
    let c = d.costs(&s, &t).unwrap();
    // Δσ = 0.8, Δτ = (0.1 + 0.3)/2 = 0.2, Δρ = (0.1 + 0.1)/2 = 0.1, Ψ = 0.25:
    // SimCost = 0.25 (0.8 + 0.2 + 0.1)/3 = 0.275/3.
    assert!((c.similarity.get(0, 0) - 0.275 / 3.0).abs() < 1e-15);
    // DisCost(S) = 0.2 (0.6 + 0.3 + 0.2)/3 = 0.22/3; DisCost(T) = 0.25 (0.2 + 0.1 + 0.25)/3.
    assert!((c.discard_source[0] - 0.22 / 3.0).abs() < 1e-15);
    assert!((c.discard_target[0] - 0.1375 / 3.0).abs() < 1e-15);
    // Other weights: only σ counts.
    let w = CovarianceDescriptor {
        w_sigma: 1.0,
        w_tau: 0.0,
        w_rho: 0.0,
        ..CovarianceDescriptor::default()
    };
    let c = w.costs(&s, &t).unwrap();
    assert!((c.similarity.get(0, 0) - 0.25 * 0.8).abs() < 1e-15);
    // The largest possible cost: opposite extremes with all weight on σ.
    let a = FeatureRow {
        feature_variation: 1.0,
        size: 1.0,
        ..FeatureRow::default()
    };
    let b = FeatureRow {
        feature_variation: -1.0,
        ..FeatureRow::default()
    };
    assert_eq!(similarity_cost(&a, &b, [1.0, 0.0, 0.0]), 2.0);
    assert_eq!(discard_cost(&b, [1.0, 0.0, 0.0]), 0.0);
}

#[test]
fn costs_of_the_fixtures_are_bounded_symmetric_and_zero_on_self() {
    let d = CovarianceDescriptor::default();
    let all = fixture_descriptors(&d);
    for (ns, s) in &all {
        for (nt, t) in &all {
            let st = d.costs(s, t).unwrap();
            let ts = d.costs(t, s).unwrap();
            check_bounds(&st);
            for i in 0..s.len() {
                for j in 0..t.len() {
                    assert_eq!(
                        st.similarity.get(i, j),
                        ts.similarity.get(j, i),
                        "{ns} {nt}"
                    );
                }
            }
            assert_eq!(st.discard_source, ts.discard_target);
            assert_eq!(st.discard_target, ts.discard_source);
            if ns == nt {
                for i in 0..s.len() {
                    assert_eq!(st.similarity.get(i, i), 0.0, "{ns}: SimCost(a, a)");
                }
            }
            // Against the reversed target too (open contours use it).
            check_bounds(&d.costs(s, &d.reversed(t).unwrap()).unwrap());
        }
    }
}

#[test]
fn random_descriptors_and_weights_stay_in_bounds() {
    let mut rng = Lcg(99);
    for _ in 0..2000 {
        let make = |rng: &mut Lcg| {
            let (l, r) = (rng.next_f64(), rng.next_f64());
            let (sl, sr) = (rng.next_f64(), rng.next_f64());
            FeatureRow {
                feature_variation: rng.range(-1.0, 1.0),
                left_variation: l,
                right_variation: r,
                side_variation: 0.5 * (l + r),
                left_size: sl,
                right_size: sr,
                size: 0.5 * (sl + sr),
            }
        };
        let (a, b) = (make(&mut rng), make(&mut rng));
        let (x, y) = (rng.next_f64(), rng.next_f64());
        let (lo, hi) = (x.min(y), x.max(y));
        let w = [lo, hi - lo, 1.0 - hi];
        let c = similarity_cost(&a, &b, w);
        assert!((0.0..=2.0).contains(&c), "{c}");
        assert_eq!(c, similarity_cost(&b, &a, w));
        assert_eq!(similarity_cost(&a, &a, w), 0.0);
        assert!(discard_cost(&a, w) >= 0.0);
    }
}

#[test]
fn columns_are_looked_up_by_name() {
    let d = CovarianceDescriptor::default();
    let s = row([0.6, 0.2, 0.4, 0.3, 0.1, 0.3, 0.2]);
    // The same values with the columns in another order cost the same.
    let mut perm = Descriptors {
        names: COLUMNS.iter().rev().map(|s| (*s).to_owned()).collect(),
        rows: vec![s.rows[0].iter().rev().copied().collect()],
    };
    perm.names.push("extra".into());
    perm.rows[0].push(123.0);
    let c = d.costs(&s, &perm).unwrap();
    assert_eq!(c.similarity.get(0, 0), 0.0);
    assert_eq!(d.reversed(&perm).unwrap(), d.reversed(&s).unwrap());
    // Another stage's descriptors: a clear error naming the missing column.
    let other = Descriptors {
        names: vec!["x".into(), "y".into()],
        rows: vec![vec![0.0, 1.0]],
    };
    for e in [
        d.costs(&s, &other).unwrap_err(),
        d.reversed(&other).unwrap_err(),
    ] {
        match e {
            Error::Stage { stage, message } => {
                assert_eq!(stage, "covariance");
                assert!(message.contains("feature_variation"), "{message}");
            }
            e => panic!("unexpected {e:?}"),
        }
    }
    // Short rows and non-finite values are stage errors too, never panics or NaN costs.
    let mut short = s.clone();
    short.rows[0].pop();
    assert!(matches!(d.costs(&short, &s), Err(Error::Stage { .. })));
    let mut nan = s.clone();
    nan.rows[0][3] = f64::NAN;
    assert!(matches!(d.costs(&s, &nan), Err(Error::Stage { .. })));
    // No features: empty tables.
    let empty = Descriptors {
        names: s.names.clone(),
        rows: vec![],
    };
    let c = d.costs(&empty, &s).unwrap();
    assert_eq!(
        (c.similarity.rows, c.similarity.cols, c.discard_source.len()),
        (0, 1, 0)
    );
}

//! Snapshots of the fixtures' descriptors, features at their inserted points (polygon
//! vertices, curve joins, cusps, inflections), values rounded to 1e-6.

mod common;

use common::*;
use shapemorph_covariance::{CovarianceDescriptor, COLUMNS};
use shapemorph_fixtures as fixtures;

fn fmt(v: f64) -> String {
    let s = format!("{:.6}", v);
    if s == "-0.000000" {
        "0.000000".into()
    } else {
        s
    }
}

#[test]
fn fixture_descriptors() {
    let d = CovarianceDescriptor::default();
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../../../snapshots/covariance");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        for (name, path) in fixtures::all() {
            let c = sampled_path(&path, 512);
            let idx: Vec<usize> = (0..c.len())
                .filter(|&k| c.samples()[k].kind.is_inserted())
                .collect();
            let rows = d.feature_rows(&c, &features(&idx)).unwrap();
            let mut out = format!("sample input_fraction {}\n", COLUMNS.join(" "));
            for (k, r) in idx.iter().zip(&rows) {
                let vals: Vec<String> = r.to_vec().into_iter().map(fmt).collect();
                out.push_str(&format!(
                    "{k} {} {}\n",
                    fmt(c.input_fraction(*k)),
                    vals.join(" ")
                ));
            }
            insta::assert_snapshot!(format!("descriptors_{name}"), out);
        }
    });
}

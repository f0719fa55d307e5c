//! Snapshots of the features of every fixture shape (input fraction to 1e-6, kind).

mod common;

use common::*;
use shapemorph_core::FeatureKind;

fn kind_word(k: FeatureKind) -> &'static str {
    match k {
        FeatureKind::Corner => "corner",
        FeatureKind::Endpoint => "endpoint",
        FeatureKind::Virtual => "virtual",
    }
}

#[test]
fn fixture_features() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("../../../snapshots/ipan");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        for (name, path) in shapes() {
            let (s, f) = detect(&path, 512);
            let mut text = String::new();
            for (x, k) in fractions(&s, &f) {
                let r = (x * 1e6).round() / 1e6;
                let r = if r == 0.0 { 0.0 } else { r };
                text += &format!("{r:.6} {}\n", kind_word(k));
            }
            insta::assert_snapshot!(name, text);
        }
    });
}

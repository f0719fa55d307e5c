//! Specs: TOML or JSON text through `Pipeline::from_toml` / `from_json`; a spec that parses
//! round-trips through its own TOML and JSON and drives a small morph of two contours and one
//! of two shapes of several contours (its assigner and `[contours]` section).
//!
//! First byte: bit 0 = JSON (else TOML).
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use shapemorph_fixtures as fixtures;
use shapemorph::{Contour, Pipeline};

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    if rest.len() > common::MAX_INPUT {
        return;
    }
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    let parsed = if mode & 1 == 1 {
        Pipeline::from_json(text)
    } else {
        Pipeline::from_toml(text)
    };
    let p = match parsed {
        Ok(p) => p,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    // A valid spec serializes and reads back to the same spec.
    let toml = p.to_toml().expect("a valid spec serializes to TOML");
    let back = Pipeline::from_toml(&toml).expect("its TOML reads back");
    assert_eq!(back.to_json().ok(), p.to_json().ok(), "TOML round trip");
    let json = p.to_json().expect("a valid spec serializes to JSON");
    let back = Pipeline::from_json(&json).expect("its JSON reads back");
    assert_eq!(back.to_json().ok(), Some(json), "JSON round trip");
    if p.sampling.samples > common::MAX_SAMPLES {
        return;
    }
    let a = Contour::polygon(&fixtures::l_shape()).expect("fixture");
    common::morph_checked(&p, &a);
    // The spec's assigner and contour section on a shape of several contours.
    let face = shapemorph::Shape::from_contours(
        fixtures::face()
            .iter()
            .map(|q| Contour::polygon(q).expect("fixture"))
            .collect(),
    )
    .expect("fixture");
    common::shape_morph_checked(&p, &face);
});

//! SVG bytes through `shapemorph_svg::read_svg`: every subpath as a shape against a fixed
//! shape of several contours, and the largest outline as a contour against a fixed contour,
//! both through the default pipeline.
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() > common::MAX_INPUT {
        return;
    }
    let Ok(shape) = shapemorph_svg::read_svg(data) else {
        return;
    };
    let _ = shape.left_out_note();
    let _ = shape.dropped_note();
    let pipeline = shapemorph::default_pipeline();
    match shape.shape() {
        Ok(s) => common::shape_morph_checked(&pipeline, &s),
        Err(e) => {
            let _ = e.to_string();
        }
    }
    let Ok(c) = shape.contour() else {
        return;
    };
    common::morph_checked(&pipeline, &c);
});

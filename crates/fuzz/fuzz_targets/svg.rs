//! SVG bytes through `shapemorph_svg::read_shape` (sniffed: SVG or point list) and the
//! default pipeline.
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
    let Ok(c) = shape.contour() else {
        return;
    };
    common::morph_checked(&shapemorph::default_pipeline(), &c);
});

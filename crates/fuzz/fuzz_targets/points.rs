//! Point lists: JSON text through `shapemorph_svg::read_point_list` (one contour `[[x, y],
//! ...]` or several `[[[x, y], ...], ...]`, morphed as a shape and, the largest, as a contour),
//! and raw f64 coordinates through `Contour::polygon` / `Contour::polyline` (a NaN pair of
//! coordinates starts the next contour of a shape).
//!
//! First byte: bit 0 = closed, bit 1 = raw f64 (else JSON text), bit 2 = flubber's pipeline
//! (else the default one).
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use shapemorph::kurbo::Point;
use shapemorph::Contour;

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    if rest.len() > common::MAX_INPUT {
        return;
    }
    let closed = mode & 1 == 1;
    let pipeline = if mode & 4 == 4 {
        shapemorph::flubber_pipeline()
    } else {
        shapemorph::default_pipeline()
    };
    let contour = if mode & 2 == 2 {
        let xs: Vec<f64> = rest
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
            .collect();
        let pts: Vec<Point> = xs.chunks_exact(2).map(|p| Point::new(p[0], p[1])).collect();
        // Split at NaN pairs into the contours of a shape.
        let parts: Vec<Vec<Point>> = pts
            .split(|p| p.x.is_nan() && p.y.is_nan())
            .filter(|p| !p.is_empty())
            .map(<[Point]>::to_vec)
            .collect();
        if parts.len() > 1 {
            let contours: Result<Vec<Contour>, _> = parts
                .iter()
                .map(|p| Contour::from_points(p, closed))
                .collect();
            if let Ok(cs) = contours {
                if let Ok(s) = shapemorph::Shape::from_contours(cs) {
                    common::shape_morph_checked(&pipeline, &s);
                }
            }
            return;
        }
        let c = if closed {
            Contour::polygon(&pts)
        } else {
            Contour::polyline(&pts)
        };
        match c {
            Ok(c) => c,
            Err(e) => {
                let _ = e.to_string();
                return;
            }
        }
    } else {
        let Ok(text) = std::str::from_utf8(rest) else {
            return;
        };
        match shapemorph_svg::read_point_list(text, closed) {
            Ok(shape) => match shape.shape() {
                Ok(s) if s.len() > 1 => {
                    common::shape_morph_checked(&pipeline, &s);
                    return;
                }
                _ => match shape.contour() {
                    Ok(c) => c,
                    Err(e) => {
                        let _ = e.to_string();
                        return;
                    }
                },
            },
            Err(e) => {
                let _ = e.to_string();
                return;
            }
        }
    };
    common::morph_checked(&pipeline, &contour);
});

//! Compound kurbo paths through `Shape::from_bezpath` (every subpath a contour, the nesting
//! and holes computed) and the default pipeline against a fixed shape of several contours.
//!
//! First byte: bit 0 = even-odd fill (else non-zero), bit 1 = flubber's pipeline, bits 2-3 = a
//! fixed pair override (none, `0=0`, `0=-`, `1=0,0=1`). Then elements: a tag byte (`% 5`:
//! move, line, quad, cubic, close) followed by its points, each two little-endian `i16`
//! coordinates divided by 16.
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use shapemorph::kurbo::{BezPath, PathEl, Point};
use shapemorph::{FillRule, Shape};

fuzz_target!(|data: &[u8]| {
    let Some((&mode, mut rest)) = data.split_first() else {
        return;
    };
    if rest.len() > common::MAX_INPUT {
        return;
    }
    let point = |rest: &mut &[u8]| -> Option<Point> {
        if rest.len() < 4 {
            return None;
        }
        let x = i16::from_le_bytes([rest[0], rest[1]]);
        let y = i16::from_le_bytes([rest[2], rest[3]]);
        *rest = &rest[4..];
        Some(Point::new(f64::from(x) / 16.0, f64::from(y) / 16.0))
    };
    let mut els: Vec<PathEl> = Vec::new();
    while let Some((&tag, tail)) = rest.split_first() {
        rest = tail;
        match tag % 5 {
            0 => match point(&mut rest) {
                Some(p) => els.push(PathEl::MoveTo(p)),
                None => break,
            },
            1 => match point(&mut rest) {
                Some(p) => els.push(PathEl::LineTo(p)),
                None => break,
            },
            2 => match (point(&mut rest), point(&mut rest)) {
                (Some(a), Some(b)) => els.push(PathEl::QuadTo(a, b)),
                _ => break,
            },
            3 => match (point(&mut rest), point(&mut rest), point(&mut rest)) {
                (Some(a), Some(b), Some(c)) => els.push(PathEl::CurveTo(a, b, c)),
                _ => break,
            },
            _ => els.push(PathEl::ClosePath),
        }
    }
    // kurbo asserts (in debug builds) that a path begins with a move-to.
    if !matches!(els.first(), None | Some(PathEl::MoveTo(_))) {
        els.insert(0, PathEl::MoveTo(Point::ORIGIN));
    }
    let path = BezPath::from_vec(els);
    let rule = if mode & 1 == 1 {
        FillRule::EvenOdd
    } else {
        FillRule::NonZero
    };
    let shape = match Shape::from_bezpath_with_rule(&path, rule) {
        Ok(s) => s,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    let _ = shape.area();
    let mut pipeline = if mode & 2 == 2 {
        shapemorph::flubber_pipeline()
    } else {
        shapemorph::default_pipeline()
    };
    let pairs = ["", "0=0", "0=-", "1=0,0=1"][usize::from((mode >> 2) & 3)];
    pipeline.contours.pairs = pairs.parse().expect("fixed override");
    common::shape_morph_checked(&pipeline, &shape);
});

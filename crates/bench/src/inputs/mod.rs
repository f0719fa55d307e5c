//! The inputs of the benchmarks and experiments: generated polygons, the datasets' shapes
//! ([`datasets`]) and font glyphs ([`glyphs`]).

pub mod datasets;
pub mod glyphs;

use std::f64::consts::TAU;

use kurbo::Point;
use shapemorph_fixtures::Lcg;

/// A wavy closed polygon of `n` vertices: a circle of radius 100 with 7 lobes and a little
/// deterministic noise, so the detector finds a realistic number of features.
#[must_use]
pub fn wavy_polygon(n: usize, seed: u64) -> Vec<Point> {
    let mut rng = Lcg(seed);
    (0..n)
        .map(|k| {
            let a = TAU * k as f64 / n as f64;
            let r = 100.0 * (1.0 + 0.25 * (7.0 * a).sin() + 0.1 * (3.0 * a + 1.0).cos())
                + rng.range(-0.2, 0.2);
            Point::new(r * a.cos(), r * a.sin())
        })
        .collect()
}

/// A star-like polygon of `n` vertices with `tips` sharp tips.
#[must_use]
pub fn spiky_polygon(n: usize, tips: usize) -> Vec<Point> {
    (0..n)
        .map(|k| {
            let a = TAU * k as f64 / n as f64;
            let phase = (a * tips as f64 / TAU).fract();
            let tri = 1.0 - 2.0 * (phase - 0.5).abs();
            let r = 60.0 + 40.0 * tri;
            Point::new(r * a.cos(), r * a.sin())
        })
        .collect()
}

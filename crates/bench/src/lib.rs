//! shapemorph's benchmarks (`benches/`, divan) and its evaluation harness (the `eval`
//! binary): a table of experiments, each a module of [`experiments`].
//!
//! ```text
//! cargo run --release -p shapemorph-bench --bin eval -- NAME [--datasets PATH] [--quick] ...
//! ```

/// The experiments, one module each, and their table.
pub mod experiments;
/// Polygon helpers of the experiments: perimeter, resampling, noise, warps, crossings.
pub mod geometry;
/// Generated polygons, the datasets' shapes and font glyphs.
pub mod inputs;
/// The methods compared: the pipelines and the centroid assigner.
pub mod methods;
/// Writing the reports: markdown files and SVG plots.
pub mod report;
/// Bitmaps of shapes and their outlines traced back (marching squares).
pub mod trace;

pub use inputs::{spiky_polygon, wavy_polygon};

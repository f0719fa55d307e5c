//! The JSON that `match` and `features` print (their `--json`), one struct a level.

use serde::Serialize;
use shapemorph::{
    stage::{Alignment, FeatureKind, FeaturePoint},
    Pose,
};

use crate::Failure;

/// A number for JSON output: exactly as computed (serde_json writes the shortest form that
/// reads back to the same f64), `-0` as `0`.
pub(crate) fn exact(x: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x
    }
}

/// A feature point: where it is, what it is and which contour it is on.
#[derive(Serialize)]
pub(crate) struct JsonFeature {
    pub(crate) x: f64,
    pub(crate) y: f64,
    /// Arc-length fraction from the contour's start, in the input's direction.
    pub(crate) s: f64,
    pub(crate) kind: FeatureKind,
    /// Index in processing order, within its contour.
    pub(crate) feature: usize,
    /// Index of the feature's contour in the input.
    pub(crate) contour: usize,
}

impl JsonFeature {
    pub(crate) fn new(f: &FeaturePoint, contour: usize) -> Self {
        JsonFeature {
            x: exact(f.point.x),
            y: exact(f.point.y),
            s: exact(f.s),
            kind: f.kind,
            feature: f.feature,
            contour,
        }
    }
}

/// A pair of corresponding features and its cost.
#[derive(Serialize)]
pub(crate) struct JsonPair {
    pub(crate) source: JsonFeature,
    pub(crate) target: JsonFeature,
    pub(crate) cost: f64,
}

/// A contour pair of `match`'s assignment, with its feature pairs.
#[derive(Serialize)]
pub(crate) struct JsonContourPair {
    /// Source contour index, `null` for a target contour that appears.
    pub(crate) source: Option<usize>,
    /// Target contour index, `null` for a source contour that vanishes.
    pub(crate) target: Option<usize>,
    /// The assigner's cost of the entry.
    pub(crate) cost: f64,
    /// The feature matching's total cost (`null` without a partner).
    pub(crate) match_cost: Option<f64>,
    /// The turn (degrees, counter-clockwise in y-up terms) and scale of the similarity the
    /// matching implies (`null` without a partner or without two pairs).
    pub(crate) turn: Option<f64>,
    pub(crate) scale: Option<f64>,
    pub(crate) pairs: Vec<JsonPair>,
}

/// `match --json`: the whole correspondence.
#[derive(Serialize)]
pub(crate) struct MatchJson {
    pub(crate) cost: f64,
    pub(crate) pairs: Vec<JsonPair>,
    pub(crate) contours: Vec<JsonContourPair>,
    pub(crate) discarded_source: Vec<JsonFeature>,
    pub(crate) discarded_target: Vec<JsonFeature>,
    pub(crate) source_features: usize,
    pub(crate) target_features: usize,
    pub(crate) alignment: Option<Alignment>,
    /// `keep` or `free`.
    pub(crate) pose: Pose,
    /// The main contour pair's implied turn (degrees) and scale.
    pub(crate) turn: Option<f64>,
    pub(crate) scale: Option<f64>,
}

/// `v` as pretty JSON and a newline.
pub(crate) fn to_json<T: Serialize>(v: &T) -> Result<String, Failure> {
    serde_json::to_string_pretty(v)
        .map(|s| s + "\n")
        .map_err(|e| Failure::Other(format!("internal error: JSON output failed: {e}")))
}

/// `features --json`: every feature and every contour.
#[derive(Serialize)]
pub(crate) struct FeatureJson {
    pub(crate) features: Vec<FeatureEntry>,
    pub(crate) contours: Vec<ContourEntry>,
    pub(crate) closed: bool,
    pub(crate) samples: usize,
}

/// A contour of `features --json`.
#[derive(Serialize)]
pub(crate) struct ContourEntry {
    pub(crate) closed: bool,
    pub(crate) hole: bool,
    pub(crate) parent: Option<usize>,
    pub(crate) samples: usize,
}

/// A feature of `features --json`, with its strength.
#[derive(Serialize)]
pub(crate) struct FeatureEntry {
    #[serde(flatten)]
    pub(crate) point: JsonFeature,
    pub(crate) strength: f64,
}

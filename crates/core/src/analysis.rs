//! What a pipeline knows of one input once it has looked at it: the samples, the features and
//! their descriptors, per contour and per shape. An analysis is computed once and reused
//! against any number of targets.

use kurbo::Point;
use serde::Serialize;

use crate::contour::Contour;
use crate::sampling::SampledContour;
use crate::shape::Shape;
use crate::stage::{Descriptors, Feature, FeatureKind};

/// A contour analysed by a pipeline: the contour, its samples, features and their descriptors.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// The contour analysed.
    pub contour: Contour,
    /// The samples.
    pub sampled: SampledContour,
    /// The feature points (indices into the samples).
    pub features: Vec<Feature>,
    /// One descriptor row per feature.
    pub descriptors: Descriptors,
}

/// A feature point reported in the input's own terms.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FeaturePoint {
    /// Index of the feature in processing order.
    pub feature: usize,
    /// Corner, endpoint or virtual.
    pub kind: FeatureKind,
    /// Arc-length fraction from the input's start in the input's direction.
    pub s: f64,
    /// Position in input coordinates.
    pub point: Point,
}

impl Analysis {
    /// Feature `k` in the input's own terms.
    #[must_use]
    pub fn feature_point(&self, k: usize) -> FeaturePoint {
        let f = self.features[k];
        FeaturePoint {
            feature: k,
            kind: f.kind,
            s: self.sampled.input_fraction(f.index),
            point: self.sampled.input_point(f.index),
        }
    }

    /// Every feature in the input's own terms, in processing order.
    #[must_use]
    pub fn feature_points(&self) -> Vec<FeaturePoint> {
        (0..self.features.len())
            .map(|k| self.feature_point(k))
            .collect()
    }
}

/// A shape analysed by a pipeline ([`crate::Pipeline::analyze_shape`]): the shape and one
/// [`Analysis`] per contour, in the shape's order. Analyse a shape once and morph it into any
/// number of targets with [`crate::Pipeline::morph_shape_analyses`] (the `shapemorph` facade's
/// crate docs show it).
#[derive(Clone, Debug)]
pub struct ShapeAnalysis {
    shape: Shape,
    contours: Vec<Analysis>,
}

impl ShapeAnalysis {
    /// Puts a shape and its contours' analyses together (`contours[i]` of `shape.contour(i)`).
    pub(crate) fn new(shape: Shape, contours: Vec<Analysis>) -> ShapeAnalysis {
        debug_assert_eq!(shape.len(), contours.len());
        ShapeAnalysis { shape, contours }
    }

    /// The shape.
    #[must_use]
    pub fn shape(&self) -> &Shape {
        &self.shape
    }

    /// The analysis of contour `i`.
    ///
    /// # Panics
    /// When `i` is not below [`ShapeAnalysis::len`].
    #[must_use]
    pub fn contour(&self, i: usize) -> &Analysis {
        &self.contours[i]
    }

    /// Every contour's analysis, in the shape's order.
    #[must_use]
    pub fn contours(&self) -> &[Analysis] {
        &self.contours
    }

    /// The number of contours.
    #[must_use]
    pub fn len(&self) -> usize {
        self.contours.len()
    }

    /// Always `false`: a shape has at least one contour.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.contours.is_empty()
    }

    /// Every feature of every contour in the input's own terms, with its contour's index.
    #[must_use]
    pub fn feature_points(&self) -> Vec<(usize, FeaturePoint)> {
        self.contours
            .iter()
            .enumerate()
            .flat_map(|(k, a)| a.feature_points().into_iter().map(move |f| (k, f)))
            .collect()
    }
}

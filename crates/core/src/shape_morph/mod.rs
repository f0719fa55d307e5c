//! The morph of one shape of several contours into another: a [`Morph`] for every pair of
//! contours, contours without a partner growing from or shrinking to a point, and the parts
//! placed relative to each other so that they follow the motion of the whole.
//!
//! # Placement
//! Each part has a *reference*: the paired part that holds its parent contour (a hole follows
//! the contour it is a hole of), else the *anchor* (the paired outermost contour of largest
//! area), else the assigner's similarity transform of the whole shape. In every frame the
//! reference's motion since `t = 0` is measured by a Procrustes fit of its vertices (rotation
//! and scale; its vertices correspond one to one), and the part's offset from the reference's
//! vertex centroid is carried along: the offset at `t = 0` and the offset at `t = 1` (seen
//! from the reference's turned and scaled frame) are interpolated by angle and length, then
//! turned and scaled with the reference. So when the whole shape rotates, the holes of an "8"
//! turn with it instead of cutting across its middle. With
//! [`Placement::Independent`] every part is left where its own interpolator puts it.
//!
//! A contour without a partner shrinks to (or grows from) a point: its own vertex centroid
//! carried along by its reference (moved inside its parent's partner if that falls outside),
//! so a vanishing hole closes where it is, a vanishing part where it stood, and every frame
//! keeps the same contours with the same vertex counts.

use kurbo::{Point, Vec2};

use crate::analysis::{Analysis, ShapeAnalysis};
use crate::assign::{Assignment, ContourPair};
use crate::morph::{MatchedPair, Morph};
use crate::shape::FillRule;

mod build;
mod frames;
mod params;
mod placement;

pub use params::{ContourParams, Placement};
pub(crate) use placement::anchor_part;

/// What a frame contour is.
#[derive(Clone, Debug)]
enum PartKind {
    /// A source contour morphing into a target contour.
    Paired(Box<Morph>),
    /// A source contour that shrinks to a point; `rest` in the source's coordinates.
    Vanishing { rest: Vec<Point> },
    /// A target contour that grows from a point; `rest` in the target's coordinates.
    Appearing { rest: Vec<Point> },
}

/// Whom a part follows.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Reference {
    /// Nobody: the anchor, or every part under [`Placement::Independent`].
    Own,
    /// Another (paired) part, by index.
    Part(usize),
    /// The assignment's similarity transform of the whole shape.
    Whole,
}

#[derive(Clone, Debug)]
struct Part {
    kind: PartKind,
    closed: bool,
    reference: Reference,
    /// Vertex centroid at `t = 0` and `t = 1`.
    centre0: Point,
    centre1: Point,
    /// Offset from the reference's centroid at `t = 0`, and at `t = 1` as seen from the
    /// reference's frame (undone rotation and scale).
    offset0: Vec2,
    offset1: Vec2,
    /// Frame 0 centred on its centroid and the sum of squared lengths (for measuring this
    /// part's motion when it is a reference); empty when it is none.
    rest0: Vec<Vec2>,
    rest0_norm: f64,
    /// The length `rest0` was divided by (its largest coordinate).
    rest0_unit: f64,
    /// This part's motion at `t = 1` as a reference (`scale * e^{i rotation}` as a complex
    /// number), and its inverse.
    motion1: Vec2,
    /// Slot of this part's motion in the per-frame scratch, when it is a reference.
    slot: Option<usize>,
}

/// A prepared morph between two shapes: `frame(t)` is cheap.
///
/// Frame contour `k` is [`ShapeMorph::pairs`]`()[k]`: source contours first, in the source's
/// order (each paired or vanishing), then the target contours that appear, in the target's
/// order. Every frame has the same contours with the same vertex counts; a vanished contour
/// is a subpath whose vertices all coincide, which draws nothing. Built by
/// [`crate::Pipeline::morph_shapes`]; the `shapemorph` facade's crate docs show a ring
/// morphing into a square.
#[derive(Clone, Debug)]
pub struct ShapeMorph {
    source: ShapeAnalysis,
    target: ShapeAnalysis,
    assignment: Assignment,
    parts: Vec<Part>,
    /// Parts in the order frames are built: every reference before the parts that follow it.
    order: Vec<usize>,
    references: usize,
    /// The point the whole-shape transform turns about: the source's box centre.
    pivot: Point,
    fill_rule: FillRule,
    /// Keeps whole frames valid when a pair's interpolation keeps its frames simple.
    pub(crate) guard: Option<crate::shape_simplicity::ShapeGuard>,
}

impl ShapeMorph {
    crate::shapes::matching::shape_pair_accessors!();

    /// The number of contours of every frame.
    #[must_use]
    pub fn contour_count(&self) -> usize {
        self.parts.len()
    }

    /// The morph of frame contour `k` when it is a pair (`None` for a contour that appears or
    /// vanishes, or when `k` is out of range).
    #[must_use]
    pub fn morph(&self, k: usize) -> Option<&Morph> {
        match self.parts.get(k).map(|p| &p.kind) {
            Some(PartKind::Paired(m)) => Some(m),
            _ => None,
        }
    }

    /// Whether frame contour `k` is closed.
    ///
    /// # Panics
    /// When `k` is not below [`ShapeMorph::contour_count`].
    #[must_use]
    pub fn is_closed(&self, k: usize) -> bool {
        self.parts[k].closed
    }

    /// The vertex count of every frame contour.
    #[must_use]
    pub fn vertex_counts(&self) -> Vec<usize> {
        self.parts.iter().map(Part::vertex_count).collect()
    }

    /// All vertices of a frame.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.parts.iter().map(Part::vertex_count).sum()
    }

    /// The fill rule the frames are drawn with (the source's).
    #[must_use]
    pub fn fill_rule(&self) -> FillRule {
        self.fill_rule
    }

    /// The matched feature pairs of every contour pair in the inputs' own terms, each with its
    /// frame contour index.
    #[must_use]
    pub fn matched_pairs(&self) -> Vec<(usize, MatchedPair)> {
        (0..self.parts.len())
            .filter_map(|k| self.morph(k).map(|m| (k, m)))
            .flat_map(|(k, m)| m.pairs().into_iter().map(move |p| (k, p)))
            .collect()
    }

    /// The analyses of frame contour `k`'s source and target contours, where it has them:
    /// for a pair, the two its morph matched, whose features the indices of
    /// `morph(k).correspondence().pairs` name (a part placed on its reference's frame is
    /// matched against its target with the virtual features moved there, so that target's
    /// features can differ from the shape's); for a contour that appears or vanishes, the
    /// shape's analysis; `(None, None)` when `k` is out of range.
    #[must_use]
    pub fn analyses(&self, k: usize) -> (Option<&Analysis>, Option<&Analysis>) {
        match self.morph(k) {
            Some(m) => (Some(m.source()), Some(m.target())),
            None => crate::shapes::matching::shape_analyses(
                &self.assignment.pairs,
                &self.source,
                &self.target,
                k,
            ),
        }
    }
}

impl Part {
    fn vertex_count(&self) -> usize {
        match &self.kind {
            PartKind::Paired(m) => m.vertex_count(),
            PartKind::Vanishing { rest } | PartKind::Appearing { rest } => rest.len(),
        }
    }
}

//! Whole frames of a shape morph kept valid: every contour that is simple at both ends stays
//! simple, and every pair of contours that has one relation at both ends (a hole inside its
//! outline, two parts apart) keeps it, by the bounded repair of [`crate::simplicity`].
//! Active when a pair's interpolation keeps its frames simple (`"simple"`).

use kurbo::Point;

use crate::shape_morph::ShapeMorph;
use crate::simplicity::{Mended, Repair, RepairFrames, ShapeInvariants};

/// Checkpoint steps of the whole-frame repair.
const CHECKPOINTS: usize = 64;

/// The invariants of a shape morph's ends and the repair that keeps them.
#[derive(Clone, Debug)]
pub(crate) struct ShapeGuard {
    invariants: ShapeInvariants,
    repair: Repair,
}

impl ShapeGuard {
    /// The guard of `morph` (whose own guard is not used), when one of its pairs keeps its
    /// frames simple.
    pub(crate) fn new(morph: &ShapeMorph) -> Option<ShapeGuard> {
        let n = morph.contour_count();
        let wanted = (0..n).any(|k| morph.morph(k).is_some_and(|m| m.keeps_frames_simple()));
        if !wanted {
            return None;
        }
        let closed: Vec<bool> = (0..n).map(|k| morph.is_closed(k)).collect();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        morph.raw_frame_into(0.0, &mut a);
        morph.raw_frame_into(1.0, &mut b);
        Some(ShapeGuard {
            invariants: ShapeInvariants::new(&a, &b, &closed),
            repair: Repair::new(CHECKPOINTS),
        })
    }
}

/// The raw frames of a shape morph with its invariants.
struct Frames<'a> {
    morph: &'a ShapeMorph,
    guard: &'a ShapeGuard,
}

impl RepairFrames for Frames<'_> {
    type Frame = Vec<Vec<Point>>;

    fn raw(&self, t: f64, out: &mut Self::Frame) {
        self.morph.raw_frame_into(t, out);
    }

    fn valid(&self, frame: &Self::Frame) -> bool {
        self.guard.invariants.holds(frame)
    }

    fn blend(&self, a: &Self::Frame, b: &Self::Frame, s: f64, out: &mut Self::Frame) {
        out.resize_with(a.len(), Vec::new);
        for ((o, a), b) in out.iter_mut().zip(a).zip(b) {
            crate::simplicity::blend_points(a, b, s, o);
        }
    }

    fn copy(&self, from: &Self::Frame, out: &mut Self::Frame) {
        out.resize_with(from.len(), Vec::new);
        for (o, f) in out.iter_mut().zip(from) {
            o.clear();
            o.extend_from_slice(f);
        }
    }
}

impl ShapeMorph {
    /// Writes the frame at `t` (clamped to `[0, 1]`, NaN taken as 0) into `out`, as
    /// [`ShapeMorph::frame_into`], and says how it was made: [`Mended::Raw`] when the
    /// frame came straight from the parts' interpolations (always, unless a pair's
    /// interpolation keeps its frames simple), else how the whole-frame repair mended it
    /// so that it keeps [`ShapeMorph::invariants`].
    ///
    /// The `shapemorph` facade's crate docs show it on a morph.
    pub fn frame_mended(&self, t: f64, out: &mut Vec<Vec<Point>>) -> Mended {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        match &self.guard {
            None => {
                self.raw_frame_into(t, out);
                Mended::Raw
            }
            Some(guard) => guard
                .repair
                .frame_into(&Frames { morph: self, guard }, t, out),
        }
    }

    /// What the frames keep when a pair's interpolation keeps its frames simple (`None`
    /// otherwise): the contours simple at both ends and the relations the two ends share.
    #[must_use]
    pub fn invariants(&self) -> Option<&ShapeInvariants> {
        self.guard.as_ref().map(|g| &g.invariants)
    }

    /// Notes for the user: each pair's interpolation note (e.g. ends that cross themselves,
    /// so that contour's frames are not kept simple), prefixed by the frame contour index.
    ///
    /// The `shapemorph` facade's crate docs show it on a morph.
    #[must_use]
    pub fn notes(&self) -> Vec<String> {
        (0..self.contour_count())
            .filter_map(|k| {
                self.morph(k)
                    .and_then(|m| m.note())
                    .map(|n| format!("contour {k}: {n}"))
            })
            .collect()
    }

    /// Whether frames are kept valid as a whole (a pair keeps its frames simple).
    #[must_use]
    pub fn keeps_frames_valid(&self) -> bool {
        self.guard.is_some()
    }
}

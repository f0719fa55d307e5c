//! `"simple"`: intrinsic interpolation whose frames never cross themselves.
//!
//! A frame is Sederberg's intrinsic frame ([`shapemorph_intrinsic`]) when that is simple,
//! decided by an exact test ([`shapemorph_core::simplicity::is_simple`]: exact orientation
//! predicates, edges swept by `x`). Where it is not, the frame is mended by a bounded repair
//! ([`shapemorph_core::simplicity::Repair`]): the stretch of crossing frames between the
//! nearest simple checkpoints around `t` (checkpoints `k / checkpoints`, each tested once,
//! when first needed) becomes one path from the intrinsic frame at its start to the one at its
//! end: the intrinsic frames drawn toward the straight blend of those two, by the least of
//! `1/8, 2/8, ..., 1` that keeps the path simple at every sub-step tested (up to 64). Every
//! frame returned has passed the test, so every in-between frame is simple whenever the two
//! ends are; at `t = 0` and `t = 1` the frames are the inputs exactly, and where the intrinsic
//! frames are simple (most morphs, most frames) they are the intrinsic frames, bit for bit:
//! rotating parts rotate, the area stays near the blend.
//!
//! Where no such path is simple throughout, its crossing frames are replaced by the nearest
//! simple sub-step: the morph pauses and then jumps. `eval quality` measures how often
//! (about 5% of the inner frames of MPEG-7 cross-class morphs, 2% of same-class ones) and
//! how far (the largest vertex step between frames). [`SimpleInterpolation::mended`] says
//! how a frame was made.
//!
//! Ends that are not simple themselves (a figure eight) cannot give simple frames: the
//! frames are then the intrinsic ones, and [`Interpolation::note`] says so.
//!
//! In a shape of several contours, a morph with a `"simple"` pair also keeps the shape's
//! relations (holes inside their outlines, parts apart unless they overlap at an end) by
//! the same repair over whole frames (see [`shapemorph_core::simplicity`]).
//!
//! ```
//! use shapemorph_core::{kurbo::Point, simplicity::is_simple, PathInterpolator};
//! use shapemorph_simple::Simple;
//! let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(Point::from);
//! let diamond = [(0.5, -0.5), (1.5, 0.5), (0.5, 1.5), (-0.5, 0.5)].map(Point::from);
//! let i = Simple::default().prepare(&square, &diamond, true)?;
//! let mut out = Vec::new();
//! i.frame_into(0.5, &mut out);
//! assert!(is_simple(&out, true));
//! i.frame_into(1.0, &mut out);
//! assert_eq!(out, diamond);
//! # Ok::<(), shapemorph_core::Error>(())
//! ```

use kurbo::Point;
use serde::{Deserialize, Serialize};
use shapemorph_core::simplicity::{blend_points, is_simple, Mended, Repair, RepairFrames};
use shapemorph_core::{Error, Interpolation, PathInterpolator, SpecError};
use shapemorph_intrinsic::{Anchor, IntrinsicInterpolation};

const TAG: &str = "simple";

/// Default number of checkpoint steps: a held frame lasts at most 1/64 of the morph unless
/// the intrinsic frames cross over a longer stretch.
pub const DEFAULT_CHECKPOINTS: usize = 64;

/// Intrinsic interpolation with every frame kept simple (crate docs).
///
/// ```
/// use shapemorph_simple::Simple;
/// let s: Simple = serde_json::from_str(r#"{"checkpoints": 32}"#)?;
/// assert_eq!(s.checkpoints, 32);
/// assert_eq!(Simple::default().checkpoints, 64);
/// # Ok::<(), serde_json::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Simple {
    /// Placement of the intrinsic frames: `"centroid"` (default) or `"first-vertex"`.
    pub anchor: Anchor,
    /// Checkpoint steps of the repair, 1 to 4096 (default 64).
    pub checkpoints: usize,
}

impl Default for Simple {
    fn default() -> Self {
        Simple {
            anchor: Anchor::default(),
            checkpoints: DEFAULT_CHECKPOINTS,
        }
    }
}

shapemorph_core::register_stage!(
    Interpolator,
    "simple",
    "intrinsic interpolation whose frames never cross themselves (exact test, bounded repair)"
);

#[typetag::serde(name = "simple")]
impl PathInterpolator for Simple {
    fn validate(&self) -> Result<(), SpecError> {
        if !(1..=4096).contains(&self.checkpoints) {
            return Err(SpecError::new(
                "checkpoints",
                format!("must be 1 to 4096, got {}", self.checkpoints),
            ));
        }
        Ok(())
    }

    fn prepare(
        &self,
        source: &[Point],
        target: &[Point],
        closed: bool,
    ) -> Result<Box<dyn Interpolation>, Error> {
        Ok(Box::new(SimpleInterpolation::new(
            source, target, closed, self, None,
        )?))
    }

    fn prepare_turning(
        &self,
        source: &[Point],
        target: &[Point],
        closed: bool,
        turn: f64,
    ) -> Result<Box<dyn Interpolation>, Error> {
        Ok(Box::new(SimpleInterpolation::new(
            source,
            target,
            closed,
            self,
            Some(turn),
        )?))
    }
}

/// A prepared `"simple"` interpolation.
#[derive(Clone, Debug)]
pub struct SimpleInterpolation {
    raw: Raw,
    ends_simple: bool,
    repair: Repair,
}

/// The intrinsic frames with the simplicity test.
#[derive(Clone, Debug)]
struct Raw {
    inner: IntrinsicInterpolation,
    closed: bool,
}

impl RepairFrames for Raw {
    type Frame = Vec<Point>;

    fn raw(&self, t: f64, out: &mut Vec<Point>) {
        self.inner.frame_into(t, out);
    }

    fn valid(&self, frame: &Vec<Point>) -> bool {
        is_simple(frame, self.closed)
    }

    fn blend(&self, a: &Vec<Point>, b: &Vec<Point>, s: f64, out: &mut Vec<Point>) {
        blend_points(a, b, s, out);
    }

    fn copy(&self, from: &Vec<Point>, out: &mut Vec<Point>) {
        out.clear();
        out.extend_from_slice(from);
    }
}

impl SimpleInterpolation {
    /// Prepares the intrinsic interpolation (the first edge turning on the branch nearest
    /// `turn` when given) and tests the two ends. Errors are the intrinsic interpolation's
    /// (vertex counts, non-finite coordinates), and a `checkpoints` out of range.
    ///
    /// ```
    /// use shapemorph_core::kurbo::Point;
    /// use shapemorph_simple::{Simple, SimpleInterpolation};
    /// let eight = [(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)].map(Point::from);
    /// let i = SimpleInterpolation::new(&eight, &eight, true, &Simple::default(), None)?;
    /// assert!(!i.ends_simple()); // frames are the intrinsic ones, with a note
    /// # Ok::<(), shapemorph_core::Error>(())
    /// ```
    pub fn new(
        source: &[Point],
        target: &[Point],
        closed: bool,
        params: &Simple,
        turn: Option<f64>,
    ) -> Result<Self, Error> {
        if let Err(e) = PathInterpolator::validate(params) {
            return Err(Error::Stage {
                stage: TAG.into(),
                message: e.to_string(),
            });
        }
        let inner = IntrinsicInterpolation::with_turn(source, target, closed, params.anchor, turn)
            .map_err(|e| match e {
                Error::Stage { message, .. } => Error::Stage {
                    stage: TAG.into(),
                    message,
                },
                e => e,
            })?;
        let ends_simple = is_simple(source, closed) && is_simple(target, closed);
        Ok(SimpleInterpolation {
            raw: Raw { inner, closed },
            ends_simple,
            repair: Repair::new(params.checkpoints),
        })
    }

    /// Whether both ends are simple: then every frame is.
    #[must_use]
    pub fn ends_simple(&self) -> bool {
        self.ends_simple
    }

    /// The underlying intrinsic interpolation.
    #[must_use]
    pub fn intrinsic(&self) -> &IntrinsicInterpolation {
        &self.raw.inner
    }

    /// Writes the frame at `t` into `out` and says how it was made: the intrinsic frame
    /// ([`Mended::Raw`], also whenever the ends are not simple), a blend or a held checkpoint.
    ///
    /// ```
    /// use shapemorph_core::{kurbo::Point, simplicity::Mended};
    /// use shapemorph_simple::{Simple, SimpleInterpolation};
    /// let a = [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (0.0, 1.0)].map(Point::from);
    /// let i = SimpleInterpolation::new(&a, &a, true, &Simple::default(), None)?;
    /// let mut out = Vec::new();
    /// assert_eq!(i.mended(0.3, &mut out), Mended::Raw);
    /// # Ok::<(), shapemorph_core::Error>(())
    /// ```
    pub fn mended(&self, t: f64, out: &mut Vec<Point>) -> Mended {
        if !self.ends_simple || !t.is_finite() {
            self.raw.raw(t, out);
            return Mended::Raw;
        }
        self.repair.frame_into(&self.raw, t, out)
    }
}

impl Interpolation for SimpleInterpolation {
    fn vertex_count(&self) -> usize {
        self.raw.inner.vertex_count()
    }

    fn frame_into(&self, t: f64, out: &mut Vec<Point>) {
        self.mended(t, out);
    }

    fn keeps_frames_simple(&self) -> bool {
        true
    }

    fn note(&self) -> Option<String> {
        (!self.ends_simple).then(|| {
            "a contour crosses itself at an end of the morph: its frames are the intrinsic ones, not kept simple"
                .to_owned()
        })
    }
}

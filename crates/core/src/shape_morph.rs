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

use kurbo::{BezPath, Point, Shape as _, Vec2};
use serde::{Deserialize, Serialize};
use smallvec::SmallVec;

use crate::analysis::{Analysis, ShapeAnalysis};
use crate::assign::{Assignment, ContourPair, PairOverride};
use crate::correspondence::{outline_vertices, CorrespondenceParams};
use crate::error::Error;
use crate::morph::{polygon_path, MatchedPair, Morph};
use crate::pose::Pose;
use crate::shape::{FillRule, Shape};
use crate::similarity::mean;

/// How the parts of a shape are placed relative to each other.
///
/// ```
/// use shapemorph_core::Placement;
/// assert_eq!(Placement::default(), Placement::Follow);
/// let p: Placement = serde_json::from_str("\"independent\"")?;
/// assert_eq!(p, Placement::Independent);
/// # Ok::<(), serde_json::Error>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Placement {
    /// Every part follows the measured motion of its reference (see the module docs).
    #[default]
    Follow,
    /// Every part is placed by its own interpolator (its vertex centroid moves on a straight
    /// line), as in tools that morph each subpath alone.
    Independent,
}

/// The `[contours]` section of a spec: the user's fixed pairs and the placement of parts.
///
/// ```
/// use shapemorph_core::{ContourParams, Placement};
/// let p: ContourParams = serde_json::from_str(r#"{"pairs": "0=1,1=0,2=-"}"#)?;
/// assert_eq!(p.pairs.to_string(), "0=1,1=0,2=-");
/// assert_eq!(p.placement, Placement::Follow);
/// # Ok::<(), serde_json::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ContourParams {
    /// Fixed pairs, `"SOURCE=TARGET,..."` with indices from 0 or `-` for no partner (GSAP's
    /// `shapeIndex`); the assigner pairs the contours it does not name.
    pub pairs: PairOverride,
    /// `"follow"` (default) or `"independent"`.
    pub placement: Placement,
    /// Weight of the position prior with which the contour pairs of a shape of several
    /// contours are matched (default 3; 0 turns it off, with what it brings below).
    ///
    /// - **The frame.** When the two shapes lie over each other under the assigner's
    ///   similarity refined on every paired outline (iterated closest points, also from
    ///   turned starts, so a nearly symmetric o or # is set right by its whole outline), that
    ///   refined frame; otherwise the anchor keeps the pipeline's own matching and the others
    ///   take the anchor's fitted frame. A hole takes its parent pair's fitted frame. Each pair
    ///   then uses the frame's turn with its own size ratio and centroids, so a small far dot
    ///   is not thrown off by a fraction of a degree of the whole.
    /// - **Virtual features.** The target's virtual features (which subdivide smooth arcs and
    ///   carry no shape) are replaced by the source's, mapped through that frame onto the
    ///   target: a round eye or dot goes where the whole shape takes it.
    /// - **The prior.** Each feature pair's distance in that frame, per target perimeter and
    ///   capped at 1, over the larger feature count, times this weight, is added to its
    ///   similarity cost (a quarter of it for two corners); reported costs leave it out.
    ///
    /// Measured by `eval multi` (120 glyphs and icons against rotated, reordered, resampled
    /// copies): feature pairs within 2.5% of the perimeter 100% clean / 99.1% under 0.1%
    /// noise, against 91.1% / 83.1% with the prior alone in the anchor's frame.
    pub position_prior: f64,
    /// Weight of the same prior for the anchor (the main outline) in the frame of no turn
    /// (the two outlines' box centres and sizes) when the two shapes do not lie over each
    /// other: an outline that its descriptors cannot orient (an O, a ring, a rounded plate)
    /// then turns less, where it costs at most a tenth more by the descriptors (default 0.5;
    /// 0 keeps the paper's rotation-free matching). It stops the keyhole -> ring and 0 -> 8
    /// examples turning (`eval strips-multi`).
    pub anchor_prior: f64,
}

impl Default for ContourParams {
    fn default() -> Self {
        ContourParams {
            pairs: PairOverride::default(),
            placement: Placement::Follow,
            position_prior: 3.0,
            anchor_prior: 0.5,
        }
    }
}

impl ContourParams {
    /// Checks the parameters; the error names the field.
    pub fn validate(&self) -> Result<(), crate::SpecError> {
        crate::check_range("position_prior", self.position_prior, 0.0, 100.0)?;
        crate::check_range("anchor_prior", self.anchor_prior, 0.0, 100.0)
    }
}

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

/// `a * b` for complex numbers held as vectors.
fn cmul(a: Vec2, b: Vec2) -> Vec2 {
    Vec2::new(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x)
}

/// `1 / a` for a complex number (0 for 0).
fn cinv(a: Vec2) -> Vec2 {
    let n = a.hypot2();
    if n > 0.0 && n.is_finite() {
        Vec2::new(a.x / n, -a.y / n)
    } else {
        Vec2::new(1.0, 0.0)
    }
}

/// Offsets interpolated by angle (the shorter way) and length; linearly when either is 0.
fn polar_lerp(a: Vec2, b: Vec2, t: f64) -> Vec2 {
    let (la, lb) = (a.hypot(), b.hypot());
    let tiny = 1e-12 * (la + lb);
    if la <= tiny || lb <= tiny {
        return a.lerp(b, t);
    }
    let (aa, ab) = (a.atan2(), b.atan2());
    let mut d = ab - aa;
    if d > std::f64::consts::PI {
        d -= std::f64::consts::TAU;
    } else if d < -std::f64::consts::PI {
        d += std::f64::consts::TAU;
    }
    Vec2::from_angle(aa + t * d) * (la + t * (lb - la))
}

/// The motion taking `rest` (centred) to `points`: `scale * e^{i rotation}` with the rotation
/// of least squares and the scale that matches the spreads.
fn motion(rest: &[Vec2], rest_norm: f64, unit: f64, points: &[Point]) -> (Vec2, Point) {
    let g = mean(points);
    if rest.len() != points.len() || rest_norm <= 0.0 || unit.is_nan() || unit <= 0.0 {
        return (Vec2::new(1.0, 0.0), g);
    }
    let (mut re, mut im, mut qq) = (0.0, 0.0, 0.0);
    for (p, q) in rest.iter().zip(points) {
        let b = (*q - g) / unit;
        re += p.x * b.x + p.y * b.y;
        im += p.x * b.y - p.y * b.x;
        qq += b.hypot2();
    }
    let len = re.hypot(im);
    let scale = (qq / rest_norm).sqrt();
    let rot = if len > 0.0 && len.is_finite() {
        Vec2::new(re / len, im / len)
    } else {
        Vec2::new(1.0, 0.0)
    };
    if scale.is_finite() {
        (rot * scale, g)
    } else {
        (rot, g)
    }
}

/// A point inside closed contour `j` of `shape` and outside its children, nearest to `near`:
/// `near` itself when it is; else the nearest of a 24 x 24 grid over the contour's box; else
/// the contour's vertex centroid.
fn interior_point(shape: &Shape, j: usize, near: Point) -> Point {
    let c = shape.contour(j);
    if !c.is_closed() {
        return near;
    }
    let path = c.to_bezpath();
    let holes: Vec<BezPath> = shape
        .children(j)
        .into_iter()
        .map(|k| shape.contour(k).to_bezpath())
        .collect();
    let inside = |p: Point| path.winding(p) != 0 && holes.iter().all(|h| h.winding(p) == 0);
    if inside(near) {
        return near;
    }
    let b = path.bounding_box();
    let n = 24;
    let mut best: Option<(f64, Point)> = None;
    for a in 0..n {
        for k in 0..n {
            let p = Point::new(
                b.x0 + b.width() * (a as f64 + 0.5) / n as f64,
                b.y0 + b.height() * (k as f64 + 0.5) / n as f64,
            );
            if inside(p) {
                let d = (p - near).hypot2();
                if best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, p));
                }
            }
        }
    }
    best.map_or_else(
        || {
            let coarse = CorrespondenceParams {
                curve_resolution: 0.01,
                ..CorrespondenceParams::default()
            };
            mean(&outline_vertices(c, &coarse))
        },
        |(_, p)| p,
    )
}

/// The anchor among the paired entries: the paired outermost contour of largest size (any
/// paired contour when no outermost one is paired).
pub(crate) fn anchor_part(assignment: &Assignment, ss: &Shape, paired: &[bool]) -> Option<usize> {
    let size = |k: usize| ss.contour(assignment.pairs[k].source.unwrap_or(0)).size();
    let mut anchor: Option<usize> = None;
    for k in (0..assignment.pairs.len()).filter(|&k| paired[k]) {
        let i = assignment.pairs[k].source.unwrap_or(0);
        let root = ss.parent(i).is_none();
        let better = match anchor {
            None => true,
            Some(a) => {
                let ai = assignment.pairs[a].source.unwrap_or(0);
                let a_root = ss.parent(ai).is_none();
                (root && !a_root) || (root == a_root && size(k) > size(a))
            }
        };
        if better {
            anchor = Some(k);
        }
    }
    anchor
}

impl ShapeMorph {
    pub(crate) fn new(
        source: ShapeAnalysis,
        target: ShapeAnalysis,
        assignment: Assignment,
        morphs: Vec<Option<Morph>>,
        params: &ContourParams,
        correspondence: &CorrespondenceParams,
        pose: Pose,
    ) -> Result<ShapeMorph, Error> {
        let (ss, ts) = (source.shape(), target.shape());
        let n = assignment.pairs.len();
        // Frame part of each source and each target contour.
        let mut part_of_source = vec![usize::MAX; ss.len()];
        let mut part_of_target = vec![usize::MAX; ts.len()];
        for (k, p) in assignment.pairs.iter().enumerate() {
            if let Some(i) = p.source {
                part_of_source[i] = k;
            }
            if let Some(j) = p.target {
                part_of_target[j] = k;
            }
        }
        let mut kinds: Vec<PartKind> = Vec::with_capacity(n);
        for (p, m) in assignment.pairs.iter().zip(morphs) {
            kinds.push(match (p.source, p.target, m) {
                (Some(_), Some(_), Some(m)) => PartKind::Paired(Box::new(m)),
                (Some(i), None, _) => PartKind::Vanishing {
                    rest: outline_vertices(ss.contour(i), correspondence),
                },
                (None, Some(j), _) => PartKind::Appearing {
                    rest: outline_vertices(ts.contour(j), correspondence),
                },
                _ => {
                    return Err(Error::Internal(
                        "a contour pair without its morph".to_owned(),
                    ))
                }
            });
        }
        let paired_flags: Vec<bool> = kinds
            .iter()
            .map(|k| matches!(k, PartKind::Paired(_)))
            .collect();
        let paired = |k: usize| paired_flags[k];
        let anchor = anchor_part(&assignment, ss, &paired_flags);
        // References: the nearest paired part up the parent chain, else the anchor, else the
        // whole.
        let follow = params.placement == Placement::Follow;
        // Two shapes drawn in one frame: a part that is the same at both ends stays where it
        // is, whatever its reference does.
        let at_rest: Vec<bool> = kinds
            .iter()
            .map(|k| pose == Pose::Keep && matches!(k, PartKind::Paired(m) if m.is_at_rest()))
            .collect();
        let mut references: Vec<Reference> = Vec::with_capacity(n);
        for (k, p) in assignment.pairs.iter().enumerate() {
            if !follow || Some(k) == anchor || at_rest[k] {
                references.push(Reference::Own);
                continue;
            }
            let mut r: Option<usize> = None;
            let mut up = match (p.source, p.target) {
                (Some(i), _) => ss.parent(i).map(|q| part_of_source[q]),
                (None, Some(j)) => ts.parent(j).map(|q| part_of_target[q]),
                _ => None,
            };
            while let Some(q) = up {
                if paired(q) {
                    r = Some(q);
                    break;
                }
                let pq = &assignment.pairs[q];
                up = match (pq.source, pq.target) {
                    (Some(i), _) => ss.parent(i).map(|x| part_of_source[x]),
                    (None, Some(j)) => ts.parent(j).map(|x| part_of_target[x]),
                    _ => None,
                };
            }
            references.push(match r.or(anchor) {
                Some(q) => Reference::Part(q),
                None => Reference::Whole,
            });
        }
        // Frames 0 and 1 of the paired parts, their centroids and (for references) motions.
        let mut frames0: Vec<Vec<Point>> = Vec::with_capacity(n);
        let mut frames1: Vec<Vec<Point>> = Vec::with_capacity(n);
        for k in &kinds {
            match k {
                PartKind::Paired(m) => {
                    frames0.push(m.frame(0.0));
                    frames1.push(m.frame(1.0));
                }
                PartKind::Vanishing { rest } | PartKind::Appearing { rest } => {
                    frames0.push(rest.clone());
                    frames1.push(rest.clone());
                }
            }
        }
        let is_reference: Vec<bool> = (0..n)
            .map(|k| references.contains(&Reference::Part(k)))
            .collect();
        let mut parts: Vec<Part> = Vec::with_capacity(n);
        let mut slots = 0usize;
        for (k, kind) in kinds.into_iter().enumerate() {
            let closed = match (assignment.pairs[k].source, assignment.pairs[k].target) {
                (Some(i), _) => ss.contour(i).is_closed(),
                (None, Some(j)) => ts.contour(j).is_closed(),
                _ => true,
            };
            let (rest0, rest0_norm, rest0_unit, motion1, slot) = if is_reference[k] {
                let g0 = mean(&frames0[k]);
                // In units of the largest coordinate, so that squares neither over- nor
                // underflow.
                let unit = frames0[k]
                    .iter()
                    .map(|p| (p.x - g0.x).abs().max((p.y - g0.y).abs()))
                    .fold(0.0, f64::max);
                let unit = if unit > 0.0 && unit.is_finite() {
                    unit
                } else {
                    1.0
                };
                let rest: Vec<Vec2> = frames0[k].iter().map(|p| (*p - g0) / unit).collect();
                let norm: f64 = rest.iter().map(|v| v.hypot2()).sum();
                let (m1, _) = motion(&rest, norm, unit, &frames1[k]);
                slots += 1;
                (rest, norm, unit, m1, Some(slots - 1))
            } else {
                (Vec::new(), 0.0, 1.0, Vec2::new(1.0, 0.0), None)
            };
            parts.push(Part {
                centre0: mean(&frames0[k]),
                centre1: mean(&frames1[k]),
                kind,
                closed,
                reference: references[k],
                offset0: Vec2::ZERO,
                offset1: Vec2::ZERO,
                rest0,
                rest0_norm,
                rest0_unit,
                motion1,
                slot,
            });
        }
        let whole = assignment.transform;
        let whole_pivot = ss.bounding_box().center();
        let whole1 = Vec2::from_angle(whole.rotation) * whole.scale;
        // The reference's centroid at both ends and its motion at t = 1.
        let ref_ends = |parts: &[Part], r: Reference| -> (Point, Point, Vec2) {
            match r {
                Reference::Part(q) => (parts[q].centre0, parts[q].centre1, parts[q].motion1),
                Reference::Whole | Reference::Own => {
                    (whole_pivot, whole.apply(whole_pivot), whole1)
                }
            }
        };
        // Points where unpaired contours end (vanishing) or start (appearing), and the
        // orientation of appearing contours.
        for k in 0..n {
            let pair = assignment.pairs[k];
            let r = parts[k].reference;
            let (g0, g1, m1) = ref_ends(&parts, r);
            match &parts[k].kind {
                PartKind::Vanishing { .. } => {
                    let c = parts[k].centre0;
                    let mut dest = g1 + cmul(m1, c - g0);
                    // A hole closes inside its parent's partner.
                    let i = pair.source.unwrap_or(0);
                    if let Some(j) = ss
                        .parent(i)
                        .and_then(|q| assignment.pairs[part_of_source[q]].target)
                    {
                        dest = interior_point(ts, j, dest);
                    }
                    // Past the range of doubles: it closes where it is.
                    parts[k].centre1 = if dest.is_finite() {
                        dest
                    } else {
                        parts[k].centre0
                    };
                }
                PartKind::Appearing { .. } => {
                    let c = parts[k].centre1;
                    let mut origin = g0 + cmul(cinv(m1), c - g1);
                    let j = pair.target.unwrap_or(0);
                    if let Some(i) = ts
                        .parent(j)
                        .and_then(|q| assignment.pairs[part_of_target[q]].source)
                    {
                        origin = interior_point(ss, i, origin);
                    }
                    parts[k].centre0 = if origin.is_finite() {
                        origin
                    } else {
                        parts[k].centre1
                    };
                    // Under the non-zero rule the frame keeps the source's directions: turn an
                    // appearing contour so that it runs against (or with) its reference as it
                    // does in the target.
                    if let Reference::Part(q) = r {
                        let pq = assignment.pairs[q];
                        if let (Some(si), Some(tj)) = (pq.source, pq.target) {
                            let a = ss.contour(si).signed_area() >= 0.0;
                            let b = ts.contour(tj).signed_area() >= 0.0;
                            if a != b && parts[k].closed {
                                if let PartKind::Appearing { rest } = &mut parts[k].kind {
                                    rest[1..].reverse();
                                }
                            }
                        }
                    }
                }
                PartKind::Paired(_) => {}
            }
            let (c0, c1) = (parts[k].centre0, parts[k].centre1);
            parts[k].offset0 = c0 - g0;
            parts[k].offset1 = cmul(cinv(m1), c1 - g1);
            if !(parts[k].offset0.is_finite() && parts[k].offset1.is_finite()) {
                parts[k].reference = Reference::Own;
            }
        }
        // Build order: a reference before its followers.
        let mut order: Vec<usize> = Vec::with_capacity(n);
        let mut placed = vec![false; n];
        while order.len() < n {
            let before = order.len();
            for k in 0..n {
                if placed[k] {
                    continue;
                }
                let ready = match parts[k].reference {
                    Reference::Part(q) => placed[q],
                    _ => true,
                };
                if ready {
                    placed[k] = true;
                    order.push(k);
                }
            }
            if order.len() == before {
                return Err(Error::Internal("contour references form a cycle".into()));
            }
        }
        let fill_rule = ss.fill_rule();
        let mut morph = ShapeMorph {
            source,
            target,
            assignment,
            parts,
            order,
            references: slots,
            pivot: whole_pivot,
            fill_rule,
            guard: None,
        };
        morph.guard = crate::shape_simplicity::ShapeGuard::new(&morph);
        Ok(morph)
    }

    /// The source shape's analysis.
    #[must_use]
    pub fn source(&self) -> &ShapeAnalysis {
        &self.source
    }

    /// The target shape's analysis.
    #[must_use]
    pub fn target(&self) -> &ShapeAnalysis {
        &self.target
    }

    /// The contour assignment, in frame order.
    #[must_use]
    pub fn assignment(&self) -> &Assignment {
        &self.assignment
    }

    /// The contour pairs with their costs, in frame order: entry `k` is frame contour `k`.
    #[must_use]
    pub fn pairs(&self) -> &[ContourPair] {
        &self.assignment.pairs
    }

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

    /// The frame at `t`, clamped to `[0, 1]` (NaN is taken as 0, the source; see
    /// [`Morph::frame`]): one point list per contour.
    #[must_use]
    pub fn frame(&self, t: f64) -> Vec<Vec<Point>> {
        let mut out = Vec::new();
        self.frame_into(t, &mut out);
        out
    }

    /// Writes the frame at `t` into `out` (one list per contour, replacing its contents). No
    /// allocation once `out` holds room for every contour's vertices, for shapes in which at
    /// most 8 contours are followed by others.
    pub fn frame_into(&self, t: f64, out: &mut Vec<Vec<Point>>) {
        self.frame_mended(t, out);
    }

    /// The frame at `t` as the parts' interpolations and the placement make it, before any
    /// repair of the whole frame (`t` clamped to `[0, 1]`).
    pub(crate) fn raw_frame_into(&self, t: f64, out: &mut Vec<Vec<Point>>) {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        out.resize_with(self.parts.len(), Vec::new);
        let mut motions: SmallVec<[(Vec2, Point); 8]> =
            SmallVec::from_elem((Vec2::new(1.0, 0.0), Point::ORIGIN), self.references);
        let whole = self.assignment.transform;
        let pivot = self.pivot;
        for &k in &self.order {
            let part = &self.parts[k];
            let buf = &mut out[k];
            let (z, g) = match part.reference {
                Reference::Own => (Vec2::new(1.0, 0.0), Point::ORIGIN),
                Reference::Part(q) => {
                    let slot = self.parts[q].slot.unwrap_or(0);
                    motions[slot]
                }
                Reference::Whole => {
                    let s = whole.partial(t, pivot);
                    (Vec2::from_angle(s.rotation) * s.scale, s.apply(pivot))
                }
            };
            let placed = g + cmul(z, polar_lerp(part.offset0, part.offset1, t));
            // Placed by its reference, unless that overflows (parts of wildly different
            // sizes near the limits of double precision): then on its own.
            let followed = part.reference != Reference::Own && placed.is_finite() && z.is_finite();
            self.write_part(part, t, buf, followed.then_some((z, placed)));
            if followed && !buf.iter().all(|p| p.is_finite()) {
                self.write_part(part, t, buf, None);
            }
            if let Some(slot) = part.slot {
                motions[slot] = motion(&part.rest0, part.rest0_norm, part.rest0_unit, buf);
            }
        }
    }

    /// Writes part `part` at `t` into `buf`: placed at `placed` and turned and scaled by `z`
    /// (its reference's motion) when `follow` is given, else where its own interpolation (or
    /// a straight line, for a part without a partner) puts it.
    fn write_part(&self, part: &Part, t: f64, buf: &mut Vec<Point>, follow: Option<(Vec2, Point)>) {
        let whole = self.assignment.transform;
        match &part.kind {
            PartKind::Paired(m) => {
                m.frame_into(t, buf);
                if let Some((_, placed)) = follow {
                    if t > 0.0 && t < 1.0 {
                        let shift = placed - mean(buf);
                        for p in buf.iter_mut() {
                            *p += shift;
                        }
                    }
                }
            }
            PartKind::Vanishing { rest } => {
                buf.clear();
                if t == 0.0 {
                    buf.extend_from_slice(rest);
                } else {
                    let (zz, at) = match follow {
                        Some((z, placed)) => (z * (1.0 - t), placed),
                        None => (Vec2::new(1.0 - t, 0.0), part.centre0.lerp(part.centre1, t)),
                    };
                    let c = part.centre0;
                    buf.extend(rest.iter().map(|p| at + cmul(zz, *p - c)));
                }
            }
            PartKind::Appearing { rest } => {
                buf.clear();
                if t == 1.0 {
                    buf.extend_from_slice(rest);
                } else {
                    let (zz, at) = match follow {
                        Some((z, placed)) => {
                            let m1 = match part.reference {
                                Reference::Part(q) => self.parts[q].motion1,
                                _ => Vec2::from_angle(whole.rotation) * whole.scale,
                            };
                            (cmul(z, cinv(m1)) * t, placed)
                        }
                        None => (Vec2::new(t, 0.0), part.centre0.lerp(part.centre1, t)),
                    };
                    let c = part.centre1;
                    buf.extend(rest.iter().map(|p| at + cmul(zz, *p - c)));
                }
            }
        }
    }

    /// The frame at `t` as one kurbo path, every contour a subpath (closed ones with
    /// `ClosePath`), in frame order.
    #[must_use]
    pub fn frame_path(&self, t: f64) -> BezPath {
        let mut path = BezPath::new();
        for (k, c) in self.frame(t).iter().enumerate() {
            path.extend(polygon_path(c, self.parts[k].closed));
        }
        path
    }

    /// The frame at `t` as cubic Béziers within `tolerance` (input units), every contour a
    /// subpath in frame order, corners kept as corners (see [`Morph::frame_bezpath`], also for
    /// a `tolerance` that is not a positive finite number). A vanished contour is a
    /// degenerate subpath (`MoveTo`, `ClosePath`).
    #[must_use]
    pub fn frame_bezpath(&self, t: f64, tolerance: f64) -> BezPath {
        let mut path = BezPath::new();
        for (k, c) in self.frame(t).iter().enumerate() {
            crate::curves::fit_into(c, self.parts[k].closed, tolerance, &mut path);
        }
        path
    }

    /// The frames at `ts` as cubic Béziers of one command structure, every contour a
    /// subpath fitted compatibly across the frames (see [`Morph::frames_bezpath`]).
    #[must_use]
    pub fn frames_bezpath(&self, ts: &[f64], tolerance: f64) -> Vec<BezPath> {
        let frames: Vec<Vec<Vec<Point>>> = ts.iter().map(|&t| self.frame(t)).collect();
        let closed: Vec<bool> = self.parts.iter().map(|p| p.closed).collect();
        crate::curves::fit_compatible_contours(&frames, &closed, tolerance)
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

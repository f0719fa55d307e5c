//! `"intrinsic"`: Sederberg, Gao, Wang & Mu's intrinsic interpolation (SIGGRAPH 1993), the
//! vertex-path method the paper uses to generate its in-between shapes (paper §4).
//!
//! Instead of blending vertex positions, a frame blends the *intrinsic* description of the two
//! polygons: edge lengths `L_i` and signed turning angles `θ_i` are interpolated linearly, the
//! heading of the first edge along the shorter arc, and the polygon is rebuilt from the
//! headings (running sums of the turning angles) and the lengths. A closed polygon rebuilt that
//! way does not close in general: the edge lengths are tweaked by the least weighted change that
//! closes it (closed form below). The frame is then placed by its vertex centroid (default) or
//! its first vertex.
//!
//! Conventions settled here (Sederberg et al. leave them open):
//! - **Zero-length edges** (duplicate consecutive vertices, which a correspondence produces):
//!   an edge shorter than `1e-12` of the polygon's longest edge has no direction of its own and
//!   takes the direction of the previous edge that has one (cyclically for a closed polygon; the
//!   leading edges of an open polygon take the next one's; all edges degenerate: `+x`). Its
//!   turning angle in is then 0 and the whole turn happens after it, so no angle is undefined.
//! - **Turning-angle totals** of a closed polygon are `2π` times its turning number. When the
//!   totals of the two polygons differ (an angle wrapped past `±π`, or the turning numbers
//!   differ), the target's angles are shifted by `±2π` at as many vertices as needed, each time
//!   at the vertex whose turning angle then sweeps the least (`|θ^A - θ^B|` after the shift;
//!   that is the vertex that wrapped, e.g. `+170°` against `-170°` becomes a 20° sweep). Without
//!   this the closing vertex would spin a full turn. Open polygons have no closure constraint:
//!   their totals are left as they are (a different total is a real bend).
//! - **Singular closing system** (all headings parallel, or nearly so: the determinant of the
//!   2x2 normal matrix below `1e-12 (E + G)²`, a rotation-invariant measure): that frame is the
//!   per-vertex linear blend.
//!
//! A frame is two passes over the edges: the unit headings (one `sin_cos` each, from a table
//! of 512 angles and two short polynomials, within 1.1e-16 of std's) together with the closing
//! sums, then the running sums that place the vertices. On x86-64 both run two edges at a time
//! in SSE2 lanes (with the AVX encoding where the CPU has it), doing the same operations in the
//! same order as the scalar code that every other platform runs, so a frame is the same bits
//! everywhere, as long as its headings stay below 8192 radians (more than 1300 turns: past
//! that the frame takes the platform's `sin_cos`).

use std::f64::consts::{PI, TAU};

use kurbo::{Point, Vec2};
use serde::{Deserialize, Serialize};
use shapemorph_core::{Error, Interpolation, PathInterpolator};

mod lanes;
mod sincos;

const TAG: &str = "intrinsic";

/// An edge shorter than this fraction of the polygon's longest edge has no direction of its own.
const ZERO_EDGE: f64 = 1e-12;

/// Edge lengths of the two polygons "agree" (uniform weights) when no edge length changes by
/// more than this fraction of the longest edge.
const LENGTHS_AGREE: f64 = 1e-12;

/// `L_tol` as a fraction of the largest edge-length change (Sederberg et al. 1993).
const L_TOL: f64 = 1e-4;

/// The closing system is singular when `E G - F² <= SINGULAR (E + G)²`.
const SINGULAR: f64 = 1e-12;
/// Weight factor (on `W_i²`) of an edge that the least-change closing would flip (give a
/// negative length): the closing is solved again with such edges nearly pinned to their
/// interpolated length, so the change goes to the others.
const PINNED: f64 = 1e-6;

/// How much larger than the first solve's largest length change the pinned solve's may be.
/// Measured by `eval quality` (MPEG-7 pairs, share of in-between frames without
/// self-intersection, same class / cross class): no pinning 92.4 / 80.3, growth 1: 93.2 / 82.5,
/// growth 2: 94.1 / 83.5.
const PIN_GROWTH: f64 = 2.0;

/// Where a frame is placed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Anchor {
    /// The frame's vertex centroid is the linear blend of the two polygons' vertex centroids.
    #[default]
    Centroid,
    /// Vertex 0 moves linearly from the source's vertex 0 to the target's (Sederberg et al.).
    FirstVertex,
}

/// Intrinsic interpolation of edge lengths and turning angles (Sederberg et al. 1993).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Intrinsic {
    /// Placement of every frame: `"centroid"` (default) or `"first-vertex"`.
    pub anchor: Anchor,
}

shapemorph_core::register_stage!(
    Interpolator,
    "intrinsic",
    "Sederberg's intrinsic interpolation of edge lengths and turning angles"
);

#[typetag::serde(name = "intrinsic")]
impl PathInterpolator for Intrinsic {
    fn prepare(
        &self,
        source: &[Point],
        target: &[Point],
        closed: bool,
    ) -> Result<Box<dyn Interpolation>, Error> {
        Ok(Box::new(IntrinsicInterpolation::new(
            source,
            target,
            closed,
            self.anchor,
        )?))
    }

    fn prepare_turning(
        &self,
        source: &[Point],
        target: &[Point],
        closed: bool,
        turn: f64,
    ) -> Result<Box<dyn Interpolation>, Error> {
        Ok(Box::new(IntrinsicInterpolation::with_turn(
            source,
            target,
            closed,
            self.anchor,
            Some(turn),
        )?))
    }
}

/// What a frame needs of one edge, all computed once: length `L_i(t) = l + t dl`, closing
/// weight `W_i²` (normalised so the largest is 1). The heading `α_i(t) = a_i + t b_i` is kept
/// apart ([`Headings`]), so the frame's trigonometric loop reads two dense arrays.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Edge {
    l: f64,
    dl: f64,
    w2: f64,
}

/// A prepared intrinsic interpolation.
#[derive(Clone, Debug, PartialEq)]
pub struct IntrinsicInterpolation {
    source: Vec<Point>,
    target: Vec<Point>,
    closed: bool,
    anchor: Anchor,
    edges: Vec<Edge>,
    headings: Headings,
    centroid_source: Point,
    centroid_target: Point,
    /// Number of `±2π` shifts made to reconcile the turning-angle totals (signed).
    shifts: i64,
}

/// Edge headings `α_i(t) = a_i + t b_i`, as two arrays, with the largest `|a_i|` and `|b_i|`:
/// where `max |a| + |t| max |b|` is below the fast `sin_cos`'s bound, a frame's loop over the
/// headings has no branch.
#[derive(Clone, Debug, PartialEq)]
struct Headings {
    a: Vec<f64>,
    b: Vec<f64>,
    max_a: f64,
    max_b: f64,
}

impl Headings {
    /// Writes the unit vector `(cos α_i(t), sin α_i(t))` of every heading into `out`.
    fn units_into(&self, t: f64, out: &mut Vec<Point>) {
        if self.fast(t) {
            out.resize(self.a.len(), Point::ZERO);
            let done = lanes::units(&self.a, &self.b, t, out);
            self.rest_into(done, t, out);
        } else {
            out.clear();
            out.extend(self.a.iter().zip(&self.b).map(|(&a, &b)| {
                let (sin, cos) = sincos::sin_cos(a + t * b);
                Point::new(cos, sin)
            }));
        }
    }

    /// Whether every heading at `t` is in the fast `sin_cos`'s range (false for a NaN or
    /// infinite `t`).
    fn fast(&self, t: f64) -> bool {
        self.max_a + t.abs() * self.max_b < sincos::REDUCTION_BOUND
    }

    /// The unit headings from `done` on, where [`Headings::fast`]; `out` has room for all.
    fn rest_into(&self, done: usize, t: f64, out: &mut [Point]) {
        let rest = out.iter_mut().zip(self.a.iter().zip(&self.b)).skip(done);
        for (u, (&a, &b)) in rest {
            let (sin, cos) = sincos::reduced(a + t * b);
            *u = Point::new(cos, sin);
        }
    }
}

/// Polygons of at least this many vertices analyse their two sides in parallel.
const PARALLEL_VERTICES: usize = 8192;

/// The intrinsic description of one polygon.
struct Intrinsics {
    len: Vec<f64>,
    /// Edge headings in `[-π, π]` (zero-length edges inherit theirs).
    heading: Vec<f64>,
    /// `θ_i`: turn from edge `i - 1` to edge `i`, in `(-π, π]` (closed: `θ_0` from the last
    /// edge; open: `θ_0 = 0`, unused).
    turn: Vec<f64>,
}

fn stage_error(message: String) -> Error {
    Error::Stage {
        stage: TAG.into(),
        message,
    }
}

/// `x` (in `[-2π, 2π]`) moved into `(-π, π]`: the shorter arc.
fn shorter_arc(x: f64) -> f64 {
    if x > PI {
        x - TAU
    } else if x <= -PI {
        x + TAU
    } else {
        x
    }
}

fn intrinsics(points: &[Point], closed: bool) -> Intrinsics {
    let n = points.len();
    let m = if closed { n } else { n - 1 };
    let vec: Vec<Vec2> = (0..m).map(|i| points[(i + 1) % n] - points[i]).collect();
    let len: Vec<f64> = vec.iter().map(|d| edge_length(*d)).collect();
    let longest = len.iter().copied().fold(0.0, f64::max);
    let has_dir = |i: usize| len[i] > ZERO_EDGE * longest && len[i] > 0.0;
    let mut dir: Vec<Option<Vec2>> = (0..m)
        // By components: kurbo divides by multiplying with `1 / len`, infinite for a
        // subnormal length.
        .map(|i| has_dir(i).then(|| Vec2::new(vec[i].x / len[i], vec[i].y / len[i])))
        .collect();
    // Zero-length edges take the previous direction (module docs).
    match (0..m).find(|&i| dir[i].is_some()) {
        None => dir.iter_mut().for_each(|d| *d = Some(Vec2::new(1.0, 0.0))),
        Some(first) => {
            let mut last = dir[first];
            let start = if closed { first } else { 0 };
            for k in 0..m {
                let i = (start + k) % m;
                if !closed && i < first {
                    dir[i] = dir[first];
                } else if dir[i].is_none() {
                    dir[i] = last;
                } else {
                    last = dir[i];
                }
            }
        }
    }
    let dir: Vec<Vec2> = dir
        .into_iter()
        .map(|d| d.unwrap_or(Vec2::new(1.0, 0.0)))
        .collect();
    let heading: Vec<f64> = dir.iter().map(|u| u.y.atan2(u.x)).collect();
    // The turns from the headings (one `atan2` an edge, not two): within a few ulps of
    // `turn(dir[i - 1], dir[i])`, and the headings only take their branch from them.
    let turn = (0..m)
        .map(|i| match i {
            0 if closed => heading_turn(heading[m - 1], heading[0]),
            0 => 0.0,
            _ => heading_turn(heading[i - 1], heading[i]),
        })
        .collect();
    Intrinsics { len, heading, turn }
}

/// The turn from heading `a` to heading `b` (both in `[-π, π]`), in `(-π, π]`.
fn heading_turn(a: f64, b: f64) -> f64 {
    shorter_arc(b - a)
}

/// The length of edge vector `d`: the root of the squares where that can neither overflow
/// nor underflow, else `f64::hypot` (edges of 1e300 or 1e-300 would overflow to infinity or
/// underflow to zero; the library call is several times slower).
fn edge_length(d: Vec2) -> f64 {
    let big = d.x.abs().max(d.y.abs());
    if (1e-140..=1e140).contains(&big) {
        (d.x * d.x + d.y * d.y).sqrt()
    } else {
        d.x.hypot(d.y)
    }
}

/// Shifts target turning angles by `±2π` until the totals agree (closed polygons, module
/// docs); returns the signed number of shifts. Each vertex is shifted at most once (enough:
/// `|Σθ^A - Σθ^B| < 2π m`), the vertices whose shifted angle sweeps least first.
fn reconcile(turn_a: &[f64], turn_b: &mut [f64]) -> i64 {
    let total_a: f64 = turn_a.iter().sum();
    let total_b: f64 = turn_b.iter().sum();
    let k = ((total_a - total_b) / TAU).round();
    if k == 0.0 || !k.is_finite() {
        return 0;
    }
    let step = TAU * k.signum();
    let count = (k.abs() as usize).min(turn_b.len());
    let sweep = |j: usize| (turn_b[j] + step - turn_a[j]).abs();
    let mut order: Vec<usize> = (0..turn_b.len()).collect();
    order.sort_by(|&i, &j| sweep(i).total_cmp(&sweep(j)).then(i.cmp(&j)));
    for &j in &order[..count] {
        turn_b[j] += step;
    }
    count as i64 * k.signum() as i64
}

/// Heading `h` unwrapped to the branch nearest `near` (`h + 2πk`).
fn unwrap_near(h: f64, near: f64) -> f64 {
    h + TAU * ((near - h) / TAU).round()
}

/// The vertex centroid. Where the plain sum overflows (coordinates near the largest double,
/// many of them), the mean of the coordinates each divided by the count.
fn centroid(points: &[Point]) -> Point {
    let n = points.len() as f64;
    let sum = points.iter().fold(Vec2::ZERO, |s, p| s + p.to_vec2());
    let mean = (sum / n).to_point();
    if mean.x.is_finite() && mean.y.is_finite() {
        return mean;
    }
    points.iter().fold(Point::ZERO, |m, p| m + p.to_vec2() / n)
}

/// `a` blended into `b` at `t` (kurbo's `lerp`); where `b - a` overflows (the two on opposite
/// sides near the largest double), `(1 - t) a + t b`.
fn blend(a: Point, b: Point, t: f64) -> Point {
    let p = a.lerp(b, t);
    if p.x.is_finite() && p.y.is_finite() {
        return p;
    }
    Point::new((1.0 - t) * a.x + t * b.x, (1.0 - t) * a.y + t * b.y)
}

/// Sums over the edges of one frame, gathered in the first pass: `E, F, G` and the length
/// sums `Σ L cos`, `Σ L sin` close the polygon.
#[derive(Clone, Copy, Debug, Default)]
struct Sums {
    e: f64,
    f: f64,
    g: f64,
    lc: f64,
    ls: f64,
}

impl Sums {
    /// Adds an edge of weight `W² = w2` and heading `(cos, sin)` to `E, F, G`.
    #[inline]
    fn add_weight(&mut self, w2: f64, cos: f64, sin: f64) {
        let (wc, ws) = (w2 * cos, w2 * sin);
        self.e += wc * cos;
        self.f += ws * cos;
        self.g += ws * sin;
    }
}

/// The closing multipliers.
#[derive(Clone, Copy, Debug)]
struct Solution {
    lambda1: f64,
    lambda2: f64,
    /// The multipliers of a first solve whose flipped edges this one pins (see [`PINNED`]).
    pin: Option<(f64, f64)>,
}

impl IntrinsicInterpolation {
    /// Checks the polygons (same vertex count, at least 3 closed / 2 open, finite coordinates)
    /// and computes everything a frame needs.
    pub fn new(
        source: &[Point],
        target: &[Point],
        closed: bool,
        anchor: Anchor,
    ) -> Result<Self, Error> {
        IntrinsicInterpolation::with_turn(source, target, closed, anchor, None)
    }

    /// As [`IntrinsicInterpolation::new`], with the first edge's heading turning on the branch
    /// nearest `turn` (radians) instead of the shorter arc, when given: the parts of a shape
    /// then turn the same way round (two halves of a 180° turn could each take either way).
    pub fn with_turn(
        source: &[Point],
        target: &[Point],
        closed: bool,
        anchor: Anchor,
        turn: Option<f64>,
    ) -> Result<Self, Error> {
        let min = if closed { 3 } else { 2 };
        if source.len() != target.len() || source.len() < min {
            return Err(stage_error(format!(
                "needs two polygons of the same vertex count (at least {min} {}), got {} and {}",
                if closed { "closed" } else { "open" },
                source.len(),
                target.len()
            )));
        }
        for (name, poly) in [("source", source), ("target", target)] {
            if let Some(i) = poly
                .iter()
                .position(|p| !(p.x.is_finite() && p.y.is_finite()))
            {
                return Err(stage_error(format!(
                    "{name} vertex {i} has a non-finite coordinate ({}, {})",
                    poly[i].x, poly[i].y
                )));
            }
        }
        let n = source.len();
        // Big polygons: the two sides side by side.
        let (a, mut b) = if n >= PARALLEL_VERTICES {
            shapemorph_core::parallel::join(
                || intrinsics(source, closed),
                || intrinsics(target, closed),
            )
        } else {
            (intrinsics(source, closed), intrinsics(target, closed))
        };
        // Centroid sums weight lengths by up to `n`: keep them finite.
        let perimeter = a.len.iter().chain(&b.len).sum::<f64>();
        if !(perimeter * n as f64).is_finite() {
            return Err(stage_error(
                "the polygons' size overflows double precision".into(),
            ));
        }
        let shifts = if closed {
            reconcile(&a.turn, &mut b.turn)
        } else {
            0
        };

        // Headings: α_0 along the shorter arc (or the branch nearest the turn asked for), then running sums of the turning angles. Each
        // running sum is snapped to the branch of the edge's own heading at t = 0 and t = 1, so
        // the prefix sums' rounding does not drift and the ends reproduce the inputs.
        let m = a.len.len();
        let raw0 = b.heading[0] - a.heading[0];
        let delta0 = match turn {
            Some(t) if t.is_finite() => unwrap_near(raw0, t),
            _ => shorter_arc(raw0),
        };
        let (mut sum_a, mut sum_b) = (a.heading[0], a.heading[0] + delta0);
        let longest = a.len.iter().chain(&b.len).copied().fold(0.0, f64::max);
        let max_change = (0..m)
            .map(|i| (b.len[i] - a.len[i]).abs())
            .fold(0.0, f64::max);
        let uniform = max_change <= LENGTHS_AGREE * longest;
        let mut headings = Headings {
            a: Vec::with_capacity(m),
            b: Vec::with_capacity(m),
            max_a: 0.0,
            max_b: 0.0,
        };
        let edges = (0..m)
            .map(|i| {
                if i > 0 {
                    sum_a += a.turn[i];
                    sum_b += b.turn[i];
                }
                let ha = unwrap_near(a.heading[i], sum_a);
                let hb = unwrap_near(b.heading[i], sum_b);
                let dl = b.len[i] - a.len[i];
                // W_i = max(|ΔL_i|, L_tol), L_tol = 1e-4 max |ΔL| (Sederberg et al. 1993),
                // divided by max |ΔL|; uniform when the lengths agree.
                let w2 = if uniform {
                    1.0
                } else {
                    (dl.abs() / max_change).max(L_TOL).powi(2)
                };
                headings.a.push(ha);
                headings.b.push(hb - ha);
                headings.max_a = headings.max_a.max(ha.abs());
                headings.max_b = headings.max_b.max((hb - ha).abs());
                Edge {
                    l: a.len[i],
                    dl,
                    w2,
                }
            })
            .collect();
        Ok(IntrinsicInterpolation {
            source: source.to_vec(),
            target: target.to_vec(),
            closed,
            anchor,
            edges,
            headings,
            centroid_source: centroid(source),
            centroid_target: centroid(target),
            shifts,
        })
    }

    /// The signed number of `±2π` shifts that reconciled the turning-angle totals (0 when the
    /// totals agreed; always 0 for open polygons).
    #[must_use]
    pub fn angle_shifts(&self) -> i64 {
        self.shifts
    }

    /// The frame at `t` by the formula, also at `t = 0` and `t = 1` (where
    /// [`Interpolation::frame_into`] returns the stored inputs exactly). Does not allocate once
    /// `out` has room for the vertices.
    pub fn formula_frame_into(&self, t: f64, out: &mut Vec<Point>) {
        let sums = self.first_pass(t, out);
        let Some(first) = self.solve(&sums) else {
            return self.linear_into(t, out);
        };
        // Optimistic: the least-change closing flips no edge (the usual case), so the frame is
        // built at once and the least length checked on the way; where it did flip one, the
        // headings are computed again and the closing pins the flipped edges.
        let least = self.second_pass(t, &first, out);
        if self.closed && least < 0.0 {
            self.headings.units_into(t, out);
            let solution = self.pinned(t, first, &sums, out);
            self.second_pass(t, &solution, out);
        }
    }

    /// Solves the closing; where the least-change solution would flip an edge (a negative
    /// length: Sederberg et al. 1993 note the tweak can do that when lengths change a lot),
    /// solves once more with the flipped edges nearly pinned ([`PINNED`]). `units` holds each
    /// edge's unit heading (the first pass's scratch). No allocation.
    fn closing(&self, t: f64, sums: &Sums, units: &[Point]) -> Option<Solution> {
        let first = self.solve(sums)?;
        if !self.closed {
            return Some(first);
        }
        let least = self
            .edges
            .iter()
            .zip(units)
            .map(|(e, u)| self.length(e, t, &first, u.x, u.y))
            .fold(f64::INFINITY, f64::min);
        Some(if least < 0.0 {
            self.pinned(t, first, sums, units)
        } else {
            first
        })
    }

    /// The closing solved once more with the edges that `first` flips nearly pinned, if that
    /// flips nothing and changes no edge by more than [`PIN_GROWTH`] times `first`'s largest
    /// change; otherwise `first`. `units` holds each edge's unit heading.
    fn pinned(&self, t: f64, first: Solution, sums: &Sums, units: &[Point]) -> Solution {
        let pin = Some((first.lambda1, first.lambda2));
        let mut s = Sums {
            e: 0.0,
            f: 0.0,
            g: 0.0,
            ..*sums
        };
        for (e, u) in self.edges.iter().zip(units) {
            let w2 = self.weight(e, t, pin, u.x, u.y);
            s.add_weight(w2, u.x, u.y);
        }
        // Keep the second solve only if it flips nothing and changes no edge by more than
        // PIN_GROWTH times the first's largest change (a system left with few free edges can
        // close with wild changes).
        let Some(mut second) = self.solve(&s) else {
            return first;
        };
        second.pin = pin;
        let mut worst_first = 0.0f64;
        let mut worst_second = 0.0f64;
        for (e, u) in self.edges.iter().zip(units) {
            let base = e.l + t * e.dl;
            let l2 = self.length(e, t, &second, u.x, u.y);
            if l2 < 0.0 {
                return first;
            }
            worst_first = worst_first.max((self.length(e, t, &first, u.x, u.y) - base).abs());
            worst_second = worst_second.max((l2 - base).abs());
        }
        if worst_second <= PIN_GROWTH * worst_first {
            second
        } else {
            first
        }
    }

    /// How many edges the least-change closing alone would flip (give a negative length) at
    /// `t`, and how many the frame has after the pinned re-solve. For tests and diagnostics:
    /// this allocates.
    #[must_use]
    pub fn flipped_edges(&self, t: f64) -> (usize, usize) {
        let mut scratch = Vec::new();
        let sums = self.first_pass(t, &mut scratch);
        let count = |s: &Solution| {
            self.edges
                .iter()
                .zip(&scratch)
                .filter(|(e, u)| self.length(e, t, s, u.x, u.y) < 0.0)
                .count()
        };
        let before = self.solve(&sums).map_or(0, |s| count(&s));
        let after = self.closing(t, &sums, &scratch).map_or(0, |s| count(&s));
        (before, after)
    }

    /// `W_i²` of edge `e`, made tiny when the multipliers `pin` would flip it.
    #[inline]
    fn weight(&self, e: &Edge, t: f64, pin: Option<(f64, f64)>, cos: f64, sin: f64) -> f64 {
        match pin {
            Some((p1, p2)) if e.l + t * e.dl - 0.5 * e.w2 * (p1 * cos + p2 * sin) < 0.0 => {
                e.w2 * PINNED
            }
            _ => e.w2,
        }
    }

    /// The edges of the frame at `t` as `(heading, length)`, lengths after the closing tweak
    /// (closed polygons: the edge vectors sum to zero), or `None` where the frame is the linear
    /// blend (singular closing system). For tests and diagnostics: this allocates.
    #[must_use]
    pub fn frame_edges(&self, t: f64) -> Option<Vec<(f64, f64)>> {
        let mut scratch = Vec::new();
        let sums = self.first_pass(t, &mut scratch);
        let s = self.closing(t, &sums, &scratch)?;
        let h = &self.headings;
        Some(
            self.edges
                .iter()
                .zip(h.a.iter().zip(&h.b))
                .zip(&scratch)
                .map(|((e, (&a, &b)), u)| (a + t * b, self.length(e, t, &s, u.x, u.y)))
                .collect(),
        )
    }

    /// The length of edge `e` at `t` after the closing tweak
    /// `S_i = -½ W_i² (λ1 cos α_i + λ2 sin α_i)` (zero for open polygons).
    #[inline]
    fn length(&self, e: &Edge, t: f64, s: &Solution, cos: f64, sin: f64) -> f64 {
        let w2 = self.weight(e, t, s.pin, cos, sin);
        e.l + t * e.dl - 0.5 * w2 * (s.lambda1 * cos + s.lambda2 * sin)
    }

    /// Pass 1: writes the unit vector of every heading into `out` (scratch) and gathers the
    /// closing sums (none for an open polygon).
    fn first_pass(&self, t: f64, out: &mut Vec<Point>) -> Sums {
        let h = &self.headings;
        if self.closed && h.fast(t) {
            return self.closed_first_pass(t, out);
        }
        self.headings.units_into(t, out);
        let mut s = Sums::default();
        if self.closed {
            for (e, u) in self.edges.iter().zip(out.iter()) {
                let l = e.l + t * e.dl;
                s.lc += l * u.x;
                s.ls += l * u.y;
                s.add_weight(e.w2, u.x, u.y);
            }
        }
        s
    }

    /// [`Self::first_pass`] of a closed polygon whose headings are all in the fast
    /// `sin_cos`'s range: the unit headings and the sums together, each sum gathered in two
    /// lanes (even and odd edges) added at the end, so that no chain of dependent additions is
    /// longer than half the edges.
    fn closed_first_pass(&self, t: f64, out: &mut Vec<Point>) -> Sums {
        let h = &self.headings;
        out.resize(h.a.len(), Point::ZERO);
        let (done, mut acc) = lanes::units_and_sums(&h.a, &h.b, &self.edges, t, out);
        h.rest_into(done, t, out);
        let m = out.len().min(self.edges.len());
        // Lanes of Σ L cos, Σ L sin, E, F, G.
        let mut edge = |k: usize, u: Point, e: &Edge| {
            let (cos, sin) = (u.x, u.y);
            let l = e.l + t * e.dl;
            let (wc, ws) = (e.w2 * cos, e.w2 * sin);
            acc[0][k] += l * cos;
            acc[1][k] += l * sin;
            acc[2][k] += wc * cos;
            acc[3][k] += ws * cos;
            acc[4][k] += ws * sin;
        };
        // `done` is even: the lanes stay even and odd.
        let pairs = out[done..m]
            .chunks_exact(2)
            .zip(self.edges[done..m].chunks_exact(2));
        for (u, e) in pairs {
            edge(0, u[0], &e[0]);
            edge(1, u[1], &e[1]);
        }
        if (m - done) % 2 == 1 {
            edge(0, out[m - 1], &self.edges[m - 1]);
        }
        let sum = |k: usize| acc[k][0] + acc[k][1];
        Sums {
            lc: sum(0),
            ls: sum(1),
            e: sum(2),
            f: sum(3),
            g: sum(4),
        }
    }

    /// The closing multipliers of the frame (zero for an open polygon), or `None` when the
    /// closing system is singular.
    ///
    /// Closing (Sederberg et al. 1993): minimise `Σ S_i² / W_i²` subject to
    /// `Σ (L_i + S_i) cos α_i = 0` and `Σ (L_i + S_i) sin α_i = 0`. With the Lagrangian
    /// `Σ S²/W² + λ1 Σ (L + S) cos α + λ2 Σ (L + S) sin α`, `∂/∂S_i = 0` gives
    /// `2 S_i / W_i² + λ1 cos α_i + λ2 sin α_i = 0`, i.e. `S_i = -½ W_i² (λ1 cos α_i + λ2 sin
    /// α_i)`. Putting that into the constraints: `Σ L cos = ½ (λ1 E + λ2 F)` and
    /// `Σ L sin = ½ (λ1 F + λ2 G)`, i.e. `[E F; F G] [λ1 λ2]ᵀ = [U V]ᵀ` with `U = 2 Σ L cos`,
    /// `V = 2 Σ L sin`; Cramer: `λ1 = (U G - V F) / (E G - F²)`, `λ2 = (E V - F U) / (E G - F²)`.
    /// Check: `λ1 E + λ2 F = (U G E - V F E + E V F - F² U) / det = U`, and likewise for `V`,
    /// so the tweaked edges sum to zero (the tests check it on every frame).
    fn solve(&self, s: &Sums) -> Option<Solution> {
        let (mut lambda1, mut lambda2) = (0.0, 0.0);
        if self.closed {
            let det = s.e * s.g - s.f * s.f;
            let trace = s.e + s.g;
            // Also singular when NaN.
            if det.is_nan() || det <= SINGULAR * trace * trace {
                return None;
            }
            let (u, v) = (2.0 * s.lc, 2.0 * s.ls);
            lambda1 = (u * s.g - v * s.f) / det;
            lambda2 = (s.e * v - s.f * u) / det;
            if !(lambda1.is_finite() && lambda2.is_finite()) {
                return None;
            }
        }
        Some(Solution {
            lambda1,
            lambda2,
            pin: None,
        })
    }

    /// Pass 2: replaces each unit vector in `out` by its edge's start vertex (and, open, adds
    /// the last vertex), then places the frame: vertex `j` is `origin + Σ_{i<j} e_i`, with
    /// `origin` the blend of the first vertices ([`Anchor::FirstVertex`]) or the one that puts
    /// the vertex centroid at the blend of the two centroids ([`Anchor::Centroid`]). Returns
    /// the least edge length (negative where the closing flipped an edge).
    ///
    /// The running sums `Σ_{i<j} e_i` are a chain of dependent additions: the edges are cut
    /// into two runs summed side by side (in two lanes where there are no pinned edges), the
    /// second then shifted by the first.
    fn second_pass(&self, t: f64, s: &Solution, out: &mut Vec<Point>) -> f64 {
        let m = out.len().min(self.edges.len());
        // Run 0 is `[0, q)`, run 1 `[q, m)`: walked in step for `q` steps, then run 1's
        // remainder.
        let q = m / 2;
        let mut w = lanes::Walk::default();
        let done = match s.pin {
            None => lanes::walk(
                &mut out[..m],
                &self.edges[..m],
                t,
                (s.lambda1, s.lambda2),
                q,
                &mut w,
            ),
            Some(_) => 0,
        };
        let mut step = |p: &mut Point, e: &Edge, c: usize| {
            let u = *p;
            let l = match s.pin {
                None => e.l + t * e.dl - 0.5 * e.w2 * (s.lambda1 * u.x + s.lambda2 * u.y),
                Some(_) => self.length(e, t, s, u.x, u.y),
            };
            // Not `f64::min`: a NaN length (overflow) need not be carried.
            w.least[c] = if l < w.least[c] { l } else { w.least[c] };
            *p = w.pos[c].to_point();
            w.sum[c] += w.pos[c];
            w.pos[c] += Vec2::new(l * u.x, l * u.y);
        };
        let (o0, o1) = out[..m].split_at_mut(q);
        let (e0, e1) = self.edges[..m].split_at(q);
        let runs = o0.iter_mut().zip(o1.iter_mut()).zip(e0.iter().zip(e1));
        for ((p0, p1), (f0, f1)) in runs.skip(done) {
            step(p0, f0, 0);
            step(p1, f1, 1);
        }
        for (p, e) in o1.iter_mut().zip(e1).skip(q) {
            step(p, e, 1);
        }
        let shift = w.pos[0];
        let mut total = w.sum[0] + w.sum[1] + shift * (m - q) as f64;
        if !self.closed {
            let last = shift + w.pos[1];
            out.push(last.to_point());
            total += last;
        }
        let origin = match self.anchor {
            Anchor::FirstVertex => blend(self.source[0], self.target[0], t).to_vec2(),
            Anchor::Centroid => {
                blend(self.centroid_source, self.centroid_target, t).to_vec2()
                    - total / out.len() as f64
            }
        };
        let (o0, o1) = out[..m].split_at_mut(q);
        for p in o0 {
            *p += origin;
        }
        let d = origin + shift;
        for p in o1 {
            *p += d;
        }
        if let Some(last) = out.get_mut(m) {
            *last += origin;
        }
        let [l0, l1] = w.least;
        if l1 < l0 {
            l1
        } else {
            l0
        }
    }

    fn linear_into(&self, t: f64, out: &mut Vec<Point>) {
        out.clear();
        out.extend(
            self.source
                .iter()
                .zip(&self.target)
                .map(|(a, b)| a.lerp(*b, t)),
        );
    }
}

impl Interpolation for IntrinsicInterpolation {
    fn vertex_count(&self) -> usize {
        self.source.len()
    }

    fn frame_into(&self, t: f64, out: &mut Vec<Point>) {
        // Exact at both ends (the formula reproduces them to rounding; the tests check that).
        if t == 0.0 || t == 1.0 {
            out.clear();
            out.extend_from_slice(if t == 0.0 { &self.source } else { &self.target });
            return;
        }
        self.formula_frame_into(t, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A frame is the same bits with the SSE2 lanes and with the scalar loops alone (as on a
    /// platform without them): closed and open, counts from 3 to 1001 (every remainder of the
    /// lanes), frames whose closing pins flipped edges, and headings past the fast range.
    #[test]
    fn frames_are_the_same_bits_without_lanes() {
        use shapemorph_fixtures::{random_polygon, Lcg};
        let mut rng = Lcg(2718);
        let mut pinned = 0;
        let mut cases = Vec::new();
        for n in (3..14).chain([64, 257, 1001]) {
            let a = random_polygon(&mut rng, n, 40.0);
            // Squashed: lengths change a lot, so some closings flip edges.
            let b: Vec<Point> = random_polygon(&mut rng, n, 40.0)
                .iter()
                .map(|p| Point::new(3.0 * p.x + 9.0, 0.2 * p.y - 4.0))
                .collect();
            cases.push((a, b));
        }
        // A coil of 1400 turns: headings past 8192 rad take the checked path.
        let coil: Vec<Point> = (0..8400)
            .map(|k| {
                let a = k as f64 * TAU / 6.0;
                Point::new(40.0 * a.cos(), 40.0 * a.sin())
            })
            .collect();
        let spun: Vec<Point> = coil.iter().map(|p| Point::new(-p.y, p.x)).collect();
        cases.push((coil, spun));
        let bits = |p: &[Point]| -> Vec<(u64, u64)> {
            p.iter().map(|p| (p.x.to_bits(), p.y.to_bits())).collect()
        };
        for (a, b) in &cases {
            for closed in [true, false] {
                for anchor in [Anchor::Centroid, Anchor::FirstVertex] {
                    let i = IntrinsicInterpolation::new(a, b, closed, anchor).unwrap();
                    for t in [0.0, 0.13, 0.5, 0.77, 1.0, -0.3, 1.4] {
                        let (mut lanes_out, mut plain_out) = (Vec::new(), Vec::new());
                        i.formula_frame_into(t, &mut lanes_out);
                        lanes::PLAIN.with(|p| p.set(true));
                        i.formula_frame_into(t, &mut plain_out);
                        lanes::PLAIN.with(|p| p.set(false));
                        assert_eq!(
                            bits(&lanes_out),
                            bits(&plain_out),
                            "{} vertices, closed {closed}, t {t}",
                            a.len()
                        );
                        if closed && i.flipped_edges(t).0 > 0 {
                            pinned += 1;
                        }
                    }
                }
            }
        }
        assert!(pinned > 0, "no frame pinned an edge");
    }

    #[test]
    fn shorter_arc_is_in_range() {
        assert_eq!(shorter_arc(1.5 * PI), -0.5 * PI);
        assert_eq!(shorter_arc(-1.5 * PI), 0.5 * PI);
        assert_eq!(shorter_arc(PI), PI);
        assert_eq!(shorter_arc(-PI), PI);
        assert_eq!(shorter_arc(0.25), 0.25);
    }

    #[test]
    fn turn_is_signed_and_half_open() {
        let h = PI / 2.0;
        assert_eq!(heading_turn(0.0, h), h);
        assert_eq!(heading_turn(0.0, -h), -h);
        assert_eq!(heading_turn(0.0, PI), PI);
        assert_eq!(heading_turn(0.0, -PI), PI);
        // Across the branch cut: from 170° to -170° is a turn of +20°.
        let d = PI / 180.0;
        assert!((heading_turn(170.0 * d, -170.0 * d) - 20.0 * d).abs() < 1e-15);
        assert!((heading_turn(-170.0 * d, 170.0 * d) + 20.0 * d).abs() < 1e-15);
    }

    #[test]
    fn edge_lengths_neither_overflow_nor_underflow() {
        assert_eq!(edge_length(Vec2::new(3.0, 4.0)), 5.0);
        assert_eq!(edge_length(Vec2::new(3e300, 4e300)), 5e300);
        assert!((edge_length(Vec2::new(3e-300, 4e-300)) / 5e-300 - 1.0).abs() < 1e-15);
        assert_eq!(edge_length(Vec2::ZERO), 0.0);
    }

    #[test]
    fn reconcile_shifts_the_wrapped_angle() {
        let d = PI / 180.0;
        // A: +170° at vertex 2; B: -170° there (totals differ by 2π).
        let a = [95.0 * d, 95.0 * d, 170.0 * d, 0.0];
        let mut b = [95.0 * d, 95.0 * d, -170.0 * d, 0.0];
        assert_eq!(reconcile(&a, &mut b), 1);
        assert!((b[2] - 190.0 * d).abs() < 1e-12, "{b:?}");
        assert_eq!(b[0], 95.0 * d);
        // Agreeing totals: nothing moves.
        let mut c = a;
        assert_eq!(reconcile(&a, &mut c), 0);
        assert_eq!(c, a);
        // Two turns apart (a mirror image): two vertices, the two least sweeps.
        let a = [PI / 2.0; 4];
        let mut b = [-0.5 * PI, -0.5 * PI, -0.4 * PI, -0.6 * PI];
        assert_eq!(reconcile(&a, &mut b), 2);
        let total_a: f64 = a.iter().sum();
        let total_b: f64 = b.iter().sum();
        assert!((total_a - total_b).abs() < 1e-12);
        // Sweeps after the shift: π, π, 1.1π, 0.9π: vertex 3, then vertex 0 (the lower index).
        assert!((b[3] - 1.4 * PI).abs() < 1e-12, "{b:?}");
        assert!((b[0] - 1.5 * PI).abs() < 1e-12, "{b:?}");
        assert_eq!(b[1], -0.5 * PI);
    }

    #[test]
    fn zero_length_edges_inherit_the_previous_direction() {
        let p = |x, y| Point::new(x, y);
        let closed = intrinsics(&[p(0.0, 0.0), p(0.0, 0.0), p(1.0, 0.0), p(0.0, 1.0)], true);
        assert_eq!(closed.len[0], 0.0);
        // Edge 0 is degenerate: it takes the direction of edge 3 (the previous, cyclically).
        assert!((closed.heading[0] - closed.heading[3]).abs() < 1e-15);
        assert_eq!(closed.turn[0], 0.0);
        let total: f64 = closed.turn.iter().sum();
        assert!((total - TAU).abs() < 1e-12);
        let open = intrinsics(&[p(0.0, 0.0), p(0.0, 0.0), p(0.0, 1.0), p(0.0, 1.0)], false);
        assert!((open.heading[0] - PI / 2.0).abs() < 1e-15);
        assert!((open.heading[2] - PI / 2.0).abs() < 1e-15);
        assert!(open.turn.iter().all(|&a| a == 0.0));
        let point = intrinsics(&[p(1.0, 1.0); 3], true);
        assert!(point.heading.iter().chain(&point.turn).all(|&a| a == 0.0));
    }
}

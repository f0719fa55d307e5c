//! Contour assigners: which contour of the source shape becomes which contour of the target.
//!
//! - `"procrustes"` ([`Procrustes`], the default): pairs the dominant outer contours with the
//!   paper's pipeline, estimates the similarity transform of the whole shape from their
//!   feature pairs (Procrustes), and then solves one optimal assignment per nesting depth on
//!   a cost of position in that common frame, relative size, nesting and the paper's matching
//!   cost. Invariant to rotation, scale and translation of either shape, to contour order, to
//!   start points and to vertex counts.
//! - `"index"` ([`Index`]): contour `k` with contour `k` (flubber's `interpolateAll`), the
//!   baseline.

use kurbo::Point;
use serde::{Deserialize, Serialize};
use shapemorph_core::{
    check_range, pose, AssignProblem, Assignment, ContourAssigner, ContourPair, Error, Pose,
    ShapeAnalysis, Similarity, SpecError,
};

/// A cost no pairing may take (finite, so the solver always has a feasible answer).
const FORBIDDEN: f64 = 1e12;

shapemorph_core::register_stage!(
    Assigner,
    "procrustes",
    "pairs contours in a common similarity frame: position, size, nesting and feature matching"
);
shapemorph_core::register_stage!(
    Assigner,
    "index",
    "pairs contour k with contour k (flubber's interpolateAll; the baseline)"
);

/// The default contour assigner (see the crate docs).
///
/// The cost of pairing source contour `i` with target contour `j` (both at the same nesting
/// depth, both holes or both not, both closed or both open) is
///
/// `position_weight * |T(c_i) - c_j| / R + size_weight * |ln(σ s_i / s_j)| + shape_weight *
/// min(1, cost_ij / (m_i + n_j)) + nesting`
///
/// with `T` the estimated similarity (scale `σ`), `c` area centroids (length centroids for open
/// contours), `s` the square root of the enclosed area (the length for open contours), `R` the
/// size of the target parent (the whole target shape for outermost contours), `cost_ij` the
/// pipeline's matching cost of the two contours with `m_i` and `n_j` features, and `nesting`
/// equal to `nesting_cost` when the two contours' parents are not paired with each other. A
/// contour left alone costs `unpaired_cost`. Every candidate transform is tried and the least
/// total cost wins: one per pair of the `anchors` largest outermost contours of each side
/// (fitted to their matched features), one per two pairs of the `anchors` largest contours
/// of any depth, alike in kind (the similarity taking the two source centroids onto the two
/// target centroids), and the frame of the two shapes' centres and sizes without a turn.
///
/// ```
/// use shapemorph_assign::Procrustes;
/// let p = Procrustes::default();
/// assert_eq!(p.anchors, 3);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Procrustes {
    /// Weight of the distance between centroids in the common frame, per size of the parent
    /// (default 1).
    pub position_weight: f64,
    /// Weight of the log size ratio (default 1).
    pub size_weight: f64,
    /// Weight of the paper's matching cost per feature, capped at 1 (default 0.5).
    pub shape_weight: f64,
    /// Added when two contours' parents are not paired with each other (default 1).
    pub nesting_cost: f64,
    /// Cost of a contour without a partner (default 1).
    pub unpaired_cost: f64,
    /// How many of the largest outermost contours of each side are tried as anchors (default
    /// 3, at least 1).
    pub anchors: usize,
    /// How many target contours per source contour, the nearest by position and size, get
    /// the matching cost (the others take the cap; default 6, at least 1).
    pub candidates: usize,
}

impl Default for Procrustes {
    fn default() -> Self {
        Procrustes {
            position_weight: 1.0,
            size_weight: 1.0,
            shape_weight: 0.5,
            nesting_cost: 1.0,
            unpaired_cost: 1.0,
            anchors: 3,
            candidates: 6,
        }
    }
}

/// Under [`Pose::Keep`], what a common frame upside down adds to an assignment's total
/// (in units of the cost of a contour without a partner); a turn of 30 degrees adds a
/// fifteenth of it.
pub const KEEP_MOTION_COST: f64 = 2.0;

/// What the assigner needs of each contour.
#[derive(Clone, Copy, Debug)]
struct Stats {
    centroid: Point,
    size: f64,
    closed: bool,
    hole: bool,
    depth: usize,
    parent: Option<usize>,
}

fn stats(a: &ShapeAnalysis) -> Vec<Stats> {
    let shape = a.shape();
    (0..a.len())
        .map(|i| {
            let an = a.contour(i);
            let c = &an.contour;
            // In the perimeter-normalised frame, mapped back: no overflow for any input size.
            let pts = an.sampled.points();
            let closed = c.is_closed();
            let centroid = if closed {
                area_centroid(pts)
            } else {
                length_centroid(pts)
            };
            Stats {
                centroid: an.sampled.frame().to_input(centroid),
                // A closed contour that encloses (almost) nothing still has a size.
                size: c.size().max(c.perimeter() * 1e-6),
                closed,
                hole: shape.is_hole(i),
                depth: shape.depth(i),
                parent: shape.parent(i),
            }
        })
        .collect()
}

/// The centroid of the region a closed polygon encloses (its length centroid when it
/// encloses none).
fn area_centroid(p: &[Point]) -> Point {
    shapemorph_core::geom::area_centroid(p).unwrap_or_else(|| length_centroid(p))
}

/// The centroid of a polyline, weighted by length.
fn length_centroid(p: &[Point]) -> Point {
    let mut w = 0.0;
    let mut c = p.first().copied().unwrap_or(Point::ORIGIN);
    for s in p.windows(2) {
        let l = (s[1] - s[0]).hypot();
        if l > 0.0 {
            w += l;
            c += (s[0].midpoint(s[1]) - c) * (l / w);
        }
    }
    c
}

/// The size of a whole shape: the square root of its outermost contours' total area, an open
/// contour counting as a square a quarter of its length on a side.
fn shape_size(st: &[Stats]) -> f64 {
    // An open contour counts as a square of a quarter of its length.
    let outer: Vec<f64> = st
        .iter()
        .filter(|s| !s.hole && s.depth == 0)
        .map(|s| if s.closed { s.size } else { s.size / 4.0 })
        .collect();
    // sqrt(Σ size²), scaled by the largest so that the squares stay in range.
    let big = outer.iter().copied().fold(0.0, f64::max);
    if big > 0.0 && big.is_finite() {
        big * outer
            .iter()
            .map(|s| (s / big) * (s / big))
            .sum::<f64>()
            .sqrt()
    } else {
        let len = st.iter().map(|s| s.size / st.len() as f64).sum::<f64>() * st.len() as f64;
        (len / 4.0).max(f64::MIN_POSITIVE)
    }
}

/// The similarity from the centroids and sizes of the two shapes alone (no rotation).
fn plain_transform(s: &[Stats], t: &[Stats]) -> Similarity {
    let weighted = |st: &[Stats]| {
        let mut w = 0.0;
        // Weights relative to the largest part; a running weighted mean keeps sums in range.
        let big = st.iter().map(|x| x.size).fold(0.0, f64::max);
        let mut c = st[0].centroid;
        for x in st.iter().filter(|x| x.depth == 0 && !x.hole) {
            let k = if big > 0.0 {
                (x.size / big).powi(2)
            } else {
                1.0
            };
            if k > 0.0 {
                w += k;
                c += (x.centroid - c) * (k / w);
            }
        }
        c
    };
    let (cs, ct) = (weighted(s), weighted(t));
    let scale = shape_size(t) / shape_size(s);
    let scale = if scale.is_finite() && scale > 0.0 {
        scale
    } else {
        1.0
    };
    Similarity {
        scale,
        rotation: 0.0,
        translation: ct.to_vec2() - cs.to_vec2() * scale,
    }
}

/// The transform that maps the feature pairs of source contour `i` onto target contour `j`.
fn anchor_transform(problem: &AssignProblem<'_>, i: usize, j: usize) -> Option<Similarity> {
    let m = problem.match_contours(i, j).ok()?;
    let a = problem.source().contour(i);
    let b = problem.target().contour(j);
    let pairs = shapemorph_core::one_to_one(&m.pairs);
    let src: Vec<Point> = pairs
        .iter()
        .map(|p| a.feature_point(p.source).point)
        .collect();
    let tgt: Vec<Point> = pairs
        .iter()
        .map(|p| b.feature_point(p.target).point)
        .collect();
    Similarity::fit(&src, &tgt)
}

/// Indices of the `k` largest contours of any depth (ties: the earlier), largest first.
fn largest(st: &[Stats], k: usize) -> Vec<usize> {
    let mut v: Vec<usize> = (0..st.len()).collect();
    v.sort_by(|&a, &b| st[b].size.total_cmp(&st[a].size).then(a.cmp(&b)));
    v.truncate(k);
    v
}

/// Indices of the `k` largest outermost contours (ties: the earlier), largest first.
fn largest_roots(st: &[Stats], k: usize) -> Vec<usize> {
    let mut v: Vec<usize> = (0..st.len())
        .filter(|&i| st[i].depth == 0 && !st[i].hole)
        .collect();
    v.sort_by(|&a, &b| st[b].size.total_cmp(&st[a].size).then(a.cmp(&b)));
    v.truncate(k);
    v
}

/// Solves a square assignment problem; `cost` is `n * n`, row-major. Returns the column of
/// every row.
fn solve(n: usize, cost: &[f64]) -> Result<Vec<usize>, Error> {
    let (rows, cols) = lsap::solve(n, n, &cost.to_vec(), false).map_err(|e| Error::Stage {
        stage: "procrustes".into(),
        message: format!("the assignment solver failed: {e:?}"),
    })?;
    let mut col_of = vec![usize::MAX; n];
    for (r, c) in rows.into_iter().zip(cols) {
        col_of[r] = c;
    }
    if col_of.contains(&usize::MAX) {
        return Err(Error::Stage {
            stage: "procrustes".into(),
            message: "the assignment solver left a row unassigned".into(),
        });
    }
    Ok(col_of)
}

impl Procrustes {
    /// The matching cost per feature of two contours, capped at 1.
    fn shape_cost(&self, problem: &AssignProblem<'_>, i: usize, j: usize) -> f64 {
        match problem.match_contours(i, j) {
            Ok(m) => {
                let f = problem.source().contour(i).features.len()
                    + problem.target().contour(j).features.len();
                let c = m.cost / f.max(1) as f64;
                if c.is_finite() {
                    c.clamp(0.0, 1.0)
                } else {
                    1.0
                }
            }
            Err(_) => 1.0,
        }
    }

    /// The whole assignment under transform `tr`, and its total cost.
    fn assign_with(
        &self,
        problem: &AssignProblem<'_>,
        s: &[Stats],
        t: &[Stats],
        tr: &Similarity,
    ) -> Result<(Vec<ContourPair>, f64), Error> {
        let (m, n) = (s.len(), t.len());
        let mut target_of: Vec<Option<usize>> = vec![None; m];
        let mut source_of: Vec<Option<usize>> = vec![None; n];
        let mut done_s = vec![false; m];
        let mut done_t = vec![false; n];
        let mut pairs: Vec<ContourPair> = Vec::new();
        // The user's fixed entries first.
        for &(a, b) in problem.fixed().entries() {
            let cost = match (a, b) {
                (Some(_), Some(_)) => 0.0,
                _ => self.unpaired_cost,
            };
            if let Some(i) = a {
                done_s[i] = true;
                target_of[i] = b;
            }
            if let Some(j) = b {
                done_t[j] = true;
                source_of[j] = a;
            }
            pairs.push(ContourPair {
                source: a,
                target: b,
                cost,
            });
        }
        let size_t = shape_size(t);
        let mut total = 0.0;
        let depth = s.iter().chain(t).map(|x| x.depth).max().unwrap_or(0);
        for d in 0..=depth {
            let rows: Vec<usize> = (0..m).filter(|&i| !done_s[i] && s[i].depth == d).collect();
            let cols: Vec<usize> = (0..n).filter(|&j| !done_t[j] && t[j].depth == d).collect();
            if rows.is_empty() && cols.is_empty() {
                continue;
            }
            let (r, c) = (rows.len(), cols.len());
            // Geometric cost of every allowed pair; the shape cost for the nearest few.
            let mut geo = vec![FORBIDDEN; r * c];
            for (a, &i) in rows.iter().enumerate() {
                for (b, &j) in cols.iter().enumerate() {
                    if !problem.allowed(i, j) || s[i].hole != t[j].hole {
                        continue;
                    }
                    let (nest, scale) = match (s[i].parent, t[j].parent) {
                        (None, None) => (0.0, size_t),
                        (Some(p), Some(q)) => {
                            let nest = if target_of[p] == Some(q) {
                                0.0
                            } else {
                                self.nesting_cost
                            };
                            (nest, t[q].size)
                        }
                        _ => (self.nesting_cost, size_t),
                    };
                    let pos = (tr.apply(s[i].centroid) - t[j].centroid).hypot() / scale;
                    let size = (tr.scale * s[i].size / t[j].size).ln().abs();
                    let g = self.position_weight * pos + self.size_weight * size + nest;
                    geo[a * c + b] = if g.is_finite() { g } else { FORBIDDEN };
                }
            }
            let mut cost = geo.clone();
            for a in 0..r {
                let mut order: Vec<usize> =
                    (0..c).filter(|&b| geo[a * c + b] < FORBIDDEN).collect();
                order.sort_by(|&x, &y| geo[a * c + x].total_cmp(&geo[a * c + y]).then(x.cmp(&y)));
                for (rank, &b) in order.iter().enumerate() {
                    let sc = if rank < self.candidates {
                        self.shape_cost(problem, rows[a], cols[b])
                    } else {
                        1.0
                    };
                    cost[a * c + b] += self.shape_weight * sc;
                }
            }
            // Square problem: sources and "no partner" columns, targets and "no partner" rows.
            let k = r + c;
            let mut full = vec![FORBIDDEN; k * k];
            for a in 0..r {
                for b in 0..c {
                    full[a * k + b] = cost[a * c + b];
                }
                if problem.may_leave_source(rows[a]) {
                    full[a * k + c + a] = self.unpaired_cost;
                }
            }
            for b in 0..c {
                if problem.may_leave_target(cols[b]) {
                    full[(r + b) * k + b] = self.unpaired_cost;
                }
                for a in 0..r {
                    full[(r + b) * k + c + a] = 0.0;
                }
            }
            let col_of = solve(k, &full)?;
            for (a, &i) in rows.iter().enumerate() {
                let col = col_of[a];
                let entry = full[a * k + col];
                total += entry;
                if col < c && entry < FORBIDDEN {
                    let j = cols[col];
                    target_of[i] = Some(j);
                    source_of[j] = Some(i);
                    pairs.push(ContourPair {
                        source: Some(i),
                        target: Some(j),
                        cost: entry,
                    });
                } else {
                    pairs.push(ContourPair {
                        source: Some(i),
                        target: None,
                        cost: self.unpaired_cost,
                    });
                }
            }
            for (b, &j) in cols.iter().enumerate() {
                if source_of[j].is_none() {
                    total += full[(r + b) * k + col_of[r + b]];
                    pairs.push(ContourPair {
                        source: None,
                        target: Some(j),
                        cost: self.unpaired_cost,
                    });
                }
            }
        }
        Ok((pairs, total))
    }
}

#[typetag::serde(name = "procrustes")]
impl ContourAssigner for Procrustes {
    fn validate(&self) -> Result<(), SpecError> {
        check_range("position_weight", self.position_weight, 0.0, 1e6)?;
        check_range("size_weight", self.size_weight, 0.0, 1e6)?;
        check_range("shape_weight", self.shape_weight, 0.0, 1e6)?;
        check_range("nesting_cost", self.nesting_cost, 0.0, 1e6)?;
        check_range("unpaired_cost", self.unpaired_cost, 0.0, 1e6)?;
        if !(1..=16).contains(&self.anchors) {
            return Err(SpecError::new(
                "anchors",
                format!("must be a whole number in [1, 16], got {}", self.anchors),
            ));
        }
        if !(1..=64).contains(&self.candidates) {
            return Err(SpecError::new(
                "candidates",
                format!("must be a whole number in [1, 64], got {}", self.candidates),
            ));
        }
        Ok(())
    }

    fn assign(&self, problem: &AssignProblem<'_>) -> Result<Assignment, Error> {
        ContourAssigner::validate(self).map_err(|e| Error::Spec(e.in_section("assigner")))?;
        let s = stats(problem.source());
        let t = stats(problem.target());
        let mut transforms: Vec<Similarity> = Vec::new();
        for &i in &largest_roots(&s, self.anchors) {
            for &j in &largest_roots(&t, self.anchors) {
                if s[i].closed == t[j].closed {
                    if let Some(tr) = anchor_transform(problem, i, j) {
                        transforms.push(tr);
                    }
                }
            }
        }
        // Two contours on each side (of the largest, holes too): the similarity that takes
        // one contour's centroid onto one partner's and another's onto another's (exact for
        // a rotated copy, and the only reliable estimate when the parts are round, as the
        // dots of a colon or the outline of a face are).
        let (rs, rt) = (largest(&s, self.anchors), largest(&t, self.anchors));
        let like = |i: usize, j: usize| s[i].closed == t[j].closed && s[i].hole == t[j].hole;
        for (x, &a) in rs.iter().enumerate() {
            for &a2 in &rs[x + 1..] {
                for &b in &rt {
                    for &b2 in &rt {
                        if b == b2 || !like(a, b) || !like(a2, b2) {
                            continue;
                        }
                        let src = [s[a].centroid, s[a2].centroid];
                        let tgt = [t[b].centroid, t[b2].centroid];
                        if let Some(tr) = Similarity::fit(&src, &tgt) {
                            transforms.push(tr);
                        }
                    }
                }
            }
        }
        // And the frame of centres and sizes alone (no turn): the one that holds when no
        // largest contour of one side is the image of a largest of the other (a grid of
        // parts whose sizes vary).
        let plain = plain_transform(&s, &t);
        transforms.push(plain);
        // Two shapes drawn in one frame: a common frame pays for its turn and its change of
        // scale beyond the shapes' sizes (as much as `KEEP_MOTION_COST` unpaired contours
        // for a frame upside down).
        let motion = |tr: &Similarity| match problem.pose() {
            Pose::Keep => KEEP_MOTION_COST * pose::motion_penalty(tr, plain.scale),
            Pose::Free => 0.0,
        };
        let mut best: Option<(Vec<ContourPair>, f64, Similarity)> = None;
        for tr in transforms {
            let (pairs, total) = self.assign_with(problem, &s, &t, &tr)?;
            let total = total + motion(&tr);
            if best.as_ref().is_none_or(|(_, b, _)| total < *b) {
                best = Some((pairs, total, tr));
            }
        }
        let (pairs, _, transform) = best.ok_or_else(|| Error::Internal("no transform".into()))?;
        Ok(Assignment { pairs, transform })
    }
}

/// Contour `k` of the source with contour `k` of the target, in order (flubber's
/// `interpolateAll`): the baseline. The user's fixed pairs are honoured; the remaining
/// contours pair in order; a closed contour meeting an open one leaves both alone, as does a
/// surplus on either side.
///
/// ```
/// use shapemorph_core::ContourAssigner;
/// let a: Box<dyn ContourAssigner> = serde_json::from_str(r#"{"type": "index"}"#)?;
/// assert_eq!(shapemorph_core::stage_tag(&*a), "index");
/// # let _ = shapemorph_assign::Index::default();
/// # Ok::<(), serde_json::Error>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Index {}

#[typetag::serde(name = "index")]
impl ContourAssigner for Index {
    fn assign(&self, problem: &AssignProblem<'_>) -> Result<Assignment, Error> {
        let (m, n) = (problem.source().len(), problem.target().len());
        let mut pairs: Vec<ContourPair> = problem.fixed().contour_pairs();
        let free_s: Vec<usize> = (0..m)
            .filter(|&i| problem.fixed().for_source(i).is_none())
            .collect();
        let free_t: Vec<usize> = (0..n)
            .filter(|&j| problem.fixed().for_target(j).is_none())
            .collect();
        for k in 0..free_s.len().max(free_t.len()) {
            match (free_s.get(k), free_t.get(k)) {
                (Some(&i), Some(&j)) if problem.allowed(i, j) => pairs.push(ContourPair {
                    source: Some(i),
                    target: Some(j),
                    cost: 0.0,
                }),
                (a, b) => {
                    for (source, target) in [(a.copied(), None), (None, b.copied())] {
                        if source.is_some() || target.is_some() {
                            pairs.push(ContourPair {
                                source,
                                target,
                                cost: 0.0,
                            });
                        }
                    }
                }
            }
        }
        let s = stats(problem.source());
        let t = stats(problem.target());
        Ok(Assignment {
            pairs,
            transform: plain_transform(&s, &t),
        })
    }
}

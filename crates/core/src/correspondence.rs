//! From feature pairs to a vertex correspondence (paper §4): one-to-one pairs, then the
//! proportional-length principle between consecutive pairs.

use kurbo::{ParamCurve, PathSeg, Point};
use serde::{Deserialize, Serialize};

use crate::contour::Contour;
use crate::error::{check_range_open_low, Error, SpecError};
use crate::geom::{self, Chord};
use crate::stage::FeaturePair;

/// Parameters of the vertex correspondence (the `[correspondence]` section of a spec).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CorrespondenceParams {
    /// Longest piece of a curve segment between two output vertices, as a fraction of the
    /// perimeter (default 1/256). Polygon edges are never subdivided: their vertices are
    /// reproduced exactly.
    pub curve_resolution: f64,
    /// When above 0, the vertex density on curves is set by this tolerance in input units
    /// instead: each curve segment is cut into equal arc-length pieces whose chords keep
    /// within it of the curve (from the segment's largest curvature `κ`, pieces no longer
    /// than `√(8 · tolerance / κ)`), and never shorter than 1e-6 of the perimeter (default
    /// 0: `curve_resolution` decides).
    pub curve_tolerance: f64,
    /// Above this many vertices (default 16384; 0: never) the correspondence keeps only the
    /// vertices that matter: the feature pairs' vertices, and of the others those that
    /// Douglas-Peucker, run on the source and the target together, needs to keep both
    /// polygons within `simplify_tolerance` of their full versions. A traced outline of
    /// hundreds of thousands of vertices then morphs with frames of a few thousand.
    pub simplify_above: usize,
    /// The tolerance of that simplification, a fraction of each shape's bounding-box
    /// diagonal (default 1e-4, a tenth of the default curve-drawing tolerance).
    pub simplify_tolerance: f64,
}

impl Default for CorrespondenceParams {
    fn default() -> Self {
        CorrespondenceParams {
            curve_resolution: 1.0 / 256.0,
            curve_tolerance: 0.0,
            simplify_above: 16384,
            simplify_tolerance: 1e-4,
        }
    }
}

impl CorrespondenceParams {
    /// Checks the parameters; the error names the field.
    pub fn validate(&self) -> Result<(), SpecError> {
        check_range_open_low("curve_resolution", self.curve_resolution, 1e-6, 0.5)?;
        crate::error::check_range("curve_tolerance", self.curve_tolerance, 0.0, f64::MAX)?;
        check_range_open_low("simplify_tolerance", self.simplify_tolerance, 0.0, 0.1)
    }
}

/// Two polygons with vertex `i` of one corresponding to vertex `i` of the other.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Correspondence {
    /// Source polygon, in the source's input coordinates.
    pub source: Vec<Point>,
    /// Target polygon, in the target's input coordinates.
    pub target: Vec<Point>,
    /// Each source vertex's arc-length fraction in the source input's own terms.
    pub source_s: Vec<f64>,
    /// Each target vertex's arc-length fraction in the target input's own terms.
    pub target_s: Vec<f64>,
    /// Whether both are closed.
    pub closed: bool,
    /// The one-to-one feature pairs the correspondence was built from, in path order.
    pub pairs: Vec<FeaturePair>,
}

impl Correspondence {
    /// The same closed correspondence with its vertices turned so that vertex 0 is the one
    /// at the source's own start point (the least `source_s`), so that every frame starts
    /// where the source does; an open one unchanged (its vertex 0 is an end).
    #[must_use]
    pub fn starting_at_source_start(mut self) -> Correspondence {
        if !self.closed || self.source.is_empty() {
            return self;
        }
        let k = (0..self.source_s.len())
            .min_by(|&a, &b| self.source_s[a].total_cmp(&self.source_s[b]))
            .unwrap_or(0);
        if k > 0 && self.source_s.len() == self.source.len() {
            self.source.rotate_left(k);
            self.target.rotate_left(k);
            self.source_s.rotate_left(k);
            if self.target_s.len() == self.source.len() {
                self.target_s.rotate_left(k);
            }
        }
        self
    }
}

/// Resolves one-to-many pairs (paper §4): where a feature is paired several times, the pair
/// with the least cost stays (ties: the earlier one). Order is kept.
#[must_use]
pub fn one_to_one(pairs: &[FeaturePair]) -> Vec<FeaturePair> {
    fn keep_best(pairs: &[FeaturePair], key: fn(&FeaturePair) -> usize) -> Vec<FeaturePair> {
        let n = pairs.iter().map(key).max().map_or(0, |m| m + 1);
        let mut best: Vec<Option<usize>> = vec![None; n];
        for (k, p) in pairs.iter().enumerate() {
            match best[key(p)] {
                Some(b) if pairs[b].cost <= p.cost => {}
                _ => best[key(p)] = Some(k),
            }
        }
        pairs
            .iter()
            .enumerate()
            .filter(|(k, p)| best[key(p)] == Some(*k))
            .map(|(_, p)| *p)
            .collect()
    }
    let by_source = keep_best(pairs, |p| p.source);
    keep_best(&by_source, |p| p.target)
}

/// A point on a contour at which the output polygon must have a vertex.
#[derive(Clone, Copy, Debug)]
struct Break {
    /// Processing-order arc length.
    arc: f64,
    /// The exact point there.
    point: Point,
}

/// Segment joins (exact) and, on curves, evenly spaced points no farther apart than
/// `resolution * perimeter`.
fn breaks(c: &Contour, params: &CorrespondenceParams) -> Vec<Break> {
    let total = c.perimeter();
    let step = params.curve_resolution * total;
    let finest = 1e-6 * total;
    let mut out = Vec::with_capacity(c.segments().len() + 1);
    for (i, seg) in c.segments().iter().enumerate() {
        let a0 = c.segment_start(i);
        let a1 = c.segment_start(i + 1);
        out.push(Break {
            arc: a0,
            point: seg.start(),
        });
        if !matches!(seg, PathSeg::Line(_)) {
            let len = if params.curve_tolerance > 0.0 {
                let k = max_curvature(seg);
                if k > 0.0 {
                    (8.0 * params.curve_tolerance / k).sqrt().max(finest)
                } else {
                    a1 - a0
                }
            } else {
                step
            };
            let pieces = ((a1 - a0) / len).ceil().clamp(1.0, 1e9) as usize;
            for k in 1..pieces {
                let arc = a0 + (a1 - a0) * k as f64 / pieces as f64;
                let (j, t) = c.locate(arc);
                out.push(Break {
                    arc,
                    point: c.segments()[j].eval(t),
                });
            }
        }
    }
    if !c.is_closed() {
        let last = c.segments().len() - 1;
        out.push(Break {
            arc: total,
            point: c.segments()[last].end(),
        });
    }
    out
}

/// The largest curvature of a curve segment, over 65 evenly spaced parameters (0 for a line;
/// infinite at a cusp).
fn max_curvature(seg: &PathSeg) -> f64 {
    use kurbo::ParamCurveCurvature;
    (0..=64)
        .map(|k| {
            let t = f64::from(k) / 64.0;
            match seg {
                PathSeg::Line(_) => 0.0,
                PathSeg::Quad(q) => q.curvature(t).abs(),
                PathSeg::Cubic(c) => c.curvature(t).abs(),
            }
        })
        .filter(|k| !k.is_nan())
        .fold(0.0, f64::max)
}

/// The contour as a polygon in the input's direction, vertex 0 at the input's start: every
/// segment join exactly and, on curves, the points a correspondence of the contour with
/// itself would have under `params`.
pub(crate) fn outline_vertices(c: &Contour, params: &CorrespondenceParams) -> Vec<Point> {
    let mut v: Vec<Point> = breaks(c, params).iter().map(|b| b.point).collect();
    if c.is_closed() && c.is_reversed() {
        v[1..].reverse();
    } else if c.is_reversed() {
        v.reverse();
    }
    v
}

/// The point at arc length `arc`, exact when a break is there: [`ArcLookup`] for one query.
fn point_at_arc(c: &Contour, br: &[Break], arc: f64) -> Point {
    ArcLookup::new(c, br).at(arc)
}

/// Points at arc lengths of one contour, exact at its breaks. Queries whose arc lengths
/// ascend resume both searches (the break, the segment) where the last one ended, so a
/// walk along the contour costs a pass, not a search a point; any other query searches.
struct ArcLookup<'a> {
    c: &'a Contour,
    br: &'a [Break],
    /// The last query's arc length (`+∞` before the first: that one searches).
    last: f64,
    /// The first break at or past `last - tol`.
    k: usize,
    /// The last segment starting at or before `last`.
    seg: usize,
}

impl<'a> ArcLookup<'a> {
    fn new(c: &'a Contour, br: &'a [Break]) -> Self {
        ArcLookup {
            c,
            br,
            last: f64::INFINITY,
            k: 0,
            seg: 0,
        }
    }

    fn at(&mut self, arc: f64) -> Point {
        let (c, br) = (self.c, self.br);
        let total = c.perimeter();
        let arc = if c.is_closed() {
            if (0.0..total).contains(&arc) {
                arc
            } else {
                arc.rem_euclid(total)
            }
        } else {
            arc.clamp(0.0, total)
        };
        let tol = total * 1e-12;
        let ascending = arc >= self.last;
        // `br.partition_point(|b| b.arc < arc - tol)`, resumed when ascending.
        let k = if ascending {
            let mut k = self.k;
            while k < br.len() && br[k].arc < arc - tol {
                k += 1;
            }
            k
        } else {
            br.partition_point(|b| b.arc < arc - tol)
        };
        // The last segment whose start is at or before `arc` (as `Contour::locate` finds).
        let n = c.segments().len();
        let seg = if ascending {
            let mut i = self.seg;
            while i + 1 < n && c.segment_start(i + 1) <= arc {
                i += 1;
            }
            i
        } else {
            c.locate(arc).0
        };
        (self.last, self.k, self.seg) = (arc, k, seg);
        if k < br.len() && (br[k].arc - arc).abs() <= tol {
            return br[k].point;
        }
        if c.is_closed() && k == br.len() && (total - arc) <= tol {
            return br[0].point;
        }
        c.segments()[seg].eval(c.locate_in(seg, arc))
    }
}

/// One vertex of the output before evaluation: its fraction along the current arc pair and
/// the exact points already known.
#[derive(Clone, Copy, Debug)]
struct Slot {
    f: f64,
    source: Option<Point>,
    target: Option<Point>,
}

/// Correspondences of contours with at least this many segments (both sides together) find
/// their breaks and build their arcs in parallel.
const PARALLEL_ARCS: usize = 8192;

/// The rooms of some arcs in the output: points of each side and their processing-order
/// fractions.
struct Outs<'a> {
    s: &'a mut [Point],
    t: &'a mut [Point],
    su: &'a mut [f64],
    tu: &'a mut [f64],
}

impl<'a> Outs<'a> {
    fn split_at(self, m: usize) -> (Outs<'a>, Outs<'a>) {
        let (s0, s1) = self.s.split_at_mut(m);
        let (t0, t1) = self.t.split_at_mut(m);
        let (su0, su1) = self.su.split_at_mut(m);
        let (tu0, tu1) = self.tu.split_at_mut(m);
        (
            Outs {
                s: s0,
                t: t0,
                su: su0,
                tu: tu0,
            },
            Outs {
                s: s1,
                t: t1,
                su: su1,
                tu: tu1,
            },
        )
    }
}

/// `fill(k, room)` for every arc `k` of `arcs`, whose room in `out` (which starts at arc
/// `arcs.start`'s) runs from `offsets[k]` to `offsets[k + 1]`; halves run in parallel when
/// `parallel`. Returns what each call returned, in order.
fn fill_arcs<F>(
    arcs: std::ops::Range<usize>,
    offsets: &[usize],
    out: Outs<'_>,
    parallel: bool,
    fill: &F,
) -> Vec<usize>
where
    F: Fn(usize, Outs<'_>) -> usize + Sync,
{
    if parallel && arcs.len() >= 2 {
        let mid = arcs.start + arcs.len() / 2;
        let (l, r) = out.split_at(offsets[mid] - offsets[arcs.start]);
        let (mut a, b) = crate::parallel::join(
            || fill_arcs(arcs.start..mid, offsets, l, true, fill),
            || fill_arcs(mid..arcs.end, offsets, r, true, fill),
        );
        a.extend(b);
        return a;
    }
    let mut rest = out;
    let mut counts = Vec::with_capacity(arcs.len());
    for k in arcs {
        let (room, tail) = rest.split_at(offsets[k + 1] - offsets[k]);
        counts.push(fill(k, room));
        rest = tail;
    }
    counts
}

/// Builds the vertex correspondence (paper §4: one-to-one pairs, proportional length).
///
/// `source_u` and `target_u` are the processing-order arc-length fractions of every feature of
/// each side; `pairs` come from the matcher in path order; `target_reversed` says that the
/// (open) target runs backwards against the source.
pub fn correspond(
    source: &Contour,
    target: &Contour,
    source_u: &[f64],
    target_u: &[f64],
    pairs: &[FeaturePair],
    target_reversed: bool,
    params: &CorrespondenceParams,
) -> Result<Correspondence, Error> {
    params
        .validate()
        .map_err(|e| Error::Spec(e.in_section("correspondence")))?;
    let closed = source.is_closed();
    crate::contour::same_kind(closed, target.is_closed())?;
    for p in pairs {
        if p.source >= source_u.len() || p.target >= target_u.len() {
            return Err(Error::Internal(format!(
                "pair ({}, {}) names a feature that does not exist ({} source, {} target)",
                p.source,
                p.target,
                source_u.len(),
                target_u.len()
            )));
        }
    }
    let kept = one_to_one(pairs);
    // Anchors: (source fraction, target fraction) in path order.
    let mut anchors: Vec<(f64, f64)> = kept
        .iter()
        .map(|p| (source_u[p.source], target_u[p.target]))
        .collect();
    if !closed {
        let (t_start, t_end) = if target_reversed {
            (1.0, 0.0)
        } else {
            (0.0, 1.0)
        };
        if anchors.first() != Some(&(0.0, t_start)) {
            anchors.insert(0, (0.0, t_start));
        }
        if anchors.last() != Some(&(1.0, t_end)) {
            anchors.push((1.0, t_end));
        }
    } else if anchors.is_empty() {
        anchors.push((0.0, 0.0));
    }
    let sp = source.perimeter();
    let tp = target.perimeter();
    let parallel = source.segments().len() + target.segments().len() >= PARALLEL_ARCS;
    let (sb, tb) = if parallel {
        crate::parallel::join(|| breaks(source, params), || breaks(target, params))
    } else {
        (breaks(source, params), breaks(target, params))
    };

    let arcs = if closed {
        anchors.len()
    } else {
        anchors.len() - 1
    };
    // Each arc between consecutive anchors: where it starts on each side and how long it
    // is, in input units along the processing direction of each side (the target
    // backwards when reversed).
    let span = |k: usize| {
        let (s0, t0) = anchors[k];
        let (s1, t1) = anchors[(k + 1) % anchors.len()];
        let (s_len, t_len) = if closed {
            let mut ds = (s1 - s0).rem_euclid(1.0);
            let mut dt = (t1 - t0).rem_euclid(1.0);
            if anchors.len() == 1 {
                ds = 1.0;
                dt = 1.0;
            }
            (ds * sp, dt * tp)
        } else if target_reversed {
            ((s1 - s0).max(0.0) * sp, (t0 - t1).max(0.0) * tp)
        } else {
            ((s1 - s0).max(0.0) * sp, (t1 - t0).max(0.0) * tp)
        };
        (s0 * sp, s_len, t0 * tp, t_len)
    };
    // Every output vertex of an arc is its start or a break of one side inside it: each
    // arc's room, from a count of those breaks, and where it starts in the output.
    let mut offsets: Vec<usize> = Vec::with_capacity(arcs + 1);
    offsets.push(0);
    for k in 0..arcs {
        let (s_start, s_len, t_start, t_len) = span(k);
        let mut room = 1;
        collect_breaks(&sb, sp, closed, s_start, s_len, false, |_, _| room += 1);
        collect_breaks(&tb, tp, closed, t_start, t_len, target_reversed, |_, _| {
            room += 1
        });
        offsets.push(offsets[k] + room);
    }
    let total = offsets[arcs];
    // Room for the end of an open contour too, so the vectors never grow (big inputs: no
    // copies, no fresh pages twice).
    let mut out_s: Vec<Point> = Vec::with_capacity(total + 1);
    let mut out_t: Vec<Point> = Vec::with_capacity(total + 1);
    let mut out_su: Vec<f64> = Vec::with_capacity(total + 1);
    let mut out_tu: Vec<f64> = Vec::with_capacity(total + 1);
    out_s.resize(total, Point::ZERO);
    out_t.resize(total, Point::ZERO);
    out_su.resize(total, 0.0);
    out_tu.resize(total, 0.0);
    // One arc into its room; returns how many vertices it wrote (breaks at the same place
    // on both sides merge into one).
    let one_arc = |k: usize, out: Outs<'_>| -> usize {
        let (s_start, s_len, t_start, t_len) = span(k);
        let mut slots: Vec<Slot> = Vec::with_capacity(out.s.len());
        slots.push(Slot {
            f: 0.0,
            source: None,
            target: None,
        });
        collect_breaks(&sb, sp, closed, s_start, s_len, false, |f, p| {
            slots.push(Slot {
                f,
                source: Some(p),
                target: None,
            })
        });
        collect_breaks(&tb, tp, closed, t_start, t_len, target_reversed, |f, p| {
            slots.push(Slot {
                f,
                source: None,
                target: Some(p),
            })
        });
        slots.sort_by(|a, b| a.f.total_cmp(&b.f));
        // Merge slots at the same fraction (in place), keeping the exact points each knows.
        let mut merged = 0usize;
        for r in 0..slots.len() {
            let s = slots[r];
            if merged > 0 && (s.f - slots[merged - 1].f).abs() <= 1e-12 {
                let m = &mut slots[merged - 1];
                m.source = m.source.or(s.source);
                m.target = m.target.or(s.target);
            } else {
                slots[merged] = s;
                merged += 1;
            }
        }
        let mut source_at = ArcLookup::new(source, &sb);
        let mut target_at = ArcLookup::new(target, &tb);
        for (x, s) in slots[..merged].iter().enumerate() {
            let sa = s_start + s.f * s_len;
            let ta = if target_reversed {
                t_start - s.f * t_len
            } else {
                t_start + s.f * t_len
            };
            out.s[x] = s.source.unwrap_or_else(|| source_at.at(sa));
            out.t[x] = s.target.unwrap_or_else(|| target_at.at(ta));
            out.su[x] = wrap(sa / sp, closed);
            out.tu[x] = wrap(ta / tp, closed);
        }
        merged
    };
    // The arcs are independent: big correspondences fill them in parallel, each in its own
    // room; the rooms are then closed up in order.
    let counts = fill_arcs(
        0..arcs,
        &offsets,
        Outs {
            s: &mut out_s,
            t: &mut out_t,
            su: &mut out_su,
            tu: &mut out_tu,
        },
        parallel,
        &one_arc,
    );
    // The output vertices that sit on a feature pair (each arc's first vertex) or an end.
    let mut anchor_at: Vec<usize> = Vec::with_capacity(arcs + 1);
    let mut w = 0usize;
    for (k, &count) in counts.iter().enumerate() {
        anchor_at.push(w);
        let from = offsets[k]..offsets[k] + count;
        out_s.copy_within(from.clone(), w);
        out_t.copy_within(from.clone(), w);
        out_su.copy_within(from.clone(), w);
        out_tu.copy_within(from, w);
        w += count;
    }
    out_s.truncate(w);
    out_t.truncate(w);
    out_su.truncate(w);
    out_tu.truncate(w);
    if !closed {
        let (s_end, t_end) = anchors[anchors.len() - 1];
        anchor_at.push(out_s.len());
        out_s.push(point_at_arc(source, &sb, s_end * sp));
        out_t.push(point_at_arc(target, &tb, t_end * tp));
        out_su.push(s_end);
        out_tu.push(t_end);
    }
    if params.simplify_above > 0 && out_s.len() > params.simplify_above {
        let keep = simplify_jointly(
            &out_s,
            &out_t,
            &anchor_at,
            closed,
            params.simplify_tolerance,
        );
        fn pick<T: Copy>(v: &[T], keep: &[bool]) -> Vec<T> {
            v.iter()
                .zip(keep)
                .filter(|(_, k)| **k)
                .map(|(p, _)| *p)
                .collect()
        }
        out_s = pick(&out_s, &keep);
        out_t = pick(&out_t, &keep);
        out_su = pick(&out_su, &keep);
        out_tu = pick(&out_tu, &keep);
    }
    let mut out_su: Vec<f64> = out_su.iter().map(|u| source.input_fraction(*u)).collect();
    let mut out_tu: Vec<f64> = out_tu.iter().map(|u| target.input_fraction(*u)).collect();
    if closed && source.is_reversed() {
        // Report in the source's own direction, vertex 0 first.
        out_s[1..].reverse();
        out_t[1..].reverse();
        out_su[1..].reverse();
        out_tu[1..].reverse();
    }
    let min = if closed { 3 } else { 2 };
    if out_s.len() < min {
        return Err(Error::Internal(format!(
            "the correspondence has {} vertices, fewer than {min}",
            out_s.len()
        )));
    }
    Ok(Correspondence {
        source: out_s,
        target: out_t,
        source_s: out_su,
        target_s: out_tu,
        closed,
        pairs: kept,
    })
}

/// Which vertices of the corresponding polygons `a` and `b` to keep: every anchor, and
/// between consecutive anchors (cyclically when `closed`) the vertices Douglas-Peucker keeps
/// when a vertex counts as far from a chord if it is farther than `rel` of its own polygon's
/// bounding-box diagonal in either polygon.
fn simplify_jointly(
    a: &[Point],
    b: &[Point],
    anchors: &[usize],
    closed: bool,
    rel: f64,
) -> Vec<bool> {
    let n = a.len();
    let (ta, tb) = (rel * diagonal(a), rel * diagonal(b));
    let mut keep = vec![false; n];
    let mut ends: Vec<usize> = anchors.iter().copied().filter(|&k| k < n).collect();
    ends.sort_unstable();
    ends.dedup();
    if ends.is_empty() {
        ends.push(0);
    }
    if !closed {
        ends.push(n - 1);
        ends.dedup();
    }
    for &k in &ends {
        keep[k] = true;
    }
    // Squared distances over squared tolerances: the same order as the distances over the
    // tolerances, without a root or a division a vertex.
    let (wa, wb) = (1.0 / (ta * ta), 1.0 / (tb * tb));
    let spans: Vec<(usize, usize)> = if closed {
        let m = ends.len();
        (0..m)
            .map(|x| {
                let (i, j) = (ends[x], ends[(x + 1) % m]);
                (i, if j > i { j } else { j + n })
            })
            .collect()
    } else {
        ends.windows(2).map(|w| (w[0], w[1])).collect()
    };
    let dp = JointDp { a, b, wa, wb };
    for k in dp.spans(&spans) {
        keep[k] = true;
    }
    keep
}

/// The diagonal of the bounding box of `v` (not empty).
fn diagonal(v: &[Point]) -> f64 {
    let r = v
        .iter()
        .fold(kurbo::Rect::from_points(v[0], v[0]), |r, p| r.union_pt(*p));
    r.width().hypot(r.height())
}

/// Spans at least this long split in parallel once their farthest vertex is found.
const PARALLEL_SPAN: usize = 4096;

/// Douglas-Peucker on two corresponding polygons at once: a vertex is far from a chord when
/// either polygon's squared distance, times that polygon's weight, exceeds 1.
struct JointDp<'a> {
    a: &'a [Point],
    b: &'a [Point],
    wa: f64,
    wb: f64,
}

impl JointDp<'_> {
    /// The vertices kept strictly inside the spans `(i, j)` (indices past the end wrap once);
    /// spans and their halves run in parallel where the `rayon` feature is on. The kept set
    /// is the same whatever the thread count; only the order of the list varies with it.
    fn spans(&self, spans: &[(usize, usize)]) -> Vec<usize> {
        match spans {
            [] => Vec::new(),
            [(i, j)] => self.span(*i, *j),
            _ => {
                let (l, r) = spans.split_at(spans.len() / 2);
                let (mut l, r) = crate::parallel::join(|| self.spans(l), || self.spans(r));
                l.extend(r);
                l
            }
        }
    }

    /// The vertices kept strictly inside the span `(i, j)` ([`geom::douglas_peucker`];
    /// halves of spans at least [`PARALLEL_SPAN`] long run in parallel).
    fn span(&self, i: usize, j: usize) -> Vec<usize> {
        let n = self.a.len();
        // Spans run at most once round (`j < i + n`): one subtraction wraps an index.
        let at = |k: usize| if k >= n { k - n } else { k };
        let split = |i: usize, j: usize, errors: &mut Vec<f64>| self.split(i, j, errors);
        let mut kept = geom::douglas_peucker(i, j, Some(PARALLEL_SPAN), &split);
        for k in &mut kept {
            *k = at(*k);
        }
        kept
    }

    /// The vertex strictly inside the span `(i, j)` of the first largest error, when that
    /// error is over 1; `errors` is scratch.
    fn split(&self, i: usize, j: usize, errors: &mut Vec<f64>) -> Option<usize> {
        let &JointDp { a, b, wa, wb } = self;
        if j <= i + 1 {
            return None;
        }
        let n = a.len();
        let at = |k: usize| if k >= n { k - n } else { k };
        let (ca, cb) = (
            Chord::new(a[at(i)], a[at(j)]),
            Chord::new(b[at(i)], b[at(j)]),
        );
        // The span's errors, computed in one loop without a branch (it vectorises), then
        // searched. The interior `i + 1 .. j` as at most two runs of the arrays, in order.
        errors.clear();
        let first = (i + 1).min(n)..j.min(n);
        let second = (i + 1).max(n) - n..j.saturating_sub(n);
        for run in [first, second] {
            errors.extend(a[run.clone()].iter().zip(&b[run]).map(|(&pa, &pb)| {
                let (ea, eb) = (ca.distance_sq(pa) * wa, cb.distance_sq(pb) * wb);
                // A plain select, not `f64::max` (no NaN here: the points are finite).
                if ea > eb {
                    ea
                } else {
                    eb
                }
            }));
        }
        // The first largest error over 1 (the same vertex the step-by-step search chose).
        let mut best = (0usize, 1.0f64);
        for (x, &e) in errors.iter().enumerate() {
            if e > best.1 {
                best = (i + 1 + x, e);
            }
        }
        (best.1 > 1.0).then_some(best.0)
    }
}

fn wrap(u: f64, closed: bool) -> f64 {
    if closed {
        // `rem_euclid` is a libm call: only where `u` is outside `[0, 1)`.
        let w = if (0.0..1.0).contains(&u) {
            u
        } else {
            u.rem_euclid(1.0)
        };
        if w >= 1.0 {
            0.0
        } else {
            w
        }
    } else {
        u.clamp(0.0, 1.0)
    }
}

/// Calls `f(fraction, point)` for every break strictly inside the arc that starts at `start`
/// and runs `len` forward (or backward when `backward`).
fn collect_breaks(
    br: &[Break],
    total: f64,
    closed: bool,
    start: f64,
    len: f64,
    backward: bool,
    mut f: impl FnMut(f64, Point),
) {
    if len <= 0.0 {
        return;
    }
    let tol = total * 1e-12;
    let inside = |d: f64| d > tol && d < len - tol;
    // The breaks ascend by arc length: only those about the arc are visited (the test on
    // each is the exact one), in ascending order, or cyclically from `start` on a closed
    // contour read forward.
    let margin = 4.0 * tol;
    if closed && !backward {
        let n = br.len();
        let first = br.partition_point(|b| b.arc < start - margin);
        for step in 0..n {
            let (idx, wrapped) = if first + step < n {
                (first + step, false)
            } else {
                (first + step - n, true)
            };
            let b = &br[idx];
            let offset = if wrapped {
                b.arc + total - start
            } else {
                b.arc - start
            };
            if offset > len + margin {
                break;
            }
            let d = (b.arc - start).rem_euclid(total);
            if inside(d) {
                f(d / len, b.point);
            }
        }
        return;
    }
    let (lo, hi) = if backward {
        (start - len - margin, start + margin)
    } else {
        (start - margin, start + len + margin)
    };
    let from = br.partition_point(|b| b.arc < lo);
    let to = br.partition_point(|b| b.arc <= hi);
    for b in &br[from..to.max(from)] {
        let d = if backward {
            start - b.arc
        } else {
            b.arc - start
        };
        if inside(d) {
            f(d / len, b.point);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pair(source: usize, target: usize, cost: f64) -> FeaturePair {
        FeaturePair {
            source,
            target,
            cost,
        }
    }

    #[test]
    fn one_to_one_keeps_the_cheapest() {
        let pairs = [
            pair(0, 0, 0.5),
            pair(0, 1, 0.1),
            pair(1, 2, 0.3),
            pair(2, 2, 0.2),
        ];
        assert_eq!(one_to_one(&pairs), vec![pair(0, 1, 0.1), pair(2, 2, 0.2)]);
        // Ties: the earlier pair stays.
        let pairs = [pair(0, 0, 0.5), pair(0, 1, 0.5)];
        assert_eq!(one_to_one(&pairs), vec![pair(0, 0, 0.5)]);
    }

    fn square(size: f64) -> Vec<Point> {
        vec![
            Point::new(0.0, 0.0),
            Point::new(size, 0.0),
            Point::new(size, size),
            Point::new(0.0, size),
        ]
    }

    #[test]
    fn polygon_vertices_reproduced_and_proportional() {
        // Square against a rectangle with an extra vertex on one edge; corners paired.
        let s = Contour::polygon(&square(1.0)).unwrap();
        let t_pts = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(4.0, 0.0),
            Point::new(4.0, 2.0),
            Point::new(0.0, 2.0),
        ];
        let t = Contour::polygon(&t_pts).unwrap();
        let su = [0.0, 0.25, 0.5, 0.75];
        let tu = [0.0, 4.0 / 12.0, 6.0 / 12.0, 10.0 / 12.0];
        let pairs = [
            pair(0, 0, 0.0),
            pair(1, 1, 0.0),
            pair(2, 2, 0.0),
            pair(3, 3, 0.0),
        ];
        let c = correspond(
            &s,
            &t,
            &su,
            &tu,
            &pairs,
            false,
            &CorrespondenceParams::default(),
        )
        .unwrap();
        assert_eq!(c.source.len(), 5);
        assert_eq!(c.target.len(), 5);
        for p in square(1.0) {
            assert!(c.source.contains(&p));
        }
        for p in t_pts {
            assert!(c.target.contains(&p));
        }
        // The target's extra vertex at a quarter of its first edge sits on the source's first
        // edge at a quarter too.
        let k = c
            .target
            .iter()
            .position(|p| *p == Point::new(1.0, 0.0))
            .unwrap();
        assert!((c.source[k] - Point::new(0.25, 0.0)).hypot() < 1e-12);
    }

    #[test]
    fn clockwise_source_reported_in_its_own_direction() {
        let mut cw = square(1.0);
        cw.reverse();
        let s = Contour::polygon(&cw).unwrap();
        let t = Contour::polygon(&square(2.0)).unwrap();
        let su = [0.0];
        let tu = [0.0];
        let c = correspond(
            &s,
            &t,
            &su,
            &tu,
            &[pair(0, 0, 0.0)],
            false,
            &CorrespondenceParams::default(),
        )
        .unwrap();
        assert_eq!(c.source, cw);
        for w in c.source_s.windows(2) {
            assert!(w[1] > w[0]);
        }
    }

    #[test]
    fn open_reversed_target() {
        let s = Contour::polyline(&[Point::new(0.0, 0.0), Point::new(2.0, 0.0)]).unwrap();
        let t = Contour::polyline(&[
            Point::new(0.0, 5.0),
            Point::new(0.0, 1.0),
            Point::new(0.0, 0.0),
        ])
        .unwrap();
        let c = correspond(
            &s,
            &t,
            &[0.0, 1.0],
            &[0.0, 1.0],
            &[pair(0, 1, 0.0), pair(1, 0, 0.0)],
            true,
            &CorrespondenceParams::default(),
        )
        .unwrap();
        assert_eq!(
            c.target,
            vec![
                Point::new(0.0, 0.0),
                Point::new(0.0, 1.0),
                Point::new(0.0, 5.0)
            ]
        );
        assert_eq!(c.source[0], Point::new(0.0, 0.0));
        assert!((c.source[1] - Point::new(0.4, 0.0)).hypot() < 1e-12);
        assert_eq!(c.source[2], Point::new(2.0, 0.0));
    }

    /// Douglas-Peucker on two polygons at once, written plainly: recursion, kurbo's nearest
    /// point on a line for the distances, and the first largest of `d / tolerance` over 1.
    fn plain_joint_dp(
        a: &[Point],
        b: &[Point],
        anchors: &[usize],
        closed: bool,
        rel: f64,
    ) -> Vec<bool> {
        use kurbo::{Line, ParamCurveNearest};
        let n = a.len();
        let (ta, tb) = (rel * diagonal(a), rel * diagonal(b));
        let mut keep = vec![false; n];
        let mut ends: Vec<usize> = anchors.to_vec();
        if !closed {
            ends.push(n - 1);
        }
        for &k in &ends {
            keep[k] = true;
        }
        fn rec(a: &[Point], b: &[Point], t: (f64, f64), i: usize, j: usize, keep: &mut [bool]) {
            let n = a.len();
            let mut best = (0, 1.0);
            for k in i + 1..j {
                let d = |v: &[Point], tol: f64| {
                    Line::new(v[i % n], v[j % n])
                        .nearest(v[k % n], 0.0)
                        .distance_sq
                        .sqrt()
                        / tol
                };
                let e = d(a, t.0).max(d(b, t.1));
                if e > best.1 {
                    best = (k, e);
                }
            }
            if best.1 > 1.0 {
                keep[best.0 % n] = true;
                rec(a, b, t, i, best.0, keep);
                rec(a, b, t, best.0, j, keep);
            }
        }
        let m = ends.len();
        for x in 0..if closed { m } else { m - 1 } {
            let (i, j) = (ends[x], ends[(x + 1) % m]);
            let j = if j > i { j } else { j + n };
            rec(a, b, (ta, tb), i, j, &mut keep);
        }
        keep
    }

    /// The joint simplification keeps what the plain recursion keeps, on noisy polygons long
    /// enough for its spans to split in parallel, closed (a span wrapping past the end) and
    /// open, with one anchor and with several; and the same on one thread as on the pool.
    #[test]
    fn joint_simplification_is_plain_douglas_peucker() {
        let mut rng = crate::fixtures::Lcg(17);
        let n = 3 * PARALLEL_SPAN + 123;
        let noisy = |rng: &mut crate::fixtures::Lcg, lobes: f64, noise: f64| -> Vec<Point> {
            (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    let r = 100.0 + 20.0 * (lobes * a).sin() + rng.range(-noise, noise);
                    Point::new(r * a.cos(), r * a.sin())
                })
                .collect()
        };
        let a = noisy(&mut rng, 5.0, 0.2);
        let b = noisy(&mut rng, 3.0, 0.0);
        for (anchors, closed) in [
            (vec![n - 500], true),
            (vec![0, 4000, 4001, 9000, n - 7], true),
            (vec![0, 2500, 11_000], false),
        ] {
            let plain = plain_joint_dp(&a, &b, &anchors, closed, 1e-4);
            let fast = simplify_jointly(&a, &b, &anchors, closed, 1e-4);
            let kept = fast.iter().filter(|k| **k).count();
            assert!(kept > n / 4 && kept < n, "{kept} of {n} kept");
            assert!(fast == plain, "anchors {anchors:?}, closed {closed}");
            #[cfg(feature = "rayon")]
            {
                let one = rayon::ThreadPoolBuilder::new()
                    .num_threads(1)
                    .build()
                    .unwrap()
                    .install(|| simplify_jointly(&a, &b, &anchors, closed, 1e-4));
                assert!(one == fast);
            }
        }
    }
}

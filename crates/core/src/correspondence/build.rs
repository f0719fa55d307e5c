//! The `correspond` phases: anchors from the pairs, the arcs between them filled with the
//! breaks of both sides (in parallel when big), the joint simplification, the input's terms.

use kurbo::Point;

use super::arcs::{breaks, collect_breaks, point_at_arc, ArcLookup};
use super::simplify::simplify_jointly;
use super::{one_to_one, Correspondence, CorrespondenceParams};
use crate::contour::Contour;
use crate::error::Error;
use crate::stage::FeaturePair;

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

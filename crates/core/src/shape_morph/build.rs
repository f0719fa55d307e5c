//! Building a `ShapeMorph`: the parts, their references and order, their offsets and the
//! vanishing and appearing contours' rest frames.

use kurbo::{Point, Vec2};

use crate::analysis::ShapeAnalysis;
use crate::assign::Assignment;
use crate::correspondence::{outline_vertices, CorrespondenceParams};
use crate::error::Error;
use crate::morph::Morph;
use crate::pose::Pose;
use crate::similarity::mean;

use super::placement::{anchor_part, cinv, cmul, interior_point, motion};
use super::{ContourParams, Part, PartKind, Placement, Reference, ShapeMorph};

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
}

//! The pairing step: copies matched by each pairing method, their contour pairs and feature pairs scored.

use kurbo::{Affine, ParamCurve, Point};
use shapemorph::{Pipeline, Shape, ShapeMorph};
use shapemorph_fixtures::Lcg;

use super::copies::{describe, distance_to_polygon, kinds, make_copy, Copy, Symmetry};
use super::inputs::{Input, Set};
use super::{analyse, Tallies, CONDITIONS, NEAR, TURNED};
use crate::geometry::best_turn;
use crate::methods::centroid::Centroid;

/// Pairing and point-accuracy counts of one method, condition and set.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Pairing {
    pub(super) shapes: usize,
    pub(super) shapes_right: usize,
    pub(super) contours: usize,
    pub(super) contours_right: usize,
    pub(super) failed: usize,
    pub(super) feature_pairs: usize,
    pub(super) within_1: usize,
    pub(super) within_near: usize,
    pub(super) err_sum: f64,
    /// Rightly paired contours whose feature pairs were scored, and those among them whose
    /// features are matched turned by more than [`TURNED`] from the truth.
    pub(super) scored: usize,
    pub(super) turned: usize,
    /// The same up to the shape's own symmetries (see [`score_pairing`]).
    pub(super) sym_shapes_right: usize,
    pub(super) sym_contours_right: usize,
    pub(super) sym_feature_pairs: usize,
    pub(super) sym_within_near: usize,
}

impl Pairing {
    pub(super) fn add(&mut self, o: &Pairing) {
        self.shapes += o.shapes;
        self.shapes_right += o.shapes_right;
        self.contours += o.contours;
        self.contours_right += o.contours_right;
        self.failed += o.failed;
        self.feature_pairs += o.feature_pairs;
        self.within_1 += o.within_1;
        self.within_near += o.within_near;
        self.err_sum += o.err_sum;
        self.scored += o.scored;
        self.turned += o.turned;
        self.sym_shapes_right += o.sym_shapes_right;
        self.sym_contours_right += o.sym_contours_right;
        self.sym_feature_pairs += o.sym_feature_pairs;
        self.sym_within_near += o.sym_within_near;
    }
}

/// A pipeline of the default stages with another assigner.
pub(super) fn with_assigner(
    mut p: Pipeline,
    a: impl shapemorph::stage::ContourAssigner + 'static,
) -> Pipeline {
    p.assigner = std::sync::Arc::new(a);
    p
}

/// The methods of the pairing run: name, pipeline, and which analyses it shares (methods of
/// one family have the same sampling, detector and descriptor).
pub(super) fn pairing_methods() -> Vec<(&'static str, Pipeline, usize)> {
    vec![
        ("default (procrustes)", shapemorph::default_pipeline(), 0),
        (
            "index assigner",
            with_assigner(
                shapemorph::default_pipeline(),
                shapemorph::assign::Index::default(),
            ),
            0,
        ),
        (
            "flubber piece order (bench/centroid)",
            with_assigner(shapemorph::default_pipeline(), Centroid::default()),
            0,
        ),
        (
            "flubber's method (flubber_pipeline + piece order)",
            with_assigner(shapemorph::flubber_pipeline(), Centroid::default()),
            1,
        ),
    ]
}

/// Scores a morph against the copy: the pairing, and the feature pairs of the right pairs;
/// strictly (the known similarity is the truth) into `t` and `by_kind`, and up to the
/// shape's own symmetries (the truth composed with whichever of them, or none, pairs the
/// most contours right and then gives the least total error) into `t`'s `sym_` counts.
pub(super) fn score_pairing(
    src: &Shape,
    copy: &Copy,
    morph: &ShapeMorph,
    syms: &[Symmetry],
    t: &mut Pairing,
    mut by_kind: Option<&mut [Pairing; 4]>,
) -> Vec<(usize, Option<usize>)> {
    let kind = kinds(src);
    let n = src.len();
    let identity = Symmetry {
        turn: Affine::IDENTITY,
        onto: (0..n).collect(),
    };
    // Per contour: right or not, and its feature pairs' counts.
    let score = |sym: &Symmetry| -> (Vec<bool>, Vec<Option<Pairing>>) {
        let right: Vec<bool> = (0..n)
            .map(|i| morph.assignment().target_of(i) == Some(copy.image[sym.onto[i]]))
            .collect();
        let mut per_contour: Vec<Option<Pairing>> = vec![None; n];
        for (k, pair) in morph.pairs().iter().enumerate() {
            let (Some(i), Some(j)) = (pair.source, pair.target) else {
                continue;
            };
            if copy.image[sym.onto[i]] != j {
                continue;
            }
            let Some(m) = morph.morph(k) else {
                continue;
            };
            let per = copy.perimeters[j];
            let fps = m.pairs();
            let truths: Vec<Point> = fps
                .iter()
                .map(|fp| copy.sim * (sym.turn * fp.source.point))
                .collect();
            let partners: Vec<Point> = fps.iter().map(|fp| fp.target.point).collect();
            let mut c = Pairing {
                scored: 1,
                ..Pairing::default()
            };
            // Fewer than 3 features say nothing about a turn.
            if truths.len() >= 3 && best_turn(&truths, &partners).abs() > TURNED {
                c.turned = 1;
            }
            for (truth, q) in truths.iter().zip(&partners) {
                let e = truth.distance(*q) / per;
                c.feature_pairs += 1;
                c.err_sum += e;
                c.within_1 += usize::from(e <= 0.01);
                c.within_near += usize::from(e <= NEAR);
            }
            per_contour[i] = Some(c);
        }
        (right, per_contour)
    };
    let (right, per_contour) = score(&identity);
    let mut wrong = Vec::new();
    t.shapes += 1;
    t.contours += n;
    for (i, &r) in right.iter().enumerate() {
        if r {
            t.contours_right += 1;
        } else {
            wrong.push((i, morph.assignment().target_of(i)));
        }
    }
    if wrong.is_empty() {
        t.shapes_right += 1;
    }
    for (i, c) in per_contour.iter().enumerate() {
        if let Some(c) = c {
            t.add(c);
            if let Some(b) = by_kind.as_deref_mut() {
                b[kind[i]].add(c);
            }
        }
    }
    // Up to symmetry: the best of the identity and the shape's own turns.
    let key = |r: &[bool], p: &[Option<Pairing>]| {
        let err: f64 = p.iter().flatten().map(|c| c.err_sum).sum();
        (r.iter().filter(|&&x| x).count(), -err)
    };
    let mut best = (right, per_contour);
    for sym in syms {
        let cand = score(sym);
        let (a, b) = (key(&cand.0, &cand.1), key(&best.0, &best.1));
        if a.0 > b.0 || (a.0 == b.0 && a.1 > b.1) {
            best = cand;
        }
    }
    let right_sym = best.0.iter().filter(|&&x| x).count();
    t.sym_contours_right += right_sym;
    t.sym_shapes_right += usize::from(right_sym == n);
    for c in best.1.iter().flatten() {
        t.sym_feature_pairs += c.feature_pairs;
        t.sym_within_near += c.within_near;
    }
    wrong
}

/// How well the chosen pairing fits the copy under the assigner's own transform: the largest,
/// over paired contours, mean distance from the transformed source outline (every k-th point
/// of the dense outline) to its partner, over the copy's size (the square root of its filled
/// area). Small for a wrong pairing means the shape has a symmetry that makes it as good.
pub(super) fn pairing_residual(dense: &[Vec<Point>], copy: &Copy, morph: &ShapeMorph) -> f64 {
    let tr = morph.assignment().transform;
    let size = copy.shape.area().abs().sqrt().max(f64::MIN_POSITIVE);
    let mut worst = 0.0f64;
    for p in morph.pairs() {
        let (Some(i), Some(j)) = (p.source, p.target) else {
            continue;
        };
        let tgt: Vec<Point> = copy
            .shape
            .contour(j)
            .segments()
            .iter()
            .map(|s| s.start())
            .collect();
        let step = (dense[i].len() / 200).max(1);
        let pts: Vec<Point> = dense[i].iter().step_by(step).copied().collect();
        let mean = pts
            .iter()
            .map(|q| distance_to_polygon(&tgt, tr.apply(*q)))
            .sum::<f64>()
            / pts.len().max(1) as f64;
        worst = worst.max(mean / size);
    }
    worst
}

/// Pairing and point accuracy of shape `k`: a copy under each condition, matched by each
/// pairing method and scored.
pub(super) fn pair_copies(
    k: usize,
    input: &Input,
    dense: &[Vec<Point>],
    syms: &[Symmetry],
    methods: &[(&'static str, Pipeline, usize)],
    tally: &mut Tallies,
) {
    let src = &input.shape;
    let si = usize::from(input.set == Set::Icons);
    let src_an = analyse(methods, src);
    for (c, &(cname, noise, absolute)) in CONDITIONS.iter().enumerate() {
        let mut rng = Lcg(7000 + 31 * k as u64 + c as u64);
        let copy = match make_copy(dense, noise, absolute, &mut rng) {
            Ok(x) => x,
            Err(e) => {
                tally
                    .failures
                    .push(format!("{} ({cname}): no copy: {e}", input.name));
                for row in &mut tally.pairing {
                    row[c][si].failed += 1;
                }
                continue;
            }
        };
        let same_nesting = (0..src.len()).all(|i| {
            copy.shape.parent(copy.image[i]) == src.parent(i).map(|p| copy.image[p])
                && copy.shape.is_hole(copy.image[i]) == src.is_hole(i)
        });
        if !same_nesting {
            tally
                .nesting_changed
                .push(format!("{} ({cname})", input.name));
        }
        let copy_an = analyse(methods, &copy.shape);
        for (mi, (mname, p, fam)) in methods.iter().enumerate() {
            let t = &mut tally.pairing[mi][c][si];
            let morph = match (&src_an[*fam], &copy_an[*fam]) {
                (Ok(a), Ok(b)) => p.morph_shape_analyses(a, b).map_err(|e| e.to_string()),
                (Err(e), _) => Err(format!("source analysis: {e}")),
                (_, Err(e)) => Err(format!("copy analysis: {e}")),
            };
            let morph = match morph {
                Ok(m) => m,
                Err(e) => {
                    t.failed += 1;
                    tally
                        .failures
                        .push(format!("{} ({cname}), {mname}: {e}", input.name));
                    continue;
                }
            };
            let wrong = score_pairing(
                src,
                &copy,
                &morph,
                syms,
                t,
                (mi == 0).then_some(&mut tally.by_kind[c]),
            );
            if !wrong.is_empty() {
                tally.wrong_count[mi] += 1;
            }
            if mi == 0 && !wrong.is_empty() {
                let note = wrong_pairing(input, cname, &copy, &morph, dense, &wrong);
                tally.wrong_default.push(note);
            }
        }
    }
}

/// The note on a wrong pairing of the default pipeline: whose image each wrong contour
/// took, and how well the chosen pairs fit under the assigner's own transform.
pub(super) fn wrong_pairing(
    input: &Input,
    cname: &str,
    copy: &Copy,
    morph: &ShapeMorph,
    dense: &[Vec<Point>],
    wrong: &[(usize, Option<usize>)],
) -> String {
    let src = &input.shape;
    // Source index of each copy contour, to say whose image it took.
    let mut source_of = vec![0usize; src.len()];
    for (i, &j) in copy.image.iter().enumerate() {
        source_of[j] = i;
    }
    let items: Vec<String> = wrong
        .iter()
        .map(|&(i, got)| match got {
            Some(j) => format!(
                "{} took the image of {}",
                describe(src, i),
                describe(src, source_of[j])
            ),
            None => format!("{} was left without a partner", describe(src, i)),
        })
        .collect();
    // Whether the wrong pairs are as good a fit as the truth (only when
    // every contour has a partner).
    let fit = if wrong.iter().all(|(_, g)| g.is_some()) {
        let r = pairing_residual(dense, copy, morph);
        format!(
                ". Under the assigner's own transform the chosen pairs fit the copy to {:.2}% of its size{}",
                100.0 * r,
                if r < 0.01 {
                    " (below 1%: a symmetry of the shape makes them as good as the truth)"
                } else {
                    ""
                }
            )
    } else {
        String::new()
    };
    format!(
        "{} ({cname}, {} contours): {}{fit}",
        input.name,
        src.len(),
        items.join("; ")
    )
}

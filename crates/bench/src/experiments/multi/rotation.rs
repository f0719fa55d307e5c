//! The rotation step: each shape morphed into itself turned, the frames checked.

use kurbo::{Affine, BezPath, Point};
use shapemorph::{Pipeline, Placement, Shape, ShapeMorph};

use super::copies::kinds;
use super::inputs::{Input, Set};
use super::{analyse, Tallies, FRAMES};
use crate::geometry::{best_turn, crossing_pairs, signed_area, winding_number};

/// Rotation-morph counts of one method, angle and set.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Rotation {
    pub(super) morphs: usize,
    pub(super) failed: usize,
    pub(super) nest_frames: usize,
    pub(super) nest_ok: usize,
    pub(super) apart_frames: usize,
    pub(super) apart_ok: usize,
    pub(super) worst: f64,
    pub(super) worst_sum: f64,
    pub(super) worst_t0: f64,
}

impl Rotation {
    pub(super) fn add(&mut self, o: &Rotation) {
        self.morphs += o.morphs;
        self.failed += o.failed;
        self.nest_frames += o.nest_frames;
        self.nest_ok += o.nest_ok;
        self.apart_frames += o.apart_frames;
        self.apart_ok += o.apart_ok;
        self.worst = self.worst.max(o.worst);
        self.worst_sum += o.worst_sum;
        self.worst_t0 = self.worst_t0.max(o.worst_t0);
    }
}

pub(super) fn rotation_methods() -> Vec<(&'static str, Pipeline, usize)> {
    let mut independent = shapemorph::default_pipeline();
    independent.contours.placement = Placement::Independent;
    vec![
        (
            "default (placement follow)",
            shapemorph::default_pipeline(),
            0,
        ),
        ("default, placement independent", independent, 0),
        ("flubber_pipeline", shapemorph::flubber_pipeline(), 1),
    ]
}

/// What went wrong in one rotation morph.
#[derive(Clone, Debug, Default)]
pub(super) struct RotationCase {
    /// Frames that lose the nesting, and frames in which contours meet.
    pub(super) nest_bad: usize,
    pub(super) apart_bad: usize,
    /// Every frame contour's turn from t = 0 to t = 0.5 (degrees), by source contour.
    pub(super) turns: Vec<(usize, f64)>,
}

/// Frame checks of one rotation morph.
pub(super) fn score_rotation(
    src: &Shape,
    morph: &ShapeMorph,
    check_frames: bool,
    t: &mut Rotation,
) -> RotationCase {
    let mut case = RotationCase::default();
    let area0 = src.area().abs().max(f64::MIN_POSITIVE);
    let pairs = morph.pairs();
    let mut part_of_source = vec![usize::MAX; src.len()];
    for (k, p) in pairs.iter().enumerate() {
        if let Some(i) = p.source {
            part_of_source[i] = k;
        }
    }
    let target = morph.target().shape();
    // +1 outer, -1 hole, 0 neither, by the source's classification (the target's for a
    // contour that appears).
    let sign: Vec<f64> = pairs
        .iter()
        .map(|p| {
            let (s, i) = match (p.source, p.target) {
                (Some(i), _) => (src, i),
                (None, Some(j)) => (target, j),
                _ => return 0.0,
            };
            if s.is_hole(i) {
                -1.0
            } else if s.is_outer(i) {
                1.0
            } else {
                0.0
            }
        })
        .collect();
    let nested: Vec<(usize, usize)> = (0..src.len())
        .filter_map(|i| {
            src.parent(i)
                .map(|p| (part_of_source[i], part_of_source[p]))
        })
        .filter(|&(a, b)| a != usize::MAX && b != usize::MAX)
        .collect();
    let mut worst = 0.0f64;
    let mut frame = Vec::new();
    for f in 0..FRAMES {
        let time = f as f64 / (FRAMES - 1) as f64;
        morph.frame_into(time, &mut frame);
        let area: f64 = frame
            .iter()
            .zip(&sign)
            .map(|(c, s)| s * signed_area(c).abs())
            .sum();
        let dev = (area - area0).abs() / area0;
        worst = worst.max(dev);
        if f == 0 {
            t.worst_t0 = t.worst_t0.max(dev);
        }
        if !check_frames {
            continue;
        }
        let crossings = crossing_pairs(&frame);
        t.apart_frames += 1;
        t.apart_ok += usize::from(crossings.is_empty());
        case.apart_bad += usize::from(!crossings.is_empty());
        if !nested.is_empty() {
            t.nest_frames += 1;
            let ok = nested.iter().all(|&(k, kp)| {
                let key = (k.min(kp), k.max(kp));
                !crossings.contains(&key)
                    && frame[k]
                        .first()
                        .is_some_and(|q| winding_number(&frame[kp], *q) != 0)
            });
            t.nest_ok += usize::from(ok);
            case.nest_bad += usize::from(!ok);
        }
    }
    t.morphs += 1;
    t.worst = t.worst.max(worst);
    t.worst_sum += worst;
    let (f0, f1) = (morph.frame(0.0), morph.frame(0.5));
    case.turns = pairs
        .iter()
        .enumerate()
        .filter_map(|(k, p)| p.source.map(|i| (i, best_turn(&f0[k], &f1[k]))))
        .collect();
    case
}

/// Rotation morphs of `input`: the shape morphed into itself turned by 90° and 180° by each
/// rotation method, and the frames checked.
pub(super) fn turn_morphs(
    input: &Input,
    dense: &[Vec<Point>],
    rot_methods: &[(&'static str, Pipeline, usize)],
    tally: &mut Tallies,
) {
    let src = &input.shape;
    let si = usize::from(input.set == Set::Icons);
    let touches = !crossing_pairs(dense).is_empty();
    if touches {
        tally.touching.push(input.name.clone());
    }
    let rot_an = analyse(rot_methods, src);
    let centre = src.bounding_box().center();
    for (ai, deg) in [90.0f64, 180.0].into_iter().enumerate() {
        let turn = Affine::rotate_about(deg.to_radians(), centre);
        let mut path = BezPath::new();
        for c in src.contours() {
            path.extend(turn * c.to_bezpath());
        }
        let turned = match Shape::from_bezpath(&path) {
            Ok(s) => s,
            Err(e) => {
                tally
                    .failures
                    .push(format!("{} turned {deg}°: {e}", input.name));
                for row in &mut tally.rotation {
                    row[ai][si].failed += 1;
                }
                continue;
            }
        };
        let turned_an = analyse(rot_methods, &turned);
        for (mi, (mname, p, fam)) in rot_methods.iter().enumerate() {
            let t = &mut tally.rotation[mi][ai][si];
            let morph = match (&rot_an[*fam], &turned_an[*fam]) {
                (Ok(a), Ok(b)) => p.morph_shape_analyses(a, b).map_err(|e| e.to_string()),
                (Err(e), _) => Err(format!("source analysis: {e}")),
                (_, Err(e)) => Err(format!("turned analysis: {e}")),
            };
            match morph {
                Ok(m) => {
                    let case = score_rotation(src, &m, !touches, t);
                    if mi == 0 && (case.nest_bad > 0 || case.apart_bad > 0) {
                        let kind = kinds(src);
                        let turns: Vec<String> = case
                            .turns
                            .iter()
                            .map(|&(i, a)| {
                                let what = ["largest outer", "outer", "hole", "island"][kind[i]];
                                format!("#{i} {what} {a:+.0}°")
                            })
                            .collect();
                        tally.rotation_default.push(format!(
                            "{} turned {deg}°: nesting lost in {} of {FRAMES} frames, contours meet in {}; each contour's turn at t = 0.5: {}",
                            input.name,
                            case.nest_bad,
                            case.apart_bad,
                            turns.join(", ")
                        ));
                    }
                }
                Err(e) => {
                    t.failed += 1;
                    tally
                        .failures
                        .push(format!("{} turned {deg}°, {mname}: {e}", input.name));
                }
            }
        }
    }
}

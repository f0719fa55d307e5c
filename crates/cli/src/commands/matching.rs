//! `shapemorph match`: the feature correspondence of two shapes. [`MatchReport`] is built
//! once from the matching, then written as JSON, as text, and as a plot.

use std::path::Path;

use shapemorph::{
    numerics::Similarity,
    stage::{Alignment, FeaturePoint},
    Pipeline, Pose, ShapeMatching,
};
use shapemorph_svg::{correspondence_plot, PlotShape, DEFAULT_PRECISION};

use super::features::flat_features;
use crate::args::{Common, Report};
use crate::files::{refuse_overwrite, shown, write_atomic};
use crate::input::{both_sides, display_name, failure, outline, pipeline_for, shape};
use crate::schema::{to_json, JsonContourPair, JsonFeature, JsonPair, MatchJson};
use crate::Failure;

/// Prints the correspondence of `src` and `tgt`, and draws it with `--plot`.
pub(super) fn run(src: &Path, tgt: &Path, report: &Report, common: &Common) -> Result<(), Failure> {
    let plot = report.plot.as_deref();
    let mut inputs = vec![src, tgt];
    if let Some(s) = &common.spec {
        inputs.push(s);
    }
    if let Some(p) = plot {
        refuse_overwrite(p, &inputs)?;
    }
    let pipe = pipeline_for(common)?;
    // Each input is dropped once its shape (and, for a plot, its outline) is built: a big
    // input's point lists and paths would otherwise stay in memory through the analysis.
    let ((a_shape, a_outline, a_analysis), (b_shape, b_outline, b_analysis)) =
        both_sides(src, tgt, common, |path, input, whole| {
            let outline = plot.map(|_| outline(&input, common));
            let shape = shape(path, (&input, whole), common)?;
            drop(input);
            let analysis = pipe.analyze_shape(&shape);
            Ok((shape, outline, analysis))
        })?;
    if a_shape.len() == 1 && b_shape.len() == 1 {
        let (ac, bc) = (
            a_shape.contour(0).is_closed(),
            b_shape.contour(0).is_closed(),
        );
        if ac != bc {
            let word = |c: bool| if c { "closed" } else { "open" };
            return Err(Failure::BadInput(format!(
                "incompatible shapes: {} is {} and {} is {}; both must be closed or both open",
                shown(src),
                word(ac),
                shown(tgt),
                word(bc),
            )));
        }
    }
    let (a, b) = (a_analysis.map_err(failure)?, b_analysis.map_err(failure)?);
    // The feature matching only: no vertex correspondence, no interpolation.
    let matching = pipe.match_shape_analyses(&a, &b).map_err(failure)?;
    drop((a, b));
    let found = MatchReport::new(&matching, &pipe);
    drop(matching);
    let prec = common.precision.unwrap_or(DEFAULT_PRECISION);
    let output = if report.json {
        to_json(&found.json())?
    } else {
        found.text(prec)
    };
    if let (Some(p), Some(a_path), Some(b_path)) = (plot, a_outline, b_outline) {
        let svg = correspondence_plot(
            &PlotShape {
                path: &a_path,
                features: &found.source.points,
                label: &display_name(src),
            },
            &PlotShape {
                path: &b_path,
                features: &found.target.points,
                label: &display_name(tgt),
            },
            &found
                .pairs
                .iter()
                .map(|&(u, v, _)| (u, v))
                .collect::<Vec<_>>(),
            &super::plot_options(prec),
        );
        write_atomic(p, svg.as_bytes())?;
    }
    print!("{output}");
    Ok(())
}

/// The features of one side, flat in contour order (each as its pair was matched), with the
/// offset of each contour's first feature and whether each feature is in a pair.
struct SideFeatures {
    points: Vec<FeaturePoint>,
    offsets: Vec<usize>,
    used: Vec<bool>,
}

impl SideFeatures {
    /// The contour of flat feature `u`.
    fn contour_of(&self, u: usize) -> usize {
        self.offsets.partition_point(|&o| o <= u) - 1
    }

    /// Flat feature `u` as JSON.
    fn json(&self, u: usize) -> JsonFeature {
        JsonFeature::new(&self.points[u], self.contour_of(u))
    }

    /// The flat indices of the features in no pair.
    fn discarded(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.used.len()).filter(|&u| !self.used[u])
    }

    /// The discarded features by contour and number, as `shapemorph features` numbers them
    /// (from 0, as the pairs are numbered): `0`, or `2 (0:3, 1:0)`.
    fn discarded_text(&self) -> String {
        let d: Vec<String> = self
            .discarded()
            .map(|u| {
                let c = self.contour_of(u);
                format!("{c}:{}", u - self.offsets[c])
            })
            .collect();
        if d.is_empty() {
            "0".to_owned()
        } else {
            format!("{} ({})", d.len(), d.join(", "))
        }
    }
}

/// A contour pair of the assignment.
struct ContourRow {
    source: Option<usize>,
    target: Option<usize>,
    /// The assigner's cost.
    cost: f64,
    /// The feature matching's cost, where the pair was matched.
    match_cost: Option<f64>,
    /// The indices (into [`MatchReport::pairs`]) of the pair's feature pairs.
    pairs: Vec<usize>,
}

/// What `match` reports, built once from the matching and written three ways.
struct MatchReport {
    pose: Pose,
    /// The feature matchings' total cost.
    cost: f64,
    source: SideFeatures,
    target: SideFeatures,
    /// The one-to-one feature pairs of every contour pair (paper §4): flat source and
    /// target feature indices and the pair's cost.
    pairs: Vec<(usize, usize, f64)>,
    contours: Vec<ContourRow>,
    /// The similarity each contour pair's matching implies.
    implied: Vec<Option<Similarity>>,
    /// The main contour pair: the matched pair of largest source area.
    main: Option<usize>,
    /// Whether there is more than one contour pair.
    several: bool,
    source_contours: usize,
    target_contours: usize,
    alignment: Option<Alignment>,
}

/// A side of a matching.
#[derive(Clone, Copy)]
enum Side {
    Source,
    Target,
}

/// The features of every contour of one side of `m`, flat, and where each contour's
/// features start: each as [`ShapeMatching::analyses`] has it (a paired contour's as its
/// pair was matched).
fn matched_features(m: &ShapeMatching, side: Side) -> (Vec<FeaturePoint>, Vec<usize>) {
    let shape = match side {
        Side::Source => m.source(),
        Side::Target => m.target(),
    };
    flat_features(shape.contours().iter().enumerate().map(|(i, c)| {
        let used = m.pairs().iter().enumerate().find_map(|(k, p)| {
            let (a, b) = m.analyses(k);
            match side {
                Side::Source => (p.source == Some(i)).then_some(a).flatten(),
                Side::Target => (p.target == Some(i)).then_some(b).flatten(),
            }
        });
        used.unwrap_or(c)
    }))
}

/// The one-to-one feature pairs of every contour pair (paper §4), as flat feature indices.
fn contour_pairs(m: &ShapeMatching, so: &[usize], to: &[usize]) -> Vec<(usize, usize, f64)> {
    let mut out = Vec::new();
    for (k, p) in m.pairs().iter().enumerate() {
        if let (Some(i), Some(j), Some(m)) = (p.source, p.target, m.matching(k)) {
            for fp in &m.pairs {
                out.push((so[i] + fp.source, to[j] + fp.target, fp.cost));
            }
        }
    }
    out
}

/// The side's features, with which of them `pairs` uses (`first`: the source's side of a
/// pair, else the target's).
fn side_features(
    (points, offsets): (Vec<FeaturePoint>, Vec<usize>),
    pairs: &[(usize, usize, f64)],
    first: bool,
) -> SideFeatures {
    let mut used = vec![false; points.len()];
    for &(u, v, _) in pairs {
        used[if first { u } else { v }] = true;
    }
    SideFeatures {
        points,
        offsets,
        used,
    }
}

impl MatchReport {
    fn new(m: &ShapeMatching, pipe: &Pipeline) -> MatchReport {
        let pose = pipe.pose;
        let (a, so) = matched_features(m, Side::Source);
        let (b, to) = matched_features(m, Side::Target);
        let pairs = contour_pairs(m, &so, &to);
        let source = side_features((a, so), &pairs, true);
        let target = side_features((b, to), &pairs, false);
        let contours = m
            .pairs()
            .iter()
            .enumerate()
            .map(|(k, p)| ContourRow {
                source: p.source,
                target: p.target,
                cost: p.cost,
                match_cost: m.matching(k).map(|c| c.matching.cost),
                pairs: (0..pairs.len())
                    .filter(|&n| {
                        let (u, v, _) = pairs[n];
                        Some(source.contour_of(u)) == p.source
                            && Some(target.contour_of(v)) == p.target
                    })
                    .collect(),
            })
            .collect();
        let cost: f64 = (0..m.contour_count())
            .filter_map(|k| m.matching(k).map(|c| c.matching.cost))
            .sum();
        let implied: Vec<Option<Similarity>> = (0..m.contour_count())
            .map(|k| {
                m.matching(k).and_then(|c| {
                    shapemorph::numerics::pose::implied_similarity(
                        &c.source,
                        &c.target,
                        &c.matching,
                        &pipe.correspondence,
                    )
                })
            })
            .collect();
        let main = (0..m.contour_count())
            .filter(|&k| implied[k].is_some())
            .max_by(|&x, &y| {
                let area = |k: usize| {
                    m.pairs()[k]
                        .source
                        .map_or(0.0, |i| m.source().shape().contour(i).signed_area().abs())
                };
                area(x).total_cmp(&area(y)).then(y.cmp(&x))
            });
        MatchReport {
            pose,
            cost,
            source,
            target,
            pairs,
            contours,
            implied,
            main,
            several: m.contour_count() > 1,
            source_contours: m.source().len(),
            target_contours: m.target().len(),
            alignment: m.matching(0).map(|c| c.matching.alignment),
        }
    }

    /// The turn (degrees) of contour pair `k`'s implied similarity.
    fn turn(&self, k: usize) -> Option<f64> {
        self.implied[k].map(|s| s.rotation.to_degrees())
    }

    /// The scale of contour pair `k`'s implied similarity.
    fn scale(&self, k: usize) -> Option<f64> {
        self.implied[k].map(|s| s.scale)
    }

    fn json_pair(&self, n: usize) -> JsonPair {
        let (u, v, cost) = self.pairs[n];
        JsonPair {
            source: self.source.json(u),
            target: self.target.json(v),
            cost,
        }
    }

    /// `match --json`.
    fn json(&self) -> MatchJson {
        let contours = self
            .contours
            .iter()
            .enumerate()
            .map(|(k, row)| JsonContourPair {
                source: row.source,
                target: row.target,
                cost: row.cost,
                match_cost: row.match_cost,
                turn: self.turn(k),
                scale: self.scale(k),
                pairs: row.pairs.iter().map(|&n| self.json_pair(n)).collect(),
            })
            .collect();
        MatchJson {
            cost: self.cost,
            pairs: (0..self.pairs.len()).map(|n| self.json_pair(n)).collect(),
            contours,
            discarded_source: self
                .source
                .discarded()
                .map(|u| self.source.json(u))
                .collect(),
            discarded_target: self
                .target
                .discarded()
                .map(|v| self.target.json(v))
                .collect(),
            source_features: self.source.points.len(),
            target_features: self.target.points.len(),
            alignment: self.alignment,
            pose: self.pose,
            turn: self.main.and_then(|k| self.turn(k)),
            scale: self.main.and_then(|k| self.scale(k)),
        }
    }

    /// `match` as text, coordinates with `prec` decimals: a line a pair, by contour pair.
    fn text(&self, prec: u8) -> String {
        let f = |x: f64| shapemorph_svg::fmt_num(x, prec);
        let side = |x: Option<usize>| x.map_or("-".to_owned(), |i| i.to_string());
        let mut s = format!(
            "cost {}\n{} pairs of {} source and {} target features",
            self.cost,
            self.pairs.len(),
            self.source.points.len(),
            self.target.points.len()
        );
        if self.several {
            s.push_str(&format!(
                " in {} source and {} target contours",
                self.source_contours, self.target_contours
            ));
        }
        s.push_str(":\n");
        let mut n = 0;
        for row in &self.contours {
            if self.several {
                s.push_str(&format!(
                    "contour {} -> {}  cost {}\n",
                    side(row.source),
                    side(row.target),
                    f(row.cost)
                ));
            }
            if row.match_cost.is_none() {
                continue;
            }
            for &k in &row.pairs {
                let (u, v, cost) = self.pairs[k];
                let (a, b) = (&self.source.points[u], &self.target.points[v]);
                s.push_str(&format!(
                    "{:>4}  ({}, {}) -> ({}, {})  cost {}\n",
                    n,
                    f(a.point.x),
                    f(a.point.y),
                    f(b.point.x),
                    f(b.point.y),
                    cost
                ));
                n += 1;
            }
        }
        s.push_str(&format!(
            "discarded: {} source, {} target features (contour:feature, as `shapemorph features` numbers them)\n",
            self.source.discarded_text(),
            self.target.discarded_text()
        ));
        if let Some(k) = self.main {
            if let (Some(t), Some(sc)) = (self.turn(k), self.scale(k)) {
                s.push_str(&format!(
                    "pose {}: the main outline turns {} degrees and scales by {}\n",
                    self.pose,
                    f(t),
                    f(sc)
                ));
            }
        }
        s
    }
}

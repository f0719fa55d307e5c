//! `shapemorph features`: the feature points of one shape, as text or JSON, and a plot.

use std::path::Path;

use shapemorph::{
    stage::{Analysis, FeatureKind, FeaturePoint},
    Shape, ShapeAnalysis,
};
use shapemorph_svg::{feature_plot, PlotShape, DEFAULT_PRECISION};

use crate::args::{Common, Report};
use crate::files::{read_input, refuse_overwrite, write_atomic};
use crate::input::{display_name, failure, outline, pipeline_for, shape};
use crate::schema::{exact, to_json, ContourEntry, FeatureEntry, FeatureJson, JsonFeature};
use crate::Failure;

/// Prints the features of the shape at `shape_path`, and draws them with `--plot`.
pub(super) fn run(shape_path: &Path, report: &Report, common: &Common) -> Result<(), Failure> {
    let mut inputs = vec![shape_path];
    if let Some(s) = &common.spec {
        inputs.push(s);
    }
    if let Some(p) = &report.plot {
        refuse_overwrite(p, &inputs)?;
    }
    let pipe = pipeline_for(common)?;
    let (input, whole) = read_input(shape_path, common.open, common.largest)?;
    let s = shape(shape_path, (&input, whole), common)?;
    let a = pipe.analyze_shape(&s).map_err(failure)?;
    let prec = common.precision.unwrap_or(DEFAULT_PRECISION);
    let output = if report.json {
        to_json(&features_json(&s, &a))?
    } else {
        features_text(&s, &a, prec)
    };
    if let Some(p) = &report.plot {
        let (points, _) = flat_features(a.contours());
        let path = outline(&input, common);
        let svg = feature_plot(
            &PlotShape {
                path: &path,
                features: &points,
                label: &display_name(shape_path),
            },
            &super::plot_options(prec),
        );
        write_atomic(p, svg.as_bytes())?;
    }
    print!("{output}");
    Ok(())
}

/// The samples of every contour of `a`.
fn sample_count(a: &ShapeAnalysis) -> usize {
    a.contours().iter().map(|c| c.sampled.len()).sum()
}

/// `features --json`.
fn features_json(s: &Shape, a: &ShapeAnalysis) -> FeatureJson {
    FeatureJson {
        features: a
            .contours()
            .iter()
            .enumerate()
            .flat_map(|(k, c)| {
                c.feature_points().into_iter().map(move |f| FeatureEntry {
                    point: JsonFeature::new(&f, k),
                    strength: exact(c.features[f.feature].strength),
                })
            })
            .collect(),
        contours: (0..s.len())
            .map(|k| ContourEntry {
                closed: s.contour(k).is_closed(),
                hole: s.is_hole(k),
                parent: s.parent(k),
                samples: a.contour(k).sampled.len(),
            })
            .collect(),
        closed: s.contours().iter().all(shapemorph::Contour::is_closed),
        samples: sample_count(a),
    }
}

/// `features` as text: a line a feature, by contour.
fn features_text(s: &Shape, a: &ShapeAnalysis, prec: u8) -> String {
    let f = |x: f64| shapemorph_svg::fmt_num(x, prec);
    let count: usize = a.contours().iter().map(|c| c.features.len()).sum();
    let mut out = format!("{count} features ({} samples)", sample_count(a));
    if s.len() > 1 {
        out.push_str(&format!(" in {} contours", s.len()));
    }
    out.push_str(":\n");
    for (k, c) in a.contours().iter().enumerate() {
        if s.len() > 1 {
            let role = if s.is_hole(k) {
                format!("hole of contour {}", s.parent(k).unwrap_or(0))
            } else if s.contour(k).is_closed() {
                "outline".to_owned()
            } else {
                "open".to_owned()
            };
            out.push_str(&format!("contour {k} ({role}):\n"));
        }
        for p in c.feature_points() {
            let kind = match p.kind {
                FeatureKind::Corner => "corner",
                FeatureKind::Endpoint => "endpoint",
                FeatureKind::Virtual => "virtual",
            };
            out.push_str(&format!(
                "{:>4}  ({}, {})  s {}  {kind}\n",
                p.feature,
                f(p.point.x),
                f(p.point.y),
                shapemorph_svg::fmt_num(p.s, 6)
            ));
        }
    }
    out
}

/// Every feature of the contours' analyses, flattened in contour order, with the offset of
/// each contour's first feature in the flat list.
pub(super) fn flat_features<'a>(
    contours: impl IntoIterator<Item = &'a Analysis>,
) -> (Vec<FeaturePoint>, Vec<usize>) {
    let mut flat = Vec::new();
    let mut offsets = Vec::new();
    for c in contours {
        offsets.push(flat.len());
        flat.extend(c.feature_points());
    }
    (flat, offsets)
}

//! Curve frames (`eval curves`): for the bundled example pairs, 30 frames written as
//! polylines, as cubic Béziers fitted frame by frame ([`Morph::frame_bezpath`]'s fitter), and
//! as cubic Béziers of one command structure for all frames ([`ShapeMorph::frames_bezpath`],
//! what an animated SVG needs): segments, the size of the path data at 3 decimals, and the
//! largest distance of any frame vertex from its path.
//!
//! [`Morph::frame_bezpath`]: shapemorph::Morph::frame_bezpath

use std::fmt::Write as _;
use std::path::Path;

use kurbo::{BezPath, ParamCurveNearest, PathEl, Point};
use shapemorph::ShapeMorph;

use crate::multi_strips::load;

/// The pairs measured: the README's cat and dog, and the multi-contour strip's examples.
pub const PAIRS: [(&str, &str); 6] = [
    ("cat", "dog"),
    ("horse", "dog"),
    ("ring", "ring-square"),
    ("face", "face-wink"),
    ("letter-B", "letter-P"),
    ("hand-open", "hand-spread"),
];

/// Frames of every morph (t = 0, 1/29, ..., 1).
pub const FRAMES: usize = 30;

/// The tolerance, relative to the diagonal of the two shapes' joint bounding box.
pub const RELATIVE_TOLERANCE: f64 = 1e-3;

/// SVG path data of `p` at 3 decimals (the CLI's default precision), as the CLI writes it.
fn path_data(p: &BezPath) -> String {
    shapemorph_svg::bezpath_d(p, 3)
}

/// The largest distance of a frame vertex from its own contour's subpath (subpath `k` of
/// the path is contour `k` of the frame; a subpath without segments is its move-to point).
fn deviation(frame: &[Vec<Point>], p: &BezPath) -> f64 {
    let mut subpaths: Vec<BezPath> = Vec::new();
    for el in p.elements() {
        if matches!(el, PathEl::MoveTo(_)) {
            subpaths.push(BezPath::new());
        }
        if let Some(s) = subpaths.last_mut() {
            s.push(*el);
        }
    }
    frame
        .iter()
        .zip(&subpaths)
        .map(|(c, sub)| {
            let segs: Vec<kurbo::PathSeg> = sub.segments().collect();
            let start = match sub.elements().first() {
                Some(PathEl::MoveTo(q)) => *q,
                _ => Point::ORIGIN,
            };
            c.iter()
                .map(|q| {
                    if segs.is_empty() {
                        q.distance(start)
                    } else {
                        segs.iter()
                            .map(|s| s.nearest(*q, 1e-9).distance_sq)
                            .fold(f64::INFINITY, f64::min)
                            .sqrt()
                    }
                })
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// One row: totals over the frames of one morph and one way of writing them.
#[derive(Clone, Copy, Debug, Default)]
struct Row {
    segments: usize,
    bytes: usize,
    worst: f64,
    same_structure: bool,
}

fn structure(p: &BezPath) -> Vec<std::mem::Discriminant<PathEl>> {
    p.elements().iter().map(std::mem::discriminant).collect()
}

fn rows(morph: &ShapeMorph, tol: f64) -> [Row; 3] {
    let ts: Vec<f64> = (0..FRAMES)
        .map(|k| k as f64 / (FRAMES - 1) as f64)
        .collect();
    let frames: Vec<Vec<Vec<Point>>> = ts.iter().map(|&t| morph.frame(t)).collect();
    let poly: Vec<BezPath> = ts.iter().map(|&t| morph.frame_path(t)).collect();
    let each: Vec<BezPath> = ts.iter().map(|&t| morph.frame_bezpath(t, tol)).collect();
    let compatible = morph.frames_bezpath(&ts, tol);
    let row = |paths: &[BezPath]| Row {
        segments: paths.iter().map(|p| p.segments().count()).sum(),
        bytes: paths.iter().map(|p| path_data(p).len()).sum(),
        worst: frames
            .iter()
            .zip(paths)
            .map(|(f, p)| deviation(f, p))
            .fold(0.0, f64::max),
        same_structure: paths.iter().all(|p| structure(p) == structure(&paths[0])),
    };
    [row(&poly), row(&each), row(&compatible)]
}

/// The results as markdown, and a log line per pair.
pub fn run(examples: &Path) -> Result<(String, Vec<String>), String> {
    let pipe = shapemorph::default_pipeline();
    let mut md = String::new();
    let mut log = Vec::new();
    let _ = writeln!(
        md,
        "# Curve frames: polylines, curves fitted frame by frame, curves of one structure\n"
    );
    let _ = writeln!(
        md,
        "Each pair of bundled example shapes (`examples/shapes`) morphs with the default pipeline; \
         {FRAMES} frames (t = 0, 1/{}, ..., 1) are written three ways: as polylines (`frame_path`), \
         as cubic Béziers fitted frame by frame (`frame_bezpath`: kurbo's optimising fitter on the \
         Hermite spline through the vertices, corners kept), and as cubic Béziers of one command \
         structure for all frames (`frames_bezpath`: shared breaks, a least-squares cubic per run, \
         split until every frame fits), the structure an animated SVG needs for the browser to \
         interpolate between keyframes. The tolerance is {RELATIVE_TOLERANCE} of the diagonal of \
         the two shapes' joint bounding box. Bytes: the SVG path data at 3 decimals, summed over \
         the frames. Worst: the largest distance of any frame vertex from its path, over the \
         tolerance.\n",
        FRAMES - 1
    );
    let _ = writeln!(
        md,
        "| pair | frame vertices | polyline bytes | per-frame curves: segments | bytes | worst / tol | one structure | one-structure curves: segments | bytes | worst / tol |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|");
    for (a, b) in PAIRS {
        let (sa, sb) = (load(examples, a, 0.0)?, load(examples, b, 0.0)?);
        let bb = sa.bounding_box().union(sb.bounding_box());
        let tol = RELATIVE_TOLERANCE * (bb.width().hypot(bb.height()));
        let morph = pipe
            .morph_shapes(&sa, &sb)
            .map_err(|e| format!("{a} -> {b}: {e}"))?;
        let [poly, each, comp] = rows(&morph, tol);
        let _ = writeln!(
            md,
            "| {a} → {b} | {} | {} | {} | {} | {:.2} | {} | {} | {} | {:.2} |",
            morph.vertex_count(),
            poly.bytes,
            each.segments,
            each.bytes,
            each.worst / tol,
            if each.same_structure { "yes" } else { "no" },
            comp.segments,
            comp.bytes,
            comp.worst / tol
        );
        log.push(format!(
            "{a} -> {b}: polyline {} B, per-frame {} B, one structure {} B (same structure: {})",
            poly.bytes, each.bytes, comp.bytes, comp.same_structure
        ));
        if !comp.same_structure {
            return Err(format!("{a} -> {b}: the compatible fit changed structure"));
        }
    }
    let _ = writeln!(
        md,
        "\n'one structure' says whether the per-frame fits happen to share their commands (they \
         must, for an animated SVG); the one-structure fit always does.\n\nRegenerate: `cargo run \
         --release -p shapemorph-bench --bin eval -- curves`"
    );
    Ok((md, log))
}

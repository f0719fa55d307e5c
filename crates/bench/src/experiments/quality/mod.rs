//! Morph quality (`eval quality`): self-intersection and area shrinkage of the frames.

pub mod validity;

use std::fmt::Write as _;
use std::path::Path;

use shapemorph::{
    stage::{Interpolation, PathInterpolator},
    Contour, Pipeline,
};

use crate::experiments::{Args, Res};
use crate::geometry::signed_area;
use crate::inputs::datasets::{datasets, mpeg7, NamedShape};
use crate::methods::{flubber, paper};
use crate::report::write;
use shapemorph::numerics::geom::bbox_diagonal;

#[derive(Default, Clone)]
struct Quality {
    frames: usize,
    clean_frames: usize,
    min_ratio_sum: f64,
    worst_ratio: f64,
    morphs: usize,
    failures: usize,
    /// Sum over morphs of the largest vertex step between consecutive frames (t by 0.05),
    /// as a fraction of the larger end's box diagonal, and the largest one.
    step_sum: f64,
    step_max: f64,
    /// Frames the "simple" repair blended or held.
    blended: usize,
    held: usize,
}

/// Frames at t = 0, 0.05, ..., 1 (the 19 inner ones measured); `mended` says how the
/// "simple" interpolator made a frame, when it is the one measured.
fn measure(
    i: &dyn Interpolation,
    mended: Option<&shapemorph::simple::SimpleInterpolation>,
    area_a: f64,
    area_b: f64,
    q: &mut Quality,
) {
    let mut out = Vec::new();
    let mut prev = Vec::new();
    i.frame_into(0.0, &mut prev);
    let mut last = Vec::new();
    i.frame_into(1.0, &mut last);
    let diag = bbox_diagonal(&prev)
        .max(bbox_diagonal(&last))
        .max(f64::MIN_POSITIVE);
    let mut min_ratio = f64::INFINITY;
    let mut step = 0.0f64;
    for k in 1..=20 {
        let t = k as f64 / 20.0;
        i.frame_into(t, &mut out);
        for (a, b) in prev.iter().zip(&out) {
            step = step.max(a.distance(*b) / diag);
        }
        std::mem::swap(&mut prev, &mut out);
        if k == 20 {
            break;
        }
        let f = &prev;
        q.frames += 1;
        q.clean_frames += usize::from(shapemorph::numerics::simplicity::is_simple(f, true));
        let blend = (1.0 - t) * area_a + t * area_b;
        if blend.abs() > 0.0 {
            min_ratio = min_ratio.min(signed_area(f).abs() / blend.abs());
        }
        if let Some(s) = mended {
            match s.mended(t, &mut out) {
                shapemorph::numerics::simplicity::Mended::Blend => q.blended += 1,
                shapemorph::numerics::simplicity::Mended::Hold => q.held += 1,
                shapemorph::numerics::simplicity::Mended::Raw => {}
            }
        }
    }
    q.morphs += 1;
    q.min_ratio_sum += min_ratio;
    q.step_sum += step;
    q.step_max = q.step_max.max(step);
    q.worst_ratio = if q.morphs == 1 {
        min_ratio
    } else {
        q.worst_ratio.min(min_ratio)
    };
}

const SINGLE_METHODS: [&str; 4] = [
    "paper correspondence + intrinsic",
    "paper correspondence + simple",
    "paper correspondence + linear",
    "flubber-style baseline (offset + linear)",
];

/// The single-contour rows of `eval quality` on MPEG-7 pairs.
fn quality_single(label: &str, pairs: &[(&NamedShape, &NamedShape)], md: &mut String) {
    let mut q: [Quality; 4] = Default::default();
    let mut bar = shapemorph_svg::Progress::new(pairs.len() as u64, label);
    for (a, b) in pairs.iter() {
        bar.inc(1);
        let (Ok(ca), Ok(cb)) = (Contour::polygon(&a.points), Contour::polygon(&b.points)) else {
            continue;
        };
        let (aa, ab) = (signed_area(&a.points).abs(), signed_area(&b.points).abs());
        match paper().morph(&ca, &cb) {
            Ok(m) => {
                let c = m.correspondence();
                let ii =
                    shapemorph::intrinsic::Intrinsic::default().prepare(&c.source, &c.target, true);
                let si = shapemorph::simple::SimpleInterpolation::new(
                    &c.source,
                    &c.target,
                    true,
                    &shapemorph::simple::Simple::default(),
                    None,
                );
                let li = shapemorph::linear::Linear::default().prepare(&c.source, &c.target, true);
                match (ii, si, li) {
                    (Ok(ii), Ok(si), Ok(li)) => {
                        measure(&*ii, None, aa, ab, &mut q[0]);
                        measure(&si, Some(&si), aa, ab, &mut q[1]);
                        measure(&*li, None, aa, ab, &mut q[2]);
                    }
                    _ => q[..3].iter_mut().for_each(|q| q.failures += 1),
                }
            }
            Err(_) => q[..3].iter_mut().for_each(|q| q.failures += 1),
        }
        match flubber().morph(&ca, &cb) {
            Ok(m) => {
                let c = m.correspondence();
                match shapemorph::linear::Linear::default().prepare(&c.source, &c.target, true) {
                    Ok(li) => measure(&*li, None, aa, ab, &mut q[3]),
                    Err(_) => q[3].failures += 1,
                }
            }
            Err(_) => q[3].failures += 1,
        }
    }
    for (name, q) in SINGLE_METHODS.iter().zip(&q) {
        let frames = q.frames.max(1) as f64;
        let _ = writeln!(
            md,
            "| {label} | {name} | {} | {:.1} | {:.3} | {:.3} | {:.1} | {:.1} | {:.1} | {:.1} | {} |",
            q.morphs,
            100.0 * q.clean_frames as f64 / frames,
            q.min_ratio_sum / q.morphs.max(1) as f64,
            q.worst_ratio,
            100.0 * q.step_sum / q.morphs.max(1) as f64,
            100.0 * q.step_max,
            100.0 * q.blended as f64 / frames,
            100.0 * q.held as f64 / frames,
            q.failures
        );
    }
    eprintln!("quality: {label} done");
}

/// The shape pipelines of `eval quality`: the default pipeline with each interpolator, and
/// the flubber-style baseline.
fn shape_methods() -> Vec<(&'static str, Pipeline)> {
    let with = |i: std::sync::Arc<dyn PathInterpolator>| {
        let mut p = paper();
        p.interpolator = i;
        p
    };
    vec![
        ("default pipeline + intrinsic", paper()),
        (
            "default pipeline + simple",
            with(std::sync::Arc::new(shapemorph::simple::Simple::default())),
        ),
        (
            "default pipeline + linear",
            with(std::sync::Arc::new(shapemorph::linear::Linear::default())),
        ),
        ("flubber-style baseline", flubber()),
    ]
}

/// How the simple interpolator makes each of 65 frames of a few MPEG-7 pairs (`.` a simple
/// intrinsic frame, `b` mended, `H` held), and the largest vertex step between frames.
/// Runs the experiment and writes its report.
pub fn run(args: &Args) -> Res<()> {
    let mut md = String::new();
    let _ = writeln!(md, "# Morph quality\n");
    // Shapes of several contours: the bundled examples, and the icons when given.
    let examples = args
        .examples
        .clone()
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/shapes"));
    let mut sets: Vec<(String, Vec<(String, shapemorph::Shape)>)> =
        vec![("bundled examples".into(), validity::load_shapes(&examples))];
    let icons = args.datasets.as_ref().map(|d| d.join("icons"));
    match &icons {
        Some(d) if d.is_dir() => {
            sets.push(("icons".into(), validity::load_shapes(d)));
        }
        _ => {
            eprintln!("quality: no icons folder (--datasets PATH with icons/): icon rows left out")
        }
    }
    if args.quick {
        sets.iter_mut().for_each(|(_, s)| s.truncate(6));
    }
    let _ = writeln!(
        md,
        "## Shapes of several contours\n\nEvery pair of shapes of each set (each unordered pair once), \
         {} inner frames each (t = 0.05 .. 0.95), checked exactly. 'simple' is the share of frames in \
         which every contour that is simple at both ends is simple; 'nested kept' the share of \
         (frame, pair) checks of two contours nested at both ends in which they still are (a hole \
         inside its outline); 'apart kept' the same for contours apart at both ends; 'valid' the share \
         of frames in which all of that holds. 'step' is the largest move of a vertex between \
         consecutive frames (t by 0.05) as % of the box diagonal: mean over morphs, and the worst.\n",
        validity::INNER_FRAMES
    );
    let _ = writeln!(md, "| set | method | morphs | simple % | nested kept % | apart kept % | valid % | mean step % | worst step % | ends not simple | failed |");
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|");
    for (label, shapes) in &sets {
        for (name, p) in shape_methods() {
            let v = validity::check_pairs(&p, shapes);
            let _ = writeln!(
                md,
                "| {label} ({} shapes) | {name} | {} |",
                shapes.len(),
                v.cells()
            );
            eprintln!("quality: {label}, {name} done");
        }
    }
    // MPEG-7 single contours.
    match datasets(args) {
        Ok(d) => {
            let shapes = mpeg7(d, 2)?;
            let mut classes: Vec<(&NamedShape, &NamedShape)> = Vec::new();
            let mut k = 0;
            while k + 1 < shapes.len() {
                if shapes[k].class == shapes[k + 1].class {
                    classes.push((&shapes[k], &shapes[k + 1]));
                    k += 2;
                } else {
                    k += 1;
                }
            }
            if args.quick {
                classes.truncate(12);
            }
            let same: Vec<(&NamedShape, &NamedShape)> = classes.clone();
            let cross: Vec<(&NamedShape, &NamedShape)> = (0..classes.len())
                .map(|i| (classes[i].0, classes[(i + 1) % classes.len()].0))
                .collect();
            let _ = writeln!(
                md,
                "\n## MPEG-7 outlines\n\n{} same-class pairs (the first two shapes of each class) and {} cross-class \
                 pairs (the first shape of each class with the next class's). 19 in-between frames each \
                 (t = 0.05 .. 0.95). 'clean frames' is the share of frames that do not self-intersect (exact \
                 test); 'area ratio' is the least ratio, over a morph's frames, of the frame's area to the linear \
                 blend of the two end areas (1 = no shrinking), averaged over morphs, and its worst case; \
                 'step' as above; 'blended' and 'held' the share of frames the simple interpolator mended by a \
                 blend of checkpoints or by holding one.\n",
                same.len(),
                cross.len()
            );
            let _ = writeln!(md, "| pairs | method | morphs | clean frames % | mean least area ratio | worst area ratio | mean step % | worst step % | blended % | held % | failed |");
            let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|");
            quality_single("same class", &same, &mut md);
            quality_single("cross class", &cross, &mut md);
        }
        Err(e) => {
            let _ = writeln!(md, "\nMPEG-7 rows left out: {e}");
        }
    }
    let _ = writeln!(md, "\nRegenerate: `cargo run --release -p shapemorph-bench --bin eval -- quality --datasets PATH`");
    write(args, "quality.md", &md)
}

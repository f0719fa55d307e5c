//! `shapemorph morph`: the frames of the morph of two shapes, written as an animated SVG,
//! frame files, an HTML preview, JSON (streamed) or a Lottie animation.

use std::path::Path;

use shapemorph::kurbo::Point;
use shapemorph::ShapeMorph;
use shapemorph_svg::{
    default_tolerance, fit_curves, push_frame_json, render, write_frames_json_text, Color, Easing,
    Format, Frames, Progress, WriteOptions, MAX_OUTPUT_POINTS, RELATIVE_TOLERANCE,
};

use crate::args::{self, Common};
use crate::files::{is_stdio, refuse_overwrite, write_atomic_with, write_rendered};
use crate::input::{both_sides, display_name, failure, pipeline_for, shape};
use crate::style::{styled, SideStyle, Style};
use crate::Failure;

/// How a morph's frames are drawn.
pub(super) struct Drawing {
    pub(super) duration: f64,
    pub(super) tolerance: Option<f64>,
    pub(super) polyline: bool,
    pub(super) ease: Easing,
    pub(super) style: Style,
}

/// Frames computed together (in parallel) before the progress bar moves and, for JSON, before
/// they are written.
const FRAME_CHUNK: usize = 64;

/// The morph of the two inputs, with what drawing it needs of each: its fill and its style.
struct Morphed {
    morph: ShapeMorph,
    fills: [Option<Color>; 2],
    styles: [SideStyle; 2],
}

/// Writes the morph of `src` into `tgt` to `out`: `count` frames as `format`.
pub(super) fn run(
    src: &Path,
    tgt: &Path,
    out: &Path,
    count: usize,
    format: args::Format,
    drawing: Drawing,
    common: &Common,
) -> Result<(), Failure> {
    let format = Format::from(format);
    let mut inputs = vec![src, tgt];
    if let Some(s) = &common.spec {
        inputs.push(s);
    }
    if format != Format::Frames {
        refuse_overwrite(out, &inputs)?;
    } else if is_stdio(out) {
        return Err(Failure::BadInput(
            "--format frames writes a directory of files; it cannot go to standard output (`-o -`)"
                .into(),
        ));
    }
    let m = morph_inputs(src, tgt, &drawing, common)?;
    // Every frame is held in memory and written out: bound the total (a 1,048,576-vertex input
    // at 10,000 frames would be 10 GB in memory and more as text).
    let points = count.saturating_mul(m.morph.vertex_count());
    if points > MAX_OUTPUT_POINTS {
        return Err(Failure::BadInput(format!(
            "{count} frames of {} vertices are {points} points, more than the {MAX_OUTPUT_POINTS} written at most; lower --frames or simplify the shapes",
            m.morph.vertex_count()
        )));
    }
    let mut progress = Progress::new(count as u64, "shapemorph");
    progress.set_message("frames");
    let times = Frames::eased_times(count, drawing.ease);
    if format == Format::Json {
        let written = stream_json(out, &m.morph, &times, &mut progress);
        progress.finish();
        return written;
    }
    let frames = compute_frames(&m.morph, &times, &mut progress)?;
    let mut tolerance = None;
    let mut frames = frames;
    if !drawing.polyline {
        let tol = drawing.tolerance.unwrap_or_else(|| {
            let tol = default_tolerance(&frames);
            // Bare strokes: no looser than the inputs' own frame asks.
            crate::style::stroke_tolerance(&m.styles[0], &m.styles[1], RELATIVE_TOLERANCE)
                .map_or(tol, |s| tol.min(s))
        });
        // Fitted from the frames already computed, not computed again.
        progress.set_message("fitting curves");
        (frames, tolerance) = fit_curves(frames, tol);
    }
    let frames = styled(frames, &m.morph, &m.styles[0], &m.styles[1]);
    let opts = WriteOptions::for_morph(common.precision, drawing.duration, tolerance);
    progress.set_message("writing");
    let title = format!("shapemorph: {} to {}", display_name(src), display_name(tgt));
    let rendered = render(format, frames, m.fills, &title, &opts);
    let written = write_rendered(out, &rendered, &inputs);
    progress.finish();
    written
}

/// Reads both inputs (in parallel), analyses them and morphs one into the other; prints the
/// notes on the inputs' paints and on the morph.
fn morph_inputs(
    src: &Path,
    tgt: &Path,
    drawing: &Drawing,
    common: &Common,
) -> Result<Morphed, Failure> {
    let pipe = pipeline_for(common)?;
    let ((a_fill, a_style, a_analysis), (b_fill, b_style, b_analysis)) =
        both_sides(src, tgt, common, |path, input, whole| {
            let shape = shape(path, (&input, whole), common)?;
            let style = SideStyle::of(&input, drawing.style, common.largest);
            Ok((input.fill, style, pipe.analyze_shape(&shape)))
        })?;
    a_style.print_notes(src);
    b_style.print_notes(tgt);
    let (a, b) = (a_analysis.map_err(failure)?, b_analysis.map_err(failure)?);
    let morph = pipe.morph_shape_analyses(&a, &b).map_err(failure)?;
    drop((a, b));
    for note in morph.notes() {
        eprintln!("shapemorph: note: {note}");
    }
    Ok(Morphed {
        morph,
        fills: [a_fill, b_fill],
        styles: [a_style, b_style],
    })
}

/// The failure of a frame with a non-finite coordinate.
fn non_finite() -> Failure {
    Failure::Other(
        "internal error (a bug in shapemorph): the interpolator produced a non-finite coordinate"
            .into(),
    )
}

/// The frames of `morph` at `times`, computed in parallel a chunk at a time (in order: the
/// same frames whatever the thread count), the progress bar moved after each chunk.
fn compute_frames(
    morph: &ShapeMorph,
    times: &[f64],
    progress: &mut Progress,
) -> Result<Frames, Failure> {
    use rayon::prelude::*;
    let closed: Vec<bool> = (0..morph.contour_count())
        .map(|k| morph.is_closed(k))
        .collect();
    let mut frames = Frames::uniform(times.len(), closed, morph.fill_rule(), |_| Vec::new());
    for (chunk_t, chunk_f) in times
        .chunks(FRAME_CHUNK)
        .zip(frames.frames.chunks_mut(FRAME_CHUNK))
    {
        let computed: Vec<Vec<Vec<Point>>> = chunk_t.par_iter().map(|&t| morph.frame(t)).collect();
        for ((t, f), contours) in chunk_t.iter().zip(chunk_f.iter_mut()).zip(computed) {
            f.t = *t;
            f.contours = contours;
        }
        progress.inc(chunk_t.len() as u64);
    }
    if frames.is_finite() {
        Ok(frames)
    } else {
        Err(non_finite())
    }
}

/// Writes the JSON frames of `morph` at `times` to `out`, streamed: frames computed and
/// formatted a chunk at a time (in parallel, in order) by a producer thread while this one
/// writes the chunk before, so the output is never held whole and the writing overlaps the
/// computing.
fn stream_json(
    out: &Path,
    morph: &ShapeMorph,
    times: &[f64],
    progress: &mut Progress,
) -> Result<(), Failure> {
    let bad = std::cell::Cell::new(false);
    let written = write_atomic_with(out, |w| {
        std::thread::scope(|scope| {
            // Two chunks in flight at most: the memory stays bounded.
            let (tx, rx) = std::sync::mpsc::sync_channel::<Vec<Option<String>>>(2);
            scope.spawn(move || {
                use rayon::prelude::*;
                for chunk in times.chunks(FRAME_CHUNK) {
                    let texts: Vec<Option<String>> =
                        chunk.par_iter().map(|&t| frame_json(morph, t)).collect();
                    // The writer stopped (an error): nothing more to compute.
                    if tx.send(texts).is_err() {
                        break;
                    }
                }
            });
            let bad = &bad;
            let progress = &mut *progress;
            let frames = rx.into_iter().flat_map(|texts| {
                progress.inc(texts.len() as u64);
                texts.into_iter().map(move |text| {
                    text.ok_or_else(|| {
                        bad.set(true);
                        std::io::Error::other("non-finite frame")
                    })
                })
            });
            write_frames_json_text(frames, w)
        })
    });
    if bad.get() {
        Err(non_finite())
    } else {
        written
    }
}

/// The JSON of the frame of `morph` at `t`, `None` if it is not finite.
fn frame_json(morph: &ShapeMorph, t: f64) -> Option<String> {
    let f = morph.frame(t);
    f.iter().flatten().all(|p| p.is_finite()).then(|| {
        let points: usize = f.iter().map(Vec::len).sum();
        let mut s = String::with_capacity(64 + 48 * points);
        push_frame_json(&mut s, t, &f);
        s
    })
}

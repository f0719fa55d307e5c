//! The subcommands.

use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand, ValueEnum};
use serde::Serialize;
use shapemorph::{
    kurbo::{BezPath, Point},
    Alignment, Error, FeatureKind, FeaturePoint, PairOverride, Pipeline, Pose, Shape,
    ShapeMatching,
};
use shapemorph_svg::{
    animated_svg, correspondence_plot, feature_plot, frame_svgs, frames_json, html_preview, lottie,
    push_frame_json, write_frames_json_text, Easing, Frames, Input, PlotShape, Progress,
    WriteOptions,
};

use crate::files::{
    ext, is_stdio, read_bytes, read_input, read_input_quietly, refuse_overwrite, write_atomic,
    write_atomic_with, write_dir_atomic,
};
use crate::style::{styled, SideStyle, Style};
use crate::Failure;

/// The most points (frames times vertices) `morph` writes: about 320 MB in memory.
const MAX_OUTPUT_POINTS: usize = 20_000_000;

const EXAMPLES: &str = "\
Examples:
  shapemorph morph examples/shapes/cat.svg examples/shapes/dog.svg -o cat-dog.svg
  shapemorph morph hand-open.svg hand-spread.svg -o preview.html --format html --frames 60
  shapemorph morph a.svg b.svg -o frames/ --format frames     (frames/frame-000.svg, ...)
  shapemorph morph a.json b.json -o morph.json --format json --spec my-spec.toml
  shapemorph match cat.svg horse.svg --json --plot correspondence.svg
  shapemorph features letter-L.svg --plot features.svg
  shapemorph spec --default > my-spec.toml
  shapemorph stages

Inputs are SVG files (every filled element and subpath, transforms applied, fill rule kept)
or JSON point lists: [[x, y], ...] is one contour, [[[x, y], ...], ...] several (closed
polygons unless --open). --largest keeps only each input's largest outline. Contours are
paired automatically (shown by `match`); --pair 0=1,1=0,2=- fixes pairs by index.
Exit codes: 0 success, 2 bad input (unreadable file, not a shape, bad spec, output equal to
an input, bad arguments), 1 any other failure. A failed run leaves no output file behind.";

/// Perceptually based shape morphing: features, covariance descriptors, skip DP,
/// intrinsic interpolation.
#[derive(Debug, Parser)]
#[command(name = "shapemorph", version, after_help = EXAMPLES)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Morph SRC into TGT: an animated SVG (default), frame files, an HTML preview or JSON.
    #[command(after_help = "\
Formats:
  svg     one animated SVG (SMIL on the path's d, source to target and back, forever)
  frames  OUT is a directory (created if missing) that receives frame-000.svg, frame-001.svg,
          ... one SVG per frame, all with the same view box; existing files of those names
          are replaced
  html    one self-contained page with a slider and a play button (page.html?t=0.5 opens at
          the frame nearest t = 0.5)
  json    {\"frames\": [{\"t\": f64, \"contours\": [[[x, y], ...], ...]}, ...]}: every
          contour of every frame, the same count and vertex counts in every frame
  lottie  a Lottie (Bodymovin) animation for lottie-web, lottie-ios, lottie-android and
          Skottie: one shape layer, its paths keyframed with the frames, source to target
          once in --duration seconds at 60 frames a second, in the inputs' paints

A progress bar shows on standard error when it is a terminal and the run has gone on for a
second (SHAPEMORPH_PROGRESS_DELAY_MS sets the delay); pipes, files and CI logs get none.

svg, frames, html and lottie draw each frame as cubic Béziers of one command structure within
--tolerance of the exact frame (corners kept); --polyline draws the exact polygons; json
always gives the exact polygons.

Examples:
  shapemorph morph cat.svg dog.svg -o cat-dog.svg
  shapemorph morph cat.svg horse.svg -o frames --format frames --frames 12
  shapemorph morph cat.svg horse.svg -o preview.html --format html")]
    Morph {
        /// The source shape (SVG or JSON point list; `-` reads standard input).
        src: PathBuf,
        /// The target shape (SVG or JSON point list; `-` reads standard input).
        tgt: PathBuf,
        /// Output file (a directory for --format frames; `-` writes standard output, except for
        /// frames).
        #[arg(short, long)]
        out: PathBuf,
        /// Number of frames, both ends included (at most 20,000,000 points in all: frames
        /// times the morph's vertices).
        #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u32).range(2..=10000))]
        frames: u32,
        /// What to write.
        #[arg(long, value_enum, default_value_t = Format::Svg)]
        format: Format,
        /// Seconds from source to target in the animation and the preview's playback.
        #[arg(long, default_value_t = 2.0, value_parser = parse_duration)]
        duration: f64,
        /// Largest distance (input units) of the drawn curves from the exact frames' vertices
        /// (default 1e-3 of the frames' bounding-box diagonal). SVG, frames and HTML draw
        /// every frame as cubic Béziers of one command structure, corners kept.
        #[arg(long, value_parser = parse_tolerance, conflicts_with = "polyline")]
        tolerance: Option<f64>,
        /// Draw the frames as the exact polygons instead of curves (larger files).
        #[arg(long)]
        polyline: bool,
        /// Timing of each pass, as CSS: linear, ease, ease-in, ease-out, ease-in-out or
        /// cubic-bezier(x1, y1, x2, y2). Frames are evenly spaced in time with t eased (in
        /// every format: the animation, the preview's playback, the frames' and JSON's t).
        #[arg(long, default_value = "linear", value_parser = parse_ease)]
        ease: Easing,
        /// How svg, frames, html and lottie draw the frames: `input` in the paint of the
        /// element each contour came from (fill, stroke, widths, caps, joins, dashes,
        /// currentColor), interpolated from source to target; `preview` in a blue fill with a
        /// dark outline.
        #[arg(long, value_enum, default_value_t = Style::Input)]
        style: Style,
        #[command(flatten)]
        pose: PoseFlag,
        #[command(flatten)]
        common: Common,
    },
    /// The feature correspondence of SRC and TGT (paper Figure 5 with --plot).
    #[command(after_help = "\
With --json, prints
  {\"cost\": f64, \"pairs\": [{\"source\": {\"x\", \"y\", \"s\", \"kind\", \"feature\", \"contour\"},
   \"target\": {...}, \"cost\": f64}, ...], \"contours\": [{\"source\": i|null, \"target\": j|null,
   \"cost\": f64, \"pairs\": [...]}, ...], \"discarded_source\": [...], \"discarded_target\": [...], ...}
with x, y in each input's own user space, s the arc-length fraction from the start of the
feature's contour, and `pairs` every contour pair's feature pairs.

Examples:
  shapemorph match cat.svg horse.svg
  shapemorph match cat.svg horse.svg --json --plot match.svg")]
    Match {
        /// The source shape (SVG or JSON point list; `-` reads standard input).
        src: PathBuf,
        /// The target shape (SVG or JSON point list; `-` reads standard input).
        tgt: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
        /// Also draw both shapes side by side with corresponding features numbered alike.
        #[arg(long, value_name = "OUT.svg")]
        plot: Option<PathBuf>,
        #[command(flatten)]
        pose: PoseFlag,
        #[command(flatten)]
        common: Common,
    },
    /// The feature points of SHAPE (paper Figure 1 with --plot).
    #[command(after_help = "\
With --json, prints {\"features\": [{\"x\", \"y\", \"s\", \"kind\", \"feature\", \"contour\",
\"strength\"}, ...], \"contours\": [{\"closed\", \"hole\", \"parent\", \"samples\"}, ...], ...}.

Examples:
  shapemorph features cat.svg
  shapemorph features cat.svg --json --plot cat-features.svg")]
    Features {
        /// The shape (SVG or JSON point list; `-` reads standard input).
        shape: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
        /// Also draw the shape with its features.
        #[arg(long, value_name = "OUT.svg")]
        plot: Option<PathBuf>,
        #[command(flatten)]
        common: Common,
    },
    /// Print the default spec (TOML), a starting point for --spec.
    #[command(after_help = "\
Examples:
  shapemorph spec --default > my-spec.toml
  shapemorph spec --spec my-spec.toml     (the spec with every default filled in)")]
    Spec {
        /// Print the default spec (also what plain `shapemorph spec` prints).
        #[arg(long, conflicts_with = "spec")]
        default: bool,
        /// Print this spec file in full instead (TOML, or JSON by extension).
        #[arg(long, value_name = "FILE")]
        spec: Option<PathBuf>,
        /// Print JSON instead of TOML.
        #[arg(long)]
        json: bool,
    },
    /// List the stage types a spec can name, sorted by kind and tag.
    Stages {
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Debug, Args)]
struct Common {
    /// Pipeline spec (TOML, or JSON by extension); the default is the paper's pipeline.
    #[arg(long, value_name = "FILE")]
    spec: Option<PathBuf>,
    /// Read JSON point lists as open polylines (SVG outlines are closed when filled or
    /// ended with Z).
    #[arg(long)]
    open: bool,
    /// Decimals kept in SVG and HTML coordinates for a drawing up to a few hundred units
    /// across; a smaller one keeps as many more as it needs for the same significant digits
    /// (so a shape 1e-300 across writes) [default: 3, and for curve frames no more than keep
    /// the rounding within a tenth of --tolerance]. JSON and Lottie write every number
    /// exactly (the shortest form that reads back to the same double).
    #[arg(long, value_parser = clap::value_parser!(u8).range(0..=12))]
    precision: Option<u8>,
    /// Keep only each input's largest outline (the closed subpath of largest area), as one
    /// contour.
    #[arg(long)]
    largest: bool,
    /// Fix contour pairs by index, SOURCE=TARGET separated by commas, `-` for no partner
    /// (e.g. `0=1,1=0,2=-`); the others are paired automatically. Overrides the spec's
    /// `contours.pairs`.
    #[arg(long, value_name = "PAIRS", value_parser = parse_pairs)]
    pair: Option<PairOverride>,
    /// `--pose` of `morph` and `match`, where given (not a flag of every command).
    #[arg(skip)]
    pose: Option<Pose>,
}

/// `--pose`, on `morph` and `match`.
#[derive(Debug, Args)]
struct PoseFlag {
    /// keep: the two inputs are drawn in one frame (letters on one baseline, icons of one
    /// set), so the morph keeps them upright, in place and at their size unless their
    /// features clearly ask for a turn; free: match under any rotation, scale and position
    /// (the paper's invariance, for a turned copy). Overrides the spec's `pose` [default:
    /// the spec's, which defaults to keep].
    #[arg(long, value_enum, value_name = "POSE")]
    pose: Option<PoseChoice>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum PoseChoice {
    /// The two inputs are drawn in one frame.
    Keep,
    /// Any rotation, scale and position.
    Free,
}

impl From<PoseChoice> for Pose {
    fn from(p: PoseChoice) -> Pose {
        match p {
            PoseChoice::Keep => Pose::Keep,
            PoseChoice::Free => Pose::Free,
        }
    }
}

fn parse_pairs(s: &str) -> Result<PairOverride, String> {
    s.parse::<PairOverride>().map_err(|e| e.message)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Format {
    /// One animated SVG.
    Svg,
    /// A directory of SVG files, one per frame.
    Frames,
    /// A self-contained HTML preview.
    Html,
    /// JSON frames.
    Json,
    /// A Lottie (Bodymovin) animation.
    Lottie,
}

fn parse_ease(s: &str) -> Result<Easing, String> {
    s.parse()
        .map_err(|e: shapemorph_svg::EasingError| e.to_string())
}

fn parse_tolerance(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .parse()
        .map_err(|_| format!("`{s}` is not a number (a distance in input units)"))?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("must be a finite distance above 0, got {s}"))
    }
}

fn parse_duration(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .parse()
        .map_err(|_| format!("`{s}` is not a number of seconds"))?;
    if v.is_finite() && v > 0.0 && v <= 3600.0 {
        Ok(v)
    } else {
        Err(format!("must be in (0, 3600] seconds, got {s}"))
    }
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Morph {
            src,
            tgt,
            out,
            frames,
            format,
            duration,
            tolerance,
            polyline,
            ease,
            style,
            pose,
            mut common,
        } => {
            common.pose = pose.pose.map(Pose::from);
            morph(
                &src,
                &tgt,
                &out,
                frames as usize,
                format,
                Drawing {
                    duration,
                    tolerance,
                    polyline,
                    ease,
                    style,
                },
                &common,
            )
        }
        Command::Match {
            src,
            tgt,
            json,
            plot,
            pose,
            mut common,
        } => {
            common.pose = pose.pose.map(Pose::from);
            match_cmd(&src, &tgt, json, plot.as_deref(), &common)
        }
        Command::Features {
            shape,
            json,
            plot,
            common,
        } => features_cmd(&shape, json, plot.as_deref(), &common),
        Command::Spec {
            default,
            spec,
            json,
        } => spec_cmd(default, spec.as_deref(), json),
        Command::Stages { json } => stages_cmd(json),
    }
}

/// The pipeline of `--spec`, or the paper's default one.
fn pipeline(spec: Option<&Path>) -> Result<Pipeline, Failure> {
    let Some(path) = spec else {
        return Ok(shapemorph::default_pipeline());
    };
    let bytes = read_bytes(path)?;
    let text = std::str::from_utf8(&bytes).map_err(|_| {
        Failure::BadInput(format!(
            "{}: the spec is not UTF-8 text",
            crate::files::shown(path)
        ))
    })?;
    let json = match ext(path).as_deref() {
        Some("json") => true,
        Some(_) => false,
        // Standard input, or a file without an extension: JSON when it opens with `{`.
        None => text.trim_start().starts_with('{'),
    };
    let p = if json {
        Pipeline::from_json(text)
    } else {
        Pipeline::from_toml(text)
    };
    p.map_err(|e| Failure::BadInput(format!("{}: invalid spec: {e}", crate::files::shown(path))))
}

/// Sorts a pipeline error into bad input (exit 2) or another failure (exit 1).
fn failure(e: Error) -> Failure {
    match e {
        // Fixed pairs that do not fit the shapes come from `--pair` as often as from a spec.
        Error::Spec(s) if s.field == "contours.pairs" => Failure::BadInput(format!(
            "the fixed contour pairs (`--pair`, or `contours.pairs` of the spec) do not fit the shapes: {}",
            s.message
        )),
        Error::Contour(_) | Error::Shape(_) | Error::Spec(_) | Error::Incompatible(_) => {
            Failure::BadInput(e.to_string())
        }
        other => Failure::Other(other.to_string()),
    }
}

/// The input as a shape (every contour, or the largest one alone with `--largest`). Any size
/// is written: JSON exactly, SVG with the decimals the shape's size needs.
fn shape(
    path: &Path,
    (input, whole): (&Input, Option<Shape>),
    common: &Common,
) -> Result<Shape, Failure> {
    // `read_input` gives the whole shape only without `--largest`.
    if let Some(whole) = whole {
        return Ok(whole);
    }
    let bad = |e: shapemorph_svg::InputError| {
        Failure::BadInput(format!("{}: {e}", crate::files::shown(path)))
    };
    let s = if common.largest {
        Shape::from(input.contour().map_err(bad)?)
    } else {
        input.shape().map_err(bad)?
    };
    Ok(s)
}

/// The two inputs of a two-shape command, each read and then passed to `side` (with its
/// whole shape, see [`read_input`]), the two sides in parallel: reading and analysing a big
/// input takes most of a command's time, and the sides do not depend on each other. What
/// `side` returns does not depend on the thread it ran on, so neither does the output. The
/// notes are printed and the errors reported as reading one input after the other would: the
/// source's note, then its error if any, then the target's. Standard input can be read only
/// once, so with `-` on either side the two are read in order.
fn both_sides<T: Send>(
    src: &Path,
    tgt: &Path,
    common: &Common,
    side: impl Fn(&Path, Input, Option<Shape>) -> Result<T, Failure> + Sync,
) -> Result<(T, T), Failure> {
    let one = |path: &Path| -> Result<(Option<String>, Result<T, Failure>), Failure> {
        let (input, whole, note) = read_input_quietly(path, common.open, common.largest)?;
        Ok((note, side(path, input, whole)))
    };
    let report = |read: Result<(Option<String>, Result<T, Failure>), Failure>| {
        let (note, result) = read?;
        if let Some(note) = note {
            eprintln!("{note}");
        }
        result
    };
    if is_stdio(src) || is_stdio(tgt) {
        let a = report(one(src))?;
        let b = report(one(tgt))?;
        return Ok((a, b));
    }
    let (a, b) = rayon::join(|| one(src), || one(tgt));
    let a = report(a)?;
    let b = report(b)?;
    Ok((a, b))
}

/// The pipeline of `--spec` with `--pair` applied.
fn pipeline_for(common: &Common) -> Result<Pipeline, Failure> {
    let mut p = pipeline(common.spec.as_deref())?;
    if let Some(pairs) = &common.pair {
        p.contours.pairs = pairs.clone();
    }
    if let Some(pose) = common.pose {
        p.pose = pose;
    }
    Ok(p)
}

/// The drawn outline of an input: every subpath, or the largest with `--largest`.
fn outline(input: &Input, common: &Common) -> shapemorph::kurbo::BezPath {
    if common.largest {
        input.path().clone()
    } else {
        input.all_paths()
    }
}

fn display_name(path: &Path) -> String {
    if crate::files::is_stdio(path) {
        return "standard input".into();
    }
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// How a morph's frames are drawn.
struct Drawing {
    duration: f64,
    tolerance: Option<f64>,
    polyline: bool,
    ease: Easing,
    style: Style,
}

/// Frames computed together (in parallel) before the progress bar moves and, for JSON, before
/// they are written.
const FRAME_CHUNK: usize = 64;

/// The frames of `morph` at `times`, computed in parallel, in order: the same frames whatever
/// the thread count.
fn frames_in_parallel(morph: &shapemorph::ShapeMorph, times: &[f64]) -> Vec<Vec<Vec<Point>>> {
    use rayon::prelude::*;
    times.par_iter().map(|&t| morph.frame(t)).collect()
}

/// Decimals of SVG and HTML coordinates unless `--precision` says.
const DEFAULT_PRECISION: u8 = 3;

/// The tolerance of curve frames relative to the frames' bounding-box diagonal.
const RELATIVE_TOLERANCE: f64 = 1e-3;

fn morph(
    src: &Path,
    tgt: &Path,
    out: &Path,
    count: usize,
    format: Format,
    drawing: Drawing,
    common: &Common,
) -> Result<(), Failure> {
    let mut inputs = vec![src, tgt];
    if let Some(s) = &common.spec {
        inputs.push(s);
    }
    if format != Format::Frames {
        refuse_overwrite(out, &inputs)?;
    } else if crate::files::is_stdio(out) {
        return Err(Failure::BadInput(
            "--format frames writes a directory of files; it cannot go to standard output (`-o -`)"
                .into(),
        ));
    }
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
    // Every frame is held in memory and written out: bound the total (a 1,048,576-vertex input
    // at 10,000 frames would be 10 GB in memory and more as text).
    let points = count.saturating_mul(morph.vertex_count());
    if points > MAX_OUTPUT_POINTS {
        return Err(Failure::BadInput(format!(
            "{count} frames of {} vertices are {points} points, more than the {MAX_OUTPUT_POINTS} written at most; lower --frames or simplify the shapes",
            morph.vertex_count()
        )));
    }
    let closed: Vec<bool> = (0..morph.contour_count())
        .map(|k| morph.is_closed(k))
        .collect();
    let mut progress = Progress::new(count as u64, "shapemorph");
    progress.set_message("frames");
    let times = Frames::eased_times(count, drawing.ease);
    let non_finite = || {
        Failure::Other(
            "internal error (a bug in shapemorph): the interpolator produced a non-finite coordinate".into(),
        )
    };
    if format == Format::Json {
        // Streamed: frames computed and formatted a chunk at a time (in parallel, in order)
        // by a producer thread while this one writes the chunk before, so the output is
        // never held whole and the writing overlaps the computing.
        let bad = std::cell::Cell::new(false);
        let written = write_atomic_with(out, |w| {
            std::thread::scope(|scope| {
                // Two chunks in flight at most: the memory stays bounded.
                let (tx, rx) = std::sync::mpsc::sync_channel::<Vec<Option<String>>>(2);
                let times = &times;
                let morph = &morph;
                scope.spawn(move || {
                    use rayon::prelude::*;
                    for chunk in times.chunks(FRAME_CHUNK) {
                        let texts: Vec<Option<String>> = chunk
                            .par_iter()
                            .map(|&t| {
                                let f = morph.frame(t);
                                f.iter().flatten().all(|p| p.is_finite()).then(|| {
                                    let points: usize = f.iter().map(Vec::len).sum();
                                    let mut s = String::with_capacity(64 + 48 * points);
                                    push_frame_json(&mut s, t, &f);
                                    s
                                })
                            })
                            .collect();
                        // The writer stopped (an error): nothing more to compute.
                        if tx.send(texts).is_err() {
                            break;
                        }
                    }
                });
                let bad = &bad;
                let progress = &mut progress;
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
        progress.finish();
        return if bad.get() {
            Err(non_finite())
        } else {
            written
        };
    }
    let mut frames = Frames::uniform(count, closed, morph.fill_rule(), |_| Vec::new());
    for (chunk_t, chunk_f) in times
        .chunks(FRAME_CHUNK)
        .zip(frames.frames.chunks_mut(FRAME_CHUNK))
    {
        for ((t, f), contours) in chunk_t
            .iter()
            .zip(chunk_f.iter_mut())
            .zip(frames_in_parallel(&morph, chunk_t))
        {
            f.t = *t;
            f.contours = contours;
        }
        progress.inc(chunk_t.len() as u64);
    }
    if !frames.is_finite() {
        return Err(non_finite());
    }
    let mut tolerance = None;
    if format != Format::Json && !drawing.polyline {
        let tol = drawing.tolerance.unwrap_or_else(|| {
            let b = frames.bounds().unwrap_or_default();
            let tol = RELATIVE_TOLERANCE * b.width().hypot(b.height());
            // Bare strokes: no looser than the inputs' own frame asks.
            crate::style::stroke_tolerance(&a_style, &b_style, RELATIVE_TOLERANCE)
                .map_or(tol, |s| tol.min(s))
        });
        // Fitted from the frames already computed, not computed again.
        let polygons: Vec<&[Vec<Point>]> = frames
            .frames
            .iter()
            .map(|f| f.contours.as_slice())
            .collect();
        progress.set_message("fitting curves");
        let curves = shapemorph::curves::fit_compatible_contours(&polygons, &frames.closed, tol);
        let finite = curves.iter().all(BezPath::is_finite);
        if finite {
            frames = frames.with_curves(curves);
            tolerance = Some(tol);
        }
    }
    let frames = styled(frames, &morph, &a_style, &b_style);
    let opts = WriteOptions {
        precision: common.precision.unwrap_or(DEFAULT_PRECISION),
        duration: drawing.duration,
        // Curve frames are no closer than the tolerance: unless decimals were asked for,
        // they are written with as many as keep a tenth of it.
        curve_tolerance: if common.precision.is_none() {
            tolerance
        } else {
            None
        },
    };
    progress.set_message("writing");
    let written = match format {
        Format::Svg => write_atomic(out, animated_svg(&frames, &opts).as_bytes()),
        Format::Json => write_atomic(out, frames_json(&frames, &opts).as_bytes()),
        Format::Lottie => {
            let name = format!("shapemorph: {} to {}", display_name(src), display_name(tgt));
            let frames = frames.with_fills([a_fill, b_fill]);
            write_atomic(out, lottie(&frames, &name, &opts).as_bytes())
        }
        Format::Html => {
            let title = format!("shapemorph: {} to {}", display_name(src), display_name(tgt));
            write_atomic(out, html_preview(&frames, &title, &opts).as_bytes())
        }
        Format::Frames => {
            let svgs = frame_svgs(&frames, &opts);
            let width = (svgs.len() - 1).to_string().len().max(3);
            let files: Vec<(String, String)> = svgs
                .into_iter()
                .enumerate()
                .map(|(k, s)| (format!("frame-{k:0width$}.svg"), s))
                .collect();
            write_dir_atomic(out, &files, &inputs)
        }
    };
    progress.finish();
    written
}

/// A number for JSON output: exactly as computed (serde_json writes the shortest form that
/// reads back to the same f64), `-0` as `0`.
fn exact(x: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x
    }
}

#[derive(Serialize)]
struct JsonFeature {
    x: f64,
    y: f64,
    /// Arc-length fraction from the contour's start, in the input's direction.
    s: f64,
    kind: FeatureKind,
    /// Index in processing order, within its contour.
    feature: usize,
    /// Index of the feature's contour in the input.
    contour: usize,
}

impl JsonFeature {
    fn new(f: &FeaturePoint, contour: usize) -> Self {
        JsonFeature {
            x: exact(f.point.x),
            y: exact(f.point.y),
            s: exact(f.s),
            kind: f.kind,
            feature: f.feature,
            contour,
        }
    }
}

#[derive(Serialize)]
struct JsonPair {
    source: JsonFeature,
    target: JsonFeature,
    cost: f64,
}

#[derive(Serialize)]
struct JsonContourPair {
    /// Source contour index, `null` for a target contour that appears.
    source: Option<usize>,
    /// Target contour index, `null` for a source contour that vanishes.
    target: Option<usize>,
    /// The assigner's cost of the entry.
    cost: f64,
    /// The feature matching's total cost (`null` without a partner).
    match_cost: Option<f64>,
    /// The turn (degrees, counter-clockwise in y-up terms) and scale of the similarity the
    /// matching implies (`null` without a partner or without two pairs).
    turn: Option<f64>,
    scale: Option<f64>,
    pairs: Vec<JsonPair>,
}

#[derive(Serialize)]
struct MatchJson {
    cost: f64,
    pairs: Vec<JsonPair>,
    contours: Vec<JsonContourPair>,
    discarded_source: Vec<JsonFeature>,
    discarded_target: Vec<JsonFeature>,
    source_features: usize,
    target_features: usize,
    alignment: Option<Alignment>,
    /// `keep` or `free`.
    pose: Pose,
    /// The main contour pair's implied turn (degrees) and scale.
    turn: Option<f64>,
    scale: Option<f64>,
}

fn to_json<T: Serialize>(v: &T) -> Result<String, Failure> {
    serde_json::to_string_pretty(v)
        .map(|s| s + "\n")
        .map_err(|e| Failure::Other(format!("internal error: JSON output failed: {e}")))
}

/// Every feature of the contours' analyses, flattened in contour order, with the offset of
/// each contour's first feature in the flat list.
fn flat_features<'a>(
    contours: impl IntoIterator<Item = &'a shapemorph::Analysis>,
) -> (Vec<FeaturePoint>, Vec<usize>) {
    let mut flat = Vec::new();
    let mut offsets = Vec::new();
    for c in contours {
        offsets.push(flat.len());
        flat.extend(c.feature_points());
    }
    (flat, offsets)
}

/// A side of a morph.
#[derive(Clone, Copy)]
enum Side {
    Source,
    Target,
}

/// The features of every contour of one side of `morph`, flat, and where each contour's
/// start: each as [`ShapeMatching::analyses`] has it (a paired contour's as its pair was
/// matched).
fn matched_features(morph: &ShapeMatching, side: Side) -> (Vec<FeaturePoint>, Vec<usize>) {
    let shape = match side {
        Side::Source => morph.source(),
        Side::Target => morph.target(),
    };
    flat_features(shape.contours().iter().enumerate().map(|(i, c)| {
        let used = morph.pairs().iter().enumerate().find_map(|(k, p)| {
            let (a, b) = morph.analyses(k);
            match side {
                Side::Source => (p.source == Some(i)).then_some(a).flatten(),
                Side::Target => (p.target == Some(i)).then_some(b).flatten(),
            }
        });
        used.unwrap_or(c)
    }))
}

/// The one-to-one feature pairs of every contour pair (paper §4), as flat feature indices.
fn contour_pairs(morph: &ShapeMatching, so: &[usize], to: &[usize]) -> Vec<(usize, usize, f64)> {
    let mut out = Vec::new();
    for (k, p) in morph.pairs().iter().enumerate() {
        if let (Some(i), Some(j), Some(m)) = (p.source, p.target, morph.matching(k)) {
            for fp in &m.pairs {
                out.push((so[i] + fp.source, to[j] + fp.target, fp.cost));
            }
        }
    }
    out
}

fn match_cmd(
    src: &Path,
    tgt: &Path,
    json: bool,
    plot: Option<&Path>,
    common: &Common,
) -> Result<(), Failure> {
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
                crate::files::shown(src),
                word(ac),
                crate::files::shown(tgt),
                word(bc),
            )));
        }
    }
    let (a, b) = (a_analysis.map_err(failure)?, b_analysis.map_err(failure)?);
    // The feature matching only: no vertex correspondence, no interpolation.
    let morph = pipe.match_shape_analyses(&a, &b).map_err(failure)?;
    drop((a, b));
    let (a_points, so) = matched_features(&morph, Side::Source);
    let (b_points, to) = matched_features(&morph, Side::Target);
    let contour_of = |offsets: &[usize], flat: usize| offsets.partition_point(|&o| o <= flat) - 1;
    let pairs = contour_pairs(&morph, &so, &to);
    let mut used_a = vec![false; a_points.len()];
    let mut used_b = vec![false; b_points.len()];
    for &(u, v, _) in &pairs {
        used_a[u] = true;
        used_b[v] = true;
    }
    let prec = common.precision.unwrap_or(DEFAULT_PRECISION);
    let ja = |u: usize| JsonFeature::new(&a_points[u], contour_of(&so, u));
    let jb = |v: usize| JsonFeature::new(&b_points[v], contour_of(&to, v));
    let match_cost: f64 = (0..morph.contour_count())
        .filter_map(|k| morph.matching(k).map(|m| m.matching.cost))
        .sum();
    // The similarity each pair's matching implies, and the main pair's (the paired contour
    // of largest source area).
    let implied: Vec<Option<shapemorph::Similarity>> = (0..morph.contour_count())
        .map(|k| {
            morph.matching(k).and_then(|m| {
                shapemorph::pose::implied_similarity(&m.source, &m.target, &m.matching)
            })
        })
        .collect();
    let main = (0..morph.contour_count())
        .filter(|&k| implied[k].is_some())
        .max_by(|&x, &y| {
            let area = |k: usize| {
                morph.pairs()[k].source.map_or(0.0, |i| {
                    morph.source().shape().contour(i).signed_area().abs()
                })
            };
            area(x).total_cmp(&area(y)).then(y.cmp(&x))
        });
    let turn_of = |k: usize| implied[k].map(|s| s.rotation.to_degrees());
    let scale_of = |k: usize| implied[k].map(|s| s.scale);
    let output = if json {
        let contours = morph
            .pairs()
            .iter()
            .enumerate()
            .map(|(k, p)| JsonContourPair {
                source: p.source,
                target: p.target,
                cost: p.cost,
                match_cost: morph.matching(k).map(|m| m.matching.cost),
                turn: turn_of(k),
                scale: scale_of(k),
                pairs: pairs
                    .iter()
                    .filter(|&&(u, v, _)| {
                        Some(contour_of(&so, u)) == p.source && Some(contour_of(&to, v)) == p.target
                    })
                    .map(|&(u, v, cost)| JsonPair {
                        source: ja(u),
                        target: jb(v),
                        cost,
                    })
                    .collect(),
            })
            .collect();
        to_json(&MatchJson {
            cost: match_cost,
            pairs: pairs
                .iter()
                .map(|&(u, v, cost)| JsonPair {
                    source: ja(u),
                    target: jb(v),
                    cost,
                })
                .collect(),
            contours,
            discarded_source: (0..a_points.len())
                .filter(|&u| !used_a[u])
                .map(ja)
                .collect(),
            discarded_target: (0..b_points.len())
                .filter(|&v| !used_b[v])
                .map(jb)
                .collect(),
            source_features: a_points.len(),
            target_features: b_points.len(),
            alignment: morph.matching(0).map(|m| m.matching.alignment),
            pose: pipe.pose,
            turn: main.and_then(turn_of),
            scale: main.and_then(scale_of),
        })?
    } else {
        let f = |x: f64| shapemorph_svg::fmt_num(x, prec);
        let side = |x: Option<usize>| x.map_or("-".to_owned(), |i| i.to_string());
        let mut s = format!(
            "cost {}\n{} pairs of {} source and {} target features",
            match_cost,
            pairs.len(),
            a_points.len(),
            b_points.len()
        );
        if morph.contour_count() > 1 {
            s.push_str(&format!(
                " in {} source and {} target contours",
                morph.source().len(),
                morph.target().len()
            ));
        }
        s.push_str(":\n");
        let mut n = 0;
        for (k, p) in morph.pairs().iter().enumerate() {
            if morph.contour_count() > 1 {
                s.push_str(&format!(
                    "contour {} -> {}  cost {}\n",
                    side(p.source),
                    side(p.target),
                    f(p.cost)
                ));
            }
            if morph.matching(k).is_none() {
                continue;
            }
            for &(u, v, cost) in pairs.iter().filter(|&&(u, v, _)| {
                Some(contour_of(&so, u)) == p.source && Some(contour_of(&to, v)) == p.target
            }) {
                let (a, b) = (&a_points[u], &b_points[v]);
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
        // Discarded features by contour and number, as `shapemorph features` numbers them
        // (from 0, as the pairs are numbered).
        let list = |used: &[bool], offsets: &[usize]| -> String {
            let d: Vec<String> = (0..used.len())
                .filter(|&u| !used[u])
                .map(|u| {
                    let c = contour_of(offsets, u);
                    format!("{c}:{}", u - offsets[c])
                })
                .collect();
            if d.is_empty() {
                "0".to_owned()
            } else {
                format!("{} ({})", d.len(), d.join(", "))
            }
        };
        s.push_str(&format!(
            "discarded: {} source, {} target features (contour:feature, as `shapemorph features` numbers them)\n",
            list(&used_a, &so),
            list(&used_b, &to)
        ));
        if let Some(k) = main {
            if let (Some(t), Some(sc)) = (turn_of(k), scale_of(k)) {
                s.push_str(&format!(
                    "pose {}: the main outline turns {} degrees and scales by {}\n",
                    pipe.pose,
                    f(t),
                    f(sc)
                ));
            }
        }
        s
    };
    if let (Some(p), Some(a_path), Some(b_path)) = (plot, a_outline, b_outline) {
        let svg = correspondence_plot(
            &PlotShape {
                path: &a_path,
                features: &a_points,
                label: &display_name(src),
            },
            &PlotShape {
                path: &b_path,
                features: &b_points,
                label: &display_name(tgt),
            },
            &pairs.iter().map(|&(u, v, _)| (u, v)).collect::<Vec<_>>(),
            &WriteOptions {
                precision: prec,
                ..WriteOptions::default()
            },
        );
        write_atomic(p, svg.as_bytes())?;
    }
    print!("{output}");
    Ok(())
}

#[derive(Serialize)]
struct FeatureJson {
    features: Vec<FeatureEntry>,
    contours: Vec<ContourEntry>,
    closed: bool,
    samples: usize,
}

#[derive(Serialize)]
struct ContourEntry {
    closed: bool,
    hole: bool,
    parent: Option<usize>,
    samples: usize,
}

#[derive(Serialize)]
struct FeatureEntry {
    #[serde(flatten)]
    point: JsonFeature,
    strength: f64,
}

fn features_cmd(
    shape_path: &Path,
    json: bool,
    plot: Option<&Path>,
    common: &Common,
) -> Result<(), Failure> {
    let mut inputs = vec![shape_path];
    if let Some(s) = &common.spec {
        inputs.push(s);
    }
    if let Some(p) = plot {
        refuse_overwrite(p, &inputs)?;
    }
    let pipe = pipeline_for(common)?;
    let (input, whole) = read_input(shape_path, common.open, common.largest)?;
    let s = shape(shape_path, (&input, whole), common)?;
    let a = pipe.analyze_shape(&s).map_err(failure)?;
    let prec = common.precision.unwrap_or(DEFAULT_PRECISION);
    let samples: usize = a.contours().iter().map(|c| c.sampled.len()).sum();
    let output = if json {
        to_json(&FeatureJson {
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
            samples,
        })?
    } else {
        let f = |x: f64| shapemorph_svg::fmt_num(x, prec);
        let count: usize = a.contours().iter().map(|c| c.features.len()).sum();
        let mut out = format!("{count} features ({samples} samples)");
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
    };
    if let Some(p) = plot {
        let (points, _) = flat_features(a.contours());
        let path = outline(&input, common);
        let svg = feature_plot(
            &PlotShape {
                path: &path,
                features: &points,
                label: &display_name(shape_path),
            },
            &WriteOptions {
                precision: prec,
                ..WriteOptions::default()
            },
        );
        write_atomic(p, svg.as_bytes())?;
    }
    print!("{output}");
    Ok(())
}

fn spec_cmd(_default: bool, spec: Option<&Path>, json: bool) -> Result<(), Failure> {
    let p = match spec {
        Some(path) => pipeline(Some(path))?,
        None => Pipeline::try_default().map_err(|e| {
            Failure::Other(format!(
                "internal error: the default spec does not build: {e}"
            ))
        })?,
    };
    let text = if json {
        p.to_json().map(|s| s + "\n")
    } else {
        p.to_toml()
    };
    print!("{}", text.map_err(|e| Failure::Other(e.to_string()))?);
    Ok(())
}

fn stages_cmd(json: bool) -> Result<(), Failure> {
    // Name both bundled pipelines so that every bundled stage crate is linked in.
    let _ = std::hint::black_box(shapemorph::flubber_pipeline as fn() -> Pipeline);
    let _ = std::hint::black_box(shapemorph::default_pipeline as fn() -> Pipeline);
    let stages = shapemorph::stages();
    if json {
        print!("{}", to_json(&stages)?);
        return Ok(());
    }
    let width = stages.iter().map(|s| s.tag.len()).max().unwrap_or(0);
    for s in &stages {
        println!("{:<12} {:<width$}  {}", s.kind.section(), s.tag, s.summary);
    }
    Ok(())
}

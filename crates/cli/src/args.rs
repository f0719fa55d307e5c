//! The command line: the clap types of every command and their checks.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use shapemorph::{spec::PairOverride, Pose};
use shapemorph_svg::Easing;

use crate::style::Style;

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
    pub(crate) command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum Command {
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
  shapemorph match cat.svg horse.svg --json --plot match.svg",
        mut_arg("plot", |a| a.help("Also draw both shapes side by side with corresponding features numbered alike")))]
    Match {
        /// The source shape (SVG or JSON point list; `-` reads standard input).
        src: PathBuf,
        /// The target shape (SVG or JSON point list; `-` reads standard input).
        tgt: PathBuf,
        #[command(flatten)]
        report: Report,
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
  shapemorph features cat.svg --json --plot cat-features.svg",
        mut_arg("plot", |a| a.help("Also draw the shape with its features")))]
    Features {
        /// The shape (SVG or JSON point list; `-` reads standard input).
        shape: PathBuf,
        #[command(flatten)]
        report: Report,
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

/// How `match` and `features` report: text or JSON on standard output, and a plot.
#[derive(Debug, Args)]
pub(crate) struct Report {
    /// Print JSON instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// The plot to draw (help text set by each command).
    #[arg(long, value_name = "OUT.svg")]
    pub(crate) plot: Option<PathBuf>,
}

/// The options of every command that reads shapes.
#[derive(Debug, Args)]
pub(crate) struct Common {
    /// Pipeline spec (TOML, or JSON by extension); the default is the paper's pipeline.
    #[arg(long, value_name = "FILE")]
    pub(crate) spec: Option<PathBuf>,
    /// Read JSON point lists as open polylines (SVG outlines are closed when filled or
    /// ended with Z).
    #[arg(long)]
    pub(crate) open: bool,
    /// Decimals kept in SVG and HTML coordinates for a drawing up to a few hundred units
    /// across; a smaller one keeps as many more as it needs for the same significant digits
    /// (so a shape 1e-300 across writes) [default: 3, and for curve frames no more than keep
    /// the rounding within a tenth of --tolerance]. JSON and Lottie write every number
    /// exactly (the shortest form that reads back to the same double).
    #[arg(long, value_parser = clap::value_parser!(u8).range(0..=12))]
    pub(crate) precision: Option<u8>,
    /// Keep only each input's largest outline (the closed subpath of largest area), as one
    /// contour.
    #[arg(long)]
    pub(crate) largest: bool,
    /// Fix contour pairs by index, SOURCE=TARGET separated by commas, `-` for no partner
    /// (e.g. `0=1,1=0,2=-`); the others are paired automatically. Overrides the spec's
    /// `contours.pairs`.
    #[arg(long, value_name = "PAIRS", value_parser = parse_pairs)]
    pub(crate) pair: Option<PairOverride>,
    /// `--pose` of `morph` and `match`, where given (not a flag of every command).
    #[arg(skip)]
    pub(crate) pose: Option<Pose>,
}

/// `--pose`, on `morph` and `match`.
#[derive(Debug, Args)]
pub(crate) struct PoseFlag {
    /// keep: the two inputs are drawn in one frame (letters on one baseline, icons of one
    /// set), so the morph keeps them upright, in place and at their size unless their
    /// features clearly ask for a turn; free: match under any rotation, scale and position
    /// (the paper's invariance, for a turned copy). Overrides the spec's `pose` [default:
    /// the spec's, which defaults to keep].
    #[arg(long, value_enum, value_name = "POSE")]
    pub(crate) pose: Option<PoseChoice>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum PoseChoice {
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
pub(crate) enum Format {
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

impl From<Format> for shapemorph_svg::Format {
    fn from(f: Format) -> Self {
        match f {
            Format::Svg => shapemorph_svg::Format::Svg,
            Format::Frames => shapemorph_svg::Format::Frames,
            Format::Html => shapemorph_svg::Format::Html,
            Format::Json => shapemorph_svg::Format::Json,
            Format::Lottie => shapemorph_svg::Format::Lottie,
        }
    }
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

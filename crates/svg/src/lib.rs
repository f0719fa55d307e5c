//! SVG and JSON in and out for shapemorph.
//!
//! Reading: SVG files through usvg (transforms, CSS, `use` and basic shapes resolved, arcs
//! turned into curves), every filled element and subpath a contour of one shape
//! ([`Input::shape`]; [`Input::contour`] takes the largest outline alone), and JSON point
//! lists `[[x, y], ...]` of one contour or `[[[x, y], ...], ...]` of several. Writing: an animated SVG (SMIL), one SVG per frame, a self-contained HTML
//! preview, JSON frames, a Lottie animation, and the paper's feature and correspondence plots;
//! [`render`] draws a morph's frames as any of them and [`Rendered::write`] writes the files
//! atomically, never over an input ([`write_atomic`], [`write_dir_atomic`]). Every drawing is a
//! pure function: the same input gives the same bytes, coordinates rounded to a chosen
//! number of decimals.
//!
//! The `shapemorph` crate re-exports this one as `shapemorph::svg` (its default feature
//! `svg`), whose docs show a whole morph from SVG to an animated SVG.

mod ease;
mod elements;
mod error;
mod files;
mod fixed;
mod lottie;
mod number;
mod output;
mod paint;
mod plot;
#[cfg(feature = "progress")]
mod progress;
mod read;

pub use ease::{Easing, EasingError};
pub use error::InputError;
pub use files::{
    default_tolerance, fit_curves, refuse_overwrite, render, write_atomic, write_atomic_with,
    write_dir_atomic, Format, Rendered, WriteError, DEFAULT_PRECISION, MAX_OUTPUT_POINTS,
    RELATIVE_TOLERANCE,
};
pub use lottie::{lottie, LOTTIE_FRAME_RATE};
pub use number::{
    bezpath_d, compact_d, fmt_exact, fmt_num, polygon_d, push_exact, push_num, xml_escape,
};
pub use output::{
    animated_svg, frame_svgs, frames_json, html_preview, push_frame_json, write_frames_json,
    write_frames_json_text, Color, Frame, Frames, Viewport, WriteOptions,
};
pub use paint::{ContourPaint, Fill, LineCap, LineJoin, Paint, PaintColor, Stroke};
pub use plot::{correspondence_plot, feature_plot, PlotShape};
#[cfg(feature = "progress")]
pub use progress::{Progress, PROGRESS_DELAY};
pub use read::{
    read_point_list, read_shape, read_svg, sniff, Input, InputKind, Subpath, MAX_ARC_RADIUS,
};

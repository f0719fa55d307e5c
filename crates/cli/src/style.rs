//! How `morph` draws its frames: in the inputs' own paints and frame (`--style input`, the
//! default) or in the preview look (`--style preview`).

use std::path::Path;

use clap::ValueEnum;
use shapemorph::ShapeMorph;
use shapemorph_svg::{ContourPaint, Frames, Input, Paint, Viewport};

/// The look of the drawn frames.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum Style {
    /// Each contour in the paint of the element it came from (fill, stroke, widths, caps,
    /// joins, dashes, `currentColor`), interpolated from the source's to the target's.
    #[default]
    Input,
    /// A blue fill with a dark outline (open contours a dark line), whatever the inputs'.
    Preview,
}

/// What one input gives the drawing: the element of each contour of its shape, each
/// element's paint, its own frame, and the notes on paints that could not be kept.
#[derive(Clone, Debug, Default)]
pub struct SideStyle {
    elements: Vec<usize>,
    paints: Vec<Paint>,
    viewport: Option<Viewport>,
    notes: Vec<String>,
}

impl SideStyle {
    /// The style of `input` as morphed (every contour, or the largest alone).
    pub fn of(input: &Input, style: Style, largest: bool) -> SideStyle {
        let keep_paints = style == Style::Input && !input.paints.is_empty();
        SideStyle {
            elements: if keep_paints {
                input.contour_elements(largest)
            } else {
                Vec::new()
            },
            paints: if keep_paints {
                input.paints.clone()
            } else {
                Vec::new()
            },
            viewport: input.viewport,
            notes: if keep_paints {
                input.paint_notes.clone()
            } else {
                Vec::new()
            },
        }
    }

    /// Prints the notes on paints drawn in the preview colour, naming the file.
    pub fn print_notes(&self, path: &Path) {
        for note in &self.notes {
            eprintln!("shapemorph: note: {}: {note}", crate::files::shown(path));
        }
    }

    /// Contour `i`'s element and paint (`None` without paints).
    fn paint(&self, i: usize) -> Option<(usize, Paint)> {
        let e = *self.elements.get(i)?;
        Some((e, self.paints.get(e)?.clone()))
    }
}

/// The loosest default curve tolerance for frames with bare strokes (a contour drawn by an
/// element with a stroke and no fill): `relative` times the diagonal of the inputs' frame.
/// The default tolerance follows the frames' bounding box, which can be far larger than the
/// drawing (contours that appear grow from points placed outside it), and a thin stroke
/// shows the curves straying on both its edges. `None` for frames without bare strokes or
/// without the inputs' frame: filled drawings keep the tolerance (and path data) they had.
pub fn stroke_tolerance(a: &SideStyle, b: &SideStyle, relative: f64) -> Option<f64> {
    let bare = |s: &SideStyle| {
        s.elements.iter().any(|&e| {
            s.paints
                .get(e)
                .is_some_and(|p| p.fill.is_none() && p.stroke.is_some())
        })
    };
    if !(bare(a) || bare(b)) {
        return None;
    }
    let (va, vb) = (a.viewport.as_ref()?, b.viewport.as_ref()?);
    let r = va.union(vb).view_box;
    Some(relative * r.width().hypot(r.height()))
}

/// `frames` drawn as the two inputs say: in their frame when both have one (the same view
/// box, or the union of the two), and, when either gives paints, in them (a side without
/// paints, a point list, in the preview look).
pub fn styled(frames: Frames, morph: &ShapeMorph, a: &SideStyle, b: &SideStyle) -> Frames {
    let mut frames = frames;
    if let (Some(va), Some(vb)) = (&a.viewport, &b.viewport) {
        frames = frames.with_viewport(va.union(vb));
    }
    if a.paints.is_empty() && b.paints.is_empty() {
        return frames;
    }
    let paints: Vec<ContourPaint> = morph
        .pairs()
        .iter()
        .enumerate()
        .map(|(k, pair)| {
            let closed = morph.is_closed(k);
            let side = |s: &SideStyle, i: Option<usize>| {
                let i = i?;
                Some(
                    s.paint(i)
                        .unwrap_or_else(|| (0, frames.preview_paint(closed))),
                )
            };
            ContourPaint {
                source: side(a, pair.source),
                target: side(b, pair.target),
            }
        })
        .collect();
    frames.with_paints(paints)
}

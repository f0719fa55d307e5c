//! Plots of the analysis: features on a shape (paper Figure 1) and the correspondence of two
//! shapes (paper Figure 5).

use shapemorph::kurbo::{Affine, BezPath, Point, Rect, Shape as _, Vec2};
use shapemorph::{FeatureKind, FeaturePoint};

use crate::number::{bezpath_d, fmt_num, push_num, xml_escape};
use crate::output::{bounds, WriteOptions};

/// A shape to plot: its outline and its feature points, in the shape's own coordinates.
#[derive(Clone, Copy, Debug)]
pub struct PlotShape<'a> {
    /// The outline.
    pub path: &'a BezPath,
    /// The feature points, in processing order.
    pub features: &'a [FeaturePoint],
    /// A caption (e.g. the file name).
    pub label: &'a str,
}

/// Side of the square panel each shape is drawn in, in plot units.
const PANEL: f64 = 320.0;
/// Space kept free around a shape inside its panel (labels go there).
const INSET: f64 = 28.0;
/// Height of the caption strip above the panels.
const CAPTION: f64 = 24.0;
/// Height of the legend strip below the panels.
const LEGEND: f64 = 26.0;

/// Maps a shape into a panel whose left edge is at `left`: uniform scale, centred, y-down as
/// in the input.
fn panel_map(shape: &PlotShape<'_>, left: f64) -> Affine {
    let r = bounds(shape.features.iter().map(|f| f.point)).map_or(shape.path.bounding_box(), |b| {
        b.union(shape.path.bounding_box())
    });
    let r = if r.is_finite() {
        r
    } else {
        Rect::new(0.0, 0.0, 1.0, 1.0)
    };
    let size = r.width().max(r.height());
    let scale = if size > 0.0 {
        (PANEL - 2.0 * INSET) / size
    } else {
        1.0
    };
    let c = r.center();
    Affine::translate(Vec2::new(left + PANEL / 2.0, CAPTION + PANEL / 2.0))
        * Affine::scale(scale)
        * Affine::translate(-c.to_vec2())
}

fn outline(out: &mut String, shape: &PlotShape<'_>, m: Affine, p: u8) {
    let path = m * shape.path.clone();
    out.push_str("<path fill=\"#e8eef8\" stroke=\"#1d3557\" stroke-width=\"1.25\" stroke-linejoin=\"round\" d=\"");
    out.push_str(&bezpath_d(&path, p));
    out.push_str("\"/>\n");
}

fn caption(out: &mut String, text: &str, left: f64) {
    out.push_str(&format!(
        "<text x=\"{}\" y=\"16\" text-anchor=\"middle\" font-size=\"13\">{}</text>\n",
        fmt_num(left + PANEL / 2.0, 3),
        xml_escape(text)
    ));
}

fn push_xy(out: &mut String, name_x: &str, name_y: &str, q: Point, p: u8) {
    out.push(' ');
    out.push_str(name_x);
    out.push_str("=\"");
    push_num(out, q.x, p);
    out.push_str("\" ");
    out.push_str(name_y);
    out.push_str("=\"");
    push_num(out, q.y, p);
    out.push('"');
}

/// A feature dot styled by kind: corners filled red, virtual features hollow blue, endpoints
/// green squares.
fn kind_dot(out: &mut String, q: Point, kind: FeatureKind, p: u8) {
    match kind {
        FeatureKind::Corner => {
            out.push_str("<circle class=\"corner\"");
            push_xy(out, "cx", "cy", q, p);
            out.push_str(" r=\"4\" fill=\"#d62828\"/>\n");
        }
        FeatureKind::Virtual => {
            out.push_str("<circle class=\"virtual\"");
            push_xy(out, "cx", "cy", q, p);
            out.push_str(" r=\"3.5\" fill=\"#ffffff\" stroke=\"#1d70b8\" stroke-width=\"1.5\"/>\n");
        }
        FeatureKind::Endpoint => {
            out.push_str("<rect class=\"endpoint\"");
            push_xy(out, "x", "y", q - Vec2::new(4.0, 4.0), p);
            out.push_str(" width=\"8\" height=\"8\" fill=\"#2a9d8f\"/>\n");
        }
    }
}

/// Where a label for a point goes: a little outside the shape, away from the panel centre.
fn label_pos(q: Point, centre: Point) -> Point {
    let d = q - centre;
    let len = d.hypot();
    let dir = if len > 1e-9 {
        d / len
    } else {
        Vec2::new(0.0, -1.0)
    };
    q + dir * 11.0 + Vec2::new(0.0, 3.5)
}

fn svg_open(w: f64, h: f64, title: &str) -> String {
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w} {h}\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\">\n<title>{}</title>\n<rect width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>\n",
        xml_escape(title),
        w = fmt_num(w, 3),
        h = fmt_num(h, 3),
    )
}

/// The feature plot (paper Figure 1): the shape with its feature points as dots, corners,
/// virtual features and endpoints styled apart, with a legend and the counts.
#[must_use]
pub fn feature_plot(shape: &PlotShape<'_>, opts: &WriteOptions) -> String {
    let p = opts.precision;
    let m = panel_map(shape, 0.0);
    let mut out = svg_open(
        PANEL,
        CAPTION + PANEL + LEGEND,
        &format!("features of {}", shape.label),
    );
    caption(&mut out, shape.label, 0.0);
    outline(&mut out, shape, m, p);
    for f in shape.features {
        kind_dot(&mut out, m * f.point, f.kind, p);
    }
    let count = |k: FeatureKind| shape.features.iter().filter(|f| f.kind == k).count();
    legend(
        &mut out,
        CAPTION + PANEL + 8.0,
        &[
            (
                Some(FeatureKind::Corner),
                format!("corner ({})", count(FeatureKind::Corner)),
            ),
            (
                Some(FeatureKind::Virtual),
                format!("virtual ({})", count(FeatureKind::Virtual)),
            ),
            (
                Some(FeatureKind::Endpoint),
                format!("endpoint ({})", count(FeatureKind::Endpoint)),
            ),
        ],
        p,
    );
    out.push_str("</svg>\n");
    out
}

/// One legend row at height `y`: a dot (by kind, or a plain grey dot for `None`) and a text.
fn legend(out: &mut String, y: f64, items: &[(Option<FeatureKind>, String)], p: u8) {
    let mut x = 14.0;
    for (kind, text) in items {
        let q = Point::new(x, y);
        match kind {
            Some(k) => kind_dot(out, q, *k, p),
            None => plain_dot(out, q, p),
        }
        out.push_str(&format!(
            "<text x=\"{}\" y=\"{}\" font-size=\"11\">{}</text>\n",
            fmt_num(x + 9.0, 3),
            fmt_num(y + 4.0, 3),
            xml_escape(text)
        ));
        x += 30.0 + 6.5 * text.len() as f64;
    }
}

fn plain_dot(out: &mut String, q: Point, p: u8) {
    out.push_str("<circle class=\"discarded\"");
    push_xy(out, "cx", "cy", q, p);
    out.push_str(" r=\"2.5\" fill=\"#9a9a9a\"/>\n");
}

/// The correspondence plot (paper Figure 5): both shapes side by side, every feature a dot;
/// the features of pair `k` are numbered `k` (from 0, as `shapemorph match` lists them) on both shapes, discarded features are plain
/// grey dots. `pairs` holds indices into each shape's `features`.
#[must_use]
pub fn correspondence_plot(
    source: &PlotShape<'_>,
    target: &PlotShape<'_>,
    pairs: &[(usize, usize)],
    opts: &WriteOptions,
) -> String {
    let p = opts.precision;
    let gap = 20.0;
    let w = 2.0 * PANEL + gap;
    let h = CAPTION + PANEL + LEGEND;
    let mut out = svg_open(
        w,
        h,
        &format!("correspondence of {} and {}", source.label, target.label),
    );
    let sides = [(source, 0.0), (target, PANEL + gap)];
    let mut numbers: [Vec<Option<usize>>; 2] = [
        vec![None; source.features.len()],
        vec![None; target.features.len()],
    ];
    for (k, &(i, j)) in pairs.iter().enumerate() {
        if let Some(slot) = numbers[0].get_mut(i) {
            slot.get_or_insert(k);
        }
        if let Some(slot) = numbers[1].get_mut(j) {
            slot.get_or_insert(k);
        }
    }
    for (side, (shape, left)) in sides.into_iter().enumerate() {
        let m = panel_map(shape, left);
        let centre = Point::new(left + PANEL / 2.0, CAPTION + PANEL / 2.0);
        caption(&mut out, shape.label, left);
        outline(&mut out, shape, m, p);
        // Plain dots first, so that numbered ones stay on top.
        for (f, num) in shape.features.iter().zip(&numbers[side]) {
            if num.is_none() {
                plain_dot(&mut out, m * f.point, p);
            }
        }
        for (f, num) in shape.features.iter().zip(&numbers[side]) {
            if let Some(n) = num {
                let q = m * f.point;
                out.push_str("<circle class=\"matched\"");
                push_xy(&mut out, "cx", "cy", q, p);
                out.push_str(" r=\"3.5\" fill=\"#d62828\"/>\n");
                out.push_str("<text class=\"number\"");
                push_xy(&mut out, "x", "y", label_pos(q, centre), p);
                out.push_str(&format!(
                    " text-anchor=\"middle\" font-size=\"10\">{n}</text>\n"
                ));
            }
        }
    }
    let discarded = numbers.iter().flatten().filter(|n| n.is_none()).count();
    out.push_str(&format!(
        "<circle cx=\"14\" cy=\"{y}\" r=\"3.5\" fill=\"#d62828\"/>\n<text x=\"23\" y=\"{ty}\" font-size=\"11\">matched: {} pairs, numbered alike on both shapes</text>\n",
        pairs.len(),
        y = fmt_num(CAPTION + PANEL + 8.0, 3),
        ty = fmt_num(CAPTION + PANEL + 12.0, 3),
    ));
    plain_dot(
        &mut out,
        Point::new(PANEL + gap + 14.0, CAPTION + PANEL + 8.0),
        p,
    );
    out.push_str(&format!(
        "<text x=\"{}\" y=\"{}\" font-size=\"11\">discarded: {discarded}</text>\n",
        fmt_num(PANEL + gap + 23.0, 3),
        fmt_num(CAPTION + PANEL + 12.0, 3),
    ));
    out.push_str("</svg>\n");
    out
}

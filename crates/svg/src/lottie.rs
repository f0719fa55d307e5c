//! Lottie (Bodymovin) output: one shape layer whose paths are keyframed with the frames, as
//! lottie-web, lottie-ios, lottie-android and Skia's Skottie play them.

use shapemorph::kurbo::{BezPath, PathEl, Point, Vec2};

use crate::number::push_exact;
use crate::output::{Color, Frames, View, WriteOptions};
use crate::paint::{LineCap, LineJoin, Paint, PaintColor, PaintGroup};

/// Frames per second of the Lottie timeline.
pub const LOTTIE_FRAME_RATE: u32 = 60;

/// The longer side of the composition, in Lottie pixels, for drawings too small or too large
/// to be shown at one pixel a unit.
const COMPOSITION_SIZE: f64 = 512.0;

/// The fill drawn when the input gives no solid colour (the SVG writers' fill).
const DEFAULT_FILL: Color = Color {
    red: 0x4f,
    green: 0x7c,
    blue: 0xc9,
    alpha: 217,
};

/// The stroke drawn with the default fill, and for open contours (the SVG writers' stroke).
const STROKE: Color = Color {
    red: 0x1d,
    green: 0x35,
    blue: 0x57,
    alpha: 255,
};

/// One contour of one frame as Lottie's path value: vertices, and each vertex's in and out
/// tangents relative to it (a cubic from `v[k]` to `v[k + 1]` has control points
/// `v[k] + o[k]` and `v[k + 1] + i[k + 1]`; the closing one of a closed path runs from the last
/// vertex to the first).
#[derive(Clone, Debug, PartialEq)]
struct LottiePath {
    v: Vec<Point>,
    i: Vec<Vec2>,
    o: Vec<Vec2>,
    closed: bool,
}

impl LottiePath {
    fn polygon(points: &[Point], closed: bool) -> LottiePath {
        LottiePath {
            v: points.to_vec(),
            i: vec![Vec2::ZERO; points.len()],
            o: vec![Vec2::ZERO; points.len()],
            closed,
        }
    }

    /// The subpaths of `path`, each as a Lottie path: lines get zero tangents, quadratics are
    /// raised to cubics. A closed subpath keeps its explicit last segment back to the start
    /// (so the vertex count does not depend on where the frame's points fall); see
    /// [`drop_closing_duplicates`].
    fn subpaths(path: &BezPath) -> Vec<LottiePath> {
        let mut out: Vec<LottiePath> = Vec::new();
        let mut cur: Option<LottiePath> = None;
        let push = |p: &mut LottiePath, from: Point, c1: Point, c2: Point, to: Point| {
            if let Some(o) = p.o.last_mut() {
                *o = c1 - from;
            }
            p.v.push(to);
            p.i.push(c2 - to);
            p.o.push(Vec2::ZERO);
        };
        for el in path.elements() {
            match *el {
                PathEl::MoveTo(p) => {
                    out.extend(cur.take());
                    cur = Some(LottiePath::polygon(&[p], false));
                }
                PathEl::LineTo(q) => {
                    if let Some(c) = cur.as_mut() {
                        let from = *c.v.last().unwrap_or(&q);
                        push(c, from, from, q, q);
                    }
                }
                PathEl::QuadTo(a, q) => {
                    if let Some(c) = cur.as_mut() {
                        let from = *c.v.last().unwrap_or(&q);
                        let c1 = from + (a - from) * (2.0 / 3.0);
                        let c2 = q + (a - q) * (2.0 / 3.0);
                        push(c, from, c1, c2, q);
                    }
                }
                PathEl::CurveTo(a, b, q) => {
                    if let Some(c) = cur.as_mut() {
                        let from = *c.v.last().unwrap_or(&q);
                        push(c, from, a, b, q);
                    }
                }
                PathEl::ClosePath => {
                    if let Some(mut c) = cur.take() {
                        c.closed = true;
                        out.push(c);
                    }
                }
            }
        }
        out.extend(cur);
        out
    }
}

/// Where a closed subpath's last vertex is its first in every frame (a fitted frame ends its
/// last curve at the start), drops it and moves its in tangent to the first vertex: the same
/// decision for every frame, so every keyframe keeps one vertex count.
fn drop_closing_duplicates(frames: &mut [Vec<LottiePath>]) {
    let Some(first) = frames.first() else {
        return;
    };
    for k in 0..first.len() {
        let duplicate = frames.iter().all(|f| {
            f.get(k)
                .is_some_and(|p| p.closed && p.v.len() > 1 && p.v.last() == p.v.first())
        });
        if !duplicate {
            continue;
        }
        for f in frames.iter_mut() {
            let p = &mut f[k];
            p.v.pop();
            let i = p.i.pop().unwrap_or(Vec2::ZERO);
            p.o.pop();
            p.i[0] = i;
        }
    }
}

/// Whether every frame has the same subpaths with the same vertex counts.
fn one_structure(frames: &[Vec<LottiePath>]) -> bool {
    frames.windows(2).all(|w| {
        w[0].len() == w[1].len()
            && w[0]
                .iter()
                .zip(&w[1])
                .all(|(a, b)| a.v.len() == b.v.len() && a.closed == b.closed)
    })
}

/// The contours of every frame as Lottie paths: the curves when the frames have them and
/// they keep one structure, otherwise the polygons.
fn lottie_paths(frames: &Frames) -> Vec<Vec<LottiePath>> {
    if let Some(curves) = &frames.curves {
        let mut paths: Vec<Vec<LottiePath>> = curves.iter().map(LottiePath::subpaths).collect();
        drop_closing_duplicates(&mut paths);
        if one_structure(&paths) && paths.first().is_some_and(|p| !p.is_empty()) {
            return paths;
        }
    }
    frames
        .frames
        .iter()
        .map(|f| {
            f.contours
                .iter()
                .enumerate()
                .map(|(k, c)| LottiePath::polygon(c, frames.closed.get(k).copied().unwrap_or(true)))
                .collect()
        })
        .collect()
}

fn push_pair(out: &mut String, x: f64, y: f64) {
    out.push('[');
    push_exact(out, x);
    out.push(',');
    push_exact(out, y);
    out.push(']');
}

fn push_list(out: &mut String, items: impl Iterator<Item = (f64, f64)>) {
    out.push('[');
    for (k, (x, y)) in items.enumerate() {
        if k > 0 {
            out.push(',');
        }
        push_pair(out, x, y);
    }
    out.push(']');
}

fn push_path(out: &mut String, p: &LottiePath) {
    out.push_str("{\"i\":");
    push_list(out, p.i.iter().map(|v| (v.x, v.y)));
    out.push_str(",\"o\":");
    push_list(out, p.o.iter().map(|v| (v.x, v.y)));
    out.push_str(",\"v\":");
    push_list(out, p.v.iter().map(|v| (v.x, v.y)));
    out.push_str(",\"c\":");
    out.push_str(if p.closed { "true" } else { "false" });
    out.push('}');
}

/// `[a,b,...]` of exact numbers.
fn push_array(out: &mut String, values: &[f64]) {
    out.push('[');
    for (k, v) in values.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        push_exact(out, *v);
    }
    out.push(']');
}

/// A static property `{"a":0,"k":value}` of numbers (one number bare, several a list).
fn push_static(out: &mut String, values: &[f64]) {
    out.push_str("{\"a\":0,\"k\":");
    if let [v] = values {
        push_exact(out, *v);
    } else {
        push_array(out, values);
    }
    out.push('}');
}

/// A property of numbers, constant where `from` and `to` agree, else moving linearly from
/// `from` at time 0 to `to` at `end`.
fn push_moving(out: &mut String, from: &[f64], to: &[f64], end: f64) {
    if from == to {
        push_static(out, from);
        return;
    }
    out.push_str("{\"a\":1,\"k\":[{\"t\":0,\"s\":");
    push_array(out, from);
    out.push_str(",\"i\":{\"x\":[1],\"y\":[1]},\"o\":{\"x\":[0],\"y\":[0]}},{\"t\":");
    push_exact(out, end);
    out.push_str(",\"s\":");
    push_array(out, to);
    out.push_str("}]}");
}

fn rgba(c: Color) -> [f64; 4] {
    let f = |v: u8| f64::from(v) / 255.0;
    [f(c.red), f(c.green), f(c.blue), 1.0]
}

fn opacity(c: Color) -> [f64; 1] {
    [f64::from(c.alpha) * 100.0 / 255.0]
}

/// A Lottie (Bodymovin 5) animation of the frames: one shape layer with one path a contour,
/// each path keyframed with every frame (the fitted Béziers' vertices and tangents when the
/// frames carry curves of one structure, the polygons otherwise), at evenly spaced times
/// over `opts.duration` seconds at [`LOTTIE_FRAME_RATE`] frames a second, linear between
/// keyframes (an easing is already in the frames' `t`). It plays from the source to the
/// target once; players loop or bounce it as asked.
///
/// With [`Frames::paints`], each path of the SVG writers is a group of its own with a Lottie
/// stroke and fill (colours, opacities and widths keyframed at every frame, exactly
/// interpolated; caps, joins and dashes as in the first frame; `currentColor` as black).
/// Without, closed frames are filled with the source's colour, moving to the target's (from
/// [`Frames::fills`]; a blue with a dark outline, as the SVG writers draw, where an input
/// has none), with the frames' fill rule; open ones are stroked. The composition shows the
/// frames' viewport ([`Frames::viewport`]) or else their bounding box with a margin, at one
/// pixel a unit for drawings from 64 to 4096 units across and scaled to 512 pixels
/// otherwise. Numbers are exact.
///
/// ```
/// use shapemorph_svg::{lottie, Frames, WriteOptions};
/// use shapemorph::kurbo::Point;
/// let frames = Frames::uniform_single(3, true, |t| {
///     vec![Point::new(0.0, 0.0), Point::new(100.0 + 50.0 * t, 0.0), Point::new(0.0, 100.0)]
/// });
/// let json: serde_json::Value = serde_json::from_str(&lottie(&frames, "triangle", &WriteOptions::default())).unwrap();
/// assert_eq!(json["fr"], 60);
/// assert_eq!(json["op"], 120); // 2 seconds
/// let keys = &json["layers"][0]["shapes"][0]["it"][0]["ks"]["k"];
/// assert_eq!(keys.as_array().unwrap().len(), 3);
/// assert_eq!(keys[1]["t"], 60.0);
/// assert_eq!(keys[1]["s"][0]["v"][1][0], 125.0);
/// ```
#[must_use]
pub fn lottie(frames: &Frames, name: &str, opts: &WriteOptions) -> String {
    let mut view = View::around(frames.bounds());
    if let Some(v) = &frames.viewport {
        let r = v.view_box;
        (view.x, view.y, view.w, view.h) = (r.x0, r.y0, r.width(), r.height());
    }
    let size = view.w.max(view.h);
    let scale = if size.is_nan() || size <= 0.0 || (64.0..=4096.0).contains(&size) {
        1.0
    } else {
        COMPOSITION_SIZE / size
    };
    let fr = f64::from(LOTTIE_FRAME_RATE);
    let end = (opts.duration * fr).round().max(1.0);
    let paths = lottie_paths(frames);
    let n = paths.len();
    let time = |k: usize| {
        if n < 2 || k + 1 == n {
            if n < 2 {
                0.0
            } else {
                end
            }
        } else {
            end * k as f64 / (n - 1) as f64
        }
    };

    let mut out = String::with_capacity(64 + n * 64);
    out.push_str("{\"v\":\"5.7.0\",\"fr\":");
    out.push_str(&LOTTIE_FRAME_RATE.to_string());
    out.push_str(",\"ip\":0,\"op\":");
    push_exact(&mut out, end);
    out.push_str(",\"w\":");
    push_exact(&mut out, (view.w * scale).round().max(1.0));
    out.push_str(",\"h\":");
    push_exact(&mut out, (view.h * scale).round().max(1.0));
    out.push_str(",\"nm\":");
    out.push_str(&serde_json::Value::from(name).to_string());
    out.push_str(",\"ddd\":0,\"assets\":[],\"layers\":[{\"ddd\":0,\"ind\":1,\"ty\":4,\"nm\":\"morph\",\"sr\":1,\"ks\":{\"o\":");
    push_static(&mut out, &[100.0]);
    out.push_str(",\"r\":");
    push_static(&mut out, &[0.0]);
    out.push_str(",\"p\":");
    push_static(&mut out, &[0.0, 0.0, 0.0]);
    out.push_str(",\"a\":");
    push_static(&mut out, &[view.x, view.y, 0.0]);
    out.push_str(",\"s\":");
    push_static(&mut out, &[100.0 * scale, 100.0 * scale, 100.0]);
    out.push_str("},\"ao\":0,\"shapes\":[{\"ty\":\"gr\",\"nm\":\"frames\",\"it\":[");
    let contours = paths.first().map_or(0, Vec::len);
    let times: Vec<f64> = (0..n).map(time).collect();
    if let Some(groups) = frames.groups() {
        for (g, group) in groups.iter().enumerate() {
            out.push_str("{\"ty\":\"gr\",\"nm\":\"path ");
            out.push_str(&g.to_string());
            out.push_str("\",\"it\":[");
            for &c in &group.contours {
                push_contour(&mut out, &paths, c, &times);
            }
            push_paint(&mut out, frames, group, &times);
            push_transform(&mut out);
            out.push_str("]},");
        }
        push_transform(&mut out);
        out.push_str("]}],\"ip\":0,\"op\":");
        push_exact(&mut out, end);
        out.push_str(",\"st\":0,\"bm\":0}]}\n");
        return out;
    }
    for c in 0..contours {
        push_contour(&mut out, &paths, c, &times);
    }
    let fills = [
        frames.fills[0].or(frames.fills[1]),
        frames.fills[1].or(frames.fills[0]),
    ];
    let stroke_width = view.stroke;
    let push_stroke = |out: &mut String| {
        out.push_str("{\"ty\":\"st\",\"nm\":\"outline\",\"c\":");
        push_static(out, &rgba(STROKE));
        out.push_str(",\"o\":");
        push_static(out, &[100.0]);
        out.push_str(",\"w\":");
        push_static(out, &[stroke_width]);
        out.push_str(",\"lc\":2,\"lj\":2,\"ml\":4},");
    };
    if frames.all_closed() {
        let [a, b] = fills;
        let (a, b) = match (a, b) {
            (Some(a), Some(b)) => (a, b),
            _ => {
                push_stroke(&mut out);
                (DEFAULT_FILL, DEFAULT_FILL)
            }
        };
        out.push_str("{\"ty\":\"fl\",\"nm\":\"fill\",\"c\":");
        push_moving(&mut out, &rgba(a), &rgba(b), end);
        out.push_str(",\"o\":");
        push_moving(&mut out, &opacity(a), &opacity(b), end);
        out.push_str(",\"r\":");
        out.push_str(if frames.fill_rule == shapemorph::FillRule::EvenOdd {
            "2"
        } else {
            "1"
        });
        out.push_str("},");
    } else {
        push_stroke(&mut out);
    }
    push_transform(&mut out);
    out.push_str("]}],\"ip\":0,\"op\":");
    push_exact(&mut out, end);
    out.push_str(",\"st\":0,\"bm\":0}]}\n");
    out
}

/// A group's identity transform, `{"ty":"tr",...}`.
fn push_transform(out: &mut String) {
    out.push_str("{\"ty\":\"tr\",\"p\":");
    push_static(out, &[0.0, 0.0]);
    out.push_str(",\"a\":");
    push_static(out, &[0.0, 0.0]);
    out.push_str(",\"s\":");
    push_static(out, &[100.0, 100.0]);
    out.push_str(",\"r\":");
    push_static(out, &[0.0]);
    out.push_str(",\"o\":");
    push_static(out, &[100.0]);
    out.push_str(",\"sk\":");
    push_static(out, &[0.0]);
    out.push_str(",\"sa\":");
    push_static(out, &[0.0]);
    out.push('}');
}

/// Contour `c` keyframed over every frame, `{"ty":"sh",...},`.
fn push_contour(out: &mut String, paths: &[Vec<LottiePath>], c: usize, times: &[f64]) {
    let n = paths.len();
    out.push_str("{\"ty\":\"sh\",\"nm\":\"contour ");
    out.push_str(&c.to_string());
    out.push_str("\",\"ks\":{\"a\":1,\"k\":[");
    for (k, f) in paths.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        out.push_str("{\"t\":");
        push_exact(out, times[k]);
        out.push_str(",\"s\":[");
        if let Some(p) = f.get(c) {
            push_path(out, p);
        }
        out.push(']');
        if k + 1 < n {
            out.push_str(",\"i\":{\"x\":1,\"y\":1},\"o\":{\"x\":0,\"y\":0}");
        }
        out.push('}');
    }
    out.push_str("]}},");
}

/// A property of numbers with the value `values[k]` at `times[k]`: static where every frame
/// has the same, else keyframed at every frame, linear between them.
fn push_keyed(out: &mut String, values: &[Vec<f64>], times: &[f64]) {
    let Some(first) = values.first() else {
        push_static(out, &[0.0]);
        return;
    };
    if values.iter().all(|v| v == first) {
        push_static(out, first);
        return;
    }
    out.push_str("{\"a\":1,\"k\":[");
    for (k, (v, t)) in values.iter().zip(times).enumerate() {
        if k > 0 {
            out.push(',');
        }
        out.push_str("{\"t\":");
        push_exact(out, *t);
        out.push_str(",\"s\":");
        push_array(out, v);
        if k + 1 < values.len() {
            out.push_str(",\"i\":{\"x\":[1],\"y\":[1]},\"o\":{\"x\":[0],\"y\":[0]}");
        }
        out.push('}');
    }
    out.push_str("]}");
}

/// The stroke (`{"ty":"st",...},`, drawn above the fill) and the fill (`{"ty":"fl",...},`) of
/// `group` over the frames: colours, opacities and widths keyframed at every frame; caps,
/// joins, the miter limit and dashes as in the first frame. `currentColor` is black here.
fn push_paint(out: &mut String, frames: &Frames, group: &PaintGroup, times: &[f64]) {
    let paints: Vec<Paint> = frames.frames.iter().map(|f| group.at(f.t)).collect();
    // Colours interpolated exactly (the SVG writers' are rounded to 8 bits a channel).
    let colors = |c: fn(&Paint) -> Option<PaintColor>| -> Vec<Vec<f64>> {
        let (a, b) = (c(&group.from), c(&group.to));
        let (a, b) = (a.or(b), b.or(a));
        frames
            .frames
            .iter()
            .map(|f| match (a, b) {
                (Some(a), Some(b)) => a.rgba_lerp(b, f.t).to_vec(),
                _ => vec![0.0, 0.0, 0.0, 1.0],
            })
            .collect()
    };
    let Some(first) = paints.first() else {
        return;
    };
    let numbers = |f: fn(&Paint) -> Option<f64>| -> Vec<Vec<f64>> {
        paints.iter().map(|p| vec![f(p).unwrap_or(0.0)]).collect()
    };
    // `{"ty":..,"nm":..,"c":colour,"o":opacity`.
    let head = |out: &mut String, item: &str, c: Vec<Vec<f64>>, o: Vec<Vec<f64>>| {
        out.push_str(item);
        push_keyed(out, &c, times);
        out.push_str(",\"o\":");
        push_keyed(out, &o, times);
    };
    if let Some(s0) = &first.stroke {
        head(
            out,
            "{\"ty\":\"st\",\"nm\":\"stroke\",\"c\":",
            colors(|p| p.stroke.as_ref().map(|s| s.color)),
            numbers(|p| p.stroke.as_ref().map(|s| s.opacity * 100.0)),
        );
        out.push_str(",\"w\":");
        push_keyed(out, &numbers(|p| p.stroke.as_ref().map(|s| s.width)), times);
        out.push_str(",\"lc\":");
        out.push_str(match s0.cap {
            LineCap::Butt => "1",
            LineCap::Round => "2",
            LineCap::Square => "3",
        });
        out.push_str(",\"lj\":");
        out.push_str(match s0.join {
            LineJoin::Miter | LineJoin::MiterClip => "1",
            LineJoin::Round => "2",
            LineJoin::Bevel => "3",
        });
        out.push_str(",\"ml\":");
        push_exact(out, s0.miter_limit);
        if !s0.dasharray.is_empty() {
            // Lottie takes dash and gap pairs: an odd list is repeated, as SVG does.
            let mut dashes = s0.dasharray.clone();
            if dashes.len() % 2 == 1 {
                dashes.extend_from_within(..);
            }
            out.push_str(",\"d\":[");
            for (k, v) in dashes.iter().enumerate() {
                out.push_str(if k % 2 == 0 {
                    "{\"n\":\"d\",\"nm\":\"dash\",\"v\":"
                } else {
                    "{\"n\":\"g\",\"nm\":\"gap\",\"v\":"
                });
                push_static(out, &[*v]);
                out.push_str("},");
            }
            out.push_str("{\"n\":\"o\",\"nm\":\"offset\",\"v\":");
            push_static(out, &[s0.dashoffset]);
            out.push_str("}]");
        }
        out.push_str("},");
    }
    if first.fill.is_some() {
        head(
            out,
            "{\"ty\":\"fl\",\"nm\":\"fill\",\"c\":",
            colors(|p| p.fill.as_ref().map(|f| f.color)),
            numbers(|p| p.fill.as_ref().map(|f| f.opacity * 100.0)),
        );
        out.push_str(",\"r\":");
        out.push_str(if frames.fill_rule == shapemorph::FillRule::EvenOdd {
            "2"
        } else {
            "1"
        });
        out.push_str("},");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tangents_are_relative_and_the_closing_duplicate_goes() {
        let mut p = BezPath::new();
        p.move_to((0.0, 0.0));
        p.line_to((10.0, 0.0));
        p.curve_to((12.0, 2.0), (12.0, 8.0), (10.0, 10.0));
        p.curve_to((5.0, 12.0), (1.0, 5.0), (0.0, 0.0));
        p.close_path();
        let mut frames = vec![LottiePath::subpaths(&p), LottiePath::subpaths(&p)];
        drop_closing_duplicates(&mut frames);
        let s = &frames[0][0];
        assert_eq!(
            s.v,
            vec![
                Point::new(0.0, 0.0),
                Point::new(10.0, 0.0),
                Point::new(10.0, 10.0)
            ]
        );
        // The line has zero tangents; the first curve leaves (10, 0) towards (12, 2) and
        // arrives at (10, 10) from (12, 8); the closing curve arrives at (0, 0) from (1, 5).
        assert_eq!(
            s.o,
            vec![Vec2::ZERO, Vec2::new(2.0, 2.0), Vec2::new(-5.0, 2.0)]
        );
        assert_eq!(
            s.i,
            vec![Vec2::new(1.0, 5.0), Vec2::ZERO, Vec2::new(2.0, -2.0)]
        );
        assert!(s.closed);
    }

    #[test]
    fn a_closing_vertex_that_moves_off_the_start_is_kept_in_every_frame() {
        let square = |x: f64| {
            let mut p = BezPath::new();
            p.move_to((0.0, 0.0));
            p.line_to((1.0, 0.0));
            p.line_to((1.0, 1.0));
            p.line_to((x, 0.0));
            p.close_path();
            p
        };
        let mut frames = vec![
            LottiePath::subpaths(&square(0.0)),
            LottiePath::subpaths(&square(0.5)),
        ];
        drop_closing_duplicates(&mut frames);
        assert_eq!(frames[0][0].v.len(), 4);
        assert_eq!(frames[1][0].v.len(), 4);
        assert!(one_structure(&frames));
    }
}

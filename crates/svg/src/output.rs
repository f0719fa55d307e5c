//! Morph outputs: animated SVG, one SVG per frame, the HTML preview and JSON frames. Pure
//! functions of their inputs: the same frames give the same bytes.

use shapemorph::kurbo::{BezPath, PathEl, Point, Rect};
use shapemorph::FillRule;

use crate::number::{
    bezpath_d_scaled, compact_d, decimals_for, fmt_num, polygon_d_scaled, push_exact, push_num,
    push_scaled, xml_escape,
};
use crate::paint::{
    paint_groups, ContourPaint, Fill, Paint, PaintColor, PaintGroup, Stroke, ATTRIBUTES,
};

/// Formatting options shared by every writer.
#[derive(Clone, Debug, PartialEq)]
pub struct WriteOptions {
    /// Decimals kept in SVG and HTML coordinates for a drawing up to a few hundred units
    /// across (default 3); a smaller drawing keeps more, as many as keep the same
    /// significant digits. JSON is exact and ignores it.
    pub precision: u8,
    /// Seconds for one pass from the source to the target in the animated SVG and the preview's
    /// play button (default 2; the animation then plays back, so a loop takes twice as long).
    pub duration: f64,
    /// The tolerance the frames' curves were fitted within (input units), when the decimals
    /// may follow it: curve frames are then written with fewer decimals than `precision`
    /// gives where fewer keep the rounding within a tenth of the tolerance (the curves are no
    /// closer than that to the exact frames anyway). `None` (default): `precision` alone.
    pub curve_tolerance: Option<f64>,
}

impl WriteOptions {
    /// The decimals of frame coordinates in a drawing of `view`: the view's for `precision`,
    /// or fewer for curve frames where [`WriteOptions::curve_tolerance`] allows.
    pub(crate) fn frame_decimals(&self, view: &View, frames: &Frames) -> i32 {
        let p = view.decimals(self.precision);
        match self.curve_tolerance {
            Some(tol) if frames.curves.is_some() && tol.is_finite() && tol > 0.0 => {
                // Rounding to d decimals moves a coordinate by at most 0.5e-d <= tol / 10.
                let d = (5.0 / tol).log10().ceil();
                if d.is_finite() {
                    p.min(d.clamp(-400.0, 400.0) as i32)
                } else {
                    p
                }
            }
            _ => p,
        }
    }
}

impl Default for WriteOptions {
    fn default() -> Self {
        WriteOptions {
            precision: 3,
            duration: 2.0,
            curve_tolerance: None,
        }
    }
}

/// A solid colour, 8 bits a channel; `alpha` is the opacity (255 opaque).
///
/// ```
/// use shapemorph_svg::Color;
/// let c = Color { red: 255, green: 128, blue: 0, alpha: 255 };
/// assert_eq!(c.to_string(), "#ff8000");
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Color {
    /// Red, 0 to 255.
    pub red: u8,
    /// Green, 0 to 255.
    pub green: u8,
    /// Blue, 0 to 255.
    pub blue: u8,
    /// Opacity, 0 (transparent) to 255 (opaque).
    pub alpha: u8,
}

impl std::fmt::Display for Color {
    /// `#rrggbb` (the opacity is not written).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "#{:02x}{:02x}{:02x}", self.red, self.green, self.blue)
    }
}

/// The frame a drawing is shown in: its view box in user units, and its width and height
/// where they are given (as an input's root element gives them; `None`: not written).
///
/// ```
/// use shapemorph::kurbo::Rect;
/// let v = shapemorph_svg::Viewport { view_box: Rect::new(0.0, 0.0, 24.0, 24.0), width: Some(24.0), height: Some(24.0) };
/// assert_eq!(v.union(&v), v);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viewport {
    /// The view box (`viewBox="x0 y0 width height"`).
    pub view_box: Rect,
    /// The width, in CSS pixels.
    pub width: Option<f64>,
    /// The height, in CSS pixels.
    pub height: Option<f64>,
}

impl Viewport {
    /// The frame of a morph between drawings in `self` and `other`: the same view box when
    /// they share it (with `self`'s width and height, or `other`'s where `self` has none),
    /// else the union of the two view boxes, shown with its larger side 400 pixels.
    ///
    /// ```
    /// use shapemorph::kurbo::Rect;
    /// use shapemorph_svg::Viewport;
    /// let a = Viewport { view_box: Rect::new(0.0, 0.0, 576.0, 512.0), width: None, height: None };
    /// let b = Viewport { view_box: Rect::new(0.0, 0.0, 512.0, 512.0), width: None, height: None };
    /// let u = a.union(&b);
    /// assert_eq!(u.view_box, Rect::new(0.0, 0.0, 576.0, 512.0));
    /// assert_eq!((u.width, u.height), (Some(400.0), Some(356.0)));
    /// ```
    #[must_use]
    pub fn union(&self, other: &Viewport) -> Viewport {
        if self.view_box == other.view_box {
            return Viewport {
                view_box: self.view_box,
                width: self.width.or(other.width),
                height: self.height.or(other.height),
            };
        }
        let r = self.view_box.union(other.view_box);
        let k = DISPLAY / r.width().max(r.height());
        Viewport {
            view_box: r,
            width: Some((r.width() * k).round().max(1.0)),
            height: Some((r.height() * k).round().max(1.0)),
        }
    }

    /// `viewBox="..." width="..." height="..."`, the view box exact.
    fn attrs(&self) -> String {
        let r = self.view_box;
        let mut s = String::from("viewBox=\"");
        for (i, v) in [r.x0, r.y0, r.width(), r.height()].into_iter().enumerate() {
            if i > 0 {
                s.push(' ');
            }
            push_exact(&mut s, v);
        }
        s.push('"');
        for (name, v) in [("width", self.width), ("height", self.height)] {
            if let Some(v) = v.filter(|v| v.is_finite() && *v > 0.0) {
                s.push(' ');
                s.push_str(name);
                s.push_str("=\"");
                s.push_str(&fmt_num(v, 3));
                s.push('"');
            }
        }
        s
    }
}

/// One in-between shape.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Time in `[0, 1]`: 0 is the source, 1 the target.
    pub t: f64,
    /// The polygons (or polylines) of the frame, one per contour, in the source's user space.
    pub contours: Vec<Vec<Point>>,
}

/// The frames of a morph: every frame has the same contours with the same vertex counts.
#[derive(Clone, Debug, PartialEq)]
pub struct Frames {
    /// Whether each contour is a closed polygon (an open polyline otherwise).
    pub closed: Vec<bool>,
    /// How the contours fill.
    pub fill_rule: FillRule,
    /// The frames, by increasing `t`.
    pub frames: Vec<Frame>,
    /// The frames as curves (one path per frame, every contour a subpath), which the SVG and
    /// HTML writers draw instead of the polygons when present; see [`Frames::with_curves`].
    /// JSON always writes the polygons, as computed.
    pub curves: Option<Vec<BezPath>>,
    /// The fill colours of the source and the target where the inputs give them, which the
    /// Lottie writer animates from one to the other; see [`Frames::with_fills`]. Unused
    /// where [`Frames::paints`] are given.
    pub fills: [Option<Color>; 2],
    /// How each contour is drawn (one per contour; see [`Frames::with_paints`]): every writer
    /// but JSON draws each frame in these paints, interpolated. `None`: the preview look (a
    /// blue fill with a dark outline, open contours a dark line).
    pub paints: Option<Vec<ContourPaint>>,
    /// The frame the drawings are shown in; `None`: the frames' bounding box with a margin
    /// (see [`Frames::with_viewport`]).
    pub viewport: Option<Viewport>,
}

impl Frames {
    /// `count` frames at evenly spaced `t` from 0 to 1 (`count` at least 2; a smaller
    /// count gives the two ends), each made by `frame(t)`.
    pub fn uniform(
        count: usize,
        closed: Vec<bool>,
        fill_rule: FillRule,
        mut frame: impl FnMut(f64) -> Vec<Vec<Point>>,
    ) -> Frames {
        let count = count.max(2);
        let frames = (0..count)
            .map(|k| {
                let t = if k + 1 == count {
                    1.0
                } else {
                    k as f64 / (count - 1) as f64
                };
                Frame {
                    t,
                    contours: frame(t),
                }
            })
            .collect();
        Frames {
            closed,
            fill_rule,
            frames,
            curves: None,
            fills: [None, None],
            paints: None,
            viewport: None,
        }
    }

    /// The same frames drawn as `curves` (one path per frame, in frame order; for an
    /// animated SVG all of one command structure, such as `ShapeMorph::frames_bezpath`
    /// gives). Ignored (the polygons are drawn) when the count differs from the frames'.
    ///
    /// ```
    /// use shapemorph_svg::{animated_svg, Frames, WriteOptions};
    /// use shapemorph::kurbo::{BezPath, Point};
    /// let square = vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0), Point::new(0.0, 1.0)];
    /// let frames = Frames::uniform_single(2, true, |_| square.clone());
    /// let mut curve = BezPath::new();
    /// curve.move_to((0.0, 0.0));
    /// curve.curve_to((1.0, 0.0), (1.0, 1.0), (0.0, 1.0));
    /// curve.close_path();
    /// let svg = animated_svg(&frames.with_curves(vec![curve.clone(), curve]), &WriteOptions::default());
    /// assert!(svg.contains("M0 0c1 0 1 1 0 1z"), "{svg}");
    /// ```
    #[must_use]
    pub fn with_curves(mut self, curves: Vec<BezPath>) -> Frames {
        if curves.len() == self.frames.len() {
            self.curves = Some(curves);
        }
        self
    }

    /// The same frames with the fill colours of the source and the target (`None` where an
    /// input has no solid fill).
    ///
    /// ```
    /// use shapemorph_svg::{Color, Frames};
    /// use shapemorph::kurbo::Point;
    /// let red = Color { red: 255, green: 0, blue: 0, alpha: 255 };
    /// let f = Frames::uniform_single(2, true, |_| vec![Point::ORIGIN; 3]).with_fills([Some(red), None]);
    /// assert_eq!(f.fills, [Some(red), None]);
    /// ```
    #[must_use]
    pub fn with_fills(mut self, fills: [Option<Color>; 2]) -> Frames {
        self.fills = fills;
        self
    }

    /// The same frames drawn in the paints of the inputs' elements, one [`ContourPaint`] per
    /// contour (in frame order). Contours that share an element on either side are drawn as
    /// one path (holes stay holes), in the paints of their elements, interpolated from the
    /// source's to the target's as `t` goes; a contour with no partner takes its one side's
    /// paint (a stroke that grows from a point or shrinks to one fades in or out). Ignored
    /// (the preview look is drawn) when the count differs from the contours'.
    ///
    /// ```
    /// use shapemorph_svg::{animated_svg, ContourPaint, Frames, Paint, PaintColor, Stroke, WriteOptions};
    /// use shapemorph::kurbo::Point;
    /// let line = Paint { fill: None, stroke: Some(Stroke { width: 2.0, ..Stroke::new(PaintColor::CurrentColor) }) };
    /// let frames = Frames::uniform_single(2, false, |t| vec![Point::new(0.0, 0.0), Point::new(10.0, 10.0 * t)])
    ///     .with_paints(vec![ContourPaint { source: Some((0, line.clone())), target: Some((0, line)) }]);
    /// let svg = animated_svg(&frames, &WriteOptions::default());
    /// assert!(svg.contains(r#"<path fill="none" stroke="currentColor" stroke-width="2" d="#), "{svg}");
    /// ```
    #[must_use]
    pub fn with_paints(mut self, paints: Vec<ContourPaint>) -> Frames {
        if paints.len() == self.closed.len() {
            self.paints = Some(paints);
        }
        self
    }

    /// The same frames shown in `viewport` (an input's own frame) instead of their bounding
    /// box.
    ///
    /// ```
    /// use shapemorph_svg::{animated_svg, Frames, Viewport, WriteOptions};
    /// use shapemorph::kurbo::{Point, Rect};
    /// let frames = Frames::uniform_single(2, true, |_| vec![Point::new(2.0, 2.0), Point::new(20.0, 2.0), Point::new(2.0, 20.0)])
    ///     .with_viewport(Viewport { view_box: Rect::new(0.0, 0.0, 24.0, 24.0), width: Some(24.0), height: Some(24.0) });
    /// let svg = animated_svg(&frames, &WriteOptions::default());
    /// assert!(svg.contains(r#"viewBox="0 0 24 24" width="24" height="24""#), "{svg}");
    /// ```
    #[must_use]
    pub fn with_viewport(mut self, viewport: Viewport) -> Frames {
        self.viewport = Some(viewport);
        self
    }

    /// The preview look of a contour of these frames (what is drawn without
    /// [`Frames::paints`]), for a side whose input gives no paint (a point list): a blue
    /// fill with a dark outline when `closed`, else a dark line, its width a 200th of the
    /// frames' larger side.
    ///
    /// ```
    /// use shapemorph_svg::Frames;
    /// use shapemorph::kurbo::Point;
    /// let f = Frames::uniform_single(2, true, |_| vec![Point::new(0.0, 0.0), Point::new(200.0, 0.0), Point::new(0.0, 100.0)]);
    /// let p = f.preview_paint(true);
    /// assert_eq!(p.fill.unwrap().color.to_string(), "#4f7cc9");
    /// ```
    #[must_use]
    pub fn preview_paint(&self, closed: bool) -> Paint {
        let view = View::around(self.bounds());
        let fill = closed.then_some(Fill {
            color: PaintColor::Rgb(crate::read::PREVIEW_FILL),
            opacity: 0.85,
            rule: self.fill_rule,
        });
        let mut stroke = Stroke::new(PaintColor::Rgb(crate::read::PREVIEW_STROKE));
        stroke.width = view.stroke;
        stroke.join = crate::paint::LineJoin::Round;
        Paint {
            fill,
            stroke: Some(stroke),
        }
    }

    /// The paths each frame is drawn as, when paints are given.
    pub(crate) fn groups(&self) -> Option<Vec<PaintGroup>> {
        self.paints.as_deref().map(paint_groups)
    }

    /// The view box attributes: the viewport's when given, else `view`'s.
    pub(crate) fn frame_attrs(&self, view: &View, precision: i32) -> String {
        match &self.viewport {
            Some(v) => v.attrs(),
            None => view.attrs(precision),
        }
    }

    /// The path data of `contours` (ascending) of frame `k`: [`Frames::d`] when they are all
    /// the contours, else their subpaths alone (the same choice of form).
    fn group_d(&self, k: usize, contours: &[usize], precision: i32) -> String {
        let n = self.closed.len();
        if contours.len() == n {
            return self.d(k, precision);
        }
        let compact = self.compact_fits(precision);
        let curves = self.curves.as_ref().and_then(|c| c.get(k)).and_then(|c| {
            let subs = subpath_ranges(c.elements());
            (subs.len() == n).then_some((c, subs))
        });
        let mut els: Vec<PathEl> = Vec::new();
        for &i in contours {
            match &curves {
                Some((c, subs)) => els.extend_from_slice(&c.elements()[subs[i].clone()]),
                None => {
                    let Some(points) = self.frames[k].contours.get(i) else {
                        continue;
                    };
                    let Some((first, rest)) = points.split_first() else {
                        continue;
                    };
                    els.push(PathEl::MoveTo(*first));
                    els.extend(rest.iter().map(|p| PathEl::LineTo(*p)));
                    if self.closed.get(i).copied().unwrap_or(true) {
                        els.push(PathEl::ClosePath);
                    }
                }
            }
        }
        if compact {
            if let Some(d) = compact_d(&els, precision as u32) {
                return d;
            }
        }
        bezpath_d_scaled(&BezPath::from_vec(els), precision)
    }

    /// The paint attribute values of `group` in each frame.
    fn group_values(&self, group: &PaintGroup, precision: i32) -> Vec<[String; ATTRIBUTES.len()]> {
        self.frames
            .iter()
            .map(|f| group.at(f.t).attr_values(self.fill_rule, precision))
            .collect()
    }

    /// `count` frames evenly spaced in time whose `t` is `easing` of the time fraction (CSS
    /// timing functions): the animated SVG and the preview play them at even intervals, so
    /// the morph speeds up and slows down as the easing says.
    ///
    /// ```
    /// use shapemorph_svg::{Easing, Frames};
    /// use shapemorph::{kurbo::Point, FillRule};
    /// let f = Frames::uniform_eased(5, vec![true], FillRule::NonZero, "ease-in".parse()?, |_| vec![vec![Point::ORIGIN; 3]]);
    /// let ts: Vec<f64> = f.frames.iter().map(|f| f.t).collect();
    /// assert_eq!((ts[0], ts[4]), (0.0, 1.0));
    /// assert!(ts[1] < 0.25 && ts[3] < 0.75); // slow start
    /// # Ok::<(), shapemorph_svg::EasingError>(())
    /// ```
    pub fn uniform_eased(
        count: usize,
        closed: Vec<bool>,
        fill_rule: FillRule,
        easing: crate::Easing,
        mut frame: impl FnMut(f64) -> Vec<Vec<Point>>,
    ) -> Frames {
        let mut f = Frames::uniform(count, closed, fill_rule, |_| Vec::new());
        for (fr, t) in f.frames.iter_mut().zip(Frames::eased_times(count, easing)) {
            fr.t = t;
            fr.contours = frame(t);
        }
        f
    }

    /// The `t` of the frames [`Frames::uniform_eased`] makes: `count` (at least 2) evenly
    /// spaced times, eased, from exactly 0 to exactly 1.
    ///
    /// ```
    /// use shapemorph_svg::{Easing, Frames};
    /// assert_eq!(Frames::eased_times(3, Easing::Linear), vec![0.0, 0.5, 1.0]);
    /// ```
    #[must_use]
    pub fn eased_times(count: usize, easing: crate::Easing) -> Vec<f64> {
        let count = count.max(2);
        (0..count)
            .map(|k| {
                if k + 1 == count {
                    1.0
                } else {
                    easing.apply(k as f64 / (count - 1) as f64)
                }
            })
            .collect()
    }

    /// Frames of one contour each (a morph of two contours).
    pub fn uniform_single(
        count: usize,
        closed: bool,
        mut frame: impl FnMut(f64) -> Vec<Point>,
    ) -> Frames {
        Frames::uniform(count, vec![closed], FillRule::NonZero, |t| vec![frame(t)])
    }

    /// Whether every contour is closed (the frames are filled) .
    #[must_use]
    pub fn all_closed(&self) -> bool {
        !self.closed.is_empty() && self.closed.iter().all(|c| *c)
    }

    /// Whether every coordinate of every frame is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.frames
            .iter()
            .all(|f| f.t.is_finite() && f.contours.iter().flatten().all(|p| p.is_finite()))
    }

    /// The bounding box of all frames (`None` when there is no point).
    #[must_use]
    pub fn bounds(&self) -> Option<Rect> {
        bounds(
            self.frames
                .iter()
                .flat_map(|f| f.contours.iter().flatten().copied()),
        )
    }

    /// The path data of frame `k`: one subpath per contour (its curves when there are), in
    /// the compact relative form ([`crate::compact_d`]) where every coordinate of the frames
    /// fits it at `precision` decimals, absolute otherwise (the same choice for every frame,
    /// so their command structures match).
    fn d(&self, k: usize, precision: i32) -> String {
        let compact = self.compact_fits(precision);
        if let Some(c) = self.curves.as_ref().and_then(|c| c.get(k)) {
            if compact {
                if let Some(d) = compact_d(c.elements(), precision as u32) {
                    return d;
                }
            }
            return bezpath_d_scaled(c, precision);
        }
        if compact {
            let mut els = Vec::new();
            for (i, c) in self.frames[k].contours.iter().enumerate() {
                let Some((first, rest)) = c.split_first() else {
                    continue;
                };
                els.push(PathEl::MoveTo(*first));
                els.extend(rest.iter().map(|p| PathEl::LineTo(*p)));
                if self.closed.get(i).copied().unwrap_or(true) {
                    els.push(PathEl::ClosePath);
                }
            }
            if let Some(d) = compact_d(&els, precision as u32) {
                return d;
            }
        }
        let mut out = String::new();
        for (i, c) in self.frames[k].contours.iter().enumerate() {
            if i > 0 {
                out.push(' ');
            }
            out.push_str(&polygon_d_scaled(
                c,
                self.closed.get(i).copied().unwrap_or(true),
                precision,
            ));
        }
        out
    }

    /// Whether the compact form holds every coordinate at `precision` decimals (with room
    /// for control points up to the frames' extent beyond their bounds).
    fn compact_fits(&self, precision: i32) -> bool {
        let Some(b) = self.bounds() else {
            return false;
        };
        let reach =
            b.x0.abs().max(b.x1.abs()).max(b.y0.abs()).max(b.y1.abs()) + b.width().max(b.height());
        (0..=15).contains(&precision) && reach * 10f64.powi(precision) < 1e15
    }

    fn style(&self, stroke: f64, precision: i32) -> String {
        let mut s = path_style(self.all_closed(), stroke, precision);
        if self.fill_rule == FillRule::EvenOdd {
            s.push_str(" fill-rule=\"evenodd\"");
        }
        s
    }
}

/// The element ranges of each subpath of `els` (a subpath starts at each move-to).
fn subpath_ranges(els: &[PathEl]) -> Vec<std::ops::Range<usize>> {
    let mut out: Vec<std::ops::Range<usize>> = Vec::new();
    for (i, el) in els.iter().enumerate() {
        if matches!(el, PathEl::MoveTo(_)) || out.is_empty() {
            out.push(i..i + 1);
        } else if let Some(last) = out.last_mut() {
            last.end = i + 1;
        }
    }
    out
}

/// The static paint attributes of a path whose attribute values are `values[k]` in frame
/// `k` (the first frame's where they change, with an `<animate>` each in `animates`, over
/// the frames in `order`): attributes at their SVG default in every frame are left out.
fn paint_attrs(
    values: &[[String; ATTRIBUTES.len()]],
    order: Option<(&[usize], &str)>,
) -> (String, String) {
    let mut attrs = String::new();
    let mut animates = String::new();
    let Some(first) = values.first() else {
        return (attrs, animates);
    };
    for (a, (name, default)) in ATTRIBUTES.iter().enumerate() {
        let varies = values.iter().any(|v| v[a] != first[a]);
        if !varies && first[a] == *default {
            continue;
        }
        if !attrs.is_empty() {
            attrs.push(' ');
        }
        attrs.push_str(name);
        attrs.push_str("=\"");
        attrs.push_str(&first[a]);
        attrs.push('"');
        if let (true, Some((order, timing))) = (varies, order) {
            animates.push_str("<animate attributeName=\"");
            animates.push_str(name);
            animates.push_str("\" ");
            animates.push_str(timing);
            animates.push_str(" values=\"");
            for (i, &k) in order.iter().enumerate() {
                if i > 0 {
                    animates.push(';');
                }
                animates.push_str(&values[k][a]);
            }
            animates.push_str("\"/>\n");
        }
    }
    (attrs, animates)
}

/// Bounding box of some points.
pub(crate) fn bounds(points: impl Iterator<Item = Point>) -> Option<Rect> {
    let mut r: Option<Rect> = None;
    for p in points {
        r = Some(match r {
            None => Rect::from_points(p, p),
            Some(r) => r.union_pt(p),
        });
    }
    r
}

/// The view box around `r` with a margin of 5% of its larger side (at least 1 unit), and a
/// stroke width that reads well at that size.
pub(crate) struct View {
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
    pub stroke: f64,
}

impl View {
    pub(crate) fn around(r: Option<Rect>) -> View {
        let r = r.unwrap_or(Rect::new(0.0, 0.0, 1.0, 1.0));
        let size = r.width().max(r.height());
        let margin = if size > 0.0 { size * 0.05 } else { 1.0 };
        View {
            x: r.x0 - margin,
            y: r.y0 - margin,
            w: r.width() + 2.0 * margin,
            h: r.height() + 2.0 * margin,
            stroke: if size > 0.0 { size / 200.0 } else { 0.01 },
        }
    }

    /// The decimals written for this view (see `decimals_for`): `precision`, and more for a
    /// drawing too small to keep its digits with that many.
    pub(crate) fn decimals(&self, precision: u8) -> i32 {
        decimals_for(precision, self.w.max(self.h))
    }

    fn attrs(&self, precision: i32) -> String {
        let mut s = String::from("viewBox=\"");
        let (x, y, w, h) = if precision <= 15 {
            // Round the box outwards so that it still covers every frame after rounding.
            let scale = 10f64.powi(precision);
            let x = (self.x * scale).floor() / scale;
            let y = (self.y * scale).floor() / scale;
            let w = ((self.x + self.w) * scale).ceil() / scale - x;
            let h = ((self.y + self.h) * scale).ceil() / scale - y;
            (x, y, w, h)
        } else {
            // The margin is far wider than a unit of the last decimal.
            (self.x, self.y, self.w, self.h)
        };
        for (i, v) in [x, y, w, h].into_iter().enumerate() {
            if i > 0 {
                s.push(' ');
            }
            push_scaled(&mut s, v, precision);
        }
        // Displayed with the larger side DISPLAY pixels, whatever the input's units.
        let k = DISPLAY / w.max(h);
        s.push_str("\" width=\"");
        s.push_str(&fmt_num((w * k).round().max(1.0), 0));
        s.push_str("\" height=\"");
        s.push_str(&fmt_num((h * k).round().max(1.0), 0));
        s.push('"');
        s
    }
}

/// Display size of the larger side of a morph's SVG, in pixels.
const DISPLAY: f64 = 400.0;

fn path_style(closed: bool, stroke: f64, precision: i32) -> String {
    let fill = if closed {
        "fill=\"#4f7cc9\" fill-opacity=\"0.85\""
    } else {
        "fill=\"none\""
    };
    format!(
        "{fill} stroke=\"#1d3557\" stroke-width=\"{}\" stroke-linejoin=\"round\"",
        {
            let mut w = String::new();
            push_scaled(&mut w, stroke, precision.max(2));
            w
        }
    )
}

const SVG_HEAD: &str = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";

/// An animated SVG: one path whose `d` runs through every frame and back (SMIL `<animate>`
/// with the frames as `values`), repeating forever. Plays in any current browser.
#[must_use]
pub fn animated_svg(frames: &Frames, opts: &WriteOptions) -> String {
    let view = View::around(frames.bounds());
    let p = view.decimals(opts.precision);
    let fp = opts.frame_decimals(&view, frames);
    let n = frames.frames.len();
    let order: Vec<usize> = (0..n).chain((0..n.saturating_sub(1)).rev()).collect();
    let dur = if n > 1 {
        2.0 * opts.duration
    } else {
        opts.duration
    };
    let timing = format!(
        "dur=\"{}s\" repeatCount=\"indefinite\" calcMode=\"linear\"",
        fmt_num(dur.max(0.001), 3)
    );
    let all: Vec<usize> = (0..frames.closed.len()).collect();
    let path = |contours: &[usize], style: &str, animates: &str| {
        let mut values = String::new();
        for (i, &k) in order.iter().enumerate() {
            if i > 0 {
                values.push(';');
            }
            values.push_str(&frames.group_d(k, contours, fp));
        }
        let first = if n > 0 {
            frames.group_d(0, contours, fp)
        } else {
            String::new()
        };
        format!(
            "<path {style} d=\"{first}\">\n<animate attributeName=\"d\" {timing} values=\"{values}\"/>\n{animates}</path>\n"
        )
    };
    let body = match frames.groups() {
        None => path(&all, &frames.style(view.stroke, p), ""),
        Some(groups) => groups
            .iter()
            .map(|g| {
                let values = frames.group_values(g, p);
                let (style, animates) = paint_attrs(&values, Some((&order, &timing)));
                path(&g.contours, &style, &animates)
            })
            .collect(),
    };
    format!(
        "{SVG_HEAD}<svg xmlns=\"http://www.w3.org/2000/svg\" {view}>\n<title>shapemorph: {n} frames, source to target and back</title>\n{body}</svg>\n",
        view = frames.frame_attrs(&view, p),
    )
}

/// One static SVG per frame, all with the same view box (so that they line up).
#[must_use]
pub fn frame_svgs(frames: &Frames, opts: &WriteOptions) -> Vec<String> {
    let view = View::around(frames.bounds());
    let p = view.decimals(opts.precision);
    let fp = opts.frame_decimals(&view, frames);
    let attrs = frames.frame_attrs(&view, p);
    let groups = frames.groups();
    let style = frames.style(view.stroke, p);
    let values: Vec<Vec<[String; ATTRIBUTES.len()]>> = groups
        .iter()
        .flatten()
        .map(|g| frames.group_values(g, p))
        .collect();
    (0..frames.frames.len())
        .map(|k| {
            let body: String = match &groups {
                None => format!("<path {style} d=\"{}\"/>\n", frames.d(k, fp)),
                Some(groups) => groups
                    .iter()
                    .zip(&values)
                    .map(|(g, v)| {
                        let (style, _) = paint_attrs(&v[k..=k], None);
                        format!("<path {style} d=\"{}\"/>\n", frames.group_d(k, &g.contours, fp))
                    })
                    .collect(),
            };
            format!(
                "{SVG_HEAD}<svg xmlns=\"http://www.w3.org/2000/svg\" {attrs}>\n<title>shapemorph: frame {k} of {n}, t = {t}</title>\n{body}</svg>\n",
                n = frames.frames.len(),
                t = fmt_num(frames.frames[k].t, 6),
            )
        })
        .collect()
}

/// The JSON frames: `{"frames": [{"t": f64, "contours": [[[x, y], ...], ...]}, ...]}`, every
/// contour of every frame, one frame a line. Numbers are exact: the shortest form that reads
/// back to the same f64 ([`crate::fmt_exact`]); `opts.precision` does not apply.
#[must_use]
pub fn frames_json(frames: &Frames, opts: &WriteOptions) -> String {
    let _ = opts;
    let mut out = Vec::new();
    let frames = frames
        .frames
        .iter()
        .map(|f| Ok::<_, std::io::Error>((f.t, f.contours.as_slice())));
    // Writing into a Vec cannot fail, and the text is ASCII.
    let _ = write_frames_json(frames, &mut out);
    String::from_utf8(out).unwrap_or_default()
}

/// [`frames_json`] streamed: each frame, as the iterator yields it, written to `w` (one
/// frame's text in memory at a time), so frames can be computed as they are written and the
/// whole output is never held. An `Err` from the iterator stops the writing and is returned.
///
/// ```
/// use shapemorph::kurbo::Point;
/// let tri = vec![vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(0.0, 0.5)]];
/// let mut out = Vec::new();
/// shapemorph_svg::write_frames_json([0.0, 1.0].map(|t| Ok((t, tri.clone()))), &mut out).unwrap();
/// let text = String::from_utf8(out).unwrap();
/// assert!(text.starts_with("{\"frames\": [\n{\"t\": 0, \"contours\": [[[0, 0], [1, 0], [0, 0.5]]]},\n"), "{text}");
/// ```
pub fn write_frames_json<C, I, W>(frames: I, w: &mut W) -> std::io::Result<()>
where
    C: AsRef<[Vec<Point>]>,
    I: IntoIterator<Item = std::io::Result<(f64, C)>>,
    W: std::io::Write + ?Sized,
{
    let mut text = String::new();
    write_frames_json_text(
        frames.into_iter().map(|f| {
            let (t, contours) = f?;
            text.clear();
            push_frame_json(&mut text, t, contours.as_ref());
            Ok(std::mem::take(&mut text))
        }),
        w,
    )
}

/// [`write_frames_json`] of frames already written as text, each by [`push_frame_json`]
/// (which a caller may run on several threads).
pub fn write_frames_json_text<I, W>(frames: I, w: &mut W) -> std::io::Result<()>
where
    I: IntoIterator<Item = std::io::Result<String>>,
    W: std::io::Write + ?Sized,
{
    w.write_all(b"{\"frames\": [\n")?;
    let mut first = true;
    for frame in frames {
        let text = frame?;
        if !first {
            w.write_all(b",\n")?;
        }
        first = false;
        w.write_all(text.as_bytes())?;
    }
    w.write_all(if first { b"]}\n" } else { b"\n]}\n" })
}

/// Appends one frame of [`frames_json`]: `{"t": t, "contours": [[[x, y], ...], ...]}`, exact.
///
/// ```
/// use shapemorph::kurbo::Point;
/// let mut s = String::new();
/// shapemorph_svg::push_frame_json(&mut s, 0.5, &[vec![Point::new(0.25, -1.0)]]);
/// assert_eq!(s, "{\"t\": 0.5, \"contours\": [[[0.25, -1]]]}");
/// ```
pub fn push_frame_json(out: &mut String, t: f64, contours: &[Vec<Point>]) {
    out.push_str("{\"t\": ");
    push_exact(out, t);
    out.push_str(", \"contours\": [");
    for (c, points) in contours.iter().enumerate() {
        if c > 0 {
            out.push_str(", ");
        }
        out.push('[');
        for (i, q) in points.iter().enumerate() {
            if i > 0 {
                out.push_str(", ");
            }
            out.push('[');
            push_exact(out, q.x);
            out.push_str(", ");
            push_exact(out, q.y);
            out.push(']');
        }
        out.push(']');
    }
    out.push_str("]}");
}

/// A self-contained HTML page: the morph as an inline SVG, a slider over the frames and a
/// play button (back and forth). No external resources. The address may pick the first frame
/// shown: `page.html?t=0.7` or `page.html#t=0.7` shows the frame nearest `t = 0.7`, as if the
/// slider had been moved there; `page.html?play` starts playing.
#[must_use]
pub fn html_preview(frames: &Frames, title: &str, opts: &WriteOptions) -> String {
    let view = View::around(frames.bounds());
    let p = view.decimals(opts.precision);
    let fp = opts.frame_decimals(&view, frames);
    let n = frames.frames.len();
    let all: Vec<usize> = (0..frames.closed.len()).collect();
    let groups = frames.groups();
    let contours: Vec<&[usize]> = match &groups {
        Some(g) => g.iter().map(|g| g.contours.as_slice()).collect(),
        None => vec![&all],
    };
    let values: Vec<Vec<[String; ATTRIBUTES.len()]>> = groups
        .iter()
        .flatten()
        .map(|g| frames.group_values(g, p))
        .collect();
    // The paint attributes that change over the frames, by path.
    let varying: Vec<Vec<usize>> = values
        .iter()
        .map(|v| {
            (0..ATTRIBUTES.len())
                .filter(|&a| v.iter().any(|f| f[a] != v[0][a]))
                .collect()
        })
        .collect();
    let json_str = |s: &str| serde_json::Value::from(s).to_string();
    let mut data = String::from("{\"frames\": [\n");
    for (k, frame) in frames.frames.iter().enumerate() {
        data.push_str("{\"t\": ");
        push_num(&mut data, frame.t, 6);
        if contours.len() == 1 {
            data.push_str(", \"d\": \"");
            data.push_str(&frames.group_d(k, contours[0], fp));
            data.push('"');
        } else {
            data.push_str(", \"d\": [");
            for (g, c) in contours.iter().enumerate() {
                if g > 0 {
                    data.push_str(", ");
                }
                data.push('"');
                data.push_str(&frames.group_d(k, c, fp));
                data.push('"');
            }
            data.push(']');
        }
        if varying.iter().any(|v| !v.is_empty()) {
            data.push_str(", \"s\": [");
            for (g, attrs) in varying.iter().enumerate() {
                if g > 0 {
                    data.push_str(", ");
                }
                data.push('{');
                for (i, &a) in attrs.iter().enumerate() {
                    if i > 0 {
                        data.push_str(", ");
                    }
                    data.push_str(&json_str(ATTRIBUTES[a].0));
                    data.push_str(": ");
                    data.push_str(&json_str(&values[g][k][a]));
                }
                data.push('}');
            }
            data.push(']');
        }
        data.push('}');
        if k + 1 < n {
            data.push(',');
        }
        data.push('\n');
    }
    data.push_str("]}");
    let style = frames.style(view.stroke, p);
    let mut paths = String::new();
    for (g, c) in contours.iter().enumerate() {
        let first = if n > 0 {
            frames.group_d(0, c, fp)
        } else {
            String::new()
        };
        let id = if g == 0 {
            "shape".to_owned()
        } else {
            format!("shape-{g}")
        };
        let style = match values.get(g) {
            Some(v) => paint_attrs(&v[..v.len().min(1)], None).0,
            None => style.clone(),
        };
        paths.push_str(&format!("<path id=\"{id}\" {style} d=\"{first}\"/>\n"));
    }
    let step_ms = if n > 1 {
        (opts.duration * 1000.0 / (n - 1) as f64).round().max(1.0)
    } else {
        100.0
    };
    let title = xml_escape(title);
    format!(
        r##"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
body {{ font-family: sans-serif; margin: 1em; color: #222; }}
svg {{ display: block; width: 32em; max-width: 100%; height: auto; border: 1px solid #ccc; background: #fff; }}
.controls {{ display: flex; gap: 1em; align-items: center; margin-top: 0.5em; }}
#slider {{ flex: 1; max-width: 40em; }}
</style>
</head>
<body>
<h1 style="font-size: 1.1em">{title}</h1>
<svg id="view" xmlns="http://www.w3.org/2000/svg" {view}>
{paths}</svg>
<div class="controls">
<button id="play" type="button">Play</button>
<input id="slider" type="range" min="0" max="{max}" step="1" value="0" aria-label="frame">
<output id="t" for="slider">t = 0.000</output>
</div>
<script type="application/json" id="frames">{data}</script>
<script>
(function () {{
  "use strict";
  var frames = JSON.parse(document.getElementById("frames").textContent).frames;
  var paths = document.querySelectorAll("#view path");
  var path = paths[0];
  var slider = document.getElementById("slider");
  var out = document.getElementById("t");
  var button = document.getElementById("play");
  function show(i) {{
    i = Math.max(0, Math.min(frames.length - 1, Math.round(i)));
    slider.value = String(i);
    var f = frames[i];
    var ds = typeof f.d === "string" ? [f.d] : f.d;
    for (var g = 0; g < paths.length; g++) {{
      paths[g].setAttribute("d", ds[g]);
      if (f.s) {{ for (var a in f.s[g]) {{ paths[g].setAttribute(a, f.s[g][a]); }} }}
    }}
    path.setAttribute("data-frame", String(i));
    out.textContent = "t = " + frames[i].t.toFixed(3);
  }}
  slider.addEventListener("input", function () {{ show(Number(slider.value)); }});
  var timer = null;
  var dir = 1;
  function step() {{
    var i = Number(slider.value) + dir;
    if (i < 0 || i >= frames.length) {{ dir = -dir; i = Number(slider.value) + dir; }}
    show(i);
  }}
  button.addEventListener("click", function () {{
    if (timer === null) {{ timer = setInterval(step, {step_ms}); button.textContent = "Pause"; }}
    else {{ clearInterval(timer); timer = null; button.textContent = "Play"; }}
  }});
  // page.html?t=0.7 or #t=0.7: start at the frame nearest that t, through the slider.
  var m = /[?#&]t=([0-9.eE+-]+)/.exec(window.location.search + window.location.hash);
  var start = 0;
  if (m && isFinite(parseFloat(m[1]))) {{
    var t = parseFloat(m[1]);
    for (var k = 1; k < frames.length; k++) {{
      if (Math.abs(frames[k].t - t) < Math.abs(frames[start].t - t)) {{ start = k; }}
    }}
  }}
  slider.value = String(start);
  slider.dispatchEvent(new Event("input"));
  // page.html?play: start playing at once.
  if (/[?&]play\b/.test(window.location.search)) {{ button.click(); }}
}})();
</script>
</body>
</html>
"##,
        view = frames.frame_attrs(&view, p),
        max = n.saturating_sub(1),
        step_ms = fmt_num(step_ms, 0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square_frames() -> Frames {
        Frames::uniform_single(3, true, |t| {
            let s = 1.0 + t;
            vec![
                Point::new(0.0, 0.0),
                Point::new(s, 0.0),
                Point::new(s, s),
                Point::new(0.0, s),
            ]
        })
    }

    #[test]
    fn uniform_times() {
        let f = square_frames();
        let t: Vec<f64> = f.frames.iter().map(|f| f.t).collect();
        assert_eq!(t, vec![0.0, 0.5, 1.0]);
        assert!(f.is_finite());
    }

    #[test]
    fn animated_values_go_forward_then_back() {
        let s = animated_svg(&square_frames(), &WriteOptions::default());
        let values = s
            .split("values=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        let v: Vec<&str> = values.split(';').collect();
        assert_eq!(v.len(), 5);
        assert_eq!(v[0], "M0 0l1 0 0 1-1 0z");
        assert_eq!(v[2], "M0 0l2 0 0 2-2 0z");
        assert_eq!(v[0], v[4]);
        assert_eq!(v[1], v[3]);
        assert!(s.contains("repeatCount=\"indefinite\""));
        assert!(s.contains("dur=\"4s\""));
        // View box: bounds [0, 2] with a margin of 5% of 2.
        assert!(
            s.contains("viewBox=\"-0.1 -0.1 2.2 2.2\" width=\"400\" height=\"400\""),
            "{s}"
        );
    }

    #[test]
    fn frames_json_shape() {
        let j = frames_json(&square_frames(), &WriteOptions::default());
        assert!(j.starts_with(
            "{\"frames\": [\n{\"t\": 0, \"contours\": [[[0, 0], [1, 0], [1, 1], [0, 1]]]},\n"
        ));
        let v: serde_json::Value = serde_json::from_str(&j).unwrap();
        assert_eq!(v["frames"].as_array().unwrap().len(), 3);
        assert_eq!(v["frames"][1]["t"], 0.5);
        assert_eq!(v["frames"][2]["contours"][0][2][0], 2.0);
    }

    #[test]
    fn html_is_self_contained() {
        let h = html_preview(&square_frames(), "a <b>", &WriteOptions::default());
        assert!(!h.contains("src="));
        assert!(!h.contains("href="));
        assert!(h.contains("<title>a &lt;b&gt;</title>"));
        assert!(h.contains("type=\"range\" min=\"0\" max=\"2\""));
        let data = h
            .split("<script type=\"application/json\" id=\"frames\">")
            .nth(1)
            .unwrap();
        let data = data.split("</script>").next().unwrap();
        let v: serde_json::Value = serde_json::from_str(data).unwrap();
        assert_eq!(v["frames"][2]["d"], "M0 0l2 0 0 2-2 0z");
    }

    #[test]
    fn frame_files_share_a_view_box() {
        let f = frame_svgs(&square_frames(), &WriteOptions::default());
        assert_eq!(f.len(), 3);
        for s in &f {
            assert!(s.contains("viewBox=\"-0.1 -0.1 2.2 2.2\" width=\"400\" height=\"400\""));
        }
        assert!(f[1].contains("d=\"M0 0l1.5 0 0 1.5-1.5 0z\""));
    }
}

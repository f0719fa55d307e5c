//! Paint: how a contour is drawn (its fill and its stroke), as read from the SVG element it
//! came from, and interpolated from the source's to the target's as a morph goes.

use std::fmt;

use shapemorph::FillRule;

use crate::number::push_scaled;
use crate::output::Color;

/// A paint's colour: a solid colour, or `currentColor` (the colour of the page around the
/// drawing, kept as such so that an icon still takes its page's text colour).
///
/// ```
/// use shapemorph_svg::{Color, PaintColor};
/// assert_eq!(PaintColor::CurrentColor.to_string(), "currentColor");
/// let red = PaintColor::Rgb(Color { red: 255, green: 0, blue: 0, alpha: 255 });
/// assert_eq!(red.to_string(), "#ff0000");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PaintColor {
    /// A solid colour (its `alpha` is not used: the opacity is the paint's own).
    Rgb(Color),
    /// SVG's `currentColor`.
    CurrentColor,
}

impl fmt::Display for PaintColor {
    /// `#rrggbb` or `currentColor`, as SVG writes them.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PaintColor::Rgb(c) => c.fmt(f),
            PaintColor::CurrentColor => f.write_str("currentColor"),
        }
    }
}

impl PaintColor {
    /// The colour between `self` (at `t = 0`) and `other` (at `t = 1`): each channel
    /// interpolated and rounded; `currentColor` against a solid colour changes at `t = 0.5`
    /// (a page's colour is not known here).
    ///
    /// ```
    /// use shapemorph_svg::{Color, PaintColor};
    /// let black = PaintColor::Rgb(Color { red: 0, green: 0, blue: 0, alpha: 255 });
    /// let white = PaintColor::Rgb(Color { red: 255, green: 255, blue: 255, alpha: 255 });
    /// assert_eq!(black.lerp(white, 0.5).to_string(), "#808080");
    /// assert_eq!(black.lerp(PaintColor::CurrentColor, 0.75), PaintColor::CurrentColor);
    /// ```
    #[must_use]
    pub fn lerp(self, other: PaintColor, t: f64) -> PaintColor {
        match (self, other) {
            (PaintColor::Rgb(a), PaintColor::Rgb(b)) => {
                let ch = |x: u8, y: u8| {
                    let v = f64::from(x) + (f64::from(y) - f64::from(x)) * t;
                    v.round().clamp(0.0, 255.0) as u8
                };
                PaintColor::Rgb(Color {
                    red: ch(a.red, b.red),
                    green: ch(a.green, b.green),
                    blue: ch(a.blue, b.blue),
                    alpha: 255,
                })
            }
            (a, b) => {
                if t < 0.5 {
                    a
                } else {
                    b
                }
            }
        }
    }

    /// The colour between `self` and `other` as Lottie's `[r, g, b, 1]` in `0..=1`, not
    /// rounded (`currentColor` as black, Lottie having no page colour; against a solid
    /// colour it changes at `t = 0.5`).
    pub(crate) fn rgba_lerp(self, other: PaintColor, t: f64) -> [f64; 4] {
        let rgb = |c: PaintColor| match c {
            PaintColor::Rgb(c) => [c.red, c.green, c.blue].map(|v| f64::from(v) / 255.0),
            PaintColor::CurrentColor => [0.0; 3],
        };
        let (a, b) = match (self, other) {
            (PaintColor::Rgb(_), PaintColor::Rgb(_)) => (rgb(self), rgb(other)),
            _ => {
                let c = rgb(if t < 0.5 { self } else { other });
                (c, c)
            }
        };
        let v = |k: usize| lerp(a[k], b[k], t);
        [v(0), v(1), v(2), 1.0]
    }
}

/// How the ends of an open stroke are drawn (SVG's `stroke-linecap`).
///
/// ```
/// assert_eq!(shapemorph_svg::LineCap::Round.to_string(), "round");
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum LineCap {
    /// Flat at the end point (SVG's default).
    #[default]
    Butt,
    /// A half disc past the end point: a stroke of length 0 is a dot.
    Round,
    /// A half square past the end point.
    Square,
}

impl fmt::Display for LineCap {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            LineCap::Butt => "butt",
            LineCap::Round => "round",
            LineCap::Square => "square",
        })
    }
}

/// How a stroke turns at a corner (SVG's `stroke-linejoin`).
///
/// ```
/// assert_eq!(shapemorph_svg::LineJoin::MiterClip.to_string(), "miter-clip");
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum LineJoin {
    /// A sharp corner, bevelled past the miter limit (SVG's default).
    #[default]
    Miter,
    /// A sharp corner, clipped at the miter limit.
    MiterClip,
    /// A round corner.
    Round,
    /// A cut corner.
    Bevel,
}

impl fmt::Display for LineJoin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            LineJoin::Miter => "miter",
            LineJoin::MiterClip => "miter-clip",
            LineJoin::Round => "round",
            LineJoin::Bevel => "bevel",
        })
    }
}

/// A fill: colour, opacity and rule.
///
/// ```
/// use shapemorph_svg::{Fill, PaintColor};
/// let f = Fill { color: PaintColor::CurrentColor, opacity: 1.0, rule: shapemorph::FillRule::EvenOdd };
/// assert_eq!(f.clone(), f);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Fill {
    /// The colour.
    pub color: PaintColor,
    /// Opacity in `[0, 1]` (`fill-opacity`, with the colour's own alpha multiplied in).
    pub opacity: f64,
    /// The fill rule the element was given.
    pub rule: FillRule,
}

/// A stroke: colour, opacity, width, caps, joins and dashes, in the input's user units.
///
/// ```
/// use shapemorph_svg::{LineCap, PaintColor, Stroke};
/// let s = Stroke { width: 2.0, cap: LineCap::Round, ..Stroke::new(PaintColor::CurrentColor) };
/// assert_eq!(s.miter_limit, 4.0);
/// assert!(s.dasharray.is_empty());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Stroke {
    /// The colour.
    pub color: PaintColor,
    /// Opacity in `[0, 1]`.
    pub opacity: f64,
    /// Width in user units (the element's transform applied), finite and not negative.
    pub width: f64,
    /// How open ends are drawn.
    pub cap: LineCap,
    /// How corners are drawn.
    pub join: LineJoin,
    /// The miter limit (SVG's default 4).
    pub miter_limit: f64,
    /// Dash and gap lengths in user units, empty for a solid line.
    pub dasharray: Vec<f64>,
    /// Where the dashes start along the line.
    pub dashoffset: f64,
}

impl Stroke {
    /// SVG's default stroke of `color`: opaque, 1 unit wide, butt caps, miter joins, solid.
    ///
    /// ```
    /// let s = shapemorph_svg::Stroke::new(shapemorph_svg::PaintColor::CurrentColor);
    /// assert_eq!((s.width, s.opacity), (1.0, 1.0));
    /// ```
    #[must_use]
    pub fn new(color: PaintColor) -> Stroke {
        Stroke {
            color,
            opacity: 1.0,
            width: 1.0,
            cap: LineCap::Butt,
            join: LineJoin::Miter,
            miter_limit: 4.0,
            dasharray: Vec::new(),
            dashoffset: 0.0,
        }
    }
}

/// How a contour is drawn: its fill and its stroke, either of which may be absent.
///
/// ```
/// use shapemorph_svg::{Fill, Paint, PaintColor, Stroke};
/// let line = Paint { fill: None, stroke: Some(Stroke { width: 2.0, ..Stroke::new(PaintColor::CurrentColor) }) };
/// let half = line.lerp(&line, 0.5);
/// assert_eq!(half, line);
/// // A fill that appears fades in.
/// let black = PaintColor::Rgb(Default::default());
/// let filled = Paint { fill: Some(Fill { color: black, opacity: 1.0, rule: Default::default() }), stroke: None };
/// let mid = Paint::default().lerp(&filled, 0.25);
/// assert_eq!(mid.fill.unwrap().opacity, 0.25);
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Paint {
    /// The fill, `None` for `fill="none"`.
    pub fill: Option<Fill>,
    /// The stroke, `None` for `stroke="none"`.
    pub stroke: Option<Stroke>,
}

fn lerp(a: f64, b: f64, t: f64) -> f64 {
    if a == b {
        a
    } else {
        a + (b - a) * t
    }
}

/// `a` before `t = 0.5`, `b` from there on: for what does not interpolate.
fn pick<T: Clone>(a: &T, b: &T, t: f64) -> T {
    if t < 0.5 {
        a.clone()
    } else {
        b.clone()
    }
}

impl Fill {
    fn lerp(&self, other: &Fill, t: f64) -> Fill {
        Fill {
            color: self.color.lerp(other.color, t),
            opacity: lerp(self.opacity, other.opacity, t),
            rule: pick(&self.rule, &other.rule, t),
        }
    }
}

impl Stroke {
    fn lerp(&self, other: &Stroke, t: f64) -> Stroke {
        let dasharray = if self.dasharray.len() == other.dasharray.len() {
            self.dasharray
                .iter()
                .zip(&other.dasharray)
                .map(|(a, b)| lerp(*a, *b, t))
                .collect()
        } else {
            pick(&self.dasharray, &other.dasharray, t)
        };
        Stroke {
            color: self.color.lerp(other.color, t),
            opacity: lerp(self.opacity, other.opacity, t),
            width: lerp(self.width, other.width, t),
            cap: pick(&self.cap, &other.cap, t),
            join: pick(&self.join, &other.join, t),
            miter_limit: lerp(self.miter_limit, other.miter_limit, t),
            dasharray,
            dashoffset: lerp(self.dashoffset, other.dashoffset, t),
        }
    }
}

/// `a` to `b` where either may be absent: an absent one is the other at opacity 0 (it fades
/// in or out).
fn lerp_opt<T: Clone>(
    a: Option<&T>,
    b: Option<&T>,
    t: f64,
    lerp: impl Fn(&T, &T, f64) -> T,
    faded: impl Fn(&T) -> T,
) -> Option<T> {
    match (a, b) {
        (Some(a), Some(b)) => Some(lerp(a, b, t)),
        (Some(a), None) => Some(lerp(a, &faded(a), t)),
        (None, Some(b)) => Some(lerp(&faded(b), b, t)),
        (None, None) => None,
    }
}

impl Paint {
    /// The paint between `self` (at `t = 0`) and `other` (at `t = 1`): colours, opacities,
    /// widths, miter limits and dashes (of the same count) interpolated linearly; caps,
    /// joins, fill rules and dashes of different counts change at `t = 0.5`. A fill or
    /// stroke on one side only fades in or out (the other side's at opacity 0).
    ///
    /// ```
    /// use shapemorph_svg::{Paint, PaintColor, Stroke};
    /// let thin = Paint { fill: None, stroke: Some(Stroke::new(PaintColor::CurrentColor)) };
    /// let thick = Paint { fill: None, stroke: Some(Stroke { width: 3.0, ..Stroke::new(PaintColor::CurrentColor) }) };
    /// assert_eq!(thin.lerp(&thick, 0.5).stroke.unwrap().width, 2.0);
    /// ```
    #[must_use]
    pub fn lerp(&self, other: &Paint, t: f64) -> Paint {
        if self == other {
            return self.clone();
        }
        Paint {
            fill: lerp_opt(
                self.fill.as_ref(),
                other.fill.as_ref(),
                t,
                Fill::lerp,
                |f| Fill {
                    opacity: 0.0,
                    ..f.clone()
                },
            ),
            stroke: lerp_opt(
                self.stroke.as_ref(),
                other.stroke.as_ref(),
                t,
                Stroke::lerp,
                |s| Stroke {
                    opacity: 0.0,
                    ..s.clone()
                },
            ),
        }
    }

    /// The same paint with its stroke at opacity 0 (a stroke that has shrunk to a point,
    /// whose round or square caps would still draw a dot).
    ///
    /// ```
    /// use shapemorph_svg::{Paint, PaintColor, Stroke};
    /// let line = Paint { fill: None, stroke: Some(Stroke::new(PaintColor::CurrentColor)) };
    /// assert_eq!(line.without_stroke().stroke.unwrap().opacity, 0.0);
    /// ```
    #[must_use]
    pub fn without_stroke(&self) -> Paint {
        Paint {
            fill: self.fill.clone(),
            stroke: self.stroke.as_ref().map(|s| Stroke {
                opacity: 0.0,
                ..s.clone()
            }),
        }
    }

    /// The SVG presentation attributes of this paint, every one of [`ATTRIBUTES`] in that
    /// order (defaults included), numbers with `decimals` decimals (opacities with 3). The
    /// fill rule written is `rule`, the morph's (its holes were made for it).
    pub(crate) fn attr_values(&self, rule: FillRule, decimals: i32) -> [String; ATTRIBUTES.len()] {
        let num = |x: f64, d: i32| {
            let mut s = String::new();
            push_scaled(&mut s, x, d);
            s
        };
        let (fill, fill_opacity) = match &self.fill {
            Some(f) => (f.color.to_string(), num(f.opacity, 3)),
            None => ("none".to_owned(), "1".to_owned()),
        };
        let rule = match (&self.fill, rule) {
            (Some(_), FillRule::EvenOdd) => "evenodd",
            _ => "nonzero",
        };
        let mut out: [String; ATTRIBUTES.len()] = Default::default();
        out[0] = fill;
        out[1] = fill_opacity;
        out[2] = rule.to_owned();
        let d = decimals.max(2);
        match &self.stroke {
            Some(s) => {
                out[3] = s.color.to_string();
                out[4] = num(s.opacity, 3);
                out[5] = num(s.width, d);
                out[6] = s.cap.to_string();
                out[7] = s.join.to_string();
                out[8] = num(s.miter_limit, 3);
                out[9] = if s.dasharray.is_empty() {
                    "none".to_owned()
                } else {
                    s.dasharray
                        .iter()
                        .map(|v| num(*v, d))
                        .collect::<Vec<_>>()
                        .join(" ")
                };
                out[10] = num(s.dashoffset, d);
            }
            None => {
                for (k, v) in out.iter_mut().enumerate().skip(3) {
                    v.push_str(ATTRIBUTES[k].1);
                }
            }
        }
        out
    }
}

/// The presentation attributes a paint writes, each with its SVG default (`""`: always
/// written).
pub(crate) const ATTRIBUTES: [(&str, &str); 11] = [
    ("fill", ""),
    ("fill-opacity", "1"),
    ("fill-rule", "nonzero"),
    ("stroke", "none"),
    ("stroke-opacity", "1"),
    ("stroke-width", "1"),
    ("stroke-linecap", "butt"),
    ("stroke-linejoin", "miter"),
    ("stroke-miterlimit", "4"),
    ("stroke-dasharray", "none"),
    ("stroke-dashoffset", "0"),
];

/// Where a frame contour's paint comes from: the element of each input it was drawn by (its
/// index among that input's drawn elements, see [`crate::Input::elements`]) with that
/// element's paint; `None` on the side where the contour has no partner (it appears or
/// vanishes).
///
/// ```
/// use shapemorph_svg::{ContourPaint, Paint};
/// let appears = ContourPaint { source: None, target: Some((0, Paint::default())) };
/// assert!(appears.source.is_none());
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ContourPaint {
    /// The source element and its paint.
    pub source: Option<(usize, Paint)>,
    /// The target element and its paint.
    pub target: Option<(usize, Paint)>,
}

/// Contours drawn as one SVG path: their indices (ascending) and the paint at each end.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PaintGroup {
    pub contours: Vec<usize>,
    pub from: Paint,
    pub to: Paint,
}

impl PaintGroup {
    /// The paint at `t`.
    pub(crate) fn at(&self, t: f64) -> Paint {
        self.from.lerp(&self.to, t)
    }
}

/// The contours of a morph gathered into paths: contours that share an element on either
/// side are drawn as one path (so that holes stay holes), each group in the paint of the
/// elements of its first contour that has them; a contour without a partner and without a
/// fill (a stroke that grows from or shrinks to a point) is a path of its own whose stroke
/// fades in or out, as is the stroke of a group whose contours all appear or all vanish.
/// Groups are in the order of their first contours.
pub(crate) fn paint_groups(paints: &[ContourPaint]) -> Vec<PaintGroup> {
    let n = paints.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(parent: &mut [usize], mut k: usize) -> usize {
        while parent[k] != k {
            parent[k] = parent[parent[k]];
            k = parent[k];
        }
        k
    }
    let alone = |p: &ContourPaint| {
        let one = match (&p.source, &p.target) {
            (Some(_), None) | (None, Some(_)) => p.source.as_ref().or(p.target.as_ref()),
            _ => None,
        };
        one.is_some_and(|(_, paint)| paint.fill.is_none())
    };
    // Union by element: the first contour with each source (and each target) element.
    let mut first_source: std::collections::BTreeMap<usize, usize> = Default::default();
    let mut first_target: std::collections::BTreeMap<usize, usize> = Default::default();
    for (k, p) in paints.iter().enumerate() {
        if alone(p) {
            continue;
        }
        for (side, map) in [
            (&p.source, &mut first_source),
            (&p.target, &mut first_target),
        ] {
            if let Some((e, _)) = side {
                match map.get(e) {
                    Some(&j) => {
                        let (a, b) = (find(&mut parent, j), find(&mut parent, k));
                        let (lo, hi) = (a.min(b), a.max(b));
                        parent[hi] = lo;
                    }
                    None => {
                        map.insert(*e, k);
                    }
                }
            }
        }
    }
    let mut groups: Vec<PaintGroup> = Vec::new();
    let mut group_of: Vec<Option<usize>> = vec![None; n];
    for k in 0..n {
        let root = find(&mut parent, k);
        match group_of[root] {
            Some(g) => groups[g].contours.push(k),
            None => {
                group_of[root] = Some(groups.len());
                groups.push(PaintGroup {
                    contours: vec![k],
                    from: Paint::default(),
                    to: Paint::default(),
                });
            }
        }
    }
    for g in &mut groups {
        let from = g
            .contours
            .iter()
            .find_map(|&k| paints[k].source.as_ref().map(|(_, p)| p.clone()));
        let to = g
            .contours
            .iter()
            .find_map(|&k| paints[k].target.as_ref().map(|(_, p)| p.clone()));
        let (from, to) = match (from, to) {
            (Some(a), Some(b)) => (a, b),
            (Some(a), None) => (a.clone(), a.without_stroke()),
            (None, Some(b)) => (b.without_stroke(), b),
            (None, None) => (Paint::default(), Paint::default()),
        };
        g.from = from;
        g.to = to;
    }
    groups
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fill(red: u8) -> Paint {
        Paint {
            fill: Some(Fill {
                color: PaintColor::Rgb(Color {
                    red,
                    green: 0,
                    blue: 0,
                    alpha: 255,
                }),
                opacity: 1.0,
                rule: FillRule::NonZero,
            }),
            stroke: None,
        }
    }

    fn line() -> Paint {
        Paint {
            fill: None,
            stroke: Some(Stroke {
                width: 2.0,
                cap: LineCap::Round,
                ..Stroke::new(PaintColor::CurrentColor)
            }),
        }
    }

    #[test]
    fn ends_are_the_inputs_and_halves_are_between() {
        let (a, b) = (fill(0), fill(200));
        assert_eq!(a.lerp(&b, 0.0), a);
        assert_eq!(a.lerp(&b, 1.0), b);
        let mid = a.lerp(&b, 0.5);
        assert_eq!(mid.fill.unwrap().color.to_string(), "#640000");
        let wide = Paint {
            stroke: Some(Stroke {
                width: 6.0,
                cap: LineCap::Butt,
                ..Stroke::new(PaintColor::CurrentColor)
            }),
            ..Paint::default()
        };
        let s = line().lerp(&wide, 0.25).stroke.unwrap();
        assert_eq!((s.width, s.cap), (3.0, LineCap::Round));
        let s = line().lerp(&wide, 0.5).stroke.unwrap();
        assert_eq!((s.width, s.cap), (4.0, LineCap::Butt));
        // A fill into a line: the fill fades out, the stroke in.
        let q = fill(0).lerp(&line(), 0.75);
        assert_eq!(q.fill.unwrap().opacity, 0.25);
        assert_eq!(q.stroke.unwrap().opacity, 0.75);
    }

    #[test]
    fn attributes_in_order_with_defaults() {
        let v = line().attr_values(FillRule::EvenOdd, 3);
        assert_eq!(
            v,
            [
                "none",
                "1",
                "nonzero",
                "currentColor",
                "1",
                "2",
                "round",
                "miter",
                "4",
                "none",
                "0"
            ]
        );
        let v = fill(255).attr_values(FillRule::EvenOdd, 3);
        assert_eq!(v[0], "#ff0000");
        assert_eq!(v[2], "evenodd");
        assert_eq!(v[3], "none");
        assert_eq!(v[5], "1");
    }

    fn cp(s: Option<(usize, Paint)>, t: Option<(usize, Paint)>) -> ContourPaint {
        ContourPaint {
            source: s,
            target: t,
        }
    }

    #[test]
    fn contours_of_one_element_share_a_path() {
        // An outline and its hole from element 0 into element 0; a second part from element
        // 1 into element 1; a hole of element 0 that appears; a line that vanishes.
        let groups = paint_groups(&[
            cp(Some((0, fill(1))), Some((0, fill(2)))),
            cp(Some((1, fill(3))), Some((1, fill(4)))),
            cp(Some((0, fill(1))), Some((0, fill(2)))),
            cp(None, Some((0, fill(2)))),
            cp(Some((2, line())), None),
        ]);
        let contours: Vec<Vec<usize>> = groups.iter().map(|g| g.contours.clone()).collect();
        assert_eq!(contours, vec![vec![0, 2, 3], vec![1], vec![4]]);
        assert_eq!(
            (groups[0].from.clone(), groups[0].to.clone()),
            (fill(1), fill(2))
        );
        assert_eq!(
            (groups[1].from.clone(), groups[1].to.clone()),
            (fill(3), fill(4))
        );
        // The vanishing line fades out.
        assert_eq!(groups[2].from, line());
        assert_eq!(groups[2].to.stroke.as_ref().unwrap().opacity, 0.0);
        // Contours into one target element join their groups (a source element and a target
        // element of the same index are not the same element).
        let groups = paint_groups(&[
            cp(Some((0, fill(1))), Some((1, fill(2)))),
            cp(Some((1, fill(3))), Some((0, fill(4)))),
            cp(Some((2, fill(5))), Some((1, fill(2)))),
        ]);
        let contours: Vec<Vec<usize>> = groups.iter().map(|g| g.contours.clone()).collect();
        assert_eq!(contours, vec![vec![0, 2], vec![1]]);
    }
}

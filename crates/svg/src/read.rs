//! Reading shapes: SVG files through usvg, and JSON point lists.

use shapemorph::kurbo::{self, BezPath, PathEl, Point, Shape as _};
use shapemorph::{polygon_path, Contour, ContourError, FillRule, Shape, ShapeError};
use usvg::tiny_skia_path::PathSegment;

use crate::error::InputError;
use crate::output::{Color, Viewport};
use crate::paint::{Fill, LineCap, LineJoin, Paint, PaintColor, Stroke};

/// Accuracy of subpath perimeters, in input units (only used to rank open subpaths).
const LENGTH_ACCURACY: f64 = 1e-6;

/// What kind of file an input is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputKind {
    /// An SVG document.
    Svg,
    /// A JSON point list `[[x, y], ...]`.
    PointList,
}

/// One subpath found in an input, as a summary.
#[derive(Clone, Debug, PartialEq)]
pub struct Subpath {
    /// Index among the file's subpaths, in document order, from 0.
    pub index: usize,
    /// Whether it is closed (a `Z`, or a filled shape, which SVG closes implicitly).
    pub closed: bool,
    /// Unsigned enclosed area in user units (0 for open subpaths).
    pub area: f64,
    /// Length in user units.
    pub length: f64,
}

/// A shape read from a file, in the file's user space (transforms applied, y-down as in the
/// file): every subpath, the fill rule, and which subpath is the largest (what `--largest`
/// keeps).
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    /// Every subpath that draws, in document order, with whether it is closed.
    pub subpaths: Vec<(BezPath, bool)>,
    /// The point lists they came from, for point-list inputs (one per subpath).
    pub points: Option<Vec<Vec<Point>>>,
    /// The fill rule (of the first filled element in an SVG; non-zero for point lists).
    pub fill_rule: FillRule,
    /// The colour of the first filled element, when it is a solid colour (`None` for point
    /// lists, and for gradients and patterns).
    pub fill: Option<Color>,
    /// The element each subpath was drawn by (one per subpath): its index among the
    /// document's drawn elements, in document order, into [`Input::paints`] (all 0 for point
    /// lists).
    pub elements: Vec<usize>,
    /// The paint of each drawn element (empty for point lists). A gradient, pattern or other
    /// paint server is given the preview colour (see [`Input::paint_notes`]).
    pub paints: Vec<Paint>,
    /// One line for each element whose paint could not be kept as given (a gradient, a
    /// pattern, `url(#...)`): which element, and that it is drawn in the preview colour.
    pub paint_notes: Vec<String>,
    /// The document's own frame: its root `viewBox` (or `0 0 width height` without one),
    /// with its width and height where the root gives them; `None` for point lists and for
    /// documents that give neither.
    pub viewport: Option<Viewport>,
    /// Whether the largest subpath ([`Input::path`]) is closed.
    pub closed: bool,
    /// Summary of the largest subpath ([`Input::path`]; `taken.index` is its index in
    /// `subpaths`).
    pub taken: Subpath,
    /// Every other subpath, in document order.
    pub left_out: Vec<Subpath>,
    /// For SVG input, the element each subpath comes from, named for messages
    /// (`<path id="leaf">`, or `<rect> (element 4)` by the element's index in document
    /// order, from 0), where it could be traced; empty for point lists.
    pub element_names: Vec<Option<String>>,
}

/// Whether a contour error only says the subpath draws nothing worth morphing (a point, a
/// line back and forth), as opposed to a coordinate or size that is wrong.
fn is_degenerate(e: &ContourError) -> bool {
    matches!(
        e,
        ContourError::Empty | ContourError::ZeroLength | ContourError::TooFewPoints { .. }
    )
}

impl Input {
    fn contour_of(&self, k: usize) -> Result<Contour, ContourError> {
        let closed = self.subpaths[k].1;
        match &self.points {
            Some(p) => Contour::from_points(&p[k], closed),
            None => Contour::from_bezpath_as(&self.subpaths[k].0, closed),
        }
    }

    /// Every subpath as a shape of several contours with the input's fill rule. Degenerate
    /// subpaths (a point, or too few distinct points; see [`Input::dropped`]) are left out;
    /// when every subpath is degenerate, the first one's error is returned. Any other invalid
    /// subpath is an error naming its index.
    ///
    /// ```
    /// let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">
    ///   <path fill-rule="evenodd" d="M0 0H100V100H0Z M25 25H75V75H25Z"/>
    /// </svg>"#;
    /// let input = shapemorph_svg::read_svg(svg.as_bytes()).unwrap();
    /// let shape = input.shape().unwrap();
    /// assert_eq!(shape.len(), 2);
    /// assert!(shape.is_hole(1));
    /// assert_eq!(shape.fill_rule(), shapemorph::FillRule::EvenOdd);
    /// ```
    pub fn shape(&self) -> Result<Shape, InputError> {
        self.shape_and_dropped().map(|(shape, _)| shape)
    }

    /// [`Input::shape`] and [`Input::dropped`] at once (each subpath validated once).
    ///
    /// ```
    /// let text = "[[[0, 0], [4, 0], [0, 3]], [[1, 1], [1, 1], [1, 1]]]";
    /// let input = shapemorph_svg::read_point_list(text, true).unwrap();
    /// let (shape, dropped) = input.shape_and_dropped().unwrap();
    /// assert_eq!(shape.len(), 1);
    /// assert_eq!(dropped.len(), 1);
    /// assert_eq!(dropped[0].0, 1);
    /// ```
    pub fn shape_and_dropped(&self) -> Result<(Shape, Vec<(usize, ContourError)>), InputError> {
        let mut contours = Vec::new();
        let mut dropped = Vec::new();
        for k in 0..self.subpaths.len() {
            match self.contour_of(k) {
                Ok(c) => contours.push(c),
                Err(e) if is_degenerate(&e) => dropped.push((k, e)),
                Err(error) => {
                    return Err(self.subpath_error(k, error, |index, error| {
                        InputError::Shape(ShapeError::Contour { index, error })
                    }))
                }
            }
        }
        if contours.is_empty() {
            return Err(match dropped.into_iter().next() {
                Some((k, error)) => self.subpath_error(k, error, |_, e| InputError::Contour(e)),
                None => InputError::Contour(ContourError::Empty),
            });
        }
        let shape =
            Shape::from_contours_with_rule(contours, self.fill_rule).map_err(InputError::Shape)?;
        Ok((shape, dropped))
    }

    /// The name of the SVG element subpath `k` comes from (see [`Input::element_names`]).
    ///
    /// ```
    /// let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"><rect width="9" height="9"/><path id="leaf" d="M0 0L5 0L0 5Z"/></svg>"#;
    /// let input = shapemorph_svg::read_svg(svg.as_bytes()).unwrap();
    /// assert_eq!(input.element(0), Some("<rect> (element 1)"));
    /// assert_eq!(input.element(1), Some("<path id=\"leaf\">"));
    /// ```
    #[must_use]
    pub fn element(&self, k: usize) -> Option<&str> {
        self.element_names.get(k).and_then(Option::as_deref)
    }

    /// Why subpath `k` is not a usable contour: naming its element when known, else as
    /// `unnamed` words it.
    fn subpath_error(
        &self,
        k: usize,
        error: ContourError,
        unnamed: impl FnOnce(usize, ContourError) -> InputError,
    ) -> InputError {
        match self.element(k) {
            Some(element) => InputError::Element {
                element: element.to_owned(),
                subpath: k,
                error,
            },
            None => unnamed(k, error),
        }
    }

    /// ` in <element>` for subpath `k`, when known.
    fn in_element(&self, k: usize) -> String {
        self.element(k)
            .map_or(String::new(), |e| format!(" in {e}"))
    }

    /// The element (index into [`Input::paints`]) of each contour of [`Input::shape`], in
    /// order (or of the one contour [`Input::contour`] gives, when `largest`).
    ///
    /// ```
    /// let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">
    ///   <path fill="red" d="M0 0H10V10H0Z"/>
    ///   <path fill="none" stroke="blue" stroke-width="2" d="M20 20L80 80"/>
    /// </svg>"#;
    /// let input = shapemorph_svg::read_svg(svg.as_bytes()).unwrap();
    /// assert_eq!(input.contour_elements(false), vec![0, 1]);
    /// let line = &input.paints[1];
    /// assert!(line.fill.is_none());
    /// assert_eq!(line.stroke.as_ref().unwrap().width, 2.0);
    /// ```
    #[must_use]
    pub fn contour_elements(&self, largest: bool) -> Vec<usize> {
        let element = |k: usize| self.elements.get(k).copied().unwrap_or(0);
        if largest {
            return vec![element(self.taken.index)];
        }
        let dropped = self.dropped();
        (0..self.subpaths.len())
            .filter(|k| !dropped.iter().any(|(d, _)| d == k))
            .map(element)
            .collect()
    }

    /// The degenerate subpaths [`Input::shape`] leaves out, by index, with why.
    #[must_use]
    pub fn dropped(&self) -> Vec<(usize, ContourError)> {
        (0..self.subpaths.len())
            .filter_map(|k| match self.contour_of(k) {
                Err(e) if is_degenerate(&e) => Some((k, e)),
                _ => None,
            })
            .collect()
    }

    /// A one-line note on the degenerate subpaths left out of [`Input::shape`], if any.
    #[must_use]
    pub fn dropped_note(&self) -> Option<String> {
        self.note_on(&self.dropped())
    }

    /// The note of [`Input::dropped_note`] on `d`, the dropped subpaths.
    #[must_use]
    pub fn note_on(&self, d: &[(usize, ContourError)]) -> Option<String> {
        if d.is_empty() {
            return None;
        }
        let what: Vec<String> = d
            .iter()
            .map(|(k, e)| format!("#{k}{}: {e}", self.in_element(*k)))
            .collect();
        Some(format!(
            "left out {} degenerate subpath{} of {} ({})",
            d.len(),
            if d.len() == 1 { "" } else { "s" },
            self.subpaths.len(),
            what.join("; ")
        ))
    }

    /// The largest subpath as a validated contour (what `--largest` morphs).
    pub fn contour(&self) -> Result<Contour, InputError> {
        Ok(self.contour_of(self.taken.index)?)
    }

    /// The largest subpath: the closed one of largest area, or when none is closed the
    /// longest open one (ties: the earlier). It is `subpaths[taken.index]`, not a copy.
    ///
    /// ```
    /// let text = "[[[0, 0], [1, 0], [0, 1]], [[0, 0], [4, 0], [0, 3]]]";
    /// let input = shapemorph_svg::read_point_list(text, true).unwrap();
    /// assert_eq!(input.taken.index, 1);
    /// assert_eq!(shapemorph::kurbo::Shape::bounding_box(input.path()).x1, 4.0);
    /// ```
    #[must_use]
    pub fn path(&self) -> &BezPath {
        &self.subpaths[self.taken.index].0
    }

    /// How many subpaths the input had in all.
    #[must_use]
    pub fn subpath_count(&self) -> usize {
        self.subpaths.len()
    }

    /// Every subpath as one path.
    #[must_use]
    pub fn all_paths(&self) -> BezPath {
        let mut p = BezPath::new();
        for (s, _) in &self.subpaths {
            p.extend(s.iter());
        }
        p
    }

    /// A one-line note on what was left out, e.g. `left out 2 of 3 subpaths (areas 12.5,
    /// 3.25)`, or `None` when the input had one subpath.
    #[must_use]
    pub fn left_out_note(&self) -> Option<String> {
        if self.left_out.is_empty() {
            return None;
        }
        let what: Vec<String> = self
            .left_out
            .iter()
            .map(|s| {
                if s.closed {
                    format!(
                        "#{} area {}{}",
                        s.index,
                        crate::number::fmt_num(s.area, 3),
                        self.in_element(s.index)
                    )
                } else {
                    format!(
                        "#{} open, length {}{}",
                        s.index,
                        crate::number::fmt_num(s.length, 3),
                        self.in_element(s.index)
                    )
                }
            })
            .collect();
        Some(format!(
            "left out {} of {} subpaths ({}); took #{} ({}, {} {}){}",
            self.left_out.len(),
            self.subpath_count(),
            what.join(", "),
            self.taken.index,
            if self.taken.closed { "closed" } else { "open" },
            if self.taken.closed { "area" } else { "length" },
            crate::number::fmt_num(
                if self.taken.closed {
                    self.taken.area
                } else {
                    self.taken.length
                },
                3
            ),
            self.in_element(self.taken.index),
        ))
    }
}

/// Guesses the kind of a file from its first non-blank character: `<` for SVG, `[` for a
/// point list.
#[must_use]
pub fn sniff(data: &[u8]) -> Option<InputKind> {
    let data = data.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(data);
    match data.iter().find(|b| !b.is_ascii_whitespace()) {
        Some(b'<') => Some(InputKind::Svg),
        Some(b'[') => Some(InputKind::PointList),
        _ => None,
    }
}

/// Reads a shape of the given kind (or the sniffed one when `kind` is `None`). `open` makes a
/// point list an open polyline; it does not affect SVG input.
pub fn read_shape(data: &[u8], kind: Option<InputKind>, open: bool) -> Result<Input, InputError> {
    match kind.or_else(|| sniff(data)) {
        Some(InputKind::Svg) => read_svg(data),
        Some(InputKind::PointList) => {
            let text = utf8(data)?;
            read_point_list(text, !open)
        }
        None => Err(InputError::UnknownFormat),
    }
}

fn utf8(data: &[u8]) -> Result<&str, InputError> {
    std::str::from_utf8(data).map_err(|e| InputError::NotUtf8 {
        offset: e.valid_up_to(),
    })
}

/// Reads an SVG document with usvg (CSS, `use`, transforms and basic shapes resolved; arcs
/// become curves) and takes its outer outline: the closed subpath with the largest area, or
/// when none is closed the longest open one. Coordinates are in the root's user space (the
/// `viewBox` coordinates), y-down as in the file.
///
/// ```
/// let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="400" height="400" viewBox="0 0 200 200">
///   <g transform="translate(10 0)"><rect x="0" y="0" width="20" height="30"/></g>
///   <circle cx="150" cy="150" r="5"/>
/// </svg>"#;
/// let shape = shapemorph_svg::read_svg(svg.as_bytes()).unwrap();
/// assert_eq!(shape.taken.area, 600.0);
/// assert_eq!(shape.left_out.len(), 1);
/// use shapemorph::kurbo::Shape as _;
/// assert_eq!(shape.path().bounding_box().x0, 10.0);
/// ```
pub fn read_svg(data: &[u8]) -> Result<Input, InputError> {
    let text = utf8(data)?;
    check_arcs(text)?;
    let opts = usvg::Options::default();
    // Every shape element named, so that errors and notes can say which one.
    let marked = crate::elements::mark(text);
    let tree =
        usvg::Tree::from_str(&marked.text, &opts).map_err(|e| InputError::NotSvg(e.to_string()))?;
    let to_user = viewport_to_user(text, tree.size());
    let mut drawn = Drawn::default();
    collect_group(tree.root(), &to_user, &mut drawn);
    let names = crate::elements::origins(tree.root(), &marked.names, drawn.subpaths.len());
    // `currentColor` is resolved by usvg: read the document again with another page colour,
    // and the paints that change with it are `currentColor`.
    if text.contains("currentColor") {
        let sentinel = usvg::Options {
            style_sheet: Some("svg { color: #fe01fd }".to_owned()),
            ..usvg::Options::default()
        };
        if let Ok(other) = usvg::Tree::from_str(&marked.text, &sentinel) {
            let mut again = Drawn::default();
            collect_group(other.root(), &to_user, &mut again);
            if again.paints.len() == drawn.paints.len() {
                for (p, q) in drawn.paints.iter_mut().zip(&again.paints) {
                    current_color_where_differs(p, q);
                }
            }
        }
    }
    let (rule, color) = drawn.fill.unwrap_or_default();
    let mut input = match (choose(drawn.subpaths, None, rule), marked.bad_data) {
        // Path data is drawn up to its first error: one that leaves nothing explains why.
        (Err(InputError::NoShape), Some((element, message))) => {
            return Err(InputError::PathData { element, message })
        }
        (r, _) => r?,
    };
    input.fill = color;
    input.elements = drawn.elements;
    input.element_names = names;
    input.paints = drawn.paints;
    if drawn.servers {
        input.paint_notes = paint_server_notes(text);
    }
    input.viewport = root_viewport(text, tree.size());
    Ok(input)
}

/// Marks as `currentColor` the colours of `p` that differ in `q`, the same element read with
/// another page colour.
fn current_color_where_differs(p: &mut Paint, q: &Paint) {
    if let (Some(a), Some(b)) = (p.fill.as_mut(), q.fill.as_ref()) {
        if a.color != b.color {
            a.color = PaintColor::CurrentColor;
        }
    }
    if let (Some(a), Some(b)) = (p.stroke.as_mut(), q.stroke.as_ref()) {
        if a.color != b.color {
            a.color = PaintColor::CurrentColor;
        }
    }
}

/// What the drawn elements of a document give: their subpaths, each subpath's element, each
/// element's paint, the first fill's rule and colour, and whether a paint server was met.
#[derive(Default)]
struct Drawn {
    subpaths: Vec<(BezPath, bool)>,
    elements: Vec<usize>,
    paints: Vec<Paint>,
    fill: Option<(FillRule, Option<Color>)>,
    servers: bool,
}

fn choose(
    subpaths: Vec<(BezPath, bool)>,
    points: Option<Vec<Vec<Point>>>,
    fill_rule: FillRule,
) -> Result<Input, InputError> {
    let infos: Vec<Subpath> = subpaths
        .iter()
        .enumerate()
        .map(|(index, (p, closed))| Subpath {
            index,
            closed: *closed,
            area: if *closed { closed_area(p).abs() } else { 0.0 },
            length: p.perimeter(LENGTH_ACCURACY),
        })
        .collect();
    // The largest closed area wins; without closed subpaths the longest open one. Ties: the
    // earlier subpath.
    let mut best: Option<usize> = None;
    for (i, s) in infos.iter().enumerate() {
        let better = match best {
            None => true,
            Some(b) => {
                let cur = &infos[b];
                match (s.closed, cur.closed) {
                    (true, false) => true,
                    (false, true) => false,
                    (true, true) => s.area > cur.area,
                    (false, false) => s.length > cur.length,
                }
            }
        };
        if better {
            best = Some(i);
        }
    }
    let Some(b) = best else {
        return Err(InputError::NoShape);
    };
    let closed = subpaths[b].1;
    let taken = infos[b].clone();
    let left_out = infos.into_iter().filter(|s| s.index != b).collect();
    let elements = vec![0; subpaths.len()];
    Ok(Input {
        subpaths,
        points,
        fill_rule,
        fill: None,
        elements,
        paints: Vec::new(),
        paint_notes: Vec::new(),
        viewport: None,
        closed,
        taken,
        left_out,
        element_names: Vec::new(),
    })
}

/// The largest arc radius accepted in path data. usvg turns an arc into cubics within a fixed
/// tolerance, so the count grows with the square root of the radius: a large arc of radius
/// 1e9 is already about half a million pieces (more than a contour may have), one of 2e62
/// would take more memory than any machine has (found by fuzzing).
pub const MAX_ARC_RADIUS: f64 = 1e9;

/// Refuses path data with an arc whose radius (as written, or half its chord, to which SVG
/// scales radii that are too small) is over [`MAX_ARC_RADIUS`] (a document that does not
/// parse is left for usvg to report).
fn check_arcs(text: &str) -> Result<(), InputError> {
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    let Ok(doc) = roxmltree::Document::parse_with_options(text, opts) else {
        return Ok(());
    };
    for (element, node) in doc.descendants().filter(|n| n.is_element()).enumerate() {
        check_stroke_width(node, element)?;
        let Some(d) = node.attribute("d") else {
            continue;
        };
        // The current point, for the chord of each arc: SVG scales radii that are too small
        // up to half the chord, so a far end point makes a huge arc too.
        let (mut cur, mut start) = ((0.0f64, 0.0f64), (0.0f64, 0.0f64));
        for seg in svgtypes::PathParser::from(d) {
            let Ok(seg) = seg else { break };
            use svgtypes::PathSegment as S;
            let to = |abs: bool, x: f64, y: f64, cur: (f64, f64)| {
                if abs {
                    (x, y)
                } else {
                    (cur.0 + x, cur.1 + y)
                }
            };
            let end = match seg {
                S::MoveTo { abs, x, y } => {
                    start = to(abs, x, y, cur);
                    start
                }
                S::LineTo { abs, x, y }
                | S::CurveTo { abs, x, y, .. }
                | S::SmoothCurveTo { abs, x, y, .. }
                | S::Quadratic { abs, x, y, .. }
                | S::SmoothQuadratic { abs, x, y }
                | S::EllipticalArc { abs, x, y, .. } => to(abs, x, y, cur),
                S::HorizontalLineTo { abs, x } => (if abs { x } else { cur.0 + x }, cur.1),
                S::VerticalLineTo { abs, y } => (cur.0, if abs { y } else { cur.1 + y }),
                S::ClosePath { .. } => start,
            };
            if let S::EllipticalArc { rx, ry, .. } = seg {
                let chord = (end.0 - cur.0).hypot(end.1 - cur.1);
                let radius = rx.abs().max(ry.abs()).max(chord / 2.0);
                if radius > MAX_ARC_RADIUS || radius.is_nan() {
                    return Err(InputError::ArcTooLarge {
                        element: node.tag_name().name().to_owned(),
                        index: element,
                        radius,
                    });
                }
            }
            cur = end;
        }
    }
    Ok(())
}

/// Refuses a `stroke-width` (attribute or `style` declaration) that is negative or not a
/// finite number: usvg would draw such an element with some other width, unsaid.
fn check_stroke_width(node: roxmltree::Node, index: usize) -> Result<(), InputError> {
    let Some(v) = presentation(node, "stroke-width") else {
        return Ok(());
    };
    let bad = match v.parse::<svgtypes::Length>() {
        Ok(l) => !l.number.is_finite() || l.number < 0.0,
        // Not a length: usvg ignores it, unless it spells a non-finite number.
        Err(_) => {
            let low = v.to_ascii_lowercase();
            low.contains("nan") || low.contains("inf")
        }
    };
    if bad {
        return Err(InputError::StrokeWidth {
            element: element_name(node, index),
            value: v.to_owned(),
        });
    }
    Ok(())
}

/// Signed area of a subpath, closing it with a line when its end is not its start.
fn closed_area(p: &BezPath) -> f64 {
    // As `area()` of the path with a `ClosePath` pushed (the same sum in the same order),
    // without copying the path.
    let els = p.elements();
    let close = (!matches!(els.last(), Some(PathEl::ClosePath))).then_some(PathEl::ClosePath);
    kurbo::segments(els.iter().copied().chain(close))
        .map(|s| kurbo::ParamCurveArea::signed_area(&s))
        .sum()
}

/// An affine map `[a, b, c, d, e, f]`: `x' = a x + c y + e`, `y' = b x + d y + f`.
type Affine = kurbo::Affine;

fn collect_group(g: &usvg::Group, to_user: &Affine, out: &mut Drawn) {
    for node in g.children() {
        match node {
            usvg::Node::Group(child) => collect_group(child, to_user, out),
            usvg::Node::Path(p) => {
                if !p.is_visible() {
                    continue;
                }
                let ts = p.abs_transform();
                let m = *to_user
                    * Affine::new([
                        clean(ts.sx),
                        clean(ts.ky),
                        clean(ts.kx),
                        clean(ts.sy),
                        clean(ts.tx),
                        clean(ts.ty),
                    ]);
                let filled = p.fill().is_some();
                if let Some(f) = p.fill() {
                    out.fill.get_or_insert_with(|| {
                        let color = match f.paint() {
                            usvg::Paint::Color(c) => Some(Color {
                                red: c.red,
                                green: c.green,
                                blue: c.blue,
                                alpha: (f.opacity().get().clamp(0.0, 1.0) * 255.0).round() as u8,
                            }),
                            _ => None,
                        };
                        (fill_rule(f.rule()), color)
                    });
                }
                let element = out.paints.len();
                let (paint, server) = paint_of(p, m);
                out.paints.push(paint);
                out.servers |= server;
                let before = out.subpaths.len();
                split_subpaths(p.data(), m, filled, &mut out.subpaths);
                out.elements
                    .extend(std::iter::repeat_n(element, out.subpaths.len() - before));
            }
            // Images and text carry no outline.
            _ => {}
        }
    }
}

fn fill_rule(r: usvg::FillRule) -> FillRule {
    match r {
        usvg::FillRule::EvenOdd => FillRule::EvenOdd,
        usvg::FillRule::NonZero => FillRule::NonZero,
    }
}

/// The preview fill colour, for paints that are not a solid colour.
pub(crate) const PREVIEW_FILL: Color = Color {
    red: 0x4f,
    green: 0x7c,
    blue: 0xc9,
    alpha: 255,
};

/// The preview stroke colour, for paints that are not a solid colour.
pub(crate) const PREVIEW_STROKE: Color = Color {
    red: 0x1d,
    green: 0x35,
    blue: 0x57,
    alpha: 255,
};

/// A usvg paint as a colour (`fallback` for a paint server), and whether it was a server.
fn color_of(p: &usvg::Paint, fallback: Color) -> (PaintColor, bool) {
    match p {
        usvg::Paint::Color(c) => (
            PaintColor::Rgb(Color {
                red: c.red,
                green: c.green,
                blue: c.blue,
                alpha: 255,
            }),
            false,
        ),
        _ => (PaintColor::Rgb(fallback), true),
    }
}

/// The paint of a drawn element whose points are mapped by `m` (its stroke's lengths scaled
/// as `m` scales areas), and whether it had a paint server.
fn paint_of(p: &usvg::Path, m: Affine) -> (Paint, bool) {
    let mut server = false;
    let fill = p.fill().map(|f| {
        let (color, s) = color_of(f.paint(), PREVIEW_FILL);
        server |= s;
        Fill {
            color,
            opacity: f64::from(f.opacity().get()),
            rule: fill_rule(f.rule()),
        }
    });
    let scale = m.determinant().abs().sqrt();
    let scale = if scale.is_finite() { scale } else { 1.0 };
    let stroke = p.stroke().map(|s| {
        let (color, sv) = color_of(s.paint(), PREVIEW_STROKE);
        server |= sv;
        let len = |v: f32| clean(v) * scale;
        Stroke {
            color,
            opacity: f64::from(s.opacity().get()),
            width: len(s.width().get()),
            cap: match s.linecap() {
                usvg::LineCap::Butt => LineCap::Butt,
                usvg::LineCap::Round => LineCap::Round,
                usvg::LineCap::Square => LineCap::Square,
            },
            join: match s.linejoin() {
                usvg::LineJoin::Miter => LineJoin::Miter,
                usvg::LineJoin::MiterClip => LineJoin::MiterClip,
                usvg::LineJoin::Round => LineJoin::Round,
                usvg::LineJoin::Bevel => LineJoin::Bevel,
            },
            miter_limit: clean(s.miterlimit().get()),
            dasharray: s
                .dasharray()
                .map(|d| d.iter().map(|v| len(*v)).collect())
                .unwrap_or_default(),
            dashoffset: len(s.dashoffset()),
        }
    });
    (Paint { fill, stroke }, server)
}

/// `<path id="x"> (element 3)`: an element as the messages name it (its index among the
/// document's elements, in document order from 0).
fn element_name(node: roxmltree::Node, index: usize) -> String {
    match node.attribute("id") {
        Some(id) => format!(
            "<{} id=\"{}\"> (element {index})",
            node.tag_name().name(),
            crate::xml_escape(id)
        ),
        None => format!("<{}> (element {index})", node.tag_name().name()),
    }
}

/// The value of presentation attribute `name` on `node`: its `style` declaration, else the
/// attribute.
fn presentation<'a>(node: roxmltree::Node<'a, 'a>, name: &str) -> Option<&'a str> {
    let from_style = node.attribute("style").and_then(|style| {
        style.split(';').rev().find_map(|decl| {
            let (k, v) = decl.split_once(':')?;
            (k.trim() == name).then(|| v.trim())
        })
    });
    from_style.or_else(|| node.attribute(name).map(str::trim))
}

fn parse_xml(text: &str) -> Option<roxmltree::Document<'_>> {
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    roxmltree::Document::parse_with_options(text, opts).ok()
}

/// One note for each element whose fill or stroke is a `url(...)` paint (a gradient, a
/// pattern, another paint server), which the outputs draw in the preview colour.
fn paint_server_notes(text: &str) -> Vec<String> {
    let Some(doc) = parse_xml(text) else {
        return Vec::new();
    };
    let mut notes = Vec::new();
    for (index, node) in doc.descendants().filter(|n| n.is_element()).enumerate() {
        for (name, preview) in [("fill", PREVIEW_FILL), ("stroke", PREVIEW_STROKE)] {
            if let Some(v) = presentation(node, name) {
                if v.starts_with("url(") {
                    notes.push(format!(
                        "{}: {name} {v} is a gradient, pattern or other paint server, drawn in the preview colour {preview}",
                        element_name(node, index)
                    ));
                }
            }
        }
    }
    notes
}

/// The root's frame: its `viewBox`, or `0 0 width height` without one, and its width and
/// height (as usvg resolves them to pixels) where the root gives them.
fn root_viewport(text: &str, size: usvg::Size) -> Option<Viewport> {
    let doc = parse_xml(text)?;
    let root = doc.root_element();
    let (w, h) = (f64::from(size.width()), f64::from(size.height()));
    let given = |name: &str, v: f64| root.attribute(name).map(|_| v);
    let (width, height) = (given("width", w), given("height", h));
    let view_box = match root_view_box(text) {
        Some((vb, _, _)) => kurbo::Rect::new(vb[0], vb[1], vb[0] + vb[2], vb[1] + vb[3]),
        None if width.is_some() && height.is_some() => kurbo::Rect::new(0.0, 0.0, w, h),
        None => return None,
    };
    (view_box.is_finite() && view_box.width() > 0.0 && view_box.height() > 0.0).then_some(
        Viewport {
            view_box,
            width,
            height,
        },
    )
}

/// An f32 as the f64 with the same shortest decimal form (`0.1f32` becomes `0.1`), so that
/// coordinates written as decimals in the file come back as written.
fn clean(x: f32) -> f64 {
    x.to_string().parse::<f64>().unwrap_or(f64::from(x))
}

fn pt(p: usvg::tiny_skia_path::Point, m: Affine) -> Point {
    let q = Point::new(clean(p.x), clean(p.y));
    if m == Affine::IDENTITY {
        q
    } else {
        m * q
    }
}

pub(crate) fn split_subpaths(
    data: &usvg::tiny_skia_path::Path,
    m: Affine,
    filled: bool,
    out: &mut Vec<(BezPath, bool)>,
) {
    let mut cur = BezPath::new();
    let mut drawn = false;
    let mut flush = |cur: &mut BezPath, drawn: &mut bool, closed: bool| {
        if *drawn {
            let mut p = std::mem::take(cur);
            let closed = closed || filled;
            if closed && !matches!(p.elements().last(), Some(PathEl::ClosePath)) {
                p.close_path();
            }
            out.push((p, closed));
        } else {
            cur.truncate(0);
        }
        *drawn = false;
    };
    for seg in data.segments() {
        match seg {
            PathSegment::MoveTo(p) => {
                flush(&mut cur, &mut drawn, false);
                cur.move_to(pt(p, m));
            }
            PathSegment::LineTo(p) => {
                cur.line_to(pt(p, m));
                drawn = true;
            }
            PathSegment::QuadTo(a, b) => {
                cur.quad_to(pt(a, m), pt(b, m));
                drawn = true;
            }
            PathSegment::CubicTo(a, b, c) => {
                cur.curve_to(pt(a, m), pt(b, m), pt(c, m));
                drawn = true;
            }
            PathSegment::Close => {
                cur.close_path();
                flush(&mut cur, &mut drawn, true);
            }
        }
    }
    flush(&mut cur, &mut drawn, false);
}

/// The inverse of the root `viewBox` mapping usvg applies (viewport pixels to the root's
/// user space), so that points come back in the coordinates the file was written in.
fn viewport_to_user(text: &str, size: usvg::Size) -> Affine {
    let Some((vb, align, slice)) = root_view_box(text) else {
        return Affine::IDENTITY;
    };
    let (w, h) = (f64::from(size.width()), f64::from(size.height()));
    let (sx, sy) = (w / vb[2], h / vb[3]);
    let (sx, sy) = match align {
        None => (sx, sy),
        Some(_) => {
            let s = if slice { sx.max(sy) } else { sx.min(sy) };
            (s, s)
        }
    };
    let x = -vb[0] * sx;
    let y = -vb[1] * sy;
    let rw = w - vb[2] * sx;
    let rh = h - vb[3] * sy;
    let (ax, ay) = align.unwrap_or((0, 0));
    let tx = x + rw * f64::from(ax) / 2.0;
    let ty = y + rh * f64::from(ay) / 2.0;
    let forward = Affine::new([sx, 0.0, 0.0, sy, tx, ty]);
    if forward.determinant().abs() > 0.0 && forward.is_finite() {
        forward.inverse()
    } else {
        Affine::IDENTITY
    }
}

/// A root `viewBox` `[x, y, w, h]`, its alignment (`None` for `preserveAspectRatio="none"`,
/// else (0|1|2, 0|1|2) for min/mid/max) and whether it slices.
type RootViewBox = ([f64; 4], Option<(u8, u8)>, bool);

/// The root element's view box, when it has a valid one.
fn root_view_box(text: &str) -> Option<RootViewBox> {
    let opts = usvg::roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let doc = usvg::roxmltree::Document::parse_with_options(text, opts).ok()?;
    let root = doc.root_element();
    let vb: Vec<f64> = root
        .attribute("viewBox")?
        .split(|c: char| c.is_ascii_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
        .map(|s| s.parse::<f64>())
        .collect::<Result<_, _>>()
        .ok()?;
    if vb.len() != 4 || !(vb[2] > 0.0 && vb[3] > 0.0) || vb.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut align = Some((1, 1));
    let mut slice = false;
    if let Some(par) = root.attribute("preserveAspectRatio") {
        for tok in par.split_ascii_whitespace() {
            match tok {
                "none" => align = None,
                "slice" => slice = true,
                "meet" | "defer" => {}
                t if t.len() == 8 => {
                    let part = |s: &str| match s {
                        "Min" => Some(0),
                        "Mid" => Some(1),
                        "Max" => Some(2),
                        _ => None,
                    };
                    if let (Some(ax), Some(ay)) = (part(&t[1..4]), part(&t[5..8])) {
                        align = Some((ax, ay));
                    }
                }
                _ => {}
            }
        }
    }
    Some(([vb[0], vb[1], vb[2], vb[3]], align, slice))
}

/// Reads a JSON point list: `[[x, y], ...]` is one contour, `[[[x, y], ...], ...]` a shape of
/// several; closed polygons when `closed`, else open polylines. `NaN` and `Infinity` tokens
/// (which JSON does not allow but some tools write) are reported as non-finite coordinates of
/// their point.
///
/// ```
/// let shape = shapemorph_svg::read_point_list("[[0, 0], [4, 0], [4, 3]]", true).unwrap();
/// assert_eq!(shape.taken.area, 6.0);
/// let err = shapemorph_svg::read_point_list("[[0, 0], [NaN, 0], [4, 3]]", true).unwrap_err();
/// assert_eq!(err.to_string(), "point list, point 1: the x coordinate is `NaN`, not a finite number");
/// let two = shapemorph_svg::read_point_list("[[[0, 0], [9, 0], [0, 9]], [[1, 1], [1, 3], [3, 1]]]", true).unwrap();
/// assert_eq!(two.shape().unwrap().len(), 2);
/// let mixed = shapemorph_svg::read_point_list("[[[0, 0], [9, 0], [0, 9]], [1, 1]]", true).unwrap_err();
/// assert!(mixed.to_string().contains("contour 1"), "{mixed}");
/// ```
pub fn read_point_list(text: &str, closed: bool) -> Result<Input, InputError> {
    let lists = PointParser::new(text).parse()?;
    let subpaths: Vec<(BezPath, bool)> = lists
        .iter()
        .map(|p| (polygon_path(p, closed), closed))
        .collect();
    choose(subpaths, Some(lists), FillRule::NonZero)
}

/// Whether `tok` is a number by JSON's grammar: `-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?`.
fn is_json_number(tok: &str) -> bool {
    scan_json_number(tok.as_bytes()).map(|(len, _)| len) == Some(tok.len())
}

/// Exact powers of ten as doubles: `10^k` for `k <= 22` is exact (`5^22 < 2^53`).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The length of the number by JSON's grammar at the start of `b`, read greedily (the
/// longest match), or `None` where `b` does not start with one or a fraction or exponent is
/// left without digits; and, where it is exact without std's parse, the number's value.
///
/// The digits are gathered as an integer `w` with a decimal exponent `e` on the way. Where
/// `w <= 2^53` and `|e| <= 22`, both `w` and `10^|e|` are exact doubles, so `w * 10^e` (or
/// `w / 10^-e`) is one correctly rounded operation: the correctly rounded value (Clinger's
/// fast path, as std's parse takes it too). Otherwise the value is `None` and the caller
/// parses the token with std. Coordinates of a few decimals, the usual kind, take the fast
/// path.
fn scan_json_number(b: &[u8]) -> Option<(usize, Option<f64>)> {
    let negative = b.first() == Some(&b'-');
    let mut i = usize::from(negative);
    // The digits as an integer while they fit (19 digits, leading zeros included), and how
    // many there were.
    let mut w: u64 = 0;
    let mut digits = 0usize;
    match b.get(i) {
        Some(b'0') => {
            i += 1;
            digits = 1;
        }
        Some(b'1'..=b'9') => gather_digits(b, &mut i, &mut w, &mut digits),
        _ => return None,
    }
    let mut exp: i64 = 0;
    if b.get(i) == Some(&b'.') {
        i += 1;
        let start = i;
        gather_digits(b, &mut i, &mut w, &mut digits);
        if i == start {
            return None;
        }
        exp -= (i - start) as i64;
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        i += 1;
        let negative_exp = b.get(i) == Some(&b'-');
        if matches!(b.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        let start = i;
        let mut e: i64 = 0;
        while let Some(&c) = b.get(i) {
            if !c.is_ascii_digit() {
                break;
            }
            // Saturated: an exponent this large is far outside the fast path anyway.
            e = (e * 10 + i64::from(c - b'0')).min(1 << 40);
            i += 1;
        }
        if i == start {
            return None;
        }
        exp += if negative_exp { -e } else { e };
    }
    let fast = (digits <= 19 && w <= 1 << 53 && (-22..=22).contains(&exp)).then(|| {
        let m = w as f64;
        let v = if exp >= 0 {
            m * POW10[exp as usize]
        } else {
            m / POW10[(-exp) as usize]
        };
        if negative {
            -v
        } else {
            v
        }
    });
    Some((i, fast))
}

/// Steps `i` over the digits there, gathering them into `w` while 19 fit and counting them
/// all in `digits`.
#[inline(always)]
fn gather_digits(b: &[u8], i: &mut usize, w: &mut u64, digits: &mut usize) {
    // Eight bytes at a time while their digits still fit in the 19 gathered (`w < 10^11`,
    // so `w * 10^8 + 99_999_999 < 10^19`): the run's leading digits among them, as one
    // integer; a byte that is not a digit ends the run.
    while *digits <= 11 {
        let Some(chunk) = b.get(*i..*i + 8) else {
            break;
        };
        let mut bytes = [0u8; 8];
        bytes.copy_from_slice(chunk);
        let (k, value) = leading_digits(u64::from_le_bytes(bytes));
        *w = *w * POW10_INT[k] + value;
        *digits += k;
        *i += k;
        if k < 8 {
            return;
        }
    }
    while let Some(&c) = b.get(*i) {
        if !c.is_ascii_digit() {
            break;
        }
        if *digits < 19 {
            *w = *w * 10 + u64::from(c - b'0');
        }
        *digits += 1;
        *i += 1;
    }
}

/// `10^k` for `k <= 8`.
const POW10_INT: [u64; 9] = [
    1,
    10,
    100,
    1_000,
    10_000,
    100_000,
    1_000_000,
    10_000_000,
    100_000_000,
];

/// How many of the eight bytes `v` (the first in its lowest byte) are ASCII digits before
/// the first that is not, and their value as a decimal integer.
///
/// A byte `c` is a digit exactly when neither `c - 0x30` nor `c + 0x46` sets its high bit;
/// a borrow or a carry between bytes only starts at a byte that is not a digit and only
/// reaches later ones, so the lowest flagged byte is the first non-digit. The digits are
/// then moved to the top of the word (zeros, leading, below them) and combined in pairs,
/// fours and eights by three multiplications.
#[inline(always)]
fn leading_digits(v: u64) -> (usize, u64) {
    let values = v.wrapping_sub(0x3030_3030_3030_3030);
    let flags = (v.wrapping_add(0x4646_4646_4646_4646) | values) & 0x8080_8080_8080_8080;
    let k = (flags.trailing_zeros() / 8) as usize;
    if k == 0 {
        return (0, 0);
    }
    let d = (values << (8 * (8 - k) as u32)) & 0x0F0F_0F0F_0F0F_0F0F;
    // Each step: the higher byte (lane) plus ten (hundred, ten thousand) times the lower.
    let d = (d.wrapping_mul(10 << 8 | 1) >> 8) & 0x00FF_00FF_00FF_00FF;
    let d = (d.wrapping_mul(100 << 16 | 1) >> 16) & 0x0000_FFFF_0000_FFFF;
    let d = d.wrapping_mul(10_000 << 32 | 1) >> 32;
    (k, d)
}

/// Whether `c` may be part of a number token (the readers take the longest run of these).
fn number_byte(c: u8) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, b'-' | b'+' | b'.')
}

struct PointParser<'a> {
    text: &'a str,
    pos: usize,
    /// The contour being read, in a list of several.
    contour: Option<usize>,
}

impl<'a> PointParser<'a> {
    fn new(text: &'a str) -> Self {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        PointParser {
            text,
            pos: 0,
            contour: None,
        }
    }

    fn line_col(&self, pos: usize) -> (usize, usize) {
        let before = &self.text[..pos.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before
            .rfind('\n')
            .map_or(before.chars().count(), |k| before[k + 1..].chars().count())
            + 1;
        (line, column)
    }

    fn err(&self, point: Option<usize>, message: impl Into<String>) -> InputError {
        self.err_at(self.pos, point, message)
    }

    fn err_at(&self, pos: usize, point: Option<usize>, message: impl Into<String>) -> InputError {
        let (line, column) = self.line_col(pos);
        InputError::PointList {
            contour: self.contour,
            point,
            line,
            column,
            message: message.into(),
        }
    }

    fn skip_ws(&mut self) {
        // Most often there is none.
        if !matches!(
            self.text.as_bytes().get(self.pos),
            Some(b' ' | b'\t' | b'\n' | b'\r')
        ) {
            return;
        }
        let rest = &self.text[self.pos..];
        let trimmed = rest.trim_start_matches([' ', '\t', '\n', '\r']);
        self.pos += rest.len() - trimmed.len();
    }

    fn peek(&self) -> Option<char> {
        self.text[self.pos..].chars().next()
    }

    /// A short description of what starts at the cursor, for messages.
    fn found(&self) -> String {
        match self.peek() {
            None => "the end of the text".into(),
            Some(_) => {
                let tok: String = self.text[self.pos..]
                    .chars()
                    .take(12)
                    .take_while(|c| *c != '\n')
                    .collect();
                format!("`{tok}`")
            }
        }
    }

    /// One list of points per contour: `[[x, y], ...]` is one contour, `[[[x, y], ...], ...]`
    /// several.
    fn parse(mut self) -> Result<Vec<Vec<Point>>, InputError> {
        self.skip_ws();
        if self.peek() != Some('[') {
            return Err(self.err(
                None,
                format!(
                    "expected a JSON array of points `[[x, y], ...]` or of contours `[[[x, y], ...], ...]`, found {}",
                    self.found()
                ),
            ));
        }
        // Look two brackets deep: `[[[` starts a list of contours.
        let rest = self.text[self.pos + 1..].trim_start_matches([' ', '\t', '\n', '\r']);
        let several = rest.starts_with('[')
            && rest[1..]
                .trim_start_matches([' ', '\t', '\n', '\r'])
                .starts_with('[');
        let lists = if several {
            self.pos += 1;
            let lists = self.items("after the contour", |_| None, |p, k| {
                p.contour = Some(k);
                if p.peek() != Some('[') {
                    return Err(p.err(
                        None,
                        format!("expected a contour `[[x, y], ...]`, found {}", p.found()),
                    ));
                }
                let after = p.text[p.pos + 1..].trim_start_matches([' ', '\t', '\n', '\r']);
                if !after.starts_with('[') && !after.starts_with(']') {
                    return Err(p.err(
                        None,
                        format!(
                            "expected a contour `[[x, y], ...]` (a list of points), found a point or number {}; a list of contours holds only contours",
                            p.found()
                        ),
                    ));
                }
                p.points()
            })?;
            self.contour = None;
            lists
        } else {
            vec![self.points()?]
        };
        self.skip_ws();
        if self.pos < self.text.len() {
            return Err(self.err(
                None,
                format!("unexpected text after the point list: {}", self.found()),
            ));
        }
        if lists.iter().all(Vec::is_empty) {
            return Err(InputError::Contour(shapemorph::ContourError::Empty));
        }
        Ok(lists.into_iter().filter(|l| !l.is_empty()).collect())
    }

    /// `[[x, y], ...]` at the cursor.
    fn points(&mut self) -> Result<Vec<Point>, InputError> {
        if self.peek() != Some('[') {
            return Err(self.err(
                None,
                format!(
                    "expected a JSON array of points `[[x, y], ...]`, found {}",
                    self.found()
                ),
            ));
        }
        self.pos += 1;
        self.skip_ws();
        if self.peek() == Some(']') {
            self.pos += 1;
            return Ok(Vec::new());
        }
        self.items("after the point", Some, |p, k| p.point(k))
    }

    /// The items of a bracketed list whose `[` was just read, up to and past its `]`: `item`
    /// reads the `k`-th at the cursor; when neither `,` nor `]` follows one, the error says
    /// `expected ... {after}` and names the point `point(k)`.
    fn items<T>(
        &mut self,
        after: &str,
        point: impl Fn(usize) -> Option<usize>,
        mut item: impl FnMut(&mut Self, usize) -> Result<T, InputError>,
    ) -> Result<Vec<T>, InputError> {
        let mut out = Vec::new();
        loop {
            self.skip_ws();
            let k = out.len();
            out.push(item(self, k)?);
            self.skip_ws();
            match self.peek() {
                Some(',') => self.pos += 1,
                Some(']') => {
                    self.pos += 1;
                    return Ok(out);
                }
                _ => {
                    return Err(self.err(
                        point(k),
                        format!("expected `,` or `]` {after}, found {}", self.found()),
                    ))
                }
            }
        }
    }

    fn point(&mut self, index: usize) -> Result<Point, InputError> {
        // The common case, a well-formed `[x, y]`, read directly; anything else is read again
        // by the general reader below, which also words the errors.
        let start = self.pos;
        if let Some(p) = self.plain_point() {
            return Ok(p);
        }
        self.pos = start;
        if self.peek() != Some('[') {
            return Err(self.err(
                Some(index),
                format!("expected a point `[x, y]`, found {}", self.found()),
            ));
        }
        let start = self.pos;
        self.pos += 1;
        self.skip_ws();
        if self.peek() == Some(']') {
            return Err(self.err(Some(index), "the point is empty; expected `[x, y]`"));
        }
        let coords = self.items(
            "inside the point",
            |_| Some(index),
            |p, k| {
                let coordinate = match k {
                    0 => "x",
                    1 => "y",
                    _ => "extra",
                };
                p.number(index, coordinate)
            },
        )?;
        if coords.len() != 2 {
            return Err(self.err_at(
                start,
                Some(index),
                format!(
                    "a point has 2 coordinates `[x, y]`, this one has {}",
                    coords.len()
                ),
            ));
        }
        Ok(Point::new(coords[0], coords[1]))
    }

    /// `[x, y]` of two finite JSON numbers at the cursor, or `None` (the cursor then anywhere).
    fn plain_point(&mut self) -> Option<Point> {
        self.byte_then_ws(b'[')?;
        let x = self.plain_number()?;
        self.skip_ws();
        self.byte_then_ws(b',')?;
        let y = self.plain_number()?;
        self.skip_ws();
        self.byte_then_ws(b']')?;
        Some(Point::new(x, y))
    }

    /// Steps over `byte` at the cursor and the white space after it, or `None`.
    fn byte_then_ws(&mut self, byte: u8) -> Option<()> {
        (self.text.as_bytes().get(self.pos) == Some(&byte)).then(|| {
            self.pos += 1;
            self.skip_ws();
        })
    }

    /// A finite JSON number at the cursor, or `None`.
    fn plain_number(&mut self) -> Option<f64> {
        // The token (the longest run of number bytes) is a JSON number exactly when the
        // grammar's greedy match is followed by no number byte: one pass over the bytes.
        let rest = &self.text.as_bytes()[self.pos..];
        let (len, fast) = scan_json_number(rest)?;
        if rest.get(len).copied().is_some_and(number_byte) {
            return None;
        }
        let v = match fast {
            Some(v) => v,
            // ASCII throughout, so `len` is a character boundary.
            None => self
                .text
                .get(self.pos..self.pos + len)?
                .parse::<f64>()
                .ok()?,
        };
        self.pos += len;
        v.is_finite().then_some(v)
    }

    fn number(&mut self, index: usize, coordinate: &'static str) -> Result<f64, InputError> {
        let rest = &self.text[self.pos..];
        let len = rest
            .find(|c: char| !(c.is_ascii_alphanumeric() || matches!(c, '-' | '+' | '.')))
            .unwrap_or(rest.len());
        let tok = &rest[..len];
        if tok.is_empty() {
            return Err(self.err(
                Some(index),
                format!("expected a number for {coordinate}, found {}", self.found()),
            ));
        }
        let bare = tok.trim_start_matches(['-', '+']);
        if bare.eq_ignore_ascii_case("nan")
            || bare.eq_ignore_ascii_case("infinity")
            || bare.eq_ignore_ascii_case("inf")
        {
            return Err(InputError::NonFinite {
                contour: self.contour,
                point: index,
                coordinate: if coordinate == "extra" {
                    "y"
                } else {
                    coordinate
                },
                token: tok.to_owned(),
            });
        }
        // The JSON number grammar, then std's correctly rounded parse (serde_json's default
        // parse is best-effort: it may be an ulp off).
        let parsed = if is_json_number(tok) {
            tok.parse::<f64>().ok()
        } else {
            None
        };
        match parsed {
            Some(v) if v.is_finite() => {
                self.pos += len;
                Ok(v)
            }
            Some(_) => Err(InputError::NonFinite {
                contour: self.contour,
                point: index,
                coordinate: if coordinate == "extra" {
                    "y"
                } else {
                    coordinate
                },
                token: tok.to_owned(),
            }),
            None => Err(self.err(
                Some(index),
                format!("`{tok}` is not a number (for {coordinate})"),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_number_grammar() {
        for ok in ["0", "-0", "12", "-3.25", "1e5", "1E+5", "2.5e-300", "0.0"] {
            assert!(is_json_number(ok), "{ok}");
        }
        for bad in [
            "", "-", "01", "1.", ".5", "+1", "1e", "1e+", "0x10", "1.2.3", "inf", "NaN",
        ] {
            assert!(!is_json_number(bad), "{bad}");
        }
    }

    /// JSON's number grammar written out on its own (the scanner's first form): the
    /// reference the scanner's lengths are checked against.
    fn reference_len(b: &[u8]) -> Option<usize> {
        let mut i = usize::from(b.first() == Some(&b'-'));
        let digits = |i: &mut usize| {
            let start = *i;
            while b.get(*i).is_some_and(u8::is_ascii_digit) {
                *i += 1;
            }
            *i - start
        };
        match b.get(i) {
            Some(b'0') => i += 1,
            Some(b'1'..=b'9') => {
                digits(&mut i);
            }
            _ => return None,
        }
        if b.get(i) == Some(&b'.') {
            i += 1;
            if digits(&mut i) == 0 {
                return None;
            }
        }
        if matches!(b.get(i), Some(b'e' | b'E')) {
            i += 1;
            if matches!(b.get(i), Some(b'+' | b'-')) {
                i += 1;
            }
            if digits(&mut i) == 0 {
                return None;
            }
        }
        Some(i)
    }

    /// The scanner's length is the grammar's, and its fast value, where it gives one, is
    /// std's correctly rounded parse: on numbers of every shape the fast path can take
    /// (short and long significands, leading and trailing zeros, exponents at and past
    /// ±22, 2^53 and its neighbours) and on random ones.
    #[test]
    fn the_fast_number_path_is_std_exactly() {
        let mut toks: Vec<String> = [
            "0",
            "-0",
            "0.0",
            "-0.000",
            "1",
            "-1",
            "9007199254740992",
            "9007199254740993",
            "9007199254740991",
            "900719925474099.3",
            "0.9007199254740993",
            "1e22",
            "1e23",
            "1e-22",
            "1e-23",
            "123456789012345678",
            "1234567890123456789",
            "12345678901234567890",
            "0.1",
            "0.2",
            "0.3",
            "2.5e-3",
            "1.5E+2",
            "3e0",
            "00",
            "1.",
            "-",
            "1e",
            "1e+",
            "0.000000000000000000000000001",
            "100000000000000000000000",
            "4.35",
            "-121.75312",
            "7e22",
            "7e-22",
            "1.7976931348623157e308",
            "5e-324",
            "1e400",
            "1e-400",
        ]
        .iter()
        .map(|s| (*s).to_owned())
        .collect();
        let mut st: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            st ^= st << 13;
            st ^= st >> 7;
            st ^= st << 17;
            st
        };
        for _ in 0..200_000 {
            let r = next();
            let int = r % 100_000;
            let frac_digits = (r >> 20) % 12;
            let frac = (r >> 24) % 10u64.pow(frac_digits as u32).max(1);
            let sign = if r >> 63 == 1 { "-" } else { "" };
            let exp = match (r >> 40) % 4 {
                0 => String::new(),
                1 => format!("e{}", (r >> 44) % 30),
                2 => format!("e-{}", (r >> 44) % 30),
                _ => format!("E+{}", (r >> 44) % 5),
            };
            let t = if frac_digits == 0 {
                format!("{sign}{int}{exp}")
            } else {
                format!("{sign}{int}.{frac:0w$}{exp}", w = frac_digits as usize)
            };
            toks.push(t);
            toks.push(f64::from_bits(next() >> 2).to_string());
        }
        let mut fast = 0;
        for t in &toks {
            let b = t.as_bytes();
            let scanned = scan_json_number(b);
            assert_eq!(scanned.map(|s| s.0), reference_len(b), "{t}");
            if let Some((len, Some(v))) = scanned {
                let expected: f64 = t[..len].parse().unwrap();
                assert_eq!(v.to_bits(), expected.to_bits(), "{t}");
                fast += 1;
            }
        }
        // The check means something: most of the short decimals took the fast path.
        assert!(fast > 150_000, "{fast} of {} fast", toks.len());
    }

    /// Eight bytes at a time: the leading digits and their value, as a byte-by-byte walk
    /// finds them, for every count of leading digits and every kind of byte after them
    /// (exhaustively over the byte that ends the run).
    #[test]
    fn leading_digits_are_the_bytewise_ones() {
        let mut st: u64 = 0x2545_F491_4F6C_DD1D;
        let mut next = || {
            st ^= st << 13;
            st ^= st >> 7;
            st ^= st << 17;
            st
        };
        let check = |bytes: [u8; 8]| {
            let k = bytes.iter().take_while(|c| c.is_ascii_digit()).count();
            let value = bytes[..k]
                .iter()
                .fold(0u64, |w, c| w * 10 + u64::from(c - b'0'));
            assert_eq!(
                leading_digits(u64::from_le_bytes(bytes)),
                (k, value),
                "{bytes:?}"
            );
        };
        for _ in 0..20_000 {
            let r = next();
            for k in 0..=8 {
                let mut bytes = [0u8; 8];
                for (x, b) in bytes.iter_mut().enumerate() {
                    *b = b'0' + ((r >> (4 * x)) % 10) as u8;
                }
                for end in 0..=255u8 {
                    if k < 8 {
                        bytes[k] = end;
                        // After the end: anything, digits included.
                        for b in &mut bytes[k + 1..] {
                            *b = (next() & 0xFF) as u8;
                        }
                    }
                    check(bytes);
                    if k == 8 {
                        break;
                    }
                }
            }
        }
    }

    /// Numbers read correctly rounded (std's parse), also where a best-effort parse is an ulp
    /// off, and the same through the direct `[x, y]` path and the general one.
    #[test]
    fn coordinates_read_exactly() {
        let xs = [
            "1e-298",
            "0.1",
            "2.2250738585072014e-308",
            "1.7976931348623157e308",
        ];
        for x in xs {
            let expected: f64 = x.parse().unwrap();
            for text in [
                format!("[[{x}, 0], [1, 0], [0, 1]]"),
                format!("[[ {x} ,0 ] ,[1,0],[0,1]]"),
            ] {
                let input = read_point_list(&text, true).unwrap();
                let p = &input.points.as_ref().unwrap()[0];
                assert_eq!(p[0].x.to_bits(), expected.to_bits(), "{text}");
            }
        }
    }
}

//! Font glyphs as kurbo paths (through ttf-parser), and shapes flattened to dense polygons.

use kurbo::{BezPath, PathEl, Point};
use shapemorph::Contour;

/// A kurbo path out of a glyph outline, y up as the font has it or flipped to y down (as
/// SVG draws).
struct Sink {
    path: BezPath,
    y_down: bool,
}

impl Sink {
    fn point(&self, x: f32, y: f32) -> Point {
        let y = f64::from(y);
        Point::new(f64::from(x), if self.y_down { -y } else { y })
    }
}

impl ttf_parser::OutlineBuilder for Sink {
    fn move_to(&mut self, x: f32, y: f32) {
        let p = self.point(x, y);
        self.path.move_to(p);
    }
    fn line_to(&mut self, x: f32, y: f32) {
        let p = self.point(x, y);
        self.path.line_to(p);
    }
    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        let (p1, p) = (self.point(x1, y1), self.point(x, y));
        self.path.quad_to(p1, p);
    }
    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        let (p1, p2, p) = (self.point(x1, y1), self.point(x2, y2), self.point(x, y));
        self.path.curve_to(p1, p2, p);
    }
    fn close(&mut self) {
        self.path.close_path();
    }
}

/// The outline of glyph `id` of `face` in font units, y up, or y down (negated) with
/// `y_down`; `None` for a glyph without one.
#[must_use]
pub fn glyph_path(
    face: &ttf_parser::Face<'_>,
    id: ttf_parser::GlyphId,
    y_down: bool,
) -> Option<BezPath> {
    let mut sink = Sink {
        path: BezPath::new(),
        y_down,
    };
    face.outline_glyph(id, &mut sink)?;
    Some(sink.path)
}

/// Contour `c` flattened finely (to 1e-5 of its perimeter), in its own direction, without a
/// repeated last point.
#[must_use]
pub fn dense_outline(c: &Contour) -> Vec<Point> {
    let tol = (c.perimeter() * 1e-5).max(1e-9);
    let mut v: Vec<Point> = Vec::new();
    kurbo::flatten(c.to_bezpath(), tol, |el| {
        if let PathEl::MoveTo(p) | PathEl::LineTo(p) = el {
            v.push(p);
        }
    });
    if v.len() > 1 && v.first() == v.last() {
        v.pop();
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_flattens_to_its_four_corners() {
        let c = Contour::polygon(&[
            Point::new(0.0, 0.0),
            Point::new(2.0, 0.0),
            Point::new(2.0, 2.0),
            Point::new(0.0, 2.0),
        ])
        .unwrap();
        assert_eq!(dense_outline(&c).len(), 4);
    }
}

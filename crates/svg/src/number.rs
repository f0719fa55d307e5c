//! Number and path-data formatting: fixed precision, no `-0`, the same bytes every run.

use std::fmt::Write as _;

use shapemorph::kurbo::{BezPath, PathEl, Point};

/// `x` rounded to `precision` decimals, trailing zeros dropped, `-0` written as `0`.
/// Non-finite values (which no writer should be given) are written as `0`.
///
/// ```
/// assert_eq!(shapemorph_svg::fmt_num(2.50049, 3), "2.5");
/// assert_eq!(shapemorph_svg::fmt_num(-0.0001, 3), "0");
/// ```
#[must_use]
pub fn fmt_num(x: f64, precision: u8) -> String {
    let mut s = String::new();
    push_num(&mut s, x, precision);
    s
}

/// Appends [`fmt_num`] of `x` to `out`.
pub fn push_num(out: &mut String, x: f64, precision: u8) {
    if !x.is_finite() {
        out.push('0');
        return;
    }
    let start = out.len();
    let _ = write!(out, "{:.*}", usize::from(precision), x);
    if out[start..].contains('.') {
        let trimmed = out[start..]
            .trim_end_matches('0')
            .trim_end_matches('.')
            .len();
        out.truncate(start + trimmed);
    }
    if &out[start..] == "-0" {
        out.truncate(start);
        out.push('0');
    }
}

/// `x` exactly, in the shortest form that reads back to the same f64 (plain digits from
/// 1e-5 to 1e16 in magnitude, an exponent outside), `-0` written as `0`; the JSON writers' number.
/// Non-finite values (which no writer should be given) are written as `0`.
///
/// ```
/// use shapemorph_svg::fmt_exact;
/// assert_eq!(fmt_exact(352.9772), "352.9772");
/// assert_eq!(fmt_exact(0.1 + 0.2), "0.30000000000000004");
/// assert_eq!(fmt_exact(1e-300), "1e-300");
/// assert_eq!(fmt_exact(-2.5e300), "-2.5e300");
/// assert_eq!(fmt_exact(-0.0), "0");
/// for x in [1.0 / 3.0, 6.02214076e23, 5e-324, f64::MAX, 123456.789e-10] {
///     assert_eq!(fmt_exact(x).parse::<f64>().unwrap(), x);
/// }
/// ```
#[must_use]
pub fn fmt_exact(x: f64) -> String {
    let mut s = String::new();
    push_exact(&mut s, x);
    s
}

/// Appends [`fmt_exact`] of `x` to `out`.
pub fn push_exact(out: &mut String, x: f64) {
    if !x.is_finite() || x == 0.0 {
        out.push('0');
        return;
    }
    let a = x.abs();
    // Rust's `{}` and `{:e}` write the shortest digits that read back to the same f64.
    if (1e-5..1e16).contains(&a) {
        let _ = write!(out, "{x}");
    } else {
        let _ = write!(out, "{x:e}");
    }
}

fn push_pt(out: &mut String, p: Point, precision: u8) {
    push_num(out, p.x, precision);
    out.push(' ');
    push_num(out, p.y, precision);
}

/// SVG path data of a polygon (`closed`) or polyline: `M x y L x y ... Z`.
///
/// ```
/// use shapemorph::kurbo::Point;
/// let d = shapemorph_svg::polygon_d(&[Point::new(0.0, 0.0), Point::new(1.0, 0.5), Point::new(0.0, 1.0)], true, 3);
/// assert_eq!(d, "M0 0 L1 0.5 L0 1 Z");
/// ```
#[must_use]
pub fn polygon_d(points: &[Point], closed: bool, precision: u8) -> String {
    let mut out = String::with_capacity(points.len() * 16);
    for (i, p) in points.iter().enumerate() {
        out.push_str(if i == 0 { "M" } else { " L" });
        push_pt(&mut out, *p, precision);
    }
    if closed && !points.is_empty() {
        out.push_str(" Z");
    }
    out
}

/// SVG path data of a kurbo path (lines, quadratics, cubics kept as such).
#[must_use]
pub fn bezpath_d(path: &BezPath, precision: u8) -> String {
    let mut out = String::new();
    for el in path.elements() {
        if !out.is_empty() {
            out.push(' ');
        }
        match *el {
            PathEl::MoveTo(p) => {
                out.push('M');
                push_pt(&mut out, p, precision);
            }
            PathEl::LineTo(p) => {
                out.push('L');
                push_pt(&mut out, p, precision);
            }
            PathEl::QuadTo(a, b) => {
                out.push('Q');
                push_pt(&mut out, a, precision);
                out.push(' ');
                push_pt(&mut out, b, precision);
            }
            PathEl::CurveTo(a, b, c) => {
                out.push('C');
                push_pt(&mut out, a, precision);
                out.push(' ');
                push_pt(&mut out, b, precision);
                out.push(' ');
                push_pt(&mut out, c, precision);
            }
            PathEl::ClosePath => out.push('Z'),
        }
    }
    out
}

/// Escapes text for XML content and attribute values.
#[must_use]
pub fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_and_trim() {
        assert_eq!(fmt_num(1.0, 3), "1");
        assert_eq!(fmt_num(1.23456, 3), "1.235");
        assert_eq!(fmt_num(-0.0001, 3), "0");
        assert_eq!(fmt_num(-0.0, 3), "0");
        assert_eq!(fmt_num(-2.5, 3), "-2.5");
        assert_eq!(fmt_num(10.0, 0), "10");
        assert_eq!(fmt_num(100.0, 3), "100");
        assert_eq!(fmt_num(f64::NAN, 3), "0");
        assert_eq!(fmt_num(0.1 + 0.2, 6), "0.3");
    }

    #[test]
    fn path_data() {
        let pts = [
            Point::new(0.0, 0.0),
            Point::new(1.5, -0.0),
            Point::new(1.0, 2.0),
        ];
        assert_eq!(polygon_d(&pts, true, 3), "M0 0 L1.5 0 L1 2 Z");
        assert_eq!(polygon_d(&pts, false, 3), "M0 0 L1.5 0 L1 2");
        let mut p = BezPath::new();
        p.move_to((0.0, 0.0));
        p.quad_to((1.0, 1.0), (2.0, 0.0));
        p.curve_to((3.0, 0.0), (3.0, 1.0), (2.0, 2.0));
        p.close_path();
        assert_eq!(bezpath_d(&p, 3), "M0 0 Q1 1 2 0 C3 0 3 1 2 2 Z");
    }
}

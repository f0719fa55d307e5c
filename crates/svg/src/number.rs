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
    push_scaled(out, x, i32::from(precision));
}

/// Appends `x` rounded to `decimals` decimals (which may be negative or far above 20):
/// plain digits, trailing zeros dropped, while `decimals` is in `0..=20` and `|x|` below
/// 1e21; otherwise in exponent form with the significant digits those decimals keep (at
/// most 17), so a shape 1e-300 or 1e300 across keeps its digits without hundreds of zeros.
/// `-0` and values that round away are written as `0`; non-finite ones (which no writer
/// should be given) too.
pub(crate) fn push_scaled(out: &mut String, x: f64, decimals: i32) {
    if !x.is_finite() || x == 0.0 {
        out.push('0');
        return;
    }
    if (0..=20).contains(&decimals) && x.abs() < 1e21 {
        // Byte-identical to `{:.*}` with the trimming, 5-6 times faster.
        crate::fixed::push_fixed(out, x, decimals as u32);
        return;
    }
    let mag = x.abs().log10().floor() as i32;
    let sig = mag.saturating_add(decimals).saturating_add(1).clamp(0, 17);
    if sig == 0 {
        out.push('0');
        return;
    }
    let text = format!("{:.*e}", (sig - 1) as usize, x);
    let (mant, exp) = text.split_once('e').unwrap_or((text.as_str(), "0"));
    let mant = if mant.contains('.') {
        mant.trim_end_matches('0').trim_end_matches('.')
    } else {
        mant
    };
    if exp == "0" {
        out.push_str(mant);
    } else {
        out.push_str(mant);
        out.push('e');
        out.push_str(exp);
    }
}

/// The decimals written for a drawing whose larger side is `size`: `precision` as asked for a
/// drawing up to a few hundred units across (the usual SVG sizes), and as many more as a
/// smaller drawing needs to keep the same significant digits (`precision + 2 - ⌊log10
/// size⌋`), so a shape 1e-300 across keeps its digits; never fewer than `precision`.
pub(crate) fn decimals_for(precision: u8, size: f64) -> i32 {
    let p = i32::from(precision);
    if !(size.is_finite() && size > 0.0) {
        return p;
    }
    p.max(p + 2 - size.log10().floor() as i32)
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
    // The shortest digits that read back to the same f64 (zmij's Schubfach, the formatter
    // serde_json uses, several times faster than std's), laid out as Rust's `{}` (plain,
    // from 1e-5 to 1e16) and `{:e}` (outside) write them.
    let mut buf = zmij::Buffer::new();
    let text = buf.format_finite(x);
    let plain = (1e-5..1e16).contains(&x.abs());
    // The common case: zmij's own layout is std's but for a trailing `.0` on whole numbers.
    // An exponent is at most `e-324`, so only the last five bytes can hold its `e`.
    let tail = &text.as_bytes()[text.len().saturating_sub(5)..];
    let has_exp = tail.contains(&b'e');
    if plain && !has_exp {
        out.push_str(text.strip_suffix(".0").unwrap_or(text));
        return;
    }
    if !plain && has_exp {
        // zmij writes `1.5e+16` where std writes `1.5e16`.
        let (m, e) = text.split_once('e').unwrap_or((text, ""));
        out.push_str(m.strip_suffix(".0").unwrap_or(m));
        out.push('e');
        out.push_str(e.strip_prefix('+').unwrap_or(e));
        return;
    }
    let (neg, text) = match text.strip_prefix('-') {
        Some(t) => (true, t),
        None => (false, text),
    };
    let (mant, exp) = match text.split_once(['e', 'E']) {
        Some((m, e)) => (m, e.parse::<i32>().unwrap_or(0)),
        None => (text, 0),
    };
    let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
    // digits × 10^(point - len): the significant digits (at most 17, and the zeros zmij
    // writes around them) without allocating.
    let mut all = [0u8; 48];
    let len = int.len() + frac.len();
    if len > all.len() {
        // Never for zmij's output; keep std's layout rather than fail.
        let _ = if (1e-5..1e16).contains(&x.abs()) {
            write!(out, "{x}")
        } else {
            write!(out, "{x:e}")
        };
        return;
    }
    all[..int.len()].copy_from_slice(int.as_bytes());
    all[int.len()..len].copy_from_slice(frac.as_bytes());
    let lead = all[..len].iter().take_while(|&&b| b == b'0').count();
    let trail = all[lead..len]
        .iter()
        .rev()
        .take_while(|&&b| b == b'0')
        .count();
    let digits = std::str::from_utf8(&all[lead..len - trail]).unwrap_or("0");
    if digits.is_empty() {
        out.push('0');
        return;
    }
    // The decimal exponent of the first significant digit.
    let first = int.len() as i32 - lead as i32 - 1 + exp;
    if neg {
        out.push('-');
    }
    let a = x.abs();
    if (1e-5..1e16).contains(&a) {
        if first < 0 {
            out.push_str("0.");
            for _ in 0..(-first - 1) {
                out.push('0');
            }
            out.push_str(digits);
        } else {
            let whole = first as usize + 1;
            if digits.len() <= whole {
                out.push_str(digits);
                for _ in digits.len()..whole {
                    out.push('0');
                }
            } else {
                out.push_str(&digits[..whole]);
                out.push('.');
                out.push_str(&digits[whole..]);
            }
        }
    } else {
        out.push_str(&digits[..1]);
        if digits.len() > 1 {
            out.push('.');
            out.push_str(&digits[1..]);
        }
        out.push('e');
        let _ = write!(out, "{first}");
    }
}

fn push_pt(out: &mut String, p: Point, decimals: i32) {
    push_scaled(out, p.x, decimals);
    out.push(' ');
    push_scaled(out, p.y, decimals);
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
    polygon_d_scaled(points, closed, i32::from(precision))
}

/// [`polygon_d`] at `decimals` decimals (see `push_scaled`).
pub(crate) fn polygon_d_scaled(points: &[Point], closed: bool, precision: i32) -> String {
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
    bezpath_d_scaled(path, i32::from(precision))
}

/// [`bezpath_d`] at `decimals` decimals (see `push_scaled`).
pub(crate) fn bezpath_d_scaled(path: &BezPath, precision: i32) -> String {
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

/// A fixed-point number `q · 10^-decimals` appended in its shortest SVG form: no trailing
/// zeros, no leading zero before the point (`.5`, `-.25`), `0` for zero.
fn push_fixed_point(out: &mut String, q: i64, decimals: u32) {
    if q == 0 {
        out.push('0');
        return;
    }
    if q < 0 {
        out.push('-');
    }
    let digits = q.unsigned_abs().to_string();
    let d = decimals as usize;
    let (int, frac) = if digits.len() > d {
        digits.split_at(digits.len() - d)
    } else {
        ("", digits.as_str())
    };
    out.push_str(int);
    let frac = frac.trim_end_matches('0');
    if !frac.is_empty() {
        out.push('.');
        for _ in 0..d.saturating_sub(digits.len()) {
            out.push('0');
        }
        out.push_str(frac);
    }
}

/// Compact SVG path data of `elements`, rounded to `decimals` decimals: the first point of
/// each subpath absolute, every other command relative to the current point (`l`, `q`, `c`,
/// `z`), a command letter written only where it changes, and no separator before a minus
/// sign, as SVG minifiers write it. The points are rounded first and the offsets taken
/// between the rounded points, so they add up exactly: a reader lands on each rounded
/// point. One structure of commands gives one structure of letters, so frames written this
/// way still animate into each other. `None` where a rounded coordinate would not fit an
/// exact integer (`decimals` over 15, or a coordinate over about 9e15 units of the last
/// decimal); the caller then writes absolute commands.
///
/// ```
/// use shapemorph::kurbo::BezPath;
/// let p = BezPath::from_svg("M10 10 L20 10 L20 20.5 C20 30 10 30 10 20 Z").unwrap();
/// assert_eq!(shapemorph_svg::compact_d(p.elements(), 3).unwrap(), "M10 10l10 0 0 10.5c0 9.5-10 9.5-10-.5z");
/// ```
#[must_use]
pub fn compact_d(elements: &[PathEl], decimals: u32) -> Option<String> {
    const EXACT: f64 = 9.0e15;
    if decimals > 15 {
        return None;
    }
    let scale = 10f64.powi(decimals as i32);
    let quantize = |p: Point| -> Option<(i64, i64)> {
        let (x, y) = ((p.x * scale).round(), (p.y * scale).round());
        (x.abs() < EXACT && y.abs() < EXACT).then_some((x as i64, y as i64))
    };
    let mut out = String::with_capacity(elements.len() * 12);
    let mut cur = (0i64, 0i64);
    let mut start = cur;
    let mut last: Option<char> = None;
    // Appends one number, with a space before it unless it starts with a minus or follows
    // a command letter.
    let push = |out: &mut String, v: i64, after_letter: bool| {
        if !after_letter && v >= 0 {
            out.push(' ');
        }
        push_fixed_point(out, v, decimals);
    };
    for el in elements {
        let (letter, pts, count) = match *el {
            PathEl::MoveTo(p) => ('M', [p; 3], 1),
            PathEl::LineTo(p) => ('l', [p; 3], 1),
            PathEl::QuadTo(a, b) => ('q', [a, b, b], 2),
            PathEl::CurveTo(a, b, c) => ('c', [a, b, c], 3),
            PathEl::ClosePath => {
                out.push('z');
                last = Some('z');
                cur = start;
                continue;
            }
        };
        // After a move the implicit command is a line, absolute: a letter after every `M`.
        let mut after_letter = letter == 'M' || last != Some(letter);
        if after_letter {
            out.push(letter);
        }
        let mut end = cur;
        for p in &pts[..count] {
            let q = quantize(*p)?;
            let (dx, dy) = if letter == 'M' {
                q
            } else {
                (q.0 - cur.0, q.1 - cur.1)
            };
            push(&mut out, dx, after_letter);
            push(&mut out, dy, false);
            after_letter = false;
            end = q;
        }
        if letter == 'M' {
            start = end;
            last = None;
        } else {
            last = Some(letter);
        }
        cur = end;
    }
    Some(out)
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

    /// The JSON writer's number as it was written with std's shortest formatting.
    fn exact_std(x: f64) -> String {
        if !x.is_finite() || x == 0.0 {
            return "0".into();
        }
        if (1e-5..1e16).contains(&x.abs()) {
            format!("{x}")
        } else {
            format!("{x:e}")
        }
    }

    #[test]
    fn exact_numbers_are_as_short_as_std_and_read_back() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        // The same layout and as few digits as std's (which picks the digits nearest the
        // exact value where two shortest forms read back alike; zmij may pick the other),
        // reading back to the same f64.
        let check = |x: f64| {
            let (ours, std) = (fmt_exact(x), exact_std(x));
            assert_eq!(ours.len(), std.len(), "{x:e}: {ours} against {std}");
            assert_eq!(
                ours.contains('e'),
                std.contains('e'),
                "{x:e}: {ours} against {std}"
            );
            if x.is_finite() {
                assert_eq!(
                    ours.parse::<f64>().unwrap(),
                    if x == 0.0 { 0.0 } else { x },
                    "{ours}"
                );
            }
        };
        for _ in 0..200_000 {
            let bits = next();
            check(f64::from_bits(bits));
            let u = (bits >> 11) as f64 / (1u64 << 53) as f64;
            check((u - 0.5) * 2000.0);
            check(u * 10f64.powi((next() % 40) as i32 - 20));
        }
        for x in [
            1e-5,
            9.999999999999999e-6,
            1e16,
            9999999999999998.0,
            1.0,
            0.1,
            0.5,
            100.0,
            123456.0,
            1e15,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            2.5e-5,
            1.0000000000000002,
            0.3,
        ] {
            check(x);
            check(-x);
        }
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

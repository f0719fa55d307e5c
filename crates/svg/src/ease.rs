//! Easing: CSS timing functions (`linear`, `ease`, `ease-in`, `ease-out`, `ease-in-out`,
//! `cubic-bezier(x1, y1, x2, y2)`), as CSS Easing Functions Level 1 defines them.

use std::fmt;
use std::str::FromStr;

/// A CSS timing function: maps the time fraction of a pass (0 to 1) to the morph's `t`.
///
/// ```
/// use shapemorph_svg::Easing;
/// let e: Easing = "ease-in-out".parse()?;
/// assert_eq!(e.apply(0.0), 0.0);
/// assert_eq!(e.apply(1.0), 1.0);
/// assert!((e.apply(0.5) - 0.5).abs() < 1e-12); // symmetric
/// assert!(e.apply(0.1) < 0.1); // slow start
/// let c: Easing = "cubic-bezier(0.1, 0.7, 1.0, 0.1)".parse()?;
/// assert_eq!(c.to_string(), "cubic-bezier(0.1, 0.7, 1, 0.1)");
/// assert!("cubic-bezier(2, 0, 1, 1)".parse::<Easing>().is_err()); // x out of [0, 1]
/// # Ok::<(), shapemorph_svg::EasingError>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Easing {
    /// `t` is the time fraction.
    #[default]
    Linear,
    /// `cubic-bezier(x1, y1, x2, y2)`: `x1`, `x2` in `[0, 1]`, `y1`, `y2` any finite number
    /// (`ease` is `(0.25, 0.1, 0.25, 1)`, `ease-in` `(0.42, 0, 1, 1)`, `ease-out`
    /// `(0, 0, 0.58, 1)`, `ease-in-out` `(0.42, 0, 0.58, 1)`).
    CubicBezier(f64, f64, f64, f64),
}

/// A timing function that could not be read; its message lists the accepted forms.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EasingError(String);

impl fmt::Display for EasingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}; accepted: linear, ease, ease-in, ease-out, ease-in-out, cubic-bezier(x1, y1, x2, y2) with x1 and x2 in [0, 1]",
            self.0
        )
    }
}

impl std::error::Error for EasingError {}

/// The named CSS timing functions and their control points.
const NAMED: [(&str, Easing); 5] = [
    ("linear", Easing::Linear),
    ("ease", Easing::CubicBezier(0.25, 0.1, 0.25, 1.0)),
    ("ease-in", Easing::CubicBezier(0.42, 0.0, 1.0, 1.0)),
    ("ease-out", Easing::CubicBezier(0.0, 0.0, 0.58, 1.0)),
    ("ease-in-out", Easing::CubicBezier(0.42, 0.0, 0.58, 1.0)),
];

impl FromStr for Easing {
    type Err = EasingError;

    fn from_str(s: &str) -> Result<Easing, EasingError> {
        let t = s.trim();
        if let Some((_, e)) = NAMED.iter().find(|(n, _)| *n == t) {
            return Ok(*e);
        }
        let inner = t
            .strip_prefix("cubic-bezier(")
            .and_then(|r| r.strip_suffix(')'))
            .ok_or_else(|| EasingError(format!("`{s}` is not a timing function")))?;
        let v: Vec<f64> = inner
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| EasingError(format!("`{s}`: the four arguments must be numbers")))?;
        let [x1, y1, x2, y2] = v[..] else {
            return Err(EasingError(format!(
                "`{s}`: cubic-bezier takes four numbers, got {}",
                v.len()
            )));
        };
        if !v.iter().all(|x| x.is_finite()) {
            return Err(EasingError(format!("`{s}`: the arguments must be finite")));
        }
        if !(0.0..=1.0).contains(&x1) || !(0.0..=1.0).contains(&x2) {
            return Err(EasingError(format!("`{s}`: x1 and x2 must be in [0, 1]")));
        }
        Ok(Easing::CubicBezier(x1, y1, x2, y2))
    }
}

impl fmt::Display for Easing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some((n, _)) = NAMED.iter().find(|(_, e)| e == self) {
            return f.write_str(n);
        }
        match self {
            Easing::Linear => f.write_str("linear"),
            Easing::CubicBezier(a, b, c, d) => write!(f, "cubic-bezier({a}, {b}, {c}, {d})"),
        }
    }
}

impl Easing {
    /// The eased value at time fraction `x` (clamped to `[0, 1]`; the ends map to 0 and 1
    /// exactly).
    #[must_use]
    pub fn apply(&self, x: f64) -> f64 {
        let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
        let Easing::CubicBezier(x1, y1, x2, y2) = *self else {
            return x;
        };
        if x == 0.0 || x == 1.0 {
            return x;
        }
        // B(s) = 3(1-s)²s p1 + 3(1-s)s² p2 + s³, for each coordinate.
        let bez = |s: f64, p1: f64, p2: f64| {
            let r = 1.0 - s;
            3.0 * r * r * s * p1 + 3.0 * r * s * s * p2 + s * s * s
        };
        let dbez = |s: f64, p1: f64, p2: f64| {
            let r = 1.0 - s;
            3.0 * r * r * p1 + 6.0 * r * s * (p2 - p1) + 3.0 * s * s * (1.0 - p2)
        };
        // x(s) is monotone for x1, x2 in [0, 1]: Newton from s = x, bisection as a guard.
        let (mut lo, mut hi, mut s) = (0.0, 1.0, x);
        for _ in 0..64 {
            let e = bez(s, x1, x2) - x;
            if e.abs() < 1e-14 {
                break;
            }
            if e > 0.0 {
                hi = s;
            } else {
                lo = s;
            }
            let d = dbez(s, x1, x2);
            let next = s - e / d;
            s = if d > 1e-12 && next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
        }
        bez(s, y1, y2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn named_functions_match_css() {
        // Values from the CSS definition (cubic-bezier(0.25, 0.1, 0.25, 1) at x = 0.5).
        let ease: Easing = "ease".parse().unwrap();
        assert!(
            (ease.apply(0.5) - 0.8024033877399112).abs() < 1e-9,
            "{}",
            ease.apply(0.5)
        );
        let lin: Easing = "linear".parse().unwrap();
        assert_eq!(lin.apply(0.3), 0.3);
        // ease-in and ease-out mirror each other.
        let (i, o): (Easing, Easing) = ("ease-in".parse().unwrap(), "ease-out".parse().unwrap());
        for k in 1..10 {
            let x = f64::from(k) / 10.0;
            assert!((i.apply(x) - (1.0 - o.apply(1.0 - x))).abs() < 1e-9);
        }
    }

    #[test]
    fn monotone_and_round_trips() {
        for s in [
            "ease",
            "ease-in",
            "ease-out",
            "ease-in-out",
            "cubic-bezier(0, 1.5, 1, -0.5)",
        ] {
            let e: Easing = s.parse().unwrap();
            assert_eq!(e.to_string().parse::<Easing>().unwrap(), e);
            if !s.starts_with("cubic") {
                let mut last = 0.0;
                for k in 0..=100 {
                    let v = e.apply(f64::from(k) / 100.0);
                    assert!(v >= last - 1e-12, "{s} at {k}");
                    last = v;
                }
            }
        }
    }

    #[test]
    fn bad_forms_say_what_is_accepted() {
        for bad in [
            "",
            "fast",
            "cubic-bezier(1, 2, 3)",
            "cubic-bezier(0, nan, 1, 1)",
            "cubic-bezier(-0.1, 0, 1, 1)",
            "cubic-bezier(a, 0, 1, 1)",
        ] {
            let e = bad.parse::<Easing>().unwrap_err().to_string();
            assert!(e.contains("accepted: linear, ease"), "{bad}: {e}");
        }
    }
}

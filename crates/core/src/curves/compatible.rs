//! Compatible fitting: frames of one morph fitted with one command structure (the breaks,
//! the runs between them, the scaling of far-from-unit coordinates), and frames of several
//! contours.

use kurbo::{BezPath, Point};

use super::frame::fit_polyline;
use super::run::{fit_cubic, prefix_arc, split_run, FitFrames};
use super::CORNER_TURN;

/// Frames of one morph (every frame the same number of vertices, vertex `k` corresponding
/// across frames) as paths of **one command structure**: the same break vertices, and the
/// same commands in the same order in every frame, only the points differing. A browser
/// interpolates an SVG `d` attribute (SMIL, CSS) only between paths of identical structure;
/// fitted one by one, frames would step instead.
///
/// The breaks are vertex 0 (and an open frame's last vertex) and every vertex that is a
/// corner (see [`CORNER_TURN`]) in any frame; between two breaks, runs of vertices are one
/// cubic each in every frame (fitted by least squares with its end tangents fixed,
/// Schneider's method, its two arms then scaled to the least largest error), each run the
/// longest from its start whose cubic keeps within `tolerance` (input units) of every
/// frame's vertices; a run of one edge is a line. Frames whose vertex
/// counts differ are fitted one by one ([`fit_polyline`]).
///
/// ```
/// use shapemorph_core::curves::fit_compatible;
/// use kurbo::{PathEl, Point};
///
/// // A circle turning into an ellipse: every frame has the same commands.
/// let frames: Vec<Vec<Point>> = [1.0, 1.5, 2.0]
///     .iter()
///     .map(|&w| {
///         (0..200)
///             .map(|k| {
///                 let a = std::f64::consts::TAU * k as f64 / 200.0;
///                 Point::new(50.0 * w * a.cos(), 50.0 * a.sin())
///             })
///             .collect()
///     })
///     .collect();
/// let paths = fit_compatible(&frames, true, 0.01);
/// let kinds = |p: &kurbo::BezPath| -> Vec<std::mem::Discriminant<PathEl>> {
///     p.elements().iter().map(std::mem::discriminant).collect()
/// };
/// assert!(paths.iter().all(|p| kinds(p) == kinds(&paths[0])));
/// assert!(paths[0].elements().len() < 40);
/// ```
#[must_use]
pub fn fit_compatible<F: AsRef<[Point]>>(
    frames: &[F],
    closed: bool,
    tolerance: f64,
) -> Vec<BezPath> {
    let frames: Vec<&[Point]> = frames.iter().map(AsRef::as_ref).collect();
    let frames = frames.as_slice();
    let Some(first) = frames.first() else {
        return Vec::new();
    };
    let n = first.len();
    if frames.iter().any(|f| f.len() != n) {
        return frames
            .iter()
            .map(|f| fit_polyline(f, closed, tolerance))
            .collect();
    }
    if n < 3 {
        // A point or one segment, in every frame alike (even where a frame's points meet).
        return frames
            .iter()
            .map(|f| {
                let mut path = BezPath::new();
                if let Some((&p, rest)) = f.split_first() {
                    path.move_to(p);
                    for &q in rest {
                        path.line_to(q);
                    }
                    if closed {
                        path.close_path();
                    }
                }
                path
            })
            .collect();
    }
    let tol = frames
        .iter()
        .map(|f| {
            if tolerance.is_finite() && tolerance > 0.0 {
                tolerance
            } else {
                let extent = f
                    .iter()
                    .fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
                (1e-9 * extent).max(f64::MIN_POSITIVE)
            }
        })
        .fold(f64::INFINITY, f64::min);
    // The fit squares coordinates (Newton steps, distances), which overflow beyond about
    // 1e154 and underflow below 1e-154: far from 1, it runs on the frames scaled by a power of
    // two (exact, and the fit scales with its input), its control points scaled back and its
    // on-curve points the frames' own.
    let extent = frames
        .iter()
        .flat_map(|f| f.iter())
        .fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
    let exp = binary_exponent(extent);
    if extent == 0.0 || !extent.is_finite() || exp.abs() <= FIT_EXPONENT_RANGE {
        return fit_structure(frames, frames, closed, tol, 0);
    }
    let scaled: Vec<Vec<Point>> = frames
        .iter()
        .map(|f| {
            f.iter()
                .map(|&p| Point::new(scale_pow2(p.x, -exp), scale_pow2(p.y, -exp)))
                .collect()
        })
        .collect();
    let scaled: Vec<&[Point]> = scaled.iter().map(Vec::as_slice).collect();
    let tol = scale_pow2(tol, -exp).max(f64::MIN_POSITIVE);
    fit_structure(&scaled, frames, closed, tol, exp)
}

/// Coordinates whose largest magnitude has a binary exponent within this of 0 are fitted as
/// they are (their squares neither overflow nor lose precision to underflow).
const FIT_EXPONENT_RANGE: i32 = 256;

/// The binary exponent `e` of a positive finite `x` (`2^e <= x < 2^(e+1)`), subnormals
/// included; 0 for 0.
pub(super) fn binary_exponent(x: f64) -> i32 {
    if x == 0.0 || !x.is_finite() {
        return 0;
    }
    let bits = x.abs().to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 {
        // Subnormal: the exponent of its leading bit.
        let mantissa = bits & ((1u64 << 52) - 1);
        -1022 - (mantissa.leading_zeros() as i32 - 11)
    } else {
        biased - 1023
    }
}

/// `x * 2^e`, in two exactly representable steps (each factor a normal power of two), so
/// exact whenever the result is normal; `e` within ±2044.
pub(super) fn scale_pow2(x: f64, e: i32) -> f64 {
    let pow2 = |k: i32| f64::from_bits(((k + 1023) as u64) << 52);
    let half = e / 2;
    x * pow2(half) * pow2(e - half)
}

/// The fit of [`fit_compatible`] (same-length frames of at least 3 vertices): the structure
/// and control points found on `fit` (the frames scaled by `2^-exp`), the on-curve points
/// taken from `frames`, the control points scaled back by `2^exp` (an endpoint where that
/// overflows).
fn fit_structure(
    fit: &[&[Point]],
    frames: &[&[Point]],
    closed: bool,
    tol: f64,
    exp: i32,
) -> Vec<BezPath> {
    let n = fit[0].len();
    // Corners of any frame.
    let turn = |f: &[Point], k: usize| -> f64 {
        let (a, b, c) = (f[(k + n - 1) % n], f[k], f[(k + 1) % n]);
        crate::geom::turning_angle(b - a, c - b).abs()
    };
    let inner = if closed { 0..n } else { 1..n - 1 };
    let corner: Vec<bool> = (0..n)
        .map(|k| inner.contains(&k) && fit.iter().any(|f| turn(f, k) > CORNER_TURN))
        .collect();
    let mut breaks: Vec<usize> = (0..n).filter(|&k| k == 0 || corner[k]).collect();
    breaks.push(if closed { n } else { n - 1 });
    // Runs of vertex indices (the last one of a closed frame ends at n, which is vertex 0).
    let arcs: Vec<Vec<f64>> = fit.iter().map(|f| prefix_arc(f)).collect();
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let fitted = FitFrames {
        frames: fit,
        arcs: &arcs,
        closed,
        corner: &corner,
    };
    for w in breaks.windows(2) {
        split_run(&fitted, w[0], w[1], tol, &mut runs);
    }
    let unscale = |p: Point, or: Point| {
        if exp == 0 {
            return p;
        }
        let q = Point::new(scale_pow2(p.x, exp), scale_pow2(p.y, exp));
        if q.is_finite() {
            q
        } else {
            or
        }
    };
    fit.iter()
        .zip(frames)
        .zip(&arcs)
        .map(|((f, out), arc)| {
            let mut path = BezPath::new();
            path.move_to(out[0]);
            for &(a, b) in &runs {
                let end = out[b % n];
                if b - a == 1 {
                    path.line_to(end);
                } else {
                    let (p1, p2) = fit_cubic(f, arc, closed, &corner, a, b, 1);
                    path.curve_to(unscale(p1, out[a % n]), unscale(p2, end), end);
                }
            }
            if closed {
                path.close_path();
            }
            path
        })
        .collect()
}

/// [`fit_compatible`] for frames of several contours (`frames[i][k]` is contour `k` of frame
/// `i`, every frame the same contours, `closed[k]` whether contour `k` is closed): each frame
/// one path, contour `k` its subpath `k`, every contour fitted with one structure across
/// the frames.
#[must_use]
pub fn fit_compatible_contours<F: AsRef<[Vec<Point>]>>(
    frames: &[F],
    closed: &[bool],
    tolerance: f64,
) -> Vec<BezPath> {
    let mut out: Vec<BezPath> = frames.iter().map(|_| BezPath::new()).collect();
    for (k, &c) in closed.iter().enumerate() {
        let part: Vec<&[Point]> = frames
            .iter()
            .map(|f| f.as_ref().get(k).map_or(&[][..], Vec::as_slice))
            .collect();
        for (path, sub) in out.iter_mut().zip(fit_compatible(&part, c, tolerance)) {
            path.extend(sub);
        }
    }
    out
}

//! Curve frames (`eval curves`): for the bundled example pairs, 30 frames written as
//! polylines, as cubic Béziers fitted frame by frame by kurbo's optimising fitter (on the
//! Hermite spline through the vertices), and as cubic Béziers of one command structure for
//! all frames ([`ShapeMorph::frames_bezpath`], what the library and an animated SVG use):
//! segments, the size of the path data at 3 decimals, and the largest distance of any frame
//! vertex from its path.

use std::fmt::Write as _;
use std::path::Path;

use std::ops::Range;

use kurbo::{
    fit_to_bezpath_opt, BezPath, CurveFitSample, ParamCurveFit, ParamCurveNearest, PathEl, Point,
    Vec2,
};
use shapemorph::numerics::geom;
use shapemorph::ShapeMorph;

use crate::experiments::strips_multi::load;
use crate::experiments::{Args, Res};
use crate::report::write;

/// The pairs measured: the README's cat and dog, and the multi-contour strip's examples.
pub const PAIRS: [(&str, &str); 6] = [
    ("cat", "dog"),
    ("horse", "dog"),
    ("ring", "ring-square"),
    ("face", "face-wink"),
    ("letter-B", "letter-P"),
    ("hand-open", "hand-spread"),
];

/// Frames of every morph (t = 0, 1/29, ..., 1).
pub const FRAMES: usize = 30;

/// The tolerance, relative to the diagonal of the two shapes' joint bounding box.
pub const RELATIVE_TOLERANCE: f64 = 1e-3;

/// SVG path data of `p` as the CLI writes it: the compact relative form, at 3 decimals (the
/// CLI's default precision) for polylines and, for curves, at the fewest decimals that keep
/// the rounding within a tenth of the tolerance (at most 3).
fn path_data(p: &BezPath, curves: bool, tol: f64) -> String {
    let d = if curves {
        ((5.0 / tol).log10().ceil() as i64).clamp(0, 3) as u32
    } else {
        3
    };
    shapemorph_svg::compact_d(p.elements(), d).unwrap_or_else(|| shapemorph_svg::bezpath_d(p, 3))
}

/// The largest distance between a frame and its path, both ways: of a frame vertex from its
/// own contour's subpath (subpath `k` of the path is contour `k` of the frame; a subpath
/// without segments is its move-to point), and of a point of a subpath (flattened to a
/// thousandth of `tol`) from its contour's polygon, where a curve bows off a straight edge.
fn deviation(frame: &[Vec<Point>], closed: &[bool], p: &BezPath, tol: f64) -> f64 {
    let mut subpaths: Vec<BezPath> = Vec::new();
    for el in p.elements() {
        if matches!(el, PathEl::MoveTo(_)) {
            subpaths.push(BezPath::new());
        }
        if let Some(s) = subpaths.last_mut() {
            s.push(*el);
        }
    }
    frame
        .iter()
        .zip(&subpaths)
        .map(|(c, sub)| {
            let segs: Vec<kurbo::PathSeg> = sub.segments().collect();
            let start = match sub.elements().first() {
                Some(PathEl::MoveTo(q)) => *q,
                _ => Point::ORIGIN,
            };
            c.iter()
                .map(|q| {
                    if segs.is_empty() {
                        q.distance(start)
                    } else {
                        segs.iter()
                            .map(|s| s.nearest(*q, 1e-9).distance_sq)
                            .fold(f64::INFINITY, f64::min)
                            .sqrt()
                    }
                })
                .fold(0.0, f64::max)
        })
        .zip(frame.iter().zip(closed).zip(&subpaths))
        .map(|(to_path, ((c, &closed), sub))| {
            let n = c.len();
            let edges: Vec<kurbo::Line> = (0..n)
                .filter(|&k| closed || k + 1 < n)
                .map(|k| kurbo::Line::new(c[k], c[(k + 1) % n]))
                .collect();
            let mut off = 0.0f64;
            kurbo::flatten(sub.elements().iter().copied(), 1e-3 * tol, |el| {
                if let PathEl::MoveTo(q) | PathEl::LineTo(q) = el {
                    let d = edges
                        .iter()
                        .map(|e| e.nearest(q, 1e-12).distance_sq)
                        .fold(f64::INFINITY, f64::min);
                    if d.is_finite() {
                        off = off.max(d.sqrt());
                    }
                }
            });
            to_path.max(off)
        })
        .fold(0.0, f64::max)
}

/// kurbo's optimising fitter on the Hermite spline through a frame's vertices, corners
/// (turns over [`shapemorph::numerics::curves::CORNER_TURN`]) kept: the per-frame alternative measured
/// beside the library's own fit (it gives fewer bytes, but its cost is not bounded: the
/// shape fuzz target found a frame that took it over 20 s).
fn kurbo_fit(points: &[Point], closed: bool, tol: f64, path: &mut BezPath) {
    let pts = shapemorph::numerics::curves::distinct_vertices(points, closed);
    let Some(&first) = pts.first() else {
        return;
    };
    let n = pts.len();
    path.move_to(first);
    if n == 1 {
        if closed {
            path.close_path();
        }
        return;
    }
    let turn = |k: usize| -> f64 {
        let (a, b, c) = (pts[(k + n - 1) % n], pts[k], pts[(k + 1) % n]);
        let (u, v) = (b - a, c - b);
        geom::turning_angle(u, v).abs()
    };
    let corner = shapemorph::numerics::curves::CORNER_TURN;
    let corners: Vec<usize> = if closed {
        (0..n).filter(|&k| n > 2 && turn(k) > corner).collect()
    } else {
        (1..n - 1).filter(|&k| turn(k) > corner).collect()
    };
    if closed && corners.is_empty() {
        let mut ring = pts.clone();
        ring.push(first);
        fit_run(&ring, true, tol, path);
        path.close_path();
        return;
    }
    let mut breaks: Vec<usize> = vec![0];
    breaks.extend(corners.iter().copied().filter(|&k| k != 0));
    let last = if closed { n } else { n - 1 };
    let ends: Vec<usize> = breaks.iter().skip(1).copied().chain([last]).collect();
    for (&a, &b) in breaks.iter().zip(&ends) {
        let run: Vec<Point> = (a..=b).map(|k| pts[k % n]).collect();
        fit_run(&run, false, tol, path);
    }
    if closed {
        path.close_path();
    }
}

/// One run of points (the first already the path's current point) appended as cubics.
fn fit_run(run: &[Point], periodic: bool, tol: f64, path: &mut BezPath) {
    if run.len() == 2 {
        path.line_to(run[1]);
        return;
    }
    let spline = Spline::new(run, periodic);
    if spline.length.is_nan() || spline.length <= 0.0 {
        path.line_to(run[run.len() - 1]);
        return;
    }
    // kurbo's fitter estimates its error from samples of the spline; the vertices are the
    // measure here, so a fit that strays from one is redone with half the accuracy.
    let mut accuracy = tol;
    let mut fitted = fit_to_bezpath_opt(&spline, accuracy);
    for _ in 0..4 {
        let segs: Vec<kurbo::PathSeg> = fitted.segments().collect();
        let worst = run
            .iter()
            .map(|q| {
                segs.iter()
                    .map(|s| kurbo::ParamCurveNearest::nearest(s, *q, 1e-9 * tol).distance_sq)
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
            .sqrt();
        if worst <= tol {
            break;
        }
        accuracy *= 0.5;
        fitted = fit_to_bezpath_opt(&spline, accuracy);
    }
    let start = path.elements().len();
    for el in fitted.elements() {
        match el {
            PathEl::MoveTo(_) => {}
            PathEl::ClosePath => {}
            el => path.push(*el),
        }
    }
    // The fit's ends are the run's ends up to rounding: pin them exactly.
    let end = run[run.len() - 1];
    if path.elements().len() == start {
        path.line_to(end);
    } else if let Some(PathEl::CurveTo(_, _, p) | PathEl::QuadTo(_, p) | PathEl::LineTo(p)) =
        path.elements_mut().last_mut()
    {
        *p = end;
    }
    if !path.elements()[start..].iter().all(PathEl::is_finite) {
        path.truncate(start);
        for p in &run[1..] {
            path.line_to(*p);
        }
    }
}

/// The cubic Hermite spline through some points, parametrised by chord length over
/// `[0, 1]`; tangents are the chord-length-weighted means of the two neighbouring chords'
/// directions (one-sided at the ends of an open run; wrapped when `periodic`, the last
/// point then equal to the first).
struct Spline {
    pts: Vec<Point>,
    tangents: Vec<Vec2>,
    /// Cumulative chord length at every point.
    cum: Vec<f64>,
    length: f64,
}

impl Spline {
    fn new(run: &[Point], periodic: bool) -> Spline {
        let n = run.len();
        let mut cum = Vec::with_capacity(n);
        let mut s = 0.0;
        cum.push(0.0);
        for w in run.windows(2) {
            s += (w[1] - w[0]).hypot();
            cum.push(s);
        }
        let dir = geom::direction;
        let mean = |a: Vec2, b: Vec2| {
            let m = a + b;
            let l = m.hypot();
            if l > 0.0 {
                m / l
            } else {
                b
            }
        };
        let mut tangents = vec![Vec2::ZERO; n];
        for k in 0..n {
            tangents[k] = if k == 0 || k == n - 1 {
                if periodic {
                    mean(dir(run[n - 2], run[n - 1]), dir(run[0], run[1]))
                } else if k == 0 {
                    dir(run[0], run[1])
                } else {
                    dir(run[n - 2], run[n - 1])
                }
            } else {
                mean(dir(run[k - 1], run[k]), dir(run[k], run[k + 1]))
            };
        }
        Spline {
            pts: run.to_vec(),
            tangents,
            cum,
            length: s,
        }
    }

    /// The point and its derivative with respect to the parameter at `t`.
    fn eval(&self, t: f64) -> (Point, Vec2) {
        let n = self.pts.len();
        let s = t.clamp(0.0, 1.0) * self.length;
        let k = match self.cum.binary_search_by(|c| c.total_cmp(&s)) {
            Ok(k) => k.min(n - 2),
            Err(k) => k.saturating_sub(1).min(n - 2),
        };
        let h = self.cum[k + 1] - self.cum[k];
        if h.is_nan() || h <= 0.0 {
            return (self.pts[k], self.tangents[k] * self.length);
        }
        let u = ((s - self.cum[k]) / h).clamp(0.0, 1.0);
        let (p0, p1) = (self.pts[k].to_vec2(), self.pts[k + 1].to_vec2());
        let (m0, m1) = (self.tangents[k] * h, self.tangents[k + 1] * h);
        let (u2, u3) = (u * u, u * u * u);
        let p = p0 * (2.0 * u3 - 3.0 * u2 + 1.0)
            + m0 * (u3 - 2.0 * u2 + u)
            + p1 * (-2.0 * u3 + 3.0 * u2)
            + m1 * (u3 - u2);
        let d = p0 * (6.0 * u2 - 6.0 * u)
            + m0 * (3.0 * u2 - 4.0 * u + 1.0)
            + p1 * (-6.0 * u2 + 6.0 * u)
            + m1 * (3.0 * u2 - 2.0 * u);
        // d/dt = d/du * du/ds * ds/dt.
        (p.to_point(), d * (self.length / h))
    }
}

impl ParamCurveFit for Spline {
    fn sample_pt_tangent(&self, t: f64, _sign: f64) -> CurveFitSample {
        let (p, tangent) = self.eval(t);
        CurveFitSample { p, tangent }
    }

    fn sample_pt_deriv(&self, t: f64) -> (Point, Vec2) {
        self.eval(t)
    }

    fn break_cusp(&self, _: Range<f64>) -> Option<f64> {
        None
    }
}

/// One row: totals over the frames of one morph and one way of writing them.
#[derive(Clone, Copy, Debug, Default)]
struct Row {
    segments: usize,
    bytes: usize,
    worst: f64,
    same_structure: bool,
}

fn structure(p: &BezPath) -> Vec<std::mem::Discriminant<PathEl>> {
    p.elements().iter().map(std::mem::discriminant).collect()
}

fn rows(morph: &ShapeMorph, tol: f64) -> [Row; 3] {
    let ts: Vec<f64> = (0..FRAMES)
        .map(|k| k as f64 / (FRAMES - 1) as f64)
        .collect();
    let frames: Vec<Vec<Vec<Point>>> = ts.iter().map(|&t| morph.frame(t)).collect();
    let poly: Vec<BezPath> = ts.iter().map(|&t| morph.frame_path(t)).collect();
    let each: Vec<BezPath> = frames
        .iter()
        .map(|f| {
            let mut p = BezPath::new();
            for (k, c) in f.iter().enumerate() {
                kurbo_fit(c, morph.is_closed(k), tol, &mut p);
            }
            p
        })
        .collect();
    let compatible = morph.frames_bezpath(&ts, tol);
    let closed: Vec<bool> = (0..morph.contour_count())
        .map(|k| morph.is_closed(k))
        .collect();
    let row = |paths: &[BezPath], curves: bool| Row {
        segments: paths.iter().map(|p| p.segments().count()).sum(),
        bytes: paths.iter().map(|p| path_data(p, curves, tol).len()).sum(),
        worst: frames
            .iter()
            .zip(paths)
            .map(|(f, p)| deviation(f, &closed, p, tol))
            .fold(0.0, f64::max),
        same_structure: paths.iter().all(|p| structure(p) == structure(&paths[0])),
    };
    [row(&poly, false), row(&each, true), row(&compatible, true)]
}

/// The results as markdown, and a log line per pair.
pub fn markdown(examples: &Path) -> Result<(String, Vec<String>), String> {
    let pipe = shapemorph::default_pipeline();
    let mut md = String::new();
    let mut log = Vec::new();
    let _ = writeln!(
        md,
        "# Curve frames: polylines, curves fitted frame by frame, curves of one structure\n"
    );
    let _ = writeln!(
        md,
        "Each pair of bundled example shapes (`examples/shapes`) morphs with the default pipeline; \
         {FRAMES} frames (t = 0, 1/{}, ..., 1) are written three ways: as polylines (`frame_path`), \
         as cubic Béziers fitted frame by frame by kurbo's optimising fitter (`fit_to_bezpath_opt` \
         on the Hermite spline through the vertices, corners kept, each fit redone at half the \
         accuracy while a vertex strays), and as cubic Béziers of one command \
         structure for all frames (`frames_bezpath`: shared breaks, a least-squares cubic per run, \
         split until every frame fits), the structure an animated SVG needs for the browser to \
         interpolate between keyframes. The tolerance is {RELATIVE_TOLERANCE} of the diagonal of \
         the two shapes' joint bounding box. Bytes: the SVG path data as the CLI writes it (compact relative commands; polylines at \
         3 decimals, curves at the fewest decimals that keep the rounding within a tenth of the \
         tolerance), summed over the frames. Worst: the largest distance between a frame and its path, both ways (any \
         frame vertex from the path, any point of the path from the frame's polygon), over the \
         tolerance.\n",
        FRAMES - 1
    );
    let _ = writeln!(
        md,
        "| pair | frame vertices | polyline bytes | per-frame curves: segments | bytes | worst / tol | one structure | one-structure curves: segments | bytes | worst / tol |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|");
    let mut bar = shapemorph_svg::Progress::new(PAIRS.len() as u64, "curves");
    for (a, b) in PAIRS {
        bar.inc(1);
        let (sa, sb) = (load(examples, a, 0.0)?, load(examples, b, 0.0)?);
        let bb = sa.bounding_box().union(sb.bounding_box());
        let tol = RELATIVE_TOLERANCE * (bb.width().hypot(bb.height()));
        let morph = pipe
            .morph_shapes(&sa, &sb)
            .map_err(|e| format!("{a} -> {b}: {e}"))?;
        let [poly, each, comp] = rows(&morph, tol);
        let _ = writeln!(
            md,
            "| {a} → {b} | {} | {} | {} | {} | {:.2} | {} | {} | {} | {:.2} |",
            morph.vertex_count(),
            poly.bytes,
            each.segments,
            each.bytes,
            each.worst / tol,
            if each.same_structure { "yes" } else { "no" },
            comp.segments,
            comp.bytes,
            comp.worst / tol
        );
        log.push(format!(
            "{a} -> {b}: polyline {} B, per-frame {} B, one structure {} B (same structure: {})",
            poly.bytes, each.bytes, comp.bytes, comp.same_structure
        ));
        if !comp.same_structure {
            return Err(format!("{a} -> {b}: the compatible fit changed structure"));
        }
    }
    let _ = writeln!(
        md,
        "\n'one structure' says whether the per-frame fits happen to share their commands (they \
         must, for an animated SVG); the one-structure fit always does.\n\nRegenerate: `cargo run \
         --release -p shapemorph-bench --bin eval -- curves`"
    );
    Ok((md, log))
}
/// Runs the experiment (`eval curves`) and writes its report.
pub fn run(args: &Args) -> Res<()> {
    let dir = args.examples();
    let (md, log) = markdown(&dir)?;
    for line in log {
        eprintln!("curves: {line}");
    }
    write(args, "curves.md", &md)
}

//! Frame strips of shapes of several contours (`eval strips-multi`): for each pair of bundled
//! example shapes, five in-betweens of the default pipeline and of the flubber-style baseline
//! (`flubber_pipeline()` with flubber's piece order, [`Centroid`]), filled with the morph's
//! fill rule; and frame checks of every morph (contours that cross, holes that leave their
//! parent, contours that cross themselves, how far each contour turns, how far the frames
//! reach outside the two shapes' bounding boxes).
//!
//! The drawn polygons are simplified (Ramer-Douglas-Peucker, [`TOLERANCE`] of a pixel of the
//! drawing; vertex 0 of every contour kept) to keep the file small; the checks use the full
//! frames.

use std::fmt::Write as _;
use std::path::Path;

use kurbo::{Affine, Point, Rect};
use shapemorph::{Contour, Pipeline, Shape, ShapeMorph};

use crate::experiments::{Args, Res};
use crate::geometry::{best_turn, crossing_pairs, self_intersects, winding_number};
use crate::methods::centroid::Centroid;
use crate::report::write;
use shapemorph::numerics::geom;

/// One strip: source and target file stems in the examples folder, and a turn (degrees,
/// about the centre of its bounding box) applied to the target after reading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairSpec {
    /// File stem of the source shape.
    pub source: &'static str,
    /// File stem of the target shape.
    pub target: &'static str,
    /// Turn of the target, degrees.
    pub turn: f64,
}

const fn pair(source: &'static str, target: &'static str, turn: f64) -> PairSpec {
    PairSpec {
        source,
        target,
        turn,
    }
}

/// The strips drawn by `eval strips-multi`, in order.
pub const PAIRS: [PairSpec; 8] = [
    pair("ring", "ring-square", 0.0),
    pair("keyhole", "ring", 0.0),
    pair("face", "face-wink", 0.0),
    pair("digit-8", "digit-8", 180.0),
    pair("digit-0", "digit-8", 0.0),
    pair("letter-B", "letter-P", 0.0),
    pair("letter-a-umlaut", "letter-a", 0.0),
    pair("exclamation", "letter-i", 0.0),
];

/// The in-betweens drawn.
pub const TIMES: [f64; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];

/// Frames of the checks (t = 0, 0.05, ..., 1).
pub const CHECK_FRAMES: usize = 21;

/// The two methods compared: label and pipeline. The baseline is flubber's method as `eval
/// multi` runs it: `flubber_pipeline()` with flubber's piece order ([`Centroid`]); its parts
/// are placed as the default pipeline's are ([`shapemorph::Placement::Follow`]), which spares
/// it the holes that a placement of every piece on its own lets out.
#[must_use]
pub fn methods() -> Vec<(&'static str, Pipeline)> {
    let mut flubber = shapemorph::flubber_pipeline();
    flubber.assigner = std::sync::Arc::new(Centroid::default());
    vec![
        ("default", shapemorph::default_pipeline()),
        ("flubber-style", flubber),
    ]
}

/// Reads `DIR/NAME.svg` as a shape (every subpath, the file's fill rule), turned by `turn`
/// degrees about the centre of its bounding box.
pub fn load(dir: &Path, name: &str, turn: f64) -> Result<Shape, String> {
    let file = dir.join(format!("{name}.svg"));
    let data = std::fs::read(&file).map_err(|e| format!("{}: {e}", file.display()))?;
    let shape = shapemorph_svg::read_svg(&data)
        .and_then(|i| i.shape())
        .map_err(|e| format!("{}: {e}", file.display()))?;
    if turn == 0.0 {
        return Ok(shape);
    }
    let c = shape.bounding_box().center();
    let a = Affine::rotate_about(turn.to_radians(), c);
    let contours = shape
        .contours()
        .iter()
        .map(|k| Contour::from_bezpath_as(&(a * k.to_bezpath()), k.is_closed()))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| format!("{name} turned: {e}"))?;
    Shape::from_contours_with_rule(contours, shape.fill_rule())
        .map_err(|e| format!("{name} turned: {e}"))
}

/// What the frame checks of one morph found, over [`CHECK_FRAMES`] frames.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Checks {
    /// Frames in which two contours touch or cross, and the first such frame's time and
    /// contour pair.
    pub crossing_frames: usize,
    pub first_crossing: Option<(f64, usize, usize)>,
    /// Frames in which a hole (of the source, or of the target for a hole that appears) has a
    /// vertex outside the contour it is a hole of, and the first such frame's time and hole.
    pub escaped_frames: usize,
    pub first_escape: Option<(f64, usize)>,
    /// Frames in which some contour crosses itself.
    pub self_crossing_frames: usize,
    /// The turn of every paired contour from t = 0 to t = 1 (degrees, by the least-squares
    /// fit of its corresponding vertices), by frame contour.
    pub turns: Vec<(usize, f64)>,
    /// How far any frame vertex lies outside the union of the bounding boxes of frames 0 and
    /// 1, over the larger side of that union, and the first frame time of the farthest.
    pub excursion: f64,
    pub excursion_at: f64,
    /// The pairing, `SOURCE=TARGET` with `-` for no partner, by frame contour.
    pub pairs: String,
}

/// Whether every vertex of `p` is the same point (a vanished contour).
fn degenerate(p: &[Point]) -> bool {
    p.first()
        .is_none_or(|a| p.iter().all(|q| (*q - *a).hypot() < 1e-9))
}

/// Frame checks of `morph` (see [`Checks`]).
#[must_use]
pub fn check(morph: &ShapeMorph) -> Checks {
    let pairs = morph.pairs();
    let (src, tgt) = (morph.source().shape(), morph.target().shape());
    let frame_of = |source: bool, i: usize| {
        pairs.iter().position(|p| {
            if source {
                p.source == Some(i)
            } else {
                p.source.is_none() && p.target == Some(i)
            }
        })
    };
    // (hole, parent) as frame contours; a hole that appears is checked against the frame
    // contour its target parent belongs to.
    let nested: Vec<(usize, usize)> = pairs
        .iter()
        .enumerate()
        .filter_map(|(k, p)| {
            let parent = match (p.source, p.target) {
                (Some(i), _) if src.is_hole(i) => frame_of(true, src.parent(i)?),
                (None, Some(j)) if tgt.is_hole(j) => {
                    let q = tgt.parent(j)?;
                    pairs
                        .iter()
                        .position(|pp| pp.target == Some(q))
                        .or_else(|| frame_of(false, q))
                }
                _ => None,
            }?;
            Some((k, parent))
        })
        .collect();
    let mut c = Checks::default();
    let (f0, f1) = (morph.frame(0.0), morph.frame(1.0));
    // Vanished contours (a point) left out: a part that appears is not yet there at t = 0.
    let ends = bounds(
        f0.iter()
            .chain(f1.iter())
            .filter(|c| !degenerate(c))
            .flatten(),
    );
    let size = ends.width().max(ends.height()).max(1e-9);
    let mut frame = Vec::new();
    for f in 0..CHECK_FRAMES {
        let t = f as f64 / (CHECK_FRAMES - 1) as f64;
        morph.frame_into(t, &mut frame);
        let live: Vec<usize> = (0..frame.len())
            .filter(|&k| morph.is_closed(k) && !degenerate(&frame[k]))
            .collect();
        let polys: Vec<Vec<Point>> = live.iter().map(|&k| frame[k].clone()).collect();
        let crossings = crossing_pairs(&polys);
        if let Some(&(a, b)) = crossings.first() {
            c.crossing_frames += 1;
            c.first_crossing.get_or_insert((t, live[a], live[b]));
        }
        let escaped = nested.iter().find(|&&(h, p)| {
            live.contains(&h)
                && live.contains(&p)
                && frame[h].iter().any(|q| winding_number(&frame[p], *q) == 0)
        });
        if let Some(&(h, _)) = escaped {
            c.escaped_frames += 1;
            c.first_escape.get_or_insert((t, h));
        }
        c.self_crossing_frames += usize::from(polys.iter().any(|p| self_intersects(p)));
        for q in live.iter().flat_map(|&k| &frame[k]) {
            let dx = (ends.x0 - q.x).max(q.x - ends.x1).max(0.0);
            let dy = (ends.y0 - q.y).max(q.y - ends.y1).max(0.0);
            let e = dx.hypot(dy) / size;
            if e > c.excursion + 1e-12 {
                c.excursion = e;
                c.excursion_at = t;
            }
        }
    }
    let side = |v: Option<usize>| v.map_or("-".to_owned(), |i| i.to_string());
    c.pairs = pairs
        .iter()
        .map(|p| format!("{}={}", side(p.source), side(p.target)))
        .collect::<Vec<_>>()
        .join(",");
    c.turns = pairs
        .iter()
        .enumerate()
        .filter(|(_, p)| p.source.is_some() && p.target.is_some())
        .map(|(k, _)| (k, best_turn(&f0[k], &f1[k])))
        .collect();
    c
}

/// A coordinate with two decimals, without a negative zero.
fn num(v: f64) -> String {
    let s = format!("{v:.2}");
    if s == "-0.00" {
        "0.00".into()
    } else {
        s
    }
}

/// The bounding box of `points` (empty for none).
fn bounds<'a>(points: impl IntoIterator<Item = &'a Point>) -> Rect {
    points
        .into_iter()
        .fold(None::<Rect>, |r, q| {
            Some(r.map_or(Rect::from_points(*q, *q), |r| r.union_pt(*q)))
        })
        .unwrap_or_default()
}

/// An angle in whole degrees, without a negative zero.
fn degrees(v: f64) -> String {
    let s = format!("{v:.0}");
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// The longer log line: the pairing, every paired contour's turn, and the excursion.
fn details(c: &Checks) -> String {
    let turns: Vec<String> = c
        .turns
        .iter()
        .map(|(k, a)| format!("{k}: {}°", degrees(*a)))
        .collect();
    format!(
        "pairs {}; turns {}; farthest outside at t = {}",
        c.pairs,
        turns.join(", "),
        c.excursion_at
    )
}

/// The checks in three short lines, for the strip's label column and the log.
fn summary(c: &Checks) -> [String; 3] {
    let n = CHECK_FRAMES;
    let worst = c
        .turns
        .iter()
        .map(|t| t.1)
        .max_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(0.0);
    [
        format!(
            "crossings {}/{n}, holes out {}/{n}",
            c.crossing_frames, c.escaped_frames
        ),
        format!(
            "self-crossings {}/{n}, max turn {}°",
            c.self_crossing_frames,
            degrees(worst)
        ),
        format!("outside the end frames' box {:.0}%", 100.0 * c.excursion),
    ]
}

const CELL: f64 = 130.0;
const LABEL: f64 = 190.0;
const TOP: f64 = 30.0;
const PAD: f64 = 8.0;
const STYLE: [(&str, &str); 2] = [("#c6dbef", "#08519c"), ("#fdd0a2", "#a63603")];

/// The simplification tolerance of the drawn polygons, in pixels of the drawing.
pub const TOLERANCE: f64 = 0.05;

/// Which vertices of the closed polygon `p` the Ramer-Douglas-Peucker simplification with
/// tolerance `tol` keeps (vertex 0 always; vertex 0 and the vertex farthest from it split the
/// ring into two chains).
fn keep(p: &[Point], tol: f64) -> Vec<bool> {
    let n = p.len();
    let mut kept = vec![false; n];
    if n == 0 {
        return kept;
    }
    kept[0] = true;
    let far = (1..n)
        .max_by(|&a, &b| {
            (p[a] - p[0])
                .hypot2()
                .total_cmp(&(p[b] - p[0]).hypot2())
                .then(b.cmp(&a))
        })
        .unwrap_or(0);
    if far == 0 {
        return kept;
    }
    kept[far] = true;
    // Chains as index ranges [i, j] with j up to n (n is vertex 0 again).
    let split = |i: usize, j: usize, (): &mut ()| -> Option<usize> {
        if j <= i + 1 {
            return None;
        }
        let (a, b) = (p[i], p[j % n]);
        let ab = b - a;
        let len = ab.hypot();
        let dist = |q: Point| {
            if len < 1e-12 {
                (q - a).hypot()
            } else {
                ab.cross(q - a).abs() / len
            }
        };
        let (mut worst, mut at) = (0.0f64, i);
        for (k, q) in p.iter().enumerate().take(j).skip(i + 1) {
            let d = dist(*q);
            if d > worst {
                worst = d;
                at = k;
            }
        }
        (worst > tol).then_some(at)
    };
    for (i, j) in [(0usize, far), (far, n)] {
        for k in geom::douglas_peucker(i, j, None, &split) {
            kept[k] = true;
        }
    }
    kept
}

/// One frame as path data (closed contours closed; vanished contours left out), placed by
/// `place`, and the places of every drawn contour's vertex 0.
fn frame_data(
    morph: &ShapeMorph,
    frame: &[Vec<Point>],
    place: impl Fn(Point) -> Point,
) -> (String, Vec<Point>) {
    let mut d = String::new();
    let mut starts = Vec::new();
    for (k, c) in frame.iter().enumerate() {
        if degenerate(c) {
            continue;
        }
        let placed: Vec<Point> = c.iter().map(|q| place(*q)).collect();
        let kept = if morph.is_closed(k) {
            keep(&placed, TOLERANCE)
        } else {
            vec![true; placed.len()]
        };
        for (i, p) in placed.iter().enumerate().filter(|(i, _)| kept[*i]) {
            if i == 0 {
                starts.push(*p);
            }
            let _ = write!(
                d,
                "{}{},{}",
                if i == 0 { "M" } else { " " },
                num(p.x),
                num(p.y)
            );
        }
        if morph.is_closed(k) {
            d.push('Z');
        }
    }
    (d, starts)
}

/// One strip's pair and its morphs: method label, morph, checks.
type Row<'a> = (PairSpec, Vec<(&'a str, ShapeMorph, Checks)>);

/// The strips of `pairs` read from `dir` as one SVG document, and a log line per morph
/// (pair, method, checks). Pairs whose files are missing are skipped with a note in the log;
/// none found is an error.
pub fn strips_svg(dir: &Path, pairs: &[PairSpec]) -> Result<(String, Vec<String>), String> {
    let methods = methods();
    let mut log = Vec::new();
    let mut rows: Vec<Row<'_>> = Vec::new();
    for &spec in pairs {
        let (a, b) = match (
            load(dir, spec.source, 0.0),
            load(dir, spec.target, spec.turn),
        ) {
            (Ok(a), Ok(b)) => (a, b),
            (Err(e), _) | (_, Err(e)) => {
                log.push(format!("skipped: {e}"));
                continue;
            }
        };
        let mut morphs = Vec::new();
        for (label, p) in &methods {
            let m = p
                .morph_shapes(&a, &b)
                .map_err(|e| format!("{} -> {}: {label}: {e}", spec.source, spec.target))?;
            let c = check(&m);
            morphs.push((*label, m, c));
        }
        rows.push((spec, morphs));
    }
    if rows.is_empty() {
        return Err(format!(
            "none of the example pairs found in {} ({})",
            dir.display(),
            log.join("; ")
        ));
    }
    let n_rows = rows.len() * methods.len();
    let mut svg = String::new();
    let _ = write!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {} {}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/>"#,
        num(LABEL + CELL * TIMES.len() as f64),
        num(TOP + CELL * n_rows as f64 + 10.0)
    );
    for (k, t) in TIMES.iter().enumerate() {
        let _ = write!(
            svg,
            r#"<text x="{}" y="20" text-anchor="middle">t = {t}</text>"#,
            num(LABEL + CELL * (k as f64 + 0.5))
        );
    }
    let mut row = 0usize;
    for (spec, morphs) in &rows {
        let frames: Vec<Vec<Vec<Vec<Point>>>> = morphs
            .iter()
            .map(|(_, m, _)| TIMES.iter().map(|t| m.frame(*t)).collect())
            .collect();
        // One box for both methods' frames, so the rows compare at one scale.
        let bbox = bounds(frames.iter().flatten().flatten().flatten());
        let scale = (CELL - 2.0 * PAD) / bbox.width().max(bbox.height()).max(1e-9);
        let inset = Point::new(
            (CELL - 2.0 * PAD - bbox.width() * scale) / 2.0,
            (CELL - 2.0 * PAD - bbox.height() * scale) / 2.0,
        );
        let name = if spec.turn == 0.0 {
            format!("{} → {}", spec.source, spec.target)
        } else {
            format!("{} → {} turned {}°", spec.source, spec.target, spec.turn)
        };
        if row > 0 {
            let _ = write!(
                svg,
                r##"<line x1="0" y1="{y}" x2="{}" y2="{y}" stroke="#bbb"/>"##,
                num(LABEL + CELL * TIMES.len() as f64),
                y = num(TOP + CELL * row as f64)
            );
        }
        for (mi, ((label, m, c), frames)) in morphs.iter().zip(&frames).enumerate() {
            let y0 = TOP + CELL * row as f64;
            let (fill, stroke) = STYLE[mi % STYLE.len()];
            if mi == 0 {
                let _ = write!(
                    svg,
                    r#"<text x="8" y="{}" font-weight="bold">{name}</text>"#,
                    num(y0 + 22.0)
                );
            }
            let lines = summary(c);
            log.push(format!(
                "{name}: {label}: {}; {}",
                lines.join(", "),
                details(c)
            ));
            let _ = write!(
                svg,
                r#"<text x="8" y="{}" fill="{stroke}">{label}</text>"#,
                num(y0 + CELL / 2.0)
            );
            for (i, line) in lines.iter().enumerate() {
                let _ = write!(
                    svg,
                    r##"<text x="8" y="{}" font-size="9" fill="#555">{line}</text>"##,
                    num(y0 + CELL / 2.0 + 14.0 + 11.0 * i as f64)
                );
            }
            for (k, f) in frames.iter().enumerate() {
                let x0 = LABEL + CELL * k as f64 + PAD + inset.x;
                let yy = y0 + PAD + inset.y;
                let (d, starts) = frame_data(m, f, |q| {
                    Point::new(x0 + (q.x - bbox.x0) * scale, yy + (q.y - bbox.y0) * scale)
                });
                let _ = write!(
                    svg,
                    r#"<path d="{d}" fill="{fill}" fill-rule="{}" stroke="{stroke}" stroke-width="1"/>"#,
                    m.fill_rule()
                );
                // Vertex 0 of every contour, so that a contour's turn shows.
                for p in starts {
                    let _ = write!(
                        svg,
                        r##"<circle cx="{}" cy="{}" r="2" fill="#d62728"/>"##,
                        num(p.x),
                        num(p.y)
                    );
                }
            }
            row += 1;
        }
    }
    svg.push_str("</svg>\n");
    Ok((svg, log))
}

/// Runs the experiment (`eval strips-multi`) and writes its report.
pub fn run(args: &Args) -> Res<()> {
    let dir = args.examples();
    let (svg, log) = strips_svg(&dir, &PAIRS)?;
    for line in log {
        eprintln!("strips-multi: {line}");
    }
    write(args, "multi-strips.svg", &svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn examples() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/shapes")
    }

    #[test]
    fn a_ring_into_a_square_frame_keeps_its_hole() {
        let pairs = [pair("ring", "ring-square", 0.0)];
        let (svg, log) = strips_svg(&examples(), &pairs).unwrap();
        assert_eq!(svg.matches("<path ").count(), 2 * TIMES.len());
        assert!(svg.contains(r#"fill-rule="nonzero""#));
        assert!(log[0].contains("holes out 0/21"), "{log:?}");
        // Deterministic.
        assert_eq!(strips_svg(&examples(), &pairs).unwrap().0, svg);
    }

    #[test]
    fn a_turned_shape_is_read_turned_and_missing_files_are_skipped() {
        let a = load(&examples(), "digit-8", 0.0).unwrap();
        let b = load(&examples(), "digit-8", 180.0).unwrap();
        assert_eq!(a.len(), b.len());
        assert!((a.area() - b.area()).abs() < 1e-6 * a.area().abs());
        // The upper counter moves to the bottom.
        let top = |s: &Shape, i: usize| s.contour(i).to_bezpath().control_box().center().y;
        assert!(top(&a, 1) < top(&a, 2) && top(&b, 1) > top(&b, 2));
        assert!(b.is_hole(1) && b.is_hole(2));
        let e = strips_svg(&examples(), &[pair("no-such-shape", "ring", 0.0)]).unwrap_err();
        assert!(e.contains("no-such-shape"), "{e}");
    }

    #[test]
    fn simplification_keeps_corners_and_vertex_zero() {
        // A square with extra points on its edges.
        let mut p = Vec::new();
        for k in 0..40 {
            let u = f64::from(k % 10) * 10.0;
            p.push(match k / 10 {
                0 => Point::new(u, 0.0),
                1 => Point::new(100.0, u),
                2 => Point::new(100.0 - u, 100.0),
                _ => Point::new(0.0, 100.0 - u),
            });
        }
        p.rotate_left(5);
        let kept: Vec<Point> = p
            .iter()
            .zip(keep(&p, 0.05))
            .filter_map(|(q, k)| k.then_some(*q))
            .collect();
        assert_eq!(kept.len(), 5, "{kept:?}");
        assert_eq!(kept[0], p[0]);
        for c in [(0.0, 0.0), (100.0, 0.0), (100.0, 100.0), (0.0, 100.0)] {
            assert!(kept.contains(&Point::new(c.0, c.1)));
        }
    }

    #[test]
    fn numbers_have_two_decimals_and_no_negative_zero() {
        assert_eq!(num(-0.001), "0.00");
        assert_eq!(num(1.005_1), "1.01");
        assert_eq!(num(-2.5), "-2.50");
    }
}

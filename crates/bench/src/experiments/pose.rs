//! The pose experiment (`eval pose`): do shapes drawn in one frame stay upright, keep their
//! area and extent, and leave a part that is the same at both ends where it is?
//!
//! Pairs: glyph pairs of one font on one baseline (DejaVu Sans Bold: seeded random pairs
//! of lowercase letters, of capitals and of digits, plus a few named ones), the same letters
//! each with the very same dot added (a part identical at both ends), the Font Awesome icons
//! of the datasets folder in file order (each with the next), and MPEG-7 cross-class pairs
//! (the first shape of each class with the next class's). Each pair is morphed with the
//! default pipeline in `keep` and in `free` and looked at in 21 frames (t = 0, 0.05 .. 1):
//! - **turn**: the rotation of the least-squares similarity from the main contour's
//!   vertices at t = 0 to those at t = 1 (the correspondence's own rotation); the main
//!   contour is the paired contour of largest source area;
//! - **area**: the main contour's area in every frame against the linear blend of the end
//!   areas, kept if within 0.8 - 1.25 in every frame;
//! - **reach**: every frame's bounding-box diagonal within 1.15 times the larger end's;
//! - **rest**: for a contour identical at both ends, the largest move of its vertex
//!   centroid over the frames, per the shape's bounding-box diagonal.

use std::fmt::Write as _;
use std::path::Path;

use kurbo::Affine;
use kurbo::{BezPath, Circle, PathEl, Point, Rect, Shape as _};
use shapemorph::{
    numerics::{one_to_one, Similarity},
    Contour, Pipeline, Pose, Shape,
};
use shapemorph_fixtures::Lcg;

use crate::experiments::{Args, Res};
use crate::geometry::{perimeter, resample, signed_area};
use crate::inputs::glyphs::{dense_outline, glyph_path};
use crate::report::write;
use std::path::PathBuf;

/// Where Debian's `fonts-dejavu-core` puts DejaVu Sans Bold.
pub const DEFAULT_FONT: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";

/// One pair of the experiment.
#[derive(Clone, Debug)]
pub struct PosePair {
    /// Which set it belongs to.
    pub set: &'static str,
    /// A name for the tables.
    pub name: String,
    /// The source shape.
    pub source: Shape,
    /// The target shape.
    pub target: Shape,
}

/// What one morph of a pair did.
#[derive(Clone, Copy, Debug, Default)]
pub struct PoseFigures {
    /// The main contour's turn, degrees in `[0, 180]`.
    pub turn: f64,
    /// The least and the largest area ratio over the frames.
    pub area: (f64, f64),
    /// The largest bounding-box diagonal over the frames, per the larger end's.
    pub reach: f64,
    /// The largest move of a part identical at both ends, per the diagonal (`None` when
    /// the pair has no such part).
    pub rest: Option<f64>,
}

/// The glyph outlines of `chars` in the font file, y down (as SVG), on one baseline.
fn glyphs(font: &Path, chars: &str, notes: &mut Vec<String>) -> Vec<(char, BezPath)> {
    let data = match std::fs::read(font) {
        Ok(d) => d,
        Err(e) => {
            notes.push(format!(
                "font {} cannot be read ({e}): the glyph pairs are skipped",
                font.display()
            ));
            return Vec::new();
        }
    };
    let Ok(face) = ttf_parser::Face::parse(&data, 0) else {
        notes.push(format!("font {} does not parse: skipped", font.display()));
        return Vec::new();
    };
    chars
        .chars()
        .filter_map(|ch| {
            let id = face.glyph_index(ch)?;
            Some((ch, glyph_path(&face, id, true)?))
        })
        .collect()
}

fn svg_shape(path: &Path) -> Result<Shape, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let input = shapemorph_svg::read_svg(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    input
        .shape()
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// A dot of radius `r` at `c`, as a closed path of cubics.
fn dot(c: Point, r: f64) -> BezPath {
    Circle::new(c, r).to_path(1e-3)
}

/// The pairs: glyphs from `font` (when it reads), icons from `datasets/icons`, MPEG-7 from
/// `datasets/mpeg7` (when `datasets` is given and holds them).
#[must_use]
pub fn load(font: &Path, datasets: Option<&Path>, notes: &mut Vec<String>) -> Vec<PosePair> {
    let mut pairs = Vec::new();
    let sets = [
        "abcdefghkmnopqrsuvwxyz",
        "ABCDEFGHKLMNOPRSTUVWXYZ",
        "0123456789",
    ];
    let mut rng = Lcg(26);
    for set in sets {
        let g = glyphs(font, set, notes);
        if g.len() < 2 {
            continue;
        }
        for _ in 0..12 {
            let a = rng.below(0, g.len());
            let mut b = rng.below(0, g.len());
            if b == a {
                b = (a + 1) % g.len();
            }
            push_glyphs(&mut pairs, "glyphs", &g[a], &g[b], None, notes);
        }
    }
    // Named pairs of the review.
    for (x, y) in [
        ('a', 'e'),
        ('B', '8'),
        ('6', '9'),
        ('M', 'W'),
        ('K', 'X'),
        ('i', 'j'),
    ] {
        let g = glyphs(font, &format!("{x}{y}"), notes);
        if g.len() == 2 {
            push_glyphs(&mut pairs, "glyphs", &g[0], &g[1], None, notes);
        }
    }
    // A letter and a dot into another letter and the very same dot.
    let dotted = glyphs(font, "lrnhkbtfo", notes);
    for w in dotted.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let box_ = a.1.bounding_box().union(b.1.bounding_box());
        let r = 0.09 * box_.height();
        let c = Point::new(box_.center().x, box_.y0 - 2.2 * r);
        push_glyphs(&mut pairs, "dotted", a, b, Some(dot(c, r)), notes);
    }
    if let Some(d) = datasets {
        let icons = d.join("icons");
        let mut files: Vec<_> = std::fs::read_dir(&icons)
            .map(|it| {
                it.filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.extension().is_some_and(|x| x == "svg"))
                    .collect()
            })
            .unwrap_or_default();
        files.sort();
        if files.is_empty() {
            notes.push(format!(
                "no icons in {}: the icon pairs are skipped",
                icons.display()
            ));
        }
        for w in files.windows(2) {
            match (svg_shape(&w[0]), svg_shape(&w[1])) {
                (Ok(a), Ok(b)) => pairs.push(PosePair {
                    set: "icons",
                    name: format!("{} -> {}", stem(&w[0]), stem(&w[1])),
                    source: a,
                    target: b,
                }),
                (Err(e), _) | (_, Err(e)) => notes.push(e),
            }
        }
        let mpeg = d.join("mpeg7");
        let mut classes: Vec<String> = std::fs::read_dir(&mpeg)
            .map(|it| {
                it.filter_map(|e| e.ok())
                    .filter_map(|e| {
                        let n = e.file_name().to_string_lossy().into_owned();
                        n.strip_suffix("-1.svg").map(str::to_owned)
                    })
                    .collect()
            })
            .unwrap_or_default();
        classes.sort();
        if classes.is_empty() {
            notes.push(format!(
                "no MPEG-7 shapes in {}: the silhouette pairs are skipped",
                mpeg.display()
            ));
        }
        for k in 0..classes.len() {
            let (a, b) = (&classes[k], &classes[(k + 1) % classes.len()]);
            let (pa, pb) = (
                mpeg.join(format!("{a}-1.svg")),
                mpeg.join(format!("{b}-1.svg")),
            );
            match (svg_shape(&pa), svg_shape(&pb)) {
                (Ok(x), Ok(y)) => pairs.push(PosePair {
                    set: "mpeg7",
                    name: format!("{a}-1 -> {b}-1"),
                    source: x,
                    target: y,
                }),
                (Err(e), _) | (_, Err(e)) => notes.push(e),
            }
        }
    } else {
        notes.push("no --datasets PATH: the icon and MPEG-7 pairs are skipped".to_owned());
    }
    pairs
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

fn push_glyphs(
    pairs: &mut Vec<PosePair>,
    set: &'static str,
    a: &(char, BezPath),
    b: &(char, BezPath),
    extra: Option<BezPath>,
    notes: &mut Vec<String>,
) {
    let with = |p: &BezPath| {
        let mut p = p.clone();
        if let Some(e) = &extra {
            p.extend(e.iter());
        }
        Shape::from_bezpath(&p)
    };
    match (with(&a.1), with(&b.1)) {
        (Ok(x), Ok(y)) => pairs.push(PosePair {
            set,
            name: format!(
                "{} -> {}{}",
                a.0,
                b.0,
                if extra.is_some() { " (dot)" } else { "" }
            ),
            source: x,
            target: y,
        }),
        (Err(e), _) | (_, Err(e)) => notes.push(format!("glyph {} or {}: {e}", a.0, b.0)),
    }
}

fn bbox(frame: &[Vec<Point>]) -> Rect {
    let mut r: Option<Rect> = None;
    for p in frame.iter().flatten() {
        let q = Rect::from_points(*p, *p);
        r = Some(r.map_or(q, |r| r.union(q)));
    }
    r.unwrap_or(Rect::ZERO)
}

fn diag(r: Rect) -> f64 {
    r.width().hypot(r.height())
}

fn mean(p: &[Point]) -> Point {
    let n = p.len().max(1) as f64;
    let s = p.iter().fold((0.0, 0.0), |a, q| (a.0 + q.x, a.1 + q.y));
    Point::new(s.0 / n, s.1 / n)
}

/// Whether two closed outlines are the same geometry: the same flattened points.
fn same_outline(a: &BezPath, b: &BezPath) -> bool {
    let pts = |p: &BezPath| -> Vec<Point> {
        let mut v = Vec::new();
        kurbo::flatten(p.iter(), 1e-3, |el| {
            if let PathEl::MoveTo(q) | PathEl::LineTo(q) = el {
                v.push(q);
            }
        });
        v
    };
    let (x, y) = (pts(a), pts(b));
    x.len() == y.len() && x.iter().zip(&y).all(|(p, q)| (*p - *q).hypot() < 1e-9)
}

/// Morphs one pair under `pose`, 21 frames.
///
/// # Errors
/// The pipeline's error, as text.
pub fn measure(pipeline: &Pipeline, pair: &PosePair) -> Result<PoseFigures, String> {
    let morph = pipeline
        .morph_shapes(&pair.source, &pair.target)
        .map_err(|e| e.to_string())?;
    let frames: Vec<Vec<Vec<Point>>> = (0..=20).map(|k| morph.frame(f64::from(k) / 20.0)).collect();
    let pairs = morph.pairs();
    let ss = pair.source.contours();
    let main = (0..pairs.len())
        .filter(|&k| pairs[k].source.is_some() && pairs[k].target.is_some())
        .max_by(|&x, &y| {
            let a = |k: usize| ss[pairs[k].source.unwrap_or(0)].signed_area().abs();
            a(x).total_cmp(&a(y)).then(y.cmp(&x))
        })
        .ok_or("no paired contour")?;
    let (f0, f1) = (&frames[0], &frames[20]);
    let turn = Similarity::fit(&f0[main], &f1[main]).map_or(0.0, |s| s.rotation.abs().to_degrees());
    let (a0, a1) = (signed_area(&f0[main]).abs(), signed_area(&f1[main]).abs());
    let mut lo = f64::INFINITY;
    let mut hi = 0.0f64;
    for (k, f) in frames.iter().enumerate() {
        let t = k as f64 / 20.0;
        let blend = a0 + t * (a1 - a0);
        if blend > 0.0 {
            let r = signed_area(&f[main]).abs() / blend;
            lo = lo.min(r);
            hi = hi.max(r);
        }
    }
    let end = diag(bbox(f0)).max(diag(bbox(f1)));
    let reach = frames.iter().map(|f| diag(bbox(f))).fold(0.0, f64::max) / end;
    let ts = pair.target.contours();
    let mut rest: Option<f64> = None;
    for (k, p) in pairs.iter().enumerate() {
        let (Some(i), Some(j)) = (p.source, p.target) else {
            continue;
        };
        if same_outline(&ss[i].to_bezpath(), &ts[j].to_bezpath()) {
            let c0 = mean(&f0[k]);
            let m = frames
                .iter()
                .map(|f| (mean(&f[k]) - c0).hypot())
                .fold(0.0, f64::max)
                / end;
            rest = Some(rest.map_or(m, |r: f64| r.max(m)));
        }
    }
    Ok(PoseFigures {
        turn,
        area: (lo, hi),
        reach,
        rest,
    })
}

/// The outline of a one-contour shape as a polygon (curves flattened finely).
fn outline(shape: &Shape) -> Option<Vec<Point>> {
    let v = dense_outline(shape.contours().first()?);
    (v.len() >= 3).then_some(v)
}

/// Share of one-to-one feature pairs within 2.5% of the target perimeter of their true
/// image, and the pairs counted, for copies of `outlines` turned by up to `turn` degrees
/// (either way), scaled by 0.5 - 2, moved by up to 200 and resampled to 250 - 900 vertices
/// from another start.
#[must_use]
pub fn copies(pipeline: &Pipeline, outlines: &[Vec<Point>], turn: f64) -> (f64, usize) {
    let (mut good, mut all) = (0usize, 0usize);
    for (k, src) in outlines.iter().enumerate() {
        let mut rng = Lcg(4000 + k as u64);
        let count = rng.below(250, 900);
        let phase = rng.next_f64() * count as f64;
        let clean = resample(src, count, phase);
        let sim = Affine::translate((rng.range(-200.0, 200.0), rng.range(-200.0, 200.0)))
            * Affine::rotate(rng.range(-turn, turn).to_radians())
            * Affine::scale(rng.range(0.5, 2.0));
        let tgt: Vec<Point> = clean.iter().map(|p| sim * *p).collect();
        let tper = perimeter(&tgt);
        let (Ok(a), Ok(b)) = (Contour::polygon(src), Contour::polygon(&tgt)) else {
            continue;
        };
        let Ok((aa, bb)) = pipeline
            .analyze(&a)
            .and_then(|x| Ok((x, pipeline.analyze(&b)?)))
        else {
            continue;
        };
        let Ok(m) = pipeline.match_analyses(&aa, &bb) else {
            continue;
        };
        for pair in one_to_one(&m.pairs) {
            let truth = sim * aa.feature_point(pair.source).point;
            let e = truth.distance(bb.feature_point(pair.target).point) / tper;
            all += 1;
            good += usize::from(e <= 0.025);
        }
    }
    (100.0 * good as f64 / all.max(1) as f64, all)
}

/// Runs the experiment and returns the report (Markdown).
///
/// # Errors
/// When the default pipeline cannot be built.
pub fn markdown(font: &Path, datasets: Option<&Path>, command: &str) -> Result<String, String> {
    let mut notes = Vec::new();
    let pairs = load(font, datasets, &mut notes);
    if let Some(dir) = std::env::var_os("POSE_DUMP") {
        let dir = Path::new(&dir);
        let _ = std::fs::create_dir_all(dir);
        for p in &pairs {
            let name: String = p
                .name
                .chars()
                .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
                .collect();
            for (end, shape) in [("a", &p.source), ("b", &p.target)] {
                let mut d = BezPath::new();
                for c in shape.contours() {
                    d.extend(c.to_bezpath().iter());
                }
                let svg = format!(
                    "<svg xmlns=\"http://www.w3.org/2000/svg\"><path d=\"{}\"/></svg>\n",
                    d.to_svg()
                );
                let _ = std::fs::write(dir.join(format!("{}-{name}-{end}.svg", p.set)), svg);
            }
        }
    }
    let keep = shapemorph::default_pipeline();
    let free = Pipeline {
        pose: Pose::Free,
        ..keep.clone()
    };
    let results: Vec<[Result<PoseFigures, String>; 2]> = pairs
        .iter()
        .map(|p| [measure(&keep, p), measure(&free, p)])
        .collect();
    let mut md = String::new();
    md.push_str("# Pose: upright, in place, the same size\n\n");
    md.push_str(
        "Pairs drawn in one frame, morphed by the default pipeline with `pose = \"keep\"` (the default) and `\"free\"` (the paper's invariance), 21 frames each. 'turn <= 15' is the share of pairs whose main contour (the paired contour of largest area) turns at most 15 degrees from t = 0 to t = 1 (the rotation of the least-squares similarity between its vertices at the two ends); 'area' the share whose main contour keeps 0.8-1.25 of the blended end areas in every frame; 'reach' the share whose frames stay within 1.15 times the larger end's bounding-box diagonal; 'rest' the largest move of a part identical at both ends (a dot), per the diagonal.\n\n",
    );
    md.push_str("| set | pose | pairs | turn <= 15 | median turn | area 0.8-1.25 | reach <= 1.15 | rest (max) | failed |\n|---|---|---|---|---|---|---|---|---|\n");
    for set in ["glyphs", "dotted", "icons", "mpeg7"] {
        for (w, pose) in ["keep", "free"].iter().enumerate() {
            let rows: Vec<&PoseFigures> = pairs
                .iter()
                .zip(&results)
                .filter(|(p, _)| p.set == set)
                .filter_map(|(_, r)| r[w].as_ref().ok())
                .collect();
            let failed = pairs
                .iter()
                .zip(&results)
                .filter(|(p, r)| p.set == set && r[w].is_err())
                .count();
            if rows.is_empty() && failed == 0 {
                continue;
            }
            let n = rows.len().max(1) as f64;
            let pct = |f: &dyn Fn(&PoseFigures) -> bool| {
                100.0 * rows.iter().filter(|r| f(r)).count() as f64 / n
            };
            let mut turns: Vec<f64> = rows.iter().map(|r| r.turn).collect();
            turns.sort_by(f64::total_cmp);
            let median = turns.get(turns.len() / 2).copied().unwrap_or(0.0);
            let rest = rows
                .iter()
                .filter_map(|r| r.rest)
                .fold(None, |a: Option<f64>, x| Some(a.map_or(x, |a| a.max(x))));
            let _ = writeln!(
                md,
                "| {set} | {pose} | {} | {:.0}% | {median:.1} | {:.0}% | {:.0}% | {} | {failed} |",
                rows.len(),
                pct(&|r| r.turn <= 15.0),
                pct(&|r| r.area.0 >= 0.8 && r.area.1 <= 1.25),
                pct(&|r| r.reach <= 1.15),
                rest.map_or("-".to_owned(), |r| format!("{:.2}%", 100.0 * r)),
            );
        }
    }
    let outlines: Vec<Vec<Point>> = pairs
        .iter()
        .filter(|p| p.set == "mpeg7")
        .filter_map(|p| outline(&p.source))
        .collect();
    if !outlines.is_empty() {
        md.push_str("\n## Copies: does `keep` still match a turned, scaled, moved copy?\n\nEach MPEG-7 source outline against a copy of itself turned by up to the given angle (either way), scaled by 0.5-2, moved and resampled to 250-900 vertices from another start: the share of one-to-one feature pairs within 2.5% of the perimeter of their true image.\n\n| turn up to | keep | free | pairs (keep) |\n|---|---|---|---|\n");
        for turn in [0.0, 15.0, 30.0] {
            let (k, n) = copies(&keep, &outlines, turn);
            let (f, _) = copies(&free, &outlines, turn);
            let _ = writeln!(md, "| {turn:.0} degrees | {k:.1}% | {f:.1}% | {n} |");
        }
    }
    md.push_str("\n## Every pair (keep / free)\n\n| set | pair | turn | area | reach | rest |\n|---|---|---|---|---|---|\n");
    for (p, r) in pairs.iter().zip(&results) {
        let cell = |f: &dyn Fn(&PoseFigures) -> String| -> String {
            r.iter()
                .map(|x| match x {
                    Ok(v) => f(v),
                    Err(_) => "failed".to_owned(),
                })
                .collect::<Vec<_>>()
                .join(" / ")
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            p.set,
            p.name,
            cell(&|v| format!("{:.1}", v.turn)),
            cell(&|v| format!("{:.2}-{:.2}", v.area.0, v.area.1)),
            cell(&|v| format!("{:.2}", v.reach)),
            cell(&|v| v.rest.map_or("-".into(), |x| format!("{:.2}%", 100.0 * x))),
        );
    }
    for (p, r) in pairs.iter().zip(&results) {
        for x in r {
            if let Err(e) = x {
                notes.push(format!("{} {}: {e}", p.set, p.name));
            }
        }
    }
    if !notes.is_empty() {
        md.push_str("\nNotes:\n");
        for n in &notes {
            let _ = writeln!(md, "- {n}");
        }
    }
    let _ = writeln!(md, "\nRegenerate: `{command}`");
    Ok(md)
}
/// Runs the experiment (`eval pose`) and writes its report.
pub fn run(args: &Args) -> Res<()> {
    let font = args.fonts.clone().map_or_else(
        || PathBuf::from(DEFAULT_FONT),
        |d| d.join("DejaVuSans-Bold.ttf"),
    );
    let mut command =
        String::from("cargo run --release -p shapemorph-bench --bin eval -- pose --datasets PATH");
    if args.fonts.is_some() {
        command.push_str(" --fonts DIR");
    }
    let md = markdown(&font, args.datasets.as_deref(), &command)?;
    println!("{md}");
    write(args, "pose.md", &md)
}

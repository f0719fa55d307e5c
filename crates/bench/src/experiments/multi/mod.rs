//! The multi-contour evaluation: shapes of several contours (font glyphs with counters, dots
//! and umlauts; Font Awesome icons with eyes, patches and separate pieces) against copies of
//! themselves under a known transform, contour reordering and resampling.
//!
//! Three measurements (the protocol is written out in [`PROTOCOL`]):
//! - contour pairing: is every contour paired with its true image;
//! - point accuracy on the rightly paired contours (as the single-contour accuracy run);
//! - rotation morphs (a shape into itself turned by 90° and 180°): do holes stay inside their
//!   parents, do contours stay apart, does the filled area hold.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use kurbo::{Affine, BezPath, ParamCurve, ParamCurveNearest, Point};
use shapemorph::fixtures::Lcg;
use shapemorph::{Contour, Pipeline, Placement, Shape, ShapeAnalysis, ShapeMorph};

use crate::experiments::{Args, Res};
use crate::geometry::{
    add_normal_noise, crossing_pairs, perimeter, random_similarity, resample, signed_area,
    winding_number,
};
use crate::inputs::glyphs::{dense_outline, glyph_path};
use crate::methods::centroid::Centroid;
use crate::report::write;

/// Where Debian's `fonts-liberation` puts its TrueType files.
pub const DEFAULT_FONTS: &str = "/usr/share/fonts/truetype/liberation";

/// The fonts read from the fonts folder.
pub const FONT_FILES: [&str; 2] = ["LiberationSans-Regular.ttf", "LiberationSerif-Regular.ttf"];

/// The characters whose glyphs are tried: printable ASCII and a few accented letters; those of
/// two or more contours are kept.
pub const EXTRA_CHARS: &str = "ÄÖÜäöüÅåØøÆæŒœÉéÇçÑñ";

/// Noise conditions of the pairing and point-accuracy runs: name, the normal noise's
/// standard deviation as a fraction of a perimeter, and whether that is the perimeter of the
/// shape's longest contour for every contour (the same absolute noise on a dot as on its
/// letter, as a scan or a trace gives) rather than each contour's own.
const CONDITIONS: [(&str, f64, bool); 3] = [
    ("clean", 0.0, false),
    ("noise 0.1%", 0.001, false),
    ("noise 0.1% of the longest", 0.001, true),
];

/// The error bound of a "right" feature pair, as a fraction of the target contour's perimeter.
const NEAR: f64 = 0.025;

/// Frames of a rotation morph (t = 0, 0.05, ..., 1).
const FRAMES: usize = 21;

/// A rightly paired contour counts as "matched turned" when the similarity fitted from its
/// features' true images to their partners turns by more than this (degrees).
const TURNED: f64 = 10.0;

/// Contour kinds of the point-accuracy breakdown.
const KINDS: [&str; 4] = [
    "largest outer contour",
    "other outer contours (pieces, dots)",
    "holes",
    "islands in holes",
];

/// The kind of every contour of `s` (an index into [`KINDS`]).
fn kinds(s: &Shape) -> Vec<usize> {
    let largest = (0..s.len()).filter(|&i| s.is_outer(i)).max_by(|&a, &b| {
        s.contour(a)
            .signed_area()
            .abs()
            .total_cmp(&s.contour(b).signed_area().abs())
            .then(b.cmp(&a))
    });
    (0..s.len())
        .map(|i| {
            if Some(i) == largest {
                0
            } else if s.is_hole(i) {
                2
            } else if s.is_outer(i) {
                1
            } else {
                3
            }
        })
        .collect()
}

/// The angle (degrees, in (-180, 180]) by which point list `b` is turned from `a` (least
/// squares, about their centroids; the lists correspond one to one).
fn turn_between(a: &[Point], b: &[Point]) -> f64 {
    let n = a.len().min(b.len());
    if n == 0 {
        return 0.0;
    }
    let ga = a[..n]
        .iter()
        .fold(kurbo::Vec2::ZERO, |s, p| s + p.to_vec2())
        / n as f64;
    let gb = b[..n]
        .iter()
        .fold(kurbo::Vec2::ZERO, |s, p| s + p.to_vec2())
        / n as f64;
    let (mut dot, mut cross) = (0.0, 0.0);
    for (p, q) in a[..n].iter().zip(&b[..n]) {
        let (u, v) = (p.to_vec2() - ga, q.to_vec2() - gb);
        dot += u.dot(v);
        cross += u.cross(v);
    }
    cross.atan2(dot).to_degrees()
}

/// Distance from `q` to the closed polygon `p`.
fn distance_to_polygon(p: &[Point], q: Point) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| {
            kurbo::Line::new(p[i], p[(i + 1) % n])
                .nearest(q, 1e-9)
                .distance_sq
        })
        .fold(f64::INFINITY, f64::min)
        .sqrt()
}

/// A shape's own turn symmetries: rotations about the length centroid of its outlines by
/// `k / n` of a turn (n = 2..=8) that lay every outline over the shape's outlines to within
/// [`SYMMETRY`] of the square root of its filled area on average (an O, an 8, a #, the two
/// bars of an =). The source alone decides them, whatever a method does.
fn symmetries(src: &Shape, dense: &[Vec<Point>]) -> Vec<Symmetry> {
    let (mut sum, mut len) = (kurbo::Vec2::ZERO, 0.0);
    for d in dense {
        for k in 0..d.len() {
            let (p, q) = (d[k], d[(k + 1) % d.len()]);
            let l = p.distance(q);
            sum += l * p.midpoint(q).to_vec2();
            len += l;
        }
    }
    if len.is_nan() || len <= 0.0 {
        return Vec::new();
    }
    let c = (sum / len).to_point();
    let size = src.area().abs().sqrt();
    let thin = |d: &Vec<Point>, most: usize| -> Vec<Point> {
        d.iter().step_by((d.len() / most).max(1)).copied().collect()
    };
    let probes: Vec<Vec<Point>> = dense.iter().map(|d| thin(d, 100)).collect();
    let outlines: Vec<Vec<Point>> = dense.iter().map(|d| thin(d, 1500)).collect();
    let mut out: Vec<(f64, Affine)> = Vec::new();
    for n in 2..=8u32 {
        for k in 1..n {
            let angle = std::f64::consts::TAU * f64::from(k) / f64::from(n);
            if out.iter().any(|(a, _)| (a - angle).abs() < 1e-9) {
                continue;
            }
            let r = Affine::translate(c.to_vec2())
                * Affine::rotate(angle)
                * Affine::translate(-c.to_vec2());
            let (mut total, mut count) = (0.0, 0usize);
            for q in probes.iter().flatten() {
                let m = r * *q;
                total += outlines
                    .iter()
                    .map(|o| distance_to_polygon(o, m))
                    .fold(f64::INFINITY, f64::min);
                count += 1;
            }
            if count > 0 && total / (count as f64) <= SYMMETRY * size {
                out.push((angle, r));
            }
        }
    }
    // Where each contour lands: the contour whose centroid is nearest its turned centroid.
    let centroids: Vec<Point> = dense
        .iter()
        .map(|d| {
            let n = d.len().max(1) as f64;
            d.iter().fold(Point::ORIGIN, |a, p| a + p.to_vec2() / n)
        })
        .collect();
    out.into_iter()
        .map(|(_, r)| Symmetry {
            turn: r,
            onto: centroids
                .iter()
                .map(|c| {
                    let m = r * *c;
                    (0..centroids.len())
                        .min_by(|&a, &b| {
                            centroids[a]
                                .distance(m)
                                .total_cmp(&centroids[b].distance(m))
                        })
                        .unwrap_or(0)
                })
                .collect(),
        })
        .collect()
}

/// See [`symmetries`]: 0.5%.
const SYMMETRY: f64 = 0.005;

/// The protocol, as written into the results.
pub const PROTOCOL: &str = "\
Every shape of two or more contours is matched against a copy of itself under a random \
similarity (rotation in [0, 360°), scale 0.5-2, translation), with its contours listed in a \
random order other than the given one, and every contour flattened (to 1e-5 of its perimeter) \
and resampled by arc length to 250-900 vertices from a random start point; the source keeps \
its curves. The 'noise 0.1%' copy adds Gaussian normal noise of standard deviation 0.1% of \
each contour's perimeter to every vertex; the 'noise 0.1% of the longest' copy adds noise of \
0.1% of the shape's longest contour's perimeter to every contour alike (a dot's outline under \
its letter's absolute noise, as a trace or a scan has it). This mirrors the single-contour accuracy run \
(accuracy.md). Seeds are fixed.\n\n\
*Contour pairing*: a shape counts as right when every source contour is paired with its own \
image; a contour counts as right when it is. *Point accuracy*: for every rightly paired \
contour, every one-to-one feature pair of its morph is scored by the distance between the \
source feature's true image (the known similarity applied to it) and its partner, over the \
target contour's clean perimeter. *Rotation morphs*: each shape into itself turned by 90° and \
by 180° about its bounding-box centre (same contours, same order, same curves), 21 frames \
t = 0, 0.05, ..., 1. A frame keeps the nesting when every nested contour (a hole, or an \
island in a hole) lies inside the frame polygon of its parent (it crosses no edge of it and \
its first vertex has a non-zero winding number); only shapes with nested contours count \
there. A frame is apart when no two frame contours touch or cross (segment tests, a sweep). \
The area deviation is |frame's filled area - source's filled area| / source's filled area, \
the filled area being the outer contours' areas minus the holes' (by the source's \
classification); frame polygons approximate the curves, so t = 0 already differs by the \
flattening (its own column). Shapes whose own contours already touch are left out of the \
two frame checks.\n\n\
Methods: the default pipeline (assigner `procrustes`); the same pipeline with the `index` \
assigner (contour k with contour k, flubber's `interpolateAll`; it cannot get a whole shape \
right, the copy's order never being the source's); the same pipeline with \
flubber's piece order (`bench/centroid`: the pairing of least total squared distance between \
raw area centroids, with no alignment, exhaustive as flubber's `separate`/`combine` do for up \
to 8 pieces); and flubber's whole method (`flubber_pipeline()` with that piece order). The \
rotation morphs compare the default pipeline, the same with `Placement::Independent` (every \
contour placed by its own interpolator), and `flubber_pipeline()` (index pairing, which is \
right there: the contours keep their order).";

/// Where a shape comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Set {
    /// Font glyphs.
    Glyphs,
    /// Font Awesome icons.
    Icons,
}

impl Set {
    fn name(self) -> &'static str {
        match self {
            Set::Glyphs => "glyphs",
            Set::Icons => "icons",
        }
    }
}

/// One input shape.
#[derive(Clone, Debug)]
pub struct Input {
    /// Glyphs or icons.
    pub set: Set,
    /// `Sans 'B'`, `cat`, ...
    pub name: String,
    /// The shape as read (curves kept).
    pub shape: Shape,
}

/// Every input, and what was skipped on the way.
#[derive(Clone, Debug, Default)]
pub struct Inputs {
    /// Shapes of two or more contours.
    pub shapes: Vec<Input>,
    /// Lines saying what was missing or could not be read.
    pub notes: Vec<String>,
    /// Per font, the characters kept.
    pub glyphs_kept: Vec<(String, String)>,
    /// Inputs of a single contour, left out.
    pub single: usize,
}

/// The glyphs of two or more contours of the fonts in `dir` (font units, y up).
fn load_glyphs(dir: &Path, out: &mut Inputs) {
    if !dir.is_dir() {
        out.notes.push(format!(
            "font folder {} is missing: the glyph part is skipped (install Debian's fonts-liberation, or pass --fonts DIR)",
            dir.display()
        ));
        return;
    }
    let chars: Vec<char> = ('!'..='~').chain(EXTRA_CHARS.chars()).collect();
    for file in FONT_FILES {
        let path = dir.join(file);
        let data = match std::fs::read(&path) {
            Ok(d) => d,
            Err(e) => {
                out.notes.push(format!(
                    "font {} cannot be read ({e}): skipped",
                    path.display()
                ));
                continue;
            }
        };
        let face = match ttf_parser::Face::parse(&data, 0) {
            Ok(f) => f,
            Err(e) => {
                out.notes.push(format!(
                    "font {} does not parse ({e}): skipped",
                    path.display()
                ));
                continue;
            }
        };
        let label = file
            .trim_end_matches(".ttf")
            .trim_start_matches("Liberation")
            .trim_end_matches("-Regular")
            .to_owned();
        let mut kept = String::new();
        for ch in chars.iter().copied() {
            let Some(id) = face.glyph_index(ch) else {
                continue;
            };
            let Some(path) = glyph_path(&face, id, false) else {
                continue;
            };
            let name = format!("{label} '{ch}'");
            match Shape::from_bezpath(&path) {
                Ok(s) if s.len() >= 2 => {
                    kept.push(ch);
                    out.shapes.push(Input {
                        set: Set::Glyphs,
                        name,
                        shape: s,
                    });
                }
                Ok(_) => out.single += 1,
                Err(e) => out.notes.push(format!("{name}: not a shape ({e})")),
            }
        }
        out.glyphs_kept.push((label, kept));
    }
}

/// The `d` attribute of the first `<path>` of an SVG file.
fn path_data(svg: &str) -> Option<&str> {
    let at = svg.find("<path")?;
    let rest = &svg[at..];
    let end = rest.find('>')?;
    let tag = &rest[..end];
    let k = tag.find(" d=\"")? + 4;
    let len = tag[k..].find('"')?;
    Some(&tag[k..k + len])
}

/// The icons of two or more contours under `dir` (SVG coordinates, y down).
fn load_icons(dir: &Path, out: &mut Inputs) {
    let mut files: Vec<PathBuf> = match std::fs::read_dir(dir) {
        Ok(rd) => rd
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "svg"))
            .collect(),
        Err(e) => {
            out.notes.push(format!(
                "icon folder {} cannot be read ({e}): the icon part is skipped",
                dir.display()
            ));
            return;
        }
    };
    files.sort();
    for f in files {
        let name = f
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let text = match std::fs::read_to_string(&f) {
            Ok(t) => t,
            Err(e) => {
                out.notes.push(format!("icon {name}: cannot be read ({e})"));
                continue;
            }
        };
        let Some(d) = path_data(&text) else {
            out.notes.push(format!("icon {name}: no <path d=\"...\">"));
            continue;
        };
        let path = match BezPath::from_svg(d) {
            Ok(p) => p,
            Err(e) => {
                out.notes
                    .push(format!("icon {name}: path data does not parse ({e})"));
                continue;
            }
        };
        match Shape::from_bezpath(&path) {
            Ok(s) if s.len() >= 2 => out.shapes.push(Input {
                set: Set::Icons,
                name,
                shape: s,
            }),
            Ok(_) => out.single += 1,
            Err(e) => out.notes.push(format!("icon {name}: not a shape ({e})")),
        }
    }
}

/// Reads the glyphs of the fonts in `fonts` and the icons of `icons`.
#[must_use]
pub fn load(fonts: &Path, icons: &Path) -> Inputs {
    let mut out = Inputs::default();
    load_glyphs(fonts, &mut out);
    if icons.is_dir() {
        load_icons(icons, &mut out);
    } else {
        out.notes.push(format!(
            "icon folder {} is missing: the icon part is skipped",
            icons.display()
        ));
    }
    out
}

/// A copy of a shape and what is known of it.
struct Copy {
    shape: Shape,
    /// `image[i]`: the copy's index of source contour `i`'s image.
    image: Vec<usize>,
    sim: Affine,
    /// The clean perimeter of every contour of the copy.
    perimeters: Vec<f64>,
}

/// The perturbed copy: similarity, a random order other than the given one, new start points
/// and vertices, noise of `noise` times each contour's perimeter (`absolute`: the longest
/// contour's, for every contour).
fn make_copy(
    dense: &[Vec<Point>],
    noise: f64,
    absolute: bool,
    rng: &mut Lcg,
) -> Result<Copy, String> {
    let n = dense.len();
    let longest = dense.iter().map(|c| perimeter(c)).fold(0.0, f64::max);
    let sim = random_similarity(rng);
    let identity: Vec<usize> = (0..n).collect();
    // order[j]: the source contour listed at place j of the copy.
    let mut order = identity.clone();
    while n > 1 && order == identity {
        for k in (1..n).rev() {
            let r = rng.below(0, k + 1);
            order.swap(k, r);
        }
    }
    let mut image = vec![0usize; n];
    let mut contours = Vec::with_capacity(n);
    let mut perimeters = Vec::with_capacity(n);
    for (j, &i) in order.iter().enumerate() {
        image[i] = j;
        let count = rng.below(250, 900);
        let phase = rng.next_f64() * count as f64;
        let clean = resample(&dense[i], count, phase);
        let moved = if noise > 0.0 {
            let unit = if absolute {
                longest
            } else {
                perimeter(&dense[i])
            };
            add_normal_noise(&clean, noise * unit, rng)
        } else {
            clean.clone()
        };
        let pts: Vec<Point> = moved.iter().map(|p| sim * *p).collect();
        let clean_t: Vec<Point> = clean.iter().map(|p| sim * *p).collect();
        perimeters.push(perimeter(&clean_t));
        contours.push(Contour::polygon(&pts).map_err(|e| format!("contour {i} of the copy: {e}"))?);
    }
    let shape = Shape::from_contours(contours).map_err(|e| format!("the copy: {e}"))?;
    Ok(Copy {
        shape,
        image,
        sim,
        perimeters,
    })
}

/// What a contour is, for the failure list.
fn describe(s: &Shape, i: usize) -> String {
    let total: f64 = s
        .contours()
        .iter()
        .map(|c| c.signed_area().abs())
        .sum::<f64>()
        .max(f64::MIN_POSITIVE);
    let role = if s.is_hole(i) {
        "hole"
    } else if s.is_outer(i) {
        "outer"
    } else {
        "nested"
    };
    format!(
        "#{i} ({role}, {:.1}% of the area)",
        100.0 * s.contour(i).signed_area().abs() / total
    )
}

/// Pairing and point-accuracy counts of one method, condition and set.
#[derive(Clone, Copy, Debug, Default)]
struct Pairing {
    shapes: usize,
    shapes_right: usize,
    contours: usize,
    contours_right: usize,
    failed: usize,
    feature_pairs: usize,
    within_1: usize,
    within_near: usize,
    err_sum: f64,
    /// Rightly paired contours whose feature pairs were scored, and those among them whose
    /// features are matched turned by more than [`TURNED`] from the truth.
    scored: usize,
    turned: usize,
    /// The same up to the shape's own symmetries (see [`score_pairing`]).
    sym_shapes_right: usize,
    sym_contours_right: usize,
    sym_feature_pairs: usize,
    sym_within_near: usize,
}

impl Pairing {
    fn add(&mut self, o: &Pairing) {
        self.shapes += o.shapes;
        self.shapes_right += o.shapes_right;
        self.contours += o.contours;
        self.contours_right += o.contours_right;
        self.failed += o.failed;
        self.feature_pairs += o.feature_pairs;
        self.within_1 += o.within_1;
        self.within_near += o.within_near;
        self.err_sum += o.err_sum;
        self.scored += o.scored;
        self.turned += o.turned;
        self.sym_shapes_right += o.sym_shapes_right;
        self.sym_contours_right += o.sym_contours_right;
        self.sym_feature_pairs += o.sym_feature_pairs;
        self.sym_within_near += o.sym_within_near;
    }
}

/// Rotation-morph counts of one method, angle and set.
#[derive(Clone, Copy, Debug, Default)]
struct Rotation {
    morphs: usize,
    failed: usize,
    nest_frames: usize,
    nest_ok: usize,
    apart_frames: usize,
    apart_ok: usize,
    worst: f64,
    worst_sum: f64,
    worst_t0: f64,
}

impl Rotation {
    fn add(&mut self, o: &Rotation) {
        self.morphs += o.morphs;
        self.failed += o.failed;
        self.nest_frames += o.nest_frames;
        self.nest_ok += o.nest_ok;
        self.apart_frames += o.apart_frames;
        self.apart_ok += o.apart_ok;
        self.worst = self.worst.max(o.worst);
        self.worst_sum += o.worst_sum;
        self.worst_t0 = self.worst_t0.max(o.worst_t0);
    }
}

fn pct(a: usize, b: usize) -> String {
    if b == 0 {
        "n/a".into()
    } else {
        format!("{:.1}", 100.0 * a as f64 / b as f64)
    }
}

/// A pipeline of the default stages with another assigner.
fn with_assigner(mut p: Pipeline, a: impl shapemorph::ContourAssigner + 'static) -> Pipeline {
    p.assigner = std::sync::Arc::new(a);
    p
}

/// The methods of the pairing run: name, pipeline, and which analyses it shares (methods of
/// one family have the same sampling, detector and descriptor).
fn pairing_methods() -> Vec<(&'static str, Pipeline, usize)> {
    vec![
        ("default (procrustes)", shapemorph::default_pipeline(), 0),
        (
            "index assigner",
            with_assigner(
                shapemorph::default_pipeline(),
                shapemorph::assign::Index::default(),
            ),
            0,
        ),
        (
            "flubber piece order (bench/centroid)",
            with_assigner(shapemorph::default_pipeline(), Centroid::default()),
            0,
        ),
        (
            "flubber's method (flubber_pipeline + piece order)",
            with_assigner(shapemorph::flubber_pipeline(), Centroid::default()),
            1,
        ),
    ]
}

fn rotation_methods() -> Vec<(&'static str, Pipeline, usize)> {
    let mut independent = shapemorph::default_pipeline();
    independent.contours.placement = Placement::Independent;
    vec![
        (
            "default (placement follow)",
            shapemorph::default_pipeline(),
            0,
        ),
        ("default, placement independent", independent, 0),
        ("flubber_pipeline", shapemorph::flubber_pipeline(), 1),
    ]
}

/// One of a shape's own symmetries (see [`symmetries`]): the turn, and the source contour
/// each contour's turned outline lands on.
#[derive(Clone, Debug)]
struct Symmetry {
    turn: Affine,
    onto: Vec<usize>,
}

/// Scores a morph against the copy: the pairing, and the feature pairs of the right pairs;
/// strictly (the known similarity is the truth) into `t` and `by_kind`, and up to the
/// shape's own symmetries (the truth composed with whichever of them, or none, pairs the
/// most contours right and then gives the least total error) into `t`'s `sym_` counts.
fn score_pairing(
    src: &Shape,
    copy: &Copy,
    morph: &ShapeMorph,
    syms: &[Symmetry],
    t: &mut Pairing,
    mut by_kind: Option<&mut [Pairing; 4]>,
) -> Vec<(usize, Option<usize>)> {
    let kind = kinds(src);
    let n = src.len();
    let identity = Symmetry {
        turn: Affine::IDENTITY,
        onto: (0..n).collect(),
    };
    // Per contour: right or not, and its feature pairs' counts.
    let score = |sym: &Symmetry| -> (Vec<bool>, Vec<Option<Pairing>>) {
        let right: Vec<bool> = (0..n)
            .map(|i| morph.assignment().target_of(i) == Some(copy.image[sym.onto[i]]))
            .collect();
        let mut per_contour: Vec<Option<Pairing>> = vec![None; n];
        for (k, pair) in morph.pairs().iter().enumerate() {
            let (Some(i), Some(j)) = (pair.source, pair.target) else {
                continue;
            };
            if copy.image[sym.onto[i]] != j {
                continue;
            }
            let Some(m) = morph.morph(k) else {
                continue;
            };
            let per = copy.perimeters[j];
            let fps = m.pairs();
            let truths: Vec<Point> = fps
                .iter()
                .map(|fp| copy.sim * (sym.turn * fp.source.point))
                .collect();
            let partners: Vec<Point> = fps.iter().map(|fp| fp.target.point).collect();
            let mut c = Pairing {
                scored: 1,
                ..Pairing::default()
            };
            // Fewer than 3 features say nothing about a turn.
            if truths.len() >= 3 && turn_between(&truths, &partners).abs() > TURNED {
                c.turned = 1;
            }
            for (truth, q) in truths.iter().zip(&partners) {
                let e = truth.distance(*q) / per;
                c.feature_pairs += 1;
                c.err_sum += e;
                c.within_1 += usize::from(e <= 0.01);
                c.within_near += usize::from(e <= NEAR);
            }
            per_contour[i] = Some(c);
        }
        (right, per_contour)
    };
    let (right, per_contour) = score(&identity);
    let mut wrong = Vec::new();
    t.shapes += 1;
    t.contours += n;
    for (i, &r) in right.iter().enumerate() {
        if r {
            t.contours_right += 1;
        } else {
            wrong.push((i, morph.assignment().target_of(i)));
        }
    }
    if wrong.is_empty() {
        t.shapes_right += 1;
    }
    for (i, c) in per_contour.iter().enumerate() {
        if let Some(c) = c {
            t.add(c);
            if let Some(b) = by_kind.as_deref_mut() {
                b[kind[i]].add(c);
            }
        }
    }
    // Up to symmetry: the best of the identity and the shape's own turns.
    let key = |r: &[bool], p: &[Option<Pairing>]| {
        let err: f64 = p.iter().flatten().map(|c| c.err_sum).sum();
        (r.iter().filter(|&&x| x).count(), -err)
    };
    let mut best = (right, per_contour);
    for sym in syms {
        let cand = score(sym);
        let (a, b) = (key(&cand.0, &cand.1), key(&best.0, &best.1));
        if a.0 > b.0 || (a.0 == b.0 && a.1 > b.1) {
            best = cand;
        }
    }
    let right_sym = best.0.iter().filter(|&&x| x).count();
    t.sym_contours_right += right_sym;
    t.sym_shapes_right += usize::from(right_sym == n);
    for c in best.1.iter().flatten() {
        t.sym_feature_pairs += c.feature_pairs;
        t.sym_within_near += c.within_near;
    }
    wrong
}

/// How well the chosen pairing fits the copy under the assigner's own transform: the largest,
/// over paired contours, mean distance from the transformed source outline (every k-th point
/// of the dense outline) to its partner, over the copy's size (the square root of its filled
/// area). Small for a wrong pairing means the shape has a symmetry that makes it as good.
fn pairing_residual(dense: &[Vec<Point>], copy: &Copy, morph: &ShapeMorph) -> f64 {
    let tr = morph.assignment().transform;
    let size = copy.shape.area().abs().sqrt().max(f64::MIN_POSITIVE);
    let mut worst = 0.0f64;
    for p in morph.pairs() {
        let (Some(i), Some(j)) = (p.source, p.target) else {
            continue;
        };
        let tgt: Vec<Point> = copy
            .shape
            .contour(j)
            .segments()
            .iter()
            .map(|s| s.start())
            .collect();
        let step = (dense[i].len() / 200).max(1);
        let pts: Vec<Point> = dense[i].iter().step_by(step).copied().collect();
        let mean = pts
            .iter()
            .map(|q| distance_to_polygon(&tgt, tr.apply(*q)))
            .sum::<f64>()
            / pts.len().max(1) as f64;
        worst = worst.max(mean / size);
    }
    worst
}

/// What went wrong in one rotation morph.
#[derive(Clone, Debug, Default)]
struct RotationCase {
    /// Frames that lose the nesting, and frames in which contours meet.
    nest_bad: usize,
    apart_bad: usize,
    /// Every frame contour's turn from t = 0 to t = 0.5 (degrees), by source contour.
    turns: Vec<(usize, f64)>,
}

/// Frame checks of one rotation morph.
fn score_rotation(
    src: &Shape,
    morph: &ShapeMorph,
    check_frames: bool,
    t: &mut Rotation,
) -> RotationCase {
    let mut case = RotationCase::default();
    let area0 = src.area().abs().max(f64::MIN_POSITIVE);
    let pairs = morph.pairs();
    let mut part_of_source = vec![usize::MAX; src.len()];
    for (k, p) in pairs.iter().enumerate() {
        if let Some(i) = p.source {
            part_of_source[i] = k;
        }
    }
    let target = morph.target().shape();
    // +1 outer, -1 hole, 0 neither, by the source's classification (the target's for a
    // contour that appears).
    let sign: Vec<f64> = pairs
        .iter()
        .map(|p| {
            let (s, i) = match (p.source, p.target) {
                (Some(i), _) => (src, i),
                (None, Some(j)) => (target, j),
                _ => return 0.0,
            };
            if s.is_hole(i) {
                -1.0
            } else if s.is_outer(i) {
                1.0
            } else {
                0.0
            }
        })
        .collect();
    let nested: Vec<(usize, usize)> = (0..src.len())
        .filter_map(|i| {
            src.parent(i)
                .map(|p| (part_of_source[i], part_of_source[p]))
        })
        .filter(|&(a, b)| a != usize::MAX && b != usize::MAX)
        .collect();
    let mut worst = 0.0f64;
    let mut frame = Vec::new();
    for f in 0..FRAMES {
        let time = f as f64 / (FRAMES - 1) as f64;
        morph.frame_into(time, &mut frame);
        let area: f64 = frame
            .iter()
            .zip(&sign)
            .map(|(c, s)| s * signed_area(c).abs())
            .sum();
        let dev = (area - area0).abs() / area0;
        worst = worst.max(dev);
        if f == 0 {
            t.worst_t0 = t.worst_t0.max(dev);
        }
        if !check_frames {
            continue;
        }
        let crossings = crossing_pairs(&frame);
        t.apart_frames += 1;
        t.apart_ok += usize::from(crossings.is_empty());
        case.apart_bad += usize::from(!crossings.is_empty());
        if !nested.is_empty() {
            t.nest_frames += 1;
            let ok = nested.iter().all(|&(k, kp)| {
                let key = (k.min(kp), k.max(kp));
                !crossings.contains(&key)
                    && frame[k]
                        .first()
                        .is_some_and(|q| winding_number(&frame[kp], *q) != 0)
            });
            t.nest_ok += usize::from(ok);
            case.nest_bad += usize::from(!ok);
        }
    }
    t.morphs += 1;
    t.worst = t.worst.max(worst);
    t.worst_sum += worst;
    let (f0, f1) = (morph.frame(0.0), morph.frame(0.5));
    case.turns = pairs
        .iter()
        .enumerate()
        .filter_map(|(k, p)| p.source.map(|i| (i, turn_between(&f0[k], &f1[k]))))
        .collect();
    case
}

/// The analyses of one shape by each family's first pipeline (cached).
fn analyse(
    methods: &[(&'static str, Pipeline, usize)],
    shape: &Shape,
) -> Vec<Result<ShapeAnalysis, String>> {
    let families = methods.iter().map(|m| m.2).max().map_or(0, |x| x + 1);
    (0..families)
        .map(|f| {
            let p = methods
                .iter()
                .find(|m| m.2 == f)
                .map(|m| &m.1)
                .ok_or_else(|| "no pipeline".to_owned())?;
            p.analyze_shape(shape).map_err(|e| e.to_string())
        })
        .collect()
}

/// Runs the evaluation; returns the markdown report.
pub fn markdown(fonts: &Path, icons: &Path, command: &str) -> Result<String, String> {
    let inputs = load(fonts, icons);
    for n in &inputs.notes {
        eprintln!("multi: {n}");
    }
    if inputs.shapes.is_empty() {
        return Err("no shape of two or more contours was found (see the notes above)".into());
    }
    let sets = [Set::Glyphs, Set::Icons];
    let methods = pairing_methods();
    let rot_methods = rotation_methods();
    let nm = methods.len();
    let mut pairing = vec![vec![[Pairing::default(); 2]; CONDITIONS.len()]; nm];
    let mut rotation = vec![vec![[Rotation::default(); 2]; 2]; rot_methods.len()];
    let mut wrong_default: Vec<String> = Vec::new();
    let mut by_kind = vec![[Pairing::default(); 4]; CONDITIONS.len()];
    let mut rotation_default: Vec<String> = Vec::new();
    let mut wrong_count = vec![0usize; nm];
    let mut symmetric: Vec<String> = Vec::new();
    let mut failures: Vec<String> = Vec::new();
    let mut touching: Vec<String> = Vec::new();
    let mut nesting_changed: Vec<String> = Vec::new();
    let mut bar = shapemorph_svg::Progress::new(inputs.shapes.len() as u64, command);
    for (k, input) in inputs.shapes.iter().enumerate() {
        bar.inc(1);
        let src = &input.shape;
        let si = usize::from(input.set == Set::Icons);
        let dense: Vec<Vec<Point>> = src.contours().iter().map(dense_outline).collect();
        let syms = symmetries(src, &dense);
        if !syms.is_empty() {
            symmetric.push(format!("{} ({})", input.name, syms.len()));
        }
        // --- pairing and point accuracy.
        let src_an = analyse(&methods, src);
        for (c, &(cname, noise, absolute)) in CONDITIONS.iter().enumerate() {
            let mut rng = Lcg(7000 + 31 * k as u64 + c as u64);
            let copy = match make_copy(&dense, noise, absolute, &mut rng) {
                Ok(x) => x,
                Err(e) => {
                    failures.push(format!("{} ({cname}): no copy: {e}", input.name));
                    for row in &mut pairing {
                        row[c][si].failed += 1;
                    }
                    continue;
                }
            };
            let same_nesting = (0..src.len()).all(|i| {
                copy.shape.parent(copy.image[i]) == src.parent(i).map(|p| copy.image[p])
                    && copy.shape.is_hole(copy.image[i]) == src.is_hole(i)
            });
            if !same_nesting {
                nesting_changed.push(format!("{} ({cname})", input.name));
            }
            let copy_an = analyse(&methods, &copy.shape);
            for (mi, (mname, p, fam)) in methods.iter().enumerate() {
                let t = &mut pairing[mi][c][si];
                let morph = match (&src_an[*fam], &copy_an[*fam]) {
                    (Ok(a), Ok(b)) => p.morph_shape_analyses(a, b).map_err(|e| e.to_string()),
                    (Err(e), _) => Err(format!("source analysis: {e}")),
                    (_, Err(e)) => Err(format!("copy analysis: {e}")),
                };
                let morph = match morph {
                    Ok(m) => m,
                    Err(e) => {
                        t.failed += 1;
                        failures.push(format!("{} ({cname}), {mname}: {e}", input.name));
                        continue;
                    }
                };
                let wrong = score_pairing(
                    src,
                    &copy,
                    &morph,
                    &syms,
                    t,
                    (mi == 0).then_some(&mut by_kind[c]),
                );
                if !wrong.is_empty() {
                    wrong_count[mi] += 1;
                }
                if mi == 0 && !wrong.is_empty() {
                    // Source index of each copy contour, to say whose image it took.
                    let mut source_of = vec![0usize; src.len()];
                    for (i, &j) in copy.image.iter().enumerate() {
                        source_of[j] = i;
                    }
                    let items: Vec<String> = wrong
                        .iter()
                        .map(|&(i, got)| match got {
                            Some(j) => format!(
                                "{} took the image of {}",
                                describe(src, i),
                                describe(src, source_of[j])
                            ),
                            None => format!("{} was left without a partner", describe(src, i)),
                        })
                        .collect();
                    // Whether the wrong pairs are as good a fit as the truth (only when
                    // every contour has a partner).
                    let fit = if wrong.iter().all(|(_, g)| g.is_some()) {
                        let r = pairing_residual(&dense, &copy, &morph);
                        format!(
                            ". Under the assigner's own transform the chosen pairs fit the copy to {:.2}% of its size{}",
                            100.0 * r,
                            if r < 0.01 {
                                " (below 1%: a symmetry of the shape makes them as good as the truth)"
                            } else {
                                ""
                            }
                        )
                    } else {
                        String::new()
                    };
                    wrong_default.push(format!(
                        "{} ({cname}, {} contours): {}{fit}",
                        input.name,
                        src.len(),
                        items.join("; ")
                    ));
                }
            }
        }
        // --- rotation morphs.
        let touches = !crossing_pairs(&dense).is_empty();
        if touches {
            touching.push(input.name.clone());
        }
        let rot_an = analyse(&rot_methods, src);
        let centre = src.bounding_box().center();
        for (ai, deg) in [90.0f64, 180.0].into_iter().enumerate() {
            let turn = Affine::rotate_about(deg.to_radians(), centre);
            let mut path = BezPath::new();
            for c in src.contours() {
                path.extend(turn * c.to_bezpath());
            }
            let turned = match Shape::from_bezpath(&path) {
                Ok(s) => s,
                Err(e) => {
                    failures.push(format!("{} turned {deg}°: {e}", input.name));
                    for row in &mut rotation {
                        row[ai][si].failed += 1;
                    }
                    continue;
                }
            };
            let turned_an = analyse(&rot_methods, &turned);
            for (mi, (mname, p, fam)) in rot_methods.iter().enumerate() {
                let t = &mut rotation[mi][ai][si];
                let morph = match (&rot_an[*fam], &turned_an[*fam]) {
                    (Ok(a), Ok(b)) => p.morph_shape_analyses(a, b).map_err(|e| e.to_string()),
                    (Err(e), _) => Err(format!("source analysis: {e}")),
                    (_, Err(e)) => Err(format!("turned analysis: {e}")),
                };
                match morph {
                    Ok(m) => {
                        let case = score_rotation(src, &m, !touches, t);
                        if mi == 0 && (case.nest_bad > 0 || case.apart_bad > 0) {
                            let kind = kinds(src);
                            let turns: Vec<String> = case
                                .turns
                                .iter()
                                .map(|&(i, a)| {
                                    let what =
                                        ["largest outer", "outer", "hole", "island"][kind[i]];
                                    format!("#{i} {what} {a:+.0}°")
                                })
                                .collect();
                            rotation_default.push(format!(
                                "{} turned {deg}°: nesting lost in {} of {FRAMES} frames, contours meet in {}; each contour's turn at t = 0.5: {}",
                                input.name,
                                case.nest_bad,
                                case.apart_bad,
                                turns.join(", ")
                            ));
                        }
                    }
                    Err(e) => {
                        t.failed += 1;
                        failures.push(format!("{} turned {deg}°, {mname}: {e}", input.name));
                    }
                }
            }
        }
        if k % 10 == 0 || k + 1 == inputs.shapes.len() {
            eprintln!("multi: {}/{} shapes", k + 1, inputs.shapes.len());
        }
    }

    // --- the report.
    let count = |s: Set| inputs.shapes.iter().filter(|x| x.set == s).count();
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Shapes of several contours: pairing, accuracy, rotation morphs\n"
    );
    let _ = writeln!(
        md,
        "{} shapes of two or more contours: {} glyphs and {} icons ({} inputs of one contour left out).\n",
        inputs.shapes.len(),
        count(Set::Glyphs),
        count(Set::Icons),
        inputs.single
    );
    for (font, kept) in &inputs.glyphs_kept {
        let _ = writeln!(
            md,
            "- Liberation {font} Regular ({} glyphs): `{kept}`",
            kept.chars().count()
        );
    }
    let icons: Vec<&str> = inputs
        .shapes
        .iter()
        .filter(|x| x.set == Set::Icons)
        .map(|x| x.name.as_str())
        .collect();
    if !icons.is_empty() {
        let _ = writeln!(
            md,
            "- Font Awesome Free icons ({}): {}",
            icons.len(),
            icons.join(", ")
        );
    }
    for n in &inputs.notes {
        let _ = writeln!(md, "- Skipped: {n}");
    }
    let _ = writeln!(
        md,
        "\nGlyph outlines (quadratic curves, font units) come from Debian's `fonts-liberation` \
         (read from `--fonts DIR`, default `{DEFAULT_FONTS}`) with the `ttf-parser` crate; \
         the characters tried are printable ASCII and `{EXTRA_CHARS}`. Icons are the `<path d>` \
         of `PATH/icons/*.svg` (Font Awesome Free by Fonticons, Inc., CC BY 4.0), read by kurbo.\n"
    );
    let _ = writeln!(md, "{PROTOCOL}\n");

    let _ = writeln!(md, "## Contour pairing\n");
    let _ = writeln!(
        md,
        "| method | condition | set | shapes | shapes all right % | contours | contours right % | shapes right up to symmetry % | contours right up to symmetry % | failed |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|");
    let set_rows = |a: &[Pairing; 2]| -> Vec<(&'static str, Pairing)> {
        let mut all = a[0];
        all.add(&a[1]);
        vec![(sets[0].name(), a[0]), (sets[1].name(), a[1]), ("all", all)]
    };
    for (mi, (mname, _, _)) in methods.iter().enumerate() {
        for (c, (cname, _, _)) in CONDITIONS.iter().enumerate() {
            for (set, t) in set_rows(&pairing[mi][c]) {
                let _ = writeln!(
                    md,
                    "| {mname} | {cname} | {set} | {} | {} | {} | {} | {} | {} | {} |",
                    t.shapes,
                    pct(t.shapes_right, t.shapes),
                    t.contours,
                    pct(t.contours_right, t.contours),
                    pct(t.sym_shapes_right, t.shapes),
                    pct(t.sym_contours_right, t.contours),
                    t.failed
                );
            }
        }
    }
    let _ = writeln!(md, "\n## Point accuracy on the rightly paired contours\n");
    let _ = writeln!(
        md,
        "| method | condition | set | contours | matched turned > {TURNED}° | feature pairs | within 1% | within 2.5% | mean error % | within 2.5% up to symmetry |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|");
    for (mi, (mname, _, _)) in methods.iter().enumerate() {
        for (c, (cname, _, _)) in CONDITIONS.iter().enumerate() {
            for (set, t) in set_rows(&pairing[mi][c]) {
                let mean = if t.feature_pairs > 0 {
                    format!("{:.2}", 100.0 * t.err_sum / t.feature_pairs as f64)
                } else {
                    "n/a".into()
                };
                let _ = writeln!(
                    md,
                    "| {mname} | {cname} | {set} | {} | {} | {} | {} | {} | {mean} | {} |",
                    t.scored,
                    t.turned,
                    t.feature_pairs,
                    pct(t.within_1, t.feature_pairs),
                    pct(t.within_near, t.feature_pairs),
                    pct(t.sym_within_near, t.sym_feature_pairs)
                );
            }
        }
    }
    let _ = writeln!(
        md,
        "\n'matched turned': rightly paired contours whose feature pairs, fitted by a similarity \
         from the true images to the partners, are turned by more than {TURNED}°: the contour was \
         matched on its own with another rotation than the shape's (nearly symmetric parts: round \
         eyes and dots, the rectangle of an i's dot, an o).\n\n\
         'Up to symmetry': a shape with a turn symmetry of its own (a rotation about its \
         centroid by k/n of a turn, n = 2..8, that lays its outlines over themselves to within \
         {:.1}% of the square root of its area on average, found on the source alone) has more \
         than one true image; there the truth is composed with whichever of its symmetries (or \
         none) pairs the most contours right, then gives the least total error. Shapes with a \
         symmetry (and how many): {}.\n\n\
         By contour kind, default pipeline (strict):\n",
        100.0 * SYMMETRY,
        if symmetric.is_empty() {
            "none".to_string()
        } else {
            symmetric.join(", ")
        }
    );
    let _ = writeln!(
        md,
        "| kind | condition | contours | matched turned > {TURNED}° | feature pairs | within 1% | within 2.5% | mean error % |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
    for (kk, kname) in KINDS.iter().enumerate() {
        for (c, (cname, _, _)) in CONDITIONS.iter().enumerate() {
            let t = by_kind[c][kk];
            let mean = if t.feature_pairs > 0 {
                format!("{:.2}", 100.0 * t.err_sum / t.feature_pairs as f64)
            } else {
                "n/a".into()
            };
            let _ = writeln!(
                md,
                "| {kname} | {cname} | {} | {} | {} | {} | {} | {mean} |",
                t.scored,
                t.turned,
                t.feature_pairs,
                pct(t.within_1, t.feature_pairs),
                pct(t.within_near, t.feature_pairs)
            );
        }
    }
    let _ = writeln!(md, "\n## Rotation morphs\n");
    let _ = writeln!(
        md,
        "| method | turn | set | morphs | frames with nesting kept % | frames with contours apart % | worst area deviation % | mean worst area deviation % | worst at t = 0 % | failed |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|");
    for (mi, (mname, _, _)) in rot_methods.iter().enumerate() {
        for (ai, turn) in ["90°", "180°"].iter().enumerate() {
            let a = &rotation[mi][ai];
            let mut all = a[0];
            all.add(&a[1]);
            for (set, t) in [(sets[0].name(), a[0]), (sets[1].name(), a[1]), ("all", all)] {
                let mean = if t.morphs > 0 {
                    format!("{:.2}", 100.0 * t.worst_sum / t.morphs as f64)
                } else {
                    "n/a".into()
                };
                let _ = writeln!(
                    md,
                    "| {mname} | {turn} | {set} | {} | {} | {} | {:.2} | {mean} | {:.2} | {} |",
                    t.morphs,
                    pct(t.nest_ok, t.nest_frames),
                    pct(t.apart_ok, t.apart_frames),
                    100.0 * t.worst,
                    100.0 * t.worst_t0,
                    t.failed
                );
            }
        }
    }
    let _ = writeln!(md, "\n## Wrong pairings of the default pipeline\n");
    let _ = writeln!(
        md,
        "Cases with a wrong pairing, per method: {}.\n",
        methods
            .iter()
            .zip(&wrong_count)
            .map(|((n, _, _), w)| format!("{n} {w}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    if wrong_default.is_empty() {
        let _ = writeln!(md, "None.");
    } else {
        let _ = writeln!(
            md,
            "Contours are named by their index in the source shape.\n"
        );
        for w in &wrong_default {
            let _ = writeln!(md, "- {w}");
        }
    }
    let _ = writeln!(
        md,
        "\n## Rotation morphs of the default pipeline that fail a frame check\n"
    );
    if rotation_default.is_empty() {
        let _ = writeln!(md, "None.");
    } else {
        let _ = writeln!(
            md,
            "A contour's turn is measured between its frames at t = 0 and t = 0.5 (least squares \
             over its corresponding vertices); the whole shape turns by half the angle.\n"
        );
        for w in &rotation_default {
            let _ = writeln!(md, "- {w}");
        }
    }
    if !touching.is_empty() {
        let _ = writeln!(
            md,
            "\nShapes whose own contours touch or cross (left out of the frame checks): {}.",
            touching.join(", ")
        );
    }
    if !nesting_changed.is_empty() {
        let _ = writeln!(
            md,
            "\nCopies whose nesting differs from the source's (resampling or noise made contours meet): {}.",
            nesting_changed.join(", ")
        );
    }
    if !failures.is_empty() {
        let _ = writeln!(md, "\n## Failures\n");
        for f in &failures {
            let _ = writeln!(md, "- {f}");
        }
    }
    let _ = writeln!(md, "\nRegenerate: `{command}`");
    Ok(md)
}

/// Runs the experiment (`eval multi`) and writes its report.
pub fn run(args: &Args) -> Res<()> {
    let d = args.datasets.as_deref().ok_or(
        "the multi-contour evaluation needs --datasets PATH (the folder holding icons/); none given",
    )?;
    let fonts = args
        .fonts
        .clone()
        .unwrap_or_else(|| PathBuf::from(DEFAULT_FONTS));
    let mut command =
        String::from("cargo run --release -p shapemorph-bench --bin eval -- multi --datasets PATH");
    if args.fonts.is_some() {
        command.push_str(" --fonts DIR");
    }
    let md = markdown(&fonts, &d.join("icons"), &command)?;
    println!("{md}");
    write(args, "multi-contour.md", &md)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_path_data_of_an_icon() {
        let svg = r#"<svg viewBox="0 0 10 10"><!-- c --><path fill="currentColor" d="M0 0L1 0 1 1z"/></svg>"#;
        assert_eq!(path_data(svg), Some("M0 0L1 0 1 1z"));
        assert_eq!(path_data("<svg/>"), None);
    }

    #[test]
    fn a_copy_keeps_the_nesting_under_its_permutation() {
        let ring = shapemorph::fixtures::ring();
        let mut path = ring.clone();
        path.extend(shapemorph::fixtures::compound(&[
            shapemorph::fixtures::circle_polygon(Point::new(300.0, 0.0), 10.0, 32, true),
        ]));
        let s = Shape::from_bezpath(&path).unwrap();
        assert!(s.len() >= 3);
        let dense: Vec<Vec<Point>> = s.contours().iter().map(dense_outline).collect();
        let mut rng = Lcg(1);
        let c = make_copy(&dense, 0.0, false, &mut rng).unwrap();
        assert_ne!(c.image, (0..s.len()).collect::<Vec<_>>());
        for i in 0..s.len() {
            assert_eq!(c.shape.parent(c.image[i]), s.parent(i).map(|p| c.image[p]));
            assert_eq!(c.shape.is_hole(c.image[i]), s.is_hole(i));
            let scale = c.sim.determinant().sqrt();
            let want = s.contour(i).perimeter() * scale;
            assert!((c.perimeters[c.image[i]] - want).abs() < 1e-3 * want);
        }
    }

    #[test]
    fn the_default_pipeline_pairs_a_reordered_letter() {
        let b = shapemorph::fixtures::compound(&shapemorph::fixtures::letter_b());
        let s = Shape::from_bezpath(&b).unwrap();
        assert_eq!((s.len(), s.is_hole(1), s.is_hole(2)), (3, true, true));
        let dense: Vec<Vec<Point>> = s.contours().iter().map(dense_outline).collect();
        let mut rng = Lcg(2);
        let c = make_copy(&dense, 0.0, false, &mut rng).unwrap();
        let p = shapemorph::default_pipeline();
        let m = p.morph_shapes(&s, &c.shape).unwrap();
        let mut t = Pairing::default();
        let mut kinds_t = [Pairing::default(); 4];
        let wrong = score_pairing(&s, &c, &m, &[], &mut t, Some(&mut kinds_t));
        assert_eq!((kinds_t[0].scored, kinds_t[2].scored), (1, 2));
        assert!(wrong.is_empty(), "{wrong:?}");
        assert_eq!((t.shapes_right, t.contours_right), (1, s.len()));
        assert!(t.within_near as f64 >= 0.9 * t.feature_pairs as f64);
        let mut r = Rotation::default();
        let case = score_rotation(&s, &m, true, &mut r);
        assert_eq!(case.turns.len(), 3);
        assert_eq!(r.morphs, 1);
        assert!(r.apart_ok > 0 && r.nest_frames == FRAMES);
    }
}

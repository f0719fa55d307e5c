//! The multi-contour evaluation: shapes of several contours (font glyphs with counters, dots
//! and umlauts; Font Awesome icons with eyes, patches and separate pieces) against copies of
//! themselves under a known transform, contour reordering and resampling.
//!
//! Three measurements (the protocol is written out in [`PROTOCOL`]):
//! - contour pairing: is every contour paired with its true image;
//! - point accuracy on the rightly paired contours (as the single-contour accuracy run);
//! - rotation morphs (a shape into itself turned by 90° and 180°): do holes stay inside their
//!   parents, do contours stay apart, does the filled area hold.

mod copies;
mod inputs;
mod pairing;
mod report;
mod rotation;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use kurbo::Point;
use shapemorph::{Pipeline, Shape, ShapeAnalysis};

use crate::experiments::{Args, Res};
use crate::inputs::glyphs::dense_outline;
use crate::report::write;

use copies::symmetries;
pub use inputs::{load, Input, Inputs, Set};
use pairing::{pair_copies, pairing_methods, Pairing};
use report::{report_accuracy, report_cases, report_inputs, report_pairing, report_rotation};
use rotation::{rotation_methods, turn_morphs, Rotation};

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

/// What the run counts, over every shape.
struct Tallies {
    /// Pairing and accuracy by pairing method, condition and set.
    pairing: Vec<Vec<[Pairing; 2]>>,
    /// Rotation morphs by rotation method, angle and set.
    rotation: Vec<Vec<[Rotation; 2]>>,
    /// The default pipeline's accuracy by condition and contour kind.
    by_kind: Vec<[Pairing; 4]>,
    /// Cases with a wrong pairing, by pairing method.
    wrong_count: Vec<usize>,
    /// The default pipeline's wrong pairings, described.
    wrong_default: Vec<String>,
    /// The default pipeline's rotation morphs that fail a frame check, described.
    rotation_default: Vec<String>,
    /// Shapes with a turn symmetry of their own (and how many).
    symmetric: Vec<String>,
    failures: Vec<String>,
    /// Shapes whose own contours touch or cross.
    touching: Vec<String>,
    /// Copies whose nesting differs from the source's.
    nesting_changed: Vec<String>,
}

impl Tallies {
    fn new(methods: usize, rot_methods: usize) -> Tallies {
        Tallies {
            pairing: vec![vec![[Pairing::default(); 2]; CONDITIONS.len()]; methods],
            rotation: vec![vec![[Rotation::default(); 2]; 2]; rot_methods],
            by_kind: vec![[Pairing::default(); 4]; CONDITIONS.len()],
            wrong_count: vec![0usize; methods],
            wrong_default: Vec::new(),
            rotation_default: Vec::new(),
            symmetric: Vec::new(),
            failures: Vec::new(),
            touching: Vec::new(),
            nesting_changed: Vec::new(),
        }
    }
}

/// Runs the evaluation; returns the markdown report. Each shape goes through the pairing
/// step ([`pair_copies`]) and the rotation step ([`turn_morphs`]); then the report.
pub fn markdown(fonts: &Path, icons: &Path, command: &str) -> Result<String, String> {
    let inputs = load(fonts, icons);
    for n in &inputs.notes {
        eprintln!("multi: {n}");
    }
    if inputs.shapes.is_empty() {
        return Err("no shape of two or more contours was found (see the notes above)".into());
    }
    let methods = pairing_methods();
    let rot_methods = rotation_methods();
    let mut tally = Tallies::new(methods.len(), rot_methods.len());
    let mut bar = shapemorph_svg::Progress::new(inputs.shapes.len() as u64, command);
    for (k, input) in inputs.shapes.iter().enumerate() {
        bar.inc(1);
        let dense: Vec<Vec<Point>> = input.shape.contours().iter().map(dense_outline).collect();
        let syms = symmetries(&input.shape, &dense);
        if !syms.is_empty() {
            tally
                .symmetric
                .push(format!("{} ({})", input.name, syms.len()));
        }
        pair_copies(k, input, &dense, &syms, &methods, &mut tally);
        turn_morphs(input, &dense, &rot_methods, &mut tally);
        if k % 10 == 0 || k + 1 == inputs.shapes.len() {
            eprintln!("multi: {}/{} shapes", k + 1, inputs.shapes.len());
        }
    }
    let mut md = String::new();
    report_inputs(&mut md, &inputs);
    report_pairing(&mut md, &methods, &tally);
    report_accuracy(&mut md, &methods, &tally);
    report_rotation(&mut md, &rot_methods, &tally);
    report_cases(&mut md, &methods, &tally);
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
    use super::copies::make_copy;
    use super::inputs::path_data;
    use super::pairing::score_pairing;
    use super::rotation::score_rotation;
    use super::*;
    use shapemorph_fixtures::Lcg;

    #[test]
    fn reads_the_path_data_of_an_icon() {
        let svg = r#"<svg viewBox="0 0 10 10"><!-- c --><path fill="currentColor" d="M0 0L1 0 1 1z"/></svg>"#;
        assert_eq!(path_data(svg), Some("M0 0L1 0 1 1z"));
        assert_eq!(path_data("<svg/>"), None);
    }

    #[test]
    fn a_copy_keeps_the_nesting_under_its_permutation() {
        let ring = shapemorph_fixtures::ring();
        let mut path = ring.clone();
        path.extend(shapemorph_fixtures::compound(&[
            shapemorph_fixtures::circle_polygon(Point::new(300.0, 0.0), 10.0, 32, true),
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
        let b = shapemorph_fixtures::compound(&shapemorph_fixtures::letter_b());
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

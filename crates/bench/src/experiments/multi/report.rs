//! The report: markdown tables of the tallies, and the cases.

use std::fmt::Write as _;

use shapemorph::Pipeline;

use super::inputs::{Inputs, Set};
use super::pairing::Pairing;
use super::{Tallies, CONDITIONS, DEFAULT_FONTS, EXTRA_CHARS, KINDS, PROTOCOL, SYMMETRY, TURNED};

pub(super) fn pct(a: usize, b: usize) -> String {
    if b == 0 {
        "n/a".into()
    } else {
        format!("{:.1}", 100.0 * a as f64 / b as f64)
    }
}

/// `sum / n` as a percentage with 2 decimals, `n/a` for no `n`.
fn mean_pct(sum: f64, n: usize) -> String {
    if n > 0 {
        format!("{:.2}", 100.0 * sum / n as f64)
    } else {
        "n/a".into()
    }
}

/// The rows of one method and condition: each set's, and both sets' together.
pub(super) fn set_rows(a: &[Pairing; 2]) -> Vec<(&'static str, Pairing)> {
    let mut all = a[0];
    all.add(&a[1]);
    vec![
        (Set::Glyphs.name(), a[0]),
        (Set::Icons.name(), a[1]),
        ("all", all),
    ]
}

/// The inputs: how many shapes of each set, the glyphs kept, the icons, the notes, the protocol.
pub(super) fn report_inputs(md: &mut String, inputs: &Inputs) {
    let count = |s: Set| inputs.shapes.iter().filter(|x| x.set == s).count();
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
}

/// The contour pairing table.
pub(super) fn report_pairing(
    md: &mut String,
    methods: &[(&'static str, Pipeline, usize)],
    tally: &Tallies,
) {
    let _ = writeln!(md, "## Contour pairing\n");
    let _ = writeln!(
        md,
        "| method | condition | set | shapes | shapes all right % | contours | contours right % | shapes right up to symmetry % | contours right up to symmetry % | failed |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|");
    for (mi, (mname, _, _)) in methods.iter().enumerate() {
        for (c, (cname, _, _)) in CONDITIONS.iter().enumerate() {
            for (set, t) in set_rows(&tally.pairing[mi][c]) {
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
}

/// The point accuracy tables: by method, and the default pipeline's by contour kind.
pub(super) fn report_accuracy(
    md: &mut String,
    methods: &[(&'static str, Pipeline, usize)],
    tally: &Tallies,
) {
    let _ = writeln!(md, "\n## Point accuracy on the rightly paired contours\n");
    let _ = writeln!(
        md,
        "| method | condition | set | contours | matched turned > {TURNED}° | feature pairs | within 1% | within 2.5% | mean error % | within 2.5% up to symmetry |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|");
    for (mi, (mname, _, _)) in methods.iter().enumerate() {
        for (c, (cname, _, _)) in CONDITIONS.iter().enumerate() {
            for (set, t) in set_rows(&tally.pairing[mi][c]) {
                let mean = mean_pct(t.err_sum, t.feature_pairs);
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
        if tally.symmetric.is_empty() {
            "none".to_string()
        } else {
            tally.symmetric.join(", ")
        }
    );
    let _ = writeln!(
        md,
        "| kind | condition | contours | matched turned > {TURNED}° | feature pairs | within 1% | within 2.5% | mean error % |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
    for (kk, kname) in KINDS.iter().enumerate() {
        for (c, (cname, _, _)) in CONDITIONS.iter().enumerate() {
            let t = tally.by_kind[c][kk];
            let mean = mean_pct(t.err_sum, t.feature_pairs);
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
}

/// The rotation morphs table.
pub(super) fn report_rotation(
    md: &mut String,
    rot_methods: &[(&'static str, Pipeline, usize)],
    tally: &Tallies,
) {
    let _ = writeln!(md, "\n## Rotation morphs\n");
    let _ = writeln!(
        md,
        "| method | turn | set | morphs | frames with nesting kept % | frames with contours apart % | worst area deviation % | mean worst area deviation % | worst at t = 0 % | failed |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|");
    for (mi, (mname, _, _)) in rot_methods.iter().enumerate() {
        for (ai, turn) in ["90°", "180°"].iter().enumerate() {
            let a = &tally.rotation[mi][ai];
            let mut all = a[0];
            all.add(&a[1]);
            for (set, t) in [
                (Set::Glyphs.name(), a[0]),
                (Set::Icons.name(), a[1]),
                ("all", all),
            ] {
                let mean = mean_pct(t.worst_sum, t.morphs);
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
}

/// The cases: wrong pairings and failed rotation morphs of the default pipeline, touching
/// contours, changed nestings and failures.
pub(super) fn report_cases(
    md: &mut String,
    methods: &[(&'static str, Pipeline, usize)],
    tally: &Tallies,
) {
    let _ = writeln!(md, "\n## Wrong pairings of the default pipeline\n");
    let _ = writeln!(
        md,
        "Cases with a wrong pairing, per method: {}.\n",
        methods
            .iter()
            .zip(&tally.wrong_count)
            .map(|((n, _, _), w)| format!("{n} {w}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    if tally.wrong_default.is_empty() {
        let _ = writeln!(md, "None.");
    } else {
        let _ = writeln!(
            md,
            "Contours are named by their index in the source shape.\n"
        );
        for w in &tally.wrong_default {
            let _ = writeln!(md, "- {w}");
        }
    }
    let _ = writeln!(
        md,
        "\n## Rotation morphs of the default pipeline that fail a frame check\n"
    );
    if tally.rotation_default.is_empty() {
        let _ = writeln!(md, "None.");
    } else {
        let _ = writeln!(
            md,
            "A contour's turn is measured between its frames at t = 0 and t = 0.5 (least squares \
             over its corresponding vertices); the whole shape turns by half the angle.\n"
        );
        for w in &tally.rotation_default {
            let _ = writeln!(md, "- {w}");
        }
    }
    if !tally.touching.is_empty() {
        let _ = writeln!(
            md,
            "\nShapes whose own contours touch or cross (left out of the frame checks): {}.",
            tally.touching.join(", ")
        );
    }
    if !tally.nesting_changed.is_empty() {
        let _ = writeln!(
            md,
            "\nCopies whose nesting differs from the source's (resampling or noise made contours meet): {}.",
            tally.nesting_changed.join(", ")
        );
    }
    if !tally.failures.is_empty() {
        let _ = writeln!(md, "\n## Failures\n");
        for f in &tally.failures {
            let _ = writeln!(md, "- {f}");
        }
    }
}

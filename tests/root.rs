//! The facade's root is a fixed list (issue #25): every item an entry point or a type a user
//! names. A new root item is a decision: add it here and to the list in src/lib.rs's doc.

use std::collections::BTreeSet;

/// The names src/lib.rs puts at the crate root: its top-level `pub use`, `pub fn`, `pub mod`
/// (and `pub struct`, `pub enum`, ... should any appear) items, outside `#[cfg(doctest)]`.
fn root_items() -> BTreeSet<String> {
    let src = include_str!("../src/lib.rs");
    let mut names = BTreeSet::new();
    let mut lines = src.lines().peekable();
    let mut doctest = false;
    while let Some(line) = lines.next() {
        if line == "#[cfg(doctest)]" {
            doctest = true;
            continue;
        }
        let item = std::mem::take(&mut doctest);
        let Some(rest) = line.strip_prefix("pub ") else {
            continue;
        };
        if item {
            continue; // `ReadmeDoctests`: only in doc tests
        }
        if let Some(mut path) = rest.strip_prefix("use ").map(str::to_string) {
            while !path.contains(';') {
                path.push(' ');
                path.push_str(lines.next().expect("a `pub use` ends with `;`").trim());
            }
            let path = path.trim_end_matches(';').trim();
            if let Some((_, alias)) = path.split_once(" as ") {
                names.insert(alias.trim().to_string());
            } else if let Some((_, group)) = path.split_once('{') {
                let group = group.trim_end_matches('}');
                names.extend(
                    group
                        .split(',')
                        .map(str::trim)
                        .filter(|s| !s.is_empty())
                        .map(str::to_string),
                );
            } else {
                names.insert(path.rsplit("::").next().unwrap().to_string());
            }
        } else {
            let mut words = rest.split_whitespace();
            let kind = words.next().unwrap();
            assert!(
                ["fn", "mod", "struct", "enum", "trait", "type", "const", "static", "macro"]
                    .contains(&kind),
                "unexpected root item: {line}"
            );
            let name = words.next().unwrap();
            let end = name
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(name.len());
            names.insert(name[..end].to_string());
        }
    }
    names
}

#[test]
fn the_root_is_the_fixed_list() {
    let expected: BTreeSet<String> = [
        // Entry points.
        "default_pipeline",
        "flubber_pipeline",
        "morph",
        "Pipeline",
        // The types a user names when morphing.
        "Contour",
        "Shape",
        "FillRule",
        "Morph",
        "ShapeMorph",
        "ShapeAnalysis",
        "ShapeMatching",
        "Pose",
        "Placement",
        // The errors a user matches on.
        "Error",
        "ContourError",
        "ShapeError",
        "SpecError",
        "Incompatibility",
        // Crates and modules.
        "kurbo",
        "shapemorph_core",
        "svg",
        "assign",
        "baseline",
        "covariance",
        "intrinsic",
        "ipan",
        "linear",
        "simple",
        "skip_dp",
        "stage",
        "spec",
        "numerics",
    ]
    .into_iter()
    .map(str::to_string)
    .collect();
    let found = root_items();
    let extra: Vec<_> = found.difference(&expected).collect();
    let missing: Vec<_> = expected.difference(&found).collect();
    assert!(
        extra.is_empty() && missing.is_empty(),
        "root items: extra {extra:?}, missing {missing:?}"
    );
    assert!(found.len() <= 32, "the root lists {} items", found.len());
}

/// The parse sees what the compiler sees: a few of the names resolve from the root.
#[test]
fn the_list_names_real_items() {
    let _ = shapemorph::default_pipeline as fn() -> shapemorph::Pipeline;
    let _: Option<(
        shapemorph::Pose,
        shapemorph::Placement,
        shapemorph::FillRule,
    )> = None;
    let _: Option<shapemorph::Incompatibility> = None;
    let _ = shapemorph::stage::stages();
    let _ = shapemorph::spec::SECTIONS;
    let _ = shapemorph::numerics::geom::polygon_area;
}

//! The datasets' shapes: SVG polygons of MPEG-7 and Kimia-99, read through shapemorph-svg.

use std::path::{Path, PathBuf};

use kurbo::{PathEl, Point};

use crate::experiments::{Args, Res};

/// A polygon read from a dataset file.
#[derive(Clone, Debug)]
pub struct NamedShape {
    /// The file name without its extension.
    pub name: String,
    /// The class: the name up to its last `-`, or without its trailing digits.
    pub class: String,
    /// The polygon.
    pub points: Vec<Point>,
}

/// The `--datasets` folder, checked to hold mpeg7/ and kimia99/.
pub fn datasets(args: &Args) -> Res<&Path> {
    let d = args.datasets.as_deref().ok_or(
        "this evaluation needs --datasets PATH (the folder holding mpeg7/ and kimia99/); none given",
    )?;
    if !d.join("mpeg7").is_dir() || !d.join("kimia99").is_dir() {
        return Err(format!(
            "dataset folder {} is missing or does not hold mpeg7/ and kimia99/",
            d.display()
        ));
    }
    Ok(d)
}

/// The vertices of a polygon path (the closing repeat dropped).
fn polygon_points(path: &kurbo::BezPath) -> Vec<Point> {
    let mut v: Vec<Point> = path
        .elements()
        .iter()
        .filter_map(|e| match e {
            PathEl::MoveTo(p) | PathEl::LineTo(p) => Some(*p),
            _ => None,
        })
        .collect();
    if v.len() > 1 && v.first() == v.last() {
        v.pop();
    }
    v
}

/// Loads the SVG polygons of `dir`, sorted by file name, through the project's SVG reader.
pub fn load_dir(dir: &Path) -> Res<Vec<NamedShape>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("cannot read {}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "svg"))
        .collect();
    files.sort();
    let mut out = Vec::new();
    for f in files {
        let data = std::fs::read(&f).map_err(|e| format!("{}: {e}", f.display()))?;
        let shape = shapemorph_svg::read_svg(&data).map_err(|e| format!("{}: {e}", f.display()))?;
        let name = f
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let class = match name.rfind('-') {
            Some(k) => name[..k].to_owned(),
            None => name
                .trim_end_matches(|c: char| c.is_ascii_digit())
                .to_owned(),
        };
        out.push(NamedShape {
            name,
            class,
            points: polygon_points(shape.path()),
        });
    }
    Ok(out)
}

/// MPEG-7 shapes: `per_class` from each class (the first by file name).
pub fn mpeg7(d: &Path, per_class: usize) -> Res<Vec<NamedShape>> {
    let all = load_dir(&d.join("mpeg7"))?;
    let mut out: Vec<NamedShape> = Vec::new();
    let mut count = std::collections::BTreeMap::<String, usize>::new();
    for s in all {
        let c = count.entry(s.class.clone()).or_insert(0);
        if *c < per_class {
            *c += 1;
            out.push(s);
        }
    }
    Ok(out)
}

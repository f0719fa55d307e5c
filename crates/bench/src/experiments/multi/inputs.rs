//! The inputs: glyphs of two or more contours from the Liberation fonts, and Font Awesome icons.

use std::path::Path;

use kurbo::BezPath;
use shapemorph::Shape;

use std::path::PathBuf;

use super::{EXTRA_CHARS, FONT_FILES};
use crate::inputs::glyphs::glyph_path;

/// Where a shape comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Set {
    /// Font glyphs.
    Glyphs,
    /// Font Awesome icons.
    Icons,
}

impl Set {
    pub(super) fn name(self) -> &'static str {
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
pub(super) fn load_glyphs(dir: &Path, out: &mut Inputs) {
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
pub(super) fn path_data(svg: &str) -> Option<&str> {
    let at = svg.find("<path")?;
    let rest = &svg[at..];
    let end = rest.find('>')?;
    let tag = &rest[..end];
    let k = tag.find(" d=\"")? + 4;
    let len = tag[k..].find('"')?;
    Some(&tag[k..k + len])
}

/// The icons of two or more contours under `dir` (SVG coordinates, y down).
pub(super) fn load_icons(dir: &Path, out: &mut Inputs) {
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

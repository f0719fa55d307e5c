//! Frame strips of a few morphs (`eval strips`): paper pipeline against the flubber-style baseline.

use std::fmt::Write as _;
use std::path::Path;

use kurbo::Point;

use crate::experiments::{Args, Res};
use crate::inputs::datasets::{load_dir, NamedShape};
use crate::methods::{flubber, paper};
use crate::report::write;

/// Runs the experiment and writes its report.
pub fn run(args: &Args) -> Res<()> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/shapes");
    let shapes = load_dir(&dir)?;
    let find = |n: &str| shapes.iter().find(|s| s.name == n);
    let wanted = [
        ("cat", "dog"),
        ("cat", "horse"),
        ("hand-open", "hand-spread"),
        ("letter-L", "letter-V"),
    ];
    let mut pairs: Vec<(&NamedShape, &NamedShape)> = wanted
        .iter()
        .filter_map(|(a, b)| Some((find(a)?, find(b)?)))
        .collect();
    if pairs.is_empty() {
        pairs = shapes
            .chunks(2)
            .filter(|c| c.len() == 2)
            .map(|c| (&c[0], &c[1]))
            .collect();
    }
    let ts = [0.0, 0.25, 0.5, 0.75, 1.0];
    let cell = 160.0;
    let rows = pairs.len() * 2;
    let mut svg = String::new();
    let _ = write!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {} {}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/>"#,
        170.0 + cell * ts.len() as f64,
        30.0 + cell * rows as f64
    );
    for (k, t) in ts.iter().enumerate() {
        let _ = write!(
            svg,
            r#"<text x="{}" y="20" text-anchor="middle">t = {t}</text>"#,
            170.0 + cell * (k as f64 + 0.5)
        );
    }
    let mut row = 0;
    for (a, b) in &pairs {
        let ca = shapemorph_svg::read_svg(
            &std::fs::read(dir.join(format!("{}.svg", a.name))).map_err(|e| e.to_string())?,
        )
        .map_err(|e| e.to_string())?
        .contour()
        .map_err(|e| e.to_string())?;
        let cb = shapemorph_svg::read_svg(
            &std::fs::read(dir.join(format!("{}.svg", b.name))).map_err(|e| e.to_string())?,
        )
        .map_err(|e| e.to_string())?
        .contour()
        .map_err(|e| e.to_string())?;
        for (label, p) in [("paper", paper()), ("flubber-style", flubber())] {
            let m = p
                .morph(&ca, &cb)
                .map_err(|e| format!("{} -> {}: {e}", a.name, b.name))?;
            let frames: Vec<Vec<Point>> = ts.iter().map(|t| m.frame(*t)).collect();
            let (mut lo, mut hi) = (frames[0][0], frames[0][0]);
            for q in frames.iter().flatten() {
                lo = Point::new(lo.x.min(q.x), lo.y.min(q.y));
                hi = Point::new(hi.x.max(q.x), hi.y.max(q.y));
            }
            let scale = (cell - 16.0) / (hi.x - lo.x).max(hi.y - lo.y).max(1e-9);
            let y0 = 30.0 + cell * row as f64;
            let _ = write!(
                svg,
                r#"<text x="8" y="{}">{} → {}</text><text x="8" y="{}">{label}</text>"#,
                y0 + cell / 2.0 - 6.0,
                a.name,
                b.name,
                y0 + cell / 2.0 + 10.0
            );
            for (k, f) in frames.iter().enumerate() {
                let x0 = 170.0 + cell * k as f64 + 8.0;
                let d: Vec<String> = f
                    .iter()
                    .map(|q| {
                        format!(
                            "{:.1},{:.1}",
                            x0 + (q.x - lo.x) * scale,
                            y0 + 8.0 + (q.y - lo.y) * scale
                        )
                    })
                    .collect();
                let _ = write!(
                    svg,
                    r##"<polygon points="{}" fill="#c6dbef" stroke="#08519c" stroke-width="1"/>"##,
                    d.join(" ")
                );
                // Mark vertex 0 and the matched feature points' images so the correspondence shows.
                if let Some(p0) = d.first() {
                    let (x, y) = p0.split_once(',').unwrap_or(("0", "0"));
                    let _ = write!(svg, r##"<circle cx="{x}" cy="{y}" r="3" fill="#d62728"/>"##);
                }
            }
            row += 1;
        }
    }
    svg.push_str("</svg>\n");
    write(args, "strips.svg", &svg)
}

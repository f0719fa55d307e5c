//! Traced outlines (`eval trace`): shapes rendered to bitmaps, traced back and matched.

use shapemorph::{stage::Interpolation, Contour};

use crate::experiments::{Args, Res};
use crate::inputs::datasets::{datasets, load_dir};
use crate::methods::paper;
use shapemorph::numerics::geom::bbox_diagonal;

/// Runs the experiment and writes its report.
pub fn run(args: &Args) -> Res<()> {
    let d = datasets(args)?;
    let all = load_dir(&d.join("mpeg7"))?;
    let find = |n: &str| all.iter().find(|s| s.name == n).ok_or(format!("no {n}"));
    for (a, b) in [
        ("elephant-2", "deer-6"),
        ("horse-1", "camel-7"),
        ("bird-13", "fish-2"),
        ("bat-2", "butterfly-7"),
    ] {
        let (a, b) = (find(a)?, find(b)?);
        let (ca, cb) = (
            Contour::polygon(&a.points).map_err(|e| e.to_string())?,
            Contour::polygon(&b.points).map_err(|e| e.to_string())?,
        );
        let m = paper().morph(&ca, &cb).map_err(|e| e.to_string())?;
        let c = m.correspondence();
        let s = shapemorph::simple::SimpleInterpolation::new(
            &c.source,
            &c.target,
            true,
            &shapemorph::simple::Simple::default(),
            None,
        )
        .map_err(|e| e.to_string())?;
        let i = s.intrinsic();
        let mut line = format!("{} -> {} ({} vertices): ", a.name, b.name, c.source.len());
        let mut f = Vec::new();
        let (mut prev_i, mut prev_s, mut step_i, mut step_s) =
            (c.source.clone(), c.source.clone(), 0.0f64, 0.0f64);
        let diag = bbox_diagonal(&c.source).max(bbox_diagonal(&c.target));
        for k in 0..=64 {
            let t = k as f64 / 64.0;
            i.frame_into(t, &mut f);
            step_i = step_i.max(
                f.iter()
                    .zip(&prev_i)
                    .map(|(a, b)| a.distance(*b))
                    .fold(0.0, f64::max)
                    / diag,
            );
            prev_i = f.clone();
            s.frame_into(t, &mut f);
            step_s = step_s.max(
                f.iter()
                    .zip(&prev_s)
                    .map(|(a, b)| a.distance(*b))
                    .fold(0.0, f64::max)
                    / diag,
            );
            prev_s = f.clone();
        }
        line.push_str(&format!(
            "largest step intrinsic {:.1}%, simple {:.1}%: ",
            100.0 * step_i,
            100.0 * step_s
        ));
        for k in 0..=64 {
            let t = k as f64 / 64.0;
            i.frame_into(t, &mut f);
            let x = shapemorph::numerics::simplicity::self_crossings(&f, true);
            let how = s.mended(t, &mut f);
            line.push(match (x, how) {
                (0, _) => '.',
                (_, shapemorph::numerics::simplicity::Mended::Blend) => 'b',
                (_, shapemorph::numerics::simplicity::Mended::Hold) => 'H',
                _ => '?',
            });
        }
        println!("{line}");
    }
    Ok(())
}

//! The paper's Figure 8 (`eval timing`): correspondence time against the number of samples.

use std::fmt::Write as _;
use std::time::Instant;

use shapemorph::{Contour, Pipeline};

use crate::experiments::{Args, Res};
use crate::inputs::datasets::{datasets, load_dir};
use crate::methods::{paper, sample_dp};
use crate::report::plot::{loglog_svg, Series};
use crate::report::write;

fn time_once(p: &Pipeline, a: &Contour, b: &Contour) -> Res<f64> {
    let t0 = Instant::now();
    let aa = p.analyze(a).map_err(|e| e.to_string())?;
    let bb = p.analyze(b).map_err(|e| e.to_string())?;
    p.match_analyses(&aa, &bb).map_err(|e| e.to_string())?;
    Ok(t0.elapsed().as_secs_f64())
}

/// Runs the experiment and writes its report.
pub fn run(args: &Args) -> Res<()> {
    let d = datasets(args)?;
    let shapes = load_dir(&d.join("kimia99"))?;
    let (a, b) = (&shapes[0], &shapes[1]);
    let ca = Contour::polygon(&a.points).map_err(|e| e.to_string())?;
    let cb = Contour::polygon(&b.points).map_err(|e| e.to_string())?;
    let sizes: Vec<usize> = if args.quick {
        vec![128, 256, 512, 1024]
    } else {
        vec![128, 256, 512, 1024, 2048, 4096, 8192]
    };
    let mut paper_pts = Vec::new();
    let mut dp_pts = Vec::new();
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Correspondence time against the number of samples (the paper's Figure 8)\n"
    );
    let _ = writeln!(
        md,
        "Shapes {} and {} (Kimia-99). Time for sampling, features, descriptors and matching of both \
         shapes; below one second the best of at least 3 runs and of as many as fit in a second, one run \
         above (the machine is shared: the best run is the one least disturbed). A curve stops where one point takes \
         over a minute.\n",
        a.name, b.name
    );
    let _ = writeln!(
        md,
        "| samples | paper pipeline (ms) | sample-level DP, Maes (ms) | ratio |"
    );
    let _ = writeln!(md, "|---|---|---|---|");
    let mut dp_alive = true;
    let mut paper_alive = true;
    let mut bar = shapemorph_svg::Progress::new(sizes.len() as u64, "timing");
    for &n in &sizes {
        bar.inc(1);
        let mut p = paper();
        p.sampling.samples = n;
        let tp = if paper_alive {
            Some(best_time(&p, &ca, &cb)?)
        } else {
            None
        };
        let tdp = if dp_alive {
            match sample_dp(n) {
                Ok(q) => Some(best_time(&q, &ca, &cb)?),
                Err(e) => {
                    eprintln!("{e}");
                    dp_alive = false;
                    None
                }
            }
        } else {
            None
        };
        if let Some(t) = tp {
            paper_pts.push((n as f64, t));
            paper_alive = t < 60.0;
        }
        if let Some(t) = tdp {
            dp_pts.push((n as f64, t));
            dp_alive = t < 60.0;
        }
        let f = |t: Option<f64>| t.map_or("-".to_owned(), |t| format!("{:.2}", t * 1e3));
        let ratio = match (tp, tdp) {
            (Some(a), Some(b)) if a > 0.0 => format!("{:.1}x", b / a),
            _ => "-".into(),
        };
        let _ = writeln!(md, "| {n} | {} | {} | {ratio} |", f(tp), f(tdp));
        eprintln!("timing: {n} samples done");
    }
    let _ = writeln!(md, "\n![timing](timing.svg)\n\nRegenerate: `cargo run --release -p shapemorph-bench --bin eval -- timing --datasets PATH`");
    write(args, "timing.md", &md)?;
    let svg = loglog_svg(
        "Correspondence time vs samples",
        "samples per contour",
        "seconds",
        &[
            Series {
                label: "paper pipeline".into(),
                points: paper_pts,
            },
            Series {
                label: "sample-level DP (Maes)".into(),
                points: dp_pts,
            },
        ],
    );
    write(args, "timing.svg", &svg)
}

fn best_time(p: &Pipeline, a: &Contour, b: &Contour) -> Res<f64> {
    let mut best = time_once(p, a, b)?;
    if best < 1.0 {
        let (mut runs, mut spent) = (1, best);
        while runs < 3 || spent < 1.0 {
            let t = time_once(p, a, b)?;
            best = best.min(t);
            spent += t;
            runs += 1;
        }
    }
    Ok(best)
}

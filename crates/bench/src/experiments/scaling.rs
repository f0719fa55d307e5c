//! `shapemorph match` as a whole process at growing vertex counts (`eval scaling`).

use super::runs::{cli_binary, json_point_list, median, timed_run};

use std::fmt::Write as _;

use crate::experiments::{Args, Res};
use crate::report::write;

/// `shapemorph match` as a whole process (reading the JSON inputs, analysing, matching,
/// the vertex correspondence, printing the pairs) at growing vertex counts: a wavy blob
/// against a star of N vertices each, every size run in turn, best and median of several.
/// Runs the experiment and writes its report.
pub fn run(args: &Args) -> Res<()> {
    let bin = cli_binary()?;
    let dir = std::env::temp_dir().join(format!("shapemorph-scaling-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let sizes: &[usize] = if args.quick {
        &[2048, 8192]
    } else {
        &[2048, 8192, 32_768]
    };
    let mut files = Vec::new();
    for &n in sizes {
        let (a, b) = (
            dir.join(format!("a{n}.json")),
            dir.join(format!("b{n}.json")),
        );
        std::fs::write(&a, json_point_list(&crate::wavy_polygon(n, 4)))
            .map_err(|e| e.to_string())?;
        std::fs::write(&b, json_point_list(&crate::spiky_polygon(n, 9)))
            .map_err(|e| e.to_string())?;
        files.push((a, b));
    }
    let runs = if args.quick { 3 } else { 15 };
    let rss = dir.join("rss");
    let mut times = vec![Vec::new(); sizes.len()];
    let mut peaks: Vec<Option<f64>> = vec![None; sizes.len()];
    let mut bar = shapemorph_svg::Progress::new(runs as u64, "scaling");
    let cmds: Vec<Vec<&std::ffi::OsStr>> = files
        .iter()
        .map(|(a, b)| {
            vec![
                bin.as_os_str(),
                "match".as_ref(),
                a.as_os_str(),
                b.as_os_str(),
            ]
        })
        .collect();
    // Peak memory from one run under GNU time; the timed runs start the binary directly.
    for (k, cmd) in cmds.iter().enumerate() {
        peaks[k] = timed_run(cmd, Some(&rss))?.1;
    }
    for _ in 0..runs {
        bar.inc(1);
        for (k, cmd) in cmds.iter().enumerate() {
            times[k].push(timed_run(cmd, None)?.0);
        }
    }
    bar.finish();
    let _ = std::fs::remove_dir_all(&dir);
    let mut md = String::new();
    let _ = writeln!(md, "# Whole-process scaling of `shapemorph match`\n");
    let _ = writeln!(
        md,
        "`shapemorph match A B` on two closed polygons of N vertices each \
         (`wavy_polygon(N, 4)` and `spiky_polygon(N, 9)`, written as JSON point lists with \
         exact numbers), from reading the inputs to the printed pairs (release build). Every \
         size runs in turn, {runs} times; best and median wall time, and the ratio to N = {}. \
         Peak memory is GNU time's maximum resident set. Process start-up and the fixed work \
         (the grids of fixed resolution) are in every row.\n",
        sizes[0]
    );
    let _ = writeln!(
        md,
        "| N | best (ms) | median (ms) | best / best at {} | median / median at {} | peak memory (MiB) |",
        sizes[0], sizes[0]
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    let stats: Vec<(f64, f64)> = times
        .iter_mut()
        .map(|v| {
            let best = v.iter().copied().fold(f64::INFINITY, f64::min);
            (best, median(v))
        })
        .collect();
    for (k, &n) in sizes.iter().enumerate() {
        let (best, med) = stats[k];
        let _ = writeln!(
            md,
            "| {n} | {:.1} | {:.1} | {:.2}x | {:.2}x | {} |",
            best * 1e3,
            med * 1e3,
            best / stats[0].0,
            med / stats[0].1,
            peaks[k].map_or("-".into(), |m| format!("{m:.0}"))
        );
    }
    let _ = writeln!(
        md,
        "\nRegenerate: `cargo build --release -p shapemorph-cli && cargo run --release -p shapemorph-bench --bin eval -- scaling`"
    );
    println!("{md}");
    write(args, "match-scaling.md", &md)
}

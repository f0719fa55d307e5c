//! The whole process against flubber (`eval whole`): two 2000-vertex polygons to 1000 JSON frames.

use super::runs::{cli_binary, json_point_list, median, timed_run};

use std::fmt::Write as _;
use std::path::Path;

use crate::experiments::{Args, Res};
use crate::report::write;

/// The whole process against flubber: two 2000-vertex polygons (a wavy blob and a star) to
/// 1000 JSON frames, `shapemorph morph` and flubber in node, alternately, median of several.
/// Runs the experiment and writes its report.
pub fn run(args: &Args) -> Res<()> {
    let bin = cli_binary()?;
    let dir = std::env::temp_dir().join(format!("shapemorph-whole-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let (a, b) = (dir.join("a.json"), dir.join("b.json"));
    std::fs::write(&a, json_point_list(&crate::wavy_polygon(2000, 4)))
        .map_err(|e| e.to_string())?;
    std::fs::write(&b, json_point_list(&crate::spiky_polygon(2000, 9)))
        .map_err(|e| e.to_string())?;
    let frames = "1000";
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("flubber/whole.sh");
    let (ours_out, flub_out, rss) = (
        dir.join("ours.json"),
        dir.join("flubber.json"),
        dir.join("rss"),
    );
    let ours: Vec<&std::ffi::OsStr> = vec![
        bin.as_os_str(),
        "morph".as_ref(),
        a.as_os_str(),
        b.as_os_str(),
        "--format".as_ref(),
        "json".as_ref(),
        "--frames".as_ref(),
        frames.as_ref(),
        "-o".as_ref(),
        ours_out.as_os_str(),
    ];
    let node_dir = dir.join("node");
    let flub: Vec<&std::ffi::OsStr> = vec![
        "bash".as_ref(),
        script.as_os_str(),
        node_dir.as_os_str(),
        a.as_os_str(),
        b.as_os_str(),
        frames.as_ref(),
        flub_out.as_os_str(),
    ];
    // A first flubber run installs it (untimed); the output must replace ours each time.
    let flubber_ok = timed_run(&flub, Some(&rss));
    let runs = if args.quick { 2 } else { 5 };
    let (mut to, mut tf, mut mo, mut mf) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut bar = shapemorph_svg::Progress::new(runs as u64, "whole");
    for _ in 0..runs {
        bar.inc(1);
        let _ = std::fs::remove_file(&ours_out);
        let (t, m) = timed_run(&ours, Some(&rss))?;
        to.push(t);
        mo.extend(m);
        if flubber_ok.is_ok() {
            let _ = std::fs::remove_file(&flub_out);
            let (t, m) = timed_run(&flub, Some(&rss))?;
            tf.push(t);
            mf.extend(m);
        }
    }
    let size = |p: &Path| std::fs::metadata(p).map_or(0, |m| m.len());
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Whole process against flubber
"
    );
    let _ = writeln!(
        md,
        "Two closed polygons of 2000 vertices (`wavy_polygon(2000, 4)` and `spiky_polygon(2000, 9)`, \
         written as JSON point lists) to {frames} frames of JSON (`{{\"frames\": [{{\"t\", \"contours\"}}]}}`), \
         whole process, from reading the inputs to the written file (neither waits for the disk: \
         no fsync): `shapemorph morph A B \
         --format json --frames {frames}` (release build; exact numbers) and flubber 0.4.2 in node \
         (`interpolate(a, b, {{string: false}})`, its default resampling; `JSON.stringify`). The two \
         run alternately, {runs} times each on the shared 2-core machine; medians. Peak memory is \
         GNU time's maximum resident set.\n"
    );
    let _ = writeln!(
        md,
        "| tool | median (s) | runs (s) | peak memory (MiB) | output (bytes) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|");
    let fmt_runs = |v: &[f64]| {
        v.iter()
            .map(|t| format!("{t:.3}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (mut to_s, mut tf_s) = (to.clone(), tf.clone());
    let med_o = median(&mut to_s);
    let peak = |v: &[f64]| {
        v.iter()
            .copied()
            .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))))
    };
    let _ = writeln!(
        md,
        "| shapemorph | {med_o:.3} | {} | {} | {} |",
        fmt_runs(&to),
        peak(&mo).map_or("-".into(), |m| format!("{m:.0}")),
        size(&ours_out)
    );
    match &flubber_ok {
        Ok(_) => {
            let med_f = median(&mut tf_s);
            let _ = writeln!(
                md,
                "| flubber 0.4.2 (node) | {med_f:.3} | {} | {} | {} |",
                fmt_runs(&tf),
                peak(&mf).map_or("-".into(), |m| format!("{m:.0}")),
                size(&flub_out)
            );
            let _ = writeln!(
                md,
                "\nshapemorph / flubber: {:.2}x the time.",
                med_o / med_f
            );
        }
        Err(e) => {
            let _ = writeln!(md, "\nflubber was not timed: {e}");
        }
    }
    let _ = writeln!(md, "\nRegenerate: `cargo build --release -p shapemorph-cli && cargo run --release -p shapemorph-bench --bin eval -- whole` (needs node and npm for flubber)");
    let _ = std::fs::remove_dir_all(&dir);
    write(args, "whole-process.md", &md)
}

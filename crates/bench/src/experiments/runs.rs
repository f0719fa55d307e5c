//! Running other programs (the CLI, flubber in node) and timing them.

use std::path::{Path, PathBuf};
use std::time::Instant;

use kurbo::Point;

use crate::experiments::Res;

/// One timed run of a command: wall seconds and, given a file for it, peak resident memory
/// (MiB, through GNU time where it is installed). Without the file the command starts
/// directly (GNU time's own start-up would add milliseconds to the time).
pub(crate) fn timed_run(
    cmd: &[&std::ffi::OsStr],
    rss_file: Option<&Path>,
) -> Res<(f64, Option<f64>)> {
    let gnu_time = Path::new("/usr/bin/time");
    let mut c = if let Some(rss_file) = rss_file.filter(|_| gnu_time.exists()) {
        let mut c = std::process::Command::new(gnu_time);
        c.arg("-f").arg("%M").arg("-o").arg(rss_file).args(cmd);
        c
    } else {
        let mut c = std::process::Command::new(cmd[0]);
        c.args(&cmd[1..]);
        c
    };
    let t0 = Instant::now();
    let out = c
        .output()
        .map_err(|e| format!("cannot run {:?}: {e}", cmd[0]))?;
    let secs = t0.elapsed().as_secs_f64();
    if !out.status.success() {
        return Err(format!(
            "{:?} failed: {}",
            cmd[0],
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let rss = rss_file
        .and_then(|f| std::fs::read_to_string(f).ok())
        .and_then(|t| t.trim().lines().last()?.trim().parse::<f64>().ok())
        .map(|kib| kib / 1024.0);
    Ok((secs, rss))
}

/// The median of `v` (sorted in place).
pub(crate) fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The `shapemorph` binary beside this one (the same build profile), or an error saying to
/// build it.
pub(crate) fn cli_binary() -> Res<PathBuf> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let bin = exe.with_file_name("shapemorph");
    if !bin.exists() {
        return Err(format!(
            "{} is missing: build it first (`cargo build --release -p shapemorph-cli`)",
            bin.display()
        ));
    }
    Ok(bin)
}

/// A point list as JSON text, numbers written exactly (shortest round trip).
pub(crate) fn json_point_list(p: &[Point]) -> String {
    let items: Vec<String> = p
        .iter()
        .map(|q| {
            format!(
                "[{},{}]",
                shapemorph_svg::fmt_exact(q.x),
                shapemorph_svg::fmt_exact(q.y)
            )
        })
        .collect();
    format!("[{}]", items.join(","))
}

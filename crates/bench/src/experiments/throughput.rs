//! Interpolation throughput (`eval throughput`), with flubber timed in the same run.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use kurbo::Point;
use shapemorph::stage::{Interpolation, PathInterpolator};

use crate::experiments::{Args, Res};
use crate::report::write;

fn frame_ns(i: &dyn Interpolation, n: usize) -> f64 {
    let mut out = Vec::with_capacity(n);
    let mut frames = 0usize;
    let t0 = Instant::now();
    loop {
        for k in 0..16 {
            i.frame_into((k as f64 + 0.5) / 16.0, &mut out);
            std::hint::black_box(&out);
        }
        frames += 16;
        if t0.elapsed().as_secs_f64() > 0.3 {
            break;
        }
    }
    t0.elapsed().as_secs_f64() * 1e9 / frames as f64
}

/// Runs the experiment and writes its report.
pub fn run(args: &Args) -> Res<()> {
    let sizes = [64usize, 256, 1024, 4096, 16384, 65536];
    let mut rows = Vec::new();
    let mut inputs = Vec::new();
    for &n in &sizes {
        let a = crate::wavy_polygon(n, 5);
        let b = crate::spiky_polygon(n, 11);
        let ii = shapemorph::intrinsic::Intrinsic::default()
            .prepare(&a, &b, true)
            .map_err(|e| e.to_string())?;
        let li = shapemorph::linear::Linear::default()
            .prepare(&a, &b, true)
            .map_err(|e| e.to_string())?;
        let ti = frame_ns(&*ii, n);
        let tl = frame_ns(&*li, n);
        rows.push((n, ti, tl));
        inputs.push((a, b));
    }
    let flub = run_flubber(&inputs);
    let mut md = String::new();
    let _ = writeln!(md, "# Interpolation throughput\n");
    let _ = writeln!(
        md,
        "One frame of two closed polygons of N corresponding vertices (a wavy blob and a star), \
         prepared once; the time of a frame, per frame and per vertex. flubber (npm, run by node) \
         is timed in the same run on the same polygons, with its interpolator returning point \
         arrays (`string: false`, no added points).\n"
    );
    let _ = writeln!(md, "| N | intrinsic ns/frame | intrinsic ns/vertex | intrinsic fps | linear ns/vertex | flubber ns/vertex | flubber / intrinsic |");
    let _ = writeln!(md, "|---|---|---|---|---|---|---|");
    for (k, (n, ti, tl)) in rows.iter().enumerate() {
        let f = flub.as_ref().ok().and_then(|v| v.get(k).copied());
        let _ = writeln!(
            md,
            "| {n} | {ti:.0} | {:.2} | {:.0} | {:.2} | {} | {} |",
            ti / *n as f64,
            1e9 / ti,
            tl / *n as f64,
            f.map_or("-".into(), |x| format!("{:.2}", x / *n as f64)),
            f.map_or("-".into(), |x| format!("{:.1}x", x / ti)),
        );
    }
    if let Err(e) = &flub {
        let _ = writeln!(md, "\nflubber was not timed: {e}");
    }
    let _ = writeln!(md, "\nRegenerate: `cargo run --release -p shapemorph-bench --bin eval -- throughput` (needs node and npm for the flubber column)");
    write(args, "throughput.md", &md)
}

/// Installs flubber from the npm registry into a temporary folder and times its frames on
/// the same polygons; nanoseconds per frame for each input.
fn run_flubber(inputs: &[(Vec<Point>, Vec<Point>)]) -> Res<Vec<f64>> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("flubber/time-flubber.sh");
    let dir = std::env::temp_dir().join(format!("shapemorph-flubber-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let mut json = String::from("[");
    for (k, (a, b)) in inputs.iter().enumerate() {
        if k > 0 {
            json.push(',');
        }
        let f = |p: &[Point]| {
            p.iter()
                .map(|q| format!("[{},{}]", q.x, q.y))
                .collect::<Vec<_>>()
                .join(",")
        };
        let _ = write!(json, "[[{}],[{}]]", f(a), f(b));
    }
    json.push(']');
    let input = dir.join("polygons.json");
    std::fs::write(&input, json).map_err(|e| e.to_string())?;
    let out = std::process::Command::new("bash")
        .arg(&script)
        .arg(&dir)
        .arg(&input)
        .output()
        .map_err(|e| format!("cannot run {}: {e}", script.display()))?;
    let _ = std::fs::remove_dir_all(&dir);
    if !out.status.success() {
        return Err(format!(
            "flubber timing failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let v: Vec<f64> =
        serde_json::from_str(text.trim()).map_err(|e| format!("flubber output: {e}"))?;
    Ok(v)
}

//! Bounded work (`eval limits`): time and peak memory of the largest accepted inputs.

use std::fmt::Write as _;
use std::time::Instant;

use shapemorph::Contour;

use crate::experiments::{Args, Res};
use crate::methods::paper;
use crate::report::write;

/// Peak resident memory of this process so far, in MiB (Linux `VmHWM`), if known.
fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

/// Runs the experiment and writes its report.
pub fn run(args: &Args) -> Res<()> {
    let sizes: Vec<usize> = if args.quick {
        vec![1024, 4096]
    } else {
        vec![
            1024,
            4096,
            16384,
            65536,
            262_144,
            shapemorph::spec::MAX_SEGMENTS,
        ]
    };
    let mut md = String::new();
    let _ = writeln!(md, "# Bounded work: the largest accepted inputs\n");
    let _ = writeln!(
        md,
        "A wavy closed polygon of N vertices (every vertex becomes a sample) morphed into a \
         square with the default pipeline, then 30 frames; time and the process's peak resident \
         memory after each size (peaks only grow: each row is the most so far). N = {} is the \
         most vertices a contour may have (`MAX_SEGMENTS`); more is a clear error, and so are \
         more than {} uniform samples (`MAX_SAMPLES`) and a skip DP of more than {:.0e} steps \
         (`skip_dp::MAX_WORK`).\n",
        shapemorph::spec::MAX_SEGMENTS,
        shapemorph::spec::MAX_SAMPLES,
        shapemorph::skip_dp::MAX_WORK
    );
    let _ = writeln!(
        md,
        "| N | morph (s) | 30 frames (s) | vertices per frame | peak memory (MiB) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|");
    let square =
        Contour::polygon(&shapemorph_fixtures::square(100.0)).map_err(|e| e.to_string())?;
    for &n in &sizes {
        let a = Contour::polygon(&crate::wavy_polygon(n, 9)).map_err(|e| e.to_string())?;
        let t0 = Instant::now();
        let m = paper()
            .morph(&a, &square)
            .map_err(|e| format!("{n} vertices: {e}"))?;
        let tm = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        let mut out = Vec::with_capacity(m.vertex_count());
        for k in 0..30 {
            m.frame_into(k as f64 / 29.0, &mut out);
            std::hint::black_box(&out);
        }
        let tf = t1.elapsed().as_secs_f64();
        let rss = peak_rss_mib().map_or("-".into(), |r| format!("{r:.0}"));
        let _ = writeln!(
            md,
            "| {n} | {tm:.3} | {tf:.4} | {} | {rss} |",
            m.vertex_count()
        );
        eprintln!("limits: {n} vertices done");
    }
    let too_many = shapemorph::spec::MAX_SEGMENTS + 1;
    let e = Contour::polygon(&crate::wavy_polygon(too_many, 9))
        .err()
        .map_or("accepted".into(), |e| e.to_string());
    let _ = writeln!(md, "\n{too_many} vertices: `{e}`\n");
    let _ = writeln!(
        md,
        "Regenerate: `cargo run --release -p shapemorph-bench --bin eval -- limits`"
    );
    write(args, "limits.md", &md)
}

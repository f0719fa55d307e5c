//! The evaluation harness: the numbers that compare shapemorph with the paper and the peers.
//!
//! ```text
//! cargo run --release -p shapemorph-bench --bin eval -- all --datasets PATH [--out DIR] [--quick]
//! cargo run --release -p shapemorph-bench --bin eval -- accuracy|timing|throughput|quality|strips ...
//! cargo run --release -p shapemorph-bench --bin eval -- multi --datasets PATH [--fonts DIR]
//! cargo run --release -p shapemorph-bench --bin eval -- strips-multi [--examples DIR]
//! ```
//!
//! `PATH` is the folder that holds `mpeg7/` and `kimia99/` (SVG polygons), and `icons/` for
//! `multi`, which also reads font glyphs from `DIR` (default: where Debian's
//! `fonts-liberation` puts them). Results are
//! written as markdown tables and SVG plots to `DIR` (default `crates/bench/results`).
//! Every random choice comes from fixed seeds: the same command gives the same tables (times
//! aside).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use kurbo::{Affine, PathEl, Point};
use shapemorph::{one_to_one, Contour, Interpolation, PathInterpolator, Pipeline};
use shapemorph_bench::geometry::{
    add_normal_noise, perimeter, random_similarity, resample, signed_area, Warp,
};
use shapemorph_bench::plot::{loglog_svg, Series};
use shapemorph_fixtures::Lcg;

struct Args {
    command: String,
    datasets: Option<PathBuf>,
    fonts: Option<PathBuf>,
    examples: Option<PathBuf>,
    out: PathBuf,
    quick: bool,
}

fn usage() -> ! {
    eprintln!(
        "usage: eval <all|accuracy|timing|throughput|quality|strips|strips-multi|limits|multi|pose|curves|whole|scaling|trace> [--datasets PATH] [--fonts DIR] [--examples DIR] [--out DIR] [--quick]\n\
         PATH holds mpeg7/ and kimia99/ (needed by accuracy, timing and quality) and icons/ (multi);\n\
         DIR holds the Liberation TrueType fonts (multi; default /usr/share/fonts/truetype/liberation);\n\
         --examples DIR holds the example shapes of strips-multi (default examples/shapes)"
    );
    std::process::exit(2);
}

fn parse_args() -> Args {
    let mut it = std::env::args().skip(1);
    let command = it.next().unwrap_or_else(|| usage());
    let mut a = Args {
        command,
        datasets: None,
        fonts: None,
        examples: None,
        out: PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/results")),
        quick: false,
    };
    while let Some(x) = it.next() {
        match x.as_str() {
            "--datasets" => a.datasets = Some(PathBuf::from(it.next().unwrap_or_else(|| usage()))),
            "--fonts" => a.fonts = Some(PathBuf::from(it.next().unwrap_or_else(|| usage()))),
            "--examples" => a.examples = Some(PathBuf::from(it.next().unwrap_or_else(|| usage()))),
            "--out" => a.out = PathBuf::from(it.next().unwrap_or_else(|| usage())),
            "--quick" => a.quick = true,
            _ => usage(),
        }
    }
    a
}

fn main() {
    let args = parse_args();
    if let Err(e) = std::fs::create_dir_all(&args.out) {
        eprintln!("error: cannot create {}: {e}", args.out.display());
        std::process::exit(1);
    }
    let r = match args.command.as_str() {
        "accuracy" => accuracy(&args),
        "timing" => timing(&args),
        "throughput" => throughput(&args),
        "quality" => quality(&args),
        "strips" => strips(&args),
        "strips-multi" => strips_multi(&args),
        "limits" => limits(&args),
        "multi" => multi(&args),
        "pose" => pose(&args),
        "curves" => curves(&args),
        "whole" => whole(&args),
        "scaling" => scaling(&args),
        "trace" => trace(&args),
        "all" => accuracy(&args)
            .and_then(|_| timing(&args))
            .and_then(|_| throughput(&args))
            .and_then(|_| quality(&args))
            .and_then(|_| strips(&args))
            .and_then(|_| strips_multi(&args))
            .and_then(|_| limits(&args))
            .and_then(|_| multi(&args))
            .and_then(|_| curves(&args)),
        _ => usage(),
    };
    if let Err(e) = r {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

type Res<T> = Result<T, String>;

/// A polygon read from a dataset file.
struct NamedShape {
    name: String,
    class: String,
    points: Vec<Point>,
}

fn datasets(args: &Args) -> Res<&Path> {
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
fn load_dir(dir: &Path) -> Res<Vec<NamedShape>> {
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
fn mpeg7(d: &Path, per_class: usize) -> Res<Vec<NamedShape>> {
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

fn paper() -> Pipeline {
    shapemorph::default_pipeline()
}

/// The paper's pipeline under `pose = "free"` (any rotation, scale and position), for the
/// protocols that turn their copies at random.
fn paper_free() -> Pipeline {
    Pipeline {
        pose: shapemorph::Pose::Free,
        ..paper()
    }
}

fn flubber() -> Pipeline {
    shapemorph::flubber_pipeline()
}

fn sample_dp(samples: usize) -> Res<Pipeline> {
    Pipeline::from_toml(&format!(
        "[sampling]\nsamples = {samples}\n[detector]\ntype = \"every-sample\"\n\
         [descriptor]\ntype = \"turning-angle\"\n[matcher]\ntype = \"sample-dp\"\n[interpolator]\ntype = \"linear\"\n"
    ))
    .map_err(|e| format!("the sample-level DP baseline is not available: {e}"))
}

fn write(args: &Args, name: &str, text: &str) -> Res<()> {
    let p = args.out.join(name);
    std::fs::write(&p, text).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    eprintln!("wrote {}", p.display());
    Ok(())
}

// ---------------------------------------------------------------------------------------
// 1. Correspondence accuracy with ground truth.

#[derive(Clone, Copy)]
struct Condition {
    name: &'static str,
    noise: f64,
    warp: f64,
    rotate: bool,
    /// Render to a bitmap whose longer side is this many pixels and trace it back (0: no).
    trace: usize,
}

/// The conditions, each with its own seeds (by its place: new ones go at the end, so the
/// older rows keep their copies).
const CONDITIONS: [Condition; 10] = [
    Condition {
        name: "clean, not rotated",
        noise: 0.0,
        warp: 0.0,
        rotate: false,
        trace: 0,
    },
    Condition {
        name: "clean",
        noise: 0.0,
        warp: 0.0,
        rotate: true,
        trace: 0,
    },
    Condition {
        name: "noise 0.1%",
        noise: 0.001,
        warp: 0.0,
        rotate: true,
        trace: 0,
    },
    Condition {
        name: "noise 0.3%",
        noise: 0.003,
        warp: 0.0,
        rotate: true,
        trace: 0,
    },
    Condition {
        name: "noise 0.5%",
        noise: 0.005,
        warp: 0.0,
        rotate: true,
        trace: 0,
    },
    Condition {
        name: "noise 1%",
        noise: 0.01,
        warp: 0.0,
        rotate: true,
        trace: 0,
    },
    Condition {
        name: "warp",
        noise: 0.0,
        warp: 0.02,
        rotate: true,
        trace: 0,
    },
    Condition {
        name: "noise 2%",
        noise: 0.02,
        warp: 0.0,
        rotate: true,
        trace: 0,
    },
    Condition {
        name: "traced 256 px",
        noise: 0.0,
        warp: 0.0,
        rotate: true,
        trace: 256,
    },
    Condition {
        name: "traced 64 px",
        noise: 0.0,
        warp: 0.0,
        rotate: true,
        trace: 64,
    },
];

#[derive(Default, Clone, Copy)]
struct Tally {
    pairs: usize,
    within_1: usize,
    within_2_5: usize,
    err_sum: f64,
    failures: usize,
}

impl Tally {
    fn row(&self) -> String {
        if self.pairs == 0 {
            return "n/a | n/a | n/a".into();
        }
        format!(
            "{:.1} | {:.1} | {:.2}",
            100.0 * self.within_1 as f64 / self.pairs as f64,
            100.0 * self.within_2_5 as f64 / self.pairs as f64,
            100.0 * self.err_sum / self.pairs as f64
        )
    }
}

/// A target made from `src`: resampled to another vertex count from another start, with
/// normal noise, warped, then moved by a random similarity. Returns the target and the true
/// map of source points onto it, and the clean target's perimeter.
fn make_target(src: &[Point], cond: Condition, rng: &mut Lcg) -> (Vec<Point>, Warp, Affine, f64) {
    if cond.trace > 0 {
        return traced_target(src, cond.trace, rng);
    }
    let count = rng.below(250, 900);
    let phase = rng.next_f64() * count as f64;
    let clean = resample(src, count, phase);
    let l = perimeter(src);
    let noisy = if cond.noise > 0.0 {
        add_normal_noise(&clean, cond.noise * l, rng)
    } else {
        clean.clone()
    };
    let warp = if cond.warp > 0.0 {
        Warp::new(src, cond.warp, rng)
    } else {
        Warp::none()
    };
    let mut sim = random_similarity(rng);
    if !cond.rotate {
        // Keep scale and translation, drop the rotation: flubber's own best case.
        let c = sim.as_coeffs();
        let scale = (c[0] * c[0] + c[1] * c[1]).sqrt();
        sim = Affine::new([scale, 0.0, 0.0, scale, c[4], c[5]]);
    }
    let target: Vec<Point> = noisy.iter().map(|p| sim * warp.apply(*p)).collect();
    let clean_t: Vec<Point> = clean.iter().map(|p| sim * warp.apply(*p)).collect();
    (target, warp, sim, perimeter(&clean_t))
}

/// A target traced from a bitmap: `src` turned by a random angle, scaled so that its bounding
/// box's longer side spans `pixels` pixels (2 pixels of margin), rendered (pixel centres
/// inside, even-odd) and traced back by marching squares (the longest outline). The true map
/// is the turn and the fit; the perimeter is the moved source's.
fn traced_target(src: &[Point], pixels: usize, rng: &mut Lcg) -> (Vec<Point>, Warp, Affine, f64) {
    let turn = Affine::rotate(rng.range(0.0, std::f64::consts::TAU));
    let turned: Vec<Point> = src.iter().map(|p| turn * *p).collect();
    let (mut lo, mut hi) = (turned[0], turned[0]);
    for q in &turned {
        lo = Point::new(lo.x.min(q.x), lo.y.min(q.y));
        hi = Point::new(hi.x.max(q.x), hi.y.max(q.y));
    }
    let side = (hi.x - lo.x).max(hi.y - lo.y).max(1e-12);
    let scale = (pixels as f64 - 1.0) / side;
    // Centred in the image, a random sub-pixel offset.
    let offset = (2.0 + rng.next_f64(), 2.0 + rng.next_f64());
    let sim =
        Affine::translate(offset) * Affine::scale(scale) * Affine::translate(-lo.to_vec2()) * turn;
    let moved: Vec<Point> = src.iter().map(|p| sim * *p).collect();
    let size = pixels + 5;
    let bitmap = shapemorph_bench::trace::Bitmap::render(&moved, size, size);
    let outline = bitmap.outlines().into_iter().next().unwrap_or_default();
    (outline, Warp::none(), sim, perimeter(&moved))
}

fn score(
    p: &Pipeline,
    src: &[Point],
    tgt: &[Point],
    warp: Warp,
    sim: Affine,
    tper: f64,
    t: &mut Tally,
) {
    let (Ok(a), Ok(b)) = (Contour::polygon(src), Contour::polygon(tgt)) else {
        t.failures += 1;
        return;
    };
    let result = p.analyze(&a).and_then(|aa| {
        let bb = p.analyze(&b)?;
        let m = p.match_analyses(&aa, &bb)?;
        Ok((aa, bb, m))
    });
    let Ok((aa, bb, m)) = result else {
        t.failures += 1;
        return;
    };
    for pair in one_to_one(&m.pairs) {
        let ps = aa.feature_point(pair.source).point;
        let q = bb.feature_point(pair.target).point;
        let truth = sim * warp.apply(ps);
        let e = truth.distance(q) / tper;
        t.pairs += 1;
        t.err_sum += e;
        t.within_1 += usize::from(e <= 0.01);
        t.within_2_5 += usize::from(e <= 0.025);
    }
}

fn accuracy(args: &Args) -> Res<()> {
    let d = datasets(args)?;
    let mut shapes = load_dir(&d.join("kimia99"))?;
    shapes.extend(mpeg7(d, if args.quick { 1 } else { 2 })?);
    if args.quick {
        shapes.truncate(40);
    }
    let methods: [(&str, Pipeline); 2] = [
        // The protocol turns every copy at random: the paper's invariance, `pose = "free"`.
        (
            "paper (ipan + covariance + skip-dp), pose free",
            paper_free(),
        ),
        ("flubber-style baseline", flubber()),
    ];
    let mut tallies = vec![[Tally::default(); CONDITIONS.len()]; methods.len()];
    let mut bar = shapemorph_svg::Progress::new(shapes.len() as u64, "accuracy");
    for (k, s) in shapes.iter().enumerate() {
        bar.inc(1);
        for (c, cond) in CONDITIONS.iter().enumerate() {
            let mut rng = Lcg(1000 + 17 * k as u64 + c as u64);
            let (tgt, warp, sim, tper) = make_target(&s.points, *cond, &mut rng);
            for (mi, (_, p)) in methods.iter().enumerate() {
                score(p, &s.points, &tgt, warp, sim, tper, &mut tallies[mi][c]);
            }
        }
        if k % 20 == 0 {
            eprintln!("accuracy: {}/{} shapes", k + 1, shapes.len());
        }
    }
    let mut md = String::new();
    let _ = writeln!(md, "# Correspondence accuracy with ground truth\n");
    let _ = writeln!(
        md,
        "{} shapes (Kimia-99 and MPEG-7), each matched against a copy under a random rotation, scale \
         (0.5-2), translation, start point and resampling to 250-900 vertices; then the same with \
         Gaussian normal noise (standard deviation 0.1%, 0.3%, 0.5%, 1% and 2% of the perimeter, on every vertex), and with a smooth sine warp of 2% \
         of the bounding-box diagonal; 'traced' renders the shape, turned by a random angle, to a bitmap whose longer side spans 256 or 64 pixels \
         (a pixel is set where its centre is inside), traces the bitmap back by marching squares (`shapemorph_bench::trace`; the outline of the most points) \
         and matches the traced outline, with the true map the turn and the fit; 'clean, not rotated' drops the rotation (flubber's own best \
         case: its offset search compares positions, so it is not rotation invariant). For every one-to-one feature pair, the error is the distance \
         between the source point's true image and its partner, over the target's perimeter.\n",
        shapes.len()
    );
    let _ = writeln!(
        md,
        "| method | condition | pairs | within 1% | within 2.5% | mean error % | failed cases |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|");
    for (mi, (name, _)) in methods.iter().enumerate() {
        for (c, cond) in CONDITIONS.iter().enumerate() {
            let t = tallies[mi][c];
            let _ = writeln!(
                md,
                "| {name} | {} | {} | {} | {} |",
                cond.name,
                t.pairs,
                t.row(),
                t.failures
            );
        }
    }
    let _ = writeln!(md, "\nRegenerate: `cargo run --release -p shapemorph-bench --bin eval -- accuracy --datasets PATH`");
    write(args, "accuracy.md", &md)
}

// ---------------------------------------------------------------------------------------
// 2. The paper's Figure 8: correspondence time against the number of samples.

fn time_once(p: &Pipeline, a: &Contour, b: &Contour) -> Res<f64> {
    let t0 = Instant::now();
    let aa = p.analyze(a).map_err(|e| e.to_string())?;
    let bb = p.analyze(b).map_err(|e| e.to_string())?;
    p.match_analyses(&aa, &bb).map_err(|e| e.to_string())?;
    Ok(t0.elapsed().as_secs_f64())
}

fn timing(args: &Args) -> Res<()> {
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

// ---------------------------------------------------------------------------------------
// 3. Interpolation throughput, with flubber timed in the same run.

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

fn throughput(args: &Args) -> Res<()> {
    let sizes = [64usize, 256, 1024, 4096, 16384, 65536];
    let mut rows = Vec::new();
    let mut inputs = Vec::new();
    for &n in &sizes {
        let a = shapemorph_bench::wavy_polygon(n, 5);
        let b = shapemorph_bench::spiky_polygon(n, 11);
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

/// One timed run of a command: wall seconds and, given a file for it, peak resident memory
/// (MiB, through GNU time where it is installed). Without the file the command starts
/// directly (GNU time's own start-up would add milliseconds to the time).
fn timed_run(cmd: &[&std::ffi::OsStr], rss_file: Option<&Path>) -> Res<(f64, Option<f64>)> {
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

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The `shapemorph` binary beside this one (the same build profile), or an error saying to
/// build it.
fn cli_binary() -> Res<PathBuf> {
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
fn json_point_list(p: &[Point]) -> String {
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

/// `shapemorph match` as a whole process (reading the JSON inputs, analysing, matching,
/// the vertex correspondence, printing the pairs) at growing vertex counts: a wavy blob
/// against a star of N vertices each, every size run in turn, best and median of several.
fn scaling(args: &Args) -> Res<()> {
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
        std::fs::write(&a, json_point_list(&shapemorph_bench::wavy_polygon(n, 4)))
            .map_err(|e| e.to_string())?;
        std::fs::write(&b, json_point_list(&shapemorph_bench::spiky_polygon(n, 9)))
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

/// The whole process against flubber: two 2000-vertex polygons (a wavy blob and a star) to
/// 1000 JSON frames, `shapemorph morph` and flubber in node, alternately, median of several.
fn whole(args: &Args) -> Res<()> {
    let bin = cli_binary()?;
    let dir = std::env::temp_dir().join(format!("shapemorph-whole-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let (a, b) = (dir.join("a.json"), dir.join("b.json"));
    std::fs::write(
        &a,
        json_point_list(&shapemorph_bench::wavy_polygon(2000, 4)),
    )
    .map_err(|e| e.to_string())?;
    std::fs::write(
        &b,
        json_point_list(&shapemorph_bench::spiky_polygon(2000, 9)),
    )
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

// ---------------------------------------------------------------------------------------
// 4. Morph quality: self-intersection and area shrinkage.

#[derive(Default, Clone)]
struct Quality {
    frames: usize,
    clean_frames: usize,
    min_ratio_sum: f64,
    worst_ratio: f64,
    morphs: usize,
    failures: usize,
    /// Sum over morphs of the largest vertex step between consecutive frames (t by 0.05),
    /// as a fraction of the larger end's box diagonal, and the largest one.
    step_sum: f64,
    step_max: f64,
    /// Frames the "simple" repair blended or held.
    blended: usize,
    held: usize,
}

fn box_diagonal(p: &[Point]) -> f64 {
    let Some(first) = p.first() else { return 0.0 };
    let r = p[1..]
        .iter()
        .fold(kurbo::Rect::from_points(*first, *first), |r, q| {
            r.union_pt(*q)
        });
    r.width().hypot(r.height())
}

/// Frames at t = 0, 0.05, ..., 1 (the 19 inner ones measured); `mended` says how the
/// "simple" interpolator made a frame, when it is the one measured.
fn measure(
    i: &dyn Interpolation,
    mended: Option<&shapemorph::simple::SimpleInterpolation>,
    area_a: f64,
    area_b: f64,
    q: &mut Quality,
) {
    let mut out = Vec::new();
    let mut prev = Vec::new();
    i.frame_into(0.0, &mut prev);
    let mut last = Vec::new();
    i.frame_into(1.0, &mut last);
    let diag = box_diagonal(&prev)
        .max(box_diagonal(&last))
        .max(f64::MIN_POSITIVE);
    let mut min_ratio = f64::INFINITY;
    let mut step = 0.0f64;
    for k in 1..=20 {
        let t = k as f64 / 20.0;
        i.frame_into(t, &mut out);
        for (a, b) in prev.iter().zip(&out) {
            step = step.max(a.distance(*b) / diag);
        }
        std::mem::swap(&mut prev, &mut out);
        if k == 20 {
            break;
        }
        let f = &prev;
        q.frames += 1;
        q.clean_frames += usize::from(shapemorph::simplicity::is_simple(f, true));
        let blend = (1.0 - t) * area_a + t * area_b;
        if blend.abs() > 0.0 {
            min_ratio = min_ratio.min(signed_area(f).abs() / blend.abs());
        }
        if let Some(s) = mended {
            match s.mended(t, &mut out) {
                shapemorph::simplicity::Mended::Blend => q.blended += 1,
                shapemorph::simplicity::Mended::Hold => q.held += 1,
                shapemorph::simplicity::Mended::Raw => {}
            }
        }
    }
    q.morphs += 1;
    q.min_ratio_sum += min_ratio;
    q.step_sum += step;
    q.step_max = q.step_max.max(step);
    q.worst_ratio = if q.morphs == 1 {
        min_ratio
    } else {
        q.worst_ratio.min(min_ratio)
    };
}

const SINGLE_METHODS: [&str; 4] = [
    "paper correspondence + intrinsic",
    "paper correspondence + simple",
    "paper correspondence + linear",
    "flubber-style baseline (offset + linear)",
];

/// The single-contour rows of `eval quality` on MPEG-7 pairs.
fn quality_single(label: &str, pairs: &[(&NamedShape, &NamedShape)], md: &mut String) {
    let mut q: [Quality; 4] = Default::default();
    let mut bar = shapemorph_svg::Progress::new(pairs.len() as u64, label);
    for (a, b) in pairs.iter() {
        bar.inc(1);
        let (Ok(ca), Ok(cb)) = (Contour::polygon(&a.points), Contour::polygon(&b.points)) else {
            continue;
        };
        let (aa, ab) = (signed_area(&a.points).abs(), signed_area(&b.points).abs());
        match paper().morph(&ca, &cb) {
            Ok(m) => {
                let c = m.correspondence();
                let ii =
                    shapemorph::intrinsic::Intrinsic::default().prepare(&c.source, &c.target, true);
                let si = shapemorph::simple::SimpleInterpolation::new(
                    &c.source,
                    &c.target,
                    true,
                    &shapemorph::simple::Simple::default(),
                    None,
                );
                let li = shapemorph::linear::Linear::default().prepare(&c.source, &c.target, true);
                match (ii, si, li) {
                    (Ok(ii), Ok(si), Ok(li)) => {
                        measure(&*ii, None, aa, ab, &mut q[0]);
                        measure(&si, Some(&si), aa, ab, &mut q[1]);
                        measure(&*li, None, aa, ab, &mut q[2]);
                    }
                    _ => q[..3].iter_mut().for_each(|q| q.failures += 1),
                }
            }
            Err(_) => q[..3].iter_mut().for_each(|q| q.failures += 1),
        }
        match flubber().morph(&ca, &cb) {
            Ok(m) => {
                let c = m.correspondence();
                match shapemorph::linear::Linear::default().prepare(&c.source, &c.target, true) {
                    Ok(li) => measure(&*li, None, aa, ab, &mut q[3]),
                    Err(_) => q[3].failures += 1,
                }
            }
            Err(_) => q[3].failures += 1,
        }
    }
    for (name, q) in SINGLE_METHODS.iter().zip(&q) {
        let frames = q.frames.max(1) as f64;
        let _ = writeln!(
            md,
            "| {label} | {name} | {} | {:.1} | {:.3} | {:.3} | {:.1} | {:.1} | {:.1} | {:.1} | {} |",
            q.morphs,
            100.0 * q.clean_frames as f64 / frames,
            q.min_ratio_sum / q.morphs.max(1) as f64,
            q.worst_ratio,
            100.0 * q.step_sum / q.morphs.max(1) as f64,
            100.0 * q.step_max,
            100.0 * q.blended as f64 / frames,
            100.0 * q.held as f64 / frames,
            q.failures
        );
    }
    eprintln!("quality: {label} done");
}

/// The shape pipelines of `eval quality`: the default pipeline with each interpolator, and
/// the flubber-style baseline.
fn shape_methods() -> Vec<(&'static str, Pipeline)> {
    let with = |i: std::sync::Arc<dyn PathInterpolator>| {
        let mut p = paper();
        p.interpolator = i;
        p
    };
    vec![
        ("default pipeline + intrinsic", paper()),
        (
            "default pipeline + simple",
            with(std::sync::Arc::new(shapemorph::simple::Simple::default())),
        ),
        (
            "default pipeline + linear",
            with(std::sync::Arc::new(shapemorph::linear::Linear::default())),
        ),
        ("flubber-style baseline", flubber()),
    ]
}

/// How the simple interpolator makes each of 65 frames of a few MPEG-7 pairs (`.` a simple
/// intrinsic frame, `b` mended, `H` held), and the largest vertex step between frames.
fn trace(args: &Args) -> Res<()> {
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
        let diag = box_diagonal(&c.source).max(box_diagonal(&c.target));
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
            let x = shapemorph::simplicity::self_crossings(&f, true);
            let how = s.mended(t, &mut f);
            line.push(match (x, how) {
                (0, _) => '.',
                (_, shapemorph::simplicity::Mended::Blend) => 'b',
                (_, shapemorph::simplicity::Mended::Hold) => 'H',
                _ => '?',
            });
        }
        println!("{line}");
    }
    Ok(())
}

fn quality(args: &Args) -> Res<()> {
    let mut md = String::new();
    let _ = writeln!(md, "# Morph quality\n");
    // Shapes of several contours: the bundled examples, and the icons when given.
    let examples = args
        .examples
        .clone()
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/shapes"));
    let mut sets: Vec<(String, Vec<(String, shapemorph::Shape)>)> = vec![(
        "bundled examples".into(),
        shapemorph_bench::validity::load_shapes(&examples),
    )];
    let icons = args.datasets.as_ref().map(|d| d.join("icons"));
    match &icons {
        Some(d) if d.is_dir() => {
            sets.push(("icons".into(), shapemorph_bench::validity::load_shapes(d)));
        }
        _ => {
            eprintln!("quality: no icons folder (--datasets PATH with icons/): icon rows left out")
        }
    }
    if args.quick {
        sets.iter_mut().for_each(|(_, s)| s.truncate(6));
    }
    let _ = writeln!(
        md,
        "## Shapes of several contours\n\nEvery pair of shapes of each set (each unordered pair once), \
         {} inner frames each (t = 0.05 .. 0.95), checked exactly. 'simple' is the share of frames in \
         which every contour that is simple at both ends is simple; 'nested kept' the share of \
         (frame, pair) checks of two contours nested at both ends in which they still are (a hole \
         inside its outline); 'apart kept' the same for contours apart at both ends; 'valid' the share \
         of frames in which all of that holds. 'step' is the largest move of a vertex between \
         consecutive frames (t by 0.05) as % of the box diagonal: mean over morphs, and the worst.\n",
        shapemorph_bench::validity::INNER_FRAMES
    );
    let _ = writeln!(md, "| set | method | morphs | simple % | nested kept % | apart kept % | valid % | mean step % | worst step % | ends not simple | failed |");
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|");
    for (label, shapes) in &sets {
        for (name, p) in shape_methods() {
            let v = shapemorph_bench::validity::check_pairs(&p, shapes);
            let _ = writeln!(
                md,
                "| {label} ({} shapes) | {name} | {} |",
                shapes.len(),
                v.cells()
            );
            eprintln!("quality: {label}, {name} done");
        }
    }
    // MPEG-7 single contours.
    match datasets(args) {
        Ok(d) => {
            let shapes = mpeg7(d, 2)?;
            let mut classes: Vec<(&NamedShape, &NamedShape)> = Vec::new();
            let mut k = 0;
            while k + 1 < shapes.len() {
                if shapes[k].class == shapes[k + 1].class {
                    classes.push((&shapes[k], &shapes[k + 1]));
                    k += 2;
                } else {
                    k += 1;
                }
            }
            if args.quick {
                classes.truncate(12);
            }
            let same: Vec<(&NamedShape, &NamedShape)> = classes.clone();
            let cross: Vec<(&NamedShape, &NamedShape)> = (0..classes.len())
                .map(|i| (classes[i].0, classes[(i + 1) % classes.len()].0))
                .collect();
            let _ = writeln!(
                md,
                "\n## MPEG-7 outlines\n\n{} same-class pairs (the first two shapes of each class) and {} cross-class \
                 pairs (the first shape of each class with the next class's). 19 in-between frames each \
                 (t = 0.05 .. 0.95). 'clean frames' is the share of frames that do not self-intersect (exact \
                 test); 'area ratio' is the least ratio, over a morph's frames, of the frame's area to the linear \
                 blend of the two end areas (1 = no shrinking), averaged over morphs, and its worst case; \
                 'step' as above; 'blended' and 'held' the share of frames the simple interpolator mended by a \
                 blend of checkpoints or by holding one.\n",
                same.len(),
                cross.len()
            );
            let _ = writeln!(md, "| pairs | method | morphs | clean frames % | mean least area ratio | worst area ratio | mean step % | worst step % | blended % | held % | failed |");
            let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|");
            quality_single("same class", &same, &mut md);
            quality_single("cross class", &cross, &mut md);
        }
        Err(e) => {
            let _ = writeln!(md, "\nMPEG-7 rows left out: {e}");
        }
    }
    let _ = writeln!(md, "\nRegenerate: `cargo run --release -p shapemorph-bench --bin eval -- quality --datasets PATH`");
    write(args, "quality.md", &md)
}

// ---------------------------------------------------------------------------------------
// 5. Frame strips of a few morphs: paper pipeline vs flubber-style baseline.

fn strips(args: &Args) -> Res<()> {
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

// ---------------------------------------------------------------------------------------
// 6. Bounded work: time and peak memory of the largest accepted inputs.

/// Peak resident memory of this process so far, in MiB (Linux `VmHWM`), if known.
fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

fn limits(args: &Args) -> Res<()> {
    let sizes: Vec<usize> = if args.quick {
        vec![1024, 4096]
    } else {
        vec![1024, 4096, 16384, 65536, 262_144, shapemorph::MAX_SEGMENTS]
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
        shapemorph::MAX_SEGMENTS,
        shapemorph::MAX_SAMPLES,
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
        let a =
            Contour::polygon(&shapemorph_bench::wavy_polygon(n, 9)).map_err(|e| e.to_string())?;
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
    let too_many = shapemorph::MAX_SEGMENTS + 1;
    let e = Contour::polygon(&shapemorph_bench::wavy_polygon(too_many, 9))
        .err()
        .map_or("accepted".into(), |e| e.to_string());
    let _ = writeln!(md, "\n{too_many} vertices: `{e}`\n");
    let _ = writeln!(
        md,
        "Regenerate: `cargo run --release -p shapemorph-bench --bin eval -- limits`"
    );
    write(args, "limits.md", &md)
}

// ---------------------------------------------------------------------------------------
// 7. Shapes of several contours (module `shapemorph_bench::multi`).

fn multi(args: &Args) -> Res<()> {
    let d = args.datasets.as_deref().ok_or(
        "the multi-contour evaluation needs --datasets PATH (the folder holding icons/); none given",
    )?;
    let fonts = args
        .fonts
        .clone()
        .unwrap_or_else(|| PathBuf::from(shapemorph_bench::multi::DEFAULT_FONTS));
    let mut command =
        String::from("cargo run --release -p shapemorph-bench --bin eval -- multi --datasets PATH");
    if args.fonts.is_some() {
        command.push_str(" --fonts DIR");
    }
    let md = shapemorph_bench::multi::run(&fonts, &d.join("icons"), &command)?;
    println!("{md}");
    write(args, "multi-contour.md", &md)
}

// ---------------------------------------------------------------------------------------
// 7b. The pose (module `shapemorph_bench::pose`).

fn pose(args: &Args) -> Res<()> {
    let font = args.fonts.clone().map_or_else(
        || PathBuf::from(shapemorph_bench::pose::DEFAULT_FONT),
        |d| d.join("DejaVuSans-Bold.ttf"),
    );
    let mut command =
        String::from("cargo run --release -p shapemorph-bench --bin eval -- pose --datasets PATH");
    if args.fonts.is_some() {
        command.push_str(" --fonts DIR");
    }
    let md = shapemorph_bench::pose::run(&font, args.datasets.as_deref(), &command)?;
    println!("{md}");
    write(args, "pose.md", &md)
}

// ---------------------------------------------------------------------------------------
// 8. Frame strips of shapes of several contours (module `shapemorph_bench::multi_strips`).

fn curves(args: &Args) -> Res<()> {
    let dir = args
        .examples
        .clone()
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/shapes"));
    let (md, log) = shapemorph_bench::curves::run(&dir)?;
    for line in log {
        eprintln!("curves: {line}");
    }
    write(args, "curves.md", &md)
}

fn strips_multi(args: &Args) -> Res<()> {
    let dir = args
        .examples
        .clone()
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/shapes"));
    let (svg, log) =
        shapemorph_bench::multi_strips::strips_svg(&dir, &shapemorph_bench::multi_strips::PAIRS)?;
    for line in log {
        eprintln!("strips-multi: {line}");
    }
    write(args, "multi-strips.svg", &svg)
}

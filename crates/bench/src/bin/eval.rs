//! The evaluation harness: the numbers that compare shapemorph with the paper and the peers.
//!
//! ```text
//! cargo run --release -p shapemorph-bench --bin eval -- all --datasets PATH [--out DIR] [--quick]
//! cargo run --release -p shapemorph-bench --bin eval -- accuracy|timing|throughput|quality|strips ...
//! cargo run --release -p shapemorph-bench --bin eval -- multi --datasets PATH [--fonts DIR]
//! cargo run --release -p shapemorph-bench --bin eval -- strips-multi [--examples DIR]
//! cargo run --release -p shapemorph-bench --bin eval -- list
//! ```
//!
//! `PATH` is the folder that holds `mpeg7/` and `kimia99/` (SVG polygons), and `icons/` for
//! `multi`, which also reads font glyphs from `DIR` (default: where Debian's
//! `fonts-liberation` puts them). Results are
//! written as markdown tables and SVG plots to `DIR` (default `crates/bench/results`).
//! Every random choice comes from fixed seeds: the same command gives the same tables (times
//! aside). The experiments are the table [`shapemorph_bench::experiments::EXPERIMENTS`];
//! `list` prints it.

use std::path::PathBuf;

use shapemorph_bench::experiments::{find, Args, Res, ALL, EXPERIMENTS};

fn usage() -> ! {
    let names: Vec<&str> = EXPERIMENTS.iter().map(|e| e.name).collect();
    eprintln!(
        "usage: eval <all|{}> [--datasets PATH] [--fonts DIR] [--examples DIR] [--out DIR] [--quick]\n\
         PATH holds mpeg7/ and kimia99/ (needed by accuracy, timing and quality) and icons/ (multi);\n\
         DIR holds the Liberation TrueType fonts (multi; default /usr/share/fonts/truetype/liberation);\n\
         --examples DIR holds the example shapes of strips-multi (default examples/shapes)",
        names.join("|")
    );
    std::process::exit(2);
}

fn parse_args() -> (String, Args) {
    let mut it = std::env::args().skip(1);
    let command = it.next().unwrap_or_else(|| usage());
    let mut a = Args {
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
    (command, a)
}

/// Runs the experiments named, in order, stopping at the first error.
fn run_all(names: &[&str], args: &Args) -> Res<()> {
    for name in names {
        let e = find(name).ok_or_else(|| format!("no experiment {name}"))?;
        (e.run)(args)?;
    }
    Ok(())
}

fn main() {
    let (command, args) = parse_args();
    if command == "list" {
        for e in &EXPERIMENTS {
            println!("{:<13} {}", e.name, e.about);
        }
        return;
    }
    if command != "all" && find(&command).is_none() {
        usage();
    }
    if let Err(e) = std::fs::create_dir_all(&args.out) {
        eprintln!("error: cannot create {}: {e}", args.out.display());
        std::process::exit(1);
    }
    let r = if command == "all" {
        run_all(&ALL, &args)
    } else {
        run_all(&[command.as_str()], &args)
    };
    if let Err(e) = r {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

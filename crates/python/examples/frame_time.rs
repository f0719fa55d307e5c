//! The Rust side of `bench/frame_overhead.py`: the time of `ShapeMorph::frame_into` for the
//! morph of two JSON point lists, with the default pipeline, as the Python bindings build it.
//!
//! `cargo run --release -p shapemorph-python --example frame_time -- SRC.json TGT.json [ITERS]`
//! prints one line of JSON: `{"vertices": N, "best_ns": ..., "median_ns": ..., "sum": ...}`,
//! the best and median over 15 rounds of ITERS frames (default 2000) at t cycling through
//! 0.1, 0.2, ..., 0.9, and the sum of every coordinate of the frame at 0.5 (the Python side
//! checks that it built the same morph).

use std::time::Instant;

use shapemorph::kurbo::Point;

fn shape(path: &str) -> Result<shapemorph::Shape, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    Ok(shapemorph_svg::read_point_list(&text, true)?.shape()?)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [src, tgt, rest @ ..] = args.as_slice() else {
        return Err("usage: frame_time SRC.json TGT.json [ITERS]".into());
    };
    let iters: usize = match rest.first() {
        Some(n) => n
            .parse()
            .map_err(|_| format!("ITERS `{n}` is not a count"))?,
        None => 2000,
    };
    let morph = shapemorph::default_pipeline().morph_shapes(&shape(src)?, &shape(tgt)?)?;
    let ts: Vec<f64> = (1..10).map(|k| f64::from(k) / 10.0).collect();
    let mut out: Vec<Vec<Point>> = Vec::new();
    let mut rounds = Vec::new();
    for _ in 0..15 {
        let start = Instant::now();
        for i in 0..iters {
            morph.frame_into(ts[i % ts.len()], &mut out);
            std::hint::black_box(&out);
        }
        rounds.push(start.elapsed().as_nanos() as f64 / iters as f64);
    }
    rounds.sort_by(f64::total_cmp);
    morph.frame_into(0.5, &mut out);
    let sum: f64 = out.iter().flatten().map(|p| p.x + p.y).sum();
    println!(
        "{{\"vertices\": {}, \"best_ns\": {}, \"median_ns\": {}, \"sum\": {}}}",
        morph.vertex_count(),
        rounds[0],
        rounds[rounds.len() / 2],
        sum
    );
    Ok(())
}

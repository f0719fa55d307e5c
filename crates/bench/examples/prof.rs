use kurbo::PathEl;
use shapemorph::{Contour, SampledContour};
use std::time::Instant;

fn load(p: &str) -> Contour {
    let data = std::fs::read(p).unwrap();
    let shape = shapemorph_svg::read_svg(&data).unwrap();
    let mut v: Vec<kurbo::Point> = shape
        .path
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
    Contour::polygon(&v).unwrap()
}

fn main() {
    let d = "/work/shared/datasets/kimia99/";
    let a = load(&format!("{d}trainimage1_1.svg"));
    let b = load(&format!("{d}trainimage1_10.svg"));
    let only: Option<usize> = std::env::args().nth(1).map(|s| s.parse().unwrap());
    let reps: usize = std::env::args().nth(2).map_or(30, |s| s.parse().unwrap());
    for n in [512usize, 1024, 2048, 4096, 8192] {
        if only.is_some_and(|o| o != n) {
            continue;
        }
        let mut p = shapemorph::default_pipeline();
        p.sampling.samples = n;
        let mut best = [f64::MAX; 5];
        let mut nf = (0, 0);
        for _ in 0..reps {
            let mut t = [0.0; 5];
            let mut an = Vec::new();
            for c in [&a, &b] {
                let t0 = Instant::now();
                let s = SampledContour::new(c, &p.sampling).unwrap();
                let t1 = Instant::now();
                let f = p.detector.detect(&s).unwrap();
                let t2 = Instant::now();
                let ds = p.descriptor.describe(&s, &f).unwrap();
                let t3 = Instant::now();
                t[0] += (t1 - t0).as_secs_f64();
                t[1] += (t2 - t1).as_secs_f64();
                t[2] += (t3 - t2).as_secs_f64();
                an.push(f.len());
                std::hint::black_box(ds);
            }
            nf = (an[0], an[1]);
            let t0 = Instant::now();
            let aa = p.analyze(&a).unwrap();
            let bb = p.analyze(&b).unwrap();
            let t1 = Instant::now();
            p.match_analyses(&aa, &bb).unwrap();
            let t2 = Instant::now();
            t[3] = (t2 - t1).as_secs_f64();
            t[4] = (t2 - t0).as_secs_f64();
            for k in 0..5 {
                best[k] = best[k].min(t[k]);
            }
        }
        println!(
            "n={n:5} feats={nf:?} sample {:.3} detect {:.3} describe {:.3} match {:.3} total {:.3} ms",
            best[0] * 1e3,
            best[1] * 1e3,
            best[2] * 1e3,
            best[3] * 1e3,
            best[4] * 1e3
        );
    }
}

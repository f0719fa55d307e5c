//! Not a benchmark (those live in crates/bench): a rough ns per vertex per frame, printed by
//! `cargo test --release -p shapemorph-intrinsic --test timing -- --ignored --nocapture`.

use std::time::Instant;

use kurbo::Point;
use shapemorph_core::fixtures::{self, Lcg};
use shapemorph_core::PathInterpolator;
use shapemorph_intrinsic::Intrinsic;
use shapemorph_linear::Linear;

#[test]
#[ignore = "timing, run by hand in release"]
fn ns_per_vertex_per_frame() {
    let mut rng = Lcg(1);
    for log in [6, 8, 10, 12, 14, 16] {
        let n = 1usize << log;
        let a = fixtures::random_polygon(&mut rng, n, 50.0);
        let b = fixtures::random_polygon(&mut rng, n, 50.0);
        let frames = (1 << 22) / n;
        let mut row = format!("n={n:6}");
        let stages: [(&str, Box<dyn PathInterpolator>); 2] = [
            ("intrinsic", Box::new(Intrinsic::default())),
            ("linear", Box::new(Linear::default())),
        ];
        for (name, stage) in stages {
            let i = stage.prepare(&a, &b, true).unwrap();
            let mut out: Vec<Point> = Vec::with_capacity(n);
            let mut check = 0.0;
            let start = Instant::now();
            for k in 0..frames {
                i.frame_into((k as f64 + 0.5) / frames as f64, &mut out);
                check += out[n / 2].x;
            }
            let ns = start.elapsed().as_nanos() as f64 / (frames * n) as f64;
            assert!(check.is_finite());
            row += &format!("  {name} {ns:6.2} ns");
        }
        println!("{row}");
    }
}

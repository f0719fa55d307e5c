use shapemorph::PathInterpolator;
fn main() {
    let n = 4096;
    let a = shapemorph_bench::wavy_polygon(n, 5);
    let b = shapemorph_bench::spiky_polygon(n, 11);
    let ii = shapemorph::intrinsic::Intrinsic::default()
        .prepare(&a, &b, true)
        .unwrap();
    let reps: usize = std::env::args().nth(1).map_or(2000, |s| s.parse().unwrap());
    let mut out = Vec::with_capacity(n);
    let t0 = std::time::Instant::now();
    for r in 0..reps {
        ii.frame_into(((r % 16) as f64 + 0.5) / 16.0, &mut out);
        std::hint::black_box(&out);
    }
    println!(
        "{:.2} ns/vertex",
        t0.elapsed().as_secs_f64() * 1e9 / (reps * n) as f64
    );
}

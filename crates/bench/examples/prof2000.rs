use shapemorph::Contour;
use shapemorph_bench::{spiky_polygon, wavy_polygon};
fn main() {
    let a = Contour::polygon(&wavy_polygon(2000, 4)).unwrap();
    let t = Contour::polygon(&spiky_polygon(2000, 9)).unwrap();
    let p = shapemorph::default_pipeline();
    let reps: usize = std::env::args().nth(1).map_or(20, |s| s.parse().unwrap());
    let mut best = f64::MAX;
    for _ in 0..reps {
        let t0 = std::time::Instant::now();
        std::hint::black_box(p.morph(&a, &t).unwrap());
        best = best.min(t0.elapsed().as_secs_f64());
    }
    println!("best {:.3} ms", best * 1e3);
}

//! Correspondence accuracy with ground truth (`eval accuracy`): every dataset shape matched against
//! a turned, scaled, resampled, noisy or warped copy of itself.

use std::fmt::Write as _;

use kurbo::{Affine, Point};
use shapemorph::{numerics::one_to_one, Contour, Pipeline};
use shapemorph_fixtures::Lcg;

use crate::experiments::{Args, Res};
use crate::geometry::{add_normal_noise, perimeter, random_similarity, resample, Warp};
use crate::inputs::datasets::{datasets, load_dir, mpeg7};
use crate::methods::{flubber, paper_free};
use crate::report::write;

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
    let bitmap = crate::trace::Bitmap::render(&moved, size, size);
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

/// Runs the experiment and writes its report.
pub fn run(args: &Args) -> Res<()> {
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

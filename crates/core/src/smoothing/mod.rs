//! Arc-length Gaussian smoothing of sample positions (paper §2: the detector runs on a
//! smoothed copy so that sample-scale noise does not make corners; the descriptors may be
//! measured on one so that noise does not add to their normal variance).

use std::sync::Arc;

use kurbo::Point;

use crate::sampling::SampledContour;

mod cells;
mod dense;
mod exact;
pub(crate) mod grid;
mod kernel;
mod noise;

pub use dense::{smooth_dense, smooth_marked};
pub use grid::SmoothedGrid;
pub use noise::{noise_level, NOISE_MIN_BENDS};

use exact::smooth_at;

/// The kernel is cut at this many standard deviations (weight `e^-8`, about 3e-4).
const CUTOFF: f64 = 4.0;

/// The positions of `c`'s samples convolved with a Gaussian of standard deviation `sigma`
/// (a fraction of the perimeter) in arc length, one point per sample.
///
/// The convolution is of the sample polyline (piecewise linear in arc length), so the result
/// depends on the polyline only, not on how densely it is sampled: a polygon smooths to the
/// same curve at 256 or 1024 samples. It is computed on a uniform grid of `sigma / 8` (the
/// polyline's exact mean over each cell, a discrete Gaussian, Catmull-Rom between grid
/// points), within `1e-4 sigma` of the exact integral and in time linear in the samples;
/// where the grid would not pay (a kernel spanning few samples) and near an open contour's
/// ends, the integral is taken exactly, segment by segment in closed form. Closed contours wrap. On an open
/// contour the kernel of a sample shrinks so that it never reaches past an end
/// (`sigma_i = min(sigma, e_i / 4)`, `e_i` the arc length to the nearer end): the kernel stays
/// symmetric, so the ends stay put and nothing near an end is pulled inwards. `sigma <= 0`
/// returns the samples unchanged.
#[must_use]
pub fn smooth_points(c: &SampledContour, sigma: f64) -> Vec<Point> {
    smooth_with_grid(c, sigma).0.to_vec()
}

/// [`smooth_points`], and the grid it read the smoothed curve from where it used one (see
/// [`SmoothedGrid`]), for a caller that walks the smoothed curve at a bounded resolution. The
/// points are shared with the contour's cache (no copy: the stages that smooth at the same
/// scale read the same points).
///
/// ```
/// use shapemorph_core::{smooth_with_grid, Contour, SampledContour, SamplingParams};
/// // A regular star of 5 tips, first tip on +x.
/// let star = |n: usize, r_out: f64, r_in: f64| -> Vec<shapemorph_core::kurbo::Point> {
///     let a = |k: usize| std::f64::consts::TAU * k as f64 / (2 * n) as f64;
///     let r = |k: usize| if k % 2 == 0 { r_out } else { r_in };
///     (0..2 * n).map(|k| shapemorph_core::kurbo::Point::new(r(k) * a(k).cos(), r(k) * a(k).sin())).collect()
/// };
/// let c = Contour::polygon(&star(5, 50.0, 20.0)).unwrap();
/// let s = SampledContour::new(&c, &SamplingParams { samples: 2048 }).unwrap();
/// let (points, grid) = smooth_with_grid(&s, 0.008);
/// assert_eq!(points.len(), s.len());
/// let grid = grid.unwrap();
/// assert_eq!(grid.points().len(), 1000); // a step of sigma / 8 around the perimeter
/// ```
#[must_use]
pub fn smooth_with_grid(
    c: &SampledContour,
    sigma: f64,
) -> (Arc<Vec<Point>>, Option<Arc<SmoothedGrid>>) {
    let pts = c.points();
    if sigma <= 0.0 || pts.len() < 3 {
        return (Arc::new(pts.to_vec()), None);
    }
    let grid = c.smoothed_grid(sigma);
    let out = smoothed_samples(c, sigma, grid.as_deref());
    (out, grid)
}

/// The smoothed position of every sample (kept with the contour, so computed once per
/// `sigma`).
fn smoothed_samples(
    c: &SampledContour,
    sigma: f64,
    grid: Option<&SmoothedGrid>,
) -> Arc<Vec<Point>> {
    c.grid_cache().samples(sigma, || match grid {
        // On a closed grid every sample reads the grid (`smoothed_at` at offset 0, without
        // its per-sample tests).
        Some(g) if g.is_closed() && c.is_closed() => {
            c.samples().iter().map(|smp| g.point_at(smp.s)).collect()
        }
        _ => (0..c.len())
            .map(|i| smoothed_at(c, sigma, grid, i, 0.0))
            .collect(),
    })
}

/// The smoothed point at arc offset `x` past sample `i`: read from the grid where it covers
/// that arc length, else the exact integral ([`smooth_at`]).
fn smoothed_at(
    c: &SampledContour,
    sigma: f64,
    grid: Option<&SmoothedGrid>,
    i: usize,
    x: f64,
) -> Point {
    let s = c.samples()[i].s + x;
    let s = if c.is_closed() && s >= 1.0 {
        s - 1.0
    } else {
        s
    };
    match grid {
        Some(g) if g.covers(s) => g.at(s),
        _ => smooth_at(c, sigma, i, x),
    }
}

/// The sample after (`forward`) or before `j` among `n`, wrapping on closed contours.
#[inline]
#[must_use]
pub fn next_sample(j: usize, n: usize, closed: bool, forward: bool) -> Option<usize> {
    if forward {
        if j + 1 < n {
            Some(j + 1)
        } else if closed {
            Some(0)
        } else {
            None
        }
    } else if j > 0 {
        Some(j - 1)
    } else if closed {
        Some(n - 1)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Contour, SamplingParams};
    use shapemorph_fixtures as fixtures;

    /// A circle of `n` vertices, each moved along its radius by a Gaussian of standard
    /// deviation `noise` times the circle's perimeter (Box-Muller on the fixtures' generator).
    fn noisy_circle(n: usize, noise: f64, seed: u64) -> Vec<Point> {
        let mut rng = fixtures::Lcg(seed);
        let r = 50.0;
        let per = std::f64::consts::TAU * r;
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                let u1 = rng.next_f64().max(1e-300);
                let u2 = rng.next_f64();
                let g = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
                let rr = r + noise * per * g;
                Point::new(rr * a.cos(), rr * a.sin())
            })
            .collect()
    }

    /// The estimate recovers the noise put on a circle, at any vertex count (250 to 9000:
    /// fewer and more than the 512 samples, past the 4096 read from the grid), to within a
    /// quarter (the smoothed copy keeps a little of the noise, most where a kernel spans few
    /// vertices); a clean circle's is the curvature's bias (`σ² κ / 2`, 2e-4 here), far
    /// below; a polygon of few vertices has none.
    #[test]
    fn noise_level_recovers_the_noise() {
        for n in [250, 900, 2000, 9000] {
            let clean = noise_level(&sampled(&noisy_circle(n, 0.0, 1), true, 512), 0.008);
            assert!(clean < 5e-4, "{n} vertices, clean: {clean}");
            for noise in [0.003, 0.01, 0.02] {
                for seed in 1..4 {
                    let c = sampled(&noisy_circle(n, noise, seed), true, 512);
                    let got = noise_level(&c, 0.008);
                    assert!(
                        (got / noise - 1.0).abs() < 0.25,
                        "{n} vertices, noise {noise}, seed {seed}: {got}"
                    );
                }
            }
        }
        let square = sampled(&fixtures::square(3.0), true, 512);
        assert_eq!(noise_level(&square, 0.008), 0.0);
        let star = sampled(&fixtures::star(7, 10.0, 4.0), true, 512);
        assert_eq!(noise_level(&star, 0.008), 0.0);
        // 100 vertices, every one a corner (a jagged star): fewer than one a deviation.
        let jagged = sampled(&fixtures::star(50, 10.0, 9.0), true, 512);
        assert_eq!(noise_level(&jagged, 0.008), 0.0);
        // Its vertices are corners to the smoothing at 0.008, and the median sees them.
        assert!(noise_level(&jagged, 0.02) > 0.005);
        // No smoothing, no estimate.
        assert_eq!(
            noise_level(&sampled(&noisy_circle(600, 0.01, 1), true, 512), 0.0),
            0.0
        );
    }

    /// The estimate does not depend on the outline's placement, size or start point, nor on
    /// its direction; an open outline has one too.
    #[test]
    fn noise_level_is_invariant() {
        let pts = noisy_circle(700, 0.005, 9);
        let base = noise_level(&sampled(&pts, true, 512), 0.008);
        let moved: Vec<Point> = pts
            .iter()
            .map(|p| Point::new(3.0 * p.y - 100.0, -3.0 * p.x + 7.0))
            .collect();
        let reversed: Vec<Point> = pts.iter().rev().copied().collect();
        let started = fixtures::rotate_start(&pts, 123);
        for other in [moved, reversed, started] {
            let got = noise_level(&sampled(&other, true, 512), 0.008);
            assert!((got / base - 1.0).abs() < 1e-3, "{got} against {base}");
        }
        let open = noise_level(&sampled(&pts, false, 512), 0.008);
        assert!((open / base - 1.0).abs() < 0.1, "{open} against {base}");
    }

    fn sampled(points: &[Point], closed: bool, n: usize) -> SampledContour {
        let c = Contour::from_points(points, closed).unwrap();
        SampledContour::new(&c, &SamplingParams { samples: n }).unwrap()
    }

    #[test]
    fn the_grid_follows_the_exact_integral() {
        for (shape, closed) in [
            (fixtures::star(5, 50.0, 20.0), true),
            (fixtures::star(7, 50.0, 45.0), false),
            (
                (0..300)
                    .map(|k| {
                        let a = std::f64::consts::TAU * k as f64 / 300.0;
                        let r = 40.0 + 6.0 * (9.0 * a).sin() + 2.0 * (31.0 * a).cos();
                        Point::new(r * a.cos(), r * a.sin())
                    })
                    .collect(),
                true,
            ),
        ] {
            for sigma in [0.004, 0.008, 0.03] {
                let c = sampled(&shape, closed, 1024);
                let grid = smooth_points(&c, sigma);
                let worst = (0..c.len())
                    .map(|i| (grid[i] - smooth_at(&c, sigma, i, 0.0)).hypot())
                    .fold(0.0, f64::max);
                // Positions are in the normalised frame (perimeter 1).
                println!("sigma {sigma}: {worst:e} ({:e} sigma)", worst / sigma);
                assert!(worst < 2e-4 * sigma, "sigma {sigma}: off by {worst}");
            }
        }
    }

    /// IPAN skips the grid points less than `d_min` of arc length from an apex, as nearer
    /// than `d_min`: that needs neighbouring grid points of a closed contour no farther apart
    /// than one step of arc length. Jagged and spiky outlines, where cell means move fastest.
    #[test]
    fn grid_points_are_at_most_a_step_apart() {
        let mut rng = fixtures::Lcg(5);
        let shapes = [
            fixtures::star(5, 50.0, 20.0),
            fixtures::star(40, 50.0, 5.0),
            fixtures::random_polygon(&mut rng, 400, 50.0),
            fixtures::random_polygon(&mut rng, 3000, 50.0),
        ];
        let mut grids = 0;
        for shape in &shapes {
            for (samples, sigma) in [(4096, 0.008), (8192, 0.002), (2048, 0.03)] {
                let c = sampled(shape, true, samples);
                let Some(g) = c.smoothed_grid(sigma) else {
                    continue;
                };
                grids += 1;
                let (p, h) = (g.points(), g.step());
                for j in 0..p.len() {
                    let d = (p[(j + 1) % p.len()] - p[j]).hypot();
                    assert!(d <= h * (1.0 + 1e-9), "step {j}: {d} > {h}");
                }
            }
        }
        assert_eq!(grids, 12);
    }

    #[test]
    fn straight_line_stays_put_and_ends_are_fixed() {
        let line = [Point::new(0.0, 0.0), Point::new(10.0, 0.0)];
        let s = sampled(&line, false, 64);
        let q = smooth_points(&s, 0.05);
        for (a, b) in s.points().iter().zip(&q) {
            assert!(
                (a.y - b.y).abs() < 1e-12 && (a.x - b.x).abs() < 1e-6,
                "{a:?} {b:?}"
            );
        }
        assert_eq!(q[0], s.points()[0]);
        assert_eq!(q[q.len() - 1], s.points()[s.len() - 1]);
    }

    #[test]
    fn marked_polylines_hold_the_marks_and_not_the_density() {
        let star = fixtures::star(5, 50.0, 20.0);
        let polylines: Vec<(Vec<Point>, Vec<usize>, SampledContour)> = [300, 1024, 8192]
            .into_iter()
            .map(|n| {
                let c = sampled(&star, true, n);
                // The star's tips and notches: inserted samples.
                let marks: Vec<usize> = (0..c.len())
                    .filter(|&k| c.samples()[k].kind.is_inserted())
                    .collect();
                let (pts, at) = smooth_marked(&c, 0.008, &marks);
                for (&k, &v) in marks.iter().zip(&at) {
                    let want = smoothed_samples(&c, 0.008, c.smoothed_grid(0.008).as_deref())[k];
                    assert!((pts[v] - want).hypot() < 1e-15, "mark {k} at {n} samples");
                }
                (pts, at, c)
            })
            .collect();
        // The same grid and the same marks at every density, to rounding (a mark that falls
        // on a grid point may land on either side of it: the two points coincide).
        let length = |p: &[Point]| {
            (0..p.len())
                .map(|k| (p[(k + 1) % p.len()] - p[k]).hypot())
                .sum::<f64>()
        };
        let (base, base_at, _) = &polylines[0];
        for (pts, at, _) in &polylines[1..] {
            assert_eq!(pts.len(), base.len());
            assert!(at.iter().zip(base_at).all(|(a, b)| a.abs_diff(*b) <= 1));
            for (&a, &b) in at.iter().zip(base_at) {
                assert!((pts[a] - base[b]).hypot() < 1e-12);
            }
            assert!((length(pts) - length(base)).abs() < 1e-12);
        }
        // Marks out of order, or past the end: the dense polyline, every mark a vertex.
        let c = &polylines[1].2;
        let (pts, at) = smooth_marked(c, 0.008, &[9, 3, c.len() + 5]);
        assert_eq!(at.len(), 3);
        assert!(at.iter().all(|&v| v < pts.len()));
        assert!(at[0] > at[1] && at[2] == *at.iter().max().unwrap());
    }

    #[test]
    fn independent_of_sampling_density() {
        let star = fixtures::star(5, 50.0, 20.0);
        let a = sampled(&star, true, 256);
        let b = sampled(&star, true, 1024);
        let qa = smooth_points(&a, 0.01);
        let qb = smooth_points(&b, 0.01);
        // The star's vertices are samples of both: compare there.
        for (i, x) in a.samples().iter().enumerate() {
            if x.kind.is_inserted() {
                let j = b
                    .samples()
                    .iter()
                    .position(|y| (y.u - x.u).abs() < 1e-12)
                    .unwrap();
                assert!((qa[i] - qb[j]).hypot() < 1e-6, "{:?} {:?}", qa[i], qb[j]);
            }
        }
        // A corner is pulled inwards: smoothing moves the tip towards the centre.
        let tip = a
            .samples()
            .iter()
            .position(|x| x.kind.is_inserted())
            .unwrap();
        assert!(qa[tip].to_vec2().hypot() < a.points()[tip].to_vec2().hypot());
        let (dense, at) = smooth_dense(&a, 0.01);
        assert!(dense.len() >= a.len());
        for (i, k) in at.iter().enumerate() {
            assert!((dense[*k] - qa[i]).hypot() < 1e-12);
        }
    }
}

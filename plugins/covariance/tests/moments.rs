//! The prefix-sum covariance of a region of support or a feature element equals a direct,
//! brute-force integration over the same piece of the sample polyline.

mod common;

use common::*;
use shapemorph_core::kurbo::Point;
use shapemorph_core::{Covariance, SampledContour};
use shapemorph_covariance::{FeatureElement, RegionOfSupport};
use shapemorph_fixtures::{self as fixtures, Lcg};

/// An independent walker over the sample polyline (its own cumulative lengths).
struct Walker {
    pts: Vec<Point>,
    cum: Vec<f64>,
    closed: bool,
}

impl Walker {
    fn new(c: &SampledContour) -> Walker {
        let mut pts = c.points().to_vec();
        if c.is_closed() {
            pts.push(pts[0]);
        }
        let mut cum = vec![0.0];
        for w in pts.windows(2) {
            cum.push(cum.last().unwrap() + (w[1] - w[0]).hypot());
        }
        Walker {
            pts,
            cum,
            closed: c.is_closed(),
        }
    }

    fn total(&self) -> f64 {
        *self.cum.last().unwrap()
    }

    fn point(&self, a: f64) -> Point {
        let a = if self.closed {
            a.rem_euclid(self.total())
        } else {
            a.clamp(0.0, self.total())
        };
        let k = self
            .cum
            .partition_point(|c| *c <= a)
            .clamp(1, self.cum.len() - 1)
            - 1;
        let l = self.cum[k + 1] - self.cum[k];
        let f = if l > 0.0 { (a - self.cum[k]) / l } else { 0.0 };
        self.pts[k].lerp(self.pts[k + 1], f)
    }

    /// Covariance over arc `[a, b]` by the midpoint rule with `steps` pieces, and the length.
    fn covariance(&self, a: f64, b: f64, steps: usize) -> (Covariance, f64) {
        let h = (b - a) / steps as f64;
        let (mut sx, mut sy) = (0.0, 0.0);
        let q: Vec<Point> = (0..steps)
            .map(|k| self.point(a + (k as f64 + 0.5) * h))
            .collect();
        for p in &q {
            sx += p.x;
            sy += p.y;
        }
        let n = steps as f64;
        let (mx, my) = (sx / n, sy / n);
        let (mut xx, mut xy, mut yy) = (0.0, 0.0, 0.0);
        for p in &q {
            xx += (p.x - mx) * (p.x - mx);
            xy += (p.x - mx) * (p.y - my);
            yy += (p.y - my) * (p.y - my);
        }
        (
            Covariance {
                xx: xx / n,
                xy: xy / n,
                yy: yy / n,
            },
            b - a,
        )
    }
}

fn contours() -> Vec<SampledContour> {
    let mut rng = Lcg(17);
    let mut v: Vec<SampledContour> = fixtures::all()
        .iter()
        .map(|(_, p)| sampled_path(p, 256))
        .collect();
    for _ in 0..8 {
        let n = rng.below(3, 12);
        let pts = fixtures::random_polygon(&mut rng, n, 40.0);
        v.push(sampled_points(&pts, true, 200));
        v.push(sampled_points(&pts, false, 200));
    }
    v
}

fn assert_cov_close(got: Covariance, want: Covariance, scale: f64, what: &str) {
    let tol = 1e-6 * scale;
    for (g, w) in [(got.xx, want.xx), (got.xy, want.xy), (got.yy, want.yy)] {
        assert!((g - w).abs() <= tol, "{what}: {got:?} vs {want:?}");
    }
}

#[test]
fn region_of_support_covariance_equals_direct_integration() {
    let mut rng = Lcg(4);
    for c in contours() {
        let w = Walker::new(&c);
        let total = w.total();
        assert!((total - c.polyline_len()).abs() < 1e-12);
        for _ in 0..12 {
            let k = rng.below(0, c.len());
            let support = rng.range(0.001, 0.5);
            let ros = RegionOfSupport::new(&c, k, support).unwrap();
            let s = c.samples()[k].s * total;
            let h = support * total;
            let (a, b) = if c.is_closed() {
                (s - h, s + h)
            } else {
                ((s - h).max(0.0), (s + h).min(total))
            };
            let (want, len) = w.covariance(a, b, 40_000);
            assert!((ros.moments.len - len).abs() < 1e-12, "window length");
            assert_cov_close(ros.covariance(), want, len * len, "window");
            assert!(
                (ros.start - w.point(a)).hypot() < 1e-12 && (ros.end - w.point(b)).hypot() < 1e-12
            );
            let chord = ros.chord();
            let r_direct = want.variation(chord);
            assert!(
                (ros.ratio() - r_direct).abs() < 1e-5,
                "{} vs {r_direct}",
                ros.ratio()
            );
        }
    }
}

#[test]
fn element_and_range_covariance_equal_direct_integration() {
    let mut rng = Lcg(6);
    for c in contours() {
        let w = Walker::new(&c);
        let total = w.total();
        for _ in 0..8 {
            // A feature element between two random samples.
            let (i, j) = (rng.below(0, c.len()), rng.below(0, c.len()));
            let (i, j) = if c.is_closed() {
                (i, j)
            } else {
                (i.min(j), i.max(j))
            };
            let e = FeatureElement::new(&c, i, j).unwrap();
            let (a, mut b) = (c.samples()[i].s * total, c.samples()[j].s * total);
            if c.is_closed() && b <= a {
                b += total;
            }
            if b > a {
                let (want, len) = w.covariance(a, b, 40_000);
                assert!((e.moments.len - len).abs() < 1e-9);
                assert_cov_close(e.moments.covariance(), want, len * len, "element");
            } else {
                assert_eq!(e.moments.len, 0.0);
            }
            // A random arc range straight from the core's prefix sums.
            let a = rng.range(0.0, total);
            let b = if c.is_closed() {
                a + rng.range(0.0, total)
            } else {
                rng.range(a, total)
            };
            let m = c.moments().range(a, b);
            let (want, len) = w.covariance(a, b, 40_000);
            assert!((m.len - len).abs() < 1e-9);
            assert_cov_close(m.covariance(), want, len * len, "range");
        }
    }
}

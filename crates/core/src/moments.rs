//! Length-weighted moments of a polyline over any arc range, from prefix sums
//! (the descriptor's covariance and any other window statistic).

use kurbo::{Point, Vec2};

/// The integrals `∫ 1, x, y, x², xy, y² ds` over a piece of polyline.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Moments {
    /// Length `∫ ds`.
    pub len: f64,
    /// `∫ x ds`.
    pub x: f64,
    /// `∫ y ds`.
    pub y: f64,
    /// `∫ x² ds`.
    pub xx: f64,
    /// `∫ x y ds`.
    pub xy: f64,
    /// `∫ y² ds`.
    pub yy: f64,
}

impl Moments {
    /// The exact moments of the straight segment from `p` to `q`.
    #[must_use]
    pub fn segment(p: Point, q: Point) -> Moments {
        // Multiplications by 1/3 and 1/6 rather than divisions (within an ulp; a division
        // a term was most of the cost of the moments of a dense polyline).
        const THIRD: f64 = 1.0 / 3.0;
        const SIXTH: f64 = 1.0 / 6.0;
        let l = p.distance(q);
        Moments {
            len: l,
            x: l * (p.x + q.x) * 0.5,
            y: l * (p.y + q.y) * 0.5,
            xx: l * (p.x * p.x + p.x * q.x + q.x * q.x) * THIRD,
            xy: l * (2.0 * p.x * p.y + p.x * q.y + q.x * p.y + 2.0 * q.x * q.y) * SIXTH,
            yy: l * (p.y * p.y + p.y * q.y + q.y * q.y) * THIRD,
        }
    }

    /// The centroid `q̄ = ∫ q ds / L` (the origin for a piece of zero length).
    #[must_use]
    pub fn mean(&self) -> Point {
        if self.len > 0.0 {
            Point::new(self.x / self.len, self.y / self.len)
        } else {
            Point::ORIGIN
        }
    }

    /// The length-weighted covariance `C = 1/L ∫ (q - q̄)(q - q̄)ᵀ ds` (zero for zero length).
    #[must_use]
    pub fn covariance(&self) -> Covariance {
        if self.len <= 0.0 {
            return Covariance::default();
        }
        let m = self.mean();
        Covariance {
            xx: (self.xx / self.len - m.x * m.x).max(0.0),
            xy: self.xy / self.len - m.x * m.y,
            yy: (self.yy / self.len - m.y * m.y).max(0.0),
        }
    }
}

impl std::ops::Add for Moments {
    type Output = Moments;
    fn add(self, o: Moments) -> Moments {
        Moments {
            len: self.len + o.len,
            x: self.x + o.x,
            y: self.y + o.y,
            xx: self.xx + o.xx,
            xy: self.xy + o.xy,
            yy: self.yy + o.yy,
        }
    }
}

impl std::ops::Sub for Moments {
    type Output = Moments;
    fn sub(self, o: Moments) -> Moments {
        Moments {
            len: self.len - o.len,
            x: self.x - o.x,
            y: self.y - o.y,
            xx: self.xx - o.xx,
            xy: self.xy - o.xy,
            yy: self.yy - o.yy,
        }
    }
}

/// A symmetric 2x2 covariance matrix.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Covariance {
    /// `C_xx`.
    pub xx: f64,
    /// `C_xy = C_yx`.
    pub xy: f64,
    /// `C_yy`.
    pub yy: f64,
}

impl Covariance {
    /// Eigenvalues `(λ_max, λ_min)` and the unit eigenvector of `λ_max`, by the closed form for
    /// symmetric 2x2 matrices. An isotropic matrix reports the x axis.
    #[must_use]
    pub fn eigen(&self) -> (f64, f64, Vec2) {
        let half_tr = 0.5 * (self.xx + self.yy);
        let half_diff = 0.5 * (self.xx - self.yy);
        let r = half_diff.hypot(self.xy);
        let l1 = half_tr + r;
        let l2 = (half_tr - r).max(0.0);
        // The eigenvector of λ_max is at angle ½ atan2(2 C_xy, C_xx - C_yy).
        let theta = 0.5 * (2.0 * self.xy).atan2(self.xx - self.yy);
        let v = if r == 0.0 {
            Vec2::new(1.0, 0.0)
        } else {
            Vec2::new(theta.cos(), theta.sin())
        };
        (l1, l2, v)
    }

    /// Tangent and normal eigenvalues `(λ_T, λ_N)`: the tangent eigenvector is the one most
    /// aligned with `chord` (paper §2.1, Figure 2: a sharp spike has `λ_N > λ_T`). With a zero
    /// chord the larger eigenvalue is the tangent one.
    #[must_use]
    pub fn tangent_normal(&self, chord: Vec2) -> (f64, f64) {
        let (l1, l2, v1) = self.eigen();
        let c = chord.hypot();
        if c == 0.0 || !c.is_finite() {
            return (l1, l2);
        }
        let along = (v1.dot(chord) / c).abs();
        // The other eigenvector is v1 rotated by 90°: its alignment is the cross product's.
        let across = (v1.cross(chord) / c).abs();
        if along >= across {
            (l1, l2)
        } else {
            (l2, l1)
        }
    }

    /// The variation ratio `r = λ_N / (λ_N + λ_T)` in `[0, 1]` with the tangent chosen by
    /// `chord` (0 for a degenerate, zero matrix).
    #[must_use]
    pub fn variation(&self, chord: Vec2) -> f64 {
        let (t, n) = self.tangent_normal(chord);
        let sum = t + n;
        if sum > 0.0 && sum.is_finite() {
            (n / sum).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }
}

/// Prefix sums of the moments of a polyline (closed polylines include the closing segment),
/// for O(log n) range queries by arc length and O(1) by vertex index.
#[derive(Clone, Debug, PartialEq)]
pub struct PolylineMoments {
    points: Vec<Point>,
    /// Cumulative length at each vertex; one more entry for closed polylines (the total).
    cum: Vec<f64>,
    /// Prefix moments at each vertex, aligned with `cum`.
    prefix: Vec<Moments>,
    closed: bool,
}

impl PolylineMoments {
    /// Prefix sums over the polyline through `points`.
    #[must_use]
    pub fn new(points: &[Point], closed: bool) -> PolylineMoments {
        let n = points.len();
        let segs = if closed { n } else { n.saturating_sub(1) };
        let mut cum = Vec::with_capacity(segs + 1);
        let mut prefix = Vec::with_capacity(segs + 1);
        let mut acc = Moments::default();
        cum.push(0.0);
        prefix.push(acc);
        for k in 0..segs {
            let next = if k + 1 == n { 0 } else { k + 1 };
            let m = Moments::segment(points[k], points[next]);
            acc = acc + m;
            cum.push(acc.len);
            prefix.push(acc);
        }
        PolylineMoments {
            points: points.to_vec(),
            cum,
            prefix,
            closed,
        }
    }

    /// Total length of the polyline.
    #[must_use]
    pub fn total_len(&self) -> f64 {
        *self.cum.last().unwrap_or(&0.0)
    }

    /// Cumulative length at vertex `k`.
    #[must_use]
    pub fn arc_at(&self, k: usize) -> f64 {
        self.cum[k]
    }

    /// The point at arc length `a` in `[0, total]`.
    #[must_use]
    pub fn point_at(&self, a: f64) -> Point {
        self.locate(a).1
    }

    fn locate(&self, a: f64) -> (usize, Point) {
        let n = self.points.len();
        let segs = self.cum.len() - 1;
        if segs == 0 {
            return (0, self.points[0]);
        }
        let a = a.clamp(0.0, self.total_len());
        let k = match self.cum.binary_search_by(|c| c.total_cmp(&a)) {
            Ok(k) => k,
            Err(k) => k.saturating_sub(1),
        }
        .min(segs - 1);
        let l = self.cum[k + 1] - self.cum[k];
        let p = self.points[k];
        let q = self.points[(k + 1) % n];
        let f = if l > 0.0 {
            ((a - self.cum[k]) / l).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (k, p.lerp(q, f))
    }

    /// Moments from the polyline's start to arc length `a` in `[0, total]`.
    fn prefix_to(&self, a: f64) -> Moments {
        let segs = self.cum.len() - 1;
        if segs == 0 {
            return Moments::default();
        }
        let (k, p) = self.locate(a);
        self.prefix[k] + Moments::segment(self.points[k], p)
    }

    /// Moments over the arc range `[a, b]` (arc lengths, `a <= b`). On a closed polyline the
    /// range may leave `[0, total]` and wraps (at most one full turn); on an open one it is
    /// clipped to the ends.
    #[must_use]
    pub fn range(&self, a: f64, b: f64) -> Moments {
        let total = self.total_len();
        if b <= a || total <= 0.0 {
            return Moments::default();
        }
        if !self.closed {
            return self.prefix_to(b.min(total)) - self.prefix_to(a.max(0.0));
        }
        let span = (b - a).min(total);
        let a = a.rem_euclid(total);
        let b = a + span;
        if b <= total {
            self.prefix_to(b) - self.prefix_to(a)
        } else {
            let whole = self.prefix[self.cum.len() - 1];
            (whole - self.prefix_to(a)) + self.prefix_to(b - total)
        }
    }

    /// Moments from vertex `i` forward to vertex `j` (closed: wrapping when `j <= i`, so `i == j`
    /// is the whole loop; open: empty when `j <= i`).
    #[must_use]
    pub fn between(&self, i: usize, j: usize) -> Moments {
        let last = self.cum.len() - 1;
        if j > i {
            self.prefix[j] - self.prefix[i]
        } else if self.closed {
            (self.prefix[last] - self.prefix[i]) + self.prefix[j]
        } else {
            Moments::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tiny deterministic generator for the property tests.
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Direct numerical integration of the moments over `[a, b]`, by fine midpoint sampling.
    fn direct(pm: &PolylineMoments, a: f64, b: f64, steps: usize) -> Moments {
        let total = pm.total_len();
        let h = (b - a) / steps as f64;
        let mut m = Moments::default();
        for k in 0..steps {
            let s = a + (k as f64 + 0.5) * h;
            let p = pm.point_at(s.rem_euclid(total));
            m = m + Moments {
                len: h,
                x: p.x * h,
                y: p.y * h,
                xx: p.x * p.x * h,
                xy: p.x * p.y * h,
                yy: p.y * p.y * h,
            };
        }
        m
    }

    #[test]
    fn segment_moments_closed_form() {
        // Unit segment on the x axis from 0 to 2: ∫x = 2, ∫x² = 8/3.
        let m = Moments::segment(Point::new(0.0, 0.0), Point::new(2.0, 0.0));
        assert_eq!(m.len, 2.0);
        assert_eq!(m.x, 2.0);
        assert!((m.xx - 8.0 / 3.0).abs() < 1e-15);
        assert_eq!(m.yy, 0.0);
        // Covariance of a uniform segment of length 2: variance 4/12.
        let c = m.covariance();
        assert!((c.xx - 1.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn range_equals_direct_integration() {
        let mut rng = Lcg(7);
        for closed in [true, false] {
            for _ in 0..20 {
                let n = 3 + (rng.next() * 12.0) as usize;
                let pts: Vec<Point> = (0..n)
                    .map(|_| Point::new(rng.next() * 10.0 - 5.0, rng.next() * 10.0 - 5.0))
                    .collect();
                let pm = PolylineMoments::new(&pts, closed);
                let total = pm.total_len();
                for _ in 0..10 {
                    let (a, b) = if closed {
                        let a = rng.next() * total * 2.0 - total;
                        (a, a + rng.next() * total)
                    } else {
                        let a = rng.next() * total;
                        (a, a + rng.next() * (total - a))
                    };
                    let got = pm.range(a, b);
                    let want = direct(&pm, a, b, 200_000);
                    let tol = 1e-6 * (1.0 + want.xx.abs() + want.yy.abs());
                    for (g, w) in [
                        (got.len, want.len),
                        (got.x, want.x),
                        (got.y, want.y),
                        (got.xx, want.xx),
                        (got.xy, want.xy),
                        (got.yy, want.yy),
                    ] {
                        assert!((g - w).abs() < tol, "range [{a}, {b}]: {got:?} vs {want:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn between_matches_range() {
        let pts = [
            Point::new(0.0, 0.0),
            Point::new(3.0, 0.0),
            Point::new(3.0, 4.0),
            Point::new(0.0, 4.0),
        ];
        let pm = PolylineMoments::new(&pts, true);
        let whole = pm.between(2, 2);
        assert!((whole.len - 14.0).abs() < 1e-12);
        let wrap = pm.between(3, 1);
        let r = pm.range(pm.arc_at(3), pm.arc_at(1) + pm.total_len());
        assert!((wrap.len - r.len).abs() < 1e-12 && (wrap.xx - r.xx).abs() < 1e-9);
    }

    #[test]
    fn tangent_chosen_by_chord() {
        // A thin vertical spread with a horizontal chord: λ_N > λ_T.
        let c = Covariance {
            xx: 0.01,
            xy: 0.0,
            yy: 1.0,
        };
        let (t, n) = c.tangent_normal(Vec2::new(1.0, 0.0));
        assert!(
            (t - 0.01).abs() < 1e-15 && (n - 1.0).abs() < 1e-15,
            "{t} {n}"
        );
        assert!(c.variation(Vec2::new(1.0, 0.0)) > 0.5);
        assert!(c.variation(Vec2::new(0.0, 1.0)) < 0.5);
        let (l1, l2, v) = Covariance {
            xx: 2.0,
            xy: 1.0,
            yy: 2.0,
        }
        .eigen();
        assert!((l1 - 3.0).abs() < 1e-15 && (l2 - 1.0).abs() < 1e-15);
        assert!((v.x - v.y).abs() < 1e-15);
    }
}

//! Similarity transforms of the plane (rotation, uniform scale, translation; no reflection)
//! and their least-squares fit to point pairs (Procrustes).

use kurbo::{Affine, Point, Vec2};
use serde::{Deserialize, Serialize};

/// `p -> scale * R(rotation) * p + translation`: a rotation by `rotation` radians
/// (counter-clockwise in y-up coordinates), a uniform `scale` and a translation.
///
/// ```
/// use shapemorph_core::{Similarity, kurbo::{Point, Vec2}};
/// let s = Similarity { scale: 2.0, rotation: std::f64::consts::FRAC_PI_2, translation: Vec2::new(1.0, 0.0) };
/// let q = s.apply(Point::new(1.0, 0.0));
/// assert!((q - Point::new(1.0, 2.0)).hypot() < 1e-12);
/// assert!((s.inverse().apply(q) - Point::new(1.0, 0.0)).hypot() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Similarity {
    /// Uniform scale factor (positive).
    pub scale: f64,
    /// Rotation in radians, in `(-π, π]`.
    pub rotation: f64,
    /// Translation applied after rotation and scale.
    pub translation: Vec2,
}

impl Default for Similarity {
    fn default() -> Self {
        Similarity::IDENTITY
    }
}

impl Similarity {
    /// The identity.
    pub const IDENTITY: Similarity = Similarity {
        scale: 1.0,
        rotation: 0.0,
        translation: Vec2::ZERO,
    };

    /// The image of `p`.
    #[must_use]
    pub fn apply(&self, p: Point) -> Point {
        (self.linear(p.to_vec2()) + self.translation).to_point()
    }

    /// The image of the vector `v` (rotation and scale only).
    #[must_use]
    pub fn linear(&self, v: Vec2) -> Vec2 {
        let (s, c) = self.rotation.sin_cos();
        Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y) * self.scale
    }

    /// The inverse map (the identity when the scale is 0).
    #[must_use]
    pub fn inverse(&self) -> Similarity {
        if self.scale == 0.0 || !self.scale.is_finite() {
            return Similarity::IDENTITY;
        }
        let inv = Similarity {
            scale: 1.0 / self.scale,
            rotation: -self.rotation,
            translation: Vec2::ZERO,
        };
        Similarity {
            translation: -inv.linear(self.translation),
            ..inv
        }
    }

    /// The same map as a kurbo affine transform.
    #[must_use]
    pub fn to_affine(&self) -> Affine {
        let (s, c) = self.rotation.sin_cos();
        let k = self.scale;
        Affine::new([
            k * c,
            k * s,
            -k * s,
            k * c,
            self.translation.x,
            self.translation.y,
        ])
    }

    /// Whether every number is finite and the scale positive.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.scale.is_finite()
            && self.scale > 0.0
            && self.rotation.is_finite()
            && self.translation.is_finite()
    }

    /// The similarity that best maps `source[i]` onto `target[i]` in the least-squares sense
    /// for rotation and translation (Procrustes, no reflection), with the scale that matches
    /// the two point sets' spreads about their centroids (`sqrt(Σ|q - q̄|² / Σ|p - p̄|²)`,
    /// which, unlike the least-squares scale, does not shrink when the pairs are noisy).
    /// `None` when the lengths differ, there are fewer than two pairs, or either set has no
    /// spread.
    #[must_use]
    pub fn fit(source: &[Point], target: &[Point]) -> Option<Similarity> {
        if source.len() != target.len() || source.len() < 2 {
            return None;
        }
        let cs = mean(source);
        let ct = mean(target);
        // Each set scaled to unit size first, so that neither 1e300 nor 1e-300 coordinates
        // over- or underflow the squares.
        let spread = |p: &[Point], c: Point| {
            p.iter()
                .map(|q| (q.x - c.x).abs().max((q.y - c.y).abs()))
                .fold(0.0, f64::max)
        };
        let (ks, kt) = (spread(source, cs), spread(target, ct));
        if !(ks > 0.0 && kt > 0.0 && ks.is_finite() && kt.is_finite()) {
            return None;
        }
        let (mut re, mut im, mut ss, mut tt) = (0.0, 0.0, 0.0, 0.0);
        for (p, q) in source.iter().zip(target) {
            let a = (*p - cs) / ks;
            let b = (*q - ct) / kt;
            // Σ conj(a) b
            re += a.x * b.x + a.y * b.y;
            im += a.x * b.y - a.y * b.x;
            ss += a.hypot2();
            tt += b.hypot2();
        }
        if !(ss > 0.0 && tt > 0.0) || (re == 0.0 && im == 0.0) {
            return None;
        }
        let rotation = im.atan2(re);
        let scale = (tt / ss).sqrt() * (kt / ks);
        let lin = Similarity {
            scale,
            rotation,
            translation: Vec2::ZERO,
        };
        let s = Similarity {
            translation: ct.to_vec2() - lin.linear(cs.to_vec2()),
            ..lin
        };
        s.is_finite().then_some(s)
    }

    /// The similarity `t` of the way from the identity to `self`: rotation `t * rotation`,
    /// scale `scale^t`, and the translation that moves `pivot` along the straight line from
    /// itself to its image.
    #[must_use]
    pub fn partial(&self, t: f64, pivot: Point) -> Similarity {
        let lin = Similarity {
            scale: self.scale.powf(t),
            rotation: self.rotation * t,
            translation: Vec2::ZERO,
        };
        let end = self.apply(pivot);
        let at = pivot.lerp(end, t);
        Similarity {
            translation: at.to_vec2() - lin.linear(pivot.to_vec2()),
            ..lin
        }
    }
}

/// The mean of some points (the origin for none).
#[must_use]
pub(crate) fn mean(points: &[Point]) -> Point {
    if points.is_empty() {
        return Point::ORIGIN;
    }
    // A running mean: no overflow for coordinates near the largest doubles.
    let mut m = points[0];
    for (k, p) in points.iter().enumerate().skip(1) {
        let w = 1.0 / (k + 1) as f64;
        m = Point::new(m.x + (p.x - m.x) * w, m.y + (p.y - m.y) * w);
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_recovers_a_similarity() {
        let s = Similarity {
            scale: 3.0,
            rotation: 2.5,
            translation: Vec2::new(-4.0, 7.0),
        };
        let src = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(0.3, 2.0),
            Point::new(-1.0, 0.5),
        ];
        let tgt: Vec<Point> = src.iter().map(|p| s.apply(*p)).collect();
        let f = Similarity::fit(&src, &tgt).unwrap();
        assert!((f.scale - 3.0).abs() < 1e-12);
        assert!((f.rotation - 2.5).abs() < 1e-12);
        assert!((f.translation - s.translation).hypot() < 1e-12);
    }

    #[test]
    fn fit_refuses_degenerate_sets() {
        let p = [Point::new(1.0, 1.0), Point::new(1.0, 1.0)];
        assert!(Similarity::fit(&p, &p).is_none());
        assert!(Similarity::fit(&p[..1], &p[..1]).is_none());
    }

    #[test]
    fn partial_ends() {
        let s = Similarity {
            scale: 2.0,
            rotation: 1.0,
            translation: Vec2::new(3.0, 4.0),
        };
        let pivot = Point::new(1.0, 2.0);
        let a = s.partial(0.0, pivot);
        let b = s.partial(1.0, pivot);
        assert!((a.apply(Point::new(5.0, 6.0)) - Point::new(5.0, 6.0)).hypot() < 1e-12);
        assert!((b.apply(Point::new(5.0, 6.0)) - s.apply(Point::new(5.0, 6.0))).hypot() < 1e-12);
    }
}

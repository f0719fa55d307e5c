//! The two pieces of contour a feature point is described by (paper §2.1, §2.2): its region
//! of support, an arc-length window around it, and its feature elements, the arcs to the
//! neighbouring feature points.

use kurbo::{Point, Vec2};
use shapemorph_core::{Covariance, Moments, PolylineMoments, SampledContour};

/// The region of support `ROS(P_i)` of a feature point: the part of the sample polyline within
/// an arc-length window of half-width `support` (a fraction of the polyline's length) on each
/// side of the point, cyclic on a closed contour and clipped at the ends of an open one
/// (paper §2.1).
///
/// The paper's covariance is a sum over uniform samples; this is its density-independent form,
/// the length-weighted covariance of the polyline `C = 1/L ∫ (q - q̄)(q - q̄)ᵀ ds`, which equals
/// the paper's on uniform samples and does not change when a polygon's vertices are unevenly
/// spaced.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RegionOfSupport {
    /// The feature point `P_i`.
    pub center: Point,
    /// The window's start `A` (its arc end before `P_i`).
    pub start: Point,
    /// The window's end `B` (its arc end after `P_i`).
    pub end: Point,
    /// Length-weighted moments of the polyline over the window (O(log n) from prefix sums).
    pub moments: Moments,
    /// Convexity `ξ = +1`: `cross(P_i - A, B - P_i) >= 0` on the counter-clockwise contour.
    pub convex: bool,
}

impl RegionOfSupport {
    /// The region of support of sample `sample` (`None` when there is no such sample).
    ///
    /// At an end of an open contour the window is one-sided, so `A` (or `B`) is `P_i` itself
    /// and `cross(P_i - A, B - P_i)` is zero whatever the shape. There the bend of the window is
    /// measured at its arc midpoint `M` instead, `cross(M - A, B - M)`: this keeps the sign
    /// meaningful and makes traversing the contour backwards negate it, as it does everywhere
    /// else (an open contour is matched both ways round, paper §3.5).
    #[must_use]
    pub fn new(contour: &SampledContour, sample: usize, support: f64) -> Option<RegionOfSupport> {
        Self::on(
            contour.moments(),
            contour.points(),
            contour.is_closed(),
            sample,
            support,
        )
    }

    /// The region of support of vertex `sample` of the polyline through `points` (closed or
    /// open) whose prefix moments are `pm`, with the window measured along that polyline
    /// (`None` when there is no such vertex).
    #[must_use]
    pub fn on(
        pm: &PolylineMoments,
        points: &[Point],
        closed: bool,
        sample: usize,
        support: f64,
    ) -> Option<RegionOfSupport> {
        let total = pm.total_len();
        let center = *points.get(sample)?;
        let s = pm.arc_at(sample);
        let h = support * total;
        let (a, b) = if closed {
            (s - h, s + h)
        } else {
            ((s - h).max(0.0), (s + h).min(total))
        };
        let at = |x: f64| {
            if closed {
                pm.point_at(x.rem_euclid(total))
            } else {
                pm.point_at(x)
            }
        };
        let start = at(a);
        let end = at(b);
        let pivot = if !closed && (a >= s || b <= s) {
            at(0.5 * (a + b))
        } else {
            center
        };
        let convex = (pivot - start).cross(end - pivot) >= 0.0;
        Some(RegionOfSupport {
            center,
            start,
            end,
            moments: pm.range(a, b),
            convex,
        })
    }

    /// The chord `B - A` between the window's two ends: it picks the tangent eigenvector.
    #[must_use]
    pub fn chord(&self) -> Vec2 {
        self.end - self.start
    }

    /// The length-weighted covariance of the window.
    #[must_use]
    pub fn covariance(&self) -> Covariance {
        self.moments.covariance()
    }

    /// `(λ_T, λ_N)`: the tangent eigenvalue is the one whose eigenvector is most aligned with
    /// the chord, not the larger one (paper §2.1, Figure 2: a sharp spike has `λ_N > λ_T`).
    #[must_use]
    pub fn tangent_normal(&self) -> (f64, f64) {
        self.covariance().tangent_normal(self.chord())
    }

    /// The variation ratio `r = λ_N / (λ_N + λ_T)` in `[0, 1]`.
    #[must_use]
    pub fn ratio(&self) -> f64 {
        self.covariance().variation(self.chord())
    }

    /// The convexity sign `ξ`: `+1` convex, `-1` concave.
    #[must_use]
    pub fn convexity(&self) -> f64 {
        if self.convex {
            1.0
        } else {
            -1.0
        }
    }

    /// The feature variation `σ(P_i) = ξ r` in `[-1, 1]` (paper §2.1).
    #[must_use]
    pub fn feature_variation(&self) -> f64 {
        self.convexity() * self.ratio()
    }
}

/// A feature element: the arc of the sample polyline from one feature point forward to the
/// next, both included (paper §2.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FeatureElement {
    /// Length-weighted moments of the arc (O(1) from prefix sums).
    pub moments: Moments,
    /// The chord from the arc's first point to its last.
    pub chord: Vec2,
}

/// A chord shorter than this fraction of its element's length cannot pick a tangent: the larger
/// eigenvalue is the tangent one then.
pub const MIN_CHORD_FRACTION: f64 = 0.01;

impl FeatureElement {
    /// The arc from sample `from` forward to sample `to` (`None` when either is not a sample).
    /// On a closed contour it wraps, and `from == to` is the whole loop; on an open one it is
    /// empty unless `from < to`.
    #[must_use]
    pub fn new(contour: &SampledContour, from: usize, to: usize) -> Option<FeatureElement> {
        Self::on(contour.moments(), contour.points(), from, to)
    }

    /// The arc from vertex `from` forward to vertex `to` of the polyline through `points`
    /// whose prefix moments are `pm`, as [`FeatureElement::new`].
    #[must_use]
    pub fn on(
        pm: &PolylineMoments,
        points: &[Point],
        from: usize,
        to: usize,
    ) -> Option<FeatureElement> {
        let p = *points.get(from)?;
        let q = *points.get(to)?;
        Some(FeatureElement {
            moments: pm.between(from, to),
            chord: q - p,
        })
    }

    /// The element's variation `σ(E) = λ_N / (λ_N + λ_T)`, unsigned, with the tangent
    /// eigenvector chosen by the chord (by the larger eigenvalue when the chord is shorter
    /// than [`MIN_CHORD_FRACTION`] of the element's length).
    #[must_use]
    pub fn variation(&self) -> f64 {
        let cov = self.moments.covariance();
        if self.chord.hypot() < MIN_CHORD_FRACTION * self.moments.len {
            cov.variation(Vec2::ZERO)
        } else {
            cov.variation(self.chord)
        }
    }

    /// The element's length as a fraction of `total` (the whole polyline's length).
    #[must_use]
    pub fn size(&self, total: f64) -> f64 {
        if total > 0.0 {
            self.moments.len / total
        } else {
            0.0
        }
    }
}

//! The smoothing grid of one sampled contour and the cache that keeps it (and the smoothed
//! samples) by scale.

use std::sync::{Arc, Mutex, PoisonError};

use kurbo::{Point, Vec2};

/// The smoothed curve on a uniform grid of arc length: the polyline's means over cells of
/// width `h`, convolved with the Gaussian sampled at the same step (cut at four deviations,
/// normalised), read between grid points by Catmull-Rom interpolation. A fixed number of points
/// for a given `sigma`, so smoothing costs `O(n)` for `n` samples instead of the exact
/// integral's `O(n² sigma)`; it differs from the exact integral by under `1e-4 sigma` (the grid
/// points are the polyline's means over their cells, which blur it by a box of one step:
/// the discrete kernel's deviation is reduced to make up the Gaussian's variance).
///
/// Its points, one every [`SmoothedGrid::step`] of arc length (a fraction of the perimeter)
/// from the contour's start, lie on the smoothed curve; on an open contour those within
/// [`SmoothedGrid::margin`] of an end are smoothed with a kernel clipped at the end rather
/// than shrunk, so they are not the smoothed curve there.
#[derive(Clone, Debug, PartialEq)]
pub struct SmoothedGrid {
    pub(super) pts: Vec<Point>,
    pub(super) h: f64,
    pub(super) closed: bool,
    /// On an open contour, the arc length from each end within which the kernel would
    /// reach past the end: those points are smoothed exactly, with a shrunk kernel.
    pub(super) margin: f64,
    pub(super) total: f64,
}

/// The smoothings already computed for one sampled contour, by `sigma`: the grid and the
/// smoothed samples, so that a detector and a descriptor that smooth at the same scale (the
/// default pipeline's do) share them. At most [`GridCache::KEEP`] scales are kept (the
/// latest). Equality ignores it; a clone shares what it holds.
#[derive(Default)]
pub(crate) struct GridCache(Mutex<Vec<Kept>>);

/// What [`GridCache`] keeps for one `sigma` (by its bits).
#[derive(Clone)]
struct Kept {
    key: u64,
    grid: Option<Option<Arc<SmoothedGrid>>>,
    samples: Option<Arc<Vec<Point>>>,
}

impl GridCache {
    const KEEP: usize = 4;

    /// Reads (`get`) or, where it returns `None`, computes and stores (`put`) what is kept
    /// for `sigma`. The computing runs without the lock held; a value computed meanwhile by
    /// another thread is the same.
    fn with<T: Clone>(
        &self,
        sigma: f64,
        get: impl Fn(&Kept) -> Option<T>,
        compute: impl FnOnce() -> T,
        put: impl FnOnce(&mut Kept, T),
    ) -> T {
        let key = sigma.to_bits();
        let lock = || self.0.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(v) = lock().iter().find(|k| k.key == key).and_then(&get) {
            return v;
        }
        let value = compute();
        let mut kept = lock();
        let at = match kept.iter().position(|k| k.key == key) {
            Some(at) => at,
            None => {
                if kept.len() >= Self::KEEP {
                    kept.remove(0);
                }
                kept.push(Kept {
                    key,
                    grid: None,
                    samples: None,
                });
                kept.len() - 1
            }
        };
        if let Some(v) = get(&kept[at]) {
            return v;
        }
        put(&mut kept[at], value.clone());
        value
    }

    /// The grid for `sigma`, built by `build` unless it is kept already.
    pub(crate) fn grid(
        &self,
        sigma: f64,
        build: impl FnOnce() -> Option<SmoothedGrid>,
    ) -> Option<Arc<SmoothedGrid>> {
        self.with(
            sigma,
            |k| k.grid.clone(),
            || build().map(Arc::new),
            |k, g| k.grid = Some(g),
        )
    }

    /// The smoothed samples for `sigma`, computed by `build` unless they are kept already.
    pub(crate) fn samples(
        &self,
        sigma: f64,
        build: impl FnOnce() -> Vec<Point>,
    ) -> Arc<Vec<Point>> {
        self.with(
            sigma,
            |k| k.samples.clone(),
            || Arc::new(build()),
            |k, v| k.samples = Some(v),
        )
    }
}

impl Clone for GridCache {
    fn clone(&self) -> Self {
        GridCache(Mutex::new(
            self.0
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .clone(),
        ))
    }
}

impl PartialEq for GridCache {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::fmt::Debug for GridCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kept = self.0.lock().unwrap_or_else(PoisonError::into_inner).len();
        write!(f, "GridCache({kept} kept)")
    }
}

impl SmoothedGrid {
    /// The grid points, in order along the contour.
    #[must_use]
    pub fn points(&self) -> &[Point] {
        &self.pts
    }

    /// The arc length between two grid points (perimeter fraction).
    #[must_use]
    pub fn step(&self) -> f64 {
        self.h
    }

    /// Whether the contour is closed (the grid wraps: its last point is followed by the
    /// first).
    #[must_use]
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// On an open contour, the arc length from each end within which the grid is not the
    /// smoothed curve.
    #[must_use]
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// The smoothed point at arc length `s` (a fraction of the sample polyline, in `[0, 1]`;
    /// on a closed contour 1 is the start again), read between the grid points around it. On
    /// an open contour, within [`margin`](Self::margin) of an end, it is the grid's, not the
    /// smoothed curve.
    ///
    /// ```
    /// use shapemorph_core::{Contour, SampledContour, SamplingParams};
    /// let c = Contour::polygon(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(shapemorph_core::kurbo::Point::from)).unwrap();
    /// let s = SampledContour::new(&c, &SamplingParams { samples: 2048 }).unwrap();
    /// let grid = s.smoothed_grid(0.008).unwrap();
    /// // At a grid point, the grid point itself.
    /// let k = 10;
    /// assert!((grid.point_at(k as f64 * grid.step()) - grid.points()[k]).hypot() < 1e-12);
    /// ```
    #[must_use]
    pub fn point_at(&self, s: f64) -> Point {
        self.at(if self.closed && s >= 1.0 { s - 1.0 } else { s })
    }

    /// Whether the grid gives the smoothed point at arc length `s` (on an open contour,
    /// not near an end, where the kernel shrinks).
    pub(super) fn covers(&self, s: f64) -> bool {
        self.closed || (s >= self.margin && s <= self.total - self.margin)
    }

    /// The smoothed point at arc length `s`: Catmull-Rom between the grid points around it
    /// (the smoothed curve varies on the scale of `sigma`, eight grid steps, so the cubic
    /// follows it to about `1e-4 sigma`).
    #[inline]
    pub(super) fn at(&self, s: f64) -> Point {
        let m = self.pts.len();
        let x = (s / self.h).max(0.0);
        // `as usize` is the floor of a non-negative value, without a libm call.
        let j = (x as usize).min(m - 1);
        let f = (x - j as f64).clamp(0.0, 1.0);
        if j >= 1 && j + 2 < m {
            let [p0, p1, p2, p3] = [j - 1, j, j + 1, j + 2].map(|k| self.pts[k].to_vec2());
            return catmull_rom(p0, p1, p2, p3, f);
        }
        let idx = |d: isize| -> usize {
            let k = j as isize + d;
            if self.closed {
                k.rem_euclid(m as isize) as usize
            } else {
                k.clamp(0, m as isize - 1) as usize
            }
        };
        let [p0, p1, p2, p3] = [-1, 0, 1, 2].map(|d| self.pts[idx(d)].to_vec2());
        catmull_rom(p0, p1, p2, p3, f)
    }
}

/// The Catmull-Rom cubic through `p1` (at `f = 0`) and `p2` (at `f = 1`).
#[inline]
fn catmull_rom(p0: Vec2, p1: Vec2, p2: Vec2, p3: Vec2, f: f64) -> Point {
    let (f2, f3) = (f * f, f * f * f);
    let v = p1 * (1.5 * f3 - 2.5 * f2 + 1.0)
        + p2 * (-1.5 * f3 + 2.0 * f2 + 0.5 * f)
        + p0 * (-0.5 * f3 + f2 - 0.5 * f)
        + p3 * (0.5 * f3 - 0.5 * f2);
    v.to_point()
}

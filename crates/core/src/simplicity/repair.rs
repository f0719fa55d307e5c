//! The bounded repair: frames kept valid by mending stretches of invalid raw frames.

use std::sync::OnceLock;

use kurbo::Point;

/// Frames a [`Repair`] can mend: the raw frames, the validity test, and the straight blend.
pub trait RepairFrames {
    /// A frame (a point list, or a list of them).
    type Frame: Default;

    /// The raw frame at `t` into `out`.
    fn raw(&self, t: f64, out: &mut Self::Frame);

    /// Whether `frame` is valid.
    fn valid(&self, frame: &Self::Frame) -> bool;

    /// `a` blended straight into `b` at `s` into `out` (`a` and `b` have one structure).
    fn blend(&self, a: &Self::Frame, b: &Self::Frame, s: f64, out: &mut Self::Frame);

    /// `from` copied into `out`.
    fn copy(&self, from: &Self::Frame, out: &mut Self::Frame);
}

/// How a [`Repair`] made a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Mended {
    /// The raw frame was valid.
    Raw,
    /// A frame of the mended path: the raw frame drawn toward the straight blend of the
    /// valid checkpoint frames around `t`.
    Blend,
    /// A frame of the mended path held from a sub-step near `t` (the path is invalid at `t`).
    Hold,
}

/// Weights of the raw frame in the mended paths tried, most raw first.
const MIX: [f64; 8] = [0.875, 0.75, 0.625, 0.5, 0.375, 0.25, 0.125, 0.0];

/// Most sub-steps a mended path is tested at.
const MAX_SUBSTEPS: usize = 64;

/// The mended path of one stretch of checkpoints `lo..hi`: the weight of the raw frame and
/// which of its sub-steps are valid.
#[derive(Clone, Debug, PartialEq)]
struct Plan {
    mix: f64,
    valid: Vec<bool>,
}

/// The bounded repair of a frame function (module docs): `checkpoints` steps, each tested
/// once, when first needed.
///
/// A stretch between two valid checkpoints `ta < tb` with an invalid checkpoint between them
/// (or, between two neighbouring valid checkpoints, a `t` whose raw frame is invalid) is
/// mended as a whole: its frames are `S(s) + w (R(t) - S(s))`, `S` the straight blend of the
/// raw frames at `ta` and `tb`, `s = (t - ta) / (tb - ta)`, `R` the raw frame, for the
/// largest weight `w` of `0.875, 0.75, ..., 0` whose path is valid at every sub-step tested
/// (up to 64; else the weight with the fewest invalid ones). The path meets the raw frames at
/// `ta` and `tb`, so the frames stay continuous there. A frame of the path that is invalid is
/// replaced by the nearest valid sub-step (a short hold); the path's ends are valid, so every
/// frame returned is.
///
/// ```
/// use shapemorph_core::simplicity::{Mended, Repair, RepairFrames};
/// /// Numbers for frames, valid when not negative; raw frames dip below 0 in the middle.
/// struct Dip;
/// impl RepairFrames for Dip {
///     type Frame = f64;
///     fn raw(&self, t: f64, out: &mut f64) { *out = 1.0 - 8.0 * t * (1.0 - t); }
///     fn valid(&self, f: &f64) -> bool { *f >= 0.0 }
///     fn blend(&self, a: &f64, b: &f64, s: f64, out: &mut f64) { *out = a + s * (b - a); }
///     fn copy(&self, from: &f64, out: &mut f64) { *out = *from; }
/// }
/// let repair = Repair::new(16);
/// let mut f = 0.0;
/// assert_eq!(repair.frame_into(&Dip, 0.5, &mut f), Mended::Blend);
/// assert!(f >= 0.0);
/// assert_eq!(repair.frame_into(&Dip, 0.01, &mut f), Mended::Raw);
/// ```
#[derive(Debug)]
pub struct Repair {
    valid: Box<[OnceLock<bool>]>,
    plans: std::sync::Mutex<std::collections::BTreeMap<(usize, usize), std::sync::Arc<Plan>>>,
}

impl Clone for Repair {
    fn clone(&self) -> Self {
        let plans = match self.plans.lock() {
            Ok(p) => p.clone(),
            Err(e) => e.into_inner().clone(),
        };
        Repair {
            valid: self
                .valid
                .iter()
                .map(|v| {
                    let c = OnceLock::new();
                    if let Some(x) = v.get() {
                        let _ = c.set(*x);
                    }
                    c
                })
                .collect(),
            plans: std::sync::Mutex::new(plans),
        }
    }
}

/// Scratch frames of one mended frame.
struct Work<T> {
    a: T,
    b: T,
    raw: T,
}

impl Repair {
    /// A repair over checkpoints `k / checkpoints` (at least 1).
    #[must_use]
    pub fn new(checkpoints: usize) -> Repair {
        let k = checkpoints.max(1);
        Repair {
            valid: (0..=k).map(|_| OnceLock::new()).collect(),
            plans: std::sync::Mutex::new(std::collections::BTreeMap::new()),
        }
    }

    fn steps(&self) -> usize {
        self.valid.len() - 1
    }

    fn time(&self, k: usize) -> f64 {
        k as f64 / self.steps() as f64
    }

    fn checkpoint_valid<F: RepairFrames>(
        &self,
        frames: &F,
        k: usize,
        scratch: &mut F::Frame,
    ) -> bool {
        if k == 0 || k == self.steps() {
            return true;
        }
        *self.valid[k].get_or_init(|| {
            frames.raw(self.time(k), scratch);
            frames.valid(scratch)
        })
    }

    /// The frame of the path of weight `mix` over `lo..hi` at `t` into `out`; `w.a`, `w.b`
    /// hold the raw frames at the stretch's ends.
    fn path_frame<F: RepairFrames>(
        &self,
        frames: &F,
        (lo, hi): (usize, usize),
        mix: f64,
        t: f64,
        w: &mut Work<F::Frame>,
        out: &mut F::Frame,
    ) {
        let (ta, tb) = (self.time(lo), self.time(hi));
        let s = ((t - ta) / (tb - ta)).clamp(0.0, 1.0);
        frames.blend(&w.a, &w.b, s, out);
        if mix > 0.0 {
            frames.raw(t, &mut w.raw);
            let straight = std::mem::take(out);
            frames.blend(&straight, &w.raw, mix, out);
        }
    }

    /// The plan of stretch `lo..hi` (made once).
    fn plan<F: RepairFrames>(
        &self,
        frames: &F,
        stretch: (usize, usize),
        w: &mut Work<F::Frame>,
    ) -> std::sync::Arc<Plan> {
        fn lock(
            r: &Repair,
        ) -> std::sync::MutexGuard<
            '_,
            std::collections::BTreeMap<(usize, usize), std::sync::Arc<Plan>>,
        > {
            match r.plans.lock() {
                Ok(g) => g,
                Err(e) => e.into_inner(),
            }
        }
        if let Some(p) = lock(self).get(&stretch) {
            return p.clone();
        }
        let (lo, hi) = stretch;
        let subs = (8 * (hi - lo)).clamp(8, MAX_SUBSTEPS);
        let (ta, tb) = (self.time(lo), self.time(hi));
        let mut f = F::Frame::default();
        let mut test = |mix: f64, w: &mut Work<F::Frame>, all: bool| -> Vec<bool> {
            let mut v = vec![true; subs + 1];
            for (j, ok) in v.iter_mut().enumerate().take(subs).skip(1) {
                let t = ta + (tb - ta) * j as f64 / subs as f64;
                self.path_frame(frames, stretch, mix, t, w, &mut f);
                *ok = frames.valid(&f);
                if !*ok && !all {
                    break;
                }
            }
            v
        };
        let mut best: Option<(usize, Plan)> = None;
        for &mix in &MIX {
            let v = test(mix, w, false);
            if v.iter().all(|x| *x) {
                best = Some((0, Plan { mix, valid: v }));
                break;
            }
        }
        let plan = best.map_or_else(
            || {
                // No path valid throughout: the one with the fewest invalid sub-steps.
                let mut pick: Option<(usize, Plan)> = None;
                for &mix in &MIX {
                    let v = test(mix, w, true);
                    let bad = v.iter().filter(|x| !**x).count();
                    if pick.as_ref().is_none_or(|(b, _)| bad < *b) {
                        pick = Some((bad, Plan { mix, valid: v }));
                    }
                }
                pick.map_or(
                    Plan {
                        mix: 0.0,
                        valid: vec![true, true],
                    },
                    |(_, p)| p,
                )
            },
            |(_, p)| p,
        );
        let plan = std::sync::Arc::new(plan);
        lock(self).insert(stretch, plan.clone());
        plan
    }

    /// The frame at `t` into `out`, and how it was made. `t` is in `[0, 1]`; the raw frames
    /// at 0 and 1 must be valid for the result to be (it is then, always). Frames that need
    /// mending allocate scratch; the first one of a stretch also tests its paths.
    pub fn frame_into<F: RepairFrames>(&self, frames: &F, t: f64, out: &mut F::Frame) -> Mended {
        let k = self.steps();
        let x = t * k as f64;
        if !(x > 0.0 && x < k as f64) {
            frames.raw(t, out);
            return Mended::Raw;
        }
        let (below, above) = (x.floor() as usize, (x.floor() as usize + 1).min(k));
        let mut w = Work {
            a: F::Frame::default(),
            b: F::Frame::default(),
            raw: F::Frame::default(),
        };
        let ends_valid = self.checkpoint_valid(frames, below, &mut w.a)
            && self.checkpoint_valid(frames, above, &mut w.a);
        if ends_valid {
            frames.raw(t, out);
            if frames.valid(out) {
                return Mended::Raw;
            }
        }
        // The stretch around t between valid checkpoints.
        let mut lo = below;
        while !self.checkpoint_valid(frames, lo, &mut w.a) {
            lo -= 1;
        }
        let mut hi = above;
        while !self.checkpoint_valid(frames, hi, &mut w.a) {
            hi += 1;
        }
        frames.raw(self.time(lo), &mut w.a);
        frames.raw(self.time(hi), &mut w.b);
        let plan = self.plan(frames, (lo, hi), &mut w);
        self.path_frame(frames, (lo, hi), plan.mix, t, &mut w, out);
        if frames.valid(out) {
            return Mended::Blend;
        }
        // The nearest valid sub-step (the ends always are).
        let subs = plan.valid.len() - 1;
        let (ta, tb) = (self.time(lo), self.time(hi));
        let at = ((t - ta) / (tb - ta) * subs as f64).clamp(0.0, subs as f64);
        let j = (0..=subs)
            .filter(|&j| plan.valid[j])
            .min_by(|&i, &j| {
                (i as f64 - at)
                    .abs()
                    .total_cmp(&(j as f64 - at).abs())
                    .then(i.cmp(&j))
            })
            .unwrap_or(0);
        let tj = ta + (tb - ta) * j as f64 / subs as f64;
        self.path_frame(frames, (lo, hi), plan.mix, tj, &mut w, out);
        if j == 0 || j == subs || !frames.valid(out) {
            frames.copy(if j * 2 < subs { &w.a } else { &w.b }, out);
        }
        Mended::Hold
    }
}

/// [`RepairFrames`] helpers for point lists: the straight blend of two.
pub fn blend_points(a: &[Point], b: &[Point], s: f64, out: &mut Vec<Point>) {
    out.clear();
    out.extend(a.iter().zip(b).map(|(p, q)| p.lerp(*q, s)));
}

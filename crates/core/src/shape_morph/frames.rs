//! The frames of a `ShapeMorph`: the parts placed by their references, as point lists and
//! as paths.

use kurbo::{BezPath, Point, Vec2};
use smallvec::SmallVec;

use crate::morph::polygon_path;
use crate::similarity::mean;

use super::placement::{cinv, cmul, motion, polar_lerp};
use super::{Part, PartKind, Reference, ShapeMorph};

impl ShapeMorph {
    /// The frame at `t`, clamped to `[0, 1]` (NaN is taken as 0, the source; see
    /// [`Morph::frame`](crate::Morph::frame)): one point list per contour.
    #[must_use]
    pub fn frame(&self, t: f64) -> Vec<Vec<Point>> {
        let mut out = Vec::new();
        self.frame_into(t, &mut out);
        out
    }

    /// Writes the frame at `t` into `out` (one list per contour, replacing its contents). No
    /// allocation once `out` holds room for every contour's vertices, for shapes in which at
    /// most 8 contours are followed by others.
    pub fn frame_into(&self, t: f64, out: &mut Vec<Vec<Point>>) {
        self.frame_mended(t, out);
    }

    /// The frame at `t` as the parts' interpolations and the placement make it, before any
    /// repair of the whole frame (`t` clamped to `[0, 1]`).
    pub(crate) fn raw_frame_into(&self, t: f64, out: &mut Vec<Vec<Point>>) {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        out.resize_with(self.parts.len(), Vec::new);
        let mut motions: SmallVec<[(Vec2, Point); 8]> =
            SmallVec::from_elem((Vec2::new(1.0, 0.0), Point::ORIGIN), self.references);
        let whole = self.assignment.transform;
        let pivot = self.pivot;
        for &k in &self.order {
            let part = &self.parts[k];
            let buf = &mut out[k];
            let (z, g) = match part.reference {
                Reference::Own => (Vec2::new(1.0, 0.0), Point::ORIGIN),
                Reference::Part(q) => {
                    let slot = self.parts[q].slot.unwrap_or(0);
                    motions[slot]
                }
                Reference::Whole => {
                    let s = whole.partial(t, pivot);
                    (Vec2::from_angle(s.rotation) * s.scale, s.apply(pivot))
                }
            };
            let placed = g + cmul(z, polar_lerp(part.offset0, part.offset1, t));
            // Placed by its reference, unless that overflows (parts of wildly different
            // sizes near the limits of double precision): then on its own.
            let followed = part.reference != Reference::Own && placed.is_finite() && z.is_finite();
            self.write_part(part, t, buf, followed.then_some((z, placed)));
            if followed && !buf.iter().all(|p| p.is_finite()) {
                self.write_part(part, t, buf, None);
            }
            if let Some(slot) = part.slot {
                motions[slot] = motion(&part.rest0, part.rest0_norm, part.rest0_unit, buf);
            }
        }
    }

    /// Writes part `part` at `t` into `buf`: placed at `placed` and turned and scaled by `z`
    /// (its reference's motion) when `follow` is given, else where its own interpolation (or
    /// a straight line, for a part without a partner) puts it.
    fn write_part(&self, part: &Part, t: f64, buf: &mut Vec<Point>, follow: Option<(Vec2, Point)>) {
        let whole = self.assignment.transform;
        match &part.kind {
            PartKind::Paired(m) => {
                m.frame_into(t, buf);
                if let Some((_, placed)) = follow {
                    if t > 0.0 && t < 1.0 {
                        let shift = placed - mean(buf);
                        for p in buf.iter_mut() {
                            *p += shift;
                        }
                    }
                }
            }
            PartKind::Vanishing { rest } => {
                buf.clear();
                if t == 0.0 {
                    buf.extend_from_slice(rest);
                } else {
                    let (zz, at) = match follow {
                        Some((z, placed)) => (z * (1.0 - t), placed),
                        None => (Vec2::new(1.0 - t, 0.0), part.centre0.lerp(part.centre1, t)),
                    };
                    let c = part.centre0;
                    buf.extend(rest.iter().map(|p| at + cmul(zz, *p - c)));
                }
            }
            PartKind::Appearing { rest } => {
                buf.clear();
                if t == 1.0 {
                    buf.extend_from_slice(rest);
                } else {
                    let (zz, at) = match follow {
                        Some((z, placed)) => {
                            let m1 = match part.reference {
                                Reference::Part(q) => self.parts[q].motion1,
                                _ => Vec2::from_angle(whole.rotation) * whole.scale,
                            };
                            (cmul(z, cinv(m1)) * t, placed)
                        }
                        None => (Vec2::new(t, 0.0), part.centre0.lerp(part.centre1, t)),
                    };
                    let c = part.centre1;
                    buf.extend(rest.iter().map(|p| at + cmul(zz, *p - c)));
                }
            }
        }
    }

    /// The frame at `t` as one kurbo path, every contour a subpath (closed ones with
    /// `ClosePath`), in frame order.
    #[must_use]
    pub fn frame_path(&self, t: f64) -> BezPath {
        let mut path = BezPath::new();
        for (k, c) in self.frame(t).iter().enumerate() {
            path.extend(polygon_path(c, self.parts[k].closed));
        }
        path
    }

    /// The frame at `t` as cubic Béziers within `tolerance` (input units), every contour a
    /// subpath in frame order, corners kept as corners (see [`Morph::frame_bezpath`](crate::Morph::frame_bezpath), also for
    /// a `tolerance` that is not a positive finite number). A vanished contour is a
    /// degenerate subpath (`MoveTo`, `ClosePath`).
    #[must_use]
    pub fn frame_bezpath(&self, t: f64, tolerance: f64) -> BezPath {
        let mut path = BezPath::new();
        for (k, c) in self.frame(t).iter().enumerate() {
            crate::curves::fit_into(c, self.parts[k].closed, tolerance, &mut path);
        }
        path
    }

    /// The frames at `ts` as cubic Béziers of one command structure, every contour a
    /// subpath fitted compatibly across the frames (see [`Morph::frames_bezpath`](crate::Morph::frames_bezpath)).
    #[must_use]
    pub fn frames_bezpath(&self, ts: &[f64], tolerance: f64) -> Vec<BezPath> {
        let frames: Vec<Vec<Vec<Point>>> = ts.iter().map(|&t| self.frame(t)).collect();
        let closed: Vec<bool> = self.parts.iter().map(|p| p.closed).collect();
        crate::curves::fit_compatible_contours(&frames, &closed, tolerance)
    }
}

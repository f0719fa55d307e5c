//! Frame validity of shape morphs (`eval quality`, shape part): in every inner frame, is
//! every contour simple, does every contour inside another at both ends stay inside, do
//! parts apart at both ends stay apart; for each interpolator, on pairs of shapes of
//! several contours. Decided exactly ([`shapemorph::numerics::simplicity`]).

use std::path::{Path, PathBuf};

use kurbo::Point;
use shapemorph::numerics::simplicity::{relations, Relation};
use shapemorph::{Pipeline, Shape, ShapeMorph};

/// Inner frames checked: t = 0.05, 0.10, ..., 0.95.
pub const INNER_FRAMES: usize = 19;

/// What the checks of a set of morphs found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Validity {
    /// Morphs checked.
    pub morphs: usize,
    /// Morphs that could not be built.
    pub failed: usize,
    /// Morphs with a contour that crosses itself at an end (not counted in `simple`).
    pub ends_not_simple: usize,
    /// Inner frames checked.
    pub frames: usize,
    /// Frames in which every contour simple at both ends is simple.
    pub simple: usize,
    /// (frame, pair) checks of pairs nested at both ends, and those still nested.
    pub nested: usize,
    /// Nested pairs still nested.
    pub nested_kept: usize,
    /// (frame, pair) checks of pairs apart at both ends.
    pub apart: usize,
    /// Apart pairs still apart.
    pub apart_kept: usize,
    /// Frames in which everything above holds.
    pub valid: usize,
    /// Sum over morphs of the largest step between consecutive frames (t by 0.05) as a
    /// fraction of the larger end's box diagonal, and the largest such step.
    pub step_sum: f64,
    /// The largest step of any morph.
    pub step_max: f64,
}

impl Validity {
    /// Adds the checks of one morph.
    pub fn add(&mut self, m: &ShapeMorph) {
        self.morphs += 1;
        let closed: Vec<bool> = (0..m.contour_count()).map(|k| m.is_closed(k)).collect();
        let (f0, f1) = (m.frame(0.0), m.frame(1.0));
        let (r0, s0) = relations(&f0, &closed);
        let (r1, s1) = relations(&f1, &closed);
        if !(s0.iter().all(|s| *s) && s1.iter().all(|s| *s)) {
            self.ends_not_simple += 1;
        }
        let diag = diagonal(&f0).max(diagonal(&f1)).max(f64::MIN_POSITIVE);
        let mut prev = f0.clone();
        let mut largest = 0.0f64;
        for k in 1..=INNER_FRAMES + 1 {
            let t = k as f64 / (INNER_FRAMES + 1) as f64;
            let f = m.frame(t);
            for (a, b) in prev.iter().zip(&f) {
                for (p, q) in a.iter().zip(b) {
                    largest = largest.max(p.distance(*q) / diag);
                }
            }
            if k <= INNER_FRAMES {
                self.frame(&f, &closed, (&r0, &s0), (&r1, &s1));
            }
            prev = f;
        }
        self.step_sum += largest;
        self.step_max = self.step_max.max(largest);
    }

    fn frame(
        &mut self,
        f: &[Vec<Point>],
        closed: &[bool],
        (r0, s0): (&[Relation], &[bool]),
        (r1, s1): (&[Relation], &[bool]),
    ) {
        let (r, s) = relations(f, closed);
        self.frames += 1;
        let simple = (0..s.len()).all(|k| !(s0[k] && s1[k]) || s[k]);
        self.simple += usize::from(simple);
        let mut ok = simple;
        for k in 0..r.len() {
            if r0[k] != r1[k] {
                continue;
            }
            match r0[k] {
                Relation::Inside | Relation::Contains => {
                    self.nested += 1;
                    let kept = r[k] == r0[k];
                    self.nested_kept += usize::from(kept);
                    ok &= kept;
                }
                Relation::Apart => {
                    self.apart += 1;
                    let kept = r[k] == Relation::Apart;
                    self.apart_kept += usize::from(kept);
                    ok &= kept;
                }
                Relation::Crossing => {}
            }
        }
        self.valid += usize::from(ok);
    }

    /// The table row's cells after the label: morphs, simple %, nested kept %, apart kept
    /// %, valid %, mean and worst largest step (% of the diagonal), ends not simple, failed.
    #[must_use]
    pub fn cells(&self) -> String {
        let pct = |a: usize, b: usize| {
            if b == 0 {
                "-".to_owned()
            } else {
                format!("{:.1}", 100.0 * a as f64 / b as f64)
            }
        };
        format!(
            "{} | {} | {} | {} | {} | {:.1} | {:.1} | {} | {}",
            self.morphs,
            pct(self.simple, self.frames),
            pct(self.nested_kept, self.nested),
            pct(self.apart_kept, self.apart),
            pct(self.valid, self.frames),
            100.0 * self.step_sum / self.morphs.max(1) as f64,
            100.0 * self.step_max,
            self.ends_not_simple,
            self.failed
        )
    }
}

fn diagonal(f: &[Vec<Point>]) -> f64 {
    let mut it = f.iter().flatten();
    let Some(first) = it.next() else { return 0.0 };
    let r = it.fold(kurbo::Rect::from_points(*first, *first), |r, p| {
        r.union_pt(*p)
    });
    r.width().hypot(r.height())
}

/// The SVG files of `dir`, sorted, read as shapes (every subpath, the file's fill rule);
/// files that do not read are skipped.
#[must_use]
pub fn load_shapes(dir: &Path) -> Vec<(String, Shape)> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "svg"))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
        .into_iter()
        .filter_map(|f| {
            let data = std::fs::read(&f).ok()?;
            let shape = shapemorph_svg::read_svg(&data)
                .and_then(|i| i.shape())
                .ok()?;
            let name = f.file_stem()?.to_string_lossy().into_owned();
            Some((name, shape))
        })
        .collect()
}

/// The checks of every pair `(i, j)`, `i < j`, of `shapes` morphed by `pipeline`.
#[must_use]
pub fn check_pairs(pipeline: &Pipeline, shapes: &[(String, Shape)]) -> Validity {
    let mut v = Validity::default();
    for i in 0..shapes.len() {
        for j in i + 1..shapes.len() {
            match pipeline.morph_shapes(&shapes[i].1, &shapes[j].1) {
                Ok(m) => v.add(&m),
                Err(_) => v.failed += 1,
            }
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use shapemorph::{Contour, Placement};

    fn square(r: f64, x: f64) -> Vec<Point> {
        vec![
            Point::new(x - r, -r),
            Point::new(x + r, -r),
            Point::new(x + r, r),
            Point::new(x - r, r),
        ]
    }

    #[test]
    fn counts_a_hole_leaving_its_outline() {
        // Morph a square with a hole on its left into one with the hole on its right, each
        // contour on its own straight line: a hole of half the width that travels across
        // stays inside.
        let shape = |x: f64| {
            Shape::from_contours(vec![
                Contour::polygon(&square(4.0, 0.0)).unwrap(),
                Contour::polygon(&square(1.0, x).into_iter().rev().collect::<Vec<_>>()).unwrap(),
            ])
            .unwrap()
        };
        let mut p = shapemorph::default_pipeline();
        p.contours.placement = Placement::Independent;
        let v = check_pairs(&p, &[("a".into(), shape(-2.0)), ("b".into(), shape(2.0))]);
        assert_eq!((v.morphs, v.frames, v.failed), (1, INNER_FRAMES, 0));
        assert_eq!(v.nested, INNER_FRAMES);
        assert_eq!(v.nested_kept, INNER_FRAMES);
        assert_eq!(v.simple, INNER_FRAMES);
    }
}

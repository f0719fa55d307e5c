//! Traced bitmaps for the evaluation: a polygon rendered to a binary image (pixel centres
//! inside it, even-odd), and the image's outline traced back by marching squares.

use std::collections::BTreeMap;

use kurbo::Point;

/// A point in doubled pixel coordinates (edge midpoints are integers there).
type Mid = (i64, i64);

/// A binary image, row by row: `inside[y * width + x]` for the pixel centred at `(x, y)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Bitmap {
    /// Pixels in a row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Whether each pixel's centre lies inside the polygon.
    pub inside: Vec<bool>,
}

impl Bitmap {
    /// Renders the closed polygon `p` (in pixel coordinates: pixel `(x, y)` is centred at
    /// `(x, y)`) into a `width` by `height` image: a pixel is set where its centre is inside
    /// by the even-odd rule (one scanline a row).
    #[must_use]
    pub fn render(p: &[Point], width: usize, height: usize) -> Bitmap {
        let n = p.len();
        let mut inside = vec![false; width * height];
        let mut xs: Vec<f64> = Vec::new();
        for y in 0..height {
            let yc = y as f64;
            xs.clear();
            for i in 0..n {
                let (a, b) = (p[i], p[(i + 1) % n]);
                // Half-open in y so a vertex on the scanline counts once.
                if (a.y <= yc) != (b.y <= yc) {
                    xs.push(a.x + (yc - a.y) / (b.y - a.y) * (b.x - a.x));
                }
            }
            xs.sort_by(f64::total_cmp);
            for span in xs.chunks_exact(2) {
                let from = span[0].ceil().max(0.0);
                let to = span[1].floor().min(width as f64 - 1.0);
                if from > to {
                    continue;
                }
                for x in from as usize..=to as usize {
                    inside[y * width + x] = true;
                }
            }
        }
        Bitmap {
            width,
            height,
            inside,
        }
    }

    fn at(&self, x: isize, y: isize) -> bool {
        x >= 0
            && y >= 0
            && (x as usize) < self.width
            && (y as usize) < self.height
            && self.inside[y as usize * self.width + x as usize]
    }

    /// The outlines of the set pixels by marching squares, each a closed polygon through the
    /// midpoints between a set pixel's centre and an unset neighbour's, longest first (ties
    /// by their first point). Saddle cells keep their two set pixels apart. Points on a
    /// straight run are kept (every cell gives one).
    #[must_use]
    pub fn outlines(&self) -> Vec<Vec<Point>> {
        // Segments between edge midpoints, in doubled coordinates (integers), each from one
        // midpoint to the next with the set pixels on the left.
        let mut next: BTreeMap<Mid, Mid> = BTreeMap::new();
        for y in -1..self.height as isize {
            for x in -1..self.width as isize {
                // Corners of the cell: a (x, y), b (x + 1, y), c (x + 1, y + 1), d (x, y + 1).
                let (a, b, c, d) = (
                    self.at(x, y),
                    self.at(x + 1, y),
                    self.at(x + 1, y + 1),
                    self.at(x, y + 1),
                );
                let (x2, y2) = (2 * x as i64, 2 * y as i64);
                // Edge midpoints: top (between a and b), right, bottom, left.
                let top = (x2 + 1, y2);
                let right = (x2 + 2, y2 + 1);
                let bottom = (x2 + 1, y2 + 2);
                let left = (x2, y2 + 1);
                let code = usize::from(a)
                    | usize::from(b) << 1
                    | usize::from(c) << 2
                    | usize::from(d) << 3;
                let segs: &[(Mid, Mid)] = match code {
                    0 | 15 => &[],
                    1 => &[(top, left)],
                    2 => &[(right, top)],
                    3 => &[(right, left)],
                    4 => &[(bottom, right)],
                    5 => &[(top, left), (bottom, right)],
                    6 => &[(bottom, top)],
                    7 => &[(bottom, left)],
                    8 => &[(left, bottom)],
                    9 => &[(top, bottom)],
                    10 => &[(right, top), (left, bottom)],
                    11 => &[(right, bottom)],
                    12 => &[(left, right)],
                    13 => &[(top, right)],
                    14 => &[(left, top)],
                    _ => &[],
                };
                for &(from, to) in segs {
                    next.insert(from, to);
                }
            }
        }
        let mut loops: Vec<Vec<Point>> = Vec::new();
        while let Some((&start, _)) = next.iter().next() {
            let mut ring = Vec::new();
            let mut at = start;
            while let Some(to) = next.remove(&at) {
                ring.push(Point::new(at.0 as f64 * 0.5, at.1 as f64 * 0.5));
                at = to;
            }
            if ring.len() >= 3 {
                loops.push(ring);
            }
        }
        // Stable: equally long loops stay in the order of their first points.
        loops.sort_by_key(|p| std::cmp::Reverse(p.len()));
        loops
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square of side 10 whose corners fall between pixel centres renders as 10 x 10
    /// pixels, whose outline is the square through the midpoints: 40 points, a 10-unit side
    /// with the corners cut by half a pixel.
    #[test]
    fn square_renders_and_traces() {
        let sq =
            [(2.5, 2.5), (12.5, 2.5), (12.5, 12.5), (2.5, 12.5)].map(|(x, y)| Point::new(x, y));
        let b = Bitmap::render(&sq, 16, 16);
        assert_eq!(b.inside.iter().filter(|&&v| v).count(), 100);
        let o = b.outlines();
        assert_eq!(o.len(), 1);
        assert_eq!(o[0].len(), 40);
        let area = crate::geometry::signed_area(&o[0]).abs();
        // 100 pixels less the four half-pixel corner triangles.
        assert!((area - (100.0 - 4.0 * 0.125)).abs() < 1e-12, "{area}");
        for q in &o[0] {
            assert!(q.x >= 2.5 && q.x <= 12.5 && q.y >= 2.5 && q.y <= 12.5);
        }
    }

    /// Two blobs apart trace as two outlines, the longer first; a saddle keeps diagonal
    /// pixels apart.
    #[test]
    fn apart_blobs_and_saddles() {
        let mut b = Bitmap {
            width: 6,
            height: 4,
            inside: vec![false; 24],
        };
        for (x, y) in [(0, 0), (1, 1), (3, 1), (4, 1), (3, 2), (4, 2)] {
            b.inside[y * 6 + x] = true;
        }
        let o = b.outlines();
        assert_eq!(o.len(), 3);
        assert_eq!(o[0].len(), 8);
        assert_eq!((o[1].len(), o[2].len()), (4, 4));
    }
}

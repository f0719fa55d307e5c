//! The skip dynamic program on one grid (paper §3.4, §3.5), with buffers reused across runs.

use shapemorph_core::CostTables;

/// Largest DP grid (nodes) a run may allocate: about 600 MB of node costs and steps.
pub(crate) const MAX_NODES: usize = 1 << 26;

/// The cost tables of one orientation, prepared for the inner loop.
#[derive(Clone, Debug)]
pub(crate) struct Prepared {
    /// Source features.
    pub m: usize,
    /// Target features.
    pub n: usize,
    /// `λ · SimCost(S_i, T_j)`, row-major `m x n` (0 when `λ = 0`, also for an infinite cost).
    weighted: Vec<f64>,
    /// `between_s[x * (K + 1) + k]`: discard cost of the `k - 1` source features just before
    /// `S_x` (cyclically), the features a step of length `k` into `S_x` skips.
    between_s: Vec<f64>,
    /// The same for the target.
    between_t: Vec<f64>,
    /// The largest finite cost (weighted similarity or discard), 0 if there is none: the
    /// scale of the rounding errors in the tables.
    pub scale: f64,
}

impl Prepared {
    /// `k_max` is `C + 1`, the longest step. Costs must already be checked (no NaN, none
    /// negative). Discard sums are added term by term (no prefix differences), so infinite
    /// discard costs stay infinite and never turn into NaN.
    pub(crate) fn new(tables: &CostTables, lambda: f64, k_max: usize) -> Prepared {
        let m = tables.discard_source.len();
        let n = tables.discard_target.len();
        let weighted: Vec<f64> = tables
            .similarity
            .data
            .iter()
            .map(|&c| if lambda == 0.0 { 0.0 } else { lambda * c })
            .collect();
        let scale = weighted
            .iter()
            .chain(&tables.discard_source)
            .chain(&tables.discard_target)
            .filter(|c| c.is_finite())
            .fold(0.0, |a: f64, &c| a.max(c));
        Prepared {
            scale,
            m,
            n,
            weighted,
            between_s: between(&tables.discard_source, k_max),
            between_t: between(&tables.discard_target, k_max),
        }
    }

    /// `λ · SimCost(S_i, T_j)`.
    pub(crate) fn weighted_at(&self, i: usize, j: usize) -> f64 {
        self.weighted[i * self.n + j]
    }
}

/// `out[x * (k_max + 1) + k] = Σ_{t = 1}^{k - 1} dis[(x - t) mod len]`.
fn between(dis: &[f64], k_max: usize) -> Vec<f64> {
    let len = dis.len();
    let w = k_max + 1;
    let mut out = vec![0.0; len * w];
    for x in 0..len {
        for k in 2..=k_max {
            let skipped = (x + len * k_max - (k - 1)) % len;
            out[x * w + k] = out[x * w + k - 1] + dis[skipped];
        }
    }
    out
}

/// The steps `(k, l)`, `0 <= k, l <= C + 1`, `(k, l) != (0, 0)`, in the fixed order ties are
/// broken by: fewest discarded features first, then one-to-one before one-to-many, then
/// ascending `k`, then ascending `l`. So `(1, 1)` comes first.
pub(crate) fn step_order(k_max: usize) -> Vec<(usize, usize)> {
    let mut steps: Vec<(usize, usize)> = (0..=k_max)
        .flat_map(|k| (0..=k_max).map(move |l| (k, l)))
        .filter(|&s| s != (0, 0))
        .collect();
    steps.sort_by_key(|&(k, l)| {
        let discards = k.saturating_sub(1) + l.saturating_sub(1);
        (discards, k == 0 || l == 0, k, l)
    });
    steps
}

/// Node costs and the step that reached each node, for one grid at a time.
#[derive(Clone, Debug)]
pub(crate) struct Grid {
    k_max: usize,
    steps: Vec<(usize, usize)>,
    cost: Vec<f64>,
    /// Index into `steps` of the step into each node (`u8::MAX` for the start node).
    from: Vec<u8>,
    rows: usize,
    cols: usize,
}

impl Grid {
    pub(crate) fn new(k_max: usize) -> Grid {
        Grid {
            k_max,
            steps: step_order(k_max),
            cost: Vec::new(),
            from: Vec::new(),
            rows: 0,
            cols: 0,
        }
    }

    /// Runs the DP over nodes `(i, j)`, `i < rows.len()`, `j < cols.len()`, where node row `i`
    /// stands for source feature `rows[i]` and column `j` for target feature `cols[j]`
    /// (closed contours: rotated indices, the last row and column repeating the first).
    ///
    /// `node(0, 0) = start`; `node(i, j) = min over steps of node(i - k, j - l) + δ` with
    /// `δ = Σ DisCost(skipped S) + Σ DisCost(skipped T) + λ SimCost(S_i, T_j)` (paper §3.5,
    /// Equation 2). Ties keep the earliest step of [`step_order`]; a later step must be
    /// cheaper by more than `step_tolerance`, so that rounding noise in equal costs (a
    /// symmetric shape against itself) cannot pick one-to-many detours over the diagonal. Each
    /// node is then within `step_tolerance` of its exact minimum, the end within
    /// `(m + n) · step_tolerance`.
    ///
    /// With `bound = Some(b)` the run only matters if it ends strictly below `b`. Node values
    /// only grow along a path (costs are not negative), and every path visits one of any
    /// `C + 1` consecutive rows, so once `C + 1` consecutive rows hold no node below `b` the run
    /// stops. Returns the end node's cost, or `None` when it is not below `bound`; the bound
    /// never changes a run that ends below it.
    pub(crate) fn run(
        &mut self,
        prep: &Prepared,
        rows: &[usize],
        cols: &[usize],
        start: f64,
        bound: Option<f64>,
        step_tolerance: f64,
    ) -> Option<f64> {
        let (r, c) = (rows.len(), cols.len());
        self.rows = r;
        self.cols = c;
        self.cost.clear();
        self.cost.resize(r * c, f64::INFINITY);
        self.from.clear();
        self.from.resize(r * c, u8::MAX);
        let w = self.k_max + 1;
        let limit = bound.unwrap_or(f64::INFINITY);
        let dead = |v: f64| bound.is_some() && v >= limit;
        let eps = step_tolerance;
        let mut dead_rows = 0;
        let offsets: Vec<usize> = self.steps.iter().map(|&(k, l)| k * c + l).collect();
        for (i, &row) in rows.iter().enumerate() {
            let sb = &prep.between_s[row * w..(row + 1) * w];
            let wrow = &prep.weighted[row * prep.n..(row + 1) * prep.n];
            let mut alive = false;
            for (j, &col) in cols.iter().enumerate() {
                if i == 0 && j == 0 {
                    self.cost[0] = start;
                    alive |= !dead(start);
                    continue;
                }
                let tb = &prep.between_t[col * w..(col + 1) * w];
                let sim = wrow[col];
                let node = i * c + j;
                let mut best = f64::INFINITY;
                let mut best_step = u8::MAX;
                if self.k_max == 3 && i >= 3 && j >= 3 {
                    // The default `max_skip = 2`: the same as the loop below with the steps
                    // of `step_order(3)` written out in its order, so that the candidates need
                    // no step table (the tests compare the two).
                    let sb: &[f64; 4] = sb.try_into().unwrap_or(&[f64::INFINITY; 4]);
                    let tb: &[f64; 4] = tb.try_into().unwrap_or(&[f64::INFINITY; 4]);
                    let back = &self.cost[node - (3 * c + 3)..node];
                    let cand = |k: usize, l: usize| {
                        back[3 * c + 3 - (k * c + l)] + ((sb[k] + tb[l]) + sim)
                    };
                    // Written out step by step (the loop over `STEPS_3`, unrolled).
                    let (mut b, mut at) = (cand(1, 1), 0u8);
                    macro_rules! try_steps {
                        ($($s:literal: ($k:literal, $l:literal)),*) => {$(
                            let x = cand($k, $l);
                            if x < b - eps {
                                b = x;
                                at = $s;
                            }
                        )*};
                    }
                    try_steps!(
                        1: (0, 1), 2: (1, 0), 3: (1, 2), 4: (2, 1), 5: (0, 2), 6: (2, 0),
                        7: (1, 3), 8: (2, 2), 9: (3, 1), 10: (0, 3), 11: (3, 0), 12: (2, 3),
                        13: (3, 2), 14: (3, 3)
                    );
                    best = b;
                    best_step = at;
                } else if i >= self.k_max && j >= self.k_max {
                    // Away from the first rows and columns every step is inside the grid:
                    // the same minimum without the test, the node a step back at a fixed
                    // offset (`offsets`, this grid's width).
                    for (s, (&(k, l), &off)) in self.steps.iter().zip(&offsets).enumerate() {
                        let cand = self.cost[node - off] + ((sb[k] + tb[l]) + sim);
                        if best_step == u8::MAX || cand < best - eps {
                            best = cand;
                            best_step = s as u8;
                        }
                    }
                } else {
                    for (s, &(k, l)) in self.steps.iter().enumerate() {
                        if k > i || l > j {
                            continue;
                        }
                        let cand = self.cost[(i - k) * c + (j - l)] + ((sb[k] + tb[l]) + sim);
                        if best_step == u8::MAX || cand < best - eps {
                            best = cand;
                            best_step = s as u8;
                        }
                    }
                }
                self.from[node] = best_step;
                self.cost[node] = best;
                alive |= !dead(best);
            }
            dead_rows = if alive { 0 } else { dead_rows + 1 };
            if dead_rows >= self.k_max {
                return None;
            }
        }
        let end = self.cost[r * c - 1];
        if dead(end) {
            None
        } else {
            Some(end)
        }
    }

    /// The nodes of the last run's optimal path, `(0, 0)` first, into `out`.
    pub(crate) fn trace(&self, out: &mut Vec<(usize, usize)>) {
        out.clear();
        let (mut i, mut j) = (self.rows - 1, self.cols - 1);
        out.push((i, j));
        while (i, j) != (0, 0) {
            let (k, l) = self.steps[self.from[i * self.cols + j] as usize];
            i -= k;
            j -= l;
            out.push((i, j));
        }
        out.reverse();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The DP of [`Grid::run`] as its docs state it, over `step_order(k_max)` with every
    /// step tested against the grid's edges: the end cost and the step into every node.
    fn reference(prep: &Prepared, k_max: usize, eps: f64) -> (f64, Vec<u8>) {
        let (r, c) = (prep.m + 1, prep.n + 1);
        let w = k_max + 1;
        let steps = step_order(k_max);
        let mut cost = vec![f64::INFINITY; r * c];
        let mut from = vec![u8::MAX; r * c];
        cost[0] = 0.0;
        for i in 0..r {
            for j in 0..c {
                if (i, j) == (0, 0) {
                    continue;
                }
                let (row, col) = (i % prep.m, j % prep.n);
                let (mut best, mut at) = (f64::INFINITY, u8::MAX);
                for (s, &(k, l)) in steps.iter().enumerate() {
                    if k > i || l > j {
                        continue;
                    }
                    let cand = cost[(i - k) * c + (j - l)]
                        + ((prep.between_s[row * w + k] + prep.between_t[col * w + l])
                            + prep.weighted_at(row, col));
                    if at == u8::MAX || cand < best - eps {
                        best = cand;
                        at = s as u8;
                    }
                }
                cost[i * c + j] = best;
                from[i * c + j] = at;
            }
        }
        (cost[r * c - 1], from)
    }

    #[test]
    fn the_written_out_steps_agree_with_the_step_order() {
        // Costs on a coarse lattice, so that many candidates tie and the tie rule decides.
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % 5) as f64 * 0.25
        };
        for (m, n) in [(4, 4), (7, 5), (9, 12), (13, 8)] {
            let t = CostTables {
                similarity: shapemorph_core::CostMatrix::from_fn(m, n, |_, _| next()),
                discard_source: (0..m).map(|_| next()).collect(),
                discard_target: (0..n).map(|_| next()).collect(),
            };
            for k_max in [2, 3, 4] {
                let prep = Prepared::new(&t, 1.5, k_max);
                let rows: Vec<usize> = (0..=m).map(|i| i % m).collect();
                let cols: Vec<usize> = (0..=n).map(|j| j % n).collect();
                for eps in [0.0, 1e-9] {
                    let mut g = Grid::new(k_max);
                    let end = g.run(&prep, &rows, &cols, 0.0, None, eps);
                    let (want, from) = reference(&prep, k_max, eps);
                    assert_eq!(end, Some(want), "{m} x {n}, k_max {k_max}");
                    assert_eq!(g.from, from, "{m} x {n}, k_max {k_max}");
                }
            }
        }
    }

    #[test]
    fn steps_cover_the_square_once_diagonal_first() {
        for k_max in 1..=9 {
            let s = step_order(k_max);
            assert_eq!(s.len(), (k_max + 1) * (k_max + 1) - 1);
            assert_eq!(s[0], (1, 1));
            let mut sorted = s.clone();
            sorted.sort_unstable();
            sorted.dedup();
            assert_eq!(sorted.len(), s.len());
            assert!(s.len() <= u8::MAX as usize);
        }
        assert_eq!(step_order(1), vec![(1, 1), (0, 1), (1, 0)]);
    }

    #[test]
    fn between_sums_the_skipped_features() {
        let b = between(&[1.0, 2.0, 4.0, 8.0], 3);
        // Into S_1 with k = 3 skips S_0 and S_3 (cyclically).
        assert_eq!(b[4 + 3], 1.0 + 8.0);
        assert_eq!(b[4 + 2], 1.0);
        assert_eq!(b[4 + 1], 0.0);
        assert_eq!(b[4], 0.0);
        let inf = between(&[f64::INFINITY, 1.0], 2);
        assert_eq!(inf[3 + 2], f64::INFINITY);
        assert!(inf.iter().all(|v| !v.is_nan()));
    }
}

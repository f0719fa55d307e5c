//! `"sample-dp"`: the sample-level dynamic program of the methods the paper compares with
//! (paper §1.1 and Figure 8: a DP over all samples of both curves with a local cost and unit
//! steps, e.g. Cohen, Elber & Barequet 1997), with every cyclic shift solved by Maes's divide
//! and conquer (M. Maes, "On a cyclic string-to-string correction problem", IPL 35, 1990).
//!
//! # Selecting it
//! ```toml
//! [detector]
//! type = "every-sample"
//! [descriptor]
//! type = "turning-angle"   # window = 0.01, gap = 0.5
//! [matcher]
//! type = "sample-dp"       # steps = "dtw" | "edit" | "mixed"
//! ```
//!
//! # The program
//! Features `S_0 .. S_{m-1}`, `T_0 .. T_{n-1}`. A path runs over grid nodes `(i, j)`, "`i`
//! source and `j` target features consumed", with unit steps `(1, 1)`, `(1, 0)` and `(0, 1)`.
//! Every step into node `(i, j)` concerns the pair `(S_{i-1}, T_{j-1})`:
//! - `(1, 1)` pairs them and costs `SimCost(S_{i-1}, T_{j-1})`;
//! - `(1, 0)` and `(0, 1)` depend on [`Steps`]: with `dtw` (the default, dynamic time warping)
//!   they pair the new feature with the other side's last one again (one-to-many) and cost the
//!   similarity of that new pair, so every feature is paired; with `edit` (edit distance)
//!   they discard `S_{i-1}` (resp. `T_{j-1}`) at its `DisCost`; with `mixed` each such step
//!   takes the cheaper of the two (ties: the pair).
//!
//! **Closed contours.** Indices are cyclic (`S_{-1} = S_{m-1}`, `T_{j-1}` is
//! `T_{(j - 1) mod n}`) and, for the target rotation starting at `T_b`, a path runs from
//! `(0, b)` to `(m, b + n)` in the grid over the doubled target. The least such path over all
//! `b` is the least closed path on the torus (every closed path passes a node with `i = 0`).
//! Maes: optimal paths of two shifts can be taken not to cross (swap the parts between two
//! crossings), so after the paths of shifts 0 and `n` (the same path moved by `n`), the path of
//! the middle shift is searched only between its neighbours' paths, recursively: each level
//! of the recursion covers the grid about once, `O(m n log n)` in all, `O(m n)` bytes of
//! traceback and `O(m log n)` of path bounds. The answer is the least cost, ties to the
//! lowest `b`; within one shift ties prefer `(1, 1)`, then `(1, 0)`, then `(0, 1)`. It is
//! reported as [`Alignment::Cyclic`] `{ source_start: 0, target_start: b }`, pairs in path
//! order (the first may pair `S_{m-1}` when the path starts along `i = 0`).
//!
//! **Open contours.** Ends correspond: the first step is `(0, 0) → (1, 1)` (pair `S_0, T_0`)
//! and the last step into `(m, n)` always pairs `S_{m-1}, T_{n-1}`, in any direction and
//! at their similarity (with `edit` too: a one-to-many end pair, so that a single feature on
//! one side still pairs with both ends of the other). It runs on the forward and on the reversed-target tables; the cheaper wins
//! (ties: forward). Target indices are reported in the target's own order.
//!
//! The total cost is the sum of the step costs. Similarity costs must be finite, and so must
//! the discard costs with `edit`.

use serde::{Deserialize, Serialize};
use shapemorph_core::{Alignment, CostTables, Error, FeaturePair, MatchProblem, Matcher, Matching};

/// How the `(1, 0)` and `(0, 1)` steps are priced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Steps {
    /// Dynamic time warping: a one-to-many pair at the similarity of the new pair.
    #[default]
    Dtw,
    /// Edit distance: a discard at the feature's discard cost.
    Edit,
    /// The cheaper of the two, step by step.
    Mixed,
}

/// A DP over all features with unit steps and every cyclic shift (Maes 1990).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SampleDp {
    /// Pricing of the off-diagonal steps (default `"dtw"`).
    pub steps: Steps,
}

shapemorph_core::register_stage!(
    Matcher,
    "sample-dp",
    "unit-step DP over all samples, every cyclic shift by Maes's divide and conquer (baseline)"
);

const INF: f64 = f64::INFINITY;
const DTW: u8 = 0;
const EDIT: u8 = 1;
const MIXED: u8 = 2;

/// Step codes in the traceback, in tie order.
const DIAG: u8 = 0;
const DOWN: u8 = 1;
const RIGHT: u8 = 2;

fn stage_error(message: String) -> Error {
    Error::Stage {
        stage: "sample-dp".into(),
        message,
    }
}

/// The cost tables as the kernel reads them.
struct Grid<'a> {
    sim: &'a [f64],
    gs: &'a [f64],
    gt: &'a [f64],
    m: usize,
    n: usize,
    open: bool,
}

impl<'a> Grid<'a> {
    fn new(t: &'a CostTables, open: bool) -> Grid<'a> {
        Grid {
            sim: &t.similarity.data,
            gs: &t.discard_source,
            gt: &t.discard_target,
            m: t.similarity.rows,
            n: t.similarity.cols,
            open,
        }
    }
}

/// Reused buffers: two DP rows (index `c + 1` holds relative column `c`, index 0 is column
/// -1), the traceback of the band, row offsets into it, and the band itself.
#[derive(Debug, Default)]
struct Workspace {
    prev: Vec<f64>,
    cur: Vec<f64>,
    tb: Vec<u8>,
    off: Vec<usize>,
    /// Band: relative columns `lo[i] ..= hi[i]` of row `i` (non-decreasing in `i`).
    lo: Vec<usize>,
    hi: Vec<usize>,
    /// Cells computed so far (all runs).
    cells: usize,
}

/// A path's first and last absolute column in every row.
#[derive(Clone, Debug)]
struct Bounds {
    first: Vec<usize>,
    last: Vec<usize>,
}

/// A step into node `(i, c)` (relative column), with its code.
type Step = (usize, usize, u8);

/// The least of the three candidates, ties in the order `a` (diagonal), `b`, `c`; written
/// without branches (the step codes are unpredictable).
#[inline(always)]
fn min3(a: f64, b: f64, c: f64) -> (f64, u8) {
    let b_wins = b < a;
    let ab = if b_wins { b } else { a };
    let c_wins = c < ab;
    let v = if c_wins { c } else { ab };
    let code = if c_wins { RIGHT } else { u8::from(b_wins) };
    (v, code)
}

/// One run of a row where the target index does not wrap: `up[k]`, `out[k]`, `tb[k]`,
/// `sim[k]` and `gap_t[k]` belong to the same column. `dg` and `left` carry the diagonal and
/// left neighbours of the first column and are updated for the next run.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn row_run<const MODE: u8>(
    up: &[f64],
    out: &mut [f64],
    tb: &mut [u8],
    sim: &[f64],
    gap_t: &[f64],
    gap_s: f64,
    dg: &mut f64,
    left: &mut f64,
) {
    let (mut d, mut l) = (*dg, *left);
    for ((((&u, o), t), &e), &gt) in up.iter().zip(out).zip(tb).zip(sim).zip(gap_t) {
        let (v, code) = match MODE {
            DTW => {
                let (b, k) = min3(d, u, l);
                (b + e, k)
            }
            EDIT => min3(d + e, u + gap_s, l + gt),
            _ => min3(d + e, u + e.min(gap_s), l + e.min(gt)),
        };
        *o = v;
        *t = code;
        l = v;
        d = u;
    }
    (*dg, *left) = (d, l);
}

/// The least cost from `(0, x)` to `(m, x + n)` within the band `ws.lo/ws.hi` (relative
/// columns; `lo[0] = 0`, `hi[m] = n`), filling the traceback.
fn band_dp<const MODE: u8>(g: &Grid<'_>, x: usize, ws: &mut Workspace) -> f64 {
    let (m, n) = (g.m, g.n);
    let Workspace {
        prev,
        cur,
        tb,
        off,
        lo,
        hi,
        cells,
    } = ws;
    prev.clear();
    prev.resize(n + 2, INF);
    cur.clear();
    cur.resize(n + 2, INF);
    off.clear();
    let mut total = 0;
    for i in 0..=m {
        off.push(total);
        total += hi[i] + 1 - lo[i];
    }
    if tb.len() < total {
        tb.resize(total, 0);
    }
    *cells += total;

    // Row 0: start node, then steps along i = 0 (pairs with S_{m-1}, cyclic only).
    let last_row = &g.sim[(m - 1) * n..m * n];
    cur[1] = 0.0;
    tb[0] = DIAG;
    for c in 1..=hi[0] {
        let tj = (x + c - 1) % n;
        let e = last_row[tj];
        let h = match MODE {
            DTW => e,
            EDIT => g.gt[tj],
            _ => e.min(g.gt[tj]),
        };
        cur[c + 1] = cur[c] + h;
        tb[off[0] + c] = RIGHT;
    }
    std::mem::swap(prev, cur);

    for i in 1..=m {
        let srow = &g.sim[(i - 1) * n..i * n];
        let gsi = g.gs[i - 1];
        let (l, h) = (lo[i], hi[i]);
        // Column l - 1 of this row (stale from two rows back) must read as unreachable.
        cur[l] = INF;
        let row_tb = &mut tb[off[i]..off[i] + h + 1 - l];
        let (p, q) = (&prev[l..h + 2], &mut cur[l + 1..h + 2]);
        let mut left = INF;
        let mut dg = p[0];
        // Target index of column l, then split where it wraps from n - 1 to 0.
        let tj = (x + l + n - 1) % n;
        let width = h + 1 - l;
        let first = width.min(n - tj);
        let (up1, up2) = p[1..].split_at(first);
        let (q1, q2) = q.split_at_mut(first);
        let (tb1, tb2) = row_tb.split_at_mut(first);
        let second = width - first;
        row_run::<MODE>(
            up1,
            q1,
            tb1,
            &srow[tj..tj + first],
            &g.gt[tj..tj + first],
            gsi,
            &mut dg,
            &mut left,
        );
        row_run::<MODE>(
            up2,
            q2,
            tb2,
            &srow[..second],
            &g.gt[..second],
            gsi,
            &mut dg,
            &mut left,
        );
        if g.open && i == m && MODE != DTW {
            // Open end: the last step pairs S_{m-1} with T_{n-1} whatever its direction.
            let e = srow[n - 1];
            let (b, code) = min3(prev[n], prev[n + 1], cur[n]);
            cur[n + 1] = b + e;
            tb[off[m] + n - l] = code;
        }
        std::mem::swap(prev, cur);
    }
    prev[n + 1]
}

/// The steps of the path to `(m, n)` (relative), in path order.
fn trace(ws: &Workspace, m: usize, n: usize) -> Result<Vec<Step>, Error> {
    let broken = || Error::Internal("sample-dp traceback left its band".into());
    let mut steps = Vec::with_capacity(m + n);
    let (mut i, mut c) = (m, n);
    while i > 0 || c > 0 {
        if c < ws.lo[i] || c > ws.hi[i] {
            return Err(broken());
        }
        let code = ws.tb[ws.off[i] + c - ws.lo[i]];
        steps.push((i, c, code));
        match code {
            DIAG => {
                i = i.checked_sub(1).ok_or_else(broken)?;
                c = c.checked_sub(1).ok_or_else(broken)?;
            }
            DOWN => i = i.checked_sub(1).ok_or_else(broken)?,
            _ => c = c.checked_sub(1).ok_or_else(broken)?,
        }
    }
    steps.reverse();
    Ok(steps)
}

/// First and last absolute column per row of the path from `(0, x)` along `steps`.
fn bounds(steps: &[Step], x: usize, m: usize) -> Bounds {
    let mut b = Bounds {
        first: vec![x; m + 1],
        last: vec![x; m + 1],
    };
    let mut row = 0;
    for &(i, c, _) in steps {
        if i != row {
            b.first[i] = x + c;
            row = i;
        }
        b.last[i] = x + c;
    }
    b
}

/// The best path of a closed problem.
#[derive(Debug)]
struct Best {
    cost: f64,
    shift: usize,
    steps: Vec<Step>,
}

struct Closed<'g, 'a, const MODE: u8> {
    /// The problem.
    g: &'g Grid<'a>,
    ws: Workspace,
    best: Best,
    /// Optimal cost of every shift (for the tests and for inspection).
    per_shift: Vec<f64>,
}

impl<const MODE: u8> Closed<'_, '_, MODE> {
    /// Solves shift `x` between the paths `left` and `right`; returns its path bounds.
    fn shift(&mut self, x: usize, left: &Bounds, right: &Bounds) -> Result<Bounds, Error> {
        let (m, n) = (self.g.m, self.g.n);
        self.ws.lo.clear();
        self.ws.hi.clear();
        for i in 0..=m {
            let lo = left.first[i].max(x) - x;
            let hi = right.last[i].min(x + n) - x;
            if hi < lo {
                return Err(Error::Internal(format!(
                    "sample-dp: empty band at row {i} of shift {x}"
                )));
            }
            self.ws.lo.push(lo);
            self.ws.hi.push(hi);
        }
        let cost = band_dp::<MODE>(self.g, x, &mut self.ws);
        if !cost.is_finite() {
            return Err(stage_error(format!("no finite-cost path at shift {x}")));
        }
        self.per_shift[x] = cost;
        let steps = trace(&self.ws, m, n)?;
        let b = bounds(&steps, x, m);
        if cost < self.best.cost || (cost == self.best.cost && x < self.best.shift) {
            self.best = Best {
                cost,
                shift: x,
                steps,
            };
        }
        Ok(b)
    }

    fn between(&mut self, k: usize, l: usize, pk: &Bounds, pl: &Bounds) -> Result<(), Error> {
        if l - k < 2 {
            return Ok(());
        }
        let mid = k + (l - k) / 2;
        let pm = self.shift(mid, pk, pl)?;
        self.between(k, mid, pk, &pm)?;
        self.between(mid, l, &pm, pl)
    }
}

/// Every cyclic shift of a closed problem: the best path, the optimum of every shift and the
/// number of DP cells computed.
fn solve_closed<const MODE: u8>(g: &Grid<'_>) -> Result<(Best, Vec<f64>, usize), Error> {
    let (m, n) = (g.m, g.n);
    let mut s = Closed::<MODE> {
        g,
        ws: Workspace::default(),
        best: Best {
            cost: INF,
            shift: usize::MAX,
            steps: Vec::new(),
        },
        per_shift: vec![INF; n],
    };
    let everything_left = Bounds {
        first: vec![0; m + 1],
        last: vec![0; m + 1],
    };
    let everything_right = Bounds {
        first: vec![2 * n; m + 1],
        last: vec![2 * n; m + 1],
    };
    let p0 = s.shift(0, &everything_left, &everything_right)?;
    let pn = Bounds {
        first: p0.first.iter().map(|c| c + n).collect(),
        last: p0.last.iter().map(|c| c + n).collect(),
    };
    s.between(0, n, &p0, &pn)?;
    Ok((s.best, s.per_shift, s.ws.cells))
}

/// The open problem on one table: cost and steps.
fn solve_open<const MODE: u8>(g: &Grid<'_>) -> Result<(f64, Vec<Step>), Error> {
    let (m, n) = (g.m, g.n);
    // Row 0 holds only the start; column 0 is unreachable below it (no T_{-1}).
    let mut lo = vec![1; m + 1];
    let mut hi = vec![n; m + 1];
    lo[0] = 0;
    hi[0] = 0;
    let mut ws = Workspace {
        lo,
        hi,
        ..Workspace::default()
    };
    let cost = band_dp::<MODE>(g, 0, &mut ws);
    if !cost.is_finite() {
        return Ok((INF, Vec::new()));
    }
    Ok((cost, trace(&ws, m, n)?))
}

/// The pairs along the path, in path order, with target indices in the target's own order.
fn pairs_of(
    g: &Grid<'_>,
    mode: Steps,
    steps: &[Step],
    x: usize,
    reversed: bool,
) -> Vec<FeaturePair> {
    let (m, n) = (g.m, g.n);
    steps
        .iter()
        .filter_map(|&(i, c, code)| {
            let si = (i + m - 1) % m;
            let tj = (x + c + n - 1) % n;
            let e = g.sim[si * n + tj];
            let pair = code == DIAG
                || (g.open && i == m && c == n)
                || match mode {
                    Steps::Dtw => true,
                    Steps::Edit => false,
                    Steps::Mixed => e <= if code == DOWN { g.gs[si] } else { g.gt[tj] },
                };
            pair.then_some(FeaturePair {
                source: si,
                target: if reversed { n - 1 - tj } else { tj },
                cost: e,
            })
        })
        .collect()
}

fn nothing_paired() -> Error {
    stage_error(
        "the cheapest path discards every feature; lower the discard costs or use steps = \"dtw\""
            .into(),
    )
}

impl SampleDp {
    fn check(&self, t: &CostTables) -> Result<(), Error> {
        t.check().map_err(|e| stage_error(e.to_string()))?;
        if t.similarity.rows == 0 || t.similarity.cols == 0 {
            return Err(stage_error("nothing to match".into()));
        }
        if t.similarity.data.iter().any(|c| !c.is_finite()) {
            return Err(stage_error("similarity costs must be finite".into()));
        }
        if self.steps == Steps::Edit
            && t.discard_source
                .iter()
                .chain(&t.discard_target)
                .any(|c| !c.is_finite())
        {
            return Err(stage_error(
                "steps = \"edit\" needs finite discard costs; use \"dtw\" or \"mixed\"".into(),
            ));
        }
        Ok(())
    }

    fn closed(&self, g: &Grid<'_>) -> Result<(Best, Vec<f64>, usize), Error> {
        match self.steps {
            Steps::Dtw => solve_closed::<DTW>(g),
            Steps::Edit => solve_closed::<EDIT>(g),
            Steps::Mixed => solve_closed::<MIXED>(g),
        }
    }

    fn open(&self, g: &Grid<'_>) -> Result<(f64, Vec<Step>), Error> {
        match self.steps {
            Steps::Dtw => solve_open::<DTW>(g),
            Steps::Edit => solve_open::<EDIT>(g),
            Steps::Mixed => solve_open::<MIXED>(g),
        }
    }
}

#[typetag::serde(name = "sample-dp")]
impl Matcher for SampleDp {
    fn match_features(&self, problem: &MatchProblem<'_>) -> Result<Matching, Error> {
        let t = problem.forward;
        self.check(t)?;
        let (m, n) = (t.similarity.rows, t.similarity.cols);
        if problem.closed {
            let g = Grid::new(t, false);
            let (best, _, _) = self.closed(&g)?;
            let pairs = pairs_of(&g, self.steps, &best.steps, best.shift, false);
            if pairs.is_empty() {
                return Err(nothing_paired());
            }
            return Ok(Matching::from_pairs(
                pairs,
                m,
                n,
                best.cost,
                Alignment::Cyclic {
                    source_start: 0,
                    target_start: best.shift,
                },
            ));
        }
        let g = Grid::new(t, true);
        let (fwd, fwd_steps) = self.open(&g)?;
        let mut best = (fwd, fwd_steps, false);
        if let Some(r) = problem.reversed {
            self.check(r)?;
            if r.similarity.rows != m || r.similarity.cols != n {
                return Err(Error::Internal(
                    "sample-dp: forward and reversed tables differ in size".into(),
                ));
            }
            let gr = Grid::new(r, true);
            let (rev, rev_steps) = self.open(&gr)?;
            if rev < best.0 {
                best = (rev, rev_steps, true);
            }
        }
        if !best.0.is_finite() {
            return Err(stage_error("no finite-cost path between the ends".into()));
        }
        let tables = if best.2 {
            problem.reversed.unwrap_or(t)
        } else {
            t
        };
        let pairs = pairs_of(&Grid::new(tables, true), self.steps, &best.1, 0, best.2);
        Ok(Matching::from_pairs(
            pairs,
            m,
            n,
            best.0,
            Alignment::Open { reversed: best.2 },
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use shapemorph_core::CostMatrix;
    use shapemorph_fixtures::Lcg;

    const MODES: [Steps; 3] = [Steps::Dtw, Steps::Edit, Steps::Mixed];

    /// Random tables: floats in [0, 1), or small integers (many exact ties).
    fn random_tables(rng: &mut Lcg, m: usize, n: usize, integer: bool) -> CostTables {
        let v = |rng: &mut Lcg, hi: f64| {
            if integer {
                rng.below(0, hi as usize + 1) as f64
            } else {
                rng.range(0.0, hi)
            }
        };
        CostTables {
            similarity: CostMatrix::from_fn(m, n, |_, _| v(rng, 3.0)),
            discard_source: (0..m).map(|_| v(rng, 2.0)).collect(),
            discard_target: (0..n).map(|_| v(rng, 2.0)).collect(),
        }
    }

    /// Cost of the step into node `(i, j)` of the target rotation starting at `b`.
    fn step_cost(t: &CostTables, mode: Steps, b: usize, i: usize, j: usize, code: u8) -> f64 {
        let (m, n) = (t.similarity.rows, t.similarity.cols);
        let si = (i + m - 1) % m;
        let tj = (b + j + n - 1) % n;
        let e = t.similarity.get(si, tj);
        let gap = if code == DOWN {
            t.discard_source[si]
        } else {
            t.discard_target[tj]
        };
        match (code, mode) {
            (DIAG, _) | (_, Steps::Dtw) => e,
            (_, Steps::Edit) => gap,
            (_, Steps::Mixed) => e.min(gap),
        }
    }

    /// The plain O(m n) program for one shift, over the whole grid.
    fn brute_shift(t: &CostTables, mode: Steps, b: usize) -> f64 {
        let (m, n) = (t.similarity.rows, t.similarity.cols);
        let mut d = vec![vec![INF; n + 1]; m + 1];
        d[0][0] = 0.0;
        for i in 0..=m {
            for j in 0..=n {
                let mut best = d[i][j];
                if i > 0 && j > 0 {
                    best = best.min(d[i - 1][j - 1] + step_cost(t, mode, b, i, j, DIAG));
                }
                if i > 0 {
                    best = best.min(d[i - 1][j] + step_cost(t, mode, b, i, j, DOWN));
                }
                if j > 0 {
                    best = best.min(d[i][j - 1] + step_cost(t, mode, b, i, j, RIGHT));
                }
                d[i][j] = best;
            }
        }
        d[m][n]
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-9 * (1.0 + a.abs())
    }

    fn closed_problem(t: &CostTables) -> MatchProblem<'_> {
        MatchProblem {
            closed: true,
            forward: t,
            reversed: None,
        }
    }

    #[test]
    fn maes_equals_brute_force_over_every_shift() {
        let mut rng = Lcg(20240611);
        for case in 0..660 {
            let big = case >= 600;
            let m = rng.below(1, if big { 40 } else { 10 });
            let n = rng.below(1, if big { 40 } else { 10 });
            let integer = case % 2 == 0;
            let t = random_tables(&mut rng, m, n, integer);
            let mode = MODES[case % 3];
            let g = Grid::new(&t, false);
            let (best, per_shift, _) = SampleDp { steps: mode }.closed(&g).unwrap();
            let brute: Vec<f64> = (0..n).map(|b| brute_shift(&t, mode, b)).collect();
            for b in 0..n {
                assert!(
                    close(per_shift[b], brute[b]),
                    "case {case} ({m}x{n}, {mode:?}) shift {b}: maes {} brute {}",
                    per_shift[b],
                    brute[b]
                );
            }
            let min = brute.iter().copied().fold(INF, f64::min);
            assert!(close(best.cost, min));
            if integer {
                // Exact sums: the tie goes to the lowest shift.
                assert_eq!(best.cost, min);
                assert_eq!(best.shift, brute.iter().position(|&c| c == min).unwrap());
            }
            // The reported path is a unit-step path from (0, b) to (m, b + n) of that cost.
            let (mut i, mut c, mut sum) = (0, 0, 0.0);
            for &(si, sc, code) in &best.steps {
                let (di, dc) = match code {
                    DIAG => (1, 1),
                    DOWN => (1, 0),
                    _ => (0, 1),
                };
                assert_eq!((si, sc), (i + di, c + dc));
                (i, c) = (si, sc);
                sum += step_cost(&t, mode, best.shift, i, c, code);
            }
            assert_eq!((i, c), (m, n));
            assert!(close(sum, best.cost));
        }
    }

    #[test]
    fn the_matcher_reports_the_optimum_and_its_shift() {
        let mut rng = Lcg(7);
        for case in 0..200 {
            let (m, n) = (rng.below(1, 12), rng.below(1, 12));
            let t = random_tables(&mut rng, m, n, true);
            let mode = MODES[case % 3];
            let brute: Vec<f64> = (0..n).map(|b| brute_shift(&t, mode, b)).collect();
            let min = brute.iter().copied().fold(INF, f64::min);
            let b = brute.iter().position(|&c| c == min).unwrap();
            let r = match (SampleDp { steps: mode }).match_features(&closed_problem(&t)) {
                Ok(r) => r,
                Err(e) => {
                    // Only a path that discards everything is refused.
                    assert_ne!(mode, Steps::Dtw);
                    assert!(e.to_string().contains("discards every feature"), "{e}");
                    let all: f64 = t.discard_source.iter().chain(&t.discard_target).sum();
                    assert!(min >= all - 1e-9, "case {case}: {min} < {all}");
                    continue;
                }
            };
            assert_eq!(r.cost, min);
            assert_eq!(
                r.alignment,
                Alignment::Cyclic {
                    source_start: 0,
                    target_start: b
                }
            );
            assert!(!r.pairs.is_empty());
            for p in &r.pairs {
                assert_eq!(p.cost, t.similarity.get(p.source, p.target));
            }
            if mode == Steps::Dtw {
                assert!(r.discarded_source.is_empty() && r.discarded_target.is_empty());
                let sum: f64 = r.pairs.iter().map(|p| p.cost).sum();
                assert_eq!(sum, r.cost, "DTW pays exactly its pairs");
            }
            if mode == Steps::Edit {
                // Every feature is paired once or discarded once.
                let gaps: f64 = r
                    .discarded_source
                    .iter()
                    .map(|&i| t.discard_source[i])
                    .sum::<f64>()
                    + r.discarded_target
                        .iter()
                        .map(|&j| t.discard_target[j])
                        .sum::<f64>();
                let sims: f64 = r.pairs.iter().map(|p| p.cost).sum();
                assert_eq!(gaps + sims, r.cost);
                assert_eq!(r.pairs.len() + r.discarded_source.len(), m);
                assert_eq!(r.pairs.len() + r.discarded_target.len(), n);
            }
        }
    }

    #[test]
    fn a_rotated_copy_is_found_at_zero_cost() {
        let mut rng = Lcg(99);
        for _ in 0..50 {
            let n = rng.below(3, 40);
            let r = rng.below(0, n);
            let a: Vec<f64> = (0..n).map(|_| rng.range(-3.0, 3.0)).collect();
            let t = CostTables {
                similarity: CostMatrix::from_fn(n, n, |i, j| (a[i] - a[(j + n - r) % n]).abs()),
                discard_source: vec![0.5; n],
                discard_target: vec![0.5; n],
            };
            for mode in MODES {
                let res = SampleDp { steps: mode }
                    .match_features(&closed_problem(&t))
                    .unwrap();
                assert_eq!(res.cost, 0.0);
                assert_eq!(
                    res.alignment,
                    Alignment::Cyclic {
                        source_start: 0,
                        target_start: r
                    }
                );
                assert_eq!(res.pairs.len(), n);
                for (k, p) in res.pairs.iter().enumerate() {
                    assert_eq!((p.source, p.target), (k, (k + r) % n));
                }
            }
        }
    }

    /// Textbook DTW with fixed ends, on cells: `C(i, j) = d(i, j) + min(three neighbours)`.
    fn textbook_dtw(t: &CostTables) -> f64 {
        let (m, n) = (t.similarity.rows, t.similarity.cols);
        let mut c = vec![vec![INF; n]; m];
        for i in 0..m {
            for j in 0..n {
                let prev = if i == 0 && j == 0 {
                    0.0
                } else {
                    let mut p = INF;
                    if i > 0 && j > 0 {
                        p = p.min(c[i - 1][j - 1]);
                    }
                    if i > 0 {
                        p = p.min(c[i - 1][j]);
                    }
                    if j > 0 {
                        p = p.min(c[i][j - 1]);
                    }
                    p
                };
                c[i][j] = prev + t.similarity.get(i, j);
            }
        }
        c[m - 1][n - 1]
    }

    /// Alignment with fixed end pairs by enumeration of the previous pair: pairs cost their
    /// similarity, everything strictly between two consecutive pairs is discarded; the end
    /// pair may share its source or its target with the pair before it.
    #[allow(clippy::needless_range_loop)]
    fn brute_open_edit(t: &CostTables) -> f64 {
        let (m, n) = (t.similarity.rows, t.similarity.cols);
        let mut best = vec![vec![INF; n]; m];
        best[0][0] = t.similarity.get(0, 0);
        for i in 0..m {
            for j in 0..n {
                for pi in 0..i {
                    for pj in 0..j {
                        let gaps: f64 = t.discard_source[pi + 1..i].iter().sum::<f64>()
                            + t.discard_target[pj + 1..j].iter().sum::<f64>();
                        let c = best[pi][pj] + gaps + t.similarity.get(i, j);
                        if c < best[i][j] {
                            best[i][j] = c;
                        }
                    }
                }
            }
        }
        let mut end = best[m - 1][n - 1];
        let e = t.similarity.get(m - 1, n - 1);
        for pj in 0..n - 1 {
            let gaps: f64 = t.discard_target[pj + 1..n - 1].iter().sum();
            end = end.min(best[m - 1][pj] + gaps + e);
        }
        for pi in 0..m - 1 {
            let gaps: f64 = t.discard_source[pi + 1..m - 1].iter().sum();
            end = end.min(best[pi][n - 1] + gaps + e);
        }
        end
    }

    fn open_problem<'a>(f: &'a CostTables, r: &'a CostTables) -> MatchProblem<'a> {
        MatchProblem {
            closed: false,
            forward: f,
            reversed: Some(r),
        }
    }

    #[test]
    fn open_contours_fix_the_ends_and_pick_the_cheaper_direction() {
        let mut rng = Lcg(5);
        for case in 0..300 {
            let (m, n) = (rng.below(1, 9), rng.below(1, 9));
            let f = random_tables(&mut rng, m, n, case % 2 == 0);
            let r = random_tables(&mut rng, m, n, case % 2 == 0);
            let mode = MODES[case % 3];
            let res = SampleDp { steps: mode }
                .match_features(&open_problem(&f, &r))
                .unwrap();
            let expect = |t: &CostTables| match mode {
                Steps::Dtw => textbook_dtw(t),
                Steps::Edit => brute_open_edit(t),
                Steps::Mixed => {
                    // Mixed lies between: never dearer than either pure pricing.
                    let g = Grid::new(t, true);
                    solve_open::<MIXED>(&g).unwrap().0
                }
            };
            let (ef, er) = (expect(&f), expect(&r));
            assert!(close(res.cost, ef.min(er)), "case {case} {mode:?}");
            let reversed = er < ef;
            if !close(ef, er) {
                assert_eq!(res.alignment, Alignment::Open { reversed });
            }
            let rev = matches!(res.alignment, Alignment::Open { reversed: true });
            let first = res.pairs[0];
            let last = *res.pairs.last().unwrap();
            let (t0, t1) = if rev { (n - 1, 0) } else { (0, n - 1) };
            assert_eq!((first.source, first.target), (0, t0));
            assert_eq!((last.source, last.target), (m - 1, t1));
            if mode == Steps::Mixed {
                let tab = if rev { &r } else { &f };
                assert!(res.cost <= textbook_dtw(tab) + 1e-9);
                assert!(res.cost <= brute_open_edit(tab) + 1e-9);
            }
        }
    }

    #[test]
    fn bad_tables_are_errors_not_panics() {
        let empty = CostTables::default();
        assert!(SampleDp::default()
            .match_features(&closed_problem(&empty))
            .is_err());
        let t = CostTables {
            similarity: CostMatrix::from_fn(2, 3, |_, _| 1.0),
            discard_source: vec![INF; 2],
            discard_target: vec![INF; 3],
        };
        let edit = SampleDp { steps: Steps::Edit };
        let err = edit.match_features(&closed_problem(&t)).unwrap_err();
        assert!(err.to_string().contains("finite"), "{err}");
        // DTW and mixed do not need the discard costs.
        for steps in [Steps::Dtw, Steps::Mixed] {
            let r = SampleDp { steps }
                .match_features(&closed_problem(&t))
                .unwrap();
            assert_eq!(r.cost, 3.0);
        }
        let mut nan = t.clone();
        nan.similarity.data[1] = f64::NAN;
        assert!(SampleDp::default()
            .match_features(&closed_problem(&nan))
            .is_err());
    }

    #[test]
    fn spec_names_the_steps() {
        let m: Box<dyn Matcher> =
            serde_json::from_str(r#"{"type": "sample-dp", "steps": "edit"}"#).unwrap();
        assert_eq!(format!("{m:?}"), "SampleDp { steps: Edit }");
        let d: Box<dyn Matcher> = serde_json::from_str(r#"{"type": "sample-dp"}"#).unwrap();
        assert_eq!(format!("{d:?}"), "SampleDp { steps: Dtw }");
        assert!(
            serde_json::from_str::<Box<dyn Matcher>>(r#"{"type": "sample-dp", "step": 1}"#)
                .is_err()
        );
        assert!(
            serde_json::from_str::<Box<dyn Matcher>>(r#"{"type": "sample-dp", "steps": "x"}"#)
                .is_err()
        );
        assert!(shapemorph_core::stages()
            .iter()
            .any(|s| s.tag == "sample-dp" && s.kind == shapemorph_core::StageKind::Matcher));
    }

    #[test]
    fn maes_computes_about_log_n_grids_not_n() {
        let mut rng = Lcg(3);
        let (m, n) = (96, 128);
        let t = random_tables(&mut rng, m, n, false);
        let g = Grid::new(&t, false);
        let (_, per_shift, cells) = SampleDp::default().closed(&g).unwrap();
        let grid = (m + 1) * (n + 1);
        // log2(128) = 7 levels after shift 0, each covering the grid about once plus the
        // path widths; the plain enumeration would compute 128 grids.
        assert!(
            cells <= 10 * grid,
            "{cells} cells = {} grids",
            cells as f64 / grid as f64
        );
        assert!(per_shift.iter().all(|c| c.is_finite()));
    }

    use crate::{EverySample, TurningAngle};
    use kurbo::{Affine, Point};
    use shapemorph_core::{
        Contour, Descriptor, FeatureDetector, SampleKind, SampledContour, SamplingParams,
    };
    use shapemorph_fixtures as fixtures;

    /// A five-pointed star with two tips changed, so that no rotation maps it to itself.
    fn lopsided_star() -> Vec<Point> {
        let mut p = fixtures::star(5, 50.0, 20.0);
        p[0] = Point::new(p[0].x * 1.3, p[0].y * 1.3);
        p[6] = Point::new(p[6].x * 0.75, p[6].y * 0.75);
        p
    }

    fn run(
        source: &[Point],
        target: &[Point],
        samples: usize,
    ) -> (SampledContour, SampledContour, Matching) {
        let params = SamplingParams { samples };
        let a = SampledContour::new(&Contour::polygon(source).unwrap(), &params).unwrap();
        let b = SampledContour::new(&Contour::polygon(target).unwrap(), &params).unwrap();
        let d = TurningAngle::default();
        let da = d
            .describe(&a, &EverySample::default().detect(&a).unwrap())
            .unwrap();
        let db = d
            .describe(&b, &EverySample::default().detect(&b).unwrap())
            .unwrap();
        let t = d.costs(&da, &db).unwrap();
        let m = SampleDp::default()
            .match_features(&closed_problem(&t))
            .unwrap();
        (a, b, m)
    }

    #[test]
    fn a_rotated_star_with_another_start_is_matched_vertex_to_image() {
        let source = lopsided_star();
        let motion = Affine::translate((300.0, -40.0)) * Affine::rotate(0.9) * Affine::scale(1.7);
        let moved: Vec<Point> = source.iter().map(|&p| motion * p).collect();
        for (samples, start) in [(200, 3), (256, 7), (300, 0)] {
            let target = fixtures::rotate_start(&moved, start);
            let (a, b, m) = run(&source, &target, samples);
            let perimeter = Contour::polygon(&target).unwrap().perimeter();
            let mut checked = 0;
            for p in &m.pairs {
                if a.samples()[p.source].kind != SampleKind::Vertex {
                    continue;
                }
                let image = motion * a.input_point(p.source);
                let err = (image - b.input_point(p.target)).hypot() / perimeter;
                assert!(
                    err < 0.01,
                    "{samples} samples, start {start}: vertex sample {} -> {}, error {err}",
                    p.source,
                    p.target
                );
                checked += 1;
            }
            assert!(checked >= 10, "every star vertex is paired");
            assert!(m.discarded_source.is_empty() && m.discarded_target.is_empty());
        }
    }
}

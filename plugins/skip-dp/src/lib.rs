//! `"skip-dp"`: the paper's matcher, a dynamic program over feature pairs that may discard up
//! to `C` consecutive features on either side (paper §3.3 - §3.5).
//!
//! # The program
//! Features `S_0 .. S_{m-1}` (source) and `T_0 .. T_{n-1}` (target). A path visits nodes
//! `(i, j)`, each matching `S_i` with `T_j`. A step from `(i - k, j - l)` to `(i, j)`, with
//! `0 <= k, l <= C + 1` and `(k, l) != (0, 0)`, discards the `k - 1` source and `l - 1` target
//! features strictly between and costs
//! `δ = Σ DisCost(discarded S) + Σ DisCost(discarded T) + λ · SimCost(S_i, T_j)`.
//! `k = 0` or `l = 0` is a one-to-many step: a feature is paired several times and the core
//! keeps its cheapest pair afterwards (paper §4). Each run costs `O((C + 2)² m n)` time and
//! `O(m n)` memory; buffers are reused from run to run.
//!
//! **Closed contours.** With `S_m ≡ S_0` and `T_n ≡ T_0`, a path runs from `(0, 0)` to
//! `(m, n)` with `node(0, 0) = 0`: the pair `(S_0, T_0)` is paid once, by the last step. The
//! program runs for every rotation of the target (start `b` in `0..n`) and every rotation of
//! the source with start `a` in `0..=min(C, m - 1)`: a path never discards more than `C`
//! source features in a row, so one of `S_0 .. S_C` is always matched and every cyclic
//! alignment is found from some such start. The answer is the global optimum; ties go to the
//! lowest `a`, then the lowest `b`, then the earliest step in a fixed order (fewest discards,
//! one-to-one before one-to-many, ascending `k`, ascending `l`). A later step or start wins
//! only when cheaper by more than rounding noise: [`TIE_RELATIVE`] times the largest finite
//! cost in the tables for a step, that times `m + n + 2` for a start or an orientation (one
//! alignment summed from two starts differs by rounding, and a symmetric shape matched
//! against itself has many alignments whose costs differ only by rounding). The answer is
//! therefore optimal to within `(m + n)` step tolerances; exact ties and clear differences
//! are resolved exactly. A later start stops as soon as it cannot beat the best so far, which
//! never changes the answer.
//!
//! **Open contours.** The ends correspond (paper §3.5): a path runs from `(0, 0)` to
//! `(m - 1, n - 1)` and its start node pays its own pair, `node(0, 0) = λ · SimCost(S_0, T_0)`,
//! so the total is `λ · Σ SimCost(pairs) + Σ DisCost(discarded)`. It runs on the forward cost
//! tables and on the tables of the reversed target (`S_0 ↔ T_{n-1}`, `S_{m-1} ↔ T_0`) and keeps
//! the cheaper (ties, within the start tolerance: forward). Reported target indices are always
//! in the target's own order.
//!
//! With `λ = 0` a pair costs nothing, also when its `SimCost` is infinite (no `0 · ∞`).
//! Infinite discard costs are fine: such features are never discarded while another path
//! exists.

mod dp;

use serde::{Deserialize, Serialize};
use shapemorph_core::{
    check_range, Alignment, CostTables, Error, FeaturePair, MatchProblem, Matcher, Matching,
    SpecError,
};

use dp::{Grid, Prepared, MAX_NODES};

/// The largest `max_skip` accepted.
pub const MAX_SKIP_LIMIT: usize = 8;
/// The largest `lambda` accepted.
pub const LAMBDA_LIMIT: f64 = 1e6;

/// The skip dynamic program (paper §3.3 - §3.5).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SkipDp {
    /// `C`: the most consecutive features of one side a step may discard (default 2, paper §5;
    /// 0 disables discarding). An integer in `0..=8`.
    pub max_skip: usize,
    /// `λ`: weight of the similarity cost against the discard costs (default 1, paper §3.4).
    /// Higher values make discarding relatively cheaper. A finite number in `[0, 1e6]`.
    pub lambda: f64,
}

impl Default for SkipDp {
    fn default() -> Self {
        SkipDp {
            max_skip: 2,
            lambda: 1.0,
        }
    }
}

shapemorph_core::register_stage!(
    Matcher,
    "skip-dp",
    "dynamic program with up to C consecutive discards, over every cyclic start (paper §3)"
);

/// The most work one match may take, in the units of [`SkipDp::work`]. Real shapes with the
/// `ipan` detector have tens of features a side (under 1e6); the bound keeps a pipeline that
/// makes every sample a feature from running for minutes: random 200 x 200 tables with
/// `max_skip = 2` (2.4e7 units) take about 2 s, so the bound is about 10 s even for costs that
/// defeat the early stop (about 300 features a side with the default `max_skip`).
pub const MAX_WORK: f64 = 1e8;

impl SkipDp {
    /// The work of one match: `m n min(m, n) (C + 1)` for closed contours (a DP of `m n`
    /// nodes from each of `n (C + 1)` starts, the cost of a node growing with C), `2 m n (C + 1)`
    /// for open ones (both orientations).
    #[must_use]
    pub fn work(&self, m: usize, n: usize, closed: bool) -> f64 {
        let (m, n, c) = (m as f64, n as f64, (self.max_skip + 1) as f64);
        if closed {
            m * n * m.min(n) * c
        } else {
            2.0 * m * n * c
        }
    }
}

fn stage_error(message: String) -> Error {
    Error::Stage {
        stage: "skip-dp".into(),
        message,
    }
}

#[typetag::serde(name = "skip-dp")]
impl Matcher for SkipDp {
    fn validate(&self) -> Result<(), SpecError> {
        if self.max_skip > MAX_SKIP_LIMIT {
            return Err(SpecError::new(
                "max_skip",
                format!(
                    "must be an integer in 0..={MAX_SKIP_LIMIT} (most consecutive features discarded), got {}",
                    self.max_skip
                ),
            ));
        }
        check_range("lambda", self.lambda, 0.0, LAMBDA_LIMIT)
    }

    fn match_features(&self, problem: &MatchProblem<'_>) -> Result<Matching, Error> {
        Matcher::validate(self).map_err(|e| stage_error(format!("invalid parameters: {e}")))?;
        let (m, n) = check_tables(problem.forward, "forward")?;
        let work = self.work(m, n, problem.closed);
        if work > MAX_WORK {
            return Err(stage_error(format!(
                "{m} x {n} features with max_skip = {} is too much work for the skip DP \
                 (about {work:.1e} steps, at most {MAX_WORK:.0e}); use a detector that finds \
                 fewer features (the default `ipan` finds tens), fewer samples, or a smaller \
                 max_skip",
                self.max_skip
            )));
        }
        let k_max = self.max_skip + 1;
        let forward = Prepared::new(problem.forward, self.lambda, k_max);
        let mut grid = Grid::new(k_max);
        if problem.closed {
            Ok(self.closed(problem.forward, &forward, &mut grid))
        } else {
            let reversed = match problem.reversed {
                Some(t) => {
                    let shape = check_tables(t, "reversed")?;
                    if shape != (m, n) {
                        return Err(stage_error(format!(
                            "the reversed cost tables are {}x{}, the forward ones {m}x{n}",
                            shape.0, shape.1
                        )));
                    }
                    Some((t, Prepared::new(t, self.lambda, k_max)))
                }
                None => None,
            };
            Ok(open(
                problem.forward,
                &forward,
                reversed.as_ref(),
                &mut grid,
            ))
        }
    }
}

/// The number of source and target features; the tables must agree, hold no NaN and no
/// negative cost, describe at least one feature a side and fit in memory.
fn check_tables(t: &CostTables, which: &str) -> Result<(usize, usize), Error> {
    t.check()
        .map_err(|e| stage_error(format!("{which} cost tables: {e}")))?;
    let (m, n) = (t.discard_source.len(), t.discard_target.len());
    if m == 0 || n == 0 {
        return Err(stage_error(format!(
            "nothing to match: {m} source and {n} target features"
        )));
    }
    match (m + 1).checked_mul(n + 1) {
        Some(nodes) if nodes <= MAX_NODES => Ok((m, n)),
        _ => Err(stage_error(format!(
            "{m} x {n} features is too large a problem (at most {MAX_NODES} DP nodes)"
        ))),
    }
}

impl SkipDp {
    /// Closed contours: every start `(a, b)`, `a <= min(C, m - 1)`, `b < n` (paper §3.5).
    fn closed(&self, tables: &CostTables, prep: &Prepared, grid: &mut Grid) -> Matching {
        let (m, n) = (prep.m, prep.n);
        let mut rows = vec![0; m + 1];
        let mut cols = vec![0; n + 1];
        let mut path = Vec::with_capacity(m + n + 1);
        let mut best_path: Vec<(usize, usize)> = Vec::with_capacity(m + n + 1);
        let mut best: Option<(f64, usize, usize)> = None;
        let (step_tol, run_tol) = tolerances(prep);
        for a in 0..=self.max_skip.min(m - 1) {
            for (i, r) in rows.iter_mut().enumerate() {
                *r = (a + i) % m;
            }
            for b in 0..n {
                for (j, c) in cols.iter_mut().enumerate() {
                    *c = (b + j) % n;
                }
                let bound = best.map(|b| b.0 - run_tol);
                if let Some(cost) = grid.run(prep, &rows, &cols, 0.0, bound, step_tol) {
                    grid.trace(&mut path);
                    best_path.clear();
                    best_path.extend(path.iter().map(|&(i, j)| (rows[i], cols[j])));
                    best = Some((cost, a, b));
                }
            }
        }
        // The first run has no bound, so it always returns.
        let (cost, a, b) = best.unwrap_or((f64::INFINITY, 0, 0));
        // The path starts and ends at (S_a, T_b): report that pair once, first.
        let nodes = &best_path[..best_path.len().saturating_sub(1)];
        let pairs = nodes
            .iter()
            .map(|&(s, t)| FeaturePair {
                source: s,
                target: t,
                cost: tables.similarity.get(s, t),
            })
            .collect();
        Matching::from_pairs(
            pairs,
            m,
            n,
            cost,
            Alignment::Cyclic {
                source_start: a,
                target_start: b,
            },
        )
    }
}

/// Open contours: ends fixed, the forward and (if given) the reversed target.
fn open(
    tables: &CostTables,
    prep: &Prepared,
    reversed: Option<&(&CostTables, Prepared)>,
    grid: &mut Grid,
) -> Matching {
    let (m, n) = (prep.m, prep.n);
    let rows: Vec<usize> = (0..m).collect();
    let cols: Vec<usize> = (0..n).collect();
    let mut path = Vec::with_capacity(m + n);
    let start = |p: &Prepared| p.weighted_at(0, 0);
    // No bound: the forward run always returns.
    let fwd_cost = grid
        .run(prep, &rows, &cols, start(prep), None, tolerances(prep).0)
        .unwrap_or(f64::INFINITY);
    grid.trace(&mut path);
    let mut pairs: Vec<FeaturePair> = path
        .iter()
        .map(|&(s, t)| FeaturePair {
            source: s,
            target: t,
            cost: tables.similarity.get(s, t),
        })
        .collect();
    let mut cost = fwd_cost;
    let mut is_reversed = false;
    if let Some((rt, rp)) = reversed {
        let (step_tol, run_tol) = tolerances(rp);
        let run_tol = run_tol.max(tolerances(prep).1);
        if let Some(c) = grid.run(
            rp,
            &rows,
            &cols,
            start(rp),
            Some(fwd_cost - run_tol),
            step_tol,
        ) {
            grid.trace(&mut path);
            pairs = path
                .iter()
                .map(|&(s, t)| FeaturePair {
                    source: s,
                    target: n - 1 - t,
                    cost: rt.similarity.get(s, t),
                })
                .collect();
            cost = c;
            is_reversed = true;
        }
    }
    Matching::from_pairs(
        pairs,
        m,
        n,
        cost,
        Alignment::Open {
            reversed: is_reversed,
        },
    )
}

/// Costs closer than this times the largest finite cost in the tables are ties (per step;
/// `m + n + 2` times that between starts and orientations).
pub const TIE_RELATIVE: f64 = 1e-12;

/// `(step tolerance, start tolerance)` of a problem.
fn tolerances(p: &Prepared) -> (f64, f64) {
    let step = TIE_RELATIVE * p.scale;
    (step, step * (p.m + p.n + 2) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn too_many_features_is_a_clear_error() {
        let m = 1000;
        let t = CostTables {
            similarity: shapemorph_core::CostMatrix::from_fn(m, m, |_, _| 0.1),
            discard_source: vec![0.1; m],
            discard_target: vec![0.1; m],
        };
        let e = SkipDp::default()
            .match_features(&MatchProblem {
                closed: true,
                forward: &t,
                reversed: None,
            })
            .unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("1000 x 1000 features") && msg.contains("fewer features"),
            "{msg}"
        );
        // Open contours are cheap: the same tables match.
        assert!(SkipDp::default()
            .match_features(&MatchProblem {
                closed: false,
                forward: &t,
                reversed: Some(&t)
            })
            .is_ok());
    }
    use shapemorph_core::CostMatrix;

    fn tables(sim: &[&[f64]], ds: &[f64], dt: &[f64]) -> CostTables {
        CostTables {
            similarity: CostMatrix::from_fn(sim.len(), dt.len(), |i, j| sim[i][j]),
            discard_source: ds.to_vec(),
            discard_target: dt.to_vec(),
        }
    }

    fn closed(t: &CostTables) -> MatchProblem<'_> {
        MatchProblem {
            closed: true,
            forward: t,
            reversed: None,
        }
    }

    #[test]
    fn defaults_and_validation() {
        let d = SkipDp::default();
        assert_eq!((d.max_skip, d.lambda), (2, 1.0));
        assert!(Matcher::validate(&d).is_ok());
        let e = Matcher::validate(&SkipDp {
            max_skip: 9,
            lambda: 1.0,
        })
        .unwrap_err();
        assert_eq!(e.field, "max_skip");
        assert!(e.message.contains("0..=8"), "{}", e.message);
        for bad in [-1.0, f64::NAN, f64::INFINITY, 2e6] {
            let e = Matcher::validate(&SkipDp {
                max_skip: 2,
                lambda: bad,
            })
            .unwrap_err();
            assert_eq!(e.field, "lambda");
        }
        assert!(Matcher::validate(&SkipDp {
            max_skip: 0,
            lambda: 0.0
        })
        .is_ok());
    }

    #[test]
    fn serde_roundtrip_and_unknown_fields() {
        let d: SkipDp = serde_json::from_str(r#"{"max_skip": 3}"#).unwrap();
        assert_eq!(
            d,
            SkipDp {
                max_skip: 3,
                lambda: 1.0
            }
        );
        assert!(serde_json::from_str::<SkipDp>(r#"{"skip": 3}"#).is_err());
        assert!(serde_json::from_str::<SkipDp>(r#"{"max_skip": 1.5}"#).is_err());
        assert!(serde_json::from_str::<SkipDp>(r#"{"max_skip": -1}"#).is_err());
        let boxed: Box<dyn Matcher> = Box::new(SkipDp::default());
        let json = serde_json::to_string(&boxed).unwrap();
        assert_eq!(json, r#"{"type":"skip-dp","max_skip":2,"lambda":1.0}"#);
        let back: Box<dyn Matcher> = serde_json::from_str(&json).unwrap();
        assert_eq!(serde_json::to_string(&back).unwrap(), json);
    }

    #[test]
    fn empty_and_bad_tables_are_errors() {
        let t = tables(&[], &[], &[1.0]);
        assert!(matches!(
            SkipDp::default().match_features(&closed(&t)),
            Err(Error::Stage { .. })
        ));
        let t = tables(&[&[f64::NAN]], &[1.0], &[1.0]);
        assert!(SkipDp::default().match_features(&closed(&t)).is_err());
        let t = tables(&[&[-1.0]], &[1.0], &[1.0]);
        assert!(SkipDp::default().match_features(&closed(&t)).is_err());
        let bad = SkipDp {
            max_skip: 99,
            lambda: 1.0,
        };
        let t = tables(&[&[1.0]], &[1.0], &[1.0]);
        assert!(bad.match_features(&closed(&t)).is_err());
        // Reversed tables of another shape.
        let f = tables(&[&[0.0, 0.0]], &[1.0], &[1.0, 1.0]);
        let r = tables(&[&[0.0]], &[1.0], &[1.0]);
        let p = MatchProblem {
            closed: false,
            forward: &f,
            reversed: Some(&r),
        };
        assert!(SkipDp::default().match_features(&p).is_err());
    }

    #[test]
    fn single_features() {
        let t = tables(&[&[0.25]], &[1.0], &[1.0]);
        let r = SkipDp::default().match_features(&closed(&t)).unwrap();
        assert_eq!(
            r.pairs,
            vec![FeaturePair {
                source: 0,
                target: 0,
                cost: 0.25
            }]
        );
        assert_eq!(r.cost, 0.25);
        assert!(r.discarded_source.is_empty() && r.discarded_target.is_empty());
        let p = MatchProblem {
            closed: false,
            forward: &t,
            reversed: Some(&t),
        };
        let r = SkipDp::default().match_features(&p).unwrap();
        assert_eq!(r.cost, 0.25);
        assert_eq!(r.alignment, Alignment::Open { reversed: false });
    }

    /// A target with one extra, cheap feature between its second and third: it is discarded
    /// with `C >= 1` and paired one-to-many with `C = 0`.
    #[test]
    fn extra_target_feature_is_discarded() {
        let big = 5.0;
        // Source 3 features; target 4, T_2 is the intruder.
        let sim: [&[f64]; 3] = [
            &[0.0, big, big, big],
            &[big, 0.0, big, big],
            &[big, big, big, 0.0],
        ];
        let t = tables(&sim, &[9.0, 9.0, 9.0], &[9.0, 9.0, 0.1, 9.0]);
        let r = SkipDp::default().match_features(&closed(&t)).unwrap();
        assert_eq!(r.discarded_target, vec![2]);
        assert!(r.discarded_source.is_empty());
        assert!((r.cost - 0.1).abs() < 1e-15);
        assert_eq!(
            r.alignment,
            Alignment::Cyclic {
                source_start: 0,
                target_start: 0
            }
        );
        let st: Vec<(usize, usize)> = r.pairs.iter().map(|p| (p.source, p.target)).collect();
        assert_eq!(st, vec![(0, 0), (1, 1), (2, 3)]);
        let r0 = SkipDp {
            max_skip: 0,
            lambda: 1.0,
        }
        .match_features(&closed(&t))
        .unwrap();
        assert!(r0.discarded_target.is_empty());
        assert!((r0.cost - big).abs() < 1e-12, "{}", r0.cost);
    }

    /// All costs equal: every start ties, the lowest start and the diagonal win.
    #[test]
    fn ties_go_to_the_lowest_start_and_the_diagonal() {
        let row: &[f64] = &[0.5, 0.5, 0.5, 0.5];
        let t = tables(&[row, row, row, row], &[1.0; 4], &[1.0; 4]);
        let r = SkipDp::default().match_features(&closed(&t)).unwrap();
        assert_eq!(
            r.alignment,
            Alignment::Cyclic {
                source_start: 0,
                target_start: 0
            }
        );
        let st: Vec<(usize, usize)> = r.pairs.iter().map(|p| (p.source, p.target)).collect();
        assert_eq!(st, vec![(0, 0), (1, 1), (2, 2), (3, 3)]);
        assert_eq!(r.cost, 2.0);
    }

    /// Equal costs up to rounding noise (a symmetric shape against itself) still give the
    /// lowest start and the diagonal, not a one-to-many detour that is cheaper by 1e-16.
    #[test]
    fn rounding_noise_does_not_break_ties() {
        let mut rng = shapemorph_fixtures::Lcg(3);
        let n = 6;
        let t = CostTables {
            similarity: CostMatrix::from_fn(n, n, |_, _| 1e-14 * rng.next_f64()),
            discard_source: vec![0.3; n],
            discard_target: vec![0.3; n],
        };
        let r = SkipDp::default().match_features(&closed(&t)).unwrap();
        assert_eq!(
            r.alignment,
            Alignment::Cyclic {
                source_start: 0,
                target_start: 0
            }
        );
        let st: Vec<(usize, usize)> = r.pairs.iter().map(|p| (p.source, p.target)).collect();
        assert_eq!(st, (0..n).map(|i| (i, i)).collect::<Vec<_>>());
    }

    #[test]
    fn open_prefers_the_reversed_target_when_cheaper() {
        // Forward pairs are expensive, the reversed ones free.
        let f = tables(&[&[1.0, 1.0], &[1.0, 1.0]], &[9.0; 2], &[9.0; 2]);
        let r = tables(&[&[0.0, 1.0], &[1.0, 0.0]], &[9.0; 2], &[9.0; 2]);
        let p = MatchProblem {
            closed: false,
            forward: &f,
            reversed: Some(&r),
        };
        let got = SkipDp::default().match_features(&p).unwrap();
        assert_eq!(got.alignment, Alignment::Open { reversed: true });
        let st: Vec<(usize, usize)> = got.pairs.iter().map(|p| (p.source, p.target)).collect();
        assert_eq!(st, vec![(0, 1), (1, 0)]);
        assert_eq!(got.cost, 0.0);
        // Equal: forward wins.
        let p = MatchProblem {
            closed: false,
            forward: &f,
            reversed: Some(&f),
        };
        let got = SkipDp::default().match_features(&p).unwrap();
        assert_eq!(got.alignment, Alignment::Open { reversed: false });
    }

    #[test]
    fn infinite_costs_give_no_nan() {
        let inf = f64::INFINITY;
        let t = tables(&[&[inf, inf], &[inf, inf]], &[inf; 2], &[inf; 2]);
        for closed_kind in [true, false] {
            let p = MatchProblem {
                closed: closed_kind,
                forward: &t,
                reversed: Some(&t),
            };
            let r = SkipDp::default().match_features(&p).unwrap();
            assert_eq!(r.cost, inf);
            assert!(!r.pairs.is_empty());
            let r = SkipDp {
                max_skip: 2,
                lambda: 0.0,
            }
            .match_features(&p)
            .unwrap();
            assert_eq!(r.cost, 0.0);
        }
    }
}

//! The skip DP against an exhaustive search that enumerates every valid alignment directly
//! (paper §3.3 - §3.5), on hundreds of random small instances.
//!
//! An alignment is a sequence of feature pairs, monotone along both contours (cyclically for
//! closed ones, once round), consecutive pairs at most `C + 1` apart on each side and never
//! equal; open alignments start at the two first features and end at the two last. Its cost
//! is `λ Σ SimCost` over its distinct pairs plus `Σ DisCost` over the features no pair names.
//! The search below enumerates those sequences from every start pair `(a, b)` (all `a`, not
//! only the DP's `a <= C`) and prices each from that definition, without the DP recurrence.

use shapemorph_core::{Alignment, CostMatrix, CostTables, MatchProblem, Matcher, Matching};
use shapemorph_fixtures::Lcg;
use shapemorph_skip_dp::SkipDp;

/// Costs this close count as a tie in the checks below: far above rounding, far below the
/// gaps between distinct alignments of these instances (quantised costs tie exactly).
const TIE: f64 = 1e-9;

/// How an instance's costs are drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Flavour {
    /// Uniform reals.
    Continuous,
    /// Multiples of 1/4 (sums are exact, so ties are exact).
    Quantised,
    /// Uniform reals, some discard costs infinite.
    Infinite,
}

fn random_tables(rng: &mut Lcg, m: usize, n: usize, flavour: Flavour) -> CostTables {
    let draw = |rng: &mut Lcg, hi: f64| match flavour {
        Flavour::Quantised => (rng.below(0, (hi * 4.0) as usize + 1) as f64) / 4.0,
        _ => rng.range(0.0, hi),
    };
    let similarity = {
        let mut data = Vec::with_capacity(m * n);
        for _ in 0..m * n {
            data.push(draw(rng, 2.0));
        }
        CostMatrix {
            rows: m,
            cols: n,
            data,
        }
    };
    let dis = |rng: &mut Lcg, len: usize| -> Vec<f64> {
        (0..len)
            .map(|_| {
                if flavour == Flavour::Infinite && rng.next_f64() < 0.3 {
                    f64::INFINITY
                } else {
                    draw(rng, 1.0)
                }
            })
            .collect()
    };
    let discard_source = dis(rng, m);
    let discard_target = dis(rng, n);
    CostTables {
        similarity,
        discard_source,
        discard_target,
    }
}

/// `λ · c`, with `0 · ∞ = 0` (the matcher's convention for `λ = 0`).
fn weigh(lambda: f64, c: f64) -> f64 {
    if lambda == 0.0 {
        0.0
    } else {
        lambda * c
    }
}

/// The cost of an alignment from the definition: its distinct pairs and unmatched features.
fn alignment_cost(t: &CostTables, lambda: f64, pairs: &[(usize, usize)]) -> f64 {
    let (m, n) = (t.discard_source.len(), t.discard_target.len());
    let mut distinct = pairs.to_vec();
    distinct.sort_unstable();
    distinct.dedup();
    let mut cost: f64 = distinct
        .iter()
        .map(|&(s, q)| weigh(lambda, t.similarity.get(s, q)))
        .sum();
    for i in 0..m {
        if !pairs.iter().any(|p| p.0 == i) {
            cost += t.discard_source[i];
        }
    }
    for j in 0..n {
        if !pairs.iter().any(|p| p.1 == j) {
            cost += t.discard_target[j];
        }
    }
    cost
}

/// Exhaustive search state: how often each feature and each pair is named so far.
struct Search<'a> {
    t: &'a CostTables,
    lambda: f64,
    k_max: usize,
    m: usize,
    n: usize,
    /// Unwrapped end point.
    end: (usize, usize),
    named_s: Vec<u32>,
    named_t: Vec<u32>,
    named_pair: Vec<u32>,
    best: f64,
}

impl Search<'_> {
    /// Names pair `(p, q)` (unwrapped); returns its weighted cost if it is new.
    fn name(&mut self, p: usize, q: usize) -> f64 {
        let (s, t) = (p % self.m, q % self.n);
        self.named_s[s] += 1;
        self.named_t[t] += 1;
        self.named_pair[s * self.n + t] += 1;
        if self.named_pair[s * self.n + t] == 1 {
            weigh(self.lambda, self.t.similarity.get(s, t))
        } else {
            0.0
        }
    }

    fn unname(&mut self, p: usize, q: usize) {
        let (s, t) = (p % self.m, q % self.n);
        self.named_s[s] -= 1;
        self.named_t[t] -= 1;
        self.named_pair[s * self.n + t] -= 1;
    }

    /// Extends the sequence from `(p, q)` (unwrapped) in every allowed way; `sims` is the
    /// weighted similarity of the distinct pairs so far.
    fn go(&mut self, p: usize, q: usize, sims: f64) {
        if (p, q) == self.end {
            let mut c = sims;
            for i in 0..self.m {
                if self.named_s[i] == 0 {
                    c += self.t.discard_source[i];
                }
            }
            for j in 0..self.n {
                if self.named_t[j] == 0 {
                    c += self.t.discard_target[j];
                }
            }
            self.best = self.best.min(c);
            return;
        }
        for k in 0..=self.k_max {
            for l in 0..=self.k_max {
                if (k, l) == (0, 0) || p + k > self.end.0 || q + l > self.end.1 {
                    continue;
                }
                let add = self.name(p + k, q + l);
                self.go(p + k, q + l, sims + add);
                self.unname(p + k, q + l);
            }
        }
    }
}

/// The least cost of an alignment whose sequence starts at pair `(a, b)`: closed contours go
/// once round to `(a + m, b + n)`, open ones (`a = b = 0`) to `(m - 1, n - 1)`.
fn brute_from(t: &CostTables, lambda: f64, c: usize, closed: bool, a: usize, b: usize) -> f64 {
    let (m, n) = (t.discard_source.len(), t.discard_target.len());
    let end = if closed {
        (a + m, b + n)
    } else {
        (m - 1, n - 1)
    };
    let mut s = Search {
        t,
        lambda,
        k_max: c + 1,
        m,
        n,
        end,
        named_s: vec![0; m],
        named_t: vec![0; n],
        named_pair: vec![0; m * n],
        best: f64::INFINITY,
    };
    let first = s.name(a, b);
    s.go(a, b, first);
    s.best
}

fn close(a: f64, b: f64) -> bool {
    (a.is_infinite() && b.is_infinite() && a.signum() == b.signum())
        || (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

/// The skip bound along the reported path: closed paths go once round, cyclically.
fn check_path(r: &Matching, m: usize, n: usize, c: usize, closed: bool, what: &str) {
    let k_max = c + 1;
    let steps = r.pairs.len();
    let reversed = matches!(r.alignment, Alignment::Open { reversed: true });
    if closed {
        let (mut sum_s, mut sum_t) = (0, 0);
        for w in 0..steps {
            let p = r.pairs[w];
            let q = r.pairs[(w + 1) % steps];
            let ds = (q.source + m - p.source) % m;
            let dt = (q.target + n - p.target) % n;
            assert!(
                ds <= k_max && dt <= k_max,
                "{what}: step {p:?} -> {q:?} too long"
            );
            sum_s += ds;
            sum_t += dt;
        }
        // Each wrapped step is the true step when m > C + 1; then the path goes once round.
        assert_eq!(sum_s % m, 0, "{what}");
        assert_eq!(sum_t % n, 0, "{what}");
        assert!(sum_s <= m && sum_t <= n, "{what}: more than one turn");
        if m > k_max {
            assert_eq!(sum_s, m, "{what}");
        }
        if n > k_max {
            assert_eq!(sum_t, n, "{what}");
        }
        let Alignment::Cyclic {
            source_start,
            target_start,
        } = r.alignment
        else {
            panic!("{what}: closed contours give a cyclic alignment");
        };
        assert!(source_start <= c.min(m - 1), "{what}");
        assert_eq!(
            (r.pairs[0].source, r.pairs[0].target),
            (source_start, target_start)
        );
    } else {
        let tt = |j: usize| if reversed { n - 1 - j } else { j };
        let first = r.pairs[0];
        let last = r.pairs[steps - 1];
        assert_eq!(
            (first.source, tt(first.target)),
            (0, 0),
            "{what}: ends must correspond"
        );
        assert_eq!((last.source, tt(last.target)), (m - 1, n - 1), "{what}");
        for w in r.pairs.windows(2) {
            let ds = w[1].source as isize - w[0].source as isize;
            let dt = tt(w[1].target) as isize - tt(w[0].target) as isize;
            assert!((0..=k_max as isize).contains(&ds), "{what}: {w:?}");
            assert!((0..=k_max as isize).contains(&dt), "{what}: {w:?}");
            assert!((ds, dt) != (0, 0), "{what}: {w:?}");
        }
    }
    // Discards: exactly the features no pair names, ascending.
    let ds: Vec<usize> = (0..m)
        .filter(|i| !r.pairs.iter().any(|p| p.source == *i))
        .collect();
    let dt: Vec<usize> = (0..n)
        .filter(|j| !r.pairs.iter().any(|p| p.target == *j))
        .collect();
    assert_eq!(r.discarded_source, ds, "{what}");
    assert_eq!(r.discarded_target, dt, "{what}");
    if c == 0 {
        assert!(
            ds.is_empty() && dt.is_empty(),
            "{what}: C = 0 discards nothing"
        );
    }
}

fn lambda_for(rng: &mut Lcg, flavour: Flavour, case: usize) -> f64 {
    match (flavour, case % 5) {
        (Flavour::Quantised, _) | (_, 0 | 1) => 1.0,
        (_, 2) => 0.0,
        _ => rng.range(0.2, 4.0),
    }
}

fn flavour_of(case: usize) -> Flavour {
    match case % 3 {
        0 => Flavour::Continuous,
        1 => Flavour::Quantised,
        _ => Flavour::Infinite,
    }
}

#[test]
fn closed_matches_exhaustive_search() {
    let mut rng = Lcg(0x5eed_c105);
    let mut checked = 0;
    let mut with_discards = 0;
    for case in 0..360 {
        let c = [0, 1, 2, 3][case % 4];
        let m = rng.below(1, 8);
        // Keep the search small: up to 7 features a side, 11 in all (10 with C = 3).
        let total = if c == 3 { 10 } else { 11 };
        let n = rng.below(1, (total + 1 - m).min(8));
        let flavour = flavour_of(case / 4);
        let t = random_tables(&mut rng, m, n, flavour);
        let lambda = lambda_for(&mut rng, flavour, case / 12);
        let what = format!("case {case}: closed {m}x{n}, C = {c}, λ = {lambda}, {flavour:?}");
        let matcher = SkipDp {
            max_skip: c,
            lambda,
        };
        let problem = MatchProblem {
            closed: true,
            forward: &t,
            reversed: None,
        };
        let r = matcher.match_features(&problem).unwrap();
        // Exhaustive: every start pair, every alignment from it.
        let per_start: Vec<Vec<f64>> = (0..m)
            .map(|a| {
                (0..n)
                    .map(|b| brute_from(&t, lambda, c, true, a, b))
                    .collect()
            })
            .collect();
        let best = per_start
            .iter()
            .flatten()
            .copied()
            .fold(f64::INFINITY, f64::min);
        assert!(
            close(r.cost, best),
            "{what}: DP {} vs exhaustive {best}",
            r.cost
        );
        // The reported pairs cost what the DP says.
        let pairs: Vec<(usize, usize)> = r.pairs.iter().map(|p| (p.source, p.target)).collect();
        assert!(close(alignment_cost(&t, lambda, &pairs), r.cost), "{what}");
        for p in &r.pairs {
            assert_eq!(p.cost, t.similarity.get(p.source, p.target), "{what}");
        }
        check_path(&r, m, n, c, true, &what);
        // Ties: the lowest optimal start (a <= C, then b) wins.
        let first = (0..=c.min(m - 1))
            .flat_map(|a| (0..n).map(move |b| (a, b)))
            .find(|&(a, b)| per_start[a][b] <= best + TIE)
            .unwrap();
        assert_eq!(
            r.alignment,
            Alignment::Cyclic {
                source_start: first.0,
                target_start: first.1
            },
            "{what}"
        );
        // Deterministic.
        assert_eq!(matcher.match_features(&problem).unwrap(), r, "{what}");
        checked += 1;
        with_discards +=
            usize::from(!r.discarded_source.is_empty() || !r.discarded_target.is_empty());
    }
    assert_eq!(checked, 360);
    // The sweep exercises discarding, not only one-to-one paths.
    assert!(with_discards > 50, "{with_discards}");
}

#[test]
fn open_matches_exhaustive_search() {
    let mut rng = Lcg(0x0be7_0be7);
    let mut reversed_wins = 0;
    for case in 0..360 {
        let c = [0, 1, 2, 3][case % 4];
        // Up to 7 features a side (6 with C = 3, to keep the search short).
        let most = if c == 3 { 7 } else { 8 };
        let m = rng.below(1, most);
        let n = rng.below(1, most);
        let flavour = flavour_of(case / 4);
        let fwd = random_tables(&mut rng, m, n, flavour);
        let rev = random_tables(&mut rng, m, n, flavour);
        let lambda = lambda_for(&mut rng, flavour, case / 12);
        let what = format!("case {case}: open {m}x{n}, C = {c}, λ = {lambda}, {flavour:?}");
        let matcher = SkipDp {
            max_skip: c,
            lambda,
        };
        let problem = MatchProblem {
            closed: false,
            forward: &fwd,
            reversed: Some(&rev),
        };
        let r = matcher.match_features(&problem).unwrap();
        let bf = brute_from(&fwd, lambda, c, false, 0, 0);
        let br = brute_from(&rev, lambda, c, false, 0, 0);
        let best = bf.min(br);
        assert!(
            close(r.cost, best),
            "{what}: DP {} vs exhaustive {bf} / {br}",
            r.cost
        );
        let reversed = matches!(r.alignment, Alignment::Open { reversed: true });
        // Ties go forward.
        assert_eq!(reversed, br < bf - TIE, "{what}: {bf} / {br}");
        let (tables, tt): (&CostTables, Box<dyn Fn(usize) -> usize>) = if reversed {
            (&rev, Box::new(move |j| n - 1 - j))
        } else {
            (&fwd, Box::new(|j| j))
        };
        let pairs: Vec<(usize, usize)> = r.pairs.iter().map(|p| (p.source, tt(p.target))).collect();
        assert!(
            close(alignment_cost(tables, lambda, &pairs), r.cost),
            "{what}"
        );
        for (p, q) in r.pairs.iter().zip(&pairs) {
            assert_eq!(p.cost, tables.similarity.get(q.0, q.1), "{what}");
        }
        check_path(&r, m, n, c, false, &what);
        assert_eq!(matcher.match_features(&problem).unwrap(), r, "{what}");
        reversed_wins += usize::from(reversed);
    }
    assert!(reversed_wins > 50, "{reversed_wins}");
}

/// The DP over starts `a <= C` equals the exhaustive optimum on instances where the best
/// alignment must discard: a source whose first features are expensive to match.
#[test]
fn late_source_start_found() {
    let mut rng = Lcg(77);
    for case in 0..40 {
        let c = 1 + case % 3;
        let (m, n) = (6, 4);
        let mut t = random_tables(&mut rng, m, n, Flavour::Continuous);
        // S_0 is cheap to discard and dear to match: the optimum starts elsewhere.
        t.discard_source[0] = 0.0;
        for j in 0..n {
            t.similarity.data[j] = 50.0;
        }
        let r = SkipDp {
            max_skip: c,
            lambda: 1.0,
        }
        .match_features(&MatchProblem {
            closed: true,
            forward: &t,
            reversed: None,
        })
        .unwrap();
        let best = (0..m)
            .flat_map(|a| (0..n).map(move |b| (a, b)))
            .map(|(a, b)| brute_from(&t, 1.0, c, true, a, b))
            .fold(f64::INFINITY, f64::min);
        assert!(close(r.cost, best), "case {case}: {} vs {best}", r.cost);
        assert!(r.discarded_source.contains(&0), "case {case}");
        assert!(matches!(
            r.alignment,
            Alignment::Cyclic {
                source_start: 1..,
                ..
            }
        ));
    }
}

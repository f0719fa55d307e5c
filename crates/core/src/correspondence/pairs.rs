//! One-to-one feature pairs: the cheapest pair of each feature kept.

use crate::stage::FeaturePair;

/// Resolves one-to-many pairs (paper §4): where a feature is paired several times, the pair
/// with the least cost stays (ties: the earlier one). Order is kept.
#[must_use]
pub fn one_to_one(pairs: &[FeaturePair]) -> Vec<FeaturePair> {
    fn keep_best(pairs: &[FeaturePair], key: fn(&FeaturePair) -> usize) -> Vec<FeaturePair> {
        let n = pairs.iter().map(key).max().map_or(0, |m| m + 1);
        let mut best: Vec<Option<usize>> = vec![None; n];
        for (k, p) in pairs.iter().enumerate() {
            match best[key(p)] {
                Some(b) if pairs[b].cost <= p.cost => {}
                _ => best[key(p)] = Some(k),
            }
        }
        pairs
            .iter()
            .enumerate()
            .filter(|(k, p)| best[key(p)] == Some(*k))
            .map(|(_, p)| *p)
            .collect()
    }
    let by_source = keep_best(pairs, |p| p.source);
    keep_best(&by_source, |p| p.target)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pair(source: usize, target: usize, cost: f64) -> FeaturePair {
        FeaturePair {
            source,
            target,
            cost,
        }
    }

    #[test]
    fn one_to_one_keeps_the_cheapest() {
        let pairs = [
            pair(0, 0, 0.5),
            pair(0, 1, 0.1),
            pair(1, 2, 0.3),
            pair(2, 2, 0.2),
        ];
        assert_eq!(one_to_one(&pairs), vec![pair(0, 1, 0.1), pair(2, 2, 0.2)]);
        // Ties: the earlier pair stays.
        let pairs = [pair(0, 0, 0.5), pair(0, 1, 0.5)];
        assert_eq!(one_to_one(&pairs), vec![pair(0, 0, 0.5)]);
    }
}

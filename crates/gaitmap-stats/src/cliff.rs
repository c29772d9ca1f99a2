//! Effect sizes of docs/experiment.md, "Statistics" between two samples: Cliff's delta
//! δ_ab = P(a > b) − P(a < b) on one measure, and the Pareto delta d_ab = P(a ≻ b) −
//! P(a ≺ b) on objective vectors. Point estimates only; stratification lives in `mod.rs`,
//! intervals in `bootstrap.rs`.

use std::cmp::Ordering;

/// Cliff's delta δ_ab = P(a > b) − P(a < b) over all |a|·|b| pairs, ties counting 0
/// (docs/experiment.md, "Statistics"), computed exactly in O((n + m) log(n + m)) by sorting
/// `b` and counting, for every value of `a`, the values of `b` below and above it by binary
/// search.
///
/// Returns 0 when either sample is empty. Values must not be NaN.
pub fn cliffs_delta(a: &[f64], b: &[f64]) -> f64 {
    if a.is_empty() || b.is_empty() {
        return 0.0;
    }
    let mut sorted = b.to_vec();
    sorted.sort_unstable_by(f64::total_cmp);
    let mut wins: i64 = 0;
    for &x in a {
        let below = sorted.partition_point(|&y| y < x);
        let not_above = sorted.partition_point(|&y| y <= x);
        let above = sorted.len() - not_above;
        wins += below as i64 - above as i64;
    }
    wins as f64 / (a.len() as f64 * b.len() as f64)
}

/// Pareto dominance between two objective vectors, all objectives maximised:
/// `Greater` when `x ≻ y` (≥ in all, > in at least one), `Less` when `y ≻ x`, `Equal` when
/// the vectors are equal or incomparable (docs/experiment.md, "Statistics").
pub fn pareto_compare(x: &[f64], y: &[f64]) -> Ordering {
    debug_assert_eq!(x.len(), y.len(), "objective vectors of one length");
    let mut better = false;
    let mut worse = false;
    for (xi, yi) in x.iter().zip(y) {
        better |= xi > yi;
        worse |= xi < yi;
    }
    match (better, worse) {
        (true, false) => Ordering::Greater,
        (false, true) => Ordering::Less,
        _ => Ordering::Equal,
    }
}

/// The sign of [`pareto_compare`] as −1, 0 or +1.
pub fn pareto_sign(x: &[f64], y: &[f64]) -> i32 {
    match pareto_compare(x, y) {
        Ordering::Greater => 1,
        Ordering::Less => -1,
        Ordering::Equal => 0,
    }
}

/// The Pareto delta d_ab = P(a ≻ b) − P(a ≺ b) over all pairs; equal or incomparable
/// pairs count 0 (docs/experiment.md, "Statistics", paper §"Pareto Domination"). O(n·m):
/// dominance does not rank a sample, so there is no sorting shortcut. Returns 0 when either
/// sample is empty.
pub fn pareto_delta<V: AsRef<[f64]>>(a: &[V], b: &[V]) -> f64 {
    if a.is_empty() || b.is_empty() {
        return 0.0;
    }
    let wins: i64 = a
        .iter()
        .map(|x| {
            b.iter()
                .map(|y| i64::from(pareto_sign(x.as_ref(), y.as_ref())))
                .sum::<i64>()
        })
        .sum();
    wins as f64 / (a.len() as f64 * b.len() as f64)
}

/// The stratified delta of docs/experiment.md, "Statistics": the groups' deltas averaged
/// with equal weight. Returns 0 for no groups.
pub fn stratified_mean(group_deltas: &[f64]) -> f64 {
    if group_deltas.is_empty() {
        0.0
    } else {
        group_deltas.iter().sum::<f64>() / group_deltas.len() as f64
    }
}

#[cfg(test)]
pub mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use proptest::prelude::*;

    /// The definition, pair by pair, O(n·m).
    pub fn cliffs_delta_by_pairs(a: &[f64], b: &[f64]) -> f64 {
        let mut wins = 0i64;
        for x in a {
            for y in b {
                wins += match x.partial_cmp(y).unwrap() {
                    Ordering::Greater => 1,
                    Ordering::Less => -1,
                    Ordering::Equal => 0,
                };
            }
        }
        wins as f64 / (a.len() * b.len()) as f64
    }

    #[test]
    fn worked_example_gives_minus_a_quarter() {
        // By hand, wins/losses of each a against b: 10: 0/5 ×2, 20: 1/4 ×3, 30: 2/3 ×3,
        // 40: 3/1, 50: 5/0 → 17 wins, 32 losses of 60 pairs → (17 − 32)/60 = −0.25.
        let a = [10.0, 10.0, 20.0, 20.0, 20.0, 30.0, 30.0, 30.0, 40.0, 50.0];
        let b = [10.0, 20.0, 30.0, 40.0, 40.0, 50.0];
        assert_abs_diff_eq!(cliffs_delta(&a, &b), -0.25, epsilon = 1e-12);
        assert_abs_diff_eq!(cliffs_delta(&b, &a), 0.25, epsilon = 1e-12);
    }

    #[test]
    fn separated_samples_give_plus_and_minus_one() {
        assert_eq!(cliffs_delta(&[3.0, 4.0], &[1.0, 2.0, 2.5]), 1.0);
        assert_eq!(cliffs_delta(&[1.0, 2.0, 2.5], &[3.0, 4.0]), -1.0);
        assert_eq!(cliffs_delta(&[2.0, 2.0], &[2.0]), 0.0);
        assert_eq!(cliffs_delta(&[], &[2.0]), 0.0);
    }

    proptest! {
        #[test]
        fn sorting_delta_equals_the_pairwise_definition_on_tie_heavy_samples(
            a in prop::collection::vec(0u8..5, 1..40),
            b in prop::collection::vec(0u8..5, 1..40),
        ) {
            let a: Vec<f64> = a.into_iter().map(|v| f64::from(v) * 0.5).collect();
            let b: Vec<f64> = b.into_iter().map(|v| f64::from(v) * 0.5).collect();
            let fast = cliffs_delta(&a, &b);
            prop_assert!((fast - cliffs_delta_by_pairs(&a, &b)).abs() < 1e-12);
            prop_assert!((fast + cliffs_delta(&b, &a)).abs() < 1e-12);
        }
    }

    #[test]
    fn pareto_dominance_needs_all_at_least_as_good_and_one_better() {
        use Ordering::*;
        assert_eq!(pareto_compare(&[2.0, 0.5], &[1.0, 0.5]), Greater);
        assert_eq!(pareto_compare(&[2.0, 0.6], &[1.0, 0.5]), Greater);
        assert_eq!(pareto_compare(&[1.0, 0.5], &[1.0, 0.6]), Less);
        assert_eq!(pareto_compare(&[1.0, 0.5], &[1.0, 0.5]), Equal);
        assert_eq!(pareto_compare(&[2.0, 0.4], &[1.0, 0.5]), Equal); // trade-off
    }

    #[test]
    fn pareto_delta_of_hand_worked_samples() {
        // a = {(2,2), (0,3)}, b = {(1,1), (1,4), (2,2)}:
        // (2,2) vs b: ≻(1,1), incomparable (1,4), equal (2,2)   → +1
        // (0,3) vs b: incomparable (1,1), ≺(1,4), incomparable  → −1
        // d_ab = (1 − 1)/6 = 0.
        let a = [[2.0, 2.0], [0.0, 3.0]];
        let b = [[1.0, 1.0], [1.0, 4.0], [2.0, 2.0]];
        assert_eq!(pareto_delta(&a, &b), 0.0);
        // a' = {(2,2), (3,5)}: (3,5) ≻ (1,1), (1,4), (2,2) → +3; total (1 + 3)/6.
        let a2 = [[2.0, 2.0], [3.0, 5.0]];
        assert_abs_diff_eq!(pareto_delta(&a2, &b), 4.0 / 6.0, epsilon = 1e-12);
        assert_abs_diff_eq!(pareto_delta(&b, &a2), -4.0 / 6.0, epsilon = 1e-12);
        // A trade-off front against itself shifted along it: all incomparable.
        let front = [[1.0, 4.0], [2.0, 3.0], [3.0, 2.0]];
        let shifted = [[1.5, 3.5], [2.5, 2.5]];
        assert_eq!(pareto_delta(&front, &shifted), 0.0);
        // Full domination.
        assert_eq!(pareto_delta(&[[5.0, 5.0]], &front), 1.0);
    }

    #[test]
    fn pareto_delta_in_one_dimension_is_cliffs_delta() {
        let a = [10.0, 10.0, 20.0, 20.0, 20.0, 30.0, 30.0, 30.0, 40.0, 50.0];
        let b = [10.0, 20.0, 30.0, 40.0, 40.0, 50.0];
        let a1: Vec<[f64; 1]> = a.iter().map(|&v| [v]).collect();
        let b1: Vec<[f64; 1]> = b.iter().map(|&v| [v]).collect();
        assert_abs_diff_eq!(pareto_delta(&a1, &b1), -0.25, epsilon = 1e-12);
    }

    #[test]
    fn groups_are_weighted_equally() {
        assert_abs_diff_eq!(stratified_mean(&[1.0, 0.0, -0.4]), 0.2, epsilon = 1e-15);
        assert_eq!(stratified_mean(&[]), 0.0);
    }
}

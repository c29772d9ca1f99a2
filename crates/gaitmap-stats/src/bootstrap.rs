//! The stratified percentile bootstrap of docs/experiment.md, "Statistics": resample the
//! runs of every group × arm cell with replacement, recompute the equally weighted group
//! average of each delta, and read intervals off the percentiles of the B replicates.
//! Seeded, and independent of the thread count: resample r always draws from its own
//! generator.
//!
//! A resample is represented by how often each run was drawn (its weight), so no values
//! are copied: each delta is prepared once per group as a *kernel* (ranks for Cliff's
//! delta, a dominance sign matrix for the Pareto delta) that evaluates weighted samples
//! without allocating. All kernels of one group share the same resample, so the measures
//! of one comparison are bootstrapped jointly.

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use rayon::prelude::*;

use super::cliff::pareto_sign;

/// Resamples per parallel work unit; only a scheduling grain, results do not depend on it.
const CHUNK: usize = 128;

/// One delta between the two arms of one group, prepared for weighted evaluation.
#[derive(Debug, Clone)]
enum Kernel {
    /// Cliff's delta: every run's rank among the distinct values of both arms.
    Ranked {
        rank_a: Vec<u32>,
        rank_b: Vec<u32>,
        levels: usize,
    },
    /// Pareto delta: sign of a_i vs b_j (+1 ≻, −1 ≺, 0 otherwise), row-major n_a × n_b.
    Dominance { signs: Vec<i32> },
}

/// The two arms (runs with value a and runs with value b) of one group, with one kernel
/// per measure. Arms must not be empty.
#[derive(Debug, Clone)]
pub struct GroupArms {
    n_a: usize,
    n_b: usize,
    kernels: Vec<Kernel>,
}

impl GroupArms {
    pub fn new(n_a: usize, n_b: usize) -> Self {
        assert!(n_a > 0 && n_b > 0, "a group needs runs in both arms");
        Self {
            n_a,
            n_b,
            kernels: Vec::new(),
        }
    }

    pub fn n_a(&self) -> usize {
        self.n_a
    }

    pub fn n_b(&self) -> usize {
        self.n_b
    }

    /// Adds a Cliff's delta on one scalar measure; `a[i]` belongs to run i of arm a.
    pub fn add_cliffs_delta(&mut self, a: &[f64], b: &[f64]) {
        assert_eq!((a.len(), b.len()), (self.n_a, self.n_b));
        let mut levels: Vec<f64> = a.iter().chain(b).copied().collect();
        levels.sort_unstable_by(f64::total_cmp);
        levels.dedup_by(|x, y| x == y);
        let rank = |v: &f64| levels.partition_point(|l| l < v) as u32;
        self.kernels.push(Kernel::Ranked {
            rank_a: a.iter().map(rank).collect(),
            rank_b: b.iter().map(rank).collect(),
            levels: levels.len(),
        });
    }

    /// Adds a Pareto delta on objective vectors (all maximised).
    pub fn add_pareto_delta<V: AsRef<[f64]>>(&mut self, a: &[V], b: &[V]) {
        assert_eq!((a.len(), b.len()), (self.n_a, self.n_b));
        let signs = a
            .iter()
            .flat_map(|x| b.iter().map(move |y| pareto_sign(x.as_ref(), y.as_ref())))
            .collect();
        self.kernels.push(Kernel::Dominance { signs });
    }

    pub fn measures(&self) -> usize {
        self.kernels.len()
    }

    /// Delta `k` of the weighted samples: run i of arm a counted `w_a[i]` times, run j of
    /// arm b `w_b[j]` times. `prefix` is scratch space, reused between calls.
    fn weighted_delta(&self, k: usize, w_a: &[i32], w_b: &[i32], prefix: &mut Vec<i32>) -> f64 {
        let total_a: i64 = w_a.iter().map(|&w| i64::from(w)).sum();
        let total_b: i64 = w_b.iter().map(|&w| i64::from(w)).sum();
        let wins: i64 = match &self.kernels[k] {
            Kernel::Ranked {
                rank_a,
                rank_b,
                levels,
            } => {
                // prefix[r] = weight of b's runs ranked below r.
                prefix.clear();
                prefix.resize(levels + 1, 0);
                for (&r, &w) in rank_b.iter().zip(w_b) {
                    prefix[r as usize + 1] += w;
                }
                for r in 1..=*levels {
                    prefix[r] += prefix[r - 1];
                }
                rank_a
                    .iter()
                    .zip(w_a)
                    .map(|(&r, &w)| {
                        let below = i64::from(prefix[r as usize]);
                        let above = total_b - i64::from(prefix[r as usize + 1]);
                        i64::from(w) * (below - above)
                    })
                    .sum()
            }
            Kernel::Dominance { signs } => signs
                .chunks_exact(self.n_b)
                .zip(w_a)
                .filter(|&(_, &w)| w != 0)
                .map(|(row, &w)| {
                    let dot: i32 = row.iter().zip(w_b).map(|(s, v)| s * v).sum();
                    i64::from(w) * i64::from(dot)
                })
                .sum(),
        };
        wins as f64 / (total_a as f64 * total_b as f64)
    }

    /// Delta `k` on the original runs (every weight 1): what the tests check the
    /// weighted computation against.
    #[cfg(test)]
    pub fn delta(&self, k: usize) -> f64 {
        let (w_a, w_b) = (vec![1; self.n_a], vec![1; self.n_b]);
        self.weighted_delta(k, &w_a, &w_b, &mut Vec::new())
    }
}

/// Percentile summary of a bootstrap distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower and upper bound of the central `confidence` interval.
    pub low: f64,
    pub high: f64,
    /// Central 50 %: the quartiles of the replicates.
    pub q25: f64,
    pub q75: f64,
}

impl Interval {
    /// Significant when the interval excludes 0 (docs/experiment.md, "Statistics").
    pub fn excludes_zero(&self) -> bool {
        self.low > 0.0 || self.high < 0.0
    }
}

/// The stratified bootstrap: `resamples` replicates of the equally weighted group average
/// of every measure. Returns one sorted distribution per measure.
pub fn stratified_bootstrap(groups: &[GroupArms], resamples: usize, seed: u64) -> Vec<Vec<f64>> {
    let measures = groups.first().map_or(0, GroupArms::measures);
    assert!(groups.iter().all(|g| g.measures() == measures));
    let max_a = groups.iter().map(GroupArms::n_a).max().unwrap_or(0);
    let max_b = groups.iter().map(GroupArms::n_b).max().unwrap_or(0);

    let chunks: Vec<Vec<f64>> = (0..resamples.div_ceil(CHUNK))
        .into_par_iter()
        .map(|chunk| {
            let range = chunk * CHUNK..((chunk + 1) * CHUNK).min(resamples);
            let mut out = Vec::with_capacity(range.len() * measures);
            let (mut w_a, mut w_b) = (vec![0i32; max_a], vec![0i32; max_b]);
            let mut prefix = Vec::new();
            let mut sums = vec![0.0; measures];
            for r in range {
                let mut rng = Pcg64::seed_from_u64(mix(seed, r as u64));
                sums.fill(0.0);
                for g in groups {
                    let (w_a, w_b) = (&mut w_a[..g.n_a], &mut w_b[..g.n_b]);
                    draw_counts(&mut rng, w_a);
                    draw_counts(&mut rng, w_b);
                    for (k, sum) in sums.iter_mut().enumerate() {
                        *sum += g.weighted_delta(k, w_a, w_b, &mut prefix);
                    }
                }
                out.extend(sums.iter().map(|s| s / groups.len() as f64));
            }
            out
        })
        .collect();

    let mut distributions = vec![Vec::with_capacity(resamples); measures];
    for replicate in chunks.concat().chunks_exact(measures.max(1)) {
        for (d, &v) in distributions.iter_mut().zip(replicate) {
            d.push(v);
        }
    }
    for d in &mut distributions {
        d.sort_unstable_by(f64::total_cmp);
    }
    distributions
}

/// Resampling with replacement as counts: `weights.len()` draws, uniformly.
fn draw_counts(rng: &mut Pcg64, weights: &mut [i32]) {
    weights.fill(0);
    let n = weights.len() as u32;
    for _ in 0..n {
        weights[rng.random_range(0..n) as usize] += 1;
    }
}

/// SplitMix64 finaliser over (seed, index): decorrelated per-resample seeds.
pub fn mix(seed: u64, index: u64) -> u64 {
    let mut z = seed
        ^ index
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(0x632B_E59B_D9B4_E019);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The p-quantile of a sorted sample, at position (B + 1)·p with linear interpolation
/// (Hyndman–Fan type 6), clamped to the extremes. With B = 9 999 the 0.5 % and 99.5 %
/// points are exactly the 50th and 9 950th order statistics.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    assert!(!sorted.is_empty());
    let h = (sorted.len() as f64 + 1.0) * p;
    if h <= 1.0 {
        return sorted[0];
    }
    if h >= sorted.len() as f64 {
        return sorted[sorted.len() - 1];
    }
    let lower = h.floor();
    let i = lower as usize - 1;
    sorted[i] + (h - lower) * (sorted[i + 1] - sorted[i])
}

/// The central `confidence` interval and the quartiles of a sorted bootstrap distribution.
pub fn percentile_interval(sorted: &[f64], confidence: f64) -> Interval {
    let tail = (1.0 - confidence) / 2.0;
    Interval {
        low: percentile(sorted, tail),
        high: percentile(sorted, 1.0 - tail),
        q25: percentile(sorted, 0.25),
        q75: percentile(sorted, 0.75),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cliff::{cliffs_delta, pareto_delta, stratified_mean};
    use approx::assert_abs_diff_eq;
    use proptest::prelude::*;

    fn expand<T: Copy>(values: &[T], weights: &[i32]) -> Vec<T> {
        values
            .iter()
            .zip(weights)
            .flat_map(|(&v, &w)| std::iter::repeat_n(v, w as usize))
            .collect()
    }

    proptest! {
        #[test]
        fn weighted_kernels_equal_the_deltas_of_the_expanded_resample(
            a in prop::collection::vec((0u8..4, 0u8..4, 0i32..3), 1..12),
            b in prop::collection::vec((0u8..4, 0u8..4, 0i32..3), 1..12),
        ) {
            let vec_of = |s: &[(u8, u8, i32)]| -> Vec<[f64; 2]> {
                s.iter().map(|&(p, c, _)| [f64::from(p), f64::from(c)]).collect()
            };
            let (va, vb) = (vec_of(&a), vec_of(&b));
            let (sa, sb): (Vec<f64>, Vec<f64>) =
                (va.iter().map(|v| v[0]).collect(), vb.iter().map(|v| v[0]).collect());
            let mut wa: Vec<i32> = a.iter().map(|t| t.2).collect();
            let mut wb: Vec<i32> = b.iter().map(|t| t.2).collect();
            wa[0] += 1; // at least one run drawn per arm
            wb[0] += 1;
            let mut g = GroupArms::new(a.len(), b.len());
            g.add_cliffs_delta(&sa, &sb);
            g.add_pareto_delta(&va, &vb);
            let mut scratch = Vec::new();
            let cliff = g.weighted_delta(0, &wa, &wb, &mut scratch);
            let pareto = g.weighted_delta(1, &wa, &wb, &mut scratch);
            prop_assert!((cliff - cliffs_delta(&expand(&sa, &wa), &expand(&sb, &wb))).abs() < 1e-12);
            prop_assert!((pareto - pareto_delta(&expand(&va, &wa), &expand(&vb, &wb))).abs() < 1e-12);
            prop_assert!((g.delta(0) - cliffs_delta(&sa, &sb)).abs() < 1e-12);
            prop_assert!((g.delta(1) - pareto_delta(&va, &vb)).abs() < 1e-12);
        }
    }

    fn group(a: &[f64], b: &[f64]) -> GroupArms {
        let mut g = GroupArms::new(a.len(), b.len());
        g.add_cliffs_delta(a, b);
        let va: Vec<[f64; 2]> = a.iter().map(|&v| [v, v]).collect();
        let vb: Vec<[f64; 2]> = b.iter().map(|&v| [v, v]).collect();
        g.add_pareto_delta(&va, &vb);
        g
    }

    #[test]
    fn complete_separation_gives_degenerate_intervals_at_plus_and_minus_one() {
        let groups = [
            group(&[5.0, 6.0, 7.0], &[1.0, 2.0]),
            group(&[0.5, 0.9], &[0.1, 0.2, 0.3, 0.4]),
        ];
        for d in stratified_bootstrap(&groups, 999, 7) {
            let i = percentile_interval(&d, 0.99);
            assert_eq!((i.low, i.high, i.q25, i.q75), (1.0, 1.0, 1.0, 1.0));
            assert!(i.excludes_zero());
        }
        let reversed = [group(&[1.0, 2.0], &[5.0, 6.0, 7.0])];
        for d in stratified_bootstrap(&reversed, 999, 7) {
            let i = percentile_interval(&d, 0.99);
            assert_eq!((i.low, i.high), (-1.0, -1.0));
        }
    }

    #[test]
    fn replicates_average_groups_with_equal_weight() {
        // Group 1 is always +1, group 2 (all ties) always 0, whatever the resample and the
        // group sizes: every replicate is exactly 0.5.
        let groups = [
            group(&[5.0; 10], &[1.0, 2.0]),
            group(&[3.0, 3.0], &[3.0; 7]),
        ];
        for d in stratified_bootstrap(&groups, 300, 1) {
            assert!(d.iter().all(|&v| v == 0.5));
        }
        assert_eq!(
            stratified_mean(&[groups[0].delta(0), groups[1].delta(0)]),
            0.5
        );
    }

    #[test]
    fn bootstrap_is_seeded_and_centred_on_the_estimate() {
        let a: Vec<f64> = (0..12).map(|i| f64::from(i) * 0.1 + 0.3).collect();
        let b: Vec<f64> = (0..12).map(|i| f64::from(i) * 0.1).collect();
        let groups = [group(&a, &b)];
        let d1 = stratified_bootstrap(&groups, 2000, 42);
        assert_eq!(d1, stratified_bootstrap(&groups, 2000, 42));
        assert_ne!(d1, stratified_bootstrap(&groups, 2000, 43));
        let estimate = cliffs_delta(&a, &b);
        let i = percentile_interval(&d1[0], 0.99);
        assert!(i.low < i.q25 && i.q25 < estimate && estimate < i.q75 && i.q75 < i.high);
        // Resampling 12 runs per arm leaves a wide, non-degenerate interval.
        assert!(i.low > -1.0 && i.high <= 1.0 && i.high - i.low > 0.1);
    }

    #[test]
    fn resample_weights_are_uniform_multinomial() {
        // Mean count per run is 1 and P(count = 0) → (1 − 1/n)^n ≈ 0.35 for n = 12.
        let mut rng = Pcg64::seed_from_u64(3);
        let mut w = vec![0; 12];
        let (mut zeros, mut total) = (0usize, 0i64);
        for _ in 0..20_000 {
            draw_counts(&mut rng, &mut w);
            total += w.iter().map(|&x| i64::from(x)).sum::<i64>();
            zeros += w.iter().filter(|&&x| x == 0).count();
        }
        assert_eq!(total, 20_000 * 12);
        let p0 = zeros as f64 / (20_000.0 * 12.0);
        assert_abs_diff_eq!(p0, (11.0f64 / 12.0).powi(12), epsilon = 0.005);
    }

    #[test]
    fn percentiles_follow_the_b_plus_one_rule() {
        let sorted: Vec<f64> = (1..=9999).map(f64::from).collect();
        assert_eq!(percentile(&sorted, 0.005), 50.0);
        assert_eq!(percentile(&sorted, 0.995), 9950.0);
        assert_eq!(percentile(&sorted, 0.25), 2500.0);
        assert_eq!(percentile(&sorted, 0.0), 1.0);
        assert_eq!(percentile(&sorted, 1.0), 9999.0);
        assert_abs_diff_eq!(percentile(&[0.0, 10.0, 20.0], 0.375), 5.0, epsilon = 1e-12);
    }
}

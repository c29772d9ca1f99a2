//! The paper's variation (docs/experiment.md, "MAP-Elites"): one parent, Gaussian noise
//! N(0, σ²) on all genes or on some (each with probability 1/k), bounded genes clamped
//! (hard) or reflected (soft). [`GaussianMutation`] also makes the initial population (the
//! neutral genome mutated, `map_elites.initial_mutation` at `initial_sigma`).

use rand::Rng;
use rand_distr::{Distribution, Normal};
use rand_pcg::Pcg64;

use super::genes::{apply_bounds, bounded_genes, each_gene};
use super::{Setup, Variation};
use crate::controller::Gene;
use crate::mutation::{MutationError, MutationOperator, SomeK};

pub(super) fn build(setup: &Setup) -> Result<Box<dyn Variation>, MutationError> {
    Ok(Box::new(GaussianMutation::new(
        setup.operator,
        setup.sigma,
        setup.some_k,
        setup.layout,
    )?))
}

impl Variation for GaussianMutation {
    fn vary(
        &self,
        parents: &[&[f64]],
        child: &mut Vec<f64>,
        rng: &mut Pcg64,
    ) -> Result<(), MutationError> {
        self.mutate(parents[0], child, rng)
    }
}

/// N(0, σ²), the noise of a mutation of size `sigma` (finite and > 0, or refused).
pub(crate) fn normal(sigma: f64) -> Result<Normal<f64>, MutationError> {
    if !(sigma.is_finite() && sigma > 0.0) {
        return Err(MutationError::BadSigma(sigma));
    }
    Normal::new(0.0, sigma).map_err(|_| MutationError::BadSigma(sigma))
}

/// One of the paper's four operators at one σ over one genome layout.
#[derive(Debug, Clone)]
pub struct GaussianMutation {
    operator: MutationOperator,
    sigma: f64,
    some_k: SomeK,
    normal: Normal<f64>,
    bounded: Vec<bool>,
}

impl GaussianMutation {
    /// `some_k` is the k of `some` (unused by `all`).
    pub fn new(
        operator: MutationOperator,
        sigma: f64,
        some_k: SomeK,
        layout: &[Gene],
    ) -> Result<GaussianMutation, MutationError> {
        Ok(GaussianMutation {
            operator,
            sigma,
            some_k,
            normal: normal(sigma)?,
            bounded: bounded_genes(layout),
        })
    }

    pub fn operator(&self) -> MutationOperator {
        self.operator
    }

    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// Writes a mutated copy of `parent` into `child` (resized, no allocation once it has
    /// the capacity). The random draws are made in gene order, so a seed fixes the child.
    pub(crate) fn mutate<R: Rng + ?Sized>(
        &self,
        parent: &[f64],
        child: &mut Vec<f64>,
        rng: &mut R,
    ) -> Result<(), MutationError> {
        self.mutate_with(&self.normal, parent, child, rng)
    }

    /// As [`GaussianMutation::mutate`], with the noise `normal` (another σ) in place of
    /// the operator's own.
    pub(crate) fn mutate_with<R: Rng + ?Sized>(
        &self,
        normal: &Normal<f64>,
        parent: &[f64],
        child: &mut Vec<f64>,
        rng: &mut R,
    ) -> Result<(), MutationError> {
        let k = self.bounded.len();
        if parent.len() != k {
            return Err(MutationError::WrongLength {
                expected: k,
                got: parent.len(),
            });
        }
        child.clear();
        child.extend_from_slice(parent);
        each_gene(
            self.operator.gene_choice(),
            k,
            self.some_k,
            rng,
            |i, rng| self.perturb(normal, child, i, rng),
        );
        Ok(())
    }

    fn perturb<R: Rng + ?Sized>(
        &self,
        normal: &Normal<f64>,
        genome: &mut [f64],
        i: usize,
        rng: &mut R,
    ) {
        let x = genome[i] + normal.sample(rng);
        genome[i] = if self.bounded[i] {
            apply_bounds(self.operator.bounds(), x)
        } else {
            x
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::{GeneKind, genome_layout, neutral_genome};
    use crate::morphology::robot;
    use crate::mutation::MutationOperator;
    use rand::SeedableRng;
    use rand_pcg::Pcg64;

    fn layout() -> Vec<Gene> {
        genome_layout(&robot("robot3").unwrap())
    }

    #[test]
    fn zero_sigma_is_rejected() {
        for s in [0.0, -0.1, f64::NAN] {
            assert!(
                GaussianMutation::new(MutationOperator::AllHard, s, SomeK::Genes, &layout())
                    .is_err()
            );
        }
    }

    /// Big σ pushes bounded genes out of range often; look at what each bound does.
    fn mutate_many(op: MutationOperator, sigma: f64, n: usize) -> Vec<(Vec<f64>, Vec<f64>)> {
        let layout = layout();
        let m = GaussianMutation::new(op, sigma, SomeK::Genes, &layout).unwrap();
        let mut rng = Pcg64::seed_from_u64(7);
        let mut parent = neutral_genome(&robot("robot3").unwrap());
        parent[0] = 0.25; // a phase
        let mut out = Vec::new();
        for _ in 0..n {
            let mut child = Vec::new();
            m.mutate(&parent, &mut child, &mut rng).unwrap();
            out.push((parent.clone(), child));
        }
        out
    }

    #[test]
    fn hard_clamps_and_leaves_periodic_genes_unbounded() {
        let layout = layout();
        let mut at_bound = 0;
        let mut unbounded_outside = 0;
        for (_, child) in mutate_many(MutationOperator::AllHard, 2.0, 200) {
            for (x, g) in child.iter().zip(&layout) {
                if g.kind.is_bounded() {
                    assert!((-1.0..=1.0).contains(x));
                    at_bound += usize::from(x.abs() == 1.0);
                } else {
                    unbounded_outside += usize::from(x.abs() > 1.0);
                }
            }
        }
        // P(|N(0, 2²)| > 1) ≈ 0.62: most bounded genes sit exactly on a bound.
        assert!(at_bound > 1000, "{at_bound}");
        assert!(unbounded_outside > 1000, "{unbounded_outside}");
    }

    #[test]
    fn soft_reflects_inside_without_piling_up_on_bounds() {
        let layout = layout();
        let mut at_bound = 0;
        let mut unbounded_outside = 0;
        for (_, child) in mutate_many(MutationOperator::AllSoft, 2.0, 200) {
            for (x, g) in child.iter().zip(&layout) {
                if g.kind.is_bounded() {
                    assert!((-1.0..=1.0).contains(x));
                    at_bound += usize::from(x.abs() == 1.0);
                } else {
                    unbounded_outside += usize::from(x.abs() > 1.0);
                }
            }
        }
        assert_eq!(at_bound, 0);
        assert!(unbounded_outside > 1000);
    }

    #[test]
    fn soft_reflection_matches_the_noise() {
        // Same seed, same draws: the soft child is the hard child's unclamped value folded.
        let layout = layout();
        let parent = vec![0.9; layout.len()];
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let soft =
            GaussianMutation::new(MutationOperator::AllSoft, 0.5, SomeK::Genes, &layout).unwrap();
        let hard =
            GaussianMutation::new(MutationOperator::AllHard, 0.5, SomeK::Genes, &layout).unwrap();
        soft.mutate(&parent, &mut a, &mut Pcg64::seed_from_u64(3))
            .unwrap();
        hard.mutate(&parent, &mut b, &mut Pcg64::seed_from_u64(3))
            .unwrap();
        for ((s, h), g) in a.iter().zip(&b).zip(&layout) {
            if !g.kind.is_bounded() {
                assert_eq!(s, h);
            } else if *h == 1.0 {
                assert!(*s < 1.0, "{s}");
            } else if *h == -1.0 {
                assert!(*s > -1.0, "{s}");
            } else {
                assert_eq!(s, h);
            }
        }
    }

    #[test]
    fn all_mutates_every_gene() {
        for (parent, child) in mutate_many(MutationOperator::AllSoft, 0.1, 50) {
            assert!(parent.iter().zip(&child).all(|(p, c)| p != c));
        }
    }

    #[test]
    fn some_mutates_about_one_gene_and_never_none() {
        let n = 4000;
        let k = layout().len();
        let mut total = 0usize;
        let mut exactly_one = 0usize;
        for (parent, child) in mutate_many(MutationOperator::SomeHard, 0.1, n) {
            let changed = parent.iter().zip(&child).filter(|(p, c)| p != c).count();
            assert!(changed >= 1);
            total += changed;
            exactly_one += usize::from(changed == 1);
        }
        // E[changed] = 1 + P(none) = 1 + (1 − 1/k)^k ≈ 1.36 for k = 24.
        let expected = 1.0 + (1.0 - 1.0 / k as f64).powi(k as i32);
        let mean = total as f64 / n as f64;
        assert!(
            (mean - expected).abs() < 0.05,
            "mean {mean}, want {expected}"
        );
        assert!(exactly_one as f64 / n as f64 > 0.6);
    }

    /// A fixed k picks each gene with probability 1/k whatever the genome's length:
    /// E[changed] = n/k + (1 − 1/k)^n (one gene when none was picked); k = 1 is every gene.
    #[test]
    fn a_fixed_k_mutates_n_over_k_genes() {
        let layout = layout();
        let n = layout.len();
        let parent = vec![0.1; n];
        for k in [1u32, 2, 4, 8] {
            let m =
                GaussianMutation::new(MutationOperator::SomeSoft, 0.1, SomeK::Fixed(k), &layout)
                    .unwrap();
            let mut rng = Pcg64::seed_from_u64(u64::from(k));
            let mut child = Vec::new();
            let trials = 4000;
            let mut total = 0usize;
            for _ in 0..trials {
                m.mutate(&parent, &mut child, &mut rng).unwrap();
                let changed = parent.iter().zip(&child).filter(|(p, c)| p != c).count();
                assert!(changed >= 1);
                total += changed;
            }
            let p = 1.0 / f64::from(k);
            let expected = n as f64 * p + (1.0 - p).powi(n as i32);
            let mean = total as f64 / f64::from(trials);
            assert!(
                (mean - expected).abs() < 0.03 * expected,
                "k {k}: mean {mean}, want {expected}"
            );
        }
        // "genes" is k = n: the same draws as a fixed k of the genome length.
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let genes =
            GaussianMutation::new(MutationOperator::SomeHard, 0.3, SomeK::Genes, &layout).unwrap();
        let fixed = GaussianMutation::new(
            MutationOperator::SomeHard,
            0.3,
            SomeK::Fixed(n as u32),
            &layout,
        )
        .unwrap();
        genes
            .mutate(&parent, &mut a, &mut Pcg64::seed_from_u64(5))
            .unwrap();
        fixed
            .mutate(&parent, &mut b, &mut Pcg64::seed_from_u64(5))
            .unwrap();
        assert_eq!(a, b);
        // k = 1 is `all`, draw for draw.
        let some = GaussianMutation::new(MutationOperator::SomeSoft, 0.3, SomeK::Fixed(1), &layout)
            .unwrap();
        let all =
            GaussianMutation::new(MutationOperator::AllSoft, 0.3, SomeK::Genes, &layout).unwrap();
        for seed in 0..20 {
            some.mutate(&parent, &mut a, &mut Pcg64::seed_from_u64(seed))
                .unwrap();
            all.mutate(&parent, &mut b, &mut Pcg64::seed_from_u64(seed))
                .unwrap();
            assert_eq!(a, b, "seed {seed}");
        }
    }

    #[test]
    fn gene_kinds_drive_the_bounds() {
        let layout = layout();
        let kinds: Vec<GeneKind> = layout.iter().map(|g| g.kind).collect();
        assert!(kinds.contains(&GeneKind::Phase) && kinds.contains(&GeneKind::V1));
        let m =
            GaussianMutation::new(MutationOperator::SomeHard, 1.0, SomeK::Genes, &layout).unwrap();
        let mut child = Vec::new();
        let e = m
            .mutate(&[0.0; 3], &mut child, &mut Pcg64::seed_from_u64(1))
            .unwrap_err();
        assert!(matches!(e, MutationError::WrongLength { .. }));
    }
}

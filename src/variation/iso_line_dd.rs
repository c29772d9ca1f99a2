//! Iso+LineDD (Vassiliades & Mouret, GECCO 2018, "Discovering the elite hypervolume by
//! leveraging interspecies correlation"): a child of two elites x and y,
//!
//!   x' = x + σ₁·N(0, I) + σ₂·(y − x)·N(0, 1),
//!
//! an isotropic Gaussian step plus a step along the line through both elites, whose
//! length scales with their distance (one N(0, 1) draw for all genes).
//!
//! - σ₁ is the run's σ, so the paper's σ sweep is a sweep of the isotropic part.
//!   Vassiliades & Mouret use σ₁ = 0.01 on genotypes in [0, 1]; ours span [−1, 1].
//! - σ₂ is `map_elites.line_sigma`, default 0.2: their value. It multiplies a difference
//!   of genomes, so it does not depend on the genes' scale.
//! - The paper's operator keeps its two halves: `all`/`some` chooses the genes that get
//!   the isotropic noise (every gene, or each with probability 1/k as in
//!   docs/experiment.md, "MAP-Elites"); the line step moves every gene, as the formula
//!   does. `hard`/`soft` puts the bounded genes (v0, v1) back into [−1, 1] after both steps
//!   (clamped or reflected).
//! - Draws: the line's N(0, 1) first, then the isotropic noise in gene order.

use rand_distr::{Distribution, Normal, StandardNormal};
use rand_pcg::Pcg64;

use super::gaussian::normal;
use super::genes::{apply_bounds, bounded_genes, each_gene};
use super::{Setup, Variation, check_lengths};
use crate::mutation::{MutationError, MutationOperator, SomeK};

/// Iso+LineDD for one run.
#[derive(Debug, Clone)]
pub struct IsoLineDd {
    operator: MutationOperator,
    some_k: SomeK,
    iso: Normal<f64>,
    line_sigma: f64,
    bounded: Vec<bool>,
}

pub(super) fn build(setup: &Setup) -> Result<Box<dyn Variation>, MutationError> {
    Ok(Box::new(IsoLineDd::new(setup)?))
}

impl IsoLineDd {
    pub fn new(setup: &Setup) -> Result<IsoLineDd, MutationError> {
        let iso = normal(setup.sigma)?;
        if !(setup.line_sigma.is_finite() && setup.line_sigma >= 0.0) {
            return Err(MutationError::BadSigma(setup.line_sigma));
        }
        Ok(IsoLineDd {
            operator: setup.operator,
            some_k: setup.some_k,
            iso,
            line_sigma: setup.line_sigma,
            bounded: bounded_genes(setup.layout),
        })
    }
}

impl Variation for IsoLineDd {
    fn parents(&self) -> usize {
        2
    }

    fn vary(
        &self,
        parents: &[&[f64]],
        child: &mut Vec<f64>,
        rng: &mut Pcg64,
    ) -> Result<(), MutationError> {
        check_lengths(self.bounded.len(), parents)?;
        let (x, y) = (parents[0], parents[1]);
        let n: f64 = StandardNormal.sample(rng);
        let line = self.line_sigma * n;
        child.clear();
        child.extend(x.iter().zip(y).map(|(xi, yi)| xi + line * (yi - xi)));
        each_gene(
            self.operator.gene_choice(),
            x.len(),
            self.some_k,
            rng,
            |i, rng| {
                child[i] += self.iso.sample(rng);
            },
        );
        let bounds = self.operator.bounds();
        for (gene, &bounded) in child.iter_mut().zip(&self.bounded) {
            if bounded {
                *gene = apply_bounds(bounds, *gene);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::genome_layout;
    use crate::morphology::robot;
    use rand::SeedableRng;

    fn operator(op: MutationOperator, sigma: f64, line_sigma: f64) -> IsoLineDd {
        let layout = genome_layout(&robot("robot3").unwrap());
        IsoLineDd::new(&Setup {
            operator: op,
            sigma,
            layout: &layout,
            line_sigma,
            some_k: crate::mutation::SomeK::Genes,
        })
        .unwrap()
    }

    /// Two genomes inside the bounds, far enough apart for a visible line step.
    fn elites(k: usize) -> (Vec<f64>, Vec<f64>) {
        let x = (0..k).map(|i| 0.3 * ((i as f64) * 0.7).sin()).collect();
        let y = (0..k).map(|i| -0.2 * ((i as f64) * 1.3).cos()).collect();
        (x, y)
    }

    /// The formula written out with the same draws in the same order: N(0, 1) for the
    /// line, then N(0, σ₁) per gene (all genes), then the hard bounds.
    #[test]
    fn a_child_is_x_plus_isotropic_noise_plus_a_scaled_step_along_y_minus_x() {
        let v = operator(MutationOperator::AllHard, 0.05, 0.2);
        let (x, y) = elites(v.bounded.len());
        for seed in 0..20 {
            let mut child = Vec::new();
            v.vary(&[&x, &y], &mut child, &mut Pcg64::seed_from_u64(seed))
                .unwrap();
            let mut rng = Pcg64::seed_from_u64(seed);
            let n: f64 = StandardNormal.sample(&mut rng);
            let iso = Normal::new(0.0, 0.05).unwrap();
            for i in 0..x.len() {
                let mut want = x[i] + 0.2 * (y[i] - x[i]) * n;
                want += iso.sample(&mut rng);
                if v.bounded[i] {
                    want = want.clamp(-1.0, 1.0);
                }
                approx::assert_abs_diff_eq!(child[i], want, epsilon = 1e-15);
            }
        }
    }

    /// With σ₁ → 0 the child lies on the line through x and y, at x + t·(y − x) with
    /// t ~ N(0, σ₂²): one t for every gene, its spread σ₂.
    #[test]
    fn without_isotropic_noise_the_child_lies_on_the_line_with_spread_sigma2() {
        let v = operator(MutationOperator::AllHard, 1e-12, 0.2);
        let (x, y) = elites(v.bounded.len());
        let mut rng = Pcg64::seed_from_u64(3);
        let mut ts = Vec::new();
        let mut child = Vec::new();
        for _ in 0..4000 {
            v.vary(&[&x, &y], &mut child, &mut rng).unwrap();
            let t: Vec<f64> = (0..x.len())
                .filter(|&i| (y[i] - x[i]).abs() > 0.1)
                .map(|i| (child[i] - x[i]) / (y[i] - x[i]))
                .collect();
            for w in t.windows(2) {
                approx::assert_abs_diff_eq!(w[0], w[1], epsilon = 1e-9);
            }
            ts.push(t[0]);
        }
        let mean = ts.iter().sum::<f64>() / ts.len() as f64;
        let sd = (ts.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / ts.len() as f64).sqrt();
        assert!(mean.abs() < 0.02, "mean {mean}");
        assert!((sd - 0.2).abs() < 0.01, "sd {sd}");
    }

    /// With x = y the line step vanishes: the child is x plus N(0, σ₁²) on every gene
    /// (all) or on about one gene in k (some), the rest of the genes untouched.
    #[test]
    fn equal_parents_get_the_isotropic_step_alone_on_the_selected_genes() {
        let (x, _) = elites(operator(MutationOperator::AllSoft, 0.1, 0.2).bounded.len());
        let k = x.len();
        let mut rng = Pcg64::seed_from_u64(9);
        let mut child = Vec::new();
        let all = operator(MutationOperator::AllSoft, 0.1, 0.2);
        let mut deltas = Vec::new();
        for _ in 0..2000 {
            all.vary(&[&x, &x], &mut child, &mut rng).unwrap();
            assert!(child.iter().zip(&x).all(|(c, xi)| c != xi));
            deltas.extend(child.iter().zip(&x).map(|(c, xi)| c - xi));
        }
        let sd = (deltas.iter().map(|d| d * d).sum::<f64>() / deltas.len() as f64).sqrt();
        assert!((sd - 0.1).abs() < 0.005, "sd {sd}");
        let some = operator(MutationOperator::SomeSoft, 0.1, 0.2);
        let mut changed = 0;
        for _ in 0..2000 {
            some.vary(&[&x, &x], &mut child, &mut rng).unwrap();
            let n = child.iter().zip(&x).filter(|(c, xi)| c != xi).count();
            assert!(n >= 1);
            changed += n;
        }
        let per_child = changed as f64 / 2000.0;
        // 1 − (1 − 1/k)^k of the time by chance, else exactly 1: about 1.37 genes for k ≫ 1.
        assert!((1.0..2.0).contains(&per_child), "{per_child} of {k} genes");
    }

    /// Bounded genes end inside [−1, 1] whatever the steps: clamped at the bound (hard)
    /// or reflected inside it (soft); the phases are never bounded.
    #[test]
    fn bounded_genes_are_clamped_or_reflected_after_both_steps() {
        for (op, hits_bound) in [
            (MutationOperator::AllHard, true),
            (MutationOperator::AllSoft, false),
        ] {
            let v = operator(op, 0.8, 3.0);
            let (x, y) = elites(v.bounded.len());
            let mut rng = Pcg64::seed_from_u64(5);
            let mut child = Vec::new();
            let mut at_bound = false;
            let mut outside = false;
            for _ in 0..500 {
                v.vary(&[&x, &y], &mut child, &mut rng).unwrap();
                for (c, &b) in child.iter().zip(&v.bounded) {
                    if b {
                        assert!((-1.0..=1.0).contains(c), "{op}: {c}");
                        at_bound |= c.abs() == 1.0;
                    } else {
                        outside |= c.abs() > 1.0;
                    }
                }
            }
            assert_eq!(at_bound, hits_bound, "{op}");
            assert!(outside, "{op}: unbounded genes stay unbounded");
        }
    }

    #[test]
    fn a_parent_of_the_wrong_length_is_an_error() {
        let v = operator(MutationOperator::AllHard, 0.1, 0.2);
        let (x, _) = elites(v.bounded.len());
        let short = vec![0.0; 3];
        let e = v
            .vary(&[&x, &short], &mut Vec::new(), &mut Pcg64::seed_from_u64(1))
            .unwrap_err();
        assert!(
            matches!(e, MutationError::WrongLength { got: 3, .. }),
            "{e}"
        );
    }
}

//! The four mutation operators of SPEC §5: gene selection (`all` or `some`) × bounds
//! (`hard` clamps, `soft` reflects) for the bounded genes v0/v1. Phases and d are never
//! bounded. This module only varies genomes; it neither evaluates nor selects parents.

use std::fmt;
use std::str::FromStr;

use rand::{Rng, RngExt};
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use crate::controller::Gene;

/// Which genes get noise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Selection {
    /// Every gene.
    All,
    /// Each gene with probability 1/k; one uniformly chosen gene when none was picked.
    Some,
}

impl Selection {
    /// The first half of an operator's name: `all` or `some`.
    pub fn name(self) -> &'static str {
        match self {
            Selection::All => "all",
            Selection::Some => "some",
        }
    }

    /// Calls `touch(i, rng)` for each of `k` genes that gets noise, in gene order: every
    /// gene (all), or each with probability 1/k and one uniformly chosen gene when none
    /// was (some). The choice draws from `rng` between the touches.
    pub(crate) fn each_gene<R: Rng + ?Sized>(
        self,
        k: usize,
        rng: &mut R,
        mut touch: impl FnMut(usize, &mut R),
    ) {
        match self {
            Selection::All => {
                for i in 0..k {
                    touch(i, rng);
                }
            }
            Selection::Some => {
                let p = 1.0 / k as f64;
                let mut any = false;
                for i in 0..k {
                    if rng.random_bool(p) {
                        touch(i, rng);
                        any = true;
                    }
                }
                if !any && k > 0 {
                    let i = rng.random_range(0..k);
                    touch(i, rng);
                }
            }
        }
    }
}

/// What happens to a bounded gene (v0, v1) pushed out of [−1, 1].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Bounds {
    /// Clamped to the nearest bound.
    Hard,
    /// Reflected back in (triangle fold).
    Soft,
}

impl Bounds {
    /// The second half of an operator's name: `hard` or `soft`.
    pub fn name(self) -> &'static str {
        match self {
            Bounds::Hard => "hard",
            Bounds::Soft => "soft",
        }
    }

    /// `x` put back into [−1, 1]: clamped (hard) or reflected (soft).
    pub(crate) fn apply(self, x: f64) -> f64 {
        match self {
            Bounds::Hard => clamp_unit(x),
            Bounds::Soft => reflect_unit(x),
        }
    }
}

/// N(0, σ²), the noise of a mutation of size `sigma` (finite and > 0, or refused).
pub(crate) fn gaussian(sigma: f64) -> Result<Normal<f64>, MutationError> {
    if !(sigma.is_finite() && sigma > 0.0) {
        return Err(MutationError::BadSigma(sigma));
    }
    Normal::new(0.0, sigma).map_err(|_| MutationError::BadSigma(sigma))
}

/// For each gene of `layout`, whether it is bounded to [−1, 1] (v0, v1).
pub(crate) fn bounded_genes(layout: &[Gene]) -> Vec<bool> {
    layout.iter().map(|g| g.kind.is_bounded()).collect()
}

/// A mutation operator, named `selection-bounds` as in the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MutationOperator {
    AllHard,
    AllSoft,
    SomeHard,
    SomeSoft,
}

impl MutationOperator {
    pub(crate) const ALL: [MutationOperator; 4] = [
        MutationOperator::AllHard,
        MutationOperator::AllSoft,
        MutationOperator::SomeHard,
        MutationOperator::SomeSoft,
    ];

    pub fn name(self) -> &'static str {
        match self {
            MutationOperator::AllHard => "all-hard",
            MutationOperator::AllSoft => "all-soft",
            MutationOperator::SomeHard => "some-hard",
            MutationOperator::SomeSoft => "some-soft",
        }
    }

    pub fn selection(self) -> Selection {
        match self {
            MutationOperator::AllHard | MutationOperator::AllSoft => Selection::All,
            MutationOperator::SomeHard | MutationOperator::SomeSoft => Selection::Some,
        }
    }

    pub fn bounds(self) -> Bounds {
        match self {
            MutationOperator::AllHard | MutationOperator::SomeHard => Bounds::Hard,
            MutationOperator::AllSoft | MutationOperator::SomeSoft => Bounds::Soft,
        }
    }
}

/// `--mutation` on the command line: clap lists the names and refuses any other.
impl clap::ValueEnum for MutationOperator {
    fn value_variants<'a>() -> &'a [Self] {
        &MutationOperator::ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.name()))
    }
}

impl fmt::Display for MutationOperator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MutationError {
    #[error("unknown mutation operator {0:?} (known: all-hard, all-soft, some-hard, some-soft)")]
    UnknownOperator(String),
    #[error("sigma must be a positive finite number, not {0}")]
    BadSigma(f64),
    #[error("a genome of length {got} does not fit this mutator (length {expected})")]
    WrongLength { expected: usize, got: usize },
    #[error("unknown variation operator {name:?} (known: {known})")]
    UnknownVariation { name: String, known: String },
    #[error("unknown parent selection {name:?} (known: {known})")]
    UnknownSelection { name: String, known: String },
}

impl FromStr for MutationOperator {
    type Err = MutationError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        MutationOperator::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| MutationError::UnknownOperator(s.to_string()))
    }
}

impl Serialize for MutationOperator {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for MutationOperator {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// Clamps into [−1, 1].
pub(crate) fn clamp_unit(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}

/// Reflects into [−1, 1] as often as needed (a triangle wave of period 4): 1.3 → 0.7,
/// −2.5 → 0.5, 3.2 → −1.2 → −0.8.
pub(crate) fn reflect_unit(x: f64) -> f64 {
    if (-1.0..=1.0).contains(&x) {
        // Inside already: untouched (the fold below would round the last bit).
        return x;
    }
    let y = (x + 1.0).rem_euclid(4.0);
    (if y > 2.0 { 4.0 - y } else { y }) - 1.0
}

/// One operator at one σ over one genome layout.
#[derive(Debug, Clone)]
pub struct Mutator {
    operator: MutationOperator,
    sigma: f64,
    normal: Normal<f64>,
    bounded: Vec<bool>,
}

impl Mutator {
    pub fn new(
        operator: MutationOperator,
        sigma: f64,
        layout: &[Gene],
    ) -> Result<Mutator, MutationError> {
        Ok(Mutator {
            operator,
            sigma,
            normal: gaussian(sigma)?,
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
        let k = self.bounded.len();
        if parent.len() != k {
            return Err(MutationError::WrongLength {
                expected: k,
                got: parent.len(),
            });
        }
        child.clear();
        child.extend_from_slice(parent);
        self.operator
            .selection()
            .each_gene(k, rng, |i, rng| self.perturb(child, i, rng));
        Ok(())
    }

    fn perturb<R: Rng + ?Sized>(&self, genome: &mut [f64], i: usize, rng: &mut R) {
        let x = genome[i] + self.normal.sample(rng);
        genome[i] = if self.bounded[i] {
            self.operator.bounds().apply(x)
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
    use approx::assert_abs_diff_eq;
    use rand::SeedableRng;
    use rand_pcg::Pcg64;

    fn layout() -> Vec<Gene> {
        genome_layout(&robot("robot3").unwrap())
    }

    #[test]
    fn names_round_trip() {
        for m in MutationOperator::ALL {
            assert_eq!(m.name().parse::<MutationOperator>().unwrap(), m);
            let parts = format!("{}-{}", m.selection().name(), m.bounds().name());
            assert_eq!(parts, m.name());
        }
        assert_eq!(
            "some-soft".parse::<MutationOperator>().unwrap().selection(),
            Selection::Some
        );
        assert!("all-hrad".parse::<MutationOperator>().is_err());
    }

    #[test]
    fn reflection_folds_like_a_triangle() {
        for (x, want) in [
            (0.3, 0.3),
            (1.0, 1.0),
            (-1.0, -1.0),
            (1.3, 0.7),
            (-1.3, -0.7),
            (2.5, -0.5),
            (-2.5, 0.5),
            (3.2, -0.8),
            (5.0, 1.0),
            (7.5, -0.5),
        ] {
            assert_abs_diff_eq!(reflect_unit(x), want, epsilon = 1e-12);
        }
    }

    #[test]
    fn zero_sigma_is_rejected() {
        for s in [0.0, -0.1, f64::NAN] {
            assert!(Mutator::new(MutationOperator::AllHard, s, &layout()).is_err());
        }
    }

    /// Big σ pushes bounded genes out of range often; look at what each bound does.
    fn mutate_many(op: MutationOperator, sigma: f64, n: usize) -> Vec<(Vec<f64>, Vec<f64>)> {
        let layout = layout();
        let m = Mutator::new(op, sigma, &layout).unwrap();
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
        let soft = Mutator::new(MutationOperator::AllSoft, 0.5, &layout).unwrap();
        let hard = Mutator::new(MutationOperator::AllHard, 0.5, &layout).unwrap();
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

    #[test]
    fn gene_kinds_drive_the_bounds() {
        let layout = layout();
        let kinds: Vec<GeneKind> = layout.iter().map(|g| g.kind).collect();
        assert!(kinds.contains(&GeneKind::Phase) && kinds.contains(&GeneKind::V1));
        let m = Mutator::new(MutationOperator::SomeHard, 1.0, &layout).unwrap();
        let mut child = Vec::new();
        let e = m
            .mutate(&[0.0; 3], &mut child, &mut Pcg64::seed_from_u64(1))
            .unwrap_err();
        assert!(matches!(e, MutationError::WrongLength { .. }));
    }
}

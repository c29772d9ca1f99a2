//! The four mutation operators of docs/experiment.md, "MAP-Elites": gene choice (`all`
//! or `some`) × bounds (`hard` clamps, `soft` reflects) for the bounded genes v0/v1. Phases
//! and d are never bounded. This module only varies genomes; it neither evaluates nor
//! selects parents.

use std::fmt;
use std::str::FromStr;

use rand::{Rng, RngExt};
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use crate::controller::Gene;

/// Which genes get noise: the first half of an operator's name. The statistics call it
/// `selection`, the paper's parameter (its Table III's "mutation types"); it has nothing
/// to do with the choice of parents ([`crate::selection`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GeneChoice {
    /// Every gene.
    All,
    /// Each gene with probability 1/k; one uniformly chosen gene when none was picked.
    Some,
}

impl GeneChoice {
    /// The first half of an operator's name: `all` or `some`.
    pub fn name(self) -> &'static str {
        match self {
            GeneChoice::All => "all",
            GeneChoice::Some => "some",
        }
    }

    /// Calls `touch(i, rng)` for each of `n` genes that gets noise, in gene order: every
    /// gene (all), or each with probability 1/k (`some_k` of `n`) and one uniformly
    /// chosen gene when none was (some). The choice draws from `rng` between the touches.
    pub(crate) fn each_gene<R: Rng + ?Sized>(
        self,
        n: usize,
        some_k: SomeK,
        rng: &mut R,
        mut touch: impl FnMut(usize, &mut R),
    ) {
        // k = 1 picks every gene: `all`, with its draws (no coin per gene).
        if self == GeneChoice::All || some_k.of(n) <= 1 {
            for i in 0..n {
                touch(i, rng);
            }
            return;
        }
        let p = 1.0 / some_k.of(n) as f64;
        let mut any = false;
        for i in 0..n {
            if rng.random_bool(p) {
                touch(i, rng);
                any = true;
            }
        }
        if !any && n > 0 {
            let i = rng.random_range(0..n);
            touch(i, rng);
        }
    }
}

/// The k of `some` (each gene mutated with probability 1/k), an open point of the paper
/// (docs/experiment.md, "The k of some"): the genome length, or one number for every
/// robot. Written `"genes"` or a whole number in a configuration (`map_elites.some_k`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum SomeK {
    /// k is the genome length: about one gene per mutation (the reading of earlier
    /// versions).
    #[default]
    Genes,
    /// k is this number (1 makes `some` mutate every gene, as `all` does).
    Fixed(u32),
}

impl SomeK {
    /// The largest fixed k: far beyond any genome, where `some` is "one gene".
    pub const MAX: u32 = 10_000;

    /// k for a genome of `n` genes.
    pub fn of(self, n: usize) -> usize {
        match self {
            SomeK::Genes => n,
            SomeK::Fixed(k) => k as usize,
        }
    }

    /// A fixed k, checked.
    pub fn fixed(k: i64) -> Result<SomeK, String> {
        match u32::try_from(k) {
            Ok(k @ 1..=SomeK::MAX) => Ok(SomeK::Fixed(k)),
            _ => Err(format!(
                "map_elites.some_k must be \"genes\" or a whole number from 1 to {}, not {k}",
                SomeK::MAX
            )),
        }
    }
}

impl fmt::Display for SomeK {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SomeK::Genes => f.write_str("genes"),
            SomeK::Fixed(k) => write!(f, "{k}"),
        }
    }
}

impl FromStr for SomeK {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        if s == "genes" {
            return Ok(SomeK::Genes);
        }
        match s.parse::<i64>() {
            Ok(k) => SomeK::fixed(k),
            Err(_) => Err(format!(
                "map_elites.some_k must be \"genes\" or a whole number from 1 to {}, not {s:?}",
                SomeK::MAX
            )),
        }
    }
}

impl Serialize for SomeK {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            SomeK::Genes => s.serialize_str("genes"),
            SomeK::Fixed(k) => s.serialize_u32(*k),
        }
    }
}

impl<'de> Deserialize<'de> for SomeK {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = SomeK;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(
                    f,
                    "map_elites.some_k: \"genes\" or a whole number from 1 to {}",
                    SomeK::MAX
                )
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<SomeK, E> {
                if v == "genes" {
                    Ok(SomeK::Genes)
                } else {
                    Err(E::custom(format!(
                        "map_elites.some_k must be \"genes\" or a whole number from 1 to {}, not {v:?}",
                        SomeK::MAX
                    )))
                }
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<SomeK, E> {
                SomeK::fixed(v).map_err(E::custom)
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<SomeK, E> {
                SomeK::fixed(i64::try_from(v).unwrap_or(i64::MAX)).map_err(E::custom)
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<SomeK, E> {
                Err(E::custom(format!(
                    "map_elites.some_k must be \"genes\" or a whole number from 1 to {}, not {v} (write whole numbers without a point)",
                    SomeK::MAX
                )))
            }
        }
        d.deserialize_any(Visitor)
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

/// A mutation operator, named `choice-bounds` (`all-hard`, …) as in the paper.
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

    pub fn gene_choice(self) -> GeneChoice {
        match self {
            MutationOperator::AllHard | MutationOperator::AllSoft => GeneChoice::All,
            MutationOperator::SomeHard | MutationOperator::SomeSoft => GeneChoice::Some,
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
    some_k: SomeK,
    normal: Normal<f64>,
    bounded: Vec<bool>,
}

impl Mutator {
    /// `some_k` is the k of `some` (unused by `all`).
    pub fn new(
        operator: MutationOperator,
        sigma: f64,
        some_k: SomeK,
        layout: &[Gene],
    ) -> Result<Mutator, MutationError> {
        Ok(Mutator {
            operator,
            sigma,
            some_k,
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
            .gene_choice()
            .each_gene(k, self.some_k, rng, |i, rng| self.perturb(child, i, rng));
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
            let parts = format!("{}-{}", m.gene_choice().name(), m.bounds().name());
            assert_eq!(parts, m.name());
        }
        assert_eq!(
            "some-soft"
                .parse::<MutationOperator>()
                .unwrap()
                .gene_choice(),
            GeneChoice::Some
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
            assert!(Mutator::new(MutationOperator::AllHard, s, SomeK::Genes, &layout()).is_err());
        }
    }

    /// Big σ pushes bounded genes out of range often; look at what each bound does.
    fn mutate_many(op: MutationOperator, sigma: f64, n: usize) -> Vec<(Vec<f64>, Vec<f64>)> {
        let layout = layout();
        let m = Mutator::new(op, sigma, SomeK::Genes, &layout).unwrap();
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
        let soft = Mutator::new(MutationOperator::AllSoft, 0.5, SomeK::Genes, &layout).unwrap();
        let hard = Mutator::new(MutationOperator::AllHard, 0.5, SomeK::Genes, &layout).unwrap();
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
                Mutator::new(MutationOperator::SomeSoft, 0.1, SomeK::Fixed(k), &layout).unwrap();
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
        let genes = Mutator::new(MutationOperator::SomeHard, 0.3, SomeK::Genes, &layout).unwrap();
        let fixed = Mutator::new(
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
        let some = Mutator::new(MutationOperator::SomeSoft, 0.3, SomeK::Fixed(1), &layout).unwrap();
        let all = Mutator::new(MutationOperator::AllSoft, 0.3, SomeK::Genes, &layout).unwrap();
        for seed in 0..20 {
            some.mutate(&parent, &mut a, &mut Pcg64::seed_from_u64(seed))
                .unwrap();
            all.mutate(&parent, &mut b, &mut Pcg64::seed_from_u64(seed))
                .unwrap();
            assert_eq!(a, b, "seed {seed}");
        }
    }

    #[test]
    fn some_k_reads_genes_or_a_whole_number_and_names_its_key() {
        #[derive(Debug, Deserialize)]
        struct T {
            #[allow(dead_code)]
            some_k: SomeK,
        }
        let read = |v: &str| toml::from_str::<T>(&format!("some_k = {v}")).map(|t| t.some_k);
        assert_eq!(read("\"genes\"").unwrap(), SomeK::Genes);
        assert_eq!(read("4").unwrap(), SomeK::Fixed(4));
        assert_eq!(read("10000").unwrap(), SomeK::Fixed(10_000));
        for bad in ["0", "-3", "2.5", "4.0", "10001", "\"gene\"", "true", "[4]"] {
            let e = read(bad).unwrap_err().to_string();
            assert!(e.contains("some_k"), "{bad}: {e}");
            assert!(e.contains("genes"), "{bad}: {e}");
        }
        assert_eq!("8".parse::<SomeK>().unwrap(), SomeK::Fixed(8));
        assert!("eight".parse::<SomeK>().is_err());
        assert_eq!(SomeK::Fixed(8).to_string(), "8");
        assert_eq!(
            toml::Value::try_from(SomeK::Genes).unwrap(),
            toml::Value::String("genes".into())
        );
    }

    #[test]
    fn gene_kinds_drive_the_bounds() {
        let layout = layout();
        let kinds: Vec<GeneKind> = layout.iter().map(|g| g.kind).collect();
        assert!(kinds.contains(&GeneKind::Phase) && kinds.contains(&GeneKind::V1));
        let m = Mutator::new(MutationOperator::SomeHard, 1.0, SomeK::Genes, &layout).unwrap();
        let mut child = Vec::new();
        let e = m
            .mutate(&[0.0; 3], &mut child, &mut Pcg64::seed_from_u64(1))
            .unwrap_err();
        assert!(matches!(e, MutationError::WrongLength { .. }));
    }
}

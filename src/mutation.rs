//! The paper's four mutation operators as a run names them (docs/experiment.md,
//! "MAP-Elites"): gene choice (`all` or `some`) × bounds (`hard` clamps, `soft` reflects the
//! bounded genes v0/v1 back into [−1, 1]), the k of `some`, and the errors of making a
//! child. These are names and settings: the code that makes children with them is the
//! variation operators' ([`crate::variation`]: the paper's Gaussian noise in
//! `variation/gaussian.rs`, what every operator shares in `variation/genes.rs`). This
//! module neither varies genomes, evaluates them, nor selects parents.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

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

#[cfg(test)]
mod tests {
    use super::*;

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
}

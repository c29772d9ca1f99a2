//! What the statistics compare: the swept parameters (SPEC §6), how each comparison is
//! stratified (the grouping table in [`crate::stats`]), and the measures (SPEC §5, §7).
//! Vocabulary only; nothing is computed here.

use super::{RunSummary, Value};
use crate::identity::RunSpec;

/// A parameter of the sweep whose values are compared (SPEC §6, §7). Deserialized by its
/// [`Parameter::name`], as `reference/paper.toml` names it.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Parameter {
    Resolution,
    Sigma,
    Selection,
    Bounds,
    Mutation,
}

impl Parameter {
    /// In the order of the tables.
    pub(crate) const ALL: [Parameter; 5] = [
        Parameter::Resolution,
        Parameter::Sigma,
        Parameter::Selection,
        Parameter::Bounds,
        Parameter::Mutation,
    ];

    /// The name in effects.csv (and the column of summary.csv it comes from).
    pub fn name(self) -> &'static str {
        match self {
            Parameter::Resolution => "resolution",
            Parameter::Sigma => "sigma",
            Parameter::Selection => "selection",
            Parameter::Bounds => "bounds",
            Parameter::Mutation => "mutation",
        }
    }

    /// The heading of its table, in the paper's words where it has them.
    pub(crate) fn title(self) -> &'static str {
        match self {
            Parameter::Resolution => "Map resolutions",
            Parameter::Sigma => "Mutation magnitudes σ",
            Parameter::Selection => "Mutation types: selection",
            Parameter::Bounds => "Mutation types: bounds",
            Parameter::Mutation => "Mutation operators",
        }
    }

    /// What the runs are grouped by besides the robot (see the module documentation).
    pub(crate) fn grouped_by(self) -> &'static [Parameter] {
        match self {
            Parameter::Resolution => &[Parameter::Sigma],
            Parameter::Sigma => &[Parameter::Resolution],
            // As the paper's Table III groups mutation types (footnote mr): the other half
            // of the operator is pooled.
            Parameter::Selection | Parameter::Bounds | Parameter::Mutation => {
                &[Parameter::Sigma, Parameter::Resolution]
            }
        }
    }

    /// The group description for the tables, e.g. `robot, sigma`.
    pub(crate) fn grouping(self) -> String {
        std::iter::once("robot")
            .chain(self.grouped_by().iter().map(|p| p.name()))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// This parameter's value in `run`, spelled as in summary.csv.
    pub fn value(self, run: &RunSummary) -> Value {
        match self {
            Parameter::Resolution => run.resolution.clone(),
            Parameter::Sigma => run.sigma.clone(),
            Parameter::Selection => Value::new(run.selection()),
            Parameter::Bounds => Value::new(run.bounds()),
            Parameter::Mutation => Value::new(run.mutation.name()),
        }
    }

    /// This parameter's value in the run `spec` identifies, spelled as in summary.csv.
    pub fn of_spec(self, spec: &RunSpec) -> Value {
        Value::new(match self {
            Parameter::Resolution => spec.resolution.to_string(),
            Parameter::Sigma => spec.sigma.to_string(),
            Parameter::Mutation => spec.mutation.name().to_string(),
            Parameter::Selection => spec.mutation.selection().name().to_string(),
            Parameter::Bounds => spec.mutation.bounds().name().to_string(),
        })
    }
}

/// What a comparison measures. Deserialized by its [`Measure::name`].
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Measure {
    /// Pareto delta d_ab over (precision, coverage), the paper's Table III.
    Pareto,
    /// Cliff's delta δ_ab on one final measure (SPEC §5).
    Precision,
    Coverage,
    Reliability,
    /// Mouret & Clune (2015): the mean over the run's filled cells of its elite's fitness
    /// divided by the best fitness any run of the robot and resolution found in that cell
    /// (not the paper's precision; [`super::normalised`]).
    #[serde(rename = "normalised_precision")]
    NormalisedPrecision,
    /// Mouret & Clune (2015): the same ratios summed and divided by the number of cells any
    /// run of the robot and resolution filled (not the paper's reliability).
    #[serde(rename = "global_reliability")]
    GlobalReliability,
}

impl Measure {
    /// The paper's measures, in the order of the tables.
    pub(crate) const ALL: [Measure; 4] = [
        Measure::Pareto,
        Measure::Precision,
        Measure::Coverage,
        Measure::Reliability,
    ];

    /// Mouret & Clune's normalised measures, analysed when every run has them.
    pub const NORMALISED: [Measure; 2] = [Measure::NormalisedPrecision, Measure::GlobalReliability];

    /// Every measure a table may have, in the order of the tables.
    pub(crate) const EVERY: [Measure; 6] = [
        Measure::Pareto,
        Measure::Precision,
        Measure::Coverage,
        Measure::Reliability,
        Measure::NormalisedPrecision,
        Measure::GlobalReliability,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Measure::Pareto => "pareto",
            Measure::Precision => "precision",
            Measure::Coverage => "coverage",
            Measure::Reliability => "reliability",
            Measure::NormalisedPrecision => "normalised_precision",
            Measure::GlobalReliability => "global_reliability",
        }
    }

    pub(super) fn scalar(self, run: &RunSummary) -> f64 {
        match self {
            Measure::Pareto => unreachable!("the Pareto delta is over a vector"),
            Measure::Precision => run.precision,
            Measure::Coverage => run.coverage,
            Measure::Reliability => run.reliability,
            Measure::NormalisedPrecision | Measure::GlobalReliability => {
                let n = run
                    .normalised
                    .expect("normalised measures are analysed only when every run has them");
                if self == Measure::NormalisedPrecision {
                    n.precision
                } else {
                    n.reliability
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_spelled_like_the_summary() {
        let spec = RunSpec {
            robot: "robot3".into(),
            robot_hash: String::new(),
            resolution: 7,
            sigma: 0.1,
            mutation: crate::mutation::MutationOperator::SomeSoft,
            run: 2,
            seed: 99,
        };
        assert_eq!(Parameter::Sigma.of_spec(&spec), 0.1f64.to_string());
        assert_eq!(Parameter::Selection.of_spec(&spec), "some");
        assert_eq!(Parameter::Bounds.of_spec(&spec), "soft");
        assert_eq!(Parameter::Resolution.of_spec(&spec), "7");
        assert_eq!(Parameter::Mutation.of_spec(&spec), "some-soft");
    }
}

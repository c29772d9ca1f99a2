//! What one analysis compares, for any table of runs: the factors (each with the columns
//! its comparisons are grouped by), the objectives with their directions, which of them
//! make the Pareto delta, and each run's values and scores. A gaitmap sweep is one such
//! study with the paper's groupings ([`Study::of_sweep`]); a table of another tool's runs
//! is another (`gaitmap analyze --table`). Only data; [`super::stratify`] compares.

use super::{Measure, Parameter, RunSummary, Value};

/// A factor whose values are compared inside groups of runs with equal values of
/// `grouped_by` (none: every run of a value against every run of the other).
#[derive(Debug, Clone, PartialEq)]
pub struct Factor {
    pub parameter: Parameter,
    pub grouped_by: Vec<Parameter>,
}

/// Whether larger or smaller scores of an objective are better.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    Maximise,
    Minimise,
}

impl Direction {
    /// The score as a number to maximise.
    pub fn oriented(self, score: f64) -> f64 {
        match self {
            Direction::Maximise => score,
            Direction::Minimise => -score,
        }
    }
}

/// One objective: a measure of every run and which way is better.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Objective {
    pub measure: Measure,
    pub direction: Direction,
}

/// One run: its value of every column and its score on every objective.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyRun {
    /// In the order of [`Study::columns`].
    pub values: Vec<Value>,
    /// In the order of [`Study::objectives`].
    pub scores: Vec<f64>,
}

/// Everything one analysis needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// The columns runs have values of: every factor and every grouping column.
    pub columns: Vec<Parameter>,
    /// The factors, in the order of the tables.
    pub factors: Vec<Factor>,
    /// Cliff's delta is computed on each, in this order, after the Pareto delta.
    pub objectives: Vec<Objective>,
    /// The objectives (indices) of the Pareto delta: at least two.
    pub pareto: Vec<usize>,
    pub runs: Vec<StudyRun>,
}

/// A sweep's objectives (precision, coverage, reliability, all maximised) and its
/// Pareto objectives (precision and coverage), as an analysis read back from a sweep's
/// `effects.csv` has them.
pub fn sweep_objectives() -> (Vec<Objective>, Vec<usize>) {
    let objectives = Measure::ALL[1..]
        .iter()
        .map(|&measure| Objective {
            measure,
            direction: Direction::Maximise,
        })
        .collect();
    (objectives, vec![0, 1])
}

impl Study {
    /// A gaitmap sweep's runs with the paper's factors, groupings and objectives:
    /// resolution, σ and the operator's halves and whole, grouped as in the paper; the
    /// Pareto delta over (precision, coverage); Cliff's delta on precision, coverage and
    /// reliability, and on Mouret & Clune's two when every run has them.
    ///
    /// A setting factor of the sweep (`[sweep.factors]`) follows the paper's, compared
    /// inside groups of equal robot, σ, resolution, operator and other setting factors;
    /// every paper factor's groups then hold its value equal too, so no comparison pools
    /// runs of different settings.
    pub fn of_sweep(runs: &[RunSummary]) -> Study {
        let settings: Vec<Parameter> = runs
            .iter()
            .flat_map(|r| r.factors.keys())
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .map(|k| Parameter::named(k))
            .collect();
        let columns: Vec<Parameter> = [Parameter::Robot]
            .into_iter()
            .chain(Parameter::ALL)
            .chain(settings.iter().copied())
            .collect();
        let mut factors: Vec<Factor> = Parameter::ALL
            .into_iter()
            .map(|p| Factor {
                parameter: p,
                grouped_by: p
                    .paper_grouping()
                    .iter()
                    .chain(&settings)
                    .copied()
                    .collect(),
            })
            .collect();
        for &s in &settings {
            factors.push(Factor {
                parameter: s,
                grouped_by: [
                    Parameter::Robot,
                    Parameter::Sigma,
                    Parameter::Resolution,
                    Parameter::Mutation,
                ]
                .into_iter()
                .chain(settings.iter().copied().filter(|&o| o != s))
                .collect(),
            });
        }
        let normalised = !runs.is_empty() && runs.iter().all(|r| r.normalised.is_some());
        let measures: &[Measure] = if normalised {
            &Measure::EVERY[1..]
        } else {
            &Measure::ALL[1..]
        };
        let objectives: Vec<Objective> = measures
            .iter()
            .map(|&measure| Objective {
                measure,
                direction: Direction::Maximise,
            })
            .collect();
        let runs = runs
            .iter()
            .map(|r| StudyRun {
                values: columns.iter().map(|c| c.value(r)).collect(),
                scores: measures.iter().map(|m| m.scalar(r)).collect(),
            })
            .collect();
        Study {
            columns,
            factors,
            objectives,
            // Precision and coverage.
            pareto: vec![0, 1],
            runs,
        }
    }

    /// The index of `parameter` among the columns.
    pub fn column(&self, parameter: Parameter) -> usize {
        self.columns
            .iter()
            .position(|&c| c == parameter)
            .expect("every factor and grouping is a column")
    }

    /// The measures of the tables, in their order: the Pareto delta, then each objective.
    pub fn measures(&self) -> Vec<Measure> {
        std::iter::once(Measure::Pareto)
            .chain(self.objectives.iter().map(|o| o.measure))
            .collect()
    }
}

//! The paper's published results as data: its setup (Table I), its Pareto effect sizes and
//! the orders printed beneath them (Table III), and robot3's final measures read off its
//! box-plot figure. They live in `reference/paper.toml`, embedded at build time, where every
//! value names its source in the paper's LaTeX; `reference/README.md` says how the figure
//! was read and how precise each kind of value is, and `reference/read_boxplots.py`
//! re-derives the figure entries from the LaTeX.
//!
//! This module only holds what the paper printed. It does not compare our results with it
//! (that belongs to the report), and it is not configuration: the experiment's defaults are
//! in `config` and docs/experiment.md, which settle what the paper leaves ambiguous (σ 0.01
//! in Table I against 0.05 in every result, the four operators behind the 240
//! combinations).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::stats::order::Significance;
use crate::stats::{Measure, Parameter};

const PAPER_TOML: &str = include_str!("../reference/paper.toml");

/// Everything in `reference/paper.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reference {
    pub paper: Paper,
    pub setup: Setup,
    pub table3_info: Table3Info,
    pub table3: Vec<TableCell>,
    pub order: Vec<Order>,
    pub robot3_axis: Vec<BoxplotAxis>,
    pub robot3_boxplot: Vec<BoxplotMedian>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Paper {
    pub title: String,
    pub authors: String,
    /// The LaTeX source the line numbers refer to, relative to the shared folder's parent.
    pub file: String,
}

/// Table I "Experiment setup", values as printed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Setup {
    pub simulator: String,
    /// The two numbers printed as "0.3 / 0.3"; the paper does not say which coefficients.
    pub friction: [f64; 2],
    pub friction_printed: String,
    pub timestep_s: f64,
    pub period_s: f64,
    pub pre_evaluation_periods: u32,
    pub evaluation_periods: u32,
    pub samples_per_period: u32,
    /// rad/s.
    pub turn_rate_extent: [f64; 2],
    /// m/s.
    pub forward_speed_extent: [f64; 2],
    pub performance_penalties: Vec<String>,
    pub initial_population: u32,
    pub initial_mutation: String,
    pub initial_sigma: f64,
    pub evaluations: u32,
    pub resolutions: Vec<u32>,
    /// As Table I prints them, 0.01 first; every result uses 0.05 instead.
    pub sigmas_printed: Vec<f64>,
    pub mutation_types: Vec<String>,
    pub robots: Vec<Robot>,
    pub combinations: u32,
    pub runs_per_combination: u32,
    pub source: String,
    /// The LaTeX line each value above is printed on.
    pub line: BTreeMap<String, u32>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    pub name: String,
    pub legs: u32,
    pub joints: u32,
    pub source: String,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Table3Info {
    pub caption: String,
    pub confidence: f64,
    pub printed_decimals: u32,
    pub source: String,
}

/// One cell of Table III: the Pareto delta d_ab of row value `a` against column value `b`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableCell {
    pub parameter: Parameter,
    /// Spelled as our summary.csv spells the value: "5", "0.05", "some".
    pub a: String,
    pub b: String,
    pub delta: f64,
    /// The printed ± of the 99 % interval.
    pub half_width: f64,
    /// Printed in bold, which the paper says means significant.
    pub bold: bool,
    /// Whether d ± half_width excludes 0, recorded to compare with `bold`.
    pub excludes_zero: bool,
    /// What the runs were grouped by: "robot" and [`Parameter::name`]s.
    pub grouping: Vec<String>,
    pub source: String,
}

/// A partial order printed beneath Table III.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Order {
    pub parameter: Parameter,
    /// In [`crate::stats::order::Notation::Unicode`].
    pub text: String,
    /// Character for character the LaTeX, `$…$` included.
    pub latex: String,
    pub source: String,
}

/// The linear map from a box-plot panel's TikZ y coordinate to its measure.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxplotAxis {
    pub measure: Measure,
    /// `[y_pt, value]` of each labelled tick.
    pub ticks: Vec<[f64; 2]>,
    pub intercept: f64,
    pub slope_per_pt: f64,
    /// The largest distance of a tick from the fitted line, pt.
    pub residual_pt: f64,
    pub reading_precision: f64,
    pub source: String,
}

/// One box of robot3's box plots: the final `measure` of the runs with `parameter` = `value`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxplotMedian {
    pub measure: Measure,
    pub parameter: Parameter,
    pub value: String,
    pub median: f64,
    pub q1: f64,
    pub q3: f64,
    pub whisker_low: f64,
    pub whisker_high: f64,
    /// ± on every reading of this box, from the coordinate rounding.
    pub reading_precision: f64,
    pub source: String,
}

/// The paper's results, from the embedded `reference/paper.toml`.
pub fn paper() -> Reference {
    // The file is part of the build and tested, so a parse failure is a bug here, not an
    // input error to report.
    toml::from_str(PAPER_TOML).expect("reference/paper.toml matches src/reference.rs")
}

impl Reference {
    pub(crate) fn table3_cells(&self, parameter: Parameter) -> impl Iterator<Item = &TableCell> {
        self.table3.iter().filter(move |c| c.parameter == parameter)
    }

    /// The values compared in `parameter`'s sub-table, in its order: the first column,
    /// then the rows (the table is a lower triangle).
    pub(crate) fn table3_values(&self, parameter: Parameter) -> Vec<&str> {
        let mut values: Vec<&str> = Vec::new();
        for cell in self.table3_cells(parameter) {
            for v in [cell.b.as_str(), cell.a.as_str()] {
                if !values.contains(&v) {
                    values.push(v);
                }
            }
        }
        values
    }

    /// The bold cells of `parameter`'s sub-table as the order code's input, indices into
    /// [`Reference::table3_values`]; the sign of d_ab says which value won.
    pub fn table3_significance(&self, parameter: Parameter) -> Significance {
        let values = self.table3_values(parameter);
        let index = |v: &str| {
            values
                .iter()
                .position(|&x| x == v)
                .expect("value of a cell")
        };
        let mut s = Significance::new(values.len());
        for cell in self.table3_cells(parameter).filter(|c| c.bold) {
            let (winner, loser) = if cell.delta > 0.0 {
                (&cell.a, &cell.b)
            } else {
                (&cell.b, &cell.a)
            };
            s.set_better(index(winner), index(loser));
        }
        s
    }

    /// The order printed beneath `parameter`'s sub-table, if one is.
    pub fn order(&self, parameter: Parameter) -> Option<&Order> {
        self.order.iter().find(|o| o.parameter == parameter)
    }

    pub fn boxplot(
        &self,
        measure: Measure,
        parameter: Parameter,
        value: &str,
    ) -> Option<&BoxplotMedian> {
        self.robot3_boxplot
            .iter()
            .find(|b| b.measure == measure && b.parameter == parameter && b.value == value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::order::{Notation, PartialOrder};

    /// The order derived from the bold cells of the paper's Table III, as transcribed in
    /// `reference/paper.toml` (whose tests check the transcription).
    fn paper_order(parameter: Parameter, notation: Notation) -> String {
        let paper = paper();
        let labels: Vec<String> = paper
            .table3_values(parameter)
            .into_iter()
            .map(String::from)
            .collect();
        PartialOrder::from_significance(&paper.table3_significance(parameter))
            .render(&labels, notation)
    }

    #[test]
    fn paper_table_iii_resolutions() {
        assert_eq!(
            paper_order(Parameter::Resolution, Notation::Unicode),
            "5 ≻ 7 ≻ 9"
        );
        assert_eq!(
            paper_order(Parameter::Resolution, Notation::Latex),
            "5 \\succ 7 \\succ 9"
        );
    }

    #[test]
    fn paper_table_iii_magnitudes() {
        assert_eq!(
            paper_order(Parameter::Sigma, Notation::Unicode),
            "0.4 ≻ {0.8, 0.2} ≻ 0.1 ≻ 0.05"
        );
        // Character for character the line printed beneath the paper's table.
        assert_eq!(
            format!("${}$", paper_order(Parameter::Sigma, Notation::Latex)),
            r"$0.4 \succ \left\lbrace 0.8, 0.2 \right\rbrace \succ 0.1 \succ 0.05$"
        );
    }

    #[test]
    fn paper_table_iii_mutation_types_print_no_order() {
        assert_eq!(paper_order(Parameter::Selection, Notation::Unicode), "");
    }

    const BOX_MEASURES: [Measure; 3] =
        [Measure::Coverage, Measure::Reliability, Measure::Precision];
    const TABLE_PARAMETERS: [Parameter; 3] = [
        Parameter::Resolution,
        Parameter::Selection,
        Parameter::Sigma,
    ];

    #[test]
    fn the_file_parses() {
        let r = paper();
        assert_eq!(
            r.paper.title,
            "Multi-objective Analysis of MAP-Elites Performance"
        );
        assert_eq!(r.table3_info.confidence, 0.99);
    }

    #[test]
    fn table_iii_holds_the_fourteen_printed_cells() {
        // The issue counted 13; the LaTeX has 3 + 1 + 10.
        let r = paper();
        assert_eq!(r.table3.len(), 14);
        assert!(
            r.table3
                .iter()
                .all(|c| TABLE_PARAMETERS.contains(&c.parameter))
        );
        assert_eq!(r.table3_values(Parameter::Resolution), ["5", "7", "9"]);
        assert_eq!(r.table3_values(Parameter::Selection), ["all", "some"]);
        assert_eq!(
            r.table3_values(Parameter::Sigma),
            ["0.05", "0.1", "0.2", "0.4", "0.8"]
        );
        // A full lower triangle: every pair exactly once, the later value as the row.
        for p in TABLE_PARAMETERS {
            let values = r.table3_values(p);
            let n = values.len();
            assert_eq!(r.table3_cells(p).count(), n * (n - 1) / 2, "{p:?}");
            for c in r.table3_cells(p) {
                let index = |x: &str| values.iter().position(|v| *v == x).unwrap();
                assert!(index(&c.a) > index(&c.b), "{p:?}: {} vs {}", c.a, c.b);
            }
        }
    }

    #[test]
    fn bold_is_the_interval_excluding_zero() {
        for c in &paper().table3 {
            assert!(c.half_width > 0.0);
            assert_eq!(
                c.excludes_zero,
                c.delta.abs() > c.half_width,
                "{} vs {}",
                c.a,
                c.b
            );
            // No exception in the paper: every bold cell's interval excludes 0 and no
            // other's does.
            assert_eq!(c.bold, c.excludes_zero, "{} vs {}", c.a, c.b);
            assert!(c.source.contains("Table III"));
        }
    }

    #[test]
    fn groupings_are_the_footnotes_and_our_stratification() {
        let r = paper();
        for p in TABLE_PARAMETERS {
            // Ours is exactly the paper's (selection pools hard and soft, as all vs some).
            let ours: Vec<&str> = p.paper_grouping().iter().map(|g| g.name()).collect();
            for c in r.table3_cells(p) {
                let mut theirs: Vec<&str> = c.grouping.iter().map(String::as_str).collect();
                theirs.sort_unstable();
                let mut ours = ours.clone();
                ours.sort_unstable();
                assert_eq!(theirs, ours, "{p:?}: {} vs {}", c.a, c.b);
            }
        }
    }

    #[test]
    fn printed_orders_are_what_the_order_code_derives() {
        let r = paper();
        for p in TABLE_PARAMETERS {
            let labels: Vec<String> = r.table3_values(p).into_iter().map(String::from).collect();
            let order = PartialOrder::from_significance(&r.table3_significance(p));
            let unicode = order.render(&labels, Notation::Unicode);
            match r.order(p) {
                Some(printed) => {
                    assert_eq!(unicode, printed.text, "{p:?}");
                    let latex = format!("${}$", order.render(&labels, Notation::Latex));
                    assert_eq!(latex, printed.latex, "{p:?}");
                }
                None => assert_eq!(unicode, "", "{p:?}: the paper prints no order"),
            }
        }
        assert!(
            r.order
                .iter()
                .all(|o| TABLE_PARAMETERS.contains(&o.parameter))
        );
    }

    #[test]
    fn every_setup_value_cites_its_line_in_table_i() {
        let setup = paper().setup;
        let table = toml::Table::try_from(&setup).unwrap();
        let values: Vec<&String> = table
            .keys()
            .filter(|k| !["source", "line", "robots"].contains(&k.as_str()))
            .collect();
        for key in &values {
            let line = setup
                .line
                .get(*key)
                .unwrap_or_else(|| panic!("{key} has no line"));
            assert!(
                (111..=156).contains(line),
                "{key}: l. {line} is outside Table I"
            );
        }
        assert_eq!(
            setup.line.len(),
            values.len(),
            "lines for values that are not there"
        );
        assert!(setup.robots.iter().all(|r| r.source.starts_with("Table I")));
    }

    #[test]
    fn the_240_combinations_need_four_mutation_operators() {
        // Table I lists two mutation types, yet 240 = 4 robots × 5 σ × 3 resolutions × 4:
        // the operators are all/some × hard/soft (docs/experiment.md, "MAP-Elites"), though
        // the paper only names "all-hard" and "some-soft" in passing.
        let s = paper().setup;
        let printed = s.robots.len() * s.sigmas_printed.len() * s.resolutions.len();
        assert_eq!(printed * s.mutation_types.len(), 120);
        assert_eq!(
            printed * s.mutation_types.len() * 2,
            s.combinations as usize
        );
    }

    #[test]
    fn the_results_use_sigma_0_05_where_table_i_prints_0_01() {
        let r = paper();
        let used: Vec<f64> = r
            .table3_values(Parameter::Sigma)
            .iter()
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(r.setup.sigmas_printed[0], 0.01);
        assert_eq!(used[0], 0.05);
        assert_eq!(used[1..], r.setup.sigmas_printed[1..]);
    }

    #[test]
    fn box_plot_has_every_value_for_every_measure() {
        let r = paper();
        let resolutions: Vec<String> = r.setup.resolutions.iter().map(u32::to_string).collect();
        assert_eq!(r.table3_values(Parameter::Resolution), resolutions);
        assert_eq!(
            r.table3_values(Parameter::Selection),
            r.setup.mutation_types
        );
        // The figure's boxes are the values Table III compares: 5 σ, 3 resolutions, and all
        // vs some (not the four operators).
        for m in BOX_MEASURES {
            for p in TABLE_PARAMETERS {
                let shown: Vec<&str> = r
                    .robot3_boxplot
                    .iter()
                    .filter(|b| b.measure == m && b.parameter == p)
                    .map(|b| b.value.as_str())
                    .collect();
                assert_eq!(shown, r.table3_values(p), "{m:?} {p:?}");
            }
        }
        assert_eq!(r.robot3_boxplot.len(), 3 * (5 + 3 + 2));
        assert_eq!(r.robot3_axis.len(), 3);
    }

    #[test]
    fn box_plot_readings_are_ordered_and_in_range() {
        let r = paper();
        for b in &r.robot3_boxplot {
            let what = format!("{:?} {:?}={}", b.measure, b.parameter, b.value);
            assert!(
                b.reading_precision > 0.0 && b.reading_precision < 0.01,
                "{what}"
            );
            assert!(
                b.whisker_low <= b.q1
                    && b.q1 <= b.median
                    && b.median <= b.q3
                    && b.q3 <= b.whisker_high,
                "{what}"
            );
            match b.measure {
                Measure::Coverage => {
                    assert!(0.0 <= b.whisker_low && b.whisker_high <= 1.0, "{what}");
                }
                Measure::Reliability => assert!(0.0 <= b.whisker_low, "{what}"),
                // Fitness is unbounded above (f = −5 log10 Penalty), but a mean of 20 would
                // need a penalty of 1e-4 everywhere: beyond that the axis map is wrong.
                Measure::Precision => {
                    assert!(0.0 < b.whisker_low && b.whisker_high < 20.0, "{what}");
                }
                Measure::Pareto
                | Measure::NormalisedPrecision
                | Measure::GlobalReliability
                | Measure::Objective(_) => {
                    panic!("{what}: the figure has only the paper's three measures")
                }
            }
            assert!(
                b.source.contains("fig:boxes") && b.source.contains(" pt"),
                "{what}"
            );
        }
    }

    #[test]
    fn reliability_lies_between_precision_times_the_extreme_coverages() {
        // G = P·C for every run, so each quantile of G lies between the same quantile of P
        // times the smallest and the largest C of the box. Whiskers are the runs' extremes
        // (no outliers are drawn; see reference/README.md), so they bound C.
        let r = paper();
        for b in r
            .robot3_boxplot
            .iter()
            .filter(|b| b.measure == Measure::Reliability)
        {
            let get = |m| r.boxplot(m, b.parameter, &b.value).unwrap();
            let (p, c) = (get(Measure::Precision), get(Measure::Coverage));
            let slack = b.reading_precision + 10.0 * (p.reading_precision + c.reading_precision);
            for (g, pq) in [(b.q1, p.q1), (b.median, p.median), (b.q3, p.q3)] {
                assert!(
                    c.whisker_low * pq - slack <= g,
                    "{:?}={}",
                    b.parameter,
                    b.value
                );
                assert!(
                    g <= c.whisker_high * pq + slack,
                    "{:?}={}",
                    b.parameter,
                    b.value
                );
            }
        }
    }

    #[test]
    fn coverage_whiskers_are_fractions_of_filled_cells() {
        // A whisker end is one run's coverage n / r². Landing on that lattice within the
        // stated precision checks the axis map and the precision at once.
        let r = paper();
        for b in r
            .robot3_boxplot
            .iter()
            .filter(|b| b.measure == Measure::Coverage)
        {
            let cells: Vec<u32> = match b.parameter {
                Parameter::Resolution => vec![b.value.parse::<u32>().unwrap().pow(2)],
                _ => r.setup.resolutions.iter().map(|r| r * r).collect(),
            };
            for end in [b.whisker_low, b.whisker_high] {
                let off = cells
                    .iter()
                    .map(|&n| {
                        let n = f64::from(n);
                        ((end * n).round() / n - end).abs()
                    })
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    off <= b.reading_precision,
                    "{:?}={}: {end} is {off} off n/r²",
                    b.parameter,
                    b.value
                );
            }
        }
    }

    #[test]
    fn axis_maps_fit_their_ticks() {
        for axis in &paper().robot3_axis {
            assert!(axis.ticks.len() >= 2);
            // Least squares of value on y, recomputed.
            let n = axis.ticks.len() as f64;
            let ym = axis.ticks.iter().map(|t| t[0]).sum::<f64>() / n;
            let vm = axis.ticks.iter().map(|t| t[1]).sum::<f64>() / n;
            let syy: f64 = axis.ticks.iter().map(|t| (t[0] - ym).powi(2)).sum();
            let slope = axis
                .ticks
                .iter()
                .map(|t| (t[0] - ym) * (t[1] - vm))
                .sum::<f64>()
                / syy;
            let intercept = vm - slope * ym;
            assert!(
                (slope - axis.slope_per_pt).abs() < 1e-7,
                "{:?}",
                axis.measure
            );
            assert!(
                (intercept - axis.intercept).abs() < 1e-6,
                "{:?}",
                axis.measure
            );
            // Coordinates are printed to 0.01 pt, so a tick off the line by more than that
            // would mean a misread label.
            for t in &axis.ticks {
                let off_pt = ((intercept + slope * t[0] - t[1]) / slope).abs();
                assert!(
                    off_pt <= axis.residual_pt + 1e-4 && off_pt <= 0.01,
                    "{:?}",
                    axis.measure
                );
            }
        }
    }
}

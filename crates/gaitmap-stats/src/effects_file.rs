//! Reading `effects.csv` (written by [`crate::render_csv`], one
//! [`EffectRow`] per comparison) back into an [`Analysis`], with the partial orders
//! derived from its significant pairs as the analysis derives them.

use std::path::Path;

use super::order::{PartialOrder, Significance};
use super::table::EffectRow;
use super::{
    Analysis, AnalyzeOptions, Comparison, EffectTable, Measure, Parameter, StatsError, sort_values,
};

/// What one table of `effects.csv` is of: its measure, factor and grouping.
type TableKey = (Measure, Parameter, Vec<Parameter>);

/// Parses `path`; `runs` is the number of runs in the summary it was made from.
pub fn read_effects(path: &Path, runs: usize) -> Result<Analysis, StatsError> {
    let file = std::fs::File::open(path).map_err(|source| StatsError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_effects(file, path, runs)
}

/// [`read_effects`] of CSV text from `input`; `path` only names the source in errors.
pub fn parse_effects<R: std::io::Read>(
    input: R,
    path: &Path,
    runs: usize,
) -> Result<Analysis, StatsError> {
    let csv_error = |source| StatsError::Csv {
        path: path.to_path_buf(),
        source,
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(input);
    let headers = reader.headers().map_err(csv_error)?.clone();
    if let Some(message) = crate::columns::missing_columns::<EffectRow>(&headers) {
        return Err(StatsError::Invalid {
            path: path.to_path_buf(),
            what: "effects.csv",
            message,
        });
    }
    let mut options = AnalyzeOptions::default();
    // In the file's order: measure by measure, factors in their table order.
    let mut tables: Vec<(TableKey, Vec<Comparison>)> = Vec::new();
    for record in reader.records() {
        let record = record.map_err(csv_error)?;
        let row: EffectRow =
            record
                .deserialize(Some(&headers))
                .map_err(|e| StatsError::Invalid {
                    path: path.to_path_buf(),
                    what: "effects.csv",
                    message: crate::columns::row_error(&e, &headers, &record),
                })?;
        options.confidence = row.confidence;
        options.resamples = row.resamples;
        options.min_runs_per_arm = row.min_runs_per_arm;
        let key = (row.measure, row.parameter, row.grouping());
        match tables.iter_mut().find(|(k, _)| *k == key) {
            Some((_, comparisons)) => comparisons.push(row.comparison()),
            None => tables.push((key, vec![row.comparison()])),
        }
    }

    // Tables measure by measure, parameters in their table order, as stats writes them.
    let tables = tables
        .into_iter()
        .map(|(key, comparisons)| effect_table(key, comparisons))
        .collect();
    let (objectives, pareto) = super::study::sweep_objectives();
    Ok(Analysis {
        objectives,
        pareto,
        options,
        runs,
        tables,
        single_values: Vec::new(),
    })
}

/// The table of one measure and parameter from its comparisons as the file lists them,
/// with its values in order and the partial order its significant comparisons imply.
fn effect_table(
    (measure, parameter, grouped_by): TableKey,
    comparisons: Vec<Comparison>,
) -> EffectTable {
    let mut values: Vec<String> = comparisons
        .iter()
        .flat_map(|c| [c.a.clone(), c.b.clone()])
        .collect();
    sort_values(&mut values);
    values.dedup();
    let index = |v: &str| values.iter().position(|x| x == v).expect("a value");
    let mut s = Significance::new(values.len());
    for c in comparisons.iter().filter(|c| c.significant) {
        let (ia, ib) = (index(&c.a), index(&c.b));
        if c.interval.low > 0.0 {
            s.set_better(ia, ib);
        } else {
            s.set_better(ib, ia);
        }
    }
    EffectTable {
        parameter,
        grouped_by,
        measure,
        values,
        comparisons,
        order: PartialOrder::from_significance(&s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{RunSummary, analyze, render_csv};

    #[test]
    fn effects_csv_reads_back_as_the_analysis_that_wrote_it() {
        let mut runs = Vec::new();
        for i in 0..36u32 {
            let x = f64::from(i);
            let (resolution, sigma) =
                ([5u32, 7, 9][i as usize % 3], ["0.1", "0.4"][i as usize % 2]);
            runs.push(RunSummary {
                robot: ["robot2", "robot3"][i as usize % 4 / 2].into(),
                resolution: crate::Value::new(resolution.to_string()),
                sigma: crate::Value::new(sigma),
                mutation: ["all-hard", "some-soft"][i as usize / 18].parse().unwrap(),
                precision: 3.0 - f64::from(resolution) * 0.2 + (x * 0.7).sin() * 0.1,
                coverage: 0.3 + (x * 1.3).cos() * 0.1,
                reliability: 0.0,
                normalised: None,
                factors: Default::default(),
            });
        }
        let options = AnalyzeOptions {
            resamples: 199,
            ..AnalyzeOptions::default()
        };
        let analysis = analyze(&runs, &options).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("effects.csv");
        std::fs::write(&path, render_csv(&analysis)).unwrap();
        let back = read_effects(&path, runs.len()).unwrap();
        assert_eq!(back.runs, analysis.runs);
        assert_eq!(back.options.resamples, 199);
        // Tables without any comparison would have no rows to read back; here every
        // parameter has two values (selection and bounds too: all-hard against some-soft).
        let compared: Vec<_> = analysis
            .tables
            .iter()
            .filter(|t| !t.comparisons.is_empty())
            .collect();
        assert_eq!(back.tables.len(), compared.len());
        assert_eq!(compared.len(), 4 * 5);
        for t in compared {
            let b = back.table(t.parameter, t.measure).unwrap();
            assert_eq!(b.values, t.values);
            assert_eq!(b.comparisons, t.comparisons);
            assert_eq!(b.order, t.order);
        }
    }

    #[test]
    fn a_bad_row_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("effects.csv");
        std::fs::write(
            &path,
            "parameter,a,b,measure,delta,ci_low,ci_high,q25,q75,significant,groups,n_a,n_b,\
             grouped_by,confidence,resamples\n\
             resolution,7,5,pareto,oops,0,0,0,0,false,1,1,1,robot+sigma,0.99,999\n",
        )
        .unwrap();
        let e = read_effects(&path, 2).unwrap_err().to_string();
        assert!(e.contains("line 2: delta `oops`"), "{e}");
    }
}

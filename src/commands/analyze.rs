//! `gaitmap analyze DIR`: effect-size tables from a sweep's `summary.csv`
//! (docs/experiment.md, "Statistics"), or `gaitmap analyze --table FILE.csv`: the same
//! tables from any tool's table of runs. A thin wrapper over
//! [`gaitmap::stats`](crate::stats).

use std::path::PathBuf;

use crate::stats::runs_table::{StudyFile, StudySpec};
use crate::stats::runs_traces;
use crate::stats::{self, AnalyzeOptions};

/// Reads DIR/summary.csv, writes DIR/effects.csv, DIR/effects.md and DIR/effects.tex, and
/// prints the Markdown tables. With --table: a table of runs of any tool instead.
#[derive(Debug, clap::Args)]
#[command(group = clap::ArgGroup::new("table_input").args(["table", "study"]).multiple(true))]
#[command(after_help = "Examples:\n  \
    gaitmap analyze runs/paper\n  \
    gaitmap analyze --table runs.csv --objectives qd:max,cost:min \\\n      \
    --factor lr:task --factor algo:task+lr --out effects/   # any tool's runs\n  \
    gaitmap analyze --study study.toml --out effects/        # the same from a file\n  \
    gaitmap analyze --study study.toml --traces traces.csv --at 1000,5000,final\n  \
    gaitmap analyze runs/paper --resamples 999 --seed 7      # quick look\n  \
    gaitmap analyze runs/paper --confidence 0.95\n  \
    gaitmap analyze runs/paper --at 350,1250,5000,final     # the tables after each budget\n  \
    gaitmap analyze runs/paper --normalised                 # + Mouret & Clune's measures")]
pub struct Args {
    /// Sweep folder holding summary.csv, e.g. runs/paper; the tables are written there too
    #[arg(required_unless_present_any = ["table", "study"], conflicts_with_all = ["table", "study"])]
    pub dir: Option<PathBuf>,

    /// A table of runs from any tool (CSV, one row per run) to analyse instead of a sweep,
    /// with --objectives and --factor (or --study)
    #[arg(long, value_name = "FILE.csv")]
    pub table: Option<PathBuf>,

    /// A TOML file saying what the table's columns are: `objectives = ["qd:max", ...]`,
    /// `factors = ["lr:task", ...]` and optionally `table = "runs.csv"` (relative to it)
    #[arg(long, value_name = "FILE.toml", conflicts_with_all = ["objectives", "factor"])]
    pub study: Option<PathBuf>,

    /// The table's objectives with their directions, at least two (the Pareto delta is over
    /// all of them; Cliff's delta is computed on each), e.g. --objectives qd:max,cost:min
    #[arg(long, value_name = "NAME:max|min,...", requires = "table")]
    pub objectives: Vec<String>,

    /// A factor to compare, NAME or NAME:G1+G2 (compared inside groups of runs with equal
    /// G1 and G2; alone, every other column pooled); repeat for more, e.g. --factor lr:task
    #[arg(long, value_name = "NAME[:G1+G2]", requires = "table")]
    pub factor: Vec<String>,

    /// A long table of the runs' traces beside --table (CSV: the run id, `evaluation` and
    /// the objectives, one row per run and evaluation count): the report then draws the
    /// traces, and --at works on the table
    #[arg(long, value_name = "FILE.csv", requires = "table_input")]
    pub traces: Option<PathBuf>,

    /// With --traces: the column of --table and --traces that holds the run ids (each id
    /// once in --table)
    #[arg(long, value_name = "NAME", default_value = "run", requires = "traces")]
    pub run_column: String,

    /// Where a table's effect sizes are written (default: the table's folder)
    #[arg(long, value_name = "DIR", conflicts_with = "dir")]
    pub out: Option<PathBuf>,

    /// Bootstrap resamples B per comparison, e.g. --resamples 999 for a quick look
    #[arg(long, default_value_t = AnalyzeOptions::default().resamples)]
    pub resamples: usize,

    /// Coverage of the bootstrap intervals; significant when the interval excludes 0,
    /// e.g. --confidence 0.95
    #[arg(long, default_value_t = AnalyzeOptions::default().confidence)]
    pub confidence: f64,

    /// Seed of the bootstrap (same seed, same intervals), e.g. --seed 7
    #[arg(long, default_value_t = AnalyzeOptions::default().seed)]
    pub seed: u64,

    /// Fewest runs of each value in every group for a comparison to count; with fewer it
    /// is "insufficient data", never significant
    #[arg(long, default_value_t = AnalyzeOptions::default().min_runs_per_arm)]
    pub min_runs: usize,

    /// Instead of the final tables: the same tables from the maps after each of these
    /// evaluation counts (read from every run's progress.csv; `final` = after the last
    /// evaluation), written to DIR/effects-at.csv and DIR/effects-at.md with the verdicts
    /// that change, e.g. --at 350,1250,5000,final. With --table: from --traces, beside
    /// the final tables
    #[arg(long, value_name = "LIST", conflicts_with = "normalised")]
    pub at: Option<String>,

    /// Also compare Mouret & Clune's (2015) normalised measures, normalised_precision and
    /// global_reliability: each cell scaled by the best fitness any run of the robot and
    /// resolution found there (read from every run's archive.csv)
    #[arg(long, conflicts_with_all = ["table", "study"])]
    pub normalised: bool,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let options = AnalyzeOptions {
        resamples: args.resamples,
        confidence: args.confidence,
        seed: args.seed,
        min_runs_per_arm: args.min_runs,
    };
    let Some(dir) = &args.dir else {
        return analyze_table(args, &options);
    };
    if let Some(list) = &args.at {
        let marks = stats::budget::parse_marks(list)?;
        eprintln!(
            "analyze: the tables after {} evaluations, from {}/runs/*/progress.csv",
            marks
                .iter()
                .map(|m| m.name())
                .collect::<Vec<_>>()
                .join(", "),
            dir.display()
        );
        let budget = stats::budget::analyze_dir_at(dir, &marks, &options)?;
        print!("{}", stats::budget::render_markdown(&budget));
        eprintln!(
            "wrote {}, {}",
            dir.join(stats::budget::EFFECTS_AT_FILE).display(),
            dir.join(stats::budget::EFFECTS_AT_MARKDOWN).display()
        );
        return Ok(());
    }
    // StatsError messages already name the file and the problem.
    let analysis = stats::analyze_dir_with(dir, &options, args.normalised)?;
    print!("{}", stats::render_markdown(&analysis));
    if analysis.tables.is_empty() {
        eprintln!("note: {}", stats::table::no_tables_reason(&analysis));
    }
    let written: Vec<String> = stats::OUTPUT_FILES
        .iter()
        .map(|f| dir.join(f).display().to_string())
        .collect();
    eprintln!("wrote {}", written.join(", "));
    Ok(())
}

/// What the table's columns are and where the table is: from --study or the flags.
fn table_spec(args: &Args) -> anyhow::Result<(StudySpec, PathBuf)> {
    Ok(match &args.study {
        Some(file) => {
            let (spec, table) = StudyFile::read(file)?;
            let table = args.table.clone().or(table).ok_or_else(|| {
                anyhow::anyhow!(
                    "{}: no `table = \"FILE.csv\"` in it and no --table",
                    file.display()
                )
            })?;
            (spec, table)
        }
        None => {
            let table = args
                .table
                .clone()
                .expect("clap requires --table or --study");
            (StudySpec::parse(&args.objectives, &args.factor)?, table)
        }
    })
}

/// --traces read for the table's runs: their ids (from --run-column) and traces.
fn table_traces(
    args: &Args,
    table: &std::path::Path,
    spec: &StudySpec,
) -> anyhow::Result<Option<(Vec<String>, runs_traces::Traces)>> {
    let Some(path) = &args.traces else {
        return Ok(None);
    };
    let ids = runs_traces::read_ids(table, &args.run_column)?;
    let traces = runs_traces::read_traces(path, &args.run_column, &ids, spec)?;
    Ok(Some((ids, traces)))
}

/// The files an analysis of a table writes into `out` may not be its own inputs (a table
/// named `effects.csv` in its own folder, the default `--out`, was overwritten half-way).
fn refuse_overwriting_inputs(
    args: &Args,
    table: &std::path::Path,
    out: &std::path::Path,
) -> anyhow::Result<()> {
    let outputs: Vec<PathBuf> = stats::OUTPUT_FILES
        .iter()
        .chain(&[
            stats::budget::EFFECTS_AT_FILE,
            stats::budget::EFFECTS_AT_MARKDOWN,
        ])
        .map(|f| out.join(f))
        .collect();
    // Compared as the file system sees them: the same file by two spellings is the same.
    let same = |a: &std::path::Path, b: &std::path::Path| match (a.canonicalize(), b.canonicalize())
    {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    };
    let inputs = [Some(table), args.traces.as_deref(), args.study.as_deref()];
    for input in inputs.into_iter().flatten() {
        if let Some(output) = outputs.iter().find(|o| same(input, o)) {
            anyhow::bail!(
                "{} is an input of this analysis and also a file it writes ({}): rename the \
                 input or give another --out",
                input.display(),
                output.display()
            );
        }
    }
    Ok(())
}

/// `--table` (or `--study`): the study of a table of runs, its tables written to `--out`.
fn analyze_table(args: &Args, options: &AnalyzeOptions) -> anyhow::Result<()> {
    let (spec, table) = table_spec(args)?;
    let study = stats::runs_table::read_table(&table, &spec)?;
    let out = match &args.out {
        Some(out) => out.clone(),
        None => table
            .parent()
            .map_or_else(|| PathBuf::from("."), PathBuf::from),
    };
    refuse_overwriting_inputs(args, &table, &out)?;
    let traces = table_traces(args, &table, &spec)?;
    // Every check before anything is written.
    let at = match (&args.at, &traces) {
        (None, _) => None,
        (Some(_), None) => anyhow::bail!(
            "--at on a table needs the runs' traces: add --traces FILE.csv (run, evaluation \
             and the objectives, one row per run and evaluation count)"
        ),
        (Some(list), Some((ids, traces))) => {
            let marks = stats::budget::parse_marks(list)?;
            let studies = traces.studies_at(&study, ids, &marks)?;
            Some((marks, studies, traces.last_evaluation()))
        }
    };
    let analysis = stats::analyze_study(&study, options)?;
    let mut written = stats::write_tables(&out, &analysis)?;
    let budget = match at {
        None => Vec::new(),
        Some((marks, studies, last)) => {
            let budget = stats::budget::analyze_studies_at(&out, &marks, &studies, last, options)?;
            print!("{}", stats::budget::render_markdown(&budget));
            written.extend(
                [
                    stats::budget::EFFECTS_AT_FILE,
                    stats::budget::EFFECTS_AT_MARKDOWN,
                ]
                .map(|f| out.join(f)),
            );
            stats::budget::effect_rows(&budget)
        }
    };
    let content = crate::report::figures::TableFigures {
        study: &study,
        analysis: &analysis,
        traces: traces.as_ref().map(|(_, t)| t),
        budget: &budget,
    };
    written.push(crate::report::write_table_report(&out, &table, &content)?);
    print!("{}", stats::render_markdown(&analysis));
    eprintln!(
        "analyze: {} runs of {}; wrote {}",
        study.runs.len(),
        table.display(),
        written
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}

//! The `gaitmap` command line: parses arguments and hands each subcommand to the library.

use clap::{Parser, Subcommand};
use gaitmap::commands;

#[derive(Parser)]
#[command(
    name = "gaitmap",
    version = concat!(env!("CARGO_PKG_VERSION"), " (MuJoCo ", env!("GAITMAP_MUJOCO_VERSION"), ")"),
    about = "MAP-Elites gait repertoires in MuJoCo and their multi-objective analysis"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Write, check or list the robots' MJCF models (models/robot2.xml … robot5.xml)
    Models(commands::models::Args),
    /// Print a robot's gene names and its neutral genome
    Genome(commands::genome::Args),
    /// Evaluate one gait on a robot and print its descriptors and fitness as JSON
    Eval(commands::eval::Args),
    /// One MAP-Elites run
    Run(commands::run::Args),
    /// What a robot can reach: MAP-Elites runs on a fine grid, before a sweep
    Probe(commands::probe::Args),
    /// The experiment's sweep of MAP-Elites runs (quick preset by default)
    Sweep(commands::sweep::Args),
    /// Throughput of the pipeline against raw MuJoCo, and scaling with threads
    Bench(commands::bench::Args),
    /// Rebuild summary.csv, statistics and report of a (sharded) sweep; list missing runs
    Merge(commands::merge::Args),
    /// A sweep folder's runs: identity and state (finished, claimed by whom, damaged, missing)
    Inspect(commands::inspect::Args),
    /// Effect-size tables (Cliff's delta, Pareto delta, bootstrap CIs) from a sweep's summary.csv
    Analyze(commands::analyze::Args),
    /// A sweep's Table III and robot3 medians beside the paper's
    Compare(commands::compare::Args),
    /// Figures (SVG, PNG) and an HTML page of a sweep: DIR/report/index.html
    Report(commands::report::Args),
    /// A picture of a robot or a video of a gait, drawn offscreen by MuJoCo's renderer
    Render(commands::render::Args),
}

fn main() {
    // Die quietly on a closed pipe (`gaitmap genome --robot robot2 | head`), as CLI tools do.
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::try_parse().unwrap_or_else(|e| exit_on_parse_error(&e));
    // SIGINT and SIGTERM remove this process's temporary files and claims, then exit.
    gaitmap::interrupt::install();
    let result = match &cli.command {
        Command::Models(a) => commands::models::run(a),
        Command::Genome(a) => commands::genome::run(a),
        Command::Eval(a) => commands::eval::run(a),
        Command::Run(a) => commands::run::run(a),
        Command::Probe(a) => commands::probe::run(a),
        Command::Sweep(a) => commands::sweep::run(a),
        Command::Merge(a) => commands::merge::run(a),
        Command::Inspect(a) => commands::inspect::run(a),
        Command::Bench(a) => commands::bench::run(a),
        Command::Analyze(a) => commands::analyze::run(a),
        Command::Compare(a) => commands::compare::run(a),
        Command::Report(a) => commands::report::run(a),
        Command::Render(a) => commands::render::run(a),
    };
    if let Err(e) = result {
        eprintln!("gaitmap: error: {}", gaitmap_stats::one_line(e.as_ref()));
        std::process::exit(1);
    }
}

/// Help and version as clap prints them; a bad command line as one line, like every other
/// error (`gaitmap: error: invalid value 'x' for '--shard <i/n>': …`), with clap's exit
/// status for usage errors.
fn exit_on_parse_error(e: &clap::Error) -> ! {
    use clap::error::ErrorKind;
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        e.exit();
    }
    let text = e.render().to_string();
    let parts: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("For more information"))
        .collect();
    let line = parts.join("; ");
    eprintln!(
        "gaitmap: error: {}",
        line.strip_prefix("error: ").unwrap_or(&line)
    );
    std::process::exit(e.exit_code());
}

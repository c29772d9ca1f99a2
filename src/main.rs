//! The `gaitmap` command line: parses arguments and hands each subcommand to the library.

use clap::{Parser, Subcommand};
use gaitmap::commands;

#[derive(Parser)]
#[command(
    name = "gaitmap",
    version,
    about = "MAP-Elites gait repertoires in MuJoCo and their multi-objective analysis"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Effect-size tables (Cliff's delta, Pareto delta, bootstrap CIs) from a sweep's summary.csv
    Analyze(commands::analyze::Args),
}

fn main() {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Analyze(a) => commands::analyze::run(a),
    };
    if let Err(e) = result {
        eprintln!("gaitmap: error: {e:#}");
        std::process::exit(1);
    }
}

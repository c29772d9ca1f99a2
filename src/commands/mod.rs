//! One module per `gaitmap` subcommand: its clap arguments and a thin `run` over library
//! code. `main.rs` only dispatches here.

pub mod analyze;
pub mod bench;
pub mod compare;
pub mod eval;
pub mod genome;
pub mod inspect;
pub mod merge;
pub mod models;
pub mod probe;
pub mod render;
pub mod report;
pub mod run;
pub mod signals;
pub mod sweep;

/// A command's `--threads`: at least 1, and at most one per core of this machine (more
/// only adds contention: 100 000 threads had not started a run after 120 s, and results
/// do not depend on the count). Says so on stderr when it caps.
pub(crate) fn threads_flag(threads: Option<usize>) -> anyhow::Result<Option<usize>> {
    let cores = crate::provenance::cores();
    match threads {
        Some(0) => anyhow::bail!("--threads must be at least 1"),
        Some(t) if t > cores => {
            eprintln!(
                "gaitmap: --threads {t} is more than this machine's {cores} cores; using {cores}"
            );
            Ok(Some(cores))
        }
        other => Ok(other),
    }
}

//! One module per `gaitmap` subcommand: its clap arguments and a thin `run` over library
//! code. `main.rs` only dispatches here.

pub mod analyze;
pub mod bench;
pub mod compare;
pub mod eval;
pub mod genome;
pub mod merge;
pub mod models;
pub mod probe;
pub mod render;
pub mod report;
pub mod run;
pub mod signals;
pub mod sweep;

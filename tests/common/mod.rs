//! What several integration tests share. Each test file compiles this module anew and
//! uses only part of it.
#![allow(dead_code)]

use std::process::{Command, Output};

/// Runs the `gaitmap` binary of this build with `args`.
pub fn gaitmap(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gaitmap"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// The tiny sweep of `tests/sweep.rs` and `tests/reliability.rs`: 1 robot × 2 σ × 1
/// resolution × 2 operators × 2 runs = 8 runs of 30 evaluations.
pub const TINY: &str = r#"
[map_elites]
evaluations = 30
initial_population = 10

[sweep]
robots = ["robot2"]
sigmas = [0.2, 0.8]
resolutions = [5]
mutations = ["all-hard", "some-soft"]
runs = 2
resamples = 99
"#;

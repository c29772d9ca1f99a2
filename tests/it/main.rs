//! gaitmap's integration tests, one binary (`autotests = false` in Cargo.toml): one module
//! per topic, each a former `tests/NAME.rs`, so the library and MuJoCo are linked once
//! instead of once per file. `cargo test --test it NAME::` runs one module's tests
//! (`cargo test --release --test it physics_regression::`), `cargo test --test it TEST`
//! one test by (part of) its name; docs/testing.md lists them.
//!
//! Every test of every module runs in this one process, on parallel threads. So a test
//! never changes what the process shares: environment variables, the current folder,
//! the umask, signal handlers, resource limits. It sets them on the child it starts
//! instead (`Command::env`, `Command::current_dir`, `sh -c 'ulimit …; exec …'`), as
//! every test here does; the binary under test is `env!("CARGO_BIN_EXE_gaitmap")`.

mod common;

mod analyze;
mod analyze_table;
mod bench;
mod cli_reference;
mod emitters;
mod eval_cli;
mod file_formats;
mod hostile_input;
mod hostile_reads;
mod inspect;
mod own_robots;
mod physics_regression;
mod plugin_example;
mod probe;
mod reliability;
mod render;
mod report;
mod robot_descriptions;
mod robots;
mod run;
mod second_battery;
mod shard;
mod sweep;
mod sweep_factors;
mod weak_cases;

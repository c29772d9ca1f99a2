#!/usr/bin/env bash
# The project's test command (also what .ci/run runs): checks that the module graph flows
# one way and the crates depend only as they may (scripts/module-graph) and that no
# function of src/ is over 80 lines (scripts/function-lengths), builds the release binary,
# runs every cargo test of the workspace in release mode, runs clippy with the [lints] of
# Cargo.toml (warnings are errors), tests the statistics crate with MuJoCo and libclang
# hidden (scripts/check-stats-alone), checks the checked-in FFI bindings against bindgen
# (scripts/check-bindings), checks that models/ matches the generator, checks the
# models in MuJoCo >= 3, makes a small sweep, checks its report in headless Chromium and
# recomputes its Pareto deltas by brute force (scripts/check-stratified-delta), runs a
# small pyribs study and analyses its table of runs (scripts/pyribs-study), and runs the sweep as a Slurm job array on a one-node cluster (scripts/test-slurm).
# Expects the system packages from scripts/setup.sh; installs the optional groups the
# later steps need (bindgen: libclang-dev; report: chromium; slurm: slurm-wlm, munge)
# itself.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

step() {
    echo
    echo "==> $*"
}

start=$SECONDS

step "scripts/module-graph"
python3 scripts/module-graph

step "scripts/function-lengths"
python3 scripts/function-lengths --most 5

step "scripts/check-links"; python3 scripts/check-links

step "cargo build --release --locked"
cargo build --release --locked

step "cargo test --release --locked"
cargo test --release --locked

step "cargo clippy --release --locked --workspace --all-targets -- -D warnings"
cargo clippy --release --locked --workspace --all-targets -- -D warnings

step "cargo doc --no-deps (rustdoc warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --release --locked

step "scripts/check-stats-alone: gaitmap-stats built and tested with MuJoCo and libclang hidden"
bash scripts/check-stats-alone

step "gaitmap models --check"
cargo run --release --locked -q -- models --check

step "scripts/check-mujoco3"
bash scripts/check-mujoco3

# After check-mujoco3, which makes the second engine's venv whose headers it checks too.
step "scripts/check-bindings: the checked-in FFI bindings against a fresh bindgen run"
bash scripts/setup.sh --with bindgen
bash scripts/check-bindings

step "small sweep, then scripts/check-report on its report"
bash scripts/setup.sh --with report
# To a file first: piped straight into `head -n 1`, gaitmap died of SIGPIPE (141, as a CLI
# should) whenever head exited before the summary's later lines were written.
target/release/gaitmap sweep --quiet --runs 2 --evaluations 60 --allow-short-budget --out target/ci-sweep > target/ci-sweep.txt
head -n 1 target/ci-sweep.txt
bash scripts/check-report target/ci-sweep
for parameter in resolution sigma selection bounds mutation; do
    python3 scripts/check-stratified-delta target/ci-sweep --parameter "$parameter" | tail -n 1
done

step "scripts/pyribs-study: a real pyribs study analysed with analyze --table"
GAITMAP=target/release/gaitmap bash scripts/pyribs-study target/pyribs-study

step "scripts/test-slurm"
bash scripts/test-slurm

echo
echo "test.sh: all steps passed in $((SECONDS - start)) s"

#!/usr/bin/env bash
# The project's test command (also what .ci/run runs): builds the release binary, runs
# every cargo test in release mode (the tests simulate physics, which is much faster
# optimised), checks that models/ matches the generator, and checks the models in
# MuJoCo >= 3. Expects the system packages from scripts/setup.sh.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

step() {
    echo
    echo "==> $*"
}

start=$SECONDS

step "cargo build --release --locked"
cargo build --release --locked

step "cargo test --release --locked"
cargo test --release --locked

step "gaitmap models --check"
cargo run --release --locked -q -- models --check

step "scripts/check-mujoco3"
bash scripts/check-mujoco3

echo
echo "test.sh: all steps passed in $((SECONDS - start)) s"

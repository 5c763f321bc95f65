#!/usr/bin/env bash
# The project's test command (README): formatting, lints, the layering
# check (no DDS below the node floor), and every test.
# Installs what the tests need first (the Python venv with PyPI's cyclonedds,
# and the Fast DDS test peer built against Debian's libfastrtps-dev, for the
# interop tests), so it works on a fresh clone.
set -euo pipefail
cd "$(dirname "$0")/.."
# A CI clone builds everything once: incremental compilation only costs
# time there (and target space), so it is off under CI.
if [[ -n "${CI:-}" ]]; then
  export CARGO_INCREMENTAL=0
fi
scripts/setup-python.sh
scripts/setup-fastdds.sh
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --locked -- -D warnings
scripts/check-layers.sh
cargo test --workspace --locked

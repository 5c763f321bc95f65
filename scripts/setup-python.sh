#!/usr/bin/env bash
# Creates the Python environment of the inspection tooling in .venv/ at the
# repository root: PyPI `cyclonedds` (whose wheel bundles the Cyclone DDS C
# library, so no ROS 2 or system Cyclone install is needed), `pyyaml` for
# the `pub` command's YAML arguments, and `mcap` + `mcap-ros2-support`, the
# independent reader of recordings (scripts/mcap_check.py).
#
# Idempotent and fast when already done: it checks the installed versions and
# returns at once when they match the pins below.
#
#   scripts/setup-python.sh            # create or update .venv/
#   PYTHON=python3.12 scripts/setup-python.sh
set -euo pipefail
cd "$(dirname "$0")/.."

source scripts/pinned-venv.sh

PYTHON="${PYTHON:-python3}"
command -v "$PYTHON" >/dev/null 2>&1 || {
  echo "setup-python.sh: error: '$PYTHON' not found; install Python 3.8+ (or set PYTHON=...)" >&2
  exit 1
}

# Pins: the interop facts in shared/SPEC.md were measured with this release;
# mcap and mcap-ros2-support read recordings back in tests/record.rs.
PINS=(cyclonedds==11.0.1 pyyaml==6.0.2 mcap==1.2.2 mcap-ros2-support==0.5.5)

pinned_venv setup-python.sh .venv cyclonedds.idl \
  'cyclonedds.idl, cyclonedds.domain, yaml, mcap, mcap_ros2.decoder' \
  cyclonedds "The interop tests and scripts/ros2_inspect.py need them" "${PINS[@]}"

#!/usr/bin/env bash
# Creates the Python environment of the Brian2 side-by-side benchmark
# (scripts/brian2_peer.py) in .venv-brian2/ at the repository root, apart
# from the inspection tooling's .venv/ so that neither pins the other's
# numpy. Brian2's C++ standalone mode compiles the network with the system
# C++ compiler, so g++ (or $CXX) must be on the PATH.
#
# Idempotent and fast when already done: it checks the installed version and
# returns at once when it matches the pin below.
#
#   scripts/setup-brian2.sh            # create or update .venv-brian2/
#   PYTHON=python3.12 scripts/setup-brian2.sh
set -euo pipefail
cd "$(dirname "$0")/.."

source scripts/pinned-venv.sh

PYTHON="${PYTHON:-python3}"
command -v "$PYTHON" >/dev/null 2>&1 || {
  echo "setup-brian2.sh: error: '$PYTHON' not found; install Python 3.10+ (or set PYTHON=...)" >&2
  exit 1
}

# Pins: the README's Brian2 figures were measured with these. numpy stays
# below 2.4, which removed ndarray.ptp: Brian2 2.9.0 fails to import with it.
PINS=(brian2==2.9.0 numpy==2.3.5)

command -v "${CXX:-g++}" >/dev/null 2>&1 || {
  echo "setup-brian2.sh: error: '${CXX:-g++}' not found; Brian2's C++ standalone mode needs a C++ compiler (on Debian/Ubuntu: apt-get install g++)" >&2
  exit 1
}
pinned_venv setup-brian2.sh .venv-brian2 brian2 \
  'brian2' \
  brian2 "scripts/brian2_peer.py needs it" "${PINS[@]}"

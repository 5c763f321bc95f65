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

PYTHON="${PYTHON:-python3}"
VENV=.venv-brian2
# Pins: the README's Brian2 figures were measured with these. numpy stays
# below 2.4, which removed ndarray.ptp: Brian2 2.9.0 fails to import with it.
PINS=(brian2==2.9.0 numpy==2.3.5)

die() {
  echo "setup-brian2.sh: error: $*" >&2
  exit 1
}

command -v "$PYTHON" >/dev/null 2>&1 || die "'$PYTHON' not found; install Python 3.10+ (or set PYTHON=...)"
command -v "${CXX:-g++}" >/dev/null 2>&1 ||
  die "'${CXX:-g++}' not found; Brian2's C++ standalone mode needs a C++ compiler (on Debian/Ubuntu: apt-get install g++)"

# Fast path: everything pinned is already there.
if [[ -x $VENV/bin/python ]] && $VENV/bin/python - "${PINS[@]}" <<'PY' 2>/dev/null
import sys
from importlib.metadata import version
for pin in sys.argv[1:]:
    name, want = pin.split("==")
    if version(name) != want:
        sys.exit(1)
import brian2  # numpy, sympy and cython must load too
PY
then
  exit 0
fi

if [[ ! -x $VENV/bin/python ]]; then
  echo "setup-brian2.sh: creating $VENV with $("$PYTHON" --version 2>&1)" >&2
  "$PYTHON" -m venv "$VENV" || die "'$PYTHON -m venv $VENV' failed (on Debian/Ubuntu: apt-get install python3-venv)"
fi

echo "setup-brian2.sh: installing ${PINS[*]} into $VENV" >&2
if ! $VENV/bin/python -m pip install --disable-pip-version-check --quiet "${PINS[@]}"; then
  die "pip could not install ${PINS[*]} into $VENV (no access to PyPI? no wheel for this Python/platform?).
scripts/brian2_peer.py needs it; fix the above and rerun scripts/setup-brian2.sh."
fi

$VENV/bin/python -c 'import brian2' || die "brian2 was installed but does not import; see the error above"
echo "setup-brian2.sh: $VENV ready ($($VENV/bin/python -c 'from importlib.metadata import version; print("brian2", version("brian2"))'))" >&2

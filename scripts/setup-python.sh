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

PYTHON="${PYTHON:-python3}"
VENV=.venv
# Pins: the interop facts in shared/SPEC.md were measured with this release;
# mcap and mcap-ros2-support read recordings back in tests/record.rs.
PINS=(cyclonedds==11.0.1 pyyaml==6.0.2 mcap==1.2.2 mcap-ros2-support==0.5.5)

die() {
  echo "setup-python.sh: error: $*" >&2
  exit 1
}

command -v "$PYTHON" >/dev/null 2>&1 || die "'$PYTHON' not found; install Python 3.8+ (or set PYTHON=...)"

# Fast path: everything pinned is already there.
if [[ -x $VENV/bin/python ]] && $VENV/bin/python - "${PINS[@]}" <<'PY' 2>/dev/null
import sys
from importlib.metadata import version
for pin in sys.argv[1:]:
    name, want = pin.split("==")
    if version(name) != want:
        sys.exit(1)
import cyclonedds.idl  # the bundled C library must load too
PY
then
  exit 0
fi

if [[ ! -x $VENV/bin/python ]]; then
  echo "setup-python.sh: creating $VENV with $("$PYTHON" --version 2>&1)" >&2
  "$PYTHON" -m venv "$VENV" || die "'$PYTHON -m venv $VENV' failed (on Debian/Ubuntu: apt-get install python3-venv)"
fi

echo "setup-python.sh: installing ${PINS[*]} into $VENV" >&2
if ! $VENV/bin/python -m pip install --disable-pip-version-check --quiet "${PINS[@]}"; then
  die "pip could not install ${PINS[*]} into $VENV (no access to PyPI? no wheel for this Python/platform?).
The interop tests and scripts/ros2_inspect.py need them; fix the above and rerun scripts/setup-python.sh."
fi

$VENV/bin/python -c 'import cyclonedds.idl, cyclonedds.domain, yaml, mcap, mcap_ros2.decoder' ||
  die "cyclonedds was installed but does not import; see the error above"
echo "setup-python.sh: $VENV ready ($($VENV/bin/python -c 'from importlib.metadata import version; print("cyclonedds", version("cyclonedds"))'))" >&2

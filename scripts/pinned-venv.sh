# Sourced by the setup-*.sh scripts: creates or updates a Python venv whose
# packages match pins, returning at once when they already do.
#
#   pinned_venv NAME VENV FAST_IMPORT CHECK_IMPORT WHAT NEEDED_BY PIN...
#
# NAME: the calling script (for messages); VENV: the venv's directory;
# FAST_IMPORT: what must import for the fast path to count; CHECK_IMPORT:
# what must import after installing; WHAT: the package named in messages and
# in the closing "ready" line; NEEDED_BY: who needs the venv (for pip's
# failure message); PIN...: name==version. Uses $PYTHON (default python3).

pinned_venv() {
  local name=$1 venv=$2 fast_import=$3 check_import=$4 what=$5 needed_by=$6
  shift 6
  local pins=("$@")
  local python="${PYTHON:-python3}"
  die() {
    echo "$name: error: $*" >&2
    exit 1
  }

  # Fast path: everything pinned is already there.
  if [[ -x $venv/bin/python ]] && $venv/bin/python - "$fast_import" "${pins[@]}" <<'PY' 2>/dev/null; then
import importlib
import sys
from importlib.metadata import version
for pin in sys.argv[2:]:
    name, want = pin.split("==")
    if version(name) != want:
        sys.exit(1)
importlib.import_module(sys.argv[1])
PY
    exit 0
  fi

  if [[ ! -x $venv/bin/python ]]; then
    echo "$name: creating $venv with $("$python" --version 2>&1)" >&2
    "$python" -m venv "$venv" || die "'$python -m venv $venv' failed (on Debian/Ubuntu: apt-get install python3-venv)"
  fi

  echo "$name: installing ${pins[*]} into $venv" >&2
  if ! "$venv/bin/python" -m pip install --disable-pip-version-check --quiet "${pins[@]}"; then
    die "pip could not install ${pins[*]} into $venv (no access to PyPI? no wheel for this Python/platform?).
$needed_by; fix the above and rerun scripts/$name."
  fi

  "$venv/bin/python" -c "import $check_import" || die "$what was installed but does not import; see the error above"
  echo "$name: $venv ready ($("$venv/bin/python" -c "from importlib.metadata import version; print('$what', version('$what'))"))" >&2
}

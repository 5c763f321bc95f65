#!/usr/bin/env bash
# The floors of the architecture (docs/ARCHITECTURE.md) as a check: the pure
# libraries and the in-process commands must not depend on DDS. Fails naming
# the crate whose dependency tree holds rustdds or ros2-client.
#
#   scripts/check-layers.sh
set -euo pipefail
cd "$(dirname "$0")/.."

# Every crate that `snn-nav experiment`, `sweep`, `figures`, `probe` and
# `params` run on, and the pure cores below them.
PURE=(
  snn-nav-spiking snn-nav-world snn-nav-persist snn-nav-reward snn-nav-session
  snn-nav-brain snn-nav-experiment snn-nav-figures snn-nav-config snn-nav-commands
)
DDS='^(rustdds|ros2-client|ros2_client) '

status=0
for crate in "${PURE[@]}"; do
  # Normal (non-dev) dependencies only: tests may use DDS.
  if found=$(cargo tree --locked --offline -p "$crate" -e normal --prefix none 2>&1 | grep -E "$DDS" | sort -u); then
    echo "check-layers.sh: $crate depends on DDS: $(echo "$found" | tr '\n' ' ')" >&2
    status=1
  fi
done
if [[ $status -eq 0 ]]; then
  echo "check-layers.sh: ${#PURE[@]} pure crates, none depends on rustdds or ros2-client" >&2
fi
exit $status

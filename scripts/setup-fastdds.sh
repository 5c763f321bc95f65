#!/usr/bin/env bash
# Builds the eProsima Fast DDS test peer (tests/fastdds/*.cpp) into
# target/fastdds-peer/snn-nav-fastdds-peer. Fast DDS is the default RMW of
# ROS 2 (rmw_fastrtps); the peer lets tests/interop_fastdds.rs check the
# project's nodes against it.
#
# 1. Installs Debian's libfastrtps-dev (Fast DDS 2.9, Fast CDR 1.0) with
#    apt-get, only when `dpkg -s` says it is not installed yet.
# 2. Compiles the peer with g++ (flags from pkg-config where the .pc files
#    exist, else the Debian include/lib paths), only when the binary is
#    missing or older than a source file or this script.
#
# Idempotent and a no-op when already done, like scripts/setup-python.sh.
#
#   scripts/setup-fastdds.sh           # install if needed, build if stale
#   CXX=clang++ scripts/setup-fastdds.sh
set -euo pipefail
SELF="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")"
cd "$(dirname "$SELF")/.."

CXX="${CXX:-g++}"
SRC_DIR=tests/fastdds
OUT_DIR=target/fastdds-peer
BIN=$OUT_DIR/snn-nav-fastdds-peer
PKG=libfastrtps-dev

die() {
  echo "setup-fastdds.sh: error: $*" >&2
  exit 1
}

installed() {
  dpkg -s "$PKG" 2>/dev/null | grep -q '^Status: install ok installed'
}

# 1. The library, from Debian. Without dpkg (not Debian/Ubuntu), a Fast DDS
# 2.x installed by other means in /usr/include is used as it is.
if ! command -v dpkg >/dev/null 2>&1; then
  [[ -e /usr/include/fastdds/dds/domain/DomainParticipantFactory.hpp ]] ||
    die "no dpkg here (not Debian/Ubuntu) and no Fast DDS headers in /usr/include; install Fast DDS 2.x (headers, libfastrtps, libfastcdr), then rerun scripts/setup-fastdds.sh"
elif ! installed; then
  command -v apt-get >/dev/null 2>&1 ||
    die "$PKG is not installed and there is no apt-get here; install it (dpkg -i) or Fast DDS 2.x by other means, then rerun scripts/setup-fastdds.sh"
  SUDO=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null 2>&1 ||
      die "$PKG is not installed, this is not root and there is no sudo; as root run: apt-get install -y --no-install-recommends $PKG"
    SUDO=(sudo)
  fi
  echo "setup-fastdds.sh: installing $PKG (Fast DDS) with apt-get" >&2
  export DEBIAN_FRONTEND=noninteractive
  if ! "${SUDO[@]}" apt-get install -y --no-install-recommends "$PKG"; then
    # Most often the package lists are missing (a fresh container).
    echo "setup-fastdds.sh: install failed; running apt-get update and retrying" >&2
    "${SUDO[@]}" apt-get update ||
      die "apt-get update failed (no network to the Debian mirror?); fix it, then rerun scripts/setup-fastdds.sh"
    "${SUDO[@]}" apt-get install -y --no-install-recommends "$PKG" ||
      die "apt-get could not install $PKG (a release without Fast DDS 2.x packaged? Debian 12 has 2.9); install Fast DDS 2.x by other means, then rerun scripts/setup-fastdds.sh"
  fi
  installed || die "apt-get ran but $PKG is still not installed"
fi

# 2. The peer. Stale when missing or older than any source or this script.
SOURCES=("$SRC_DIR"/*.cpp)
[[ -e ${SOURCES[0]} ]] || die "no sources in $SRC_DIR/"
stale=0
if [[ ! -x $BIN ]]; then
  stale=1
else
  for f in "$SRC_DIR"/*.cpp "$SRC_DIR"/*.hpp "$SELF"; do
    [[ -e $f && $f -nt $BIN ]] && stale=1
  done
fi
[[ $stale -eq 0 ]] && exit 0

command -v "$CXX" >/dev/null 2>&1 ||
  die "'$CXX' not found; install g++ (apt-get install -y g++) or set CXX=..."

if pkg-config --exists fastrtps fastcdr 2>/dev/null; then
  read -r -a CFLAGS <<<"$(pkg-config --cflags fastrtps fastcdr)"
  read -r -a LIBS <<<"$(pkg-config --libs fastrtps fastcdr)"
else
  # Debian installs the headers in /usr/include and the libraries in the
  # multiarch directory, which the compiler searches by default.
  [[ -e /usr/include/fastdds/dds/domain/DomainParticipantFactory.hpp ]] ||
    die "Fast DDS headers not found (no pkg-config fastrtps, no /usr/include/fastdds); is $PKG installed?"
  CFLAGS=()
  LIBS=(-lfastrtps -lfastcdr)
fi

mkdir -p "$OUT_DIR"
echo "setup-fastdds.sh: compiling $BIN" >&2
tmp="$BIN.tmp.$$"
trap 'rm -f "$tmp"' EXIT
"$CXX" -std=c++17 -O1 -Wall -Wextra -o "$tmp" "${CFLAGS[@]}" "${SOURCES[@]}" "${LIBS[@]}" -lpthread ||
  die "compiling the Fast DDS peer failed (see above)"
mv -f "$tmp" "$BIN"
echo "setup-fastdds.sh: built $BIN" >&2

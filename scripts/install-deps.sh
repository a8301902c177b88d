#!/bin/sh
# install-deps.sh — install the Debian packages dentsim needs to build, test
# and benchmark, and clang with its runtimes for the libFuzzer harnesses of
# `make fuzz`, and Open MPI for the MPI sweep (optional at build time:
# CMake finds it).  With --docs also what `make docs` needs to draw the
# documents' figures (matplotlib).  Does nothing when they are all present;
# works as root on a fresh Debian machine (uses sudo otherwise).
set -eu
PACKAGES="build-essential cmake pkg-config libgsl-dev libfftw3-dev libinih-dev
libcjson-dev libmatio-dev libplplot-dev plplot-driver-cairo libcairo2-dev libsoxr-dev libpng-dev libhdf5-dev libdeflate-dev zlib1g-dev
python3-numpy python3-scipy python3-pytest python3-h5py clang libclang-rt-dev
libopenmpi-dev openmpi-bin"
[ "${1:-}" = --docs ] && PACKAGES="$PACKAGES python3-matplotlib"
missing=""
for p in $PACKAGES; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done
[ -z "$missing" ] && exit 0
echo "install-deps: installing$missing" >&2
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
# shellcheck disable=SC2086
$SUDO apt-get install -y -q --no-install-recommends $missing

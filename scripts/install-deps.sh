#!/usr/bin/env bash
# Installs bispec's build and test dependencies from Debian's packages. Safe to re-run: packages
# already present are left alone. Needs root (or sudo) only when something is missing.
set -euo pipefail
packages=(build-essential cmake pkg-config openmpi-bin libopenmpi-dev
          libfftw3-dev libfftw3-mpi-dev libhdf5-openmpi-dev libeigen3-dev
          libgtest-dev libbenchmark-dev hdf5-tools
          python3 python3-matplotlib python3-h5py
          python3-dev pybind11-dev python3-numpy python3-pytest python3-mpi4py)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# CI machines start from stale package lists, so there the lists are refreshed even when nothing
# is missing.
if [ ${#missing[@]} -eq 0 ] && [ "${CI:-}" != true ]; then
  echo "install-deps: all packages present"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -q
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"

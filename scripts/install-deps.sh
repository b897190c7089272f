#!/usr/bin/env bash
# Installs every build and test dependency of cytoquake from Debian packages.
# Idempotent and non-interactive: packages already present are skipped, and
# `apt-get update` runs at most once per invocation (only when something is missing).
set -euo pipefail

# python3-matplotlib: scripts/figures.py (the study's panels from stats reports; `make figures`).
# python3-h5py: the crash-safety tests open trajectories exactly as users do (h5py, in its
# own process with its own HDF5; cytoquake itself links only the OpenMPI HDF5).
# zlib1g-dev: CRC-32 of the trajectory files' seals (io/file_seal.hpp).
# clang, libclang-rt-14-dev: the sanitized fuzz build of sim/ and io/ (libFuzzer, ASan, UBSan;
# docs/reliability.md), part of `make test`.
# libgsl-dev, libfftw3-dev: analysis/'s nonlinear fits and root finding (Weibull LSQ and
# MLE) and its spectra (Welch PSD), and in sim/ the Gauss-Legendre nodes of the excluded
# volume's tensor rule; libigraph-dev: its filament graphs (components, the
# Gomory-Hu trees of the mean node connectivity); libtorch-dev: the forecast's classifiers
# (PyTorch's C++ frontend).
# xz-utils: the stored run files of older format versions (tests/io/data/run_files) are .tar.xz.
PACKAGES=(
  build-essential cmake pkg-config
  clang libclang-rt-14-dev
  libpetsc-real-dev libslepc-real-dev
  libhdf5-openmpi-dev
  zlib1g-dev
  libopenblas-dev
  libeigen3-dev
  libgsl-dev
  libfftw3-dev
  libigraph-dev
  libtorch-dev
  libgtest-dev libgmock-dev googletest
  libbenchmark-dev
  libtomlplusplus-dev
  libcli11-dev
  nlohmann-json3-dev
  openmpi-bin
  python3
  python3-h5py
  python3-matplotlib
  xz-utils
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"

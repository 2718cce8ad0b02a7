#!/usr/bin/env bash
# Installs every Debian package ftalloc needs to build, test, benchmark and report.
# Idempotent: apt-get skips what is already installed. Run as root on Debian 12.
set -euo pipefail
packages=(
  build-essential cmake ninja-build git
  libeigen3-dev            # algorithms/ (the only dependency of ftalloc::algorithms)
  libceres-dev             # Ceres-based bounded least squares (own target)
  libgtest-dev libgmock-dev librapidcheck-dev   # tests and properties
  libbenchmark-dev libbenchmark-tools           # bench/ and compare.py
  python3-scipy            # compare.py imports scipy and numpy; libbenchmark-tools does not pull them
  nlohmann-json3-dev libcli11-dev               # data files and the command line
  libzstd-dev pkg-config   # campaign files compressed with --compress zstd
  python3-pandas python3-zstandard              # the test that pandas reads a compressed campaign
  libsdp-dev               # CSDP: the LMI design of the T-S fuzzy controller (reference/)
  python3-matplotlib       # report figures (system interpreter /usr/bin/python3)
  pybind11-dev python3-dev python3-numpy python3-pytest  # python/: import ftalloc, tested with pytest
  chromium                 # the report's browser test: headless rendering, screenshot, DOM checks
  valgrind                 # deterministic instruction counts for the regression gate
  clang libclang-rt-14-dev # fuzz/ (the fuzz preset): clang++ 14 and its libFuzzer runtime
  gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm  # embedded/: Cortex-M presets, run under QEMU
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# Sets up, builds and runs the main job on the shipped data: every registered allocator on every
# vehicle in data/vehicles, healthy and under each fault case, over attainable, boundary and
# unattainable demand sets. Writes reports/out/compare.{json,csv}.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release --parallel "$(nproc)" --target ftalloc
mkdir -p reports/out
./build/release/cli/ftalloc compare --json reports/out/compare.json --csv reports/out/compare.csv

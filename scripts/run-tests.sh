#!/usr/bin/env bash
# Sets up, builds and runs every test through ctest: the release build, then the same suite
# under AddressSanitizer + UndefinedBehaviorSanitizer, then a bounded run of each libFuzzer
# target (clang, the fuzz preset), then the Cortex-M7 and Cortex-M4 cross builds with their
# images under QEMU (embedded/README.md). Run from anywhere as root on Debian 12.
#
# FTALLOC_DISCARD_BUILDS=1 (set by .ci/run) removes each preset's build tree once its tests
# have passed, so the disk holds one build at a time: a CI machine's free space varies, and
# one run failed linking the sanitizer build with "No space left on device".
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc)
for preset in release asan fuzz cortex-m7 cortex-m4; do
  echo "== ${preset}: configure, build, test (free space: $(df -h --output=avail . | tail -1 | tr -d ' '))"
  cmake --preset "${preset}"
  cmake --build --preset "${preset}" --parallel "${jobs}"
  ctest --preset "${preset}"
  if [ "${FTALLOC_DISCARD_BUILDS:-0}" = 1 ]; then
    echo "== ${preset}: $(du -sh "build/${preset}" | cut -f1) build tree removed"
    rm -rf "build/${preset}"
  fi
done

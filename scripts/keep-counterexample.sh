#!/usr/bin/env bash
# Moves a counterexample written by a failing property (proptests/support/counterexample.h) into
# data/regressions/, where reference/tests/regression_replay_test replays it against every
# allocator. The file already holds the seed, the rapidcheck parameters and the failure.
#   scripts/keep-counterexample.sh build/release/proptests/counterexamples/Suite.Property.json \
#       short_name "what fails, what was fixed (or the open defect)"
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 <counterexample.json> <name> [notes]" >&2
  exit 2
fi
source_file=$1
name=$2
notes=${3:-}
cd "$(dirname "$0")/.."
target="data/regressions/${name}.json"
if [ -e "$target" ]; then
  echo "$target exists; choose another name" >&2
  exit 1
fi
python3 - "$source_file" "$target" "$notes" <<'PY'
import json, sys
source, target, notes = sys.argv[1:4]
with open(source) as f:
    value = json.load(f)
for case in value if isinstance(value, list) else [value]:
    if notes:
        case["notes"] = notes + " (" + case.get("notes", "") + ")"
with open(target, "w") as f:
    json.dump(value, f, indent=1)
    f.write("\n")
PY
echo "kept $target; commit it with the fix (or with the open defect named in notes)"

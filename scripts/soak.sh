#!/usr/bin/env bash
# Soak: the property suites (proptests/) at many cases per property from a fresh random seed,
# as a manual or scheduled job (README, "Soak"). Writes soak/<UTC time>-seed<S>.log, whose first
# lines record the seed, the cases, the commit and the command that reproduces the run; a
# falsified property's shrunk case goes to soak/<same>.counterexamples/<Suite>.<Property>.json.
#   scripts/soak.sh [cases per property, default 3000] [preset, default release]
# FTALLOC_SOAK_SEED=S replays a seed; FTALLOC_SOAK_DIR moves the output. Exit: ctest's.
set -euo pipefail
cd "$(dirname "$0")/.."
cases=${1:-3000}
preset=${2:-release}
seed=${FTALLOC_SOAK_SEED:-$(od -An -N8 -tu8 /dev/urandom | tr -d ' ')}
stamp=$(date -u +%Y%m%dT%H%M%SZ)
out_dir=${FTALLOC_SOAK_DIR:-soak}
mkdir -p "$out_dir"
log="$out_dir/$stamp-seed$seed.log"
case $out_dir in /*) ;; *) out_dir="$PWD/$out_dir" ;; esac  # absolute: ctest runs elsewhere
counterexamples="$out_dir/$stamp-seed$seed.counterexamples"
suites='^(Conformance|Exact|Metamorphic|WarmStart|FloatTwins|Weights)'
{
  echo "# ftalloc soak: seed=$seed cases=$cases preset=$preset utc=$stamp host=$(hostname)"
  echo "# commit: $(git rev-parse HEAD 2>/dev/null || echo unknown)$(git diff --quiet 2>/dev/null || echo ' (with local changes)')"
  echo "# reproduce: FTALLOC_SOAK_CASES=$cases FTALLOC_SOAK_SEED=$seed ctest --preset $preset -R '$suites'"
} >"$log"
echo "soak: seed $seed, $cases cases per property; log $log"
cmake --build --preset "$preset" --target conformance_properties exact_demand_properties exact_float_properties exact_kkt_properties \
  exact_oracle_properties exact_warm_start_properties metamorphic_properties warm_start_properties weight_properties >>"$log" 2>&1
status=0
FTALLOC_SOAK_CASES=$cases FTALLOC_SOAK_SEED=$seed FTALLOC_REGRESSION_DIR=$counterexamples \
  ctest --preset "$preset" -R "$suites" >>"$log" 2>&1 || status=$?
grep -E 'tests passed|Total Test time' "$log" | sed 's/^/soak: /'
sed -n '/The following tests FAILED/,/Errors while running/p' "$log" | sed 's/^/soak: /'
if [ -d "$counterexamples" ]; then
  echo "soak: falsified; shrunk cases (seed $seed recorded in each):"
  ls "$counterexamples" | sed 's/^/  /'
  echo "soak: keep each as a regression case once understood:"
  echo "  scripts/keep-counterexample.sh $counterexamples/<Suite>.<Property>.json <short_name> \"<what fails, what was fixed>\""
fi
exit "$status"

#!/usr/bin/python3
"""allocator_agreement finds what it is for: two WLS allocators that solve the same problem agree
on every demand, and an allocator of another class (the fault-weighted pseudo-inverse, no
optimality claim) is caught with a worse objective.

  agreement_smoke.py build/release/bench/allocator_agreement
"""

import json
import subprocess
import sys


def agreement(binary, allocators):
    out = subprocess.run([binary, "--reference", "active-set-wls", "--allocators", allocators,
                          "--sets", r"^cold-set/\(5,8\)$", "--demands", "64"],
                         check=True, capture_output=True, text=True).stdout
    rows = [json.loads(line) for line in out.splitlines()]
    if len(rows) != 1:
        raise SystemExit(f"expected one row for {allocators}, got {rows}")
    return rows[0]


def main():
    binary = sys.argv[1]
    same = agreement(binary, "^warm-active-set-wls$")
    if same["demands"] != 64 or same["unusable"] or same["objective_excess"] > 1e-9 or same["command_difference"] > 1e-6:
        raise SystemExit(f"warm-active-set-wls disagrees with active-set-wls: {same}")
    heuristic = agreement(binary, "^weighted-pseudo-inverse$")
    if heuristic["objective_excess"] < 1e-3:
        raise SystemExit(f"the pseudo-inverse's worse objective was not seen: {heuristic}")
    print("agreement: warm-active-set-wls", same, "\nweighted-pseudo-inverse", heuristic)
    return 0


if __name__ == "__main__":
    sys.exit(main())

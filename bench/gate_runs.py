"""The regression gate's run files: Google Benchmark JSON, read into {key: entry} and written
one benchmark per line (bench/regression_gate.py). Standard library only."""

import json
import re


class GateError(Exception):
    """Bad input or a failed measurement: exit status 2."""


def benchmark_key(entry):
    """The name without Google Benchmark's decorations, so short and full runs share keys."""
    name = entry.get("run_name") or entry["name"]
    name = re.sub(r"/iterations:\d+", "", name)
    name = re.sub(r"/(manual|real)_time$", "", name)
    return name


def reference_baseline(key):
    """Which in-run baseline a benchmark's ratios are gated against."""
    return "llt_solve_only" if "/warm-trajectory/" in key else "llt_factor_solve"


def load_run(path):
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, ValueError) as error:
        raise GateError(f"{path}: {error}")
    return data, entries_of(data, path)


def entries_of(data, path):
    """{key: entry} of a Google Benchmark JSON document."""
    if "benchmarks" not in data:
        raise GateError(f"{path}: not a Google Benchmark JSON file (no 'benchmarks')")
    entries = {}
    for entry in data["benchmarks"]:
        # With repetitions, gate on the median aggregate; otherwise on the single run.
        run_type = entry.get("run_type", "iteration")
        if run_type == "aggregate" and entry.get("aggregate_name") != "median":
            continue
        key = benchmark_key(entry)
        if run_type == "iteration" and key in entries and entries[key].get("run_type") == "aggregate":
            continue
        if entry.get("error_occurred"):
            raise GateError(f"{path}: {entry['name']}: {entry.get('error_message', 'error')}")
        entries[key] = entry
    return entries


def write_run(path, run):
    """Google Benchmark's layout, one benchmark per line, so that a re-recorded baseline diffs
    readably in git."""
    with open(path, "w") as f:
        f.write('{"context": ' + json.dumps(run["context"], sort_keys=True) + ',\n "benchmarks": [\n')
        f.write(",\n".join("  " + json.dumps(e) for e in run["benchmarks"]))
        f.write("\n ]}\n")

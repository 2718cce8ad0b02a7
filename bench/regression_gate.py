#!/usr/bin/python3
"""The benchmark regression gate (bench/README.md, "Regression gate").

A gate run is one Google Benchmark JSON file (so compare.py reads it) holding
  * the short mode of allocator_latency (fixed work: two passes over every problem set), whose
    entries carry the deterministic census counters (iterations, counted allocations) and the
    latency ratios to the in-run baselines, and
  * one entry "instructions/<allocator>/<set>" per callgrind window of allocator_instructions,
    whose real_time and cpu_time are instructions per solve (time_unit "ns" only because
    compare.py wants one): compare.py then A/Bs instruction counts as it A/Bs times.

Rules, against the committed baseline (data/baselines/bench_gate.json):
  an allocator claiming allocation_free makes 0 heap allocations per solve (absolute);
  deterministic counters may not grow by more than 2 % (--deterministic-tolerance):
      instructions_per_solve, iterations_median, iterations_max, iterations_mean,
      allocations_per_solve, allocations_max, unusable_share (growth from 0 is a regression);
  timing ratios may not grow by more than 25 % (--ratio-tolerance): per allocator, the
      geometric mean over its sets of the growth of p50_per_<baseline> (gated by default);
      per benchmark, p50_per_<baseline> and p99_per_<baseline> (reported by default, gated
      with --strict: on a quiet, pinned machine only), <baseline> = llt_solve_only for warm
      trajectories, llt_factor_solve otherwise (cold sets, vehicles);
  a baseline entry missing from the run is a regression (unless --allow-missing); a new one is
  listed. saturated_share, exact_share and best_effort_share are shown when they move.

Exit status: 0 no regression, 1 regression, 2 bad input or a failed measurement.

  /usr/bin/python3 bench/regression_gate.py check  --build build/release   (--strict)
  /usr/bin/python3 bench/regression_gate.py record --build build/release
  /usr/bin/python3 bench/regression_gate.py measure --build build/release --out run.json
  /usr/bin/python3 bench/regression_gate.py compare data/baselines/bench_gate.json run.json

Standard library only (the system python, /usr/bin/python3).
"""

import argparse
import copy
import math
import os
import sys

# The run files and the measurement, re-exported: callers use this module alone.
from gate_runs import GateError, benchmark_key, entries_of, load_run, reference_baseline, write_run  # noqa: F401
from gate_measure import (allocator_of, measure, parse_callgrind_dumps, peer_allocators,  # noqa: F401
                          without_peers)

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_BASELINE = os.path.join(REPO, "data", "baselines", "bench_gate.json")

DETERMINISTIC = ("instructions_per_solve", "iterations_median", "iterations_max",
                 "iterations_mean", "allocations_per_solve", "allocations_max",
                 "unusable_share")
INFORMATIONAL = ("saturated_share", "exact_share", "best_effort_share")
DEFAULT_DETERMINISTIC_TOLERANCE = 0.02
DEFAULT_RATIO_TOLERANCE = 0.25


# ----------------------------------------------------------------------------- comparing

def growth(old, new):
    """Relative growth; infinite when a zero grows."""
    if old == 0:
        return 0.0 if new == 0 else float("inf")
    return (new - old) / abs(old)


def ratio_summary(baseline, run, ratio_tolerance, mode):
    """Per allocator: the geometric mean, over its problem sets, of new/old p50 ratio.

    One allocator made slower is slower on all its sets, while a noisy machine moves single
    sets up and others down; on a loaded 2-core machine two runs of one build agreed to within
    a few % here, single sets to within +100 %. Allocators that do not claim to be
    allocation-free (the Ceres reference, whose time is mostly the heap's) are only reported.
    """
    logs = {}
    for key, old_entry in baseline.items():
        new_entry = run.get(key)
        counter = f"p50_per_{reference_baseline(key)}"
        if new_entry is None or counter not in old_entry or counter not in new_entry:
            continue
        old, new = float(old_entry[counter]), float(new_entry[counter])
        if old <= 0 or new <= 0:
            continue
        allocator = key.split("/")[0]
        gated = old_entry.get("allocation_free_claimed", 1) == 1
        logs.setdefault((allocator, gated), []).append(math.log(new / old))
    rows = []
    for (allocator, gated), values in sorted(logs.items()):
        g = math.exp(sum(values) / len(values)) - 1.0
        if abs(g) < 1e-12:
            continue
        if g > ratio_tolerance:
            verdict = "REGRESSION" if mode == "gate" and gated else "report"
        elif g < -ratio_tolerance:
            verdict = "improved"
        else:
            verdict = "moved"
        rows.append((f"{allocator} (geometric mean of {len(values)} sets)",
                     "p50_per_baseline", 1.0, 1.0 + g, g, ratio_tolerance, verdict))
    return rows


def compare(baseline, run, deterministic_tolerance=DEFAULT_DETERMINISTIC_TOLERANCE,
            ratio_tolerance=DEFAULT_RATIO_TOLERANCE, ratios="gate", deterministic="gate",
            allow_missing=False, summary="gate"):
    """Rows (benchmark, counter, old, new, growth, limit, verdict) of everything that moved.

    verdict: "REGRESSION", "improved", "moved" (within its limit), "report" (a timing ratio
    beyond its limit in report mode), "info", "missing", "new".
    """
    rows = []
    for key in sorted(baseline):
        old_entry = baseline[key]
        new_entry = run.get(key)
        if new_entry is None:
            if not allow_missing:
                rows.append((key, "-", None, None, None, None, "missing"))
            continue
        checks = []
        if deterministic != "skip":
            checks += [(c, deterministic_tolerance, deterministic) for c in DETERMINISTIC]
        if ratios != "skip":
            base = reference_baseline(key)
            checks += [(f"p50_per_{base}", ratio_tolerance, ratios),
                       (f"p99_per_{base}", ratio_tolerance, ratios)]
        checks += [(c, None, "info") for c in INFORMATIONAL]
        for counter, limit, mode in checks:
            if counter not in old_entry:
                continue
            old = float(old_entry[counter])
            if counter not in new_entry:
                rows.append((key, counter, old, None, None, limit,
                             "missing" if mode == "gate" else "info"))
                continue
            new = float(new_entry[counter])
            g = growth(old, new)
            if g == 0.0 or (limit is None and abs(g) < 1e-9):
                continue
            if mode == "info":
                verdict = "info"
            elif g > limit:
                verdict = "REGRESSION" if mode == "gate" else "report"
            elif g < -limit:
                verdict = "improved"
            else:
                verdict = "moved"
            rows.append((key, counter, old, new, g, limit, verdict))
    for key in sorted(set(run) - set(baseline)):
        rows.append((key, "-", None, None, None, None, "new"))
    if deterministic != "skip":
        # Absolute, whatever the baseline says: an allocator that claims to be allocation-free
        # makes no heap allocation in a cycle.
        for key in sorted(run):
            entry = run[key]
            if entry.get("allocation_free_claimed") != 1:
                continue
            for counter in ("allocations_per_solve", "allocations_max"):
                if float(entry.get(counter, 0)) > 0 and not any(
                        r[0] == key and r[1] == counter and r[6] == "REGRESSION" for r in rows):
                    rows.append((key, counter, 0.0, float(entry[counter]), float("inf"), 0.0,
                                 "REGRESSION" if deterministic == "gate" else "report"))
    if summary != "skip":
        rows += ratio_summary(baseline, run, ratio_tolerance, summary)
    return rows


ORDER = {"REGRESSION": 0, "missing": 1, "report": 2, "improved": 3, "moved": 4, "new": 5, "info": 6}


def format_number(value):
    if value is None:
        return "-"
    if value == int(value) and abs(value) < 1e12:
        return str(int(value))
    return f"{value:.4g}"


def print_table(rows, out=None, max_rows=40):
    """What moved, regressions first; `moved`/`info` rows beyond max_rows are summarised."""
    out = out or sys.stdout
    rows = sorted(rows, key=lambda r: (ORDER[r[6]], r[0], r[1]))
    header = ("verdict", "benchmark", "counter", "baseline", "run", "change", "limit")
    table = []
    for key, counter, old, new, g, limit, verdict in rows:
        change = "-" if g is None else ("+inf" if g == float("inf") else f"{100 * g:+.1f}%")
        table.append((verdict, key, counter, format_number(old), format_number(new), change,
                      "-" if limit is None else f"{100 * limit:.0f}%"))
    # Regressions, and the per-allocator summaries, are always shown; the rest up to max_rows.
    summaries = [r for r in table if "(geometric mean" in r[1]]
    table = [r for r in table if r[0] in ("REGRESSION", "missing")] + summaries + \
        [r for r in table if r[0] not in ("REGRESSION", "missing") and r not in summaries]
    must_show = sum(1 for r in table if r[0] in ("REGRESSION", "missing")) + len(summaries)
    shown = table[:max(max_rows, must_show)]
    if not shown:
        print("nothing moved", file=out)
        return
    widths = [max(len(h), *(len(r[i]) for r in shown)) for i, h in enumerate(header)]
    line = "  ".join(h.ljust(w) for h, w in zip(header, widths))
    print(line, file=out)
    print("-" * len(line), file=out)
    for r in shown:
        print("  ".join(c.ljust(w) for c, w in zip(r, widths)), file=out)
    if len(table) > len(shown):
        print(f"... {len(table) - len(shown)} more rows (improved, moved within limits, new or"
              " informational)", file=out)


def summarize(rows):
    counts = {}
    for r in rows:
        counts[r[6]] = counts.get(r[6], 0) + 1
    return counts


def add_new_entries(baseline, run):
    """The baseline with the run's entries whose keys it lacks appended: the entries it holds
    stay byte for byte (they were measured on their own, quieter, machine state), and the
    context lists the addition (when, from which commit, which keys). For a new allocator on a
    shared machine: its instruction counts are deterministic, its ratios relative to the same
    run's baselines. Returns (baseline, added keys)."""
    merged = copy.deepcopy(baseline)
    held = set(entries_of(baseline, "baseline"))
    added = [e for e in run["benchmarks"] if benchmark_key(e) not in held]
    merged["benchmarks"] += added
    keys = sorted({benchmark_key(e) for e in added})
    if keys:
        merged["context"].setdefault("ftalloc_gate_additions", []).append({
            "created_utc": run["context"].get("ftalloc_gate", {}).get("created_utc"),
            "ftalloc_git_commit": run["context"].get("ftalloc_git_commit"),
            "load_avg": run["context"].get("load_avg"),
            "entries": len(keys),
            "allocators": sorted({k.split("/")[1] if k.startswith("instructions/") else k.split("/")[0]
                                  for k in keys}),
        })
    return merged, keys


# ----------------------------------------------------------------------------- commands

def add_compare_options(parser):
    parser.add_argument("--deterministic-tolerance", type=float,
                        default=DEFAULT_DETERMINISTIC_TOLERANCE,
                        help="allowed growth of iterations, allocations, instructions (0.02)")
    parser.add_argument("--ratio-tolerance", type=float, default=DEFAULT_RATIO_TOLERANCE,
                        help="allowed growth of the p50/p99 ratios to the in-run baselines (0.25)")
    parser.add_argument("--ratios", choices=("gate", "report", "skip"), default="report",
                        help="per-benchmark p50/p99 ratios: gate, report (default) or leave out")
    parser.add_argument("--strict", action="store_const", dest="ratios", const="gate",
                        help="gate on every benchmark's p50 and p99 ratio (a quiet machine only)")
    parser.add_argument("--ratio-summary", choices=("gate", "report", "skip"), default="gate",
                        help="the per-allocator geometric mean of the p50 ratios' growth")
    parser.add_argument("--deterministic", choices=("gate", "report", "skip"), default="gate")
    parser.add_argument("--allow-missing", action="store_true",
                        help="a baseline entry absent from the run is not a regression")
    parser.add_argument("--max-rows", type=int, default=40,
                        help="rows beyond the regressions and per-allocator summaries (40)")


def add_measure_options(parser):
    parser.add_argument("--build", default=os.path.join(REPO, "build", "release"),
                        help="the release build directory (default build/release)")
    parser.add_argument("--cpu", type=int, default=1, help="pin to this CPU with taskset (1)")
    parser.add_argument("--no-latency", action="store_true", help="callgrind only")
    parser.add_argument("--no-callgrind", action="store_true", help="short latency run only")
    parser.add_argument("--benchmark-filter", help="passed to allocator_latency")


def do_measure(args):
    extra = [f"--benchmark_filter={args.benchmark_filter}"] if args.benchmark_filter else []
    return measure(args.build, args.cpu, not args.no_latency, not args.no_callgrind, extra)


def provenance_notes(baseline_context, run_context):
    """What differs between the two runs' tool chains: instruction counts follow the compiler,
    valgrind and (through glibc's CPU-specific routines) the CPU."""
    notes = []
    for field in ("ftalloc_compiler", "host_name", "num_cpus", "mhz_per_cpu"):
        a, b = baseline_context.get(field), run_context.get(field)
        if a is not None and b is not None and a != b:
            notes.append(f"note: {field} differs (baseline {a!r}, run {b!r})")
    a = baseline_context.get("ftalloc_gate", {}).get("valgrind")
    b = run_context.get("ftalloc_gate", {}).get("valgrind")
    if a and b and a != b:
        notes.append(f"note: valgrind differs (baseline {a!r}, run {b!r})")
    if notes:
        notes.append("note: instruction counts are comparable only on the same tool chain and"
                     " CPU kind; re-record the baseline where that changed")
    return notes


def report_and_exit(baseline_path, run_path_or_data, args, label):
    baseline_data, baseline = load_run(baseline_path)
    if isinstance(run_path_or_data, str):
        run_data, run = load_run(run_path_or_data)
    else:
        run_data, run = run_path_or_data, entries_of(run_path_or_data, label)
    rows = compare(baseline, run, args.deterministic_tolerance, args.ratio_tolerance,
                   args.ratios, args.deterministic, args.allow_missing, args.ratio_summary)
    print(f"regression gate: {label} against {baseline_path}")
    print(f"limits: deterministic counters +{100 * args.deterministic_tolerance:.0f}% "
          f"({args.deterministic}), timing ratios +{100 * args.ratio_tolerance:.0f}% "
          f"(per benchmark: {args.ratios}; per-allocator geometric mean: {args.ratio_summary})")
    for note in provenance_notes(baseline_data.get("context", {}), run_data.get("context", {})):
        print(note)
    print_table(rows, max_rows=args.max_rows)
    counts = summarize(rows)
    failures = counts.get("REGRESSION", 0) + counts.get("missing", 0)
    moved = ", ".join(f"{v} {k}" for k, v in sorted(counts.items(), key=lambda kv: ORDER[kv[0]]))
    print(f"{len(baseline)} benchmarks in the baseline; {moved or 'nothing moved'}")
    if failures:
        print(f"FAIL: {failures} regressions")
        return 1
    if any(r[6] == "improved" and r[1] in DETERMINISTIC for r in rows):
        print("PASS (some counters improved: re-record the baseline to lock the gain in:"
              " /usr/bin/python3 bench/regression_gate.py record)")
    else:
        print("PASS")
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    p = commands.add_parser("compare", help="compare a run file against a baseline file")
    p.add_argument("baseline")
    p.add_argument("run")
    add_compare_options(p)
    p = commands.add_parser("measure", help="make a gate run (short latency + callgrind)")
    add_measure_options(p)
    p.add_argument("--out", required=True)
    p = commands.add_parser("check", help="measure, then compare against the baseline")
    add_measure_options(p)
    add_compare_options(p)
    p.add_argument("--baseline", default=DEFAULT_BASELINE)
    p.add_argument("--keep", help="also write the run to this file")
    p = commands.add_parser("record", help="measure and write the baseline")
    add_measure_options(p)
    p.add_argument("--baseline", default=DEFAULT_BASELINE)
    p.add_argument("--only-new", action="store_true",
                   help="keep every entry the baseline holds; add only the run's entries it lacks"
                        " (a new allocator), listed in context.ftalloc_gate_additions")
    args = parser.parse_args(argv)

    try:
        if args.command == "compare":
            return report_and_exit(args.baseline, args.run, args, args.run)
        run = do_measure(args)
        if args.command == "measure" or (args.command == "check" and args.keep):
            path = args.out if args.command == "measure" else args.keep
            write_run(path, run)
            print(f"wrote {path} ({len(run['benchmarks'])} entries, "
                  f"{run['context']['ftalloc_gate']['seconds']} s)")
            if args.command == "measure":
                return 0
        if args.command == "record":
            if run["context"]["ftalloc_gate"]["slowdown"] != "none":
                raise GateError("refusing to record a baseline with FTALLOC_BENCH_SLOWDOWN set")
            os.makedirs(os.path.dirname(os.path.abspath(args.baseline)), exist_ok=True)
            if args.only_new:
                baseline, _ = load_run(args.baseline)
                merged, keys = add_new_entries(baseline, run)
                write_run(args.baseline, merged)
                print(f"added {len(keys)} entries to {os.path.relpath(args.baseline)} "
                      f"(now {len(merged['benchmarks'])}); commit it")
                return 0
            write_run(args.baseline, run)
            print(f"recorded {os.path.relpath(args.baseline)}: {len(run['benchmarks'])} entries "
                  f"in {run['context']['ftalloc_gate']['seconds']} s; commit it")
            return 0
        return report_and_exit(args.baseline, run, args, "this build")
    except GateError as error:
        print(f"regression gate: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

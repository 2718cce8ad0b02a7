#!/usr/bin/python3
"""The deployment table: every allocator's image on a Cortex-M target, from image_run.py's
results (embedded/README.md, "The deployment table").

  table   one target: a Markdown table on standard output, its JSON (the report's input) and
          its instructions per solve as a regression-gate run (bench/regression_gate.py);
  ship    the targets' JSON merged, with provenance, into the file the report reads
          (data/deployment/cortex_m.json).

  /usr/bin/python3 embedded/deployment.py table --target cortex-m7 \\
      --results build/cortex-m7/embedded/results --out build/cortex-m7/embedded/deployment.json \\
      --gate-run build/cortex-m7/embedded/gate_run.json
  /usr/bin/python3 embedded/deployment.py ship build/cortex-m7/embedded/deployment.json \\
      build/cortex-m4/embedded/deployment.json --out data/deployment/cortex_m.json

A recommendation per part names one allocator among those that claim a problem class (min-norm,
SLS, WLS), claim allocation_free, agreed with the host on every problem, and fit the part: of
those within the budget of an allocation module (32 KB of its own flash, 16 KB RAM), if any, the
one with the fewest instructions per solve at the 99th percentile. The fastest that fits is named
beside it when that one is beyond the budget.
Standard library only.
"""

import argparse
import datetime
import glob
import json
import os
import platform
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import answers  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HOST_ANSWERS = os.path.join(REPO, "embedded", "problem_set", "host_answers.txt")
BUDGET = {"flash_bytes": 32 * 1024, "ram_bytes": 16 * 1024}
TARGETS = {
    "cortex-m7": {"board": "mps2-an500", "flags": "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard",
                  "parts": [("STM32F7 (Cortex-M7, 512 KB RAM, 2 MB flash)", 512 * 1024, 2048 * 1024),
                            ("STM32H7 (Cortex-M7, 1 MB RAM, 2 MB flash)", 1024 * 1024, 2048 * 1024)]},
    "cortex-m4": {"board": "mps2-an386", "flags": "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard",
                  "parts": [("STM32F4 (Cortex-M4F, 192 KB RAM, 1 MB flash)", 192 * 1024, 1024 * 1024)]},
}


def load_results(directory):
    with open(os.path.join(directory, "none.json")) as f:
        harness = json.load(f)
    rows = []
    for path in sorted(glob.glob(os.path.join(directory, "*.json")), key=lambda p: os.path.basename(p)):
        name = os.path.basename(path)
        if name == "none.json":
            continue
        with open(path) as f:
            rows.append((int(name.split(".")[0]), json.load(f)))
    return harness, [row for _, row in sorted(rows, key=lambda r: r[0])]


def with_traits(rows):
    """Each row with the class and precision the host answers record for its allocator."""
    _, allocators = answers.load_host_answers(HOST_ANSWERS)
    for row in rows:
        traits = allocators[row["allocator"]]
        row["solves"] = traits["solves"]
        row["float32"] = traits["epsilon"] > 1e-10
    return rows


def within_budget(row):
    """Whether an allocator fits the budget of an allocation module: its own flash (the image's
    less the harness's) and its RAM (static + heap + stack)."""
    return row["allocator_flash_bytes"] <= BUDGET["flash_bytes"] and row["ram_bytes"] <= BUDGET["ram_bytes"]


def speed(row):
    return (row["instructions"]["p99"], row["ram_bytes"])


def recommend(parts, rows):
    """Per part, among the allocators that claim a problem class, claim allocation_free, agree with
    the host on every problem and fit the part: those within the module budget first, then the
    fewest instructions per solve at p99. The fastest that fits is named too when it is beyond
    the budget."""
    candidates = [r for r in rows if r["solves"] in ("min-norm", "sls", "wls") and r["allocation_free"]
                  and r.get("disagreements", 1) == 0]
    out = []
    for part, ram, flash in parts:
        fitting = [r for r in candidates if r["ram_bytes"] <= ram and r["flash_bytes"] <= flash]
        entry = {"part": part, "ram_bytes": ram, "flash_bytes": flash,
                 "fitting": [r["allocator"] for r in fitting]}
        if fitting:
            within = [r for r in fitting if within_budget(r)]
            best = min(within or fitting, key=speed)
            entry.update({"recommended": best["allocator"], "within_budget": within_budget(best),
                          "why": why(best, fitting, within)})
            fastest = min(fitting, key=speed)
            if fastest is not best:
                entry["fastest"] = {k: fastest[k] for k in ("allocator", "allocator_flash_bytes", "ram_bytes")}
                entry["fastest"]["p99"] = fastest["instructions"]["p99"]
        out.append(entry)
    return out


def why(best, fitting, within):
    pool = (f"the {len(within)} of {len(fitting)} within the module budget" if within
            else f"the {len(fitting)}, none within the module budget")
    text = (f"fewest instructions per solve at p99 ({best['instructions']['p99']}) of {pool} "
            f"(allocation-free, claiming a problem class, agreeing with the host); "
            f"{best['allocator_flash_bytes'] / 1024:.1f} KB flash, {best['ram_bytes'] / 1024:.1f} KB RAM")
    fastest = min(fitting, key=speed)
    if fastest is not best:
        ratio = best["instructions"]["p99"] / fastest["instructions"]["p99"]
        text += (f"; {fastest['allocator']} takes {ratio:.2f}x fewer at p99 ({fastest['instructions']['p99']}) "
                 f"with {fastest['allocator_flash_bytes'] / 1024:.1f} KB flash, "
                 f"{fastest['ram_bytes'] / 1024:.1f} KB RAM")
    return text


def markdown(target, document):
    lines = [f"Deployment on {target} ({document['board']}, {document['flags']}): "
             f"{document['problems']} problems; the harness image alone is "
             f"{document['harness']['flash_bytes']} B flash, {document['harness']['static_ram_bytes']} B static RAM.",
             "",
             "| allocator | precision | class | flash (allocator) | flash (image) | RAM (static + heap + stack) | "
             "stack | instructions median | p99 | max | agrees with host |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in document["allocators"]:
        i = r["instructions"]
        lines.append(f"| {r['allocator']} | {'float' if r['float32'] else 'double'} | {r['solves']} | "
                     f"{r['allocator_flash_bytes']} | {r['flash_bytes']} | {r['ram_bytes']} | {r['stack_bytes']} | "
                     f"{i['median']} | {i['p99']} | {i['max']} | "
                     f"{'yes' if r.get('disagreements') == 0 else 'NO'} |")
    lines.append("")
    for rec in document["recommendation"]:
        if "recommended" in rec:
            budget = "within" if rec["within_budget"] else "beyond"
            lines.append(f"- fits an {rec['part']}: {rec['recommended']} ({budget} the 32 KB flash / 16 KB RAM "
                         f"budget) — {rec['why']}")
        else:
            lines.append(f"- {rec['part']}: no allocator qualifies")
    return "\n".join(lines)


def gate_run(target, document):
    """Google Benchmark JSON: one entry per allocator and set, instructions per solve (mean)."""
    benchmarks = []
    for r in document["allocators"]:
        for set_name, s in r["instructions_by_set"].items():
            benchmarks.append({"name": f"{target}/{r['allocator']}/{set_name}", "run_type": "iteration",
                               "iterations": s["solves"], "real_time": s["mean"], "cpu_time": s["mean"],
                               "time_unit": "ns", "instructions_per_solve": s["mean"]})
    return {"context": {"ftalloc_compiler": tool_version("arm-none-eabi-gcc"),
                        "ftalloc_gate": {"qemu": tool_version("qemu-system-arm"), "target": target}},
            "benchmarks": benchmarks}


def tool_version(tool):
    try:
        return subprocess.run([tool, "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    except (OSError, IndexError):
        return None


def table(args):
    harness, rows = load_results(args.results)
    rows = with_traits(rows)
    spec = TARGETS[args.target]
    document = {"target": args.target, "board": spec["board"], "flags": spec["flags"],
                "problems": harness["problems"],
                "harness": {k: harness[k] for k in ("flash_bytes", "static_ram_bytes")},
                "allocators": rows, "recommendation": recommend(spec["parts"], rows)}
    with open(args.out, "w") as f:
        json.dump(document, f, indent=1)
    sys.path.insert(0, os.path.join(REPO, "bench"))
    from gate_runs import write_run
    write_run(args.gate_run, gate_run(args.target, document))
    print(markdown(args.target, document))
    failing = [r["allocator"] for r in rows if r.get("disagreements") != 0]
    return 1 if failing or not rows else 0


def provenance():
    with open(os.path.join(REPO, "CMakeLists.txt")) as f:
        version = re.search(r"project\(ftalloc VERSION (\S+)", f.read()).group(1)
    commit = subprocess.run(["git", "-C", REPO, "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    return {"ftalloc_version": version, "git_commit": commit or "unknown",
            "machine": f"{platform.machine()} host, {platform.node()}",
            "created_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
            "compiler": tool_version("arm-none-eabi-gcc"), "emulator": tool_version("qemu-system-arm")}


def ship(args):
    targets = []
    for path in args.inputs:
        with open(path) as f:
            targets.append(json.load(f))
    document = {"format": "ftalloc-deployment/1", "provenance": provenance(),
                "budget": BUDGET, "targets": targets}
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as f:
        json.dump(document, f, indent=1)
        f.write("\n")
    print(f"wrote {args.out}: {', '.join(t['target'] for t in targets)}")
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    p = commands.add_parser("table")
    p.add_argument("--target", required=True, choices=sorted(TARGETS))
    p.add_argument("--results", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--gate-run", required=True)
    p = commands.add_parser("ship")
    p.add_argument("inputs", nargs="+")
    p.add_argument("--out", required=True)
    args = parser.parse_args(argv)
    return table(args) if args.command == "table" else ship(args)


if __name__ == "__main__":
    sys.exit(main())

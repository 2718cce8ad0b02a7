"""The regression gate's measurement: the short mode of allocator_latency and the callgrind
windows of allocator_instructions, pinned, as one run (bench/regression_gate.py, "measure").
Standard library only."""

import datetime
import glob
import json
import os
import re
import shutil
import subprocess
import tempfile
import time

from gate_runs import GateError, benchmark_key


def find_binary(build, name):
    path = os.path.join(build, "bench", name)
    if not os.access(path, os.X_OK):
        raise GateError(f"{path} is missing: build it (cmake --build {build} --target {name})")
    return path


def pinned(command, cpu):
    """`taskset -c cpu command` when taskset exists and the CPU is ours; else unpinned."""
    if cpu is None or shutil.which("taskset") is None:
        return command, "unpinned"
    if cpu not in os.sched_getaffinity(0):
        return command, "unpinned"
    return ["taskset", "-c", str(cpu)] + command, f"cpu {cpu}"


def run_latency(build, cpu, extra_args):
    binary = find_binary(build, "allocator_latency")
    with tempfile.TemporaryDirectory() as directory:
        out = os.path.join(directory, "latency.json")
        command, where = pinned([binary, "--ftalloc_mode=short", f"--benchmark_out={out}",
                                 "--benchmark_out_format=json"] + extra_args, cpu)
        result = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                text=True)
        if result.returncode != 0:
            raise GateError(f"{' '.join(command)} failed ({result.returncode}):\n{result.stderr}")
        with open(out) as f:
            return json.load(f), where


DUMP_PATTERN = re.compile(r"^desc: Trigger: Client Request: ftalloc\|(.+)\|solves=(\d+)\s*$")


def parse_callgrind_dumps(directory):
    """{"<allocator>/<set>": (instructions, solves)} from the dumps of allocator_instructions."""
    windows = {}
    for path in glob.glob(os.path.join(directory, "callgrind.out*")):
        name, solves, total = None, None, None
        with open(path, errors="replace") as f:
            for line in f:
                match = DUMP_PATTERN.match(line)
                if match:
                    name, solves = match.group(1), int(match.group(2))
                elif line.startswith("totals:") or (total is None and line.startswith("summary:")):
                    total = int(line.split()[1])
        if name is not None and total is not None:
            windows[name] = (total, solves)
    return windows


def run_callgrind(build, cpu):
    if shutil.which("valgrind") is None:
        raise GateError("valgrind is not installed (scripts/setup.sh installs it)")
    binary = find_binary(build, "allocator_instructions")
    with tempfile.TemporaryDirectory() as directory:
        command, _ = pinned(["valgrind", "--tool=callgrind", "--collect-atstart=no",
                             f"--callgrind-out-file={directory}/callgrind.out", binary], cpu)
        result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if result.returncode != 0:
            raise GateError(f"{' '.join(command)} failed ({result.returncode}):\n{result.stderr[-4000:]}")
        expected = json.loads(result.stdout)["windows"]
        windows = parse_callgrind_dumps(directory)
    missing = [w for w in expected if w.split("|")[1] not in windows]
    if missing:
        raise GateError(f"callgrind wrote no dump for {len(missing)} windows, e.g. {missing[0]}")
    entries = []
    for name in sorted(windows):
        instructions, solves = windows[name]
        per_solve = instructions / max(1, solves)
        entries.append({
            "name": f"instructions/{name}", "run_name": f"instructions/{name}",
            "run_type": "iteration", "repetitions": 1, "repetition_index": 0, "threads": 1,
            "iterations": solves, "real_time": per_solve, "cpu_time": per_solve,
            "time_unit": "ns", "instructions_per_solve": per_solve,
            "instructions": instructions, "solves": solves,
        })
    return entries


def peer_allocators(build):
    """The peer solvers' allocators of a -DFTALLOC_PEERS=ON build, whose names peers/CMakeLists.txt
    writes into the build; empty otherwise. The gate covers ftalloc's own allocators only."""
    try:
        with open(os.path.join(build, "peers", "peer_allocators.txt")) as f:
            names = {line.strip() for line in f if line.strip()}
    except FileNotFoundError:
        return set()
    bad = [n for n in names if not re.fullmatch(r"[a-z0-9-]+", n)]
    if bad:
        raise GateError(f"{build}/peers/peer_allocators.txt: not an allocator name: {bad[0]!r}")
    return names


def allocator_of(key):
    """The allocator of a gate key: "<allocator>/<set>/..." or "instructions/<allocator>/<set>"."""
    parts = key.split("/")
    return parts[1] if parts[0] == "instructions" and len(parts) > 1 else parts[0]


def without_peers(run, peers):
    """The run with the peers' entries left out (they have no baseline and are not gated)."""
    run["benchmarks"] = [e for e in run["benchmarks"] if allocator_of(benchmark_key(e)) not in peers]
    return run


def measure(build, cpu=1, latency=True, callgrind=True, latency_args=()):
    started = time.monotonic()
    peers = peer_allocators(build)
    latency_args = list(latency_args)
    if peers and not any(a.startswith("--benchmark_filter=") for a in latency_args):
        # Google Benchmark's negative filter: the peers are not timed at all.
        # (Names are [a-z0-9-]: Google Benchmark's regex rejects Python's escape of "-".)
        latency_args.append("--benchmark_filter=-^(" + "|".join(sorted(peers)) + ")/")
    if latency:
        run, where = run_latency(build, cpu, latency_args)
    else:
        run, where = {"context": {}, "benchmarks": []}, "not run"
    if callgrind:
        run["benchmarks"] += run_callgrind(build, cpu)
    if peers:
        without_peers(run, peers)
    valgrind = "not run"
    if callgrind:
        valgrind = subprocess.run(["valgrind", "--version"], stdout=subprocess.PIPE,
                                  text=True).stdout.strip()
    run["context"]["ftalloc_gate"] = {
        "valgrind": valgrind,
        "created_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "latency_run": where,
        "callgrind": callgrind,
        "slowdown": os.environ.get("FTALLOC_BENCH_SLOWDOWN", "none") or "none",
        "seconds": round(time.monotonic() - started, 1),
    }
    return run

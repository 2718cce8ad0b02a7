#!/usr/bin/python3
"""ftalloc side by side with the peer solvers (-DFTALLOC_PEERS=ON), in one run.

Runs allocator_latency pinned to one CPU on the peers' regimes — warm trajectory on a fixed B,
cold demands on a fixed B, a new B every solve, a trajectory through a fault — at every size, for
ftalloc's WLS allocators and the peers' (every peer's timed call forms its QP from B and τ, as
its user must; H is formed again only when B, the weights or the free set change), then
allocator_agreement against active-set-wls, and prints one Markdown table: median, p99, p99.9
and max per solve (the median of the repetitions' values), ftalloc's ratio to every peer (to its
whole allocate() and to its solver call alone, peer_solve_*_ns), and
whether each peer's answers agree (a peer whose objective exceeds ftalloc's by more than 1e-6
relative, or that leaves demands unusable, is marked: a faster wrong answer does not win).

  /usr/bin/python3 bench/peer_table.py --build build/peers [--repetitions 3] [--cpu 1]
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression_gate as gate  # noqa: E402

SIZES = ["(3,4)", "(5,8)", "(6,8)", "(6,16)", "(6,32)"]
# regime: (set prefix, ftalloc's allocator, the peers' allocators in that regime)
REGIMES = {
    "warm trajectory, fixed B": ("warm-trajectory", "warm-active-set-wls",
                                 ["warm-daqp-wls", "qpmad-wls", "warm-qpoases-wls", "warm-osqp-wls"]),
    "cold, fixed B": ("cold-set", "active-set-wls", ["daqp-wls", "qpmad-wls", "qpoases-wls", "osqp-wls"]),
    "cold, B new every solve": ("cold-new-b", "active-set-wls", ["daqp-wls", "qpmad-wls", "qpoases-wls", "osqp-wls"]),
    "fault trajectory": ("fault-trajectory", "warm-active-set-wls",
                         ["warm-daqp-wls", "qpmad-wls", "warm-qpoases-wls", "warm-osqp-wls"]),
}
OBJECTIVE_TOLERANCE = 1e-6


def run_latency(build, allocators, repetitions, cpu, out):
    # Google Benchmark's POSIX regex: the names hold only [a-z0-9-], nothing to escape.
    names = "|".join(sorted(allocators))
    sets = "|".join(prefix for prefix, _, _ in REGIMES.values())
    command = [os.path.join(build, "bench", "allocator_latency"),
               f"--benchmark_filter=^({names})/({sets})/",
               f"--benchmark_repetitions={repetitions}", "--benchmark_out_format=json",
               f"--benchmark_out={out}", "--benchmark_min_time=0.2"]
    if cpu is not None and shutil.which("taskset"):
        command = ["taskset", "-c", str(cpu)] + command
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    _, entries = gate.load_run(out)
    return entries


def run_agreement(build, peers):
    command = [os.path.join(build, "bench", "allocator_agreement"), "--reference", "active-set-wls",
               "--allocators", "^(" + "|".join(re.escape(p) for p in sorted(peers)) + ")$",
               "--sets", "^(" + "|".join(re.escape(prefix) for prefix, _, _ in REGIMES.values()) + ")/"]
    lines = subprocess.run(command, check=True, capture_output=True, text=True).stdout.splitlines()
    return {(r["set"], r["allocator"]): r for r in map(json.loads, lines)}


def solve_alone(mine, theirs):
    """The peer's solver call alone (peer_solve_*_ns of allocator_latency) and ftalloc's ratio to it."""
    p50, p99 = theirs.get("peer_solve_p50_ns"), theirs.get("peer_solve_p99_ns")
    if not p50 or not p99:
        return "– | –"
    return f"{p50:.0f} / {p99:.0f} | {mine['p50_ns'] / p50:.2f} · {mine['p99_ns'] / p99:.2f}"


def verdict(agreement):
    if agreement is None:
        return "?"
    if agreement["unusable"] or agreement["objective_excess"] > OBJECTIVE_TOLERANCE:
        return f"✗ J +{agreement['objective_excess']:.1e}, {agreement['unusable']} unusable"
    return "="


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default="build/peers")
    parser.add_argument("--repetitions", type=int, default=3)
    parser.add_argument("--cpu", type=int, default=1, help="CPU to pin to (taskset); -1: none")
    parser.add_argument("--keep", help="also write the latency run (Google Benchmark JSON) here")
    args = parser.parse_args()
    allocators = set()
    for _, ours, peers in REGIMES.values():
        allocators.add(ours)
        allocators.update(peers)
    with tempfile.TemporaryDirectory() as directory:
        out = args.keep or os.path.join(directory, "run.json")
        entries = run_latency(args.build, allocators, args.repetitions, None if args.cpu < 0 else args.cpu, out)
    peers = {p for _, _, ps in REGIMES.values() for p in ps}
    agreement = run_agreement(args.build, peers)
    if not any(k.split("/")[0] in peers for k in entries):
        print("no peer rows: build with -DFTALLOC_PEERS=ON (peers/README.md)", file=sys.stderr)
        return 1
    print("| regime | size | ftalloc p50 / p99 / p99.9 / max ns | peer | peer p50 / p99 ns | "
          "ftalloc/peer p50 | ftalloc/peer p99 | peer's solve alone p50 / p99 ns | "
          "ftalloc/solve alone p50 · p99 | peer's answers |")
    print("|---|---|---|---|---|---:|---:|---|---|---|")
    for regime, (prefix, ours, peer_names) in REGIMES.items():
        for size in SIZES:
            set_name = f"{prefix}/{size}"
            mine = entries.get(f"{ours}/{set_name}")
            if mine is None:
                continue
            ours_text = (f"{ours}: {mine['p50_ns']:.0f} / {mine['p99_ns']:.0f} / {mine['p999_ns']:.0f} / "
                         f"{mine['max_ns']:.0f}")
            for peer in peer_names:
                theirs = entries.get(f"{peer}/{set_name}")
                if theirs is None:
                    continue
                print(f"| {regime} | {size} | {ours_text} | {peer} | {theirs['p50_ns']:.0f} / {theirs['p99_ns']:.0f} | "
                      f"{mine['p50_ns'] / theirs['p50_ns']:.2f} | {mine['p99_ns'] / theirs['p99_ns']:.2f} | "
                      f"{solve_alone(mine, theirs)} | {verdict(agreement.get((set_name, peer)))} |")
                ours_text = "″"
    return 0


if __name__ == "__main__":
    sys.exit(main())

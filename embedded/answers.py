#!/usr/bin/python3
"""The host build's answers to the QEMU images' problem set, and how a target's answers are
judged against them (embedded/README.md, "Answers").

  host_answers.txt lines:
    problem <k> <name> <m> <n> <kappa> <force scale> <gamma> <command range>
    allocator <name> <class> <epsilon> <condition power> <allocation-free>
    answer <name> <k> <status> u <bits...> tau <bits...>

A target's answer to problem k agrees with the host's when
  * both statuses are the same, or one is exact and the other best-effort with the achieved
    demands agreeing (a demand on the boundary of the attainable set, decided by rounding);
  * the achieved demands differ by at most r * force scale on every axis, r = 1024 eps (the
    float allocators' declared demand tolerance; for double, rounding), wherever the rounding
    bound 4 eps kappa^p of the weighted B W^-1/2 is within r (kappa^p beyond that: statuses and
    soundness only, as in the property suites);
  * for an allocator claiming a problem class (min-norm, SLS, WLS), whose commands the problem
    determines: the commands differ by at most 16 m eps kappa^p ||u||_inf + eps range (the
    suites' float command bound, and a rounding floor for u = 0), plus eps gamma ||u||_inf for
    WLS, whose commands along B's null space are determined only to that (README, float32
    allocators). A heuristic's commands follow its decisions (which actuator saturates first,
    by how much), which kappa does not bound: its command difference is reported, not judged.

  /usr/bin/python3 embedded/answers.py host-check --tool build/release/bench/embedded_problem_set \\
      --committed embedded/problem_set
Standard library only.
"""

import argparse
import filecmp
import math
import os
import struct
import subprocess
import sys
import tempfile

EXACT, BEST_EFFORT = 1, 2
STATUS_NAMES = {0: "not-run", 1: "exact", 2: "best-effort", 3: "max-iterations",
                4: "invalid-input", 5: "numerical-failure"}


def from_bits(text):
    return struct.unpack("<d", struct.pack("<Q", int(text, 16)))[0]


def parse_vectors(fields):
    """[... 'u', bits..., 'tau', bits...] -> (u, tau)."""
    u_at, tau_at = fields.index("u"), fields.index("tau")
    return ([from_bits(b) for b in fields[u_at + 1:tau_at]],
            [from_bits(b) for b in fields[tau_at + 1:]])


def load_host_answers(path):
    """(problems, allocators): problems[k] = {name, m, n, kappa, force_scale}; allocators[name]
    = {epsilon, condition_power, allocation_free, answers: {k: (status, u, tau)}}."""
    problems, allocators = [], {}
    with open(path) as f:
        for line in f:
            fields = line.split()
            if not fields or fields[0].startswith("#"):
                continue
            if fields[0] == "problem":
                problems.append({"name": fields[2], "m": int(fields[3]), "n": int(fields[4]),
                                 "kappa": float(fields[5]), "force_scale": float(fields[6]),
                                 "gamma": float(fields[7]), "range": float(fields[8])})
            elif fields[0] == "allocator":
                allocators[fields[1]] = {"solves": fields[2], "epsilon": float(fields[3]),
                                         "condition_power": int(fields[4]),
                                         "allocation_free": fields[5] == "1", "answers": {}}
            elif fields[0] == "answer":
                u, tau = parse_vectors(fields[4:])
                allocators[fields[1]]["answers"][int(fields[2])] = (int(fields[3]), u, tau)
    return problems, allocators


def max_difference(a, b):
    if len(a) != len(b):
        return math.inf
    return max((abs(x - y) if math.isfinite(x) and math.isfinite(y) else (0.0 if x == y else math.inf)
                for x, y in zip(a, b)), default=0.0)


def range_relative_command_difference(host_u, u, problem):
    """|du|_inf over the problem's largest command range (as bench/float_agreement reports)."""
    return max_difference(host_u, u) / max(problem["range"], 1e-300)


def judge(allocator, problem, host, target):
    """Why target's (status, u, tau) disagrees with the host's, or None; second value: whether
    the demands were compared."""
    eps, power = allocator["epsilon"], allocator["condition_power"]
    (host_status, host_u, host_tau), (status, u, tau) = host, target
    r = 1024.0 * eps
    rounding = 4.0 * eps * problem["kappa"] ** power if math.isfinite(problem["kappa"]) else math.inf
    demand_compared = rounding <= r
    dtau = max_difference(host_tau, tau) / max(problem["force_scale"], 1e-300)
    if demand_compared and dtau > r:
        return f"achieved demand differs by {dtau:.3g} of the force scale (limit {r:.3g})", True
    if status != host_status and not ({status, host_status} == {EXACT, BEST_EFFORT} and demand_compared):
        return (f"status {STATUS_NAMES.get(status, status)}, host {STATUS_NAMES.get(host_status, host_status)}",
                demand_compared)
    if len(u) != len(host_u):
        return f"{len(u)} commands, host {len(host_u)}", demand_compared
    if allocator["solves"] in ("min-norm", "sls", "wls") and rounding <= 1e-2:
        norm = max((abs(x) for x in host_u), default=0.0)
        bound = 16.0 * problem["m"] * rounding / 4.0 * norm + eps * problem["range"]
        if allocator["solves"] == "wls":
            bound += eps * problem["gamma"] * norm
        if max_difference(host_u, u) > bound:
            return f"commands differ by {max_difference(host_u, u):.3g} (limit {bound:.3g})", demand_compared
    return None, demand_compared


def host_check(args):
    """The committed problem set and answers are what this build writes."""
    with tempfile.TemporaryDirectory() as fresh:
        subprocess.run([args.tool, fresh], check=True, stdout=subprocess.DEVNULL)
        inc = "problem_set.inc"
        if not filecmp.cmp(os.path.join(fresh, inc), os.path.join(args.committed, inc), shallow=False):
            print(f"{args.committed}/{inc} is not what {args.tool} writes: run it on {args.committed}")
            return 1
        problems, committed = load_host_answers(os.path.join(args.committed, "host_answers.txt"))
        _, current = load_host_answers(os.path.join(fresh, "host_answers.txt"))
    failures = 0
    if sorted(committed) != sorted(current):
        print(f"allocators differ: committed {sorted(committed)}, this build {sorted(current)}")
        return 1
    for name, allocator in committed.items():
        for k, host in allocator["answers"].items():
            why, _ = judge(allocator, problems[k], host, current[name]["answers"][k])
            if why:
                failures += 1
                print(f"{name} on {problems[k]['name']}: {why}")
    print(f"{len(committed)} allocators x {len(problems)} problems: {failures} answers of this build"
          " disagree with the committed ones")
    return 1 if failures else 0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    p = commands.add_parser("host-check", help="the committed files are what this build writes")
    p.add_argument("--tool", required=True)
    p.add_argument("--committed", required=True)
    args = parser.parse_args(argv)
    return host_check(args)


if __name__ == "__main__":
    sys.exit(main())

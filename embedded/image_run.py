#!/usr/bin/python3
"""Runs one image of embedded/ under QEMU and judges it (embedded/README.md).

The image prints (measure_allocator.cpp):
  calibration <instructions> <ticks>      a loop of known length, for instructions per tick
  problems <count>
  allocator <name> <allocation-free>     ("none": the harness image)
  answer <k> <status> <ticks> <stack bytes> <heap calls> <sound> <first of its size> u <bits...> tau <bits...>
  heap_peak <bytes>
  end

It fails when QEMU fails or the output stops early; when an answer is not sound (finite,
within bounds, a failed actuator at 0, a stuck one at its command); when an allocator claiming
allocation_free calls the heap after its first call of a size; or when an answer disagrees
with the host build's (answers.py). It writes the measurements as JSON: flash and static RAM
(arm-none-eabi-size: text + data, data + bss), and less the harness's (--harness), the heap's
and the stack's peaks, and instructions per solve (after the first call of each size, which
sizes the workspace) over the set and per set.

  /usr/bin/python3 embedded/image_run.py --qemu qemu-system-arm --board mps2-an500 \\
      --size arm-none-eabi-size --answers embedded/problem_set/host_answers.txt \\
      --image build/cortex-m7/embedded/allocator_10.elf [--harness none.json] --out 10.json
Standard library only.
"""

import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import answers  # noqa: E402


def run_qemu(qemu, board, image):
    # -icount shift=0: one instruction per nanosecond of virtual time, deterministic.
    command = [qemu, "-M", board, "-nographic", "-monitor", "none", "-serial", "none",
               "-icount", "shift=0", "-semihosting-config", "enable=on,target=native",
               "-kernel", image]
    done = subprocess.run(command, capture_output=True, text=True, timeout=600)
    return done.returncode, done.stdout, done.stderr


def image_sizes(size_tool, image):
    """(flash, static RAM) in bytes: text + data, data + bss."""
    out = subprocess.run([size_tool, image], capture_output=True, text=True, check=True).stdout
    text, data, bss = (int(x) for x in out.splitlines()[1].split()[:3])
    return text + data, data + bss


def parse_output(stdout):
    run = {"answers": {}}
    for line in stdout.splitlines():
        fields = line.split()
        if not fields:
            continue
        if fields[0] == "calibration":
            run["instructions_per_tick"] = int(fields[1]) / int(fields[2])
        elif fields[0] == "problems":
            run["problems"] = int(fields[1])
        elif fields[0] == "allocator":
            run["allocator"], run["allocation_free"] = fields[1], fields[2] == "1"
        elif fields[0] == "answer":
            u, tau = answers.parse_vectors(fields[8:])
            run["answers"][int(fields[1])] = {
                "status": int(fields[2]), "ticks": int(fields[3]), "stack": int(fields[4]),
                "heap_calls": int(fields[5]), "sound": fields[6] == "1", "first_of_size": fields[7] == "1",
                "u": u, "tau": tau}
        elif fields[0] == "heap_peak":
            run["heap_peak"] = int(fields[1])
        elif fields[0] == "end":
            run["ended"] = True
    return run


def quantile(sorted_values, q):
    """The nearest-rank quantile."""
    if not sorted_values:
        return 0
    rank = max(1, -(-len(sorted_values) * q // 1))
    return sorted_values[int(rank) - 1]


def summary(values):
    ordered = sorted(values)
    return {"median": quantile(ordered, 0.5), "p99": quantile(ordered, 0.99), "max": ordered[-1] if ordered else 0,
            "mean": sum(ordered) / len(ordered) if ordered else 0, "solves": len(ordered)}


def set_of(problem_name):
    """The gate's set of a problem: its random family, or "vehicles" for every vehicle's."""
    family = problem_name.split("#")[0]
    return "vehicles" if family.startswith(("vehicle/", "library/")) else family


def judge_answers(run, problems, host):
    """Failure messages, and per-problem instructions and command differences."""
    failures, compared = [], 0
    worst_command = 0.0
    for k, problem in enumerate(problems):
        answer = run["answers"].get(k)
        if answer is None:
            failures.append(f"{problem['name']}: no answer")
            continue
        if not answer["sound"]:
            failures.append(f"{problem['name']}: unsound answer (outside the bounds, not finite, or a removed"
                            " actuator not at its command)")
        if run["allocation_free"] and not answer["first_of_size"] and answer["heap_calls"]:
            failures.append(f"{problem['name']}: {answer['heap_calls']} heap calls after the first call of"
                            " its size, by an allocator claiming allocation_free")
        host_answer = host["answers"][k]
        why, demand_compared = answers.judge(host, problem, host_answer, (answer["status"], answer["u"], answer["tau"]))
        compared += demand_compared
        if why:
            failures.append(f"{problem['name']}: {why}")
        if len(answer["u"]) == len(host_answer[1]):
            worst_command = max(worst_command, answers.range_relative_command_difference(host_answer[1], answer["u"], problem))
    return failures, compared, worst_command


def measurements(run, problems, sizes, harness):
    """Instructions per solve over the calls after the first of each size (the per-cycle cost);
    the first calls, which size the workspace, apart."""
    ipt = run["instructions_per_tick"]
    cycles, first_calls, sets = [], [], {}
    for k, a in sorted(run["answers"].items()):
        count = round(a["ticks"] * ipt)
        if a["first_of_size"]:
            first_calls.append(count)
            continue
        cycles.append(count)
        sets.setdefault(set_of(problems[k]["name"]), []).append(count)
    flash, static_ram = sizes
    result = {"allocator": run["allocator"], "allocation_free": run.get("allocation_free", False),
              "problems": len(problems), "flash_bytes": flash, "static_ram_bytes": static_ram,
              "heap_peak_bytes": run.get("heap_peak", 0),
              "stack_bytes": max((a["stack"] for a in run["answers"].values()), default=0),
              "instructions_per_tick": ipt,
              "instructions": summary(cycles),
              "first_call_instructions": summary(first_calls),
              "instructions_by_set": {name: summary(values) for name, values in sorted(sets.items())}}
    if harness:
        result["allocator_flash_bytes"] = flash - harness["flash_bytes"]
        result["allocator_static_ram_bytes"] = static_ram - harness["static_ram_bytes"]
        result["ram_bytes"] = result["allocator_static_ram_bytes"] + result["heap_peak_bytes"] + result["stack_bytes"]
    return result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    for option in ("--qemu", "--board", "--size", "--answers", "--image", "--out"):
        parser.add_argument(option, required=True)
    parser.add_argument("--harness", help="the harness image's JSON: sizes are reported less its")
    args = parser.parse_args(argv)

    code, stdout, stderr = run_qemu(args.qemu, args.board, args.image)
    run = parse_output(stdout)
    if code != 0 or not run.get("ended"):
        print(stdout[-2000:] + stderr[-2000:])
        print(f"FAIL: {args.image} exited {code}{'' if run.get('ended') else ' before its end'}")
        return 1
    problems, host_answers = answers.load_host_answers(args.answers)
    if run.get("problems") != len(problems):
        print(f"FAIL: the image holds {run.get('problems')} problems, {args.answers} {len(problems)}:"
              " rebuild the image")
        return 1
    harness = None
    if args.harness:
        with open(args.harness) as f:
            harness = json.load(f)
    result = measurements(run, problems, image_sizes(args.size, args.image), harness)
    failures = []
    if run["allocator"] != "none":
        if run["allocator"] not in host_answers:
            print(f"FAIL: {run['allocator']} has no host answers in {args.answers}")
            return 1
        failures, compared, worst = judge_answers(run, problems, host_answers[run["allocator"]])
        result.update({"demands_compared": compared, "worst_command_difference": worst,
                       "disagreements": len(failures)})
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as f:
        json.dump(result, f, indent=1)
    ins = result["instructions"]
    print(f"{run['allocator']} on {args.board}: flash {result['flash_bytes']} B, static RAM"
          f" {result['static_ram_bytes']} B, heap peak {result['heap_peak_bytes']} B, stack"
          f" {result['stack_bytes']} B; instructions per solve median {ins['median']}, p99 {ins['p99']},"
          f" max {ins['max']} over the {ins['solves']} solves after the first of each size")
    for message in failures[:20]:
        print(f"  {message}")
    if failures:
        print(f"FAIL: {len(failures)} of {len(problems)} answers")
        return 1
    if run["allocator"] != "none":
        print(f"PASS: {len(problems)} answers sound and equal to the host's ({compared} with the demands"
              f" compared; largest command difference {worst:.2e} of the command range)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

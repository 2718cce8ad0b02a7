#!/usr/bin/env python3
"""Campaigns at scale: wall time, peak resident memory and records per second of `ftalloc
campaign` over 10^3, 10^4 and 10^5 cases (every allocator) with 1 and 2 worker threads, of a
compressed shard of 10^6 cases (three allocators), and of `campaign merge` over generated shards
of 10^6 cases (every allocator: about 3.4·10^7 records).

Usage (from the repository root, after the release build; nothing else running):
    /usr/bin/python3 bench/campaign_scaling.py [--cases 1000,10000,100000] [--jobs 1,2]
        [--shard-cases 1000000 [--shard-allocators a,b,c]] [--merge-cases 1000000] [--shards 8]
        [--work DIR] [--json OUT]
Prints a markdown table (bench/README.md keeps the last one). Standard library and the python3-
zstandard package only. The generated shards are real records of a 200-case campaign whose case
numbers are rewritten to cover the 10^6 cases: merge checks keys, order, duplicates and
provenance, not that a record is the one its case would draw, so its cost and memory are a real
merge's.
"""
import argparse
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(command):
    """Runs `command`; (wall seconds, peak resident MiB of the child, standard output)."""
    start = time.monotonic()
    child = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.monotonic() - start
    out = child.stdout.read()
    err = child.stderr.read()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"{' '.join(command)} failed:\n{err}")
    return wall, usage.ru_maxrss / 1024.0, out


def records_of(summary_line):
    """'... : N record(s) written, M in FILE' or 'merged ...: N of M record(s)' → N."""
    for marker in (" record(s) written", " of "):
        if marker in summary_line:
            head = summary_line.split(marker)[0]
            return int(head.split()[-1].rstrip(":"))
    raise ValueError(summary_line)


def campaign_row(ftalloc, cases, jobs, work, extra=(), label="campaign"):
    out = os.path.join(work, f"campaign_{cases}_{jobs}.jsonl")
    if os.path.exists(out):
        os.remove(out)
    wall, peak, text = run([ftalloc, "campaign", "--cases", str(cases), "--seed", "1", "--jobs", str(jobs),
                            "--output", out] + list(extra))
    records = records_of(text.splitlines()[0])
    row = {"command": label, "cases": cases, "jobs": jobs, "records": records, "wall_s": wall,
           "peak_mib": peak, "records_per_s": records / wall, "bytes_per_record": os.path.getsize(out) / records}
    print(f"{label} {cases} cases, {jobs} job(s): {wall:.1f} s, {peak:.0f} MiB, {row['bytes_per_record']:.0f} B/record",
          file=sys.stderr)
    os.remove(out)
    return row


def campaign_rows(ftalloc, cases_list, jobs_list, work):
    return [campaign_row(ftalloc, cases, jobs, work) for cases in cases_list for jobs in jobs_list]


def generate_shards(ftalloc, cases, shards, work):
    """Shard files of a `cases`-case campaign of every allocator, zstd-compressed."""
    import zstandard
    template_path = os.path.join(work, "template.jsonl")
    if os.path.exists(template_path):
        os.remove(template_path)
    run([ftalloc, "campaign", "--cases", "200", "--seed", "1", "--output", template_path])
    with open(template_path) as f:
        header = json.loads(f.readline())
        templates = {}
        for line in f:
            record = json.loads(line)
            prefix, rest = line.rstrip("\n").split('"case":', 1)
            suffix = rest[rest.index(","):]
            templates.setdefault(record["case"], []).append((prefix + '"case":', suffix))
    header["campaign"]["cases"] = cases
    paths = []
    for shard in range(shards):
        header["shard"] = {"index": shard, "count": shards}
        path = os.path.join(work, f"generated_{shard}.jsonl.zst")
        with open(path, "wb") as raw, zstandard.ZstdCompressor(level=1).stream_writer(raw) as out:
            out.write((json.dumps(header) + "\n").encode())
            lines = []
            for k in range(shard, cases, shards):
                for prefix, suffix in templates[k % 200]:
                    lines.append(f"{prefix}{k}{suffix}\n")
                if len(lines) > 20000:
                    out.write("".join(lines).encode())
                    lines = []
            out.write("".join(lines).encode())
        paths.append(path)
        print(f"generated shard {shard + 1}/{shards}", file=sys.stderr)
    os.remove(template_path)
    return paths


def merge_row(ftalloc, paths, cases, work):
    out = os.path.join(work, "merged.jsonl.zst")
    wall, peak, text = run([ftalloc, "campaign", "merge", "--compress", "zstd", out] + paths)
    records = records_of(text.splitlines()[0].split(": ", 1)[1])
    row = {"command": "campaign merge", "cases": cases, "jobs": 1, "records": records, "wall_s": wall,
           "peak_mib": peak, "records_per_s": records / wall,
           "bytes_per_record": os.path.getsize(out) / records}
    os.remove(out)
    return row


def table(rows):
    lines = ["| command | cases | jobs | records | wall (s) | peak RSS (MiB) | records/s | bytes/record |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['command']} | {r['cases']:,} | {r['jobs']} | {r['records']:,} | {r['wall_s']:.1f} | "
                     f"{r['peak_mib']:.0f} | {r['records_per_s']:,.0f} | {r['bytes_per_record']:.0f} |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--ftalloc", default=os.path.join(ROOT, "build/release/cli/ftalloc"))
    parser.add_argument("--cases", default="1000,10000,100000")
    parser.add_argument("--jobs", default="1,2")
    parser.add_argument("--shard-cases", type=int, default=1000000,
                        help="one more campaign row of this many cases with --shard-allocators (0: none)")
    parser.add_argument("--shard-allocators", default="pseudo-inverse,redistributed-pseudo-inverse,active-set-wls")
    parser.add_argument("--merge-cases", type=int, default=1000000, help="0: no merge row")
    parser.add_argument("--shards", type=int, default=8)
    parser.add_argument("--work", default="/tmp/ftalloc_campaign_scaling")
    parser.add_argument("--json", help="also write the rows here")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    rows = campaign_rows(args.ftalloc, [int(c) for c in args.cases.split(",") if c],
                         [int(j) for j in args.jobs.split(",")], args.work)
    if args.shard_cases > 0:
        jobs = max(int(j) for j in args.jobs.split(","))
        rows.append(campaign_row(args.ftalloc, args.shard_cases, jobs, args.work,
                                 ["--allocators", args.shard_allocators, "--compress", "zstd"],
                                 f"campaign --compress zstd ({len(args.shard_allocators.split(','))} allocators)"))
    if args.merge_cases > 0:
        paths = generate_shards(args.ftalloc, args.merge_cases, args.shards, args.work)
        rows.append(merge_row(args.ftalloc, paths, args.merge_cases, args.work))
        for path in paths:
            os.remove(path)
    print(table(rows))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"rows": rows, "cpus": len(os.sched_getaffinity(0))}, f, indent=1)


if __name__ == "__main__":
    main()

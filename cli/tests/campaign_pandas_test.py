#!/usr/bin/python3
"""pandas reads what `ftalloc campaign --compress zstd` writes, frame after frame, and finds the
same records as in the uncompressed file (the README's promise).

  /usr/bin/python3 campaign_pandas_test.py FTALLOC VEHICLE WORKDIR
"""
import os
import subprocess
import sys

import pandas as pd  # python3-pandas, with python3-zstandard for compression="zstd"


def campaign(ftalloc, vehicle, output, *extra):
    if os.path.exists(output):
        os.remove(output)
    # 400 cases of 34 allocators: several zstd frames (one per MiB of text)
    subprocess.run([ftalloc, "campaign", "--vehicle", vehicle, "--cases", "400", "--seed", "4", "--output", output,
                    *extra], check=True, stdout=subprocess.DEVNULL)


def main(ftalloc, vehicle, work):
    os.makedirs(work, exist_ok=True)
    plain, compressed = os.path.join(work, "pandas.jsonl"), os.path.join(work, "pandas.jsonl.zst")
    campaign(ftalloc, vehicle, plain)
    campaign(ftalloc, vehicle, compressed, "--compress", "zstd", "--jobs", "2")
    with open(compressed, "rb") as f:
        assert f.read(4) == b"\x28\xb5\x2f\xfd", "not a zstd file"
    frames = open(compressed, "rb").read().count(b"\x28\xb5\x2f\xfd")
    assert frames >= 3, f"expected several frames, found {frames} magic numbers"
    a = pd.read_json(plain, lines=True)
    b = pd.read_json(compressed, lines=True, compression="zstd")
    assert len(a) == len(b) == 1 + 400 * len(a.loc[0, "campaign"]["allocators"]), (len(a), len(b))
    assert a.loc[0, "type"] == b.loc[0, "type"] == "header"
    columns = ["case", "allocator", "status", "relative_error", "iterations", "demand_kind"]
    pd.testing.assert_frame_equal(a.loc[1:, columns].reset_index(drop=True), b.loc[1:, columns].reset_index(drop=True))
    print(f"pandas read {len(b) - 1} records from {frames} zstd frames, equal to the uncompressed file's")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))

#!/usr/bin/python3
"""Draws the accuracy study of `ftalloc accuracy --csv FILE` (the figure of the report's
deployment-numerics section, scripts/report/figures.py): relative error against the long-double
reference versus the condition number of the conditioned 6xn families (left; solid double, dashed
float32), and ns per allocate() (right).

usage: /usr/bin/python3 scripts/plot_accuracy.py accuracy.csv accuracy.png [rank_threshold]
"""
import csv
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "report"))

import figures  # noqa: E402
from report_inputs import ACCURACY_FIELDS  # noqa: E402


def main(csv_path, figure_path, rank_threshold):
    with open(csv_path, newline="") as f:
        rows = [{k: (v if k in ACCURACY_FIELDS[:2] else float(v)) for k, v in row.items()} for row in csv.DictReader(f)]
    figures.draw_accuracy(rows, rank_threshold).savefig(figure_path, dpi=120)
    print("wrote", figure_path)


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], float(sys.argv[3]) if len(sys.argv) == 4 else 1e-5)

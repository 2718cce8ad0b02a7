#!/usr/bin/python3
"""Renders the report of the report_small fixture in headless Chromium (Debian's, installed by
scripts/setup.sh) at 1400 px and fails unless every <img> decoded, every table is rectangular with
rows, the page does not scroll sideways, each vehicle has a visible answer box naming an allocator
of its ranking, and the screenshot is not blank. Then proves it can fail: a copy with one figure
deleted, one with a table cell removed and one whose answer names an unranked allocator must each
be caught.

  report_browser_test.py REPORT_DIR SCREENSHOT_OUT
"""

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402
import numpy as np  # noqa: E402

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--force-device-scale-factor=1",
         "--virtual-time-budget=15000"]
WIDTH = 1400  # the page must fit this window without sideways scrolling


def fail(message):
    print(f"report_browser_test: FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def chromium(arguments):
    run = subprocess.run([CHROMIUM] + FLAGS + arguments, capture_output=True, text=True, timeout=90)
    if run.returncode != 0:
        fail(f"chromium exited {run.returncode}: {run.stderr[-2000:]}")
    return run.stdout


def check_page(directory, screenshot=None):
    """[] when the page is whole, else what is wrong."""
    page = os.path.join(directory, "report.html")
    url = "file://" + os.path.abspath(page)
    with open(page, encoding="utf-8") as f:
        expected_images = len(re.findall(r"<img ", f.read()))
    dom = chromium(["--dump-dom", f"--window-size={WIDTH},1000", url])
    found = re.search(r'data-report-check="([^"]*)"', dom)
    if not found:
        return ["the page's check script did not run (no data-report-check on <body>)"]
    result = json.loads(found.group(1).replace("&quot;", '"').replace("&amp;", "&"))
    problems = []
    if result["images"] != expected_images or expected_images == 0:
        problems.append(f"{result['images']} images rendered, {expected_images} in the HTML")
    problems += [f"image did not load: {src}" for src in result["broken_images"]]
    if result["tables"] == 0:
        problems.append("no tables")
    problems += [f"broken table: {t}" for t in result["broken_tables"]]
    if result["page_width"] > result["view_width"]:
        problems.append(f"the page scrolls sideways: {result['page_width']} px wide in a "
                        f"{result['view_width']} px window")
    problems += answer_problems(page, result["answers"])
    if screenshot:
        chromium([f"--screenshot={screenshot}", f"--window-size={WIDTH},4000", url])
        pixels = matplotlib.image.imread(screenshot)[..., :3]
        if pixels.std() < 0.05 or len(np.unique(pixels.reshape(-1, 3)[::97], axis=0)) < 50:
            problems.append(f"screenshot {screenshot} is blank (std {pixels.std():.3f})")
    return problems


def answer_problems(page, answers):
    """Each vehicle's answer box present, visible, naming an allocator found in its ranking table."""
    with open(page, encoding="utf-8") as f:
        vehicles = re.findall(r'<table id="selection-([^"]+?)"', f.read())
    vehicles = [v for v in vehicles if not v.endswith("-rest")]
    problems = [] if answers else ["no answer box"]
    named = {a["vehicle"] for a in answers}
    problems += [f"no answer box for {v}" for v in vehicles if v not in named]
    problems += [f"answer box of {a['vehicle']} names {a['allocator']!r}, not in its ranking"
                 for a in answers if not a["allocator"] or not a["in_ranking"]]
    problems += [f"answer box of {a['vehicle']} is not visible" for a in answers if not a["visible"]]
    return problems


def doctored(report, scratch, name, edit):
    """A copy of the report whose page text went through edit(text)."""
    copy = os.path.join(scratch, name)
    shutil.copytree(report, copy)
    page = os.path.join(copy, "report.html")
    with open(page, encoding="utf-8") as f:
        text = edit(f.read())
    with open(page, "w", encoding="utf-8") as f:
        f.write(text)
    return copy


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    if CHROMIUM is None:
        fail("chromium is not installed (scripts/setup.sh installs Debian's chromium); this test does not skip")
    report, screenshot = sys.argv[1], sys.argv[2]
    if not os.path.exists(os.path.join(report, "report.html")):
        fail(f"{report}/report.html missing: run through ctest (the report_small_run fixture writes it)")
    problems = check_page(report, screenshot)
    if problems:
        fail("; ".join(problems))
    print(f"report_browser_test: {report}/report.html renders whole; screenshot {screenshot}")

    with tempfile.TemporaryDirectory() as scratch:
        missing = os.path.join(scratch, "missing_figure")
        shutil.copytree(report, missing)
        os.remove(os.path.join(missing, "figures", "margins.png"))
        if not any("margins.png" in p for p in check_page(missing)):
            fail("a deleted figure (margins.png) went unnoticed")

        def drop_cell(text):
            start = text.index('<table id="paper-claims"')
            cell = text.index("<td>", text.index("<tbody>", start))
            return text[:cell] + text[text.index("</td>", cell) + len("</td>"):]
        if not any("paper-claims" in p for p in check_page(doctored(report, scratch, "broken_table", drop_cell))):
            fail("a table with a missing cell (paper-claims) went unnoticed")
        unranked = doctored(report, scratch, "unranked_answer",
                            lambda text: re.sub(r'data-allocator="[^"]*"', 'data-allocator="no-such-allocator"', text,
                                                count=1))
        if not any("not in its ranking" in p for p in check_page(unranked)):
            fail("an answer box naming an allocator outside the ranking went unnoticed")
        wide = doctored(report, scratch, "too_wide",
                        lambda text: text.replace("<body>", '<body><div style="width:2400px">wide</div>', 1))
        if not any("scrolls sideways" in p for p in check_page(wide)):
            fail("a page wider than the window went unnoticed")
    print("report_browser_test: a missing figure, a broken table, an unranked answer and a wide page are caught")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Draws the ftalloc report from the result files of `ftalloc report`:

  /usr/bin/python3 scripts/report/make_report.py reports/out

reads DIR/report_inputs.json and every file it names (compare, margins, recommend per vehicle,
simulation metrics and time series and the paper claims when scenarios were simulated, the accuracy study,
the shipped Cortex-M deployment measurements, optionally a benchmark run), checks them, and
writes DIR/figures/*.png, DIR/report.html and DIR/report.md. Nothing is computed that is not in
those files; every table and figure names its source. Exit 0 on success; 2 with the file named
when an input is missing or malformed (no page is written then); 1 on a failure to write.
"""

import json
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import answer_box  # noqa: E402
import figures  # noqa: E402
import html_page  # noqa: E402
import markdown_summary  # noqa: E402
import result_checks  # noqa: E402
import tables  # noqa: E402
from report_inputs import InputError, Inputs  # noqa: E402


def load_vehicle(scenario):
    path = scenario["vehicle_file"]
    try:
        with open(path, encoding="utf-8") as f:
            vehicle = json.load(f)
    except (OSError, ValueError) as error:
        raise InputError(f"{path}: the vehicle of scenario {scenario['name']}: {error}") from None
    if "actuators" not in vehicle:
        raise InputError(f"{path}: actuators: missing")
    return vehicle


def answer_section(inputs):
    """The first screen: per vehicle the allocator to deploy, then every defective number."""
    items = [("answer", a) for a in answer_box.answers(inputs)]
    defects = result_checks.scan(inputs)
    if defects:
        items.append(("defects", defects))
    return ("answer", "Which allocator to deploy", "", items + [("note", answer_box.definition(inputs.recommend))])


def build_sections(inputs, figure_dir):
    sections = [answer_section(inputs), ("vehicles", "Vehicles", "", [("table", tables.vehicles_table(inputs))])]
    selection = tables.selection_tables(inputs)
    sections.append(("selection", "Which allocator: the selection per vehicle",
                     "From ftalloc recommend on each vehicle: ranked by exactness when healthy, then under the fault "
                     "cases, then latency; excluded ones last with the reason.",
                     [("table", t) for t in selection]))

    latency = []
    source_note = ""
    if inputs.bench is not None:
        drawn = figures.latency_cdf_bench(inputs, figure_dir)
        if drawn:
            latency.append(("figure", drawn))
            source_note = (f"Latency source: the benchmark run {inputs.bench['file']} (pinned, percentiles per set); "
                           "the compare run's unpinned samples are shown below it for all fault cases.")
    drawn = figures.latency_cdf_compare(inputs, figure_dir)
    if drawn:
        latency.append(("figure", drawn))
        if not source_note:
            source_note = ("Latency source: the compare run's per-solve timings (unpinned, indicative; no benchmark "
                           "run was given — pass --bench-json for pinned benchmark percentiles).")
    if not latency:
        raise InputError(f"{inputs.path('compare.json')}: rows[].latency_samples_us: none, and no benchmark run: "
                         "nothing to draw the latency distributions from")
    sections.append(("latency", "Latency distributions", source_note, latency))

    sections.append(("error", "Allocation error by fault case", "",
                     [("figure", figures.allocation_error(inputs, figure_dir)), ("table", tables.error_table(inputs))]))
    sections.append(("margins", "Fault-tolerance margins", "What each fault case leaves of the vehicle, before any "
                     "allocator is chosen.",
                     [("figure", figures.margins(inputs, figure_dir))] + [("table", t)
                                                                          for t in tables.margins_tables(inputs)]))

    if inputs.campaigns:
        sections.append(("campaigns", "Monte Carlo campaigns",
                         "The campaign files given with --campaign: every record of each (a shard or a merge, "
                         "plain or zstd) summed per allocator and demand kind.",
                         [("table", t) for t in tables.campaign_tables(inputs)]))
    sections += closed_loop_sections(inputs, figure_dir)
    sections.append(("accuracy", "Deployment numerics: which pseudo-inverse, in which precision",
                     "ftalloc accuracy: each implementation of eq. 37 (eigen-decomposition, SVD, COD, Cholesky, "
                     "precomputed; double and float32) from well-conditioned B to near singular, and on each vehicle "
                     "and its fault cases, some of which remove an axis.",
                     [("figure", figures.accuracy(inputs, figure_dir)), ("table", tables.accuracy_table(inputs))]))
    if inputs.footprints is not None:
        sections.append(("footprint", "Deployment memory: the heap each allocator holds", "What a flight "
                         "controller must set aside per allocator object, measured.",
                         [("table", tables.footprint_table(inputs))]))
    if inputs.deployment is not None:
        sections.append(deployment_section(inputs))
    if inputs.bench is not None:
        sections.append(("bench", "Benchmark tables", "", [("table", t) for t in tables.bench_tables(inputs)]))
    sections.append(("sources", "Sources", "Every number above is in one of these files, beside this page; each "
                     "carries the ftalloc version, git commit, machine and its inputs (bench.json: Google "
                     "Benchmark's context).", [("table", tables.sources_table(inputs))]))
    return sections


def deployment_section(inputs):
    """Per Cortex-M target its table, then the allocator recommended for each part."""
    document = inputs.deployment
    p = document["provenance"]
    boards = ", ".join(f"{t['target']} on {t['board']}" for t in document["targets"])
    source = inputs.files_named("deployment on Cortex-M (QEMU)")
    shipped = inputs.manifest["options"].get("deployment_file", "data/deployment/cortex_m.json")
    intro = (f"From {source} (a copy of {shipped}, measured by embedded/deployment.py): each allocator built with "
             f"{p['compiler']}, linked alone into a bare-metal image for {boards} and run under {p['emulator']} "
             "(-icount shift=0: instructions counted, not timed). Flash is the image's less the harness image's; RAM "
             "is the allocator's static RAM, heap peak and the stack depth of one allocate(); instructions are per "
             "solve after the first call of each problem size (which sizes the workspaces); agrees with host: every "
             "answer within the stated tolerance of the host build's.")
    items = []
    for i in range(len(document["targets"])):
        items.append(("table", tables.deployment_table(inputs, i)))
        items += [("note", line) for line in tables.recommendation_lines(inputs, i)]
    return ("deployment", "Deployment on a flight controller: Cortex-M under QEMU", intro, items)


def closed_loop_sections(inputs, figure_dir):
    """The paper's closed loop: its figure scenarios, then its claims; one line when none was run."""
    if not inputs.scenarios:
        return [("scenarios", "Closed-loop scenarios: not run",
                 "The closed-loop scenarios (the paper's AUV, data/scenarios/*.json) and the paper's claims were not "
                 "run: with --vehicle or --vehicles, ftalloc report simulates only the scenario files given with "
                 "--scenarios (e.g. --scenarios data/scenarios/*.json).", [])]
    figure_runs = inputs.manifest["options"].get("figure_runs", [])
    scenario_items = []
    by_name = {s["name"]: s for s in inputs.scenarios if s["figures"]}
    order = [n for n in inputs.manifest["options"].get("figure_scenarios", []) if n in by_name]
    for scenario in [by_name[n] for n in order] + [s for n, s in by_name.items() if n not in order]:
        vehicle = load_vehicle(scenario)
        scenario_items += [("figure", figures.scenario_tau(scenario, figure_runs, figure_dir)),
                           ("figure", figures.scenario_commands(scenario, figure_runs, vehicle, figure_dir)),
                           ("figure", figures.scenario_tracking(scenario, figure_runs, figure_dir)),
                           ("table", tables.scenario_table(scenario, figure_runs))]
    intro = ("Closed loop of the paper's Section 5 (REMUS 100 plant, T-S fuzzy PDC or SMC, allocator in the loop). Per "
             "fault scenario: τ demanded vs achieved, actuator commands, tracking error; the paper's variants: no-ft "
             "(pseudo-inverse + QP never told the fault), pi-unconstrained, pi-constrained (eq. 38), pi-qp (eqs. "
             "39–42), pi-qp-smc. W_u = I as in the paper's eq. 37. Reading them "
             "(docs/simulation.md, \"Reading the paper's scenarios\"): pi-unconstrained and pi-constrained are one "
             "run, since the plant clamps every command to its bounds (its dotted line lies on the other); "
             "pi-constrained with W_u = I gives the pitch moment to the stern planes, which clip from t ≈ 0.1 s, and "
             "loses depth before any fault, so its claims about the fault are inconclusive; the fins' ±2° chatter is "
             "the heave-speed measurement noise through the controller's gains (fin_rate_rms in the CSVs), and the "
             "healthy surge error is the sway-speed noise met by differential stern thrust.")
    if not scenario_items:
        intro += (f" Simulated: {', '.join(s['name'] for s in inputs.scenarios)}; none is drawn (--figure-scenarios "
                  "names those to draw); their metrics are in the sources below.")
    return [("scenarios", "The paper's scenarios (its Figures 5–13)", intro, scenario_items),
            ("claims", "The paper's claims", "Each claim of the paper against what the simulation measured.",
             [("table", tables.claims_table(inputs))])]


def write_atomically(path, text):
    partial = path + ".partial"
    with open(partial, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(partial, path)


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr if len(argv) != 2 else sys.stdout)
        return 0 if len(argv) == 2 else 2
    directory = argv[1]
    if not os.path.isdir(directory):
        print(f"make_report: {directory}: not a directory", file=sys.stderr)
        return 2
    for stale in ("report.html", "report.md"):
        if os.path.exists(os.path.join(directory, stale)):
            os.remove(os.path.join(directory, stale))
    figure_dir = os.path.join(directory, "figures")
    try:
        inputs = Inputs(directory)
        if os.path.isdir(figure_dir):
            shutil.rmtree(figure_dir)
        os.makedirs(figure_dir)
        sections = build_sections(inputs, figure_dir)
    except InputError as error:
        print(f"make_report: {error}", file=sys.stderr)
        return 2
    p = inputs.manifest["provenance"]
    provenance = (f"ftalloc {p['ftalloc_version']}, commit {p['git_commit']}, {p['machine']}, {p['created_utc']}. "
                  f"Command: {' '.join(inputs.manifest['command'])}.")
    title = "ftalloc report: fault-tolerant control allocation for " + ", ".join(v["name"] for v in inputs.vehicles)
    html_sections = []
    for anchor, heading, intro, items in sections:
        fragments = [FRAGMENTS[kind](item) for kind, item in items]
        html_sections.append((anchor, heading, intro, fragments))
    try:
        write_atomically(os.path.join(directory, "report.md"), markdown_summary.summary(title, provenance, sections))
        write_atomically(os.path.join(directory, "report.html"), html_page.page(title, provenance, html_sections))
    except OSError as error:
        print(f"make_report: cannot write the page: {error}", file=sys.stderr)
        return 1
    count = sum(1 for _, _, _, items in sections for kind, _ in items if kind == "figure")
    print(f"make_report: wrote {os.path.join(directory, 'report.html')}, report.md and {count} figures")
    return 0


FRAGMENTS = {"table": html_page.table_html, "figure": html_page.figure_html, "answer": html_page.answer_html,
             "defects": html_page.defects_html, "note": html_page.note_html}


if __name__ == "__main__":
    sys.exit(main(sys.argv))

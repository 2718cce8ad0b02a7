"""The page's tables, built once from the checked inputs and rendered by both html_page.py and
markdown_summary.py. Each table names the file and fields its numbers come from."""

import math

from result_checks import EXACT, why_defect


class Table:
    def __init__(self, identifier, title, source, header, rows, note="", open_rows=None):
        self.identifier = identifier
        self.open_rows = open_rows  # rows shown before the fold (None: html_page's default)
        self.title = title
        self.source = source  # "file: fields" — where each number comes from
        self.header = header
        self.rows = rows      # lists of strings, len(header) each
        self.note = note
        for row in rows:
            assert len(row) == len(header), (identifier, row)


def number(value, digits=3):
    if value is None:
        return "—"
    value = float(value)
    if why_defect(value):
        return flagged(value, why_defect(value))
    if value == 0.0:
        return "0"
    if abs(value) >= 1e4 or abs(value) < 1e-3:
        return f"{value:.{max(digits - 1, 1)}e}"
    return f"{value:.{digits}g}"


def flagged(value, why):
    """A number that cannot be right, shown as a defect rather than as a result."""
    return f"⚠ defect ({why}): {value!r}"


def excess(value, key="fault_excess_max"):
    """A miss as a fraction of the force scale: 0 within the exact tier, 2 digits above it."""
    if value is None:
        return "—"
    why = why_defect(value, key)
    if why:
        return flagged(value, why)
    return "0" if abs(float(value)) <= EXACT else number(value, 2)


def percent(fraction):
    return f"{100.0 * float(fraction):.1f}"


def vehicles_table(inputs):
    rows = [[v["name"], " ".join(v["axes"]), f"{len(v['actuators'])}: {', '.join(v['actuators'])}",
             f"{len(v['fault_cases'])}: {', '.join(v['fault_cases'])}" if v["fault_cases"] else "0",
             v["description"] or "—"] for v in inputs.vehicles]
    return Table("vehicles", "The vehicles of this report", "report_inputs.json: vehicles[].name, axes, actuators, "
                 "fault_cases, description",
                 ["vehicle", "axes allocated", "actuators", "fault cases in the file", "description"], rows,
                 "Axes: X Y Z forces (N), K M N moments about x, y, z (N·m), body frame. Every section below "
                 "covers these vehicles, each with its own axes and fault cases.")


def verdict(a):
    """Every reason, or the exclusion first."""
    reasons = "; ".join(a["reasons"])
    return f"excluded: {a['exclusion']}" + (f"; {reasons}" if reasons else "") if a["excluded"] else reasons


def selection_tables(inputs):
    tables = []
    for document, name in zip(inputs.recommend, inputs.recommend_files):
        budget = document["options"]["latency_budget_us"]
        rows = [[str(a["rank"]), a["allocator"], f"{a['attainable_exact']}/{a['attainable_solves']}",
                 excess(a["healthy_excess_max"], "healthy_excess_max"), excess(a["fault_excess_max"]),
                 number(a["latency_p50_us"]), number(a["latency_p99_us"]), verdict(a)] for a in document["ranking"]]
        tables.append(Table(
            f"selection-{document['vehicle']}", f"Selection: {document['vehicle']}",
            f"{name}: ranking[].rank, allocator, attainable_exact/attainable_solves, healthy_excess_max, "
            f"fault_excess_max, latency_p50_us, latency_p99_us, exclusion, reasons[]",
            ["rank", "allocator", "exact / attainable+boundary", "healthy miss max", "fault miss max", "p50 µs", "p99 µs",
             "verdict (every reason)"], rows,
            f"Fault cases: {', '.join(document['fault_cases'])}; {document['options']['demands_per_set']} demands per "
            f"case and kind; latency budget {budget:g} µs (p99). Miss = (‖W(Bu−τ)‖ − ‖W(Bu_best−τ)‖)⁺/‖W(|τ|+r)‖ "
            "(Bu_best: the independent reference), "
            f"beyond the least attainable error; 0: at most {EXACT:g} (the exact tier).", open_rows=5))
    return tables


def rank_order(inputs, allocators):
    """Allocators by their best rank over the vehicles (unranked ones last, by name)."""
    best = {}
    for document in inputs.recommend:
        for a in document["ranking"]:
            best[a["allocator"]] = min(best.get(a["allocator"], a["rank"]), a["rank"])
    return sorted(allocators, key=lambda a: (best.get(a, 10**9), a))


def error_table(inputs):
    rows_in = inputs.compare["rows"]
    allocators = rank_order(inputs, {r["allocator"] for r in rows_in})
    cells = {}
    for r in rows_in:
        cells[(r["vehicle"], r["fault_case"], r["demand_kind"], r["allocator"])] = r
    keys = []
    for r in rows_in:
        key = (r["vehicle"], r["fault_case"], r["demand_kind"])
        if key not in keys:
            keys.append(key)
    rows = []
    for key in keys:
        row = [key[0], key[1], key[2]]
        for a in allocators:
            cell = cells.get(key + (a,))
            row.append(excess(cell["mean_error"], "mean_error") if cell else "—")
        rows.append(row)
    return Table("allocation-error", "Allocation error by fault case",
                 "compare.json: rows[].mean_error (mean over the set of ‖W_v(Bu − τ)‖/‖W_v(|τ| + r)‖, r each axis' reach)",
                 ["vehicle", "fault case", "demands"] + allocators, rows,
                 f"{inputs.compare['options']['demands_per_set']} demands per set, seed "
                 f"{inputs.compare['options']['seed']}, fault model {inputs.compare['options']['fault_model']}. "
                 f"Unattainable demands cannot reach 0. Columns by rank; 0: at most {EXACT:g}.")


def margins_tables(inputs):
    tables = []
    for vehicle in inputs.margins["vehicles"]:
        axes = [a["axis"] for a in vehicle["cases"][0]["axes"]]
        rows = []
        for case in vehicle["cases"]:
            row = [case["fault_case"], percent(case["attainable_share"]), percent(case["boundary_share"])]
            row += [span(axis["pure_min"], axis["pure_max"], axis) for axis in case["axes"]]
            row += [span(axis["support_min"], axis["support_max"], axis) for axis in case["axes"]]
            rows.append(row)
        tables.append(Table(
            f"margins-{vehicle['vehicle']}", f"Fault-tolerance margins: {vehicle['vehicle']}",
            "margins.json: vehicles[].cases[].attainable_share, boundary_share, axes[].pure_min, pure_max, "
            "support_min, support_max",
            ["fault case", "attainable %", "boundary %"] + [f"pure {a}" for a in axes] + [f"reach {a}" for a in axes],
            rows,
            "Share of the healthy vehicle's attainable / boundary demands still attainable; per axis the largest "
            "pure force (N) or moment (N·m) with every other axis at 0 (bisection on exact attainability), and its "
            "reach: the extremes over the attainable set with the other axes free. Pure 0 … 0 beside a non-zero "
            "reach: the axis moves only together with another (a rotor that only pushes yields no moment without "
            "thrust)."))
    return tables


def span(low, high, axis):
    """"low … high", values within 1e-6 of the axis' reach shown as 0 (bisection noise)."""
    reach = max(abs(float(axis["support_min"] or 0.0)), abs(float(axis["support_max"] or 0.0)))

    def cell(value):
        if value is None or math.isnan(float(value)):
            return number(value)
        return "0" if abs(float(value)) <= 1e-6 * reach else number(value)
    return f"{cell(low)} … {cell(high)}"


def claims_table(inputs):
    rows = [[c["claim"], c["scenario"], f"{c['measure']} ({c['runs']})", c["measured"], c["verdict"]]
            for c in inputs.claims["claims"]]
    return Table("paper-claims", "The paper's claims against the simulation",
                 "claims.json: claims[] (from simulation/*.metrics.json)",
                 ["claim of the paper", "scenario", "measure", "measured", "verdict"], rows)


def scenario_table(scenario, figure_runs):
    rows = []
    for name in figure_runs:
        run = scenario["runs"][name]
        m = run["metrics"]
        after = m["tracking_after_fault"]
        recovery = m["recovery_time_s"]
        rows.append([name, run["controller"], run["allocator"], number(m["allocation_error_rms_after_fault"]),
                     number(after["surge_rms_m_per_s"]), number(after["depth_rms_m"]), number(after["yaw_rms_rad"]),
                     "not recovered" if recovery is None else f"{recovery:.1f}"])
    return Table(f"scenario-{scenario['name']}", f"Scenario {scenario['name']}: the plotted runs",
                 f"{scenario['metrics_file']}: runs[].metrics.allocation_error_rms_after_fault, "
                 "tracking_after_fault.{surge_rms_m_per_s,depth_rms_m,yaw_rms_rad}, recovery_time_s",
                 ["run", "controller", "allocator", "RMS ‖B_true u − τ_d‖ after t_f", "surge RMS m/s", "depth RMS m",
                  "yaw RMS rad", "recovery s"], rows)


def bench_tables(inputs):
    bench = inputs.bench
    entries = bench["entries"]
    tables = []
    families = [("cold-set/", "Benchmark: cold random sets", "llt_factor_solve"),
                ("warm-trajectory/", "Benchmark: warm trajectories", "llt_solve_only"),
                ("vehicle/", "Benchmark: vehicles and fault cases", "llt_factor_solve")]
    for prefix, title, base in families:
        sets, allocators = [], []
        for key in entries:
            if key.startswith("baseline/"):
                continue
            allocator, _, set_name = key.partition("/")
            if not set_name.startswith(prefix):
                continue
            if set_name not in sets:
                sets.append(set_name)
            if allocator not in allocators:
                allocators.append(allocator)
        if not sets:
            continue
        rows = []
        for allocator in sorted(allocators):
            row = [allocator]
            for s in sets:
                e = entries.get(f"{allocator}/{s}")
                row.append("—" if e is None else
                           f"{e['p50_ns']:.0f} / {e['p99_ns']:.0f} ({e.get('p50_per_' + base, float('nan')):.2f}×)")
            rows.append(row)
        tables.append(Table(
            "bench-" + prefix.strip("/"), title,
            f"{bench['file']}: benchmarks[].p50_ns, p99_ns, p50_per_{base}",
            ["allocator"] + [s[len(prefix):] for s in sets], rows,
            f"p50 / p99 ns per solve (nearest rank) and, in brackets, p50 over the in-run {base.replace('_', '-')} "
            f"baseline. Run on {bench['context'].get('host_name', '?')}, {bench['context'].get('date', '?')}, "
            f"{bench['context'].get('num_cpus', '?')} CPUs; see bench/README.md for how to read it."))
    return tables


def accuracy_table(inputs):
    document = inputs.accuracy
    rows_in = document["rows"]
    families = list(dict.fromkeys(r["family"] for r in rows_in if r["family"].startswith("kappa=")))
    allocators = list(dict.fromkeys(r["allocator"] for r in rows_in))
    rows = []
    for allocator in allocators:
        mine = [r for r in rows_in if r["allocator"] == allocator]
        by_family = {r["family"]: r for r in mine}
        vehicles = [r for r in mine if not r["family"].startswith("kappa=")]
        row = [allocator]
        for family in families:
            r = by_family.get(family)
            row.append("—" if r is None else number(r["error_max"], 2) +
                       (f" [{r['rank_mismatches']}/{r['cases']}]" if r["rank_mismatches"] else ""))
        worst = max(vehicles, key=lambda r: r["error_max"]) if vehicles else None
        row.append("—" if worst is None else f"{number(worst['error_max'], 2)} ({worst['family']})")
        row.append(str(sum(r["rank_mismatches"] for r in mine)))
        varying = sorted(r["varying_ns"] for r in mine)
        constant = sorted(r["constant_ns"] for r in mine)
        row.append(f"{varying[len(varying) // 2]:.0f} / {constant[len(constant) // 2]:.0f}")
        rows.append(row)
    options = document["options"]
    return Table(
        "accuracy", "Deployment numerics: pseudo-inverse implementations and scalar types",
        f"{inputs.accuracy_file}: rows[].error_max, rank_mismatches, cases, varying_ns, constant_ns",
        ["allocator"] + [f.split(" ")[0] for f in families] + ["vehicles, worst (case)", "rank mismatches",
                                                               "ns varying / constant B"], rows,
        f"Max ‖u − u_ref‖/‖u_ref‖ over {options['cases_per_family']} cases per family against a long-double "
        f"truncated SVD that drops σ ≤ {options['rank_threshold']:g} σ_max; [k/n]: cases where the implementation "
        f"kept another rank than the reference. Families: 6×{options['actuators']} B with σ_i = κ^(−i/5); vehicles: "
        f"{', '.join(v['name'] for v in inputs.vehicles)}, nominal and per fault case. Where an implementation keeps the reference's rank but "
        "differs by far more than rounding (κ beyond the threshold), it truncated another subspace (a pivoted QR or "
        "Cholesky drops pivots, not singular directions). ns: median per allocate(), unpinned (bench/ for pinned "
        "latency).")


def campaign_tables(inputs):
    """One table per campaign file given with --campaign: its summary per allocator and demand kind."""
    tables = []
    for i, c in enumerate(inputs.campaigns):
        campaign = c["campaign"]
        completeness = ("complete" if c["complete"] else
                        f"incomplete: {c['records']:,} of {c['expected_records']:,} records")
        rows = [[r["allocator"], r["demand_kind"], f"{int(r['records']):,}", f"{int(r['exact']):,}",
                 f"{int(r['best_effort']):,}", f"{int(r['other']):,}", number(r["error_p50"], 2),
                 number(r["error_p90"], 2), number(r["error_p99"], 2), number(r["error_max"], 2),
                 flagged(int(r["bound_violations"]), "commands outside their bounds") if r["bound_violations"]
                 else "0", number(r["latency_p99_us"], 3)] for r in c["rows"]]
        vehicles = ", ".join(v["name"] for v in campaign.get("vehicles", []))
        tables.append(Table(
            f"campaign-{i}", f"Campaign {c['file']}: {campaign['cases']:,} cases on {vehicles}, seed "
            f"{campaign['seed']} ({completeness})",
            f"campaign_{i}.json: rows[] (ftalloc report --campaign, read through {c['file']})",
            ["allocator", "demands", "records", "exact", "best-effort", "other", "err p50", "err p90", "err p99",
             "err max", "bound violations", "p99 µs"], rows,
            note="err: ‖W_v(Bu−τ)‖/‖W_v(|τ|+r)‖ per record (usable statuses); percentiles within 0.5 % (a quantile "
                 "sketch), counts and err max exact; p99 µs: one cold allocate() on a pinned worker thread."))
    return tables


# A flight controller's budget per allocator object (PX4-class targets: 192 KB–1 MB of RAM for
# everything), the target at m ≤ 6, n ≤ 16.
FOOTPRINT_BUDGET_BYTES = 16 * 1024


def footprint_table(inputs):
    """Each allocator's heap, smallest first, against the embedded budget."""
    f = inputs.footprints
    rows = [[r["allocator"], "yes" if r["allocation_free"] else "no", f"{int(r['created_bytes']):,}",
             f"{int(r['sized_bytes']):,}",
             "yes" if r["sized_bytes"] <= FOOTPRINT_BUDGET_BYTES else "no"]
            for r in sorted(f["rows"], key=lambda r: r["sized_bytes"])]
    return Table("footprint", f"Heap one allocator object holds at ({f['axes']},{f['actuators']})",
                 "footprints.json: rows[] (ftalloc report, reference::MeasureFootprint)",
                 ["allocator", "allocation-free", "after creation (B)", "sized (B)", "≤ 16 KB"], rows,
                 note="Usable bytes of the heap blocks the object holds, counted by ftalloc's malloc: after "
                      "Registry::Create and after solving attainable, unattainable, failed, stuck and rate-limited "
                      "demands twice. Options at their defaults (the exact allocators keep 8 factors). One that is not "
                      "allocation-free (ceres-wls) also allocates within each call; only what it keeps is counted.")


def kilobytes(value):
    why = why_defect(value)
    return flagged(value, why) if why else f"{float(value) / 1024:.1f}"


def count(value):
    why = why_defect(value)
    return flagged(value, why) if why else f"{int(value):,}"


def agrees(a, problems):
    if a["disagreements"] == 0:
        return "yes"
    return f"no: {int(a['disagreements'])} of {int(problems)} answers"


# The problem classes an allocator can claim (embedded/deployment.py recommends only among these);
# the others solve "heuristic".
CLAIMED_CLASSES = ("wls", "min-norm", "sls")


def deployment_table(inputs, index):
    """One target's allocators: those claiming a problem class first (the recommendation picks among
    them), open; the heuristics folded below. Each group by instructions per solve at p99."""
    target = inputs.deployment["targets"][index]
    ordered = sorted(target["allocators"], key=lambda a: (a["solves"] not in CLAIMED_CLASSES,
                                                          float(a["instructions"]["p99"])))
    rows = [[a["allocator"], "float32" if a["float32"] else "double", a["solves"], kilobytes(a["allocator_flash_bytes"]),
             kilobytes(a["ram_bytes"]), count(a["stack_bytes"]), count(a["instructions"]["median"]),
             count(a["instructions"]["p99"]), count(a["instructions"]["max"]), agrees(a, target["problems"])]
            for a in ordered]
    claimed = sum(1 for a in ordered if a["solves"] in CLAIMED_CLASSES)
    harness = target["harness"]
    return Table(f"deployment-{target['target']}", f"Deployment on {target['target']} ({target['board']}): "
                 f"{target['problems']} problems under QEMU",
                 f"{inputs.files_named('deployment on Cortex-M (QEMU)')}: targets[{index}].allocators[].allocator, "
                 "float32, solves, allocator_flash_bytes, ram_bytes, stack_bytes, instructions.{median,p99,max}, "
                 "disagreements",
                 ["allocator", "precision", "class", "flash (allocator, KB)", "RAM (static+heap+stack, KB)",
                  "stack (B)", "instructions median", "instructions p99", "instructions max", "agrees with host"],
                 rows, open_rows=claimed or None,
                 note=f"Built with {target['flags']}. The harness image alone: {kilobytes(harness['flash_bytes'])} KB "
                      f"flash, {count(harness['static_ram_bytes'])} B static RAM (not counted above). Allocators "
                      f"claiming a problem class ({', '.join(CLAIMED_CLASSES)}: those the recommendation picks from) "
                      "first, then the heuristics, each by instructions p99.")


def recommendation_lines(inputs, index):
    """Per part of the target, the allocator embedded/deployment.py recommends and whether it meets
    the budget of an allocation module."""
    budget = inputs.deployment["budget"]
    limits = f"the {budget['flash_bytes'] / 1024:g} KB flash / {budget['ram_bytes'] / 1024:g} KB RAM budget"
    lines = []
    for part in inputs.deployment["targets"][index]["recommendation"]:
        if "recommended" not in part:
            lines.append(f"{part['part']}: no allocator qualifies.")
            continue
        why = f" — {part['why']}" if part.get("why") else ""
        within = ""
        if "within_budget" in part:
            within = f" ({'within' if part['within_budget'] else 'beyond'} {limits})"
        lines.append(f"fits an {part['part']}: `{part['recommended']}`{within}{why}")
    return lines


def sources_table(inputs):
    rows = [[label, name] for label, name in inputs.files]
    return Table("sources", "Result files behind this page", "report_inputs.json: files", ["what", "file"], rows)

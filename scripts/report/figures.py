"""The page's figures (PNG, matplotlib, Agg): each function draws one figure from the checked
inputs and returns (file name, caption naming the source file and fields)."""

import math
import os

import matplotlib

import answer_box
import families
from result_checks import EXACT

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 90
AXIS_UNITS = {"X": "N", "Y": "N", "Z": "N", "K": "N·m", "M": "N·m", "N": "N·m"}
AXIS_NAMES = {"X": "surge force X", "Y": "sway force Y", "Z": "heave force Z", "K": "roll moment K",
              "M": "pitch moment M", "N": "yaw moment N"}
RUN_STYLES = {"no-ft": ("tab:red", "-"), "pi-unconstrained": ("tab:purple", ":"),
              "pi-constrained": ("tab:orange", "--"), "pi-qp": ("tab:blue", "-"), "pi-qp-smc": ("tab:green", "-.")}


def _save(fig, directory, name):
    fig.savefig(os.path.join(directory, name), dpi=DPI)
    plt.close(fig)
    return name


def _nines(q):
    """Tail scale of a CDF: −log10(1 − q); p50 → 0.3, p90 → 1, p99 → 2, p99.9 → 3."""
    return -np.log10(np.maximum(1.0 - np.asarray(q, dtype=float), 1e-6))


def _nines_axis(ax, top):
    ticks = [0.5, 0.9, 0.99, 0.999]
    ax.set_yticks(_nines(ticks))
    ax.set_yticklabels(["p50", "p90", "p99", "p99.9"])
    ax.set_ylim(0.0, top)
    ax.set_ylabel("fraction of solves ≤ latency (tail scale)")
    ax.grid(True, which="both", alpha=0.3)


def _allocator_colors(allocators):
    """Ten distinct colours for a few lines (in the order given), twenty for many."""
    cmap = plt.get_cmap("tab10" if len(allocators) <= 10 else "tab20")
    order = list(allocators) if len(allocators) <= 10 else sorted(allocators)
    return {a: cmap(i % cmap.N) for i, a in enumerate(order)}


def recommended(inputs):
    """The allocator each vehicle's answer box names."""
    return [a.allocator for a in answer_box.answers(inputs) if a.allocator]


def line_style(allocator, chosen):
    """Thick for a recommended allocator, dashed for float32."""
    return {"linewidth": 3.0 if allocator in chosen else 1.3, "linestyle": "--" if allocator.endswith("-f32") else "-",
            "zorder": 3 if allocator in chosen else 2}


def line_label(allocator, chosen):
    if allocator in chosen:
        return f"{allocator} (recommended)"
    kind = families.family(allocator)
    return allocator if kind == allocator else f"{allocator} ({kind})"


def shown(inputs, allocators, every):
    """Every allocator, or one per family with the recommended ones."""
    return sorted(allocators) if every else families.representatives(sorted(allocators), recommended(inputs))


def figure_legend(fig, axes, columns=3, rows_reserved=None):
    """One legend for the figure, below every panel (never over a panel or its title)."""
    handles, labels = {}, []
    for ax in axes:
        for h, label in zip(*ax.get_legend_handles_labels()):
            if label not in handles:
                handles[label] = h
                labels.append(label)
    lines = rows_reserved or (len(labels) + columns - 1) // columns
    bottom = min(0.45, (0.22 * lines + 0.15) / fig.get_figheight())
    fig.tight_layout(rect=(0, bottom, 1, 1))
    fig.legend([handles[label] for label in labels], labels, loc="lower center", ncol=columns, fontsize=8,
               frameon=False, bbox_to_anchor=(0.5, 0.0))


def _panels(count, width, height, per_row=3):
    """One panel per vehicle, at most per_row to a row; returns (figure, panels in order, spare panels hidden)."""
    columns = min(count, per_row)
    rows = (count + columns - 1) // columns
    fig, grid = plt.subplots(rows, columns, figsize=(width * columns, height * rows), squeeze=False)
    panels = [ax for row in grid for ax in row]
    for ax in panels[count:]:
        ax.set_visible(False)
    return fig, panels[:count], panels[count:]


def latency_cdf_compare(inputs, out_dir):
    """One line per family (the recommended one thick), every allocator in a second figure, linked."""
    one = _latency_cdf_compare(inputs, out_dir, every=False)
    if one is None:
        return None
    every = _latency_cdf_compare(inputs, out_dir, every=True)
    return one[0], one[1], (every[0], "The same with every allocator.")


def _latency_cdf_compare(inputs, out_dir, every):
    rows = inputs.compare["rows"]
    vehicles = list(dict.fromkeys(r["vehicle"] for r in rows))
    allocators = shown(inputs, {r["allocator"] for r in rows}, every)
    chosen = recommended(inputs)
    colors = _allocator_colors(allocators)
    fig, panels, _ = _panels(len(vehicles), 6.5, 5.0)
    counts = {}
    for ax, vehicle in zip(panels, vehicles):
        top = 0.5
        for a in allocators:
            samples = np.sort([s for r in rows if r["vehicle"] == vehicle and r["allocator"] == a
                               for s in r.get("latency_samples_us", [])])
            if samples.size == 0:
                continue
            counts[(vehicle, a)] = samples.size
            q = np.arange(1, samples.size + 1) / samples.size
            y = _nines(np.minimum(q, 1.0 - 0.5 / samples.size))
            top = max(top, y[-1])
            ax.step(samples, y, where="post", color=colors[a], label=line_label(a, chosen), **line_style(a, chosen))
        ax.set_xscale("log")
        ax.set_xlabel("wall time of one allocate(), µs (log scale, unpinned)")
        ax.set_title(f"{vehicle}: every fault case and demand set")
        _nines_axis(ax, top + 0.2)
    if not counts:
        plt.close(fig)
        return None
    figure_legend(fig, panels, columns=3 if not every else 4)
    n = min(counts.values())
    which = "every allocator" if every else "one allocator per family, the recommended ones thick"
    caption = (f"Latency CDF, {which} (float32 dashed), from the compare run: compare.json rows[].latency_samples_us "
               f"(steady_clock around each allocate(), unpinned, ≥ {n} solves per allocator and vehicle).")
    return _save(fig, out_dir, "latency_cdf_compare_all.png" if every else "latency_cdf_compare.png"), caption


def latency_cdf_bench(inputs, out_dir):
    entries = inputs.bench["entries"]
    sets = []
    for key in entries:
        allocator, _, set_name = key.partition("/")
        if allocator != "baseline" and set_name.startswith("vehicle/") and set_name.endswith("/healthy"):
            if set_name not in sets:
                sets.append(set_name)
    if not sets:
        return None
    allocators = shown(inputs, {k.partition("/")[0] for k in entries if not k.startswith("baseline/")}, False)
    chosen = recommended(inputs)
    colors = _allocator_colors(allocators)
    fig, axes = plt.subplots(1, len(sets), figsize=(6.5 * len(sets), 5.0), squeeze=False)
    levels = [0.5, 0.9, 0.99, 0.999]
    for ax, set_name in zip(axes[0], sets):
        for a in allocators:
            e = entries.get(f"{a}/{set_name}")
            if e is None:
                continue
            x = [e["p50_ns"] / 1e3, e["p90_ns"] / 1e3, e["p99_ns"] / 1e3, e["p999_ns"] / 1e3, e["max_ns"] / 1e3]
            y = list(_nines(levels)) + [3.5]
            ax.plot(x, y, marker="o", markersize=3, color=colors[a], label=line_label(a, chosen),
                    **line_style(a, chosen))
        ax.set_xscale("log")
        ax.set_xlabel("latency of one solve, µs (log scale, pinned core)")
        ax.set_title(set_name)
        _nines_axis(ax, 3.8)
        ax.axhline(3.5, color="0.6", linewidth=0.5)
        ax.text(ax.get_xlim()[0], 3.55, " max", fontsize=7, color="0.4")
    figure_legend(fig, axes[0])
    caption = (f"Latency CDF, one allocator per family (the recommended ones thick), from the benchmark: "
               f"{inputs.bench['file']} benchmarks[].p50_ns, p90_ns, "
               "p99_ns, p999_ns, max_ns of the healthy vehicle sets (the benchmark keeps percentiles, not samples: "
               "the points are those percentiles, joined).")
    return _save(fig, out_dir, "latency_cdf_bench.png"), caption


def allocation_error(inputs, out_dir):
    """The miss beyond the best allocator of each set, one family representative per row; every
    allocator in a second figure, linked."""
    one = _allocation_error(inputs, out_dir, every=False)
    every = _allocation_error(inputs, out_dir, every=True)
    return one[0], one[1], (every[0], "The same with every allocator.")


def _excess_grids(inputs, vehicle, kind, allocators, cases):
    """mean_error minus the least mean_error of the set (vehicle, case, kind): the miss beyond the best."""
    rows = [r for r in inputs.compare["rows"] if r["vehicle"] == vehicle and r["demand_kind"] == kind]
    best = {}
    for r in rows:
        best[r["fault_case"]] = min(best.get(r["fault_case"], math.inf), r["mean_error"])
    grid = np.full((len(allocators), len(cases)), np.nan)
    for r in rows:
        if r["allocator"] in allocators:
            miss = r["mean_error"] - best[r["fault_case"]]
            grid[allocators.index(r["allocator"]), cases.index(r["fault_case"])] = miss
    return grid


def _annotate(ax, grid):
    for (i, j), value in np.ndenumerate(grid):
        if np.isfinite(value):
            text = "0" if value <= EXACT else f"{value:.0e}".replace("e-0", "e-")
            ax.text(j, i, text, ha="center", va="center", fontsize=8, color="w" if value < 1e-3 else "k")


def _allocation_error(inputs, out_dir, every):
    rows = inputs.compare["rows"]
    vehicles = list(dict.fromkeys(r["vehicle"] for r in rows))
    kinds = list(dict.fromkeys(r["demand_kind"] for r in rows))
    ranks = {d["vehicle"]: {a["allocator"]: a["rank"] for a in d["ranking"]} for d in inputs.recommend}
    names = shown(inputs, {r["allocator"] for r in rows}, every)
    height = 0.3 * len(names) + 1.7
    fig, axes = plt.subplots(len(vehicles), len(kinds), figsize=(4.6 * len(kinds) + 2.8, height * len(vehicles) + 1.0),
                             squeeze=False)
    image = None
    for i, vehicle in enumerate(vehicles):
        cases = list(dict.fromkeys(r["fault_case"] for r in rows if r["vehicle"] == vehicle))
        order = sorted(names, key=lambda a: (ranks.get(vehicle, {}).get(a, 10**9), a))
        for j, kind in enumerate(kinds):
            grid = _excess_grids(inputs, vehicle, kind, order, cases)
            ax = axes[i][j]
            image = ax.imshow(np.log10(np.maximum(grid, EXACT)), vmin=np.log10(EXACT), vmax=0, cmap="viridis", aspect="auto")
            if not every:
                _annotate(ax, grid)
            ax.set_xticks(range(len(cases)))
            ax.set_xticklabels([c if len(c) <= 22 else c[:21] + "…" for c in cases], rotation=30, ha="right",
                               fontsize=9)
            ax.set_yticks(range(len(order)))
            ax.set_yticklabels([f"{ranks.get(vehicle, {}).get(a, '–')}. {a}" for a in order] if j == 0 else [],
                               fontsize=9)
            ax.set_title(f"{vehicle} — {kind} demands", fontsize=10)
    fig.tight_layout(rect=(0, 0, 0.92, 1))
    bar = fig.add_axes((0.935, 0.25, 0.012, 0.5))
    fig.colorbar(image, cax=bar, label=f"log10 miss beyond the best of the set (0 ≤ {EXACT:g})")
    caption = ("Allocation error beyond the best allocator of each set: compare.json rows[].mean_error minus the "
               "least mean_error of that vehicle, fault case and demand kind (a fraction of ‖W_v(|τ| + r)‖, r: "
               "each axis' reach; log10, dark is as good as the best, 0 printed below 1e-6). Rows by the vehicle's rank"
               + ("; every allocator." if every else "; one allocator per family (the recommended ones included)."))
    return _save(fig, out_dir, "allocation_error_all.png" if every else "allocation_error.png"), caption


def margins(inputs, out_dir):
    vehicles = inputs.margins["vehicles"]
    fig, panels, _ = _panels(len(vehicles), 6.0, 4.6)
    for ax, vehicle in zip(panels, vehicles):
        cases = [c["fault_case"] for c in vehicle["cases"]]
        y = np.arange(len(cases))
        ax.barh(y - 0.2, [100 * c["attainable_share"] for c in vehicle["cases"]], height=0.4, label="attainable set")
        ax.barh(y + 0.2, [100 * c["boundary_share"] for c in vehicle["cases"]], height=0.4, label="boundary set")
        ax.set_yticks(y)
        ax.set_yticklabels(cases, fontsize=8)
        ax.invert_yaxis()
        ax.set_xlim(0, 100)
        ax.set_xlabel("healthy demands still attainable, %")
        ax.set_title(vehicle["vehicle"])
        ax.grid(True, axis="x", alpha=0.3)
    figure_legend(fig, panels[:1], columns=2)
    caption = ("Fault-tolerance margins: margins.json vehicles[].cases[].attainable_share and boundary_share "
               "(decided by active-set-sls, status exact).")
    return _save(fig, out_dir, "margins.png"), caption


def draw_accuracy(rows, rank_threshold):
    """The accuracy study (rows of reference/accuracy_study.h, numbers as floats): error against the
    long-double reference versus κ of the conditioned families (left; solid double, dashed
    float32) and ns per allocate() (right). Returns the figure."""
    allocators = list(dict.fromkeys(r["allocator"] for r in rows))
    fig, (error_axes, latency_axes) = plt.subplots(1, 2, figsize=(13, 6.2))
    colours = plt.cm.tab20.colors
    for index, name in enumerate(allocators):
        family = [r for r in rows if r["allocator"] == name and r["family"].startswith("kappa=")]
        kappa = [float(r["family"].split("=")[1].split()[0]) for r in family]
        error = [max(r["error_max"], 1e-20) for r in family]
        style = "--" if name.endswith("-f32") else "-"
        error_axes.loglog(kappa, error, style, marker="o", label=name, color=colours[index % len(colours)])
    error_axes.set_xlabel("condition number κ of B W^-1/2 (σ_i = κ^(-i/5), 6 axes)")
    error_axes.set_ylabel("max ‖u − u_ref‖ / ‖u_ref‖")
    error_axes.set_title(f"error against the long-double reference (σ ≤ {rank_threshold:g} σ_max dropped)")
    error_axes.grid(True, which="both", alpha=0.3)
    error_axes.legend(fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.13))
    varying = [np.median([r["varying_ns"] for r in rows if r["allocator"] == a]) for a in allocators]
    constant = [np.median([r["constant_ns"] for r in rows if r["allocator"] == a]) for a in allocators]
    positions = np.arange(len(allocators))
    latency_axes.barh(positions + 0.2, varying, height=0.4, label="B changes every call")
    latency_axes.barh(positions - 0.2, constant, height=0.4, label="constant B")
    latency_axes.set_yticks(positions)
    latency_axes.set_yticklabels(allocators, fontsize=8)
    latency_axes.set_xlabel("ns per allocate() (median over cases; unpinned, indicative)")
    latency_axes.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2)
    latency_axes.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    return fig


def accuracy(inputs, out_dir):
    document = inputs.accuracy
    fig = draw_accuracy(document["rows"], document["options"]["rank_threshold"])
    caption = ("Deployment numerics of the pseudo-inverse implementations: accuracy.json rows[].error_max over the "
               "conditioned families (family kappa=…), and the median of rows[].varying_ns, constant_ns per allocator.")
    return _save(fig, out_dir, "accuracy.png"), caption


def _fault_time(scenario):
    times = [r["metrics"]["fault_time_s"] for r in scenario["runs"].values() if r["metrics"]["fault_time_s"] is not None]
    return min(times) if times else None


def _mark_fault(ax, t_fault, label=False):
    if t_fault is not None and math.isfinite(t_fault):
        ax.axvline(t_fault, color="k", linestyle=":", linewidth=1.0, label="fault (t_f)" if label else None)


def scenario_tau(scenario, runs, out_dir):
    t_fault = _fault_time(scenario)
    axes_names = ["X", "Y", "Z", "M", "N"]
    shown = [r for r in ("no-ft", "pi-qp") if r in runs]
    fig, axes = plt.subplots(len(axes_names), len(shown), figsize=(6.0 * len(shown), 10.0), sharex=True,
                             squeeze=False)
    for j, run in enumerate(shown):
        data = scenario["series"][run]
        t = np.asarray(data["t"])
        for i, axis in enumerate(axes_names):
            ax = axes[i][j]
            ax.plot(t, data["tau_d_" + axis], color="k", linewidth=1.0, label="τ demanded (controller)")
            ax.plot(t, data["tau_plant_" + axis], color=RUN_STYLES[run][0], linewidth=1.0, alpha=0.85,
                    label="τ achieved (plant actuators)")
            _mark_fault(ax, t_fault, label=(i == 0))
            ax.set_ylabel(f"{axis}, {AXIS_UNITS[axis]}")
            ax.grid(True, alpha=0.3)
        axes[0][j].set_title(f"{run}: {scenario['runs'][run]['controller']} + {scenario['runs'][run]['allocator']}",
                             fontsize=9)
        axes[-1][j].set_xlabel("time, s")
    fig.suptitle(f"{scenario['name']}: τ demanded vs achieved", fontsize=11)
    figure_legend(fig, axes[0][:1], columns=3)
    caption = (f"{scenario['name']} ({scenario['document']['description']}): τ demanded (tau_d_*) vs achieved by the "
               f"actuators (tau_plant_*), without and with fault tolerance; fault at t_f = {t_fault:g} s (dotted). "
               f"From simulation/{scenario['name']}.{{{','.join(shown)}}}.csv.")
    return _save(fig, out_dir, f"{scenario['name']}_tau.png"), caption


def scenario_commands(scenario, runs, vehicle, out_dir):
    t_fault = _fault_time(scenario)
    actuators = vehicle["actuators"]
    shown = [r for r in ("no-ft", "pi-constrained", "pi-qp") if r in runs]
    columns = 2
    rate = all("fin_rate_rms" in scenario["series"][run] for run in shown)
    rows = (len(actuators) + 1) // columns + (1 if rate else 0)
    fig, axes = plt.subplots(rows, columns, figsize=(12.0, 2.2 * rows + 0.8), sharex=True, squeeze=False)
    for k, actuator in enumerate(actuators):
        ax = axes[k // columns][k % columns]
        fin = actuator.get("type") == "fin"
        scale, unit = (180.0 / math.pi, "deg") if fin else (1.0, "N")
        for run in shown:
            data = scenario["series"][run]
            color, style = RUN_STYLES[run]
            ax.plot(data["t"], np.asarray(data["cmd_" + actuator["name"]]) * scale, color=color, linestyle=style,
                    linewidth=1.0, label=run)
        ax.axhline(actuator["upper"] * scale, color="0.5", linewidth=0.6)
        ax.axhline(actuator["lower"] * scale, color="0.5", linewidth=0.6)
        _mark_fault(ax, t_fault, label=(k == 0))
        ax.set_ylabel(f"{actuator['name']}, {unit}", fontsize=8)
        ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time, s")
    slots = rows * columns
    if rate:
        _fin_rate_panel(axes[-1][0], scenario, shown, t_fault)
        slots -= columns
    for k in range(len(actuators), slots):
        axes[k // columns][k % columns].set_visible(False)
    if rate:
        axes[-1][1].set_visible(False)
    fig.suptitle(f"{scenario['name']}: actuator commands (grey: bounds)", fontsize=11)
    figure_legend(fig, axes[0][:1], columns=4)
    caption = (f"{scenario['name']}: actuator commands u (cmd_*; thrusters in N, fins in degrees) with their bounds, "
               f"for {', '.join(shown)}; fault at t_f = {t_fault:g} s.")
    if rate:
        caption += (" Last panel: the fins' command rate (fin_rate_rms, RMS over the fins of each cycle's change, "
                    "averaged over 1 s): the chatter is heave-speed measurement noise through the controller's gains "
                    "(docs/simulation.md, \"Reading the paper's scenarios\").")
    return _save(fig, out_dir, f"{scenario['name']}_commands.png"), caption


def _fin_rate_panel(ax, scenario, runs, t_fault):
    """The fins' RMS command rate, deg/s, as a 1 s moving RMS (one cycle's rate is noise on noise)."""
    for run in runs:
        data = scenario["series"][run]
        t = np.asarray(data["t"])
        rate = np.asarray(data["fin_rate_rms"]) * 180.0 / math.pi
        window = max(1, int(round(1.0 / max(float(np.median(np.diff(t))), 1e-9)))) if t.size > 1 else 1
        smooth = np.sqrt(np.convolve(rate ** 2, np.ones(window) / window, mode="same"))
        color, style = RUN_STYLES[run]
        ax.plot(t, smooth, color=color, linestyle=style, linewidth=1.0, label=run)
    _mark_fault(ax, t_fault, label=False)
    ax.set_ylabel("fins' rate, deg/s (1 s RMS)", fontsize=8)
    ax.grid(True, alpha=0.3)


def scenario_tracking(scenario, runs, out_dir):
    t_fault = _fault_time(scenario)
    fig, axes = plt.subplots(3, 1, figsize=(12.0, 8.0), sharex=True)
    channels = [("u", "u_ref", 1.0, "surge error u − u_ref, m/s"), ("z", "z_ref", 1.0, "depth error z − z_ref, m"),
                ("psi", "psi_ref", 180.0 / math.pi, "heading error ψ − ψ_ref, deg")]
    symlog = []
    for ax, (value, reference, scale, label) in zip(axes, channels):
        spans = []
        for run in runs:
            data = scenario["series"][run]
            color, style = RUN_STYLES.get(run, (None, "-"))
            error = (np.asarray(data[value]) - np.asarray(data[reference])) * scale
            spans.append(float(np.max(np.abs(error))))
            # pi-unconstrained is the same run as pi-constrained (the plant clamps the commands):
            # drawn last, dotted, so that both show.
            ax.plot(data["t"], error, color=color, linestyle=style, linewidth=1.0, label=run,
                    zorder=3 if run == "pi-unconstrained" else 2)
        # One run far off (e.g. a depth lost for good) would flatten the others to a line: then a
        # symmetric log scale, linear within the typical run's range.
        typical = float(np.median(spans))
        if typical > 0 and max(spans) > 20 * typical:
            ax.set_yscale("symlog", linthresh=typical)
            symlog.append(label.split(",")[0])
            label += " (symlog)"
        _mark_fault(ax, t_fault, label=(ax is axes[0]))
        ax.set_ylabel(label, fontsize=9)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time, s")
    fig.suptitle(f"{scenario['name']}: tracking error", fontsize=11)
    figure_legend(fig, axes[:1], columns=6)
    caption = (f"{scenario['name']}: tracking error (columns u, z, psi minus u_ref, z_ref, psi_ref) of each run; "
               f"fault at t_f = {t_fault:g} s.")
    if symlog:
        caption += (f" {', '.join(symlog)}: symmetric log scale (linear up to the median run's largest error), "
                    "because one run is more than 20× further off than the median run.")
    return _save(fig, out_dir, f"{scenario['name']}_tracking.png"), caption

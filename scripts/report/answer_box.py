"""The answer at the top of the page, per vehicle, from recommend's ranking: the allocator to
deploy and why, the runners-up for another trade-off (fastest within a stated miss; float32),
what the usual pseudo-inverse with clipping loses against it, and what to do next. Sentences
are plain text with allocator names and commands in `backticks` (html_page and markdown_summary
render them)."""

import families
from result_checks import EXACT, NEAR, allocator_defects
from tables import excess, number

BASELINE = "clipped-pseudo-inverse"  # the kind of allocator most vehicles fly today
FAST_MISS = 1e-3                     # "fastest within a miss of" this fraction of the force scale (close tier)


class Answer:
    def __init__(self, vehicle, allocator, deploy, options, baseline, next_step, defects):
        self.vehicle = vehicle
        self.allocator = allocator  # None when no allocator is usable
        self.deploy = deploy        # one sentence
        self.options = options      # sentences: the runners-up
        self.baseline = baseline    # sentence: what clipping loses ("" when it is not in the ranking)
        self.next_step = next_step  # sentence
        self.defects = defects      # sentences: numbers not shown as fact


# recommend's tiers (method.tiers of its JSON): the upper bound of each, then "defect".
TIER_BOUNDS = (EXACT, NEAR, 1e-3, 0.1, 1.0)
TIER_NAMES = ("exact", "near-exact", "close", "approximate", "poor", "defect")


def tier(value):
    for bound, name in zip(TIER_BOUNDS, TIER_NAMES):
        if value <= bound:
            return name
    return TIER_NAMES[-1]


def usable(ranking):
    """Entries neither excluded nor carrying a defective number, in rank order."""
    return [a for a in ranking if not a["excluded"] and not allocator_defects(a)]


def latency(a):
    return f"p99 {number(a['latency_p99_us'])} µs (p50 {number(a['latency_p50_us'])})"


def deploy_sentence(a, document):
    count = len([c for c in document["fault_cases"] if c != "healthy"])
    cases = "its fault case" if count == 1 else f"its {count} fault cases"
    budget = document["options"]["latency_budget_us"]
    healthy = a.get("healthy_tier", tier(a["healthy_excess_max"]))
    faults = a.get("fault_tier", tier(a["fault_excess_max"]))
    return (f"Deploy `{a['allocator']}` on {document['vehicle']}: {healthy} when healthy "
            f"(worst miss {excess(a['healthy_excess_max'])}) and {faults} under {cases} "
            f"(worst miss {excess(a['fault_excess_max'])}), {a['attainable_exact']}/{a['attainable_solves']} "
            f"attainable and boundary demands met exactly; {latency(a)} against the budget of {budget:g} µs.")


def option_sentences(best, candidates):
    out = []
    within = [a for a in candidates if max(a["healthy_excess_max"], a["fault_excess_max"]) <= FAST_MISS]
    fastest = min(within, key=lambda a: (a["latency_p99_us"], a["latency_p50_us"])) if within else None
    if fastest is None:
        out.append(f"No allocator stays within a miss of {FAST_MISS:g} of the force scale on this vehicle.")
    elif fastest is best:
        out.append(f"Fastest within a miss of {FAST_MISS:g} of the force scale: `{best['allocator']}` itself.")
    else:
        out.append(f"Fastest within a miss of {FAST_MISS:g} of the force scale: `{fastest['allocator']}` (rank "
                   f"{fastest['rank']}), {latency(fastest)} against {number(best['latency_p99_us'])} µs, worst miss "
                   f"under faults {excess(fastest['fault_excess_max'])}.")
    floats = [a for a in candidates if a["allocator"].endswith("-f32")]
    if best["allocator"].endswith("-f32"):
        out.append("For a single-precision FPU (no double): the recommendation is float32 already.")
    elif floats:
        f = floats[0]
        out.append(f"For a single-precision FPU (no double): `{f['allocator']}` (rank {f['rank']}), "
                   f"{tier(f['fault_excess_max'])} under faults (worst miss {excess(f['fault_excess_max'])}), "
                   f"{latency(f)}.")
    else:
        out.append("For a single-precision FPU: no float32 allocator is usable on this vehicle.")
    return out


def percent_of_scale(value):
    return "0" if value <= EXACT else f"{100.0 * value:.2g} %"


def baseline_sentence(best, ranking):
    clipped = next((a for a in ranking if a["allocator"] == BASELINE), None)
    if clipped is None:
        return ""
    if clipped is best:
        return f"The pseudo-inverse with clipping (`{BASELINE}`) is itself the recommendation here."
    if allocator_defects(clipped):
        return f"The pseudo-inverse with clipping (`{BASELINE}`) has a defective number; see the defects below."
    ratio = best["latency_p99_us"] / clipped["latency_p99_us"] if clipped["latency_p99_us"] > 0 else float("inf")
    return (f"What the pseudo-inverse with clipping (`{BASELINE}`, rank {clipped['rank']}) loses: under faults it "
            f"misses by up to {percent_of_scale(clipped['fault_excess_max'])} of the force scale (mean "
            f"{percent_of_scale(clipped['fault_excess_mean'])}), healthy by up to "
            f"{percent_of_scale(clipped['healthy_excess_max'])}, and meets {clipped['attainable_exact']}/"
            f"{clipped['attainable_solves']} demands exactly, where `{best['allocator']}` misses by "
            f"{percent_of_scale(best['fault_excess_max'])} under faults; clipping is {ratio:.2g}× faster at p99 "
            f"({number(clipped['latency_p99_us'])} µs against {number(best['latency_p99_us'])} µs).")


def next_sentence(best, vehicle):
    return (f"Next: benchmark it pinned, `taskset -c 1 build/release/bench/allocator_latency "
            f"--benchmark_filter='^{best['allocator']}/(vehicle|library)/{vehicle}/'` (bench/README.md), and read "
            f"{families.docs_page(best['allocator'])}.")


def defect_sentences(ranking, name):
    return [f"{name}: ranking[{i}] ({a['allocator']}).{field} = {value!r}: {why} — a defect of the allocator or of "
            "the metric, not a result; the allocator is not recommended on it."
            for i, a in enumerate(ranking) for field, value, why in allocator_defects(a)]


def unbroken(text):
    """No line break inside a number and its unit."""
    return text.replace(" µs", "\u00a0µs").replace(" %", "\u00a0%")


def answer(document, name):
    ranking = document["ranking"]
    vehicle = document["vehicle"]
    defects = defect_sentences(ranking, name)
    candidates = usable(ranking)
    if not candidates:
        return Answer(vehicle, None, f"No allocator is usable on {vehicle}: every one is excluded or has a defective "
                      "number (see the ranking).", [], "", "", defects)
    best = candidates[0]
    return Answer(vehicle, best["allocator"], unbroken(deploy_sentence(best, document)),
                  [unbroken(o) for o in option_sentences(best, candidates)], unbroken(baseline_sentence(best, ranking)),
                  next_sentence(best, vehicle), defects)


def answers(inputs):
    return [answer(document, name) for document, name in zip(inputs.recommend, inputs.recommend_files)]


def definition(documents):
    """The miss, the tiers and how latency was measured, from recommend's method."""
    text = ("Miss: (‖W_v(Bu−τ)‖ − ‖W_v(Bu_best−τ)‖)⁺ / ‖W_v(|τ| + r)‖, the error beyond the least attainable "
            "(Bu_best: an independent bounded least-squares solve in long double), as a fraction of the force scale "
            "(r: each axis' reach). Tiers of the worst miss: " +
            ", ".join(f"{n} ≤ {b:g}" for n, b in zip(TIER_NAMES, TIER_BOUNDS)) +
            "; within a tier the faster p99 wins; 0 printed for at most " + f"{EXACT:g}.")
    method = documents[0].get("method", {}).get("latency") if documents else None
    if method:
        where = f"pinned to CPU {method['cpu']}" if method.get("pinned") else "unpinned (pinning failed)"
        text += (f" Latency: allocate() timed in-process, {where}, {method['repeats']} passes of "
                 f"{method['samples_per_pass']} solves per fault case; p99 is the median of the passes' p99.")
    return text

"""Which result numbers cannot be right, so the page flags them as defects instead of printing
them as fact. An excess or an allocation error is a fraction of ‖W_v(|τ| + r)‖ (the force scale):
within bounds it lies in [0, 1]; anything non-finite, beyond 1e100 in size, an excess or error
outside [0, 1], a negative latency or a command outside its bounds is a defect of the allocator or
of the metric."""

import math

EXACT = 1e-9    # recommend's exact tier and tie: excess ≤ 1e-9 of the force scale (shown as 0)
NEAR = 1e-6     # recommend's near-exact tier
ABSURD = 1e100  # no result of ftalloc is this large
# compare.json and campaign_<i>.json: fractions of the force scale
FRACTION_KEYS = ("mean_error", "max_error", "error_p50", "error_p90", "error_p99", "error_max")


class Defect:
    def __init__(self, file, where, value, why):
        self.file, self.where, self.value, self.why = file, where, value, why

    def text(self):
        return f"{self.file}: {self.where} = {self.value!r}: {self.why}"


def why_defect(value, key=""):
    """None when `value` (a JSON number under `key`) can be right, else why not."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    value = float(value)
    if not math.isfinite(value):
        return "not finite"
    if abs(value) > ABSURD:
        return f"larger than {ABSURD:g}"
    if "excess" in key or key in FRACTION_KEYS:
        if value > 1.0:
            return "a fraction of the force scale above 1"
        if value < -EXACT:  # below 0 by more than the exact tier: not rounding
            return "a miss below 0"
    if "latency" in key and value < 0:
        return "a negative latency"
    if key == "bound_violations" and value != 0:
        return "commands outside their bounds"
    return None


def scan_document(document, file, where="", key=""):
    """Every defect in one parsed JSON document, with its JSON path."""
    found = []
    if isinstance(document, dict):
        for k, v in document.items():
            found += scan_document(v, file, f"{where}.{k}" if where else k, k)
    elif isinstance(document, list):
        for i, v in enumerate(document):
            found += scan_document(v, file, f"{where}[{i}]", key)
    else:
        why = why_defect(document, key)
        if why:
            found.append(Defect(file, where, document, why))
    return found


def scan(inputs):
    """Defects in every result file the page shows numbers from."""
    documents = [(inputs.compare, inputs.files_named("compare")), (inputs.margins, inputs.files_named("margins")),
                 (inputs.accuracy, inputs.accuracy_file)]
    documents += list(zip(inputs.recommend, inputs.recommend_files))
    if inputs.claims is not None:
        documents.append((inputs.claims, inputs.files_named("paper claims")))
    documents += [(s["document"], s["metrics_file"]) for s in inputs.scenarios]
    documents += list(zip(inputs.campaigns, inputs.campaign_files))
    if inputs.deployment is not None:
        documents.append((inputs.deployment, inputs.files_named("deployment on Cortex-M (QEMU)")))
    found = []
    for document, name in documents:
        found += scan_document({k: v for k, v in document.items() if k != "provenance"}, name)
    return found


def allocator_defects(entry):
    """The defective numbers of one recommend ranking entry, as (field, value, why)."""
    return [(k, entry[k], why_defect(entry[k], k)) for k in sorted(entry) if why_defect(entry[k], k)]

"""Loading and checking the result files of `ftalloc report` (report_inputs.json and the files it
names). Every problem raises InputError naming the file and what is wrong with it, so the page is
never drawn from a half-read result."""

import csv
import json
import math
import os


# The fields of an accuracy row (reference/accuracy_study.h, AccuracyRow): two names, then numbers.
ACCURACY_FIELDS = ["family", "allocator", "cases", "reference_condition", "reference_rank", "error_median", "error_max",
                   "rank_mismatches", "varying_ns", "constant_ns"]


# The fields of a campaign summary row (reference/campaign_summary.h, CampaignSummary::ToJson).
CAMPAIGN_ROW_FIELDS = ["allocator", "demand_kind", "records", "exact", "best_effort", "other", "error_p50", "error_p90",
                       "error_p99", "error_max", "bound_violations", "latency_p50_us", "latency_p99_us"]


# The fields of an allocator of a deployment target (embedded/deployment.py) that the page reads,
# and those of them that are numbers.
DEPLOYMENT_FIELDS = ["allocator", "solves", "float32", "allocator_flash_bytes", "ram_bytes", "stack_bytes",
                     "instructions", "demands_compared", "disagreements"]
DEPLOYMENT_NUMBERS = ["allocator_flash_bytes", "ram_bytes", "stack_bytes", "demands_compared", "disagreements"]


class InputError(Exception):
    """A missing, unreadable or malformed result file; the message names the file."""


def load_json(directory, name):
    path = os.path.join(directory, name)
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise InputError(f"{path}: missing (run `ftalloc report` to produce it)") from None
    except (OSError, ValueError) as error:
        raise InputError(f"{path}: not valid JSON: {error}") from None


def require(document, keys, path, where=""):
    """Checks that `document` (a dict) has `keys`; `where` says which part of the file it is."""
    if not isinstance(document, dict):
        raise InputError(f"{path}: {where or 'top level'}: expected an object, got {type(document).__name__}")
    for key in keys:
        if key not in document:
            raise InputError(f"{path}: {where + '.' if where else ''}{key}: missing")


def require_number(value, path, where):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or (isinstance(value, float) and math.isnan(value)):
        raise InputError(f"{path}: {where}: expected a number, got {value!r}")
    return float(value)


def check_provenance(document, path):
    require(document, ["provenance"], path)
    require(document["provenance"], ["ftalloc_version", "git_commit", "machine", "created_utc"], path, "provenance")


class Inputs:
    """Everything the page shows, read and checked. Attributes hold the parsed documents; `files`
    lists (label, file name) of every result file the page is drawn from."""

    def __init__(self, directory):
        self.directory = directory
        self.manifest_name = "report_inputs.json"
        self.manifest = load_json(directory, self.manifest_name)
        path = os.path.join(directory, self.manifest_name)
        require(self.manifest, ["format", "provenance", "options", "files", "command", "vehicles"], path)
        if self.manifest["format"] != "ftalloc-report-inputs/1":
            raise InputError(f"{path}: format: expected ftalloc-report-inputs/1, got {self.manifest['format']!r}")
        files = self.manifest["files"]
        require(files, ["compare", "margins", "recommend", "scenarios", "claims", "accuracy"], path, "files")
        self.files = [("report inputs", self.manifest_name)]
        self.vehicles = self._vehicles(self.manifest["vehicles"], path)
        self.compare = self._compare(files["compare"])
        self.margins = self._margins(files["margins"])
        self.recommend_files = list(files["recommend"])
        self.recommend = [self._recommend(name) for name in self.recommend_files]
        # No closed-loop section when no scenario was simulated (files.scenarios = [], claims = null).
        self.claims = self._claims(files["claims"]) if files["claims"] is not None else None
        self.scenarios = [self._scenario(entry, path) for entry in files["scenarios"]]
        if bool(self.scenarios) != (self.claims is not None):
            raise InputError(f"{path}: files.claims: expected with scenarios and null without them")
        self.accuracy_file = files["accuracy"]
        self.accuracy = self._accuracy(files["accuracy"])
        if files.get("accuracy_csv"):
            self.files.append(("accuracy rows (CSV)", files["accuracy_csv"]))
        self.bench = self._bench(files["bench"]) if files.get("bench") else None
        if files.get("compare_csv"):
            self.files.append(("compare rows (CSV)", files["compare_csv"]))
        self.campaign_files = list(files.get("campaigns", []))
        self.campaigns = [self._campaign(name) for name in self.campaign_files]
        # Optional: null where the build cannot read the heap.
        self.footprints = self._footprints(files["footprints"]) if files.get("footprints") else None
        # Optional: null where the data directory ships no Cortex-M measurements.
        self.deployment = self._deployment(files["deployment"]) if files.get("deployment") else None

    def path(self, name):
        return os.path.join(self.directory, name)

    def files_named(self, label):
        return next(name for l, name in self.files if l == label)

    def _vehicles(self, vehicles, path):
        if not isinstance(vehicles, list) or not vehicles:
            raise InputError(f"{path}: vehicles: expected a non-empty array")
        for i, vehicle in enumerate(vehicles):
            require(vehicle, ["name", "description", "axes", "actuators", "fault_cases"], path, f"vehicles[{i}]")
        return vehicles

    def _compare(self, name):
        document = load_json(self.directory, name)
        path = self.path(name)
        check_provenance(document, path)
        require(document, ["options", "vehicles", "rows"], path)
        if not document["rows"]:
            raise InputError(f"{path}: rows: empty")
        for i, row in enumerate(document["rows"]):
            where = f"rows[{i}]"
            require(row, ["vehicle", "fault_case", "demand_kind", "allocator", "solves", "mean_error", "max_error",
                          "bound_violations", "latency_p50_us", "latency_p99_us"], path, where)
            for key in ("mean_error", "max_error", "latency_p50_us", "latency_p99_us"):
                require_number(row[key], path, f"{where}.{key}")
            for j, sample in enumerate(row.get("latency_samples_us", [])):
                require_number(sample, path, f"{where}.latency_samples_us[{j}]")
        self.files.append(("compare", name))
        return document

    def _campaign(self, name):
        """A campaign file read through by `ftalloc report --campaign` (campaign_<i>.json)."""
        document = load_json(self.directory, name)
        path = self.path(name)
        check_provenance(document, path)
        require(document, ["file", "campaign", "records", "expected_records", "complete", "rows"], path)
        for i, row in enumerate(document["rows"]):
            where = f"rows[{i}]"
            require(row, CAMPAIGN_ROW_FIELDS, path, where)
            for key in CAMPAIGN_ROW_FIELDS[2:]:
                require_number(row[key], path, f"{where}.{key}")
        self.files.append((f"campaign {document['file']}", name))
        return document

    def _margins(self, name):
        document = load_json(self.directory, name)
        path = self.path(name)
        check_provenance(document, path)
        require(document, ["options", "vehicles"], path)
        for i, vehicle in enumerate(document["vehicles"]):
            require(vehicle, ["vehicle", "cases"], path, f"vehicles[{i}]")
            for j, case in enumerate(vehicle["cases"]):
                where = f"vehicles[{i}].cases[{j}]"
                require(case, ["fault_case", "attainable_share", "boundary_share", "axes"], path, where)
                require_number(case["attainable_share"], path, where + ".attainable_share")
                require_number(case["boundary_share"], path, where + ".boundary_share")
                for k, axis in enumerate(case["axes"]):
                    require(axis, ["axis", "support_min", "support_max", "pure_min", "pure_max"], path,
                            f"{where}.axes[{k}]")
        self.files.append(("margins", name))
        return document

    def _recommend(self, name):
        document = load_json(self.directory, name)
        path = self.path(name)
        check_provenance(document, path)
        require(document, ["options", "vehicle", "fault_cases", "ranking"], path)
        if not document["ranking"]:
            raise InputError(f"{path}: ranking: empty")
        for i, a in enumerate(document["ranking"]):
            require(a, ["rank", "allocator", "excluded", "exclusion", "attainable_solves", "attainable_exact",
                        "healthy_excess_max", "fault_excess_max", "latency_p50_us", "latency_p99_us", "reasons"],
                    path, f"ranking[{i}]")
        self.files.append((f"recommend ({document['vehicle']})", name))
        return document

    def _claims(self, name):
        document = load_json(self.directory, name)
        path = self.path(name)
        check_provenance(document, path)
        require(document, ["claims"], path)
        for i, claim in enumerate(document["claims"]):
            require(claim, ["claim", "scenario", "measure", "runs", "measured", "verdict"], path, f"claims[{i}]")
        self.files.append(("paper claims", name))
        if os.path.exists(self.path("claims.md")):
            self.files.append(("paper claims (Markdown)", "claims.md"))
        return document

    def _scenario(self, entry, manifest_path):
        require(entry, ["name", "metrics", "figures", "vehicle_file"], manifest_path, "files.scenarios[]")
        document = load_json(self.directory, entry["metrics"])
        path = self.path(entry["metrics"])
        check_provenance(document, path)
        require(document, ["scenario", "description", "vehicle_file", "runs"], path)
        runs = {}
        for i, run in enumerate(document["runs"]):
            require(run, ["name", "controller", "allocator", "metrics"], path, f"runs[{i}]")
            require(run["metrics"], ["fault_time_s", "tracking_after_fault", "allocation_error_rms_after_fault",
                                     "recovery_time_s"], path, f"runs[{i}].metrics")
            require(run["metrics"]["tracking_after_fault"], ["surge_rms_m_per_s", "depth_rms_m", "yaw_rms_rad"], path,
                    f"runs[{i}].metrics.tracking_after_fault")
            runs[run["name"]] = run
        scenario = {"name": entry["name"], "metrics_file": entry["metrics"], "document": document, "runs": runs,
                    "vehicle_file": entry["vehicle_file"],
                    "figures": bool(entry["figures"]), "series": {}}
        self.files.append((f"scenario {entry['name']} (metrics)", entry["metrics"]))
        if scenario["figures"]:
            for run_name in self.manifest["options"].get("figure_runs", []):
                if run_name not in runs:
                    raise InputError(f"{path}: runs: no run named {run_name!r} (a figure run)")
                series_name = runs[run_name].get("time_series")
                if not series_name:
                    raise InputError(f"{path}: runs[{run_name}].time_series: missing (its CSV was not written)")
                relative = os.path.join(os.path.dirname(entry["metrics"]), series_name)
                scenario["series"][run_name] = load_series(self.directory, relative)
                self.files.append((f"scenario {entry['name']}, run {run_name} (time series)", relative))
        return scenario

    def _footprints(self, name):
        """Each allocator's heap at (m, n) (`ftalloc report`, reference::MeasureFootprint)."""
        document = load_json(self.directory, name)
        path = self.path(name)
        check_provenance(document, path)
        require(document, ["axes", "actuators", "rows"], path)
        for i, row in enumerate(document["rows"]):
            where = f"rows[{i}]"
            require(row, ["allocator", "allocation_free", "created_bytes", "sized_bytes"], path, where)
            for key in ("created_bytes", "sized_bytes"):
                require_number(row[key], path, f"{where}.{key}")
        self.files.append(("memory footprint", name))
        return document

    def _deployment(self, name):
        """The Cortex-M measurements shipped with ftalloc (data/deployment/cortex_m.json, copied)."""
        document = load_json(self.directory, name)
        path = self.path(name)
        require(document, ["format", "budget", "targets"], path)
        if document["format"] != "ftalloc-deployment/1":
            raise InputError(f"{path}: format: expected ftalloc-deployment/1, got {document['format']!r}")
        check_provenance(document, path)
        require(document["provenance"], ["compiler", "emulator"], path, "provenance")
        require(document["budget"], ["flash_bytes", "ram_bytes"], path, "budget")
        for key in ("flash_bytes", "ram_bytes"):
            require_number(document["budget"][key], path, f"budget.{key}")
        if not isinstance(document["targets"], list) or not document["targets"]:
            raise InputError(f"{path}: targets: expected a non-empty array")
        for i, target in enumerate(document["targets"]):
            check_deployment_target(target, path, f"targets[{i}]")
        self.files.append(("deployment on Cortex-M (QEMU)", name))
        return document

    def _accuracy(self, name):
        document = load_json(self.directory, name)
        path = self.path(name)
        check_provenance(document, path)
        require(document, ["options", "rows"], path)
        require(document["options"], ["rank_threshold", "actuators", "cases_per_family"], path, "options")
        if not document["rows"]:
            raise InputError(f"{path}: rows: empty")
        for i, row in enumerate(document["rows"]):
            where = f"rows[{i}]"
            require(row, ACCURACY_FIELDS, path, where)
            for key in ACCURACY_FIELDS[2:]:
                require_number(row[key], path, f"{where}.{key}")
        self.files.append(("accuracy study (ftalloc accuracy)", name))
        return document

    def _bench(self, name):
        document = load_json(self.directory, name)
        path = self.path(name)
        require(document, ["context", "benchmarks"], path)
        entries = {}
        for i, entry in enumerate(document["benchmarks"]):
            require(entry, ["name"], path, f"benchmarks[{i}]")
            if entry.get("error_occurred"):
                raise InputError(f"{path}: {entry['name']}: {entry.get('error_message', 'error')}")
            if entry.get("run_type") == "aggregate" and entry.get("aggregate_name") != "median":
                continue
            key = (entry.get("run_name") or entry["name"]).split("/iterations:")[0]
            for suffix in ("/manual_time", "/real_time"):
                key = key[:-len(suffix)] if key.endswith(suffix) else key
            if key.startswith("instructions/"):
                continue
            if not key.startswith("baseline/"):
                require(entry, ["p50_ns", "p90_ns", "p99_ns", "p999_ns", "max_ns"], path, f"benchmarks[{i}] ({key})")
            entries[key] = entry
        if not entries:
            raise InputError(f"{path}: benchmarks: no latency benchmarks in it")
        self.files.append(("benchmark run (bench/allocator_latency)", name))
        return {"context": document["context"], "entries": entries, "file": name}


def check_deployment_target(target, path, where):
    """One target of a deployment file: the fields the deployment table and its notes read."""
    require(target, ["target", "board", "flags", "problems", "harness", "allocators", "recommendation"], path, where)
    require(target["harness"], ["flash_bytes", "static_ram_bytes"], path, f"{where}.harness")
    for key in ("flash_bytes", "static_ram_bytes"):
        require_number(target["harness"][key], path, f"{where}.harness.{key}")
    if not isinstance(target["allocators"], list) or not target["allocators"]:
        raise InputError(f"{path}: {where}.allocators: expected a non-empty array")
    for j, a in enumerate(target["allocators"]):
        at = f"{where}.allocators[{j}]"
        require(a, DEPLOYMENT_FIELDS, path, at)
        if not isinstance(a["float32"], bool):
            raise InputError(f"{path}: {at}.float32: expected true or false, got {a['float32']!r}")
        for key in DEPLOYMENT_NUMBERS:
            require_number(a[key], path, f"{at}.{key}")
        require(a["instructions"], ["median", "p99", "max"], path, f"{at}.instructions")
        for key in ("median", "p99", "max"):
            require_number(a["instructions"][key], path, f"{at}.instructions.{key}")
    if not isinstance(target["recommendation"], list):
        raise InputError(f"{path}: {where}.recommendation: expected an array")
    for k, part in enumerate(target["recommendation"]):
        require(part, ["part"], path, f"{where}.recommendation[{k}]")
        if "within_budget" in part and not isinstance(part["within_budget"], bool):
            raise InputError(f"{path}: {where}.recommendation[{k}].within_budget: expected true or false")


def load_series(directory, name):
    """A simulate CSV as {column: [floats]} (the status column kept as text)."""
    path = os.path.join(directory, name)
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            header = next(reader, None)
            if not header or header[0] != "t":
                raise InputError(f"{path}: not a simulate time series (first column must be t)")
            columns = {h: [] for h in header}
            for line_number, row in enumerate(reader, start=2):
                if len(row) != len(header):
                    raise InputError(f"{path}: line {line_number}: {len(row)} fields, the header has {len(header)}")
                for h, value in zip(header, row):
                    if h == "status":
                        columns[h].append(value)
                        continue
                    try:
                        columns[h].append(float(value))
                    except ValueError:
                        raise InputError(f"{path}: line {line_number}: {h}: not a number: {value!r}") from None
    except FileNotFoundError:
        raise InputError(f"{path}: missing (a figure run's time series)") from None
    except OSError as error:
        raise InputError(f"{path}: {error}") from None
    if not columns["t"]:
        raise InputError(f"{path}: no rows")
    return columns

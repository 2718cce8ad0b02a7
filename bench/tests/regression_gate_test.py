"""The gate's comparison logic on doctored runs: each rule must pass inside its limit and fail
just outside it. Run by ctest as bench.gate_logic; needs no build."""

import copy
import io
import json
import os
import sys
import tempfile
import unittest
from contextlib import redirect_stderr, redirect_stdout

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import regression_gate as gate  # noqa: E402


def entry(name, **counters):
    e = {"name": name + "/iterations:1024/manual_time", "run_name": name + "/iterations:1024/manual_time",
         "run_type": "iteration", "iterations": 1024, "real_time": 1.0, "cpu_time": 1.0,
         "time_unit": "ns"}
    e.update(counters)
    return e


def make_run():
    return {"context": {}, "benchmarks": [
        entry("warm-active-set-wls/warm-trajectory/(6,8)", iterations_median=2, iterations_max=6,
              iterations_mean=1.5, allocations_per_solve=0, allocations_max=0, unusable_share=0,
              allocation_free_claimed=1, p50_per_llt_solve_only=1.5, p99_per_llt_solve_only=2.0,
              p50_per_llt_factor_solve=0.8, p99_per_llt_factor_solve=0.9, saturated_share=0.5),
        entry("warm-active-set-wls/cold-set/(6,8)", iterations_median=3, iterations_max=7,
              iterations_mean=2.5, allocations_per_solve=0, allocations_max=0, unusable_share=0,
              allocation_free_claimed=1, p50_per_llt_factor_solve=1.1, p99_per_llt_factor_solve=1.4),
        {"name": "instructions/warm-active-set-wls/cold-set/(6,8)",
         "run_name": "instructions/warm-active-set-wls/cold-set/(6,8)", "run_type": "iteration",
         "iterations": 32, "real_time": 10000.0, "cpu_time": 10000.0, "time_unit": "ns",
         "instructions_per_solve": 10000.0},
    ]}


def entries(run):
    return gate.entries_of(run, "test")


def verdicts(rows):
    return {(r[0], r[1]): r[6] for r in rows}


class DeterministicCounters(unittest.TestCase):
    def scaled(self, key, counter, factor):
        run = make_run()
        for e in run["benchmarks"]:
            if gate.benchmark_key(e) == key:
                e[counter] = e[counter] * factor
        return gate.compare(entries(make_run()), entries(run), ratios="skip", summary="skip")

    def test_identical_runs_pass_with_nothing_moved(self):
        rows = gate.compare(entries(make_run()), entries(make_run()))
        self.assertEqual(rows, [])

    def test_instructions_may_grow_by_less_than_two_percent(self):
        key = "instructions/warm-active-set-wls/cold-set/(6,8)"
        self.assertEqual(verdicts(self.scaled(key, "instructions_per_solve", 1.019))[(key, "instructions_per_solve")], "moved")
        self.assertEqual(verdicts(self.scaled(key, "instructions_per_solve", 1.021))[(key, "instructions_per_solve")], "REGRESSION")
        self.assertEqual(verdicts(self.scaled(key, "instructions_per_solve", 0.5))[(key, "instructions_per_solve")], "improved")

    def test_iterations_growing_three_percent_is_a_regression(self):
        key = "warm-active-set-wls/cold-set/(6,8)"
        self.assertEqual(verdicts(self.scaled(key, "iterations_mean", 1.03))[(key, "iterations_mean")], "REGRESSION")

    def test_one_allocation_where_there_were_none_is_a_regression(self):
        run = make_run()
        run["benchmarks"][0]["allocations_per_solve"] = 1 / 1024
        rows = gate.compare(entries(make_run()), entries(run))
        key = "warm-active-set-wls/warm-trajectory/(6,8)"
        self.assertEqual(verdicts(rows)[(key, "allocations_per_solve")], "REGRESSION")
        self.assertEqual(rows[0][4], float("inf"))


    def test_an_allocation_free_claim_is_held_even_against_a_bad_baseline(self):
        bad = make_run()
        bad["benchmarks"][1]["allocations_per_solve"] = 2.0
        rows = gate.compare(entries(bad), entries(bad), ratios="skip", summary="skip")
        key = "warm-active-set-wls/cold-set/(6,8)"
        self.assertEqual(verdicts(rows)[(key, "allocations_per_solve")], "REGRESSION")
        bad["benchmarks"][1]["allocation_free_claimed"] = 0  # an allocator that says it allocates
        self.assertEqual(gate.compare(entries(bad), entries(bad)), [])


class TimingRatios(unittest.TestCase):
    def run_with_p50_factor(self, factor, **options):
        run = make_run()
        for e in run["benchmarks"]:
            for counter in list(e):
                if counter.startswith("p50_per_"):
                    e[counter] *= factor
        return gate.compare(entries(make_run()), entries(run), **options)

    def test_warm_sets_are_held_to_the_solve_only_baseline(self):
        key = "warm-active-set-wls/warm-trajectory/(6,8)"
        rows = verdicts(self.run_with_p50_factor(1.3, summary="skip"))
        self.assertEqual(rows[(key, "p50_per_llt_solve_only")], "REGRESSION")
        self.assertNotIn((key, "p50_per_llt_factor_solve"), rows)

    def test_ratios_may_grow_by_less_than_a_quarter(self):
        rows = self.run_with_p50_factor(1.2)
        self.assertFalse([r for r in rows if r[6] == "REGRESSION"])
        rows = self.run_with_p50_factor(1.3)
        self.assertTrue([r for r in rows if r[6] == "REGRESSION"])

    def test_report_mode_shows_but_does_not_fail(self):
        rows = self.run_with_p50_factor(3.0, ratios="report", summary="report")
        self.assertFalse([r for r in rows if r[6] == "REGRESSION"])
        self.assertTrue([r for r in rows if r[6] == "report"])

    def test_geometric_mean_catches_an_allocator_slower_everywhere(self):
        rows = self.run_with_p50_factor(1.5, ratios="skip")
        summary = [r for r in rows if "geometric mean" in r[0]]
        self.assertEqual(len(summary), 1)
        self.assertEqual(summary[0][6], "REGRESSION")
        self.assertAlmostEqual(summary[0][4], 0.5)

    def test_geometric_mean_forgives_one_noisy_set(self):
        run = make_run()
        run["benchmarks"][0]["p50_per_llt_solve_only"] *= 1.4   # one set up 40 %
        run["benchmarks"][1]["p50_per_llt_factor_solve"] /= 1.3  # the other down
        rows = gate.compare(entries(make_run()), entries(run), ratios="report")
        self.assertFalse([r for r in rows if r[6] == "REGRESSION"])


class Entries(unittest.TestCase):
    def test_a_missing_benchmark_fails_unless_allowed(self):
        run = make_run()
        del run["benchmarks"][1]
        self.assertIn("missing", [r[6] for r in gate.compare(entries(make_run()), entries(run))])
        self.assertNotIn("missing", [r[6] for r in gate.compare(entries(make_run()), entries(run), allow_missing=True)])

    def test_only_new_entries_are_added_to_a_baseline(self):
        baseline = make_run()
        run = make_run()
        run["benchmarks"][0]["iterations_median"] = 99  # held in the baseline: must not change
        run["benchmarks"].append(entry("clipped-pseudo-inverse-f32/cold-set/(6,8)", iterations_median=1))
        run["context"] = {"ftalloc_git_commit": "abc", "ftalloc_gate": {"created_utc": "now"}}
        merged, keys = gate.add_new_entries(baseline, run)
        self.assertEqual(keys, ["clipped-pseudo-inverse-f32/cold-set/(6,8)"])
        self.assertEqual(merged["benchmarks"][:3], baseline["benchmarks"])
        self.assertEqual(len(merged["benchmarks"]), 4)
        self.assertEqual(merged["context"]["ftalloc_gate_additions"][0]["allocators"], ["clipped-pseudo-inverse-f32"])
        self.assertEqual(entries(baseline)["warm-active-set-wls/warm-trajectory/(6,8)"]["iterations_median"], 2)
        self.assertEqual(verdicts(gate.compare(entries(merged), entries(run))),
                         {("warm-active-set-wls/warm-trajectory/(6,8)", "iterations_median"): "REGRESSION"})

    def test_a_new_allocator_is_listed_not_failed(self):
        run = make_run()
        run["benchmarks"].append(entry("faster-wls/cold-set/(6,8)", iterations_mean=1))
        rows = gate.compare(entries(make_run()), entries(run))
        self.assertEqual([r[6] for r in rows], ["new"])

    def test_the_peers_of_a_peers_build_are_left_out(self):
        run = make_run()
        run["benchmarks"].append(entry("daqp-wls/cold-set/(6,8)", iterations_mean=1))
        run["benchmarks"].append(dict(run["benchmarks"][2], name="instructions/daqp-wls/cold-set/(6,8)",
                                      run_name="instructions/daqp-wls/cold-set/(6,8)"))
        with tempfile.TemporaryDirectory() as build:
            self.assertEqual(gate.peer_allocators(build), set())
            os.makedirs(os.path.join(build, "peers"))
            with open(os.path.join(build, "peers", "peer_allocators.txt"), "w") as f:
                f.write("daqp-wls\nosqp-wls\n")
            peers = gate.peer_allocators(build)
        self.assertEqual(peers, {"daqp-wls", "osqp-wls"})
        self.assertEqual(gate.without_peers(run, peers), make_run())
        self.assertEqual(gate.compare(entries(make_run()), entries(run)), [])

    def test_short_and_full_names_share_a_key(self):
        self.assertEqual(gate.benchmark_key({"name": "a/cold-set/(6,8)/manual_time"}), "a/cold-set/(6,8)")
        self.assertEqual(gate.benchmark_key({"name": "a/cold-set/(6,8)/iterations:1024/manual_time"}), "a/cold-set/(6,8)")

    def test_repetitions_are_gated_on_their_median(self):
        run = make_run()
        first = run["benchmarks"][1]
        run["benchmarks"] = [dict(first, iterations_mean=100.0),
                             dict(first, run_type="aggregate", aggregate_name="mean", iterations_mean=50.0),
                             dict(first, run_type="aggregate", aggregate_name="median", iterations_mean=2.5)]
        self.assertEqual(entries(run)["warm-active-set-wls/cold-set/(6,8)"]["iterations_mean"], 2.5)


class CommandLine(unittest.TestCase):
    def write(self, directory, name, run):
        path = os.path.join(directory, name)
        with open(path, "w") as f:
            json.dump(run, f)
        return path

    def test_exit_status_is_one_on_a_doctored_slowdown_and_zero_otherwise(self):
        with tempfile.TemporaryDirectory() as d:
            base = self.write(d, "base.json", make_run())
            slow = make_run()
            slow["benchmarks"][2]["instructions_per_solve"] *= 2  # an extra solve per cycle
            slow_path = self.write(d, "slow.json", slow)
            with redirect_stdout(io.StringIO()) as out:
                self.assertEqual(gate.main(["compare", base, slow_path]), 1)
            self.assertIn("REGRESSION", out.getvalue())
            self.assertIn("+100.0%", out.getvalue())
            with redirect_stdout(io.StringIO()):
                self.assertEqual(gate.main(["compare", base, base]), 0)

    def test_exit_status_is_two_on_unreadable_input(self):
        with tempfile.TemporaryDirectory() as d:
            bad = os.path.join(d, "bad.json")
            with open(bad, "w") as f:
                f.write("{not json")
            with redirect_stdout(io.StringIO()), redirect_stderr(io.StringIO()) as err:
                self.assertEqual(gate.main(["compare", bad, bad]), 2)
            self.assertIn("bad.json", err.getvalue())

    def test_the_committed_baseline_fails_against_itself_with_three_percent_more_instructions(self):
        committed = gate.DEFAULT_BASELINE
        if not os.path.exists(committed):
            self.skipTest("no committed baseline yet")
        with open(committed) as f:
            run = json.load(f)
        doctored = copy.deepcopy(run)
        for e in doctored["benchmarks"]:
            if "instructions_per_solve" in e:
                e["instructions_per_solve"] *= 1.03
        rows = gate.compare(entries(run), entries(doctored))
        regressions = [r for r in rows if r[6] == "REGRESSION"]
        instruction_entries = [e for e in run["benchmarks"] if "instructions_per_solve" in e]
        self.assertTrue(instruction_entries)
        self.assertEqual(len(regressions), len(instruction_entries))


class CallgrindDumps(unittest.TestCase):
    def test_reads_the_window_name_solves_and_totals(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "callgrind.out.3"), "w") as f:
                f.write("# callgrind format\nversion: 1\n"
                        "desc: Trigger: Client Request: ftalloc|pseudo-inverse/cold-set/(3,4)|solves=32\n"
                        "events: Ir\nsummary: 165843\nfn=(1) x\n1 2\ntotals: 165843\n")
            with open(os.path.join(d, "callgrind.out"), "w") as f:
                f.write("desc: Trigger: Program termination\nsummary: 5\n")
            self.assertEqual(gate.parse_callgrind_dumps(d), {"pseudo-inverse/cold-set/(3,4)": (165843, 32)})


if __name__ == "__main__":
    unittest.main()

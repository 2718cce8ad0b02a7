#!/usr/bin/python3
"""Unit tests of the report's Python side (scripts/report): the answer box, the defect scan, the
number formats, the choice of one allocator per family for the figures and the deployment tables.

  report_units_test.py   (exit 0 when every test passes)
"""

import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "report"))

import answer_box  # noqa: E402
import families  # noqa: E402
import report_inputs  # noqa: E402
import result_checks  # noqa: E402
import tables  # noqa: E402

EVERY = ["active-set-min-norm", "active-set-min-norm-f32", "active-set-sls", "active-set-sls-f32", "active-set-wls",
         "active-set-wls-f32", "ceres-wls", "cholesky-pseudo-inverse", "clipped-pseudo-inverse",
         "clipped-pseudo-inverse-f32", "pseudo-inverse", "pseudo-inverse-f32", "pseudo-inverse-qp",
         "prioritized-allocation", "px4-sequential-desaturation", "redistributed-pseudo-inverse",
         "warm-active-set-wls", "weighted-pseudo-inverse"]


def entry(rank, name, healthy=0.0, fault=0.0, p50=1.0, p99=2.0, excluded=False):
    return {"rank": rank, "allocator": name, "excluded": excluded, "exclusion": "over budget" if excluded else "",
            "attainable_exact": 70, "attainable_solves": 70, "healthy_excess_max": healthy,
            "fault_excess_max": fault, "fault_excess_mean": fault / 10, "latency_p50_us": p50, "latency_p99_us": p99,
            "reasons": [f"reason one of {name}", f"reason two of {name}"]}


def recommend(ranking):
    return {"vehicle": "bluerov2-heavy", "fault_cases": ["healthy", "T1 failed"],
            "options": {"latency_budget_us": 1000.0, "demands_per_set": 5}, "ranking": ranking}


class AnswerBox(unittest.TestCase):
    def test_names_rank_one_with_its_numbers_the_runners_up_and_what_clipping_loses(self):
        a = answer_box.answer(recommend([
            entry(1, "active-set-sls", p99=5.0), entry(2, "active-set-wls", fault=1e-5, p99=3.0),
            entry(3, "active-set-sls-f32", fault=4e-7, p99=6.0),
            entry(4, "clipped-pseudo-inverse", 0.1, 0.28, p99=0.25)]),
            "recommend.bluerov2-heavy.json")
        self.assertEqual(a.allocator, "active-set-sls")
        self.assertIn("exact under its fault case", a.deploy)
        self.assertIn("p99 5\u00a0µs", a.deploy)
        self.assertIn("budget of 1000\u00a0µs", a.deploy)
        self.assertIn("`active-set-wls` (rank 2), p99 3\u00a0µs", a.options[0])
        self.assertIn("`active-set-sls-f32` (rank 3)", a.options[1])
        self.assertIn("up to 28\u00a0% of the force scale", a.baseline)
        self.assertIn("20× faster", a.baseline)
        self.assertIn("--benchmark_filter='^active-set-sls/", a.next_step)
        self.assertEqual(a.defects, [])

    def test_a_defective_number_is_not_recommended_and_is_said(self):
        a = answer_box.answer(recommend([entry(1, "warm-active-set-wls-f32", fault=3.25e+296),
                                         entry(2, "active-set-sls")]), "r.json")
        self.assertEqual(a.allocator, "active-set-sls")
        self.assertEqual(len(a.defects), 2)  # fault_excess_max and fault_excess_mean
        self.assertIn("ranking[0] (warm-active-set-wls-f32).fault_excess_max = 3.25e+296", a.defects[0])

    def test_when_every_allocator_is_approximate_no_fastest_within_the_miss_is_named(self):
        a = answer_box.answer(recommend([entry(1, "active-set-sls", fault=0.01), entry(2, "pseudo-inverse", fault=0.2)]),
                              "r.json")
        self.assertIn("No allocator stays within a miss of 0.001", a.options[0])
        self.assertIn("approximate under its fault case (worst miss 0.01)", a.deploy)

    def test_excluded_ones_are_skipped_and_none_usable_is_said(self):
        a = answer_box.answer(recommend([entry(1, "ceres-wls", excluded=True), entry(2, "active-set-wls")]), "r.json")
        self.assertEqual(a.allocator, "active-set-wls")
        a = answer_box.answer(recommend([entry(1, "ceres-wls", excluded=True)]), "r.json")
        self.assertIsNone(a.allocator)
        self.assertIn("No allocator is usable", a.deploy)


class DefectScan(unittest.TestCase):
    def test_finds_non_finite_absurd_and_out_of_range_numbers_with_their_path(self):
        document = {"rows": [{"mean_error": 0.2, "max_error": 1.5}, {"latency_p99_us": float("inf")}],
                    "ranking": [{"fault_excess_max": 3e296}, {"healthy_excess_max": -0.1}],
                    "options": {"latency_budget_us": 1e9}, "other": 2e101}
        found = {d.where: d.why for d in result_checks.scan_document(document, "f.json")}
        self.assertEqual(set(found), {"rows[0].max_error", "rows[1].latency_p99_us", "ranking[0].fault_excess_max",
                                      "ranking[1].healthy_excess_max", "other"})
        self.assertEqual(found["rows[1].latency_p99_us"], "not finite")

    def test_sound_numbers_pass(self):
        self.assertEqual(result_checks.scan_document({"a": [0.0, 1.0, 1e-300], "fault_excess_max": 1.0}, "f"), [])


class Numbers(unittest.TestCase):
    def test_excess_is_zero_within_the_exact_tier_and_flagged_when_absurd(self):
        # recommend's exact tier is 1e-9: rounding within it prints 0; a miss below 0 by more is a defect.
        self.assertEqual(tables.excess(-5.58e-10), "0")
        self.assertEqual(tables.excess(4.6e-10), "0")
        self.assertTrue(tables.excess(-5.58e-07).startswith("⚠ defect"))
        self.assertEqual(tables.excess(4.6e-07), "4.6e-07")
        self.assertEqual(tables.excess(1.3e-05), "1.3e-05")
        self.assertEqual(tables.excess(0.28), "0.28")
        self.assertTrue(tables.excess(3.22e+296).startswith("⚠ defect"))
        self.assertTrue(tables.number(float("nan")).startswith("⚠ defect"))
        self.assertEqual(tables.number(5.23), "5.23")


class Families(unittest.TestCase):
    def test_one_per_family_with_the_recommended_one_and_no_unrecommended_f32(self):
        shown = families.representatives(EVERY, ["active-set-sls-f32"])
        self.assertEqual(shown, ["pseudo-inverse", "clipped-pseudo-inverse", "pseudo-inverse-qp", "active-set-wls",
                                 "active-set-sls-f32", "prioritized-allocation"])
        self.assertNotIn("pseudo-inverse-f32", families.representatives(EVERY, ["active-set-sls"]))

    def test_family_and_docs(self):
        self.assertEqual(families.family("warm-active-set-wls-f32"), "weighted least squares")
        self.assertEqual(families.docs_page("active-set-sls"), "docs/min-norm-and-sls.md")
        self.assertEqual(families.docs_page("active-set-sls-f32"), "docs/float32.md")


def measured(name, solves, p99, disagreements=0, float32=False):
    return {"allocator": name, "solves": solves, "float32": float32, "allocator_flash_bytes": 87516,
            "ram_bytes": 30152, "stack_bytes": 808, "instructions": {"median": 10040, "p99": p99, "max": 35280},
            "demands_compared": 107, "disagreements": disagreements}


class DeploymentInputs:
    """The part of report_inputs.Inputs the deployment tables read."""

    def __init__(self, targets):
        self.deployment = {"budget": {"flash_bytes": 32768, "ram_bytes": 16384}, "targets": targets}

    def files_named(self, label):
        return {"deployment on Cortex-M (QEMU)": "deployment.json"}[label]


def target(name, allocators, recommendation):
    return {"target": name, "board": "mps2-an500", "flags": "-mcpu=" + name, "problems": 191,
            "harness": {"flash_bytes": 166544, "static_ram_bytes": 2756}, "allocators": allocators,
            "recommendation": recommendation}


class Deployment(unittest.TestCase):
    def test_allocators_claiming_a_class_come_first_open_by_p99_and_disagreements_are_counted(self):
        inputs = DeploymentInputs([target("cortex-m7", [
            measured("pseudo-inverse", "heuristic", 30760), measured("active-set-sls", "sls", 48560, disagreements=2),
            measured("active-set-wls-f32", "wls", 25400, float32=True)], [])])
        table = tables.deployment_table(inputs, 0)
        self.assertEqual(table.identifier, "deployment-cortex-m7")
        self.assertEqual([r[0] for r in table.rows], ["active-set-wls-f32", "active-set-sls", "pseudo-inverse"])
        self.assertEqual(table.open_rows, 2)
        self.assertEqual(table.rows[0], ["active-set-wls-f32", "float32", "wls", "85.5", "29.4", "808", "10,040",
                                         "25,400", "35,280", "yes"])
        self.assertEqual(table.rows[1][-1], "no: 2 of 191 answers")
        self.assertIn("191 problems", table.title)
        self.assertIn("deployment.json: targets[0].allocators[]", table.source)

    def test_one_line_per_part_with_the_budget_and_every_target(self):
        inputs = DeploymentInputs([
            target("cortex-m7", [measured("active-set-wls", "wls", 25400)], [
                {"part": "STM32F7 (Cortex-M7)", "ram_bytes": 1, "flash_bytes": 1, "fitting": ["active-set-wls"],
                 "recommended": "active-set-wls", "within_budget": False, "why": "fewest instructions at p99"}]),
            target("cortex-m4", [measured("active-set-wls", "wls", 25400)], [
                {"part": "STM32F4 (Cortex-M4F)", "ram_bytes": 1, "flash_bytes": 1, "fitting": [],
                 "recommended": "active-set-wls-f32", "within_budget": True},
                {"part": "STM32G0", "ram_bytes": 1, "flash_bytes": 1, "fitting": []}])])
        self.assertEqual(tables.recommendation_lines(inputs, 0), [
            "fits an STM32F7 (Cortex-M7): `active-set-wls` (beyond the 32 KB flash / 16 KB RAM budget) — fewest "
            "instructions at p99"])
        self.assertEqual(tables.recommendation_lines(inputs, 1), [
            "fits an STM32F4 (Cortex-M4F): `active-set-wls-f32` (within the 32 KB flash / 16 KB RAM budget)",
            "STM32G0: no allocator qualifies."])
        self.assertEqual(tables.deployment_table(inputs, 1).identifier, "deployment-cortex-m4")

    def test_a_missing_or_mistyped_field_is_named(self):
        good = target("cortex-m7", [measured("active-set-wls", "wls", 25400)], [])
        report_inputs.check_deployment_target(good, "d.json", "targets[0]")
        bad = target("cortex-m7", [measured("active-set-wls", "wls", 25400)], [])
        del bad["allocators"][0]["instructions"]["p99"]
        with self.assertRaisesRegex(report_inputs.InputError, r"^d.json: targets\[0\]\.allocators\[0\]\.instructions"
                                                              r"\.p99: missing$"):
            report_inputs.check_deployment_target(bad, "d.json", "targets[0]")
        bad = target("cortex-m7", [measured("active-set-wls", "wls", 25400, float32="yes")], [])
        with self.assertRaisesRegex(report_inputs.InputError, r"allocators\[0\]\.float32: expected true or false"):
            report_inputs.check_deployment_target(bad, "d.json", "targets[0]")


if __name__ == "__main__":
    unittest.main()

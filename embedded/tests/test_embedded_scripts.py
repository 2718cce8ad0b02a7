#!/usr/bin/python3
"""Each judgement of the QEMU images' scripts fails when it should: answers.judge (a target's
answer against the host's), image_run.judge_answers (soundness, the heap after start-up),
deployment.recommend (which allocator a part gets) and the regression gate on the Cortex-M7
instruction counts.

  /usr/bin/python3 -m unittest -v test_embedded_scripts   (from embedded/tests)
"""

import copy
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "bench"))

import answers  # noqa: E402
import deployment  # noqa: E402
import image_run  # noqa: E402
import regression_gate  # noqa: E402

PROBLEM = {"name": "cold-set/(6,8)#0", "m": 6, "n": 2, "kappa": 4.0, "force_scale": 10.0, "gamma": 1e6, "range": 2.0}
HOST = (answers.EXACT, [0.5, -0.25], [1.0, 2.0, 3.0, 0.0, 0.0, 0.0])


def allocator(solves="wls", epsilon=2.220446049250313e-16, power=2):
    return {"solves": solves, "epsilon": epsilon, "condition_power": power, "allocation_free": True,
            "answers": {0: HOST}}


class JudgeTest(unittest.TestCase):
    def test_the_host_answer_agrees_with_itself(self):
        self.assertIsNone(answers.judge(allocator(), PROBLEM, HOST, HOST)[0])

    def test_a_demand_beyond_the_tolerance_disagrees(self):
        tau = list(HOST[2])
        tau[0] += 1e-9 * PROBLEM["force_scale"]  # r = 1024 eps_double ≈ 2.3e-13
        why, _ = answers.judge(allocator(), PROBLEM, HOST, (HOST[0], HOST[1], tau))
        self.assertIn("achieved demand", why)

    def test_a_float_demand_within_its_tolerance_agrees(self):
        tau = list(HOST[2])
        tau[0] += 1e-5 * PROBLEM["force_scale"]  # r = 1024 eps_float ≈ 1.2e-4
        self.assertIsNone(answers.judge(allocator(epsilon=1.1920929e-07, power=1), PROBLEM, HOST,
                                        (HOST[0], HOST[1], tau))[0])

    def test_exact_and_best_effort_may_differ_when_the_demands_agree(self):
        self.assertIsNone(answers.judge(allocator(), PROBLEM, HOST, (answers.BEST_EFFORT, HOST[1], HOST[2]))[0])

    def test_another_status_disagrees(self):
        why, _ = answers.judge(allocator(), PROBLEM, HOST, (3, HOST[1], HOST[2]))
        self.assertIn("status max-iterations", why)

    def test_commands_of_a_problem_class_are_judged(self):
        u = [0.5 + 1e-3, -0.25]
        why, _ = answers.judge(allocator("min-norm"), PROBLEM, HOST, (HOST[0], u, HOST[2]))
        self.assertIn("commands differ", why)

    def test_commands_of_a_heuristic_are_reported_not_judged(self):
        u = [0.5 + 1e-3, -0.25]
        self.assertIsNone(answers.judge(allocator("heuristic"), PROBLEM, HOST, (HOST[0], u, HOST[2]))[0])

    def test_a_missing_command_disagrees(self):
        why, _ = answers.judge(allocator("heuristic"), PROBLEM, HOST, (HOST[0], [0.5], HOST[2]))
        self.assertIn("1 commands", why)


def target_answer(sound=True, heap_calls=0, first_of_size=False):
    return {"status": HOST[0], "ticks": 10, "stack": 512, "heap_calls": heap_calls, "sound": sound,
            "first_of_size": first_of_size, "u": list(HOST[1]), "tau": list(HOST[2])}


class ImageJudgementTest(unittest.TestCase):
    def judge(self, answer):
        run = {"allocation_free": True, "answers": {0: answer}}
        return image_run.judge_answers(run, [PROBLEM], allocator())[0]

    def test_a_sound_equal_answer_passes(self):
        self.assertEqual(self.judge(target_answer()), [])

    def test_an_unsound_answer_fails(self):
        self.assertIn("unsound", self.judge(target_answer(sound=False))[0])

    def test_the_heap_after_the_first_call_of_a_size_fails(self):
        self.assertIn("heap calls", self.judge(target_answer(heap_calls=2))[0])

    def test_the_first_call_of_a_size_may_allocate(self):
        self.assertEqual(self.judge(target_answer(heap_calls=2, first_of_size=True)), [])


def row(name, p99, flash_kb, ram_kb, solves="wls", disagreements=0, allocation_free=True):
    return {"allocator": name, "solves": solves, "allocation_free": allocation_free, "disagreements": disagreements,
            "allocator_flash_bytes": flash_kb * 1024, "flash_bytes": flash_kb * 1024 + 150 * 1024,
            "ram_bytes": ram_kb * 1024, "instructions": {"median": p99 // 2, "p99": p99, "max": p99}}


class RecommendationTest(unittest.TestCase):
    PART = [("F4", 192 * 1024, 1024 * 1024)]

    def test_within_the_budget_comes_before_a_faster_allocator_beyond_it(self):
        [entry] = deployment.recommend(self.PART, [row("fast", 100, 60, 15), row("small", 110, 31, 10)])
        self.assertEqual((entry["recommended"], entry["within_budget"]), ("small", True))
        self.assertEqual(entry["fastest"]["allocator"], "fast")
        self.assertIn("fast takes 1.10x fewer at p99", entry["why"])

    def test_among_those_within_the_budget_the_fewest_instructions_at_p99(self):
        [entry] = deployment.recommend(self.PART, [row("a", 120, 30, 10), row("b", 110, 31, 12)])
        self.assertEqual(entry["recommended"], "b")
        self.assertNotIn("fastest", entry)

    def test_the_budget_counts_the_allocators_own_flash_and_its_ram(self):
        self.assertTrue(deployment.within_budget(row("a", 1, 32, 16)))
        self.assertFalse(deployment.within_budget(row("a", 1, 33, 10)))
        self.assertFalse(deployment.within_budget(row("a", 1, 20, 17)))

    def test_none_within_the_budget_gives_the_fastest_that_fits(self):
        [entry] = deployment.recommend(self.PART, [row("a", 120, 40, 10), row("b", 110, 50, 20)])
        self.assertEqual((entry["recommended"], entry["within_budget"]), ("b", False))

    def test_heuristics_disagreements_and_allocating_ones_are_never_recommended(self):
        rows = [row("h", 10, 10, 5, solves="heuristic"), row("d", 10, 10, 5, disagreements=1),
                row("x", 10, 10, 5, allocation_free=False), row("ok", 500, 40, 40)]
        [entry] = deployment.recommend(self.PART, rows)
        self.assertEqual((entry["recommended"], entry["fitting"]), ("ok", ["ok"]))

    def test_a_part_too_small_for_any_gets_none(self):
        [entry] = deployment.recommend([("tiny", 4 * 1024, 64 * 1024)], [row("a", 100, 30, 10)])
        self.assertNotIn("recommended", entry)


class CortexM7GateTest(unittest.TestCase):
    def setUp(self):
        path = os.path.join(REPO, "data", "baselines", "cortex_m7_gate.json")
        self.baseline_data, self.baseline = regression_gate.load_run(path)

    def verdicts(self, scale):
        run = copy.deepcopy(self.baseline)
        key = sorted(run)[0]
        run[key]["instructions_per_solve"] *= scale
        rows = regression_gate.compare(self.baseline, run, ratios="skip", summary="skip")
        return [r[6] for r in rows if r[0] == key]

    def test_the_baseline_passes_against_itself(self):
        self.assertEqual(self.verdicts(1.0), [])

    def test_three_percent_more_instructions_is_a_regression(self):
        self.assertEqual(self.verdicts(1.03), ["REGRESSION"])


if __name__ == "__main__":
    unittest.main()

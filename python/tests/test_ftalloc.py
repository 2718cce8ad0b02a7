"""`import ftalloc` as a user does: allocators over numpy arrays, the per-cycle calls, vehicles,
compare and recommend, plugins, and allocators written in Python, checked by the host."""
import os
import re
import pathlib

import numpy as np
import pytest

import ftalloc

DATA = pathlib.Path(os.environ.get("FTALLOC_DATA_DIR", pathlib.Path(__file__).parents[2] / "data"))
B = np.array([[1.0, 0.5, -0.3, 0.2], [0.0, 1.0, 0.4, -0.6], [0.2, -0.1, 1.0, 0.3]])
TAU = np.array([0.3, -0.2, 0.4])
LOWER, UPPER = -np.ones(4), np.ones(4)


def test_the_registry_lists_every_allocator_with_its_traits():
    entries = {e["name"]: e for e in ftalloc.allocators()}
    assert entries["active-set-wls"]["solves"] == "wls"
    assert entries["active-set-wls"]["allocation_free"]
    assert entries["prioritized-allocation"]["axis_priorities"]
    with pytest.raises(ValueError, match="unknown allocator 'no-such'"):
        ftalloc.Allocator("no-such")


def test_an_attainable_demand_is_met_within_the_bounds():
    solution = ftalloc.Allocator("active-set-wls").allocate(B, TAU, LOWER, UPPER)
    assert solution.status == "exact" and solution.usable
    assert np.all(solution.u >= LOWER) and np.all(solution.u <= UPPER)
    np.testing.assert_allclose(B @ solution.u, TAU, atol=1e-5)  # γ = 1e6: WLS meets τ to ~1/γ
    np.testing.assert_allclose(solution.tau_achieved, B @ solution.u, rtol=1e-14)


def test_array_order_and_type_do_not_change_the_answer():
    allocator = ftalloc.Allocator("active-set-wls")
    reference = allocator.allocate(B, TAU, LOWER, UPPER).u
    strided = np.repeat(B, 2, axis=1)[:, ::2]  # a view with a stride of two
    for matrix in (np.asfortranarray(B), B.tolist(), strided):
        assert np.array_equal(allocator.allocate(matrix, TAU, LOWER, UPPER).u, reference)


def test_bad_input_names_the_field_and_changes_nothing():
    allocator = ftalloc.Allocator("warm-active-set-wls")
    kept = allocator.allocate(B, TAU, LOWER, UPPER).u
    refused = allocator.allocate(B, [0.3, float("nan"), 0.4], LOWER, UPPER)
    assert refused.status == "invalid-input"
    assert "tau[1]" in refused.message
    with pytest.raises(ValueError, match=r"lower\[2\] = 2 > upper\[2\] = 1"):
        allocator.set_vehicle(B, [-1, -1, 2, -1], UPPER)
    with pytest.raises(ValueError, match="fault_model"):
        allocator.allocate(B, TAU, LOWER, UPPER, fault_model="weightless")
    assert np.array_equal(allocator.allocate(B, TAU, LOWER, UPPER).u, kept)


def test_the_per_cycle_calls_answer_as_allocate_bit_for_bit():
    rng = np.random.default_rng(7)
    cycle, whole = ftalloc.Allocator("warm-active-set-wls"), ftalloc.Allocator("warm-active-set-wls")
    cycle.set_vehicle(B, LOWER, UPPER)
    health = [ftalloc.Health() for _ in range(4)]
    for k in range(30):
        if k == 10:
            health[1] = ftalloc.Health(effectiveness=0.0)
            cycle.set_health(health)
        tau = B @ rng.uniform(-1.2, 1.2, 4)
        a, b = cycle.cycle(tau), whole.allocate(B, tau, LOWER, UPPER, health=health if k >= 10 else [])
        assert a.status == b.status and np.array_equal(a.u, b.u), k
    assert a.u[1] == 0.0


def test_vehicles_compare_and_recommend():
    vehicle = ftalloc.load_vehicle(str(DATA / "vehicles" / "paper_auv.json"))
    assert vehicle.B.shape == (len(vehicle.axes), len(vehicle.actuators))
    assert "stern-port failed" in vehicle.fault_cases
    failed = vehicle.fault_cases["stern-port failed"]
    solution = ftalloc.Allocator("active-set-sls").allocate(vehicle.B, np.zeros(len(vehicle.axes)) + 10.0,
                                                             vehicle.lower, vehicle.upper, health=failed)
    assert solution.usable
    result = ftalloc.compare([vehicle], allocators=["active-set-wls", "redistributed-pseudo-inverse"], demands=5)
    assert {row["allocator"] for row in result["rows"]} == {"active-set-wls", "redistributed-pseudo-inverse"}
    with pytest.raises(ValueError, match="no-such"):
        ftalloc.compare([vehicle], allocators=["no-such"], demands=5)
    ranking = ftalloc.recommend(vehicle, allocators=["active-set-wls", "pseudo-inverse"], demands=5, latency_repeats=1)
    assert [entry["allocator"] for entry in ranking["ranking"]][0] == "active-set-wls"
    with pytest.raises(ValueError, match="missing.json"):
        ftalloc.load_vehicle(str(DATA / "missing.json"))


class ClippedPseudoInverse:
    """u = clip(B⁺τ) in numpy: an allocator written in Python."""

    def allocate(self, problem):
        return np.clip(np.linalg.pinv(problem.B) @ problem.tau, problem.lower, problem.upper)


class LeavesItsBounds:
    def allocate(self, problem):
        return problem.upper + 1.0, "best-effort"


class Raises:
    def allocate(self, problem):
        raise RuntimeError("no answer today")


def test_a_python_allocator_joins_the_registry_and_compare():
    ftalloc.register_allocator("py-clipped-pseudo-inverse", ClippedPseudoInverse, summary="clip(B⁺τ) in numpy")
    entry = next(e for e in ftalloc.allocators() if e["name"] == "py-clipped-pseudo-inverse")
    assert entry["summary"] == "clip(B⁺τ) in numpy" and entry["solves"] == "heuristic"
    solution = ftalloc.Allocator("py-clipped-pseudo-inverse").allocate(B, TAU, LOWER, UPPER)
    assert solution.status == "exact"  # no status returned: the host judged B u = τ
    np.testing.assert_allclose(solution.u, np.linalg.pinv(B) @ TAU, rtol=1e-12)
    vehicle = ftalloc.load_vehicle(str(DATA / "vehicles" / "paper_auv.json"))
    rows = ftalloc.compare([vehicle], allocators=["py-clipped-pseudo-inverse"], demands=5)["rows"]
    assert rows and all(row["bound_violations"] == 0 for row in rows)
    with pytest.raises(ValueError, match="the name is taken"):
        ftalloc.register_allocator("py-clipped-pseudo-inverse", ClippedPseudoInverse)


def test_a_python_allocators_defects_are_reported_not_used():
    ftalloc.register_allocator("py-leaves-its-bounds", LeavesItsBounds)
    ftalloc.register_allocator("py-raises", Raises)
    before = ftalloc.plugin_defects()
    solution = ftalloc.Allocator("py-leaves-its-bounds").allocate(B, TAU, LOWER, UPPER)
    assert solution.status == "numerical-failure"
    assert re.search(r"plugin defect: py-leaves-its-bounds returned u\[0\] = 2 outside \[-1, 1\]", solution.message)
    assert np.all(np.abs(solution.u) <= 1.0)
    assert ftalloc.plugin_defects() == before + 1
    raised = ftalloc.Allocator("py-raises").allocate(B, TAU, LOWER, UPPER)
    assert raised.status == "numerical-failure" and "no answer today" in raised.message
    with pytest.raises(ValueError, match="solves"):
        ftalloc.register_allocator("py-other", Raises, solves="everything")


def test_a_plugin_library_loads_into_the_same_registry():
    ftalloc.load_plugin(os.environ["FTALLOC_TEST_PLUGIN"])
    solution = ftalloc.Allocator("c-redistributed-pseudo-inverse").allocate(B, TAU, LOWER, UPPER)
    assert solution.status == "exact"
    with pytest.raises(ValueError, match="libnothing"):
        ftalloc.load_plugin("/nonexistent/libnothing.so")


def test_the_readme_example_runs(monkeypatch, capsys):
    root = pathlib.Path(__file__).parents[2]
    example = re.search(r"```python\n(.*?)```", (root / "README.md").read_text(), re.S).group(1)
    monkeypatch.chdir(root)
    exec(compile(example, "README.md", "exec"), {})
    printed = capsys.readouterr().out
    assert printed.startswith("exact ") or printed.startswith("best-effort ")
    assert "('py-clipped', 'attainable')" in printed


def test_the_property_suites_judge_python_allocators(tmp_path):
    ftalloc.register_allocator("py-verified-pseudo-inverse", ClippedPseudoInverse)
    sound = ftalloc.verify("py-verified-pseudo-inverse", suites=["conformance"], cases=100, seed=20261213,
                           counterexamples=str(tmp_path / "sound"))
    assert sound == {"passed": True, "exit_code": 0, "counterexamples": []}
    ftalloc.register_allocator("py-verified-leaves-its-bounds", LeavesItsBounds)
    broken = ftalloc.verify(["py-verified-leaves-its-bounds"], suites=["conformance"], cases=100, seed=20261213,
                            counterexamples=str(tmp_path / "broken"))
    assert not broken["passed"] and broken["exit_code"] == 1 and broken["counterexamples"]
    # A claim is judged: the clipped pseudo-inverse is not the WLS optimum, and the exact suite's
    # long-double oracle says so.
    ftalloc.register_allocator("py-pseudo-inverse-claiming-wls", ClippedPseudoInverse, solves="wls",
                               demand_tolerance=1e-5)
    claimed = ftalloc.verify("py-pseudo-inverse-claiming-wls", suites=["exact"], cases=100, seed=20261213,
                             counterexamples=str(tmp_path / "claimed"))
    assert not claimed["passed"] and claimed["counterexamples"]
    assert ftalloc.verify("py-verified-pseudo-inverse", suites=["no-such-suite"])["exit_code"] == 2

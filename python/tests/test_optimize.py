"""``lvs.optimize``: the same optimization as ``lvs optimize``, from Python.

On the rocket equation's two-stage vehicle (``tests/fixtures/two_stage_vacuum.toml``:
vacuum, no gravity, from rest), whose largest payload to 8 km/s has a closed form:
v = sum c_k ln(m0_k / mf_k)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import lvs

ROOT = Path(__file__).resolve().parents[2]
FIXTURE = ROOT / "tests" / "fixtures" / "two_stage_vacuum.toml"
G0 = 9.80665
# gross mass, propellant (kg), Isp (s) of the fixture's two stages
STAGES = [(20000.0, 17000.0, 300.0), (5000.0, 4400.0, 340.0)]


def burnout_speed(payload_kg: float) -> float:
    (g1, p1, isp1), (g2, p2, isp2) = STAGES
    m0_2 = g2 + payload_kg
    m0_1 = g1 + m0_2
    return G0 * isp1 * math.log(m0_1 / (m0_1 - p1)) + G0 * isp2 * math.log(m0_2 / (m0_2 - p2))


def closed_form_payload(v_mps: float) -> float:
    lo, hi = 1.0, 5000.0  # bisection: the speed falls as the payload grows
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if burnout_speed(mid) > v_mps else (lo, mid)
    return 0.5 * (lo + hi)


def test_optimize_returns_the_tuned_mission_and_a_report_that_match_the_closed_form():
    tuned, report = lvs.optimize(lvs.Mission.load(FIXTURE))
    assert report["met"] and report["converged"], report
    assert report["outcome"] == "optimal"
    assert report["objective"] == "payload_mass_kg"
    expected = closed_form_payload(8000.0)
    assert abs(report["optimum"] - expected) < 1e-4
    assert report["start"] == 500.0
    assert report["flights"] > 2
    (free,) = report["free"]
    assert free["path"] == "vehicle.payload.mass_kg"
    assert free["start"] == 500.0 and free["optimum"] == report["optimum"]
    (goal,) = report["goals"]
    assert goal["quantity"] == "v_inertial_mps" and abs(goal["miss"]) <= goal["tolerance"]
    # The multiplier as a sensitivity: kg of payload per m/s more of the goal, which is
    # 1 / (dv/dm_payload) in the closed form.
    h = 1e-3
    slope = 2 * h / (burnout_speed(expected + h) - burnout_speed(expected - h))
    assert abs(goal["sensitivity"] - slope) < 1e-3 * abs(slope)
    # The tuned mission carries the optimum and flies to the goal.
    assert tuned.value("vehicle.payload.mass_kg") == report["optimum"]
    flight = tuned.run(dof=3)
    assert abs(flight.insertion["v_inertial_mps"] - 8000.0) <= 1e-3


def test_a_mission_without_an_optimization_section_is_bad_input():
    with pytest.raises(lvs.MissionError) as e:
        lvs.optimize(lvs.Mission.default())
    assert e.value.key_path == "optimization"


def test_check_raises_when_the_goal_cannot_be_met():
    # 20 km/s is beyond the vehicle with any payload: the best point misses the goal.
    text = FIXTURE.read_text().replace(
        "v_inertial_mps = { value = 8000.0", "v_inertial_mps = { value = 20000.0"
    )
    mission = lvs.Mission.from_toml(text, "unreachable.toml")
    tuned, report = lvs.optimize(mission, max_flights=60)
    assert not report["met"]
    with pytest.raises(lvs.LvsError, match="v_inertial_mps"):
        lvs.optimize(mission, max_flights=60, check=True)

"""Bad input raises MissionError (a LvsError) naming the file and the key path."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import MISSION

import lvs


def test_the_exception_tree_has_one_base():
    assert issubclass(lvs.MissionError, lvs.LvsError)
    assert issubclass(lvs.LvsError, Exception)


def test_a_bad_value_in_a_file_names_file_and_key_path(tmp_path):
    text = MISSION.read_text().replace("azimuth_deg = 193.0", "azimuth_deg = \"south\"", 1)
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    with pytest.raises(lvs.MissionError) as e:
        lvs.Mission.load(bad)
    assert e.value.key_path == "flight.azimuth_deg"
    assert e.value.source_name == str(bad)
    assert str(bad) in str(e.value) and "flight.azimuth_deg" in str(e.value)


def test_a_missing_file_is_a_mission_error(tmp_path):
    with pytest.raises(lvs.MissionError) as e:
        lvs.Mission.load(tmp_path / "none.toml")
    assert e.value.key_path == "<file>"


@pytest.mark.parametrize(
    ("call", "key_path"),
    [
        (lambda m: lvs.sweep(m, "no_such_param"), "no_such_param"),
        (lambda m: lvs.sweep(m, "flight.azimuth_deg"), "flight.azimuth_deg"),
        (lambda m: m.with_params(stage1_isp="low"), "stage1_isp"),
        (lambda m: m.with_params({"vehicle.nothing_kg": 1.0}), "vehicle.nothing_kg"),
        (lambda m: m.run(dof=4), "dof"),
        (lambda m: lvs.evaluate(m, ["glow", "stage1_isp"], np.zeros((2, 3))), "changes"),
        (lambda m: lvs.monte_carlo(m, 0, 1), "samples"),
        (lambda m: lvs.sweep(m, "glow", [1.0], threads=0), "threads"),
    ],
)
def test_bad_arguments_raise_mission_error_with_the_key(mission, call, key_path):
    with pytest.raises(lvs.MissionError) as e:
        call(mission)
    assert e.value.key_path == key_path, str(e.value)


def test_a_change_that_breaks_the_vehicle_names_the_field(mission):
    with pytest.raises(lvs.MissionError) as e:
        mission.with_params({"vehicle.stage[0].motor.isp_vac_s": -5.0})
    assert "isp" in e.value.key_path, str(e.value)

"""What a script can rely on: a flight that ended early is told apart (as ``lvs run``'s
exit code 3 tells it), a mission written elsewhere flies from there, ``lvs.dask`` is there
after ``import lvs``, and the CLI is found in cargo's target folder wherever that is."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from conftest import MISSION, cargo_target_dir, find_cli

import lvs


def test_a_flight_cut_short_is_not_completed_and_raises_when_checked():
    short = lvs.Mission.default().with_params({"integrator.max_time_s": 30.0})
    flight = short.run(3)
    assert flight.status == "diverged" and not flight.completed
    assert "max_time_s" in flight.summary["reason"]
    with pytest.raises(lvs.FlightEndedEarly) as e:
        short.run(3, check=True)
    assert isinstance(e.value, lvs.LvsError)
    assert e.value.flight.status == "diverged"
    nominal = lvs.Mission.default().run(3, check=True)
    assert nominal.completed and nominal.raise_for_status() is nominal


@pytest.mark.parametrize("source", ["embedded", "file"])
def test_a_mission_written_elsewhere_flies_from_there(tmp_path, source):
    mission = lvs.Mission.default() if source == "embedded" else lvs.Mission.load(MISSION)
    changed = mission.with_params(glow=-20)
    path = tmp_path / "elsewhere" / "deeper" / "tuned.toml"
    text = changed.to_toml(path)
    assert path.read_text() == text
    again = lvs.Mission.load(path).run(3)
    assert again.summary == changed.run(3).summary
    if source == "file":
        # The tables stay where they are, named from the new folder.
        assert "../../" in text and not (path.parent / "minotaur1").exists()
    else:
        assert (path.parent / "minotaur1" / "aero_stack1.csv").is_file()


def test_lvs_dask_and_plot_need_no_import_of_their_own():
    code = "import lvs; print(lvs.dask.monte_carlo.__name__, lvs.plot.trajectory.__name__)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["monte_carlo", "trajectory"]
    with pytest.raises(AttributeError):
        lvs.no_such_thing  # noqa: B018


def test_the_cli_is_found_in_cargo_target_dir(tmp_path):
    binary = tmp_path / "elsewhere" / "debug" / "lvs"
    binary.parent.mkdir(parents=True)
    binary.write_text("")
    env = {"CARGO_TARGET_DIR": str(tmp_path / "elsewhere")}
    assert cargo_target_dir(env) == (tmp_path / "elsewhere").resolve()
    assert find_cli(env) == binary
    assert find_cli({"LVS_BIN": str(binary)}) == binary
    assert cargo_target_dir({}) == Path(MISSION).parents[1] / "target"

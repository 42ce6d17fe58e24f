"""lvs.plot draws what it is given: the plotted series are the flight's and the sweep's."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

import lvs  # noqa: E402
import lvs.plot  # noqa: E402


def test_the_trajectory_figure_plots_the_flight_by_stage(tmp_path, mission):
    flight = mission.run(dof=3)
    fig = lvs.plot.trajectory(flight)
    assert len(fig.axes) == 3
    alt_lines = [ln for ln in fig.axes[0].get_lines() if ln.get_label().startswith("stage")]
    stages = np.unique(flight.trajectory["stage"])
    assert len(alt_lines) == len(stages)
    on = flight.trajectory["stage"] == stages[0]
    np.testing.assert_array_equal(alt_lines[0].get_xdata(), flight.trajectory["t_s"][on])
    np.testing.assert_array_equal(alt_lines[0].get_ydata(), flight.trajectory["alt_geodetic_m"][on] / 1e3)
    assert "(km)" in fig.axes[0].get_ylabel()
    fig.savefig(tmp_path / "trajectory.png")
    assert (tmp_path / "trajectory.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_sweep_figure_has_one_panel_per_parameter(mission):
    table = lvs.sweep(mission, "stage4_isp", [-2.0, 2.0], dof=3)
    fig = lvs.plot.sweep(table)
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in visible] == ["stage4_isp"]
    line = visible[0].get_lines()[0]
    np.testing.assert_array_equal(line.get_ydata(), table["d_alt_geodetic_m"].to_numpy()[1:] / 1e3)
    assert visible[0].get_xlabel() == "change from nominal (%)"

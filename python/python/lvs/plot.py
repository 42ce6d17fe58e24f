"""Plots with matplotlib (the ``plot`` extra: ``pip install "lvs[plot]"``).

:func:`trajectory` draws a flight in the form of the paper's Figs. 2–4 (altitude,
inertial velocity and inertial flight-path angle against time, each stage in its own
colour and line style so the figure reads in greyscale, events marked); :func:`sweep`
draws a sweep in the form of Fig. 5 (insertion-altitude change against each parameter's
change, one panel per parameter).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.figure import Figure

    from lvs import Flight

__all__ = ["sweep", "trajectory"]

_STYLES = ["-", "--", "-.", ":"]


def _pyplot():  # type: ignore[no-untyped-def]
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - depends on the install
        raise ImportError('lvs.plot needs matplotlib: pip install "lvs[plot]"') from e
    return plt


def trajectory(flight: Flight) -> Figure:
    """Altitude (km), inertial velocity (m/s) and inertial flight-path angle (deg) against
    time (s), by stage, with the flight's events as vertical lines."""
    plt = _pyplot()
    t = flight.trajectory
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7.0, 8.0))
    series = [
        ("alt_geodetic_m", 1e3, "geodetic altitude (km)"),
        ("v_inertial_mps", 1.0, "inertial velocity (m/s)"),
        ("gamma_inertial_deg", 1.0, "inertial flight-path angle (deg)"),
    ]
    stages = np.asarray(t["stage"])
    for ax, (column, per_unit, label) in zip(axes, series):
        for k, stage in enumerate(np.unique(stages)):
            on = stages == stage
            ax.plot(
                t["t_s"][on],
                t[column][on] / per_unit,
                linestyle=_STYLES[k % len(_STYLES)],
                color=f"C{k}",
                label=f"stage {stage}",
            )
        for e in flight.events:
            ax.axvline(e["t_s"], color="0.7", linewidth=0.6, zorder=0)
        ax.set_ylabel(label)
        ax.grid(True, linewidth=0.3)
    axes[0].legend(loc="lower right")
    axes[-1].set_xlabel("time since lift-off (s)")
    fig.tight_layout()
    return fig


def _change_units() -> dict[str, str]:
    """The unit of each named parameter's change (the names are the same in every
    mission); a key path's is its field's, the suffix of its last key."""
    import lvs

    params = lvs.Mission.default().params()
    return dict(zip(params["name"], params["change_unit"]))


def sweep(table: pd.DataFrame) -> Figure:
    """Insertion-altitude change (km) against each parameter's change, one panel per
    parameter of a :func:`lvs.sweep` table (the nominal row left out)."""
    plt = _pyplot()
    rows = table[table["param"] != "nominal"]
    params = list(dict.fromkeys(rows["param"]))
    n = max(len(params), 1)
    cols = min(n, 3)
    fig, axes = plt.subplots(
        (n + cols - 1) // cols, cols, figsize=(4.0 * cols, 3.2 * ((n + cols - 1) // cols))
    )
    flat = np.atleast_1d(axes).ravel()
    units = _change_units()
    for ax, p in zip(flat, params):
        r = rows[rows["param"] == p].sort_values("delta")
        unit = units.get(p, p.rsplit("_", 1)[-1])
        ax.plot(r["delta"], r["d_alt_geodetic_m"] / 1e3, marker="o", markersize=3, color="k")
        ax.axhline(0.0, color="0.6", linewidth=0.6)
        ax.set_title(p)
        ax.set_xlabel(f"change from nominal ({unit})")
        ax.set_ylabel("insertion altitude change (km)")
        ax.grid(True, linewidth=0.3)
    for ax in flat[len(params) :]:
        ax.set_visible(False)
    fig.tight_layout()
    return fig

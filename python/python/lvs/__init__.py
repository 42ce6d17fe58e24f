"""lvs: launch-vehicle trajectory and sensitivity analysis.

The engine is Rust (``lvs._lvs``), the same one the ``lvs`` command line runs; this
package is its Python face. Results are NumPy arrays and pandas DataFrames with the CLI's
column names and values (``sweep.csv``, ``mc.csv``, ``trajectory.csv``, ``summary.json``).
SI units inside; degrees and kilometres only where a name says so (``lat_deg``).

Orbit altitudes (``mean_alt_m``, ``perigee_alt_m``, ``apogee_alt_m``) are measured above
the WGS-84 equatorial radius, as launch providers quote them; ``alt_geodetic_m`` is the
geodetic altitude over the ellipsoid.

>>> import lvs
>>> flight = lvs.Mission.default().run()
>>> round(flight.insertion["mean_alt_m"] / 1e3, 1)
741.3

``lvs.dask`` and ``lvs.plot`` are imported on first use (they need the ``dask`` and
``plot`` extras).
"""

from __future__ import annotations

import importlib
import io
import json
import os
from typing import Any, Mapping, NamedTuple, Sequence, Union

import numpy as np
import numpy.typing as npt
import pandas as pd

from lvs import _lvs
from lvs._lvs import FIN_COLUMNS, INSERTION_COLUMNS, TRAJECTORY_COLUMNS, LvsError, MissionError, __version__

__all__ = [
    "INSERTION_COLUMNS",
    "TRAJECTORY_COLUMNS",
    "FIN_COLUMNS",
    "Atmosphere",
    "Flight",
    "FlightEndedEarly",
    "LvsError",
    "Mission",
    "MissionError",
    "__version__",
    "atmosphere",
    "ecef_to_geodetic",
    "evaluate",
    "geodetic_to_ecef",
    "gravity",
    "monte_carlo",
    "optimize",
    "Optimized",
    "sweep",
]

ArrayLike = Union[float, Sequence[float], npt.NDArray[np.float64]]
"""A number or an array of numbers."""


def _bad_input(key_path: str, reason: str) -> MissionError:
    """A :class:`MissionError` about an argument of a call (``source_name`` ``<call>``)."""
    e = MissionError(f"<call>: {key_path}: {reason}")
    e.source_name, e.key_path, e.reason = "<call>", key_path, reason
    return e


def _threads(threads: int | None) -> int:
    """Worker threads for Rust: 0 means one per core."""
    if threads is None:
        return 0
    if threads < 1:
        raise _bad_input("threads", f"must be at least 1, got {threads}")
    return int(threads)


def __getattr__(name: str) -> Any:
    """``lvs.dask`` and ``lvs.plot`` without an ``import lvs.dask`` of their own: imported
    on first use, since they need optional extras."""
    if name in ("dask", "plot"):
        return importlib.import_module(f"lvs.{name}")
    raise AttributeError(f"module 'lvs' has no attribute {name!r}")


class FlightEndedEarly(LvsError):  # type: ignore[misc]
    """A flight that ended in ``impact`` before its plan ended, or ``diverged`` (what
    ``lvs run`` reports with exit code 3). ``flight`` holds its data."""

    def __init__(self, message: str, flight: Flight) -> None:
        super().__init__(message)
        self.flight = flight


class Flight:
    """One flight: its summary record and its trajectory.

    ``summary`` is the record ``lvs run`` writes as ``summary.json`` (status, events, max q,
    insertion, target); ``trajectory`` maps each ``trajectory.csv`` column to a NumPy
    array (``phase`` to an array of text). At an event time the trajectory holds the state
    just after the events, preceded by the arriving state where the two differ.

    :meth:`Mission.run` returns every flight; :attr:`completed` tells, as ``lvs run``'s exit
    code does, whether it ended as planned, and :meth:`raise_for_status` raises
    :class:`FlightEndedEarly` when it did not.
    """

    __slots__ = ("summary", "trajectory")

    def __init__(self, summary: dict[str, Any], trajectory: dict[str, np.ndarray]) -> None:
        self.summary = summary
        self.trajectory = trajectory

    @property
    def status(self) -> str:
        """``orbit``, ``suborbital`` (final-stage burnout reached, perigee above or below
        100 km), ``ended`` (the plan's end time), ``impact``, ``diverged`` or
        ``guidance_failed`` (closed-loop guidance found no steering to its target)."""
        return str(self.summary["status"])

    @property
    def completed(self) -> bool:
        """Whether the flight ended as planned: false for ``impact``, ``diverged`` and
        ``guidance_failed`` (exit code 3 of ``lvs run``)."""
        return self.status not in ("impact", "diverged", "guidance_failed")

    def raise_for_status(self) -> Flight:
        """Raises :class:`FlightEndedEarly` unless the flight :attr:`completed`; returns the
        flight otherwise."""
        if not self.completed:
            reason = self.summary.get("reason") or self.status
            raise FlightEndedEarly(f"the flight ended early: {reason}", self)
        return self

    @property
    def events(self) -> list[dict[str, Any]]:
        """The timeline: name, t_s, alt_geodetic_m, v_rel_mps, v_inertial_mps per event."""
        return list(self.summary["events"])

    @property
    def impacts(self) -> list[dict[str, Any]]:
        """Where what the vehicle dropped came down (``impacts.csv``'s rows): body, status,
        mass_kg, separation_t_s, end_t_s, lat_deg, lon_deg, v_rel_mps and the vacuum IIP
        of the separation state (iip_lat_deg, iip_lon_deg, iip_t_s; None without one)."""
        return list(self.summary["impacts"])

    @property
    def insertion(self) -> dict[str, Any] | None:
        """The insertion record at final-stage burnout (None when it was not reached)."""
        return self.summary["insertion"]

    def to_pandas(self) -> pd.DataFrame:
        """The trajectory as ``trajectory.csv``'s table (with :data:`FIN_COLUMNS` last when
        the vehicle has fins)."""
        return pd.DataFrame(dict(self.trajectory))

    def __repr__(self) -> str:
        i = self.insertion
        where = "" if i is None else f", orbit {i['mean_alt_m'] / 1e3:.3f} km mean altitude"
        return f"Flight({self.status}{where}, {len(self.trajectory['t_s'])} rows)"


class Mission:
    """A mission: vehicle, flight plan, target and study settings, checked when made.

    Made by :meth:`load` (a TOML file), :meth:`default` (the embedded Minotaur-I mission)
    or :meth:`from_toml`; :meth:`with_params` gives a changed copy. Missions pickle, so
    they can be sent to Dask workers.
    """

    __slots__ = ("_core",)

    def __init__(self, core: _lvs.Mission) -> None:
        self._core = core

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Mission:
        """Reads a mission file; its tables are read from beside it. Bad input raises
        :class:`MissionError` with the file and key path."""
        return cls(_lvs.Mission.load(os.fspath(path)))

    @classmethod
    def default(cls) -> Mission:
        """The embedded Minotaur-I reference mission (Vandenberg to 741.3 km SSO)."""
        return cls(_lvs.Mission.default())

    @classmethod
    def from_toml(
        cls,
        text: str,
        source_name: str = "<text>",
        base_dir: str | os.PathLike[str] | None = None,
    ) -> Mission:
        """A mission from TOML text; tables are read relative to ``base_dir``."""
        d = None if base_dir is None else os.fspath(base_dir)
        return cls(_lvs.Mission.from_toml(text, source_name, d))

    @property
    def name(self) -> str:
        """The mission's name."""
        return self._core.name

    @property
    def source_name(self) -> str:
        """Where it came from: a path, ``<embedded Minotaur-I>`` or ``<text>``."""
        return self._core.source_name

    def params(self) -> pd.DataFrame:
        """The named sensitivity parameters (``lvs params``): name, key path, nominal value
        and its unit, the unit of a change (``%`` for an Isp), the default range of the
        change and its points, meaning."""
        rows = self._core.params()
        columns = [
            "name", "key_path", "nominal", "unit", "change_unit", "from", "to", "steps",
            "meaning",
        ]
        return pd.DataFrame(rows, columns=columns)

    def value(self, name: str) -> float:
        """A field's value by key path (``vehicle.payload.mass_kg``) or named parameter."""
        return self._core.value(name)

    def with_params(
        self, changes: Mapping[str, float | str] | None = None, /, **named: float
    ) -> Mission:
        """A copy with changes, as ``lvs run --set``: a named parameter's value is a change
        from nominal in its unit (``stage1_isp=-2`` is 2 % less Isp), a key path's (given
        in ``changes``, since it is not a Python name) is the field's new value.

        >>> m = lvs.Mission.default().with_params({"flight.azimuth_deg": 193.5}, glow=10)
        """
        merged: dict[str, float | str] = dict(changes or {})
        merged.update(named)
        return Mission(self._core.with_params(merged))

    def run(self, dof: int = 6, *, check: bool = False) -> Flight:
        """Flies the mission with the 6DOF or 3DOF model (the GIL is released). With
        ``check``, a flight that ended in impact or diverged raises
        :class:`FlightEndedEarly` (see :meth:`Flight.raise_for_status`)."""
        summary, t_s, phase, stage, numbers = self._core.run_data(dof)
        trajectory: dict[str, np.ndarray] = {
            "t_s": t_s,
            "phase": np.asarray(phase, dtype=object),
            "stage": stage,
        }
        columns = TRAJECTORY_COLUMNS[3:]
        if numbers.shape[1] > len(columns):
            columns = columns + FIN_COLUMNS
        for j, column in enumerate(columns):
            trajectory[column] = numbers[:, j]
        flight = Flight(json.loads(summary), trajectory)
        return flight.raise_for_status() if check else flight

    def to_toml(self, path: str | os.PathLike[str] | None = None) -> str:
        """The mission as TOML: its source text with every change in place. With ``path``
        it is also written there so that it flies from there: table paths relative to
        that folder, the embedded mission's tables written beside it."""
        return self._core.to_toml(None if path is None else os.fspath(path))

    def __reduce__(self) -> tuple[Any, tuple[str, str, str | None]]:
        text, source_name, tables_dir = self._core.state()
        d = None if tables_dir is None else os.fspath(tables_dir)
        return (_mission_from_state, (text, source_name, d))

    def __repr__(self) -> str:
        return f"Mission({self.name!r} from {self.source_name})"


def _mission_from_state(text: str, source_name: str, tables_dir: str | None) -> Mission:
    """Unpickles a :class:`Mission`."""
    return Mission(_lvs.Mission.from_state(text, source_name, tables_dir))


def _read_csv(text: str) -> pd.DataFrame:
    """A study's CSV text as the DataFrame ``pandas.read_csv`` gives for the CLI's file."""
    return pd.read_csv(io.StringIO(text))


def sweep(
    mission: Mission,
    param: str,
    deltas: Sequence[float] | npt.NDArray[np.float64] | None = None,
    *,
    dof: int = 6,
    threads: int | None = None,
    impacts: bool = False,
) -> pd.DataFrame:
    """One-at-a-time sweep of ``param`` (a name from :meth:`Mission.params` or a key
    path) over ``deltas`` (changes from nominal in its unit; default: the mission's range),
    the nominal first: the table of ``lvs sweep``'s ``sweep.csv``, same columns and values.
    Cases run in parallel in Rust (``threads``: default one per core). With ``impacts``,
    each case's dropped bodies are flown to the ground (``lvs sweep --impacts``: the
    ``impact_<body>_*`` columns)."""
    d = None if deltas is None else [float(v) for v in np.asarray(deltas, dtype=float).ravel()]
    return _read_csv(
        _lvs.sweep_csv(mission._core, param, d, dof, _threads(threads), impacts=impacts)
    )


def monte_carlo(
    mission: Mission,
    samples: int,
    seed: int,
    *,
    dof: int = 6,
    threads: int | None = None,
    impacts: bool = False,
) -> pd.DataFrame:
    """Monte Carlo of ``samples`` samples drawn with ``seed`` from the mission's
    ``[dispersions]`` (row 0 the nominal): the table of ``lvs mc``'s ``mc.csv``. With
    ``impacts``, each sample's dropped bodies are flown to the ground (``lvs mc
    --impacts``: the ``impact_<body>_*`` columns)."""
    return _read_csv(
        _lvs.monte_carlo_csv(
            mission._core, samples, seed, dof=dof, threads=_threads(threads), impacts=impacts
        )
    )


def evaluate(
    mission: Mission,
    names: Sequence[str],
    changes: npt.ArrayLike,
    *,
    dof: int = 6,
    threads: int | None = None,
    return_status: bool = False,
) -> Any:
    """Runs one case per row of ``changes`` (n × len(names): each parameter's change from
    nominal in its unit, as in a sweep), in parallel in Rust with the GIL released.

    Returns the insertion quantities, an n × 10 array in :data:`INSERTION_COLUMNS` order
    (NaN where a case did not reach insertion), and with ``return_status`` also each
    case's status. This is the function SALib's samples go through::

        Y = lvs.evaluate(mission, problem["names"], SALib_sample)[:, 6]  # mean_alt_m
    """
    x = np.ascontiguousarray(np.asarray(changes, dtype=np.float64))
    if x.ndim == 1 and len(names) == 1:
        x = x.reshape(-1, 1)
    if x.ndim != 2:
        raise _bad_input("changes", f"must be 2-D (n x {len(names)}), got shape {x.shape}")
    values, status = _lvs.evaluate(mission._core, list(names), x, dof, _threads(threads))
    return (values, status) if return_status else values


class Optimized(NamedTuple):
    """What :func:`optimize` gave: the tuned mission and the report."""

    mission: Mission
    """The mission with the reported point's free values (the best point found when the
    goals or limits are not met: see ``report["met"]``)."""
    report: dict[str, Any]
    """As ``lvs optimize`` prints it: ``outcome``, ``solver_status``, ``met``,
    ``converged``, ``objective`` (the quantity's name and unit), ``optimum``, ``start``,
    ``flights``, ``iterations``, ``wall_time_s``, the scaled KKT measures
    (``kkt_dual_infeasibility``, ``kkt_primal_infeasibility``, ``kkt_complementarity``),
    ``goals`` (quantity, value, tolerance, miss, sensitivity: the change of the optimum per
    unit of the goal's value), ``limits`` (quantity, max, value) and ``free`` (path, start,
    optimum, in each field's unit)."""


def optimize(
    mission: Mission,
    *,
    dof: int = 3,
    max_flights: int | None = None,
    check: bool = False,
) -> Optimized:
    """Optimizes ``mission`` under its ``[optimization]`` section, as ``lvs optimize``
    does (direct shooting, one flight per evaluation, an interior point NLP solver), in
    Rust with the GIL released.

    With ``check``, an optimization that does not converge to a point meeting every goal
    and limit raises :class:`LvsError` naming what is not met; otherwise the report says
    so (``report["met"]``, ``report["converged"]``). A mission without the section raises
    :class:`MissionError` at ``optimization``::

        tuned, report = lvs.optimize(lvs.Mission.load("missions/benchmarks/delta3_gto.toml"))
        report["optimum"]  # final_mass_kg
    """
    core, text = _lvs.optimize(mission._core, dof, max_flights)
    report = json.loads(text)
    if check and not (report["met"] and report["converged"]):
        missed = [
            g["quantity"]
            for g in report["goals"]
            if g["miss"] is None or abs(g["miss"]) > g["tolerance"]
        ]
        missed += [
            limit["quantity"]
            for limit in report["limits"]
            if limit["value"] is None or limit["value"] > limit["max"]
        ]
        raise LvsError(
            f"optimization ended {report['outcome']} ({report['solver_status']})"
            + (f"; not met: {', '.join(missed)}" if missed else "; not converged")
        )
    return Optimized(Mission(core), report)


class Atmosphere(NamedTuple):
    """US Standard Atmosphere 1976 state (arrays shaped like the altitudes given)."""

    temperature_k: Any
    pressure_pa: Any
    density_kg_m3: Any
    speed_of_sound_m_s: Any


def _flat(*arrays: ArrayLike) -> tuple[tuple[int, ...], list[np.ndarray], bool]:
    """Broadcast inputs, their shape, flat float copies, and whether all were scalars."""
    scalar = all(np.ndim(a) == 0 for a in arrays)
    b = np.broadcast_arrays(*[np.asarray(a, dtype=np.float64) for a in arrays])
    return b[0].shape, [np.ascontiguousarray(v).ravel() for v in b], scalar


def atmosphere(alt_m: ArrayLike) -> Atmosphere:
    """US Standard Atmosphere 1976 at geometric altitude(s) ``alt_m`` (m, −5 to 1000 km):
    temperature (K), pressure (Pa), density (kg/m³), speed of sound (m/s). Floats for a
    float, arrays of the same shape for an array; outside the model, :class:`LvsError`."""
    shape, (h,), scalar = _flat(alt_m)
    out = _lvs.atmosphere(h)
    if scalar:
        return Atmosphere(*(float(v[0]) for v in out))
    return Atmosphere(*(v.reshape(shape) for v in out))


def geodetic_to_ecef(lat_deg: ArrayLike, lon_deg: ArrayLike, alt_m: ArrayLike) -> np.ndarray:
    """WGS-84 geodetic latitude, longitude (deg) and height (m) to ECEF position (m):
    shape ``(..., 3)`` for broadcast inputs of shape ``(...)``."""
    shape, (lat, lon, h), _ = _flat(lat_deg, lon_deg, alt_m)
    return _lvs.geodetic_to_ecef(lat, lon, h).reshape(shape + (3,))


def ecef_to_geodetic(r_ecef_m: npt.ArrayLike) -> tuple[Any, Any, Any]:
    """ECEF position(s) (m, shape ``(..., 3)``) to WGS-84 latitude, longitude (deg) and
    height (m), each of shape ``(...)`` (floats for one position)."""
    r = np.asarray(r_ecef_m, dtype=np.float64)
    if r.shape[-1:] != (3,):
        raise _bad_input("r_ecef_m", f"last axis must be 3, got shape {r.shape}")
    lat, lon, h = _lvs.ecef_to_geodetic(np.ascontiguousarray(r.reshape(-1, 3)))
    if r.ndim == 1:
        return float(lat[0]), float(lon[0]), float(h[0])
    shape = r.shape[:-1]
    return lat.reshape(shape), lon.reshape(shape), h.reshape(shape)


def gravity(r_ecef_m: npt.ArrayLike) -> np.ndarray:
    """Gravitational acceleration (m/s², ECEF, no centrifugal term) of WGS-84 μ with the
    EGM2008 J2, the model flights use, at ECEF position(s) (m, shape ``(..., 3)``)."""
    r = np.asarray(r_ecef_m, dtype=np.float64)
    if r.shape[-1:] != (3,):
        raise _bad_input("r_ecef_m", f"last axis must be 3, got shape {r.shape}")
    g = _lvs.gravity_ecef(np.ascontiguousarray(r.reshape(-1, 3)))
    return g.reshape(r.shape)

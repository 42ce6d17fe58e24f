"""Studies too big for one machine, on an existing distributed engine: Dask.

The cases are split into chunks; each chunk runs on a ``dask.distributed`` worker, which
itself runs its cases in parallel on the Rust thread pool, and the results are gathered in
case order. Sample i of a Monte Carlo depends on (seed, i) alone, so the result is the same
table as :func:`lvs.monte_carlo` for the same seed, whatever the chunking::

    from dask.distributed import Client
    client = Client("tcp://scheduler:8786")
    df = lvs.dask.monte_carlo(client, lvs.Mission.default(), 100_000, seed=1, chunk=2000)

Needs the ``dask`` extra (``pip install "lvs[dask]"``) and lvs installed on the workers.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Sequence

import numpy as np
import numpy.typing as npt
import pandas as pd

import lvs
from lvs import _lvs

if TYPE_CHECKING:  # pragma: no cover - typing only
    from distributed import Client

__all__ = ["evaluate", "monte_carlo"]


def _chunks(n: int, chunk: int) -> list[tuple[int, int]]:
    """``[first, end)`` ranges of at most ``chunk`` covering ``0..n``."""
    if chunk < 1:
        raise lvs._bad_input("chunk", f"must be at least 1, got {chunk}")
    return [(a, min(a + chunk, n)) for a in range(0, n, chunk)]


def _mc_rows(
    mission: lvs.Mission,
    samples: int,
    seed: int,
    first: int,
    end: int,
    dof: int,
    threads: int,
    impacts: bool,
) -> str:
    """``mc.csv`` rows ``first..end``, on a worker."""
    return _lvs.monte_carlo_csv(
        mission._core,
        samples,
        seed,
        first,
        end,
        header=False,
        dof=dof,
        threads=threads,
        impacts=impacts,
    )


def monte_carlo(
    client: Client,
    mission: lvs.Mission,
    samples: int,
    seed: int,
    *,
    chunk: int = 1000,
    dof: int = 6,
    threads: int | None = None,
    impacts: bool = False,
) -> pd.DataFrame:
    """:func:`lvs.monte_carlo` on a Dask cluster, ``chunk`` samples per task (each task
    also flies the nominal once, for the rows' deltas); ``threads`` per task (default:
    one per core of the worker's machine)."""
    header = _lvs.monte_carlo_csv(
        mission._core, samples, seed, 0, 0, header=True, impacts=impacts
    )
    n_threads = lvs._threads(threads)
    futures = [
        client.submit(
            _mc_rows, mission, samples, seed, a, b, dof, n_threads, impacts, pure=False
        )
        for a, b in _chunks(samples + 1, chunk)
    ]
    rows: list[str] = client.gather(futures)
    return lvs._read_csv(header + "".join(rows))


def _evaluate_rows(
    mission: lvs.Mission, names: list[str], x: np.ndarray, dof: int, threads: int
) -> np.ndarray:
    """Insertion quantities of one chunk of cases, on a worker."""
    values, _ = _lvs.evaluate(mission._core, names, x, dof, threads)
    return values


def evaluate(
    client: Client,
    mission: lvs.Mission,
    names: Sequence[str],
    changes: npt.ArrayLike,
    *,
    chunk: int = 1000,
    dof: int = 6,
    threads: int | None = None,
) -> Any:
    """:func:`lvs.evaluate` on a Dask cluster, ``chunk`` cases per task, rows in order."""
    x = np.ascontiguousarray(np.asarray(changes, dtype=np.float64))
    if x.ndim != 2 or x.shape[1] != len(names):
        raise lvs._bad_input("changes", f"must be n x {len(names)}, got shape {x.shape}")
    n_threads = lvs._threads(threads)
    futures = [
        client.submit(
            _evaluate_rows, mission, list(names), x[a:b], dof, n_threads, pure=False
        )
        for a, b in _chunks(len(x), chunk)
    ]
    parts: list[np.ndarray] = client.gather(futures)
    if not parts:
        return np.empty((0, len(lvs.INSERTION_COLUMNS)))
    return np.vstack(parts)

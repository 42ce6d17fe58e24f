"""Type stubs of the compiled module ``lvs._lvs`` (checked against it by the tests with
mypy's stubtest)."""

from os import PathLike
from typing import final

import numpy as np
import numpy.typing as npt

__all__ = [
    "__version__",
    "LvsError",
    "MissionError",
    "Mission",
    "sweep_csv",
    "monte_carlo_csv",
    "evaluate",
    "optimize",
    "atmosphere",
    "geodetic_to_ecef",
    "ecef_to_geodetic",
    "gravity_ecef",
    "INSERTION_COLUMNS",
    "TRAJECTORY_COLUMNS",
    "FIN_COLUMNS",
]

__version__: str
INSERTION_COLUMNS: list[str]
TRAJECTORY_COLUMNS: list[str]
FIN_COLUMNS: list[str]

class LvsError(Exception):
    """Base class of every error lvs raises."""

class MissionError(LvsError):
    """Bad input; attributes source_name, key_path, reason."""

    source_name: str
    key_path: str
    reason: str

@final
class Mission:
    @staticmethod
    def load(path: str | PathLike[str]) -> Mission: ...
    @staticmethod
    def default() -> Mission: ...
    @staticmethod
    def from_toml(
        text: str, source_name: str = "<text>", base_dir: str | PathLike[str] | None = None
    ) -> Mission: ...
    @staticmethod
    def from_state(text: str, source_name: str, tables_dir: str | PathLike[str] | None) -> Mission: ...
    def state(self) -> tuple[str, str, str | None]: ...
    @property
    def name(self) -> str: ...
    @property
    def source_name(self) -> str: ...
    def params(self) -> list[tuple[str, str, float, str, str, float, float, int, str]]: ...
    def value(self, name: str) -> float: ...
    def with_params(self, changes: dict[str, float | str]) -> Mission: ...
    def to_toml(self, path: str | None = None) -> str: ...
    def run_data(
        self, dof: int = 6
    ) -> tuple[
        str,
        npt.NDArray[np.float64],
        list[str],
        npt.NDArray[np.int64],
        npt.NDArray[np.float64],
    ]: ...

def sweep_csv(
    mission: Mission,
    param: str,
    deltas: list[float] | None = None,
    dof: int = 6,
    threads: int = 0,
    impacts: bool = False,
) -> str: ...
def monte_carlo_csv(
    mission: Mission,
    samples: int,
    seed: int,
    first: int = 0,
    end: int | None = None,
    header: bool = True,
    dof: int = 6,
    threads: int = 0,
    impacts: bool = False,
) -> str: ...
def evaluate(
    mission: Mission,
    names: list[str],
    changes: npt.NDArray[np.float64],
    dof: int = 6,
    threads: int = 0,
) -> tuple[npt.NDArray[np.float64], list[str]]: ...
def optimize(
    mission: Mission,
    dof: int = 3,
    max_flights: int | None = None,
) -> tuple[Mission, str]: ...
def atmosphere(
    alt_m: npt.NDArray[np.float64],
) -> tuple[
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
    npt.NDArray[np.float64],
]: ...
def geodetic_to_ecef(
    lat_deg: npt.NDArray[np.float64],
    lon_deg: npt.NDArray[np.float64],
    alt_m: npt.NDArray[np.float64],
) -> npt.NDArray[np.float64]: ...
def ecef_to_geodetic(
    r_ecef_m: npt.NDArray[np.float64],
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def gravity_ecef(r_ecef_m: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...

"""Cost per case of the Python path against the Rust one, on the same 1,000 cases.

    python python/benches/bench_evaluate.py [--lvs target/release/lvs] [--dof 6] [--repeat 3]

The cases are a one-at-a-time sweep of stage-1 Isp over 1,000 values in ±4 %. The Python
path is ``lvs.evaluate`` (cases built from a NumPy array, run on the Rust pool with the GIL
released, results back as an array); the Rust path is ``lvs sweep --values ...`` with the
same values (its 1,001st case is the nominal; it also writes sweep.csv). Best of
``--repeat`` wall times, on all cores.
"""

from __future__ import annotations

import argparse
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import lvs

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lvs", default=str(ROOT / "target" / "release" / "lvs"))
    parser.add_argument("--dof", type=int, default=6)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--cases", type=int, default=1000)
    a = parser.parse_args()

    mission_file = ROOT / "missions" / "minotaur1_sso.toml"
    mission = lvs.Mission.load(mission_file)
    deltas = np.linspace(-4.0, 4.0, a.cases)
    x = deltas.reshape(-1, 1)

    python_s = []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        y = lvs.evaluate(mission, ["stage1_isp"], x, dof=a.dof)
        python_s.append(time.perf_counter() - t0)
    assert np.isfinite(y).all()

    values = ",".join(repr(float(v)) for v in deltas)
    rust_s = []
    with tempfile.TemporaryDirectory() as out:
        for _ in range(a.repeat):
            t0 = time.perf_counter()
            subprocess.run(
                [a.lvs, "sweep", str(mission_file), "--param", "stage1_isp", "--values", values,
                 "--dof", str(a.dof), "--out", out],
                check=True,
                capture_output=True,
            )
            rust_s.append(time.perf_counter() - t0)

    py_case = min(python_s) / a.cases
    rust_case = min(rust_s) / (a.cases + 1)
    print(f"{a.cases} cases, {a.dof}DOF, best of {a.repeat}")
    print(f"  lvs.evaluate (Python): {min(python_s):.3f} s, {1e3 * py_case:.3f} ms per case, "
          f"{1 / py_case:.1f} cases/s")
    print(f"  lvs sweep (Rust CLI):  {min(rust_s):.3f} s, {1e3 * rust_case:.3f} ms per case, "
          f"{1 / rust_case:.1f} cases/s")
    print(f"  Python path costs {100 * (py_case / rust_case - 1):+.2f} % per case")


if __name__ == "__main__":
    main()

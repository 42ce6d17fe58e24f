"""A global sensitivity study of the paper's 11 parameters with SALib, driven by lvs.

    python python/examples/sobol_study.py [N]

Saltelli/Sobol sampling over half of each parameter's Table 4 range (the mission's
[sensitivity.range]), every case flown 6DOF by lvs.evaluate in parallel in Rust, then
first-order and total Sobol indices of the insertion altitude. N (default 64, a power of
two) gives N·(11 + 2) flights.
"""

from __future__ import annotations

import sys
import time

import numpy as np
from SALib.analyze import sobol as sobol_analyze
from SALib.sample import sobol as sobol_sample

import lvs


def main(n: int) -> None:
    mission = lvs.Mission.default()
    p = mission.params()
    problem = {
        "num_vars": len(p),
        "names": list(p["name"]),
        "bounds": [[f / 2.0, t / 2.0] for f, t in zip(p["from"], p["to"])],
    }
    x = sobol_sample.sample(problem, n, calc_second_order=False, seed=1)
    t0 = time.perf_counter()
    y = lvs.evaluate(mission, problem["names"], x)
    seconds = time.perf_counter() - t0
    alt_km = y[:, lvs.INSERTION_COLUMNS.index("alt_geodetic_m")] / 1e3
    if not np.isfinite(alt_km).all():
        raise SystemExit(f"{np.isnan(alt_km).sum()} cases did not reach insertion")
    s = sobol_analyze.analyze(problem, alt_km, calc_second_order=False, seed=1)
    print(f"{len(x)} flights in {seconds:.1f} s; insertion altitude {alt_km.mean():.1f} "
          f"± {alt_km.std():.1f} km")
    print(f"{'parameter':<16} {'S1':>7} {'±95%':>7} {'ST':>7} {'±95%':>7}")
    order = np.argsort(-s["ST"])
    for k in order:
        print(f"{problem['names'][k]:<16} {s['S1'][k]:7.3f} {s['S1_conf'][k]:7.3f} "
              f"{s['ST'][k]:7.3f} {s['ST_conf'][k]:7.3f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 64)

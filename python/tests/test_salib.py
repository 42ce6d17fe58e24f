"""A global sensitivity study driven by SALib through lvs.evaluate: Sobol indices of the
paper's 11 parameters over half their Table 4 ranges, on a small sample."""

from __future__ import annotations

import numpy as np
from SALib.analyze import sobol as sobol_analyze
from SALib.sample import sobol as sobol_sample

import lvs


def test_sobol_first_order_indices_rank_stage1_isp_above_stage4_isp(mission):
    p = mission.params()
    problem = {
        "num_vars": len(p),
        "names": list(p["name"]),
        "bounds": [[f / 2.0, t / 2.0] for f, t in zip(p["from"], p["to"])],
    }
    x = sobol_sample.sample(problem, 16, calc_second_order=False, seed=5)
    y = lvs.evaluate(mission, problem["names"], x)
    alt = y[:, lvs.INSERTION_COLUMNS.index("alt_geodetic_m")]
    assert np.isfinite(alt).all(), "every case of the box reaches insertion"
    s = sobol_analyze.analyze(problem, alt, calc_second_order=False, seed=5)
    s1 = dict(zip(problem["names"], s["S1"]))
    assert np.isfinite(s["S1"]).all() and np.isfinite(s["ST"]).all()
    # As the one-at-a-time sweep says: stage-1 Isp matters, stage-4 Isp hardly.
    assert s1["stage1_isp"] > s1["stage4_isp"] + 0.01, s1
    st = dict(zip(problem["names"], s["ST"]))
    assert st["stage1_isp"] > st["stage4_isp"], st

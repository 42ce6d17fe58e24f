"""The distributed path gives the local results: a LocalCluster of two worker processes
runs a chunked Monte Carlo and a chunked evaluate identical to the local ones."""

from __future__ import annotations

import numpy as np
import pandas.testing as pdt
import pytest
from distributed import Client, LocalCluster

import lvs
import lvs.dask


@pytest.fixture(scope="module")
def client():
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, Client(cluster) as c:
        yield c


def test_dask_monte_carlo_is_the_local_table(client, mission):
    local = lvs.monte_carlo(mission, 9, 21)
    distributed = lvs.dask.monte_carlo(client, mission, 9, 21, chunk=4, threads=1)
    pdt.assert_frame_equal(distributed, local, check_exact=True)


def test_dask_evaluate_is_the_local_array(client, mission):
    names = ["stage1_isp", "glow"]
    x = np.array([[-1.0, 0.0], [0.5, 10.0], [0.0, -20.0]])
    local = lvs.evaluate(mission, names, x)
    np.testing.assert_array_equal(lvs.dask.evaluate(client, mission, names, x, chunk=2), local)

"""The impact dispersions of `lvs mc --impacts` recomputed with NumPy and pymap3d on the same
points: the tangent-plane projection, the mean, the covariance, the sigma ellipses and the
97 % / 99.7 % containment regions of every dropped body."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pymap3d
import pytest

import lvs
from conftest import MISSION, run_cli


@pytest.fixture(scope="module")
def mc_with_impacts(lvs_cli: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("mc_impacts")
    args = ["mc", str(MISSION), "--samples", "200", "--seed", "5", "--dof", "3"]
    run_cli(lvs_cli, *args, "--impacts", "--out", str(out), cwd=out)
    return out


def _ellipse(cov: np.ndarray, scale: float) -> tuple[float, float, float]:
    """Semi-major and semi-minor axes (m) and the major axis' azimuth (deg from north,
    clockwise, in [0, 180)) of the covariance ellipse at `scale` standard deviations."""
    values, vectors = np.linalg.eigh(cov)
    east, north = vectors[:, 1]
    azimuth = np.degrees(np.arctan2(east, north)) % 180.0
    return scale * np.sqrt(values[1]), scale * np.sqrt(values[0]), float(azimuth)


def test_impact_dispersions_are_numpys_on_the_same_points(mc_with_impacts: Path) -> None:
    table = pd.read_csv(mc_with_impacts / "mc.csv")
    summary = json.loads((mc_with_impacts / "mc_summary.json").read_text())["impacts"]
    bodies = [c[len("impact_") : -len("_status")] for c in table if c.endswith("_status")]
    assert bodies == ["stage1", "stage2", "stage3", "fairing"]
    assert sorted(summary) == sorted(bodies)
    for body in bodies:
        col = lambda field: f"impact_{body}_{field}"  # noqa: E731
        s = summary[body]
        samples = table[table["sample"] > 0]
        counts = samples[col("status")].value_counts().to_dict()
        assert s["status_counts"] == counts, body
        down = samples[samples[col("status")] == "impact"]
        assert s["impacts"] == len(down) > 100, body
        lat0, lon0 = table.loc[0, col("lat_deg")], table.loc[0, col("lon_deg")]
        assert s["origin_lat_lon_deg"] == [lat0, lon0]
        e, n, _ = pymap3d.geodetic2enu(
            down[col("lat_deg")].to_numpy(), down[col("lon_deg")].to_numpy(), 0.0, lat0, lon0, 0.0
        )
        points = np.vstack([e, n])
        mean = points.mean(axis=1)
        np.testing.assert_allclose(s["mean_east_north_m"], mean, rtol=1e-9, atol=1e-6)
        # The mean point is the ground point with the mean plane coordinates.
        mean_lat, mean_lon = s["mean_lat_lon_deg"]
        me, mn, _ = pymap3d.geodetic2enu(mean_lat, mean_lon, 0.0, lat0, lon0, 0.0)
        np.testing.assert_allclose([me, mn], mean, rtol=0, atol=1e-5)
        cov = np.cov(points)
        np.testing.assert_allclose(s["covariance_east_north_m2"], cov, rtol=1e-8)

        deviations = points - mean[:, None]
        distance = np.sqrt(np.einsum("ik,ij,jk->k", deviations, np.linalg.inv(cov), deviations))
        ellipses = s["ellipses"]
        for name, scale in [("sigma_1", 1.0), ("sigma_3", 3.0)]:
            assert ellipses[name]["scale"] == scale
            assert ellipses[name]["fraction_inside"] == pytest.approx(np.mean(distance <= scale))
        for name, p in [("containment_97", 0.97), ("containment_99_7", 0.997)]:
            scale = np.quantile(distance, p, method="inverted_cdf")
            e_ = ellipses[name]
            assert e_["scale"] == pytest.approx(scale, rel=1e-9), (body, name)
            inside = np.mean(distance <= e_["scale"] * (1 + 1e-12))
            assert inside >= p and e_["fraction_inside"] == pytest.approx(inside)
            assert e_["normal_scale"] == pytest.approx(np.sqrt(-2.0 * np.log(1.0 - p)))
        for name, e_ in ellipses.items():
            # The outline on the ground is the ellipse's edge: Mahalanobis distance = scale.
            ring = np.array(e_["outline_lat_lon_deg"])
            re, rn, _ = pymap3d.geodetic2enu(ring[:, 0], ring[:, 1], 0.0, lat0, lon0, 0.0)
            edge = np.vstack([re, rn]) - mean[:, None]
            d_edge = np.sqrt(np.einsum("ik,ij,jk->k", edge, np.linalg.inv(cov), edge))
            np.testing.assert_allclose(d_edge, e_["scale"], rtol=1e-8)
            np.testing.assert_array_equal(ring[0], ring[-1])
            a, b, azimuth = _ellipse(cov, e_["scale"])
            assert e_["semi_major_m"] == pytest.approx(a, rel=1e-9), (body, name)
            assert e_["semi_minor_m"] == pytest.approx(b, rel=1e-7), (body, name)
            assert abs((e_["major_azimuth_deg"] - azimuth + 90.0) % 180.0 - 90.0) < 1e-7
        times = down[col("t_s")].to_numpy()
        assert s["t_s"]["mean"] == pytest.approx(times.mean(), rel=1e-12)
        assert s["t_s"]["std"] == pytest.approx(times.std(ddof=1), rel=1e-9)


def test_the_python_monte_carlo_has_the_clis_impact_columns(mc_with_impacts: Path) -> None:
    cli = pd.read_csv(mc_with_impacts / "mc.csv")
    api = lvs.monte_carlo(lvs.Mission.load(MISSION), 20, 5, dof=3, impacts=True)
    assert list(api.columns) == list(cli.columns)
    pd.testing.assert_frame_equal(api, cli.iloc[:21].reset_index(drop=True))

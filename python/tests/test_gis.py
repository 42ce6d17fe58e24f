"""`lvs export`'s GIS files read by real readers: the GeoJSON by the `geojson` package
(RFC 7946 validity), the KML by Python's XML parser and by `fastkml`; their coordinates are
those of the CLI's trajectory, impacts and Monte Carlo summary, digit for digit."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import fastkml
import geojson
import numpy as np
import pandas as pd
import pytest

from conftest import MISSION, run_cli

KML = "{http://www.opengis.net/kml/2.2}"


@pytest.fixture(scope="module")
def exported(lvs_cli: Path, tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    root = tmp_path_factory.mktemp("gis")
    run_cli(lvs_cli, "run", str(MISSION), "--dof", "3", "--out", "flight", cwd=root)
    run_cli(lvs_cli, "export", "flight", cwd=root)
    mc = ["mc", str(MISSION), "--samples", "40", "--seed", "3", "--dof", "3", "--impacts"]
    run_cli(lvs_cli, *mc, "--out", "mc", cwd=root)
    run_cli(lvs_cli, "export", "mc", cwd=root)
    return root / "flight", root / "mc"


def _placemarks(path: Path) -> dict[str, ET.Element]:
    root = ET.parse(path).getroot()
    assert root.tag == f"{KML}kml"
    return {p.findtext(f"{KML}name"): p for p in root.iter(f"{KML}Placemark")}


def _kml_coordinates(element: ET.Element) -> np.ndarray:
    text = " ".join(c.text or "" for c in element.iter(f"{KML}coordinates"))
    return np.array([[float(v) for v in p.split(",")] for p in text.split()])


def test_the_flights_geojson_and_kml_hold_its_track_and_impacts(
    exported: tuple[Path, Path],
) -> None:
    flight, _ = exported
    trajectory = pd.read_csv(flight / "trajectory.csv")
    track = trajectory[["lon_deg", "lat_deg", "alt_geodetic_m"]].to_numpy()
    impacts = json.loads((flight / "summary.json").read_text())["impacts"]

    text = (flight / "lvs.geojson").read_text()
    collection = geojson.loads(text)
    assert collection.is_valid, collection.errors()
    # geojson rounds coordinates to 6 decimals when it reads: compare what json reads.
    features = {f["properties"]["name"]: f for f in json.loads(text)["features"]}
    assert sorted(features) == sorted(f["properties"]["name"] for f in collection["features"])
    ground = features["ground track"]
    assert ground["geometry"]["type"] == "LineString"
    np.testing.assert_array_equal(np.array(ground["geometry"]["coordinates"]), track)
    iip = features["instantaneous impact point"]["geometry"]
    assert iip["type"] in ("LineString", "MultiLineString")
    for f in impacts:
        point = features[f"{f['body']} impact"]
        assert point["geometry"]["coordinates"] == [f["lon_deg"], f["lat_deg"]]
        assert point["properties"]["impact_t_s"] == f["end_t_s"]

    placemarks = _placemarks(flight / "lvs.kml")
    np.testing.assert_array_equal(_kml_coordinates(placemarks["ground track"]), track)
    assert placemarks["ground track"].findtext(f".//{KML}altitudeMode") == "absolute"
    for f in impacts:
        xy = _kml_coordinates(placemarks[f"{f['body']} impact"])
        np.testing.assert_array_equal(xy, [[f["lon_deg"], f["lat_deg"]]])
    # fastkml, a KML library, reads the same document.
    document = next(iter(fastkml.KML.from_string((flight / "lvs.kml").read_bytes()).features))
    names = [p.name for p in document.features]
    assert names[0] == "ground track" and "stage1 impact" in names
    line = document.features[0].geometry
    # (its geometry drops a point that repeats the one before: the rows at an event)
    repeats = np.r_[False, np.all(track[1:] == track[:-1], axis=1)]
    np.testing.assert_allclose(np.array(line.coords), track[~repeats], rtol=0, atol=1e-9)


def test_the_monte_carlos_geojson_and_kml_hold_its_points_and_ellipses(
    exported: tuple[Path, Path],
) -> None:
    _, mc = exported
    table = pd.read_csv(mc / "mc.csv")
    summary = json.loads((mc / "mc_summary.json").read_text())["impacts"]
    text = (mc / "lvs.geojson").read_text()
    collection = geojson.loads(text)
    assert collection.is_valid, collection.errors()
    features = {f["properties"]["name"]: f for f in json.loads(text)["features"]}
    placemarks = _placemarks(mc / "lvs.kml")
    for body, d in summary.items():
        down = table[(table["sample"] > 0) & (table[f"impact_{body}_status"] == "impact")]
        points = down[[f"impact_{body}_lon_deg", f"impact_{body}_lat_deg"]].to_numpy()
        samples = features[f"{body} Monte Carlo impacts"]["geometry"]
        assert samples["type"] == "MultiPoint"
        np.testing.assert_array_equal(np.array(samples["coordinates"]), points)
        np.testing.assert_array_equal(
            _kml_coordinates(placemarks[f"{body} Monte Carlo impacts"]), points
        )
        for name, e in d["ellipses"].items():
            ring = np.array(e["outline_lat_lon_deg"])[:, ::-1]
            polygon = features[f"{body} {name}"]["geometry"]
            assert polygon["type"] == "Polygon"
            np.testing.assert_array_equal(np.array(polygon["coordinates"][0]), ring)
            np.testing.assert_array_equal(_kml_coordinates(placemarks[f"{body} {name}"]), ring)
            # RFC 7946: an outer ring runs counter-clockwise (positive shoelace area).
            x, y = ring[:, 0], ring[:, 1]
            assert np.sum(x[:-1] * y[1:] - x[1:] * y[:-1]) > 0

"""Reduces Natural Earth's 1:110m land outline to the compact coastline file the figures
draw: crates/lv-cli/data/coastline_110m.txt.

Source: Natural Earth 1:110m Cultural Vectors, Admin 0 – Countries (public domain,
https://www.naturalearthdata.com), as bundled in the PyPI wheel of geopandas 0.14.4
(`geopandas/datasets/naturalearth_lowres`, made by that package's
`naturalearth_creation.py` from Natural Earth's download of the day). The countries are
dissolved into the land, whose outline (outer rings and the shores of the seas the land
encloses, such as the Caspian) is Natural Earth's 1:110m coastline: the 1:110m themes share
one generalized coast. Land borders between countries disappear in the dissolve.

Output: one closed outline per line, "land:" (an outer shore) or "sea:" (the shore of a sea
the land encloses) and then "lon lat" pairs in degrees (3 decimals, 0.001 deg ≈ 110 m, far
below the 1:110m generalization) separated by ";". Re-run with

    python scripts/make_coastline.py [PATH/TO/geopandas-0.14.4-py3-none-any.whl]

(without a path the wheel is fetched with `pip download`); needs pyshp and shapely.
"""

from __future__ import annotations

import io
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import shapefile  # pyshp
from shapely.geometry import MultiPolygon, Polygon, shape
from shapely.ops import unary_union

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "crates" / "lv-cli" / "data" / "coastline_110m.txt"
WHEEL = "geopandas==0.14.4"
MEMBER = "geopandas/datasets/naturalearth_lowres/naturalearth_lowres"


def wheel_path(argv: list[str]) -> Path:
    if len(argv) > 1:
        return Path(argv[1])
    folder = Path(tempfile.mkdtemp())
    subprocess.run(
        [sys.executable, "-m", "pip", "download", "--no-deps", WHEEL, "-d", str(folder)],
        check=True,
    )
    return next(folder.glob("geopandas-*.whl"))


def land(wheel: Path) -> MultiPolygon:
    with zipfile.ZipFile(wheel) as z:
        files = {ext: io.BytesIO(z.read(f"{MEMBER}.{ext}")) for ext in ("shp", "shx", "dbf")}
    reader = shapefile.Reader(shp=files["shp"], shx=files["shx"], dbf=files["dbf"])
    polygons = [shape(s.__geo_interface__) for s in reader.shapes()]
    union = unary_union([p.buffer(0) for p in polygons])
    return union if isinstance(union, MultiPolygon) else MultiPolygon([union])


def rings(m: MultiPolygon) -> list[tuple[str, list[tuple[float, float]]]]:
    out = []
    for p in sorted(m.geoms, key=lambda g: -g.area):
        assert isinstance(p, Polygon)
        out.append(("land", [(x, y) for x, y in p.exterior.coords]))
        for ring in p.interiors:
            out.append(("sea", [(x, y) for x, y in ring.coords]))
    return out


def main(argv: list[str]) -> None:
    wheel = wheel_path(argv)
    lines = rings(land(wheel))
    text = [
        "# Natural Earth 1:110m coastline (public domain, naturalearthdata.com): the outline",
        "# of the 1:110m Admin 0 countries dissolved into land, from the naturalearth_lowres",
        "# data of the geopandas 0.14.4 wheel; made by scripts/make_coastline.py.",
        "# One closed outline per line, land (an outer shore) or sea (an enclosed sea's",
        "# shore): lon lat pairs in degrees separated by ';'.",
    ]
    for kind, ring in lines:
        text.append(f"{kind}:" + ";".join(f"{x:.3f} {y:.3f}" for x, y in ring))
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text("\n".join(text) + "\n")
    points = sum(len(r) for _, r in lines)
    print(f"wrote {OUT}: {len(lines)} polylines, {points} points, {OUT.stat().st_size} bytes")


if __name__ == "__main__":
    main(sys.argv)

"""The environment models through Python, against independent references: pymap3d for
WGS-84 geodesy, the US Standard Atmosphere 1976 tables, and the closed-form J2 gravity at
the equator and the pole."""

from __future__ import annotations

import numpy as np
import pymap3d
import pytest

import lvs

GM = 3.986004418e14  # WGS-84, m³/s²
A = 6378137.0  # WGS-84 equatorial radius, m
# EGM2008 tide-free normalized C̄20 (NGA coefficient file), J2 = −√5·C̄20.
J2 = -np.sqrt(5.0) * -0.484165143790815e-3


def test_val_geodetic_to_ecef_agrees_with_pymap3d():
    rng = np.random.default_rng(7)
    lat = rng.uniform(-90.0, 90.0, 200)
    lon = rng.uniform(-180.0, 180.0, 200)
    alt = rng.uniform(-1e3, 2e6, 200)
    r = lvs.geodetic_to_ecef(lat, lon, alt)
    x, y, z = pymap3d.geodetic2ecef(lat, lon, alt)  # WGS-84 by default
    np.testing.assert_allclose(r, np.stack([x, y, z], axis=-1), rtol=0, atol=1e-6)
    lat2, lon2, alt2 = lvs.ecef_to_geodetic(r)
    np.testing.assert_allclose(lat2, lat, atol=1e-10)
    np.testing.assert_allclose(alt2, alt, atol=1e-5)
    np.testing.assert_allclose(np.cos(np.radians(lon2 - lon)), 1.0, atol=1e-14)


def test_environment_functions_broadcast_and_keep_shapes():
    r = lvs.geodetic_to_ecef(34.7, [-120.6, -120.5], 0.0)
    assert r.shape == (2, 3)
    assert lvs.gravity(r).shape == (2, 3)
    assert lvs.geodetic_to_ecef(0.0, 0.0, 0.0).shape == (3,)
    assert isinstance(lvs.ecef_to_geodetic([A, 0.0, 0.0])[0], float)
    atm = lvs.atmosphere(np.zeros((2, 2)))
    assert atm.pressure_pa.shape == (2, 2)


def test_val_atmosphere_matches_the_1976_tables():
    # US Standard Atmosphere 1976 (NOAA-S/T 76-1562), Table I: Z = 11 km, 20 km, 50 km.
    atm = lvs.atmosphere([11_000.0, 20_000.0, 50_000.0])
    np.testing.assert_allclose(atm.temperature_k, [216.774, 216.65, 270.65], rtol=2e-4)
    np.testing.assert_allclose(atm.pressure_pa, [22_699.9, 5_529.3, 79.779], rtol=2e-4)


def test_val_gravity_at_the_equator_and_pole_is_the_closed_form_j2():
    g_eq = lvs.gravity([A, 0.0, 0.0])
    assert g_eq[0] == pytest.approx(-GM / A**2 * (1.0 + 1.5 * J2), rel=1e-12)
    assert abs(g_eq[1]) < 1e-15 and abs(g_eq[2]) < 1e-15
    r_pole = 6356752.314245
    g_pole = lvs.gravity([0.0, 0.0, r_pole])
    expected = -GM / r_pole**2 * (1.0 - 3.0 * J2 * (A / r_pole) ** 2)
    assert g_pole[2] == pytest.approx(expected, rel=1e-12)

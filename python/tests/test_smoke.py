"""The compiled module loads and agrees with the 1976 standard at sea level."""

import pytest

import lvs


def test_version_is_the_crate_version():
    assert lvs.__version__.count(".") == 2


def test_sea_level_atmosphere_is_the_standard_one():
    # US Standard Atmosphere 1976, Table I, Z = 0 m.
    t, p, rho, a = lvs.atmosphere(0.0)
    assert t == pytest.approx(288.15, rel=1e-9)
    assert p == pytest.approx(101325.0, rel=1e-9)
    assert rho == pytest.approx(1.2250, rel=1e-4)
    assert a == pytest.approx(340.294, rel=1e-5)


def test_below_the_model_is_an_lvs_error():
    with pytest.raises(lvs.LvsError, match="below"):
        lvs.atmosphere(-6000.0)

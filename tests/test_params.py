"""Validation and section coordinates of Params and Tolerances."""

import math

import numpy as np
import pytest

from slipgait import Params, Tolerances
from slipgait.params import check_alpha_deg, check_gait


def test_table_one_defaults_and_disk():
    p = Params()
    assert (p.m, p.k, p.r0, p.g, p.energy) == (80.0, 15000.0, 1.0, 9.81, 820.0)
    # paper eqs. (11)-(12) by hand
    expected_l = math.sqrt(2 / 15000 * (820 - 80 * 9.81 * (1 - 80 * 9.81 / 30000)))
    assert p.L == pytest.approx(expected_l, rel=1e-14)
    assert p.omega == pytest.approx(math.sqrt(187.5), rel=1e-14)


def test_hat_coordinates_round_trip_and_energy_sphere():
    p = Params(energy=850.0)
    rng = np.random.default_rng(0)
    r = rng.uniform(p.r_offset - p.L, p.r_offset + p.L, 50)
    vy = rng.uniform(-0.3, 0.3, 50)
    r2, vy2 = p.from_hat(*p.to_hat(r, vy))
    np.testing.assert_allclose(r2, r, rtol=0, atol=1e-15)
    np.testing.assert_allclose(vy2, vy, rtol=1e-15)
    ok = p.on_disk(r, vy)
    vx = p.vx_on_section(r[ok], vy[ok])
    energy = 0.5 * p.k * (p.r0 - r[ok]) ** 2 + 0.5 * p.m * (vx**2 + vy[ok] ** 2) + p.m * p.g * r[ok]
    np.testing.assert_allclose(energy, p.energy, rtol=1e-12)
    assert np.isnan(p.vx_on_section(p.r_offset + 2 * p.L, 0.0))


@pytest.mark.parametrize(
    ("kwargs", "word"),
    [
        ({"m": 0.0}, "m"),
        ({"k": -1.0}, "k"),
        ({"r0": float("nan")}, "r0"),
        ({"g": float("inf")}, "g"),
        ({"energy": 700.0}, "700"),
        ({"energy": float("nan")}, "energy"),
        ({"m": "heavy"}, "heavy"),
    ],
)
def test_bad_params_name_the_value(kwargs, word):
    with pytest.raises(ValueError, match=word) as info:
        Params(**kwargs)
    assert "\n" not in str(info.value)


def test_energy_threshold_is_where_the_disk_vanishes():
    p = Params()
    with pytest.raises(ValueError, match="too low"):
        Params(energy=p.min_energy)
    assert Params(energy=p.min_energy + 1e-6).L > 0


def test_point_checks():
    p = Params()
    p.check_point(0.95, 0.0)
    with pytest.raises(ValueError, match="outside the energy disk"):
        p.check_point(1.2, 0.0)
    with pytest.raises(ValueError, match="vy must be finite"):
        p.check_point(0.95, float("nan"))


def test_tolerances_and_gait_alpha_checks():
    assert Tolerances().rtol == 1e-10
    with pytest.raises(ValueError, match="rtol"):
        Tolerances(rtol=0.0)
    with pytest.raises(ValueError, match="max_steps"):
        Tolerances(max_steps=2.5)
    assert check_gait("gr") == "GR"
    with pytest.raises(ValueError, match="'X'"):
        check_gait("X")
    assert check_alpha_deg(90) == 90.0
    for bad in (0, -5, 90.0001, float("nan")):
        with pytest.raises(ValueError, match="alpha"):
            check_alpha_deg(bad)


def test_documented_ranges_refuse_huge_tolerances_and_energies():
    from slipgait.params import MAX_ENERGY_FACTOR, TOLERANCE_RANGES

    for name, value in (("atol", 1e300), ("atol", 1e100), ("rtol", 0.5), ("t_max", 1e9)):
        with pytest.raises(ValueError, match=f"{name} must lie in"):
            Tolerances(**{name: value})
    with pytest.raises(ValueError, match="max_steps must lie in"):
        Tolerances(max_steps=10**19)
    assert Tolerances(rtol=1e-6, atol=1e-8).rtol == 1e-6  # the paper's ode45 settings
    assert TOLERANCE_RANGES["max_steps"][0] <= Tolerances().max_steps
    with pytest.raises(ValueError, match="energy 1e\\+200 J is too high"):
        Params(energy=1e200)
    p = Params()
    assert p.max_energy == pytest.approx(MAX_ENERGY_FACTOR * p.m * p.g * p.r0)
    with pytest.raises(ValueError, match="k must lie in"):
        Params(k=float("inf"))


def test_config_schema_states_the_same_ranges():
    from pathlib import Path

    import yaml

    from slipgait.params import PARAM_RANGES, TOLERANCE_CHOICES, TOLERANCE_RANGES

    schema = yaml.safe_load(
        (Path(__file__).parents[1] / "workflow" / "schemas" / "config.schema.yaml").read_text()
    )
    for section, ranges in (("params", PARAM_RANGES), ("tolerances", TOLERANCE_RANGES)):
        props = schema["properties"][section]["properties"]
        for name, (lo, hi) in ranges.items():
            assert (props[name]["minimum"], props[name]["maximum"]) == (lo, hi), name
    tolerances = schema["properties"]["tolerances"]["properties"]
    for name, choices in TOLERANCE_CHOICES.items():
        assert tuple(tolerances[name]["enum"]) == choices, name

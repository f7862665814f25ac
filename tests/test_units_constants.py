"""Tests of the unit boundary (gyrodyn.units) and of the Earth constants (gyrodyn.constants).

Expected values are written from the definitions (1 kn = 1852 m / 3600 s, 1 gf = 1 g x
9.80665 m/s^2, 1 deg = pi/180 rad), never from the code's own output. Conversions are a
handful of floating-point multiplications, so a relative tolerance of 1e-12 (a few thousand
ulps) covers the rounding of pint's chained unit factors with a wide margin.
"""

from __future__ import annotations

import math

import pytest

from gyrodyn.constants import EARTH, KNOT_M_S, Earth
from gyrodyn.errors import InputError
from gyrodyn.units import parse_quantity

REL = 1e-12
G0 = 9.80665  # standard gravity, m/s^2 (3rd CGPM, 1901), exact by definition
GF_CM = 1e-3 * 1e-2 * G0  # 1 gram-force centimetre in N m = 9.80665e-5


# --- conversions ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "kind", "expected"),
    [
        ("80deg", "angle", 80 * math.pi / 180),
        ("80 deg", "angle", 80 * math.pi / 180),
        ("1.5 rad", "angle", 1.5),
        ("30kn", "speed", 30 * 1852 / 3600),
        ("15.4 m/s", "speed", 15.4),
        ("4min", "time", 240.0),
        ("240 s", "time", 240.0),
        ("2.03e-5/s^2", "frequency_sq", 2.03e-5),
    ],
)
def test_parse_plain_conversions(text, kind, expected):
    assert parse_quantity(text, kind, "p") == pytest.approx(expected, rel=REL)


def test_knot_constant_is_international_knot():
    assert KNOT_M_S == pytest.approx(1852 / 3600, rel=1e-15)
    assert parse_quantity("1 kn", "speed", "speed") == pytest.approx(KNOT_M_S, rel=REL)


@pytest.mark.parametrize("text", ["4550 g cm", "4550 gf*cm", "4550 g*cm", "4550gf*cm"])
def test_torque_in_gram_force_centimetres(text):
    # documented convention: "g" in a torque means gram-force (the papers' unit)
    assert 4550 * GF_CM == pytest.approx(4550 * 9.80665e-5, rel=1e-15)
    assert parse_quantity(text, "torque", "Pl") == pytest.approx(4550 * 9.80665e-5, rel=REL)


def test_torque_in_newton_metres_is_not_rescaled():
    assert parse_quantity("0.446 N*m", "torque", "Pl") == pytest.approx(0.446, rel=REL)


@pytest.mark.parametrize("text", ["21e4 g cm s", "21e4 gf*cm*s"])
def test_angular_momentum_in_gram_force_centimetre_seconds(text):
    assert parse_quantity(text, "angular_momentum", "2B") == pytest.approx(
        21e4 * 9.80665e-5, rel=REL
    )


def test_gravitational_convention_only_for_torque_like_kinds():
    # "g" is a mass; only torque and angular momentum reinterpret it as gram-force
    with pytest.raises(InputError):
        parse_quantity("5 g", "speed", "speed")
    with pytest.raises(InputError):
        parse_quantity("5 g cm", "time", "t")


# --- bad input --------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("value", "kind", "unit_words"),
    [
        ("80", "angle", ("deg", "rad")),
        (80.0, "angle", ("rad",)),
        (80, "angle", ("rad",)),
        ("80", "speed", ("meter / second", "m/s")),
        (80.0, "speed", ("meter / second", "m/s")),
        ("240", "time", ("second",)),
    ],
)
def test_number_without_unit_is_rejected(value, kind, unit_words):
    with pytest.raises(InputError) as info:
        parse_quantity(value, kind, "my_param")
    err = info.value
    message = str(err)
    assert err.parameter == "my_param"
    assert "my_param" in message
    assert "unit" in message
    assert any(w in message for w in unit_words), message


def test_wrong_dimension_is_rejected():
    with pytest.raises(InputError) as info:
        parse_quantity("3 m", "speed", "--speed")
    message = str(info.value)
    assert "--speed" in message
    assert "meter / second" in message


@pytest.mark.parametrize("text", ["blah!!", "", "three knots", "30 kn kn )("])
def test_garbage_is_rejected(text):
    with pytest.raises(InputError) as info:
        parse_quantity(text, "speed", "--speed")
    assert "--speed" in str(info.value)


def test_input_error_is_a_value_error():
    with pytest.raises(ValueError):
        parse_quantity("3 m", "speed", "speed")


# --- Earth ------------------------------------------------------------------------------------


def test_default_earth_values():
    assert EARTH.rate_rad_s == 7.292115e-5
    assert EARTH.radius_m == 6_371_008.8
    assert EARTH.gravity_m_s2 == 9.80665


def test_schuler_frequency_is_sqrt_g_over_r():
    e = Earth(radius_m=6.38e6, gravity_m_s2=9.81)
    assert e.schuler_frequency_sq == pytest.approx(9.81 / 6.38e6, rel=1e-15)
    assert e.schuler_frequency_rad_s == pytest.approx(math.sqrt(9.81 / 6.38e6), rel=1e-15)
    # Koshlyakov's rounded nu^2 = 0.15376e-5 s^-2 is g/R with g = 9.81, R = 6380 km
    assert e.schuler_frequency_sq == pytest.approx(0.15376e-5, rel=1e-4)


def test_schuler_period_about_84_4_minutes():
    R, g = EARTH.radius_m, EARTH.gravity_m_s2
    T0 = 2 * math.pi * math.sqrt(R / g)
    assert EARTH.schuler_period_s == pytest.approx(T0, rel=1e-14)
    assert 84 * 60 < EARTH.schuler_period_s < 85 * 60
    assert EARTH.schuler_period_s / 60 == pytest.approx(84.4, abs=0.1)


def test_equatorial_speed():
    assert EARTH.equatorial_speed_m_s == pytest.approx(6_371_008.8 * 7.292115e-5, rel=1e-15)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"radius_m": 0.0},
        {"radius_m": -6.4e6},
        {"radius_m": math.nan},
        {"radius_m": math.inf},
        {"gravity_m_s2": 0.0},
        {"rate_rad_s": -7.3e-5},
    ],
)
def test_earth_rejects_non_positive_parameters(kwargs):
    with pytest.raises(InputError) as info:
        Earth(**kwargs)
    (name,) = kwargs
    assert name in str(info.value)

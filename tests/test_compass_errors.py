"""The classical error theory (gyrodyn.analysis.compass_errors): the published value, the
limits, the closed forms against independent evaluations, and compass_errors' closed forms
beside the simulations that check them."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conftest import ERROR_KEYS
from gyrodyn.analysis.compass_errors import (
    ballistic_ratio,
    ballistic_residual_rad,
    ballistic_throw_rad,
    compass_errors,
    damped_period_s,
    damping_error_rad,
    damping_factor,
    damping_ratio,
    latitude_corrector_residual_rad,
    linear_settle_time_s,
    natural_period_s,
    schuler_period_s,
    settle_time_s,
    speed_error_first_order_rad,
    speed_error_rad,
)
from gyrodyn.constants import EARTH, KNOT_M_S
from gyrodyn.errors import InputError
from gyrodyn.models.single_rotor_compass import SingleRotorCompass

PHI45 = math.radians(45.0)
KN20 = 20 * KNOT_M_S


# ---------------------------------------------------------------------------- speed error
def test_the_published_speed_error():
    """20 kn due North at 45 deg: 1.794 deg (the exact form), a westerly error (the compass
    reads high: a positive heading error)."""
    assert round(math.degrees(speed_error_rad(PHI45, KN20, 0.0)), 3) == 1.794
    # the first-order form of the tables differs at the fourth digit: arcsin vs arctan
    first = math.degrees(speed_error_first_order_rad(PHI45, KN20, 0.0))
    tables = math.degrees(math.asin(KN20 / (EARTH.equatorial_speed_m_s * math.cos(PHI45))))
    assert first == pytest.approx(tables, rel=1e-12) and abs(first - 1.794) < 1e-3


def test_speed_error_limits_and_signs():
    for form in (speed_error_rad, speed_error_first_order_rad):
        assert form(PHI45, 0.0, 0.3) == 0.0
        assert form(PHI45, KN20, math.pi / 2) == pytest.approx(0.0, abs=1e-17)  # due East
        assert form(PHI45, KN20, 3 * math.pi / 2) == pytest.approx(0.0, abs=1e-17)
        assert form(PHI45, KN20, 0.0) > 0 > form(PHI45, KN20, math.pi)  # North high, South low
    # V -> 0: both forms tend to V cos K / (R Omega cos phi), their difference to third order
    surface = EARTH.equatorial_speed_m_s * math.cos(PHI45)
    for v in (1e-3, 1e-1, 1.0):
        x = v * math.cos(0.4) / surface
        assert speed_error_rad(PHI45, v, 0.4) == pytest.approx(x, rel=2 * x)
        assert speed_error_first_order_rad(PHI45, v, 0.4) == pytest.approx(x, rel=x**2)
    # the exact form is antisymmetric about East-West only to first order: V sin K enters it
    ne = speed_error_rad(PHI45, KN20, math.radians(45.0))
    nw = speed_error_rad(PHI45, KN20, math.radians(-45.0))
    assert ne < nw
    # elementwise
    arr = speed_error_rad(PHI45, np.array([0.0, KN20]), 0.0)
    assert arr.shape == (2,) and arr[0] == 0.0


def test_too_fast_and_polar_latitudes_are_refused():
    surface = EARTH.equatorial_speed_m_s * math.cos(math.radians(60.0))
    with pytest.raises(InputError, match=r"speed:.*reaches the Earth's surface speed"):
        speed_error_first_order_rad(math.radians(60.0), surface, 0.0)
    with pytest.raises(InputError, match="latitude: 90 deg is too close to the pole"):
        speed_error_first_order_rad(math.pi / 2, 1.0, 0.0)
    model = SingleRotorCompass()
    with pytest.raises(InputError, match="latitude"):
        compass_errors(model, math.pi / 2, 0.0, 0.0)
    with pytest.raises(InputError, match="speed"):
        compass_errors(model, math.radians(60.0), 1.01 * surface, math.pi)
    with pytest.raises(InputError, match="speed-change"):
        compass_errors(model, PHI45, KN20, 0.0, speed_change=-2 * KN20, simulate=False)
    with pytest.raises(InputError, match="model"):
        compass_errors(object(), PHI45, KN20, 0.0)


# ------------------------------------------------------------------ periods and damping
def test_periods_and_damping_closed_forms():
    assert schuler_period_s() / 60 == pytest.approx(84.4, abs=0.05)
    assert schuler_period_s() == pytest.approx(
        2 * math.pi * math.sqrt(EARTH.radius_m / EARTH.gravity_m_s2), rel=1e-15
    )
    c = SingleRotorCompass()
    rate = c.control_rate_per_s
    t0 = natural_period_s(rate, PHI45)
    assert t0 == pytest.approx(schuler_period_s(), rel=1e-12)  # tuned at its design latitude
    phi = math.radians(60.0)
    assert natural_period_s(rate, phi) == pytest.approx(
        2 * math.pi * math.sqrt(1 / (rate * EARTH.rate_rad_s * math.cos(phi))), rel=1e-12
    )
    assert ballistic_ratio(natural_period_s(rate, phi)) == pytest.approx(
        math.cos(phi) / math.cos(PHI45), rel=1e-12
    )
    zeta = damping_ratio(rate, c.damping, t0)
    assert zeta == pytest.approx(c.damping * rate / (2 * 2 * math.pi / t0), rel=1e-15)
    assert damped_period_s(t0, 0.0) == t0 and damping_factor(0.0) == 1.0
    assert damped_period_s(t0, zeta) == pytest.approx(t0 / math.sqrt(1 - zeta**2), rel=1e-15)
    assert damping_factor(1.0) == math.inf and damped_period_s(t0, 2.0) == math.inf
    # the factor is the decay over one damped period: exp(sigma T_d)
    sigma = zeta * 2 * math.pi / t0
    assert damping_factor(zeta) == pytest.approx(
        math.exp(sigma * damped_period_s(t0, zeta)), rel=1e-13
    )


def test_damping_error_and_corrector_residuals():
    c = 0.02
    for deg in (0.0, 30.0, 60.0):
        phi = math.radians(deg)
        assert damping_error_rad(c, phi) == pytest.approx(-c * math.tan(phi), abs=1e-18)
    phi_c = math.radians(50.0)
    for kind in ("reading", "torque"):  # none left at the set latitude
        assert latitude_corrector_residual_rad(c, phi_c, phi_c, kind) == pytest.approx(
            0.0, abs=1e-17
        )
    assert latitude_corrector_residual_rad(c, PHI45, phi_c, "none") == damping_error_rad(c, PHI45)
    # off the set latitude the torque leaves less than the reading (sec vs sec^2 growth)
    phi = math.radians(70.0)
    torque = latitude_corrector_residual_rad(c, phi, phi_c, "torque")
    reading = latitude_corrector_residual_rad(c, phi, phi_c, "reading")
    assert reading < torque < 0
    with pytest.raises(InputError, match="latitude-corrector"):
        latitude_corrector_residual_rad(c, phi, phi_c, "magic")


def test_ballistic_closed_forms():
    change = math.radians(-1.0)
    assert ballistic_throw_rad(change, 1.0) == change  # tuned: straight to the new point
    assert ballistic_residual_rad(change, 1.0) == 0.0
    assert ballistic_throw_rad(change, 0.5) == 0.5 * change
    assert ballistic_residual_rad(change, 1.5) == pytest.approx(0.5 * abs(change), rel=1e-15)


def _response(t, w0, zeta, x0):
    """x'' + 2 zeta w0 x' + w0^2 x = 0, x(0) = x0, x'(0) = 0, by the matrix exponential."""
    from scipy.linalg import expm

    a = np.array([[0.0, 1.0], [-(w0**2), -2 * zeta * w0]])
    return np.array([(expm(a * tk) @ [x0, 0.0])[0] for tk in t])


@pytest.mark.parametrize("zeta", [0.1, 0.24, 0.7, 1.0, 2.0])
def test_settle_time_closed_form_against_the_response(zeta):
    w0 = 2 * math.pi / schuler_period_s()
    x0, band = math.radians(10.0), math.radians(0.7)
    closed = settle_time_s(w0, zeta, x0, band)
    t = np.linspace(0.0, 1.5 * closed, 6001)
    x = _response(t, w0, zeta, x0)
    k = np.nonzero(np.abs(x) > band / 2)[0][-1]
    assert t[k] <= closed <= t[k + 1]  # the last exit, on a grid of 1/4000 of it
    assert settle_time_s(w0, zeta, 0.2 * band, band) == 0.0
    assert settle_time_s(w0, 0.0, x0, band) == math.inf


@pytest.mark.parametrize("zeta", [0.1, 0.24, 0.7, 2.0])
def test_modal_settle_time_is_the_second_order_rule_for_a_second_order_swing(zeta):
    """x'' + 2 zeta w0 x' + w0^2 x = 0 from (x0, 0): the modal solution of the 2x2 system
    leaves the band when the closed form of the damped swing does (to 1e-6 s)."""
    w0 = 2 * math.pi / schuler_period_s()
    x0, band = math.radians(10.0), math.radians(0.7)
    A = np.array([[0.0, 1.0], [-(w0**2), -2 * zeta * w0]])
    modal = linear_settle_time_s(A, np.array([x0, 0.0]), np.array([1.0, 0.0]), band)
    assert modal == pytest.approx(settle_time_s(w0, zeta, x0, band), abs=1e-6)
    assert linear_settle_time_s(A, np.array([0.2 * band, 0.0]), np.array([1.0, 0.0]), band) == 0
    undamped = np.array([[0.0, 1.0], [-(w0**2), 0.0]])
    assert linear_settle_time_s(undamped, np.array([x0, 0.0]), np.array([1.0, 0.0]), band) == (
        math.inf
    )


# ------------------------------------------------------------------------ compass_errors
def test_compass_errors_contract():
    c = SingleRotorCompass()
    out = compass_errors(c, PHI45, KN20, 0.0, simulate=False)
    assert tuple(out) == (*ERROR_KEYS, "simulated")
    assert out["simulated"] is None
    assert out["ballistic_throw_deg"] is None and out["ballistic_residual_deg"] is None
    assert out["speed_error_deg"] == pytest.approx(1.794, abs=5e-4)
    assert out["damping_error_deg"] == pytest.approx(-math.degrees(0.02), rel=1e-12)
    json.dumps(out, allow_nan=False)
    undamped = compass_errors(c.without_damping(), PHI45, KN20, 0.0, simulate=False)
    assert undamped["settle_time_h"] is None  # never settles
    assert undamped["damping_factor"] == 1.0
    assert undamped["damped_period_min"] == undamped["natural_period_min"]


#: closed form vs simulation: what separates them (the terms the classical theory drops)
TOLERANCES = {
    # Coriolis swing of the element and the lead of a northerly run: 0.0093 deg at 20 kn
    "speed_error_deg": ("abs", 0.012),
    "speed_error_first_order_deg": ("abs", 0.012),
    # the tilt term w_x b: the swing is faster by H w_x / (2M) = 8.6e-4
    "schuler_period_min": ("rel", 1.2e-3),
    "natural_period_min": ("rel", 1.2e-3),
    "damped_period_min": ("rel", 2e-3),
    # and the amplitude's cos(phi)^(-1/4) growth along a northerly run (0.2 % a period)
    "damping_factor": ("rel", 1e-2),
    "damping_error_deg": ("rel", 2e-3),  # the control moment is smaller by H w_x / M
    "settle_time_h": ("rel", 1e-2),
}


def _agree(closed, simulated, key, tolerance):
    kind, value = tolerance
    if kind == "rel":
        assert simulated == pytest.approx(closed, rel=value), key
    else:
        assert simulated == pytest.approx(closed, abs=value), key


def test_closed_forms_beside_their_simulated_checks():
    c = SingleRotorCompass()
    out = compass_errors(c, PHI45, KN20, 0.0, speed_change=-10 * KNOT_M_S)
    json.dumps(out, allow_nan=False)
    sim = out["simulated"]
    assert tuple(sim) == ERROR_KEYS
    for key, tolerance in TOLERANCES.items():
        _agree(out[key], sim[key], key, tolerance)
    change = out["speed_error_deg"] / 2  # halving the speed halves the error, about
    assert out["ballistic_throw_deg"] == pytest.approx(-change, rel=2e-3)  # tuned here
    # the damping moment acts on the tilt from the start: a second-kind share sigma tau of
    # the throw (1.8 % at 60 s), which then swings the compass off its new settle point
    sigma_tau = c.decay_rate_per_s * 60.0
    assert sigma_tau == pytest.approx(0.018, abs=1e-3)
    assert sim["ballistic_throw_deg"] == pytest.approx(
        out["ballistic_throw_deg"], rel=1.5 * sigma_tau
    )
    assert sim["ballistic_residual_deg"] == pytest.approx(
        out["ballistic_residual_deg"], abs=1.5 * sigma_tau * abs(change)
    )


def test_first_kind_on_tuned_and_untuned_undamped_compasses():
    u = SingleRotorCompass(damping=0.0)
    for latitude_deg in (45.0, 60.0):
        phi = math.radians(latitude_deg)
        out = compass_errors(u, phi, KN20, 0.0, speed_change=-10 * KNOT_M_S)
        sim = out["simulated"]
        change = speed_error_rad(phi, 10 * KNOT_M_S, 0.0) - speed_error_rad(phi, KN20, 0.0)
        assert out["ballistic_throw_deg"] == pytest.approx(
            math.degrees(ballistic_ratio(natural_period_s(u.control_rate_per_s, phi, KN20, 0.0))
                         * change), rel=1e-12
        )  # fmt: skip
        # the impulsive form over 60 s: (omega0 tau)^2/6 and delta^2, ~1e-3
        assert sim["ballistic_throw_deg"] == pytest.approx(out["ballistic_throw_deg"], rel=3e-3)
        # the dropped terms change with v_N: 0.5 % of the change
        assert sim["ballistic_residual_deg"] == pytest.approx(
            out["ballistic_residual_deg"], abs=0.01 * abs(math.degrees(change))
        )
        assert sim["damping_factor"] == pytest.approx(1.0, abs=5e-3)  # cos^(-1/4) growth
        assert sim["settle_time_h"] is None and out["settle_time_h"] is None
    # untuned at 60 deg: (omega0/nu)^2 = cos(60)/cos(45) at rest; at 20 kn V_abs adds delta^2/2
    assert out["ballistic_residual_deg"] == pytest.approx(
        (1 - math.cos(phi) / math.cos(PHI45)) * abs(math.degrees(change)), rel=5e-3
    )

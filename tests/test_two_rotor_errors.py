"""The error theory of the two-rotor gyrocompass (gyrodyn.analysis.two_rotor_errors): the
published speed error, and every closed form beside the simulation that checks it.

The simulated swings run with the coefficients frozen at the operating point and are fitted
with their modes (the swing, the oil's real mode, the settle point), so a linear quantity of
the swing is measured to the integrator's and the fit's precision (1e-6 relative); the
tolerances below are wider only where the closed form leaves physics out, and say which.
"""

from __future__ import annotations

import json
import math

import pytest

from conftest import ERROR_KEYS
from gyrodyn.analysis.compass_errors import (
    intercardinal_rolling_components,
    intercardinal_rolling_error_rad,
    speed_error_first_order_rad,
    speed_error_rad,
)
from gyrodyn.analysis.two_rotor_errors import two_rotor_errors
from gyrodyn.constants import KNOT_M_S
from gyrodyn.constants.earth import EARTH
from gyrodyn.errors import InputError
from gyrodyn.models.single_rotor_compass import SingleRotorCompass
from gyrodyn.models.two_rotor_gyrocompass.heading_model import TwoRotorHeadingModel
from gyrodyn.scenarios.ship import Oscillation

PHI45 = math.radians(45.0)
KN20 = 20 * KNOT_M_S
CHANGE_S = 60.0  # the default duration of a change


@pytest.fixture(scope="module")
def damped_turn():
    """The default compass, 20 kn North at 45 deg, a 90 deg turn to starboard in 60 s."""
    model = TwoRotorHeadingModel.default()
    return two_rotor_errors(model, PHI45, KN20, 0.0, course_change=math.radians(90.0))


@pytest.fixture(scope="module")
def damped_speed_change():
    """The default compass at 45 deg, from 20 kn North to 25 kn."""
    return two_rotor_errors(TwoRotorHeadingModel.default(), PHI45, KN20, 0.0, 5 * KNOT_M_S)


@pytest.fixture(scope="module")
def undamped():
    """The compass without its damper, 20 kn North at 45 deg, slowing to 15 kn."""
    model = TwoRotorHeadingModel.default().without_damper()
    return two_rotor_errors(model, PHI45, KN20, 0.0, -5 * KNOT_M_S)


def _sigma_per_min(out: dict) -> float:
    """The decay rate of the closed form, ``ln(factor) / T_d`` (1/min)."""
    return math.log(out["damping_factor"]) / out["damped_period_min"]


# ----------------------------------------------------------------------------- closed forms
def test_the_published_speed_error():
    """20 kn due North at 45 deg: 1.794 deg, the compass reading high; the model's own settle
    point is the same exact form, and the first-order form of the tables is 1.7948 deg."""
    model = TwoRotorHeadingModel.default()
    out = two_rotor_errors(model, PHI45, KN20, 0.0, simulate=False)
    assert set(out) == {*ERROR_KEYS, "simulated"}
    assert out["simulated"] is None
    assert round(out["speed_error_deg"], 3) == 1.794
    assert out["speed_error_deg"] == pytest.approx(
        math.degrees(model.settle_point_rad(PHI45, KN20, 0.0)), abs=1e-12
    )
    # the tables' form, written out: arcsin(V cos K / (R Omega cos phi)), K = 0
    first = math.degrees(math.asin(KN20 / (EARTH.equatorial_speed_m_s * math.cos(PHI45))))
    assert out["speed_error_first_order_deg"] == pytest.approx(first, rel=1e-12)
    assert out["schuler_period_min"] == pytest.approx(84.4, abs=0.05)
    # no change asked: no throw
    assert out["ballistic_throw_deg"] is None and out["ballistic_residual_deg"] is None


def test_the_damper_adds_no_steady_error(damped_turn):
    """The damping error is the alpha0 of the damper's settled state: 0 by its derivation, and
    the linear solve finds it 0 to rounding."""
    assert abs(damped_turn["damping_error_deg"]) < 1e-10


# ------------------------------------------------------------- closed forms vs simulations
def test_speed_error_against_the_simulation(damped_turn):
    """The settle point, measured by the fit, matches the exact form to 1e-5 deg (measured
    1.5e-7 deg); it parts from the first-order form by their own difference, 8.8e-4 deg."""
    sim = damped_turn["simulated"]
    exact = damped_turn["speed_error_deg"]
    assert sim["speed_error_deg"] == pytest.approx(exact, abs=1e-5)
    first = damped_turn["speed_error_first_order_deg"]
    gap = math.degrees(
        speed_error_first_order_rad(PHI45, KN20, 0.0) - speed_error_rad(PHI45, KN20, 0.0)
    )
    assert first - sim["speed_error_first_order_deg"] == pytest.approx(gap, abs=1e-5)


def test_periods_and_damping_against_the_simulation(damped_turn):
    """Schuler period: 1e-4 relative, the curvature in sin^2(phi) that the extrapolation of
    the 20 and 30 deg runs leaves (2e-5; measured 1.6e-5). Natural and damped period: 1e-5
    relative, the fit's precision (measured 3e-7 and 7e-7). Damping factor ``exp(sigma T_d)``:
    1e-3 relative, the fit's precision in sigma (measured 8e-5). Damping error at rest:
    1e-4 deg (measured 1.6e-6 deg)."""
    sim = damped_turn["simulated"]
    for key, rel in (("schuler_period_min", 1e-4), ("natural_period_min", 1e-5),
                     ("damped_period_min", 1e-5), ("damping_factor", 1e-3)):  # fmt: skip
        assert sim[key] == pytest.approx(damped_turn[key], rel=rel), key
    assert damped_turn["damped_period_min"] > damped_turn["natural_period_min"]
    assert damped_turn["damping_factor"] > 1
    assert sim["damping_error_deg"] == pytest.approx(0.0, abs=1e-4)


@pytest.mark.parametrize("case", ["damped_turn", "damped_speed_change"])
def test_ballistic_throw_against_the_simulation(case, request):
    """The throw is the change of the speed error (Schuler-tuned: no residual, first kind).
    The oil, driven by the change, adds the damper's manoeuvre error: a share of order
    sigma tau of the throw (1.7 % for a change of 60 s); tolerance 2 sigma tau of the throw,
    for the throw and for the residual (measured 1.4 % and 2.2 % on the throw)."""
    out = request.getfixturevalue(case)
    sim = out["simulated"]
    throw = out["ballistic_throw_deg"]
    assert out["ballistic_residual_deg"] == 0.0
    share = 2 * _sigma_per_min(out) * CHANGE_S / 60
    assert sim["ballistic_throw_deg"] == pytest.approx(throw, rel=share)
    assert sim["ballistic_residual_deg"] < share * abs(throw)


def test_settle_time_against_the_simulation(damped_turn):
    """The settle time of the modal solution exp(A t) y0 (every mode: the swing and the oil's
    own real mode) against the simulated run's last exit from the band, which is read by
    linear interpolation between samples: they agree to a sample's spacing, the run's
    ``(1.5 t + T_d) / 8000`` (measured: 3.46514 h both, to 3e-6 h)."""
    closed, sim = damped_turn["settle_time_h"], damped_turn["simulated"]["settle_time_h"]
    assert closed is not None and sim is not None
    spacing_h = (1.5 * closed + damped_turn["damped_period_min"] / 60) / 8000
    assert sim == pytest.approx(closed, abs=spacing_h)


def test_the_undamped_compass(undamped):
    """Without the damper: neutral swings (factor 1, damped period = natural period), no
    damping error to speak of (None), never settled (None); the equilibrium follows the change
    exactly, so the simulated throw is the change of the speed error to 1e-9 deg and the
    residual is the fit's error on the new settle point (< 1e-4 deg; measured 1.2e-6 deg)."""
    sim = undamped["simulated"]
    assert undamped["settle_time_h"] is None and sim["settle_time_h"] is None
    assert undamped["damping_error_deg"] is None and sim["damping_error_deg"] is None
    assert undamped["damping_factor"] == 1.0
    assert sim["damping_factor"] == pytest.approx(1.0, abs=1e-4)
    assert undamped["damped_period_min"] == undamped["natural_period_min"]
    assert sim["damped_period_min"] == pytest.approx(undamped["natural_period_min"], rel=1e-5)
    assert sim["speed_error_deg"] == pytest.approx(undamped["speed_error_deg"], abs=1e-5)
    new = math.degrees(speed_error_rad(PHI45, 15 * KNOT_M_S, 0.0))
    assert undamped["ballistic_throw_deg"] == pytest.approx(new - undamped["speed_error_deg"])
    assert sim["ballistic_throw_deg"] == pytest.approx(undamped["ballistic_throw_deg"], abs=1e-9)
    assert sim["ballistic_residual_deg"] < 1e-4


def test_the_two_rotor_design_suppresses_the_intercardinal_rolling_error():
    """IMO A.424(XI)'s worst rolling (5 deg, 10 s, 0.22 m/s^2 at the element) on NE/SE at
    45 deg: the single-rotor compass's quadrantal error is the rectified product of the
    accelerations, (M/H) <f_N f_E> / (g^2 w_x) = -4.17 deg on the true course (its own test
    checks it against simulation); the two-rotor compass's equations (1.2) hold no such
    product, and its simulated quadrantal part stays below 1e-4 of that."""
    amplitude, period = math.radians(5.0), 10.0
    lever = 0.22 / (amplitude * (2 * math.pi / period) ** 2)
    phi = math.radians(45.0)
    single = intercardinal_rolling_error_rad(
        SingleRotorCompass().control_rate_per_s, phi, math.radians(45.0), 0.22
    )
    rolling = Oscillation(amplitude, period, phase_rad=math.pi / 2)  # no ballistic kick
    parts = intercardinal_rolling_components(TwoRotorHeadingModel(), phi, rolling, lever)
    assert abs(parts["quadrantal_rad"]) < 1e-4 * abs(single)
    assert abs(parts["sin_course_rad"]) < 1e-4 * abs(single)


def test_json_serializable(damped_turn, undamped):
    for out in (damped_turn, undamped):
        assert set(out["simulated"]) == set(ERROR_KEYS)
        json.dumps(out, allow_nan=False)


def test_bad_input():
    with pytest.raises(InputError):
        two_rotor_errors(SingleRotorCompass(), PHI45, KN20, 0.0, simulate=False)
    with pytest.raises(InputError):  # the compass has no equilibrium this close to the equator
        two_rotor_errors(TwoRotorHeadingModel.default(), math.radians(5.0), 0.0, 0.0,
                         simulate=False)  # fmt: skip
    with pytest.raises(InputError):  # the speed would fall below 0
        two_rotor_errors(TwoRotorHeadingModel.default(), PHI45, KN20, 0.0, -2 * KN20,
                         simulate=False)  # fmt: skip

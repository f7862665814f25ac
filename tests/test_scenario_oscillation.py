"""Tests of rolling and pitching (gyrodyn.scenarios.ship.ShipOscillation) and of the
``[rolling]``/``[pitching]`` tables of scenario files.

Expected values are written out by hand from the stated conventions: a suspension point at
height h above the centre of rotation moves ``h theta'`` to starboard (theta > 0 starboard side
down) and ``-h psi'`` forwards (psi > 0 bow up); starboard is the course plus 90 deg, so that
``v_N = (v + u_f) cos(c) - u_s sin(c)``, ``v_E = (v + u_f) sin(c) + u_s cos(c)``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from gyrodyn.errors import InputError
from gyrodyn.scenarios import LegSequence, ScenarioError, load_scenario, parse_scenario
from gyrodyn.scenarios.ship import Leg, Maneuver, Oscillation, ShipOscillation, SteadyTurn

KN = 1852.0 / 3600.0  # m/s
DEG = math.pi / 180.0
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
ROLL = Oscillation(10 * DEG, 8.0, 0.3)
PITCH = Oscillation(3 * DEG, 6.0, -1.1)
H_M = 3.0


def third_derivative_bound(maneuver: ShipOscillation, speed_m_s: float, turn_rate: float):
    """A bound on |d^3 v/dt^3| (m/s^4): the base's (v r^3 on a turn, v r^2 |a|-like terms are
    smaller here) plus each oscillation's h A (omega + |r|)^4."""
    bound = speed_m_s * abs(turn_rate) ** 3
    for osc in (maneuver.rolling, maneuver.pitching):
        if osc is not None:
            omega = 2 * math.pi / float(np.max(osc.period_s))
            omega = max(omega, 2 * math.pi / float(np.min(osc.period_s)))
            bound += (
                float(np.max(maneuver.lever_arm_m))
                * float(np.max(osc.amplitude_rad))
                * (omega + abs(turn_rate)) ** 4
            )
    return bound + 1.0  # generous: covers the speed-change and cross terms


def assert_acceleration_is_derivative(maneuver, times, bound_m_s4, dt_s=1e-3):
    """Central differences: truncation <= M3 dt^2 / 6, rounding ~ eps |v| / dt."""
    t = np.asarray(times, dtype=float)
    v_plus = np.array(maneuver.velocity(t + dt_s))
    v_minus = np.array(maneuver.velocity(t - dt_s))
    numerical = (v_plus - v_minus) / (2 * dt_s)
    exact = np.array(maneuver.acceleration(t))
    tol = bound_m_s4 * dt_s**2 / 6 + 1e-9
    np.testing.assert_allclose(exact, numerical, rtol=0, atol=tol)
    # the oscillation makes the check non-trivial: its acceleration is far above tol
    assert np.max(np.abs(exact)) > 100 * tol


# Derivative of velocity ------------------------------------------------------------------------
def test_acceleration_is_derivative_on_a_straight_course():
    base = Maneuver.constant(70 * DEG, 15 * KN, 45 * DEG)
    m = base.with_oscillations(rolling=ROLL, pitching=PITCH, lever_arm_m=H_M)
    assert_acceleration_is_derivative(
        m, np.linspace(1.0, 60.0, 37), third_derivative_bound(m, 15 * KN, 0.0)
    )


def test_acceleration_is_derivative_during_a_turn():
    rate = 1.0 * DEG  # rad/s
    base = LegSequence(70 * DEG, 15 * KN, 10 * DEG, (Leg.straight(50.0), Leg.turn(90 * DEG, 90.0)))
    m = base.with_oscillations(rolling=ROLL, pitching=PITCH, lever_arm_m=H_M)
    times = np.linspace(51.0, 139.0, 41)  # inside the turn, clear of its ends
    assert_acceleration_is_derivative(m, times, third_derivative_bound(m, 15 * KN, rate))
    # the course-rate term matters: without it the acceleration would differ by r |dv|
    _, rate_now = base.course_and_rate(times)
    np.testing.assert_allclose(rate_now, rate)


def test_acceleration_is_derivative_on_a_circulation_batch():
    base = Maneuver.circulation([60 * DEG, 80 * DEG], 20 * KN, 240.0, sense="starboard")
    m = base.with_oscillations(rolling=ROLL, lever_arm_m=[[2.0], [5.0]])
    rate = 2 * math.pi / 240.0
    t = np.linspace(0.5, 300.0, 25)[:, None, None]
    assert_acceleration_is_derivative(m, t, third_derivative_bound(m, 20 * KN, rate))


def test_acceleration_is_derivative_during_a_speed_change():
    base = LegSequence(
        70 * DEG, 15 * KN, 45 * DEG, (Leg.straight(20.0), Leg.change_speed(-10 * KN, 120.0))
    )
    m = base.with_oscillations(rolling=ROLL, pitching=PITCH, lever_arm_m=H_M)
    times = np.linspace(21.0, 139.0, 41)
    assert_acceleration_is_derivative(m, times, third_derivative_bound(m, 15 * KN, 0.0))


# Zero amplitude ---------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "base",
    [
        Maneuver.constant(70 * DEG, 15 * KN, 45 * DEG),
        Maneuver.circulation([60 * DEG, 80 * DEG], 20 * KN, 240.0),
        LegSequence(80 * DEG, 20 * KN, 0.0, (Leg.turn(2 * math.pi, 240.0),), repeat=True),
    ],
    ids=["straight", "circulation", "sequence"],
)
@pytest.mark.parametrize("zero", ["amplitude", "lever_arm"])
def test_zero_amplitude_reproduces_the_base_exactly(base, zero):
    amp = 0.0 if zero == "amplitude" else 10 * DEG
    h = 0.0 if zero == "lever_arm" else H_M
    m = base.with_oscillations(
        rolling=Oscillation(amp, 8.0, 0.4), pitching=Oscillation(amp, 7.0), lever_arm_m=h
    )
    t = np.linspace(0.0, 1000.0, 101).reshape((-1,) + (1,) * len(base.batch_shape))
    for a, b in zip(m._state(t), base._state(t), strict=True):
        assert np.array_equal(a, b)
    assert np.array_equal(m.latitude_rad(t), base.latitude_rad(t))
    assert np.array_equal(m.latitude0_rad, base.latitude0_rad)
    assert np.array_equal(np.asarray(m.period_s), np.asarray(base.period_s))
    assert m.harmonics == base.harmonics
    for a, b in zip(m.speed_maxima(), base.speed_maxima(), strict=True):
        assert np.array_equal(a, b)


# Closed forms on a straight course --------------------------------------------------------------
def test_pure_rolling_on_a_straight_course_closed_form():
    v, c, h = 15 * KN, 45 * DEG, H_M
    base = Maneuver.constant(70 * DEG, v, c)
    m = base.with_oscillations(rolling=ROLL, lever_arm_m=h)
    t = np.linspace(0.0, 40.0, 401)
    omega = 2 * math.pi / ROLL.period_s
    u_s = h * ROLL.amplitude_rad * omega * np.cos(omega * t + ROLL.phase_rad)
    v_n, v_e = m.velocity(t)
    np.testing.assert_allclose(np.hypot(v_n, v_e), np.hypot(v, u_s), rtol=0, atol=1e-12)
    # starboard is course + 90 deg
    np.testing.assert_allclose(v_n, v * math.cos(c) - u_s * math.sin(c), rtol=0, atol=1e-12)
    np.testing.assert_allclose(v_e, v * math.sin(c) + u_s * math.cos(c), rtol=0, atol=1e-12)
    a_n, a_e = m.acceleration(t)
    du_s = -h * ROLL.amplitude_rad * omega**2 * np.sin(omega * t + ROLL.phase_rad)
    np.testing.assert_allclose(a_n, -du_s * math.sin(c), rtol=0, atol=1e-12)
    np.testing.assert_allclose(a_e, du_s * math.cos(c), rtol=0, atol=1e-12)
    ship, _ = m.speed_maxima()
    amplitude = h * ROLL.amplitude_rad * omega
    assert float(ship) == pytest.approx(math.hypot(v, amplitude), abs=1e-4)
    assert float(ship) <= math.hypot(v, amplitude) + 1e-12


def test_pure_pitching_on_a_straight_course_moves_aft_when_bow_rises():
    v, c, h = 10.0, 0.0, 2.0
    pitch = Oscillation(5 * DEG, 6.0)  # psi rising at t = 0
    m = Maneuver.constant(60 * DEG, v, c).with_oscillations(pitching=pitch, lever_arm_m=h)
    v_n, v_e = m.velocity(0.0)
    omega = 2 * math.pi / 6.0
    assert float(v_n) == pytest.approx(v - h * 5 * DEG * omega, abs=1e-12)
    assert float(v_e) == pytest.approx(0.0, abs=1e-12)


def test_rolling_at_rest_follows_the_heading():
    """A ship at rest on course 45 deg: the velocity gives no course, the legs do."""
    base = LegSequence(70 * DEG, 0.0, 45 * DEG, (Leg.straight(60.0),))
    m = base.with_oscillations(rolling=Oscillation(10 * DEG, 8.0), lever_arm_m=H_M)
    v_n, v_e = m.velocity(0.0)
    u_s = H_M * 10 * DEG * 2 * math.pi / 8.0
    assert float(v_n) == pytest.approx(-u_s * math.sin(45 * DEG), abs=1e-12)
    assert float(v_e) == pytest.approx(u_s * math.cos(45 * DEG), abs=1e-12)


def test_course_and_rate_agree_with_the_velocity():
    base = LegSequence(
        70 * DEG,
        15 * KN,
        30 * DEG,
        (Leg.straight(10.0), Leg.turn(-90 * DEG, 60.0), Leg.change_speed(5 * KN, 30.0)),
    )
    t = np.linspace(0.0, 150.0, 61)
    exact = base.course_and_rate(t)
    derived = Maneuver.course_and_rate(base, t)  # from velocity and acceleration
    np.testing.assert_allclose(
        np.remainder(exact[0] - derived[0] + math.pi, 2 * math.pi) - math.pi, 0.0, atol=1e-12
    )
    np.testing.assert_allclose(exact[1], derived[1], rtol=0, atol=1e-15)
    turn = SteadyTurn(0.5, 10.0, 0.2, -0.01)
    c, r = turn.course_and_rate(np.array([0.0, 10.0]))
    np.testing.assert_allclose(c, [0.2, 0.1])
    np.testing.assert_allclose(r, [-0.01, -0.01])
    # at rest the derived course defaults to North, without warnings
    rest = Maneuver.constant(0.5, 0.0, 1.0)
    with np.errstate(all="raise"):
        c0, r0 = Maneuver.course_and_rate(rest, 3.0)
    assert float(c0) == 0.0 and float(r0) == 0.0


def test_latitude_starts_at_latitude0_and_rate_is_v_north_over_r():
    base = Maneuver.constant(70 * DEG, 15 * KN, 45 * DEG)
    m = base.with_oscillations(rolling=ROLL, pitching=PITCH, lever_arm_m=H_M)
    assert float(m.latitude_rad(0.0)) == float(m.latitude0_rad)
    t, dt = np.linspace(1.0, 30.0, 17), 1e-3
    rate = (m.latitude_rad(t + dt) - m.latitude_rad(t - dt)) / (2 * dt)
    v_n, _ = m.velocity(t)
    # exact on a straight course (lat ~ 1.2 rad: rounding of the difference ~ 1e-16 / dt)
    np.testing.assert_allclose(rate, v_n / m.earth.radius_m, rtol=0, atol=1e-12)
    # the oscillation's displacement is tiny: at most h * amplitudes / R
    dlat = m.latitude_rad(t) - base.latitude_rad(t)
    assert np.max(np.abs(dlat)) <= 2 * H_M * (10 + 3) * DEG / m.earth.radius_m


# Period and harmonics ---------------------------------------------------------------------------
def test_period_logic():
    circ = Maneuver.circulation(80 * DEG, 20 * KN, 240.0)
    straight = Maneuver.constant(70 * DEG, 15 * KN, 45 * DEG)
    roll8 = Oscillation(10 * DEG, 8.0)
    pitch6 = Oscillation(3 * DEG, 6.0)

    def period(base, **kw):
        p = base.with_oscillations(lever_arm_m=H_M, **kw).period_s
        return None if p is None else float(p)

    assert period(circ, rolling=roll8) == pytest.approx(240.0)  # 8 s divides 240 s
    assert period(circ, rolling=roll8, pitching=pitch6) == pytest.approx(240.0)
    assert period(circ, rolling=Oscillation(10 * DEG, 7.0)) is None
    assert period(circ, rolling=Oscillation(10 * DEG, 240.0 / 30 * (1 + 1e-11))) == 240.0
    assert period(circ, rolling=Oscillation(10 * DEG, 240.0 / 30 * (1 + 1e-6))) is None
    assert period(straight, rolling=roll8) == pytest.approx(8.0)  # constant velocity: the roll's
    assert period(straight, rolling=roll8, pitching=pitch6) == pytest.approx(24.0)
    assert period(straight, rolling=roll8, pitching=Oscillation(3 * DEG, math.pi)) is None
    assert period(straight, rolling=Oscillation(0.0, 8.0)) == math.inf  # no oscillation
    legs = (Leg.straight(100.0), Leg.turn(2 * math.pi, 140.0))
    assert period(LegSequence(0.5, 5.0, 0.0, legs), rolling=roll8) is None  # not repeated
    assert period(LegSequence(0.5, 5.0, 0.0, legs, repeat=True), rolling=roll8) == 240.0
    # one batch point without a period: None
    assert period(circ, rolling=Oscillation(10 * DEG, [8.0, 7.0])) is None
    # ... unless the point without one does not oscillate
    batch = circ.with_oscillations(
        rolling=Oscillation([10 * DEG, 0.0], [8.0, 7.0]), lever_arm_m=H_M
    )
    np.testing.assert_array_equal(batch.period_s, [240.0, 240.0])


def test_harmonics():
    circ = Maneuver.circulation(80 * DEG, 20 * KN, 240.0)
    straight = Maneuver.constant(70 * DEG, 15 * KN, 45 * DEG)
    roll8 = Oscillation(10 * DEG, 8.0)
    assert circ.with_oscillations(rolling=roll8, lever_arm_m=H_M).harmonics == 31
    assert straight.with_oscillations(rolling=roll8, lever_arm_m=H_M).harmonics == 1
    both = straight.with_oscillations(
        rolling=roll8, pitching=Oscillation(3 * DEG, 6.0), lever_arm_m=H_M
    )
    assert both.harmonics == 4  # period 24 s: roll 3, pitch 4 harmonics
    seq = LegSequence(0.5, 5.0, 0.0, (Leg.turn(2 * math.pi, 240.0),), repeat=True)
    assert seq.with_oscillations(rolling=roll8, lever_arm_m=H_M).harmonics is None


@pytest.mark.parametrize(
    "m",
    [
        Maneuver.circulation(80 * DEG, 20 * KN, 240.0).with_oscillations(
            rolling=Oscillation(10 * DEG, 8.0, 0.3), lever_arm_m=H_M
        ),
        Maneuver.constant(70 * DEG, 15 * KN, 45 * DEG).with_oscillations(
            rolling=Oscillation(10 * DEG, 8.0, 0.3),
            pitching=Oscillation(3 * DEG, 6.0, 1.0),
            lever_arm_m=H_M,
        ),
    ],
    ids=["circulation", "straight"],
)
def test_declared_harmonics_hold(m):
    """The velocity's spectrum over one period stops at the declared harmonic."""
    n = 256
    t = np.arange(n) * float(m.period_s) / n
    for component in m.velocity(t):
        spectrum = np.abs(np.fft.rfft(component)) / n
        assert spectrum[m.harmonics] > 1e-3
        assert np.max(spectrum[m.harmonics + 1 :]) < 1e-12


# Broadcasting -----------------------------------------------------------------------------------
def test_parameters_broadcast():
    base = Maneuver.circulation([60 * DEG, 70 * DEG, 80 * DEG], 20 * KN, 240.0)
    roll = Oscillation([5 * DEG, 10 * DEG, 15 * DEG], 8.0, 0.2)
    m = base.with_oscillations(rolling=roll, lever_arm_m=[[1.0], [4.0]])
    assert m.batch_shape == (2, 3)
    assert m.latitude0_rad.shape == (2, 3)
    t = np.array([0.0, 13.0, 100.0])[:, None, None]
    v_n, v_e = m.velocity(t)
    a_n, a_e = m.acceleration(t)
    assert v_n.shape == v_e.shape == a_n.shape == a_e.shape == (3, 2, 3)
    assert np.asarray(m.period_s).shape == (2, 3)
    ship, V = m.speed_maxima()
    assert ship.shape == V.shape == (2, 3)
    for i, h in enumerate((1.0, 4.0)):
        for j, lat in enumerate((60, 70, 80)):
            one = Maneuver.circulation(lat * DEG, 20 * KN, 240.0).with_oscillations(
                rolling=Oscillation((5 + 5 * j) * DEG, 8.0, 0.2), lever_arm_m=h
            )
            n1, e1 = one.velocity(t[:, 0, 0])
            np.testing.assert_allclose(v_n[:, i, j], n1, rtol=0, atol=1e-13)
            np.testing.assert_allclose(v_e[:, i, j], e1, rtol=0, atol=1e-13)
            np.testing.assert_allclose(m.latitude_rad(t)[:, i, j], one.latitude_rad(t[:, 0, 0]))
    with pytest.raises(InputError, match="broadcast"):
        base.with_oscillations(rolling=Oscillation([1 * DEG, 2 * DEG], 8.0), lever_arm_m=1.0)


# Validation -------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"amplitude_rad": 30 * DEG, "period_s": 8.0}, "amplitude"),
        ({"amplitude_rad": -1 * DEG, "period_s": 8.0}, "amplitude"),
        ({"amplitude_rad": math.nan, "period_s": 8.0}, "amplitude"),
        ({"amplitude_rad": 1 * DEG, "period_s": 0.0}, "period"),
        ({"amplitude_rad": 1 * DEG, "period_s": [8.0, -1.0]}, "period"),
        ({"amplitude_rad": 1 * DEG, "period_s": math.inf}, "period"),
        ({"amplitude_rad": 1 * DEG, "period_s": 8.0, "phase_rad": math.inf}, "phase"),
    ],
)
def test_bad_oscillations_are_rejected(kwargs, match):
    with pytest.raises(InputError, match=match):
        Oscillation(**kwargs)


@pytest.mark.parametrize("h", [-1.0, math.nan, [2.0, -0.5]])
def test_bad_lever_arm_is_rejected(h):
    with pytest.raises(InputError, match="lever arm"):
        Maneuver.constant(0.5, 5.0, 0.0).with_oscillations(rolling=ROLL, lever_arm_m=h)


def test_base_must_be_a_maneuver():
    with pytest.raises(InputError, match="Maneuver"):
        ShipOscillation("ship", rolling=ROLL, lever_arm_m=1.0)  # type: ignore[arg-type]
    with pytest.raises(InputError, match="Oscillation"):
        Maneuver.constant(0.5, 5.0, 0.0).with_oscillations(rolling=(1, 2), lever_arm_m=1.0)  # type: ignore[arg-type]


# Scenario files ---------------------------------------------------------------------------------
START = """
[start]
latitude = "70 deg"
speed = "15 kn"
course = "45 deg"

[[legs]]
kind = "straight"
duration = "10 min"
"""


def test_scenario_with_rolling_and_pitching_loads():
    s = parse_scenario(
        START
        + """
[rolling]
amplitude = "10 deg"
period = "8 s"
phase = "0.3 rad"

[pitching]
amplitude = "3 deg"
period = "6 s"

[options]
lever_arm = "300 cm"
"""
    )
    assert isinstance(s.maneuver, ShipOscillation)
    assert isinstance(s.maneuver.base, LegSequence)
    assert s.rolling == Oscillation(10 * DEG, 8.0, 0.3)
    assert s.pitching == Oscillation(3 * DEG, 6.0, 0.0)
    assert s.lever_arm_m == pytest.approx(3.0)
    assert s.duration_s == pytest.approx(600.0)
    assert s.maneuver.duration_s == pytest.approx(600.0)
    expected = Maneuver.constant(70 * DEG, 15 * KN, 45 * DEG).with_oscillations(
        rolling=s.rolling, pitching=s.pitching, lever_arm_m=3.0
    )
    t = np.linspace(0.0, 600.0, 31)
    for a, b in zip(s.maneuver._state(t), expected._state(t), strict=True):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-9)


def test_scenario_without_oscillations_is_unchanged():
    s = parse_scenario(START)
    assert isinstance(s.maneuver, LegSequence)
    assert s.rolling is None and s.pitching is None and s.lever_arm_m is None


def test_bad_oscillation_file_lists_every_problem(tmp_path):
    path = tmp_path / "bad_rolling.toml"
    path.write_text(
        START
        + """
[rolling]
amplitude = "95 deg"
period = 8
phse = "10 deg"

[pitching]
amplitud = "3 deg"
period = "-6 s"
"""
    )
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    problems = info.value.problems
    assert all(p.startswith(f"{path}: ") for p in problems)
    expected = [
        ("rolling.phse", "unknown key", "Did you mean 'phase'?"),
        ("rolling.amplitude", "'95 deg'", "0 deg <= amplitude < 30 deg"),
        ("rolling.period", "has no unit", "Write it with its unit"),
        ("pitching.amplitud", "unknown key", "Did you mean 'amplitude'?"),
        ("pitching.amplitude", "missing", "amplitude ="),
        ("pitching.period", "'-6 s'", "period > 0"),
        ("options.lever_arm", "missing", "lever_arm ="),
    ]
    assert len(problems) == len(expected)
    for key, what, allowed in expected:
        (line,) = [p for p in problems if f": {key}: " in p]
        assert what in line and allowed in line
    assert "7 problems" in str(info.value)


@pytest.mark.parametrize(
    "options, message",
    [
        ('lever_arm = "-2 m"', "options.lever_arm: got '-2 m'"),
        ("lever_arm = 2", "options.lever_arm: the number 2 has no unit"),
        ('lever_arm = "2 s"', "options.lever_arm: '2 s' has dimension"),
        ('lever_ar = "2 m"', "Did you mean 'lever_arm'?"),
    ],
)
def test_bad_lever_arm_in_file(options, message):
    text = START + '[rolling]\namplitude = "5 deg"\nperiod = "8 s"\n[options]\n' + options + "\n"
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text)
    assert any(message in p for p in info.value.problems), info.value.problems


def test_oscillation_table_must_be_a_table():
    with pytest.raises(ScenarioError) as info:
        parse_scenario('rolling = "10 deg"\n' + START + '[options]\nlever_arm = "2 m"\n')
    assert any(": rolling: got '10 deg', not a table" in p for p in info.value.problems)


def test_example_rolling_70deg():
    s = load_scenario(EXAMPLES / "rolling_70deg.toml")
    m = s.maneuver
    assert isinstance(m, ShipOscillation)
    assert float(m.latitude0_rad) == pytest.approx(70 * DEG)
    assert s.duration_s == pytest.approx(600.0)
    assert s.rolling == Oscillation(10 * DEG, 8.0, 0.0)
    assert s.pitching is None
    assert 1.0 <= s.lever_arm_m <= 10.0
    course, _ = m.course_and_rate(300.0)
    assert float(course) == pytest.approx(45 * DEG)
    omega = 2 * math.pi / 8.0
    u_s = s.lever_arm_m * 10 * DEG * omega  # at t = 0 (phase 0) the roll rate is largest
    v_n, v_e = m.velocity(0.0)
    assert float(v_n) == pytest.approx((15 * KN - u_s) * math.cos(45 * DEG), abs=1e-12)
    assert float(v_e) == pytest.approx((15 * KN + u_s) * math.sin(45 * DEG), abs=1e-12)
    ship, _ = m.speed_maxima()
    assert float(ship) == pytest.approx(math.hypot(15 * KN, u_s), abs=1e-4)


def test_lever_arm_without_oscillation_is_reported():
    """A lever arm with nothing to act on is a mistake in the file, not silently ignored."""
    text = (
        '[start]\nlatitude = "70 deg"\nspeed = "15 kn"\ncourse = "45 deg"\n'
        '[[legs]]\nkind = "straight"\nduration = "5 min"\n'
        '[options]\nlever_arm = "3 m"\n'
    )
    with pytest.raises(ScenarioError) as err:
        parse_scenario(text, "arm.toml")
    assert any("options.lever_arm" in p and "[rolling]" in p for p in err.value.problems)

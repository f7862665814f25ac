"""The two-rotor compass's hydraulic damper (derivation in
``gyrodyn.models.two_rotor_gyrocompass.damper``) and the compass as a heading model."""

import math
import warnings

import numpy as np
import pytest
from scipy.optimize import brentq

from gyrodyn.constants.earth import EARTH, KNOT_M_S
from gyrodyn.errors import InputError, NumericalError, TuningWarning
from gyrodyn.models import heading as heading_module
from gyrodyn.models.heading import HeadingModel, HeadingRun
from gyrodyn.models.two_rotor_gyrocompass import (
    TwoRotorGyrocompass,
    heading_model,
    simulate_two_rotor,
    two_rotor_system,
)
from gyrodyn.models.two_rotor_gyrocompass.damper import (
    DAMPER_SPACE,
    OilDamper,
    damped_two_rotor_coefficients,
    damped_two_rotor_system,
    schuler_damper_roots,
    settled_deviation,
    straight_course_swing,
)
from gyrodyn.models.two_rotor_gyrocompass.heading_model import (
    TWO_ROTOR_HEADING_SPACE,
    TwoRotorHeadingModel,
)
from gyrodyn.scenarios.kinematics import speed_deviation_rad
from gyrodyn.scenarios.ship import Leg, Maneuver, Oscillation, leg_corners
from gyrodyn.stability.solve import solve_floquet
from gyrodyn.stability.verdict import FloquetVerdict

DEG = math.pi / 180
PHI45 = 45 * DEG
KN20 = 20 * KNOT_M_S
NU = EARTH.schuler_frequency_rad_s
PAPER = TwoRotorGyrocompass.koshlyakov1959()
#: Tuned by (2.2), 2Bg = Pl R u: Koshlyakov's Pl and s, 2B from the tuning.
TUNED = TwoRotorGyrocompass(
    PAPER.pendulous_moment_N_m,
    PAPER.spring_stiffness_N_m,
    PAPER.pendulous_moment_N_m * EARTH.equatorial_speed_m_s / EARTH.gravity_m_s2,
)
#: 2B raised by a fifth so that the rotors settle at the equator too (2Bg/Pl > R u).
EQUATORIAL = TwoRotorGyrocompass(
    PAPER.pendulous_moment_N_m, PAPER.spring_stiffness_N_m, 1.2 * PAPER.spin_momentum_N_m_s
)
DAMPER = OilDamper()  # the defaults: tau = 1/nu, q/Pl = 0.6


def _peaks(t, y):
    """Maxima of a sampled history, refined by a parabola through the three samples."""
    k = np.where((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:]))[0] + 1
    y0, y1, y2 = y[k - 1], y[k], y[k + 1]
    d = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)
    return t[k] + d * (t[1] - t[0]), y1 - 0.25 * (y0 - y2) * d


def _running_mean(y, n):
    c = np.concatenate([[0.0], np.cumsum(y)])
    return (c[n:] - c[:-n]) / n


# --- the undamped limit -------------------------------------------------------------------


def test_damper_off_is_the_existing_model_bit_for_bit():
    """Damper off: alpha is simulate_two_rotor's (form "full"), bit for bit; the heading error
    is the exact speed deviation plus alpha."""
    motion = Maneuver.sequence(
        60 * DEG, KN20, 0.0, [Leg.straight(600.0), Leg.turn(-math.pi / 2, 180.0),
                              Leg.straight(3600.0)],
    )  # fmt: skip
    model = TwoRotorHeadingModel(PAPER, None, track_latitude=False)
    run = model.simulate_heading(motion, duration_s=3600.0, initial_error_rad=DEG, sample_s=60.0)
    traj = simulate_two_rotor(
        PAPER, motion, 3600.0, initial_state_rad=(DEG, 0, 0, 0), form="full", n_output=61
    )
    alpha = run.extra["azimuth_deviation"][1]
    assert np.array_equal(alpha, traj.angles_rad[:, 0])
    assert np.array_equal(run.t_s, traj.t_s)
    v_n, v_e = motion.velocity(run.t_s)
    deviation = speed_deviation_rad(60 * DEG, v_n, v_e, exact=True)
    assert np.array_equal(run.heading_error_rad, deviation + alpha)
    # started settled, the undamped compass follows the trihedron exactly: alpha = 0
    settled = model.simulate_heading(motion, duration_s=3600.0, sample_s=60.0)
    assert np.array_equal(settled.heading_error_rad, deviation)


def test_oil_without_moment_is_the_undamped_compass_to_the_integrator_tolerance():
    """q/Pl = 0: the oil moves but acts on nothing; the 5-state integration reproduces the
    4-state one to the integrator's tolerance (rtol 1e-10: measured 6e-13 rad over 2 h)."""
    motion = Maneuver.sequence(
        60 * DEG, KN20, 0.0, [Leg.straight(600.0), Leg.turn(math.pi / 2, 120.0),
                              Leg.straight(7200.0)],
    )  # fmt: skip
    runs = [
        TwoRotorHeadingModel(PAPER, damper).simulate_heading(
            motion, duration_s=7200.0, initial_error_rad=DEG, sample_s=60.0
        )
        for damper in (OilDamper(moment_ratio=0.0), None)
    ]
    assert np.max(np.abs(runs[0].heading_error_rad - runs[1].heading_error_rad)) < 1e-11


def test_floquet_undamped_limit_is_the_existing_system():
    """q/Pl = 0: the upper 4 x 4 block of M is two_rotor_system's monodromy (to the engine's
    tolerance, measured 4e-12), the oil's column is zero and its multiplier exp(-T/tau)."""
    motion = Maneuver.circulation(60 * DEG, KN20, 3600.0)
    damper = OilDamper(moment_ratio=0.0)
    M5 = solve_floquet(damped_two_rotor_system(PAPER, damper, motion)).monodromy.matrix
    M4 = solve_floquet(two_rotor_system(PAPER, motion, "full")).monodromy.matrix
    assert np.max(np.abs(M5[:4, :4] - M4)) < 1e-9
    assert np.all(M5[:4, 4] == 0.0)
    assert M5[4, 4] == pytest.approx(math.exp(-3600.0 / damper.time_constant_s), rel=1e-12)


# --- the straight course: eigenvalues, closed form, simulation -----------------------------


def test_swing_at_the_equator_is_the_cubic():
    """At the equator at rest Omega = 0: (alpha, beta, eta) separate and the eigenvalues of the
    5 x 5 equations are the roots of the cubic tau l^3 + l^2 + nu^2 tau l + nu^2 (1 - eps)."""
    swing = straight_course_swing(EQUATORIAL, DAMPER, 0.0)
    roots = schuler_damper_roots(DAMPER)
    assert swing.swing_per_s == pytest.approx(roots[0], rel=1e-12)
    assert np.any(np.abs(swing.eigenvalues_per_s - roots[1]) < 1e-12 * NU)  # the oil's root
    assert swing.natural_period_s == pytest.approx(EARTH.schuler_period_s, rel=1e-12)
    # factor and period from the cubic's roots found independently (numpy.roots)
    tau, eps = DAMPER.time_constant_s, DAMPER.moment_ratio
    cubic = np.roots([tau, 1.0, NU**2 * tau, NU**2 * (1 - eps)])
    swing_root = cubic[np.argmax(np.abs(cubic.imag))]
    sigma, omega = -swing_root.real, abs(swing_root.imag)
    assert swing.damping_factor == pytest.approx(math.exp(2 * math.pi * sigma / omega), rel=1e-9)
    assert swing.damped_period_s == pytest.approx(2 * math.pi / omega, rel=1e-9)


def test_swing_at_45_deg_and_the_weak_damper():
    """At 45 deg Omega = u sin(phi) couples the rotors' swing in: the eigenvalues stay within
    2e-3 of the cubic's; a weak damper decays at eps nu^2 tau / (2 (1 + nu^2 tau^2))."""
    swing = straight_course_swing(PAPER, DAMPER, PHI45, KN20, 0.0)
    cubic = schuler_damper_roots(DAMPER)[0]
    assert abs(swing.swing_per_s / cubic - 1) < 2e-3
    assert abs(swing.natural_period_s / EARTH.schuler_period_s - 1) < 2e-3
    taus = np.array([0.5, 1.0, 2.0]) / NU
    weak = OilDamper(taus, 1e-4)
    sigma = straight_course_swing(EQUATORIAL, weak, 0.0).decay_rate_per_s
    first_order = 1e-4 * NU**2 * taus / (2 * (1 + (NU * taus) ** 2))
    np.testing.assert_allclose(sigma, first_order, rtol=1e-3)
    assert np.argmax(sigma) == 1  # fastest at nu tau = 1


def test_damping_factor_and_period_against_a_simulation():
    """The swings of a simulated compass (45 deg, at rest, from 1 deg) against the
    eigenvalues: ratio of successive maxima to the same side and their spacing.

    The rotors' swing (period 2 pi / p, 951 s here), coupled in through Omega, rides on alpha
    with ~1e-5 rad: a running mean over its period, taken twice, removes it and leaves a
    damped sinusoid's ratio and period as they are. The oil's own mode decays faster than the
    swing: the 4th and 5th maxima (6.7 and 8.4 h) are clean to 3e-5 (ratio) and 3e-6 (period).
    """
    model = TwoRotorHeadingModel(PAPER, DAMPER, track_latitude=False)
    swing = model.swing(PHI45)
    lam = swing.eigenvalues_per_s
    rotor_period = 2 * math.pi / float(np.max(lam.imag))
    run = model.simulate_heading(
        Maneuver.constant(PHI45, 0.0, 0.0), duration_s=8.7 * 3600, initial_error_rad=DEG,
        sample_s=1.0,
    )  # fmt: skip
    n = round(rotor_period / (run.t_s[1] - run.t_s[0]))
    smooth = _running_mean(_running_mean(run.heading_error_rad, n), n)
    times, values = _peaks(run.t_s[: smooth.size], smooth)
    assert times.size >= 5
    ratio = values[3] / values[4]
    spacing = times[4] - times[3]
    assert ratio / swing.damping_factor - 1 == pytest.approx(0.0, abs=1e-4)
    assert spacing / swing.damped_period_s - 1 == pytest.approx(0.0, abs=2e-5)


# --- the settle point ---------------------------------------------------------------------


def test_settle_point_is_the_exact_speed_deviation():
    """20 kn due North at 45 deg: tan(delta) = V cos K / (R u cos(phi) + V sin K), 1.794 deg,
    with or without the damper."""
    e = EARTH
    for model in (TwoRotorHeadingModel(TUNED, None), TwoRotorHeadingModel(TUNED, DAMPER)):
        value = model.settle_point_rad(PHI45, KN20, 0.0)
        assert math.degrees(value) == pytest.approx(1.794, abs=5e-4)
        K = 0.3
        exact = math.atan(
            KN20 * math.cos(K) / (e.equatorial_speed_m_s * math.cos(PHI45) + KN20 * math.sin(K))
        )
        assert model.settle_point_rad(PHI45, KN20, K) == pytest.approx(exact, rel=1e-14)
        many = model.settle_point_rad(np.array([PHI45, 60 * DEG]), KN20, 0.0)
        assert many[0] == value


def test_undamped_tuned_compass_settles_on_the_speed_deviation():
    """Started settled, the undamped tuned compass reads the speed deviation throughout."""
    model = TwoRotorHeadingModel(TUNED, None, track_latitude=False)
    run = model.simulate_heading(Maneuver.constant(PHI45, KN20, 0.0), duration_s=7200.0)
    np.testing.assert_array_equal(run.heading_error_rad, model.settle_point_rad(PHI45, KN20, 0.0))


def test_damped_compass_settles_on_the_speed_deviation():
    """The damper adds no steady error: started settled, the damped tuned compass stays on the
    speed deviation (to 1e-12 rad over 6 h); from 2 deg it returns to it, but for the rotors'
    barely damped swing (here 3e-4 deg after 12 h)."""
    model = TwoRotorHeadingModel(TUNED, DAMPER, track_latitude=False)
    motion = Maneuver.constant(PHI45, KN20, 0.0)
    settle = model.settle_point_rad(PHI45, KN20, 0.0)
    run = model.simulate_heading(motion, duration_s=6 * 3600, sample_s=600.0)
    assert np.max(np.abs(run.heading_error_rad - settle)) < 1e-12
    run = model.simulate_heading(motion, duration_s=12 * 3600, initial_error_rad=2 * DEG)
    assert np.max(np.abs(run.heading_error_rad[-60:] - settle)) < 5e-4 * DEG


def test_settled_deviation_closed_form():
    """A x + b = 0 on a straight course: alpha = gamma = 0, beta0 = eps (Omega V/g) /
    (1 - eps - Omega^2/p^2), eta0 = beta0 + Omega V/g, 2B sin(eps0) delta0 = -Omega beta0 Pl/p^2."""
    x = settled_deviation(PAPER, DAMPER, PHI45, KN20, 0.0)
    e = EARTH
    motion = Maneuver.constant(PHI45, KN20, 0.0)
    c = damped_two_rotor_coefficients(PAPER, DAMPER, motion)
    Omega = float(c.base.darboux_rate_rad_s(0.0))
    V = float(c.base.absolute_speed_m_s(0.0))
    p2 = float(c.base.p2(0.0))
    eps = DAMPER.moment_ratio
    drive = Omega * V / e.gravity_m_s2
    beta0 = eps * drive / (1 - eps - Omega**2 / p2)
    sin_eps0 = math.sqrt(float(c.base.sin2_eps0(0.0)))
    delta0 = (
        -Omega * beta0 * PAPER.pendulous_moment_N_m / (p2 * PAPER.spin_momentum_N_m_s * sin_eps0)
    )
    assert abs(x[0]) < 1e-15 and abs(x[2]) < 1e-15
    np.testing.assert_allclose(x[[1, 3, 4]], [beta0, delta0, beta0 + drive], rtol=1e-12)


# --- Floquet on circulations --------------------------------------------------------------


def test_floquet_damped_circulation():
    """Liouville: tr A = -1/tau, so det M = exp(-T/tau); a damped compass on a slow circulation
    (60 deg, 20 kn, 1 h) has every multiplier inside the unit disc (general verdict)."""
    motion = Maneuver.circulation(60 * DEG, KN20, 3600.0)
    system = damped_two_rotor_system(PAPER, DAMPER, motion)
    assert system.dimension == 5 and system.symplectic_form is None and not system.is_reciprocal
    sol = solve_floquet(system)
    M = sol.monodromy.matrix
    assert np.linalg.det(M) / math.exp(-3600.0 / DAMPER.time_constant_s) - 1 == pytest.approx(
        0.0, abs=1e-9
    )
    assert not sol.reciprocal
    assert np.max(np.abs(sol.multipliers)) < 1 - 1e-4
    assert sol.general_verdict == FloquetVerdict.ASYMPTOTICALLY_STABLE.code
    assert sol.verdict_labels() == "stable"
    # the undamped compass there is neutral: all four multipliers on the circle
    undamped = solve_floquet(two_rotor_system(PAPER, motion, "full"))
    np.testing.assert_allclose(np.abs(undamped.multipliers), 1.0, atol=1e-8)


def test_floquet_forms_and_batches():
    """The simplified form (4.5) takes the exact Fourier coefficients of A(t), padded with the
    damper's constant rows: the Taylor path agrees with the Runge-Kutta engine; a batch of
    ratios is one call."""
    motion = Maneuver.circulation(80 * DEG, 30 * KNOT_M_S, 240.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TuningWarning)
        system = damped_two_rotor_system(TUNED, DAMPER, motion, "simplified")
        taylor = solve_floquet(system, method="taylor").monodromy.matrix
        rk = solve_floquet(system, method="dopri5").monodromy.matrix
        np.testing.assert_allclose(taylor, rk, atol=1e-8)
        batch = damped_two_rotor_system(
            TUNED, OilDamper(DAMPER.time_constant_s, np.array([0.0, 0.3, 0.6])), motion, "exact"
        )
        sol = solve_floquet(batch)
    assert sol.multipliers.shape == (3, 5)
    np.testing.assert_allclose(
        np.linalg.det(sol.monodromy.matrix), math.exp(-240.0 / DAMPER.time_constant_s), rtol=1e-9
    )


# --- the defaults and the parameters ------------------------------------------------------


def test_default_damper_design():
    """tau = 1/nu; q/Pl = 0.6 is the least ratio whose swing envelope takes 30 deg to
    0.35 deg in 5 h (one hour of readings before the 6 h of imo-a424's settling clause),
    rounded up to one decimal."""
    assert DAMPER.time_constant_s == pytest.approx(1 / NU, rel=1e-15)
    target = math.log(30 / 0.35) / (5 * 3600)

    def excess(ratio):
        return -schuler_damper_roots(OilDamper(moment_ratio=ratio))[0].real - target

    least = brentq(excess, 0.1, 0.9, xtol=1e-12)
    assert math.ceil(least * 10) / 10 == DAMPER.moment_ratio
    # the damping factor fixes the ratio, and back
    damper = OilDamper.for_damping_factor(3.0)
    root = schuler_damper_roots(damper)[0]
    assert math.exp(-2 * math.pi * root.real / root.imag) == pytest.approx(3.0, rel=1e-10)


def test_spaces_and_the_heading_contract():
    model = TwoRotorHeadingModel.default()
    assert isinstance(model, HeadingModel)
    assert model.name == "two-rotor"
    assert DAMPER_SPACE.names == ("damper-time-constant", "damper-ratio")
    assert TWO_ROTOR_HEADING_SPACE.names == ("Pl", "s", "2B", "damper-time-constant",
                                             "damper-ratio")  # fmt: skip
    assert model == TwoRotorHeadingModel()
    off = TwoRotorHeadingModel.from_point(damper="off", **{"damper-ratio": 0.2})
    assert off.damper is None
    point = TwoRotorHeadingModel.from_point(**{"damper-time-constant": 1200.0})
    assert point.damper == OilDamper(1200.0, 0.6)
    run = model.simulate_heading(
        Maneuver.constant(PHI45, KN20, 0.3), duration_s=1500.0, initial_error_rad=DEG,
        sample_s=60.0,
    )  # fmt: skip
    assert isinstance(run, HeadingRun)
    np.testing.assert_allclose(run.t_s, np.linspace(0.0, 1500.0, 26))  # 25 steps of 60 s
    assert run.heading_error_rad[0] == pytest.approx(model.settle_point_rad(PHI45, KN20, 0.3) + DEG)
    assert np.all(np.isfinite(run.heading_error_rad))
    assert set(run.extra) == {"speed_deviation", "azimuth_deviation", "tilt", "oil_level"}


def test_bad_input():
    with pytest.raises(InputError, match="damper-time-constant"):
        OilDamper(-60.0)
    with pytest.raises(InputError, match="damper-ratio"):
        OilDamper(moment_ratio=1.0)
    with pytest.raises(InputError, match="damper-ratio"):
        OilDamper(moment_ratio=float("nan"))
    model = TwoRotorHeadingModel.default()
    with pytest.raises(InputError, match="latitude") as info:
        model.settle_point_rad(math.pi / 2, KN20, 0.0)
    assert "90 deg" in str(info.value)
    with pytest.raises(InputError, match="latitude"):
        straight_course_swing(PAPER, DAMPER, math.pi / 2)
    with pytest.raises(InputError, match="latitude"):
        model.simulate_heading(Maneuver.constant(0.0, KN20, 0.0), duration_s=600.0)
    with pytest.raises(InputError, match="ship speed"):
        model.settle_point_rad(PHI45, 500.0, math.pi / 2)
    with pytest.raises(InputError, match="initial-error"):
        model.simulate_heading(Maneuver.constant(PHI45, KN20, 0.0), duration_s=600.0,
                               initial_error_rad=2.0)  # fmt: skip
    with pytest.raises(InputError, match="damper"):
        TwoRotorHeadingModel.from_point(damper="maybe")
    with pytest.raises(InputError, match="manoeuvre"):
        damped_two_rotor_system(
            PAPER, DAMPER, Maneuver.sequence(PHI45, KN20, 0.0, [Leg.straight(60.0)])
        )
    with pytest.raises(InputError, match="damping factor"):
        OilDamper.for_damping_factor(0.5)


# --- under rolling: the batched fixed-step integration -------------------------------------


def _rolling_voyage():
    """20 kn on 030 deg, a turn to port and straight again (two corners), rolling and
    pitching as in the settling clauses of the built-in standards."""
    legs = [Leg.straight(120.0), Leg.turn(-30 * DEG, 60.0), Leg.straight(220.0)]
    base = Maneuver.sequence(PHI45, KN20, 30 * DEG, legs)
    return base.with_oscillations(
        rolling=Oscillation(5 * DEG, 15.0), pitching=Oscillation(5 * DEG, 6.0, 0.4),
        lever_arm_m=2.27,
    )  # fmt: skip


def test_rolling_run_is_the_adaptive_dop853_to_its_tolerance(monkeypatch):
    model = TwoRotorHeadingModel.default()
    motion = _rolling_voyage()
    kwargs = {"duration_s": 400.0, "initial_error_rad": 5 * DEG, "sample_s": 10.0}
    batched = model.simulate_heading(motion, **kwargs)
    # no oscillation seen: the adaptive solve_ivp (still capped at 1/8 of 6 s)
    monkeypatch.setattr(heading_model, "shortest_oscillation_s", lambda maneuver: math.inf)
    adaptive = model.simulate_heading(motion, **kwargs)
    for name in ("azimuth_deviation", "tilt", "oil_level"):
        # the forced swings of tilt and oil are ~1e-2 and ~1e-3 rad, the azimuth 5 deg
        np.testing.assert_allclose(batched.extra[name][1], adaptive.extra[name][1],
                                   rtol=0, atol=1e-11)  # fmt: skip
    np.testing.assert_array_equal(batched.extra["speed_deviation"][1],
                                  adaptive.extra["speed_deviation"][1])  # fmt: skip


def _affine_run(max_step, rtol=1e-10, atol=1e-12, duration_s=400.0, n_out=41):
    motion = _rolling_voyage()
    coef = damped_two_rotor_coefficients(PAPER, DAMPER, motion, "full", track_latitude=True)
    x0 = np.array([0.1, 1e-3, 0.0, 0.0, 2e-3])
    t_out = np.linspace(0.0, duration_s, n_out)
    corners = leg_corners(motion, duration_s)
    return heading_module.integrate_affine(
        coef.matrix, coef.forcing, x0, t_out, corners, max_step, rtol=rtol, atol=atol,
        what="test compass",
    )  # fmt: skip


def test_failed_error_tests_halve_the_steps():
    capped = _affine_run(0.75)
    # steps of 10 s fail the error test under a 6 s pitch: halved until they pass
    coarse = _affine_run(10.0)
    np.testing.assert_allclose(coarse, capped, rtol=0, atol=1e-10)
    # one output interval of 533 steps, split into pieces of at most 256 (and at the corners)
    np.testing.assert_allclose(_affine_run(0.75, n_out=2)[-1], capped[-1], rtol=0, atol=1e-10)
    with pytest.raises(NumericalError, match="did not meet rtol"):
        _affine_run(1.0, rtol=1e-300, atol=1e-300, duration_s=4.0)


def test_coefficients_on_arrays_of_times_are_those_of_each_time():
    motion = _rolling_voyage()
    coef = damped_two_rotor_coefficients(PAPER, DAMPER, motion, "full", track_latitude=True)
    t = np.array([0.0, 3.3, 120.0, 150.7, 399.9])
    one_by_one = np.stack([coef.matrix(float(s)) for s in t])
    np.testing.assert_array_equal(coef.matrix(t), one_by_one)
    np.testing.assert_array_equal(coef.forcing(t), np.stack([coef.forcing(float(s)) for s in t]))
    # the last batch is remembered by value: an array changed in place is evaluated anew
    t += 1.0
    np.testing.assert_array_equal(coef.matrix(t), np.stack([coef.matrix(float(s)) for s in t]))
    *kinematics, latitude = motion.kinematics_and_latitude(t)
    np.testing.assert_array_equal(np.stack(kinematics), np.stack(motion.kinematics(t)))
    np.testing.assert_array_equal(latitude, motion.latitude_rad(t))

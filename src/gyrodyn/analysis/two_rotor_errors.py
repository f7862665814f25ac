"""The error theory of the two-rotor gyrocompass with its oil damper, each closed form beside
its simulated check.

Sign convention: as :mod:`gyrodyn.analysis.compass_errors`, every error is a heading error,
``compass heading - true heading``, positive when the compass reads high (a westerly error on
northerly courses).

Closed forms (Koshlyakov 1959 and the damper of
:mod:`gyrodyn.models.two_rotor_gyrocompass.damper`)
-------------------------------------------------------------------------------------------
* Speed error: the compass settles on the meridian of the Darboux trihedron of the absolute
  velocity V, which stands off the true meridian by the exact speed deviation::

      tan(delta) = V cos K / (R u cos phi + V sin K),   delta1 = arcsin(V cos K / (R u cos phi))

  (u the Earth's rate, V the ship's speed, K its course; delta1 the first-order form of the
  correction tables; 20 kn due North at 45 deg: 1.794 deg exact). Both from
  :mod:`gyrodyn.analysis.compass_errors`.
* Schuler period ``2 pi sqrt(R/g)`` (84.4 min).
* Natural period, damped period, damping factor and decay rate sigma: the eigenvalues of the
  straight-course equations (1.2) with the damper (D1)-(D4)
  (:func:`~gyrodyn.models.two_rotor_gyrocompass.damper.straight_course_swing`): the swing's
  eigenvalue ``-sigma + i omega_d`` gives ``T_d = 2 pi / omega_d`` and the factor
  ``exp(sigma T_d)``; the undamped 4 x 4 block gives ``T0`` (84.49 min at 45 deg, above the
  Schuler period by the coupling with the azimuth rate Omega of the trihedron).
* Damping error: none. The oil's steady moment is held by a steady tilt,
  ``alpha0 = gamma0 = 0`` (:func:`~gyrodyn.models.two_rotor_gyrocompass.damper.settled_deviation`);
  the value reported is the alpha0 of that linear solve, zero to rounding (it checks the
  derivation, it does not assume it). None without a damper.
* Ballistic deflection: the equilibrium of (1.1) follows every manoeuvre (the compass is
  Schuler-tuned at every latitude), so after a change of speed or course the compass goes
  straight to its new settle point: the throw is the change of the speed error and the
  residual 0 (the first kind; the oil, driven by the accelerations, adds the damper's
  manoeuvre error, which the closed form leaves out).
* Settle time from ``initial_error_rad`` into ``+-band/2``: the modal solution
  ``exp(A t) y0`` of the damped straight-course equations, every mode of it (the swing and
  the oil's own real mode, which raises the swing's amplitude),
  :func:`~gyrodyn.analysis.compass_errors.linear_settle_time_s`; None (never) without a
  damper.

:func:`two_rotor_errors` evaluates them for a
:class:`~gyrodyn.models.two_rotor_gyrocompass.heading_model.TwoRotorHeadingModel` at an
operating point and measures the same quantities on simulations of it (``simulated``).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from gyrodyn.analysis.compass_errors import (
    CHANGE_DURATION_S,
    ERROR_KEYS,
    INITIAL_ERROR_RAD,
    SETTLE_BAND_RAD,
    change_leg,
    error_record,
    json_deg,
    linear_settle_time_s,
    schuler_period_s,
    speed_error_first_order_rad,
    speed_error_rad,
    swing_from_turning_points,
)
from gyrodyn.errors import InputError
from gyrodyn.models.heading import check_operating_point
from gyrodyn.models.two_rotor_gyrocompass.damper import (
    settled_deviation,
    straight_course_coefficients,
)
from gyrodyn.models.two_rotor_gyrocompass.heading_model import TwoRotorHeadingModel
from gyrodyn.scenarios.ship import Maneuver
from gyrodyn.scenarios.space import MAX_VOYAGE_S

__all__ = ["SCHULER_PROBE_LATITUDES_RAD", "two_rotor_errors"]

#: Latitudes of the runs that measure the Schuler period, 20 and 30 deg: the undamped
#: compass at rest swings at ``nu`` exactly where the trihedron's rate ``Omega = u sin(phi)``
#: vanishes, but it has no equilibrium near the equator (``R u cos(phi) < 2Bg/Pl``, beyond
#: 13 deg for the default compass); its period exceeds the Schuler period by about
#: ``k sin^2(phi)`` (2.1e-4 at 20 deg, 4.6e-4 at 30 deg), so the two periods are extrapolated
#: linearly in ``sin^2(phi)`` to 0 (the curvature leaves 2e-5 of the period).
SCHULER_PROBE_LATITUDES_RAD = (math.radians(20.0), math.radians(30.0))

_PROBE_RAD = math.radians(1.0)  # offset of the runs that measure swings (the equations are
# linear in it: any small value measures the same)
_FIT_PERIODS = 2.5  # length of a measuring run, in swing periods
_SAMPLES = 4000  # samples per measuring run


def two_rotor_errors(
    model: TwoRotorHeadingModel,
    latitude_rad: float,
    speed_m_s: float,
    course_rad: float,
    speed_change: float | None = None,
    course_change: float | None = None,
    simulate: bool = True,
    *,
    initial_error_rad: float = INITIAL_ERROR_RAD,
    settle_band_rad: float = SETTLE_BAND_RAD,
    change_duration_s: float = CHANGE_DURATION_S,
) -> dict:
    """The errors of the two-rotor gyrocompass at an operating point, and their checks.

    Parameters
    ----------
    model : TwoRotorHeadingModel
        The compass, with its damper or without (``damper=None``).
    latitude_rad, speed_m_s, course_rad : float
        The operating point: latitude (rad), ship speed (m/s), course (rad, from North
        towards East).
    speed_change : float, optional
        Change of speed for the ballistic deflection (m/s, signed).
    course_change : float, optional
        Change of course (rad, positive to starboard).
    simulate : bool
        Also measure every quantity on simulations of the model (``simulated``).
    initial_error_rad : float
        Offset of the settling run (rad), default 10 deg.
    settle_band_rad : float
        Width of the settling band (rad), default 0.7 deg (+-0.35 deg).
    change_duration_s : float
        Duration of the speed or course change (s), default 60 s.

    Returns
    -------
    dict
        The keys of :func:`~gyrodyn.analysis.compass_errors.compass_errors`, in deg, min and
        h: ``speed_error_deg`` (exact), ``speed_error_first_order_deg``,
        ``schuler_period_min``, ``natural_period_min``, ``damped_period_min``,
        ``damping_factor``, ``damping_error_deg`` (None without a damper),
        ``ballistic_throw_deg``, ``ballistic_residual_deg`` (None without a change),
        ``settle_time_h`` (None for a compass that never settles), and ``simulated``: the
        same keys measured on simulations (None when ``simulate`` is False).

    Notes
    -----
    Every simulation runs with V and Omega frozen at the operating point (the model's
    ``track_latitude`` off), the premise of the closed forms: a northerly run that tracks its
    latitude lags its drifting settle point (0.005 deg at 20 kn North, 45 deg, damped) and
    changes its swing's amplitude as V changes (0.8 % on the factor). Every swing is measured
    by fitting the history of the heading error of a run from a 1 deg offset, 2.5 swing
    periods long, with the modes that the heading shows::

        c + exp(-sigma t) (a cos(omega t) + b sin(omega t)) + d exp(-k t)

    The oil's own real mode ``d exp(-k t)`` enters the heading with a third of the offset
    (25 min time constant for the default damper): the turning points of the swing alone
    (:func:`~gyrodyn.analysis.compass_errors._swing`, the measurement of the single-rotor
    compass) are then off by 1 % in the period and 7 % in the factor, so they only seed the
    fit (sigma, omega; k from the damper's time constant). The linear parameters are solved
    at each step (variable projection, ``scipy.optimize.least_squares`` on sigma, omega, k);
    without a damper's moment there is no oil mode and no d, k.

    * speed error: the centre c on the run at the operating point minus the one at rest (the
      damped compass); both forms are compared with this one value;
    * natural period: the undamped compass (``without_damper()``) at the operating point;
      Schuler period: the undamped compass at rest at :data:`SCHULER_PROBE_LATITUDES_RAD`,
      extrapolated to ``sin(phi) = 0``;
      damped period and factor: ``2 pi / omega`` and ``exp(2 pi sigma / omega)`` of the model;
    * damping error: the centre at rest (the speed deviation is nil there);
    * ballistic throw: the change of the heading error over the change, started settled;
      residual: its distance at the end from the centre measured on the new course;
    * settle time: the run from ``initial_error_rad``; the last time it leaves the band about
      the measured settle point (linear interpolation between samples).

    Where they part from the closed forms: the oil's real mode and the rotors' fast mode
    (15.8 min, 1e-4 of the offset) in the settling run, which the second-order rule leaves
    out; the damper's manoeuvre error in the throw and its residual.

    Raises
    ------
    InputError
        A model that is not a :class:`TwoRotorHeadingModel`, a latitude beyond 80 deg or
        where the compass has no equilibrium (``R u cos(phi) >= 2Bg/Pl``, within 13 deg of
        the equator for the default compass), a ship too fast before or after the change, a
        speed falling below 0.
    """
    if not isinstance(model, TwoRotorHeadingModel):
        raise InputError("model", f"got {type(model).__name__}", "a TwoRotorHeadingModel")
    earth = model.compass.earth
    check_operating_point(latitude_rad, speed_m_s, course_rad, earth)
    model.settle_point_rad(latitude_rad, speed_m_s, course_rad)  # the compass's speed limit

    delta = speed_error_rad(latitude_rad, speed_m_s, course_rad, earth)
    # oil without moment has an eigenvector with no (x1..x4) part: its energy share is 0/0,
    # and discarded (a real root), so the division's warning says nothing
    with np.errstate(invalid="ignore", divide="ignore"):
        swing = model.swing(latitude_rad, speed_m_s, course_rad)
    t_natural = float(swing.natural_period_s)
    damped = model.damper is not None and float(model.damper.moment_ratio) != 0.0
    if damped:
        t_damped = float(swing.damped_period_s)
        factor = float(swing.damping_factor)
        c = straight_course_coefficients(model.compass, model.damper, latitude_rad,
                                         speed_m_s, course_rad)  # fmt: skip
        scale = c.state_scaling(0.0)
        y0 = np.zeros(scale.shape)
        y0[0] = initial_error_rad * scale[0]  # alpha(0) off the settled state
        weights = np.zeros(scale.shape)
        weights[0] = 1.0 / scale[0]
        t_settle = linear_settle_time_s(c.matrix(0.0), y0, weights, settle_band_rad)
    else:  # the 4 x 4 block's swing: neutral, the factor 1, never settles
        t_damped, factor, t_settle = t_natural, 1.0, math.inf
    damping_error = None
    if model.damper is not None:
        alpha0 = settled_deviation(model.compass, model.damper, latitude_rad, speed_m_s,
                                   course_rad)[0]  # fmt: skip
        damping_error = float(alpha0)
    change = change_leg(speed_m_s, course_rad, speed_change, course_change, change_duration_s)
    throw = residual = None
    if change is not None:
        new_speed, new_course, _ = change
        check_operating_point(latitude_rad, new_speed, new_course, earth, "speed-change")
        model.settle_point_rad(latitude_rad, new_speed, new_course)
        throw = speed_error_rad(latitude_rad, new_speed, new_course, earth) - delta
        residual = 0.0  # Schuler-tuned: straight to the new settle point
    out = error_record(
        speed_error_rad=delta,
        speed_error_first_order_rad=speed_error_first_order_rad(
            latitude_rad, speed_m_s, course_rad, earth
        ),
        schuler_period_s=schuler_period_s(earth),
        natural_period_s=t_natural,
        damped_period_s=t_damped,
        damping_factor=factor,
        damping_error_rad=damping_error,
        ballistic_throw_rad=throw,
        ballistic_residual_rad=residual,
        settle_time_s=t_settle,
    )
    out["simulated"] = None
    if simulate:
        out["simulated"] = _simulated(
            model, latitude_rad, speed_m_s, course_rad, change, t_natural, t_damped, t_settle,
            initial_error_rad, settle_band_rad,
        )  # fmt: skip
    return out


# ------------------------------------------------------------------------ measurements
def _run(model, latitude_rad, speed_m_s, course_rad, offset_rad, duration_s, n):
    """A straight run from the operating point (the model's coefficients frozen there)."""
    maneuver = Maneuver.constant(latitude_rad, speed_m_s, course_rad, model.compass.earth)
    return model.simulate_heading(
        maneuver, duration_s=duration_s, initial_error_rad=offset_rad, sample_s=duration_s / n
    )


def _fit(t: NDArray, x: NDArray, period_s: float, oil_rate: float | None):
    """(centre, damped period, damping factor) of the fit in :func:`two_rotor_errors`'
    notes, or None where the swing does not show."""
    from scipy.optimize import least_squares

    def basis(p):
        sigma, omega = p[0], p[1]
        decay = np.exp(-sigma * t)
        cols = [np.ones_like(t), decay * np.cos(omega * t), decay * np.sin(omega * t)]
        if oil_rate is not None:
            cols.append(np.exp(-p[2] * t))
        return np.stack(cols, axis=1)

    def residual(p):
        B = basis(p)
        coef = np.linalg.lstsq(B, x, rcond=None)[0]
        return B @ coef - x

    # seeds: the turning points (geometric swing), the oil's rate from its time constant
    seed = swing_from_turning_points(t, x, 0.25 * period_s)
    t_d, f = (seed[1], seed[2]) if seed is not None else (period_s, 1.0)
    omega = 2 * math.pi / t_d
    p0 = [max(math.log(max(f, 1.0)) / t_d, 0.0), omega]
    if oil_rate is not None:
        p0.append(oil_rate)
    scale = [omega] * len(p0)
    lower = [-omega, 0.5 * omega] + ([0.0] if oil_rate is not None else [])
    upper = [omega, 2.0 * omega] + ([10 * omega + oil_rate] if oil_rate is not None else [])
    p0 = np.clip(p0, lower, upper)
    fit = least_squares(residual, p0, x_scale=scale, bounds=(lower, upper), xtol=1e-13,
                        ftol=1e-13, gtol=1e-13)  # fmt: skip
    if not fit.success:
        return None
    coef = np.linalg.lstsq(basis(fit.x), x, rcond=None)[0]
    sigma, omega = float(fit.x[0]), float(fit.x[1])
    if math.hypot(coef[1], coef[2]) == 0:
        return None
    return float(coef[0]), 2 * math.pi / omega, math.exp(2 * math.pi * sigma / omega)


def _measure(model, latitude_rad, speed_m_s, course_rad, period_s):
    """(centre, damped period, damping factor) of the swing from the probe offset, or None."""
    duration = _FIT_PERIODS * period_s
    run = _run(model, latitude_rad, speed_m_s, course_rad, _PROBE_RAD, duration, _SAMPLES)
    damper = model.damper
    oil = None
    if damper is not None and float(damper.moment_ratio) != 0.0:
        oil = 1.0 / float(damper.time_constant_s)
    return _fit(run.t_s, run.heading_error_rad, period_s, oil)


def _simulated(model, latitude_rad, speed_m_s, course_rad, change, t_natural, t_damped,
               t_settle, initial_error_rad, band_rad) -> dict:  # fmt: skip
    earth = model.compass.earth
    out: dict = dict.fromkeys(ERROR_KEYS)
    # the closed forms hold at constant coefficients: freeze V and Omega at the operating
    # point (a northerly run that tracks its latitude lags its drifting settle point)
    model = replace(model, track_latitude=False)

    moving = _measure(model, latitude_rad, speed_m_s, course_rad, t_damped)
    at_rest = moving if speed_m_s == 0 else _measure(model, latitude_rad, 0.0, course_rad,
                                                     t_damped)  # fmt: skip
    if moving and at_rest:
        out["speed_error_deg"] = out["speed_error_first_order_deg"] = json_deg(
            moving[0] - at_rest[0]
        )
    if moving:
        out["damped_period_min"] = moving[1] / 60
        out["damping_factor"] = moving[2]
    if at_rest and model.damper is not None:
        out["damping_error_deg"] = json_deg(at_rest[0])
    twin = model.without_damper()
    natural = _measure(twin, latitude_rad, speed_m_s, course_rad, t_natural)
    out["natural_period_min"] = natural[1] / 60 if natural else None
    probes = [_measure(twin, phi, 0.0, 0.0, schuler_period_s(earth))
              for phi in SCHULER_PROBE_LATITUDES_RAD]  # fmt: skip
    if all(probes):
        (s1, s2), (t1, t2) = np.sin(SCHULER_PROBE_LATITUDES_RAD) ** 2, (p[1] for p in probes)
        out["schuler_period_min"] = float(t1 - s1 * (t2 - t1) / (s2 - s1)) / 60
    if moving and math.isfinite(t_settle):
        out["settle_time_h"] = _measured_settle(
            model, latitude_rad, speed_m_s, course_rad, moving[0], t_settle, t_damped,
            initial_error_rad, band_rad,
        )  # fmt: skip
    if change is not None:
        out["ballistic_throw_deg"], out["ballistic_residual_deg"] = _measured_ballistic(
            model, latitude_rad, speed_m_s, course_rad, change, t_damped
        )
    return out


def _measured_settle(model, latitude_rad, speed_m_s, course_rad, settle, t_settle, period,
                     initial_error_rad, band_rad) -> float | None:  # fmt: skip
    duration = 1.5 * t_settle + period
    if duration > MAX_VOYAGE_S:
        return None  # a settling slower than any voyage: not measured
    run = _run(model, latitude_rad, speed_m_s, course_rad, initial_error_rad, duration,
               2 * _SAMPLES)  # fmt: skip
    x = run.heading_error_rad - settle
    half = 0.5 * band_rad
    outside = np.nonzero(np.abs(x) > half)[0]
    if outside.size == 0:
        return 0.0
    k = int(outside[-1])
    if k == x.size - 1:
        return None  # not settled within the run
    a, b = abs(x[k]) - half, abs(x[k + 1]) - half  # the last exit, between two samples
    return float(run.t_s[k] + (run.t_s[k + 1] - run.t_s[k]) * a / (a - b)) / 3600


def _measured_ballistic(model, latitude_rad, speed_m_s, course_rad, change, period):
    new_speed, new_course, leg = change
    earth = model.compass.earth
    maneuver = Maneuver.sequence(latitude_rad, speed_m_s, course_rad, [leg], earth=earth)
    run = model.simulate_heading(maneuver, duration_s=leg.duration_s, sample_s=leg.duration_s)
    history = run.heading_error_rad
    after = _measure(model, latitude_rad, new_speed, new_course, period)
    throw = float(history[-1] - history[0])
    residual = None if after is None else abs(float(history[-1]) - after[0])
    return json_deg(throw), json_deg(residual)

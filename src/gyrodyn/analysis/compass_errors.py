"""The classical error theory of the pendulous gyrocompass, each closed form beside its
simulated check.

Sign convention: every error is a heading error, ``compass heading - true heading`` (the
contract of :mod:`gyrodyn.models.heading`), positive when the compass reads high. The
classical statement "a northerly course gives a westerly error" is this sign: on a northerly
course the spin axis settles West of the meridian, the card's North lies West of true North,
the compass reads high, and :func:`speed_error_rad` is positive.

Closed forms (generic: each takes the compass's numbers, not a model)
--------------------------------------------------------------------
* Speed (course) error, exact and first-order (the manufacturers' tables)::

      tan(delta) = V cos K / (R Omega cos phi + V sin K),   delta1 = arcsin(V cos K / (R Omega cos phi))

  (20 kn due North at 45 deg: 1.794 deg, exact form).
* Schuler period ``2 pi sqrt(R/g)`` (84.4 min); natural period ``2 pi / omega0`` with
  ``omega0^2 = (M/H) V_abs / R``, at rest ``2 pi sqrt(H / (M Omega cos phi))``; damping ratio
  ``zeta = c (M/H) / (2 omega0)``; damped period ``T0 / sqrt(1 - zeta^2)``; damping factor
  (ratio of successive swings to the same side) ``exp(2 pi zeta / sqrt(1 - zeta^2))``.
* Damping (latitude) error of the single-rotor compass, damped by an azimuth moment ``c``
  times the control moment: ``-c tan(phi)`` (the spin axis East of the meridian in north
  latitudes); the latitude corrector leaves ``-c (tan phi - tan phi_c)`` (reading) or
  ``-c (sin phi - sin phi_c) / cos phi`` (torque); the speed corrector leaves
  ``delta - arcsin(V_c cos K_c / (R Omega cos phi_c))``, nothing when set right and driven by
  the compass's own course ``K_c = K + delta``: ``R Omega cos(phi) sin(delta) =
  V cos(K + delta)`` is the exact form again.
* Ballistic deflection of the first kind after a change of speed or course short against
  the natural period: the throw is ``(omega0/nu)^2`` times the change of the speed error; it
  leaves the compass ``|1 - (omega0/nu)^2|`` times the change off its new settle point, the
  amplitude of the swing that follows (none for a Schuler-tuned compass).
* Settling from an initial offset: the last time the linear damped swing
  ``x0 exp(-sigma t) (cos(omega_d t) + (sigma/omega_d) sin(omega_d t))`` leaves the band.
* Intercardinal rolling: ``(M/H) <f_N f_E> / (g^2 w_x)``, ``<f_N f_E> = (A_f^2 - A_s^2)
  sin(2K) / 4`` for harmonic athwartship (A_s) and fore-and-aft (A_f) accelerations.

The derivations are in :mod:`gyrodyn.models.single_rotor_compass.equations`.

:func:`compass_errors` evaluates them for a compass at an operating point and measures the
same quantities on simulations of the compass (``simulated``); the two are not expected to
agree to the last digit, and where they part is physics the classical theory drops (see the
function).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from gyrodyn.constants.earth import EARTH, Earth
from gyrodyn.errors import InputError
from gyrodyn.models.heading import MAX_LATITUDE_RAD, check_operating_point
from gyrodyn.scenarios.ship import Leg, Maneuver
from gyrodyn.scenarios.space import MAX_ACCELERATION_M_S2, MAX_TURN_RATE_RAD_S, MAX_VOYAGE_S

__all__ = [
    "CHANGE_DURATION_S",
    "ERROR_KEYS",
    "INITIAL_ERROR_RAD",
    "SETTLE_BAND_RAD",
    "ballistic_ratio",
    "ballistic_residual_rad",
    "ballistic_throw_rad",
    "change_leg",
    "compass_errors",
    "damped_period_s",
    "damping_error_rad",
    "damping_factor",
    "damping_ratio",
    "error_record",
    "intercardinal_rolling_components",
    "intercardinal_rolling_error_rad",
    "json_deg",
    "json_float",
    "latitude_corrector_residual_rad",
    "linear_settle_time_s",
    "natural_period_s",
    "oscillation_acceleration_m_s2",
    "schuler_period_s",
    "settle_time_s",
    "speed_corrector_residual_rad",
    "speed_error_first_order_rad",
    "speed_error_rad",
    "swing_from_turning_points",
]

#: Width of the settling band, 0.7 deg: "settled" is three readings 30 min apart within a
#: band of 0.7 deg (ISO/DIS 22090-1, 2000, 3.10, the draft standard for gyro-compasses as
#: transmitting heading devices); the heading must stay within +-0.35 deg of its settle point.
SETTLE_BAND_RAD = math.radians(0.7)
#: Initial offset of the settling run, 10 deg: a start near the meridian, as after a run-up
#: that slews the compass there (the function's choice; no standard fixes it).
INITIAL_ERROR_RAD = math.radians(10.0)
#: Duration of a speed or course change, 60 s: short against the natural period
#: (omega0 tau ~ 0.07), so that the impulsive closed form errs by about (omega0 tau)^2/6 ~ 1e-3.
CHANGE_DURATION_S = 60.0

_PROBE_RAD = math.radians(1.0)  # offset of the runs that measure periods and settle points:
# small, since the swing's period grows with the square of its amplitude (pendulum-like)
_SAMPLES_PER_PERIOD = 2000  # sampling of the measured swings: extrema to ~1e-7 of the period


# ----------------------------------------------------------------------------- closed forms
def speed_error_rad(latitude_rad, speed_m_s, course_rad, earth: Earth = EARTH):
    """Exact speed (course) error, ``arctan(V cos K / (R Omega cos phi + V sin K))`` (rad).

    The direction of the horizontal absolute angular velocity of the level frame, about
    which a settled undamped compass aligns; positive (compass reads high, westerly error)
    on northerly courses. Elementwise.
    """
    v_n = np.asarray(speed_m_s) * np.cos(course_rad)
    east = earth.equatorial_speed_m_s * np.cos(latitude_rad) + np.asarray(speed_m_s) * np.sin(
        course_rad
    )
    out = np.arctan2(v_n, east)
    return float(out) if out.ndim == 0 else out


def speed_error_first_order_rad(latitude_rad, speed_m_s, course_rad, earth: Earth = EARTH):
    """First-order speed error of the correction tables, ``arcsin(V cos K / (R Omega cos
    phi))`` (rad). Elementwise.

    Raises
    ------
    InputError
        Where ``|V cos K| >= R Omega cos(phi)`` (no value).
    """
    check_operating_point(latitude_rad, speed_m_s, course_rad, earth)
    x = (
        np.asarray(speed_m_s)
        * np.cos(course_rad)
        / (earth.equatorial_speed_m_s * np.cos(latitude_rad))
    )
    out = np.arcsin(x)
    return float(out) if out.ndim == 0 else out


def schuler_period_s(earth: Earth = EARTH) -> float:
    """``2 pi sqrt(R/g)`` (s), 84.4 min for the default Earth."""
    return earth.schuler_period_s


def natural_period_s(
    control_rate_per_s: float,
    latitude_rad: float,
    speed_m_s: float = 0.0,
    course_rad: float = 0.0,
    earth: Earth = EARTH,
) -> float:
    """Undamped period ``2 pi / omega0``, ``omega0^2 = (M/H) V_abs / R`` (s).

    ``V_abs = sqrt((R Omega cos phi + V sin K)^2 + (V cos K)^2)`` is the absolute speed of the
    suspension point; at rest ``T0 = 2 pi sqrt(H / (M Omega cos phi))``.

    Parameters
    ----------
    control_rate_per_s : float
        M/H (1/s).
    """
    v_n, v_e = speed_m_s * math.cos(course_rad), speed_m_s * math.sin(course_rad)
    absolute = math.hypot(earth.equatorial_speed_m_s * math.cos(latitude_rad) + v_e, v_n)
    return 2 * math.pi / math.sqrt(control_rate_per_s * absolute / earth.radius_m)


def damping_ratio(control_rate_per_s: float, damping: float, natural_period: float) -> float:
    """``zeta = c (M/H) / (2 omega0)`` for an azimuth damping moment c times the control moment."""
    return damping * control_rate_per_s * natural_period / (4 * math.pi)


def damped_period_s(natural_period: float, zeta: float) -> float:
    """``T0 / sqrt(1 - zeta^2)`` (s); ``inf`` for ``zeta >= 1`` (no swing)."""
    return natural_period / math.sqrt(1 - zeta**2) if zeta < 1 else math.inf


def damping_factor(zeta: float) -> float:
    """Ratio of successive swings to the same side, ``exp(2 pi zeta / sqrt(1 - zeta^2))``;
    ``inf`` for ``zeta >= 1``."""
    return math.exp(2 * math.pi * zeta / math.sqrt(1 - zeta**2)) if zeta < 1 else math.inf


def damping_error_rad(damping: float, latitude_rad):
    """Damping (latitude) error of the single-rotor compass, ``-c tan(phi)`` (rad): the spin
    axis settles East of the meridian in north latitudes (the compass reads low)."""
    return -damping * np.tan(latitude_rad)


def latitude_corrector_residual_rad(
    damping: float,
    latitude_rad,
    corrector_latitude_rad: float,
    kind: Literal["none", "reading", "torque"] = "reading",
):
    """The damping error that a latitude corrector set to phi_c leaves at phi (rad).

    ``none``: ``-c tan(phi)``; ``reading`` (the card shifted by ``c tan(phi_c)``):
    ``-c (tan phi - tan phi_c)``; ``torque`` (``H Omega sin(phi_c)`` about the E-W axis, the
    meridian's rate supplied without tilt): ``-c (sin phi - sin phi_c) / cos phi``.
    """
    if kind == "none":
        return damping_error_rad(damping, latitude_rad)
    if kind == "reading":
        return -damping * (np.tan(latitude_rad) - math.tan(corrector_latitude_rad))
    if kind == "torque":
        return (
            -damping
            * (np.sin(latitude_rad) - math.sin(corrector_latitude_rad))
            / np.cos(latitude_rad)
        )
    raise InputError("latitude-corrector", f"got {kind!r}", "none | reading | torque")


def speed_corrector_residual_rad(
    latitude_rad: float,
    speed_m_s: float,
    course_rad: float,
    corrector_latitude_rad: float,
    corrector_speed_m_s: float,
    earth: Earth = EARTH,
    driven_by: Literal["compass", "true"] = "compass",
) -> float:
    """The speed error that a speed corrector set to (V_c, phi_c) leaves (rad).

    ``delta(V, K, phi) - arcsin(V_c cos K_c / (R Omega cos phi_c))``, K_c the course the
    corrector is driven by: the compass's own, ``K + delta`` (a cosine cam on the compass's
    azimuth), or the true K. Driven by the compass and set to the ship's speed and latitude
    it leaves nothing: ``tan(delta) = V cos K / (R Omega cos phi + V sin K)`` is the same as
    ``R Omega cos(phi) sin(delta) = V cos(K + delta)``, so the first-order form of the tables,
    entered with the compass course, is exact. Driven by the true course it leaves
    ``delta - delta1`` (-0.0009 deg at 20 kn North, 45 deg).
    """
    delta = speed_error_rad(latitude_rad, speed_m_s, course_rad, earth)
    if driven_by not in ("compass", "true"):
        raise InputError("driven_by", f"got {driven_by!r}", "compass | true")
    seen = course_rad + delta if driven_by == "compass" else course_rad
    check_operating_point(corrector_latitude_rad, corrector_speed_m_s, 0.0, earth,
                          "corrector-speed")  # fmt: skip
    correction = math.asin(
        corrector_speed_m_s
        * math.cos(seen)
        / (earth.equatorial_speed_m_s * math.cos(corrector_latitude_rad))
    )
    return delta - correction


def ballistic_ratio(natural_period: float, earth: Earth = EARTH) -> float:
    """``(omega0 / nu)^2 = (T_Schuler / T0)^2``: 1 for a Schuler-tuned compass; for one
    tuned at phi0 and run at rest at phi, ``cos(phi) / cos(phi0)``."""
    return (earth.schuler_period_s / natural_period) ** 2


def ballistic_throw_rad(speed_error_change_rad: float, ratio: float) -> float:
    """Throw of the first kind after a change short against T0 (rad): ``(omega0/nu)^2``
    times the change of the speed error (same sign: a Schuler-tuned compass goes straight to
    its new settle point)."""
    return ratio * speed_error_change_rad


def ballistic_residual_rad(speed_error_change_rad: float, ratio: float) -> float:
    """The distance from the new settle point that the change leaves, ``|1 - (omega0/nu)^2|``
    times the change of the speed error (rad): the amplitude of the swing that follows (of an
    undamped compass; damping then decays it)."""
    return abs(1 - ratio) * abs(speed_error_change_rad)


def settle_time_s(
    natural_frequency_rad_s: float,
    zeta: float,
    initial_error_rad: float = INITIAL_ERROR_RAD,
    band_rad: float = SETTLE_BAND_RAD,
) -> float:
    """Time after which the heading stays within ``+-band/2`` of its settle point (s).

    The linear damped swing from an azimuth offset x0 with the tilt settled (``x'(0) = 0``)
    is ``x0 exp(-sigma t) (cos(omega_d t) + (sigma/omega_d) sin(omega_d t))`` (``sigma =
    zeta omega0``, ``omega_d = omega0 sqrt(1 - zeta^2)``); its turning points ``t_n = n pi /
    omega_d`` have ``|x| = |x0| exp(-sigma t_n)``. The answer is the crossing of the band after
    the last turning point outside it (found to 1e-9 s); for ``zeta >= 1`` the single
    crossing of the monotone decay. ``inf`` for an undamped compass, 0 inside the band.
    """
    from scipy.optimize import brentq

    half = 0.5 * band_rad
    x0 = abs(initial_error_rad)
    w0 = natural_frequency_rad_s
    if x0 <= half:
        return 0.0
    if zeta <= 0:
        return math.inf
    sigma = zeta * w0
    if zeta < 1:
        wd = w0 * math.sqrt(1 - zeta**2)

        def x(t):
            return x0 * math.exp(-sigma * t) * (math.cos(wd * t) + sigma / wd * math.sin(wd * t))

        n = math.floor(math.log(x0 / half) * wd / (sigma * math.pi))
        a, b = n * math.pi / wd, (n + 1) * math.pi / wd
        sign = 1.0 if n % 2 == 0 else -1.0
        return brentq(lambda t: sign * x(t) - half, a, b, xtol=1e-9)
    if zeta == 1:

        def x(t):
            return x0 * (1 + sigma * t) * math.exp(-sigma * t)

    else:
        root = math.sqrt(zeta**2 - 1)
        r1, r2 = -w0 * (zeta - root), -w0 * (zeta + root)  # slow, fast

        def x(t):
            return x0 * (r2 * math.exp(r1 * t) - r1 * math.exp(r2 * t)) / (r2 - r1)

    hi = 1.0 / w0
    while x(hi) > half:
        hi *= 2
    return brentq(lambda t: x(t) - half, 0.0, hi, xtol=1e-9)


def linear_settle_time_s(
    A: NDArray, y0: NDArray, weights: NDArray, band_rad: float = SETTLE_BAND_RAD
) -> float:
    """Time after which ``h(t) = w . exp(A t) y0`` stays within ``+-band/2`` (s): the settling
    of a linear compass, every mode of it (a damper's own slow modes too), in closed form.

    With the eigen-decomposition ``A = V diag(lambda) V^-1`` and ``c = V^-1 y0``,
    ``h(t) = Re sum_i (w . V_i) c_i exp(lambda_i t)`` and ``|h(t)| <= E(t) = sum_i |w . V_i
    c_i| exp(Re lambda_i t)``: the last exit from the band lies before ``E(t) = band/2``. It
    is found on a grid of a fortieth of the fastest oscillation's period and refined by
    Brent's method to 1e-9 s. ``inf`` if a mode does not decay, 0 inside the band.

    Parameters
    ----------
    A : ndarray, shape (m, m)
        The constant system matrix (1/s), diagonalizable (a critically damped mode, a double
        eigenvalue, needs the second-order rule :func:`settle_time_s`).
    y0 : ndarray, shape (m,)
        The initial deviation from the settled state.
    weights : ndarray, shape (m,)
        The heading error's deviation as ``w . y``.
    """
    from scipy.optimize import brentq

    half = 0.5 * band_rad
    lam, V = np.linalg.eig(np.asarray(A, dtype=float))
    amp = (np.asarray(weights, dtype=float) @ V) * np.linalg.solve(V, np.asarray(y0, float))
    keep = np.abs(amp) > 1e-15 * max(np.max(np.abs(amp)), 1e-300)
    lam, amp = lam[keep], amp[keep]

    def h(t):
        return float(np.real(np.sum(amp * np.exp(lam * t))))

    if abs(h(0.0)) <= half and np.sum(np.abs(amp)) <= half:
        return 0.0
    if np.any(lam.real >= 0):
        return math.inf

    def envelope(t):
        return float(np.sum(np.abs(amp) * np.exp(lam.real * t))) - half

    t_env = 1.0
    while envelope(t_env) > 0:
        t_env *= 2.0
    t_env = brentq(envelope, 0.0, t_env, xtol=1e-6)
    fastest = np.max(np.abs(lam.imag)) if np.any(lam.imag != 0) else np.max(np.abs(lam.real))
    n = int(min(max(40 * t_env * fastest / (2 * np.pi), 200), 2_000_000))
    t = np.linspace(0.0, t_env, n + 1)
    x = np.real(np.exp(np.outer(t, lam)) @ amp)
    outside = np.nonzero(np.abs(x) > half)[0]
    if outside.size == 0:
        return 0.0
    k = int(outside[-1])
    if k == n:
        return float(t_env)
    sign = 1.0 if x[k] > 0 else -1.0
    return brentq(lambda s: sign * h(s) - half, t[k], t[k + 1], xtol=1e-9)


def oscillation_acceleration_m_s2(amplitude_rad: float, period_s: float, lever_arm_m: float):
    """Amplitude of the suspension point's acceleration, ``h theta0 (2 pi / T)^2`` (m/s^2),
    for a harmonic roll or pitch of amplitude theta0 and period T, the point h above the
    centre of rotation (:class:`gyrodyn.scenarios.ship.ShipOscillation`)."""
    return lever_arm_m * amplitude_rad * (2 * math.pi / period_s) ** 2


def intercardinal_rolling_error_rad(
    control_rate_per_s: float,
    latitude_rad: float,
    course_rad: float,
    athwartship_m_s2: float,
    fore_aft_m_s2: float = 0.0,
    speed_m_s: float = 0.0,
    earth: Earth = EARTH,
) -> float:
    """Steady (rectified) error of harmonic rolling and pitching (rad).

    ``(M/H) <f_N f_E> / (g^2 w_x)``, ``w_x = Omega cos(phi) + V sin(K)/R``, with
    ``<f_N f_E> = (A_f^2 - A_s^2) sin(2K) / 4`` for athwartship and fore-and-aft
    accelerations of amplitudes A_s, A_f at different periods (uncorrelated): the element,
    swung about its spin axis by the East-West acceleration, turns part of the control
    moment of the North-South one into a moment about the vertical. Zero on cardinal
    courses; for rolling alone negative (compass reads low) on NE and SW courses.

    Parameters
    ----------
    control_rate_per_s : float
        M/H (1/s).
    course_rad : float
        The ship's course from the spin axis, i.e. its compass course ``K + e`` (the
        components are along and across the spin axis); with the true course the result is
        off by the relative ``2 e cot(2K)`` (``2 e^2`` on intercardinal courses).
    athwartship_m_s2, fore_aft_m_s2 : float
        Acceleration amplitudes (m/s^2), :func:`oscillation_acceleration_m_s2`.
    """
    mean = (fore_aft_m_s2**2 - athwartship_m_s2**2) * math.sin(2 * course_rad) / 4
    w_x = earth.rate_rad_s * math.cos(latitude_rad) + speed_m_s * math.sin(course_rad) / (
        earth.radius_m
    )
    return control_rate_per_s * mean / (earth.gravity_m_s2**2 * w_x)


# ------------------------------------------------------------------------ measurements
def intercardinal_rolling_components(
    model,
    latitude_rad: float,
    rolling,
    lever_arm_m: float,
    *,
    course_rad: float = math.pi / 4,
    duration_s: float = 8 * 3600.0,
    average_s: float = 7200.0,
) -> dict[str, float]:
    """The steady rolling error of any heading model, split by its course dependence.

    Two runs under harmonic rolling at rest, on the course K and on 180 deg - K, each less
    its run without rolling, averaged over the last ``average_s`` (whole roll periods by
    far): ``e(K) = a sin K + b sin 2K`` gives the quadrantal (intercardinal) part
    ``b = (e(K) - e(180 - K)) / (2 sin 2K)`` and the part ``a`` that follows sin K (both
    courses see it alike). For the single-rotor compass ``b`` is
    :func:`intercardinal_rolling_error_rad` (the rectified product of the accelerations on
    the pendulous element); it measures how far a design suppresses that error.

    Parameters
    ----------
    model
        A heading model (:mod:`gyrodyn.models.heading`): ``simulate_heading``.
    latitude_rad : float
    rolling : Oscillation
        The roll (:class:`gyrodyn.scenarios.ship.Oscillation`), phase as given.
    lever_arm_m : float
        Height of the suspension point above the roll axis (m).
    course_rad : float
        K, not a cardinal course (default 45 deg).

    Returns
    -------
    dict
        ``quadrantal_rad`` (b), ``sin_course_rad`` (a), ``course_rad``, ``error_rad``
        (e(K), e(180 - K)).
    """
    s2 = math.sin(2 * course_rad)
    if abs(s2) < 0.1:
        raise InputError("course", f"{math.degrees(course_rad):.6g} deg", "an intercardinal "
                         "course (|sin 2K| >= 0.1): on cardinal courses the parts coincide")  # fmt: skip
    if not 0 < average_s < duration_s:
        raise InputError("average", f"{average_s!r} s", "0 < average < duration")
    errors = []
    for K in (course_rad, math.pi - course_rad):
        base = Maneuver.constant(latitude_rad, 0.0, K)
        rolled = base.with_oscillations(rolling=rolling, lever_arm_m=lever_arm_m)
        run = model.simulate_heading(rolled, duration_s=duration_s, sample_s=60.0)
        still = model.simulate_heading(base, duration_s=duration_s, sample_s=60.0)
        last = run.t_s >= duration_s - average_s
        errors.append(float(np.mean(run.heading_error_rad[last] - still.heading_error_rad[last])))
    e1, e2 = errors
    return {
        "quadrantal_rad": (e1 - e2) / (2 * s2),
        "sin_course_rad": (e1 + e2) / (2 * math.sin(course_rad)),
        "course_rad": course_rad,
        "error_rad": (e1, e2),
    }


def _extrema(t: NDArray, x: NDArray, skip_s: float = 0.0) -> list[tuple[float, float, float]]:
    """Turning points ``(time, value, second derivative)`` of a sampled swing after
    ``skip_s``, each from the parabola through its sample and the two neighbours."""
    d = np.diff(x)
    out = []
    for k in np.nonzero(np.sign(d[1:]) * np.sign(d[:-1]) < 0)[0] + 1:
        if t[k] < skip_s:
            continue
        y0, y1, y2 = x[k - 1], x[k], x[k + 1]
        curv = y0 - 2 * y1 + y2
        shift = 0.5 * (y0 - y2) / curv if curv != 0 else 0.0
        h = t[k + 1] - t[k]
        out.append(
            (float(t[k] + shift * h), float(y1 - 0.25 * (y0 - y2) * shift), float(curv / h**2))
        )
    return out


def swing_from_turning_points(
    t: NDArray, x: NDArray, skip_s: float
) -> tuple[float, float, float] | None:
    """Centre, period and damping factor of a measured swing, or None.

    From its first four turning points after ``skip_s`` (past the start, itself nearly a
    turning point), modelled as ``e_k = c + r (t_k - t_2) + (-1)^k A q^k``: a geometric
    (linear, damped) swing about a settle point that drifts with the latitude of the run.
    The differences ``D_k = e_{k+1} - e_k`` remove c and r: ``q = (D3 - D2) / (D1 - D2)``,
    the damping factor (same side) ``1/q^2``, the centre at ``t_2``
    ``c = e_2 - q (D1 - D2) / (1 + q)^2``; the period ``t3 - t1`` (centred on ``t_2``, where
    the run passes the operating latitude: the period changes along a northerly run), each
    turning point moved by ``r / e''`` to where the swing itself turns.
    """
    ext = _extrema(t, x, skip_s)
    if len(ext) < 4:
        return None
    (t1, e1, k1), (_, e2, _), (t3, e3, k3), (t4, e4, _) = ext[:4]
    d1, d2, d3 = e2 - e1, e3 - e2, e4 - e3
    if d1 == d2 or k1 == 0 or k3 == 0:
        return None
    q = (d3 - d2) / (d1 - d2)
    if not q > 0:
        return None
    centre = e2 - q * (d1 - d2) / (1 + q) ** 2
    drift = (d1 - (d1 - d2) / (1 + q)) / ((t4 - t1) / 3)
    return centre, (t3 + drift / k3) - (t1 + drift / k1), 1 / q**2


def _steady(model, latitude_rad, speed_m_s, course_rad, offset_rad, duration_s, center_s):
    """A straight run whose latitude passes the operating one at ``center_s``."""
    earth = model.earth
    start = latitude_rad - speed_m_s * math.cos(course_rad) * center_s / earth.radius_m
    maneuver = Maneuver.constant(start, speed_m_s, course_rad, earth)
    sample = duration_s / (2.5 * _SAMPLES_PER_PERIOD)
    return model.simulate_heading(
        maneuver, duration_s=duration_s, initial_error_rad=offset_rad, sample_s=sample
    )


def _measure_swing(model, latitude_rad, speed_m_s, course_rad, period_s):
    """(centre, period, factor) of the swing from the probe offset, or None."""
    run = _steady(model, latitude_rad, speed_m_s, course_rad, _PROBE_RAD, 2.5 * period_s, period_s)
    history = run.extra["uncorrected_heading_error"][1]
    return swing_from_turning_points(run.t_s, history, 0.25 * period_s)


def json_deg(x: float | None) -> float | None:
    """Radians -> degrees for JSON: None where not finite."""
    return None if x is None or not math.isfinite(x) else math.degrees(x) + 0.0  # no -0.0


def json_float(x: float | None) -> float | None:
    """A float for JSON: None where not finite."""
    return None if x is None or not math.isfinite(x) else float(x)


ERROR_KEYS = (
    "speed_error_deg",
    "speed_error_first_order_deg",
    "schuler_period_min",
    "natural_period_min",
    "damped_period_min",
    "damping_factor",
    "damping_error_deg",
    "ballistic_throw_deg",
    "ballistic_residual_deg",
    "settle_time_h",
)


def _check_model(model) -> None:
    needed = ("control_rate_per_s", "damping", "design_latitude_rad", "latitude_corrector",
              "corrector_latitude_rad", "earth", "without_damping", "simulate_heading",
              "settle_point_rad")  # fmt: skip
    missing = [name for name in needed if not hasattr(model, name)]
    if missing:
        raise InputError(
            "model",
            f"{type(model).__name__} lacks {', '.join(missing)}",
            "a pendulous compass damped in azimuth (e.g. SingleRotorCompass)",
        )


def compass_errors(
    model,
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
    """The classical errors of a pendulous compass at an operating point, and their checks.

    Parameters
    ----------
    model
        A pendulous compass damped in azimuth: a heading model (the contract of
        :mod:`gyrodyn.models.heading`) with ``control_rate_per_s`` (M/H, 1/s), ``damping``
        (c), ``design_latitude_rad``, ``latitude_corrector``, ``corrector_latitude_rad``,
        ``earth`` and ``without_damping()``, e.g.
        :class:`gyrodyn.models.single_rotor_compass.SingleRotorCompass`.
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
        In engineering units (deg, min, h; None where a quantity does not apply or was not
        reached): ``speed_error_deg`` (exact form), ``speed_error_first_order_deg``,
        ``schuler_period_min``, ``natural_period_min``, ``damped_period_min``,
        ``damping_factor``, ``damping_error_deg`` (at rest, after the latitude corrector),
        ``ballistic_throw_deg``, ``ballistic_residual_deg`` (None without a change),
        ``settle_time_h`` (None for a compass that never settles), and ``simulated``: the
        same keys measured on simulations (None when ``simulate`` is False).

    Notes
    -----
    The measurements, each from simulations of the model's full equations:

    * speed error: the settle point of the uncorrected reading on a straight run at the
      operating point minus the one at rest (both the centre of the swing from a 1 deg offset,
      from four turning points); both forms of the speed error are compared with this one
      value. A run with a northerly component drifts in latitude: it is started so that it
      passes the operating latitude at its second turning point, and the drift of the settle
      point is taken out of the swing (:func:`swing_from_turning_points`).
    * natural period: the swing of the undamped twin (``without_damping()``) at the operating
      point; Schuler period: the undamped twin's swing at rest at its design latitude; damped
      period and damping factor: the model's swing (two successive turning points on one side).
    * damping error: the settle point at rest, after the latitude corrector.
    * ballistic throw: the change of the (uncorrected) heading error over the speed/course
      change, which starts settled; residual: the distance from the new settle point
      (measured on a straight run at the new speed and course) at its end. On a damped
      compass the damping moment tilts the element from the start of the change (second
      kind): it adds a share ``sigma tau`` of the throw (1.8 % for the default compass and a
      change of 60 s), which the first-kind closed forms leave out.
    * settle time: the run from ``initial_error_rad``; the last time it leaves the band about
      the measured settle point (to its sampling, 1/5000 of the run).

    Where they part from the closed forms is physics the classical theory drops: the tilt
    term ``w_x b`` (natural period shorter by ``R Omega^2 cos(phi) cos(phi0) / (2g)``, 0.09 %
    at 45 deg), the Coriolis swing of the element (-0.006 deg on the speed error at 20 kn
    North, 45 deg) and the second-order terms in the angles.

    Raises
    ------
    InputError
        A latitude beyond 80 deg, a ship too fast (``|V cos K| >= R Omega cos phi``) before or
        after the change, a speed falling below 0, a model that is not a pendulous compass;
        with ``simulate``, a run that would carry the ship beyond 80 deg.
    """
    _check_model(model)
    earth = model.earth
    check_operating_point(latitude_rad, speed_m_s, course_rad, earth)
    rate = model.control_rate_per_s
    c = model.damping

    delta = speed_error_rad(latitude_rad, speed_m_s, course_rad, earth)
    t_natural = natural_period_s(rate, latitude_rad, speed_m_s, course_rad, earth)
    zeta = damping_ratio(rate, c, t_natural)
    t_damped = damped_period_s(t_natural, zeta)
    w0 = 2 * math.pi / t_natural
    t_settle = settle_time_s(w0, zeta, initial_error_rad, settle_band_rad)
    ratio = ballistic_ratio(t_natural, earth)
    change = change_leg(speed_m_s, course_rad, speed_change, course_change, change_duration_s)
    throw = residual = None
    if change is not None:
        new_speed, new_course, _ = change
        check_operating_point(latitude_rad, new_speed, new_course, earth, "speed-change")
        d_delta = speed_error_rad(latitude_rad, new_speed, new_course, earth) - delta
        throw = ballistic_throw_rad(d_delta, ratio)
        residual = ballistic_residual_rad(d_delta, ratio)
    closed = error_record(
        speed_error_rad=delta,
        speed_error_first_order_rad=speed_error_first_order_rad(
            latitude_rad, speed_m_s, course_rad, earth
        ),
        schuler_period_s=schuler_period_s(earth),
        natural_period_s=t_natural,
        damped_period_s=t_damped,
        damping_factor=damping_factor(zeta),
        damping_error_rad=float(latitude_corrector_residual_rad(
            c, latitude_rad, model.corrector_latitude_rad, model.latitude_corrector
        )),
        ballistic_throw_rad=throw,
        ballistic_residual_rad=residual,
        settle_time_s=t_settle,
    )  # fmt: skip
    closed["simulated"] = None
    if simulate:
        closed["simulated"] = _simulated(
            model, latitude_rad, speed_m_s, course_rad, change, t_natural, t_damped, t_settle,
            initial_error_rad, settle_band_rad,
        )  # fmt: skip
    return closed


def error_record(
    *,
    speed_error_rad,
    speed_error_first_order_rad,
    schuler_period_s,
    natural_period_s,
    damped_period_s,
    damping_factor,
    damping_error_rad,
    ballistic_throw_rad,
    ballistic_residual_rad,
    settle_time_s,
) -> dict:
    """The :data:`ERROR_KEYS` in engineering units (deg, min, h) from SI values (rad, s);
    None for a quantity that is None or not finite (it does not apply, or was not reached)."""

    def scaled(x, factor):
        return None if x is None else json_float(x * factor)

    return {
        "speed_error_deg": json_deg(speed_error_rad),
        "speed_error_first_order_deg": json_deg(speed_error_first_order_rad),
        "schuler_period_min": scaled(schuler_period_s, 1 / 60),
        "natural_period_min": scaled(natural_period_s, 1 / 60),
        "damped_period_min": scaled(damped_period_s, 1 / 60),
        "damping_factor": json_float(damping_factor),
        "damping_error_deg": json_deg(damping_error_rad),
        "ballistic_throw_deg": json_deg(ballistic_throw_rad),
        "ballistic_residual_deg": json_deg(ballistic_residual_rad),
        "settle_time_h": scaled(settle_time_s, 1 / 3600),
    }


def change_leg(speed_m_s, course_rad, speed_change, course_change, duration_s):
    """(new speed, new course, the leg) of the change, or None without one."""
    if speed_change is None and course_change is None:
        return None
    dv = 0.0 if speed_change is None else float(speed_change)
    dk = 0.0 if course_change is None else float(course_change)
    if not (math.isfinite(dv) and math.isfinite(dk)):
        raise InputError("speed-change / course-change", "not finite", "finite changes")
    if not (isinstance(duration_s, int | float) and duration_s > 0):
        raise InputError("change-duration", f"got {duration_s!r} s", "a duration > 0 s")
    if speed_m_s + dv < 0:
        raise InputError(
            "speed-change", f"the speed would fall to {speed_m_s + dv:.6g} m/s", "speed >= 0"
        )
    if abs(dv) / duration_s > MAX_ACCELERATION_M_S2:
        raise InputError("speed-change", f"{abs(dv) / duration_s:.6g} m/s^2 in "
                         f"{duration_s:.6g} s", "at most 10 m/s^2 (about 1 g)")  # fmt: skip
    if abs(dk) / duration_s > MAX_TURN_RATE_RAD_S:
        raise InputError("course-change", f"{math.degrees(abs(dk)) / duration_s:.6g} deg/s in "
                         f"{duration_s:.6g} s", "at most 60 deg/s")  # fmt: skip
    leg = Leg(duration_s, acceleration_m_s2=dv / duration_s, turn_rate_rad_s=dk / duration_s)
    return speed_m_s + dv, course_rad + dk, leg


def _simulated(model, latitude_rad, speed_m_s, course_rad, change, t_natural, t_damped,
               t_settle, initial_error_rad, band_rad) -> dict:  # fmt: skip
    earth = model.earth
    out: dict = dict.fromkeys(ERROR_KEYS)
    swing_period = t_damped if math.isfinite(t_damped) else t_natural
    longest = max(2.5 * swing_period, 1.5 * t_settle + swing_period if math.isfinite(t_settle)
                  else 0.0)  # fmt: skip
    speeds = [speed_m_s * abs(math.cos(course_rad))]
    if change is not None:
        speeds.append(change[0] * abs(math.cos(change[1])))
    reach = max(speeds) * longest / earth.radius_m
    if abs(latitude_rad) + reach > MAX_LATITUDE_RAD:
        raise InputError(
            "latitude",
            f"the simulated checks run through {math.degrees(latitude_rad):.6g} deg and "
            f"reach {math.degrees(abs(latitude_rad) + reach):.6g} deg",
            "|latitude| + the run's northing <= 80 deg",
            "Take simulate=False (the closed forms alone), or a lower latitude or speed",
        )
    moving = _measure_swing(model, latitude_rad, speed_m_s, course_rad, swing_period)
    at_rest = (
        moving
        if speed_m_s == 0
        else _measure_swing(model, latitude_rad, 0.0, course_rad, swing_period)
    )
    settle = moving[0] if moving else None
    if moving and at_rest:
        out["speed_error_deg"] = out["speed_error_first_order_deg"] = json_deg(
            moving[0] - at_rest[0]
        )
    if moving:
        out["damped_period_min"] = moving[1] / 60
        out["damping_factor"] = moving[2]
    if at_rest:
        out["damping_error_deg"] = json_deg(at_rest[0] - model.latitude_correction_rad())
    twin = model.without_damping()
    natural = _measure_swing(twin, latitude_rad, speed_m_s, course_rad, t_natural)
    out["natural_period_min"] = natural[1] / 60 if natural else None
    design = model.design_latitude_rad
    t_design = natural_period_s(model.control_rate_per_s, design, 0.0, 0.0, earth)
    schuler = _measure_swing(twin, design, 0.0, course_rad, t_design)
    out["schuler_period_min"] = schuler[1] / 60 if schuler else None
    if settle is not None and math.isfinite(t_settle):
        out["settle_time_h"] = _measured_settle(
            model, latitude_rad, speed_m_s, course_rad, settle, t_settle, swing_period,
            initial_error_rad, band_rad,
        )  # fmt: skip
    if change is not None and settle is not None:
        out["ballistic_throw_deg"], out["ballistic_residual_deg"] = _measured_ballistic(
            model, latitude_rad, speed_m_s, course_rad, change, swing_period
        )
    return out


def _measured_settle(model, latitude_rad, speed_m_s, course_rad, settle, t_settle, period,
                     initial_error_rad, band_rad) -> float | None:  # fmt: skip
    duration = 1.5 * t_settle + period
    if duration > MAX_VOYAGE_S:
        return None  # a settling slower than any voyage: not measured
    run = _steady(model, latitude_rad, speed_m_s, course_rad, initial_error_rad, duration,
                  t_settle)  # fmt: skip
    x = run.extra["uncorrected_heading_error"][1] - settle
    half = 0.5 * band_rad
    outside = np.nonzero(np.abs(x) > half)[0]
    if outside.size == 0:
        return 0.0
    k = int(outside[-1])
    if k == x.size - 1:
        return None  # not settled within the run
    # linear interpolation of the last exit between two samples
    a, b = abs(x[k]) - half, abs(x[k + 1]) - half
    t = run.t_s[k] + (run.t_s[k + 1] - run.t_s[k]) * a / (a - b)
    return float(t) / 3600


def _measured_ballistic(model, latitude_rad, speed_m_s, course_rad, change, period):
    new_speed, new_course, leg = change
    earth = model.earth
    maneuver = Maneuver.sequence(latitude_rad, speed_m_s, course_rad, [leg], earth=earth)
    run = model.simulate_heading(maneuver, duration_s=leg.duration_s, sample_s=leg.duration_s)
    history = run.extra["uncorrected_heading_error"][1]
    end_latitude = float(run.latitude_rad[-1])
    after = _measure_swing(model, end_latitude, new_speed, new_course, period)
    throw = float(history[-1] - history[0])
    residual = None if after is None else abs(float(history[-1]) - after[0])
    return json_deg(throw), json_deg(residual)

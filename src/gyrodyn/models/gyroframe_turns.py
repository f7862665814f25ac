"""When does a ship's turn take the gyroframe past Merkin's bound omega < nu?

Merkin 1961 proves stability for constant v and omega under (6.6), ``omega < nu`` with the
approximation (6.7), and (sect. 7) instability beyond it once dissipation acts. On a ship the
trihedron rate (4.6) is ``omega = u sin(phi) + (v_E/R) tan(phi) + theta'``, and theta (the
direction of the absolute velocity, (4.4)) turns when the ship does: at high latitude, where
the Earth's contribution R u cos(phi) to the absolute velocity is small, theta' is a large
fraction of the ship's turn rate. This module finds, for a given latitude and ship speed, the
slowest steady turn that makes |omega| reach nu on some course. The criterion is quasi-static
(the paper's assumption of constant v and omega): a turn held for a fraction of a Schuler
period excites the frame without the exponential growth of sect. 7.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.models.gyroframe import Gyroframe
from gyrodyn.scenarios.kinematics import gyroframe_trihedron

__all__ = ["TurnRateLimits", "trihedron_rate_on_turn", "turn_rate_limits"]


def trihedron_rate_on_turn(
    frame: Gyroframe,
    latitude_rad: ArrayLike,
    speed_m_s: ArrayLike,
    course_rad: ArrayLike,
    turn_rate_rad_s: ArrayLike,
) -> tuple[NDArray, NDArray]:
    """``(omega, nu)`` (rad/s) on a steady turn, at the instant the ship heads ``course``.

    omega from (4.6) with the exact kinematics of :func:`gyroframe_trihedron`; nu from
    :meth:`Gyroframe.nu_rad_s` at the absolute speed (4.3). Broadcasts over all inputs.
    """
    c = np.asarray(course_rad, dtype=float)
    v = np.asarray(speed_m_s, dtype=float)
    r = np.asarray(turn_rate_rad_s, dtype=float)
    v_n, v_e = v * np.cos(c), v * np.sin(c)
    a_n, a_e = -v * r * np.sin(c), v * r * np.cos(c)
    v_abs, _, _, omega = gyroframe_trihedron(latitude_rad, v_n, v_e, a_n, a_e, frame.earth)
    return omega, frame.nu_rad_s(v_abs)


@dataclass(frozen=True)
class TurnRateLimits:
    """Slowest steady turns with |omega| = nu on some course (rad/s, magnitudes).

    Attributes
    ----------
    port_rad_s, starboard_rad_s : ndarray
        Broadcast shape of latitude and speed.
    worst_course_port_rad, worst_course_starboard_rad : ndarray
        The course at which |omega| first reaches nu.
    """

    port_rad_s: NDArray
    starboard_rad_s: NDArray
    worst_course_port_rad: NDArray
    worst_course_starboard_rad: NDArray


def turn_rate_limits(
    frame: Gyroframe, latitude_rad: ArrayLike, speed_m_s: ArrayLike, *, n_courses: int = 1441
) -> TurnRateLimits:
    """For each (latitude, speed), the slowest turn to port and to starboard past omega = nu.

    omega is affine in the turn rate r at a fixed course, ``omega = a + b r`` (the
    accelerations are linear in r), so the critical rate on each course is a root of
    ``|a + b r| = nu`` and the limit is its minimum over a grid of ``n_courses`` courses.
    """
    lat = np.asarray(latitude_rad, dtype=float)[..., None]
    v = np.asarray(speed_m_s, dtype=float)[..., None]
    course = np.linspace(0.0, 2 * np.pi, n_courses)
    a, nu = trihedron_rate_on_turn(frame, lat, v, course, 0.0)
    b = trihedron_rate_on_turn(frame, lat, v, course, 1.0)[0] - a
    out = []
    for sign in (-1.0, 1.0):  # port (r < 0), starboard (r > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            roots = np.stack([(nu - a) / b, (-nu - a) / b], axis=-1)
        roots = np.where(sign * roots > 0, np.abs(roots), np.inf)
        per_course = np.min(roots, axis=-1)
        k = np.argmin(per_course, axis=-1)
        out.append((np.min(per_course, axis=-1), course[k]))
    (port, c_port), (stbd, c_stbd) = out
    return TurnRateLimits(port, stbd, c_port, c_stbd)

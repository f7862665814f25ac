"""Kinematics of the Darboux trihedron that carries the gyrocompass (Koshlyakov 1959, sect. 1).

The trihedron x0 y0 z0 has z0 along the outward normal to the sphere and x0 along the absolute
velocity V of the suspension point. All functions are elementwise and broadcast over arrays of
parameter points; latitudes in rad, speeds in m/s, accelerations in m/s^2.

Throughout, the latitude is held fixed while the trihedron turns (the paper's assumption for a
ship manoeuvring "at a given fixed latitude"): terms of order v/R in the derivative of the
latitude are dropped, as in (3.3).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.constants.earth import EARTH, Earth

__all__ = [
    "absolute_speed_m_s",
    "darboux_rate_rad_s",
    "gyroframe_trihedron",
    "simplified_darboux_rate_rad_s",
    "speed_deviation_rad",
    "speed_deviation_rate_rad_s",
]


def _east_absolute(latitude_rad: ArrayLike, v_east: ArrayLike, earth: Earth) -> NDArray:
    return earth.equatorial_speed_m_s * np.cos(latitude_rad) + np.asarray(v_east)


def absolute_speed_m_s(
    latitude_rad: ArrayLike, v_north: ArrayLike, v_east: ArrayLike, earth: Earth = EARTH
) -> NDArray:
    """Absolute speed of the suspension point, Koshlyakov 1959, eq. (1.1).

    ``V = sqrt((R u cos(phi) + v_E)^2 + v_N^2)`` (m/s).
    """
    return np.hypot(_east_absolute(latitude_rad, v_east, earth), v_north)


def speed_deviation_rad(
    latitude_rad: ArrayLike,
    v_north: ArrayLike,
    v_east: ArrayLike,
    earth: Earth = EARTH,
    *,
    exact: bool = False,
) -> NDArray:
    """Speed deviation alpha* of the gyrocompass, Koshlyakov 1959, eq. (1.3).

    The paper's form is ``alpha* = v_N / (R u cos(phi) + v_E)``, the small-angle form of the
    classical ``tan(alpha*) = v_N / (R u cos(phi) + v_E)``; ``exact=True`` returns the angle
    of V from East itself (``arctan2``). The two differ by O(alpha*^3).
    """
    east = _east_absolute(latitude_rad, v_east, earth)
    if exact:
        return np.arctan2(v_north, east)
    return np.asarray(v_north) / east


def speed_deviation_rate_rad_s(
    latitude_rad: ArrayLike,
    v_north: ArrayLike,
    v_east: ArrayLike,
    a_north: ArrayLike,
    a_east: ArrayLike,
    earth: Earth = EARTH,
) -> NDArray:
    """Time derivative of the paper's alpha* at fixed latitude (the last terms of (3.3)).

    ``d alpha*/dt = a_N / D - v_N a_E / D^2`` with ``D = R u cos(phi) + v_E`` (rad/s).
    """
    east = _east_absolute(latitude_rad, v_east, earth)
    return np.asarray(a_north) / east - np.asarray(v_north) * np.asarray(a_east) / east**2


def darboux_rate_rad_s(
    latitude_rad: ArrayLike,
    v_north: ArrayLike,
    v_east: ArrayLike,
    a_north: ArrayLike,
    a_east: ArrayLike,
    earth: Earth = EARTH,
) -> NDArray:
    """Rate Omega of the Darboux trihedron about its normal, Koshlyakov 1959, eqs. (1.3), (3.3).

    ``Omega = u sin(phi) + (v_E / R) tan(phi) + d alpha*/dt`` (rad/s). For a circulation it
    gives (3.5) (start East) and (4.2) (start North).
    """
    phi = np.asarray(latitude_rad)
    return (
        earth.rate_rad_s * np.sin(phi)
        + np.asarray(v_east) / earth.radius_m * np.tan(phi)
        + speed_deviation_rate_rad_s(phi, v_north, v_east, a_north, a_east, earth)
    )


def simplified_darboux_rate_rad_s(
    latitude_rad: ArrayLike, a_north: ArrayLike, earth: Earth = EARTH
) -> NDArray:
    """Leading term of Omega at high latitude, Koshlyakov 1959, eq. (4.3).

    ``Omega = a_N / (R u cos(phi))``: the O(mu^2) terms and ``u sin(phi)`` (itself O(mu^2) in
    the paper's regime) are dropped. For the circulation started North this is
    ``-mu omega sin(omega t)``.
    """
    return np.asarray(a_north) / (earth.equatorial_speed_m_s * np.cos(latitude_rad))


def gyroframe_trihedron(
    latitude_rad: ArrayLike,
    v_north: ArrayLike,
    v_east: ArrayLike,
    a_north: ArrayLike,
    a_east: ArrayLike,
    earth: Earth = EARTH,
) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Speed, its rate, heading and turn rate of Merkin's trihedron x0 y0 z0 (Merkin 1961).

    Exact on the sphere (the latitude changes at v_N / R, eq. (4.1)):

    * ``v = sqrt(v_N^2 + (v_E + R u cos(phi))^2)``, eq. (4.3);
    * ``theta = atan2(v_N, v_E + R u cos(phi))``, the angle of x0 from East, eq. (4.4);
    * ``omega = (u + lambda') sin(phi) + theta' = (v_E / R) tan(phi) + u sin(phi) + theta'``,
      eq. (4.6), the trihedron's absolute rate about the vertical.

    Returns
    -------
    v_m_s, v_dot_m_s2, theta_rad, omega_rad_s : ndarray
        Broadcast over the inputs.
    """
    phi = np.asarray(latitude_rad, dtype=float)
    v_n, v_e = np.asarray(v_north, dtype=float), np.asarray(v_east, dtype=float)
    a_n, a_e = np.asarray(a_north, dtype=float), np.asarray(a_east, dtype=float)
    east = _east_absolute(phi, v_e, earth)
    # d/dt (R u cos phi) = -u sin(phi) v_N, since d(phi)/dt = v_N / R
    east_dot = a_e - earth.rate_rad_s * np.sin(phi) * v_n
    v_sq = v_n**2 + east**2
    v = np.sqrt(v_sq)
    v_dot = (v_n * a_n + east * east_dot) / v
    theta = np.arctan2(v_n, east)
    theta_dot = (a_n * east - v_n * east_dot) / v_sq
    omega = v_e / earth.radius_m * np.tan(phi) + earth.rate_rad_s * np.sin(phi) + theta_dot
    return v, v_dot, theta, omega

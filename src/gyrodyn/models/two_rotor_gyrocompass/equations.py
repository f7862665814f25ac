"""The coefficient matrices of the two-rotor gyrocompass (Koshlyakov 1959).

A(t) of (2.3)/(4.5) (:func:`tuned_matrix`, its Omega-derivative :func:`omega_coupling`) and
of (1.2) (:func:`full_matrix`), their constant symplectic forms, the weights of the energy
norm, the characteristic equation (2.5) for constant coefficients with its stability test
(2.6)/(2.7), and the critical speed (4.12). Everything broadcasts over parameter points.

The matrices are NumPy arrays of the entries of
:mod:`~gyrodyn.models.two_rotor_gyrocompass.formulas`, the formulas that the ball arithmetic
of :mod:`gyrodyn.analysis.certify` evaluates too.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gyrodyn.constants.earth import EARTH, Earth
from gyrodyn.models.two_rotor_gyrocompass.compass import TwoRotorGyrocompass
from gyrodyn.models.two_rotor_gyrocompass.formulas import (
    NUMPY_MATH,
    full_entries,
    omega_coupling_entries,
    tuned_entries,
)
from gyrodyn.stability.linear import biquadratic_stable

__all__ = [
    "characteristic_coefficients_constant",
    "constant_coefficient_stable",
    "critical_speed_m_s",
    "energy_weights",
    "full_matrix",
    "omega_coupling",
    "symplectic_form_full",
    "symplectic_form_tuned",
    "tuned_matrix",
]


def _assemble(entries: dict, *arrays: ArrayLike) -> NDArray:
    """The 4 x 4 matrices, shape ``(*broadcast shape of arrays, 4, 4)``, of the nonzero
    entries of a formula of :mod:`~gyrodyn.models.two_rotor_gyrocompass.formulas`."""
    A = np.zeros((*np.broadcast_shapes(*(np.shape(a) for a in arrays)), 4, 4))
    for (i, j), value in entries.items():
        A[..., i, j] = value
    return A


def omega_coupling(latitude_rad: ArrayLike) -> NDArray:
    """G = dA/dOmega of the transformed system (2.3), shape (..., 4, 4)."""
    phi = np.asarray(latitude_rad, dtype=float)
    return _assemble(omega_coupling_entries(phi, NUMPY_MATH), phi)


def tuned_matrix(
    latitude_rad: ArrayLike,
    earth_rate_rad_s: float,
    nu2: ArrayLike,
    p2: ArrayLike,
    Omega: ArrayLike,
) -> NDArray:
    """Coefficient matrix of (2.3) (and (4.5)), ``x' = A x``, shape (..., 4, 4).

    Rows: ``x1' = nu^2/(u cos phi) x2 + Omega tg(phi) x4``,
    ``x2' = -u cos(phi) x1 + Omega x3``, ``x3' = -Omega x2 - (p^2/nu^2) u sin(phi) x4``,
    ``x4' = nu^2/(u sin phi) x3 - Omega ctg(phi) x1``
    (:func:`~gyrodyn.models.two_rotor_gyrocompass.formulas.tuned_entries`).
    """
    phi = np.asarray(latitude_rad, dtype=float)
    nu2, p2, Omega = (np.asarray(a, dtype=float) for a in (nu2, p2, Omega))
    entries = tuned_entries(phi, earth_rate_rad_s, nu2, p2, Omega, NUMPY_MATH)
    return _assemble(entries, phi, nu2, p2, Omega)


def full_matrix(compass: TwoRotorGyrocompass, sin2_eps0: ArrayLike, Omega: ArrayLike) -> NDArray:
    """Coefficient matrix of (1.2) in ``y = (V alpha, beta, gamma, 2B sin(eps0) delta)``
    (:func:`~gyrodyn.models.two_rotor_gyrocompass.formulas.full_entries`)."""
    e = compass.earth
    Pl = np.asarray(compass.pendulous_moment_N_m, dtype=float)
    s, B2 = np.asarray(compass.spring_stiffness_N_m), np.asarray(compass.spin_momentum_N_m_s)
    sin2 = np.asarray(sin2_eps0)
    Omega = np.asarray(Omega, dtype=float)
    entries = full_entries(Pl, s, B2, sin2, e.gravity_m_s2, e.radius_m, Omega)
    return _assemble(entries, Pl, s, B2, sin2, Omega)


def symplectic_form_tuned(latitude_rad: ArrayLike) -> NDArray:
    """J with ``A^T J + J A = 0`` for every matrix of (2.3): J = [[0,1],[-1,0]] (+) tg(phi) [[0,-1],[1,0]]."""
    phi = np.asarray(latitude_rad, dtype=float)
    J = np.zeros((*phi.shape, 4, 4))
    J[..., 0, 1], J[..., 1, 0] = 1.0, -1.0
    J[..., 2, 3], J[..., 3, 2] = -np.tan(phi), np.tan(phi)
    return J


def symplectic_form_full(compass: TwoRotorGyrocompass) -> NDArray:
    """J with ``A^T J + J A = 0`` for every matrix of (1.2): J = [[0,1],[-1,0]] (+) (g/Pl) [[0,-1],[1,0]]."""
    r = compass.earth.gravity_m_s2 / np.asarray(compass.pendulous_moment_N_m, dtype=float)
    J = np.zeros((*r.shape, 4, 4))
    J[..., 0, 1], J[..., 1, 0] = 1.0, -1.0
    J[..., 2, 3], J[..., 3, 2] = -r, r
    return J


def energy_weights(
    latitude_rad: ArrayLike, earth_rate_rad_s: float, nu2: ArrayLike, p2: ArrayLike
) -> NDArray:
    """Diagonal W, shape (..., 4), of the norm ``||W x||`` used to measure swing-up.

    ``W = (sqrt(u c), nu/sqrt(u c), nu/sqrt(u c), p s sqrt(u)/(nu sqrt(c)))`` with
    ``c = cos(phi), s = sin(phi)``. In this norm the free oscillations of (2.3) (Omega = 0,
    frequencies nu and p) are rotations and the Omega-coupling of x2 and x3 is skew; the
    coupling of x1 and x4 is skew too exactly when p = nu. So for p = nu the norm is
    conserved for every Omega(t) (Koshlyakov's sect. 6: no swing-up at all), and an
    amplification > 1 is a genuine swing-up rather than a change of units between the
    coordinates.
    """
    phi = np.asarray(latitude_rad, dtype=float)
    nu2, p2 = np.asarray(nu2, dtype=float), np.asarray(p2, dtype=float)
    u = earth_rate_rad_s
    c, s = np.cos(phi), np.sin(phi)
    nu = np.sqrt(nu2)
    w1 = np.sqrt(u * c)
    w2 = nu / w1
    return np.stack(
        np.broadcast_arrays(w1, w2, w2, np.sqrt(p2) * s * np.sqrt(u) / (nu * np.sqrt(c))), axis=-1
    )


def characteristic_coefficients_constant(
    p2: ArrayLike, nu2: ArrayLike, Omega2: ArrayLike
) -> tuple[NDArray, NDArray]:
    """b and c of ``lambda^4 + b lambda^2 + c = 0`` for constant Omega and p, eq. (2.5).

    ``b = p^2 + nu^2 + 2 Omega^2``, ``c = (Omega^2 - p^2)(Omega^2 - nu^2)``.
    """
    p2, nu2, Omega2 = (np.asarray(a, dtype=float) for a in (p2, nu2, Omega2))
    return p2 + nu2 + 2 * Omega2, (Omega2 - p2) * (Omega2 - nu2)


def critical_speed_m_s(
    period_s: ArrayLike, latitude_rad: ArrayLike, earth: Earth = EARTH
) -> NDArray:
    """Ship speed above which Omega0 > nu on a circulation of period T, eq. (4.12).

    ``v > (pi/2) (T / T0) R u cos(phi)`` with T0 the Schuler period.
    """
    return (
        math.pi
        / 2
        * np.asarray(period_s)
        / earth.schuler_period_s
        * earth.equatorial_speed_m_s
        * np.cos(latitude_rad)
    )


def constant_coefficient_stable(p2: ArrayLike, nu2: ArrayLike, Omega2: ArrayLike) -> NDArray:
    """(2.6)/(2.7): bounded motion for constant Omega and p iff Omega^2 is outside (nu^2, p^2)."""
    b, c = characteristic_coefficients_constant(p2, nu2, Omega2)
    return biquadratic_stable(b, c)

"""The two-rotor compass's equations written once, generic over the number type.

Every formula of A(t) that both the NumPy model and the ball-arithmetic certificates
(:mod:`gyrodyn.analysis.certify`) evaluate is written here, once: the absolute speed (1.1),
cos(eps0) and sin^2(eps0) (1.1)/(2.2)/(4.4), p^2 (2.4), the Darboux rate Omega (1.3)/(3.3)
and its high-latitude term (4.3), mu (4.8), and the nonzero entries of the coefficient
matrices of (2.3)/(4.5) (with their Omega-derivative) and of (1.2).

The functions take numbers of any one kind that supports ``+ - * /`` and integer powers
(floats, NumPy arrays of parameter points, python-flint ``arb`` balls or ``arb_series``
Taylor series) and, where they need an elementary function, a :class:`MathNamespace` of
those functions for that kind: :data:`NUMPY_MATH` for floats and arrays (broadcasting: a
batch of points costs one call), ``certify.BALL_MATH`` for balls and series (every operation
then in ball arithmetic, so the result encloses the formula's value at every point of the
balls). The matrices come as ``{(row, column): entry}`` of their nonzero entries; the
callers assemble them (NumPy arrays in :mod:`~gyrodyn.models.two_rotor_gyrocompass.equations`,
nested lists for flint with :func:`as_rows`).

The order of operations is part of the model: the floats of every NumPy result depend on it
(``tests/test_two_rotor_model.py`` compares V and Omega with
:mod:`gyrodyn.scenarios.kinematics` to the last bit), and the balls of the certificates
contain the floats to a few ulps (``tests/test_validated_linear.py``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = [
    "NUMPY_MATH",
    "MathNamespace",
    "absolute_speed",
    "as_rows",
    "cos_eps0",
    "cos_eps0_tuned",
    "darboux_rate",
    "east_speed",
    "full_entries",
    "high_latitude_mu",
    "high_latitude_rate_amplitude",
    "high_latitude_sin2_eps0",
    "omega_coupling_entries",
    "p_squared",
    "simplified_darboux_rate",
    "sin2_eps0",
    "sin2_eps0_tuned",
    "tuned_entries",
    "tuned_kinematics",
]

#: ``{(row, column): entry}``: the nonzero entries of a 4 x 4 matrix.
Entries = dict[tuple[int, int], object]


@dataclass(frozen=True)
class MathNamespace:
    """The elementary functions the formulas call, for one kind of number.

    Attributes
    ----------
    sin, cos, tan, sqrt : callable
        One argument, elementwise.
    hypot : callable
        ``hypot(x, y) = sqrt(x^2 + y^2)``.
    sq_hypot_ratio : callable
        ``sq_hypot_ratio(x, y, d) = (hypot(x, y) / d)^2``, each kind its own best way: floats
        as written (the model's order of operations), balls as ``(x^2 + y^2) / d^2``, without
        the square root (whose Taylor coefficients would make the validated steps shorter).
    pi : callable
        ``pi()``: pi as that kind of number (for balls: at the working precision).
    name : str
    """

    sin: Callable
    cos: Callable
    tan: Callable
    sqrt: Callable
    hypot: Callable
    sq_hypot_ratio: Callable
    pi: Callable
    name: str = ""


#: Floats and NumPy arrays (elementwise, broadcasting over parameter points).
NUMPY_MATH = MathNamespace(
    sin=np.sin,
    cos=np.cos,
    tan=np.tan,
    sqrt=np.sqrt,
    hypot=np.hypot,
    sq_hypot_ratio=lambda x, y, d: (np.hypot(x, y) / d) ** 2,
    pi=lambda: math.pi,
    name="numpy",
)


# --- the moving equilibrium and the kinematics it sees --------------------------------------


def east_speed(phi, v_e, u, R, xp: MathNamespace):
    """``R u cos(phi) + v_E``, the absolute speed's East component (m/s)."""
    return R * u * xp.cos(phi) + v_e


def absolute_speed(phi, v_n, v_e, u, R, xp: MathNamespace):
    """V = sqrt((R u cos(phi) + v_E)^2 + v_N^2) (m/s), Koshlyakov 1959, eq. (1.1)."""
    return xp.hypot(east_speed(phi, v_e, u, R, xp), v_n)


def darboux_rate(phi, v_n, v_e, a_n, a_e, u, R, xp: MathNamespace):
    """Omega = u sin(phi) + (v_E / R) tg(phi) + d alpha*/dt (rad/s), eqs. (1.3), (3.3).

    ``d alpha*/dt = a_N / D - v_N a_E / D^2`` with ``D = R u cos(phi) + v_E``, at fixed
    latitude (as :func:`gyrodyn.scenarios.kinematics.darboux_rate_rad_s`).
    """
    east = east_speed(phi, v_e, u, R, xp)
    return u * xp.sin(phi) + v_e / R * xp.tan(phi) + (a_n / east - v_n * a_e / east**2)


def simplified_darboux_rate(phi, a_n, u, R, xp: MathNamespace):
    """The leading term ``Omega = a_N / (R u cos(phi))`` of Omega at high latitude, eq. (4.3)."""
    return a_n / (R * u * xp.cos(phi))


def cos_eps0(Pl, B2, g, V):
    """cos(eps0) = Pl V / (2B g), eq. (1.1)."""
    return Pl * V / (B2 * g)


def cos_eps0_tuned(V, u, R):
    """cos(eps0) = V / (R u): (1.1) under the tuning (2.2) ``2Bg = Pl R u``."""
    return V / (R * u)


def sin2_eps0(cos_e):
    """sin^2(eps0) = 1 - cos^2(eps0)."""
    return 1.0 - cos_e**2


def sin2_eps0_tuned(phi, v_n, v_e, u, R, xp: MathNamespace):
    """sin^2(eps0) = 1 - (V / (R u))^2: (1.1) under the tuning (2.2), V of (1.1)."""
    return 1.0 - xp.sq_hypot_ratio(east_speed(phi, v_e, u, R, xp), v_n, R * u)


def high_latitude_sin2_eps0(phi, xp: MathNamespace):
    """sin^2(eps0) = sin^2(phi), eq. (4.4)."""
    return xp.sin(phi) ** 2


def p_squared(Pl, s, B2, sin2):
    """p^2 = Pl s / (2B sin(eps0))^2 (s^-2), eq. (2.4)."""
    return Pl * s / (B2**2 * sin2)


def tuned_kinematics(phi, v_n, v_e, a_n, a_e, u, R, xp: MathNamespace):
    """What A(t) of (2.3) takes from the ship's motion: ``(sin2_eps0, Omega)``, sin^2(eps0)
    by (1.1) with (2.2) and Omega of (1.3)/(3.3)."""
    return (
        sin2_eps0_tuned(phi, v_n, v_e, u, R, xp),
        darboux_rate(phi, v_n, v_e, a_n, a_e, u, R, xp),
    )


def high_latitude_mu(Omega0_sq, omega, xp: MathNamespace):
    """mu = (pi/2) Omega0 / omega, from Omega0 = (2/pi) mu omega, eq. (4.8)."""
    return xp.pi() / 2 * xp.sqrt(Omega0_sq) / omega


def high_latitude_rate_amplitude(mu, omega):
    """``-mu omega``: Omega(t) of (4.3) on the circulation started North is this times
    ``sin(omega t)``."""
    return -mu * omega


# --- the coefficient matrices ---------------------------------------------------------------


def tuned_entries(phi, u, nu2, p2, Omega, xp: MathNamespace) -> Entries:
    """The nonzero entries of A of (2.3) and (4.5), ``x' = A x``.

    ``x1' = nu^2/(u cos phi) x2 + Omega tg(phi) x4``, ``x2' = -u cos(phi) x1 + Omega x3``,
    ``x3' = -Omega x2 - (p^2/nu^2) u sin(phi) x4``,
    ``x4' = nu^2/(u sin phi) x3 - Omega ctg(phi) x1``.
    """
    c, s = xp.cos(phi), xp.sin(phi)
    return {
        (0, 1): nu2 / (u * c),
        (0, 3): Omega * s / c,
        (1, 0): -u * c,
        (1, 2): Omega,
        (2, 1): -Omega,
        (2, 3): -p2 / nu2 * u * s,
        (3, 0): -Omega * c / s,
        (3, 2): nu2 / (u * s),
    }


def omega_coupling_entries(phi, xp: MathNamespace) -> Entries:
    """The nonzero entries of G = dA/dOmega of (2.3)/(4.5): A = A(Omega = 0) + Omega G."""
    t = xp.tan(phi)
    return {(0, 3): t, (1, 2): 1.0, (2, 1): -1.0, (3, 0): -1.0 / t}


def full_entries(Pl, s, B2, sin2, g, R, Omega) -> Entries:
    """The nonzero entries of A of (1.2) in ``y = (V alpha, beta, gamma, 2B sin(eps0) delta)``.

    ``y1' = g y2 + (g/Pl) Omega y4``, ``y2' = -y1/R + Omega y3``,
    ``y3' = -Omega y2 - s/(2B sin eps0)^2 y4``, ``y4' = Pl y3 - (Pl/g) Omega y1``.
    """
    k = s / (B2**2 * sin2)
    return {
        (0, 1): g,
        (0, 3): g / Pl * Omega,
        (1, 0): -1.0 / R,
        (1, 2): Omega,
        (2, 1): -Omega,
        (2, 3): -k,
        (3, 0): -Pl / g * Omega,
        (3, 2): Pl,
    }


def as_rows(entries: Entries, zero, n: int = 4) -> list[list]:
    """The matrix as n nested lists, ``zero`` where no entry is given.

    ``zero`` is added to every entry too, so that all have the type of ``zero`` (for flint:
    pass ``0 * Omega`` to get series entries throughout when Omega is a series).
    """
    return [
        [entries[i, j] + zero if (i, j) in entries else zero for j in range(n)] for i in range(n)
    ]

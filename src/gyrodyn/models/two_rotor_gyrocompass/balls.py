"""The two-rotor compass's A(t) in ball arithmetic (python-flint), for validated monodromies.

Nothing is transcribed here: the entries are the formulas of
:mod:`~gyrodyn.models.two_rotor_gyrocompass.formulas` (those the NumPy model evaluates),
called with python-flint balls (``arb``) or first-order Taylor series (``arb_series``, the
automatic differentiation of parameter sensitivities) and :data:`BALL_MATH`. Every operation
is then done in ball arithmetic, so an entry's value at every point of its parameter balls
lies in the result.

:func:`simplified_entries` is (4.5) of Koshlyakov 1959 on a circulation to port as a
trigonometric polynomial in t (:class:`~gyrodyn.bounds.validated.linear.TrigEntries`); the
certificates of :mod:`gyrodyn.analysis.certify` and the model's
:meth:`~gyrodyn.models.two_rotor_gyrocompass.space.TwoRotorModel.ball_entries` build on it.
"""

from __future__ import annotations

from collections.abc import Mapping

from flint import arb

from gyrodyn.bounds.validated.linear import TrigEntries
from gyrodyn.constants.earth import EARTH, Earth
from gyrodyn.models.two_rotor_gyrocompass.formulas import (
    MathNamespace,
    as_rows,
    high_latitude_sin2_eps0,
    omega_coupling_entries,
    p_squared,
    simplified_darboux_rate,
    tuned_entries,
)

__all__ = ["BALL_MATH", "earth_balls", "simplified_entries"]


def earth_balls(earth: Earth) -> tuple[arb, arb, arb]:
    """The Earth's rotation rate u (rad/s), radius R (m) and gravity g (m/s^2) as balls."""
    return arb(earth.rate_rad_s), arb(earth.radius_m), arb(earth.gravity_m_s2)


#: The functions the formulas of :mod:`~gyrodyn.models.two_rotor_gyrocompass.formulas` call,
#: on python-flint balls (``arb``) and Taylor series (``arb_series``): every operation is
#: done in ball arithmetic, so a formula's value at every point of its balls lies in the
#: result.
BALL_MATH = MathNamespace(
    sin=lambda x: x.sin(),
    cos=lambda x: x.cos(),
    tan=lambda x: x.tan(),
    sqrt=lambda x: x.sqrt(),
    hypot=lambda x, y: (x * x + y * y).sqrt(),
    sq_hypot_ratio=lambda x, y, d: (x * x + y * y) / d**2,
    pi=arb.pi,
    name="flint balls",
)


def tuned_rows(phi, u, nu2, p2, Omega) -> list[list]:
    """A of (2.3)/(4.5) (:func:`.formulas.tuned_entries`), entries of the type of Omega."""
    return as_rows(tuned_entries(phi, u, nu2, p2, Omega, BALL_MATH), 0 * Omega)


def coupling_rows(phi) -> list[list]:
    """G = dA/dOmega of (2.3)/(4.5) (:func:`.formulas.omega_coupling_entries`)."""
    return as_rows(omega_coupling_entries(phi, BALL_MATH), 0 * phi)


def simplified_entries(p: Mapping[str, object], earth: Earth = EARTH) -> TrigEntries:
    """(4.5) on a circulation to port as :class:`TrigEntries` (balls or series parameters).

    ``A(t) = A0 + G Omega(t)``, ``Omega(t) = a_N(t) / (R u cos phi)`` (4.3) with
    ``a_N = v w sin(c0 - w t) = v w sin(c0) cos(w t) - v w cos(c0) sin(w t)``;
    ``G = dA/dOmega``; ``p^2 = Pl s / (2B sin phi)^2`` by (4.4). Koshlyakov 1959.

    Parameters
    ----------
    p : mapping name -> arb or arb_series
        ``latitude`` (rad), ``speed`` (m/s), ``circulation-period`` (s), ``initial-course``
        (rad), ``Pl``, ``s`` (N m), ``2B`` (N m s).
    earth : Earth

    Returns
    -------
    TrigEntries
        One harmonic of ``w = 2 pi / T`` (rad/s); entries in 1/s.
    """
    u, R, g = earth_balls(earth)
    phi, v, T, c0 = p["latitude"], p["speed"], p["circulation-period"], p["initial-course"]
    w = 2 * arb.pi() / T
    nu2 = g / R
    p2 = p_squared(p["Pl"], p["s"], p["2B"], high_latitude_sin2_eps0(phi, BALL_MATH))
    A0 = tuned_rows(phi, u, nu2, p2, 0 * phi)
    G = coupling_rows(phi)
    # Omega(t) is linear in a_N(t): its cos(w t) and sin(w t) coefficients are (4.3) of a_N's
    Omega_cos = simplified_darboux_rate(phi, v * w * c0.sin(), u, R, BALL_MATH)
    Omega_sin = simplified_darboux_rate(phi, -v * w * c0.cos(), u, R, BALL_MATH)
    C = [[x * Omega_cos for x in row] for row in G]
    S = [[x * Omega_sin for x in row] for row in G]
    return TrigEntries(A0, [C], [S], w)

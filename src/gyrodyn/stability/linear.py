"""Constant-coefficient systems whose characteristic polynomial is biquadratic.

``lambda^4 + b lambda^2 + c = 0`` (Koshlyakov 1959, eq. (2.5)) has the roots
``lambda^2 = (-b +- sqrt(b^2 - 4c)) / 2``; they are all purely imaginary, and the motion is
bounded, iff (2.6): ``b > 0, c > 0, b^2 - 4c > 0``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["biquadratic_roots", "biquadratic_stable"]


def biquadratic_roots(b: ArrayLike, c: ArrayLike) -> NDArray:
    """Roots of ``lambda^4 + b lambda^2 + c``, shape ``(..., 4)``, complex.

    Ordered ``[+r1, -r1, +r2, -r2]`` with ``r_k^2 = (-b +- sqrt(b^2 - 4c)) / 2``; a positive
    real root (growth) comes first when there is one. The two values of lambda^2 are formed
    without cancellation (product ``c``, sum ``-b``).
    """
    b, c = np.broadcast_arrays(np.asarray(b, dtype=complex), np.asarray(c, dtype=complex))
    sq = np.sqrt(b * b - 4 * c)
    big = np.where(b.real >= 0, -(b + sq) / 2, (-b + sq) / 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        small = np.where(big != 0, c / big, 0)
    # larger lambda^2 (the growing one, when real positive) first
    first = np.where(small.real >= big.real, small, big)
    second = np.where(small.real >= big.real, big, small)
    r1, r2 = np.sqrt(first), np.sqrt(second)
    return np.stack([r1, -r1, r2, -r2], axis=-1)


def biquadratic_stable(b: ArrayLike, c: ArrayLike) -> NDArray:
    """Conditions (2.6): ``b > 0, c > 0, b^2 - 4 c > 0`` (all roots purely imaginary, simple)."""
    b, c = np.asarray(b), np.asarray(c)
    return (b > 0) & (c > 0) & (b * b - 4 * c > 0)


def biquadratic_expm(
    A: ArrayLike, t: ArrayLike, lam2_first: ArrayLike, lam2_second: ArrayLike
) -> NDArray:
    """``exp(A t)`` in closed form for 4x4 ``A`` with characteristic polynomial
    ``lambda^4 + b lambda^2 + c`` and distinct ``lambda^2`` roots ``l1 != l2``.

    By Cayley-Hamilton, with ``r_k = sqrt(l_k)``::

        exp(A t) = [ (A^2 - l2) (cosh(r1 t) + A sinh(r1 t)/r1)
                   - (A^2 - l1) (cosh(r2 t) + A sinh(r2 t)/r2) ] / (l1 - l2)

    For ``l1 = m^2 > 0`` and ``l2 = -q^2 < 0`` this is the solution (4.14) with the
    coefficients C, D, E, G of (4.15) (Koshlyakov 1959, sect. 4): the hyperbolic part
    ``C ch(mt) + D sh(mt)`` and the trigonometric part ``E cos(qt) + G sin(qt)``.

    Parameters
    ----------
    A : array_like, shape (..., 4, 4)
    t : array_like, shape (...)
    lam2_first, lam2_second : array_like, shape (...)
        The two roots of ``L^2 + b L + c = 0``.

    Returns
    -------
    ndarray, shape (..., 4, 4), real
    """
    A = np.asarray(A, dtype=float)
    t = np.asarray(t, dtype=float)[..., None, None]
    l1 = np.asarray(lam2_first, dtype=complex)[..., None, None]
    l2 = np.asarray(lam2_second, dtype=complex)[..., None, None]
    eye = np.eye(4)
    A2 = A @ A

    def branch(lk):
        r = np.sqrt(lk)
        small = np.abs(r * t) < 1e-8
        sinhc = np.where(small, t, np.sinh(r * t) / np.where(small, 1.0, r))
        return np.cosh(r * t) * eye + sinhc * A

    E = ((A2 - l2 * eye) @ branch(l1) - (A2 - l1 * eye) @ branch(l2)) / (l1 - l2)
    return E.real

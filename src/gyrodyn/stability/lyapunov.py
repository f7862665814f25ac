"""Lyapunov's criterion for reciprocal characteristic equations of 4x4 monodromy matrices.

For a Hamiltonian (or time-reversible) 4x4 system the characteristic equation of the
monodromy matrix is reciprocal (Koshlyakov 1959, sect. 3; Lyapunov, "On the stability of
motion in the problem of three bodies")::

    rho^4 + A1 rho^3 + A2 rho^2 + A1 rho + 1 = 0,                               (3.8 ff.)

with the invariants (3.9)-(3.10)::

    A1 = -tr M,   A2 = sum of the six principal 2x2 minors of M.

With ``sigma = rho + 1/rho`` it becomes ``sigma^2 + A1 sigma + (A2 - 2) = 0``; all four
multipliers lie on the unit circle and are distinct iff both roots sigma are real, distinct
and in (-2, 2), i.e. iff (3.8)::

    -2 < A2 < 6,   4 (A2 - 2) < A1^2 < (A2 + 2)^2 / 4.

The verdict is read from these inequalities, never from |rho| <= 1 + tolerance: near the
unit circle the eigenvalues of M are ill-conditioned, the invariants are not.
"""

from __future__ import annotations

import enum

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "ReciprocalVerdict",
    "boundary_distance",
    "boundary_margins",
    "characteristic_coefficients",
    "classify_reciprocal",
    "invariants_of_entries",
    "invariants_uncertainty",
    "lyapunov_region",
    "reciprocal_invariants",
    "reciprocal_multipliers",
    "reciprocity_residual",
    "symplecticity_residual",
    "verdicts",
]


class ReciprocalVerdict(enum.Enum):
    """Stability of a reciprocal 4x4 characteristic equation; the value is the message."""

    STABLE = "stable (Lyapunov, non-asymptotic): four distinct multipliers on the unit circle"
    UNSTABLE_REAL_POSITIVE = "unstable: a real multiplier pair rho, 1/rho > 0 (through rho = +1)"
    UNSTABLE_REAL_NEGATIVE = "unstable: a real multiplier pair rho, 1/rho < 0 (through rho = -1)"
    UNSTABLE_COMPLEX = "unstable: a complex quadruple off the unit circle (Krein collision)"
    UNDECIDED = "on a stability boundary within the numerical error: not decided"

    @property
    def code(self) -> int:
        return list(ReciprocalVerdict).index(self)

    @property
    def stable(self) -> bool:
        return self is ReciprocalVerdict.STABLE


def characteristic_coefficients(M: ArrayLike) -> NDArray:
    """Coefficients ``[1, c1, c2, c3, c4]`` of ``det(rho I - M)`` for 4x4 matrices, batched.

    Newton's identities on the power traces (exact for 4x4, no eigenvalues involved).
    Returns shape ``(..., 5)``.
    """
    M = np.asarray(M, dtype=float)
    M2 = M @ M
    p1 = np.trace(M, axis1=-2, axis2=-1)
    p2 = np.trace(M2, axis1=-2, axis2=-1)
    p3 = np.trace(M2 @ M, axis1=-2, axis2=-1)
    e1 = p1
    e2 = (e1 * p1 - p2) / 2
    e3 = (e2 * p1 - e1 * p2 + p3) / 3
    e4 = np.linalg.det(M)
    return np.stack([np.ones_like(p1), -e1, e2, -e3, e4], axis=-1)


def reciprocal_invariants(M: ArrayLike) -> tuple[NDArray, NDArray]:
    """Lyapunov's invariants ``A1 = -sum x_jj(T)``, ``A2 = sum L_i(T)``, eqs. (3.9)-(3.10).

    Parameters
    ----------
    M : array_like, shape (..., 4, 4)

    Returns
    -------
    A1, A2 : ndarray, shape (...)
    """
    M = np.asarray(M, dtype=float)
    return invariants_of_entries(lambda i, j: M[..., i, j])


def invariants_of_entries(entry):
    """(3.9)-(3.10) from the entries ``entry(i, j)`` of M, over any ring with +, -, *
    (NumPy arrays, python-flint balls, dual numbers): the one transcription of the formulas."""
    A1 = -(entry(0, 0) + entry(1, 1) + entry(2, 2) + entry(3, 3))
    A2 = None
    for i in range(4):
        for j in range(i + 1, 4):
            diag, cross = entry(i, i) * entry(j, j), entry(i, j) * entry(j, i)
            A2 = diag - cross if A2 is None else A2 + diag - cross
    return A1, A2


def invariants_uncertainty(M: ArrayLike, error_estimate: ArrayLike) -> NDArray:
    """How far A1, A2 may be off when M is known to ``error_estimate`` (relative, max-norm).

    A1 is a sum of 4 entries and A2 of 12 products of two: ``12 e max(||M||_max, 1)^2``
    bounds both (``e`` at least 1e-15, the rounding of the entries); the tolerance
    :func:`classify_reciprocal` is given.
    """
    norm = np.max(np.abs(np.asarray(M, dtype=float)), axis=(-2, -1))
    return 12 * np.maximum(error_estimate, 1e-15) * np.maximum(norm, 1.0) ** 2


def lyapunov_region(A1: ArrayLike, A2: ArrayLike) -> NDArray:
    """Lyapunov's stability region (3.8): ``-2 < A2 < 6, 4(A2-2) < A1^2 < (A2+2)^2/4``."""
    A1, A2 = np.asarray(A1), np.asarray(A2)
    return (-2 < A2) & (A2 < 6) & (4 * (A2 - 2) < A1**2) & (A1**2 < (A2 + 2) ** 2 / 4)


def boundary_margins(A1: ArrayLike, A2: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
    """Signed margins of the three boundaries of (3.8), positive inside the region.

    Returns
    -------
    krein : ndarray
        ``A1^2 - 4 (A2 - 2)``: the discriminant in sigma; zero where two multipliers on the
        circle collide (Krein collision), negative for a complex quadruple.
    plus_one : ndarray
        ``A2 + 2 + 2 A1`` = P(1) / 1: zero where a multiplier passes through rho = +1.
    minus_one : ndarray
        ``A2 + 2 - 2 A1`` = P(-1): zero where a multiplier passes through rho = -1.
    """
    A1, A2 = np.asarray(A1), np.asarray(A2)
    return A1**2 - 4 * (A2 - 2), A2 + 2 + 2 * A1, A2 + 2 - 2 * A1


def _segment_distance(px, py, ax, ay, bx, by):
    dx, dy = bx - ax, by - ay
    t = np.clip(((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0)
    return np.hypot(px - (ax + t * dx), py - (ay + t * dy))


def boundary_distance(A1: ArrayLike, A2: ArrayLike) -> NDArray:
    """Euclidean distance in the (A1, A2) plane to the boundary of (3.8); > 0 inside.

    The region is the curvilinear triangle with corners (0, -2), (-4, 6), (4, 6): the segments
    ``A2 = 2|A1| - 2`` (a multiplier through rho = +-1) and the parabola arc
    ``A2 = A1^2/4 + 2``, |A1| <= 4 (Krein collisions). The nearest point of the arc solves
    ``x^3 + (16 - 4 A2) x - 8 A1 = 0`` (roots of the batched companion matrices), clipped to
    the arc; the segments are projected onto directly.
    """
    a = np.asarray(A1, dtype=float)
    b = np.asarray(A2, dtype=float)
    a, b = np.broadcast_arrays(a, b)
    flat_a, flat_b = a.ravel(), b.ravel()
    d_lines = np.minimum(
        _segment_distance(flat_a, flat_b, 0.0, -2.0, 4.0, 6.0),
        _segment_distance(flat_a, flat_b, 0.0, -2.0, -4.0, 6.0),
    )
    finite = np.isfinite(flat_a) & np.isfinite(flat_b)
    comp = np.zeros((flat_a.size, 3, 3))
    comp[:, 1, 0] = comp[:, 2, 1] = 1.0
    comp[:, 0, 1] = -np.where(finite, 16 - 4 * flat_b, 0.0)
    comp[:, 0, 2] = np.where(finite, 8 * flat_a, 0.0)
    roots = np.linalg.eigvals(comp)  # x^3 + p x + q: companion of [1, 0, p, q]
    candidates = np.concatenate(
        [np.clip(roots.real, -4.0, 4.0), np.full((flat_a.size, 2), [-4.0, 4.0])], axis=1
    )
    d_arc = np.min(
        np.hypot(candidates - flat_a[:, None], candidates**2 / 4 + 2 - flat_b[:, None]), axis=1
    )
    d = np.minimum(d_lines, d_arc)
    d = np.where(lyapunov_region(flat_a, flat_b), d, -d)
    return np.where(finite, d, np.nan).reshape(a.shape)


def classify_reciprocal(A1: ArrayLike, A2: ArrayLike, tolerance: ArrayLike = 0.0) -> NDArray:
    """Verdict of (3.8) per point, with the type of instability, as integer codes.

    Parameters
    ----------
    A1, A2 : array_like
    tolerance : array_like
        Absolute uncertainty of A1 and A2. A point whose membership of the region (3.8)
        changes somewhere in the box ``[A1 +- tol] x [A2 +- tol]`` is ``UNDECIDED``.

    Returns
    -------
    ndarray of int8
        :attr:`ReciprocalVerdict.code` per point; :func:`verdicts` maps them to members.
    """
    A1, A2 = np.broadcast_arrays(np.asarray(A1, dtype=float), np.asarray(A2, dtype=float))
    tol = np.asarray(tolerance, dtype=float)
    inside = lyapunov_region(A1, A2)
    flips = np.zeros(A1.shape, dtype=bool)
    for d1 in (-1, 0, 1):
        for d2 in (-1, 0, 1):
            flips |= lyapunov_region(A1 + d1 * tol, A2 + d2 * tol) != inside
    disc = A1**2 - 4 * (A2 - 2)
    sq = np.sqrt(np.abs(disc))
    s_hi, s_lo = (-A1 + sq) / 2, (-A1 - sq) / 2
    V = ReciprocalVerdict
    codes = np.select(
        [flips, inside, disc < 0, s_hi > 2, s_lo < -2],
        [
            V.UNDECIDED.code,
            V.STABLE.code,
            V.UNSTABLE_COMPLEX.code,
            V.UNSTABLE_REAL_POSITIVE.code,
            V.UNSTABLE_REAL_NEGATIVE.code,
        ],
        V.UNDECIDED.code,  # exactly on a boundary
    )
    return codes.astype(np.int8)


def verdicts(codes: ArrayLike) -> NDArray:
    """Map verdict codes to :class:`ReciprocalVerdict` members (object array)."""
    members = np.empty(len(ReciprocalVerdict), dtype=object)
    members[:] = list(ReciprocalVerdict)
    return np.asarray(members[np.asarray(codes, dtype=int)], dtype=object)


def reciprocal_multipliers(A1: ArrayLike, A2: ArrayLike) -> NDArray:
    """The four roots of ``rho^4 + A1 rho^3 + A2 rho^2 + A1 rho + 1``, shape ``(..., 4)``.

    Solved through ``sigma = rho + 1/rho``, which keeps roots on the unit circle exactly
    there (|rho| = 1 to rounding) where (3.8) holds. Each quadratic's smaller root is taken
    from the product of its roots (``sigma1 sigma2 = A2 - 2``, ``rho rho' = 1``), not from a
    difference, so that the small multipliers of a violently unstable point keep their
    relative accuracy.
    """
    A1, A2 = np.broadcast_arrays(np.asarray(A1, dtype=complex), np.asarray(A2, dtype=complex))

    def big_root(b, d):  # the larger root of x^2 - b x + c with discriminant d
        sq = np.sqrt(d)
        flip = (b.real * sq.real + b.imag * sq.imag) < 0
        return (b + np.where(flip, -sq, sq)) / 2

    with np.errstate(divide="ignore", invalid="ignore"):
        s1 = big_root(-A1, A1**2 - 4 * (A2 - 2))
        s2 = np.where(s1 != 0, (A2 - 2) / s1, -A1 - s1)
        roots = []
        for sig in (s1, s2):
            r = big_root(sig, sig**2 - 4)
            roots += [r, 1 / r]
    return np.stack(roots, axis=-1)


def reciprocity_residual(M: ArrayLike) -> NDArray:
    """How far ``det(rho I - M)`` is from reciprocal: ``max(|c1 - c3|, |c4 - 1|)``."""
    c = characteristic_coefficients(M)
    return np.maximum(np.abs(c[..., 1] - c[..., 3]), np.abs(c[..., 4] - 1))


def symplecticity_residual(M: ArrayLike, J: ArrayLike) -> NDArray:
    """``||M^T J M - J||_max / ||J||_max``, zero for a symplectic monodromy matrix."""
    M, J = np.asarray(M, dtype=float), np.asarray(J, dtype=float)
    R = np.swapaxes(M, -1, -2) @ J @ M - J
    return np.max(np.abs(R), axis=(-2, -1)) / np.max(np.abs(J), axis=(-2, -1))

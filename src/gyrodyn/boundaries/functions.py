"""Boundary functions of Floquet stability: scalar functions of the monodromy matrix M that
vanish where a multiplier meets the unit circle's critical points.

A stability boundary in a parameter plane is where the multipliers' configuration changes:

- :attr:`BoundaryKind.PLUS_ONE`: a multiplier passes through +1 (``det(I - M) = 0``);
- :attr:`BoundaryKind.MINUS_ONE`: through -1 (``det(I + M) = 0``);
- :attr:`BoundaryKind.KREIN`: two multipliers on the unit circle collide and leave it (a
  Krein collision of a Hamiltonian system, the discriminant of Lyapunov's sigma-equation);
- :attr:`BoundaryKind.COMPLEX`: a complex pair of a general system crosses the circle
  (``rho_i rho_j = 1``: ``det(I - Lambda^2 M) = 0``, the second exterior power).

Which functions apply is the system's :class:`Structure`:

- reciprocal 4x4 (Lyapunov's criterion (3.8), Koshlyakov 1959 sect. 3): the three margins of
  :func:`~gyrodyn.stability.lyapunov.boundary_margins`, ``A1^2 - 4 (A2 - 2)``,
  ``A2 + 2 + 2 A1 = det(I - M)`` and ``A2 + 2 - 2 A1 = det(I + M)``, positive inside (3.8);
- Hamiltonian 2x2 (det M = 1): ``2 - tr M`` and ``2 + tr M``, positive where |tr M| < 2;
- any other: ``det(I - M)``, ``det(I + M)`` and ``det(I - Lambda^2 M)`` (whose sign is not
  tied to stability: only their zeros are).

Every formula is a polynomial in the entries of M, written once over any ring that has
``+``, ``-`` and ``*``: NumPy arrays (batched) and python-flint balls (the certified points
of :mod:`gyrodyn.boundaries.certified` use the same functions on enclosures of M and of its
parameter derivatives).
"""

from __future__ import annotations

import enum
import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gyrodyn.stability.lyapunov import (
    invariants_of_entries,
    lyapunov_region,
    reciprocal_invariants,
)

__all__ = [
    "BoundaryKind",
    "Structure",
    "boundary_formulas",
    "boundary_values",
    "separates_stability",
    "stable_side",
    "structure_of",
]


class BoundaryKind(enum.Enum):
    """What happens to the multipliers on a boundary curve; the value is the message."""

    PLUS_ONE = "a multiplier passes through +1"
    MINUS_ONE = "a multiplier passes through -1"
    KREIN = "two multipliers collide on the unit circle and leave it (Krein collision)"
    COMPLEX = "a complex pair of multipliers crosses the unit circle"

    @property
    def label(self) -> str:
        """Short name for files and JSON: ``plus-one``, ``minus-one``, ``krein``, ``complex``."""
        return self.name.lower().replace("_", "-")

    @classmethod
    def from_label(cls, label: str) -> BoundaryKind:
        return {k.label: k for k in cls}[label]


@dataclass(frozen=True)
class Structure:
    """What the boundary functions of a system are: its dimension and symmetry.

    Attributes
    ----------
    n : int
        Dimension of the state.
    reciprocal : bool
        The characteristic equation is reciprocal (multipliers in pairs rho, 1/rho).
    """

    n: int
    reciprocal: bool

    @property
    def kinds(self) -> tuple[BoundaryKind, ...]:
        """The boundary functions that apply, in the order of :func:`boundary_values`."""
        K = BoundaryKind
        if self.reciprocal and self.n == 4:
            return (K.PLUS_ONE, K.MINUS_ONE, K.KREIN)
        if self.reciprocal and self.n == 2:
            return (K.PLUS_ONE, K.MINUS_ONE)
        return (K.PLUS_ONE, K.MINUS_ONE, K.COMPLEX)

    @property
    def degrees(self) -> tuple[int, ...]:
        """Each function's degree as a polynomial in the entries of M (its error grows so)."""
        if self.reciprocal and self.n == 4:
            return (2, 2, 2)
        if self.reciprocal and self.n == 2:
            return (1, 1)
        return (self.n, self.n, self.n * (self.n - 1))

    @property
    def stable_positive(self) -> bool:
        """Whether every function is positive on the stable side (reciprocal 4x4 and 2x2)."""
        return self.reciprocal and self.n in (2, 4)

    def describe(self) -> dict:
        return {
            "dimension": self.n,
            "reciprocal": self.reciprocal,
            "kinds": [k.label for k in self.kinds],
        }


def structure_of(n: int, reciprocal: bool) -> Structure:
    """The :class:`Structure` of an n x n system; reciprocal systems of n other than 2 and 4
    are treated as general ones (their zeros of ``det(I -+ M)`` are still boundaries)."""
    return Structure(int(n), bool(reciprocal))


# --- the formulas, over any ring ------------------------------------------------------------


def _det(entry: Callable[[int, int], object], rows: Sequence[int], cols: Sequence[int]):
    """Leibniz's determinant of the submatrix ``rows x cols`` (n <= 4: at most 24 terms)."""
    total = None
    for perm in itertools.permutations(range(len(rows))):
        sign = 1
        for i in range(len(perm)):
            for j in range(i + 1, len(perm)):
                if perm[i] > perm[j]:
                    sign = -sign
        term = None
        for i, pi in enumerate(perm):
            e = entry(rows[i], cols[pi])
            term = e if term is None else term * e
        term = term if sign > 0 else -term
        total = term if total is None else total + term
    return total


def boundary_formulas(structure: Structure, entry: Callable[[int, int], object], one) -> list:
    """The boundary functions of :attr:`Structure.kinds` from the entries of M, over any ring.

    Parameters
    ----------
    structure : Structure
    entry : callable
        ``entry(i, j)`` -> the entry M_ij (array, ball, or any ring element).
    one : ring element
        The unit of the ring (``1.0``, ``arb(1)``), for ``I -+ M``.
    """
    n = structure.n
    K = BoundaryKind
    out = []
    if structure.reciprocal and n == 4:
        A1, A2 = invariants_of_entries(entry)
        two = one + one
        for kind in structure.kinds:
            if kind is K.PLUS_ONE:
                out.append(A2 + two + two * A1)
            elif kind is K.MINUS_ONE:
                out.append(A2 + two - two * A1)
            else:
                out.append(A1 * A1 - two * two * (A2 - two))
        return out
    if structure.reciprocal and n == 2:
        tr = entry(0, 0) + entry(1, 1)
        return [one + one - tr, one + one + tr]
    eye = range(n)

    def shifted(sign):
        return lambda i, j: (one if i == j else 0 * one) - sign * entry(i, j)

    out.append(_det(shifted(+1), eye, eye))
    out.append(_det(shifted(-1), eye, eye))
    pairs = list(itertools.combinations(range(n), 2))

    def wedge(a, b):  # Lambda^2 M: the 2x2 minors, rows pairs[a], columns pairs[b]
        (i, j), (k, m) = pairs[a], pairs[b]
        return entry(i, k) * entry(j, m) - entry(i, m) * entry(j, k)

    def shifted_wedge(a, b):
        return (one if a == b else 0 * one) - wedge(a, b)

    idx = range(len(pairs))
    out.append(_det(shifted_wedge, idx, idx))
    return out


def boundary_values(M: NDArray, structure: Structure) -> NDArray:
    """The boundary functions of a batch of monodromy matrices, shape ``(..., len(kinds))``.

    Reciprocal 4x4 and 2x2 systems use the polynomial forms above; general systems use LU
    determinants (NumPy) of ``I - M``, ``I + M`` and ``I - Lambda^2 M``, equal to the
    polynomial forms and stable for any n.
    """
    M = np.asarray(M, dtype=float)
    n = structure.n
    if M.shape[-2:] != (n, n):
        raise ValueError(f"monodromy of shape {M.shape[-2:]} for a structure of n = {n}")
    if structure.stable_positive:
        vals = boundary_formulas(structure, lambda i, j: M[..., i, j], 1.0)
        return np.stack(vals, axis=-1)
    eye = np.eye(n)
    pairs = list(itertools.combinations(range(n), 2))
    i, j = np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])
    # Lambda^2 M[a, b] = M[i_a, i_b] M[j_a, j_b] - M[i_a, j_b] M[j_a, i_b]
    W = (
        M[..., i[:, None], i[None, :]] * M[..., j[:, None], j[None, :]]
        - M[..., i[:, None], j[None, :]] * M[..., j[:, None], i[None, :]]
    )
    vals = [
        np.linalg.det(eye - M),
        np.linalg.det(eye + M),
        np.linalg.det(np.eye(len(pairs)) - W),
    ]
    return np.stack(vals, axis=-1)


def stable_side(M: NDArray, structure: Structure, tol: float = 1e-9) -> NDArray:
    """Whether each monodromy matrix is (strictly) stable, by the verdict that applies:
    Lyapunov's region (3.8) for reciprocal 4x4, ``|tr M| < 2`` for Hamiltonian 2x2, every
    ``|rho| < 1 + tol`` otherwise. Used on both sides of a traced point: a zero of a boundary
    function is a *stability* boundary only where the two sides differ."""
    M = np.asarray(M, dtype=float)
    if structure.reciprocal and structure.n == 4:
        return lyapunov_region(*reciprocal_invariants(M))
    if structure.reciprocal and structure.n == 2:
        return np.abs(M[..., 0, 0] + M[..., 1, 1]) < 2
    with np.errstate(all="ignore"):
        return np.max(np.abs(np.linalg.eigvals(M)), axis=-1) < 1 + tol


def separates_stability(M: NDArray, structure: Structure, kind: BoundaryKind) -> NDArray:
    """Whether a zero of ``kind`` at M is a *stability* boundary: the multipliers other
    than the critical ones are on the stable side, so that the stable configuration is on
    one side of the curve.

    Reciprocal 4x4: with ``sigma = rho + 1/rho`` the roots of ``sigma^2 + A1 sigma + A2 - 2``,
    the sigma not at +-2 (or the double sigma of a collision) lies in (-2, 2). Hamiltonian
    2x2: always. General: every multiplier but the critical one(s) strictly inside the disc.
    """
    M = np.asarray(M, dtype=float)
    K = BoundaryKind
    if structure.reciprocal and structure.n == 4:
        A1, A2 = reciprocal_invariants(M)
        disc = A1 * A1 - 4 * (A2 - 2)
        if kind is K.KREIN:
            return np.abs(A1 / 2) < 2
        sq = np.sqrt(np.maximum(disc, 0.0))
        s_hi, s_lo = (-A1 + sq) / 2, (-A1 - sq) / 2
        other = s_lo if kind is K.PLUS_ONE else s_hi
        return (disc > 0) & (np.abs(other) < 2)
    if structure.reciprocal and structure.n == 2:
        return np.ones(M.shape[:-2], dtype=bool)
    with np.errstate(all="ignore"):
        lam = np.linalg.eigvals(M)
    target = {K.PLUS_ONE: 1.0, K.MINUS_ONE: -1.0}.get(kind)
    if target is not None:
        dist = np.abs(lam - target)
        drop = 1
    else:  # the complex pair nearest the circle
        dist = np.abs(np.abs(lam) - 1) + (np.abs(lam.imag) == 0) * 1e300
        drop = 2
    order = np.argsort(dist, axis=-1)
    rest = np.take_along_axis(np.abs(lam), order[..., drop:], axis=-1)
    return np.all(rest < 1, axis=-1)

"""Stability certificates from enclosures of monodromy matrices.

Each certificate answers plainly: ``proved``, ``disproved``, or ``undecided`` at the
precision used. Every comparison is a ball comparison that holds for *every* point of the
enclosure (python-flint: ``a < b`` is true only when it is certain).

(a) Reciprocal 4x4 systems (Hamiltonian: ``M^T J M = J``), Lyapunov's criterion (3.8) of
    Koshlyakov 1959: the characteristic equation is ``rho^4 + A1 rho^3 + A2 rho^2 + A1 rho
    + 1`` with ``A1 = -tr M`` and ``A2`` the sum of the principal 2x2 minors (3.9)-(3.10).
    Neutral stability (four distinct multipliers on the unit circle) is proved when the balls
    of A1, A2 lie strictly inside (3.8); instability is proved when they lie strictly in the
    complement of its closure. The reciprocity itself is a property of the equations (a
    constant J with ``A(t)^T J + J A(t) = 0``), not of the enclosure.
(b) General systems: enclosures of the eigenvalues (``acb_mat.eig``, rigorous; Rump's
    method) strictly inside the unit disc prove asymptotic stability.
(c) An enclosed multiplier strictly outside the unit circle proves instability.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from flint import acb_mat, arb, arb_mat

from gyrodyn.errors import InputError
from gyrodyn.stability.lyapunov import invariants_of_entries

__all__ = [
    "Certificate",
    "Verdict",
    "lyapunov_certificate",
    "multiplier_certificate",
    "reciprocal_invariants_ball",
]


class Verdict(enum.Enum):
    """Outcome of a certificate; the value is the word reports use."""

    PROVED = "proved"
    DISPROVED = "disproved"
    UNDECIDED = "undecided"

    @property
    def message(self) -> str:
        return {
            "proved": "proved: the property holds for every point of the enclosure",
            "disproved": "disproved: the property fails for every point of the enclosure",
            "undecided": "undecided at this precision: the enclosure straddles the boundary",
        }[self.value]


@dataclass(frozen=True)
class Certificate:
    """A verdict and the enclosures it was read from.

    Attributes
    ----------
    verdict : Verdict
    property : str
        What was proved or disproved (e.g. "neutral stability (3.8)").
    reason : str
        Which inequalities decided it (or why nothing could be decided).
    A1, A2 : arb or None
        Lyapunov's invariants (certificate (a)).
    multipliers : tuple of acb or None
        Eigenvalue enclosures (certificates (b), (c)).
    monodromy : arb_mat or None
        The enclosure the certificate was read from, where the caller keeps it.
    """

    verdict: Verdict
    property: str
    reason: str
    A1: arb | None = None
    A2: arb | None = None
    multipliers: tuple | None = None
    monodromy: arb_mat | None = None


def reciprocal_invariants_ball(M: arb_mat) -> tuple[arb, arb]:
    """``A1 = -tr M``, ``A2 = sum of principal 2x2 minors``, Koshlyakov 1959 (3.9)-(3.10)."""
    if (M.nrows(), M.ncols()) != (4, 4):
        raise InputError(
            "M", f"a {M.nrows()}x{M.ncols()} matrix", "a 4x4 matrix (Lyapunov's (3.8))"
        )
    return invariants_of_entries(lambda i, j: M[i, j])


def lyapunov_certificate(A1: arb, A2: arb) -> Certificate:
    """Certificate (a): Lyapunov's region (3.8) for balls A1, A2.

    Inside: ``-2 < A2 < 6`` and ``4 (A2 - 2) < A1^2 < (A2 + 2)^2 / 4``. With
    ``sigma = rho + 1/rho`` the equation is ``f(sigma) = sigma^2 + A1 sigma + A2 - 2``;
    instability is certain when ``f`` has complex roots (``A1^2 < 4 (A2 - 2)``: a quadruple
    off the circle), when ``f(2) < 0`` or ``f(-2) < 0`` (a real sigma beyond +-2: a real
    multiplier pair off the circle), or when both real roots lie beyond +-2 (``|A1| > 4``).
    """
    prop = "neutral stability: four distinct multipliers on the unit circle, (3.8)"
    disc = A1 * A1 - 4 * (A2 - 2)
    f_plus, f_minus = A2 + 2 + 2 * A1, A2 + 2 - 2 * A1
    inside = [
        (A2 > -2, "A2 > -2"),
        (A2 < 6, "A2 < 6"),
        (disc > 0, "A1^2 > 4(A2 - 2)"),
        (4 * A1 * A1 < (A2 + 2) ** 2, "A1^2 < (A2 + 2)^2/4"),
    ]
    if all(ok for ok, _ in inside):
        return Certificate(
            Verdict.PROVED, prop, "all of " + ", ".join(t for _, t in inside), A1, A2
        )
    if disc < 0:
        reason = "A1^2 < 4(A2 - 2): a complex quadruple off the unit circle (Krein collision)"
    elif f_plus < 0:
        reason = "A2 + 2 + 2 A1 < 0: a real multiplier pair rho, 1/rho > 0 off the circle"
    elif f_minus < 0:
        reason = "A2 + 2 - 2 A1 < 0: a real multiplier pair rho, 1/rho < 0 off the circle"
    elif disc > 0 and (A1 < -4 or A1 > 4):
        reason = "|A1| > 4 with real sigma roots: a sigma beyond +-2, multipliers off the circle"
    else:
        failed = [t for ok, t in inside if not ok]
        return Certificate(
            Verdict.UNDECIDED,
            prop,
            "not certain: " + ", ".join(failed) + " (the balls straddle a boundary of (3.8))",
            A1,
            A2,
        )
    return Certificate(Verdict.DISPROVED, prop, reason, A1, A2)


def multiplier_certificate(M: arb_mat) -> Certificate:
    """Certificates (b) and (c) from rigorous eigenvalue enclosures of ``M``.

    ``proved``: every enclosed multiplier lies strictly inside the unit disc (asymptotic
    stability); ``disproved``: one lies strictly outside (instability); otherwise
    ``undecided`` (e.g. multipliers on the circle, as for every Hamiltonian system).
    """
    prop = "asymptotic stability: every multiplier strictly inside the unit disc"
    try:
        rho = acb_mat(M).eig(algorithm="rump")
    except (ValueError, ArithmeticError) as exc:  # overlapping or unresolvable eigenvalues
        return Certificate(Verdict.UNDECIDED, prop, f"no eigenvalue enclosure: {exc}")
    absolute = [abs(r) for r in rho]
    if all(a < 1 for a in absolute):
        return Certificate(Verdict.PROVED, prop, "every |rho| < 1", multipliers=tuple(rho))
    if any(a > 1 for a in absolute):
        return Certificate(
            Verdict.DISPROVED, prop, "a multiplier with |rho| > 1: unstable", multipliers=tuple(rho)
        )
    return Certificate(
        Verdict.UNDECIDED, prop, "some |rho| enclosure contains 1", multipliers=tuple(rho)
    )

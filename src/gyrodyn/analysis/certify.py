"""Proofs of stability of the two-rotor gyrocompass on circulations (Koshlyakov 1959).

The perturbed-motion equations (4.5) (or (2.3) with (3.4)/(3.5)) are written in ball
arithmetic, their monodromy matrix over one circulation is enclosed
(:func:`gyrodyn.bounds.validated.enclose_monodromy`), and Lyapunov's criterion (3.8) is
checked on the enclosures of A1, A2: the verdict holds for every parameter point of the box
(latitude, speed, circulation period, initial course, Pl, s, 2B), not only for the
midpoint. The equations are Hamiltonian with the constant form of
:func:`~gyrodyn.models.two_rotor_gyrocompass.symplectic_form_tuned` for every Omega(t) and
p(t), so the characteristic equation is reciprocal and (3.8) decides.

The equations are not transcribed here: A(t) is the formulas of
:mod:`~gyrodyn.models.two_rotor_gyrocompass.formulas` (the entries of (2.3)/(4.5), sin^2(eps0),
p^2, Omega) that the NumPy model evaluates too, called with balls and :data:`BALL_MATH`
(the ball entries of (4.5), :func:`simplified_entries`, live with the model in
:mod:`~gyrodyn.models.two_rotor_gyrocompass.balls`).

Circulations to port: course ``c(t) = c0 - w t`` with ``w = 2 pi / T``, so
``v_N = v cos(c0 - w t)``, ``v_E = v sin(c0 - w t)`` and ``a_N = v w sin(c0 - w t)``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field, replace

import numpy as np
from flint import arb, arb_mat, ctx

from gyrodyn.bounds.validated.boxes import BoxResult, prove_over_box
from gyrodyn.bounds.validated.certificates import (
    Certificate,
    Verdict,
    lyapunov_certificate,
    reciprocal_invariants_ball,
)
from gyrodyn.bounds.validated.decimals import decimal_interval
from gyrodyn.bounds.validated.linear import (
    BallAnalyticSystem,
    BallTrigSystem,
    enclose_monodromy,
    enclose_monodromy_sensitivity,
    max_width,
)
from gyrodyn.constants.earth import EARTH, Earth
from gyrodyn.errors import InputError
from gyrodyn.models.two_rotor_gyrocompass import PAPER_POINT
from gyrodyn.models.two_rotor_gyrocompass.balls import BALL_MATH, simplified_entries
from gyrodyn.models.two_rotor_gyrocompass.balls import coupling_rows as _coupling
from gyrodyn.models.two_rotor_gyrocompass.balls import earth_balls as _earth_balls
from gyrodyn.models.two_rotor_gyrocompass.balls import tuned_rows as _tuned
from gyrodyn.models.two_rotor_gyrocompass.formulas import (
    high_latitude_mu,
    high_latitude_rate_amplitude,
    p_squared,
    tuned_kinematics,
)
from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR, TWO_ROTOR_SPACE

__all__ = [
    "PARAMETERS",
    "TwoRotorCertificate",
    "certify_two_rotor",
    "high_latitude_ball_system",
    "two_rotor_ball_system",
]

#: Box parameters (SI) and their defaults: Koshlyakov 1959, sect. 4.
PARAMETERS = dict(PAPER_POINT)


def high_latitude_ball_system(
    latitude: arb, earth_rate: arb, nu2: arb, p2: arb, Omega0_sq: arb, period: arb
) -> BallTrigSystem:
    """(4.5) from its own parameters (the paper's printed p^2, Omega0^2, nu^2), in balls.

    As :class:`~gyrodyn.models.two_rotor_gyrocompass.HighLatitudeCompass.from_paper`:
    ``Omega(t) = -mu w sin(w t)`` with ``mu = (pi/2) Omega0 / w`` (4.8), ``w = 2 pi / T``.
    """
    w = 2 * arb.pi() / period
    mu = high_latitude_mu(Omega0_sq, w, BALL_MATH)
    A0 = _tuned(latitude, earth_rate, nu2, p2, arb(0))
    G = arb_mat(_coupling(latitude))
    S = G * high_latitude_rate_amplitude(mu, w)
    return BallTrigSystem(arb_mat(A0), (arb_mat(4, 4),), (S,), w, "(4.5)")


def two_rotor_ball_system(
    p: Mapping[str, arb], form: str = "simplified", earth: Earth = EARTH
) -> BallTrigSystem | BallAnalyticSystem:
    """The perturbed-motion equations on a circulation to port, in ball arithmetic.

    Parameters
    ----------
    p : mapping name -> arb
        ``latitude`` (rad), ``speed`` (m/s), ``circulation-period`` (s), ``initial-course``
        (rad), ``Pl``, ``s`` (N m), ``2B`` (N m s): balls (every point of them is covered).
    form : {"simplified", "exact"}
        (4.5), a trigonometric polynomial; or (2.3) with (3.4)/(3.5), analytic in t.
    """
    if form == "simplified":
        e = simplified_entries(p, earth)
        return BallTrigSystem(
            arb_mat(e.A0), (arb_mat(e.cos[0]),), (arb_mat(e.sin[0]),), e.omega,
            "Koshlyakov 1959 (4.5)",
        )  # fmt: skip
    if form == "exact":
        u, R, g = _earth_balls(earth)
        phi, v, T, c0 = p["latitude"], p["speed"], p["circulation-period"], p["initial-course"]
        Pl, stiff, B2 = p["Pl"], p["s"], p["2B"]
        w = 2 * arb.pi() / T
        nu2 = g / R

        def A(t):
            course = c0 - w * t
            v_n, v_e = v * course.cos(), v * course.sin()
            a_n, a_e = v * w * course.sin(), -v * w * course.cos()
            sin2, Omega = tuned_kinematics(phi, v_n, v_e, a_n, a_e, u, R, BALL_MATH)
            return _tuned(phi, u, nu2, p_squared(Pl, stiff, B2, sin2), Omega)

        return BallAnalyticSystem(A, 4, w, "Koshlyakov 1959 (2.3) with (3.4)/(3.5)")
    raise InputError("--form", f"got {form!r}", "simplified or exact")


def _centered_invariants(p: Mapping[str, arb], prec: int, earth: Earth):
    """A1, A2 over the box by the mean-value form: their value at the box's midpoint plus the
    enclosed gradient times the half-widths (much tighter than A1, A2 of M(box)).

    Every parameter with a width gets a gradient term: one left out would make it unsound.
    """
    names = [k for k, x in p.items() if x.rad() > 0]
    mid = {k: arb(x.mid()) if k in names else x for k, x in p.items()}
    M_mid = enclose_monodromy(two_rotor_ball_system(mid, "simplified", earth), prec=prec).matrix
    A1, A2 = reciprocal_invariants_ball(M_mid)
    M, dM, _ = enclose_monodromy_sensitivity(
        lambda q: simplified_entries(q, earth), dict(p), names, prec=prec
    )
    for name, D in zip(names, dM, strict=True):
        delta = p[name] - mid[name]
        dA1 = -(D[0, 0] + D[1, 1] + D[2, 2] + D[3, 3])
        dA2 = arb(0)
        for i in range(4):
            for j in range(i + 1, 4):
                dA2 += D[i, i] * M[j, j] + M[i, i] * D[j, j] - D[i, j] * M[j, i] - M[i, j] * D[j, i]
        A1 += dA1 * delta
        A2 += dA2 * delta
    B1, B2 = reciprocal_invariants_ball(M)
    return A1.intersection(B1), A2.intersection(B2), M


@dataclass(frozen=True)
class TwoRotorCertificate:
    """The stability proof (or disproof) over a box of the two-rotor compass's parameters.

    Attributes
    ----------
    verdict : Verdict
        "proved", "disproved" or "undecided" for the whole box.
    box : dict name -> (lo, hi)
        SI values.
    form : str
    A1, A2 : arb
        Hulls of Lyapunov's invariants over the pieces.
    monodromy : arb_mat
        Enclosure of the monodromy matrix of the first piece (the whole box when undivided).
    monodromy_width : float
        Largest entry diameter over the pieces.
    precision_bits : int
    pieces : int
    seconds : float
    reason : str
    details : BoxResult
    """

    verdict: Verdict
    box: dict
    form: str
    A1: arb
    A2: arb
    monodromy: arb_mat
    monodromy_width: float
    precision_bits: int
    pieces: int
    seconds: float
    reason: str
    details: BoxResult = field(repr=False)

    def to_dict(self) -> dict:
        """JSON-ready: intervals as [lo, hi] decimal strings rounded outward."""
        return {
            "verdict": self.verdict.value,
            "message": self.verdict.message,
            "property": "neutral stability, Lyapunov's criterion (3.8), Koshlyakov 1959",
            "reason": self.reason,
            "form": self.form,
            "box_si": {k: list(v) for k, v in self.box.items()},
            "A1": decimal_interval(self.A1),
            "A2": decimal_interval(self.A2),
            "monodromy": [
                [decimal_interval(self.monodromy[i, j]) for j in range(4)] for i in range(4)
            ],
            "monodromy_width": self.monodromy_width,
            "precision_bits": self.precision_bits,
            "pieces": self.pieces,
            "undecided_pieces": len(self.details.undecided),
            "seconds": self.seconds,
        }

    def __repr__(self) -> str:
        a1, a2 = decimal_interval(self.A1, 12), decimal_interval(self.A2, 12)
        return (
            f"TwoRotorCertificate({self.verdict.value}, form {self.form}, {self.pieces} "
            f"piece(s), {self.precision_bits} bits, {self.seconds:.3g} s)\n"
            f"  A1 in [{a1[0]}, {a1[1]}], A2 in [{a2[0]}, {a2[1]}]\n"
            f"  monodromy width {self.monodromy_width:.3g}; {self.reason}"
        )


def _check(form: str, prec: int, earth: Earth):
    def check(p: Mapping[str, arb]) -> Certificate:
        old = ctx.prec
        ctx.prec = prec
        try:
            if form == "simplified" and any(b.rad() > 0 for b in p.values()):
                A1, A2, M = _centered_invariants(p, prec, earth)
            else:
                try:
                    M = enclose_monodromy(two_rotor_ball_system(p, form, earth), prec=prec)
                except (ValueError, ZeroDivisionError):  # a ball of A's denominator holds 0
                    raise InputError(
                        "speed / latitude",
                        "over a step the balls of sin^2(eps0) (2.2) or R u cos(phi) + v_E "
                        "reach 0: the compass is too close to having no equilibrium",
                        "a slower ship or a lower latitude",
                        "The simplified form (4.5) has no such limit",
                    ) from None
                M = M.matrix
                A1, A2 = reciprocal_invariants_ball(M)
            return replace(lyapunov_certificate(A1, A2), monodromy=M)
        finally:
            ctx.prec = old

    return check


def certify_two_rotor(
    box: Mapping[str, float | tuple[float, float]] | None = None,
    *,
    form: str = "simplified",
    prec: int = 53,
    max_depth: int = 6,
    max_pieces: int = 256,
    earth: Earth = EARTH,
) -> TwoRotorCertificate:
    """Prove (or disprove) Lyapunov stability (3.8) for every point of a parameter box.

    Parameters
    ----------
    box : mapping name -> value or (lo, hi), SI
        Keys of :data:`PARAMETERS`; the others take the paper's values (sect. 4).
    form : {"simplified", "exact"}
    prec : int
        Bits of the ball arithmetic; an undecided point may be decided at a higher one.
    max_depth, max_pieces : int
        Subdivision limits (:func:`~gyrodyn.bounds.validated.prove_over_box`).

    Returns
    -------
    TwoRotorCertificate
    """
    t0 = time.perf_counter()
    for name in box or {}:
        TWO_ROTOR_SPACE[name]  # an unknown name raises, listing the known ones
    full = {}
    for k, default in PARAMETERS.items():
        value = (box or {}).get(k, default)
        lo, hi = (value, value) if isinstance(value, int | float) else value
        full[k] = (float(lo), float(hi))
    _validate(full, form, earth)
    result = prove_over_box(_check(form, prec, earth), full, max_depth=max_depth,
                            max_pieces=max_pieces)  # fmt: skip
    matrices = [c.monodromy for _, c in result.pieces]
    A1 = A2 = None
    for _, cert in result.pieces:
        A1 = cert.A1 if A1 is None else A1.union(cert.A1)
        A2 = cert.A2 if A2 is None else A2.union(cert.A2)
    reasons = {c.reason for _, c in result.pieces}
    reason = reasons.pop() if len(reasons) == 1 else f"{len(result.pieces)} pieces, see details"
    return TwoRotorCertificate(
        result.verdict,
        full,
        form,
        A1,
        A2,
        matrices[0],
        max(max_width(M) for M in matrices),
        prec,
        len(result.pieces),
        time.perf_counter() - t0,
        reason,
        result,
    )


def _validate(box: dict, form: str, earth: Earth) -> None:
    """The float commands' checks on the box's end points (the model's parameter space: a
    proof is never given for an input that chart or floquet refuse), and certify's own."""
    ends = {k: np.array(v, dtype=float) for k, v in box.items()}
    TWO_ROTOR_SPACE.validate(ends)
    TWO_ROTOR.check(ends, form=form)
    (lat_lo, lat_hi) = box["latitude"]
    if not (0 < lat_lo <= lat_hi):
        raise InputError(
            "latitude",
            f"range {math.degrees(lat_lo):.6g}..{math.degrees(lat_hi):.6g} deg",
            "0 deg < latitude < 90 deg (northern latitudes)",
            "The certificates are written for circulations in the northern hemisphere",
        )
    v_max = box["speed"][1]
    east_max = earth.equatorial_speed_m_s * math.cos(lat_lo) + v_max
    if form == "exact" and east_max >= earth.equatorial_speed_m_s:
        raise InputError(
            "speed",
            f"up to {v_max:.6g} m/s: the absolute speed reaches R u, cos(eps0) = 1 (2.2)",
            "a ship slow enough for the compass to settle",
        )

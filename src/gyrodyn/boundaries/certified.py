"""Certified boundary points and verdicts: a Krawczyk step over validated monodromies.

A traced boundary point is a float; this module proves that a true zero of the boundary
function lies within a stated, tiny interval of it, or says that it could not.

On the line through the point parallel to one axis (the parameter ``p``, the other held at
its float value), the boundary function ``g(p)`` of
:mod:`~gyrodyn.boundaries.functions` is a polynomial in the entries of the monodromy matrix
M(p). With ``X = [c - r, c + r]`` around the float point c, a float ``C`` (the reciprocal of
the midpoint of g' over X: any real C is sound, this one makes the step contract) and
enclosures of ``g(c)`` and of ``g'`` over all of X, the Krawczyk operator (R. Krawczyk 1969,
"Newton-Algorithmen zur Bestimmung von Nullstellen mit Fehlerschranken", *Computing* 4,
187-201; R. E. Moore, *Interval Analysis*, 1966)

    K(X) = c - C g(c) + (1 - C g'(X)) (X - c)

contains ``k(x) = x - C g(x)`` for every x in X (the mean value theorem). If K(X) lies in the
interior of X, then k maps X into itself, so it has a fixed point (Brouwer): a zero of g in X;
and ``|1 - C g'| < 1`` on X (implied, and checked), so ``C g' > 0``: g is strictly monotone on
X and the zero is unique. Every zero of g in X also lies in K(X), so ``K(X) ∩ X`` encloses it.

The enclosures come from the validated machinery of :mod:`gyrodyn.bounds.validated.linear`:
``g(c)`` from the monodromy of the model's ball entries at the point (contract item 8 of
:class:`~gyrodyn.stability.model.PeriodicModel`), ``g'(X)`` from the augmented variational
system over the box X (:func:`~gyrodyn.bounds.validated.linear.enclose_monodromy_sensitivity`:
M and dM/dp for every p in X). The derivative of g is taken by the same formula as g,
:func:`~gyrodyn.boundaries.functions.boundary_formulas`, evaluated over :class:`Dual` numbers
``(M_ij, dM_ij/dp)``: one formula, no second transcription.

:func:`certify_interior` proves the stability verdict at one point: Lyapunov's criterion
(3.8) for reciprocal 4x4 systems (Koshlyakov 1959), ``|tr M| < 2`` or ``> 2`` for Hamiltonian
2x2 systems (det M = 1 exactly when tr A(t) = 0, by Liouville's formula), and rigorous
eigenvalue enclosures otherwise.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from contextlib import contextmanager
from dataclasses import dataclass, replace

import numpy as np
from flint import arb, arb_mat, ctx
from numpy.typing import NDArray

from gyrodyn.boundaries.functions import BoundaryKind, boundary_formulas
from gyrodyn.boundaries.problem import BoundaryProblem
from gyrodyn.bounds.validated.certificates import (
    Certificate,
    Verdict,
    lyapunov_certificate,
    multiplier_certificate,
    reciprocal_invariants_ball,
)
from gyrodyn.bounds.validated.decimals import decimal_interval
from gyrodyn.bounds.validated.linear import (
    BallTrigSystem,
    TrigEntries,
    enclose_monodromy,
    enclose_monodromy_sensitivity,
)
from gyrodyn.errors import InputError

__all__ = [
    "DEFAULT_RADIUS",
    "CertifiedPoint",
    "Dual",
    "boundary_and_slope",
    "certify_curves",
    "certify_interior",
    "certify_point",
    "check_certifiable",
]

#: Default half-width of the Krawczyk interval, as a fraction of the axis' range (scaled):
#: wide enough to hold the true zero next to a float point traced to ~1e-10, narrow enough
#: that g' barely varies over it (the step contracts by about |g''/g'| r).
DEFAULT_RADIUS = 1e-8

#: The radii tried, as multiples of the first: a wider interval when the zero lies outside
#: the first, a narrower one when g' varies too much over it.
RADIUS_FACTORS = (1.0, 10.0, 0.1)

#: Largest dimension of a general (non-reciprocal) system whose functions are certified: the
#: complex-pair function is a Leibniz determinant of Lambda^2 M, (n(n-1)/2)! terms.
MAX_GENERAL_DIMENSION = 4


# --- the dual numbers --------------------------------------------------------------------


class Dual:
    """A dual number ``value + slope eps`` (``eps^2 = 0``) over python-flint balls.

    The ring of first-order automatic differentiation: a polynomial evaluated on
    ``(M_ij, dM_ij/dp)`` gives its value and its derivative along p. Only ``+``, ``-`` and
    ``*`` (and integers or balls as constants), all that
    :func:`~gyrodyn.boundaries.functions.boundary_formulas` needs.

    Parameters
    ----------
    value, slope : arb
    """

    __slots__ = ("slope", "value")

    def __init__(self, value, slope=None) -> None:
        self.value = arb(value)
        self.slope = arb(0) if slope is None else arb(slope)

    @staticmethod
    def _lift(other) -> Dual:
        if isinstance(other, Dual):
            return other
        if isinstance(other, int | arb):
            return Dual(other)
        return NotImplemented

    def __add__(self, other):
        o = self._lift(other)
        if o is NotImplemented:
            return o
        return Dual(self.value + o.value, self.slope + o.slope)

    __radd__ = __add__

    def __sub__(self, other):
        o = self._lift(other)
        if o is NotImplemented:
            return o
        return Dual(self.value - o.value, self.slope - o.slope)

    def __rsub__(self, other):
        o = self._lift(other)
        if o is NotImplemented:
            return o
        return o - self

    def __mul__(self, other):
        o = self._lift(other)
        if o is NotImplemented:
            return o
        return Dual(self.value * o.value, self.value * o.slope + self.slope * o.value)

    __rmul__ = __mul__

    def __neg__(self):
        return Dual(-self.value, -self.slope)

    def __repr__(self) -> str:
        return f"Dual({self.value}, {self.slope})"


def boundary_and_slope(problem: BoundaryProblem, M: arb_mat, dM: arb_mat) -> list[Dual]:
    """The boundary functions of ``problem.kinds`` and their derivatives along a parameter.

    Parameters
    ----------
    problem : BoundaryProblem
    M, dM : arb_mat (n, n)
        Enclosures of the monodromy matrix and of its derivative by the parameter.

    Returns
    -------
    list of Dual
        ``(g_k, dg_k/dp)`` per kind, enclosures (the chain rule through the polynomial
        formulas of :func:`~gyrodyn.boundaries.functions.boundary_formulas`).
    """
    return boundary_formulas(problem.structure, lambda i, j: Dual(M[i, j], dM[i, j]), Dual(arb(1)))


# --- the result ----------------------------------------------------------------------------


@dataclass(frozen=True)
class CertifiedPoint:
    """A boundary point enclosed by a Krawczyk step (or the reason it could not be).

    Attributes
    ----------
    kind : BoundaryKind
        The boundary function whose zero is enclosed.
    along : {"x", "y"}
        The coordinate the enclosure is on; the other is held at its float value.
    x, y : float or (float, float)
        SI values: the held coordinate as a float, the other as ``(lo, hi)`` rounded outward
        when proved (the float point when not).
    proved : bool
        True iff K(X) lies in the interior of X: a zero of the function exists in the
        enclosure and is the only one in X.
    reason : str
    width_si : float
        ``hi - lo`` of the enclosure (SI; ``nan`` when not proved).
    enclosure : arb or None
        ``K(X) ∩ X`` (SI), when proved.
    point_si : (float, float)
        The float point (x, y) started from.
    radius_si : float
        Half-width of the last X tried (SI).
    residual : arb or None
        Enclosure of g at the float point.
    precision_bits : int
    seconds : float
    """

    kind: BoundaryKind
    along: str
    x: float | tuple[float, float]
    y: float | tuple[float, float]
    proved: bool
    reason: str
    width_si: float
    enclosure: arb | None
    point_si: tuple[float, float]
    radius_si: float
    residual: arb | None
    precision_bits: int
    seconds: float

    def to_dict(self) -> dict:
        """JSON-ready (SI; intervals as ``[lo, hi]`` floats rounded outward)."""
        return {
            "kind": self.kind.label,
            "message": self.kind.value,
            "along": self.along,
            "x": list(self.x) if isinstance(self.x, tuple) else self.x,
            "y": list(self.y) if isinstance(self.y, tuple) else self.y,
            "proved": self.proved,
            "reason": self.reason,
            "width_si": self.width_si,
            "enclosure": None if self.enclosure is None else decimal_interval(self.enclosure),
            "point_si": list(self.point_si),
            "radius_si": self.radius_si,
            "residual": None if self.residual is None else decimal_interval(self.residual),
            "precision_bits": self.precision_bits,
            "seconds": self.seconds,
        }


# --- helpers ---------------------------------------------------------------------------------


@contextmanager
def _precision(prec: int):
    old = ctx.prec
    ctx.prec = int(prec)
    try:
        yield
    finally:
        ctx.prec = old


def _float_down(x: arb) -> float:
    lo = x.lower()
    f = float(lo)
    return math.nextafter(f, -math.inf) if arb(f) > lo else f


def _float_up(x: arb) -> float:
    hi = x.upper()
    f = float(hi)
    return math.nextafter(f, math.inf) if arb(f) < hi else f


def _point_balls(problem: BoundaryProblem, u: float, v: float) -> dict[str, arb]:
    """Every parameter at the scaled point, as exact balls of its float SI value."""
    params = problem.parameters(np.array([u], dtype=float), np.array([v], dtype=float))
    return {k: arb(float(np.ravel(x)[0])) for k, x in params.items()}


def _builder(problem: BoundaryProblem) -> Callable[[dict], TrigEntries]:
    model, choices = problem.model, dict(problem.choices)
    return lambda params: model.ball_entries(params, **choices)


def _ball_system(entries: TrigEntries, name: str) -> BallTrigSystem:
    return BallTrigSystem(
        arb_mat(entries.A0),
        tuple(arb_mat(C) for C in entries.cos),
        tuple(arb_mat(S) for S in entries.sin),
        arb(entries.omega),
        name,
    )


def _kind_index(problem: BoundaryProblem, given) -> tuple[BoundaryKind, int]:
    """The kind and its index in ``problem.kinds`` from a kind, its label or its index."""
    kinds, kind = problem.kinds, given
    if isinstance(given, str):
        kind = {k.label: k for k in BoundaryKind}.get(given)
    if isinstance(given, int) and not isinstance(given, bool) and 0 <= given < len(kinds):
        return kinds[given], given
    if kind not in kinds:
        allowed = "one of " + ", ".join(k.label for k in kinds)
        raise InputError("kind", f"got {given!r}, not a boundary of this system", allowed)
    return kind, kinds.index(kind)


def _check_dimension(problem: BoundaryProblem) -> None:
    s = problem.structure
    if not s.stable_positive and s.n > MAX_GENERAL_DIMENSION:
        raise InputError(
            "system",
            f"a general (non-reciprocal) system of dimension {s.n}: its certified boundary "
            "functions are Leibniz determinants of (n(n-1)/2)! terms",
            f"n <= {MAX_GENERAL_DIMENSION}, or a reciprocal (Hamiltonian) 2x2 or 4x4 system",
        )


def _slopes(problem: BoundaryProblem, indices, u, v) -> tuple[NDArray, NDArray, NDArray]:
    """Float error and scaled partial derivatives of each point's function, one batch.

    Returns ``(error, dg/du, dg/dv)``, arrays over the points (central differences of step
    1e-6, one-sided at the square's edges).
    """
    u, v = np.atleast_1d(np.asarray(u, float)), np.atleast_1d(np.asarray(v, float))
    idx, m, h = np.broadcast_to(np.asarray(indices, int), u.shape), u.size, 1e-6
    U = np.stack([u, np.minimum(u + h, 1.0), np.maximum(u - h, 0.0), u, u])
    V = np.stack([v, v, v, np.minimum(v + h, 1.0), np.maximum(v - h, 0.0)])
    ev = problem.evaluate(U.ravel(), V.ravel())
    pick = np.arange(m)
    g = ev.values.reshape(5, m, -1)[:, pick, idx]
    err = ev.error.reshape(5, m, -1)[0, pick, idx]
    with np.errstate(all="ignore"):
        return err, (g[1] - g[2]) / (U[1] - U[2]), (g[3] - g[4]) / (V[3] - V[4])


def _plan(problem, along, radius_si, err, du, dv) -> tuple[str, float]:
    """The coordinate and the radius of a step (the defaults of :func:`certify_point`)."""
    if along is None:
        along = "y" if abs(dv) > abs(du) else "x"  # nan compares false: x
    if along not in ("x", "y"):
        raise InputError("along", f"got {along!r}", "x or y")
    _, lo, hi = problem.x if along == "x" else problem.y
    span = abs(hi - lo)
    if radius_si is None:
        slope_si = (dv if along == "y" else du) / span
        own = 10 * err / abs(slope_si) if slope_si and math.isfinite(slope_si) else 0.0
        radius_si = max(DEFAULT_RADIUS * span, own if math.isfinite(own) else 0.0)
    radius_si = float(radius_si)
    if not (radius_si > 0 and math.isfinite(radius_si)):
        raise InputError("radius", f"got {radius_si!r}", "a finite radius > 0 (SI)")
    return along, radius_si


# --- the Krawczyk step -------------------------------------------------------------------------


def certify_point(
    problem: BoundaryProblem,
    kind: BoundaryKind | str | int,
    u: float,
    v: float,
    *,
    along: str | None = None,
    radius_si: float | None = None,
    prec: int = 53,
) -> CertifiedPoint:
    """Enclose the zero of one boundary function next to a float point by a Krawczyk step.

    On the line through ``(u, v)`` along the parameter ``along`` (the other held at its
    float value), with ``X = [c - r, c + r]`` around the point's SI coordinate c,
    ``C = 1 / mid g'(X)`` (a float) and

        K(X) = c - C g(c) + (1 - C g'(X)) (X - c),

    the zero is proved (it exists in X and is unique there) iff K(X) lies in the interior
    of X; ``K(X) ∩ X`` is then returned as its enclosure (R. Krawczyk 1969, *Computing* 4,
    187-201; R. E. Moore, *Interval Analysis*, 1966). ``g(c)`` is enclosed from the validated
    monodromy at the point, ``g'(X)`` from the monodromy and its parameter derivative over the
    whole box X (:func:`~gyrodyn.bounds.validated.linear.enclose_monodromy_sensitivity`) through
    :func:`boundary_and_slope`. When the step fails at the radius r, it is tried at 10 r and
    r / 10 (:data:`RADIUS_FACTORS`); ``proved`` is True only for a step that succeeded.

    Parameters
    ----------
    problem : BoundaryProblem
        Its model must have ball entries (contract item 8 of
        :class:`~gyrodyn.stability.model.PeriodicModel`).
    kind : BoundaryKind, its label, or its index in ``problem.kinds``
    u, v : float
        Scaled coordinates of the float boundary point (in [0, 1]).
    along : {"x", "y"}, optional
        The coordinate to enclose; default: the one along which the function changes faster
        (larger |partial derivative| in scaled coordinates, from the float functions), so
        that the line crosses the curve most steeply.
    radius_si : float, optional
        r, in the SI unit of the ``along`` parameter; default: the larger of
        :data:`DEFAULT_RADIUS` times that axis' range and ten times the float point's own
        error (the float function's error over its slope).
    prec : int
        Bits of the ball arithmetic (53 and up).

    Returns
    -------
    CertifiedPoint

    Raises
    ------
    InputError
        A model without ball entries, an unknown kind or ``along``, or a radius that is not
        positive.
    """
    t0 = time.perf_counter()
    kind, index = _kind_index(problem, kind)
    _check_dimension(problem)
    u, v = float(u), float(v)
    err = du = dv = math.nan
    if along is None or radius_si is None:
        err, du, dv = (float(a[0]) for a in _slopes(problem, index, u, v))
    along, radius_si = _plan(problem, along, radius_si, err, du, dv)
    return _krawczyk(problem, kind, index, u, v, along, radius_si, prec, t0)


def _krawczyk(problem, kind, index, u, v, along, radius_si, prec, t0) -> CertifiedPoint:
    """The step of :func:`certify_point` with its coordinate and radius chosen."""
    name = (problem.x if along == "x" else problem.y)[0]
    xs, ys = (float(w) for w in problem.to_si(u, v))
    c = xs if along == "x" else ys
    build = _builder(problem)

    def result(proved, reason, enclosure=None, residual=None, r=radius_si):
        if proved:
            interval = (_float_down(enclosure), _float_up(enclosure))
            width = interval[1] - interval[0]
        else:
            interval, width = c, math.nan
        x, y = (interval, ys) if along == "x" else (xs, interval)
        return CertifiedPoint(kind, along, x, y, proved, reason, width, enclosure, (xs, ys),
                              r, residual, int(prec), time.perf_counter() - t0)  # fmt: skip

    with _precision(prec):
        base = _point_balls(problem, u, v)
        entries = build(base)  # a model without ball entries raises here
        try:
            M = enclose_monodromy(_ball_system(entries, problem.model.name), prec=prec).matrix
        except (InputError, ValueError, ZeroDivisionError) as exc:
            return result(False, f"no validated monodromy at the point: {exc}")
        g_c = boundary_formulas(problem.structure, lambda i, j: M[i, j], arb(1))[index]
        if not g_c.is_finite():
            return result(False, "the enclosure of g at the point is not finite", None, g_c)
        reasons = []
        r = radius_si
        for factor in RADIUS_FACTORS:
            r = radius_si * factor
            X = arb(c, r)
            box = dict(base)
            box[name] = X
            try:
                M_X, dM_X, _ = enclose_monodromy_sensitivity(build, box, [name], prec=prec)
            except (InputError, ValueError, ZeroDivisionError) as exc:
                reasons.append(f"r = {r:.3g}: no validated sensitivity over X ({exc})")
                continue
            slope = boundary_and_slope(problem, M_X, dM_X[0])[index].slope
            mid = float(slope.mid())
            if not (slope.is_finite() and mid != 0 and math.isfinite(mid)):
                reasons.append(f"r = {r:.3g}: g' over X is {slope}, no Newton step")
                continue
            C = arb(1.0 / mid)  # any real C is sound; the float is exact as a ball
            contraction = 1 - C * slope
            K = c - C * g_c + contraction * (X - c)
            if X.contains_interior(K) and abs(contraction) < 1:
                return result(
                    True,
                    f"K(X) inside the interior of X = {c!r} +- {r:.3g} (Krawczyk 1969): a "
                    f"unique zero of {kind.label} in X; |1 - C g'(X)| <= "
                    f"{float(abs(contraction).upper()):.3g}",
                    K.intersection(X),
                    g_c,
                    r,
                )
            if not abs(contraction) < 1:
                why = f"|1 - C g'(X)| reaches {float(abs(contraction).upper()):.3g} >= 1"
            else:
                why = "K(X) leaves X: the zero is not within r of the point"
            reasons.append(f"r = {r:.3g}: {why}")
        return result(False, "not proved: " + "; ".join(reasons), None, g_c, r)


def check_certifiable(problem: BoundaryProblem) -> None:
    """Refuse, before any work, a problem whose points cannot be certified.

    Raises
    ------
    InputError
        The model has no ball entries for these choices (contract item 8 of
        :class:`~gyrodyn.stability.model.PeriodicModel`), or a general system is too large.
    """
    _check_dimension(problem)
    with _precision(53):
        _builder(problem)(_point_balls(problem, 0.5, 0.5))


def certify_curves(problem: BoundaryProblem, curves, *, prec: int = 53) -> list[list]:
    """Certify every point of traced curves (:func:`certify_point` on each), in place.

    The coordinates and radii of all the steps come from one batched float evaluation.

    Parameters
    ----------
    problem : BoundaryProblem
    curves : list of BoundaryCurve
        Each with ``kind``, ``u``, ``v``; their ``certified`` (bool per point) and
        ``enclosure`` (``(m, 4)``: ``x_lo, x_hi, y_lo, y_hi`` in SI, the held coordinate as
        lo = hi, ``nan`` where not proved) are set.
    prec : int

    Returns
    -------
    list of list of CertifiedPoint
        Per curve, per point.
    """
    _check_dimension(problem)
    if not curves:
        return []
    indices = np.concatenate(
        [np.full(c.u.size, problem.kinds.index(c.kind), dtype=int) for c in curves]
    )
    U = np.concatenate([np.asarray(c.u, float) for c in curves])
    V = np.concatenate([np.asarray(c.v, float) for c in curves])
    err, du, dv = _slopes(problem, indices, U, V) if U.size else ([], [], [])
    out, k = [], 0
    for curve in curves:
        points, box = [], np.full((curve.u.size, 4), np.nan)
        for j in range(curve.u.size):
            t0 = time.perf_counter()
            along, radius = _plan(problem, None, None, err[k], du[k], dv[k])
            p = _krawczyk(problem, curve.kind, int(indices[k]), float(U[k]), float(V[k]),
                          along, radius, prec, t0)  # fmt: skip
            if p.proved:
                (x_lo, x_hi), (y_lo, y_hi) = (
                    (q, q) if isinstance(q, float) else q for q in (p.x, p.y)
                )
                box[j] = (x_lo, x_hi, y_lo, y_hi)
            points.append(p)
            k += 1
        curve.certified = np.array([p.proved for p in points], dtype=bool)
        curve.enclosure = box
        out.append(points)
    return out


# --- verdicts at a point --------------------------------------------------------------------


def _traceless(entries: TrigEntries) -> bool:
    """tr A(t) = 0 exactly: every coefficient matrix has a trace that is exactly 0 as a ball."""
    n = len(entries.A0)
    for rows in (entries.A0, *entries.cos, *entries.sin):
        tr = arb(0)
        for i in range(n):
            tr += arb(rows[i][i])
        if not tr.is_zero():
            return False
    return True


def _hamiltonian_2x2(M: arb_mat) -> Certificate:
    """|tr M| < 2 with det M = 1: two distinct multipliers e^{+-i theta} on the unit circle
    (neutral, bounded motion); |tr M| > 2: a real pair rho, 1/rho off the circle."""
    prop = "neutral stability: two distinct multipliers on the unit circle (|tr M| < 2)"
    tr = M[0, 0] + M[1, 1]
    if abs(tr) < 2:
        return Certificate(Verdict.PROVED, prop, "|tr M| < 2 with det M = 1", monodromy=M)
    if tr > 2:
        reason = "tr M > 2 with det M = 1: real multipliers rho, 1/rho > 0 off the circle"
        return Certificate(Verdict.DISPROVED, prop, reason, monodromy=M)
    if tr < -2:
        reason = "tr M < -2 with det M = 1: real multipliers rho, 1/rho < 0 off the circle"
        return Certificate(Verdict.DISPROVED, prop, reason, monodromy=M)
    return Certificate(Verdict.UNDECIDED, prop,
                       "not certain: the ball of tr M contains +-2", monodromy=M)  # fmt: skip


def certify_interior(problem: BoundaryProblem, u: float, v: float, prec: int = 53) -> Certificate:
    """Prove (or disprove) the stability verdict at one point of the plane.

    - Reciprocal 4x4: Lyapunov's criterion (3.8) on the enclosures of A1, A2 (Koshlyakov
      1959; :func:`~gyrodyn.bounds.validated.certificates.lyapunov_certificate`).
    - Hamiltonian 2x2 with tr A(t) = 0 exactly (then det M = exp(int tr A) = 1, Liouville):
      stable iff ``|tr M| < 2`` is proved, unstable iff ``|tr M| > 2`` is proved.
    - Otherwise: rigorous eigenvalue enclosures
      (:func:`~gyrodyn.bounds.validated.certificates.multiplier_certificate`).

    Parameters
    ----------
    problem : BoundaryProblem
    u, v : float
        Scaled coordinates.
    prec : int
        Bits of the ball arithmetic.

    Returns
    -------
    Certificate
        With the monodromy enclosure it was read from; ``undecided`` (with the reason) when
        the validated integration fails.

    Raises
    ------
    InputError
        A model without ball entries.
    """
    s = problem.structure
    with _precision(prec):
        entries = _builder(problem)(_point_balls(problem, float(u), float(v)))
        try:
            M = enclose_monodromy(_ball_system(entries, problem.model.name), prec=prec).matrix
        except (InputError, ValueError, ZeroDivisionError) as exc:
            return Certificate(Verdict.UNDECIDED, "stability at the point",
                               f"no validated monodromy: {exc}")  # fmt: skip
        if s.reciprocal and s.n == 4:
            A1, A2 = reciprocal_invariants_ball(M)
            return replace(lyapunov_certificate(A1, A2), monodromy=M)
        if s.reciprocal and s.n == 2 and _traceless(entries):
            return _hamiltonian_2x2(M)
        return replace(multiplier_certificate(M), monodromy=M)

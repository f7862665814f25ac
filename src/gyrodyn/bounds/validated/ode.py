r"""A validated interval Taylor integrator for small smooth ODEs (ball arithmetic).

For ``x' = f(t, x, p)``, ``x(t0) in X0`` (a box of balls) and parameters ``p`` given as balls,
:func:`enclose_flow` returns balls that are *proved* to contain ``x(t1)`` for every initial
value in ``X0`` and every parameter value in ``p`` (and, if asked, the Jacobian
``d x(t1) / d x(t0)``). Every operation is done in python-flint ball arithmetic (Arb), so
rounding errors, truncation errors and the width of the data are all accounted for.

Method (Moore 1966; Lohner 1987; Nedialkov, Jackson & Corliss 1999), per step
``[t_j, t_j + h]``:

1. **Taylor coefficients** ``x_k(t_j, y)``, ``k <= n`` (``n = order``) of the solution through
   ``y`` by automatic differentiation: Picard iteration on truncated power series,
   ``x^{(L+1)}(tau) = y + int_0^tau f(t_j + s, x^{(L)}(s)) ds``; each sweep fixes one more
   coefficient (the series length grows by one per sweep, so a sweep costs only what it fixes).
   The coefficients of the variational equations ``V' = D_x f V`` are obtained alongside by
   forward-mode differentiation (the rhs is evaluated on dual numbers whose tangents are the
   columns of ``V``).
2. **A-priori enclosure** ``B`` of ``x(t)`` for ``t in [t_j, t_j + h]`` and all ``y in X_j``, by
   the high-order Picard-Lindeloef test (Corliss & Rihm 1996; Nedialkov, Jackson & Pryce 2001)::

       P(B) = sum_{k<=n} x_k(t_j, X_j) [0, h]^k + x_{n+1}([t_j, t_j + h], B) [0, h]^{n+1}
       P(B) inside the interior of B   =>   x(t) in P(B) for all t in [t_j, t_j + h].

   (If the solution left B first at ``t*``, Taylor's formula with Lagrange remainder on
   ``[t_j, t*]`` would put ``x(t*)`` in ``P(B)``, in the interior of B: a contradiction. So
   the solution exists on the whole step; it cannot escape to infinity.) ``B`` is the
   polynomial range, inflated; on failure ``h`` is halved. With ``n = 0`` this is the classical
   ``X_j + [0, h] f([t_j, t_j + h], B) in int B``.
3. **Remainder** ``R_j = x_{n+1}([t_j, t_j + h], B) h^{n+1}`` (Lagrange form, componentwise).
4. **Step size** from the point coefficients: ``h = min_k (tol / |x_k|)^{1/k}``, ``k = n, n-1``,
   with ``tol = 2^-prec max(1, |x|)`` (or, when ``target_width`` is given, the larger
   ``theta * target_width * h / |t1 - t0|``, error per unit step); shrunk when the actual
   remainder ``R_j`` exceeds the tolerance.
5. **Wrapping control** (Lohner's QR method, as in NJC 1999): the set is kept as
   ``x_j in m_j + A_j r_j`` (point ``m_j``, orthogonal point matrix ``A_j``, ball vector
   ``r_j``); with ``S_j = sum_k V_k(t_j, X_j) h^k`` (Jacobian of the Taylor map over the box),
   ``v_j = T(m_j) + R_j``::

       m_{j+1} = mid(v_j),   A_{j+1} = Q of the QR factorisation of mid(S_j A_j)
                 (columns sorted by |column| * width(r_i), so the longest edge is kept),
       r_{j+1} = (A_{j+1}^{-1} S_j A_j) r_j + A_{j+1}^{-1} (v_j - m_{j+1}),
       X_{j+1} = (v_j + (S_j A_j) r_j)  intersected with  (m_{j+1} + A_{j+1} r_{j+1}).

   This is the mean-value form ``T(y) in T(m_j) + S_j (y - m_j)`` for ``y`` in the box
   ``X_j``, which holds ``m_j`` (``r_j`` always contains 0). ``A_{j+1}^{-1}`` is enclosed by
   ``arb_mat.inv`` (rigorous), so the float QR needs no trust. Widths coming from parameter
   balls enter as local errors each step (no wrapping control for them); making such a
   parameter a state with ``p' = 0`` brings it under the QR control.
6. **Variational equations** (``variational=True``): the combined system ``(x, V)`` is enclosed
   the same way (its own a-priori box for ``V``), giving the flow Jacobian of each step
   ``S~_j = S_j + V_{n+1}([t_j, t_j + h], B, B_V) h^{n+1}``; their product (the monodromy
   matrix for a periodic linear system) is accumulated in the same QR form, column by column.
7. **Precision**: the whole computation runs at ``prec`` bits; if ``target_width`` is given and
   missed, it is repeated at twice the precision (and a tighter step tolerance) up to
   ``max_prec``.

Conventions for ``rhs(t, x, p)``: ``t`` (``t_j + tau``) and the entries of ``x`` are
truncated power series in ``tau`` over ``arb``, wrapped as dual numbers (:class:`_Dual`: an
``arb_series`` value ``.v`` plus tangents ``.d``, the columns of V; ``t`` has none) so that
one rhs serves the plain runs, the variational runs and the a-priori step alike (``rhs`` is
never called with plain ``arb``). They support ``+ - * /``, ``**`` and the methods ``sin cos
tan exp log sqrt rsqrt atan sin_cos``, mixed with ``arb``, ``arb_series``, ``int``, ``float``
and numpy scalars; ``arb_series``-only calls (``coeffs()``, ``erf()``) are not available.
``p`` is the tuple ``params``. The rhs returns a list, one entry per component, of such
values or constants. Python floats are taken as their exact binary values; write
``arb(1) / 10`` rather than ``0.1`` when the decimal is meant. A rhs undefined on a ball
(``log``/``sqrt`` of a ball reaching 0 or below, division by a ball containing 0) gives
non-finite coefficients, which the integrator treats as "not validated" (never as a value).

Sources
-------
R. E. Moore, *Interval Analysis*, Prentice-Hall, 1966 (interval Taylor series for IVPs).
R. J. Lohner, *Einschliessung der Loesung gewoehnlicher Anfangs- und Randwertaufgaben und
Anwendungen*, Dissertation, Universitaet Karlsruhe, 1987 (QR wrapping control).
N. S. Nedialkov, K. R. Jackson, G. F. Corliss, "Validated solutions of initial value problems
for ordinary differential equations", Appl. Math. Comput. 105 (1999) 21-68.
N. S. Nedialkov, K. R. Jackson, J. D. Pryce, "An effective high-order interval method for
validating existence and uniqueness of the solution of an IVP for an ODE", Reliable Computing
7 (2001) 449-465. G. F. Corliss, R. Rihm, "Validating an a priori enclosure using high-order
Taylor series", in *Scientific Computing and Validated Numerics*, 1996, 228-238.
"""

from __future__ import annotations

import enum
import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from flint import arb, arb_mat, arb_poly, arb_series, ctx

from gyrodyn.errors import GyrodynWarning, InputError, NumericalError

__all__ = [
    "EnclosureError",
    "EnclosureStatus",
    "FlowEnclosure",
    "TargetWidthWarning",
    "enclose_flow",
]

Rhs = Callable[[object, list, tuple], Sequence[object]]


class EnclosureStatus(enum.Enum):
    """Outcome of :func:`enclose_flow`; the value is the message. Failures are raised."""

    PROVED = "an enclosure was proved over the whole interval"
    BLOW_UP = "the solution appears to blow up"
    STEP_TOO_SMALL = "the step size fell below h_min_ratio * |t1 - t0|"
    NO_APRIORI = "no a-priori enclosure (Picard-Lindeloef) could be validated"
    MAX_STEPS = "max_steps steps did not reach t1"
    UNDEFINED = "the right-hand side is not defined (non-finite) on the enclosure"
    ACCURACY_LOST = "the enclosure has grown over 1000 times the size of the solution"


class TargetWidthWarning(GyrodynWarning):
    """``target_width`` was not reached even at ``max_prec`` (the enclosure is still valid)."""


class EnclosureError(NumericalError):
    """No enclosure could be proved up to ``t1``.

    Attributes
    ----------
    status : EnclosureStatus
        Why (never ``PROVED``).
    t_reached : float
        The time up to which an enclosure was proved.
    reached : FlowEnclosure or None
        The enclosure proved at ``t_reached`` (``None`` if no step was taken).
    """

    def __init__(
        self,
        status: EnclosureStatus,
        t_reached: float,
        problem: str,
        hint: str,
        reached: FlowEnclosure | None = None,
    ) -> None:
        self.status = status
        self.t_reached = t_reached
        self.reached = reached
        self.problem = problem
        super().__init__(
            f"{status.value}: {problem} (enclosure proved up to t = {t_reached!r})", hint
        )


@dataclass(frozen=True)
class FlowEnclosure:
    """Enclosure of the flow of ``x' = f(t, x, p)`` from ``t0`` to ``t1``.

    Attributes
    ----------
    t0, t1 : float
        The interval (``t1 < t0`` for backward integration), in the rhs's time unit.
    x : tuple of arb
        Balls containing ``x(t1)`` for every ``x(t0)`` in the initial box and every parameter
        in the parameter balls; shape (N,).
    jacobian : arb_mat or None
        N x N ball matrix containing ``d x(t1) / d x(t0)`` over the box (variational
        equations); ``None`` unless ``variational=True``.
    steps : int
        Accepted Taylor steps.
    precision_bits : int
        Working precision that produced this enclosure.
    max_width : float
        Largest diameter ``2 rad(x_i)`` (rounded up).
    order : int
        Taylor order used.
    status : EnclosureStatus
        Always ``PROVED`` (failures raise :class:`EnclosureError`).
    """

    t0: float
    t1: float
    x: tuple[arb, ...]
    jacobian: arb_mat | None
    steps: int
    precision_bits: int
    max_width: float
    order: int = 0
    status: EnclosureStatus = EnclosureStatus.PROVED

    def width(self) -> float:
        """Largest diameter of the enclosure of ``x(t1)`` (same as ``max_width``)."""
        return self.max_width

    def widths(self) -> tuple[float, ...]:
        """Diameter of each component's ball."""
        return tuple(_diam(v) for v in self.x)


# ---------------------------------------------------------------------------------------------
# dual numbers over power series (forward-mode derivatives for the variational equations)


def _fit(s, length: int):
    """``s`` as an ``arb_series`` of exactly ``length`` coefficients."""
    if isinstance(s, arb_series):
        if s.prec == length:
            return s
        if s.prec > length:
            return arb_series(s.coeffs()[:length], prec=length)
        raise ValueError(
            f"rhs returned a power series truncated at O(tau^{s.prec}) where O(tau^{length}) "
            "was needed; build constant series without an explicit prec (ctx.cap is set for "
            "you) or return plain arb/numbers for constants"
        )
    if isinstance(s, np.ndarray):
        raise TypeError(
            "rhs returned a numpy array where a power series was expected: a numpy scalar "
            "multiplied a series from the left; convert numpy coefficients with float(...)"
        )
    return arb_series([arb(s)], prec=length)


def _coef(s, k: int) -> arb:
    """Coefficient ``k`` of a series (``coeffs()`` drops trailing zeros)."""
    c = s.coeffs()
    return c[k] if k < len(c) else arb(0)


def _inv(s):
    """``1 / s`` for a series; all-nan where the value may vanish (arb raises or gives nan)."""
    try:
        return s.inv()
    except (ZeroDivisionError, ValueError):
        return arb_series([arb("nan")] * s.prec, prec=s.prec)


class _Dual:
    """``v + sum_i d_i eps_i`` with ``eps_i eps_k = 0``: a series value and its tangents.

    ``v`` and each ``d_i`` are ``arb_series``; the tangents are the columns of the variational
    matrix V, so ``f(_Dual(x, V))`` gives ``(f(x), D_x f(x) V)`` (chain rule).
    """

    __slots__ = ("d", "v")
    __array_ufunc__ = None  # numpy scalars on the left defer to our reflected operators

    def __init__(self, v, d):
        self.v = v
        self.d = d

    # arithmetic (a _Dual with no tangents is a constant: the time t, or a plain run) ---------
    def __add__(self, o):
        if isinstance(o, _Dual):
            if not o.d:
                o = o.v
            elif not self.d:
                return o.__add__(self.v)
            else:
                return _Dual(self.v + o.v, [a + b for a, b in zip(self.d, o.d, strict=True)])
        return _Dual(self.v + o, self.d)

    __radd__ = __add__

    def __sub__(self, o):
        if isinstance(o, _Dual):
            if not o.d:
                o = o.v
            elif not self.d:
                return o.__rsub__(self.v)
            else:
                return _Dual(self.v - o.v, [a - b for a, b in zip(self.d, o.d, strict=True)])
        return _Dual(self.v - o, self.d)

    def __rsub__(self, o):
        return _Dual(o - self.v, [-a for a in self.d])

    def __neg__(self):
        return _Dual(-self.v, [-a for a in self.d])

    def __pos__(self):
        return self

    def __mul__(self, o):
        if isinstance(o, _Dual):
            if not o.d:
                o = o.v
            elif not self.d:
                return o.__mul__(self.v)
            else:
                return _Dual(
                    self.v * o.v,
                    [self.v * b + o.v * a for a, b in zip(self.d, o.d, strict=True)],
                )
        return _Dual(self.v * o, [a * o for a in self.d])

    __rmul__ = __mul__

    def __truediv__(self, o):
        if isinstance(o, _Dual):
            if not o.d:
                o = o.v
            elif not self.d:
                return o.__rtruediv__(self.v)
            else:
                inv = _inv(o.v)  # nan (not an exception) where o.v may vanish
                q = self.v * inv
                return _Dual(q, [(a - q * b) * inv for a, b in zip(self.d, o.d, strict=True)])
        inv = _inv(o) if isinstance(o, arb_series) else 1 / o
        return _Dual(self.v * inv, [a * inv for a in self.d])

    def __rtruediv__(self, o):
        inv = _inv(self.v)
        q = o * inv
        return self._chain(q, -(q * inv))

    def __pow__(self, e):
        if isinstance(e, _Dual):
            raise TypeError("x ** y with y depending on the state: write (y * x.log()).exp()")
        if isinstance(e, int):
            if e == 0:
                return _Dual(self.v * 0 + 1, [a * 0 for a in self.d])
            if e == 1:
                return self
            if e == 2:
                return self * self
            if e < 0:
                return 1 / (self ** (-e))
        low = self.v ** (e - 1)
        return self._chain(low * self.v, e * low)

    # elementary functions --------------------------------------------------------------------
    def _chain(self, value, slope):
        return _Dual(value, [slope * a for a in self.d])

    def sin(self):
        s, c = self.v.sin_cos()
        return self._chain(s, c)

    def cos(self):
        s, c = self.v.sin_cos()
        return self._chain(c, -s)

    def sin_cos(self):
        s, c = self.v.sin_cos()
        return self._chain(s, c), self._chain(c, -s)

    def tan(self):
        t = self.v.tan()
        return self._chain(t, 1 + t * t)

    def exp(self):
        e = self.v.exp()
        return self._chain(e, e)

    def log(self):
        return self._chain(self.v.log(), _inv(self.v))

    def sqrt(self):
        r = self.v.rsqrt()
        return self._chain(self.v * r, r / 2)

    def rsqrt(self):
        r = self.v.rsqrt()
        return self._chain(r, -(r * r * r) / 2)

    def atan(self):
        return self._chain(self.v.atan(), _inv(1 + self.v * self.v))

    def __getattr__(self, name):
        raise AttributeError(
            f"the state passed to rhs (a dual number for the variational equations) has no "
            f"'{name}'; write rhs with + - * / ** and the methods sin, cos, tan, exp, log, "
            "sqrt, rsqrt, atan, sin_cos only"
        )


# ---------------------------------------------------------------------------------------------
# Taylor coefficients by Picard iteration on series


def _call(rhs, t, x, params, n):
    try:
        out = rhs(t, x, params)
    except (ValueError, ZeroDivisionError) as exc:  # a series division by a possible zero
        if isinstance(exc, ValueError) and "denominator" not in str(exc):
            raise
        nan = arb_series([arb("nan")], prec=t.v.prec)
        return [_Dual(nan, [nan] * len(x[0].d))] * n
    if len(out) != n:
        raise ValueError(f"rhs returned {len(out)} components for a state of dimension {n}")
    return out


def _taylor(rhs, t0: arb, y: Sequence[arb], params, length: int) -> list:
    """Series (``length`` coefficients) of the solution through ``y`` at ``t0`` (balls: ranges)."""
    return _taylor_dual(rhs, t0, y, [[] for _ in y], params, length)[0]


def _taylor_dual(rhs, t0: arb, y: Sequence[arb], seed: list[list], params, length: int):
    """Series of x and of V (V(t0) = ``seed``, N x M; M = 0: x only) by Picard sweeps.

    Sweep L evaluates the rhs on series of L coefficients (all exact up to degree L - 1) and
    integrates: the result is exact up to degree L, one more than before.
    """
    n = len(y)
    m = len(seed[0])
    x = [
        _Dual(arb_series([c], prec=1), [arb_series([s], prec=1) for s in row])
        for c, row in zip(y, seed, strict=True)
    ]
    for L in range(1, length):
        t = _Dual(arb_series([t0, 1], prec=L), [])  # time carries no tangent
        f = _call(rhs, t, x, params, n)
        new = []
        for fi, c, row in zip(f, y, seed, strict=True):
            if isinstance(fi, _Dual) and fi.d:
                v, d = _fit(fi.v, L), [_fit(di, L) for di in fi.d]
            else:  # a component that does not depend on the state
                v = _fit(fi.v if isinstance(fi, _Dual) else fi, L)
                d = [arb_series([0], prec=L)] * m
            new.append(
                _Dual(v.integral() + c, [di.integral() + s for di, s in zip(d, row, strict=True)])
            )
        x = new
    return [xi.v for xi in x], [xi.d for xi in x]


# ---------------------------------------------------------------------------------------------
# small helpers


def _diam(b: arb) -> float:
    return 2.0 * float(b.rad()) if b.is_finite() else math.inf


def _mag(b: arb) -> float:
    return float(b.abs_upper()) if b.is_finite() else math.inf


def _finite(balls) -> bool:
    return all(b.is_finite() for b in balls)


def _peval(series, at: arb) -> arb:
    """The Taylor polynomial at ``at`` (a ball: its range), by Horner in ball arithmetic."""
    return arb_poly(series.coeffs())(at)


def _col(balls) -> arb_mat:
    return arb_mat(len(balls), 1, list(balls))


def _hull_mid(M: arb_mat) -> np.ndarray:
    return np.array([float(e) for e in M.mid().entries()]).reshape(M.nrows(), M.ncols())


def _qr_frame(M: np.ndarray, weights: np.ndarray) -> tuple[arb_mat, arb_mat]:
    """Lohner's frame: Q of mid(S A) with columns sorted by decreasing weight; (Q, Q^-1)."""
    if not np.all(np.isfinite(M)):
        raise FloatingPointError("non-finite matrix in the QR step")
    order = np.argsort(-weights, kind="stable")
    Q, _ = np.linalg.qr(M[:, order])
    Qa = arb_mat(Q.tolist())
    return Qa, Qa.inv()  # rigorous enclosure of the inverse of the float matrix Q


def _intersect(a: arb, b: arb) -> arb:
    try:
        return a.intersection(b)
    except (ValueError, ArithmeticError):
        # two true enclosures of one value cannot be disjoint: this is a bug, never hide it
        raise AssertionError(f"disjoint enclosures {a} and {b} of one quantity") from None


# ---------------------------------------------------------------------------------------------
# the integrator


def enclose_flow(
    rhs: Rhs,
    x0: Sequence[object],
    t0: float,
    t1: float,
    *,
    params: Sequence[object] = (),
    order: int = 20,
    prec: int = 53,
    target_width: float | None = None,
    variational: bool = False,
    max_steps: int = 100_000,
    max_prec: int = 512,
    h_min_ratio: float = 1e-12,
) -> FlowEnclosure:
    r"""Prove an enclosure of ``x(t1)`` for ``x' = rhs(t, x, p)``, ``x(t0) in x0``.

    Interval Taylor method with a high-order a-priori enclosure and Lohner's QR wrapping
    control (Moore 1966; Lohner 1987; Nedialkov, Jackson & Corliss 1999; see the module
    docstring for the formulas of each step).

    Parameters
    ----------
    rhs : callable
        ``rhs(t, x, p) -> list`` of N entries: ``t`` (``t_j + tau``) and the N entries of
        ``x`` are power series in ``tau`` (``arb_series`` wrapped as dual numbers for the
        variational equations, see the module docstring), ``p`` the tuple ``params``. Use
        ``+ - * /``, ``**`` and the methods ``sin cos tan exp log sqrt rsqrt atan sin_cos``;
        constants may be ``arb``, ``arb_series``, ``int``, ``float`` (exact binary) or numpy
        scalars. Must be analytic on the region the solution visits.
    x0 : sequence of arb or float, shape (N,)
        The initial box: balls (an interval initial value) or numbers (exact).
    t0, t1 : float
        Start and end time, in the rhs's unit (``t1 < t0`` integrates backwards).
    params : sequence
        Passed to ``rhs`` as a tuple; numbers are converted to exact ``arb``, balls are kept
        (a parameter given as an interval).
    order : int
        Taylor order n (the remainder is the (n+1)-th coefficient).
    prec : int
        Working precision in bits.
    target_width : float, optional
        Wanted diameter of every component of ``x(t1)``. Steps are sized for it (error per
        unit step); if missed, the run is repeated at twice the precision up to ``max_prec``
        (a :class:`TargetWidthWarning` if still missed).
    variational : bool
        Also enclose the Jacobian ``d x(t1) / d x(t0)`` over the box (``jacobian``).
    max_steps : int
        Steps allowed per run.
    max_prec : int
        Highest precision tried for ``target_width``.
    h_min_ratio : float
        Fail when the step needed is below ``h_min_ratio * |t1 - t0|``.

    Returns
    -------
    FlowEnclosure
        With ``precision_bits`` the precision of the returned run.

    Raises
    ------
    EnclosureError
        When the step size falls below the minimum or no a-priori enclosure can be validated
        (e.g. the solution blows up, as ``x' = x^2``, ``x(0) = 1`` near ``t = 1``: status
        ``BLOW_UP``), the rhs is undefined on the enclosure, the enclosure grows over 1000
        times the size of the solution and of the data (``ACCURACY_LOST``), or ``max_steps``
        is reached; the message names the time reached and the reason, and ``.reached`` holds
        the enclosure proved so far. No enclosure past a singularity is returned.
    InputError
        For malformed arguments.
    """
    n = len(x0)
    if n < 1:
        raise InputError("x0", "empty initial value", "a sequence of N >= 1 balls or numbers")
    if not (isinstance(order, int) and order >= 1):
        raise InputError("order", f"order = {order!r}", "an integer >= 1", "20 is a good default")
    if not (isinstance(prec, int) and 16 <= prec <= max_prec):
        raise InputError(
            "prec", f"prec = {prec!r} (max_prec = {max_prec!r})", "16 <= prec <= max_prec bits"
        )
    t0, t1 = float(t0), float(t1)
    if not (math.isfinite(t0) and math.isfinite(t1)):
        raise InputError("t0/t1", f"[{t0}, {t1}]", "finite times")
    if target_width is not None and not target_width > 0:
        raise InputError("target_width", f"{target_width!r}", "a positive diameter or None")
    if not (isinstance(max_steps, int) and max_steps >= 1):
        raise InputError("max_steps", f"{max_steps!r}", "an integer >= 1")
    if not 0 < h_min_ratio < 1:
        raise InputError("h_min_ratio", f"{h_min_ratio!r}", "0 < h_min_ratio < 1")

    def as_ball(v):
        return v if isinstance(v, arb) else arb(v)

    x0b = [as_ball(v) for v in x0]
    pars = tuple(as_ball(v) if isinstance(v, (int, float)) else v for v in params)
    if not _finite(x0b):
        raise InputError("x0", "non-finite initial value", "finite balls or numbers")

    theta = 0.25  # share of target_width given to truncation (error per unit step)
    p = prec
    best = None
    while True:
        with ctx.workprec(p):
            old_cap = ctx.cap
            ctx.cap = order + 3  # constant series built inside rhs are then long enough
            try:
                res = _integrate(
                    rhs, x0b, t0, t1, pars, order, p, target_width, theta, variational,
                    max_steps, h_min_ratio,
                )  # fmt: skip
            finally:
                ctx.cap = old_cap
        if target_width is None or res.max_width <= target_width:
            return res
        if best is not None and res.max_width > 0.9 * best.max_width:
            break  # no longer improving: the width is the data's (box, parameters), not ours
        if best is None or res.max_width < best.max_width:
            best = res
        if p >= max_prec:
            break
        theta /= 2.0 * max(res.max_width / target_width, 1.0)
        p = min(2 * p, max_prec)
    if res.max_width < best.max_width:
        best = res
    warnings.warn(
        f"enclose_flow: width {best.max_width:.3g} > target_width {target_width:.3g} at "
        f"{best.precision_bits} bits (max_prec {max_prec}); the enclosure is valid but wider "
        "than asked: the initial box or parameter balls may dominate, or raise order/max_prec",
        TargetWidthWarning,
        stacklevel=2,
    )
    return best


def _integrate(
    rhs, x0b, t0, t1, params, order, prec, target_width, theta, variational, max_steps, h_min_ratio
) -> FlowEnclosure:
    n = len(x0b)
    N = order + 1  # coefficients 0..order of the Taylor map
    span = abs(t1 - t0)
    sign = 1.0 if t1 >= t0 else -1.0
    h_min = h_min_ratio * span
    eps = 2.0**-prec
    eye = [[1 if i == k else 0 for k in range(n)] for i in range(n)]
    data_scale = max(1.0, max(_mag(b) for b in x0b), max(_diam(b) for b in x0b))

    # Lohner representation x in m + A r
    m = [arb(b.mid()) for b in x0b]
    A = arb_mat(eye)
    r = _col([b - c for b, c in zip(x0b, m, strict=True)])
    X = list(x0b)
    jac = None
    if variational:  # Phi in PM + PA PR
        PM, PA, PR = arb_mat(eye), arb_mat(eye), arb_mat(n, n)
        jac = arb_mat(eye)

    def enclosure(t_now, steps):
        return FlowEnclosure(t0, t_now, tuple(X), jac, steps, prec, max(_diam(b) for b in X), order)

    def fail(status, t_now, steps, problem, hint, cm=None):
        if cm is not None and status in (
            EnclosureStatus.STEP_TOO_SMALL,
            EnclosureStatus.NO_APRIORI,
        ):
            rho = _radius_estimate(cm, order)
            # a pole ahead: tiny radius of convergence *and* a state that has grown a lot
            # (a fast decay, x' = -1e30 x, also has a tiny radius estimate, but no growth)
            grown = max(_mag(v) for v in X) > 1e3 * max(1.0, max(_mag(v) for v in x0b))
            small = rho < 1e3 * max(h_min, abs(t_now) * 1e-15) or rho < 1e-6 * span
            if grown and small:
                status = EnclosureStatus.BLOW_UP
                problem = (
                    f"near t = {t_now + sign * rho!r} (the Taylor coefficients' radius of "
                    f"convergence there is {rho:.3g}); " + problem
                )
                hint = f"Reduce the interval so that it ends before t = {t_now + sign * rho!r}"
        raise EnclosureError(
            status, t_now, problem, hint, enclosure(t_now, steps) if steps else None
        )

    t = t0
    steps = 0
    while t != t1:
        if steps >= max_steps:
            fail(
                EnclosureStatus.MAX_STEPS, t, steps, f"{steps} steps taken",
                "Raise max_steps or order, or reduce the interval",
            )  # fmt: skip
        tb = arb(t)
        # (1) Taylor coefficients: at the point m (the map's centre) and over the box X with V
        cm = _taylor(rhs, tb, m, params, N)
        cx, cV = _taylor_dual(rhs, tb, X, eye, params, N)
        if not _finite([c for s in cm for c in s.coeffs()]):
            fail(
                EnclosureStatus.UNDEFINED, t, steps,
                f"the Taylor coefficients at x = {[str(v) for v in m]} are not finite",
                "Check the rhs's domain (division by zero, log or sqrt of negatives)",
            )  # fmt: skip
        if not _finite([c for s in cx for c in s.coeffs()]):
            fail(
                EnclosureStatus.UNDEFINED, t, steps,
                f"the enclosure {[str(v) for v in X]} has grown so wide that the rhs is "
                "undefined on it",
                "Shrink the initial box or parameter balls, raise prec, or reduce the interval",
                cm,
            )  # fmt: skip
        scale = max(1.0, max(_mag(v) for v in m))
        tol_abs = eps * scale

        # (4) step size from the last two point coefficients
        h = abs(t1 - t)
        for k in (order, order - 1):
            if k < 1:
                continue
            ck = max(_mag(_coef(s, k)) for s in cm)
            if ck > 0:
                hk = (tol_abs / ck) ** (1.0 / k)
                if target_width is not None and k > 1:
                    hk = max(hk, (theta * target_width / span / ck) ** (1.0 / (k - 1)))
                h = min(h, hk)
        h = min(h, abs(t1 - t))

        resized = 0
        apriori_failed = False
        while True:
            if h < h_min:
                why = "not even for " if apriori_failed else "the remainder needs "
                fail(
                    EnclosureStatus.NO_APRIORI if apriori_failed
                    else EnclosureStatus.STEP_TOO_SMALL, t, steps,
                    f"{why}step size {h:.3g} < h_min_ratio * |t1 - t0| = {h_min:.3g}",
                    "Reduce the interval (the solution may blow up or leave the rhs's domain "
                    "there), shrink the initial box, or lower h_min_ratio",
                    cm,
                )  # fmt: skip
            t_next = t1 if h >= abs(t1 - t) else t + sign * h
            if t_next == t:  # h below the spacing of doubles at t: no progress possible
                fail(
                    EnclosureStatus.STEP_TOO_SMALL, t, steps,
                    f"step size {h:.3g} is below the spacing of doubles at t",
                    "Reduce the interval, or rescale time so that |t| is not huge against the "
                    "time scale of the solution", cm,
                )  # fmt: skip
            hb = arb(t_next) - arb(t)  # a ball if the float difference is inexact
            H = arb(0).union(hb)  # [0, h] (or [h, 0] backwards)
            T = tb.union(arb(t_next))
            ok, R, RV = _apriori(rhs, T, H, hb, cx, cV if variational else None, params, N, prec)
            if not ok:
                apriori_failed = True
                h *= 0.5
                continue
            w_rem = max(_diam(v) for v in R)
            tol = tol_abs  # the per-step width aimed at
            if target_width is not None:
                tol = max(tol, theta * target_width * h / span)
            if w_rem > 8.0 * tol and resized < 3 and math.isfinite(w_rem):
                h *= max(0.1, 0.9 * (tol / w_rem) ** (1.0 / (order + 1)))
                resized += 1
                continue
            break

        # (3)+(5) Taylor map of the centre, Jacobian over the box, Lohner's QR step
        v = _col([_peval(s, hb) + Rk for s, Rk in zip(cm, R, strict=True)])
        S = arb_mat([[_peval(cV[i][k], hb) for k in range(n)] for i in range(n)])
        SA = S * A
        m_new = [arb(e.mid()) for e in v.entries()]
        mcol = _col(m_new)
        rad_r = np.array([float(e.rad()) for e in r.entries()])
        Mmid = _hull_mid(SA)
        try:
            A_new, A_inv = _qr_frame(Mmid, np.linalg.norm(Mmid, axis=0) * rad_r)
        except (FloatingPointError, ZeroDivisionError, ValueError):
            fail(
                EnclosureStatus.UNDEFINED, t, steps, "the Jacobian of the Taylor map is singular "
                "or not finite", "Shrink the initial box, raise prec, or reduce the interval", cm
            )  # fmt: skip
        direct = v + SA * r
        r_new = (A_inv * SA) * r + A_inv * (v - mcol)
        via_qr = mcol + A_new * r_new
        X_new = [_intersect(a, b) for a, b in zip(direct.entries(), via_qr.entries(), strict=True)]
        # a first-order (mean-value) method overestimates a wide nonlinear image by ~ width^2
        # per step: once the enclosure dwarfs the solution it only grows, so stop early
        lost = [
            _diam(b) > 1e3 * (_mag(b.mid()) + data_scale) if b.is_finite() else True for b in X_new
        ]
        if any(lost):
            i = lost.index(True)
            fail(
                EnclosureStatus.ACCURACY_LOST, t, steps,
                f"component {i} would grow to {X_new[i]} at t = {t_next!r}",
                "Split or shrink the initial box (or the parameter balls), raise prec or "
                "order, or reduce the interval", cm,
            )  # fmt: skip
        X, r, m, A = X_new, r_new, m_new, A_new

        if variational:  # (6) the step's flow Jacobian, accumulated in the same QR form
            St = S + RV
            SPM, SPA = St * PM, St * PA
            PM_new = SPM.mid()
            Pmid = _hull_mid(SPA)
            rows = np.array([[float(e.rad()) for e in PR.entries()]]).reshape(n, n).max(axis=1)
            try:
                PA_new, PA_inv = _qr_frame(Pmid, np.linalg.norm(Pmid, axis=0) * rows)
            except (FloatingPointError, ZeroDivisionError, ValueError):
                fail(
                    EnclosureStatus.UNDEFINED, t, steps, "the flow Jacobian is singular or not "
                    "finite", "Reduce the interval or raise prec", cm
                )  # fmt: skip
            direct_J = SPM + SPA * PR
            PR = (PA_inv * SPA) * PR + PA_inv * (SPM - PM_new)
            PM, PA = PM_new, PA_new
            via_J = PM + PA * PR
            jac = arb_mat(
                [[_intersect(direct_J[i, k], via_J[i, k]) for k in range(n)] for i in range(n)]
            )
        t = t_next
        steps += 1
    return enclosure(t, steps)


def _apriori(rhs, T, H, hb, cx, cV, params, N, prec):
    """(2)-(3): validate ``P(B) in int B``; return (ok, remainder of x, remainder of V).

    ``cx``/``cV``: series over the box X_j at t_j; ``T`` the time ball of the step, ``H`` the
    ball [0, h], ``hb`` the ball h. With ``cV`` given, the combined (x, V) system is validated.
    """
    n = len(cx)
    eps = 2.0**-prec
    B0 = [_peval(s, H) for s in cx]
    if not _finite(B0):
        return False, None, None
    # margin: a share of the range plus an estimate of the next term (the last one, scaled)
    hmag = float(H.abs_upper())
    last = [_mag(_coef(s, N - 1)) * hmag ** (N - 1) for s in cx]

    def inflate(balls, extra):
        return [
            b + arb(0, 0.05 * float(b.rad()) + 4.0 * e + eps * (_mag(b) + 1e-300))
            for b, e in zip(balls, extra, strict=True)
        ]

    B = inflate(B0, last)
    BV0 = BV = None
    if cV is not None:
        BV0 = [[_peval(cV[i][k], H) for k in range(n)] for i in range(n)]
        lastV = [
            [_mag(_coef(cV[i][k], N - 1)) * hmag ** (N - 1) for k in range(n)] for i in range(n)
        ]
        BV = [inflate(BV0[i], lastV[i]) for i in range(n)]
    HN = H**N
    for _ in range(4):
        if cV is None:
            cN = [_coef(s, N) for s in _taylor(rhs, T, B, params, N + 1)]
            cVN = None
        else:
            sx, sV = _taylor_dual(rhs, T, B, BV, params, N + 1)
            cN = [_coef(s, N) for s in sx]
            cVN = [[_coef(sV[i][k], N) for k in range(n)] for i in range(n)]
        if not _finite(cN) or (cVN is not None and not _finite([c for row in cVN for c in row])):
            return False, None, None
        P = [b0 + c * HN for b0, c in zip(B0, cN, strict=True)]
        ok = all(b.contains_interior(q) for b, q in zip(B, P, strict=True))
        if cVN is not None:
            PV = [[BV0[i][k] + cVN[i][k] * HN for k in range(n)] for i in range(n)]
            ok = ok and all(
                BV[i][k].contains_interior(PV[i][k]) for i in range(n) for k in range(n)
            )
        if ok:
            hN = hb**N
            R = [c * hN for c in cN]
            RV = None if cVN is None else arb_mat([[c * hN for c in row] for row in cVN])
            return True, R, RV
        # not yet: widen towards the image and retry (epsilon-inflation)
        grow = [_mag(c * HN) for c in cN]
        B = inflate([b.union(q) for b, q in zip(B, P, strict=True)], grow)
        if cVN is not None:
            BV = [
                inflate(
                    [BV[i][k].union(PV[i][k]) for k in range(n)],
                    [_mag(cVN[i][k] * HN) for k in range(n)],
                )
                for i in range(n)
            ]
    return False, None, None


def _radius_estimate(cm, order: int) -> float:
    """Root-test estimate of the distance to the nearest singularity, ``|x_k|^(-1/k)``."""
    rho = math.inf
    for k in (order, order - 1):
        if k < 1:
            continue
        ck = max(_mag(_coef(s, k)) for s in cm)
        if ck > 0:
            rho = min(rho, ck ** (-1.0 / k))
    return rho

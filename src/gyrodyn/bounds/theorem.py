"""The constants of Kuzmina's theorem (1985, sect. 1), computed rigorously, for n = 1 and 2.

Theorem: if f has bounded derivatives up to order n + 1 on ``||x|| < delta`` and the Cauchy
matrix satisfies ``||U(t, s)|| <= C`` (1.4), then for every T > 0 there are ``eps_*, C_*`` with

    ||x(t) - X_n(t)|| <= C_* eps^(n+1) (t^(n^2) + t),   0 <= eps <= eps_*,  0 <= t <= T eps^-theta

(theta = 1/n for n > 1, any 0 < theta < 1 for n = 1; max norms, matrix norm = max row sum).
The proof's chain, re-derived here (the printed (1.10)-(1.13) are partly garbled) with explicit
constants, is:

* C: sup of ||Phi(sigma)|| over sigma >= 0 (the flow is periodic here: one period, subdivided);
* Q = max_i sum_jk |q_ijk| for the quadratic part f_2, L2 = max_i sup_{||z|| <= delta}
  sum_jk |d_j d_k f_i(z)|, M3 = max_i sup sum_jkl |d_j d_k d_l f_i| / 6 (ball arithmetic over the
  box ``[-delta, delta]^N``);
* (1.5) ``||x_k|| <= C1 eps^k (t^(k-1) + 1)``: C1 = C (n = 1), max(C/2, C^3 Q) (n = 2);
* (1.10) ``||g(0, t)|| <= C2 eps^(n+1) (t^(n-1) + 1)``: C2 = L2 C^2 / 4 (n = 1);
  max(M3 K^3 + C^6 Q^3 T^2, 2 C^4 Q^2) with K = C + C^3 Q T eps1^(1/2) (n = 2; this uses
  t <= T eps^-1/2);
* (1.11) ``||Delta g|| <= C3 (||X_n|| + ||u||) ||u||`` with C3 = L2;
* (1.13) ``v <= c + b v + a v^2``: a = C C3 t, b = C C3 C1 sum_k eps^k (t^k/k + t),
  c = C C2 eps^(n+1) (t^n/n + t) <= C C2 eps^(n+1) (t^(n^2) + t);
* (1.7) ``C1 sum_k (T^(k-1) eps1^(k-(k-1)theta) + eps1^k) + delta_* <= delta`` keeps X_n + u in the
  box; (1.12) ``D1 = 1 - b_max > 0``, ``D2 = D1^2 - 4 a_max c_max > 0``,
  ``C_* = 2 C C2 / (D1 + sqrt(D2))`` and ``C_* (T^(n^2) eps_*^(n+1-n^2 theta) + T eps_*^(n+1-theta))
  <= delta_*``; eps_* is the largest value (found by bisection) meeting all of them.

Everything is a ball computation except the bisection itself, whose result is then checked
in ball arithmetic.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

import sympy as sp
from flint import arb, ctx

from gyrodyn.bounds.aposteriori import arb_lambdify
from gyrodyn.bounds.successive import CauchyProblem
from gyrodyn.errors import InputError

__all__ = ["TheoremConstants", "theorem_constants"]


@dataclass(frozen=True)
class TheoremConstants:
    """The computed constants (floats are upper bounds of the balls)."""

    n: int
    theta: float
    T: float
    delta: float
    delta_star: float
    C: float
    Q: float
    L2: float
    M3: float
    C1: float
    C2: float
    C3: float
    eps1: float
    eps_star: float
    C_star: float

    def bound(self, eps: float, t: float) -> float:
        """``C_* eps^(n+1) (t^(n^2) + t)``; valid for eps <= eps_*, t <= T eps^-theta."""
        if eps > self.eps_star or t > self.T * eps ** (-self.theta):
            raise InputError(
                "eps",
                f"outside the theorem's range: eps = {eps:.3g} (eps_* = {self.eps_star:.3g}), "
                f"t = {t:.3g} (T eps^-theta = {self.T * eps ** (-self.theta):.3g})",
                "0 < eps <= eps_* and 0 <= t <= T eps^-theta",
            )
        n = self.n
        return self.C_star * eps ** (n + 1) * (t ** (n * n) + t)

    def time_limit(self, eps: float) -> float:
        """T eps^-theta: the end of the validity interval at this eps."""
        return self.T * eps ** (-self.theta)

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def _sup_abs_sum(values) -> arb:
    return sum((abs(v).upper() for v in values), arb(0))


def theorem_constants(
    problem: CauchyProblem,
    flow: Callable,
    period: float,
    *,
    n: int = 2,
    T: float = 1.0,
    theta: float | None = None,
    delta: float = 0.1,
    pieces: int = 256,
    prec: int = 64,
) -> TheoremConstants:
    """Compute C, C1, C2, C3, eps_*, C_* of the theorem for the approximation X_n.

    Parameters
    ----------
    problem : CauchyProblem
        Autonomous, f(0) = 0.
    flow : callable
        ``flow(sigma)``: the Cauchy matrix as nested lists of balls (as for
        :func:`gyrodyn.bounds.aposteriori.remainder_bound`); it must be periodic in sigma with
        ``period`` plus a part bounded by its values over one period (true for (2.4), whose
        entries are trigonometric), so that C is its sup over one period.
    n : {1, 2}
    T, theta : float
        The validity interval is t <= T eps^-theta; theta = 1/n by default (1/2 for n = 1).
    delta : float
        Radius of the box where the derivatives of f are bounded.
    """
    if n not in (1, 2):
        raise InputError("n", f"n = {n}", "n = 1 or n = 2 (the theorem's constants)")
    theta = (1.0 / n if n > 1 else 0.5) if theta is None else theta
    if n > 1 and abs(theta - 1.0 / n) > 1e-15:
        raise InputError("theta", f"theta = {theta}", "theta = 1/n for n > 1")
    if not (0 < theta < 1):
        raise InputError("theta", f"theta = {theta}", "0 < theta < 1")
    N = problem.dimension
    xs = problem.state
    old = ctx.prec
    ctx.prec = prec
    try:
        # C: sup ||Phi(sigma)|| over one period
        h = arb(period) / pieces
        C = arb(0)
        for k in range(pieces):
            U = flow((k + arb(0.5, 0.5)) * h)
            C = C.max(max((_sup_abs_sum(row) for row in U), key=lambda x: float(x.upper())))
        C = C.upper()
        # derivative bounds over the box
        box = [arb(0, delta)] * N
        f = problem.rhs
        hess = arb_lambdify(xs, [[[sp.diff(fi, a, b) for b in xs] for a in xs] for fi in f])
        third = arb_lambdify(
            xs,
            [[sp.diff(fi, a, b, c) for a, b, c in itertools.product(xs, repeat=3)] for fi in f],
        )
        L2 = max(
            (_sup_abs_sum(v for row in Hi for v in row) for Hi in hess(*box)),
            key=lambda x: float(x.upper()),
        ).upper()
        M3 = (
            max((_sup_abs_sum(Ti) for Ti in third(*box)), key=lambda x: float(x.upper())) / 6
        ).upper()
        f2 = problem.homogeneous_parts(2)[1]
        Qs = []
        for fi in f2:
            poly = sp.Poly(fi, *xs) if fi != 0 else None
            coeffs = [arb_lambdify((), c)() for c in poly.coeffs()] if poly is not None else []
            Qs.append(sum((abs(c) for c in coeffs), arb(0)))
        # |q_ijk| summed over ordered pairs: a monomial c x_j x_k (j != k) is q_jk + q_kj
        Q = max(Qs, key=lambda x: float(x.upper())).upper()
        C3 = L2
        if n == 1:
            C1 = C
        else:
            C1 = (C / 2).max(C**3 * Q)
        Tb = arb(T)
        delta_star = arb(delta) / 2

        def c2_of(eps1: arb) -> arb:
            if n == 1:
                return L2 * C * C / 4
            K = C + C**3 * Q * Tb * eps1.sqrt()
            return (M3 * K**3 + C**6 * Q**3 * Tb**2).max(2 * C**4 * Q**2)

        def check(eps: float) -> tuple[bool, arb, arb]:
            e = arb(eps)
            # (1.7)
            reach = sum(
                (Tb ** (k - 1) * e ** (k - (k - 1) * arb(theta)) + e**k for k in range(1, n + 1)),
                arb(0),
            )
            if not C1 * reach + delta_star < arb(delta):
                return False, arb(0), arb(0)
            C2 = c2_of(e)
            b_max = (
                C * C3 * C1 * sum(
                    (Tb**k * e ** (k * (1 - arb(theta))) / k + Tb * e ** (k - arb(theta))
                     for k in range(1, n + 1)),
                    arb(0),
                )
            )  # fmt: skip
            D1 = 1 - b_max
            if not D1 > 0:
                return False, C2, arb(0)
            a_c = (
                C * C3 * C * C2 * (
                    Tb ** (n + 1) * e ** ((n + 1) * (1 - arb(theta))) / n
                    + Tb**2 * e ** (n + 1 - 2 * arb(theta))
                )
            )  # fmt: skip
            D2 = D1 * D1 - 4 * a_c
            if not D2 > 0:
                return False, C2, arb(0)
            C_star = 2 * C * C2 / (D1 + D2.sqrt())
            stay = C_star * (
                Tb ** (n * n) * e ** (n + 1 - n * n * arb(theta)) + Tb * e ** (n + 1 - arb(theta))
            )
            return bool(stay < delta_star), C2, C_star

        lo, hi = 0.0, 1.0
        ok_hi = check(hi)[0]
        if not ok_hi:
            for _ in range(200):
                mid = math.sqrt(lo * hi) if lo > 0 else hi / 1e3
                if check(mid)[0]:
                    lo = mid
                else:
                    hi = mid
                if lo > 0 and hi / lo < 1.0001:
                    break
            eps_star = lo
        else:
            eps_star = hi
        if eps_star <= 0:
            raise RuntimeError("no eps_* > 0 found: choose a smaller T or a larger delta")
        ok, C2, C_star = check(eps_star)
        if not ok:  # pragma: no cover - the bisection keeps lo feasible
            raise RuntimeError("eps_* failed its own check")
        return TheoremConstants(
            n=n,
            theta=theta,
            T=T,
            delta=delta,
            delta_star=float(delta_star.upper()),
            C=float(C.upper()),
            Q=float(Q.upper()),
            L2=float(L2.upper()),
            M3=float(M3.upper()),
            C1=float(C1.upper()),
            C2=float(C2.upper()),
            C3=float(C3.upper()),
            eps1=eps_star,
            eps_star=eps_star,
            C_star=float(C_star.upper()),
        )
    finally:
        ctx.prec = old

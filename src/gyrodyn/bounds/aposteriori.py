"""Rigorous a-posteriori bound on the remainder of the successive approximations.

Kuzmina 1985, sect. 2 (eqs. (2.5)-(2.8)): with ``u = x - x_1`` and the nonlinear part
``G(x) = f(x) - A x``, the integral equation ``u(tau) = int_0^tau U(tau, s) G(x_1(s) + u(s)) ds``
gives, for ``v(tau) = max_{s <= tau} max_{i in S} |u_i(s)|`` (S: the components G depends on)::

    |u_i| <= c_i + b_i v + a_i v^2,    v <= c + b v + a v^2,    a, b, c = max over i in S

and, where ``1 - b > 0`` and ``Delta = (1 - b)^2 - 4 a c > 0`` (2.7), ``v <= v* = 2c / (1 - b +
sqrt(Delta))`` (the smaller root; v starts at 0 and is continuous, so it cannot pass the gap
between the roots). For a target component (the drift angle), the quadratic term
``x_2 = int U g_2`` is taken out first, eq. (2.8)::

    |x_target(tau) - x1_target(tau) - x2_target(tau)| <= c_1* + b_1 v* + a_1 v*^2.

What is rigorous here (python-flint ball arithmetic): every integral is enclosed, either by
``acb.integral`` (analytic integrands: x_2, c_1*) or by a sum over subintervals of the
integrand's upper bound on each (integrands with absolute values: a_i, b_i, c_i); second
derivatives of G are bounded over the box ``x_1(s) + [-V, V]^S``, and v* <= V is checked. For
i in S the factors |U_ij(tau', s)| are replaced by their suprema over 0 <= tau' - s <= tau, so
that a, b, c bound the integrals for every tau' <= tau. Assumed, not proved: that the model's
closed-form Cauchy matrix and first approximation are right (the tests check them against
numerical integration), and the decimal inputs themselves.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import sympy as sp
from flint import acb, arb, ctx
from sympy.printing.pycode import PythonCodePrinter

from gyrodyn.bounds.successive import CauchyProblem
from gyrodyn.errors import InputError

__all__ = ["AposterioriBound", "arb_lambdify", "remainder_bound"]

Flow = Callable[[object], list[list[object]]]


class _ArbPrinter(PythonCodePrinter):
    """Prints SymPy numbers as exact ball constructors and functions as ball methods."""

    def _print_Float(self, expr):
        sign, man, exp, _ = expr._mpf_  # the binary value itself, exactly
        return f"(_arb({-man if sign else man}) * _arb(2)**({exp}))"

    def _print_Rational(self, expr):
        return f"(_arb({expr.p}) / {expr.q})"

    def _print_Integer(self, expr):
        return f"_arb({expr.p})"

    def _print_Pi(self, expr):
        return "_arb.pi()"

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.as_base_exp()
        if exp.is_Integer and int(exp) >= 0:
            return f"({self._print(base)})**{int(exp)}"
        if exp.is_Integer:
            return f"(1 / ({self._print(base)})**{-int(exp)})"
        return f"({self._print(base)})**({self._print(exp)})"

    def _print_sin(self, expr):
        return f"({self._print(expr.args[0])}).sin()"

    def _print_cos(self, expr):
        return f"({self._print(expr.args[0])}).cos()"


def arb_lambdify(args: Sequence[sp.Symbol], expr) -> Callable:
    """A Python function evaluating ``expr`` in arb/acb ball arithmetic (rigorous)."""
    return sp.lambdify(args, expr, modules=[{"_arb": arb}], printer=_ArbPrinter)


@dataclass(frozen=True)
class AposterioriBound:
    """The enclosures of Kuzmina's (2.6)-(2.8) at one time tau.

    All quantities are balls (``flint.arb``). ``holds`` says whether (2.7) holds with
    v* <= V; when it does not, the bound does not apply and ``remainder`` is None.
    """

    tau: float
    x1_target: arb
    x2_target: arb
    a: arb
    b: arb
    c: arb
    a1: arb
    b1: arb
    c1_star: arb
    v_star: arb | None
    box_radius: float
    holds: bool
    reason: str
    remainder: arb | None

    def enclosure(self) -> arb | None:
        """Ball containing x_target(tau) (rigorous when ``holds``)."""
        if self.remainder is None:
            return None
        r = self.remainder.upper()
        return self.x1_target + self.x2_target + arb(0, r)


def _max(values):
    out = values[0]
    for v in values[1:]:
        out = out.max(v) if hasattr(out, "max") else max(out, v)
    return out


def remainder_bound(
    problem: CauchyProblem,
    flow: Flow,
    x0: Sequence[float],
    tau: float,
    *,
    target: int = 0,
    pieces: int = 400,
    box_radius: float | None = None,
    prec: int = 128,
) -> AposterioriBound:
    """Enclose x_target(tau) by the second approximation and Kuzmina's remainder bound.

    Parameters
    ----------
    problem : CauchyProblem
        Autonomous: ``f`` must not depend on time (its Cauchy matrix is ``flow(tau - s)``).
    flow : callable
        ``flow(sigma)`` returns the N x N Cauchy matrix ``U(sigma, 0) = exp(A sigma)`` as nested
        lists of balls, for a ball (arb or acb) sigma; a closed form from the model.
    x0 : sequence of float
        Initial state, taken exactly (the binary value of each float).
    tau : float
        The time at which to bound (in the problem's time unit).
    pieces : int
        Subintervals for the integrals with absolute values (tightness vs cost).
    box_radius : float, optional
        A priori radius V of the box over which second derivatives of G are bounded; by
        default 4 c (retried once at 4 v* if v* > V).
    prec : int
        Working precision in bits.
    """
    if problem.rhs.has(problem.time):
        raise InputError("problem", "f depends on time", "an autonomous problem (f free of time)")
    N = problem.dimension
    xs = problem.state
    A = problem.linear_matrix
    G_expr = (problem.rhs - A * sp.Matrix(xs)).applyfunc(sp.expand)
    G2_expr = problem.homogeneous_parts(2)[1]
    S = sorted({xs.index(s) for s in G_expr.free_symbols})
    grad_expr = [[sp.diff(G_expr[j], xs[k]) for k in S] for j in range(N)]
    hess_expr = [[[sp.diff(G_expr[j], xs[k], xs[m]) for m in S] for k in S] for j in range(N)]
    A_arb = arb_lambdify((), [list(r) for r in A.tolist()])
    hess_full = [
        [[sp.diff(G_expr[j], xs[k], xs[m]) for m in range(N)] for k in S] for j in range(N)
    ]
    hess_all = arb_lambdify(xs, hess_full)
    G = arb_lambdify(xs, list(G_expr))
    G2 = arb_lambdify(xs, list(G2_expr))
    grad = arb_lambdify(xs, grad_expr)
    hess = arb_lambdify(xs, hess_expr)
    active = [j for j in range(N) if G_expr[j] != 0]

    old_prec = ctx.prec
    ctx.prec = prec
    try:
        x0b = [arb(float(v)) for v in x0]  # exact: a double is an arb midpoint
        tau_b = arb(float(tau))

        def x1(s):
            U = flow(s)
            return [sum((U[i][j] * x0b[j] for j in range(N)), arb(0) * s) for i in range(N)]

        # x_2(tau) and c_1* (analytic integrands, acb.integral)
        def quad_part(s, _analytic):
            U = flow(tau_b - s)
            g2 = G2(*x1(s))
            return sum((U[target][j] * g2[j] for j in active), acb(0))

        def cubic_part(s, _analytic):
            U = flow(tau_b - s)
            xs1 = x1(s)
            g, g2 = G(*xs1), G2(*xs1)
            return sum((U[target][j] * (g[j] - g2[j]) for j in active), acb(0))

        x2_target = acb.integral(quad_part, 0, tau_b).real
        c1_star = abs(acb.integral(cubic_part, 0, tau_b).real)
        x1_target = x1(tau_b)[target]

        # suprema of |U_ij(sigma)| over 0 <= sigma <= tau, for the majorants (i in S)
        h = tau_b / pieces  # cells [k h, (k+1) h] cover [0, tau] exactly (balls)
        sup_U = [[arb(0)] * N for _ in range(N)]
        cells = [(k + arb(0.5, 0.5)) * h for k in range(pieces)]
        for cell in cells:
            U = flow(cell)
            for i in range(N):
                for j in active:
                    sup_U[i][j] = sup_U[i][j].max(abs(U[i][j]).upper())

        Am = A_arb()
        half = arb(0, (h / 2).upper())

        def centered(cell):
            """G and grad G over a cell by the mean-value form: F(mid) + F'(cell)[-h/2, h/2]
            (evaluating G on the whole cell ball directly would overestimate it, because of
            the cancellation f - A x inside G)."""
            xs1 = x1(cell)
            rate = [sum((Am[i][m] * xs1[m] for m in range(N)), arb(0)) for i in range(N)]
            mid = x1(arb(cell.mid()))
            g_mid, dg_mid = G(*mid), grad(*mid)
            dg_cell = grad(*xs1)
            h_cell = hess_all(*xs1)
            g = []
            dg = []
            for j in range(N):
                slope = sum((dg_cell[j][n] * rate[k] for n, k in enumerate(S)), arb(0))
                g.append(g_mid[j] + slope * half)
                row = []
                for n in range(len(S)):
                    slope = sum((h_cell[j][n][m] * rate[m] for m in range(N)), arb(0))
                    row.append(dg_mid[j][n] + slope * half)
                dg.append(row)
            return xs1, g, dg

        def integrals(V):
            acc = {key: [arb(0)] * N for key in ("a", "b", "c")}
            a1 = b1 = arb(0)
            box = arb(0, V)
            for cell in cells:
                xs1, g, dg = centered(cell)
                boxed = [xs1[i] + box if i in S else xs1[i] for i in range(N)]
                d2g = hess(*boxed)
                Ucell = flow(tau_b - cell)
                absg = [abs(g[j]).upper() for j in range(N)]
                lip = [sum((abs(d).upper() for d in dg[j]), arb(0)) for j in range(N)]
                quad = [
                    sum((abs(d).upper() for row in d2g[j] for d in row), arb(0)) / 2
                    for j in range(N)
                ]
                for i in S:
                    acc["c"][i] += h * sum((sup_U[i][j] * absg[j] for j in active), arb(0))
                    acc["b"][i] += h * sum((sup_U[i][j] * lip[j] for j in active), arb(0))
                    acc["a"][i] += h * sum((sup_U[i][j] * quad[j] for j in active), arb(0))
                u_t = [abs(Ucell[target][j]).upper() for j in range(N)]
                b1 += h * sum((u_t[j] * lip[j] for j in active), arb(0))
                a1 += h * sum((u_t[j] * quad[j] for j in active), arb(0))
            a = _max([acc["a"][i] for i in S])
            b = _max([acc["b"][i] for i in S])
            c = _max([acc["c"][i] for i in S])
            return a, b, c, a1, b1

        V = box_radius
        a = b = c = a1 = b1 = None
        holds, reason, v_star = False, "", None
        for _attempt in range(3):
            if V is None:
                a, b, c, a1, b1 = integrals(0.0)
                V = 4 * float(c.upper()) + 1e-300
                continue
            a, b, c, a1, b1 = integrals(V)
            one_b = 1 - b
            disc = one_b * one_b - 4 * a * c
            if not one_b > 0:
                reason = f"1 - b = {one_b.str(5)} is not > 0: condition (2.7) fails"
                break
            if not disc > 0:
                reason = f"Delta = (1 - b)^2 - 4ac = {disc.str(5)} is not > 0: (2.7) fails"
                break
            v_star = 2 * c / (one_b + disc.sqrt())
            if v_star.upper() < V:
                holds, reason = True, "conditions (2.7) hold and v* < V"
                break
            V = 4 * float(v_star.upper())
            reason = "v* exceeds the a priori box"
        remainder = (c1_star + b1 * v_star + a1 * v_star * v_star) if holds else None
        return AposterioriBound(
            tau=float(tau),
            x1_target=x1_target,
            x2_target=x2_target,
            a=a,
            b=b,
            c=c,
            a1=a1,
            b1=b1,
            c1_star=c1_star,
            v_star=v_star if holds else None,
            box_radius=float(V),
            holds=holds,
            reason=reason,
            remainder=remainder,
        )
    finally:
        ctx.prec = old_prec

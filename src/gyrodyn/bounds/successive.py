"""Successive approximations of a Cauchy problem near an equilibrium (Kuzmina 1985, sect. 1).

For ``dx/dt = f(x, t)``, ``x(0) = x0``, ``f(0, t) = 0``, with ``A(t) = f_x(0, t)`` and Cauchy
matrix ``U(t, s)``, the approximations of (1.3) are

    x1' = A x1,              x1(0) = x0
    xk' = A xk + g_k(t),     xk(0) = 0      (k >= 2)

where ``g_k`` is the part of ``f(X_{k-1}(t), t)`` homogeneous of degree k in x0, and
``X_n = x1 + ... + xn`` (1.2). With ``f = A x + sum_{m >= 2} f_m(x)`` (f_m homogeneous of degree m
in x) and x scaled as ``x = sum_j eps^j x_j``, ``g_k`` is the eps^k coefficient of
``sum_m f_m(sum_{j<k} eps^j x_j)``: a polynomial in the earlier approximations, built here with
SymPy once, then integrated numerically (the hierarchy is linear in the unknown x_k).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from gyrodyn.errors import InputError

__all__ = ["CauchyProblem", "SuccessiveApproximations", "successive_approximations"]


@dataclass(frozen=True)
class CauchyProblem:
    """``dx/dt = f(x, t)`` with ``f(0, t) = 0``, given symbolically.

    Parameters
    ----------
    state : tuple of sympy.Symbol
        The N components of x.
    rhs : sympy.Matrix
        f(x, t), N x 1, smooth near x = 0 (only numbers and ``time`` besides the state).
    time : sympy.Symbol
    name : str
    """

    state: tuple[sp.Symbol, ...]
    rhs: sp.Matrix
    time: sp.Symbol = sp.Symbol("t")
    name: str = ""

    def __post_init__(self) -> None:
        at0 = self.rhs.subs({x: 0 for x in self.state})
        if any(sp.simplify(e) != 0 for e in at0):
            raise InputError(
                "rhs", f"f(0, t) = {list(at0)}", "f(0, t) = 0 (an equilibrium at x = 0)"
            )
        extra = self.rhs.free_symbols - set(self.state) - {self.time}
        if extra:
            raise InputError(
                "rhs",
                f"free symbols {sorted(map(str, extra))}",
                "symbols of the state and time only",
                "Substitute the parameters' values",
            )

    @property
    def dimension(self) -> int:
        return len(self.state)

    @cached_property
    def linear_matrix(self) -> sp.Matrix:
        """A(t) = f_x(0, t)."""
        return self.rhs.jacobian(self.state).subs({x: 0 for x in self.state})

    def homogeneous_parts(self, order: int) -> list[sp.Matrix]:
        """``[f_1, ..., f_order]``: the Taylor polynomial of f in x, by degree (f_1 = A x)."""
        lam = sp.Symbol("lambda_")
        scaled = self.rhs.subs({x: lam * x for x in self.state}, simultaneous=True)
        parts = []
        for m in range(1, order + 1):
            coeff = scaled.applyfunc(
                lambda e, m=m: sp.diff(e, lam, m).subs(lam, 0) / sp.factorial(m)
            )
            parts.append(coeff.applyfunc(sp.expand))
        return parts

    def forcing_terms(self, n: int) -> tuple[tuple[sp.Symbol, ...], list[sp.Matrix]]:
        """Symbols of the approximations and the forcing ``g_k`` (k = 2..n) in terms of them.

        Returns ``(symbols, [g_2, ..., g_n])``: ``symbols[(j-1)*N + i]`` stands for component i
        of x_j.
        """
        N = self.dimension
        ys = [sp.symbols(f"x{j}_0:{N}") for j in range(1, n + 1)]
        eps = sp.Symbol("eps_")
        parts = self.homogeneous_parts(n)
        forcing = []
        for k in range(2, n + 1):
            series = sp.zeros(N, 1)
            X = [sum((eps**j * ys[j - 1][i] for j in range(1, k)), sp.Integer(0)) for i in range(N)]
            for m in range(2, k + 1):
                fm = parts[m - 1].subs(dict(zip(self.state, X, strict=True)), simultaneous=True)
                series += fm
            g_k = series.applyfunc(lambda e, k=k: sp.expand(e).coeff(eps, k))
            forcing.append(g_k)
        flat = tuple(s for y in ys for s in y)
        return flat, forcing


@dataclass(frozen=True)
class SuccessiveApproximations:
    """The approximations x_k(t), k = 1..n, on a time grid.

    Attributes
    ----------
    t : ndarray, shape (m,)
    terms : ndarray, shape (n, m, N)
        ``terms[k-1]`` is x_k(t); homogeneous of degree k in x0.
    """

    t: NDArray
    terms: NDArray

    @property
    def order(self) -> int:
        return self.terms.shape[0]

    def partial_sum(self, n: int | None = None) -> NDArray:
        """X_n(t) = x_1 + ... + x_n, eq. (1.2), shape (m, N)."""
        n = self.order if n is None else n
        return self.terms[:n].sum(axis=0)


def successive_approximations(
    problem: CauchyProblem,
    x0: ArrayLike,
    t_eval: ArrayLike,
    n: int,
    *,
    rtol: float = 1e-12,
    atol: float = 1e-18,
) -> SuccessiveApproximations:
    """Integrate the hierarchy (1.3) for x_1, ..., x_n jointly (DOP853).

    The forcing g_k is generated symbolically (:meth:`CauchyProblem.forcing_terms`) and
    lambdified; the joint system for ``(x_1, ..., x_n)`` is integrated once.
    """
    if n < 1:
        raise InputError("n", f"n = {n}", "n >= 1")
    N = problem.dimension
    x0 = np.asarray(x0, dtype=float)
    t_eval = np.asarray(t_eval, dtype=float)
    A = sp.lambdify((problem.time,), problem.linear_matrix, "numpy")
    symbols, forcing = problem.forcing_terms(n)
    g = [sp.lambdify((problem.time, *symbols[: (k - 1) * N]), gk, "numpy") for k, gk in
         enumerate(forcing, start=2)]  # fmt: skip

    def rhs(t, y):
        Y = y.reshape(n, N)
        At = np.asarray(A(t), dtype=float)
        out = Y @ At.T
        for k in range(2, n + 1):
            out[k - 1] += np.asarray(g[k - 2](t, *Y[: k - 1].ravel()), dtype=float).ravel()
        return out.ravel()

    y0 = np.zeros(n * N)
    y0[:N] = x0
    sol = solve_ivp(
        rhs, (0.0, float(t_eval[-1])), y0, method="DOP853", t_eval=t_eval, rtol=rtol, atol=atol
    )
    if sol.status != 0:
        raise RuntimeError(f"the hierarchy (1.3) failed to integrate: {sol.message}")
    return SuccessiveApproximations(sol.t, sol.y.T.reshape(-1, n, N).transpose(1, 0, 2))

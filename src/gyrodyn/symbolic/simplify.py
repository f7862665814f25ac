"""A canonical form for trigonometric polynomials, used to simplify and to compare.

For an expression polynomial in sin and cos of independent angles (coefficients rational in
the other symbols), replacing every ``sin(a)**k`` (k >= 2) by ``sin(a)**(k mod 2) *
(1 - cos(a)**2)**(k // 2)`` and expanding gives a unique normal form: two such expressions are
equal as functions exactly when their normal forms coincide. This is cheaper and more
predictable than ``sympy.trigsimp`` and decides the comparisons with the printed equations.
"""

from __future__ import annotations

import sympy as sp

__all__ = ["trig_canonical", "trig_equal"]


def _is_sin_power(e: sp.Expr) -> bool:
    return e.is_Pow and isinstance(e.base, sp.sin) and e.exp.is_Integer and int(e.exp) >= 2


def _reduce_sin_power(e: sp.Pow) -> sp.Expr:
    k = int(e.exp)
    s = e.base
    c = sp.cos(s.args[0])
    return s ** (k % 2) * (1 - c**2) ** (k // 2)


def trig_canonical(expr: sp.Expr) -> sp.Expr:
    """Normal form of a trigonometric polynomial: sin appears at most to the first power."""
    expr = sp.expand(sp.expand_trig(expr) if expr.has(sp.tan) else expr)
    reduced = expr.replace(_is_sin_power, _reduce_sin_power)
    return sp.expand(reduced)


def trig_equal(a: sp.Expr, b: sp.Expr) -> bool:
    """True when ``a - b`` reduces to zero in the normal form (see the module docstring)."""
    return trig_canonical(sp.together(a - b)) == 0 or sp.simplify(a - b) == 0

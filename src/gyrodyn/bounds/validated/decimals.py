"""Ball end points as decimal strings rounded outward: what reports and JSON print.

The end points of a ball are exact binary numbers; they are converted exactly to rationals
and rounded outward (floor for the lower end, ceiling for the upper) to a number of
significant digits, so the printed interval contains the ball.
"""

from __future__ import annotations

from decimal import ROUND_CEILING, ROUND_FLOOR, Context, Decimal
from fractions import Fraction

from flint import arb

__all__ = ["DECIMAL_DIGITS", "decimal_interval"]

#: Significant digits of the outward-rounded decimal strings.
DECIMAL_DIGITS = 17


def _exact_fraction(x: arb) -> Fraction:
    """The exact value of an exact ball (radius 0), e.g. ``arb.lower()``."""
    if not x.is_exact():  # lower()/upper() are exact in python-flint 0.9; refuse otherwise
        raise ValueError(f"not an exact ball: {x}")
    man, exp = x.man_exp()
    man, exp = int(man), int(exp)
    return Fraction(man * 2**exp) if exp >= 0 else Fraction(man, 2**-exp)


def _directed_decimal(value: Fraction, rounding: str, digits: int) -> str:
    context = Context(prec=digits, rounding=rounding)
    d = context.divide(Decimal(value.numerator), Decimal(value.denominator))
    return format(d, "e") if d != 0 else "0"


def decimal_interval(x: arb, digits: int = DECIMAL_DIGITS) -> list[str] | None:
    """``[lo, hi]`` decimal strings with ``lo <= x.lower()`` and ``hi >= x.upper()``.

    The end points of the ball are converted exactly (binary to rational) and rounded
    outward (floor / ceiling) to ``digits`` significant digits, so the decimal interval
    contains the ball. None for a non-finite ball.
    """
    if not x.is_finite():
        return None
    lo = _directed_decimal(_exact_fraction(x.lower()), ROUND_FLOOR, digits)
    hi = _directed_decimal(_exact_fraction(x.upper()), ROUND_CEILING, digits)
    return [lo, hi]

"""Bounds that can be trusted: successive approximations with rigorous error bounds."""

from gyrodyn.bounds.successive import (
    CauchyProblem,
    SuccessiveApproximations,
    successive_approximations,
)

__all__ = ["CauchyProblem", "SuccessiveApproximations", "successive_approximations"]

"""Errors and warnings raised at gyrodyn's boundary.

Bad input is caught where it enters (units, model parameters, scenarios) and reported once,
naming the parameter, the value, the allowed range and a way to fix it. The CLI turns an
:class:`InputError` into one line on stderr and exit code 2.
"""

from __future__ import annotations


class InputError(ValueError):
    """A parameter outside the range in which the model is defined.

    Parameters
    ----------
    parameter : str
        Name of the offending parameter, as the user spells it (``"latitude"``, ``"--speed"``).
    problem : str
        What is wrong, with the value.
    allowed : str
        The allowed range or form.
    hint : str, optional
        How to fix it.
    """

    def __init__(self, parameter: str, problem: str, allowed: str, hint: str = "") -> None:
        self.parameter = parameter
        self.problem = problem
        self.allowed = allowed
        self.hint = hint
        text = f"{parameter}: {problem}; allowed: {allowed}"
        if hint:
            text += f". {hint}"
        super().__init__(text)


class GyrodynWarning(UserWarning):
    """Base class of gyrodyn's warnings."""


class TuningWarning(GyrodynWarning):
    """The tuning condition 2Bg = Pl R u (Koshlyakov 1959, eq. (2.2)) does not hold.

    The transformed equations (2.3) are then only approximate; the untransformed
    equations (1.2) (``form="full"``) stay exact.
    """


class ApproximationWarning(GyrodynWarning):
    """A simplifying assumption of a model form is stretched (e.g. mu not small in (4.5))."""

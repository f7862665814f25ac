"""The errors and warnings of gyrodyn: one taxonomy.

* :class:`GyrodynError` is the base of every error gyrodyn raises on purpose.
* :class:`InputError`: the user's input is outside the range in which the model or method is
  defined. It names the parameter as the model spells it (``"circulation-period"``,
  ``"rtol"``); the CLI maps that name to the option the user typed through one table
  (:data:`gyrodyn.cli.common.OPTION_NAMES`), prints one line and exits with code 2.
* :class:`NumericalError`: the input is meaningful but a numerical method failed on it (an
  enclosure could not be proved, an integration did not reach its end). The message says what
  failed and what to try; the CLI exits with code 4.

Bad input is caught where it enters (units, parameter spaces, scenarios) and reported once,
naming the parameter, the value, the allowed range and a way to fix it.
"""

from __future__ import annotations

__all__ = [
    "ApproximationWarning",
    "GyrodynError",
    "GyrodynWarning",
    "InputError",
    "NumericalError",
    "TuningWarning",
]


class GyrodynError(Exception):
    """Base class of the errors gyrodyn raises on purpose.

    Attributes
    ----------
    exit_code : int
        The command line's exit status for this kind of error.
    """

    exit_code = 1


class InputError(GyrodynError, ValueError):
    """A parameter outside the range in which the model is defined.

    Parameters
    ----------
    parameter : str
        Name of the offending parameter, as the model spells it (``"latitude"``,
        ``"circulation-period"``, ``"rtol"``); the CLI shows it as its option.
    problem : str
        What is wrong, with the value.
    allowed : str
        The allowed range or form.
    hint : str, optional
        How to fix it.
    """

    exit_code = 2

    def __init__(self, parameter: str, problem: str, allowed: str, hint: str = "") -> None:
        self.parameter = parameter
        self.problem = problem
        self.allowed = allowed
        self.hint = hint
        super().__init__(self._text(parameter))

    def _text(self, parameter: str) -> str:
        text = f"{parameter}: {self.problem}; allowed: {self.allowed}"
        if self.hint:
            text += f". {self.hint}"
        return text

    def renamed(self, parameter: str) -> InputError:
        """The same error under another name (the option the user typed)."""
        out = InputError(parameter, self.problem, self.allowed, self.hint)
        out.__cause__ = self.__cause__
        return out


class NumericalError(GyrodynError, ArithmeticError):
    """A numerical method failed on a meaningful input.

    Parameters
    ----------
    what : str
        What failed, with the numbers that show it.
    hint : str, optional
        What to try (a tolerance, a precision, a shorter interval, another method).
    """

    exit_code = 4

    def __init__(self, what: str, hint: str = "") -> None:
        self.what = what
        self.hint = hint
        super().__init__(f"{what}. {hint}" if hint else what)


class GyrodynWarning(UserWarning):
    """Base class of gyrodyn's warnings."""


class TuningWarning(GyrodynWarning):
    """The tuning condition 2Bg = Pl R u (Koshlyakov 1959, eq. (2.2)) does not hold.

    The transformed equations (2.3) are then only approximate; the untransformed
    equations (1.2) (form ``full``) stay exact.
    """


class ApproximationWarning(GyrodynWarning):
    """A simplifying assumption of a model form is stretched (e.g. mu not small in (4.5))."""

"""A periodic model: a family of linear periodic systems over a parameter space.

Everything generic (``gyrodyn chart MODEL``, ``gyrodyn floquet MODEL``, ``gyrodyn models``)
works on this contract and knows no instrument.

Contract of :class:`PeriodicModel`:

1. ``name`` is the command-line name (``gyrodyn chart two-rotor``), ``title`` one line for
   reports and chart files, ``source`` the paper or file it comes from.
2. ``space`` is the model's :class:`~gyrodyn.parameters.ParameterSpace`: every parameter's
   unit, default, range and doc, and the discrete choices (``form``).
3. ``system(params, **choices)`` builds one batched
   :class:`~gyrodyn.stability.floquet.LinearPeriodicSystem` for arrays of parameter points:
   ``params`` maps every parameter name to an SI array, all of one shape, each already inside
   its range (:meth:`ParameterSpace.point`). It never loops over points.
4. ``check(params, **choices)`` raises :class:`~gyrodyn.errors.InputError`, naming a
   parameter, for conditions that involve several parameters or a choice (the latitude 0 is
   singular for some forms only); the per-parameter ranges are the space's.
5. ``reciprocal`` says whether the characteristic equation is reciprocal at every point
   (Hamiltonian): Lyapunov's criterion (3.8) is then the verdict, else the general one.
6. ``reference`` is a named operating point in SI (the paper's) or ``None``; charts mark it
   when every fixed parameter is at it.
7. ``overlays(x, y, fixed, **choices)`` may return curves to draw on a chart, as
   ``(label, xs, ys)`` in the axes' display units (e.g. a limit from the paper).
8. ``ball_entries(params, **choices)`` returns A(t) of one parameter point as a
   trigonometric polynomial in ball arithmetic,
   :class:`~gyrodyn.bounds.validated.linear.TrigEntries` (``A0``, ``C_k``, ``S_k`` and
   ``w = 2 pi / T``): ``params`` maps every parameter name to a python-flint ``arb`` or a
   first-order ``arb_series`` (SI), and every operation is done in ball arithmetic, so that
   the entries enclose A's coefficients at every point of the balls. Validated monodromies
   and their parameter derivatives are built on it (certified boundary points, certified
   verdicts); a model without it raises :class:`~gyrodyn.errors.InputError` (the default).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

from gyrodyn.errors import InputError
from gyrodyn.parameters import ParameterSpace

if TYPE_CHECKING:  # the contract only names them: importing a model's space stays light
    from numpy.typing import NDArray

    from gyrodyn.bounds.validated.linear import TrigEntries
    from gyrodyn.stability.floquet import LinearPeriodicSystem

__all__ = ["PeriodicModel"]


class PeriodicModel:
    """Base class of the models that ``chart`` and ``floquet`` accept (see the module's contract)."""

    name: str = ""
    title: str = ""
    source: str = ""
    space: ParameterSpace
    reciprocal: bool = False
    reference: Mapping[str, float] | None = None
    reference_label: str = "operating point"

    def system(self, params: Mapping[str, NDArray], **choices: str) -> LinearPeriodicSystem:
        """The batched linear periodic system of the points ``params`` (contract item 3)."""
        raise NotImplementedError

    def check(self, params: Mapping[str, NDArray], **choices: str) -> None:
        """Cross-parameter conditions (none by default)."""

    def overlays(self, x, y, fixed: Mapping[str, float], **choices: str) -> list:
        """Curves to draw on a chart of axes ``x``, ``y`` (none by default)."""
        return []

    def ball_entries(self, params: Mapping[str, object], **choices: str) -> TrigEntries:
        """A(t) of one point as a trigonometric polynomial in ball arithmetic (contract item 8).

        Parameters
        ----------
        params : mapping name -> arb or arb_series
            Every parameter of :attr:`space`, SI.
        **choices : str
            The model's discrete choices.

        Returns
        -------
        TrigEntries

        Raises
        ------
        InputError
            Always, by default: this model has no such A(t).
        """
        raise InputError(
            self.name or type(self).__name__,
            "certified boundary points and verdicts need A(t) as a trigonometric polynomial "
            "in ball arithmetic; this model has none",
            "a model with ball entries (two-rotor --form simplified, or a system file whose "
            "A(t) is a trigonometric polynomial in t)",
            "Leave out --certify",
        )

    def choices(self, given: Mapping[str, str] | None = None) -> dict[str, str]:
        """The discrete choices, defaults filled in and each checked."""
        given = dict(given or {})
        out = {}
        for c in self.space.choices:
            out[c.name] = c.check(given.pop(c.name, c.default))
        if given:
            raise InputError(
                next(iter(given)),
                "not an option of this model",
                ", ".join(c.name for c in self.space.choices) or "none",
            )
        return out

    def describe(self) -> dict:
        """JSON: name, title, source, reciprocal, the parameter space."""
        return {
            "name": self.name,
            "title": self.title,
            "source": self.source,
            "reciprocal": self.reciprocal,
            **self.space.describe(),
        }

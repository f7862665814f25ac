"""The two-rotor compass on successive circulations as a periodic model: its parameter space.

Every parameter of the compass and of its circulation is declared here once; the options of
``gyrodyn floquet two-rotor``, ``chart two-rotor`` and ``certify two-rotor``, the chart axes,
the certification boxes and the guide's table are generated from :data:`TWO_ROTOR_SPACE`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING

from gyrodyn.constants.earth import EARTH
from gyrodyn.errors import InputError
from gyrodyn.models.two_rotor_gyrocompass.compass import (
    COMPASS_PARAMETERS,
    PAPER_POINT,
    TwoRotorGyrocompass,
    _check_transformable_latitude,
)
from gyrodyn.parameters import Choice, Parameter, ParameterSpace
from gyrodyn.scenarios.space import circulation_parameters
from gyrodyn.stability.model import PeriodicModel

if TYPE_CHECKING:  # the equations load when a system is built: the CLI's options stay light
    from numpy.typing import NDArray

    from gyrodyn.bounds.validated.linear import TrigEntries
    from gyrodyn.scenarios.ship import Maneuver
    from gyrodyn.stability.floquet import LinearPeriodicSystem

__all__ = ["FORMS", "INITIAL_STATE", "TWO_ROTOR", "TWO_ROTOR_SPACE", "TwoRotorModel"]

_SECT4 = "Koshlyakov 1959, sect. 4"

#: The forms of the perturbed-motion equations, with what each is.
FORMS = Choice(
    "form",
    ("simplified", "exact", "full"),
    "simplified",
    "Equations: simplified (4.5), exact (2.3) under the tuning (2.2), or full (1.2)",
)

TWO_ROTOR_SPACE = ParameterSpace(
    (
        *circulation_parameters(PAPER_POINT, _SECT4),
        *COMPASS_PARAMETERS,
    ),
    (FORMS,),
)  # fmt: skip

_LINEAR = (
    "The perturbed-motion equations (1.2) are linear in the deviations from the moving "
    "equilibrium: they hold for small angles, never beyond a quarter turn"
)

#: The initial deviations of ``simulate two-rotor`` (alpha, beta, gamma, delta of (1.2)).
INITIAL_STATE = ParameterSpace(
    tuple(
        Parameter(name, "angle", "deg", default, doc, magnitude=True, upper=math.pi / 2,
                  upper_open=True, reason=_LINEAR)
        for name, default, doc in (
            ("alpha0", math.radians(1.0), "initial azimuth deviation alpha"),
            ("beta0", 0.0, "initial elevation beta of the North end"),
            ("gamma0", 0.0, "initial rotation gamma about N-S"),
            ("delta0", 0.0, "initial rotor deviation delta = eps - eps0"),
        )
    )
)  # fmt: skip


class TwoRotorModel(PeriodicModel):
    """Koshlyakov's two-rotor compass on successive circulations (to port).

    The system of a point is :func:`two_rotor_system` of the compass
    ``TwoRotorGyrocompass(Pl, s, 2B)`` on ``Maneuver.circulation(latitude, speed,
    circulation-period, initial-course)``: Hamiltonian for every form, so Lyapunov's
    criterion (3.8) is the verdict.
    """

    name = "two-rotor"
    title = "two-rotor gyrocompass, Koshlyakov 1959"
    source = "Koshlyakov 1959"
    space = TWO_ROTOR_SPACE
    reciprocal = True
    reference = PAPER_POINT
    reference_label = "the paper's point (Koshlyakov 1959, sect. 4)"
    default_axes = ("speed=0kn:40kn:400", "circulation-period=1min:15min:400")

    def check(self, params: Mapping[str, NDArray], *, form: str = "simplified") -> None:
        if form != "full":  # the transformation (2.1) is singular at the equator
            _check_transformable_latitude(params["latitude"])

    def compass(self, params: Mapping[str, NDArray]) -> TwoRotorGyrocompass:
        return TwoRotorGyrocompass(params["Pl"], params["s"], params["2B"], EARTH)

    def maneuver(self, params: Mapping[str, NDArray]) -> Maneuver:
        from gyrodyn.scenarios.ship import Maneuver

        return Maneuver.circulation(
            params["latitude"], params["speed"], params["circulation-period"],
            params["initial-course"],
        )  # fmt: skip

    def system(
        self, params: Mapping[str, NDArray], *, form: str = "simplified"
    ) -> LinearPeriodicSystem:
        from gyrodyn.models.two_rotor_gyrocompass.coefficients import two_rotor_system

        return two_rotor_system(self.compass(params), self.maneuver(params), form)

    def ball_entries(
        self, params: Mapping[str, object], *, form: str = "simplified"
    ) -> TrigEntries:
        """(4.5) of one point in ball arithmetic (contract item 8; Koshlyakov 1959).

        Only the simplified form is a trigonometric polynomial in t; (2.3) and (1.2) have
        Omega(t) and sin^2(eps0(t)) as quotients of trigonometric functions.

        Parameters
        ----------
        params : mapping name -> arb or arb_series
            Every parameter (SI: rad, m/s, s, N m, N m s).
        form : {"simplified"}

        Returns
        -------
        TrigEntries
            :func:`~gyrodyn.models.two_rotor_gyrocompass.balls.simplified_entries`.
        """
        if form != "simplified":
            raise InputError(
                "--form",
                f"form {form!r}: its A(t) is no trigonometric polynomial in t, and certified "
                "results need one",
                "--form simplified (Koshlyakov's (4.5))",
            )
        from gyrodyn.models.two_rotor_gyrocompass.balls import simplified_entries

        return simplified_entries(params, EARTH)


#: The model instance that ``gyrodyn chart two-rotor`` and ``floquet two-rotor`` use.
TWO_ROTOR = TwoRotorModel()

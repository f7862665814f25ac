"""The two-rotor compass on successive circulations as a periodic model: its parameter space.

Every parameter of the compass and of its circulation is declared here once; the options of
``gyrodyn floquet two-rotor``, ``chart two-rotor`` and ``certify two-rotor``, the chart axes,
the certification boxes and the guide's table are generated from :data:`TWO_ROTOR_SPACE`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from gyrodyn.constants.earth import EARTH
from gyrodyn.errors import InputError
from gyrodyn.models.two_rotor_gyrocompass.coefficients import two_rotor_system
from gyrodyn.models.two_rotor_gyrocompass.compass import PAPER_POINT, TwoRotorGyrocompass
from gyrodyn.parameters import Choice, Parameter, ParameterSpace
from gyrodyn.scenarios.ship import Maneuver
from gyrodyn.stability.floquet import LinearPeriodicSystem
from gyrodyn.stability.model import PeriodicModel

__all__ = ["FORMS", "TWO_ROTOR", "TWO_ROTOR_SPACE", "TwoRotorModel"]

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
        Parameter(
            "latitude", "angle", "deg", PAPER_POINT["latitude"], "latitude", _SECT4,
            upper=math.pi / 2, upper_open=True, magnitude=True,
            reason="At the pole the meridian, and with it the compass's direction, is "
            "undefined; latitude 0 only in the full form (1.2)",
        ),
        Parameter(
            "speed", "speed", "kn", PAPER_POINT["speed"], "ship speed", _SECT4, lower=0.0,
             reason="A speed is a magnitude; the course gives the direction",
        ),
        Parameter(
            "circulation-period", "time", "min", PAPER_POINT["circulation-period"],
            "circulation period", _SECT4, lower=0.0, lower_open=True, symbol="T",
            reason="The time of one full circle of the ship's turn is positive",
        ),
        Parameter(
            "initial-course", "angle", "deg", PAPER_POINT["initial-course"],
            "course at t = 0", _SECT4,
            reason="Any finite angle",
        ),
        Parameter(
            "Pl", "torque", "gf*cm", PAPER_POINT["Pl"], "pendulous moment", _SECT4,
            lower=0.0, lower_open=True, symbol="Pl",
            reason="The sphere's centre of mass is below its suspension (g = gram-force)",
        ),
        Parameter(
            "s", "torque", "gf*cm", PAPER_POINT["s"], "spring stiffness",
            _SECT4, lower=0.0, lower_open=True, symbol="s",
            reason="The spring between the rotors' frames restores (g = gram-force)",
        ),
        Parameter(
            "2B", "angular_momentum", "gf*cm*s", PAPER_POINT["2B"],
            "angular momentum of both rotors", _SECT4, lower=0.0, lower_open=True,
            symbol="2B", reason="The rotors spin (g = gram-force)",
        ),
    ),
    (FORMS,),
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
        lat = np.asarray(params["latitude"], dtype=float)
        if form != "full" and np.any(np.abs(lat) < 1e-6):
            raise InputError(
                "latitude",
                f"latitude 0 in the {form} form",
                "0 deg < |latitude| < 90 deg (latitude 0 only in the full form (1.2))",
                "At the equator the transformation (2.1) is singular: choose the full form",
            )

    def compass(self, params: Mapping[str, NDArray]) -> TwoRotorGyrocompass:
        return TwoRotorGyrocompass(params["Pl"], params["s"], params["2B"], EARTH)

    def maneuver(self, params: Mapping[str, NDArray]):
        return Maneuver.circulation(
            params["latitude"], params["speed"], params["circulation-period"],
            params["initial-course"],
        )  # fmt: skip

    def system(
        self, params: Mapping[str, NDArray], *, form: str = "simplified"
    ) -> LinearPeriodicSystem:
        return two_rotor_system(self.compass(params), self.maneuver(params), form)


#: The model instance that ``gyrodyn chart two-rotor`` and ``floquet two-rotor`` use.
TWO_ROTOR = TwoRotorModel()

"""The parameters of a ship on successive circulations, declared once for every instrument.

``latitude``, ``speed``, ``circulation-period`` and ``initial-course`` mean the same for every
periodic model that puts an instrument on a circulating ship (the two-rotor compass, the
gyroframe): each model's parameter space takes them from :func:`circulation_parameters` with
its own defaults, and voyage files check their ``[start]`` latitude and speed against the
same declarations (:data:`SHIP`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from gyrodyn.constants.earth import KNOT_M_S
from gyrodyn.parameters import Parameter, ParameterSpace

__all__ = ["SHIP", "circulation_parameters"]


def circulation_parameters(defaults: Mapping[str, float], source: str) -> tuple[Parameter, ...]:
    """``latitude``, ``speed``, ``circulation-period``, ``initial-course`` with the given
    defaults (SI: rad, m/s, s, rad) and the source of those defaults."""
    return (
        Parameter(
            "latitude", "angle", "deg", defaults["latitude"], "latitude", source,
            upper=math.pi / 2, upper_open=True, magnitude=True,
            reason="At the pole the meridian, and with it the instrument's North, is undefined",
        ),
        Parameter(
            "speed", "speed", "kn", defaults["speed"], "ship speed", source, lower=0.0,
            reason="A speed is a magnitude; the course gives the direction",
        ),
        Parameter(
            "circulation-period", "time", "min", defaults["circulation-period"],
            "circulation period", source, lower=0.0, lower_open=True, symbol="T",
            reason="The time of one full circle of the ship's turn is positive",
        ),
        Parameter(
            "initial-course", "angle", "deg", defaults["initial-course"], "course at t = 0",
            source, reason="Any finite angle (0 North, 90 deg East)",
        ),
    )  # fmt: skip


#: The ship's parameters with neutral defaults, for checks outside a model (voyage files).
SHIP = ParameterSpace(
    circulation_parameters(
        {"latitude": math.radians(80.0), "speed": 20 * KNOT_M_S, "circulation-period": 240.0,
         "initial-course": 0.0},
        "",
    )
)  # fmt: skip

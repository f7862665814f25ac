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

__all__ = [
    "MAX_ACCELERATION_M_S2",
    "MAX_SPEED_M_S",
    "MAX_TURN_RATE_RAD_S",
    "MAX_VOYAGE_S",
    "MIN_CIRCULATION_PERIOD_S",
    "RUN",
    "SHIP",
    "circulation_parameters",
]

#: The longest voyage (s): 30 days.
MAX_VOYAGE_S = 30 * 86400.0
#: Why a voyage is bounded, shown with every duration beyond it.
VOYAGE_REASON = (
    "A voyage of at most 30 days: the work of a run grows with its duration, and over longer "
    "runs the model's Earth (a fixed rate, no tides, no drift of the instrument's own) no "
    "longer holds"
)
#: The fastest ship (m/s): 2000 kn, twice the Earth's own surface speed R u (about 900 kn).
MAX_SPEED_M_S = 2000 * KNOT_M_S
_SPEED_REASON = (
    "Ships make under 100 kn; beyond twice the Earth's own surface speed R u (about 900 kn) "
    "no instrument of these models has an equilibrium"
)
#: The quickest circulation (s) and, with it, the fastest turn (rad/s): a circle in 6 s.
MIN_CIRCULATION_PERIOD_S = 6.0
MAX_TURN_RATE_RAD_S = 2 * math.pi / MIN_CIRCULATION_PERIOD_S
_PERIOD_REASON = (
    "A ship's circle takes minutes: no craft turns a full circle in under 6 s (60 deg/s), and "
    "a circle of more than a day is no circulation but a straight course"
)
#: The largest acceleration along the track (m/s^2): about 1 g.
MAX_ACCELERATION_M_S2 = 10.0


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
            scope_upper=MAX_SPEED_M_S, scope_reason=_SPEED_REASON,
        ),
        Parameter(
            "circulation-period", "time", "min", defaults["circulation-period"],
            "circulation period", source, lower=0.0, lower_open=True, symbol="T",
            reason="The time of one full circle of the ship's turn is positive",
            scope_lower=MIN_CIRCULATION_PERIOD_S, scope_upper=86400.0,
            scope_reason=_PERIOD_REASON,
        ),
        Parameter(
            "initial-course", "angle", "deg", defaults["initial-course"], "course at t = 0",
            source, reason="Any finite angle (0 North, 90 deg East)",
            scope_lower=-2 * math.pi, scope_upper=2 * math.pi,
            scope_reason="A course is an angle modulo 360 deg: give it within one turn",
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


#: The other quantities of a voyage given by flags (``simulate --course --turn-rate
#: --duration``) and of its files' legs (rates of turn, accelerations, durations).
RUN = ParameterSpace(
    (
        Parameter(
            "course", "angle", "deg", 0.0, "course (0 North, 90 deg East)",
            reason="Any finite angle (0 North, 90 deg East)",
            scope_lower=-2 * math.pi, scope_upper=2 * math.pi,
            scope_reason="A course is an angle modulo 360 deg: give it within one turn",
        ),
        Parameter(
            "turn-rate", "turn_rate", "deg/s", 0.0, "rate of turn, negative to port",
            reason="Any finite rate (negative to port)",
            scope_lower=-MAX_TURN_RATE_RAD_S, scope_upper=MAX_TURN_RATE_RAD_S,
            scope_reason=_PERIOD_REASON,
        ),
        Parameter(
            "acceleration", "acceleration", "m/s^2", 0.05, "acceleration along the track",
            lower=0.0, lower_open=True, reason="A magnitude; the change of speed gives its sign",
            scope_upper=MAX_ACCELERATION_M_S2,
            scope_reason="No ship accelerates by more than about 1 g (10 m/s^2)",
        ),
        Parameter(
            "duration", "time", "h", 7200.0, "length of the run", lower=0.0, lower_open=True,
            reason="A run lasts a positive time", scope_upper=MAX_VOYAGE_S,
            scope_reason=VOYAGE_REASON,
        ),
    )
)  # fmt: skip

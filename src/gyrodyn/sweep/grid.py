"""Named parameter axes with units, parsed at the boundary (``speed=0kn:40kn:400``).

An axis belongs to a model's :class:`~gyrodyn.parameters.ParameterSpace`: its name, unit and
range come from there, and so does the check of every value on it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gyrodyn.errors import InputError
from gyrodyn.parameters import Parameter, ParameterSpace

__all__ = ["Axis", "Parameter", "parse_range"]

_SPEC = re.compile(r"^\s*([A-Za-z0-9_-]+)\s*=\s*([^:]+):([^:]+):\s*(\d+)\s*$")

#: Most points on one axis (a chart of 10^8 points is refused by the chart itself).
MAX_AXIS_POINTS = 100_000


@dataclass(frozen=True)
class Axis:
    """Equally spaced values of one parameter.

    Attributes
    ----------
    parameter : Parameter
    values : ndarray
        In SI units (the core's units).
    display : ndarray
        The same values in ``parameter.unit``.
    """

    parameter: Parameter
    values: NDArray
    display: NDArray

    @property
    def name(self) -> str:
        return self.parameter.name

    @classmethod
    def linspace(cls, parameter: Parameter, start_si: float, stop_si: float, count: int) -> Axis:
        """``count`` equal steps from ``start_si`` to ``stop_si`` (SI), every value checked."""
        values = parameter.check(np.linspace(start_si, stop_si, count))
        return cls(parameter, values, parameter.to_display(values))

    @classmethod
    def parse(cls, spec: str, space: ParameterSpace, option: str = "--x") -> Axis:
        """``NAME=START:STOP:COUNT``, e.g. ``speed=0kn:40kn:400`` (COUNT >= 2), a parameter
        of ``space``; every value must lie in the parameter's range."""
        m = _SPEC.match(spec)
        if not m:
            example = next(iter(space)).name if len(space) else "NAME"
            raise InputError(
                option,
                f"cannot read {spec!r}",
                f"NAME=START:STOP:COUNT, e.g. {example}=...:...:100",
            )
        count = int(m.group(4))
        p, lo, hi = parse_range(f"{m.group(1)}={m.group(2)}:{m.group(3)}", space, option)
        if not 2 <= count <= MAX_AXIS_POINTS:
            raise InputError(option, f"COUNT = {count}", f"2 <= COUNT <= {MAX_AXIS_POINTS}")
        return cls.linspace(p, lo, hi, count)

    def describe(self) -> dict:
        return {
            "name": self.name,
            "unit": self.parameter.unit,
            "start": float(self.display[0]),
            "stop": float(self.display[-1]),
            "count": int(self.values.size),
        }


def parse_range(spec: str, space: ParameterSpace, option: str) -> tuple[Parameter, float, float]:
    """``NAME=START:STOP`` (with units) -> (the parameter, start, stop in SI), START < STOP,
    both in the parameter's range."""
    name, sep, rest = spec.partition("=")
    name = name.strip()
    if not sep or not name:
        example = next(iter(space)).name if len(space) else "NAME"
        raise InputError(
            option, f"cannot read {spec!r}", f"NAME=START:STOP, e.g. {example}=...:..."
        )
    if name not in space:
        raise InputError(option, f"unknown parameter {name!r}", ", ".join(space.names))
    parts = rest.split(":")
    if len(parts) != 2:
        raise InputError(option, f"cannot read {spec!r}", "NAME=START:STOP")
    p = space[name]
    lo = p.parse(parts[0].strip(), f"{option} {name} start")
    hi = p.parse(parts[1].strip(), f"{option} {name} stop")
    if not hi > lo:
        raise InputError(option, f"{name}: stop <= start", "START < STOP")
    return p, float(lo), float(hi)
